//! Paper A's section 6: Fig. 3a (1 p.u. step of the model input) and Fig. 3b (±0.2 p.u.
//! steps of the plant's speed reference), with the computed and the printed switching
//! vector, and the open loop for contrast.

use crate::paper_a::scenario::{PaperAOptions, SurfaceChoice, paper_a_loop, switching_vector};
use nalgebra::SVector;
use vs_control::{Controller, LoopMeasurement};
use vs_sim::closed_loop::{ClosedLoop, RunOptions};
use vs_sim::metrics::{SlidingMetricsOptions, settling_time, sliding_metrics, tracking_metrics};
use vs_sim::trace::Trace;

use crate::reproduce::Context;
use crate::reproduce::e;
use crate::reproduce::plot::{Figure, Panel, Series, thin};
use crate::reproduce::report::num;
use crate::reproduce::summary::Check;

/// Open loop: the model-following feedforward `u = B_p⁺ B_m r` (= 0.9 r) and no feedback.
struct Feedforward {
    gain: f64,
    period: f64,
}

impl Controller for Feedforward {
    type Measurement = LoopMeasurement<5, 5, 1>;
    type Output = SVector<f64, 1>;
    fn sample_period(&self) -> f64 {
        self.period
    }
    fn update(&mut self, m: &Self::Measurement) -> Self::Output {
        SVector::<f64, 1>::new(self.gain * m.reference[0])
    }
    fn reset(&mut self) {}
}

/// Results of one closed-loop run.
pub struct RunResult {
    /// The trace (every step).
    pub trace: Trace,
    /// First time |S| ≤ band.
    pub reaching: Option<f64>,
    /// max |S| after reaching.
    pub band: Option<f64>,
    /// The band used for reaching: 2 k_max T_c.
    pub band_limit: f64,
    /// Speed error x_m2 − x_p2 at the end.
    pub final_speed_error: f64,
    /// RMS of the speed error over the run.
    pub rms_speed_error: f64,
    /// Switching frequency of u after reaching (Hz).
    pub switching_frequency: Option<f64>,
    /// Peak-to-peak of u after reaching.
    pub control_peak_to_peak: Option<f64>,
    /// The largest switching gain.
    pub gain_max: f64,
}

/// Runs a configuration of the paper-A loop and computes its metrics.
pub fn run_config(config: &PaperAOptions, horizon: f64) -> Result<RunResult, String> {
    let mut sim = paper_a_loop(config).map_err(e)?;
    let trace = sim.run(&RunOptions::new(horizon)).map_err(e)?;
    metrics(trace, config.controller_period)
}

/// Metrics of a paper-A trace.
pub fn metrics(trace: Trace, period: f64) -> Result<RunResult, String> {
    let t = trace.column("t").map_err(e)?;
    let s = trace.column("S1").map_err(e)?;
    let u = trace.column("u1").map_err(e)?;
    let k = trace.column("k").map_err(e)?;
    let xm2 = trace.column("xm2").map_err(e)?;
    let xp2 = trace.column("ym2").map_err(e)?;
    let gain_max = k.iter().copied().fold(0.0, f64::max);
    let band_limit = 2.0 * gain_max * period;
    let m = sliding_metrics(t, s, u, &SlidingMetricsOptions::new(band_limit, 0.01)).map_err(e)?;
    let err: Vec<f64> = xm2.iter().zip(xp2).map(|(a, b)| a - b).collect();
    let tracking = tracking_metrics(t, &err).map_err(e)?;
    Ok(RunResult {
        reaching: m.reaching_time,
        band: m.sliding_band,
        band_limit,
        final_speed_error: err.last().copied().unwrap_or(f64::NAN),
        rms_speed_error: tracking.rms,
        switching_frequency: m.switching_frequency,
        control_peak_to_peak: m.control_peak_to_peak,
        gain_max,
        trace,
    })
}

fn open_loop(config: &PaperAOptions, horizon: f64) -> Result<Trace, String> {
    let l = paper_a_loop(config).map_err(e)?;
    let mut sim = ClosedLoop {
        plant: l.plant,
        plant_initial: l.plant_initial,
        model: l.model,
        model_initial: l.model_initial,
        reference: l.reference,
        disturbances: l.disturbances,
        actuator: l.actuator,
        sensor: l.sensor,
        controller: Feedforward {
            gain: 0.9,
            period: config.controller_period,
        },
    };
    sim.run(&RunOptions::new(horizon)).map_err(e)
}

