//! The interface between a sampled controller and the simulator's closed loop.
//!
//! A [`Controller`] is called once per sample period `T_c` with what it may measure and
//! returns the command that the loop holds until the next sample (zero-order hold). Its own
//! memory (an observer state, a filtered reference) lives inside it and is cleared by
//! [`Controller::reset`]. Nothing here allocates: measurements and outputs are
//! const-generic nalgebra vectors passed by reference and by value.
//!
//! Both closed loops of the project fit the one measurement type [`LoopMeasurement`]:
//!
//! - Paper A (model following, eqs (5)–(6)): the controller reads the reference r, the
//!   reference-model state `x_m` of `ẋm = Am xm + Bm r` and the measured plant state `x_p`
//!   (the plant's output with C = I), forms `S = C (x_m − x_p)` and returns `u`.
//! - Paper B (output zeroing, sections III–V): the controller reads only the measured output
//!   `y_m = f_y(C x)`; the reference and model parts are zero-sized (`NM = R = 0`); it runs
//!   its reduced-order observer (4) internally and returns the actuator command `v`.
//!
//! A controller may expose internal signals (the sliding variable S, an observer estimate)
//! through [`Controller::diagnostic_names`] and [`Controller::diagnostics`]; the simulator
//! records them as trace columns, which is how run metrics such as the reaching time of S
//! are computed.

use nalgebra::SVector;

/// What the closed loop hands a controller at a sample instant `t_k = k T_c`.
///
/// `NM` is the dimension of the reference-model state, `P` of the measured output and `R`
/// of the reference; a loop without a reference model uses `NM = 0`, one without a
/// reference `R = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopMeasurement<const NM: usize, const P: usize, const R: usize> {
    /// The sample time `t_k`.
    pub time: f64,
    /// The reference r(t_k).
    pub reference: SVector<f64, R>,
    /// The reference-model state `x_m(t_k)` (paper A).
    pub model_state: SVector<f64, NM>,
    /// The measured output `y_m(t_k)`, after the sensor element (paper A: the plant state;
    /// paper B: `f_y(C x)`).
    pub measured_output: SVector<f64, P>,
}

/// A discrete-time controller sampled every [`Controller::sample_period`] seconds.
///
/// Implementations must not allocate in [`Controller::update`] or
/// [`Controller::diagnostics`]: they are called inside the simulation loop.
pub trait Controller {
    /// What the controller measures at a sample instant (usually a [`LoopMeasurement`]).
    type Measurement;
    /// What it commands (usually an `SVector<f64, M>`), held until the next sample.
    type Output: Copy;

    /// The sample period `T_c` (seconds) the controller was designed for; its internal
    /// discrete dynamics (an observer discretised at `T_c`) rely on being called exactly this
    /// often. A simulator requires it to be a positive integer multiple of its step.
    fn sample_period(&self) -> f64;

    /// Advances the controller's memory by one sample with the new measurement and returns
    /// the command.
    fn update(&mut self, measurement: &Self::Measurement) -> Self::Output;

    /// Returns the controller to its initial memory (observer state, previous sample).
    fn reset(&mut self);

    /// Names of the internal signals exposed by [`Controller::diagnostics`] (e.g. `"S1"`),
    /// one per channel for any number of channels. A simulator asks once per run, before
    /// the loop, and never inside it; the default exposes none.
    fn diagnostic_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// Writes the internal signals of the last update, one per name of
    /// [`Controller::diagnostic_names`], into `out` (whose length equals that number).
    /// The default writes nothing.
    fn diagnostics(&self, out: &mut [f64]) {
        let _ = out;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A saturating proportional law with an integrator, enough to exercise the trait.
    struct PiController {
        period: f64,
        integral: f64,
        last_error: f64,
    }

    impl Controller for PiController {
        type Measurement = LoopMeasurement<0, 1, 1>;
        type Output = SVector<f64, 1>;
        fn sample_period(&self) -> f64 {
            self.period
        }
        fn update(&mut self, m: &Self::Measurement) -> Self::Output {
            let error = m.reference[0] - m.measured_output[0];
            self.integral += error * self.period;
            self.last_error = error;
            SVector::<f64, 1>::new(2.0 * error + self.integral)
        }
        fn reset(&mut self) {
            self.integral = 0.0;
            self.last_error = 0.0;
        }
        fn diagnostic_names(&self) -> Vec<String> {
            vec!["error".to_owned()]
        }
        fn diagnostics(&self, out: &mut [f64]) {
            out[0] = self.last_error;
        }
    }

    #[test]
    fn update_reset_and_diagnostics() {
        let mut c = PiController {
            period: 0.5,
            integral: 0.0,
            last_error: 0.0,
        };
        let m = LoopMeasurement {
            time: 0.0,
            reference: SVector::<f64, 1>::new(1.0),
            model_state: SVector::<f64, 0>::zeros(),
            measured_output: SVector::<f64, 1>::new(0.0),
        };
        // error 1: u = 2·1 + 0.5·1, then 2·1 + 0.5·2.
        assert_eq!(c.update(&m)[0], 2.5);
        assert_eq!(c.update(&m)[0], 3.0);
        let mut out = [0.0];
        c.diagnostics(&mut out);
        assert_eq!(out[0], 1.0);
        c.reset();
        assert_eq!(c.update(&m)[0], 2.5);
        assert_eq!(c.diagnostic_names(), ["error"]);
    }
}
