//! Controllability and observability: the orthogonal staircase (Kalman) decomposition that
//! separates the controllable from the uncontrollable modes, the numerical rank of the
//! controllability matrix by SVD, and the Popov–Belevitch–Hautus (PBH) test per eigenvalue.
//! Observability is the same computation on the dual pair (Aᵀ, Cᵀ).
//!
//! Decisions are taken on the staircase, which uses only orthogonal transformations; the
//! controllability matrix `[B AB … Aⁿ⁻¹B]` is reported for reference but its singular values
//! are badly scaled for stiff systems (paper A's A has entries from 1 to 6 666).

use faer::{Mat, MatRef};
use num_complex::Complex64;

use crate::DesignError;
use crate::balance::{balancing_scales, similarity};
use crate::dense::{
    check_finite, check_shape, check_square, eigenvalues, frobenius, rank_tolerance, rank_with,
    singular_values,
};

/// Options for the rank decisions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RankOptions {
    /// Relative tolerance: a singular value of a staircase block at most
    /// `relative_tolerance · ‖[A B]‖_F` counts as zero.
    /// Default: `n² · ε · 10`, set when `None` (ten times SLICOT `AB01ND`'s default).
    ///
    /// The staircase amplifies the rounding already in computed data (e.g. a pair formed by a
    /// floating-point similarity) by the conditioning of its Krylov basis: hidden
    /// uncontrollable modes then show "zeros" of up to ~5e-11 relative, above the default,
    /// while exact data can have genuine couplings below that. No fixed default separates the
    /// two; for computed data, pass the data's relative accuracy here and compare with the PBH
    /// figures of [`controllability`]. See `docs/numerical-limits.md`, section 6.
    pub relative_tolerance: Option<f64>,
    /// Reserved for options to come: build with `..Default::default()` or a constructor.
    #[doc(hidden)]
    pub non_exhaustive: crate::NonExhaustive,
}

impl Default for RankOptions {
    /// No explicit tolerance: the default `10 n² ε` scaled by the norm of `[A B]` is used.
    fn default() -> Self {
        Self {
            relative_tolerance: None,
            non_exhaustive: crate::NonExhaustive::default(),
        }
    }
}

/// The PBH test of one eigenvalue λ of A: `rank [λI − A, B] = n` means the mode is controllable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PbhTest {
    /// The eigenvalue λ.
    pub eigenvalue: Complex64,
    /// Smallest singular value of `[λI − A, B]`: a distance-to-uncontrollability figure for λ.
    pub smallest_singular_value: f64,
    /// Whether the smallest singular value is above the tolerance.
    pub controllable: bool,
}

/// Decomposition `T⁻¹ A T = [[A_c, A_12], [0, A_u]]`, `T⁻¹ B = [B_c; 0]`, where (A_c, B_c) is
/// controllable and A_u holds the uncontrollable modes; `T = D Q`, Q orthogonal and D a
/// diagonal of powers of two (the balancing of the pair).
#[derive(Debug, Clone, PartialEq)]
pub struct KalmanDecomposition {
    transform: Mat<f64>,
    transform_inverse: Mat<f64>,
    a_tilde: Mat<f64>,
    b_tilde: Mat<f64>,
    n_controllable: usize,
    controllable_modes: Vec<Complex64>,
    uncontrollable_modes: Vec<Complex64>,
    tolerance: f64,
}

