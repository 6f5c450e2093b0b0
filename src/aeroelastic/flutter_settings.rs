//! Settings of the flutter analysis ([`super::flutter`]): the speed sweep, the free
//! responses and their identification, in one struct with defaults and validation.

use serde::{Deserialize, Serialize};

/// How the roots at each speed are found.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FlutterMethod {
    /// Time-domain identification: a free response of the nonlinear coupled model with a
    /// prescribed wake, its roots by the matrix pencil ([`super::identification`]).
    #[default]
    Identification,
    /// The eigenvalues of the coupled step linearised about the equilibrium
    /// ([`crate::linear`]; frozen wake geometry, the beam in a basis of `basis_modes`
    /// structural modes), each root continued from the previous speed.
    Eigenvalues,
}

/// Settings of the flutter analysis (study files: `flutter:`; the sweep fields, `modes`,
/// `refine_tolerance_mps`, `method` and `basis_modes` are those of the study's `FlutterSpec`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct FlutterSettings {
    /// How the roots are found. Default `identification`.
    pub method: FlutterMethod,
    /// Structural modes (symmetric ones for a full-span wing) spanning the beam's unknowns
    /// in the eigenvalue method (≥ 1; the Galerkin reduction of the beam equations).
    /// Default 12: on the paper's flutter case the critical root moves by 2e-4 in ζ and
    /// 0.02 % in frequency against all the beam's unknowns (tests/flutter_eigenvalues.rs).
    pub basis_modes: usize,
    /// Lowest speed of the sweep (m/s, > 0). Default 10.
    pub speed_min_mps: f64,
    /// Highest speed of the sweep (m/s, > `speed_min_mps`); included when it lies on the
    /// grid of `speed_step_mps`. Default 40.
    pub speed_max_mps: f64,
    /// Step of the sweep (m/s, > 0; at most 10 000 speeds). Default 1.
    pub speed_step_mps: f64,
    /// Roots kept per speed, the largest amplitudes (≥ 1). Default 10.
    pub modes: usize,
    /// The bisection refines the flutter bracket until it is this narrow (m/s); 0 disables
    /// it (the flutter speed is then interpolated in the sweep's bracket). Default 0: each
    /// bisection speed costs one more coupled response, so refining is a choice.
    pub refine_tolerance_mps: f64,
    /// Wake length in chords, both of the frozen steady wake and of the unsteady one (–).
    /// Default 30 (the paper's flutter study).
    pub wake_chords: f64,
    /// Simulated time of each free response (s, > 0). Default 3.
    pub duration_s: f64,
    /// Initial part of the response left out of the identification (s, ≥ 0). Default 0.1.
    pub skip_s: f64,
    /// Structural modes (symmetric ones for a full-span wing) whose shapes set the initial
    /// velocities of the identification, or start the roots of the eigenvalue method at the
    /// lowest speed (≥ 1). Default 6.
    pub excited_modes: usize,
    /// Initial velocity of each excited mode at its largest component (m/s or rad/s, > 0).
    /// Default 0.01.
    pub excitation: f64,
    /// Model order of the matrix pencil (poles, a pair counting 2; ≥ 2); roots are kept when
    /// the order 4 lower finds them too. Default 16.
    pub model_order: usize,
    /// Roots with an amplitude below this fraction of the largest one are discarded, and
    /// are not candidates for the critical root (–, in [0, 1)). Default 0.02.
    pub min_amplitude: f64,
    /// Oscillatory roots below this frequency are treated as real (Hz, ≥ 0). Default 0.05.
    pub min_frequency_hz: f64,
    /// Newmark numerical damping d of the responses (overrides the dynamic settings). The
    /// undamped rule (0) lets the stiff axial modes ring and the Newton iterations fail at
    /// coarse time steps; d adds a damping ratio of about d ω Δt / 2 to a mode of angular
    /// frequency ω (0.001 to 0.002 at the paper's flutter point for the default). Default 0.01.
    pub newmark_damping: f64,
    /// Subtract from each identified damping ratio the algorithmic damping ratio that the
    /// Newmark rule gives an undamped oscillator of the root's frequency at this time step
    /// ([`super::flutter::newmark_damping_ratio`]), so that ζ is the aeroelastic one. Default true.
    pub correct_numerical_damping: bool,
    /// A point is unstable when its critical root's damping ratio is below minus this (–, in
    /// [0, 0.1)): the identification scatter of a neutral root (an in-plane mode without
    /// aerodynamic damping, a root that grazes zero) is about 1e-4 to 3e-4. Default 5e-4.
    pub neutral_damping_ratio: f64,
    /// FSI tolerance of the responses (overrides the dynamic settings; the perturbation
    /// loads are small, so it must be tight). Default 1e-7.
    pub fsi_tolerance: f64,
}

