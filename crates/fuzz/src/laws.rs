//! The public constructors of vs-control's sliding-mode laws under arbitrary numbers: shared by
//! the fuzz target `sliding_laws` and by vs-control's test that replays the target's committed
//! seeds (`crates/vs-control/tests/it/fuzz_corpus.rs` includes this file and `shared.rs`).
//!
//! Calls: the switching functions (`boundary_layer`, `sigmoid`, `tanh`, `unit_vector`), the
//! reaching laws (`constant_rate`, `exponential`, `power_rate`), the super-twisting gains
//! (`new`, `from_lipschitz_bound`, `recommended`, `certify`), the super-twisting law (`new`
//! with either discretisation and prediction and an optional certificate), and Levant's
//! differentiator of orders 0 to 3 (`new`, `with_coefficients`). Required:
//!
//! - no panic; a constructor accepts exactly the parameters its documentation admits (the
//!   admissible sets are restated here), and refuses the others with a typed error;
//! - a switching function is odd, non-decreasing and bounded by 1 at arbitrary arguments, and
//!   its unit-vector form has norm at most 1;
//! - a reaching law's nominal rate opposes S, and its reaching time is 0 at S = 0 and has
//!   the derivative `1 / |Ṡ(S)|` (a central difference, for moderate numbers): the time to
//!   reach S = 0 from S0 grows by dS / |Ṡ| per dS, which checks the closed forms against the
//!   dynamics they solve;
//! - gains built for a Lipschitz bound L under a condition satisfy that condition, restated
//!   here, and are certified for L; the recommended tuning satisfies neither condition;
//! - one explicit super-twisting step is `−k1 |S|^½ sgn S + v` with `v ← v − τ k2 sgn S`; an
//!   implicit step satisfies its backward-Euler inclusion at the predicted `S⁺ = S + τ (r +
//!   ρ̂)`: `v⁺ = v − τ k2 σ`, `r = −k1 |S⁺|^½ sgn S⁺ + v⁺` with `σ = sgn S⁺` (or `|σ| ≤ 1`
//!   and `S⁺ = 0`);
//! - an accepted differentiator has finite gains: fed a constant signal from the exact state
//!   `(f, 0, …)` it stays there exactly, and its continuous right-hand side vanishes there.

use arbitrary::{Arbitrary, Unstructured};
use nalgebra::SVector;
use vs_control::higher_order::{
    Discretisation, GainCondition, Prediction, RobustExactDifferentiator, SlidingLaw,
    SuperTwisting, SuperTwistingGains, SuperTwistingOptions,
};
use vs_control::sliding_mode::{ReachingLaw, SwitchingFunction};

use super::shared::Num;

#[derive(Debug, Arbitrary)]
enum Function {
    BoundaryLayer(Num),
    Sigmoid(Num),
    Tanh(Num),
    UnitVector(Num),
}

#[derive(Debug, Arbitrary)]
enum Reaching {
    ConstantRate(Num),
    Exponential(Num, Num),
    PowerRate(Num, Num),
}

#[derive(Debug, Arbitrary)]
struct Twisting {
    k1: Num,
    k2: Num,
    lipschitz: Num,
    levant: bool,
    sample_period: Num,
    implicit: bool,
    nominal: bool,
    certify: bool,
    samples: Vec<Num>,
}

#[derive(Debug, Arbitrary)]
struct Differentiator {
    order: u8,
    coefficients: Option<[Num; 4]>,
    lipschitz: Num,
    sample_period: Num,
    signal: Num,
}

/// One input of the target.
#[derive(Debug, Arbitrary)]
pub struct Input {
    function: Function,
    arguments: [Num; 3],
    reaching: Reaching,
    twisting: Twisting,
    differentiator: Differentiator,
}

