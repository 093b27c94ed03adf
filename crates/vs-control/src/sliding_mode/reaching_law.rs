//! Reaching laws after Gao and Hung (1993), "Variable structure control of nonlinear
//! systems: a new approach", IEEE Trans. Ind. Electron. 40(1), eqs (6)–(8): the sliding
//! variable is made to obey a chosen nominal dynamics until it reaches S = 0,
//!
//! ```text
//! constant rate:  Ṡ = −k sgn(S),                reaching time t_r = |S0| / k,
//! exponential:    Ṡ = −k sgn(S) − q S,           t_r = ln(1 + q |S0| / k) / q,
//! power rate:     Ṡ = −k |S|^α sgn(S), 0 < α < 1, t_r = |S0|^{1−α} / (k (1 − α)).
//! ```
//!
//! In a law the sign is replaced by the chosen [`super::SwitchingFunction`] σ; for the
//! unit-vector law ‖S‖ obeys the same scalar equations, so the reaching times hold with
//! `|S0|` replaced by `‖S0‖`. The rate k is the reaching margin η of the condition
//! `Sᵀ Ṡ ≤ −η ‖S‖` for the constant-rate and exponential laws; the power-rate law has the
//! margin `k ‖S‖^α`, which vanishes near the surface (finite-time reaching without a uniform
//! margin), so a design adds its robust gain on top of it (see [`super::gain`]).

use nalgebra::SVector;

use super::switching_function::sign;
use crate::ControlError;

/// The nominal dynamics of S during the reaching phase.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ReachingLaw {
    /// `Ṡ = −k σ(S)`.
    ConstantRate {
        /// The rate k > 0 (units of S per second).
        rate: f64,
    },
    /// `Ṡ = −k σ(S) − q S`.
    Exponential {
        /// The rate k > 0.
        rate: f64,
        /// The decay q > 0 (1/s).
        decay: f64,
    },
    /// `Ṡ = −k |S|^α σ(S)`, `0 < α < 1`.
    PowerRate {
        /// The rate k > 0.
        rate: f64,
        /// The exponent α in (0, 1).
        exponent: f64,
    },
}

impl ReachingLaw {
    /// `Ṡ = −k σ(S)`.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"reaching rate"` for k ≤ 0 or non-finite.
    pub fn constant_rate(rate: f64) -> Result<Self, ControlError> {
        let law = Self::ConstantRate { rate };
        law.validate()?;
        Ok(law)
    }

    /// `Ṡ = −k σ(S) − q S`.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"reaching rate"` or `"reaching decay"`.
    pub fn exponential(rate: f64, decay: f64) -> Result<Self, ControlError> {
        let law = Self::Exponential { rate, decay };
        law.validate()?;
        Ok(law)
    }

    /// `Ṡ = −k |S|^α σ(S)`.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"reaching rate"` or `"reaching exponent"`
    /// (α must lie strictly between 0 and 1).
    pub fn power_rate(rate: f64, exponent: f64) -> Result<Self, ControlError> {
        let law = Self::PowerRate { rate, exponent };
        law.validate()?;
        Ok(law)
    }

