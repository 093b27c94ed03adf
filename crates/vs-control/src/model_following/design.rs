//! Design of paper A's model-following sliding-mode controller: the uncertain plant (nominal
//! matrices and element-wise bounds, eq. A.2 of the derivation), and the precomputation of
//! every matrix the law needs, with the checks that make the law well defined (C B̂
//! nonsingular, β < 1) and the figures a designer wants to see (Erzberger residuals, sliding
//! eigenvalues on the model and on the nominal plant).

use faer::{Mat, MatRef};
use vs_design::dense::{check_finite, to_static};
use vs_design::model_following::{ModelFollowing, erzberger};
use vs_design::sliding::{SlidingAnalysis, sliding_mode_analysis};
use vs_design::switching_surface::{
    SwitchingSurface, SwitchingSurfaceOptions, design_switching_surface,
};
use vs_design::{DesignError, StateSpace};

use super::law::{ModelFollowingController, SwitchingFunction};
use crate::ControlError;

/// Reciprocal condition below which C B̂_p is treated as singular.
const MIN_RCOND_CB: f64 = 1e-12;

/// The plant `ẋ_p = A_p x_p + B_p u + D F` with `A_p = Â_p + ΔA`, `|ΔA_ij| ≤ ā_ij`,
/// `B_p = B̂_p + ΔB`, `|ΔB_ij| ≤ b̄_ij`, and `|F_k − F̂_k| ≤ f̄_k`.
#[derive(Debug, Clone, PartialEq)]
pub struct UncertainPlant {
    nominal: StateSpace,
    disturbance: Mat<f64>,
    a_bound: Mat<f64>,
    b_bound: Mat<f64>,
    f_bound: Vec<f64>,
}

fn check_bound(what: &'static str, m: MatRef<'_, f64>) -> Result<(), ControlError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let value = m[(i, j)];
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControlError::InvalidBound {
                    what,
                    row: i,
                    col: j,
                    value,
                });
            }
        }
    }
    Ok(())
}

fn shape(
    what: &'static str,
    m: MatRef<'_, f64>,
    rows: usize,
    cols: usize,
) -> Result<(), ControlError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(DesignError::DimensionMismatch {
            what,
            expected_rows: rows,
            expected_cols: cols,
            rows: m.nrows(),
            cols: m.ncols(),
        }
        .into());
    }
    Ok(())
}

