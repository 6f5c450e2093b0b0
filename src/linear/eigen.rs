//! Eigenvalues of the linearised coupled step ([`super::coupled`]) near the structural
//! modes, without forming its (large) state matrix.
//!
//! A solution `x_{n+1} = z x_n` of the step makes every wake row a delayed copy of the
//! trailing edge: wake ring row r holds `E Γ z^{−(r+1)}` and wake vertex row r
//! `E_q q z^{−(r+1)}` at the new time, and Newmark's rule gives `q = a(z) q̈`, `q̇ = b(z) q̈`
//! with `b = Δt ((1 − γ) + γ z)/(z − 1)` and `a = (Δt b + Δt² ((½ − β) + β z))/(z − 1)`; the
//! backward difference of Γ is `c(z) Γ`, `c = (3 − 4/z + 1/z²)/(2Δt)`. With the beam's
//! unknowns in a basis Φ (`q̈ = Φ η̈`; the identity keeps them all, a few structural modes
//! give the Galerkin reduction of the beam equations, premultiplied by Φᵀ), the step's
//! equations reduce to `T(z) (Γ, η̈) = 0` with
//!
//! ```text
//! T(z) = [ A + Σ ρ_r A_w,r E                   a G_q Φ + b G_q̇ Φ + a Σ ρ_r R_w,r E_q Φ       ]
//!        [ −Φᵀ P (L_Γ + c L_Γ̇) − Σ ρ_r Φᵀ P L_Γw,r E   Φᵀ (M + b C̃ + a K̃) Φ − a Σ ρ_r Φᵀ P L_w,r E_q Φ ]
//! ```
//!
//! (`ρ_r = z^{−(r+1)}`, `A_w,r`, `L_Γw,r` the columns of wake row r's rings, `R_w,r`, `L_w,r`
//! those of its vertices, `C̃ = C − P H_q̇`, `K̃ = K − P H_q`), a nonlinear eigenvalue problem of
//! the size of the bound circulations and the beam basis, whose roots are exactly
//! eigenvalues of the step (of its Galerkin reduction with a modal basis). The wake-row
//! sums are one matrix product: each family of per-row matrices is stored as one column per
//! row, times the `R × 4` matrix of `(Re ρ_r, Im ρ_r, Re ρ_r', Im ρ_r')`; the rank of the
//! shedding map E (one trailing-edge ring per panel column) is applied after the sum.
//! Each root is found by Newton's method for nonlinear eigenproblems (Ruhe 1973):
//! `u = T(z)⁻¹ T'(z) v`, `z ← z − 1/(wᴴ u)`, `v ← u/(wᴴ u)`, from a start vector.

use nalgebra::{Complex, DMatrix, DVector};

use super::LinearError;
use super::coupled::{LinearAeroelastic, LinearState, Sizes};

type C = Complex<f64>;

/// One root of the linearised step.
#[derive(Debug, Clone)]
pub struct Root {
    /// Eigenvalue of the step, `z = exp(s Δt)`.
    pub z: C,
    /// The continuous-time root `s = ln z / Δt` (1/s).
    pub s: C,
    /// Frequency `|Im s| / 2π` (Hz).
    pub freq_hz: f64,
    /// Damping ratio `−Re s / |s|` (–).
    pub damping_ratio: f64,
    /// The eigenvector `(Γ, η̈)` at the new time, normalised by the start vector.
    pub vector: DVector<C>,
    /// Newton iterations.
    pub iterations: usize,
}

/// The matrices of `T(z)` (see the module documentation), in the beam basis Φ.
pub struct Characteristic {
    dt: f64,
    newmark: (f64, f64),
    sizes: Sizes,
    /// The trailing-edge ring of each panel column as a weighted sum of unknowns (E).
    shed: Vec<[(usize, f64); 2]>,
    /// `E_q` (the trailing-edge ring row's vertices against q), for the states.
    te_q: DMatrix<f64>,
    /// Φ (`nq × m`).
    basis: DMatrix<f64>,
    aic: DMatrix<f64>,
    g_q: DMatrix<f64>,
    g_qd: DMatrix<f64>,
    l_gamma: DMatrix<f64>,
    l_rate: DMatrix<f64>,
    mass: DMatrix<f64>,
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    /// `vec A_w,r` (n × C), one column per wake row.
    wake_rings: DMatrix<f64>,
    /// `vec Φᵀ P L_Γw,r` (m × C).
    wake_ring_loads: DMatrix<f64>,
    /// `vec R_w,r E_q Φ` (n × m), one column per wake vertex row (none when frozen).
    wake_vertices: DMatrix<f64>,
    /// `vec Φᵀ P L_w,r E_q Φ` (m × m).
    wake_vertex_loads: DMatrix<f64>,
}

