//! Pole placement by state feedback: find a real gain K (m×n) with
//! `eig(A − B K) = {λ₁ … λ_n}`, and, through the dual pair (Aᵀ, Cᵀ), an observer gain L with
//! `eig(A − L C) = {λ₁ … λ_n}`.
//!
//! This is the design step that paper A uses for its switching surface (the poles −4 and −6
//! assigned on a pair with one uncontrollable mode) and that paper B uses for the gain L of its
//! reduced-order observer, eq. (4). The methods are:
//!
//! - single input: Ackermann's formula, or the same formula evaluated on the controller
//!   Hessenberg form reached by orthogonal transformations (`siso`);
//! - several inputs: the robust eigenstructure assignment of Kautsky, Nichols and Van Dooren
//!   (1985), method 0, which chooses the closed-loop eigenvectors as orthogonal as the
//!   admissible subspaces allow (`robust`);
//! - a pair that is not completely controllable is split by the staircase decomposition,
//!   placed on its controllable part and mapped back (`partial`).
//!
//! Every result is checked on the closed loop: its eigenvalues are recomputed from `A − B K`
//! (formed in doubled precision, balanced, each eigenvalue refined by Newton's method with
//! doubled-precision residuals, see `check`), and a miss beyond [`PlacementOptions::tolerance`]
//! is an error, never a result.
//!
//! ```
//! use vs_design::{Complex64, dense::from_rows};
//! use vs_design::placement::{place_poles, PlacementOptions};
//! // Double integrator, poles −2 ± 1i: K = [5, 4].
//! let a = from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]])?;
//! let b = from_rows("B", &[&[0.0], &[1.0]])?;
//! let poles = [Complex64::new(-2.0, 1.0), Complex64::new(-2.0, -1.0)];
//! let p = place_poles(a.as_ref(), b.as_ref(), &poles, &PlacementOptions::default())?;
//! assert!((p.gain()[(0, 0)] - 5.0).abs() < 1e-12 && (p.gain()[(0, 1)] - 4.0).abs() < 1e-12);
//! assert!(p.accuracy() < 1e-12);
//! # Ok::<(), vs_design::DesignError>(())
//! ```

mod check;
mod observer;
mod partial;
pub(crate) mod poles;
mod robust;
mod siso;

use faer::{Mat, MatRef};
use num_complex::Complex64;

use crate::DesignError;
use crate::controllability::{RankOptions, kalman_decomposition_with};
use crate::dense::{check_finite, check_shape, check_square};

pub use observer::{ObserverPlacement, place_observer};
pub use poles::{CONJUGATE_TOLERANCE, MULTIPLICITY_TOLERANCE, PoleSet};

/// Which algorithm computes the gain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlacementMethod {
    /// [`PlacementMethod::Robust`] for every rank(B). With one input the admissible subspaces
    /// are lines, so this is the eigenvector formula `x_i ∈ ker U₁ᵀ(A − λ_i I)`, `K` from X; on
    /// random systems it met the tolerance slightly more often than the Hessenberg form of
    /// Ackermann's formula, and it works when a requested pole is an eigenvalue of A. With
    /// rank(B) = 1, a robust gain refused by the closed-loop check (`IllConditioned`,
    /// `PlacementInaccurate`) is followed by [`PlacementMethod::ControllerHessenberg`];
    /// [`Placement::method`] says which gave the result.
    Auto,
    /// Ackermann's formula `K = e_nᵀ 𝒞⁻¹ p(A)` with the controllability matrix 𝒞 (single input
    /// only). Refused with [`DesignError::IllConditioned`] when `cond(𝒞)` exceeds
    /// [`PlacementOptions::max_condition`]; kept for comparison, it is the least accurate method.
    Ackermann,
    /// Ackermann's formula on the controller Hessenberg form `(QᵀAQ, QᵀB) = (H, β e₁)` reached by
    /// Householder reflections, where 𝒞 is triangular and is inverted by one division (single
    /// input only).
    ControllerHessenberg,
    /// Kautsky–Nichols–Van Dooren method 0: eigenvectors chosen in their admissible subspaces to
    /// make the eigenvector matrix well conditioned. Works for any rank(B), including 1.
    Robust,
}

