//! Benchmarks of the design-time algorithms: controllability of paper A's plant, pole
//! placement (single input at n = 5, 10, 20; several inputs at n = 10, 20, 50 with m = 2
//! and 4) on seeded random pairs, the regular form, and the backlash describing function in
//! closed form and from a simulated element.

// Benchmark tooling, not library code: it may index directly and panic on a failed set-up.
#![allow(clippy::indexing_slicing, clippy::panic)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use vs_benches::systems::{placement_options, random_pair, shifted_poles};
use vs_design::controllability::{RankOptions, controllability};
use vs_design::dense::from_rows;
use vs_design::placement::place_poles;
use vs_design::regular_form::RegularForm;
use vs_plant::describing_function::{BacklashSine, FourierOptions, describing_function};
use vs_plant::nonlinear::Backlash;

/// Seed of the random pairs (any fixed value; the same problems every run).
const SEED: u64 = 2024;

fn bench_controllability(c: &mut Criterion) {
    let a = from_rows(
        "A",
        &[
            &[0.0, -1.0, 0.0, 0.0, 0.0],
            &[0.0, -11.76, 11.3, 0.0, 0.0],
            &[0.0, -0.355, 0.0, 6.197, 27.268],
            &[0.0, -120.0, 0.0, -133.33, -6666.66],
            &[0.0, 0.0, 0.0, 0.0, -1.0],
        ],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let b = from_rows("B", &[&[0.0], &[0.0], &[0.0], &[111.11], &[0.0]])
        .unwrap_or_else(|e| panic!("{e}"));
    c.bench_function("controllability paper A plant", |bench| {
        bench.iter(|| {
            controllability(
                black_box(a.as_ref()),
                black_box(b.as_ref()),
                &RankOptions::default(),
            )
        })
    });
}

fn bench_pole_placement(c: &mut Criterion) {
    let mut group = c.benchmark_group("pole placement");
    let cases = [
        (5, 1),
        (10, 1),
        (20, 1),
        (10, 2),
        (10, 4),
        (20, 2),
        (20, 4),
        (50, 2),
        (50, 4),
    ];
    for (n, m) in cases {
        let (a, b) = random_pair(n, m, SEED);
        let poles = shifted_poles(&a, 1.0).unwrap_or_else(|e| panic!("{e}"));
        let options = placement_options(m);
        group.bench_function(
            BenchmarkId::from_parameter(format!("n={n} m={m}")),
            |bench| {
                bench.iter(|| {
                    place_poles(
                        black_box(a.as_ref()),
                        black_box(b.as_ref()),
                        &poles,
                        &options,
                    )
                })
            },
        );
    }
    group.finish();
}

fn bench_regular_form(c: &mut Criterion) {
    let mut group = c.benchmark_group("regular form");
    for (n, m) in [(5, 1), (20, 2), (50, 4)] {
        let (a, b) = random_pair(n, m, SEED);
        group.bench_function(
            BenchmarkId::from_parameter(format!("n={n} m={m}")),
            |bench| {
                bench.iter(|| RegularForm::from_qr(black_box(a.as_ref()), black_box(b.as_ref())))
            },
        );
    }
    group.finish();
}

fn bench_describing_function(c: &mut Criterion) {
    let mut group = c.benchmark_group("describing function");
    group.bench_function("backlash closed form", |bench| {
        bench.iter(|| {
            BacklashSine {
                half_width: black_box(0.1),
                slope: 1.0,
                amplitude: black_box(1.0),
            }
            .describing_function()
        })
    });
    let mut element = Backlash::new(0.1, 1.0, 0.0, 0.0).unwrap_or_else(|e| panic!("{e}"));
    group.bench_function("backlash simulated, 4096 samples x 3 periods", |bench| {
        bench.iter(|| describing_function(&mut element, black_box(1.0), FourierOptions::default()))
    });
    group.finish();
}

// No plots: criterion's plotting backend needs a system font, and the figures are read from
// the printed medians anyway.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench_controllability, bench_pole_placement, bench_regular_form, bench_describing_function
}
criterion_main!(benches);
