//! The validated continuous-time state-space model `ẋ = A x + B u`, `y = C x + D u`.
//!
//! A [`StateSpace`] is built once, checked (finite entries, consistent dimensions), and then
//! immutable: every algorithm of the crate may rely on those invariants.

use faer::{Mat, MatRef};
use nalgebra::DMatrix;

use crate::DesignError;
use crate::dense::{check_finite, check_shape, check_square, from_nalgebra, to_nalgebra};

/// A linear time-invariant model (A, B, C, D) with real, finite entries and consistent
/// dimensions: A is n×n, B n×m, C p×n, D p×m.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    a: Mat<f64>,
    b: Mat<f64>,
    c: Mat<f64>,
    d: Mat<f64>,
}

impl StateSpace {
    /// Validates and builds the model.
    ///
    /// # Errors
    /// [`DesignError::NotSquare`], [`DesignError::DimensionMismatch`] or
    /// [`DesignError::NonFinite`] naming the matrix at fault; [`DesignError::Empty`] when A has
    /// no states.
    pub fn new(a: Mat<f64>, b: Mat<f64>, c: Mat<f64>, d: Mat<f64>) -> Result<Self, DesignError> {
        let n = check_square("A", a.as_ref())?;
        if n == 0 {
            return Err(DesignError::Empty { what: "A" });
        }
        let m = b.ncols();
        let p = c.nrows();
        check_shape("B", b.as_ref(), n, m)?;
        check_shape("C", c.as_ref(), p, n)?;
        check_shape("D", d.as_ref(), p, m)?;
        check_finite("A", a.as_ref())?;
        check_finite("B", b.as_ref())?;
        check_finite("C", c.as_ref())?;
        check_finite("D", d.as_ref())?;
        Ok(Self { a, b, c, d })
    }

    /// A model whose output is the full state: C = I, D = 0.
    ///
    /// # Errors
    /// As [`StateSpace::new`].
    pub fn from_pair(a: Mat<f64>, b: Mat<f64>) -> Result<Self, DesignError> {
        let n = a.nrows();
        let m = b.ncols();
        Self::new(a, b, Mat::identity(n, n), Mat::zeros(n, m))
    }

    /// A model with a zero feedthrough D.
    ///
    /// # Errors
    /// As [`StateSpace::new`].
    pub fn strictly_proper(a: Mat<f64>, b: Mat<f64>, c: Mat<f64>) -> Result<Self, DesignError> {
        let (p, m) = (c.nrows(), b.ncols());
        Self::new(a, b, c, Mat::zeros(p, m))
    }

    /// Builds the model from nalgebra matrices.
    ///
    /// # Errors
    /// As [`StateSpace::new`].
    pub fn from_nalgebra(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        c: &DMatrix<f64>,
        d: &DMatrix<f64>,
    ) -> Result<Self, DesignError> {
        Self::new(
            from_nalgebra("A", a)?,
            from_nalgebra("B", b)?,
            from_nalgebra("C", c)?,
            from_nalgebra("D", d)?,
        )
    }

    /// The four matrices as nalgebra matrices (A, B, C, D).
    pub fn to_nalgebra(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        (
            to_nalgebra(self.a.as_ref()),
            to_nalgebra(self.b.as_ref()),
            to_nalgebra(self.c.as_ref()),
            to_nalgebra(self.d.as_ref()),
        )
    }