impl KalmanDecomposition {
    /// The transformation T (columns: controllable subspace first), `T = D Q` with Q
    /// orthogonal and D the diagonal of powers of two that balanced the pair (the identity
    /// for a pair that needs no balancing).
    pub fn transform(&self) -> MatRef<'_, f64> {
        self.transform.as_ref()
    }
    /// `T⁻¹ = Qᵀ D⁻¹`, formed exactly from the orthogonal factor and the powers of two.
    pub fn transform_inverse(&self) -> MatRef<'_, f64> {
        self.transform_inverse.as_ref()
    }
    /// `T⁻¹ A T`.
    pub fn a_tilde(&self) -> MatRef<'_, f64> {
        self.a_tilde.as_ref()
    }
    /// `T⁻¹ B`.
    pub fn b_tilde(&self) -> MatRef<'_, f64> {
        self.b_tilde.as_ref()
    }
    /// The controllable block A_c.
    pub fn a_controllable(&self) -> MatRef<'_, f64> {
        let r = self.n_controllable;
        self.a_tilde.as_ref().submatrix(0, 0, r, r)
    }
    /// The coupling block A_12 (controllable rows, uncontrollable columns).
    pub fn a_coupling(&self) -> MatRef<'_, f64> {
        let r = self.n_controllable;
        let n = self.a_tilde.nrows();
        self.a_tilde.as_ref().submatrix(0, r, r, n - r)
    }
    /// The uncontrollable block A_u.
    pub fn a_uncontrollable(&self) -> MatRef<'_, f64> {
        let r = self.n_controllable;
        let n = self.a_tilde.nrows();
        self.a_tilde.as_ref().submatrix(r, r, n - r, n - r)
    }
    /// The controllable input block B_c.
    pub fn b_controllable(&self) -> MatRef<'_, f64> {
        let r = self.n_controllable;
        self.b_tilde.as_ref().subrows(0, r)
    }
    /// Dimension of the controllable subspace.
    pub fn n_controllable(&self) -> usize {
        self.n_controllable
    }
    /// Eigenvalues of A_c (movable by feedback).
    pub fn controllable_modes(&self) -> &[Complex64] {
        &self.controllable_modes
    }
    /// Eigenvalues of A_u (fixed under any state feedback).
    pub fn uncontrollable_modes(&self) -> &[Complex64] {
        &self.uncontrollable_modes
    }
    /// The absolute tolerance of the final rank decisions, on the balanced pair (raised above
    /// the default when the PBH step moved the cut).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }
}

/// Everything the crate knows about the controllability of a pair.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllabilityReport {
    /// Number of states n.
    pub n_states: usize,
    /// Dimension of the controllable subspace (from the orthogonal staircase).
    pub rank: usize,
    /// Numerical rank of the controllability matrix of the balanced pair from its SVD (for
    /// reference).
    pub matrix_rank: usize,
    /// Singular values of the controllability matrix of the balanced pair, largest first.
    pub matrix_singular_values: Vec<f64>,
    /// Eigenvalues of the uncontrollable part (empty when controllable).
    pub uncontrollable_modes: Vec<Complex64>,
    /// The PBH test for each eigenvalue of A, on the balanced pair.
    pub pbh: Vec<PbhTest>,
}

impl ControllabilityReport {
    /// Whether the pair is completely controllable.
    pub fn is_controllable(&self) -> bool {
        self.rank == self.n_states
    }
    /// Whether every uncontrollable mode lies in the open left half-plane, by a margin of
    /// `1e-9 · max(1, |λ|)` (a mode on the imaginary axis computes with a real part of
    /// rounding size and either sign).
    pub fn is_stabilisable(&self) -> bool {
        self.uncontrollable_modes
            .iter()
            .all(|l| l.re < -1e-9 * l.norm().max(1.0))
    }
}