impl UncertainPlant {
    /// Builds the plant from nominal matrices and absolute element-wise bounds.
    ///
    /// # Errors
    /// Dimension and finiteness errors; [`ControlError::InvalidBound`] for a negative or
    /// non-finite bound.
    pub fn new(
        a_nominal: Mat<f64>,
        b_nominal: Mat<f64>,
        disturbance: Mat<f64>,
        a_bound: Mat<f64>,
        b_bound: Mat<f64>,
        f_bound: Vec<f64>,
    ) -> Result<Self, ControlError> {
        let nominal = StateSpace::from_pair(a_nominal, b_nominal)?;
        let (n, m) = (nominal.n_states(), nominal.n_inputs());
        shape("D", disturbance.as_ref(), n, disturbance.ncols())?;
        check_finite("D", disturbance.as_ref())?;
        shape("a_bound", a_bound.as_ref(), n, n)?;
        shape("b_bound", b_bound.as_ref(), n, m)?;
        check_bound("a_bound", a_bound.as_ref())?;
        check_bound("b_bound", b_bound.as_ref())?;
        if f_bound.len() != disturbance.ncols() {
            return Err(DesignError::DimensionMismatch {
                what: "f_bound",
                expected_rows: disturbance.ncols(),
                expected_cols: 1,
                rows: f_bound.len(),
                cols: 1,
            }
            .into());
        }
        for (k, &value) in f_bound.iter().enumerate() {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControlError::InvalidBound {
                    what: "f_bound",
                    row: k,
                    col: 0,
                    value,
                });
            }
        }
        Ok(Self {
            nominal,
            disturbance,
            a_bound,
            b_bound,
            f_bound,
        })
    }

    /// Builds the plant from entry-wise intervals `lower ≤ A_p ≤ upper`, `lower ≤ B_p ≤ upper`:
    /// the nominal matrices are the mid-points and the bounds the half-widths.
    ///
    /// # Errors
    /// As [`UncertainPlant::new`], and [`ControlError::InvertedBounds`] when a lower bound
    /// exceeds its upper bound.
    pub fn from_intervals(
        a_lower: MatRef<'_, f64>,
        a_upper: MatRef<'_, f64>,
        b_lower: MatRef<'_, f64>,
        b_upper: MatRef<'_, f64>,
        disturbance: Mat<f64>,
        f_bound: Vec<f64>,
    ) -> Result<Self, ControlError> {
        let (mid_a, half_a) = mid_and_half("A_p", a_lower, a_upper)?;
        let (mid_b, half_b) = mid_and_half("B_p", b_lower, b_upper)?;
        Self::new(mid_a, mid_b, disturbance, half_a, half_b, f_bound)
    }

    /// Builds the plant with bounds relative to the nominal entries:
    /// `ā_ij = rel_a |Â_ij|`, `b̄_ij = rel_b |B̂_ij|` (structural zeros stay exact).
    ///
    /// # Errors
    /// As [`UncertainPlant::new`], and [`ControlError::InvalidParameter`] for a negative or
    /// non-finite relative bound.
    pub fn with_relative_bounds(
        a_nominal: Mat<f64>,
        b_nominal: Mat<f64>,
        disturbance: Mat<f64>,
        rel_a: f64,
        rel_b: f64,
        f_bound: Vec<f64>,
    ) -> Result<Self, ControlError> {
        for (name, value) in [("rel_a", rel_a), ("rel_b", rel_b)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControlError::InvalidParameter {
                    name,
                    value,
                    requirement: "finite and non-negative",
                });
            }
        }
        let a_bound = Mat::from_fn(a_nominal.nrows(), a_nominal.ncols(), |i, j| {
            rel_a * a_nominal[(i, j)].abs()
        });
        let b_bound = Mat::from_fn(b_nominal.nrows(), b_nominal.ncols(), |i, j| {
            rel_b * b_nominal[(i, j)].abs()
        });
        Self::new(a_nominal, b_nominal, disturbance, a_bound, b_bound, f_bound)
    }

    /// The nominal pair (Â_p, B̂_p) as a state-space model with full-state output.
    pub fn nominal(&self) -> &StateSpace {
        &self.nominal
    }
    /// The disturbance input matrix D.
    pub fn disturbance(&self) -> MatRef<'_, f64> {
        self.disturbance.as_ref()
    }
    /// Element-wise bound ā on ΔA.
    pub fn a_bound(&self) -> MatRef<'_, f64> {
        self.a_bound.as_ref()
    }
    /// Element-wise bound b̄ on ΔB.
    pub fn b_bound(&self) -> MatRef<'_, f64> {
        self.b_bound.as_ref()
    }
    /// Bound f̄ on the error of the measured exogenous input.
    pub fn f_bound(&self) -> &[f64] {
        &self.f_bound
    }
}

fn mid_and_half(
    what: &'static str,
    lower: MatRef<'_, f64>,
    upper: MatRef<'_, f64>,
) -> Result<(Mat<f64>, Mat<f64>), ControlError> {
    shape(what, upper, lower.nrows(), lower.ncols())?;
    check_finite(what, lower)?;
    check_finite(what, upper)?;
    for j in 0..lower.ncols() {
        for i in 0..lower.nrows() {
            if lower[(i, j)] > upper[(i, j)] {
                return Err(ControlError::InvertedBounds {
                    what,
                    row: i,
                    col: j,
                    lower: lower[(i, j)],
                    upper: upper[(i, j)],
                });
            }
        }
    }
    let mid = Mat::from_fn(lower.nrows(), lower.ncols(), |i, j| {
        0.5 * (lower[(i, j)] + upper[(i, j)])
    });
    let half = Mat::from_fn(lower.nrows(), lower.ncols(), |i, j| {
        0.5 * (upper[(i, j)] - lower[(i, j)])
    });
    Ok((mid, half))
}

/// Options of the model-following design, with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelFollowingOptions {
    /// Reaching margin η > 0 of `S_i Ṡ_i ≤ −η |S_i|` (eq. A.10). Default 1.
    pub eta: f64,
    /// Gain floor k₀ ≥ 0: the switching gain is `max(k₀, k(t))`. Default 0.
    pub gain_floor: f64,
    /// `sign` or a boundary layer `sat(S/φ)`. Default `sign`.
    pub switching: SwitchingFunction,
    /// Relative tolerance of the Erzberger residual report. Default 1e-9.
    pub erzberger_tolerance: f64,
    /// Reserved for options to come: build with `..Default::default()` or a constructor.
    #[doc(hidden)]
    pub non_exhaustive: vs_design::NonExhaustive,
}

