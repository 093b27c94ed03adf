//! Structured inputs and independent checks shared by the fuzz targets.
//!
//! The targets build their inputs with `arbitrary` from the types here: numbers that are
//! often ordinary (small multiples of 1/4, scaled decimals) and sometimes hostile (NaN, ±∞,
//! `f64::MAX`, subnormals, raw bit patterns), small matrices filled from such numbers, and
//! pole requests (real poles, conjugate pairs, unpaired complex poles, repeats, pairs whose
//! partners differ by a few ulps). The checks recompute what a result claims with code that
//! does not share the library's numerics: a one-sided Jacobi SVD written here for "λ is an
//! eigenvalue" (it cannot panic: it scales its input, caps its sweeps and answers `None`
//! where it cannot answer), a Taylor series with squaring for the matrix exponential, an
//! optimal bottleneck matching for "these two multisets agree".
//!
//! This file is also included by the tests that replay the committed seeds in `cargo test`
//! (`crates/vs-design/tests/it/fuzz_corpus.rs`, `crates/vs-control/tests/it/fuzz_corpus.rs`),
//! so it names nothing from the crate it is compiled in.

use arbitrary::Arbitrary;
use faer::{Mat, MatRef};
use nalgebra::DMatrix;
use num_complex::Complex64;

/// Largest Frobenius norm for which the numerical checks are applied. Above it the products
/// in the bounds may overflow; the targets still require "no panic" there.
pub const CHECK_SCALE_LIMIT: f64 = 1e100;

/// Smallest nonzero norm for which the numerical checks are applied: below it, products of
/// entries underflow and the decompositions (and the checks) lose their relative accuracy.
pub const CHECK_SCALE_FLOOR: f64 = 1e-100;

/// Whether a nonnegative figure is in the range where the numerical checks apply: zero, or
/// between [`CHECK_SCALE_FLOOR`] and [`CHECK_SCALE_LIMIT`].
pub fn checkable(x: f64) -> bool {
    x == 0.0 || (CHECK_SCALE_FLOOR..CHECK_SCALE_LIMIT).contains(&x.abs())
}

/// An absolute floor added to every rounding bound: relative bounds do not hold for
/// subnormal numbers, whose products lose their precision.
pub const ABS_FLOOR: f64 = 1e-300;

/// Values a fuzzer rarely reaches through random bits but that break numerics.
const SPECIALS: [f64; 20] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    1e-300,
    1e300,
    f64::EPSILON,
    1.0 + f64::EPSILON,
    1e154,
    -1e154,
    1e-154,
    2.0,
];

/// A number drawn by the fuzzer.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum Num {
    /// `k / 4` for `k ∈ [−128, 127]`: small values, exact in binary, often equal.
    Small(i8),
    /// `mantissa / 1024 · 10^e` with `e = exponent mod 40 − 20`: wide but finite.
    Scaled {
        /// The mantissa, divided by 1024.
        mantissa: i16,
        /// The decimal exponent, reduced into `[−20, 19]`.
        exponent: i8,
    },
    /// One of a list of special values (NaN, ±∞, extremes, subnormals, ε).
    Special(u8),
    /// Any bit pattern.
    Raw(f64),
}

impl Num {
    /// The value.
    pub fn value(self) -> f64 {
        match self {
            Num::Small(k) => f64::from(k) / 4.0,
            Num::Scaled { mantissa, exponent } => {
                let e = i32::from(exponent).rem_euclid(40) - 20;
                f64::from(mantissa) / 1024.0 * 10f64.powi(e)
            }
            Num::Special(k) => SPECIALS[usize::from(k) % SPECIALS.len()],
            Num::Raw(x) => x,
        }
    }
}

/// The value of an optional number, or `default` when absent.
pub fn value_or(n: Option<Num>, default: f64) -> f64 {
    n.map_or(default, Num::value)
}

