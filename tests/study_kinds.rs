//! The analysis-kind adapters end to end: tiny studies run through the built binary, their
//! rows read back with polars.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use flexwing::lake::Table;
use flexwing::lake::read::{collect, scan};
use polars::prelude::*;

const BIN: &str = env!("CARGO_BIN_EXE_flexwing");

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("study_kinds").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Write `text` as a study and run it into `<dir>/lake`; returns the lake and the output.
fn run(dir: &Path, text: &str) -> (PathBuf, Output) {
    let file = dir.join("study.yaml");
    std::fs::write(&file, text).unwrap();
    let lake = dir.join("lake");
    let out = Command::new(BIN)
        .args(["run", file.to_str().unwrap(), "--out", lake.to_str().unwrap(), "--jobs", "2"])
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("JOB_COMPLETION_INDEX")
        .output()
        .unwrap();
    (lake, out)
}

fn table(lake: &Path, t: Table) -> DataFrame {
    collect(scan(lake, t).unwrap()).unwrap()
}

fn f64s(df: &DataFrame, c: &str) -> Vec<f64> {
    let ca = df.column(c).unwrap().f64().unwrap();
    (0..ca.len()).map(|i| ca.get(i).unwrap()).collect()
}

fn i64s(df: &DataFrame, c: &str) -> Vec<i64> {
    let ca = df.column(c).unwrap().i64().unwrap();
    (0..ca.len()).map(|i| ca.get(i).unwrap()).collect()
}

fn strs(df: &DataFrame, c: &str) -> Vec<String> {
    let ca = df.column(c).unwrap().str().unwrap();
    (0..ca.len()).map(|i| ca.get(i).unwrap_or("").to_owned()).collect()
}

/// Metrics of a single-task lake, by name.
fn metrics(lake: &Path) -> HashMap<String, f64> {
    let df = table(lake, Table::Metrics);
    strs(&df, "name").into_iter().zip(f64s(&df, "value")).collect()
}

