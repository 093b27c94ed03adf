//! The sampled closed loop: reference signals → reference model, controller at its own
//! period, actuator elements, plant (with load disturbances), sensor elements, back to the
//! controller.
//!
//! One loop shape serves both papers:
//!
//! - Paper A (model following): reference `r` drives `ẋm = Am xm + Bm r`; the plant
//!   `ẋp = Ap xp + Bp u + D F` (or a nonlinear truth model) has `D F` as a
//!   [`LoadDisturbance`]; actuator and sensor are [`Passthrough`](crate::elements::Passthrough)
//!   and the plant output is its state, so the controller sees `(r, xm, xp)` and forms
//!   `S = C (xm − xp)`.
//! - Paper B (output zeroing): no reference model ([`NoBlock`](crate::propagator::NoBlock),
//!   `NM = R = 0`); the actuator bank applies `u = f_u(v)` and the sensor bank
//!   `y_m = f_y(C x)`, both stepped at the integration rate; the controller sees `y_m` only.
//!
//! Order of operations at a grid instant `t_k = k h`: the plant output `y(t_k)` (with the
//! input of the previous step) goes through the sensor bank; if `t_k` is a sample instant
//! (`k` a multiple of `T_c / h`) the controller updates and its output v is held; the
//! actuator bank maps the held v to u; the row is recorded (every `decimation` steps); then
//! plant and model advance to `t_{k+1}` with u, r(t_k) and the disturbance d(t_k) held.
//! The loop allocates nothing: states are `SVector`s, the trace is pre-allocated.

use nalgebra::SVector;
use vs_control::{Controller, LoopMeasurement};

use crate::SimError;
use crate::elements::ElementBank;
use crate::propagator::Propagator;
use crate::signals::{LoadDisturbance, Signal};
use crate::trace::Trace;

/// Relative tolerance on `T_c / h` being an integer: `|T_c/h − round(T_c/h)| ≤ 1e-9 ·
/// round(T_c/h)`, far above the rounding of a decimal period (≈ 1e-16 relative) and far below
/// any intended mismatch.
pub const PERIOD_TOLERANCE: f64 = 1e-9;

/// Settings of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunConfig {
    /// The final time T; the run covers the grid `0, h, …, ⌈T/h⌉ h` (the last point is the
    /// first grid time at or after T, within [`PERIOD_TOLERANCE`] steps).
    pub horizon: f64,
    /// Record every `decimation`-th grid point (1 records all).
    pub decimation: usize,
}

/// The parts of a closed loop. `NP` plant states, `NM` model states, `R` reference
/// channels; the plant's input and output dimensions are fixed by the plant's
/// [`Propagator`] and the controller.
#[derive(Debug, Clone)]
pub struct ClosedLoop<
    Plant,
    Model,
    Actuator,
    Sensor,
    Ctrl,
    const NP: usize,
    const NM: usize,
    const R: usize,
> {
    /// The plant (an exactly discretised LTI block or an integrated nonlinear one).
    pub plant: Plant,
    /// The plant's initial state `x_p(0)`.
    pub plant_initial: SVector<f64, NP>,
    /// The reference model, whose output must be its state (`C = I`).
    pub model: Model,
    /// The model's initial state `x_m(0)`.
    pub model_initial: SVector<f64, NM>,
    /// The reference signals r(t).
    pub reference: [Signal; R],
    /// Disturbances added to the plant's state derivative.
    pub disturbances: Vec<LoadDisturbance<NP>>,
    /// The actuator bank `u = f_u(v)`.
    pub actuator: Actuator,
    /// The sensor bank `y_m = f_y(y)`.
    pub sensor: Sensor,
    /// The sampled controller.
    pub controller: Ctrl,
}

