//! End-to-end benchmark of a roll manoeuvre of the hinged HALE wing at the paper's
//! resolution (σ = 1.5, 32 elements, 4 chordwise panels, 25-chord wake, 25 m/s, 7 s): wall
//! time with the free and with the prescribed wake, and its split between UVLM, beam and
//! coupling.

use std::time::Instant;

use super::BenchReport;
use crate::aeroelastic::{
    AeroelasticModel, AileronLayout, DynamicCouplingSettings, FlightCondition, StaticCouplingSettings,
    TrimSettings, trim,
};
use crate::manoeuvre::{ManoeuvreSetup, PiecewiseLinear, RunEnd, simulate};
use crate::uvlm::{UvlmSettings, wake_rows};
use crate::wing::{Support, WingDefinition};

/// Run the manoeuvre benchmark; `duration_s` shortens it (7 s in the paper).
pub fn run(duration_s: f64) -> Result<BenchReport, crate::Error> {
    let mut report = BenchReport::default();
    let rho = crate::atmosphere::standard_atmosphere(20_000.0)
        .map_err(|e| crate::Error::Bench(e.to_string()))?
        .density_kg_m3;
    let (speed, panels) = (25.0, 4);
    let wing = WingDefinition::hale(1.5, 1.0, Support::Hinge, 32);
    let model = AeroelasticModel::new(&wing, true, None, panels, Some(&AileronLayout::default()))
        .map_err(|e| crate::Error::Bench(e.to_string()))?;
    let dt = wing.chord_m / (panels as f64 * speed);
    let rows = wake_rows(25.0, wing.chord_m, speed, dt);
    let steps = (duration_s / dt).round() as usize;
    let input = PiecewiseLinear::from_degrees(&[[0.0, 0.0], [1.0, 8.0], [3.0, 8.0], [4.0, 0.0]])
        .map_err(crate::Error::Bench)?;
    for (free, key) in [(true, "free_wake"), (false, "prescribed_wake")] {
        let uvlm = UvlmSettings {
            free_wake: free,
            steady_wake_length_m: Some(rows as f64 * speed * dt),
            ..UvlmSettings::default()
        };
        let trimmed = trim(
            &model,
            speed,
            rho,
            488.0,
            &uvlm,
            &StaticCouplingSettings::default(),
            &TrimSettings::default(),
        )
        .map_err(|e| crate::Error::Bench(e.to_string()))?;
        let flight = FlightCondition { speed_mps: speed, density_kg_m3: rho, pitch_rad: trimmed.pitch_rad };
        let setup = ManoeuvreSetup {
            model: &model,
            equilibrium: trimmed.equilibrium.state.clone(),
            flight,
            uvlm,
            coupling: DynamicCouplingSettings::default(),
            dt_s: dt,
            wake_rows: rows,
            steps,
        };
        let start = Instant::now();
        let run = simulate(&setup, &input, None).map_err(|e| crate::Error::Bench(e.to_string()))?;
        let wall = start.elapsed().as_secs_f64();
        match &run.end {
            RunEnd::Completed => {}
            RunEnd::Diverged { reason: why, .. } | RunEnd::Failed { message: why, .. } => {
                return Err(crate::Error::Bench(why.clone()));
            }
        }
        let fsi: usize = run.records[1..].iter().map(|r| r.fsi_iterations).sum();
        let timing = &run.timing;
        report.push(&format!("{key}_manoeuvre_s"), wall, "s");
        report.push(&format!("{key}_uvlm_s"), timing.uvlm_s, "s");
        report.push(&format!("{key}_beam_s"), timing.beam_s, "s");
        report.push(&format!("{key}_coupling_s"), timing.total_s - timing.uvlm_s - timing.beam_s, "s");
        report.push(&format!("{key}_fsi_iterations_per_step"), fsi as f64 / steps as f64, "");
    }
    report.push("steps", steps as f64, "");
    Ok(report)
}
