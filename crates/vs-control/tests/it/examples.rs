//! The examples' runs with the bounds their designs state: the reaching time within the
//! design's bound `|S0|/η` (plus one sample), |S| after reaching within the band
//! `3 k T_c` that sampling with a held switching term of size k implies (one period moves S
//! by at most `k T_c` plus the drift of the held equivalent control, of the same order), and
//! a final state that the sliding poles have driven to a small fraction of the initial one.

#[allow(dead_code)]
#[path = "../../examples/common/mod.rs"]
mod common;

#[test]
fn cart_pole_meets_its_design_bounds() {
    let run = common::cart_pole().unwrap();
    assert!(run.reaching_time <= run.reaching_time_bound, "{run:?}");
    assert!(run.max_abs_s_after_reaching <= run.band, "{run:?}");
    // From ‖x0‖ = 0.2, slowest sliding pole −2 over the ≥ 4.4 s after reaching.
    assert!(run.final_state_norm < 0.2 * 1e-2, "{run:?}");
    assert!(run.peak_abs_u <= 20.0, "{run:?}");
    assert!(run.json().starts_with("{\"reaching_time\":"));
}

#[test]
fn mimo_regulator_meets_its_design_bounds() {
    let run = common::mimo_regulator().unwrap();
    assert!(run.reaching_time <= run.reaching_time_bound, "{run:?}");
    assert!(run.max_abs_s_after_reaching <= run.band, "{run:?}");
    assert!(run.final_state_norm < 0.05 * 1e-2, "{run:?}");
}

#[test]
fn tracking_meets_its_design_bounds() {
    let run = common::tracking().unwrap();
    // The integral surface starts on S = 0: no reaching phase.
    assert_eq!(run.reaching_time, 0.0);
    assert!(run.max_abs_s_after_reaching <= run.band, "{run:?}");
    // A unit sine followed to within 1 % (RMS) and at the end.
    assert!(run.rms_tracking_error.unwrap() < 1e-2, "{run:?}");
    assert!(run.final_state_norm < 1e-2, "{run:?}");
    assert!(run.json().contains("\"rms_tracking_error\":"));
}
