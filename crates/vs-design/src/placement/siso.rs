//! Single-input pole placement by Ackermann's formula `K = e_nᵀ 𝒞⁻¹ p(A)`, where
//! `𝒞 = [b Ab … Aⁿ⁻¹b]` and `p(s) = Π (s − λ_i)` is the requested characteristic polynomial.
//!
//! [`ackermann`] evaluates the formula as written, solving with 𝒞, whose condition number grows
//! exponentially with n. [`controller_hessenberg`] first reduces the pair by Householder
//! reflections to `(H, β e₁) = (QᵀAQ, Qᵀb)` with H upper Hessenberg. There 𝒞 is upper
//! triangular with last diagonal entry `β h₂₁ h₃₂ … h_{n,n−1}`, so `e_nᵀ 𝒞⁻¹` is `e_nᵀ` divided
//! by that product, and `K = e_nᵀ p(H) Qᵀ / (β Π h_{k+1,k})`: nothing is inverted. The
//! divisions are interleaved with the factors of p(H) to keep the row vector well scaled.
//! Complex pairs enter as the real quadratic factor `H² − 2 Re λ H + |λ|² I`.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef};

use super::PartialGain;
use super::poles::Slot;
use crate::DesignError;
use crate::dense::singular_values;

/// Ackermann's formula on (A, b) as given, refused when `cond(𝒞) > max_condition`.
pub(super) fn ackermann(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    slots: &[Slot],
    max_condition: f64,
) -> Result<PartialGain, DesignError> {
    let n = a.nrows();
    let ctrb = krylov(a, b.col(0).iter().copied().collect());
    let condition = condition(ctrb.as_ref())?;
    if condition.is_nan() || condition > max_condition {
        return Err(DesignError::IllConditioned {
            what: "controllability matrix",
            condition,
            limit: max_condition,
        });
    }
    // wᵀ = e_nᵀ 𝒞⁻¹, i.e. 𝒞ᵀ w = e_n.
    let e_n = Mat::from_fn(n, 1, |i, _| if i + 1 == n { 1.0 } else { 0.0 });
    let w = ctrb.partial_piv_lu().solve_transpose(&e_n);
    let row: Vec<f64> = (0..n).map(|i| w[(i, 0)]).collect();
    let ones = vec![1.0; n];
    let k = row_times_polynomial(row, a, slots, &ones);
    finish(k, Some(condition))
}

/// Ackermann's formula on the controller Hessenberg form of (A, b).
pub(super) fn controller_hessenberg(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    slots: &[Slot],
) -> Result<PartialGain, DesignError> {
    let n = a.nrows();
    let (h, q, beta) = hessenberg_form(a, b);
    let mut scales: Vec<f64> = (0..n.saturating_sub(1)).map(|k| h[(k + 1, k)]).collect();
    scales.push(beta);
    let mut e_n = vec![0.0; n];
    if let Some(last) = e_n.last_mut() {
        *last = 1.0;
    }
    let k_h = row_times_polynomial(e_n, h.as_ref(), slots, &scales);
    // K = k̃ Qᵀ.
    let k: Vec<f64> = (0..n)
        .map(|j| k_h.iter().enumerate().map(|(i, k)| k * q[(j, i)]).sum())
        .collect();
    finish(k, Some(hessenberg_controllability_condition(&h, beta)?))
}

/// 2-norm condition number of the controllability matrix of (A, b), computed on the
/// controller Hessenberg form (orthogonally similar, so the singular values are the same).
pub(super) fn controllability_condition(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
) -> Result<f64, DesignError> {
    let (h, _, beta) = hessenberg_form(a, b);
    hessenberg_controllability_condition(&h, beta)
}

fn hessenberg_controllability_condition(h: &Mat<f64>, beta: f64) -> Result<f64, DesignError> {
    let mut c0 = vec![0.0; h.nrows()];
    if let Some(first) = c0.first_mut() {
        *first = beta;
    }
    condition(krylov(h.as_ref(), c0).as_ref())
}

