//! Benchmarks of the design-time algorithms.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use vs_design::controllability::{RankOptions, controllability};
use vs_design::dense::from_rows;
use vs_design::placement::{PlacementOptions, place_poles};
use vs_design::{Complex64, Mat};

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

/// Uniform numbers in [−1, 1) from a fixed xorshift sequence (no random crate needed).
fn sequence(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// A deterministic dense pair (generically controllable) and n poles: conjugate pairs
/// −k/2 ± i with a real pole −k/2 − 1/4 after each, real poles to fill up.
fn placement_problem(n: usize, m: usize) -> (Mat<f64>, Mat<f64>, Vec<Complex64>) {
    let mut next = sequence(0x9e37_79b9_7f4a_7c15 ^ (n as u64) << 8 ^ m as u64);
    let a = Mat::from_fn(n, n, |_, _| next());
    let b = Mat::from_fn(n, m, |_, _| next());
    let mut poles = Vec::with_capacity(n);
    let mut k = 1.0;
    while poles.len() + 2 <= n {
        poles.push(Complex64::new(-0.5 * k, 1.0));
        poles.push(Complex64::new(-0.5 * k, -1.0));
        poles.push(Complex64::new(-0.5 * k - 0.25, 0.0));
        k += 1.0;
    }
    poles.truncate(n);
    while poles.len() < n {
        poles.push(Complex64::new(-0.3 * (poles.len() + 1) as f64, 0.0));
    }
    (a, b, poles)
}

fn bench_placement(c: &mut Criterion) {
    // The benches time the computation; accuracy and refusals are tested in vs-design, so the
    // checks are relaxed here to time every case through to the gain. Two inputs for 50 states
    // is intrinsically ill-conditioned (the achieved poles miss by O(1)); that case is timed
    // through to its refusal, which comes after the gain and the closed-loop check are computed.
    let options = PlacementOptions {
        tolerance: 1.0,
        max_condition: f64::INFINITY,
        ..PlacementOptions::default()
    };
    let mut group = c.benchmark_group("place_poles");
    group.sample_size(10);
    for &(n, m) in &[
        (5, 1),
        (10, 1),
        (20, 1),
        (10, 2),
        (10, 4),
        (20, 2),
        (20, 4),
        (50, 2),
        (50, 4),
    ] {
        let (a, b, poles) = placement_problem(n, m);
        group.bench_function(format!("n = {n}, m = {m}"), |bench| {
            bench.iter(|| {
                place_poles(
                    black_box(a.as_ref()),
                    black_box(b.as_ref()),
                    black_box(&poles),
                    &options,
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_controllability, bench_placement);
criterion_main!(benches);
