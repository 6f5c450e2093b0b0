//! The aerodynamic station loads of one unsteady step, linearised about an equilibrium.
//!
//! The step's loads (`uvlm::forces`) are the Joukowski force of every bound edge `a → b`,
//!
//! ```text
//! f_e = ρ (V_air(x_e) + V_ind(x_e) − V_body,e) × (b − a) Γ_e,     x_e = (a + b)/2,
//! ```
//!
//! half to each end vertex, plus the unsteady term `ρ A_u n_u dΓ_u/dt = ½ ρ d_u dΓ_u/dt` of
//! every panel, a quarter to each ring vertex, reduced to a force `F_j = Σ f_v` and a moment
//! `M_j = Σ (r_v − x_j) × f_v` about each station's reference point `x_j`. About an
//! equilibrium (dΓ/dt = 0, undeflected surfaces) their exact first-order change is
//!
//! ```text
//! δL = L_ζ δζ + L_ζ̇ δζ̇ + L_β δβ + L_β̇ δβ̇ + L_x δx + L_Γ δΓ_b + L_Γw δΓ_w + L_Γ̇ δΓ̇_b + L_w δζ_w,
//! ```
//!
//! `L = (F_0, M_0, F_1, M_1, …)`, six rows per station, ζ_w the wake vertices behind its
//! first row (see [`super::non_penetration`]). The velocity at an edge midpoint
//! depends on the geometry through the midpoint (the field's gradient) and the moving
//! segments' ends, and on every bound and wake circulation; the edge circulation `Γ_e` on
//! its adjacent rings (`uvlm::forces::for_each_adjacent_ring`). At a control-surface end
//! the two coincident edges of the sliver column do not see each other, as in the
//! nonlinear forces.

use nalgebra::{DMatrix, Matrix3, RowVector3, Vector3};
use rayon::prelude::*;

use super::geometry::{
    Frozen, add_block, deflection_columns, expanded_to_stations, panel_corners, ring_to_surface,
};
use super::kernel::{segment_gradient, segment_jacobian};
use super::{LinearError, WakeGeometry};
use crate::uvlm::biot_savart::{FRAC_1_4PI, segment_velocity};
use crate::uvlm::forces::{AdjacentRing, for_each_adjacent_ring, for_each_bound_edge};
use crate::uvlm::{Inputs, Lattice, UvlmSettings, UvlmState};

/// The blocks of `δL` (see the module documentation): rows `6 j + d` (force, d < 3, N) and
/// `6 j + 3 + d` (moment about `x_j`, N m) of station j; surface columns as in
/// [`super::NonPenetration`].
#[derive(Debug, Clone)]
pub struct StationLoads {
    /// `∂L/∂ζ` (N/m).
    pub surface: DMatrix<f64>,
    /// `∂L/∂ζ̇` (N s/m).
    pub surface_velocity: DMatrix<f64>,
    /// `∂L/∂β`, one column per control surface (N per rad).
    pub deflection: DMatrix<f64>,
    /// `∂L/∂β̇` (N s per rad).
    pub deflection_rate: DMatrix<f64>,
    /// `∂L/∂x`, columns `3 j + d` for the reference point of station j (N/m).
    pub reference_points: DMatrix<f64>,
    /// `∂L/∂Γ_b`, one column per unknown (N s/m²).
    pub bound: DMatrix<f64>,
    /// `∂L/∂Γ_w`, one column per wake ring `r C + j` (N s/m²).
    pub wake: DMatrix<f64>,
    /// `∂L/∂(dΓ_b/dt)`, one column per unknown (N s²/m²).
    pub bound_rate: DMatrix<f64>,
    /// `∂L/∂ζ_w` for the wake vertices behind the first row, columns as
    /// [`super::NonPenetration::wake_geometry`] (N/m).
    pub wake_geometry: DMatrix<f64>,
    /// The loads at the equilibrium, `L₀` (N, N m).
    pub value: Vec<f64>,
}

