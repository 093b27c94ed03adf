//! The Schur-method solver of the CARE: checks, scaling, the ordered Schur form of the
//! Hamiltonian, `X = U2 U1⁻¹`, Newton refinement and the figures of the result (Laub, IEEE TAC
//! 24(6), 1979; see the module docs of [`crate::riccati`]).

use faer::{Mat, MatRef};
use num_complex::Complex64;

use super::CareOptions;
use super::balance::{balanced_eigenvalues, scale};
use super::doubling::doubling;
use super::input::check;
use super::refine::{closed_loop_schur, condition, newton, residual, symmetrise};
use super::schur::{complex_schur, reorder};
use crate::DesignError;
use crate::controllability::uncontrollable_modes;

/// The stabilising solution X of a CARE and the figures that say how good it is.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    x: Mat<f64>,
    gain: Mat<f64>,
    closed_loop_poles: Vec<Complex64>,
    relative_residual: f64,
    schur_relative_residual: f64,
    refinement_steps: usize,
    condition_estimate: f64,
    inverse_separation: f64,
    basis_rcond: f64,
    method: CareMethod,
}

/// Which method gave the first solution of a [`CareSolution`] (before refinement).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CareMethod {
    /// The structure-preserving doubling algorithm on the scaled equation, accepted after its
    /// checks (the fast path).
    Doubling,
    /// The ordered Schur form of the scaled Hamiltonian (Laub's method), used when the
    /// doubling iteration is not accepted.
    Schur,
}

impl CareSolution {
    /// The method that gave the first solution.
    pub fn method(&self) -> CareMethod {
        self.method
    }
    /// The stabilising solution X (n×n, symmetric positive semidefinite).
    pub fn x(&self) -> MatRef<'_, f64> {
        self.x.as_ref()
    }
    /// `K = R⁻¹ Bᵀ X` (m×n), the gain of `u = −K x`.
    pub fn gain(&self) -> MatRef<'_, f64> {
        self.gain.as_ref()
    }
    /// The eigenvalues of `A − B R⁻¹ Bᵀ X`, recomputed from that matrix (after an exact
    /// diagonal balancing), sorted; all in the open left half-plane.
    pub fn closed_loop_poles(&self) -> &[Complex64] {
        &self.closed_loop_poles
    }
    /// `‖AᵀX + XA − XGX + Q‖_F / (‖AᵀX‖_F + ‖XA‖_F + ‖XGX‖_F + ‖Q‖_F)`, `G = B R⁻¹ Bᵀ`.
    pub fn relative_residual(&self) -> f64 {
        self.relative_residual
    }
    /// The relative residual of the first solution (doubling or Schur, see
    /// [`CareSolution::method`]), before refinement.
    pub fn schur_relative_residual(&self) -> f64 {
        self.schur_relative_residual
    }
    /// Newton steps kept (each lowered the residual).
    pub fn refinement_steps(&self) -> usize {
        self.refinement_steps
    }
    /// Estimate of the first-order relative condition number of X: a relative perturbation ε
    /// of A, G and Q moves X by about `κ ε` relatively.
    pub fn condition_estimate(&self) -> f64 {
        self.condition_estimate
    }
    /// Estimate of `‖Ω⁻¹‖` for `Ω(Z) = A_cᵀ Z + Z A_c`, `A_c = A − G X` (the reciprocal of
    /// the separation of `A_cᵀ` and `−A_c`).
    pub fn inverse_separation(&self) -> f64 {
        self.inverse_separation
    }
    /// Reciprocal 2-norm condition number of U1 in the scaled problem; small values mean a
    /// stabilising solution of large norm or a nearly unstabilisable pair.
    pub fn basis_rcond(&self) -> f64 {
        self.basis_rcond
    }
}

