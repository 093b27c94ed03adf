//! Determinism (`docs/numerical-limits.md`): the same inputs give bit-identical results
//! within one build on one machine. Placement, the regular form and both papers' scenarios
//! computed twice in one process, and inside rayon pools of 1, 2 and 4 threads, compare equal
//! bit for bit (`f64::to_bits`); a Monte Carlo campaign of chattering paper-A loops gives
//! bit-identical per-run results and summaries on 1, 2 and 4 threads. (The campaign
//! machinery on a linear loop is tested the same way in `monte_carlo.rs`.)
//!
//! Nothing here promises equality across machines or builds: a different libm or fused
//! multiply-adds change the last bits, and a chattering trajectory amplifies them.

use faer::Mat;
use vs_design::Complex64;
use vs_design::placement::{PlacementOptions, place_poles};
use vs_design::regular_form::RegularForm;
use vs_papers::paper_a::scenario::{PaperAOptions, paper_a_loop, printed_plant};
use vs_papers::paper_b::scenario::{PaperBOptions, Variation, siso_loop};
use vs_sim::SimError;
use vs_sim::closed_loop::RunOptions;
use vs_sim::metrics::{SlidingMetricsOptions, sliding_metrics};
use vs_sim::monte_carlo::{
    Campaign, CampaignOptions, ParameterBounds, Progress, Summary, run_campaign,
};
use vs_sim::trace::Trace;

fn bits(values: impl IntoIterator<Item = f64>) -> Vec<u64> {
    values.into_iter().map(f64::to_bits).collect()
}

fn matrix_bits(m: faer::MatRef<'_, f64>) -> Vec<u64> {
    bits((0..m.ncols()).flat_map(|j| (0..m.nrows()).map(move |i| m[(i, j)])))
}

/// Every column of a trace, in order, as bits.
fn trace_bits(trace: &Trace) -> Vec<u64> {
    trace
        .names()
        .iter()
        .flat_map(|name| bits(trace.column(name).unwrap().iter().copied()))
        .collect()
}

/// A fixed 6-state, 2-input pair (entries from a short linear congruential sequence) and six
/// poles with a complex pair: enough work for the robust method to sweep.
fn design_problem() -> (Mat<f64>, Mat<f64>, Vec<Complex64>) {
    let mut state = 12_345_u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let a = Mat::from_fn(6, 6, |_, _| next());
    let b = Mat::from_fn(6, 2, |_, _| next());
    let poles = vec![
        Complex64::new(-1.0, 2.0),
        Complex64::new(-1.0, -2.0),
        Complex64::new(-3.0, 0.0),
        Complex64::new(-4.0, 0.0),
        Complex64::new(-5.0, 0.0),
        Complex64::new(-6.0, 0.0),
    ];
    (a, b, poles)
}

/// The design results as bits: the gain and achieved poles of the placement, and the
/// transform and transformed A of the regular form.
fn design_bits() -> Vec<u64> {
    let (a, b, poles) = design_problem();
    let p = place_poles(a.as_ref(), b.as_ref(), &poles, &PlacementOptions::default()).unwrap();
    let rf = RegularForm::from_qr(a.as_ref(), b.as_ref()).unwrap();
    let mut out = matrix_bits(p.gain());
    out.extend(bits(p.achieved().iter().flat_map(|z| [z.re, z.im])));
    out.extend(bits([p.accuracy(), p.eigenvector_condition()]));
    out.extend(matrix_bits(rf.transform()));
    out.extend(matrix_bits(rf.a_transformed()));
    out
}

fn paper_a_bits() -> Vec<u64> {
    let mut sim = paper_a_loop(&PaperAOptions::figure_3a().unwrap()).unwrap();
    let trace = sim.run(&RunOptions::new(0.1)).unwrap();
    trace_bits(&trace)
}

