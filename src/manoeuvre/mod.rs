//! Manoeuvres: prescribed control inputs and the metrics of a roll manoeuvre.

pub mod inputs;

pub use inputs::{AileronInput, PiecewiseLinear};
