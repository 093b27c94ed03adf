//! The numerical describing function of any [`ScalarElement`]: drive it with `M sin θ`
//! sampled at N points per period, discard transient periods, and take the first harmonic
//! of one more period by the trapezoid rule on the periodic samples,
//! `b1 = (2/N) Σ u_k sin θ_k`, `a1 = (2/N) Σ u_k cos θ_k`, `N(M) = (b1 + j a1)/M`.
//!
//! The elements of this crate are rate-independent (or memoryless), so the result does not
//! depend on ω. For a smooth output the trapezoid rule on a periodic integrand converges
//! faster than any power of `1/N`; for the piecewise-linear outputs of the hard elements it
//! converges as `O(1/N²)`, with an error set by the jumps of the output's slope (see the
//! integration tests for the bound used).
//!
//! N must be a multiple of 4 so that the input's extrema `θ = π/2, 3π/2` are samples: a
//! play operator's hold level is set by the input peak, and a missed peak would bias it by
//! `O(M/N²)`.

use core::f64::consts::TAU;

use num_complex::Complex64;

use crate::PlantError;
use crate::block::ScalarElement;
use crate::error::positive;

/// Sampling options of [`describing_function`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FourierOptions {
    /// Samples per period N, a multiple of 4, at least 8. Default 4096.
    pub samples_per_period: usize,
    /// Periods discarded before the measured one, so that elements with memory reach their
    /// periodic steady state (one is enough for the play operator and the hysteresis from
    /// any initial state). Default 2.
    pub transient_periods: usize,
    /// Reserved for options to come: build with `..Default::default()` or a constructor.
    #[doc(hidden)]
    pub non_exhaustive: vs_design::NonExhaustive,
}

impl Default for FourierOptions {
    fn default() -> Self {
        Self {
            samples_per_period: 4096,
            transient_periods: 2,
            non_exhaustive: vs_design::NonExhaustive::default(),
        }
    }
}

/// The describing function of `element` at amplitude M, from its simulated response.
///
/// The element is reset first and left in its state at the end of the measured period.
///
/// ```
/// use vs_plant::describing_function::{FourierOptions, describing_function};
/// use vs_plant::nonlinear::Saturation;
/// let mut sat = Saturation::new(-1.0, 1.0)?;
/// let n = describing_function(&mut sat, 0.5, FourierOptions::default())?;
/// assert!((n.re - 1.0).abs() < 1e-12 && n.im.abs() < 1e-12); // linear below the limit
/// # Ok::<(), vs_plant::PlantError>(())
/// ```
///
/// # Errors
/// [`PlantError::InvalidParameter`] for a non-positive or non-finite amplitude (`M`) or a
/// `samples_per_period` that is below 8 or not a multiple of 4.
pub fn describing_function<E: ScalarElement + ?Sized>(
    element: &mut E,
    amplitude: f64,
    config: FourierOptions,
) -> Result<Complex64, PlantError> {
    let amplitude = positive("M", amplitude)?;
    let n = config.samples_per_period;
    if n < 8 || n % 4 != 0 {
        return Err(PlantError::InvalidParameter {
            name: "samples_per_period",
            value: n as f64,
            requirement: "a multiple of 4, at least 8",
        });
    }
    element.reset();
    for _ in 0..config.transient_periods {
        for k in 0..n {
            element.step(amplitude * phase(k, n).0);
        }
    }
    let (mut b1, mut a1) = (0.0, 0.0);
    for k in 0..n {
        let (sin, cos) = phase(k, n);
        let u = element.step(amplitude * sin);
        b1 += u * sin;
        a1 += u * cos;
    }
    let scale = 2.0 / (n as f64 * amplitude);
    Ok(Complex64::new(b1 * scale, a1 * scale))
}

/// `(sin θ_k, cos θ_k)` with `θ_k = 2π k/N`, exact at the quarter periods.
#[inline]
fn phase(k: usize, n: usize) -> (f64, f64) {
    let quarter = n / 4;
    match (k % quarter, k / quarter) {
        (0, 0) => (0.0, 1.0),
        (0, 1) => (1.0, 0.0),
        (0, 2) => (0.0, -1.0),
        (0, _) => (-1.0, 0.0),
        _ => (TAU * k as f64 / n as f64).sin_cos(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nonlinear::Relay;

    #[test]
    fn relay_with_hysteresis_matches_its_closed_form() {
        // Ideal relay ±1 with switching at ±h: N = (4/(πM)) (√(1 − (h/M)²) − j h/M).
        // The output is a square wave whose two switching instants are late by at most one
        // sample Δθ = 2π/N. Moving a jump of height 2 by Δθ changes b1 and a1 by at most
        // 2Δθ/π each, so |ΔN| ≤ 2 · √2 · 2Δθ/(πM) = 8√2/(N M) ≈ 1.7e-4 for N = 2¹⁶.
        let (h, amplitude) = (0.3, 1.0);
        let mut relay = Relay::new(h, -h, 1.0, -1.0, false).unwrap();
        let config = FourierOptions {
            samples_per_period: 1 << 16,
            transient_periods: 1,
            ..Default::default()
        };
        let n = describing_function(&mut relay, amplitude, config).unwrap();
        let r = h / amplitude;
        let exact =
            Complex64::new((1.0 - r * r).sqrt(), -r) * (4.0 / (core::f64::consts::PI * amplitude));
        assert!((n - exact).norm() < 3e-4, "{n} vs {exact}");
    }

    #[test]
    fn rejects_bad_config() {
        let mut relay = Relay::new(0.1, -0.1, 1.0, -1.0, false).unwrap();
        let bad = FourierOptions {
            samples_per_period: 10,
            transient_periods: 1,
            ..Default::default()
        };
        assert!(matches!(
            describing_function(&mut relay, 1.0, bad),
            Err(PlantError::InvalidParameter {
                name: "samples_per_period",
                ..
            })
        ));
        assert!(matches!(
            describing_function(&mut relay, -1.0, FourierOptions::default()),
            Err(PlantError::InvalidParameter { name: "M", .. })
        ));
    }
}
