//! Monte Carlo campaigns: determinism across thread counts (1, 2 and 4), the uniform sampler's
//! distribution, summary statistics against hand-computed and numpy values, failure
//! accounting, and every campaign error.

use std::convert::Infallible;

use nalgebra::SVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use vs_sim::SimError;
use vs_sim::monte_carlo::{
    Campaign, CampaignOptions, Histogram, ParameterBounds, Progress, Summary, quantile,
    run_campaign,
};
use vs_sim::propagator::{ExactZoh, Propagator};

use crate::common::double_integrator;

fn options(runs: usize, seed: u64, threads: usize) -> CampaignOptions {
    CampaignOptions {
        threads: Some(threads),
        progress: Progress::Never,
        ..CampaignOptions::new(runs, seed)
    }
}

/// What one run of the determinism campaign records.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RunResult {
    run: usize,
    final_state: [f64; 2],
    reaching_time: Option<f64>,
}

/// The double integrator under `u = −k1 x1 − k2 x2` from `x(0) = (x0, 0)`, exact ZOH with
/// h = 0.01 over 2 s; records when `|x1| ≤ 0.05` first holds.
fn feedback_campaign(threads: usize, runs: usize) -> Campaign<Vec<f64>, RunResult> {
    let bounds =
        ParameterBounds::new(&[("k1", 1.0, 4.0), ("k2", 1.0, 3.0), ("x0", -1.0, 1.0)]).unwrap();
    let h = 0.01;
    let plant = ExactZoh::<2, 1, 2>::new("plant", &double_integrator(), h).unwrap();
    run_campaign(
        &options(runs, 2024, threads),
        bounds.uniform_sampler(),
        |run, p: &Vec<f64>| {
            let mut x = SVector::<f64, 2>::new(p[2], 0.0);
            let mut reaching_time = None;
            for step in 0..200 {
                let t = step as f64 * h;
                if reaching_time.is_none() && x[0].abs() <= 0.05 {
                    reaching_time = Some(t);
                }
                let u = SVector::<f64, 1>::new(-p[0] * x[0] - p[1] * x[1]);
                plant.advance(t, &mut x, &u, &SVector::zeros());
            }
            Ok(RunResult {
                run,
                final_state: [x[0], x[1]],
                reaching_time,
            })
        },
    )
    .unwrap()
}

fn summary_bits(s: &Summary) -> Vec<u64> {
    let mut bits = vec![s.count as u64, s.missing as u64, s.failed as u64];
    if let Some(st) = s.statistics {
        bits.extend(
            [
                st.mean,
                st.std_dev.unwrap_or(f64::NAN),
                st.min,
                st.max,
                st.median,
                st.p05,
                st.p95,
            ]
            .map(f64::to_bits),
        );
    }
    bits
}

#[test]
fn one_two_and_four_threads_give_bit_identical_campaigns() {
    let runs = 64;
    let serial = feedback_campaign(1, runs);
    assert_eq!(serial.threads(), 1);
    assert_eq!(serial.failure_count(), 0);

    let bits = |c: &Campaign<Vec<f64>, RunResult>| -> Vec<u64> {
        c.parameters()
            .iter()
            .flatten()
            .copied()
            .chain(c.successes().flat_map(|(_, r)| {
                [
                    r.final_state[0],
                    r.final_state[1],
                    r.reaching_time.unwrap_or(f64::NAN),
                ]
            }))
            .map(f64::to_bits)
            .collect()
    };
    let metrics: [fn(&RunResult) -> Option<f64>; 2] =
        [|r| Some(r.final_state[0]), |r| r.reaching_time];
    for threads in [2, 4] {
        let parallel = feedback_campaign(threads, runs);
        assert_eq!(parallel.threads(), threads);
        assert_eq!(bits(&serial), bits(&parallel), "{threads} threads");

        // Results come back in run order.
        for (i, r) in parallel.successes() {
            assert_eq!(r.run, i);
        }

        for metric in metrics {
            let (a, b) = (
                serial.summarize(metric).unwrap(),
                parallel.summarize(metric).unwrap(),
            );
            assert_eq!(summary_bits(&a), summary_bits(&b), "{threads} threads");
            assert_eq!(a.count + a.missing + a.failed, runs);
            let (ha, hb) = (
                serial.histogram(metric, 8).unwrap(),
                parallel.histogram(metric, 8).unwrap(),
            );
            assert_eq!(ha, hb, "{threads} threads");
            assert_eq!(ha.counts().iter().sum::<usize>(), a.count);
        }
    }
}

