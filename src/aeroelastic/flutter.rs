//! Flutter and divergence of the wing about its deformed static equilibrium (the paper's
//! Sec. III.A: σ = 1 at 4° pitch flutters at 21.4 m/s, 3.27 Hz), by time-domain
//! identification.
//!
//! For each speed U of the sweep:
//! 1. the static aeroelastic equilibrium at the fixed pitch (steady UVLM with a frozen wake
//!    as long as the unsteady one, so that the time marching starts in equilibrium); when it
//!    does not converge, the speed is a divergence candidate;
//! 2. a small free response: the structural modes about that equilibrium (symmetrised for a
//!    full-span wing) set the initial velocities, and the coupled beam–UVLM system marches
//!    with the prescribed wake, time step `Δt = c / (M U)` (one chordwise panel per step);
//! 3. the roots `s = σ + iω` of the response of several outputs (tip and mid-semi-span heave
//!    and twist, tip in-plane displacement) by the multi-output matrix pencil
//!    ([`super::identification`]); frequency `ω / 2π`, damping ratio `ζ = −σ / |s|`.
//!
//! The flutter speed is where the damping ratio of the critical root (the least damped of
//! the significant oscillatory roots) first crosses zero: bracketed by the sweep (a speed is
//! unstable when ζ < −`neutral_damping_ratio`, so that a neutral root within the
//! identification scatter does not count), refined by bisection, and interpolated linearly
//! in ζ at its sign change. A real root with σ > 0, or a static equilibrium that cannot be
//! found, marks divergence.
//!
//! Verified against Patil's linear flutter (0°, no gravity: 32.2 m/s, 3.60 Hz) and the
//! paper's σ = 1 case at 4° (21.4 m/s, 3.27 Hz) in `tests/aeroelastic_flutter.rs`; the
//! unsteady moment about the elastic axis that sets the torsion damping is checked there
//! against Theodorsen (see README → Numerics → Flutter for the trailing-edge bug of issue 5).
//!
//! The symmetric model of the paper's cantilever semi-wing is [`symmetric_flutter_model`]:
//! the full-span wing with its mid-span node clamped and its body frame held, which has
//! a symmetry plane by construction (the paper notes the hinge does not change the flutter
//! speed).

use rayon::prelude::*;

use super::AeroelasticError;
use super::control_input::NoInput;
use super::dynamics::{AeroelasticSimulation, DynamicCouplingSettings, StepStatus};
pub use super::flutter_settings::{FlutterMethod, FlutterSettings, MAX_SPEEDS};
use super::identification::{IdentifiedRoot, PencilSettings, matrix_pencil};
use super::model::AeroelasticModel;
use super::statics::{FlightCondition, StaticCouplingSettings, solve_static_aeroelastic};
use crate::beam::{BeamState, BodyDofs, SolveStatus, solve_modal};
use crate::uvlm::{TimeGrid, UvlmSettings};
use crate::wing::{Support, WingDefinition};

/// One root of the coupled system at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlutterRoot {
    /// Index at this speed, by increasing frequency (–).
    pub mode: usize,
    /// Frequency ω / 2π (Hz); 0 for a real root.
    pub freq_hz: f64,
    /// Damping ratio ζ = −σ / |s| (–); < 0 grows.
    pub damping_ratio: f64,
    /// Real part σ of the root (1/s).
    pub real: f64,
    /// Imaginary part ω ≥ 0 (rad/s).
    pub imag: f64,
    /// Relative amplitude in the response, the largest root 1 (–); 1 for every root of the
    /// eigenvalue method.
    pub amplitude: f64,
}

/// How the analysis of one speed ended.
#[derive(Debug, Clone, PartialEq)]
pub enum PointStatus {
    /// The roots were identified from the full response.
    Identified,
    /// The response ran away (or its time marching failed) before the end; the roots are
    /// those of the part computed, when long enough. The reason.
    Truncated(String),
    /// No static equilibrium was found (a divergence candidate); no roots. The reason.
    NoEquilibrium(String),
    /// The identification failed; no roots. The reason.
    NotIdentified(String),
}

/// The roots at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedPoint {
    /// Air speed U (m/s).
    pub speed_mps: f64,
    /// How the analysis ended.
    pub status: PointStatus,
    /// Significant roots, by increasing frequency (at most `modes`).
    pub roots: Vec<FlutterRoot>,
    /// Vertical displacement of the starboard tip at equilibrium, in A (m).
    pub tip_deflection_m: f64,
    /// Lift at equilibrium (N).
    pub lift_n: f64,
    /// Whether the point was added by the bisection (not a sweep speed).
    pub refinement: bool,
    /// The eigenvalue method's critical root with its shape (`None` for the identification
    /// or without an oscillatory root).
    pub critical_mode: Option<CriticalMode>,
}

