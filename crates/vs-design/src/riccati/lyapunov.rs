//! Lyapunov equations `Aᵀ Z + Z A = F` and their adjoints `A Z + Z Aᵀ = F` by the method of
//! Bartels and Stewart (Comm. ACM 15(9), 1972): with the complex Schur form `A = U T Uᴴ` the
//! equation becomes `Tᴴ Y + Y T = Uᴴ F U`, solved column by column by triangular
//! substitution, and `Z = U Y Uᴴ`.
//!
//! These solves are the inner step of the Newton refinement of a Riccati solution
//! (Kleinman, IEEE TAC 13(1), 1968) and of the estimate of `‖Ω⁻¹‖` for its condition number.

use faer::{Mat, MatRef, c64};

use super::schur::{ComplexSchur, complex_schur};
use crate::DesignError;
use crate::dense::{check_finite, check_shape, check_square};

/// Solves the Lyapunov equation `Aᵀ Z + Z A = F` for a real square A and F of its order
/// (Bartels and Stewart's method on the complex Schur form of A). For a stable A and
/// `F = −Q` with Q symmetric positive definite, Z is the symmetric positive definite P of
/// the Lyapunov function `xᵀ P x` of `ẋ = A x`.
///
/// # Errors
/// [`DesignError::NotSquare`] or [`DesignError::Empty`] naming `A`;
/// [`DesignError::DimensionMismatch`] naming `F`; [`DesignError::NonFinite`] naming `A` or
/// `F`; [`DesignError::Singular`] naming `"Lyapunov operator"` when two eigenvalues of A
/// mirror each other across the imaginary axis (`λ_i + λ̄_j = 0`), so that the solution is
/// not unique.
///
/// ```
/// use vs_design::dense::from_rows;
/// use vs_design::riccati::solve_lyapunov;
/// // A = −2 I, F = −I: Z = I/4.
/// let a = from_rows("A", &[&[-2.0, 0.0], &[0.0, -2.0]])?;
/// let f = from_rows("F", &[&[-1.0, 0.0], &[0.0, -1.0]])?;
/// let z = solve_lyapunov(a.as_ref(), f.as_ref())?;
/// assert!((z[(0, 0)] - 0.25).abs() < 1e-15 && z[(0, 1)].abs() < 1e-15);
/// # Ok::<(), vs_design::DesignError>(())
/// ```
pub fn solve_lyapunov(a: MatRef<'_, f64>, f: MatRef<'_, f64>) -> Result<Mat<f64>, DesignError> {
    let n = check_square("A", a)?;
    if n == 0 {
        return Err(DesignError::Empty { what: "A" });
    }
    check_shape("F", f, n, n)?;
    check_finite("A", a)?;
    check_finite("F", f)?;
    let schur = complex_schur(a)?;
    solve(&schur, f, Side::Transposed, "Lyapunov operator")
}

/// Which of the two equations to solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Side {
    /// `Aᵀ Z + Z A = F`.
    Transposed,
    /// `A Z + Z Aᵀ = F`.
    Direct,
}

/// Solves the Lyapunov equation of `side` for the real matrix whose Schur form is `schur`.
///
/// A denominator `λ̄_i + λ_j` (or `λ_i + λ̄_j`) below `tiny` means the operator is singular
/// (two eigenvalues mirror each other across the imaginary axis): `Singular` naming
/// `what`.
pub(crate) fn solve(
    schur: &ComplexSchur,
    f: MatRef<'_, f64>,
    side: Side,
    what: &'static str,
) -> Result<Mat<f64>, DesignError> {
    let n = f.nrows();
    let u = &schur.z;
    let fc = Mat::<c64>::from_fn(n, n, |i, j| c64::new(f[(i, j)], 0.0));
    let rhs = u.adjoint() * &fc * u;
    let y = solve_triangular(schur, &rhs, side, what)?;
    let zc = u * &y * u.adjoint();
    Ok(Mat::from_fn(n, n, |i, j| zc[(i, j)].re))
}

