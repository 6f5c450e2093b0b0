//! Global assembly of the residual of eq. (1) and of its Jacobian, with a fixed sparsity
//! pattern and a reusable sparse LU (faer).
//!
//! The Jacobian is the combination `cq ∂r/∂q + cq̇ ∂r/∂q̇ + cq̈ ∂r/∂q̈ + cχ ∂r/∂χ + cχ̇ ∂r/∂χ̇`
//! chosen by [`Seeds`]: the tangent stiffness (statics), the Newmark iteration matrix, or the
//! mass and gyroscopic matrices alone. Each element is evaluated once with dual numbers
//! whose derivative parts carry those coefficients, so every Jacobian is exact.

use faer::sparse::Pair;
use nalgebra::{Matrix3, SVector, Vector3};
use num_dual::{Derivative, DualSVec64};

use super::BeamError;
use super::element::{
    BodyKinematics, ElementGeometry, NodeKinematics, Residual, element_residual, lumped_mass_residual,
};
use super::loads::{LoadFrame, NodalLoad};
use super::model::{BeamModel, BodyDofs};
use super::state::{BeamState, translation_direction};
use crate::math::rotation::{crv_to_rotation, tangent};
use crate::math::sparse_lu::SparseLu;

/// Local unknowns of one element: 3 nodes × 6, plus up to 6 rigid-body coordinates.
pub const LOCAL_DOFS: usize = 24;
/// The dual number type of the element Jacobians.
pub type Dual = DualSVec64<LOCAL_DOFS>;

/// Coefficients of the Jacobian combination (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seeds {
    /// On ∂/∂q.
    pub q: f64,
    /// On ∂/∂q̇.
    pub qd: f64,
    /// On ∂/∂q̈.
    pub qdd: f64,
    /// On ∂/∂χ.
    pub chi: f64,
    /// On ∂/∂χ̇.
    pub chi_dot: f64,
}

impl Seeds {
    /// Tangent stiffness K = ∂r/∂q.
    pub const STIFFNESS: Self = Self { q: 1.0, qd: 0.0, qdd: 0.0, chi: 0.0, chi_dot: 0.0 };
    /// Gyroscopic (damping) matrix C = [∂r/∂q̇, ∂r/∂χ].
    pub const GYROSCOPIC: Self = Self { q: 0.0, qd: 1.0, qdd: 0.0, chi: 1.0, chi_dot: 0.0 };
    /// Mass matrix M = [∂r/∂q̈, ∂r/∂χ̇].
    pub const MASS: Self = Self { q: 0.0, qd: 0.0, qdd: 1.0, chi: 0.0, chi_dot: 1.0 };

    /// Newmark iteration matrix for increments of q and χ at step `dt` (s):
    /// q̇ moves by γ/(β dt), q̈ by 1/(β dt²), χ̇ by 1/(γ dt).
    pub fn newmark(beta: f64, gamma: f64, dt: f64) -> Self {
        Self {
            q: 1.0,
            qd: gamma / (beta * dt),
            qdd: 1.0 / (beta * dt * dt),
            chi: 1.0,
            chi_dot: 1.0 / (gamma * dt),
        }
    }
}

/// Numbering of the unknowns: 6 per free node, then the body coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct DofMap {
    /// First unknown of each node, `None` when the node is clamped.
    pub node: Vec<Option<usize>>,
    /// Number of nodal unknowns.
    pub structural: usize,
    /// Number of body-frame unknowns.
    pub body: usize,
}

impl DofMap {
    /// Number the unknowns of `model`.
    pub fn new(model: &BeamModel) -> Self {
        let mut next = 0;
        let node = (0..model.node_count())
            .map(|i| {
                if model.clamped.contains(&i) {
                    None
                } else {
                    next += 6;
                    Some(next - 6)
                }
            })
            .collect();
        Self { node, structural: next, body: model.body.count() }
    }

    /// Total number of unknowns.
    pub fn total(&self) -> usize {
        self.structural + self.body
    }
}

/// What the assembly needs besides the state: loads, gravity and the motion of A when it is
/// prescribed.
#[derive(Debug, Clone)]
pub struct AssemblyInputs<'a> {
    /// External nodal loads, already scaled.
    pub loads: &'a [NodalLoad],
    /// Factor on gravity (load stepping), 1 for full weight.
    pub gravity_factor: f64,
    /// Motion of A when its degrees of freedom are [`BodyDofs::Fixed`] (at rest otherwise).
    pub prescribed_body: BodyKinematics<f64>,
    /// Include inertial terms (false for statics).
    pub inertia: bool,
}

/// Assembled residual and Jacobian of a model, with the sparse LU reused across calls.
pub struct Assembler {
    /// Unknown numbering.
    pub dofs: DofMap,
    geometry: Vec<ElementGeometry>,
    /// Residual, one entry per unknown.
    pub residual: Vec<f64>,
    values: Vec<f64>,
    lu: SparseLu,
    solution: Vec<f64>,
}

