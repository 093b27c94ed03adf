//! The relay with hysteresis: it switches on when the input reaches the on-threshold, off
//! when it falls to the off-threshold (`off ≤ on`), and outputs one of two levels.

use crate::PlantError;
use crate::block::{ElementState, ScalarElement};
use crate::error::finite;

/// The relay's memory: whether it is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RelayState {
    /// `true` when the relay outputs its on-level.
    pub on: bool,
}

/// A relay with hysteresis.
///
/// ```
/// use vs_plant::block::ScalarElement;
/// use vs_plant::nonlinear::Relay;
/// let mut relay = Relay::new(0.5, -0.5, 1.0, -1.0, false)?;
/// assert_eq!(relay.step(0.2), -1.0);
/// assert_eq!(relay.step(0.6), 1.0);
/// assert_eq!(relay.step(-0.2), 1.0);
/// # Ok::<(), vs_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relay {
    on_threshold: f64,
    off_threshold: f64,
    on_level: f64,
    off_level: f64,
    initial: RelayState,
    state: RelayState,
}

impl Relay {
    /// A relay that switches on at `v ≥ on_threshold`, off at `v ≤ off_threshold`, and
    /// outputs `on_level` or `off_level`; `initially_on` is its initial state.
    ///
    /// # Errors
    /// [`PlantError::InvalidParameter`] for a non-finite value or
    /// `off_threshold > on_threshold`.
    pub fn new(
        on_threshold: f64,
        off_threshold: f64,
        on_level: f64,
        off_level: f64,
        initially_on: bool,
    ) -> Result<Self, PlantError> {
        let on_threshold = finite("on_threshold", on_threshold)?;
        let off_threshold = finite("off_threshold", off_threshold)?;
        if off_threshold > on_threshold {
            return Err(PlantError::InvalidParameter {
                name: "off_threshold",
                value: off_threshold,
                requirement: "<= on_threshold",
            });
        }
        let initial = RelayState { on: initially_on };
        Ok(Self {
            on_threshold,
            off_threshold,
            on_level: finite("on_level", on_level)?,
            off_level: finite("off_level", off_level)?,
            initial,
            state: initial,
        })
    }
}

impl ScalarElement for Relay {
    #[inline]
    fn step(&mut self, v: f64) -> f64 {
        if v >= self.on_threshold {
            self.state.on = true;
        } else if v <= self.off_threshold {
            self.state.on = false;
        }
        self.current_output()
    }

    fn current_output(&self) -> f64 {
        if self.state.on {
            self.on_level
        } else {
            self.off_level
        }
    }

    fn reset(&mut self) {
        self.state = self.initial;
    }
}

impl ElementState for Relay {
    type State = RelayState;

    fn state(&self) -> RelayState {
        self.state
    }

    fn set_state(&mut self, state: RelayState) -> Result<(), PlantError> {
        self.state = state;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switches_with_hysteresis() {
        let mut relay = Relay::new(1.0, -1.0, 2.0, 0.0, true).unwrap();
        assert_eq!(relay.step(0.0), 2.0);
        assert_eq!(relay.step(-1.0), 0.0);
        assert_eq!(relay.step(0.9), 0.0);
        assert_eq!(relay.step(1.0), 2.0);
        relay.reset();
        assert_eq!(relay.state(), RelayState { on: true });
        assert!(matches!(
            Relay::new(-1.0, 1.0, 1.0, 0.0, false),
            Err(PlantError::InvalidParameter {
                name: "off_threshold",
                ..
            })
        ));
        assert!(matches!(
            Relay::new(1.0, -1.0, f64::INFINITY, 0.0, false),
            Err(PlantError::InvalidParameter {
                name: "on_level",
                ..
            })
        ));
    }
}
