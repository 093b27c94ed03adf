//! Chattering of the sampled paper-A loop: the band scales with the controller period.

use vs_papers::paper_a::scenario::{PaperAOptions, paper_a_loop};
use vs_sim::SimError;
use vs_sim::closed_loop::RunOptions;
use vs_sim::metrics::{SlidingMetricsOptions, sliding_metrics};

/// Paper A's sign-law loop at h = T_c = `period` (or a given step), run over `horizon`.
struct Chatter {
    band: f64,
    gain_max: f64,
    switching_frequency: f64,
}

fn chatter(step: f64, period: f64, horizon: f64) -> Result<Chatter, SimError> {
    let config = PaperAOptions {
        step,
        controller_period: period,
        ..PaperAOptions::figure_3a()?
    };
    let mut sim = paper_a_loop(&config)?;
    let trace = sim.run(&RunOptions::new(horizon))?;
    let (t, s, u, k) = (
        trace.column("t")?,
        trace.column("S1")?,
        trace.column("u1")?,
        trace.column("k")?,
    );
    let gain_max = k.iter().copied().fold(0.0, f64::max);
    let m = sliding_metrics(
        t,
        s,
        u,
        &SlidingMetricsOptions::new(2.0 * gain_max * period, 100.0 * period),
    )?;
    Ok(Chatter {
        band: m.sliding_band.unwrap_or(f64::INFINITY),
        gain_max,
        switching_frequency: m.switching_frequency.unwrap_or(0.0),
    })
}

/// The sampled sign law keeps |S| within about one sample of the full rate, |S| ≲ k T_c
/// (`docs/derivations/paper-a-control-law.md`), and switches about every sample. Tested at
/// T_c = 1e-4 (the paper's), 1e-5 and 1e-6 over 2000 samples each.
#[test]
fn sampled_sign_law_chatters_in_a_band_proportional_to_the_period() {
    let mut ratios = Vec::new();
    for period in [1e-4, 1e-5, 1e-6] {
        let c = chatter(period, period, 2000.0 * period).unwrap();
        let ratio = c.band / (c.gain_max * period);
        let switches_per_sample = c.switching_frequency * period;
        println!(
            "T_c = {period:e}: band {:.3e} = {ratio:.3} k T_c (k = {:.3}), {switches_per_sample:.3} sign changes of S per sample",
            c.band, c.gain_max
        );
        // The band: at most 2 k T_c, at least a quarter of k T_c (it does chatter).
        assert!((0.25..=2.0).contains(&ratio), "T_c = {period}: {ratio}");
        // Switching: between one change every ten samples and one per sample (a period of
        // 2 T_c: an oscillation at 1/(2 T_c)).
        assert!(
            (0.1..=1.0).contains(&switches_per_sample),
            "T_c = {period}: {switches_per_sample}"
        );
        ratios.push(ratio);
    }
    // The law holds across the three periods with one constant: the band over k T_c varies by
    // less than a factor 2 (measured 0.99, 0.94, 0.70). The band in absolute terms shrinks by
    // more than T_c does here, because k = (ρ + η)/(1 − β) depends on the state, which is
    // smaller over the shorter horizons.
    let (lo, hi) = ratios
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &r| {
            (lo.min(r), hi.max(r))
        });
    assert!(hi / lo < 2.0, "band / (k T_c) from {lo} to {hi}");
}

/// The controller period must be a positive integer multiple of the step: below the step or
/// a non-integer multiple is `PeriodNotMultiple`, naming both and their ratio. An integer
/// multiple holds the control over several steps, and the band follows T_c, not h.
#[test]
fn controller_period_below_or_off_the_step_grid_is_refused() {
    for (step, period) in [(1e-5, 1e-6), (1e-5, 2.5e-5), (1e-6, 1.5e-6)] {
        match chatter(step, period, 0.001) {
            Err(SimError::PeriodNotMultiple {
                period: p,
                step: h,
                ratio,
            }) => {
                assert_eq!((p, h), (period, step));
                assert!((ratio - period / step).abs() < 1e-12);
            }
            Err(e) => panic!("h = {step}, T_c = {period}: unexpected {e}"),
            Ok(_) => panic!("h = {step}, T_c = {period}: accepted"),
        }
    }
    let held = chatter(1e-6, 1e-5, 0.02).unwrap();
    let ratio = held.band / (held.gain_max * 1e-5);
    println!("T_c = 10 h = 1e-5: band {ratio:.3} k T_c");
    assert!(
        (0.25..=2.0).contains(&ratio),
        "T_c = 10 h: band {ratio} k T_c"
    );
}
