//! Robust multi-input pole placement: method 0 of J. Kautsky, N. K. Nichols and P. Van Dooren,
//! "Robust pole assignment in linear state feedback", Int. J. Control 41 (1985).
//!
//! With the QR factorisation `B = [U₀ U₁] [Z; 0]`, a vector x can be an eigenvector of
//! `A − B K` for λ exactly when `U₁ᵀ (A − λ I) x = 0`: x lies in the admissible subspace
//! `S_λ = ker U₁ᵀ (A − λ I)` of dimension rank(B). Method 0 sweeps over the eigenvectors and
//! replaces each `x_j` by the unit vector of `S_{λ_j}` closest to the normal of the span of
//! the others, which never decreases `|det X|` for unit columns and drives X towards a well
//! conditioned eigenvector matrix. A repeated pole (up to rank(B) copies) takes independent
//! vectors of the same subspace. The bases of the subspaces are computed once, before the
//! sweeps.
//!
//! Complex pairs keep conjugate symmetry: the pair λ, conj(λ) has the columns x, conj(x), and
//! only x is chosen. A real pole keeps a real eigenvector (the real unit vector of S_λ with the
//! largest component along the normal). The sweeps work on the real form
//! `X_r = [… Re x, Im x …]`, with `X = X_r T`, T block diagonal with `[[1, 1], [i, −i]]` for a
//! pair, so everything they maintain is real:
//!
//! - the normal of the span of every column but x is the conjugate of row c of
//!   `X⁻¹ = T⁻¹ X_r⁻¹`, i.e. `(r_c + i r_{c+1}) / 2` from rows c, c + 1 of `X_r⁻¹` (row c of
//!   `X_r⁻¹` itself for a real pole);
//! - `X_r⁻¹` follows each new x by a rank-one (real pole) or rank-two (pair) Woodbury update,
//!   and is refactored by LU once per sweep, which also gives `ln |det X| = ln |det X_r| +
//!   (pairs) · ln 2` for the stopping rule;
//! - the sweep with the best conditioned X is kept by the Frobenius condition number
//!   `‖X‖_F ‖X⁻¹‖_F` (an upper bound of cond₂(X)), computed from X_r and `X_r⁻¹` in O(n²); the
//!   exact cond₂(X) is computed only when that bound exceeds the refusal limit.
//!
//! The gain follows from the real form and `Λ_r` with 2×2 blocks `[[a, b], [−b, a]]` for
//! `λ = a + i b`: `K = Z⁻¹ U₀ᵀ (A − X_r Λ_r X_r⁻¹)`.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::householder::{
    apply_block_householder_sequence_on_the_left_in_place_scratch,
    apply_block_householder_sequence_on_the_left_in_place_with_conj,
};
use faer::linalg::matmul::matmul;
use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::traits::ComplexField;
use faer::{Accum, Col, Conj, Mat, MatMut, MatRef, Par};
use num_complex::Complex64;

use super::PartialGain;
use super::poles::{Slot, clusters};
use crate::DesignError;
use std::f64::consts::FRAC_1_SQRT_2;

/// Increase of `ln |det X|` (unit columns) over one sweep below which the sweeps stop.
const SWEEP_IMPROVEMENT: f64 = 1e-3;

/// Sweeps between two LU refactorisations of `X_r⁻¹` (in between it follows the updates,
/// and `ln |det X_r|` adds up the `ln |det X'/det X|` of the updates).
const REFACTOR_SWEEPS: usize = 5;

/// Smallest `|det X'/det X|` of one column update for which `X⁻¹` is updated in place; below
/// it the update would amplify rounding, and `X_r⁻¹` is refactored from `X_r'` instead.
const UPDATE_PIVOT: f64 = 1e-8;

/// Orthonormal basis of an admissible subspace: real for a real pole, complex for a pair.
enum Basis {
    Real(Mat<f64>),
    Complex(Mat<Complex64>),
}

impl Basis {
    fn dim(&self) -> usize {
        match self {
            Basis::Real(s) => s.ncols(),
            Basis::Complex(s) => s.ncols(),
        }
    }
}