/// The value of `x` with the derivative `coef` in local slot `slot`.
#[inline]
fn seeded(x: f64, slot: usize, coef: f64) -> Dual {
    if coef == 0.0 {
        return Dual::from_re(x);
    }
    let mut eps = SVector::<f64, LOCAL_DOFS>::zeros();
    eps[slot] = coef;
    Dual::new(x, Derivative::some(eps))
}

#[inline]
fn derivative(x: &Dual) -> SVector<f64, LOCAL_DOFS> {
    x.eps.0.unwrap_or_else(SVector::zeros)
}

impl Assembler {
    /// Prepare the assembly of `model` (validates it).
    pub fn new(model: &BeamModel) -> Result<Self, BeamError> {
        model.validate()?;
        if model.body.count() > LOCAL_DOFS - 18 {
            return Err(BeamError::InvalidModel("at most 6 body-frame coordinates".into()));
        }
        let dofs = DofMap::new(model);
        let geometry = (0..model.elements.len()).map(|e| ElementGeometry::new(model, e)).collect();
        let pattern = Self::pattern(model, &dofs);
        let n = dofs.total();
        let lu = SparseLu::new(n, &pattern).map_err(|e| BeamError::Numerical(e.to_string()))?;
        Ok(Self { residual: vec![0.0; n], values: vec![0.0; pattern.len()], dofs, geometry, lu, solution: vec![0.0; n] })
    }

    /// Local unknown slots of a group of nodes: `(local slot, global unknown)`.
    fn local_slots(dofs: &DofMap, nodes: &[usize]) -> Vec<(usize, usize)> {
        let mut slots = Vec::with_capacity(6 * nodes.len() + dofs.body);
        for (i, &n) in nodes.iter().enumerate() {
            if let Some(g) = dofs.node[n] {
                slots.extend((0..6).map(|c| (6 * i + c, g + c)));
            }
        }
        slots.extend((0..dofs.body).map(|k| (18 + k, dofs.structural + k)));
        slots
    }

    /// Rows of a group of nodes: nodal rows, then body rows.
    fn groups(model: &BeamModel) -> Vec<Vec<usize>> {
        let mut g: Vec<Vec<usize>> = model.elements.iter().map(|e| e.nodes.to_vec()).collect();
        g.extend(model.lumped_masses.iter().map(|m| vec![m.node]));
        g
    }

    fn pattern(model: &BeamModel, dofs: &DofMap) -> Vec<Pair<usize, usize>> {
        let mut out = Vec::new();
        let mut push_group = |nodes: &[usize]| {
            let slots = Self::local_slots(dofs, nodes);
            for &(_, row) in &slots {
                for &(_, col) in &slots {
                    out.push(Pair { row, col });
                }
            }
        };
        for nodes in Self::groups(model) {
            push_group(&nodes);
        }
        for load in &model_loads_pattern(model) {
            push_group(&[*load]);
        }
        out
    }

    /// Number of unknowns.
    pub fn size(&self) -> usize {
        self.dofs.total()
    }

    /// Evaluate the residual and, with `seeds`, the Jacobian combination.
    pub fn assemble(
        &mut self,
        model: &BeamModel,
        state: &BeamState,
        inputs: &AssemblyInputs<'_>,
        seeds: Option<Seeds>,
    ) -> Result<(), BeamError> {
        self.residual.iter_mut().for_each(|r| *r = 0.0);
        self.values.iter_mut().for_each(|v| *v = 0.0);
        let seeds = seeds.unwrap_or(Seeds { q: 0.0, qd: 0.0, qdd: 0.0, chi: 0.0, chi_dot: 0.0 });
        let c_ag = state.body.c_ga().transpose();
        let gravity_a = c_ag * model.gravity * inputs.gravity_factor;
        let body_rows = body_row_directions(&model.body, &c_ag);
        let mut cursor = 0;

        for (e, element) in model.elements.iter().enumerate() {
            let nodes = element.nodes;
            let (kin, body) = self.local_kinematics(model, state, &nodes, &seeds, &c_ag, inputs);
            let kin3 = [kin[0], kin[1], kin[2]];
            let res = element_residual(
                &self.geometry[e],
                &model.sections[element.section],
                &kin3,
                &body,
                &gravity_a,
                inputs.inertia,
            );
            cursor = self.scatter(&nodes, &res, &body_rows, cursor);
        }
        for m in &model.lumped_masses {
            let (kin, body) = self.local_kinematics(model, state, &[m.node], &seeds, &c_ag, inputs);
            let res = if inputs.inertia {
                lumped_mass_residual(m.mass, &m.offset, &m.inertia, &kin[0], &body, &gravity_a)
            } else {
                // Weight only: the inertial terms vanish at rest.
                let rest = BodyKinematics::at_rest();
                let k0 = NodeKinematics {
                    vel: Vector3::zeros(),
                    crv_rate: Vector3::zeros(),
                    acc: Vector3::zeros(),
                    crv_acc: Vector3::zeros(),
                    ..kin[0]
                };
                lumped_mass_residual(m.mass, &m.offset, &m.inertia, &k0, &rest, &gravity_a)
            };
            cursor = self.scatter(&[m.node], &res, &body_rows, cursor);
        }
        for node in model_loads_pattern(model) {
            let (kin, _) = self.local_kinematics(model, state, &[node], &seeds, &c_ag, inputs);
            let res = nodal_loads_residual(node, &kin[0], inputs.loads, &c_ag);
            cursor = self.scatter(&[node], &res, &body_rows, cursor);
        }
        debug_assert_eq!(cursor, self.values.len());
        if self.residual.iter().any(|r| !r.is_finite()) {
            return Err(BeamError::Numerical("the residual is not finite".into()));
        }
        Ok(())
    }

