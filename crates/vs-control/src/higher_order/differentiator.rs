//! Levant's arbitrary-order robust exact differentiator (Levant 2003, "Higher-order sliding
//! modes, differentiation and output-feedback control", Int. J. Control 76(9–10)) in its
//! non-recursive form, continuous and discrete, for orders n ≤ 5 with the published
//! parameters and any order with user parameters (`docs/derivations/higher-order.md`,
//! eqs (RED.1)–(RED.4)):
//!
//! ```text
//! σ = z_0 − f,
//! ż_j = −κ_j L^{(j+1)/(n+1)} |σ|^{(n−j)/(n+1)} sgn σ + z_{j+1},  j < n,
//! ż_n = −κ_n L sgn σ,                                                            (RED.1)
//! κ_0 = λ_n,  κ_j = λ_{n−j} κ_{j−1}^{(n−j)/(n−j+1)}                              (RED.2)
//! ```
//!
//! with `|f^{(n+1)}| ≤ L` and the recursive-form sequence λ = (1.1, 1.5, 2, 3, 5, 7)
//! (λ_5 = 7 as tabulated by Levant and Livne 2018; Levant 2003 gave 8). The discrete form
//! (Livne and Levant 2014, "Proper discretization of homogeneous differentiators",
//! Automatica 50) adds the Taylor terms of the chain of integrators,
//!
//! ```text
//! z_j ← Σ_{l=j}^{n} z_l τ^{l−j}/(l−j)! − τ κ_j L^{(j+1)/(n+1)} |σ|^{(n−j)/(n+1)} sgn σ, (RED.3)
//! ```
//!
//! and keeps the accuracy of the continuous differentiator under sampling without noise:
//! `|z_j − f^{(j)}| = O(τ^{n−j+1})` (RED.4). `D = n + 1` is the number of outputs.

use crate::ControlError;
use crate::sliding_mode::numerics::positive;
use crate::sliding_mode::switching_function::sign;

/// The published recursive-form parameters λ_0 … λ_5.
pub const RECURSIVE_PARAMETERS: [f64; 6] = [1.1, 1.5, 2.0, 3.0, 5.0, 7.0];

/// The non-recursive coefficients κ_0 … κ_n (RED.2) for order `n = D − 1 ≤ 5`.
///
/// # Errors
/// [`ControlError::InvalidParameter`] named `"differentiator order"` for D = 0 or D > 6.
pub fn standard_coefficients<const D: usize>() -> Result<[f64; D], ControlError> {
    if D == 0 || D > RECURSIVE_PARAMETERS.len() {
        return Err(ControlError::InvalidParameter {
            name: "differentiator order",
            value: D as f64 - 1.0,
            requirement: "between 0 and 5 for the published parameters",
        });
    }
    let n = D - 1;
    let mut kappa = [0.0; D];
    let mut previous = 1.0_f64;
    for (j, k) in kappa.iter_mut().enumerate() {
        let lambda = RECURSIVE_PARAMETERS.get(n - j).copied().unwrap_or(f64::NAN);
        *k = if j == 0 {
            lambda
        } else {
            let m = (n - j) as f64;
            lambda * previous.powf(m / (m + 1.0))
        };
        previous = *k;
    }
    Ok(kappa)
}

/// The differentiator of order `D − 1`; allocates nothing per update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustExactDifferentiator<const D: usize> {
    /// κ_j L^{(j+1)/(n+1)}.
    gains: [f64; D],
    /// (n − j)/(n + 1).
    exponents: [f64; D],
    tau: f64,
    z: [f64; D],
    initial: [f64; D],
}

impl<const D: usize> RobustExactDifferentiator<D> {
    /// The differentiator with the published parameters for `|f^{(n+1)}| ≤ L`, sampled at
    /// τ, started at `z(0) = initial`.
    ///
    /// # Errors
    /// Those of [`standard_coefficients`]; [`ControlError::InvalidParameter`] named
    /// `"lipschitz_bound"` or `"sample_period"`.
    pub fn new(
        lipschitz_bound: f64,
        sample_period: f64,
        initial: [f64; D],
    ) -> Result<Self, ControlError> {
        Self::with_coefficients(
            standard_coefficients::<D>()?,
            lipschitz_bound,
            sample_period,
            initial,
        )
    }

