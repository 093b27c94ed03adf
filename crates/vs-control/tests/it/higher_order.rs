//! The higher-order laws against what theory predicts, not against their own output:
//!
//! - accuracy orders of real 2-sliding under sampling at τ (Levant 1993): |s| = O(τ²),
//!   |ṡ| = O(τ), fitted as log-log slopes over τ from 1 ms to 16 ms;
//! - finite-time convergence no later than the quadratic Lyapunov bound (ST.8);
//! - no discretisation chattering of the implicit laws at a period where the explicit ones
//!   chatter, measured against the total variation of the ideal sliding-mode control,
//!   computed in closed form from d(t);
//! - Gao's band (G.3) on the exactly sampled plant;
//! - the refusals of `docs/errors.md`.

use crate::super_twisting;

use nalgebra::{SVector, Vector2};
use vs_control::ControlError;
use vs_control::higher_order::{
    Discretisation, GainCondition, GaoReachingLaw, GaoRegulator, QuasiContinuous,
    RobustExactDifferentiator, SignLawOptions, SignLawRegulator, SlidingLaw, SuperTwisting,
    SuperTwistingGains, SuperTwistingOptions, SuperTwistingRegulator, Twisting, TwistingBounds,
    convergence_time_bound,
};
use vs_control::sliding_mode::SwitchingMatrix;
use vs_design::dense::from_rows;
use vs_sim::closed_loop::{ClosedLoop, RunOptions};

/// The periods of the sweeps: 1 ms to 16 ms, a factor 16 (more than a decade).
const PERIODS: [f64; 5] = [1e-3, 2e-3, 4e-3, 8e-3, 1.6e-2];

/// The least-squares slope of log y against log x.
fn log_log_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// Slopes of max |s| and max |ṡ| at the samples over t ∈ [5 s, 20 s]: every run has
/// reached by then (the bound (ST.8) is below 5 s, checked in
/// `finite_time_convergence_…`), and 15 s let ḋ = 0.5 cos t sweep its whole range, so each
/// maximum is taken over the worst perturbation slope |ḋ| = L.
fn accuracy_slopes(discretisation: Discretisation) -> (f64, f64, Vec<(f64, f64)>) {
    let maxima: Vec<(f64, f64)> = PERIODS
        .iter()
        .map(|&p| {
            super_twisting::run_for(p, discretisation, 20.0, 10)
                .unwrap()
                .max_after(5.0)
        })
        .collect();
    let s: Vec<f64> = maxima.iter().map(|m| m.0).collect();
    let sdot: Vec<f64> = maxima.iter().map(|m| m.1).collect();
    (
        log_log_slope(&PERIODS, &s),
        log_log_slope(&PERIODS, &sdot),
        maxima,
    )
}

/// Tolerance on a fitted order. The O(τ^p) laws are asymptotic and a maximum over a finite
/// window of a sampled attractor varies with the phase of the samples by a bounded factor;
/// a factor of up to 1.3 on single points moves a 5-point fit over ln 16 by at most
/// ≈ 2 ln 1.3 / ln 16 ≈ 0.19, so 0.25 is allowed.
const ORDER_TOLERANCE: f64 = 0.25;

#[test]
fn explicit_super_twisting_keeps_s_of_order_tau_squared_and_sdot_of_order_tau() {
    let (slope_s, slope_sdot, maxima) = accuracy_slopes(Discretisation::Explicit);
    eprintln!("explicit: slope |s| {slope_s:.3}, slope |ṡ| {slope_sdot:.3}, {maxima:?}");
    assert!(
        (slope_s - 2.0).abs() <= ORDER_TOLERANCE,
        "{slope_s} {maxima:?}"
    );
    assert!(
        (slope_sdot - 1.0).abs() <= ORDER_TOLERANCE,
        "{slope_sdot} {maxima:?}"
    );
}

#[test]
fn implicit_super_twisting_keeps_s_of_order_tau_squared_and_sdot_of_order_tau() {
    let (slope_s, slope_sdot, maxima) = accuracy_slopes(Discretisation::Implicit);
    eprintln!("implicit: slope |s| {slope_s:.3}, slope |ṡ| {slope_sdot:.3}, {maxima:?}");
    // (D.4): on the branch y = 0, S_{k+1} = τ (ρ̄_k − ρ̄_{k−1}) and |ρ̄_k − ρ̄_{k−1}| ≤ L τ, so
    // |S| ≤ L τ² at the samples, up to the O(τ³) change of the held u_eq's drift (1 %).
    for (&tau, &(s, _)) in PERIODS.iter().zip(&maxima) {
        let bound = super_twisting::LIPSCHITZ_BOUND * tau * tau;
        assert!(s <= 1.01 * bound, "τ = {tau}: {s} > {bound}");
    }
    assert!(
        (slope_s - 2.0).abs() <= ORDER_TOLERANCE,
        "{slope_s} {maxima:?}"
    );
    assert!(
        (slope_sdot - 1.0).abs() <= ORDER_TOLERANCE,
        "{slope_sdot} {maxima:?}"
    );
}

/// Threshold below which S counts as converged at τ = 2·10⁻⁴: about 30 times the O(τ²)
/// band `(k1² + k2 + L) τ²` of the sampled law.
const CONVERGED: f64 = 1e-5;

