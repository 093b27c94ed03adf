//! Switching-surface design by eigenstructure assignment of the sliding motion: the
//! eigenvalues of the motion on `C x = 0` and, for the direct method, chosen entries of its
//! eigenvectors (Andry, Shapiro and Chung, "Eigenstructure assignment for linear systems",
//! IEEE Trans. AES 19(5), 1983; Edwards and Spurgeon, *Sliding Mode Control: Theory and
//! Applications*, 1998, §4.2.3). The derivation is in `docs/derivations/surfaces.md`,
//! section 1.
//!
//! In the regular form `y = M x` (see [`crate::regular_form`]) the sliding motion is
//! `ẏ1 = A11 y1 + A12 y2` with `y2 = −K y1`. A pair (λ, y) with `y = [v; w]`, `w = −K v`, is an
//! eigenpair of it exactly when `[λI − A11, −A12] y = 0`: the eigenvector for λ, in the
//! original coordinates `x = M⁻¹ y`, lies in the allowable subspace
//! `𝒮_λ = M⁻¹ ker [λI − A11, −A12]` (dimension m when λ is not an uncontrollable mode of
//! (A11, A12)). Each desired vector, given by some of its entries, is replaced by the vector
//! of `𝒮_λ` that fits the specified entries best in least squares (of least norm when the fit
//! is not unique): up to m entries can be met exactly. With the achieved vectors in real form
//! (`Re x, Im x` for a conjugate pair), `V = [v_i]`, `W = [w_i]`, the gain is `K = −W V⁻¹`
//! and `C = [K I] M`.
//!
//! The robust variant assigns only the eigenvalues, with the eigenvectors chosen by the robust
//! pole placement on (A11, A12) ([`crate::placement::PlacementMethod::Robust`]) to make the
//! eigenvector matrix well conditioned.
//!
//! Both results are checked on the original (A, B): the sliding eigenvalues of C, recomputed
//! by [`crate::sliding::sliding_mode_analysis`], must match the request within
//! [`EigenstructureOptions::tolerance`].

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, c64};
use num_complex::Complex64;

use crate::DesignError;
use crate::controllability::kalman_decomposition;
use crate::dense::{check_finite, relative_spectrum_distance, sort_eigenvalues};
use crate::placement::poles::{CONJUGATE_TOLERANCE, check_multiplicity, check_request};
use crate::placement::{
    PlacementMethod, PlacementOptions, PoleSet, complex_condition, eigenvector_condition,
    place_poles,
};
use crate::regular_form::{RegularForm, RegularFormOptions};
use crate::sliding::{SlidingAnalysis, sliding_mode_analysis};

/// Relative size of the fitted specified entries, `‖D x‖ / ‖D x_d‖`, below which the
/// specified entries are taken as unreachable in the allowable subspace (the least-squares fit
/// is then numerically zero, not an eigenvector).
const MIN_FIT: f64 = 1.5e-8;

/// The desired eigenvector of one eigenvalue of the sliding motion, in the original state
/// coordinates: n entries, each specified (`Some`) or free (`None`).
#[derive(Debug, Clone, PartialEq)]
pub struct DesiredEigenvector {
    entries: Vec<Option<Complex64>>,
}

impl DesiredEigenvector {
    /// A desired vector with complex entries (for a member of a conjugate pair).
    pub fn new(entries: Vec<Option<Complex64>>) -> Self {
        Self { entries }
    }
    /// A desired vector with real entries.
    pub fn real(entries: &[Option<f64>]) -> Self {
        Self {
            entries: entries
                .iter()
                .map(|e| e.map(|re| Complex64::new(re, 0.0)))
                .collect(),
        }
    }
    /// The entries, `None` where free.
    pub fn entries(&self) -> &[Option<Complex64>] {
        &self.entries
    }
}

