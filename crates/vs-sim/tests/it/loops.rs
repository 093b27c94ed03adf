//! The sampled loops on cases whose reaching time and band follow by hand, checked with the
//! metrics and against an independent scalar recursion.

use nalgebra::SVector;
use vs_control::sliding_mode::SwitchingFunction;
use vs_control::{Controller, LoopMeasurement};
use vs_plant::block::ScalarElement;
use vs_sim::closed_loop::{ClosedLoop, RunOptions};
use vs_sim::elements::Passthrough;
use vs_sim::metrics::{SlidingMetricsOptions, sliding_metrics, tracking_metrics};
use vs_sim::propagator::{ExactZoh, NoBlock};
use vs_sim::signals::{LoadDisturbance, Signal};

use crate::common::{SignLaw, double_integrator, linear};

/// The double-integrator loop `u = −k sign(c x1 + x2)` from `x = (x10, 0)`.
fn sign_loop(
    c: f64,
    k: f64,
    x10: f64,
    period: f64,
    h: f64,
) -> ClosedLoop<ExactZoh<2, 1, 2>, NoBlock, Passthrough, Passthrough, SignLaw, 2, 0, 0> {
    ClosedLoop {
        plant: ExactZoh::new("plant", &double_integrator(), h).unwrap(),
        plant_initial: SVector::<f64, 2>::new(x10, 0.0),
        model: NoBlock::new(h).unwrap(),
        model_initial: SVector::zeros(),
        reference: [],
        disturbances: Vec::new(),
        actuator: Passthrough,
        sensor: Passthrough,
        controller: SignLaw {
            c,
            k,
            period,
            s: 0.0,
        },
    }
}

#[test]
fn double_integrator_sliding_mode_reaching_time_band_and_switching() {
    // Reaching phase with u = −k: x2 = −k t, x1 = x10 − k t²/2, so s = c x1 + x2 vanishes at
    // t_r = (−k + sqrt(k² + 2 c² k x10)) / (c k) = √3 − 1 ≈ 0.732 for c = k = x10 = 1.
    // With the control sampled every T_c, |ṡ| = |c x2 + u| ≤ k + c |x2(t_r)| = √3 just after
    // reaching (and |x2| only decreases while sliding), so |s| stays below √3 T_c.
    let (c, k, x10, period, h) = (1.0, 1.0, 1.0, 0.01, 0.001);
    let mut sim = sign_loop(c, k, x10, period, h);
    let trace = sim.run(&RunOptions::new(8.0)).unwrap();
    let t = trace.column("t").unwrap();
    let x1 = trace.column("xp1").unwrap();
    let x2 = trace.column("xp2").unwrap();
    let u = trace.column("u1").unwrap();
    // s on the integration grid, from the states (not from the controller's held value).
    let s: Vec<f64> = x1.iter().zip(x2).map(|(a, b)| c * a + b).collect();
    let t_r = (-k + (k * k + 2.0 * c * c * k * x10).sqrt()) / (c * k);
    let band = 3.0_f64.sqrt() * period;
    let m = sliding_metrics(t, &s, u, &SlidingMetricsOptions::new(band, 0.2)).unwrap();
    let reaching = m.reaching_time.unwrap();
    eprintln!(
        "double integrator: t_r (continuous) {t_r:.5}, reaching {reaching:.4}, band {:.5} (bound {band:.5}), switching {:.2} Hz, HF RMS {:.3}",
        m.sliding_band.unwrap(),
        m.switching_frequency.unwrap(),
        m.control_high_frequency_rms.unwrap()
    );
    // |s| ≤ band first happens within band/|ṡ| ≤ T_c before t_r (|ṡ| = √3 there).
    assert!(
        reaching <= t_r + h && reaching >= t_r - period - h,
        "{reaching} vs {t_r}"
    );
    // After reaching the sampled switching keeps |s| below √3 T_c (the hand bound).
    let sliding_band = m.sliding_band.unwrap();
    assert!(
        sliding_band <= band * (1.0 + 1e-9),
        "{sliding_band} > {band}"
    );
    assert_eq!(m.control_peak_to_peak, Some(2.0 * k));

    // Independent check of the sampled loop: the exact ZOH recursion of the double
    // integrator over one controller period, x1 += x2 T + u T²/2, x2 += u T, written out
    // by hand. Its sign changes per second after reaching must equal the metric's.
    let (mut r1, mut r2) = (x10, 0.0);
    let mut last_u = 0.0;
    let mut changes = 0usize;
    let n_samples = (8.0 / period).round() as usize;
    // The metric counts changes between grid rows after the reaching row.
    let reached_row = (reaching / h).round() as usize;
    for j in 0..=n_samples {
        let uj = -k * (c * r1 + r2).signum();
        // The loop's trace holds u from sample j over (j T, (j+1) T); the recorded row at
        // t = 8 is the last one.
        if j * 10 > reached_row && last_u != 0.0 && uj != last_u {
            changes += 1;
        }
        last_u = uj;
        // The simulated state at this sample must agree with the recursion (to rounding
        // accumulated over 10 ZOH sub-steps per sample, 800 samples: 1e-10 is generous).
        let row = j * 10;
        assert!(
            (x1[row] - r1).abs() < 1e-10 && (x2[row] - r2).abs() < 1e-10,
            "sample {j}"
        );
        r1 += r2 * period + uj * period * period / 2.0;
        r2 += uj * period;
    }
    let duration = t[t.len() - 1] - reaching;
    let expected = changes as f64 / duration;
    let f = m.switching_frequency.unwrap();
    assert!((f - expected).abs() < 1e-9, "{f} vs {expected}");
    // The switching cannot exceed one sign change per sample.
    assert!(f <= 1.0 / period + 1e-9);
    // The controller's own S column is the same quantity, held between samples.
    let s_held = trace.column("S").unwrap();
    assert!((s_held[10] - s[10]).abs() < 1e-12);
}