/// Solves `Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0` for its stabilising solution.
///
/// The doubling algorithm is tried first and its result kept only when it passes the Schur
/// method's tests (see [`CareMethod`]); the Schur method otherwise decides, so the errors
/// below are those of the Schur method.
///
/// # Errors
/// Dimension and finiteness errors on A (n×n, n ≥ 1), B (n×m, m ≥ 1), Q (n×n) and R (m×m);
/// [`DesignError::InvalidOption`] for a bad tolerance; [`DesignError::NotSymmetric`] for Q or
/// R; [`DesignError::NotPositiveSemidefinite`] for Q; [`DesignError::NotPositiveDefinite`]
/// for R; [`DesignError::Unstabilisable`] when an uncontrollable mode of (A, B) has
/// `Re λ ≥ 0`; [`DesignError::ImaginaryAxisEigenvalue`] when the Hamiltonian has an eigenvalue
/// on (or within the tolerance of) the imaginary axis; [`DesignError::HamiltonianSplit`] when
/// rounding breaks the symmetry of the computed Hamiltonian spectrum (seen without balancing); [`DesignError::Singular`] (`"U1"`)
/// and [`DesignError::NoStabilisingSolution`] if the computed subspace does not give a
/// stabilising X (no finite input passing the earlier checks is known to reach them).
pub fn solve_care(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    options: &CareOptions,
) -> Result<CareSolution, DesignError> {
    let checked = check(a, b, q, r, options)?;
    let n = checked.n;
    let g = checked.g;
    if let Some(mode) = uncontrollable_modes(a, b, &options.rank)?
        .into_iter()
        .filter(|l| l.re >= 0.0)
        .max_by(|x, y| x.re.total_cmp(&y.re))
    {
        return Err(DesignError::Unstabilisable { mode });
    }
    let scaled = scale(a, g.as_ref(), q, options.balance);
    let h = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => scaled.a[(i, j)],
        (true, false) => -scaled.g[(i, j - n)],
        (false, true) => -scaled.q[(i - n, j)],
        (false, false) => -scaled.a[(j - n, i - n)],
    });
    let tolerance = options.imaginary_axis_tolerance * h.norm_l2();
    let input = Input {
        a,
        b,
        q,
        g: g.as_ref(),
        r_inv_bt: checked.r_inv_bt.as_ref(),
        options,
    };
    if let Some(x_hat) = doubling(scaled.a.as_ref(), scaled.g.as_ref(), scaled.q.as_ref()) {
        // Accepted only if the Schur method would accept it too: no closed-loop pole within
        // the imaginary-axis tolerance (the Hamiltonian's spectrum is ±λ(A − G X)), a basis
        // [I; X̂] of the stable subspace that is not singular to working precision, and a
        // stable closed loop after refinement. Otherwise the Schur method decides.
        let basis_rcond = graph_basis_rcond(x_hat.as_ref())?;
        if basis_rcond > f64::EPSILON {
            let x0 = symmetrise(scaled.unscale(x_hat.as_ref()).as_ref());
            if crate::dense::check_finite("X", x0.as_ref()).is_ok() {
                if let Ok(solution) = finish(&input, x0, basis_rcond, CareMethod::Doubling) {
                    let near_axis = solution
                        .closed_loop_poles
                        .iter()
                        .any(|l| l.re.abs() <= tolerance);
                    if !near_axis {
                        return Ok(solution);
                    }
                }
            }
        }
    }
    let mut schur = complex_schur(h.as_ref())?;
    if let Some(eigenvalue) = schur
        .eigenvalues()
        .into_iter()
        .filter(|l| l.re.abs() <= tolerance)
        .min_by(|x, y| x.re.abs().total_cmp(&y.re.abs()))
    {
        return Err(DesignError::ImaginaryAxisEigenvalue {
            eigenvalue,
            tolerance,
        });
    }
    let stable = reorder(&mut schur, |l| l.re < 0.0);
    if stable != n {
        return Err(DesignError::HamiltonianSplit {
            stable,
            n_states: n,
        });
    }
    let z = &schur.z;
    let u1 = z.as_ref().submatrix(0, 0, n, n);
    let u2 = z.as_ref().submatrix(n, 0, n, n);
    let sigma = u1
        .singular_values()
        .map_err(|_| DesignError::NoConvergence {
            what: "singular value decomposition",
        })?;
    let s_max = sigma.iter().copied().fold(0.0_f64, f64::max);
    let s_min = sigma.iter().copied().fold(f64::INFINITY, f64::min);
    let basis_rcond = if s_max > 0.0 { s_min / s_max } else { 0.0 };
    if basis_rcond.is_nan() || basis_rcond <= f64::EPSILON {
        return Err(DesignError::Singular {
            what: "U1",
            rcond: basis_rcond,
        });
    }
    // X U1 = U2 with X Hermitian: U1ᴴ X = U2ᴴ.
    use faer::linalg::solvers::Solve;
    let x_c = u1.adjoint().partial_piv_lu().solve(u2.adjoint().to_owned());
    let x_hat = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (x_c[(i, j)].re + x_c[(j, i)].re));
    let x0 = symmetrise(scaled.unscale(x_hat.as_ref()).as_ref());
    crate::dense::check_finite("X", x0.as_ref())?;
    finish(&input, x0, basis_rcond, CareMethod::Schur)
}