/// One eigenvector (a real pole) or conjugate pair of eigenvectors: its pole, its first
/// column in X_r and the basis of its admissible subspace.
struct Eigenvector {
    slot: Slot,
    column: usize,
    basis: Basis,
}

/// Scratch space of the column and inverse updates, allocated once.
struct Workspace {
    /// `X_r⁻¹ Δ` (n × 1 or n × 2).
    z: Mat<f64>,
    /// The changed columns Δ of X_r.
    delta: Mat<f64>,
    /// `C⁻¹ (rows c.. of X_r⁻¹)` with the capacitance C of the update.
    rows: Mat<f64>,
    /// Vectors of [`closest_unit_vector`] and [`normal_of_others`].
    vectors: VectorWorkspace,
}

/// The vectors of one column update: the normal y, the new eigenvector, and the
/// intermediate products with the basis S (at most n entries each).
struct VectorWorkspace {
    normal: Col<Complex64>,
    candidate: Col<Complex64>,
    /// `Sᴴ y` for a complex basis.
    coefficients: Col<Complex64>,
    /// Re y and Im y, `Sᵀ Re y` and `Sᵀ Im y`, their combination v and `S v`, for a real
    /// basis.
    y_re: Col<f64>,
    y_im: Col<f64>,
    w_re: Col<f64>,
    w_im: Col<f64>,
    v: Col<f64>,
    xr: Col<f64>,
}

impl Workspace {
    fn new(n: usize) -> Self {
        Self {
            z: Mat::zeros(n, 2),
            delta: Mat::zeros(n, 2),
            rows: Mat::zeros(2, n),
            vectors: VectorWorkspace {
                normal: Col::zeros(n),
                candidate: Col::zeros(n),
                coefficients: Col::zeros(n),
                y_re: Col::zeros(n),
                y_im: Col::zeros(n),
                w_re: Col::zeros(n),
                w_im: Col::zeros(n),
                v: Col::zeros(n),
                xr: Col::zeros(n),
            },
        }
    }
}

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

    // With one input the subspaces are lines and a sweep only chooses the phase of each
    // complex x (and so the split into Re x, Im x of the real form); one sweep does that, and
    // the stopping rule ends there, |det X| being unchanged.
    let (vectors, mut x) = initial_vectors(at_u1.as_ref(), u1, slots, n);

    let (mut x_inv, mut log_det) = factor(x.as_ref());
    let mut best_measure = frobenius_condition(x.as_ref(), x_inv.as_ref(), &vectors);
    let mut best = x.clone();
    let mut sweeps = 0;
    let mut converged = true;
    if n > 1 {
        converged = false;
        let mut work = Workspace::new(n);
        for sweep in 1..=max_sweeps {
            let start_log_det = log_det;
            for v in &vectors {
                update_column(&mut x, &mut x_inv, &mut log_det, v, &vectors, &mut work);
            }
            sweeps = sweep;
            // Refactor now and then: the updates drift slowly (no change in the sweeps or the
            // final conditioning was seen on the benchmark pairs without any refactoring).
            if sweep % REFACTOR_SWEEPS == 0 {
                (x_inv, log_det) = factor(x.as_ref());
            }
            let measure = frobenius_condition(x.as_ref(), x_inv.as_ref(), &vectors);
            if measure < best_measure {
                best_measure = measure;
                best.copy_from(&x);
            }
            // Method 0 raises |det X| (unit columns) at every step; stop when it levels off.
            let progress = log_det - start_log_det;
            if best_measure.is_finite() && progress < SWEEP_IMPROVEMENT {
                converged = true;
                break;
            }
        }
    }
    // cond₂ ≤ the Frobenius figure: only a figure above the limit needs the exact value.
    if best_measure.is_nan() || best_measure > max_condition {
        let condition = complex_condition(complex_form(best.as_ref(), &vectors).as_ref())?;
        if condition.is_nan() || condition > max_condition {
            return Err(DesignError::IllConditioned {
                what: "eigenvector matrix of the robust method",
                condition,
                limit: max_condition,
            });
        }
    }

    // Λ_r and M = X_r Λ_r X_r⁻¹ (from X_rᵀ Mᵀ = (X_r Λ_r)ᵀ).
    let mut lambda_r = Mat::<f64>::zeros(n, n);
    for v in &vectors {
        let c = v.column;
        match v.slot {
            Slot::Real(l) => lambda_r[(c, c)] = l,
            Slot::Pair(l) => {
                lambda_r[(c, c)] = l.re;
                lambda_r[(c, c + 1)] = l.im;
                lambda_r[(c + 1, c)] = -l.im;
                lambda_r[(c + 1, c + 1)] = l.re;
            }
        }
    }
    let rhs = (&best * &lambda_r).transpose().to_owned();
    let m_t = best.partial_piv_lu().solve_transpose(&rhs);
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
        converged,
    })
}