fn paper_b_bits() -> Vec<u64> {
    let mut sim = siso_loop(&PaperBOptions::demonstration(Variation::Perturbed)).unwrap();
    let trace = sim.run(&RunOptions::new(1.0)).unwrap();
    trace_bits(&trace)
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

#[test]
fn designs_and_scenarios_repeat_bit_for_bit() {
    let design = design_bits();
    let paper_a = paper_a_bits();
    let paper_b = paper_b_bits();
    // The scenarios chatter (paper A's sign law switches every sample): a change in the last
    // bit anywhere would show.
    assert!(paper_a.len() > 1000 && paper_b.len() > 1000);
    assert_eq!(design, design_bits(), "placement and regular form");
    assert_eq!(paper_a, paper_a_bits(), "paper A, Fig. 3a");
    assert_eq!(paper_b, paper_b_bits(), "paper B, SISO");
    // The same from inside pools of other sizes (the computations are sequential, but a
    // dependency's parallel kernel would be picked up here).
    for threads in [1, 2, 4] {
        let (d, a, b) = pool(threads).install(|| (design_bits(), paper_a_bits(), paper_b_bits()));
        assert_eq!(d, design, "{threads} threads: design");
        assert_eq!(a, paper_a, "{threads} threads: paper A");
        assert_eq!(b, paper_b, "{threads} threads: paper B");
    }
}

/// What one chattering run records.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ChatterRun {
    final_speed_error: f64,
    sliding_band: Option<f64>,
    switching_frequency: Option<f64>,
}

/// Paper A's sign-law loop with the plant's A_p scaled entry-wise by a drawn factor
/// (within the design's ±20 %) and B_p by another (±10 %), 0.05 s at h = T_c = 1e-4.
fn chatter_campaign(threads: usize) -> Campaign<Vec<f64>, ChatterRun> {
    let bounds = ParameterBounds::new(&[("a_scale", 0.85, 1.15), ("b_scale", 0.92, 1.08)]).unwrap();
    let options = CampaignOptions {
        threads: Some(threads),
        progress: Progress::Never,
        ..CampaignOptions::new(12, 7)
    };
    run_campaign(&options, bounds.uniform_sampler(), |_, p: &Vec<f64>| {
        let (ap, bp) = printed_plant();
        let config = PaperAOptions {
            true_plant: Some((ap * p[0], bp * p[1])),
            ..PaperAOptions::figure_3a()?
        };
        let mut sim = paper_a_loop(&config)?;
        let trace = sim.run(&RunOptions::new(0.05))?;
        let (t, s, u) = (trace.column("t")?, trace.column("S1")?, trace.column("u1")?);
        let m = sliding_metrics(t, s, u, &SlidingMetricsOptions::new(0.01, 0.01))?;
        let (xm2, xp2) = (trace.column("xm2")?, trace.column("xp2")?);
        Ok::<_, SimError>(ChatterRun {
            final_speed_error: xm2[xm2.len() - 1] - xp2[xp2.len() - 1],
            sliding_band: m.sliding_band,
            switching_frequency: m.switching_frequency,
        })
    })
    .unwrap()
}

fn summary_bits(s: &Summary) -> Vec<u64> {
    let mut out = vec![s.count as u64, s.missing as u64, s.failed as u64];
    if let Some(st) = s.statistics {
        out.extend(bits([
            st.mean,
            st.std_dev.unwrap_or(f64::NAN),
            st.min,
            st.max,
            st.median,
            st.p05,
            st.p95,
        ]));
    }
    out
}

#[test]
fn chattering_campaign_is_bit_identical_on_1_2_and_4_threads() {
    let campaigns: Vec<_> = [1, 2, 4].into_iter().map(chatter_campaign).collect();
    let run_bits = |c: &Campaign<Vec<f64>, ChatterRun>| -> Vec<u64> {
        assert_eq!(c.failure_count(), 0);
        c.successes()
            .flat_map(|(_, r)| {
                bits([
                    r.final_speed_error,
                    r.sliding_band.unwrap_or(f64::NAN),
                    r.switching_frequency.unwrap_or(f64::NAN),
                ])
            })
            .chain(bits(c.parameters().iter().flatten().copied()))
            .collect()
    };
    let metrics: [fn(&ChatterRun) -> Option<f64>; 3] = [
        |r| Some(r.final_speed_error),
        |r| r.sliding_band,
        |r| r.switching_frequency,
    ];
    let reference = &campaigns[0];
    // The runs differ from each other (the draws matter), and the loop did chatter.
    let first = reference.successes().next().unwrap().1;
    assert!(reference.successes().any(|(_, r)| r != first));
    assert!(first.switching_frequency.unwrap() > 1000.0);
    for c in &campaigns[1..] {
        assert_eq!(run_bits(c), run_bits(reference), "{} threads", c.threads());
        for metric in metrics {
            assert_eq!(
                summary_bits(&c.summarize(metric).unwrap()),
                summary_bits(&reference.summarize(metric).unwrap()),
                "{} threads",
                c.threads()
            );
        }
    }
}
