//! Running a [`Loop`]: the loop's sizes are known only when its file is read, while the
//! simulator works on fixed-size vectors, so the run is dispatched to an instance compiled
//! for each supported `(n, m)` (see [`SUPPORTED_SIZES`]); other sizes are refused with
//! [`CliError::Unsupported`].
//!
//! The regulator measures the full state, so the simulated plant is `(A, B)` with `y = x`;
//! the plant file's C and D are not used here. Metrics of a run ([`LoopMetrics`]):
//! `‖x(T)‖₂`, `max |u_i|`, and the sliding metrics of each channel (`vs_sim::metrics`);
//! over the channels, the reaching time, the sliding band, the switching frequency and the
//! control's peak-to-peak and high-frequency RMS are the largest channel's (undefined when
//! some channel's is).

use nalgebra::SVector;
use vs_control::higher_order::SuperTwistingRegulator;
use vs_control::sliding_mode::SlidingModeRegulator;
use vs_control::{Controller, LoopMeasurement};
use vs_design::StateSpace;
use vs_sim::SimError;
use vs_sim::closed_loop::{ClosedLoop, RunOptions};
use vs_sim::metrics::{SlidingMetrics, sliding_metrics};
use vs_sim::propagator::ExactZoh;
use vs_sim::signals::LoadDisturbance;
use vs_sim::trace::Trace;

use crate::description::elements::Element;
use crate::description::simulation::{Law, Loop};
use crate::error::{AtLocation, CliError, Location};

/// The `(n states, m inputs)` pairs the simulator is compiled for: n ≤ 6, m ≤ min(n, 3).
pub const SUPPORTED_SIZES: &str = "n ≤ 6 states and m ≤ min(n, 3) inputs";

/// The metrics of one run, in the order of [`METRIC_NAMES`].
#[derive(Debug, Clone, PartialEq)]
pub struct LoopMetrics {
    /// `‖x(T)‖₂`.
    pub final_state_norm: f64,
    /// `max_{t, i} |u_i(t)|`.
    pub max_abs_input: f64,
    /// The sliding metrics of each channel.
    pub channels: Vec<SlidingMetrics>,
}

/// The names of the scalar metrics of a run ([`LoopMetrics::values`]).
pub const METRIC_NAMES: [&str; 7] = [
    "final_state_norm",
    "max_abs_input",
    "reaching_time",
    "sliding_band",
    "switching_frequency",
    "control_peak_to_peak",
    "control_high_frequency_rms",
];

impl LoopMetrics {
    /// The scalar metrics in the order of [`METRIC_NAMES`]; `None` where undefined.
    pub fn values(&self) -> [Option<f64>; 7] {
        let worst = |f: fn(&SlidingMetrics) -> Option<f64>| -> Option<f64> {
            self.channels
                .iter()
                .map(f)
                .try_fold(f64::NEG_INFINITY, |acc, v| v.map(|v| acc.max(v)))
                .filter(|v| v.is_finite())
        };
        [
            Some(self.final_state_norm),
            Some(self.max_abs_input),
            worst(|c| c.reaching_time),
            worst(|c| c.sliding_band),
            worst(|c| c.switching_frequency),
            worst(|c| c.control_peak_to_peak),
            worst(|c| c.control_high_frequency_rms),
        ]
    }
}

/// The run-time law of a loop of n states and m inputs.
#[derive(Debug, Clone)]
enum LoopController<const N: usize, const M: usize> {
    Regulator(SlidingModeRegulator<N, M>),
    SuperTwisting(SuperTwistingRegulator<N, M>),
}

impl<const N: usize, const M: usize> Controller for LoopController<N, M> {
    type Measurement = LoopMeasurement<0, N, 0>;
    type Output = SVector<f64, M>;

    fn sample_period(&self) -> f64 {
        match self {
            LoopController::Regulator(c) => c.sample_period(),
            LoopController::SuperTwisting(c) => c.sample_period(),
        }
    }

    #[inline]
    fn update(&mut self, measurement: &Self::Measurement) -> Self::Output {
        match self {
            LoopController::Regulator(c) => c.update(measurement),
            LoopController::SuperTwisting(c) => c.update(measurement),
        }
    }

    fn reset(&mut self) {
        match self {
            LoopController::Regulator(c) => c.reset(),
            LoopController::SuperTwisting(c) => c.reset(),
        }
    }

    fn diagnostic_names(&self) -> Vec<String> {
        match self {
            LoopController::Regulator(c) => c.diagnostic_names(),
            LoopController::SuperTwisting(c) => c.diagnostic_names(),
        }
    }

    fn diagnostics(&self, out: &mut [f64]) {
        match self {
            LoopController::Regulator(c) => c.diagnostics(out),
            LoopController::SuperTwisting(c) => c.diagnostics(out),
        }
    }
}