/// Whether a parameter is finite and positive, the admissible set of most constructors.
fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// Whether every figure is zero or between 1e-6 and 1e6 in magnitude: the range in which the
/// targets' rounding bounds are applied.
fn moderate(values: &[f64]) -> bool {
    values
        .iter()
        .all(|x| *x == 0.0 || (1e-6..=1e6).contains(&x.abs()))
}

fn check_function(function: &Function, arguments: &[f64; 3]) {
    let (built, parameter, admissible) = match *function {
        Function::BoundaryLayer(w) => {
            let w = w.value();
            (SwitchingFunction::boundary_layer(w), w, positive(w))
        }
        Function::Sigmoid(d) => {
            let d = d.value();
            (SwitchingFunction::sigmoid(d), d, positive(d))
        }
        Function::Tanh(w) => {
            let w = w.value();
            (SwitchingFunction::tanh(w), w, positive(w))
        }
        Function::UnitVector(d) => {
            let d = d.value();
            (
                SwitchingFunction::unit_vector(d),
                d,
                d.is_finite() && d >= 0.0,
            )
        }
    };
    assert_eq!(
        built.is_ok(),
        admissible,
        "{function:?} with parameter {parameter:e}: {built:?}"
    );
    let Ok(f) = built else {
        return;
    };
    for &s in arguments.iter().filter(|s| s.is_finite()) {
        let (up, down) = (f.apply(s), f.apply(-s));
        assert!(
            up.abs() <= 1.0,
            "{f:?}({s:e}) = {up:e} exceeds 1 in magnitude"
        );
        assert_eq!(up, -down, "{f:?} is not odd at {s:e}");
        assert!(s * up >= 0.0, "{f:?}({s:e}) = {up:e} has the wrong sign");
    }
    let mut sorted: Vec<f64> = arguments
        .iter()
        .copied()
        .filter(|s| s.is_finite())
        .collect();
    sorted.sort_by(f64::total_cmp);
    for pair in sorted.windows(2) {
        // Non-decreasing up to the rounding of one quotient or tanh (a few ulps).
        let (a, b) = (f.apply(pair[0]), f.apply(pair[1]));
        assert!(
            a <= b + 4.0 * f64::EPSILON * a.abs().max(b.abs()),
            "{f:?} decreases from {a:e} at {:e} to {b:e} at {:e}",
            pair[0],
            pair[1]
        );
    }
    if arguments.iter().all(|s| s.is_finite()) {
        let v = SVector::<f64, 3>::from_column_slice(arguments);
        let out = f.apply_vector(&v);
        if let SwitchingFunction::UnitVector { delta } = f {
            check_unit_vector(arguments, delta, &out.into());
        } else {
            for (o, s) in out.iter().zip(arguments) {
                assert_eq!(
                    *o,
                    f.apply(*s),
                    "{f:?}: the vector form is not component-wise"
                );
            }
        }
    }
}

/// `x · 2^e`, exact while the result is normal (two factors, each representable).
fn times_power_of_two(x: f64, e: i32) -> f64 {
    let half = e / 2;
    x * 2f64.powi(half) * 2f64.powi(e - half)
}

/// The unit-vector law against `S / (‖S‖ + δ)` computed here at a scale where every figure is
/// a normal number (S and δ multiplied by the same power of two, which is exact), component by
/// component. Allowed: rounding (8 ε relative), plus what the library's own `‖S‖ + δ` loses
/// when it is subnormal (an absolute 2⁻¹⁰⁷⁴, relative to the true denominator), plus the
/// rounding of a subnormal output.
fn check_unit_vector(s: &[f64; 3], delta: f64, out: &[f64; 3]) {
    let tiny = f64::from_bits(1);
    let largest = s.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if largest == 0.0 {
        assert!(out.iter().all(|o| *o == 0.0), "unit vector of 0: {out:?}");
        return;
    }
    let e = -(largest.log2().floor() as i32);
    let scaled: Vec<f64> = s.iter().map(|x| times_power_of_two(*x, e)).collect();
    let norm = scaled.iter().map(|x| x * x).sum::<f64>().sqrt();
    let denominator = norm + times_power_of_two(delta, e);
    if !denominator.is_finite() {
        // δ beyond f64 at this scale: the components are below 2⁻¹⁰⁷⁴ · 2^e of δ, not checked.
        return;
    }
    let true_denominator = times_power_of_two(denominator, -e);
    let relative = 8.0 * f64::EPSILON + 2.0 * tiny / true_denominator;
    for (i, (o, x)) in out.iter().zip(&scaled).enumerate() {
        let expected = x / denominator;
        let allowed = relative * expected.abs() + tiny;
        assert!(
            (o - expected).abs() <= allowed,
            "unit vector (δ = {delta:e}) of {s:?}: component {i} is {o:e}, expected {expected:e}"
        );
    }
}

