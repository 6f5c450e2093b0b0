//! Flutter by the eigenvalues of the linearised coupled step (`flutter.method: eigenvalues`)
//! against the time-domain identification and Patil's linear flutter, on the coarse
//! symmetric HALE model of `tests/aeroelastic_flutter.rs` (16 elements over the full span,
//! 4 chordwise panels, 30 chords of wake). References:
//! docs/REFERENCES.md, "Flutter from the eigenvalues of the linearised step".

use flexwing::aeroelastic::{
    DynamicCouplingSettings, FlutterMethod, FlutterProblem, FlutterSettings, FlutterSolution, FlutterStatus,
    SpeedPoint, StaticCouplingSettings, analyse_speed, flutter_analysis, symmetric_flutter_model,
};
use flexwing::uvlm::UvlmSettings;
use flexwing::wing::{Support, WingDefinition};

/// The coarse model at 20 km with or without its weight.
fn coarse_model(gravity: bool) -> (f64, flexwing::aeroelastic::AeroelasticModel) {
    let rho = flexwing::atmosphere::standard_atmosphere(20_000.0).unwrap().density_kg_m3;
    let wing = WingDefinition::hale(1.0, 1.0, Support::Hinge, 16);
    (rho, symmetric_flutter_model(&wing, gravity, 4).unwrap())
}

fn eigenvalue_settings(speeds: [f64; 3], refine_mps: f64) -> FlutterSettings {
    FlutterSettings {
        method: FlutterMethod::Eigenvalues,
        speed_min_mps: speeds[0],
        speed_max_mps: speeds[1],
        speed_step_mps: speeds[2],
        refine_tolerance_mps: refine_mps,
        ..FlutterSettings::default()
    }
}

fn print_point(p: &SpeedPoint) {
    let roots: Vec<String> =
        p.roots.iter().map(|r| format!("{:.4} Hz ζ {:+.5}", r.freq_hz, r.damping_ratio)).collect();
    println!("U {:.3} m/s: {}", p.speed_mps, roots.join(" | "));
}

/// `f` of the flutter problem of the coarse model at `pitch_deg` with `settings` (default
/// couplings).
fn with_problem<R>(
    gravity: bool,
    pitch_deg: f64,
    settings: &FlutterSettings,
    f: impl FnOnce(&FlutterProblem<'_>) -> R,
) -> R {
    let (rho, model) = coarse_model(gravity);
    f(&FlutterProblem {
        model: &model,
        density_kg_m3: rho,
        pitch_rad: pitch_deg.to_radians(),
        uvlm: &UvlmSettings::default(),
        statics: &StaticCouplingSettings::default(),
        dynamic: &DynamicCouplingSettings::default(),
        settings,
    })
}

fn solve(gravity: bool, pitch_deg: f64, settings: &FlutterSettings) -> FlutterSolution {
    with_problem(gravity, pitch_deg, settings, |problem| flutter_analysis(problem, &mut print_point).unwrap())
}

/// The paper's σ = 1 case at 4° with the wing's weight, coarse mesh: the identification of
/// `tests/aeroelastic_flutter.rs` finds 21.80 m/s and 2.82 Hz there. Acceptance (issue 18):
/// flutter speed within 1 %, frequency within 3 %.
#[test]
fn eigenvalue_flutter_of_the_paper_case_matches_the_identification() {
    let solution = solve(true, 4.0, &eigenvalue_settings([20.0, 23.0, 1.0], 0.05));
    assert_eq!(solution.status, FlutterStatus::Flutter);
    let (u, f) = (solution.flutter_speed_mps.unwrap(), solution.flutter_freq_hz.unwrap());
    let (du, df) = (u / 21.80 - 1.0, f / 2.82 - 1.0);
    println!("eigenvalue flutter {u:.3} m/s ({:+.2} %), {f:.3} Hz ({:+.2} %)", 100.0 * du, 100.0 * df);
    assert!(du.abs() < 0.01, "flutter speed {u}");
    assert!(df.abs() < 0.03, "flutter frequency {f}");
    assert_eq!(solution.divergence_speed_mps, None);
}

/// Patil, Hodges & Cesnik's linear flutter of the HALE wing (0°, no gravity): 32.21 m/s.
/// Acceptance (issue 18): within 3 %.
#[test]
fn eigenvalue_flutter_of_the_linear_wing_is_near_patil() {
    let solution = solve(false, 0.0, &eigenvalue_settings([29.0, 34.0, 1.0], 0.0));
    assert_eq!(solution.status, FlutterStatus::Flutter);
    let (u, f) = (solution.flutter_speed_mps.unwrap(), solution.flutter_freq_hz.unwrap());
    let du = u / 32.21 - 1.0;
    println!(
        "linear flutter {u:.3} m/s ({:+.2} %), {f:.3} Hz ({:+.2} %)",
        100.0 * du,
        100.0 * (f / 3.5985 - 1.0)
    );
    assert!(du.abs() < 0.03, "flutter speed {u}");
}

/// The reduction of the beam to 12 symmetric structural modes against 90 (nearly all 96 of
/// the symmetric half of the 192 unknowns) at 22 m/s, 4°: the critical root within 5e-4 in
/// ζ and 0.2 % in frequency.
#[test]
fn the_modal_basis_converges_to_the_full_linear_model() {
    let critical = |basis_modes: usize| {
        let settings = FlutterSettings { basis_modes, ..eigenvalue_settings([22.0, 23.0, 1.0], 0.0) };
        let (point, _) =
            with_problem(true, 4.0, &settings, |problem| analyse_speed(problem, 22.0, None).unwrap());
        print_point(&point);
        *point.critical().unwrap()
    };
    let (reduced, full) = (critical(12), critical(90));
    let (dz, df) = (reduced.damping_ratio - full.damping_ratio, reduced.freq_hz / full.freq_hz - 1.0);
    println!("12 modes against 90: Δζ {dz:+.2e}, Δf {:+.4} %", 100.0 * df);
    assert!(dz.abs() < 5e-4 && df.abs() < 2e-3, "Δζ {dz:e}, Δf {df:e}");
}
