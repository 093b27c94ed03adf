//! The closed-loop check of every placement: are the requested poles the eigenvalues of
//! `A − B K`, for the gain K that is returned?
//!
//! Double-precision eigenvalues of a closed loop whose eigenvector matrix has condition κ are
//! themselves off by up to `n ε κ ‖A − B K‖`; at κ ≈ 1e10 that is more than the default
//! tolerance, and a check that trusts them refuses gains that are right. The check here
//! separates the gain from the eigenvalue solver:
//!
//! 1. the closed loop is formed in doubled precision (`A − B K` as an unevaluated sum
//!    hi + lo, from compensated dot products), and balanced by a diagonal similarity of powers
//!    of two (exact, `crate::balance`), so the units of the states do not enter;
//! 2. each computed eigenvalue is refined by Newton's method on the bordered eigenproblem
//!    `(M − λ I) x = 0, x_s = 1`, with the residual `M x − λ x` evaluated in doubled
//!    precision (Dongarra, Moler and Wilkinson, "Improving the accuracy of computed eigenvalues
//!    and eigenvectors", SIAM J. Numer. Anal. 20 (1983)): the refined eigenvalue is that of the
//!    stored closed loop to about ε relative to its size, whatever κ is, as long as κ ε ≪ 1.
//!    The Newton systems are solved on the Hessenberg form `M = Q H Qᵀ` (computed once), where
//!    the bordered Jacobian becomes a matrix with at most two nonzeros below the diagonal in
//!    each column, factored in O(n²) per step instead of O(n³); the products of the residual
//!    are made exact by Dekker's splitting rather than fused multiply-adds, which the baseline
//!    x86-64 target evaluates in software.
//!    A refinement that does not converge, or lands on the eigenvalue another start also
//!    reached (so that one eigenvalue would be counted twice and another not at all), is
//!    discarded and the computed eigenvalue kept, which can only make the check stricter;
//! 3. the backward error `max_i σ_min(M − λ_i I) / (‖A_bal‖_F + ‖(B K)_bal‖_F)` over the
//!    requested λ_i (the relative size of the smallest perturbation of the balanced closed
//!    loop that makes λ_i an eigenvalue) is reported beside the eigenvector condition number:
//!    their product bounds, to first order, what any double-precision gain can promise.
//!    σ_min is found by inverse iteration on `(H − λ I)ᴴ (H − λ I)` (H the Hessenberg form, Q
//!    orthogonal, so the singular values are those of `M − λ I` up to the reduction's
//!    rounding) with one O(n²) LU factorisation of the Hessenberg `H − λ I` per pole: every
//!    iterate is an upper bound on σ_min (a Rayleigh quotient of the inverse), and near an
//!    eigenvalue, where σ_min is far below the next singular value, it converges in one or two
//!    steps. For a well placed pole σ_min is of the order of the rounding of `M` itself, and
//!    its computed value is only that order of magnitude.

use faer::{Mat, MatRef};
use num_complex::Complex64;

use crate::DesignError;
use crate::balance::{balancing_scales, similarity};
use crate::dense::{relative_spectrum_distance, sort_eigenvalues};

/// Most Newton steps of one eigenvalue refinement.
const MAX_NEWTON_STEPS: usize = 8;

/// Most Newton steps of a refinement started again from a requested pole.
const RETRY_NEWTON_STEPS: usize = 40;

/// Relative distance below which two refined eigenvalues count as the same one.
const DUPLICATE_TOLERANCE: f64 = 1e-10;

/// What the check found.
pub(super) struct SpectrumCheck {
    pub(super) achieved: Vec<Complex64>,
    pub(super) accuracy: f64,
    pub(super) backward_error: f64,
}

