//! Fixed Arrow schemas of the lake tables: f64 for reals, i64 for counts and indices, every
//! table with `task_id` and `study`, units in column names (see
//! docs/CONVENTIONS.md, "Data lake"). Each column is defined once, here, as a constant of its
//! table's module ([`timeseries::ROLL_DEG`]…): the schema is built from the constants, the
//! recorder fills a row by column name, and the readers (reports, tests) select by the same
//! constants, so that a renamed column fails to compile and a row filled in another order
//! still lands in the right columns. The schema of a table never depends on the data, so all
//! partitions agree.

use std::sync::Arc;

use arrow::datatypes::{DataType, Field, Schema, SchemaRef};

/// The lake tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Table {
    /// One row per task: status, timing, every resolved parameter, `config_json`.
    Runs,
    /// One row per task and scalar result.
    Metrics,
    /// One row per task and eigenvalue.
    Modes,
    /// One row per task, snapshot and beam node.
    BeamSnapshots,
    /// One row per task and time step.
    Timeseries,
    /// One row per task, snapshot and spanwise station.
    SpanLoads,
    /// One row per task and optimiser iteration.
    Iterates,
    /// One row per task and beam node: the undeformed wing as the lattice sees it.
    WingOutline,
    /// One row per task, snapshot and element end node: the beam's internal loads.
    SectionLoads,
}

impl Table {
    /// Every table, runs last (the order parts of a task are written in).
    pub const ALL: [Table; 9] = [
        Table::Metrics,
        Table::Modes,
        Table::BeamSnapshots,
        Table::Timeseries,
        Table::SpanLoads,
        Table::Iterates,
        Table::WingOutline,
        Table::SectionLoads,
        Table::Runs,
    ];

    /// Directory name of the table.
    pub fn name(self) -> &'static str {
        match self {
            Table::Runs => "runs",
            Table::Metrics => "metrics",
            Table::Modes => "modes",
            Table::BeamSnapshots => "beam_snapshots",
            Table::Timeseries => "timeseries",
            Table::SpanLoads => "span_loads",
            Table::Iterates => "iterates",
            Table::WingOutline => "wing_outline",
            Table::SectionLoads => "section_loads",
        }
    }

    /// The table's own columns, after `task_id` and `study` (the runs table's parameter
    /// columns follow these, see [`Table::columns`]).
    fn own_columns(self) -> &'static [Column] {
        match self {
            Table::Runs => runs::COLUMNS,
            Table::Metrics => metrics::COLUMNS,
            Table::Modes => modes::COLUMNS,
            Table::BeamSnapshots => beam_snapshots::COLUMNS,
            Table::Timeseries => timeseries::COLUMNS,
            Table::SpanLoads => span_loads::COLUMNS,
            Table::Iterates => iterates::COLUMNS,
            Table::WingOutline => wing_outline::COLUMNS,
            Table::SectionLoads => section_loads::COLUMNS,
        }
    }

    /// Every column of the table in file order: `task_id`, `study`, the table's own columns
    /// and, for the runs table, one column per resolved parameter ([`params::ALL`]).
    pub fn columns(self) -> Vec<Column> {
        let mut all = common::COLUMNS.to_vec();
        all.extend_from_slice(self.own_columns());
        if self == Table::Runs {
            all.extend(params::ALL.iter().map(ParamColumn::as_column));
        }
        all
    }

    /// The table's fixed Arrow schema.
    pub fn schema(self) -> SchemaRef {
        Arc::new(Schema::new(self.columns().iter().map(Column::field).collect::<Vec<_>>()))
    }
}

/// Every table's columns as Markdown (`flexwing schema --tables`): a heading per table and
/// one row per column with its type, whether it may be null, and its meaning.
pub fn markdown_tables() -> String {
    let mut out = String::new();
    for table in Table::ALL {
        let mut md = crate::markdown::MdTable::new(["column", "type", "null", "meaning"]);
        for c in table.columns() {
            let null = if c.nullable { "yes" } else { "" };
            md.push(vec![
                format!("`{}`", c.name),
                c.dtype.as_str().to_owned(),
                null.to_owned(),
                c.meaning.to_owned(),
            ]);
        }
        out.push_str(&format!("### {}\n\n{}\n", table.name(), md.render()));
    }
    out
}