#[test]
fn run_parameters_depend_only_on_the_seed_and_the_run_index() {
    let bounds = ParameterBounds::new(&[("a", -2.0, 3.0), ("b", 0.0, 1.0)]).unwrap();
    let ok = |_: usize, p: &Vec<f64>| Ok::<_, Infallible>(p.clone());
    let short = run_campaign(&options(10, 77, 2), bounds.uniform_sampler(), ok).unwrap();
    let long = run_campaign(&options(25, 77, 2), bounds.uniform_sampler(), ok).unwrap();
    // A longer campaign repeats the shorter one's runs.
    assert_eq!(short.parameters(), &long.parameters()[..10]);
    // Each run's draws are rebuilt here from ChaCha8 seeded with the seed, stream = run.
    for (i, p) in long.parameters().iter().enumerate() {
        let mut rng = ChaCha8Rng::seed_from_u64(77);
        rng.set_stream(i as u64);
        assert_eq!(*p, bounds.sample_uniform(&mut rng));
    }
    // Another seed gives other draws.
    let other = run_campaign(&options(10, 78, 2), bounds.uniform_sampler(), ok).unwrap();
    assert_ne!(short.parameters(), other.parameters());
    assert_eq!(short.seed(), 77);
    assert!(short.runs_per_second() > 0.0);
    assert!(!short.is_empty() && short.len() == 10);
}

#[test]
fn uniform_draws_stay_inside_their_bounds_with_uniform_moments() {
    let (a, b) = (-2.0, 3.0);
    let bounds = ParameterBounds::new(&[("a", a, b), ("b", 10.0, 10.5), ("c", 4.0, 4.0)]).unwrap();
    let n = 20_000;
    let campaign = run_campaign(
        &options(n, 5, 2),
        bounds.uniform_sampler(),
        |_, p: &Vec<f64>| Ok::<_, Infallible>(p.clone()),
    )
    .unwrap();
    for p in campaign.parameters() {
        assert!((a..=b).contains(&p[0]) && (10.0..=10.5).contains(&p[1]));
        // A zero-width interval fixes the parameter exactly.
        assert_eq!(p[2], 4.0);
    }
    let n_f = n as f64;
    for (index, (lower, upper)) in [(a, b), (10.0, 10.5)].into_iter().enumerate() {
        let x: Vec<f64> = campaign.parameters().iter().map(|p| p[index]).collect();
        let width: f64 = upper - lower;
        let mean = x.iter().sum::<f64>() / n_f;
        let variance = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n_f - 1.0);
        // U(l, u): mean (l+u)/2, variance w²/12, fourth central moment w⁴/80, so the
        // standard errors are sqrt(w²/12 / n) for the mean and sqrt((w⁴/80 − w⁴/144)/n) =
        // w² / sqrt(180 n) for the sample variance. 5 standard errors: a false failure has
        // probability below 1e-6 for a correct sampler.
        let mean_se = (width * width / 12.0 / n_f).sqrt();
        let variance_se = width * width / (180.0 * n_f).sqrt();
        assert!(
            (mean - 0.5 * (lower + upper)).abs() < 5.0 * mean_se,
            "mean {mean}"
        );
        assert!(
            (variance - width * width / 12.0).abs() < 5.0 * variance_se,
            "variance {variance}"
        );
        // Each tenth of the interval holds a binomial(n, 0.1) count: standard error
        // sqrt(n · 0.1 · 0.9) = 42.4 for n = 20 000; 5 standard errors again.
        let mut deciles = [0usize; 10];
        for v in &x {
            deciles[(((v - lower) / width * 10.0) as usize).min(9)] += 1;
        }
        let count_se = (n_f * 0.1 * 0.9).sqrt();
        for c in deciles {
            assert!((c as f64 - 0.1 * n_f).abs() < 5.0 * count_se, "{deciles:?}");
        }
    }
}

/// Statistics are exact up to a few roundings of numbers of order 1: 1e-14 absolute.
const HAND_TOLERANCE: f64 = 1e-14;

fn close(found: f64, expected: f64) {
    assert!(
        (found - expected).abs() < HAND_TOLERANCE,
        "{found} vs {expected}"
    );
}

#[test]
fn summary_of_an_odd_count_matches_hand_values() {
    let s = Summary::from_values(&[Some(3.0), Some(1.0), Some(2.0)], 0).unwrap();
    assert_eq!((s.count, s.missing, s.failed), (3, 0, 0));
    let st = s.statistics.unwrap();
    // Mean 2, s² = (1 + 1 + 0)/2 = 1; sorted 1, 2, 3: q(p) at h = 2p.
    close(st.mean, 2.0);
    close(st.std_dev.unwrap(), 1.0);
    assert_eq!((st.min, st.max, st.median), (1.0, 3.0, 2.0));
    close(st.p05, 1.1); // h = 0.1: 1 + 0.1 (2 − 1)
    close(st.p95, 2.9); // h = 1.9: 2 + 0.9 (3 − 2)
}