/// Runs the loop and returns its trace (columns `t`, `xp1…`, `ym1…`, `v1…`, `u1…`, then
/// the law's diagnostics `S1…`).
///
/// # Errors
/// [`CliError::Unsupported`] for a size outside [`SUPPORTED_SIZES`];
/// [`CliError::Invalid`] for a trace too large to record or a step the simulator refuses;
/// [`CliError::Computation`] when the run fails (a state turning non-finite).
pub fn run(lp: &Loop, at: &Location) -> Result<Trace, CliError> {
    let (n, m) = (lp.plant.n_states(), lp.plant.n_inputs());
    let rows = (lp.horizon / lp.step) / lp.decimation as f64 + 1.0;
    // t, x, y = x, v, u and at most four diagnostics per input.
    let columns = (1 + 2 * n + 6 * m) as f64;
    let max_values = crate::limits::limits().max_trace_values;
    if rows * columns > max_values {
        return Err(CliError::invalid(
            &at.child("horizon"),
            lp.horizon,
            format!(
                "the trace would hold {:e} values, at most {max_values:e} (--max-trace-values): raise `decimation`",
                rows * columns
            ),
        ));
    }
    macro_rules! dispatch {
        ($(($n:literal, $m:literal)),* $(,)?) => {
            match (n, m) {
                $(($n, $m) => run_sized::<$n, $m>(lp, at),)*
                _ => Err(CliError::Unsupported {
                    at: at.child("plant"),
                    value: format!("a plant of {n} states and {m} inputs"),
                    message: format!("the simulator is compiled for {SUPPORTED_SIZES}"),
                }),
            }
        };
    }
    dispatch!(
        (1, 1),
        (2, 1),
        (3, 1),
        (4, 1),
        (5, 1),
        (6, 1),
        (2, 2),
        (3, 2),
        (4, 2),
        (5, 2),
        (6, 2),
        (3, 3),
        (4, 3),
        (5, 3),
        (6, 3),
    )
}

fn run_sized<const N: usize, const M: usize>(lp: &Loop, at: &Location) -> Result<Trace, CliError> {
    let what = "the simulation";
    // The regulator measures the state: simulate (A, B) with y = x.
    let pair = StateSpace::from_pair(lp.plant.a().to_owned(), lp.plant.b().to_owned()).at(
        &at.child("plant"),
        &"the plant",
        what,
    )?;
    let plant = ExactZoh::<N, M, N>::from_state_space("plant", &pair, lp.step).at(
        &at.child("step"),
        &lp.step,
        what,
    )?;
    let controller = match &lp.law {
        Law::Regulator(design) => LoopController::Regulator(design.controller::<N, M>().at(
            &at.child("law"),
            &"the regulator",
            what,
        )?),
        Law::SuperTwisting(options) => LoopController::SuperTwisting(
            SuperTwistingRegulator::<N, M>::new(&lp.plant, &lp.surface, options).at(
                &at.child("law"),
                &"super-twisting",
                what,
            )?,
        ),
    };
    let actuator: [Element; M] = lp.actuator.clone().try_into().map_err(|v: Vec<Element>| {
        CliError::invalid(
            &at.child("actuator"),
            format!("{} elements", v.len()),
            format!("one element per input: {M}"),
        )
    })?;
    let mut builder = ClosedLoop::builder(plant, controller)
        .initial_state(SVector::<f64, N>::from_column_slice(&initial(lp, N)))
        .actuator(actuator);
    for (i, (direction, signal)) in lp.disturbances.iter().enumerate() {
        let d = LoadDisturbance::new(
            SVector::<f64, N>::from_iterator(direction.iter().copied()),
            signal.clone(),
        )
        .at(&at.child("disturbances").index(i), &"the disturbance", what)?;
        builder = builder.disturbance(d);
    }
    let mut sim = builder.build().at(
        &at.child("law").child("sample_period"),
        &"the sample period",
        what,
    )?;
    let options = RunOptions::new(lp.horizon).with_decimation(lp.decimation);
    sim.run(&options).at(at, &"the loop", what)
}

/// `x(0)` padded or cut to `n` entries (its length was checked at build time).
fn initial(lp: &Loop, n: usize) -> Vec<f64> {
    let mut x = lp.initial_state.clone();
    x.resize(n, 0.0);
    x
}

/// The metrics of a run's trace for a loop of `n` states and `m` inputs.
///
/// # Errors
/// [`SimError`] from the metrics (too few samples).
pub fn metrics(lp: &Loop, trace: &Trace) -> Result<LoopMetrics, SimError> {
    let (n, m) = (lp.plant.n_states(), lp.plant.n_inputs());
    let t = trace.column("t")?;
    let mut final_square = 0.0;
    for i in 1..=n {
        let x = trace.column(&format!("xp{i}"))?;
        let last = x.last().copied().unwrap_or(0.0);
        final_square += last * last;
    }
    let mut max_abs_input = 0.0_f64;
    let mut channels = Vec::with_capacity(m);
    for i in 1..=m {
        let u = trace.column(&format!("u{i}"))?;
        let s = trace.column(&format!("S{i}"))?;
        max_abs_input = u.iter().fold(max_abs_input, |acc, v| acc.max(v.abs()));
        channels.push(sliding_metrics(t, s, u, &lp.metrics)?);
    }
    Ok(LoopMetrics {
        final_state_norm: final_square.sqrt(),
        max_abs_input,
        channels,
    })
}

/// Runs the loop and computes its metrics.
///
/// # Errors
/// As [`run`]; [`CliError::Computation`] when the metrics cannot be computed.
pub fn run_with_metrics(lp: &Loop, at: &Location) -> Result<(Trace, LoopMetrics), CliError> {
    let trace = run(lp, at)?;
    let m = metrics(lp, &trace).map_err(|e| CliError::Computation {
        what: "the metrics",
        message: e.to_string(),
        source: Some(Box::new(e.into())),
    })?;
    Ok((trace, m))
}
