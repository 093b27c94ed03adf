//! Test signals of time: steps, step sequences, ramps, sines and pulse trains, for the
//! reference r of paper A's model `ẋm = Am xm + Bm r` (fig. 3a: a 1 p.u. step; fig. 3b:
//! ±0.2 p.u. steps) and for load disturbances entering the plant through a direction vector
//! (paper A's `D F` with `D = e1`, a load torque on a truth model).
//!
//! Besides these shapes, a signal can be a sampled table (held or linearly interpolated,
//! [`Signal::table`]) or any closure of time ([`Signal::from_fn`]).
//!
//! Every constructor validates its parameters; evaluation allocates nothing.

use core::fmt;
use std::sync::Arc;

use nalgebra::SVector;

use crate::SimError;

/// A scalar signal `s(t)`.
///
/// Signals are cheap to clone (a table or a closure is shared behind an [`Arc`]) and can be
/// sent between threads (Monte Carlo campaigns). Two signals are equal when they have the
/// same shape and parameters; a closure signal equals only its own clones.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    shape: Shape,
}

/// How a [`Signal::table`] fills the time between its samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Interpolation {
    /// Zero-order hold: the value of the latest sample at or before t.
    ZeroOrderHold,
    /// The straight line between the two samples around t.
    Linear,
}

/// A closure of time, shared so that [`Signal`] stays `Clone`, `Send` and `Sync`.
#[derive(Clone)]
struct SignalFn(Arc<dyn Fn(f64) -> f64 + Send + Sync>);

impl fmt::Debug for SignalFn {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("SignalFn(..)")
    }
}

impl PartialEq for SignalFn {
    /// The same closure, not one that gives the same values: functions cannot be compared.
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// Validated samples `(t_i, v_i)`: at least one, finite, times strictly increasing.
#[derive(Debug, Clone, PartialEq)]
struct Table {
    times: Arc<[f64]>,
    values: Arc<[f64]>,
    interpolation: Interpolation,
}

#[derive(Debug, Clone, PartialEq)]
enum Shape {
    Constant(f64),
    /// One step, the common case, evaluated without a loop.
    Step {
        time: f64,
        before: f64,
        after: f64,
    },
    /// Two or more steps.
    Steps {
        initial: f64,
        steps: Vec<(f64, f64)>,
    },
    Ramp {
        start: f64,
        slope: f64,
    },
    Sine {
        amplitude: f64,
        angular_frequency: f64,
        phase: f64,
    },
    Pulses {
        start: f64,
        period: f64,
        width: f64,
        low: f64,
        high: f64,
    },
    Table(Table),
    Function(SignalFn),
}

fn finite(name: &'static str, value: f64) -> Result<f64, SimError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SimError::InvalidParameter {
            name,
            value,
            requirement: "finite",
        })
    }
}

impl Signal {
    /// The constant `level`.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite level.
    pub fn constant(level: f64) -> Result<Self, SimError> {
        Ok(Self {
            shape: Shape::Constant(finite("level", level)?),
        })
    }

    /// `before` for `t < time`, `after` from `time` on.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite argument.
    pub fn step(time: f64, before: f64, after: f64) -> Result<Self, SimError> {
        Self::step_sequence(before, &[(time, after)])
    }

    /// `initial` until the first listed time, then each listed `(time, level)` from its time
    /// on; times must be strictly increasing.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite value or times out of order.
    pub fn step_sequence(initial: f64, steps: &[(f64, f64)]) -> Result<Self, SimError> {
        finite("initial", initial)?;
        let mut previous = f64::NEG_INFINITY;
        for &(time, level) in steps {
            finite("step time", time)?;
            finite("step level", level)?;
            if time <= previous {
                return Err(SimError::InvalidParameter {
                    name: "step time",
                    value: time,
                    requirement: "strictly after the previous step time",
                });
            }
            previous = time;
        }
        let shape = match *steps {
            [] => Shape::Constant(initial),
            [(time, after)] => Shape::Step {
                time,
                before: initial,
                after,
            },
            _ => Shape::Steps {
                initial,
                steps: steps.to_vec(),
            },
        };
        Ok(Self { shape })
    }

