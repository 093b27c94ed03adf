//! The design of paper B's controllers: from the plant in output coordinates, an observer
//! gain and the parameter boxes of the sensor (and actuator) hysteresis to the run-time
//! controllers of Theorem 4.1, Theorem 5.1 and Theorem 5.2, with the worst-case figures the
//! laws rest on (`sup δ̄_y`, `δ̄_u`, ε0, `M_y`, `M_u`).

use faer::Mat;
use nalgebra::{SMatrix, SVector};
use vs_design::dense::{inverse, to_static};
use vs_design::expm::zoh_discretise;
use vs_plant::nonlinear::ParameterBox;

use super::channels::{ActuatorChannel, NominalActuator, SensorChannel, SensorModel};
use super::coordinates::OutputCoordinates;
use super::history::{HistoryBound, HistoryBounds};
use super::mimo::MimoHysteresisLaw;
use super::observer::{ObserverInfluence, ReducedOrderObserver};
use super::plant_check::MIN_RCOND_CB;
use super::runtime::{ObserverMatrices, OutputZeroingController};
use super::sensor_only::{LawGains, SensorOnlyLaw};
use super::siso::SisoHysteresisLaw;
use crate::ControlError;
use crate::sliding_mode::SwitchingFunction;

/// How a law treats the known part φ0 of ẏ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KnownPart {
    /// φ0 is dominated by the switching gain, `B2 u = −Γ (|φ0| + Ξ + η) ∘ σ(y_m)`: the
    /// command switches on the known part as well as on the bound. The default.
    #[default]
    Dominated,
    /// φ0 is cancelled and only the bound is switched,
    /// `B2 u = −(φ0 + Γ (Ξ + η) ∘ σ(y_m))`.
    Cancelled,
}

/// How the bounds of the forced responses `A21 φ_y`, `A21 φ_u` are computed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum BoundMemory {
    /// Constants: the peak gains times the largest δ̄_y over the output range and δ̄_u over
    /// the command range, `G_y sup δ̄_y + G_u sup δ̄_u`. The default.
    #[default]
    Constant,
    /// The paper's functions of the past, `M_y(t) = ∫ |A21 e^{A(L)(t−τ)} B_y| δ̄_y(y_m(τ)) dτ`
    /// and `M_u` likewise over `δ̄_u(v(τ))`, computed online as a convolution truncated to
    /// `horizon` seconds (a ring buffer sized at design time) with a sound exponential tail.
    Convolution {
        /// The length of the exact part of the convolution (s).
        horizon: f64,
    },
}

/// The (sensor, actuator) unit gains of the history-dependent bounds, per output and
/// channel ([`OutputZeroingDesign::history_unit_gains`]).
pub type UnitGains<const M: usize> = (SMatrix<f64, M, M>, SMatrix<f64, M, M>);

/// Most samples the history ring may hold.
pub const MAX_HISTORY_SAMPLES: usize = 1_000_000;

/// Options of the output-zeroing design, with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputZeroingOptions {
    /// `sign` or the boundary layer `sat(y_m/φ)`. Default `sign`.
    pub switching: SwitchingFunction,
    /// γ ≥ 1 of Γ = γ I, every channel's gain unless
    /// [`OutputZeroingDesign::with_channel_gains`] sets them one by one. Default 1.
    pub gamma: f64,
    /// Reaching margin η ≥ 0: `sgn(y_m,i) ẏ_i ≤ −γ_i η` outside the layer. With η = 0 the
    /// reaching rests on the slack `Ξ_i − |ψ_i|` alone and the reaching time has no bound of
    /// its own. Default 0.01.
    pub eta: f64,
    /// Whether the known part of ẏ is cancelled or dominated. Default
    /// [`KnownPart::Dominated`].
    pub known_part: KnownPart,
    /// The nominal actuator characteristic that drives the observer; with the memoryless
    /// mid-curve the actuator bound δ̄_u is half the envelope's width, and the MIMO law takes
    /// its Proposition 5.1 box per sample (half the pointwise width at the command) instead
    /// of the largest width over the command range. Default [`NominalActuator::Element`].
    pub nominal_actuator: NominalActuator,
    /// Constant or history-dependent bounds of the forced responses. Default
    /// [`BoundMemory::Constant`].
    pub bound_memory: BoundMemory,
    /// Range `|y_m| ≤ Y` of the measured outputs over which `sup δ̄_y` is taken (the bound
    /// of the forced response `A21 φ_y`). Default 1.
    pub output_range: f64,
    /// Range `|v| ≤ V` of the commands over which the actuator width `δ̄_u` is taken.
    /// Default 2.
    pub command_range: f64,
    /// Bound `‖x1(0)‖₂ ≤ r0` of Assumption 2.2 (with the estimate started at x̂1(0) = 0).
    /// Default 1.
    pub initial_state_bound: f64,
    /// Grid points for the suprema over the ranges. Default 401.
    pub range_samples: usize,
    /// Relative margin added to the numerical influence integrals. Default 0.01.
    pub influence_margin: f64,
    /// Reserved for options to come: build with `..Default::default()` or a constructor.
    #[doc(hidden)]
    pub non_exhaustive: vs_design::NonExhaustive,
}