/// The shape of a critical root about its equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalMode {
    /// The static equilibrium.
    pub equilibrium: BeamState,
    /// Six complex values per node (`δR` in A, then `δψ`; clamped nodes zero), scaled to 1
    /// at its largest translation (m per unit, rad per unit).
    pub shape: Vec<nalgebra::Complex<f64>>,
    /// The root's frequency (Hz).
    pub freq_hz: f64,
}

impl CriticalMode {
    /// The beam at phase `phase` (rad) of the oscillation with largest translation
    /// `amplitude_m`: `q = q_0 + a Re(shape e^{iφ})` (the rotations added to first order).
    pub fn at_phase(&self, phase: f64, amplitude_m: f64) -> BeamState {
        let mut state = self.equilibrium.clone();
        let turn = nalgebra::Complex::from_polar(1.0, phase);
        for (q, v) in state.q.iter_mut().zip(&self.shape) {
            *q += amplitude_m * (v * turn).re;
        }
        state
    }
}

impl SpeedPoint {
    /// The critical root: the least damped oscillatory root (`None` without roots).
    pub fn critical(&self) -> Option<&FlutterRoot> {
        self.roots.iter().filter(|r| r.imag > 0.0).min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
    }

    /// A growing real root (σ > 0).
    pub fn growing_real_root(&self) -> Option<&FlutterRoot> {
        self.roots.iter().find(|r| r.imag == 0.0 && r.real > 0.0)
    }

    /// Whether the critical root's damping ratio is below `−neutral` (`None` without roots).
    pub fn unstable(&self, neutral: f64) -> Option<bool> {
        self.critical().map(|r| r.damping_ratio < -neutral)
    }
}

/// How the whole analysis ended.
#[derive(Debug, Clone, PartialEq)]
pub enum FlutterStatus {
    /// A flutter crossing was found (and refined, if asked).
    Flutter,
    /// All speeds were analysed and no root crossed zero damping.
    NoFlutterInRange,
    /// Some speeds could not be analysed, and no crossing was found among the others.
    Incomplete(String),
}

/// Result of [`flutter_analysis`].
#[derive(Debug, Clone, PartialEq)]
pub struct FlutterSolution {
    /// How it ended.
    pub status: FlutterStatus,
    /// The speeds analysed (sweep and bisection), by increasing speed.
    pub points: Vec<SpeedPoint>,
    /// Flutter speed (m/s): the zero crossing of the critical damping ratio.
    pub flutter_speed_mps: Option<f64>,
    /// Flutter frequency (Hz) at the crossing.
    pub flutter_freq_hz: Option<f64>,
    /// Lowest speed with a growing real root or without static equilibrium (m/s).
    pub divergence_speed_mps: Option<f64>,
}

/// The symmetric model of a cantilever semi-wing with a wall: the full span of `wing`
/// (hinged support, `elements` over the full span), mid-span node clamped and the body
/// frame held, so that the lattice is symmetric and has no root tip vortex.
pub fn symmetric_flutter_model(
    wing: &WingDefinition,
    gravity: bool,
    chordwise_panels: usize,
) -> Result<AeroelasticModel, AeroelasticError> {
    let full = WingDefinition { support: Support::Hinge, ..wing.clone() };
    let mut model = AeroelasticModel::new(&full, gravity, None, chordwise_panels, &[])?;
    model.beam.body = BodyDofs::Fixed;
    Ok(model)
}

/// What the next speed of a sweep starts from.
#[derive(Debug, Clone)]
pub struct SpeedState {
    /// The static equilibrium (the next speed's static guess).
    pub beam: BeamState,
    /// The eigenvalue method's roots, one per structural start (`None` where lost), which
    /// the next speed continues.
    pub tracks: Vec<Option<super::flutter_eigen::TrackedRoot>>,
}

/// Everything [`analyse_speed`] needs besides the speed.
#[derive(Debug, Clone, Copy)]
pub struct FlutterProblem<'a> {
    /// The coupled model (see [`symmetric_flutter_model`]).
    pub model: &'a AeroelasticModel,
    /// Air density ρ (kg/m³).
    pub density_kg_m3: f64,
    /// Fixed pitch attitude (rad).
    pub pitch_rad: f64,
    /// UVLM settings (the density and wake lengths are set here).
    pub uvlm: &'a UvlmSettings,
    /// Static coupling settings.
    pub statics: &'a StaticCouplingSettings,
    /// Dynamic coupling settings (Newmark damping and FSI tolerance overridden).
    pub dynamic: &'a DynamicCouplingSettings,
    /// The flutter settings.
    pub settings: &'a FlutterSettings,
}

