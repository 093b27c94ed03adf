//! Explicit fixed-step integrators (Euler, Heun, classical RK4) for a
//! [`ContinuousBlock`] with its input held constant over the step, and their linear
//! stability check.
//!
//! For `ẋ = λ x` one step of each method multiplies x by its stability polynomial
//! `R(z)`, `z = hλ`: Euler `1 + z`, Heun `1 + z + z²/2`, RK4 `1 + z + z²/2 + z³/6 + z⁴/24`.
//! [`check_stability`] refuses a step for which `|R(hλ)| > 1` at a stable eigenvalue λ of an
//! LTI block's A, since the discrete trajectory would then grow where the continuous one
//! decays. This serves the plants and reference models of both papers when they are not
//! discretised exactly.

use nalgebra::{SMatrix, SVector};
use vs_design::Complex64;
use vs_design::dense::{eigenvalues, from_static};
use vs_plant::block::ContinuousBlock;

use crate::SimError;

/// Slack allowed on `|R(hλ)| ≤ 1`: a mode placed exactly on the boundary of the region (an
/// undamped oscillator under RK4 at its limit step) is accepted up to rounding.
pub const STABILITY_TOLERANCE: f64 = 1e-12;

/// An explicit one-step method with the input held over the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Forward Euler, order 1.
    Euler,
    /// Heun's method (explicit trapezoidal), order 2.
    Heun,
    /// The classical fourth-order Runge–Kutta method.
    Rk4,
}

impl Integrator {
    /// The method's name, as used in error messages and reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Euler => "Euler",
            Self::Heun => "Heun",
            Self::Rk4 => "RK4",
        }
    }

    /// The order of accuracy p (the global error is O(hᵖ)).
    pub fn order(self) -> u32 {
        match self {
            Self::Euler => 1,
            Self::Heun => 2,
            Self::Rk4 => 4,
        }
    }

    /// The stability polynomial `R(z)`: one step on `ẋ = λ x` maps x to `R(hλ) x`.
    pub fn stability_polynomial(self, z: Complex64) -> Complex64 {
        let one = Complex64::new(1.0, 0.0);
        match self {
            Self::Euler => one + z,
            Self::Heun => one + z * (one + z / 2.0),
            Self::Rk4 => one + z * (one + z / 2.0 * (one + z / 3.0 * (one + z / 4.0))),
        }
    }

    /// Advances `x` from `t` to `t + h` with the input `u` held.
    #[inline]
    pub fn step<B, const N: usize, const M: usize, const P: usize>(
        self,
        block: &B,
        t: f64,
        h: f64,
        x: &mut SVector<f64, N>,
        u: &SVector<f64, M>,
        disturbance: &SVector<f64, N>,
    ) where
        B: ContinuousBlock<N, M, P> + ?Sized,
    {
        let f = |t: f64, x: &SVector<f64, N>| block.derivative(t, x, u) + disturbance;
        match self {
            Self::Euler => {
                *x += f(t, x) * h;
            }
            Self::Heun => {
                let k1 = f(t, x);
                let k2 = f(t + h, &(*x + k1 * h));
                *x += (k1 + k2) * (h / 2.0);
            }
            Self::Rk4 => {
                let half = h / 2.0;
                let k1 = f(t, x);
                let k2 = f(t + half, &(*x + k1 * half));
                let k3 = f(t + half, &(*x + k2 * half));
                let k4 = f(t + h, &(*x + k3 * h));
                *x += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
            }
        }
    }
}

