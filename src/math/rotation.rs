//! Rotation parametrisations: skew matrices, Cartesian rotation vectors (CRV), quaternions.
//!
//! Conventions (Geradin & Cardona 2001, ch. 4):
//! - `crv_to_rotation(ψ)` returns the rotation matrix `C = exp(ψ̃)`, which maps the
//!   components of a vector in the rotated frame (B) to the reference frame (A):
//!   `v_A = C v_B`, i.e. `C = C^{AB}`.
//! - The tangent operator `T(ψ)` relates CRV rates to the angular velocity in the rotated
//!   (material) frame, `Cᵀ Ċ = skew(T(ψ) ψ̇)`, and likewise the curvature `κ = T(ψ) ψ'`.
//!   Its transpose gives the spatial version, `Ċ Cᵀ = skew(T(ψ)ᵀ ψ̇)`.
//!
//! All functions are generic over the scalar so that the beam element can be differentiated
//! with dual numbers; they are exact and smooth at |ψ| → 0 because every coefficient is
//! evaluated as a function of x = |ψ|² (closed form above a threshold, Taylor series below).

use nalgebra::{Matrix3, RealField, Vector3};

/// Below this value of x = |ψ|² the coefficient functions use their Taylor series
/// (truncation error below 1e-17 relative).
const SERIES_THRESHOLD: f64 = 1e-2;

#[inline(always)]
fn c<T: RealField>(x: f64) -> T {
    nalgebra::convert(x)
}

/// The real (f64) part of a generic scalar: the value of a dual number, or the f64 itself.
#[inline]
pub fn real_part<T: RealField>(x: T) -> f64 {
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN)
}

/// The skew-symmetric (cross-product) matrix: `skew(a) b = a × b`.
#[inline]
pub fn skew<T: RealField + Copy>(a: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -a.z, a.y, a.z, z, -a.x, -a.y, a.x, z)
}

/// Coefficients of the rotation and tangent operators as functions of x = φ², φ = |ψ|:
/// `a = sin φ / φ`, `b = (1 − cos φ)/φ²`, `c = (φ − sin φ)/φ³`, and the derivatives
/// `b' = db/dx`, `c' = dc/dx`.
#[derive(Debug, Clone, Copy)]
struct CrvCoefficients<T> {
    a: T,
    b: T,
    c: T,
    db_dx: T,
    dc_dx: T,
}

fn coefficients<T: RealField + Copy>(x: T) -> CrvCoefficients<T> {
    if x < c(SERIES_THRESHOLD) {
        // Horner forms of the Taylor series in x.
        let a = T::one()
            + x * (c::<T>(-1.0 / 6.0)
                + x * (c::<T>(1.0 / 120.0) + x * (c::<T>(-1.0 / 5040.0) + x * c::<T>(1.0 / 362_880.0))));
        let b = c::<T>(0.5)
            + x * (c::<T>(-1.0 / 24.0)
                + x * (c::<T>(1.0 / 720.0) + x * (c::<T>(-1.0 / 40_320.0) + x * c::<T>(1.0 / 3_628_800.0))));
        let cc = c::<T>(1.0 / 6.0)
            + x * (c::<T>(-1.0 / 120.0)
                + x * (c::<T>(1.0 / 5040.0)
                    + x * (c::<T>(-1.0 / 362_880.0) + x * c::<T>(1.0 / 39_916_800.0))));
        let db_dx = c::<T>(-1.0 / 24.0)
            + x * (c::<T>(2.0 / 720.0) + x * (c::<T>(-3.0 / 40_320.0) + x * c::<T>(4.0 / 3_628_800.0)));
        let dc_dx = c::<T>(-1.0 / 120.0)
            + x * (c::<T>(2.0 / 5040.0) + x * (c::<T>(-3.0 / 362_880.0) + x * c::<T>(4.0 / 39_916_800.0)));
        CrvCoefficients { a, b, c: cc, db_dx, dc_dx }
    } else {
        let phi = x.sqrt();
        let (s, co) = (phi.sin(), phi.cos());
        let a = s / phi;
        let b = (T::one() - co) / x;
        let cc = (phi - s) / (x * phi);
        let two = c::<T>(2.0);
        let db_dx = (a - two * b) / (two * x);
        let dc_dx = (b - c::<T>(3.0) * cc) / (two * x);
        CrvCoefficients { a, b, c: cc, db_dx, dc_dx }
    }
}

