//! The loop builder, the closure adapters, table signals and the typed run result, each
//! against an independent reference: the hand-built `ClosedLoop` literal (bit for bit), a
//! hand-written controller type, the exact solution of a linear ODE (RK4's order), exact
//! arithmetic on linear data, the trace of `ClosedLoop::run`, and elements composed by hand.

use nalgebra::SVector;
use vs_control::sliding_mode::SwitchingFunction;
use vs_control::{Controller, LoopMeasurement};
use vs_plant::block::{FnBlock, ScalarElement};
use vs_plant::nonlinear::{Backlash, DeadZone, Saturation};
use vs_sim::adapters::{FnController, FnControllerWithDiagnostics};
use vs_sim::closed_loop::{ClosedLoop, RunOptions, RunResult};
use vs_sim::elements::Passthrough;
use vs_sim::integrator::Integrator;
use vs_sim::propagator::{ExactZoh, ExplicitBlock, NoBlock, Propagator};
use vs_sim::signals::{Interpolation, LoadDisturbance, Signal};

use crate::common::{double_integrator, linear, unit_sign_law, unit_sign_loop};

const RUN: RunOptions = RunOptions::new(2.0);

#[test]
fn builder_gives_the_literal_loop_bit_for_bit() {
    let (h, period) = (0.001, 0.01);
    let by_hand = unit_sign_loop(h, period).run(&RUN).unwrap();
    let mut built = ClosedLoop::builder(
        ExactZoh::new("plant", &double_integrator(), h).unwrap(),
        unit_sign_law(period),
    )
    .initial_state(SVector::from([1.0, 0.0]))
    .build()
    .unwrap();
    assert_eq!(built.run(&RUN).unwrap(), by_hand);
    // The same from the state-space convenience, N, M, P inferred from x0 and the law.
    let sys = double_integrator().to_state_space().unwrap();
    let mut from_sys = ClosedLoop::builder_from_state_space(&sys, h, unit_sign_law(period))
        .unwrap()
        .initial_state(SVector::from([1.0, 0.0]))
        .build()
        .unwrap();
    assert_eq!(from_sys.run(&RUN).unwrap(), by_hand);
}

/// `S = xm1 − xp1`, `v = 2 sign(S) + r`, on a model of 2 states driven by 1 reference.
struct Follower {
    s: f64,
}

impl Controller for Follower {
    type Measurement = LoopMeasurement<2, 2, 1>;
    type Output = SVector<f64, 1>;
    fn sample_period(&self) -> f64 {
        0.005
    }
    fn update(&mut self, m: &Self::Measurement) -> Self::Output {
        self.s = m.model_state[0] - m.measured_output[0];
        SVector::<f64, 1>::new(2.0 * SwitchingFunction::Sign.apply(self.s) + m.reference[0])
    }
    fn reset(&mut self) {
        self.s = 0.0;
    }
    fn diagnostic_names(&self) -> Vec<String> {
        vec!["S".to_owned()]
    }
    fn diagnostics(&self, out: &mut [f64]) {
        out.fill(self.s);
    }
}