/// The admissible subspaces of the slots and the starting X_r: copies of a repeated pole
/// start from different basis vectors of the same subspace, and a pair from `(s₁ + i s₂)/√2`
/// so that x and conj(x) are independent even when the subspace has a real basis (rank B = n).
fn initial_vectors(
    at_u1: MatRef<'_, f64>,
    u1: MatRef<'_, f64>,
    slots: &[Slot],
    n: usize,
) -> (Vec<Eigenvector>, Mat<f64>) {
    let mut vectors = Vec::with_capacity(slots.len());
    let mut x = Mat::<f64>::zeros(n, n);
    let mut column = 0usize;
    // Copies of a repeated pole: earlier members of the same cluster (counted transitively,
    // as the multiplicity check does).
    let values: Vec<Complex64> = slots.iter().map(|&s| slot_value(s)).collect();
    let ids = clusters(&values);
    for (i, &slot) in slots.iter().enumerate() {
        let copies = ids
            .iter()
            .take(i)
            .filter(|&&c| Some(&c) == ids.get(i))
            .count();
        let basis = admissible_subspace(at_u1, u1, slot, n);
        let d = basis.dim();
        let first = copies % d;
        let second = if d > 1 { (first + 1) % d } else { first };
        match &basis {
            Basis::Real(s) => x.col_mut(column).copy_from(s.col(first)),
            Basis::Complex(s) => {
                for k in 0..n {
                    let v = if d > 1 {
                        (s[(k, first)] + Complex64::i() * s[(k, second)]) * FRAC_1_SQRT_2
                    } else {
                        s[(k, first)]
                    };
                    x[(k, column)] = v.re;
                    x[(k, column + 1)] = v.im;
                }
            }
        }
        vectors.push(Eigenvector {
            slot,
            column,
            basis,
        });
        column += slot.size();
    }
    (vectors, x)
}

fn slot_value(slot: Slot) -> Complex64 {
    match slot {
        Slot::Real(l) => Complex64::new(l, 0.0),
        Slot::Pair(l) => l,
    }
}

/// Orthonormal basis of `ker U₁ᵀ (A − λ I)`: the trailing columns of the full Q factor of
/// `(A − λ I)ᴴ U₁ = Aᵀ U₁ − conj(λ) U₁`, whose leading columns span its range.
fn admissible_subspace(at_u1: MatRef<'_, f64>, u1: MatRef<'_, f64>, slot: Slot, n: usize) -> Basis {
    let k = u1.ncols();
    match slot {
        Slot::Real(l) => {
            if k == 0 {
                return Basis::Real(Mat::identity(n, n));
            }
            let m = Mat::<f64>::from_fn(n, k, |i, j| at_u1[(i, j)] - l * u1[(i, j)]);
            Basis::Real(trailing_q_columns(m.as_ref()))
        }
        Slot::Pair(l) => {
            if k == 0 {
                return Basis::Complex(Mat::from_fn(n, n, |i, j| {
                    Complex64::new(if i == j { 1.0 } else { 0.0 }, 0.0)
                }));
            }
            let lc = l.conj();
            let m = Mat::<Complex64>::from_fn(n, k, |i, j| {
                Complex64::new(at_u1[(i, j)], 0.0) - lc * u1[(i, j)]
            });
            Basis::Complex(trailing_q_columns(m.as_ref()))
        }
    }
}

