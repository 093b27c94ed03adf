//! The composable sliding-mode parts against independent references: the eigenvalues of the
//! closed loop under the equivalent control against the requested sliding poles (and
//! vs-design's sliding-mode analysis), the simulated reaching time of each reaching law
//! against its closed form, the unit-vector law's decrease of ‖S‖ against the margin η, and
//! the integral surface against the nominal closed loop computed with a matrix exponential.

use faer::Mat;
use nalgebra::{SVector, Vector2, Vector4};
use vs_control::sliding_mode::{
    IntegralSurfaceDesign, MatchedUncertainty, ReachingLaw, SlidingModeOptions,
    SlidingModeRegulator, SwitchingFunction, SwitchingMatrix, design_integral_regulator,
    design_regulator,
};
use vs_design::dense::{eigenvalues, from_rows, relative_spectrum_distance};
use vs_design::expm::matrix_exponential;
use vs_design::sliding::sliding_mode_analysis;
use vs_design::{Complex64, StateSpace};
use vs_sim::closed_loop::{ClosedLoop, RunOptions};
use vs_sim::elements::Passthrough;
use vs_sim::propagator::{ExactZoh, NoBlock};
use vs_sim::signals::{LoadDisturbance, Signal};

fn four_state_two_input() -> StateSpace {
    StateSpace::from_pair(
        from_rows(
            "A",
            &[
                &[0.0, 1.0, 0.0, 0.0],
                &[-1.0, -0.2, 0.5, 0.0],
                &[0.0, 0.0, 0.0, 1.0],
                &[0.3, 0.0, -2.0, -0.1],
            ],
        )
        .unwrap(),
        from_rows("B", &[&[0.0, 0.0], &[1.0, 0.0], &[0.0, 0.0], &[0.2, 1.0]]).unwrap(),
    )
    .unwrap()
}

fn with_full_state_output(sys: &StateSpace) -> StateSpace {
    let (n, m) = (sys.n_states(), sys.n_inputs());
    sys.with_output(Mat::identity(n, n), Mat::zeros(n, m))
        .unwrap()
}

#[test]
fn equivalent_control_leaves_the_designed_sliding_poles() {
    let sys = four_state_two_input();
    let poles = [-1.5, -3.0];
    let c = SwitchingMatrix::from_poles(&sys, &poles, &Default::default()).unwrap();
    let options = SlidingModeOptions::new(1e-3, ReachingLaw::constant_rate(1.0).unwrap());
    let design = design_regulator(&sys, &c, &options).unwrap();
    // Independent: eig(A + B F_x) with F_x = −(C B)⁻¹ C A is eig((I − B (C B)⁻¹ C) A):
    // m zeros (transverse to the surface) and the n − m sliding poles.
    let closed = sys.a() + sys.b() * design.state_gain();
    let spectrum = eigenvalues(closed.as_ref()).unwrap();
    let mut sliding: Vec<Complex64> = spectrum
        .iter()
        .copied()
        .filter(|z| z.norm() > 1e-8)
        .collect();
    sliding.sort_by(|a, b| a.re.total_cmp(&b.re));
    assert_eq!(sliding.len(), 2, "{spectrum:?}");
    let requested: Vec<Complex64> = poles.iter().map(|&p| Complex64::new(p, 0.0)).collect();
    // Tolerance: 1e-9 relative, well above the rounding of a 4×4 eigenproblem (~1e-14).
    assert!(
        relative_spectrum_distance(&sliding, &requested) < 1e-9,
        "{sliding:?}"
    );
    let analysis = sliding_mode_analysis(sys.a(), sys.b(), c.c()).unwrap();
    assert!(
        relative_spectrum_distance(analysis.sliding_eigenvalues(), design.sliding_eigenvalues())
            < 1e-12
    );
}

