//! The vertex lines of one branch of an uncertain hysteresis: the lines `u = m v + c` of the
//! branch at the vertices of the parameters it depends on (R, L, T, B on two, S and I on
//! five), whose pointwise minimum and maximum are the exact range of the branch value over
//! the box (the branch bounds δ̄_b behind the margins (9) of Parlangeli and Corradini, IEEE
//! TAC 2005). Here also: the rounding margin `16 ε (C + S |v|)` that widens them, the pruning
//! to the lines that can be the extreme one on a region, and the closed-form set where one
//! line meets a level (on each half-line `v ≤ 0`, `v ≥ 0` the widened line is again a line,
//! so the set is an interval with ends `(level − intercept)/slope`).

use super::{Goal, Interval, MARGIN, Side};
use crate::nonlinear::hysteresis::{Branch, HysteresisCoefficients, Parameter, ParameterBox};

/// Most vertices of one branch: S and I depend on five parameters.
const MAX_VERTICES: usize = 32;

/// The lines `u = slope · v + intercept` of one branch at the vertices of its parameters.
/// Each branch value is, at fixed v, monotone in each of its parameters separately (affine
/// for R, L, T, B; linear-fractional through the corner for S and I), so its range over the
/// box is spanned by these vertices: `min_k` and `max_k` of the lines are the exact bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct VertexLines {
    slope: [f64; MAX_VERTICES],
    intercept: [f64; MAX_VERTICES],
    len: usize,
    /// `max_k |intercept_k|` and `max_k |slope_k|`, the scales of the rounding margin.
    pub(super) intercept_scale: f64,
    pub(super) slope_scale: f64,
}

impl VertexLines {
    pub(super) fn new(
        parameters: &ParameterBox,
        nominal: HysteresisCoefficients,
        branch: Branch,
    ) -> Self {
        use Parameter::*;
        let (which, slope_of): (&[Parameter], Parameter) = match branch {
            Branch::Right => (&[MR, CR], MR),
            Branch::Left => (&[ML, CL], ML),
            Branch::Top => (&[MT, CT], MT),
            Branch::Bottom => (&[MB, CB], MB),
            Branch::Superior => (&[CR, CT, MR, MT, MS], MS),
            Branch::Inferior => (&[CL, CB, ML, MB, MI], MI),
        };
        let mut lines = Self {
            slope: [0.0; MAX_VERTICES],
            intercept: [0.0; MAX_VERTICES],
            len: 1 << which.len(),
            intercept_scale: 0.0,
            slope_scale: 0.0,
        };
        let slots = lines.slope.iter_mut().zip(lines.intercept.iter_mut());
        for (vertex, (slope, intercept)) in slots.enumerate().take(lines.len) {
            let mut k = nominal;
            for (bit, &p) in which.iter().enumerate() {
                let sign = if vertex & (1 << bit) == 0 { -1.0 } else { 1.0 };
                k = k.with(p, nominal.get(p) + sign * parameters.radius(p));
            }
            *slope = k.get(slope_of);
            *intercept = k.branch_value(branch, 0.0);
        }
        let (intercept_scale, slope_scale) = lines
            .iter()
            .fold((0.0_f64, 0.0_f64), |(c, s), (slope, intercept)| {
                (c.max(intercept.abs()), s.max(slope.abs()))
            });
        lines.intercept_scale = intercept_scale;
        lines.slope_scale = slope_scale;
        lines
    }

    /// The `(slope, intercept)` pairs.
    pub(super) fn iter(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.slope
            .iter()
            .copied()
            .zip(self.intercept.iter().copied())
            .take(self.len)
    }

