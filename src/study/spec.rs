//! The study file, exactly as written: one struct per section, serde defaults, a doc comment
//! per field (meaning, unit, default). The JSON Schema (`schemas/study.schema.json`) is
//! generated from these structs; semantic checks live in [`super::validate`].

use indexmap::IndexMap;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

pub use super::wing_spec::{
    PlanformSpec, PointMassSpec, PropertiesSpec, PropertyLaw, PropertyValue, StationsSpec, SurfaceInputSpec,
    SurfaceSpec,
};
pub use crate::aeroelastic::AileronLayout;
pub use crate::beam::StaticLoads;
pub use crate::wing::{SlideAxis, Support};

/// Declares a struct holding the sections of a study file (`wing` … `newton`) between the
/// fields `head` and `tail`: the study file ([`StudySpec`]) and the resolved task
/// ([`super::task::TaskConfig`]) share this one list of sections, their types and their serde
/// attributes.
macro_rules! with_study_sections {
    ($(#[$attr:meta])* pub struct $name:ident { $($head:tt)* } then { $($tail:tt)* }) => {
        $(#[$attr])*
        pub struct $name {
            $($head)*
            /// The wing: a preset or a custom beam. Required.
            pub wing: WingSpec,
            /// Flight condition (aerodynamic kinds). Default: all defaults of [`FlightSpec`]; a
            /// resolved task has `pitch_deg` 0 when neither it nor `trim_lift_n` is given.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub flight: Option<FlightSpec>,
            /// Vortex-lattice discretisation (aerodynamic kinds).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub aero: Option<AeroSpec>,
            /// Time marching (manoeuvre, optimal_control); a resolved task has `dt_s` filled with
            /// the convective step c / (M U).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub simulation: Option<SimulationSpec>,
            /// Prescribed aileron input (manoeuvre; optimal_control takes `optimal.initial_guess`).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub control: Option<ControlSpec>,
            /// Tip loads and weight (structural_static).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub loads: Option<StaticLoads>,
            /// Eigenvalue analysis settings (modal).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub modal: Option<ModalSpec>,
            /// Speed sweep of the stability analysis (flutter).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub flutter: Option<FlutterSpec>,
            /// Optimal control problem (optimal_control).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub optimal: Option<OptimalSpec>,
            /// The gust flown through (gust).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub gust: Option<super::gust_spec::GustSpec>,
            /// Structural Newton iteration (every kind that solves a nonlinear static problem):
            /// `crate::beam::NewtonSettings` itself.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub newton: Option<crate::beam::NewtonSettings>,
            $($tail)*
        }
    };
}
pub(crate) use with_study_sections;

with_study_sections! {
    /// A study: one analysis kind over a grid of parameters (see `studies/quickstart.yaml`).
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
    #[serde(deny_unknown_fields)]
    pub struct StudySpec {
        /// Study name; becomes the hive partition `study=<name>` of every table. A letter first,
        /// then letters, digits, `_` or `-`. Required.
        pub study: String,
        /// Free text shown by `flexwing plan`; not part of a task's identity. Default: empty.
        #[serde(default, skip_serializing_if = "String::is_empty")]
        pub description: String,
        /// The analysis every task of the study runs. Required.
        pub kind: AnalysisKind,
    } then {
        /// Parameter grid. Default: no sweep (a single task).
        #[serde(default, skip_serializing_if = "SweepSpec::is_empty")]
        pub sweep: SweepSpec,
    }
}

/// The analysis a task runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum AnalysisKind {
    /// Natural frequencies of the beam (no aerodynamics).
    Modal,
    /// Nonlinear static deflection of the beam under tip loads.
    StructuralStatic,
    /// Static aeroelastic equilibrium at a given pitch.
    StaticAeroelastic,
    /// Pitch attitude giving the requested lift.
    Trim,
    /// Aeroelastic eigenvalues over a speed range.
    Flutter,
    /// Time response to a prescribed aileron input.
    Manoeuvre,
    /// Aileron time history optimised by single shooting.
    OptimalControl,
    /// Time response to a gust: root loads, tip deflection and load factor.
    Gust,
}

impl AnalysisKind {
    /// The name used in the study file and in the `kind` column.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Modal => "modal",
            Self::StructuralStatic => "structural_static",
            Self::StaticAeroelastic => "static_aeroelastic",
            Self::Trim => "trim",
            Self::Flutter => "flutter",
            Self::Manoeuvre => "manoeuvre",
            Self::OptimalControl => "optimal_control",
            Self::Gust => "gust",
        }
    }
}