/// Runs the law alone on `Ṡ = r + ρ(t)` at τ = 2·10⁻⁴, substeps of τ/5 (ρ exact for a
/// piecewise-constant ρ̇), with `ρ̇` given as a function of (t, S) bounded by L, until
/// `horizon`; returns the last time |S| > [`CONVERGED`] and the final S.
fn convergence_time(
    law: &mut SuperTwisting<1>,
    s0: f64,
    rho0: f64,
    rho_dot: &dyn Fn(f64, f64) -> f64,
    horizon: f64,
) -> (f64, f64) {
    let tau = law.sample_period();
    let h = tau / 5.0;
    let (mut s, mut rho, mut t) = (s0, rho0, 0.0);
    let mut last_outside = 0.0;
    while t < horizon {
        let r = law.rate(&SVector::<f64, 1>::new(s))[0];
        for _ in 0..5 {
            let slope = rho_dot(t, s);
            s += h * (r + rho + 0.5 * h * slope);
            rho += h * slope;
            t += h;
        }
        if s.abs() > CONVERGED {
            last_outside = t;
        }
    }
    (last_outside, s)
}

#[test]
fn finite_time_convergence_within_the_lyapunov_bound() {
    // Every run lasts past its bound (ST.8): S must have entered the converged band before
    // the bound and be inside it at the end.
    let l = 0.5;
    for condition in [GainCondition::QuadraticLyapunov, GainCondition::Levant] {
        let gains = SuperTwistingGains::from_lipschitz_bound(l, condition).unwrap();
        let options = SuperTwistingOptions::new(2e-4, gains);
        let perturbations: [&dyn Fn(f64, f64) -> f64; 5] = [
            &|t, _| 0.5 * t.cos(),
            &|_, _| l,
            &|_, _| -l,
            &|_, s| l * s.signum(),
            &|_, s| -l * s.signum(),
        ];
        for (s0, rho0) in [(2.0, 0.3), (-5.0, 1.0), (0.1, -1.0)] {
            // Both conditions' designed gains pass (ST.4), so (ST.8) applies to both.
            let bound = convergence_time_bound(&gains, l, s0, rho0).unwrap();
            let mut worst = 0.0_f64;
            for rho_dot in perturbations {
                let mut law = SuperTwisting::<1>::new(&options).unwrap();
                let (t, last) = convergence_time(&mut law, s0, rho0, rho_dot, 1.05 * bound + 1.0);
                assert!(t <= bound, "{condition:?} s0 {s0}: {t} > {bound}");
                assert!(
                    last.abs() <= CONVERGED,
                    "{condition:?} s0 {s0}: S(end) = {last}"
                );
                worst = worst.max(t);
            }
            eprintln!(
                "{condition:?} s0 {s0} rho0 {rho0}: slowest convergence {worst:.3} s, bound {bound:.3} s"
            );
        }
    }
}

/// The high-frequency part of u at the samples after `from`: `max_k |u_{k+1} − 2 u_k + u_{k−1}|`.
/// A smooth control changes its second difference by `τ² max |ü|`; a zig-zag by O(τ) or more.
fn second_difference(run: &super_twisting::SuperTwistingRun, from: f64) -> f64 {
    let samples: Vec<f64> = run
        .u
        .iter()
        .zip(&run.time)
        .step_by(10)
        .filter(|(_, t)| **t >= from)
        .map(|(u, _)| *u)
        .collect();
    samples
        .windows(3)
        .fold(0.0_f64, |m, w| m.max((w[2] - 2.0 * w[1] + w[0]).abs()))
}

#[test]
fn implicit_super_twisting_does_not_chatter_where_the_explicit_one_does() {
    // On s ≡ 0 the ideal control is u* = −2 ẋ − d(t) = 4 x − d(t) (ẋ = −2 x), so
    // ü* = 16 x − d̈, of size at most 0.5 + 16 |x| ≤ 0.5 + 0.1 for t ≥ 3 s (|x| < 5·10⁻³
    // there, from x(0) = 1 and pole −2 after reaching): a control without discretisation
    // chattering has |Δ²u| ≤ τ² (0.5 + 0.1) at the samples.
    let period = 0.05;
    let smooth = period * period * (0.5 + 0.1);
    let explicit = super_twisting::run(period, Discretisation::Explicit).unwrap();
    let implicit = super_twisting::run(period, Discretisation::Implicit).unwrap();
    let hf_explicit = second_difference(&explicit, 3.0);
    let hf_implicit = second_difference(&implicit, 3.0);
    assert!(hf_implicit <= smooth, "{hf_implicit} > {smooth}");
    assert!(
        hf_explicit >= 10.0 * smooth,
        "{hf_explicit} < 10 × {smooth}"
    );
}

/// The total variation of u per second over t ∈ [from, end].
fn variation_per_second(time: &[f64], u: &[f64], from: f64) -> f64 {
    let start = time.iter().position(|&t| t >= from).unwrap();
    let tv: f64 = u[start..].windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    tv / (time[time.len() - 1] - time[start])
}

