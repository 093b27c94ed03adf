//! Invariant zeros of a square system (A, B, C, D), needed by paper B's Assumption 2.1 (all
//! invariant zeros in the open left half-plane).
//!
//! The zeros are the finite generalised eigenvalues of the Rosenbrock pencil
//!
//! ```text
//! [A  B]       [I  0]
//! [C  D]  − λ  [0  0]
//! ```
//!
//! computed by the QZ algorithm. When D = 0 and CB is nonsingular they are also the
//! eigenvalues of the zero dynamics, i.e. of the sliding motion on `C x = 0`
//! ([`crate::sliding`]); [`zero_dynamics_zeros`] computes them that way, as a cross-check.

use faer::Mat;
use num_complex::Complex64;

use crate::dense::{frobenius, sort_eigenvalues};
use crate::sliding::sliding_mode_analysis;
use crate::{DesignError, StateSpace};

/// A generalised eigenvalue α/β counts as infinite when `|β| ≤ INFINITE_RATIO · (|α| + |β|)`,
/// i.e. zeros beyond about 10¹⁰ in magnitude are not reported.
const INFINITE_RATIO: f64 = 1e-10;

/// Invariant zeros of a square system from the Rosenbrock pencil, sorted.
///
/// # Errors
/// [`DesignError::DimensionMismatch`] when the system is not square (p ≠ m);
/// [`DesignError::DegenerateZeros`] when the pencil is singular (the system's normal rank is
/// deficient, so every λ is a zero); [`DesignError::NoConvergence`] if QZ fails.
///
/// ```
/// use vs_design::{StateSpace, dense::from_rows, zeros::invariant_zeros};
/// // G(s) = (s + 2) / ((s + 1)(s + 3)) in observable companion form.
/// let sys = StateSpace::strictly_proper(
///     from_rows("A", &[&[-4.0, 1.0], &[-3.0, 0.0]])?,
///     from_rows("B", &[&[1.0], &[2.0]])?,
///     from_rows("C", &[&[1.0, 0.0]])?,
/// )?;
/// let z = invariant_zeros(&sys)?;
/// assert_eq!(z.len(), 1);
/// assert!((z[0].re + 2.0).abs() < 1e-10);
/// # Ok::<(), vs_design::DesignError>(())
/// ```
pub fn invariant_zeros(sys: &StateSpace) -> Result<Vec<Complex64>, DesignError> {
    let (n, m, p) = (sys.n_states(), sys.n_inputs(), sys.n_outputs());
    if p != m {
        return Err(DesignError::DimensionMismatch {
            what: "C",
            expected_rows: m,
            expected_cols: n,
            rows: p,
            cols: n,
        });
    }
    let k = n + m;
    let mut f = Mat::<f64>::zeros(k, k);
    f.as_mut().submatrix_mut(0, 0, n, n).copy_from(sys.a());
    f.as_mut().submatrix_mut(0, n, n, m).copy_from(sys.b());
    f.as_mut().submatrix_mut(n, 0, m, n).copy_from(sys.c());
    f.as_mut().submatrix_mut(n, n, m, m).copy_from(sys.d());
    let mut e = Mat::<f64>::zeros(k, k);
    for i in 0..n {
        e[(i, i)] = 1.0;
    }
    let scale = frobenius(f.as_ref()).max(1.0);
    let gevd = f
        .generalized_eigen(e.as_ref())
        .map_err(|_| DesignError::NoConvergence {
            what: "QZ decomposition",
        })?;
    let alpha = gevd.S_a().column_vector();
    let beta = gevd.S_b().column_vector();
    let mut zeros = Vec::new();
    let degenerate_tol = 1e3 * f64::EPSILON * scale;
    for i in 0..k {
        let (a, b) = (alpha[i], beta[i]);
        if a.norm() <= degenerate_tol && b.norm() <= degenerate_tol {
            return Err(DesignError::DegenerateZeros);
        }
        if b.norm() > INFINITE_RATIO * (a.norm() + b.norm()) {
            zeros.push(a / b);
        }
    }
    sort_eigenvalues(&mut zeros);
    Ok(zeros)
}

