//! Scaling of a Riccati equation before its Hamiltonian is decomposed.
//!
//! Two exact (power-of-two) scalings, both undone on the solution:
//!
//! - a symplectic diagonal similarity `diag(D⁻¹, D) H diag(D, D⁻¹)` of the Hamiltonian, i.e. the
//!   change of state coordinates `x = D x̃` (`Ã = D⁻¹ A D`, `G̃ = D⁻¹ G D⁻¹`, `Q̃ = D Q D`,
//!   `X = D⁻¹ X̃ D⁻¹`), with D chosen as in Parlett and Reinsch's balancing (Numer. Math. 13,
//!   1969; LAPACK's `dgebal`), here with the pairing of rows and columns that keeps H
//!   Hamiltonian (Benner, "Symplectic balancing of Hamiltonian matrices", SIAM J. Sci.
//!   Comput. 22(5), 2001);
//! - a scalar `X = α X̂` that equalises `‖α G̃‖` and `‖Q̃ / α‖` (the norm scaling advised by
//!   Petkov, Christov and Konstantinov, *Computational Methods for Linear Control Systems*,
//!   1991).
//!
//! The same Parlett–Reinsch balancing of a plain matrix serves the eigenvalues of a closed
//! loop, which are as badly scaled as the data (faer's eigenvalue routine does not balance).

use faer::{Col, Mat, MatRef};
use num_complex::Complex64;

use crate::DesignError;
use crate::dense::eigenvalues;

/// Sweeps of the balancing loop at most.
const MAX_SWEEPS: usize = 30;

/// The scaled equation and the factors that undo the scaling.
#[derive(Debug, Clone)]
pub(crate) struct Scaled {
    pub(crate) a: Mat<f64>,
    pub(crate) g: Mat<f64>,
    pub(crate) q: Mat<f64>,
    /// The diagonal of D.
    pub(crate) d: Col<f64>,
    /// The scalar α.
    pub(crate) alpha: f64,
}

impl Scaled {
    /// `X = α D⁻¹ X̂ D⁻¹`.
    pub(crate) fn unscale(&self, x_hat: MatRef<'_, f64>) -> Mat<f64> {
        let n = x_hat.nrows();
        Mat::from_fn(n, n, |i, j| {
            self.alpha * x_hat[(i, j)] / (self.d[i] * self.d[j])
        })
    }
}

fn power_of_two(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    2f64.powi(x.log2().round().clamp(-60.0, 60.0) as i32)
}

/// Scales (A, G, Q); `balance = false` keeps D = I (α is always applied).
pub(crate) fn scale(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    balance: bool,
) -> Scaled {
    let n = a.nrows();
    let mut d = Col::<f64>::from_fn(n, |_| 1.0);
    if balance {
        for _ in 0..MAX_SWEEPS {
            let mut changed = false;
            for i in 0..n {
                // Off-diagonal mass of row i and column i of the top half of the scaled H.
                let mut row = 0.0;
                let mut col = 0.0;
                for j in 0..n {
                    if j != i {
                        row += a[(i, j)].abs() * d[j] / d[i];
                        col += a[(j, i)].abs() * d[i] / d[j];
                    }
                    row += g[(i, j)].abs() / (d[i] * d[j]);
                    col += q[(j, i)].abs() * d[i] * d[j];
                }
                if row == 0.0 || col == 0.0 {
                    continue;
                }
                let f = power_of_two((row / col).sqrt());
                if f != 1.0 && row / f + col * f < 0.95 * (row + col) {
                    d[i] *= f;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }
    let a_s = Mat::from_fn(n, n, |i, j| a[(i, j)] * d[j] / d[i]);
    let g_s = Mat::from_fn(n, n, |i, j| g[(i, j)] / (d[i] * d[j]));
    let q_s = Mat::from_fn(n, n, |i, j| q[(i, j)] * d[i] * d[j]);
    let (ng, nq) = (g_s.norm_l2(), q_s.norm_l2());
    let alpha = if ng > 0.0 && nq > 0.0 {
        power_of_two((nq / ng).sqrt())
    } else {
        1.0
    };
    Scaled {
        a: a_s,
        g: Mat::from_fn(n, n, |i, j| g_s[(i, j)] * alpha),
        q: Mat::from_fn(n, n, |i, j| q_s[(i, j)] / alpha),
        d,
        alpha,
    }
}

/// Eigenvalues of a real square matrix after an exact diagonal balancing `D⁻¹ M D`
/// (Parlett and Reinsch), sorted as [`crate::dense::eigenvalues`] sorts them.
pub(crate) fn balanced_eigenvalues(m: MatRef<'_, f64>) -> Result<Vec<Complex64>, DesignError> {
    let n = m.nrows();
    let mut d = Col::<f64>::from_fn(n, |_| 1.0);
    for _ in 0..MAX_SWEEPS {
        let mut changed = false;
        for i in 0..n {
            let mut row = 0.0;
            let mut col = 0.0;
            for j in 0..n {
                if j != i {
                    row += m[(i, j)].abs() * d[j] / d[i];
                    col += m[(j, i)].abs() * d[i] / d[j];
                }
            }
            if row == 0.0 || col == 0.0 {
                continue;
            }
            let f = power_of_two((row / col).sqrt());
            if f != 1.0 && row / f + col * f < 0.95 * (row + col) {
                d[i] *= f;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let balanced = Mat::from_fn(n, n, |i, j| m[(i, j)] * d[j] / d[i]);
    eigenvalues(balanced.as_ref())
}