impl Default for OutputZeroingOptions {
    /// `sign`, γ = 1, η = 0.01, Y = 1, V = 2, r0 = 1, 401 samples, 1 % margin.
    fn default() -> Self {
        Self {
            switching: SwitchingFunction::Sign,
            gamma: 1.0,
            eta: 0.01,
            known_part: KnownPart::Dominated,
            nominal_actuator: NominalActuator::Element,
            bound_memory: BoundMemory::Constant,
            output_range: 1.0,
            command_range: 2.0,
            initial_state_bound: 1.0,
            range_samples: 401,
            influence_margin: 0.01,
            non_exhaustive: vs_design::NonExhaustive::default(),
        }
    }
}

impl OutputZeroingOptions {
    fn validate(&self) -> Result<(), ControlError> {
        self.switching.validate()?;
        let checks: [(&'static str, f64, bool, &'static str); 6] = [
            (
                "gamma",
                self.gamma,
                self.gamma >= 1.0,
                "finite and at least 1",
            ),
            ("eta", self.eta, self.eta >= 0.0, "finite and non-negative"),
            (
                "output_range",
                self.output_range,
                self.output_range > 0.0,
                "finite and positive",
            ),
            (
                "command_range",
                self.command_range,
                self.command_range > 0.0,
                "finite and positive",
            ),
            (
                "initial_state_bound",
                self.initial_state_bound,
                self.initial_state_bound >= 0.0,
                "finite and non-negative",
            ),
            (
                "influence_margin",
                self.influence_margin,
                self.influence_margin >= 0.0,
                "finite and non-negative",
            ),
        ];
        for (name, value, ok, requirement) in checks {
            if !(value.is_finite() && ok) {
                return Err(ControlError::InvalidParameter {
                    name,
                    value,
                    requirement,
                });
            }
        }
        if let BoundMemory::Convolution { horizon } = self.bound_memory {
            if !(horizon.is_finite() && horizon > 0.0) {
                return Err(ControlError::InvalidParameter {
                    name: "history horizon",
                    value: horizon,
                    requirement: "finite and positive",
                });
            }
        }
        if self.range_samples < 2 {
            return Err(ControlError::InvalidParameter {
                name: "range_samples",
                value: self.range_samples as f64,
                requirement: "at least 2",
            });
        }
        Ok(())
    }
}

/// Everything the three laws need, with the worst-case figures.
#[derive(Debug, Clone)]
pub struct OutputZeroingDesign {
    coords: OutputCoordinates,
    observer: ReducedOrderObserver,
    influence: ObserverInfluence,
    sensors: Vec<SensorChannel>,
    actuators: Option<Vec<ParameterBox>>,
    sensor_bound: Vec<f64>,
    actuator_width: Vec<f64>,
    initial_error_bound: f64,
    channel_gains: Vec<f64>,
    options: OutputZeroingOptions,
}