/// Options of [`place_poles`] and [`place_observer`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacementOptions {
    /// The algorithm. Default [`PlacementMethod::Auto`].
    pub method: PlacementMethod,
    /// Relative accuracy required of the achieved poles, measured by
    /// [`crate::dense::relative_spectrum_distance`] (largest distance divided by
    /// `max(1, max |λ|)`, like MATLAB `place`'s `prec`). It also decides whether an
    /// uncontrollable mode coincides with a requested pole. Default `1e-6`; must be finite and
    /// positive.
    pub tolerance: f64,
    /// Largest accepted 2-norm condition number of the closed-loop eigenvector matrix (unit
    /// columns) of the controllable part, and, for [`PlacementMethod::Ackermann`], of the
    /// controllability matrix. Default `1e12`; must be at least 1 (infinity disables the check).
    pub max_condition: f64,
    /// Most sweeps of the robust method over all eigenvectors. Default 50; must be at least 1.
    pub max_sweeps: usize,
    /// Accept an uncontrollable mode with `Re λ ≥ −tolerance · max(1, |λ|)` (the closed loop is
    /// then unstable or marginally stable).
    /// Default `false`: such a mode is [`DesignError::Unstabilisable`].
    pub allow_unstabilisable: bool,
    /// Refuse any pair that is not completely controllable with
    /// [`DesignError::Uncontrollable`], as MATLAB `place` does. Default `false`: uncontrollable
    /// modes are kept and reported.
    pub require_controllable: bool,
    /// Rank decisions of the staircase decomposition (controllable subspace, rank of B).
    pub rank: RankOptions,
    /// Reserved for options to come: build with `..Default::default()` or a constructor.
    #[doc(hidden)]
    pub non_exhaustive: crate::NonExhaustive,
}

impl Default for PlacementOptions {
    /// `Auto`, tolerance `1e-6`, condition limit `1e12`, 50 sweeps, unstabilisable pairs refused,
    /// uncontrollable (but stabilisable) pairs accepted, default rank tolerance.
    fn default() -> Self {
        Self {
            method: PlacementMethod::Auto,
            tolerance: 1e-6,
            max_condition: 1e12,
            max_sweeps: 50,
            allow_unstabilisable: false,
            require_controllable: false,
            rank: RankOptions::default(),
            non_exhaustive: crate::NonExhaustive::default(),
        }
    }
}

/// The accuracy tolerance (finite, positive) and the condition limit (at least 1) shared by
/// the placement and eigenstructure options.
pub(crate) fn check_tolerance_and_condition(
    tolerance: f64,
    max_condition: f64,
) -> Result<(), DesignError> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(DesignError::InvalidOption {
            name: "tolerance",
            requirement: "finite and positive",
            value: tolerance,
        });
    }
    if max_condition.is_nan() || max_condition < 1.0 {
        return Err(DesignError::InvalidOption {
            name: "max_condition",
            requirement: "at least 1",
            value: max_condition,
        });
    }
    Ok(())
}

impl PlacementOptions {
    fn validate(&self) -> Result<(), DesignError> {
        check_tolerance_and_condition(self.tolerance, self.max_condition)?;
        if self.max_sweeps == 0 {
            return Err(DesignError::InvalidOption {
                name: "max_sweeps",
                requirement: "at least 1",
                value: 0.0,
            });
        }
        Ok(())
    }
}

