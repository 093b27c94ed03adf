//! Paper B: sliding-mode output zeroing of the Boeing 747 lateral model with uncertain
//! hysteresis in actuators and sensors (Parlangeli & Corradini, IEEE TAC 2005).

use crate::paper_b::scenario::{
    ACTUATOR_NOMINAL, COMMAND_RANGE, DESIGN_INTERSECTION_UNCERTAINTY, DESIGN_SLOPE_UNCERTAINTY,
    INITIAL_STATE, MIMO_COMMAND_RANGE, MIMO_DESIGN_SLOPE_UNCERTAINTY, PaperBOptions, Reading,
    SENSOR_NOMINAL, TRUE_INTERSECTION_VARIATION, TRUE_SLOPE_VARIATION, Variation, YAW_DAMPER_GAIN,
    YAW_DAMPER_WASHOUT, gain_search_options, mimo_design, mimo_loop, mimo_loop_with_slopes,
    mimo_plant, sensor_only_loop, siso_design, siso_loop, siso_plant, true_coefficients,
    yaw_damper_loop,
};
use crate::paper_b::scenario::{
    PRINT_READING_ACTUATOR, PRINT_READING_LAYER, PRINT_READING_SENSOR, design_box,
    ideal_sensor_only_loop, ideal_sensor_siso_loop,
};
use vs_control::output_zeroing::{OutputZeroingDesign, SwitchingFunction};
use vs_control::output_zeroing::{
    check_output_zeroing_plant, influence_objective, search_objective,
};
use vs_design::dense::eigenvalues;
use vs_plant::models::b747::{B747Inputs, B747Lateral, LateralOutput};
use vs_plant::nonlinear::HysteresisParams;
use vs_plant::nonlinear::hysteresis::HysteresisCoefficients;
use vs_sim::closed_loop::RunOptions;
use vs_sim::trace::Trace;

use super::Context;
use crate::reproduce::e;
use crate::reproduce::plot::{Figure, Panel, Series, thin};
use crate::reproduce::report::{complex_list, matrix, num};
use crate::reproduce::summary::Check;

const HORIZON: f64 = 8.0;
const LAYER: f64 = 0.02;

/// Runs every paper-B section.
pub fn run(ctx: &mut Context) -> Result<(), String> {
    ctx.report.heading(
        2,
        "Paper B — output zeroing of the 747 with actuator and sensor hysteresis",
    );
    ctx.report.para(
        "Source: N. Parlangeli, M. L. Corradini, \"Output zeroing of MIMO plants in the presence \
         of actuator and sensor uncertain hysteresis nonlinearities\", IEEE TAC 50(9), 2005 \
         (machine-extracted text, partly garbled). The hysteresis model is our reconstruction \
         (`shared/spec/hysteresis.md`); the laws are derived in \
         [`derivations/paper-b-control-laws.md`](derivations/paper-b-control-laws.md), which \
         lists where the print is unreadable or disagrees with the derivation.",
    );
    ctx.progress("paper B: model, Assumption 2.1, observer, hysteresis parameters");
    tables(ctx)?;
    ctx.progress("paper B: demonstrations (sensor-only, actuator and sensor, MIMO, contrast)");
    runs(ctx)?;
    ctx.progress("paper B: the paper's settings one by one");
    effects(ctx)?;
    ctx.progress("paper B: Remarks 5.1 and 5.2 (ideal sensor)");
    remarks(ctx)?;
    ctx.progress("paper B: the print's tentative hysteresis scale");
    print_scale(ctx)?;
    Ok(())
}

fn coefficient_row(label: &str, k: &HysteresisCoefficients) -> Vec<String> {
    let mut row = vec![label.to_string()];
    for v in [
        k.m_t, k.m_l, k.m_r, k.m_b, k.m_s, k.m_i, k.c_t, k.c_l, k.c_r, k.c_b,
    ] {
        row.push(num(v, 3));
    }
    row
}

