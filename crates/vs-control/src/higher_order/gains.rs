//! The gains k1, k2 of the super-twisting algorithm (Levant 1993) and the two published
//! sufficient conditions that certify them for a perturbation whose derivative is bounded by
//! a stated Lipschitz constant L (`docs/derivations/higher-order.md`, eqs (ST.1)–(ST.4)):
//!
//! ```text
//! Ṡ = −k1 |S|^{1/2} sgn S + v + ρ(t),   v̇ = −k2 sgn S,   |ρ̇| ≤ L,
//!
//! Levant (1993; 1998, eq. 9):            k2 > L,  k1² ≥ 4 L (k2 + L) / (k2 − L)        (ST.3)
//! quadratic Lyapunov (Moreno–Osorio 2012): k2 > L,  k1² > 4 (k2 − √(k2² − L²))           (ST.4)
//! ```
//!
//! (ST.4) is the bounded-real form of the algebraic Riccati inequality under which the
//! quadratic form `V = ζᵀ P ζ`, `ζ = (|S|^{1/2} sgn S, v + ρ)`, of Moreno and Osorio is a
//! strict Lyapunov function; [`super::lyapunov`] computes such a P and the convergence-time
//! bound it gives. Neither condition certifies the tuning `k1 = 1.5 √L, k2 = 1.1 L` that
//! Levant (1998, 2003) recommends from simulation ([`SuperTwistingGains::recommended`]): it
//! is offered as a tuning, and a design that states L and a condition refuses it.

use crate::ControlError;
use crate::sliding_mode::numerics::positive;

/// The sufficient condition that certifies super-twisting gains for a Lipschitz bound L.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum GainCondition {
    /// Levant's condition (ST.3): `k2 > L`, `k1² ≥ 4 L (k2 + L)/(k2 − L)`.
    Levant,
    /// The quadratic-Lyapunov condition of Moreno and Osorio (2012) in closed form (ST.4):
    /// `k2 > L`, `k1² > 4 (k2 − √(k2² − L²))`. Less conservative than (ST.3), and it comes
    /// with a convergence-time bound ([`super::lyapunov::convergence_time_bound`]).
    QuadraticLyapunov,
}

impl GainCondition {
    /// The name used in [`ControlError::SuperTwistingGainsTooLow`].
    pub fn name(&self) -> &'static str {
        match self {
            Self::Levant => "Levant",
            Self::QuadraticLyapunov => "quadratic Lyapunov",
        }
    }

    /// The least k1 the condition admits with this k2 for the bound L (infinite when
    /// `k2 ≤ L`). For [`GainCondition::Levant`] k1 may equal it; for
    /// [`GainCondition::QuadraticLyapunov`] it must exceed it.
    pub fn least_k1(&self, k2: f64, lipschitz_bound: f64) -> f64 {
        let l = lipschitz_bound;
        if k2 <= l {
            return f64::INFINITY;
        }
        // Products of square roots, each of a figure of the size of L or of a ratio: the
        // products L (k2 + L) and L² underflow for L below about 1e-154 (certifying any k1) and
        // overflow above about 1e154 (refusing the gains designed for L).
        match self {
            Self::Levant => 2.0 * l.sqrt() * ((k2 + l) / (k2 - l)).sqrt(),
            // k2 − √(k2² − L²) = L² / (k2 + √(k2² − L²)), without cancellation.
            Self::QuadraticLyapunov => {
                let root = (k2 - l).sqrt() * (k2 + l).sqrt();
                2.0 * l.sqrt() * (l / (k2 + root)).sqrt()
            }
        }
    }

    /// Whether (k1, k2) meet the condition for the bound L.
    pub fn holds(&self, k1: f64, k2: f64, lipschitz_bound: f64) -> bool {
        let least = self.least_k1(k2, lipschitz_bound);
        match self {
            // Equality is admitted to rounding (4 ulps of the least k1), so that the gains
            // designed with equality (`from_lipschitz_bound`) are certified whatever the
            // rounding of √(12 L) against the least k1 computed from L.
            Self::Levant => k1 >= least * (1.0 - 4.0 * f64::EPSILON),
            Self::QuadraticLyapunov => k1 > least,
        }
    }
}

/// The gains of `Ṡ = −k1 |S|^{1/2} sgn S + v`, `v̇ = −k2 sgn S`: both finite and positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuperTwistingGains {
    k1: f64,
    k2: f64,
}