    /// `slope · (t − start)` from `start` on, 0 before.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite argument.
    pub fn ramp(start: f64, slope: f64) -> Result<Self, SimError> {
        Ok(Self {
            shape: Shape::Ramp {
                start: finite("start", start)?,
                slope: finite("slope", slope)?,
            },
        })
    }

    /// `amplitude · sin(ω t + phase)`.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite argument.
    pub fn sine(amplitude: f64, angular_frequency: f64, phase: f64) -> Result<Self, SimError> {
        Ok(Self {
            shape: Shape::Sine {
                amplitude: finite("amplitude", amplitude)?,
                angular_frequency: finite("angular frequency", angular_frequency)?,
                phase: finite("phase", phase)?,
            },
        })
    }

    /// A pulse train: `high` for `width` seconds at the start of each `period` from `start`
    /// on, `low` otherwise (and before `start`); `0 < width < period`.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite argument, a non-positive period or a
    /// width outside `(0, period)`.
    pub fn pulse_train(
        start: f64,
        period: f64,
        width: f64,
        low: f64,
        high: f64,
    ) -> Result<Self, SimError> {
        finite("start", start)?;
        finite("low", low)?;
        finite("high", high)?;
        if !(period.is_finite() && period > 0.0) {
            return Err(SimError::InvalidParameter {
                name: "period",
                value: period,
                requirement: "finite and positive",
            });
        }
        if !(width > 0.0 && width < period) {
            return Err(SimError::InvalidParameter {
                name: "width",
                value: width,
                requirement: "strictly between 0 and the period",
            });
        }
        Ok(Self {
            shape: Shape::Pulses {
                start,
                period,
                width,
                low,
                high,
            },
        })
    }

    /// A sampled table: `values[i]` at `times[i]`, filled between samples as
    /// `interpolation` says, and held at the first value before the first time and at the
    /// last value after the last time. The times must be finite and strictly increasing,
    /// the values finite. Evaluation is a binary search (`O(log n)`), allocation-free.
    ///
    /// ```
    /// use vs_sim::signals::{Interpolation, Signal};
    /// let s = Signal::table(&[0.0, 1.0, 3.0], &[0.0, 2.0, -2.0], Interpolation::Linear)?;
    /// assert_eq!([s.value(-1.0), s.value(0.5), s.value(2.0), s.value(9.0)], [0.0, 1.0, 0.0, -2.0]);
    /// # Ok::<(), vs_sim::SimError>(())
    /// ```
    ///
    /// # Errors
    /// [`SimError::LengthMismatch`] when `times` and `values` differ in length;
    /// [`SimError::InvalidCount`] for an empty table; [`SimError::InvalidTableEntry`] for a
    /// non-finite time or value, or a time not after the previous one, with its index.
    pub fn table(
        times: &[f64],
        values: &[f64],
        interpolation: Interpolation,
    ) -> Result<Self, SimError> {
        if times.len() != values.len() {
            return Err(SimError::LengthMismatch {
                what: "table values (one per time)",
                expected: times.len(),
                found: values.len(),
            });
        }
        if times.is_empty() {
            return Err(SimError::InvalidCount {
                name: "table samples",
                value: 0,
                requirement: "at least 1",
            });
        }
        let mut previous = f64::NEG_INFINITY;
        for (index, (&time, &value)) in times.iter().zip(values).enumerate() {
            if !time.is_finite() {
                return Err(SimError::InvalidTableEntry {
                    column: "time",
                    index,
                    value: time,
                    requirement: "finite",
                });
            }
            if time <= previous {
                return Err(SimError::InvalidTableEntry {
                    column: "time",
                    index,
                    value: time,
                    requirement: "strictly after the previous time",
                });
            }
            if !value.is_finite() {
                return Err(SimError::InvalidTableEntry {
                    column: "value",
                    index,
                    value,
                    requirement: "finite",
                });
            }
            previous = time;
        }
        Ok(Self {
            shape: Shape::Table(Table {
                times: times.into(),
                values: values.into(),
                interpolation,
            }),
        })
    }

