//! Stepping a loop without a trace ([`ClosedLoop::start`], [`ClosedLoop::step`],
//! [`ClosedLoop::run_without_trace`]) follows the same grid as [`ClosedLoop::run`]: checked
//! on paper A's loop against the recorded trace and against the sampled-data solution of the
//! double integrator under a held relay, computed by hand.

use vs_sim::SimError;
use vs_sim::closed_loop::RunConfig;
use vs_sim::scenarios::paper_a::{PaperAConfig, paper_a_loop};

use crate::common::unit_sign_loop;

#[test]
fn stepped_states_are_the_rows_of_the_trace() {
    let mut sim = paper_a_loop(&PaperAConfig::figure_3a().unwrap()).unwrap();
    let horizon = 0.05;
    let trace = sim
        .run(&RunConfig {
            horizon,
            decimation: 1,
        })
        .unwrap();
    let mut state = sim.start().unwrap();
    let columns: Vec<_> = (1..=5)
        .map(|i| trace.column(&format!("xp{i}")).unwrap().to_vec())
        .collect();
    let model: Vec<_> = (1..=5)
        .map(|i| trace.column(&format!("xm{i}")).unwrap().to_vec())
        .collect();
    let u = trace.column("u1").unwrap().to_vec();
    for k in 0..trace.len() - 1 {
        // Both entry points perform the same floating-point operations in the same order,
        // so the states agree bit for bit.
        for i in 0..5 {
            assert_eq!(
                state.plant_state()[i],
                columns[i][k],
                "xp{} at k = {k}",
                i + 1
            );
            assert_eq!(
                state.model_state()[i],
                model[i][k],
                "xm{} at k = {k}",
                i + 1
            );
        }
        sim.step(&mut state).unwrap();
        // The row at t_k records the u applied over [t_k, t_{k+1}].
        assert_eq!(state.actuator_output()[0], u[k]);
    }
    let end = sim.run_without_trace(horizon).unwrap();
    assert_eq!(end, state);
    assert_eq!(end.step_index(), trace.len() - 1);
    assert!((end.time() - horizon).abs() < 1e-12);
}

#[test]
fn relay_on_double_integrator_matches_hand_solution() {
    // x1 = 1, x2 = 0, u = −sign(x1 + x2) = −1 held (the controller samples every 10 steps
    // but s stays positive over the first 0.1 s): x1(t) = 1 − t²/2, x2(t) = −t, exact under
    // ZOH.
    let h = 1e-3;
    let mut sim = unit_sign_loop(h, 1e-2);
    let end = sim.run_without_trace(0.1).unwrap();
    let t = end.time();
    assert_eq!(end.step_index(), 100);
    // Exact discretisation: only rounding of the 100 steps (≈ 100 ε).
    assert!((end.plant_state()[0] - (1.0 - t * t / 2.0)).abs() < 1e-13);
    assert!((end.plant_state()[1] + t).abs() < 1e-13);
    assert_eq!(end.controller_output()[0], -1.0);
    assert!(matches!(
        sim.run_without_trace(-1.0),
        Err(SimError::InvalidParameter {
            name: "horizon",
            ..
        })
    ));
}
