//! The uncertain parameter box of paper B's Assumption 2.3: each of the ten parameters has a
//! nominal value and a bound on its deviation (absolute, or relative to the nominal), and the
//! element provides the nominal characteristic `f̂` (the nominal [`HysteresisParams`]) and,
//! on each branch, a bound `δ̄(v) ≥ |f(v) − f̂(v)|` valid for every parameter set in the box
//! (item i) of the assumption, branch by branch).
//!
//! The bound is the radius, about the nominal value, of an interval enclosure of the branch
//! value over the box. R, L, T and B are affine in each parameter and each parameter appears
//! once, so their enclosure is the exact range. The outer branches S and I go through the
//! corners `P_tr`, `P_bl`, rational functions of the parameters; their enclosure is computed
//! by interval arithmetic (sound, possibly pessimistic). Floating-point rounding in the
//! enclosure is covered by a relative margin of `8 ε`.

use super::envelope::HysteresisEnvelope;
use super::params::{Branch, HysteresisCoefficients, HysteresisParams, Parameter};
use crate::PlantError;

/// The deviation bound of one parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Deviation {
    /// `|p − p̂| ≤ value`.
    Absolute(f64),
    /// `|p − p̂| ≤ value · |p̂|`.
    Relative(f64),
}

/// A box of hysteresis parameters around a nominal set.
///
/// ```
/// use vs_plant::nonlinear::{Branch, Deviation, HysteresisCoefficients, Parameter, ParameterBox};
/// let nominal = HysteresisCoefficients {
///     m_t: 0.2, m_l: 1.5, m_r: 1.0, m_b: 0.1, m_s: 0.5, m_i: 0.7,
///     c_t: 1.0, c_l: -0.5, c_r: 0.5, c_b: -1.0,
/// };
/// let bx = ParameterBox::new(nominal, &[(Parameter::CR, Deviation::Relative(0.25))])?;
/// // On R, u = m_r (v − c_r): only c_r is uncertain, by ±0.125, so the bound is 0.125 m_r.
/// assert!((bx.deviation_bound(Branch::Right, 3.0) - 0.125).abs() < 1e-14);
/// # Ok::<(), vs_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterBox {
    nominal: HysteresisParams,
    centre: HysteresisCoefficients,
    radius: HysteresisCoefficients,
}

impl ParameterBox {
    /// A box around `nominal`; parameters not listed in `deviations` are exact. A parameter
    /// listed twice keeps its last deviation.
    ///
    /// Every parameter set in the box must keep the slope conditions of the model:
    /// `m_r, m_l, m_s, m_i > 0`, `m_t, m_b ≥ 0`, and `m_t, m_b` below `m_l, m_r`; and the
    /// intercept conditions `c_l < c_r` and `c_b ≤ c_t`. (Corner ordering is checked for the
    /// nominal set only.)
    ///
    /// # Errors
    /// The errors of [`HysteresisParams::new`] for the nominal set;
    /// [`PlantError::InvalidParameter`] naming the deviation (`Δm_r`, …) that is negative,
    /// non-finite, or so large that the box leaves the slope or intercept conditions (for the
    /// intercepts, the deviation of the pair's member with the larger radius is named).
    pub fn new(
        nominal: HysteresisCoefficients,
        deviations: &[(Parameter, Deviation)],
    ) -> Result<Self, PlantError> {
        let params = HysteresisParams::new(nominal)?;
        let mut radius = nominal;
        for p in Parameter::ALL {
            radius = radius.with(p, 0.0);
        }
        for &(p, deviation) in deviations {
            let r = match deviation {
                Deviation::Absolute(r) => r,
                Deviation::Relative(r) => r * nominal.get(p).abs(),
            };
            if !r.is_finite() || r < 0.0 {
                return Err(PlantError::InvalidParameter {
                    name: p.deviation_name(),
                    value: r,
                    requirement: "finite and >= 0",
                });
            }
            radius = radius.with(p, r);
        }
        let low = |p: Parameter| nominal.get(p) - radius.get(p);
        let high = |p: Parameter| nominal.get(p) + radius.get(p);
        let too_large = |p: Parameter, requirement| PlantError::InvalidParameter {
            name: p.deviation_name(),
            value: radius.get(p),
            requirement,
        };
        for p in [Parameter::MR, Parameter::ML, Parameter::MS, Parameter::MI] {
            if low(p) <= 0.0 {
                return Err(too_large(p, "smaller than the nominal slope"));
            }
        }
        for p in [Parameter::MT, Parameter::MB] {
            if low(p) < 0.0 {
                return Err(too_large(p, "at most the nominal slope"));
            }
            if high(p) >= low(Parameter::ML).min(low(Parameter::MR)) {
                return Err(too_large(
                    p,
                    "small enough that the slope stays below m_l and m_r over the box",
                ));
            }
        }
        // The intercepts: every set in the box needs c_l < c_r and c_b ≤ c_t.
        let wider = |p: Parameter, q: Parameter| if radius.get(p) >= radius.get(q) { p } else { q };
        if high(Parameter::CL) >= low(Parameter::CR) {
            return Err(too_large(
                wider(Parameter::CR, Parameter::CL),
                "small enough that c_l < c_r over the box",
            ));
        }
        if high(Parameter::CB) > low(Parameter::CT) {
            return Err(too_large(
                wider(Parameter::CT, Parameter::CB),
                "small enough that c_b <= c_t over the box",
            ));
        }
        Ok(Self {
            nominal: params,
            centre: nominal,
            radius,
        })
    }