/// The value type of a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    /// f64.
    Real,
    /// i64 (counts and indices).
    Int,
    /// bool.
    Bool,
    /// UTF-8 text (names, enums, JSON).
    Text,
    /// list<f64>.
    RealList,
}

impl ColumnType {
    /// The type's name in the docs: `f64`, `i64`, `bool`, `text`, `list<f64>`.
    pub fn as_str(self) -> &'static str {
        match self {
            ColumnType::Real => "f64",
            ColumnType::Int => "i64",
            ColumnType::Bool => "bool",
            ColumnType::Text => "text",
            ColumnType::RealList => "list<f64>",
        }
    }

    /// The Arrow data type.
    pub fn arrow(self) -> DataType {
        match self {
            ColumnType::Real => DataType::Float64,
            ColumnType::Int => DataType::Int64,
            ColumnType::Bool => DataType::Boolean,
            ColumnType::Text => DataType::Utf8,
            ColumnType::RealList => DataType::List(Arc::new(Field::new("item", DataType::Float64, false))),
        }
    }
}

/// One column of a lake table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    /// Column name (its unit as a suffix where it has one).
    pub name: &'static str,
    /// Value type.
    pub dtype: ColumnType,
    /// Whether the column may hold nulls.
    pub nullable: bool,
    /// One line: what the column holds.
    pub meaning: &'static str,
}

impl Column {
    /// The Arrow field of the column.
    pub fn field(&self) -> Field {
        Field::new(self.name, self.dtype.arrow(), self.nullable)
    }
}