/// Largest number of speeds of a sweep.
pub const MAX_SPEEDS: usize = 10_000;

impl Default for FlutterSettings {
    fn default() -> Self {
        Self {
            method: FlutterMethod::Identification,
            basis_modes: 12,
            speed_min_mps: 10.0,
            speed_max_mps: 40.0,
            speed_step_mps: 1.0,
            modes: 10,
            refine_tolerance_mps: 0.0,
            wake_chords: 30.0,
            duration_s: 3.0,
            skip_s: 0.1,
            excited_modes: 6,
            excitation: 0.01,
            model_order: 16,
            min_amplitude: 0.02,
            min_frequency_hz: 0.05,
            newmark_damping: 0.01,
            correct_numerical_damping: true,
            neutral_damping_ratio: 5e-4,
            fsi_tolerance: 1e-7,
        }
    }
}

impl FlutterSettings {
    /// Check the ranges.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.speed_min_mps > 0.0 && self.speed_min_mps.is_finite()) {
            return Err("speed_min_mps must be positive".into());
        }
        if !(self.speed_max_mps > self.speed_min_mps && self.speed_max_mps.is_finite()) {
            return Err("speed_max_mps must exceed speed_min_mps".into());
        }
        if !(self.speed_step_mps > 0.0 && self.speed_step_mps.is_finite()) {
            return Err("speed_step_mps must be positive".into());
        }
        if (self.speed_max_mps - self.speed_min_mps) / self.speed_step_mps > MAX_SPEEDS as f64 {
            return Err(format!("the sweep has more than {MAX_SPEEDS} speeds"));
        }
        if self.modes == 0 {
            return Err("modes must be at least 1".into());
        }
        if self.basis_modes == 0 {
            return Err("basis_modes must be at least 1".into());
        }
        if !(self.refine_tolerance_mps >= 0.0 && self.refine_tolerance_mps.is_finite()) {
            return Err("refine_tolerance_mps must be non-negative".into());
        }
        if !(self.wake_chords > 0.0 && self.wake_chords.is_finite()) {
            return Err("wake_chords must be positive".into());
        }
        if !(self.duration_s > 0.0 && self.duration_s.is_finite()) {
            return Err("duration_s must be positive".into());
        }
        if !(self.skip_s >= 0.0 && self.skip_s < self.duration_s) {
            return Err("skip_s must be in [0, duration_s)".into());
        }
        if self.excited_modes == 0 {
            return Err("excited_modes must be at least 1".into());
        }
        if !(self.excitation > 0.0 && self.excitation.is_finite()) {
            return Err("excitation must be positive".into());
        }
        if self.model_order < 2 {
            return Err("model_order must be at least 2".into());
        }
        if !(0.0..1.0).contains(&self.min_amplitude) {
            return Err("min_amplitude must be in [0, 1)".into());
        }
        if !(self.min_frequency_hz >= 0.0 && self.min_frequency_hz.is_finite()) {
            return Err("min_frequency_hz must be non-negative".into());
        }
        if !(0.0..=0.5).contains(&self.newmark_damping) {
            return Err("newmark_damping must be in [0, 0.5]".into());
        }
        if !(0.0..0.1).contains(&self.neutral_damping_ratio) {
            return Err("neutral_damping_ratio must be in [0, 0.1)".into());
        }
        if !(self.fsi_tolerance > 0.0 && self.fsi_tolerance < 1.0) {
            return Err("fsi_tolerance must be in (0, 1)".into());
        }
        Ok(())
    }

    /// The speeds of the sweep (m/s): `speed_min_mps + i · speed_step_mps` up to
    /// `speed_max_mps` (within 1e-9 steps).
    pub fn speeds(&self) -> Vec<f64> {
        let n = ((self.speed_max_mps - self.speed_min_mps) / self.speed_step_mps + 1e-9).floor() as usize;
        (0..=n).map(|i| self.speed_min_mps + self.speed_step_mps * i as f64).collect()
    }
}