impl Characteristic {
    /// The characteristic matrices of `model` with all its beam unknowns.
    pub fn new(model: &LinearAeroelastic) -> Self {
        Self::projected(model, DMatrix::identity(model.sizes.q, model.sizes.q))
    }

    /// The characteristic matrices of `model` with the beam's unknowns in the basis
    /// `basis` (`nq × m`, full column rank; e.g. [`basis_from_shapes`]).
    pub fn projected(model: &LinearAeroelastic, basis: DMatrix<f64>) -> Self {
        let (s, b) = (model.sizes, &model.blocks);
        let phi_t = basis.transpose();
        let loads_to_basis = &phi_t * &b.p;
        let te_basis = &b.te_q * &basis;
        let row = 3 * s.vertex_columns;
        let (n, m) = (s.n, basis.ncols());
        let reshape = |mat: DMatrix<f64>, per_row: usize, rows: usize| {
            DMatrix::from_column_slice(per_row, rows, mat.as_slice())
        };
        let ring_loads = &loads_to_basis * &b.l_wake;
        let vertex_loads = &loads_to_basis * &b.l_wake_geometry;
        let mut wake_vertices = DMatrix::zeros(n * m, s.geometry_rows);
        let mut wake_vertex_loads = DMatrix::zeros(m * m, s.geometry_rows);
        for r in 0..s.geometry_rows {
            let np = b.r_wake_geometry.columns(r * row, row) * &te_basis;
            wake_vertices.column_mut(r).copy_from_slice(np.as_slice());
            let loads = vertex_loads.columns(r * row, row) * &te_basis;
            wake_vertex_loads.column_mut(r).copy_from_slice(loads.as_slice());
        }
        let project = |mat: &DMatrix<f64>| &phi_t * mat * &basis;
        Self {
            dt: model.dt,
            newmark: model.newmark,
            sizes: s,
            shed: b.shed.clone(),
            te_q: b.te_q.clone(),
            aic: b.aic.clone(),
            g_q: &b.g_q * &basis,
            g_qd: &b.g_qd * &basis,
            l_gamma: &loads_to_basis * &b.l_gamma,
            l_rate: &loads_to_basis * &b.l_rate,
            mass: project(&b.m),
            damping: project(&(&b.c - &b.p * &b.h_qd)),
            stiffness: project(&(&b.k - &b.p * &b.h_q)),
            wake_rings: reshape(b.wake_aic.clone(), n * s.columns, s.wake_rows),
            wake_ring_loads: reshape(ring_loads, m * s.columns, s.wake_rows),
            wake_vertices,
            wake_vertex_loads,
            basis,
        }
    }

    /// Size of the beam basis (its last rows and columns of `T(z)`).
    pub fn basis_size(&self) -> usize {
        self.basis.ncols()
    }

    /// Size of `T(z)`: the bound circulations and the basis.
    pub fn dimension(&self) -> usize {
        self.sizes.n + self.basis.ncols()
    }

