//! Guaranteed envelopes of an uncertain hysteresis over its parameter box (Assumption 2.3),
//! and the guaranteed inverses that laws (10) and Theorem 5.2 need.
//!
//! For every parameter set p in the box and every input v, the output u of the element obeys
//! `F_asc,p(v) ≤ u ≤ F_desc,p(v)` (the state never leaves the loop). `F_asc,p` runs along
//! I, B, R, S and changes branch at the corners `v_bl,p`, `v_br,p`, `v_tr,p`; `F_desc,p`
//! along I, L, T, S with corners `v_bl,p`, `v_tl,p`, `v_tr,p`. Each corner abscissa is a
//! linear-fractional function of each of its four parameters separately, hence monotone in
//! each, so its range over the box is spanned by the 16 vertices of its parameters; a branch
//! is *possibly active* at v when v lies in the range where some p puts it on the boundary.
//! Each branch value `f_b,p(v)` is, at fixed v, monotone in each of its parameters too
//! (affine for R, L, T, B; through the corner for S and I), so its exact range over the box
//! is spanned by the lines of the branch at the vertices of its parameters (4 for the lines,
//! 32 for S and I), and
//!
//! ```text
//! L(v) = min over ascending branches b possibly active at v of  min_p f_b,p(v)  ≤ F_asc,p(v),
//! U(v) = max over descending branches b possibly active at v of max_p f_b,p(v)  ≥ F_desc,p(v),
//! ```
//!
//! for every p in the box. Each branch's bound is tightened by its corner ordinates: while
//! on `F_asc`, B, R and S are at least the lowest ordinate of `P_bl`, `P_br`, `P_tr`
//! respectively; while on `F_desc`, I, L and T are at most the highest of `P_bl`, `P_tl`,
//! `P_tr` (the lines of a vertex extended beyond its own corner would otherwise count).
//! Between consecutive corner-range ends the active set is fixed and
//! L, U are nondecreasing (every branch's slope exceeds its slope uncertainty), so the
//! inverses below are found region by region by bisection. Choosing v with `L(v) ≥ ū`
//! guarantees `u ≥ ū` whatever the parameters and the state of the loop: this is the
//! "branch the actuator output is guaranteed to be on" of law (10), with the margins (9)
//! carried by the vertex lines (derivation: `docs/derivations/paper-b-control-laws.md`, section 5).

use vs_plant::nonlinear::hysteresis::Point;
use vs_plant::nonlinear::{Branch, HysteresisCoefficients, Parameter, ParameterBox};

use crate::ControlError;

/// Bisection steps per region: 2⁻¹⁰⁰ of the bracket is below the resolution of f64.
const BISECTION_STEPS: usize = 100;
/// Doublings of an unbounded bracket before giving up.
const BRACKET_DOUBLINGS: usize = 80;

/// Which boundary an envelope bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Ascending,
    Descending,
}

/// The range of one corner abscissa over the box.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Range {
    lo: f64,
    hi: f64,
}

/// The guaranteed envelopes `L ≤ F_asc,p`, `U ≥ F_desc,p` of an uncertain hysteresis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HysteresisEnvelope {
    parameters: ParameterBox,
    bottom_left: Range,
    bottom_right: Range,
    top_right: Range,
    top_left: Range,
    /// Sorted ends of the corner ranges relevant to each side.
    ascending_breaks: [f64; 6],
    descending_breaks: [f64; 6],
    /// The branch lines at the vertices of each branch's parameters, in the order of
    /// `Branch::ALL` (R, L, T, B, S, I).
    lines: [VertexLines; 6],
    /// Lower bounds of each ascending branch while it is on the boundary (order of
    /// `Branch::ALL`).
    floors: [f64; 6],
    /// Upper bounds of each descending branch while it is on the boundary.
    ceilings: [f64; 6],
}

/// Most vertices of one branch: S and I depend on five parameters.
const MAX_VERTICES: usize = 32;

/// The lines `u = slope · v + intercept` of one branch at the vertices of its parameters.
/// Each branch value is, at fixed v, monotone in each of its parameters separately (affine
/// for R, L, T, B; linear-fractional through the corner for S and I), so its range over the
/// box is spanned by these vertices: `min_k` and `max_k` of the lines are the exact bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
struct VertexLines {
    slope: [f64; MAX_VERTICES],
    intercept: [f64; MAX_VERTICES],
    len: usize,
}