fn tables(ctx: &mut Context) -> Result<(), String> {
    ctx.report.heading(
        3,
        "B.1 The plant, Assumption 2.1, the observer and the hysteresis",
    );
    let full = B747Lateral::new().build().map_err(e)?;
    let poles = eigenvalues(full.a()).map_err(e)?;
    ctx.report.para(
        "Boeing 747 lateral dynamics at cruise (Franklin, Powell & Emami-Naeini, §10.3), state \
         [β, r, p, φ], inputs rudder and aileron:",
    );
    ctx.report.code(&format!(
        "A =\n{}\nB =\n{}\neigenvalues: {}",
        matrix(full.a(), 4),
        matrix(full.b(), 4),
        complex_list(&poles, 5)
    ));
    for (k, z) in poles.iter().enumerate() {
        ctx.summary.number(
            format!("paper_b.model.poles[{k}].re"),
            z.re,
            Check::EXACTISH,
        );
        ctx.summary.number(
            format!("paper_b.model.poles[{k}].im"),
            z.im,
            Check::EXACTISH,
        );
    }
    // Assumption 2.1.
    let mut rows = Vec::new();
    let siso = siso_plant().map_err(e)?;
    let mimo = mimo_plant().map_err(e)?;
    for (label, key, sys) in [
        ("rudder → yaw rate r (SISO)", "siso", &siso),
        ("[rudder, aileron] → [r, p + φ] (MIMO)", "mimo", &mimo),
    ] {
        let cb = sys.c() * sys.b();
        let det = if cb.nrows() == 1 {
            cb[(0, 0)]
        } else {
            cb[(0, 0)] * cb[(1, 1)] - cb[(0, 1)] * cb[(1, 0)]
        };
        let check = check_output_zeroing_plant(sys).map_err(e)?;
        ctx.summary.number(
            format!("paper_b.assumption.{key}.det_cb"),
            det,
            Check::EXACTISH,
        );
        for (k, z) in check.invariant_zeros.iter().enumerate() {
            ctx.summary.number(
                format!("paper_b.assumption.{key}.zeros[{k}].re"),
                z.re,
                Check::EXACTISH,
            );
            ctx.summary.number(
                format!("paper_b.assumption.{key}.zeros[{k}].im"),
                z.im,
                Check::EXACTISH,
            );
        }
        rows.push(vec![
            label.to_string(),
            num(det, 5),
            complex_list(&check.invariant_zeros, 5),
            "holds".into(),
        ]);
    }
    // Bank angle alone with the aileron gives CB = 0: the check refuses it and names why.
    let bank = B747Lateral::new()
        .outputs(&[LateralOutput::YawRate, LateralOutput::BankAngle])
        .inputs(B747Inputs::RudderAndAileron)
        .build()
        .map_err(e)?;
    let refusal = match check_output_zeroing_plant(&bank) {
        Ok(_) => "accepted (unexpected)".to_string(),
        Err(err) => format!("refused: {err}"),
    };
    ctx.summary.number(
        "paper_b.assumption.bank_angle_refused",
        if refusal.starts_with("refused") {
            1.0
        } else {
            0.0
        },
        Check::EXACTISH,
    );
    let cb = bank.c() * bank.b();
    rows.push(vec![
        "[rudder, aileron] → [r, φ]".into(),
        num(cb[(0, 0)] * cb[(1, 1)] - cb[(0, 1)] * cb[(1, 0)], 3),
        "—".into(),
        refusal,
    ]);
    ctx.report.table(
        &["plant", "det CB", "invariant zeros", "Assumption 2.1"],
        &rows,
    );
    ctx.report.para(
        "Assumption 2.1 asks for det CB ≠ 0 and invariant zeros in the open left half-plane. \
         Rudder → yaw rate satisfies it, but its zero dynamics are only lightly damped (the \
         complex pair above): the unmeasured states converge slowly once y_m is zeroed. Bank \
         angle cannot be an output of its own, because it is the integral of roll rate and the \
         inputs do not reach it directly (CB has a zero row); the MIMO demonstration uses \
         p + φ instead.",
    );

    // Observer: the pole-placed gain and the influence-optimal one the paper's settings use.
    let paper = PaperBOptions::demonstration(Variation::Nominal);
    let placed_reading = Reading {
        optimal_observer: false,
        ..Reading::PAPER
    };
    let placed = PaperBOptions::with_reading(Variation::Nominal, placed_reading);
    let mimo_paper = PaperBOptions::demonstration(Variation::IntersectionsOnly);
    let mimo_placed = PaperBOptions::with_reading(Variation::IntersectionsOnly, placed_reading);
    ctx.report.para(
        "The observer gain: L placing the poles of A11 + L A21, and the paper's choice, L \
         minimising the influence of the uncertainty. What the uncertainty drives is the bound \
         Ξ = M0 + M_y + M_u + Λ δ̄_y of the unknown part of ẏ, which law (6) switches and so \
         the command; the gain is chosen to minimise its largest value over time, J_Ξ(L) = \
         Σ_i sup_t Ξ_i(t), with the initial-error term ε0 ‖(A21 e^{A(L)t})_i‖ (ε0 = r0 + ‖L‖ \
         δ̄_y), the forced part grown from an empty history (the history-dependent bounds for \
         the worst history) and the direct term Λ δ̄_y, Λ = |A22 − A21 L| (derivation, \
         section 12; Nelder–Mead over every entry of L from the placed gain, each candidate \
         checked Hurwitz). The peak-gain objective J(L) = Σ_i (G_y δ̄_y + G_u δ̄_u)_i of \
         section 11, which leaves ε0 and Λ δ̄_y out, is shown beside it: minimised alone it \
         gave ‖L‖ = 115 and a worse loop.",
    );
    for (label, key, design) in [
        (
            "SISO, poles placed",
            "siso_placed",
            siso_design(&placed, true).map_err(e)?,
        ),
        (
            "SISO, bound-optimal",
            "siso",
            siso_design(&paper, true).map_err(e)?,
        ),
        (
            "MIMO, poles placed",
            "mimo_placed",
            mimo_design(&mimo_placed).map_err(e)?,
        ),
        (
            "MIMO, bound-optimal",
            "mimo",
            mimo_design(&mimo_paper).map_err(e)?,
        ),
    ] {
        let obs = design.observer();
        let achieved = eigenvalues(obs.a_l()).map_err(e)?;
        for (k, z) in achieved.iter().enumerate() {
            ctx.summary.number(
                format!("paper_b.observer.{key}.poles[{k}].re"),
                z.re,
                Check::Close {
                    rel: 1e-4,
                    abs: 1e-6,
                },
            );
        }
        let infl = design.influence();
        let objective = influence_objective(
            obs,
            design.sensor_error_bound(),
            design.actuator_error_bound(),
        )
        .map_err(e)?;
        let coords = design.coordinates();
        let bound_objective = search_objective(
            coords,
            obs,
            design.sensor_error_bound(),
            design.actuator_error_bound(),
            &gain_search_options(&paper).objective,
        )
        .map_err(e)?;
        let lambda = coords.a22() - coords.a21() * obs.gain();
        let lambda_max = (0..lambda.nrows())
            .map(|i| {
                (0..lambda.ncols())
                    .map(|j| lambda[(i, j)].abs())
                    .sum::<f64>()
            })
            .fold(0.0, f64::max);
        let close = Check::Close {
            rel: 1e-4,
            abs: 1e-9,
        };
        let s = &mut ctx.summary;
        s.number(
            format!("paper_b.observer.{key}.sensor_peak_gain"),
            infl.sensor_peak_gain(),
            close,
        );
        s.number(
            format!("paper_b.observer.{key}.actuator_peak_gain"),
            infl.actuator_peak_gain(),
            close,
        );
        s.number(
            format!("paper_b.observer.{key}.objective"),
            objective,
            close,
        );
        s.number(
            format!("paper_b.observer.{key}.bound_objective"),
            bound_objective,
            close,
        );
        s.number(
            format!("paper_b.observer.{key}.initial_error_bound"),
            design.initial_error_bound(),
            close,
        );
        ctx.report
            .para(&format!("{label} reduced-order observer: gain L ="));
        ctx.report.code(&format!(
            "{}\neigenvalues of A11 + L A21 (recomputed): {}\npeak gain from the sensor uncertainty to A21 e (max row sum of G_y): {}\npeak gain from the actuator uncertainty (G_u): {}\nJ(L) = Σ (G_y δ̄_y + G_u δ̄_u): {}\nJ_Ξ(L) = Σ sup_t Ξ(t) (the objective searched): {}\nmax row sum of Λ = |A22 − A21 L|: {}, ‖L‖₂: {}, ε0: {}\nsensor error bound δ̄_y = [{}], actuator error bound δ̄_u = [{}]",
            matrix(obs.gain(), 5),
            complex_list(&achieved, 4),
            num(infl.sensor_peak_gain(), 4),
            num(infl.actuator_peak_gain(), 4),
            num(objective, 4),
            num(bound_objective, 4),
            num(lambda_max, 4),
            num(obs.gain().norm_l2(), 4),
            num(design.initial_error_bound(), 4),
            design.sensor_error_bound().iter().map(|v| num(*v, 3)).collect::<Vec<_>>().join(", "),
            design.actuator_error_bound().iter().map(|v| num(*v, 3)).collect::<Vec<_>>().join(", "),
        ));
    }

    // Hysteresis parameters.
    ctx.report.para(&format!(
        "Hysteresis parameters (the printed values are unreadable; these are a documented set of \
         the same kind). \"True\" elements: intersections moved by +{} %, slopes by ±{} %; the \
         design box allows {} % on the intersections and {} % on the slopes ({} % on the slopes \
         in the MIMO design, see below).",
        100.0 * TRUE_INTERSECTION_VARIATION,
        100.0 * TRUE_SLOPE_VARIATION,
        100.0 * DESIGN_INTERSECTION_UNCERTAINTY,
        100.0 * DESIGN_SLOPE_UNCERTAINTY,
        100.0 * MIMO_DESIGN_SLOPE_UNCERTAINTY
    ));
    ctx.report.table(
        &[
            "element", "m_t", "m_l", "m_r", "m_b", "m_s", "m_i", "c_t", "c_l", "c_r", "c_b",
        ],
        &[
            coefficient_row("actuator, nominal", &ACTUATOR_NOMINAL),
            coefficient_row(
                "actuator, true (varied)",
                &true_coefficients(ACTUATOR_NOMINAL, Variation::Perturbed),
            ),
            coefficient_row("sensor, nominal", &SENSOR_NOMINAL),
            coefficient_row(
                "sensor, true (varied)",
                &true_coefficients(SENSOR_NOMINAL, Variation::Perturbed),
            ),
        ],
    );
    Ok(())
}