#[test]
fn implicit_sign_law_does_not_chatter_on_the_nominal_plant() {
    // ẍ = u, s = ẋ + 2x, k = 3, τ = 0.05: the explicit sign law switches ±k about u_eq at
    // every sample after reaching; the implicit one settles on s ≈ 0 with u ≈ u_eq.
    let sys = super_twisting::double_integrator().unwrap();
    let surface =
        SwitchingMatrix::new(&sys, from_rows("C", &[&[2.0, 1.0]]).unwrap().as_ref()).unwrap();
    let period = 0.05;
    let mut results = Vec::new();
    for discretisation in [Discretisation::Explicit, Discretisation::Implicit] {
        let options = SignLawOptions::new(period, 3.0).with_discretisation(discretisation);
        let controller = SignLawRegulator::<2, 1>::new(&sys, &surface, &options).unwrap();
        let mut sim = ClosedLoop::builder_from_state_space(&sys, period / 10.0, controller)
            .unwrap()
            .initial_state(Vector2::new(1.0, 0.0))
            .build()
            .unwrap();
        let r = sim.run_result(&RunOptions::new(5.0)).unwrap();
        let u = r.actuator_outputs.channel(0).unwrap();
        let s = r.diagnostics.column("S1").unwrap().to_vec();
        let x = r.plant_states.channel(0).unwrap();
        let tail = x.len() * 3 / 5;
        let max_x = x[tail..].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        results.push((variation_per_second(&r.time, &u, 3.0), s, max_x));
    }
    let (tv_explicit, _, _) = &results[0];
    let (tv_implicit, s_implicit, _) = &results[1];
    // Explicit: |Δu| = 2k = 6 at each of the 20 samples per second (minus u_eq's motion).
    assert!(*tv_explicit > 100.0, "{tv_explicit}");
    // Implicit: u ≈ u_eq = 4x, whose variation per second after 3 s is below 8 |x(3)| < 1e-2.
    assert!(*tv_implicit < 1e-2, "{tv_implicit}");
    let tail = s_implicit.len() * 3 / 5;
    // After reaching, S_{k+1} = τ (ρ_k − ρ̂_k): the sampling drift ρ_k ≈ τ ẍ_k of the held
    // u_eq minus its estimate of the period before, ≈ τ³ |x⃛| = 8 τ³ |x| on the sliding
    // motion; with a factor 2, |S| ≤ 16 τ³ max |x| over the tail.
    let worst = s_implicit[tail..]
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let bound = 16.0 * period.powi(3) * results[1].2;
    assert!(worst <= bound, "{worst} > {bound}");
}

#[test]
fn gao_law_stays_in_its_predicted_band() {
    // On the exactly sampled nominal plant (G.1) holds exactly, so after the first sample
    // inside Δ = ε T/(1 − q T), |S_k| ≤ Δ at every later sample.
    let sys = super_twisting::double_integrator().unwrap();
    let surface =
        SwitchingMatrix::new(&sys, from_rows("C", &[&[2.0, 1.0]]).unwrap().as_ref()).unwrap();
    let (period, law) = (0.02, GaoReachingLaw::new(1.0, 4.0).unwrap());
    let controller = GaoRegulator::<2, 1>::new(&sys, &surface, law, period).unwrap();
    let band = controller.band();
    let mut sim = ClosedLoop::builder_from_state_space(&sys, period, controller)
        .unwrap()
        .initial_state(Vector2::new(1.0, 0.0))
        .build()
        .unwrap();
    let r = sim.run_result(&RunOptions::new(6.0)).unwrap();
    let s = r.diagnostics.column("S1").unwrap();
    let first = s.iter().position(|v| v.abs() <= band).unwrap();
    assert!(first > 0);
    assert!(s[..first].windows(2).all(|w| w[1].abs() < w[0].abs()));
    assert!(
        s[first..].iter().all(|v| v.abs() <= band * (1.0 + 1e-9)),
        "{band}"
    );
    // The band against the simulated one: inside Δ, (G.1) settles on its symmetric 2-cycle
    // S* = −((1 − qT) S* − εT), i.e. |S*| = εT/(2 − qT) (a fixed point of the map composed
    // twice, attracting since |1 − qT| < 1, by (1 − qT)² every two samples, 2·10⁻⁸ over the
    // first 5 s); the last second of the run must sit on it to 10⁻⁶. So
    // Δ = εT/(1 − qT) bounds the band with the factor (2 − qT)/(1 − qT) to spare.
    let (epsilon, q) = (law.rate(), law.decay());
    let cycle = epsilon * period / (2.0 - q * period);
    let tail = s.len() - (1.0 / period) as usize;
    for v in &s[tail..] {
        assert!((v.abs() - cycle).abs() <= 1e-6 * cycle, "{v} vs {cycle}");
    }
    assert!(cycle < band);
}

#[test]
fn gao_channels_stay_in_their_own_bands() {
    // Two double integrators (n = 4, m = 2), s_i = ẋ_i + 2 x_i, each channel with its own
    // (ε_i, q_i): on the exactly sampled plant each S_i follows its own (G.1), so it enters
    // its own band Δ_i = ε_i T/(1 − q_i T), stays there, and ends on its own 2-cycle
    // |S_i*| = ε_i T/(2 − q_i T); the narrow channel's band is below the wide one's cycle,
    // so a shared law would fail one of the checks.
    let sys = vs_design::StateSpace::from_pair(
        from_rows(
            "A",
            &[
                &[0.0, 1.0, 0.0, 0.0],
                &[0.0, 0.0, 0.0, 0.0],
                &[0.0, 0.0, 0.0, 1.0],
                &[0.0, 0.0, 0.0, 0.0],
            ],
        )
        .unwrap(),
        from_rows("B", &[&[0.0, 0.0], &[1.0, 0.0], &[0.0, 0.0], &[0.0, 1.0]]).unwrap(),
    )
    .unwrap()
    .with_output(faer::Mat::identity(4, 4), faer::Mat::zeros(4, 2))
    .unwrap();
    let surface = SwitchingMatrix::new(
        &sys,
        from_rows("C", &[&[2.0, 1.0, 0.0, 0.0], &[0.0, 0.0, 2.0, 1.0]])
            .unwrap()
            .as_ref(),
    )
    .unwrap();
    let period = 0.02;
    let laws = [
        GaoReachingLaw::new(0.2, 4.0).unwrap(),
        GaoReachingLaw::new(3.0, 10.0).unwrap(),
    ];
    let controller =
        GaoRegulator::<4, 2>::with_channel_laws(&sys, &surface, &laws, period).unwrap();
    let bands = [
        controller.channel_band(0).unwrap(),
        controller.channel_band(1).unwrap(),
    ];
    assert_eq!(controller.channel_band(2), None);
    assert_eq!(controller.band(), bands[0].max(bands[1]));
    let cycles: Vec<f64> = laws
        .iter()
        .map(|l| l.rate() * period / (2.0 - l.decay() * period))
        .collect();
    assert!(bands[0] < cycles[1]);
    let mut sim = ClosedLoop::builder_from_state_space(&sys, period, controller)
        .unwrap()
        .initial_state(SVector::<f64, 4>::new(1.0, 0.0, -0.5, 0.0))
        .build()
        .unwrap();
    let r = sim.run_result(&RunOptions::new(8.0)).unwrap();
    for i in 0..2 {
        let s = r.diagnostics.column(&format!("S{}", i + 1)).unwrap();
        let first = s.iter().position(|v| v.abs() <= bands[i]).unwrap();
        assert!(first > 0);
        assert!(
            s[first..]
                .iter()
                .all(|v| v.abs() <= bands[i] * (1.0 + 1e-9))
        );
        let tail = s.len() - (1.0 / period) as usize;
        for v in &s[tail..] {
            assert!(
                (v.abs() - cycles[i]).abs() <= 1e-6 * cycles[i],
                "channel {i}: {v}"
            );
        }
    }
    assert!(matches!(
        GaoRegulator::<4, 2>::with_channel_laws(
            &sys,
            &surface,
            &[laws[0], GaoReachingLaw::new(1.0, 60.0).unwrap()],
            period
        ),
        Err(ControlError::Channel { channel: 1, source })
            if matches!(*source, ControlError::InvalidParameter { name: "gao decay × sample_period", .. })
    ));
}

