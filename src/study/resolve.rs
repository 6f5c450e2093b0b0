//! From text to tasks: parse (serde, exact), expand the sweep, validate every grid point, and
//! resolve defaults. All problems are collected with their file position before anything runs.

use std::path::{Path, PathBuf};

use indexmap::IndexMap;
use serde_json::Value;

use super::error::{Diagnostic, StudyError};
use super::locate::{FieldPath, Segment, locate};
use super::spec::*;
use super::task::{HALE_CHORD_M, ResolvedTask, TaskConfig};
use super::validate::{Usage, usage, validate};

/// A parsed, validated study and its tasks in plan order.
#[derive(Debug, Clone)]
pub struct Study {
    /// The study file (as given on the command line).
    pub file: PathBuf,
    /// Its text (stored in every Parquet footer).
    pub text: String,
    /// The parsed spec.
    pub spec: StudySpec,
    /// The tasks: product outermost (first path slowest), zip innermost. Grid points that
    /// resolve to the same task as an earlier one are planned once (see `repeats`).
    pub tasks: Vec<ResolvedTask>,
    /// The grid points dropped as repeats of an earlier task, in grid order.
    pub repeats: Vec<RepeatedPoint>,
}

/// A grid point whose resolved configuration equals that of an earlier task: its swept values
/// differ only in settings the task does not use (e.g. `flight.sideslip_axis` without
/// side-slip), so it is the same task and runs once.
#[derive(Debug, Clone, PartialEq)]
pub struct RepeatedPoint {
    /// The swept values of the dropped grid point, as [`ResolvedTask::label`].
    pub label: String,
    /// The plan index of the task it repeats.
    pub same_as: usize,
}

/// Paths that identify the study rather than a task; they cannot be swept.
const UNSWEEPABLE: [&str; 4] = ["study", "kind", "description", "sweep"];

/// Read and resolve a study file.
pub fn load(file: &Path) -> Result<Study, StudyError> {
    let text =
        std::fs::read_to_string(file).map_err(|source| StudyError::Read { path: file.to_owned(), source })?;
    from_text(file, &text)
}

