//! Sliding-mode analysis of a given switching matrix C: the equivalent-control dynamics and
//! the eigenvalues of the motion on the surface `S = C x = 0`.
//!
//! With `Ṡ = C(Ax + Bu) = 0` the equivalent control is `u_eq = −(CB)⁻¹ C A x`, and the state
//! moves as `ẋ = (I − B (CB)⁻¹ C) A x`. That matrix maps every state into the null space of C,
//! so it has m zero eigenvalues transverse to the surface and n − m eigenvalues of the motion
//! on it; the latter are those of `Nᵀ (I − B (CB)⁻¹ C) A N` for an orthonormal basis N of
//! null(C). This is what checks a printed C (paper A, section 5) against the poles it claims.
//!
//! The analysis also gives the sliding motion's robustness figures (derivation in
//! `docs/derivations/surfaces.md`, section 2): the condition number of its eigenvectors, and,
//! for an uncertainty `ẋ = A x + B u + Δ ξ`, the split of Δ into its matched part (the
//! orthogonal projection onto range B, which the sliding motion rejects) and the unmatched
//! rest, with the part `P Δ`, `P = I − B (CB)⁻¹ C`, that drives the motion on the surface.

use faer::{Mat, MatRef};
use num_complex::Complex64;

use crate::DesignError;
use crate::dense::{
    check_finite, check_shape, check_square, eigenvalues, inverse, null_space, rank_tolerance,
    singular_values,
};

/// Reciprocal condition below which CB is treated as singular.
const MIN_RCOND_CB: f64 = 1e-12;

/// `CB` told apart from a singular matrix by the rounding of its own product: the computed
/// `C B` differs from the exact one by at most `γ_n |C| |B|` entrywise (`γ_n = nε/(1 − nε)`,
/// n the inner dimension), so a smallest singular value at or below `γ_n ‖|C| |B|‖_F` is
/// within rounding of zero and `(CB)⁻¹` has no correct digit, whatever CB's own condition
/// (a 1 × 1 product of cancelling terms, `0.1 + 0.2 − 0.3`, is perfectly conditioned).
/// Returns `σ_min(CB) / ‖|C| |B|‖_F` when it is at or below `γ_n`, `None` otherwise.
fn cb_lost_to_rounding(
    c: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    cb: MatRef<'_, f64>,
) -> Result<Option<f64>, DesignError> {
    let n = c.ncols() as f64;
    let gamma = n * f64::EPSILON / (1.0 - n * f64::EPSILON).max(f64::EPSILON);
    let c_abs = Mat::from_fn(c.nrows(), c.ncols(), |i, j| c[(i, j)].abs());
    let b_abs = Mat::from_fn(b.nrows(), b.ncols(), |i, j| b[(i, j)].abs());
    let scale = (&c_abs * &b_abs).norm_l2();
    let smallest = singular_values(cb)?.last().copied().unwrap_or(0.0);
    if scale > 0.0 && smallest <= gamma * scale {
        Ok(Some(smallest / scale))
    } else {
        Ok(None)
    }
}

/// The sliding-mode dynamics of (A, B) on the surface `C x = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct SlidingAnalysis {
    cb: Mat<f64>,
    equivalent_dynamics: Mat<f64>,
    surface_basis: Mat<f64>,
    sliding_eigenvalues: Vec<Complex64>,
    full_spectrum: Vec<Complex64>,
    eigenvector_condition: f64,
    projectors: Box<Projectors>,
}

/// P and B B⁺, boxed: the analysis is carried inside other designs, and kept small.
#[derive(Debug, Clone, PartialEq)]
struct Projectors {
    projector: Mat<f64>,
    input_range_projector: Mat<f64>,
}

/// The matched / unmatched split of an uncertainty distribution Δ (n×q) in
/// `ẋ = A x + B u + Δ ξ`, and its effect on the sliding motion of a surface.
#[derive(Debug, Clone, PartialEq)]
pub struct UncertaintySplit {
    matched: Mat<f64>,
    unmatched: Mat<f64>,
    sliding_effect: Mat<f64>,
    reduced_effect: Mat<f64>,
    unmatched_norm: f64,
    sliding_effect_norm: f64,
}

