//! Levant's quasi-continuous r-sliding controllers (Levant 2005, "Quasi-continuous
//! high-order sliding-mode controllers", IEEE Trans. Autom. Control 50(11)) for an output σ
//! of relative degree r, `σ^{(r)} = h + g u`, measured with its derivatives
//! `(σ, σ̇, …, σ^{(r−1)})` (`docs/derivations/higher-order.md`, eqs (QC.1)–(QC.2)):
//!
//! ```text
//! φ_0 = σ,  N_0 = |σ|,  Ψ_0 = sgn σ,
//! φ_i = σ^{(i)} + β_i N_{i−1}^{(r−i)/(r−i+1)} Ψ_{i−1},
//! N_i = |σ^{(i)}| + β_i N_{i−1}^{(r−i)/(r−i+1)},  Ψ_i = φ_i / N_i,  i = 1 … r − 1,
//! u = −α Ψ_{r−1}                                                                 (QC.1)
//! ```
//!
//! with Levant's parameters (QC.2) for r ≤ 4: r = 2: β_1 = 1; r = 3: β = (1, 2);
//! r = 4: β = (0.5, 1, 3); user parameters for any r. u is continuous except where every
//! φ and N vanish (the r-sliding set), and bounded by α. The magnitude α must exceed what
//! the perturbation needs (chosen by the user, as in the source); under sampling at τ the
//! controller keeps `σ^{(i)} = O(τ^{r−i})`.

use crate::ControlError;
use crate::sliding_mode::numerics::positive;
use crate::sliding_mode::switching_function::sign;
use crate::{Controller, LoopMeasurement};
use nalgebra::SVector;

/// Levant's β_1 … β_{r−1} for r ≤ 4 (β_0 unused, stored as 0).
fn standard_betas<const R: usize>() -> Result<[f64; R], ControlError> {
    let table: &[f64] = match R {
        1 => &[0.0],
        2 => &[0.0, 1.0],
        3 => &[0.0, 1.0, 2.0],
        4 => &[0.0, 0.5, 1.0, 3.0],
        _ => {
            return Err(ControlError::InvalidParameter {
                name: "quasi-continuous order",
                value: R as f64,
                requirement: "between 1 and 4 for the published parameters",
            });
        }
    };
    let mut betas = [0.0; R];
    for (b, t) in betas.iter_mut().zip(table) {
        *b = *t;
    }
    Ok(betas)
}

/// The quasi-continuous controller of order R; allocates nothing per update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuasiContinuous<const R: usize> {
    alpha: f64,
    betas: [f64; R],
    sample_period: f64,
    last_u: f64,
}

impl<const R: usize> QuasiContinuous<R> {
    /// Levant's parameters (QC.2), magnitude α, sampled at τ.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"quasi-continuous order"` for R = 0 or
    /// R > 4, `"alpha"` or `"sample_period"`.
    pub fn new(alpha: f64, sample_period: f64) -> Result<Self, ControlError> {
        let betas = standard_betas::<R>()?;
        Self::with_parameters(alpha, betas, sample_period)
    }

    /// User parameters β_1 … β_{R−1} (`betas[0]` is ignored), any R ≥ 1.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"quasi-continuous order"` for R = 0,
    /// `"beta"` (β_i ≤ 0 or non-finite for i ≥ 1), `"alpha"` or `"sample_period"`.
    pub fn with_parameters(
        alpha: f64,
        betas: [f64; R],
        sample_period: f64,
    ) -> Result<Self, ControlError> {
        if R == 0 {
            return Err(ControlError::InvalidParameter {
                name: "quasi-continuous order",
                value: 0.0,
                requirement: "at least 1",
            });
        }
        for b in betas.iter().skip(1) {
            positive("beta", *b)?;
        }
        Ok(Self {
            alpha: positive("alpha", alpha)?,
            betas,
            sample_period: positive("sample_period", sample_period)?,
            last_u: 0.0,
        })
    }

    /// u of (QC.1) for `derivatives = (σ, σ̇, …, σ^{(R−1)})`.
    pub fn control(&self, derivatives: &[f64; R]) -> f64 {
        let r = R as f64;
        let mut phi = 0.0;
        let mut n = 0.0;
        for (i, (&d, &beta)) in derivatives.iter().zip(&self.betas).enumerate() {
            if i == 0 {
                phi = d;
                n = d.abs();
            } else {
                let i = i as f64;
                let exponent = (r - i) / (r - i + 1.0);
                let psi = if n > 0.0 { phi / n } else { 0.0 };
                let term = beta * n.powf(exponent);
                phi = d + term * psi;
                n = d.abs() + term;
            }
        }
        let psi = if n > 0.0 { phi / n } else { sign(phi) };
        -self.alpha * psi
    }
}

/// Measures `(σ, σ̇, …, σ^{(R−1)})` as the loop's output (a chain of integrators observed
/// with C = I, or derivatives from a differentiator).
impl<const R: usize> Controller for QuasiContinuous<R> {
    type Measurement = LoopMeasurement<0, R, 0>;
    type Output = SVector<f64, 1>;

    fn sample_period(&self) -> f64 {
        self.sample_period
    }

    fn update(&mut self, measurement: &Self::Measurement) -> Self::Output {
        let d: [f64; R] = measurement.measured_output.into();
        self.last_u = self.control(&d);
        SVector::<f64, 1>::new(self.last_u)
    }

    fn reset(&mut self) {
        self.last_u = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_recursion_reproduces_the_printed_laws() {
        // r = 2: u = −α (σ̇ + |σ|^{1/2} sgn σ)/(|σ̇| + |σ|^{1/2});
        // r = 3: u = −α [σ̈ + 2 (|σ̇| + |σ|^{2/3})^{−1/2} (σ̇ + |σ|^{2/3} sgn σ)]
        //            / [|σ̈| + 2 (|σ̇| + |σ|^{2/3})^{1/2}].
        let (s, ds, dds) = (-0.7_f64, 0.4_f64, -0.2_f64);
        let q2 = QuasiContinuous::<2>::new(2.0, 0.01).unwrap();
        let e2 = -2.0 * (ds + s.abs().sqrt() * s.signum()) / (ds.abs() + s.abs().sqrt());
        assert!((q2.control(&[s, ds]) - e2).abs() < 1e-14);
        let q3 = QuasiContinuous::<3>::new(3.0, 0.01).unwrap();
        let m = ds.abs() + s.abs().powf(2.0 / 3.0);
        let e3 = -3.0 * (dds + 2.0 * m.powf(-0.5) * (ds + s.abs().powf(2.0 / 3.0) * s.signum()))
            / (dds.abs() + 2.0 * m.sqrt());
        assert!((q3.control(&[s, ds, dds]) - e3).abs() < 1e-14);
        assert!(q3.control(&[0.0; 3]) == 0.0);
        assert!(matches!(
            QuasiContinuous::<5>::new(1.0, 0.01),
            Err(ControlError::InvalidParameter {
                name: "quasi-continuous order",
                ..
            })
        ));
        assert!(
            QuasiContinuous::<5>::with_parameters(1.0, [0.0, 1.0, 1.0, 2.0, 3.0], 0.01).is_ok()
        );
        assert!(matches!(
            QuasiContinuous::<2>::with_parameters(1.0, [0.0, -1.0], 0.01),
            Err(ControlError::InvalidParameter { name: "beta", .. })
        ));
    }
}