/// Wing presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum WingPreset {
    /// The paper's Table 1 wing (Patil HALE wing, 32 m span, 1 m chord).
    #[default]
    Hale,
    /// Properties given in the `wing` section (`semi_span_m`, `chord_m`, ...).
    Custom,
}

/// The wing: a preset (the HALE wing or a uniform custom wing), a parametric `planform`
/// with its `properties`, or a `stations` table; its support, discretisation, point masses
/// and aileron.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WingSpec {
    /// `hale` (paper Table 1) or `custom` (a uniform wing from the fields below). Not with
    /// `planform` or `stations`. Default: `hale` when neither `planform` nor `stations` is given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<WingPreset>,
    /// `hinge` (mid-span, roll only) or `cantilever` (semi-span clamped at its root). Default: `hinge`.
    #[serde(default)]
    pub support: Support,
    /// σ, dimensionless: GJ = σ·1e4 N m², EI flap = 2σ·1e4 N m² (hale); for a custom wing a factor
    /// on `gj_nm2` and `ei_flap_nm2`. Must be > 0. Default: 1.0.
    #[serde(default = "one")]
    pub stiffness_factor: f64,
    /// Extra factor on GJ, dimensionless. Must be > 0. Default: 1.0.
    #[serde(default = "one")]
    pub torsion_factor: f64,
    /// Quadratic beam elements on the modelled span (full span for `hinge`, semi-span for
    /// `cantilever`). At least 1; even for `hinge` (a node at mid-span). Default: 32.
    #[serde(default = "default_elements")]
    pub elements: usize,
    /// Aileron extent. Default: outer 25 % of each semi-span, last 25 % of the chord.
    #[serde(default)]
    pub aileron: AileronLayout,
    /// Point mass at the hinge, kg (≥ 0; only with `support: hinge`): the rest of the aircraft,
    /// carried by the side-slip translation (`flight.sideslip`). It has no offset and no rotary
    /// inertia, so it does not change the roll dynamics and, without side-slip, nothing at all.
    /// Default: 0 (the bare wing, 24 kg for the HALE preset).
    #[serde(default)]
    pub hinge_mass_kg: f64,
    /// Custom wing: semi-span, m (> 0). Only with `preset: custom`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub semi_span_m: Option<f64>,
    /// Custom wing: chord, m (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chord_m: Option<f64>,
    /// Custom wing: elastic axis, chord fraction from the leading edge (0..1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elastic_axis: Option<f64>,
    /// Custom wing: centre of mass, chord fraction from the leading edge (0..1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_axis: Option<f64>,
    /// Custom wing: mass per unit length, kg/m (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_per_length_kg_m: Option<f64>,
    /// Custom wing: torsional inertia per unit length, kg m (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_per_length_kg_m: Option<f64>,
    /// Custom wing: axial stiffness EA, N (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ea_n: Option<f64>,
    /// Custom wing: shear stiffness GA, N (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ga_n: Option<f64>,
    /// Custom wing: torsional stiffness GJ, N m² (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gj_nm2: Option<f64>,
    /// Custom wing: flapwise bending stiffness EI, N m² (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ei_flap_nm2: Option<f64>,
    /// Custom wing: chordwise bending stiffness EI, N m² (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ei_chord_nm2: Option<f64>,
    /// A parametric planform (semi-span, chords, sweep, dihedral, twist, axes), with
    /// `properties`. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planform: Option<PlanformSpec>,
    /// The section properties of `planform`, at root and tip. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub properties: Option<PropertiesSpec>,
    /// A station table (inline `rows` or a CSV/Parquet `file`) describing any wing. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stations: Option<StationsSpec>,
    /// Point masses by name (engines, stores, tip masses). Default: none.
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub point_masses: IndexMap<String, PointMassSpec>,
    /// Control surfaces by name, each mirrored on the port side; replaces `aileron` (write
    /// the aileron pair as a surface named `aileron`). Default: none (the `aileron` pair).
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub control_surfaces: IndexMap<String, SurfaceSpec>,
}