    /// `T(z)` and `T'(z)`.
    pub fn matrices(&self, z: C) -> (DMatrix<C>, DMatrix<C>) {
        let (s, dt) = (self.sizes, self.dt);
        let (n, m) = (s.n, self.basis.ncols());
        let k = Coefficients::at(z, dt, self.newmark);
        let (rings, d_rings) = wake_sum(&self.wake_rings, z, n, s.columns);
        let (ring_loads, d_ring_loads) = wake_sum(&self.wake_ring_loads, z, m, s.columns);
        let (verts, d_verts) = wake_sum(&self.wake_vertices, z, n, m);
        let (vert_loads, d_vert_loads) = wake_sum(&self.wake_vertex_loads, z, m, m);
        let c = |mat: &DMatrix<f64>, f: C| mat.map(|v| f * v);
        let mut t = DMatrix::<C>::zeros(n + m, n + m);
        let mut d = DMatrix::<C>::zeros(n + m, n + m);
        t.view_mut((0, 0), (n, n)).copy_from(&(c(&self.aic, C::ONE) + self.times_shed(&rings)));
        d.view_mut((0, 0), (n, n)).copy_from(&self.times_shed(&d_rings));
        let coupling = |a: C, b: C| c(&self.g_q, a) + c(&self.g_qd, b);
        t.view_mut((0, n), (n, m)).copy_from(&(coupling(k.a, k.b) + &verts * k.a));
        d.view_mut((0, n), (n, m)).copy_from(&(coupling(k.da, k.db) + &verts * k.da + &d_verts * k.a));
        let loads = |one: C, rate: C| c(&self.l_gamma, one) + c(&self.l_rate, rate);
        t.view_mut((n, 0), (m, n)).copy_from(&(-(loads(C::ONE, k.c) + self.times_shed(&ring_loads))));
        d.view_mut((n, 0), (m, n)).copy_from(&(-(loads(C::ZERO, k.dc) + self.times_shed(&d_ring_loads))));
        let beam = |one: C, b: C, a: C| c(&self.mass, one) + c(&self.damping, b) + c(&self.stiffness, a);
        t.view_mut((n, n), (m, m)).copy_from(&(beam(C::ONE, k.b, k.a) - &vert_loads * k.a));
        let d_beam = beam(C::ZERO, k.db, k.da) - &vert_loads * k.da - &d_vert_loads * k.a;
        d.view_mut((n, n), (m, m)).copy_from(&d_beam);
        (t, d)
    }

    /// `X E`: the columns of `x` (one per panel column's trailing-edge ring) carried to the
    /// unknowns by the shedding weights.
    fn times_shed(&self, x: &DMatrix<C>) -> DMatrix<C> {
        let mut out = DMatrix::<C>::zeros(x.nrows(), self.sizes.n);
        for (j, w) in self.shed.iter().enumerate() {
            for &(k, f) in w {
                if f != 0.0 {
                    out.column_mut(k).axpy(C::new(f, 0.0), &x.column(j), C::ONE);
                }
            }
        }
        out
    }

    /// The start vector `(0, η̈)` of a beam shape `q` (in the numbering of the model's
    /// dofs): its least-squares coordinates in the basis.
    pub fn beam_start(&self, q: &DVector<C>) -> DVector<C> {
        self.start(&DVector::zeros(self.sizes.n), q)
    }

    /// The start vector `(Γ, η̈)` of circulations `gamma` and a beam shape `q` (dofs
    /// numbering): Γ as given, η̈ the least-squares coordinates of q in the basis.
    pub fn start(&self, gamma: &DVector<C>, q: &DVector<C>) -> DVector<C> {
        let phi = self.basis.map(|v| C::new(v, 0.0));
        let gram = phi.adjoint() * &phi;
        let eta = gram.lu().solve(&(phi.adjoint() * q)).unwrap_or_else(|| DVector::zeros(phi.ncols()));
        let mut v = DVector::zeros(self.dimension());
        v.rows_mut(0, self.sizes.n).copy_from(gamma);
        v.rows_mut(self.sizes.n, phi.ncols()).copy_from(&eta);
        v
    }

    /// The beam part of a root's vector in the model's dofs, `q̈ = Φ η̈` (q = a(z) q̈ is the
    /// same shape).
    pub fn beam_shape(&self, root: &Root) -> DVector<C> {
        let eta = root.vector.rows(self.sizes.n, self.basis.ncols());
        self.basis.map(|v| C::new(v, 0.0)) * eta
    }

    /// The circulation part of a root's vector.
    pub fn circulations(&self, root: &Root) -> DVector<C> {
        root.vector.rows(0, self.sizes.n).into_owned()
    }

