//! The describing function of backlash (paper A, Appendix I, Fig. 4), corrected.
//!
//! For a play operator of half-width D (the dead band is 2D wide) and slope m driven by
//! `M sin θ`, `M > D`, write `r = D/M`, `x = 1 − 2r`. The steady output holds at
//! `m (M − D)` from the input peak `θ = π/2` until the left flank engages at
//! `θ = π − asin x`, then follows `m (M sin θ + D)` down to the trough, and symmetrically.
//! The Fourier integrals of this output give
//!
//! - in phase: `b1 / M = (m/π) [π/2 + asin x + x √(1 − x²)]`, the paper's `B1/M` (it writes
//!   `x = −(2D/M − 1)`);
//! - in quadrature: `a1 / M = −(4 m / π) r (1 − r)`. The paper prints
//!   `A1 = (2D/(πM)) (2D/M − 1) M`; the factor `(2D/M − 1)` must be `(2D/M − 2)`, which
//!   gives `−(4 m D/(π M)) (1 − D/M)` after the paper's normalisation. With the paper's
//!   factor the phase would change sign at `M = 2D`, which the simulated play operator does
//!   not do.
//!
//! So `N(M) = (b1 + j a1)/M`, with a negative imaginary part: backlash is a phase lag.
//! For `M ≤ D` the output is constant and `N = 0`; at `M = D` both formulas give 0, so N is
//! continuous there and `N(D) = 0`. For `D = 0`, `N = m`.
//!
//! Near `M → D⁺` the sum `π/2 + asin x` is evaluated as `2 asin √(1 − r)` to avoid the
//! cancellation of `asin x → −π/2`; for `r < 1/2` the in-phase part is formed as
//! `1 − (2/π) [asin √r − x √(r (1 − r))]`, so that a small gap keeps its full accuracy
//! (asin next to 1 would turn a rounding of ε into ε/√r).

use core::f64::consts::PI;

use num_complex::Complex64;

use crate::PlantError;
use crate::error::{non_negative, positive};

/// A backlash of half-width D and slope m driven by `M sin θ`: the arguments of its
/// describing function, by name, so that D and M cannot be exchanged unnoticed (both are
/// lengths of the same unit and either order gives a plausible number).
///
/// ```
/// use vs_plant::describing_function::BacklashSine;
/// let n = BacklashSine { half_width: 0.5, slope: 1.0, amplitude: 1.0 }.describing_function()?;
/// // D/M = 1/2.
/// assert!((n.re - 0.5).abs() < 1e-15 && (n.im + 1.0 / std::f64::consts::PI).abs() < 1e-15);
/// # Ok::<(), vs_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BacklashSine {
    /// The half-width D ≥ 0 of the play (the dead band is 2D wide).
    pub half_width: f64,
    /// The slope m > 0.
    pub slope: f64,
    /// The amplitude M > 0 of the sinusoidal input.
    pub amplitude: f64,
}

impl BacklashSine {
    /// The describing function `N(M)` (module documentation): 0 for `M ≤ D`, m for D = 0.
    ///
    /// # Errors
    /// [`PlantError::InvalidParameter`] named `D` for a negative or non-finite half-width,
    /// `m` or `M` for a non-positive or non-finite slope or amplitude.
    pub fn describing_function(&self) -> Result<Complex64, PlantError> {
        let d = non_negative("D", self.half_width)?;
        let m = positive("m", self.slope)?;
        let amplitude = positive("M", self.amplitude)?;
        if amplitude <= d {
            return Ok(Complex64::new(0.0, 0.0));
        }
        Ok(m * normalised(d / amplitude))
    }
}

/// `N/m` as a function of `r = D/M ∈ [0, 1]`.
pub(crate) fn normalised(r: f64) -> Complex64 {
    let s = 1.0 - r;
    let x = 1.0 - 2.0 * r;
    // π/2 + asin x = acos(−x) = 2 asin √s, and √(1 − x²) = 2 √(r s).
    let root_rs = (r * s).sqrt();
    let in_phase = if r < 0.5 {
        // asin √s = π/2 − asin √r: the departure from 1 is formed directly, since asin is
        // ill-conditioned next to 1 and 2 asin √s would carry an error of ε/√r.
        1.0 - 2.0 * (r.sqrt().asin() - x * root_rs) / PI
    } else {
        (2.0 * s.sqrt().asin() + 2.0 * x * root_rs) / PI
    };
    let quadrature = -4.0 / PI * r * s;
    Complex64::new(in_phase, quadrature)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn df(half_width: f64, slope: f64, amplitude: f64) -> Result<Complex64, PlantError> {
        BacklashSine {
            half_width,
            slope,
            amplitude,
        }
        .describing_function()
    }

    #[test]
    fn limits_and_errors() {
        assert_eq!(df(0.0, 2.0, 1.0).unwrap(), Complex64::new(2.0, 0.0));
        assert_eq!(df(1.0, 2.0, 1.0).unwrap(), Complex64::new(0.0, 0.0));
        assert_eq!(df(1.0, 2.0, 0.5).unwrap(), Complex64::new(0.0, 0.0));
        // Just above D the gain is small and lagging, and tends continuously to 0.
        let n = df(1.0, 1.0, 1.0 + 1e-9).unwrap();
        assert!(n.norm() < 1e-8 && n.im < 0.0 && n.re > 0.0);
        assert!(matches!(
            df(-1.0, 1.0, 1.0),
            Err(PlantError::InvalidParameter { name: "D", .. })
        ));
        assert!(matches!(
            df(1.0, 0.0, 1.0),
            Err(PlantError::InvalidParameter { name: "m", .. })
        ));
        assert!(matches!(
            df(1.0, 1.0, f64::NAN),
            Err(PlantError::InvalidParameter { name: "M", .. })
        ));
    }
}