/// Flight condition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FlightSpec {
    /// Free-stream speed, m/s (> 0). Default: 25.0.
    #[serde(default = "default_speed")]
    pub speed_mps: f64,
    /// Altitude for the ISA density, m (0..86000). Default: 20000.0.
    #[serde(default = "default_altitude")]
    pub altitude_m: f64,
    /// Include gravity. Default: true.
    #[serde(default = "yes")]
    pub gravity: bool,
    /// Let the hinge translate spanwise (side-slip). Default: false.
    #[serde(default)]
    pub sideslip: bool,
    /// The axis the side-slipping hinge translates along: `ground` (the horizontal
    /// spanwise axis x_G) or `body` (the wing's own spanwise axis x_A, rolling with it, as
    /// in the paper's solver). Used only with `sideslip: true`. Default: ground.
    #[serde(default, skip_serializing_if = "is_default")]
    pub sideslip_axis: SlideAxis,
    /// The frame the weight is fixed in during time marching: `ground` (physical) or `body`
    /// (the weight keeps its trimmed direction in A and rolls with the wing, as the paper's
    /// SHARPy of 2015–16 applied it; see README "Side-slip"). Default: ground.
    #[serde(default, skip_serializing_if = "is_default")]
    pub gravity_frame: GravitySpec,
    /// Trim the pitch attitude for this total lift, N (> 0). Exclusive with `pitch_deg`;
    /// required by `trim`. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trim_lift_n: Option<f64>,
    /// Fixed pitch attitude, deg (−30..30). Exclusive with `trim_lift_n`. Default: 0 when
    /// neither is given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_deg: Option<f64>,
}

impl Default for FlightSpec {
    fn default() -> Self {
        Self {
            speed_mps: default_speed(),
            altitude_m: default_altitude(),
            gravity: true,
            sideslip: false,
            sideslip_axis: SlideAxis::Ground,
            gravity_frame: GravitySpec::Ground,
            trim_lift_n: None,
            pitch_deg: None,
        }
    }
}

/// The frame the weight is fixed in during time marching (`flight.gravity_frame`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum GravitySpec {
    /// Fixed in the ground frame G: the physical weight.
    #[default]
    Ground,
    /// Fixed in the body frame A at its trimmed direction.
    Body,
}

/// Wake model of the vortex lattice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum WakeModel {
    /// Wake vertices convected with the local velocity.
    #[default]
    Free,
    /// Wake convected with the free stream.
    Prescribed,
}

/// Vortex-lattice discretisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AeroSpec {
    /// Chordwise panels M (≥ 1). Default: 4.
    #[serde(default = "default_panels")]
    pub chordwise_panels: usize,
    /// Spanwise panels on the modelled span: the lattice has one station per beam node, so
    /// only two per beam element is accepted. Default: none = two per beam element.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spanwise_panels: Option<usize>,
    /// Wake length, chords (> 0). Default: 25.0.
    #[serde(default = "default_wake_chords")]
    pub wake_chords: f64,
    /// `free` or `prescribed`. Default: `free`.
    #[serde(default)]
    pub wake: WakeModel,
}

impl Default for AeroSpec {
    fn default() -> Self {
        Self { chordwise_panels: 4, spanwise_panels: None, wake_chords: 25.0, wake: WakeModel::Free }
    }
}

/// Time marching.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulated time, s (> 0). Default: 7.0.
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    /// Time step, s (> 0, < `duration_s`). Default: none = chord / (chordwise_panels · speed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_s: Option<f64>,
    /// Steps between beam snapshots written to `beam_snapshots` (0 = none). Default: 10.
    #[serde(default = "default_snapshot_every")]
    pub snapshot_every_steps: usize,
    /// Maximum fluid-structure sub-iterations per step (≥ 1; 1 = loose coupling). Default: 20
    /// (`aeroelastic::DynamicCouplingSettings`).
    #[serde(default = "default_fsi_iterations")]
    pub fsi_max_iterations: usize,
    /// Fluid-structure convergence tolerance on the relative change of the aerodynamic loads
    /// between sub-iterations, in (0, 1). Default: 1e-4 (`aeroelastic::DynamicCouplingSettings`).
    #[serde(default = "default_fsi_tolerance")]
    pub fsi_tolerance: f64,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        Self {
            duration_s: default_duration(),
            dt_s: None,
            snapshot_every_steps: default_snapshot_every(),
            fsi_max_iterations: default_fsi_iterations(),
            fsi_tolerance: default_fsi_tolerance(),
        }
    }
}

