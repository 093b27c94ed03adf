//! Paper B's simulation (section VI): the Boeing 747 lateral model with hysteresis in the
//! rudder actuator and the yaw-rate sensor, the observer-based sliding-mode output zeroing of
//! Theorems 4.1, 5.1 and 5.2, and a classical yaw damper for contrast, built here once for
//! the tests, the benchmarks and the reproduction.
//!
//! The printed nominal hysteresis values are unreadable, so we use the documented sets
//! [`ACTUATOR_NOMINAL`] and [`SENSOR_NOMINAL`] (loop widths 0.18–0.35 rad for the rudder,
//! 0.04 rad/s for the yaw-rate sensor, slopes 0.1–2.5; see
//! `docs/derivations/paper-b-control-laws.md`, section 7). The paper's variations are
//! [`TRUE_INTERSECTION_VARIATION`] (25 %) on `c_r, c_t, c_l, c_b` and
//! [`TRUE_SLOPE_VARIATION`] (15 %) on the six slopes; the design assumes
//! [`DESIGN_INTERSECTION_UNCERTAINTY`] (35 %) on the intersections and
//! [`DESIGN_SLOPE_UNCERTAINTY`] (15 %) on the slopes.

use std::sync::Mutex;

use faer::Mat;
use nalgebra::SVector;
use vs_control::output_zeroing::{
    BoundMemory, ForcedTerm, GainSearchOptions, InfluenceObjective, KnownPart, MimoHysteresisLaw,
    NominalActuator, OutputCoordinates, OutputZeroingController, OutputZeroingDesign,
    OutputZeroingOptions, ReducedOrderObserver, SensorModel, SensorOnlyLaw, SisoHysteresisLaw,
    SwitchingFunction, design_output_zeroing_with_sensors, influence_optimal_gain,
};
use vs_control::{Controller, LoopMeasurement};
use vs_design::placement::PlacementOptions;
use vs_design::{Complex64, StateSpace};
use vs_plant::models::b747::{B747Inputs, B747Lateral};
use vs_plant::nonlinear::{
    Deviation, Hysteresis, HysteresisCoefficients, HysteresisParams, Parameter, ParameterBox,
};

use vs_sim::SimError;
use vs_sim::closed_loop::ClosedLoop;
use vs_sim::elements::Passthrough;
use vs_sim::propagator::{ExactZoh, NoBlock};

/// The rudder actuator's nominal hysteresis (rad → rad).
pub const ACTUATOR_NOMINAL: HysteresisCoefficients = HysteresisCoefficients {
    m_t: 0.2,
    m_l: 2.5,
    m_r: 2.0,
    m_b: 0.1,
    m_s: 1.0,
    m_i: 1.2,
    c_t: 0.15,
    c_l: -0.08,
    c_r: 0.1,
    c_b: -0.2,
};

/// The yaw-rate sensor's nominal hysteresis (rad/s → rad/s).
pub const SENSOR_NOMINAL: HysteresisCoefficients = HysteresisCoefficients {
    m_t: 0.3,
    m_l: 1.2,
    m_r: 1.0,
    m_b: 0.25,
    m_s: 1.0,
    m_i: 1.0,
    c_t: 0.02,
    c_l: -0.02,
    c_r: 0.02,
    c_b: -0.02,
};

/// The tentative reading of the print's sensor values (derivation, section 7): the
/// documented sensor with intersections ±0.5 instead of ±0.02.
pub const PRINT_READING_SENSOR: HysteresisCoefficients = HysteresisCoefficients {
    c_t: 0.5,
    c_l: -0.5,
    c_r: 0.5,
    c_b: -0.5,
    ..SENSOR_NOMINAL
};

/// The tentative reading of the print's actuator values: the documented rudder with
/// `m_i = m_b = 0.5`.
pub const PRINT_READING_ACTUATOR: HysteresisCoefficients = HysteresisCoefficients {
    m_i: 0.5,
    m_b: 0.5,
    ..ACTUATOR_NOMINAL
};

/// The boundary layer of the tentative reading (rad/s).
pub const PRINT_READING_LAYER: f64 = 0.05;