#[test]
fn builder_with_every_part_gives_the_literal_loop_bit_for_bit() {
    let h = 0.001;
    let plant = || {
        ExactZoh::new(
            "plant",
            &linear::<2, 1>(&[&[0.0, 1.0], &[-1.0, -0.5]], &[&[0.0], &[1.0]]),
            h,
        )
        .unwrap()
    };
    let model = || {
        ExactZoh::new(
            "model",
            &linear::<2, 1>(&[&[0.0, 1.0], &[-4.0, -4.0]], &[&[0.0], &[4.0]]),
            h,
        )
        .unwrap()
    };
    let reference = || [Signal::step(0.1, 0.0, 1.0).unwrap()];
    let push = || {
        LoadDisturbance::new(
            SVector::from([0.0, 1.0]),
            Signal::sine(0.5, 3.0, 0.0).unwrap(),
        )
        .unwrap()
    };
    let actuator = || Saturation::new(-1.5, 1.5).unwrap();
    let sensor = || [DeadZone::new(-0.01, 0.01, 1.0, 1.0).unwrap(); 2];
    let x0 = SVector::from([0.2, -0.1]);
    let mut by_hand = ClosedLoop {
        plant: plant(),
        plant_initial: x0,
        model: model(),
        model_initial: SVector::zeros(),
        reference: reference(),
        disturbances: vec![push()],
        actuator: actuator(),
        sensor: sensor(),
        controller: Follower { s: 0.0 },
    };
    let mut built = ClosedLoop::builder(plant(), Follower { s: 0.0 })
        .initial_state(x0)
        .reference_model(model(), SVector::zeros(), reference())
        .disturbance(push())
        .actuator(actuator())
        .sensor(sensor())
        .build()
        .unwrap();
    let expected = by_hand.run(&RUN).unwrap();
    assert_eq!(built.run(&RUN).unwrap(), expected);
    // Swapping the actuator is one call; the loop changes accordingly.
    let mut swapped = ClosedLoop::builder(plant(), Follower { s: 0.0 })
        .initial_state(x0)
        .reference_model(model(), SVector::zeros(), reference())
        .disturbance(push())
        .actuator(Passthrough)
        .sensor(sensor())
        .build()
        .unwrap();
    let free = swapped.run(&RUN).unwrap();
    assert_ne!(free.column("u1").unwrap(), expected.column("u1").unwrap());
    assert_eq!(
        free.column("v1").unwrap()[..10],
        expected.column("v1").unwrap()[..10]
    );
}

#[test]
fn closure_controllers_equal_the_controller_type() {
    let (h, period) = (0.001, 0.01);
    let expected = unit_sign_loop(h, period).run(&RUN).unwrap();
    let sys = double_integrator().to_state_space().unwrap();
    // The law of `SignLaw` with c = k = 1, written as a closure.
    let law = FnController::new(period, |m: &LoopMeasurement<0, 2, 0>| {
        SVector::<f64, 1>::new(
            -SwitchingFunction::Sign.apply(m.measured_output[0] + m.measured_output[1]),
        )
    })
    .unwrap();
    let mut sim = ClosedLoop::builder_from_state_space(&sys, h, law)
        .unwrap()
        .initial_state(SVector::from([1.0, 0.0]))
        .build()
        .unwrap();
    let trace = sim.run(&RUN).unwrap();
    // Everything but the diagnostic S, which this law does not expose.
    assert_eq!(
        trace.names(),
        &expected.names()[..expected.names().len() - 1]
    );
    for name in trace.names() {
        assert_eq!(
            trace.column(name).unwrap(),
            expected.column(name).unwrap(),
            "{name}"
        );
    }
    let law = FnControllerWithDiagnostics::new(
        period,
        ["S"],
        |m: &LoopMeasurement<0, 2, 0>, out: &mut [f64]| {
            let s = m.measured_output[0] + m.measured_output[1];
            out.fill(s);
            SVector::<f64, 1>::new(-SwitchingFunction::Sign.apply(s))
        },
    )
    .unwrap();
    let mut sim = ClosedLoop::builder_from_state_space(&sys, h, law)
        .unwrap()
        .initial_state(SVector::from([1.0, 0.0]))
        .build()
        .unwrap();
    assert_eq!(sim.run(&RUN).unwrap(), expected);
}