#[test]
fn summary_of_an_even_count_matches_hand_values() {
    let s = Summary::from_values(&[Some(4.0), Some(1.0), Some(3.0), Some(2.0)], 0).unwrap();
    let st = s.statistics.unwrap();
    // Mean 2.5, s² = (2.25 + 0.25 + 0.25 + 2.25)/3 = 5/3; sorted 1..4: h = 3p.
    close(st.mean, 2.5);
    close(st.std_dev.unwrap(), (5.0f64 / 3.0).sqrt());
    close(st.median, 2.5); // h = 1.5: the mean of the two middle values
    close(st.p05, 1.15); // h = 0.15
    close(st.p95, 3.85); // h = 2.85
}

#[test]
fn missing_values_are_counted_and_left_out() {
    let s = Summary::from_values(&[Some(1.0), None, Some(5.0), None], 2).unwrap();
    assert_eq!((s.count, s.missing, s.failed), (2, 2, 2));
    let st = s.statistics.unwrap();
    // Values 1 and 5: mean 3, s² = (4 + 4)/1 = 8, q(p) = 1 + 4p.
    close(st.mean, 3.0);
    close(st.std_dev.unwrap(), 8.0f64.sqrt());
    close(st.median, 3.0);
    close(st.p05, 1.2);
    close(st.p95, 4.8);

    let single = Summary::from_values(&[None, Some(-7.5)], 0).unwrap();
    let st = single.statistics.unwrap();
    assert_eq!(st.std_dev, None);
    assert_eq!(
        (st.mean, st.min, st.max, st.median, st.p05, st.p95),
        (-7.5, -7.5, -7.5, -7.5, -7.5, -7.5)
    );

    let none = Summary::from_values(&[None, None], 0).unwrap();
    assert_eq!((none.count, none.missing, none.statistics), (0, 2, None));
}

#[test]
fn failed_runs_are_recorded_counted_and_kept_out_of_the_statistics() {
    // Run i fails for i ≡ 3 (mod 7), has no value for i ≡ 0 (mod 5), else gives i.
    let campaign = run_campaign(
        &options(30, 1, 2),
        |_, i| i,
        |i, _: &usize| {
            if i % 7 == 3 {
                Err(format!("run {i} diverged"))
            } else {
                Ok((i % 5 != 0).then_some(i as f64))
            }
        },
    )
    .unwrap();
    let failed: Vec<usize> = campaign.failures().map(|(i, _)| i).collect();
    assert_eq!(failed, [3, 10, 17, 24]);
    assert_eq!(campaign.failure_count(), 4);
    assert_eq!(campaign.failures().next().unwrap().1, "run 3 diverged");
    assert_eq!(campaign.outcomes().len(), 30);

    let s = campaign.summarize(|r| *r).unwrap();
    // Missing: 0, 5, 15, 20, 25 (10 failed first); values: the other 21 indices.
    assert_eq!((s.count, s.missing, s.failed), (21, 5, 4));
    let values: Vec<f64> = (0..30)
        .filter(|i| i % 7 != 3 && i % 5 != 0)
        .map(|i| i as f64)
        .collect();
    assert_eq!(values.len(), 21);
    let st = s.statistics.unwrap();
    close(st.mean, values.iter().sum::<f64>() / 21.0);
    assert_eq!((st.min, st.max), (1.0, 29.0));
    // 21 values: the median is the 11th, h = 10.
    assert_eq!(st.median, values[10]);

    let h = campaign.histogram(|r| *r, 4).unwrap();
    assert_eq!(h.counts().iter().sum::<usize>(), 21);
    let (parameters, outcomes) = campaign.into_parts();
    assert_eq!((parameters.len(), outcomes.len()), (30, 30));
}

/// One case of the numpy reference: `n`, the named statistics, the histogram counts.
type ReferenceCase = (usize, Vec<(String, f64)>, Vec<usize>);

/// Reads the cases of the numpy reference.
fn numpy_reference() -> Vec<ReferenceCase> {
    let text = include_str!("../reference/summary_statistics.txt");
    let mut cases = Vec::new();
    for line in text.lines() {
        let (key, value) = line.split_once(' ').unwrap();
        match key {
            "n" => cases.push((value.parse().unwrap(), Vec::new(), Vec::new())),
            "counts" => {
                cases.last_mut().unwrap().2 =
                    value.split(' ').map(|c| c.parse().unwrap()).collect();
            }
            _ => cases
                .last_mut()
                .unwrap()
                .1
                .push((key.to_owned(), value.parse().unwrap())),
        }
    }
    cases
}

