//! The ordered complex Schur form `M = Z T Zᴴ` of a real square matrix, computed here because
//! faer does not expose its Schur factorisation.
//!
//! Householder reduction to upper Hessenberg form, then the implicitly shifted single-shift QR
//! algorithm with Wilkinson shifts and Givens rotations (Golub and Van Loan, *Matrix
//! Computations*, 4th ed., §§7.4–7.5; the complex variant of LAPACK's `zlahqr`). The diagonal
//! of T is reordered by swapping adjacent 1×1 blocks with one Givens rotation each (Golub and
//! Van Loan §7.6.2, LAPACK's `ztrexc`), which is why the complex form is used: a real Schur
//! form would need 2×2 block swaps, each a small Sylvester equation.

use faer::{Col, Mat, MatRef, c64};

use crate::DesignError;

/// Sweeps allowed per eigenvalue before the QR iteration is declared not to converge.
const SWEEPS_PER_EIGENVALUE: usize = 40;

/// A complex Schur form `M = Z T Zᴴ`, T upper triangular, Z unitary.
#[derive(Debug, Clone)]
pub(crate) struct ComplexSchur {
    pub(crate) t: Mat<c64>,
    pub(crate) z: Mat<c64>,
}

impl ComplexSchur {
    /// The eigenvalues, in the order of the diagonal of T.
    pub(crate) fn eigenvalues(&self) -> Vec<c64> {
        (0..self.t.nrows()).map(|i| self.t[(i, i)]).collect()
    }
}

/// The rotation `G = [c s; −s̄ c]` (c real) with `G [x; y] = [r; 0]`.
fn givens(x: c64, y: c64) -> (f64, c64) {
    let ax = x.norm();
    let ay = y.norm();
    if ay == 0.0 {
        return (1.0, c64::new(0.0, 0.0));
    }
    if ax == 0.0 {
        return (0.0, y.conj() / ay);
    }
    let rho = ax.hypot(ay);
    (ax / rho, (x / ax) * y.conj() / rho)
}

/// Rows k, k+1 of `m` ← G · rows, on columns `cols`.
fn rotate_rows(m: &mut Mat<c64>, k: usize, c: f64, s: c64, cols: core::ops::Range<usize>) {
    for j in cols {
        let x = m[(k, j)];
        let y = m[(k + 1, j)];
        m[(k, j)] = x * c + s * y;
        m[(k + 1, j)] = y * c - s.conj() * x;
    }
}

/// Columns k, k+1 of `m` ← columns · Gᴴ, on rows `rows`.
fn rotate_cols(m: &mut Mat<c64>, k: usize, c: f64, s: c64, rows: core::ops::Range<usize>) {
    for i in rows {
        let x = m[(i, k)];
        let y = m[(i, k + 1)];
        m[(i, k)] = x * c + y * s.conj();
        m[(i, k + 1)] = y * c - x * s;
    }
}

/// Reduces `h` to upper Hessenberg form in place by Householder reflections, accumulating
/// them into `z`.
fn hessenberg(h: &mut Mat<c64>, z: &mut Mat<c64>) {
    let n = h.nrows();
    if n < 3 {
        return;
    }
    for k in 0..n - 2 {
        let len = n - k - 1;
        let mut v = Col::<c64>::zeros(len);
        let mut tail = 0.0_f64;
        for i in 0..len {
            v[i] = h[(k + 1 + i, k)];
            if i > 0 {
                tail += v[i].norm_sqr();
            }
        }
        if tail == 0.0 {
            continue;
        }
        let x0 = v[0];
        let norm = (x0.norm_sqr() + tail).sqrt();
        let phase = if x0.norm() == 0.0 {
            c64::new(1.0, 0.0)
        } else {
            x0 / x0.norm()
        };
        let alpha = -phase * norm;
        v[0] = x0 - alpha;
        let vnorm = (v[0].norm_sqr() + tail).sqrt();
        for i in 0..len {
            v[i] /= vnorm;
        }
        // H ← (I − 2vvᴴ) H on rows k+1.., H ← H (I − 2vvᴴ) on columns k+1.., Z ← Z (I − 2vvᴴ).
        for j in 0..n {
            let mut s = c64::new(0.0, 0.0);
            for i in 0..len {
                s += v[i].conj() * h[(k + 1 + i, j)];
            }
            for i in 0..len {
                h[(k + 1 + i, j)] -= v[i] * s * 2.0;
            }
        }
        for m in [&mut *h, &mut *z] {
            for i in 0..n {
                let mut s = c64::new(0.0, 0.0);
                for l in 0..len {
                    s += m[(i, k + 1 + l)] * v[l];
                }
                for l in 0..len {
                    m[(i, k + 1 + l)] -= s * v[l].conj() * 2.0;
                }
            }
        }
        h[(k + 1, k)] = alpha;
        for i in k + 2..n {
            h[(i, k)] = c64::new(0.0, 0.0);
        }
    }
}

/// The eigenvalue of the 2×2 block `[a b; c d]` closer to d (Wilkinson's shift).
fn wilkinson_shift(a: c64, b: c64, c: c64, d: c64) -> c64 {
    let half = (a - d) * 0.5;
    let disc = (half * half + b * c).sqrt();
    let mean = (a + d) * 0.5;
    let l1 = mean + disc;
    let l2 = mean - disc;
    if (l1 - d).norm() <= (l2 - d).norm() {
        l1
    } else {
        l2
    }
}