/// A dimension in `0..=max` from a raw byte.
pub fn dim(raw: u8, max: usize) -> usize {
    usize::from(raw) % (max + 1)
}

/// A `rows × cols` matrix filled column by column from `entries`, zero past their end (so
/// short inputs give sparse matrices, and with them uncontrollable pairs).
pub fn matrix(rows: usize, cols: usize, entries: &[Num]) -> Mat<f64> {
    Mat::from_fn(rows, cols, |i, j| {
        entries.get(j * rows + i).map_or(0.0, |n| n.value())
    })
}

/// A request for one or two poles.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum PoleRequest {
    /// One real pole.
    Real(Num),
    /// A complex pole and its exact conjugate.
    Pair {
        /// Real part.
        re: Num,
        /// Imaginary part.
        im: Num,
    },
    /// A complex pole without its conjugate.
    Unpaired {
        /// Real part.
        re: Num,
        /// Imaginary part.
        im: Num,
    },
    /// The previous pole again (a repeated pole).
    RepeatLast,
    /// A complex pole and a partner whose imaginary part is off by `offset · 1e-14`
    /// relative (within the conjugate tolerance for small offsets, outside it for large).
    NearPair {
        /// Real part.
        re: Num,
        /// Imaginary part.
        im: Num,
        /// The relative offset of the partner, in units of 1e-14.
        offset: i8,
    },
}

/// Expands the requests into a pole list of at most `max` poles.
pub fn poles(requests: &[PoleRequest], max: usize) -> Vec<Complex64> {
    let mut out = Vec::new();
    for r in requests {
        match *r {
            PoleRequest::Real(x) => out.push(Complex64::new(x.value(), 0.0)),
            PoleRequest::Pair { re, im } => {
                let p = Complex64::new(re.value(), im.value());
                out.push(p);
                out.push(p.conj());
            }
            PoleRequest::Unpaired { re, im } => out.push(Complex64::new(re.value(), im.value())),
            PoleRequest::RepeatLast => {
                if let Some(&p) = out.last() {
                    out.push(p);
                }
            }
            PoleRequest::NearPair { re, im, offset } => {
                let p = Complex64::new(re.value(), im.value());
                out.push(p);
                out.push(Complex64::new(
                    p.re,
                    -p.im * (1.0 + f64::from(offset) * 1e-14),
                ));
            }
        }
        if out.len() >= max {
            out.truncate(max);
            break;
        }
    }
    out
}

/// Frobenius norm, computed here (not by the library), scaled by the largest entry so that
/// neither tiny nor huge entries underflow or overflow in the squares.
pub fn frobenius(m: MatRef<'_, f64>) -> f64 {
    let mut largest = 0.0_f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            largest = largest.max(m[(i, j)].abs());
        }
    }
    if largest == 0.0 || !largest.is_finite() {
        return largest;
    }
    let mut sum = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let x = m[(i, j)] / largest;
            sum += x * x;
        }
    }
    largest * sum.sqrt()
}

/// Whether every entry is finite.
pub fn all_finite(m: MatRef<'_, f64>) -> bool {
    (0..m.ncols()).all(|j| (0..m.nrows()).all(|i| m[(i, j)].is_finite()))
}

/// `‖X − Y‖_F` for two matrices of the same shape.
pub fn distance(x: MatRef<'_, f64>, y: MatRef<'_, f64>) -> f64 {
    assert_eq!((x.nrows(), x.ncols()), (y.nrows(), y.ncols()));
    // Through the scaled norm: two matrices of size 1e177 differing in the last digits must not
    // give an infinite distance from the squares of their differences.
    let difference = Mat::from_fn(x.nrows(), x.ncols(), |i, j| x[(i, j)] - y[(i, j)]);
    frobenius(difference.as_ref())
}