impl VertexLines {
    fn new(parameters: &ParameterBox, nominal: HysteresisCoefficients, branch: Branch) -> Self {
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
        lines
    }

    /// `(min, max)` of the lines at v, widened by a rounding margin of `16 ε` relative.
    #[inline]
    fn range(&self, v: f64) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        let mut scale = 0.0_f64;
        // Invariant: `len ≤ MAX_VERTICES`, by `VertexLines::new` (at most five parameters,
        // 2⁵ vertices).
        #[allow(clippy::indexing_slicing)]
        let (slopes, intercepts) = (&self.slope[..self.len], &self.intercept[..self.len]);
        for (&slope, &intercept) in slopes.iter().zip(intercepts) {
            let value = slope * v + intercept;
            lo = lo.min(value);
            hi = hi.max(value);
            scale = scale.max(intercept.abs() + (slope * v).abs());
        }
        let margin = 16.0 * f64::EPSILON * scale;
        (lo - margin, hi + margin)
    }
}

/// The ranges over the box of a corner's abscissa and ordinate.
fn corner_range(
    parameters: &ParameterBox,
    which: [Parameter; 4],
    corner: fn(&HysteresisCoefficients) -> Point,
) -> Option<(Range, Range)> {
    let nominal = parameters.nominal().coefficients()?;
    let mut v = Range {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };
    let mut u = v;
    for vertex in 0..16_u32 {
        let mut k = nominal;
        for (bit, &p) in which.iter().enumerate() {
            let sign = if vertex & (1 << bit) == 0 { -1.0 } else { 1.0 };
            k = k.with(p, nominal.get(p) + sign * parameters.radius(p));
        }
        let point = corner(&k);
        v = Range {
            lo: v.lo.min(point.v),
            hi: v.hi.max(point.v),
        };
        u = Range {
            lo: u.lo.min(point.u),
            hi: u.hi.max(point.u),
        };
    }
    // Rounding margin of the corner formulas.
    let widen = |r: Range| {
        let margin = 16.0 * f64::EPSILON * r.lo.abs().max(r.hi.abs()).max(1.0);
        Range {
            lo: r.lo - margin,
            hi: r.hi + margin,
        }
    };
    Some((widen(v), widen(u)))
}

fn sorted(values: [f64; 6]) -> [f64; 6] {
    let mut v = values;
    v.sort_by(f64::total_cmp);
    v
}

impl HysteresisEnvelope {
    /// The envelopes of `parameters`. `role` and `channel` only label the error.
    ///
    /// # Errors
    /// [`ControlError::UnsupportedHysteresis`] if the nominal set has no corners (a box is
    /// always built from finite coefficients, so this does not happen in practice).
    pub fn new(
        parameters: ParameterBox,
        role: &'static str,
        channel: usize,
    ) -> Result<Self, ControlError> {
        use Parameter::*;
        let unsupported = || ControlError::UnsupportedHysteresis {
            role,
            channel,
            reason: "the loop has no corners (backlash case); give finite top and bottom lines",
        };
        let (bl, bl_u) = corner_range(&parameters, [CL, CB, ML, MB], |k| k.bottom_left())
            .ok_or_else(unsupported)?;
        let (br, br_u) = corner_range(&parameters, [CR, CB, MR, MB], |k| k.bottom_right())
            .ok_or_else(unsupported)?;
        let (tr, tr_u) = corner_range(&parameters, [CR, CT, MR, MT], |k| k.top_right())
            .ok_or_else(unsupported)?;
        let (tl, tl_u) = corner_range(&parameters, [CL, CT, ML, MT], |k| k.top_left())
            .ok_or_else(unsupported)?;
        let nominal = parameters
            .nominal()
            .coefficients()
            .ok_or_else(unsupported)?;
        let lines = Branch::ALL.map(|b| VertexLines::new(&parameters, nominal, b));
        Ok(Self {
            parameters,
            bottom_left: bl,
            bottom_right: br,
            top_right: tr,
            top_left: tl,
            ascending_breaks: sorted([bl.lo, bl.hi, br.lo, br.hi, tr.lo, tr.hi]),
            descending_breaks: sorted([bl.lo, bl.hi, tl.lo, tl.hi, tr.lo, tr.hi]),
            lines,
            // On the ascending boundary B starts at P_bl, R at P_br, S at P_tr (nondecreasing):
            // their values while active are at least the lowest of those corners. On the
            // descending one I ends at P_bl, L at P_tl, T at P_tr: at most the highest.
            floors: [
                br_u.lo,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
                bl_u.lo,
                tr_u.lo,
                f64::NEG_INFINITY,
            ],
            ceilings: [
                f64::INFINITY,
                tl_u.hi,
                tr_u.hi,
                f64::INFINITY,
                f64::INFINITY,
                bl_u.hi,
            ],
        })
    }