/// Checks `|R(hλ)| ≤ max(1, e^{h Re λ}) + STABILITY_TOLERANCE` for every eigenvalue λ of `a`:
/// the method must not amplify a mode faster than the exact solution does.
///
/// For a decaying mode this is the absolute stability region `|R(hλ)| ≤ 1`. For an undamped
/// or growing mode the bound is the exact growth `e^{h Re λ}` per step, so an undamped
/// oscillator is refused where the method would make it grow (Euler and Heun at any step,
/// RK4 beyond `h|ω| = 2√2`), as a lightly damped one always was; a pure integrator
/// (λ = 0, R = 1) passes.
///
/// # Errors
/// [`SimError::InvalidParameter`] for a step that is not finite and positive;
/// [`SimError::UnstableStep`] naming the first violated mode, its |R(hλ)|, the step and the
/// block; [`SimError::Design`] if the eigenvalue iteration fails.
pub fn check_stability<const N: usize>(
    block: &'static str,
    integrator: Integrator,
    a: &SMatrix<f64, N, N>,
    h: f64,
) -> Result<(), SimError> {
    crate::propagator::check_step(h)?;
    let a = from_static(a);
    for lambda in eigenvalues(a.as_ref())? {
        let exact_growth = (h * lambda.re).exp().max(1.0);
        let amplification = integrator.stability_polynomial(lambda * h).norm();
        if amplification > exact_growth + STABILITY_TOLERANCE {
            return Err(SimError::UnstableStep {
                block,
                integrator: integrator.name(),
                eigenvalue: lambda,
                step: h,
                amplification,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stability_polynomials_match_their_real_axis_limits() {
        // The real stability intervals are known: Euler and Heun end at z = −2, RK4 at
        // z ≈ −2.785293563405 (the real root of R(z) = 1, i.e. of 1 + z/2 + z²/6 + z³/24 = 0).
        for integrator in [Integrator::Euler, Integrator::Heun] {
            let r = integrator
                .stability_polynomial(Complex64::new(-2.0, 0.0))
                .norm();
            assert!((r - 1.0).abs() < 1e-15, "{}", integrator.name());
        }
        let r = Integrator::Rk4
            .stability_polynomial(Complex64::new(-2.785_293_563_405_289, 0.0))
            .norm();
        assert!((r - 1.0).abs() < 1e-12);
        // On the imaginary axis RK4 is stable up to |z| = 2√2: R(2√2 i) has modulus 1.
        let r = Integrator::Rk4
            .stability_polynomial(Complex64::new(0.0, 2.0 * 2.0_f64.sqrt()))
            .norm();
        assert!((r - 1.0).abs() < 1e-12);
    }

    #[test]
    fn stability_check_compares_undamped_and_growing_modes_with_their_exact_growth() {
        // An undamped oscillator with ω = 10: R(jhω) for Euler is 1 + jhω, modulus > 1 for
        // every h > 0; RK4 keeps modulus ≤ 1 up to hω = 2√2.
        let omega = 10.0;
        let oscillator = SMatrix::<f64, 2, 2>::new(0.0, omega, -omega, 0.0);
        for integrator in [Integrator::Euler, Integrator::Heun] {
            assert!(matches!(
                check_stability("plant", integrator, &oscillator, 1e-3),
                Err(SimError::UnstableStep { amplification, .. }) if amplification > 1.0
            ));
        }
        let limit = 2.0 * 2.0_f64.sqrt() / omega;
        assert!(check_stability("plant", Integrator::Rk4, &oscillator, limit * 0.999).is_ok());
        assert!(check_stability("plant", Integrator::Rk4, &oscillator, limit * 1.001).is_err());
        // A double integrator (λ = 0 twice) has R = 1 for every method: accepted.
        let double_integrator = SMatrix::<f64, 2, 2>::new(0.0, 1.0, 0.0, 0.0);
        for integrator in [Integrator::Euler, Integrator::Heun, Integrator::Rk4] {
            assert!(check_stability("plant", integrator, &double_integrator, 0.5).is_ok());
        }
        // A growing mode λ = 1: Euler's 1 + h stays below e^h, accepted; a mode 1 ± 10j under
        // Euler at h = 0.1 grows by |1.1 + j| = 1.487 per step against e^0.1 = 1.105: refused.
        let growing = SMatrix::<f64, 1, 1>::new(1.0);
        assert!(check_stability("plant", Integrator::Euler, &growing, 0.1).is_ok());
        let growing_oscillator = SMatrix::<f64, 2, 2>::new(1.0, 10.0, -10.0, 1.0);
        assert!(check_stability("plant", Integrator::Euler, &growing_oscillator, 0.1).is_err());
    }

    #[test]
    fn stability_check_refuses_fast_mode() {
        // λ = −100: Euler needs h ≤ 0.02.
        let a = SMatrix::<f64, 2, 2>::new(-100.0, 0.0, 0.0, -1.0);
        assert!(check_stability("plant", Integrator::Euler, &a, 0.019).is_ok());
        match check_stability("plant", Integrator::Euler, &a, 0.021) {
            Err(SimError::UnstableStep {
                block: "plant",
                eigenvalue,
                amplification,
                ..
            }) => {
                assert!((eigenvalue.re + 100.0).abs() < 1e-10);
                // |1 + 0.021·(−100)| = 1.1
                assert!((amplification - 1.1).abs() < 1e-9);
            }
            other => panic!("unexpected {other:?}"),
        }
        // The same step is fine for RK4 (limit ≈ 0.02785).
        assert!(check_stability("plant", Integrator::Rk4, &a, 0.027).is_ok());
    }
}