/// The first sample time at which S reaches zero (changes sign or enters `|S| ≤ band`) on a
/// double integrator regulated by `law` from `S(0) = 1`.
fn simulated_reaching_time(law: ReachingLaw, sample_period: f64, band: f64) -> f64 {
    let sys = StateSpace::from_pair(
        from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]]).unwrap(),
        from_rows("B", &[&[0.0], &[1.0]]).unwrap(),
    )
    .unwrap();
    let c = SwitchingMatrix::new(&sys, from_rows("C", &[&[1.0, 1.0]]).unwrap().as_ref()).unwrap();
    let controller: SlidingModeRegulator<2, 1> =
        SlidingModeRegulator::new(&sys, &c, &SlidingModeOptions::new(sample_period, law)).unwrap();
    let mut sim = ClosedLoop {
        plant: ExactZoh::<2, 1, 2>::from_state_space(
            "plant",
            &with_full_state_output(&sys),
            sample_period,
        )
        .unwrap(),
        plant_initial: Vector2::new(1.0, 0.0),
        model: NoBlock::new(sample_period).unwrap(),
        model_initial: SVector::zeros(),
        reference: [],
        disturbances: Vec::new(),
        actuator: Passthrough,
        sensor: Passthrough,
        controller,
    };
    let trace = sim.run(&RunOptions::new(5.0)).unwrap();
    let (t, s) = (trace.column("t").unwrap(), trace.column("S1").unwrap());
    t.iter()
        .zip(s)
        .find(|&(_, &s)| s <= band)
        .map(|(&t, _)| t)
        .unwrap()
}

#[test]
fn reaching_times_match_the_closed_forms() {
    let h = 1e-3;
    let laws = [
        ReachingLaw::constant_rate(2.0).unwrap(),
        ReachingLaw::exponential(1.0, 2.0).unwrap(),
        ReachingLaw::power_rate(1.5, 0.5).unwrap(),
    ];
    for law in laws {
        // The band one held sample of the law can cross: k T_c (|S|^α ≤ 1 here). The closed
        // form of the time from S = 1 to S = band is t_r(1) − t_r(band) (the laws are
        // autonomous in S).
        let band = law.rate() * h;
        let analytic = law.reaching_time(1.0) - law.reaching_time(band);
        let simulated = simulated_reaching_time(law, h, band);
        // Tolerance 3 T_c: the law acts on S_k held over the period (≤ T_c late), the band
        // ends the count up to one period early, and the held equivalent control drifts by
        // O(T_c²) per period.
        assert!(
            (simulated - analytic).abs() <= 3.0 * h,
            "{law:?}: simulated {simulated}, analytic {analytic}"
        );
    }
}

#[test]
fn unit_vector_law_decreases_the_norm_of_s_at_rate_eta() {
    let sys = four_state_two_input();
    let c = SwitchingMatrix::from_poles(&sys, &[-1.0, -2.0], &Default::default()).unwrap();
    let eta = 0.5;
    let h = 1e-3;
    // A matched disturbance B [0.3 sin 3t, 0.3]ᵀ, bounded by β = 0.3 √2.
    let b = sys.b();
    let direction = Vector4::new(b[(0, 0)], b[(1, 0)], b[(2, 0)], b[(3, 0)])
        + Vector4::new(b[(0, 1)], b[(1, 1)], b[(2, 1)], b[(3, 1)]);
    let uncertainty = MatchedUncertainty::from_disturbance(
        &sys,
        from_rows(
            "D",
            &[
                &[direction[0]],
                &[direction[1]],
                &[direction[2]],
                &[direction[3]],
            ],
        )
        .unwrap()
        .as_ref(),
        0.3,
    )
    .unwrap();
    let options = SlidingModeOptions::new(h, ReachingLaw::constant_rate(eta).unwrap())
        .with_switching(SwitchingFunction::unit_vector(0.0).unwrap())
        .with_uncertainty(uncertainty);
    let design = design_regulator(&sys, &c, &options).unwrap();
    let x0 = Vector4::new(0.5, 0.0, -0.4, 0.2);
    let mut sim = ClosedLoop {
        plant: ExactZoh::<4, 2, 4>::from_state_space("plant", &with_full_state_output(&sys), h)
            .unwrap(),
        plant_initial: x0,
        model: NoBlock::new(h).unwrap(),
        model_initial: SVector::zeros(),
        reference: [],
        disturbances: vec![
            LoadDisturbance::new(direction, Signal::sine(0.3, 3.0, 0.0).unwrap()).unwrap(),
        ],
        actuator: Passthrough,
        sensor: Passthrough,
        controller: design.controller().unwrap(),
    };
    let trace = sim.run(&RunOptions::new(3.0)).unwrap();
    let t = trace.column("t").unwrap();
    let (s1, s2) = (trace.column("S1").unwrap(), trace.column("S2").unwrap());
    let norm: Vec<f64> = s1.iter().zip(s2).map(|(a, b)| a.hypot(*b)).collect();
    let k_max = design.switching_gain().at(x0.norm());
    let band = 3.0 * k_max * h;
    let bound = design.reaching_time_bound(&[s1[0], s2[0]]);
    let mut reached = None;
    for (i, (&ti, &ni)) in t.iter().zip(&norm).enumerate() {
        if ni <= band {
            reached.get_or_insert(ti);
        }
        if reached.is_none() {
            // (G.2): d‖S‖/dt ≤ −η, so ‖S(t)‖ ≤ ‖S0‖ − η t, up to one sample's lag.
            assert!(
                ni <= norm[0] - eta * ti + k_max * h,
                "row {i}: {ni} at {ti}"
            );
        }
    }
    let reached = reached.unwrap();
    assert!(reached <= bound + h, "reached at {reached}, bound {bound}");
}

