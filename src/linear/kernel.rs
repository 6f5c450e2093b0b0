//! The Biot–Savart segment kernel and its exact Jacobian.
//!
//! The velocity induced at `p` by a straight vortex segment `a → b` of circulation Γ with
//! the smooth core δ of the nonlinear kernel (`uvlm::biot_savart`) is, with `r1 = p − a`,
//! `r2 = p − b`, `r0 = r1 − r2 = b − a` and `c = r1 × r2`,
//!
//! ```text
//! v = c · g (r0·r1 |r2| − r0·r2 |r1|) / (|r1| |r2| (|c|² + δ² |r0|²) + tiny),   g = Γ/(4π).
//! ```
//!
//! It depends on `p`, `a` and `b` through `r1` and `r2` only, so its Jacobian is the two
//! 3 × 3 blocks `∂v/∂r1` and `∂v/∂r2`: `∂v/∂p = ∂v/∂r1 + ∂v/∂r2`, `∂v/∂a = −∂v/∂r1`,
//! `∂v/∂b = −∂v/∂r2`. They are computed exactly by evaluating the same expression once in
//! dual numbers with six derivative slots (`r1`, `r2`).

use nalgebra::{Matrix3, Vector3};
use num_dual::{DualNum, DualSVec64};

use crate::math::dual::{seeded3, split};

/// The nonlinear kernel's guard against 0/0 on the segment's line (m⁴ m²).
const TINY: f64 = f64::MIN_POSITIVE;

/// The induced velocity and its Jacobian at one target.
#[derive(Debug, Clone, Copy)]
pub struct SegmentJacobian {
    /// Induced velocity `v` (m/s).
    pub velocity: Vector3<f64>,
    /// `∂v/∂r1`, `r1 = p − a` (1/s).
    pub d_r1: Matrix3<f64>,
    /// `∂v/∂r2`, `r2 = p − b` (1/s).
    pub d_r2: Matrix3<f64>,
}

impl SegmentJacobian {
    /// `∂v/∂p` (1/s).
    pub fn d_target(&self) -> Matrix3<f64> {
        self.d_r1 + self.d_r2
    }
    /// `∂v/∂a` (1/s).
    pub fn d_start(&self) -> Matrix3<f64> {
        -self.d_r1
    }
    /// `∂v/∂b` (1/s).
    pub fn d_end(&self) -> Matrix3<f64> {
        -self.d_r2
    }
}

/// Velocity (m/s) induced at `p` by the segment `a → b` (m) with `g = Γ/(4π)` (m²/s) and
/// `delta2 = δ²` (m²), and its Jacobian. A target on a segment end (where the nonlinear
/// kernel gives zero) gets zero velocity and Jacobian.
pub fn segment_jacobian(
    p: &Vector3<f64>,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    g: f64,
    delta2: f64,
) -> SegmentJacobian {
    let (r1, r2) = (p - a, p - b);
    if r1.norm_squared() == 0.0 || r2.norm_squared() == 0.0 {
        return SegmentJacobian {
            velocity: Vector3::zeros(),
            d_r1: Matrix3::zeros(),
            d_r2: Matrix3::zeros(),
        };
    }
    if a == b {
        return zero_length_segment(&r1, g);
    }
    let r1d: Vector3<DualSVec64<6>> = seeded3(&r1, 0, 1.0);
    let r2d: Vector3<DualSVec64<6>> = seeded3(&r2, 3, 1.0);
    let r0 = r1d - r2d;
    let c = r1d.cross(&r2d);
    let n1 = r1d.dot(&r1d).sqrt();
    let n2 = r2d.dot(&r2d).sqrt();
    let num = (r0.dot(&r1d) * n2 - r0.dot(&r2d) * n1) * g;
    let den = n1 * n2 * (c.dot(&c) + r0.dot(&r0) * delta2) + TINY;
    let v = c * (num / den);
    let (velocity, d) = split(&v);
    SegmentJacobian {
        velocity,
        d_r1: d.fixed_columns::<3>(0).into_owned(),
        d_r2: d.fixed_columns::<3>(3).into_owned(),
    }
}

/// Velocity (m/s) induced at `p` by the segment `a → b` and its gradient `∂v/∂p` (1/s)
/// alone, for segments whose ends do not move (arguments as [`segment_jacobian`]). Moving
/// p moves `r1` and `r2` together and keeps `r0`, so with `f = num/den`
///
/// ```text
/// ∂c/∂p = [r0×],   ∂num/∂p = g ((|r2| − |r1|) r0 + (r0·r1) r2/|r2| − (r0·r2) r1/|r1|)ᵀ,
/// ∂den/∂p = (|r2| r1/|r1| + |r1| r2/|r2|)ᵀ (|c|² + δ²|r0|²) + 2 |r1| |r2| cᵀ [r0×],
/// ∂v/∂p = f [r0×] + c (∂num/∂p − f ∂den/∂p)/den,
/// ```
///
/// written out by hand (the kernel's cheapest exact gradient; checked against the
/// dual-number Jacobian in the tests).
pub fn segment_gradient(
    p: &Vector3<f64>,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    g: f64,
    delta2: f64,
) -> (Vector3<f64>, Matrix3<f64>) {
    let (r1, r2) = (p - a, p - b);
    if r1.norm_squared() == 0.0 || r2.norm_squared() == 0.0 || a == b {
        return (Vector3::zeros(), Matrix3::zeros());
    }
    let r0 = r1 - r2;
    let c = r1.cross(&r2);
    let (n1, n2) = (r1.norm(), r2.norm());
    let (u1, u2) = (r1 / n1, r2 / n2);
    let (d1, d2) = (r0.dot(&r1), r0.dot(&r2));
    let num = (d1 * n2 - d2 * n1) * g;
    let core = c.norm_squared() + r0.norm_squared() * delta2;
    let den = n1 * n2 * core + TINY;
    let f = num / den;
    let r0x = r0.cross_matrix();
    let d_num = (r0 * (n2 - n1) + u2 * d1 - u1 * d2) * g;
    let d_den = (u1 * n2 + u2 * n1) * core + r0x.transpose() * c * (2.0 * n1 * n2);
    let d_f = (d_num - d_den * f) / den;
    (c * f, r0x * f + c * d_f.transpose())
}

