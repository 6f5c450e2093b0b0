//! A reusable sparse LU workspace over faer: the symbolic analysis (fill-reducing ordering)
//! is done once for a fixed pattern; each factorisation and solve reuses the numeric storage
//! and scratch memory, with the parallelism given explicitly (sequential by default: the
//! systems are small and the callers parallelise at a coarser level).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::lu::{LuSymbolicParams, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Spec};

/// Why a sparse factorisation failed.
#[derive(Debug, Clone, thiserror::Error)]
#[error("sparse LU: {0}")]
pub struct SparseLuError(pub String);

/// Sparse LU of matrices sharing one pattern, given as (row, col) pairs in a fixed order;
/// values are supplied in the same order (duplicates are summed).
pub struct SparseLu {
    symbolic: SymbolicSparseColMat<usize>,
    argsort: Argsort<usize>,
    lu_symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    factor_scratch: MemBuffer,
    solve_scratch: MemBuffer,
    par: Par,
    factored: bool,
}

impl SparseLu {
    /// Analyse the `n × n` pattern.
    pub fn new(n: usize, pattern: &[Pair<usize, usize>]) -> Result<Self, SparseLuError> {
        let (symbolic, argsort) = SymbolicSparseColMat::try_new_from_indices(n, n, pattern)
            .map_err(|e| SparseLuError(format!("pattern: {e:?}")))?;
        let params = LuSymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let lu_symbolic =
            factorize_symbolic_lu(symbolic.as_ref(), params).map_err(|e| SparseLuError(format!("symbolic: {e:?}")))?;
        let par = Par::Seq;
        let factor_scratch = MemBuffer::try_new(lu_symbolic.factorize_numeric_lu_scratch::<f64>(par, Default::default()))
            .map_err(|e| SparseLuError(format!("scratch: {e:?}")))?;
        let solve_scratch = MemBuffer::try_new(lu_symbolic.solve_in_place_scratch::<f64>(1, par))
            .map_err(|e| SparseLuError(format!("scratch: {e:?}")))?;
        Ok(Self {
            symbolic,
            argsort,
            lu_symbolic,
            numeric: NumericLu::new(),
            factor_scratch,
            solve_scratch,
            par,
            factored: false,
        })
    }

    /// The matrix of `values` (in pattern order).
    pub fn matrix(&self, values: &[f64]) -> Result<SparseColMat<usize, f64>, SparseLuError> {
        SparseColMat::new_from_argsort(self.symbolic.clone(), &self.argsort, values)
            .map_err(|e| SparseLuError(format!("values: {e:?}")))
    }

    /// Factorise the matrix of `values` (in pattern order).
    pub fn factor(&mut self, values: &[f64]) -> Result<(), SparseLuError> {
        self.factored = false;
        let mat = self.matrix(values)?;
        self.lu_symbolic
            .factorize_numeric_lu(
                &mut self.numeric,
                mat.as_ref(),
                self.par,
                MemStack::new(&mut self.factor_scratch),
                Spec::default(),
            )
            .map_err(|e| SparseLuError(format!("singular matrix: {e:?}")))?;
        self.factored = true;
        Ok(())
    }

    /// Solve in place with the last factorisation: `rhs` ← A⁻¹ rhs (one column).
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) -> Result<(), SparseLuError> {
        if !self.factored {
            return Err(SparseLuError("no factorisation".into()));
        }
        // The numeric part was produced by `factorize_numeric_lu` on this pattern (`factored`).
        let lu = faer::sparse::linalg::lu::LuRef::new_unchecked(&self.lu_symbolic, &self.numeric);
        let n = rhs.len();
        let mat = MatMut::from_column_major_slice_mut(rhs, n, 1);
        lu.solve_in_place_with_conj(Conj::No, mat, self.par, MemStack::new(&mut self.solve_scratch));
        Ok(())
    }
}
