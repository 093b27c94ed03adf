//! Beyond paper A: the same controller on the truth model (nonlinear motor, real gear
//! backlash, load-torque steps), and the chattering and tracking error against the boundary
//! layer width and the controller sample period.

use crate::paper_a::scenario::{PaperAOptions, paper_a_loop};
use crate::paper_a::truth::{SPEED_PER_UNIT, TruthPlant, truth_loop};
use vs_control::model_following::SwitchingFunction;
use vs_sim::closed_loop::RunOptions;
use vs_sim::metrics::{SlidingMetricsOptions, settling_time, sliding_metrics};
use vs_sim::signals::Signal;

use super::simulation::{RunResult, metrics};
use crate::reproduce::Context;
use crate::reproduce::e;
use crate::reproduce::plot::{Figure, Panel, Series, thin};
use crate::reproduce::report::num;
use crate::reproduce::summary::Check;

fn line(
    trace: &vs_sim::trace::Trace,
    y: &str,
    label: &str,
    colour: usize,
    scale: f64,
) -> Result<Series, String> {
    let t = trace.column("t").map_err(e)?;
    let v = trace.column(y).map_err(e)?;
    Ok(Series::line(
        label,
        thin(
            t.iter().zip(v).map(|(a, b)| (*a, b * scale)).collect(),
            1600,
        ),
        colour,
    ))
}

