//! `structural_static`: nonlinear static deflection of the beam under tip loads.
//!
//! Placeholder until `crate::wing::WingDefinition` and `crate::beam::solve_static` are merged:
//! the task is recorded as failed with [`super::modal::BEAM_NOT_AVAILABLE`]. The adapter to
//! enable at merge is kept below, written against the planned API.

use crate::study::sink::{Progress, TaskOutcome, TaskSink};
use crate::study::task::TaskConfig;

/// Run a structural static task.
pub fn run(_config: &TaskConfig, _sink: &mut dyn TaskSink, _progress: &dyn Progress) -> TaskOutcome {
    TaskOutcome::Failed(super::modal::BEAM_NOT_AVAILABLE.to_owned())
}

// The adapter against the planned beam API (enable at merge):
//
// use crate::study::spec::{SupportSpec, WingPreset, WingSpec};
// use crate::wing::{Support, WingDefinition};
//
// /// The solver's wing from the study's wing section (factors applied to custom wings too).
// pub fn wing_definition(w: &WingSpec) -> WingDefinition {
//     let support = match w.support { SupportSpec::Hinge => Support::Hinge, SupportSpec::Cantilever => Support::Cantilever };
//     match w.preset {
//         WingPreset::Hale => WingDefinition::hale(w.stiffness_factor, w.torsion_factor, support, w.elements),
//         // validate() guarantees every custom field is present.
//         WingPreset::Custom => WingDefinition {
//             semi_span_m: w.semi_span_m.unwrap_or_default(),
//             chord_m: w.chord_m.unwrap_or_default(),
//             elastic_axis: w.elastic_axis.unwrap_or_default(),
//             mass_axis: w.mass_axis.unwrap_or_default(),
//             mass_per_length_kg_m: w.mass_per_length_kg_m.unwrap_or_default(),
//             inertia_per_length_kg_m: w.inertia_per_length_kg_m.unwrap_or_default(),
//             ea_n: w.ea_n.unwrap_or_default(),
//             ga_n: w.ga_n.unwrap_or_default(),
//             gj_nm2: w.gj_nm2.unwrap_or_default() * w.stiffness_factor * w.torsion_factor,
//             ei_flap_nm2: w.ei_flap_nm2.unwrap_or_default() * w.stiffness_factor,
//             ei_chord_nm2: w.ei_chord_nm2.unwrap_or_default(),
//             support,
//             elements: w.elements,
//         },
//     }
// }
//
// pub fn run(config: &TaskConfig, sink: &mut dyn TaskSink, progress: &dyn Progress) -> TaskOutcome {
//     let (Some(loads), Some(newton)) = (config.loads.clone(), config.newton.clone()) else {
//         return TaskOutcome::Failed("structural_static needs loads and newton (resolver bug)".into());
//     };
//     let model = match wing_definition(&config.wing).beam_model(loads.gravity) {
//         Ok(m) => m,
//         Err(e) => return TaskOutcome::Failed(format!("beam model: {e}")),
//     };
//     let l = crate::beam::StaticLoads { tip_force_n: loads.tip_force_n, tip_moment_nm: loads.tip_moment_nm, follower: loads.follower };
//     let settings = crate::beam::NewtonSettings { max_iterations: newton.max_iterations, tolerance: newton.tolerance, load_steps: newton.load_steps };
//     progress.set_total(newton.load_steps as u64);
//     let sol = match crate::beam::solve_static(&model, &l, &settings) {
//         Ok(s) => s,
//         Err(e) => return TaskOutcome::Failed(format!("static solve: {e}")),
//     };
//     progress.advance(newton.load_steps as u64);
//     sink.beam_snapshot(0, 0.0, &sol.node_positions_m, &sol.node_crv);
//     if let Some(tip) = sol.node_positions_m.last() {
//         sink.metric("tip_x_m", tip[0], "m");
//         sink.metric("tip_y_m", tip[1], "m");
//         sink.metric("tip_z_m", tip[2], "m");
//     }
//     sink.metric("newton_iterations", sol.iterations as f64, "1");
//     if let Some(r) = sol.residual_history.last() { sink.metric("final_residual", *r, "1"); }
//     match sol.status {
//         crate::beam::SolveStatus::Converged => TaskOutcome::Ok,
//         crate::beam::SolveStatus::MaxIterations => TaskOutcome::MaxIterations(format!("Newton stopped after {} iterations", sol.iterations)),
//         crate::beam::SolveStatus::Diverged => TaskOutcome::Diverged(format!("Newton diverged after {} iterations", sol.iterations)),
//     }
// }
