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
//! L, U are nondecreasing (every branch's slope exceeds its slope uncertainty). Choosing v
//! with `L(v) ≥ ū` guarantees `u ≥ ū` whatever the parameters and the state of the loop:
//! this is the "branch the actuator output is guaranteed to be on" of law (10), with the
//! margins (9) carried by the vertex lines (derivation:
//! `docs/derivations/paper-b-control-laws.md`, section 5).
//!
//! Everything above depends on the box only, so it is tabulated once, at construction: the
//! corner ranges, the regions of each side with their active branches, and the vertex lines
//! with their floors and ceilings. With the rounding margin `16 ε (C + S |v|)` (C, S the
//! largest intercept and slope magnitudes of a branch's lines) every line of a branch is,
//! on each half-line `v ≤ 0`, `v ≥ 0`, again a line, so the set where a region's envelope
//! meets a level is an intersection (commands: every branch, every line) or a union (sensor
//! slices: some branch, some line) of intervals whose ends are `(level − intercept)/slope`.
//! The inverses are these closed forms, region by region; no search runs at a sample. Per
//! region only the vertex lines that can be the extreme one somewhere on it are kept (about
//! a tenth; a line is dropped only when another beats it by more than rounding at both
//! ends). Rounding is put on the safe side: a command is confirmed by evaluating the
//! envelope at it (and moved by a few rounding steps toward the feasible side if the
//! evaluation disagrees), and a slice end is moved outward by its rounding scale, or past
//! the region clearance when it lies at a region end.

use vs_plant::nonlinear::hysteresis::Point;
use vs_plant::nonlinear::{Branch, HysteresisCoefficients, Parameter, ParameterBox};

use crate::ControlError;

/// Relative rounding margin of the envelopes: at v the vertex lines of a branch are widened
/// by `MARGIN (C + S |v|)`, C and S the largest intercept and slope magnitudes of the lines.
const MARGIN: f64 = 16.0 * f64::EPSILON;
/// Distance (relative, at least absolute for |v| < 1) kept from a region end by the
/// inverses, so that the pointwise envelope at the returned point (which looks `1e-12`
/// either side) uses that region's branches only.
const REGION_CLEARANCE: f64 = 1e-10;
/// Corrections of a closed-form inverse that the evaluated envelope does not confirm (it
/// is confirmed at once in practice; each correction doubles the step).
const CORRECTIONS: usize = 8;

/// Which boundary an envelope bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Ascending,
    Descending,
}

/// Which way an inverse compares the envelope with its target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Goal {
    /// The smallest v with envelope(v) ≥ target.
    AtLeast,
    /// The largest v with envelope(v) ≤ target.
    AtMost,
}

/// The range of one corner abscissa over the box.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Range {
    lo: f64,
    hi: f64,
}

/// An interval `[lo, hi]` of inputs, empty when `lo > hi` (or NaN).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Interval {
    lo: f64,
    hi: f64,
}

impl Interval {
    fn is_empty(&self) -> bool {
        self.lo > self.hi || self.lo.is_nan() || self.hi.is_nan()
    }

    fn meet(self, other: Interval) -> Interval {
        Interval {
            lo: self.lo.max(other.lo),
            hi: self.hi.min(other.hi),
        }
    }
}

