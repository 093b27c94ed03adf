//! Benchmarks of the run-time loop of paper A: the VSMFC step alone (n = 5), one closed-loop
//! step with exact ZOH, with RK4 and with an actuator backlash, the hand-written baselines of
//! the same step (dense, and with the structural zeros left out), and the full Fig. 3a
//! scenario (2 s at 1e-4 s, 20,000 steps) on all three paths.
//!
//! Paper B's observer-based laws (n = 4 plant, a 3-state observer): the sensor-only law
//! (Theorem 4.1) and the actuator-and-sensor law (Theorem 5.1) with its hysteresis-aware
//! choice of the command, one controller update each.

// Benchmark tooling, not library code: it may index directly and panic on a failed set-up.
#![allow(clippy::indexing_slicing, clippy::panic)]

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use std::hint::black_box;
use vs_benches::baseline::HandWrittenPaperA;
use vs_benches::campaign::{RUN_HORIZON, STEPS_PER_RUN};
use vs_benches::loops::{paper_a_backlash_loop, paper_a_rk4_loop, paper_a_zoh_loop};
use vs_benches::structured::StructuredPaperA;
use vs_control::model_following::ModelFollowingMeasurement;

fn fail<E: std::fmt::Display>(e: E) -> ! {
    panic!("benchmark set-up failed: {e}")
}

fn bench_controller_step(c: &mut Criterion) {
    let mut controller = paper_a_zoh_loop().unwrap_or_else(|e| fail(e)).controller;
    // A state near the surface in the reaching phase of Fig. 3a.
    let meas = ModelFollowingMeasurement {
        x_m: SVector::<f64, 5>::new(0.01, 0.2, 0.05, 0.3, 0.0),
        x_p: SVector::<f64, 5>::new(0.0, 0.15, 0.04, 0.25, 0.0),
        r: SVector::<f64, 1>::new(1.0),
        f_hat: SVector::<f64, 1>::zeros(),
    };
    c.bench_function("controller step/paper A VSMFC n=5", |b| {
        b.iter(|| controller.control(black_box(&meas)))
    });
}

fn bench_paper_b_controller_step(c: &mut Criterion) {
    use vs_control::{Controller, LoopMeasurement};
    use vs_papers::paper_b::scenario::{PaperBOptions, Variation, sensor_only_loop, siso_loop};
    let config = PaperBOptions::demonstration(Variation::Perturbed);
    let mut sensor_only = sensor_only_loop(&config)
        .unwrap_or_else(|e| fail(e))
        .controller;
    let mut siso = siso_loop(&config).unwrap_or_else(|e| fail(e)).controller;
    // Alternate the measured yaw rate about the band so that both branches of the laws run.
    let measurement = |k: u64| LoopMeasurement {
        time: 0.0,
        reference: SVector::<f64, 0>::zeros(),
        model_state: SVector::<f64, 0>::zeros(),
        measured_output: SVector::<f64, 1>::new(if k % 2 == 0 { 0.03 } else { -0.01 }),
    };
    let mut k = 0u64;
    c.bench_function("controller step/paper B sensor-only law n=4", |b| {
        b.iter(|| {
            k += 1;
            sensor_only.update(black_box(&measurement(k)))
        })
    });
    c.bench_function("controller step/paper B actuator+sensor law n=4", |b| {
        b.iter(|| {
            k += 1;
            siso.update(black_box(&measurement(k)))
        })
    });
}

fn bench_closed_loop_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("closed-loop step");
    let mut zoh = paper_a_zoh_loop().unwrap_or_else(|e| fail(e));
    let mut state = zoh.start().unwrap_or_else(|e| fail(e));
    // Leave the reaching phase: time the step in sliding mode, where it spends its life.
    for _ in 0..5_000 {
        zoh.step(&mut state).unwrap_or_else(|e| fail(e));
    }
    group.bench_function("paper A exact ZOH (library)", |b| {
        b.iter(|| zoh.step(black_box(&mut state)))
    });

    let mut baseline = HandWrittenPaperA::figure_3a().unwrap_or_else(|e| fail(e));
    baseline.run(5_000);
    group.bench_function("paper A exact ZOH (hand-written)", |b| {
        b.iter(|| black_box(&mut baseline).step())
    });

    let mut structured = StructuredPaperA::figure_3a().unwrap_or_else(|e| fail(e));
    structured.run(5_000);
    group.bench_function("paper A exact ZOH (hand-written, structured)", |b| {
        b.iter(|| black_box(&mut structured).step())
    });

    let mut rk4 = paper_a_rk4_loop().unwrap_or_else(|e| fail(e));
    let mut state = rk4.start().unwrap_or_else(|e| fail(e));
    for _ in 0..5_000 {
        rk4.step(&mut state).unwrap_or_else(|e| fail(e));
    }
    group.bench_function("paper A RK4 (library)", |b| {
        b.iter(|| rk4.step(black_box(&mut state)))
    });

    let mut backlash = paper_a_backlash_loop().unwrap_or_else(|e| fail(e));
    let mut state = backlash.start().unwrap_or_else(|e| fail(e));
    for _ in 0..5_000 {
        backlash.step(&mut state).unwrap_or_else(|e| fail(e));
    }
    group.bench_function("paper A exact ZOH + actuator backlash (library)", |b| {
        b.iter(|| backlash.step(black_box(&mut state)))
    });
    group.finish();
}

fn bench_scenario(c: &mut Criterion) {
    let mut group = c.benchmark_group("paper A scenario 2 s");
    let base = paper_a_zoh_loop().unwrap_or_else(|e| fail(e));
    group.bench_function("library, no trace", |b| {
        b.iter_batched_ref(
            || base.clone(),
            |sim| sim.run_without_trace(black_box(RUN_HORIZON)),
            BatchSize::SmallInput,
        )
    });
    let mut baseline = HandWrittenPaperA::figure_3a().unwrap_or_else(|e| fail(e));
    group.bench_function("hand-written", |b| {
        b.iter(|| black_box(&mut baseline).run(black_box(STEPS_PER_RUN)))
    });
    let mut structured = StructuredPaperA::figure_3a().unwrap_or_else(|e| fail(e));
    group.bench_function("hand-written, structured", |b| {
        b.iter(|| black_box(&mut structured).run(black_box(STEPS_PER_RUN)))
    });
    group.finish();
}

// No plots: criterion's plotting backend needs a system font, and the figures are read from
// the printed medians anyway.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench_controller_step, bench_paper_b_controller_step, bench_closed_loop_step, bench_scenario
}
criterion_main!(benches);
