//! The motion rule of paper B's extended hysteresis and the element that applies it.
//!
//! From a state `(v_prev, u_prev)`, a new input v gives
//! `u = clamp(u_prev + m_b (v − v_prev), F_asc(v), F_desc(v))` when v increases,
//! `u = clamp(u_prev + m_t (v − v_prev), F_asc(v), F_desc(v))` when v decreases, and
//! `u = u_prev` when v is unchanged. Inside the loop the output moves parallel to B when the
//! input rises and parallel to T when it falls, until it meets a boundary, which it then
//! follows. Because every boundary piece that the free motion can meet from inside is at
//! least as steep as the free motion (rising: B, R are steeper than or parallel to B;
//! falling: T, L against T) or is met from the other side and then held (T when rising, B
//! when falling), the clamp is the exact end point of the continuous motion for an input
//! that is monotone within the sample, so the element may be sampled at any rate.

use super::params::HysteresisParams;
use crate::PlantError;
use crate::block::{ElementState, ScalarElement};

/// The memory of the hysteresis: the last input and output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HysteresisState {
    /// The last input `v_prev`.
    pub input: f64,
    /// The last output `u_prev`.
    pub output: f64,
}

/// The extended hysteresis element with explicit state.
///
/// ```
/// use vs_plant::block::ScalarElement;
/// use vs_plant::nonlinear::{Hysteresis, HysteresisParams};
/// let params = HysteresisParams::dead_zone(-1.0, 1.0, 2.0, 2.0)?;
/// let mut element = Hysteresis::new(params, 0.0, 0.0)?;
/// assert_eq!(element.step(2.0), 2.0);
/// # Ok::<(), vs_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hysteresis {
    params: HysteresisParams,
    initial: HysteresisState,
    state: HysteresisState,
}

impl Hysteresis {
    /// The element at initial input `v0` with initial output `u0`.
    ///
    /// # Errors
    /// [`PlantError::InvalidParameter`] for a non-finite `v0` or `u0`;
    /// [`PlantError::InitialOutputOutsideLoop`] when `u0 ∉ [F_asc(v0), F_desc(v0)]`.
    pub fn new(
        params: HysteresisParams,
        initial_input: f64,
        initial_output: f64,
    ) -> Result<Self, PlantError> {
        let initial = HysteresisState {
            input: initial_input,
            output: initial_output,
        };
        check_state(&params, initial)?;
        Ok(Self {
            params,
            initial,
            state: initial,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &HysteresisParams {
        &self.params
    }
}

/// The motion rule, as a pure function of the parameters, the state and the new input.
#[inline]
pub(crate) fn next_output(params: &HysteresisParams, state: HysteresisState, v: f64) -> f64 {
    let free = if v > state.input {
        state.output + params.m_b() * (v - state.input)
    } else if v < state.input {
        state.output + params.m_t() * (v - state.input)
    } else {
        return state.output;
    };
    free.max(params.ascending(v)).min(params.descending(v))
}

fn check_state(params: &HysteresisParams, state: HysteresisState) -> Result<(), PlantError> {
    crate::error::finite("v0", state.input)?;
    crate::error::finite("u0", state.output)?;
    let lower = params.ascending(state.input);
    let upper = params.descending(state.input);
    if state.output < lower || state.output > upper {
        return Err(PlantError::InitialOutputOutsideLoop {
            input: state.input,
            output: state.output,
            lower,
            upper,
        });
    }
    Ok(())
}

impl ScalarElement for Hysteresis {
    #[inline]
    fn step(&mut self, v: f64) -> f64 {
        let u = next_output(&self.params, self.state, v);
        self.state = HysteresisState {
            input: v,
            output: u,
        };
        u
    }

    fn current_output(&self) -> f64 {
        self.state.output
    }

    fn reset(&mut self) {
        self.state = self.initial;
    }
}

impl ElementState for Hysteresis {
    type State = HysteresisState;

    fn state(&self) -> HysteresisState {
        self.state
    }

    fn set_state(&mut self, state: HysteresisState) -> Result<(), PlantError> {
        check_state(&self.params, state)?;
        self.state = state;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn traces_the_major_loop() {
        let params = HysteresisParams::backlash(1.0, 0.5).unwrap();
        let mut h = Hysteresis::new(params, 0.0, 0.0).unwrap();
        assert_eq!(h.step(0.4), 0.0);
        assert_eq!(h.step(2.0), 1.5);
        assert_eq!(h.step(1.5), 1.5);
        assert_eq!(h.step(-1.0), -0.5);
        h.reset();
        assert_eq!(
            h.state(),
            HysteresisState {
                input: 0.0,
                output: 0.0
            }
        );
        assert!(matches!(
            Hysteresis::new(params, 0.0, 0.6),
            Err(PlantError::InitialOutputOutsideLoop { .. })
        ));
        assert!(matches!(
            Hysteresis::new(params, f64::INFINITY, 0.0),
            Err(PlantError::InvalidParameter { name: "v0", .. })
        ));
        assert!(matches!(
            h.set_state(HysteresisState {
                input: 2.0,
                output: 0.0
            }),
            Err(PlantError::InitialOutputOutsideLoop {
                lower: 1.5,
                upper: 2.5,
                ..
            })
        ));
    }
}
