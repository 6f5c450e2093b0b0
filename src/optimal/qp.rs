//! The SQP's quadratic subproblem, solved by Clarabel in conic form:
//!
//! ```text
//! min_d ½ dᵀ B d + ∇fᵀ d   s.t.  h + J_h d = 0,        (ZeroCone)
//!                                g + J_g d ≥ 0,        (NonnegativeCone)
//!                                l − z ≤ d ≤ u − z     (NonnegativeCone, finite bounds)
//! ```
//!
//! (nonlinear and linear constraints alike, all in scaled variables z). Clarabel solves
//! min ½ vᵀPv + qᵀv s.t. A v + s = b, s ∈ K; every row here is A = −J, b = c, so s = c + J d
//! and Clarabel's dual z is the usual Lagrange multiplier (L = f − λᵀc, λ_g ≥ 0).
//!
//! When the linearised constraints are inconsistent, the QP is re-solved in elastic form
//! (as SLSQP does): one variable δ ∈ [0, 1] relaxes the equality and violated inequality
//! rows to c (1 − δ) + J d, penalised by ½ ρ δ²; d = 0, δ = 1 is always feasible.
//!
//! Each form is solved to tight tolerances first (1e-12: the step's active set decides the
//! limit point), then, when Clarabel cannot make progress at that accuracy (an ill-conditioned
//! B near a noisy optimum), to Clarabel's default ones (1e-8).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT, ZeroConeT,
};
use nalgebra::{DMatrix, DVector};

/// One block of linearised constraints c + J d (= 0 or ≥ 0).
pub(crate) struct Block<'a> {
    /// c, length m.
    pub value: &'a DVector<f64>,
    /// J, shape (m, n).
    pub jacobian: &'a DMatrix<f64>,
}

/// The data of one QP.
pub(crate) struct QpData<'a> {
    /// B, shape (n, n), symmetric positive definite.
    pub hessian: &'a DMatrix<f64>,
    /// ∇f, length n.
    pub gradient: &'a DVector<f64>,
    /// Equality blocks (nonlinear, then linear).
    pub eq: [Block<'a>; 2],
    /// Inequality blocks (nonlinear, then linear).
    pub ineq: [Block<'a>; 2],
    /// l − z and u − z (may be infinite), length n each.
    pub lower: DVector<f64>,
    /// u − z.
    pub upper: DVector<f64>,
}

/// A QP solution: the step and the multipliers of each block (same order as the data),
/// the bounds' multipliers (ν_u for d ≤ u − z, ν_l for d ≥ l − z, zero where no bound).
#[derive(Debug, Clone)]
pub(crate) struct QpSolution {
    pub step: DVector<f64>,
    pub eq: [DVector<f64>; 2],
    pub ineq: [DVector<f64>; 2],
    pub nu_upper: DVector<f64>,
    pub nu_lower: DVector<f64>,
    /// Whether the elastic form was needed (and δ).
    pub relaxed: Option<f64>,
    /// The accuracy it was solved to.
    pub accuracy: Accuracy,
}

/// Why the QP could not be solved.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct QpFailure(pub String);

/// How accurately Clarabel solves a QP.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Accuracy {
    /// Gap and feasibility to 1e-12.
    Tight,
    /// Clarabel's defaults (1e-8).
    Default,
}

/// Solves the QP: the plain form, then the elastic one, each at [`Accuracy::Tight`] and then
/// [`Accuracy::Default`]; the error lists every attempt.
pub(crate) fn solve(data: &QpData<'_>) -> Result<QpSolution, QpFailure> {
    let elastic = data.gradient.amax().max(1.0) * 1e4;
    let mut failures = Vec::new();
    for (form, penalty) in [("QP", None), ("elastic QP", Some(elastic))] {
        for accuracy in [Accuracy::Tight, Accuracy::Default] {
            match solve_form(data, penalty, accuracy) {
                Ok(s) => return Ok(s),
                Err(e) => failures.push(format!("{form} ({accuracy:?}): {}", e.0)),
            }
        }
    }
    Err(QpFailure(failures.join("; ")))
}

