//! The coupled beam–UVLM step (`aeroelastic::dynamics`) linearised about a static
//! aeroelastic equilibrium of a clamped wing: a discrete-time linear system with the step
//! of the nonlinear time marching.
//!
//! State `x = (Γ, Γ⁻, Γ_w, ζ_w, β, q, q̇, q̈)`: the bound circulations now and one step
//! earlier, the wake ring circulations, the wake vertices behind its first row, the last
//! deflections, and the beam's unknowns with their rates (all increments from the
//! equilibrium). Inputs: the control-surface deflections and rates at the new time, in
//! lattice order. One step:
//!
//! ```text
//! Γ_w' = S Γ_w + E Γ                  (the trailing-edge rings shed, the rows convected)
//! ζ_w' = S ζ_w + E_q q + E_β β        (the trailing-edge ring row convected into the wake)
//! q' = q_p + β Δt² q̈',  q̇' = q̇_p + γ Δt q̈'   (Newmark; q_p, q̇_p the predictors)
//! A Γ' + A_w Γ_w' + R_w ζ_w' + G_q q' + G_q̇ q̇' + R_β β' + R_β̇ β̇' = 0   (non-penetration)
//! L' = H_q q' + H_q̇ q̇' + L_Γ Γ' + L_Γw Γ_w' + L_w ζ_w' + L_Γ̇ (3Γ' − 4Γ + Γ⁻)/(2Δt)
//!      + L_β β' + L_β̇ β̇'
//! M q̈' + C q̇' + K q' = P L'                                           (beam)
//! ```
//!
//! with `G_q = R_ζ T`, `G_q̇ = R_ζ̇ T`, `H_q = L_ζ T + L_x T_x`, `H_q̇ = L_ζ̇ T` from the
//! UVLM blocks ([`super::non_penetration`], [`super::loads`]) and the transfer
//! ([`super::transfer`]), and K, C, M the beam's tangent matrices at the equilibrium with its
//! aerodynamic loads (dead in A) and weight. The strongly coupled nonlinear step with a
//! prescribed wake satisfies the same equations at convergence, so the two agree to first
//! order. [`WakeGeometry::Frozen`] drops the wake-geometry terms (`R_w`, `L_w`): the wake
//! behind its first row then keeps the equilibrium's shape, the usual frozen-wake model.

use nalgebra::{DMatrix, DVector};

use super::LinearError;
use super::geometry::trailing_edge_ring;
use super::loads::linearise_station_loads;
use super::non_penetration::linearise_non_penetration;
use super::transfer::linearise_transfer;
use crate::aeroelastic::AeroelasticSimulation;
use crate::aeroelastic::model::AeroelasticModel;
use crate::beam::assembly::{Assembler, AssemblyInputs, DofMap, Seeds};
use crate::beam::element::BodyKinematics;
use crate::beam::{BeamState, BodyDofs, NewmarkSettings, NodalLoad};
use crate::uvlm::{Inputs, UvlmSettings, UvlmState};

pub use super::WakeGeometry;