/// One bound edge at the equilibrium.
struct Edge {
    /// Ring-grid flat indices of its ends (rows `0..=M`).
    ends: [usize; 2],
    /// Its vertex rows and columns `(i0, c0, i1, c1)`.
    topology: (usize, usize, usize, usize),
    /// `b − a` (m).
    length: Vector3<f64>,
    /// `V_air + V_ind − V_body` at the midpoint (m/s).
    velocity: Vector3<f64>,
    /// `∂(V_air + V_ind)/∂x` at the midpoint (1/s).
    gradient: Matrix3<f64>,
    /// The circulation the edge carries (m²/s).
    circulation: f64,
}

/// What the edges' pass over the segments gives besides the edges themselves: the load
/// derivatives through the induced velocity at the midpoints, with respect to every grid
/// vertex whose derivative is wanted (the segments' ends) and every ring circulation.
/// Edge e's force depends on its midpoint velocity through `δf_e = −ρ Γ_e [l_e×] δV`,
/// half to each end; with `D` the stacked velocity Jacobians of the edges (`3E × 3 V`) and
/// `U` their unit-ring velocities (`3E × rings`), the blocks are `B D` and `B U`, B the
/// station rows of `−½ ρ Γ_e [l_e×]` and of its moment about the station's point.
struct Induced {
    vertices: DMatrix<f64>,
    rings: DMatrix<f64>,
}

/// Linearise the station loads about the equilibrium `inputs` (undeflected, no gust) with
/// the circulations and wake of `state` (dΓ/dt = 0 there, e.g. [`UvlmState::from_steady`]).
/// With a frozen `wake`, `wake_geometry` has no columns.
pub fn linearise_station_loads(
    lat: &Lattice,
    state: &UvlmState,
    inputs: &Inputs<'_>,
    settings: &UvlmSettings,
    wake: WakeGeometry,
) -> Result<StationLoads, LinearError> {
    let frozen = Frozen::new(lat, state, inputs, settings, wake)?;
    let arms = moment_arms(lat, &frozen, inputs.reference_points);
    let (edges, induced) = bound_edges(lat, state, &frozen, inputs, settings, &arms);
    let mut acc = Accumulator::new(lat, state, &frozen, arms);
    let movable = 3 * frozen.movable;
    acc.ring += induced.vertices.columns(0, movable);
    acc.rings += induced.rings;
    let wake_geometry = induced.vertices.columns(movable, induced.vertices.ncols() - movable).into_owned();
    for e in &edges {
        acc.joukowski(lat, e, settings.rho_kg_m3);
    }
    acc.unsteady(lat, &frozen, settings.rho_kg_m3);
    acc.resultant_arms(&frozen);
    let d_pos = ring_to_surface(lat, &acc.ring);
    let d_vel = ring_to_surface(lat, &acc.ring_velocity);
    let (deflection, deflection_rate) = deflection_columns(lat, inputs.surface, &d_pos, &d_vel);
    let bound = rings_to_unknowns(lat, &acc.rings);
    Ok(StationLoads {
        surface: expanded_to_stations(lat, &d_pos),
        surface_velocity: expanded_to_stations(lat, &d_vel),
        deflection,
        deflection_rate,
        reference_points: acc.reference,
        bound,
        wake: acc
            .rings
            .columns(lat.m * lat.n_panel_columns(), state.n_wake * lat.n_panel_columns())
            .into_owned(),
        bound_rate: acc.rate,
        wake_geometry,
        value: acc.value,
    })
}