/// The variation of the true intersections from the nominal ones (paper: 25 %).
pub const TRUE_INTERSECTION_VARIATION: f64 = 0.25;
/// The variation of the true slopes (paper: 15 %).
pub const TRUE_SLOPE_VARIATION: f64 = 0.15;
/// The relative uncertainty the design assumes on the intersections (paper: "assuming a
/// 35 % maximum uncertainty allowed", attached to `c_r, c_t, c_l, c_b`).
pub const DESIGN_INTERSECTION_UNCERTAINTY: f64 = 0.35;
/// The relative uncertainty the design assumes on the slopes (the paper's 15 % variation;
/// the true slopes lie on the edge of the box).
pub const DESIGN_SLOPE_UNCERTAINTY: f64 = 0.15;
/// The command range `|v| ≤ V` of the SISO design, over which the actuator width δ̄_u is
/// taken; the tests check that the runs stay inside it. With 15 % slope uncertainty the
/// width grows with V and so do the commands: V = 3 and 6 were exceeded (4.0, 6.0), V = 10
/// is consistent (largest command 8.8).
pub const COMMAND_RANGE: f64 = 10.0;
/// The command range of the MIMO design.
pub const MIMO_COMMAND_RANGE: f64 = 25.0;
/// The slope uncertainty of the MIMO design: zero. With the 15 % of the SISO design the
/// Proposition 5.1 box, whose width grows with the commands through the slope uncertainty,
/// and the poorly conditioned B2 of `[r, p + φ]` (`|B2⁻¹|` up to 6.9) admit no consistent
/// command range: the commands grew past 800 for V = 100 (see the derivation, section 6).
pub const MIMO_DESIGN_SLOPE_UNCERTAINTY: f64 = 0.0;
/// The observer poles (eigenvalues of A11 + L A21) of the SISO loops.
pub const SISO_OBSERVER_POLES: [f64; 3] = [-0.3, -0.5, -0.7];
/// The observer poles of the MIMO loop.
pub const MIMO_OBSERVER_POLES: [f64; 2] = [-1.0, -1.5];
/// The 747's initial state `[β, r, p, φ]` of every demonstration: a yaw-rate and sideslip
/// disturbance.
pub const INITIAL_STATE: [f64; 4] = [0.05, 0.1, 0.0, 0.0];
/// The gain of the contrast yaw damper (`δr = K · washout(y_m)`).
pub const YAW_DAMPER_GAIN: f64 = 2.0;
/// The washout pole of the contrast yaw damper, `s/(s + 1/3)` (Franklin, Powell and
/// Emami-Naeini).
pub const YAW_DAMPER_WASHOUT: f64 = 1.0 / 3.0;

/// Which parameter set the true elements use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variation {
    /// The nominal sets.
    Nominal,
    /// Intersections scaled by `1 + 25 %` (a wider loop), slopes moved by ±15 % (R, B, S
    /// down; L, T, I up).
    Perturbed,
    /// Intersections scaled by `1 + 25 %`, slopes nominal (the MIMO demonstration, whose
    /// design assumes exact slopes).
    IntersectionsOnly,
}

/// The true coefficients of a nominal set under a variation.
pub fn true_coefficients(
    nominal: HysteresisCoefficients,
    variation: Variation,
) -> HysteresisCoefficients {
    match variation {
        Variation::Nominal => nominal,
        Variation::Perturbed | Variation::IntersectionsOnly => {
            let c = TRUE_INTERSECTION_VARIATION;
            let s = if variation == Variation::Perturbed {
                TRUE_SLOPE_VARIATION
            } else {
                0.0
            };
            HysteresisCoefficients {
                m_t: nominal.m_t * (1.0 + s),
                m_l: nominal.m_l * (1.0 + s),
                m_r: nominal.m_r * (1.0 - s),
                m_b: nominal.m_b * (1.0 - s),
                m_s: nominal.m_s * (1.0 - s),
                m_i: nominal.m_i * (1.0 + s),
                c_t: nominal.c_t * (1.0 + c),
                c_l: nominal.c_l * (1.0 + c),
                c_r: nominal.c_r * (1.0 + c),
                c_b: nominal.c_b * (1.0 + c),
            }
        }
    }
}

