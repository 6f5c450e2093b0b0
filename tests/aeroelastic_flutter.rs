//! Flutter by time-domain identification (issue 5): the matrix pencil on synthetic signals
//! of known roots, and the σ = 1 HALE wing at 4° pitch on a coarse mesh.

use flexwing::aeroelastic::{
    DynamicCouplingSettings, FlutterProblem, FlutterSettings, FlutterStatus, PencilSettings, PointStatus,
    StaticCouplingSettings, analyse_speed, damped_cosine, flutter_analysis, matrix_pencil,
    newmark_damping_ratio, symmetric_flutter_model,
};
use flexwing::uvlm::UvlmSettings;
use flexwing::wing::{Support, WingDefinition};

/// One damped cosine, noise free: frequency and damping ratio recovered to 1e-8 relative
/// and 1e-9 absolute (exact in exact arithmetic).
#[test]
fn pencil_recovers_one_damped_mode() {
    let (fn_hz, zeta, dt) = (3.27, 0.0123, 0.01);
    let y = damped_cosine(fn_hz, zeta, 0.3, dt, 300);
    let roots = matrix_pencil(&[y], dt, &PencilSettings::default()).unwrap();
    assert_eq!(roots.len(), 1, "{roots:?}");
    let r = roots[0];
    let fd = fn_hz * (1.0 - zeta * zeta).sqrt();
    println!("f {} (exact {fd}), ζ {} (exact {zeta})", r.freq_hz, r.damping_ratio);
    assert!((r.freq_hz - fd).abs() / fd < 1e-8);
    assert!((r.damping_ratio - zeta).abs() < 1e-9);
}

/// A growing mode (ζ < 0): the sign of the damping ratio is right.
#[test]
fn pencil_recovers_a_growing_mode() {
    let (fn_hz, zeta, dt) = (2.0, -0.02, 0.02);
    let y = damped_cosine(fn_hz, zeta, -1.0, dt, 200);
    let roots = matrix_pencil(&[y], dt, &PencilSettings::default()).unwrap();
    assert_eq!(roots.len(), 1);
    assert!((roots[0].damping_ratio - zeta).abs() < 1e-9, "{roots:?}");
    assert!(roots[0].real > 0.0);
}

/// Three modes and a decaying real root seen by two outputs with different residues (one
/// output misses the third mode): every root recovered, ζ to 1e-6, f to 1e-7 relative.
#[test]
fn pencil_recovers_several_modes_from_several_outputs() {
    let dt = 0.0125;
    let n = 400;
    let modes = [(0.45, 0.30, 1.0), (2.2, 0.10, 0.5), (3.3, -0.004, 0.2)];
    let real_root = -0.8_f64; // 1/s
    let output = |weights: [f64; 3], phase: f64, real_weight: f64| -> Vec<f64> {
        let mut y = vec![0.0; n];
        for (k, (f, z, a)) in modes.iter().enumerate() {
            for (t, v) in damped_cosine(*f, *z, phase * (k + 1) as f64, dt, n).iter().enumerate() {
                y[t] += weights[k] * a * v;
            }
        }
        for (t, v) in y.iter_mut().enumerate() {
            *v += real_weight * (real_root * t as f64 * dt).exp();
        }
        y
    };
    let y1 = output([1.0, 1.0, 1.0], 0.2, 0.3);
    let y2 = output([0.5, -2.0, 0.0], 1.1, -0.1);
    let roots = matrix_pencil(&[y1, y2], dt, &PencilSettings::default()).unwrap();
    println!("{roots:#?}");
    assert_eq!(roots.len(), 4);
    for (f, z, _) in modes {
        let fd = f * (1.0 - z * z as f64).sqrt();
        let r =
            roots.iter().min_by(|a, b| (a.freq_hz - fd).abs().total_cmp(&(b.freq_hz - fd).abs())).unwrap();
        assert!((r.freq_hz - fd).abs() / fd < 1e-7, "{f} Hz: {r:?}");
        assert!((r.damping_ratio - z).abs() < 1e-6, "{f} Hz: {r:?}");
    }
    let real = roots.iter().find(|r| r.imag == 0.0).unwrap();
    assert!((real.real - real_root).abs() < 1e-6, "{real:?}");
}