#[test]
fn refusals_are_typed() {
    let sys = super_twisting::double_integrator().unwrap();
    let surface =
        SwitchingMatrix::new(&sys, from_rows("C", &[&[2.0, 1.0]]).unwrap().as_ref()).unwrap();
    let recommended = SuperTwistingGains::recommended(0.5).unwrap();
    let options = SuperTwistingOptions::new(0.01, recommended)
        .certified_for(0.5, GainCondition::QuadraticLyapunov);
    let err = SuperTwistingRegulator::<2, 1>::new(&sys, &surface, &options).unwrap_err();
    match err {
        ControlError::SuperTwistingGainsTooLow {
            condition,
            required_k1,
            ..
        } => {
            assert_eq!(condition, "quadratic Lyapunov");
            // (ST.4) at k2 = 1.1 L = 0.55: k1 > 2 √(0.55 − √(0.55² − 0.25)).
            let expected = 2.0 * (0.55 - (0.55_f64 * 0.55 - 0.25).sqrt()).sqrt();
            assert!((required_k1 - expected).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    let options = SuperTwistingOptions::new(0.0, recommended);
    assert!(matches!(
        SuperTwistingRegulator::<2, 1>::new(&sys, &surface, &options),
        Err(ControlError::InvalidParameter {
            name: "sample_period",
            ..
        })
    ));
    assert!(matches!(
        SignLawRegulator::<2, 1>::new(&sys, &surface, &SignLawOptions::new(0.01, -1.0)),
        Err(ControlError::InvalidParameter { name: "gain", .. })
    ));
    assert!(matches!(
        SuperTwistingRegulator::<3, 1>::new(
            &sys,
            &surface,
            &SuperTwistingOptions::new(0.01, recommended)
        ),
        Err(ControlError::Design(_))
    ));
    assert!(matches!(
        SignLawOptions::new(f64::NAN, 1.0).validate(),
        Err(ControlError::InvalidParameter {
            name: "sample_period",
            ..
        })
    ));
    // A surface checked against this plant, reused with another whose C B = 2 − 2 = 0.
    let other = vs_design::StateSpace::from_pair(
        from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]]).unwrap(),
        from_rows("B", &[&[1.0], &[-2.0]]).unwrap(),
    )
    .unwrap();
    assert!(matches!(
        SuperTwistingRegulator::<2, 1>::new(
            &other,
            &surface,
            &SuperTwistingOptions::new(0.01, recommended)
        ),
        Err(ControlError::SingularSurfaceInput { what: "C B", .. })
    ));
    let law = GaoReachingLaw::new(1.0, 4.0).unwrap();
    assert!(matches!(
        law.check_period(0.0),
        Err(ControlError::InvalidParameter {
            name: "sample_period",
            ..
        })
    ));
    assert!(matches!(
        GaoRegulator::<2, 1>::new(&sys, &surface, law, 0.25),
        Err(ControlError::InvalidParameter {
            name: "gao decay × sample_period",
            ..
        })
    ));
    for (result, expected) in [
        (QuasiContinuous::<2>::new(0.0, 0.01), "alpha"),
        (QuasiContinuous::<2>::new(1.0, -0.01), "sample_period"),
    ] {
        assert!(
            matches!(result, Err(ControlError::InvalidParameter { name, .. }) if name == expected),
            "{expected}"
        );
    }
    assert!(matches!(
        QuasiContinuous::<0>::with_parameters(1.0, [], 0.01),
        Err(ControlError::InvalidParameter {
            name: "quasi-continuous order",
            ..
        })
    ));
    assert!(matches!(
        RobustExactDifferentiator::<7>::new(1.0, 0.01, [0.0; 7]),
        Err(ControlError::InvalidParameter {
            name: "differentiator order",
            ..
        })
    ));
    for (result, expected) in [
        (
            RobustExactDifferentiator::<2>::new(0.0, 0.01, [0.0; 2]),
            "lipschitz_bound",
        ),
        (
            RobustExactDifferentiator::<2>::new(1.0, f64::INFINITY, [0.0; 2]),
            "sample_period",
        ),
        (
            RobustExactDifferentiator::<2>::new(1.0, 0.01, [f64::NAN, 0.0]),
            "initial state",
        ),
        (
            RobustExactDifferentiator::<2>::with_coefficients([1.0, -1.0], 1.0, 0.01, [0.0; 2]),
            "differentiator coefficient",
        ),
    ] {
        assert!(
            matches!(result, Err(ControlError::InvalidParameter { name, .. }) if name == expected),
            "{expected}"
        );
    }
    assert!(matches!(
        SuperTwistingGains::from_lipschitz_bound(f64::NAN, GainCondition::Levant),
        Err(ControlError::InvalidParameter {
            name: "lipschitz_bound",
            ..
        })
    ));
}

