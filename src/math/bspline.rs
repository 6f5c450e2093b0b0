//! B-spline basis over uniformly spaced control points (paper eqs. 8–9).
//!
//! The paper builds N_c = N_τ + p − 1 basis functions of "order" p (its recursion index p,
//! i.e. polynomial degree p: p = 3 gives cubic pieces) over N_τ control points τ_n that
//! split [0, T] into N_τ − 1 equal intervals. We realise this with the **clamped (open)
//! uniform knot vector**
//!
//! ```text
//! t_0 = … = t_p = 0 < t_{p+1} < … < t_{p+N_τ−2} < t_{p+N_τ−1} = … = t_{2p+N_τ−1} = T,
//! ```
//!
//! the N_τ breakpoints τ_n = T n / (N_τ − 1) with the end ones repeated p + 1 times. It has
//! N_τ + 2p knots and therefore N_τ + 2p − (p + 1) = N_τ + p − 1 = N_c basis functions,
//! as the paper states. Clamping makes the spline interpolate its end coefficients:
//! s(0) = u_0 and s(T) = u_{N_c−1}, so β(0) = 0 is the single linear condition u_0 = 0. The
//! basis is a partition of unity, non-negative, C^{p−1} at the interior breakpoints, and
//! ds/dt is itself a spline of degree p − 1 with coefficients p (u_{n+1} − u_n) /
//! (t_{n+p+1} − t_{n+1}) (used for the control-polygon rate bound).

use nalgebra::DMatrix;

/// Errors of the B-spline constructor.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BSplineError {
    /// Degree outside 1..=7.
    #[error("B-spline degree must be in 1..=7, got {0}")]
    Degree(usize),
    /// Fewer than two control points.
    #[error("a B-spline needs at least 2 control points, got {0}")]
    ControlPoints(usize),
    /// Non-positive or non-finite horizon.
    #[error("the B-spline horizon T must be finite and > 0, got {0}")]
    Horizon(f64),
}

/// A clamped uniform B-spline basis of degree `p` over `N_τ` control points on [0, T].
#[derive(Debug, Clone, PartialEq)]
pub struct BSplineBasis {
    degree: usize,
    n_points: usize,
    horizon: f64,
    /// Knot vector t_0..t_{N_τ+2p−1} (s), clamped at both ends.
    knots: Vec<f64>,
}

impl BSplineBasis {
    /// Basis of degree `degree` (the paper's p; 3 = cubic) over `n_points` = N_τ uniformly
    /// spaced control points on [0, `horizon`] (s).
    pub fn new(degree: usize, n_points: usize, horizon: f64) -> Result<Self, BSplineError> {
        if !(1..=7).contains(&degree) {
            return Err(BSplineError::Degree(degree));
        }
        if n_points < 2 {
            return Err(BSplineError::ControlPoints(n_points));
        }
        if !(horizon.is_finite() && horizon > 0.0) {
            return Err(BSplineError::Horizon(horizon));
        }
        let intervals = n_points - 1;
        let mut knots = Vec::with_capacity(n_points + 2 * degree);
        knots.extend(std::iter::repeat_n(0.0, degree));
        knots.extend((0..=intervals).map(|n| horizon * n as f64 / intervals as f64));
        knots.extend(std::iter::repeat_n(horizon, degree));
        Ok(Self { degree, n_points, horizon, knots })
    }

    /// Polynomial degree p.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// Number of control points N_τ.
    pub fn n_points(&self) -> usize {
        self.n_points
    }

    /// Number of basis functions N_c = N_τ + p − 1.
    pub fn n_basis(&self) -> usize {
        Self::basis_count(self.degree, self.n_points)
    }

    /// N_c = N_τ + p − 1 for degree p and N_τ = `n_points` without building the basis (to check
    /// a coefficient list against settings that may be invalid: 0 when both are 0).
    pub fn basis_count(degree: usize, n_points: usize) -> usize {
        (n_points + degree).saturating_sub(1)
    }

    /// Horizon T (s).
    pub fn horizon(&self) -> f64 {
        self.horizon
    }

    /// The knot vector (s), length N_τ + 2p.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The control points τ_n (s), length N_τ.
    pub fn control_points(&self) -> &[f64] {
        &self.knots[self.degree..self.degree + self.n_points]
    }

    /// Index k of the knot span [t_k, t_{k+1}) holding `t`, with p ≤ k ≤ N_c − 1; times
    /// outside [0, T] are clamped to the end spans.
    fn span(&self, t: f64) -> usize {
        let p = self.degree;
        let last = self.n_basis() - 1;
        if !(t > 0.0) {
            return p;
        }
        if t >= self.horizon {
            return last;
        }
        let dt = self.horizon / (self.n_points - 1) as f64;
        let guess = p + ((t / dt).floor() as usize).min(self.n_points - 2);
        // Guard against rounding of t / dt at the breakpoints.
        let mut k = guess;
        while k > p && t < self.knots[k] {
            k -= 1;
        }
        while k < last && t >= self.knots[k + 1] {
            k += 1;
        }
        k
    }

