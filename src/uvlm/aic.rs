//! Aerodynamic influence coefficients and their dense LU (faer, in place, no allocation
//! after construction).
//!
//! `A[p][q]` is the normal velocity at collocation point `p` induced by ring `q` with unit
//! circulation; the non-penetration condition (Katz & Plotkin 2001, ch. 12–13) is
//! `A Γ = −(V_air − V_body + V_wake) · n`.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{MatMut, MatRef, Par};
use rayon::prelude::*;

use super::UvlmError;
use super::biot_savart::{FRAC_1_4PI, segment_velocity};
use super::lattice::Lattice;
use super::panels::{BoundGeometry, VertexGrid};

/// Unknowns (index, weight) carrying ring `(r, pc)` of the combined grid: one for an
/// active panel, the two neighbours with weight ½ for a sliver. Rows `r ≥ M` (a steady
/// wake) map to the trailing-edge panels of the column.
#[inline]
pub fn ring_unknowns(lat: &Lattice, r: usize, pc: usize) -> [(usize, f64); 2] {
    let base = r.min(lat.m - 1) * lat.n_active_cols;
    let [(a, wa), (b, wb)] = lat.col_weights[pc];
    [(base + a, wa), (base + b, wb)]
}

/// Assemble `A` (row-major `n × n`, n = active panels) from the rings in vertex rows
/// `0 ..= rings` of `grid` (rows ≥ M belong to a steady wake tied to the TE panel).
pub fn assemble(
    lat: &Lattice,
    geo: &BoundGeometry,
    grid: &VertexGrid,
    rings: usize,
    core_radius: f64,
    a: &mut [f64],
) {
    let n = lat.n_active();
    assert_eq!(a.len(), n * n, "AIC size");
    let nc = lat.n_panel_columns();
    let delta2 = core_radius * core_radius;
    a.par_chunks_mut(n).enumerate().for_each(|(p, row)| {
        row.fill(0.0);
        let x = [geo.cx[p], geo.cy[p], geo.cz[p]];
        let nrm = geo.normal[p];
        let w = |i0: usize, j0: usize, i1: usize, j1: usize| {
            let v = segment_velocity(x, grid.get(i0, j0), grid.get(i1, j1), FRAC_1_4PI, delta2);
            v[0] * nrm.x + v[1] * nrm.y + v[2] * nrm.z
        };
        let scatter = |ring: Option<(usize, usize)>, sign: f64, e: f64, row: &mut [f64]| {
            if let Some((r, pc)) = ring {
                for (q, wq) in ring_unknowns(lat, r, pc) {
                    row[q] += sign * wq * e;
                }
            }
        };
        for i in 0..=rings {
            for pc in 0..nc {
                let e = w(i, pc, i, pc + 1);
                scatter(if i < rings { Some((i, pc)) } else { None }, 1.0, e, row);
                scatter(if i > 0 { Some((i - 1, pc)) } else { None }, -1.0, e, row);
            }
            if i == rings {
                break;
            }
            for vc in 0..=nc {
                let e = w(i, vc, i + 1, vc);
                scatter(if vc > 0 { Some((i, vc - 1)) } else { None }, 1.0, e, row);
                scatter(if vc < nc { Some((i, vc)) } else { None }, -1.0, e, row);
            }
        }
    });
}

/// Dense LU of the AIC matrix, factorised in place.
pub struct AicLu {
    n: usize,
    /// Row-major `n × n`: the matrix before [`AicLu::factor`], its LU factors after.
    pub a: Vec<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    buf: MemBuffer,
    factored: bool,
}

impl std::fmt::Debug for AicLu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AicLu").field("n", &self.n).field("factored", &self.factored).finish()
    }
}

impl AicLu {
    /// Storage for an `n × n` system.
    pub fn new(n: usize) -> Self {
        let req = factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default())
            .or(solve::solve_in_place_scratch::<usize, f64>(n, 1, Par::Seq));
        Self {
            n,
            a: vec![0.0; n * n],
            perm: vec![0; n],
            perm_inv: vec![0; n],
            buf: MemBuffer::new(req),
            factored: false,
        }
    }

    /// Factorise the matrix stored in `a` (partial pivoting). Fails if it is singular.
    pub fn factor(&mut self) -> Result<(), UvlmError> {
        let n = self.n;
        let mat = MatMut::from_row_major_slice_mut(&mut self.a, n, n);
        factor::lu_in_place(
            mat,
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            MemStack::new(&mut self.buf),
            Default::default(),
        );
        let mut min_pivot = f64::INFINITY;
        for i in 0..n {
            min_pivot = min_pivot.min(self.a[i * n + i].abs());
        }
        self.factored = min_pivot.is_finite() && min_pivot > 0.0;
        if self.factored { Ok(()) } else { Err(UvlmError::SingularAic) }
    }

    /// Solve `A x = rhs` in place.
    pub fn solve(&mut self, rhs: &mut [f64]) -> Result<(), UvlmError> {
        if !self.factored {
            return Err(UvlmError::SingularAic);
        }
        let n = self.n;
        let lu = MatRef::from_row_major_slice(&self.a, n, n);
        let perm = faer::perm::PermRef::new_checked(&self.perm, &self.perm_inv, n);
        let rhs = MatMut::from_column_major_slice_mut(rhs, n, 1);
        solve::solve_in_place(lu, lu, perm, rhs, Par::Seq, MemStack::new(&mut self.buf));
        Ok(())
    }
}
