//! The per-channel hysteresis data the run-time laws carry: the nominal sensor inverse with
//! its guaranteed error bound (Assumption 2.3 ii)), and the actuator's nominal element and
//! guaranteed envelopes (Assumption 2.3 i)), the latter from
//! [`vs_plant::nonlinear::hysteresis::envelope`].

use vs_plant::PlantError;
use vs_plant::block::ScalarElement;
use vs_plant::nonlinear::{Hysteresis, HysteresisEnvelope, Parameter, ParameterBox, SensorInverse};

use crate::ControlError;

/// A refusal of vs-plant about the hysteresis of one channel, with the element and channel
/// attached.
fn in_channel(role: &'static str, channel: usize, source: PlantError) -> ControlError {
    ControlError::HysteresisChannel {
        role,
        channel,
        source: Box::new(source),
    }
}

/// A sensor channel: `ŷ = f̂_y⁻¹(y_m)` (mid-curve of the nominal loop) and a bound
/// `|y − ŷ| ≤ δ̄_y(y_m)` valid for every parameter set of the box and every state of the loop;
/// or an ideal sensor, `y_m = y`, with `ŷ = y_m` and `δ̄_y = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorChannel {
    kind: SensorKind,
}

// The hysteresis variant is the common one and the channel stays `Copy`: no box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
enum SensorKind {
    Uncertain {
        inverse: SensorInverse,
        envelope: HysteresisEnvelope,
    },
    Ideal,
}

/// What a design knows of one sensor channel.
// The uncertain variant is the common one and models stay `Copy`: no box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SensorModel {
    /// Uncertain hysteresis in the parameter box ([`SensorChannel::new`]).
    Uncertain(ParameterBox),
    /// An ideal sensor, `y_m = y` ([`SensorChannel::ideal`]): `δ_y ≡ 0`.
    Ideal,
}

impl SensorChannel {
    /// Builds the channel from the sensor's parameter box.
    ///
    /// # Errors
    /// [`ControlError::UnsupportedHysteresis`] when a slope of the box (m_t or m_b at its
    /// lowest) is zero: the measured output would then stop moving while y moves, and the
    /// reaching argument `y_m ẏ_m = y_m f_y' ẏ` needs `f_y' > 0`;
    /// [`ControlError::HysteresisChannel`] (role `"sensor"`, with the channel and the
    /// [`PlantError::NotStrictlyIncreasing`] of vs-plant) when the nominal mid-curve is not
    /// strictly increasing.
    pub fn new(parameters: ParameterBox, channel: usize) -> Result<Self, ControlError> {
        for p in [Parameter::MT, Parameter::MB] {
            let k = parameters.nominal().coefficients();
            let lowest = k.map_or(0.0, |k| k.get(p)) - parameters.radius(p);
            if lowest <= 0.0 {
                return Err(ControlError::UnsupportedHysteresis {
                    role: "sensor",
                    channel,
                    reason: "m_t and m_b must stay positive over the box (strictly increasing sensor)",
                });
            }
        }
        Ok(Self {
            kind: SensorKind::Uncertain {
                inverse: SensorInverse::new(parameters.nominal())
                    .map_err(|source| in_channel("sensor", channel, source))?,
                envelope: parameters.envelope(),
            },
        })
    }

    /// An ideal sensor channel, `y_m = y`.
    pub fn ideal() -> Self {
        Self {
            kind: SensorKind::Ideal,
        }
    }

    /// The channel of a [`SensorModel`].
    ///
    /// # Errors
    /// As [`SensorChannel::new`] for an uncertain model.
    pub fn from_model(model: SensorModel, channel: usize) -> Result<Self, ControlError> {
        match model {
            SensorModel::Uncertain(parameters) => Self::new(parameters, channel),
            SensorModel::Ideal => Ok(Self::ideal()),
        }
    }

    /// Whether the channel is an ideal sensor.
    pub fn is_ideal(&self) -> bool {
        self.kind == SensorKind::Ideal
    }

    /// `(ŷ, δ̄_y(y_m))`. The bound is the larger distance from ŷ to the ends of the slice of
    /// outputs consistent with `y_m` over the box (zero for an ideal sensor); if the slice
    /// has no finite ends (a non-finite reading) the bound is infinite.
    #[inline]
    pub fn estimate(&self, y_m: f64) -> (f64, f64) {
        match &self.kind {
            SensorKind::Ideal => (y_m, if y_m.is_finite() { 0.0 } else { f64::INFINITY }),
            SensorKind::Uncertain { inverse, envelope } => {
                let estimate = inverse.estimate(y_m).estimate;
                let bound = match envelope.inputs_consistent_with(y_m) {
                    Some((lo, hi)) => (estimate - lo).max(hi - estimate).max(0.0),
                    None => f64::INFINITY,
                };
                (estimate, bound)
            }
        }
    }

    /// `sup δ̄_y(y_m)` over `samples` readings in `[−range, range]` (with 0).
    pub fn largest_bound(&self, range: f64, samples: usize) -> f64 {
        let n = samples.max(2);
        (0..n)
            .map(|k| -range + 2.0 * range * k as f64 / (n - 1) as f64)
            .chain([0.0])
            .map(|y| self.estimate(y).1)
            .fold(0.0, f64::max)
    }