    /// The p + 1 basis functions that may be non-zero at `t` and their time derivatives
    /// (1/s): returns the first index `i0` so that `values[j]` = φ_{i0+j}(t). `values` and
    /// `rates` must have length p + 1. Outside [0, T] the end values are held (rates 0).
    pub fn eval_local(&self, t: f64, values: &mut [f64], rates: &mut [f64]) -> usize {
        let p = self.degree;
        debug_assert!(values.len() == p + 1 && rates.len() == p + 1);
        let k = self.span(t);
        let inside = (0.0..=self.horizon).contains(&t);
        let tc = t.clamp(0.0, self.horizon);
        let kn = &self.knots;
        // Cox–de Boor (eq. 9) in triangular form: after degree d, values[j] holds
        // φ^{(d)}_{k−d+j}(t), j = 0..=d.
        values.fill(0.0);
        rates.fill(0.0);
        values[0] = 1.0;
        let mut lower = [0.0_f64; 8];
        for d in 1..=p {
            if d == p {
                lower[..p].copy_from_slice(&values[..p]);
            }
            let mut saved = 0.0;
            for j in 0..d {
                // φ^{(d−1)}_{k−d+1+j} contributes to φ^{(d)}_{k−d+j} and φ^{(d)}_{k−d+1+j}.
                let i = k + 1 + j - d; // index of the degree-(d−1) function
                let right = kn[i + d] - tc;
                let left = tc - kn[i];
                let denom = kn[i + d] - kn[i];
                let temp = if denom > 0.0 { values[j] / denom } else { 0.0 };
                values[j] = saved + right * temp;
                saved = left * temp;
            }
            values[d] = saved;
        }
        if inside {
            // dφ^{(p)}_i/dt = p φ^{(p−1)}_i / (t_{i+p} − t_i) − p φ^{(p−1)}_{i+1} / (t_{i+p+1} − t_{i+1}).
            let pf = p as f64;
            for j in 0..p {
                let i = k + 1 + j - p; // degree p−1 function φ^{(p−1)}_i = lower[j]
                let denom = kn[i + p] - kn[i];
                if denom > 0.0 {
                    let c = pf * lower[j] / denom;
                    rates[j + 1] += c; // φ^{(p)}_{i} with i0 = k − p, i.e. slot j + 1
                    rates[j] -= c; // φ^{(p)}_{i−1}, slot j
                }
            }
        }
        k - p
    }

    /// φ_n(t) for all n: a vector of length N_c.
    pub fn values(&self, t: f64) -> Vec<f64> {
        let p = self.degree;
        let (mut v, mut r) = (vec![0.0; p + 1], vec![0.0; p + 1]);
        let i0 = self.eval_local(t, &mut v, &mut r);
        let mut out = vec![0.0; self.n_basis()];
        out[i0..i0 + p + 1].copy_from_slice(&v);
        out
    }

    /// Basis values and time derivatives on a time grid: two matrices of shape
    /// (times.len(), N_c), entry (i, n) = φ_n(t_i) and dφ_n/dt(t_i) (1/s).
    pub fn matrices(&self, times: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        let p = self.degree;
        let nc = self.n_basis();
        let mut phi = DMatrix::zeros(times.len(), nc);
        let mut dphi = DMatrix::zeros(times.len(), nc);
        let (mut v, mut r) = (vec![0.0; p + 1], vec![0.0; p + 1]);
        for (i, &t) in times.iter().enumerate() {
            let i0 = self.eval_local(t, &mut v, &mut r);
            for j in 0..=p {
                phi[(i, i0 + j)] = v[j];
                dphi[(i, i0 + j)] = r[j];
            }
        }
        (phi, dphi)
    }

    /// The spline s(t) = Σ u_n φ_n(t) and ds/dt at `t`; `coefficients` has length N_c.
    pub fn evaluate(&self, coefficients: &[f64], t: f64) -> (f64, f64) {
        let p = self.degree;
        let (mut v, mut r) = ([0.0; 8], [0.0; 8]);
        let i0 = self.eval_local(t, &mut v[..=p], &mut r[..=p]);
        let c = &coefficients[i0..i0 + p + 1];
        let s: f64 = c.iter().zip(&v).map(|(a, b)| a * b).sum();
        let ds: f64 = c.iter().zip(&r).map(|(a, b)| a * b).sum();
        (s, ds)
    }

    /// Coefficients of ds/dt as a spline of degree p − 1 (length N_c − 1), as a linear map
    /// of u: row n holds p / (t_{n+p+1} − t_{n+1}) at column n + 1 and its negative at n.
    pub fn derivative_polygon(&self) -> DMatrix<f64> {
        let p = self.degree;
        let nc = self.n_basis();
        let mut d = DMatrix::zeros(nc - 1, nc);
        for n in 0..nc - 1 {
            let w = p as f64 / (self.knots[n + p + 1] - self.knots[n + 1]);
            d[(n, n + 1)] = w;
            d[(n, n)] = -w;
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bspline_sizes_and_partition_of_unity() {
        let b = BSplineBasis::new(3, 14, 7.0).unwrap();
        assert_eq!(b.n_basis(), 16);
        assert_eq!(b.knots().len(), 14 + 6);
        for i in 0..=700 {
            let t = 7.0 * i as f64 / 700.0;
            let v = b.values(t);
            let sum: f64 = v.iter().sum();
            assert!((sum - 1.0).abs() < 1e-14, "t = {t}: Σφ = {sum}");
            assert!(v.iter().all(|&x| x >= -1e-15));
        }
        assert_eq!(b.values(0.0)[0], 1.0);
        assert_eq!(b.values(7.0)[15], 1.0);
    }

    #[test]
    fn bspline_derivatives_match_central_differences() {
        for p in 1..=4 {
            let b = BSplineBasis::new(p, 6, 3.0).unwrap();
            let u: Vec<f64> = (0..b.n_basis()).map(|n| (n as f64 * 0.7).sin()).collect();
            let h = 1e-6;
            for i in 1..300 {
                let t = 3.0 * (i as f64 + 0.37) / 301.0;
                let (_, ds) = b.evaluate(&u, t);
                let fd = (b.evaluate(&u, t + h).0 - b.evaluate(&u, t - h).0) / (2.0 * h);
                assert!((ds - fd).abs() < 1e-6, "p = {p}, t = {t}: {ds} vs {fd}");
            }
        }
    }
}
