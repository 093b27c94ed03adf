//! Lane-parallel campaigns against the scalar loop: the same sampled regulators run through
//! `run_lane_campaign` and through `run_campaign` with `run_without_trace`, and every run's
//! final state, outputs and step count must agree to the bit, for every switching function
//! and reaching law, with disturbance signals, runs that diverge, and groups that cannot
//! share lanes.

use nalgebra::SVector;
use rand::Rng;
use vs_control::sliding_mode::{
    MatchedUncertainty, ReachingLaw, SlidingModeOptions, SlidingModeRegulator, SwitchingFunction,
    SwitchingMatrix, design_regulator,
};
use vs_design::StateSpace;
use vs_design::dense::from_rows;
use vs_sim::SimError;
use vs_sim::closed_loop::{ClosedLoop, LoopState};
use vs_sim::monte_carlo::lanes::{LANES, LaneLoop, run_lane_campaign};
use vs_sim::monte_carlo::{Campaign, CampaignOptions, Progress, run_campaign};
use vs_sim::propagator::NoBlock;
use vs_sim::signals::{LoadDisturbance, Signal};

type Regulator3 = LaneLoop<NoBlock, SlidingModeRegulator<3, 1>, 3, 0, 0, 1>;
type Regulator4 = LaneLoop<NoBlock, SlidingModeRegulator<4, 2>, 4, 0, 0, 2>;

/// What a run draws: a plant coefficient, the initial state, a disturbance level.
#[derive(Debug, Clone, Copy)]
struct Draw {
    stiffness: f64,
    initial: [f64; 4],
    push: f64,
}

fn draw(rng: &mut rand_chacha::ChaCha8Rng, _run: usize) -> Draw {
    Draw {
        stiffness: rng.random_range(0.5..2.0),
        initial: core::array::from_fn(|_| rng.random_range(-1.0..1.0)),
        push: rng.random_range(-0.5..0.5),
    }
}

fn options(runs: usize, threads: usize) -> CampaignOptions {
    CampaignOptions {
        threads: Some(threads),
        progress: Progress::Never,
        ..CampaignOptions::new(runs, 2024)
    }
}

/// A third-order chain `ẋ1 = x2, ẋ2 = x3, ẋ3 = −k x1 − x2 − 0.5 x3 + u` (a positioning
/// axis with a flexible mode), sliding poles −1, −2, a matched disturbance.
fn chain(
    draw: &Draw,
    switching: SwitchingFunction,
    reaching: ReachingLaw,
    period: f64,
) -> Result<Regulator3, SimError> {
    let k = draw.stiffness;
    let sys = StateSpace::from_pair(
        from_rows(
            "A",
            &[&[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0], &[-k, -1.0, -0.5]],
        )?,
        from_rows("B", &[&[0.0], &[0.0], &[1.0]])?,
    )?;
    let surface = SwitchingMatrix::from_poles(&sys, &[-1.0, -2.0], &Default::default())?;
    let options = SlidingModeOptions::new(period, reaching)
        .with_switching(switching)
        .with_uncertainty(MatchedUncertainty::new(0.1, 0.6)?);
    let design = design_regulator(&sys, &surface, &options)?;
    let [a, b, c, _] = draw.initial;
    ClosedLoop::builder_from_state_space(&sys, 1e-3, design.controller::<3, 1>()?)?
        .initial_state(SVector::from([a, b, c]))
        .disturbance(LoadDisturbance::new(
            SVector::from([0.0, 0.0, 1.0]),
            Signal::step(0.3, 0.0, draw.push)?,
        )?)
        .disturbance(LoadDisturbance::new(
            SVector::from([0.0, 0.0, 1.0]),
            Signal::sine(0.2, 7.0, 0.1)?,
        )?)
        .build()
}