/// Defines a table's columns once, as constants of a module, and lists them in `COLUMNS`.
macro_rules! table_columns {
    ($(#[$doc:meta])* $module:ident { $($id:ident = $name:literal, $ty:ident, $nullable:literal, $meaning:literal;)* }) => {
        $(#[$doc])*
        pub mod $module {
            use super::{Column, ColumnType};
            $(
                #[doc = concat!("`", $name, "`: ", $meaning)]
                pub const $id: Column =
                    Column { name: $name, dtype: ColumnType::$ty, nullable: $nullable, meaning: $meaning };
            )*
            /// The columns in file order.
            pub const COLUMNS: &[Column] = &[$($id),*];
        }
    };
}

table_columns! {
    /// The columns of every table, first.
    common {
        TASK_ID = "task_id", Text, false, "content-hash id of the task (16 hex digits)";
        STUDY = "study", Text, false, "study name (also the hive partition `study=<name>`)";
    }
}

table_columns! {
    /// The `runs` table (one row per task); the parameter columns of [`super::params`] follow.
    runs {
        KIND = "kind", Text, false, "analysis kind";
        STATUS = "status", Text, false, "`ok`, `failed`, `diverged` or `max_iterations`";
        ERROR = "error", Text, true, "the reason when the status is not `ok`";
        WALL_S = "wall_s", Real, false, "wall time of the task, s";
        FINISHED_UNIX_S = "finished_unix_s", Real, false, "when the task finished, s since the Unix epoch";
        CODE_VERSION = "code_version", Text, false, "flexwing version that ran the task";
        SWEEP_JSON = "sweep_json", Text, false, "the swept values of the task (JSON, by dotted path)";
        CONFIG_JSON = "config_json", Text, false, "the resolved configuration (canonical JSON)";
    }
}

table_columns! {
    /// The `metrics` table (one row per task and metric; names in `results::metrics`).
    metrics {
        KIND = "kind", Text, false, "analysis kind";
        NAME = "name", Text, false, "registered metric name";
        VALUE = "value", Real, false, "the value, in `unit`";
        UNIT = "unit", Text, false, "the metric's registered unit";
    }
}

table_columns! {
    /// The `modes` table (one row per task and eigenvalue): λ = real ± i·imag.
    modes {
        SPEED_MPS = "speed_mps", Real, true, "flight speed of the eigenvalue, m/s (null for structural modes)";
        MODE = "mode", Int, false, "mode number, 0-based, ascending frequency";
        FREQ_HZ = "freq_hz", Real, false, "natural frequency |λ|/2π, Hz";
        DAMPING_RATIO = "damping_ratio", Real, false, "damping ratio ζ";
        REAL = "real", Real, false, "real part of the eigenvalue, 1/s";
        IMAG = "imag", Real, false, "imaginary part of the eigenvalue, rad/s";
    }
}

table_columns! {
    /// The `beam_snapshots` table (one row per task, snapshot and beam node).
    beam_snapshots {
        STEP = "step", Int, false, "time step of the snapshot (0: the static state)";
        T_S = "t_s", Real, false, "time, s";
        NODE = "node", Int, false, "beam node, 0-based from the left (port) end";
        X_M = "x_m", Real, false, "node position x in G, m";
        Y_M = "y_m", Real, false, "node position y in G, m";
        Z_M = "z_m", Real, false, "node position z in G, m";
        PSI_X_RAD = "psi_x_rad", Real, false, "CRV of the section axes in G, x component, rad";
        PSI_Y_RAD = "psi_y_rad", Real, false, "CRV of the section axes in G, y component, rad";
        PSI_Z_RAD = "psi_z_rad", Real, false, "CRV of the section axes in G, z component, rad";
    }
}

table_columns! {
    /// The `timeseries` table (one row per task and time step, G frame).
    timeseries {
        STEP = "step", Int, false, "time step (0: the initial state)";
        T_S = "t_s", Real, false, "time, s";
        ROLL_DEG = "roll_deg", Real, false, "roll angle, deg (positive raises the starboard wing)";
        ROLL_RATE_DPS = "roll_rate_dps", Real, false, "roll rate, deg/s";
        FX_N = "fx_n", Real, false, "aerodynamic force along x_G (spanwise; the paper's side force F_X), N";
        FY_N = "fy_n", Real, false, "aerodynamic force along y_G (chordwise), N";
        FZ_N = "fz_n", Real, false, "aerodynamic force along z_G (vertical), N";
        LIFT_N = "lift_n", Real, false, "force normal to the free stream, √(F_X² + F_Z²), N";
        AILERON_LEFT_DEG = "aileron_left_deg", Real, false, "left aileron deflection β_L, deg";
        AILERON_RIGHT_DEG = "aileron_right_deg", Real, false, "right aileron deflection β_R, deg";
        TIP_RIGHT_X_M = "tip_right_x_m", Real, false, "right (starboard) tip position x in G, m";
        TIP_RIGHT_Y_M = "tip_right_y_m", Real, false, "right tip position y in G, m";
        TIP_RIGHT_Z_M = "tip_right_z_m", Real, false, "right tip position z in G, m";
        TIP_LEFT_X_M = "tip_left_x_m", Real, false, "left (port) tip position x in G, m";
        TIP_LEFT_Y_M = "tip_left_y_m", Real, false, "left tip position y in G, m";
        TIP_LEFT_Z_M = "tip_left_z_m", Real, false, "left tip position z in G, m";
        TIP_TWIST_LEFT_DEG = "tip_twist_left_deg", Real, false, "elastic twist of the left tip, deg (nose up +)";
        TIP_TWIST_RIGHT_DEG = "tip_twist_right_deg", Real, false, "elastic twist of the right tip, deg (nose up +)";
        SIDESLIP_VELOCITY_MPS = "sideslip_velocity_mps", Real, false, "spanwise velocity of the hinge (side-slip), m/s";
        SIDESLIP_POSITION_M = "sideslip_position_m", Real, false, "spanwise position of the hinge (side-slip), m";
        KINETIC_ENERGY_J = "kinetic_energy_j", Real, false, "kinetic energy of the structure, J";
        STRAIN_ENERGY_J = "strain_energy_j", Real, false, "strain energy of the structure, J";
        FSI_ITERATIONS = "fsi_iterations", Int, false, "fluid–structure sub-iterations of the step";
        ROOT_SHEAR_N = "root_shear_n", Real, false, "shear force normal to the chord at the starboard root cut (section frame), N (up +)";
        ROOT_BENDING_NM = "root_bending_nm", Real, false, "flap bending moment at the starboard root cut (section frame), N m (tip up +)";
        ROOT_TORQUE_NM = "root_torque_nm", Real, false, "torque at the starboard root cut (section frame), N m (nose up +)";
        GUST_VERTICAL_MPS = "gust_vertical_mps", Real, false, "vertical gust velocity at the origin of A (root or hinge), m/s (up +)";
        GUST_LATERAL_MPS = "gust_lateral_mps", Real, false, "lateral gust velocity at the origin of A, m/s (to starboard +)";
    }
}

table_columns! {
    /// The `span_loads` table (one row per task, snapshot and station, A frame).
    span_loads {
        STEP = "step", Int, false, "time step of the snapshot";
        T_S = "t_s", Real, false, "time, s";
        STATION = "station", Int, false, "spanwise station (beam node), 0-based";
        Y_SPAN_M = "y_span_m", Real, false, "spanwise coordinate of the station in A, m";
        FX_N_PER_M = "fx_n_per_m", Real, false, "aerodynamic load per unit span along x_A, N/m";
        FY_N_PER_M = "fy_n_per_m", Real, false, "aerodynamic load per unit span along y_A, N/m";
        FZ_N_PER_M = "fz_n_per_m", Real, false, "aerodynamic load per unit span along z_A, N/m";
    }
}

table_columns! {
    /// The `iterates` table (one row per task and optimiser iteration).
    iterates {
        ITERATION = "iteration", Int, false, "SQP iteration (0: the initial guess)";
        COST = "cost", Real, false, "cost functional value";
        MAX_VIOLATION = "max_violation", Real, false, "largest constraint violation";
        X = "x", RealList, false, "design vector: the B-spline coefficients, deg (u_0 included)";
        GRAD_NORM = "grad_norm", Real, false, "norm of the cost gradient";
        STEP_LENGTH = "step_length", Real, false, "line-search step length";
        N_SIMULATIONS = "n_simulations", Int, false, "simulations run so far";
        WALL_S = "wall_s", Real, false, "wall time so far, s";
    }
}

table_columns! {
    /// The `wing_outline` table (one row per task and beam node, A frame): the undeformed
    /// wing as the lattice sees it, the section of each modelled node (a hinged wing's full
    /// span, a cantilever's starboard semi-span).
    wing_outline {
        NODE = "node", Int, false, "beam node, 0-based from the left (port) end";
        X_M = "x_m", Real, false, "reference (elastic-axis) point x in A (spanwise), m";
        Y_M = "y_m", Real, false, "reference point y in A (forward), m";
        Z_M = "z_m", Real, false, "reference point z in A (up), m";
        LE_X_M = "le_x_m", Real, false, "leading edge x in A, m";
        LE_Y_M = "le_y_m", Real, false, "leading edge y in A, m";
        LE_Z_M = "le_z_m", Real, false, "leading edge z in A, m";
        TE_X_M = "te_x_m", Real, false, "trailing edge x in A, m";
        TE_Y_M = "te_y_m", Real, false, "trailing edge y in A, m";
        TE_Z_M = "te_z_m", Real, false, "trailing edge z in A, m";
        CHORD_M = "chord_m", Real, false, "chord of the section, m";
    }
}

table_columns! {
    /// The `section_loads` table (one row per task, snapshot and element end node): the loads
    /// the outboard part of the wing exerts on the inboard part across the cut at the node,
    /// about its deformed reference point, in the section frame, signed alike on both sides
    /// (docs/CONVENTIONS.md, "Section loads").
    section_loads {
        STEP = "step", Int, false, "time step of the snapshot (0: the static state)";
        T_S = "t_s", Real, false, "time, s";
        NODE = "node", Int, false, "beam node of the cut, 0-based from the left (port) end";
        SIDE = "side", Text, false, "`right` (starboard) or `left` (port): the half the outboard part is on (two rows at a hinged wing's root node)";
        SPAN_M = "span_m", Real, false, "undeformed spanwise coordinate of the node (x in A), m";
        AXIAL_N = "axial_n", Real, false, "axial force, N (tension +)";
        SHEAR_CHORD_N = "shear_chord_n", Real, false, "shear force along the chord, N (forward +)";
        SHEAR_NORMAL_N = "shear_normal_n", Real, false, "shear force normal to the chord, N (up +)";
        TORQUE_NM = "torque_nm", Real, false, "torque about the beam axis, N m (nose up +)";
        BENDING_FLAP_NM = "bending_flap_nm", Real, false, "flap (out-of-plane) bending moment, N m (tip up +)";
        BENDING_CHORD_NM = "bending_chord_nm", Real, false, "chordwise (in-plane) bending moment, N m (tip aft +)";
    }
}

/// A parameter column of the runs table: its name and where its value is in the resolved
/// task's JSON (JSON pointers, first present wins; kinds never use two of them at once).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParamColumn {
    /// Column name: the field's leaf name (prefixed where two sections of one kind share it).
    pub column: &'static str,
    /// JSON pointers into `config_json`.
    pub sources: &'static [&'static str],
    /// Column type: [`ColumnType::Real`], [`ColumnType::Int`], [`ColumnType::Bool`] or
    /// [`ColumnType::Text`] (enums).
    pub dtype: ColumnType,
}