/// Analyse one speed from `initial` (the previous speed's equilibrium and roots); returns
/// the point and what the next speed starts from (`None` without an equilibrium).
pub fn analyse_speed(
    problem: &FlutterProblem<'_>,
    speed_mps: f64,
    initial: Option<&SpeedState>,
) -> Result<(SpeedPoint, Option<SpeedState>), AeroelasticError> {
    let prepared = prepare_speed(problem, speed_mps, initial.map(|s| &s.beam))?;
    finish_speed(problem, prepared, initial.map(|s| s.tracks.as_slice()).unwrap_or(&[]))
}

/// The part of a speed's analysis that does not need the previous speed's roots: the static
/// equilibrium from the guess `guess`, and for the eigenvalue method the linear model.
struct PreparedSpeed {
    point: SpeedPoint,
    marching: SpeedMarching,
    equilibrium: Option<BeamState>,
    linear: Option<super::flutter_eigen::LinearModel>,
}

/// The static equilibrium at `speed_mps` (and the linear model about it for the eigenvalue
/// method); a speed without equilibrium is marked `NoEquilibrium`.
fn prepare_speed(
    problem: &FlutterProblem<'_>,
    speed_mps: f64,
    guess: Option<&BeamState>,
) -> Result<PreparedSpeed, AeroelasticError> {
    let marching = SpeedMarching::of(problem, speed_mps);
    let mut point = SpeedPoint {
        speed_mps,
        status: PointStatus::Identified,
        roots: vec![],
        tip_deflection_m: f64::NAN,
        lift_n: f64::NAN,
        refinement: false,
        critical_mode: None,
    };
    let equilibrium =
        solve_static_aeroelastic(problem.model, &marching.flight, &marching.uvlm, problem.statics, guess)?;
    if equilibrium.status != SolveStatus::Converged {
        point.status = PointStatus::NoEquilibrium(format!(
            "{:?}{}",
            equilibrium.status,
            equilibrium.message.map(|m| format!(": {m}")).unwrap_or_default()
        ));
        return Ok(PreparedSpeed { point, marching, equilibrium: None, linear: None });
    }
    let model = problem.model;
    let (tip, root) = (model.wing.tip_node(), model.wing.root_node());
    point.tip_deflection_m = equilibrium.state.position(tip).z - equilibrium.state.position(root).z;
    point.lift_n = equilibrium.lift_n;
    let linear = match problem.settings.method {
        FlutterMethod::Identification => None,
        FlutterMethod::Eigenvalues => {
            Some(super::flutter_eigen::LinearModel::at(problem, &marching, &equilibrium.state)?)
        }
    };
    Ok(PreparedSpeed { point, marching, equilibrium: Some(equilibrium.state), linear })
}

/// The roots of a prepared speed, the eigenvalue method's tracks continued from `previous`.
fn finish_speed(
    problem: &FlutterProblem<'_>,
    prepared: PreparedSpeed,
    previous: &[Option<super::flutter_eigen::TrackedRoot>],
) -> Result<(SpeedPoint, Option<SpeedState>), AeroelasticError> {
    let PreparedSpeed { mut point, marching, equilibrium, linear } = prepared;
    let Some(equilibrium) = equilibrium else { return Ok((point, None)) };
    let settings = problem.settings;
    let tracks = match linear {
        None => {
            let response = free_response(problem, &marching, &equilibrium)?;
            if let Some(why) = response.truncated {
                point.status = PointStatus::Truncated(why);
            }
            identify_roots(&mut point, &response.signals, marching.grid.dt_s, settings);
            vec![]
        }
        Some(linear) => {
            let found = linear.roots(settings, previous);
            point.roots = found.roots;
            point.critical_mode = found.critical.map(|(shape, freq_hz)| CriticalMode {
                equilibrium: equilibrium.clone(),
                shape,
                freq_hz,
            });
            if point.roots.is_empty() {
                point.status = PointStatus::NotIdentified("no eigenvalue iteration converged".into());
            }
            found.tracks
        }
    };
    Ok((point, Some(SpeedState { beam: equilibrium, tracks })))
}

/// The discretisation of the time marching at one speed U.
pub(super) struct SpeedMarching {
    /// The flight condition: U, the problem's density and fixed pitch.
    pub(super) flight: FlightCondition,
    /// The convective step Δt = c / (M U), the rows of `wake_chords` chords of wake, and
    /// the steps of `duration_s`.
    pub(super) grid: TimeGrid,
    /// UVLM settings: the problem's density, prescribed wake, and a steady (frozen) wake as
    /// long as the unsteady one, `rows U Δt` (m), so that the marching starts in equilibrium.
    pub(super) uvlm: UvlmSettings,
}