#[test]
fn integral_surface_starts_at_zero_and_keeps_the_nominal_loop() {
    let sys = four_state_two_input();
    let poles = [-1.0, -1.5, -2.0, -2.5];
    let surface = IntegralSurfaceDesign::from_poles(&sys, &poles, &Default::default()).unwrap();
    let h = 1e-3;
    let b = sys.b();
    let direction = Vector4::new(b[(0, 0)], b[(1, 0)], b[(2, 0)], b[(3, 0)]);
    let uncertainty = MatchedUncertainty::new(0.0, 0.5).unwrap();
    let options = SlidingModeOptions::new(h, ReachingLaw::constant_rate(0.1).unwrap())
        .with_uncertainty(uncertainty);
    let design = design_integral_regulator(&sys, &surface, &options).unwrap();
    let x0 = Vector4::new(0.5, 0.0, -0.4, 0.2);
    let horizon = 4.0;
    let run = |disturbance: f64, controller| {
        let mut sim = ClosedLoop {
            plant: ExactZoh::<4, 2, 4>::from_state_space("plant", &with_full_state_output(&sys), h)
                .unwrap(),
            plant_initial: x0,
            model: NoBlock::new(h).unwrap(),
            model_initial: SVector::zeros(),
            reference: [],
            disturbances: vec![
                LoadDisturbance::new(direction, Signal::step(0.5, 0.0, disturbance).unwrap())
                    .unwrap(),
            ],
            actuator: Passthrough,
            sensor: Passthrough,
            controller,
        };
        sim.run(&RunOptions::new(horizon)).unwrap()
    };
    let trace = run(0.4, design.controller().unwrap());
    let s1 = trace.column("S1").unwrap();
    let s2 = trace.column("S2").unwrap();
    assert_eq!((s1[0], s2[0]), (0.0, 0.0), "S(0) = 0");
    let k = design.switching_gain().at(0.0);
    let band = 3.0 * k * h;
    let max_s = s1
        .iter()
        .zip(s2)
        .map(|(a, b)| a.hypot(*b))
        .fold(0.0, f64::max);
    assert!(max_s <= band, "max ‖S‖ {max_s} > {band}");
    // Independent reference: the nominal loop x(T) = e^{(A − B K) T} x0.
    let nominal = sys.a() - sys.b() * surface.nominal_gain();
    let phi = matrix_exponential((&nominal * horizon).as_ref()).unwrap();
    let x_nominal = Vector4::from_fn(|i, _| (0..4).map(|j| phi[(i, j)] * x0[j]).sum::<f64>());
    let last = |trace: &vs_sim::trace::Trace| {
        Vector4::from_fn(|i, _| {
            *trace
                .column(&format!("xp{}", i + 1))
                .unwrap()
                .last()
                .unwrap()
        })
    };
    let deviation = (last(&trace) - x_nominal).norm();
    // Scale of comparison: without the switching part the 0.4 step along B's first column
    // would move the nominal loop's equilibrium by ‖(A − B K)⁻¹ B₁ 0.4‖; the integral law
    // must keep x within a small fraction of that from the nominal trajectory.
    let static_offset = {
        let inverse = vs_design::dense::inverse("A − B K", nominal.as_ref(), 1e-12).unwrap();
        let mut sum = 0.0_f64;
        for i in 0..4 {
            let v: f64 = (0..4).map(|j| inverse[(i, j)] * direction[j] * 0.4).sum();
            sum += v * v;
        }
        sum.sqrt()
    };
    assert!(
        deviation < 0.05 * static_offset,
        "deviation {deviation}, offset {static_offset}"
    );
}