/// The linearised coupled step.
pub struct LinearAeroelastic {
    /// Time step Δt (s).
    pub dt: f64,
    /// The beam's unknowns (the columns of q).
    pub dofs: DofMap,
    pub(super) newmark: (f64, f64),
    pub(super) sizes: Sizes,
    /// LU of the matrix of the new unknowns `(Γ', q̈')`.
    system: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    pub(super) blocks: Blocks,
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Sizes {
    /// Unknown circulations.
    pub(super) n: usize,
    /// Panel columns C (rings per wake row).
    pub(super) columns: usize,
    /// Wake rows.
    pub(super) wake_rows: usize,
    /// Wake vertex rows that are states: `wake_rows` with a convected wake geometry, 0
    /// with a frozen one.
    pub(super) geometry_rows: usize,
    /// Vertex columns C + 1.
    pub(super) vertex_columns: usize,
    /// Control surfaces.
    pub(super) surfaces: usize,
    /// Beam unknowns.
    pub(super) q: usize,
}

/// The matrices of the step (see the module documentation).
pub(super) struct Blocks {
    pub(super) aic: DMatrix<f64>,
    pub(super) m: DMatrix<f64>,
    pub(super) wake_aic: DMatrix<f64>,
    pub(super) r_wake_geometry: DMatrix<f64>,
    pub(super) l_wake_geometry: DMatrix<f64>,
    pub(super) te_q: DMatrix<f64>,
    pub(super) te_beta: DMatrix<f64>,
    pub(super) g_q: DMatrix<f64>,
    pub(super) g_qd: DMatrix<f64>,
    pub(super) r_beta: DMatrix<f64>,
    pub(super) r_beta_rate: DMatrix<f64>,
    pub(super) h_q: DMatrix<f64>,
    pub(super) h_qd: DMatrix<f64>,
    pub(super) l_gamma: DMatrix<f64>,
    pub(super) l_wake: DMatrix<f64>,
    pub(super) l_rate: DMatrix<f64>,
    pub(super) l_beta: DMatrix<f64>,
    pub(super) l_beta_rate: DMatrix<f64>,
    pub(super) p: DMatrix<f64>,
    pub(super) k: DMatrix<f64>,
    pub(super) c: DMatrix<f64>,
    /// The trailing-edge ring of each panel column as a weighted sum of unknowns.
    pub(super) shed: Vec<[(usize, f64); 2]>,
}

/// Increments of the state from the equilibrium.
#[derive(Debug, Clone)]
pub struct LinearState {
    /// Bound circulations Γ (m²/s).
    pub gamma: DVector<f64>,
    /// One step earlier (m²/s).
    pub gamma_previous: DVector<f64>,
    /// Wake ring circulations, `r C + j` (m²/s).
    pub wake: DVector<f64>,
    /// Wake vertices of grid rows `M + 1 …`, `3 (r (C + 1) + c) + d` (m); empty with a
    /// frozen wake geometry.
    pub wake_geometry: DVector<f64>,
    /// The deflections of the last step (rad).
    pub deflection: DVector<f64>,
    /// Beam unknowns q (m, rad).
    pub q: DVector<f64>,
    /// Their rates (m/s, rad/s).
    pub qd: DVector<f64>,
    /// Their second rates (m/s², rad/s²).
    pub qdd: DVector<f64>,
}

/// What the linearisation is about: the coupled model at a static equilibrium.
pub struct CoupledEquilibrium<'a> {
    /// The model (a clamped wing).
    pub model: &'a AeroelasticModel,
    /// The beam at the equilibrium, at rest.
    pub beam: &'a BeamState,
    /// The UVLM state at the equilibrium (its wake and circulations).
    pub uvlm: &'a UvlmState,
    /// The UVLM inputs of the equilibrium (undeflected, time step Δt).
    pub inputs: &'a Inputs<'a>,
    /// UVLM settings (density, core).
    pub uvlm_settings: &'a UvlmSettings,
    /// The nodal loads of the equilibrium (dead, in A).
    pub loads: &'a [NodalLoad],
    /// Structural time integration.
    pub newmark: &'a NewmarkSettings,
    /// The wake's geometry.
    pub wake: WakeGeometry,
}

impl LinearAeroelastic {
    /// Linearise the coupled step about `eq`.
    pub fn new(eq: &CoupledEquilibrium<'_>) -> Result<Self, LinearError> {
        let model = eq.model;
        let lat = &model.lattice;
        if !matches!(model.beam.body, BodyDofs::Fixed) {
            return Err(LinearError::Unsupported(
                "the coupled linearisation needs a clamped wing (cantilever)".into(),
            ));
        }
        let np = linearise_non_penetration(lat, eq.uvlm, eq.inputs, eq.uvlm_settings, eq.wake)?;
        let loads = linearise_station_loads(lat, eq.uvlm, eq.inputs, eq.uvlm_settings, eq.wake)?;
        let (k, c, m, dofs) = tangent_matrices(model, eq.beam, eq.loads)?;
        let transfer = linearise_transfer(model, eq.beam, &dofs);
        let dt = eq.inputs.dt;
        let newmark = (eq.newmark.beta(), eq.newmark.gamma());
        let sizes = Sizes {
            n: lat.n_active(),
            columns: lat.n_panel_columns(),
            wake_rows: eq.uvlm.n_wake,
            geometry_rows: if eq.wake == WakeGeometry::Convected { eq.uvlm.n_wake } else { 0 },
            vertex_columns: lat.columns.len(),
            surfaces: lat.control_surfaces.len(),
            q: dofs.structural,
        };
        let (te_surface, te_beta) = trailing_edge_ring(lat, eq.inputs.surface);
        let blocks = Blocks {
            aic: np.aic,
            m,
            r_wake_geometry: np.wake_geometry,
            l_wake_geometry: loads.wake_geometry,
            te_q: &te_surface * &transfer.surface,
            te_beta,
            g_q: &np.surface * &transfer.surface,
            g_qd: &np.surface_velocity * &transfer.surface,
            h_q: &loads.surface * &transfer.surface + &loads.reference_points * &transfer.reference_points,
            h_qd: &loads.surface_velocity * &transfer.surface,
            wake_aic: np.wake_aic,
            r_beta: np.deflection,
            r_beta_rate: np.deflection_rate,
            l_gamma: loads.bound,
            l_wake: loads.wake,
            l_rate: loads.bound_rate,
            l_beta: loads.deflection,
            l_beta_rate: loads.deflection_rate,
            p: transfer.loads,
            k,
            c,
            shed: lat
                .col_weights
                .iter()
                .map(|w| w.map(|(k, f)| ((lat.m - 1) * lat.n_active_cols + k, f)))
                .collect(),
        };
        let system = step_matrix(&blocks, sizes, newmark, dt).lu();
        Ok(Self { dt, dofs, newmark, sizes, system, blocks })
    }