/// The last `n − k` columns of the Q factor of an n×k matrix: Q applied to the trailing
/// columns of the identity, without forming the whole n×n factor.
fn trailing_q_columns<T: ComplexField>(m: MatRef<'_, T>) -> Mat<T> {
    let (n, k) = (m.nrows(), m.ncols());
    let qr = m.qr();
    let mut out = Mat::<T>::identity(n, n).subcols(k, n - k).to_owned();
    let scratch = apply_block_householder_sequence_on_the_left_in_place_scratch::<T>(
        n,
        qr.Q_coeff().nrows(),
        n - k,
    );
    apply_block_householder_sequence_on_the_left_in_place_with_conj(
        qr.Q_basis(),
        qr.Q_coeff(),
        Conj::No,
        out.as_mut(),
        Par::Seq,
        MemStack::new(&mut MemBuffer::new(scratch)),
    );
    out
}

/// `X_r⁻¹` by LU with partial pivoting (`None` when it is not finite: X is singular) and
/// `ln |det X_r|` from the diagonal of U (−∞ for a singular X_r).
fn factor(x: MatRef<'_, f64>) -> (Option<Mat<f64>>, f64) {
    let lu = x.partial_piv_lu();
    let u = lu.U();
    let log_det = (0..u.nrows()).map(|i| u[(i, i)].abs().ln()).sum();
    let inv = lu.inverse();
    let finite = (0..inv.ncols()).all(|j| (0..inv.nrows()).all(|i| inv[(i, j)].is_finite()));
    (finite.then_some(inv), log_det)
}

/// `‖X‖_F ‖X⁻¹‖_F` for `X = X_r T`: a pair's columns x, conj(x) contribute
/// `2 (‖Re x‖² + ‖Im x‖²)` to `‖X‖_F²`, and its rows `(r_c ∓ i r_{c+1})/2` of `X⁻¹`
/// contribute `(‖r_c‖² + ‖r_{c+1}‖²)/2` to `‖X⁻¹‖_F²`. Infinite without an inverse.
fn frobenius_condition(
    x: MatRef<'_, f64>,
    x_inv: Option<&Mat<f64>>,
    vectors: &[Eigenvector],
) -> f64 {
    let Some(inv) = x_inv else {
        return f64::INFINITY;
    };
    let col_sq = |c: usize| x.col(c).squared_norm_l2();
    let row_sq = |c: usize| inv.row(c).squared_norm_l2();
    let (mut x_sq, mut inv_sq) = (0.0, 0.0);
    for v in vectors {
        let c = v.column;
        match v.slot {
            Slot::Real(_) => {
                x_sq += col_sq(c);
                inv_sq += row_sq(c);
            }
            Slot::Pair(_) => {
                x_sq += 2.0 * (col_sq(c) + col_sq(c + 1));
                inv_sq += 0.5 * (row_sq(c) + row_sq(c + 1));
            }
        }
    }
    (x_sq * inv_sq).sqrt()
}

/// The complex eigenvector matrix X of the real form X_r.
fn complex_form(x: MatRef<'_, f64>, vectors: &[Eigenvector]) -> Mat<Complex64> {
    let n = x.nrows();
    let mut out = Mat::<Complex64>::zeros(n, n);
    for v in vectors {
        let c = v.column;
        match v.slot {
            Slot::Real(_) => {
                for i in 0..n {
                    out[(i, c)] = Complex64::new(x[(i, c)], 0.0);
                }
            }
            Slot::Pair(_) => {
                for i in 0..n {
                    let z = Complex64::new(x[(i, c)], x[(i, c + 1)]);
                    out[(i, c)] = z;
                    out[(i, c + 1)] = z.conj();
                }
            }
        }
    }
    out
}

/// 2-norm condition number σ_max / σ_min of a complex square matrix.
fn complex_condition(m: MatRef<'_, Complex64>) -> Result<f64, DesignError> {
    let s = m
        .singular_values()
        .map_err(|_| DesignError::NoConvergence {
            what: "singular value decomposition",
        })?;
    let max = s.iter().copied().fold(0.0_f64, f64::max);
    let min = s.iter().copied().fold(f64::INFINITY, f64::min);
    Ok(if min > 0.0 { max / min } else { f64::INFINITY })
}

