//! The lane-parallel paper-A campaign against the scalar loop: every run of a seeded
//! campaign, to the bit, and the campaign's figure against the scalar campaign's.

use vs_benches::campaign::{
    RUN_HORIZON, run_campaign, run_lane_campaign_worst, run_lane_states, seeded_loop,
};
use vs_benches::loops::paper_a_zoh_loop;
use vs_sim::monte_carlo::lanes::LANES;

#[test]
fn lane_runs_of_the_paper_a_campaign_are_the_scalar_runs_to_the_bit() {
    let base = paper_a_zoh_loop().unwrap();
    // Six groups in lanes and a scalar tail of two runs.
    let runs = 6 * LANES as u64 + 2;
    let campaign = run_lane_states(&base, runs, 7, 2).unwrap();
    assert_eq!(campaign.lane_runs(), 6 * LANES);
    for (i, outcome) in campaign.outcomes().iter().enumerate() {
        let lanes = outcome.as_ref().unwrap();
        let scalar = seeded_loop(&base, 7 + i as u64)
            .run_without_trace(RUN_HORIZON)
            .unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(lanes.plant_state().as_slice()),
            bits(scalar.plant_state().as_slice()),
            "run {i}"
        );
        assert_eq!(
            bits(lanes.model_state().as_slice()),
            bits(scalar.model_state().as_slice()),
            "run {i}"
        );
        assert_eq!(lanes, &scalar, "run {i}");
    }
    // The example's figure: the same largest |x_m2 − x_p2| either way.
    let worst_lanes = run_lane_campaign_worst(&base, runs, 7, 1).unwrap();
    let worst_scalar = run_campaign(&base, runs, 7, 1).unwrap();
    assert_eq!(worst_lanes.to_bits(), worst_scalar.to_bits());
    // The loop tracks its model (an independent check that the lanes run the loop): the
    // final speed error of Fig. 3a's scenario is far below the initial spread of 0.05 p.u.
    assert!(worst_lanes < 1e-2, "{worst_lanes}");
}