/// The design box around a nominal set: [`DESIGN_INTERSECTION_UNCERTAINTY`] on the
/// intersections, [`DESIGN_SLOPE_UNCERTAINTY`] on the slopes.
///
/// # Errors
/// [`SimError::Plant`] if the box leaves the slope conditions.
pub fn design_box(nominal: HysteresisCoefficients) -> Result<ParameterBox, SimError> {
    uncertainty_box(nominal, DESIGN_SLOPE_UNCERTAINTY)
}

/// The box with [`DESIGN_INTERSECTION_UNCERTAINTY`] on the intersections and
/// `slope_uncertainty` on the slopes.
///
/// # Errors
/// [`SimError::Plant`] if the box leaves the slope conditions.
pub fn uncertainty_box(
    nominal: HysteresisCoefficients,
    slope_uncertainty: f64,
) -> Result<ParameterBox, SimError> {
    let deviations = Parameter::ALL.map(|p| {
        let r = match p {
            Parameter::CT | Parameter::CL | Parameter::CR | Parameter::CB => {
                DESIGN_INTERSECTION_UNCERTAINTY
            }
            _ => slope_uncertainty,
        };
        (p, Deviation::Relative(r))
    });
    Ok(ParameterBox::new(nominal, &deviations)?)
}

/// Which of the paper's settings a design follows where an earlier reading of the print
/// departed from it. [`Reading::PAPER`] is the paper's configuration; [`Reading::EARLIER`]
/// the earlier one, kept for the comparison in the reproduction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Reading {
    /// Law (6) as printed: the known part Ψ of ẏ cancelled, only the bound Ξ switched, no
    /// reaching margin (η = 0). Otherwise φ0 is dominated by the gain and η = 0.2.
    pub law_as_printed: bool,
    /// A memoryless nominal actuator (the guaranteed envelope's mid-curve, Assumption 2.3's
    /// plain function of v), and for MIMO the Proposition 5.1 box per sample. Otherwise a
    /// copy of the nominal element with its own memory.
    pub memoryless_actuator: bool,
    /// The bounds M_y, M_u as the paper's functions of the past (a convolution over
    /// [`HISTORY_HORIZON`] with a sound tail). Otherwise constants over the output and
    /// command ranges.
    pub history_bounds: bool,
    /// The observer gain L chosen to minimise the uncertainty's influence on the bound Ξ
    /// (the largest value over time of Ξ with its initial-error and direct terms,
    /// [`InfluenceObjective::BoundPeak`], accumulated from an empty history with the
    /// history-dependent bounds), searched from the pole-placed gain. Otherwise L places the
    /// observer poles.
    pub optimal_observer: bool,
}

/// The exact part of the history-dependent bounds' convolution (s).
pub const HISTORY_HORIZON: f64 = 5.0;

impl Reading {
    /// The paper's settings.
    pub const PAPER: Reading = Reading {
        law_as_printed: true,
        memoryless_actuator: true,
        history_bounds: true,
        optimal_observer: true,
    };
    /// The earlier reading.
    pub const EARLIER: Reading = Reading {
        law_as_printed: false,
        memoryless_actuator: false,
        history_bounds: false,
        optimal_observer: false,
    };
}

/// The reaching margin η of the earlier reading (the paper has none).
pub const EARLIER_ETA: f64 = 0.2;

/// Settings of a paper-B run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperBOptions {
    /// Integration step h (plant, actuator and sensor elements).
    pub step: f64,
    /// Controller period T_c (a multiple of h).
    pub controller_period: f64,
    /// `sign` or the boundary layer of width φ.
    pub switching: SwitchingFunction,
    /// The true hysteresis parameters.
    pub variation: Variation,
    /// Reaching margin η.
    pub eta: f64,
    /// Initial state `[β, r, p, φ]`.
    pub initial_state: [f64; 4],
    /// Which of the paper's settings the design follows.
    pub reading: Reading,
    /// The nominal rudder hysteresis (the design box's centre; the true element is its
    /// variation). Default [`ACTUATOR_NOMINAL`].
    pub actuator_nominal: HysteresisCoefficients,
    /// The nominal yaw-rate sensor hysteresis. Default [`SENSOR_NOMINAL`].
    pub sensor_nominal: HysteresisCoefficients,
}