impl<Plant, Model, Actuator, Sensor, Ctrl, const NP: usize, const NM: usize, const R: usize>
    ClosedLoop<Plant, Model, Actuator, Sensor, Ctrl, NP, NM, R>
{
    /// Runs the loop from the initial states over `config.horizon`, after resetting the
    /// controller, the actuator and the sensor, and returns the trace.
    ///
    /// Columns, with 1-based channel numbers: `t`, `r1…`, `xm1…`, `xp1…`, `ym1…` (measured
    /// outputs), `v1…` (controller outputs), `u1…` (actuator outputs), then the controller's
    /// diagnostics under their own names.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a bad horizon, decimation or controller period;
    /// [`SimError::StepMismatch`] when plant and model steps differ;
    /// [`SimError::PeriodNotMultiple`] when `T_c / h` is not an integer;
    /// [`SimError::NonFiniteState`] when a plant or model state, a controller output or an
    /// actuator output turns non-finite.
    pub fn run<const M: usize, const P: usize>(
        &mut self,
        config: &RunConfig,
    ) -> Result<Trace, SimError>
    where
        Plant: Propagator<NP, M, P>,
        Model: Propagator<NM, R, NM>,
        Actuator: ElementBank<M>,
        Sensor: ElementBank<P>,
        Ctrl: Controller<Measurement = LoopMeasurement<NM, P, R>, Output = SVector<f64, M>>,
    {
        let h = self.plant.step_size();
        let model_step = self.model.step_size();
        if (model_step - h).abs() > PERIOD_TOLERANCE * h {
            return Err(SimError::StepMismatch {
                block: self.model.name(),
                step: model_step,
                expected: h,
            });
        }
        let n_steps = grid_steps(config.horizon, h)?;
        if config.decimation == 0 {
            return Err(SimError::InvalidParameter {
                name: "decimation",
                value: 0.0,
                requirement: "at least 1",
            });
        }
        let ratio = sample_ratio(self.controller.sample_period(), h)?;

        let diagnostic_names = self.controller.diagnostic_names();
        let mut names = vec!["t".to_owned()];
        let mut add = |prefix: &str, count: usize| {
            names.extend((1..=count).map(|i| format!("{prefix}{i}")));
        };
        add("r", R);
        add("xm", NM);
        add("xp", NP);
        add("ym", P);
        add("v", M);
        add("u", M);
        names.extend(diagnostic_names.iter().map(|n| (*n).to_owned()));
        let mut trace = Trace::with_capacity(names, n_steps / config.decimation + 1);
        let mut row = vec![0.0; trace.names().len()];
        let mut diagnostics = vec![0.0; diagnostic_names.len()];

        self.controller.reset();
        self.actuator.reset();
        self.sensor.reset();
        let mut xp = self.plant_initial;
        let mut xm = self.model_initial;
        let mut v = SVector::<f64, M>::zeros();
        let mut u = SVector::<f64, M>::zeros();
        let no_disturbance = SVector::<f64, NM>::zeros();

        for k in 0..=n_steps {
            let t = k as f64 * h;
            let r = SVector::<f64, R>::from_fn(|i, _| self.reference[i].value(t));
            let y = self.plant.output(t, &xp, &u);
            let ym = self.sensor.step(&y);
            if k % ratio == 0 {
                let measurement = LoopMeasurement {
                    time: t,
                    reference: r,
                    model_state: xm,
                    measured_output: ym,
                };
                v = self.controller.update(&measurement);
                check_finite(t, "controller", v.as_slice())?;
                self.controller.diagnostics(&mut diagnostics);
            }
            u = self.actuator.step(&v);
            check_finite(t, "actuator", u.as_slice())?;
            if k % config.decimation == 0 {
                let mut j = 0;
                let parts: [&[f64]; 8] = [
                    &[t],
                    r.as_slice(),
                    xm.as_slice(),
                    xp.as_slice(),
                    ym.as_slice(),
                    v.as_slice(),
                    u.as_slice(),
                    &diagnostics,
                ];
                for part in parts {
                    row[j..j + part.len()].copy_from_slice(part);
                    j += part.len();
                }
                trace.push_row(&row)?;
            }
            if k == n_steps {
                break;
            }
            let mut d = SVector::<f64, NP>::zeros();
            for disturbance in &self.disturbances {
                d += disturbance.value(t);
            }
            self.plant.advance(t, &mut xp, &u, &d);
            self.model.advance(t, &mut xm, &r, &no_disturbance);
            let t_next = (k + 1) as f64 * h;
            check_finite(t_next, self.plant.name(), xp.as_slice())?;
            check_finite(t_next, self.model.name(), xm.as_slice())?;
        }
        Ok(trace)
    }
}

/// The number of steps covering `[0, horizon]`.
fn grid_steps(horizon: f64, h: f64) -> Result<usize, SimError> {
    if !(horizon.is_finite() && horizon > 0.0) {
        return Err(SimError::InvalidParameter {
            name: "horizon",
            value: horizon,
            requirement: "finite and positive",
        });
    }
    let steps = (horizon / h - PERIOD_TOLERANCE).ceil();
    if steps > u32::MAX as f64 {
        return Err(SimError::InvalidParameter {
            name: "horizon",
            value: horizon,
            requirement: "at most 2³² − 1 steps",
        });
    }
    Ok(steps.max(1.0) as usize)
}

/// The controller's period in steps, `T_c / h`, checked to be a positive integer.
fn sample_ratio(period: f64, h: f64) -> Result<usize, SimError> {
    if !(period.is_finite() && period > 0.0) {
        return Err(SimError::InvalidParameter {
            name: "controller period",
            value: period,
            requirement: "finite and positive",
        });
    }
    let ratio = period / h;
    let rounded = ratio.round();
    if rounded < 1.0 || (ratio - rounded).abs() > PERIOD_TOLERANCE * rounded {
        return Err(SimError::PeriodNotMultiple {
            period,
            step: h,
            ratio,
        });
    }
    Ok(rounded as usize)
}

/// Reports the first non-finite entry.
#[inline]
fn check_finite(time: f64, block: &'static str, values: &[f64]) -> Result<(), SimError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(SimError::NonFiniteState {
            time,
            block,
            index,
            value: values[index],
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn period_ratio_accepts_decimal_multiples_and_refuses_others() {
        // 0.003 / 0.001 is 2.9999999999999996 in floating point: accepted as 3.
        assert_eq!(sample_ratio(0.003, 0.001).unwrap(), 3);
        assert!(matches!(
            sample_ratio(0.0025, 0.001),
            Err(SimError::PeriodNotMultiple { .. })
        ));
        assert!(matches!(
            sample_ratio(0.0004, 0.001),
            Err(SimError::PeriodNotMultiple { .. })
        ));
        assert!(matches!(
            sample_ratio(-1.0, 0.001),
            Err(SimError::InvalidParameter {
                name: "controller period",
                ..
            })
        ));
        assert_eq!(grid_steps(1.0, 0.1).unwrap(), 10);
        assert_eq!(grid_steps(1.05, 0.1).unwrap(), 11);
        assert!(matches!(
            grid_steps(f64::NAN, 0.1),
            Err(SimError::InvalidParameter {
                name: "horizon",
                ..
            })
        ));
        assert!(matches!(
            grid_steps(1e30, 0.1),
            Err(SimError::InvalidParameter {
                name: "horizon",
                ..
            })
        ));
    }
}
