//! Dense-matrix helpers on faer shared by the design algorithms: building matrices from rows,
//! validation, numerical rank, orthonormal bases, eigenvalues, and the one place where faer
//! and nalgebra matrices are converted into each other.

use faer::{Mat, MatRef};
use nalgebra::{DMatrix, SMatrix};
use num_complex::Complex64;

use crate::DesignError;

/// Relative tolerance multiplier used for numerical rank decisions: singular values below
/// `RANK_EPS_FACTOR · max(rows, cols) · ε · σ_max` count as zero.
pub(crate) const RANK_EPS_FACTOR: f64 = 10.0;

/// Builds a matrix from rows given as slices, rejecting ragged or non-finite input.
///
/// ```
/// let a = vs_design::dense::from_rows("A", &[&[0.0, 1.0], &[-2.0, -3.0]])?;
/// assert_eq!(a.nrows(), 2);
/// # Ok::<(), vs_design::DesignError>(())
/// ```
pub fn from_rows(what: &'static str, rows: &[&[f64]]) -> Result<Mat<f64>, DesignError> {
    let n_rows = rows.len();
    let n_cols = rows.first().map_or(0, |r| r.len());
    for (row, r) in rows.iter().enumerate() {
        if r.len() != n_cols {
            return Err(DesignError::RaggedRows {
                what,
                row,
                len: r.len(),
                expected: n_cols,
            });
        }
    }
    let mut m = Mat::zeros(n_rows, n_cols);
    for (i, r) in rows.iter().enumerate() {
        for (j, &entry) in r.iter().enumerate() {
            m[(i, j)] = entry;
        }
    }
    check_finite(what, m.as_ref())?;
    Ok(m)
}