impl UncertaintySplit {
    /// The matched part `B B⁺ Δ` (the orthogonal projection of Δ onto range B).
    pub fn matched(&self) -> MatRef<'_, f64> {
        self.matched.as_ref()
    }
    /// The unmatched part `(I − B B⁺) Δ`.
    pub fn unmatched(&self) -> MatRef<'_, f64> {
        self.unmatched.as_ref()
    }
    /// `P Δ` with `P = I − B (CB)⁻¹ C`: the uncertainty as the motion on the surface sees it
    /// (`ẋ = P A x + P Δ ξ` in the sliding mode). It equals `P` times the unmatched part:
    /// the matched part is rejected whatever C is.
    pub fn sliding_effect(&self) -> MatRef<'_, f64> {
        self.sliding_effect.as_ref()
    }
    /// `Nᵀ P Δ` ((n − m)×q): the same in the orthonormal surface coordinates of
    /// [`SlidingAnalysis::surface_basis`], where the sliding motion is `ż = Nᵀ P A N z`.
    pub fn reduced_effect(&self) -> MatRef<'_, f64> {
        self.reduced_effect.as_ref()
    }
    /// `‖(I − B B⁺) Δ‖₂`.
    pub fn unmatched_norm(&self) -> f64 {
        self.unmatched_norm
    }
    /// `‖P Δ‖₂`; at least [`Self::unmatched_norm`], and larger by at most `‖P‖₂` (see
    /// [`SlidingAnalysis::projector_norm`]).
    pub fn sliding_effect_norm(&self) -> f64 {
        self.sliding_effect_norm
    }
}

impl SlidingAnalysis {
    /// The m×m matrix CB.
    pub fn cb(&self) -> MatRef<'_, f64> {
        self.cb.as_ref()
    }
    /// `(I − B (CB)⁻¹ C) A`, the closed loop under the equivalent control.
    pub fn equivalent_dynamics(&self) -> MatRef<'_, f64> {
        self.equivalent_dynamics.as_ref()
    }
    /// An orthonormal basis N (n×(n − m)) of the surface, null(C).
    pub fn surface_basis(&self) -> MatRef<'_, f64> {
        self.surface_basis.as_ref()
    }
    /// The n − m eigenvalues of the motion on the surface, sorted.
    pub fn sliding_eigenvalues(&self) -> &[Complex64] {
        &self.sliding_eigenvalues
    }
    /// All n eigenvalues of the equivalent dynamics (the sliding ones and m near-zero ones).
    pub fn full_spectrum(&self) -> &[Complex64] {
        &self.full_spectrum
    }
    /// The 2-norm condition number of the eigenvectors of the sliding motion (unit columns;
    /// the same in any orthonormal coordinates of the surface): the Bauer–Fike factor by which
    /// a perturbation of the motion on the surface can move its eigenvalues. Infinite for a
    /// defective motion; 1 when n − m ≤ 1.
    pub fn eigenvector_condition(&self) -> f64 {
        self.eigenvector_condition
    }
    /// The oblique projector `P = I − B (CB)⁻¹ C` along range B onto the surface.
    pub fn projector(&self) -> MatRef<'_, f64> {
        self.projectors.projector.as_ref()
    }
    /// `‖P‖₂` (≥ 1; equal to 1 when the surface is orthogonal to range B, `C ∝ Bᵀ` up to
    /// a left factor): the largest amplification of unmatched uncertainty by the surface.
    ///
    /// # Errors
    /// [`DesignError::NoConvergence`] when the singular value decomposition fails.
    pub fn projector_norm(&self) -> Result<f64, DesignError> {
        Ok(singular_values(self.projectors.projector.as_ref())?
            .first()
            .copied()
            .unwrap_or(0.0))
    }

    /// Splits the uncertainty distribution Δ (n×q) of `ẋ = A x + B u + Δ ξ` into matched and
    /// unmatched parts and gives its effect on the sliding motion.
    ///
    /// # Errors
    /// [`DesignError::DimensionMismatch`] naming `Δ` when it does not have n rows (or has no
    /// columns); [`DesignError::NonFinite`] naming `Δ`.
    pub fn split_uncertainty(
        &self,
        delta: MatRef<'_, f64>,
    ) -> Result<UncertaintySplit, DesignError> {
        let n = self.projectors.projector.nrows();
        if delta.nrows() != n || delta.ncols() == 0 {
            return Err(DesignError::DimensionMismatch {
                what: "Δ",
                expected_rows: n,
                expected_cols: delta.ncols().max(1),
                rows: delta.nrows(),
                cols: delta.ncols(),
            });
        }
        check_finite("Δ", delta)?;
        let matched = &self.projectors.input_range_projector * delta;
        let unmatched = delta - &matched;
        let sliding_effect = &self.projectors.projector * delta;
        let reduced_effect = self.surface_basis.transpose() * &sliding_effect;
        let norm2 = |m: MatRef<'_, f64>| -> Result<f64, DesignError> {
            Ok(singular_values(m)?.first().copied().unwrap_or(0.0))
        };
        Ok(UncertaintySplit {
            unmatched_norm: norm2(unmatched.as_ref())?,
            sliding_effect_norm: norm2(sliding_effect.as_ref())?,
            matched,
            unmatched,
            sliding_effect,
            reduced_effect,
        })
    }
}