/// A state-feedback gain K with `eig(A − B K)` = requested ∪ uncontrollable modes, and the
/// figures that say how well it was achieved.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    gain: Mat<f64>,
    requested: Vec<Complex64>,
    uncontrollable_modes: Vec<Complex64>,
    achieved: Vec<Complex64>,
    accuracy: f64,
    backward_error: f64,
    eigenvector_condition: f64,
    controllability_condition: Option<f64>,
    method: PlacementMethod,
    sweeps: usize,
    converged: bool,
    a: Mat<f64>,
    b: Mat<f64>,
    tolerance: f64,
}

impl Placement {
    /// The state matrix A of the pair the gain was placed on.
    pub fn a(&self) -> MatRef<'_, f64> {
        self.a.as_ref()
    }
    /// The input matrix B of the pair the gain was placed on.
    pub fn b(&self) -> MatRef<'_, f64> {
        self.b.as_ref()
    }
    /// The tolerance ([`PlacementOptions::tolerance`]) the closed loop was checked against.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }
    /// The gain K (m×n) of `u = −K x`.
    pub fn gain(&self) -> MatRef<'_, f64> {
        self.gain.as_ref()
    }
    /// The poles that were assigned (the request minus the poles consumed by uncontrollable
    /// modes), sorted.
    pub fn requested(&self) -> &[Complex64] {
        &self.requested
    }
    /// The uncontrollable modes, left where they are, sorted.
    pub fn uncontrollable_modes(&self) -> &[Complex64] {
        &self.uncontrollable_modes
    }
    /// The eigenvalues of `A − B K`, recomputed from the closed loop, sorted: the eigenvalues
    /// of the balanced closed loop (formed in doubled precision), each refined by Newton's
    /// method with doubled-precision residuals, so that they are those of `A − B K` for the
    /// returned K to about ε relative, even where the eigenvector condition is large.
    pub fn achieved(&self) -> &[Complex64] {
        &self.achieved
    }
    /// Relative pole error: the largest distance between [`Placement::achieved`] and
    /// requested ∪ uncontrollable modes under a one-to-one matching, divided by
    /// `max(1, max |requested|)` (the normalisation of
    /// [`crate::dense::relative_spectrum_distance`] and of MATLAB `place`'s `prec`). At most
    /// [`PlacementOptions::tolerance`].
    pub fn accuracy(&self) -> f64 {
        self.accuracy
    }
    /// Relative backward error of the closed loop: over the requested poles λ (with the
    /// uncontrollable modes), the largest `σ_min(M − λ I) / (‖A_bal‖_F + ‖(B K)_bal‖_F)`, M the
    /// closed loop balanced by a diagonal similarity D of powers of two and `X_bal = D⁻¹ X D`.
    /// It is the relative size of the smallest perturbation of the closed loop that makes every
    /// requested pole exact; together with [`Placement::eigenvector_condition`] it bounds, to
    /// first order, the pole error a double-precision gain can guarantee.
    pub fn backward_error(&self) -> f64 {
        self.backward_error
    }
    /// 2-norm condition number of the eigenvector matrix (unit columns) of the controllable part
    /// of the closed loop: the sensitivity of the placed poles to perturbations.
    pub fn eigenvector_condition(&self) -> f64 {
        self.eigenvector_condition
    }
    /// 2-norm condition number of the controllability matrix of the controllable part when
    /// rank(B) = 1 (`None` otherwise). Reported for comparison; the refusal rule uses
    /// [`Placement::eigenvector_condition`] (and, for Ackermann's formula, this figure).
    pub fn controllability_condition(&self) -> Option<f64> {
        self.controllability_condition
    }
    /// The method actually used (never `Auto`).
    pub fn method(&self) -> PlacementMethod {
        self.method
    }
    /// Sweeps of the robust method (0 for the single-input methods).
    pub fn sweeps(&self) -> usize {
        self.sweeps
    }
    /// Whether the robust method's sweeps stopped by their own rule (`ln |det X|` levelled
    /// off) rather than at [`PlacementOptions::max_sweeps`]. Always `true` for the
    /// single-input methods, which do not iterate. A gain from an unconverged iteration is
    /// still checked like any other; its eigenvectors may just be less well conditioned than
    /// more sweeps would make them.
    pub fn converged(&self) -> bool {
        self.converged
    }
}

