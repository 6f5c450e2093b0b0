//! UVLM benchmarks: Biot–Savart kernel throughput (one core and all cores) and one
//! unsteady step of the paper's lattice (4 × 64 bound panels, 100 wake rows) with free
//! and with prescribed wake.

use std::time::Instant;

use nalgebra::Vector3;

use super::BenchReport;
use crate::uvlm::biot_savart::{Kernel, Segments, Targets, VelocitiesMut, induce_with};
use crate::uvlm::{
    ControlSurfaceSpec, Inputs, Lattice, RigidWing, UvlmSettings, UvlmState, UvlmWorkspace, solve_steady,
    step,
};

/// Smallest wall time (s) of `reps` runs of `f`.
fn best_of(reps: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let t = Instant::now();
        f();
        best = best.min(t.elapsed().as_secs_f64());
    }
    best
}

/// Kernel throughput (million segment evaluations per second) on a wake-like sheet.
fn kernel(kernel: Kernel, parallel: bool) -> f64 {
    let (ns, nt) = (13_000usize, 6_400usize);
    let mut s = Segments::with_capacity(ns);
    for k in 0..ns {
        let x = (k % 65) as f64 * 0.5 - 16.0;
        let y = -((k / 65) as f64) * 0.25;
        s.push([x, y, 0.01 * (k as f64).sin()], [x + 0.5, y, 0.0], 1.0 + 1e-3 * k as f64);
    }
    let tx: Vec<f64> = (0..nt).map(|k| (k % 64) as f64 * 0.5 - 15.9).collect();
    let ty: Vec<f64> = (0..nt).map(|k| -((k / 64) as f64) * 0.25 - 0.1).collect();
    let tz: Vec<f64> = (0..nt).map(|k| 0.05 * (k as f64).cos()).collect();
    let (mut u, mut v, mut w) = (vec![0.0; nt], vec![0.0; nt], vec![0.0; nt]);
    let t = best_of(9, || {
        induce_with(
            kernel,
            &s,
            Targets { x: &tx, y: &ty, z: &tz },
            VelocitiesMut { u: &mut u, v: &mut v, w: &mut w },
            1e-4,
            parallel,
        );
    });
    std::hint::black_box(&u);
    (ns * nt) as f64 / t / 1e6
}

/// Best and median wall time (ms) of one step of the paper lattice (the machine is shared,
/// so the best of many steps is the figure; the median shows the load).
fn paper_step(free_wake: bool, moving: bool) -> Result<(f64, f64), crate::Error> {
    let (m, n, rows) = (4usize, 64usize, 100usize);
    let (speed, chord) = (25.0, 1.0);
    let wing = RigidWing {
        span: 32.0,
        chord,
        alpha: 4f64.to_radians(),
        n_span: n,
        cosine: false,
        elastic_axis: 0.5,
    };
    let sections = wing.sections();
    let cs = [
        ControlSurfaceSpec { station_start: 0, station_end: 8, hinge_fraction: 0.75 },
        ControlSurfaceSpec { station_start: 56, station_end: 64, hinge_fraction: 0.75 },
    ];
    let lat = Lattice::new(m, &sections, &cs)?;
    let nv = (m + 1) * (n + 1);
    let mut surface = vec![Vector3::zeros(); nv];
    lat.surface_from_sections(&sections, &mut surface);
    let vel = vec![Vector3::zeros(); nv];
    let refs: Vec<_> = sections.iter().map(|s| s.position).collect();
    let defl = [0.05, -0.05];
    let rate = [0.0, 0.0];
    let inputs = Inputs {
        surface: &surface,
        surface_velocity: &vel,
        reference_points: &refs,
        free_stream: Vector3::new(0.0, -speed, 0.0),
        frame_angular_velocity: Vector3::zeros(),
        deflection: &defl,
        deflection_rate: &rate,
        gust: None,
        dt: chord / (m as f64 * speed),
    };
    let settings = UvlmSettings { rho_kg_m3: 0.08891, free_wake, ..UvlmSettings::default() };
    let sol = solve_steady(&lat, &inputs, &settings)?;
    let mut state = UvlmState::from_steady(&lat, &sol, &inputs, rows)?;
    // Make every wake circulation differ, so that no edge has a zero net circulation and
    // is skipped (a manoeuvre's wake, not a steady one).
    let bound = m * lat.n_panel_columns();
    for (k, g) in state.gamma[bound..].iter_mut().enumerate() {
        *g *= 1.0 + 1e-3 * ((k as f64) * 0.37).sin();
    }
    let mut ws = UvlmWorkspace::new(&lat, rows);
    // First step factorises the AIC; then time steady-geometry steps.
    step(&lat, &mut state, &inputs, &settings, &mut ws)?;
    let reps = if free_wake { 15 } else { 60 };
    let mut times = Vec::with_capacity(reps);
    let mut moved = surface.clone();
    for k in 0..reps {
        if moving {
            // A small bending deflection that changes every step: the AIC is rebuilt and
            // refactorised, as in the coupled simulation.
            let a = 1e-3 * (1.0 + k as f64);
            for (p, p0) in moved.iter_mut().zip(&surface) {
                *p = p0 + Vector3::new(0.0, 0.0, a * (p0.x / 16.0).powi(2));
            }
        }
        let inp = Inputs { surface: &moved, ..inputs };
        let t = Instant::now();
        step(&lat, &mut state, &inp, &settings, &mut ws)?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    Ok((times[0], times[reps / 2]))
}

/// Run the UVLM benchmarks.
pub fn run() -> Result<BenchReport, crate::Error> {
    let unit = "M segment evaluations/s";
    let mut r = BenchReport::default();
    r.push("kernel_mevals_per_s_1core", kernel(Kernel::Exact, false), unit);
    r.push("kernel_mevals_per_s_all", kernel(Kernel::Exact, true), unit);
    r.push("kernel_refined_mevals_per_s_1core", kernel(Kernel::Refined, false), unit);
    r.push("kernel_refined_mevals_per_s_all", kernel(Kernel::Refined, true), unit);
    r.push("threads", rayon::current_num_threads() as f64, "");
    let (free, free_med) = paper_step(true, false)?;
    let (pres, pres_med) = paper_step(false, false)?;
    let (mov, mov_med) = paper_step(false, true)?;
    r.push("free_wake_step_ms", free, "ms (best)");
    r.push("prescribed_wake_step_ms", pres, "ms (best)");
    r.push("free_wake_step_ms_median", free_med, "ms");
    r.push("prescribed_wake_step_ms_median", pres_med, "ms");
    r.push("prescribed_wake_moving_step_ms", mov, "ms (best, AIC rebuilt + LU)");
    r.push("prescribed_wake_moving_step_ms_median", mov_med, "ms");
    Ok(r)
}