/// Designs the controllers. `sensors` holds one box per output; `actuators` one per input,
/// or `None` when the actuators are ideal (Theorem 4.1).
///
/// # Errors
/// [`ControlError::InvalidParameter`] for bad options; [`ControlError::ChannelCountMismatch`]
/// when a list does not have one box per channel; the errors of [`SensorChannel::new`];
/// [`ControlError::Design`] if the influence integrals fail.
pub fn design_output_zeroing(
    coords: OutputCoordinates,
    observer: ReducedOrderObserver,
    sensors: &[ParameterBox],
    actuators: Option<&[ParameterBox]>,
    options: &OutputZeroingOptions,
) -> Result<OutputZeroingDesign, ControlError> {
    let models: Vec<SensorModel> = sensors
        .iter()
        .copied()
        .map(SensorModel::Uncertain)
        .collect();
    design_output_zeroing_with_sensors(coords, observer, &models, actuators, options)
}

/// As [`design_output_zeroing`], with each sensor channel either uncertain hysteresis or an
/// ideal sensor ([`SensorModel::Ideal`], `δ_y ≡ 0`: the sensor terms of the bound vanish on
/// that channel).
///
/// # Errors
/// As [`design_output_zeroing`] (`ChannelCountMismatch` naming `sensor boxes` when there is
/// not one model per output).
pub fn design_output_zeroing_with_sensors(
    coords: OutputCoordinates,
    observer: ReducedOrderObserver,
    sensors: &[SensorModel],
    actuators: Option<&[ParameterBox]>,
    options: &OutputZeroingOptions,
) -> Result<OutputZeroingDesign, ControlError> {
    options.validate()?;
    let m = coords.n_outputs();
    let count = |what, found: usize| {
        if found == m {
            Ok(())
        } else {
            Err(ControlError::ChannelCountMismatch {
                what,
                expected: m,
                found,
            })
        }
    };
    count("sensor boxes", sensors.len())?;
    if let Some(a) = actuators {
        count("actuator boxes", a.len())?;
    }
    let sensors = sensors
        .iter()
        .enumerate()
        .map(|(i, s)| SensorChannel::from_model(*s, i))
        .collect::<Result<Vec<_>, _>>()?;
    let sensor_bound: Vec<f64> = sensors
        .iter()
        .map(|s| s.largest_bound(options.output_range, options.range_samples))
        .collect();
    let actuator_width = match actuators {
        None => vec![0.0; m],
        Some(list) => list
            .iter()
            .map(|b| {
                let width = b
                    .envelope()
                    .largest_width(options.command_range, options.range_samples);
                match options.nominal_actuator {
                    NominalActuator::Element => width,
                    NominalActuator::EnvelopeMidCurve => 0.5 * width,
                }
            })
            .collect(),
    };
    let influence = observer.influence()?;
    let l_norm = observer.gain().norm_l2();
    let dy_norm = sensor_bound.iter().map(|d| d * d).sum::<f64>().sqrt();
    Ok(OutputZeroingDesign {
        initial_error_bound: options.initial_state_bound + l_norm * dy_norm,
        coords,
        observer,
        influence,
        sensors,
        actuators: actuators.map(<[ParameterBox]>::to_vec),
        sensor_bound,
        actuator_width,
        channel_gains: vec![options.gamma; m],
        options: *options,
    })
}

impl OutputZeroingDesign {
    /// The plant in output coordinates.
    pub fn coordinates(&self) -> &OutputCoordinates {
        &self.coords
    }
    /// The observer.
    pub fn observer(&self) -> &ReducedOrderObserver {
        &self.observer
    }
    /// The influence integrals of the error system.
    pub fn influence(&self) -> &ObserverInfluence {
        &self.influence
    }
    /// `sup δ̄_y,j` over `|y_m| ≤ Y`, per output.
    pub fn sensor_error_bound(&self) -> &[f64] {
        &self.sensor_bound
    }
    /// `δ̄_u,j ≥ |u_j − û_j|` over `|v| ≤ V`: the largest vertical width of each uncertain
    /// actuator loop with a nominal element, half of it with the memoryless mid-curve (zero
    /// without actuator hysteresis).
    pub fn actuator_error_bound(&self) -> &[f64] {
        &self.actuator_width
    }
    /// ε0 ≥ ‖e(0)‖₂ = ‖x1(0) + L δ_y(0)‖₂.
    pub fn initial_error_bound(&self) -> f64 {
        self.initial_error_bound
    }
    /// The options.
    pub fn options(&self) -> &OutputZeroingOptions {
        &self.options
    }