/// Plain triple-loop product, independent of faer's kernels.
pub fn product(x: MatRef<'_, f64>, y: MatRef<'_, f64>) -> Mat<f64> {
    assert_eq!(x.ncols(), y.nrows());
    Mat::from_fn(x.nrows(), y.ncols(), |i, j| {
        (0..x.ncols()).map(|k| x[(i, k)] * y[(k, j)]).sum()
    })
}

/// Smallest singular value of `M − λ I` (`None` if M or λ is not finite, beyond 1e150, or the
/// reference SVD does not converge). Zero exactly when λ is an eigenvalue of M; by Weyl's
/// inequality it is at most `‖E‖₂ + |λ − μ|` when μ is an exact eigenvalue of `M + E`.
pub fn sigma_min_shifted(m: MatRef<'_, f64>, lambda: Complex64) -> Option<f64> {
    let n = m.nrows();
    if n == 0 {
        return None;
    }
    const REFERENCE_RANGE: f64 = 1e150;
    let in_range = |x: f64| x.is_finite() && x.abs() <= REFERENCE_RANGE;
    let entries_in_range = (0..m.ncols()).all(|j| (0..n).all(|i| in_range(m[(i, j)])));
    if !(entries_in_range && in_range(lambda.re) && in_range(lambda.im)) {
        return None;
    }
    let shifted = DMatrix::<Complex64>::from_fn(n, m.ncols(), |i, j| {
        let diag = if i == j {
            lambda
        } else {
            Complex64::new(0.0, 0.0)
        };
        Complex64::new(m[(i, j)], 0.0) - diag
    });
    smallest_singular_value(&shifted)
}

/// Most sweeps of the reference SVD; a matrix of the targets' sizes (at most 12 columns)
/// converges in well under 20.
const JACOBI_SWEEPS: usize = 60;

