//! The `optimal_control` analysis end to end, through a study file and the built binary, on a
//! coarse hinged wing (8 elements, 2 chordwise panels, prescribed wake of 5 chords, 2 s,
//! N_τ = 4 cubic: 5 design variables).
//!
//! What is checked (each can fail):
//! - the zero initial guess makes no side force, so the eq. (10) cost starts at 1 (to 1e-6);
//! - the SQP lowers it (the merit function is the cost here: the linear limits hold at every
//!   iterate) and by at least half within 3 iterations;
//! - the iterates table has one row per iteration, 0 the start, with N_c = 6 coefficients and
//!   u_0 = 0, and `n_simulations` grows by one gradient (5 simulations) plus at least one
//!   line-search trial per iteration; the `simulations` metric adds the recording run;
//! - the recorded optimal manoeuvre reproduces `final_cost` when eq. (10) is evaluated from
//!   its timeseries (trapezoidal rule, independent of the library's code) to 1e-9;
//! - its aileron history is antisymmetric, starts at zero and meets |β| ≤ 10.5° and
//!   |β̇| ≤ 15°/s to 1 % (the limits are sampled 16 times per knot interval);
//! - gradient runs resumed from checkpoints (`marched_step_fraction` below 0.95);
//! - the last iterate's coefficients, run as a `manoeuvre` with `control.bspline`, give the
//!   optimal history's side force to 1e-6 N, and as `initial_guess.coefficients_deg` start a
//!   new optimisation at the final cost (1e-9) that the SQP does not raise.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use flexwing::lake::Table;
use flexwing::lake::read::{collect, scan};
use polars::prelude::*;

const BIN: &str = env!("CARGO_BIN_EXE_flexwing");

const STUDY: &str = "\
study: oc_tiny
kind: optimal_control
wing: { preset: hale, support: hinge, stiffness_factor: 3.0, elements: 8,
        aileron: { span_start: 0.5, span_end: 1.0, chord_fraction: 0.25 } }
flight: { speed_mps: 25.0, altitude_m: 20000.0, trim_lift_n: 488.0 }
aero: { chordwise_panels: 2, wake_chords: 5.0, wake: prescribed }
simulation: { duration_s: 2.0, snapshot_every_steps: 50 }
optimal:
  cost: target_side_force
  target_side_force_ratio: 0.2
  t_v_fraction: 0.5
  control_points: 4
  spline_order: 3
  max_aileron_deg: 10.5
  max_rate_deg_s: 15.0
  max_iterations: 3
  gradient: { method: forward, step: 0.001 }
";

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("optimal_control").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The built binary with `args`, outside any shard environment.
fn flexwing(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("JOB_COMPLETION_INDEX")
        .output()
        .unwrap()
}

