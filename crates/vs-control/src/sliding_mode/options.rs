//! The options of a sliding-mode regulator or tracker design: the sample period, the
//! switching function, the reaching law (Gao and Hung 1993) and the bounds of the matched
//! uncertainty (`docs/derivations/sliding-mode-toolkit.md`, eq. G.1), with documented
//! defaults for everything but the period and the reaching law.

use super::gain::MatchedUncertainty;
use super::reaching_law::ReachingLaw;
use super::switching_function::SwitchingFunction;
use crate::ControlError;

/// Options of [`super::design_regulator`], [`super::design_tracker`] and their integral
/// forms.
///
/// Built with [`SlidingModeOptions::new`] and adjusted with the `with_…` methods; new
/// options may be added with their own defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SlidingModeOptions {
    /// The controller's sample period `T_c` (s).
    pub sample_period: f64,
    /// The switching function σ; default [`SwitchingFunction::Sign`].
    pub switching: SwitchingFunction,
    /// The reaching law; its rate k is the reaching margin η.
    pub reaching: ReachingLaw,
    /// The bound (G.1) on the matched perturbation; default none (α = β = 0).
    pub uncertainty: MatchedUncertainty,
    /// A limit on the switching gain k(x); default none.
    pub gain_limit: Option<f64>,
    /// The radius X of the operating region `‖x‖ ≤ X` on which a gain limit is checked;
    /// default none (needed only with a gain limit and α > 0).
    pub state_bound: Option<f64>,
}

impl SlidingModeOptions {
    /// The sample period and reaching law, with the defaults for the rest.
    pub fn new(sample_period: f64, reaching: ReachingLaw) -> Self {
        Self {
            sample_period,
            reaching,
            switching: SwitchingFunction::Sign,
            uncertainty: MatchedUncertainty::none(),
            gain_limit: None,
            state_bound: None,
        }
    }

    /// With this switching function.
    pub fn with_switching(mut self, switching: SwitchingFunction) -> Self {
        self.switching = switching;
        self
    }

    /// With these bounds on the matched uncertainty.
    pub fn with_uncertainty(mut self, uncertainty: MatchedUncertainty) -> Self {
        self.uncertainty = uncertainty;
        self
    }

    /// With a gain limit, checked on `‖x‖ ≤ state_bound` when given.
    pub fn with_gain_limit(mut self, limit: f64, state_bound: Option<f64>) -> Self {
        self.gain_limit = Some(limit);
        self.state_bound = state_bound;
        self
    }

    /// Checks the period, the switching function and the reaching law.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"sample_period"`, or the errors of
    /// [`SwitchingFunction::validate`] and [`ReachingLaw::validate`].
    pub fn validate(&self) -> Result<(), ControlError> {
        super::numerics::positive("sample_period", self.sample_period)?;
        self.switching.validate()?;
        self.reaching.validate()
    }
}