/// Paper A's loop shape on a scalar case: model `ẋm = −2 xm + 2 r`, plant `ẋp = −xp + u + d`,
/// `S = xm − xp`, `u = −2 xm + 2 r + xp + k sign(S)`, so `Ṡ = −k sign(S) − d`.
struct ModelFollowing {
    k: f64,
    period: f64,
    s: f64,
}

impl Controller for ModelFollowing {
    type Measurement = LoopMeasurement<1, 1, 1>;
    type Output = SVector<f64, 1>;
    fn sample_period(&self) -> f64 {
        self.period
    }
    fn update(&mut self, m: &Self::Measurement) -> Self::Output {
        let (xm, xp, r) = (m.model_state[0], m.measured_output[0], m.reference[0]);
        self.s = xm - xp;
        SVector::<f64, 1>::new(
            -2.0 * xm + 2.0 * r + xp + self.k * SwitchingFunction::Sign.apply(self.s),
        )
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

#[test]
fn model_following_loop_reaches_in_hand_computed_time_under_disturbance() {
    // r = 1 and xm(0) = 1 keep xm = 1; xp(0) = 0 gives S(0) = 1. With d = 0.5 constant and
    // k = 2, Ṡ = −k − d = −2.5 until reaching, so t_r = 1 / 2.5 = 0.4; the control is
    // sampled, so |S| = 0 is crossed within one period after, and afterwards |S| ≤
    // (k + d) T_c per sample.
    let (h, period, k, d) = (1e-3, 5e-3, 2.0, 0.5);
    let model = linear::<1, 1>(&[&[-2.0]], &[&[2.0]]);
    let plant = linear::<1, 1>(&[&[-1.0]], &[&[1.0]]);
    let mut sim = ClosedLoop {
        plant: ExactZoh::new("plant", &plant, h).unwrap(),
        plant_initial: SVector::<f64, 1>::new(0.0),
        model: ExactZoh::new("model", &model, h).unwrap(),
        model_initial: SVector::<f64, 1>::new(1.0),
        reference: [Signal::constant(1.0).unwrap()],
        disturbances: vec![
            LoadDisturbance::new(SVector::<f64, 1>::new(1.0), Signal::constant(d).unwrap())
                .unwrap(),
        ],
        actuator: Passthrough,
        sensor: Passthrough,
        controller: ModelFollowing { k, period, s: 0.0 },
    };
    let trace = sim.run(&RunOptions::new(2.0)).unwrap();
    let t = trace.column("t").unwrap();
    let xm = trace.column("xm1").unwrap();
    let xp = trace.column("xp1").unwrap();
    let e: Vec<f64> = xm.iter().zip(xp).map(|(a, b)| a - b).collect();
    let band = (k + d) * period;
    let m = sliding_metrics(
        t,
        &e,
        trace.column("u1").unwrap(),
        &SlidingMetricsOptions::new(band, 0.05),
    )
    .unwrap();
    let reaching = m.reaching_time.unwrap();
    // S(t) = 1 − 2.5 t exactly in the reaching phase (ZOH is exact, u and d constant):
    // |S| ≤ band first at t = (1 − band)/2.5, on the grid of h.
    let expected = (1.0 - band) / 2.5;
    assert!(
        (reaching - expected).abs() <= h + 1e-12,
        "{reaching} vs {expected}"
    );
    assert!(m.sliding_band.unwrap() <= band * (1.0 + 1e-9));
    // The model state is exact: r = xm = 1 is an equilibrium of ẋm = −2 xm + 2 r.
    assert!(xm.iter().all(|v| (v - 1.0).abs() < 1e-12));
    // Tracking error after 0.5 s is within the band; the IAE is dominated by the reaching
    // triangle ∫₀^0.4 (1 − 2.5 t) dt = 0.2, plus at most band · 1.6 s of chattering.
    let start = t.iter().position(|&v| v >= 0.5).unwrap();
    let tail = tracking_metrics(&t[start..], &e[start..]).unwrap();
    assert!(tail.max_abs <= band * (1.0 + 1e-9));
    let whole = tracking_metrics(t, &e).unwrap();
    assert!(
        whole.iae >= 0.2 - 1e-3 && whole.iae <= 0.2 + band * 1.6 + 1e-3,
        "{}",
        whole.iae
    );
}

/// A play operator (backlash) of half-width w on the actuator channel.
struct Play {
    half_width: f64,
    output: f64,
}

impl ScalarElement for Play {
    fn step(&mut self, v: f64) -> f64 {
        self.output = self.output.clamp(v - self.half_width, v + self.half_width);
        self.output
    }
    fn current_output(&self) -> f64 {
        self.output
    }
    fn reset(&mut self) {
        self.output = 0.0;
    }
}

/// A sensor gain that counts how often it is stepped.
struct CountingGain {
    gain: f64,
    last: f64,
    steps: usize,
}

impl ScalarElement for CountingGain {
    fn step(&mut self, v: f64) -> f64 {
        self.steps += 1;
        self.last = self.gain * v;
        self.last
    }
    fn current_output(&self) -> f64 {
        self.last
    }
    fn reset(&mut self) {
        self.steps = 0;
        self.last = 0.0;
    }
}

/// Paper B's loop shape: `v = −k sign(y_m)` from the measured output only.
struct OutputRelay {
    k: f64,
    period: f64,
}

impl Controller for OutputRelay {
    type Measurement = LoopMeasurement<0, 1, 0>;
    type Output = SVector<f64, 1>;
    fn sample_period(&self) -> f64 {
        self.period
    }
    fn update(&mut self, m: &Self::Measurement) -> Self::Output {
        SVector::<f64, 1>::new(-self.k * SwitchingFunction::Sign.apply(m.measured_output[0]))
    }
    fn reset(&mut self) {}
}

#[test]
fn output_feedback_loop_with_actuator_backlash_and_sensor_gain() {
    // ẋ = u, y = x, x(0) = 1; the relay commands v = −k, the backlash of half-width w
    // passes u = −(k − w), so y reaches 0 at t = 1 / (k − w) = 4/3 for k = 1, w = 0.25.
    // The sensor gain 2 changes no sign. Each element is stepped at every grid point.
    let (h, period) = (1e-3, 1e-2);
    let plant = linear::<1, 1>(&[&[0.0]], &[&[1.0]]);
    let mut sim = ClosedLoop {
        plant: ExactZoh::new("plant", &plant, h).unwrap(),
        plant_initial: SVector::<f64, 1>::new(1.0),
        model: NoBlock::new(h).unwrap(),
        model_initial: SVector::zeros(),
        reference: [],
        disturbances: Vec::new(),
        actuator: [Play {
            half_width: 0.25,
            output: 0.0,
        }],
        sensor: [CountingGain {
            gain: 2.0,
            last: 0.0,
            steps: 0,
        }],
        controller: OutputRelay { k: 1.0, period },
    };
    let trace = sim.run(&RunOptions::new(3.0).with_decimation(10)).unwrap();
    // 3000 steps → 3001 grid points, every 10th recorded.
    assert_eq!(sim.sensor[0].steps, 3001);
    assert_eq!(trace.len(), 301);
    let t = trace.column("t").unwrap();
    let y = trace.column("xp1").unwrap();
    let ym = trace.column("ym1").unwrap();
    assert!((ym[5] - 2.0 * y[5]).abs() < 1e-15);
    let u = trace.column("u1").unwrap();
    assert!((u[1] + 0.75).abs() < 1e-15);
    let m = sliding_metrics(t, y, u, &SlidingMetricsOptions::new(0.02, 0.1)).unwrap();
    // y = 1 − 0.75 t ≤ 0.02 from t = 0.98 / 0.75 ≈ 1.3067, on the recorded grid of 0.01.
    let reaching = m.reaching_time.unwrap();
    assert!((reaching - 0.98 / 0.75).abs() <= 0.01, "{reaching}");
    // After reaching, the backlash eats 2w of each reversal of v = ±1, so u = ±0.75 and
    // y moves by at most 0.75 per second between samples: |y| ≤ 0.75 · T_c + one
    // reversal's dead time. The loop stays in the band.
    assert!(m.sliding_band.unwrap() <= 0.02);
}

#[test]
fn trace_csv_parses_back_to_the_recorded_values() {
    let mut sim = sign_loop(1.0, 1.0, 1.0, 0.01, 0.001);
    let trace = sim.run(&RunOptions::new(0.5).with_decimation(5)).unwrap();
    let mut buffer = Vec::new();
    trace.write_csv(&mut buffer).unwrap();
    let text = String::from_utf8(buffer).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, ["t", "xp1", "xp2", "ym1", "ym2", "v1", "u1", "S"]);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), trace.len());
    assert_eq!(rows.len(), 101);
    for (j, name) in header.iter().enumerate() {
        let column = trace.column(name).unwrap();
        for (row, value) in rows.iter().zip(column) {
            assert_eq!(row[j].to_bits(), value.to_bits(), "column {name}");
        }
    }
}

