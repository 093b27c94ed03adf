//! The runs behind the examples `cart_pole`, `mimo_regulator` and `tracking`, shared with
//! the integration test `tests/it/examples.rs`, which asserts the bounds each design states.
//!
//! Every run returns an [`ExampleRun`]: the metrics printed as one line of JSON, and the
//! theory-derived bounds they are checked against (the reaching-time bound of the design,
//! the band |S| stays in after reaching, which the sample period implies).

use std::error::Error;

use nalgebra::{SVector, Vector2, Vector4};
use vs_control::sliding_mode::{
    IntegralSurfaceDesign, MatchedUncertainty, ReachingLaw, SlidingModeOptions, SwitchingFunction,
    SwitchingMatrix, design_integral_tracker, design_regulator,
};
use vs_design::StateSpace;
use vs_design::dense::from_rows;
use vs_plant::models::b747::{B747Lateral, LateralOutput};
use vs_plant::nonlinear::Saturation;
use vs_sim::closed_loop::{ClosedLoop, RunOptions};
use vs_sim::metrics::{SlidingMetricsOptions, sliding_metrics, tracking_metrics};
use vs_sim::propagator::ExactZoh;
use vs_sim::signals::{LoadDisturbance, Signal};
use vs_sim::trace::Trace;

/// The metrics of one example run and the bounds of its design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ExampleRun {
    /// First time ‖S‖ is inside the band (s).
    pub(crate) reaching_time: f64,
    /// max ‖S‖ from the reaching time on.
    pub(crate) max_abs_s_after_reaching: f64,
    /// ‖x(T)‖ (the tracking error's norm for the tracker).
    pub(crate) final_state_norm: f64,
    /// max |u| of the actuator outputs.
    pub(crate) peak_abs_u: f64,
    /// RMS of the position tracking error (tracking example only).
    pub(crate) rms_tracking_error: Option<f64>,
    /// The design's reaching-time bound from S(0), plus one sample period.
    pub(crate) reaching_time_bound: f64,
    /// The band the sample period implies: 3 · k_max · T_c.
    pub(crate) band: f64,
}

impl ExampleRun {
    /// The metrics as one line of JSON.
    pub(crate) fn json(&self) -> String {
        let mut out = format!(
            "{{\"reaching_time\":{},\"max_abs_s_after_reaching\":{},\"final_state_norm\":{},\"peak_abs_u\":{}",
            self.reaching_time,
            self.max_abs_s_after_reaching,
            self.final_state_norm,
            self.peak_abs_u
        );
        if let Some(rms) = self.rms_tracking_error {
            out.push_str(&format!(",\"rms_tracking_error\":{rms}"));
        }
        out.push('}');
        out
    }
}

/// ‖S‖ per row from the columns `S1 … Sm`.
fn sliding_norm(trace: &Trace, m: usize) -> Result<Vec<f64>, Box<dyn Error>> {
    let mut norm = vec![0.0; trace.len()];
    for i in 1..=m {
        for (n, s) in norm.iter_mut().zip(trace.column(&format!("S{i}"))?) {
            *n += s * s;
        }
    }
    Ok(norm.into_iter().map(f64::sqrt).collect())
}

/// Reaching time, max ‖S‖ after it, final state norm and peak |u| of a traced run.
fn summarise(
    trace: &Trace,
    n: usize,
    m: usize,
    band: f64,
) -> Result<(f64, f64, f64, f64), Box<dyn Error>> {
    let t = trace.column("t")?;
    let s = sliding_norm(trace, m)?;
    let metrics = sliding_metrics(
        t,
        &s,
        trace.column("u1")?,
        &SlidingMetricsOptions::new(band, 0.1),
    )?;
    let reaching_time = metrics.reaching_time.unwrap_or(f64::INFINITY);
    let max_after = metrics.sliding_band.unwrap_or(f64::INFINITY);
    let mut final_sq = 0.0;
    for i in 1..=n {
        let x = trace.column(&format!("xp{i}"))?;
        final_sq += x.last().copied().unwrap_or(f64::NAN).powi(2);
    }
    let mut peak = 0.0_f64;
    for i in 1..=m {
        peak = trace
            .column(&format!("u{i}"))?
            .iter()
            .fold(peak, |p, u| p.max(u.abs()));
    }
    Ok((reaching_time, max_after, final_sq.sqrt(), peak))
}

