//! The inverses of the envelopes, in closed form region by region: the smallest input with
//! `L(v) ≥ level` and the largest with `U(v) ≤ level` (the commands that guarantee the
//! actuator output is on the side of a level, law (10) and Theorem 5.2 of Parlangeli and
//! Corradini, IEEE TAC 2005), and the slice `[first y with U(y) ≥ w, last y with L(y) ≤ w]`
//! of inputs consistent with a sensor reading w. With the rounding margin every line of a
//! branch is, on each half-line, again a line, so the set where a region's envelope meets a
//! level is an intersection (commands: every branch, every line) or a union (sensor slices:
//! some branch, some line) of intervals; no search runs at a sample. Rounding is put on the
//! safe side: a command is confirmed by evaluating the envelope at it (and moved by a few
//! rounding steps toward the feasible side if the evaluation disagrees), and a slice end is
//! moved outward by its rounding scale, or past the region clearance when it lies at a region
//! end.

use super::{Goal, HysteresisEnvelope, Interval, Region, Side, clearance};

/// Corrections of a closed-form inverse that the evaluated envelope does not confirm (it
/// is confirmed at once in practice; each correction doubles the step).
const CORRECTIONS: usize = 8;

impl HysteresisEnvelope {
    /// Whether `goal` asks for a point where *every* active branch meets the target
    /// (the envelope is a min of branches on the ascending side, a max on the descending
    /// one): the inverses of the commands. Otherwise one branch and one line suffice: the
    /// ends of a sensor slice.
    fn every_branch(side: Side, goal: Goal) -> bool {
        matches!(
            (side, goal),
            (Side::Ascending, Goal::AtLeast) | (Side::Descending, Goal::AtMost)
        )
    }

    /// The exact extreme point (smallest for `AtLeast`, largest for `AtMost`) of the inputs
    /// of `within` at which the envelope of `region` meets `target`, from the vertex lines:
    /// with the margin the envelope is, on each half-line, a min/max of clamped lines, so
    /// the set is an intersection (or a union) of intervals, each in closed form.
    fn solve(
        &self,
        side: Side,
        goal: Goal,
        region: &Region,
        target: f64,
        within: Interval,
    ) -> Option<f64> {
        let halves = match goal {
            Goal::AtLeast => [-1.0, 1.0],
            Goal::AtMost => [1.0, -1.0],
        };
        let pick = |set: Interval| match goal {
            Goal::AtLeast => set.lo,
            Goal::AtMost => set.hi,
        };
        if Self::every_branch(side, goal) {
            for half in halves {
                let mut set = within;
                for ((lines, clamp), &kept) in self.region_branches(side, region) {
                    // A clamp on the target's side satisfies the branch everywhere.
                    let exempt = match goal {
                        Goal::AtLeast => clamp >= target,
                        Goal::AtMost => clamp <= target,
                    };
                    if exempt {
                        continue;
                    }
                    for line in lines.iter_kept(kept) {
                        set = set.meet(lines.line_set(line, side, goal, target, half, within));
                    }
                }
                if !set.is_empty() {
                    let v = pick(set);
                    return v.is_finite().then_some(v);
                }
            }
            None
        } else {
            let mut best: Option<f64> = None;
            for ((lines, clamp), &kept) in self.region_branches(side, region) {
                // The clamp must let the branch reach the target.
                let reachable = match goal {
                    Goal::AtLeast => clamp >= target,
                    Goal::AtMost => clamp <= target,
                };
                if !reachable {
                    continue;
                }
                for line in lines.iter_kept(kept) {
                    for half in halves {
                        let set = lines.line_set(line, side, goal, target, half, within);
                        if set.is_empty() {
                            continue;
                        }
                        let v = pick(set);
                        best = Some(match (best, goal) {
                            (None, _) => v,
                            (Some(b), Goal::AtLeast) => b.min(v),
                            (Some(b), Goal::AtMost) => b.max(v),
                        });
                    }
                }
            }
            best.filter(|v| v.is_finite())
        }
    }

