//! Semantic validation of a parsed study, in one place: ranges, exclusive options, and which
//! sections each analysis kind uses. Types and unknown fields are checked by serde before.

use super::locate::FieldPath;
use super::spec::*;

/// A problem found after parsing: the path of the offending field and what was expected.
#[derive(Debug, Clone, PartialEq)]
pub struct Issue {
    /// Dotted path of the field.
    pub path: FieldPath,
    /// What is wrong and what was expected.
    pub message: String,
}

/// Collects issues while walking the spec.
#[derive(Debug, Default)]
pub struct Issues(pub Vec<Issue>);

impl Issues {
    /// Record an issue at `path`.
    pub fn push(&mut self, path: FieldPath, message: impl Into<String>) {
        self.0.push(Issue { path, message: message.into() });
    }

    pub(super) fn positive(&mut self, at: &FieldPath, field: &str, v: f64) {
        if !(v.is_finite() && v > 0.0) {
            self.push(at.key(field), format!("expected a positive number, found {v}"));
        }
    }

    pub(super) fn within(&mut self, at: &FieldPath, field: &str, v: f64, lo: f64, hi: f64) {
        if !(v.is_finite() && v >= lo && v <= hi) {
            self.push(at.key(field), format!("expected a number in [{lo}, {hi}], found {v}"));
        }
    }

    pub(super) fn finite(&mut self, at: &FieldPath, field: &str, v: &[f64]) {
        if v.iter().any(|x| !x.is_finite()) {
            self.push(at.key(field), "expected finite numbers");
        }
    }

    /// The result of a numerics settings struct's own `validate()`: its messages start with
    /// the field name, which becomes the path.
    fn settings(&mut self, at: &FieldPath, result: Result<(), String>) {
        if let Err(msg) = result {
            let field = msg.split_whitespace().next().unwrap_or("");
            let is_field = !field.is_empty() && field.chars().all(|c| c.is_ascii_lowercase() || c == '_');
            if is_field {
                self.push(at.key(field), msg);
            } else {
                self.push(at.clone(), msg);
            }
        }
    }

    pub(super) fn at_least(&mut self, at: &FieldPath, field: &str, v: usize, min: usize) {
        if v < min {
            self.push(at.key(field), format!("expected an integer ≥ {min}, found {v}"));
        }
    }
}

/// How an analysis kind uses a section.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Usage {
    /// The section must be given.
    Required,
    /// Filled with defaults when absent.
    Optional,
    /// Not used by the kind: giving it is an error.
    Unused,
}

/// The sections of a study file other than `wing` (always required) and `sweep`.
pub const SECTIONS: [&str; 10] =
    ["flight", "aero", "simulation", "control", "loads", "modal", "flutter", "optimal", "gust", "newton"];

/// How `kind` uses `section` (one of [`SECTIONS`]).
pub fn usage(kind: AnalysisKind, section: &str) -> Usage {
    use AnalysisKind::*;
    use Usage::*;
    let aero_kind = matches!(kind, StaticAeroelastic | Trim | Flutter | Manoeuvre | OptimalControl | Gust);
    match section {
        "newton" => Optional,
        "flight" if kind == Trim => Required,
        "flight" | "aero" if aero_kind => Optional,
        "simulation" if matches!(kind, Manoeuvre | OptimalControl | Gust) => Optional,
        "control" if kind == Manoeuvre => Required,
        "control" if kind == Gust => Optional,
        "loads" if kind == StructuralStatic => Required,
        "modal" if kind == Modal => Optional,
        "flutter" if kind == Flutter => Optional,
        "optimal" if kind == OptimalControl => Optional,
        "gust" if kind == Gust => Required,
        "gust" if kind == OptimalControl => Optional,
        _ => Unused,
    }
}

/// Whether `name` is a valid study name (a hive partition value that no reader mistakes for
/// a number or a path).
pub fn valid_study_name(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        && name.len() <= 100
}

