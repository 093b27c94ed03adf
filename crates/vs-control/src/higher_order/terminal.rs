//! Terminal and non-singular terminal sliding surfaces for a second-order channel
//! `ẍ = u + d`, `|d| ≤ D` (`docs/derivations/higher-order.md`, eqs (T.1)–(T.4)):
//!
//! ```text
//! terminal (Man, Paplinski and Wu 1994):        s = ẋ + β |x|^{q/p} sgn x          (T.1)
//! non-singular (Feng, Yu and Man 2002):          s = x + β⁻¹ |ẋ|^{p/q} sgn ẋ        (T.2)
//! on s = 0 both give ẋ = −c |x|^{q/p} sgn x (c = β, resp. β^{q/p}), so x reaches 0 at
//! t = |x0|^{1−q/p} / (c (1 − q/p))                                                  (T.3)
//! u = −β (q/p) |ẋ|^{2−p/q} sgn ẋ − (D + η) sgn s  (non-singular law)                (T.4)
//! ```
//!
//! p, q are odd positive integers with `1 < p/q < 2`; the powers are written on |·| with the
//! sign restored, which equals the odd-integer-ratio power on the reals. The law (T.4) needs
//! no `|x|^{q/p − 1}` term, hence no singularity at x = 0 with ẋ ≠ 0; under it
//! `s ṡ ≤ −β⁻¹ (p/q) |ẋ|^{p/q − 1} η |s|`.

use nalgebra::SVector;

use crate::sliding_mode::numerics::{non_negative, positive};
use crate::sliding_mode::switching_function::sign;
use crate::{ControlError, Controller, LoopMeasurement};

/// `|x|^a sgn x`.
#[inline]
fn signed_power(x: f64, a: f64) -> f64 {
    x.abs().powf(a) * sign(x)
}

/// The exponent pair p, q: odd, positive, `1 < p/q < 2`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TerminalExponents {
    p: u32,
    q: u32,
}

impl TerminalExponents {
    /// p and q.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"terminal exponent p/q"` (value p/q) unless
    /// p and q are odd and `q < p < 2 q`.
    pub fn new(p: u32, q: u32) -> Result<Self, ControlError> {
        if p % 2 == 1 && q % 2 == 1 && q < p && p < 2 * q {
            Ok(Self { p, q })
        } else {
            Err(ControlError::InvalidParameter {
                name: "terminal exponent p/q",
                value: f64::from(p) / f64::from(q),
                requirement: "p and q odd with 1 < p/q < 2",
            })
        }
    }

    /// p/q.
    pub fn ratio(&self) -> f64 {
        f64::from(self.p) / f64::from(self.q)
    }
}

/// The terminal surface (T.1).
pub fn terminal_surface(beta: f64, exponents: TerminalExponents, x: f64, xdot: f64) -> f64 {
    xdot + beta * signed_power(x, 1.0 / exponents.ratio())
}

/// The non-singular terminal surface (T.2).
pub fn non_singular_terminal_surface(
    beta: f64,
    exponents: TerminalExponents,
    x: f64,
    xdot: f64,
) -> f64 {
    x + signed_power(xdot, exponents.ratio()) / beta
}

/// The time (T.3) at which x reaches 0 on the surface from x0, for `c = β` (terminal) or
/// `c = β^{q/p}` (non-singular).
pub fn time_to_origin_on_surface(c: f64, exponents: TerminalExponents, x0: f64) -> f64 {
    let a = 1.0 / exponents.ratio();
    x0.abs().powf(1.0 - a) / (c * (1.0 - a))
}

/// The non-singular terminal controller (T.4), measuring `(x, ẋ)`; allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonSingularTerminalController {
    beta: f64,
    exponents: TerminalExponents,
    switching_gain: f64,
    sample_period: f64,
    last_s: f64,
}

impl NonSingularTerminalController {
    /// β, the exponents, the disturbance bound D and margin η (the switching gain is D + η),
    /// sampled at τ.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `"beta"`, `"disturbance bound"` (negative or
    /// non-finite), `"eta"` or `"sample_period"`.
    pub fn new(
        beta: f64,
        exponents: TerminalExponents,
        disturbance_bound: f64,
        eta: f64,
        sample_period: f64,
    ) -> Result<Self, ControlError> {
        let beta = positive("beta", beta)?;
        let d = non_negative("disturbance bound", disturbance_bound)?;
        let eta = positive("eta", eta)?;
        Ok(Self {
            beta,
            exponents,
            switching_gain: d + eta,
            sample_period: positive("sample_period", sample_period)?,
            last_s: 0.0,
        })
    }