/// The linearised cart-pole about the upright position: cart mass M = 1 kg, a point mass
/// m = 0.1 kg at l = 0.5 m, g = 9.81 m/s²; state `[x, ẋ, θ, θ̇]`, input the force F (N):
/// `ẍ = (F − m g θ)/M`, `θ̈ = ((M + m) g θ − F)/(M l)`.
pub(crate) fn cart_pole_model() -> Result<StateSpace, Box<dyn Error>> {
    let (cart, pole, l, g) = (1.0, 0.1, 0.5, 9.81);
    Ok(StateSpace::from_pair(
        from_rows(
            "A",
            &[
                &[0.0, 1.0, 0.0, 0.0],
                &[0.0, 0.0, -pole * g / cart, 0.0],
                &[0.0, 0.0, 0.0, 1.0],
                &[0.0, 0.0, (cart + pole) * g / (cart * l), 0.0],
            ],
        )?,
        from_rows("B", &[&[0.0], &[1.0 / cart], &[0.0], &[-1.0 / (cart * l)]])?,
    )?)
}

/// Cart-pole from θ = 0.2 rad: sliding poles −2, −3, −4 by placement, sign law with a
/// constant-rate reaching law, a matched force disturbance of 1 N from t = 1 s (bounded by
/// 1.5 N in the design), the actuator saturating at ±20 N, 5 s.
pub(crate) fn cart_pole() -> Result<ExampleRun, Box<dyn Error>> {
    let sys = cart_pole_model()?;
    let (h, sample_period, horizon) = (2.5e-4, 1e-3, 5.0);
    let surface = SwitchingMatrix::from_poles(&sys, &[-2.0, -3.0, -4.0], &Default::default())?;
    let direction = sys.b().to_owned();
    let uncertainty = MatchedUncertainty::from_disturbance(&sys, direction.as_ref(), 1.5)?;
    let x0 = Vector4::new(0.0, 0.0, 0.2, 0.0);
    let options = SlidingModeOptions::new(sample_period, ReachingLaw::constant_rate(1.0)?)
        .with_uncertainty(uncertainty);
    let design = design_regulator(&sys, &surface, &options)?;
    let c = vs_design::dense::to_static::<1, 4>("C", surface.c())?;
    let s0 = (c * x0).x;
    let k_max = design.switching_gain().at(x0.norm());
    let band = 3.0 * k_max * sample_period;
    let reaching_time_bound = design.reaching_time_bound(&[s0]) + sample_period;
    let b_column = SVector::<f64, 4>::from_fn(|i, _| direction[(i, 0)]);
    // The loop builder: plant, controller and initial state, then the parts that differ
    // from its defaults (a disturbance, a saturating actuator).
    let mut sim = ClosedLoop::builder_from_state_space(&sys, h, design.controller::<4, 1>()?)?
        .initial_state(x0)
        .disturbance(LoadDisturbance::new(
            b_column,
            Signal::step(1.0, 0.0, 1.0)?,
        )?)
        .actuator(Saturation::new(-20.0, 20.0)?)
        .build()?;
    let trace = sim.run(&RunOptions::new(horizon))?;
    let (reaching_time, max_abs_s_after_reaching, final_state_norm, peak_abs_u) =
        summarise(&trace, 4, 1, band)?;
    Ok(ExampleRun {
        reaching_time,
        max_abs_s_after_reaching,
        final_state_norm,
        peak_abs_u,
        rms_tracking_error: None,
        reaching_time_bound,
        band,
    })
}

/// The 747 lateral model `[β, r, p, φ]` with rudder and aileron, sliding poles −1, −1.5 by
/// placement, the unit-vector law (δ = 0) with a constant-rate reaching law, from a sideslip
/// of 0.05 rad, 10 s.
pub(crate) fn mimo_regulator() -> Result<ExampleRun, Box<dyn Error>> {
    let sys = B747Lateral::new()
        .outputs(&[
            LateralOutput::Sideslip,
            LateralOutput::YawRate,
            LateralOutput::RollRate,
            LateralOutput::BankAngle,
        ])
        .build()?;
    let (h, sample_period, horizon) = (1e-3, 1e-2, 10.0);
    let surface = SwitchingMatrix::from_poles(&sys, &[-1.0, -1.5], &Default::default())?;
    let options = SlidingModeOptions::new(sample_period, ReachingLaw::constant_rate(0.05)?)
        .with_switching(SwitchingFunction::unit_vector(0.0)?);
    let design = design_regulator(&sys, &surface, &options)?;
    let x0 = Vector4::new(0.05, 0.0, 0.0, 0.0);
    let c = vs_design::dense::to_static::<2, 4>("C", surface.c())?;
    let s0 = c * x0;
    let k_max = design.switching_gain().at(x0.norm());
    let band = 3.0 * k_max * sample_period;
    let reaching_time_bound = design.reaching_time_bound(s0.as_slice()) + sample_period;
    let mut sim = ClosedLoop::builder_from_state_space(&sys, h, design.controller::<4, 2>()?)?
        .initial_state(x0)
        .build()?;
    let trace = sim.run(&RunOptions::new(horizon))?;
    let (reaching_time, max_abs_s_after_reaching, final_state_norm, peak_abs_u) =
        summarise(&trace, 4, 2, band)?;
    Ok(ExampleRun {
        reaching_time,
        max_abs_s_after_reaching,
        final_state_norm,
        peak_abs_u,
        rms_tracking_error: None,
        reaching_time_bound,
        band,
    })
}