    /// The guaranteed envelopes of the sensor loop (`None` for an ideal sensor).
    pub fn envelope(&self) -> Option<&HysteresisEnvelope> {
        match &self.kind {
            SensorKind::Uncertain { envelope, .. } => Some(envelope),
            SensorKind::Ideal => None,
        }
    }
}

/// The nominal actuator characteristic `f̂_u` the observer is driven with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NominalActuator {
    /// A copy of the nominal hysteresis element, with its own memory, driven by the same
    /// commands as the true one: `|u − û|` is bounded by the full width `U(v) − L(v)` of the
    /// guaranteed envelope. The default.
    #[default]
    Element,
    /// The memoryless mid-curve of the guaranteed envelope, `û = (L(v) + U(v))/2`: since the
    /// true output lies in `[L(v), U(v)]`, `|u − û| ≤ (U(v) − L(v))/2`, half the width.
    EnvelopeMidCurve,
}

// The element variant is the common one and the channel stays `Copy`: no box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
enum Nominal {
    Element(Hysteresis),
    MidCurve,
}

/// An actuator channel: the nominal characteristic `f̂_u` (a copy of the nominal element or
/// the envelope's mid-curve, [`NominalActuator`]) and the guaranteed envelopes of the
/// uncertain loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorChannel {
    nominal: Nominal,
    envelope: HysteresisEnvelope,
}

impl ActuatorChannel {
    /// Builds the channel with a copy of the nominal element started at input `v0` and
    /// output `u0`.
    ///
    /// # Errors
    /// [`ControlError::HysteresisChannel`] (role `"actuator"`, with the channel and the
    /// refusal of [`Hysteresis::new`]) when `u0` is outside the nominal loop at `v0` or
    /// either is not finite.
    pub fn new(
        parameters: ParameterBox,
        channel: usize,
        initial_input: f64,
        initial_output: f64,
    ) -> Result<Self, ControlError> {
        Ok(Self {
            nominal: Nominal::Element(
                Hysteresis::new(*parameters.nominal(), initial_input, initial_output)
                    .map_err(|source| in_channel("actuator", channel, source))?,
            ),
            envelope: parameters.envelope(),
        })
    }

    /// Builds the channel with the memoryless mid-curve of the envelope as `f̂_u`.
    pub fn memoryless(parameters: ParameterBox) -> Self {
        Self {
            nominal: Nominal::MidCurve,
            envelope: parameters.envelope(),
        }
    }

    /// Which nominal characteristic the channel uses.
    pub fn nominal_kind(&self) -> NominalActuator {
        match self.nominal {
            Nominal::Element(_) => NominalActuator::Element,
            Nominal::MidCurve => NominalActuator::EnvelopeMidCurve,
        }
    }

    /// The envelope's mid-curve `(L(v) + U(v))/2` and half-width `(U(v) − L(v))/2` at `v`.
    #[inline]
    pub fn mid_and_half_width(&self, v: f64) -> (f64, f64) {
        let (lo, hi) = (self.envelope.lower(v), self.envelope.upper(v));
        (0.5 * (lo + hi), 0.5 * (hi - lo))
    }

    /// The bound on `|u − f̂_u(v)|` at the command v: the envelope's width `U(v) − L(v)` with
    /// a nominal element (both outputs lie in the slice), half of it with the mid-curve.
    #[inline]
    pub fn error_bound(&self, v: f64) -> f64 {
        let (_, half) = self.mid_and_half_width(v);
        match self.nominal {
            Nominal::Element(_) => 2.0 * half,
            Nominal::MidCurve => half,
        }
    }

    /// Steps the nominal characteristic with the command and returns `û = f̂_u(v)`.
    #[inline]
    pub fn nominal_step(&mut self, v: f64) -> f64 {
        match &mut self.nominal {
            Nominal::Element(h) => h.step(v),
            Nominal::MidCurve => self.mid_and_half_width(v).0,
        }
    }

    /// Returns the nominal element to its initial state (nothing to do for the mid-curve).
    pub fn reset(&mut self) {
        if let Nominal::Element(h) = &mut self.nominal {
            h.reset();
        }
    }

    /// The guaranteed envelopes.
    pub fn envelope(&self) -> &HysteresisEnvelope {
        &self.envelope
    }

    /// The input at which the envelope's mid-curve equals `target` (the mid-curve is
    /// nondecreasing and unbounded both ways): bracketed by doubling, then bisected to
    /// rounding. `None` for a non-finite target.
    pub fn mid_curve_inverse(&self, target: f64) -> Option<f64> {
        if !target.is_finite() {
            return None;
        }
        let mid = |v: f64| self.mid_and_half_width(v).0;
        let (mut lo, mut hi) = (-1.0_f64, 1.0_f64);
        for _ in 0..80 {
            if mid(lo) <= target {
                break;
            }
            lo *= 2.0;
        }
        for _ in 0..80 {
            if mid(hi) >= target {
                break;
            }
            hi *= 2.0;
        }
        if !(mid(lo) <= target && mid(hi) >= target) {
            return None;
        }
        for _ in 0..100 {
            let c = 0.5 * (lo + hi);
            if c <= lo || c >= hi {
                break;
            }
            if mid(c) < target {
                lo = c;
            } else {
                hi = c;
            }
        }
        Some(0.5 * (lo + hi))
    }
}
