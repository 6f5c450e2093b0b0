//! `modal`: natural frequencies of the beam.
//!
//! Placeholder until `crate::wing::WingDefinition` and `crate::beam::solve_modal` are merged:
//! the task is recorded as failed with [`BEAM_NOT_AVAILABLE`]. The adapter to enable at merge
//! is kept below, written against the planned API.

use crate::study::sink::{Progress, TaskOutcome, TaskSink};
use crate::study::task::TaskConfig;

/// Reason recorded while the beam solver is not merged.
pub const BEAM_NOT_AVAILABLE: &str = "beam solver not yet available";

/// Run a modal task.
pub fn run(_config: &TaskConfig, _sink: &mut dyn TaskSink, _progress: &dyn Progress) -> TaskOutcome {
    TaskOutcome::Failed(BEAM_NOT_AVAILABLE.to_owned())
}

// The adapter against the planned beam API (enable at merge):
//
// pub fn run(config: &TaskConfig, sink: &mut dyn TaskSink, progress: &dyn Progress) -> TaskOutcome {
//     let modal = config.modal.clone().unwrap_or_default();
//     let wing = super::structural_static::wing_definition(&config.wing);
//     let gravity = modal.gravity && modal.about == crate::study::spec::ModalAbout::Static;
//     let model = match wing.beam_model(gravity) {
//         Ok(m) => m,
//         Err(e) => return TaskOutcome::Failed(format!("beam model: {e}")),
//     };
//     let settings = crate::beam::ModalSettings { modes: modal.modes, about: /* map modal.about */ };
//     progress.set_total(1);
//     let sol = match crate::beam::solve_modal(&model, &settings) {
//         Ok(s) => s,
//         Err(e) => return TaskOutcome::Failed(format!("modal solve: {e}")),
//     };
//     progress.advance(1);
//     for (i, (f, z)) in sol.frequencies_hz.iter().zip(&sol.damping_ratio).enumerate() {
//         sink.mode(crate::study::sink::ModeRow::from_frequency(None, i, *f, *z));
//         sink.metric(&format!("freq_{i}_hz"), *f, "Hz");
//     }
//     TaskOutcome::Ok
// }