/// Check everything serde cannot: ranges, exclusive options, sections per kind.
pub fn validate(spec: &StudySpec) -> Issues {
    let mut is = Issues::default();
    let root = FieldPath::root();
    study_name(&mut is, &root, &spec.study);
    sections(&mut is, &root, spec);
    wing(&mut is, &root.key("wing"), &spec.wing);
    wing_layout(&mut is, &root, spec);
    super::validate_wing::optimal_aileron(&mut is, &root, spec);
    if let Some(f) = &spec.flight {
        flight(&mut is, &root.key("flight"), f, spec.kind);
    }
    if let Some(a) = &spec.aero {
        aero(&mut is, &root.key("aero"), a, spec.kind);
    }
    if let Some(s) = &spec.simulation {
        simulation(&mut is, &root.key("simulation"), s);
    }
    if let Some(c) = &spec.control {
        control(&mut is, &root.key("control"), c, spec.kind);
        super::validate_wing::control_names(&mut is, &root, spec, c);
    }
    if let Some(l) = &spec.loads {
        let at = root.key("loads");
        is.finite(&at, "tip_force_n", &l.tip_force_n);
        is.finite(&at, "tip_moment_nm", &l.tip_moment_nm);
    }
    if let Some(m) = &spec.modal {
        is.settings(&root.key("modal"), m.settings().validate());
    }
    if let Some(f) = &spec.flutter {
        flutter(&mut is, &root.key("flutter"), f);
    }
    if let Some(o) = &spec.optimal {
        let duration = spec.simulation.clone().unwrap_or_default().duration_s;
        optimal(&mut is, &root.key("optimal"), o, duration);
        if o.cost == OptimalCost::PeakRootBending && spec.gust.is_none() {
            is.push(
                root.key("gust"),
                "the cost `peak_root_bending` needs a `gust` section (the gust to alleviate)",
            );
        }
    }
    if let Some(g) = &spec.gust {
        super::validate_gust::gust(&mut is, &root.key("gust"), g);
    }
    if let Some(n) = &spec.newton {
        is.settings(&root.key("newton"), n.validate());
    }
    is
}

/// The study name: a letter, then letters, digits, `_` or `-`, at most 100 characters.
fn study_name(is: &mut Issues, root: &FieldPath, name: &str) {
    if !valid_study_name(name) {
        is.push(
            root.key("study"),
            format!(
                "expected a name starting with a letter, then letters, digits, `_` or `-` (at most 100), found {name:?}"
            ),
        );
    }
}

/// Every section the kind needs is given, and none it does not use.
fn sections(is: &mut Issues, root: &FieldPath, spec: &StudySpec) {
    for section in SECTIONS {
        let given = section_given(spec, section);
        match (usage(spec.kind, section), given) {
            (Usage::Required, false) => is.push(
                root.key(section),
                format!("kind `{}` needs a `{section}` section", spec.kind.as_str()),
            ),
            (Usage::Unused, true) => is.push(
                root.key(section),
                format!("section `{section}` is not used by kind `{}`; remove it", spec.kind.as_str()),
            ),
            _ => {}
        }
    }
}

/// What the support asks of the rest: a hinged wing has an even number of elements (a node at
/// mid-span), side-slip needs the hinge, and the lattice has one station per beam node.
fn wing_layout(is: &mut Issues, root: &FieldPath, spec: &StudySpec) {
    if spec.wing.support == Support::Hinge && !spec.wing.elements.is_multiple_of(2) {
        is.push(
            root.key("wing").key("elements"),
            format!(
                "expected an even number of elements for a hinged wing (a node at mid-span), found {}",
                spec.wing.elements
            ),
        );
    }
    if spec.flight.as_ref().is_some_and(|f| f.sideslip) && spec.wing.support != Support::Hinge {
        is.push(root.key("flight").key("sideslip"), "side-slip needs `wing.support: hinge`");
    }
    if let Some(n) = spec.aero.as_ref().and_then(|a| a.spanwise_panels)
        && n != 2 * spec.wing.elements
    {
        is.push(
            root.key("aero").key("spanwise_panels"),
            format!(
                "expected {} (the lattice has one station per beam node, 2 per element), found {n}; or leave it out",
                2 * spec.wing.elements
            ),
        );
    }
}

