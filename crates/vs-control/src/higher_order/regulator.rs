//! The state-feedback regulator around any [`SlidingLaw`]: on the linear surface `S = C x`
//! of a plant `ẋ = A x + B u + B w` (C B invertible, [`SwitchingMatrix`]),
//!
//! ```text
//! u_k = −(C B)⁻¹ C A x_k + (C B)⁻¹ r_k,   r_k = law(S_k),                        (R.1)
//! ```
//!
//! so that `Ṡ = r + C B w + C A (x(t) − x_k)` between samples: each channel sees the law's
//! integrator with the perturbation `ρ = C B w` plus a sampling drift of order τ
//! (`docs/derivations/higher-order.md`, section "Regulator"). The surface and the
//! equivalent control are the parts of [`crate::sliding_mode`]; the design is checked on
//! faer and converted once to fixed-size matrices.

use nalgebra::{SMatrix, SVector};
use vs_design::StateSpace;
use vs_design::dense::to_static;

use super::law::SlidingLaw;
use super::options::{SignLawOptions, SuperTwistingOptions};
use super::sign_law::SignLaw;
use super::super_twisting::SuperTwisting;
use crate::sliding_mode::{EquivalentControl, SwitchingMatrix};
use crate::{ControlError, Controller, LoopMeasurement};

/// The regulator (R.1) with law `L`, measuring the full state. Allocates nothing per update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingVariableRegulator<const N: usize, const M: usize, L> {
    c: SMatrix<f64, M, N>,
    state_gain: SMatrix<f64, M, N>,
    input_inverse: SMatrix<f64, M, M>,
    law: L,
    last_s: SVector<f64, M>,
    last_rate: SVector<f64, M>,
}

/// Super-twisting (ST.1) on `S = C x`.
pub type SuperTwistingRegulator<const N: usize, const M: usize> =
    SlidingVariableRegulator<N, M, SuperTwisting<M>>;

/// The first-order sign law, explicit or implicit, on `S = C x`.
pub type SignLawRegulator<const N: usize, const M: usize> =
    SlidingVariableRegulator<N, M, SignLaw<M>>;

impl<const N: usize, const M: usize, L: SlidingLaw<M>> SlidingVariableRegulator<N, M, L> {
    /// The regulator of `law` on the surface C of `plant`.
    ///
    /// # Errors
    /// As [`SwitchingMatrix::new`] (C checked against this plant, e.g.
    /// [`ControlError::SingularSurfaceInput`]); `Design(DimensionMismatch)` when N or M are
    /// not the plant's.
    pub fn with_law(
        plant: &StateSpace,
        surface: &SwitchingMatrix,
        law: L,
    ) -> Result<Self, ControlError> {
        let equivalent = EquivalentControl::regulator(plant, surface)?;
        Ok(Self {
            c: to_static("C", surface.c())?,
            state_gain: to_static("F_x", equivalent.state_gain())?,
            input_inverse: to_static("(C B)⁻¹", surface.cb_inverse())?,
            law,
            last_s: SVector::zeros(),
            last_rate: SVector::zeros(),
        })
    }

    /// The control for the state x at a sample.
    #[inline]
    pub fn control(&mut self, x: &SVector<f64, N>) -> SVector<f64, M> {
        let s = self.c * x;
        let rate = self.law.rate(&s);
        self.last_s = s;
        self.last_rate = rate;
        self.state_gain * x + self.input_inverse * rate
    }

    /// The law.
    pub fn law(&self) -> &L {
        &self.law
    }
    /// S at the last sample.
    pub fn last_sliding_variable(&self) -> SVector<f64, M> {
        self.last_s
    }
    /// The commanded rate r at the last sample.
    pub fn last_rate(&self) -> SVector<f64, M> {
        self.last_rate
    }
}

impl<const N: usize, const M: usize> SuperTwistingRegulator<N, M> {
    /// Super-twisting on the surface C of `plant`.
    ///
    /// # Errors
    /// As [`SuperTwistingOptions::validate`] (e.g. [`ControlError::SuperTwistingGainsTooLow`])
    /// and [`SlidingVariableRegulator::with_law`].
    pub fn new(
        plant: &StateSpace,
        surface: &SwitchingMatrix,
        options: &SuperTwistingOptions,
    ) -> Result<Self, ControlError> {
        Self::with_law(plant, surface, SuperTwisting::new(options)?)
    }
}

impl<const N: usize, const M: usize> SignLawRegulator<N, M> {
    /// The first-order sign law on the surface C of `plant`.
    ///
    /// # Errors
    /// As [`SignLawOptions::validate`] and [`SlidingVariableRegulator::with_law`].
    pub fn new(
        plant: &StateSpace,
        surface: &SwitchingMatrix,
        options: &SignLawOptions,
    ) -> Result<Self, ControlError> {
        Self::with_law(plant, surface, SignLaw::new(options)?)
    }
}

/// Measures the plant state as the loop's output (`P = N`, no reference model).
impl<const N: usize, const M: usize, L: SlidingLaw<M>> Controller
    for SlidingVariableRegulator<N, M, L>
{
    type Measurement = LoopMeasurement<0, N, 0>;
    type Output = SVector<f64, M>;

    fn sample_period(&self) -> f64 {
        self.law.sample_period()
    }

    #[inline]
    fn update(&mut self, measurement: &Self::Measurement) -> Self::Output {
        self.control(&measurement.measured_output)
    }

    fn reset(&mut self) {
        self.law.reset();
        self.last_s = SVector::zeros();
        self.last_rate = SVector::zeros();
    }

    /// `S1 … Sm`, `r1 … rm`, then the law's signals per channel (super-twisting:
    /// `v1 … vm`, `rho_hat1 … rho_hatm`).
    fn diagnostic_names(&self) -> Vec<String> {
        ["S", "r"]
            .iter()
            .chain(self.law.signal_names())
            .flat_map(|prefix| (1..=M).map(move |i| format!("{prefix}{i}")))
            .collect()
    }

    fn diagnostics(&self, out: &mut [f64]) {
        let signals = self.law.signal_names().len();
        let law = &self.law;
        let values = self
            .last_s
            .iter()
            .copied()
            .chain(self.last_rate.iter().copied())
            .chain((0..signals).flat_map(|j| (0..M).map(move |i| law.signal(j, i))));
        for (o, v) in out.iter_mut().zip(values) {
            *o = v;
        }
    }
}
