//! Inverses of paper B's extended hysteresis for the controllers (Section V, law (10),
//! Assumption 2.3 ii)):
//!
//! - the inverse of each straight branch (R, L, T, B and the outer branches S, I);
//! - the ascending and descending inverses: the smallest v with `F_asc(v) ≥ u` (raising the
//!   input to it drives the output to at least u), and the largest v with `F_desc(v) ≤ u`
//!   (lowering the input to it drives the output to at most u);
//! - the nominal sensor inverse `f̂_y⁻¹`: the mid-curve `g = (F_asc + F_desc)/2`, which is
//!   nondecreasing, inverted. It exists when g is strictly increasing (no input interval on
//!   which both boundaries are flat; the dead zone fails this). Its error bound at a
//!   measurement `y_m` is the largest distance from `ŷ = g⁻¹(y_m)` to the ends of the
//!   horizontal slice of the loop `{y : F_asc(y) ≤ y_m ≤ F_desc(y)}`, which contains every
//!   input consistent with the measurement. For a loop symmetric about its mid-curve
//!   (backlash) this is exactly half the loop's horizontal width, the choice the model
//!   description asks for; for an asymmetric loop half the width would not be a bound (ŷ
//!   need not be the slice's midpoint), so we keep the larger side, which always is.

use super::params::{Branch, HysteresisParams, Point, at_infinity};
use super::piecewise::Piecewise;
use crate::PlantError;

impl HysteresisParams {
    pub(crate) fn ascending_curve(&self) -> Piecewise {
        match self.corners() {
            None => {
                let knot = Point {
                    v: self.c_r(),
                    u: 0.0,
                };
                Piecewise::new([knot; 4], self.m_r(), self.m_r())
            }
            Some(c) => {
                let (m_i, m_s) = self.outer_slopes();
                Piecewise::new(
                    [c.bottom_left, c.bottom_right, c.top_right, c.top_right],
                    m_i,
                    m_s,
                )
            }
        }
    }

    pub(crate) fn descending_curve(&self) -> Piecewise {
        match self.corners() {
            None => {
                let knot = Point {
                    v: self.c_l(),
                    u: 0.0,
                };
                Piecewise::new([knot; 4], self.m_l(), self.m_l())
            }
            Some(c) => {
                let (m_i, m_s) = self.outer_slopes();
                Piecewise::new(
                    [c.bottom_left, c.top_left, c.top_right, c.top_right],
                    m_i,
                    m_s,
                )
            }
        }
    }

    fn outer_slopes(&self) -> (f64, f64) {
        self.coefficients()
            .map_or((self.m_l(), self.m_r()), |k| (k.m_i, k.m_s))
    }

    /// The input v at which the straight branch `branch`, extended as a line, gives `u`.
    ///
    /// # Errors
    /// [`PlantError::BranchNotInvertible`] when the branch is flat (`m_t = 0` or `m_b = 0`)
    /// or at infinity (T, B, S, I of the backlash case).
    pub fn branch_inverse(&self, branch: Branch, u: f64) -> Result<f64, PlantError> {
        let flat = || PlantError::BranchNotInvertible {
            branch: branch.name(),
            reason: "the branch is flat",
        };
        match (self.coefficients(), branch) {
            (_, Branch::Right) => Ok(self.c_r() + u / self.m_r()),
            (_, Branch::Left) => Ok(self.c_l() + u / self.m_l()),
            (None, b) => Err(at_infinity(b)),
            (Some(k), Branch::Top) if k.m_t > 0.0 => Ok((u - k.c_t) / k.m_t),
            (Some(k), Branch::Bottom) if k.m_b > 0.0 => Ok((u - k.c_b) / k.m_b),
            (Some(_), Branch::Top | Branch::Bottom) => Err(flat()),
            (Some(k), Branch::Superior) => {
                let p = k.top_right();
                Ok(p.v + (u - p.u) / k.m_s)
            }
            (Some(k), Branch::Inferior) => {
                let p = k.bottom_left();
                Ok(p.v + (u - p.u) / k.m_i)
            }
        }
    }

    /// The smallest input v with `F_asc(v) ≥ u`: an input rising to it brings the output to
    /// at least u from anywhere in the loop.
    pub fn ascending_inverse(&self, u: f64) -> f64 {
        self.ascending_curve().first_at_least(u)
    }

    /// The largest input v with `F_desc(v) ≤ u`: an input falling to it brings the output to
    /// at most u from anywhere in the loop.
    pub fn descending_inverse(&self, u: f64) -> f64 {
        self.descending_curve().last_at_most(u)
    }
}

/// The estimate `ŷ = f̂_y⁻¹(y_m)` and its bound `|y − ŷ| ≤ bound`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorEstimate {
    /// The estimate ŷ.
    pub estimate: f64,
    /// The bound on `|y − ŷ|` over every input consistent with the measurement.
    pub bound: f64,
}

/// The nominal sensor inverse `f̂_y⁻¹` of Assumption 2.3 ii); see the module documentation.
///
/// ```
/// use vs_plant::nonlinear::{HysteresisParams, SensorInverse};
/// let inverse = SensorInverse::new(&HysteresisParams::backlash(2.0, 0.5)?)?;
/// let e = inverse.estimate(1.0);
/// assert_eq!((e.estimate, e.bound), (0.5, 0.5));
/// # Ok::<(), vs_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorInverse {
    mid_curve: Piecewise,
    ascending: Piecewise,
    descending: Piecewise,
}

