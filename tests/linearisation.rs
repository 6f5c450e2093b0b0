//! The linearised UVLM step against central differences of the nonlinear step (issue 18;
//! docs/REFERENCES.md, "Linearised UVLM step (central differences)"):
//! one step from an equilibrium of a bent, swept, side-slipping wing with an aileron, the
//! change of the bound circulation per unit change of every surface coordinate, surface
//! velocity, deflection and deflection rate, and of the station loads to all of these, the
//! wake circulations, the reference points and dΓ/dt. Reference: the nonlinear
//! `uvlm::step`, central differences with h = 1e-5; tolerance 1e-6 relative to the largest
//! column. Then the beam–lattice transfer against the coupled model's own path.

/// Central-difference step (m, m/s, rad, rad/s, m²/s).
const FD_STEP: f64 = 1e-5;

/// Vortex core radius of the case (m). The kernel's core term δ²|r0|² acts near the whole
/// line of a segment, its extension included, where the induced velocity varies on the
/// scale δ; the collinear chordwise edges put every edge midpoint on such extensions, so
/// central differences of the loads need h ≪ δ. With the default δ = 1e-4 m no h is both
/// that small and above the round-off of the on-line self-induced terms (the best, 1e-6,
/// gives 1e-6); at δ = 1e-2 m (a hundredth of the chord) h = 1e-5 is both. The
/// linearisation is exact for any δ.
const CORE_RADIUS_M: f64 = 1e-2;

use flexwing::linear::WakeGeometry::Convected;
use flexwing::linear::{NonPenetration, StationLoads, linearise_non_penetration, linearise_station_loads};
use flexwing::uvlm::{
    ControlSurfaceSpec, Inputs, Lattice, RigidWing, Section, UvlmSettings, UvlmState, UvlmWorkspace,
    convective_time_step, solve_steady, step,
};
use nalgebra::{DMatrix, DVector, Vector3};

/// A wing of aspect ratio 6 at 0.08 rad, bent (z = 0.04 x²) and swept back (y = −0.1 |x|),
/// 8 spanwise panels, an aileron on stations 5–7 hinged at 75 % chord.
fn bent_wing() -> (Lattice, Vec<Section>) {
    let mut sections = RigidWing::with_aspect_ratio(6.0, 1.0, 0.08, 8, false).sections();
    for s in &mut sections {
        let x = s.position.x;
        s.position.z += 0.04 * x * x;
        s.position.y -= 0.1 * x.abs();
    }
    let aileron = ControlSurfaceSpec { station_start: 5, station_end: 7, hinge_fraction: 0.75 };
    let lattice = Lattice::new(4, &sections, &[aileron]).unwrap();
    (lattice, sections)
}

/// Everything one step reads, owned so that one entry can be perturbed.
#[derive(Clone)]
struct StepInputs {
    surface: Vec<Vector3<f64>>,
    surface_velocity: Vec<Vector3<f64>>,
    reference_points: Vec<Vector3<f64>>,
    deflection: Vec<f64>,
    deflection_rate: Vec<f64>,
    free_stream: Vector3<f64>,
    dt: f64,
}

impl StepInputs {
    fn inputs(&self) -> Inputs<'_> {
        Inputs {
            surface: &self.surface,
            surface_velocity: &self.surface_velocity,
            reference_points: &self.reference_points,
            free_stream: self.free_stream,
            frame_angular_velocity: Vector3::zeros(),
            deflection: &self.deflection,
            deflection_rate: &self.deflection_rate,
            gust: None,
            dt: self.dt,
        }
    }
}

#[derive(Clone)]
struct Case {
    lattice: Lattice,
    equilibrium: StepInputs,
    state: UvlmState,
    settings: UvlmSettings,
}