impl PaperBOptions {
    /// The demonstrations' set-up: h = T_c = 1 ms, boundary layer φ = 0.02 rad/s,
    /// [`INITIAL_STATE`], the paper's settings ([`Reading::PAPER`], η = 0).
    pub fn demonstration(variation: Variation) -> Self {
        Self::with_reading(variation, Reading::PAPER)
    }

    /// The set-up of [`PaperBOptions::demonstration`] with the settings of `reading` (η = 0
    /// with the law as printed, [`EARLIER_ETA`] otherwise).
    pub fn with_reading(variation: Variation, reading: Reading) -> Self {
        Self {
            step: 1e-3,
            controller_period: 1e-3,
            switching: SwitchingFunction::BoundaryLayer { width: 0.02 },
            variation,
            eta: if reading.law_as_printed {
                0.0
            } else {
                EARLIER_ETA
            },
            initial_state: INITIAL_STATE,
            reading,
            actuator_nominal: ACTUATOR_NOMINAL,
            sensor_nominal: SENSOR_NOMINAL,
        }
    }
}

/// The SISO loop with sensor hysteresis only (Theorem 4.1).
pub type SensorOnlyLoop = ClosedLoop<
    ExactZoh<4, 1, 1>,
    NoBlock,
    Passthrough,
    [Hysteresis; 1],
    OutputZeroingController<3, 1, SensorOnlyLaw<1>>,
    4,
    0,
    0,
>;
/// The SISO loop with actuator and sensor hysteresis (Theorem 5.1).
pub type SisoLoop = ClosedLoop<
    ExactZoh<4, 1, 1>,
    NoBlock,
    [Hysteresis; 1],
    [Hysteresis; 1],
    OutputZeroingController<3, 1, SisoHysteresisLaw>,
    4,
    0,
    0,
>;
/// The 2×2 MIMO loop (Theorem 5.2).
pub type MimoLoop = ClosedLoop<
    ExactZoh<4, 2, 2>,
    NoBlock,
    [Hysteresis; 2],
    [Hysteresis; 2],
    OutputZeroingController<2, 2, MimoHysteresisLaw<2>>,
    4,
    0,
    0,
>;
/// The SISO loop with an ideal sensor and ideal actuators (Remark 5.1).
pub type IdealSensorOnlyLoop = ClosedLoop<
    ExactZoh<4, 1, 1>,
    NoBlock,
    Passthrough,
    Passthrough,
    OutputZeroingController<3, 1, SensorOnlyLaw<1>>,
    4,
    0,
    0,
>;
/// The SISO loop with actuator hysteresis and an ideal sensor (Remark 5.2).
pub type IdealSensorSisoLoop = ClosedLoop<
    ExactZoh<4, 1, 1>,
    NoBlock,
    [Hysteresis; 1],
    Passthrough,
    OutputZeroingController<3, 1, SisoHysteresisLaw>,
    4,
    0,
    0,
>;
/// The contrast loop: the classical yaw damper with the same actuator and sensor hysteresis.
pub type YawDamperLoop =
    ClosedLoop<ExactZoh<4, 1, 1>, NoBlock, [Hysteresis; 1], [Hysteresis; 1], YawDamper, 4, 0, 0>;

/// Rudder → yaw rate.
///
/// # Errors
/// Errors of the plant layer.
pub fn siso_plant() -> Result<StateSpace, SimError> {
    Ok(B747Lateral::new().inputs(B747Inputs::Rudder).build()?)
}

/// The MIMO outputs `[r, p + φ]` (bank angle alone gives a singular CB).
pub fn mimo_output_matrix() -> Mat<f64> {
    Mat::from_fn(2, 4, |i, j| match (i, j) {
        (0, 1) | (1, 2) | (1, 3) => 1.0,
        _ => 0.0,
    })
}

/// Rudder and aileron → `[r, p + φ]`.
///
/// # Errors
/// Errors of the plant layer.
pub fn mimo_plant() -> Result<StateSpace, SimError> {
    Ok(B747Lateral::new()
        .inputs(B747Inputs::RudderAndAileron)
        .output_matrix(mimo_output_matrix())
        .build()?)
}

fn selection(rows: &[usize]) -> Mat<f64> {
    Mat::from_fn(rows.len(), 4, |i, j| {
        if rows.get(i) == Some(&j) { 1.0 } else { 0.0 }
    })
}

