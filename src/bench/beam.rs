//! Beam benchmarks: one Newton iteration of the hinged HALE wing, and its static solve.

use super::BenchReport;

/// Run the beam benchmarks.
pub fn run() -> Result<BenchReport, crate::Error> {
    Ok(BenchReport::default())
}