/// The lattice: panel counts, the wake length, and two chordwise panels at least where the
/// ailerons are modelled (their hinge line is a chordwise panel edge).
fn aero(is: &mut Issues, at: &FieldPath, a: &AeroSpec, kind: AnalysisKind) {
    is.at_least(at, "chordwise_panels", a.chordwise_panels, 1);
    if matches!(kind, AnalysisKind::Manoeuvre | AnalysisKind::OptimalControl) && a.chordwise_panels == 1 {
        is.push(
            at.key("chordwise_panels"),
            "expected at least 2 chordwise panels: the aileron hinge line is a chordwise panel edge, found 1",
        );
    }
    if let Some(n) = a.spanwise_panels {
        is.at_least(at, "spanwise_panels", n, 1);
    }
    is.positive(at, "wake_chords", a.wake_chords);
}

/// The time marching: a positive duration, a step below it, FSI iteration limits.
fn simulation(is: &mut Issues, at: &FieldPath, s: &SimulationSpec) {
    is.positive(at, "duration_s", s.duration_s);
    if let Some(dt) = s.dt_s {
        is.positive(at, "dt_s", dt);
        if dt.is_finite() && dt >= s.duration_s {
            is.push(
                at.key("dt_s"),
                format!("expected a time step below duration_s = {}, found {dt}", s.duration_s),
            );
        }
    }
    is.at_least(at, "fsi_max_iterations", s.fsi_max_iterations, 1);
    if !(s.fsi_tolerance > 0.0 && s.fsi_tolerance < 1.0) {
        is.push(at.key("fsi_tolerance"), format!("expected a number in (0, 1), found {}", s.fsi_tolerance));
    }
}

fn section_given(spec: &StudySpec, section: &str) -> bool {
    match section {
        "flight" => spec.flight.is_some(),
        "aero" => spec.aero.is_some(),
        "simulation" => spec.simulation.is_some(),
        "control" => spec.control.is_some(),
        "loads" => spec.loads.is_some(),
        "modal" => spec.modal.is_some(),
        "flutter" => spec.flutter.is_some(),
        "optimal" => spec.optimal.is_some(),
        "gust" => spec.gust.is_some(),
        "newton" => spec.newton.is_some(),
        _ => false,
    }
}

fn wing(is: &mut Issues, at: &FieldPath, w: &WingSpec) {
    is.positive(at, "stiffness_factor", w.stiffness_factor);
    is.positive(at, "torsion_factor", w.torsion_factor);
    is.at_least(at, "elements", w.elements, 1);
    if !(w.hinge_mass_kg >= 0.0 && w.hinge_mass_kg.is_finite()) {
        is.push(at.key("hinge_mass_kg"), format!("expected a mass ≥ 0 kg, found {}", w.hinge_mass_kg));
    } else if w.hinge_mass_kg > 0.0 && w.support != Support::Hinge {
        is.push(at.key("hinge_mass_kg"), "a hinge mass needs `support: hinge`");
    }
    let a = at.key("aileron");
    is.within(&a, "span_start", w.aileron.span_start, 0.0, 1.0);
    is.within(&a, "span_end", w.aileron.span_end, 0.0, 1.0);
    if w.aileron.span_end <= w.aileron.span_start {
        is.push(
            a.key("span_end"),
            format!(
                "expected span_end above span_start = {}, found {}",
                w.aileron.span_start, w.aileron.span_end
            ),
        );
    }
    if !(w.aileron.chord_fraction > 0.0 && w.aileron.chord_fraction <= 1.0) {
        is.push(
            a.key("chord_fraction"),
            format!("expected a number in (0, 1], found {}", w.aileron.chord_fraction),
        );
    }
    super::validate_wing::description(is, at, w);
}