fn check_reaching(reaching: &Reaching, arguments: &[f64; 3]) {
    let (built, admissible) = match *reaching {
        Reaching::ConstantRate(k) => {
            let k = k.value();
            (ReachingLaw::constant_rate(k), positive(k))
        }
        Reaching::Exponential(k, q) => {
            let (k, q) = (k.value(), q.value());
            (ReachingLaw::exponential(k, q), positive(k) && positive(q))
        }
        Reaching::PowerRate(k, a) => {
            let (k, a) = (k.value(), a.value());
            (
                ReachingLaw::power_rate(k, a),
                positive(k) && a > 0.0 && a < 1.0,
            )
        }
    };
    assert_eq!(built.is_ok(), admissible, "{reaching:?}: {built:?}");
    let Ok(law) = built else {
        return;
    };
    assert_eq!(
        law.reaching_time(0.0),
        0.0,
        "{law:?}: reaching time at S = 0"
    );
    let parameters: Vec<f64> = match law {
        ReachingLaw::ConstantRate { rate } => vec![rate],
        ReachingLaw::Exponential { rate, decay } => vec![rate, decay],
        ReachingLaw::PowerRate { rate, exponent } => vec![rate, exponent.min(1.0 - exponent)],
        _ => return,
    };
    for &s in arguments.iter().filter(|s| s.is_finite()) {
        let rate = law.nominal_rate(s);
        assert!(
            s * rate <= 0.0,
            "{law:?}: Ṡ({s:e}) = {rate:e} does not oppose S"
        );
        let time = law.reaching_time(s);
        assert!(
            time >= 0.0 || time.is_nan(),
            "{law:?}: t_r({s:e}) = {time:e}"
        );
        if !(moderate(&parameters) && moderate(&[s]) && s != 0.0) {
            continue;
        }
        let h = 1e-4 * s.abs();
        let slope = (law.reaching_time(s.abs() + h) - law.reaching_time(s.abs() - h)) / (2.0 * h);
        let expected = 1.0 / rate.abs();
        // Truncation (h/S)² times the curvature factors of the closed forms (at most a few
        // units with the exponent kept 1e-6 from 0 and 1), plus rounding of t_r / h.
        let rounding = 8.0 * f64::EPSILON * time / h;
        let error = (slope - expected).abs();
        assert!(
            error <= 1e-6 * expected + rounding,
            "{law:?}: d t_r / dS = {slope:e} at S = {s:e}, but 1 / |Ṡ| = {expected:e}"
        );
    }
}

/// The two sufficient conditions restated from the documentation of `GainCondition`, with a
/// relative allowance for the rounding of the designed gains (which meet them with equality).
fn condition_holds(condition: GainCondition, k1: f64, k2: f64, l: f64) -> bool {
    if k2 <= l {
        return false;
    }
    let least_square = match condition {
        GainCondition::Levant => 4.0 * l * (k2 + l) / (k2 - l),
        _ => 4.0 * (k2 - (k2 * k2 - l * l).sqrt()),
    };
    k1 * k1 >= least_square * (1.0 - 1e-12)
}

