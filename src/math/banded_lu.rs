//! LU of a bordered banded matrix, the structure of beam finite-element systems coupled to
//! a few rigid-body unknowns:
//!
//! ```text
//!     [ A  B ]   A: n × n banded (lower/upper bandwidths kl, ku, from the pattern)
//!     [ C  D ]   B, C, D: border of m rows and columns (m small, e.g. body-frame unknowns)
//! ```
//!
//! A is factorised by banded Gaussian elimination with partial pivoting (the algorithm of
//! LAPACK's `dgbtf2`, storage with kl extra super-diagonals for the pivoting fill), then
//! the Schur complement `S = D − C A⁻¹ B` by dense LU with partial pivoting. Cost
//! O(n kl (kl + ku) + n m (kl + ku) + m³).
//!
//! Why not a general sparse LU: faer's sparse LU with a COLAMD ordering measured 0.8–1.2 ms
//! per factorisation for the 385-unknown hinged HALE wing (the fill-reducing ordering does
//! not find the natural band order, and supernodal overheads dominate at this size), against
//! ~0.05 ms here.

/// Why a factorisation failed.
#[derive(Debug, Clone, thiserror::Error)]
#[error("banded LU: {0}")]
pub struct BandedLuError(pub String);

/// Where one pattern entry goes.
#[derive(Debug, Clone, Copy)]
enum Target {
    Band(usize),
    B(usize),
    C(usize),
    D(usize),
}

/// Bordered banded LU with a fixed pattern (see the module documentation).
#[derive(Debug, Clone)]
pub struct BorderedBandedLu {
    n: usize,
    m: usize,
    kl: usize,
    ku: usize,
    kv: usize,
    ldab: usize,
    band: Vec<f64>,
    pivots: Vec<usize>,
    /// B (n × m, column-major); after factorisation A⁻¹ B.
    b: Vec<f64>,
    /// C (m × n, row-major).
    c: Vec<f64>,
    /// D (m × m, row-major); after factorisation the LU of the Schur complement.
    d: Vec<f64>,
    d_pivots: Vec<usize>,
    targets: Vec<Target>,
    factored: bool,
}

impl BorderedBandedLu {
    /// Analyse a pattern of `(row, col)` pairs of a `(n + border) × (n + border)` matrix whose
    /// last `border` rows and columns are the border.
    pub fn new(size: usize, border: usize, pattern: &[(usize, usize)]) -> Result<Self, BandedLuError> {
        if border > size {
            return Err(BandedLuError("border larger than the matrix".into()));
        }
        let n = size - border;
        let (mut kl, mut ku) = (0, 0);
        for &(i, j) in pattern {
            if i >= size || j >= size {
                return Err(BandedLuError(format!("entry ({i}, {j}) outside the {size} × {size} matrix")));
            }
            if i < n && j < n {
                if i > j {
                    kl = kl.max(i - j);
                } else {
                    ku = ku.max(j - i);
                }
            }
        }
        let kv = kl + ku;
        let ldab = 2 * kl + ku + 1;
        let targets = pattern
            .iter()
            .map(|&(i, j)| match (i < n, j < n) {
                (true, true) => Target::Band(kv + i - j + j * ldab),
                (true, false) => Target::B(i + (j - n) * n),
                (false, true) => Target::C((i - n) * n + j),
                (false, false) => Target::D((i - n) * border + (j - n)),
            })
            .collect();
        Ok(Self {
            n,
            m: border,
            kl,
            ku,
            kv,
            ldab,
            band: vec![0.0; ldab * n],
            pivots: vec![0; n],
            b: vec![0.0; n * border],
            c: vec![0.0; border * n],
            d: vec![0.0; border * border],
            d_pivots: vec![0; border],
            targets,
            factored: false,
        })
    }

    /// Lower and upper bandwidths of the banded block.
    pub fn bandwidths(&self) -> (usize, usize) {
        (self.kl, self.ku)
    }

    #[inline(always)]
    fn at(&self, i: usize, j: usize) -> usize {
        self.kv + i - j + j * self.ldab
    }

