//! The refusals listed in `docs/errors.md` that no other test reaches: each public fallible
//! function of vs-sim is called with one bad input at a time and the `Err` variant and its key
//! fields are compared with the table.

use nalgebra::{SMatrix, SVector};
use vs_control::ControlError;
use vs_design::DesignError;
use vs_plant::PlantError;
use vs_sim::SimError;
use vs_sim::closed_loop::ClosedLoop;
use vs_sim::elements::Passthrough;
use vs_sim::integrator::{Integrator, check_stability};
use vs_sim::metrics::{
    SlidingMetricsOptions, settling_time, settling_time_relative, sliding_metrics,
};
use vs_sim::monte_carlo::Summary;
use vs_sim::propagator::{ExactZoh, ExplicitBlock, NoBlock, ParameterChange};
use vs_sim::signals::Signal;

use crate::common::{double_integrator, linear, unit_sign_law, unit_sign_loop};

fn parameter_of<T: std::fmt::Debug>(r: Result<T, SimError>) -> &'static str {
    match r {
        Err(SimError::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn signals() {
    assert_eq!(parameter_of(Signal::constant(f64::NAN)), "level");
    assert_eq!(parameter_of(Signal::step(f64::NAN, 0.0, 1.0)), "step time");
    assert_eq!(
        parameter_of(Signal::step(1.0, 0.0, f64::INFINITY)),
        "step level"
    );
    assert_eq!(
        parameter_of(Signal::step_sequence(f64::NAN, &[])),
        "initial"
    );
    assert_eq!(parameter_of(Signal::ramp(0.0, f64::NAN)), "slope");
    assert_eq!(parameter_of(Signal::ramp(f64::NAN, 1.0)), "start");
    assert_eq!(
        parameter_of(Signal::sine(1.0, f64::INFINITY, 0.0)),
        "angular frequency"
    );
    assert_eq!(
        parameter_of(Signal::pulse_train(f64::NAN, 1.0, 0.5, 0.0, 1.0)),
        "start"
    );
    assert_eq!(
        parameter_of(Signal::pulse_train(0.0, 1.0, 0.5, 0.0, f64::NAN)),
        "high"
    );
}

#[test]
fn metrics() {
    let t = [0.0, 1.0, 2.0];
    let ok = [1.0, 0.5, 0.0];
    let config = SlidingMetricsOptions::new(0.1, 0.0);
    assert_eq!(
        parameter_of(sliding_metrics(&t, &ok, &ok, &config)),
        "window"
    );
    assert!(matches!(
        sliding_metrics(&t, &ok, &[0.0; 2], &SlidingMetricsOptions::new(0.1, 1.0)),
        Err(SimError::LengthMismatch {
            what: "samples and times",
            expected: 3,
            found: 2
        })
    ));
    assert_eq!(parameter_of(settling_time(&t, &ok, 0.0, -0.1)), "band");
    assert!(matches!(
        settling_time(&[0.0], &[1.0], 0.0, 0.1),
        Err(SimError::LengthMismatch {
            what: "samples (at least 2)",
            ..
        })
    ));
    assert_eq!(
        parameter_of(settling_time(&[0.0, 2.0, 1.0], &ok, 0.0, 0.1)),
        "sample time"
    );
    assert_eq!(
        parameter_of(settling_time_relative(&t, &ok, 0.0, f64::NAN)),
        "fraction"
    );
}

#[test]
fn propagators() {
    let plant = double_integrator();
    assert_eq!(
        parameter_of(ExactZoh::<2, 1, 2>::new("plant", &plant, 0.0)),
        "step"
    );
    assert_eq!(
        parameter_of(ExplicitBlock::linear::<2, 1, 2>(
            "plant",
            plant,
            Integrator::Rk4,
            -1.0
        )),
        "step"
    );
    assert_eq!(
        parameter_of(ExactZoh::<2, 1, 2>::with_changes(
            "plant",
            &plant,
            f64::NAN,
            &[]
        )),
        "step"
    );
    let mut a = SMatrix::<f64, 2, 2>::zeros();
    a[(1, 0)] = f64::NAN;
    let change = ParameterChange {
        time: 1.0,
        a,
        b: SMatrix::<f64, 2, 1>::zeros(),
    };
    assert!(matches!(
        ExactZoh::<2, 1, 2>::with_changes("plant", &plant, 0.1, &[change]),
        Err(SimError::Design(DesignError::NonFinite { what: "A", .. }))
    ));
    // ẍ = −400 x − 40 ẋ has a double eigenvalue −20; Heun at h = 0.12 amplifies it by 1.48.
    let stiff = SMatrix::<f64, 2, 2>::new(0.0, 1.0, -400.0, -40.0);
    assert!(matches!(
        check_stability("stiff", Integrator::Heun, &stiff, 0.12),
        Err(SimError::UnstableStep {
            block: "stiff",
            integrator: "Heun",
            ..
        })
    ));
    let mut bad = stiff;
    bad[(0, 1)] = f64::INFINITY;
    assert!(matches!(
        check_stability("stiff", Integrator::Euler, &bad, 0.01),
        Err(SimError::Design(DesignError::NonFinite { .. }))
    ));
    // A step that is not finite and positive is refused before any eigenvalue is looked at.
    for h in [f64::NAN, -0.01, 0.0] {
        assert!(matches!(
            check_stability("stiff", Integrator::Rk4, &stiff, h),
            Err(SimError::InvalidParameter { name: "step", .. })
        ));
    }
}

#[test]
fn loop_start_step_and_run_without_trace() {
    let h = 1e-2;
    let mut sim = unit_sign_loop(h, 2.5 * h);
    assert!(matches!(
        sim.start(),
        Err(SimError::PeriodNotMultiple { .. })
    ));
    assert!(matches!(
        sim.run_without_trace(1.0),
        Err(SimError::PeriodNotMultiple { .. })
    ));
    sim.controller.period = h;
    sim.model = NoBlock::new(2.0 * h).unwrap();
    assert!(matches!(
        sim.start(),
        Err(SimError::StepMismatch { block: "none", .. })
    ));
    assert!(matches!(
        sim.run_without_trace(1.0),
        Err(SimError::StepMismatch { .. })
    ));
    sim.controller.period = -1.0;
    sim.model = NoBlock::new(h).unwrap();
    assert!(matches!(
        sim.start(),
        Err(SimError::InvalidParameter {
            name: "controller period",
            ..
        })
    ));
    // x1 grows like e^{50 t} and overflows near t = 14.2 s: `step` reports it.
    let mut unstable = ClosedLoop {
        plant: ExactZoh::new(
            "unstable plant",
            &linear::<2, 1>(&[&[50.0, 0.0], &[0.0, 0.0]], &[&[0.0], &[1.0]]),
            h,
        )
        .unwrap(),
        plant_initial: SVector::<f64, 2>::new(1.0, 0.0),
        model: NoBlock::new(h).unwrap(),
        model_initial: SVector::zeros(),
        reference: [],
        disturbances: Vec::new(),
        actuator: Passthrough,
        sensor: Passthrough,
        controller: unit_sign_law(h),
    };
    let mut state = unstable.start().unwrap();
    let error = (0..5000)
        .find_map(|_| unstable.step(&mut state).err())
        .unwrap();
    assert!(matches!(
        error,
        SimError::NonFiniteState {
            block: "unstable plant",
            index: 0,
            ..
        }
    ));
}

#[test]
fn summary_of_a_non_finite_value() {
    assert!(matches!(
        Summary::from_values(&[Some(1.0), None, Some(f64::NAN)], 0),
        Err(SimError::NonFiniteValue {
            what: "value",
            index: 2,
            ..
        })
    ));
}

#[test]
fn tables_closures_builder_and_run_results() {
    use vs_control::LoopMeasurement;
    use vs_sim::adapters::{FnController, FnControllerWithDiagnostics};
    use vs_sim::closed_loop::{RunOptions, RunResult};
    use vs_sim::signals::Interpolation;
    use vs_sim::trace::Trace;

    // Sampled tables.
    assert!(matches!(
        Signal::table(&[0.0, 1.0], &[0.0], Interpolation::Linear),
        Err(SimError::LengthMismatch {
            expected: 2,
            found: 1,
            ..
        })
    ));
    assert!(matches!(
        Signal::table(&[], &[], Interpolation::ZeroOrderHold),
        Err(SimError::InvalidCount {
            name: "table samples",
            value: 0,
            ..
        })
    ));
    assert!(matches!(
        Signal::table(&[0.0, f64::NAN], &[0.0, 1.0], Interpolation::Linear),
        Err(SimError::InvalidTableEntry {
            column: "time",
            index: 1,
            requirement: "finite",
            ..
        })
    ));
    assert!(matches!(
        Signal::table(&[0.0, 2.0, 1.0], &[0.0; 3], Interpolation::Linear),
        Err(SimError::InvalidTableEntry {
            column: "time",
            index: 2,
            value: 1.0,
            requirement: "strictly after the previous time",
        })
    ));
    assert!(matches!(
        Signal::table(&[0.0, 1.0], &[0.0, f64::INFINITY], Interpolation::Linear),
        Err(SimError::InvalidTableEntry {
            column: "value",
            index: 1,
            ..
        })
    ));

    // Closure controllers.
    let law = |_: &LoopMeasurement<0, 2, 0>| SVector::<f64, 1>::zeros();
    assert!(matches!(
        FnController::new(0.0, law),
        Err(ControlError::InvalidParameter {
            name: "controller period",
            ..
        })
    ));
    let law = |_: &LoopMeasurement<0, 2, 0>, _: &mut [f64]| SVector::<f64, 1>::zeros();
    assert!(matches!(
        FnControllerWithDiagnostics::new(f64::NAN, ["S"], law),
        Err(ControlError::InvalidParameter {
            name: "controller period",
            ..
        })
    ));

    // The builder checks what `start` checks.
    let h = 0.01;
    let plant = || ExactZoh::new("plant", &double_integrator(), h).unwrap();
    assert!(matches!(
        ClosedLoop::builder(plant(), unit_sign_law(2.5 * h)).build(),
        Err(SimError::PeriodNotMultiple { .. })
    ));
    assert_eq!(
        parameter_of(
            ClosedLoop::builder(plant(), unit_sign_law(-1.0))
                .build()
                .map(drop)
        ),
        "controller period"
    );
    /// A law on a one-state model driven by one reference.
    struct Tracker;
    impl vs_control::Controller for Tracker {
        type Measurement = LoopMeasurement<1, 2, 1>;
        type Output = SVector<f64, 1>;
        fn sample_period(&self) -> f64 {
            0.01
        }
        fn update(&mut self, m: &Self::Measurement) -> Self::Output {
            SVector::<f64, 1>::new(m.model_state[0] - m.measured_output[0])
        }
        fn reset(&mut self) {}
    }
    let model = ExactZoh::new("model", &linear::<1, 1>(&[&[-1.0]], &[&[1.0]]), 2.0 * h).unwrap();
    assert!(matches!(
        ClosedLoop::builder(plant(), Tracker)
            .reference_model(model, SVector::zeros(), [Signal::constant(1.0).unwrap()])
            .build(),
        Err(SimError::StepMismatch { block: "model", .. })
    ));
    let sys = double_integrator().to_state_space().unwrap();
    assert!(matches!(
        ClosedLoop::builder_from_state_space(&sys, h, unit_sign_law(h))
            .and_then(|builder| builder.initial_state(SVector::<f64, 3>::zeros()).build()),
        Err(SimError::Plant(PlantError::Design(
            DesignError::DimensionMismatch { what: "A", .. }
        )))
    ));
    assert_eq!(
        parameter_of(
            ClosedLoop::builder_from_state_space(&sys, 0.0, unit_sign_law(h))
                .and_then(|builder| builder.initial_state(SVector::<f64, 2>::zeros()).build())
                .map(drop)
        ),
        "step"
    );

    /// A user's propagator that reports a step of 0.
    struct NoStep;
    impl vs_sim::propagator::Propagator<2, 1, 2> for NoStep {
        fn name(&self) -> &'static str {
            "no step"
        }
        fn step_size(&self) -> f64 {
            0.0
        }
        fn advance(
            &self,
            _: f64,
            _: &mut SVector<f64, 2>,
            _: &SVector<f64, 1>,
            _: &SVector<f64, 2>,
        ) {
        }
        fn output(&self, _: f64, x: &SVector<f64, 2>, _: &SVector<f64, 1>) -> SVector<f64, 2> {
            *x
        }
    }
    assert_eq!(
        parameter_of(
            ClosedLoop::builder(NoStep, unit_sign_law(h))
                .build()
                .map(drop)
        ),
        "step"
    );

    // Typed results.
    let mut sim = unit_sign_loop(h, h);
    assert_eq!(
        parameter_of(sim.run_result(&RunOptions::new(f64::NAN))),
        "horizon"
    );
    let trace =
        Trace::from_columns(vec!["t".into(), "xp1".into()], vec![vec![0.0], vec![1.0]]).unwrap();
    match RunResult::<2, 0, 0, 1, 2>::from_trace(&trace) {
        Err(SimError::UnknownColumn { name, available }) => {
            assert_eq!(name, "xp2");
            assert_eq!(available, ["t", "xp1"]);
        }
        other => panic!("expected UnknownColumn, got {other:?}"),
    }
    let mut result = sim.run_result(&RunOptions::new(0.1)).unwrap();
    result.time.push(1.0);
    assert!(matches!(
        result.to_trace(),
        Err(SimError::LengthMismatch {
            what: "trace column rows",
            ..
        })
    ));
    assert!(matches!(
        Trace::from_columns(vec!["t".into()], vec![]),
        Err(SimError::LengthMismatch {
            what: "trace columns (one per name)",
            expected: 1,
            found: 0,
        })
    ));
}