/// Rotation matrix `C = exp(ψ̃) = I + a ψ̃ + b ψ̃²` of a CRV ψ (rad).
pub fn crv_to_rotation<T: RealField + Copy>(psi: &Vector3<T>) -> Matrix3<T> {
    let k = coefficients(psi.norm_squared());
    let s = skew(psi);
    Matrix3::identity() + s * k.a + s * s * k.b
}

/// Tangent operator `T(ψ) = I − b ψ̃ + c ψ̃²`: `Cᵀ Ċ = skew(T ψ̇)`.
pub fn tangent<T: RealField + Copy>(psi: &Vector3<T>) -> Matrix3<T> {
    let k = coefficients(psi.norm_squared());
    let s = skew(psi);
    Matrix3::identity() - s * k.b + s * s * k.c
}

/// Inverse tangent operator `T⁻¹(ψ) = I + ½ ψ̃ + e ψ̃²`, `e = (1 − a/(2b))/φ²`.
/// Singular at |ψ| = 2π (where `b` vanishes).
pub fn tangent_inverse<T: RealField + Copy>(psi: &Vector3<T>) -> Matrix3<T> {
    let x = psi.norm_squared();
    let e = if x < c(SERIES_THRESHOLD) {
        c::<T>(1.0 / 12.0)
            + x * (c::<T>(1.0 / 720.0) + x * (c::<T>(1.0 / 30_240.0) + x * c::<T>(1.0 / 1_209_600.0)))
    } else {
        let k = coefficients(x);
        (T::one() - k.a / (c::<T>(2.0) * k.b)) / x
    };
    let s = skew(psi);
    Matrix3::identity() + s * c::<T>(0.5) + s * s * e
}

/// Directional derivative of the tangent operator: `D(ψ, v) = ∂(T(ψ) v)/∂ψ` (3×3),
/// so that `δ(T v) = T δv + D(ψ, v) δψ` and `Ṫ ψ̇ = D(ψ, ψ̇) ψ̇`.
pub fn tangent_derivative<T: RealField + Copy>(psi: &Vector3<T>, v: &Vector3<T>) -> Matrix3<T> {
    let k = coefficients(psi.norm_squared());
    let two = c::<T>(2.0);
    let psi_cross_v = psi.cross(v);
    let psi_cross2_v = psi.cross(&psi_cross_v);
    // ∂(ψ̃² v)/∂ψ = (ψ·v) I + ψ vᵀ − 2 v ψᵀ
    let d_sq = Matrix3::identity() * psi.dot(v) + psi * v.transpose() - v * psi.transpose() * two;
    skew(v) * k.b - psi_cross_v * psi.transpose() * (two * k.db_dx)
        + d_sq * k.c
        + psi_cross2_v * psi.transpose() * (two * k.dc_dx)
}

/// The rotation, tangent and tangent-derivative operators of one CRV applied to vectors
/// (Rodrigues' form, cross products only): much cheaper than forming the matrices when the
/// scalar is a dual number.
#[derive(Debug, Clone, Copy)]
pub struct CrvOperators<T: RealField + Copy> {
    psi: Vector3<T>,
    k: CrvCoefficients<T>,
}

impl<T: RealField + Copy> CrvOperators<T> {
    /// The operators of ψ (rad).
    pub fn new(psi: &Vector3<T>) -> Self {
        Self { psi: *psi, k: coefficients(psi.norm_squared()) }
    }

