//! The switching gain from stated bounds on the matched uncertainty (Utkin 1992, ch. 3;
//! Edwards and Spurgeon 1998, sec. 3.6), and the design-time check of the reaching condition
//! `Sᵀ Ṡ ≤ −η ‖S‖`.
//!
//! The plant is `ẋ = A x + B u + f(t, x)` with a matched perturbation `f = B w` (parameter
//! error, disturbance) bounded as
//!
//! ```text
//! ‖w‖₂ ≤ α ‖x‖₂ + β                                            (G.1)
//! ```
//!
//! (w in input units: for `f = D d` with D in range(B), `w = B⁺ D d` and
//! `β = ‖B⁺ D‖₂ · max ‖d‖`). With the law `u = u_eq − (C B)⁻¹ ν` the sliding variable obeys
//! `Ṡ = −ν + C B w`, and every component of `C B w` is at most `ρ(x) = ‖C B‖₂ (α ‖x‖ + β)`.
//! The law's switching term `ν = (η + ρ(x)) σ(S) + …` (η the rate of the reaching law)
//! therefore gives, for the sign and the unit-vector function,
//!
//! ```text
//! Sᵀ Ṡ ≤ −η ‖S‖                                                (G.2)
//! ```
//!
//! (component-wise: `S_i Ṡ_i ≤ −η |S_i|`, summed, and `‖S‖₁ ≥ ‖S‖₂`). With a gain limit
//! `k_max` (an actuator or a design limit) (G.2) is guaranteed on the region `‖x‖ ≤ X` only
//! when `η + ‖C B‖ (α X + β) ≤ k_max`; otherwise the design is refused with
//! [`ControlError::GainLimitTooLow`]. The derivation is in
//! `docs/derivations/sliding-mode-toolkit.md`.

use faer::{Mat, MatRef};
use vs_design::StateSpace;

use super::numerics::{input_gain_inverse, non_negative, spectral_norm};
use crate::ControlError;
use vs_design::dense::check_shape;

/// Relative residual `‖(I − B B⁺) d‖/‖d‖` above which a disturbance column is unmatched.
pub const MATCHING_TOLERANCE: f64 = 1e-9;

/// The bound (G.1) `‖w‖ ≤ α ‖x‖ + β` on the matched perturbation `f = B w`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatchedUncertainty {
    state_gain: f64,
    offset: f64,
}

impl MatchedUncertainty {
    /// No uncertainty (α = β = 0): the nominal law.
    pub fn none() -> Self {
        Self {
            state_gain: 0.0,
            offset: 0.0,
        }
    }

    /// `‖w‖ ≤ α ‖x‖ + β`.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"state_gain"` or `"offset"` for a negative
    /// or non-finite value.
    pub fn new(state_gain: f64, offset: f64) -> Result<Self, ControlError> {
        Ok(Self {
            state_gain: non_negative("state_gain", state_gain)?,
            offset: non_negative("offset", offset)?,
        })
    }

    /// The bound of a disturbance `f = D d` with `‖d‖₂ ≤ bound`, after checking that every
    /// column of D lies in range(B): `β = ‖B⁺ D‖₂ · bound`, α = 0.
    ///
    /// # Errors
    /// `Design(DimensionMismatch { what: "D" })` when D has ≠ n rows;
    /// `Design(NonFinite { what: "D" })`; [`ControlError::InvalidParameter`] named `"bound"`;
    /// [`ControlError::SingularSurfaceInput`] with `what = "Bᵀ B"` when B has dependent
    /// columns; [`ControlError::UnmatchedDisturbance`] for the first column of D with a
    /// relative residual above [`MATCHING_TOLERANCE`].
    pub fn from_disturbance(
        plant: &StateSpace,
        direction: MatRef<'_, f64>,
        bound: f64,
    ) -> Result<Self, ControlError> {
        let n = plant.n_states();
        check_shape("D", direction, n, direction.ncols())?;
        vs_design::dense::check_finite("D", direction)?;
        let bound = non_negative("bound", bound)?;
        let pinv = pseudo_inverse(plant.b())?;
        let projected = plant.b() * (&pinv * direction);
        for column in 0..direction.ncols() {
            let d = direction.col(column);
            let norm = d.norm_l2();
            if norm == 0.0 {
                continue;
            }
            let residual = (d - projected.col(column)).norm_l2() / norm;
            if residual > MATCHING_TOLERANCE {
                return Err(ControlError::UnmatchedDisturbance {
                    column,
                    residual,
                    tolerance: MATCHING_TOLERANCE,
                });
            }
        }
        let offset = spectral_norm((&pinv * direction).as_ref())? * bound;
        Ok(Self {
            state_gain: 0.0,
            offset,
        })
    }

    /// The sum of two bounds (triangle inequality): `(α₁ + α₂, β₁ + β₂)`.
    pub fn plus(self, other: Self) -> Self {
        Self {
            state_gain: self.state_gain + other.state_gain,
            offset: self.offset + other.offset,
        }
    }

    /// α of (G.1).
    pub fn state_gain(&self) -> f64 {
        self.state_gain
    }
    /// β of (G.1).
    pub fn offset(&self) -> f64 {
        self.offset
    }
    /// `α ‖x‖ + β`.
    pub fn bound(&self, state_norm: f64) -> f64 {
        self.state_gain * state_norm + self.offset
    }
}