    /// The signal `f(t)` for any closure of time (a chirp, a recorded profile with its own
    /// interpolation). The closure is called once per grid step and must not allocate; it
    /// should return finite values (a non-finite reference or disturbance shows up as a
    /// non-finite state of the block it drives).
    ///
    /// ```
    /// use vs_sim::signals::Signal;
    /// let chirp = Signal::from_fn(|t| (t * t).sin());
    /// assert_eq!(chirp.value(2.0), 4f64.sin());
    /// ```
    pub fn from_fn(f: impl Fn(f64) -> f64 + Send + Sync + 'static) -> Self {
        Self {
            shape: Shape::Function(SignalFn(Arc::new(f))),
        }
    }

    /// Whether the signal is zero at every time: a zero constant, steps between zero
    /// levels, a ramp of zero slope, a sine of zero amplitude, pulses between zero levels, a
    /// table of zero values. A closure is never known to be zero.
    pub fn is_identically_zero(&self) -> bool {
        match &self.shape {
            Shape::Constant(level) => *level == 0.0,
            Shape::Step { before, after, .. } => *before == 0.0 && *after == 0.0,
            Shape::Steps { initial, steps } => {
                *initial == 0.0 && steps.iter().all(|&(_, level)| level == 0.0)
            }
            Shape::Ramp { slope, .. } => *slope == 0.0,
            Shape::Sine { amplitude, .. } => *amplitude == 0.0,
            Shape::Pulses { low, high, .. } => *low == 0.0 && *high == 0.0,
            Shape::Table(table) => table.values.iter().all(|&value| value == 0.0),
            Shape::Function(_) => false,
        }
    }

    /// The value at time `t`.
    // Inlined with the two shapes a loop meets every step (a constant, one step) and
    // nothing else; the other shapes are out of line in `other_value`, where their code does
    // not weigh on the loop's (9 instructions per paper-A step, callgrind).
    #[inline(always)]
    pub fn value(&self, t: f64) -> f64 {
        match &self.shape {
            Shape::Constant(level) => *level,
            Shape::Step {
                time,
                before,
                after,
            } => {
                if t >= *time {
                    *after
                } else {
                    *before
                }
            }
            _ => self.other_value(t),
        }
    }

    /// [`Signal::value`] of the shapes other than a constant and one step.
    #[inline(never)]
    fn other_value(&self, t: f64) -> f64 {
        match &self.shape {
            Shape::Constant(_) | Shape::Step { .. } => self.value(t),
            Shape::Steps { initial, steps } => {
                let mut level = *initial;
                for &(time, next) in steps {
                    if t >= time {
                        level = next;
                    } else {
                        break;
                    }
                }
                level
            }
            Shape::Ramp { start, slope } => {
                if t >= *start {
                    slope * (t - start)
                } else {
                    0.0
                }
            }
            Shape::Sine {
                amplitude,
                angular_frequency,
                phase,
            } => amplitude * (angular_frequency * t + phase).sin(),
            Shape::Pulses {
                start,
                period,
                width,
                low,
                high,
            } => pulse_value(t, *start, *period, *width, *low, *high),
            Shape::Table(table) => table_value(table, t),
            Shape::Function(f) => call_value(f, t),
        }
    }
}

/// The table's value at t, out of line for the reason given at [`pulse_value`].
#[inline(never)]
fn table_value(table: &Table, t: f64) -> f64 {
    let times: &[f64] = table.times.as_ref();
    let values: &[f64] = table.values.as_ref();
    // The number of samples at or before t: sample `after − 1` is the latest of them.
    let after = times.partition_point(|&time| time <= t);
    let Some(before) = after.checked_sub(1) else {
        // Before the first sample: its value (the table has at least one).
        return values.first().copied().unwrap_or(0.0);
    };
    let (Some(&t0), Some(&v0)) = (times.get(before), values.get(before)) else {
        return 0.0;
    };
    match (table.interpolation, times.get(after), values.get(after)) {
        (Interpolation::Linear, Some(&t1), Some(&v1)) => v0 + (v1 - v0) * ((t - t0) / (t1 - t0)),
        // Held, or after the last sample.
        _ => v0,
    }
}