impl SpeedMarching {
    /// The marching of `problem` at `speed_mps` (m/s).
    fn of(problem: &FlutterProblem<'_>, speed_mps: f64) -> Self {
        let model = problem.model;
        let flight =
            FlightCondition { speed_mps, density_kg_m3: problem.density_kg_m3, pitch_rad: problem.pitch_rad };
        let settings = problem.settings;
        let (chord, panels) = (model.wing.reference_chord_m(), model.lattice.m);
        let grid = TimeGrid::new(chord, panels, speed_mps, settings.wake_chords, settings.duration_s, None);
        let uvlm = UvlmSettings {
            rho_kg_m3: problem.density_kg_m3,
            free_wake: false,
            steady_wake_length_m: Some(grid.wake_length_m(speed_mps)),
            ..*problem.uvlm
        };
        Self { flight, grid, uvlm }
    }
}

/// The free response about an equilibrium: the output signals and why it stopped early.
struct FreeResponse {
    /// Per output of [`output_probes`], the generalised displacement `q − q_0` from the
    /// equilibrium (m or rad) at each step after the skipped start.
    signals: Vec<Vec<f64>>,
    /// Why the marching stopped before `duration_s`, when it did.
    truncated: Option<String>,
}

/// The coupled beam–UVLM free response about `equilibrium` at `marching`: initial velocities
/// from the structural modes ([`initial_velocities`]), then `duration_s / Δt` steps without
/// input (FSI tolerance and Newmark damping from the flutter settings), the outputs recorded
/// after `skip_s / Δt` steps; stops at the first diverged step.
fn free_response(
    problem: &FlutterProblem<'_>,
    marching: &SpeedMarching,
    equilibrium: &BeamState,
) -> Result<FreeResponse, AeroelasticError> {
    let (model, settings, dt) = (problem.model, problem.settings, marching.grid.dt_s);
    let excitation = initial_velocities(model, equilibrium, settings)?;
    let dynamic = flutter_coupling(problem);
    let mut sim = AeroelasticSimulation::new(
        model,
        equilibrium,
        marching.flight,
        marching.uvlm,
        dynamic,
        dt,
        marching.grid.wake_rows,
    )?;
    sim.beam.qd.copy_from_slice(&excitation);
    let probes = output_probes(model);
    let q0 = sim.beam.q.clone();
    let steps = marching.grid.steps;
    let skip = (settings.skip_s / dt).round() as usize;
    let mut signals = vec![Vec::with_capacity(steps); probes.len()];
    let mut truncated = None;
    for n in 1..=steps {
        if let StepStatus::Diverged(why) = sim.step(&NoInput)? {
            truncated = Some(why);
            break;
        }
        if n > skip {
            for (s, &dof) in signals.iter_mut().zip(&probes) {
                s.push(sim.beam.q[dof] - q0[dof]);
            }
        }
    }
    Ok(FreeResponse { signals, truncated })
}

/// The dynamic coupling of the free response: the problem's, with the flutter settings' FSI
/// tolerance and Newmark damping.
fn flutter_coupling(problem: &FlutterProblem<'_>) -> DynamicCouplingSettings {
    let settings = problem.settings;
    DynamicCouplingSettings {
        tolerance: settings.fsi_tolerance,
        newmark: crate::beam::NewmarkSettings {
            damping: settings.newmark_damping,
            ..problem.dynamic.newmark.clone()
        },
        ..problem.dynamic.clone()
    }
}

/// The roots of `point` from its response `signals` sampled at `dt` (s): too few samples
/// (< 3 max(order, 8)) leave it not identified (or add the reason to its truncation);
/// else the [`stable_roots`] of the matrix pencil, their [`significant_roots`], and, when
/// asked, without the Newmark rule's algorithmic damping ([`remove_numerical_damping`]).
/// A failed identification marks the point not identified.
fn identify_roots(point: &mut SpeedPoint, signals: &[Vec<f64>], dt: f64, settings: &FlutterSettings) {
    let samples = signals[0].len();
    if samples < 3 * settings.model_order.max(8) {
        let why = format!("{samples} samples are too few for model order {}", settings.model_order);
        point.status = match std::mem::replace(&mut point.status, PointStatus::Identified) {
            PointStatus::Truncated(t) => PointStatus::Truncated(format!("{t}; {why}")),
            _ => PointStatus::NotIdentified(why),
        };
        return;
    }
    match stable_roots(signals, dt, settings.model_order) {
        Ok(found) => {
            point.roots = significant_roots(&found, settings);
            if settings.correct_numerical_damping {
                remove_numerical_damping(&mut point.roots, settings, dt);
            }
        }
        Err(e) => point.status = PointStatus::NotIdentified(e.to_string()),
    }
}