/// A nonlinear block `ẋ = −x² + u`, `y = x`.
struct Quadratic;

impl vs_plant::block::ContinuousBlock<1, 1, 1> for Quadratic {
    fn derivative(&self, _t: f64, x: &SVector<f64, 1>, u: &SVector<f64, 1>) -> SVector<f64, 1> {
        SVector::<f64, 1>::new(-x[0] * x[0] + u[0])
    }
    fn output(&self, _t: f64, x: &SVector<f64, 1>, _u: &SVector<f64, 1>) -> SVector<f64, 1> {
        *x
    }
}

#[test]
fn nonlinear_plant_integrated_by_rk4_inside_the_loop() {
    // With zero control and a unit load disturbance, ẋ = 1 − x² from 0 gives x = tanh t.
    // RK4 with h = 1e-3 has a global error of order h⁴ ≈ 1e-12 here.
    let h = 1e-3;
    let plant = vs_sim::propagator::ExplicitBlock::new(
        "truth plant",
        Quadratic,
        vs_sim::integrator::Integrator::Rk4,
        h,
    )
    .unwrap();
    let mut sim = ClosedLoop {
        plant,
        plant_initial: SVector::<f64, 1>::zeros(),
        model: NoBlock::new(h).unwrap(),
        model_initial: SVector::zeros(),
        reference: [],
        disturbances: vec![
            LoadDisturbance::new(SVector::<f64, 1>::new(1.0), Signal::constant(1.0).unwrap())
                .unwrap(),
        ],
        actuator: Passthrough,
        sensor: Passthrough,
        controller: OutputRelay { k: 0.0, period: h },
    };
    let trace = sim.run(&RunOptions::new(2.0).with_decimation(100)).unwrap();
    let t = trace.column("t").unwrap();
    let x = trace.column("xp1").unwrap();
    let worst = t
        .iter()
        .zip(x)
        .map(|(t, x)| (x - t.tanh()).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-10, "{worst:e}");
}
