//! The switching function σ(S) of a sliding-mode law: the discontinuous sign function of
//! Utkin (1977), its continuous approximations with a boundary layer (the saturation of
//! Slotine and Sastry, 1983; the sigmoid `s/(|s| + δ)` and `tanh(s/φ)`), and the unit-vector
//! law `S/‖S‖` of Ryan and Corless (1984) for m > 1 inputs, with its boundary layer
//! `S/(‖S‖ + δ)` (Edwards and Spurgeon, 1998, ch. 3).
//!
//! Component-wise functions act on each `S_i`; the unit-vector law acts on the whole vector.
//! For m = 1 the unit-vector law is the sign function (δ = 0) or the sigmoid (δ > 0), which
//! is also what [`SwitchingFunction::apply`] returns for it on one channel. Outside the
//! layer (|s| ≥ φ) the saturation equals the sign function, so the reaching condition of a
//! design holds there; the sigmoid, tanh and the unit vector with δ > 0 only approach ±1,
//! and a law using them meets the reaching condition with the margin scaled by
//! `|σ(s)| < 1` (the derivation in `docs/derivations/sliding-mode-toolkit.md`).

use nalgebra::SVector;

use crate::ControlError;

/// The switching function σ(S).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum SwitchingFunction {
    /// `sgn(S_i)` (with `sgn(0) = 0`): ideal sliding, chattering under sampling.
    Sign,
    /// `sat(S_i / φ)`: a boundary layer of half-width φ > 0.
    BoundaryLayer {
        /// The layer half-width φ.
        width: f64,
    },
    /// The sigmoid `S_i / (|S_i| + δ)`, δ > 0.
    Sigmoid {
        /// The smoothing constant δ.
        delta: f64,
    },
    /// `tanh(S_i / φ)`, φ > 0.
    Tanh {
        /// The layer width φ.
        width: f64,
    },
    /// The unit-vector law `S / (‖S‖₂ + δ)`, δ ≥ 0 (δ = 0: `S/‖S‖`, and 0 at S = 0).
    UnitVector {
        /// The boundary-layer constant δ.
        delta: f64,
    },
}

impl SwitchingFunction {
    /// The saturation `sat(s/φ)`.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"boundary layer width"` for φ ≤ 0 or
    /// non-finite.
    pub fn boundary_layer(width: f64) -> Result<Self, ControlError> {
        let s = Self::BoundaryLayer { width };
        s.validate()?;
        Ok(s)
    }

    /// The sigmoid `s/(|s| + δ)`.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"sigmoid delta"` for δ ≤ 0 or non-finite.
    pub fn sigmoid(delta: f64) -> Result<Self, ControlError> {
        let s = Self::Sigmoid { delta };
        s.validate()?;
        Ok(s)
    }

    /// `tanh(s/φ)`.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"tanh width"` for φ ≤ 0 or non-finite.
    pub fn tanh(width: f64) -> Result<Self, ControlError> {
        let s = Self::Tanh { width };
        s.validate()?;
        Ok(s)
    }

    /// The unit-vector law `S/(‖S‖ + δ)`.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"unit vector delta"` for δ < 0 or
    /// non-finite.
    pub fn unit_vector(delta: f64) -> Result<Self, ControlError> {
        let s = Self::UnitVector { delta };
        s.validate()?;
        Ok(s)
    }

    /// Checks the parameters.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] for a non-positive or non-finite width or δ (δ = 0
    /// is allowed for the unit-vector law).
    pub fn validate(&self) -> Result<(), ControlError> {
        let (name, value, ok, requirement) = match *self {
            Self::Sign => return Ok(()),
            Self::BoundaryLayer { width } => (
                "boundary layer width",
                width,
                width > 0.0,
                "finite and positive",
            ),
            Self::Sigmoid { delta } => ("sigmoid delta", delta, delta > 0.0, "finite and positive"),
            Self::Tanh { width } => ("tanh width", width, width > 0.0, "finite and positive"),
            Self::UnitVector { delta } => (
                "unit vector delta",
                delta,
                delta >= 0.0,
                "finite and non-negative",
            ),
        };
        if ok && value.is_finite() {
            Ok(())
        } else {
            Err(ControlError::InvalidParameter {
                name,
                value,
                requirement,
            })
        }
    }