fn flight(is: &mut Issues, at: &FieldPath, f: &FlightSpec, kind: AnalysisKind) {
    is.positive(at, "speed_mps", f.speed_mps);
    is.within(at, "altitude_m", f.altitude_m, 0.0, 86_000.0);
    if let Some(l) = f.trim_lift_n {
        is.positive(at, "trim_lift_n", l);
    }
    if let Some(p) = f.pitch_deg {
        is.within(at, "pitch_deg", p, -30.0, 30.0);
    }
    if f.trim_lift_n.is_some() && f.pitch_deg.is_some() {
        is.push(at.key("pitch_deg"), "expected either trim_lift_n or pitch_deg, not both");
    }
    if kind == AnalysisKind::Trim && f.trim_lift_n.is_none() {
        is.push(at.key("trim_lift_n"), "kind `trim` needs the lift to trim for (trim_lift_n, N)");
    }
}

/// The speed sweep: `0 < speed_min_mps < speed_max_mps`, a positive step giving at most
/// [`crate::aeroelastic::flutter::MAX_SPEEDS`] speeds, a non-negative bisection tolerance.
fn flutter(is: &mut Issues, at: &FieldPath, f: &FlutterSpec) {
    is.positive(at, "speed_min_mps", f.speed_min_mps);
    if !(f.speed_max_mps.is_finite() && f.speed_max_mps > f.speed_min_mps) {
        is.push(
            at.key("speed_max_mps"),
            format!("expected a speed above speed_min_mps = {}, found {}", f.speed_min_mps, f.speed_max_mps),
        );
    }
    is.positive(at, "speed_step_mps", f.speed_step_mps);
    let max = crate::aeroelastic::flutter::MAX_SPEEDS;
    let span = f.speed_max_mps - f.speed_min_mps;
    if f.speed_step_mps > 0.0 && span > 0.0 && span / f.speed_step_mps > max as f64 {
        is.push(
            at.key("speed_step_mps"),
            format!(
                "expected at most {max} speeds, found a step of {} m/s over {span} m/s",
                f.speed_step_mps
            ),
        );
    }
    if !(f.refine_tolerance_mps.is_finite() && f.refine_tolerance_mps >= 0.0) {
        is.push(
            at.key("refine_tolerance_mps"),
            format!("expected a non-negative number, found {}", f.refine_tolerance_mps),
        );
    }
    is.at_least(at, "modes", f.modes, 1);
    is.at_least(at, "basis_modes", f.basis_modes, 1);
}

fn control(is: &mut Issues, at: &FieldPath, c: &ControlSpec, kind: AnalysisKind) {
    let path = at.key("aileron_deg");
    if !c.surfaces.is_empty() {
        if !c.aileron_deg.is_empty() || c.bspline.is_some() {
            is.push(
                at.key("surfaces"),
                "expected `surfaces` or the aileron pair (`aileron_deg`, `bspline`), found both",
            );
        }
        for (name, input) in &c.surfaces {
            breakpoints(is, &at.key("surfaces").key(name).key("deg"), &input.deg);
        }
        return;
    }
    if let Some(spline) = &c.bspline {
        if !c.aileron_deg.is_empty() {
            is.push(at.key("bspline"), "expected either `aileron_deg` or `bspline`, found both");
        }
        bspline_input(is, &at.key("bspline"), spline);
    } else if matches!(kind, AnalysisKind::Manoeuvre | AnalysisKind::Gust) && c.aileron_deg.is_empty() {
        is.push(path.clone(), "expected at least one (t_s, deflection_deg) breakpoint (or a `bspline`)");
    }
    // An empty table is an error only without a B-spline (reported above).
    if !c.aileron_deg.is_empty() {
        breakpoints(is, &path, &c.aileron_deg);
    }
}