    /// Dual kinematics of the nodes of a group and of the body frame.
    fn local_kinematics(
        &self,
        model: &BeamModel,
        state: &BeamState,
        nodes: &[usize],
        seeds: &Seeds,
        c_ag: &Matrix3<f64>,
        inputs: &AssemblyInputs<'_>,
    ) -> (Vec<NodeKinematics<Dual>>, BodyKinematics<Dual>) {
        let kin = nodes
            .iter()
            .enumerate()
            .map(|(i, &n)| {
                let free = self.dofs.node[n].is_some();
                let v = |arr: &[f64], c: usize, coef: f64| {
                    seeded(arr[6 * n + c], 6 * i + c, if free { coef } else { 0.0 })
                };
                let vec3 = |arr: &[f64], off: usize, coef: f64| {
                    Vector3::new(v(arr, off, coef), v(arr, off + 1, coef), v(arr, off + 2, coef))
                };
                NodeKinematics {
                    pos: vec3(&state.q, 0, seeds.q),
                    crv: vec3(&state.q, 3, seeds.q),
                    vel: vec3(&state.qd, 0, seeds.qd),
                    crv_rate: vec3(&state.qd, 3, seeds.qd),
                    acc: vec3(&state.qdd, 0, seeds.qdd),
                    crv_acc: vec3(&state.qdd, 3, seeds.qdd),
                }
            })
            .collect();
        let body = body_kinematics(model, state, seeds, c_ag, inputs);
        (kin, body)
    }

    /// Add a group's residual and Jacobian entries (in pattern order).
    fn scatter<const N: usize>(
        &mut self,
        nodes: &[usize],
        res: &Residual<Dual, N>,
        body_rows: &[(bool, Vector3<f64>)],
        mut cursor: usize,
    ) -> usize {
        let slots = Self::local_slots(&self.dofs, nodes);
        let body_res: Vec<Dual> = body_rows
            .iter()
            .map(|(is_force, dir)| {
                let v = if *is_force { &res.body_force } else { &res.body_moment };
                v.x * dir.x + v.y * dir.y + v.z * dir.z
            })
            .collect();
        for &(row_slot, row) in &slots {
            let r = if row_slot < 18 {
                let (i, c) = (row_slot / 6, row_slot % 6);
                res.nodal[i][c / 3][c % 3]
            } else {
                body_res[row_slot - 18]
            };
            self.residual[row] += r.re;
            let d = derivative(&r);
            for &(col_slot, _) in &slots {
                self.values[cursor] += d[col_slot];
                cursor += 1;
            }
        }
        cursor
    }

    /// Solve `J x = −r` with the last assembled Jacobian; returns x.
    pub fn solve(&mut self) -> Result<Vec<f64>, BeamError> {
        self.lu.factor(&self.values).map_err(|e| BeamError::Numerical(format!("Jacobian: {e}")))?;
        for (x, r) in self.solution.iter_mut().zip(&self.residual) {
            *x = -r;
        }
        self.lu.solve_in_place(&mut self.solution).map_err(|e| BeamError::Numerical(e.to_string()))?;
        if self.solution.iter().any(|v| !v.is_finite()) {
            return Err(BeamError::Numerical("the linear solve produced non-finite values".into()));
        }
        Ok(self.solution.clone())
    }

    /// The last assembled Jacobian as a dense matrix (for modal analysis and tests).
    pub fn dense_jacobian(&self) -> nalgebra::DMatrix<f64> {
        let n = self.size();
        let mut m = nalgebra::DMatrix::zeros(n, n);
        let mat = self.lu.matrix(&self.values).expect("pattern built by this assembler");
        for j in 0..n {
            let col = mat.as_ref().col_range(j);
            let rows = mat.as_ref().row_idx();
            let vals = mat.as_ref().val();
            for k in col {
                m[(rows[k], j)] += vals[k];
            }
        }
        m
    }
}

