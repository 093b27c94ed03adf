//! The structure-preserving doubling algorithm (SDA) for the stabilising solution of a CARE
//! (Chu, Fan and Lin, "A structure-preserving doubling algorithm for continuous-time algebraic
//! Riccati equations", Linear Algebra Appl. 396, 2005): the fast path of [`super::solve_care`].
//!
//! A Cayley transform with a shift γ > 0 maps the Hamiltonian pencil to a symplectic pencil in
//! standard form, `M = [E₀ 0; −H₀ I]`, `L = [I G₀; 0 E₀ᵀ]`, with (`A_γ = A − γI`,
//! `W = A_γᵀ + Q A_γ⁻¹ G`)
//!
//! ```text
//! E₀ = I + 2γ W⁻ᵀ,   G₀ = 2γ A_γ⁻¹ G W⁻¹,   H₀ = 2γ W⁻¹ Q A_γ⁻¹,
//! ```
//!
//! and the doubling step, with `K = I + G_k H_k`,
//!
//! ```text
//! E_{k+1} = E_k K⁻¹ E_k,   G_{k+1} = G_k + E_k K⁻¹ G_k E_kᵀ,   H_{k+1} = H_k + E_kᵀ H_k K⁻¹ E_k,
//! ```
//!
//! squares the Cayley transform `(S + γI)(S − γI)⁻¹` of the closed loop `S = A − G X` at each
//! step, so that `H_k → X` quadratically when the Hamiltonian has no eigenvalue on the
//! imaginary axis (derivation in `docs/derivations/riccati-doubling.md`). Everything is n×n:
//! one LU factorisation and a few products per step, where the Schur method decomposes the
//! 2n×2n Hamiltonian.
//!
//! The iteration only proposes X: the caller accepts it after checking the residual and the
//! closed loop, and otherwise falls back to the Schur method, which owns the refusals.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef};

/// Doubling steps at most; quadratic convergence needs far fewer unless a Hamiltonian
/// eigenvalue is close to the imaginary axis, where the Schur method takes over.
const MAX_STEPS: usize = 60;

/// Smallest accepted reciprocal condition (estimated from the LU pivots) of `A_γ`, W and
/// `I + G_k H_k`; below it the step is not trusted.
const PIVOT_RATIO: f64 = 1e-12;

/// Ratio of the largest to the smallest absolute pivot of an LU factorisation's U: a cheap
/// lower bound of the condition number.
/// `‖E_k‖_F` below which the stable part of the pencil counts as deflated.
const E_SMALL: f64 = 1e-8;

fn pivot_ratio_ok(lu: &faer::linalg::solvers::PartialPivLu<f64>) -> bool {
    let u = lu.U();
    let n = u.nrows();
    let mut max = 0.0_f64;
    let mut min = f64::INFINITY;
    for i in 0..n {
        let p = u[(i, i)].abs();
        max = max.max(p);
        min = min.min(p);
    }
    max.is_finite() && min > PIVOT_RATIO * max
}

fn symmetric_part_scaled(m: MatRef<'_, f64>, factor: f64) -> Mat<f64> {
    let n = m.nrows();
    Mat::from_fn(n, n, |i, j| 0.5 * factor * (m[(i, j)] + m[(j, i)]))
}

/// The shift γ: the root-mean-square modulus bound `‖H‖_F / √(2n)` of the Hamiltonian's
/// eigenvalues (both halves of the spectrum together), at least `ε^{1/2} ‖H‖_F` so that
/// `A − γI` is not the zero matrix's shift.
fn shift(a: MatRef<'_, f64>, g: MatRef<'_, f64>, q: MatRef<'_, f64>) -> f64 {
    let n = a.nrows();
    let norm_h = (2.0 * a.squared_norm_l2() + g.squared_norm_l2() + q.squared_norm_l2()).sqrt();
    norm_h / ((2 * n) as f64).sqrt()
}