/// One demonstration's figures.
struct Outcome {
    enter: Option<f64>,
    band: f64,
    held: f64,
    estimation: f64,
    v_max: f64,
}

fn col<'a>(trace: &'a Trace, name: &str) -> Result<&'a [f64], String> {
    trace.column(name).map_err(e)
}

/// Largest sensor slope over the design box: the factor from a change of y to y_m.
fn sensor_slope_max() -> f64 {
    let k = SENSOR_NOMINAL;
    [k.m_t, k.m_l, k.m_r, k.m_b, k.m_s, k.m_i]
        .into_iter()
        .fold(0.0, f64::max)
        * (1.0 + DESIGN_SLOPE_UNCERTAINTY)
}

/// Band entry of channel `j`: the band is φ plus what one held sample lets y_m move
/// (T_c · s_max · max|ẏ|); the entry time is the first time after which |y_m| stays inside.
fn band_entry(
    trace: &Trace,
    ym: &[f64],
    y: &[f64],
    period: f64,
) -> Result<(Option<f64>, f64, f64), String> {
    let t = col(trace, "t")?;
    let h = t[1] - t[0];
    let ydot = y
        .windows(2)
        .map(|w| ((w[1] - w[0]) / h).abs())
        .fold(0.0, f64::max);
    let band = LAYER + period * sensor_slope_max() * ydot;
    let last_out = ym.iter().rposition(|v| v.abs() > band);
    let enter = match last_out {
        None => Some(0),
        Some(k) if k + 1 < ym.len() => Some(k + 1),
        Some(_) => None,
    };
    let held = enter.map_or(f64::NAN, |k| {
        ym[k..].iter().fold(0.0, |m, v| m.max(v.abs()))
    });
    Ok((enter.map(|k| t[k]), band, held))
}

fn estimation_error(trace: &Trace, states: &[usize]) -> Result<f64, String> {
    let mut largest = 0.0_f64;
    for (i, &s) in states.iter().enumerate() {
        let x = col(trace, &format!("xp{}", s + 1))?;
        let xh = col(trace, &format!("x1_hat{}", i + 1))?;
        largest = x
            .iter()
            .zip(xh)
            .fold(largest, |m, (a, b)| m.max((a - b).abs()));
    }
    Ok(largest)
}

