//! The run configuration of vs-sim's closed loop (step h, horizon, controller period,
//! decimation, integrator: exact ZOH, Euler, Heun or RK4) on a tiny loop: the sign law
//! `u = −k sign(c x1 + x2)` on the plant `ẋ1 = x2`, `ẋ2 = −a0 x1 − a1 x2 + u` (the double
//! integrator when a0 = a1 = 0), full state measured; and `zoh_discretise` /
//! `matrix_exponential` on small arbitrary matrices.
//!
//! Invariants on `Ok`:
//! - stepping (`start`, `step`): at every sample instant (every `T_c / h` steps) the
//!   controller output is `−k sign(c x1 + x2)` of the state at that instant and it is held in
//!   between; every step moves the state as the integrator prescribes, recomputed here (the
//!   explicit methods by their formulas; exact ZOH by 64 RK4 sub-steps, or in closed form for
//!   the double integrator), to a relative tolerance;
//! - `run` records `⌊n/decimation⌋ + 1` rows at the times `k h`, and its last recorded state
//!   is bit-identical to `run_without_trace` over the same horizon (when that row is
//!   recorded); `run` and `run_without_trace` accept and refuse the same configurations;
//! - `zoh_discretise`: Φ and Γ are finite and satisfy `A Γ = (Φ − I) B`; Φ agrees with
//!   the reference exponential of `A h` (a Taylor series with squaring, `vs_fuzz`), and
//!   `matrix_exponential(A)` with the reference `e^A`, for moderate norms.
//!
//! Shared by the fuzz target (`fuzz_targets/simulation_config.rs`) and the test that runs seeded random
//! inputs through the same checks in `cargo test`.

use super::shared::{
    ABS_FLOOR, Num, all_finite, dim, distance, exponential_reference, frobenius, matrix, product,
};
use arbitrary::{Arbitrary, Unstructured};
use faer::Mat;
use nalgebra::{SVector, Vector2};
use vs_control::{Controller, LoopMeasurement};
use vs_design::StateSpace;
use vs_design::dense::from_rows;
use vs_design::expm::{matrix_exponential, zoh_discretise};
use vs_plant::block::LinearSystem;
use vs_sim::SimError;
use vs_sim::closed_loop::{ClosedLoop, RunOptions};
use vs_sim::elements::Passthrough;
use vs_sim::integrator::Integrator;
use vs_sim::propagator::{ExactZoh, ExplicitBlock, NoBlock, Propagator};

/// Most grid steps a run may take in one execution (longer runs are only started when the
/// library must refuse them before stepping).
const MAX_STEPS: f64 = 2000.0;

#[derive(Debug, Clone, Copy, Arbitrary)]
enum Method {
    Zoh,
    Explicit(u8),
}

#[derive(Debug, Clone, Copy, Arbitrary)]
enum Period {
    /// `ratio · h`, a multiple of the step (ratio 0 is refused).
    Multiple(u8),
    /// Any value.
    Raw(Num),
}

#[derive(Debug, Arbitrary)]
pub struct Input {
    h: Num,
    period: Period,
    horizon: Num,
    decimation: u8,
    method: Method,
    a0: Option<Num>,
    a1: Option<Num>,
    c: Num,
    k: Num,
    x0: [Num; 2],
    zoh_n: u8,
    zoh_m: u8,
    zoh_a: Vec<Num>,
    zoh_b: Vec<Num>,
    zoh_h: Num,
}

/// `u = −k sign(s)`, `s = c x1 + x2`.
struct SignLaw {
    c: f64,
    k: f64,
    period: f64,
    s: f64,
}

impl Controller for SignLaw {
    type Measurement = LoopMeasurement<0, 2, 0>;
    type Output = SVector<f64, 1>;
    fn sample_period(&self) -> f64 {
        self.period
    }
    fn update(&mut self, m: &Self::Measurement) -> Self::Output {
        self.s = self.c * m.measured_output[0] + m.measured_output[1];
        SVector::<f64, 1>::new(-self.k * self.s.signum())
    }
    fn reset(&mut self) {
        self.s = 0.0;
    }
    fn diagnostic_names(&self) -> Vec<String> {
        vec!["S".to_owned()]
    }
    fn diagnostics(&self, out: &mut [f64]) {
        out[0] = self.s;
    }
}

