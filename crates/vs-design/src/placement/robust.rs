//! Robust multi-input pole placement: method 0 of J. Kautsky, N. K. Nichols and P. Van Dooren,
//! "Robust pole assignment in linear state feedback", Int. J. Control 41 (1985).
//!
//! With the QR factorisation `B = [U₀ U₁] [Z; 0]`, a vector x can be an eigenvector of
//! `A − B K` for λ exactly when `U₁ᵀ (A − λ I) x = 0`: x lies in the admissible subspace
//! `S_λ = ker U₁ᵀ (A − λ I)` of dimension rank(B). Method 0 sweeps over the eigenvectors and
//! replaces each `x_j` by the unit vector of `S_{λ_j}` closest to the normal of the span of
//! the others, which never decreases `|det X|` for unit columns and drives X towards a well
//! conditioned eigenvector matrix. A repeated pole (up to rank(B) copies) takes independent
//! vectors of the same subspace.
//!
//! Complex pairs are handled in complex arithmetic with conjugate symmetry enforced: the pair
//! λ, conj(λ) has the columns x, conj(x), and only x is updated. A real pole keeps a real
//! eigenvector (the real unit vector of S_λ with the largest component along the normal).
//! The gain follows from the real form `X_r = [… Re x, Im x …]`, `Λ_r` with 2×2 blocks
//! `[[a, b], [−b, a]]` for `λ = a + i b`: `K = Z⁻¹ U₀ᵀ (A − X_r Λ_r X_r⁻¹)`.

use faer::linalg::solvers::Solve;
use faer::{Col, Mat, MatRef};
use num_complex::Complex64;

use super::PartialGain;
use super::poles::{MULTIPLICITY_TOLERANCE, Slot};
use crate::DesignError;
use std::f64::consts::FRAC_1_SQRT_2;

/// Increase of `ln |det X|` (unit columns) over one sweep below which the sweeps stop.
const SWEEP_IMPROVEMENT: f64 = 1e-3;

/// Kautsky–Nichols–Van Dooren method 0 for (A, B), B of full column rank.
pub(super) fn knv0(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    slots: &[Slot],
    max_sweeps: usize,
    max_condition: f64,
) -> Result<PartialGain, DesignError> {
    let n = a.nrows();
    let r = b.ncols();
    let qr = b.qr();
    let q = qr.compute_Q();
    let z = qr.thin_R().to_owned();
    let u0 = q.subcols(0, r);
    let u1 = q.subcols(r, n - r);
    let at_u1 = a.transpose() * u1;

    // Admissible subspaces and the column of X each slot starts at.
    let mut subspaces = Vec::with_capacity(slots.len());
    let mut columns = Vec::with_capacity(slots.len());
    let mut x = Mat::<Complex64>::zeros(n, n);
    let mut col = 0usize;
    for (i, &slot) in slots.iter().enumerate() {
        let lambda = slot_value(slot);
        let s = admissible_subspace(at_u1.as_ref(), u1, lambda, n);
        // Copies of a repeated pole start from different basis vectors of the same subspace.
        let copies = slots[..i]
            .iter()
            .filter(|&&o| {
                let mu = slot_value(o);
                (mu - lambda).norm()
                    <= MULTIPLICITY_TOLERANCE * lambda.norm().max(mu.norm()).max(1.0)
            })
            .count();
        let d = s.ncols();
        let first = copies % d;
        // A pair starts from s₁ + i s₂ so that x and conj(x) are independent even when the
        // subspace has a real basis (rank B = n).
        let second = if d > 1 { (first + 1) % d } else { first };
        let i_unit = Complex64::new(0.0, 1.0);
        for k in 0..n {
            let v = match slot {
                Slot::Real(_) => s[(k, first)],
                Slot::Pair(_) if d > 1 => (s[(k, first)] + i_unit * s[(k, second)]) * FRAC_1_SQRT_2,
                Slot::Pair(_) => s[(k, first)],
            };
            x[(k, col)] = v;
            if slot.size() == 2 {
                x[(k, col + 1)] = v.conj();
            }
        }
        subspaces.push(s);
        columns.push(col);
        col += slot.size();
    }

    let (mut best_condition, mut log_det) = condition_and_log_det(x.as_ref())?;
    let mut best = x.clone();
    let mut x_inv = inverse_of(x.as_ref());
    let mut sweeps = 0;
    if n > 1 {
        for sweep in 1..=max_sweeps {
            for (i, &slot) in slots.iter().enumerate() {
                update_column(&mut x, &mut x_inv, &subspaces[i], columns[i], slot);
            }
            sweeps = sweep;
            // Refresh X⁻¹ (the rank-one updates drift over a sweep).
            x_inv = inverse_of(x.as_ref());
            let (condition, new_log_det) = condition_and_log_det(x.as_ref())?;
            if condition < best_condition {
                best_condition = condition;
                best.copy_from(&x);
            }
            // Method 0 raises |det X| (unit columns) at every step; stop when it levels off.
            let progress = new_log_det - log_det;
            log_det = new_log_det;
            if best_condition.is_finite() && progress < SWEEP_IMPROVEMENT {
                break;
            }
        }
    }
    if best_condition.is_nan() || best_condition > max_condition {
        return Err(DesignError::IllConditioned {
            what: "eigenvector matrix of the robust method",
            condition: best_condition,
            limit: max_condition,
        });
    }

    // Real form X_r, Λ_r and M = X_r Λ_r X_r⁻¹ (from X_rᵀ Mᵀ = (X_r Λ_r)ᵀ).
    let mut x_r = Mat::<f64>::zeros(n, n);
    let mut lambda_r = Mat::<f64>::zeros(n, n);
    for (i, &slot) in slots.iter().enumerate() {
        let c = columns[i];
        match slot {
            Slot::Real(l) => {
                for k in 0..n {
                    x_r[(k, c)] = best[(k, c)].re;
                }
                lambda_r[(c, c)] = l;
            }
            Slot::Pair(l) => {
                for k in 0..n {
                    x_r[(k, c)] = best[(k, c)].re;
                    x_r[(k, c + 1)] = best[(k, c)].im;
                }
                lambda_r[(c, c)] = l.re;
                lambda_r[(c, c + 1)] = l.im;
                lambda_r[(c + 1, c)] = -l.im;
                lambda_r[(c + 1, c + 1)] = l.re;
            }
        }
    }
    let rhs = (&x_r * &lambda_r).transpose().to_owned();
    let m_t = x_r.partial_piv_lu().solve_transpose(&rhs);
    let residual = a - m_t.transpose();
    let k = z.partial_piv_lu().solve(u0.transpose() * &residual);
    if (0..k.ncols()).any(|j| (0..k.nrows()).any(|i| !k[(i, j)].is_finite())) {
        return Err(DesignError::IllConditioned {
            what: "eigenvector matrix of the robust method",
            condition: f64::INFINITY,
            limit: max_condition,
        });
    }
    Ok(PartialGain {
        gain: k,
        controllability_condition: None,
        sweeps,
    })
}