#[test]
fn diagnostics_are_named_per_channel() {
    // A two-input plant (two double integrators), S = [ẋ1 + 2x1, ẋ2 + 3x2].
    let sys = vs_design::StateSpace::from_pair(
        from_rows(
            "A",
            &[
                &[0.0, 1.0, 0.0, 0.0],
                &[0.0; 4],
                &[0.0, 0.0, 0.0, 1.0],
                &[0.0; 4],
            ],
        )
        .unwrap(),
        from_rows("B", &[&[0.0, 0.0], &[1.0, 0.0], &[0.0, 0.0], &[0.0, 1.0]]).unwrap(),
    )
    .unwrap();
    let surface = SwitchingMatrix::new(
        &sys,
        from_rows("C", &[&[2.0, 1.0, 0.0, 0.0], &[0.0, 0.0, 3.0, 1.0]])
            .unwrap()
            .as_ref(),
    )
    .unwrap();
    let gains = SuperTwistingGains::from_lipschitz_bound(1.0, GainCondition::Levant).unwrap();
    let options = SuperTwistingOptions::new(0.01, gains).certified_for(1.0, GainCondition::Levant);
    let mut c = SuperTwistingRegulator::<4, 2>::new(&sys, &surface, &options).unwrap();
    use vs_control::Controller;
    assert_eq!(
        c.diagnostic_names(),
        ["S1", "S2", "r1", "r2", "v1", "v2", "rho_hat1", "rho_hat2"]
    );
    let x = SVector::<f64, 4>::new(1.0, 0.0, -1.0, 0.0);
    let u = c.control(&x);
    // S = (2, −3); u = u_eq + r, u_eq = (0, 0) at ẋ = 0, r_i = −k1 √|S_i| sgn S_i.
    assert!((u[0] + gains.k1() * 2f64.sqrt()).abs() < 1e-12);
    assert!((u[1] - gains.k1() * 3f64.sqrt()).abs() < 1e-12);
    let mut out = [0.0; 8];
    c.diagnostics(&mut out);
    assert_eq!(&out[..2], &[2.0, -3.0]);
    assert!((out[4] + 0.01 * gains.k2()).abs() < 1e-15);
}

/// Max |z_j − f^{(j)}| over t ∈ [10 s, 30 s] for f = sin t (|f^{(n+1)}| ≤ L = 1), the
/// differentiator started at z = 0.
fn differentiator_errors<const D: usize>(tau: f64) -> [f64; D] {
    let mut d = RobustExactDifferentiator::<D>::new(1.0, tau, [0.0; D]).unwrap();
    let mut worst = [0.0_f64; D];
    let steps = (30.0 / tau).round() as usize;
    for k in 0..steps {
        let t = k as f64 * tau;
        let z = d.update(t.sin());
        let next = t + tau;
        if next >= 10.0 {
            for (j, (w, zj)) in worst.iter_mut().zip(z).enumerate() {
                // f^{(j)} of sin is sin(t + j π/2).
                let exact = (next + j as f64 * std::f64::consts::FRAC_PI_2).sin();
                *w = w.max((zj - exact).abs());
            }
        }
    }
    worst
}

/// The fitted orders of the differentiator's errors over τ from 2 ms to 32 ms.
fn differentiator_orders<const D: usize>() -> [f64; D] {
    let periods = [2e-3, 4e-3, 8e-3, 1.6e-2, 3.2e-2];
    let errors: Vec<[f64; D]> = periods
        .iter()
        .map(|&p| differentiator_errors::<D>(p))
        .collect();
    std::array::from_fn(|j| {
        let e: Vec<f64> = errors.iter().map(|e| e[j]).collect();
        log_log_slope(&periods, &e)
    })
}

#[test]
fn differentiator_errors_scale_as_tau_to_the_n_minus_i_plus_one() {
    // (RED.4): without noise, |z_j − f^{(j)}| = O(τ^{n−j+1}); same tolerance as above.
    fn check<const D: usize>() {
        let orders = differentiator_orders::<D>();
        eprintln!("order {}: fitted {orders:?}", D - 1);
        for (j, slope) in orders.iter().enumerate() {
            let expected = (D - j) as f64;
            assert!(
                (slope - expected).abs() <= ORDER_TOLERANCE,
                "n = {}, j = {j}: {slope}",
                D - 1
            );
        }
    }
    check::<2>();
    check::<3>();
    check::<4>();
    check::<5>();
    check::<6>();
}

/// Max |σ| over t ∈ [20 s, 30 s] for the chain `σ^{(R)} = u + 0.1 sin t` from σ(0) = 1 under
/// the sampled quasi-continuous controller, stepped exactly (ZOH) in 5 substeps per period.
fn quasi_continuous_accuracy<const R: usize>(alpha: f64, tau: f64) -> f64 {
    let law = QuasiContinuous::<R>::new(alpha, tau).unwrap();
    let mut x = [0.0_f64; R];
    x[0] = 1.0;
    let h = tau / 5.0;
    let steps = (30.0 / tau).round() as usize;
    let mut worst = 0.0_f64;
    for k in 0..steps {
        let u = law.control(&x);
        for m in 0..5 {
            let t = k as f64 * tau + m as f64 * h;
            let input = u + 0.1 * (t + 0.5 * h).sin();
            // Exact step of the chain with a constant input: x_i += Σ_{j>i} x_j h^{j−i}/(j−i)!
            // + input h^{R−i}/(R−i)!.
            let old = x;
            for (i, xi) in x.iter_mut().enumerate() {
                let mut factor = 1.0;
                let mut value = 0.0;
                for (j, xj) in old.iter().enumerate().skip(i) {
                    if j > i {
                        factor *= h / (j - i) as f64;
                    }
                    value += xj * factor;
                }
                value += input * factor * h / (R - i) as f64;
                *xi = value;
            }
        }
        if (k + 1) as f64 * tau >= 20.0 {
            worst = worst.max(x[0].abs());
        }
    }
    worst
}

