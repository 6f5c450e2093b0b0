//! `flutter`: the roots of the wing about its static aeroelastic equilibrium over a speed
//! sweep (`flutter.speed_min_mps` … `speed_max_mps` by `speed_step_mps`, the bracket bisected
//! to `refine_tolerance_mps`), at the fixed pitch `flight.pitch_deg` (default 0) or, with
//! `flight.trim_lift_n`, at the pitch that trims that lift at `flight.speed_mps`.
//!
//! The model is the paper's cantilever semi-wing against a wall, as the symmetric full span
//! ([`crate::aeroelastic::symmetric_flutter_model`]): a hinged wing of `wing.elements`
//! elements over the full span, a cantilever of `wing.elements` per semi-span (doubled).
//! Gravity from `flight.gravity`; `aero.chordwise_panels` and `aero.wake_chords`. The roots
//! come from free responses of the nonlinear model (`flutter.method: identification`) or
//! from the eigenvalues of the step linearised about each equilibrium (`eigenvalues`, the
//! beam in `flutter.basis_modes` structural modes).
//!
//! Tables: `wing_outline` (the study's wing as the lattice of its static model sees it, not
//! the symmetric full span of the flutter model), `modes`, one row per identified root and
//! speed (V-g-f data: `speed_mps`, `mode`, `freq_hz`, `damping_ratio`, `real`, `imag`).
//! With the eigenvalue method, `beam_snapshots` holds the critical root's mode shape at the
//! analysed speed nearest the flutter speed: 8 snapshots over one cycle (`step` 0–7, `t_s`
//! the phase over 2π f), the largest translation 5 % of the semi-span.
//! Metrics: `pitch_deg`, `speeds_analysed`, `flutter_speed_mps` and `flutter_freq_hz` (when a
//! crossing is found), `divergence_speed_mps` (when found); with trim also `trim_solves`,
//! `target_lift_n`.
//! Outcome `ok` when the sweep is complete (flutter found or not), `failed` with the reason
//! when it is not (speeds without identified roots, or unstable from the lowest speed).

use super::aero::setup;
use super::common::beam_snapshot;
use crate::aeroelastic::{
    DynamicCouplingSettings, FlutterProblem, FlutterStatus, SpeedPoint, flutter_analysis,
    symmetric_flutter_model,
};
use crate::results::metrics as M;
use crate::study::sink::{ModeRow, Progress, TaskOutcome, TaskSink};
use crate::study::task::TaskConfig;
use crate::wing::{Support, WingDefinition};

/// Run a flutter task.
pub fn run(config: &TaskConfig, sink: &mut dyn TaskSink, progress: &dyn Progress) -> TaskOutcome {
    let s = match setup(config, false, sink) {
        Ok(s) => s,
        Err(o) => return o,
    };
    let spec = config.flutter.clone().unwrap_or_default();
    let settings = spec.settings(s.aero.wake_chords);
    if let Err(e) = settings.validate() {
        return TaskOutcome::Failed(format!("flutter: {e}"));
    }
    let uvlm = s.uvlm(s.wake_length_m());
    let pitch_rad = if s.flight.trim_lift_n.is_some() {
        let (_, flight, status) = match s.equilibrium(&uvlm, sink) {
            Ok(x) => x,
            Err(o) => return o,
        };
        if status != TaskOutcome::Ok {
            return status;
        }
        flight.pitch_rad
    } else {
        s.flight.pitch_deg.unwrap_or(0.0).to_radians()
    };
    sink.record(&M::PITCH_DEG, pitch_rad.to_degrees());
    let full_span = match s.wing.support {
        Support::Hinge => s.wing.clone(),
        Support::Cantilever => WingDefinition { elements: 2 * s.wing.elements, ..s.wing.clone() },
    };
    let model = match symmetric_flutter_model(&full_span, s.flight.gravity, s.aero.chordwise_panels) {
        Ok(m) => m,
        Err(e) => return TaskOutcome::Failed(format!("flutter model: {e}")),
    };
    let dynamic = DynamicCouplingSettings::default();
    let problem = FlutterProblem {
        model: &model,
        density_kg_m3: s.density_kg_m3,
        pitch_rad,
        uvlm: &uvlm,
        statics: &s.coupling,
        dynamic: &dynamic,
        settings: &settings,
    };
    progress.set_total(settings.speeds().len() as u64);
    let solution = match flutter_analysis(&problem, &mut |_: &SpeedPoint| progress.advance(1)) {
        Ok(x) => x,
        Err(e) => return TaskOutcome::Failed(format!("flutter: {e}")),
    };
    for p in &solution.points {
        for r in &p.roots {
            sink.mode(ModeRow {
                speed_mps: Some(p.speed_mps),
                mode: r.mode,
                freq_hz: r.freq_hz,
                damping_ratio: r.damping_ratio,
                real: r.real,
                imag: r.imag,
            });
        }
    }
    if let Some(u) = solution.flutter_speed_mps {
        flutter_mode_snapshots(sink, &model, &solution.points, u);
    }
    sink.record(&M::SPEEDS_ANALYSED, solution.points.len() as f64);
    if let (Some(u), Some(f)) = (solution.flutter_speed_mps, solution.flutter_freq_hz) {
        sink.record(&M::FLUTTER_SPEED_MPS, u);
        sink.record(&M::FLUTTER_FREQ_HZ, f);
    }
    if let Some(u) = solution.divergence_speed_mps {
        sink.record(&M::DIVERGENCE_SPEED_MPS, u);
    }
    match solution.status {
        FlutterStatus::Flutter | FlutterStatus::NoFlutterInRange => TaskOutcome::Ok,
        FlutterStatus::Incomplete(why) => TaskOutcome::Failed(format!("flutter: {why}")),
    }
}

/// Snapshots per cycle of the flutter mode.
const MODE_SNAPSHOTS: usize = 8;

/// The critical root's shape at the analysed speed nearest `flutter_speed_mps` (m/s) as
/// [`MODE_SNAPSHOTS`] beam snapshots over one cycle, its largest translation 5 % of the
/// semi-span (nothing without a shape).
fn flutter_mode_snapshots(
    sink: &mut dyn TaskSink,
    model: &crate::aeroelastic::AeroelasticModel,
    points: &[SpeedPoint],
    flutter_speed_mps: f64,
) {
    let nearest = points
        .iter()
        .filter_map(|p| p.critical_mode.as_ref().map(|m| (p.speed_mps, m)))
        .min_by(|a, b| (a.0 - flutter_speed_mps).abs().total_cmp(&(b.0 - flutter_speed_mps).abs()));
    let Some((_, mode)) = nearest else { return };
    let (root, tip) = (model.wing.root_node(), model.wing.tip_node());
    let semi_span = (mode.equilibrium.position(tip) - mode.equilibrium.position(root)).norm();
    for k in 0..MODE_SNAPSHOTS {
        let phase = 2.0 * std::f64::consts::PI * k as f64 / MODE_SNAPSHOTS as f64;
        let state = mode.at_phase(phase, 0.05 * semi_span);
        let t_s = phase / (2.0 * std::f64::consts::PI * mode.freq_hz);
        beam_snapshot(sink, k, t_s, &model.beam, &state);
    }
}