/// A closure signal's value, out of line like [`pulse_value`].
#[inline(never)]
fn call_value(f: &SignalFn, t: f64) -> f64 {
    (f.0)(t)
}

/// The pulse train's value, out of line: its floating-point remainder must not be inlined
/// into [`Signal::value`], where the optimiser would evaluate it speculatively (a libm
/// `fmod`, about a hundred instructions) for every shape at every step of a loop.
#[inline(never)]
fn pulse_value(t: f64, start: f64, period: f64, width: f64, low: f64, high: f64) -> f64 {
    if t < start {
        low
    } else if (t - start).rem_euclid(period) < width {
        high
    } else {
        low
    }
}

/// A disturbance `d(t) = direction · s(t)` added to a block's state derivative (paper A's
/// `D F` with `D = e1`; a load torque on the load-inertia row of a truth model).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadDisturbance<const N: usize> {
    direction: SVector<f64, N>,
    signal: Signal,
}

impl<const N: usize> LoadDisturbance<N> {
    /// The disturbance `direction · signal(t)`.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite direction entry.
    pub fn new(direction: SVector<f64, N>, signal: Signal) -> Result<Self, SimError> {
        for &v in direction.iter() {
            finite("disturbance direction", v)?;
        }
        Ok(Self { direction, signal })
    }

    /// The derivative term at time `t`.
    #[inline]
    pub fn value(&self, t: f64) -> SVector<f64, N> {
        self.direction * self.signal.value(t)
    }

    /// The scalar level `s(t)`: [`LoadDisturbance::value`] is `direction · s(t)`.
    #[inline]
    pub fn level(&self, t: f64) -> f64 {
        self.signal.value(t)
    }

    /// The direction vector.
    pub fn direction(&self) -> &SVector<f64, N> {
        &self.direction
    }

