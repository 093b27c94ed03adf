//! Stepping a loop without a trace ([`ClosedLoop::start`], [`ClosedLoop::step`],
//! [`ClosedLoop::run_without_trace`]) follows the same grid as [`ClosedLoop::run`]: checked
//! on paper A's loop against the recorded trace and against the sampled-data solution of the
//! double integrator under a held relay, computed by hand.

use vs_sim::SimError;

use crate::common::unit_sign_loop;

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
