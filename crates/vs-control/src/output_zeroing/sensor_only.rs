//! Theorem 4.1 (hysteresis in the sensors only): `u = −B2⁻¹ (Σ + Ψ) Γ sgn(y_m)`, written
//! channel by channel as `B2 u = w`,
//!
//! ```text
//! w_i = −γ_i (|φ0_i| + Ψ_i + η) σ(y_m,i),     γ_i ≥ 1, η > 0,
//! ```
//!
//! with `Σ = diag |φ0_i|` the known part of ẏ, Ψ its uncertainty bound (module
//! [`super::runtime`]) and σ the sign or the boundary layer `sat(·/φ)`. Then
//! `sgn(y_m,i) ẏ_i ≤ −η` outside the layer, and `y_m,i ẏ_m,i < 0` since the sensor slope is
//! positive (derivation, section 4). The actuator is ideal: v = u.

use nalgebra::{SMatrix, SVector};

use super::runtime::{LawInputs, ZeroingLaw};
use crate::sliding_mode::SwitchingFunction;

/// The law of Theorem 4.1 on fixed-size matrices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorOnlyLaw<const M: usize> {
    b2_inverse: SMatrix<f64, M, M>,
    gamma: f64,
    eta: f64,
    switching: SwitchingFunction,
    last_gain: SVector<f64, M>,
}

impl<const M: usize> SensorOnlyLaw<M> {
    pub(crate) fn new(
        b2_inverse: SMatrix<f64, M, M>,
        gamma: f64,
        eta: f64,
        switching: SwitchingFunction,
    ) -> Self {
        Self {
            b2_inverse,
            gamma,
            eta,
            switching,
            last_gain: SVector::zeros(),
        }
    }
}

/// The per-channel gain `k_i = γ (|φ0_i| + Ψ_i + η)`.
#[inline]
pub(crate) fn switching_gain<const M: usize>(
    inputs: &LawInputs<M>,
    gamma: f64,
    eta: f64,
) -> SVector<f64, M> {
    inputs.known.zip_map(&inputs.bound, |known, bound| {
        gamma * (known.abs() + bound + eta)
    })
}

impl<const M: usize> ZeroingLaw<M> for SensorOnlyLaw<M> {
    fn command(&mut self, inputs: &LawInputs<M>) -> SVector<f64, M> {
        let k = switching_gain(inputs, self.gamma, self.eta);
        let w = k.zip_map(&inputs.measured_output, |k_i, y_i| {
            -k_i * self.switching.apply(y_i)
        });
        self.last_gain = k;
        self.b2_inverse * w
    }

    fn nominal_actuator(&mut self, v: &SVector<f64, M>) -> SVector<f64, M> {
        *v
    }

    fn reset(&mut self) {
        self.last_gain = SVector::zeros();
    }

    fn last_gain(&self) -> SVector<f64, M> {
        self.last_gain
    }

    fn last_infeasible(&self) -> bool {
        false
    }
}