/// Resolve a study from its text; `file` is only used in diagnostics.
pub fn from_text(file: &Path, text: &str) -> Result<Study, StudyError> {
    let diag = |path: FieldPath, position, message: String| Diagnostic {
        file: file.to_owned(),
        position,
        path,
        message,
    };
    // 1. Exact parse: syntax, types, unknown fields. yaml_serde gives the position.
    let spec: StudySpec = match serde_yaml::from_str(text) {
        Ok(s) => s,
        Err(err) => {
            let position =
                err.location().map(|l| super::locate::Position { line: l.line(), column: l.column() });
            let (path, message) = split_yaml_message(&err.to_string());
            return Err(StudyError::Invalid { diagnostics: vec![diag(path, position, message)] });
        }
    };
    let doc: Value = serde_yaml::from_str(text).map_err(|e| StudyError::Invalid {
        diagnostics: vec![diag(FieldPath::root(), None, e.to_string())],
    })?;

    // 2. The sweep itself: paths, list lengths, each value's type.
    let mut diagnostics: Vec<Diagnostic> = Vec::new();
    macro_rules! push {
        ($path:expr, $at:expr, $message:expr $(,)?) => {{
            let d = diag($path, locate(text, $at), $message);
            if !diagnostics.contains(&d) {
                diagnostics.push(d);
            }
        }};
    }
    let schema = serde_json::to_value(schemars::schema_for!(StudySpec)).unwrap_or(Value::Null);
    let mut axes: Vec<Axis> = Vec::new();
    let zip_len = spec.sweep.zip.values().next().map(Vec::len);
    for (group, entries) in [("product", &spec.sweep.product), ("zip", &spec.sweep.zip)] {
        for (key, values) in entries {
            let at = FieldPath::dotted("sweep").key(group).key(key);
            let target = FieldPath::dotted(key);
            if let Some(first) = UNSWEEPABLE.iter().find(|u| key == *u || key.starts_with(&format!("{u}."))) {
                push!(at.clone(), &at, format!("`{first}` identifies the study and cannot be swept"));
                continue;
            }
            if let Err(msg) = schema_has_path(&schema, key) {
                push!(at.clone(), &at, msg);
                continue;
            }
            if group == "zip" && spec.sweep.product.contains_key(key) {
                push!(
                    at.clone(),
                    &at,
                    format!("`{key}` is swept in both sweep.product and sweep.zip; keep one")
                );
                continue;
            }
            if values.is_empty() {
                push!(at.clone(), &at, "expected a non-empty list of values".to_owned());
                continue;
            }
            if group == "zip"
                && let Some(n) = zip_len.filter(|n| *n != values.len())
            {
                let first = spec.sweep.zip.keys().next().map(String::as_str).unwrap_or("");
                push!(
                    at.clone(),
                    &at,
                    format!(
                        "expected {n} values (zip lists vary together, like `{first}`), found {}",
                        values.len()
                    ),
                );
                continue;
            }
            let mut ok = true;
            for (i, v) in values.iter().enumerate() {
                let mut d = doc.clone();
                if let Err(msg) = set_path(&mut d, key, v.clone()) {
                    push!(at.clone(), &at, msg);
                    ok = false;
                    break;
                }
                if let Err(e) = serde_json::from_value::<StudySpec>(d) {
                    push!(at.index(i), &at.index(i), format!("value {v} for `{key}`: {e}"));
                    ok = false;
                }
            }
            if ok {
                axes.push(Axis { group, key: key.clone(), target, at, values: values.clone() });
            }
        }
    }
    if !diagnostics.is_empty() {
        return Err(StudyError::Invalid { diagnostics: sorted(diagnostics) });
    }

    // 3. Every grid point: apply, parse, validate, resolve.
    let mut tasks = Vec::new();
    for (index, point) in grid(&axes).into_iter().enumerate() {
        let mut d = doc.clone();
        let mut sweep = IndexMap::new();
        for &(axis, i) in &point {
            let a = &axes[axis];
            // Checked above: the path exists and the value has the right type.
            let _ = set_path(&mut d, &a.key, a.values[i].clone());
            sweep.insert(a.key.clone(), a.values[i].clone());
        }
        let spec_i: StudySpec = match serde_json::from_value(d) {
            Ok(s) => s,
            Err(e) => {
                push!(
                    FieldPath::dotted("sweep"),
                    &FieldPath::dotted("sweep"),
                    format!("grid point {index}: {e}")
                );
                continue;
            }
        };
        let issues = validate(&spec_i);
        for issue in issues.0 {
            // A swept field points at its value in the sweep list.
            let from_sweep = point.iter().find(|(axis, _)| issue.path.starts_with(&axes[*axis].target));
            match from_sweep {
                Some(&(axis, i)) => {
                    let a = &axes[axis];
                    let at = a.at.index(i);
                    push!(
                        issue.path.clone(),
                        &at,
                        format!("{} (value {} from sweep.{})", issue.message, a.values[i], a.group)
                    );
                }
                // A section or mapping created by a sweep points at that sweep entry.
                None => match axes.iter().find(|a| a.target.starts_with(&issue.path)) {
                    Some(a) => push!(
                        issue.path.clone(),
                        &a.at,
                        format!("{} (set by sweep.{})", issue.message, a.group)
                    ),
                    None => push!(issue.path.clone(), &issue.path, issue.message),
                },
            }
        }
        let config = resolve(&spec_i);
        tasks.push(ResolvedTask { id: config.task_id(), index, sweep, config });
    }
    if !diagnostics.is_empty() {
        return Err(StudyError::Invalid { diagnostics: sorted(diagnostics) });
    }
    let (tasks, repeats) = merge_repeats(tasks);
    Ok(Study { file: file.to_owned(), text: text.to_owned(), spec, tasks, repeats })
}

/// Keep the first task of each id, renumbered in plan order; report the others.
fn merge_repeats(all: Vec<ResolvedTask>) -> (Vec<ResolvedTask>, Vec<RepeatedPoint>) {
    let mut tasks: Vec<ResolvedTask> = Vec::with_capacity(all.len());
    let mut repeats = Vec::new();
    let mut first: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for mut t in all {
        match first.get(&t.id) {
            Some(&index) => repeats.push(RepeatedPoint { label: t.label(), same_as: index }),
            None => {
                t.index = tasks.len();
                first.insert(t.id.clone(), t.index);
                tasks.push(t);
            }
        }
    }
    (tasks, repeats)
}

/// One swept path.
struct Axis {
    group: &'static str,
    key: String,
    target: FieldPath,
    at: FieldPath,
    values: Vec<Value>,
}