    /// u of (T.4).
    pub fn control(&mut self, x: f64, xdot: f64) -> f64 {
        let r = self.exponents.ratio();
        let s = non_singular_terminal_surface(self.beta, self.exponents, x, xdot);
        self.last_s = s;
        -self.beta / r * signed_power(xdot, 2.0 - r) - self.switching_gain * sign(s)
    }

    /// The time (T.3) from x0 on s = 0 under this β.
    pub fn time_to_origin(&self, x0: f64) -> f64 {
        let c = self.beta.powf(1.0 / self.exponents.ratio());
        time_to_origin_on_surface(c, self.exponents, x0)
    }
}

impl Controller for NonSingularTerminalController {
    type Measurement = LoopMeasurement<0, 2, 0>;
    type Output = SVector<f64, 1>;

    fn sample_period(&self) -> f64 {
        self.sample_period
    }

    fn update(&mut self, measurement: &Self::Measurement) -> Self::Output {
        let y = measurement.measured_output;
        SVector::<f64, 1>::new(self.control(y.x, y.y))
    }

    fn reset(&mut self) {
        self.last_s = 0.0;
    }

    /// `S1`.
    fn diagnostic_names(&self) -> Vec<String> {
        vec!["S1".to_owned()]
    }

    fn diagnostics(&self, out: &mut [f64]) {
        if let Some(o) = out.first_mut() {
            *o = self.last_s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn motion_on_the_surfaces_reaches_the_origin_at_the_closed_form_time() {
        // Integrate ẋ = −c |x|^{q/p} sgn x (the motion on s = 0) finely and compare.
        let e = TerminalExponents::new(5, 3).unwrap();
        for (c, x0) in [(1.0, 1.0), (2.0, -0.5)] {
            let expected = time_to_origin_on_surface(c, e, x0);
            let (mut x, mut t, h) = (x0, 0.0, 1e-6);
            while x.abs() > 1e-12 && t < 10.0 {
                let step = -c * signed_power(x, 1.0 / e.ratio()) * h;
                x = if step.abs() >= x.abs() { 0.0 } else { x + step };
                t += h;
            }
            assert!((t - expected).abs() < 1e-3 * expected, "{t} vs {expected}");
        }
        // On the non-singular surface with ẋ from s = 0, the terminal one is zero too.
        let x = 0.3;
        let xdot = -(2.0_f64 * x).powf(1.0 / e.ratio());
        assert!(non_singular_terminal_surface(2.0, e, x, xdot).abs() < 1e-14);
        assert!(terminal_surface(2.0_f64.powf(1.0 / e.ratio()), e, x, xdot).abs() < 1e-14);
    }

    #[test]
    fn exponents_and_parameters_are_checked() {
        for (p, q) in [(3, 3), (4, 3), (7, 3), (5, 2)] {
            assert!(matches!(
                TerminalExponents::new(p, q),
                Err(ControlError::InvalidParameter {
                    name: "terminal exponent p/q",
                    ..
                })
            ));
        }
        let e = TerminalExponents::new(5, 3).unwrap();
        assert!(matches!(
            NonSingularTerminalController::new(0.0, e, 1.0, 0.5, 0.01),
            Err(ControlError::InvalidParameter { name: "beta", .. })
        ));
        assert!(matches!(
            NonSingularTerminalController::new(1.0, e, -1.0, 0.5, 0.01),
            Err(ControlError::InvalidParameter {
                name: "disturbance bound",
                ..
            })
        ));
        assert!(matches!(
            NonSingularTerminalController::new(1.0, e, 1.0, 0.0, 0.01),
            Err(ControlError::InvalidParameter { name: "eta", .. })
        ));
        assert!(matches!(
            NonSingularTerminalController::new(1.0, e, 1.0, 0.5, 0.0),
            Err(ControlError::InvalidParameter {
                name: "sample_period",
                ..
            })
        ));
    }
}