/// Options of [`design_eigenstructure_surface`] and [`design_robust_eigenstructure_surface`].
#[derive(Debug, Clone, PartialEq)]
pub struct EigenstructureOptions {
    /// The regular-form transformation M; `None` computes an orthogonal one from a QR of B.
    pub transform: Option<Mat<f64>>,
    /// Options of the check of a user-given M.
    pub regular_form: RegularFormOptions,
    /// Relative accuracy required of the achieved sliding eigenvalues (measured as
    /// [`crate::dense::relative_spectrum_distance`]). Default `1e-6`; finite and positive.
    pub tolerance: f64,
    /// Largest accepted 2-norm condition number of the reduced eigenvector matrix V (unit
    /// columns). Default `1e12`; at least 1.
    pub max_condition: f64,
    /// Options of the robust placement on (A11, A12) (the robust variant only; its method,
    /// tolerance and condition limit are replaced by `Robust`, `tolerance`, `max_condition`).
    pub placement: PlacementOptions,
    /// Reserved for options to come: build with `..Default::default()` or a constructor.
    #[doc(hidden)]
    pub non_exhaustive: crate::NonExhaustive,
}

impl Default for EigenstructureOptions {
    /// QR-based M, tolerance `1e-6`, condition limit `1e12`, default placement options.
    fn default() -> Self {
        Self {
            transform: None,
            regular_form: RegularFormOptions::default(),
            tolerance: 1e-6,
            max_condition: 1e12,
            placement: PlacementOptions::default(),
            non_exhaustive: crate::NonExhaustive::default(),
        }
    }
}

impl EigenstructureOptions {
    fn validate(&self) -> Result<(), DesignError> {
        crate::placement::check_tolerance_and_condition(self.tolerance, self.max_condition)
    }
}

/// A switching matrix designed by eigenstructure assignment, with the eigenvectors achieved
/// and the figures that say how well.
#[derive(Debug, Clone)]
pub struct EigenstructureSurface {
    c: Mat<f64>,
    k: Mat<f64>,
    regular_form: RegularForm,
    requested: Vec<Complex64>,
    vector_eigenvalues: Vec<Complex64>,
    eigenvectors: Mat<c64>,
    entry_distances: Vec<f64>,
    reduced_condition: f64,
    sliding: SlidingAnalysis,
    accuracy: f64,
}

impl EigenstructureSurface {
    /// The switching matrix C (m×n), normalised so that `C M⁻¹ = [K  I]`.
    pub fn c(&self) -> MatRef<'_, f64> {
        self.c.as_ref()
    }
    /// K (m×(n − m)) of `y2 = −K y1` on the surface.
    pub fn k(&self) -> MatRef<'_, f64> {
        self.k.as_ref()
    }
    /// The regular form used.
    pub fn regular_form(&self) -> &RegularForm {
        &self.regular_form
    }
    /// The requested eigenvalues, sorted.
    pub fn requested(&self) -> &[Complex64] {
        &self.requested
    }
    /// The sliding eigenvalues of C recomputed on the original (A, B), sorted.
    pub fn achieved(&self) -> &[Complex64] {
        self.sliding.sliding_eigenvalues()
    }
    /// Relative distance between [`Self::achieved`] and [`Self::requested`].
    pub fn accuracy(&self) -> f64 {
        self.accuracy
    }
    /// The eigenvalue each column of [`Self::eigenvectors`] belongs to: the request in the
    /// order given (direct method), or the achieved eigenvalues sorted (robust method).
    pub fn vector_eigenvalues(&self) -> &[Complex64] {
        &self.vector_eigenvalues
    }
    /// The achieved eigenvectors of the sliding motion in the original coordinates (n×(n − m),
    /// complex; conjugate columns for a pair). The direct method returns each as fitted to its
    /// specified entries; the robust method with unit columns.
    pub fn eigenvectors(&self) -> MatRef<'_, c64> {
        self.eigenvectors.as_ref()
    }
    /// For each column of [`Self::eigenvectors`] (direct method), the distance of the achieved
    /// vector from the desired one on the specified entries, relative to the desired entries:
    /// `‖D (x − x_d)‖ / ‖D x_d‖`. Empty for the robust method.
    pub fn entry_distances(&self) -> &[f64] {
        &self.entry_distances
    }
    /// The 2-norm condition number of the reduced eigenvector matrix V of `A11 − A12 K`
    /// (unit columns): the figure the robust method minimises, and the Bauer–Fike factor of
    /// the sliding eigenvalues' sensitivity to perturbations of `A11 − A12 K`.
    pub fn reduced_eigenvector_condition(&self) -> f64 {
        self.reduced_condition
    }
    /// The 2-norm condition number of the sliding motion's eigenvectors on the surface (see
    /// [`SlidingAnalysis::eigenvector_condition`]).
    pub fn eigenvector_condition(&self) -> f64 {
        self.sliding.eigenvector_condition()
    }
    /// The sliding-mode analysis of C on the original (A, B).
    pub fn sliding(&self) -> &SlidingAnalysis {
        &self.sliding
    }
}