/// The grid points as (axis, value index) lists: product axes nested (first outermost), the
/// zip axes advancing together innermost.
fn grid(axes: &[Axis]) -> Vec<Vec<(usize, usize)>> {
    let mut points: Vec<Vec<(usize, usize)>> = vec![Vec::new()];
    for (ai, a) in axes.iter().enumerate().filter(|(_, a)| a.group == "product") {
        points = points
            .into_iter()
            .flat_map(|p| {
                (0..a.values.len()).map(move |i| {
                    let mut q = p.clone();
                    q.push((ai, i));
                    q
                })
            })
            .collect();
    }
    let zip: Vec<usize> = axes.iter().enumerate().filter(|(_, a)| a.group == "zip").map(|(i, _)| i).collect();
    if let Some(&z0) = zip.first() {
        let n = axes[z0].values.len();
        points = points
            .into_iter()
            .flat_map(|p| {
                let zip = zip.clone();
                (0..n).map(move |i| {
                    let mut q = p.clone();
                    q.extend(zip.iter().map(|&a| (a, i)));
                    q
                })
            })
            .collect();
    }
    points
}

/// Fill defaults, drop the sections the kind does not use.
pub fn resolve(spec: &StudySpec) -> TaskConfig {
    fn take<T: Clone + Default>(kind: AnalysisKind, section: &str, given: &Option<T>) -> Option<T> {
        match usage(kind, section) {
            Usage::Unused => None,
            _ => Some(given.clone().unwrap_or_default()),
        }
    }
    let k = spec.kind;
    let mut flight = take(k, "flight", &spec.flight);
    if let Some(f) = flight.as_mut()
        && f.trim_lift_n.is_none()
        && f.pitch_deg.is_none()
    {
        f.pitch_deg = Some(0.0);
    }
    if let Some(f) = flight.as_mut() {
        // Settings that do nothing for this task take their defaults, so that they do not
        // change its id (and a sweep over them does not plan the same task twice).
        if !f.sideslip {
            f.sideslip_axis = SlideAxis::default();
        }
        if !f.gravity || !matches!(k, AnalysisKind::Manoeuvre | AnalysisKind::OptimalControl) {
            f.gravity_frame = GravitySpec::default();
        }
    }
    let aero = take(k, "aero", &spec.aero);
    let mut simulation = take(k, "simulation", &spec.simulation);
    if let Some(s) = simulation.as_mut()
        && s.dt_s.is_none()
    {
        let chord = spec.wing.chord_m.unwrap_or(HALE_CHORD_M);
        let panels = aero.as_ref().map_or(4, |a| a.chordwise_panels) as f64;
        let speed = flight.as_ref().map_or(25.0, |f| f.speed_mps);
        s.dt_s = Some(chord / (panels * speed));
    }
    TaskConfig {
        study: spec.study.clone(),
        kind: k,
        wing: spec.wing.clone(),
        flight,
        aero,
        simulation,
        control: take(k, "control", &spec.control),
        loads: take(k, "loads", &spec.loads),
        modal: take(k, "modal", &spec.modal),
        flutter: take(k, "flutter", &spec.flutter),
        optimal: take(k, "optimal", &spec.optimal),
        newton: take(k, "newton", &spec.newton),
    }
}

/// Set the dotted `path` of a JSON document, creating missing mappings.
fn set_path(doc: &mut Value, path: &str, value: Value) -> Result<(), String> {
    let mut node = doc;
    let keys: Vec<&str> = path.split('.').collect();
    for (i, key) in keys.iter().enumerate() {
        if node.is_null() {
            *node = Value::Object(Default::default());
        }
        let Value::Object(map) = node else {
            return Err(format!("`{}` is not a mapping, so `{path}` cannot be set", keys[..i].join(".")));
        };
        if i + 1 == keys.len() {
            map.insert((*key).to_owned(), value);
            return Ok(());
        }
        node = map.entry((*key).to_owned()).or_insert(Value::Null);
    }
    Ok(())
}

/// Whether the dotted `path` names a field of the study file, by the generated JSON Schema.
fn schema_has_path(schema: &Value, path: &str) -> Result<(), String> {
    let mut node = schema;
    let mut walked = Vec::new();
    for key in path.split('.') {
        match field(schema, node, key) {
            Some(next) => node = next,
            None => {
                let within = if walked.is_empty() {
                    "the study file".to_owned()
                } else {
                    format!("`{}`", walked.join("."))
                };
                return Err(format!(
                    "`{path}` is not a field of the study file: {within} has no field `{key}`"
                ));
            }
        }
        walked.push(key);
    }
    Ok(())
}

