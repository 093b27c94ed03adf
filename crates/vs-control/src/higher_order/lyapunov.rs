//! A strict quadratic Lyapunov function of the super-twisting loop and the convergence-time
//! bound it gives, after Moreno and Osorio (2012), "Strict Lyapunov functions for the
//! super-twisting algorithm", IEEE Trans. Autom. Control 57(4)
//! (`docs/derivations/higher-order.md`, eqs (ST.5)–(ST.8)).
//!
//! With `ζ = (|S|^{1/2} sgn S, w)`, `w = v + ρ`, the loop of (ST.1) reads
//! `ζ̇ = |ζ1|⁻¹ (A ζ + B ω)`, `A = [−k1/2, 1/2; −k2, 0]`, `B = [0; 1]`, `ω = |ζ1| ρ̇`,
//! `ω² ≤ L² ζ1²`. For a P ≻ 0 with
//!
//! ```text
//! Q = −(Aᵀ P + P A + P B Bᵀ P + L² Cᵀ C) ≻ 0,   C = [1 0],                      (ST.6)
//! ```
//!
//! `V = ζᵀ P ζ` decreases as `V̇ ≤ −|ζ1|⁻¹ ζᵀ Q ζ ≤ −γ V^{1/2}`,
//! `γ = λ_min(Q) / λ_max(P)^{1/2}`, so S and w vanish no later than
//! `T = 2 V(ζ0)^{1/2} / γ` (ST.8). A P is found by the monotone Riccati iteration
//! `Aᵀ P_{j+1} + P_{j+1} A = −(L² Cᵀ C + q I + P_j B Bᵀ P_j)` from `P_0 = 0` (2×2 Lyapunov
//! equations in closed form); it converges exactly when (ST.4) holds with margin q.

use super::gains::SuperTwistingGains;

/// A certificate (ST.6) for one set of gains and one Lipschitz bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadraticCertificate {
    /// P = [p11 p12; p12 p22].
    p: [f64; 3],
    /// λ_min(Q) of (ST.6), computed from P (not assumed).
    q_min: f64,
    /// γ of (ST.8).
    gamma: f64,
}

/// Eigenvalues (smaller, larger) of the symmetric [a b; b c].
fn symmetric_eigenvalues(a: f64, b: f64, c: f64) -> (f64, f64) {
    let mean = 0.5 * (a + c);
    let radius = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    (mean - radius, mean + radius)
}

/// P with `Aᵀ P + P A = −W` for the super-twisting A (W = [w11 w12; w12 w22]).
fn lyapunov(k1: f64, k2: f64, w: [f64; 3]) -> [f64; 3] {
    let [w11, w12, w22] = w;
    let p12 = -w22;
    let p11 = (w11 - 2.0 * k2 * p12) / k1;
    let p22 = (0.5 * p11 - 0.5 * k1 * p12 + w12) / k2;
    [p11, p12, p22]
}

impl QuadraticCertificate {
    /// The certificate with margin `q` (`Q = q I` at the fixed point), if the Riccati
    /// iteration converges and the Q recomputed from its P is positive definite.
    pub fn with_margin(gains: &SuperTwistingGains, lipschitz_bound: f64, q: f64) -> Option<Self> {
        let (k1, k2, l2) = (gains.k1(), gains.k2(), lipschitz_bound * lipschitz_bound);
        if !(q > 0.0 && q.is_finite() && l2.is_finite()) {
            return None;
        }
        let mut p = [0.0; 3];
        for _ in 0..20_000 {
            let [_, p12, p22] = p;
            let next = lyapunov(k1, k2, [l2 + q + p12 * p12, p12 * p22, q + p22 * p22]);
            let size = next.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            if !size.is_finite() || size > 1e15 {
                return None;
            }
            let change = next
                .iter()
                .zip(&p)
                .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
            p = next;
            if change <= 1e-14 * size {
                break;
            }
        }
        Self::from_p(k1, k2, l2, p)
    }

    /// Checks (ST.6) for a given P and computes γ.
    fn from_p(k1: f64, k2: f64, l2: f64, p: [f64; 3]) -> Option<Self> {
        let [p11, p12, p22] = p;
        // Aᵀ P + P A with A = [−k1/2, 1/2; −k2, 0].
        let r11 = -k1 * p11 - 2.0 * k2 * p12 + p12 * p12 + l2;
        let r12 = 0.5 * p11 - 0.5 * k1 * p12 - k2 * p22 + p12 * p22;
        let r22 = p12 + p22 * p22;
        let (q_min, _) = symmetric_eigenvalues(-r11, -r12, -r22);
        let (p_min, p_max) = symmetric_eigenvalues(p11, p12, p22);
        (q_min > 0.0 && p_min > 0.0 && q_min.is_finite() && p_max.is_finite()).then(|| Self {
            p,
            q_min,
            gamma: q_min / p_max.sqrt(),
        })
    }

