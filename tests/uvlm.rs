//! UVLM verification against analytical and published numbers (REFERENCES.md, "UVLM").

use flexwing::uvlm::biot_savart::{
    Segments, Targets, VelocitiesMut, induce, segment_velocity_reference,
};
use flexwing::uvlm::{
    ControlSurfaceSpec, Inputs, Lattice, RigidWing, Section, UvlmSettings, UvlmState,
    UvlmWorkspace, solve_steady, step,
};
use nalgebra::Vector3;

/// A rigid wing with its lattice and kinematic arrays.
struct Case {
    lat: Lattice,
    sections: Vec<Section>,
    surface: Vec<Vector3<f64>>,
    vel: Vec<Vector3<f64>>,
    refs: Vec<Vector3<f64>>,
    area: f64,
}

fn rigid(w: RigidWing, m: usize, cs: &[ControlSurfaceSpec]) -> Case {
    let sections = w.sections();
    let lat = Lattice::new(m, &sections, cs).expect("lattice");
    let nv = (m + 1) * sections.len();
    let mut surface = vec![Vector3::zeros(); nv];
    lat.surface_from_sections(&sections, &mut surface);
    let refs = sections.iter().map(|s| s.position).collect();
    Case {
        lat,
        sections,
        surface,
        vel: vec![Vector3::zeros(); nv],
        refs,
        area: w.span * w.chord,
    }
}

fn inputs<'a>(c: &'a Case, u: f64, defl: &'a [f64], rate: &'a [f64], dt: f64) -> Inputs<'a> {
    Inputs {
        surface: &c.surface,
        surface_velocity: &c.vel,
        reference_points: &c.refs,
        free_stream: Vector3::new(0.0, -u, 0.0),
        frame_angular_velocity: Vector3::zeros(),
        deflection: defl,
        deflection_rate: rate,
        gust: None,
        dt,
    }
}

fn q(s: &UvlmSettings, u: f64) -> f64 {
    0.5 * s.rho * u * u
}

/// Steady CL of a rigid rectangular plate.
fn steady_cl(ar: f64, alpha: f64, m: usize, n: usize) -> (f64, f64) {
    let set = UvlmSettings::default();
    let c = rigid(
        RigidWing::with_aspect_ratio(ar, 1.0, alpha, n, true),
        m,
        &[],
    );
    let sol = solve_steady(&c.lat, &inputs(&c, 10.0, &[], &[], 0.0), &set).expect("steady");
    let f = sol.forces.total_force / (q(&set, 10.0) * c.area);
    (f.z, -f.y)
}

/// REFERENCES.md, UVLM, line 1 (Tuck lift slopes): AR 4 → 3.6237, AR 8 → 4.5861,
/// AR 16 → 5.2709 per rad. Cosine spanwise spacing, 16 chordwise panels, 64 (96 for AR 16)
/// spanwise; errors at this mesh are 0.8 %, 0.8 %, 0.4 % (the coarser 8 × 32 mesh gives
/// 1.9 %, 1.6 %, 0.7 %). Tolerance 3 % (issue 4).
#[test]
fn lift_slope_matches_tuck() {
    let alpha = 1e-3;
    for &(ar, n, tuck) in &[(4.0, 64, 3.6237), (8.0, 64, 4.5861), (16.0, 96, 5.2709)] {
        let (cl, _) = steady_cl(ar, alpha, 16, n);
        let err = (cl / alpha - tuck) / tuck;
        println!(
            "lift slope AR {ar}: {:.4} vs Tuck {tuck}: {:+.2} %",
            cl / alpha,
            100.0 * err
        );
        assert!(err.abs() < 0.03, "AR {ar}: CLα = {} vs {tuck}", cl / alpha);
    }
}

/// Induced drag (Simpson, Palacios & Murua 2013; REFERENCES.md "Formulation sources"):
/// AR 8 plate, CDi = CL²/(π AR e) with e in [0.85, 1] (issue 4).
#[test]
fn induced_drag_efficiency_ar8() {
    let ar = 8.0;
    let (cl, cd) = steady_cl(ar, 5f64.to_radians(), 16, 64);
    let e = cl * cl / (std::f64::consts::PI * ar * cd);
    println!("AR 8 at 5°: CL {cl:.4}, CDi {cd:.5}, e {e:.4}");
    assert!((0.85..=1.0).contains(&e), "e = {e}");
}