    /// The dense matrix of `values` (pattern order), for tests and modal analysis.
    pub fn dense(&self, pattern: &[(usize, usize)], values: &[f64]) -> nalgebra::DMatrix<f64> {
        let size = self.n + self.m;
        let mut out = nalgebra::DMatrix::zeros(size, size);
        for (&(i, j), v) in pattern.iter().zip(values) {
            out[(i, j)] += v;
        }
        out
    }

    /// Factorise the matrix of `values` (in pattern order; duplicates are summed).
    pub fn factor(&mut self, values: &[f64]) -> Result<(), BandedLuError> {
        self.factored = false;
        if values.len() != self.targets.len() {
            return Err(BandedLuError("values do not match the pattern".into()));
        }
        self.band.iter_mut().for_each(|x| *x = 0.0);
        self.b.iter_mut().for_each(|x| *x = 0.0);
        self.c.iter_mut().for_each(|x| *x = 0.0);
        self.d.iter_mut().for_each(|x| *x = 0.0);
        for (t, &v) in self.targets.iter().zip(values) {
            match *t {
                Target::Band(k) => self.band[k] += v,
                Target::B(k) => self.b[k] += v,
                Target::C(k) => self.c[k] += v,
                Target::D(k) => self.d[k] += v,
            }
        }
        self.factor_band()?;
        // X = A⁻¹ B, column by column (stored in place of B).
        let (n, m) = (self.n, self.m);
        let mut col = vec![0.0; n];
        for k in 0..m {
            col.copy_from_slice(&self.b[k * n..(k + 1) * n]);
            self.solve_band(&mut col);
            self.b[k * n..(k + 1) * n].copy_from_slice(&col);
        }
        // S = D − C X, then its LU.
        for r in 0..m {
            for k in 0..m {
                let cx: f64 = (0..n).map(|j| self.c[r * n + j] * self.b[k * n + j]).sum();
                self.d[r * m + k] -= cx;
            }
        }
        dense_lu(&mut self.d, m, &mut self.d_pivots)?;
        self.factored = true;
        Ok(())
    }

    /// Banded LU with partial pivoting, in place (LAPACK `dgbtf2`).
    fn factor_band(&mut self) -> Result<(), BandedLuError> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let mut ju = 0;
        for j in 0..n {
            let km = kl.min(n - 1 - j);
            let mut p = j;
            let mut best = self.band[self.at(j, j)].abs();
            for i in j + 1..=j + km {
                let v = self.band[self.at(i, j)].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.pivots[j] = p;
            if best == 0.0 || !best.is_finite() {
                return Err(BandedLuError(format!("singular matrix (pivot {j})")));
            }
            ju = ju.max((p + ku).min(n - 1));
            if p != j {
                for c in j..=ju {
                    let (a, b) = (self.at(j, c), self.at(p, c));
                    self.band.swap(a, b);
                }
            }
            let pivot = self.band[self.at(j, j)];
            for i in j + 1..=j + km {
                let k = self.at(i, j);
                self.band[k] /= pivot;
            }
            for c in j + 1..=ju {
                let ujc = self.band[self.at(j, c)];
                if ujc == 0.0 {
                    continue;
                }
                let base_l = self.at(j, j) + 1;
                let base_a = self.at(j, c) + 1;
                for r in 0..km {
                    let l = self.band[base_l + r];
                    self.band[base_a + r] -= l * ujc;
                }
            }
        }
        Ok(())
    }

    /// Solve A x = rhs in place with the banded factors.
    fn solve_band(&self, x: &mut [f64]) {
        let (n, kl, kv) = (self.n, self.kl, self.kv);
        for j in 0..n {
            let p = self.pivots[j];
            if p != j {
                x.swap(j, p);
            }
            let km = kl.min(n - 1 - j);
            let xj = x[j];
            if xj != 0.0 {
                let base = self.at(j, j) + 1;
                for r in 0..km {
                    x[j + 1 + r] -= self.band[base + r] * xj;
                }
            }
        }
        for j in (0..n).rev() {
            x[j] /= self.band[self.at(j, j)];
            let xj = x[j];
            let top = j.saturating_sub(kv);
            for i in top..j {
                x[i] -= self.band[self.at(i, j)] * xj;
            }
        }
    }