/// Prescribed control input: the aileron pair as a piecewise-linear table (`aileron_deg`) or
/// a B-spline (`bspline`), or a table per control surface (`surfaces`); exactly one of them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ControlSpec {
    /// Breakpoints (t_s, β_R in deg) of a piecewise-linear right aileron deflection;
    /// β_L = −β_R (antisymmetric). Times strictly increasing, |β| ≤ 30°. Default: none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub aileron_deg: Vec<[f64; 2]>,
    /// β_R(t) as a clamped uniform B-spline (the optimiser's parametrisation, paper eq. 7),
    /// β_L = −β_R. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bspline: Option<BSplineInputSpec>,
    /// A history per control surface of `wing.control_surfaces`, by name; surfaces not
    /// listed stay undeflected. Not with `aileron_deg` or `bspline`. Default: none.
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub surfaces: IndexMap<String, SurfaceInputSpec>,
    /// How β_L follows β_R for `aileron_deg` and `bspline`: `antisymmetric` (β_L = −β_R, a
    /// roll) or `symmetric` (β_L = β_R, e.g. the gust alleviation optimum rerun as a `gust`
    /// task). Default: antisymmetric.
    #[serde(default = "antisymmetric", skip_serializing_if = "is_antisymmetric")]
    pub pairing: crate::aeroelastic::Pairing,
}

impl Default for ControlSpec {
    fn default() -> Self {
        Self { aileron_deg: Vec::new(), bspline: None, surfaces: IndexMap::new(), pairing: antisymmetric() }
    }
}

/// A B-spline aileron history β_R(t) = Σ u_n φ_n(t) on [0, `horizon_s`], the end value held
/// after it: the `x` column of an `iterates` row (deg, u_0 first) reruns an optimiser iterate
/// as a `manoeuvre`, e.g. with the free wake.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BSplineInputSpec {
    /// Coefficients u_n (deg), N_c = N_τ + p − 1 of them (N_τ ≥ 2 control points), each
    /// within ±30°. Required.
    pub coefficients_deg: Vec<f64>,
    /// Polynomial degree p (the paper's spline order; 3 = cubic), 1 to 7. Default: 3.
    #[serde(default = "default_spline_order")]
    pub degree: usize,
    /// Horizon T of the knot vector (s, > 0). Required.
    pub horizon_s: f64,
}

/// Eigenvalue analysis settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ModalSpec {
    /// Number of lowest modes kept (≥ 1). Default: 10.
    #[serde(default = "default_modes")]
    pub modes: usize,
    /// `undeformed` or `static` (the static equilibrium under gravity, with `gravity: true`).
    /// Default: `undeformed`.
    #[serde(default = "undeformed")]
    pub about: crate::beam::ModalReference,
    /// Include gravity in the static reference state (with `about: static`). Default: false.
    #[serde(default)]
    pub gravity: bool,
}

impl ModalSpec {
    /// The solver's settings (`modes`, `about`); `gravity` selects the beam model.
    pub fn settings(&self) -> crate::beam::ModalSettings {
        crate::beam::ModalSettings { modes: self.modes, about: self.about }
    }
}

impl Default for ModalSpec {
    fn default() -> Self {
        Self { modes: default_modes(), about: undeformed(), gravity: false }
    }
}

/// Speed sweep of the aeroelastic stability analysis (kind `flutter`): the roots of the
/// wing about its static equilibrium at `flight.pitch_deg` (or the trim pitch) at each speed
/// `speed_min_mps + i · speed_step_mps` up to `speed_max_mps`.
/// Every default is the solver's (`FlutterSettings::default()`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct FlutterSpec {
    /// Lowest speed, m/s (> 0). Default: 10.0.
    pub speed_min_mps: f64,
    /// Highest speed, m/s (> `speed_min_mps`). Default: 40.0.
    pub speed_max_mps: f64,
    /// Step of the sweep, m/s (> 0, at most 10 000 speeds). Default: 1.0.
    pub speed_step_mps: f64,
    /// The flutter bracket of the sweep is bisected until it is this narrow, m/s (≥ 0; 0: no
    /// bisection, the crossing is interpolated in the sweep's bracket). Default: 0.0.
    pub refine_tolerance_mps: f64,
    /// Roots kept per speed, the largest amplitudes (≥ 1). Default: 10.
    pub modes: usize,
    /// How the roots are found: `identification` (free responses of the nonlinear model)
    /// or `eigenvalues` (the linearised coupled step). Default: identification.
    pub method: crate::aeroelastic::FlutterMethod,
    /// Structural modes spanning the beam in the eigenvalue method (≥ 1). Default: 12.
    pub basis_modes: usize,
}