    /// The rounding scale of a closed-form inverse at v for `target` in `region`: the error
    /// of `(target − intercept)/slope` and of the margin, in input units.
    fn rounding(region: &Region, target: f64, v: f64) -> f64 {
        let output_scale = target.abs() + region.intercept_scale + region.slope_scale * v.abs();
        let slope = if region.least_slope.is_finite() {
            region.least_slope
        } else {
            1.0
        };
        4.0 * f64::EPSILON * (v.abs() + output_scale / slope)
    }

    /// False only when the region certainly cannot meet the goal: it is monotone and the
    /// goal fails at the end of `within` where it is easiest (the right end for `AtLeast`).
    fn may_meet(
        &self,
        goal: Goal,
        region: &Region,
        within: Interval,
        meets: impl Fn(f64) -> bool,
    ) -> bool {
        let easy = match goal {
            Goal::AtLeast => within.hi,
            Goal::AtMost => within.lo,
        };
        !region.monotone || !easy.is_finite() || within.is_empty() || meets(easy)
    }

    /// A command inverse: the closed form in the region's interior, then confirmed by the
    /// evaluated envelope (moved toward the feasible side by a few rounding steps if the
    /// evaluation disagrees), so the returned point always satisfies the goal as evaluated.
    fn command_in(&self, side: Side, goal: Goal, region: &Region, target: f64) -> Option<f64> {
        let meets = |v: f64| {
            let value = self.envelope_in(side, region, v);
            match goal {
                Goal::AtLeast => value >= target,
                Goal::AtMost => value <= target,
            }
        };
        if !self.may_meet(goal, region, region.interior, meets) {
            return None;
        }
        let v = self.solve(side, goal, region, target, region.interior)?;
        let direction = match goal {
            Goal::AtLeast => 1.0,
            Goal::AtMost => -1.0,
        };
        let mut step = Self::rounding(region, target, v);
        let mut candidate = v;
        for _ in 0..CORRECTIONS {
            if candidate < region.interior.lo || candidate > region.interior.hi {
                return None;
            }
            if meets(candidate) {
                return Some(candidate);
            }
            candidate = v + direction * step;
            step *= 2.0;
        }
        None
    }

    /// An end of a sensor slice: the closed form over the closed region, moved outward by
    /// the rounding scale (or, at a region end, beyond the band where the pointwise envelope
    /// also counts this region's branches), so the slice is never narrower than the exact
    /// one.
    fn slice_end_in(&self, side: Side, goal: Goal, region: &Region, target: f64) -> Option<f64> {
        let closed = Interval {
            lo: region.start,
            hi: region.end,
        };
        let meets = |v: f64| {
            let value = self.envelope_in(side, region, v);
            match goal {
                Goal::AtLeast => value >= target,
                Goal::AtMost => value <= target,
            }
        };
        if !self.may_meet(goal, region, closed, meets) {
            return None;
        }
        let v = self.solve(side, goal, region, target, closed)?;
        let outward = Self::rounding(region, target, v);
        Some(match goal {
            Goal::AtLeast if v <= region.start => v - clearance(v),
            Goal::AtLeast => v - outward,
            Goal::AtMost if v >= region.end => v + clearance(v),
            Goal::AtMost => v + outward,
        })
    }

    /// The smallest v at which the envelope of `side` reaches `target` (scanning regions
    /// left to right), or `None` if no region reaches it.
    fn first_at_least(&self, side: Side, target: f64) -> Option<f64> {
        if !target.is_finite() {
            return None;
        }
        let goal = Goal::AtLeast;
        self.regions(side).iter().find_map(|region| {
            if Self::every_branch(side, goal) {
                self.command_in(side, goal, region, target)
            } else {
                self.slice_end_in(side, goal, region, target)
            }
        })
    }

    /// The largest v at which the envelope of `side` is at most `target` (scanning regions
    /// right to left), or `None`.
    fn last_at_most(&self, side: Side, target: f64) -> Option<f64> {
        if !target.is_finite() {
            return None;
        }
        let goal = Goal::AtMost;
        self.regions(side).iter().rev().find_map(|region| {
            if Self::every_branch(side, goal) {
                self.command_in(side, goal, region, target)
            } else {
                self.slice_end_in(side, goal, region, target)
            }
        })
    }