    /// Checks the parameters.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), ControlError> {
        let positive = |name: &'static str, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(ControlError::InvalidParameter {
                    name,
                    value,
                    requirement: "finite and positive",
                })
            }
        };
        match *self {
            Self::ConstantRate { rate } => positive("reaching rate", rate),
            Self::Exponential { rate, decay } => {
                positive("reaching rate", rate)?;
                positive("reaching decay", decay)
            }
            Self::PowerRate { rate, exponent } => {
                positive("reaching rate", rate)?;
                if exponent > 0.0 && exponent < 1.0 {
                    Ok(())
                } else {
                    Err(ControlError::InvalidParameter {
                        name: "reaching exponent",
                        value: exponent,
                        requirement: "strictly between 0 and 1",
                    })
                }
            }
        }
    }

    /// The rate k.
    pub fn rate(&self) -> f64 {
        match *self {
            Self::ConstantRate { rate }
            | Self::Exponential { rate, .. }
            | Self::PowerRate { rate, .. } => rate,
        }
    }

    /// The nominal `Ṡ` of one channel with the sign function (the right-hand side above).
    pub fn nominal_rate(&self, s: f64) -> f64 {
        match *self {
            Self::ConstantRate { rate } => -rate * sign(s),
            Self::Exponential { rate, decay } => -rate * sign(s) - decay * s,
            Self::PowerRate { rate, exponent } => -rate * s.abs().powf(exponent) * sign(s),
        }
    }

    /// The continuous-time reaching time from `S(0) = s0` under the nominal law with the
    /// sign function (or from `‖S(0)‖ = |s0|` under the unit-vector law with δ = 0): the
    /// closed forms of the module documentation.
    pub fn reaching_time(&self, s0: f64) -> f64 {
        let s0 = s0.abs();
        match *self {
            Self::ConstantRate { rate } => s0 / rate,
            Self::Exponential { rate, decay } => (decay * s0 / rate).ln_1p() / decay,
            Self::PowerRate { rate, exponent } => {
                if s0 == 0.0 {
                    return 0.0;
                }
                let denominator = rate * (1.0 - exponent);
                if denominator > 0.0 {
                    s0.powf(1.0 - exponent) / denominator
                } else {
                    // k (1 − α) underflows for the smallest rates (k = 5e-324): divide in
                    // turn, so that the time is the (possibly infinite) quotient, not 0/0.
                    s0.powf(1.0 - exponent) / (1.0 - exponent) / rate
                }
            }
        }
    }

    /// The reaching term ν with `Ṡ = −ν` of the law, given S, σ(S) and, for a vector
    /// switching function, `‖S‖` (`None` for a component-wise one). Allocates nothing.
    #[inline]
    pub(crate) fn term<const M: usize>(
        &self,
        s: &SVector<f64, M>,
        sigma: &SVector<f64, M>,
        norm: Option<f64>,
    ) -> SVector<f64, M> {
        match *self {
            Self::ConstantRate { rate } => sigma * rate,
            Self::Exponential { rate, decay } => sigma * rate + s * decay,
            Self::PowerRate { rate, exponent } => match norm {
                Some(norm) => sigma * (rate * norm.powf(exponent)),
                None => sigma.zip_map(s, |g, si| rate * si.abs().powf(exponent) * g),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates the scalar law with a fine RK4 until S changes sign or vanishes.
    fn integrated_reaching_time(law: &ReachingLaw, s0: f64) -> f64 {
        let h = 1e-6;
        let (mut t, mut s) = (0.0, s0);
        while s * s0 > 0.0 && s.abs() > 1e-12 {
            let f = |x: f64| law.nominal_rate(if x * s0 > 0.0 { x } else { 0.0 });
            let k1 = f(s);
            let k2 = f(s + 0.5 * h * k1);
            let k3 = f(s + 0.5 * h * k2);
            let k4 = f(s + h * k3);
            s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            t += h;
        }
        t
    }

    #[test]
    fn closed_form_reaching_times_match_integration() {
        let laws = [
            ReachingLaw::constant_rate(2.0).unwrap(),
            ReachingLaw::exponential(1.0, 3.0).unwrap(),
            ReachingLaw::power_rate(1.5, 0.5).unwrap(),
        ];
        for law in laws {
            for s0 in [0.7, -1.3] {
                let closed = law.reaching_time(s0);
                let numeric = integrated_reaching_time(&law, s0);
                // One RK4 step (1e-6 s) of resolution, plus the 1e-12 stopping band.
                assert!(
                    (closed - numeric).abs() < 5e-6,
                    "{law:?} {s0}: {closed} vs {numeric}"
                );
            }
        }
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(matches!(
            ReachingLaw::constant_rate(0.0),
            Err(ControlError::InvalidParameter {
                name: "reaching rate",
                ..
            })
        ));
        assert!(matches!(
            ReachingLaw::exponential(1.0, -1.0),
            Err(ControlError::InvalidParameter {
                name: "reaching decay",
                ..
            })
        ));
        assert!(matches!(
            ReachingLaw::power_rate(1.0, 1.0),
            Err(ControlError::InvalidParameter {
                name: "reaching exponent",
                ..
            })
        ));
    }
}
