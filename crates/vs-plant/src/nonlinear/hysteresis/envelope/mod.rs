//! Guaranteed envelopes of an uncertain extended hysteresis over its parameter box, and
//! their inverses: the bounds on the output that hold for every parameter set of the box and
//! every state of the loop (item i) of Assumption 2.3 in Parlangeli and Corradini, "Output
//! zeroing of MIMO plants in the presence of actuator and sensor uncertain hysteresis
//! nonlinearities", IEEE TAC 50(9), 2005), and the inputs at which they meet a level, as the
//! command of their law (10) and the sensor slices of their Theorem 5.2 use them.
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
//! Between consecutive corner-range ends the active set is fixed and L, U are nondecreasing
//! (every branch's slope exceeds its slope uncertainty). Choosing v with `L(v) ≥ ū`
//! guarantees `u ≥ ū` whatever the parameters and the state of the loop: the "branch the
//! actuator output is guaranteed to be on" of law (10), with the margins (9) carried by the
//! vertex lines (derivation: `docs/derivations/paper-b-control-laws.md`, section 5).
//!
//! Everything above depends on the box only, so it is tabulated once, at construction: the
//! corner ranges, the regions of each side with their active branches, and the vertex lines
//! with their floors and ceilings. The work is split by operation:
//!
//! - `lines.rs`: the vertex lines of one branch, their rounding margin, the
//!   pruning to the lines that can be extreme on a region, and the closed-form solution set
//!   of one line against a level;
//! - `regions.rs`: the corner ranges over the box, the regions between their ends with the
//!   branches active in each, and the constructor [`HysteresisEnvelope::new`];
//! - `bounds.rs`: the envelopes `L`, `U` themselves ([`HysteresisEnvelope::lower`],
//!   [`HysteresisEnvelope::upper`]) and the largest width `sup (U − L)`;
//! - `inverse.rs`: the guaranteed commands and the sensor slices, in closed form region by
//!   region ([`HysteresisEnvelope::input_guaranteeing_at_least`],
//!   [`HysteresisEnvelope::input_guaranteeing_at_most`],
//!   [`HysteresisEnvelope::inputs_consistent_with`]).
//!
//! ```
//! use vs_plant::nonlinear::{Deviation, HysteresisCoefficients, Parameter, ParameterBox};
//! let nominal = HysteresisCoefficients {
//!     m_t: 0.25, m_l: 2.2, m_r: 1.8, m_b: 0.15, m_s: 1.1, m_i: 1.3,
//!     c_t: 0.18, c_l: -0.1, c_r: 0.12, c_b: -0.22,
//! };
//! let bx = ParameterBox::new(nominal, &[(Parameter::CR, Deviation::Relative(0.2))])?;
//! let envelope = bx.envelope();
//! // Holding the input at v guarantees an output of at least 0.5, whatever c_r in the box
//! // and whatever the state of the loop.
//! let v = envelope.input_guaranteeing_at_least(0.5).expect("the right line reaches 0.5");
//! assert!(envelope.lower(v) >= 0.5);
//! # Ok::<(), vs_plant::PlantError>(())
//! ```

mod bounds;
mod inverse;
mod lines;
mod regions;
#[cfg(test)]
mod test_boxes;

use super::ParameterBox;
use lines::VertexLines;

/// Relative rounding margin of the envelopes: at v the vertex lines of a branch are widened
/// by `MARGIN (C + S |v|)`, C and S the largest intercept and slope magnitudes of the lines.
const MARGIN: f64 = 16.0 * f64::EPSILON;
/// Distance (relative, at least absolute for |v| < 1) kept from a region end by the
/// inverses, so that the pointwise envelope at the returned point (which looks `1e-12`
/// either side) uses that region's branches only.
const REGION_CLEARANCE: f64 = 1e-10;

/// The clearance kept from a region end at `v`.
fn clearance(v: f64) -> f64 {
    REGION_CLEARANCE * v.abs().max(1.0)
}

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