/// `(H, Q, β)` with `H = QᵀAQ` upper Hessenberg and `Qᵀb = β e₁`.
fn hessenberg_form(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> (Mat<f64>, Mat<f64>, f64) {
    let n = a.nrows();
    let mut h = a.to_owned();
    let mut q = Mat::<f64>::identity(n, n);
    // Reflect b onto β e₁; the reflection acts on all n coordinates.
    let b_col: Vec<f64> = b.col(0).iter().copied().collect();
    let (v, beta) = householder(&b_col);
    reflect_both_sides(&mut h, &mut q, &v, 0);
    // Standard Hessenberg reduction: reflections on coordinates k+1.. leave e₁ fixed.
    for k in 0..n.saturating_sub(2) {
        let x: Vec<f64> = (k + 1..n).map(|i| h[(i, k)]).collect();
        let (v, alpha) = householder(&x);
        reflect_both_sides(&mut h, &mut q, &v, k + 1);
        h[(k + 1, k)] = alpha;
        for i in k + 2..n {
            h[(i, k)] = 0.0;
        }
    }
    (h, q, beta)
}

fn finish(k: Vec<f64>, controllability_condition: Option<f64>) -> Result<PartialGain, DesignError> {
    if k.iter().any(|x| !x.is_finite()) {
        return Err(DesignError::IllConditioned {
            what: "single-input gain (overflow)",
            condition: f64::INFINITY,
            limit: f64::MAX,
        });
    }
    let mut gain = Mat::zeros(1, k.len());
    for (j, &value) in k.iter().enumerate() {
        gain[(0, j)] = value;
    }
    Ok(PartialGain {
        gain,
        controllability_condition,
        sweeps: 0,
        converged: true,
    })
}

/// `[c, A c, …, Aⁿ⁻¹ c]`.
fn krylov(a: MatRef<'_, f64>, c: Vec<f64>) -> Mat<f64> {
    let n = a.nrows();
    let mut out = Mat::<f64>::zeros(n, n);
    let mut col = c;
    for k in 0..n {
        for (i, &value) in col.iter().enumerate() {
            out[(i, k)] = value;
        }
        col = (0..n)
            .map(|i| col.iter().enumerate().map(|(j, c)| a[(i, j)] * c).sum())
            .collect();
    }
    out
}

fn condition(m: MatRef<'_, f64>) -> Result<f64, DesignError> {
    let s = singular_values(m)?;
    match (s.first(), s.last()) {
        (Some(&max), Some(&min)) if min > 0.0 => Ok(max / min),
        _ => Ok(f64::INFINITY),
    }
}

/// `r ← r · p(M)` with one division by `scales[k]` per eigenvalue, in order.
fn row_times_polynomial(
    mut r: Vec<f64>,
    m: MatRef<'_, f64>,
    slots: &[Slot],
    scales: &[f64],
) -> Vec<f64> {
    let mut next_scale = scales.iter().copied();
    let mut divide = |r: &mut Vec<f64>| {
        let s = next_scale.next().unwrap_or(1.0);
        for x in r.iter_mut() {
            *x /= s;
        }
    };
    for &slot in slots {
        match slot {
            Slot::Real(lambda) => {
                let rm = row_times(&r, m);
                r = rm.iter().zip(&r).map(|(x, y)| x - lambda * y).collect();
                divide(&mut r);
            }
            Slot::Pair(lambda) => {
                let rm = row_times(&r, m);
                let rmm = row_times(&rm, m);
                let (two_re, abs2) = (2.0 * lambda.re, lambda.norm_sqr());
                r = rmm
                    .iter()
                    .zip(&rm)
                    .zip(&r)
                    .map(|((x2, x1), x0)| x2 - two_re * x1 + abs2 * x0)
                    .collect();
                divide(&mut r);
                divide(&mut r);
            }
        }
    }
    r
}

fn row_times(r: &[f64], m: MatRef<'_, f64>) -> Vec<f64> {
    (0..m.ncols())
        .map(|j| r.iter().enumerate().map(|(i, x)| x * m[(i, j)]).sum())
        .collect()
}

/// A Householder vector v (`P = I − 2 v vᵀ / vᵀv`) with `P x = α e₁`, and α.
fn householder(x: &[f64]) -> (Vec<f64>, f64) {
    let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut v = x.to_vec();
    let Some(first) = v.first_mut() else {
        return (v, 0.0);
    };
    if norm == 0.0 {
        return (v, 0.0);
    }
    let alpha = if *first >= 0.0 { -norm } else { norm };
    *first -= alpha;
    (v, alpha)
}

/// `H ← P H P`, `Q ← Q P` with P the reflection of v acting on coordinates `offset..`.
fn reflect_both_sides(h: &mut Mat<f64>, q: &mut Mat<f64>, v: &[f64], offset: usize) {
    let vtv: f64 = v.iter().map(|x| x * x).sum();
    if vtv == 0.0 {
        return;
    }
    let n = h.nrows();
    let tau = 2.0 / vtv;
    // Rows: H ← P H.
    for j in 0..n {
        let dot: f64 = v
            .iter()
            .enumerate()
            .map(|(i, vi)| vi * h[(offset + i, j)])
            .sum();
        for (i, vi) in v.iter().enumerate() {
            h[(offset + i, j)] -= tau * dot * vi;
        }
    }
    // Columns: H ← H P, Q ← Q P.
    for mat in [h, q] {
        for i in 0..n {
            let dot: f64 = v
                .iter()
                .enumerate()
                .map(|(j, vj)| mat[(i, offset + j)] * vj)
                .sum();
            for (j, vj) in v.iter().enumerate() {
                mat[(i, offset + j)] -= tau * dot * vj;
            }
        }
    }
}