/// Invariant zeros as the eigenvalues of the zero dynamics, for D = 0 and CB nonsingular:
/// the n − m eigenvalues of `(I − B (CB)⁻¹ C) A` on null(C).
///
/// # Errors
/// [`DesignError::DimensionMismatch`] for a non-square system or a nonzero D (reported on
/// `D`); [`DesignError::Singular`] when CB is singular.
pub fn zero_dynamics_zeros(sys: &StateSpace) -> Result<Vec<Complex64>, DesignError> {
    let (n, m, p) = (sys.n_states(), sys.n_inputs(), sys.n_outputs());
    if p != m {
        return Err(DesignError::DimensionMismatch {
            what: "C",
            expected_rows: m,
            expected_cols: n,
            rows: p,
            cols: n,
        });
    }
    sys.require_strictly_proper("the zero-dynamics method")?;
    let analysis = sliding_mode_analysis(sys.a(), sys.b(), sys.c())?;
    Ok(analysis.sliding_eigenvalues().to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dense::{from_rows, relative_spectrum_distance};

    fn mat(rows: &[&[f64]]) -> Mat<f64> {
        from_rows("test", rows).unwrap()
    }

    #[test]
    fn pencil_and_zero_dynamics_agree_on_a_mimo_system() {
        let sys = StateSpace::strictly_proper(
            mat(&[
                &[-1.0, 0.5, 0.0, 0.2],
                &[0.0, -2.0, 1.0, 0.0],
                &[0.3, 0.0, -3.0, 1.0],
                &[0.0, 0.1, 0.0, -0.5],
            ]),
            mat(&[&[1.0, 0.0], &[0.0, 1.0], &[0.5, 0.0], &[0.0, 0.3]]),
            mat(&[&[1.0, 0.0, 1.0, 0.0], &[0.0, 1.0, 0.0, 1.0]]),
        )
        .unwrap();
        let z1 = invariant_zeros(&sys).unwrap();
        let z2 = zero_dynamics_zeros(&sys).unwrap();
        assert_eq!(z1.len(), 2);
        assert!(relative_spectrum_distance(&z1, &z2) < 1e-10);
    }

    #[test]
    fn feedthrough_shifts_zero() {
        // G(s) = 1/(s + 1) + 1 = (s + 2)/(s + 1): zero at −2.
        let sys = StateSpace::new(
            mat(&[&[-1.0]]),
            mat(&[&[1.0]]),
            mat(&[&[1.0]]),
            mat(&[&[1.0]]),
        )
        .unwrap();
        let z = invariant_zeros(&sys).unwrap();
        assert_eq!(z.len(), 1);
        assert!((z[0].re + 2.0).abs() < 1e-12);
        assert_eq!(
            zero_dynamics_zeros(&sys),
            Err(DesignError::NonzeroFeedthrough {
                what: "the zero-dynamics method",
                row: 0,
                col: 0,
                value: 1.0,
            })
        );
    }

    #[test]
    fn non_square_and_degenerate_systems_are_refused() {
        let sys = StateSpace::strictly_proper(
            mat(&[&[-1.0, 0.0], &[0.0, -2.0]]),
            mat(&[&[1.0], &[1.0]]),
            mat(&[&[1.0, 0.0], &[0.0, 1.0]]),
        )
        .unwrap();
        assert!(matches!(
            invariant_zeros(&sys),
            Err(DesignError::DimensionMismatch { .. })
        ));
        // Two identical inputs and outputs: the transfer matrix has rank 1, normal rank deficient.
        let degenerate = StateSpace::strictly_proper(
            mat(&[&[-1.0, 0.0], &[0.0, -2.0]]),
            mat(&[&[1.0, 1.0], &[1.0, 1.0]]),
            mat(&[&[1.0, 0.0], &[1.0, 0.0]]),
        )
        .unwrap();
        assert!(matches!(
            invariant_zeros(&degenerate),
            Err(DesignError::DegenerateZeros)
        ));
    }
}
