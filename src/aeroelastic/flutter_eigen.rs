//! The eigenvalue method of the flutter analysis (`flutter.method: eigenvalues`): at each
//! speed, the roots of the coupled step linearised about the static equilibrium
//! ([`crate::linear`]).
//!
//! The linear model is that of the identification's marching at the same speed (time step
//! `Δt = c / (M U)`, the same rows of prescribed wake, its geometry frozen at the
//! equilibrium), stepped by the trapezoidal rule (Newmark γ = ½, β = ¼), which adds no
//! algorithmic damping, so the damping ratios need no correction. The beam's unknowns are
//! spanned by the lowest `basis_modes` structural modes about the equilibrium (symmetric
//! ones for the full-span model), the Galerkin reduction of [`Characteristic::projected`].
//!
//! Roots are followed along the sweep: track i starts at the lowest speed from structural
//! mode i (`s = i ω_i`), and at every later speed from its root at the previous one (its
//! continuous root, circulations and beam shape); a track that does not converge, or lands
//! on a root another track already holds, starts again from its structural mode, and is
//! dropped at that speed when that fails too.

use nalgebra::{Complex, DVector};

use super::AeroelasticError;
use super::dynamics::{AeroelasticSimulation, DynamicCouplingSettings};
use super::flutter::{
    FlutterProblem, FlutterRoot, FlutterSettings, SpeedMarching, numbered_by_frequency, symmetric_modes,
};
use crate::beam::{BeamState, NewmarkSettings};
use crate::linear::coupled::{LinearAeroelastic, WakeGeometry};
use crate::linear::eigen::{Characteristic, Root, basis_from_shapes};

type C = Complex<f64>;

/// Newton's tolerance on `|δz| / |z|` (the practical floor, see `Characteristic::root_near`).
const TOLERANCE: f64 = 1e-8;
/// Newton iterations per start.
const MAX_ITERATIONS: usize = 30;
/// Two roots closer than this relative distance in z are the same root.
const SAME_ROOT: f64 = 1e-6;

/// A root carried to the next speed.
#[derive(Debug, Clone)]
pub struct TrackedRoot {
    /// Continuous-time root (1/s), upper half plane.
    s: C,
    /// Its bound circulations.
    gamma: DVector<C>,
    /// Its beam shape in the model's dofs.
    q: DVector<C>,
}

/// The roots of one speed: those for the table (by frequency) and the tracks.
pub(super) struct LinearRoots {
    pub(super) roots: Vec<FlutterRoot>,
    pub(super) tracks: Vec<Option<TrackedRoot>>,
    /// The beam shape of the least damped oscillatory root (see `CriticalMode::shape`) and
    /// its frequency (Hz).
    pub(super) critical: Option<(Vec<C>, f64)>,
}

/// The linear model of one speed, ready for its roots.
pub struct LinearModel {
    /// The characteristic equation in the modal basis.
    ch: Characteristic,
    /// The basis modes' angular frequencies (rad/s), the structural starts.
    omegas: Vec<f64>,
    /// First unknown of each beam node (`None` when clamped).
    nodes: Vec<Option<usize>>,
}

impl LinearModel {
    /// The coupled step of `marching` linearised about `equilibrium`, its beam in the
    /// lowest `basis_modes` (symmetric) structural modes.
    pub(super) fn at(
        problem: &FlutterProblem<'_>,
        marching: &SpeedMarching,
        equilibrium: &BeamState,
    ) -> Result<Self, AeroelasticError> {
        let model = problem.model;
        let sim = AeroelasticSimulation::new(
            model,
            equilibrium,
            marching.flight,
            marching.uvlm,
            trapezoidal(problem.dynamic),
            marching.grid.dt_s,
            marching.grid.wake_rows,
        )?;
        let lin = LinearAeroelastic::about(&sim, WakeGeometry::Frozen)?;
        let modes = symmetric_modes(model, equilibrium, problem.settings.basis_modes)?;
        let shapes: Vec<Vec<f64>> = modes.iter().map(|(_, shape)| shape.clone()).collect();
        let ch = Characteristic::projected(&lin, basis_from_shapes(&lin, &shapes));
        Ok(Self { ch, omegas: modes.iter().map(|m| m.0).collect(), nodes: lin.dofs.node.clone() })
    }