impl SuperTwistingGains {
    /// Gains given by the user (not certified for any bound until
    /// [`SuperTwistingGains::certify`] is called).
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"k1"` or `"k2"` for a value that is not
    /// finite and positive.
    pub fn new(k1: f64, k2: f64) -> Result<Self, ControlError> {
        Ok(Self {
            k1: positive("k1", k1)?,
            k2: positive("k2", k2)?,
        })
    }

    /// Gains designed from the Lipschitz bound L by the chosen condition, with margin:
    ///
    /// - [`GainCondition::Levant`]: `k2 = 2 L`, `k1 = √(12 L)` (the least k1 of (ST.3) at
    ///   `k2 = 2 L`);
    /// - [`GainCondition::QuadraticLyapunov`]: `k2 = 1.2 L`, `k1 = 2 √(1.2 L)` (`k1² = 4 k2`,
    ///   where (ST.4) reduces to `k2 > L`).
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"lipschitz_bound"` for L not finite and
    /// positive.
    pub fn from_lipschitz_bound(
        lipschitz_bound: f64,
        condition: GainCondition,
    ) -> Result<Self, ControlError> {
        let l = positive("lipschitz_bound", lipschitz_bound)?;
        let (k1, k2) = match condition {
            GainCondition::Levant => ((12.0 * l).sqrt(), 2.0 * l),
            GainCondition::QuadraticLyapunov => (2.0 * (1.2 * l).sqrt(), 1.2 * l),
        };
        // For the smallest subnormal L, 1.2 L rounds back to L and the gains would miss the
        // condition they are designed for.
        if !condition.holds(k1, k2, l) {
            return Err(ControlError::InvalidParameter {
                name: "lipschitz_bound",
                value: l,
                requirement: "large enough that the designed gains meet the condition                               (1.2 L rounds to L for the smallest subnormal L)",
            });
        }
        Self::new(k1, k2)
    }

    /// Levant's recommended tuning `k1 = 1.5 √L`, `k2 = 1.1 L` (validated by simulation,
    /// certified by neither condition: (ST.3) needs `k1 ≥ 9.17 √L` and (ST.4)
    /// `k1 > 1.60 √L` at `k2 = 1.1 L`).
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"lipschitz_bound"` for L not finite and
    /// positive.
    pub fn recommended(lipschitz_bound: f64) -> Result<Self, ControlError> {
        let l = positive("lipschitz_bound", lipschitz_bound)?;
        Self::new(1.5 * l.sqrt(), 1.1 * l)
    }

    /// Checks the gains against the condition for the bound L.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"lipschitz_bound"` for L not finite and
    /// positive; [`ControlError::SuperTwistingGainsTooLow`] when the condition fails, with
    /// the least admissible k1 for the given k2.
    pub fn certify(
        &self,
        lipschitz_bound: f64,
        condition: GainCondition,
    ) -> Result<(), ControlError> {
        let l = positive("lipschitz_bound", lipschitz_bound)?;
        if condition.holds(self.k1, self.k2, l) {
            Ok(())
        } else {
            Err(ControlError::SuperTwistingGainsTooLow {
                condition: condition.name(),
                k1: self.k1,
                k2: self.k2,
                lipschitz_bound: l,
                required_k1: condition.least_k1(self.k2, l),
                required_k2_above: l,
            })
        }
    }

    /// One gain set per channel, each designed by [`SuperTwistingGains::from_lipschitz_bound`]
    /// from its channel's bound `|ρ̇_i| ≤ L_i`.
    ///
    /// # Errors
    /// [`ControlError::Channel`] around [`ControlError::InvalidParameter`] named
    /// `"lipschitz_bound"` for the first bound not finite and positive.
    pub fn per_channel<const M: usize>(
        lipschitz_bounds: &[f64; M],
        condition: GainCondition,
    ) -> Result<[Self; M], ControlError> {
        let mut gains = [Self { k1: 1.0, k2: 1.0 }; M];
        for (channel, (g, &l)) in gains.iter_mut().zip(lipschitz_bounds).enumerate() {
            *g = Self::from_lipschitz_bound(l, condition)
                .map_err(|e| ControlError::in_channel(channel, e))?;
        }
        Ok(gains)
    }

    /// Certifies `gains[i]` for its channel's bound `lipschitz_bounds[i]`.
    ///
    /// # Errors
    /// [`ControlError::Channel`] around the error of [`SuperTwistingGains::certify`] for the
    /// first channel that fails.
    pub fn certify_channels<const M: usize>(
        gains: &[Self; M],
        lipschitz_bounds: &[f64; M],
        condition: GainCondition,
    ) -> Result<(), ControlError> {
        for (channel, (g, &l)) in gains.iter().zip(lipschitz_bounds).enumerate() {
            g.certify(l, condition)
                .map_err(|e| ControlError::in_channel(channel, e))?;
        }
        Ok(())
    }