#[test]
fn run_result_holds_the_trace_columns() {
    let mut sim = ClosedLoop {
        reference: [Signal::ramp(0.0, 1.0).unwrap()],
        model: ExactZoh::new(
            "model",
            &linear::<2, 1>(&[&[0.0, 1.0], &[-4.0, -4.0]], &[&[0.0], &[4.0]]),
            0.001,
        )
        .unwrap(),
        model_initial: SVector::from([0.5, 0.0]),
        plant: ExactZoh::new(
            "plant",
            &linear::<2, 1>(&[&[0.0, 1.0], &[-1.0, -0.5]], &[&[0.0], &[1.0]]),
            0.001,
        )
        .unwrap(),
        plant_initial: SVector::from([0.2, -0.1]),
        disturbances: Vec::new(),
        actuator: Saturation::new(-1.0, 1.0).unwrap(),
        sensor: Passthrough,
        controller: Follower { s: 0.0 },
    };
    let options = RunOptions::new(1.0).with_decimation(7);
    let trace = sim.run(&options).unwrap();
    let result = sim.run_result(&options).unwrap();
    assert_eq!(result.len(), trace.len());
    // Each typed channel against the trace column of the same name.
    assert_eq!(result.time, trace.column("t").unwrap());
    let groups: [(&[String], Vec<Vec<f64>>); 6] = [
        (
            &result.reference.names,
            (0..1)
                .map(|i| result.reference.channel(i).unwrap())
                .collect(),
        ),
        (
            &result.model_states.names,
            (0..2)
                .map(|i| result.model_states.channel(i).unwrap())
                .collect(),
        ),
        (
            &result.plant_states.names,
            (0..2)
                .map(|i| result.plant_states.channel(i).unwrap())
                .collect(),
        ),
        (
            &result.measured_outputs.names,
            (0..2)
                .map(|i| result.measured_outputs.channel(i).unwrap())
                .collect(),
        ),
        (
            &result.controller_outputs.names,
            vec![result.controller_outputs.channel(0).unwrap()],
        ),
        (
            &result.actuator_outputs.names,
            vec![result.actuator_outputs.channel(0).unwrap()],
        ),
    ];
    let mut seen = vec!["t".to_owned()];
    for (names, columns) in groups {
        for (name, column) in names.iter().zip(columns) {
            assert_eq!(column, trace.column(name).unwrap(), "{name}");
            seen.push(name.clone());
        }
    }
    assert_eq!(result.diagnostics.names, ["S"]);
    assert_eq!(
        result.diagnostics.column("S").unwrap(),
        trace.column("S").unwrap()
    );
    seen.push("S".to_owned());
    assert_eq!(seen, trace.names());
    assert_eq!(
        result.plant_states.samples[3],
        SVector::from([
            trace.column("xp1").unwrap()[3],
            trace.column("xp2").unwrap()[3]
        ])
    );
    assert_eq!(
        result.plant_states.by_name("xp2"),
        Some(trace.column("xp2").unwrap().to_vec())
    );
    assert_eq!(result.plant_states.channel(2), None);
    // Both ways between the two forms.
    assert_eq!(result.to_trace().unwrap(), trace);
    assert_eq!(RunResult::from_trace(&trace).unwrap(), result);
}

