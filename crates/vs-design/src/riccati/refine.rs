//! Residual, Newton refinement and condition estimate of a Riccati solution.
//!
//! - The residual `R(X) = AᵀX + XA − XGX + Q` and its relative size, as in the module docs.
//! - A Newton step (Kleinman, IEEE TAC 13(1), 1968): with `A_c = A − G X`, solve
//!   `A_cᵀ Δ + Δ A_c = −R(X)` and take `X + Δ`.
//! - The first-order relative condition number of the CARE (Kenney and Hewer, SIAM J. Control
//!   Optim. 28(1), 1990), bounded as in Byers (Contemp. Math. 47, 1985) and in Petkov,
//!   Konstantinov and Christov's estimators:
//!   `κ ≈ ‖Ω⁻¹‖ (‖Q‖_F + 2 ‖A‖_F ‖X‖_F + ‖G‖_F ‖X‖_F²) / ‖X‖_F`, where
//!   `Ω(Z) = A_cᵀ Z + Z A_c`; `‖Ω⁻¹‖` (the inverse of `sep(A_cᵀ, −A_c)`) is estimated by power
//!   iteration on `Ω⁻* Ω⁻¹`, which approaches it from below.

use faer::{Mat, MatRef};

use super::lyapunov::{self, Side};
use super::schur::{ComplexSchur, complex_schur};
use crate::DesignError;

/// Power-iteration steps of the `‖Ω⁻¹‖` estimate.
const POWER_STEPS: usize = 6;

/// `AᵀX + XA − XGX + Q` and its relative size.
pub(crate) fn residual(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
) -> (Mat<f64>, f64) {
    let atx = a.transpose() * x;
    let xa = x * a;
    let xgx = x * g * x;
    let res = &atx + &xa - &xgx + q;
    let denominator = atx.norm_l2() + xa.norm_l2() + xgx.norm_l2() + q.norm_l2();
    let relative = if denominator > 0.0 {
        res.norm_l2() / denominator
    } else {
        0.0
    };
    (res, relative)
}

/// `(M + Mᵀ)/2`.
pub(crate) fn symmetrise(m: MatRef<'_, f64>) -> Mat<f64> {
    let n = m.nrows();
    Mat::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

/// The Schur form of `A − G X`.
pub(crate) fn closed_loop_schur(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
) -> Result<ComplexSchur, DesignError> {
    let ac = a - g * x;
    complex_schur(ac.as_ref())
}

/// Up to `steps` Newton steps from `x`, each kept only if it lowers the relative residual.
/// Returns the refined X, its relative residual and the number of steps kept.
pub(crate) fn newton(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: Mat<f64>,
    steps: usize,
) -> Result<(Mat<f64>, f64, usize), DesignError> {
    let (mut res, mut relative) = residual(a, g, q, x.as_ref());
    let mut x = x;
    let mut kept = 0;
    for _ in 0..steps {
        if relative == 0.0 {
            break;
        }
        let schur = closed_loop_schur(a, g, x.as_ref())?;
        let minus_res = Mat::from_fn(res.nrows(), res.ncols(), |i, j| -res[(i, j)]);
        let delta = match lyapunov::solve(&schur, minus_res.as_ref(), Side::Transposed, "Ω") {
            Ok(d) => d,
            // A closed loop this close to the axis cannot be refined; keep what we have.
            Err(DesignError::Singular { .. }) => break,
            Err(e) => return Err(e),
        };
        let candidate = symmetrise((&x + &delta).as_ref());
        let (cand_res, cand_rel) = residual(a, g, q, candidate.as_ref());
        if cand_rel.is_nan() || cand_rel >= relative {
            break;
        }
        x = candidate;
        res = cand_res;
        relative = cand_rel;
        kept += 1;
    }
    Ok((x, relative, kept))
}

/// The estimate of `‖Ω⁻¹‖` (Frobenius-induced) and the condition number κ above.
pub(crate) fn condition(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
) -> Result<(f64, f64), DesignError> {
    let n = a.nrows();
    let schur = closed_loop_schur(a, g, x)?;
    let mut z = Mat::<f64>::from_fn(n, n, |_, _| 1.0 / n as f64);
    let mut norm_inv = 0.0_f64;
    for _ in 0..POWER_STEPS {
        let y = match lyapunov::solve(&schur, z.as_ref(), Side::Transposed, "Ω") {
            Ok(y) => y,
            Err(DesignError::Singular { .. }) => return Ok((f64::INFINITY, f64::INFINITY)),
            Err(e) => return Err(e),
        };
        norm_inv = norm_inv.max(y.norm_l2());
        let w = match lyapunov::solve(&schur, y.as_ref(), Side::Direct, "Ω*") {
            Ok(w) => w,
            Err(DesignError::Singular { .. }) => return Ok((f64::INFINITY, f64::INFINITY)),
            Err(e) => return Err(e),
        };
        let wn = w.norm_l2();
        if !(wn > 0.0 && wn.is_finite()) {
            break;
        }
        z = Mat::from_fn(n, n, |i, j| w[(i, j)] / wn);
    }
    let nx = x.norm_l2();
    let kappa = if nx > 0.0 {
        norm_inv * (q.norm_l2() + 2.0 * a.norm_l2() * nx + g.norm_l2() * nx * nx) / nx
    } else {
        f64::INFINITY
    };
    Ok((norm_inv, kappa))
}