/// The bound edges with the field at their midpoints, and what the induced velocity there
/// gives ([`Induced`]): one pass over every segment per midpoint (less the edge's sliver
/// partner, as the nonlinear forces), each kernel evaluated with unit circulation, in
/// parallel over the edges.
fn bound_edges(
    lat: &Lattice,
    state: &UvlmState,
    frozen: &Frozen,
    inputs: &Inputs<'_>,
    settings: &UvlmSettings,
    arms: &[(usize, Matrix3<f64>)],
) -> (Vec<Edge>, Induced) {
    let (m, nc) = (lat.m, lat.n_panel_columns());
    let mut topology = Vec::new();
    for_each_bound_edge(m, nc, |i0, c0, i1, c1| topology.push((i0, c0, i1, c1)));
    let rings = (lat.m + state.n_wake) * nc;
    let field =
        |t: &(usize, usize, usize, usize)| edge_field(lat, state, frozen, inputs, settings, rings, *t);
    let fields: Vec<(Edge, Option<EdgeSensitivity>)> = if settings.parallel {
        topology.par_iter().map(field).collect()
    } else {
        topology.iter().map(field).collect()
    };
    let rows = 6 * lat.n_stations;
    // Transposed while accumulating, so that each load row is a contiguous column.
    let mut vertices = DMatrix::zeros(3 * frozen.derived, rows);
    let mut ring_columns = DMatrix::zeros(rings, rows);
    let mut edges = Vec::with_capacity(fields.len());
    for (edge, sensitivity) in fields {
        if let Some(sens) = sensitivity {
            let to_force = edge.length.cross_matrix() * (-0.5 * settings.rho_kg_m3 * edge.circulation);
            for v in edge.ends {
                let (j, arm) = &arms[v];
                let to_moment = arm * to_force;
                for d in 0..3 {
                    let (f, mo) = (to_force.row(d).into_owned(), to_moment.row(d).into_owned());
                    add_rows(&mut vertices, [6 * j + d, 6 * j + 3 + d], [&f, &mo], &sens.vertices);
                    add_rows(&mut ring_columns, [6 * j + d, 6 * j + 3 + d], [&f, &mo], &sens.rings);
                }
            }
        }
        edges.push(edge);
    }
    (edges, Induced { vertices: vertices.transpose(), rings: ring_columns.transpose() })
}

/// Load rows `rows = [force, moment]` (columns of the transposed block `mat`) gain
/// `Σ_k f_k x_k` and `Σ_k m_k x_k` for the three rows `x` (the station rows of `B` times
/// `D` or `U`, see [`Induced`]).
fn add_rows(mat: &mut DMatrix<f64>, rows: [usize; 2], [f, m]: [&RowVector3<f64>; 2], x: &[Vec<f64>; 3]) {
    let len = mat.nrows();
    let data = mat.as_mut_slice();
    for (row, w) in rows.into_iter().zip([f, m]) {
        let out = &mut data[row * len..(row + 1) * len];
        for (((o, x0), x1), x2) in out.iter_mut().zip(&x[0][..len]).zip(&x[1][..len]).zip(&x[2][..len]) {
            *o += w[0] * x0 + w[1] * x1 + w[2] * x2;
        }
    }
}

/// How the induced velocity at an edge midpoint changes: rows `d` of `∂V_ind/∂r` for every
/// derived vertex (`3 r + c`) and of the unit-circulation velocity of every ring.
struct EdgeSensitivity {
    vertices: [Vec<f64>; 3],
    rings: [Vec<f64>; 3],
}