/// With 1 % white-ish noise (a deterministic pseudo-random sequence), the order truncated
/// to the two poles: ζ within 0.002 and f within 0.1 % of the exact values.
#[test]
fn pencil_tolerates_noise() {
    let (fn_hz, zeta, dt, n) = (3.27, 0.02, 0.01, 400);
    let mut seed = 12345_u64;
    let mut noise = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * 0.01 * 3f64.sqrt()
    };
    let y: Vec<f64> = damped_cosine(fn_hz, zeta, 0.0, dt, n).iter().map(|v| v + noise()).collect();
    let settings = PencilSettings { max_order: 2, ..PencilSettings::default() };
    let roots = matrix_pencil(&[y], dt, &settings).unwrap();
    let r = roots[0];
    println!("{r:?}");
    assert!((r.damping_ratio - zeta).abs() < 2e-3);
    assert!((r.freq_hz - fn_hz * (1.0 - zeta * zeta).sqrt()).abs() / fn_hz < 1e-3);
}

/// Bad inputs are errors, not panics.
#[test]
fn pencil_rejects_bad_data() {
    let s = PencilSettings::default();
    assert!(matrix_pencil(&[], 0.01, &s).is_err());
    assert!(matrix_pencil(&[vec![1.0, 2.0]], 0.01, &s).is_err());
    assert!(matrix_pencil(&[vec![0.0; 100]], 0.01, &s).is_err());
    assert!(matrix_pencil(&[vec![1.0; 100], vec![1.0; 99]], 0.01, &s).is_err());
    assert!(matrix_pencil(&[vec![1.0; 100]], -1.0, &s).is_err());
}

#[test]
fn settings_validate_and_reject_unknown_fields() {
    assert!(FlutterSettings::default().validate().is_ok());
    let bad = FlutterSettings { speed_end_mps: 5.0, ..FlutterSettings::default() };
    assert!(bad.validate().is_err());
    let yaml = "speed_start_mps: 15\nspeed_end_mps: 25\nspeed_steps: 11\nmodes: 8\n";
    let s: FlutterSettings = serde_yaml::from_str(yaml).unwrap();
    assert_eq!(s.speeds().len(), 11);
    assert!((s.speeds()[10] - 25.0).abs() < 1e-12);
    assert!(serde_yaml::from_str::<FlutterSettings>("speed_min: 3\n").is_err());
}

/// The coarse σ = 1 case: 8 quadratic elements per semi-span (the symmetric full-span
/// model, 16 elements), 4 chordwise panels, wake 30 chords, 4° pitch, 20 km; speeds 16, 18
/// and 20 m/s, bisection to 0.5 m/s.
///
/// The coarse mesh is not the paper's (16 elements per semi-span); the paper-resolution
/// numbers come from `cargo run --release --example flutter_paper`. Physics checked: the
/// torsion-dominated root is damped at 16 m/s and unstable at 20 m/s, so the flutter speed
/// lies in [16, 20] m/s (measured 17.7–18.1 m/s on this mesh); no divergence in the range.
/// (Earlier this test held the flutter frequency to ±5 % of 4.44 Hz; after the coupling gained
/// its load predictor the least-damped root at 18 m/s became the in-plane mode, whose damping
/// is within the identification scatter of zero — so the frequency is not asserted.)
#[test]
fn coarse_sigma_one_wing_flutters_near_18_mps() {
    let rho = flexwing::atmosphere::standard_atmosphere(20_000.0).unwrap().density_kg_m3;
    let wing = WingDefinition::hale(1.0, 1.0, Support::Hinge, 16);
    let model = symmetric_flutter_model(&wing, true, 4).unwrap();
    let settings = FlutterSettings {
        speed_start_mps: 16.0,
        speed_end_mps: 20.0,
        speed_steps: 3,
        refine_tolerance_mps: 0.5,
        ..FlutterSettings::default()
    };
    let problem = FlutterProblem {
        model: &model,
        density_kg_m3: rho,
        pitch_rad: 4f64.to_radians(),
        uvlm: &UvlmSettings::default(),
        statics: &StaticCouplingSettings::default(),
        dynamic: &DynamicCouplingSettings::default(),
        settings: &settings,
    };
    let solution = flutter_analysis(&problem, &mut |p| {
        let c = p.critical();
        println!(
            "U {:.3} m/s tip {:.3} m: critical {:?} ({:?})",
            p.speed_mps,
            p.tip_deflection_m,
            c.map(|r| (r.freq_hz, r.damping_ratio)),
            p.status
        );
    })
    .unwrap();
    println!(
        "flutter {:?} m/s, {:?} Hz, divergence {:?}",
        solution.flutter_speed_mps, solution.flutter_freq_hz, solution.divergence_speed_mps
    );
    assert_eq!(solution.status, FlutterStatus::Flutter);
    assert!(solution.points.iter().all(|p| p.status == PointStatus::Identified));
    // The least-damped root is ambiguous on this mesh: the in-plane mode (≈ 5.6 Hz) sits within
    // ±1e-3 of zero damping (the identification scatter), so which root is "critical" depends
    // on coupling details. The torsion-dominated root (3–5 Hz) is followed explicitly.
    let torsion = |p: &flexwing::aeroelastic::SpeedPoint| {
        p.roots
            .iter()
            .filter(|r| (3.0..5.0).contains(&r.freq_hz))
            .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
            .map(|r| (r.freq_hz, r.damping_ratio))
    };
    let sweep: Vec<_> = solution.points.iter().filter(|p| !p.refinement).collect();
    let zeta: Vec<f64> = sweep.iter().map(|p| torsion(p).expect("a torsion root").1).collect();
    println!("torsion-root damping over the sweep: {zeta:?}");
    assert!(zeta[0] > 0.0 && zeta[2] < 0.0, "{zeta:?}");
    let u = solution.flutter_speed_mps.unwrap();
    assert!((16.0..=20.0).contains(&u), "flutter speed {u}");
    assert_eq!(solution.divergence_speed_mps, None);
}

