//! Switching-surface design by the regular-form pole-assignment method of Utkin and Young
//! (paper A, section 4-2, steps 1–3, eqs 8–18).
//!
//! 1. Bring (A, B) to regular form with M (QR-based, or the user's M): `MB = [0; B2]`.
//! 2. On the surface `S = C11 Y1 + C12 Y2 = 0` the reduced state moves as
//!    `Ẏ1 = (A11 − A12 K) Y1` with `K = C12⁻¹ C11` (eqs 13–17): a state-feedback problem on
//!    the pair (A11, A12), solved by [`crate::placement::place_poles`]. A partially
//!    controllable pair (paper A's reduced model) keeps its uncontrollable modes, reported.
//! 3. `C = [C11 C12] M` (eq 18), with `C12 = I` by default or a nonsingular C12 of the user.
//!
//! The result is checked independently: the sliding eigenvalues of the final C, computed by
//! [`crate::sliding::sliding_mode_analysis`] on the original (A, B), must match the placed
//! poles.

use crate::PoleSet;
use faer::{Mat, MatRef};

use crate::DesignError;
use crate::dense::{check_finite, check_shape, inverse, relative_spectrum_distance};
use crate::placement::{Placement, PlacementOptions, place_poles};
use crate::regular_form::{RegularForm, RegularFormOptions};
use crate::sliding::{SlidingAnalysis, sliding_mode_analysis};

/// Reciprocal condition below which a user-given C12 is treated as singular.
const MIN_RCOND_C12: f64 = 1e-12;

/// Options of the switching-surface design.
#[derive(Debug, Clone, PartialEq)]
pub struct SwitchingSurfaceOptions {
    /// The regular-form transformation M; `None` computes an orthogonal one from a QR of B.
    pub transform: Option<Mat<f64>>,
    /// The block C12 (m×m, nonsingular); `None` uses the identity, as paper A does.
    pub c12: Option<Mat<f64>>,
    /// Options of the pole placement on (A11, A12).
    pub placement: PlacementOptions,
    /// Options of the check of a user-given M.
    pub regular_form: RegularFormOptions,
    /// Reserved for options to come: build with `..Default::default()` or a constructor.
    #[doc(hidden)]
    pub non_exhaustive: crate::NonExhaustive,
}

impl Default for SwitchingSurfaceOptions {
    /// QR-based M, `C12 = I`, default placement and regular-form options.
    fn default() -> Self {
        Self {
            transform: None,
            c12: None,
            placement: PlacementOptions::default(),
            regular_form: RegularFormOptions::default(),
            non_exhaustive: crate::NonExhaustive::default(),
        }
    }
}

/// A designed switching matrix C with everything that produced it.
#[derive(Debug, Clone)]
pub struct SwitchingSurface {
    c: Mat<f64>,
    c11: Mat<f64>,
    c12: Mat<f64>,
    regular_form: RegularForm,
    placement: Option<Placement>,
    sliding: SlidingAnalysis,
    check_distance: f64,
}

impl SwitchingSurface {
    /// The switching matrix C (m×n), `S = C x`.
    pub fn c(&self) -> MatRef<'_, f64> {
        self.c.as_ref()
    }
    /// C11 (m×(n − m)) of eq (14).
    pub fn c11(&self) -> MatRef<'_, f64> {
        self.c11.as_ref()
    }
    /// C12 (m×m) of eq (14).
    pub fn c12(&self) -> MatRef<'_, f64> {
        self.c12.as_ref()
    }
    /// The regular form used.
    pub fn regular_form(&self) -> &RegularForm {
        &self.regular_form
    }
    /// The placement on (A11, A12); `None` when n = m (no sliding subsystem).
    pub fn placement(&self) -> Option<&Placement> {
        self.placement.as_ref()
    }
    /// The sliding-mode analysis of the final C on the original (A, B).
    pub fn sliding(&self) -> &SlidingAnalysis {
        &self.sliding
    }
    /// Relative distance between the sliding eigenvalues of C and the placed spectrum
    /// (requested ∪ uncontrollable modes): the independent check of the design.
    pub fn check_distance(&self) -> f64 {
        self.check_distance
    }
}

/// Designs C so that the sliding motion of (A, B) on `C x = 0` has the requested poles.
///
/// `poles` has n − m entries, or as many as the controllable dimension of (A11, A12) when
/// that pair is only partially controllable (see [`crate::placement::place_poles`]).
///
/// # Errors
/// Errors of the regular form, of the placement, [`DesignError::Singular`] for a singular
/// C12, and [`DesignError::PlacementInaccurate`] when the sliding eigenvalues of the final C
/// miss the placed spectrum by more than the placement tolerance.
pub fn design_switching_surface(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    poles: &(impl PoleSet + ?Sized),
    options: &SwitchingSurfaceOptions,
) -> Result<SwitchingSurface, DesignError> {
    let poles = &*poles.to_poles();
    let regular_form = match &options.transform {
        Some(m) => RegularForm::with_transform(a, b, m.as_ref(), &options.regular_form)?,
        None => RegularForm::from_qr(a, b)?,
    };
    let m = regular_form.n_inputs();
    let k = regular_form.n_reduced();
    let c12 = match &options.c12 {
        Some(c12) => {
            check_shape("C12", c12.as_ref(), m, m)?;
            check_finite("C12", c12.as_ref())?;
            inverse("C12", c12.as_ref(), MIN_RCOND_C12)?;
            c12.clone()
        }
        None => Mat::identity(m, m),
    };
    let (c11, placement) = if k == 0 {
        if !poles.is_empty() {
            return Err(DesignError::PoleCountMismatch {
                requested: poles.len(),
                assignable: 0,
                n_states: 0,
            });
        }
        (Mat::zeros(m, 0), None)
    } else {
        let placement = place_poles(
            regular_form.a11(),
            regular_form.a12(),
            poles,
            &options.placement,
        )?;
        (&c12 * placement.gain(), Some(placement))
    };
    let mut c_bar = Mat::<f64>::zeros(m, k + m);
    c_bar.as_mut().subcols_mut(0, k).copy_from(&c11);
    c_bar.as_mut().subcols_mut(k, m).copy_from(&c12);
    let c = &c_bar * regular_form.transform();
    let sliding = sliding_mode_analysis(a, b, c.as_ref())?;
    let check_distance = match &placement {
        Some(p) => {
            let mut target = p.requested().to_vec();
            target.extend_from_slice(p.uncontrollable_modes());
            let d = relative_spectrum_distance(sliding.sliding_eigenvalues(), &target);
            if d > options.placement.tolerance {
                return Err(DesignError::PlacementInaccurate {
                    accuracy: d,
                    tolerance: options.placement.tolerance,
                    achieved: sliding.sliding_eigenvalues().to_vec(),
                    backward_error: p.backward_error(),
                });
            }
            d
        }
        None => 0.0,
    };
    Ok(SwitchingSurface {
        c,
        c11,
        c12,
        regular_form,
        placement,
        sliding,
        check_distance,
    })
}