    /// The nominal parameters: the nominal characteristic `f̂`.
    pub fn nominal(&self) -> &HysteresisParams {
        &self.nominal
    }

    /// The nominal coefficients (those given to [`ParameterBox::new`]): the centre of the
    /// box. Unlike [`HysteresisParams::coefficients`] this is never `None`, since a box is
    /// always built from ten finite coefficients.
    pub fn nominal_coefficients(&self) -> HysteresisCoefficients {
        self.centre
    }

    /// The guaranteed envelopes of the box and their inverses
    /// ([`HysteresisEnvelope::new`]).
    pub fn envelope(&self) -> HysteresisEnvelope {
        HysteresisEnvelope::new(*self)
    }

    /// The deviation radius of one parameter.
    pub fn radius(&self, parameter: Parameter) -> f64 {
        self.radius.get(parameter)
    }

    /// Whether a coefficient set lies in the box.
    pub fn contains(&self, k: &HysteresisCoefficients) -> bool {
        Parameter::ALL
            .iter()
            .all(|&p| (k.get(p) - self.centre.get(p)).abs() <= self.radius.get(p))
    }

    /// The nominal branch value `f̂_b(v)`.
    pub fn nominal_branch(&self, branch: Branch, v: f64) -> f64 {
        self.centre.branch_value(branch, v)
    }

    /// A bound `δ̄_b(v) ≥ |f_b(v) − f̂_b(v)|` for every parameter set in the box.
    pub fn deviation_bound(&self, branch: Branch, v: f64) -> f64 {
        let nominal = self.nominal_branch(branch, v);
        let range = self.branch_range(branch, v);
        let radius = (range.hi - nominal).max(nominal - range.lo).max(0.0);
        radius + 8.0 * f64::EPSILON * (nominal.abs() + range.lo.abs().max(range.hi.abs()))
    }

    fn interval(&self, p: Parameter) -> Interval {
        let c = self.centre.get(p);
        let r = self.radius.get(p);
        Interval {
            lo: c - r,
            hi: c + r,
        }
    }