/// A deflection table at `path`: times ≥ 0 and strictly increasing, deflections within ±30°.
fn breakpoints(is: &mut Issues, path: &FieldPath, points: &[[f64; 2]]) {
    if points.is_empty() {
        is.push(path.clone(), "expected at least one (t_s, deflection_deg) breakpoint");
    }
    for (i, [t, b]) in points.iter().enumerate() {
        if !(t.is_finite() && *t >= 0.0) {
            is.push(path.index(i).index(0), format!("expected a time ≥ 0 s, found {t}"));
        }
        if !(b.is_finite() && b.abs() <= 30.0) {
            is.push(path.index(i).index(1), format!("expected a deflection in [-30, 30] deg, found {b}"));
        }
        if i > 0 && *t <= points[i - 1][0] {
            is.push(
                path.index(i).index(0),
                format!("expected times strictly increasing, found {t} after {}", points[i - 1][0]),
            );
        }
    }
}

fn bspline_input(is: &mut Issues, at: &FieldPath, b: &BSplineInputSpec) {
    is.positive(at, "horizon_s", b.horizon_s);
    if !(1..=7).contains(&b.degree) {
        is.push(at.key("degree"), format!("expected an integer in 1..=7, found {}", b.degree));
    }
    let path = at.key("coefficients_deg");
    if b.coefficients_deg.len() < b.degree + 1 {
        is.push(
            path.clone(),
            format!(
                "expected at least degree + 1 = {} coefficients (N_c = N_tau + p - 1 with N_tau >= 2), found {}",
                b.degree + 1,
                b.coefficients_deg.len()
            ),
        );
    }
    for (i, u) in b.coefficients_deg.iter().enumerate() {
        if !(u.is_finite() && u.abs() <= 30.0) {
            is.push(path.index(i), format!("expected a deflection in [-30, 30] deg, found {u}"));
        }
    }
}

fn optimal(is: &mut Issues, at: &FieldPath, o: &OptimalSpec, duration_s: f64) {
    is.positive(at, "target_side_force_ratio", o.target_side_force_ratio);
    optimal_windows(is, at, o, duration_s);
    is.positive(at, "kappa", o.kappa);
    is.positive(at, "max_aileron_deg", o.max_aileron_deg);
    is.positive(at, "max_rate_deg_s", o.max_rate_deg_s);
    if !(1..=5).contains(&o.spline_order) {
        is.push(at.key("spline_order"), format!("expected an integer in [1, 5], found {}", o.spline_order));
    }
    is.at_least(at, "control_points", o.control_points, 2);
    let p = o.bending_norm_order;
    if !(2..=64).contains(&p) || !p.is_multiple_of(2) {
        is.push(at.key("bending_norm_order"), format!("expected an even integer in [2, 64], found {p}"));
    }
    match &o.initial_guess {
        InitialGuess::Table(GuessTable { aileron_deg: points }) => {
            guess_table(is, &at.key("initial_guess").key("aileron_deg"), points)
        }
        InitialGuess::Coefficients(GuessCoefficients { coefficients_deg: u }) => {
            guess_coefficients(is, &at.key("initial_guess").key("coefficients_deg"), o, u)
        }
        InitialGuess::Named(_) => {}
    }
    optimiser_settings(is, at, o);
}

