//! An SLSQP-class sequential quadratic programming method (Kraft 1988 design, as used by the
//! paper): quasi-Newton (damped BFGS) Hessian of the Lagrangian, QP subproblem with the
//! linearised constraints and the bounds (solved by Clarabel, see `qp`), and a backtracking
//! Armijo line search on the L1 exact-penalty merit function
//!
//! ```text
//! φ(z; μ) = f(z) + Σ μ_i |h_i(z)| + Σ μ_j max(0, −g_j(z)),
//! ```
//!
//! all in scaled quantities: variables z = x / s (s from [`Problem::variable_scales`]),
//! cost and nonlinear constraints multiplied by fixed factors from their gradients at x_0.

use std::time::Instant;

use nalgebra::{DMatrix, DVector};

use super::problem::{Evaluation, Gradients, Problem};
use super::qp::{self, Block, QpData};
use super::settings::SqpSettings;
use crate::optimal::problem::Evaluator;

/// One optimiser iterate, as reported to an [`IterateSink`] (iteration 0 is the start).
#[derive(Debug, Clone, PartialEq)]
pub struct Iterate {
    /// Iteration number (0 = initial point).
    pub iteration: usize,
    /// Cost f(x), problem units (unscaled).
    pub cost: f64,
    /// Largest constraint violation, problem units: max |h|, max(0, −g) over nonlinear and
    /// linear constraints.
    pub max_violation: f64,
    /// The design variables x (problem units), length n.
    pub x: Vec<f64>,
    /// KKT residual ‖∇_z L‖_∞ in scaled units (at iteration 0: ‖∇_z f‖_∞, scaled).
    pub grad_norm: f64,
    /// Line search step α ∈ (0, 1] accepted in this iteration (0 at iteration 0).
    pub step_length: f64,
    /// Problem evaluations so far (e.g. simulations; cache hits not counted).
    pub n_evaluations: usize,
    /// Wall time since the start of `minimise` (s).
    pub wall_s: f64,
}

/// Receives every iterate; the runner connects it to the lake (`iterates` table).
pub trait IterateSink {
    /// Called once per iterate, in order.
    fn iterate(&mut self, it: &Iterate);
}

/// Discards iterates.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoSink;

impl IterateSink for NoSink {
    fn iterate(&mut self, _it: &Iterate) {}
}

/// Keeps every iterate in memory.
#[derive(Debug, Clone, Default)]
pub struct IterateLog(pub Vec<Iterate>);

impl IterateSink for IterateLog {
    fn iterate(&mut self, it: &Iterate) {
        self.0.push(it.clone());
    }
}

/// How a run ended. Only `Converged` means the stopping test was met.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SqpStatus {
    /// Feasible and the relative change, KKT or step test met.
    Converged,
    /// `max_iterations` reached.
    MaxIterations,
    /// No step along the QP direction reduced the merit function.
    LineSearchFailed,
    /// Clarabel could not solve the QP subproblem (plain and elastic).
    QpFailed,
    /// A gradient evaluation failed.
    EvaluationFailed,
}

impl SqpStatus {
    /// Lower-case name for the lake's `status` column.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Converged => "converged",
            Self::MaxIterations => "max_iterations",
            Self::LineSearchFailed => "line_search_failed",
            Self::QpFailed => "qp_failed",
            Self::EvaluationFailed => "evaluation_failed",
        }
    }
}

/// The outcome of [`minimise`]: the last accepted point.
#[derive(Debug, Clone, PartialEq)]
pub struct SqpResult {
    /// How the run ended.
    pub status: SqpStatus,
    /// Human-readable detail of the status.
    pub message: String,
    /// The last accepted design variables (problem units), length n.
    pub x: Vec<f64>,
    /// The evaluation at `x` (unscaled).
    pub evaluation: Evaluation,
    /// Largest constraint violation at `x`, problem units.
    pub max_violation: f64,
    /// Scaled KKT residual at `x`.
    pub kkt_residual: f64,
    /// Iterations done.
    pub iterations: usize,
    /// Problem evaluations done.
    pub n_evaluations: usize,
    /// Multipliers of h (problem units of cost per constraint unit), length m_eq.
    pub multipliers_eq: Vec<f64>,
    /// Multipliers of g (≥ 0), length m_in.
    pub multipliers_ineq: Vec<f64>,
    /// QP subproblems that only a fallback solved: the elastic form, Clarabel's default
    /// accuracy instead of the tight one, or a restart of B from the identity.
    pub qp_fallbacks: usize,
}