/// The SISO output coordinates with x1 = [β, p, φ].
///
/// # Errors
/// Errors of the control layer (Assumption 2.1).
pub fn siso_coordinates() -> Result<OutputCoordinates, SimError> {
    Ok(OutputCoordinates::with_complement(
        &siso_plant()?,
        selection(&[0, 2, 3]).as_ref(),
    )?)
}

/// The MIMO output coordinates with x1 = [β, φ].
///
/// # Errors
/// Errors of the control layer (Assumption 2.1).
pub fn mimo_coordinates() -> Result<OutputCoordinates, SimError> {
    Ok(OutputCoordinates::with_complement(
        &mimo_plant()?,
        selection(&[0, 3]).as_ref(),
    )?)
}

/// ‖x1(0)‖ with 50 % margin (Assumption 2.2: known up to a bounded set).
fn initial_state_bound(config: &PaperBOptions) -> f64 {
    let x0 = config.initial_state;
    1.5 * (x0[0] * x0[0] + x0[2] * x0[2] + x0[3] * x0[3]).sqrt()
}

fn options(config: &PaperBOptions, command_range: f64) -> OutputZeroingOptions {
    OutputZeroingOptions {
        switching: config.switching,
        eta: config.eta,
        known_part: if config.reading.law_as_printed {
            KnownPart::Cancelled
        } else {
            KnownPart::Dominated
        },
        nominal_actuator: if config.reading.memoryless_actuator {
            NominalActuator::EnvelopeMidCurve
        } else {
            NominalActuator::Element
        },
        bound_memory: if config.reading.history_bounds {
            BoundMemory::Convolution {
                horizon: HISTORY_HORIZON,
            }
        } else {
            BoundMemory::Constant
        },
        output_range: 0.15,
        command_range,
        initial_state_bound: initial_state_bound(config),
        ..OutputZeroingOptions::default()
    }
}

fn poles(list: &[f64]) -> Vec<Complex64> {
    list.iter().map(|&p| Complex64::new(p, 0.0)).collect()
}

/// The design of a SISO loop, with or without actuator hysteresis.
///
/// # Errors
/// Errors of the control layer.
pub fn siso_design(
    config: &PaperBOptions,
    actuator: bool,
) -> Result<OutputZeroingDesign, SimError> {
    siso_design_with_sensor(config, actuator, false)
}

/// The design of a SISO loop, with or without actuator hysteresis, with the yaw-rate sensor
/// uncertain or ideal (`y_m = y`, Remarks 5.1 and 5.2).
///
/// # Errors
/// Errors of the control layer.
pub fn siso_design_with_sensor(
    config: &PaperBOptions,
    actuator: bool,
    ideal_sensor: bool,
) -> Result<OutputZeroingDesign, SimError> {
    let coords = siso_coordinates()?;
    let observer = ReducedOrderObserver::by_placement(
        &coords,
        &poles(&SISO_OBSERVER_POLES),
        &PlacementOptions::default(),
    )?;
    let sensors = [if ideal_sensor {
        SensorModel::Ideal
    } else {
        SensorModel::Uncertain(design_box(config.sensor_nominal)?)
    }];
    let actuators = [design_box(config.actuator_nominal)?];
    design_with_observer(
        config,
        coords,
        observer,
        &sensors,
        actuator.then_some(&actuators[..]),
        COMMAND_RANGE,
    )
}

/// The searched gains so far, keyed by the placed gain, the weights and the objective's
/// settings (bit patterns): the search is deterministic, and every loop of a reading
/// rebuilds the same design.
static OPTIMAL_GAINS: Mutex<Vec<(Vec<u64>, Mat<f64>)>> = Mutex::new(Vec::new());

/// The settings of the gain search of the paper's configuration.
pub fn gain_search_options(config: &PaperBOptions) -> GainSearchOptions {
    GainSearchOptions {
        objective: InfluenceObjective::BoundPeak {
            initial_state_bound: initial_state_bound(config),
            forced: if config.reading.history_bounds {
                ForcedTerm::Accumulated
            } else {
                ForcedTerm::Constant
            },
        },
        tolerance: 1e-8,
        max_evaluations: 4_000,
        max_restarts: 3,
        ..GainSearchOptions::default()
    }
}

