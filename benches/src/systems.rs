//! Seeded random pairs (A, B) and pole requests for the design-time benchmarks (pole placement
//! and regular form at n = 5 … 50), drawn from the SplitMix64 stream of
//! [`crate::campaign::splitmix64`] so that every run benchmarks the same problems.

use vs_design::DesignError;
use vs_design::dense::eigenvalues;
use vs_design::placement::PlacementOptions;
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

/// The placement options of the benchmarks: the defaults, except that a single-input
/// problem accepts any eigenvector condition. With one input the closed-loop eigenvectors
/// are fixed by the poles, and for random pairs their condition grows like 10^(n/1.5) (≈ 5e14
/// at n = 20), above the default limit of 1e12, while the poles are still placed within the
/// default accuracy of 1e-6.
pub fn placement_options(n_inputs: usize) -> PlacementOptions {
    if n_inputs == 1 {
        PlacementOptions {
            max_condition: f64::INFINITY,
            ..PlacementOptions::default()
        }
    } else {
        PlacementOptions::default()
    }
}

/// The open-loop eigenvalues of `a` moved left by `shift`: a request whose closed-loop
/// eigenvectors stay close to the open-loop ones, the well-posed single-input problem at
/// n = 20 (clustered requests are not: their sensitivity to rounding grows like the
/// eigenvector condition).
///
/// # Errors
/// [`DesignError`] if the eigenvalue iteration fails.
pub fn shifted_poles(a: &Mat<f64>, shift: f64) -> Result<Vec<Complex64>, DesignError> {
    Ok(eigenvalues(a.as_ref())?
        .into_iter()
        .map(|l| l - shift)
        .collect())
}