    /// The state matrix A (n×n).
    pub fn a(&self) -> MatRef<'_, f64> {
        self.a.as_ref()
    }

    /// The input matrix B (n×m).
    pub fn b(&self) -> MatRef<'_, f64> {
        self.b.as_ref()
    }

    /// The output matrix C (p×n).
    pub fn c(&self) -> MatRef<'_, f64> {
        self.c.as_ref()
    }

    /// The feedthrough matrix D (p×m).
    pub fn d(&self) -> MatRef<'_, f64> {
        self.d.as_ref()
    }

    /// Checks that the model is strictly proper (D = 0), as methods built on `y = Cx` need.
    ///
    /// # Errors
    /// [`DesignError::NonzeroFeedthrough`] naming `what` (the method that needs D = 0) and the
    /// first nonzero entry of D in column-major order.
    pub fn require_strictly_proper(&self, what: &'static str) -> Result<(), DesignError> {
        for col in 0..self.d.ncols() {
            for row in 0..self.d.nrows() {
                let value = self.d[(row, col)];
                if value != 0.0 {
                    return Err(DesignError::NonzeroFeedthrough {
                        what,
                        row,
                        col,
                        value,
                    });
                }
            }
        }
        Ok(())
    }

    /// Number of states n.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inputs m.
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }

    /// Number of outputs p.
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }

    /// The same model with C and D replaced (a new choice of measured outputs).
    ///
    /// # Errors
    /// As [`StateSpace::new`].
    pub fn with_output(&self, c: Mat<f64>, d: Mat<f64>) -> Result<Self, DesignError> {
        Self::new(self.a.clone(), self.b.clone(), c, d)
    }

    /// The dual model (Aᵀ, Cᵀ, Bᵀ, Dᵀ): observability of `self` is controllability of the dual.
    pub fn dual(&self) -> Self {
        Self {
            a: self.a.transpose().to_owned(),
            b: self.c.transpose().to_owned(),
            c: self.b.transpose().to_owned(),
            d: self.d.transpose().to_owned(),
        }
    }

    /// Eigenvalues of A, sorted by real part then imaginary part.
    ///
    /// # Errors
    /// [`DesignError::NoConvergence`] if the eigenvalue iteration fails.
    pub fn poles(&self) -> Result<Vec<num_complex::Complex64>, DesignError> {
        crate::dense::eigenvalues(self.a.as_ref())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dense::from_rows;

    fn mat(rows: &[&[f64]]) -> Mat<f64> {
        from_rows("test", rows).unwrap()
    }

    #[test]
    fn rejects_inconsistent_dimensions() {
        let a = mat(&[&[0.0, 1.0], &[0.0, 0.0]]);
        let b = mat(&[&[0.0], &[1.0], &[2.0]]);
        let err = StateSpace::from_pair(a, b).unwrap_err();
        assert!(matches!(
            err,
            DesignError::DimensionMismatch {
                what: "B",
                expected_rows: 2,
                rows: 3,
                ..
            }
        ));
    }

    #[test]
    fn rejects_non_square_a_and_empty_a() {
        let a = mat(&[&[0.0, 1.0]]);
        let b = mat(&[&[0.0]]);
        assert!(matches!(
            StateSpace::from_pair(a, b),
            Err(DesignError::NotSquare { what: "A", .. })
        ));
        assert!(matches!(
            StateSpace::from_pair(Mat::zeros(0, 0), Mat::zeros(0, 1)),
            Err(DesignError::Empty { what: "A" })
        ));
    }

    #[test]
    fn rejects_non_finite_entries() {
        let a = mat(&[&[0.0, 1.0], &[0.0, 0.0]]);
        let mut b = Mat::<f64>::zeros(2, 1);
        b[(1, 0)] = f64::INFINITY;
        assert!(matches!(
            StateSpace::from_pair(a, b),
            Err(DesignError::NonFinite {
                what: "B",
                row: 1,
                col: 0,
                ..
            })
        ));
    }

    #[test]
    fn nalgebra_round_trip_and_dual() {
        let sys = StateSpace::new(
            mat(&[&[0.0, 1.0], &[-2.0, -3.0]]),
            mat(&[&[0.0], &[1.0]]),
            mat(&[&[1.0, 0.0]]),
            mat(&[&[0.5]]),
        )
        .unwrap();
        let (a, b, c, d) = sys.to_nalgebra();
        let back = StateSpace::from_nalgebra(&a, &b, &c, &d).unwrap();
        assert_eq!(back, sys);
        let dual = sys.dual();
        assert_eq!(dual.n_inputs(), 1);
        assert_eq!(dual.b()[(0, 0)], 1.0);
        assert_eq!(dual.a()[(0, 1)], -2.0);
    }
}
