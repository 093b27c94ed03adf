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
//!    A refinement that does not converge, or lands on the eigenvalue another start also
//!    reached (so that one eigenvalue would be counted twice and another not at all), is
//!    discarded and the computed eigenvalue kept, which can only make the check stricter;
//! 3. the backward error `max_i σ_min(M − λ_i I) / (‖A_bal‖_F + ‖(B K)_bal‖_F)` over the
//!    requested λ_i (the relative size of the smallest perturbation of the balanced closed
//!    loop that makes λ_i an eigenvalue) is reported beside the eigenvector condition number:
//!    their product bounds, to first order, what any double-precision gain can promise.

use faer::{Mat, MatRef};
use num_complex::Complex64;

use crate::DesignError;
use crate::balance::{balancing_scales, similarity};
use crate::dense::{relative_spectrum_distance, sort_eigenvalues};

/// Most Newton steps of one eigenvalue refinement.
const MAX_NEWTON_STEPS: usize = 8;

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
    let refined: Vec<Option<Complex64>> = computed
        .iter()
        .enumerate()
        .map(|(c, &mu)| {
            let x: Vec<Complex64> = (0..n).map(|i| vectors[(i, c)]).collect();
            refine(m_hi.as_ref(), m_lo.as_ref(), mu, x)
        })
        .collect();
    // Two starts refined onto the same eigenvalue would hide the one neither found: both are
    // then discarded.
    let coincide = |p: Complex64, q: Complex64| {
        (p - q).norm() <= DUPLICATE_TOLERANCE * p.norm().max(q.norm()).max(1.0)
    };
    let mut achieved: Vec<Complex64> = refined
        .iter()
        .enumerate()
        .map(|(c, r)| {
            let mu = computed
                .get(c)
                .copied()
                .unwrap_or(Complex64::new(f64::NAN, 0.0));
            match *r {
                Some(l) => {
                    let duplicate = refined
                        .iter()
                        .enumerate()
                        .any(|(o, other)| o != c && other.is_some_and(|q| coincide(l, q)));
                    if duplicate { mu } else { l }
                }
                None => mu,
            }
        })
        .collect();
    sort_eigenvalues(&mut achieved);
    let accuracy = relative_spectrum_distance(&achieved, target);

    let mut backward = 0.0_f64;
    for &lambda in target {
        let shifted = Mat::<Complex64>::from_fn(n, n, |i, j| {
            let d = if i == j {
                lambda
            } else {
                Complex64::new(0.0, 0.0)
            };
            Complex64::new(m_hi[(i, j)], 0.0) - d
        });
        let s = shifted
            .singular_values()
            .map_err(|_| DesignError::NoConvergence {
                what: "singular value decomposition",
            })?;
        let smallest = s.iter().copied().fold(f64::INFINITY, f64::min);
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

/// Newton refinement of the eigenpair (λ, x) of `M = hi + lo`; `None` when it does not
/// converge in [`MAX_NEWTON_STEPS`] steps or leaves the finite range.
fn refine(
    hi: MatRef<'_, f64>,
    lo: MatRef<'_, f64>,
    mut lambda: Complex64,
    mut x: Vec<Complex64>,
) -> Option<Complex64> {
    let n = hi.nrows();
    // Normalise on the largest component, which then stays fixed.
    let (s, &pivot) = x
        .iter()
        .enumerate()
        .max_by(|p, q| p.1.norm().total_cmp(&q.1.norm()))?;
    if pivot.norm() == 0.0 {
        return None;
    }
    for v in x.iter_mut() {
        *v /= pivot;
    }
    for _ in 0..MAX_NEWTON_STEPS {
        // Residual r = M x − λ x in doubled precision, rounded once.
        let r: Vec<Complex64> = (0..n)
            .map(|i| {
                let xi = x_at(&x, i);
                let re_terms = (0..n)
                    .flat_map(|j| [(hi[(i, j)], x_at(&x, j).re), (lo[(i, j)], x_at(&x, j).re)])
                    .chain([(-lambda.re, xi.re), (lambda.im, xi.im)]);
                let im_terms = (0..n)
                    .flat_map(|j| [(hi[(i, j)], x_at(&x, j).im), (lo[(i, j)], x_at(&x, j).im)])
                    .chain([(-lambda.re, xi.im), (-lambda.im, xi.re)]);
                let (re, re_lo) = dot2(re_terms);
                let (im, im_lo) = dot2(im_terms);
                Complex64::new(re + re_lo, im + im_lo)
            })
            .collect();
        // Bordered Jacobian [[M − λ I, −x], [e_sᵀ, 0]].
        let j = Mat::<Complex64>::from_fn(n + 1, n + 1, |p, q| {
            if p < n && q < n {
                let d = if p == q {
                    lambda
                } else {
                    Complex64::new(0.0, 0.0)
                };
                Complex64::new(hi[(p, q)], 0.0) - d
            } else if p < n {
                -x_at(&x, p)
            } else if q == s {
                Complex64::new(1.0, 0.0)
            } else {
                Complex64::new(0.0, 0.0)
            }
        });
        let rhs = Mat::<Complex64>::from_fn(n + 1, 1, |p, _| {
            r.get(p).map_or(Complex64::new(0.0, 0.0), |v| -v)
        });
        let step = faer::linalg::solvers::Solve::solve(&j.partial_piv_lu(), &rhs);
        let d_lambda = step[(n, 0)];
        if !(d_lambda.re.is_finite() && d_lambda.im.is_finite()) {
            return None;
        }
        for (p, v) in x.iter_mut().enumerate() {
            *v += step[(p, 0)];
        }
        lambda += d_lambda;
        if d_lambda.norm() <= 2.0 * f64::EPSILON * lambda.norm().max(f64::MIN_POSITIVE) {
            return Some(lambda);
        }
    }
    None
}

fn x_at(x: &[Complex64], i: usize) -> Complex64 {
    x.get(i).copied().unwrap_or(Complex64::new(0.0, 0.0))
}

/// `a + b = s + e` exactly (Knuth's TwoSum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Compensated dot product Σ xᵢ yᵢ (Ogita, Rump and Oishi's Dot2, with the product errors
/// from a fused multiply-add): the result as an unevaluated sum hi + lo, accurate as if
/// computed in doubled precision.
fn dot2(terms: impl Iterator<Item = (f64, f64)>) -> (f64, f64) {
    let (mut s, mut c) = (0.0, 0.0);
    for (x, y) in terms {
        let p = x * y;
        let e = x.mul_add(y, -p);
        let (t, q) = two_sum(s, p);
        s = t;
        c += q + e;
    }
    two_sum(s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot2_is_exact_on_a_cancelling_sum() {
        // 1e16 + 1 − 1e16 = 1, lost entirely in plain double arithmetic.
        let (hi, lo) = dot2([(1e16, 1.0), (1.0, 1.0), (-1e16, 1.0)].into_iter());
        assert_eq!(hi + lo, 1.0);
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
        let l = refine(hi.as_ref(), lo.as_ref(), start, x).unwrap();
        assert!((l.re - (1.0 + root)).abs() <= 4.0 * f64::EPSILON, "{l}");
    }
}