fn solve_form(data: &QpData<'_>, elastic: Option<f64>, accuracy: Accuracy) -> Result<QpSolution, QpFailure> {
    let n = data.gradient.len();
    let nv = n + usize::from(elastic.is_some());
    // Triplets of the constraint matrix and the right-hand side.
    let (mut ri, mut ci, mut vals, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    // relax: 0 no δ column, 1 every row, 2 only violated rows (c < 0).
    let mut push_block = |blk: &Block<'_>, relax: u8, row0: &mut usize| {
        for i in 0..blk.value.len() {
            let r = *row0 + i;
            for j in 0..n {
                let v = blk.jacobian[(i, j)];
                if v != 0.0 {
                    ri.push(r);
                    ci.push(j);
                    vals.push(-v);
                }
            }
            let c = blk.value[i];
            if (relax == 1 && c != 0.0) || (relax == 2 && c < 0.0) {
                ri.push(r);
                ci.push(n);
                vals.push(c);
            }
            b.push(c);
        }
        *row0 += blk.value.len();
    };
    let mut rows = 0;
    let (relax_eq, relax_in) = if elastic.is_some() { (1, 2) } else { (0, 0) };
    for blk in &data.eq {
        push_block(blk, relax_eq, &mut rows);
    }
    let n_eq = rows;
    // Satisfied inequalities stay as they are (d = 0 satisfies them already).
    for blk in &data.ineq {
        push_block(blk, relax_in, &mut rows);
    }
    let elastic_on = elastic.is_some();
    let mut bound_rows = Vec::new(); // (row, variable, is_upper)
    for j in 0..n {
        if data.upper[j].is_finite() {
            ri.push(rows);
            ci.push(j);
            vals.push(1.0);
            b.push(data.upper[j]);
            bound_rows.push((rows, j, true));
            rows += 1;
        }
        if data.lower[j].is_finite() {
            ri.push(rows);
            ci.push(j);
            vals.push(-1.0);
            b.push(-data.lower[j]);
            bound_rows.push((rows, j, false));
            rows += 1;
        }
    }
    if elastic_on {
        // 0 ≤ δ ≤ 1.
        for (v, rhs) in [(1.0, 1.0), (-1.0, 0.0)] {
            ri.push(rows);
            ci.push(n);
            vals.push(v);
            b.push(rhs);
            rows += 1;
        }
    }
    let a = CscMatrix::new_from_triplets(rows, nv, ri, ci, vals);
    let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..=j {
            let v = 0.5 * (data.hessian[(i, j)] + data.hessian[(j, i)]);
            if v != 0.0 {
                pi.push(i);
                pj.push(j);
                pv.push(v);
            }
        }
    }
    if let Some(rho) = elastic {
        pi.push(n);
        pj.push(n);
        pv.push(rho);
    }
    let p = CscMatrix::new_from_triplets(nv, nv, pi, pj, pv);
    let mut q: Vec<f64> = data.gradient.iter().copied().collect();
    if elastic.is_some() {
        // δ is penalised by ½ ρ δ² through P alone.
        q.push(0.0);
    }
    let cones: Vec<SupportedConeT<f64>> = [(n_eq, true), (rows - n_eq, false)]
        .into_iter()
        .filter(|(m, _)| *m > 0)
        .map(|(m, zero)| if zero { ZeroConeT(m) } else { NonnegativeConeT(m) })
        .collect();
    let settings = match accuracy {
        Accuracy::Tight => DefaultSettings::<f64> {
            verbose: false,
            max_iter: 200,
            tol_gap_abs: 1e-12,
            tol_gap_rel: 1e-12,
            tol_feas: 1e-12,
            tol_ktratio: 1e-10,
            ..DefaultSettings::default()
        },
        Accuracy::Default => {
            DefaultSettings::<f64> { verbose: false, max_iter: 200, ..DefaultSettings::default() }
        }
    };
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings)
        .map_err(|e| QpFailure(format!("Clarabel set-up: {e:?}")))?;
    solver.solve();
    let status = solver.solution.status;
    if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Err(QpFailure(format!("Clarabel status {status:?}")));
    }
    let x = &solver.solution.x;
    let z = &solver.solution.z;
    if x.iter().chain(z.iter()).any(|v| !v.is_finite()) {
        return Err(QpFailure("Clarabel returned non-finite values".into()));
    }
    let mut offset = 0;
    let mut take = |m: usize| {
        let v = DVector::from_column_slice(&z[offset..offset + m]);
        offset += m;
        v
    };
    let eq = [take(data.eq[0].value.len()), take(data.eq[1].value.len())];
    let ineq = [take(data.ineq[0].value.len()), take(data.ineq[1].value.len())];
    let mut nu_upper = DVector::zeros(n);
    let mut nu_lower = DVector::zeros(n);
    for &(r, j, upper) in &bound_rows {
        if upper {
            nu_upper[j] = z[r];
        } else {
            nu_lower[j] = z[r];
        }
    }
    Ok(QpSolution {
        step: DVector::from_column_slice(&x[..n]),
        eq,
        ineq,
        nu_upper,
        nu_lower,
        relaxed: elastic.map(|_| x[n]),
        accuracy,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bound-constrained QP in 15 variables with B of condition number 1e6 (eigenvalues
    /// 1 … 1e6 along random directions): Clarabel 0.11 stops on InsufficientProgress at the
    /// tight accuracy, so [`solve`] must get there through its fallbacks. Its solution must
    /// satisfy the KKT conditions of the box QP: (B d + g)_i = 0 where l < d_i < u, ≤ 0 at the
    /// upper bound, ≥ 0 at the lower one.
    #[test]
    fn an_ill_conditioned_box_qp_meets_its_kkt_conditions() {
        let n = 15;
        let mut state = 7u64;
        let mut uniform = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let q = DMatrix::from_fn(n, n, |_, _| uniform()).qr().q();
        let eig = DVector::from_fn(n, |i, _| 1e6f64.powf(i as f64 / (n - 1) as f64));
        let b = &q * DMatrix::from_diagonal(&eig) * q.transpose();
        let g = DVector::from_fn(n, |_, _| uniform());
        let (none, none_j) = (DVector::zeros(0), DMatrix::zeros(0, n));
        let empty = || Block { value: &none, jacobian: &none_j };
        let data = QpData {
            hessian: &b,
            gradient: &g,
            eq: [empty(), empty()],
            ineq: [empty(), empty()],
            lower: DVector::from_element(n, -1.0),
            upper: DVector::from_element(n, 1.0),
        };
        let tight = solve_form(&data, None, Accuracy::Tight).map(|_| ());
        println!("tight accuracy alone: {tight:?}");
        let sol = solve(&data).expect("the fallbacks solve it");
        let d = &sol.step;
        let r = &b * d + &g;
        let scale = g.amax().max((&b * d).amax());
        let mut worst = 0.0f64;
        for i in 0..n {
            assert!(d[i].abs() <= 1.0 + 1e-8, "bound {i}: {}", d[i]);
            let kkt = if d[i] > 1.0 - 1e-6 {
                r[i].max(0.0)
            } else if d[i] < -1.0 + 1e-6 {
                (-r[i]).max(0.0)
            } else {
                r[i].abs()
            };
            worst = worst.max(kkt / scale);
        }
        println!("accuracy {:?}, relaxed {:?}, KKT residual {worst:.2e}", sol.accuracy, sol.relaxed);
        assert!(sol.relaxed.is_none(), "a consistent QP needs no elastic relaxation");
        assert!(worst < 1e-6, "KKT residual {worst:e}");
    }
}
