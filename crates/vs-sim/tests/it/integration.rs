//! Accuracy of the explicit integrators and of the exact ZOH propagator.

use nalgebra::{SMatrix, SVector};
use vs_design::dense::{from_static, to_static};
use vs_design::expm::matrix_exponential;
use vs_sim::integrator::Integrator;
use vs_sim::propagator::{ExactZoh, ExplicitBlock, ParameterChange, Propagator};

use crate::common::linear;

/// A damped oscillator, ω ≈ 2 rad/s, ζ = 0.1.
fn oscillator() -> vs_plant::block::LinearSystem<2, 1, 2> {
    linear(&[&[0.0, 1.0], &[-4.0, -0.4]], &[&[0.0], &[1.0]])
}

/// `e^{A T} x0` by the Padé matrix exponential: an independent algorithm from the
/// Runge–Kutta stepping checked against it.
fn exact_free_response(a: &SMatrix<f64, 2, 2>, x0: &SVector<f64, 2>, t: f64) -> SVector<f64, 2> {
    let at = from_static(&(a * t));
    let e: SMatrix<f64, 2, 2> =
        to_static("e^At", matrix_exponential(at.as_ref()).unwrap().as_ref()).unwrap();
    e * x0
}

fn integrate(integrator: Integrator, h: f64, t_end: f64) -> SVector<f64, 2> {
    let block = ExplicitBlock::linear::<2, 1, 2>("plant", oscillator(), integrator, h).unwrap();
    let mut x = SVector::<f64, 2>::new(1.0, 0.0);
    let n = (t_end / h).round() as usize;
    for k in 0..n {
        Propagator::<2, 1, 2>::advance(
            &block,
            k as f64 * h,
            &mut x,
            &SVector::zeros(),
            &SVector::zeros(),
        );
    }
    x
}

#[test]
fn orders_of_convergence_on_an_lti_block() {
    // Global error ∝ hᵖ: halving h divides it by 2ᵖ. The observed ratios approach 2, 4, 16
    // as h → 0; at the steps used the higher-order terms move them by a few per cent, so a
    // ±15 % band on the ratio is both safe and sharp enough to tell the orders apart.
    let a = SMatrix::<f64, 2, 2>::new(0.0, 1.0, -4.0, -0.4);
    let x0 = SVector::<f64, 2>::new(1.0, 0.0);
    let t_end = 2.0;
    let exact = exact_free_response(&a, &x0, t_end);
    for (integrator, h) in [
        (Integrator::Euler, 0.002),
        (Integrator::Heun, 0.01),
        (Integrator::Rk4, 0.05),
    ] {
        let e1 = (integrate(integrator, h, t_end) - exact).norm();
        let e2 = (integrate(integrator, h / 2.0, t_end) - exact).norm();
        let ratio = e1 / e2;
        let expected = 2.0_f64.powi(integrator.order() as i32);
        eprintln!(
            "{}: h = {h}, error {e1:.3e}, h/2: {e2:.3e}, ratio {ratio:.3}",
            integrator.name()
        );
        assert!(
            (ratio / expected - 1.0).abs() < 0.15,
            "{}: ratio {ratio}, expected {expected}",
            integrator.name()
        );
    }
}

#[test]
fn exact_zoh_matches_rk4_at_a_tiny_step_under_forcing() {
    // One ZOH step of h = 0.1 against 1000 RK4 sub-steps of 1e-4 with the same held u and
    // disturbance d: the RK4 error is of order (1e-4 · 2)⁴ ≈ 1e-15 per unit time.
    let plant = oscillator();
    let h = 0.1;
    let zoh = ExactZoh::<2, 1, 2>::new("plant", &plant, h).unwrap();
    let fine = ExplicitBlock::new("plant", plant, Integrator::Rk4, 1e-4).unwrap();
    let u = SVector::<f64, 1>::new(0.7);
    let d = SVector::<f64, 2>::new(-0.3, 0.2);
    let mut x_zoh = SVector::<f64, 2>::new(1.0, -0.5);
    let mut x_rk = x_zoh;
    for step in 0..20 {
        zoh.advance(step as f64 * h, &mut x_zoh, &u, &d);
        for sub in 0..1000 {
            Propagator::<2, 1, 2>::advance(
                &fine,
                step as f64 * h + sub as f64 * 1e-4,
                &mut x_rk,
                &u,
                &d,
            );
        }
    }
    eprintln!("ZOH vs RK4 (1e-4) after 2 s: {:.3e}", (x_zoh - x_rk).norm());
    assert!((x_zoh - x_rk).norm() < 1e-11, "{}", (x_zoh - x_rk).norm());
}