/// `ẋ1 = x2`, `ẋ2 = −x1`, `ẋ3 = −x3 + t` from (1, 0, 0), as closures; its solution is
/// `(cos t, −sin t, t − 1 + e^{−t})`.
#[test]
fn closure_plant_under_rk4_converges_at_order_four() {
    let block = FnBlock::state_output(|t, x: &SVector<f64, 3>, u: &SVector<f64, 1>| {
        SVector::from([x[1], -x[0] + u[0], -x[2] + t])
    });
    let horizon = 1.0_f64;
    let exact = SVector::from([
        horizon.cos(),
        -horizon.sin(),
        horizon - 1.0 + (-horizon).exp(),
    ]);
    // A decade of steps, 0.1 down to 0.01.
    let steps_per_unit = [10, 14, 20, 28, 40, 56, 80, 100];
    let (mut logs_h, mut logs_e) = (Vec::new(), Vec::new());
    for &n in &steps_per_unit {
        let h = horizon / n as f64;
        let propagator = ExplicitBlock::new("plant", block, Integrator::Rk4, h).unwrap();
        let mut x = SVector::from([1.0, 0.0, 0.0]);
        for k in 0..n {
            propagator.advance_undisturbed(k as f64 * h, &mut x, &SVector::zeros());
        }
        logs_h.push(h.ln());
        logs_e.push((x - exact).norm().ln());
    }
    // Least-squares slope of ln e against ln h.
    let count = logs_h.len() as f64;
    let (mean_h, mean_e) = (
        logs_h.iter().sum::<f64>() / count,
        logs_e.iter().sum::<f64>() / count,
    );
    let covariance: f64 = logs_h
        .iter()
        .zip(&logs_e)
        .map(|(a, b)| (a - mean_h) * (b - mean_e))
        .sum();
    let variance: f64 = logs_h.iter().map(|a| (a - mean_h).powi(2)).sum();
    let slope = covariance / variance;
    // The error at h = 0.01 is ~1e-11, far above rounding (~1e-16 · 100 steps), so the
    // asymptotic slope 4 shows to within a few hundredths.
    assert!((slope - 4.0).abs() < 0.05, "slope {slope}");
    // The closures see the loop's time and input: the same block in a loop with a constant
    // command gives ẋ2 = −x1 + 1.
    let law = FnController::new(0.01, |_: &LoopMeasurement<0, 3, 0>| {
        SVector::<f64, 1>::new(1.0)
    })
    .unwrap();
    let mut sim = ClosedLoop::builder(
        ExplicitBlock::new("plant", block, Integrator::Rk4, 0.01).unwrap(),
        law,
    )
    .initial_state(SVector::from([1.0, 0.0, 0.0]))
    .build()
    .unwrap();
    let end = sim.run_without_trace(1.0).unwrap();
    // x1 = 1 (the equilibrium of x1'' = −x1 + 1 from rest at 1), x3 as before.
    assert!((end.plant_state()[0] - 1.0).abs() < 1e-12);
    assert!((end.plant_state()[2] - exact[2]).abs() < 1e-9);
}

#[test]
fn table_signals_are_exact_on_linear_data() {
    // v = 3 t − 1 at dyadic times, evaluated at dyadic times: every operation of the
    // interpolation is exact in binary floating point, so the values must be equal.
    let times: Vec<f64> = (0..9).map(|k| f64::from(k) / 4.0).collect();
    let values: Vec<f64> = times.iter().map(|t| 3.0 * t - 1.0).collect();
    let line = Signal::table(&times, &values, Interpolation::Linear).unwrap();
    let held = Signal::table(&times, &values, Interpolation::ZeroOrderHold).unwrap();
    for k in 0..=64 {
        let t = f64::from(k) / 32.0;
        assert_eq!(line.value(t), 3.0 * t - 1.0, "t = {t}");
        // Held: the value at the last sample time ⌊4t⌋/4.
        let sample = (4.0 * t).floor().min(8.0) / 4.0;
        assert_eq!(held.value(t), 3.0 * sample - 1.0, "t = {t}");
    }
    // Outside the table both hold the end values.
    assert_eq!([line.value(-1.0), line.value(5.0)], [-1.0, 5.0]);
    assert_eq!([held.value(-1.0), held.value(5.0)], [-1.0, 5.0]);
    // A table as a reference and a closure as a disturbance in a loop: the same numbers as
    // the shapes they copy.
    let sampled = Signal::table(&[0.0, 0.5], &[0.0, 1.0], Interpolation::ZeroOrderHold).unwrap();
    let closure = Signal::from_fn(|t| if t >= 0.5 { 1.0 } else { 0.0 });
    let step = Signal::step(0.5, 0.0, 1.0).unwrap();
    let run = |signal: Signal| {
        ClosedLoop::builder(
            ExactZoh::new("plant", &double_integrator(), 0.01).unwrap(),
            unit_sign_law(0.01),
        )
        .disturbance(LoadDisturbance::new(SVector::from([1.0, 0.0]), signal).unwrap())
        .build()
        .unwrap()
        .run(&RUN)
        .unwrap()
    };
    let expected = run(step);
    assert_eq!(run(sampled), expected);
    assert_eq!(run(closure), expected);
}

