//! Shared helpers: random systems and an eigenvalue check independent of the crate (nalgebra's
//! Schur decomposition instead of faer's, and a matching written here).

use faer::{Mat, MatRef};
use nalgebra::{DMatrix, Schur};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vs_design::Complex64;

/// Eigenvalues of `m` from nalgebra's Schur decomposition (an implementation independent of
/// faer's). nalgebra's unbounded QR iteration can stall on some matrices, so the iteration is
/// bounded, and on failure retried on an orthogonally similar matrix (same eigenvalues).
pub(crate) fn independent_eigenvalues(m: MatRef<'_, f64>) -> Vec<Complex64> {
    let n = m.nrows();
    let d = DMatrix::from_fn(n, n, |i, j| m[(i, j)]);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut candidate = d.clone();
    for _ in 0..4 {
        if let Some(schur) = Schur::try_new(candidate.clone(), f64::EPSILON, 20_000) {
            return schur.complex_eigenvalues().iter().copied().collect();
        }
        let q = random_orthogonal(&mut rng, n);
        let q = DMatrix::from_fn(n, n, |i, j| q[(i, j)]);
        candidate = &q * &d * q.transpose();
    }
    panic!("nalgebra's Schur decomposition did not converge");
}

/// Largest distance from a target to its nearest unused achieved eigenvalue (targets taken in
/// order of increasing best distance), over `max(1, max |target|)`.
pub(crate) fn relative_error(achieved: &[Complex64], targets: &[Complex64]) -> f64 {
    assert_eq!(achieved.len(), targets.len());
    let mut used = vec![false; achieved.len()];
    let mut order: Vec<usize> = (0..targets.len()).collect();
    let nearest = |t: Complex64| {
        achieved
            .iter()
            .map(|a| (a - t).norm())
            .fold(f64::INFINITY, f64::min)
    };
    order.sort_by(|&i, &j| nearest(targets[i]).total_cmp(&nearest(targets[j])));
    let mut worst = 0.0_f64;
    for i in order {
        let (k, d) = achieved
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, a)| (k, (a - targets[i]).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        used[k] = true;
        worst = worst.max(d);
    }
    worst / targets.iter().map(|t| t.norm()).fold(1.0, f64::max)
}

/// `A − B K`.
pub(crate) fn closed_loop(a: MatRef<'_, f64>, b: MatRef<'_, f64>, k: MatRef<'_, f64>) -> Mat<f64> {
    a - b * k
}

pub(crate) fn uniform_matrix(rng: &mut ChaCha8Rng, rows: usize, cols: usize) -> Mat<f64> {
    Mat::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0))
}

/// A random orthogonal matrix (Q factor of a random square matrix).
pub(crate) fn random_orthogonal(rng: &mut ChaCha8Rng, n: usize) -> Mat<f64> {
    uniform_matrix(rng, n, n).qr().compute_Q()
}

/// `count` poles: some conjugate pairs (Re ∈ [−10, −0.5], Im ∈ [0.5, 5]), the rest real
/// (∈ [−10, −0.5]).
pub(crate) fn random_poles(rng: &mut ChaCha8Rng, count: usize) -> Vec<Complex64> {
    let pairs = rng.random_range(0..=count / 2);
    let mut out = Vec::with_capacity(count);
    for _ in 0..pairs {
        let p = Complex64::new(rng.random_range(-10.0..-0.5), rng.random_range(0.5..5.0));
        out.push(p);
        out.push(p.conj());
    }
    while out.len() < count {
        out.push(Complex64::new(rng.random_range(-10.0..-0.5), 0.0));
    }
    out
}
