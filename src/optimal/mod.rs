//! Single-shooting optimal control (paper Sec. II.B): the B-spline control
//! parametrisation and its actuator limits ([`control`]), the nonlinear programme and its
//! finite-difference gradients ([`problem`]), and an SLSQP-class SQP on Clarabel ([`sqp`]).

pub mod control;
pub mod problem;
mod qp;
pub mod settings;
pub mod sqp;

pub use control::{BSplineControl, BoundMethod, ControlParametrisation};
pub use problem::{Evaluation, Gradients, LinearConstraints, Problem};
pub use settings::{GradientMethod, LineSearchSettings, SqpSettings};
pub use sqp::{Iterate, IterateLog, IterateSink, NoSink, SqpError, SqpResult, SqpStatus, minimise};
