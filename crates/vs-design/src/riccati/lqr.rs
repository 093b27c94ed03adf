//! The infinite-horizon linear-quadratic regulator: the state feedback `u = −K x` minimising
//! `∫ (xᵀ Q x + uᵀ R u) dt` subject to `ẋ = A x + B u`, with `K = R⁻¹ Bᵀ X` and X the
//! stabilising solution of the CARE (Kalman, "Contributions to the theory of optimal control",
//! Bol. Soc. Mat. Mexicana 5, 1960; Anderson and Moore, *Optimal Control: Linear Quadratic
//! Methods*, 1990, ch. 3).

use faer::MatRef;
use num_complex::Complex64;

use super::CareOptions;
use super::care::{CareSolution, solve_care};
use crate::DesignError;

/// An LQ-optimal state-feedback gain with its Riccati solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Lqr {
    care: CareSolution,
}

impl Lqr {
    /// The gain K (m×n) of `u = −K x`.
    pub fn gain(&self) -> MatRef<'_, f64> {
        self.care.gain()
    }
    /// The stabilising CARE solution X; the optimal cost from `x0` is `x0ᵀ X x0`.
    pub fn x(&self) -> MatRef<'_, f64> {
        self.care.x()
    }
    /// The eigenvalues of `A − B K`, recomputed from the closed loop, sorted.
    pub fn closed_loop_poles(&self) -> &[Complex64] {
        self.care.closed_loop_poles()
    }
    /// The relative CARE residual of X.
    pub fn relative_residual(&self) -> f64 {
        self.care.relative_residual()
    }
    /// The Riccati solution with all its figures.
    pub fn care(&self) -> &CareSolution {
        &self.care
    }
}

/// The LQ regulator of (A, B) for the weights Q (n×n, symmetric PSD) and R (m×m, symmetric PD).
///
/// # Errors
/// Those of [`solve_care`].
pub fn lqr(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    options: &CareOptions,
) -> Result<Lqr, DesignError> {
    Ok(Lqr {
        care: solve_care(a, b, q, r, options)?,
    })
}
