//! Benchmarks of the design-time algorithms.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use vs_design::controllability::{RankOptions, controllability};
use vs_design::dense::from_rows;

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

criterion_group!(benches, bench_controllability);
criterion_main!(benches);