/// Analyses the sliding mode of (A, B) on `C x = 0`.
///
/// # Errors
/// Dimension and finiteness errors on A, B, C (C must be m×n); [`DesignError::Singular`]
/// with `what = "CB"` when CB is singular, so no equivalent control exists: when its
/// reciprocal condition is at most 1e-12, or when its smallest singular value is within the
/// rounding error of the product `C B` (then `rcond` is that value over `‖|C| |B|‖_F`, at
/// most `nε`).
///
/// ```
/// use vs_design::{dense::from_rows, sliding::sliding_mode_analysis};
/// // Double integrator, s = 2 x1 + x2: on the surface ẋ1 = −2 x1.
/// let a = from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]])?;
/// let b = from_rows("B", &[&[0.0], &[1.0]])?;
/// let c = from_rows("C", &[&[2.0, 1.0]])?;
/// let s = sliding_mode_analysis(a.as_ref(), b.as_ref(), c.as_ref())?;
/// assert!((s.sliding_eigenvalues()[0].re + 2.0).abs() < 1e-12);
/// # Ok::<(), vs_design::DesignError>(())
/// ```
pub fn sliding_mode_analysis(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
) -> Result<SlidingAnalysis, DesignError> {
    let n = check_square("A", a)?;
    if n == 0 {
        return Err(DesignError::Empty { what: "A" });
    }
    let m = b.ncols();
    if m == 0 {
        return Err(DesignError::Empty { what: "B" });
    }
    check_shape("B", b, n, m)?;
    check_shape("C", c, m, n)?;
    check_finite("A", a)?;
    check_finite("B", b)?;
    check_finite("C", c)?;
    let cb = c * b;
    if let Some(rcond) = cb_lost_to_rounding(c, b, cb.as_ref())? {
        return Err(DesignError::Singular { what: "CB", rcond });
    }
    let cb_inv = inverse("CB", cb.as_ref(), MIN_RCOND_CB)?;
    let projector = Mat::<f64>::identity(n, n) - b * &cb_inv * c;
    let equivalent_dynamics = &projector * a;
    let sigma = singular_values(c)?;
    let basis = null_space(c, rank_tolerance(m, n, &sigma))?;
    let reduced = basis.transpose() * &equivalent_dynamics * &basis;
    let sliding_eigenvalues = eigenvalues(reduced.as_ref())?;
    let full_spectrum = eigenvalues(equivalent_dynamics.as_ref())?;
    let eigenvector_condition = if reduced.nrows() <= 1 {
        1.0
    } else {
        crate::placement::eigenvector_condition(reduced.as_ref())?
    };
    // B B⁺ = U₁ U₁ᵀ with U₁ an orthonormal basis of range B (B has full column rank: CB is
    // invertible).
    let q = b.qr().compute_Q();
    let u1 = q.as_ref().subcols(0, m);
    let input_range_projector = u1 * u1.transpose();
    Ok(SlidingAnalysis {
        cb,
        equivalent_dynamics,
        surface_basis: basis,
        sliding_eigenvalues,
        full_spectrum,
        eigenvector_condition,
        projectors: Box::new(Projectors {
            projector,
            input_range_projector,
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dense::{from_rows, relative_spectrum_distance};

    fn mat(rows: &[&[f64]]) -> Mat<f64> {
        from_rows("test", rows).unwrap()
    }

    #[test]
    fn third_order_chain_matches_hand_computation() {
        // ẋ1 = x2, ẋ2 = x3, ẋ3 = u; s = 6 x1 + 5 x2 + x3 gives x1'' + 5 x1' + 6 x1 = 0 on
        // the surface: eigenvalues −2, −3 (independent of A's last row).
        let a = mat(&[&[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0], &[4.0, -1.0, 2.0]]);
        let b = mat(&[&[0.0], &[0.0], &[1.0]]);
        let c = mat(&[&[6.0, 5.0, 1.0]]);
        let s = sliding_mode_analysis(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        let want = [Complex64::new(-3.0, 0.0), Complex64::new(-2.0, 0.0)];
        assert!(relative_spectrum_distance(s.sliding_eigenvalues(), &want) < 1e-12);
        // The full spectrum is the sliding one plus one zero.
        let want_full = [want[0], want[1], Complex64::new(0.0, 0.0)];
        assert!(relative_spectrum_distance(s.full_spectrum(), &want_full) < 1e-12);
        // C times the equivalent dynamics vanishes.
        assert!((c.as_ref() * s.equivalent_dynamics()).norm_l2() < 1e-12);
    }

    /// `C B = 0.1 + 0.2 − 0.3` is 5.55e-17 in floating point but 2.78e-17 for the exact
    /// binary values: perfectly conditioned as a 1 × 1 matrix, yet without a correct digit;
    /// before the rounding test it was accepted and `(CB)⁻¹` was off by a factor of two. The
    /// same surface scaled so that the product is exact (`C = [1, 2, −2.5]`) is accepted.
    #[test]
    fn cb_within_rounding_of_zero_is_refused() {
        let a = mat(&[&[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0], &[-1.0, -2.0, -3.0]]);
        let b = mat(&[&[1.0], &[1.0], &[1.0]]);
        let c = mat(&[&[0.1, 0.2, -0.3]]);
        match sliding_mode_analysis(a.as_ref(), b.as_ref(), c.as_ref()) {
            Err(DesignError::Singular { what: "CB", rcond }) => {
                assert!(rcond <= 3.0 * f64::EPSILON, "{rcond}");
            }
            other => panic!("{other:?}"),
        }
        let c = mat(&[&[1.0, 2.0, -2.5]]);
        let s = sliding_mode_analysis(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        assert_eq!(s.cb()[(0, 0)], 0.5);
    }

    #[test]
    fn singular_cb_is_refused() {
        let a = Mat::<f64>::identity(2, 2);
        let b = mat(&[&[0.0], &[1.0]]);
        let c = mat(&[&[1.0, 0.0]]);
        assert!(matches!(
            sliding_mode_analysis(a.as_ref(), b.as_ref(), c.as_ref()),
            Err(DesignError::Singular { what: "CB", .. })
        ));
        let c_wrong = mat(&[&[1.0, 0.0, 0.0]]);
        assert!(matches!(
            sliding_mode_analysis(a.as_ref(), b.as_ref(), c_wrong.as_ref()),
            Err(DesignError::DimensionMismatch { what: "C", .. })
        ));
    }

    /// The eigenvector condition in closed form: on the surface x3 = 0 the motion is
    /// `[[−1, w], [0, −2]]`, whose unit eigenvectors (1, 0) and (w, −1)/√(1 + w²) make an angle
    /// with cosine c = w/√(1 + w²); a 2×2 matrix of unit columns with that cosine has condition
    /// √((1 + |c|)/(1 − |c|)). Scaling C does not change the surface or the figure.
    #[test]
    fn eigenvector_condition_matches_the_closed_form() {
        for w in [0.0, 1.0, 10.0] {
            let a = mat(&[&[-1.0, w, 0.3], &[0.0, -2.0, 0.7], &[1.0, 2.0, 3.0]]);
            let b = mat(&[&[0.0], &[0.0], &[1.0]]);
            let c: f64 = w / (1.0 + w * w).sqrt();
            let want = ((1.0 + c) / (1.0 - c)).sqrt();
            for scale in [1.0, -3.0] {
                let cm = mat(&[&[0.0, 0.0, scale]]);
                let s = sliding_mode_analysis(a.as_ref(), b.as_ref(), cm.as_ref()).unwrap();
                let got = s.eigenvector_condition();
                assert!((got - want).abs() < 1e-12 * want, "w {w}: {got} vs {want}");
            }
        }
    }

    /// The matched / unmatched split: the parts add up to Δ, the matched part lies in range B
    /// and is annihilated by P, the bounds ‖Δ_u‖ ≤ ‖PΔ‖ ≤ ‖P‖ ‖Δ_u‖ hold, and a surface
    /// orthogonal to range B (C = Bᵀ) has ‖P‖ = 1 and PΔ = Δ_u.
    #[test]
    fn uncertainty_split_rejects_the_matched_part() {
        let a = mat(&[&[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0], &[-1.0, -2.0, -3.0]]);
        let b = mat(&[&[0.0], &[1.0], &[2.0]]);
        let delta = mat(&[&[1.0, 0.0], &[0.5, 1.0], &[1.0, 2.0]]);
        let oblique = mat(&[&[4.0, 3.0, 1.0]]);
        let orthogonal = b.transpose().to_owned();
        for (c, orth) in [(oblique, false), (orthogonal, true)] {
            let s = sliding_mode_analysis(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
            let split = s.split_uncertainty(delta.as_ref()).unwrap();
            let sum = split.matched() + split.unmatched();
            assert!((&sum - &delta).norm_l2() < 1e-14);
            // Range B: the matched columns are multiples of b = (0, 1, 2).
            for j in 0..2 {
                let col = split.matched().col(j);
                assert!(col[0].abs() < 1e-15 && (col[2] - 2.0 * col[1]).abs() < 1e-14);
            }
            assert!((s.projector() * split.matched()).norm_l2() < 1e-13);
            assert!(
                (&(s.projector() * split.unmatched()) - split.sliding_effect()).norm_l2() < 1e-13
            );
            let p_norm = s.projector_norm().unwrap();
            assert!(split.unmatched_norm() <= split.sliding_effect_norm() * (1.0 + 1e-13));
            assert!(split.sliding_effect_norm() <= p_norm * split.unmatched_norm() * (1.0 + 1e-13));
            if orth {
                assert!((p_norm - 1.0).abs() < 1e-13);
                assert!((split.sliding_effect() - split.unmatched()).norm_l2() < 1e-13);
            } else {
                assert!(p_norm > 1.0 + 1e-3);
            }
            assert_eq!(split.reduced_effect().nrows(), 2);
        }
        let s = sliding_mode_analysis(a.as_ref(), b.as_ref(), b.transpose()).unwrap();
        assert!(matches!(
            s.split_uncertainty(Mat::<f64>::zeros(2, 1).as_ref()),
            Err(DesignError::DimensionMismatch { what: "Δ", .. })
        ));
        assert!(matches!(
            s.split_uncertainty(
                Mat::from_fn(3, 1, |i, _| if i == 1 { f64::NAN } else { 0.0 }).as_ref()
            ),
            Err(DesignError::NonFinite { what: "Δ", .. })
        ));
    }
}