/// Saturation then backlash, written as one element by hand.
struct SaturatedPlay {
    limit: f64,
    half_width: f64,
    output: f64,
}

impl ScalarElement for SaturatedPlay {
    fn step(&mut self, v: f64) -> f64 {
        let w = v.clamp(-self.limit, self.limit);
        self.output = self.output.clamp(w - self.half_width, w + self.half_width);
        self.output
    }
    fn current_output(&self) -> f64 {
        self.output
    }
    fn reset(&mut self) {
        self.output = 0.0;
    }
}

#[test]
fn chained_and_single_elements_in_a_loop_equal_manual_composition() {
    let h = 0.001;
    let plant = || ExactZoh::new("plant", &double_integrator(), h).unwrap();
    let x0 = SVector::from([1.0, 0.0]);
    let chained = Saturation::new(-0.5, 0.5)
        .unwrap()
        .then(Backlash::new(0.05, 1.0, 0.0, 0.0).unwrap());
    let mut with_chain = ClosedLoop::builder(plant(), unit_sign_law(0.01))
        .initial_state(x0)
        .actuator(chained)
        .build()
        .unwrap();
    let by_hand = SaturatedPlay {
        limit: 0.5,
        half_width: 0.05,
        output: 0.0,
    };
    // The hand-written element as a one-element array: the old way to make a bank.
    let mut with_array = ClosedLoop::builder(plant(), unit_sign_law(0.01))
        .initial_state(x0)
        .actuator([by_hand])
        .build()
        .unwrap();
    let expected = with_array.run(&RUN).unwrap();
    assert_eq!(with_chain.run(&RUN).unwrap(), expected);
    // A tuple of two element types as a two-channel sensor, against the array of each.
    let sensor_loop = |sensor| {
        let mut sim = ClosedLoop::builder(plant(), unit_sign_law(0.01))
            .initial_state(x0)
            .sensor(sensor)
            .build()
            .unwrap();
        sim.run(&RUN).unwrap()
    };
    let dead = DeadZone::new(-0.1, 0.1, 1.0, 1.0).unwrap();
    let sat = Saturation::new(-0.2, 0.2).unwrap();
    let mixed = {
        let mut sim = ClosedLoop::builder(plant(), unit_sign_law(0.01))
            .initial_state(x0)
            .sensor((dead, sat))
            .build()
            .unwrap();
        sim.run(&RUN).unwrap()
    };
    // Channel 1 through the dead zone, channel 2 through the saturation: recompute y_m from
    // the recorded plant states.
    for ((&x1, &x2), (&y1, &y2)) in mixed
        .column("xp1")
        .unwrap()
        .iter()
        .zip(mixed.column("xp2").unwrap())
        .zip(
            mixed
                .column("ym1")
                .unwrap()
                .iter()
                .zip(mixed.column("ym2").unwrap()),
        )
    {
        assert_eq!((y1, y2), (dead.characteristic(x1), sat.characteristic(x2)));
    }
    assert_ne!(mixed, sensor_loop([dead; 2]));
}

#[test]
fn a_loop_without_model_uses_the_plant_step() {
    let sim = ClosedLoop::builder(
        ExactZoh::new("plant", &double_integrator(), 0.002).unwrap(),
        unit_sign_law(0.01),
    )
    .build()
    .unwrap();
    assert_eq!(sim.model, NoBlock::new(0.002).unwrap());
    assert_eq!(sim.plant_initial, SVector::<f64, 2>::zeros());
    assert_eq!(sim.plant.step_size(), 0.002);
}