/// `B⁺ = (Bᵀ B)⁻¹ Bᵀ` of a B with independent columns.
pub(crate) fn pseudo_inverse(b: MatRef<'_, f64>) -> Result<Mat<f64>, ControlError> {
    let btb = b.transpose() * b;
    let (inverse, _) = input_gain_inverse("Bᵀ B", btb.as_ref())?;
    Ok(inverse * b.transpose())
}

/// The switching gain `k(x) = η + ρ(x)`, `ρ(x) = ‖C B‖₂ (α ‖x‖ + β)`, capped at the limit
/// (which the design has checked is not reached on `‖x‖ ≤ X`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchingGain {
    margin: f64,
    input_norm: f64,
    uncertainty: MatchedUncertainty,
    limit: f64,
    required: f64,
}

impl SwitchingGain {
    /// Designs the gain for the input gain norm `‖C B‖₂` (or `‖G B‖₂`), the reaching margin
    /// η (the rate of the reaching law), the bounds, and optionally a gain limit that must
    /// hold on the region `‖x‖ ≤ state_bound`.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"gain_limit"` or `"state_bound"` for a
    /// non-positive or non-finite value, or `"state_bound"` (value NaN) when a gain limit
    /// and α > 0 are given without a state bound; [`ControlError::GainLimitTooLow`] when
    /// `η + ‖C B‖ (α X + β)` exceeds the limit.
    pub fn design(
        input_norm: f64,
        margin: f64,
        uncertainty: MatchedUncertainty,
        gain_limit: Option<f64>,
        state_bound: Option<f64>,
    ) -> Result<Self, ControlError> {
        let state_bound = match state_bound {
            Some(x) => Some(super::numerics::positive("state_bound", x)?),
            None => None,
        };
        let (limit, required) = match gain_limit {
            None => (f64::INFINITY, f64::NAN),
            Some(limit) => {
                let limit = super::numerics::positive("gain_limit", limit)?;
                let x = match state_bound {
                    Some(x) => x,
                    None if uncertainty.state_gain == 0.0 => 0.0,
                    None => {
                        return Err(ControlError::InvalidParameter {
                            name: "state_bound",
                            value: f64::NAN,
                            requirement: "given when a gain limit and a state-proportional bound are both set",
                        });
                    }
                };
                let required = margin + input_norm * uncertainty.bound(x);
                if required > limit {
                    return Err(ControlError::GainLimitTooLow { required, limit });
                }
                (limit, required)
            }
        };
        Ok(Self {
            margin,
            input_norm,
            uncertainty,
            limit,
            required,
        })
    }

    /// `k(x) = min(η + ‖C B‖ (α ‖x‖ + β), k_max)` for `‖x‖ = state_norm`.
    #[inline]
    pub fn at(&self, state_norm: f64) -> f64 {
        let k = self.margin
            + self.input_norm
                * (self.uncertainty.state_gain * state_norm + self.uncertainty.offset);
        if k < self.limit { k } else { self.limit }
    }

    /// The reaching margin η.
    pub fn margin(&self) -> f64 {
        self.margin
    }
    /// `‖C B‖₂` (or `‖G B‖₂`).
    pub fn input_norm(&self) -> f64 {
        self.input_norm
    }
    /// The bounds (G.1).
    pub fn uncertainty(&self) -> MatchedUncertainty {
        self.uncertainty
    }
    /// The gain limit (infinite when none was given).
    pub fn limit(&self) -> f64 {
        self.limit
    }
    /// The gain needed on the region `‖x‖ ≤ X` (NaN when no limit was given).
    pub fn required(&self) -> f64 {
        self.required
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vs_design::dense::from_rows;

    fn plant() -> StateSpace {
        StateSpace::from_pair(
            from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]]).unwrap(),
            from_rows("B", &[&[0.0], &[2.0]]).unwrap(),
        )
        .unwrap()
    }

    #[test]
    fn matched_disturbance_bound_is_in_input_units() {
        let d = from_rows("D", &[&[0.0], &[4.0]]).unwrap();
        let u = MatchedUncertainty::from_disturbance(&plant(), d.as_ref(), 0.5).unwrap();
        // w = B⁺ D d = 2 d, |d| ≤ 0.5.
        assert!((u.offset() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn unmatched_direction_and_low_limit_are_refused() {
        let d = from_rows("D", &[&[0.0], &[1.0]]).unwrap();
        let d2 = from_rows("D", &[&[0.0, 1.0], &[1.0, 0.0]]).unwrap();
        assert!(MatchedUncertainty::from_disturbance(&plant(), d.as_ref(), 1.0).is_ok());
        assert!(matches!(
            MatchedUncertainty::from_disturbance(&plant(), d2.as_ref(), 1.0),
            Err(ControlError::UnmatchedDisturbance { column: 1, .. })
        ));
        let u = MatchedUncertainty::new(1.0, 2.0).unwrap();
        // 0.5 + 2 (1·3 + 2) = 10.5 > 10.
        assert!(matches!(
            SwitchingGain::design(2.0, 0.5, u, Some(10.0), Some(3.0)),
            Err(ControlError::GainLimitTooLow { required, limit })
                if (required - 10.5).abs() < 1e-12 && limit == 10.0
        ));
        let g = SwitchingGain::design(2.0, 0.5, u, Some(11.0), Some(3.0)).unwrap();
        assert_eq!(g.at(0.0), 4.5);
        assert_eq!(g.at(100.0), 11.0);
    }
}