    /// The parameter box.
    pub fn parameters(&self) -> &ParameterBox {
        &self.parameters
    }

    /// The range over the box of the abscissae of `[P_tl, P_br, P_tr, P_bl]`, the extremal
    /// points `v1 … v4` of law (10), as `(lowest, highest)` pairs.
    pub fn extremal_point_ranges(&self) -> [(f64, f64); 4] {
        [
            self.top_left,
            self.bottom_right,
            self.top_right,
            self.bottom_left,
        ]
        .map(|r| (r.lo, r.hi))
    }

    /// Whether branch `b` of `side` may be on the boundary at some v of the open region
    /// `(a, z)` between consecutive breaks (the region is identified by a point inside it).
    fn active(&self, side: Side, branch: Branch, v: f64) -> bool {
        let (bl, br, tr, tl) = (
            self.bottom_left,
            self.bottom_right,
            self.top_right,
            self.top_left,
        );
        match (side, branch) {
            (_, Branch::Inferior) => v <= bl.hi,
            (_, Branch::Superior) => v >= tr.lo,
            (Side::Ascending, Branch::Bottom) => v >= bl.lo && v <= br.hi,
            (Side::Ascending, Branch::Right) => v >= br.lo && v <= tr.hi,
            (Side::Descending, Branch::Left) => v >= bl.lo && v <= tl.hi,
            (Side::Descending, Branch::Top) => v >= tl.lo && v <= tr.hi,
            _ => false,
        }
    }

    /// The vertex lines, floor and ceiling of `branch` (stored in the order of `Branch::ALL`).
    #[inline]
    fn branch_bounds(&self, branch: Branch) -> (&VertexLines, f64, f64) {
        let (lines, floors, ceilings) = (&self.lines, &self.floors, &self.ceilings);
        match branch {
            Branch::Right => (&lines[0], floors[0], ceilings[0]),
            Branch::Left => (&lines[1], floors[1], ceilings[1]),
            Branch::Top => (&lines[2], floors[2], ceilings[2]),
            Branch::Bottom => (&lines[3], floors[3], ceilings[3]),
            Branch::Superior => (&lines[4], floors[4], ceilings[4]),
            Branch::Inferior => (&lines[5], floors[5], ceilings[5]),
        }
    }

    /// The envelope of `side` at `v`, with the active set of the region containing `probe`.
    fn envelope_in(&self, side: Side, probe: f64, v: f64) -> f64 {
        let branches: [Branch; 4] = match side {
            Side::Ascending => [
                Branch::Inferior,
                Branch::Bottom,
                Branch::Right,
                Branch::Superior,
            ],
            Side::Descending => [
                Branch::Inferior,
                Branch::Left,
                Branch::Top,
                Branch::Superior,
            ],
        };
        let mut value = match side {
            Side::Ascending => f64::INFINITY,
            Side::Descending => f64::NEG_INFINITY,
        };
        for b in branches {
            if !self.active(side, b, probe) {
                continue;
            }
            let (lines, floor, ceiling) = self.branch_bounds(b);
            let (lo, hi) = lines.range(v);
            value = match side {
                Side::Ascending => value.min(lo.max(floor)),
                Side::Descending => value.max(hi.min(ceiling)),
            };
        }
        value
    }

    /// `L(v)`: a lower bound of `F_asc,p(v)` for every p in the box (at a corner-range end
    /// the branches of both neighbouring regions count).
    pub fn lower(&self, v: f64) -> f64 {
        self.pointwise(Side::Ascending, v)
    }

    /// `U(v)`: an upper bound of `F_desc,p(v)` for every p in the box.
    pub fn upper(&self, v: f64) -> f64 {
        self.pointwise(Side::Descending, v)
    }

    fn pointwise(&self, side: Side, v: f64) -> f64 {
        let eps = 1e-12 * v.abs().max(1.0);
        let (a, b) = (
            self.envelope_in(side, v - eps, v),
            self.envelope_in(side, v + eps, v),
        );
        match side {
            Side::Ascending => a.min(b),
            Side::Descending => a.max(b),
        }
    }

