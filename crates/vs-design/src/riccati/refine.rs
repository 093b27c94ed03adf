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

use faer::{Mat, MatRef, c64};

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

/// The outcome of [`newton`].
pub(crate) struct Refined {
    pub(crate) x: Mat<f64>,
    pub(crate) relative_residual: f64,
    /// Steps kept.
    pub(crate) kept: usize,
    /// The Schur form of `A − G X` at the returned X, when the last step computed one.
    pub(crate) schur: Option<ComplexSchur>,
}

/// Up to `steps` Newton steps from `x`, each kept only if it lowers the relative residual.
pub(crate) fn newton(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: Mat<f64>,
    steps: usize,
) -> Result<Refined, DesignError> {
    let (mut res, mut relative) = residual(a, g, q, x.as_ref());
    let mut x = x;
    let mut kept = 0;
    let mut current_schur = None;
    for _ in 0..steps {
        if relative == 0.0 {
            break;
        }
        let schur = closed_loop_schur(a, g, x.as_ref())?;
        let minus_res = Mat::from_fn(res.nrows(), res.ncols(), |i, j| -res[(i, j)]);
        let delta = match lyapunov::solve(&schur, minus_res.as_ref(), Side::Transposed, "Ω") {
            Ok(d) => d,
            // A closed loop this close to the axis cannot be refined; keep what we have.
            Err(DesignError::Singular { .. }) => {
                current_schur = Some(schur);
                break;
            }
            Err(e) => return Err(e),
        };
        let candidate = symmetrise((&x + &delta).as_ref());
        let (cand_res, cand_rel) = residual(a, g, q, candidate.as_ref());
        if cand_rel.is_nan() || cand_rel >= relative {
            current_schur = Some(schur);
            break;
        }
        x = candidate;
        res = cand_res;
        relative = cand_rel;
        kept += 1;
    }
    Ok(Refined {
        x,
        relative_residual: relative,
        kept,
        schur: current_schur,
    })
}

/// The estimate of `‖Ω⁻¹‖` (Frobenius-induced) and the condition number κ above.
/// `schur` is the Schur form of `A − G X`.
pub(crate) fn condition(
    schur: &ComplexSchur,
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
) -> Result<(f64, f64), DesignError> {
    let n = a.nrows();
    // The power iteration runs in the coordinates of the Schur form, where Ω and its adjoint
    // are the triangular operators of `lyapunov::solve_triangular` and norms are unchanged.
    let u = &schur.z;
    let start = Mat::<c64>::from_fn(n, n, |_, _| c64::new(1.0 / n as f64, 0.0));
    let mut z = u.adjoint() * &start * u;
    let mut norm_inv = 0.0_f64;
    for _ in 0..POWER_STEPS {
        let y = match lyapunov::solve_triangular(schur, &z, Side::Transposed, "Ω") {
            Ok(y) => y,
            Err(DesignError::Singular { .. }) => return Ok((f64::INFINITY, f64::INFINITY)),
            Err(e) => return Err(e),
        };
        norm_inv = norm_inv.max(y.norm_l2());
        let w = match lyapunov::solve_triangular(schur, &y, Side::Direct, "Ω*") {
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn inverse_separation_against_the_kronecker_matrix() {
        // Ω(Z) = A_cᵀ Z + Z A_c is vec(Z) ↦ (I ⊗ A_cᵀ + A_cᵀ ⊗ I) vec(Z); ‖Ω⁻¹‖ (Frobenius
        // induced) is the reciprocal of that n²×n² matrix's smallest singular value. The power
        // iteration approaches it from below.
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for n in [1usize, 2, 4, 6] {
            let a = Mat::<f64>::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
            let g = Mat::<f64>::identity(n, n);
            let q = Mat::<f64>::identity(n, n);
            // X = 2I: A_c = A − 2I.
            let x = Mat::<f64>::from_fn(n, n, |i, j| if i == j { 2.0 } else { 0.0 });
            let ac = &a - &g * &x;
            let kron = Mat::<f64>::from_fn(n * n, n * n, |row, col| {
                let (i, j) = (row % n, row / n);
                let (k, l) = (col % n, col / n);
                let left = if j == l { ac[(k, i)] } else { 0.0 };
                let right = if i == k { ac[(l, j)] } else { 0.0 };
                left + right
            });
            let sigma = kron.singular_values().unwrap();
            let exact = 1.0 / sigma.iter().copied().fold(f64::INFINITY, f64::min);
            let schur = closed_loop_schur(a.as_ref(), g.as_ref(), x.as_ref()).unwrap();
            let (estimate, _) =
                condition(&schur, a.as_ref(), g.as_ref(), q.as_ref(), x.as_ref()).unwrap();
            assert!(
                estimate <= exact * (1.0 + 1e-10),
                "n = {n}: {estimate} > {exact}"
            );
            assert!(estimate >= 0.5 * exact, "n = {n}: {estimate} ≪ {exact}");
        }
    }
}