fn field<'a>(root: &'a Value, node: &'a Value, key: &str) -> Option<&'a Value> {
    if let Some(r) = node.get("$ref").and_then(Value::as_str) {
        let name = r.rsplit('/').next()?;
        return field(root, root.get("$defs")?.get(name)?, key);
    }
    if let Some(p) = node.get("properties").and_then(|p| p.get(key)) {
        return Some(p);
    }
    for alt in ["anyOf", "oneOf", "allOf"] {
        if let Some(list) = node.get(alt).and_then(Value::as_array)
            && let Some(found) = list.iter().find_map(|n| field(root, n, key))
        {
            return Some(found);
        }
    }
    None
}

/// yaml_serde renders "path: message at line L column C"; split off the path and position.
fn split_yaml_message(full: &str) -> (FieldPath, String) {
    let msg = match full.rfind(" at line ") {
        Some(i) if full[i..].contains(" column ") => &full[..i],
        _ => full,
    };
    if let Some((head, tail)) = msg.split_once(": ")
        && !head.is_empty()
        && !head.contains(' ')
        && !head.contains('`')
    {
        return (parse_yaml_path(head), tail.to_owned());
    }
    (FieldPath::root(), msg.to_owned())
}

fn parse_yaml_path(s: &str) -> FieldPath {
    let mut segs = Vec::new();
    for part in s.split('.') {
        let (key, rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            segs.push(Segment::Key(key.to_owned()));
        }
        for idx in rest.split(['[', ']']).filter(|x| !x.is_empty()) {
            if let Ok(n) = idx.parse() {
                segs.push(Segment::Index(n));
            }
        }
    }
    FieldPath(segs)
}

fn sorted(mut d: Vec<Diagnostic>) -> Vec<Diagnostic> {
    d.sort_by_key(|x| x.position.map_or((usize::MAX, usize::MAX), |p| (p.line, p.column)));
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    const SWEPT_AXIS: &str = "study: repeats
kind: manoeuvre
wing: { preset: hale, support: hinge }
control: { aileron_deg: [[0.0, 0.0], [1.0, 5.0]] }
sweep:
  product:
    flight.sideslip: [false, true]
    flight.sideslip_axis: [ground, body]
";

    #[test]
    fn grid_points_differing_in_unused_settings_are_one_task() {
        let study = from_text(Path::new("repeats.yaml"), SWEPT_AXIS).unwrap();
        // Without side-slip the slide axis does nothing: (false, body) is (false, ground).
        assert_eq!(study.tasks.len(), 3);
        assert_eq!(study.tasks.iter().map(|t| t.index).collect::<Vec<_>>(), [0, 1, 2]);
        let flights: Vec<_> = study.tasks.iter().map(|t| t.config.flight.clone().unwrap()).collect();
        assert!(!flights[0].sideslip && flights[0].sideslip_axis == SlideAxis::Ground);
        assert!(flights[1].sideslip && flights[1].sideslip_axis == SlideAxis::Ground);
        assert!(flights[2].sideslip && flights[2].sideslip_axis == SlideAxis::Body);
        assert_eq!(study.repeats.len(), 1);
        assert_eq!(study.repeats[0].same_as, 0);
        assert!(
            study.repeats[0].label.contains("flight.sideslip_axis=\"body\""),
            "{}",
            study.repeats[0].label
        );
    }

    #[test]
    fn the_weight_frame_of_a_static_kind_does_not_change_its_id() {
        let text = |frame: &str| {
            format!(
                "study: frame\nkind: static_aeroelastic\nwing: {{ preset: hale }}\nflight: {{ gravity_frame: {frame} }}\n"
            )
        };
        let id = |frame: &str| from_text(Path::new("frame.yaml"), &text(frame)).unwrap().tasks[0].id.clone();
        assert_eq!(id("body"), id("ground"));
        let with_gravity = |frame: &str| {
            let t = format!(
                "study: frame\nkind: manoeuvre\nwing: {{ preset: hale, support: hinge }}\nflight: {{ gravity_frame: {frame} }}\ncontrol: {{ aileron_deg: [[0.0, 0.0], [1.0, 5.0]] }}\n"
            );
            from_text(Path::new("frame.yaml"), &t).unwrap().tasks[0].id.clone()
        };
        assert_ne!(with_gravity("body"), with_gravity("ground"), "a manoeuvre uses the weight's frame");
    }
}