    /// Sets the switching gains γ_i one per channel (Γ = diag γ_i), replacing the common
    /// `gamma` of the options.
    ///
    /// # Errors
    /// [`ControlError::ChannelCountMismatch`] when there is not one gain per output;
    /// [`ControlError::InvalidParameter`] naming `channel gain` for a gain that is not
    /// finite or is below 1.
    pub fn with_channel_gains(mut self, gains: &[f64]) -> Result<Self, ControlError> {
        if gains.len() != self.coords.n_outputs() {
            return Err(ControlError::ChannelCountMismatch {
                what: "channel gains",
                expected: self.coords.n_outputs(),
                found: gains.len(),
            });
        }
        if let Some(&g) = gains.iter().find(|g| !(g.is_finite() && **g >= 1.0)) {
            return Err(ControlError::InvalidParameter {
                name: "channel gain",
                value: g,
                requirement: "finite and at least 1",
            });
        }
        self.channel_gains = gains.to_vec();
        Ok(self)
    }

    /// The switching gains γ_i, per channel.
    pub fn channel_gains(&self) -> &[f64] {
        &self.channel_gains
    }

    fn law_gains<const M: usize>(&self) -> Result<LawGains<M>, ControlError> {
        Ok(LawGains {
            gamma: static_vector("channel gains (const M)", &self.channel_gains)?,
            eta: self.options.eta,
            cancel_known: self.options.known_part == KnownPart::Cancelled,
        })
    }

    /// The forced part of Ξ, `(1 + margin)(G_y sup δ̄_y + G_u δ̄_u)`, per output.
    pub fn forced_bound(&self) -> Vec<f64> {
        let g_y = &self.influence.output_from_sensor;
        let g_u = &self.influence.output_from_actuator;
        // One sensor bound and one actuator width per output (`design_output_zeroing`).
        let channels = self.sensor_bound.iter().zip(&self.actuator_width);
        (0..self.sensor_bound.len())
            .map(|i| {
                let s: f64 = channels
                    .clone()
                    .enumerate()
                    .map(|(j, (&bound, &width))| g_y[(i, j)] * bound + g_u[(i, j)] * width)
                    .sum();
                (1.0 + self.options.influence_margin) * s
            })
            .collect()
    }

    fn matrices<const K: usize, const M: usize>(
        &self,
        sample_period: f64,
    ) -> Result<ObserverMatrices<K, M>, ControlError> {
        if !(sample_period.is_finite() && sample_period > 0.0) {
            return Err(ControlError::InvalidParameter {
                name: "sample_period",
                value: sample_period,
                requirement: "finite and positive",
            });
        }
        let obs = &self.observer;
        let m = self.coords.n_outputs();
        let inputs = Mat::from_fn(obs.b_y().nrows(), 2 * m, |i, j| {
            if j < m {
                obs.b_y()[(i, j)]
            } else {
                obs.b_u()[(i, j - m)]
            }
        });
        let (phi, gamma) = zoh_discretise(obs.a_l(), inputs.as_ref(), sample_period)?;
        let gamma_y = gamma.as_ref().subcols(0, m).to_owned();
        let gamma_u = gamma.as_ref().subcols(m, m).to_owned();
        let a22_l = self.coords.a22() - self.coords.a21() * obs.gain();
        let lambda = Mat::from_fn(m, m, |i, j| a22_l[(i, j)].abs());
        let forced = self.forced_bound();
        Ok(ObserverMatrices {
            phi: to_static("Φ", phi.as_ref())?,
            gamma_y: to_static("Γ_y", gamma_y.as_ref())?,
            gamma_u: to_static("Γ_u", gamma_u.as_ref())?,
            gain: to_static("L", obs.gain())?,
            a21: to_static("A21", self.coords.a21())?,
            a22_minus_a21_l: to_static("A22 − A21 L", a22_l.as_ref())?,
            lambda: to_static("Λ", lambda.as_ref())?,
            forced_bound: static_vector("forced bound (const M)", &forced)?,
            initial_error_bound: self.initial_error_bound,
            initial_estimate: SVector::zeros(),
        })
    }