    /// The differentiator with user coefficients κ_0 … κ_n of (RED.1) (any order).
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"differentiator coefficient"` for a κ that
    /// is not finite and positive (or D = 0, named `"differentiator order"`),
    /// `"lipschitz_bound"`, `"sample_period"` or `"initial state"` (non-finite); named
    /// `"differentiator gain"` when a gain `κ_j L^{(j+1)/(n+1)}` or τ times it overflows, and
    /// `"sample_period"` when the Taylor factor `τ^n / n!` of the discrete step overflows
    /// (either would make the update NaN even from an exact estimate).
    pub fn with_coefficients(
        coefficients: [f64; D],
        lipschitz_bound: f64,
        sample_period: f64,
        initial: [f64; D],
    ) -> Result<Self, ControlError> {
        if D == 0 {
            return Err(ControlError::InvalidParameter {
                name: "differentiator order",
                value: -1.0,
                requirement: "at least 0",
            });
        }
        for k in coefficients {
            positive("differentiator coefficient", k)?;
        }
        if let Some(bad) = initial.iter().find(|v| !v.is_finite()) {
            return Err(ControlError::InvalidParameter {
                name: "initial state",
                value: *bad,
                requirement: "finite",
            });
        }
        let l = positive("lipschitz_bound", lipschitz_bound)?;
        let tau = positive("sample_period", sample_period)?;
        let n1 = D as f64;
        let mut gains = [0.0; D];
        let mut exponents = [0.0; D];
        for (j, ((g, e), k)) in gains
            .iter_mut()
            .zip(exponents.iter_mut())
            .zip(coefficients)
            .enumerate()
        {
            *g = k * l.powf((j as f64 + 1.0) / n1);
            *e = (n1 - 1.0 - j as f64) / n1;
            // The discrete step multiplies τ by the gain (by 0 at σ = 0): an infinite
            // product would turn even an exact estimate into NaN.
            if !(tau * *g).is_finite() {
                return Err(ControlError::InvalidParameter {
                    name: "differentiator gain",
                    value: *g,
                    requirement: "such that κ_j L^{(j+1)/(n+1)} and τ times it are finite",
                });
            }
        }
        // The Taylor factors τ^l / l! of (RED.3) multiply every estimate, zeros included.
        let mut factor = 1.0_f64;
        for l in 1..D {
            factor *= tau / l as f64;
        }
        if !factor.is_finite() {
            return Err(ControlError::InvalidParameter {
                name: "sample_period",
                value: tau,
                requirement: "such that τ^n / n! is finite for the order n",
            });
        }
        Ok(Self {
            gains,
            exponents,
            tau,
            z: initial,
            initial,
        })
    }

    /// The right-hand side ż of the continuous form (RED.1) at z for the input f.
    pub fn derivative(&self, z: &[f64; D], f: f64) -> [f64; D] {
        let sigma = z.first().copied().unwrap_or(0.0) - f;
        let mut dz = [0.0; D];
        for (j, d) in dz.iter_mut().enumerate() {
            let next = z.get(j + 1).copied().unwrap_or(0.0);
            let (g, e) = (
                self.gains.get(j).copied().unwrap_or(0.0),
                self.exponents.get(j).copied().unwrap_or(0.0),
            );
            *d = -g * sigma.abs().powf(e) * sign(sigma) + next;
        }
        dz
    }

    /// One sample of the discrete form (RED.3) with the measurement `f_k`; returns the
    /// estimates `z_j ≈ f^{(j)}(t_{k+1})`.
    pub fn update(&mut self, f: f64) -> [f64; D] {
        let sigma = self.z.first().copied().unwrap_or(0.0) - f;
        let tau = self.tau;
        let old = self.z;
        for (j, zj) in self.z.iter_mut().enumerate() {
            // Σ_{l ≥ j} z_l τ^{l−j}/(l−j)!
            let mut taylor = 0.0;
            let mut factor = 1.0;
            for (m, zl) in old.iter().skip(j).enumerate() {
                if m > 0 {
                    factor *= tau / m as f64;
                }
                taylor += zl * factor;
            }
            let (g, e) = (
                self.gains.get(j).copied().unwrap_or(0.0),
                self.exponents.get(j).copied().unwrap_or(0.0),
            );
            *zj = taylor - tau * g * sigma.abs().powf(e) * sign(sigma);
        }
        self.z
    }

    /// The estimates z.
    pub fn estimates(&self) -> [f64; D] {
        self.z
    }
    /// Back to the initial estimates.
    pub fn reset(&mut self) {
        self.z = self.initial;
    }
    /// The sample period τ.
    pub fn sample_period(&self) -> f64 {
        self.tau
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_match_the_published_non_recursive_table() {
        // Levant and Livne (2018), non-recursive form, rounded to two decimals as printed.
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 5e-3);
        assert!(close(&standard_coefficients::<2>().unwrap(), &[1.5, 1.1]));
        assert!(close(
            &standard_coefficients::<3>().unwrap(),
            &[2.0, 2.12, 1.1]
        ));
        assert!(close(
            &standard_coefficients::<4>().unwrap(),
            &[3.0, 4.16, 3.06, 1.1]
        ));
        assert!(close(
            &standard_coefficients::<5>().unwrap(),
            &[5.0, 10.03, 9.30, 4.57, 1.1]
        ));
        assert!(close(
            &standard_coefficients::<6>().unwrap(),
            &[7.0, 23.72, 32.24, 20.26, 6.75, 1.1]
        ));
        assert!(matches!(
            standard_coefficients::<7>(),
            Err(ControlError::InvalidParameter {
                name: "differentiator order",
                ..
            })
        ));
    }

    #[test]
    fn the_discrete_form_tends_to_the_continuous_one() {
        // Without the Taylor terms of order ≥ 2, (RED.3) is z + τ ż: (z⁺ − z)/τ → ż.
        let z = [0.3, -0.2, 0.1];
        let f = 0.25;
        let mut d = RobustExactDifferentiator::<3>::new(2.0, 1e-7, z).unwrap();
        let dz = d.derivative(&z, f);
        let next = d.update(f);
        for j in 0..3 {
            let fd = (next[j] - z[j]) / 1e-7;
            assert!(
                (fd - dz[j]).abs() < 1e-6 * (1.0 + dz[j].abs()),
                "{j}: {fd} vs {}",
                dz[j]
            );
        }
        d.reset();
        assert_eq!(d.estimates(), z);
    }
}