    /// Solve in place with the last factorisation: `rhs` ← M⁻¹ rhs.
    pub fn solve_in_place(&self, rhs: &mut [f64]) -> Result<(), BandedLuError> {
        if !self.factored {
            return Err(BandedLuError("no factorisation".into()));
        }
        let (n, m) = (self.n, self.m);
        if rhs.len() != n + m {
            return Err(BandedLuError("right-hand side of the wrong length".into()));
        }
        let (top, bottom) = rhs.split_at_mut(n);
        self.solve_band(top);
        // z = S⁻¹ (r_b − C y)
        for r in 0..m {
            let cy: f64 = (0..n).map(|j| self.c[r * n + j] * top[j]).sum();
            bottom[r] -= cy;
        }
        dense_lu_solve(&self.d, m, &self.d_pivots, bottom);
        // x = y − X z
        for k in 0..m {
            let zk = bottom[k];
            for j in 0..n {
                top[j] -= self.b[k * n + j] * zk;
            }
        }
        Ok(())
    }
}

/// Dense LU with partial pivoting of an m × m row-major matrix, in place.
fn dense_lu(a: &mut [f64], m: usize, pivots: &mut [usize]) -> Result<(), BandedLuError> {
    for j in 0..m {
        let p = (j..m).max_by(|&x, &y| a[x * m + j].abs().total_cmp(&a[y * m + j].abs())).unwrap_or(j);
        pivots[j] = p;
        if a[p * m + j] == 0.0 || !a[p * m + j].is_finite() {
            return Err(BandedLuError(format!("singular border block (pivot {j})")));
        }
        if p != j {
            for c in 0..m {
                a.swap(j * m + c, p * m + c);
            }
        }
        for i in j + 1..m {
            a[i * m + j] /= a[j * m + j];
            let l = a[i * m + j];
            for c in j + 1..m {
                a[i * m + c] -= l * a[j * m + c];
            }
        }
    }
    Ok(())
}

/// Solve with [`dense_lu`]'s factors: its row swaps include the multipliers, so all of them
/// are applied before the forward substitution.
fn dense_lu_solve(a: &[f64], m: usize, pivots: &[usize], x: &mut [f64]) {
    for j in 0..m {
        x.swap(j, pivots[j]);
    }
    for j in 0..m {
        for i in j + 1..m {
            x[i] -= a[i * m + j] * x[j];
        }
    }
    for j in (0..m).rev() {
        x[j] /= a[j * m + j];
        for i in 0..j {
            x[i] -= a[i * m + j] * x[j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random-ish bordered banded system solved against nalgebra's dense LU.
    #[test]
    fn matches_dense_lu() {
        let (n, m, kl, ku) = (40, 3, 4, 6);
        let size = n + m;
        let mut pattern = vec![];
        let mut values = vec![];
        let mut seed = 1u64;
        let mut rand = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 33) as f64 / (1u64 << 31) as f64) - 0.5
        };
        for i in 0..size {
            for j in 0..size {
                let band = i < n && j < n && (j + kl >= i) && (i + ku >= j);
                let border = i >= n || j >= n;
                if band || border {
                    pattern.push((i, j));
                    // Small diagonal: forces pivoting.
                    values.push(if i == j { 0.1 * rand() } else { rand() });
                }
            }
        }
        // A duplicate entry, summed.
        pattern.push((3, 3));
        values.push(0.7);
        let mut lu = BorderedBandedLu::new(size, m, &pattern).unwrap();
        assert_eq!(lu.bandwidths(), (kl, ku));
        lu.factor(&values).unwrap();
        let dense = lu.dense(&pattern, &values);
        let rhs: Vec<f64> = (0..size).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut x = rhs.clone();
        lu.solve_in_place(&mut x).unwrap();
        let reference = dense.clone().lu().solve(&nalgebra::DVector::from(rhs)).unwrap();
        let err = (nalgebra::DVector::from(x) - &reference).amax() / reference.amax();
        assert!(err < 1e-10, "{err}");
    }
}