    /// k1, the gain of `|S|^{1/2} sgn S`.
    pub fn k1(&self) -> f64 {
        self.k1
    }
    /// k2, the gain of the integrated `sgn S`.
    pub fn k2(&self) -> f64 {
        self.k2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levant_condition_implies_the_quadratic_lyapunov_one() {
        // (ST.3) ⊂ (ST.4): with k2 = a L, a > 1, Levant's least k1² is
        // 4 L (a + 1)/(a − 1) > 4 L > 4 L (a − √(a² − 1)), the quadratic condition's. So
        // every pair (ST.3) admits has a strict quadratic Lyapunov function (ST.6) and the
        // convergence-time bound (ST.8); checked here on the boundary of (ST.3) for
        // a from 1.01 to 100 and L from 1e-3 to 40, against the closed forms written out
        // independently of `least_k1`, and by the existence of the certificate.
        for l in [1e-3_f64, 0.5, 40.0] {
            for a in [1.01_f64, 1.1, 1.5, 2.0, 5.0, 20.0, 100.0] {
                let k2: f64 = a * l;
                let levant: f64 = 4.0 * l * (k2 + l) / (k2 - l);
                let quadratic = 4.0 * (k2 - (k2 * k2 - l * l).sqrt());
                assert!(levant > quadratic, "a = {a}, L = {l}");
                let k1 = (levant * (1.0 + 1e-9)).sqrt();
                assert!(GainCondition::Levant.holds(k1, k2, l));
                assert!(
                    GainCondition::QuadraticLyapunov.holds(k1, k2, l),
                    "a = {a}, L = {l}"
                );
                let gains = SuperTwistingGains::new(k1, k2).unwrap();
                assert!(
                    crate::higher_order::convergence_time_bound(&gains, l, 1.0, 0.0).is_some(),
                    "no certificate at a = {a}, L = {l}"
                );
            }
        }
    }

    #[test]
    fn designed_gains_meet_their_condition_and_the_recommended_ones_meet_neither() {
        for l in [1e-3, 0.5, 1.0, 40.0] {
            for c in [GainCondition::Levant, GainCondition::QuadraticLyapunov] {
                let g = SuperTwistingGains::from_lipschitz_bound(l, c).unwrap();
                assert!(g.certify(l, c).is_ok(), "{c:?} at L = {l}");
            }
            let r = SuperTwistingGains::recommended(l).unwrap();
            for c in [GainCondition::Levant, GainCondition::QuadraticLyapunov] {
                assert!(matches!(
                    r.certify(l, c),
                    Err(ControlError::SuperTwistingGainsTooLow { .. })
                ));
            }
        }
    }

    #[test]
    fn per_channel_gains_follow_their_own_bounds() {
        let gains = SuperTwistingGains::per_channel(&[0.5, 4.0], GainCondition::Levant).unwrap();
        // k2 = 2 L, k1 = √(12 L) per channel.
        assert!((gains[0].k2() - 1.0).abs() < 1e-15 && (gains[1].k2() - 8.0).abs() < 1e-15);
        assert!((gains[1].k1() - 48f64.sqrt()).abs() < 1e-14);
        assert!(
            SuperTwistingGains::certify_channels(&gains, &[0.5, 4.0], GainCondition::Levant)
                .is_ok()
        );
        // Channel 0's gains do not cover channel 1's bound.
        match SuperTwistingGains::certify_channels(&gains, &[0.5, 5.0], GainCondition::Levant) {
            Err(ControlError::Channel { channel: 1, source }) => assert!(matches!(
                *source,
                ControlError::SuperTwistingGainsTooLow { lipschitz_bound, .. } if lipschitz_bound == 5.0
            )),
            other => panic!("{other:?}"),
        }
        match SuperTwistingGains::per_channel(&[1.0, f64::NAN], GainCondition::Levant) {
            Err(ControlError::Channel { channel: 1, source }) => assert!(matches!(
                *source,
                ControlError::InvalidParameter {
                    name: "lipschitz_bound",
                    ..
                }
            )),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn least_k1_matches_the_closed_forms() {
        // (ST.3) at k2 = 1.1 L: k1² = 4·2.1/0.1 L = 84 L.
        let l = 2.0;
        let levant = GainCondition::Levant.least_k1(1.1 * l, l);
        assert!((levant - (84.0 * l).sqrt()).abs() < 1e-12);
        // (ST.4) at k2 = 1.1 L: 4 (1.1 − √0.21) L.
        let quad = GainCondition::QuadraticLyapunov.least_k1(1.1 * l, l);
        assert!((quad * quad - 4.0 * (1.1 - 0.21_f64.sqrt()) * l).abs() < 1e-12);
        assert!(GainCondition::Levant.least_k1(l, l).is_infinite());
    }

    #[test]
    fn refusals_carry_what_the_user_needs() {
        let g = SuperTwistingGains::new(1.0, 0.4).unwrap();
        match g.certify(0.5, GainCondition::QuadraticLyapunov) {
            Err(ControlError::SuperTwistingGainsTooLow {
                condition,
                required_k1,
                required_k2_above,
                ..
            }) => {
                assert_eq!(condition, "quadratic Lyapunov");
                assert!(required_k1.is_infinite());
                assert_eq!(required_k2_above, 0.5);
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            SuperTwistingGains::new(0.0, 1.0),
            Err(ControlError::InvalidParameter { name: "k1", .. })
        ));
        assert!(matches!(
            SuperTwistingGains::new(1.0, f64::NAN),
            Err(ControlError::InvalidParameter { name: "k2", .. })
        ));
        assert!(matches!(
            g.certify(-1.0, GainCondition::Levant),
            Err(ControlError::InvalidParameter {
                name: "lipschitz_bound",
                ..
            })
        ));
    }
}