/// Two carts coupled by a spring, each with its own force input.
fn carts(draw: &Draw, switching: SwitchingFunction) -> Result<Regulator4, SimError> {
    let k = draw.stiffness;
    let sys = StateSpace::from_pair(
        from_rows(
            "A",
            &[
                &[0.0, 1.0, 0.0, 0.0],
                &[-k, -0.1, k, 0.0],
                &[0.0, 0.0, 0.0, 1.0],
                &[k, 0.0, -k, -0.1],
            ],
        )?,
        from_rows("B", &[&[0.0, 0.0], &[1.0, 0.0], &[0.0, 0.0], &[0.0, 1.0]])?,
    )?;
    let surface = SwitchingMatrix::from_poles(&sys, &[-1.0, -1.5], &Default::default())?;
    let options = SlidingModeOptions::new(5e-3, ReachingLaw::exponential(0.5, 2.0)?)
        .with_switching(switching)
        .with_uncertainty(MatchedUncertainty::new(0.05, 0.3)?);
    let design = design_regulator(&sys, &surface, &options)?;
    ClosedLoop::builder_from_state_space(&sys, 1e-3, design.controller::<4, 2>()?)?
        .initial_state(SVector::from(draw.initial))
        .disturbance(LoadDisturbance::new(
            SVector::from([0.0, 1.0, 0.0, 0.0]),
            Signal::step(0.5, 0.0, draw.push)?,
        )?)
        .build()
}

/// Every run's outcome, the two campaigns side by side, to the bit.
fn assert_identical<const NP: usize, const NM: usize, const M: usize>(
    lanes: &Campaign<Draw, LoopState<NP, NM, M>, SimError>,
    scalar: &Campaign<Draw, LoopState<NP, NM, M>, SimError>,
) {
    assert_eq!(lanes.len(), scalar.len());
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for (run, (a, b)) in lanes.outcomes().iter().zip(scalar.outcomes()).enumerate() {
        match (a, b) {
            (Ok(a), Ok(b)) => {
                assert_eq!(a.step_index(), b.step_index(), "run {run}");
                assert_eq!(a.time().to_bits(), b.time().to_bits(), "run {run}");
                assert_eq!(
                    bits(a.plant_state().as_slice()),
                    bits(b.plant_state().as_slice()),
                    "run {run}: {} against {}",
                    a.plant_state(),
                    b.plant_state()
                );
                assert_eq!(
                    bits(a.model_state().as_slice()),
                    bits(b.model_state().as_slice())
                );
                assert_eq!(
                    bits(a.controller_output().as_slice()),
                    bits(b.controller_output().as_slice()),
                    "run {run}"
                );
                assert_eq!(
                    bits(a.actuator_output().as_slice()),
                    bits(b.actuator_output().as_slice())
                );
                assert_eq!(a, b, "run {run}");
            }
            (Err(a), Err(b)) => assert_eq!(format!("{a:?}"), format!("{b:?}"), "run {run}"),
            _ => panic!("run {run}: {a:?} against {b:?}"),
        }
    }
}

#[test]
fn lanes_give_the_scalar_loop_to_the_bit_for_every_switching_function_and_reaching_law() {
    let switchings = [
        SwitchingFunction::Sign,
        SwitchingFunction::boundary_layer(0.05).unwrap(),
        SwitchingFunction::sigmoid(0.02).unwrap(),
        SwitchingFunction::tanh(0.05).unwrap(),
        SwitchingFunction::unit_vector(0.01).unwrap(),
    ];
    let reachings = [
        ReachingLaw::constant_rate(0.5).unwrap(),
        ReachingLaw::exponential(0.3, 1.5).unwrap(),
        ReachingLaw::power_rate(0.8, 0.5).unwrap(),
    ];
    // 4 × 9 + 3 runs: nine full groups and a scalar tail.
    let runs = 9 * LANES + 3;
    for switching in switchings {
        for reaching in reachings {
            let build = |_run: usize, p: &Draw| chain(p, switching, reaching, 2e-3);
            let lanes = run_lane_campaign(&options(runs, 2), 1.5, draw, build).unwrap();
            let scalar = run_campaign(&options(runs, 2), draw, |i, p| {
                build(i, p)?.run_without_trace(1.5)
            })
            .unwrap();
            assert_eq!(lanes.lane_runs(), 9 * LANES, "{switching:?}, {reaching:?}");
            assert_eq!(lanes.failure_count(), 0);
            assert_identical(&lanes, &scalar);
        }
    }
}