/// The windows of the cost: T_v as a fraction in (0, 1) or in seconds in (0, T), not both,
/// and T_v + T_s ≤ T = `duration_s`.
fn optimal_windows(is: &mut Issues, at: &FieldPath, o: &OptimalSpec, duration_s: f64) {
    if let Some(f) = o.t_v_fraction
        && !(f.is_finite() && f > 0.0 && f < 1.0)
    {
        is.push(at.key("t_v_fraction"), format!("expected a number in (0, 1), found {f}"));
    }
    if let Some(t) = o.t_v_s {
        if o.t_v_fraction.is_some() {
            is.push(at.key("t_v_s"), "expected either t_v_fraction or t_v_s, not both");
        } else if !(t.is_finite() && t > 0.0 && t < duration_s) {
            is.push(
                at.key("t_v_s"),
                format!("expected a time in (0, simulation.duration_s = {duration_s}) s, found {t}"),
            );
        }
    }
    if let Some(t) = o.t_s_s {
        let (t_v, _) = o.windows_s(duration_s);
        if !(t.is_finite() && t > 0.0) {
            is.push(at.key("t_s_s"), format!("expected a positive number, found {t}"));
        } else if t_v + t > duration_s * (1.0 + 1e-12) {
            is.push(
                at.key("t_s_s"),
                format!("expected T_v + T_s ≤ simulation.duration_s = {duration_s} s, found {t_v} + {t} s"),
            );
        }
    }
}

/// An initial guess as a table: at least one breakpoint, times ≥ 0 and strictly increasing,
/// deflections within ±30°.
fn guess_table(is: &mut Issues, path: &FieldPath, points: &[[f64; 2]]) {
    if points.is_empty() {
        is.push(path.clone(), "expected at least one (t_s, deflection_deg) breakpoint");
    }
    for (i, [t, b]) in points.iter().enumerate() {
        if !(t.is_finite() && *t >= 0.0) {
            is.push(path.index(i).index(0), format!("expected a time ≥ 0 s, found {t}"));
        }
        if !(b.is_finite() && b.abs() <= 30.0) {
            is.push(path.index(i).index(1), format!("expected a deflection in [-30, 30] deg, found {b}"));
        }
        if i > 0 && *t <= points[i - 1][0] {
            is.push(
                path.index(i).index(0),
                format!("expected times strictly increasing, found {t} after {}", points[i - 1][0]),
            );
        }
    }
}

/// An initial guess as B-spline coefficients: N_c of them, u_0 = 0, each within ±30°.
fn guess_coefficients(is: &mut Issues, path: &FieldPath, o: &OptimalSpec, u: &[f64]) {
    let n_c = crate::math::bspline::BSplineBasis::basis_count(o.spline_order, o.control_points);
    if u.len() != n_c {
        is.push(
            path.clone(),
            format!(
                "expected N_c = control_points + spline_order - 1 = {n_c} coefficients, found {}",
                u.len()
            ),
        );
    }
    for (i, v) in u.iter().enumerate() {
        if i == 0 && *v != 0.0 {
            is.push(path.index(0), format!("expected 0 (the deflection starts at zero), found {v}"));
        } else if !(v.is_finite() && v.abs() <= 30.0) {
            is.push(path.index(i), format!("expected a coefficient in [-30, 30] deg, found {v}"));
        }
    }
}

/// The optimiser's stopping tests, iteration cap and finite-difference step.
fn optimiser_settings(is: &mut Issues, at: &FieldPath, o: &OptimalSpec) {
    if !(o.tolerance.is_finite() && o.tolerance > 0.0 && o.tolerance < 1.0) {
        is.push(at.key("tolerance"), format!("expected a number in (0, 1), found {}", o.tolerance));
    }
    if !(o.absolute_tolerance.is_finite() && o.absolute_tolerance >= 0.0 && o.absolute_tolerance < 1.0) {
        is.push(
            at.key("absolute_tolerance"),
            format!("expected a number in [0, 1), found {}", o.absolute_tolerance),
        );
    }
    is.at_least(at, "max_iterations", o.max_iterations, 1);
    let step = o.gradient.step;
    if !(step.is_finite() && step > 0.0 && step < 1.0) {
        is.push(at.key("gradient").key("step"), format!("expected a number in (0, 1), found {step}"));
    }
}
