//! The first-order approximation `N ≈ K/(Ts + 1)` of paper A (eqs (4) and Appendix I), its
//! fit to a describing function at a frequency, and the inverse of that fit for backlash.
//!
//! At `s = jω`, `K/(1 + jωT)` has magnitude `K/√(1 + ω²T²)` (the paper prints
//! `K/(1 + ω²T²)`, without the square root) and phase `φ = −atan(ωT)`. Matching both to
//! `N = |N| e^{jφ}`, with `Re N > 0` and `φ ∈ (−π/2, 0]`:
//!
//! - `ωT = tan(−φ) = −Im N / Re N`, so `T = −Im N / (ω Re N)`;
//! - `K = |N| √(1 + ω²T²) = |N| / cos φ = |N|² / Re N`.
//!
//! For backlash `N = m n(r)` depends on the ratio `r = D/M` only, so `K/m = |n|²/Re n` is a
//! function of r alone (1 at r = 0, decreasing to 0 as r → 1) and `ωT = −Im n/Re n` too
//! (0 at r = 0, increasing without bound). The inverse therefore solves `K/m = |n(r)|²/Re n(r)`
//! for r by bisection, then gives `ω = (−Im n/Re n)/T`.

use num_complex::Complex64;

use super::backlash::{BacklashSine, normalised};
use crate::PlantError;
use crate::error::{non_negative, positive};

/// The gain K and time constant T of `K/(Ts + 1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrderFit {
    /// The static gain K.
    pub gain: f64,
    /// The time constant T.
    pub time_constant: f64,
}

impl FirstOrderFit {
    /// The frequency response `K/(1 + jωT)`.
    pub fn response(&self, omega: f64) -> Complex64 {
        Complex64::new(self.gain, 0.0) / Complex64::new(1.0, omega * self.time_constant)
    }
}

/// The ratio `r = D/M` and the frequency ω at which the backlash describing function has a
/// given first-order fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BacklashOperatingPoint {
    /// `D/M`, in `(0, 1)`.
    pub ratio: f64,
    /// The frequency ω in rad/s.
    pub omega: f64,
}

/// Fits `K/(Ts + 1)` to the complex gain `n` at frequency `omega > 0` by matching magnitude
/// and phase.
///
/// ```
/// use num_complex::Complex64;
/// use vs_plant::describing_function::first_order_fit;
/// let fit = first_order_fit(Complex64::new(0.5, -0.5), 2.0)?;
/// assert!((fit.gain - 1.0).abs() < 1e-15 && (fit.time_constant - 0.5).abs() < 1e-15);
/// # Ok::<(), vs_plant::PlantError>(())
/// ```
///
/// # Errors
/// [`PlantError::InvalidParameter`] for a non-positive or non-finite `omega` (`ω`); for a
/// real part of `n` that is not finite and positive (`Re N`, with its value: N = 0, the
/// amplitude inside the gap, lands here); for a non-finite imaginary part (`Im N`); for a
/// phase lead, `Im N > 0` (`arg N`, with its phase).
pub fn first_order_fit(n: Complex64, omega: f64) -> Result<FirstOrderFit, PlantError> {
    let omega = positive("ω", omega)?;
    if !(n.re.is_finite() && n.re > 0.0) {
        return Err(PlantError::InvalidParameter {
            name: "Re N",
            value: n.re,
            requirement: "finite and > 0",
        });
    }
    if !n.im.is_finite() {
        return Err(PlantError::InvalidParameter {
            name: "Im N",
            value: n.im,
            requirement: "finite",
        });
    }
    if n.im > 0.0 {
        return Err(PlantError::InvalidParameter {
            name: "arg N",
            value: n.arg(),
            requirement: "a phase lag in (−π/2, 0]",
        });
    }
    Ok(FirstOrderFit {
        gain: n.norm_sqr() / n.re,
        time_constant: -n.im / (omega * n.re),
    })
}

