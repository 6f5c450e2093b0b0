//! The linearised coupled step against the nonlinear time marching (issue 18;
//! docs/REFERENCES.md, "Linear and nonlinear response to a small aileron input"): a coarse
//! σ = 1 HALE cantilever at 15 m/s, 4° pitch, 20 km, with its weight, flies 2 s with a
//! smooth 0.1° aileron pulse. The nonlinear response is the marching with the input minus
//! the marching without it (which removes the equilibrium's residual drift); the linear one
//! steps the linearised system from rest with the same deflections.

use flexwing::aeroelastic::{
    AeroelasticModel, AeroelasticSimulation, AileronInput, AileronLayout, DynamicCouplingSettings,
    FlightCondition, NoInput, StaticCouplingSettings, StepStatus, solve_static_aeroelastic,
};
use flexwing::beam::{BeamState, SolveStatus};
use flexwing::linear::coupled::{LinearAeroelastic, WakeGeometry};
use flexwing::linear::eigen::{Characteristic, structural_guesses};
use flexwing::uvlm::{UvlmSettings, wake_rows};
use flexwing::wing::{Support, WingDefinition};
use nalgebra::{Complex, DVector};

/// A smooth aileron pulse: β_R = A sin²(π t / T) for t < T, zero after (rad).
struct Pulse {
    amplitude_rad: f64,
    length_s: f64,
}

impl AileronInput for Pulse {
    fn deflection(&self, t: f64) -> f64 {
        if t < self.length_s {
            self.amplitude_rad * (std::f64::consts::PI * t / self.length_s).sin().powi(2)
        } else {
            0.0
        }
    }
    fn rate(&self, t: f64) -> f64 {
        let w = std::f64::consts::PI / self.length_s;
        if t < self.length_s { self.amplitude_rad * w * (2.0 * w * t).sin() } else { 0.0 }
    }
}

/// The coarse σ = 1 HALE cantilever at 15 m/s, 4° pitch, 20 km, with its weight, at its
/// static aeroelastic equilibrium, and the marching's settings.
struct Case {
    model: AeroelasticModel,
    flight: FlightCondition,
    dt: f64,
    rows: usize,
    uvlm: UvlmSettings,
    coupling: DynamicCouplingSettings,
    equilibrium: BeamState,
}

fn case() -> Case {
    let (speed, panels, elements) = (15.0, 4, 6);
    let rho = flexwing::atmosphere::standard_atmosphere(20_000.0).unwrap().density_kg_m3;
    let wing = WingDefinition::hale(1.0, 1.0, Support::Cantilever, elements);
    let model =
        AeroelasticModel::new(&wing, true, None, panels, &[AileronLayout::default().surface()]).unwrap();
    let flight = FlightCondition { speed_mps: speed, density_kg_m3: rho, pitch_rad: 4f64.to_radians() };
    let dt = 1.0 / (panels as f64 * speed);
    let rows = wake_rows(10.0, 1.0, speed, dt);
    let uvlm = UvlmSettings {
        rho_kg_m3: rho,
        steady_wake_length_m: Some(rows as f64 * speed * dt),
        parallel: false,
        ..UvlmSettings::default()
    };
    let statics =
        StaticCouplingSettings { tolerance: 1e-10, max_iterations: 200, ..StaticCouplingSettings::default() };
    let eq = solve_static_aeroelastic(&model, &flight, &uvlm, &statics, None).unwrap();
    assert_eq!(eq.status, SolveStatus::Converged);
    let coupling =
        DynamicCouplingSettings { tolerance: 1e-9, max_iterations: 50, ..DynamicCouplingSettings::default() };
    Case { model, flight, dt, rows, uvlm, coupling, equilibrium: eq.state }
}

impl Case {
    /// The nonlinear marching from the equilibrium.
    fn start(&self) -> AeroelasticSimulation<'_> {
        AeroelasticSimulation::new(
            &self.model,
            &self.equilibrium,
            self.flight,
            self.uvlm,
            self.coupling.clone(),
            self.dt,
            self.rows,
        )
        .unwrap()
    }

    /// The linear model about the marching's initial state.
    fn linear(&self, sim: &AeroelasticSimulation<'_>, wake: WakeGeometry) -> LinearAeroelastic {
        LinearAeroelastic::about(sim, wake).unwrap()
    }
}