/// One real eigenvalue or conjugate pair of the request, by its positions in the user's list.
struct Group {
    lambda: Complex64,
    index: usize,
    partner: Option<usize>,
}

/// Arranges the request into real eigenvalues and pairs, keeping the user's indices.
fn groups(poles: &[Complex64]) -> Result<Vec<Group>, DesignError> {
    let mut used = vec![false; poles.len()];
    let mut out = Vec::new();
    for (i, &p) in poles.iter().enumerate() {
        if p.im == 0.0 {
            out.push(Group {
                lambda: p,
                index: i,
                partner: None,
            });
        } else if p.im > 0.0 {
            let limit = CONJUGATE_TOLERANCE * p.norm().max(1.0);
            let partner = poles
                .iter()
                .enumerate()
                .filter(|&(j, q)| q.im < 0.0 && !used.get(j).copied().unwrap_or(true))
                .map(|(j, q)| (j, (*q - p.conj()).norm()))
                .filter(|&(_, d)| d <= limit)
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .map(|(j, _)| j)
                .ok_or(DesignError::MissingConjugate { pole: p })?;
            if let Some(u) = used.get_mut(partner) {
                *u = true;
            }
            out.push(Group {
                lambda: p,
                index: i,
                partner: Some(partner),
            });
        }
    }
    Ok(out)
}

/// A real matrix as a complex one.
pub(crate) fn to_complex(m: MatRef<'_, f64>) -> Mat<c64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0))
}

fn svd_failed(_: faer::linalg::svd::SvdError) -> DesignError {
    DesignError::NoConvergence {
        what: "singular value decomposition",
    }
}

/// An orthonormal basis (n×d) of the allowable subspace `M⁻¹ ker [λI − A11, −A12]`.
fn allowable_basis(rf: &RegularForm, lambda: Complex64) -> Result<Mat<c64>, DesignError> {
    let (k, m) = (rf.n_reduced(), rf.n_inputs());
    let n = k + m;
    let (a11, a12) = (rf.a11(), rf.a12());
    let pencil = Mat::from_fn(k, n, |i, j| {
        if j < k {
            let d = if i == j { lambda } else { c64::new(0.0, 0.0) };
            d - c64::new(a11[(i, j)], 0.0)
        } else {
            c64::new(-a12[(i, j - k)], 0.0)
        }
    });
    let svd = pencil.svd().map_err(svd_failed)?;
    let s = svd.S().column_vector();
    let sigma_max = (0..s.nrows()).map(|i| s[i].re).fold(0.0_f64, f64::max);
    let tol = 10.0 * (n as f64) * f64::EPSILON * sigma_max.max(f64::MIN_POSITIVE);
    let rank = (0..s.nrows()).filter(|&i| s[i].re > tol).count();
    let null = svd.V().subcols(rank, n - rank);
    let in_x = to_complex(rf.inverse_transform()) * null;
    let thin = in_x.thin_svd().map_err(svd_failed)?;
    Ok(thin.U().to_owned())
}