/// Checks `eig(A − B K)` against `target` and refuses a miss beyond `tolerance`
/// ([`DesignError::PlacementInaccurate`]).
pub(super) fn check_closed_loop(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    k: MatRef<'_, f64>,
    target: &[Complex64],
    tolerance: f64,
) -> Result<SpectrumCheck, DesignError> {
    let n = a.nrows();
    // B K in doubled precision, then A − B K as hi + lo.
    let mut hi = Mat::<f64>::zeros(n, n);
    let mut lo = Mat::<f64>::zeros(n, n);
    let mut bk = Mat::<f64>::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            let (p_hi, p_lo) = dot2((0..b.ncols()).map(|c| (b[(i, c)], k[(c, j)])));
            bk[(i, j)] = p_hi;
            let (s, e) = two_sum(a[(i, j)], -p_hi);
            let (h, l) = two_sum(s, e - p_lo);
            hi[(i, j)] = h;
            lo[(i, j)] = l;
        }
    }
    if (0..n).any(|i| (0..n).any(|j| !hi[(i, j)].is_finite())) {
        return Err(DesignError::Overflow {
            what: "closed loop A − B K",
        });
    }
    let scales = balancing_scales(hi.as_ref(), Mat::<f64>::zeros(n, 0).as_ref());
    let m_hi = similarity(hi.as_ref(), &scales);
    let m_lo = similarity(lo.as_ref(), &scales);
    let norm = similarity(a, &scales).norm_l2() + similarity(bk.as_ref(), &scales).norm_l2();

    let evd = m_hi.eigen().map_err(|_| DesignError::NoConvergence {
        what: "eigenvalue decomposition",
    })?;
    let computed: Vec<Complex64> = evd.S().column_vector().iter().copied().collect();
    let vectors = evd.U();
    let rows = RowMajorPair::new(m_hi.as_ref(), m_lo.as_ref());
    let form = HessenbergForm::new(m_hi.as_ref());
    let mut scratch = Scratch::new(n);
    // M is real: the eigenvalue solver returns complex eigenvalues as exact conjugate pairs,
    // and Newton's iteration from the conjugate start is the conjugate iteration. Only the
    // member with Im > 0 of each pair is refined; its partner takes the conjugate.
    let partner = |c: usize, mu: Complex64| {
        (mu.im < 0.0)
            .then(|| computed.iter().position(|&other| other == mu.conj()))
            .flatten()
            .filter(|&o| o != c)
    };
    let mut refined: Vec<Option<Complex64>> = computed
        .iter()
        .enumerate()
        .map(|(c, &mu)| {
            if partner(c, mu).is_some() {
                return None;
            }
            let x: Vec<Complex64> = (0..n).map(|i| vectors[(i, c)]).collect();
            refine(&form, &rows, mu, x, MAX_NEWTON_STEPS, &mut scratch)
        })
        .collect();
    fill_partners(&mut refined, &computed, &partner);
    // Two starts refined onto the same eigenvalue would hide the one neither found: both are
    // then discarded.
    let coincide = |p: Complex64, q: Complex64| {
        (p - q).norm() <= DUPLICATE_TOLERANCE * p.norm().max(q.norm()).max(1.0)
    };
    let duplicated = |values: &[Option<Complex64>], c: usize| {
        values.get(c).copied().flatten().is_some_and(|l| {
            values
                .iter()
                .enumerate()
                .any(|(o, other)| o != c && other.is_some_and(|q| coincide(l, q)))
        })
    };
    // n converged Newton eigenpairs of M with pairwise distinct eigenvalues are the whole
    // spectrum of M: nothing is counted twice and nothing is left out.
    let whole_spectrum = |values: &[Option<Complex64>]| -> Option<Vec<Complex64>> {
        let all = values.iter().copied().collect::<Option<Vec<_>>>()?;
        (0..all.len())
            .all(|c| !duplicated(values, c))
            .then_some(all)
    };
    let mut certified = whole_spectrum(&refined);
    if certified.is_none() {
        // Near a defective cluster (κ ≳ 1e11) the double-precision eigenvalues of hi alone
        // can lie much farther from those of hi + lo than Newton's basin reaches in
        // MAX_NEWTON_STEPS, while a good gain puts the true eigenvalues next to the requested
        // poles. The failed starts (then every start) are tried again from the nearest
        // requested pole not taken by another start, with the same eigenvector; the result is
        // used only when it is the whole spectrum, as above.
        for retry_all in [false, true] {
            let mut second = refined.clone();
            let mut taken = vec![false; target.len()];
            for (c, &mu) in computed.iter().enumerate() {
                let failed = refined.get(c).copied().flatten().is_none() || duplicated(&refined, c);
                if partner(c, mu).is_some() || !(retry_all || failed) {
                    continue;
                }
                let nearest = target
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| !taken.get(j).copied().unwrap_or(true))
                    .min_by(|p, q| (p.1 - mu).norm().total_cmp(&(q.1 - mu).norm()));
                let Some((j, &start)) = nearest else {
                    continue;
                };
                if let Some(t) = taken.get_mut(j) {
                    *t = true;
                }
                let x: Vec<Complex64> = (0..n).map(|i| vectors[(i, c)]).collect();
                if let Some(slot) = second.get_mut(c) {
                    *slot = refine(&form, &rows, start, x, RETRY_NEWTON_STEPS, &mut scratch);
                }
            }
            fill_partners(&mut second, &computed, &partner);
            certified = whole_spectrum(&second);
            if certified.is_some() {
                break;
            }
        }
    }
    let mut achieved: Vec<Complex64> = match certified {
        Some(all) => all,
        None => refined
            .iter()
            .enumerate()
            .map(|(c, r)| {
                let mu = computed
                    .get(c)
                    .copied()
                    .unwrap_or(Complex64::new(f64::NAN, 0.0));
                match *r {
                    Some(l) if !duplicated(&refined, c) => l,
                    _ => mu,
                }
            })
            .collect(),
    };
    sort_eigenvalues(&mut achieved);
    let accuracy = relative_spectrum_distance(&achieved, target);

    let mut backward = 0.0_f64;
    for &lambda in target {
        let smallest = smallest_singular_value(&form, lambda, &mut scratch);
        backward = backward.max(smallest / norm.max(f64::MIN_POSITIVE));
    }
    if accuracy.is_nan() || accuracy > tolerance {
        return Err(DesignError::PlacementInaccurate {
            accuracy,
            tolerance,
            achieved,
            backward_error: backward,
        });
    }
    Ok(SpectrumCheck {
        achieved,
        accuracy,
        backward_error: backward,
    })
}

/// The member with Im < 0 of each conjugate pair of computed eigenvalues takes the conjugate
/// of its partner's refinement (`partner` names the partner's index).
fn fill_partners(
    refined: &mut [Option<Complex64>],
    computed: &[Complex64],
    partner: &impl Fn(usize, Complex64) -> Option<usize>,
) {
    for (c, &mu) in computed.iter().enumerate() {
        if let Some(o) = partner(c, mu) {
            let conjugate = refined.get(o).copied().flatten().map(|l| l.conj());
            if let Some(slot) = refined.get_mut(c) {
                *slot = conjugate;
            }
        }
    }
}

/// The Hessenberg form `M = Q H Qᵀ` of the balanced closed loop (its `hi` part), on which the
/// refinement's Newton steps and the backward error's inverse iteration solve in O(n²) per
/// system instead of factoring a dense matrix: H is stored row after row (zeros below the
/// subdiagonal), Q column after column (so that `Qᵀ v` and `Q v` run over contiguous columns).
struct HessenbergForm {
    n: usize,
    h: Vec<f64>,
    q: Vec<f64>,
}