    /// Linearise about the current state of the marching `sim` (at rest at a static
    /// equilibrium, as [`AeroelasticSimulation::new`] leaves it): its lattice, UVLM state,
    /// loads, density and Newmark rule.
    pub fn about(sim: &AeroelasticSimulation<'_>, wake: WakeGeometry) -> Result<Self, LinearError> {
        let model = sim.model();
        let motion = sim.lattice_motion();
        let inputs = motion.inputs(sim.dt());
        let loads = model.nodal_loads(sim.forces());
        Self::new(&CoupledEquilibrium {
            model,
            beam: &sim.beam,
            uvlm: &sim.uvlm,
            inputs: &inputs,
            uvlm_settings: sim.uvlm_settings(),
            loads: &loads,
            newmark: &sim.coupling_settings().newmark,
            wake,
        })
    }

    /// The equilibrium itself (all increments zero).
    pub fn rest(&self) -> LinearState {
        let z = |n: usize| DVector::zeros(n);
        let s = self.sizes;
        LinearState {
            gamma: z(s.n),
            gamma_previous: z(s.n),
            wake: z(s.wake_rows * s.columns),
            wake_geometry: z(3 * s.geometry_rows * s.vertex_columns),
            deflection: z(s.surfaces),
            q: z(s.q),
            qd: z(s.q),
            qdd: z(s.q),
        }
    }

    /// One step from `x` with the deflections `beta` (rad) and rates `beta_rate` (rad/s) at
    /// the new time: the new state and the new station loads (`F_0, M_0, F_1, …`, N, N m).
    pub fn step(
        &self,
        x: &LinearState,
        beta: &DVector<f64>,
        beta_rate: &DVector<f64>,
    ) -> (LinearState, DVector<f64>) {
        let (s, b, dt) = (self.sizes, &self.blocks, self.dt);
        let (nb, ng) = self.newmark;
        let wake = self.shed(x);
        let wake_geometry = self.convect(x);
        let q_p = &x.q + &x.qd * dt + &x.qdd * ((0.5 - nb) * dt * dt);
        let qd_p = &x.qd + &x.qdd * ((1.0 - ng) * dt);
        let rate_old = (&x.gamma * -4.0 + &x.gamma_previous) / (2.0 * dt);
        let known_loads = &b.l_wake * &wake
            + &b.l_wake_geometry * &wake_geometry
            + &b.h_q * &q_p
            + &b.h_qd * &qd_p
            + &b.l_rate * &rate_old
            + &b.l_beta * beta
            + &b.l_beta_rate * beta_rate;
        let rhs_aero = -(&b.wake_aic * &wake
            + &b.r_wake_geometry * &wake_geometry
            + &b.g_q * &q_p
            + &b.g_qd * &qd_p
            + &b.r_beta * beta
            + &b.r_beta_rate * beta_rate);
        let rhs_beam = &b.p * &known_loads - &b.c * &qd_p - &b.k * &q_p;
        let mut rhs = DVector::zeros(s.n + s.q);
        rhs.rows_mut(0, s.n).copy_from(&rhs_aero);
        rhs.rows_mut(s.n, s.q).copy_from(&rhs_beam);
        let z = self.system.solve(&rhs).unwrap_or(rhs);
        let (gamma, qdd) = (z.rows(0, s.n).into_owned(), z.rows(s.n, s.q).into_owned());
        let q = q_p + &qdd * (nb * dt * dt);
        let qd = qd_p + &qdd * (ng * dt);
        let loads = known_loads
            + (&b.l_gamma + &b.l_rate * (1.5 / dt)) * &gamma
            + (&b.h_q * (nb * dt * dt) + &b.h_qd * (ng * dt)) * &qdd;
        let deflection = beta.clone();
        (
            LinearState {
                gamma_previous: x.gamma.clone(),
                gamma,
                wake,
                wake_geometry,
                deflection,
                q,
                qd,
                qdd,
            },
            loads,
        )
    }