/// Subtract from each oscillatory root the algorithmic damping ratio of the Newmark rule
/// with the flutter settings' damping at its frequency ω and step `dt` (s)
/// ([`newmark_damping_ratio`]): `ζ ← ζ − ζ_N(ω)`, then `σ = −ζ |s|` with |s| of the
/// identified root.
fn remove_numerical_damping(roots: &mut [FlutterRoot], settings: &FlutterSettings, dt: f64) {
    let newmark = crate::beam::NewmarkSettings { damping: settings.newmark_damping, ..Default::default() };
    for r in roots.iter_mut().filter(|r| r.imag > 0.0) {
        let z = newmark_damping_ratio(newmark.gamma(), newmark.beta(), r.imag, dt);
        r.damping_ratio -= z;
        r.real = -r.damping_ratio * r.real.hypot(r.imag);
    }
}

/// The roots of the matrix pencil of order `order` that it also finds at order
/// `order − 4` (frequency within 2 %, damping ratio within 0.01; real roots: real part within
/// 10 %): a two-order stabilisation diagram, which drops the spurious roots that fit
/// numerical noise and nonlinear content and move with the order.
fn stable_roots(signals: &[Vec<f64>], dt: f64, order: usize) -> Result<Vec<IdentifiedRoot>, String> {
    let at = |m: usize| {
        let pencil = PencilSettings { max_order: m, ..PencilSettings::default() };
        matrix_pencil(signals, dt, &pencil).map_err(|e| e.to_string())
    };
    let high = at(order)?;
    if order < 6 {
        return Ok(high);
    }
    let low = at(order - 4)?;
    Ok(high
        .into_iter()
        .filter(|r| {
            low.iter().any(|l| {
                if r.imag > 0.0 && l.imag > 0.0 {
                    (l.freq_hz - r.freq_hz).abs() <= 0.02 * r.freq_hz
                        && (l.damping_ratio - r.damping_ratio).abs() <= 0.01
                } else {
                    r.imag == 0.0 && l.imag == 0.0 && (l.real - r.real).abs() <= 0.1 * r.real.abs()
                }
            })
        })
        .collect())
}

/// Algorithmic damping ratio of the Newmark rule (γ, β) for the undamped oscillator
/// `ẍ + ω² x = 0` stepped by `dt`: from the eigenvalues λ of its amplification matrix,
/// `s = ln λ / Δt`, `ζ = −Re s / |s|` (≈ (γ − ½) ω Δt / 2 for small ω Δt; 0 for γ = ½).
pub fn newmark_damping_ratio(gamma: f64, beta: f64, omega: f64, dt: f64) -> f64 {
    let w2 = omega * omega;
    let o2 = w2 * dt * dt;
    // x₊ = [(1 − (½ − β) Ω²) x + Δt v] / (1 + β Ω²); v₊ = v − Δt ω² [(1 − γ) x + γ x₊].
    let (a11, a12) = ((1.0 - (0.5 - beta) * o2) / (1.0 + beta * o2), dt / (1.0 + beta * o2));
    let (a21, a22) = (-dt * w2 * ((1.0 - gamma) + gamma * a11), 1.0 - dt * w2 * gamma * a12);
    let (tr, det) = (a11 + a22, a11 * a22 - a12 * a21);
    let disc = tr * tr / 4.0 - det;
    if disc >= 0.0 {
        return 0.0; // over-damped numerically: no oscillatory pair to correct
    }
    let lambda = nalgebra::Complex::new(tr / 2.0, (-disc).sqrt());
    let s = lambda.ln() / dt;
    -s.re / s.norm()
}

/// Keep the roots above the amplitude threshold, the `modes` largest, by frequency.
fn significant_roots(found: &[IdentifiedRoot], settings: &FlutterSettings) -> Vec<FlutterRoot> {
    let largest = found.iter().map(|r| r.amplitude).fold(0.0_f64, f64::max);
    let mut kept: Vec<FlutterRoot> = found
        .iter()
        .filter(|r| r.amplitude >= settings.min_amplitude * largest && r.amplitude > 0.0)
        .take(settings.modes)
        .map(|r| {
            FlutterRoot::new(r.real, r.imag, r.freq_hz, r.amplitude / largest, settings.min_frequency_hz)
        })
        .collect();
    numbered_by_frequency(&mut kept);
    kept
}