    /// `C v = v + a ψ × v + b ψ × (ψ × v)`.
    pub fn rotate(&self, v: &Vector3<T>) -> Vector3<T> {
        let pv = self.psi.cross(v);
        v + pv * self.k.a + self.psi.cross(&pv) * self.k.b
    }

    /// `Cᵀ v = v − a ψ × v + b ψ × (ψ × v)`.
    pub fn rotate_transpose(&self, v: &Vector3<T>) -> Vector3<T> {
        let pv = self.psi.cross(v);
        v - pv * self.k.a + self.psi.cross(&pv) * self.k.b
    }

    /// `T v = v − b ψ × v + c ψ × (ψ × v)`.
    pub fn tangent(&self, v: &Vector3<T>) -> Vector3<T> {
        let pv = self.psi.cross(v);
        v - pv * self.k.b + self.psi.cross(&pv) * self.k.c
    }

    /// `Tᵀ v = v + b ψ × v + c ψ × (ψ × v)`.
    pub fn tangent_transpose(&self, v: &Vector3<T>) -> Vector3<T> {
        let pv = self.psi.cross(v);
        v + pv * self.k.b + self.psi.cross(&pv) * self.k.c
    }

    /// `D(ψ, a) w` with `D(ψ, a) = ∂(T(ψ) a)/∂ψ` (see [`tangent_derivative`]).
    pub fn tangent_derivative_apply(&self, a: &Vector3<T>, w: &Vector3<T>) -> Vector3<T> {
        let two = c::<T>(2.0);
        let p = &self.psi;
        let pa = p.cross(a);
        let ppa = p.cross(&pa);
        let pw = p.dot(w);
        a.cross(w) * self.k.b - pa * (two * self.k.db_dx * pw)
            + (w * p.dot(a) + p * a.dot(w) - a * (two * pw)) * self.k.c
            + ppa * (two * self.k.dc_dx * pw)
    }

    /// `D(ψ, a)ᵀ m`.
    pub fn tangent_derivative_transpose_apply(&self, a: &Vector3<T>, m: &Vector3<T>) -> Vector3<T> {
        let two = c::<T>(2.0);
        let p = &self.psi;
        let pa = p.cross(a);
        let ppa = p.cross(&pa);
        m.cross(a) * self.k.b - p * (two * self.k.db_dx * pa.dot(m))
            + (m * p.dot(a) + a * p.dot(m) - p * (two * a.dot(m))) * self.k.c
            + p * (two * self.k.dc_dx * ppa.dot(m))
    }
}

/// The CRV of a rotation matrix (f64), with |ψ| ≤ π. Goes through the quaternion, which
/// is well conditioned for every angle.
pub fn rotation_to_crv(rot: &Matrix3<f64>) -> Vector3<f64> {
    Quaternion::from_rotation(rot).to_crv()
}

/// The equivalent CRV with |ψ| ≤ π: `ψ (1 − 2π/|ψ|)` when |ψ| > π (same rotation).
pub fn crv_rescale(psi: &Vector3<f64>) -> Vector3<f64> {
    let phi = psi.norm();
    if phi <= std::f64::consts::PI {
        return *psi;
    }
    let turns = ((phi + std::f64::consts::PI) / (2.0 * std::f64::consts::PI)).floor();
    psi * (1.0 - 2.0 * std::f64::consts::PI * turns / phi)
}

/// Of the CRVs equivalent to `psi` (ψ + 2πk ψ/|ψ|, k integer), the one closest to `near`.
///
/// Generic so that the (smooth, for fixed k) map carries derivatives; used to make the
/// nodal CRVs of one element consistent before they are interpolated.
pub fn crv_unwrap_near<T: RealField + Copy>(psi: &Vector3<T>, near: &Vector3<f64>) -> Vector3<T> {
    let re: Vector3<f64> = psi.map(real_part);
    let phi = re.norm();
    if phi < 1e-12 {
        return *psi;
    }
    let axis = re / phi;
    let two_pi = 2.0 * std::f64::consts::PI;
    // Choose k minimising |ψ + 2πk n − near| along the axis n.
    let k = ((near.dot(&axis) - phi) / two_pi).round();
    if k == 0.0 {
        return *psi;
    }
    let norm = psi.norm();
    psi * (T::one() + c::<T>(two_pi * k) / norm)
}