fn check_twisting(t: &Twisting) {
    let (k1, k2, l, tau) = (
        t.k1.value(),
        t.k2.value(),
        t.lipschitz.value(),
        t.sample_period.value(),
    );
    let gains = SuperTwistingGains::new(k1, k2);
    assert_eq!(
        gains.is_ok(),
        positive(k1) && positive(k2),
        "gains {k1:e}, {k2:e}"
    );
    let condition = if t.levant {
        GainCondition::Levant
    } else {
        GainCondition::QuadraticLyapunov
    };
    if let Ok(designed) = SuperTwistingGains::from_lipschitz_bound(l, condition) {
        assert!(positive(l), "gains designed for L = {l:e}");
        // The designed gains are finite (the constructor refuses others), so the restated
        // condition is decided in floating point unless its squares overflow.
        let (d1, d2) = (designed.k1(), designed.k2());
        if moderate(&[l]) {
            assert!(
                condition_holds(condition, d1, d2, l),
                "{condition:?} gains ({d1:e}, {d2:e}) for L = {l:e} miss the condition"
            );
        }
        assert!(
            designed.certify(l, condition).is_ok(),
            "{condition:?} gains ({d1:e}, {d2:e}) for L = {l:e} are not certified: {:?}",
            designed.certify(l, condition)
        );
    } else {
        assert!(
            !positive(l)
                || l < f64::MIN_POSITIVE
                || !(2.0 * l).is_finite()
                || !(12.0 * l).is_finite(),
            "no {condition:?} gains for L = {l:e}"
        );
    }
    // For subnormal L, 1.1 L rounds to another ratio (5 units of 2⁻¹⁰⁷⁴ give k2 = 6 units,
    // 1.2 L), which (ST.4) may rightly certify: the claim is for normal L.
    if let (Ok(tuned), true) = (SuperTwistingGains::recommended(l), l >= f64::MIN_POSITIVE) {
        for c in [GainCondition::Levant, GainCondition::QuadraticLyapunov] {
            assert!(
                tuned.certify(l, c).is_err(),
                "the recommended tuning is certified under {c:?} for L = {l:e}"
            );
        }
    }
    let Ok(gains) = gains else {
        return;
    };
    let mut options = SuperTwistingOptions::new(tau, gains)
        .with_discretisation(if t.implicit {
            Discretisation::Implicit
        } else {
            Discretisation::Explicit
        })
        .with_prediction(if t.nominal {
            Prediction::Nominal
        } else {
            Prediction::DelayedEstimate
        });
    if t.certify {
        options = options.certified_for(l, condition);
    }
    let built = SuperTwisting::<1>::new(&options);
    let certified = !t.certify || gains.certify(l, condition).is_ok();
    assert_eq!(
        built.is_ok(),
        positive(tau) && certified,
        "super-twisting τ = {tau:e}, certificate {certified}: {built:?}"
    );
    let Ok(mut law) = built else {
        return;
    };
    for sample in t.samples.iter().take(16) {
        let s = sample.value();
        let v = law.integral_state()[0];
        let r = law.rate(&SVector::<f64, 1>::new(s))[0];
        let v_next = law.integral_state()[0];
        let rho = law.signal(1, 0);
        if !moderate(&[s, v, v_next, r, rho, k1, k2, tau, k1 * tau, k2 * tau]) {
            continue;
        }
        let scale = 1.0 + v.abs() + k1 * s.abs().sqrt() + tau * k2;
        let tol = 64.0 * f64::EPSILON * scale;
        if t.implicit {
            // σ recovered from the update of v, whose rounding is relative to |v|.
            let sigma = (v - v_next) / (tau * k2);
            let sigma_tol = 8.0 * f64::EPSILON * (v.abs() + tau * k2) / (tau * k2) + 1e-12;
            let predicted = s + tau * (r + rho);
            let magnitude = s.abs() + tau * (r.abs() + rho.abs() + v.abs()) + tau * tau * k2;
            let zero = 64.0 * f64::EPSILON * magnitude;
            assert!(
                sigma.abs() <= 1.0 + sigma_tol,
                "implicit step: σ = {sigma:e} outside [−1, 1]"
            );
            if predicted.abs() > zero {
                assert!(
                    (sigma - predicted.signum()).abs() <= sigma_tol,
                    "implicit step: σ = {sigma:e} but S⁺ = {predicted:e}"
                );
            }
            let expected = -k1 * predicted.abs().sqrt() * predicted.signum() + v_next;
            // √ amplifies the error of S⁺ near 0: |√a − √b| ≤ √|a − b| for a, b of one sign,
            // and ≤ 2 √|a − b| for opposite signs.
            let allowed = tol + 2.0 * k1 * (64.0 * f64::EPSILON * magnitude).sqrt();
            assert!(
                (r - expected).abs() <= allowed,
                "implicit step: r = {r:e}, −k1 |S⁺|^½ sgn S⁺ + v⁺ = {expected:e}"
            );
        } else {
            let sign = if s == 0.0 { 0.0 } else { s.signum() };
            let expected = -k1 * s.abs().sqrt() * sign + v;
            assert!(
                (r - expected).abs() <= tol,
                "explicit step: r = {r:e}, expected {expected:e}"
            );
            let expected_v = v - tau * k2 * sign;
            assert!(
                (v_next - expected_v).abs() <= tol,
                "explicit step: v⁺ = {v_next:e}, expected {expected_v:e}"
            );
        }
    }
}