/// Errors before the iteration starts.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SqpError {
    /// Invalid settings.
    #[error("invalid SQP settings: {0}")]
    Settings(String),
    /// Inconsistent sizes or scales.
    #[error("invalid problem: {0}")]
    Problem(String),
    /// The cost or constraints could not be evaluated at the initial point.
    #[error("evaluation at the initial point failed: {0}")]
    InitialEvaluation(String),
}

/// The scaled state at one point.
struct Point {
    z: DVector<f64>,
    eval: Evaluation,
    /// Scaled f, h, g.
    f: f64,
    h: DVector<f64>,
    g: DVector<f64>,
    /// Scaled gradients in z.
    df: DVector<f64>,
    jh: DMatrix<f64>,
    jg: DMatrix<f64>,
}

/// Fixed scaling: x = s ⊙ z, f_s = w_f f, h_s = w_h ⊙ h, g_s = w_g ⊙ g.
struct Scaling {
    s: DVector<f64>,
    w_f: f64,
    w_h: DVector<f64>,
    w_g: DVector<f64>,
}

impl Scaling {
    fn x(&self, z: &DVector<f64>) -> Vec<f64> {
        z.component_mul(&self.s).iter().copied().collect()
    }
    fn values(&self, e: &Evaluation) -> (f64, DVector<f64>, DVector<f64>) {
        let h = DVector::from_column_slice(&e.eq).component_mul(&self.w_h);
        let g = DVector::from_column_slice(&e.ineq).component_mul(&self.w_g);
        (self.w_f * e.cost, h, g)
    }
    fn gradients(&self, gr: &Gradients) -> (DVector<f64>, DMatrix<f64>, DMatrix<f64>) {
        let df = gr.cost.component_mul(&self.s) * self.w_f;
        let scale = |j: &DMatrix<f64>, w: &DVector<f64>| {
            let mut m = j.clone();
            for (r, wr) in w.iter().enumerate() {
                for c in 0..m.ncols() {
                    m[(r, c)] *= wr * self.s[c];
                }
            }
            m
        };
        (df, scale(&gr.eq, &self.w_h), scale(&gr.ineq, &self.w_g))
    }
}

