//! The regular form of Utkin and Young (step 1 of the switching-surface design of paper A,
//! eqs 8–11): a nonsingular M with `MB = [0; B2]`, B2 (m×m) nonsingular, so that in `Y = M X`
//!
//! ```text
//! Ẏ1 = A11 Y1 + A12 Y2
//! Ẏ2 = A21 Y1 + A22 Y2 + B2 U
//! ```
//!
//! M is either computed (orthogonal, from a QR factorisation of B: `B = Q R`, `Q = [Q1 Q2]`,
//! `M = [Q2ᵀ; Q1ᵀ]`, so `MB = [0; R1]`) or given by the user (paper A prints a permutation),
//! in which case it is checked.

use faer::{Mat, MatRef};

use crate::DesignError;
use crate::dense::{
    check_finite, check_shape, check_square, frobenius, inverse, rank_tolerance, rank_with,
    singular_values,
};

/// Reciprocal condition below which M or B2 is treated as singular.
const MIN_RCOND: f64 = 1e-12;

/// Options of the regular-form computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegularFormOptions {
    /// Relative tolerance on the top `n − m` rows of `MB` for a user-given M: their largest
    /// magnitude must not exceed `zero_tolerance · ‖M‖_F ‖B‖_F`. Default `1e-10`.
    pub zero_tolerance: f64,
    /// Reserved for options to come: build with `..Default::default()` or a constructor.
    #[doc(hidden)]
    pub non_exhaustive: crate::NonExhaustive,
}

impl Default for RegularFormOptions {
    /// `zero_tolerance = 1e-10`.
    fn default() -> Self {
        Self {
            zero_tolerance: 1e-10,
            non_exhaustive: crate::NonExhaustive::default(),
        }
    }
}

/// The regular form of a pair (A, B): the transformation M, its inverse, and the partition of
/// `M A M⁻¹` and `M B`.
#[derive(Debug, Clone, PartialEq)]
pub struct RegularForm {
    m: Mat<f64>,
    m_inv: Mat<f64>,
    a_bar: Mat<f64>,
    b2: Mat<f64>,
    n_inputs: usize,
}