/// The steady solution with a frozen wake exactly as long as the unsteady wake, so that a
/// step from it is an equilibrium (the new circulation equals the old to round-off).
fn case() -> Case {
    let (lattice, sections) = bent_wing();
    let nv = (lattice.m + 1) * lattice.n_stations;
    let (speed, rows) = (20.0, 40);
    let dt = convective_time_step(1.0, lattice.m, speed);
    let mut surface = vec![Vector3::zeros(); nv];
    lattice.surface_from_sections(&sections, &mut surface);
    let equilibrium = StepInputs {
        surface,
        surface_velocity: vec![Vector3::zeros(); nv],
        reference_points: sections.iter().map(|s| s.position).collect(),
        deflection: vec![0.0],
        deflection_rate: vec![0.0],
        free_stream: Vector3::new(1.5, -speed, 0.0),
        dt,
    };
    let free_stream_speed = equilibrium.free_stream.norm();
    let settings = UvlmSettings {
        steady_wake_length_m: Some(rows as f64 * free_stream_speed * dt),
        core_radius_m: CORE_RADIUS_M,
        parallel: false,
        ..UvlmSettings::default()
    };
    let steady = solve_steady(&lattice, &equilibrium.inputs(), &settings).unwrap();
    let state = UvlmState::from_steady(&lattice, &steady, &equilibrium.inputs(), rows).unwrap();
    Case { lattice, equilibrium, state, settings }
}

/// Bound circulation (m²/s) and station loads (`F_0, M_0, F_1, …`, N and N m) after one
/// nonlinear step from the case's state.
fn step_once(case: &Case, inputs: &StepInputs) -> (DVector<f64>, DVector<f64>) {
    let mut state = case.state.clone();
    let mut ws = UvlmWorkspace::new(&case.lattice, state.max_wake);
    step(&case.lattice, &mut state, &inputs.inputs(), &case.settings, &mut ws).unwrap();
    let f = &ws.forces;
    let loads =
        f.station_force.iter().zip(&f.station_moment).flat_map(|(a, b)| [a.x, a.y, a.z, b.x, b.y, b.z]);
    (DVector::from_vec(state.gamma_bound), DVector::from_iterator(6 * f.station_force.len(), loads))
}

/// Bound circulation after one nonlinear step (m²/s).
fn stepped(case: &Case, inputs: &StepInputs) -> DVector<f64> {
    step_once(case, inputs).0
}

/// Central differences of the stepped circulation (first) and station loads (second), one
/// column per perturbed entry of the case.
fn differences(
    case: &Case,
    entries: usize,
    perturb: impl Fn(&mut Case, usize, f64),
) -> (DMatrix<f64>, DMatrix<f64>) {
    let h = FD_STEP;
    let (n, rows) = (case.lattice.n_active(), 6 * case.lattice.n_stations);
    let (mut gamma, mut loads) = (DMatrix::zeros(n, entries), DMatrix::zeros(rows, entries));
    for k in 0..entries {
        let (mut plus, mut minus) = (case.clone(), case.clone());
        perturb(&mut plus, k, h);
        perturb(&mut minus, k, -h);
        let ((gp, lp), (gm, lm)) =
            (step_once(&plus, &plus.equilibrium), step_once(&minus, &minus.equilibrium));
        gamma.set_column(k, &((gp - gm) / (2.0 * h)));
        loads.set_column(k, &((lp - lm) / (2.0 * h)));
    }
    (gamma, loads)
}

/// `δΓ_b = −A⁻¹ (∂R/∂x)` for the block `d_r` (the wake's circulation does not change in
/// the first step).
fn linear_response(lin: &NonPenetration, d_r: &DMatrix<f64>) -> DMatrix<f64> {
    -lin.aic.clone().lu().solve(d_r).unwrap()
}

/// Largest column error relative to the largest column of the reference.
fn relative_error(linear: &DMatrix<f64>, reference: &DMatrix<f64>) -> f64 {
    let scale = reference.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
    (linear - reference).column_iter().map(|c| c.norm()).fold(0.0, f64::max) / scale
}

fn set_coordinate(v: &mut [Vector3<f64>], k: usize, h: f64) {
    v[k / 3][k % 3] += h;
}