/// One bound edge `t = (i0, c0, i1, c1)`: its field at the midpoint and, when it carries
/// circulation, its [`EdgeSensitivity`] over `rings` ring columns.
fn edge_field(
    lat: &Lattice,
    state: &UvlmState,
    frozen: &Frozen,
    inputs: &Inputs<'_>,
    settings: &UvlmSettings,
    rings: usize,
    (i0, c0, i1, c1): (usize, usize, usize, usize),
) -> (Edge, Option<EdgeSensitivity>) {
    let (m, nc, nvc) = (lat.m, lat.n_panel_columns(), lat.columns.len());
    let delta2 = settings.core_radius_m * settings.core_radius_m;
    let geo = &frozen.geo;
    let ends = [i0 * nvc + c0, i1 * nvc + c1];
    let (a, b) = (geo.ring[ends[0]], geo.ring[ends[1]]);
    let (mid, length) = ((a + b) * 0.5, b - a);
    let partner = sliver_partner(lat, (i0, c0, i1, c1));
    let mut circulation = 0.0;
    for_each_adjacent_ring(m, nc, (i0, c0, i1, c1), |ring, _, w| {
        circulation += w * ring_circulation(lat, state, ring);
    });
    let mut sens = (circulation != 0.0).then(|| EdgeSensitivity {
        vertices: std::array::from_fn(|_| vec![0.0; 3 * frozen.derived]),
        rings: std::array::from_fn(|_| vec![0.0; rings]),
    });
    let mut induced = Vector3::zeros();
    let mut gradient = -inputs.frame_angular_velocity.cross_matrix();
    for seg in frozen.edges.iter().filter(|s| partner != Some(s.ends)) {
        let [ia, ib] = seg.ends;
        let (a, b) = (frozen.vertex(ia), frozen.vertex(ib));
        let moving_ends = sens.is_some() && seg.net != 0.0 && ia.min(ib) < frozen.derived;
        let unit_velocity = if moving_ends {
            let unit = segment_jacobian(&mid, &a, &b, FRAC_1_4PI, delta2);
            gradient += unit.d_target() * seg.net;
            let sens = sens.as_mut().expect("moving ends need the sensitivity");
            for (k, jac) in [(ia, unit.d_start()), (ib, unit.d_end())] {
                if k < frozen.derived {
                    for (d, row) in sens.vertices.iter_mut().enumerate() {
                        for c in 0..3 {
                            row[3 * k + c] += jac[(d, c)] * seg.net;
                        }
                    }
                }
            }
            unit.velocity
        } else if seg.net != 0.0 {
            let (unit, unit_gradient) = segment_gradient(&mid, &a, &b, FRAC_1_4PI, delta2);
            gradient += unit_gradient * seg.net;
            unit
        } else {
            // No net circulation (e.g. the spanwise segments of a steady wake): only the
            // rings' unit velocities need it.
            Vector3::from(segment_velocity(mid.into(), a.into(), b.into(), FRAC_1_4PI, delta2))
        };
        induced += unit_velocity * seg.net;
        let Some(sens) = sens.as_mut() else { continue };
        for (ring, sign) in seg.rings.into_iter().flatten() {
            for (d, row) in sens.rings.iter_mut().enumerate() {
                row[ring] += unit_velocity[d] * sign;
            }
        }
    }
    let body = (geo.ring_vel[ends[0]] + geo.ring_vel[ends[1]]) * 0.5;
    let velocity = inputs.air_no_gust(&mid) + induced - body;
    (Edge { ends, topology: (i0, c0, i1, c1), length, velocity, gradient, circulation }, sens)
}

/// The circulation of an adjacent ring at the equilibrium (m²/s).
fn ring_circulation(lat: &Lattice, state: &UvlmState, ring: AdjacentRing) -> f64 {
    state.gamma[ring_index(lat, ring)]
}

/// The column of an adjacent ring among the ring circulations (bound rings `i C + pc`, then
/// wake rings; the first wake ring of column pc is `M C + pc`).
fn ring_index(lat: &Lattice, ring: AdjacentRing) -> usize {
    let nc = lat.n_panel_columns();
    match ring {
        AdjacentRing::Bound(i, pc) => i * nc + pc,
        AdjacentRing::FirstWake(pc) => lat.m * nc + pc,
    }
}

/// For a chordwise bound edge on either side of an inactive (sliver) column, the flat grid
/// indices `[a, b]` of the other edge of that column, whose induced velocity the nonlinear
/// forces leave out (`uvlm::forces`, `remove_sliver_pair_interaction`).
fn sliver_partner(lat: &Lattice, (i0, c0, i1, c1): (usize, usize, usize, usize)) -> Option<[usize; 2]> {
    if i0 == i1 || c0 != c1 {
        return None;
    }
    let nvc = lat.columns.len();
    let sliver = |pc: usize| lat.panel_interval.get(pc).is_some_and(|iv| iv.is_none());
    let other = if c0 < lat.n_panel_columns() && sliver(c0) {
        c0 + 1
    } else if c0 > 0 && sliver(c0 - 1) {
        c0 - 1
    } else {
        return None;
    };
    Some([i0 * nvc + other, (i0 + 1) * nvc + other])
}

