//! The options of the laws of this module, each with a constructor taking what has no
//! sensible default and documented defaults for the rest.

use super::gains::{GainCondition, SuperTwistingGains};
use super::law::{Discretisation, Prediction};
use crate::ControlError;
use crate::sliding_mode::numerics::positive;

/// A stated Lipschitz bound L on the derivative of the perturbation seen by each `S_i`
/// (`|ρ̇_i| ≤ L`), and the condition the gains are checked against at design time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LipschitzBound {
    /// L.
    pub bound: f64,
    /// The sufficient condition (ST.3) or (ST.4).
    pub condition: GainCondition,
}

/// Options of [`super::SuperTwisting`] and [`super::SuperTwistingRegulator`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SuperTwistingOptions {
    /// The sample period τ (s).
    pub sample_period: f64,
    /// k1, k2, the same on every channel.
    pub gains: SuperTwistingGains,
    /// Default [`Discretisation::Explicit`].
    pub discretisation: Discretisation,
    /// The implicit step's prediction; default [`Prediction::DelayedEstimate`] (unused by
    /// the explicit discretisation).
    pub prediction: Prediction,
    /// A bound the gains must be certified for; default none (the gains are the user's
    /// responsibility).
    pub certified_for: Option<LipschitzBound>,
}

impl SuperTwistingOptions {
    /// The period and gains, with the defaults for the rest.
    pub fn new(sample_period: f64, gains: SuperTwistingGains) -> Self {
        Self {
            sample_period,
            gains,
            discretisation: Discretisation::Explicit,
            prediction: Prediction::DelayedEstimate,
            certified_for: None,
        }
    }

    /// With this discretisation.
    pub fn with_discretisation(mut self, discretisation: Discretisation) -> Self {
        self.discretisation = discretisation;
        self
    }

    /// With this prediction for the implicit step.
    pub fn with_prediction(mut self, prediction: Prediction) -> Self {
        self.prediction = prediction;
        self
    }

    /// Requires the gains to meet `condition` for `|ρ̇_i| ≤ bound`.
    pub fn certified_for(mut self, bound: f64, condition: GainCondition) -> Self {
        self.certified_for = Some(LipschitzBound { bound, condition });
        self
    }

    /// Checks the period and, when a bound is stated, certifies the gains.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"sample_period"`; those of
    /// [`SuperTwistingGains::certify`] ([`ControlError::SuperTwistingGainsTooLow`]).
    pub fn validate(&self) -> Result<(), ControlError> {
        positive("sample_period", self.sample_period)?;
        if let Some(b) = self.certified_for {
            self.gains.certify(b.bound, b.condition)?;
        }
        Ok(())
    }
}

/// Options of [`super::SignLaw`] and [`super::SignLawRegulator`]: the first-order law
/// `Ṡ = −k sgn S`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SignLawOptions {
    /// The sample period τ (s).
    pub sample_period: f64,
    /// The gain k > 0 (units of S per second), the same on every channel.
    pub gain: f64,
    /// Default [`Discretisation::Implicit`].
    pub discretisation: Discretisation,
    /// The implicit step's prediction; default [`Prediction::DelayedEstimate`].
    pub prediction: Prediction,
}

impl SignLawOptions {
    /// The period and gain, with the defaults for the rest.
    pub fn new(sample_period: f64, gain: f64) -> Self {
        Self {
            sample_period,
            gain,
            discretisation: Discretisation::Implicit,
            prediction: Prediction::DelayedEstimate,
        }
    }

    /// With this discretisation.
    pub fn with_discretisation(mut self, discretisation: Discretisation) -> Self {
        self.discretisation = discretisation;
        self
    }

    /// With this prediction for the implicit step.
    pub fn with_prediction(mut self, prediction: Prediction) -> Self {
        self.prediction = prediction;
        self
    }

    /// Checks the period and the gain.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"sample_period"` or `"gain"`.
    pub fn validate(&self) -> Result<(), ControlError> {
        positive("sample_period", self.sample_period)?;
        positive("gain", self.gain)?;
        Ok(())
    }
}