    /// The wake vertices after convection: row 0 (grid row M + 1) the trailing-edge ring row
    /// of the old state, row r the old row r − 1 (none with a frozen wake geometry).
    fn convect(&self, x: &LinearState) -> DVector<f64> {
        let row = 3 * self.sizes.vertex_columns;
        let rows = self.sizes.geometry_rows;
        let mut out = DVector::zeros(rows * row);
        if rows == 0 {
            return out;
        }
        let te = &self.blocks.te_q * &x.q + &self.blocks.te_beta * &x.deflection;
        out.rows_mut(0, row).copy_from(&te);
        if rows > 1 {
            out.rows_mut(row, (rows - 1) * row).copy_from(&x.wake_geometry.rows(0, (rows - 1) * row));
        }
        out
    }

    /// The wake after shedding: row 0 the trailing-edge rings of Γ, row r the old row r − 1.
    fn shed(&self, x: &LinearState) -> DVector<f64> {
        let (nc, rows) = (self.sizes.columns, self.sizes.wake_rows);
        let mut wake = DVector::zeros(rows * nc);
        for (j, w) in self.blocks.shed.iter().enumerate() {
            wake[j] = w.iter().map(|(k, f)| x.gamma[*k] * f).sum();
        }
        if rows > 1 {
            wake.rows_mut(nc, (rows - 1) * nc).copy_from(&x.wake.rows(0, (rows - 1) * nc));
        }
        wake
    }
}

/// The matrix of the new unknowns `(Γ', q̈')`:
/// `[A, β Δt² G_q + γ Δt G_q̇; −P (L_Γ + 3/(2Δt) L_Γ̇), M + γ Δt C + β Δt² K − P (β Δt² H_q + γ Δt H_q̇)]`.
fn step_matrix(b: &Blocks, s: Sizes, (nb, ng): (f64, f64), dt: f64) -> DMatrix<f64> {
    let (bq, bqd) = (nb * dt * dt, ng * dt);
    let mut j = DMatrix::zeros(s.n + s.q, s.n + s.q);
    j.view_mut((0, 0), (s.n, s.n)).copy_from(&b.aic);
    j.view_mut((0, s.n), (s.n, s.q)).copy_from(&(&b.g_q * bq + &b.g_qd * bqd));
    j.view_mut((s.n, 0), (s.q, s.n)).copy_from(&(-(&b.p * (&b.l_gamma + &b.l_rate * (1.5 / dt)))));
    let beam = &b.m + &b.c * bqd + &b.k * bq - &b.p * (&b.h_q * bq + &b.h_qd * bqd);
    j.view_mut((s.n, s.n), (s.q, s.q)).copy_from(&beam);
    j
}

/// K, C, M and the numbering of their unknowns.
type TangentMatrices = (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DofMap);

/// The beam's tangent stiffness, damping (gyroscopic) and mass matrices at `state` (at
/// rest) with the dead loads `loads` and the model's weight: `K = ∂r/∂q`, `C = ∂r/∂q̇`,
/// `M = ∂r/∂q̈` of the residual the Newmark step solves.
fn tangent_matrices(
    model: &AeroelasticModel,
    state: &BeamState,
    loads: &[NodalLoad],
) -> Result<TangentMatrices, LinearError> {
    let beam = &model.beam;
    let mut assembler = Assembler::new(beam)?;
    let mut at_rest = state.clone();
    at_rest.qd.iter_mut().for_each(|v| *v = 0.0);
    at_rest.qdd.iter_mut().for_each(|v| *v = 0.0);
    let inputs = AssemblyInputs {
        loads,
        gravity_factor: 1.0,
        prescribed_body: BodyKinematics::at_rest(),
        inertia: true,
    };
    let mut matrix = |seeds| -> Result<DMatrix<f64>, LinearError> {
        assembler.assemble(beam, &at_rest, &inputs, Some(seeds))?;
        Ok(assembler.dense_jacobian())
    };
    let (k, c, m) = (matrix(Seeds::STIFFNESS)?, matrix(Seeds::GYROSCOPIC)?, matrix(Seeds::MASS)?);
    Ok((k, c, m, assembler.dofs.clone()))
}
