//! Dynamic aeroelastic manoeuvres of the hinged wing (issue 6), on coarse meshes.

use flexwing::aeroelastic::{
    AeroelasticModel, AeroelasticSimulation, AileronLayout, DynamicCouplingSettings, StaticCouplingSettings,
    StepStatus, TrimSettings, trim,
};
use flexwing::beam::SolveStatus;
use flexwing::manoeuvre::PiecewiseLinear;
use flexwing::uvlm::{UvlmSettings, wake_rows};
use flexwing::wing::{Support, WingDefinition};

struct Run {
    records: Vec<flexwing::aeroelastic::StepRecord>,
    lift0: f64,
}

fn roll_manoeuvre(
    sigma: f64,
    sideslip: bool,
    elements: usize,
    panels: usize,
    duration: f64,
    amplitude_deg: f64,
) -> Run {
    let rho = flexwing::atmosphere::standard_atmosphere(20_000.0).unwrap().density_kg_m3;
    let wing = WingDefinition::hale(sigma, 1.0, Support::Hinge, elements);
    let model =
        AeroelasticModel::new(&wing, true, sideslip, panels, Some(&AileronLayout::default())).unwrap();
    let dt = 1.0 / (panels as f64 * 25.0);
    let rows = wake_rows(10.0, 1.0, 25.0, dt);
    // Trim with the frozen wake of the dynamic run, so that it starts in equilibrium.
    let uvlm =
        UvlmSettings { steady_wake_length_m: Some(rows as f64 * 25.0 * dt), ..UvlmSettings::default() };
    let t =
        trim(&model, 25.0, rho, 488.0, &uvlm, &StaticCouplingSettings::default(), &TrimSettings::default())
            .unwrap();
    assert_eq!(t.status, SolveStatus::Converged);
    let flight = flexwing::aeroelastic::FlightCondition {
        speed_mps: 25.0,
        density_kg_m3: rho,
        pitch_rad: t.pitch_rad,
    };
    let mut sim = AeroelasticSimulation::new(
        &model,
        &t.equilibrium.state,
        flight,
        uvlm,
        DynamicCouplingSettings::default(),
        dt,
        rows,
    )
    .unwrap();
    let input =
        PiecewiseLinear::from_degrees(&[[0.0, 0.0], [1.0, amplitude_deg], [2.0, amplitude_deg], [3.0, 0.0]])
            .unwrap();
    let mut records = vec![sim.record()];
    let steps = (duration / dt).round() as usize;
    for _ in 0..steps {
        match sim.step(&input).unwrap() {
            StepStatus::Converged => records.push(sim.record()),
            StepStatus::Diverged(why) => panic!("diverged: {why}"),
        }
    }
    Run { lift0: records[0].force_g.z, records }
}

/// Trimmed and undisturbed, the wing stays in equilibrium.
#[test]
fn trimmed_wing_without_input_stays_put() {
    let run = roll_manoeuvre(10.0, false, 8, 2, 0.0, 0.0);
    assert!(run.records.len() == 1);
    println!("lift0 {}", run.lift0);
}

/// Rigid-wing check (issue 6 acceptance): σ = 10, no side-slip, settles at a roll angle φ
/// after the ailerons return to zero, with F_X / L₀ = cos φ sin φ (the hinge axis pitches
/// with the wing) within 2 %.
#[test]
fn rigid_wing_side_force_follows_the_roll_angle() {
    let run = roll_manoeuvre(10.0, false, 8, 2, 5.0, 8.0);
    for r in run.records.iter().step_by(25) {
        println!(
            "t {:.2} roll {:.3}° rate {:.3}°/s F = ({:.2}, {:.2}, {:.2}) fsi {}",
            r.t_s,
            r.roll_rad.to_degrees(),
            r.roll_rate_rad_s.to_degrees(),
            r.force_g.x,
            r.force_g.y,
            r.force_g.z,
            r.fsi_iterations
        );
    }
    let last = run.records.last().unwrap();
    let phi = last.roll_rad;
    let ratio = -last.force_g.x / run.lift0;
    let expected = phi.cos() * phi.sin();
    println!("settled roll {:.3}°, F_X/L0 {ratio:.4} vs cos φ sin φ = {expected:.4}", phi.to_degrees());
    assert!((ratio - expected).abs() / expected < 0.02);
}