    /// Whether σ is discontinuous at S = 0 (sign, unit vector with δ = 0).
    pub fn is_discontinuous(&self) -> bool {
        match *self {
            Self::Sign => true,
            Self::UnitVector { delta } => delta == 0.0,
            Self::BoundaryLayer { .. } | Self::Sigmoid { .. } | Self::Tanh { .. } => false,
        }
    }

    /// Whether σ acts on the whole vector S (the unit-vector law) rather than per channel.
    pub fn is_vector(&self) -> bool {
        matches!(self, Self::UnitVector { .. })
    }

    /// σ(s) on one channel (for the unit-vector law, its m = 1 case `s/(|s| + δ)`).
    #[inline]
    pub fn apply(&self, s: f64) -> f64 {
        match *self {
            Self::Sign => sign(s),
            Self::BoundaryLayer { width } => (s / width).clamp(-1.0, 1.0),
            Self::Sigmoid { delta } => unit(s, s.abs(), delta),
            Self::Tanh { width } => (s / width).tanh(),
            Self::UnitVector { delta } => unit(s, s.abs(), delta),
        }
    }

    /// σ(S) on the vector: component-wise, or `S/(‖S‖ + δ)` for the unit-vector law.
    /// Allocates nothing.
    #[inline]
    pub fn apply_vector<const M: usize>(&self, s: &SVector<f64, M>) -> SVector<f64, M> {
        match *self {
            Self::UnitVector { delta } => {
                let norm = s.norm();
                if norm > 1e-150 && norm < 1e150 {
                    return s.map(|si| unit(si, norm, delta));
                }
                // Out of the safe range (‖S‖ underflows, overflows or is not a number):
                // `S / (‖S‖ + δ) = T / (‖T‖ + δ / t)` with `T = S / t`, t the largest |S_i|.
                let largest = s.amax();
                if largest == 0.0 || !largest.is_finite() {
                    return s.map(|si| unit(si, norm, delta));
                }
                let t = s / largest;
                let t_norm = t.norm();
                t.map(|ti| unit(ti, t_norm, delta / largest))
            }
            _ => s.map(|si| self.apply(si)),
        }
    }

    /// The switching term `k σ(S)` for a gain k ≥ 0. For [`SwitchingFunction::Sign`] the
    /// products k · (±1, 0) are selected instead of multiplied (the same numbers, one
    /// multiplication less on a law's critical path; a NaN component gives 0, and the loop
    /// refuses the non-finite state that produced it). Allocates nothing.
    #[inline]
    pub fn scaled_vector<const M: usize>(&self, s: &SVector<f64, M>, k: f64) -> SVector<f64, M> {
        match *self {
            Self::Sign => s.map(|si| {
                if si > 0.0 {
                    k
                } else if si < 0.0 {
                    -k
                } else {
                    0.0
                }
            }),
            _ => self.apply_vector(s) * k,
        }
    }
}

/// `sgn(s)` with `sgn(0) = 0` (and NaN for NaN).
#[inline]
pub(crate) fn sign(s: f64) -> f64 {
    if s > 0.0 {
        1.0
    } else if s < 0.0 {
        -1.0
    } else {
        s * 0.0
    }
}

/// `s / (norm + δ)`, 0 when the denominator is 0 (then s = 0 as well).
/// `s / (norm + δ)`, 0 when the denominator is 0. A sum that overflows (both near
/// `f64::MAX`) is taken at half scale: the quotient itself is at most 1.
#[inline]
fn unit(s: f64, norm: f64, delta: f64) -> f64 {
    let denominator = norm + delta;
    if denominator == f64::INFINITY && norm.is_finite() {
        (0.5 * s) / (0.5 * norm + 0.5 * delta)
    } else if denominator > 0.0 {
        s / denominator
    } else {
        0.0
    }
}

