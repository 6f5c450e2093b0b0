//! Aeroelastic coupling of the beam and the UVLM: the coupled model and its load and
//! displacement transfer, the static aeroelastic equilibrium and trim (the paper's Sec. III.A
//! and Fig. 2).

pub mod control_input;
pub mod controls;
pub mod dynamics;
pub mod flutter;
pub mod flutter_eigen;
pub mod flutter_settings;
pub mod gust_encounter;
pub mod identification;
pub mod model;
pub mod statics;
pub mod trim;

pub use control_input::{AileronInput, ControlInput, NoInput, Pairing, SurfaceSchedule, SurfaceSchedules};
pub use controls::{AileronLayout, ControlLayout, ControlSurface, LatticeSurface, Side};
pub use dynamics::{
    AeroelasticSimulation, DynamicCouplingSettings, LatticeMotion, StepRecord, StepStatus, Timing,
};
pub use flutter::{
    CriticalMode, FlutterMethod, FlutterProblem, FlutterRoot, FlutterSettings, FlutterSolution,
    FlutterStatus, PointStatus, SpeedPoint, SpeedState, analyse_speed, flutter_analysis,
    newmark_damping_ratio, symmetric_flutter_model,
};
pub use gust_encounter::{GustEncounter, GustVelocity};
pub use identification::{IdentifiedRoot, PencilSettings, damped_cosine, matrix_pencil};
pub use model::AeroelasticModel;
pub use statics::{
    FlightCondition, StaticAeroelasticSolution, StaticCouplingSettings, solve_static_aeroelastic,
};
pub use trim::{TrimSettings, TrimSolution, trim};

/// Errors of the coupled analyses.
#[derive(Debug, thiserror::Error)]
pub enum AeroelasticError {
    /// A beam model or solver error.
    #[error(transparent)]
    Beam(#[from] crate::beam::BeamError),
    /// A UVLM model or solver error.
    #[error(transparent)]
    Uvlm(#[from] crate::uvlm::UvlmError),
    /// Settings out of range.
    #[error("invalid settings: {0}")]
    InvalidSettings(String),
    /// The linearisation about an equilibrium failed.
    #[error(transparent)]
    Linear(#[from] crate::linear::LinearError),
}

/// Ranges shared by the relaxed fixed-point iterations (static and dynamic coupling):
/// at least one iteration, a tolerance in (0, 1) and a relaxation factor in (0, 1].
pub(crate) fn check_iteration(max_iterations: usize, tolerance: f64, relaxation: f64) -> Result<(), String> {
    if max_iterations == 0 {
        return Err("max_iterations must be at least 1".into());
    }
    if !(tolerance > 0.0 && tolerance < 1.0) {
        return Err("tolerance must be in (0, 1)".into());
    }
    if !(relaxation > 0.0 && relaxation <= 1.0) {
        return Err("relaxation must be in (0, 1]".into());
    }
    Ok(())
}
