//! Seeded random pairs (A, B) and pole sets for the design-time benchmarks (pole placement
//! and regular form at n = 5 … 50), drawn from the SplitMix64 stream of
//! [`crate::campaign::splitmix64`] so that every run benchmarks the same problems.

use vs_design::{Complex64, Mat};

use crate::campaign::uniform_symmetric;

/// An n×m matrix with entries uniform in [−1, 1), from the stream starting at `seed`.
pub fn random_matrix(nrows: usize, ncols: usize, seed: u64) -> Mat<f64> {
    Mat::from_fn(nrows, ncols, |i, j| {
        uniform_symmetric(seed.wrapping_add((i * ncols + j) as u64))
    })
}

/// A random pair (A, B) with n states and m inputs (controllable with probability one).
pub fn random_pair(n: usize, m: usize, seed: u64) -> (Mat<f64>, Mat<f64>) {
    let a = random_matrix(n, n, seed);
    let b = random_matrix(n, m, seed.wrapping_add(1 << 32));
    (a, b)
}

/// n poles: conjugate pairs `−σ_k ± i ω_k` with σ_k from 1 to 2 and ω_k from 0.5 to 1.5,
/// and one real pole −1.5 when n is odd; distinct, in a disc of radius ≈ 2.5 (the scale of
/// the random A), so placement is well posed at every n of the benchmarks.
pub fn benchmark_poles(n: usize) -> Vec<Complex64> {
    let pairs = n / 2;
    let mut poles = Vec::with_capacity(n);
    for k in 0..pairs {
        let f = if pairs > 1 {
            k as f64 / (pairs - 1) as f64
        } else {
            0.0
        };
        let sigma = 1.0 + f;
        let omega = 0.5 + f;
        poles.push(Complex64::new(-sigma, omega));
        poles.push(Complex64::new(-sigma, -omega));
    }
    if n % 2 == 1 {
        poles.push(Complex64::new(-1.5, 0.0));
    }
    poles
}