    fn regions(&self, side: Side) -> [(f64, f64); 7] {
        let b = match side {
            Side::Ascending => self.ascending_breaks,
            Side::Descending => self.descending_breaks,
        };
        [
            (f64::NEG_INFINITY, b[0]),
            (b[0], b[1]),
            (b[1], b[2]),
            (b[2], b[3]),
            (b[3], b[4]),
            (b[4], b[5]),
            (b[5], f64::INFINITY),
        ]
    }

    /// The smallest v at which the envelope of `side` reaches `target` (scanning regions
    /// left to right), or `None` if no bracket reaches it.
    fn first_at_least(&self, side: Side, target: f64) -> Option<f64> {
        for (a, z) in self.regions(side) {
            if a >= z {
                continue;
            }
            let probe = interior(a, z);
            let g = |v: f64| self.envelope_in(side, probe, v);
            let z_eval = if z.is_finite() {
                z
            } else {
                expand(a.max(-1.0), 1.0, |v| g(v) >= target)?
            };
            if g(z_eval) < target {
                continue;
            }
            let a_eval = if a.is_finite() {
                a
            } else {
                expand(z_eval.min(1.0), -1.0, |v| g(v) < target)?
            };
            if g(a_eval) >= target {
                return Some(inside(a_eval, a, z));
            }
            return Some(inside(bisect(a_eval, z_eval, |v| g(v) >= target), a, z));
        }
        None
    }

