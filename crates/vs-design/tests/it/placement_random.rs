//! Property tests of pole placement on random systems, checked with eigenvalues recomputed by
//! nalgebra from `A − B K`, and the accuracy figures of a fixed random suite.
//!
//! Dimensions: pole placement with few inputs is intrinsically ill-conditioned (with random
//! data and poles in [−10, −0.5], scipy's single-input gains already miss their poles by 1e-4 at
//! n = 10), so the number of states is bounded by the number of inputs: n ≤ 6 for one input,
//! 10 for two, 16 for three, 20 for four. Even so some random requests cannot be met to the
//! default tolerance (1e-6) by any method; for those the right answer is a refusal
//! (`IllConditioned` or `PlacementInaccurate`), and the property is that a gain is never
//! returned without meeting its poles. The suite below counts the refusals.

use faer::Mat;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vs_design::controllability::RankOptions;
use vs_design::placement::{PlacementOptions, place_poles};
use vs_design::{Complex64, DesignError};

use crate::support::{
    accurate_closed_loop_eigenvalues, random_orthogonal, random_poles, relative_error,
    uniform_matrix,
};

/// Independent check: the code guarantees `accuracy ≤ 1e-6` from refined eigenvalues; the
/// test's own refined eigenvalues (`support::accurate_closed_loop_eigenvalues`, nalgebra) of
/// the same closed loop agree with them to rounding, so they are held to the tolerance plus a
/// margin of 1 %. (Plain double-precision eigenvalues would not do: at an eigenvector
/// condition of 1e7–1e10 they are off by more than the tolerance, for gains that meet it.)
const INDEPENDENT_TOLERANCE: f64 = 1.01e-6;

fn max_states(m: usize) -> usize {
    [0, 6, 10, 16, 20][m]
}

fn random_controllable(seed: u64, m: usize) -> (Mat<f64>, Mat<f64>, Vec<Complex64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = rng.random_range(m..=max_states(m));
    let a = uniform_matrix(&mut rng, n, n);
    let b = uniform_matrix(&mut rng, n, m);
    let poles = random_poles(&mut rng, n);
    (a, b, poles)
}

/// `Q [[A_c, A_12], [0, A_u]] Qᵀ`, `Q [B_c; 0]` with stable uncontrollable modes, which are
/// returned.
pub(crate) fn random_partially_controllable(
    seed: u64,
    m: usize,
) -> (Mat<f64>, Mat<f64>, Vec<Complex64>, Vec<Complex64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n_c = rng.random_range(m..=max_states(m).min(10));
    let n_u = rng.random_range(1..=4);
    let n = n_c + n_u;
    let mut at = uniform_matrix(&mut rng, n, n);
    let mut bt = uniform_matrix(&mut rng, n, m);
    for i in n_c..n {
        // Zero rows below the controllable block; A_u is filled in with the modes below.
        for j in 0..n {
            at[(i, j)] = 0.0;
        }
        for j in 0..m {
            bt[(i, j)] = 0.0;
        }
    }
    let modes = random_poles(&mut rng, n_u)
        .into_iter()
        .map(|p| Complex64::new(p.re * 0.3, p.im))
        .collect::<Vec<_>>();
    let mut k = n_c;
    let mut i = 0;
    while i < modes.len() {
        let p = modes[i];
        if p.im == 0.0 {
            at[(k, k)] = p.re;
            k += 1;
            i += 1;
        } else {
            at[(k, k)] = p.re;
            at[(k, k + 1)] = p.im;
            at[(k + 1, k)] = -p.im;
            at[(k + 1, k + 1)] = p.re;
            k += 2;
            i += 2;
        }
    }
    let q = random_orthogonal(&mut rng, n);
    let a = &q * &at * q.transpose();
    let b = &q * &bt;
    let poles = random_poles(&mut rng, n_c);
    (a, b, poles, modes)
}

/// A refusal for ill-conditioning or a missed tolerance is a correct outcome; anything else
/// fails the property.
fn accept_refusal(e: DesignError) -> Result<(), TestCaseError> {
    match e {
        DesignError::IllConditioned {
            condition, limit, ..
        } if condition > limit => Ok(()),
        DesignError::PlacementInaccurate {
            accuracy,
            tolerance,
            ..
        } if accuracy > tolerance => Ok(()),
        e => Err(TestCaseError::fail(format!("unexpected error {e}"))),
    }
}