impl Default for FlutterSpec {
    fn default() -> Self {
        let solver = crate::aeroelastic::FlutterSettings::default();
        Self {
            speed_min_mps: solver.speed_min_mps,
            speed_max_mps: solver.speed_max_mps,
            speed_step_mps: solver.speed_step_mps,
            refine_tolerance_mps: solver.refine_tolerance_mps,
            modes: solver.modes,
            method: solver.method,
            basis_modes: solver.basis_modes,
        }
    }
}

impl FlutterSpec {
    /// The solver's settings: the sweep, `modes` and the bisection tolerance from the study,
    /// the wake length from `aero.wake_chords`, the rest the solver's defaults.
    pub fn settings(&self, wake_chords: f64) -> crate::aeroelastic::FlutterSettings {
        crate::aeroelastic::FlutterSettings {
            speed_min_mps: self.speed_min_mps,
            speed_max_mps: self.speed_max_mps,
            speed_step_mps: self.speed_step_mps,
            refine_tolerance_mps: self.refine_tolerance_mps,
            modes: self.modes,
            method: self.method,
            basis_modes: self.basis_modes,
            wake_chords,
            ..crate::aeroelastic::FlutterSettings::default()
        }
    }
}

/// Cost functional of the optimal control problem (paper eqs. 10 and 11), on the side force
/// in the roll direction (−F_X for positive β_R), normalised by the initial lift.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum OptimalCost {
    /// Eq. (10): mean of |F_X / F_r − 1| over [T_v, T_v + T_s], F_r = `target_side_force_ratio`
    /// × initial lift.
    #[default]
    TargetSideForce,
    /// Eq. (11): maximise ∫ F_X over [0, T_v], then restore (κ ∫ |F_X| over [T_v, T_v + T_s]);
    /// minimised as [−∫_0^{T_v} F_X + κ ∫ |F_X|] / (L_0 T_v).
    MaxSideForceThenRestore,
    /// Gust load alleviation in the `gust` section's gust, with symmetric ailerons: the
    /// `bending_norm_order`-norm of the root bending increment over [0, T], normalised by the
    /// initial root bending moment, a smooth form of its peak (src/optimal/cost.rs).
    PeakRootBending,
}

/// The starting point of the optimisation: `zero`, `{ aileron_deg: [[t_s, deg], ...] }` or
/// `{ coefficients_deg: [u_0, ...] }`.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum InitialGuess {
    /// `zero`: all coefficients zero (no deflection), the paper's default.
    Named(NamedGuess),
    /// A piecewise-linear history fitted to the B-spline.
    Table(GuessTable),
    /// The B-spline coefficients themselves, e.g. an optimum of another fidelity.
    Coefficients(GuessCoefficients),
}

impl<'de> Deserialize<'de> for InitialGuess {
    /// Untagged, with an error message that says what is expected.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Name(String),
            Table(GuessTable),
            Coefficients(GuessCoefficients),
        }
        let expected =
            "expected `zero`, `{ aileron_deg: [[t_s, deg], ...] }` or `{ coefficients_deg: [deg, ...] }`";
        match Raw::deserialize(d) {
            Ok(Raw::Name(n)) if n == "zero" => Ok(Self::Named(NamedGuess::Zero)),
            Ok(Raw::Name(n)) => Err(serde::de::Error::custom(format!("{expected}, found `{n}`"))),
            Ok(Raw::Table(t)) => Ok(Self::Table(t)),
            Ok(Raw::Coefficients(c)) => Ok(Self::Coefficients(c)),
            Err(_) => Err(serde::de::Error::custom(format!(
                "{expected} (a map with the one field aileron_deg, a list of [time, deflection] pairs, \
                 or coefficients_deg, a list of numbers)"
            ))),
        }
    }
}

impl Default for InitialGuess {
    fn default() -> Self {
        Self::Named(NamedGuess::Zero)
    }
}

/// Initial guesses given by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum NamedGuess {
    /// All coefficients zero.
    #[default]
    Zero,
}

/// An initial guess as a history, fitted to the B-spline by least squares within the
/// amplitude and rate limits (β(0) = 0 imposed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GuessTable {
    /// Breakpoints (t_s, β_R in deg) of a piecewise-linear history; times strictly
    /// increasing, |β| ≤ 30°.
    pub aileron_deg: Vec<[f64; 2]>,
}