/// The unit normal of the span of every column of X but the first column of `v`, into `out`:
/// the conjugate of row c of `X⁻¹`, which is orthogonal to all of them. Falls back to a QR of
/// the other columns when `X_r⁻¹` is not available (X singular).
fn normal_of_others(
    x: MatRef<'_, f64>,
    x_inv: Option<&Mat<f64>>,
    v: &Eigenvector,
    vectors: &[Eigenvector],
    out: &mut Col<Complex64>,
) {
    let n = x.nrows();
    let c = v.column;
    if let Some(inv) = x_inv {
        match v.slot {
            Slot::Real(_) => {
                for i in 0..n {
                    out[i] = Complex64::new(inv[(c, i)], 0.0);
                }
            }
            Slot::Pair(_) => {
                for i in 0..n {
                    out[i] = Complex64::new(0.5 * inv[(c, i)], 0.5 * inv[(c + 1, i)]);
                }
            }
        }
        let norm = out.norm_l2();
        if norm.is_finite() && norm > 0.0 {
            for i in 0..n {
                out[i] /= norm;
            }
            return;
        }
    }
    let full = complex_form(x, vectors);
    let others =
        Mat::<Complex64>::from_fn(n, n - 1, |i, j| full[(i, if j < c { j } else { j + 1 })]);
    let q = others.qr().compute_Q();
    out.copy_from(q.col(n - 1));
}

/// The unit vector of the admissible subspace closest to the normal y, into
/// `work.candidate`: `S Sᴴ y` normalised for a pair; for a real pole the real direction of
/// `span(S Re w, S Im w)`, `w = Sᵀ y`, with the largest `|wᴴ v|` (just `S w` when y is real).
/// `false` when y is orthogonal to S.
fn closest_unit_vector(basis: &Basis, work: &mut VectorWorkspace) -> bool {
    let par = faer::get_global_parallelism();
    let n = work.normal.nrows();
    let VectorWorkspace {
        normal: y,
        candidate,
        coefficients,
        y_re,
        y_im,
        w_re,
        w_im,
        v,
        xr,
    } = work;
    match basis {
        Basis::Complex(s) => {
            let d = s.ncols();
            let mut w = coefficients.as_mut().subrows_mut(0, d);
            matmul(
                w.as_mut().as_mat_mut(),
                Accum::Replace,
                s.adjoint(),
                y.as_mat(),
                Complex64::new(1.0, 0.0),
                par,
            );
            matmul(
                candidate.as_mat_mut(),
                Accum::Replace,
                s.as_ref(),
                w.as_ref().as_mat(),
                Complex64::new(1.0, 0.0),
                par,
            );
        }
        Basis::Real(s) => {
            let d = s.ncols();
            for i in 0..n {
                y_re[i] = y[i].re;
                y_im[i] = y[i].im;
            }
            let mut w_re = w_re.as_mut().subrows_mut(0, d);
            let mut w_im = w_im.as_mut().subrows_mut(0, d);
            matmul(
                w_re.as_mut().as_mat_mut(),
                Accum::Replace,
                s.transpose(),
                y_re.as_mat(),
                1.0,
                par,
            );
            matmul(
                w_im.as_mut().as_mat_mut(),
                Accum::Replace,
                s.transpose(),
                y_im.as_mat(),
                1.0,
                par,
            );
            let p = w_re.squared_norm_l2();
            let s22 = w_im.squared_norm_l2();
            let q12: f64 = (0..d).map(|i| w_re[i] * w_im[i]).sum();
            // Top eigenvector (α, β) of [[p, q], [q, s]]: the real direction of
            // span(Re w, Im w) with the largest |wᴴ v|.
            let top = 0.5 * (p + s22) + (0.25 * (p - s22).powi(2) + q12 * q12).sqrt();
            let (alpha, beta) = if q12.abs() <= f64::MIN_POSITIVE {
                if p >= s22 { (1.0, 0.0) } else { (0.0, 1.0) }
            } else if (top - s22).abs() >= (top - p).abs() {
                (top - s22, q12)
            } else {
                (q12, top - p)
            };
            let mut v = v.as_mut().subrows_mut(0, d);
            for i in 0..d {
                v[i] = alpha * w_re[i] + beta * w_im[i];
            }
            matmul(
                xr.as_mat_mut(),
                Accum::Replace,
                s.as_ref(),
                v.as_ref().as_mat(),
                1.0,
                par,
            );
            for i in 0..n {
                candidate[i] = Complex64::new(xr[i], 0.0);
            }
        }
    }
    let norm = candidate.norm_l2();
    if norm.is_nan() || norm <= 1e-12 {
        return false;
    }
    for i in 0..n {
        candidate[i] /= norm;
    }
    true
}