/// ‖S‖₂ without underflow or spurious overflow: the plain sum of squares when it is safely in
/// range (the switching loop's usual case), otherwise scaled by the largest component. The
/// plain norm of `(5e-324, 5e-324)` is 0 (its squares underflow) and of `(1e200, 0)` is ∞.
/// (The unit-vector law itself scales S instead, since ‖S‖ may exceed `f64::MAX`.)
#[inline]
pub(crate) fn euclidean_norm<const M: usize>(s: &SVector<f64, M>) -> f64 {
    let norm = s.norm();
    if norm > 1e-150 && norm < 1e150 {
        return norm;
    }
    let largest = s.amax();
    if largest == 0.0 || !largest.is_finite() {
        return norm;
    }
    largest * s.map(|si| si / largest).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// `k σ(S)` equals σ(S) times k for every function, the sign's selected products
    /// included, on values either side of zero and at zero.
    #[test]
    fn scaled_vector_is_the_gain_times_the_function() {
        let s = nalgebra::Vector3::new(-0.7, 0.0, 2.5e-3);
        for f in [
            SwitchingFunction::Sign,
            SwitchingFunction::boundary_layer(0.01).unwrap(),
            SwitchingFunction::sigmoid(0.1).unwrap(),
            SwitchingFunction::tanh(0.2).unwrap(),
            SwitchingFunction::unit_vector(0.0).unwrap(),
        ] {
            for k in [0.0, 1.0, 3.7] {
                assert_eq!(
                    f.scaled_vector(&s, k),
                    f.apply_vector(&s) * k,
                    "{f:?}, k = {k}"
                );
            }
        }
    }

    #[test]
    fn scalar_functions_match_their_definitions() {
        assert_eq!(SwitchingFunction::Sign.apply(0.0), 0.0);
        assert_eq!(SwitchingFunction::Sign.apply(-1e-300), -1.0);
        assert!(SwitchingFunction::Sign.apply(f64::NAN).is_nan());
        let sat = SwitchingFunction::boundary_layer(0.5).unwrap();
        assert_eq!(sat.apply(0.25), 0.5);
        assert_eq!(sat.apply(-3.0), -1.0);
        let sig = SwitchingFunction::sigmoid(0.1).unwrap();
        assert!((sig.apply(0.1) - 0.5).abs() < 1e-15);
        let th = SwitchingFunction::tanh(2.0).unwrap();
        assert!((th.apply(2.0) - 1.0_f64.tanh()).abs() < 1e-15);
        let uv = SwitchingFunction::unit_vector(0.0).unwrap();
        assert_eq!(uv.apply(-2.0), -1.0);
        assert_eq!(uv.apply(0.0), 0.0);
    }

    #[test]
    fn unit_vector_has_unit_norm_outside_zero() {
        let uv = SwitchingFunction::unit_vector(0.0).unwrap();
        let v = uv.apply_vector(&Vector2::new(3.0, -4.0));
        assert!((v.norm() - 1.0).abs() < 1e-15);
        assert!((v[0] - 0.6).abs() < 1e-15);
        assert_eq!(uv.apply_vector(&Vector2::zeros()), Vector2::zeros());
        let layer = SwitchingFunction::unit_vector(5.0).unwrap();
        assert!((layer.apply_vector(&Vector2::new(3.0, -4.0)).norm() - 0.5).abs() < 1e-15);
    }

    #[test]
    fn parameters_are_validated() {
        assert!(matches!(
            SwitchingFunction::sigmoid(0.0),
            Err(ControlError::InvalidParameter {
                name: "sigmoid delta",
                ..
            })
        ));
        assert!(matches!(
            SwitchingFunction::tanh(f64::INFINITY),
            Err(ControlError::InvalidParameter {
                name: "tanh width",
                ..
            })
        ));
        assert!(matches!(
            SwitchingFunction::unit_vector(-1.0),
            Err(ControlError::InvalidParameter {
                name: "unit vector delta",
                ..
            })
        ));
        assert!(SwitchingFunction::unit_vector(0.0).is_ok());
    }
}
