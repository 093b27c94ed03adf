//! The nonlinear elements of vs-plant: saturation, dead zone, friction, relay, backlash and the
//! extended hysteresis (general coefficients, and its backlash and dead-zone special cases),
//! built from arbitrary parameters, then driven by a sequence of inputs; and the describing
//! functions (closed-form backlash, numerical for the element built, first-order fit and its
//! inverse).
//!
//! Invariants, for every accepted element and every finite input of moderate size (|v| and
//! every parameter ≤ 1e100, so that no product can overflow):
//! - every output is finite and equals the documented characteristic recomputed here:
//!   `clamp(m v, lower, upper)`, the dead-zone lines, `F_c sign(v) + f_v v` (or tanh), the
//!   relay's two levels with its switching rule, the play operator
//!   `clamp(u_prev, m (v − D), m (v + D))`;
//! - the hysteresis output stays between its boundaries `F_asc(v) ≤ u ≤ F_desc(v)` (to a few
//!   ulps of the numbers involved); its backlash case matches the play operator and its
//!   dead-zone case the dead zone, step by step;
//! - a state read back is accepted by `set_state`;
//! - describing functions: the closed-form backlash N has `0 ≤ Re N ≤ m`, `Im N ≤ 0`,
//!   `|N| ≤ m`, and agrees with the numerical one of the play operator (≥ 128 samples per
//!   period) to 2 % of m; the numerical N of any element obeys `|N| ≤ 2√2 U / M` with U the
//!   largest output magnitude the element can reach on `[−M, M]`; a first-order fit
//!   reproduces N at ω, and the operating point of a fit gives that fit back.
//!
//! Shared by the fuzz target (`fuzz_targets/nonlinear_elements.rs`) and the test that runs seeded random
//! inputs through the same checks in `cargo test`.

use super::shared::{Num, checkable};
use arbitrary::{Arbitrary, Unstructured};
use num_complex::Complex64;
use vs_plant::block::{ElementState, ScalarElement};
use vs_plant::describing_function::{
    BacklashSine, FourierOptions, backlash_operating_point, describing_function, first_order_fit,
};
use vs_plant::nonlinear::{
    Backlash, DeadZone, Friction, FrictionSign, Hysteresis, HysteresisCoefficients,
    HysteresisParams, Relay, Saturation,
};

const MODERATE: f64 = 1e100;

#[derive(Debug, Arbitrary)]
enum Element {
    Saturation {
        lower: Num,
        upper: Num,
        slope: Option<Num>,
    },
    DeadZone {
        c_l: Num,
        c_r: Num,
        m_l: Num,
        m_r: Num,
    },
    Friction {
        coulomb: Num,
        viscous: Num,
        smooth: Option<Num>,
    },
    Relay {
        on: Num,
        off: Num,
        on_level: Num,
        off_level: Num,
        initially_on: bool,
    },
    Backlash {
        d: Num,
        m: Num,
        v0: Num,
        u0: Num,
    },
    Hysteresis {
        k: [Num; 10],
        v0: Num,
        u0: Num,
    },
    HysteresisBacklash {
        m: Num,
        d: Num,
        v0: Num,
        u0: Num,
    },
    HysteresisDeadZone {
        c_l: Num,
        c_r: Num,
        m_l: Num,
        m_r: Num,
        v0: Num,
        u0: Num,
    },
}

#[derive(Debug, Arbitrary)]
pub struct Input {
    element: Element,
    inputs: Vec<Num>,
    amplitude: Num,
    omega: Num,
    samples: u8,
    transient_periods: u8,
}

/// Finite, at most 1e100 in size, and zero or at least 1e-100 (no overflow, no underflow).
fn moderate(values: &[f64]) -> bool {
    values.iter().all(|&x| checkable(x))
}

/// A few ulps of the largest number involved.
fn ulps(values: &[f64]) -> f64 {
    64.0 * f64::EPSILON * values.iter().fold(0.0_f64, |s, x| s + x.abs())
}