/// A unit quaternion ζ = (ζ₀, ζ_v) representing the rotation matrix `C(ζ)` with
/// `C = (ζ₀² − ζ_vᵀζ_v) I + 2 ζ_v ζ_vᵀ + 2 ζ₀ ζ̃_v` (so that `C = crv_to_rotation(ψ)` for
/// ζ = (cos(φ/2), sin(φ/2) ψ/φ)).
///
/// Used for the attitude of the body frame A in G: `C^{GA} = C(ζ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quaternion {
    /// Scalar part ζ₀.
    pub w: f64,
    /// Vector part ζ_v.
    pub v: Vector3<f64>,
}

impl Quaternion {
    /// The identity rotation.
    pub fn identity() -> Self {
        Self { w: 1.0, v: Vector3::zeros() }
    }

    /// The quaternion of a CRV (rad).
    pub fn from_crv(psi: &Vector3<f64>) -> Self {
        let phi = psi.norm();
        if phi < 1e-12 {
            return Self { w: 1.0, v: psi * 0.5 }.normalized();
        }
        Self { w: (0.5 * phi).cos(), v: psi * ((0.5 * phi).sin() / phi) }
    }

    /// The CRV of this rotation, |ψ| ≤ π.
    pub fn to_crv(&self) -> Vector3<f64> {
        let q = if self.w < 0.0 { Self { w: -self.w, v: -self.v } } else { *self };
        let s = q.v.norm();
        if s < 1e-12 {
            return q.v * 2.0;
        }
        let phi = 2.0 * s.atan2(q.w);
        q.v * (phi / s)
    }

    /// The rotation matrix `C(ζ)`.
    pub fn to_rotation(&self) -> Matrix3<f64> {
        let (w, v) = (self.w, self.v);
        Matrix3::identity() * (w * w - v.dot(&v)) + v * v.transpose() * 2.0 + skew(&v) * (2.0 * w)
    }