/// The truth-model runs.
pub fn truth_model(ctx: &mut Context) -> Result<(), String> {
    ctx.report
        .heading(3, "A.5 The controller on a truth model of the gear");
    let horizon = if ctx.quick { 2.5 } else { 4.0 };
    let change = 0.2 * SPEED_PER_UNIT;
    let plant = TruthPlant::paper_a().map_err(e)?;
    let tau0 = plant.equilibrium().inputs[2];
    let torque_step = 0.1 * tau0;
    let config = PaperAOptions {
        model_input: Signal::constant(0.0).map_err(e)?,
        plant_reference: Signal::step(0.0, 0.0, change).map_err(e)?,
        f_bound: change,
        ..PaperAOptions::figure_3a().map_err(e)?
    };
    let torque = Signal::step_sequence(0.0, &[(2.0, torque_step), (3.0, 0.0)]).map_err(e)?;
    let mut rows = Vec::new();
    let mut traces = Vec::new();
    let mut settle = Vec::new();
    let mut p2p = Vec::new();
    for (key, label, truth) in [
        ("linear", "printed linear plant", false),
        ("truth", "truth model (backlash gear)", true),
    ] {
        let trace = if truth {
            let mut sim = truth_loop(&config, torque.clone()).map_err(e)?;
            sim.run(&RunOptions::new(horizon)).map_err(e)?
        } else {
            let mut sim = paper_a_loop(&config).map_err(e)?;
            sim.run(&RunOptions::new(horizon)).map_err(e)?
        };
        let t = trace.column("t").map_err(e)?;
        let xp2 = trace.column("ym2").map_err(e)?;
        let before_torque = t.iter().position(|&x| x >= 2.0).unwrap_or(t.len());
        let ts = settling_time(
            &t[..before_torque],
            &xp2[..before_torque],
            change,
            0.02 * change,
        )
        .map_err(e)?;
        let xp2_final = *xp2.last().unwrap_or(&f64::NAN);
        let r: RunResult = metrics(trace, config.controller_period)?;
        let s = &mut ctx.summary;
        let opt = |x: Option<f64>| x.unwrap_or(f64::NAN);
        s.number(
            format!("paper_a.truth.{key}.settling_time_2pct"),
            opt(ts),
            Check::Close {
                rel: 0.05,
                abs: 5e-3,
            },
        );
        s.number(
            format!("paper_a.truth.{key}.sliding_band"),
            opt(r.band),
            Check::AtMost(r.band_limit),
        );
        s.number(
            format!("paper_a.truth.{key}.control_peak_to_peak"),
            opt(r.control_peak_to_peak),
            Check::Record,
        );
        s.number(
            format!("paper_a.truth.{key}.final_speed"),
            xp2_final,
            Check::Close {
                rel: 0.02,
                abs: 0.05,
            },
        );
        settle.push(ts);
        p2p.push(r.control_peak_to_peak);
        rows.push(vec![
            label.to_string(),
            ts.map_or("not settled".into(), |v| num(v, 3)),
            r.band.map_or("not reached".into(), |v| num(v, 3)),
            num(r.band_limit, 3),
            num(xp2_final, 5),
            r.control_peak_to_peak.map_or("—".into(), |v| num(v, 4)),
        ]);
        traces.push(r.trace);
    }
    let fig = Figure {
        title: "Paper A controller: printed linear plant vs truth model (+0.2 p.u. reference, +10 % load torque from 2 s to 3 s)".into(),
        x_label: "t (s)".into(),
        panels: vec![
            Panel {
                y_label: "load speed change (p.u.)".into(),
                series: vec![
                    line(&traces[0], "ym2", "linear plant", 0, 1.0 / SPEED_PER_UNIT)?,
                    line(&traces[1], "ym2", "truth model, load", 1, 1.0 / SPEED_PER_UNIT)?,
                    line(&traces[1], "ym3", "truth model, motor", 3, 1.0 / SPEED_PER_UNIT)?,
                ],
            },
            Panel {
                y_label: "S".into(),
                series: vec![
                    line(&traces[0], "S1", "linear plant", 0, 1.0)?,
                    line(&traces[1], "S1", "truth model", 1, 1.0)?,
                ],
            },
            Panel {
                y_label: "u = Δv_a (V)".into(),
                series: vec![
                    line(&traces[0], "u1", "linear plant", 0, 1.0)?,
                    line(&traces[1], "u1", "truth model", 1, 1.0)?,
                ],
            },
        ],
    };
    let path = ctx.figure("paper_a_truth_model.svg", &fig)?;
    ctx.report.para(&format!(
        "The paper's weakest assumption is the first-order lag standing in for the gear. Here \
         the controller designed on the printed matrices drives a truth model: the nonlinear \
         motor (bilinear terms kept) at the reconstructed loaded operating point, a two-inertia \
         gear with a backlash gap of ±{} mrad and a compliant shaft, Coulomb and viscous load \
         friction, integrated by RK4 at h = {} s (SI units, 1 p.u. = {} rad/s). The speed \
         reference steps by +0.2 p.u. at t = 0 (f̄ = {} rad/s in the design), the load torque by \
         +10 % of τ_L0 = {} N·m at 2 s and back at 3 s.",
        num(
            1e3 * crate::paper_a::printed::paper_a_gear_params()
                .map_err(e)?
                .values()
                .backlash_half_width,
            3
        ),
        config.step,
        SPEED_PER_UNIT,
        num(change, 3),
        num(tau0, 4)
    ));
    ctx.report.figure(
        &path,
        "The paper-A controller on the printed linear plant and on the truth model.",
    );
    ctx.report.table(
        &[
            "plant",
            "2 % settling time of the +0.2 p.u. step (s, before the torque step)",
            "max |S| after reaching",
            "band 2 k_max T_c",
            "load speed change at the end (rad/s)",
            "u peak-to-peak after reaching (V)",
        ],
        &rows,
    );
    let show = |x: Option<f64>, d: usize| x.map_or("—".to_string(), |v| num(v, d));
    ctx.report.para(&format!(
        "The truth model responds like the linear design plant: 2 % settling in {} s against {} \
         s, the same sliding band, and the load-torque step is rejected by the integral state. \
         Here the first-order approximation is good enough: with a gap of ±2 mrad and a stiff \
         shaft the gear is nearly rigid at these speeds, the switching term keeps S in the same \
         band whatever the plant, and the two responses differ only during the first second. A \
         larger gap or a softer shaft would have to be checked the same way. The price is \
         chattering: with f̄ = {} rad/s the gain bound (A.10) forces k ≥ |c1| f̄, and u switches \
         by {} V peak-to-peak on the truth model; a boundary layer removes it (A.6).",
        show(settle.get(1).copied().flatten(), 3),
        show(settle.first().copied().flatten(), 3),
        num(change, 3),
        show(p2p.get(1).copied().flatten(), 3)
    ));
    Ok(())
}

