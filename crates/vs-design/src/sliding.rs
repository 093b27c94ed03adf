//! Sliding-mode analysis of a given switching matrix C: the equivalent-control dynamics and
//! the eigenvalues of the motion on the surface `S = C x = 0`.
//!
//! With `Ṡ = C(Ax + Bu) = 0` the equivalent control is `u_eq = −(CB)⁻¹ C A x`, and the state
//! moves as `ẋ = (I − B (CB)⁻¹ C) A x`. That matrix maps every state into the null space of C,
//! so it has m zero eigenvalues transverse to the surface and n − m eigenvalues of the motion
//! on it; the latter are those of `Nᵀ (I − B (CB)⁻¹ C) A N` for an orthonormal basis N of
//! null(C). This is what checks a printed C (paper A, section 5) against the poles it claims.

use faer::{Mat, MatRef};
use num_complex::Complex64;

use crate::DesignError;
use crate::dense::{
    check_finite, check_shape, check_square, eigenvalues, inverse, null_space, rank_tolerance,
    singular_values,
};

/// Reciprocal condition below which CB is treated as singular.
const MIN_RCOND_CB: f64 = 1e-12;

/// The sliding-mode dynamics of (A, B) on the surface `C x = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct SlidingAnalysis {
    cb: Mat<f64>,
    equivalent_dynamics: Mat<f64>,
    surface_basis: Mat<f64>,
    sliding_eigenvalues: Vec<Complex64>,
    full_spectrum: Vec<Complex64>,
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
}

/// Analyses the sliding mode of (A, B) on `C x = 0`.
///
/// # Errors
/// Dimension and finiteness errors on A, B, C (C must be m×n); [`DesignError::Singular`]
/// with `what = "CB"` when CB is singular, so no equivalent control exists.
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
    let cb_inv = inverse("CB", cb.as_ref(), MIN_RCOND_CB)?;
    let projector = Mat::<f64>::identity(n, n) - b * &cb_inv * c;
    let equivalent_dynamics = &projector * a;
    let sigma = singular_values(c)?;
    let basis = null_space(c, rank_tolerance(m, n, &sigma))?;
    let reduced = basis.transpose() * &equivalent_dynamics * &basis;
    let sliding_eigenvalues = eigenvalues(reduced.as_ref())?;
    let full_spectrum = eigenvalues(equivalent_dynamics.as_ref())?;
    Ok(SlidingAnalysis {
        cb,
        equivalent_dynamics,
        surface_basis: basis,
        sliding_eigenvalues,
        full_spectrum,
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
}