    /// `V = ζᵀ P ζ` at `S = s`, `w = v + ρ` (ST.5).
    pub fn value(&self, s: f64, w: f64) -> f64 {
        let z1 = s.abs().sqrt().copysign(s);
        let [p11, p12, p22] = self.p;
        p11 * z1 * z1 + 2.0 * p12 * z1 * w + p22 * w * w
    }

    /// The bound (ST.8) on the time at which S and w reach zero from `(s, w)`.
    pub fn convergence_time(&self, s: f64, w: f64) -> f64 {
        2.0 * self.value(s, w).max(0.0).sqrt() / self.gamma
    }

    /// P as `[p11, p12, p22]`.
    pub fn p(&self) -> [f64; 3] {
        self.p
    }
    /// λ_min(Q) of (ST.6).
    pub fn q_min(&self) -> f64 {
        self.q_min
    }
    /// γ of (ST.8).
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
}

/// The least bound (ST.8) over certificates with margins `q = (k2² + L²) 2^{−j}`,
/// `j = −8 … 40`, from `S(0) = s0`, `w(0) = v(0) + ρ(0) = w0`; `None` when no margin gives a
/// certificate (the gains fail (ST.4)).
pub fn convergence_time_bound(
    gains: &SuperTwistingGains,
    lipschitz_bound: f64,
    s0: f64,
    w0: f64,
) -> Option<f64> {
    let scale = gains.k2() * gains.k2() + lipschitz_bound * lipschitz_bound;
    (-8..=40)
        .filter_map(|j| {
            QuadraticCertificate::with_margin(gains, lipschitz_bound, scale * 2f64.powi(-j))
        })
        .map(|c| c.convergence_time(s0, w0))
        .fold(None, |best: Option<f64>, t| {
            Some(best.map_or(t, |b| b.min(t)))
        })
}

#[cfg(test)]
mod tests {
    use super::super::gains::GainCondition;
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn the_certificate_satisfies_its_inequality_on_random_points() {
        // V̇·|ζ1| = ζᵀ(AᵀP + PA)ζ + 2 ζᵀ P B ω must stay ≤ −ζᵀ Q ζ ≤ −λ_min(Q)‖ζ‖² for every
        // |ω| ≤ L |ζ1|, evaluated directly, not through the Riccati form.
        let l = 0.5;
        let g =
            SuperTwistingGains::from_lipschitz_bound(l, GainCondition::QuadraticLyapunov).unwrap();
        let c = QuadraticCertificate::with_margin(&g, l, 0.01).unwrap();
        let [p11, p12, p22] = c.p();
        let (k1, k2) = (g.k1(), g.k2());
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        for _ in 0..10_000 {
            let z1: f64 = rng.random_range(-3.0..3.0);
            let z2: f64 = rng.random_range(-3.0..3.0);
            let omega = rng.random_range(-1.0..=1.0) * l * z1.abs();
            let dz1 = -0.5 * k1 * z1 + 0.5 * z2;
            let dz2 = -k2 * z1 + omega;
            let vdot = 2.0 * ((p11 * z1 + p12 * z2) * dz1 + (p12 * z1 + p22 * z2) * dz2);
            let bound = -c.q_min() * (z1 * z1 + z2 * z2);
            assert!(
                vdot <= bound + 1e-12 * (1.0 + bound.abs()),
                "{vdot} > {bound}"
            );
        }
    }

    #[test]
    fn a_certificate_exists_exactly_where_the_closed_form_condition_holds() {
        // (ST.4) is the bounded-real form of (ST.6): away from its boundary (±3 %), the
        // iteration must find a P inside and none outside.
        let l = 1.0;
        for k2 in [1.05, 1.2, 2.0, 5.0] {
            let least = GainCondition::QuadraticLyapunov.least_k1(k2, l);
            let inside = SuperTwistingGains::new(1.03 * least, k2).unwrap();
            assert!(
                convergence_time_bound(&inside, l, 1.0, 0.0).is_some(),
                "k2 = {k2}"
            );
            let outside = SuperTwistingGains::new(0.97 * least, k2).unwrap();
            assert!(
                convergence_time_bound(&outside, l, 1.0, 0.0).is_none(),
                "k2 = {k2}"
            );
        }
        let low_k2 = SuperTwistingGains::new(10.0, 0.97).unwrap();
        assert!(convergence_time_bound(&low_k2, l, 1.0, 0.0).is_none());
    }
}