/// The vector of `basis`'s span that fits the specified entries best (least norm among the
/// best fits), and its relative distance from them.
fn fit(
    basis: MatRef<'_, c64>,
    desired: &[Option<Complex64>],
    index: usize,
) -> Result<(Mat<c64>, f64), DesignError> {
    let rows: Vec<(usize, Complex64)> = desired
        .iter()
        .enumerate()
        .filter_map(|(r, e)| e.map(|v| (r, v)))
        .collect();
    if rows.is_empty() {
        return Err(DesignError::NoSpecifiedEntries { index });
    }
    let d = basis.ncols();
    let q_d = Mat::from_fn(rows.len(), d, |i, j| {
        rows.get(i)
            .map_or(c64::new(0.0, 0.0), |&(r, _)| basis[(r, j)])
    });
    let target = Mat::from_fn(rows.len(), 1, |i, _| {
        rows.get(i).map_or(c64::new(0.0, 0.0), |&(_, v)| v)
    });
    let target_norm = target.norm_l2();
    if target_norm == 0.0 {
        return Err(DesignError::EigenvectorNotAchievable {
            index,
            relative_fit: 0.0,
        });
    }
    let svd = q_d.thin_svd().map_err(svd_failed)?;
    let s = svd.S().column_vector();
    let sigma_max = (0..s.nrows()).map(|i| s[i].re).fold(0.0_f64, f64::max);
    let tol = 10.0 * (rows.len().max(d) as f64) * f64::EPSILON * sigma_max;
    let utd = svd.U().adjoint() * &target;
    let mut z = Mat::<c64>::zeros(d, 1);
    for j in 0..s.nrows() {
        let sj = s[j].re;
        if sj > tol && sj > 0.0 {
            let coefficient = utd[(j, 0)] / c64::new(sj, 0.0);
            for i in 0..d {
                z[(i, 0)] += svd.V()[(i, j)] * coefficient;
            }
        }
    }
    let fitted = &q_d * &z;
    let relative_fit = fitted.norm_l2() / target_norm;
    if relative_fit.is_nan() || relative_fit <= MIN_FIT {
        return Err(DesignError::EigenvectorNotAchievable {
            index,
            relative_fit,
        });
    }
    let distance = (&fitted - &target).norm_l2() / target_norm;
    Ok((basis * &z, distance))
}

/// Checks A, B, the regular form, the options and the request common to both methods.
fn prepare(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    poles: &[Complex64],
    options: &EigenstructureOptions,
) -> Result<RegularForm, DesignError> {
    options.validate()?;
    let rf = match &options.transform {
        Some(m) => RegularForm::with_transform(a, b, m.as_ref(), &options.regular_form)?,
        None => RegularForm::from_qr(a, b)?,
    };
    let k = rf.n_reduced();
    if k == 0 {
        return Err(DesignError::Empty { what: "A11" });
    }
    check_request(poles)?;
    if poles.len() != k {
        return Err(DesignError::PoleCountMismatch {
            requested: poles.len(),
            assignable: k,
            n_states: k,
        });
    }
    check_multiplicity(poles, rf.n_inputs())?;
    Ok(rf)
}

/// C and its checks on the original (A, B).
struct Checked {
    c: Mat<f64>,
    sliding: SlidingAnalysis,
    requested: Vec<Complex64>,
    accuracy: f64,
}

/// `C = [K I] M` and the checks on the original (A, B).
fn finish(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    rf: &RegularForm,
    k_gain: &Mat<f64>,
    poles: &[Complex64],
    tolerance: f64,
) -> Result<Checked, DesignError> {
    let (k, m) = (rf.n_reduced(), rf.n_inputs());
    let ck = Mat::from_fn(m, k + m, |i, j| {
        if j < k {
            k_gain[(i, j)]
        } else if j - k == i {
            1.0
        } else {
            0.0
        }
    });
    let c = &ck * rf.transform();
    let sliding = sliding_mode_analysis(a, b, c.as_ref())?;
    let mut requested = poles.to_vec();
    sort_eigenvalues(&mut requested);
    let accuracy = relative_spectrum_distance(sliding.sliding_eigenvalues(), &requested);
    if accuracy.is_nan() || accuracy > tolerance {
        return Err(DesignError::PlacementInaccurate {
            accuracy,
            tolerance,
            achieved: sliding.sliding_eigenvalues().to_vec(),
            backward_error: f64::NAN,
        });
    }
    Ok(Checked {
        c,
        sliding,
        requested,
        accuracy,
    })
}

