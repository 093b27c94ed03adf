//! Coulomb plus viscous friction `F = F_c sign(v) + f_v v` on the velocity v.
//!
//! At `v = 0` the discontinuous model returns `F = 0` (`sign(0) = 0`): the static friction
//! force at rest is not determined by the velocity alone, and zero is the value an
//! integrator sees on average when the velocity chatters across zero. The smooth variant
//! replaces `sign(v)` by `tanh(v / v_s)`, which is continuous and has no stiction.

use crate::PlantError;
use crate::block::ScalarElement;
use crate::error::{non_negative, positive};

/// How `sign(v)` is evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrictionSign {
    /// The discontinuous `sign(v)`, with `sign(0) = 0`.
    Discontinuous,
    /// The smooth `tanh(v / velocity_scale)`, `velocity_scale > 0`.
    Smooth {
        /// The velocity `v_s` over which the Coulomb force builds up.
        velocity_scale: f64,
    },
}

/// Coulomb plus viscous friction, memoryless.
///
/// ```
/// use vs_plant::block::ScalarElement;
/// use vs_plant::nonlinear::{Friction, FrictionSign};
/// let mut friction = Friction::new(0.5, 0.1, FrictionSign::Discontinuous)?;
/// assert_eq!(friction.step(2.0), 0.5 + 0.2);
/// assert_eq!(friction.step(0.0), 0.0);
/// # Ok::<(), vs_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    coulomb: f64,
    viscous: f64,
    sign: FrictionSign,
    last_output: f64,
}

impl Friction {
    /// Friction with Coulomb level `F_c = coulomb ≥ 0` and viscous coefficient
    /// `f_v = viscous ≥ 0`.
    ///
    /// # Errors
    /// [`PlantError::InvalidParameter`] for a negative or non-finite coefficient or a
    /// non-positive velocity scale.
    pub fn new(coulomb: f64, viscous: f64, sign: FrictionSign) -> Result<Self, PlantError> {
        let coulomb = non_negative("F_c", coulomb)?;
        let viscous = non_negative("f_v", viscous)?;
        if let FrictionSign::Smooth { velocity_scale } = sign {
            positive("velocity_scale", velocity_scale)?;
        }
        Ok(Self {
            coulomb,
            viscous,
            sign,
            last_output: 0.0,
        })
    }

    /// The friction force at velocity `v`.
    #[inline]
    pub fn force(&self, v: f64) -> f64 {
        let s = match self.sign {
            FrictionSign::Discontinuous => {
                if v > 0.0 {
                    1.0
                } else if v < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            }
            FrictionSign::Smooth { velocity_scale } => (v / velocity_scale).tanh(),
        };
        self.coulomb * s + self.viscous * v
    }
}

impl ScalarElement for Friction {
    #[inline]
    fn step(&mut self, v: f64) -> f64 {
        self.last_output = self.force(v);
        self.last_output
    }

    fn current_output(&self) -> f64 {
        self.last_output
    }

    fn reset(&mut self) {
        self.last_output = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_and_errors() {
        let f = Friction::new(1.0, 0.5, FrictionSign::Discontinuous).unwrap();
        assert_eq!(f.force(-2.0), -2.0);
        assert_eq!(f.force(0.0), 0.0);
        let s = Friction::new(
            1.0,
            0.0,
            FrictionSign::Smooth {
                velocity_scale: 0.1,
            },
        )
        .unwrap();
        // tanh(10) differs from 1 by 2e-9.
        assert!((s.force(1.0) - 1.0).abs() < 1e-8);
        assert_eq!(s.force(0.0), 0.0);
        assert!(matches!(
            Friction::new(-1.0, 0.0, FrictionSign::Discontinuous),
            Err(PlantError::InvalidParameter { name: "F_c", .. })
        ));
        assert!(matches!(
            Friction::new(1.0, f64::NAN, FrictionSign::Discontinuous),
            Err(PlantError::InvalidParameter { name: "f_v", .. })
        ));
        assert!(matches!(
            Friction::new(
                1.0,
                0.0,
                FrictionSign::Smooth {
                    velocity_scale: 0.0
                }
            ),
            Err(PlantError::InvalidParameter {
                name: "velocity_scale",
                ..
            })
        ));
    }
}