/// The searched gain from the placed design (once per placed gain, weights and settings).
fn optimal_gain(
    config: &PaperBOptions,
    coords: &OutputCoordinates,
    placed: &OutputZeroingDesign,
) -> Result<Mat<f64>, SimError> {
    let start = placed.observer().gain();
    let search = gain_search_options(config);
    let key: Vec<u64> = (0..start.ncols())
        .flat_map(|j| (0..start.nrows()).map(move |i| (i, j)))
        .map(|(i, j)| start[(i, j)].to_bits())
        .chain(placed.sensor_error_bound().iter().map(|v| v.to_bits()))
        .chain(placed.actuator_error_bound().iter().map(|v| v.to_bits()))
        .chain([
            initial_state_bound(config).to_bits(),
            u64::from(config.reading.history_bounds),
        ])
        .collect();
    if let Ok(cache) = OPTIMAL_GAINS.lock() {
        if let Some((_, gain)) = cache.iter().find(|(k, _)| *k == key) {
            return Ok(gain.clone());
        }
    }
    let best = influence_optimal_gain(
        coords,
        start,
        placed.sensor_error_bound(),
        placed.actuator_error_bound(),
        &search,
    )?;
    let gain = best.observer.gain().to_owned();
    if let Ok(mut cache) = OPTIMAL_GAINS.lock() {
        cache.push((key, gain.clone()));
    }
    Ok(gain)
}

/// The design with the pole-placed `observer`, or, when the reading asks for it, with the
/// gain searched from it (weighted by the placed design's `sup δ̄_y` and `δ̄_u`, which do
/// not depend on L).
fn design_with_observer(
    config: &PaperBOptions,
    coords: OutputCoordinates,
    observer: ReducedOrderObserver,
    sensors: &[SensorModel],
    actuators: Option<&[ParameterBox]>,
    command_range: f64,
) -> Result<OutputZeroingDesign, SimError> {
    let opts = options(config, command_range);
    let placed =
        design_output_zeroing_with_sensors(coords.clone(), observer, sensors, actuators, &opts)?;
    // With no uncertainty at all (ideal sensors and actuators) the forced part of the bound
    // vanishes for every L: the placed gain is kept.
    let certain = placed
        .sensor_error_bound()
        .iter()
        .chain(placed.actuator_error_bound())
        .all(|w| *w == 0.0);
    if !config.reading.optimal_observer || certain {
        return Ok(placed);
    }
    let gain = optimal_gain(config, &coords, &placed)?;
    let observer = ReducedOrderObserver::with_gain(&coords, gain.as_ref())?;
    Ok(design_output_zeroing_with_sensors(
        coords, observer, sensors, actuators, &opts,
    )?)
}

/// The design of the MIMO loop.
///
/// # Errors
/// Errors of the control layer.
pub fn mimo_design(config: &PaperBOptions) -> Result<OutputZeroingDesign, SimError> {
    mimo_design_with_slopes(config, MIMO_DESIGN_SLOPE_UNCERTAINTY)
}

/// The design of the MIMO loop with `slope_uncertainty` on the actuator slopes.
///
/// # Errors
/// Errors of the control layer.
pub fn mimo_design_with_slopes(
    config: &PaperBOptions,
    slope_uncertainty: f64,
) -> Result<OutputZeroingDesign, SimError> {
    let coords = mimo_coordinates()?;
    let observer = ReducedOrderObserver::by_placement(
        &coords,
        &poles(&MIMO_OBSERVER_POLES),
        &PlacementOptions::default(),
    )?;
    let sensor = SensorModel::Uncertain(design_box(config.sensor_nominal)?);
    let sensors = [sensor, sensor];
    let actuator = uncertainty_box(config.actuator_nominal, slope_uncertainty)?;
    let actuators = [actuator, actuator];
    design_with_observer(
        config,
        coords,
        observer,
        &sensors,
        Some(&actuators[..]),
        MIMO_COMMAND_RANGE,
    )
}

/// A true sensor element at the variation, starting on its ascending boundary at `y0`.
fn sensor_element(config: &PaperBOptions, y0: f64) -> Result<Hysteresis, SimError> {
    let params = HysteresisParams::new(true_coefficients(config.sensor_nominal, config.variation))?;
    Ok(Hysteresis::new(params, y0, params.ascending(y0))?)
}