/// What a method returns for the controllable part.
struct PartialGain {
    gain: Mat<f64>,
    controllability_condition: Option<f64>,
    sweeps: usize,
    converged: bool,
}

/// Places the poles of `A − B K`.
///
/// `poles` holds either n values (every uncontrollable mode must then be among them, and is
/// consumed) or `n_controllable` values (all assigned; the uncontrollable modes stay and are
/// reported). Complex poles must come in conjugate pairs (partner within
/// [`CONJUGATE_TOLERANCE`]); the member with positive imaginary part and its exact conjugate
/// are assigned, so K is real. No pole may be requested more than rank(B) times (poles within
/// [`MULTIPLICITY_TOLERANCE`] count as equal). An input matrix with dependent columns is
/// handled by placing with `U_r Σ_r` from its SVD `B = U_r Σ_r V_rᵀ` and returning
/// `K = V_r K̂`, the gain of least norm in the input directions.
///
/// # Errors
/// - shape and finiteness of A and B: [`DesignError::NotSquare`],
///   [`DesignError::DimensionMismatch`], [`DesignError::NonFinite`], [`DesignError::Empty`];
/// - the request: [`DesignError::NonFinitePole`], [`DesignError::MissingConjugate`],
///   [`DesignError::PoleCountMismatch`], [`DesignError::PoleMultiplicity`];
/// - the pair: [`DesignError::Uncontrollable`] (only with `require_controllable`),
///   [`DesignError::Unstabilisable`], [`DesignError::UncontrollableModeMoved`];
/// - the options: [`DesignError::InvalidOption`] (also for a single-input method with
///   rank(B) ≥ 2);
/// - the outcome: [`DesignError::IllConditioned`], [`DesignError::PlacementInaccurate`].
pub fn place_poles(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    poles: &(impl PoleSet + ?Sized),
    options: &PlacementOptions,
) -> Result<Placement, DesignError> {
    place_requested(a, b, &poles.to_poles(), options)
}

/// [`place_poles`] on a request already in complex form. With [`PlacementMethod::Auto`], a
/// robust gain that the check refuses is followed by the Hessenberg form when rank(B) = 1
/// (where that method applies), and the first refusal is returned when that fails too.
fn place_requested(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    poles: &[Complex64],
    options: &PlacementOptions,
) -> Result<Placement, DesignError> {
    let first = place_with(a, b, poles, options);
    match first {
        Err(DesignError::PlacementInaccurate { .. } | DesignError::IllConditioned { .. })
            if options.method == PlacementMethod::Auto =>
        {
            let alternative = PlacementOptions {
                method: PlacementMethod::ControllerHessenberg,
                ..*options
            };
            place_with(a, b, poles, &alternative).or(first)
        }
        other => other,
    }
}