    fn history<const M: usize>(
        &self,
        sample_period: f64,
    ) -> Result<Option<HistoryBounds<M>>, ControlError> {
        let BoundMemory::Convolution { horizon } = self.options.bound_memory else {
            return Ok(None);
        };
        if !(sample_period.is_finite() && sample_period > 0.0) {
            return Err(ControlError::InvalidParameter {
                name: "sample_period",
                value: sample_period,
                requirement: "finite and positive",
            });
        }
        let samples = (horizon / sample_period).ceil();
        if samples.is_nan() || samples > MAX_HISTORY_SAMPLES as f64 {
            return Err(ControlError::InvalidParameter {
                name: "history horizon (samples of the controller period)",
                value: samples,
                requirement: "at most MAX_HISTORY_SAMPLES",
            });
        }
        let length = (samples as usize).max(1);
        let obs = &self.observer;
        let slowest = obs
            .poles()
            .iter()
            .map(|p| -p.re)
            .fold(f64::INFINITY, f64::min);
        let margin = self.options.influence_margin;
        let a21 = self.coords.a21();
        let sensor = HistoryBound::new(
            a21,
            obs.a_l(),
            obs.b_y(),
            sample_period,
            length,
            0,
            slowest,
            margin,
        )?;
        let actuator = HistoryBound::new(
            a21,
            obs.a_l(),
            obs.b_u(),
            sample_period,
            length,
            1,
            slowest,
            margin,
        )?;
        let lag0 = HistoryBound::<M>::new(
            a21,
            obs.a_l(),
            obs.b_u(),
            sample_period,
            1,
            0,
            slowest,
            margin,
        )?;
        let widths = static_vector("actuator bounds (const M)", &self.actuator_width)?;
        Ok(Some(HistoryBounds {
            sensor,
            actuator,
            actuator_now: lag0.first_weight() * widths,
        }))
    }

    /// With [`BoundMemory::Convolution`], the bound each history gives for a constant unit
    /// history (`Σ_l W_l` plus the tail's), per output and channel, against the peak gains
    /// `G_y`, `G_u` it approximates from above: `(sensor, actuator)`. `None` with constant
    /// bounds.
    ///
    /// # Errors
    /// As [`OutputZeroingDesign::sensor_only_controller`] for the period and M.
    pub fn history_unit_gains<const M: usize>(
        &self,
        sample_period: f64,
    ) -> Result<Option<UnitGains<M>>, ControlError> {
        Ok(self
            .history::<M>(sample_period)?
            .map(|h| (h.sensor.unit_gain(), h.actuator.unit_gain())))
    }

    fn sensor_array<const M: usize>(&self) -> Result<[SensorChannel; M], ControlError> {
        <[SensorChannel; M]>::try_from(self.sensors.as_slice()).map_err(|_| {
            ControlError::ChannelCountMismatch {
                what: "sensor channels (const M)",
                expected: self.sensors.len(),
                found: M,
            }
        })
    }

    fn b2_static<const M: usize>(
        &self,
    ) -> Result<(SMatrix<f64, M, M>, SMatrix<f64, M, M>), ControlError> {
        let inv = inverse("B2", self.coords.b2(), MIN_RCOND_CB)?;
        Ok((
            to_static("B2", self.coords.b2())?,
            to_static("B2⁻¹", inv.as_ref())?,
        ))
    }

    /// The controller of Theorem 4.1 (ideal actuators, v = u), `K = n − m`.
    ///
    /// # Errors
    /// [`ControlError::ChannelCountMismatch`] when the design has actuator boxes (Theorem 4.1
    /// assumes none) or M differs; [`ControlError::InvalidParameter`] for a bad period;
    /// dimension errors for a K that is not n − m.
    pub fn sensor_only_controller<const K: usize, const M: usize>(
        &self,
        sample_period: f64,
    ) -> Result<OutputZeroingController<K, M, SensorOnlyLaw<M>>, ControlError> {
        if let Some(a) = &self.actuators {
            return Err(ControlError::ChannelCountMismatch {
                what: "actuator boxes (the sensor-only law assumes ideal actuators)",
                expected: 0,
                found: a.len(),
            });
        }
        let (_, b2_inv) = self.b2_static::<M>()?;
        let law = SensorOnlyLaw::new(b2_inv, self.law_gains()?, self.options.switching);
        Ok(OutputZeroingController::from_parts(
            self.matrices(sample_period)?,
            self.history(sample_period)?,
            self.sensor_array()?,
            law,
            sample_period,
        ))
    }