/// One region between consecutive corner-range ends of one side, with the branches that
/// may be on the boundary inside it, computed once at design time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Region {
    /// The region's ends (the outer ones infinite).
    start: f64,
    end: f64,
    /// The part kept clear of the ends by [`REGION_CLEARANCE`] (empty for a sliver).
    interior: Interval,
    /// Whether each branch (order of `Branch::ALL`) may be on the boundary inside.
    active: [bool; 6],
    /// Largest intercept magnitude, largest slope magnitude and least positive slope of the
    /// active branches' vertex lines: the scale of the rounding of an inverse.
    intercept_scale: f64,
    slope_scale: f64,
    least_slope: f64,
    /// For each branch, the lines (bit k for line k) that may be the extreme one of the
    /// side (lowest on the ascending side, highest on the descending one) somewhere on the
    /// closed region; every other line is beaten by one of these by more than rounding at
    /// both ends, hence everywhere between. The inverses solve with these lines only.
    kept: [u32; 6],
    /// Whether the envelope is nondecreasing on the region with its margin (every active
    /// line rises by more than the margin's slope): then a region that does not meet the
    /// level at its easy end is skipped after one evaluation.
    monotone: bool,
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
    /// The seven regions of each side, left to right.
    ascending_regions: [Region; 7],
    descending_regions: [Region; 7],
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
    /// `max_k |intercept_k|` and `max_k |slope_k|`, the scales of the rounding margin.
    intercept_scale: f64,
    slope_scale: f64,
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
    fn iter(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.slope
            .iter()
            .copied()
            .zip(self.intercept.iter().copied())
            .take(self.len)
    }

    /// The lines of `mask` (bit k for line k).
    fn iter_kept(&self, mask: u32) -> impl Iterator<Item = (f64, f64)> + '_ {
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
    fn range_kept(&self, v: f64, mask: u32) -> (f64, f64) {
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
    fn extreme_lines(&self, side: Side, start: f64, end: f64) -> u32 {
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
    fn range(&self, v: f64) -> (f64, f64) {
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
    fn line_set(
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

/// How far beyond a region end its kept lines stay valid: ten times the probe offset of
/// the pointwise envelope.
fn reach(v: f64) -> f64 {
    1e-11 * v.abs().max(1.0)
}

/// The clearance kept from a region end at `v`.
fn clearance(v: f64) -> f64 {
    REGION_CLEARANCE * v.abs().max(1.0)
}

fn interior(a: f64, z: f64) -> f64 {
    match (a.is_finite(), z.is_finite()) {
        (true, true) => 0.5 * (a + z),
        (false, true) => z - 1.0,
        (true, false) => a + 1.0,
        (false, false) => 0.0,
    }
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
        let blank = Region {
            start: 0.0,
            end: 0.0,
            interior: Interval { lo: 0.0, hi: 0.0 },
            active: [false; 6],
            intercept_scale: 0.0,
            slope_scale: 0.0,
            least_slope: 0.0,
            monotone: false,
            kept: [0; 6],
        };
        let mut envelope = Self {
            parameters,
            bottom_left: bl,
            bottom_right: br,
            top_right: tr,
            top_left: tl,
            ascending_breaks: sorted([bl.lo, bl.hi, br.lo, br.hi, tr.lo, tr.hi]),
            descending_breaks: sorted([bl.lo, bl.hi, tl.lo, tl.hi, tr.lo, tr.hi]),
            ascending_regions: [blank; 7],
            descending_regions: [blank; 7],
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
        };
        envelope.ascending_regions = envelope.tabulate(Side::Ascending);
        envelope.descending_regions = envelope.tabulate(Side::Descending);
        Ok(envelope)
    }

    /// The regions of `side` with their active branches and rounding scales.
    fn tabulate(&self, side: Side) -> [Region; 7] {
        let [b0, b1, b2, b3, b4, b5] = match side {
            Side::Ascending => self.ascending_breaks,
            Side::Descending => self.descending_breaks,
        };
        let ends = [
            (f64::NEG_INFINITY, b0),
            (b0, b1),
            (b1, b2),
            (b2, b3),
            (b3, b4),
            (b4, b5),
            (b5, f64::INFINITY),
        ];
        ends.map(|(start, end)| {
            let active = self.active_mask(side, interior(start, end));
            let mut region = Region {
                start,
                end,
                interior: Interval {
                    lo: if start.is_finite() {
                        start + clearance(start)
                    } else {
                        start
                    },
                    hi: if end.is_finite() {
                        end - clearance(end)
                    } else {
                        end
                    },
                },
                active,
                intercept_scale: 0.0,
                slope_scale: 0.0,
                least_slope: f64::INFINITY,
                monotone: true,
                kept: [0; 6],
            };
            for ((kept, lines), _) in region
                .kept
                .iter_mut()
                .zip(&self.lines)
                .zip(active)
                .filter(|(_, on)| *on)
            {
                // Valid a little beyond the ends, where the pointwise envelope looks.
                *kept = lines.extreme_lines(side, start - reach(start), end + reach(end));
            }
            for (lines, _) in self.lines.iter().zip(active).filter(|(_, on)| *on) {
                region.intercept_scale = region.intercept_scale.max(lines.intercept_scale);
                region.slope_scale = region.slope_scale.max(lines.slope_scale);
                for (slope, _) in lines.iter() {
                    if slope > 0.0 {
                        region.least_slope = region.least_slope.min(slope);
                    }
                    region.monotone &= slope >= 2.0 * MARGIN * lines.slope_scale;
                }
            }
            region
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

    /// Whether each branch of `side` (order of `Branch::ALL`) may be on the boundary at some
    /// v of the open region between consecutive breaks that contains `probe`.
    fn active_mask(&self, side: Side, probe: f64) -> [bool; 6] {
        let (bl, br, tr, tl) = (
            self.bottom_left,
            self.bottom_right,
            self.top_right,
            self.top_left,
        );
        let v = probe;
        Branch::ALL.map(|branch| match (side, branch) {
            (_, Branch::Inferior) => v <= bl.hi,
            (_, Branch::Superior) => v >= tr.lo,
            (Side::Ascending, Branch::Bottom) => v >= bl.lo && v <= br.hi,
            (Side::Ascending, Branch::Right) => v >= br.lo && v <= tr.hi,
            (Side::Descending, Branch::Left) => v >= bl.lo && v <= tl.hi,
            (Side::Descending, Branch::Top) => v >= tl.lo && v <= tr.hi,
            _ => false,
        })
    }

    /// The active branches' lines with their floor (ascending side) or ceiling.
    fn active_branches<'a>(
        &'a self,
        side: Side,
        active: &'a [bool; 6],
    ) -> impl Iterator<Item = (&'a VertexLines, f64)> + 'a {
        let clamps = match side {
            Side::Ascending => &self.floors,
            Side::Descending => &self.ceilings,
        };
        self.lines
            .iter()
            .zip(clamps.iter().copied())
            .zip(active.iter())
            .filter(|(_, on)| **on)
            .map(|(pair, _)| pair)
    }

    /// The active branches of `region` with their clamp and kept lines.
    fn region_branches<'a>(
        &'a self,
        side: Side,
        region: &'a Region,
    ) -> impl Iterator<Item = ((&'a VertexLines, f64), &'a u32)> + 'a {
        let clamps = match side {
            Side::Ascending => &self.floors,
            Side::Descending => &self.ceilings,
        };
        self.lines
            .iter()
            .zip(clamps.iter().copied())
            .zip(region.kept.iter())
            .zip(region.active.iter())
            .filter(|(_, on)| **on)
            .map(|(item, _)| item)
    }

    /// The envelope of `region` at `v` (within the region's reach), from its kept lines.
    fn envelope_in(&self, side: Side, region: &Region, v: f64) -> f64 {
        let mut value = match side {
            Side::Ascending => f64::INFINITY,
            Side::Descending => f64::NEG_INFINITY,
        };
        for ((lines, clamp), &kept) in self.region_branches(side, region) {
            let (lo, hi) = lines.range_kept(v, kept);
            value = match side {
                Side::Ascending => value.min(lo.max(clamp)),
                Side::Descending => value.max(hi.min(clamp)),
            };
        }
        value
    }

    /// The envelope of `side` at `v` with the branches active at `probe`: those of the
    /// region strictly containing it (kept lines), or at a break itself, of both sides.
    fn envelope_at(&self, side: Side, probe: f64, v: f64) -> f64 {
        match self
            .regions(side)
            .iter()
            .find(|r| probe > r.start && probe < r.end)
        {
            Some(region) => self.envelope_in(side, region, v),
            None => self.envelope_with(side, &self.active_mask(side, probe), v),
        }
    }

    /// The envelope of `side` at `v` with the active branches `active`.
    fn envelope_with(&self, side: Side, active: &[bool; 6], v: f64) -> f64 {
        let mut value = match side {
            Side::Ascending => f64::INFINITY,
            Side::Descending => f64::NEG_INFINITY,
        };
        for (lines, clamp) in self.active_branches(side, active) {
            let (lo, hi) = lines.range(v);
            value = match side {
                Side::Ascending => value.min(lo.max(clamp)),
                Side::Descending => value.max(hi.min(clamp)),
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
            self.envelope_at(side, v - eps, v),
            self.envelope_at(side, v + eps, v),
        );
        match side {
            Side::Ascending => a.min(b),
            Side::Descending => a.max(b),
        }
    }

    fn regions(&self, side: Side) -> &[Region; 7] {
        match side {
            Side::Ascending => &self.ascending_regions,
            Side::Descending => &self.descending_regions,
        }
    }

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

    /// The inverses as they were computed before the closed forms: a bisection of the
    /// region's envelope to float resolution (an independent route to the same points).
    mod bisection {
        use super::super::{Goal, HysteresisEnvelope, Region, Side};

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

    fn sensor_box() -> ParameterBox {
        let k = HysteresisCoefficients {
            m_t: 0.3,
            m_l: 1.2,
            m_r: 1.0,
            m_b: 0.25,
            m_s: 1.0,
            m_i: 1.0,
            c_t: 0.02,
            c_l: -0.02,
            c_r: 0.02,
            c_b: -0.02,
        };
        let mut d = Vec::new();
        for p in Parameter::ALL {
            let r = match p {
                Parameter::CT | Parameter::CL | Parameter::CR | Parameter::CB => 0.35,
                _ => 0.15,
            };
            d.push((p, Deviation::Relative(r)));
        }
        ParameterBox::new(k, &d).unwrap()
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
            let env = HysteresisEnvelope::new(bx, "actuator", 0).unwrap();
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

    #[test]
    fn random_commands_hold_for_simulated_vertex_elements() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let bx = uncertain();
        let env = HysteresisEnvelope::new(bx, "actuator", 0).unwrap();
        let sets = vertices(&bx);
        for _ in 0..40 {
            let target = rng.random_range(-2.0..2.0);
            let up = env.input_guaranteeing_at_least(target).unwrap();
            let down = env.input_guaranteeing_at_most(target).unwrap();
            for p in &sets {
                // Independent of the envelope: the element's own boundaries and motion.
                assert!(p.ascending(up) >= target - 1e-12);
                assert!(p.descending(down) <= target + 1e-12);
                let start = rng.random_range(-3.0..3.0);
                let mut h = Hysteresis::new(*p, start, p.descending(start)).unwrap();
                assert!(h.step(up) >= target - 1e-12);
                assert!(h.step(down) <= target + 1e-12);
            }
            // The slice of a reading contains every vertex's consistent inputs.
            let w = 0.5 * target;
            let (lo, hi) = env.inputs_consistent_with(w).unwrap();
            for p in &sets {
                let margin = 1e-12;
                assert!(lo <= p.descending_inverse(w) + margin);
                assert!(p.ascending_inverse(w) <= hi + margin);
            }
        }
    }

    #[test]
    fn kept_lines_give_the_extreme_of_all_lines_on_their_region() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for bx in [uncertain(), sensor_box()] {
            let env = HysteresisEnvelope::new(bx, "actuator", 0).unwrap();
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
