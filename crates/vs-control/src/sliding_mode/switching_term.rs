//! The switching term ν of a sliding-mode law, `Ṡ = −ν` for the nominal plant: the robust
//! part `ρ(x) σ(S)` of the bounds (eq. G.2 of `docs/derivations/sliding-mode-toolkit.md`)
//! plus the reaching law of Gao and Hung (1993),
//!
//! ```text
//! ν = ρ(x) σ(S) + k σ(S)            (constant rate)
//! ν = ρ(x) σ(S) + k σ(S) + q S      (exponential)
//! ν = ρ(x) σ(S) + k |S|^α σ(S)      (power rate; ‖S‖^α for the unit-vector law)
//! ```
//!
//! with `ρ(x) + k = k(x)` of [`super::gain::SwitchingGain`] (capped at its limit).

use nalgebra::SVector;

use super::gain::SwitchingGain;
use super::reaching_law::ReachingLaw;
use super::switching_function::SwitchingFunction;

/// σ, the reaching law and the gain, evaluated together each sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SwitchingTerm {
    pub(crate) switching: SwitchingFunction,
    pub(crate) reaching: ReachingLaw,
    pub(crate) gain: SwitchingGain,
}

impl SwitchingTerm {
    /// ν and the gain `k(x)` for S and `‖x‖`. Allocates nothing.
    #[inline]
    pub(crate) fn evaluate<const M: usize>(
        &self,
        s: &SVector<f64, M>,
        state_norm: f64,
    ) -> (SVector<f64, M>, f64) {
        let k = self.gain.at(state_norm);
        let rho = k - self.gain.margin();
        let sigma = self.switching.apply_vector(s);
        let norm = if self.switching.is_vector() {
            Some(super::switching_function::euclidean_norm(s))
        } else {
            None
        };
        let nu = sigma * rho + self.reaching.term(s, &sigma, norm);
        (nu, k)
    }
}