/// Nodes that may carry nodal loads: every node with a load slot is given one pattern group.
/// (All nodes, so that the pattern does not depend on which loads are active.)
fn model_loads_pattern(model: &BeamModel) -> Vec<usize> {
    (0..model.node_count()).collect()
}

/// For each body coordinate: is it a force (translation) row, and its direction in A.
fn body_row_directions(dofs: &BodyDofs, c_ag: &Matrix3<f64>) -> Vec<(bool, Vector3<f64>)> {
    match dofs {
        BodyDofs::Fixed => vec![],
        BodyDofs::Free { translations, rotations } => translations
            .iter()
            .map(|t| (true, translation_direction(t, c_ag)))
            .chain(rotations.iter().map(|a| (false, *a)))
            .collect(),
    }
}

/// Dual body kinematics from the body coordinates (or the prescribed motion).
fn body_kinematics(
    model: &BeamModel,
    state: &BeamState,
    seeds: &Seeds,
    c_ag: &Matrix3<f64>,
    inputs: &AssemblyInputs<'_>,
) -> BodyKinematics<Dual> {
    let lift = |v: &Vector3<f64>| v.map(Dual::from_re);
    match &model.body {
        BodyDofs::Fixed => BodyKinematics {
            omega: lift(&inputs.prescribed_body.omega),
            omega_dot: lift(&inputs.prescribed_body.omega_dot),
            origin_acc: lift(&inputs.prescribed_body.origin_acc),
        },
        BodyDofs::Free { translations, rotations } => {
            let nt = translations.len();
            let chi: Vec<Dual> =
                state.body.chi.iter().enumerate().map(|(k, &x)| seeded(x, 18 + k, seeds.chi)).collect();
            let chi_dot: Vec<Dual> = state
                .body
                .chi_dot
                .iter()
                .enumerate()
                .map(|(k, &x)| seeded(x, 18 + k, seeds.chi_dot))
                .collect();
            let mut omega = Vector3::<Dual>::zeros();
            let mut omega_dot = Vector3::<Dual>::zeros();
            for (k, a) in rotations.iter().enumerate() {
                omega += lift(a) * chi[nt + k];
                omega_dot += lift(a) * chi_dot[nt + k];
            }
            let mut origin_acc = Vector3::<Dual>::zeros();
            for (k, t) in translations.iter().enumerate() {
                let dir = lift(&translation_direction(t, c_ag));
                origin_acc += dir * chi_dot[k];
                if matches!(t, super::model::TranslationAxis::Body(_)) {
                    // v̇_A + ω × v_A for a body-fixed axis; a global axis is inertial already.
                    origin_acc += omega.cross(&(dir * chi[k]));
                }
            }
            BodyKinematics { omega, omega_dot, origin_acc }
        }
    }
}

/// Residual of the external loads applied at `node` (minus the applied forces).
fn nodal_loads_residual(
    node: usize,
    kin: &NodeKinematics<Dual>,
    loads: &[NodalLoad],
    c_ag: &Matrix3<f64>,
) -> Residual<Dual, 1> {
    let mut force = Vector3::<Dual>::zeros();
    let mut moment_a = Vector3::<Dual>::zeros();
    let mut moment_b = Vector3::<Dual>::zeros();
    let lift = |v: &Vector3<f64>| v.map(Dual::from_re);
    let mut any = false;
    for l in loads.iter().filter(|l| l.node == node) {
        any = true;
        match l.frame {
            LoadFrame::Body => {
                force += lift(&l.force);
                moment_a += lift(&l.moment);
            }
            LoadFrame::Global => {
                force += lift(&(c_ag * l.force));
                moment_a += lift(&(c_ag * l.moment));
            }
            LoadFrame::Follower => {
                let c = crv_to_rotation(&kin.crv);
                force += c * lift(&l.force);
                moment_b += lift(&l.moment);
            }
        }
    }
    if !any {
        return Residual {
            nodal: [[Vector3::zeros(), Vector3::zeros()]],
            body_force: Vector3::zeros(),
            body_moment: Vector3::zeros(),
        };
    }
    let c = crv_to_rotation(&kin.crv);
    let tm = tangent(&kin.crv);
    // δW = δR·F + δθ_B·(Cᵀ M_A + M_B), δθ_B = T δψ.
    let moment_total_b = c.tr_mul(&moment_a) + moment_b;
    let moment_total_a = c * moment_total_b;
    Residual {
        nodal: [[-force, -(tm.tr_mul(&moment_total_b))]],
        body_force: -force,
        body_moment: -(kin.pos.cross(&force) + moment_total_a),
    }
}
