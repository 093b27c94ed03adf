//! Adaptive-gain super-twisting after Shtessel, Taleb and Plestan (2012), "A novel
//! adaptive-gain supertwisting sliding mode controller: methodology and application",
//! Automatica 48(5), so that the Lipschitz bound L of the perturbation need not be known
//! (`docs/derivations/higher-order.md`, eqs (AST.1)–(AST.2)):
//!
//! ```text
//! r = −α |S|^{1/2} sgn S + v,   v̇ = −(β/2) sgn S,   β = 2 ε α,
//! α̇ = ω sgn(|S| − μ)  if α > α_m,   α̇ = η  otherwise                            (AST.1)
//! ```
//!
//! (ω stands for the source's `ω1 √(γ1/2)`.) The gain grows while |S| > μ and shrinks inside
//! the band, so it settles about the least value the actual perturbation needs, and S stays
//! in a neighbourhood of the band whose size the source bounds but does not give in closed
//! form. Sampled explicitly (forward Euler in v and α).

use nalgebra::SVector;

use super::law::SlidingLaw;
use crate::ControlError;
use crate::sliding_mode::numerics::positive;
use crate::sliding_mode::switching_function::sign;

/// Options of [`AdaptiveSuperTwisting`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct AdaptiveSuperTwistingOptions {
    /// The sample period τ (s).
    pub sample_period: f64,
    /// The adaptation rate ω (units of α per second).
    pub adaptation_rate: f64,
    /// The band μ of |S| inside which α decreases; it must exceed the accuracy the period
    /// allows (O(τ²)).
    pub band: f64,
    /// ε of `β = 2 ε α`; default 1.
    pub epsilon: f64,
    /// The least gain α_m; default 0.01.
    pub minimum_gain: f64,
    /// The rate η at which α leaves α_m; default the adaptation rate.
    pub recovery_rate: f64,
    /// α(0); default the least gain.
    pub initial_gain: f64,
}

impl AdaptiveSuperTwistingOptions {
    /// The period, adaptation rate and band, with the defaults for the rest.
    pub fn new(sample_period: f64, adaptation_rate: f64, band: f64) -> Self {
        Self {
            sample_period,
            adaptation_rate,
            band,
            epsilon: 1.0,
            minimum_gain: 0.01,
            recovery_rate: adaptation_rate,
            initial_gain: 0.01,
        }
    }

    /// With α(0).
    pub fn with_initial_gain(mut self, initial_gain: f64) -> Self {
        self.initial_gain = initial_gain;
        self
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] naming the first field that is not finite and
    /// positive (`"sample_period"`, `"adaptation_rate"`, `"band"`, `"epsilon"`,
    /// `"minimum_gain"`, `"recovery_rate"`, `"initial_gain"`).
    pub fn validate(&self) -> Result<(), ControlError> {
        positive("sample_period", self.sample_period)?;
        positive("adaptation_rate", self.adaptation_rate)?;
        positive("band", self.band)?;
        positive("epsilon", self.epsilon)?;
        positive("minimum_gain", self.minimum_gain)?;
        positive("recovery_rate", self.recovery_rate)?;
        positive("initial_gain", self.initial_gain)?;
        Ok(())
    }
}

/// The adaptive super-twisting law on M channels (one gain per channel); allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveSuperTwisting<const M: usize> {
    options: AdaptiveSuperTwistingOptions,
    alpha: SVector<f64, M>,
    v: SVector<f64, M>,
}

impl<const M: usize> AdaptiveSuperTwisting<M> {
    /// The law of the options.
    ///
    /// # Errors
    /// As [`AdaptiveSuperTwistingOptions::validate`].
    pub fn new(options: &AdaptiveSuperTwistingOptions) -> Result<Self, ControlError> {
        options.validate()?;
        Ok(Self {
            options: *options,
            alpha: SVector::repeat(options.initial_gain),
            v: SVector::zeros(),
        })
    }

    /// The gains α after the last update.
    pub fn gains(&self) -> SVector<f64, M> {
        self.alpha
    }
}

impl<const M: usize> SlidingLaw<M> for AdaptiveSuperTwisting<M> {
    fn sample_period(&self) -> f64 {
        self.options.sample_period
    }

    #[inline]
    fn rate(&mut self, s: &SVector<f64, M>) -> SVector<f64, M> {
        let o = self.options;
        let tau = o.sample_period;
        let mut rate = SVector::<f64, M>::zeros();
        for (((r, v), a), &si) in rate
            .iter_mut()
            .zip(self.v.iter_mut())
            .zip(self.alpha.iter_mut())
            .zip(s.iter())
        {
            *r = -*a * si.abs().sqrt() * sign(si) + *v;
            *v -= tau * o.epsilon * *a * sign(si);
            let da = if *a > o.minimum_gain {
                o.adaptation_rate * sign(si.abs() - o.band)
            } else {
                o.recovery_rate
            };
            *a = (*a + tau * da).max(0.0);
        }
        rate
    }

    fn reset(&mut self) {
        self.alpha = SVector::repeat(self.options.initial_gain);
        self.v = SVector::zeros();
    }

    fn signal_names(&self) -> &'static [&'static str] {
        &["v", "alpha"]
    }

    fn signal(&self, signal: usize, channel: usize) -> f64 {
        let source = match signal {
            0 => &self.v,
            1 => &self.alpha,
            _ => return 0.0,
        };
        source.get(channel).copied().unwrap_or(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_option_is_validated_by_name() {
        let ok = AdaptiveSuperTwistingOptions::new(1e-3, 2.0, 0.01);
        assert!(ok.validate().is_ok());
        type Spoil = fn(&mut AdaptiveSuperTwistingOptions);
        let cases: [(&str, Spoil); 7] = [
            ("sample_period", |o| o.sample_period = 0.0),
            ("adaptation_rate", |o| o.adaptation_rate = f64::NAN),
            ("band", |o| o.band = -1.0),
            ("epsilon", |o| o.epsilon = 0.0),
            ("minimum_gain", |o| o.minimum_gain = f64::INFINITY),
            ("recovery_rate", |o| o.recovery_rate = 0.0),
            ("initial_gain", |o| o.initial_gain = -0.1),
        ];
        for (name, spoil) in cases {
            let mut o = ok;
            spoil(&mut o);
            assert!(
                matches!(AdaptiveSuperTwisting::<2>::new(&o), Err(ControlError::InvalidParameter { name: n, .. }) if n == name),
                "{name}"
            );
        }
    }

    #[test]
    fn the_gain_rises_outside_the_band_and_falls_inside() {
        let o = AdaptiveSuperTwistingOptions::new(0.1, 1.0, 0.5).with_initial_gain(1.0);
        let mut law = AdaptiveSuperTwisting::<2>::new(&o).unwrap();
        law.rate(&SVector::<f64, 2>::new(2.0, 0.1));
        let a = law.gains();
        assert!((a[0] - 1.1).abs() < 1e-15 && (a[1] - 0.9).abs() < 1e-15);
        assert_eq!(law.signal(1, 0), a[0]);
    }
}