fn assert_ok(lake: &Path, out: &Output) {
    let runs = table(lake, Table::Runs);
    let status = strs(&runs, "status");
    let error = strs(&runs, "error");
    assert!(
        out.status.success() && status.iter().all(|s| s == "ok"),
        "status {status:?} {error:?}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Cantilevered HALE semi-span: mode rows with ascending frequencies; the first flap mode
/// matches the Euler–Bernoulli cantilever, f = (1.8751²/2π) √(EI / (m L⁴)), within 1 %.
#[test]
fn modal_study_writes_modes() {
    let dir = scratch("modal");
    let (lake, out) = run(
        &dir,
        "study: tiny_modal\nkind: modal\nwing: { support: cantilever, elements: 8 }\nmodal: { modes: 4 }\n",
    );
    assert_ok(&lake, &out);
    let modes = table(&lake, Table::Modes).sort(["mode"], Default::default()).unwrap();
    assert_eq!(i64s(&modes, "mode"), [0, 1, 2, 3]);
    let f = f64s(&modes, "freq_hz");
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
    let expected = 1.8751_f64.powi(2) / (2.0 * std::f64::consts::PI) * (2e4 / (0.75 * 16f64.powi(4))).sqrt();
    assert!((f[0] - expected).abs() / expected < 0.01, "first flap {} Hz vs {expected} Hz", f[0]);
    assert_eq!(metrics(&lake)["freq_0_hz"], f[0]);
}

/// A small tip force on the cantilever: tip deflection P L³ / (3 EI) within 0.5 %, and the
/// deformed axis in beam_snapshots.
#[test]
fn structural_static_study_matches_the_linear_cantilever() {
    let dir = scratch("static");
    let (lake, out) = run(
        &dir,
        "study: tiny_static\nkind: structural_static\nwing: { support: cantilever, elements: 8 }\n\
         loads: { tip_force_n: [0.0, 0.0, 1.0] }\n",
    );
    assert_ok(&lake, &out);
    let m = metrics(&lake);
    let expected = 1.0 * 16f64.powi(3) / (3.0 * 2e4);
    let dz = m["tip_dz_m"];
    assert!((dz - expected).abs() / expected < 0.005, "tip deflection {dz} m vs {expected} m");
    assert!((m["tip_dz_over_l"] - dz / 16.0).abs() < 1e-12);
    let snap = table(&lake, Table::BeamSnapshots).sort(["node"], Default::default()).unwrap();
    assert_eq!(snap.height(), 17);
    let z = f64s(&snap, "z_m");
    assert!((z[16] - dz).abs() < 1e-12 && z[0].abs() < 1e-12);
}

/// Trim of the σ = 1 HALE wing for 488 N at 25 m/s and 20 km (coarse: 16 elements, 2
/// chordwise panels): the lift meets the target, the body-frame tip deflection is the paper's
/// Fig. 2 value (Δz ≈ 0.22 L, Δx ≈ −3 % L) within the coarse-mesh bands of
/// tests/aeroelastic_static.rs, and the span loads integrate to the total force in A. The
/// static_aeroelastic kind at the trimmed pitch gives the same lift.
#[test]
fn trim_and_static_aeroelastic_studies_write_equilibria() {
    let dir = scratch("trim");
    let wing = "wing: { stiffness_factor: 1.0, elements: 16 }\n";
    let aero = "aero: { chordwise_panels: 2, wake_chords: 10.0, wake: prescribed }\n";
    let (lake, out) = run(
        &dir,
        &format!(
            "study: tiny_trim\nkind: trim\n{wing}flight: {{ speed_mps: 25.0, trim_lift_n: 488.0 }}\n{aero}"
        ),
    );
    assert_ok(&lake, &out);
    let m = metrics(&lake);
    assert!((m["lift_n"] - 488.0).abs() < 488.0 * 1e-4, "lift {}", m["lift_n"]);
    assert!(m["pitch_deg"] > 0.0 && m["pitch_deg"] < 10.0, "pitch {}", m["pitch_deg"]);
    assert!((m["tip_dz_a_over_l"] - 0.22).abs() / 0.22 < 0.15, "Δz/L {}", m["tip_dz_a_over_l"]);
    assert!((-m["tip_dx_a_over_l"] - 0.03).abs() / 0.03 < 0.30, "Δx/L {}", m["tip_dx_a_over_l"]);
    assert!((0.1..0.4).contains(&m["sweep_deg"].abs()), "sweep {}°", m["sweep_deg"]);
    let loads = table(&lake, Table::SpanLoads).sort(["station"], Default::default()).unwrap();
    assert_eq!(loads.height(), 33);
    let (y, fz) = (f64s(&loads, "y_span_m"), f64s(&loads, "fz_n_per_m"));
    let total: f64 = (0..y.len())
        .map(|i| {
            let lo = if i == 0 { y[0] } else { 0.5 * (y[i - 1] + y[i]) };
            let hi = if i + 1 == y.len() { y[i] } else { 0.5 * (y[i] + y[i + 1]) };
            fz[i] * (hi - lo)
        })
        .sum();
    assert!((total - m["lift_n"]).abs() < 0.005 * m["lift_n"], "∫ fz = {total} N");
    let snap = table(&lake, Table::BeamSnapshots).sort(["node"], Default::default()).unwrap();
    let z = f64s(&snap, "z_m");
    assert!((z[32] - m["tip_dz_over_l"] * 16.0).abs() < 1e-9, "snapshot tip in G");

    let dir = scratch("static_aeroelastic");
    let pitch = m["pitch_deg"];
    let (lake, out) = run(
        &dir,
        &format!(
            "study: tiny_static_aero\nkind: static_aeroelastic\n{wing}flight: {{ speed_mps: 25.0, pitch_deg: {pitch} }}\n{aero}"
        ),
    );
    assert_ok(&lake, &out);
    let s = metrics(&lake);
    assert!((s["lift_n"] - 488.0).abs() < 0.01 * 488.0, "lift at the trim pitch {}", s["lift_n"]);
    assert_eq!(s["pitch_deg"], pitch);
}

const ROLL: &str = "\
study: tiny_roll
kind: manoeuvre
wing: { stiffness_factor: 10.0, elements: 8 }
flight: { speed_mps: 25.0, trim_lift_n: 488.0 }
aero: { chordwise_panels: 2, wake_chords: 10.0, wake: prescribed }
simulation: { duration_s: 5.0, snapshot_every_steps: 50 }
control: { aileron_deg: [[0.0, 0.0], [1.0, 8.0], [2.0, 8.0], [3.0, 0.0]] }
";

/// A coarse roll of the stiff (σ = 10) hinged wing: trimmed start (F_Z = 488 N, F_X = 0),
/// antisymmetric ailerons, snapshots every 50 steps, metrics consistent with the rows, and
/// the rigid-wing balance F_X / L₀ = −cos φ sin φ once it has settled (within 2 %, as in
/// tests/aeroelastic_dynamic.rs). A run whose FSI cannot converge ends `diverged` with its
/// reason and keeps the rows before the failing step.
#[test]
fn manoeuvre_study_writes_the_time_history() {
    let dir = scratch("roll");
    let (lake, out) = run(&dir, ROLL);
    assert_ok(&lake, &out);
    let ts = table(&lake, Table::Timeseries).sort(["step"], Default::default()).unwrap();
    assert_eq!(ts.height(), 251, "dt = 1 / (2 · 25) s over 5 s, plus the initial state");
    let (t, roll, fx, fz) = (f64s(&ts, "t_s"), f64s(&ts, "roll_deg"), f64s(&ts, "fx_n"), f64s(&ts, "fz_n"));
    assert!(t.windows(2).all(|w| (w[1] - w[0] - 0.02).abs() < 1e-9));
    assert!(fx[0].abs() < 1e-3 && (fz[0] - 488.0).abs() < 0.05, "trimmed start: {} {}", fx[0], fz[0]);
    let (left, right) = (f64s(&ts, "aileron_left_deg"), f64s(&ts, "aileron_right_deg"));
    assert!((right[75] - 8.0).abs() < 1e-9 && (left[75] + 8.0).abs() < 1e-9, "t = 1.5 s: β = ±8°");
    let m = metrics(&lake);
    let n = roll.len() - 1;
    assert_eq!(m["settled_roll_deg"], roll[n]);
    assert!(roll[n] > 3.0, "the ailerons roll the starboard wing up: {}°", roll[n]);
    let peak = fx.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    assert!((m["peak_side_force_ratio"] - peak / m["initial_lift_n"]).abs() < 1e-12);
    assert_eq!(m["decay_window_start_s"], 3.5);
    assert!(m["decay_rate_n_per_s"].abs() < 2.0, "a rigid wing keeps its side force");
    let phi = roll[n].to_radians();
    let ratio = -fx[n] / m["initial_lift_n"];
    assert!((ratio - phi.cos() * phi.sin()).abs() / ratio < 0.02, "F_X/L0 {ratio} at φ = {phi} rad");
    let snap = table(&lake, Table::BeamSnapshots);
    let steps: std::collections::BTreeSet<i64> = i64s(&snap, "step").into_iter().collect();
    assert_eq!(steps.into_iter().collect::<Vec<_>>(), [0, 50, 100, 150, 200, 250]);
    assert_eq!(snap.height(), 6 * 17);
    assert_eq!(table(&lake, Table::SpanLoads).height(), 6 * 17);

    let dir = scratch("roll_diverged");
    let (lake, out) = run(
        &dir,
        &ROLL.replace(
            "snapshot_every_steps: 50",
            "snapshot_every_steps: 50, fsi_max_iterations: 2, fsi_tolerance: 1e-14",
        ),
    );
    assert_eq!(out.status.code(), Some(1));
    let runs = table(&lake, Table::Runs);
    assert_eq!(strs(&runs, "status"), ["diverged"]);
    assert!(strs(&runs, "error")[0].contains("FSI did not converge"), "{:?}", strs(&runs, "error"));
    assert_eq!(table(&lake, Table::Timeseries).height(), 1, "the initial state is kept");
}

/// Side-slip is a free horizontal translation of the hinge: the lateral momentum of the wing
/// and its hinge mass equals the impulse of the aerodynamic side force (gravity is vertical),
/// ∫F_X dt = (m_wing + m_hinge)·v_slide, within 1 % (the c.g. also moves with the roll of the
/// bent wing, ω·z̄·m ≈ 0.1 % here). The bare 24 kg wing drifts so fast that its side force
/// collapses; a heavy hinge mass keeps it close to the hinged wing's (paper Table 2).
#[test]
fn sideslip_momentum_equals_the_side_force_impulse() {
    let dir = scratch("sideslip_momentum");
    let study = "\
study: tiny_sideslip
kind: manoeuvre
wing: { stiffness_factor: 10.0, elements: 8 }
flight: { speed_mps: 25.0, trim_lift_n: 488.0, sideslip: true }
aero: { chordwise_panels: 2, wake_chords: 10.0, wake: prescribed }
simulation: { duration_s: 3.0 }
control: { aileron_deg: [[0.0, 0.0], [1.0, 8.0], [3.0, 8.0]] }
sweep: { product: { wing.hinge_mass_kg: [0.0, 500.0] } }
";
    let (lake, out) = run(&dir, study);
    assert_ok(&lake, &out);
    let runs = table(&lake, Table::Runs);
    let ts = table(&lake, Table::Timeseries);
    let mut peaks = Vec::new();
    for (id, mass) in strs(&runs, "task_id").iter().zip(f64s(&runs, "hinge_mass_kg")) {
        let mask = ts.column("task_id").unwrap().str().unwrap().equal(id.as_str());
        let rows = ts.filter(&mask).unwrap().sort(["step"], Default::default()).unwrap();
        let (t, fx, v) = (f64s(&rows, "t_s"), f64s(&rows, "fx_n"), f64s(&rows, "sideslip_velocity_mps"));
        let impulse: f64 =
            t.windows(2).zip(fx.windows(2)).map(|(t, f)| 0.5 * (t[1] - t[0]) * (f[0] + f[1])).sum();
        let momentum = (0.75 * 32.0 + mass) * v[v.len() - 1];
        assert!(
            (momentum - impulse).abs() < 0.01 * impulse.abs(),
            "hinge mass {mass} kg: momentum {momentum} N s, impulse {impulse} N s"
        );
        eprintln!("hinge mass {mass} kg: momentum {momentum:.3} N s, impulse {impulse:.3} N s");
        peaks.push((mass, fx.iter().fold(0.0_f64, |a, x| a.max(x.abs()))));
    }
    peaks.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert!(
        peaks[1].1 > 1.2 * peaks[0].1,
        "the heavy hinge slides less and keeps more side force: {peaks:?}"
    );
}

/// The paper solver's side-slip conventions (README "Side-slip"): a slide along the body span
/// x_A and the weight fixed in A at its trimmed direction. Without input the trimmed wing
/// must stay in its equilibrium: no roll (≤ 1e-6°), no slide (≤ 1e-6 m/s) and the tips
/// within 1e-4 m of their trimmed positions over 1 s. A weight turned by the wrong attitude
/// (C^{GA} for C^{AG}: 2 × the ~5° trim pitch) would load the wing chordwise by ~17 % of its
/// weight and move the tips by millimetres.
#[test]
fn body_axis_slide_with_body_fixed_weight_keeps_the_trimmed_equilibrium() {
    let dir = scratch("sideslip_body");
    let study = "\
study: tiny_sideslip_body
kind: manoeuvre
wing: { stiffness_factor: 3.0, elements: 8 }
flight: { speed_mps: 25.0, trim_lift_n: 488.0, sideslip: true, sideslip_axis: body, gravity_frame: body }
aero: { chordwise_panels: 2, wake_chords: 10.0, wake: prescribed }
simulation: { duration_s: 1.0, fsi_tolerance: 1e-8 }
control: { aileron_deg: [[0.0, 0.0], [1.0, 0.0]] }
";
    let (lake, out) = run(&dir, study);
    assert_ok(&lake, &out);
    let ts = table(&lake, Table::Timeseries).sort(["step"], Default::default()).unwrap();
    let max_abs = |c: &str| f64s(&ts, c).iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    let drift = |c: &str| {
        let v = f64s(&ts, c);
        v.iter().fold(0.0_f64, |a, x| a.max((x - v[0]).abs()))
    };
    let (roll, slide) = (max_abs("roll_deg"), max_abs("sideslip_velocity_mps"));
    let tips = ["tip_right_x_m", "tip_right_y_m", "tip_right_z_m", "tip_left_z_m"].map(drift);
    eprintln!("body-axis slide at rest: roll {roll:.1e} deg, slide {slide:.1e} m/s, tip drift {tips:?} m");
    assert!(roll < 1e-6 && slide < 1e-6);
    assert!(tips.iter().all(|d| *d < 1e-4), "tip drift {tips:?} m");
}

/// The flutter kind by eigenvalues
/// (docs/REFERENCES.md, "Flutter from the eigenvalues of the linearised step") on the same coarse case, speeds 31 and 32 m/s: the flutter speed within
/// 3 % of Patil's 32.21 m/s (issue 18's acceptance; tests/flutter_eigenvalues.rs measures
/// 31.49 m/s on a 1 m/s sweep), and the flutter mode as 8 beam snapshots over one cycle
/// whose opposite phases are mirror images about one equilibrium (z₀ + z₄ = z₂ + z₆ at
/// every node, 1e-9 m).
#[test]
fn flutter_study_by_eigenvalues_writes_the_flutter_mode() {
    let dir = scratch("flutter_eigenvalues");
    let (lake, out) = run(
        &dir,
        "study: tiny_flutter_eig\nkind: flutter\nwing: { support: cantilever, elements: 8 }\n\
         flight: { pitch_deg: 0.0, gravity: false }\naero: { chordwise_panels: 4, wake_chords: 30.0 }\n\
         flutter: { speed_min_mps: 31.0, speed_max_mps: 32.0, speed_step_mps: 1.0, method: eigenvalues }\n",
    );
    assert_ok(&lake, &out);
    let m = metrics(&lake);
    let u = m["flutter_speed_mps"];
    println!("eigenvalue flutter {u} m/s, {} Hz", m["flutter_freq_hz"]);
    assert!((u / 32.21 - 1.0).abs() < 0.03, "flutter speed {u}");
    let snaps = table(&lake, Table::BeamSnapshots);
    let steps = i64s(&snaps, "step");
    let nodes = steps.iter().filter(|&&k| k == 0).count();
    assert_eq!(steps.len(), 8 * nodes, "8 snapshots of {nodes} nodes");
    let (z, node) = (f64s(&snaps, "z_m"), i64s(&snaps, "node"));
    let at = |k: i64| -> Vec<f64> {
        let mut rows: Vec<(i64, f64)> = steps
            .iter()
            .zip(&node)
            .zip(&z)
            .filter(|((s, _), _)| **s == k)
            .map(|((_, n), z)| (*n, *z))
            .collect();
        rows.sort_by_key(|r| r.0);
        rows.into_iter().map(|r| r.1).collect()
    };
    let (z0, z4, z2, z6) = (at(0), at(4), at(2), at(6));
    let mean_gap = z0
        .iter()
        .zip(&z4)
        .zip(z2.iter().zip(&z6))
        .map(|((a, b), (c, d))| ((a + b) - (c + d)).abs())
        .fold(0.0, f64::max);
    assert!(mean_gap < 1e-9, "half a cycle apart about the same equilibrium: {mean_gap:e}");
}

/// The flutter kind end to end (docs/REFERENCES.md, "Patil linear flutter of the HALE wing";
/// issue 5): Patil's linear case (0°
/// pitch, no gravity) on the coarse cantilever (8 elements per semi-span, the symmetric full
/// span of 16), 4 chordwise panels, wake 30 chords, speeds 28 and 32 m/s. Patil: 32.21 m/s,
/// 3.60 Hz; tolerance 6 % (as tests/aeroelastic_flutter.rs; measured 31.28 m/s, 3.72 Hz).
/// V-g-f rows for both speeds, the metrics consistent with the rows.
#[test]
fn flutter_study_finds_the_linear_flutter_speed() {
    let dir = scratch("flutter");
    let (lake, out) = run(
        &dir,
        "study: tiny_flutter\nkind: flutter\nwing: { support: cantilever, elements: 8 }\n\
         flight: { pitch_deg: 0.0, gravity: false }\naero: { chordwise_panels: 4, wake_chords: 30.0 }\n\
         flutter: { speed_min_mps: 28.0, speed_max_mps: 32.0, speed_step_mps: 4.0 }\n",
    );
    assert_ok(&lake, &out);
    let m = metrics(&lake);
    let (u, f) = (m["flutter_speed_mps"], m["flutter_freq_hz"]);
    println!("flutter {u} m/s, {f} Hz");
    assert!((u / 32.21 - 1.0).abs() < 0.06, "flutter speed {u}");
    assert!((f / 3.5985 - 1.0).abs() < 0.06, "flutter frequency {f}");
    assert!(!m.contains_key("divergence_speed_mps"));
    assert_eq!(m["speeds_analysed"], 2.0);
    let modes = table(&lake, Table::Modes);
    let speeds: std::collections::BTreeSet<i64> =
        f64s(&modes, "speed_mps").iter().map(|v| v.round() as i64).collect();
    assert_eq!(speeds.into_iter().collect::<Vec<_>>(), [28, 32]);
    let (zeta, freq) = (f64s(&modes, "damping_ratio"), f64s(&modes, "freq_hz"));
    let unstable = zeta.iter().zip(&freq).any(|(z, f)| *z < 0.0 && (3.0..4.5).contains(f));
    assert!(unstable, "a growing root near the flutter frequency at 32 m/s");
}