/// The smallest singular value of a complex matrix by one-sided (Hestenes) Jacobi rotations:
/// the columns are rotated in pairs until every pair is orthogonal to rounding, and the
/// singular values are then the column norms. Written here as the targets' reference because
/// nalgebra 0.35's SVD panics ("Singular value was NaN") on some finite inputs.
///
/// It cannot panic: the matrix is scaled by its largest entry first (so no square overflows),
/// every index is in range, the sweeps are capped, and it answers `None` for a non-finite
/// entry, an empty matrix or no convergence. Entries far below the largest (under about
/// 1e-154 of it) lose their squares to underflow; the column norms then overestimate σ_min
/// by at most that much, far below every bound the targets compare it with.
pub fn smallest_singular_value(a: &DMatrix<Complex64>) -> Option<f64> {
    let (rows, cols) = a.shape();
    if rows == 0 || cols == 0 {
        return None;
    }
    // σ(A) = σ(Aᴴ): rotate the columns of the tall orientation, whose columns are at most as
    // many as its rows, so that the smallest column norm is σ_min.
    let mut w = if rows >= cols { a.clone() } else { a.adjoint() };
    let (r, c) = w.shape();
    let largest = w
        .iter()
        .map(|z| z.re.abs().max(z.im.abs()))
        .fold(0.0, f64::max);
    if !w.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        return None;
    }
    if largest == 0.0 {
        return Some(0.0);
    }
    w.iter_mut().for_each(|z| *z /= largest);
    let mut converged = false;
    for _ in 0..JACOBI_SWEEPS {
        let mut rotated = false;
        for p in 0..c {
            for q in p + 1..c {
                let (mut alpha, mut beta) = (0.0_f64, 0.0_f64);
                let mut gamma = Complex64::new(0.0, 0.0);
                for i in 0..r {
                    let (x, y) = (w[(i, p)], w[(i, q)]);
                    alpha += x.norm_sqr();
                    beta += y.norm_sqr();
                    gamma += x.conj() * y;
                }
                let g = gamma.norm();
                if !(alpha.is_finite() && beta.is_finite() && g.is_finite()) {
                    return None;
                }
                if g <= f64::EPSILON * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                // The real rotation that diagonalises [[α, |γ|], [|γ|, β]], applied after
                // turning column q by the phase of γ; t is the smaller root of
                // t² + 2ζt − 1 = 0 (ζ = ±∞ gives t = 0).
                let zeta = (beta - alpha) / (2.0 * g);
                let t = zeta.signum() / (zeta.abs() + zeta.hypot(1.0));
                let cs = 1.0 / t.hypot(1.0);
                let sn = cs * t;
                let phase = (gamma / g).conj();
                for i in 0..r {
                    let x = w[(i, p)];
                    let y = w[(i, q)] * phase;
                    w[(i, p)] = x * cs - y * sn;
                    w[(i, q)] = x * sn + y * cs;
                }
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }
    if !converged {
        return None;
    }
    (0..c)
        .map(|j| {
            // A scaled column norm: the entries are at most about 1 after the scaling.
            let column_largest = (0..r).map(|i| w[(i, j)].norm()).fold(0.0, f64::max);
            if column_largest == 0.0 {
                return 0.0;
            }
            let sum: f64 = (0..r)
                .map(|i| (w[(i, j)] / column_largest).norm_sqr())
                .sum();
            column_largest * sum.sqrt() * largest
        })
        .reduce(f64::min)
}

/// `e^A` by a Taylor series of `A / 2^s` (‖A / 2^s‖_F ≤ 1/2, 30 terms, a truncation below
/// 1e-40 relative) squared s times: the reference exponential of the targets, written here
/// because nalgebra's unwraps an LU solve. `None` for a non-finite A or `‖A‖_F > 50`, where
/// the squarings would amplify rounding beyond the targets' bounds.
pub fn exponential_reference(a: MatRef<'_, f64>) -> Option<Mat<f64>> {
    let n = a.nrows();
    let norm = frobenius(a);
    if !(norm.is_finite() && norm <= 50.0) || a.ncols() != n {
        return None;
    }
    let mut squarings = 0;
    let mut scale = 1.0;
    while norm * scale > 0.5 {
        scale *= 0.5;
        squarings += 1;
    }
    let scaled = Mat::from_fn(n, n, |i, j| a[(i, j)] * scale);
    let mut term = Mat::<f64>::identity(n, n);
    let mut sum = Mat::<f64>::identity(n, n);
    for k in 1..=30 {
        let next = product(term.as_ref(), scaled.as_ref());
        term = Mat::from_fn(n, n, |i, j| next[(i, j)] / f64::from(k));
        sum = Mat::from_fn(n, n, |i, j| sum[(i, j)] + term[(i, j)]);
    }
    for _ in 0..squarings {
        sum = product(sum.as_ref(), sum.as_ref());
    }
    Some(sum)
}

/// Asserts that every λ of `target` is an eigenvalue of the square matrix `closed` to within
/// `accuracy · max(1, max |target|)`, the relative distance the library reports, plus the
/// backward error of an eigenvalue solver and of the SVD that checks it.
///
/// The check is free of eigenvector conditioning: if the library's achieved eigenvalue μ is an
/// exact eigenvalue of `closed + E` and `|λ − μ| ≤ accuracy · scale`, then
/// `σ_min(closed − λI) ≤ ‖E‖₂ + accuracy · scale`. A gain that does not place λ gives a
/// σ_min of the order of the distance from λ to the nearest eigenvalue (times a conditioning
/// factor), which this catches whenever that exceeds the bound.
///
/// `formation` is the size of the terms that were subtracted to form `closed`
/// (`‖A‖ + ‖B‖ ‖K‖`): with a large gain, `A − BK` formed by two codes differs by rounding of
/// that size, not of `‖closed‖`.
pub fn assert_places(
    closed: MatRef<'_, f64>,
    target: &[Complex64],
    accuracy: f64,
    formation: f64,
    what: &str,
) {
    let n = closed.nrows();
    assert_eq!(
        target.len(),
        n,
        "{what}: target has {} poles for n = {n}",
        target.len()
    );
    let norm = frobenius(closed);
    let scale = target.iter().map(|p| p.norm()).fold(1.0_f64, f64::max);
    if !(checkable(norm) && scale < CHECK_SCALE_LIMIT && formation < CHECK_SCALE_LIMIT) {
        return;
    }
    for &lambda in target {
        let Some(sigma) = sigma_min_shifted(closed, lambda) else {
            continue;
        };
        let solver = 1e3
            * (n as f64)
            * f64::EPSILON
            * (norm.max(formation) + lambda.norm() * (n as f64).sqrt());
        let bound = accuracy * scale * (1.0 + 1e-9) + solver + ABS_FLOOR;
        assert!(
            sigma <= bound,
            "{what}: requested pole {lambda} is not an eigenvalue of the closed loop: \
             σ_min(closed − λI) = {sigma:e} > bound {bound:e} (reported accuracy {accuracy:e}, \
             ‖closed‖_F = {norm:e})"
        );
    }
}

/// The optimal bottleneck distance between two multisets of equal size: the smallest d such
/// that a one-to-one matching pairs every element with one within d (infinite for sizes that
/// differ). Exact, by bisection over the candidate distances with augmenting paths.
pub fn bottleneck_distance(x: &[Complex64], y: &[Complex64]) -> f64 {
    if x.len() != y.len() {
        return f64::INFINITY;
    }
    if x.is_empty() {
        return 0.0;
    }
    let mut candidates: Vec<f64> = x
        .iter()
        .flat_map(|a| y.iter().map(move |b| (a - b).norm()))
        .collect();
    candidates.sort_by(f64::total_cmp);
    let (mut low, mut high) = (0usize, candidates.len() - 1);
    while low < high {
        let mid = (low + high) / 2;
        if perfect_matching(x, y, candidates[mid]) {
            high = mid;
        } else {
            low = mid + 1;
        }
    }
    candidates[low]
}

fn perfect_matching(x: &[Complex64], y: &[Complex64], limit: f64) -> bool {
    let mut owner: Vec<Option<usize>> = vec![None; y.len()];
    for i in 0..x.len() {
        let mut seen = vec![false; y.len()];
        if !augment(i, x, y, limit, &mut owner, &mut seen) {
            return false;
        }
    }
    true
}

fn augment(
    i: usize,
    x: &[Complex64],
    y: &[Complex64],
    limit: f64,
    owner: &mut [Option<usize>],
    seen: &mut [bool],
) -> bool {
    for j in 0..y.len() {
        if seen[j] || (x[i] - y[j]).norm() > limit {
            continue;
        }
        seen[j] = true;
        let free = match owner[j] {
            None => true,
            Some(k) => augment(k, x, y, limit, owner, seen),
        };
        if free {
            owner[j] = Some(i);
            return true;
        }
    }
    false
}

/// Converts a faer matrix to nalgebra, entry by entry.
pub fn to_nalgebra(m: MatRef<'_, f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// Smallest singular value of the Rosenbrock matrix `[[A − λI, B], [C, 0]]` (`None` where
/// the reference SVD cannot answer).
pub fn rosenbrock_sigma_min(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    lambda: Complex64,
) -> Option<f64> {
    let n = a.nrows();
    let m = b.ncols();
    let pencil = DMatrix::<Complex64>::from_fn(n + m, n + m, |i, j| {
        let entry = match (i < n, j < n) {
            (true, true) => a[(i, j)],
            (true, false) => b[(i, j - n)],
            (false, true) => c[(i - n, j)],
            (false, false) => 0.0,
        };
        let shift = if i == j && i < n {
            lambda
        } else {
            Complex64::new(0.0, 0.0)
        };
        Complex64::new(entry, 0.0) - shift
    });
    smallest_singular_value(&pencil)
}
