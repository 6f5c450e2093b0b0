//! Rotations (CRV, quaternions, skew matrices, tangent operator) and B-splines.

pub mod banded_lu;
pub mod bspline;
pub mod rotation;