/// The linear loads of one step for a block `x` of the loads and the matching block `r` of
/// the non-penetration residual: `δL = x + (L_Γ + 3/(2Δt) L_Γ̇) δΓ_b`, `δΓ_b = −A⁻¹ r`
/// (the step's dΓ/dt is the backward difference `(3Γⁿ⁺¹ − 4Γⁿ + Γⁿ⁻¹)/(2Δt)`).
fn chained(
    case: &Case,
    loads: &StationLoads,
    np: &NonPenetration,
    x: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> DMatrix<f64> {
    let per_circulation = &loads.bound + &loads.bound_rate * (1.5 / case.equilibrium.dt);
    x + per_circulation * linear_response(np, r)
}

fn linearised(case: &Case) -> (NonPenetration, StationLoads) {
    let inputs = case.equilibrium.inputs();
    let np =
        linearise_non_penetration(&case.lattice, &case.state, &inputs, &case.settings, Convected).unwrap();
    let loads =
        linearise_station_loads(&case.lattice, &case.state, &inputs, &case.settings, Convected).unwrap();
    (np, loads)
}

#[test]
fn the_equilibrium_is_one() {
    let case = case();
    let gamma = stepped(&case, &case.equilibrium);
    let before = DVector::from_column_slice(&case.state.gamma_bound);
    let change = (&gamma - &before).norm() / before.norm();
    eprintln!("equilibrium: relative change of Γ over one step {change:.2e}");
    assert!(change < 1e-10, "{change:e}");
}

#[test]
fn equilibrium_loads_are_the_step_loads() {
    let case = case();
    let (_, loads) = linearised(&case);
    let stepped = step_once(&case, &case.equilibrium).1;
    let err = (DVector::from_column_slice(&loads.value) - &stepped).norm() / stepped.norm();
    eprintln!("L₀ against the step's loads: relative error {err:.2e}");
    assert!(err < 1e-10, "{err:e}");
}

/// Check one block of the circulation and of the loads against their central differences.
fn check(name: &str, gamma: (&DMatrix<f64>, &DMatrix<f64>), loads: (&DMatrix<f64>, &DMatrix<f64>)) {
    let (eg, el) = (relative_error(gamma.0, gamma.1), relative_error(loads.0, loads.1));
    eprintln!("{name}: {} columns, relative error of δΓ {eg:.2e}, of δL {el:.2e}", gamma.1.ncols());
    assert!(eg < 1e-6 && el < 1e-6, "{name}: {eg:e}, {el:e}");
}

/// The blocks of an input of the step: its non-penetration block `r` and load block `x`.
fn check_input(
    name: &str,
    case: &Case,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
    fd: (DMatrix<f64>, DMatrix<f64>),
) {
    let (np, loads) = linearised(case);
    check(name, (&linear_response(&np, r), &fd.0), (&chained(case, &loads, &np, x, r), &fd.1));
}

#[test]
fn surface_blocks_match_the_nonlinear_step() {
    let case = case();
    let (np, loads) = linearised(&case);
    let coords = 3 * case.equilibrium.surface.len();
    let fd = differences(&case, coords, |c, k, h| set_coordinate(&mut c.equilibrium.surface, k, h));
    check_input("ζ", &case, &np.surface, &loads.surface, fd);
    let fd = differences(&case, coords, |c, k, h| set_coordinate(&mut c.equilibrium.surface_velocity, k, h));
    check_input("ζ̇", &case, &np.surface_velocity, &loads.surface_velocity, fd);
}

#[test]
fn control_blocks_match_the_nonlinear_step() {
    let case = case();
    let (np, loads) = linearised(&case);
    let fd = differences(&case, 1, |c, _, h| c.equilibrium.deflection[0] += h);
    check_input("β", &case, &np.deflection, &loads.deflection, fd);
    let fd = differences(&case, 1, |c, _, h| c.equilibrium.deflection_rate[0] += h);
    check_input("β̇", &case, &np.deflection_rate, &loads.deflection_rate, fd);
}

/// A change of the circulation of wake ring (r, j) before the step is convected to ring
/// (r + 1, j) by the step's shedding: its effect is column `(r + 1) C + j` of the wake
/// blocks.
#[test]
fn wake_blocks_match_the_nonlinear_step() {
    let case = case();
    let (np, loads) = linearised(&case);
    let (m, nc) = (case.lattice.m, case.lattice.n_panel_columns());
    let shifted = (case.state.n_wake - 1) * nc;
    let fd = differences(&case, shifted, |c, q, h| c.state.gamma[m * nc + q] += h);
    let r = np.wake_aic.columns(nc, shifted).into_owned();
    let x = loads.wake.columns(nc, shifted).into_owned();
    check_input("Γ_w", &case, &r, &x, fd);
}

/// The wake's geometry: the step convects wake vertex row `M + k` of the state (row M the
/// trailing edge's previous position) to row `M + 1 + k` with the free stream, so moving a
/// vertex before the step moves it after the step by the same amount: column
/// `3 (k (C + 1) + c) + d` of the wake-geometry blocks.
#[test]
fn wake_geometry_blocks_match_the_nonlinear_step() {
    let case = case();
    let (np, loads) = linearised(&case);
    let (m, cols) = (case.lattice.m, case.lattice.columns.len());
    let moved = 3 * case.state.n_wake * cols;
    let fd = differences(&case, moved, |c, k, h| {
        let flat = m * cols + k / 3;
        [&mut c.state.grid.x, &mut c.state.grid.y, &mut c.state.grid.z][k % 3][flat] += h;
    });
    check_input("ζ_w", &case, &np.wake_geometry, &loads.wake_geometry, fd);
}

/// Γⁿ⁻¹ enters the step's loads through dΓ/dt alone, with weight 1/(2Δt); the reference
/// points only through the moments. Neither moves the circulation (its central difference
/// below 1e-9 of Γ₀ per unit input).
#[test]
fn rate_and_reference_point_blocks_match_the_nonlinear_step() {
    let case = case();
    let (_, loads) = linearised(&case);
    let gamma_scale = DVector::from_column_slice(&case.state.gamma_bound).norm();
    let n = case.lattice.n_active();
    let points = 3 * case.lattice.n_stations;
    let rate = differences(&case, n, |c, u, h| c.state.gamma_bound_prev[u] += h);
    let refs =
        differences(&case, points, |c, k, h| set_coordinate(&mut c.equilibrium.reference_points, k, h));
    for (name, linear, fd) in [
        ("dΓ/dt", &loads.bound_rate / (2.0 * case.equilibrium.dt), rate),
        ("x", loads.reference_points.clone(), refs),
    ] {
        let (moved, err) = (fd.0.amax() / gamma_scale, relative_error(&linear, &fd.1));
        eprintln!("{name}: {} columns, δΓ {moved:.1e} of Γ₀, relative error of δL {err:.2e}", fd.1.ncols());
        assert!(moved < 1e-9 && err < 1e-6, "{name}: {moved:e}, {err:e}");
    }
}

// ---- The beam–lattice transfer (docs/REFERENCES.md, "Linearised beam–lattice transfer") ----

use flexwing::aeroelastic::model::AeroelasticModel;
use flexwing::beam::BeamState;
use flexwing::beam::assembly::{Assembler, AssemblyInputs};
use flexwing::beam::element::BodyKinematics;
use flexwing::linear::transfer::linearise_transfer;
use flexwing::uvlm::AeroForces;
use flexwing::wing::{HALE_PLANFORM, HALE_SECTION, Planform, SectionProperties, Support, WingDefinition};

/// A swept, tapered, twisted cantilever with dihedral (mirrored lattice), 6 elements, 4
/// chordwise panels, in a bent and twisted state.
fn bent_cantilever() -> (AeroelasticModel, BeamState) {
    let p = Planform {
        taper_ratio: 0.5,
        sweep_rad: 20f64.to_radians(),
        dihedral_rad: 4f64.to_radians(),
        twist_root_rad: 2f64.to_radians(),
        twist_tip_rad: -1f64.to_radians(),
        elastic_axis: 0.4,
        ..HALE_PLANFORM
    };
    let s = SectionProperties::Isotropic(HALE_SECTION);
    let wing = WingDefinition::planform(&p, s.clone(), s, Support::Cantilever, 6);
    let model = AeroelasticModel::new(&wing, false, None, 4, &[]).unwrap();
    let mut state = BeamState::reference(&model.beam);
    for i in 0..model.beam.node_count() {
        let t = i as f64 / 12.0;
        state.q[6 * i + 2] += 0.8 * t * t;
        state.q[6 * i + 3] += 0.3 * t;
        state.q[6 * i + 4] += -0.05 * t;
        state.q[6 * i + 5] += 0.1 * t * t;
    }
    (model, state)
}

/// The lattice surface (`Inputs::surface` layout) and reference points of a beam state.
fn lattice_of(model: &AeroelasticModel, state: &BeamState) -> (DVector<f64>, DVector<f64>) {
    let sections = model.sections(state);
    let lat = &model.lattice;
    let mut surface = vec![Vector3::zeros(); (lat.m + 1) * lat.n_stations];
    lat.surface_from_sections(&sections, &mut surface);
    let flat =
        |v: &[Vector3<f64>]| DVector::from_iterator(3 * v.len(), v.iter().flat_map(|p| [p.x, p.y, p.z]));
    let refs: Vec<_> = sections.iter().map(|s| s.position).collect();
    (flat(&surface), flat(&refs))
}

#[test]
fn transfer_matches_the_coupled_model() {
    let (model, state) = bent_cantilever();
    let assembler = Assembler::new(&model.beam).unwrap();
    let dofs = &assembler.dofs;
    let t = linearise_transfer(&model, &state, dofs);
    let lat = &model.lattice;
    let (h, nq) = (1e-6, dofs.structural);
    let (mut fd_surface, mut fd_refs) =
        (DMatrix::zeros(t.surface.nrows(), nq), DMatrix::zeros(t.reference_points.nrows(), nq));
    let (mut velocity, mut columns) = (DMatrix::zeros(t.surface.nrows(), nq), Vec::new());
    for (node, first) in dofs.node.iter().enumerate() {
        let Some(g) = first else { continue };
        for c in 0..6 {
            let k = g + c;
            columns.push(k);
            let shifted = |s: f64| {
                let mut st = state.clone();
                st.q[6 * node + c] += s;
                lattice_of(&model, &st)
            };
            let ((sp, rp), (sm, rm)) = (shifted(h), shifted(-h));
            fd_surface.set_column(k, &((sp - sm) / (2.0 * h)));
            fd_refs.set_column(k, &((rp - rm) / (2.0 * h)));
            // The surface velocity of a unit rate, through the coupled model's own path.
            let mut moving = state.clone();
            moving.qd[6 * node + c] = 1.0;
            let sections = model.sections(&moving);
            let (v, w) = model.section_velocities(&moving);
            let mut vel = vec![Vector3::zeros(); (lat.m + 1) * lat.n_stations];
            lat.surface_velocities_from_sections(&sections, &v, &w, &mut vel);
            velocity.set_column(
                k,
                &DVector::from_iterator(3 * vel.len(), vel.iter().flat_map(|p| [p.x, p.y, p.z])),
            );
        }
    }
    assert_eq!(columns.len(), nq);
    let err = relative_error(&t.surface, &fd_surface);
    eprintln!("∂ζ/∂q: {nq} columns, relative error {err:.2e}");
    assert!(err < 1e-7, "{err:e}");
    let err = relative_error(&t.reference_points, &fd_refs);
    eprintln!("∂x/∂q: relative error {err:.2e}");
    assert!(err < 1e-9, "{err:e}");
    let err = relative_error(&t.surface, &velocity);
    eprintln!("∂ζ̇/∂q̇: relative error {err:.2e}");
    assert!(err < 1e-12, "{err:e}");
}

/// The generalised forces of station loads: the beam residual with the model's nodal loads
/// minus the residual without them is `−Q` (the residual is linear in the loads).
#[test]
fn transfer_loads_match_the_beam_residual() {
    let (model, state) = bent_cantilever();
    let mut assembler = Assembler::new(&model.beam).unwrap();
    let t = linearise_transfer(&model, &state, &assembler.dofs);
    let ns = model.lattice.n_stations;
    let mut forces = AeroForces::new(&model.lattice);
    for j in 0..ns {
        let x = j as f64;
        // Loads of the order of the bent state's internal forces (EA ≈ 1e10 N), so that the
        // difference of the two residuals is not lost to their round-off.
        forces.station_force[j] = Vector3::new(0.3 * x.sin(), 1.0 + 0.1 * x, 2.0 - 0.2 * x.cos()) * 1e6;
        forces.station_moment[j] = Vector3::new(0.5 - 0.05 * x, 0.2 * x.cos(), -0.1 * x) * 1e6;
    }
    let l = DVector::from_iterator(
        6 * ns,
        forces
            .station_force
            .iter()
            .zip(&forces.station_moment)
            .flat_map(|(f, m)| [f.x, f.y, f.z, m.x, m.y, m.z]),
    );
    let mut residual = |loads: &[flexwing::beam::NodalLoad]| {
        let inputs = AssemblyInputs {
            loads,
            gravity_factor: 0.0,
            prescribed_body: BodyKinematics::at_rest(),
            inertia: false,
        };
        assembler.assemble(&model.beam, &state, &inputs, None).unwrap();
        DVector::from_column_slice(&assembler.residual[..t.loads.nrows()])
    };
    let with = residual(&model.nodal_loads(&forces));
    let without = residual(&[]);
    let q = &t.loads * &l;
    let err = (&without - &with - &q).norm() / q.norm();
    eprintln!("Q = P L against the beam residual: relative error {err:.2e}");
    assert!(err < 1e-12, "{err:e}");
}

/// With a frozen wake geometry the blocks are those of the convected linearisation without
/// the wake-geometry columns (the cheaper kernels used for fixed segments: 1e-12 relative).
#[test]
fn frozen_wake_blocks_equal_the_convected_ones() {
    let case = case();
    let inputs = case.equilibrium.inputs();
    let (np, loads) = linearised(&case);
    let frozen = flexwing::linear::WakeGeometry::Frozen;
    let np_f =
        linearise_non_penetration(&case.lattice, &case.state, &inputs, &case.settings, frozen).unwrap();
    let loads_f =
        linearise_station_loads(&case.lattice, &case.state, &inputs, &case.settings, frozen).unwrap();
    let rel = |a: &DMatrix<f64>, b: &DMatrix<f64>| (a - b).norm() / a.norm();
    let errors = [
        ("R_ζ", rel(&np.surface, &np_f.surface)),
        ("R_ζ̇", rel(&np.surface_velocity, &np_f.surface_velocity)),
        ("A_w", rel(&np.wake_aic, &np_f.wake_aic)),
        ("L_ζ", rel(&loads.surface, &loads_f.surface)),
        ("L_Γ", rel(&loads.bound, &loads_f.bound)),
        ("L_Γw", rel(&loads.wake, &loads_f.wake)),
        ("L_x", rel(&loads.reference_points, &loads_f.reference_points)),
    ];
    eprintln!("frozen against convected: {errors:?}");
    assert_eq!((np_f.wake_geometry.ncols(), loads_f.wake_geometry.ncols()), (0, 0));
    assert!(errors.iter().all(|(_, e)| *e < 1e-12), "{errors:?}");
}