/// Minimises `problem` from `x0` (problem units, length n); reports every iterate to
/// `sink`. Non-convergence is a [`SqpStatus`], errors only concern the set-up.
pub fn minimise<P: Problem + ?Sized>(
    problem: &P,
    x0: &[f64],
    settings: &SqpSettings,
    sink: &mut dyn IterateSink,
) -> Result<SqpResult, SqpError> {
    let start = Instant::now();
    settings.validate().map_err(SqpError::Settings)?;
    let n = problem.n_variables();
    let (lo_x, hi_x) = problem.bounds();
    let scales = problem.variable_scales();
    let lin = problem.linear_constraints();
    if x0.len() != n || lo_x.len() != n || hi_x.len() != n || scales.len() != n {
        return Err(SqpError::Problem(format!(
            "x0, bounds and scales must have length n = {n}, got {}, {}/{}, {}",
            x0.len(),
            lo_x.len(),
            hi_x.len(),
            scales.len()
        )));
    }
    if scales.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return Err(SqpError::Problem("variable scales must be finite and > 0".into()));
    }
    if lin.a_eq.ncols() != n || lin.a_in.ncols() != n {
        return Err(SqpError::Problem("linear constraint matrices must have n columns".into()));
    }
    if lo_x.iter().zip(&hi_x).any(|(l, u)| l.is_nan() || u.is_nan() || l > u) {
        return Err(SqpError::Problem("bounds must satisfy lower ≤ upper".into()));
    }
    let s = DVector::from_column_slice(&scales);
    let lo = DVector::from_iterator(n, lo_x.iter().zip(&scales).map(|(l, s)| l / s));
    let hi = DVector::from_iterator(n, hi_x.iter().zip(&scales).map(|(u, s)| u / s));
    // Linear constraints in z: A diag(s).
    let col_scale = |a: &DMatrix<f64>| DMatrix::from_fn(a.nrows(), n, |i, j| a[(i, j)] * s[j]);
    let (a_eq, a_in) = (col_scale(&lin.a_eq), col_scale(&lin.a_in));
    let evaluator = Evaluator::new(problem);
    let x_first: Vec<f64> = (0..n).map(|i| x0[i].clamp(lo_x[i], hi_x[i])).collect();
    let eval0 = evaluator.evaluate(&x_first).map_err(SqpError::InitialEvaluation)?;
    let grad_at = |x: &[f64], e: &Evaluation| {
        evaluator.gradients(x, e, settings.gradient, settings.fd_step, &scales, (&lo_x, &hi_x))
    };
    let gr0 = grad_at(&x_first, &eval0).map_err(SqpError::InitialEvaluation)?;
    let mut scaling = Scaling {
        s: s.clone(),
        w_f: 1.0,
        w_h: DVector::from_element(eval0.eq.len(), 1.0),
        w_g: DVector::from_element(eval0.ineq.len(), 1.0),
    };
    if settings.auto_scale {
        let (df, jh, jg) = scaling.gradients(&gr0);
        let w = |norm: f64| 1.0 / norm.max(1e-2);
        scaling.w_f = w(df.amax());
        scaling.w_h = DVector::from_iterator(jh.nrows(), jh.row_iter().map(|r| w(r.amax())));
        scaling.w_g = DVector::from_iterator(jg.nrows(), jg.row_iter().map(|r| w(r.amax())));
    }
    let make_point = |z: DVector<f64>, eval: Evaluation, gr: &Gradients, sc: &Scaling| {
        let (f, h, g) = sc.values(&eval);
        let (df, jh, jg) = sc.gradients(gr);
        Point { z, eval, f, h, g, df, jh, jg }
    };
    let z0 = DVector::from_iterator(n, x_first.iter().zip(&scales).map(|(x, s)| x / s));
    let mut pt = make_point(z0, eval0, &gr0, &scaling);
    let lin_res = |z: &DVector<f64>| (&a_eq * z - &lin.b_eq, &a_in * z - &lin.b_in);
    // Largest violation in problem units (linear rows in their own units).
    let violation_x = |e: &Evaluation, z: &DVector<f64>| {
        let (re, ri) = lin_res(z);
        let nl = e.eq.iter().map(|v| v.abs()).chain(e.ineq.iter().map(|v| (-v).max(0.0)));
        let li = re.iter().map(|v| v.abs()).chain(ri.iter().map(|v| (-v).max(0.0)));
        nl.chain(li).fold(0.0, f64::max)
    };
    // ... and in scaled units (feasibility test).
    let violation_s = |h: &DVector<f64>, g: &DVector<f64>, z: &DVector<f64>| {
        let (re, ri) = lin_res(z);
        let eqs = h.iter().chain(re.iter()).map(|v| v.abs());
        let ins = g.iter().chain(ri.iter()).map(|v| (-v).max(0.0));
        eqs.chain(ins).fold(0.0, f64::max)
    };
    sink.iterate(&Iterate {
        iteration: 0,
        cost: pt.eval.cost,
        max_violation: violation_x(&pt.eval, &pt.z),
        x: scaling.x(&pt.z),
        grad_norm: pt.df.amax(),
        step_length: 0.0,
        n_evaluations: evaluator.count(),
        wall_s: start.elapsed().as_secs_f64(),
    });
    let (m_h, m_g) = (pt.h.len(), pt.g.len());
    let (m_le, m_li) = (a_eq.nrows(), a_in.nrows());
    let mut hess = DMatrix::<f64>::identity(n, n);
    let mut first_update = true;
    // Penalty weights μ of the merit function (nonlinear eq, nonlinear ineq, linear eq, linear ineq).
    let mut mu = [DVector::zeros(m_h), DVector::zeros(m_g), DVector::zeros(m_le), DVector::zeros(m_li)];
    let mut lambda = [DVector::zeros(m_h), DVector::zeros(m_g)];
    let mut kkt = f64::INFINITY;
    let mut small_changes = 0usize;
    let qp_fallbacks = std::cell::Cell::new(0usize);
    let finish =
        |status: SqpStatus, message: String, pt: &Point, it: usize, kkt: f64, lambda: &[DVector<f64>; 2]| {
            let unscale = |l: &DVector<f64>, w: &DVector<f64>| -> Vec<f64> {
                l.iter().zip(w.iter()).map(|(l, w)| l * w / scaling.w_f).collect()
            };
            SqpResult {
                status,
                message,
                x: scaling.x(&pt.z),
                evaluation: pt.eval.clone(),
                max_violation: violation_x(&pt.eval, &pt.z),
                kkt_residual: kkt,
                iterations: it,
                n_evaluations: evaluator.count(),
                multipliers_eq: unscale(&lambda[0], &scaling.w_h),
                multipliers_ineq: unscale(&lambda[1], &scaling.w_g),
                qp_fallbacks: qp_fallbacks.get(),
            }
        };
    for iteration in 1..=settings.max_iterations {
        // QP subproblem at the current point.
        let (re, ri) = lin_res(&pt.z);
        let data = QpData {
            hessian: &hess,
            gradient: &pt.df,
            eq: [Block { value: &pt.h, jacobian: &pt.jh }, Block { value: &re, jacobian: &a_eq }],
            ineq: [Block { value: &pt.g, jacobian: &pt.jg }, Block { value: &ri, jacobian: &a_in }],
            lower: &lo - &pt.z,
            upper: &hi - &pt.z,
        };
        // When no form solves, restart the quasi-Newton model from the identity (as SLSQP
        // does) and try once more.
        let mut restarted = false;
        let sol = match qp::solve(&data) {
            Ok(sol) => sol,
            Err(first) => {
                let identity = DMatrix::identity(n, n);
                match qp::solve(&QpData { hessian: &identity, ..data }) {
                    Ok(sol) => {
                        restarted = true;
                        sol
                    }
                    Err(e) => {
                        let msg = format!("{}; with B = I: {}", first.0, e.0);
                        return Ok(finish(SqpStatus::QpFailed, msg, &pt, iteration - 1, kkt, &lambda));
                    }
                }
            }
        };
        if restarted {
            hess = DMatrix::identity(n, n);
            first_update = true;
        }
        if restarted || sol.relaxed.is_some() || sol.accuracy != qp::Accuracy::Tight {
            qp_fallbacks.set(qp_fallbacks.get() + 1);
        }
        let d = &sol.step;
        // Powell's penalty update: μ_i = max(|λ_i|, (μ_i + |λ_i|) / 2).
        let multipliers = [&sol.eq[0], &sol.ineq[0], &sol.eq[1], &sol.ineq[1]];
        for (m, l) in mu.iter_mut().zip(multipliers) {
            for (mi, li) in m.iter_mut().zip(l.iter()) {
                *mi = li.abs().max(0.5 * (*mi + li.abs()));
            }
        }
        let merit = |f: f64, h: &DVector<f64>, g: &DVector<f64>, z: &DVector<f64>| {
            let (re, ri) = lin_res(z);
            let eq = |mu: &DVector<f64>, v: &DVector<f64>| mu.dot(&v.abs());
            let ineq = |mu: &DVector<f64>, v: &DVector<f64>| mu.dot(&v.map(|x| (-x).max(0.0)));
            f + eq(&mu[0], h) + ineq(&mu[1], g) + eq(&mu[2], &re) + ineq(&mu[3], &ri)
        };
        let phi0 = merit(pt.f, &pt.h, &pt.g, &pt.z);
        let infeas0 = phi0 - pt.f;
        // Directional derivative of φ along d when d satisfies the linearised constraints.
        let dphi = (pt.df.dot(d) - infeas0).min(-1e-3 * d.dot(&(&hess * d)));
        // Backtracking (Armijo) with safeguarded quadratic interpolation.
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..=settings.line_search.max_backtracks {
            let z_try = (&pt.z + d * alpha).zip_zip_map(&lo, &hi, |z, l, u| z.clamp(l, u));
            let x_try = scaling.x(&z_try);
            let phi = evaluator.evaluate(&x_try).ok().map(|e| {
                let (f, h, g) = scaling.values(&e);
                (merit(f, &h, &g, &z_try), e, z_try)
            });
            match phi {
                Some((phi, e, z)) if phi <= phi0 + settings.line_search.armijo * alpha * dphi => {
                    accepted = Some((e, z));
                    break;
                }
                Some((phi, _, _)) => {
                    let q = -dphi * alpha * alpha / (2.0 * (phi - phi0 - alpha * dphi));
                    let lo_a = settings.line_search.shrink_min * alpha;
                    alpha = if q.is_finite() { q.clamp(lo_a, 0.5 * alpha) } else { 0.5 * alpha };
                }
                None => alpha *= 0.5,
            }
        }
        let Some((eval_new, z_new)) = accepted else {
            let msg =
                format!("no sufficient decrease of the merit function along d (‖d‖∞ = {:.3e})", d.amax());
            return Ok(finish(SqpStatus::LineSearchFailed, msg, &pt, iteration - 1, kkt, &lambda));
        };
        let x_new = scaling.x(&z_new);
        let gr = match grad_at(&x_new, &eval_new) {
            Ok(g) => g,
            Err(e) => return Ok(finish(SqpStatus::EvaluationFailed, e, &pt, iteration - 1, kkt, &lambda)),
        };
        let new = make_point(z_new, eval_new, &gr, &scaling);
        lambda = [sol.eq[0].clone(), sol.ineq[0].clone()];
        // ∇_z L(z, λ) with the QP's multipliers, bounds and linear rows included.
        let grad_l = |p: &Point| {
            &p.df
                - p.jh.tr_mul(&sol.eq[0])
                - p.jg.tr_mul(&sol.ineq[0])
                - a_eq.tr_mul(&sol.eq[1])
                - a_in.tr_mul(&sol.ineq[1])
                + &sol.nu_upper
                - &sol.nu_lower
        };
        let step = &new.z - &pt.z;
        let y = grad_l(&new) - grad_l(&pt);
        kkt = grad_l(&new).amax();
        bfgs_update(&mut hess, &step, &y, &mut first_update);
        // Stopping tests (paper: feasible and relative change of cost and constraints).
        let feasible = violation_s(&new.h, &new.g, &new.z) <= settings.feasibility_tolerance;
        let tol = settings.relative_tolerance;
        let df_rel = (new.f - pt.f).abs() <= tol * new.f.abs();
        let c_old = pt.h.iter().chain(pt.g.iter());
        let dc = new.h.iter().chain(new.g.iter()).zip(c_old).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let c_norm = new.h.iter().chain(new.g.iter()).map(|v| v.abs()).fold(1.0, f64::max);
        let dc_rel = dc <= tol * c_norm;
        let step_norm = step.amax();
        // The change tests must hold `settings.consecutive_changes` times in a row: one
        // iteration of little progress (a poor quasi-Newton step) is not convergence.
        let small_rel = feasible && df_rel && dc_rel;
        let small_abs =
            feasible && (new.eval.cost - pt.eval.cost).abs() <= settings.absolute_tolerance && dc_rel;
        small_changes = if small_rel || small_abs { small_changes + 1 } else { 0 };
        let changes_done = small_changes >= settings.consecutive_changes;
        let reason = if !feasible {
            None
        } else if small_rel && changes_done {
            Some(format!("relative change of cost and constraints below {tol:e}"))
        } else if small_abs && changes_done {
            Some(format!("change of the cost below {:e}", settings.absolute_tolerance))
        } else if kkt <= settings.kkt_tolerance {
            Some(format!("KKT residual {kkt:.3e} ≤ {:e}", settings.kkt_tolerance))
        } else if step_norm <= settings.step_tolerance {
            Some(format!("step {step_norm:.3e} ≤ {:e}", settings.step_tolerance))
        } else {
            None
        };
        pt = new;
        sink.iterate(&Iterate {
            iteration,
            cost: pt.eval.cost,
            max_violation: violation_x(&pt.eval, &pt.z),
            x: scaling.x(&pt.z),
            grad_norm: kkt,
            step_length: alpha,
            n_evaluations: evaluator.count(),
            wall_s: start.elapsed().as_secs_f64(),
        });
        if let Some(msg) = reason {
            return Ok(finish(SqpStatus::Converged, msg, &pt, iteration, kkt, &lambda));
        }
    }
    let msg = format!("{} iterations", settings.max_iterations);
    Ok(finish(SqpStatus::MaxIterations, msg, &pt, settings.max_iterations, kkt, &lambda))
}