/// Chattering and tracking error against the boundary-layer width and the controller period.
pub fn sweeps(ctx: &mut Context) -> Result<(), String> {
    ctx.report.heading(
        3,
        "A.6 Chattering against boundary-layer width and sample period",
    );
    let horizon = if ctx.quick { 0.5 } else { 1.0 };
    let widths: &[f64] = if ctx.quick {
        &[0.0, 1e-3, 1e-2]
    } else {
        &[0.0, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1]
    };
    let periods: &[f64] = if ctx.quick {
        &[1e-4, 1e-3]
    } else {
        &[1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3]
    };
    let base = PaperAOptions::figure_3a().map_err(e)?;
    let mut width_rows = Vec::new();
    let mut band_pts = Vec::new();
    let mut hf_pts = Vec::new();
    let mut err_pts = Vec::new();
    for &w in widths {
        let config = PaperAOptions {
            switching: if w == 0.0 {
                SwitchingFunction::Sign
            } else {
                SwitchingFunction::BoundaryLayer { width: w }
            },
            ..base.clone()
        };
        let (band, hf, rms) = chatter(&config, horizon)?;
        let key = if w == 0.0 {
            "sign".to_string()
        } else {
            format!("{w:e}")
        };
        ctx.summary.number(
            format!("paper_a.sweep.width.{key}.control_hf_rms"),
            hf,
            Check::Record,
        );
        ctx.summary.number(
            format!("paper_a.sweep.width.{key}.rms_speed_error"),
            rms,
            Check::Close {
                rel: 0.05,
                abs: 1e-4,
            },
        );
        width_rows.push(vec![
            if w == 0.0 { "sign".into() } else { num(w, 2) },
            num(band, 3),
            num(hf, 3),
            num(rms, 4),
        ]);
        if w > 0.0 {
            band_pts.push((w.log10(), band));
            hf_pts.push((w.log10(), hf));
            err_pts.push((w.log10(), rms));
        }
    }
    let mut period_rows = Vec::new();
    let mut pband = Vec::new();
    let mut phf = Vec::new();
    let mut perr = Vec::new();
    for &p in periods {
        let config = PaperAOptions {
            controller_period: p,
            ..base.clone()
        };
        let (band, hf, rms) = chatter(&config, horizon)?;
        ctx.summary.number(
            format!("paper_a.sweep.period.{p:e}.control_hf_rms"),
            hf,
            Check::Record,
        );
        ctx.summary.number(
            format!("paper_a.sweep.period.{p:e}.sliding_band"),
            band,
            Check::Record,
        );
        period_rows.push(vec![num(p, 2), num(band, 3), num(hf, 3), num(rms, 4)]);
        pband.push((p.log10(), band));
        phf.push((p.log10(), hf));
        perr.push((p.log10(), rms));
    }
    let fig =
        |title: &str, x: &str, b: Vec<(f64, f64)>, h: Vec<(f64, f64)>, r: Vec<(f64, f64)>| Figure {
            title: title.into(),
            x_label: x.into(),
            panels: vec![
                Panel {
                    y_label: "max |S| after 0.1 s".into(),
                    series: vec![Series::markers("", b.clone(), 2), Series::line("", b, 2)],
                },
                Panel {
                    y_label: "chattering: HF RMS of u".into(),
                    series: vec![Series::markers("", h.clone(), 4), Series::line("", h, 4)],
                },
                Panel {
                    y_label: "RMS speed error".into(),
                    series: vec![Series::markers("", r.clone(), 0), Series::line("", r, 0)],
                },
            ],
        };
    let p1 = ctx.figure(
        "paper_a_sweep_width.svg",
        &fig(
            "Fig. 3a loop: boundary layer width φ (T_c = 1e-4 s)",
            "log10 φ",
            band_pts,
            hf_pts,
            err_pts,
        ),
    )?;
    let p2 = ctx.figure(
        "paper_a_sweep_period.svg",
        &fig(
            "Fig. 3a loop: controller period T_c (sign law)",
            "log10 T_c (s)",
            pband,
            phf,
            perr,
        ),
    )?;
    ctx.report.para(
        "Fig. 3a's loop (computed C) over 1 s, varying one setting at a time. Chattering is \
         measured as the RMS of the control's high-frequency part (u minus its 10 ms moving \
         mean) after t = 0.1 s; the band is max |S| after t = 0.1 s.",
    );
    ctx.report.table(
        &[
            "boundary layer φ",
            "max |S|",
            "HF RMS of u",
            "RMS speed error",
        ],
        &width_rows,
    );
    ctx.report.figure(
        &p1,
        "Band, chattering and tracking error against the boundary-layer width.",
    );
    ctx.report.table(
        &[
            "controller period T_c (s)",
            "max |S|",
            "HF RMS of u",
            "RMS speed error",
        ],
        &period_rows,
    );
    ctx.report.figure(
        &p2,
        "Band, chattering and tracking error against the controller period.",
    );
    // The gain: raise the reaching margin η, which raises k = (max ρ + η)/(1 − β).
    let etas: &[f64] = if ctx.quick {
        &[1.0, 30.0]
    } else {
        &[1.0, 3.0, 10.0, 30.0, 100.0]
    };
    let mut gain_rows = Vec::new();
    // Smallest and largest max|S| / (k T_c) over the sweep.
    let mut first_ratio = None;
    let mut last_ratio = None;
    for &eta in etas {
        let config = PaperAOptions {
            eta,
            ..base.clone()
        };
        let mut sim = paper_a_loop(&config).map_err(e)?;
        let trace = sim.run(&RunOptions::new(horizon)).map_err(e)?;
        let k = trace.column("k").map_err(e)?;
        let k_max = k.iter().copied().fold(0.0, f64::max);
        let (band, hf, rms) = chatter(&config, horizon)?;
        ctx.summary.number(
            format!("paper_a.sweep.eta.{eta:e}.k_max"),
            k_max,
            Check::Close {
                rel: 0.05,
                abs: 1e-3,
            },
        );
        ctx.summary.number(
            format!("paper_a.sweep.eta.{eta:e}.control_hf_rms"),
            hf,
            Check::Record,
        );
        let ratio = band / (k_max * base.controller_period);
        first_ratio = Some(first_ratio.map_or(ratio, |r: f64| r.min(ratio)));
        last_ratio = Some(last_ratio.map_or(ratio, |r: f64| r.max(ratio)));
        gain_rows.push(vec![
            num(eta, 3),
            num(k_max, 4),
            num(band, 3),
            num(ratio, 3),
            num(hf, 3),
            num(rms, 4),
        ]);
    }
    ctx.report.table(
        &[
            "reaching margin η",
            "largest gain k",
            "max |S|",
            "max |S| / (k T_c)",
            "HF RMS of u",
            "RMS speed error",
        ],
        &gain_rows,
    );
    ctx.report.para(&format!(
        "With the pure sign law the band grows in proportion to T_c and to the gain: max |S| \
         stays at {}–{} k T_c over the gain sweep above (the distance S travels in one held \
         sample), and the chattering amplitude grows with k. A boundary layer wider than that \
         band (φ ≳ k T_c) makes the loop linear near the surface: the chattering vanishes, at \
         the price of |S| settling at a small nonzero value set by φ. The tracking error hardly \
         moves with any of the three: it is set by the unmatched part of the model (A.1).",
        first_ratio.map_or("—".into(), |r| num(r, 3)),
        last_ratio.map_or("—".into(), |r| num(r, 3)),
    ));
    Ok(())
}

fn chatter(config: &PaperAOptions, horizon: f64) -> Result<(f64, f64, f64), String> {
    let mut sim = paper_a_loop(config).map_err(e)?;
    let trace = sim.run(&RunOptions::new(horizon)).map_err(e)?;
    let t = trace.column("t").map_err(e)?;
    let start = t.iter().position(|&x| x >= 0.1).unwrap_or(0);
    let s = trace.column("S1").map_err(e)?;
    let u = trace.column("u1").map_err(e)?;
    let m = sliding_metrics(
        &t[start..],
        &s[start..],
        &u[start..],
        &SlidingMetricsOptions::new(f64::MAX, 0.01),
    )
    .map_err(e)?;
    let r = metrics(trace, config.controller_period)?;
    Ok((
        m.sliding_band.unwrap_or(f64::NAN),
        m.control_high_frequency_rms.unwrap_or(f64::NAN),
        r.rms_speed_error,
    ))
}