#[test]
fn summary_and_histogram_match_numpy() {
    let cases = numpy_reference();
    assert_eq!(cases.len(), 2);
    for (n, stats, counts) in cases {
        let x: Vec<f64> = (0..n)
            .map(|k| 3.0 * (0.7 * k as f64).sin() + 0.01 * k as f64)
            .collect();
        let values: Vec<Option<f64>> = x.iter().copied().map(Some).collect();
        let st = Summary::from_values(&values, 0)
            .unwrap()
            .statistics
            .unwrap();
        for (key, expected) in stats {
            let found = match key.as_str() {
                "mean" => st.mean,
                "std" => st.std_dev.unwrap(),
                "min" => st.min,
                "max" => st.max,
                "median" => st.median,
                "p05" => st.p05,
                "p95" => st.p95,
                other => panic!("unknown key {other}"),
            };
            // numpy sums pairwise, we sum sequentially, and the sines may differ by an
            // ulp between libms: about 100 roundings of values of order 4, so 1e-13.
            assert!(
                (found - expected).abs() < 1e-13,
                "{key}: {found} vs {expected}"
            );
        }
        // The script checks that no value lies within 1e-9 of an inner edge.
        assert_eq!(Histogram::new(&x, 10).unwrap().counts(), counts);
        assert_eq!(quantile(&x, 0.05).unwrap(), st.p05);
    }
}

#[test]
fn histogram_puts_the_maximum_in_the_last_bin_and_equal_values_in_the_first() {
    let h = Histogram::new(&[0.0, 0.5, 1.0, 1.5, 2.0], 2).unwrap();
    assert_eq!(h.counts(), [2, 3]);
    let flat = Histogram::new(&[3.0, 3.0, 3.0], 4).unwrap();
    assert_eq!(flat.counts(), [3, 0, 0, 0]);
    assert_eq!(flat.edges(), [3.0; 5]);
}

#[test]
fn invalid_bounds_name_the_parameter() {
    let cases = [
        (f64::NAN, 1.0, "both bounds must be finite"),
        (0.0, f64::INFINITY, "both bounds must be finite"),
        (2.0, 1.0, "lower must not exceed upper"),
        (-1e308, 1e308, "the width upper − lower must be finite"),
        (0.0, f64::MAX, "the width upper − lower must be finite"),
    ];
    for (lower, upper, why) in cases {
        let err = ParameterBounds::new(&[("ok", 0.0, 1.0), ("gain", lower, upper)]).unwrap_err();
        match err {
            SimError::InvalidBounds {
                name, requirement, ..
            } => assert_eq!((name.as_str(), requirement), ("gain", why)),
            other => panic!("{other:?}"),
        }
    }
    assert_eq!(
        ParameterBounds::new(&[("a", 0.0, 1.0), ("a", 2.0, 3.0)]),
        Err(SimError::DuplicateParameter {
            name: "a".to_owned()
        })
    );
    assert!(matches!(
        ParameterBounds::new(&[]),
        Err(SimError::InvalidCount {
            name: "parameters",
            ..
        })
    ));
}

#[test]
fn invalid_counts_and_values_are_errors() {
    let sample = |_: &mut ChaCha8Rng, i: usize| i;
    let run = |_: usize, p: &usize| Ok::<_, Infallible>(*p as f64);
    let count_name = |r: Result<_, SimError>| match r {
        Err(SimError::InvalidCount { name, value: 0, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        count_name(run_campaign(&options(0, 1, 1), sample, run).map(|_| ())),
        "runs"
    );
    assert_eq!(
        count_name(run_campaign(&options(3, 1, 0), sample, run).map(|_| ())),
        "threads"
    );
    assert_eq!(
        count_name(Histogram::new(&[1.0], 0).map(|_| ())),
        "histogram bins"
    );
    assert_eq!(
        count_name(Histogram::new(&[], 3).map(|_| ())),
        "histogram values"
    );
    assert_eq!(count_name(quantile(&[], 0.5).map(|_| ())), "values");

    let campaign = run_campaign(&options(4, 1, 1), sample, run).unwrap();
    // A campaign with no present value has no histogram.
    assert_eq!(
        count_name(campaign.histogram(|_| None, 3).map(|_| ())),
        "histogram values"
    );
    // A NaN metric is an error naming the run, not a missing value.
    assert_eq!(
        campaign
            .summarize(|r| Some(if *r == 2.0 { f64::NAN } else { *r }))
            .map(|_| ())
            .unwrap_err()
            .to_string(),
        SimError::NonFiniteValue {
            what: "value",
            index: 2,
            value: f64::NAN
        }
        .to_string()
    );
    assert!(matches!(
        Histogram::new(&[0.0, f64::INFINITY], 2),
        Err(SimError::NonFiniteValue { index: 1, .. })
    ));
    assert!(matches!(
        quantile(&[0.0, f64::NEG_INFINITY], 0.5),
        Err(SimError::NonFiniteValue { index: 1, .. })
    ));
    assert!(matches!(
        quantile(&[1.0], 1.5),
        Err(SimError::InvalidParameter {
            name: "quantile probability",
            ..
        })
    ));
}