/// The complex Schur form of a real square matrix.
pub(crate) fn complex_schur(m: MatRef<'_, f64>) -> Result<ComplexSchur, DesignError> {
    let n = m.nrows();
    let mut t = Mat::<c64>::from_fn(n, n, |i, j| c64::new(m[(i, j)], 0.0));
    let mut z = Mat::<c64>::identity(n, n);
    hessenberg(&mut t, &mut z);
    if n < 2 {
        return Ok(ComplexSchur { t, z });
    }
    let mut hi = n - 1;
    let mut sweeps = 0usize;
    let mut since_deflation = 0usize;
    let limit = SWEEPS_PER_EIGENVALUE * n;
    while hi > 0 {
        // The active block is [lo, hi]: find the last negligible subdiagonal entry.
        let mut lo = 0;
        for k in (1..=hi).rev() {
            let sub = t[(k, k - 1)].norm();
            let mut scale = t[(k, k)].norm() + t[(k - 1, k - 1)].norm();
            if scale == 0.0 {
                scale = t.as_ref().norm_max();
            }
            if sub <= f64::EPSILON * scale {
                t[(k, k - 1)] = c64::new(0.0, 0.0);
                lo = k;
                break;
            }
        }
        if lo == hi {
            hi -= 1;
            since_deflation = 0;
            continue;
        }
        sweeps += 1;
        since_deflation += 1;
        if sweeps > limit {
            return Err(DesignError::NoConvergence {
                what: "complex Schur decomposition",
            });
        }
        let mut shift = wilkinson_shift(
            t[(hi - 1, hi - 1)],
            t[(hi - 1, hi)],
            t[(hi, hi - 1)],
            t[(hi, hi)],
        );
        if since_deflation % 10 == 0 {
            // An exceptional shift breaks a cycle.
            shift = t[(hi, hi)] + c64::new(0.75 * t[(hi, hi - 1)].norm(), 0.0);
        }
        // One implicit QR sweep on the active block, chasing the bulge with Givens rotations.
        let mut x = t[(lo, lo)] - shift;
        let mut y = t[(lo + 1, lo)];
        for k in lo..hi {
            if k > lo {
                x = t[(k, k - 1)];
                y = t[(k + 1, k - 1)];
            }
            let (c, s) = givens(x, y);
            let first = if k > lo { k - 1 } else { k };
            rotate_rows(&mut t, k, c, s, first..n);
            if k > lo {
                t[(k + 1, k - 1)] = c64::new(0.0, 0.0);
            }
            let last = (k + 2).min(hi);
            rotate_cols(&mut t, k, c, s, 0..last + 1);
            rotate_cols(&mut z, k, c, s, 0..n);
        }
    }
    Ok(ComplexSchur { t, z })
}

/// Reorders a Schur form so that the eigenvalues selected by `first` lead the diagonal
/// (their relative order kept), returning how many were selected.
pub(crate) fn reorder(schur: &mut ComplexSchur, first: impl Fn(c64) -> bool) -> usize {
    let n = schur.t.nrows();
    let mut target = 0usize;
    for j in 0..n {
        if !first(schur.t[(j, j)]) {
            continue;
        }
        // Move the eigenvalue at j up to `target` by adjacent swaps.
        let mut k = j;
        while k > target {
            swap_adjacent(schur, k - 1);
            k -= 1;
        }
        target += 1;
    }
    target
}

/// Swaps the diagonal entries k and k+1 of T by a unitary similarity.
fn swap_adjacent(schur: &mut ComplexSchur, k: usize) {
    let n = schur.t.nrows();
    let t11 = schur.t[(k, k)];
    let t22 = schur.t[(k + 1, k + 1)];
    let (c, s) = givens(schur.t[(k, k + 1)], t22 - t11);
    rotate_rows(&mut schur.t, k, c, s, k + 2..n);
    rotate_cols(&mut schur.t, k, c, s, 0..k);
    schur.t[(k, k)] = t22;
    schur.t[(k + 1, k + 1)] = t11;
    rotate_cols(&mut schur.z, k, c, s, 0..n);
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn reconstruction_error(m: &Mat<f64>, s: &ComplexSchur) -> f64 {
        let n = m.nrows();
        let mc = Mat::<c64>::from_fn(n, n, |i, j| c64::new(m[(i, j)], 0.0));
        let back = &s.z * &s.t * s.z.adjoint();
        let unit = s.z.adjoint() * &s.z - Mat::<c64>::identity(n, n);
        let mut lower = 0.0_f64;
        for j in 0..n {
            for i in j + 1..n {
                lower = lower.max(s.t[(i, j)].norm());
            }
        }
        ((back - mc).norm_l2() / m.norm_l2())
            .max(unit.norm_l2())
            .max(lower)
    }

    #[test]
    fn random_matrices_are_triangularised_and_reordered() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for n in [1usize, 2, 3, 5, 10, 40, 100] {
            let m = Mat::<f64>::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
            let mut s = complex_schur(m.as_ref()).unwrap();
            assert!(reconstruction_error(&m, &s) < 1e-13 * n as f64, "n = {n}");
            let stable = reorder(&mut s, |l| l.re < 0.0);
            assert!(
                reconstruction_error(&m, &s) < 1e-13 * n as f64,
                "n = {n} reordered"
            );
            let ev = s.eigenvalues();
            assert!(ev.iter().take(stable).all(|l| l.re < 0.0));
            assert!(ev.iter().skip(stable).all(|l| l.re >= 0.0));
            // Independent: the same spectrum as faer's eigenvalues.
            let mut ours: Vec<_> = ev.clone();
            let mut theirs = m.eigenvalues().unwrap();
            crate::dense::sort_eigenvalues(&mut ours);
            crate::dense::sort_eigenvalues(&mut theirs);
            assert!(crate::dense::relative_spectrum_distance(&ours, &theirs) < 1e-10);
        }
    }
}
