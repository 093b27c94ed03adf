//! The state transformation of paper B's section III that makes the output part of the
//! state: `z = T x = [x1; y]` with `T = [N; C]`, where the rows of N complete those of C to a
//! basis. In these coordinates
//!
//! ```text
//! ẋ1 = A11 x1 + A12 y + B1 u,
//! ẏ  = A21 x1 + A22 y + B2 u,      B2 = C B,
//! ```
//!
//! with `T A T⁻¹ = [A11 A12; A21 A22]` and `T B = [B1; B2]`. The default N is an orthonormal
//! basis of the rows orthogonal to those of C; a user may give N instead (for the 747, the
//! states β, p, φ that C = e₂ᵀ leaves out), so that x1 keeps a physical meaning.

use faer::{Mat, MatRef};
use vs_design::dense::inverse;
use vs_design::{DesignError, StateSpace};

use super::plant_check::{PlantCheck, check_output_zeroing_plant};
use crate::ControlError;

/// Reciprocal condition of `[N; C]` below which it counts as singular.
const MIN_RCOND_T: f64 = 1e-10;

/// The plant in the coordinates `[x1; y]`, with the transformation and the check of
/// Assumption 2.1.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputCoordinates {
    transform: Mat<f64>,
    inverse_transform: Mat<f64>,
    a11: Mat<f64>,
    a12: Mat<f64>,
    a21: Mat<f64>,
    a22: Mat<f64>,
    b1: Mat<f64>,
    b2: Mat<f64>,
    check: PlantCheck,
}

impl OutputCoordinates {
    /// The coordinates with N an orthonormal basis of the complement of C's rows.
    ///
    /// # Errors
    /// The errors of [`check_output_zeroing_plant`]; [`ControlError::Design`] if the SVD fails.
    pub fn new(sys: &StateSpace) -> Result<Self, ControlError> {
        // Checked first: it refuses more outputs than states (CB is then singular) before
        // n − m is formed.
        check_output_zeroing_plant(sys)?;
        let c = sys.c();
        let (m, n) = (c.nrows(), c.ncols());
        let svd = c.svd().map_err(|_| DesignError::NoConvergence {
            what: "singular value decomposition of C",
        })?;
        let v = svd.V();
        let complement = Mat::from_fn(n - m, n, |i, j| v[(j, m + i)]);
        Self::with_complement(sys, complement.as_ref())
    }

    /// The coordinates with a given complement N ((n − m) × n).
    ///
    /// # Errors
    /// The errors of [`check_output_zeroing_plant`]; [`ControlError::Design`] for an N of the wrong
    /// shape or with a non-finite entry; [`ControlError::SingularTransformation`] when
    /// `[N; C]` is singular.
    pub fn with_complement(
        sys: &StateSpace,
        complement: MatRef<'_, f64>,
    ) -> Result<Self, ControlError> {
        let check = check_output_zeroing_plant(sys)?;
        let (n, m) = (sys.n_states(), sys.n_inputs());
        let k = n - m;
        if complement.nrows() != k || complement.ncols() != n {
            return Err(DesignError::DimensionMismatch {
                what: "N",
                expected_rows: k,
                expected_cols: n,
                rows: complement.nrows(),
                cols: complement.ncols(),
            }
            .into());
        }
        vs_design::dense::check_finite("N", complement)?;
        let c = sys.c();
        let transform = Mat::from_fn(n, n, |i, j| {
            if i < k {
                complement[(i, j)]
            } else {
                c[(i - k, j)]
            }
        });
        let inverse_transform = match inverse("[N; C]", transform.as_ref(), MIN_RCOND_T) {
            Ok(t) => t,
            Err(DesignError::Singular { rcond, .. }) => {
                return Err(ControlError::SingularTransformation { rcond });
            }
            Err(e) => return Err(e.into()),
        };
        let a_t = &transform * sys.a() * &inverse_transform;
        let b_t = &transform * sys.b();
        let block = |r0: usize, c0: usize, r: usize, cc: usize, mat: &Mat<f64>| {
            mat.as_ref().submatrix(r0, c0, r, cc).to_owned()
        };
        Ok(Self {
            a11: block(0, 0, k, k, &a_t),
            a12: block(0, k, k, m, &a_t),
            a21: block(k, 0, m, k, &a_t),
            a22: block(k, k, m, m, &a_t),
            b1: block(0, 0, k, m, &b_t),
            b2: block(k, 0, m, m, &b_t),
            transform,
            inverse_transform,
            check,
        })
    }