impl BacklashSine {
    /// The first-order fit `K/(Ts + 1)` of this backlash's describing function at
    /// frequency ω.
    ///
    /// # Errors
    /// [`PlantError::AmplitudeOutOfRange`] for `M ≤ D` (N = 0 has no fit); the errors of
    /// [`BacklashSine::describing_function`] and [`first_order_fit`].
    pub fn first_order_fit(&self, omega: f64) -> Result<FirstOrderFit, PlantError> {
        let n = self.describing_function()?;
        if self.amplitude <= self.half_width {
            return Err(PlantError::AmplitudeOutOfRange {
                amplitude: self.amplitude,
                minimum: self.half_width,
            });
        }
        first_order_fit(n, omega)
    }
}

/// The ratio D/M and frequency ω at which the backlash describing function of slope m has
/// the first-order fit `fit`.
///
/// The gain is solved for by bisection on `r ∈ (0, 1)` down to an interval of `1e-15`
/// (the map `r ↦ K/m` is strictly decreasing; the integration tests check it on a fine grid).
///
/// # Errors
/// [`PlantError::InvalidParameter`] for a non-positive slope, a gain K outside `(0, m)`
/// (named `K`) or a non-positive time constant (named `T`).
pub fn backlash_operating_point(
    fit: FirstOrderFit,
    slope: f64,
) -> Result<BacklashOperatingPoint, PlantError> {
    let m = positive("m", slope)?;
    let target = non_negative("K", fit.gain)? / m;
    if target <= 0.0 || target >= 1.0 {
        return Err(PlantError::InvalidParameter {
            name: "K",
            value: fit.gain,
            requirement: "in (0, m): backlash only reduces the gain",
        });
    }
    let time_constant = positive("T", fit.time_constant)?;
    let gain_ratio = |r: f64| {
        let n = normalised(r);
        n.norm_sqr() / n.re
    };
    let (mut low, mut high) = (0.0_f64, 1.0_f64);
    while high - low > 1e-15 {
        let mid = 0.5 * (low + high);
        if mid <= low || mid >= high {
            break;
        }
        if gain_ratio(mid) > target {
            low = mid;
        } else {
            high = mid;
        }
    }
    let ratio = 0.5 * (low + high);
    let n = normalised(ratio);
    Ok(BacklashOperatingPoint {
        ratio,
        omega: (-n.im / n.re) / time_constant,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_reproduces_magnitude_and_phase() {
        let n = Complex64::new(0.7, -0.3);
        let fit = first_order_fit(n, 3.0).unwrap();
        let back = fit.response(3.0);
        assert!((back - n).norm() < 1e-15);
        assert!(matches!(
            first_order_fit(Complex64::new(0.7, 0.3), 3.0),
            Err(PlantError::InvalidParameter { name: "arg N", .. })
        ));
        assert!(matches!(
            first_order_fit(n, 0.0),
            Err(PlantError::InvalidParameter { name: "ω", .. })
        ));
    }

    #[test]
    fn inverse_rejects_out_of_range() {
        let fit = |gain, time_constant| FirstOrderFit {
            gain,
            time_constant,
        };
        assert!(matches!(
            backlash_operating_point(fit(1.2, 0.1), 1.0),
            Err(PlantError::InvalidParameter { name: "K", .. })
        ));
        assert!(matches!(
            backlash_operating_point(fit(0.5, -0.1), 1.0),
            Err(PlantError::InvalidParameter { name: "T", .. })
        ));
        assert!(matches!(
            backlash_operating_point(fit(0.5, 0.1), 0.0),
            Err(PlantError::InvalidParameter { name: "m", .. })
        ));
        assert!(matches!(
            BacklashSine {
                half_width: 1.0,
                slope: 1.0,
                amplitude: 0.5
            }
            .first_order_fit(1.0),
            Err(PlantError::AmplitudeOutOfRange { minimum: 1.0, .. })
        ));
    }
}
