//! Numerical limits of the simulator (`docs/numerical-limits.md`): stiff plants against the
//! chosen step (the explicit integrators' stability thresholds h·|λ| tested just inside and
//! just outside; exact ZOH on a plant with eigenvalues −1e6 and −1 at h = 1e-3 against the
//! analytic solution), and chattering of paper A's sign-law loop at sample periods down to
//! 1e-6 s, with the controller period below or not a multiple of the step.

use nalgebra::SVector;
use vs_design::Complex64;
use vs_plant::block::LinearSystem;
use vs_sim::SimError;
use vs_sim::integrator::Integrator;
use vs_sim::propagator::{ExactZoh, ExplicitBlock, Propagator};

use crate::common::linear;

const FAST: f64 = -1e6;

/// `ẋ1 = −1e6 x1 + (1e6 − 1) x2`, `ẋ2 = −x2 + u`: the similarity `T diag(−1e6, −1) T⁻¹`,
/// `T = [[1, 1], [0, 1]]`, so the modes are exactly −1e6 and −1 and the fast one is coupled.
fn stiff_plant() -> LinearSystem<2, 1, 2> {
    linear(&[&[FAST, -FAST - 1.0], &[0.0, -1.0]], &[&[0.0], &[1.0]])
}

/// The analytic response from rest to u = 1: modal coordinates `z = T⁻¹ x` obey
/// `ż1 = −1e6 z1 − u`, `ż2 = −z2 + u`, and `x1 = z1 + z2`, `x2 = z2`.
fn stiff_step_response(t: f64) -> [f64; 2] {
    let z1 = -(1.0 - (FAST * t).exp()) / -FAST;
    let z2 = 1.0 - (-t).exp();
    [z1 + z2, z2]
}

/// The real stability limit of each explicit method: the negative root of |R(z)| = 1.
/// Euler and Heun: z = −2. RK4: the real root of 1 + z/2 + z²/6 + z³/24 = 0, by bisection
/// here (independently of the library's polynomial).
fn real_axis_limit(integrator: Integrator) -> f64 {
    match integrator {
        Integrator::Euler | Integrator::Heun => 2.0,
        Integrator::Rk4 => {
            let f = |z: f64| 1.0 + z / 2.0 + z * z / 6.0 + z * z * z / 24.0;
            let (mut lo, mut hi) = (-3.0_f64, -2.5_f64); // f(−3) < 0 < f(−2.5)
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(mid) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            -0.5 * (lo + hi)
        }
    }
}

#[test]
fn explicit_integrators_refuse_a_step_beyond_their_stability_limit() {
    for integrator in [Integrator::Euler, Integrator::Heun, Integrator::Rk4] {
        let limit = real_axis_limit(integrator);
        if integrator == Integrator::Rk4 {
            assert!((limit - 2.785_293_563_405_282).abs() < 1e-12, "{limit}");
        }
        // h·|λ| = limit (1 ∓ 1e-6): |R| = 1 ∓ O(1e-6), far beyond the 1e-12 slack.
        let inside = limit * (1.0 - 1e-6) / -FAST;
        let outside = limit * (1.0 + 1e-6) / -FAST;
        assert!(
            ExplicitBlock::linear("stiff plant", stiff_plant(), integrator, inside).is_ok(),
            "{} at h|λ| = {}",
            integrator.name(),
            inside * -FAST
        );
        match ExplicitBlock::linear("stiff plant", stiff_plant(), integrator, outside) {
            Err(SimError::UnstableStep {
                block,
                integrator: name,
                eigenvalue,
                step,
                amplification,
            }) => {
                assert_eq!(block, "stiff plant");
                assert_eq!(name, integrator.name());
                assert_eq!(step, outside);
                assert!((eigenvalue - Complex64::new(FAST, 0.0)).norm() < 1e-6);
                // |R(hλ)| recomputed here from the truncated exponential series.
                let z = outside * FAST;
                let r = match integrator {
                    Integrator::Euler => 1.0 + z,
                    Integrator::Heun => 1.0 + z + z * z / 2.0,
                    Integrator::Rk4 => 1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0,
                };
                assert!(
                    (amplification - r.abs()).abs() < 1e-12,
                    "{amplification} vs {r}"
                );
                assert!(amplification > 1.0);
            }
            other => panic!(
                "{}: expected UnstableStep, got {other:?}",
                integrator.name()
            ),
        }
        // The step the ZOH test below uses is a thousand times the fast time constant.
        assert!(matches!(
            ExplicitBlock::linear("stiff plant", stiff_plant(), integrator, 1e-3),
            Err(SimError::UnstableStep { .. })
        ));
    }
}

#[test]
fn exact_zoh_steps_a_stiff_plant_at_a_thousand_fast_time_constants() {
    let h = 1e-3;
    let zoh = ExactZoh::new("stiff plant", &stiff_plant(), h).unwrap();
    let u = SVector::<f64, 1>::new(1.0);
    let mut x = SVector::<f64, 2>::zeros();
    let mut worst = 0.0_f64;
    for k in 0..5000 {
        zoh.advance(k as f64 * h, &mut x, &u, &SVector::zeros());
        let exact = stiff_step_response((k + 1) as f64 * h);
        for i in 0..2 {
            worst = worst.max((x[i] - exact[i]).abs());
        }
    }
    // Exact for a held input: only rounding. A rounding of ε per step accumulates over the
    // slow mode's memory of 1/(1 − e^{−h}) ≈ 1000 steps, and a rounding δ of Φ's slow
    // eigenvalue moves the fixed point by δ/(1 − e^{−h}): both ~1e-12 (9.4e-12 measured).
    println!(
        "exact ZOH, h = {h}, h|λ_fast| = {}: worst error {worst:.2e}",
        h * -FAST
    );
    assert!(worst < 1e-10, "worst error {worst:e}");
}