/// One KNV step on the eigenvector `v` (both real columns of X_r for a pair), with the
/// matching update of `X_r⁻¹`.
fn update_column(
    x: &mut Mat<f64>,
    x_inv: &mut Option<Mat<f64>>,
    log_det: &mut f64,
    v: &Eigenvector,
    vectors: &[Eigenvector],
    work: &mut Workspace,
) {
    let n = x.nrows();
    let c = v.column;
    let width = v.slot.size();
    normal_of_others(
        x.as_ref(),
        x_inv.as_ref(),
        v,
        vectors,
        &mut work.vectors.normal,
    );
    if !closest_unit_vector(&v.basis, &mut work.vectors) {
        return;
    }
    let new = &work.vectors.candidate;
    for i in 0..n {
        work.delta[(i, 0)] = new[i].re - x[(i, c)];
        x[(i, c)] = new[i].re;
        if width == 2 {
            work.delta[(i, 1)] = new[i].im - x[(i, c + 1)];
            x[(i, c + 1)] = new[i].im;
        }
    }
    replace_columns(x_inv, log_det, x.as_ref(), c, width, work);
}

/// Woodbury: `X_r⁻¹` after columns c .. c + width of X_r changed by Δ (`X_r' = X_r + Δ Eᵀ`,
/// E the matching columns of the identity): with `Z = X_r⁻¹ Δ` and the capacitance
/// `C = I + Eᵀ Z`, `X_r'⁻¹ = X_r⁻¹ − Z C⁻¹ Eᵀ X_r⁻¹`. `det C = det X_r' / det X_r`; when it
/// is below [`UPDATE_PIVOT`] the inverse is refactored from `x` (already X_r') instead.
fn replace_columns(
    x_inv: &mut Option<Mat<f64>>,
    log_det: &mut f64,
    x: MatRef<'_, f64>,
    c: usize,
    width: usize,
    work: &mut Workspace,
) {
    let Some(inv) = x_inv.as_mut() else {
        (*x_inv, *log_det) = factor(x);
        return;
    };
    let mut z = work.z.as_mut().subcols_mut(0, width);
    matmul(
        z.as_mut(),
        Accum::Replace,
        inv.as_ref(),
        work.delta.as_ref().subcols(0, width),
        1.0,
        Par::Seq,
    );
    // C⁻¹ as a 2×2 (or 1×1) matrix in closed form.
    let (i00, i01, i10, i11) = if width == 1 {
        let d = 1.0 + z[(c, 0)];
        if d.is_nan() || d.abs() < UPDATE_PIVOT {
            (*x_inv, *log_det) = factor(x);
            return;
        }
        *log_det += d.abs().ln();
        (1.0 / d, 0.0, 0.0, 0.0)
    } else {
        let (c00, c01) = (1.0 + z[(c, 0)], z[(c, 1)]);
        let (c10, c11) = (z[(c + 1, 0)], 1.0 + z[(c + 1, 1)]);
        let det = c00 * c11 - c01 * c10;
        if det.is_nan() || det.abs() < UPDATE_PIVOT {
            (*x_inv, *log_det) = factor(x);
            return;
        }
        *log_det += det.abs().ln();
        (c11 / det, -c01 / det, -c10 / det, c00 / det)
    };
    let mut rows: MatMut<'_, f64> = work.rows.as_mut().subrows_mut(0, width);
    for j in 0..inv.ncols() {
        let r0 = inv[(c, j)];
        let r1 = if width == 2 { inv[(c + 1, j)] } else { 0.0 };
        rows[(0, j)] = i00 * r0 + i01 * r1;
        if width == 2 {
            rows[(1, j)] = i10 * r0 + i11 * r1;
        }
    }
    matmul(
        inv.as_mut(),
        Accum::Add,
        z.as_ref(),
        rows.as_ref(),
        -1.0,
        Par::Seq,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A well-conditioned 6×6 test matrix with deterministic entries in [−1, 1) plus 3 I.
    fn test_matrix(seed: usize) -> Mat<f64> {
        Mat::from_fn(6, 6, |i, j| {
            let r = ((i * 7 + j * 13 + seed * 5) % 11) as f64 / 5.5 - 1.0;
            if i == j { r + 3.0 } else { r }
        })
    }

    fn layout() -> Vec<Eigenvector> {
        let empty = || Basis::Real(Mat::zeros(6, 0));
        vec![
            Eigenvector {
                slot: Slot::Real(-1.0),
                column: 0,
                basis: empty(),
            },
            Eigenvector {
                slot: Slot::Pair(Complex64::new(-1.0, 2.0)),
                column: 1,
                basis: empty(),
            },
            Eigenvector {
                slot: Slot::Real(-3.0),
                column: 3,
                basis: empty(),
            },
            Eigenvector {
                slot: Slot::Pair(Complex64::new(-2.0, 1.0)),
                column: 4,
                basis: empty(),
            },
        ]
    }

    #[test]
    fn woodbury_updates_match_a_fresh_inverse_and_determinant() {
        let mut x = test_matrix(0);
        let (mut inv, mut log_det) = factor(x.as_ref());
        let mut work = Workspace::new(6);
        // A rank-two change of columns 1, 2, then a rank-one change of column 4.
        let new = test_matrix(3);
        for (c, width) in [(1, 2), (4, 1)] {
            for w in 0..width {
                for i in 0..6 {
                    work.delta[(i, w)] = new[(i, c + w)] - x[(i, c + w)];
                    x[(i, c + w)] = new[(i, c + w)];
                }
            }
            let before = log_det;
            replace_columns(&mut inv, &mut log_det, x.as_ref(), c, width, &mut work);
            // The update path (not the refactoring fallback) is the one under test.
            assert!(factor(x.as_ref()).1 - before > UPDATE_PIVOT.ln() + 1.0);
        }
        let (fresh, fresh_log_det) = factor(x.as_ref());
        let (Some(inv), Some(fresh)) = (inv, fresh) else {
            panic!("singular test matrix");
        };
        // Both inverses of a matrix with condition ~10: agreement to rounding.
        assert!((&inv - &fresh).norm_l2() <= 1e-12 * fresh.norm_l2());
        assert!((&x * &inv - Mat::<f64>::identity(6, 6)).norm_l2() <= 1e-12);
        assert!((log_det - fresh_log_det).abs() <= 1e-12);
    }

    #[test]
    fn frobenius_figure_is_that_of_the_complex_matrix_and_bounds_cond2() {
        use faer::linalg::solvers::DenseSolveCore;
        let x_r = test_matrix(1);
        let vectors = layout();
        let (inv, _) = factor(x_r.as_ref());
        let figure = frobenius_condition(x_r.as_ref(), inv.as_ref(), &vectors);
        // Independently: ‖X‖_F ‖X⁻¹‖_F of the complex X = X_r T, inverted in complex arithmetic.
        let x = complex_form(x_r.as_ref(), &vectors);
        let x_inv = x.partial_piv_lu().inverse();
        let expected = x.norm_l2() * x_inv.norm_l2();
        assert!((figure - expected).abs() <= 1e-12 * expected);
        let cond2 = complex_condition(x.as_ref()).unwrap_or(f64::INFINITY);
        assert!(cond2 <= figure && figure <= 6.0 * cond2);
    }
}