#[test]
fn parameter_change_switches_discretisation_at_its_time() {
    // ẋ = −x + u before t = 1, ẋ = −3 x + 2 u after, u = 1 held, x(0) = 0. Closed form:
    // x(1) = 1 − e^{−1}; after, x(t) = 2/3 + (x(1) − 2/3) e^{−3 (t − 1)}.
    let plant = linear::<1, 1>(&[&[-1.0]], &[&[1.0]]);
    let change = ParameterChange {
        time: 1.0,
        a: SMatrix::<f64, 1, 1>::new(-3.0),
        b: SMatrix::<f64, 1, 1>::new(2.0),
    };
    let h = 0.01;
    let zoh = ExactZoh::<1, 1, 1>::with_changes("plant", &plant, h, &[change]).unwrap();
    assert!((zoh.phi_at(0.5)[0] - (-h).exp()).abs() < 1e-15);
    assert!((zoh.phi_at(1.0)[0] - (-3.0 * h).exp()).abs() < 1e-15);
    assert!((zoh.gamma_at(1.5)[0] - 2.0 / 3.0 * (1.0 - (-3.0 * h).exp())).abs() < 1e-15);
    let mut x = SVector::<f64, 1>::zeros();
    let u = SVector::<f64, 1>::new(1.0);
    for k in 0..200 {
        zoh.advance(k as f64 * h, &mut x, &u, &SVector::zeros());
    }
    let x1 = 1.0 - (-1.0_f64).exp();
    let expected = 2.0 / 3.0 + (x1 - 2.0 / 3.0) * (-3.0_f64).exp();
    // 200 exact steps: only rounding, ~200 ulps at most.
    assert!((x[0] - expected).abs() < 1e-13, "{}", x[0] - expected);
    let bad = ParameterChange {
        time: 0.0,
        ..change
    };
    assert!(matches!(
        ExactZoh::<1, 1, 1>::with_changes("plant", &plant, h, &[bad]),
        Err(vs_sim::SimError::InvalidParameter {
            name: "change time",
            ..
        })
    ));
}

/// Property: the exact ZOH step of random stable systems (n = 4, two inputs, random step
/// sizes) agrees with RK4 at a step 1000 times finer (seeded).
#[test]
fn exact_zoh_matches_fine_rk4_on_random_stable_systems() {
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    use vs_design::dense::eigenvalues;
    use vs_plant::block::LinearSystem;
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: 32,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[5; 32]),
    );
    let cases = (
        proptest::collection::vec(-2.0f64..2.0, 16),
        proptest::collection::vec(-1.0f64..1.0, 8),
        1e-3f64..0.2,
    );
    runner
        .run(&cases, |(a_entries, b_entries, h)| {
            let mut a = SMatrix::<f64, 4, 4>::from_row_slice(&a_entries);
            // Shift the spectrum into the left half-plane (abscissa at most −0.5).
            let abscissa = eigenvalues(from_static(&a).as_ref())
                .unwrap()
                .iter()
                .map(|l| l.re)
                .fold(f64::NEG_INFINITY, f64::max);
            a -= SMatrix::<f64, 4, 4>::identity() * (abscissa + 0.5).max(0.0);
            let b = SMatrix::<f64, 4, 2>::from_row_slice(&b_entries);
            let sys = vs_design::StateSpace::from_pair(from_static(&a), from_static(&b)).unwrap();
            let block = LinearSystem::<4, 2, 4>::from_state_space(&sys).unwrap();
            let zoh = ExactZoh::<4, 2, 4>::new("plant", &block, h).unwrap();
            let sub = h / 1000.0;
            let fine = ExplicitBlock::new("plant", block, Integrator::Rk4, sub).unwrap();
            let u = SVector::<f64, 2>::new(0.4, -0.9);
            let d = SVector::<f64, 4>::zeros();
            let mut x_zoh = SVector::<f64, 4>::new(1.0, -0.5, 0.25, 2.0);
            let mut x_rk = x_zoh;
            zoh.advance(0.0, &mut x_zoh, &u, &d);
            for k in 0..1000 {
                Propagator::<4, 2, 4>::advance(&fine, k as f64 * sub, &mut x_rk, &u, &d);
            }
            // RK4's local error is O((‖A‖ sub)⁵) per sub-step, ‖A‖ ≲ 10 here: far below 1e-10
            // relative; rounding over 1000 sub-steps is about 1e-13.
            let err = (x_zoh - x_rk).norm() / x_rk.norm().max(1.0);
            prop_assert!(err < 1e-10, "h = {h}: relative difference {err:e}");
            Ok(())
        })
        .unwrap();
}
