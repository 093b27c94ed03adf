//! The raw vocabulary of paper B's extended hysteresis (Section II, Fig. 2): the ten
//! parameters, the six straight branches, points and corners, and the unvalidated
//! coefficient set with the corner and branch formulas (`P_tr = R ∩ T`, `P_tl = T ∩ L`,
//! `P_bl = L ∩ B`, `P_br = B ∩ R`; S through `P_tr` with slope `m_s`, I through `P_bl` with
//! slope `m_i`). Validation lives in [`super::params`].

/// One of the ten parameters of the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Parameter {
    /// Slope `m_t` of the top line.
    MT,
    /// Slope `m_l` of the left line.
    ML,
    /// Slope `m_r` of the right line.
    MR,
    /// Slope `m_b` of the bottom line.
    MB,
    /// Slope `m_s` of the superior outer branch.
    MS,
    /// Slope `m_i` of the inferior outer branch.
    MI,
    /// Intercept `c_t` of the top line with the u axis.
    CT,
    /// Intersection `c_l` of the left line with the v axis.
    CL,
    /// Intersection `c_r` of the right line with the v axis.
    CR,
    /// Intercept `c_b` of the bottom line with the u axis.
    CB,
}

impl Parameter {
    /// All ten parameters, in the order of [`HysteresisCoefficients`].
    pub const ALL: [Parameter; 10] = [
        Parameter::MT,
        Parameter::ML,
        Parameter::MR,
        Parameter::MB,
        Parameter::MS,
        Parameter::MI,
        Parameter::CT,
        Parameter::CL,
        Parameter::CR,
        Parameter::CB,
    ];

    /// The paper's symbol.
    pub fn name(self) -> &'static str {
        match self {
            Parameter::MT => "m_t",
            Parameter::ML => "m_l",
            Parameter::MR => "m_r",
            Parameter::MB => "m_b",
            Parameter::MS => "m_s",
            Parameter::MI => "m_i",
            Parameter::CT => "c_t",
            Parameter::CL => "c_l",
            Parameter::CR => "c_r",
            Parameter::CB => "c_b",
        }
    }

    /// The name of this parameter's deviation bound (`Δm_t`, …).
    pub fn deviation_name(self) -> &'static str {
        match self {
            Parameter::MT => "Δm_t",
            Parameter::ML => "Δm_l",
            Parameter::MR => "Δm_r",
            Parameter::MB => "Δm_b",
            Parameter::MS => "Δm_s",
            Parameter::MI => "Δm_i",
            Parameter::CT => "Δc_t",
            Parameter::CL => "Δc_l",
            Parameter::CR => "Δc_r",
            Parameter::CB => "Δc_b",
        }
    }
}

/// One straight branch of the characteristic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Branch {
    /// The right line R, `u = m_r (v − c_r)`.
    Right,
    /// The left line L, `u = m_l (v − c_l)`.
    Left,
    /// The top line T, `u = m_t v + c_t`.
    Top,
    /// The bottom line B, `u = m_b v + c_b`.
    Bottom,
    /// The superior outer branch S through `P_tr` with slope `m_s`.
    Superior,
    /// The inferior outer branch I through `P_bl` with slope `m_i`.
    Inferior,
}

impl Branch {
    /// All six branches.
    pub const ALL: [Branch; 6] = [
        Branch::Right,
        Branch::Left,
        Branch::Top,
        Branch::Bottom,
        Branch::Superior,
        Branch::Inferior,
    ];

    /// The branch's letter as in the model description.
    pub fn name(self) -> &'static str {
        match self {
            Branch::Right => "R",
            Branch::Left => "L",
            Branch::Top => "T",
            Branch::Bottom => "B",
            Branch::Superior => "S",
            Branch::Inferior => "I",
        }
    }
}

/// A point `(v, u)` of the input–output plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Input v.
    pub v: f64,
    /// Output u.
    pub u: f64,
}

/// The four corners of a bounded loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corners {
    /// `P_tr = R ∩ T`.
    pub top_right: Point,
    /// `P_tl = T ∩ L`.
    pub top_left: Point,
    /// `P_bl = L ∩ B`.
    pub bottom_left: Point,
    /// `P_br = B ∩ R`.
    pub bottom_right: Point,
}