/// One speed below flutter: no identified root grows beyond the identification noise
/// (ζ > −5e-4; the torsion-dominated root is neutral within 1e-4 from 14 to 18 m/s once the
/// Newmark damping is subtracted), and the equilibrium deflects downwards (lift below the
/// weight of 235 N at 14 m/s, 4°).
#[test]
fn coarse_wing_is_stable_at_low_speed() {
    let rho = flexwing::atmosphere::standard_atmosphere(20_000.0).unwrap().density_kg_m3;
    let wing = WingDefinition::hale(1.0, 1.0, Support::Hinge, 16);
    let model = symmetric_flutter_model(&wing, true, 4).unwrap();
    let settings = FlutterSettings::default();
    let problem = FlutterProblem {
        model: &model,
        density_kg_m3: rho,
        pitch_rad: 4f64.to_radians(),
        uvlm: &UvlmSettings::default(),
        statics: &StaticCouplingSettings::default(),
        dynamic: &DynamicCouplingSettings::default(),
        settings: &settings,
    };
    let (point, state) = analyse_speed(&problem, 14.0, None).unwrap();
    println!("{point:#?}");
    assert!(state.is_some());
    assert_eq!(point.status, PointStatus::Identified);
    assert!(point.lift_n < 235.0 && point.tip_deflection_m < 0.0);
    assert!(point.roots.iter().filter(|r| r.imag > 0.0).count() >= 2);
    assert!(point.roots.iter().all(|r| r.damping_ratio > -5e-4), "{:?}", point.roots);
}

/// The Newmark correction: an undamped oscillator integrated by the damped Newmark rule
/// (d = 0.01, ω Δt = 0.35) decays at exactly the algorithmic damping ratio; the pencil
/// identifies it, and subtracting `newmark_damping_ratio` leaves |ζ| < 1e-9. For small
/// ω Δt it is ≈ d ω Δt / 2.
#[test]
fn newmark_damping_ratio_matches_an_integrated_oscillator() {
    let (omega, dt, d) = (27.0_f64, 0.013_f64, 0.01_f64);
    let gamma = 0.5 + d;
    let beta = 0.25 * (gamma + 0.5).powi(2);
    let (mut x, mut v, mut a) = (1.0_f64, 0.0_f64, -omega * omega);
    let mut y = vec![x];
    for _ in 0..300 {
        let xp = x + dt * v + dt * dt * (0.5 - beta) * a;
        let vp = v + dt * (1.0 - gamma) * a;
        let xn = xp / (1.0 + beta * dt * dt * omega * omega);
        let an = -omega * omega * xn;
        v = vp + gamma * dt * an;
        x = xn;
        a = an;
        y.push(x);
    }
    let roots = matrix_pencil(&[y], dt, &PencilSettings::default()).unwrap();
    let zeta = newmark_damping_ratio(gamma, beta, omega, dt);
    println!("identified {:?}, predicted ζ {zeta}", roots[0]);
    assert!((roots[0].damping_ratio - zeta).abs() < 1e-9);
    assert!((zeta - d * omega * dt / 2.0).abs() < 0.1 * zeta);
    assert!(newmark_damping_ratio(0.5, 0.25, omega, dt).abs() < 1e-12);
}