/// Designs C so that the sliding motion of (A, B) on `C x = 0` has the n − m `eigenvalues`
/// and eigenvectors as close to `desired` (one per eigenvalue, in the same order, n entries
/// each in the original coordinates) as the allowable subspaces permit.
///
/// A desired vector may specify any number of entries. Up to m specified entries (and more,
/// when they happen to be consistent) are met exactly; beyond that the achieved vector is the
/// least-squares fit, and [`EigenstructureSurface::entry_distances`] says how far it is. The
/// two members of a conjugate pair take conjugate desired vectors. An eigenvalue may be
/// requested up to m times, with different desired vectors.
///
/// # Errors
/// - those of the regular form, and `Empty { what: "A11" }` when n = m;
/// - the options: `InvalidOption` (`tolerance`, `max_condition`);
/// - the request: `NonFinitePole`, `MissingConjugate`, `PoleCountMismatch` (not n − m
///   eigenvalues), `PoleMultiplicity` (an eigenvalue more than m times),
///   `UncontrollableModeMoved` (an uncontrollable mode of (A11, A12) not requested);
/// - the desired vectors: `DimensionMismatch { what: "desired eigenvectors" }` (not one per
///   eigenvalue, or not n entries), `NonFinite { what: "desired eigenvectors" }`,
///   [`DesignError::NoSpecifiedEntries`], [`DesignError::ComplexEntryForRealEigenvalue`],
///   [`DesignError::NonConjugateEigenvectors`], [`DesignError::EigenvectorNotAchievable`]
///   (the specified entries are zero in, or orthogonal to, every allowable vector);
/// - the outcome: `IllConditioned { what: "sliding eigenvector matrix" }` (dependent
///   achieved vectors, e.g. a repeated eigenvalue with the same desired vector), and
///   `PlacementInaccurate` when the recomputed sliding eigenvalues miss the request.
///
/// ```
/// use vs_design::eigenstructure::{DesiredEigenvector, design_eigenstructure_surface};
/// use vs_design::dense::from_rows;
/// // Two carts on a spring, both pushed: the sliding motion (n − m = 2) at −1 and −3, with
/// // the first mode moving the first cart only.
/// let a = from_rows("A", &[
///     &[0.0, 0.0, 1.0, 0.0], &[0.0, 0.0, 0.0, 1.0],
///     &[-1.0, 1.0, 0.0, 0.0], &[1.0, -1.0, 0.0, 0.0],
/// ])?;
/// let b = from_rows("B", &[&[0.0, 0.0], &[0.0, 0.0], &[1.0, 0.0], &[0.0, 1.0]])?;
/// let desired = [
///     DesiredEigenvector::real(&[Some(1.0), Some(0.0), None, None]),
///     DesiredEigenvector::real(&[None, Some(1.0), None, None]),
/// ];
/// let s = design_eigenstructure_surface(a.as_ref(), b.as_ref(), &[-1.0, -3.0], &desired,
///     &Default::default())?;
/// assert!(s.accuracy() < 1e-10 && s.entry_distances().iter().all(|&d| d < 1e-12));
/// # Ok::<(), vs_design::DesignError>(())
/// ```
pub fn design_eigenstructure_surface(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    eigenvalues: &(impl PoleSet + ?Sized),
    desired: &[DesiredEigenvector],
    options: &EigenstructureOptions,
) -> Result<EigenstructureSurface, DesignError> {
    let poles = &*eigenvalues.to_poles();
    let rf = prepare(a, b, poles, options)?;
    let (k, m) = (rf.n_reduced(), rf.n_inputs());
    let n = k + m;
    check_desired(desired, poles, n)?;
    check_uncontrollable_modes(&rf, poles, options)?;

    let mut eigenvectors = Mat::<c64>::zeros(n, k);
    let mut entry_distances = vec![f64::NAN; k];
    // Real form of the vectors, in regular-form coordinates, and the column of each group.
    let mut x_real = Mat::<f64>::zeros(n, k);
    let mut column = 0;
    for group in groups(poles)? {
        let entries = desired
            .get(group.index)
            .map(DesiredEigenvector::entries)
            .unwrap_or(&[]);
        let basis = allowable_basis(&rf, group.lambda)?;
        let (x, distance) = fit(basis.as_ref(), entries, group.index)?;
        if let Some(d) = entry_distances.get_mut(group.index) {
            *d = distance;
        }
        match group.partner {
            None => {
                for i in 0..n {
                    eigenvectors[(i, group.index)] = c64::new(x[(i, 0)].re, 0.0);
                    x_real[(i, column)] = x[(i, 0)].re;
                }
                column += 1;
            }
            Some(partner) => {
                if let Some(d) = entry_distances.get_mut(partner) {
                    *d = distance;
                }
                for i in 0..n {
                    eigenvectors[(i, group.index)] = x[(i, 0)];
                    eigenvectors[(i, partner)] = x[(i, 0)].conj();
                    x_real[(i, column)] = x[(i, 0)].re;
                    x_real[(i, column + 1)] = x[(i, 0)].im;
                }
                column += 2;
            }
        }
    }
    // [V; W] = M X: the reduced eigenvectors and their y2 parts.
    let y_real = rf.transform() * &x_real;
    let v_real = y_real.as_ref().subrows(0, k);
    let w_real = y_real.as_ref().subrows(k, m);
    let y_complex = to_complex(rf.transform()) * &eigenvectors;
    let reduced_condition = unit_column_condition(y_complex.as_ref().subrows(0, k))?;
    if reduced_condition.is_nan() || reduced_condition > options.max_condition {
        return Err(DesignError::IllConditioned {
            what: "sliding eigenvector matrix",
            condition: reduced_condition,
            limit: options.max_condition,
        });
    }
    // K = −W V⁻¹, from Vᵀ Kᵀ = −Wᵀ.
    let k_t = v_real
        .transpose()
        .partial_piv_lu()
        .solve(-w_real.transpose().to_owned());
    let k_gain = k_t.transpose().to_owned();
    check_finite("K", k_gain.as_ref())?;
    let checked = finish(a, b, &rf, &k_gain, poles, options.tolerance)?;
    Ok(EigenstructureSurface {
        c: checked.c,
        k: k_gain,
        regular_form: rf,
        requested: checked.requested,
        vector_eigenvalues: poles.to_vec(),
        eigenvectors,
        entry_distances,
        reduced_condition,
        sliding: checked.sliding,
        accuracy: checked.accuracy,
    })
}