    /// The roots, each track continued from `previous` (empty at the first speed).
    pub(super) fn roots(&self, settings: &FlutterSettings, previous: &[Option<TrackedRoot>]) -> LinearRoots {
        let ch = &self.ch;
        let mut found: Vec<Root> = vec![];
        let mut tracks = vec![];
        for (i, omega) in self.omegas.iter().take(settings.excited_modes).enumerate() {
            let continued = previous.get(i).and_then(Option::as_ref).map(|t| (t.s, ch.start(&t.gamma, &t.q)));
            let structural = (C::new(0.0, *omega), unit_start(ch, i));
            let root = continued
                .into_iter()
                .chain(std::iter::once(structural))
                .filter_map(|(s0, start)| ch.root_near(s0, &start, TOLERANCE, MAX_ITERATIONS).ok())
                .map(upper_half)
                .find(|r| {
                    r.z.is_finite() && !found.iter().any(|f| (f.z - r.z).norm() <= SAME_ROOT * r.z.norm())
                });
            tracks.push(root.as_ref().map(|r| TrackedRoot {
                s: r.s,
                gamma: ch.circulations(r),
                q: ch.beam_shape(r),
            }));
            found.extend(root);
        }
        let critical = found
            .iter()
            .filter(|r| r.freq_hz >= settings.min_frequency_hz)
            .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio));
        let critical = critical.map(|r| (node_shape(&self.nodes, &ch.beam_shape(r)), r.freq_hz));
        let roots = table_roots(&found, settings.min_frequency_hz, settings.modes);
        LinearRoots { roots, tracks, critical }
    }
}

/// A beam shape in the dofs of `nodes` (first unknown per node) as six values per node
/// (clamped nodes zero), scaled to 1 at its largest translation.
fn node_shape(nodes: &[Option<usize>], q: &DVector<C>) -> Vec<C> {
    let mut shape = vec![C::ZERO; 6 * nodes.len()];
    for (node, first) in nodes.iter().enumerate() {
        if let Some(g) = first {
            shape[6 * node..6 * node + 6].copy_from_slice(&q.as_slice()[*g..*g + 6]);
        }
    }
    let peak = shape
        .chunks(6)
        .flat_map(|c| &c[..3])
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap_or(C::ONE);
    if peak.norm() > 0.0 {
        shape.iter_mut().for_each(|v| *v /= peak);
    }
    shape
}

/// The dynamic coupling with the trapezoidal rule (no algorithmic damping).
fn trapezoidal(dynamic: &DynamicCouplingSettings) -> DynamicCouplingSettings {
    DynamicCouplingSettings {
        newmark: NewmarkSettings { damping: 0.0, ..dynamic.newmark.clone() },
        ..dynamic.clone()
    }
}

/// The start vector of basis mode `i`: no circulation, `η̈ = e_i`.
fn unit_start(ch: &Characteristic, i: usize) -> DVector<C> {
    let mut v = DVector::zeros(ch.dimension());
    v[ch.dimension() - ch.basis_size() + i] = C::ONE;
    v
}

/// The member of a conjugate pair in the upper half plane (the step is real).
fn upper_half(mut root: Root) -> Root {
    if root.s.im < 0.0 {
        root.s = root.s.conj();
        root.z = root.z.conj();
        root.vector = root.vector.map(|c| c.conj());
    }
    root
}

/// The roots as table rows, by increasing frequency (at most `modes`): roots below
/// `min_frequency_hz` are real (imag 0).
fn table_roots(found: &[Root], min_frequency_hz: f64, modes: usize) -> Vec<FlutterRoot> {
    let mut rows: Vec<FlutterRoot> = found
        .iter()
        .map(|r| FlutterRoot::new(r.s.re, r.s.im.abs(), r.freq_hz, 1.0, min_frequency_hz))
        .collect();
    numbered_by_frequency(&mut rows);
    rows.truncate(modes);
    rows
}