/// An initial guess as the N_c = N_τ + p − 1 B-spline coefficients, used as given (the SQP
/// restores the limits if they are not met).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GuessCoefficients {
    /// u_0 … u_{N_c − 1}, deg: the `x` column of an `iterates` row (the same basis:
    /// `control_points`, `spline_order` and the horizon). u_0 = 0 (β(0) = 0), |u| ≤ 30°.
    pub coefficients_deg: Vec<f64>,
}

/// Finite-difference gradients of the optimisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GradientSpec {
    /// `forward` (N_c − 1 simulations per gradient, the paper's choice) or `central` (twice
    /// as many, O(h²)). Default: `forward`.
    #[serde(default)]
    pub method: crate::optimal::GradientMethod,
    /// Relative step: h = step · max(β_max, |u_i|) on each coefficient u_i (> 0, < 1). Default:
    /// 1e-3 (h ≈ 0.01° for β_max = 10.5°; large enough against the noise that the FSI tolerance
    /// leaves in the cost, see BENCHMARKS.md "Optimal control").
    #[serde(default = "default_fd_step")]
    pub step: f64,
}

impl Default for GradientSpec {
    fn default() -> Self {
        Self { method: crate::optimal::GradientMethod::Forward, step: default_fd_step() }
    }
}

/// Optimal control problem and optimiser settings (paper Sec. II.B and III.C). The optimised
/// horizon T is `simulation.duration_s`; the aileron history is a clamped uniform B-spline
/// on [0, T] with β(0) = 0, β_L = −β_R.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OptimalSpec {
    /// Cost functional: `target_side_force` (eq. 10) or `max_side_force_then_restore`
    /// (eq. 11). Default: `target_side_force`.
    #[serde(default)]
    pub cost: OptimalCost,
    /// F_r over the initial lift, dimensionless (> 0; eq. 10). Default: 0.41.
    #[serde(default = "default_force_fraction")]
    pub target_side_force_ratio: f64,
    /// T_v as a fraction of T, in (0, 1). Default: 0.75 (unless `t_v_s` is given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_v_fraction: Option<f64>,
    /// T_v, s, in (0, T); exclusive with `t_v_fraction`. Default: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_v_s: Option<f64>,
    /// T_s, s (> 0, T_v + T_s ≤ T). Default: none = T − T_v.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t_s_s: Option<f64>,
    /// κ of eq. (11), dimensionless (> 0). Default: 10.0.
    #[serde(default = "default_kappa")]
    pub kappa: f64,
    /// The order p of the p-norm of `peak_root_bending` (even, 2 to 64). Default: 8.
    #[serde(default = "default_bending_norm_order", skip_serializing_if = "is_default_bending_norm_order")]
    pub bending_norm_order: u32,
    /// B-spline control points N_τ (≥ 2); N_c = N_τ + p − 1 coefficients. Default: 14.
    #[serde(default = "default_control_points")]
    pub control_points: usize,
    /// B-spline order p (the polynomial degree: 3 = cubic), in [1, 5]. Default: 3.
    #[serde(default = "default_spline_order")]
    pub spline_order: usize,
    /// Amplitude limit β_max, deg (> 0). Default: 10.5.
    #[serde(default = "default_aileron_max")]
    pub max_aileron_deg: f64,
    /// Rate limit β̇_max, deg/s (> 0). Default: 15.0.
    #[serde(default = "default_aileron_rate")]
    pub max_rate_deg_s: f64,
    /// Starting point: `zero`, `{ aileron_deg: [[t_s, deg], ...] }` (fitted to the B-spline
    /// within the limits) or `{ coefficients_deg: [...] }` (the N_c coefficients as given, e.g.
    /// the `x` of an `iterates` row of a cheaper fidelity). Default: `zero`.
    #[serde(default)]
    pub initial_guess: InitialGuess,
    /// Stop (when feasible) at this relative change of the cost between iterates, in (0, 1).
    /// Default: 0.001 (the paper's 0.1 %).
    #[serde(default = "default_rel_tol")]
    pub tolerance: f64,
    /// Also stop (when feasible) once the absolute change of the cost between iterates is
    /// below this (a fraction, as the cost; in [0, 1), 0 disables): the stopping test of
    /// Kraft's SLSQP (|f − f₀| < acc), which, unlike the relative test, also ends an
    /// optimisation whose cost approaches zero. Default: 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub absolute_tolerance: f64,
    /// Maximum SQP iterations (≥ 1). Default: 50 (each iteration of the roll problem costs
    /// N_c simulations, so the study default is lower than the optimiser's own, 100).
    #[serde(default = "default_opt_iterations")]
    pub max_iterations: usize,
    /// Finite-difference gradients. Default: forward, step 1e-3 (the roll problem's step, larger
    /// than the optimiser's own 1e-6: it keeps a margin against the jumps of the FSI
    /// sub-iteration count; README "Optimal control").
    #[serde(default)]
    pub gradient: GradientSpec,
}