fn check_differentiator_of<const D: usize>(d: &Differentiator) {
    let (l, tau, f) = (
        d.lipschitz.value(),
        d.sample_period.value(),
        d.signal.value(),
    );
    let mut initial = [0.0; D];
    if let Some(first) = initial.first_mut() {
        *first = f;
    }
    let (built, coefficients_ok) = match &d.coefficients {
        None => (RobustExactDifferentiator::<D>::new(l, tau, initial), true),
        Some(c) => {
            let mut k = [0.0; D];
            for (kj, cj) in k.iter_mut().zip(c) {
                *kj = cj.value();
            }
            (
                RobustExactDifferentiator::<D>::with_coefficients(k, l, tau, initial),
                k.iter().all(|&x| positive(x)),
            )
        }
    };
    if !(coefficients_ok && positive(l) && positive(tau) && f.is_finite()) {
        assert!(
            built.is_err(),
            "differentiator accepted L = {l:e}, τ = {tau:e}, f = {f:e}"
        );
        return;
    }
    let Ok(mut diff) = built else {
        return;
    };
    let rhs = diff.derivative(&initial, f);
    assert!(
        rhs.iter().all(|&x| x == 0.0),
        "the right-hand side does not vanish at the exact state of a constant: {rhs:?}"
    );
    for _ in 0..4 {
        let z = diff.update(f);
        assert_eq!(
            z, initial,
            "a constant {f:e} moved the exact state (τ = {tau:e}, L = {l:e})"
        );
    }
}

fn check_differentiator(d: &Differentiator) {
    match d.order % 4 {
        0 => check_differentiator_of::<1>(d),
        1 => check_differentiator_of::<2>(d),
        2 => check_differentiator_of::<3>(d),
        _ => check_differentiator_of::<4>(d),
    }
}

/// Runs every check on one input.
pub fn check_input(input: &Input) {
    let arguments = input.arguments.map(Num::value);
    check_function(&input.function, &arguments);
    check_reaching(&input.reaching, &arguments);
    check_twisting(&input.twisting);
    check_differentiator(&input.differentiator);
}

/// Decodes the bytes as libFuzzer's structured input does (`arbitrary_take_rest`) and runs
/// every check; bytes that do not decode are ignored, as the fuzz target ignores them.
pub fn check(data: &[u8]) {
    if let Ok(input) = Input::arbitrary_take_rest(Unstructured::new(data)) {
        check_input(&input);
    }
}