#[test]
fn linear_response_to_a_small_aileron_pulse_matches_the_nonlinear_marching() {
    let case = case();
    let (model, dt) = (&case.model, case.dt);
    let input = Pulse { amplitude_rad: 0.1f64.to_radians(), length_s: 0.5 };
    let steps = (2.0 / dt).round() as usize;
    let tip = 6 * model.wing.tip_node() + 2;

    // The nonlinear marching with and without the input.
    let (mut with, mut without) = (case.start(), case.start());
    let mut nonlinear = Vec::with_capacity(steps);
    for _ in 0..steps {
        assert_eq!(with.step(&input).unwrap(), StepStatus::Converged);
        assert_eq!(without.step(&NoInput).unwrap(), StepStatus::Converged);
        nonlinear.push(with.beam.q[tip] - without.beam.q[tip]);
    }

    let sim = case.start();
    let linear_response = |wake: WakeGeometry| {
        let linear = case.linear(&sim, wake);
        let tip_dof = linear.dofs.node[model.wing.tip_node()].unwrap() + 2;
        let mut x = linear.rest();
        let mut response = Vec::with_capacity(steps);
        for n in 1..=steps {
            let (beta, rate) = model.deflections(&input, n as f64 * dt);
            x = linear.step(&x, &DVector::from_vec(beta), &DVector::from_vec(rate)).0;
            response.push(x.q[tip_dof]);
        }
        response
    };
    let peak = nonlinear.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let difference = |response: &[f64]| {
        let worst = nonlinear.iter().zip(response).fold(0.0_f64, |a, (n, l)| a.max((n - l).abs()));
        100.0 * worst / peak
    };
    let (convected, frozen) =
        (linear_response(WakeGeometry::Convected), linear_response(WakeGeometry::Frozen));
    let (e_convected, e_frozen) = (difference(&convected), difference(&frozen));
    eprintln!(
        "tip deflection increment over 2 s: peak {peak:.3e} m; largest linear − nonlinear difference {e_convected:.3} % \
         of the peak with the convected wake geometry, {e_frozen:.3} % with the frozen wake"
    );
    for k in (0..steps).step_by(10) {
        let t = (k + 1) as f64 * dt;
        eprintln!(
            "  t {t:.3} s: nonlinear {:+.4e}, linear {:+.4e} (frozen wake {:+.4e})",
            nonlinear[k], convected[k], frozen[k]
        );
    }
    // The convected wake is the exact linearisation of the marching (its difference is of
    // second order: 0.013 % at a fifth of the amplitude); the frozen wake leaves out the
    // first-order effect of the displaced wake (measured 1.03 %).
    assert!(e_convected < 1.0, "{e_convected:.3} %");
    assert!(e_frozen < 2.0, "{e_frozen:.3} %");
}

/// The roots found from the structural modes satisfy the step itself: stepping the real and
/// imaginary parts of the root's state gives z times it (1e-8 relative).
#[test]
fn roots_of_the_characteristic_equation_are_eigenvalues_of_the_step() {
    let case = case();
    let sim = case.start();
    let lin = case.linear(&sim, WakeGeometry::Convected);
    let characteristic = Characteristic::new(&lin);
    let none = DVector::zeros(case.model.lattice.control_surfaces.len());
    for (s0, q0) in structural_guesses(&lin, &case.model.beam, &sim.beam, 4).unwrap() {
        let root = characteristic.root_near(s0, &ch_start(&characteristic, &q0), 1e-8, 40).unwrap();
        let [re, im] = characteristic.states(&root);
        let (re1, im1) = (lin.step(&re, &none, &none).0, lin.step(&im, &none, &none).0);
        let z = root.z;
        let mismatch = |a1: &DVector<f64>, b1: &DVector<f64>, a: &DVector<f64>, b: &DVector<f64>| {
            let want_re = a * z.re - b * z.im;
            let want_im = a * z.im + b * z.re;
            ((a1 - &want_re).norm() + (b1 - &want_im).norm()) / (want_re.norm() + want_im.norm())
        };
        let err_q = mismatch(&re1.q, &im1.q, &re.q, &im.q);
        let err_gamma = mismatch(&re1.gamma, &im1.gamma, &re.gamma, &im.gamma);
        eprintln!(
            "structural guess {:.4} Hz → root {:.4} Hz, ζ {:+.5} in {} iterations; step against z x: q {err_q:.1e}, Γ {err_gamma:.1e}",
            s0.im / (2.0 * std::f64::consts::PI),
            root.freq_hz,
            root.damping_ratio,
            root.iterations
        );
        assert!(err_q < 1e-8 && err_gamma < 1e-8, "{err_q:e} {err_gamma:e}");
    }
}

/// `T'(z)` against central differences of `T(z)` (h = 1e-6), block by block (1e-6 of the
/// block's norm).
#[test]
fn derivative_of_the_characteristic_matrix_matches_central_differences() {
    let case = case();
    let sim = case.start();
    let lin = case.linear(&sim, WakeGeometry::Convected);
    let characteristic = Characteristic::new(&lin);
    let (z, h) = (Complex::new(0.99, 0.05), Complex::new(1e-6, 0.0));
    let derivative = characteristic.matrices(z).1;
    let fd = (characteristic.matrices(z + h).0 - characteristic.matrices(z - h).0) / (h * 2.0);
    let nq = lin.dofs.structural;
    let na = derivative.nrows() - nq;
    for (name, r0, c0, nr, nc) in
        [("ΓΓ", 0, 0, na, na), ("Γq", 0, na, na, nq), ("qΓ", na, 0, nq, na), ("qq", na, na, nq, nq)]
    {
        let exact = derivative.view((r0, c0), (nr, nc)).into_owned();
        let err = (&exact - fd.view((r0, c0), (nr, nc))).norm() / exact.norm();
        eprintln!("T'(z), block {name}: relative error {err:.1e}");
        assert!(err < 1e-6, "{name}: {err:e}");
    }
}

/// The start vector of a real beam shape.
fn ch_start(ch: &Characteristic, q: &nalgebra::DVector<f64>) -> nalgebra::DVector<nalgebra::Complex<f64>> {
    ch.beam_start(&q.map(|v| nalgebra::Complex::new(v, 0.0)))
}