    /// Whether the disturbance is zero at every time: its signal
    /// [`Signal::is_identically_zero`]. (A zero direction is not enough: a ramp can overflow
    /// to infinity, and `0 · ∞` is NaN.)
    pub fn is_identically_zero(&self) -> bool {
        self.signal.is_identically_zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_at_chosen_times() {
        let s = Signal::step_sequence(0.0, &[(1.0, 0.2), (2.0, -0.2)]).unwrap();
        assert_eq!([s.value(0.5), s.value(1.0), s.value(3.0)], [0.0, 0.2, -0.2]);
        let r = Signal::ramp(1.0, 2.0).unwrap();
        assert_eq!([r.value(0.0), r.value(2.5)], [0.0, 3.0]);
        let w = Signal::sine(2.0, std::f64::consts::PI, 0.0).unwrap();
        assert!((w.value(0.5) - 2.0).abs() < 1e-15);
        let p = Signal::pulse_train(1.0, 2.0, 0.5, -1.0, 1.0).unwrap();
        assert_eq!(
            [p.value(0.9), p.value(1.2), p.value(1.6), p.value(3.1)],
            [-1.0, 1.0, -1.0, 1.0]
        );
        let d = LoadDisturbance::new(
            SVector::<f64, 2>::new(1.0, 0.0),
            Signal::step(0.5, 0.0, 3.0).unwrap(),
        )
        .unwrap();
        assert_eq!(d.value(1.0), SVector::<f64, 2>::new(3.0, 0.0));
        assert_eq!(Signal::constant(4.0).unwrap().value(-7.0), 4.0);
    }

    #[test]
    fn one_step_and_zero_signals() {
        // A single step is its own shape; it must agree with the definition either side.
        let s = Signal::step(1.0, -2.0, 3.0).unwrap();
        assert_eq!(
            [s.value(0.999), s.value(1.0), s.value(5.0)],
            [-2.0, 3.0, 3.0]
        );
        assert_eq!(s, Signal::step_sequence(-2.0, &[(1.0, 3.0)]).unwrap());
        assert_eq!(Signal::step_sequence(4.0, &[]).unwrap().value(1.0), 4.0);
        assert!(Signal::constant(0.0).unwrap().is_identically_zero());
        assert!(Signal::step(1.0, 0.0, 0.0).unwrap().is_identically_zero());
        assert!(Signal::sine(0.0, 3.0, 1.0).unwrap().is_identically_zero());
        assert!(Signal::ramp(2.0, 0.0).unwrap().is_identically_zero());
        assert!(
            !Signal::step(1.0, 0.0, 1e-300)
                .unwrap()
                .is_identically_zero()
        );
        assert!(
            !Signal::step_sequence(0.0, &[(1.0, 0.0), (2.0, 1.0)])
                .unwrap()
                .is_identically_zero()
        );
        assert!(
            !Signal::pulse_train(0.0, 1.0, 0.5, 0.0, 1.0)
                .unwrap()
                .is_identically_zero()
        );
    }

    #[test]
    fn tables_hold_or_interpolate_and_closures_are_called() {
        let times = [0.0, 1.0, 2.0];
        let values = [1.0, 3.0, 0.0];
        let held = Signal::table(&times, &values, Interpolation::ZeroOrderHold).unwrap();
        assert_eq!(
            [-1.0, 0.0, 0.5, 1.0, 1.999, 2.0, 7.0].map(|t| held.value(t)),
            [1.0, 1.0, 1.0, 3.0, 3.0, 0.0, 0.0]
        );
        let line = Signal::table(&times, &values, Interpolation::Linear).unwrap();
        assert_eq!(
            [-1.0, 0.0, 0.5, 1.0, 1.5, 2.0, 7.0].map(|t| line.value(t)),
            [1.0, 1.0, 2.0, 3.0, 1.5, 0.0, 0.0]
        );
        let single = Signal::table(&[4.0], &[2.5], Interpolation::Linear).unwrap();
        assert_eq!([single.value(0.0), single.value(9.0)], [2.5, 2.5]);
        assert!(
            Signal::table(&[0.0, 1.0], &[0.0, 0.0], Interpolation::Linear)
                .unwrap()
                .is_identically_zero()
        );
        assert!(!line.is_identically_zero());
        let f = Signal::from_fn(|t| 2.0 * t);
        assert_eq!(f.value(1.5), 3.0);
        assert_eq!(f.clone(), f);
        assert_ne!(Signal::from_fn(|t| 2.0 * t), f);
        assert!(!Signal::from_fn(|_| 0.0).is_identically_zero());
        assert_eq!(format!("{f:?}"), "Signal { shape: Function(SignalFn(..)) }");
    }

    #[test]
    fn rejects_bad_tables() {
        assert!(matches!(
            Signal::table(&[0.0, 1.0], &[1.0], Interpolation::Linear),
            Err(SimError::LengthMismatch {
                expected: 2,
                found: 1,
                ..
            })
        ));
        assert!(matches!(
            Signal::table(&[], &[], Interpolation::Linear),
            Err(SimError::InvalidCount {
                name: "table samples",
                ..
            })
        ));
        assert!(matches!(
            Signal::table(&[0.0, 1.0, 1.0], &[0.0; 3], Interpolation::ZeroOrderHold),
            Err(SimError::InvalidTableEntry {
                column: "time",
                index: 2,
                ..
            })
        ));
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(matches!(
            Signal::step_sequence(0.0, &[(1.0, 0.2), (1.0, 0.3)]),
            Err(SimError::InvalidParameter {
                name: "step time",
                ..
            })
        ));
        assert!(matches!(
            Signal::pulse_train(0.0, 1.0, 1.0, 0.0, 1.0),
            Err(SimError::InvalidParameter { name: "width", .. })
        ));
        assert!(matches!(
            Signal::pulse_train(0.0, -1.0, 0.5, 0.0, 1.0),
            Err(SimError::InvalidParameter { name: "period", .. })
        ));
        assert!(matches!(
            Signal::sine(f64::NAN, 1.0, 0.0),
            Err(SimError::InvalidParameter {
                name: "amplitude",
                ..
            })
        ));
        assert!(matches!(
            LoadDisturbance::new(
                SVector::<f64, 1>::new(f64::INFINITY),
                Signal::constant(1.0).unwrap()
            ),
            Err(SimError::InvalidParameter {
                name: "disturbance direction",
                ..
            })
        ));
    }
}