fn series(trace: &Trace, x: &str, y: &str, label: &str, colour: usize) -> Result<Series, String> {
    let t = trace.column(x).map_err(e)?;
    let v = trace.column(y).map_err(e)?;
    Ok(Series::line(
        label,
        thin(t.iter().copied().zip(v.iter().copied()).collect(), 1600),
        colour,
    ))
}

fn record(ctx: &mut Context, key: &str, r: &RunResult) {
    let s = &mut ctx.summary;
    let opt = |x: Option<f64>| x.unwrap_or(f64::NAN);
    s.number(
        format!("{key}.reaching_time"),
        opt(r.reaching),
        Check::Close {
            rel: 0.0,
            abs: 2e-3,
        },
    );
    s.number(
        format!("{key}.sliding_band"),
        opt(r.band),
        Check::AtMost(r.band_limit),
    );
    s.number(
        format!("{key}.band_limit"),
        r.band_limit,
        Check::Close {
            rel: 0.05,
            abs: 1e-6,
        },
    );
    s.number(
        format!("{key}.final_speed_error"),
        r.final_speed_error,
        Check::Close {
            rel: 0.05,
            abs: 1e-4,
        },
    );
    s.number(
        format!("{key}.rms_speed_error"),
        r.rms_speed_error,
        Check::Close {
            rel: 0.05,
            abs: 1e-4,
        },
    );
    s.number(
        format!("{key}.switching_frequency_hz"),
        opt(r.switching_frequency),
        Check::Record,
    );
    s.number(
        format!("{key}.control_peak_to_peak"),
        opt(r.control_peak_to_peak),
        Check::Record,
    );
    s.number(
        format!("{key}.gain_max"),
        r.gain_max,
        Check::Close {
            rel: 0.05,
            abs: 1e-3,
        },
    );
}

fn row(label: &str, r: &RunResult) -> Vec<String> {
    let opt = |x: Option<f64>, d: usize| x.map_or("not reached".to_string(), |v| num(v, d));
    vec![
        label.to_string(),
        opt(r.reaching, 3),
        opt(r.band, 3),
        num(r.band_limit, 3),
        num(r.final_speed_error, 3),
        num(r.rms_speed_error, 3),
        opt(r.switching_frequency, 4),
        opt(r.control_peak_to_peak, 4),
    ]
}

const HEADER: [&str; 8] = [
    "run",
    "reaching time (s)",
    "max |S| after reaching",
    "band 2 k_max T_c",
    "speed error at the end",
    "RMS speed error",
    "switching frequency (Hz)",
    "u peak-to-peak after reaching",
];