impl FlutterRoot {
    /// A root `s = real + i imag` (1/s, rad/s) of frequency `freq_hz` and relative
    /// `amplitude`; below `min_frequency_hz` it is real (imag and frequency 0), and
    /// `ζ = −real / |s|` (0 at s = 0). Its `mode` is set by [`numbered_by_frequency`].
    pub(super) fn new(real: f64, imag: f64, freq_hz: f64, amplitude: f64, min_frequency_hz: f64) -> Self {
        let oscillatory = freq_hz >= min_frequency_hz;
        let (imag, freq_hz) = if oscillatory { (imag, freq_hz) } else { (0.0, 0.0) };
        let magnitude = real.hypot(imag);
        let damping_ratio = if magnitude > 0.0 { -real / magnitude } else { 0.0 };
        Self { mode: 0, freq_hz, damping_ratio, real, imag, amplitude }
    }
}

/// Sort `roots` by increasing frequency and number them `mode = 0, 1, …` in that order.
pub(super) fn numbered_by_frequency(roots: &mut [FlutterRoot]) {
    roots.sort_by(|a, b| a.freq_hz.total_cmp(&b.freq_hz));
    roots.iter_mut().enumerate().for_each(|(i, r)| r.mode = i);
}

/// Indices into `q` of the identification outputs: heave and twist of the starboard tip
/// and of the mid-semi-span node, and the tip's in-plane (chordwise) displacement.
fn output_probes(model: &AeroelasticModel) -> Vec<usize> {
    let (root, tip) = (model.wing.root_node(), model.wing.tip_node());
    let mid = (root + tip) / 2;
    vec![6 * tip + 2, 6 * tip + 3, 6 * mid + 2, 6 * mid + 3, 6 * tip + 1]
}

/// Initial velocities: the sum of the lowest `excited_modes` structural mode shapes about
/// `state` ([`symmetric_modes`]), each scaled to `excitation` at its largest component.
pub fn initial_velocities(
    model: &AeroelasticModel,
    state: &BeamState,
    settings: &FlutterSettings,
) -> Result<Vec<f64>, AeroelasticError> {
    let mut velocity = vec![0.0; state.qd.len()];
    for (_, shape) in symmetric_modes(model, state, settings.excited_modes)? {
        velocity.iter_mut().zip(&shape).for_each(|(v, s)| *v += settings.excitation * s);
    }
    Ok(velocity)
}

/// The lowest `wanted` structural modes about `state` as `(ω (rad/s), shape)`, each shape
/// scaled to 1 at its largest component; for a full-span wing the symmetric ones
/// ([`symmetrise`], antisymmetric modes skipped, and a shape in the span of those taken,
/// the symmetrised other member of a degenerate pair, dropped).
pub(super) fn symmetric_modes(
    model: &AeroelasticModel,
    state: &BeamState,
    wanted: usize,
) -> Result<Vec<(f64, Vec<f64>)>, AeroelasticError> {
    let full_span = model.wing.support == Support::Hinge;
    let modal = solve_modal(&model.beam, state, if full_span { 2 * wanted + 2 } else { wanted })?;
    let mut taken: Vec<(f64, Vec<f64>)> = vec![];
    let mut orthonormal: Vec<Vec<f64>> = vec![];
    for mode in &modal.modes {
        if taken.len() == wanted {
            break;
        }
        let shape =
            if full_span { symmetrise(&mode.shape, model.wing.root_node()) } else { mode.shape.clone() };
        let peak = shape.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        if !(peak > 1e-6) {
            continue; // antisymmetric
        }
        let Some(direction) = new_direction(&shape, &orthonormal) else {
            continue; // the other member of a degenerate pair
        };
        orthonormal.push(direction);
        taken.push((mode.omega_rad_s, shape.iter().map(|x| x / peak).collect()));
    }
    Ok(taken)
}

/// The unit part of `shape` orthogonal to the orthonormal `basis` (Gram–Schmidt, twice for
/// round-off), or `None` when that part is below 1e-3 of the shape (linearly dependent).
fn new_direction(shape: &[f64], basis: &[Vec<f64>]) -> Option<Vec<f64>> {
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let norm = dot(shape, shape).sqrt();
    let mut rest = shape.to_vec();
    for _ in 0..2 {
        for b in basis {
            let c = dot(&rest, b);
            rest.iter_mut().zip(b).for_each(|(r, x)| *r -= c * x);
        }
    }
    let left = dot(&rest, &rest).sqrt();
    (left > 1e-3 * norm).then(|| rest.iter().map(|x| x / left).collect())
}