    fn branch_range(&self, branch: Branch, v: f64) -> Interval {
        let iv = |p| self.interval(p);
        let point = Interval::point(v);
        match branch {
            Branch::Right => iv(Parameter::MR).mul(point.sub(iv(Parameter::CR))),
            Branch::Left => iv(Parameter::ML).mul(point.sub(iv(Parameter::CL))),
            Branch::Top => iv(Parameter::MT).mul(point).add(iv(Parameter::CT)),
            Branch::Bottom => iv(Parameter::MB).mul(point).add(iv(Parameter::CB)),
            // S(v) = c_t + m_s v + (m_t − m_s) v_tr, v_tr = c_r + (m_t c_r + c_t)/(m_r − m_t).
            Branch::Superior => {
                let (m, c, slope, m_out) = (
                    iv(Parameter::MT),
                    iv(Parameter::CT),
                    iv(Parameter::MR),
                    iv(Parameter::MS),
                );
                let c_side = iv(Parameter::CR);
                let corner = c_side.add(m.mul(c_side).add(c).div_positive(slope.sub(m)));
                c.add(m_out.mul(point)).add(m.sub(m_out).mul(corner))
            }
            // I(v) = c_b + m_i v + (m_b − m_i) v_bl, v_bl = c_l + (m_b c_l + c_b)/(m_l − m_b).
            Branch::Inferior => {
                let (m, c, slope, m_out) = (
                    iv(Parameter::MB),
                    iv(Parameter::CB),
                    iv(Parameter::ML),
                    iv(Parameter::MI),
                );
                let c_side = iv(Parameter::CL);
                let corner = c_side.add(m.mul(c_side).add(c).div_positive(slope.sub(m)));
                c.add(m_out.mul(point)).add(m.sub(m_out).mul(corner))
            }
        }
    }
}

/// A closed interval `[lo, hi]` for the enclosures.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Interval {
    lo: f64,
    hi: f64,
}

impl Interval {
    fn point(x: f64) -> Self {
        Self { lo: x, hi: x }
    }

    fn add(self, o: Self) -> Self {
        Self {
            lo: self.lo + o.lo,
            hi: self.hi + o.hi,
        }
    }

    fn sub(self, o: Self) -> Self {
        Self {
            lo: self.lo - o.hi,
            hi: self.hi - o.lo,
        }
    }

    fn mul(self, o: Self) -> Self {
        let p = [
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ];
        Self {
            lo: p.iter().copied().fold(f64::INFINITY, f64::min),
            hi: p.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// Division by an interval that lies in `(0, ∞)` (guaranteed by the box's slope
    /// conditions for `m_r − m_t` and `m_l − m_b`).
    fn div_positive(self, o: Self) -> Self {
        self.mul(Self {
            lo: 1.0 / o.hi,
            hi: 1.0 / o.lo,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nominal() -> HysteresisCoefficients {
        HysteresisCoefficients {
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
        }
    }

    #[test]
    fn affine_branches_are_exact_at_vertices() {
        let bx = ParameterBox::new(
            nominal(),
            &[
                (Parameter::MR, Deviation::Absolute(0.1)),
                (Parameter::CR, Deviation::Relative(0.2)),
            ],
        )
        .unwrap();
        // The worst vertex of (m_r, c_r) at v = 2: max |m (2 − c) − 1·1.5| over
        // m ∈ {0.9, 1.1}, c ∈ {0.4, 0.6} is |1.1 · 1.6 − 1.5| = 0.26.
        assert!((bx.deviation_bound(Branch::Right, 2.0) - 0.26).abs() < 1e-14);
        assert_eq!(bx.deviation_bound(Branch::Left, 2.0), bx_zero(&bx, 2.0));
    }

    fn bx_zero(bx: &ParameterBox, v: f64) -> f64 {
        // L carries no uncertainty here, so only the rounding margin remains.
        8.0 * f64::EPSILON * 2.0 * bx.nominal_branch(Branch::Left, v).abs()
    }

    #[test]
    fn rejects_bad_deviations() {
        let err = |d: &[(Parameter, Deviation)]| match ParameterBox::new(nominal(), d) {
            Err(PlantError::InvalidParameter { name, .. }) => name,
            other => panic!("expected InvalidParameter, got {other:?}"),
        };
        assert_eq!(err(&[(Parameter::CT, Deviation::Absolute(-1.0))]), "Δc_t");
        assert_eq!(err(&[(Parameter::MS, Deviation::Relative(1.0))]), "Δm_s");
        assert_eq!(err(&[(Parameter::MT, Deviation::Absolute(0.3))]), "Δm_t");
        assert_eq!(err(&[(Parameter::MB, Deviation::Absolute(0.2))]), "Δm_b");
        assert_eq!(
            err(&[(Parameter::CR, Deviation::Relative(f64::NAN))]),
            "Δc_r"
        );
    }
}
