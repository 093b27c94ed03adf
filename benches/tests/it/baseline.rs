//! The hand-written baseline against the library's generic loop, step by step: from the
//! library's state at every grid instant of the 2 s Fig. 3a run, one baseline step must land
//! on the library's next state up to rounding.

use vs_benches::baseline::HandWrittenPaperA;
use vs_benches::campaign::STEPS_PER_RUN;
use vs_benches::loops::paper_a_zoh_loop;
use vs_benches::structured::StructuredPaperA;

#[test]
fn baseline_step_matches_the_library_step_over_the_whole_run() {
    let mut sim = paper_a_zoh_loop().unwrap();
    let mut state = sim.start().unwrap();
    let mut baseline = HandWrittenPaperA::figure_3a().unwrap();
    let mut compared = 0;
    let mut worst: f64 = 0.0;
    for k in 0..STEPS_PER_RUN {
        let xp: [f64; 5] = core::array::from_fn(|i| state.plant_state()[i]);
        let xm: [f64; 5] = core::array::from_fn(|i| state.model_state()[i]);
        baseline.set_state(k, xp, xm);
        let s = baseline.sliding_variable();
        assert!(baseline.step());
        sim.step(&mut state).unwrap();
        // Where |S| is at rounding level the two codes (different summation orders) may take
        // different signs of S; elsewhere they apply the same u. The coefficients come from
        // two different computations (faer products here, the design's there), so they agree
        // to ~1e-15 relative; with |u| ≲ 1e3 and |x| ≲ 10 a tolerance of 1e-9 absolute on u
        // and 1e-10 on x is far above rounding and far below one switching action
        // (2 k (CB)⁻¹ Γ ≈ 1e-2).
        if s.abs() < 1e-9 {
            continue;
        }
        compared += 1;
        let du = (baseline.input() - state.actuator_output()[0]).abs();
        assert!(du < 1e-9, "u differs by {du} at k = {k}");
        for i in 0..5 {
            let dx = (baseline.plant_state()[i] - state.plant_state()[i]).abs();
            let dm = (baseline.model_state()[i] - state.model_state()[i]).abs();
            worst = worst.max(dx).max(dm);
        }
    }
    assert!(worst < 1e-10, "largest state difference {worst}");
    // Nearly every step is compared: S sits at rounding level only at isolated instants.
    assert!(compared > 19_000, "compared {compared} steps");
}

#[test]
fn baseline_run_tracks_the_model_like_the_library() {
    // Over the whole run the sliding motion keeps the speed error small on both paths; the
    // two trajectories may part by one switching action where S crosses zero, so they are
    // compared against the sliding band, not bit for bit.
    let mut baseline = HandWrittenPaperA::figure_3a().unwrap();
    assert!(baseline.run(STEPS_PER_RUN));
    let mut sim = paper_a_zoh_loop().unwrap();
    let end = sim.run_without_trace(2.0).unwrap();
    let e_library = end.model_state()[1] - end.plant_state()[1];
    let e_baseline = baseline.model_state()[1] - baseline.plant_state()[1];
    assert!(e_library.abs() < 1e-2 && e_baseline.abs() < 1e-2);
    assert!((e_library - e_baseline).abs() < 1e-3);
}

#[test]
fn structured_step_matches_the_library_step_over_the_whole_run() {
    // As for the dense baseline: from the library's state at every instant, one structured
    // step lands on the library's next state. The structured code sums in another order and
    // folds |C D| f̄ + η into one constant, so it agrees to rounding, not bit for bit; the
    // tolerances are those of the dense comparison, for the same reasons.
    let mut sim = paper_a_zoh_loop().unwrap();
    let mut state = sim.start().unwrap();
    let mut structured = StructuredPaperA::figure_3a().unwrap();
    let dense = HandWrittenPaperA::figure_3a().unwrap();
    let mut compared = 0;
    let mut worst: f64 = 0.0;
    for k in 0..STEPS_PER_RUN {
        let xp: [f64; 5] = core::array::from_fn(|i| state.plant_state()[i]);
        let xm: [f64; 5] = core::array::from_fn(|i| state.model_state()[i]);
        let mut probe = dense;
        probe.set_state(k, xp, xm);
        let s = probe.sliding_variable();
        structured.set_state(k, xp, xm);
        assert!(structured.step());
        sim.step(&mut state).unwrap();
        if s.abs() < 1e-9 {
            continue;
        }
        compared += 1;
        let du = (structured.input() - state.actuator_output()[0]).abs();
        assert!(du < 1e-9, "u differs by {du} at k = {k}");
        for i in 0..5 {
            let dx = (structured.plant_state()[i] - state.plant_state()[i]).abs();
            let dm = (structured.model_state()[i] - state.model_state()[i]).abs();
            worst = worst.max(dx).max(dm);
        }
    }
    assert!(worst < 1e-10, "largest state difference {worst}");
    assert!(compared > 19_000, "compared {compared} steps");
}

#[test]
fn structured_loop_refuses_to_step_a_diverging_state() {
    // A non-finite plant entry is reported by the step's single test on the state sums.
    let mut structured = StructuredPaperA::figure_3a().unwrap();
    structured.set_state(0, [0.0, f64::INFINITY, 0.0, 0.0, 0.0], [0.0; 5]);
    assert!(!structured.step());
    let mut structured = StructuredPaperA::figure_3a().unwrap();
    structured.set_state(0, [0.0; 5], [0.0, 0.0, 0.0, 0.0, f64::NAN]);
    assert!(!structured.step());
    assert!(structured.run(100));
}