    /// The quaternion of a rotation matrix (Shepperd's method, well conditioned).
    pub fn from_rotation(m: &Matrix3<f64>) -> Self {
        let tr = m.trace();
        let candidates = [tr, m[(0, 0)], m[(1, 1)], m[(2, 2)]];
        let (imax, _) = candidates
            .iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |acc, (i, &x)| if x > acc.1 { (i, x) } else { acc });
        let q = match imax {
            0 => {
                let w = 0.5 * (1.0 + tr).sqrt();
                let f = 0.25 / w;
                Self {
                    w,
                    v: Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]) * f,
                }
            }
            1 => {
                let x = 0.5 * (1.0 + 2.0 * m[(0, 0)] - tr).sqrt();
                let f = 0.25 / x;
                Self {
                    w: (m[(2, 1)] - m[(1, 2)]) * f,
                    v: Vector3::new(x, (m[(0, 1)] + m[(1, 0)]) * f, (m[(0, 2)] + m[(2, 0)]) * f),
                }
            }
            2 => {
                let y = 0.5 * (1.0 + 2.0 * m[(1, 1)] - tr).sqrt();
                let f = 0.25 / y;
                Self {
                    w: (m[(0, 2)] - m[(2, 0)]) * f,
                    v: Vector3::new((m[(0, 1)] + m[(1, 0)]) * f, y, (m[(1, 2)] + m[(2, 1)]) * f),
                }
            }
            _ => {
                let z = 0.5 * (1.0 + 2.0 * m[(2, 2)] - tr).sqrt();
                let f = 0.25 / z;
                Self {
                    w: (m[(1, 0)] - m[(0, 1)]) * f,
                    v: Vector3::new((m[(0, 2)] + m[(2, 0)]) * f, (m[(1, 2)] + m[(2, 1)]) * f, z),
                }
            }
        };
        q.normalized()
    }

    /// This quaternion scaled to unit norm.
    pub fn normalized(&self) -> Self {
        let n = (self.w * self.w + self.v.norm_squared()).sqrt();
        Self { w: self.w / n, v: self.v / n }
    }

    /// Hamilton product `self ⊗ other`: the rotation `C(self) C(other)`.
    pub fn mul(&self, other: &Self) -> Self {
        Self {
            w: self.w * other.w - self.v.dot(&other.v),
            v: other.v * self.w + self.v * other.w + self.v.cross(&other.v),
        }
    }

    /// Rate of the quaternion of `C^{GA}` for the body angular velocity ω_A (rad/s, in A):
    /// ζ̇₀ = −½ ω_Aᵀ ζ_v, ζ̇_v = ½ (ζ₀ ω_A + ζ̃_v ω_A).
    ///
    /// The paper's eq. (2) writes the same kinematics for the quaternion of the inverse
    /// rotation (`C^{AG}`), whose vector part has the opposite sign.
    pub fn rate(&self, omega_a: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let w_dot = -0.5 * omega_a.dot(&self.v);
        let v_dot = (omega_a * self.w + self.v.cross(omega_a)) * 0.5;
        (w_dot, v_dot)
    }

    /// Advance the attitude by a body rotation at constant angular velocity ω_A (rad/s, in A)
    /// over `dt` (s): `C^{GA}(t + dt) = C^{GA}(t) exp(ω̃_A dt)`. Exact for constant ω_A and
    /// norm-preserving.
    pub fn advanced(&self, omega_a: &Vector3<f64>, dt: f64) -> Self {
        self.mul(&Self::from_crv(&(omega_a * dt))).normalized()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn max_abs(m: &Matrix3<f64>) -> f64 {
        m.iter().fold(0.0_f64, |a, x| a.max(x.abs()))
    }

    fn sample_crvs() -> Vec<Vector3<f64>> {
        vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1e-7, -2e-7, 3e-8),
            Vector3::new(0.03, -0.05, 0.02),
            Vector3::new(0.3, -0.5, 0.2),
            Vector3::new(1.2, 0.7, -2.1),
            Vector3::new(-2.9, 0.4, 0.1),
        ]
    }

    #[test]
    fn rotation_is_orthonormal_and_matches_quaternion() {
        for psi in sample_crvs() {
            let r = crv_to_rotation(&psi);
            assert!(max_abs(&(r.transpose() * r - Matrix3::identity())) < 1e-14);
            assert!((r.determinant() - 1.0).abs() < 1e-14);
            let rq = Quaternion::from_crv(&psi).to_rotation();
            assert!(max_abs(&(r - rq)) < 1e-14, "{psi:?}");
            let back = rotation_to_crv(&r);
            assert!((back - psi).norm() < 1e-12, "{psi:?} -> {back:?}");
        }
    }

    #[test]
    fn tangent_operator_gives_material_angular_velocity() {
        // Cᵀ Ċ = skew(T ψ̇), checked by central differences along a path ψ(t) = ψ + t ψ̇.
        let rate = Vector3::new(0.4, -0.3, 0.9);
        for psi in sample_crvs() {
            let h = 1e-6;
            let cdot = (crv_to_rotation(&(psi + rate * h)) - crv_to_rotation(&(psi - rate * h))) / (2.0 * h);
            let omega_skew = crv_to_rotation(&psi).transpose() * cdot;
            let expected = skew(&(tangent(&psi) * rate));
            assert!(max_abs(&(omega_skew - expected)) < 1e-8, "{psi:?}");
            let inv = tangent_inverse(&psi) * tangent(&psi);
            assert!(max_abs(&(inv - Matrix3::identity())) < 1e-12);
        }
    }

    #[test]
    fn tangent_derivative_matches_finite_differences() {
        let v = Vector3::new(0.7, 0.2, -0.5);
        for psi in sample_crvs() {
            let d = tangent_derivative(&psi, &v);
            for k in 0..3 {
                let mut e = Vector3::zeros();
                e[k] = 1e-6;
                let fd = (tangent(&(psi + e)) * v - tangent(&(psi - e)) * v) / 2e-6;
                assert!((d.column(k) - fd).norm() < 1e-8, "{psi:?} col {k}");
            }
        }
    }

    #[test]
    fn vector_operators_match_the_matrices() {
        let (v, w) = (Vector3::new(0.7, 0.2, -0.5), Vector3::new(-0.3, 1.1, 0.4));
        for psi in sample_crvs() {
            let ops = CrvOperators::new(&psi);
            let (r, t, d) = (crv_to_rotation(&psi), tangent(&psi), tangent_derivative(&psi, &v));
            assert!((ops.rotate(&w) - r * w).norm() < 1e-14);
            assert!((ops.rotate_transpose(&w) - r.transpose() * w).norm() < 1e-14);
            assert!((ops.tangent(&w) - t * w).norm() < 1e-14);
            assert!((ops.tangent_transpose(&w) - t.transpose() * w).norm() < 1e-14);
            assert!((ops.tangent_derivative_apply(&v, &w) - d * w).norm() < 1e-13);
            assert!((ops.tangent_derivative_transpose_apply(&v, &w) - d.transpose() * w).norm() < 1e-13);
        }
    }

    #[test]
    fn coefficients_are_continuous_at_the_series_threshold() {
        let below = coefficients(SERIES_THRESHOLD * (1.0 - 1e-12));
        let above = coefficients(SERIES_THRESHOLD * (1.0 + 1e-12));
        for (x, y) in [
            (below.a, above.a),
            (below.b, above.b),
            (below.c, above.c),
            (below.db_dx, above.db_dx),
            (below.dc_dx, above.dc_dx),
        ] {
            assert!((x - y).abs() < 1e-12, "{x} vs {y}");
        }
    }

    #[test]
    fn rescale_and_unwrap_keep_the_rotation() {
        let psi = Vector3::new(0.0, 0.0, 1.9 * std::f64::consts::PI);
        let r = crv_rescale(&psi);
        assert!(r.norm() <= std::f64::consts::PI);
        assert!(max_abs(&(crv_to_rotation(&r) - crv_to_rotation(&psi))) < 1e-12);
        let back = crv_unwrap_near(&r, &psi);
        assert!((back - psi).norm() < 1e-12);
    }

    #[test]
    fn quaternion_kinematics_integrate_a_constant_rotation() {
        // Integrate ζ̇ with RK4 at constant ω and compare with the exact exponential map.
        let omega = Vector3::new(0.3, -1.1, 0.5);
        let (mut q, dt) = (Quaternion::identity(), 1e-3);
        for _ in 0..2000 {
            let f = |q: &Quaternion| q.rate(&omega);
            let add = |q: &Quaternion, d: (f64, Vector3<f64>), h: f64| Quaternion {
                w: q.w + h * d.0,
                v: q.v + d.1 * h,
            };
            let k1 = f(&q);
            let k2 = f(&add(&q, k1, 0.5 * dt));
            let k3 = f(&add(&q, k2, 0.5 * dt));
            let k4 = f(&add(&q, k3, dt));
            q = Quaternion {
                w: q.w + dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
                v: q.v + (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * (dt / 6.0),
            };
        }
        let exact = crv_to_rotation(&(omega * 2.0));
        assert!(max_abs(&(q.to_rotation() - exact)) < 1e-10);
        let stepped = Quaternion::identity().advanced(&omega, 2.0);
        assert!(max_abs(&(stepped.to_rotation() - exact)) < 1e-13);
    }
}