/// A true actuator element at the variation, at rest at (0, 0) (inside the loop).
fn actuator_element(config: &PaperBOptions) -> Result<Hysteresis, SimError> {
    let params =
        HysteresisParams::new(true_coefficients(config.actuator_nominal, config.variation))?;
    Ok(Hysteresis::new(params, 0.0, 0.0)?)
}

/// The output-feedback loop of the 747 (no reference model, no reference, no disturbance):
/// the plant `sys` discretised exactly at the configuration's step from its initial state,
/// with the given actuator and sensor banks and controller.
fn output_feedback_loop<const M: usize, const P: usize, A, S, C>(
    sys: &StateSpace,
    config: &PaperBOptions,
    actuator: A,
    sensor: S,
    controller: C,
) -> Result<ClosedLoop<ExactZoh<4, M, P>, NoBlock, A, S, C, 4, 0, 0>, SimError> {
    Ok(ClosedLoop {
        plant: ExactZoh::<4, M, P>::from_state_space("747 lateral", sys, config.step)?,
        plant_initial: SVector::<f64, 4>::from_column_slice(&config.initial_state),
        model: NoBlock::new(config.step)?,
        model_initial: SVector::zeros(),
        reference: [],
        disturbances: Vec::new(),
        actuator,
        sensor,
        controller,
    })
}

/// The SISO loop with sensor hysteresis only.
///
/// # Errors
/// Errors of the design, control and simulation layers.
pub fn sensor_only_loop(config: &PaperBOptions) -> Result<SensorOnlyLoop, SimError> {
    let design = siso_design(config, false)?;
    output_feedback_loop(
        &siso_plant()?,
        config,
        Passthrough,
        [sensor_element(config, config.initial_state[1])?],
        design.sensor_only_controller::<3, 1>(config.controller_period)?,
    )
}

/// The SISO loop with actuator and sensor hysteresis.
///
/// # Errors
/// Errors of the design, control and simulation layers.
pub fn siso_loop(config: &PaperBOptions) -> Result<SisoLoop, SimError> {
    let design = siso_design(config, true)?;
    output_feedback_loop(
        &siso_plant()?,
        config,
        [actuator_element(config)?],
        [sensor_element(config, config.initial_state[1])?],
        design.siso_controller::<3>(config.controller_period, (0.0, 0.0))?,
    )
}

/// The SISO loop with actuator and sensor hysteresis and the given true elements: the
/// actuator with coefficients `actuator` started at (0, `actuator_u0`), the sensor with
/// `sensor` started at the initial yaw rate on its ascending (`false`) or descending
/// (`true`) boundary.
///
/// # Errors
/// Errors of the design, control and simulation layers (e.g. an initial output outside the
/// loop, a coefficient set that is not well formed).
pub fn siso_loop_with_elements(
    config: &PaperBOptions,
    actuator: HysteresisCoefficients,
    actuator_u0: f64,
    sensor: HysteresisCoefficients,
    sensor_descending: bool,
) -> Result<SisoLoop, SimError> {
    let design = siso_design(config, true)?;
    let a = HysteresisParams::new(actuator)?;
    let s = HysteresisParams::new(sensor)?;
    let y0 = config.initial_state[1];
    let ym0 = if sensor_descending {
        s.descending(y0)
    } else {
        s.ascending(y0)
    };
    output_feedback_loop(
        &siso_plant()?,
        config,
        [Hysteresis::new(a, 0.0, actuator_u0)?],
        [Hysteresis::new(s, y0, ym0)?],
        design.siso_controller::<3>(config.controller_period, (0.0, 0.0))?,
    )
}

/// Remark 5.1's loop: the Theorem 4.1 law with an ideal yaw-rate sensor (`δ_y ≡ 0`, so
/// `δ_y(0) = 0`) and ideal actuators.
///
/// # Errors
/// Errors of the design, control and simulation layers.
pub fn ideal_sensor_only_loop(config: &PaperBOptions) -> Result<IdealSensorOnlyLoop, SimError> {
    let design = siso_design_with_sensor(config, false, true)?;
    output_feedback_loop(
        &siso_plant()?,
        config,
        Passthrough,
        Passthrough,
        design.sensor_only_controller::<3, 1>(config.controller_period)?,
    )
}