/// Item 4 of the reproduction issue.
pub fn section_6(ctx: &mut Context) -> Result<(), String> {
    let horizon = if ctx.quick { 1.0 } else { 2.0 };
    ctx.report
        .heading(3, "A.4 Simulations of section 6 (Fig. 3a and 3b)");
    let base = PaperAOptions::figure_3a().map_err(e)?;
    let c_computed = switching_vector(SurfaceChoice::Computed).map_err(e)?;
    ctx.report.para(&format!(
        "Set-up (the figures themselves are missing from the paper; these are documented \
         choices): printed A_p, B_p, A_m, B_m, D = e1; both LTI blocks discretised exactly (ZOH) \
         at h = {} s; the controller (the law of the derivation, `sign` switching) sampled every \
         T_c = {} s with its output held; design bounds |ΔA_ij| ≤ {} |A_ij|, |ΔB_ij| ≤ {} |B_ij|, \
         |F| ≤ {}, η = {}; zero initial state. Fig. 3a: the model input r steps to 1 p.u. at \
         t = 0 and the plant's speed reference F stays 0. Fig. 3b: r = 0 and F steps to ±0.2 p.u. \
         (the integral state x1 integrates Δω_ref − Δω). The computed C is \
         [{}]; the printed C is [−0.545, −0.398, −0.398, 1, 0]. The open loop applies the \
         model-following feedforward u = B_p⁺ B_m r = 0.9 r and no feedback.",
        base.step,
        base.controller_period,
        base.a_relative_bound,
        base.b_relative_bound,
        base.f_bound,
        base.eta,
        c_computed
            .iter()
            .map(|c| num(*c, 4))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    let mut rows = Vec::new();
    let mut settling_3b = None;
    for (fig_key, fig_label, make) in [
        ("fig3a", "Fig. 3a: r = 1 p.u.", None),
        ("fig3b_plus", "Fig. 3b: F = +0.2 p.u.", Some(0.2)),
        ("fig3b_minus", "Fig. 3b: F = −0.2 p.u.", Some(-0.2)),
    ] {
        let config = match make {
            None => PaperAOptions::figure_3a(),
            Some(change) => PaperAOptions::figure_3b(change),
        }
        .map_err(e)?;
        let computed = run_config(&config, horizon)?;
        let printed = run_config(
            &PaperAOptions {
                surface: SurfaceChoice::Printed,
                ..config.clone()
            },
            horizon,
        )?;
        let open = open_loop(&config, horizon)?;
        record(ctx, &format!("paper_a.{fig_key}.computed_c"), &computed);
        if let Some(change) = make {
            let t = computed.trace.column("t").map_err(e)?;
            let y = computed.trace.column("xp2").map_err(e)?;
            let ts = settling_time(t, y, change, 0.02 * change.abs()).map_err(e)?;
            ctx.summary.number(
                format!("paper_a.{fig_key}.computed_c.settling_time_2pct"),
                ts.unwrap_or(f64::NAN),
                Check::Close {
                    rel: 0.02,
                    abs: 2e-3,
                },
            );
            settling_3b = ts;
        }
        record(ctx, &format!("paper_a.{fig_key}.printed_c"), &printed);
        rows.push(row(&format!("{fig_label}, computed C"), &computed));
        rows.push(row(&format!("{fig_label}, printed C"), &printed));
        for (c_key, c_label, r) in [
            ("computed", "computed C", &computed),
            ("printed", "printed C", &printed),
        ] {
            let fig = Figure {
                title: format!("Paper A, {fig_label}, {c_label}"),
                x_label: "t (s)".into(),
                panels: vec![
                    Panel {
                        y_label: "speed change Δω (p.u.)".into(),
                        series: vec![
                            series(&r.trace, "t", "xm2", "model x_m2", 0)?,
                            series(&r.trace, "t", "xp2", "plant x_p2 (load)", 1)?,
                            series(&r.trace, "t", "xp3", "plant x_p3 (motor)", 3)?,
                            series(&open, "t", "xp2", "open loop x_p2", 5)?,
                        ],
                    },
                    Panel {
                        y_label: "S = C (x_m − x_p)".into(),
                        series: vec![series(&r.trace, "t", "S1", "", 2)?],
                    },
                    Panel {
                        y_label: "u = Δv_a".into(),
                        series: vec![series(&r.trace, "t", "u1", "", 4)?],
                    },
                ],
            };
            let file = format!("paper_a_{fig_key}_{c_key}.svg");
            let path = ctx.figure(&file, &fig)?;
            ctx.report.figure(
                &path,
                &format!("{fig_label}, {c_label}: speeds, sliding variable, control."),
            );
            // A decimated CSV trace (every 20th step).
            let cols = [
                "t", "r1", "xm1", "xm2", "xp1", "xp2", "xp3", "xp4", "xp5", "u1", "S1", "k",
            ];
            let data: Vec<&[f64]> = cols
                .iter()
                .map(|c| r.trace.column(c).map_err(e))
                .collect::<Result<_, _>>()?;
            let rows_csv: Vec<Vec<f64>> = (0..r.trace.len())
                .step_by(20)
                .map(|i| data.iter().map(|col| col[i]).collect())
                .collect();
            ctx.csv(&format!("paper_a_{fig_key}_{c_key}.csv"), &cols, &rows_csv)?;
        }
    }
    ctx.report.table(&HEADER, &rows);
    let settling = settling_3b.map_or("does not settle".to_string(), |t| {
        format!("settles within 2 % in {} s", num(t, 3))
    });
    ctx.report.para(&format!(
        "Reading the table: from rest S(0) = 0, so the state starts on the surface and stays \
         within a band of about one sample of the switching rate (reaching is immediate). With \
         the computed C the plant speed follows the model speed up to the error that the \
         unmatched entries of A_m − A_p force even in an ideal sliding mode (the tests of \
         `vs-sim` check the sampled loop against the ideal sliding motion solved in closed \
         form, to 5 %). With the printed C the sliding mode exists (|S| stays in the band) but \
         the motion on the surface is unstable, so the error grows like e^{{3t}}: the paper's \
         claim that its C gives poles −4, −6 and a fast, invariant response cannot be \
         reproduced with the printed numbers. For Fig. 3b the reference change F enters \
         through D = e1, outside the range of B_p, and the model does not see it: the plant \
         speed settles at the new reference (x_p2 → F, the integral state x1 forces it) while \
         the model stays at rest, so the speed error against the model ends at −F by \
         construction. The paper's Fig. 3b shows the plant response to the reference change; \
         with the computed C the plant speed {settling}."
    ));
    Ok(())
}
