//! The backlash describing function of paper A's appendix: the corrected closed form against
//! the printed one, magnitude and phase against M/D (the appendix's Fig. 4), and the paper's
//! first-order approximation K/(Ts+1) located on it.

use crate::paper_a::printed::PAPER_A_AP;
use num_complex::Complex64;
use vs_plant::describing_function::{
    BacklashSine, FirstOrderFit, FourierOptions, backlash_operating_point, describing_function,
};
use vs_plant::nonlinear::Backlash;

use crate::reproduce::Context;
use crate::reproduce::e;
use crate::reproduce::plot::{Figure, Panel, Series};
use crate::reproduce::report::num;
use crate::reproduce::summary::Check;

/// The printed appendix formula, typo included: N = (B1 + j A1)/M with
/// A1 = (2D/(πM)) (2D/M − 1) M.
fn printed_describing_function(r: f64) -> Complex64 {
    let x = 2.0 * r - 1.0;
    let a1 = 2.0 * r / std::f64::consts::PI * x;
    let b1 = (std::f64::consts::FRAC_PI_2 - x.asin() - x * (x.asin()).cos()) / std::f64::consts::PI;
    Complex64::new(b1, a1)
}

/// Item 3 of the reproduction issue.
pub fn section(ctx: &mut Context) -> Result<(), String> {
    ctx.report
        .heading(3, "A.3 The backlash describing function (appendix)");
    let d = 1.0;
    let slope = 1.0;
    let n_points = if ctx.quick { 60 } else { 240 };
    let mut mag = Vec::new();
    let mut phase = Vec::new();
    let mut phase_printed = Vec::new();
    let mut numeric = Vec::new();
    for k in 0..n_points {
        // M/D from 1 to 20 on a log scale.
        let ratio = 10f64
            .powf(k as f64 / (n_points - 1) as f64 * 20f64.log10())
            .max(1.0 + 1e-9);
        let n = BacklashSine {
            half_width: d,
            slope,
            amplitude: ratio * d,
        }
        .describing_function()
        .map_err(e)?;
        mag.push((ratio, n.norm()));
        phase.push((ratio, n.arg().to_degrees()));
        phase_printed.push((
            ratio,
            printed_describing_function(1.0 / ratio).arg().to_degrees(),
        ));
    }
    // The Fourier integral of the simulated play operator at a few amplitudes (independent
    // of the closed form).
    let config = FourierOptions::default();
    let mut worst = 0.0_f64;
    for &ratio in &[1.05, 1.2, 1.5, 2.0, 3.0, 5.0, 10.0, 20.0] {
        let mut element = Backlash::new(d, slope, 0.0, 0.0).map_err(e)?;
        let n_num = describing_function(&mut element, ratio * d, config).map_err(e)?;
        let n = BacklashSine {
            half_width: d,
            slope,
            amplitude: ratio * d,
        }
        .describing_function()
        .map_err(e)?;
        worst = worst.max((n_num - n).norm() / n.norm());
        numeric.push((ratio, n_num));
    }
    ctx.summary.number(
        "paper_a.describing_function.worst_relative_error_vs_fourier",
        worst,
        Check::AtMost(1e-5),
    );

    // The paper's K and T (A_p row 2: −1/T and K/T) and the operating point they imply.
    let t = -1.0 / PAPER_A_AP[1][1];
    let k = PAPER_A_AP[1][2] * t;
    let fit = FirstOrderFit {
        gain: k,
        time_constant: t,
    };
    let op = backlash_operating_point(fit, slope).map_err(e)?;
    let n_op = BacklashSine {
        half_width: op.ratio,
        slope,
        amplitude: 1.0,
    }
    .describing_function()
    .map_err(e)?;
    ctx.summary
        .number("paper_a.describing_function.k", k, Check::EXACTISH);
    ctx.summary
        .number("paper_a.describing_function.t", t, Check::EXACTISH);
    ctx.summary.number(
        "paper_a.describing_function.implied_d_over_m",
        op.ratio,
        Check::Close {
            rel: 1e-8,
            abs: 1e-10,
        },
    );
    ctx.summary.number(
        "paper_a.describing_function.implied_omega",
        op.omega,
        Check::Close {
            rel: 1e-8,
            abs: 1e-10,
        },
    );
    let m_over_d = 1.0 / op.ratio;

    let fig = Figure {
        title: "Backlash describing function, slope 1 (paper A, appendix, Fig. 4)".into(),
        x_label: "M / D (amplitude over half-width)".into(),
        panels: vec![
            Panel {
                y_label: "|N|".into(),
                series: vec![
                    Series::line("closed form (corrected)", mag, 0),
                    Series::markers(
                        "Fourier integral of the simulated element",
                        numeric.iter().map(|(r, n)| (*r, n.norm())).collect(),
                        1,
                    ),
                    Series::markers(
                        "paper's K/√(1+ω²T²) at the implied point",
                        vec![(m_over_d, n_op.norm())],
                        2,
                    ),
                ],
            },
            Panel {
                y_label: "arg N (degrees)".into(),
                series: vec![
                    Series::line("closed form (corrected)", phase, 0),
                    Series::line("printed A1 (typo)", phase_printed, 4),
                    Series::markers(
                        "Fourier integral",
                        numeric
                            .iter()
                            .map(|(r, n)| (*r, n.arg().to_degrees()))
                            .collect(),
                        1,
                    ),
                    Series::markers(
                        "paper's −atan(ωT) at the implied point",
                        vec![(m_over_d, n_op.arg().to_degrees())],
                        2,
                    ),
                ],
            },
        ],
    };
    let path = ctx.figure("paper_a_describing_function.svg", &fig)?;
    ctx.report.para(&format!(
        "Backlash of half-width D (dead band 2D) and slope m driven by M sin ωt. The printed \
         in-phase term B1 is right; the printed quadrature term A1 = (2D/πM)(2D/M − 1)M has a \
         typo: the Fourier integral gives A1 = (4D/πM)(D/M − 1)M, i.e. the factor must be \
         (2D/M − 2) with the 2D/πM prefactor. The printed form turns into a phase *lead* for \
         M < 2D (orange curve), while the simulated element always lags. The corrected closed \
         form agrees with the Fourier integral of the simulated play operator to {} (largest \
         relative error over the marked amplitudes). The printed magnitude of the first-order \
         approximation also misses a square root: |K/(jωT + 1)| = K/√(1 + ω²T²).",
        num(worst, 2)
    ));
    ctx.report.figure(&path, "Backlash describing function against M/D; markers: Fourier integrals of the simulated element and the paper's K, T.");
    ctx.report.para(&format!(
        "Paper A reads K = {} and T = {} s off A_p row 2 (−1/T = −11.76, K/T = 11.3). Matching \
         K/(jωT + 1) to N in magnitude and phase, these values correspond to D/M = {} \
         (M/D = {}) at ω = {} rad/s (ωT = {}): a small backlash relative to the motion, at a \
         low frequency. The approximation is only valid at that amplitude and frequency; at the \
         speeds of the simulations the describing function would give a different K and T.",
        num(k, 4),
        num(t, 4),
        num(op.ratio, 5),
        num(m_over_d, 4),
        num(op.omega, 5),
        num(op.omega * t, 4)
    ));
    Ok(())
}