/// For each ring vertex of rows `0..=M`: its station j and `[(r_v − x_j)×]` (m).
fn moment_arms(
    lat: &Lattice,
    frozen: &Frozen,
    reference_points: &[Vector3<f64>],
) -> Vec<(usize, Matrix3<f64>)> {
    let nvc = lat.columns.len();
    (0..frozen.movable)
        .map(|v| {
            let j = lat.columns[v % nvc].station;
            (j, (frozen.geo.ring[v] - reference_points[j]).cross_matrix())
        })
        .collect()
}

/// The derivative blocks being accumulated, with respect to the ring vertices (rows
/// `0..=M`), their velocities, the ring circulations (bound then wake), the unknowns' rates
/// and the reference points.
struct Accumulator {
    ring: DMatrix<f64>,
    ring_velocity: DMatrix<f64>,
    rings: DMatrix<f64>,
    rate: DMatrix<f64>,
    reference: DMatrix<f64>,
    /// Equilibrium force on each ring vertex (N).
    vertex_force: Vec<Vector3<f64>>,
    /// For each ring vertex: its station and `[(r_v − x_j)×]` (m).
    arms: Vec<(usize, Matrix3<f64>)>,
    value: Vec<f64>,
}

impl Accumulator {
    fn new(lat: &Lattice, state: &UvlmState, frozen: &Frozen, arms: Vec<(usize, Matrix3<f64>)>) -> Self {
        let (ns, nc) = (lat.n_stations, lat.n_panel_columns());
        let rows = 6 * ns;
        Self {
            ring: DMatrix::zeros(rows, 3 * frozen.movable),
            ring_velocity: DMatrix::zeros(rows, 3 * frozen.movable),
            rings: DMatrix::zeros(rows, (lat.m + state.n_wake) * nc),
            rate: DMatrix::zeros(rows, lat.n_active()),
            reference: DMatrix::zeros(rows, 3 * ns),
            vertex_force: vec![Vector3::zeros(); frozen.movable],
            arms,
            value: vec![0.0; rows],
        }
    }

    /// Add `½ δf` to each end vertex of `ends` for the 3 × 3 block `b` (`δf = b δy`) of the
    /// input columns `col..col + 3` of `mat`: station force rows and moment rows (`arm δf`).
    fn to_ends(
        arms: &[(usize, Matrix3<f64>)],
        mat: &mut DMatrix<f64>,
        ends: [usize; 2],
        col: usize,
        b: &Matrix3<f64>,
    ) {
        for v in ends {
            let (j, arm) = &arms[v];
            add_block(mat, 6 * *j, col, &(b * 0.5));
            add_block(mat, 6 * *j + 3, col, &(arm * b * 0.5));
        }
    }

    /// `δf` added to vertex v for the single input column `col`.
    fn to_vertex(
        arms: &[(usize, Matrix3<f64>)],
        mat: &mut DMatrix<f64>,
        v: usize,
        col: usize,
        df: &Vector3<f64>,
    ) {
        let (j, arm) = &arms[v];
        let dm = arm * df;
        for d in 0..3 {
            mat[(6 * j + d, col)] += df[d];
            mat[(6 * j + 3 + d, col)] += dm[d];
        }
    }