/// Rejects a matrix with a NaN or infinite entry, naming the first one found.
pub fn check_finite(what: &'static str, m: MatRef<'_, f64>) -> Result<(), DesignError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let value = m[(i, j)];
            if !value.is_finite() {
                return Err(DesignError::NonFinite {
                    what,
                    row: i,
                    col: j,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// Checks that `m` has the given shape.
///
/// # Errors
/// [`DesignError::DimensionMismatch`] naming `what`, the expected and the given shape.
pub fn check_shape(
    what: &'static str,
    m: MatRef<'_, f64>,
    expected_rows: usize,
    expected_cols: usize,
) -> Result<(), DesignError> {
    if m.nrows() != expected_rows || m.ncols() != expected_cols {
        return Err(DesignError::DimensionMismatch {
            what,
            expected_rows,
            expected_cols,
            rows: m.nrows(),
            cols: m.ncols(),
        });
    }
    Ok(())
}

/// Checks that `m` is square and returns its order.
pub(crate) fn check_square(what: &'static str, m: MatRef<'_, f64>) -> Result<usize, DesignError> {
    if m.nrows() != m.ncols() {
        return Err(DesignError::NotSquare {
            what,
            rows: m.nrows(),
            cols: m.ncols(),
        });
    }
    Ok(m.nrows())
}

/// Singular values of `m`, largest first.
pub(crate) fn singular_values(m: MatRef<'_, f64>) -> Result<Vec<f64>, DesignError> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Ok(Vec::new());
    }
    let mut s = m
        .singular_values()
        .map_err(|_| DesignError::NoConvergence {
            what: "singular value decomposition",
        })?;
    s.sort_by(|x, y| y.total_cmp(x));
    Ok(s)
}

/// The default absolute rank tolerance for a matrix with the given singular values.
pub(crate) fn rank_tolerance(rows: usize, cols: usize, sigma: &[f64]) -> f64 {
    let sigma_max = sigma.first().copied().unwrap_or(0.0);
    RANK_EPS_FACTOR * (rows.max(cols) as f64) * f64::EPSILON * sigma_max
}

/// Numerical rank: the number of singular values above `tolerance`.
pub(crate) fn rank_with(sigma: &[f64], tolerance: f64) -> usize {
    sigma.iter().filter(|&&s| s > tolerance).count()
}

/// Reciprocal condition number σ_min / σ_max of a square matrix (0 for a singular or empty one).
pub(crate) fn rcond(m: MatRef<'_, f64>) -> Result<f64, DesignError> {
    let s = singular_values(m)?;
    match (s.first(), s.last()) {
        (Some(&max), Some(&min)) if max > 0.0 => Ok(min / max),
        _ => Ok(0.0),
    }
}

/// Returns `m⁻¹` (full-pivot LU), or [`DesignError::Singular`] naming `what` when its reciprocal
/// condition (from the SVD) is below `min_rcond`; [`DesignError::InvalidOption`] when
/// `min_rcond` is negative or not finite.
pub fn inverse(
    what: &'static str,
    m: MatRef<'_, f64>,
    min_rcond: f64,
) -> Result<Mat<f64>, DesignError> {
    check_square(what, m)?;
    if !(min_rcond.is_finite() && min_rcond >= 0.0) {
        return Err(DesignError::InvalidOption {
            name: "min_rcond",
            requirement: "finite and non-negative",
            value: min_rcond,
        });
    }
    let r = rcond(m)?;
    if r.is_nan() || r <= min_rcond {
        return Err(DesignError::Singular { what, rcond: r });
    }
    use faer::linalg::solvers::DenseSolveCore;
    Ok(m.full_piv_lu().inverse())
}

/// An orthonormal basis of the null space of `m` (right singular vectors of the singular
/// values at or below `tolerance`).
pub(crate) fn null_space(m: MatRef<'_, f64>, tolerance: f64) -> Result<Mat<f64>, DesignError> {
    let n = m.ncols();
    if m.nrows() == 0 {
        return Ok(Mat::identity(n, n));
    }
    let svd = m.svd().map_err(|_| DesignError::NoConvergence {
        what: "singular value decomposition",
    })?;
    let s = svd.S().column_vector();
    let r = (0..s.nrows()).filter(|&i| s[i] > tolerance).count();
    Ok(svd.V().subcols(r, n - r).to_owned())
}

/// Eigenvalues of a real square matrix, sorted by real part, then imaginary part.
pub fn eigenvalues(m: MatRef<'_, f64>) -> Result<Vec<Complex64>, DesignError> {
    check_square("matrix", m)?;
    if m.nrows() == 0 {
        return Ok(Vec::new());
    }
    check_finite("matrix", m)?;
    let mut ev = m.eigenvalues().map_err(|_| DesignError::NoConvergence {
        what: "eigenvalue decomposition",
    })?;
    sort_eigenvalues(&mut ev);
    Ok(ev)
}

/// Sorts eigenvalues by real part, then by imaginary part (a stable, documented order).
pub fn sort_eigenvalues(ev: &mut [Complex64]) {
    ev.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
}

/// Largest distance between two multisets of eigenvalues under the best one-to-one matching,
/// divided by `max(1, max |requested|)`.
///
/// The matching is greedy on the sorted distance table, which is exact for well-separated
/// sets and an upper bound otherwise.
pub fn relative_spectrum_distance(achieved: &[Complex64], requested: &[Complex64]) -> f64 {
    if achieved.len() != requested.len() {
        return f64::INFINITY;
    }
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(achieved.len() * requested.len());
    for (i, a) in achieved.iter().enumerate() {
        for (j, r) in requested.iter().enumerate() {
            pairs.push(((a - r).norm(), i, j));
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut used_a = vec![false; achieved.len()];
    let mut used_r = vec![false; requested.len()];
    let mut worst = 0.0_f64;
    let mut matched = 0;
    for (d, i, j) in pairs {
        if matched == achieved.len() {
            break;
        }
        let (Some(a_used), Some(r_used)) = (used_a.get_mut(i), used_r.get_mut(j)) else {
            continue;
        };
        if *a_used || *r_used {
            continue;
        }
        *a_used = true;
        *r_used = true;
        matched += 1;
        worst = worst.max(d);
    }
    let scale = requested.iter().map(|r| r.norm()).fold(1.0_f64, f64::max);
    worst / scale
}

/// Frobenius norm.
pub(crate) fn frobenius(m: MatRef<'_, f64>) -> f64 {
    m.norm_l2()
}

/// Converts a faer matrix into a dynamically sized nalgebra matrix.
pub fn to_nalgebra(m: MatRef<'_, f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// Converts a dynamically sized nalgebra matrix into a faer matrix, rejecting non-finite
/// entries.
pub fn from_nalgebra(what: &'static str, m: &DMatrix<f64>) -> Result<Mat<f64>, DesignError> {
    let out = Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)]);
    check_finite(what, out.as_ref())?;
    Ok(out)
}

/// Converts a faer matrix into a fixed-size nalgebra matrix for the run-time loop, checking
/// the dimensions.
pub fn to_static<const R: usize, const C: usize>(
    what: &'static str,
    m: MatRef<'_, f64>,
) -> Result<SMatrix<f64, R, C>, DesignError> {
    check_shape(what, m, R, C)?;
    Ok(SMatrix::from_fn(|i, j| m[(i, j)]))
}

/// Converts a fixed-size nalgebra matrix into a faer matrix.
pub fn from_static<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Mat<f64> {
    Mat::from_fn(R, C, |i, j| m[(i, j)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_rows_rejects_ragged_and_non_finite() {
        assert!(matches!(
            from_rows("A", &[&[1.0, 2.0], &[3.0]]),
            Err(DesignError::RaggedRows {
                row: 1,
                len: 1,
                expected: 2,
                ..
            })
        ));
        assert!(matches!(
            from_rows("A", &[&[1.0, f64::NAN]]),
            Err(DesignError::NonFinite { row: 0, col: 1, .. })
        ));
    }

    #[test]
    fn eigenvalues_of_companion_matrix() {
        // s² + 3 s + 2 = (s + 1)(s + 2)
        let a = from_rows("A", &[&[0.0, 1.0], &[-2.0, -3.0]]).unwrap();
        let ev = eigenvalues(a.as_ref()).unwrap();
        assert!((ev[0].re + 2.0).abs() < 1e-12 && (ev[1].re + 1.0).abs() < 1e-12);
    }

    #[test]
    fn spectrum_distance_matches_permutations() {
        let a = [Complex64::new(-1.0, 0.0), Complex64::new(-2.0, 0.0)];
        let b = [Complex64::new(-2.0, 0.0), Complex64::new(-1.0, 1e-3)];
        let d = relative_spectrum_distance(&a, &b);
        assert!((d - 1e-3 / 2.0).abs() < 1e-15);
    }

    #[test]
    fn inverse_refuses_a_bad_tolerance() {
        let a = from_rows("M", &[&[1.0, 2.0], &[2.0, 4.0]]).unwrap();
        for bad in [f64::NAN, -1.0, f64::INFINITY] {
            assert!(matches!(
                inverse("M", a.as_ref(), bad),
                Err(DesignError::InvalidOption {
                    name: "min_rcond",
                    ..
                })
            ));
        }
    }

    #[test]
    fn inverse_refuses_singular() {
        let a = from_rows("M", &[&[1.0, 2.0], &[2.0, 4.0]]).unwrap();
        assert!(matches!(
            inverse("M", a.as_ref(), 1e-12),
            Err(DesignError::Singular { what: "M", .. })
        ));
    }
}
