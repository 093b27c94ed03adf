//! The shared vocabulary of the discrete-time laws of this module: a law acting on the
//! sliding variable alone ([`SlidingLaw`]), how its sign terms are discretised
//! ([`Discretisation`]) and what an implicit step predicts with ([`Prediction`]); see
//! `docs/derivations/higher-order.md`, section "Discretisation".
//!
//! A law returns the commanded rate r of `Ṡ = r + ρ` once per sample period τ; the
//! regulator ([`super::regulator`]) turns it into `u = u_eq + (C B)⁻¹ r`.

use nalgebra::SVector;

/// A sampled law for m sliding variables: `r_k = law(S_k)`, held for one period.
/// Implementations allocate nothing in [`SlidingLaw::rate`].
pub trait SlidingLaw<const M: usize> {
    /// The sample period τ the law was built for (s).
    fn sample_period(&self) -> f64;
    /// Advances the law's memory with the sample `S_k` and returns `r_k`.
    fn rate(&mut self, s: &SVector<f64, M>) -> SVector<f64, M>;
    /// Clears the memory (integral state, previous sample).
    fn reset(&mut self);
    /// The names of the law's per-channel internal signals (e.g. `"v"`), each exposed as
    /// `name1 … namem` by the regulator.
    fn signal_names(&self) -> &'static [&'static str];
    /// The value of internal signal `signal` (an index into
    /// [`SlidingLaw::signal_names`]) on channel `channel` after the last update; 0 when out
    /// of range.
    fn signal(&self, signal: usize, channel: usize) -> f64;
}

/// How the set-valued sign terms of a law are discretised at the sample period τ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Discretisation {
    /// Forward Euler: `sgn S_k` at the sample (chatters at long periods).
    Explicit,
    /// Backward Euler on the predicted `S_{k+1}`, with the set-valued `Sgn(0) = [−1, 1]`,
    /// solved in closed form per sample (Acary and Brogliato 2010; Brogliato, Polyakov and
    /// Efimov 2020): no discretisation chattering.
    Implicit,
}

/// What the implicit step predicts `S_{k+1}` with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Prediction {
    /// The nominal model `S_{k+1} = S_k + τ r_k`: a constant perturbation ρ then leaves
    /// an offset `|S| ≈ τ |ρ|`.
    Nominal,
    /// The nominal model plus the perturbation of the last period, estimated from the
    /// measurements as `ρ̂_k = (S_k − S_{k−1})/τ − r_{k−1}` (0 at the first sample); the
    /// offset drops to `O(τ² L)` for `|ρ̇| ≤ L` (eq. (D.4) of the derivation).
    DelayedEstimate,
}
