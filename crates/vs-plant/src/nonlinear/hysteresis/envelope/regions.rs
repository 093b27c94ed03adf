//! Construction of the envelopes: the range over the box of each corner abscissa and
//! ordinate (spanned by the 16 vertices of the corner's four parameters, each corner
//! abscissa being linear-fractional in each of them), the seven regions of each side between
//! consecutive corner-range ends with the branches that may be on the boundary inside each,
//! and the per-region tables (kept lines, rounding scales, monotonicity) that let the
//! inverses run in closed form. The corners are those of the extended hysteresis
//! (`P_tr = R ∩ T`, `P_tl = T ∩ L`, `P_bl = L ∩ B`, `P_br = B ∩ R`; Parlangeli and
//! Corradini, IEEE TAC 2005, Section II, Fig. 2); their abscissae are the extremal points
//! `v1 … v4` of their law (10).

use super::{HysteresisEnvelope, Interval, MARGIN, Range, Region, Side, VertexLines, clearance};
use crate::nonlinear::hysteresis::{
    Branch, HysteresisCoefficients, Parameter, ParameterBox, Point,
};

/// The ranges over the box of a corner's abscissa and ordinate.
fn corner_range(
    parameters: &ParameterBox,
    which: [Parameter; 4],
    corner: fn(&HysteresisCoefficients) -> Point,
) -> (Range, Range) {
    let nominal = parameters.nominal_coefficients();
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
    (widen(v), widen(u))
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

fn interior(a: f64, z: f64) -> f64 {
    match (a.is_finite(), z.is_finite()) {
        (true, true) => 0.5 * (a + z),
        (false, true) => z - 1.0,
        (true, false) => a + 1.0,
        (false, false) => 0.0,
    }
}

impl HysteresisEnvelope {
    /// The envelopes of `parameters`, tabulated once (corner ranges, regions, vertex
    /// lines); [`ParameterBox::envelope`] is the same call.
    ///
    /// It cannot fail: a box is always built from ten finite coefficients
    /// ([`ParameterBox::new`]), so its loop has the four corners the envelopes are made of
    /// (a backlash, with its top and bottom lines at infinity, cannot be a box's nominal set).
    pub fn new(parameters: ParameterBox) -> Self {
        use Parameter::*;
        let (bl, bl_u) = corner_range(&parameters, [CL, CB, ML, MB], |k| k.bottom_left());
        let (br, br_u) = corner_range(&parameters, [CR, CB, MR, MB], |k| k.bottom_right());
        let (tr, tr_u) = corner_range(&parameters, [CR, CT, MR, MT], |k| k.top_right());
        let (tl, tl_u) = corner_range(&parameters, [CL, CT, ML, MT], |k| k.top_left());
        let nominal = parameters.nominal_coefficients();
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
        envelope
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
    pub(super) fn active_mask(&self, side: Side, probe: f64) -> [bool; 6] {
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

    pub(super) fn regions(&self, side: Side) -> &[Region; 7] {
        match side {
            Side::Ascending => &self.ascending_regions,
            Side::Descending => &self.descending_regions,
        }
    }
}
