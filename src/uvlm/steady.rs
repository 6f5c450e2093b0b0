//! Steady solution with a long frozen wake: one row of wake rings from the trailing edge
//! along the local free stream, each carrying its trailing-edge panel's circulation
//! (a horseshoe system on vortex rings; Katz & Plotkin 2001, §12.3).

use nalgebra::Vector3;

use super::aic::{AicLu, assemble};
use super::biot_savart::Segments;
use super::edges::{edge_count, push_edges};
use super::forces::{AeroForces, ForceInputs, ForceWorkspace, evaluate};
use super::lattice::Lattice;
use super::panels::{BoundGeometry, VertexGrid};
use super::{Inputs, UvlmError, UvlmSettings};

/// A steady solution.
#[derive(Debug, Clone)]
pub struct SteadySolution {
    /// Bound circulation of the active panels, index `i · N + k` (m²/s).
    pub gamma: Vec<f64>,
    /// Forces (N, N m).
    pub forces: AeroForces,
    /// The ring grid: bound rows `0..=M`, wake far end in row `M + 1` (m).
    pub grid: VertexGrid,
}

/// Solve the steady problem for `inputs` (the surface velocity is included in the
/// boundary condition; `dt` is ignored). Allocates its own storage.
pub fn solve_steady(
    lat: &Lattice,
    inputs: &Inputs<'_>,
    settings: &UvlmSettings,
) -> Result<SteadySolution, UvlmError> {
    inputs.check(lat)?;
    settings.validate()?;
    let m = lat.m;
    let nc = lat.n_panel_columns();
    let nvc = nc + 1;
    let n_act = lat.n_active();
    let mut geo = BoundGeometry::new(lat);
    geo.update(lat, inputs.surface, inputs.surface_velocity, inputs.deflection, inputs.deflection_rate);
    // Extent of the lattice, for the wake length.
    let (mut lo, mut hi) = (geo.ring[0], geo.ring[0]);
    for p in &geo.ring {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let length = settings
        .steady_wake_length_m
        .unwrap_or_else(|| settings.steady_wake_factor * (hi - lo).norm().max(f64::MIN_POSITIVE));
    let mut grid = VertexGrid::new(m + 2, nvc);
    for i in 0..=m {
        for c in 0..nvc {
            grid.set(i, c, &geo.ring[i * nvc + c]);
        }
    }
    for c in 0..nvc {
        let te = geo.ring[m * nvc + c];
        let dir = inputs.air_no_gust(&te);
        let dn = dir.norm();
        let dir = if dn > 0.0 { dir / dn } else { Vector3::new(0.0, -1.0, 0.0) };
        grid.set(m + 1, c, &(te + dir * length));
    }
    let mut lu = AicLu::new(n_act);
    assemble(lat, &geo, &grid, m + 1, settings.core_radius_m, settings.parallel, &mut lu.a);
    lu.factor()?;
    let mut rhs = vec![0.0; n_act];
    for (u, r) in rhs.iter_mut().enumerate() {
        let x = geo.colloc(u);
        *r = -(inputs.air(&x, 0.0) - geo.colloc_vel[u]).dot(&geo.normal[u]);
    }
    lu.solve(&mut rhs)?;
    let gamma = rhs;
    // Column-expanded circulations: bound rows, then the wake row (= TE circulation).
    let mut g_all = vec![0.0; (m + 1) * nc];
    for i in 0..m {
        for pc in 0..nc {
            g_all[i * nc + pc] = lat.ring_gamma(i, pc, &gamma);
        }
    }
    let (bound, wake) = g_all.split_at_mut(m * nc);
    wake.copy_from_slice(&bound[(m - 1) * nc..]);
    let mut sources = Segments::with_capacity(edge_count(m + 1, nc));
    push_edges(&grid, 0, m + 1, &g_all, true, &mut sources);
    let mut fws = ForceWorkspace::new(lat);
    let mut forces = AeroForces::new(lat);
    let air = |p: &Vector3<f64>| inputs.air(p, 0.0);
    let finp = ForceInputs {
        rho: settings.rho_kg_m3,
        gamma: &g_all[..m * nc],
        gamma_wake0: &g_all[m * nc..],
        gamma_dot: None,
        sources: &sources,
        air: &air,
        reference_points: inputs.reference_points,
        core_radius: settings.core_radius_m,
        parallel: settings.parallel,
        kernel: settings.kernel,
    };
    evaluate(lat, &geo, &finp, &mut fws, &mut forces);
    Ok(SteadySolution { gamma, forces, grid })
}
