//! The first-order law `Ṡ = −k sgn S` (Utkin 1977) sampled at τ, explicitly or by the
//! set-valued backward-Euler step of Acary and Brogliato (2010), "Implicit Euler numerical
//! scheme and chattering-free implementation of sliding mode systems", Systems & Control
//! Letters 59 (`docs/derivations/higher-order.md`, eqs (D.5)–(D.6)):
//!
//! ```text
//! explicit:  r_k = −k sgn S_k                                                     (D.5)
//! implicit:  r_k = −k Sgn(S_k + τ (r_k + ρ̂_k))  ⇔  r_k = −k proj_[−1,1](z/(τ k)),
//!            z = S_k + τ ρ̂_k                                                       (D.6)
//! ```
//!
//! On the nominal integrator (ρ̂ = ρ = 0) the implicit law brings S to exactly 0 in
//! `⌈|S_0|/(k τ)⌉` samples and keeps it there with r = 0: no discretisation chattering.

use nalgebra::SVector;

use super::law::{Discretisation, Prediction, SlidingLaw};
use super::options::SignLawOptions;
use crate::ControlError;
use crate::sliding_mode::switching_function::sign;

/// The sampled first-order sign law on M channels; allocates nothing per update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignLaw<const M: usize> {
    gain: f64,
    tau: f64,
    discretisation: Discretisation,
    prediction: Prediction,
    previous_s: SVector<f64, M>,
    previous_rate: SVector<f64, M>,
    estimate: SVector<f64, M>,
    started: bool,
}

impl<const M: usize> SignLaw<M> {
    /// The law of the options.
    ///
    /// # Errors
    /// As [`SignLawOptions::validate`].
    pub fn new(options: &SignLawOptions) -> Result<Self, ControlError> {
        options.validate()?;
        Ok(Self {
            gain: options.gain,
            tau: options.sample_period,
            discretisation: options.discretisation,
            prediction: options.prediction,
            previous_s: SVector::zeros(),
            previous_rate: SVector::zeros(),
            estimate: SVector::zeros(),
            started: false,
        })
    }
}

impl<const M: usize> SlidingLaw<M> for SignLaw<M> {
    fn sample_period(&self) -> f64 {
        self.tau
    }

    #[inline]
    fn rate(&mut self, s: &SVector<f64, M>) -> SVector<f64, M> {
        let (k, tau) = (self.gain, self.tau);
        let rate = match self.discretisation {
            Discretisation::Explicit => s.map(|si| -k * sign(si)),
            Discretisation::Implicit => {
                if self.started && self.prediction == Prediction::DelayedEstimate {
                    self.estimate = (s - self.previous_s) / tau - self.previous_rate;
                }
                s.zip_map(&self.estimate, |si, rho| {
                    -k * ((si + tau * rho) / (tau * k)).clamp(-1.0, 1.0)
                })
            }
        };
        self.previous_s = *s;
        self.previous_rate = rate;
        self.started = true;
        rate
    }

    fn reset(&mut self) {
        self.previous_s = SVector::zeros();
        self.previous_rate = SVector::zeros();
        self.estimate = SVector::zeros();
        self.started = false;
    }

    fn signal_names(&self) -> &'static [&'static str] {
        &["rho_hat"]
    }

    fn signal(&self, signal: usize, channel: usize) -> f64 {
        if signal == 0 {
            self.estimate.get(channel).copied().unwrap_or(0.0)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn implicit_sign_law_reaches_zero_in_the_predicted_number_of_samples() {
        // |S0| = 1, k τ = 0.15: ⌈1/0.15⌉ = 7 samples, then S = 0 and r = 0 for good.
        let options = SignLawOptions::new(0.05, 3.0);
        let mut law = SignLaw::<1>::new(&options).unwrap();
        let mut s = SVector::<f64, 1>::new(1.0);
        let mut rates = Vec::new();
        for _ in 0..50 {
            let r = law.rate(&s);
            rates.push(r[0]);
            s += 0.05 * r;
        }
        assert!(rates[..6].iter().all(|&r| r == -3.0));
        assert!(rates[6] > -3.0 && rates[6] < 0.0);
        assert!(rates[7..].iter().all(|&r| r.abs() < 1e-12), "{rates:?}");
        assert!(s[0].abs() < 1e-15);
    }

    #[test]
    fn explicit_sign_law_chatters_on_the_same_integrator() {
        let options = SignLawOptions::new(0.05, 3.0).with_discretisation(Discretisation::Explicit);
        let mut law = SignLaw::<1>::new(&options).unwrap();
        let mut s = SVector::<f64, 1>::new(1.0);
        let mut last = Vec::new();
        for _ in 0..50 {
            let r = law.rate(&s);
            last.push(r[0]);
            s += 0.05 * r;
        }
        // After reaching, r alternates between ±k: |Δr| = 2 k at every sample.
        assert!(last[40..].windows(2).all(|w| (w[1] - w[0]).abs() == 6.0));
    }
}
