//! Linearisation of the coupled discrete-time step about an equilibrium (issue 18, in
//! progress): exact first derivatives, no finite differences of the step.
//!
//! How the derivatives are obtained: the UVLM's dependence on the lattice geometry is a sum
//! of Biot–Savart segment kernels composed with linear maps (rings, collocation points) and
//! the normals. The segment kernel is differentiated exactly with dual numbers ([`kernel`],
//! `num-dual`, the same expression as the nonlinear kernel evaluated once with six
//! derivative slots), and the chain rule through the linear maps and `n = d/|d|` is written
//! out by hand. This keeps the cost of the geometric Jacobian at one pass over
//! (collocation point, segment) pairs, the cost of assembling the influence matrix, instead
//! of one dual evaluation of the whole residual per geometric coordinate.
//!
//! - [`non_penetration`]: `δR = A δΓ_b + A_w δΓ_w + R_ζ δζ + R_ζ̇ δζ̇ + R_β δβ + R_β̇ δβ̇`;
//! - [`loads`]: the station loads, `δL = L_ζ δζ + L_ζ̇ δζ̇ + L_β δβ + L_β̇ δβ̇ + L_x δx + L_Γ δΓ_b
//!   + L_Γw δΓ_w + L_Γ̇ δΓ̇_b`;
//! - [`geometry`]: the frozen lattice and the maps between its vertex sets;
//! - [`transfer`]: the beam–lattice transfer (surface, reference points, generalised forces);
//! - [`coupled`]: the coupled beam–UVLM step of a clamped wing as a discrete-time linear system;
//! - [`eigen`]: its eigenvalues near the structural modes (a nonlinear eigenproblem in z).

pub mod coupled;
pub mod eigen;
pub mod geometry;
pub mod kernel;
pub mod loads;
pub mod non_penetration;
pub mod transfer;

pub use loads::{StationLoads, linearise_station_loads};
pub use non_penetration::{NonPenetration, linearise_non_penetration};

/// How the wake's geometry behind its first row enters the linear model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WakeGeometry {
    /// Kept at the equilibrium's shape: the usual frozen-wake model. The derivatives with
    /// respect to the wake vertices are not computed (their blocks have no columns), which
    /// makes the linearisation several times cheaper.
    Frozen,
    /// Convected from the trailing edge's past positions, as the nonlinear prescribed wake.
    Convected,
}

/// Errors of the linearisation.
#[derive(Debug, thiserror::Error)]
pub enum LinearError {
    /// The equilibrium's inputs do not fit the model.
    #[error(transparent)]
    Uvlm(#[from] crate::uvlm::UvlmError),
    /// The linearisation needs undeflected control surfaces at the equilibrium.
    #[error("the linearisation needs an equilibrium with undeflected control surfaces (β = 0, β̇ = 0)")]
    DeflectedEquilibrium,
    /// The beam's matrices could not be assembled.
    #[error(transparent)]
    Beam(#[from] crate::beam::BeamError),
    /// A model the linearisation does not cover yet.
    #[error("not supported: {0}")]
    Unsupported(String),
}