/// `cond₂(X)` and `ln |det X| = Σ ln σ_i` from one set of singular values.
fn condition_and_log_det(x: MatRef<'_, Complex64>) -> Result<(f64, f64), DesignError> {
    let s = x
        .singular_values()
        .map_err(|_| DesignError::NoConvergence {
            what: "singular value decomposition",
        })?;
    let max = s.iter().copied().fold(0.0_f64, f64::max);
    let min = s.iter().copied().fold(f64::INFINITY, f64::min);
    let condition = if min > 0.0 { max / min } else { f64::INFINITY };
    let log_det = s.iter().map(|v| v.ln()).sum();
    Ok((condition, log_det))
}

fn slot_value(slot: Slot) -> Complex64 {
    match slot {
        Slot::Real(l) => Complex64::new(l, 0.0),
        Slot::Pair(l) => l,
    }
}

/// Orthonormal basis of `ker U₁ᵀ (A − λ I)`: the trailing columns of the full Q factor of
/// `(A − λ I)ᴴ U₁ = Aᵀ U₁ − conj(λ) U₁`, whose leading columns span its range.
fn admissible_subspace(
    at_u1: MatRef<'_, f64>,
    u1: MatRef<'_, f64>,
    lambda: Complex64,
    n: usize,
) -> Mat<Complex64> {
    let k = u1.ncols();
    if k == 0 {
        return Mat::from_fn(n, n, |i, j| {
            Complex64::new(if i == j { 1.0 } else { 0.0 }, 0.0)
        });
    }
    if lambda.im == 0.0 {
        let m = Mat::<f64>::from_fn(n, k, |i, j| at_u1[(i, j)] - lambda.re * u1[(i, j)]);
        let q = m.qr().compute_Q();
        return Mat::from_fn(n, n - k, |i, j| Complex64::new(q[(i, k + j)], 0.0));
    }
    let lc = lambda.conj();
    let m = Mat::<Complex64>::from_fn(n, k, |i, j| {
        Complex64::new(at_u1[(i, j)], 0.0) - lc * u1[(i, j)]
    });
    let q = m.qr().compute_Q();
    q.subcols(k, n - k).to_owned()
}

/// `X⁻¹` by LU with partial pivoting (`None` when it is not finite: X is singular).
fn inverse_of(x: MatRef<'_, Complex64>) -> Option<Mat<Complex64>> {
    use faer::linalg::solvers::DenseSolveCore;
    let inv = x.partial_piv_lu().inverse();
    let finite = (0..inv.ncols()).all(|j| {
        (0..inv.nrows()).all(|i| inv[(i, j)].re.is_finite() && inv[(i, j)].im.is_finite())
    });
    finite.then_some(inv)
}