/// A segment of zero length (the spanwise edges of a control surface's sliver column at
/// β = 0) induces nothing, but opening it does: for `b − a = dl` small the kernel tends to
/// `v = g (dl × r)/|r|³` with `r = p − a` (the core changes this by a factor
/// `1 − O(δ²/(|r|² sin²θ))`, θ between dl and r, below 1e-6 at the lattice's collocation
/// points and edge midpoints), so `∂v/∂r1 = −g [r×]/|r|³ = −∂v/∂r2`. A dual evaluation of the
/// kernel itself at `a = b` is 0/0 and would miss this.
fn zero_length_segment(r: &Vector3<f64>, g: f64) -> SegmentJacobian {
    let block = r.cross_matrix() * (g / r.norm().powi(3));
    SegmentJacobian { velocity: Vector3::zeros(), d_r1: -block, d_r2: block }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uvlm::biot_savart::{FRAC_1_4PI, segment_velocity};

    fn kernel(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>, g: f64, d2: f64) -> Vector3<f64> {
        Vector3::from(segment_velocity((*p).into(), (*a).into(), (*b).into(), g, d2))
    }

    /// The dual evaluation reproduces the nonlinear kernel's velocity (round-off) and its
    /// Jacobian blocks agree with central differences of that kernel (1e-7 relative).
    #[test]
    fn jacobian_matches_central_differences_of_the_kernel() {
        let (a, b) = (Vector3::new(0.1, -0.3, 0.05), Vector3::new(0.9, 0.4, -0.1));
        let p = Vector3::new(0.35, 0.2, 0.45);
        let (g, d2) = (1.3 * FRAC_1_4PI, 1e-4);
        let j = segment_jacobian(&p, &a, &b, g, d2);
        let v = kernel(&p, &a, &b, g, d2);
        assert!((j.velocity - v).norm() <= 1e-14 * v.norm(), "{} vs {}", j.velocity, v);
        let h = 1e-6;
        let blocks = [(j.d_target(), 0), (j.d_start(), 1), (j.d_end(), 2)];
        for (block, which) in blocks {
            for k in 0..3 {
                let mut e = Vector3::zeros();
                e[k] = h;
                let shifted = |s: f64| {
                    let (mut pp, mut aa, mut bb) = (p, a, b);
                    [&mut pp, &mut aa, &mut bb][which].axpy(s, &e, 1.0);
                    kernel(&pp, &aa, &bb, g, d2)
                };
                let fd = (shifted(1.0) - shifted(-1.0)) / (2.0 * h);
                let err = (block.column(k) - fd).norm() / block.norm();
                assert!(err < 1e-7, "block {which}, column {k}: {err:e}");
            }
        }
    }

    /// The three-slot gradient equals the six-slot Jacobian's `∂v/∂p` and velocity
    /// (round-off, 1e-13 relative).
    #[test]
    fn gradient_alone_matches_the_full_jacobian() {
        let (a, b) = (Vector3::new(0.1, -0.3, 0.05), Vector3::new(0.9, 0.4, -0.1));
        let p = Vector3::new(0.35, 0.2, 0.45);
        let (g, d2) = (1.3 * FRAC_1_4PI, 1e-4);
        let j = segment_jacobian(&p, &a, &b, g, d2);
        let (v, grad) = segment_gradient(&p, &a, &b, g, d2);
        assert!((v - j.velocity).norm() <= 1e-14 * v.norm());
        let err = (grad - j.d_target()).norm() / grad.norm();
        assert!(err < 1e-13, "{err:e}");
    }

    /// Opening a zero-length segment: the Jacobian's end block against central differences
    /// of the kernel about a = b (the kernel is odd in b − a there, so the difference is
    /// exact but for the core's directional factor, 1 − 1e-10 sin⁻²θ here; tolerance 1e-6).
    #[test]
    fn zero_length_segment_opens_like_a_vortex_element() {
        let a = Vector3::new(0.2, 0.1, -0.3);
        let p = Vector3::new(0.9, -0.4, 0.35);
        let (g, d2) = (0.7 * FRAC_1_4PI, 1e-10);
        let j = segment_jacobian(&p, &a, &a, g, d2);
        let h = 1e-6;
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            let fd = (kernel(&p, &a, &(a + e), g, d2) - kernel(&p, &a, &(a - e), g, d2)) / (2.0 * h);
            let err = (j.d_end().column(k) - fd).norm() / j.d_end().norm();
            assert!(err < 1e-6, "column {k}: {err:e}");
        }
        assert_eq!(j.velocity, Vector3::zeros());
    }
}