type Loop<P> = ClosedLoop<P, NoBlock, Passthrough, Passthrough, SignLaw, 2, 0, 0>;

/// Everything of the loop but the plant.
struct Parts {
    x0: SVector<f64, 2>,
    model: NoBlock,
    controller: SignLaw,
}

impl Parts {
    fn assemble<P>(self, plant: P) -> Loop<P> {
        ClosedLoop {
            plant,
            plant_initial: self.x0,
            model: self.model,
            model_initial: SVector::zeros(),
            reference: [],
            disturbances: Vec::new(),
            actuator: Passthrough,
            sensor: Passthrough,
            controller: self.controller,
        }
    }
}

/// `f(x, u)` of the plant.
fn derivative(a0: f64, a1: f64, x: Vector2<f64>, u: f64) -> Vector2<f64> {
    Vector2::new(x[1], -a0 * x[0] - a1 * x[1] + u)
}

fn rk4(a0: f64, a1: f64, x: Vector2<f64>, u: f64, h: f64) -> Vector2<f64> {
    let k1 = derivative(a0, a1, x, u);
    let k2 = derivative(a0, a1, x + k1 * (h / 2.0), u);
    let k3 = derivative(a0, a1, x + k2 * (h / 2.0), u);
    let k4 = derivative(a0, a1, x + k3 * h, u);
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// One step of the method, recomputed here, with the relative and the absolute tolerance of
/// the comparison.
fn expected_step(
    method: Option<Integrator>,
    a0: f64,
    a1: f64,
    x: Vector2<f64>,
    u: f64,
    h: f64,
) -> Option<(Vector2<f64>, f64, f64)> {
    // Rounding of the explicit formulas grows with the stages' powers of h A.
    let growth = (1.0 + h * (a0.abs() + a1.abs() + 1.0)).powi(4);
    match method {
        Some(Integrator::Euler) => Some((x + derivative(a0, a1, x, u) * h, 1e-13 * growth, 0.0)),
        Some(Integrator::Heun) => {
            let k1 = derivative(a0, a1, x, u);
            let k2 = derivative(a0, a1, x + k1 * h, u);
            Some((x + (k1 + k2) * (h / 2.0), 1e-13 * growth, 0.0))
        }
        Some(Integrator::Rk4) => Some((rk4(a0, a1, x, u, h), 1e-13 * growth, 0.0)),
        // The block exponential of the double integrator (nilpotent, of norm ~h) is
        // over-scaled by `matrix_exponential`: its 2^s ≈ h/θ₁₃ squarings amplify the rounding
        // of the Padé approximant by as much (an open finding, see the README), on top of an
        // error that scales with the largest entry h²/2. Steps are checked to that bound, and
        // only up to h = 1e6, beyond which the result has no accuracy left.
        None if a0 == 0.0 && a1 == 0.0 && h <= 1e6 => {
            let squarings = h.max(2.0).log2() + 1.0;
            let amplification = (2.0 * h / 5.37).max(1.0);
            let norm = 1.0 + h + h * h / 2.0;
            let normwise =
                64.0 * f64::EPSILON * amplification * squarings * norm * (x.norm() + u.abs());
            Some((
                Vector2::new(x[0] + h * x[1] + h * h / 2.0 * u, x[1] + h * u),
                1e-13,
                normwise,
            ))
        }
        None if h * (a0.abs() + a1.abs() + 1.0) <= 1.0 => {
            let mut y = x;
            for _ in 0..64 {
                y = rk4(a0, a1, y, u, h / 64.0);
            }
            Some((y, 1e-8, 0.0))
        }
        None => None,
    }
}

fn exercise<P: Propagator<2, 1, 2>>(
    mut lp: Loop<P>,
    method: Option<Integrator>,
    a0: f64,
    a1: f64,
    horizon: f64,
    decimation: usize,
) {
    let h = lp.plant.step_size();
    let steps_estimate = horizon / h;
    let config = RunOptions::new(horizon).with_decimation(decimation);
    if steps_estimate.is_finite() && steps_estimate > MAX_STEPS {
        if steps_estimate > 4.3e9 {
            // Beyond 2³² − 1 steps: both must refuse before stepping.
            assert!(
                lp.run_without_trace(horizon).is_err(),
                "{steps_estimate} steps accepted"
            );
            assert!(
                lp.run(&config).is_err(),
                "{steps_estimate} steps accepted by run"
            );
        }
        return;
    }
    let traced = lp.run(&config);
    let untraced = lp.run_without_trace(horizon);
    let (trace, last) = match (traced, untraced) {
        (Ok(trace), Ok(last)) => (trace, last),
        (Err(_), Err(_)) => return,
        // `run` also samples the controller at the final instant t_n, which
        // `run_without_trace` does not reach: only there may the first fail alone.
        (Err(SimError::NonFiniteState { time, block, .. }), Ok(last)) => {
            assert_eq!(block, "controller", "run failed alone, in block {block}");
            assert_eq!(
                time,
                last.time(),
                "run failed alone before the final instant"
            );
            return;
        }
        (traced, untraced) => panic!(
            "run and run_without_trace disagree: {:?} / {:?}",
            traced.err(),
            untraced.err()
        ),
    };
    let n_steps = last.step_index();
    assert!(n_steps >= 1 && (n_steps as f64) <= steps_estimate.max(1.0) + 1.0);
    assert!(
        n_steps as f64 * h >= horizon * (1.0 - 1e-9),
        "the grid ends at {} before the horizon {horizon}",
        n_steps as f64 * h
    );
    assert_eq!(
        trace.len(),
        n_steps / decimation + 1,
        "rows for {n_steps} steps"
    );
    let Ok(t) = trace.column("t") else {
        panic!("no t column")
    };
    for (r, &tr) in t.iter().enumerate() {
        assert_eq!(tr, (r * decimation) as f64 * h, "time of row {r}");
    }
    if n_steps % decimation == 0 {
        let (Ok(x1), Ok(x2)) = (trace.column("xp1"), trace.column("xp2")) else {
            panic!("no state columns")
        };
        let row = trace.len() - 1;
        assert_eq!(
            (x1[row], x2[row]),
            (last.plant_state()[0], last.plant_state()[1]),
            "last row of run and run_without_trace differ"
        );
    }

    // Step by step against the recomputed method.
    let Ok(mut state) = lp.start() else {
        panic!("start refused what run accepted")
    };
    let ratio = (lp.controller.period / h).round() as usize;
    let (c, k) = (lp.controller.c, lp.controller.k);
    let mut held = f64::NAN;
    for step in 0..n_steps {
        let x = *state.plant_state();
        let x = Vector2::new(x[0], x[1]);
        let Ok(()) = lp.step(&mut state) else {
            panic!("step {step} failed where run succeeded")
        };
        let v = state.controller_output()[0];
        if step % ratio == 0 {
            let s = c * x[0] + x[1];
            // On s = ±0 the sign law's output depends on the sign of zero, which C x (of an
            // explicit block) and the state itself (exact ZOH) may not share.
            held = if s == 0.0 { v } else { -k * s.signum() };
        }
        assert_eq!(v, held, "controller output at step {step} (ratio {ratio})");
        assert_eq!(state.actuator_output()[0], v, "passthrough actuator");
        let y = state.plant_state();
        if let Some((expected, rel, abs)) = expected_step(method, a0, a1, x, v, h) {
            let scale = x.norm() + h * v.abs() + expected.norm();
            if scale.is_finite() && scale < 1e100 && rel.is_finite() && abs.is_finite() {
                let err = ((y[0] - expected[0]).powi(2) + (y[1] - expected[1]).powi(2)).sqrt();
                assert!(
                    err <= rel * scale + abs + ABS_FLOOR,
                    "step {step} ({method:?}, h {h}): state {y:?}, expected {expected:?}"
                );
            }
        }
    }
}

fn check_zoh(input: &Input) {
    let n = dim(input.zoh_n, 4);
    let m = dim(input.zoh_m, 2);
    let a = matrix(n, n, &input.zoh_a);
    let b = matrix(n, m, &input.zoh_b);
    let h = input.zoh_h.value();
    if let Ok((phi, gamma)) = zoh_discretise(a.as_ref(), b.as_ref(), h) {
        assert!(h.is_finite() && h > 0.0);
        assert_eq!(
            (phi.nrows(), phi.ncols(), gamma.nrows(), gamma.ncols()),
            (n, n, n, m)
        );
        assert!(
            all_finite(phi.as_ref()) && all_finite(gamma.as_ref()),
            "non-finite Φ, Γ"
        );
        let (na, nb) = (frobenius(a.as_ref()), frobenius(b.as_ref()));
        let norm = na.hypot(nb) * h;
        if norm <= 50.0 && n > 0 {
            let (np, ng) = (frobenius(phi.as_ref()), frobenius(gamma.as_ref()));
            let lhs = product(a.as_ref(), gamma.as_ref());
            let rhs = product((&phi - Mat::<f64>::identity(n, n)).as_ref(), b.as_ref());
            let residual = distance(lhs.as_ref(), rhs.as_ref());
            let bound = 1e4 * (n as f64) * f64::EPSILON * na.hypot(nb) * (ng + np + 1.0);
            assert!(
                residual <= bound,
                "A Γ ≠ (Φ − I) B: {residual:e} > {bound:e}"
            );
        }
        if na * h <= 5.0 && n > 0 {
            let ah = Mat::from_fn(n, n, |i, j| a[(i, j)] * h);
            if let Some(reference) = exponential_reference(ah.as_ref()) {
                let err = distance(phi.as_ref(), reference.as_ref());
                let bound = 1e-10 * (2.0 * na * h).exp() * frobenius(reference.as_ref()).max(1.0);
                assert!(
                    err <= bound,
                    "Φ differs from the reference e^(Ah) by {err:e}"
                );
            }
        }
    }
    if let Ok(e) = matrix_exponential(a.as_ref()) {
        let na = frobenius(a.as_ref());
        assert!(
            all_finite(e.as_ref()),
            "non-finite matrix exponential accepted"
        );
        if na <= 5.0 && n > 0 {
            if let Some(reference) = exponential_reference(a.as_ref()) {
                let err = distance(e.as_ref(), reference.as_ref());
                let bound = 1e-10 * (2.0 * na).exp() * frobenius(reference.as_ref()).max(1.0);
                assert!(err <= bound, "e^A differs from the reference by {err:e}");
            }
        }
    }
}

/// The target's calls and checks on one structured input.
pub fn check_input(input: &Input) {
    check_zoh(input);

    let h = input.h.value();
    let a0 = input.a0.map_or(0.0, Num::value);
    let a1 = input.a1.map_or(0.0, Num::value);
    let (Ok(a), Ok(b)) = (
        from_rows("A", &[&[0.0, 1.0], &[-a0, -a1]]),
        from_rows("B", &[&[0.0], &[1.0]]),
    ) else {
        return;
    };
    let Ok(sys) = StateSpace::from_pair(a, b) else {
        panic!("a finite pair was refused");
    };
    let Ok(block) = LinearSystem::<2, 1, 2>::from_state_space(&sys) else {
        panic!("a 2-state, 1-input, full-state model does not fit LinearSystem<2, 1, 2>");
    };
    let period = match input.period {
        Period::Multiple(r) => f64::from(r) * h,
        Period::Raw(p) => p.value(),
    };
    let controller = SignLaw {
        c: input.c.value(),
        k: input.k.value(),
        period,
        s: 0.0,
    };
    let Ok(model) = NoBlock::new(h) else { return };
    let x0 = SVector::<f64, 2>::new(input.x0[0].value(), input.x0[1].value());
    let horizon = input.horizon.value();
    let decimation = usize::from(input.decimation % 8).max(1);
    let parts = Parts {
        x0,
        model,
        controller,
    };
    match input.method {
        Method::Zoh => {
            let Ok(plant) = ExactZoh::new("plant", &block, h) else {
                return;
            };
            exercise(parts.assemble(plant), None, a0, a1, horizon, decimation);
        }
        Method::Explicit(i) => {
            let integrator = match i % 3 {
                0 => Integrator::Euler,
                1 => Integrator::Heun,
                _ => Integrator::Rk4,
            };
            let Ok(plant) = ExplicitBlock::linear("plant", block, integrator, h) else {
                return;
            };
            exercise(
                parts.assemble(plant),
                Some(integrator),
                a0,
                a1,
                horizon,
                decimation,
            );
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
