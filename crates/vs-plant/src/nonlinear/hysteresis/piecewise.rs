//! A continuous, nondecreasing piecewise-linear function with at most four knots and
//! strictly increasing end rays, and its two generalised inverses. It carries the boundaries
//! `F_asc`, `F_desc` and the mid-curve of the hysteresis for the inverses of
//! [`super::inverse`].

use super::params::Point;

/// Knots sorted by abscissa, then the slopes of the left and right rays (both `> 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Piecewise {
    knots: [Point; 4],
    len: usize,
    left_slope: f64,
    right_slope: f64,
}

impl Piecewise {
    /// `knots` must be sorted by `v`, nondecreasing in `u`, and non-empty.
    pub(crate) fn new(knots: &[Point], left_slope: f64, right_slope: f64) -> Self {
        let mut store = [Point { v: 0.0, u: 0.0 }; 4];
        let len = knots.len().min(4);
        store[..len].copy_from_slice(&knots[..len]);
        Self {
            knots: store,
            len,
            left_slope,
            right_slope,
        }
    }

    pub(crate) fn knots(&self) -> &[Point] {
        &self.knots[..self.len]
    }

    /// The value at `v`.
    pub(crate) fn eval(&self, v: f64) -> f64 {
        let k = self.knots();
        let first = k[0];
        let last = k[k.len() - 1];
        if v <= first.v {
            return first.u + self.left_slope * (v - first.v);
        }
        if v >= last.v {
            return last.u + self.right_slope * (v - last.v);
        }
        for w in k.windows(2) {
            if v <= w[1].v {
                return interpolate_u(w[0], w[1], v);
            }
        }
        last.u
    }

    /// The smallest v with `f(v) ≥ u`.
    pub(crate) fn first_at_least(&self, u: f64) -> f64 {
        let k = self.knots();
        let first = k[0];
        let last = k[k.len() - 1];
        if u <= first.u {
            return first.v + (u - first.u) / self.left_slope;
        }
        for w in k.windows(2) {
            if u <= w[1].u {
                // w[0].u < u ≤ w[1].u, so the segment rises strictly.
                return interpolate_v(w[0], w[1], u);
            }
        }
        last.v + (u - last.u) / self.right_slope
    }

    /// The largest v with `f(v) ≤ u`.
    pub(crate) fn last_at_most(&self, u: f64) -> f64 {
        let k = self.knots();
        let first = k[0];
        let last = k[k.len() - 1];
        if u >= last.u {
            return last.v + (u - last.u) / self.right_slope;
        }
        for w in k.windows(2).rev() {
            if u >= w[0].u {
                // w[0].u ≤ u < w[1].u.
                return interpolate_v(w[0], w[1], u);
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
            &[
                Point { v: 0.0, u: 0.0 },
                Point { v: 1.0, u: 1.0 },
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