/// Remark 5.2's loop: the Theorem 5.1 law with the varied actuator hysteresis of `config` and
/// an ideal yaw-rate sensor.
///
/// # Errors
/// Errors of the design, control and simulation layers.
pub fn ideal_sensor_siso_loop(config: &PaperBOptions) -> Result<IdealSensorSisoLoop, SimError> {
    let design = siso_design_with_sensor(config, true, true)?;
    output_feedback_loop(
        &siso_plant()?,
        config,
        [actuator_element(config)?],
        Passthrough,
        design.siso_controller::<3>(config.controller_period, (0.0, 0.0))?,
    )
}

/// The 2×2 MIMO loop.
///
/// # Errors
/// Errors of the design, control and simulation layers.
pub fn mimo_loop(config: &PaperBOptions) -> Result<MimoLoop, SimError> {
    mimo_loop_with_slopes(config, MIMO_DESIGN_SLOPE_UNCERTAINTY)
}

/// The 2×2 MIMO loop designed with `slope_uncertainty` on the actuator slopes.
///
/// # Errors
/// Errors of the design, control and simulation layers.
pub fn mimo_loop_with_slopes(
    config: &PaperBOptions,
    slope_uncertainty: f64,
) -> Result<MimoLoop, SimError> {
    let design = mimo_design_with_slopes(config, slope_uncertainty)?;
    let x0 = config.initial_state;
    output_feedback_loop(
        &mimo_plant()?,
        config,
        [actuator_element(config)?, actuator_element(config)?],
        [
            sensor_element(config, x0[1])?,
            sensor_element(config, x0[2] + x0[3])?,
        ],
        design.mimo_controller::<2, 2>(config.controller_period, [(0.0, 0.0); 2])?,
    )
}

/// The classical yaw damper `δr = K (s/(s + a)) y_m` (positive feedback of the measured yaw
/// rate through a washout, since the 747's `CB < 0`), discretised exactly at its period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YawDamper {
    gain: f64,
    pole: f64,
    period: f64,
    decay: f64,
    washout_state: f64,
}

impl YawDamper {
    /// The damper with gain K, washout pole a and period T_c.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite gain or a non-positive pole or period.
    pub fn new(gain: f64, pole: f64, period: f64) -> Result<Self, SimError> {
        for (name, value, ok) in [
            ("gain", gain, gain.is_finite()),
            ("washout pole", pole, pole.is_finite() && pole > 0.0),
            ("period", period, period.is_finite() && period > 0.0),
        ] {
            if !ok {
                return Err(SimError::InvalidParameter {
                    name,
                    value,
                    requirement: "finite (pole and period positive)",
                });
            }
        }
        Ok(Self {
            gain,
            pole,
            period,
            decay: (-pole * period).exp(),
            washout_state: 0.0,
        })
    }
}

impl Controller for YawDamper {
    type Measurement = LoopMeasurement<0, 1, 0>;
    type Output = SVector<f64, 1>;

    fn sample_period(&self) -> f64 {
        self.period
    }

    fn update(&mut self, m: &Self::Measurement) -> SVector<f64, 1> {
        let y = m.measured_output.x;
        // x' = −a x + y, z = y − a x (= s/(s + a) y); exact for y held over the period.
        let z = y - self.pole * self.washout_state;
        self.washout_state = self.decay * self.washout_state + (1.0 - self.decay) / self.pole * y;
        SVector::<f64, 1>::new(self.gain * z)
    }

    fn reset(&mut self) {
        self.washout_state = 0.0;
    }
}

/// The contrast loop: the yaw damper with the actuator and sensor hysteresis of `config`.
///
/// # Errors
/// Errors of the plant and simulation layers.
pub fn yaw_damper_loop(config: &PaperBOptions) -> Result<YawDamperLoop, SimError> {
    output_feedback_loop(
        &siso_plant()?,
        config,
        [actuator_element(config)?],
        [sensor_element(config, config.initial_state[1])?],
        YawDamper::new(
            YAW_DAMPER_GAIN,
            YAW_DAMPER_WASHOUT,
            config.controller_period,
        )?,
    )
}