/// The unit normal of the span of every column of X but `c`: row c of X⁻¹ is orthogonal to
/// all of them (`(X⁻¹ X)_{cj} = 0` for j ≠ c), so its conjugate is the normal. Falls back to
/// a QR of the other columns when X⁻¹ is not available.
fn normal_of_others(
    x: &Mat<Complex64>,
    x_inv: Option<&Mat<Complex64>>,
    c: usize,
) -> Col<Complex64> {
    let n = x.nrows();
    if let Some(inv) = x_inv {
        let y = Col::<Complex64>::from_fn(n, |i| inv[(c, i)].conj());
        let norm = y.norm_l2();
        if norm.is_finite() && norm > 0.0 {
            return Col::from_fn(n, |i| y[i] / norm);
        }
    }
    let others = Mat::<Complex64>::from_fn(n, n - 1, |i, j| x[(i, if j < c { j } else { j + 1 })]);
    let q = others.qr().compute_Q();
    q.col(n - 1).to_owned()
}

/// Sherman–Morrison: X⁻¹ after column `c` of X changed by `u` (X' = X + u e_cᵀ). Drops the
/// inverse (recomputed from X' on the next use) when the update is ill-conditioned.
fn replace_column_in_inverse(
    x_inv: &mut Option<Mat<Complex64>>,
    x: &Mat<Complex64>,
    c: usize,
    u: &Col<Complex64>,
) {
    let Some(inv) = x_inv.as_mut() else {
        *x_inv = inverse_of(x.as_ref());
        return;
    };
    let n = inv.nrows();
    let z = &*inv * u; // X⁻¹ u
    let denominator = Complex64::new(1.0, 0.0) + z[c];
    if denominator.norm() < 1e-8 {
        *x_inv = inverse_of(x.as_ref());
        return;
    }
    let row: Vec<Complex64> = (0..n).map(|j| inv[(c, j)]).collect();
    for j in 0..n {
        let r = row[j] / denominator;
        for i in 0..n {
            inv[(i, j)] -= z[i] * r;
        }
    }
}

/// One KNV step on the column `c` (and its conjugate partner for a pair).
fn update_column(
    x: &mut Mat<Complex64>,
    x_inv: &mut Option<Mat<Complex64>>,
    s: &Mat<Complex64>,
    c: usize,
    slot: Slot,
) {
    let n = x.nrows();
    let width = slot.size();
    // The others: every column but c (the partner of a pair stays, so x moves away from it).
    let y = normal_of_others(x, x_inv.as_ref(), c);
    let w = s.adjoint() * y;
    let candidate: Col<Complex64> = match slot {
        Slot::Pair(_) => s * &w,
        Slot::Real(_) => {
            let d = w.nrows();
            let (mut p, mut q12, mut s22) = (0.0, 0.0, 0.0);
            for i in 0..d {
                let (wr, wi) = (w[i].re, w[i].im);
                p += wr * wr;
                q12 += wr * wi;
                s22 += wi * wi;
            }
            // Top eigenvector (α, β) of [[p, q], [q, s]]: the real direction of span(Re w, Im w)
            // with the largest |wᴴ v|.
            let top = 0.5 * (p + s22) + (0.25 * (p - s22).powi(2) + q12 * q12).sqrt();
            let (alpha, beta) = if q12.abs() <= f64::MIN_POSITIVE {
                if p >= s22 { (1.0, 0.0) } else { (0.0, 1.0) }
            } else if (top - s22).abs() >= (top - p).abs() {
                (top - s22, q12)
            } else {
                (q12, top - p)
            };
            let v = Col::<Complex64>::from_fn(d, |i| {
                Complex64::new(alpha * w[i].re + beta * w[i].im, 0.0)
            });
            let mut xr = s * &v;
            for i in 0..n {
                xr[i].im = 0.0;
            }
            xr
        }
    };
    let norm = candidate.norm_l2();
    if norm.is_nan() || norm <= 1e-12 {
        return;
    }
    let new = Col::<Complex64>::from_fn(n, |i| candidate[i] / norm);
    let change = Col::<Complex64>::from_fn(n, |i| new[i] - x[(i, c)]);
    for i in 0..n {
        x[(i, c)] = new[i];
    }
    replace_column_in_inverse(x_inv, x, c, &change);
    if width == 2 {
        let change = Col::<Complex64>::from_fn(n, |i| new[i].conj() - x[(i, c + 1)]);
        for i in 0..n {
            x[(i, c + 1)] = new[i].conj();
        }
        replace_column_in_inverse(x_inv, x, c + 1, &change);
    }
}