    /// The largest v at which the envelope of `side` is at most `target` (scanning regions
    /// right to left), or `None`.
    fn last_at_most(&self, side: Side, target: f64) -> Option<f64> {
        for (a, z) in self.regions(side).into_iter().rev() {
            if a >= z {
                continue;
            }
            let probe = interior(a, z);
            let g = |v: f64| self.envelope_in(side, probe, v);
            let a_eval = if a.is_finite() {
                a
            } else {
                expand(z.min(1.0), -1.0, |v| g(v) <= target)?
            };
            if g(a_eval) > target {
                continue;
            }
            let z_eval = if z.is_finite() {
                z
            } else {
                expand(a_eval.max(-1.0), 1.0, |v| g(v) > target)?
            };
            if g(z_eval) <= target {
                return Some(inside(z_eval, a, z));
            }
            // Largest v with g(v) ≤ target: the bisection keeps `ok(lo)`.
            let mut lo = a_eval;
            let mut hi = z_eval;
            for _ in 0..BISECTION_STEPS {
                let mid = 0.5 * (lo + hi);
                // Converged to adjacent floats: further steps would change nothing.
                if mid <= lo || mid >= hi {
                    break;
                }
                if g(mid) <= target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(inside(lo, a, z));
        }
        None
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

    /// `sup (U − L)` over a grid of `samples` points on `[−range, range]` plus every corner
    /// range end inside it: the largest vertical width of the uncertain loop, which bounds
    /// `|u − û|` between the true element and the nominal one driven by the same input.
    pub fn largest_width(&self, range: f64, samples: usize) -> f64 {
        let n = samples.max(2);
        let grid = (0..n).map(|k| -range + 2.0 * range * k as f64 / (n - 1) as f64);
        let breaks = self
            .ascending_breaks
            .into_iter()
            .chain(self.descending_breaks);
        grid.chain(breaks.filter(|b| b.abs() <= range))
            .map(|v| self.upper(v) - self.lower(v))
            .fold(0.0, f64::max)
    }
}

/// Moves a point off the ends of its region `[a, z]` by more than the probe offset of
/// [`HysteresisEnvelope::lower`], so that the pointwise envelope at the returned point uses
/// this region's branches only (at a region end the neighbour's branches count too). The
/// envelopes are continuous within a region, so the move changes the value by about 1e-10.
fn inside(v: f64, a: f64, z: f64) -> f64 {
    let eps = 1e-10 * v.abs().max(1.0);
    let v = if a.is_finite() { v.max(a + eps) } else { v };
    if z.is_finite() { v.min(z - eps) } else { v }
}

fn interior(a: f64, z: f64) -> f64 {
    match (a.is_finite(), z.is_finite()) {
        (true, true) => 0.5 * (a + z),
        (false, true) => z - 1.0,
        (true, false) => a + 1.0,
        (false, false) => 0.0,
    }
}

/// Moves from `start` in `direction` with doubling steps until `done`, returning that point.
fn expand(start: f64, direction: f64, done: impl Fn(f64) -> bool) -> Option<f64> {
    let mut step = 1.0;
    let mut v = start;
    for _ in 0..BRACKET_DOUBLINGS {
        if done(v) {
            return Some(v);
        }
        v = start + direction * step;
        step *= 2.0;
    }
    None
}

/// The smallest point of `[lo, hi]` where the monotone predicate turns true (`ok(hi)` holds).
fn bisect(lo: f64, hi: f64, ok: impl Fn(f64) -> bool) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        // Converged to adjacent floats: further steps would change nothing.
        if mid <= lo || mid >= hi {
            break;
        }
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

#[cfg(test)]
mod tests {
    use super::*;
    use vs_plant::block::ScalarElement;
    use vs_plant::nonlinear::{Deviation, Hysteresis, HysteresisParams};

    fn nominal() -> HysteresisCoefficients {
        HysteresisCoefficients {
            m_t: 0.2,
            m_l: 2.5,
            m_r: 2.0,
            m_b: 0.1,
            m_s: 1.0,
            m_i: 1.2,
            c_t: 0.15,
            c_l: -0.08,
            c_r: 0.1,
            c_b: -0.2,
        }
    }

    fn uncertain() -> ParameterBox {
        let mut d = Vec::new();
        for p in Parameter::ALL {
            let r = match p {
                Parameter::CT | Parameter::CL | Parameter::CR | Parameter::CB => 0.35,
                _ => 0.15,
            };
            d.push((p, Deviation::Relative(r)));
        }
        ParameterBox::new(nominal(), &d).unwrap()
    }

    /// Vertices of the full box that are valid parameter sets (corner order may fail at a
    /// few; those are not hystereses of the model and are skipped).
    fn vertices(bx: &ParameterBox) -> Vec<HysteresisParams> {
        let k0 = nominal();
        (0..1024_u32)
            .filter_map(|vertex| {
                let mut k = k0;
                for (bit, &p) in Parameter::ALL.iter().enumerate() {
                    let s = if vertex & (1 << bit) == 0 { -1.0 } else { 1.0 };
                    k = k.with(p, k0.get(p) + s * bx.radius(p));
                }
                HysteresisParams::new(k).ok()
            })
            .collect()
    }

    #[test]
    fn envelopes_enclose_every_vertex_boundary() {
        let bx = uncertain();
        let env = HysteresisEnvelope::new(bx, "actuator", 0).unwrap();
        let sets = vertices(&bx);
        assert!(sets.len() > 500);
        for k in 0..=400 {
            let v = -2.0 + 4.0 * k as f64 / 400.0;
            for p in &sets {
                // Independent: the element's own boundaries at a vertex of the box.
                assert!(env.lower(v) <= p.ascending(v) + 1e-12, "v = {v}");
                assert!(env.upper(v) >= p.descending(v) - 1e-12, "v = {v}");
            }
        }
    }

    #[test]
    fn guaranteed_inputs_hold_for_simulated_elements() {
        let bx = uncertain();
        let env = HysteresisEnvelope::new(bx, "actuator", 0).unwrap();
        for &target in &[-1.0, -0.3, -0.1, 0.0, 0.12, 0.5, 1.5] {
            let up = env.input_guaranteeing_at_least(target).unwrap();
            let down = env.input_guaranteeing_at_most(target).unwrap();
            assert!(env.lower(up) >= target - 1e-9);
            assert!(env.upper(down) <= target + 1e-9);
            for p in vertices(&bx) {
                // Start at either extreme of the loop, then move to the guaranteed input.
                for start in [-3.0, 3.0] {
                    let mut h = Hysteresis::new(p, start, p.ascending(start)).unwrap();
                    assert!(h.step(up) >= target - 1e-9);
                    assert!(h.step(down) <= target + 1e-9);
                }
            }
        }
        // The slice of a sensor reading contains the simulated inputs.
        let (lo, hi) = env.inputs_consistent_with(0.05).unwrap();
        for p in vertices(&bx) {
            let y_low = p.descending_inverse(0.05);
            let y_high = p.ascending_inverse(0.05);
            assert!(lo <= y_low + 1e-9 && y_high <= hi + 1e-9);
        }
        assert!(env.largest_width(1.0, 101) > nominal().c_t - nominal().c_b);
    }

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
        let env = HysteresisEnvelope::new(bx, "actuator", 0).unwrap();
        let v = env.input_guaranteeing_at_least(1.0).unwrap();
        assert!((v - 1.5).abs() < 1e-9);
    }
}
