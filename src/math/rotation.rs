//! Rotation parametrisations: skew matrices, Cartesian rotation vectors (CRV), quaternions.
