//! The refusals listed in `docs/errors.md` that no other test reaches: each public fallible
//! function of vs-sim is called with one bad input at a time and the `Err` variant and its key
//! fields are compared with the table.

use nalgebra::{SMatrix, SVector};
use vs_design::DesignError;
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
