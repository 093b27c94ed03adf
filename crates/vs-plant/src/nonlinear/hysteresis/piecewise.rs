//! A continuous, nondecreasing piecewise-linear function with at most four knots and
//! strictly increasing end rays, and its two generalised inverses. It carries the boundaries
//! `F_asc`, `F_desc` and the mid-curve of the hysteresis for the inverses of
//! [`super::inverse`].

use super::params::Point;

/// Four knots sorted by abscissa, then the slopes of the left and right rays (both `> 0`).
///
/// A function with fewer knots repeats its last one: a segment between two equal knots is
/// never the one an evaluation or an inverse stops at (every search below has already
/// stopped at the segment ending, or the ray starting, at that knot), so the padding does not
/// change any value, and the fixed length leaves nothing to index out of bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Piecewise {
    knots: [Point; 4],
    left_slope: f64,
    right_slope: f64,
}

impl Piecewise {
    /// `knots` must be sorted by `v` and nondecreasing in `u`; fewer than four knots are
    /// given by repeating the last.
    pub(crate) fn new(knots: [Point; 4], left_slope: f64, right_slope: f64) -> Self {
        Self {
            knots,
            left_slope,
            right_slope,
        }
    }

    pub(crate) fn knots(&self) -> &[Point; 4] {
        &self.knots
    }

    /// The segments between consecutive knots, left to right.
    fn segments(&self) -> impl DoubleEndedIterator<Item = (Point, Point)> + '_ {
        self.knots
            .iter()
            .copied()
            .zip(self.knots.iter().copied().skip(1))
    }

    /// The value at `v`.
    pub(crate) fn eval(&self, v: f64) -> f64 {
        let [first, .., last] = self.knots;
        if v <= first.v {
            return first.u + self.left_slope * (v - first.v);
        }
        if v >= last.v {
            return last.u + self.right_slope * (v - last.v);
        }
        for (a, b) in self.segments() {
            if v <= b.v {
                return interpolate_u(a, b, v);
            }
        }
        last.u
    }

    /// The smallest v with `f(v) ≥ u`.
    pub(crate) fn first_at_least(&self, u: f64) -> f64 {
        let [first, .., last] = self.knots;
        if u <= first.u {
            return first.v + (u - first.u) / self.left_slope;
        }
        for (a, b) in self.segments() {
            if u <= b.u {
                // a.u < u ≤ b.u, so the segment rises strictly.
                return interpolate_v(a, b, u);
            }
        }
        last.v + (u - last.u) / self.right_slope
    }

    /// The largest v with `f(v) ≤ u`.
    pub(crate) fn last_at_most(&self, u: f64) -> f64 {
        let [first, .., last] = self.knots;
        if u >= last.u {
            return last.v + (u - last.u) / self.right_slope;
        }
        for (a, b) in self.segments().rev() {
            if u >= a.u {
                // a.u ≤ u < b.u.
                return interpolate_v(a, b, u);
            }
        }
        first.v + (u - first.u) / self.left_slope
    }
}

fn interpolate_u(a: Point, b: Point, v: f64) -> f64 {
    a.u + (b.u - a.u) * ((v - a.v) / (b.v - a.v))
}

fn interpolate_v(a: Point, b: Point, u: f64) -> f64 {
    a.v + (b.v - a.v) * ((u - a.u) / (b.u - a.u))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverses_bracket_flat_pieces() {
        let f = Piecewise::new(
            [
                Point { v: 0.0, u: 0.0 },
                Point { v: 1.0, u: 1.0 },
                Point { v: 2.0, u: 1.0 },
                Point { v: 2.0, u: 1.0 },
            ],
            1.0,
            2.0,
        );
        assert_eq!(f.eval(1.5), 1.0);
        assert_eq!(f.eval(3.0), 3.0);
        assert_eq!(f.first_at_least(1.0), 1.0);
        assert_eq!(f.last_at_most(1.0), 2.0);
        assert_eq!(f.first_at_least(0.5), 0.5);
        assert_eq!(f.last_at_most(0.5), 0.5);
        assert_eq!(f.first_at_least(-1.0), -1.0);
        assert_eq!(f.last_at_most(3.0), 3.0);
    }
}
