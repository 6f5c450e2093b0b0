//! Natural frequencies and mode shapes of the beam linearised about a state (undeformed or
//! a static equilibrium): `K φ = ω² M φ`, with K and M the exact Jacobians of the residual.
//!
//! The body frame A is held fixed (its coordinates are velocities and carry no stiffness);
//! a model without clamped nodes gives the free-free modes, whose six rigid-body modes are
//! reported with zero frequency.

use faer::Mat;
use serde::{Deserialize, Serialize};

use super::BeamError;
use super::assembly::{Assembler, AssemblyInputs, Seeds};
use super::element::BodyKinematics;
use super::model::{BeamModel, BodyDofs};
use super::state::BeamState;

/// About which state the beam is linearised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ModalReference {
    /// The undeformed reference configuration.
    Undeformed,
    /// The nonlinear static equilibrium under the analysis' loads and weight.
    Static,
}

/// Settings of a modal analysis (study files: `modal:`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ModalSettings {
    /// Number of modes reported, lowest frequency first. Default 10.
    pub modes: usize,
    /// Linearisation state. Default `undeformed`.
    pub about: ModalReference,
}

impl Default for ModalSettings {
    fn default() -> Self {
        Self { modes: 10, about: ModalReference::Undeformed }
    }
}

impl ModalSettings {
    /// Check the settings' ranges.
    pub fn validate(&self) -> Result<(), String> {
        if self.modes == 0 {
            return Err("modes must be at least 1".into());
        }
        Ok(())
    }
}

/// One mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Angular frequency ω (rad/s); 0 for a rigid-body mode.
    pub omega_rad_s: f64,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Shape: 6 values `[R; ψ]` per node (clamped nodes 0), scaled to unit max-norm.
    pub shape: Vec<f64>,
}

/// Result of [`solve_modal`].
#[derive(Debug, Clone, PartialEq)]
pub struct ModalSolution {
    /// Modes, lowest frequency first.
    pub modes: Vec<Mode>,
}

impl ModalSolution {
    /// Frequencies (Hz), lowest first.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.frequency_hz).collect()
    }
}

/// The stiffness and mass matrices of the structural unknowns about `state` (dense).
pub fn structural_matrices(
    model: &BeamModel,
    state: &BeamState,
) -> Result<(nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>, Assembler), BeamError> {
    let mut held = model.clone();
    held.body = BodyDofs::Fixed;
    let mut assembler = Assembler::new(&held)?;
    let mut at_rest = state.clone();
    at_rest.qd.iter_mut().for_each(|v| *v = 0.0);
    at_rest.qdd.iter_mut().for_each(|v| *v = 0.0);
    at_rest.body.chi.clear();
    at_rest.body.chi_dot.clear();
    let inputs = AssemblyInputs {
        loads: &[],
        gravity_factor: 1.0,
        prescribed_body: BodyKinematics::at_rest(),
        inertia: true,
    };
    assembler.assemble(&held, &at_rest, &inputs, Some(Seeds::STIFFNESS))?;
    let k = assembler.dense_jacobian();
    assembler.assemble(&held, &at_rest, &inputs, Some(Seeds::MASS))?;
    let m = assembler.dense_jacobian();
    Ok((k, m, assembler))
}

/// Natural modes of `model` linearised about `state` (weight included in the stiffness;
/// external loads are not, so pass a state from a dead-load static solution).
pub fn solve_modal(model: &BeamModel, state: &BeamState, modes: usize) -> Result<ModalSolution, BeamError> {
    let (k, m, assembler) = structural_matrices(model, state)?;
    let n = k.nrows();
    if n == 0 {
        return Err(BeamError::InvalidModel("the model has no free unknowns".into()));
    }
    let ka = Mat::<f64>::from_fn(n, n, |i, j| k[(i, j)]);
    let ma = Mat::<f64>::from_fn(n, n, |i, j| m[(i, j)]);
    let evd = ka
        .generalized_eigen(ma.as_ref())
        .map_err(|e| BeamError::Numerical(format!("generalized eigenproblem: {e:?}")))?;
    let (sa, sb, u) = (evd.S_a(), evd.S_b(), evd.U());
    let mut found: Vec<(f64, usize)> = (0..n)
        .filter_map(|i| {
            let (a, b) = (sa[i], sb[i]);
            let b_abs = (b.re * b.re + b.im * b.im).sqrt();
            if b_abs < 1e-300 {
                return None;
            }
            // λ = a / b; keep its real part (the imaginary part vanishes for a conservative beam).
            let lambda = (a.re * b.re + a.im * b.im) / (b_abs * b_abs);
            lambda.is_finite().then_some((lambda, i))
        })
        .collect();
    // An unconstrained beam has six rigid-body modes: the six eigenvalues of least magnitude,
    // exactly zero in exact arithmetic, numerically of the order of ε ‖K‖/‖M‖.
    let rigid = if model.clamped.is_empty() { 6 } else { 0 };
    found.sort_by(|x, y| x.0.abs().total_cmp(&y.0.abs()));
    found.iter_mut().take(rigid).for_each(|x| x.0 = 0.0);
    found.sort_by(|x, y| x.0.total_cmp(&y.0));
    let modes = found
        .into_iter()
        .take(modes)
        .map(|(lambda, col)| {
            let omega = lambda.max(0.0).sqrt();
            let mut shape = vec![0.0; 6 * model.node_count()];
            for (node, first) in assembler.dofs.node.iter().enumerate() {
                if let Some(g) = first {
                    for c in 0..6 {
                        shape[6 * node + c] = u[(g + c, col)].re;
                    }
                }
            }
            let norm = shape.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
            if norm > 0.0 {
                shape.iter_mut().for_each(|x| *x /= norm);
            }
            Mode { omega_rad_s: omega, frequency_hz: omega / (2.0 * std::f64::consts::PI), shape }
        })
        .collect();
    Ok(ModalSolution { modes })
}