/// The symmetric part of a full-span nodal field about the mid-span node `root`: the
/// mirror in x of `[R; ψ]` is `[−x, y, z; ψx, −ψy, −ψz]` (ψ a pseudo-vector). The half
/// with the larger norm is mirrored onto the other, so that a mode of one half of a
/// clamped full span (degenerate pairs) gives its symmetric counterpart.
fn symmetrise(shape: &[f64], root: usize) -> Vec<f64> {
    let nodes = shape.len() / 6;
    let sign = [-1.0, 1.0, 1.0, 1.0, -1.0, -1.0];
    let norm = |range: std::ops::Range<usize>| {
        range.map(|i| shape[6 * i..6 * i + 6].iter().map(|x| x * x).sum::<f64>()).sum::<f64>()
    };
    let starboard = norm(root + 1..nodes) >= norm(0..root);
    let mut out = shape.to_vec();
    for k in 1..=root.min(nodes - 1 - root) {
        let (from, to) = if starboard { (root + k, root - k) } else { (root - k, root + k) };
        for c in 0..6 {
            out[6 * to + c] = sign[c] * shape[6 * from + c];
        }
    }
    for c in [0, 4, 5] {
        out[6 * root + c] = 0.0;
    }
    out
}

/// Sweep the speeds of `problem.settings`, bracket the first zero crossing of the critical
/// damping ratio and refine it by bisection; `observer` sees each point as it is computed.
pub fn flutter_analysis(
    problem: &FlutterProblem<'_>,
    observer: &mut dyn FnMut(&SpeedPoint),
) -> Result<FlutterSolution, AeroelasticError> {
    let settings = problem.settings;
    settings.validate().map_err(AeroelasticError::InvalidSettings)?;
    let tol = settings.neutral_damping_ratio;
    let (mut points, states) = sweep_speeds(problem, observer)?;
    let divergence_speed_mps = divergence_speed(&points);
    let Some(i) = first_bracket(&points, tol) else {
        let status = status_without_bracket(&points, tol);
        return Ok(FlutterSolution {
            status,
            points,
            flutter_speed_mps: None,
            flutter_freq_hz: None,
            divergence_speed_mps,
        });
    };
    let sweep_bracket = (points[i - 1].speed_mps, points[i].speed_mps);
    let bracket =
        Bracket { lo: points[i - 1].clone(), hi: points[i].clone(), lo_state: states[i - 1].clone() };
    let (bracket, refined) = bisect(problem, observer, bracket)?;
    points.extend(refined);
    points.sort_by(|a, b| a.speed_mps.total_cmp(&b.speed_mps));
    let (speed, freq) = zero_crossing(&points, sweep_bracket, &bracket);
    Ok(FlutterSolution {
        status: FlutterStatus::Flutter,
        points,
        flutter_speed_mps: Some(speed),
        flutter_freq_hz: Some(freq),
        divergence_speed_mps,
    })
}

/// Analyse the sweep speeds in increasing order, each from the last equilibrium (and roots)
/// found; the points and their states (`None` without an equilibrium). The eigenvalue
/// method prepares blocks of twice the threads' count of speeds in parallel (each from the
/// last equilibrium before the block), then continues the roots through the block in order.
fn sweep_speeds(
    problem: &FlutterProblem<'_>,
    observer: &mut dyn FnMut(&SpeedPoint),
) -> Result<(Vec<SpeedPoint>, Vec<Option<SpeedState>>), AeroelasticError> {
    let mut points: Vec<SpeedPoint> = vec![];
    let mut states: Vec<Option<SpeedState>> = vec![];
    let mut guess: Option<SpeedState> = None;
    let speeds = problem.settings.speeds();
    let block = match problem.settings.method {
        FlutterMethod::Identification => 1,
        FlutterMethod::Eigenvalues => 2 * rayon::current_num_threads(),
    };
    for speeds in speeds.chunks(block) {
        let beam = guess.as_ref().map(|s| &s.beam);
        let prepared: Vec<Result<PreparedSpeed, AeroelasticError>> =
            speeds.par_iter().map(|&u| prepare_speed(problem, u, beam)).collect();
        for p in prepared {
            let previous = guess.as_ref().map(|s| s.tracks.as_slice()).unwrap_or(&[]);
            let (point, state) = finish_speed(problem, p?, previous)?;
            observer(&point);
            if state.is_some() {
                guess = state.clone();
            }
            points.push(point);
            states.push(state);
        }
    }
    Ok((points, states))
}

/// The lowest speed (m/s) without static equilibrium or with a growing real root.
fn divergence_speed(points: &[SpeedPoint]) -> Option<f64> {
    points
        .iter()
        .find(|p| matches!(p.status, PointStatus::NoEquilibrium(_)) || p.growing_real_root().is_some())
        .map(|p| p.speed_mps)
}

/// The first bracket of the sweep: the index `i` of the first unstable point (ζ < −`tol`)
/// right after a stable one.
fn first_bracket(points: &[SpeedPoint], tol: f64) -> Option<usize> {
    (1..points.len())
        .find(|&i| points[i - 1].unstable(tol) == Some(false) && points[i].unstable(tol) == Some(true))
}