fn check_hysteresis(mut h: Hysteresis, inputs: &[f64], ok_scale: bool) {
    let params = *h.params();
    let mut prev = h.state();
    for &v in inputs {
        let u = h.step(v);
        let lower = params.ascending(v);
        let upper = params.descending(v);
        if ok_scale {
            assert!(u.is_finite(), "hysteresis output {u} at v = {v}");
            let slack = ulps(&[
                lower,
                upper,
                prev.output,
                v,
                params.m_r() * v,
                params.m_l() * v,
            ]) + ulps(&[params.m_r() * params.c_r(), params.m_l() * params.c_l()]);
            assert!(
                u >= lower - slack && u <= upper + slack,
                "hysteresis output {u} at v = {v} outside [F_asc, F_desc] = [{lower}, {upper}] \
                 (from {prev:?})"
            );
        }
        let state = h.state();
        assert_eq!(state.input, v);
        assert_eq!(state.output, u);
        if ok_scale {
            assert!(
                h.set_state(state).is_ok(),
                "state {state:?} read back is refused"
            );
        }
        prev = state;
    }
}

fn check_describing_function<E: ScalarElement>(
    element: &mut E,
    bound: impl Fn(f64) -> f64,
    input: &Input,
    scale_ok: bool,
) {
    let amplitude = input.amplitude.value();
    let config = FourierOptions {
        samples_per_period: usize::from(input.samples),
        transient_periods: usize::from(input.transient_periods % 4),
        ..Default::default()
    };
    let Ok(n) = describing_function(element, amplitude, config) else {
        return;
    };
    if !(scale_ok && moderate(&[amplitude]) && amplitude > 1e-100) {
        return;
    }
    let u_max = bound(amplitude);
    if !u_max.is_finite() || u_max > MODERATE {
        return;
    }
    assert!(
        n.re.is_finite() && n.im.is_finite(),
        "describing function {n}"
    );
    let limit = 2.0 * 2f64.sqrt() * u_max / amplitude * (1.0 + 1e-9) + 1e-300;
    assert!(
        n.norm() <= limit,
        "|N| = {} above 2√2 U/M = {limit}",
        n.norm()
    );
}

fn check_first_order(n: Complex64, omega: f64) {
    let Ok(fit) = first_order_fit(n, omega) else {
        return;
    };
    if !moderate(&[n.re, n.im, omega, fit.gain, fit.time_constant]) || n.norm() < 1e-100 {
        return;
    }
    assert!(
        fit.gain > 0.0 && fit.time_constant >= 0.0,
        "fit {fit:?} of {n}"
    );
    let back = fit.response(omega);
    assert!(
        (back - n).norm() <= 1e-12 * n.norm(),
        "first-order fit {fit:?} gives {back} at ω = {omega}, not {n}"
    );
}