/// The data the two methods share.
struct Input<'a> {
    a: MatRef<'a, f64>,
    b: MatRef<'a, f64>,
    q: MatRef<'a, f64>,
    g: MatRef<'a, f64>,
    r_inv_bt: MatRef<'a, f64>,
    options: &'a CareOptions,
}

/// Refinement, gain, closed-loop poles and figures of a first solution `x0`.
fn finish(
    input: &Input<'_>,
    x0: Mat<f64>,
    basis_rcond: f64,
    method: CareMethod,
) -> Result<CareSolution, DesignError> {
    let (a, g, q) = (input.a, input.g, input.q);
    let (_, schur_relative_residual) = residual(a, g, q, x0.as_ref());
    let refined = newton(a, g, q, x0, input.options.refinement_steps)?;
    let x = refined.x;
    let gain = input.r_inv_bt * &x;
    let closed = a - input.b * &gain;
    let closed_loop_poles = balanced_eigenvalues(closed.as_ref())?;
    if let Some(worst) = closed_loop_poles
        .iter()
        .map(|l| l.re)
        .max_by(f64::total_cmp)
        .filter(|re| *re >= 0.0)
    {
        return Err(DesignError::NoStabilisingSolution {
            max_real_part: worst,
        });
    }
    // The Schur form of the final closed loop, if the refinement left one, serves the
    // condition estimate.
    let schur = match refined.schur {
        Some(s) => s,
        None => closed_loop_schur(a, g, x.as_ref())?,
    };
    let (inverse_separation, condition_estimate) = condition(&schur, a, g, q, x.as_ref())?;
    Ok(CareSolution {
        x,
        gain,
        closed_loop_poles,
        relative_residual: refined.relative_residual,
        schur_relative_residual,
        refinement_steps: refined.kept,
        condition_estimate,
        inverse_separation,
        basis_rcond,
        method,
    })
}

/// Reciprocal 2-norm condition number of U1 for the orthonormal basis `[U1; U2]` of the
/// graph of X̂ (symmetric): `U1 = (I + X̂²)^{-1/2}` up to an orthogonal factor, so its singular
/// values are `1/√(1 + μ²)` over the eigenvalues μ of X̂, the figure the Schur method reports.
fn graph_basis_rcond(x_hat: MatRef<'_, f64>) -> Result<f64, DesignError> {
    let mu = x_hat
        .self_adjoint_eigenvalues(faer::Side::Lower)
        .map_err(|_| DesignError::NoConvergence {
            what: "symmetric eigenvalue decomposition",
        })?;
    let max = mu.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let min = mu.iter().fold(f64::INFINITY, |m, x| m.min(x.abs()));
    Ok(((1.0 + min * min) / (1.0 + max * max)).sqrt())
}