/// Damped BFGS (Powell 1978): with s the step and y the change of ∇L, y is replaced by
/// θ y + (1 − θ) B s when sᵀy < 0.2 sᵀBs, so that B stays positive definite. Before the
/// first update B is rescaled to (yᵀy / sᵀy) I (Shanno–Phua).
fn bfgs_update(b: &mut DMatrix<f64>, s: &DVector<f64>, y: &DVector<f64>, first: &mut bool) {
    let sy = s.dot(y);
    if *first && sy > 0.0 {
        let gamma = y.dot(y) / sy;
        if gamma.is_finite() && gamma > 0.0 {
            *b = DMatrix::identity(s.len(), s.len()) * gamma;
            *first = false;
        }
    }
    let bs = &*b * s;
    let sbs = s.dot(&bs);
    if !(sbs > 1e-300) || !sbs.is_finite() {
        return;
    }
    let theta = if sy >= 0.2 * sbs { 1.0 } else { 0.8 * sbs / (sbs - sy) };
    let r = y * theta + &bs * (1.0 - theta);
    let sr = s.dot(&r);
    if !(sr > 0.0) || !sr.is_finite() {
        return;
    }
    *b += &r * r.transpose() / sr - &bs * bs.transpose() / sbs;
    // Symmetrise against rounding.
    let bt = b.transpose();
    *b = (&*b + bt) * 0.5;
}