fn check_pair(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<usize, DesignError> {
    let n = check_square("A", a)?;
    if n == 0 {
        return Err(DesignError::Empty { what: "A" });
    }
    check_shape("B", b, n, b.ncols())?;
    check_finite("A", a)?;
    check_finite("B", b)?;
    Ok(n)
}

fn absolute_tolerance(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    options: &RankOptions,
) -> Result<f64, DesignError> {
    let n = a.nrows() as f64;
    let rel = match options.relative_tolerance {
        Some(t) if t.is_finite() && t >= 0.0 => t,
        Some(t) => {
            return Err(DesignError::InvalidOption {
                name: "relative_tolerance",
                requirement: "finite and non-negative",
                value: t,
            });
        }
        None => 10.0 * n * n * f64::EPSILON,
    };
    let scale = frobenius(a).hypot(frobenius(b));
    if !scale.is_finite() {
        // Entries near f64::MAX: the rank decisions would use an infinite tolerance and
        // report no controllable subspace at all.
        return Err(DesignError::Overflow {
            what: "‖[A B]‖_F"
        });
    }
    Ok(rel * scale.max(f64::MIN_POSITIVE))
}

/// Smallest kept staircase value, relative to ‖[A B]‖_F of the balanced pair, below which the
/// default rule confirms the cut with the PBH test: √ε. Over 9000 seeded pairs with hidden
/// uncontrollable modes the amplified rounding stayed below 5e-11 relative, while random
/// controllable pairs keep values of order 1e-3 (`docs/numerical-limits.md`, section 6).
const SUSPECT_RELATIVE: f64 = 1.490_116_119_384_765_6e-8;

/// One staircase pass on a (balanced) pair with the absolute rank tolerance `tol`.
struct Staircase {
    q: Mat<f64>,
    a_tilde: Mat<f64>,
    b_tilde: Mat<f64>,
    n_controllable: usize,
    /// The smallest singular value kept as non-zero over all stages (∞ when none was kept).
    smallest_kept: f64,
}

fn staircase(a: MatRef<'_, f64>, b: MatRef<'_, f64>, tol: f64) -> Result<Staircase, DesignError> {
    let n = a.nrows();
    let mut at = a.to_owned();
    let mut bt = b.to_owned();
    let mut t = Mat::<f64>::identity(n, n);
    let mut offset = 0usize;
    let mut smallest_kept = f64::INFINITY;
    // The block whose row space is reduced next: B first, then the sub-diagonal block of Ã.
    let mut block = b.to_owned();
    while offset < n && block.ncols() > 0 {
        let rem = n - offset;
        let svd = block.svd().map_err(|_| DesignError::NoConvergence {
            what: "singular value decomposition",
        })?;
        let s = svd.S().column_vector();
        let r = (0..s.nrows().min(rem)).filter(|&i| s[i] > tol).count();
        if r == 0 {
            break;
        }
        smallest_kept = smallest_kept.min(s[r - 1]);
        let u = svd.U().to_owned(); // rem × rem orthogonal
        // Rows offset.. of Ã and B̃ get Uᵀ, columns offset.. of Ã and T get U.
        let rows = u.transpose() * at.as_ref().subrows(offset, rem);
        at.as_mut().subrows_mut(offset, rem).copy_from(&rows);
        let cols = at.as_ref().subcols(offset, rem) * &u;
        at.as_mut().subcols_mut(offset, rem).copy_from(&cols);
        let brows = u.transpose() * bt.as_ref().subrows(offset, rem);
        bt.as_mut().subrows_mut(offset, rem).copy_from(&brows);
        let tcols = t.as_ref().subcols(offset, rem) * &u;
        t.as_mut().subcols_mut(offset, rem).copy_from(&tcols);
        let next_offset = offset + r;
        block = at
            .as_ref()
            .submatrix(next_offset, offset, n - next_offset, r)
            .to_owned();
        offset = next_offset;
    }
    let n_c = offset;
    // Zero the blocks that are zero in exact arithmetic (their entries are below tol).
    for j in 0..n_c {
        for i in n_c..n {
            at[(i, j)] = 0.0;
        }
    }
    for j in 0..bt.ncols() {
        for i in n_c..n {
            bt[(i, j)] = 0.0;
        }
    }
    Ok(Staircase {
        q: t,
        a_tilde: at,
        b_tilde: bt,
        n_controllable: n_c,
        smallest_kept,
    })
}

/// The pair balanced by powers of two, `(D⁻¹ A D, D⁻¹ B)`, and D's diagonal.
fn balanced_pair(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> (Mat<f64>, Mat<f64>, Vec<f64>) {
    let scales = balancing_scales(a, b);
    let ab = similarity(a, &scales);
    let bb = Mat::from_fn(b.nrows(), b.ncols(), |i, j| {
        b[(i, j)] / scales.get(i).copied().unwrap_or(1.0)
    });
    (ab, bb, scales)
}

/// The staircase of the balanced pair with the rank decisions of [`kalman_decomposition`]
/// (the PBH second look included), and the balancing scales and the cut used.
fn decided_staircase(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    options: &RankOptions,
) -> Result<(Staircase, Vec<f64>, f64), DesignError> {
    let n = check_pair(a, b)?;
    let (ab, bb, scales) = balanced_pair(a, b);
    let tol = absolute_tolerance(ab.as_ref(), bb.as_ref(), options)?;
    let scale = frobenius(ab.as_ref()).hypot(frobenius(bb.as_ref()));
    let mut cut = tol;
    let mut stair = staircase(ab.as_ref(), bb.as_ref(), cut)?;
    if options.relative_tolerance.is_none() {
        // Each pass removes at least one stage value, so at most n passes.
        for _ in 0..n {
            if stair.n_controllable == 0 || stair.smallest_kept > SUSPECT_RELATIVE * scale {
                break;
            }
            let r = stair.n_controllable;
            let modes = eigenvalues(stair.a_tilde.as_ref().submatrix(0, 0, r, r))?;
            let mut weak = false;
            for &lambda in &modes {
                if pbh_smallest(ab.as_ref(), bb.as_ref(), lambda)? <= tol {
                    weak = true;
                    break;
                }
            }
            if !weak {
                break;
            }
            cut = stair.smallest_kept;
            stair = staircase(ab.as_ref(), bb.as_ref(), cut)?;
        }
    }
    Ok((stair, scales, cut))
}

/// The uncontrollable modes of (A, B) as [`kalman_decomposition`] decides them, without the
/// controllable modes' eigenvalues (the stabilisability test of the Riccati solver).
pub(crate) fn uncontrollable_modes(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    options: &RankOptions,
) -> Result<Vec<Complex64>, DesignError> {
    let (stair, _, _) = decided_staircase(a, b, options)?;
    let n = stair.a_tilde.nrows();
    let n_c = stair.n_controllable;
    if n_c == n {
        return Ok(Vec::new());
    }
    eigenvalues(stair.a_tilde.as_ref().submatrix(n_c, n_c, n - n_c, n - n_c))
}

/// The staircase decomposition of (A, B) into controllable and uncontrollable parts, taken on
/// the pair balanced by powers of two.
///
/// The rank decisions are scale-aware: the pair is first balanced (`D⁻¹ A D`, `D⁻¹ B`, D a
/// diagonal of powers of two, so no rounding), which undoes states in disparate units. With
/// the default tolerance (no `relative_tolerance` given), a cut whose smallest kept staircase
/// value is below √ε relative is then confirmed by the PBH test of the modes it calls
/// controllable: a mode whose `σ_min [λI − A, B]` is at the rank tolerance is a hidden
/// uncontrollable mode whose staircase value the Krylov basis amplified, and the cut is moved
/// past that value. An explicit `relative_tolerance` is used as given, without the PBH step.
///
/// # Errors
/// Dimension and finiteness errors on A and B; [`DesignError::InvalidOption`] for a bad
/// tolerance; [`DesignError::Overflow`] when ‖[A B]‖ is not representable.
pub fn kalman_decomposition(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    options: &RankOptions,
) -> Result<KalmanDecomposition, DesignError> {
    kalman_decomposition_with(a, b, options, true)
}

/// [`kalman_decomposition`], with the eigenvalues of A_c computed only when
/// `controllable_modes` is set; otherwise [`KalmanDecomposition::controllable_modes`] is
/// empty (for callers that never read it, such as pole placement, which moves them).
pub(crate) fn kalman_decomposition_with(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    options: &RankOptions,
    controllable_modes: bool,
) -> Result<KalmanDecomposition, DesignError> {
    let n = check_pair(a, b)?;
    let (stair, scales, cut) = decided_staircase(a, b, options)?;
    let n_c = stair.n_controllable;
    let at = stair.a_tilde;
    let controllable_modes = if controllable_modes {
        eigenvalues(at.as_ref().submatrix(0, 0, n_c, n_c))?
    } else {
        Vec::new()
    };
    let uncontrollable_modes = eigenvalues(at.as_ref().submatrix(n_c, n_c, n - n_c, n - n_c))?;
    // T = D Q and T⁻¹ = Qᵀ D⁻¹, both exact scalings of the orthogonal Q.
    let q = stair.q;
    let transform = Mat::from_fn(n, n, |i, j| {
        q[(i, j)] * scales.get(i).copied().unwrap_or(1.0)
    });
    let transform_inverse = Mat::from_fn(n, n, |i, j| {
        q[(j, i)] / scales.get(j).copied().unwrap_or(1.0)
    });
    Ok(KalmanDecomposition {
        transform,
        transform_inverse,
        a_tilde: at,
        b_tilde: stair.b_tilde,
        n_controllable: n_c,
        controllable_modes,
        uncontrollable_modes,
        tolerance: cut,
    })
}

/// The controllability matrix `[B AB … Aⁿ⁻¹B]` (n × nm).
///
/// # Errors
/// Dimension and finiteness errors on A and B.
pub fn controllability_matrix(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
) -> Result<Mat<f64>, DesignError> {
    let n = check_pair(a, b)?;
    let m = b.ncols();
    let mut out = Mat::<f64>::zeros(n, n * m);
    let mut block = b.to_owned();
    for k in 0..n {
        out.as_mut().subcols_mut(k * m, m).copy_from(&block);
        block = a * &block;
    }
    Ok(out)
}

/// Smallest singular value of `[λI − A, B]`.
fn pbh_smallest(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    lambda: Complex64,
) -> Result<f64, DesignError> {
    let n = a.nrows();
    let m = b.ncols();
    let pencil = Mat::<Complex64>::from_fn(n, n + m, |i, j| {
        if j < n {
            let diag = if i == j {
                lambda
            } else {
                Complex64::new(0.0, 0.0)
            };
            diag - a[(i, j)]
        } else {
            Complex64::new(b[(i, j - n)], 0.0)
        }
    });
    let s = pencil
        .singular_values()
        .map_err(|_| DesignError::NoConvergence {
            what: "singular value decomposition",
        })?;
    Ok(s.iter().copied().fold(f64::INFINITY, f64::min))
}

/// The PBH test `rank [λI − A, B]` for each eigenvalue λ of A, with the absolute tolerance `tol`.
fn pbh_tests(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    tol: f64,
) -> Result<Vec<PbhTest>, DesignError> {
    let modes = eigenvalues(a)?;
    let mut out = Vec::with_capacity(modes.len());
    for &lambda in &modes {
        let smallest = pbh_smallest(a, b, lambda)?;
        out.push(PbhTest {
            eigenvalue: lambda,
            smallest_singular_value: smallest,
            controllable: smallest > tol,
        });
    }
    Ok(out)
}

/// Controllability of (A, B): staircase rank, controllability-matrix rank, uncontrollable
/// modes and the PBH test per eigenvalue.
///
/// # Errors
/// Dimension and finiteness errors on A and B; [`DesignError::InvalidOption`] for a bad tolerance.
///
/// ```
/// use vs_design::{controllability::{controllability, RankOptions}, dense::from_rows};
/// // A double integrator driven through its second state is controllable.
/// let a = from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]])?;
/// let b = from_rows("B", &[&[0.0], &[1.0]])?;
/// let report = controllability(a.as_ref(), b.as_ref(), &RankOptions::default())?;
/// assert!(report.is_controllable());
/// # Ok::<(), vs_design::DesignError>(())
/// ```
pub fn controllability(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    options: &RankOptions,
) -> Result<ControllabilityReport, DesignError> {
    let kalman = kalman_decomposition(a, b, options)?;
    let n = a.nrows();
    // On the balanced pair, as the staircase: the figures do not depend on the states' units
    // (and the raw matrix of a pair with entries of 1e200 would not even be representable).
    let (ab, bb, _) = balanced_pair(a, b);
    let ctrb = controllability_matrix(ab.as_ref(), bb.as_ref())?;
    let sigma = singular_values(ctrb.as_ref())?;
    let matrix_rank = rank_with(&sigma, rank_tolerance(ctrb.nrows(), ctrb.ncols(), &sigma));
    let pbh = pbh_tests(ab.as_ref(), bb.as_ref(), kalman.tolerance)?;
    Ok(ControllabilityReport {
        n_states: n,
        rank: kalman.n_controllable,
        matrix_rank,
        matrix_singular_values: sigma,
        uncontrollable_modes: kalman.uncontrollable_modes.clone(),
        pbh,
    })
}

/// Observability of (A, C): the controllability report of the dual pair (Aᵀ, Cᵀ). Its
/// `uncontrollable_modes` are the unobservable modes of (A, C).
///
/// # Errors
/// As [`controllability`], with C in the role of B.
pub fn observability(
    a: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    options: &RankOptions,
) -> Result<ControllabilityReport, DesignError> {
    let n = check_square("A", a)?;
    check_shape("C", c, c.nrows(), n)?;
    // In C's own name and indices, not as an entry of the dual problem's Bᵀ.
    check_finite("C", c)?;
    controllability(a.transpose(), c.transpose(), options)
}

/// The observable/unobservable decomposition of (A, C), as the Kalman decomposition of the
/// dual pair: with T from the result, `Tᵀ Aᵀ T` is block upper triangular.
///
/// # Errors
/// As [`kalman_decomposition`].
pub fn observability_decomposition(
    a: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    options: &RankOptions,
) -> Result<KalmanDecomposition, DesignError> {
    let n = check_square("A", a)?;
    check_shape("C", c, c.nrows(), n)?;
    check_finite("C", c)?;
    kalman_decomposition(a.transpose(), c.transpose(), options)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dense::from_rows;

    fn mat(rows: &[&[f64]]) -> Mat<f64> {
        from_rows("test", rows).unwrap()
    }

    #[test]
    fn diagonal_system_with_one_undriven_mode() {
        // Modes −1 (driven), −2 (not driven), −3 (driven).
        let a = mat(&[&[-1.0, 0.0, 0.0], &[0.0, -2.0, 0.0], &[0.0, 0.0, -3.0]]);
        let b = mat(&[&[1.0], &[0.0], &[1.0]]);
        let r = controllability(a.as_ref(), b.as_ref(), &RankOptions::default()).unwrap();
        assert_eq!(r.rank, 2);
        assert_eq!(r.matrix_rank, 2);
        assert_eq!(r.uncontrollable_modes.len(), 1);
        assert!((r.uncontrollable_modes[0] - Complex64::new(-2.0, 0.0)).norm() < 1e-12);
        let flagged: Vec<_> = r.pbh.iter().filter(|t| !t.controllable).collect();
        assert_eq!(flagged.len(), 1);
        assert!((flagged[0].eigenvalue.re + 2.0).abs() < 1e-12);
        assert!(r.is_stabilisable());
    }

    #[test]
    fn decomposition_is_orthogonal_similarity() {
        let a = mat(&[
            &[1.0, 2.0, 0.0, 0.5],
            &[0.0, -1.0, 0.0, 1.0],
            &[3.0, 0.0, -2.0, 0.0],
            &[0.0, 0.0, 0.0, -4.0],
        ]);
        // The last state is not reached from the input (row 4 of A has only the diagonal).
        let b = mat(&[&[1.0], &[0.0], &[0.0], &[0.0]]);
        let k = kalman_decomposition(a.as_ref(), b.as_ref(), &RankOptions::default()).unwrap();
        let t = k.transform();
        let ident = t.transpose() * t;
        let err = (&ident - Mat::<f64>::identity(4, 4)).norm_l2();
        assert!(err < 1e-13);
        let back = t * k.a_tilde() * t.transpose();
        assert!((&back - &a).norm_l2() < 1e-12);
        // Controllable: x1 → x3 (A[2,0] = 3); x2 and x4 are not reached.
        assert_eq!(k.n_controllable(), 2);
        let mut un = k.uncontrollable_modes().to_vec();
        crate::dense::sort_eigenvalues(&mut un);
        assert!((un[0].re + 4.0).abs() < 1e-12 && (un[1].re + 1.0).abs() < 1e-12);
    }

    #[test]
    fn observability_is_the_dual() {
        let a = mat(&[&[0.0, 1.0], &[-2.0, -3.0]]);
        let c = mat(&[&[1.0, 0.0]]);
        let r = observability(a.as_ref(), c.as_ref(), &RankOptions::default()).unwrap();
        assert!(r.is_controllable());
        let c_bad = mat(&[&[1.0, 1.0]]);
        // The eigenvector of −1 is [1, −1], which C = [1 1] annihilates: mode −1 is unobservable.
        let r2 = observability(a.as_ref(), c_bad.as_ref(), &RankOptions::default()).unwrap();
        assert_eq!(r2.rank, 1);
        assert!((r2.uncontrollable_modes[0].re + 1.0).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_tolerance() {
        let a = mat(&[&[0.0]]);
        let b = mat(&[&[1.0]]);
        let opts = RankOptions {
            relative_tolerance: Some(-1.0),
            ..Default::default()
        };
        assert!(matches!(
            controllability(a.as_ref(), b.as_ref(), &opts),
            Err(DesignError::InvalidOption {
                name: "relative_tolerance",
                ..
            })
        ));
    }
}
