//! The twisting controller of Levant (1993), "Sliding order and sliding accuracy in sliding
//! mode control", Int. J. Control 58(6), for an output σ of relative degree 2,
//! `σ̈ = h + g u`, `|h| ≤ C`, `0 < K_m ≤ g ≤ K_M`, measured with σ̇
//! (`docs/derivations/higher-order.md`, eqs (TW.1)–(TW.3)):
//!
//! ```text
//! u = −r1 sgn σ − r2 sgn σ̇,   r1 > r2 > 0                                      (TW.1)
//! (r1 − r2) K_m > C,   (r1 + r2) K_m − C > (r1 − r2) K_M + C                    (TW.2)
//! ```
//!
//! Sampled at τ, σ = O(τ²) and σ̇ = O(τ) (TW.3).

use nalgebra::SVector;

use crate::sliding_mode::numerics::positive;
use crate::sliding_mode::switching_function::sign;
use crate::{ControlError, Controller, LoopMeasurement};

/// The bounds of `σ̈ = h + g u` that (TW.2) certifies gains for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwistingBounds {
    perturbation: f64,
    gain_min: f64,
    gain_max: f64,
}

impl TwistingBounds {
    /// `|h| ≤ C`, `K_m ≤ g ≤ K_M`.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"perturbation bound"` (C not finite and
    /// positive), `"gain_min"` (not finite and positive) or `"gain_max"` (below K_m or
    /// non-finite).
    pub fn new(perturbation: f64, gain_min: f64, gain_max: f64) -> Result<Self, ControlError> {
        let perturbation = positive("perturbation bound", perturbation)?;
        let gain_min = positive("gain_min", gain_min)?;
        if !(gain_max.is_finite() && gain_max >= gain_min) {
            return Err(ControlError::InvalidParameter {
                name: "gain_max",
                value: gain_max,
                requirement: "finite and at least gain_min",
            });
        }
        Ok(Self {
            perturbation,
            gain_min,
            gain_max,
        })
    }

    /// Whether (r1, r2) meet (TW.2).
    pub fn admits(&self, r1: f64, r2: f64) -> bool {
        let (c, km, kmax) = (self.perturbation, self.gain_min, self.gain_max);
        (r1 - r2) * km > c && (r1 + r2) * km - c > (r1 - r2) * kmax + c
    }
}

/// The twisting controller; allocates nothing per update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Twisting {
    r1: f64,
    r2: f64,
    sample_period: f64,
}

impl Twisting {
    /// User gains, checked against the bounds when given.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"r1"`, `"r2"` (not finite and positive, or
    /// `r2 ≥ r1` named `"r2"`) or `"sample_period"`; [`ControlError::TwistingGainsTooLow`]
    /// when bounds are given and (TW.2) fails.
    pub fn new(
        r1: f64,
        r2: f64,
        sample_period: f64,
        bounds: Option<&TwistingBounds>,
    ) -> Result<Self, ControlError> {
        let r1 = positive("r1", r1)?;
        let r2 = positive("r2", r2)?;
        if r2 >= r1 {
            return Err(ControlError::InvalidParameter {
                name: "r2",
                value: r2,
                requirement: "below r1",
            });
        }
        let sample_period = positive("sample_period", sample_period)?;
        if let Some(b) = bounds {
            if !b.admits(r1, r2) {
                return Err(ControlError::TwistingGainsTooLow {
                    r1,
                    r2,
                    perturbation_bound: b.perturbation,
                    gain_min: b.gain_min,
                    gain_max: b.gain_max,
                });
            }
        }
        Ok(Self {
            r1,
            r2,
            sample_period,
        })
    }

    /// Gains designed from the bounds: `r1 − r2 = 2 C/K_m` and r2 1.5 times the least value
    /// the second inequality of (TW.2) allows.
    ///
    /// # Errors
    /// As [`Twisting::new`] (`"sample_period"`).
    pub fn from_bounds(bounds: &TwistingBounds, sample_period: f64) -> Result<Self, ControlError> {
        let (c, km, kmax) = (bounds.perturbation, bounds.gain_min, bounds.gain_max);
        let delta = 2.0 * c / km;
        let r2 = 1.5 * (2.0 * c + delta * (kmax - km)) / (2.0 * km);
        Self::new(r2 + delta, r2, sample_period, Some(bounds))
    }

    /// u of (TW.1).
    pub fn control(&self, sigma: f64, sigma_dot: f64) -> f64 {
        -self.r1 * sign(sigma) - self.r2 * sign(sigma_dot)
    }

    /// r1.
    pub fn r1(&self) -> f64 {
        self.r1
    }
    /// r2.
    pub fn r2(&self) -> f64 {
        self.r2
    }
}

/// Measures `(σ, σ̇)` as the loop's output.
impl Controller for Twisting {
    type Measurement = LoopMeasurement<0, 2, 0>;
    type Output = SVector<f64, 1>;

    fn sample_period(&self) -> f64 {
        self.sample_period
    }

    fn update(&mut self, measurement: &Self::Measurement) -> Self::Output {
        let y = measurement.measured_output;
        SVector::<f64, 1>::new(self.control(y.x, y.y))
    }

    fn reset(&mut self) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn designed_gains_meet_the_conditions_and_low_ones_are_refused() {
        for (c, km, kmax) in [(0.8, 1.0, 1.0), (1.0, 0.5, 2.0), (5.0, 1.0, 1.2)] {
            let b = TwistingBounds::new(c, km, kmax).unwrap();
            let t = Twisting::from_bounds(&b, 0.01).unwrap();
            assert!(b.admits(t.r1(), t.r2()));
        }
        let b = TwistingBounds::new(0.8, 1.0, 1.0).unwrap();
        assert!(matches!(
            Twisting::new(1.0, 0.5, 0.01, Some(&b)),
            Err(ControlError::TwistingGainsTooLow { .. })
        ));
        assert!(matches!(
            Twisting::new(1.0, 0.5, 0.0, None),
            Err(ControlError::InvalidParameter {
                name: "sample_period",
                ..
            })
        ));
        assert!(matches!(
            Twisting::new(f64::NAN, 0.5, 0.01, None),
            Err(ControlError::InvalidParameter { name: "r1", .. })
        ));
        assert!(matches!(
            TwistingBounds::new(0.0, 1.0, 1.0),
            Err(ControlError::InvalidParameter {
                name: "perturbation bound",
                ..
            })
        ));
        assert!(matches!(
            TwistingBounds::new(1.0, -1.0, 1.0),
            Err(ControlError::InvalidParameter {
                name: "gain_min",
                ..
            })
        ));
        assert!(matches!(
            Twisting::new(1.0, 1.0, 0.01, None),
            Err(ControlError::InvalidParameter { name: "r2", .. })
        ));
        assert!(matches!(
            TwistingBounds::new(1.0, 2.0, 1.0),
            Err(ControlError::InvalidParameter {
                name: "gain_max",
                ..
            })
        ));
    }
}