/// [`place_requested`] with one method.
fn place_with(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    poles: &[Complex64],
    options: &PlacementOptions,
) -> Result<Placement, DesignError> {
    options.validate()?;
    let n = check_square("A", a)?;
    if n == 0 {
        return Err(DesignError::Empty { what: "A" });
    }
    check_shape("B", b, n, b.ncols())?;
    if b.ncols() == 0 {
        return Err(DesignError::Empty { what: "B" });
    }
    check_finite("A", a)?;
    check_finite("B", b)?;
    poles::check_request(poles)?;

    // The controllable modes are moved, so their eigenvalues are not computed.
    let kalman = kalman_decomposition_with(a, b, &options.rank, false)?;
    let n_c = kalman.n_controllable();
    let mut modes = kalman.uncontrollable_modes().to_vec();
    crate::dense::sort_eigenvalues(&mut modes);
    if options.require_controllable && n_c < n {
        return Err(DesignError::Uncontrollable {
            rank: n_c,
            n_states: n,
            uncontrollable_modes: modes,
        });
    }
    let assigned = partial::assigned_poles(poles, &modes, n, n_c, options)?;
    let a_c = kalman.a_controllable();
    let b_c = kalman.b_controllable();

    let (b_reduced, input_map) = partial::independent_inputs(b_c, kalman.tolerance())?;
    let rank_b = b_reduced.ncols();
    poles::check_multiplicity(&assigned, rank_b)?;
    let method = match (options.method, rank_b) {
        (PlacementMethod::Auto, _) => PlacementMethod::Robust,
        (PlacementMethod::Ackermann | PlacementMethod::ControllerHessenberg, r) if r > 1 => {
            return Err(DesignError::InvalidOption {
                name: "method",
                requirement: "a single-input method (Ackermann, ControllerHessenberg) needs rank(B) = 1",
                value: r as f64,
            });
        }
        (m, _) => m,
    };

    let slots = poles::pair_up(&assigned)?;
    let part = if n_c == 0 {
        PartialGain {
            gain: Mat::zeros(rank_b, 0),
            controllability_condition: None,
            sweeps: 0,
            converged: true,
        }
    } else {
        match method {
            PlacementMethod::Ackermann => {
                siso::ackermann(a_c, b_reduced.as_ref(), &slots, options.max_condition)?
            }
            PlacementMethod::ControllerHessenberg => {
                siso::controller_hessenberg(a_c, b_reduced.as_ref(), &slots)?
            }
            _ => robust::knv0(
                a_c,
                b_reduced.as_ref(),
                &slots,
                options.max_sweeps,
                options.max_condition,
            )?,
        }
    };
    let controllability_condition = match part.controllability_condition {
        Some(c) => Some(c),
        None if rank_b == 1 && n_c > 0 => {
            Some(siso::controllability_condition(a_c, b_reduced.as_ref())?)
        }
        None => None,
    };
    // K_c = V_r K̂ in the original inputs, then K = [K_c 0] T⁻¹.
    let k_c = &input_map * &part.gain;
    let t = kalman.transform();
    let gain = k_c * kalman.transform_inverse().subrows(0, n_c);

    let eigenvector_condition = if n_c == 0 {
        1.0
    } else {
        let closed_c = a_c - b_c * (&gain * t.subcols(0, n_c));
        eigenvector_condition(closed_c.as_ref())?
    };
    if eigenvector_condition.is_nan() || eigenvector_condition > options.max_condition {
        return Err(DesignError::IllConditioned {
            what: "closed-loop eigenvector matrix",
            condition: eigenvector_condition,
            limit: options.max_condition,
        });
    }
    let mut target = assigned.clone();
    target.extend_from_slice(&modes);
    let check = check::check_closed_loop(a, b, gain.as_ref(), &target, options.tolerance)?;
    let mut requested = assigned;
    crate::dense::sort_eigenvalues(&mut requested);
    Ok(Placement {
        gain,
        requested,
        uncontrollable_modes: modes,
        achieved: check.achieved,
        accuracy: check.accuracy,
        backward_error: check.backward_error,
        eigenvector_condition,
        controllability_condition,
        method,
        sweeps: part.sweeps,
        converged: part.converged,
        a: a.to_owned(),
        b: b.to_owned(),
        tolerance: options.tolerance,
    })
}

/// The fields of a stored placement, before [`Placement::reload`] checks them.
#[cfg(feature = "serde")]
pub(crate) struct StoredPlacement {
    pub(crate) a: Mat<f64>,
    pub(crate) b: Mat<f64>,
    pub(crate) tolerance: f64,
    pub(crate) gain: Mat<f64>,
    pub(crate) requested: Vec<Complex64>,
    pub(crate) uncontrollable_modes: Vec<Complex64>,
    pub(crate) achieved: Vec<Complex64>,
    pub(crate) accuracy: f64,
    pub(crate) eigenvector_condition: f64,
    pub(crate) controllability_condition: Option<f64>,
    pub(crate) method: PlacementMethod,
    pub(crate) sweeps: usize,
    pub(crate) converged: bool,
}

