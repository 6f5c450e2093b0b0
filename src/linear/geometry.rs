//! The frozen lattice of a linearisation and the linear maps between its vertex sets.
//!
//! Three vertex sets carry derivatives: the undeflected surface vertices at the stations ζ
//! (`Inputs::surface`, `(M + 1) × (N + 1)`), the column-expanded surface S
//! (`BoundGeometry::surface`, `(M + 1) × (C + 1)`, a copy of ζ at β = 0 with the vertices
//! behind a hinge rotated by β) and the ring vertices r (rows `0..=M` of the ring grid,
//! `r_i = S_i + ¼ (S_{i+1} − S_i)`, `r_M = S_{M−1} + 1¼ (S_M − S_{M−1})`). Derivative
//! blocks are dense matrices whose columns are `3 k + d` for vertex `k` and axis `d`; the
//! functions here carry them from r to S and from S to ζ and β. The wake's vertices behind
//! its first row carry derivatives of their own (the wake-geometry blocks).

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::{LinearError, WakeGeometry};
use crate::uvlm::control_surface::hinge_point_and_axis;
use crate::uvlm::edges::{AdjacentRings, for_each_edge};
use crate::uvlm::panels::{BoundGeometry, VertexGrid};
use crate::uvlm::{Inputs, Lattice, UvlmSettings, UvlmState};

/// Weights of a panel's corners `[p00, p01, p10, p11]` (front edge left and right, back
/// edge left and right) in its collocation point, three quarters of the chord, mid-span.
pub const COLLOCATION_WEIGHTS: [f64; 4] = [0.125, 0.125, 0.375, 0.375];

/// One vortex segment of the ring grid.
#[derive(Debug, Clone, Copy)]
pub struct Segment {
    /// Flat grid indices of its ends `a → b`.
    pub ends: [usize; 2],
    /// Its net circulation at the equilibrium (m²/s).
    pub net: f64,
    /// The rings it borders, `(ring index, sign)`: bound rings `i C + pc`, then wake rings.
    pub rings: AdjacentRings,
}

/// The lattice at the equilibrium and its wake (grid, segments, circulations).
pub struct Frozen {
    /// Bound geometry at the equilibrium.
    pub geo: BoundGeometry,
    /// Ring grid: rows `0..=M` from the bound geometry, wake rows from the state (m).
    pub grid: VertexGrid,
    /// Every vortex segment of the bound and wake rings (once each, zero net circulations
    /// included, for the derivatives with respect to the circulations).
    pub edges: Vec<Segment>,
    /// Ring vertices that move with the surface: flat indices below this (rows `0..=M`).
    pub movable: usize,
    /// Vertices whose derivatives are wanted: with a convected wake geometry every vertex in
    /// use (rows `0..=M + n_wake`; those from `movable` on are the wake's, rows `M + 1 …`,
    /// which a prescribed wake convects from the trailing edge's past positions), with a
    /// frozen one `movable`.
    pub derived: usize,
}

impl Frozen {
    /// The lattice of `inputs` (undeflected, no gust) with the wake and circulations of
    /// `state`; derivatives with respect to the wake vertices only when `wake` is convected.
    pub fn new(
        lat: &Lattice,
        state: &UvlmState,
        inputs: &Inputs<'_>,
        settings: &UvlmSettings,
        wake: WakeGeometry,
    ) -> Result<Self, LinearError> {
        inputs.check(lat)?;
        settings.validate()?;
        if inputs.deflection.iter().chain(inputs.deflection_rate).any(|b| *b != 0.0) {
            return Err(LinearError::DeflectedEquilibrium);
        }
        let mut geo = BoundGeometry::new(lat);
        geo.update(lat, inputs.surface, inputs.surface_velocity, inputs.deflection, inputs.deflection_rate);
        let mut grid = state.grid.clone();
        grid.set_leading_rows(&geo.ring);
        let mut edges = Vec::new();
        for_each_edge(grid.cols, 0, lat.m + state.n_wake, &state.gamma, false, |a, b, net, rings| {
            edges.push(Segment { ends: [a, b], net, rings })
        });
        let movable = (lat.m + 1) * grid.cols;
        let derived = match wake {
            WakeGeometry::Convected => (lat.m + 1 + state.n_wake) * grid.cols,
            WakeGeometry::Frozen => movable,
        };
        Ok(Self { geo, grid, edges, movable, derived })
    }

    /// Grid vertex `k` (flat index, m).
    #[inline]
    pub fn vertex(&self, k: usize) -> Vector3<f64> {
        Vector3::new(self.grid.x[k], self.grid.y[k], self.grid.z[k])
    }
}

/// `∂d/∂p` for the panel normal vector `d = (p11 − p00) × (p01 − p10)` (m²), one 3 × 3 block
/// per corner `[p00, p01, p10, p11]` (m): with `e1 = p11 − p00`, `e2 = p01 − p10`,
/// `δd = −[e2×](δp11 − δp00) + [e1×](δp01 − δp10)`. The unit normal is `n = d/|d|`, the area
/// `|d|/2`, so `δn = (I − n nᵀ) δd / |d|` and `δ(A n) = δd / 2`.
pub fn normal_vector_blocks([p00, p01, p10, p11]: [Vector3<f64>; 4]) -> [Matrix3<f64>; 4] {
    let (e1, e2) = ((p11 - p00).cross_matrix(), (p01 - p10).cross_matrix());
    [e2, e1, -e1, -e2]
}

