//! The run behind the example `super_twisting`, shared with the integration test
//! `tests/it/examples.rs` and the accuracy tests of `tests/it/higher_order.rs`.
//!
//! Plant: the double integrator `ẍ = u + d(t)`, `d = 0.5 sin t + 0.3`, so the
//! perturbation's derivative is bounded by `|ḋ| = |0.5 cos t| ≤ L = 0.5`. Surface
//! `s = ẋ + 2 x` (C = [2 1], C B = 1, sliding pole −2), from x = 1, ẋ = 0 (s(0) = 2), 5 s.
//! Super-twisting with the gains designed from L by the quadratic Lyapunov condition
//! (k2 = 1.2 L = 0.6, k1 = 2 √(1.2 L) ≈ 1.549), certified at design time, sampled at the
//! given period, explicit or implicit. The plant is stepped exactly (zero-order hold) at a
//! tenth of the period, the disturbance held over each step.

use std::error::Error;

use nalgebra::{SVector, Vector2};
use vs_control::higher_order::{
    Discretisation, GainCondition, SuperTwistingGains, SuperTwistingOptions,
    SuperTwistingRegulator, convergence_time_bound,
};
use vs_control::sliding_mode::SwitchingMatrix;
use vs_design::StateSpace;
use vs_design::dense::from_rows;
use vs_sim::closed_loop::{ClosedLoop, RunOptions};
use vs_sim::signals::{LoadDisturbance, Signal};

/// The Lipschitz bound of ḋ.
pub(crate) const LIPSCHITZ_BOUND: f64 = 0.5;
/// The horizon (s).
pub(crate) const HORIZON: f64 = 5.0;

/// d(t).
pub(crate) fn disturbance(t: f64) -> f64 {
    0.5 * t.sin() + 0.3
}

/// What one run measured, and the bounds its design states.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SuperTwistingRun {
    /// The sample period τ.
    pub(crate) period: f64,
    /// First recorded instant with |s| ≤ `band`, after which |s| stays ≤ `band` (s).
    pub(crate) reaching_time: f64,
    /// max |s| from the reaching time on.
    pub(crate) max_abs_s_after_reaching: f64,
    /// max |ṡ| from the reaching time on, `ṡ = u + d + 2 ẋ` at the recorded instants.
    pub(crate) max_abs_sdot_after_reaching: f64,
    /// max |u|.
    pub(crate) peak_abs_u: f64,
    /// The band that defines reaching: `(k1² + k2 + L) τ²`, the O(τ²) scale of real
    /// 2-sliding (see `docs/derivations/higher-order.md`, eq. (A.1)).
    pub(crate) band: f64,
    /// The convergence-time bound (ST.8) from s(0) = 2, w(0) = v(0) + d(0) = 0.3.
    pub(crate) convergence_time_bound: f64,
    /// The recorded instants, |s|, |ṡ| and u, for the tests.
    pub(crate) time: Vec<f64>,
    /// s at the recorded instants.
    pub(crate) s: Vec<f64>,
    /// ṡ at the recorded instants.
    pub(crate) sdot: Vec<f64>,
    /// u at the recorded instants.
    pub(crate) u: Vec<f64>,
}

impl SuperTwistingRun {
    /// The metrics as one line of JSON.
    pub(crate) fn json(&self) -> String {
        format!(
            "{{\"reaching_time\":{},\"max_abs_s_after_reaching\":{:e},\"max_abs_sdot_after_reaching\":{:e},\"peak_abs_u\":{}}}",
            self.reaching_time,
            self.max_abs_s_after_reaching,
            self.max_abs_sdot_after_reaching,
            self.peak_abs_u
        )
    }

    /// max |s| and max |ṡ| over `t ≥ from`.
    pub(crate) fn max_after(&self, from: f64) -> (f64, f64) {
        self.time
            .iter()
            .zip(self.s.iter().zip(&self.sdot))
            .filter(|(t, _)| **t >= from)
            .fold((0.0_f64, 0.0_f64), |(ms, md), (_, (s, d))| {
                (ms.max(s.abs()), md.max(d.abs()))
            })
    }
}