#[cfg(feature = "serde")]
impl Placement {
    /// A placement loaded from its stored fields: the pair and the gain are checked as
    /// [`place_poles`] checks them, and the closed-loop check is run again on `A − B K`, so
    /// that the achieved poles, the accuracy and the backward error of the result are
    /// recomputed, never read. The stored achieved poles and accuracy must agree with the
    /// recomputation; the figures that say how the gain was found (method, sweeps,
    /// convergence, condition numbers) are kept as stored once checked to be in range.
    ///
    /// # Errors
    /// The shape and finiteness errors of [`place_poles`] for A and B, and the same for
    /// `"gain"` (m×n); the request errors for the stored poles; [`DesignError::InvalidOption`]
    /// for the tolerance; [`DesignError::PoleCountMismatch`] when the requested poles and the
    /// uncontrollable modes are not n together; [`DesignError::InvalidRecord`] naming the
    /// field for a gain whose closed loop misses the stored poles by more than the
    /// tolerance (`"gain"`), stored achieved poles or accuracy that the recomputation
    /// contradicts (`"achieved"`, `"accuracy"`), `Auto` as the method used (`"method"`), and
    /// a condition number below 1 or NaN.
    pub(crate) fn reload(stored: StoredPlacement) -> Result<Self, DesignError> {
        let StoredPlacement {
            a,
            b,
            tolerance,
            gain,
            mut requested,
            mut uncontrollable_modes,
            achieved,
            accuracy,
            eigenvector_condition,
            controllability_condition,
            method,
            sweeps,
            converged,
        } = stored;
        check_tolerance_and_condition(tolerance, 1.0)?;
        let n = check_square("A", a.as_ref())?;
        if n == 0 {
            return Err(DesignError::Empty { what: "A" });
        }
        let m = b.ncols();
        check_shape("B", b.as_ref(), n, m)?;
        if m == 0 {
            return Err(DesignError::Empty { what: "B" });
        }
        check_shape("gain", gain.as_ref(), m, n)?;
        check_finite("A", a.as_ref())?;
        check_finite("B", b.as_ref())?;
        check_finite("gain", gain.as_ref())?;
        poles::check_request(&requested)?;
        poles::check_request(&uncontrollable_modes)?;
        if requested.len() + uncontrollable_modes.len() != n {
            return Err(DesignError::PoleCountMismatch {
                requested: requested.len() + uncontrollable_modes.len(),
                assignable: n,
                n_states: n,
            });
        }
        if method == PlacementMethod::Auto {
            return Err(DesignError::InvalidRecord {
                field: "method",
                requirement: "name the method used, not auto",
                found: f64::NAN,
            });
        }
        if eigenvector_condition.is_nan() || eigenvector_condition < 1.0 {
            return Err(DesignError::InvalidRecord {
                field: "eigenvector_condition",
                requirement: "be at least 1",
                found: eigenvector_condition,
            });
        }
        if let Some(c) = controllability_condition
            && (c.is_nan() || c < 1.0)
        {
            return Err(DesignError::InvalidRecord {
                field: "controllability_condition",
                requirement: "be at least 1",
                found: c,
            });
        }
        crate::dense::sort_eigenvalues(&mut requested);
        crate::dense::sort_eigenvalues(&mut uncontrollable_modes);
        let mut target = requested.clone();
        target.extend_from_slice(&uncontrollable_modes);
        let check = match check::check_closed_loop(
            a.as_ref(),
            b.as_ref(),
            gain.as_ref(),
            &target,
            tolerance,
        ) {
            Err(DesignError::PlacementInaccurate { accuracy, .. }) => {
                return Err(DesignError::InvalidRecord {
                    field: "gain",
                    requirement: "place the stored poles within the stored tolerance \
                                      (the relative pole error of A − B K is shown)",
                    found: accuracy,
                });
            }
            other => other?,
        };
        let mut stored_achieved = achieved;
        crate::dense::sort_eigenvalues(&mut stored_achieved);
        let disagreement =
            crate::dense::relative_spectrum_distance(&stored_achieved, &check.achieved);
        if disagreement.is_nan() || disagreement > tolerance {
            return Err(DesignError::InvalidRecord {
                field: "achieved",
                requirement: "be the eigenvalues of A − B K within the stored tolerance \
                              (their relative distance is shown)",
                found: disagreement,
            });
        }
        if !(accuracy >= 0.0 && (accuracy - check.accuracy).abs() <= tolerance) {
            return Err(DesignError::InvalidRecord {
                field: "accuracy",
                requirement: "be non-negative and within the stored tolerance of the \
                              recomputed pole error",
                found: accuracy,
            });
        }
        Ok(Placement {
            gain,
            requested,
            uncontrollable_modes,
            achieved: check.achieved,
            accuracy: check.accuracy,
            backward_error: check.backward_error,
            eigenvector_condition,
            controllability_condition,
            method,
            sweeps,
            converged,
            a,
            b,
            tolerance,
        })
    }
}