    /// The smallest input v with `L(v) ≥ target`: from any state of the loop and for every
    /// parameter set in the box, holding the input at v gives `u ≥ target`.
    pub fn input_guaranteeing_at_least(&self, target: f64) -> Option<f64> {
        self.first_at_least(Side::Ascending, target)
    }

    /// The largest input v with `U(v) ≤ target`: holding it gives `u ≤ target`.
    pub fn input_guaranteeing_at_most(&self, target: f64) -> Option<f64> {
        self.last_at_most(Side::Descending, target)
    }

    /// The slice of inputs consistent with an output `w` (a sensor reading): every y with
    /// `F_asc,p(y) ≤ w ≤ F_desc,p(y)` for some p lies in the returned `[lowest, highest]`
    /// (lowest: first y with `U(y) ≥ w`; highest: last y with `L(y) ≤ w`).
    pub fn inputs_consistent_with(&self, w: f64) -> Option<(f64, f64)> {
        let lowest = self.first_at_least(Side::Descending, w)?;
        let highest = self.last_at_most(Side::Ascending, w)?;
        Some((lowest, highest))
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_boxes::{sensor_box, uncertain};
    use super::*;
    use crate::nonlinear::hysteresis::{HysteresisCoefficients, ParameterBox};

    #[test]
    fn dead_zone_inverse_is_the_break_point_plus_the_level() {
        // u = m_r (v − c_r) right of c_r: u ≥ 1 needs v ≥ 0.5 + 1 = 1.5 exactly.
        let dz = HysteresisCoefficients {
            m_t: 0.0,
            m_l: 1.0,
            m_r: 1.0,
            m_b: 0.0,
            m_s: 1.0,
            m_i: 1.0,
            c_t: 0.0,
            c_l: -0.5,
            c_r: 0.5,
            c_b: 0.0,
        };
        let bx = ParameterBox::new(dz, &[]).unwrap();
        let env = HysteresisEnvelope::new(bx);
        let v = env.input_guaranteeing_at_least(1.0).unwrap();
        assert!((v - 1.5).abs() < 1e-9);
    }

    /// The inverses as they were computed before the closed forms: a bisection of the
    /// region's envelope to float resolution (an independent route to the same points).
    mod bisection {
        use super::super::super::{Goal, HysteresisEnvelope, Region, Side};

        fn expand(start: f64, direction: f64, done: impl Fn(f64) -> bool) -> Option<f64> {
            let mut step = 1.0;
            let mut v = start;
            for _ in 0..80 {
                if done(v) {
                    return Some(v);
                }
                v = start + direction * step;
                step *= 2.0;
            }
            None
        }

        /// The crossing of `target` by the envelope of `region` on `[start, end]`: the
        /// smallest v with envelope ≥ target (`AtLeast`) or the largest with ≤ (`AtMost`).
        fn crossing(
            env: &HysteresisEnvelope,
            side: Side,
            goal: Goal,
            region: &Region,
            target: f64,
        ) -> Option<f64> {
            let g = |v: f64| env.envelope_with(side, &region.active, v);
            let ok = |v: f64| match goal {
                Goal::AtLeast => g(v) >= target,
                Goal::AtMost => g(v) <= target,
            };
            let (a, z) = (region.start, region.end);
            let (inner, outer) = match goal {
                Goal::AtLeast => (a, z),
                Goal::AtMost => (z, a),
            };
            let toward_outer = if outer > inner { 1.0 } else { -1.0 };
            // `outer` is the end where the goal is easiest to meet.
            // Unbounded ends: start from the other end (or ±1) and double outward, as the
            // bisection did.
            let from = |x: f64, direction: f64| {
                if direction > 0.0 {
                    x.max(-1.0)
                } else {
                    x.min(1.0)
                }
            };
            let outer_eval = if outer.is_finite() {
                outer
            } else {
                expand(from(inner, toward_outer), toward_outer, ok)?
            };
            if !ok(outer_eval) {
                return None;
            }
            let inner_eval = if inner.is_finite() {
                inner
            } else {
                expand(from(outer_eval, -toward_outer), -toward_outer, |v| !ok(v))?
            };
            if ok(inner_eval) {
                return Some(inner_eval);
            }
            let (mut bad, mut good) = (inner_eval, outer_eval);
            for _ in 0..200 {
                let mid = 0.5 * (bad + good);
                if mid == bad || mid == good {
                    break;
                }
                if ok(mid) {
                    good = mid;
                } else {
                    bad = mid;
                }
            }
            Some(good)
        }

        /// The first (`AtLeast`, left to right) or last (`AtMost`) region crossing.
        pub(super) fn inverse(
            env: &HysteresisEnvelope,
            side: Side,
            goal: Goal,
            target: f64,
        ) -> Option<f64> {
            let regions = env.regions(side);
            match goal {
                Goal::AtLeast => regions
                    .iter()
                    .find_map(|r| crossing(env, side, goal, r, target)),
                Goal::AtMost => regions
                    .iter()
                    .rev()
                    .find_map(|r| crossing(env, side, goal, r, target)),
            }
        }
    }

    /// Tolerance between the closed forms and the bisection: the clearance kept from region
    /// ends (1e-10 relative) twice, plus rounding.
    fn agree(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
    }

    #[test]
    fn closed_forms_match_the_bisection_and_stay_on_the_safe_side() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for bx in [uncertain(), sensor_box()] {
            let env = HysteresisEnvelope::new(bx);
            let mut worst: f64 = 0.0;
            for k in 0..4000 {
                // Levels across the loop and well beyond its corners, and a few huge ones.
                let target = if k % 100 == 0 {
                    rng.random_range(-1e6..1e6)
                } else {
                    rng.random_range(-3.0..3.0)
                };
                // Commands: the closed form agrees with the bisection, and the pointwise
                // envelope at the command meets the level (the guarantee of law (10)).
                let up = env.input_guaranteeing_at_least(target).unwrap();
                let up_ref =
                    bisection::inverse(&env, Side::Ascending, Goal::AtLeast, target).unwrap();
                assert!(agree(up, up_ref), "at least {target}: {up} vs {up_ref}");
                assert!(env.lower(up) >= target, "L({up}) < {target}");
                let down = env.input_guaranteeing_at_most(target).unwrap();
                let down_ref =
                    bisection::inverse(&env, Side::Descending, Goal::AtMost, target).unwrap();
                assert!(
                    agree(down, down_ref),
                    "at most {target}: {down} vs {down_ref}"
                );
                assert!(env.upper(down) <= target, "U({down}) > {target}");
                // Sensor slices: the same ends, never inside the bisected ones.
                let (lo, hi) = env.inputs_consistent_with(target).unwrap();
                let lo_ref =
                    bisection::inverse(&env, Side::Descending, Goal::AtLeast, target).unwrap();
                let hi_ref =
                    bisection::inverse(&env, Side::Ascending, Goal::AtMost, target).unwrap();
                assert!(
                    agree(lo, lo_ref) && lo <= lo_ref,
                    "{target}: {lo} vs {lo_ref}"
                );
                assert!(
                    agree(hi, hi_ref) && hi >= hi_ref,
                    "{target}: {hi} vs {hi_ref}"
                );
                // Outside the slice the reading is impossible: U < w left of it, L > w right.
                assert!(env.upper(lo - 1e-9 * lo.abs().max(1.0)) < target);
                assert!(env.lower(hi + 1e-9 * hi.abs().max(1.0)) > target);
                for (a, b) in [(up, up_ref), (down, down_ref), (lo, lo_ref), (hi, hi_ref)] {
                    worst = worst.max((a - b).abs() / a.abs().max(1.0));
                }
            }
            assert!(worst <= 1e-9, "worst relative difference {worst:e}");
        }
    }
}
