//! The truth-model plant of paper A: at rest at its equilibrium, and under the paper-A
//! controller it settles to a reference step as the linear design plant does.

use nalgebra::SVector;
use vs_papers::paper_a::scenario::PaperAOptions;
use vs_papers::paper_a::truth::{SPEED_PER_UNIT, TruthPlant, truth_loop};
use vs_plant::block::ContinuousBlock;
use vs_sim::closed_loop::RunOptions;
use vs_sim::metrics::settling_time;
use vs_sim::signals::Signal;

#[test]
fn equilibrium_is_at_rest_and_outputs_zero_deviation() {
    let plant = TruthPlant::paper_a().unwrap();
    let z = plant.initial_state();
    let u = SVector::<f64, 1>::zeros();
    let dz = plant.derivative(0.0, &z, &u);
    // The closed-form equilibrium of the gear model: every derivative vanishes to rounding
    // (states of order 1e2, so 1e-9 absolute).
    assert!(dz.amax() < 1e-9, "{dz}");
    assert!(plant.output(0.0, &z, &u).amax() < 1e-12);
}

#[test]
fn controller_settles_the_truth_model_to_a_reference_step() {
    let change = 0.2 * SPEED_PER_UNIT;
    let config = PaperAOptions {
        model_input: Signal::constant(0.0).unwrap(),
        plant_reference: Signal::step(0.0, 0.0, change).unwrap(),
        f_bound: change,
        ..PaperAOptions::figure_3a().unwrap()
    };
    let mut sim = truth_loop(&config, Signal::constant(0.0).unwrap()).unwrap();
    let trace = sim.run(&RunOptions::new(2.5)).unwrap();
    let t = trace.column("t").unwrap();
    let speed = trace.column("ym2").unwrap();
    // The integral state forces the load speed to the new reference; with the sliding motion
    // of poles −4, −6 and the field mode −1 it settles within 2 % in under 2 s.
    let ts = settling_time(t, speed, change, 0.02 * change).unwrap();
    assert!(ts.is_some_and(|ts| ts < 2.0), "{ts:?}");
}