fn check_backlash_functions(d: f64, m: f64, input: &Input) {
    let amplitude = input.amplitude.value();
    let omega = input.omega.value();
    let Ok(n) = BacklashSine {
        half_width: d,
        slope: m,
        amplitude,
    }
    .describing_function() else {
        return;
    };
    assert!(
        n.re.is_finite() && n.im.is_finite(),
        "backlash N = {n} (D {d}, m {m}, M {amplitude})"
    );
    let slack = 1e-12 * m;
    assert!(
        n.re >= -slack && n.re <= m + slack && n.im <= slack,
        "backlash N = {n}, m = {m}"
    );
    assert!(
        n.norm() <= m * (1.0 + 1e-12),
        "|N| = {} above m = {m}",
        n.norm()
    );
    check_first_order(n, omega);
    if let Ok(fit) = (BacklashSine {
        half_width: d,
        slope: m,
        amplitude,
    })
    .first_order_fit(omega)
    {
        assert!(amplitude > d, "a fit for M ≤ D");
        if moderate(&[d, m, amplitude, omega]) && fit.gain > 1e-6 * m && fit.gain < m * (1.0 - 1e-6)
        {
            // The operating point of the fit gives back D/M and ω.
            if let Ok(op) = backlash_operating_point(fit, m) {
                let again = BacklashSine {
                    half_width: op.ratio,
                    slope: m,
                    amplitude: 1.0,
                }
                .first_order_fit(op.omega);
                let Ok(again) = again else {
                    panic!("operating point {op:?} of {fit:?} has no fit: {again:?}");
                };
                assert!(
                    (again.gain - fit.gain).abs() <= 1e-9 * m,
                    "operating point {op:?}: gain {} instead of {}",
                    again.gain,
                    fit.gain
                );
                assert!(
                    (again.time_constant - fit.time_constant).abs() <= 1e-6 * fit.time_constant,
                    "operating point {op:?}: T {} instead of {}",
                    again.time_constant,
                    fit.time_constant
                );
            }
        }
    }
    // The closed form against the simulated play operator.
    let samples = 4 * (usize::from(input.samples) % 64 + 32);
    if !(moderate(&[d, m, amplitude]) && amplitude > 1e-100 && d >= 0.0 && m > 0.0) {
        return;
    }
    if let Ok(mut play) = Backlash::new(d, m, 0.0, 0.0) {
        let config = FourierOptions {
            samples_per_period: samples,
            transient_periods: 2,
            ..Default::default()
        };
        if let Ok(numerical) = describing_function(&mut play, amplitude, config) {
            assert!(
                (numerical - n).norm() <= 0.02 * m,
                "backlash N: closed form {n}, simulated {numerical} (D {d}, m {m}, M \
                 {amplitude}, {samples} samples)"
            );
        }
    }
}