/// Symmetric flow: side force and rolling moment vanish to 1e-10 of the lift (issue 4).
#[test]
fn symmetric_flow_has_no_side_force_or_roll() {
    let set = UvlmSettings::default();
    let w = RigidWing::with_aspect_ratio(8.0, 1.0, 5f64.to_radians(), 24, true);
    let cs = [
        ControlSurfaceSpec {
            station_start: 2,
            station_end: 6,
            hinge_fraction: 0.75,
        },
        ControlSurfaceSpec {
            station_start: 18,
            station_end: 22,
            hinge_fraction: 0.75,
        },
    ];
    let c = rigid(w, 4, &cs);
    let defl = [0.1, 0.1];
    let rate = [0.0, 0.0];
    let sol = solve_steady(&c.lat, &inputs(&c, 10.0, &defl, &rate, 0.0), &set).expect("steady");
    let f = sol.forces.total_force;
    let mroll = sol.forces.total_moment.y;
    println!(
        "symmetric: Fx/L = {:e}, Mroll/(L b) = {:e}",
        f.x / f.z,
        mroll / (f.z * w.span)
    );
    assert!((f.x / f.z).abs() <= 1e-10);
    assert!((mroll / (f.z * w.span)).abs() <= 1e-10);
    // Unsteady steps keep the symmetry too.
    let mut state = UvlmState::new(&c.lat, 8).expect("state");
    let mut ws = UvlmWorkspace::new(&c.lat, 8);
    let set = UvlmSettings {
        free_wake: true,
        ..set
    };
    for _ in 0..6 {
        step(
            &c.lat,
            &mut state,
            &inputs(&c, 10.0, &defl, &rate, 0.025),
            &set,
            &mut ws,
        )
        .expect("step");
    }
    let f = ws.forces.total_force;
    let mroll = ws.forces.total_moment.y;
    println!(
        "symmetric free wake: Fx/L = {:e}, Mroll/(L b) = {:e}",
        f.x / f.z,
        mroll / (f.z * w.span)
    );
    assert!((f.x / f.z).abs() <= 1e-10);
    assert!((mroll / (f.z * w.span)).abs() <= 1e-10);
}

/// A rigid translation of the lattice changes no force and no moment about the stations.
#[test]
fn forces_invariant_to_rigid_translation() {
    let set = UvlmSettings {
        free_wake: true,
        ..UvlmSettings::default()
    };
    let w = RigidWing::with_aspect_ratio(6.0, 1.0, 4f64.to_radians(), 12, true);
    let cs = [ControlSurfaceSpec {
        station_start: 7,
        station_end: 10,
        hinge_fraction: 0.7,
    }];
    let a = rigid(w, 4, &cs);
    let mut b = rigid(w, 4, &cs);
    let shift = Vector3::new(3.0, -2.0, 1.5);
    for p in b.surface.iter_mut().chain(b.refs.iter_mut()) {
        *p += shift;
    }
    let defl = [0.08];
    let rate = [0.3];
    let run = |c: &Case| {
        let mut state = UvlmState::new(&c.lat, 10).expect("state");
        let mut ws = UvlmWorkspace::new(&c.lat, 10);
        for _ in 0..5 {
            step(
                &c.lat,
                &mut state,
                &inputs(c, 10.0, &defl, &rate, 0.025),
                &set,
                &mut ws,
            )
            .expect("step");
        }
        ws.forces
    };
    let (fa, fb) = (run(&a), run(&b));
    let scale = fa.total_force.norm();
    let mut worst: f64 = 0.0;
    for j in 0..fa.station_force.len() {
        worst = worst.max((fa.station_force[j] - fb.station_force[j]).norm() / scale);
        worst = worst.max((fa.station_moment[j] - fb.station_moment[j]).norm() / scale);
    }
    worst = worst.max((fa.total_force - fb.total_force).norm() / scale);
    println!("translation: worst relative change {worst:e}");
    assert!(worst < 1e-10, "{worst}");
}

/// The vectorised, blocked, parallel kernel equals the plain scalar reference to 1e-12.
#[test]
fn kernel_matches_scalar_reference() {
    let mut seed = 12345u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let (ns, nt) = (777, 301);
    let mut s = Segments::with_capacity(ns);
    let mut raw = Vec::new();
    for _ in 0..ns {
        let a = Vector3::new(rnd(), rnd(), rnd()) * 4.0;
        let b = a + Vector3::new(rnd(), rnd(), rnd());
        let g = rnd() * 3.0;
        s.push([a.x, a.y, a.z], [b.x, b.y, b.z], g);
        raw.push((a, b, g));
    }
    // Include end points and a point on a segment among the targets.
    let mut pts: Vec<Vector3<f64>> = (0..nt)
        .map(|_| Vector3::new(rnd(), rnd(), rnd()) * 4.0)
        .collect();
    pts[0] = raw[3].0;
    pts[1] = raw[5].1;
    pts[2] = (raw[7].0 + raw[7].1) * 0.5;
    let x: Vec<f64> = pts.iter().map(|p| p.x).collect();
    let y: Vec<f64> = pts.iter().map(|p| p.y).collect();
    let z: Vec<f64> = pts.iter().map(|p| p.z).collect();
    let delta = 1e-3;
    for parallel in [false, true] {
        let (mut u, mut v, mut w) = (vec![0.0; nt], vec![0.0; nt], vec![0.0; nt]);
        induce(
            &s,
            Targets {
                x: &x,
                y: &y,
                z: &z,
            },
            VelocitiesMut {
                u: &mut u,
                v: &mut v,
                w: &mut w,
            },
            delta,
            parallel,
        );
        let mut worst: f64 = 0.0;
        for (t, p) in pts.iter().enumerate() {
            let mut r = Vector3::zeros();
            let mut mag = 0.0;
            for (a, b, g) in &raw {
                let dv = segment_velocity_reference(p, a, b, *g, delta);
                r += dv;
                mag += dv.norm();
            }
            let err = (Vector3::new(u[t], v[t], w[t]) - r).norm() / mag.max(1e-300);
            worst = worst.max(err);
        }
        println!("kernel vs reference (parallel {parallel}): {worst:e}");
        assert!(worst <= 1e-12, "{worst}");
    }
}
