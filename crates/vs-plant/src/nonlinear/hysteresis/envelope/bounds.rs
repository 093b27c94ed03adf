//! The envelopes themselves: `L(v) ≤ F_asc,p(v)` and `U(v) ≥ F_desc,p(v)` for every
//! parameter set p of the box, as the minimum (maximum) over the ascending (descending)
//! branches possibly active at v of their vertex lines, each clamped by its corner ordinates,
//! and the largest vertical width `sup (U − L)` of the uncertain loop, which bounds the
//! distance between the true element and the nominal one driven by the same input (item i)
//! of Assumption 2.3 in Parlangeli and Corradini, IEEE TAC 2005).

use super::{HysteresisEnvelope, Region, Side, VertexLines};

impl HysteresisEnvelope {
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
    pub(super) fn region_branches<'a>(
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
    pub(super) fn envelope_in(&self, side: Side, region: &Region, v: f64) -> f64 {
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
    pub(super) fn envelope_with(&self, side: Side, active: &[bool; 6], v: f64) -> f64 {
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
    use super::super::test_boxes::{nominal, uncertain, vertices};
    use super::*;

    #[test]
    fn envelopes_enclose_every_vertex_boundary() {
        let bx = uncertain();
        let env = HysteresisEnvelope::new(bx);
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
    fn largest_width_covers_the_widest_vertex_pair() {
        // Independent: on the grid the width is sampled on, the widest gap between the
        // descending boundary of one valid vertex and the ascending boundary of another.
        let bx = uncertain();
        let env = HysteresisEnvelope::new(bx);
        let sets = vertices(&bx);
        let widest = (0..101)
            .map(|k| -1.0 + 2.0 * k as f64 / 100.0)
            .map(|v| {
                let top = sets
                    .iter()
                    .map(|p| p.descending(v))
                    .fold(f64::MIN, f64::max);
                let bottom = sets.iter().map(|p| p.ascending(v)).fold(f64::MAX, f64::min);
                top - bottom
            })
            .fold(0.0, f64::max);
        let width = env.largest_width(1.0, 101);
        assert!(width >= widest - 1e-12, "{width} < {widest}");
        assert!(widest > nominal().c_t - nominal().c_b);
    }
}