    /// The root nearest (by Newton's method) to the continuous-time guess `s0` (1/s) with
    /// the start vector `start` (e.g. [`Self::beam_start`]); converged when
    /// `|δz| ≤ tolerance |z|` after at least two steps. The iteration converges quadratically down to about 1e-9
    /// (the beam rows are some 1e10 times the aerodynamic ones), so a tolerance of 1e-8 is
    /// the practical one.
    pub fn root_near(
        &self,
        s0: C,
        start: &DVector<C>,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<Root, LinearError> {
        let dt = self.dt;
        let mut z = (s0 * dt).exp();
        let w = start.clone();
        let mut v = start / w.dotc(start);
        for it in 1..=max_iterations {
            let (t, dt_m) = self.matrices(z);
            let u = solve(&t, &(&dt_m * &v)).ok_or_else(|| {
                LinearError::Unsupported("singular T(z) in the eigenvalue iteration".into())
            })?;
            let wu = w.dotc(&u);
            let step = C::ONE / wu;
            if !step.is_finite() {
                break;
            }
            z -= step;
            v = u / wu;
            if it > 1 && step.norm() <= tolerance * z.norm() {
                let s = z.ln() / dt;
                let freq_hz = s.im.abs() / (2.0 * std::f64::consts::PI);
                let damping_ratio = -s.re / s.norm();
                return Ok(Root { z, s, freq_hz, damping_ratio, vector: v, iterations: it });
            }
        }
        Err(LinearError::Unsupported(format!("the eigenvalue iteration from s = {s0} did not converge")))
    }

    /// The state at the old time of the solution `x_{n+1} = z x_n` of `root`: its real and
    /// imaginary parts (each a state of the real step).
    pub fn states(&self, root: &Root) -> [LinearState; 2] {
        let (s, dt) = (self.sizes, self.dt);
        let k = Coefficients::at(root.z, dt, self.newmark);
        let z = root.z;
        let gamma_new = self.circulations(root);
        let qdd_new = self.beam_shape(root);
        let q_new = &qdd_new * k.a;
        let cplx = |m: &DMatrix<f64>| m.map(|v| C::new(v, 0.0));
        let mut shed = DVector::<C>::zeros(s.columns);
        for (j, w) in self.shed.iter().enumerate() {
            shed[j] = w.iter().map(|&(k, f)| gamma_new[k] * f).sum();
        }
        let te = cplx(&self.te_q) * &q_new;
        let row = 3 * s.vertex_columns;
        let mut wake = DVector::<C>::zeros(s.wake_rows * s.columns);
        let mut wake_geometry = DVector::<C>::zeros(s.geometry_rows * row);
        let mut rho = C::ONE / (z * z);
        for r in 0..s.wake_rows {
            wake.rows_mut(r * s.columns, s.columns).copy_from(&(&shed * rho));
            if r < s.geometry_rows {
                wake_geometry.rows_mut(r * row, row).copy_from(&(&te * rho));
            }
            rho /= z;
        }
        let zinv = C::ONE / z;
        let part = |f: fn(&C) -> f64| LinearState {
            gamma: (&gamma_new * zinv).map(|c| f(&c)),
            gamma_previous: (&gamma_new * (zinv * zinv)).map(|c| f(&c)),
            wake: wake.map(|c| f(&c)),
            wake_geometry: wake_geometry.map(|c| f(&c)),
            deflection: DVector::zeros(s.surfaces),
            q: (&q_new * zinv).map(|c| f(&c)),
            qd: (&qdd_new * (k.b * zinv)).map(|c| f(&c)),
            qdd: (&qdd_new * zinv).map(|c| f(&c)),
        };
        [part(|c| c.re), part(|c| c.im)]
    }
}

/// `t⁻¹ rhs` by faer's partially pivoted LU (`None` when singular).
fn solve(t: &DMatrix<C>, rhs: &DVector<C>) -> Option<DVector<C>> {
    use faer::linalg::solvers::Solve;
    let n = t.nrows();
    let a = faer::Mat::<C>::from_fn(n, n, |i, j| t[(i, j)]);
    let b = faer::Mat::<C>::from_fn(n, 1, |i, _| rhs[i]);
    let x = a.partial_piv_lu().solve(&b);
    let out = DVector::from_fn(n, |i, _| x[(i, 0)]);
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// The scalar factors of `T(z)` and their derivatives in z.
struct Coefficients {
    a: C,
    da: C,
    b: C,
    db: C,
    c: C,
    dc: C,
}

impl Coefficients {
    /// Newmark's `q = a q̈`, `q̇ = b q̈` and the backward difference `c` (module
    /// documentation) at z for the step `dt` (s) and `(β, γ)`.
    fn at(z: C, dt: f64, (beta, gamma): (f64, f64)) -> Self {
        let one = C::ONE;
        let zm1 = z - one;
        let b = (one * (1.0 - gamma) + z * gamma) * dt / zm1;
        let db = -one * dt / (zm1 * zm1);
        let num = b * dt + (one * (0.5 - beta) + z * beta) * (dt * dt);
        let a = num / zm1;
        let da = ((db * dt + one * (beta * dt * dt)) * zm1 - num) / (zm1 * zm1);
        let c = (one * 3.0 - one * 4.0 / z + one / (z * z)) / (2.0 * dt);
        let dc = (one * 4.0 / (z * z) - one * 2.0 / (z * z * z)) / (2.0 * dt);
        Self { a, da, b, db, c, dc }
    }
}

/// `Σ_r ρ_r X_r` and `Σ_r ρ_r' X_r` for the per-row matrices `X_r` (`rows × cols`) stored
/// as the columns of `stack`, `ρ_r = z^{−(r+1)}`, `ρ_r' = −(r + 1) z^{−(r+2)}`: one pass
/// over the stack.
fn wake_sum(stack: &DMatrix<f64>, z: C, rows: usize, cols: usize) -> (DMatrix<C>, DMatrix<C>) {
    let len = rows * cols;
    let (mut sum, mut derivative) = (vec![C::ZERO; len], vec![C::ZERO; len]);
    let zinv = C::ONE / z;
    let mut rho = zinv;
    for r in 0..stack.ncols() {
        let drho = -rho * zinv * ((r + 1) as f64);
        let column = &stack.as_slice()[r * len..(r + 1) * len];
        for ((s, d), x) in sum.iter_mut().zip(derivative.iter_mut()).zip(column) {
            *s += rho * *x;
            *d += drho * *x;
        }
        rho *= zinv;
    }
    (DMatrix::from_vec(rows, cols, sum), DMatrix::from_vec(rows, cols, derivative))
}

/// The beam shapes `shapes` (six values per node, the beam's node numbering) in the
/// numbering of `lin`'s dofs, as the columns of a basis (clamped nodes dropped).
pub fn basis_from_shapes(lin: &LinearAeroelastic, shapes: &[Vec<f64>]) -> DMatrix<f64> {
    let mut basis = DMatrix::zeros(lin.dofs.structural, shapes.len());
    for (col, shape) in shapes.iter().enumerate() {
        for (node, first) in lin.dofs.node.iter().enumerate() {
            if let Some(g) = first {
                for c in 0..6 {
                    basis[(g + c, col)] = shape[6 * node + c];
                }
            }
        }
    }
    basis
}

/// Starting guesses from the beam's natural modes about `state` (weight included, loads
/// not): `(i ω, shape in the numbering of `lin.dofs`)` for the lowest `count` modes.
pub fn structural_guesses(
    lin: &LinearAeroelastic,
    beam: &crate::beam::BeamModel,
    state: &crate::beam::BeamState,
    count: usize,
) -> Result<Vec<(C, DVector<f64>)>, LinearError> {
    let modes = crate::beam::solve_modal(beam, state, count)?;
    let shapes: Vec<Vec<f64>> = modes.modes.iter().map(|m| m.shape.clone()).collect();
    let basis = basis_from_shapes(lin, &shapes);
    Ok(modes
        .modes
        .iter()
        .enumerate()
        .map(|(i, mode)| (C::new(0.0, mode.omega_rad_s), basis.column(i).into_owned()))
        .collect())
}