impl HessenbergForm {
    fn new(m: MatRef<'_, f64>) -> Self {
        use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
        use faer::linalg::evd::hessenberg::{hessenberg_in_place, hessenberg_in_place_scratch};
        use faer::linalg::householder::{
            apply_block_householder_sequence_on_the_right_in_place_scratch,
            apply_block_householder_sequence_on_the_right_in_place_with_conj,
        };
        use faer::linalg::qr::no_pivoting::factor::recommended_block_size;
        use faer::{Conj, Par};
        let n = m.nrows();
        let mut h = m.to_owned();
        let mut q = Mat::<f64>::identity(n, n);
        if n > 1 {
            let block = recommended_block_size::<f64>(n - 1, n - 1);
            let mut householder = Mat::<f64>::zeros(block, n - 1);
            let mut buffer = MemBuffer::new(StackReq::any_of(&[
                hessenberg_in_place_scratch::<f64>(n, block, Par::Seq, Default::default()),
                apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(
                    n - 1,
                    block,
                    n - 1,
                ),
            ]));
            let stack = MemStack::new(&mut buffer);
            hessenberg_in_place(
                h.as_mut(),
                householder.as_mut(),
                Par::Seq,
                stack,
                Default::default(),
            );
            apply_block_householder_sequence_on_the_right_in_place_with_conj(
                h.as_ref().submatrix(1, 0, n - 1, n - 1),
                householder.as_ref(),
                Conj::No,
                q.as_mut().submatrix_mut(1, 1, n - 1, n - 1),
                Par::Seq,
                stack,
            );
        }
        let rows = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| if i > j + 1 { 0.0 } else { h[(i, j)] })
            .collect();
        let columns = (0..n)
            .flat_map(|j| (0..n).map(move |i| (i, j)))
            .map(|(i, j)| q[(i, j)])
            .collect();
        Self {
            n,
            h: rows,
            q: columns,
        }
    }

    /// `out ← Qᵀ v`.
    fn to_hessenberg(&self, v: &[Complex64], out: &mut [Complex64]) {
        for (o, column) in out.iter_mut().zip(self.q.chunks_exact(self.n)) {
            let (mut re, mut im) = (0.0, 0.0);
            for (&qi, vi) in column.iter().zip(v) {
                re += qi * vi.re;
                im += qi * vi.im;
            }
            *o = Complex64::new(re, im);
        }
    }

    /// `out ← out + Q v`.
    fn add_from_hessenberg(&self, v: &[Complex64], out: &mut [Complex64]) {
        for (&vp, column) in v.iter().zip(self.q.chunks_exact(self.n)) {
            for (o, &qi) in out.iter_mut().zip(column) {
                o.re += qi * vp.re;
                o.im += qi * vp.im;
            }
        }
    }
}

/// Buffers of the refinement and of the backward error, allocated once per check.
struct Scratch {
    /// An n×n complex matrix, row after row, eliminated in place.
    g: Vec<Complex64>,
    /// Right-hand side, then solution, of the eliminations.
    u: Vec<Complex64>,
    /// The residual, then its Hessenberg coordinates.
    r: Vec<Complex64>,
    r_h: Vec<Complex64>,
    /// The iterate x in Hessenberg coordinates, then the step.
    x_h: Vec<Complex64>,
    /// The split halves of x for Dekker's products (re, re, im, im).
    x_split: Vec<[f64; 4]>,
    /// Multipliers and row exchanges of a Hessenberg LU.
    multipliers: Vec<Complex64>,
    swapped: Vec<bool>,
}

impl Scratch {
    fn new(n: usize) -> Self {
        let zero = Complex64::new(0.0, 0.0);
        Self {
            g: vec![zero; n * n],
            u: vec![zero; n],
            r: vec![zero; n],
            r_h: vec![zero; n],
            x_h: vec![zero; n],
            x_split: vec![[0.0; 4]; n],
            multipliers: vec![zero; n],
            swapped: vec![false; n],
        }
    }
}