/// Flat vertex indices of the corners `[p00, p01, p10, p11]` of panel `(i, pc)` in a
/// row-major grid with `cols` vertex columns.
pub fn panel_corners(i: usize, pc: usize, cols: usize) -> [usize; 4] {
    [i * cols + pc, i * cols + pc + 1, (i + 1) * cols + pc, (i + 1) * cols + pc + 1]
}

/// Columns with respect to the ring vertices (rows `0..=M`) carried to the column-expanded
/// surface vertices: `∂/∂S = ∂/∂r · ∂r/∂S`.
pub fn ring_to_surface(lat: &Lattice, d_ring: &DMatrix<f64>) -> DMatrix<f64> {
    let (m, nvc) = (lat.m, lat.columns.len());
    let mut out = DMatrix::zeros(d_ring.nrows(), d_ring.ncols());
    for c in 0..nvc {
        for i in 0..=m {
            let (i0, i1, f) = if i < m { (i, i + 1, 0.25) } else { (m - 1, m, 1.25) };
            for d in 0..3 {
                let src = d_ring.column(3 * (i * nvc + c) + d).into_owned();
                out.column_mut(3 * (i0 * nvc + c) + d).axpy(1.0 - f, &src, 1.0);
                out.column_mut(3 * (i1 * nvc + c) + d).axpy(f, &src, 1.0);
            }
        }
    }
    out
}

/// Columns with respect to the column-expanded surface vertices summed onto the station
/// vertices they copy (`VertexColumn::station`): `3 (M + 1)(N + 1)` columns.
pub fn expanded_to_stations(lat: &Lattice, d_expanded: &DMatrix<f64>) -> DMatrix<f64> {
    let (m, nvc, ns) = (lat.m, lat.columns.len(), lat.n_stations);
    let mut out = DMatrix::zeros(d_expanded.nrows(), 3 * (m + 1) * ns);
    for i in 0..=m {
        for (c, col) in lat.columns.iter().enumerate() {
            for d in 0..3 {
                let src = d_expanded.column(3 * (i * nvc + c) + d);
                out.column_mut(3 * (i * ns + col.station) + d).axpy(1.0, &src, 1.0);
            }
        }
    }
    out
}

/// Derivatives with respect to the deflections β and their rates β̇ at β = 0, from those
/// with respect to the expanded surface positions `d_pos` and velocities `d_vel`: the
/// vertices of a surface's columns behind its hinge row move by `δβ a × (S − h)` and their
/// velocities by `δβ̇ a × (S − h)`, hinge point `h` and axis `a` from the undeflected
/// station grid (`uvlm::control_surface`). One column per control surface each.
pub fn deflection_columns(
    lat: &Lattice,
    station_surface: &[Vector3<f64>],
    d_pos: &DMatrix<f64>,
    d_vel: &DMatrix<f64>,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let (nvc, ncs, rows) = (lat.columns.len(), lat.control_surfaces.len(), d_pos.nrows());
    let (mut pos, mut vel) = (DMatrix::zeros(rows, ncs), DMatrix::zeros(rows, ncs));
    for (c, col) in lat.columns.iter().enumerate() {
        let Some(k) = col.surface else { continue };
        let h_row = lat.hinge_rows[k];
        let (h, axis) = hinge_point_and_axis(lat, station_surface, h_row, col.station);
        for i in (h_row + 1)..=lat.m {
            let t = axis.cross(&(station_surface[i * lat.n_stations + col.station] - h));
            let first = 3 * (i * nvc + c);
            pos.column_mut(k).gemv(1.0, &d_pos.columns(first, 3), &t, 1.0);
            vel.column_mut(k).gemv(1.0, &d_vel.columns(first, 3), &t, 1.0);
        }
    }
    (pos, vel)
}

/// Add the 3 × 3 block `b` to `mat` at rows `row..row + 3`, columns `col..col + 3`.
#[inline]
pub fn add_block(mat: &mut DMatrix<f64>, row: usize, col: usize, b: &Matrix3<f64>) {
    let mut view = mat.fixed_view_mut::<3, 3>(row, col);
    view += b;
}

/// The trailing-edge ring row (grid row M, `r_M = S_{M−1} + 1¼ (S_M − S_{M−1})` per expanded
/// column c, rows `3 c + d`) as a linear function of the station surface ζ (columns as
/// `Inputs::surface`) and of the deflections β at β = 0 (one column per control surface):
/// the row a prescribed wake sheds into its second row one step later.
pub fn trailing_edge_ring(lat: &Lattice, station_surface: &[Vector3<f64>]) -> (DMatrix<f64>, DMatrix<f64>) {
    let (m, nvc, ns) = (lat.m, lat.columns.len(), lat.n_stations);
    let mut d_surface = DMatrix::zeros(3 * nvc, 3 * (m + 1) * ns);
    let mut d_beta = DMatrix::zeros(3 * nvc, lat.control_surfaces.len());
    for (c, col) in lat.columns.iter().enumerate() {
        for (i, w) in [(m - 1, -0.25), (m, 1.25)] {
            for d in 0..3 {
                d_surface[(3 * c + d, 3 * (i * ns + col.station) + d)] += w;
            }
            let Some(k) = col.surface else { continue };
            let h_row = lat.hinge_rows[k];
            if i > h_row {
                let (h, axis) = hinge_point_and_axis(lat, station_surface, h_row, col.station);
                let t = axis.cross(&(station_surface[i * ns + col.station] - h));
                for d in 0..3 {
                    d_beta[(3 * c + d, k)] += w * t[d];
                }
            }
        }
    }
    (d_surface, d_beta)
}
