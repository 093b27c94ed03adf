//! Configuration and run-time errors, each matched by variant.

use nalgebra::SVector;
use vs_control::{Controller, LoopMeasurement};
use vs_sim::SimError;
use vs_sim::closed_loop::{ClosedLoop, RunOptions};
use vs_sim::elements::Passthrough;
use vs_sim::integrator::Integrator;
use vs_sim::propagator::{ExactZoh, ExplicitBlock, NoBlock};

use crate::common::{linear, unit_sign_law, unit_sign_loop};

fn config(horizon: f64) -> RunOptions {
    RunOptions::new(horizon)
}

#[test]
fn controller_period_must_be_a_multiple_of_the_step() {
    let h = 1e-3;
    let mut sim = unit_sign_loop(h, 2.5e-3);
    match sim.run(&config(1.0)) {
        Err(SimError::PeriodNotMultiple { ratio, .. }) => assert!((ratio - 2.5).abs() < 1e-12),
        other => panic!("unexpected {other:?}"),
    }
    // A period of 3 steps written in decimal is accepted; so are the other settings.
    sim.controller.period = 3e-3;
    assert!(sim.run(&config(0.01)).is_ok());
    assert!(matches!(
        sim.run(&config(-1.0)),
        Err(SimError::InvalidParameter {
            name: "horizon",
            ..
        })
    ));
    assert!(matches!(
        sim.run(&RunOptions::new(1.0).with_decimation(0)),
        Err(SimError::InvalidParameter {
            name: "decimation",
            ..
        })
    ));
    sim.model = NoBlock::new(2e-3).unwrap();
    assert!(matches!(
        sim.run(&config(1.0)),
        Err(SimError::StepMismatch { block: "none", .. })
    ));
    assert!(matches!(
        NoBlock::new(0.0),
        Err(SimError::InvalidParameter { name: "step", .. })
    ));
}

#[test]
fn step_outside_the_stability_region_is_refused() {
    // Eigenvalues of [[0, 1], [−400, −40]]: −20 (double). Euler needs h ≤ 2/20 = 0.1 on the
    // real axis; h = 0.12 gives |1 − 2.4| = 1.4. RK4 at h = 0.12: |R(−2.4)| ≈ 0.49 < 1.
    let plant = linear::<2, 1>(&[&[0.0, 1.0], &[-400.0, -40.0]], &[&[0.0], &[1.0]]);
    match ExplicitBlock::linear::<2, 1, 2>("plant", plant, Integrator::Euler, 0.12) {
        Err(SimError::UnstableStep {
            block: "plant",
            integrator: "Euler",
            eigenvalue,
            step,
            amplification,
        }) => {
            // A double eigenvalue is computed to about sqrt(ε) relative: 1e-6 is safe.
            assert!((eigenvalue.re + 20.0).abs() < 1e-5);
            assert_eq!(step, 0.12);
            assert!((amplification - 1.4).abs() < 1e-5);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(ExplicitBlock::linear::<2, 1, 2>("plant", plant, Integrator::Rk4, 0.12).is_ok());
    assert!(matches!(
        ExplicitBlock::new("plant", plant, Integrator::Heun, f64::NAN),
        Err(SimError::InvalidParameter { name: "step", .. })
    ));
}

#[test]
fn diverging_state_is_reported_with_time_block_and_index() {
    // ẋ1 = 0, ẋ2 = 1000 x2 from x2(0) = 1 with h = 0.1: each step multiplies x2 by e^{100}
    // ≈ 2.7e43, so x2 overflows f64 (≈ 1.8e308) at step 8, t = 0.8.
    let plant = linear::<2, 1>(&[&[0.0, 0.0], &[0.0, 1000.0]], &[&[0.0], &[0.0]]);
    let h = 0.1;
    let mut sim = ClosedLoop {
        plant: ExactZoh::new("plant", &plant, h).unwrap(),
        plant_initial: SVector::<f64, 2>::new(0.0, 1.0),
        model: NoBlock::new(h).unwrap(),
        model_initial: SVector::zeros(),
        reference: [],
        disturbances: Vec::new(),
        actuator: Passthrough,
        sensor: Passthrough,
        controller: unit_sign_law(h),
    };
    match sim.run(&config(5.0)) {
        Err(SimError::NonFiniteState {
            time,
            block: "plant",
            quantity: "state",
            index: 1,
            value,
        }) => {
            assert!((time - 0.8).abs() < 1e-12, "{time}");
            assert!(value.is_infinite());
        }
        other => panic!("unexpected {other:?}"),
    }
}

/// A controller that outputs NaN once its measurement passes a threshold.
struct Faulty {
    period: f64,
}

impl Controller for Faulty {
    type Measurement = LoopMeasurement<0, 1, 0>;
    type Output = SVector<f64, 1>;
    fn sample_period(&self) -> f64 {
        self.period
    }
    fn update(&mut self, m: &Self::Measurement) -> Self::Output {
        let y = m.measured_output[0];
        SVector::<f64, 1>::new(if y > 0.55 { f64::NAN } else { 1.0 })
    }
    fn reset(&mut self) {}
}

#[test]
fn non_finite_controller_output_is_reported() {
    // ẋ = u = 1 from 0: y > 0.55 first at the sample t = 0.6 (samples every 0.1 s).
    let plant = linear::<1, 1>(&[&[0.0]], &[&[1.0]]);
    let h = 0.01;
    let mut sim = ClosedLoop {
        plant: ExactZoh::new("plant", &plant, h).unwrap(),
        plant_initial: SVector::<f64, 1>::zeros(),
        model: NoBlock::new(h).unwrap(),
        model_initial: SVector::zeros(),
        reference: [],
        disturbances: Vec::new(),
        actuator: Passthrough,
        sensor: Passthrough,
        controller: Faulty { period: 0.1 },
    };
    match sim.run(&config(1.0)) {
        Err(
            e @ SimError::NonFiniteState {
                time,
                block: "controller",
                quantity: "output",
                index: 0,
                ..
            },
        ) => {
            assert!((time - 0.6).abs() < 1e-12, "{time}");
            // The message says what is wrong: an output of the controller, not a state.
            assert!(
                e.to_string()
                    .starts_with("output 0 of controller is not finite"),
                "{e}"
            );
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn lower_layer_errors_convert() {
    use vs_design::dense::from_rows;
    // A 2-state model into a 3-state propagator: the plant layer's dimension error.
    let sys = vs_design::StateSpace::from_pair(
        from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]]).unwrap(),
        from_rows("B", &[&[0.0], &[1.0]]).unwrap(),
    )
    .unwrap();
    assert!(matches!(
        ExactZoh::<3, 1, 3>::from_state_space("plant", &sys, 0.1),
        Err(SimError::Plant(vs_plant::PlantError::Design(
            vs_design::DesignError::DimensionMismatch { what: "A", .. }
        )))
    ));
    assert!(ExactZoh::<2, 1, 2>::from_state_space("plant", &sys, 0.1).is_ok());
    // e^{Ah} with Ah = 1000 overflows: the design layer's error.
    let fast = linear::<1, 1>(&[&[1000.0]], &[&[1.0]]);
    assert!(matches!(
        ExactZoh::<1, 1, 1>::new("plant", &fast, 1.0),
        Err(SimError::Design(vs_design::DesignError::NonFinite {
            what: "matrix exponential",
            ..
        }))
    ));
}