/// Designs C so that the sliding motion of (A, B) has the n − m `eigenvalues`, with the
/// eigenvectors chosen by the robust placement on (A11, A12) to make the reduced eigenvector
/// matrix well conditioned ([`EigenstructureSurface::reduced_eigenvector_condition`]).
///
/// # Errors
/// Those of the regular form and of the request as for [`design_eigenstructure_surface`];
/// those of [`crate::placement::place_poles`] on (A11, A12) (`IllConditioned`,
/// `PlacementInaccurate`, `Unstabilisable`, `UncontrollableModeMoved`, …); and
/// `PlacementInaccurate` when the recomputed sliding eigenvalues miss the request.
pub fn design_robust_eigenstructure_surface(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    eigenvalues: &(impl PoleSet + ?Sized),
    options: &EigenstructureOptions,
) -> Result<EigenstructureSurface, DesignError> {
    let poles = &*eigenvalues.to_poles();
    let rf = prepare(a, b, poles, options)?;
    let (k, m) = (rf.n_reduced(), rf.n_inputs());
    let placement_options = PlacementOptions {
        method: PlacementMethod::Robust,
        tolerance: options.tolerance,
        max_condition: options.max_condition,
        ..options.placement
    };
    let placement = place_poles(rf.a11(), rf.a12(), poles, &placement_options)?;
    let k_gain = placement.gain().to_owned();
    let closed = rf.a11() - rf.a12() * &k_gain;
    let evd = closed.eigen().map_err(|_| DesignError::NoConvergence {
        what: "eigenvalue decomposition",
    })?;
    let values = evd.S().column_vector();
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&i, &j| {
        let (p, q) = (values[i], values[j]);
        p.re.total_cmp(&q.re).then(p.im.total_cmp(&q.im))
    });
    let vector_eigenvalues: Vec<Complex64> = order
        .iter()
        .map(|&i| Complex64::new(values[i].re, values[i].im))
        .collect();
    let u = evd.U();
    // y = [v; −K v], x = M⁻¹ y with unit columns.
    let mut y = Mat::<c64>::zeros(k + m, k);
    let k_c = to_complex(k_gain.as_ref());
    for (col, &i) in order.iter().enumerate() {
        let v = u.col(i);
        let w = -(&k_c * v);
        for r in 0..k {
            y[(r, col)] = v[r];
        }
        for r in 0..m {
            y[(k + r, col)] = w[r];
        }
    }
    let mut eigenvectors = to_complex(rf.inverse_transform()) * &y;
    for j in 0..k {
        let norm = eigenvectors.col(j).norm_l2();
        if norm > 0.0 {
            for i in 0..k + m {
                eigenvectors[(i, j)] /= c64::new(norm, 0.0);
            }
        }
    }
    let reduced_condition = eigenvector_condition(closed.as_ref())?;
    let checked = finish(a, b, &rf, &k_gain, poles, options.tolerance)?;
    Ok(EigenstructureSurface {
        c: checked.c,
        k: k_gain,
        regular_form: rf,
        requested: checked.requested,
        vector_eigenvalues,
        eigenvectors,
        entry_distances: Vec::new(),
        reduced_condition,
        sliding: checked.sliding,
        accuracy: checked.accuracy,
    })
}