impl SensorInverse {
    /// Builds the inverse of the mid-curve of `params`.
    ///
    /// # Errors
    /// [`PlantError::NotStrictlyIncreasing`] naming the interval on which the mid-curve is
    /// flat.
    pub fn new(params: &HysteresisParams) -> Result<Self, PlantError> {
        let ascending = params.ascending_curve();
        let descending = params.descending_curve();
        // The corners of both boundaries: at most four distinct abscissae (P_bl, P_br, P_tr
        // on the ascending one, P_bl, P_tl, P_tr on the descending one).
        let [a0, a1, a2, a3] = ascending.knots().map(|p| p.v);
        let [d0, d1, d2, d3] = descending.knots().map(|p| p.v);
        let mut abscissae = [a0, a1, a2, a3, d0, d1, d2, d3];
        abscissae.sort_by(f64::total_cmp);
        // The distinct abscissae in increasing order, the last repeated to fill four knots.
        let [.., largest] = abscissae;
        let mut distinct = [largest; 4];
        let mut slots = distinct.iter_mut();
        let mut previous = None;
        for v in abscissae {
            if previous != Some(v) {
                previous = Some(v);
                if let Some(slot) = slots.next() {
                    *slot = v;
                }
            }
        }
        let knots = distinct.map(|v| Point {
            v,
            u: 0.5 * (params.ascending(v) + params.descending(v)),
        });
        let segments = knots.iter().zip(knots.iter().skip(1));
        for (a, b) in segments.filter(|(a, b)| a.v < b.v) {
            if b.u <= a.u {
                return Err(PlantError::NotStrictlyIncreasing { from: a.v, to: b.v });
            }
        }
        let (left, right) = match params.coefficients() {
            Some(k) => (k.m_i, k.m_s),
            None => (
                0.5 * (params.m_r() + params.m_l()),
                0.5 * (params.m_r() + params.m_l()),
            ),
        };
        Ok(Self {
            mid_curve: Piecewise::new(knots, left, right),
            ascending,
            descending,
        })
    }

    /// The mid-curve `g(y) = (F_asc(y) + F_desc(y))/2`.
    pub fn mid_curve(&self, y: f64) -> f64 {
        self.mid_curve.eval(y)
    }

    /// The estimate `ŷ = g⁻¹(y_m)` and its bound.
    pub fn estimate(&self, y_m: f64) -> SensorEstimate {
        let estimate = self.mid_curve.first_at_least(y_m);
        let lowest = self.descending.first_at_least(y_m);
        let highest = self.ascending.last_at_most(y_m);
        SensorEstimate {
            estimate,
            bound: (estimate - lowest).max(highest - estimate).max(0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nonlinear::HysteresisCoefficients;

    fn params() -> HysteresisParams {
        HysteresisParams::new(HysteresisCoefficients {
            m_t: 0.2,
            m_l: 1.5,
            m_r: 1.0,
            m_b: 0.1,
            m_s: 0.5,
            m_i: 0.7,
            c_t: 1.0,
            c_l: -0.5,
            c_r: 0.5,
            c_b: -1.0,
        })
        .unwrap()
    }

    #[test]
    fn branch_inverses_invert_branches() {
        let p = params();
        for b in Branch::ALL {
            let v = p.branch_inverse(b, 0.3).unwrap();
            assert!((p.branch_value(b, v).unwrap() - 0.3).abs() < 1e-14);
        }
        for u in [-3.0, -0.9, 0.0, 0.5, 1.1, 4.0] {
            let v = p.ascending_inverse(u);
            assert!((p.ascending(v) - u).abs() < 1e-14);
            let v = p.descending_inverse(u);
            assert!((p.descending(v) - u).abs() < 1e-14);
        }
        let dz = HysteresisParams::dead_zone(-1.0, 1.0, 1.0, 1.0).unwrap();
        assert!(matches!(
            dz.branch_inverse(Branch::Top, 0.0),
            Err(PlantError::BranchNotInvertible { branch: "T", .. })
        ));
        // The flat top at u = 0 spans [−1, 1]: the extreme ends are returned.
        assert_eq!(dz.ascending_inverse(0.0), -1.0);
        assert_eq!(dz.descending_inverse(0.0), 1.0);
        let play = HysteresisParams::backlash(1.0, 1.0).unwrap();
        assert!(matches!(
            play.branch_inverse(Branch::Superior, 0.0),
            Err(PlantError::BranchNotInvertible { branch: "S", .. })
        ));
    }

    #[test]
    fn sensor_inverse_brackets_the_slice() {
        let p = params();
        let inv = SensorInverse::new(&p).unwrap();
        for y_m in [-2.0, -0.8, -0.1, 0.0, 0.4, 1.0, 1.3, 3.0] {
            let e = inv.estimate(y_m);
            assert!((inv.mid_curve(e.estimate) - y_m).abs() < 1e-13);
            // Scan the slice by brute force: every consistent y is within the bound.
            for i in 0..=4000 {
                let y = -6.0 + 12.0 * f64::from(i) / 4000.0;
                if p.ascending(y) <= y_m && y_m <= p.descending(y) {
                    assert!((y - e.estimate).abs() <= e.bound + 1e-12);
                }
            }
        }
        let dz = HysteresisParams::dead_zone(-1.0, 2.0, 1.0, 1.0).unwrap();
        assert!(matches!(
            SensorInverse::new(&dz),
            Err(PlantError::NotStrictlyIncreasing {
                from: -1.0,
                to: 2.0
            })
        ));
    }
}