fn config(cases: u32, seed: u64) -> Config {
    Config {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config(48, 0x5eed_0001))]
    #[test]
    fn controllable_systems_get_their_poles(seed in any::<u64>(), m in 1usize..=4) {
        let (a, b, poles) = random_controllable(seed, m);
        let p = match place_poles(a.as_ref(), b.as_ref(), &poles, &PlacementOptions::default()) {
            Ok(p) => p,
            Err(e) => return accept_refusal(e),
        };
        let ev = accurate_closed_loop_eigenvalues(a.as_ref(), b.as_ref(), p.gain());
        let err = relative_error(&ev, &poles);
        prop_assert!(err <= INDEPENDENT_TOLERANCE, "n = {}, m = {m}: error {err:e}", a.nrows());
        prop_assert!(p.uncontrollable_modes().is_empty());
    }
}

proptest! {
    #![proptest_config(config(32, 0x5eed_0002))]
    #[test]
    fn uncontrollable_modes_are_found_and_kept(seed in any::<u64>(), m in 1usize..=3) {
        let (a, b, poles, modes) = random_partially_controllable(seed, m);
        // The hiding similarity and the staircase leave "zero" blocks of up to ~2e-12 here, just
        // above the default rank threshold 10 n² ε ‖[A B]‖ ≈ 1.4e-12 (seen at n = 10): use a
        // threshold of 1e-9 relative, still far below the smallest true staircase entry (~1e-2).
        let options = PlacementOptions {
            rank: RankOptions { relative_tolerance: Some(1e-9), ..Default::default() },
            ..PlacementOptions::default()
        };
        let p = match place_poles(a.as_ref(), b.as_ref(), &poles, &options) {
            Ok(p) => p,
            Err(e) => return accept_refusal(e),
        };
        // The staircase recovers the hidden modes up to rounding amplified by the similarity.
        prop_assert!(relative_error(p.uncontrollable_modes(), &modes) < 1e-8);
        let mut all = poles.clone();
        all.extend_from_slice(&modes);
        let ev = accurate_closed_loop_eigenvalues(a.as_ref(), b.as_ref(), p.gain());
        prop_assert!(relative_error(&ev, &all) <= INDEPENDENT_TOLERANCE);
        // Requesting all n poles, the modes among them, gives the same spectrum.
        let q = match place_poles(a.as_ref(), b.as_ref(), &all, &options) {
            Ok(q) => q,
            Err(e) => return accept_refusal(e),
        };
        let ev = accurate_closed_loop_eigenvalues(a.as_ref(), b.as_ref(), q.gain());
        prop_assert!(relative_error(&ev, &all) <= INDEPENDENT_TOLERANCE);
    }
}

/// The accuracy figures of 200 seeded random controllable systems (50 per input count), printed
/// with `cargo test -p vs-design --test it placement_accuracy_suite -- --nocapture`.
#[test]
fn placement_accuracy_suite() {
    let mut errors = Vec::new();
    let mut refused = Vec::new();
    let mut conditions = Vec::new();
    for m in 1..=4 {
        for k in 0..50u64 {
            let (a, b, poles) = random_controllable(1000 * m as u64 + k, m);
            match place_poles(a.as_ref(), b.as_ref(), &poles, &PlacementOptions::default()) {
                Ok(p) => {
                    let ev = accurate_closed_loop_eigenvalues(a.as_ref(), b.as_ref(), p.gain());
                    errors.push(relative_error(&ev, &poles));
                    conditions.push(p.eigenvector_condition());
                }
                Err(
                    e @ (DesignError::IllConditioned { .. }
                    | DesignError::PlacementInaccurate { .. }),
                ) => {
                    refused.push((a.nrows(), m, e));
                }
                Err(e) => panic!("unexpected error {e}"),
            }
        }
    }
    errors.sort_by(f64::total_cmp);
    conditions.sort_by(f64::total_cmp);
    let median = errors[errors.len() / 2];
    let worst = errors[errors.len() - 1];
    println!(
        "placement suite: {} placed, {} refused; relative pole error median {median:.2e}, worst {worst:.2e}; eigenvector condition median {:.2e}, worst {:.2e}",
        errors.len(),
        refused.len(),
        conditions[conditions.len() / 2],
        conditions[conditions.len() - 1],
    );
    for (n, m, e) in &refused {
        println!("  refused n = {n}, m = {m}: {e}");
    }
    assert!(worst <= INDEPENDENT_TOLERANCE);
    // A refusal is allowed (it is the right answer for an ill-conditioned request), but the
    // dimensions above are chosen so that it is rare: at most 1 in 10.
    assert!(refused.len() <= 20, "{} refusals", refused.len());
}
