//! Switching-surface design by quadratic minimisation (Utkin and Young, "Methods for
//! constructing discontinuity planes in multidimensional variable structure systems",
//! Automation and Remote Control 39(10), 1978; Edwards and Spurgeon, *Sliding Mode Control:
//! Theory and Applications*, 1998, §4.2.2): the surface whose sliding motion minimises
//! `∫ xᵀ Q x dt` from the moment sliding starts.
//!
//! In the regular form `y = M x` (see [`crate::regular_form`]) the weight becomes
//! `M⁻ᵀ Q M⁻¹ = [Q11 Q12; Q21 Q22]`, and on the surface the state `y2` acts as the control of
//! `ẏ1 = A11 y1 + A12 y2`. With `v = y2 + Q22⁻¹ Q21 y1` the cross term disappears:
//!
//! ```text
//! ẏ1 = Â y1 + A12 v,   Â = A11 − A12 Q22⁻¹ Q21,   cost ∫ y1ᵀ Q̂ y1 + vᵀ Q22 v,
//! Q̂ = Q11 − Q12 Q22⁻¹ Q21,
//! ```
//!
//! an LQ problem solved by [`crate::riccati::lqr`] with gain K̂. Then `y2 = −K y1` with
//! `K = K̂ + Q22⁻¹ Q21`, and the surface is `C = [K  I] M`. The sliding eigenvalues are those
//! of the reduced LQ closed loop `Â − A12 K̂ = A11 − A12 K`; they are recomputed from C on the
//! original (A, B) by [`crate::sliding::sliding_mode_analysis`] as the independent check.
//! Q22 must be positive definite (the weight must penalise the directions of y2).

use faer::{Mat, MatRef};
use num_complex::Complex64;

use crate::DesignError;
use crate::dense::{check_finite, check_shape, relative_spectrum_distance};
use crate::regular_form::{RegularForm, RegularFormOptions};
use crate::riccati::{CareOptions, Lqr, lqr};
use crate::sliding::{SlidingAnalysis, sliding_mode_analysis};

/// Options of [`design_quadratic_surface`].
#[derive(Debug, Clone, PartialEq)]
pub struct QuadraticSurfaceOptions {
    /// The regular-form transformation M; `None` computes an orthogonal one from a QR of B.
    pub transform: Option<Mat<f64>>,
    /// Options of the check of a user-given M.
    pub regular_form: RegularFormOptions,
    /// Options of the Riccati solver on the reduced pair.
    pub care: CareOptions,
    /// Reserved for options to come: build with `..Default::default()` or a constructor.
    #[doc(hidden)]
    pub non_exhaustive: crate::NonExhaustive,
}

impl Default for QuadraticSurfaceOptions {
    /// QR-based M, default regular-form and Riccati options.
    fn default() -> Self {
        Self {
            transform: None,
            regular_form: RegularFormOptions::default(),
            care: CareOptions::default(),
            non_exhaustive: crate::NonExhaustive::default(),
        }
    }
}

/// A switching matrix C minimising `∫ xᵀ Q x dt` over the sliding motion.
#[derive(Debug, Clone)]
pub struct QuadraticSurface {
    c: Mat<f64>,
    k: Mat<f64>,
    regular_form: RegularForm,
    reduced_a: Mat<f64>,
    reduced_q: Mat<f64>,
    q22: Mat<f64>,
    reduced_lqr: Lqr,
    sliding: SlidingAnalysis,
    check_distance: f64,
}

impl QuadraticSurface {
    /// The switching matrix C (m×n), `S = C x`, normalised so that `C M⁻¹ = [K  I]`.
    pub fn c(&self) -> MatRef<'_, f64> {
        self.c.as_ref()
    }
    /// K ((m)×(n − m)) of `y2 = −K y1` on the surface, `K = K̂ + Q22⁻¹ Q21`.
    pub fn k(&self) -> MatRef<'_, f64> {
        self.k.as_ref()
    }
    /// The regular form used.
    pub fn regular_form(&self) -> &RegularForm {
        &self.regular_form
    }
    /// `Â = A11 − A12 Q22⁻¹ Q21`.
    pub fn reduced_a(&self) -> MatRef<'_, f64> {
        self.reduced_a.as_ref()
    }
    /// `Q̂ = Q11 − Q12 Q22⁻¹ Q21`.
    pub fn reduced_q(&self) -> MatRef<'_, f64> {
        self.reduced_q.as_ref()
    }
    /// `Q22`, the weight of the reduced problem's input.
    pub fn q22(&self) -> MatRef<'_, f64> {
        self.q22.as_ref()
    }
    /// The LQ solution of the reduced problem (`Â`, `A12`, `Q̂`, `Q22`), with its CARE
    /// residual and condition estimate.
    pub fn reduced_lqr(&self) -> &Lqr {
        &self.reduced_lqr
    }
    /// The sliding-mode analysis of C on the original (A, B).
    pub fn sliding(&self) -> &SlidingAnalysis {
        &self.sliding
    }
    /// The sliding eigenvalues of C on (A, B), sorted.
    pub fn sliding_eigenvalues(&self) -> &[Complex64] {
        self.sliding.sliding_eigenvalues()
    }
    /// Relative distance between the sliding eigenvalues of C and the reduced LQ closed loop's.
    pub fn check_distance(&self) -> f64 {
        self.check_distance
    }
}