/// 2-norm condition number of the eigenvector matrix of `m`, columns scaled to unit length
/// (infinite for a defective or numerically defective matrix).
///
/// A repeated eigenvalue (eigenvalues within [`MULTIPLICITY_TOLERANCE`] of each other,
/// grouped transitively) has no preferred eigenvectors: any basis of its eigenspace is one,
/// and the eigenvalue solver returns an arbitrary one, whose condition can be far above that
/// of the best. The group's vectors are then replaced by an orthonormal basis of their span
/// (modified Gram–Schmidt, twice), as the robust placement's own eigenvector matrix has it,
/// provided that span is an eigenspace: `‖M Q − λ̄ Q‖_F ≤ MULTIPLICITY_TOLERANCE ‖M‖_F`
/// (λ̄ the group's mean). A defective or nearly defective group fails that test (its computed
/// vectors are nearly parallel and do not span an invariant subspace on which M is λ̄ I) and
/// keeps its computed vectors and so its large condition.
pub(crate) fn eigenvector_condition(m: MatRef<'_, f64>) -> Result<f64, DesignError> {
    let evd = m.eigen().map_err(|_| DesignError::NoConvergence {
        what: "eigenvalue decomposition",
    })?;
    let values: Vec<Complex64> = evd.S().column_vector().iter().copied().collect();
    let mut v = evd.U().to_owned();
    for j in 0..v.ncols() {
        let norm = v.col(j).norm_l2();
        if norm > 0.0 {
            for i in 0..v.nrows() {
                v[(i, j)] /= norm;
            }
        }
    }
    let m_norm = m.norm_l2();
    for group in repeated_groups(&values) {
        let Some(lambda) = group_mean(&values, &group) else {
            continue;
        };
        let Some(q) = orthonormal_columns(v.as_ref(), &group) else {
            continue;
        };
        // ‖M Q − λ̄ Q‖_F for the candidate basis.
        let mq = crate::eigenstructure::to_complex(m) * &q;
        let residual = (&mq - &q * faer::Scale(lambda)).norm_l2();
        if residual <= MULTIPLICITY_TOLERANCE * m_norm {
            for (col, &j) in group.iter().enumerate() {
                for i in 0..v.nrows() {
                    v[(i, j)] = q[(i, col)];
                }
            }
        }
    }
    complex_condition(v.as_ref())
}

/// The groups (of two or more indices) of eigenvalues that count as one repeated eigenvalue:
/// within [`MULTIPLICITY_TOLERANCE`] of each other, transitively.
fn repeated_groups(values: &[Complex64]) -> Vec<Vec<usize>> {
    let label = poles::clusters(values);
    let n = values.len();
    (0..n)
        .map(|root| {
            (0..n)
                .filter(|&i| label.get(i) == Some(&root))
                .collect::<Vec<_>>()
        })
        .filter(|members| members.len() >= 2)
        .collect()
}