/// How a sweep without a bracket ended: incomplete when some speeds have no identified
/// oscillatory root or the lowest speed is already unstable, else no flutter in range.
fn status_without_bracket(points: &[SpeedPoint], tol: f64) -> FlutterStatus {
    let failed = points.iter().filter(|p| p.unstable(tol).is_none()).count();
    if failed > 0 {
        FlutterStatus::Incomplete(format!("{failed} speeds without an identified oscillatory root"))
    } else if points.first().and_then(|p| p.unstable(tol)) == Some(true) {
        FlutterStatus::Incomplete("unstable already at the lowest speed".into())
    } else {
        FlutterStatus::NoFlutterInRange
    }
}

/// A stable and an unstable point around the flutter crossing.
struct Bracket {
    /// The stable point (lower speed).
    lo: SpeedPoint,
    /// The unstable point (higher speed).
    hi: SpeedPoint,
    /// What the next bisection point starts from: the equilibrium (and roots) at `lo`.
    lo_state: Option<SpeedState>,
}

/// Bisection of `bracket` until it is no wider than `refine_tolerance_mps` (m/s; none when
/// 0): the midpoint `(U_lo + U_hi) / 2`, from the equilibrium at `lo`, replaces `hi` when
/// unstable and `lo` when stable; a midpoint without an oscillatory root stops it. The
/// final bracket and the points added (marked `refinement`).
fn bisect(
    problem: &FlutterProblem<'_>,
    observer: &mut dyn FnMut(&SpeedPoint),
    mut bracket: Bracket,
) -> Result<(Bracket, Vec<SpeedPoint>), AeroelasticError> {
    let settings = problem.settings;
    let tol = settings.neutral_damping_ratio;
    let mut refined = vec![];
    while settings.refine_tolerance_mps > 0.0
        && bracket.hi.speed_mps - bracket.lo.speed_mps > settings.refine_tolerance_mps
    {
        let mid = 0.5 * (bracket.lo.speed_mps + bracket.hi.speed_mps);
        let (mut point, state) = analyse_speed(problem, mid, bracket.lo_state.as_ref())?;
        point.refinement = true;
        observer(&point);
        refined.push(point.clone());
        match point.unstable(tol) {
            Some(true) => bracket.hi = point,
            Some(false) => {
                bracket.lo = point;
                bracket.lo_state = state;
            }
            None => break,
        }
    }
    Ok((bracket, refined))
}

/// The flutter speed (m/s) and frequency (Hz). The bracket is set with the neutral band;
/// the crossing is where ζ changes sign: the first adjacent pair of `points` (by speed)
/// within the sweep's bracket `sweep_bracket` (m/s) with ζ ≥ 0 then ζ < 0 (a point of the
/// band may lie on either side of zero), else the final `bracket`; interpolated by
/// [`crossing`].
fn zero_crossing(points: &[SpeedPoint], sweep_bracket: (f64, f64), bracket: &Bracket) -> (f64, f64) {
    let inside: Vec<&SpeedPoint> =
        points.iter().filter(|p| p.speed_mps >= sweep_bracket.0 && p.speed_mps <= sweep_bracket.1).collect();
    let zeta = |p: &SpeedPoint| p.critical().map(|r| r.damping_ratio);
    let sign_change = inside
        .windows(2)
        .find(|w| matches!((zeta(w[0]), zeta(w[1])), (Some(a), Some(b)) if a >= 0.0 && b < 0.0));
    match sign_change {
        Some(w) => crossing(w[0], w[1]),
        None => crossing(&bracket.lo, &bracket.hi),
    }
}

/// Linear interpolation of the critical root between a stable and an unstable point: the
/// unstable point's critical root, and at the stable point the root nearest to it in
/// frequency.
fn crossing(lo: &SpeedPoint, hi: &SpeedPoint) -> (f64, f64) {
    let Some(h) = hi.critical() else { return (hi.speed_mps, f64::NAN) };
    let l = lo
        .roots
        .iter()
        .filter(|r| r.imag > 0.0)
        .min_by(|a, b| (a.freq_hz - h.freq_hz).abs().total_cmp(&(b.freq_hz - h.freq_hz).abs()));
    let Some(l) = l else { return (hi.speed_mps, h.freq_hz) };
    let (z0, z1) = (l.damping_ratio, h.damping_ratio);
    let w = if z0 > z1 { (z0 / (z0 - z1)).clamp(0.0, 1.0) } else { 1.0 };
    (lo.speed_mps + w * (hi.speed_mps - lo.speed_mps), l.freq_hz + w * (h.freq_hz - l.freq_hz))
}
