//! Paper A's Monte Carlo campaign: the Fig. 3a loop on plants drawn uniformly inside the
//! design bounds, started off the surface, with the distributions of reaching time and
//! tracking error.

use crate::paper_a::scenario::{PaperAOptions, paper_a_loop, printed_plant};
use vs_sim::closed_loop::RunOptions;
use vs_sim::monte_carlo::{CampaignOptions, ParameterBounds, Progress, run_campaign};

use super::simulation::metrics;
use crate::reproduce::Context;
use crate::reproduce::e;
use crate::reproduce::plot::{Figure, Panel, Series};
use crate::reproduce::report::num;
use crate::reproduce::summary::Check;

/// A metric of the campaign: summary key, report label, extractor.
type MetricSpec = (&'static str, &'static str, fn(&RunMetrics) -> Option<f64>);

/// Per-run metrics.
#[derive(Debug, Clone, Copy)]
struct RunMetrics {
    reaching: Option<f64>,
    band: Option<f64>,
    rms_error: f64,
    final_error: f64,
}

/// The campaign section.
pub fn section(ctx: &mut Context) -> Result<(), String> {
    ctx.report
        .heading(3, "A.7 Monte Carlo campaign over the design bounds");
    let runs = if ctx.quick { 200 } else { 1000 };
    let horizon = 2.0;
    let seed = 20_240_601;
    let base = PaperAOptions::figure_3a().map_err(e)?;
    let (ap, bp) = printed_plant();
    // One parameter per nonzero entry: a multiplicative factor within the design bounds.
    let mut names: Vec<(String, f64, f64)> = Vec::new();
    let mut entries = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            if ap[(i, j)] != 0.0 && !(i == 0 && j == 1) {
                names.push((
                    format!("A_p({},{})", i + 1, j + 1),
                    1.0 - base.a_relative_bound,
                    1.0 + base.a_relative_bound,
                ));
                entries.push((i, j));
            }
        }
    }
    names.push((
        "B_p(4)".into(),
        1.0 - base.b_relative_bound,
        1.0 + base.b_relative_bound,
    ));
    let bounds_spec: Vec<(&str, f64, f64)> =
        names.iter().map(|(n, l, u)| (n.as_str(), *l, *u)).collect();
    let bounds = ParameterBounds::new(&bounds_spec).map_err(e)?;
    let sampler = bounds.uniform_sampler();
    let n_entries = entries.len();
    let initial_offset = 0.1;
    let run = |_: usize, p: &Vec<f64>| -> Result<RunMetrics, String> {
        let mut a = ap;
        for (k, &(i, j)) in entries.iter().enumerate() {
            a[(i, j)] *= p[k];
        }
        let b = bp * p[n_entries];
        let config = PaperAOptions {
            true_plant: Some((a, b)),
            ..base.clone()
        };
        let mut sim = paper_a_loop(&config).map_err(e)?;
        // Start the plant 0.1 above the model in both speeds, so there is a reaching phase.
        sim.plant_initial[1] = initial_offset;
        sim.plant_initial[2] = initial_offset;
        let trace = sim.run(&RunOptions::new(horizon)).map_err(e)?;
        let r = metrics(trace, config.controller_period)?;
        Ok(RunMetrics {
            reaching: r.reaching,
            band: r.band,
            rms_error: r.rms_speed_error,
            final_error: r.final_speed_error,
        })
    };
    let options = CampaignOptions {
        progress: Progress::Auto,
        ..CampaignOptions::new(runs, seed)
    };
    let campaign = run_campaign(&options, sampler, run).map_err(e)?;
    ctx.summary
        .number("paper_a.campaign.runs", runs as f64, Check::EXACTISH);
    ctx.summary.number(
        "paper_a.campaign.failures",
        campaign.failure_count() as f64,
        Check::EXACTISH,
    );
    // The campaign's wall time is printed, not recorded: the summary and the report hold
    // only what a rerun reproduces, so regenerating them leaves the tree unchanged.
    eprintln!(
        "           {runs} runs in {:.2} s on {} threads",
        campaign.wall_time().as_secs_f64(),
        campaign.threads()
    );
    let mut rows = Vec::new();
    let mut figures = Vec::new();
    let metrics_list: [MetricSpec; 4] = [
        ("reaching_time", "reaching time (s)", |m| m.reaching),
        ("sliding_band", "max |S| after reaching", |m| m.band),
        ("rms_speed_error", "RMS speed error", |m| Some(m.rms_error)),
        ("final_speed_error", "speed error at 2 s", |m| {
            Some(m.final_error)
        }),
    ];
    for (key, label, f) in metrics_list {
        let s = campaign.summarize(f).map_err(e)?;
        let Some(st) = s.statistics else { continue };
        let check = Check::Close {
            rel: 0.05,
            abs: 1e-4,
        };
        for (stat, v) in [
            ("mean", st.mean),
            ("median", st.median),
            ("p05", st.p05),
            ("p95", st.p95),
            ("max", st.max),
        ] {
            ctx.summary
                .number(format!("paper_a.campaign.{key}.{stat}"), v, check);
        }
        ctx.summary.number(
            format!("paper_a.campaign.{key}.missing"),
            s.missing as f64,
            Check::EXACTISH,
        );
        rows.push(vec![
            label.to_string(),
            s.count.to_string(),
            s.missing.to_string(),
            num(st.mean, 3),
            st.std_dev.map_or("—".into(), |v| num(v, 3)),
            num(st.p05, 3),
            num(st.median, 3),
            num(st.p95, 3),
            num(st.max, 3),
        ]);
        if key == "reaching_time" || key == "rms_speed_error" {
            let h = campaign.histogram(f, 30).map_err(e)?;
            let pts: Vec<(f64, f64)> = h
                .centres()
                .iter()
                .zip(h.counts())
                .map(|(c, n)| (*c, *n as f64))
                .collect();
            figures.push(Panel {
                y_label: format!("runs, {label}"),
                series: vec![
                    Series::markers("", pts.clone(), 0),
                    Series::line("", pts, 0),
                ],
            });
        }
    }
    ctx.report.para(&format!(
        "{runs} runs of the Fig. 3a loop (computed C, sign law, h = T_c = 1e-4 s, 2 s), each on \
         a plant whose {} nonzero entries of A_p (all but the integrator's −1) are multiplied by \
         independent factors uniform in [0.8, 1.2] and B_p by a factor in [0.9, 1.1] — inside \
         the bounds the controller was designed for. The plant starts {} above the model in both \
         speeds, so each run has a reaching phase. Seeded (seed {seed}): the parameters of run \
         i depend only on the seed and i, so the campaign gives the same numbers on any number \
         of threads. {} runs failed.",
        n_entries,
        initial_offset,
        campaign.failure_count()
    ));
    ctx.report.table(
        &[
            "metric", "runs", "missing", "mean", "std", "5 %", "median", "95 %", "max",
        ],
        &rows,
    );
    let path = ctx.figure(
        "paper_a_campaign.svg",
        &Figure {
            title: format!("Paper A, {runs} plants inside the design bounds"),
            x_label: "metric value (bin centre)".into(),
            panels: figures,
        },
    )?;
    ctx.report.figure(
        &path,
        "Distributions of the reaching time and of the RMS speed error over the campaign.",
    );
    ctx.report.para(
        "Every plant inside the bounds reaches the surface and stays in the band: the gain \
         (A.10) is computed for the worst case of the box. The tracking error, however, varies \
         with the plant: the entries of A_m − A_p that B_p cannot reach change from run to run, \
         and the sliding mode does not reject them (section A.1).",
    );
    Ok(())
}