impl Default for ModelFollowingOptions {
    /// η = 1, k₀ = 0, `sign`, Erzberger tolerance 1e-9.
    fn default() -> Self {
        Self {
            eta: 1.0,
            gain_floor: 0.0,
            switching: SwitchingFunction::Sign,
            erzberger_tolerance: 1e-9,
            non_exhaustive: vs_design::NonExhaustive::default(),
        }
    }
}

/// Everything the law needs, precomputed, with the design report.
#[derive(Debug, Clone)]
pub struct ModelFollowingDesign {
    c: Mat<f64>,
    g_inv: Mat<f64>,
    c_am: Mat<f64>,
    c_am_minus_ap: Mat<f64>,
    c_bm: Mat<f64>,
    c_d: Mat<f64>,
    abs_c_abar: Mat<f64>,
    abs_cd_fbar: Mat<f64>,
    abs_c_bbar: Mat<f64>,
    beta: f64,
    options: ModelFollowingOptions,
    erzberger: ModelFollowing,
    sliding_on_model: SlidingAnalysis,
    sliding_on_plant: SlidingAnalysis,
}

fn abs(m: MatRef<'_, f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)].abs())
}

/// Designs the controller for `plant`, reference model `(a_m, b_m)` and switching matrix
/// `c` (m×n), e.g. from `vs_design::switching_surface::design_switching_surface` on
/// `(A_m, B̂_p)` or on a reduced model, mapped to the full state.
///
/// # Errors
/// Dimension and finiteness errors; [`DesignError::Singular`] (as
/// [`ControlError::Design`]) when C B̂_p is singular; [`ControlError::InputUncertaintyTooLarge`]
/// when β ≥ 1; [`ControlError::InvalidParameter`] for η ≤ 0, k₀ < 0, a negative or non-finite
/// Erzberger tolerance or a bad layer width.
pub fn design_model_following(
    plant: &UncertainPlant,
    a_m: MatRef<'_, f64>,
    b_m: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    options: &ModelFollowingOptions,
) -> Result<ModelFollowingDesign, ControlError> {
    let ap = plant.nominal().a();
    let bp = plant.nominal().b();
    let (n, m) = (ap.nrows(), bp.ncols());
    shape("A_m", a_m, n, n)?;
    shape("B_m", b_m, n, b_m.ncols())?;
    shape("C", c, m, n)?;
    check_finite("A_m", a_m)?;
    check_finite("B_m", b_m)?;
    check_finite("C", c)?;
    if !(options.eta.is_finite() && options.eta > 0.0) {
        return Err(ControlError::InvalidParameter {
            name: "eta",
            value: options.eta,
            requirement: "finite and positive",
        });
    }
    if !(options.gain_floor.is_finite() && options.gain_floor >= 0.0) {
        return Err(ControlError::InvalidParameter {
            name: "gain_floor",
            value: options.gain_floor,
            requirement: "finite and non-negative",
        });
    }
    if !(options.erzberger_tolerance.is_finite() && options.erzberger_tolerance >= 0.0) {
        return Err(ControlError::InvalidParameter {
            name: "erzberger_tolerance",
            value: options.erzberger_tolerance,
            requirement: "finite and non-negative",
        });
    }
    options.switching.validate()?;
    let sliding_on_model = sliding_mode_analysis(a_m, bp, c)?;
    let sliding_on_plant = sliding_mode_analysis(ap, bp, c)?;
    let g = c * bp;
    let g_inv = vs_design::dense::inverse("CB", g.as_ref(), MIN_RCOND_CB)?;
    let abs_c = abs(c);
    let abs_c_bbar = &abs_c * plant.b_bound();
    let e_bar = &abs_c_bbar * abs(g_inv.as_ref());
    let beta = (0..m)
        .map(|i| (0..m).map(|j| e_bar[(i, j)]).sum::<f64>())
        .fold(0.0_f64, f64::max);
    if beta >= 1.0 {
        return Err(ControlError::InputUncertaintyTooLarge { beta });
    }
    let d = plant.disturbance();
    let c_d = c * d;
    let f_bar = faer::ColRef::from_slice(plant.f_bound());
    let abs_cd_fbar = abs(c_d.as_ref()) * f_bar.as_mat();
    let erzberger = erzberger(ap, bp, a_m, b_m, options.erzberger_tolerance)?;
    Ok(ModelFollowingDesign {
        c: c.to_owned(),
        c_am: c * a_m,
        c_am_minus_ap: c * (a_m - ap),
        c_bm: c * b_m,
        c_d,
        abs_c_abar: &abs_c * plant.a_bound(),
        abs_cd_fbar,
        abs_c_bbar,
        g_inv,
        beta,
        options: *options,
        erzberger,
        sliding_on_model,
        sliding_on_plant,
    })
}

