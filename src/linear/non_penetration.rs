//! The non-penetration condition of one unsteady step, linearised about an equilibrium.
//!
//! The step solves `R = 0` with the residual at every collocation point `x_u` (unit normal
//! `n_u`, m and –)
//!
//! ```text
//! R_u = Σ_rings Γ_q v_q(x_u)·n_u + (V_air(x_u) − V_body,u)·n_u        (m/s),
//! ```
//!
//! the sum running over the bound rings (circulations Γ_b, the unknowns) and the wake rings
//! (Γ_w). About an equilibrium (ζ₀, Γ₀) the exact first-order change is
//!
//! ```text
//! δR = A δΓ_b + A_w δΓ_w + R_ζ δζ + R_ζ̇ δζ̇ + R_β δβ + R_β̇ δβ̇ + R_w δζ_w,
//! ```
//!
//! with ζ the undeflected surface vertices at the stations (`Inputs::surface`), β the
//! control-surface deflections. `R_ζ` collects the motion of the bound and first-wake ring
//! vertices (the segments' end points, `∂(A Γ₀)/∂ζ`), of the collocation points (the
//! gradient of the induced and air velocity there) and of the normals (the total relative
//! velocity times `∂n/∂ζ`). The wake's first vertex row `M` follows the trailing edge (it
//! is part of ζ); `ζ_w` are the wake vertices behind it, which a prescribed wake convects
//! from the trailing edge's past positions (a frozen-wake model drops `R_w δζ_w`). It needs
//! an undeflected equilibrium (β₀ = 0), where a deflection rotates the vertices behind the
//! hinge by `δβ a × (p − h)`.

use nalgebra::{DMatrix, Matrix3, Vector3};
use rayon::prelude::*;

use super::geometry::{
    COLLOCATION_WEIGHTS, Frozen, deflection_columns, expanded_to_stations, normal_vector_blocks,
    panel_corners, ring_to_surface,
};
use super::kernel::{segment_gradient, segment_jacobian};
use super::{LinearError, WakeGeometry};
use crate::uvlm::aic::assemble;
use crate::uvlm::biot_savart::{FRAC_1_4PI, Targets, normal_influence};
use crate::uvlm::{Inputs, Lattice, UvlmSettings, UvlmState};

/// The blocks of `δR` (see the module documentation). Rows are the unknowns (active
/// panels, `Lattice::unknown` order); surface columns are `3 (i (N + 1) + j) + d` for
/// chordwise vertex `i`, station `j` and axis `d` of `Inputs::surface`.
#[derive(Debug, Clone)]
pub struct NonPenetration {
    /// `∂R/∂Γ_b`: the influence matrix A (1/m).
    pub aic: DMatrix<f64>,
    /// `∂R/∂Γ_w`, one column per wake ring `r C + j` (wake row r, ring column j) (1/m).
    pub wake_aic: DMatrix<f64>,
    /// `∂R/∂ζ` (1/s).
    pub surface: DMatrix<f64>,
    /// `∂R/∂ζ̇` (–).
    pub surface_velocity: DMatrix<f64>,
    /// `∂R/∂β`, one column per control surface (m/s per rad).
    pub deflection: DMatrix<f64>,
    /// `∂R/∂β̇` (m per rad).
    pub deflection_rate: DMatrix<f64>,
    /// `∂R/∂ζ_w` for the wake vertices behind the first row, columns `3 (r (C + 1) + c) + d`
    /// for vertex c of grid row `M + 1 + r` (1/s).
    pub wake_geometry: DMatrix<f64>,
    /// The collocation points (m) and unit normals, for external velocity inputs: a gust
    /// velocity `u` at `x_u` adds `u · n_u` to `R_u`.
    pub collocation: Vec<(Vector3<f64>, Vector3<f64>)>,
}

/// Linearise the non-penetration condition about the equilibrium `inputs` (undeflected
/// surfaces, no gust) with the circulations and wake of `state` (its grid rows `M + 1 …`
/// and ring circulations; e.g. [`UvlmState::from_steady`]). With a frozen `wake`,
/// `wake_geometry` has no columns.
pub fn linearise_non_penetration(
    lat: &Lattice,
    state: &UvlmState,
    inputs: &Inputs<'_>,
    settings: &UvlmSettings,
    wake: WakeGeometry,
) -> Result<NonPenetration, LinearError> {
    let frozen = Frozen::new(lat, state, inputs, settings, wake)?;
    let n = lat.n_active();
    let mut a = vec![0.0; n * n];
    assemble(lat, &frozen.geo, &frozen.grid, lat.m, settings.core_radius_m, settings.parallel, &mut a);
    let fields = collocation_fields(lat, &frozen, inputs, settings);
    let (d_pos, d_vel) = expanded_surface_blocks(lat, &frozen, &fields);
    let wake_vertices = 3 * (frozen.derived - frozen.movable);
    let wake_geometry =
        DMatrix::from_fn(n, wake_vertices, |u, k| fields[u].ring_vertices[3 * frozen.movable + k]);
    let (deflection, deflection_rate) = deflection_columns(lat, inputs.surface, &d_pos, &d_vel);
    let geo = &frozen.geo;
    Ok(NonPenetration {
        aic: DMatrix::from_vec(n, n, a),
        wake_aic: wake_influence(lat, state, &frozen, settings),
        surface: expanded_to_stations(lat, &d_pos),
        surface_velocity: expanded_to_stations(lat, &d_vel),
        deflection,
        deflection_rate,
        wake_geometry,
        collocation: (0..n).map(|u| (geo.colloc(u), geo.normal[u])).collect(),
    })
}