/// Designs the switching matrix that minimises `∫ xᵀ Q x dt` over the sliding motion of
/// (A, B).
///
/// # Errors
/// Errors of the regular form; dimension and finiteness errors on Q (n×n); those of
/// [`crate::riccati::solve_care`] on the reduced problem (Q not symmetric PSD, Q22 not
/// positive definite (`NotPositiveDefinite { what: "Q22" }`), (A11, A12) not stabilisable, an
/// imaginary-axis Hamiltonian eigenvalue); [`DesignError::Empty`] naming `A11` when n = m (no
/// sliding subsystem to optimise).
pub fn design_quadratic_surface(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    options: &QuadraticSurfaceOptions,
) -> Result<QuadraticSurface, DesignError> {
    let regular_form = match &options.transform {
        Some(m) => RegularForm::with_transform(a, b, m.as_ref(), &options.regular_form)?,
        None => RegularForm::from_qr(a, b)?,
    };
    let n = a.nrows();
    let m = regular_form.n_inputs();
    let k_dim = regular_form.n_reduced();
    check_shape("Q", q, n, n)?;
    check_finite("Q", q)?;
    if k_dim == 0 {
        return Err(DesignError::Empty { what: "A11" });
    }
    let m_inv = regular_form.inverse_transform();
    let qy = m_inv.transpose() * q * m_inv;
    let q11 = qy.as_ref().submatrix(0, 0, k_dim, k_dim);
    let q12 = qy.as_ref().submatrix(0, k_dim, k_dim, m);
    let q21 = qy.as_ref().submatrix(k_dim, 0, m, k_dim);
    let q22 = Mat::from_fn(m, m, |i, j| {
        0.5 * (qy[(k_dim + i, k_dim + j)] + qy[(k_dim + j, k_dim + i)])
    });
    let a11 = regular_form.a11();
    let a12 = regular_form.a12();
    let llt =
        q22.as_ref()
            .llt(faer::Side::Lower)
            .map_err(|_| DesignError::NotPositiveDefinite {
                what: "Q22",
                min_eigenvalue: q22
                    .as_ref()
                    .self_adjoint_eigenvalues(faer::Side::Lower)
                    .ok()
                    .and_then(|ev| ev.into_iter().reduce(f64::min))
                    .unwrap_or(f64::NAN),
                tolerance: 0.0,
            })?;
    use faer::linalg::solvers::Solve;
    let q22_inv_q21 = llt.solve(q21);
    let reduced_a = a11 - a12 * &q22_inv_q21;
    let q_hat = q11 - q12 * &q22_inv_q21;
    let reduced_q = Mat::from_fn(k_dim, k_dim, |i, j| 0.5 * (q_hat[(i, j)] + q_hat[(j, i)]));
    let reduced_lqr = lqr(
        reduced_a.as_ref(),
        a12,
        reduced_q.as_ref(),
        q22.as_ref(),
        &options.care,
    )?;
    let k = reduced_lqr.gain() + &q22_inv_q21;
    let ck = Mat::from_fn(m, n, |i, j| {
        if j < k_dim {
            k[(i, j)]
        } else if j - k_dim == i {
            1.0
        } else {
            0.0
        }
    });
    let c = &ck * regular_form.transform();
    let sliding = sliding_mode_analysis(a, b, c.as_ref())?;
    let check_distance = relative_spectrum_distance(
        sliding.sliding_eigenvalues(),
        reduced_lqr.closed_loop_poles(),
    );
    Ok(QuadraticSurface {
        c,
        k,
        regular_form,
        reduced_a,
        reduced_q,
        q22,
        reduced_lqr,
        sliding,
        check_distance,
    })
}