/// Found by the `sliding_laws` fuzz target: the unit-vector law took ‖S‖ as a plain sum of
/// squares, which underflows for tiny S (‖(5e-324, 5e-324)‖ came out 0, so δ = 5e-324 gave
/// the "unit" vector (1, 1) of norm √2) and overflows for huge S (the unit vector of (1e200, 0)
/// came out 0); the sigmoid's `|s| + δ` overflowed near `f64::MAX` (σ(MAX) = 0 for δ = MAX,
/// where the value is 1/2).
#[test]
fn unit_vector_and_sigmoid_hold_at_the_ends_of_the_range() {
    use nalgebra::Vector2;
    use vs_control::sliding_mode::SwitchingFunction;
    let tiny = f64::from_bits(1);
    let uv = SwitchingFunction::unit_vector(tiny).unwrap();
    let out = uv.apply_vector(&Vector2::new(tiny, tiny));
    // S / (‖S‖ + δ) = 1 / (√2 + 1) each (δ equals each component).
    assert!(
        (out[0] - 1.0 / (2f64.sqrt() + 1.0)).abs() < 1e-15 && out[0] == out[1],
        "{out:?}"
    );
    let exact = SwitchingFunction::unit_vector(0.0).unwrap();
    let out = exact.apply_vector(&Vector2::new(3e-170, -4e-170));
    assert!(
        (out[0] - 0.6).abs() < 1e-15 && (out[1] + 0.8).abs() < 1e-15,
        "{out:?}"
    );
    let out = exact.apply_vector(&Vector2::new(1e200, 0.0));
    assert_eq!(out, Vector2::new(1.0, 0.0));
    let out = exact.apply_vector(&Vector2::new(-3e300, 4e300));
    assert!(
        (out[0] + 0.6).abs() < 1e-15 && (out[1] - 0.8).abs() < 1e-15,
        "{out:?}"
    );
    let sigmoid = SwitchingFunction::sigmoid(f64::MAX).unwrap();
    assert_eq!(sigmoid.apply(f64::MAX), 0.5);
    assert_eq!(sigmoid.apply(-f64::MAX), -0.5);
}

/// Also found by the fuzz target: a vector whose norm exceeds `f64::MAX` (three components of
/// −`f64::MAX`) had the unit vector 0; it is `−(1, 1, 1)/√3`.
#[test]
fn unit_vector_of_a_vector_beyond_the_largest_norm() {
    use nalgebra::Vector3;
    use vs_control::sliding_mode::SwitchingFunction;
    let uv = SwitchingFunction::unit_vector(3.978761075e-315).unwrap();
    let out = uv.apply_vector(&Vector3::new(-f64::MAX, -f64::MAX, -f64::MAX));
    for x in out.iter() {
        assert!((x + 1.0 / 3f64.sqrt()).abs() < 1e-15, "{out:?}");
    }
}

/// Found by the `sliding_laws` fuzz target: with the smallest rate (k = 5e-324) the power-rate
/// reaching time `|S|^(1−α) / (k (1 − α))` was 0/0 = NaN at S = 0 (k (1 − α) underflows to
/// 0). It is 0 at S = 0, and elsewhere the quotient taken in turn: `|S|^(1−α)/(1−α)/k`, here
/// beyond the largest double.
#[test]
fn power_rate_reaching_time_with_the_smallest_rate() {
    let law = ReachingLaw::power_rate(5e-324, 0.75).unwrap();
    assert_eq!(law.reaching_time(0.0), 0.0);
    assert_eq!(law.reaching_time(-0.0), 0.0);
    assert_eq!(law.reaching_time(1.0), f64::INFINITY);
    // A tiny S keeps a finite time: (1e-300)^0.25 / 0.25 / 5e-324 = 4e-75 / 5e-324.
    let t = law.reaching_time(1e-300);
    let expected = 1e-75 / 0.25 / 5e-324;
    assert!(
        t.is_finite() && (t - expected).abs() <= 1e-12 * expected,
        "{t:e}"
    );
    // Ordinary parameters are unchanged: the closed form of the module documentation.
    let ordinary = ReachingLaw::power_rate(2.0, 0.5).unwrap();
    assert_eq!(ordinary.reaching_time(4.0), 4f64.powf(0.5) / (2.0 * 0.5));
}