#[test]
fn quasi_continuous_controllers_keep_sigma_of_order_tau_to_the_r() {
    // |σ| = O(τ^r) under sampling (Levant 2005); fitted over τ from 1 ms to 16 ms.
    fn check<const R: usize>(alpha: f64) {
        let errors: Vec<f64> = PERIODS
            .iter()
            .map(|&p| quasi_continuous_accuracy::<R>(alpha, p))
            .collect();
        let slope = log_log_slope(&PERIODS, &errors);
        eprintln!("r = {R}, α = {alpha}: fitted {slope:.3}, {errors:?}");
        assert!(
            (slope - R as f64).abs() <= ORDER_TOLERANCE,
            "r = {R}: {slope} {errors:?}"
        );
    }
    // α is the designer's choice (the source gives no formula): these values let each chain
    // converge from σ(0) = 1 before 20 s (α = 4 does not for r = 3: |σ| stays near 0.35, and
    // α ≤ 2 diverges for r = 3, 4, found by trying).
    check::<1>(1.0);
    check::<2>(2.0);
    check::<3>(10.0);
    check::<4>(10.0);
}

/// Max |σ| and |σ̇| at the samples over t ∈ [5 s, 20 s] for `σ̈ = u + d(t)` (the example's
/// d, |h| ≤ C = 0.8) under sampled twisting from σ = 1, stepped exactly in 10 substeps.
fn twisting_accuracy(tau: f64) -> (f64, f64) {
    let bounds = TwistingBounds::new(0.8, 1.0, 1.0).unwrap();
    let law = Twisting::from_bounds(&bounds, tau).unwrap();
    let (mut x, mut v) = (1.0_f64, 0.0_f64);
    let h = tau / 10.0;
    let steps = (20.0 / tau).round() as usize;
    let (mut ws, mut wd) = (0.0_f64, 0.0_f64);
    for k in 0..steps {
        let u = law.control(x, v);
        for m in 0..10 {
            let t = k as f64 * tau + m as f64 * h;
            let a = u + super_twisting::disturbance(t + 0.5 * h);
            x += h * v + 0.5 * h * h * a;
            v += h * a;
        }
        if (k + 1) as f64 * tau >= 5.0 {
            ws = ws.max(x.abs());
            wd = wd.max(v.abs());
        }
    }
    (ws, wd)
}

#[test]
fn twisting_keeps_sigma_of_order_tau_squared_and_its_rate_of_order_tau() {
    let maxima: Vec<(f64, f64)> = PERIODS.iter().map(|&p| twisting_accuracy(p)).collect();
    let s: Vec<f64> = maxima.iter().map(|m| m.0).collect();
    let d: Vec<f64> = maxima.iter().map(|m| m.1).collect();
    let (slope_s, slope_d) = (log_log_slope(&PERIODS, &s), log_log_slope(&PERIODS, &d));
    eprintln!("twisting: slope |σ| {slope_s:.3}, slope |σ̇| {slope_d:.3}, {maxima:?}");
    assert!(
        (slope_s - 2.0).abs() <= ORDER_TOLERANCE,
        "{slope_s} {maxima:?}"
    );
    assert!(
        (slope_d - 1.0).abs() <= ORDER_TOLERANCE,
        "{slope_d} {maxima:?}"
    );
}

#[test]
fn adaptive_super_twisting_finds_a_sufficient_gain_without_knowing_the_bound() {
    // The example's plant and surface, the law started at α = 0.01 (far below what d needs)
    // with ω = 2, μ = 0.01, τ = 1 ms. (AST.1): α grows while |s| > μ, so s must reach the
    // band; after that, α must stay bounded (no drift) and s near the band. Checked: s
    // enters |s| ≤ μ, α stays below 10 √L, and over the last 5 s |s| ≤ 10 μ (the source
    // bounds the neighbourhood of the band but gives no closed form: 10 μ is our margin).
    use vs_control::higher_order::{
        AdaptiveSuperTwisting, AdaptiveSuperTwistingOptions, SlidingVariableRegulator,
    };
    use vs_sim::signals::{LoadDisturbance, Signal};
    let sys = super_twisting::double_integrator().unwrap();
    let surface =
        SwitchingMatrix::new(&sys, from_rows("C", &[&[2.0, 1.0]]).unwrap().as_ref()).unwrap();
    let options = AdaptiveSuperTwistingOptions::new(1e-3, 2.0, 0.01);
    let law = AdaptiveSuperTwisting::<1>::new(&options).unwrap();
    let controller = SlidingVariableRegulator::<2, 1, _>::with_law(&sys, &surface, law).unwrap();
    let mut sim = ClosedLoop::builder_from_state_space(&sys, 1e-4, controller)
        .unwrap()
        .initial_state(Vector2::new(1.0, 0.0))
        .disturbance(
            LoadDisturbance::new(
                SVector::<f64, 2>::new(0.0, 1.0),
                Signal::from_fn(super_twisting::disturbance),
            )
            .unwrap(),
        )
        .build()
        .unwrap();
    let r = sim
        .run_result(&RunOptions::new(20.0).with_decimation(10))
        .unwrap();
    let s = r.diagnostics.column("S1").unwrap();
    let alpha = r.diagnostics.column("alpha1").unwrap();
    assert!(s.iter().any(|v| v.abs() <= 0.01));
    // α follows the perturbation's current need (ḋ = 0.5 cos t varies), so it is bounded
    // above by what the worst slope needs, not driven up by chattering: below the 10 √L
    // that dwarfs any certified design for L = 0.5.
    let peak = alpha.iter().fold(0.0_f64, |m, v| m.max(*v));
    assert!(peak <= 10.0 * 0.5_f64.sqrt(), "max α = {peak}");
    let tail = s.len() * 3 / 4;
    let worst = s[tail..].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    eprintln!(
        "adaptive: max α = {peak:.3}, α(end) = {:.3}, max |s| over the last 5 s = {worst:.3e}",
        alpha.last().unwrap()
    );
    assert!(worst <= 0.1, "{worst}");
    assert!(matches!(
        AdaptiveSuperTwisting::<1>::new(&AdaptiveSuperTwistingOptions::new(1e-3, 2.0, 0.0)),
        Err(ControlError::InvalidParameter { name: "band", .. })
    ));
}