/// The mean of the group's eigenvalues.
fn group_mean(values: &[Complex64], group: &[usize]) -> Option<Complex64> {
    let sum: Complex64 = group.iter().filter_map(|&i| values.get(i)).sum();
    (!group.is_empty()).then(|| sum / group.len() as f64)
}

/// An orthonormal basis of the span of the columns `group` of `v` (modified Gram–Schmidt,
/// each column orthogonalised twice); `None` when they are numerically dependent.
fn orthonormal_columns(v: MatRef<'_, Complex64>, group: &[usize]) -> Option<Mat<Complex64>> {
    let n = v.nrows();
    let mut q = Mat::<Complex64>::zeros(n, group.len());
    for (col, &j) in group.iter().enumerate() {
        if j >= v.ncols() {
            return None;
        }
        let mut x: Vec<Complex64> = (0..n).map(|i| v[(i, j)]).collect();
        let start = x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        for _ in 0..2 {
            for prev in 0..col {
                let dot: Complex64 = x
                    .iter()
                    .enumerate()
                    .map(|(i, xi)| q[(i, prev)].conj() * xi)
                    .sum();
                for (i, xi) in x.iter_mut().enumerate() {
                    *xi -= dot * q[(i, prev)];
                }
            }
        }
        let norm = x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if norm.is_nan() || norm <= 1e-6 * start {
            return None;
        }
        for (i, xi) in x.iter().enumerate() {
            q[(i, col)] = xi / norm;
        }
    }
    Some(q)
}

/// 2-norm condition number σ_max / σ_min of a complex square matrix.
pub(crate) fn complex_condition(m: MatRef<'_, Complex64>) -> Result<f64, DesignError> {
    let s = m
        .singular_values()
        .map_err(|_| DesignError::NoConvergence {
            what: "singular value decomposition",
        })?;
    let max = s.iter().copied().fold(0.0_f64, f64::max);
    let min = s.iter().copied().fold(f64::INFINITY, f64::min);
    if min.is_nan() || min <= 0.0 {
        return Ok(f64::INFINITY);
    }
    Ok(max / min)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `M = V diag(−1, −1, −2) V⁻¹` with V = [q₁ q₂ v₃], q₁ and q₂ orthonormal: any
    /// orthonormal basis of the double eigenvalue's eigenspace gives the singular values of V
    /// (a unitary change of basis inside the block), so the figure must be `cond(V)` from an
    /// SVD of V itself, whatever basis the eigenvalue solver returns; a Jordan block keeps its
    /// (numerically infinite or huge) condition.
    #[test]
    fn a_repeated_eigenvalue_is_judged_by_an_orthonormal_basis_of_its_eigenspace() {
        let s = 1.0 / 2f64.sqrt();
        let v = Mat::<f64>::from_fn(3, 3, |i, j| {
            [[s, s, 0.6], [s, -s, 0.0], [0.0, 0.0, 0.8]][i][j]
        });
        let d = Mat::<f64>::from_fn(
            3,
            3,
            |i, j| {
                if i == j { [-1.0, -1.0, -2.0][i] } else { 0.0 }
            },
        );
        use faer::linalg::solvers::DenseSolveCore;
        let m = &v * &d * v.partial_piv_lu().inverse();
        let singular = v.singular_values().unwrap();
        let expected = singular[0] / singular[2];
        let got = eigenvector_condition(m.as_ref()).unwrap();
        assert!(
            (got - expected).abs() <= 1e-10 * expected,
            "{got} vs cond(V) = {expected}"
        );

        let jordan = Mat::<f64>::from_fn(3, 3, |i, j| {
            [[-1.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -2.0]][i][j]
        });
        let defective = eigenvector_condition(jordan.as_ref()).unwrap();
        assert!(defective > 1e6, "Jordan block: {defective}");
    }
}
