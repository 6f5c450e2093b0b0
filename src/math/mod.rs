//! Rotations (CRV, quaternions, skew matrices, tangent operator) and B-splines.

pub mod rotation;
pub mod banded_lu;