/// Max |z_j − f^{(j)}| over t ∈ [10 s, 30 s] for f = sin t plus uniform noise in [−ε, ε]
/// (seeded), at τ = 2·10⁻⁴, small enough that the noise term dominates.
fn differentiator_noise_errors<const D: usize>(epsilon: f64) -> [f64; D] {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let tau = 2e-4;
    let mut d = RobustExactDifferentiator::<D>::new(1.0, tau, [0.0; D]).unwrap();
    let mut worst = [0.0_f64; D];
    let steps = (30.0 / tau).round() as usize;
    for k in 0..steps {
        let t = k as f64 * tau;
        let z = d.update(t.sin() + epsilon * rng.random_range(-1.0..=1.0));
        let next = t + tau;
        if next >= 10.0 {
            for (j, (w, zj)) in worst.iter_mut().zip(z).enumerate() {
                let exact = (next + j as f64 * std::f64::consts::FRAC_PI_2).sin();
                *w = w.max((zj - exact).abs());
            }
        }
    }
    worst
}

#[test]
fn differentiator_errors_scale_with_noise_as_epsilon_to_the_n_minus_i_plus_one_over_n_plus_one() {
    // (RED.4) with measurement noise |η| ≤ ε: |z_j − f^{(j)}| = O(ε^{(n−j+1)/(n+1)}), swept over
    // ε from 10⁻⁶ to 2.56·10⁻⁴ (a factor 256).
    fn check<const D: usize>() {
        let noise = [1e-6, 4e-6, 1.6e-5, 6.4e-5, 2.56e-4];
        let errors: Vec<[f64; D]> = noise
            .iter()
            .map(|&e| differentiator_noise_errors::<D>(e))
            .collect();
        let n1 = D as f64;
        for j in 0..D {
            let e: Vec<f64> = errors.iter().map(|e| e[j]).collect();
            let slope = log_log_slope(&noise, &e);
            let expected = (n1 - j as f64) / n1;
            eprintln!(
                "noise, n = {}, j = {j}: fitted {slope:.3}, expected {expected:.3}",
                D - 1
            );
            // The orders are as small as 1/4, so the tolerance is relative: 0.1 + 15 % of
            // the expected order (a flat error, slope 0, fails for every j).
            assert!(
                (slope - expected).abs() <= 0.1 + 0.15 * expected,
                "n = {}, j = {j}: {slope} {e:?}",
                D - 1
            );
        }
    }
    check::<2>();
    check::<3>();
    check::<4>();
}

#[test]
fn non_singular_terminal_law_reaches_the_origin_in_the_time_the_surface_gives() {
    // ẍ = u + d (the example's d, |d| ≤ D = 0.8), β = 1, p/q = 5/3, η = 0.5, τ = 1 ms. Once
    // s is (practically) zero at t_r, (T.3) says x reaches 0 by t_r + |x(t_r)|^{2/5}/(3/5 β^{3/5});
    // the sampled loop is allowed 10 % and 50 ms more, and "reached" means |x| ≤ 10⁻³.
    use vs_control::higher_order::{NonSingularTerminalController, TerminalExponents};
    use vs_sim::signals::{LoadDisturbance, Signal};
    let sys = super_twisting::double_integrator().unwrap();
    let e = TerminalExponents::new(5, 3).unwrap();
    let controller = NonSingularTerminalController::new(1.0, e, 0.8, 0.5, 1e-3).unwrap();
    let probe = controller;
    let mut sim = ClosedLoop::builder_from_state_space(&sys, 1e-4, controller)
        .unwrap()
        .initial_state(Vector2::new(1.0, 0.0))
        .disturbance(
            LoadDisturbance::new(
                SVector::<f64, 2>::new(0.0, 1.0),
                Signal::from_fn(super_twisting::disturbance),
            )
            .unwrap(),
        )
        .build()
        .unwrap();
    let r = sim
        .run_result(&RunOptions::new(10.0).with_decimation(10))
        .unwrap();
    let s = r.diagnostics.column("S1").unwrap();
    let x = r.plant_states.channel(0).unwrap();
    let k_r = s.iter().position(|v| v.abs() <= 1e-2).unwrap();
    let t_r = r.time[k_r];
    let bound = t_r + 1.1 * probe.time_to_origin(x[k_r]) + 0.05;
    let k_0 = x.iter().position(|v| v.abs() <= 1e-3).unwrap();
    eprintln!(
        "terminal: s reached at {t_r:.3} s, x at {:.3} s, bound {bound:.3} s",
        r.time[k_0]
    );
    assert!(r.time[k_0] <= bound, "{} > {bound}", r.time[k_0]);
    let tail = x.len() / 2;
    assert!(x[tail..].iter().all(|v| v.abs() <= 1e-3));
}