/// `flexwing validate` on `text` written to `file`: exit code 2, stderr and stdout.
fn invalid(file: &Path, text: &str) -> String {
    std::fs::write(file, text).unwrap();
    let out = flexwing(&["validate", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    String::from_utf8_lossy(&out.stderr).to_string() + &String::from_utf8_lossy(&out.stdout)
}

fn column(df: &DataFrame, c: &str) -> Vec<f64> {
    let s = df.column(c).unwrap().cast(&DataType::Float64).unwrap();
    let ca = s.f64().unwrap().clone();
    (0..ca.len()).map(|i| ca.get(i).unwrap()).collect()
}

fn metric(df: &DataFrame, name: &str) -> f64 {
    let names = df.column("name").unwrap().str().unwrap().clone();
    let values = column(df, "value");
    let i =
        (0..names.len()).find(|i| names.get(*i) == Some(name)).unwrap_or_else(|| panic!("no metric {name}"));
    values[i]
}

#[test]
fn optimal_roll_lowers_the_cost_within_the_limits() {
    let dir = scratch("tiny");
    let file = dir.join("study.yaml");
    std::fs::write(&file, STUDY).unwrap();
    let lake = dir.join("lake");
    let out = flexwing(&["run", file.to_str().unwrap(), "--out", lake.to_str().unwrap(), "--jobs", "1"]);
    let runs = collect(scan(&lake, Table::Runs).unwrap()).unwrap();
    let status = runs.column("status").unwrap().str().unwrap().get(0).unwrap().to_owned();
    assert!(
        status == "ok" || status == "max_iterations",
        "status {status}: {:?}\n{}",
        runs.column("error").unwrap().str().unwrap().get(0),
        String::from_utf8_lossy(&out.stderr)
    );
    let m = collect(scan(&lake, Table::Metrics).unwrap()).unwrap();
    let it = collect(scan(&lake, Table::Iterates).unwrap().sort(["iteration"], Default::default())).unwrap();
    let (initial, last) = (metric(&m, "initial_cost"), metric(&m, "final_cost"));
    let iterations = metric(&m, "iterations") as usize;
    println!("cost {initial:.6} -> {last:.6} in {iterations} iterations");
    assert!((initial - 1.0).abs() < 1e-6, "no deflection, no side force: cost 1, got {initial}");
    assert!(last < 0.5 * initial, "cost {initial} -> {last}");
    // One row per iteration, costs non-increasing.
    let k = column(&it, "iteration");
    assert_eq!(k, (0..=iterations).map(|i| i as f64).collect::<Vec<_>>());
    let cost = column(&it, "cost");
    assert!(cost.windows(2).all(|w| w[1] <= w[0] + 1e-12), "{cost:?}");
    assert!((cost[iterations] - last).abs() < 1e-15);
    // Without a terminal, each iteration is a log line (batch logs show long tasks advance).
    let log = String::from_utf8_lossy(&out.stderr);
    for (i, c) in cost.iter().enumerate() {
        let line = format!("iteration {i}: cost {c:.5}");
        assert!(log.contains(&line), "`{line}` missing from the log:\n{log}");
    }
    let n_var = 5.0;
    let sims = column(&it, "n_simulations");
    assert_eq!(sims[0], 1.0 + n_var, "the start and one forward-difference gradient");
    for w in sims.windows(2) {
        let d = w[1] - w[0];
        assert!(d >= n_var + 1.0 && d <= n_var + 21.0, "simulations per iteration {d}");
    }
    assert_eq!(metric(&m, "simulations"), sims[iterations] + 1.0, "plus the recording run");
    let x = it.column("x").unwrap().list().unwrap().clone();
    for i in 0..x.len() {
        let row = x.get_as_series(i).unwrap();
        let row: Vec<f64> = row.f64().unwrap().into_no_null_iter().collect();
        assert_eq!(row.len(), 6, "N_c = N_τ + p − 1");
        assert_eq!(row[0], 0.0, "β(0) = 0");
    }
    // The optimal manoeuvre: eq. (10) from its timeseries, and the limits.
    let ts = collect(scan(&lake, Table::Timeseries).unwrap().sort(["step"], Default::default())).unwrap();
    let (t, fx, fz) = (column(&ts, "t_s"), column(&ts, "fx_n"), column(&ts, "fz_n"));
    let (right, left) = (column(&ts, "aileron_right_deg"), column(&ts, "aileron_left_deg"));
    let target = 0.2 * fz[0];
    let e: Vec<f64> = fx.iter().map(|f| (-f / target - 1.0).abs()).collect();
    let (t_v, t_end) = (1.0, 2.0);
    let mut integral = 0.0;
    for i in 1..t.len() {
        if t[i - 1] >= t_v - 1e-9 && t[i] <= t_end + 1e-9 {
            integral += 0.5 * (e[i - 1] + e[i]) * (t[i] - t[i - 1]);
        }
    }
    let recomputed = integral / (t_end - t_v);
    assert!((recomputed - last).abs() < 1e-9, "timeseries cost {recomputed} vs final_cost {last}");
    assert!(right[0].abs() < 1e-12);
    assert!(right.iter().zip(&left).all(|(r, l)| (r + l).abs() < 1e-12), "β_L = −β_R");
    let amp = right.iter().map(|b| b.abs()).fold(0.0, f64::max);
    let rate = right
        .windows(2)
        .zip(t.windows(2))
        .map(|(b, s)| ((b[1] - b[0]) / (s[1] - s[0])).abs())
        .fold(0.0, f64::max);
    println!("max |β| {amp:.3}°, max |β̇| {rate:.3}°/s");
    assert!(amp <= 10.5 * 1.01 && rate <= 15.0 * 1.01);
    assert!(metric(&m, "max_constraint_violation") <= 0.01);
    // Gradient runs of u_4, u_5 (first knots 2/3 s, 4/3 s) resume from checkpoints.
    let marched = metric(&m, "marched_step_fraction");
    assert!(marched > 0.5 && marched < 0.95, "marched step fraction {marched}");
    // The last iterate's coefficients (deg, from the iterates table) rerun as a `manoeuvre`
    // with `control.bspline` reproduce the optimal history.
    let last_x = x.get_as_series(iterations).unwrap();
    let last_x: Vec<String> = last_x.f64().unwrap().into_no_null_iter().map(|v| format!("{v:e}")).collect();
    let rerun = STUDY
        .replace("study: oc_tiny\nkind: optimal_control", "study: oc_rerun\nkind: manoeuvre")
        .split("optimal:")
        .next()
        .unwrap()
        .to_owned()
        + &format!(
            "control:\n  bspline: {{ degree: 3, horizon_s: 2.0, coefficients_deg: [{}] }}\n",
            last_x.join(", ")
        );
    let rerun_file = dir.join("rerun.yaml");
    std::fs::write(&rerun_file, &rerun).unwrap();
    let rerun_lake = dir.join("rerun_lake");
    let out =
        flexwing(&["run", rerun_file.to_str().unwrap(), "--out", rerun_lake.to_str().unwrap(), "--quiet"]);
    assert!(out.status.success(), "{rerun}\n{}", String::from_utf8_lossy(&out.stderr));
    let ts2 =
        collect(scan(&rerun_lake, Table::Timeseries).unwrap().sort(["step"], Default::default())).unwrap();
    let (fx2, right2) = (column(&ts2, "fx_n"), column(&ts2, "aileron_right_deg"));
    assert_eq!(fx2.len(), fx.len());
    let worst = fx.iter().zip(&fx2).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let worst_beta = right.iter().zip(&right2).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    println!("rerun as a manoeuvre: max |ΔF_X| {worst:.2e} N, max |Δβ| {worst_beta:.2e}°");
    assert!(worst < 1e-6 && worst_beta < 1e-9, "ΔF_X {worst:e} N, Δβ {worst_beta:e}°");

    // The same coefficients as `initial_guess.coefficients_deg` start a new optimisation at
    // the optimum: its iteration 0 costs the final cost, and the SQP keeps it.
    let warm =
        STUDY.replace("study: oc_tiny", "study: oc_warm").replace("max_iterations: 3", "max_iterations: 1")
            + &format!("  initial_guess: {{ coefficients_deg: [{}] }}\n", last_x.join(", "));
    let warm_file = dir.join("warm.yaml");
    std::fs::write(&warm_file, &warm).unwrap();
    let warm_lake = dir.join("warm_lake");
    let out = flexwing(&[
        "run",
        warm_file.to_str().unwrap(),
        "--out",
        warm_lake.to_str().unwrap(),
        "--quiet",
        "--jobs",
        "1",
    ]);
    assert!(out.status.success(), "{warm}\n{}", String::from_utf8_lossy(&out.stderr));
    let it2 =
        collect(scan(&warm_lake, Table::Iterates).unwrap().sort(["iteration"], Default::default())).unwrap();
    let cost2 = column(&it2, "cost");
    println!("warm start: iteration 0 cost {:.9} (final {last:.9}), then {:?}", cost2[0], &cost2[1..]);
    assert!((cost2[0] - last).abs() < 1e-9, "warm start {} vs final {last}", cost2[0]);
    assert!(cost2.iter().all(|c| *c <= cost2[0] + 1e-12), "{cost2:?}");
}

#[test]
fn invalid_optimal_blocks_name_file_line_and_field() {
    let dir = scratch("invalid");
    let text = invalid(
        &dir.join("bad.yaml"),
        "study: bad\nkind: optimal_control\nwing: {}\nsimulation: { duration_s: 7.0 }\noptimal:\n  \
         t_v_fraction: 0.75\n  t_v_s: 3.0\n  t_s_s: 5.0\n  spline_order: 7\n  gradient: { step: 2.0 }\n  \
         initial_guess: { aileron_deg: [[0.0, 0.0], [1.0, 45.0]] }\n",
    );
    let text2 = invalid(
        &dir.join("bad_coefficients.yaml"),
        "study: bad\nkind: optimal_control\nwing: {}\noptimal:\n  control_points: 4\n  \
         initial_guess: { coefficients_deg: [1.0, 2.0, 40.0] }\n",
    );
    for expected in [
        "bad_coefficients.yaml:6:38: optimal.initial_guess.coefficients_deg: expected N_c = control_points + spline_order - 1 = 6 coefficients, found 3",
        "bad_coefficients.yaml:6:39: optimal.initial_guess.coefficients_deg[0]: expected 0 (the deflection starts at zero), found 1",
        "bad_coefficients.yaml:6:49: optimal.initial_guess.coefficients_deg[2]: expected a coefficient in [-30, 30] deg, found 40",
    ] {
        assert!(text2.contains(expected), "missing `{expected}` in:\n{text2}");
    }
    for expected in [
        "bad.yaml:7:10: optimal.t_v_s: expected either t_v_fraction or t_v_s, not both",
        "bad.yaml:8:10: optimal.t_s_s: expected T_v + T_s ≤ simulation.duration_s = 7 s, found 3 + 5 s",
        "bad.yaml:9:17: optimal.spline_order: expected an integer in [1, 5], found 7",
        "bad.yaml:10:21: optimal.gradient.step: expected a number in (0, 1), found 2",
        "bad.yaml:11:52: optimal.initial_guess.aileron_deg[1][1]: expected a deflection in [-30, 30] deg, found 45",
    ] {
        assert!(text.contains(expected), "missing `{expected}` in:\n{text}");
    }
}