/// The SDA's X for `Aᵀ X + X A − X G X + Q = 0` (a scaled equation), or `None` when a
/// factorisation is too ill-conditioned, an entry is not finite or the iteration does not
/// settle within [`MAX_STEPS`].
pub(crate) fn doubling(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> Option<Mat<f64>> {
    let n = a.nrows();
    let gamma = shift(a, g, q);
    if !(gamma.is_finite() && gamma > 0.0) {
        return None;
    }
    let two_gamma = 2.0 * gamma;
    let mut a_gamma = a.to_owned();
    for i in 0..n {
        a_gamma[(i, i)] -= gamma;
    }
    let lu_a = a_gamma.partial_piv_lu();
    if !pivot_ratio_ok(&lu_a) {
        return None;
    }
    // Y = A_γ⁻¹ G, V = A_γ⁻ᵀ Q (so Q A_γ⁻¹ = Vᵀ), W = A_γᵀ + Q Y.
    let y = lu_a.solve(g);
    let v = lu_a.solve_transpose(q);
    let w = a_gamma.transpose() + q * &y;
    let lu_w = w.partial_piv_lu();
    if !pivot_ratio_ok(&lu_w) {
        return None;
    }
    // W⁻ᵀ = (W⁻¹)ᵀ; E₀ = I + 2γ W⁻ᵀ, G₀ = 2γ Y W⁻¹, H₀ = 2γ W⁻¹ Vᵀ.
    let identity = Mat::<f64>::identity(n, n);
    let w_inv = lu_w.solve(&identity);
    let mut e = Mat::from_fn(n, n, |i, j| {
        two_gamma * w_inv[(j, i)] + if i == j { 1.0 } else { 0.0 }
    });
    let mut gk = symmetric_part_scaled((&y * &w_inv).as_ref(), two_gamma);
    let mut hk = symmetric_part_scaled((&w_inv * v.transpose()).as_ref(), two_gamma);
    for _ in 0..MAX_STEPS {
        let k = &identity + &gk * &hk;
        let lu_k = k.partial_piv_lu();
        if !pivot_ratio_ok(&lu_k) {
            return None;
        }
        let y1 = lu_k.solve(&e);
        let y2 = lu_k.solve(&gk);
        let h_next = symmetric_part_scaled((&hk + e.transpose() * &hk * &y1).as_ref(), 1.0);
        let g_next = symmetric_part_scaled((&gk + &e * &y2 * e.transpose()).as_ref(), 1.0);
        let e_next = &e * &y1;
        let change = (&h_next - &hk).norm_l2();
        let size = h_next.norm_l2();
        if !(change.is_finite() && size.is_finite()) {
            return None;
        }
        hk = h_next;
        gk = g_next;
        e = e_next;
        // Converged once a step no longer moves H and E has gone to zero: E_k is the closed
        // loop's Cayley transform raised to the power 2^k, so a small E certifies that the
        // subspace found is the stable one (a Q that does not see an undamped mode leaves H
        // unmoved while E stays of order one).
        if change <= f64::EPSILON * size && e.norm_l2() <= E_SMALL {
            return Some(hk);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn double_integrator_by_hand() {
        // A = [0 1; 0 0], G = e₂e₂ᵀ, Q = I: X = [√3 1; 1 √3].
        let a = Mat::<f64>::from_fn(2, 2, |i, j| if (i, j) == (0, 1) { 1.0 } else { 0.0 });
        let g = Mat::<f64>::from_fn(2, 2, |i, j| if (i, j) == (1, 1) { 1.0 } else { 0.0 });
        let q = Mat::<f64>::identity(2, 2);
        let x = doubling(a.as_ref(), g.as_ref(), q.as_ref()).unwrap();
        let s3 = 3f64.sqrt();
        for (i, j, v) in [(0, 0, s3), (0, 1, 1.0), (1, 0, 1.0), (1, 1, s3)] {
            assert!((x[(i, j)] - v).abs() < 1e-14, "X[{i},{j}] = {}", x[(i, j)]);
        }
    }
}