impl Default for OptimalSpec {
    fn default() -> Self {
        Self {
            cost: OptimalCost::TargetSideForce,
            target_side_force_ratio: default_force_fraction(),
            t_v_fraction: None,
            t_v_s: None,
            t_s_s: None,
            kappa: default_kappa(),
            bending_norm_order: default_bending_norm_order(),
            control_points: default_control_points(),
            spline_order: default_spline_order(),
            max_aileron_deg: default_aileron_max(),
            max_rate_deg_s: default_aileron_rate(),
            initial_guess: InitialGuess::default(),
            tolerance: default_rel_tol(),
            absolute_tolerance: 0.0,
            max_iterations: default_opt_iterations(),
            gradient: GradientSpec::default(),
        }
    }
}

/// Default T_v / T of [`OptimalSpec::t_v_fraction`].
pub const DEFAULT_T_V_FRACTION: f64 = 0.75;

impl OptimalSpec {
    /// (T_v, T_s) in s for the horizon `duration_s` = T.
    pub fn windows_s(&self, duration_s: f64) -> (f64, f64) {
        let t_v = self.t_v_s.unwrap_or(self.t_v_fraction.unwrap_or(DEFAULT_T_V_FRACTION) * duration_s);
        (t_v, self.t_s_s.unwrap_or(duration_s - t_v))
    }
}

/// Parameter grid over dotted paths of the study file (e.g. `wing.stiffness_factor`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Cartesian product: every combination of the listed values (first path outermost).
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub product: IndexMap<String, Vec<serde_json::Value>>,
    /// Lists of equal length varied together; combined with the product.
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub zip: IndexMap<String, Vec<serde_json::Value>>,
}

impl SweepSpec {
    /// No sweep at all.
    pub fn is_empty(&self) -> bool {
        self.product.is_empty() && self.zip.is_empty()
    }
}

fn one() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}
fn default_elements() -> usize {
    32
}
fn default_speed() -> f64 {
    25.0
}
fn default_altitude() -> f64 {
    20000.0
}
fn default_panels() -> usize {
    4
}
fn default_wake_chords() -> f64 {
    25.0
}
fn default_duration() -> f64 {
    7.0
}
fn default_snapshot_every() -> usize {
    10
}
fn default_fsi_iterations() -> usize {
    crate::aeroelastic::DynamicCouplingSettings::default().max_iterations
}
fn default_fsi_tolerance() -> f64 {
    crate::aeroelastic::DynamicCouplingSettings::default().tolerance
}
fn undeformed() -> crate::beam::ModalReference {
    crate::beam::ModalSettings::default().about
}
fn default_modes() -> usize {
    crate::beam::ModalSettings::default().modes
}
fn default_force_fraction() -> f64 {
    0.41
}
fn default_kappa() -> f64 {
    10.0
}
fn default_bending_norm_order() -> u32 {
    8
}
fn is_default_bending_norm_order(v: &u32) -> bool {
    *v == default_bending_norm_order()
}
fn antisymmetric() -> crate::aeroelastic::Pairing {
    crate::aeroelastic::Pairing::Antisymmetric
}
fn is_antisymmetric(p: &crate::aeroelastic::Pairing) -> bool {
    *p == antisymmetric()
}
fn default_aileron_max() -> f64 {
    10.5
}
fn default_aileron_rate() -> f64 {
    15.0
}
fn default_control_points() -> usize {
    14
}
fn default_spline_order() -> usize {
    3
}
fn default_rel_tol() -> f64 {
    crate::optimal::SqpSettings::default().relative_tolerance
}
fn default_opt_iterations() -> usize {
    50
}
/// Settings added after 0.2.0 are left out of the canonical form at their defaults, so that
/// adding them keeps the task ids of existing studies.
fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}
fn is_zero(v: &f64) -> bool {
    *v == 0.0
}
fn default_fd_step() -> f64 {
    1e-3
}
