//! The other set-ups: RK4 and backlash variants of the loop, the seeded campaign, and the
//! design benchmarks' random problems.

use vs_benches::campaign::{run_campaign, run_one, uniform_symmetric};
use vs_benches::loops::{paper_a_backlash_loop, paper_a_rk4_loop, paper_a_zoh_loop};
use vs_benches::systems::placement_options;
use vs_benches::systems::{random_pair, shifted_poles};
use vs_design::dense::{eigenvalues, relative_spectrum_distance};
use vs_design::placement::place_poles;
use vs_sim::SimError;

#[test]
fn rk4_and_backlash_loops_follow_the_exact_loop() {
    let zoh = paper_a_zoh_loop().unwrap().run_without_trace(2.0).unwrap();
    let rk4 = paper_a_rk4_loop().unwrap().run_without_trace(2.0).unwrap();
    let backlash = paper_a_backlash_loop()
        .unwrap()
        .run_without_trace(2.0)
        .unwrap();
    // The model is linear and smooth: RK4 at h·|λ_max| ≈ 0.67 is accurate to ~1e-4 of the
    // exact discretisation over 2 s (global error O(h⁴) with the fastest mode's constant).
    for i in 0..5 {
        let d = (zoh.model_state()[i] - rk4.model_state()[i]).abs();
        assert!(d < 1e-4, "x_m{} differs by {d}", i + 1);
    }
    // All three loops keep the speed error inside the sliding regime (|e2| < 1e-2).
    for end in [&zoh, &rk4, &backlash] {
        assert!((end.model_state()[1] - end.plant_state()[1]).abs() < 1e-2);
    }
}

#[test]
fn campaign_is_reproducible_and_thread_count_free() {
    let base = paper_a_zoh_loop().unwrap();
    let one = run_campaign(&base, 6, 3, 1).unwrap();
    let two = run_campaign(&base, 6, 3, 2).unwrap();
    assert_eq!(one, two);
    let worst = (3..9)
        .map(|s| run_one(&base, s).unwrap().abs())
        .fold(0.0, f64::max);
    assert_eq!(one, worst);
    assert!(matches!(
        run_campaign(&base, 6, 3, 0),
        Err(SimError::InvalidParameter {
            name: "threads",
            ..
        })
    ));
    // The draws cover [−1, 1): the mean of 10,000 draws is 0 within 4 standard errors
    // (σ = 1/√3, so 4 σ/√n ≈ 0.023).
    let mean = (0..10_000).map(uniform_symmetric).sum::<f64>() / 10_000.0;
    assert!(mean.abs() < 0.023);
}

#[test]
fn design_benchmark_problems_are_placed_accurately() {
    for (n, m) in [
        (5, 1),
        (10, 1),
        (20, 1),
        (10, 2),
        (10, 4),
        (20, 2),
        (20, 4),
        (50, 2),
        (50, 4),
    ] {
        let (a, b) = random_pair(n, m, 2024);
        let poles = shifted_poles(&a, 1.0).unwrap();
        let p = place_poles(a.as_ref(), b.as_ref(), &poles, &placement_options(m))
            .unwrap_or_else(|e| panic!("n={n} m={m}: {e}"));
        // Recompute eig(A − B K) here and compare with the request.
        let closed = &a - &b * p.gain();
        let achieved = eigenvalues(closed.as_ref()).unwrap();
        let distance = relative_spectrum_distance(&achieved, &poles);
        assert!(distance < 1e-6, "n={n} m={m}: {distance}");
        eprintln!(
            "n={n} m={m}: accuracy {:.2e}, recomputed {distance:.2e}",
            p.accuracy()
        );
    }
}
