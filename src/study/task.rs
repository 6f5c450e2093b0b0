//! Resolved tasks: one point of the grid with every default filled in, and its content-hash id.

use indexmap::IndexMap;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::spec::*;

/// Version of the numerics that produced a result; part of every task id, so that results of
/// another solver version are not mistaken for this one's (`plan --explain` reports them stale).
pub const SOLVER_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Chord of the `hale` preset, m (paper Table 1); used for the default time step.
pub const HALE_CHORD_M: f64 = 1.0;

/// Everything that defines a task's result: the study file at one grid point, defaults filled
/// in, sections the kind does not use removed. Its canonical JSON is `config_json` in the
/// runs table and, with [`SOLVER_VERSION`], the input of the task id.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskConfig {
    /// Study name (hive partition).
    pub study: String,
    /// Analysis kind.
    pub kind: AnalysisKind,
    /// The wing.
    pub wing: WingSpec,
    /// Flight condition; `pitch_deg` filled (0) when neither it nor `trim_lift_n` is given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flight: Option<FlightSpec>,
    /// Vortex lattice.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aero: Option<AeroSpec>,
    /// Time marching; `dt_s` filled with chord / (chordwise_panels · speed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulation: Option<SimulationSpec>,
    /// Aileron input.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<ControlSpec>,
    /// Tip loads.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loads: Option<LoadsSpec>,
    /// Modal settings.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modal: Option<ModalSpec>,
    /// Flutter speed sweep.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flutter: Option<FlutterSpec>,
    /// Optimal control problem.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimal: Option<OptimalSpec>,
    /// Newton iteration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub newton: Option<crate::beam::NewtonSettings>,
}

impl TaskConfig {
    /// Canonical JSON: keys sorted at every level, no whitespace, shortest float repr.
    pub fn canonical_json(&self) -> String {
        let value = serde_json::to_value(self).unwrap_or(serde_json::Value::Null);
        let mut out = String::new();
        write_canonical(&value, &mut out);
        out
    }

    /// The task id: the first 16 hex digits of SHA-256(canonical JSON, '\n', solver version).
    pub fn task_id(&self) -> String {
        let mut h = Sha256::new();
        h.update(self.canonical_json().as_bytes());
        h.update(b"\n");
        h.update(SOLVER_VERSION.as_bytes());
        let digest = h.finalize();
        digest.iter().take(8).map(|b| format!("{b:02x}")).collect()
    }
}

/// One planned task.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResolvedTask {
    /// Content hash, see [`TaskConfig::task_id`]; names the task's Parquet parts.
    pub id: String,
    /// Position in the plan (product outermost, zip innermost); not part of the id.
    pub index: usize,
    /// The swept values of this task, by dotted path, in sweep order.
    pub sweep: IndexMap<String, serde_json::Value>,
    /// The resolved configuration.
    pub config: TaskConfig,
}

impl ResolvedTask {
    /// Short human label: the swept values, e.g. `wing.stiffness_factor=1.5 flight.sideslip=true`.
    pub fn label(&self) -> String {
        if self.sweep.is_empty() {
            return "(no sweep)".to_owned();
        }
        self.sweep.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(" ")
    }
}

fn write_canonical(v: &serde_json::Value, out: &mut String) {
    use serde_json::Value;
    match v {
        Value::Object(map) => {
            let mut keys: Vec<&String> = map.keys().collect();
            keys.sort();
            out.push('{');
            for (i, k) in keys.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String((*k).clone()).to_string());
                out.push(':');
                write_canonical(&map[*k], out);
            }
            out.push('}');
        }
        Value::Array(items) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_canonical(item, out);
            }
            out.push(']');
        }
        other => out.push_str(&other.to_string()),
    }
}
