//! The motion rule of paper B's extended hysteresis and the element that applies it.
//!
//! From a state `(v_prev, u_prev)`, a new input v gives
//! `u = clamp(u_prev + m_b (v − v_prev), F_asc(v), F_desc(v))` when v increases,
//! `u = clamp(u_prev + m_t (v − v_prev), F_asc(v), F_desc(v))` when v decreases, and
//! `u = u_prev` when v is unchanged. Inside the loop the output moves parallel to B when the
//! input rises and parallel to T when it falls, until it meets a boundary, which it then
//! follows.
//!
//! The clamp is the exact end point of this continuous motion for an input that is monotone
//! within the sample in every case but two: a rising step that starts on the inferior branch
//! I (left of `P_bl`, where the loop is closed) when `m_i < m_b`, and a falling step that
//! starts on the superior branch S (right of `P_tr`) when `m_s < m_t`. There the continuous
//! motion first follows the outer branch to the corner and only then enters the loop
//! (along B, resp. T, which the free motion from the corner is), while the one-shot clamp
//! starts the free motion at the old point and ends inside the loop, so the output would
//! depend on the sampling rate (the integration tests found, e.g., 0.1 against 0.0991 for
//! one step against two). We therefore start such a step at the corner: `(v_prev, u_prev)`
//! is replaced by `P_bl` (rising) or `P_tr` (falling) when the step crosses that corner
//! from the outer branch. Everywhere else this is the clamp rule above, unchanged; for
//! backlash (no corners) and the dead zone (a collapsed loop) it changes nothing. With it,
//! the element may be sampled at any rate.

use super::params::{HysteresisParams, Point};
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
        check_state(&params, initial, ["v0", "u0"])?;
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
    let corners = params.corners();
    let free = if v > state.input {
        let start = match corners {
            Some(c) if state.input < c.bottom_left.v && v > c.bottom_left.v => c.bottom_left,
            _ => Point {
                v: state.input,
                u: state.output,
            },
        };
        start.u + params.m_b() * (v - start.v)
    } else if v < state.input {
        let start = match corners {
            Some(c) if state.input > c.top_right.v && v < c.top_right.v => c.top_right,
            _ => Point {
                v: state.input,
                u: state.output,
            },
        };
        start.u + params.m_t() * (v - start.v)
    } else {
        return state.output;
    };
    free.max(params.ascending(v)).min(params.descending(v))
}

/// Checks that `state` is finite and inside the loop; a non-finite entry is reported under
/// `names` (the constructor's argument names, or the state's field names).
fn check_state(
    params: &HysteresisParams,
    state: HysteresisState,
    names: [&'static str; 2],
) -> Result<(), PlantError> {
    let [input_name, output_name] = names;
    crate::error::finite(input_name, state.input)?;
    crate::error::finite(output_name, state.output)?;
    let ascending = params.ascending(state.input);
    let descending = params.descending(state.input);
    // At a corner the two boundaries meet in exact arithmetic, but the branch formulas on
    // either side may round to F_asc > F_desc there; the motion rule then returns F_desc.
    // Admit the closed interval between the two, so every state the element reaches is one
    // it accepts back.
    let (lower, upper) = (ascending.min(descending), ascending.max(descending));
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
        check_state(&self.params, state, ["input", "output"])?;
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

    #[test]
    fn rising_off_a_shallow_inferior_branch_enters_at_the_corner() {
        use crate::nonlinear::HysteresisCoefficients;
        // m_i = 0.1 < m_b = 0.4: the case where the one-shot clamp is not exact.
        let params = HysteresisParams::new(HysteresisCoefficients {
            m_t: 0.0,
            m_l: 1.9,
            m_r: 2.2,
            m_b: 0.4,
            m_s: 0.1,
            m_i: 0.1,
            c_t: 0.1,
            c_l: -1.8,
            c_r: 0.1,
            c_b: -0.1,
        })
        .unwrap();
        let p_bl = params.corners().unwrap().bottom_left;
        let start = p_bl.v - 2.0;
        let on_inferior = params.ascending(start);
        assert_eq!(on_inferior, params.descending(start)); // the loop is closed there
        // By the geometry: follow I up to P_bl, then B (the free motion from P_bl), so at
        // v = 0 (left of P_br) the output is B(0) = c_b.
        let expected = -0.1;
        let mut coarse = Hysteresis::new(params, start, on_inferior).unwrap();
        let mut fine = coarse;
        assert!((coarse.step(0.0) - expected).abs() < 1e-15);
        for i in 1..=10 {
            fine.step(start * (1.0 - f64::from(i) / 10.0));
        }
        assert!((fine.current_output() - expected).abs() < 1e-15);
        // The literal one-shot rule would have ended inside the loop, above B(0).
        let literal = (on_inferior + 0.4 * (0.0 - start))
            .max(params.ascending(0.0))
            .min(params.descending(0.0));
        assert!(literal > expected + 0.05);
        // The mirror case, m_s = 0.1 < m_t = 0.3: falling off S enters along T at P_tr.
        let k = params.coefficients().unwrap();
        let params = HysteresisParams::new(HysteresisCoefficients { m_t: 0.3, ..k }).unwrap();
        let p_tr = params.corners().unwrap().top_right;
        let start = p_tr.v + 2.0;
        let mut element = Hysteresis::new(params, start, params.ascending(start)).unwrap();
        let v = p_tr.v - 0.01;
        assert!((element.step(v) - (0.3 * v + 0.1)).abs() < 1e-15);
    }
}