/// A small DC servo, `[θ, ω]` with `τ ω̇ = −ω + K_m v` (τ = 0.05 s, K_m = 20 rad/s/V), its
/// position following a reference model `θ̈_r = ω_n² (r − θ_r) − 2 ζ ω_n θ̇_r` (ω_n = 8 rad/s,
/// ζ = 0.9) driven by `r = sin(2 t)`, on the integral sliding surface with nominal poles
/// −10, −12 and a boundary layer as wide as the sampling band, a matched load of −0.5 V from t = 2 s (bounded by 0.6 V), 5 s.
pub(crate) fn tracking() -> Result<ExampleRun, Box<dyn Error>> {
    let (tau, gain) = (0.05, 20.0);
    let sys = StateSpace::from_pair(
        from_rows("A", &[&[0.0, 1.0], &[0.0, -1.0 / tau]])?,
        from_rows("B", &[&[0.0], &[gain / tau]])?,
    )?;
    let (wn, zeta) = (8.0, 0.9);
    let reference_model = StateSpace::from_pair(
        from_rows("A_r", &[&[0.0, 1.0], &[-wn * wn, -2.0 * zeta * wn]])?,
        from_rows("B_r", &[&[0.0], &[wn * wn]])?,
    )?;
    let (h, sample_period, horizon) = (2.5e-4, 1e-3, 5.0);
    let surface = IntegralSurfaceDesign::from_poles(&sys, &[-10.0, -12.0], &Default::default())?;
    let direction = sys.b().to_owned();
    let uncertainty = MatchedUncertainty::from_disturbance(&sys, direction.as_ref(), 0.6)?;
    let options = SlidingModeOptions::new(sample_period, ReachingLaw::constant_rate(0.2)?)
        .with_uncertainty(uncertainty);
    // A boundary layer as wide as the sampling band: the sign law's ripple of
    // ±k (G B)⁻¹ at every sample would shake the speed by K_m k T_c / τ.
    // G = B⁺, so G B = I and ‖G B‖ = 1: k = η + β.
    let k_max = options.reaching.rate() + uncertainty.offset();
    let band = 3.0 * k_max * sample_period;
    let options = options.with_switching(SwitchingFunction::boundary_layer(band)?);
    let design = design_integral_tracker(&sys, &reference_model, &surface, &options)?;
    let b_column = Vector2::new(direction[(0, 0)], direction[(1, 0)]);
    let mut sim = ClosedLoop::builder_from_state_space(&sys, h, design.controller::<2, 1, 1>()?)?
        .reference_model(
            ExactZoh::<2, 1, 2>::from_state_space("reference", &reference_model, h)?,
            Vector2::zeros(),
            [Signal::sine(1.0, 2.0, 0.0)?],
        )
        .disturbance(LoadDisturbance::new(
            b_column,
            Signal::step(2.0, 0.0, -0.5)?,
        )?)
        .build()?;
    let trace = sim.run(&RunOptions::new(horizon))?;
    let (reaching_time, max_abs_s_after_reaching, _, peak_abs_u) = summarise(&trace, 2, 1, band)?;
    let t = trace.column("t")?;
    let error: Vec<f64> = trace
        .column("xm1")?
        .iter()
        .zip(trace.column("xp1")?)
        .map(|(r, y)| r - y)
        .collect();
    let rms = tracking_metrics(t, &error)?.rms;
    let last = |name: &str| -> Result<f64, Box<dyn Error>> {
        Ok(trace.column(name)?.last().copied().unwrap_or(f64::NAN))
    };
    let final_error = Vector2::new(last("xm1")? - last("xp1")?, last("xm2")? - last("xp2")?);
    Ok(ExampleRun {
        reaching_time,
        max_abs_s_after_reaching,
        final_state_norm: final_error.norm(),
        peak_abs_u,
        rms_tracking_error: Some(rms),
        reaching_time_bound: design.reaching_time_bound(&[0.0]) + sample_period,
        band,
    })
}