    /// The Joukowski force of edge `e` and its derivatives through the edge vector, the
    /// midpoint, the body velocity and the edge circulation (those through the induced
    /// velocity's sources and circulations come from [`bound_edges`]).
    fn joukowski(&mut self, lat: &Lattice, e: &Edge, rho: f64) {
        let (l, v, g) = (e.length, e.velocity, e.circulation);
        let force = v.cross(&l) * (rho * g);
        for k in e.ends {
            self.vertex_force[k] += force * 0.5;
        }
        let l_cross = l.cross_matrix();
        // Edge vector: ρ Γ [V×] (δb − δa).
        let dl = v.cross_matrix() * (rho * g);
        Self::to_ends(&self.arms, &mut self.ring, e.ends, 3 * e.ends[1], &dl);
        Self::to_ends(&self.arms, &mut self.ring, e.ends, 3 * e.ends[0], &(-dl));
        // Midpoint: −ρ Γ [l×] G ½ (δa + δb); the same for the ring velocities with −½ I.
        let dmid = -(l_cross * e.gradient) * (0.5 * rho * g);
        let dvel = l_cross * (0.5 * rho * g);
        for k in e.ends {
            Self::to_ends(&self.arms, &mut self.ring, e.ends, 3 * k, &dmid);
            Self::to_ends(&self.arms, &mut self.ring_velocity, e.ends, 3 * k, &dvel);
        }
        // The edge circulation: ρ (V × l) w per adjacent ring.
        let (m, nc) = (lat.m, lat.n_panel_columns());
        for_each_adjacent_ring(m, nc, e.topology, |ring, _, w| {
            let df = v.cross(&l) * (rho * w);
            let col = ring_index(lat, ring);
            for k in e.ends {
                Self::to_vertex(&self.arms, &mut self.rings, k, col, &(df * 0.5));
            }
        });
    }

    /// The unsteady term's rate derivative, `½ ρ d_u` a quarter to each ring vertex of the
    /// panel (its geometric derivative, `½ ρ (dΓ/dt) ∂d/∂S`, vanishes at an equilibrium).
    fn unsteady(&mut self, lat: &Lattice, frozen: &Frozen, rho: f64) {
        let nvc = lat.columns.len();
        let geo = &frozen.geo;
        for i in 0..lat.m {
            for pc in 0..lat.n_panel_columns() {
                let Some(u) = lat.unknown(i, pc) else { continue };
                let corners = panel_corners(i, pc, nvc);
                let p = corners.map(|k| geo.surface[k]);
                let d = (p[3] - p[0]).cross(&(p[1] - p[2]));
                for k in corners {
                    Self::to_vertex(&self.arms, &mut self.rate, k, u, &(d * (0.125 * rho)));
                }
            }
        }
    }

    /// The moment arms' own change: `δM_j += δr_v × f_v − δx_j × f_v` for the equilibrium
    /// vertex forces, and the loads at the equilibrium.
    fn resultant_arms(&mut self, frozen: &Frozen) {
        for v in 0..frozen.movable {
            let (j, arm) = self.arms[v];
            let f = self.vertex_force[v];
            let fx = f.cross_matrix();
            add_block(&mut self.ring, 6 * j + 3, 3 * v, &(-fx));
            add_block(&mut self.reference, 6 * j + 3, 3 * j, &fx);
            let moment = arm * f;
            for d in 0..3 {
                self.value[6 * j + d] += f[d];
                self.value[6 * j + 3 + d] += moment[d];
            }
        }
    }
}

/// Columns with respect to the bound ring circulations carried to the unknowns through the
/// column weights (a sliver's ring carries the mean of its neighbours).
fn rings_to_unknowns(lat: &Lattice, rings: &DMatrix<f64>) -> DMatrix<f64> {
    let (nc, na) = (lat.n_panel_columns(), lat.n_active_cols);
    let mut out = DMatrix::zeros(rings.nrows(), lat.n_active());
    for i in 0..lat.m {
        for pc in 0..nc {
            for (k, w) in lat.col_weights[pc] {
                if w != 0.0 {
                    out.column_mut(i * na + k).axpy(w, &rings.column(i * nc + pc), 1.0);
                }
            }
        }
    }
    out
}