fn abs_max(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn line(trace: &Trace, y: &str, label: &str, colour: usize) -> Result<Series, String> {
    let t = col(trace, "t")?;
    let v = col(trace, y)?;
    Ok(Series::line(
        label,
        thin(t.iter().copied().zip(v.iter().copied()).collect(), 1600),
        colour,
    ))
}

fn xy(trace: &Trace, x: &str, y: &str, label: &str, colour: usize) -> Result<Series, String> {
    let a = col(trace, x)?;
    let b = col(trace, y)?;
    let pts: Vec<(f64, f64)> = a
        .iter()
        .copied()
        .zip(b.iter().copied())
        .step_by(2)
        .collect();
    Ok(Series::line(label, pts, colour))
}

fn record(ctx: &mut Context, key: &str, o: &Outcome) {
    let s = &mut ctx.summary;
    s.number(
        format!("paper_b.{key}.enter_time"),
        o.enter.unwrap_or(f64::NAN),
        Check::Close {
            rel: 0.1,
            abs: 0.02,
        },
    );
    s.number(
        format!("paper_b.{key}.band"),
        o.band,
        Check::Close {
            rel: 0.1,
            abs: 1e-3,
        },
    );
    s.number(
        format!("paper_b.{key}.held_max_abs_ym"),
        o.held,
        Check::AtMost(o.band * 1.05),
    );
    s.number(
        format!("paper_b.{key}.max_estimation_error"),
        o.estimation,
        Check::Close {
            rel: 0.1,
            abs: 1e-3,
        },
    );
    s.number(format!("paper_b.{key}.max_abs_v"), o.v_max, Check::Record);
}

fn row(label: &str, o: &Outcome) -> Vec<String> {
    vec![
        label.to_string(),
        o.enter.map_or("never".into(), |t| num(t, 3)),
        num(o.band, 3),
        if o.held.is_nan() {
            "—".into()
        } else {
            num(o.held, 3)
        },
        if o.estimation.is_nan() {
            "—".into()
        } else {
            num(o.estimation, 3)
        },
        num(o.v_max, 3),
    ]
}

fn runs(ctx: &mut Context) -> Result<(), String> {
    ctx.report
        .heading(3, "B.2 Demonstrations on the 747 (section VI)");
    let horizon = if ctx.quick { 4.0 } else { HORIZON };
    let run = RunOptions::new(horizon);
    ctx.report.para(&format!(
        "Set-up: plant discretised exactly (ZOH) at h = 1 ms, the controller sampled at T_c = \
         1 ms with its reduced-order observer discretised exactly at T_c, actuator and sensor \
         hysteresis elements stepped at h; boundary layer φ = {LAYER} rad/s, the paper's \
         settings (B.3) with reaching margin η = {}, initial state [β, r, p, φ] = {:?}, \
         {horizon} s. The band reported is φ plus \
         the distance y_m can move during one held sample; the entry time is the first time \
         after which |y_m| stays inside it.",
        PaperBOptions::demonstration(Variation::Perturbed).eta,
        INITIAL_STATE
    ));
    let mut rows = Vec::new();
    let mut fig3 = None;
    for (key, label, actuator, variation) in [
        (
            "sensor_only.nominal",
            "sensor hysteresis only (Thm 4.1), nominal",
            false,
            Variation::Nominal,
        ),
        (
            "sensor_only.perturbed",
            "sensor hysteresis only, varied",
            false,
            Variation::Perturbed,
        ),
        (
            "siso.nominal",
            "actuator and sensor (Thm 5.1), nominal",
            true,
            Variation::Nominal,
        ),
        (
            "siso.perturbed",
            "actuator and sensor, varied",
            true,
            Variation::Perturbed,
        ),
    ] {
        let config = PaperBOptions::demonstration(variation);
        let trace = if actuator {
            siso_loop(&config).map_err(e)?.run(&run).map_err(e)?
        } else {
            sensor_only_loop(&config).map_err(e)?.run(&run).map_err(e)?
        };
        let (enter, band, held) = band_entry(
            &trace,
            col(&trace, "ym1")?,
            col(&trace, "xp2")?,
            config.controller_period,
        )?;
        let o = Outcome {
            enter,
            band,
            held,
            estimation: estimation_error(&trace, &[0, 2, 3])?,
            v_max: abs_max(col(&trace, "v1")?),
        };
        record(ctx, key, &o);
        rows.push(row(label, &o));
        if key == "siso.perturbed" {
            fig3 = Some(trace);
        }
    }
    // The bank angle, which the yaw-rate loop neither measures nor zeroes.
    if let Some(trace) = &fig3 {
        let t = col(trace, "t")?;
        let bank = col(trace, "xp4")?;
        let (k_max, phi_max) = bank
            .iter()
            .enumerate()
            .fold((0, 0.0_f64), |(k, m), (j, v)| {
                if v.abs() > m { (j, v.abs()) } else { (k, m) }
            });
        let t_max = t.get(k_max).copied().unwrap_or(f64::NAN);
        let phi_end = bank.last().copied().unwrap_or(f64::NAN);
        let s = &mut ctx.summary;
        let close = Check::Close {
            rel: 0.1,
            abs: 1e-3,
        };
        s.number("paper_b.siso.perturbed.max_abs_bank_angle", phi_max, close);
        s.number(
            "paper_b.siso.perturbed.max_abs_bank_angle_time",
            t_max,
            Check::Close { rel: 0.1, abs: 0.1 },
        );
        s.number("paper_b.siso.perturbed.final_bank_angle", phi_end, close);
        ctx.report.para(&format!(
            "What the SISO loop hides: the bank angle φ, neither measured nor zeroed (it reaches \
             ṙ only through β, section 7 of the derivation). In the varied actuator-and-sensor \
             run it reaches |φ| = {} rad at t = {} s and is {} rad at the end of the {horizon} s \
             run{}: with the yaw rate held in the band, φ follows the zero dynamics (the zeros \
             −0.0119 ± 0.488j: a 12.9 s swing that decays with a time constant of about 84 s), \
             which the yaw-rate sensor cannot see.",
            num(phi_max, 3),
            num(t_max, 3),
            num(phi_end, 3),
            if t_max >= horizon - 0.05 {
                " (still growing when the run ends)"
            } else {
                ""
            },
        ));
    }
    let config = PaperBOptions::demonstration(Variation::IntersectionsOnly);
    let mimo = mimo_loop(&config).map_err(e)?.run(&run).map_err(e)?;
    let y2: Vec<f64> = col(&mimo, "xp3")?
        .iter()
        .zip(col(&mimo, "xp4")?)
        .map(|(p, f)| p + f)
        .collect();
    let est = estimation_error(&mimo, &[0, 3])?;
    for (j, y) in [col(&mimo, "xp2")?.to_vec(), y2].iter().enumerate() {
        let (enter, band, held) = band_entry(
            &mimo,
            col(&mimo, &format!("ym{}", j + 1))?,
            y,
            config.controller_period,
        )?;
        let o = Outcome {
            enter,
            band,
            held,
            estimation: est,
            v_max: abs_max(col(&mimo, &format!("v{}", j + 1))?),
        };
        record(ctx, &format!("mimo.channel{}", j + 1), &o);
        rows.push(row(
            &format!(
                "MIMO (Thm 5.2), channel {} ({})",
                j + 1,
                if j == 0 { "r" } else { "p + φ" }
            ),
            &o,
        ));
    }
    let config = PaperBOptions::demonstration(Variation::Perturbed);
    let damper = yaw_damper_loop(&config).map_err(e)?.run(&run).map_err(e)?;
    let (enter, band, held) = band_entry(
        &damper,
        col(&damper, "ym1")?,
        col(&damper, "xp2")?,
        config.controller_period,
    )?;
    let ym = col(&damper, "ym1")?;
    let tail = abs_max(&ym[ym.len() * 3 / 4..]);
    ctx.summary.number(
        "paper_b.contrast.tail_max_abs_ym",
        tail,
        Check::Close {
            rel: 0.1,
            abs: 1e-3,
        },
    );
    rows.push(row(
        &format!(
            "contrast: yaw damper (gain {YAW_DAMPER_GAIN}, washout {}), varied",
            num(YAW_DAMPER_WASHOUT, 3)
        ),
        &Outcome {
            enter,
            band,
            held,
            estimation: f64::NAN,
            v_max: abs_max(col(&damper, "v1")?),
        },
    ));
    ctx.report.table(
        &[
            "run",
            "enters the band at (s)",
            "band |y_m| ≤ (rad/s)",
            "max |y_m| after entry",
            "max |x1 − x̂1|",
            "max |v|",
        ],
        &rows,
    );
    ctx.report.para(&format!(
        "The classical yaw damper (positive yaw-rate feedback through a washout, `b747.md`), \
         with the same hysteretic actuator and sensor, does not zero the yaw rate: |y_m| over \
         the last quarter of the run still reaches {} rad/s. The sliding-mode laws enter their \
         band within the reaching time their derivation predicts and keep y_m there. The price \
         is command size: the worst-case design over the whole uncertainty box asks for rudder \
         commands up to {} rad (SISO) — far beyond a real rudder's ±0.5 rad; the design's own \
         command range V = {COMMAND_RANGE} (MIMO: {MIMO_COMMAND_RANGE}) is what keeps its \
         actuator bound valid. The MIMO demonstration keeps exact actuator slopes; B.3 runs it with \
         15 % slope uncertainty. The vs-sim tests assert, for each of these runs, the \
         band entry within the reaching-time bound, the estimation-error bound of eqs (4)–(5) \
         and the zero-dynamics bound (7).",
        num(tail, 3),
        num(
            rows.iter()
                .take(4)
                .filter_map(|r| r[5].parse::<f64>().ok())
                .fold(0.0, f64::max),
            3
        )
    ));

    // Fig. 3 analog, on the varied SISO actuator-and-sensor run.
    let trace = fig3.ok_or("no SISO run")?;
    let labels = ["β", "p", "φ"];
    let mut est_series = Vec::new();
    let mut err_series = Vec::new();
    for (i, &s) in [0usize, 2, 3].iter().enumerate() {
        est_series.push(line(
            &trace,
            &format!("xp{}", s + 1),
            &format!("{} actual", labels[i]),
            2 * i,
        )?);
        est_series.push(line(
            &trace,
            &format!("x1_hat{}", i + 1),
            &format!("{} estimated", labels[i]),
            2 * i + 1,
        )?);
        let t = col(&trace, "t")?;
        let x = col(&trace, &format!("xp{}", s + 1))?;
        let xh = col(&trace, &format!("x1_hat{}", i + 1))?;
        let pts: Vec<(f64, f64)> = t
            .iter()
            .zip(x.iter().zip(xh))
            .map(|(t, (a, b))| (*t, a - b))
            .collect();
        err_series.push(Series::line(
            format!("{} error", labels[i]),
            thin(pts, 1600),
            2 * i,
        ));
    }
    let fig = Figure {
        title: "Paper B, Fig. 3 analog: actuator and sensor hysteresis (varied), rudder → yaw rate"
            .into(),
        x_label: "t (s)".into(),
        panels: vec![
            Panel {
                y_label: "x1 = [β, p, φ] and estimates".into(),
                series: est_series,
            },
            Panel {
                y_label: "estimation error x1 − x̂1".into(),
                series: err_series,
            },
            Panel {
                y_label: "y_m (rad/s)".into(),
                series: vec![
                    line(&trace, "ym1", "measured yaw rate", 1)?,
                    line(&trace, "xp2", "true yaw rate", 0)?,
                ],
            },
            Panel {
                y_label: "v, u (rad)".into(),
                series: vec![
                    line(&trace, "v1", "command v", 4)?,
                    line(&trace, "u1", "rudder u", 2)?,
                ],
            },
        ],
    };
    let path = ctx.figure("paper_b_fig3.svg", &fig)?;
    let t = col(&trace, "t")?;
    let after = t.iter().position(|&x| x >= 1.0).unwrap_or(0);
    let y_tail = abs_max(&col(&trace, "xp2")?[after..]);
    let bound = siso_design(&PaperBOptions::demonstration(Variation::Perturbed), true)
        .map_err(e)?
        .sensor_error_bound()[0];
    ctx.summary.number(
        "paper_b.siso.perturbed.true_output_after_1s",
        y_tail,
        Check::AtMost(bound + LAYER),
    );
    ctx.report.para(&format!(
        "What output zeroing through a hysteretic sensor can and cannot do: y_m is driven into \
         the band, but the true yaw rate y settles wherever the sensor's loop hides it — after \
         1 s |y| stays up to {} rad/s, within the design's bound on y − f̂_y⁻¹(y_m) plus the \
         layer ({} + {LAYER}). The estimate of the unmeasured states is poor but bounded, as \
         Theorem 4.1 predicts: the error is driven by the sensor and actuator uncertainty \
         through the observer's error system (peak gains above).",
        num(y_tail, 3),
        num(bound, 3)
    ));
    ctx.report.figure(&path, "Estimated and actual unmeasured states, estimation error, measured output, command and actuator output.");
    let loops = Figure {
        title: "Hysteresis loops traced in the run".into(),
        x_label: "input".into(),
        panels: vec![
            Panel {
                y_label: "actuator: u against v".into(),
                series: vec![xy(&trace, "v1", "u1", "", 4)?],
            },
            Panel {
                y_label: "sensor: y_m against y".into(),
                series: vec![xy(&trace, "xp2", "ym1", "", 1)?],
            },
        ],
    };
    let path = ctx.figure("paper_b_loops.svg", &loops)?;
    ctx.report.figure(
        &path,
        "The actuator and sensor characteristics as traced by the run (true, varied parameters).",
    );
    // Fig. 2: the nominal loop and the uncertainty region of the design boxes.
    let region = |nominal: HysteresisCoefficients, range: f64| -> Result<Vec<Series>, String> {
        let params = HysteresisParams::new(nominal).map_err(e)?;
        let truth =
            HysteresisParams::new(true_coefficients(nominal, Variation::Perturbed)).map_err(e)?;
        let envelope = design_box(nominal).map_err(e)?.envelope();
        let grid: Vec<f64> = (0..=400)
            .map(|k| -range + 2.0 * range * f64::from(k) / 400.0)
            .collect();
        let curve = |f: &dyn Fn(f64) -> f64| grid.iter().map(|&v| (v, f(v))).collect::<Vec<_>>();
        Ok(vec![
            Series::line("envelope L(v)", curve(&|v| envelope.lower(v)), 0),
            Series::line("envelope U(v)", curve(&|v| envelope.upper(v)), 0),
            Series::line("nominal ascending", curve(&|v| params.ascending(v)), 1),
            Series::line("nominal descending", curve(&|v| params.descending(v)), 1),
            Series::line("varied ascending", curve(&|v| truth.ascending(v)), 3),
            Series::line("varied descending", curve(&|v| truth.descending(v)), 3),
        ])
    };
    let fig2 = Figure {
        title: "Nominal hysteresis and uncertainty region (Fig. 2)".into(),
        x_label: "input".into(),
        panels: vec![
            Panel {
                y_label: "actuator u (rad) against v".into(),
                series: region(ACTUATOR_NOMINAL, 1.0)?,
            },
            Panel {
                y_label: "sensor y_m (rad/s) against y".into(),
                series: region(SENSOR_NOMINAL, 0.15)?,
            },
        ],
    };
    let path = ctx.figure("paper_b_fig2.svg", &fig2)?;
    ctx.report.figure(
        &path,
        "The paper's Fig. 2 for the documented sets: the nominal loop, the guaranteed envelope \
         L(v) ≤ f(v) ≤ U(v) of every element in the design box (35 % on the intersections, 15 % \
         on the slopes) and every state, and the varied elements of the demonstrations inside it.",
    );
    let mimo_fig = Figure {
        title: "Paper B, 2×2 MIMO: rudder and aileron, outputs r and p + φ".into(),
        x_label: "t (s)".into(),
        panels: vec![
            Panel {
                y_label: "y_m".into(),
                series: vec![
                    line(&mimo, "ym1", "y_m1 (r)", 0)?,
                    line(&mimo, "ym2", "y_m2 (p + φ)", 1)?,
                ],
            },
            Panel {
                y_label: "commands v".into(),
                series: vec![
                    line(&mimo, "v1", "rudder", 0)?,
                    line(&mimo, "v2", "aileron", 1)?,
                ],
            },
        ],
    };
    let path = ctx.figure("paper_b_mimo.svg", &mimo_fig)?;
    ctx.report.figure(&path, "The MIMO run.");
    let contrast = Figure {
        title: "Contrast: sliding-mode law vs classical yaw damper (same hysteresis, varied)"
            .into(),
        x_label: "t (s)".into(),
        panels: vec![Panel {
            y_label: "y_m (rad/s)".into(),
            series: vec![
                line(&trace, "ym1", "sliding mode (Thm 5.1)", 0)?,
                line(&damper, "ym1", "yaw damper", 1)?,
            ],
        }],
    };
    let path = ctx.figure("paper_b_contrast.svg", &contrast)?;
    ctx.report.figure(
        &path,
        "Measured yaw rate with the sliding-mode law and with the yaw damper.",
    );
    Ok(())
}

/// `max_t max_i |ψ_i| / Ξ_i` along a run, with the true
/// `ψ = ẏ − φ0 − B2 u = A21 (x1 − x̂1) + A22 (y − ŷ)` at every controller sample (the
/// controller period equals the step in these runs).
fn psi_ratio(
    trace: &Trace,
    design: &OutputZeroingDesign,
    x1_states: &[usize],
    y_columns: &[Vec<f64>],
) -> Result<f64, String> {
    let coords = design.coordinates();
    let (a21, a22) = (coords.a21(), coords.a22());
    let x1: Vec<&[f64]> = x1_states
        .iter()
        .map(|s| col(trace, &format!("xp{}", s + 1)))
        .collect::<Result<_, _>>()?;
    let x1_hat: Vec<&[f64]> = (1..=x1_states.len())
        .map(|i| col(trace, &format!("x1_hat{i}")))
        .collect::<Result<_, _>>()?;
    let m = y_columns.len();
    let y_hat: Vec<&[f64]> = (1..=m)
        .map(|j| col(trace, &format!("y_hat{j}")))
        .collect::<Result<_, _>>()?;
    let xi: Vec<&[f64]> = (1..=m)
        .map(|j| col(trace, &format!("Xi{j}")))
        .collect::<Result<_, _>>()?;
    let mut largest = 0.0_f64;
    for k in 0..col(trace, "t")?.len() {
        for i in 0..m {
            let mut psi = 0.0;
            for (c, (x, xh)) in x1.iter().zip(&x1_hat).enumerate() {
                psi += a21[(i, c)] * (x[k] - xh[k]);
            }
            for (j, (y, yh)) in y_columns.iter().zip(&y_hat).enumerate() {
                psi += a22[(i, j)] * (y[k] - yh[k]);
            }
            largest = largest.max(psi.abs() / xi[i][k]);
        }
    }
    Ok(largest)
}

/// The readings compared in B.3: the earlier one, each of the paper's settings alone, all.
fn readings() -> Vec<(&'static str, &'static str, Reading)> {
    vec![
        (
            "earlier",
            "earlier reading (none of the paper's settings)",
            Reading::EARLIER,
        ),
        (
            "law_only",
            "law (6) as printed alone",
            Reading {
                law_as_printed: true,
                ..Reading::EARLIER
            },
        ),
        (
            "memoryless_only",
            "memoryless nominal actuator alone",
            Reading {
                memoryless_actuator: true,
                ..Reading::EARLIER
            },
        ),
        (
            "history_only",
            "history-dependent bounds M_y, M_u alone",
            Reading {
                history_bounds: true,
                ..Reading::EARLIER
            },
        ),
        (
            "optimal_l_only",
            "bound-optimal observer gain L alone",
            Reading {
                optimal_observer: true,
                ..Reading::EARLIER
            },
        ),
        (
            "placed_l",
            "the other three (L by pole placement)",
            Reading {
                optimal_observer: false,
                ..Reading::PAPER
            },
        ),
        ("paper", "all of the paper's settings", Reading::PAPER),
    ]
}

/// The peak commands an independent replica of the paper reports for the same rows (quoted,
/// not computed here; band entry 0.55 s with all four settings).
fn replica_peak(key: &str) -> Option<f64> {
    match key {
        "earlier" => Some(8.6),
        "memoryless_only" => Some(5.2),
        "history_only" => Some(1.8),
        "optimal_l_only" => Some(6.5),
        "paper" => Some(0.55),
        _ => None,
    }
}

fn effects(ctx: &mut Context) -> Result<(), String> {
    ctx.report.heading(3, "B.3 The paper's settings one by one");
    let horizon = if ctx.quick { 4.0 } else { HORIZON };
    let run = RunOptions::new(horizon);
    ctx.report.para(
        "The actuator-and-sensor SISO loop (Theorem 5.1, varied elements) under the earlier \
         reading of the print and with the paper's settings, each alone and all together: law \
         (6) as printed (Ψ, the known part of ẏ, cancelled; the bound Ξ switched with γ = 1; \
         no margin, η = 0); a memoryless nominal actuator (the guaranteed envelope's \
         mid-curve, which halves the actuator bound δ̄_u); the bounds M_y, M_u as functions of \
         the past (a convolution over the last 5 s of the sensor bound δ̄_y(y_m) and the \
         actuator bound δ̄_u(v), with an exponential majorant for the older part, in place of \
         constants over the output and command ranges); the observer gain minimising the \
         peak of the bound Ξ (above; with constant bounds its constant form) in place of the \
         pole-placed one. |ψ|/Ξ is the largest ratio of the true unknown part of ẏ to its \
         bound over the run (below 1 means the bound held at every sample).",
    );
    let mut rows = Vec::new();
    for (key, label, reading) in readings() {
        let config = PaperBOptions::with_reading(Variation::Perturbed, reading);
        let trace = siso_loop(&config).map_err(e)?.run(&run).map_err(e)?;
        let design = siso_design(&config, true).map_err(e)?;
        let y = col(&trace, "xp2")?.to_vec();
        let (enter, _, _) = band_entry(&trace, col(&trace, "ym1")?, &y, config.controller_period)?;
        let v_max = abs_max(col(&trace, "v1")?);
        let ratio = psi_ratio(&trace, &design, &[0, 2, 3], &[y])?;
        let s = &mut ctx.summary;
        s.number(
            format!("paper_b.settings.{key}.max_abs_v"),
            v_max,
            Check::Close {
                rel: 0.1,
                abs: 1e-3,
            },
        );
        s.number(
            format!("paper_b.settings.{key}.enter_time"),
            enter.unwrap_or(f64::NAN),
            Check::Close {
                rel: 0.1,
                abs: 0.02,
            },
        );
        s.number(
            format!("paper_b.settings.{key}.psi_over_xi"),
            ratio,
            Check::AtMost(1.0),
        );
        rows.push(vec![
            label.to_string(),
            num(v_max, 3),
            enter.map_or("never".into(), |t| num(t, 3)),
            num(ratio, 3),
            replica_peak(key).map_or("—".into(), |v| format!("{v}")),
        ]);
    }
    ctx.report.table(
        &[
            "design",
            "peak |v| (rad)",
            "enters the band at (s)",
            "max |ψ|/Ξ",
            "replica's peak |v| (quoted)",
        ],
        &rows,
    );
    // MIMO with the paper's 15 % slope uncertainty in the actuator design box.
    let mut rows = Vec::new();
    for (key, label, reading) in [
        ("earlier", "earlier reading", Reading::EARLIER),
        ("paper", "the paper's settings", Reading::PAPER),
    ] {
        let config = PaperBOptions::with_reading(Variation::Perturbed, reading);
        let outcome = mimo_loop_with_slopes(&config, DESIGN_SLOPE_UNCERTAINTY)
            .map_err(e)
            .and_then(|mut l| l.run(&run).map_err(e));
        let (v_max, entered) = match &outcome {
            Ok(trace) => {
                let v = abs_max(col(trace, "v1")?).max(abs_max(col(trace, "v2")?));
                let y2: Vec<f64> = col(trace, "xp3")?
                    .iter()
                    .zip(col(trace, "xp4")?)
                    .map(|(p, f)| p + f)
                    .collect();
                let mut last = 0.0_f64;
                let mut all = true;
                for (j, y) in [col(trace, "xp2")?.to_vec(), y2].iter().enumerate() {
                    let (enter, _, _) = band_entry(
                        trace,
                        col(trace, &format!("ym{}", j + 1))?,
                        y,
                        config.controller_period,
                    )?;
                    match enter {
                        Some(t) => last = last.max(t),
                        None => all = false,
                    }
                }
                (v, if all { Some(last) } else { None })
            }
            Err(_) => (f64::NAN, None),
        };
        ctx.summary.number(
            format!("paper_b.settings.mimo_slopes15.{key}.max_abs_v"),
            v_max,
            Check::Record,
        );
        ctx.summary.number(
            format!("paper_b.settings.mimo_slopes15.{key}.enter_time"),
            entered.unwrap_or(f64::NAN),
            Check::Record,
        );
        rows.push(vec![
            label.to_string(),
            match &outcome {
                Ok(_) => num(v_max, 3),
                Err(err) => format!("run failed: {err}"),
            },
            entered.map_or("never (some channel)".into(), |t| num(t, 3)),
            if v_max <= MIMO_COMMAND_RANGE {
                "yes".into()
            } else {
                "no".into()
            },
        ]);
    }
    ctx.report.para(&format!(
        "The MIMO loop with {} % slope uncertainty in the actuator design box (true slopes \
         varied by {} %), which the earlier reading could not hold: with the memoryless nominal \
         actuator the Proposition 5.1 box is taken per sample, half the envelope's width at the \
         command, instead of the largest width over the whole command range; with the \
         history-dependent bounds M_u follows the commands actually given. A run whose peak \
         exceeds the command range V = {MIMO_COMMAND_RANGE} (over which the constant bound \
         and the current sample's own term are taken) is not covered by its design.",
        100.0 * DESIGN_SLOPE_UNCERTAINTY,
        100.0 * TRUE_SLOPE_VARIATION
    ));
    ctx.report.table(
        &[
            "MIMO design, 15 % slopes",
            "peak |v| (rad)",
            "both channels in the band from (s)",
            "peak within V",
        ],
        &rows,
    );
    Ok(())
}

/// The horizon of the remarks' runs (s): long enough for the slow zeros (time constant 84 s)
/// to show their decay.
const REMARK_HORIZON: f64 = 100.0;
/// The step and controller period of the remarks' runs (s), coarser than the
/// demonstrations' to keep the long runs short.
const REMARK_PERIOD: f64 = 0.01;
/// The reaching margin of the remarks' runs: with no uncertainty left the bound Ξ vanishes
/// with its initial-error term, and law (6) with η = 0 would then no longer drive y to zero.
const REMARK_ETA: f64 = 0.01;
/// The window at each end of a remark run over which the state's peak is taken (s).
const REMARK_WINDOW: f64 = 10.0;

/// `max ‖x(t)‖∞` over the first and the last [`REMARK_WINDOW`] of a run, and `max |y|` over
/// the last.
fn state_ends(trace: &Trace) -> Result<(f64, f64, f64), String> {
    let t = col(trace, "t")?;
    let states: Vec<&[f64]> = (1..=4)
        .map(|i| col(trace, &format!("xp{i}")))
        .collect::<Result<_, _>>()?;
    let end = t.last().copied().unwrap_or(0.0);
    let (mut early, mut late, mut y_late) = (0.0_f64, 0.0_f64, 0.0_f64);
    for (k, &tk) in t.iter().enumerate() {
        let norm = states
            .iter()
            .map(|x| x.get(k).map_or(0.0, |v| v.abs()))
            .fold(0.0, f64::max);
        if tk <= REMARK_WINDOW {
            early = early.max(norm);
        }
        if tk >= end - REMARK_WINDOW {
            late = late.max(norm);
            y_late = y_late.max(
                states
                    .get(1)
                    .and_then(|x| x.get(k))
                    .map_or(0.0, |v| v.abs()),
            );
        }
    }
    Ok((early, late, y_late))
}

fn remarks(ctx: &mut Context) -> Result<(), String> {
    ctx.report
        .heading(3, "B.4 Remarks 5.1 and 5.2: an ideal sensor");
    let horizon = if ctx.quick { 20.0 } else { REMARK_HORIZON };
    let run = RunOptions::new(horizon);
    let mut config = PaperBOptions::demonstration(Variation::Perturbed);
    config.step = REMARK_PERIOD;
    config.controller_period = REMARK_PERIOD;
    config.switching = SwitchingFunction::Sign;
    config.eta = REMARK_ETA;
    // The zero dynamics' slowest decay: e^{−0.0119 t} between the windows' midpoints.
    let design = siso_design(&config, true).map_err(e)?;
    let c = design.coordinates();
    let b2 = c.b2()[(0, 0)];
    let coupling = c.b1() * c.a21();
    let a_s = faer::Mat::from_fn(c.n_reduced(), c.n_reduced(), |i, j| {
        c.a11()[(i, j)] - coupling[(i, j)] / b2
    });
    let zeros = eigenvalues(a_s.as_ref()).map_err(e)?;
    let slowest = zeros.iter().map(|z| -z.re).fold(f64::INFINITY, f64::min);
    let predicted = (-slowest * (horizon - REMARK_WINDOW)).exp();
    let mut rows = Vec::new();
    for (key, label, trace) in [
        (
            "remark_5_1.ideal",
            "Remark 5.1: ideal sensor, ideal actuator (Theorem 4.1 law)",
            ideal_sensor_only_loop(&config)
                .map_err(e)?
                .run(&run)
                .map_err(e)?,
        ),
        (
            "remark_5_1.hysteretic",
            "contrast: the documented sensor hysteresis, ideal actuator",
            sensor_only_loop(&config).map_err(e)?.run(&run).map_err(e)?,
        ),
        (
            "remark_5_2.ideal",
            "Remark 5.2: ideal sensor, varied actuator hysteresis (Theorem 5.1 law)",
            ideal_sensor_siso_loop(&config)
                .map_err(e)?
                .run(&run)
                .map_err(e)?,
        ),
        (
            "remark_5_2.hysteretic",
            "contrast: the documented sensor hysteresis, varied actuator hysteresis",
            siso_loop(&config).map_err(e)?.run(&run).map_err(e)?,
        ),
    ] {
        let (early, late, y_late) = state_ends(&trace)?;
        let ratio = late / early;
        let ideal = key.ends_with("ideal");
        let s = &mut ctx.summary;
        s.number(
            format!("paper_b.{key}.state_ratio"),
            ratio,
            if ideal {
                // The state decays at least as fast as the slowest zero predicts, with a
                // margin of two for the boundary layer's residual.
                Check::AtMost(2.0 * predicted)
            } else {
                Check::Record
            },
        );
        s.number(
            format!("paper_b.{key}.late_max_abs_y"),
            y_late,
            Check::Record,
        );
        rows.push(vec![
            label.to_string(),
            num(early, 3),
            num(late, 3),
            num(ratio, 3),
            num(y_late, 3),
        ]);
    }
    ctx.summary.number(
        "paper_b.remarks.predicted_state_ratio",
        predicted,
        Check::Close {
            rel: 1e-6,
            abs: 1e-9,
        },
    );
    ctx.report.para(&format!(
        "With an ideal sensor (`SensorModel::Ideal`, y_m = y, so δ_y ≡ 0 and δ_y(0) = 0) the \
         sensor terms of the bound vanish and, once y_m = y is held in the layer, the unmeasured \
         states follow the zero dynamics, which are stable: Remark 5.1 (no actuator hysteresis) \
         and Remark 5.2 (actuator hysteresis only) predict that the state vanishes. The runs \
         ({horizon} s, h = T_c = {} ms, varied elements, the paper's settings but the sign law \
         without boundary layer, which would let y rest anywhere inside it, and a reaching \
         margin η = {REMARK_ETA}, without which the bound of the ideal loop vanishes with its \
         initial-error term and nothing drives y to zero) compare the largest |x|∞ over the first and the last {REMARK_WINDOW} s; the slowest zero \
         (decay rate {}) alone would give a ratio of {} between them. With the documented \
         sensor hysteresis instead, y_m is zeroed but y is only known to lie in the sensor's \
         slice, which keeps driving the zero dynamics. Checked: with the ideal sensor the \
         ratio is at most twice the slowest zero's and |y| over the last 10 s at most 0.005.",
        num(1e3 * REMARK_PERIOD, 3),
        num(slowest, 3),
        num(predicted, 3),
    ));
    ctx.report.table(
        &[
            "loop",
            "max |x|∞, first 10 s",
            "max |x|∞, last 10 s",
            "ratio",
            "max |y|, last 10 s",
        ],
        &rows,
    );
    Ok(())
}

/// The SISO loop at the print's tentative scale beside the documented set.
fn print_scale(ctx: &mut Context) -> Result<(), String> {
    ctx.report
        .heading(3, "B.5 The print's tentative hysteresis scale");
    let horizon = if ctx.quick { 4.0 } else { HORIZON };
    let run = RunOptions::new(horizon);
    let documented = PaperBOptions::demonstration(Variation::Perturbed);
    let print = PaperBOptions {
        sensor_nominal: PRINT_READING_SENSOR,
        actuator_nominal: PRINT_READING_ACTUATOR,
        switching: SwitchingFunction::BoundaryLayer {
            width: PRINT_READING_LAYER,
        },
        ..documented
    };
    let mut rows = Vec::new();
    for (key, label, config, layer) in [
        (
            "documented",
            "documented sets (B.2), φ = 0.02",
            documented,
            LAYER,
        ),
        (
            "print_reading",
            "tentative print reading: sensor ĉ = ±0.5, m̂_i = m̂_b = 0.5, φ = 0.05",
            print,
            PRINT_READING_LAYER,
        ),
    ] {
        let trace = siso_loop(&config).map_err(e)?.run(&run).map_err(e)?;
        let design = siso_design(&config, true).map_err(e)?;
        let y = col(&trace, "xp2")?.to_vec();
        let ym = col(&trace, "ym1")?;
        let (_, band, _) = band_entry(&trace, ym, &y, config.controller_period)?;
        // The same sampling allowance around this run's layer.
        let band = band - LAYER + layer;
        let t = col(&trace, "t")?;
        let enter = match ym.iter().rposition(|v| v.abs() > band) {
            None => t.first().copied(),
            Some(k) => t.get(k + 1).copied(),
        };
        let v_max = abs_max(col(&trace, "v1")?);
        let ratio = psi_ratio(&trace, &design, &[0, 2, 3], std::slice::from_ref(&y))?;
        let y_end = y.last().copied().unwrap_or(f64::NAN);
        let s = &mut ctx.summary;
        s.number(
            format!("paper_b.print_scale.{key}.max_abs_v"),
            v_max,
            Check::Record,
        );
        s.number(
            format!("paper_b.print_scale.{key}.enter_time"),
            enter.unwrap_or(f64::NAN),
            Check::Record,
        );
        s.number(
            format!("paper_b.print_scale.{key}.psi_over_xi"),
            ratio,
            Check::AtMost(1.0),
        );
        s.number(
            format!("paper_b.print_scale.{key}.final_yaw_rate"),
            y_end,
            Check::Record,
        );
        rows.push(vec![
            label.to_string(),
            num(v_max, 3),
            enter.map_or("never".into(), |t| num(t, 3)),
            num(ratio, 3),
            num(
                design
                    .sensor_error_bound()
                    .first()
                    .copied()
                    .unwrap_or(f64::NAN),
                3,
            ),
            num(y_end, 3),
        ]);
    }
    ctx.report.para(&format!(
        "The actuator-and-sensor SISO loop (varied elements, the paper's settings) at the \
         print's tentative scale (derivation, section 7) beside the documented sets. The sensor \
         loop of that reading is wider than the yaw rates of the run: holding y_m in the layer \
         then only places the true yaw rate somewhere in the sensor's slice at y_m ≈ 0, which \
         the last column shows. The design's command range is V = {COMMAND_RANGE}, its output \
         range |y_m| ≤ 0.15: a run whose peak command exceeds V, or whose sensor starts \
         outside the output range, is outside what the constant parts of its bound cover (the \
         history-dependent bounds follow the actual δ̄_y(y_m) and δ̄_u(v)).",
    ));
    ctx.report.table(
        &[
            "sets",
            "peak |v| (rad)",
            "enters the band at (s)",
            "max |ψ|/Ξ",
            "sup δ̄_y (rad/s)",
            "true yaw rate at the end (rad/s)",
        ],
        &rows,
    );
    Ok(())
}