/// The same equation in the coordinates of the Schur form: with `A = U T Uᴴ`, `Ẑ = Uᴴ Z U`
/// and `F̂ = Uᴴ F U`, `Tᴴ Ẑ + Ẑ T = F̂` (`Transposed`) or `T Ẑ + Ẑ Tᴴ = F̂` (`Direct`), solved
/// column by column; the map is unitary, so Frobenius norms are those of the original
/// equation. Errors as [`solve`].
pub(crate) fn solve_triangular(
    schur: &ComplexSchur,
    rhs: &Mat<c64>,
    side: Side,
    what: &'static str,
) -> Result<Mat<c64>, DesignError> {
    let t = &schur.t;
    let n = t.nrows();
    let scale = t.as_ref().norm_max().max(f64::MIN_POSITIVE);
    let tiny = f64::EPSILON * scale;
    let zero = c64::new(0.0, 0.0);
    let mut y = Mat::<c64>::zeros(n, n);
    let mut r = vec![zero; n];
    // The denominator of least modulus (tracked by its squared modulus, no `hypot` per entry).
    let mut worst_sq = f64::INFINITY;
    let mut worst_den = c64::new(f64::INFINITY, 0.0);
    let mut track = |den: c64| {
        let d2 = den.norm_sqr();
        if d2 < worst_sq || d2.is_nan() {
            worst_sq = d2;
            worst_den = den;
        }
    };
    match side {
        Side::Transposed => {
            // (Tᴴ + t_jj I) y_j = rhs_j − Σ_{k<j} y_k t_kj, by forward substitution; column i
            // of T holds the entries t_li (l < i) of row i of Tᴴ.
            for j in 0..n {
                r.copy_from_slice(rhs.col_as_slice(j));
                let tj = t.col_as_slice(j);
                for (k, &t_kj) in tj.iter().enumerate().take(j) {
                    for (ri, yk) in r.iter_mut().zip(y.col_as_slice(k)) {
                        *ri -= yk * t_kj;
                    }
                }
                let t_jj = t[(j, j)];
                for i in 0..n {
                    let ti = t.col_as_slice(i);
                    let (done, rest) = r.split_at_mut(i);
                    let mut acc = c64::new(0.0, 0.0);
                    for (t_li, y_l) in ti.iter().zip(done.iter()) {
                        acc += t_li.conj() * y_l;
                    }
                    let den = t[(i, i)].conj() + t_jj;
                    track(den);
                    if let Some(ri) = rest.first_mut() {
                        *ri = (*ri - acc) / den;
                    }
                }
                y.col_as_slice_mut(j).copy_from_slice(&r);
            }
        }
        Side::Direct => {
            // (T + t̄_jj I) y_j = rhs_j − Σ_{k>j} y_k t̄_jk, by backward substitution, column
            // by column of T.
            for j in (0..n).rev() {
                r.copy_from_slice(rhs.col_as_slice(j));
                for k in j + 1..n {
                    let t_jk = t[(j, k)].conj();
                    for (ri, yk) in r.iter_mut().zip(y.col_as_slice(k)) {
                        *ri -= yk * t_jk;
                    }
                }
                let t_jj = t[(j, j)].conj();
                for i in (0..n).rev() {
                    let ti = t.col_as_slice(i);
                    let den = t[(i, i)] + t_jj;
                    track(den);
                    let (above, rest) = r.split_at_mut(i);
                    let Some(ri) = rest.first_mut() else { continue };
                    let yi = *ri / den;
                    *ri = yi;
                    for (rl, t_li) in above.iter_mut().zip(ti.iter()) {
                        *rl -= t_li * yi;
                    }
                }
                y.col_as_slice_mut(j).copy_from_slice(&r);
            }
        }
    }
    let worst = worst_den.norm();
    if worst.is_nan() || worst <= tiny {
        return Err(DesignError::Singular {
            what,
            rcond: worst / scale,
        });
    }
    Ok(y)
}

#[cfg(test)]
mod tests {
    use super::super::schur::complex_schur;
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn both_sides_solve_their_equation() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for n in [1usize, 2, 6, 30] {
            // A stable A: a random matrix shifted left of the imaginary axis.
            let mut a = Mat::<f64>::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
            for i in 0..n {
                a[(i, i)] -= n as f64;
            }
            let f = Mat::<f64>::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
            let s = complex_schur(a.as_ref()).unwrap();
            let z = solve(&s, f.as_ref(), Side::Transposed, "test").unwrap();
            let r = a.transpose() * &z + &z * &a - &f;
            assert!(r.norm_l2() < 1e-13 * f.norm_l2() * n as f64, "n = {n}");
            let w = solve(&s, f.as_ref(), Side::Direct, "test").unwrap();
            let r = &a * &w + &w * a.transpose() - &f;
            assert!(r.norm_l2() < 1e-13 * f.norm_l2() * n as f64, "n = {n}");
        }
    }

    #[test]
    fn mirrored_eigenvalues_make_the_operator_singular() {
        let a = Mat::<f64>::from_fn(2, 2, |i, j| match (i, j) {
            (0, 0) => 1.0,
            (1, 1) => -1.0,
            _ => 0.0,
        });
        let s = complex_schur(a.as_ref()).unwrap();
        let f = Mat::<f64>::identity(2, 2);
        assert!(matches!(
            solve(&s, f.as_ref(), Side::Transposed, "Ω"),
            Err(DesignError::Singular { what: "Ω", .. })
        ));
    }

    #[test]
    fn public_solver_checks_its_input_and_gives_a_positive_definite_p() {
        // A = [0 1; −2 −3] (poles −1, −2), F = −I: P by hand from the three scalar
        // equations −4 p12 = −1, p11 − 3 p12 − 2 p22 = 0, 2 p12 − 6 p22 = −1:
        // p12 = 1/4, p22 = 1/4, p11 = 5/4.
        let a = Mat::<f64>::from_fn(2, 2, |i, j| [[0.0, 1.0], [-2.0, -3.0]][i][j]);
        let f = -Mat::<f64>::identity(2, 2);
        let p = solve_lyapunov(a.as_ref(), f.as_ref()).unwrap();
        for (i, j, v) in [(0, 0, 1.25), (0, 1, 0.25), (1, 0, 0.25), (1, 1, 0.25)] {
            assert!((p[(i, j)] - v).abs() < 1e-14, "P[{i},{j}] = {}", p[(i, j)]);
        }
        let rect = Mat::<f64>::zeros(2, 3);
        assert!(matches!(
            solve_lyapunov(rect.as_ref(), f.as_ref()),
            Err(DesignError::NotSquare { what: "A", .. })
        ));
        let empty = Mat::<f64>::zeros(0, 0);
        assert!(matches!(
            solve_lyapunov(empty.as_ref(), empty.as_ref()),
            Err(DesignError::Empty { what: "A" })
        ));
        assert!(matches!(
            solve_lyapunov(a.as_ref(), rect.as_ref()),
            Err(DesignError::DimensionMismatch { what: "F", .. })
        ));
        let mut bad = f.clone();
        bad[(1, 0)] = f64::NAN;
        assert!(matches!(
            solve_lyapunov(a.as_ref(), bad.as_ref()),
            Err(DesignError::NonFinite { what: "F", .. })
        ));
        let mirrored = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { [1.0, -1.0][i] } else { 0.0 });
        assert!(matches!(
            solve_lyapunov(mirrored.as_ref(), f.as_ref()),
            Err(DesignError::Singular {
                what: "Lyapunov operator",
                ..
            })
        ));
    }
}