    fn actuator_channels<const M: usize>(
        &self,
        initial: [(f64, f64); M],
    ) -> Result<[ActuatorChannel; M], ControlError> {
        let boxes = self
            .actuators
            .as_deref()
            .ok_or(ControlError::ChannelCountMismatch {
                what: "actuator boxes (the actuator-and-sensor laws need them)",
                expected: M,
                found: 0,
            })?;
        if boxes.len() != M {
            return Err(ControlError::ChannelCountMismatch {
                what: "actuator channels (const M)",
                expected: boxes.len(),
                found: M,
            });
        }
        let list = boxes
            .iter()
            .zip(initial)
            .enumerate()
            .map(|(i, (b, (v0, u0)))| match self.options.nominal_actuator {
                NominalActuator::Element => ActuatorChannel::new(*b, i, v0, u0),
                NominalActuator::EnvelopeMidCurve => Ok(ActuatorChannel::memoryless(*b)),
            })
            .collect::<Result<Vec<_>, _>>()?;
        <[ActuatorChannel; M]>::try_from(list).map_err(|_| ControlError::ChannelCountMismatch {
            what: "actuator channels",
            expected: M,
            found: boxes.len(),
        })
    }

    /// The controller of Theorem 5.1 (SISO), with the nominal actuator element started at
    /// `(v0, u0)` (the true actuator's initial state is unknown to the controller; only the
    /// nominal model's is chosen here; ignored with the memoryless mid-curve).
    ///
    /// # Errors
    /// As [`OutputZeroingDesign::sensor_only_controller`], with
    /// [`ControlError::ChannelCountMismatch`] when there are no actuator boxes or m ≠ 1, and
    /// [`ControlError::HysteresisChannel`] (role `"actuator"`, with the channel) for an
    /// initial output outside the nominal loop.
    pub fn siso_controller<const K: usize>(
        &self,
        sample_period: f64,
        initial_actuator: (f64, f64),
    ) -> Result<OutputZeroingController<K, 1, SisoHysteresisLaw>, ControlError> {
        let [actuator] = self.actuator_channels::<1>([initial_actuator])?;
        let (b2, _) = self.b2_static::<1>()?;
        let law = SisoHysteresisLaw::new(actuator, b2.x, self.law_gains()?, self.options.switching);
        Ok(OutputZeroingController::from_parts(
            self.matrices(sample_period)?,
            self.history(sample_period)?,
            self.sensor_array()?,
            law,
            sample_period,
        ))
    }

    /// The controller of Theorem 5.2 (square MIMO), nominal actuators started at `initial`.
    ///
    /// # Errors
    /// As [`OutputZeroingDesign::siso_controller`].
    pub fn mimo_controller<const K: usize, const M: usize>(
        &self,
        sample_period: f64,
        initial_actuators: [(f64, f64); M],
    ) -> Result<OutputZeroingController<K, M, MimoHysteresisLaw<M>>, ControlError> {
        let actuators = self.actuator_channels::<M>(initial_actuators)?;
        let (b2, b2_inv) = self.b2_static::<M>()?;
        // The Proposition 5.1 box: the largest width over the command range with a nominal
        // element (twice the half-width the proof needs, see the derivation, section 6); with
        // the mid-curve the law takes it per sample and this is only its first guess.
        let full: Vec<f64> = match self.options.nominal_actuator {
            NominalActuator::Element => self.actuator_width.clone(),
            NominalActuator::EnvelopeMidCurve => vec![0.0; self.actuator_width.len()],
        };
        let widths = static_vector("actuator widths (const M)", &full)?;
        let law = MimoHysteresisLaw::new(
            actuators,
            b2,
            b2_inv,
            widths,
            self.law_gains()?,
            self.options.switching,
        );
        Ok(OutputZeroingController::from_parts(
            self.matrices(sample_period)?,
            self.history(sample_period)?,
            self.sensor_array()?,
            law,
            sample_period,
        ))
    }
}

/// `values` as a fixed-size vector, refusing a length other than M.
fn static_vector<const M: usize>(
    what: &'static str,
    values: &[f64],
) -> Result<SVector<f64, M>, ControlError> {
    <[f64; M]>::try_from(values)
        .map(SVector::from)
        .map_err(|_| ControlError::ChannelCountMismatch {
            what,
            expected: values.len(),
            found: M,
        })
}