fn check_pair(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<(usize, usize), DesignError> {
    let n = check_square("A", a)?;
    if n == 0 {
        return Err(DesignError::Empty { what: "A" });
    }
    let m = b.ncols();
    if m == 0 {
        return Err(DesignError::Empty { what: "B" });
    }
    check_shape("B", b, n, m)?;
    if m > n {
        return Err(DesignError::RankDeficient {
            what: "B",
            rank: n,
            n_cols: m,
        });
    }
    check_finite("A", a)?;
    check_finite("B", b)?;
    let sigma = singular_values(b)?;
    let rank = rank_with(&sigma, rank_tolerance(n, m, &sigma));
    if rank < m {
        return Err(DesignError::RankDeficient {
            what: "B",
            rank,
            n_cols: m,
        });
    }
    Ok((n, m))
}

impl RegularForm {
    /// Computes an orthogonal M from a QR factorisation of B.
    ///
    /// # Errors
    /// Dimension and finiteness errors on A and B; [`DesignError::RankDeficient`] when B does
    /// not have full column rank (then no B2 is nonsingular); [`DesignError::NonFinite`]
    /// naming `M A M⁻¹` or `M B` when the transformed matrices overflow.
    ///
    /// ```
    /// use vs_design::{dense::from_rows, regular_form::RegularForm};
    /// let a = from_rows("A", &[&[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0], &[-1.0, -3.0, -3.0]])?;
    /// let b = from_rows("B", &[&[1.0], &[1.0], &[1.0]])?;
    /// let rf = RegularForm::from_qr(a.as_ref(), b.as_ref())?;
    /// let mb = rf.transform() * b.as_ref();
    /// assert!(mb[(0, 0)].abs() < 1e-14 && mb[(1, 0)].abs() < 1e-14);
    /// # Ok::<(), vs_design::DesignError>(())
    /// ```
    pub fn from_qr(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<Self, DesignError> {
        let (n, m) = check_pair(a, b)?;
        let q = b.qr().compute_Q();
        // M = [Q2ᵀ; Q1ᵀ]: the last n − m columns of Q (orthogonal to range B) first.
        let mut t = Mat::<f64>::zeros(n, n);
        for i in 0..n - m {
            for j in 0..n {
                t[(i, j)] = q[(j, m + i)];
            }
        }
        for i in 0..m {
            for j in 0..n {
                t[(n - m + i, j)] = q[(j, i)];
            }
        }
        let t_inv = t.transpose().to_owned();
        Self::build(a, b, t, t_inv)
    }

    /// Accepts a user-given M, checking that it is nonsingular and that `MB = [0; B2]` with B2
    /// nonsingular.
    ///
    /// # Errors
    /// Dimension and finiteness errors; [`DesignError::Singular`] for a singular M or B2;
    /// [`DesignError::NotRegularForm`] when the top `n − m` rows of `MB` do not vanish;
    /// [`DesignError::NonFinite`] naming `M A M⁻¹` or `M B` when they overflow.
    pub fn with_transform(
        a: MatRef<'_, f64>,
        b: MatRef<'_, f64>,
        m: MatRef<'_, f64>,
        options: &RegularFormOptions,
    ) -> Result<Self, DesignError> {
        let (n, n_in) = check_pair(a, b)?;
        check_shape("M", m, n, n)?;
        check_finite("M", m)?;
        let tol = options.zero_tolerance;
        if !(tol.is_finite() && tol >= 0.0) {
            return Err(DesignError::InvalidOption {
                name: "zero_tolerance",
                requirement: "finite and non-negative",
                value: tol,
            });
        }
        let m_inv = inverse("M", m, MIN_RCOND)?;
        let mb = m * b;
        let scale = frobenius(m) * frobenius(b);
        let mut largest = 0.0_f64;
        for j in 0..n_in {
            for i in 0..n - n_in {
                largest = largest.max(mb[(i, j)].abs());
            }
        }
        if largest > tol * scale {
            return Err(DesignError::NotRegularForm {
                n_zero_rows: n - n_in,
                largest,
                tolerance: tol * scale,
            });
        }
        Self::build(a, b, m.to_owned(), m_inv)
    }

    fn build(
        a: MatRef<'_, f64>,
        b: MatRef<'_, f64>,
        m: Mat<f64>,
        m_inv: Mat<f64>,
    ) -> Result<Self, DesignError> {
        let n = a.nrows();
        let n_in = b.ncols();
        let a_bar = &m * a * &m_inv;
        // Finite A, B and M can still overflow here (entries near f64::MAX).
        check_finite("M A M⁻¹", a_bar.as_ref())?;
        let mb = &m * b;
        check_finite("M B", mb.as_ref())?;
        let b2 = mb.as_ref().submatrix(n - n_in, 0, n_in, n_in).to_owned();
        // B2 must be invertible (guaranteed by rank(B) = m and M nonsingular, checked anyway).
        inverse("B2", b2.as_ref(), MIN_RCOND)?;
        Ok(Self {
            m,
            m_inv,
            a_bar,
            b2,
            n_inputs: n_in,
        })
    }

    /// The transformation M of eq (8), `Y = M X`.
    pub fn transform(&self) -> MatRef<'_, f64> {
        self.m.as_ref()
    }
    /// M⁻¹.
    pub fn inverse_transform(&self) -> MatRef<'_, f64> {
        self.m_inv.as_ref()
    }
    /// `M A M⁻¹` (eq 10).
    pub fn a_transformed(&self) -> MatRef<'_, f64> {
        self.a_bar.as_ref()
    }
    /// A11, (n − m)×(n − m).
    pub fn a11(&self) -> MatRef<'_, f64> {
        let k = self.n_reduced();
        self.a_bar.as_ref().submatrix(0, 0, k, k)
    }
    /// A12, (n − m)×m.
    pub fn a12(&self) -> MatRef<'_, f64> {
        let k = self.n_reduced();
        self.a_bar.as_ref().submatrix(0, k, k, self.n_inputs)
    }
    /// A21, m×(n − m).
    pub fn a21(&self) -> MatRef<'_, f64> {
        let k = self.n_reduced();
        self.a_bar.as_ref().submatrix(k, 0, self.n_inputs, k)
    }
    /// A22, m×m.
    pub fn a22(&self) -> MatRef<'_, f64> {
        let k = self.n_reduced();
        self.a_bar
            .as_ref()
            .submatrix(k, k, self.n_inputs, self.n_inputs)
    }
    /// B2 of eq (9), m×m, nonsingular.
    pub fn b2(&self) -> MatRef<'_, f64> {
        self.b2.as_ref()
    }
    /// Number of inputs m.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }
    /// Dimension n − m of the sliding subsystem Y1.
    pub fn n_reduced(&self) -> usize {
        self.m.nrows() - self.n_inputs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dense::{eigenvalues, from_rows, relative_spectrum_distance};

    fn mat(rows: &[&[f64]]) -> Mat<f64> {
        from_rows("test", rows).unwrap()
    }

    #[test]
    fn qr_form_has_zero_top_rows_and_same_spectrum() {
        let a = mat(&[
            &[1.0, 2.0, 0.0, -1.0],
            &[0.5, -1.0, 3.0, 0.0],
            &[0.0, 1.0, -2.0, 1.0],
            &[2.0, 0.0, 1.0, -3.0],
        ]);
        let b = mat(&[&[1.0, 0.0], &[2.0, 1.0], &[0.0, 1.0], &[1.0, -1.0]]);
        let rf = RegularForm::from_qr(a.as_ref(), b.as_ref()).unwrap();
        let mb = rf.transform() * b.as_ref();
        for i in 0..2 {
            for j in 0..2 {
                assert!(mb[(i, j)].abs() < 1e-14, "MB[{i},{j}] = {}", mb[(i, j)]);
            }
        }
        let e1 = eigenvalues(a.as_ref()).unwrap();
        let e2 = eigenvalues(rf.a_transformed()).unwrap();
        assert!(relative_spectrum_distance(&e2, &e1) < 1e-13);
        // M is orthogonal: M⁻¹ = Mᵀ.
        let err =
            (rf.transform() * rf.transform().transpose() - Mat::<f64>::identity(4, 4)).norm_l2();
        assert!(err < 1e-14);
    }

    #[test]
    fn user_transform_is_checked() {
        let a = mat(&[&[0.0, 1.0], &[-2.0, -3.0]]);
        let b = mat(&[&[0.0], &[1.0]]);
        let good = Mat::<f64>::identity(2, 2);
        let rf = RegularForm::with_transform(
            a.as_ref(),
            b.as_ref(),
            good.as_ref(),
            &RegularFormOptions::default(),
        )
        .unwrap();
        assert_eq!(rf.b2()[(0, 0)], 1.0);
        assert_eq!(rf.a12()[(0, 0)], 1.0);
        let swap = mat(&[&[0.0, 1.0], &[1.0, 0.0]]);
        assert!(matches!(
            RegularForm::with_transform(
                a.as_ref(),
                b.as_ref(),
                swap.as_ref(),
                &RegularFormOptions::default()
            ),
            Err(DesignError::NotRegularForm { n_zero_rows: 1, .. })
        ));
        let singular = mat(&[&[1.0, 0.0], &[1.0, 0.0]]);
        assert!(matches!(
            RegularForm::with_transform(
                a.as_ref(),
                b.as_ref(),
                singular.as_ref(),
                &RegularFormOptions::default()
            ),
            Err(DesignError::Singular { what: "M", .. })
        ));
        assert!(matches!(
            RegularForm::with_transform(
                a.as_ref(),
                b.as_ref(),
                good.as_ref(),
                &RegularFormOptions {
                    zero_tolerance: f64::NAN,
                    ..Default::default()
                }
            ),
            Err(DesignError::InvalidOption { .. })
        ));
    }

    #[test]
    fn rank_deficient_b_is_refused() {
        let a = Mat::<f64>::identity(3, 3);
        let b = mat(&[&[1.0, 2.0], &[1.0, 2.0], &[0.0, 0.0]]);
        assert!(matches!(
            RegularForm::from_qr(a.as_ref(), b.as_ref()),
            Err(DesignError::RankDeficient {
                rank: 1,
                n_cols: 2,
                ..
            })
        ));
        let wide = Mat::<f64>::zeros(1, 2);
        assert!(matches!(
            RegularForm::from_qr(Mat::<f64>::identity(1, 1).as_ref(), wide.as_ref()),
            Err(DesignError::RankDeficient { .. })
        ));
        assert!(matches!(
            RegularForm::from_qr(a.as_ref(), Mat::<f64>::zeros(3, 0).as_ref()),
            Err(DesignError::Empty { what: "B" })
        ));
    }
}