#[test]
fn two_input_lanes_give_the_scalar_loop_to_the_bit() {
    for switching in [
        SwitchingFunction::Sign,
        SwitchingFunction::boundary_layer(0.02).unwrap(),
        SwitchingFunction::unit_vector(0.0).unwrap(),
    ] {
        let build = |_run: usize, p: &Draw| carts(p, switching);
        let runs = 8 * LANES;
        let lanes = run_lane_campaign(&options(runs, 1), 2.0, draw, build).unwrap();
        let scalar = run_campaign(&options(runs, 1), draw, |i, p| {
            build(i, p)?.run_without_trace(2.0)
        })
        .unwrap();
        assert_eq!(lanes.lane_runs(), runs);
        assert_identical(&lanes, &scalar);
        // The regulator does its job (a check that the lanes run the loop, independent of
        // the scalar path): from initial states up to 2 away from the origin, after 2 s on
        // sliding poles −1 and −1.5, every run ends within 0.5 of it.
        for (_, state) in lanes.successes() {
            assert!(state.plant_state().norm() < 0.5, "{}", state.plant_state());
        }
    }
}

#[test]
fn diverging_runs_and_groups_that_cannot_share_lanes_fall_back_to_the_scalar_loop() {
    // Run 1 (in group 0) starts at 1e308: its state overflows and the run fails with the
    // scalar loop's error. The runs of group 2 have controller periods that differ within
    // the group, and the second run of group 3 another switching function than the rest of
    // its group: those groups run scalar.
    let diverging = 1;
    let build = |run: usize, p: &Draw| {
        let mut p = *p;
        if run == diverging {
            p.initial = [1e308, 1e308, -1e308, 0.0];
        }
        let period = if (2 * LANES..3 * LANES).contains(&run) {
            1e-3 * (1 + run % 2) as f64
        } else {
            2e-3
        };
        let switching = if run == 3 * LANES + 1 {
            SwitchingFunction::boundary_layer(0.1).unwrap()
        } else {
            SwitchingFunction::Sign
        };
        chain(
            &p,
            switching,
            ReachingLaw::constant_rate(0.5).unwrap(),
            period,
        )
    };
    let runs = 4 * LANES;
    let lanes = run_lane_campaign(&options(runs, 2), 1.0, draw, build).unwrap();
    let scalar = run_campaign(&options(runs, 2), draw, |i, p| {
        build(i, p)?.run_without_trace(1.0)
    })
    .unwrap();
    assert_identical(&lanes, &scalar);
    assert_eq!(lanes.failure_count(), 1);
    assert!(matches!(
        lanes.outcomes()[diverging],
        Err(SimError::NonFiniteState { .. })
    ));
    // Group 0 in lanes but the diverging run, groups 2 and 3 scalar, group 1 in lanes.
    assert_eq!(lanes.lane_runs(), (LANES - 1) + LANES);
}

#[test]
fn lane_campaigns_refuse_what_scalar_campaigns_refuse() {
    let build = |_run: usize, p: &Draw| {
        chain(
            p,
            SwitchingFunction::Sign,
            ReachingLaw::constant_rate(0.5).unwrap(),
            2e-3,
        )
    };
    assert!(matches!(
        run_lane_campaign(&options(0, 1), 1.0, draw, build),
        Err(SimError::InvalidCount { name: "runs", .. })
    ));
    assert!(matches!(
        run_lane_campaign(
            &CampaignOptions {
                threads: Some(0),
                ..options(4, 1)
            },
            1.0,
            draw,
            build
        ),
        Err(SimError::InvalidCount {
            name: "threads",
            ..
        })
    ));
    // A bad horizon is each run's error, as in the scalar loop.
    let campaign = run_lane_campaign(&options(4, 1), -1.0, draw, build).unwrap();
    assert_eq!(campaign.failure_count(), 4);
    assert!(matches!(
        campaign.outcomes()[0],
        Err(SimError::InvalidParameter {
            name: "horizon",
            ..
        })
    ));
}