/// Pivot size of the eliminations (the 1-norm of a complex number, as LAPACK's `izamax`).
fn magnitude(z: Complex64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// Newton refinement of the eigenpair (λ, x) of `M = hi + lo` (`rows`; `form` the Hessenberg
/// form of hi); `None` when it does not converge in `max_steps` steps, meets a zero
/// pivot or leaves the finite range.
///
/// Each step solves the bordered system `[[M − λ I, −x], [cᵀ, 0]] [δx; δλ] = [−r; 0]` with the
/// Jacobian at the current (λ, x) (a full Newton step: keeping the first Jacobian, a
/// simplified Newton iteration, converges only linearly, at a rate that for eigenvalues with
/// condition ~1e9 lets two starts settle on the same eigenvalue, which the check must then
/// discard). It is solved in Hessenberg coordinates, `x = Q x̃`, `c = Q e_s` with s the
/// largest component of x̃: there δx̃_s = 0, and the system in the other n − 1 components of
/// δx̃ and δλ is `H − λ I` without its column s and with `−x̃` as last column, a matrix with
/// at most two nonzeros below the diagonal in each column, which Gaussian elimination with
/// partial pivoting factors in O(n²). Q is orthogonal to rounding, so the Jacobian is exact
/// up to a perturbation of the size of the Hessenberg reduction's backward error (ε ‖M‖, as
/// for a dense LU of the bordered matrix); the residual, which fixes the limit, is formed in
/// doubled precision in the original coordinates.
fn refine(
    form: &HessenbergForm,
    rows: &RowMajorPair,
    mut lambda: Complex64,
    mut x: Vec<Complex64>,
    max_steps: usize,
    scratch: &mut Scratch,
) -> Option<Complex64> {
    let n = form.n;
    if n == 0 || x.len() != n || rows.n != n {
        return None;
    }
    // Normalise on the largest component in Hessenberg coordinates, which then stays fixed.
    form.to_hessenberg(&x, &mut scratch.x_h);
    let (s, &pivot) = scratch
        .x_h
        .iter()
        .enumerate()
        .max_by(|p, q| p.1.norm().total_cmp(&q.1.norm()))?;
    if pivot.norm() == 0.0 || !pivot.norm().is_finite() {
        return None;
    }
    for v in x.iter_mut() {
        *v /= pivot;
    }
    for _ in 0..max_steps {
        // Residual r = M x − λ x in doubled precision, rounded once, and r̃ = Qᵀ r, x̃ = Qᵀ x.
        residual(rows, lambda, &x, &mut scratch.x_split, &mut scratch.r);
        form.to_hessenberg(&scratch.r, &mut scratch.r_h);
        form.to_hessenberg(&x, &mut scratch.x_h);
        let d_lambda = bordered_step(form, lambda, s, scratch)?;
        if !(d_lambda.re.is_finite() && d_lambda.im.is_finite()) {
            return None;
        }
        // x_h now holds δx̃; x ← x + Q δx̃.
        form.add_from_hessenberg(&scratch.x_h, &mut x);
        lambda += d_lambda;
        if d_lambda.norm() <= 2.0 * f64::EPSILON * lambda.norm().max(f64::MIN_POSITIVE) {
            return Some(lambda);
        }
    }
    None
}

/// One Newton step of [`refine`] in Hessenberg coordinates: from `r_h` (r̃) and `x_h` (x̃),
/// δλ is returned and δx̃ left in `x_h` (with δx̃_s = 0). `None` at a zero pivot.
fn bordered_step(
    form: &HessenbergForm,
    lambda: Complex64,
    s: usize,
    scratch: &mut Scratch,
) -> Option<Complex64> {
    let n = form.n;
    let zero = Complex64::new(0.0, 0.0);
    let Scratch { g, u, r_h, x_h, .. } = scratch;
    if s >= n
        || form.h.len() != n * n
        || g.len() != n * n
        || u.len() != n
        || r_h.len() != n
        || x_h.len() != n
    {
        return None;
    }
    // Every index below is < n in buffers of n (vectors) or n² (matrices) entries, checked
    // above; s < n.
    #[allow(clippy::indexing_slicing)]
    {
        // G: column p < s is column p of H − λ I, column s ≤ p < n − 1 is column p + 1, and
        // the last column is −x̃. Right-hand side −r̃.
        for i in 0..n {
            let h_row = &form.h[i * n..(i + 1) * n];
            let g_row = &mut g[i * n..(i + 1) * n];
            for (p, out) in g_row.iter_mut().enumerate().take(n - 1) {
                let q = if p < s { p } else { p + 1 };
                let d = if i == q { lambda } else { zero };
                *out = Complex64::new(h_row[q], 0.0) - d;
            }
            g_row[n - 1] = -x_h[i];
            u[i] = -r_h[i];
        }
        // Elimination: below the diagonal, column p has nonzeros down to row p + 1 (p < s) or
        // p + 2 (p ≥ s); the rows exchanged stay within that band.
        for k in 0..n {
            let last = if k + 1 == n {
                k
            } else if k < s {
                (k + 1).min(n - 1)
            } else {
                (k + 2).min(n - 1)
            };
            let mut pivot = k;
            let mut best = magnitude(g[k * n + k]);
            for i in k + 1..=last {
                let value = magnitude(g[i * n + k]);
                if value > best {
                    best = value;
                    pivot = i;
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return None;
            }
            if pivot != k {
                for j in k..n {
                    g.swap(k * n + j, pivot * n + j);
                }
                u.swap(k, pivot);
            }
            let d = g[k * n + k];
            for i in k + 1..=last {
                let l = g[i * n + k] / d;
                if l == zero {
                    continue;
                }
                for j in k + 1..n {
                    let above = g[k * n + j];
                    g[i * n + j] -= l * above;
                }
                let above = u[k];
                u[i] -= l * above;
            }
        }
        // Back substitution with the upper triangle.
        back_substitute(g, u, n);
        // Unpack: δx̃_q for q ≠ s, δx̃_s = 0, δλ last.
        for q in 0..n {
            x_h[q] = match q.cmp(&s) {
                std::cmp::Ordering::Less => u[q],
                std::cmp::Ordering::Equal => zero,
                std::cmp::Ordering::Greater => u[q - 1],
            };
        }
        Some(u[n - 1])
    }
}

/// Below this magnitude a number is split into two halves of 26 bits for Dekker's exact
/// product without overflow (2²⁷ + 1 times it stays finite).
const SPLIT_LIMIT: f64 = 1e299;

/// Solves `U x = u` in place for the upper triangle U of the row-major n × n `g` (the
/// eliminated system of the bordered Newton step and of the inverse iteration).
#[allow(clippy::indexing_slicing)] // g is n × n and u has n entries, checked by both callers.
fn back_substitute(g: &[Complex64], u: &mut [Complex64], n: usize) {
    for k in (0..n).rev() {
        let row = &g[k * n..(k + 1) * n];
        let mut sum = u[k];
        for j in k + 1..n {
            sum -= row[j] * u[j];
        }
        u[k] = sum / row[k];
    }
}

/// Veltkamp's split `a = a₁ + a₂`, each half with at most 26 significant bits.
#[inline]
fn split(a: f64) -> (f64, f64) {
    let c = 134_217_729.0 * a;
    let a1 = c - (c - a);
    (a1, a - a1)
}

/// `a b = p + e` exactly, p = fl(a b): Dekker's product of the split factors (no fused
/// multiply-add, which the baseline x86-64 target evaluates in software); exact for
/// |a|, |b| < [`SPLIT_LIMIT`] unless the product underflows.
#[inline]
fn product_error(a: (f64, f64), b: (f64, f64), p: f64) -> f64 {
    a.1 * b.1 - (((p - a.0 * b.0) - a.1 * b.0) - a.0 * b.1)
}

/// `a b = p + e` exactly: Dekker's product within [`SPLIT_LIMIT`], a fused multiply-add
/// beyond.
#[inline]
fn two_product(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    if a.abs() < SPLIT_LIMIT && b.abs() < SPLIT_LIMIT {
        (p, product_error(split(a), split(b), p))
    } else {
        (p, a.mul_add(b, -p))
    }
}

/// `hi` and `lo` stored row after row, for the residual's contiguous dot products, with the
/// split halves of `hi` for Dekker's products.
struct RowMajorPair {
    n: usize,
    hi: Vec<f64>,
    hi_split: Vec<(f64, f64)>,
    lo: Vec<f64>,
    /// Every entry of hi within [`SPLIT_LIMIT`].
    splittable: bool,
}

impl RowMajorPair {
    fn new(hi: MatRef<'_, f64>, lo: MatRef<'_, f64>) -> Self {
        let n = hi.nrows();
        let read = |m: MatRef<'_, f64>| -> Vec<f64> {
            (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| m[(i, j)])
                .collect()
        };
        let hi = read(hi);
        let splittable = hi.iter().all(|h| h.abs() < SPLIT_LIMIT);
        Self {
            n,
            hi_split: hi.iter().map(|&h| split(h)).collect(),
            hi,
            lo: read(lo),
            splittable,
        }
    }
}

/// `out ← (hi + lo) x − λ x` in doubled precision, each entry rounded once: the products of
/// hi with x exactly (Dekker's products from the split halves, `x_split` holding those of x,
/// or fused multiply-adds outside their range) in a compensated sum, and lo's products
/// (ε-small against hi's, so their rounding is of order ε²) in plain arithmetic into the
/// compensation. A real λ with a real x gives a real residual, computed as such.
fn residual(
    m: &RowMajorPair,
    lambda: Complex64,
    x: &[Complex64],
    x_split: &mut [[f64; 4]],
    out: &mut [Complex64],
) {
    let n = m.n;
    let real = lambda.im == 0.0 && x.iter().all(|v| v.im == 0.0);
    let splittable = m.splittable
        && x_split.len() == x.len()
        && x.iter()
            .all(|v| v.re.abs() < SPLIT_LIMIT && v.im.abs() < SPLIT_LIMIT);
    if splittable {
        for (s, v) in x_split.iter_mut().zip(x) {
            let (r1, r2) = split(v.re);
            let (i1, i2) = split(v.im);
            *s = [r1, r2, i1, i2];
        }
    }
    let rows =
        m.hi.chunks_exact(n)
            .zip(m.hi_split.chunks_exact(n))
            .zip(m.lo.chunks_exact(n));
    for (((hi, hi_split), lo), (o, &xi)) in rows.zip(out.iter_mut().zip(x)) {
        let mut re = Dot2::default();
        let mut im = Dot2::default();
        match (splittable, real) {
            (true, true) => {
                for (((&h, &hs), &l), (xj, xs)) in
                    hi.iter().zip(hi_split).zip(lo).zip(x.iter().zip(&*x_split))
                {
                    re.add_split(h, hs, l, xj.re, (xs[0], xs[1]));
                }
            }
            (true, false) => {
                for (((&h, &hs), &l), (xj, xs)) in
                    hi.iter().zip(hi_split).zip(lo).zip(x.iter().zip(&*x_split))
                {
                    re.add_split(h, hs, l, xj.re, (xs[0], xs[1]));
                    im.add_split(h, hs, l, xj.im, (xs[2], xs[3]));
                }
            }
            (false, _) => {
                for ((&h, &l), xj) in hi.iter().zip(lo).zip(x) {
                    re.add(h, xj.re);
                    re.c += l * xj.re;
                    im.add(h, xj.im);
                    im.c += l * xj.im;
                }
            }
        }
        re.add(-lambda.re, xi.re);
        re.add(lambda.im, xi.im);
        im.add(-lambda.re, xi.im);
        im.add(-lambda.im, xi.re);
        *o = Complex64::new(re.value(), if real { 0.0 } else { im.value() });
    }
}

/// σ_min(H − λ I) = σ_min(M − λ I) by inverse iteration on `(H − λ I)ᴴ (H − λ I)`: with the
/// LU factors of the Hessenberg `H − λ I` (O(n²), one multiplier per column), each step
/// solves with it and with its adjoint; `1 / ‖(H − λ I)⁻¹ x‖` for a unit x is never below
/// σ_min and decreases to it. Stops when it changes by less than 1e-6 relative or after 30
/// steps; an exactly singular factor (a zero pivot) gives 0.
fn smallest_singular_value(form: &HessenbergForm, lambda: Complex64, scratch: &mut Scratch) -> f64 {
    let n = form.n;
    if n == 0 {
        return f64::INFINITY;
    }
    let zero = Complex64::new(0.0, 0.0);
    let Scratch {
        g,
        u,
        multipliers,
        swapped,
        ..
    } = scratch;
    if form.h.len() != n * n
        || g.len() != n * n
        || u.len() != n
        || multipliers.len() != n
        || swapped.len() != n
    {
        return f64::NAN;
    }
    // Every index below is < n in buffers of n or n² entries, checked above.
    #[allow(clippy::indexing_slicing)]
    {
        for (gi, &h) in g.iter_mut().zip(&form.h) {
            *gi = Complex64::new(h, 0.0);
        }
        for i in 0..n {
            g[i * n + i] -= lambda;
        }
        // Factor: at column k only row k + 1 lies below the diagonal.
        for k in 0..n {
            let exchange = k + 1 < n && magnitude(g[(k + 1) * n + k]) > magnitude(g[k * n + k]);
            if exchange {
                for j in k..n {
                    g.swap(k * n + j, (k + 1) * n + j);
                }
            }
            swapped[k] = exchange;
            let d = g[k * n + k];
            if d == zero {
                return 0.0;
            }
            if k + 1 < n {
                let l = g[(k + 1) * n + k] / d;
                multipliers[k] = l;
                if l != zero {
                    for j in k + 1..n {
                        let above = g[k * n + j];
                        g[(k + 1) * n + j] -= l * above;
                    }
                }
            }
        }
        // A start with no special structure, so that it is not orthogonal to the singular
        // vector.
        for (i, v) in u.iter_mut().enumerate() {
            *v = Complex64::new(1.0 + (i as f64 * 0.618_034).fract(), 0.0);
        }
        let length = norm(u);
        for v in u.iter_mut() {
            *v /= length;
        }
        let mut estimate = f64::INFINITY;
        for _ in 0..30 {
            // u ← (H − λ I)⁻¹ u: the exchanges and multipliers, then the upper triangle.
            for k in 0..n.saturating_sub(1) {
                if swapped[k] {
                    u.swap(k, k + 1);
                }
                let above = u[k];
                u[k + 1] -= multipliers[k] * above;
            }
            back_substitute(g, u, n);
            let growth = norm(u);
            if !growth.is_finite() {
                return 0.0;
            }
            let next = 1.0 / growth;
            let settled = (estimate - next).abs() <= 1e-6 * next;
            estimate = estimate.min(next);
            if settled || growth == 0.0 {
                break;
            }
            // u ← (H − λ I)⁻ᴴ u: the adjoint of the upper triangle (forward, row by row),
            // then the multipliers and exchanges in reverse order.
            for k in 0..n {
                let row = &g[k * n..(k + 1) * n];
                let value = u[k] / row[k].conj();
                u[k] = value;
                for j in k + 1..n {
                    u[j] -= row[j].conj() * value;
                }
            }
            for k in (0..n.saturating_sub(1)).rev() {
                let below = u[k + 1];
                u[k] -= multipliers[k].conj() * below;
                if swapped[k] {
                    u.swap(k, k + 1);
                }
            }
            let length = norm(u);
            if !(length.is_finite() && length > 0.0) {
                return if length.is_finite() { estimate } else { 0.0 };
            }
            for v in u.iter_mut() {
                *v /= length;
            }
        }
        estimate
    }
}

/// Euclidean norm of a complex vector.
fn norm(v: &[Complex64]) -> f64 {
    v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}

/// A running compensated sum of products (as [`dot2`]).
#[derive(Default)]
struct Dot2 {
    s: f64,
    c: f64,
}

impl Dot2 {
    #[inline]
    fn add(&mut self, x: f64, y: f64) {
        let (p, e) = two_product(x, y);
        let (t, q) = two_sum(self.s, p);
        self.s = t;
        self.c += q + e;
    }
    /// `h y + l y` with h, y given with their split halves (both within [`SPLIT_LIMIT`]) and
    /// l ε-small against h: h y exactly, l y rounded into the compensation.
    #[inline]
    fn add_split(&mut self, h: f64, h_split: (f64, f64), l: f64, y: f64, y_split: (f64, f64)) {
        let p = h * y;
        let e = product_error(h_split, y_split, p);
        let (t, q) = two_sum(self.s, p);
        self.s = t;
        self.c += q + e + l * y;
    }
    fn value(&self) -> f64 {
        let (hi, lo) = two_sum(self.s, self.c);
        hi + lo
    }
}

/// `a + b = s + e` exactly (Knuth's TwoSum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Compensated dot product Σ xᵢ yᵢ (Ogita, Rump and Oishi's Dot2, with the exact product
/// errors of [`two_product`]): the result as an unevaluated sum hi + lo, accurate as if
/// computed in doubled precision.
fn dot2(terms: impl Iterator<Item = (f64, f64)>) -> (f64, f64) {
    let (mut s, mut c) = (0.0, 0.0);
    for (x, y) in terms {
        let (p, e) = two_product(x, y);
        let (t, q) = two_sum(s, p);
        s = t;
        c += q + e;
    }
    two_sum(s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The check on scipy's gains (not ours) of the ten-state cases of the seeded suite
    /// (`tests/reference/placement_suite.py`), against mpmath's 40-digit pole errors of the
    /// same gains committed beside them: the reported accuracy is the true error to 1 %, up to
    /// κ(V) = 3.7e11 (`n10m1_14`, where the double-precision eigenvalues are off by 2.3e-2
    /// and the check reported that figure before it retried from the requested poles).
    #[test]
    fn accuracy_of_scipy_gains_is_mpmaths_true_error() {
        let text = include_str!("../../tests/reference/placement_suite.txt");
        let numbers = |line: &str| -> Vec<f64> {
            line.split_whitespace()
                .skip(1)
                .map(|w| w.parse::<f64>().unwrap())
                .collect()
        };
        let lines: Vec<&str> = text.lines().collect();
        let mut checked = 0;
        for (i, line) in lines.iter().enumerate() {
            let words: Vec<&str> = line.split_whitespace().collect();
            if words.first() != Some(&"case") || words.get(2) != Some(&"10") {
                continue;
            }
            let (n, m) = (10, 1);
            let a = numbers(lines[i + 1]);
            let b = numbers(lines[i + 2]);
            let p = numbers(lines[i + 3]);
            let k = numbers(lines[i + 4]);
            let truth = numbers(lines[i + 5])[1];
            let a = Mat::from_fn(n, n, |r, c| a[r * n + c]);
            let b = Mat::from_fn(n, m, |r, c| b[r * m + c]);
            let k = Mat::from_fn(m, n, |r, c| k[r * n + c]);
            let poles: Vec<Complex64> = p.chunks(2).map(|z| Complex64::new(z[0], z[1])).collect();
            let check = check_closed_loop(a.as_ref(), b.as_ref(), k.as_ref(), &poles, 1.0)
                .unwrap_or_else(|e| panic!("{}: {e}", words[1]));
            assert!(
                (check.accuracy - truth).abs() <= 1e-2 * truth + 1e-15,
                "{}: reported {:e}, mpmath {truth:e}",
                words[1],
                check.accuracy
            );
            checked += 1;
        }
        assert_eq!(checked, 15);
    }

    #[test]
    fn dot2_is_exact_on_a_cancelling_sum() {
        // 1e16 + 1 − 1e16 = 1, lost entirely in plain double arithmetic.
        let (hi, lo) = dot2([(1e16, 1.0), (1.0, 1.0), (-1e16, 1.0)].into_iter());
        assert_eq!(hi + lo, 1.0);
    }

    #[test]
    fn inverse_iteration_meets_the_smallest_singular_value_of_an_svd() {
        // Seeded matrices (a linear congruential generator), shifts near an eigenvalue and
        // away from every one: up to rounding, the estimate is never below σ_min from faer's
        // SVD and meets it to 1e-6 relative (near an eigenvalue, where σ_min is isolated) or
        // 1e-2 (elsewhere).
        let mut state = 0x9e37_79b9_u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in [3, 8, 20] {
            let m = Mat::from_fn(n, n, |_, _| next());
            let eigenvalues = m.eigenvalues().unwrap();
            let near = eigenvalues[0] * (1.0 + 1e-9);
            let far = Complex64::new(0.3, 0.7);
            for (lambda, band) in [(near, 1e-6), (far, 1e-2)] {
                let shifted = Mat::<Complex64>::from_fn(n, n, |i, j| {
                    Complex64::new(m[(i, j)], 0.0) - if i == j { lambda } else { 0.0.into() }
                });
                let exact = shifted
                    .singular_values()
                    .unwrap()
                    .iter()
                    .copied()
                    .fold(f64::INFINITY, f64::min);
                let form = HessenbergForm::new(m.as_ref());
                let estimate = smallest_singular_value(&form, lambda, &mut Scratch::new(n));
                // Both are computed in double precision: absolute accuracy ~ n ε ‖M − λI‖.
                let rounding = 4.0 * n as f64 * f64::EPSILON * shifted.norm_l2();
                assert!(
                    estimate >= exact - rounding,
                    "n = {n}: {estimate} < {exact}"
                );
                assert!(
                    estimate <= exact * (1.0 + band) + rounding,
                    "n = {n}: {estimate} vs {exact}"
                );
            }
        }
        // An exactly singular shift.
        let m = Mat::from_fn(2, 2, |i, j| [[1.0, 0.0], [0.0, 2.0]][i][j]);
        let form = HessenbergForm::new(m.as_ref());
        assert_eq!(
            smallest_singular_value(&form, Complex64::new(2.0, 0.0), &mut Scratch::new(2)),
            0.0
        );
    }

    #[test]
    fn refinement_recovers_the_eigenvalue_of_a_nearly_defective_matrix() {
        // [[1, 1], [δ, 1]] has eigenvalues 1 ± √δ; at δ = 2^-60 the pair is 2^-30 apart and
        // its eigenvector matrix has condition ~2^30.
        let delta = 2f64.powi(-60);
        let hi = Mat::from_fn(2, 2, |i, j| [[1.0, 1.0], [delta, 1.0]][i][j]);
        let lo = Mat::<f64>::zeros(2, 2);
        let root = 2f64.powi(-30);
        let start = Complex64::new(1.0 + root * (1.0 + 1e-7), 0.0);
        let x = vec![Complex64::new(1.0, 0.0), Complex64::new(root, 0.0)];
        let rows = RowMajorPair::new(hi.as_ref(), lo.as_ref());
        let form = HessenbergForm::new(hi.as_ref());
        let l = refine(
            &form,
            &rows,
            start,
            x,
            MAX_NEWTON_STEPS,
            &mut Scratch::new(2),
        )
        .unwrap();
        assert!((l.re - (1.0 + root)).abs() <= 4.0 * f64::EPSILON, "{l}");
    }

    /// Seeded entries in [−0.5, 0.5) (a linear congruential generator).
    fn seeded(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    #[test]
    fn dekker_products_are_the_fused_multiply_add_errors() {
        let mut next = seeded(7);
        for _ in 0..10_000 {
            let a = next() * 10f64.powi((next() * 40.0) as i32);
            let b = next() * 10f64.powi((next() * 40.0) as i32);
            let (p, e) = two_product(a, b);
            assert_eq!(p, a * b);
            assert_eq!(e, a.mul_add(b, -p), "{a:e} × {b:e}");
        }
    }

    #[test]
    fn hessenberg_form_reproduces_the_matrix() {
        let mut next = seeded(11);
        for n in [1, 2, 7, 30] {
            let m = Mat::from_fn(n, n, |_, _| next());
            let form = HessenbergForm::new(m.as_ref());
            let h = Mat::from_fn(n, n, |i, j| form.h[i * n + j]);
            let q = Mat::from_fn(n, n, |i, j| form.q[j * n + i]);
            for j in 0..n {
                for i in j + 2..n {
                    assert_eq!(h[(i, j)], 0.0);
                }
            }
            let eye = Mat::<f64>::identity(n, n);
            assert!((q.transpose() * &q - &eye).norm_l2() <= 1e-14 * n as f64);
            let back = &q * &h * q.transpose();
            assert!((&back - &m).norm_l2() <= 1e-14 * n as f64 * m.norm_l2());
        }
    }

    #[test]
    fn bordered_step_solves_the_dense_bordered_system() {
        // The Newton step in Hessenberg coordinates against faer's dense LU of the bordered
        // matrix [[M − λ I, −x], [cᵀ, 0]], c = Q e_s, in the original coordinates.
        use faer::linalg::solvers::Solve;
        let mut next = seeded(13);
        let n = 12;
        let m = Mat::from_fn(n, n, |_, _| next());
        let form = HessenbergForm::new(m.as_ref());
        let q = Mat::from_fn(n, n, |i, j| form.q[j * n + i]);
        let lambda = Complex64::new(0.3, 0.2);
        let x: Vec<Complex64> = (0..n).map(|_| Complex64::new(next(), next())).collect();
        let r: Vec<Complex64> = (0..n).map(|_| Complex64::new(next(), next())).collect();
        for s in [0, 5, n - 1] {
            let mut scratch = Scratch::new(n);
            form.to_hessenberg(&x, &mut scratch.x_h);
            form.to_hessenberg(&r, &mut scratch.r_h);
            let d_lambda = bordered_step(&form, lambda, s, &mut scratch).unwrap();
            let mut dx = vec![Complex64::new(0.0, 0.0); n];
            form.add_from_hessenberg(&scratch.x_h, &mut dx);
            let jacobian = Mat::<Complex64>::from_fn(n + 1, n + 1, |p, c| {
                if p < n && c < n {
                    let d = if p == c { lambda } else { 0.0.into() };
                    Complex64::new(m[(p, c)], 0.0) - d
                } else if p < n {
                    -x[p]
                } else if c < n {
                    Complex64::new(q[(c, s)], 0.0)
                } else {
                    0.0.into()
                }
            });
            let rhs =
                Mat::<Complex64>::from_fn(n + 1, 1, |p, _| if p < n { -r[p] } else { 0.0.into() });
            let dense = jacobian.partial_piv_lu().solve(&rhs);
            assert!((d_lambda - dense[(n, 0)]).norm() <= 1e-12 * dense[(n, 0)].norm().max(1.0));
            for i in 0..n {
                assert!((dx[i] - dense[(i, 0)]).norm() <= 1e-12, "s = {s}, row {i}");
            }
        }
    }

    #[test]
    fn residual_in_doubled_precision_is_the_exact_sum_rounded_once() {
        // Dyadic data, summed exactly in i128 units of 2⁻⁶⁰: hi has ±2⁶⁰ in columns 0 and 2
        // (cancelling, so that plain left-to-right arithmetic loses column 1), lo multiples of
        // 2⁻⁶⁰, integer x and λ. The doubled-precision residual is the exact value rounded
        // once, for a real x with real λ (the real path) and a complex x and λ.
        let n = 5;
        let big = 2f64.powi(60);
        let hi = Mat::from_fn(n, n, |i, j| match j {
            0 => big,
            2 => -big,
            _ => ((i * 3 + j * 7) % 11) as f64 - 5.0,
        });
        let lo = Mat::from_fn(n, n, |i, j| ((i + 2 * j) % 5) as f64 * 2f64.powi(-60));
        let rows = RowMajorPair::new(hi.as_ref(), lo.as_ref());
        let unit = |v: f64| (v * 2f64.powi(60)) as i128;
        let cases = [
            (
                Complex64::new(3.0, 0.0),
                (0..n)
                    .map(|i| Complex64::new(1.0 + (i % 2) as f64, 0.0))
                    .collect::<Vec<_>>(),
            ),
            (
                Complex64::new(-2.0, 1.0),
                (0..n)
                    .map(|i| Complex64::new(1.0, if i == 2 { 1.0 } else { -(i as f64) }))
                    .collect(),
            ),
        ];
        for (lambda, x) in cases {
            // Column 0 and 2 carry x_0 = x_2 (real parts) so the ±2⁶⁰ terms cancel exactly.
            let mut out = vec![Complex64::new(0.0, 0.0); n];
            residual(&rows, lambda, &x, &mut vec![[0.0; 4]; n], &mut out);
            for i in 0..n {
                let (mut re, mut im) = (0i128, 0i128);
                for j in 0..n {
                    let (h, l) = (hi[(i, j)] as i128, unit(lo[(i, j)]));
                    let (xr, xi) = (x[j].re as i128, x[j].im as i128);
                    re += h * (xr << 60) + l * xr;
                    im += h * (xi << 60) + l * xi;
                }
                let (lr, li) = (lambda.re as i128, lambda.im as i128);
                let (xr, xi) = (x[i].re as i128, x[i].im as i128);
                re -= (lr * xr - li * xi) << 60;
                im -= (lr * xi + li * xr) << 60;
                let scale = 2f64.powi(-60);
                assert_eq!(out[i].re, re as f64 * scale, "row {i}, λ = {lambda}");
                assert_eq!(out[i].im, im as f64 * scale, "row {i}, λ = {lambda}");
            }
        }
    }
}