/// Max |σ| over t ∈ [10 s, 20 s] for `σ̈ = u + d(t)` (the example's d, |d| ≤ 0.8) when only
/// σ is measured: the first-order differentiator (L = α + 0.8 bounds |σ̈| since |u| ≤ α)
/// estimates σ̇ for the quasi-continuous controller of order 2 with α = 4.
fn output_feedback_accuracy(tau: f64) -> f64 {
    let alpha = 4.0;
    let law = QuasiContinuous::<2>::new(alpha, tau).unwrap();
    let mut red = RobustExactDifferentiator::<2>::new(alpha + 0.8, tau, [1.0, 0.0]).unwrap();
    let (mut x, mut v) = (1.0_f64, 0.0_f64);
    let h = tau / 10.0;
    let steps = (20.0 / tau).round() as usize;
    let mut worst = 0.0_f64;
    // The estimate of σ̇ at t_k is the differentiator's prediction from the sample before.
    let mut estimate = red.estimates();
    for k in 0..steps {
        let u = law.control(&[x, estimate[1]]);
        estimate = red.update(x);
        for m in 0..10 {
            let t = k as f64 * tau + m as f64 * h;
            let a = u + super_twisting::disturbance(t + 0.5 * h);
            x += h * v + 0.5 * h * h * a;
            v += h * a;
        }
        if (k + 1) as f64 * tau >= 10.0 {
            worst = worst.max(x.abs());
        }
    }
    worst
}

#[test]
fn output_feedback_through_the_differentiator_keeps_the_order_tau_squared() {
    // A 2-sliding controller fed by a differentiator of order r − 1 = 1 keeps |σ| = O(τ²)
    // (Levant 2003, output feedback), fitted over τ from 1 ms to 16 ms.
    let errors: Vec<f64> = PERIODS
        .iter()
        .map(|&p| output_feedback_accuracy(p))
        .collect();
    let slope = log_log_slope(&PERIODS, &errors);
    eprintln!("output feedback: fitted {slope:.3}, {errors:?}");
    assert!((slope - 2.0).abs() <= ORDER_TOLERANCE, "{slope} {errors:?}");
}

/// Found by the `sliding_laws` fuzz target: parameters whose gains `κ_j L^{(j+1)/(n+1)}`, the
/// products `τ κ_j L^{…}` or the Taylor factors `τ^n / n!` overflow were accepted, and the
/// discrete update then turned the exact estimate of a constant signal into NaN (`0 · ∞`).
/// Each is now refused; the largest parameters that do not overflow still keep a constant.
#[test]
fn differentiator_refuses_overflowing_gains_and_steps() {
    let name = |r: Result<RobustExactDifferentiator<4>, ControlError>| match r {
        Err(ControlError::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    // κ_3 L = 1e10 · 1e300 overflows.
    let r = RobustExactDifferentiator::<4>::with_coefficients([1e10; 4], 1e300, 0.01, [0.0; 4]);
    assert_eq!(name(r), "differentiator gain");
    // The gain κ_3 L is finite, τ times it is not.
    assert_eq!(
        name(RobustExactDifferentiator::<4>::new(1e300, 1e10, [0.0; 4])),
        "differentiator gain"
    );
    // τ³ / 3! ≈ 1.7e311 overflows for τ = 1e104, with a small L.
    assert_eq!(
        name(RobustExactDifferentiator::<4>::new(1e-300, 1e104, [0.0; 4])),
        "sample_period"
    );
    // Just inside: τ = 1e102 (τ³/6 ≈ 1.7e305) and L = 1e-300 keep the constant 3 exactly.
    let mut d = RobustExactDifferentiator::<4>::new(1e-300, 1e102, [3.0, 0.0, 0.0, 0.0]).unwrap();
    for _ in 0..3 {
        assert_eq!(d.update(3.0), [3.0, 0.0, 0.0, 0.0]);
    }
}

/// Found by the `sliding_laws` fuzz target: the least k1 of (ST.3) and (ST.4) was formed from
/// `L (k2 + L)` and `L²`, which underflow for tiny L (any k1 was then certified, the
/// recommended tuning included, at L = 6.27e-322) and overflow for huge L (the gains designed
/// for L = 1e200 were refused by their own condition).
#[test]
fn gain_conditions_hold_at_the_ends_of_the_range() {
    for l in [6.27e-322, 1e-200, 1e200] {
        let tuned = SuperTwistingGains::recommended(l).unwrap();
        for condition in [GainCondition::Levant, GainCondition::QuadraticLyapunov] {
            assert!(
                tuned.certify(l, condition).is_err(),
                "{condition:?}, L = {l:e}"
            );
            let designed = SuperTwistingGains::from_lipschitz_bound(l, condition).unwrap();
            assert!(
                designed.certify(l, condition).is_ok(),
                "{condition:?}, L = {l:e}"
            );
        }
    }
    // (ST.4) at L = 1e-200, k2 = 2e-200: k1 > 2 √(L² / (k2 + √(k2² − L²))) ≈ 1.04e-100.
    let low = SuperTwistingGains::new(1e-101, 2e-200).unwrap();
    assert!(
        low.certify(1e-200, GainCondition::QuadraticLyapunov)
            .is_err()
    );
    let enough = SuperTwistingGains::new(1.1e-100, 2e-200).unwrap();
    assert!(
        enough
            .certify(1e-200, GainCondition::QuadraticLyapunov)
            .is_ok()
    );
    // For L = 5e-324, 1.2 L rounds to L: no gains meet (ST.4), and the design says so.
    assert!(matches!(
        SuperTwistingGains::from_lipschitz_bound(5e-324, GainCondition::QuadraticLyapunov),
        Err(ControlError::InvalidParameter {
            name: "lipschitz_bound",
            ..
        })
    ));
}