/// The target's calls and checks on one structured input.
pub fn check_input(input: &Input) {
    let inputs: Vec<f64> = input
        .inputs
        .iter()
        .take(64)
        .map(|n| n.value())
        .filter(|v| v.is_finite())
        .collect();
    let inputs_ok = moderate(&inputs);
    match &input.element {
        Element::Saturation {
            lower,
            upper,
            slope,
        } => {
            let (lo, up) = (lower.value(), upper.value());
            let s = slope.map_or(1.0, Num::value);
            let built = match slope {
                None => Saturation::new(lo, up),
                Some(_) => Saturation::with_slope(lo, up, s),
            };
            let Ok(mut sat) = built else { return };
            assert!(lo < up && s > 0.0 && s.is_finite());
            for &v in &inputs {
                let u = sat.step(v);
                assert_eq!(u, (s * v).clamp(lo, up), "saturation at {v}");
                assert!(u.is_finite());
            }
            let copy = sat;
            let bound = move |a: f64| {
                copy.characteristic(a)
                    .abs()
                    .max(copy.characteristic(-a).abs())
            };
            check_describing_function(&mut sat, bound, input, true);
        }
        Element::DeadZone { c_l, c_r, m_l, m_r } => {
            let (cl, cr, ml, mr) = (c_l.value(), c_r.value(), m_l.value(), m_r.value());
            let Ok(mut dz) = DeadZone::new(cl, cr, ml, mr) else {
                return;
            };
            assert!(cl <= 0.0 && cr >= 0.0 && ml > 0.0 && mr > 0.0);
            let scale_ok = moderate(&[cl, cr, ml, mr]) && inputs_ok;
            for &v in &inputs {
                let u = dz.step(v);
                let expected = if v > cr {
                    mr * (v - cr)
                } else if v < cl {
                    ml * (v - cl)
                } else {
                    0.0
                };
                assert_eq!(u, expected, "dead zone at {v}");
                if scale_ok {
                    assert!(u.is_finite());
                }
            }
            let copy = dz;
            let bound = move |a: f64| {
                copy.characteristic(a)
                    .abs()
                    .max(copy.characteristic(-a).abs())
            };
            check_describing_function(&mut dz, bound, input, moderate(&[cl, cr, ml, mr]));
        }
        Element::Friction {
            coulomb,
            viscous,
            smooth,
        } => {
            let (fc, fv) = (coulomb.value(), viscous.value());
            let sign = match *smooth {
                None => FrictionSign::Discontinuous,
                Some(s) => FrictionSign::Smooth {
                    velocity_scale: s.value(),
                },
            };
            let Ok(mut friction) = Friction::new(fc, fv, sign) else {
                return;
            };
            assert!(fc >= 0.0 && fv >= 0.0);
            let scale_ok = moderate(&[fc, fv]) && inputs_ok;
            for &v in &inputs {
                let u = friction.step(v);
                let s = match sign {
                    FrictionSign::Discontinuous => {
                        if v > 0.0 {
                            1.0
                        } else if v < 0.0 {
                            -1.0
                        } else {
                            0.0
                        }
                    }
                    FrictionSign::Smooth { velocity_scale } => {
                        assert!(velocity_scale > 0.0 && velocity_scale.is_finite());
                        (v / velocity_scale).tanh()
                    }
                };
                if scale_ok {
                    assert!(u.is_finite(), "friction {u} at {v}");
                    let expected = fc * s + fv * v;
                    assert!(
                        (u - expected).abs() <= ulps(&[fc, fv * v]),
                        "friction at {v}"
                    );
                }
            }
            let copy = friction;
            let bound = move |a: f64| copy.force(a).abs().max(copy.force(-a).abs());
            check_describing_function(&mut friction, bound, input, moderate(&[fc, fv]));
        }
        Element::Relay {
            on,
            off,
            on_level,
            off_level,
            initially_on,
        } => {
            let (on, off, hi, lo) = (on.value(), off.value(), on_level.value(), off_level.value());
            let Ok(mut relay) = Relay::new(on, off, hi, lo, *initially_on) else {
                return;
            };
            assert!(off <= on && hi.is_finite() && lo.is_finite());
            let mut is_on = *initially_on;
            for &v in &inputs {
                let u = relay.step(v);
                if v >= on {
                    is_on = true;
                } else if v <= off {
                    is_on = false;
                }
                assert_eq!(u, if is_on { hi } else { lo }, "relay at {v}");
                assert_eq!(relay.state().on, is_on);
                assert!(relay.set_state(relay.state()).is_ok());
            }
            let bound_value = hi.abs().max(lo.abs());
            let scale_ok = moderate(&[hi, lo]);
            check_describing_function(&mut relay, move |_| bound_value, input, scale_ok);
        }
        Element::Backlash { d, m, v0, u0 } => {
            let (d, m, v0, u0) = (d.value(), m.value(), v0.value(), u0.value());
            check_backlash_functions(d, m, input);
            let Ok(mut play) = Backlash::new(d, m, v0, u0) else {
                return;
            };
            assert!(d >= 0.0 && m > 0.0 && v0.is_finite() && u0.is_finite());
            let scale_ok = moderate(&[d, m, v0, u0]) && inputs_ok;
            let mut prev = u0;
            for &v in &inputs {
                let u = play.step(v);
                let expected = prev.max(m * (v - d)).min(m * (v + d));
                assert_eq!(u, expected, "play operator at {v} from {prev}");
                if scale_ok {
                    assert!(u.is_finite());
                    assert!(
                        play.set_state(play.state()).is_ok(),
                        "state {:?} refused",
                        play.state()
                    );
                }
                prev = u;
            }
            let bound = move |a: f64| (m * (a + d)).abs().max((m * (-a - d)).abs()).max(u0.abs());
            check_describing_function(&mut play, bound, input, moderate(&[d, m, v0, u0]));
        }
        Element::Hysteresis { k, v0, u0 } => {
            let coefficients = HysteresisCoefficients {
                m_t: k[0].value(),
                m_l: k[1].value(),
                m_r: k[2].value(),
                m_b: k[3].value(),
                m_s: k[4].value(),
                m_i: k[5].value(),
                c_t: k[6].value(),
                c_l: k[7].value(),
                c_r: k[8].value(),
                c_b: k[9].value(),
            };
            let Ok(params) = HysteresisParams::new(coefficients) else {
                return;
            };
            let (v0, u0) = (v0.value(), u0.value());
            let Ok(mut h) = Hysteresis::new(params, v0, u0) else {
                return;
            };
            let values: Vec<f64> = k.iter().map(|n| n.value()).chain([v0, u0]).collect();
            let scale_ok = moderate(&values) && inputs_ok;
            check_hysteresis(h, &inputs, scale_ok);
            let bound = move |a: f64| {
                [
                    params.ascending(a),
                    params.ascending(-a),
                    params.descending(a),
                    params.descending(-a),
                ]
                .iter()
                .fold(0.0_f64, |s, x| s.max(x.abs()))
            };
            check_describing_function(&mut h, bound, input, moderate(&values));
        }
        Element::HysteresisBacklash { m, d, v0, u0 } => {
            let (m, d, v0, u0) = (m.value(), d.value(), v0.value(), u0.value());
            let Ok(params) = HysteresisParams::backlash(m, d) else {
                return;
            };
            let Ok(h) = Hysteresis::new(params, v0, u0) else {
                return;
            };
            let scale_ok = moderate(&[m, d, v0, u0]) && inputs_ok;
            check_hysteresis(h, &inputs, scale_ok);
            let mut h = h;
            let Ok(mut play) = Backlash::new(d, m, v0, u0) else {
                panic!("backlash hysteresis accepted (m {m}, D {d}, {v0}, {u0}); play refused");
            };
            for &v in &inputs {
                let (uh, up) = (h.step(v), play.step(v));
                if scale_ok {
                    assert!(
                        (uh - up).abs() <= ulps(&[uh, up, m * v, m * d]),
                        "backlash hysteresis {uh} and play operator {up} at v = {v}"
                    );
                }
            }
        }
        Element::HysteresisDeadZone {
            c_l,
            c_r,
            m_l,
            m_r,
            v0,
            u0,
        } => {
            let (cl, cr, ml, mr) = (c_l.value(), c_r.value(), m_l.value(), m_r.value());
            let Ok(params) = HysteresisParams::dead_zone(cl, cr, ml, mr) else {
                return;
            };
            let (v0, u0) = (v0.value(), u0.value());
            let Ok(h) = Hysteresis::new(params, v0, u0) else {
                return;
            };
            let scale_ok = moderate(&[cl, cr, ml, mr, v0, u0]) && inputs_ok;
            check_hysteresis(h, &inputs, scale_ok);
            let mut h = h;
            let Ok(dz) = DeadZone::new(cl, cr, ml, mr) else {
                panic!("dead-zone hysteresis accepted ({cl}, {cr}, {ml}, {mr}); dead zone refused");
            };
            for &v in &inputs {
                let (uh, ud) = (h.step(v), dz.characteristic(v));
                if scale_ok {
                    assert!(
                        (uh - ud).abs() <= ulps(&[uh, ud, ml * v, mr * v, ml * cl, mr * cr]),
                        "dead-zone hysteresis {uh} and dead zone {ud} at v = {v}"
                    );
                }
            }
        }
    }
}

/// Decodes the bytes as libFuzzer's structured input does (`arbitrary_take_rest`) and runs
/// [`check_input`]; bytes that do not decode are skipped, as libFuzzer skips them.
pub fn check(data: &[u8]) {
    if let Ok(input) = Input::arbitrary_take_rest(Unstructured::new(data)) {
        check_input(&input);
    }
}