impl ParamColumn {
    /// The column (always nullable: null where the kind has no such parameter).
    pub fn as_column(&self) -> Column {
        Column { name: self.column, dtype: self.dtype, nullable: true, meaning: "resolved parameter" }
    }
}

/// Defines each parameter column once, as a constant, and lists them in `ALL`.
macro_rules! param_columns {
    ($($id:ident = $name:literal, $ty:ident, $sources:expr;)*) => {
        $(
            #[doc = concat!("Runs column `", $name, "`.")]
            pub const $id: ParamColumn = ParamColumn { column: $name, sources: $sources, dtype: ColumnType::$ty };
        )*
        /// Every parameter column, in file order.
        pub const ALL: &[ParamColumn] = &[$($id),*];
    };
}

/// Every scalar of a resolved task, as a runs-table column (null where the kind has none).
/// Time histories, coefficient lists, station tables and the named point masses and control
/// surfaces are only in `config_json` ([`NOT_PARAMS`]). A test of `study::task`
/// checks that every leaf of a fully populated task is covered.
pub mod params {
    use super::{ColumnType, ParamColumn};
    param_columns! {
        PRESET = "preset", Text, &["/wing/preset"];
        SUPPORT = "support", Text, &["/wing/support"];
        STIFFNESS_FACTOR = "stiffness_factor", Real, &["/wing/stiffness_factor"];
        TORSION_FACTOR = "torsion_factor", Real, &["/wing/torsion_factor"];
        ELEMENTS = "elements", Int, &["/wing/elements"];
        SPAN_START = "span_start", Real, &["/wing/aileron/span_start"];
        SPAN_END = "span_end", Real, &["/wing/aileron/span_end"];
        CHORD_FRACTION = "chord_fraction", Real, &["/wing/aileron/chord_fraction"];
        HINGE_MASS_KG = "hinge_mass_kg", Real, &["/wing/hinge_mass_kg"];
        SEMI_SPAN_M = "semi_span_m", Real, &["/wing/semi_span_m", "/wing/planform/semi_span_m"];
        CHORD_M = "chord_m", Real, &["/wing/chord_m", "/wing/planform/root_chord_m"];
        TAPER_RATIO = "taper_ratio", Real, &["/wing/planform/taper_ratio"];
        SWEEP_DEG = "sweep_deg", Real, &["/wing/planform/sweep_deg"];
        SWEEP_CHORD_FRACTION = "sweep_chord_fraction", Real, &["/wing/planform/sweep_chord_fraction"];
        DIHEDRAL_DEG = "dihedral_deg", Real, &["/wing/planform/dihedral_deg"];
        TWIST_ROOT_DEG = "twist_root_deg", Real, &["/wing/planform/twist_root_deg"];
        TWIST_TIP_DEG = "twist_tip_deg", Real, &["/wing/planform/twist_tip_deg"];
        PROPERTY_LAW = "property_law", Text, &["/wing/properties/law"];
        ELASTIC_AXIS = "elastic_axis", Real, &["/wing/elastic_axis", "/wing/planform/elastic_axis"];
        MASS_AXIS = "mass_axis", Real, &["/wing/mass_axis", "/wing/planform/mass_axis"];
        MASS_PER_LENGTH_KG_M = "mass_per_length_kg_m", Real, &["/wing/mass_per_length_kg_m", "/wing/properties/mass_per_length_kg_m/root"];
        MASS_PER_LENGTH_KG_M_TIP = "mass_per_length_kg_m_tip", Real, &["/wing/properties/mass_per_length_kg_m/tip"];
        INERTIA_PER_LENGTH_KG_M = "inertia_per_length_kg_m", Real, &["/wing/inertia_per_length_kg_m", "/wing/properties/inertia_per_length_kg_m/root"];
        INERTIA_PER_LENGTH_KG_M_TIP = "inertia_per_length_kg_m_tip", Real, &["/wing/properties/inertia_per_length_kg_m/tip"];
        EA_N = "ea_n", Real, &["/wing/ea_n", "/wing/properties/ea_n/root"];
        EA_N_TIP = "ea_n_tip", Real, &["/wing/properties/ea_n/tip"];
        GA_N = "ga_n", Real, &["/wing/ga_n", "/wing/properties/ga_n/root"];
        GA_N_TIP = "ga_n_tip", Real, &["/wing/properties/ga_n/tip"];
        GJ_NM2 = "gj_nm2", Real, &["/wing/gj_nm2", "/wing/properties/gj_nm2/root"];
        GJ_NM2_TIP = "gj_nm2_tip", Real, &["/wing/properties/gj_nm2/tip"];
        EI_FLAP_NM2 = "ei_flap_nm2", Real, &["/wing/ei_flap_nm2", "/wing/properties/ei_flap_nm2/root"];
        EI_FLAP_NM2_TIP = "ei_flap_nm2_tip", Real, &["/wing/properties/ei_flap_nm2/tip"];
        EI_CHORD_NM2 = "ei_chord_nm2", Real, &["/wing/ei_chord_nm2", "/wing/properties/ei_chord_nm2/root"];
        EI_CHORD_NM2_TIP = "ei_chord_nm2_tip", Real, &["/wing/properties/ei_chord_nm2/tip"];
        SPEED_MPS = "speed_mps", Real, &["/flight/speed_mps"];
        ALTITUDE_M = "altitude_m", Real, &["/flight/altitude_m"];
        GRAVITY = "gravity", Bool, &["/flight/gravity", "/loads/gravity", "/modal/gravity"];
        SIDESLIP = "sideslip", Bool, &["/flight/sideslip"];
        TRIM_LIFT_N = "trim_lift_n", Real, &["/flight/trim_lift_n"];
        PITCH_DEG = "pitch_deg", Real, &["/flight/pitch_deg"];
        CHORDWISE_PANELS = "chordwise_panels", Int, &["/aero/chordwise_panels"];
        SPANWISE_PANELS = "spanwise_panels", Int, &["/aero/spanwise_panels"];
        WAKE_CHORDS = "wake_chords", Real, &["/aero/wake_chords"];
        WAKE = "wake", Text, &["/aero/wake"];
        DURATION_S = "duration_s", Real, &["/simulation/duration_s"];
        DT_S = "dt_s", Real, &["/simulation/dt_s"];
        SNAPSHOT_EVERY_STEPS = "snapshot_every_steps", Int, &["/simulation/snapshot_every_steps"];
        FSI_MAX_ITERATIONS = "fsi_max_iterations", Int, &["/simulation/fsi_max_iterations"];
        FSI_TOLERANCE = "fsi_tolerance", Real, &["/simulation/fsi_tolerance"];
        TIP_FORCE_X_N = "tip_force_x_n", Real, &["/loads/tip_force_n/0"];
        TIP_FORCE_Y_N = "tip_force_y_n", Real, &["/loads/tip_force_n/1"];
        TIP_FORCE_Z_N = "tip_force_z_n", Real, &["/loads/tip_force_n/2"];
        TIP_MOMENT_X_NM = "tip_moment_x_nm", Real, &["/loads/tip_moment_nm/0"];
        TIP_MOMENT_Y_NM = "tip_moment_y_nm", Real, &["/loads/tip_moment_nm/1"];
        TIP_MOMENT_Z_NM = "tip_moment_z_nm", Real, &["/loads/tip_moment_nm/2"];
        FOLLOWER = "follower", Bool, &["/loads/follower"];
        MODES = "modes", Int, &["/modal/modes", "/flutter/modes"];
        ABOUT = "about", Text, &["/modal/about"];
        SPEED_MIN_MPS = "speed_min_mps", Real, &["/flutter/speed_min_mps"];
        SPEED_MAX_MPS = "speed_max_mps", Real, &["/flutter/speed_max_mps"];
        SPEED_STEP_MPS = "speed_step_mps", Real, &["/flutter/speed_step_mps"];
        REFINE_TOLERANCE_MPS = "refine_tolerance_mps", Real, &["/flutter/refine_tolerance_mps"];
        FLUTTER_METHOD = "flutter_method", Text, &["/flutter/method"];
        BASIS_MODES = "basis_modes", Int, &["/flutter/basis_modes"];
        OPTIMAL_COST = "optimal_cost", Text, &["/optimal/cost"];
        TARGET_SIDE_FORCE_RATIO = "target_side_force_ratio", Real, &["/optimal/target_side_force_ratio"];
        T_V_FRACTION = "t_v_fraction", Real, &["/optimal/t_v_fraction"];
        T_V_S = "t_v_s", Real, &["/optimal/t_v_s"];
        T_S_S = "t_s_s", Real, &["/optimal/t_s_s"];
        KAPPA = "kappa", Real, &["/optimal/kappa"];
        CONTROL_POINTS = "control_points", Int, &["/optimal/control_points"];
        SPLINE_ORDER = "spline_order", Int, &["/optimal/spline_order"];
        MAX_AILERON_DEG = "max_aileron_deg", Real, &["/optimal/max_aileron_deg"];
        MAX_RATE_DEG_S = "max_rate_deg_s", Real, &["/optimal/max_rate_deg_s"];
        OPTIMAL_TOLERANCE = "optimal_tolerance", Real, &["/optimal/tolerance"];
        OPTIMAL_ABSOLUTE_TOLERANCE = "optimal_absolute_tolerance", Real, &["/optimal/absolute_tolerance"];
        OPTIMAL_MAX_ITERATIONS = "optimal_max_iterations", Int, &["/optimal/max_iterations"];
        GRADIENT_METHOD = "gradient_method", Text, &["/optimal/gradient/method"];
        FD_STEP = "fd_step", Real, &["/optimal/gradient/step"];
        GUST_DIRECTION = "gust_direction", Text, &["/gust/direction"];
        GUST_ONSET_S = "gust_onset_s", Real, &["/gust/onset_s"];
        GUST_GRADIENT_M = "gust_gradient_m", Real, &["/gust/one_minus_cosine/gradient_m"];
        GUST_AMPLITUDE_MPS = "gust_amplitude_mps", Real, &["/gust/one_minus_cosine/amplitude_mps", "/gust/sharp_edged/amplitude_mps", "/gust/sine/amplitude_mps"];
        GUST_DESIGN_F_G = "gust_design_f_g", Real, &["/gust/one_minus_cosine/design_f_g"];
        GUST_WAVELENGTH_M = "gust_wavelength_m", Real, &["/gust/sine/wavelength_m"];
        TURBULENCE_SIGMA_MPS = "turbulence_sigma_mps", Real, &["/gust/von_karman/sigma_mps"];
        TURBULENCE_SCALE_M = "turbulence_scale_m", Real, &["/gust/von_karman/scale_m"];
        TURBULENCE_SEED = "turbulence_seed", Int, &["/gust/von_karman/seed"];
        NEWTON_MAX_ITERATIONS = "newton_max_iterations", Int, &["/newton/max_iterations"];
        NEWTON_TOLERANCE = "newton_tolerance", Real, &["/newton/tolerance"];
        NEWTON_LOAD_STEPS = "newton_load_steps", Int, &["/newton/load_steps"];
    }
}

/// JSON pointers of a task config that are deliberately not parameter columns.
pub const NOT_PARAMS: &[&str] = &[
    "/study",
    "/kind",
    "/control/aileron_deg",
    "/control/bspline",
    "/control/surfaces",
    "/optimal/initial_guess",
    "/wing/stations",
    "/wing/point_masses",
    "/wing/control_surfaces",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_names_are_unique_within_each_table() {
        for table in Table::ALL {
            let mut names: Vec<&str> = table.columns().iter().map(|c| c.name).collect();
            let n = names.len();
            names.sort_unstable();
            names.dedup();
            assert_eq!(names.len(), n, "{}: duplicate column names", table.name());
        }
    }

    #[test]
    fn parameter_columns_are_scalars() {
        for p in params::ALL {
            assert!(p.dtype != ColumnType::RealList && !p.sources.is_empty(), "{p:?}");
        }
    }
}