/// 2-norm condition number of a complex matrix after scaling its columns to unit length.
pub(crate) fn unit_column_condition(m: MatRef<'_, c64>) -> Result<f64, DesignError> {
    let mut v = m.to_owned();
    for j in 0..v.ncols() {
        let norm = v.col(j).norm_l2();
        if norm > 0.0 {
            for i in 0..v.nrows() {
                v[(i, j)] /= c64::new(norm, 0.0);
            }
        }
    }
    complex_condition(v.as_ref())
}

/// One desired vector per eigenvalue, n finite entries each, real entries for a real
/// eigenvalue and conjugate vectors for a pair.
fn check_desired(
    desired: &[DesiredEigenvector],
    poles: &[Complex64],
    n: usize,
) -> Result<(), DesignError> {
    const WHAT: &str = "desired eigenvectors";
    if desired.len() != poles.len() {
        return Err(DesignError::DimensionMismatch {
            what: WHAT,
            expected_rows: n,
            expected_cols: poles.len(),
            rows: n,
            cols: desired.len(),
        });
    }
    for (col, d) in desired.iter().enumerate() {
        if d.entries.len() != n {
            return Err(DesignError::DimensionMismatch {
                what: WHAT,
                expected_rows: n,
                expected_cols: poles.len(),
                rows: d.entries.len(),
                cols: poles.len(),
            });
        }
        for (row, e) in d.entries.iter().enumerate() {
            if let Some(v) = e {
                if !(v.re.is_finite() && v.im.is_finite()) {
                    return Err(DesignError::NonFinite {
                        what: WHAT,
                        row,
                        col,
                        value: if v.re.is_finite() { v.im } else { v.re },
                    });
                }
            }
        }
    }
    for group in groups(poles)? {
        let Some(first) = desired.get(group.index) else {
            continue;
        };
        match group.partner {
            None => {
                if let Some(row) = first
                    .entries
                    .iter()
                    .position(|e| e.is_some_and(|v| v.im != 0.0))
                {
                    return Err(DesignError::ComplexEntryForRealEigenvalue {
                        index: group.index,
                        row,
                    });
                }
            }
            Some(partner) => {
                let Some(second) = desired.get(partner) else {
                    continue;
                };
                let mismatch =
                    first
                        .entries
                        .iter()
                        .zip(&second.entries)
                        .position(|pair| match pair {
                            (None, None) => false,
                            (Some(p), Some(q)) => {
                                (*q - p.conj()).norm() > CONJUGATE_TOLERANCE * p.norm().max(1.0)
                            }
                            _ => true,
                        });
                if let Some(row) = mismatch {
                    return Err(DesignError::NonConjugateEigenvectors {
                        index: partner,
                        partner: group.index,
                        row,
                    });
                }
            }
        }
    }
    Ok(())
}

/// Every uncontrollable mode of (A11, A12) must be among the requested eigenvalues.
fn check_uncontrollable_modes(
    rf: &RegularForm,
    poles: &[Complex64],
    options: &EigenstructureOptions,
) -> Result<(), DesignError> {
    let kalman = kalman_decomposition(rf.a11(), rf.a12(), &options.placement.rank)?;
    for &mode in kalman.uncontrollable_modes() {
        let nearest = poles
            .iter()
            .copied()
            .min_by(|p, q| (p - mode).norm().total_cmp(&(q - mode).norm()));
        if let Some(nearest_request) = nearest {
            if (nearest_request - mode).norm() > options.tolerance * mode.norm().max(1.0) {
                return Err(DesignError::UncontrollableModeMoved {
                    mode,
                    nearest_request,
                });
            }
        }
    }
    Ok(())
}