/// Designs the controller from the desired sliding poles: the switching matrix comes from the
/// Utkin–Young regular-form design on the pair `(A_m, B̂_p)` (the error dynamics on the surface
/// under perfect model following, eq. A.5 of the derivation), then [`design_model_following`].
/// Returns the switching-surface design (regular form, placement, uncontrollable modes) with
/// the controller design (Erzberger residuals, sliding eigenvalues on model and plant).
///
/// # Errors
/// Errors of the switching-surface design (e.g. [`DesignError::UncontrollableModeMoved`], or
/// [`DesignError::Unstabilisable`] when `(A_m, B̂_p)` has an uncontrollable mode with
/// `Re λ ≥ 0` and `surface.placement.allow_unstabilisable` is false), and those of
/// [`design_model_following`].
pub fn design_model_following_from_poles(
    plant: &UncertainPlant,
    a_m: MatRef<'_, f64>,
    b_m: MatRef<'_, f64>,
    poles: &(impl vs_design::PoleSet + ?Sized),
    surface: &SwitchingSurfaceOptions,
    options: &ModelFollowingOptions,
) -> Result<(SwitchingSurface, ModelFollowingDesign), ControlError> {
    let switching = design_switching_surface(a_m, plant.nominal().b(), poles, surface)?;
    let design = design_model_following(plant, a_m, b_m, switching.c(), options)?;
    Ok((switching, design))
}

impl ModelFollowingDesign {
    /// The switching matrix C.
    pub fn c(&self) -> MatRef<'_, f64> {
        self.c.as_ref()
    }
    /// `(C B̂_p)⁻¹`.
    pub fn cb_inverse(&self) -> MatRef<'_, f64> {
        self.g_inv.as_ref()
    }
    /// β of eq. A.9 (must be below 1).
    pub fn beta(&self) -> f64 {
        self.beta
    }
    /// The options the design was made with.
    pub fn options(&self) -> &ModelFollowingOptions {
        &self.options
    }
    /// The Erzberger conditions of (Â_p, B̂_p, A_m, B_m).
    pub fn erzberger(&self) -> &ModelFollowing {
        &self.erzberger
    }
    /// Sliding-mode analysis of C on the pair (A_m, B̂_p): the error dynamics on the surface
    /// under perfect model following.
    pub fn sliding_on_model(&self) -> &SlidingAnalysis {
        &self.sliding_on_model
    }
    /// Sliding-mode analysis of C on the nominal plant (Â_p, B̂_p).
    pub fn sliding_on_plant(&self) -> &SlidingAnalysis {
        &self.sliding_on_plant
    }

    /// The run-time controller on fixed-size matrices, sampled every `sample_period`
    /// seconds: `N` states, `M` inputs, `Q` model inputs, `ND` exogenous inputs.
    ///
    /// # Errors
    /// [`ControlError::Design`] with a dimension mismatch when the sizes differ from the
    /// design's; [`ControlError::InvalidParameter`] for a non-positive or non-finite period.
    pub fn controller<const N: usize, const M: usize, const Q: usize, const ND: usize>(
        &self,
        sample_period: f64,
    ) -> Result<ModelFollowingController<N, M, Q, ND>, ControlError> {
        if !(sample_period.is_finite() && sample_period > 0.0) {
            return Err(ControlError::InvalidParameter {
                name: "sample_period",
                value: sample_period,
                requirement: "finite and positive",
            });
        }
        Ok(ModelFollowingController::from_parts(
            super::law::LawMatrices {
                c: to_static("C", self.c.as_ref())?,
                g_inv: to_static("(CB)^-1", self.g_inv.as_ref())?,
                c_am: to_static("C A_m", self.c_am.as_ref())?,
                c_am_minus_ap: to_static("C (A_m - A_p)", self.c_am_minus_ap.as_ref())?,
                c_bm: to_static("C B_m", self.c_bm.as_ref())?,
                c_d: to_static("C D", self.c_d.as_ref())?,
                abs_c_abar: to_static("|C| a_bound", self.abs_c_abar.as_ref())?,
                abs_cd_fbar: to_static("|C D| f_bound", self.abs_cd_fbar.as_ref())?,
                abs_c_bbar: to_static("|C| b_bound", self.abs_c_bbar.as_ref())?,
            },
            sample_period,
            self.beta,
            self.options.eta,
            self.options.gain_floor,
            self.options.switching,
        ))
    }
}