    /// The lines of `mask` (bit k for line k).
    pub(super) fn iter_kept(&self, mask: u32) -> impl Iterator<Item = (f64, f64)> + '_ {
        let mut rest = mask;
        std::iter::from_fn(move || {
            if rest == 0 {
                return None;
            }
            let k = rest.trailing_zeros() as usize;
            rest &= rest - 1;
            // `get` ends the iteration at `len` (and at the array end).
            let line = (*self.slope.get(k)?, *self.intercept.get(k)?);
            (k < self.len).then_some(line)
        })
    }

    /// `(min, max)` of the lines of `mask` at v, widened by the rounding margin.
    #[inline]
    pub(super) fn range_kept(&self, v: f64, mask: u32) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (slope, intercept) in self.iter_kept(mask) {
            let value = slope * v + intercept;
            lo = lo.min(value);
            hi = hi.max(value);
        }
        let margin = self.margin(v);
        (lo - margin, hi + margin)
    }

    /// The lines that may be the extreme one of `side` somewhere on `[start, end]` (see
    /// `Region::kept`). Line j beats line k when it is beyond it (below on the ascending
    /// side, above on the descending one) by more than `8 ε (C + S |e|)` at each finite end
    /// e and does not approach it toward an infinite end, so the exact lines keep that
    /// order on the whole interval; of identical lines the first is kept.
    pub(super) fn extreme_lines(&self, side: Side, start: f64, end: f64) -> u32 {
        let sign = match side {
            Side::Ascending => 1.0,
            Side::Descending => -1.0,
        };
        let beats = |j: usize, (sj, cj): (f64, f64), k: usize, (sk, ck): (f64, f64)| {
            if sj == sk && cj == ck {
                return j < k;
            }
            let at = |e: f64| {
                let slack =
                    8.0 * f64::EPSILON * (self.intercept_scale + self.slope_scale * e.abs());
                sign * ((sk * e + ck) - (sj * e + cj)) > slack
            };
            let toward = |e: f64| {
                if e.is_finite() {
                    at(e)
                } else {
                    sign * (sk - sj) * e.signum() >= 0.0
                }
            };
            let both_open = !start.is_finite() && !end.is_finite();
            toward(start) && toward(end) && (!both_open || at(0.0))
        };
        let mut mask = 0;
        for (k, line) in self.iter().enumerate() {
            let beaten = self
                .iter()
                .enumerate()
                .any(|(j, other)| j != k && beats(j, other, k, line));
            if !beaten {
                mask |= 1 << k;
            }
        }
        mask
    }

    /// The rounding margin `MARGIN (C + S |v|)` at v.
    #[inline]
    fn margin(&self, v: f64) -> f64 {
        MARGIN * (self.intercept_scale + self.slope_scale * v.abs())
    }

    /// `(min, max)` of the lines at v, widened by the rounding margin.
    #[inline]
    pub(super) fn range(&self, v: f64) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (slope, intercept) in self.iter() {
            let value = slope * v + intercept;
            lo = lo.min(value);
            hi = hi.max(value);
        }
        let margin = self.margin(v);
        (lo - margin, hi + margin)
    }

    /// The inputs of `within` at which line `(slope, intercept)`, moved by the margin to
    /// the safe side of `side`, compares with `target` as `goal` asks. On each half-line
    /// `v ≤ 0`, `v ≥ 0` the moved line is again a line, so the set is an interval there;
    /// `half` picks the half (`-1.0` or `1.0`).
    #[inline]
    pub(super) fn line_set(
        &self,
        (slope, intercept): (f64, f64),
        side: Side,
        goal: Goal,
        target: f64,
        half: f64,
        within: Interval,
    ) -> Interval {
        let toward = match side {
            Side::Ascending => -1.0,
            Side::Descending => 1.0,
        };
        // value(v) = slope v + intercept + toward MARGIN (C + S half v) on the half.
        let sigma = slope + toward * half * MARGIN * self.slope_scale;
        let rho = intercept + toward * MARGIN * self.intercept_scale;
        // goal as `a v ≥ r`.
        let (a, r) = match goal {
            Goal::AtLeast => (sigma, target - rho),
            Goal::AtMost => (-sigma, rho - target),
        };
        let half_line = if half < 0.0 {
            Interval {
                lo: f64::NEG_INFINITY,
                hi: 0.0,
            }
        } else {
            Interval {
                lo: 0.0,
                hi: f64::INFINITY,
            }
        };
        let solution = if a > 0.0 {
            Interval {
                lo: r / a,
                hi: f64::INFINITY,
            }
        } else if a < 0.0 {
            Interval {
                lo: f64::NEG_INFINITY,
                hi: r / a,
            }
        } else if r <= 0.0 {
            half_line
        } else {
            Interval {
                lo: f64::INFINITY,
                hi: f64::NEG_INFINITY,
            }
        };
        within.meet(half_line).meet(solution)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_boxes::{sensor_box, uncertain};
    use super::super::{HysteresisEnvelope, Side};

    #[test]
    fn kept_lines_give_the_extreme_of_all_lines_on_their_region() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for bx in [uncertain(), sensor_box()] {
            let env = HysteresisEnvelope::new(bx);
            let mut kept_total = 0;
            let mut all_total = 0;
            for side in [Side::Ascending, Side::Descending] {
                for region in env.regions(side) {
                    let pairs = env.lines.iter().zip(region.kept).zip(region.active);
                    for ((lines, kept), _) in pairs.filter(|(_, on)| *on) {
                        kept_total += kept.count_ones() as usize;
                        all_total += lines.len;
                        let extreme = |v: f64, mask: u32| {
                            let values = lines.iter_kept(mask).map(|(s, c)| s * v + c);
                            match side {
                                Side::Ascending => values.fold(f64::INFINITY, f64::min),
                                Side::Descending => values.fold(f64::NEG_INFINITY, f64::max),
                            }
                        };
                        // The closed region, the unbounded ones cut 50 from their end.
                        let lo = if region.start.is_finite() {
                            region.start
                        } else {
                            region.end - 50.0
                        };
                        let hi = if region.end.is_finite() {
                            region.end
                        } else {
                            region.start + 50.0
                        };
                        for _ in 0..200 {
                            let v = rng.random_range(lo..=hi);
                            let (kept_value, all_value) = (extreme(v, kept), extreme(v, u32::MAX));
                            let rounding = 8.0
                                * f64::EPSILON
                                * (lines.intercept_scale + lines.slope_scale * v.abs());
                            assert!((kept_value - all_value).abs() <= rounding, "v = {v}");
                        }
                    }
                }
            }
            // The pruning is what makes the closed forms cheap: most lines never bind.
            assert!(2 * kept_total < all_total, "{kept_total} of {all_total}");
        }
    }
}