/// The double integrator with both states measured.
pub(crate) fn double_integrator() -> Result<StateSpace, Box<dyn Error>> {
    let sys = StateSpace::from_pair(
        from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]])?,
        from_rows("B", &[&[0.0], &[1.0]])?,
    )?;
    Ok(sys.with_output(faer::Mat::identity(2, 2), faer::Mat::zeros(2, 1))?)
}

/// The gains of the example: designed from L by the quadratic Lyapunov condition.
pub(crate) fn gains() -> Result<SuperTwistingGains, Box<dyn Error>> {
    Ok(SuperTwistingGains::from_lipschitz_bound(
        LIPSCHITZ_BOUND,
        GainCondition::QuadraticLyapunov,
    )?)
}

/// One run at `period`, explicit or implicit, over [`HORIZON`], every step recorded.
pub(crate) fn run(
    period: f64,
    discretisation: Discretisation,
) -> Result<SuperTwistingRun, Box<dyn Error>> {
    run_for(period, discretisation, HORIZON, 1)
}

/// One run over `horizon`, recording every `decimation`-th step (10: once per sample).
pub(crate) fn run_for(
    period: f64,
    discretisation: Discretisation,
    horizon: f64,
    decimation: usize,
) -> Result<SuperTwistingRun, Box<dyn Error>> {
    let sys = double_integrator()?;
    let surface = SwitchingMatrix::new(&sys, from_rows("C", &[&[2.0, 1.0]])?.as_ref())?;
    let gains = gains()?;
    let options = SuperTwistingOptions::new(period, gains)
        .with_discretisation(discretisation)
        .certified_for(LIPSCHITZ_BOUND, GainCondition::QuadraticLyapunov);
    let controller = SuperTwistingRegulator::<2, 1>::new(&sys, &surface, &options)?;
    let step = period / 10.0;
    let mut sim = ClosedLoop::builder_from_state_space(&sys, step, controller)?
        .initial_state(Vector2::new(1.0, 0.0))
        .disturbance(LoadDisturbance::new(
            SVector::<f64, 2>::new(0.0, 1.0),
            Signal::from_fn(disturbance),
        )?)
        .build()?;
    let result = sim.run_result(&RunOptions::new(horizon).with_decimation(decimation))?;
    let time = result.time.clone();
    let s = result
        .diagnostics
        .column("S1")
        .ok_or("no S1 diagnostic")?
        .to_vec();
    let u = result.actuator_outputs.channel(0).ok_or("no u1")?;
    let xdot = result.plant_states.channel(1).ok_or("no xp2")?;
    let sdot: Vec<f64> = time
        .iter()
        .zip(u.iter().zip(&xdot))
        .map(|(&t, (&u, &v))| u + disturbance(t) + 2.0 * v)
        .collect();
    let band = (gains.k1() * gains.k1() + gains.k2() + LIPSCHITZ_BOUND) * period * period;
    // The last instant outside the band; reaching is the next one.
    let reached = s.iter().rposition(|v| v.abs() > band).map_or(0, |k| k + 1);
    let reaching_time = time.get(reached).copied().unwrap_or(f64::INFINITY);
    let after = |series: &[f64]| {
        series
            .iter()
            .skip(reached)
            .fold(0.0_f64, |m, v| m.max(v.abs()))
    };
    let s0 = 2.0;
    let w0 = disturbance(0.0);
    Ok(SuperTwistingRun {
        period,
        reaching_time,
        max_abs_s_after_reaching: after(&s),
        max_abs_sdot_after_reaching: after(&sdot),
        peak_abs_u: u.iter().fold(0.0_f64, |m, v| m.max(v.abs())),
        band,
        convergence_time_bound: convergence_time_bound(&gains, LIPSCHITZ_BOUND, s0, w0)
            .unwrap_or(f64::INFINITY),
        time,
        s,
        sdot,
        u,
    })
}
