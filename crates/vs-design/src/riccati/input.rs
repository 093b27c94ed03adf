//! Checks of the data of a Riccati equation: shapes, finiteness, symmetry and definiteness of
//! the weights, and the weight-free form `G = B R⁻¹ Bᵀ` used by the solver.

use faer::{Mat, MatRef, Side};

use super::CareOptions;
use crate::DesignError;
use crate::dense::{check_finite, check_shape, check_square};

/// Validated data: dimensions and `G = B R⁻¹ Bᵀ`.
pub(crate) struct Checked {
    pub(crate) n: usize,
    pub(crate) g: Mat<f64>,
    /// `R⁻¹ Bᵀ` (m×n), so that the gain is `K = R⁻¹ Bᵀ X`.
    pub(crate) r_inv_bt: Mat<f64>,
}

fn check_symmetric(
    what: &'static str,
    m: MatRef<'_, f64>,
    tolerance: f64,
) -> Result<(), DesignError> {
    let n = m.nrows();
    let scale = m.norm_max();
    let mut asymmetry = 0.0_f64;
    for j in 0..n {
        for i in j + 1..n {
            asymmetry = asymmetry.max((m[(i, j)] - m[(j, i)]).abs());
        }
    }
    if asymmetry > tolerance * scale {
        return Err(DesignError::NotSymmetric {
            what,
            asymmetry,
            tolerance: tolerance * scale,
        });
    }
    Ok(())
}

fn symmetric_part(m: MatRef<'_, f64>) -> Mat<f64> {
    let n = m.nrows();
    Mat::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

fn extreme_eigenvalues(what: &'static str, m: MatRef<'_, f64>) -> Result<(f64, f64), DesignError> {
    let ev = symmetric_part(m)
        .self_adjoint_eigenvalues(Side::Lower)
        .map_err(|_| DesignError::NoConvergence {
            what: "symmetric eigenvalue decomposition",
        })?;
    let min = ev.iter().copied().fold(f64::INFINITY, f64::min);
    let max_abs = ev.iter().fold(0.0_f64, |acc, x| acc.max(x.abs()));
    if min.is_nan() {
        return Err(DesignError::NoConvergence { what });
    }
    Ok((min, max_abs))
}

/// Checks (A, B, Q, R) and the options, and forms G.
pub(crate) fn check(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    options: &CareOptions,
) -> Result<Checked, DesignError> {
    options.validate()?;
    let n = check_square("A", a)?;
    if n == 0 {
        return Err(DesignError::Empty { what: "A" });
    }
    let m = b.ncols();
    if m == 0 {
        return Err(DesignError::Empty { what: "B" });
    }
    check_shape("B", b, n, m)?;
    check_shape("Q", q, n, n)?;
    check_shape("R", r, m, m)?;
    check_finite("A", a)?;
    check_finite("B", b)?;
    check_finite("Q", q)?;
    check_finite("R", r)?;
    check_symmetric("Q", q, options.symmetry_tolerance)?;
    check_symmetric("R", r, options.symmetry_tolerance)?;
    let (q_min, q_max) = extreme_eigenvalues("Q", q)?;
    let q_tol = options.definiteness_tolerance * q_max;
    if q_min < -q_tol {
        return Err(DesignError::NotPositiveSemidefinite {
            what: "Q",
            min_eigenvalue: q_min,
            tolerance: q_tol,
        });
    }
    let (r_min, r_max) = extreme_eigenvalues("R", r)?;
    if r_min.is_nan() || r_min <= options.definiteness_tolerance * r_max {
        return Err(DesignError::NotPositiveDefinite {
            what: "R",
            min_eigenvalue: r_min,
            tolerance: options.definiteness_tolerance * r_max,
        });
    }
    let r_sym = symmetric_part(r);
    let llt = r_sym
        .llt(Side::Lower)
        .map_err(|_| DesignError::NotPositiveDefinite {
            what: "R",
            min_eigenvalue: r_min,
            tolerance: options.definiteness_tolerance * r_max,
        })?;
    use faer::linalg::solvers::Solve;
    let r_inv_bt = llt.solve(b.transpose());
    let g = symmetric_part((b * &r_inv_bt).as_ref());
    crate::dense::check_finite("B R⁻¹ Bᵀ", g.as_ref())?;
    Ok(Checked { n, g, r_inv_bt })
}