/// The ten raw coefficients, unvalidated: the input of [`HysteresisParams::new`](super::HysteresisParams::new) and the
/// points of a [`ParameterBox`](super::ParameterBox).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HysteresisCoefficients {
    /// Slope `m_t ≥ 0` of the top line T.
    pub m_t: f64,
    /// Slope `m_l > 0` of the left line L.
    pub m_l: f64,
    /// Slope `m_r > 0` of the right line R.
    pub m_r: f64,
    /// Slope `m_b ≥ 0` of the bottom line B.
    pub m_b: f64,
    /// Slope `m_s > 0` of the superior outer branch S.
    pub m_s: f64,
    /// Slope `m_i > 0` of the inferior outer branch I.
    pub m_i: f64,
    /// Intercept `c_t` of T with the u axis.
    pub c_t: f64,
    /// Intersection `c_l` of L with the v axis.
    pub c_l: f64,
    /// Intersection `c_r` of R with the v axis.
    pub c_r: f64,
    /// Intercept `c_b` of B with the u axis.
    pub c_b: f64,
}

impl HysteresisCoefficients {
    /// The value of one parameter.
    pub fn get(&self, parameter: Parameter) -> f64 {
        match parameter {
            Parameter::MT => self.m_t,
            Parameter::ML => self.m_l,
            Parameter::MR => self.m_r,
            Parameter::MB => self.m_b,
            Parameter::MS => self.m_s,
            Parameter::MI => self.m_i,
            Parameter::CT => self.c_t,
            Parameter::CL => self.c_l,
            Parameter::CR => self.c_r,
            Parameter::CB => self.c_b,
        }
    }

    /// The coefficients with one parameter replaced.
    pub fn with(mut self, parameter: Parameter, value: f64) -> Self {
        let slot = match parameter {
            Parameter::MT => &mut self.m_t,
            Parameter::ML => &mut self.m_l,
            Parameter::MR => &mut self.m_r,
            Parameter::MB => &mut self.m_b,
            Parameter::MS => &mut self.m_s,
            Parameter::MI => &mut self.m_i,
            Parameter::CT => &mut self.c_t,
            Parameter::CL => &mut self.c_l,
            Parameter::CR => &mut self.c_r,
            Parameter::CB => &mut self.c_b,
        };
        *slot = value;
        self
    }

    /// `P_tr = R ∩ T`, written `v = c_r + (m_t c_r + c_t)/(m_r − m_t)` so that it is exact
    /// when `m_t = c_t = 0`.
    pub fn top_right(&self) -> Point {
        let v = self.c_r + (self.m_t * self.c_r + self.c_t) / (self.m_r - self.m_t);
        Point {
            v,
            u: self.m_t * v + self.c_t,
        }
    }

    /// `P_tl = T ∩ L`.
    pub fn top_left(&self) -> Point {
        let v = self.c_l + (self.m_t * self.c_l + self.c_t) / (self.m_l - self.m_t);
        Point {
            v,
            u: self.m_t * v + self.c_t,
        }
    }

    /// `P_bl = L ∩ B`.
    pub fn bottom_left(&self) -> Point {
        let v = self.c_l + (self.m_b * self.c_l + self.c_b) / (self.m_l - self.m_b);
        Point {
            v,
            u: self.m_b * v + self.c_b,
        }
    }

    /// `P_br = B ∩ R`.
    pub fn bottom_right(&self) -> Point {
        let v = self.c_r + (self.m_b * self.c_r + self.c_b) / (self.m_r - self.m_b);
        Point {
            v,
            u: self.m_b * v + self.c_b,
        }
    }

    /// The value at `v` of one branch, extended as a full straight line (S through `P_tr`,
    /// I through `P_bl`).
    pub fn branch_value(&self, branch: Branch, v: f64) -> f64 {
        match branch {
            Branch::Right => self.m_r * (v - self.c_r),
            Branch::Left => self.m_l * (v - self.c_l),
            Branch::Top => self.m_t * v + self.c_t,
            Branch::Bottom => self.m_b * v + self.c_b,
            Branch::Superior => {
                let p = self.top_right();
                p.u + self.m_s * (v - p.v)
            }
            Branch::Inferior => {
                let p = self.bottom_left();
                p.u + self.m_i * (v - p.v)
            }
        }
    }
}