    /// T = [N; C].
    pub fn transform(&self) -> MatRef<'_, f64> {
        self.transform.as_ref()
    }
    /// T⁻¹.
    pub fn inverse_transform(&self) -> MatRef<'_, f64> {
        self.inverse_transform.as_ref()
    }
    /// A11 ((n − m) × (n − m)).
    pub fn a11(&self) -> MatRef<'_, f64> {
        self.a11.as_ref()
    }
    /// A12 ((n − m) × m).
    pub fn a12(&self) -> MatRef<'_, f64> {
        self.a12.as_ref()
    }
    /// A21 (m × (n − m)).
    pub fn a21(&self) -> MatRef<'_, f64> {
        self.a21.as_ref()
    }
    /// A22 (m × m).
    pub fn a22(&self) -> MatRef<'_, f64> {
        self.a22.as_ref()
    }
    /// B1 ((n − m) × m).
    pub fn b1(&self) -> MatRef<'_, f64> {
        self.b1.as_ref()
    }
    /// B2 = C B (m × m, nonsingular).
    pub fn b2(&self) -> MatRef<'_, f64> {
        self.b2.as_ref()
    }
    /// n − m, the dimension of x1 and of the observer.
    pub fn n_reduced(&self) -> usize {
        self.a11.nrows()
    }
    /// m, the number of inputs and outputs.
    pub fn n_outputs(&self) -> usize {
        self.b2.nrows()
    }
    /// The result of the Assumption 2.1 check.
    pub fn plant_check(&self) -> &PlantCheck {
        &self.check
    }

    /// The sliding (zero) dynamics on `y = 0` with the equivalent control
    /// `u_eq = −B2⁻¹ (A21 x1 + A22 y)`: `ẋ1 = A_s x1 + B_s y`, with
    /// `A_s = A11 − B1 B2⁻¹ A21` and `B_s = A12 − B1 B2⁻¹ A22`, the matrices of bound (7).
    ///
    /// # Errors
    /// [`ControlError::Design`] if B2 is numerically singular (excluded by the check).
    pub fn zero_dynamics(&self) -> Result<(Mat<f64>, Mat<f64>), ControlError> {
        let b2_inv = inverse("B2", self.b2.as_ref(), super::plant_check::MIN_RCOND_CB)?;
        let g = &self.b1 * &b2_inv;
        Ok((&self.a11 - &g * &self.a21, &self.a12 - &g * &self.a22))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vs_design::dense::{eigenvalues, from_rows};

    fn plant() -> StateSpace {
        StateSpace::strictly_proper(
            from_rows(
                "A",
                &[&[-1.0, 2.0, 0.0], &[0.5, -3.0, 1.0], &[0.0, 1.0, -2.0]],
            )
            .unwrap(),
            from_rows("B", &[&[0.0], &[1.0], &[0.5]]).unwrap(),
            from_rows("C", &[&[0.0, 1.0, 1.0]]).unwrap(),
        )
        .unwrap()
    }

    #[test]
    fn similarity_keeps_the_spectrum_and_the_zeros() {
        let sys = plant();
        let coords = OutputCoordinates::new(&sys).unwrap();
        let k = coords.n_reduced();
        let mut a_t = Mat::<f64>::zeros(3, 3);
        a_t.as_mut()
            .submatrix_mut(0, 0, k, k)
            .copy_from(coords.a11());
        a_t.as_mut()
            .submatrix_mut(0, k, k, 1)
            .copy_from(coords.a12());
        a_t.as_mut()
            .submatrix_mut(k, 0, 1, k)
            .copy_from(coords.a21());
        a_t.as_mut()
            .submatrix_mut(k, k, 1, 1)
            .copy_from(coords.a22());
        let original = eigenvalues(sys.a()).unwrap();
        let transformed = eigenvalues(a_t.as_ref()).unwrap();
        for (a, b) in original.iter().zip(&transformed) {
            assert!((a - b).norm() < 1e-10);
        }
        // B2 = C B = 1.5, and the zero dynamics carry the invariant zeros.
        assert!((coords.b2()[(0, 0)] - 1.5).abs() < 1e-14);
        let (a_s, _) = coords.zero_dynamics().unwrap();
        let zd = eigenvalues(a_s.as_ref()).unwrap();
        for (a, b) in zd.iter().zip(&coords.plant_check().invariant_zeros) {
            assert!((a - b).norm() < 1e-8);
        }
    }

    #[test]
    fn refuses_a_singular_complement() {
        let sys = plant();
        let n = from_rows("N", &[&[0.0, 1.0, 1.0], &[0.0, 2.0, 2.0]]).unwrap();
        assert!(matches!(
            OutputCoordinates::with_complement(&sys, n.as_ref()),
            Err(ControlError::SingularTransformation { .. })
        ));
    }
}