/// The induced field at one collocation point.
struct CollocationField {
    /// Total air velocity relative to the panel, `V_air + V_ind − V_body` (m/s).
    relative_velocity: Vector3<f64>,
    /// `∂(V_air + V_ind)/∂x` at the point (1/s).
    gradient: Matrix3<f64>,
    /// `n_uᵀ ∂V_ind/∂r` for every vertex r of the grid whose derivatives are wanted
    /// ([`Frozen::derived`]), `3 r + d` (the segments' end-point dependence, 1/s).
    ring_vertices: Vec<f64>,
}

/// For each unknown: the velocity, its gradient and the end-point derivatives of every
/// segment of the bound and wake rings (Γ₀), in parallel over the collocation points.
fn collocation_fields(
    lat: &Lattice,
    frozen: &Frozen,
    inputs: &Inputs<'_>,
    settings: &UvlmSettings,
) -> Vec<CollocationField> {
    let delta2 = settings.core_radius_m * settings.core_radius_m;
    let air_gradient = -inputs.frame_angular_velocity.cross_matrix();
    let geo = &frozen.geo;
    let field = |u: usize| {
        let (x, nrm) = (geo.colloc(u), geo.normal[u]);
        let mut induced = Vector3::zeros();
        let mut gradient = air_gradient;
        let mut ring_vertices = vec![0.0; 3 * frozen.derived];
        let mut add = |k: usize, d: Matrix3<f64>| {
            if k >= frozen.derived {
                return;
            }
            let row = nrm.transpose() * d;
            for c in 0..3 {
                ring_vertices[3 * k + c] += row[c];
            }
        };
        for seg in frozen.edges.iter().filter(|s| s.net != 0.0) {
            let [ia, ib] = seg.ends;
            let (a, b, g) = (frozen.vertex(ia), frozen.vertex(ib), seg.net * FRAC_1_4PI);
            if ia.min(ib) < frozen.derived {
                let j = segment_jacobian(&x, &a, &b, g, delta2);
                induced += j.velocity;
                gradient += j.d_target();
                add(ia, j.d_start());
                add(ib, j.d_end());
            } else {
                let (v, grad) = segment_gradient(&x, &a, &b, g, delta2);
                induced += v;
                gradient += grad;
            }
        }
        let relative_velocity = inputs.air_no_gust(&x) + induced - geo.colloc_vel[u];
        CollocationField { relative_velocity, gradient, ring_vertices }
    };
    let n = lat.n_active();
    if settings.parallel { (0..n).into_par_iter().map(field).collect() } else { (0..n).map(field).collect() }
}

/// `∂R/∂S` and `∂R/∂Ṡ` with respect to the column-expanded surface vertices S: the ring
/// vertices (carried to S by [`ring_to_surface`]), the collocation point and the normal
/// (`δn = (I − n nᵀ) δd / |d|`, [`normal_vector_blocks`]).
fn expanded_surface_blocks(
    lat: &Lattice,
    frozen: &Frozen,
    fields: &[CollocationField],
) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, nvc) = (lat.n_active(), lat.columns.len());
    let geo = &frozen.geo;
    let d_ring = DMatrix::from_fn(n, 3 * frozen.movable, |u, k| fields[u].ring_vertices[k]);
    let mut d_pos = ring_to_surface(lat, &d_ring);
    let mut d_vel = DMatrix::zeros(n, 3 * frozen.movable);
    for i in 0..lat.m {
        for pc in 0..lat.n_panel_columns() {
            let Some(u) = lat.unknown(i, pc) else { continue };
            let corners = panel_corners(i, pc, nvc);
            let p = corners.map(|k| geo.surface[k]);
            let (nrm, field) = (geo.normal[u], &fields[u]);
            let d = (p[3] - p[0]).cross(&(p[1] - p[2])).norm();
            let v = field.relative_velocity;
            let w = if d > 0.0 { (v - nrm * nrm.dot(&v)) / d } else { Vector3::zeros() };
            let to_point = nrm.transpose() * field.gradient;
            for ((&k, weight), block) in corners.iter().zip(COLLOCATION_WEIGHTS).zip(normal_vector_blocks(p))
            {
                let row = to_point * weight + w.transpose() * block;
                for c in 0..3 {
                    d_pos[(u, 3 * k + c)] += row[c];
                    d_vel[(u, 3 * k + c)] -= nrm[c] * weight;
                }
            }
        }
    }
    (d_pos, d_vel)
}

/// `∂R/∂Γ_w`: the normal velocity at every collocation point of each wake ring (grid rows
/// `M + r … M + r + 1`) with unit circulation (1/m).
fn wake_influence(
    lat: &Lattice,
    state: &UvlmState,
    frozen: &Frozen,
    settings: &UvlmSettings,
) -> DMatrix<f64> {
    let (m, nc, n) = (lat.m, lat.n_panel_columns(), lat.n_active());
    let (geo, grid) = (&frozen.geo, &frozen.grid);
    let x = Targets { x: &geo.cx, y: &geo.cy, z: &geo.cz };
    let nrm = Targets { x: &geo.nx, y: &geo.ny, z: &geo.nz };
    let column = |(q, col): (usize, &mut [f64])| {
        let (r, j) = (m + q / nc, q % nc);
        let v = [grid.get(r, j), grid.get(r, j + 1), grid.get(r + 1, j + 1), grid.get(r + 1, j)];
        for leg in 0..4 {
            normal_influence(x, nrm, v[leg], v[(leg + 1) % 4], 1.0, settings.core_radius_m, col);
        }
    };
    let mut w = vec![0.0; n * state.n_wake * nc];
    if settings.parallel {
        w.par_chunks_mut(n).enumerate().for_each(column);
    } else {
        w.chunks_mut(n).enumerate().for_each(column);
    }
    DMatrix::from_vec(n, state.n_wake * nc, w)
}
