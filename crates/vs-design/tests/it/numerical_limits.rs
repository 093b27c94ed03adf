//! Numerical limits of pole placement and of the staircase rank decision, as stated in
//! `docs/numerical-limits.md`: ill-conditioned pairs (controllability-matrix condition up to
//! 1e36), near-repeated and repeated poles, and the default rank tolerance of the staircase.
//!
//! The reference for the closed-loop poles of a badly scaled pair is exact: the pairs below are
//! diagonal similarities `(S A0 S⁻¹, S B0)` with S a diagonal of powers of two, so
//! `S⁻¹ (A − B K) S` is formed without rounding and its eigenvalues (nalgebra) are those of the
//! closed loop the gain actually gives, computed on a well-scaled matrix.

use faer::{Mat, MatRef};
use nalgebra::DMatrix;
use vs_design::controllability::{RankOptions, controllability, kalman_decomposition};
use vs_design::placement::{Placement, PlacementMethod, PlacementOptions, place_poles};
use vs_design::{Complex64, DesignError};

use crate::placement_random::random_partially_controllable;
use crate::support::{
    accurate_closed_loop_eigenvalues, closed_loop, independent_eigenvalues, relative_error,
};

const METHODS: [PlacementMethod; 3] = [
    PlacementMethod::Ackermann,
    PlacementMethod::ControllerHessenberg,
    PlacementMethod::Robust,
];

fn options(method: PlacementMethod) -> PlacementOptions {
    PlacementOptions {
        method,
        ..PlacementOptions::default()
    }
}

/// −1, −2, …, −n.
fn ladder(n: usize) -> Vec<Complex64> {
    (1..=n).map(|k| Complex64::new(-(k as f64), 0.0)).collect()
}

/// The chain of integrators `ẋ_i = ε x_{i+1}`, `ẋ_n = u`: 𝒞 = [e_n, ε e_{n−1}, …, εⁿ⁻¹ e_1],
/// so `cond 𝒞 = ε^{−(n−1)}` exactly (for ε ≤ 1). With `ε = 2^{−k}` it is the diagonal
/// similarity `S J S⁻¹`, `S = diag(ε^{i})`, of the unit chain J.
fn chain(n: usize, k: i32) -> (Mat<f64>, Mat<f64>, Vec<f64>) {
    let eps = 2f64.powi(-k);
    let a = Mat::from_fn(n, n, |i, j| if j == i + 1 { eps } else { 0.0 });
    let b = Mat::from_fn(n, 1, |i, _| if i + 1 == n { 1.0 } else { 0.0 });
    // S⁻¹ A S = J with S = diag(ε^{−i}).
    let scales = (0..n).map(|i| eps.powi(-(i as i32))).collect();
    (a, b, scales)
}

/// A well-conditioned base pair (a companion matrix; inputs on the last `m` states) scaled by
/// `S = diag(1, s, s², …)`, `s = 2^{3k}`: the states span 3k(n−1) binary orders of magnitude.
fn widely_scaled(n: usize, m: usize, k: i32) -> (Mat<f64>, Mat<f64>, Vec<f64>) {
    let a0 = Mat::from_fn(n, n, |i, j| {
        if j == i + 1 {
            1.0
        } else if i + 1 == n {
            -((j + 1) as f64) / n as f64
        } else {
            0.0
        }
    });
    let b0 = Mat::from_fn(n, m, |i, j| if i + 1 + j == n { 1.0 } else { 0.0 });
    let s: Vec<f64> = (0..n).map(|i| 2f64.powi(3 * k * i as i32)).collect();
    let a = Mat::from_fn(n, n, |i, j| s[i] * a0[(i, j)] / s[j]);
    let b = Mat::from_fn(n, m, |i, j| s[i] * b0[(i, j)]);
    (a, b, s)
}

/// Eigenvalues of `S⁻¹ (A − B K) S` (S = diag(scales), powers of two: no rounding in the
/// scaling), as the accurate eigenvalues of the balanced pair `(S⁻¹ A S, S⁻¹ B)` under the gain
/// `K S` (`support::accurate_closed_loop_eigenvalues`, nalgebra).
fn balanced_closed_loop_eigenvalues(
    a: &Mat<f64>,
    b: &Mat<f64>,
    k: MatRef<'_, f64>,
    scales: &[f64],
) -> Vec<Complex64> {
    let n = a.nrows();
    let a_b = Mat::from_fn(n, n, |i, j| a[(i, j)] * scales[j] / scales[i]);
    let b_b = Mat::from_fn(n, b.ncols(), |i, j| b[(i, j)] / scales[i]);
    let k_b = Mat::from_fn(k.nrows(), n, |i, j| k[(i, j)] * scales[j]);
    accurate_closed_loop_eigenvalues(a_b.as_ref(), b_b.as_ref(), k_b.as_ref())
}

/// 2-norm condition number of the controllability matrix, by nalgebra's SVD.
fn controllability_condition(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    let (n, m) = (a.nrows(), b.ncols());
    let an = DMatrix::from_fn(n, n, |i, j| a[(i, j)]);
    let mut block = DMatrix::from_fn(n, m, |i, j| b[(i, j)]);
    let mut c = DMatrix::zeros(n, n * m);
    for k in 0..n {
        c.view_mut((0, k * m), (n, m)).copy_from(&block);
        block = &an * &block;
    }
    let s = c.singular_values();
    s.max() / s.min()
}

/// What one placement request gave.
#[derive(Debug)]
enum Outcome {
    /// Placed; the true relative pole error and the reported accuracy.
    Placed { error: f64, accuracy: f64 },
    /// `IllConditioned` on the controllability matrix (Ackermann's own rule).
    RefusedControllability,
    /// `IllConditioned` on an eigenvector matrix.
    RefusedEigenvectors,
    /// `PlacementInaccurate`.
    RefusedInaccurate,
}

/// Runs a placement and classifies it; any other error fails the test. The true error of a
/// placed gain comes from `reference`.
fn classify(
    result: Result<Placement, DesignError>,
    reference: impl Fn(&Placement) -> Vec<Complex64>,
    poles: &[Complex64],
) -> Outcome {
    match result {
        Ok(p) => Outcome::Placed {
            error: relative_error(&reference(&p), poles),
            accuracy: p.accuracy(),
        },
        Err(DesignError::IllConditioned {
            what,
            condition,
            limit,
        }) => {
            assert!(condition > limit, "{what}: {condition} ≤ {limit}");
            if what == "controllability matrix" {
                Outcome::RefusedControllability
            } else {
                Outcome::RefusedEigenvectors
            }
        }
        Err(DesignError::PlacementInaccurate {
            accuracy,
            tolerance,
            ..
        }) => {
            assert!(accuracy > tolerance);
            Outcome::RefusedInaccurate
        }
        Err(e) => panic!("unexpected error {e}"),
    }
}

/// The guarantee on a returned gain: its true pole error is within the tolerance (1e-6), and
/// the reported accuracy is not optimistic by more than a factor 4 (measured: at most 1.9, at
/// rounding-level accuracies, the reported figure being itself computed from eigenvalues).
fn check_placed(outcome: &Outcome, what: &str) {
    if let Outcome::Placed { error, accuracy } = *outcome {
        assert!(error <= 1e-6, "{what}: true error {error:e}");
        assert!(
            error <= 4.0 * accuracy + 1e-13,
            "{what}: true error {error:e}, reported {accuracy:e}"
        );
    }
}

/// Chains of integrators, n = 3…6, ε = 2⁻¹ … 2⁻²⁴ (cond 𝒞 from 8 to 1.3e36). Prints the table
/// of outcomes (`-- --nocapture`).
#[test]
fn chains_of_integrators_are_placed_accurately_or_refused() {
    // Per n: every method places for k ≤ all_placed, every method refuses for k ≥ all_refused
    // (measured; the onset lies in between and differs by method). Since the staircase works
    // on the balanced pair, the chain reaches placement at unit scale apart from what B's
    // scale leaves (before: (3, 15, 18), (4, 8, 11), (5, 5, 8), (6, 3, 5)); the refusals left
    // are the closed-loop eigenvector condition above its limit, and the robust method's
    // accuracy.
    let limits = [(3, 24, 25), (4, 13, 16), (5, 8, 10), (6, 4, 6)];
    for (n, all_placed, all_refused) in limits {
        let poles = ladder(n);
        // Success is monotone in the conditioning: a method that refused at some k refuses
        // at every larger k (the issue found the robust method's success non-monotone).
        let mut refused_before = [false; METHODS.len()];
        for k in 1..=24 {
            let (a, b, scales) = chain(n, k);
            let condition = 2f64.powi(k * (n as i32 - 1));
            let mut row = format!("n = {n}, cond 𝒞 = {condition:.1e}:");
            for (index, method) in METHODS.into_iter().enumerate() {
                let outcome = classify(
                    place_poles(a.as_ref(), b.as_ref(), &poles, &options(method)),
                    |p| balanced_closed_loop_eigenvalues(&a, &b, p.gain(), &scales),
                    &poles,
                );
                row += &format!(" {method:?} {outcome:?};");
                let what = format!("n = {n}, k = {k}, {method:?}");
                check_placed(&outcome, &what);
                let placed = matches!(outcome, Outcome::Placed { .. });
                assert!(
                    !(placed && refused_before[index]),
                    "{what}: placed after a refusal at better conditioning"
                );
                refused_before[index] |= !placed;
                if k <= all_placed {
                    assert!(matches!(outcome, Outcome::Placed { .. }), "{what}");
                }
                if k >= all_refused {
                    assert!(!matches!(outcome, Outcome::Placed { .. }), "{what}");
                }
            }
            println!("{row}");
        }
    }
}

/// For the chain the single-input gains are exact to rounding, and the check now sees it: the
/// reported accuracy (refined eigenvalues of the balanced closed loop) agrees with the exact
/// reference, and the requests the unbalanced check refused (cond 𝒞 from 6.7e7 to 1.7e10) are
/// placed under the default options.
#[test]
fn single_input_gains_on_the_chain_are_reported_as_accurate_as_they_are() {
    let poles = ladder(3);
    for k in 6..=17 {
        let (a, b, scales) = chain(3, k);
        for method in [
            PlacementMethod::Ackermann,
            PlacementMethod::ControllerHessenberg,
        ] {
            let p = place_poles(a.as_ref(), b.as_ref(), &poles, &options(method)).unwrap();
            let error = relative_error(
                &balanced_closed_loop_eigenvalues(&a, &b, p.gain(), &scales),
                &poles,
            );
            println!(
                "k = {k}, {method:?}: reported {:.1e}, true {error:.1e}, backward {:.1e}",
                p.accuracy(),
                p.backward_error()
            );
            assert!(error < 1e-14, "k = {k}, {method:?}: {error:e}");
            assert!(
                p.accuracy() < 1e-14,
                "k = {k}, {method:?}: {:e}",
                p.accuracy()
            );
            assert!(p.backward_error() < 1e-15);
        }
    }
}

/// Hilbert state matrices (b = ones), n = 2…8: cond 𝒞 from 7 to beyond 1e16.
#[test]
fn hilbert_state_matrices_are_placed_accurately_or_refused() {
    for n in 2..=8usize {
        let a = Mat::from_fn(n, n, |i, j| 1.0 / (i + j + 1) as f64);
        let b = Mat::from_fn(n, 1, |_, _| 1.0);
        let condition = controllability_condition(&a, &b);
        let poles = ladder(n);
        let mut row = format!("Hilbert n = {n}, cond 𝒞 = {condition:.1e}:");
        for method in METHODS {
            let outcome = classify(
                place_poles(a.as_ref(), b.as_ref(), &poles, &options(method)),
                |p| accurate_closed_loop_eigenvalues(a.as_ref(), b.as_ref(), p.gain()),
                &poles,
            );
            row += &format!(" {method:?} {outcome:?};");
            let what = format!("Hilbert n = {n}, {method:?}");
            check_placed(&outcome, &what);
            if method == PlacementMethod::Ackermann {
                // cond 𝒞 is 6e9 at n = 5 and 1.4e15 at n = 6: far from the limit either way.
                assert_eq!(
                    matches!(outcome, Outcome::RefusedControllability),
                    condition > 1e12,
                    "{what}"
                );
            }
            // Measured: placed up to n = 4 (cond 4.2e5), refused from n = 5 (cond 6.1e9).
            assert_eq!(matches!(outcome, Outcome::Placed { .. }), n <= 4, "{what}");
        }
        println!("{row}");
    }
}

/// Widely scaled states, one and two inputs, scale ratio s = 2^{3k} between neighbouring
/// states, up to s = 2²⁷ (the states span 81 binary orders of magnitude). Balancing before the
/// staircase undoes the scaling exactly, so every case is placed, to the accuracy of the
/// unscaled pair (before: from s = 2¹² the staircase saw the coupling 1/s as zero against
/// 10 n² ε ‖[A B]‖ and split off an uncontrollable mode at 0, refused as unstabilisable).
#[test]
fn widely_scaled_states_are_placed() {
    let n = 4;
    let poles = ladder(n);
    for m in [1usize, 2] {
        for k in 0..=9 {
            let (a, b, scales) = widely_scaled(n, m, k);
            let result = place_poles(
                a.as_ref(),
                b.as_ref(),
                &poles,
                &options(PlacementMethod::Robust),
            );
            let what = format!("m = {m}, s = 2^{}", 3 * k);
            let report = controllability(a.as_ref(), b.as_ref(), &RankOptions::default()).unwrap();
            assert_eq!(report.rank, n, "{what}");
            let outcome = classify(
                result,
                |p| balanced_closed_loop_eigenvalues(&a, &b, p.gain(), &scales),
                &poles,
            );
            println!("{what}: {outcome:?}");
            check_placed(&outcome, &what);
            assert!(
                matches!(outcome, Outcome::Placed { error, .. } if error < 1e-12),
                "{what}"
            );
        }
    }
}

/// A lightly damped 4-state pair with its input(s) on states 2 (and 4).
fn oscillators(m: usize) -> (Mat<f64>, Mat<f64>) {
    let a = vs_design::dense::from_rows(
        "A",
        &[
            &[0.0, 1.0, 0.0, 0.0],
            &[-2.0, -0.5, 1.0, 0.0],
            &[0.0, 0.0, 0.0, 1.0],
            &[1.0, 0.0, -3.0, -0.2],
        ],
    )
    .unwrap();
    let b = Mat::from_fn(4, m, |i, j| {
        if (j == 0 && i == 1) || (j == 1 && i == 3) {
            1.0
        } else {
            0.0
        }
    });
    (a, b)
}

/// `copies` poles −2, −2 − δ, −2 − 2δ, …, the rest −6, −7, ….
fn cluster(copies: usize, delta: f64) -> Vec<Complex64> {
    let mut poles: Vec<Complex64> = (0..copies)
        .map(|c| Complex64::new(-2.0 - c as f64 * delta, 0.0))
        .collect();
    while poles.len() < 4 {
        poles.push(Complex64::new(-4.0 - poles.len() as f64, 0.0));
    }
    poles
}

/// Places with the robust method and returns the placement, its independent pole error and
/// the first-order bound `4 n ε κ(V) ‖A − B K‖_F` (a backward error of the eigenvalue solver,
/// n ε ‖A − B K‖, amplified by the eigenvector condition κ(V), Bauer–Fike).
fn place_cluster(
    m: usize,
    copies: usize,
    delta: f64,
) -> Result<(Placement, f64, f64), DesignError> {
    let (a, b) = oscillators(m);
    let poles = cluster(copies, delta);
    let p = place_poles(
        a.as_ref(),
        b.as_ref(),
        &poles,
        &options(PlacementMethod::Robust),
    )?;
    let cl = closed_loop(a.as_ref(), b.as_ref(), p.gain());
    let error = relative_error(&independent_eigenvalues(cl.as_ref()), &poles);
    let bound = 4.0 * 4.0 * f64::EPSILON * p.eigenvector_condition() * cl.norm_l2();
    Ok((p, error, bound))
}

#[test]
fn near_repeated_poles_lose_accuracy_as_the_inverse_separation() {
    // One input: a pair δ apart makes the closed loop nearly defective, κ(V) ∝ 1/δ.
    let mut conditions = Vec::new();
    for delta in [1e-3, 1e-6] {
        let (p, error, bound) = place_cluster(1, 2, delta).unwrap();
        println!(
            "m = 1, pair δ = {delta:e}: error {error:.1e}, κ(V) {:.1e}, bound {bound:.1e}",
            p.eigenvector_condition()
        );
        assert!(
            error <= bound && error <= 1e-6,
            "δ = {delta}: {error:e} > {bound:e}"
        );
        conditions.push(p.eigenvector_condition());
    }
    let growth = conditions[1] / conditions[0];
    assert!(
        (1e2..=1e4).contains(&growth),
        "κ(V) grew by {growth:e} for δ 1e-3 → 1e-6"
    );
    // A triple cluster with one input: κ(V) ∝ 1/δ²; placed at δ = 1e-3, refused at 1e-6.
    let (p, error, bound) = place_cluster(1, 3, 1e-3).unwrap();
    println!(
        "m = 1, triple δ = 1e-3: error {error:.1e}, κ(V) {:.1e}, bound {bound:.1e}",
        p.eigenvector_condition()
    );
    assert!(error <= bound && p.eigenvector_condition() > 1e7);
    assert!(matches!(
        place_cluster(1, 3, 1e-6),
        Err(DesignError::IllConditioned { .. } | DesignError::PlacementInaccurate { .. })
    ));
    // Poles closer than MULTIPLICITY_TOLERANCE (1e-8 relative) count as repeated.
    assert!(matches!(
        place_cluster(1, 2, 1e-9),
        Err(DesignError::PoleMultiplicity {
            multiplicity: 2,
            rank_b: 1,
            ..
        })
    ));
    // The count is transitive: −2, −2 − 2e-8, −2 − 4e-8 is three copies (each pole has a
    // neighbour within 1e-8 · |λ|, and all three lie within 4e-8).
    assert!(matches!(
        place_cluster(1, 3, 2e-8),
        Err(DesignError::PoleMultiplicity {
            multiplicity: 3,
            rank_b: 1,
            ..
        })
    ));
}

#[test]
fn repeated_poles_up_to_rank_b_are_exact_and_beyond_are_refused() {
    // Two inputs: a pole pair at any separation, including exactly repeated, gets two
    // independent eigenvectors (κ(V) ≈ 6 measured) and is met to rounding.
    for delta in [1e-3, 1e-6, 1e-9, 0.0] {
        let (p, error, _) = place_cluster(2, 2, delta).unwrap();
        println!(
            "m = 2, pair δ = {delta:e}: error {error:.1e}, κ(V) {:.1e}",
            p.eigenvector_condition()
        );
        assert!(p.eigenvector_condition() < 100.0, "δ = {delta}");
        assert!(error < 1e-12, "δ = {delta}: {error:e}");
    }
    // Three copies with two inputs behave like a pair with one input.
    for delta in [1e-3, 1e-6] {
        let (p, error, bound) = place_cluster(2, 3, delta).unwrap();
        println!(
            "m = 2, triple δ = {delta:e}: error {error:.1e}, κ(V) {:.1e}, bound {bound:.1e}",
            p.eigenvector_condition()
        );
        assert!(error <= bound && error <= 1e-6, "δ = {delta}: {error:e}");
    }
    for delta in [1e-9, 0.0] {
        assert!(matches!(
            place_cluster(2, 3, delta),
            Err(DesignError::PoleMultiplicity {
                multiplicity: 3,
                rank_b: 2,
                ..
            })
        ));
    }
    assert!(matches!(
        place_cluster(1, 2, 0.0),
        Err(DesignError::PoleMultiplicity {
            multiplicity: 2,
            rank_b: 1,
            ..
        })
    ));
}

/// The default rank rule against hidden uncontrollable modes (`Q [[A_c, A_12], [0, A_u]] Qᵀ`
/// formed in floating point, the property-test generator), over 9000 seeded cases with 1, 2
/// and 3 inputs. The staircase alone, at the fixed default tolerance `10 n² ε ‖[A B]‖_F`, keeps
/// a hidden mode in some of them (the rounding of the similarity, ~1e-15 relative, comes out
/// of the staircase amplified to up to ~5e-11); the default rule confirms such a cut with the
/// PBH test and splits every case right. It never loses a controllable mode either.
#[test]
fn default_rank_rule_splits_hidden_modes_right() {
    let (mut fixed_misses, mut rule_misses, mut lost) = (0, 0, 0);
    let (mut worst_hidden, mut best_controllable) = (0.0_f64, f64::INFINITY);
    for m in 1..=3 {
        for seed in 0..3000u64 {
            let (a, b, _, modes) = random_partially_controllable(seed, m);
            let n = a.nrows();
            let n_c = n - modes.len();
            let fixed = kalman_decomposition(
                a.as_ref(),
                b.as_ref(),
                &RankOptions {
                    relative_tolerance: Some(10.0 * (n * n) as f64 * f64::EPSILON),
                    ..Default::default()
                },
            )
            .unwrap();
            if fixed.n_controllable() != n_c {
                fixed_misses += 1;
            }
            let report = controllability(a.as_ref(), b.as_ref(), &RankOptions::default()).unwrap();
            if report.rank > n_c {
                rule_misses += 1;
            } else if report.rank < n_c {
                lost += 1;
            }
            if m == 1 && seed < 300 {
                let scale = a.norm_l2().hypot(b.norm_l2());
                for test in &report.pbh {
                    let hidden = modes.iter().any(|l| (l - test.eigenvalue).norm() < 1e-6);
                    let relative = test.smallest_singular_value / scale;
                    if hidden {
                        worst_hidden = worst_hidden.max(relative);
                    } else {
                        best_controllable = best_controllable.min(relative);
                    }
                }
            }
        }
    }
    println!(
        "9000 cases: fixed default tolerance missed {fixed_misses}; default rule: {rule_misses} \
         hidden modes kept, {lost} controllable modes lost; PBH σ_min/‖[A B]‖ (300 single-input \
         seeds): hidden ≤ {worst_hidden:.1e}, controllable ≥ {best_controllable:.1e}"
    );
    // The fixed tolerance misses a few per cent (measured: 282 of 9000 before balancing).
    assert!(fixed_misses > 0, "{fixed_misses}");
    assert_eq!((rule_misses, lost), (0, 0));
    assert!(worst_hidden < 1e-12 && best_controllable > 1e-7);
}

/// Why a fixed threshold is not the rule: no tolerance relative to ‖[A B]‖ separates the
/// amplified rounding of hidden modes from a genuinely weak coupling. The misses above need a
/// relative tolerance of up to ~1e-11 to be split by the staircase alone, while an exact,
/// controllable pair with a coupling of 2⁻⁴⁰ ≈ 9.1e-13 that no diagonal scaling removes
/// (`diag(−1, −2)` driven through `[1, 2⁻⁴⁰]`) is declared uncontrollable by any such
/// tolerance. The default rule keeps it controllable, and keeps exact chains of integrators
/// with couplings down to 2⁻⁶⁰ controllable (balancing brings them to unit scale).
#[test]
fn default_rank_rule_keeps_weak_couplings() {
    let split = |a: &Mat<f64>, b: &Mat<f64>, t: Option<f64>| {
        kalman_decomposition(
            a.as_ref(),
            b.as_ref(),
            &RankOptions {
                relative_tolerance: t,
                ..Default::default()
            },
        )
        .unwrap()
        .n_controllable()
    };
    // The largest relative tolerance any miss among the seeded cases needs.
    let mut needed = 0.0_f64;
    for seed in 0..300u64 {
        let (a, b, _, modes) = random_partially_controllable(seed, 1);
        let n_c = a.nrows() - modes.len();
        if split(
            &a,
            &b,
            Some(10.0 * (a.nrows() as f64).powi(2) * f64::EPSILON),
        ) == n_c
        {
            continue;
        }
        // Bisection (in log scale) for the smallest tolerance that gives the right split.
        let (mut lo, mut hi) = (1e-16_f64, 1e-6_f64);
        assert_eq!(split(&a, &b, Some(hi)), n_c, "seed {seed}");
        for _ in 0..40 {
            let mid = (lo * hi).sqrt();
            if split(&a, &b, Some(mid)) == n_c {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        needed = needed.max(hi);
    }
    let coupling = 2f64.powi(-40);
    let a = Mat::from_fn(2, 2, |i, j| if i == j { -((i + 1) as f64) } else { 0.0 });
    let b = Mat::from_fn(2, 1, |i, _| if i == 0 { 1.0 } else { coupling });
    let scale = a.norm_l2().hypot(b.norm_l2());
    println!(
        "largest tolerance a miss needs: {needed:.2e}; weak coupling / ‖[A B]‖ {:.2e}",
        coupling / scale
    );
    assert!(needed > 4.0 * coupling / scale, "{needed:e}");
    assert!(split(&a, &b, Some(needed)) < 2);
    assert_eq!(split(&a, &b, None), 2);
    for n in 3..=6 {
        for k in [20, 40, 60] {
            let (a, b, _) = chain(n, k);
            assert_eq!(split(&a, &b, None), n, "chain n = {n}, coupling 2^-{k}");
        }
    }
}

/// A controllable pair with one state in very different units (the cart-pole with A[0, 1]
/// scaled): balancing before the rank decisions keeps it controllable at any scale up to
/// 1e300 and even f64::MAX, where the staircase on the raw data called a mode uncontrollable
/// (from 1e200 the controllability matrix's SVD did not even converge) and placement refused
/// "not stabilisable: uncontrollable mode 4.43"; placement is now accurate to ~1e-13 at every
/// scale up to 1e300. A pair whose norm stays unrepresentable after balancing is an overflow.
#[test]
fn badly_scaled_controllable_pairs_are_controllable() {
    let (cart, bob, length, gravity) = (1.0_f64, 0.1_f64, 0.5_f64, 9.81_f64);
    let pair = |big: f64| {
        let a = Mat::from_fn(4, 4, |i, j| match (i, j) {
            (0, 1) => big,
            (1, 2) => -bob * gravity / cart,
            (2, 3) => 1.0,
            (3, 2) => (cart + bob) * gravity / (cart * length),
            _ => 0.0,
        });
        let b = Mat::from_fn(4, 1, |i, _| match i {
            1 => 1.0 / cart,
            3 => -1.0 / (cart * length),
            _ => 0.0,
        });
        (a, b)
    };
    for big in [1.0, 1e8, 1e50, 1e200, 1e300] {
        let (a, b) = pair(big);
        let report = controllability(a.as_ref(), b.as_ref(), &RankOptions::default()).unwrap();
        assert!(report.is_controllable(), "A[0, 1] = {big:e}: {report:?}");
        let poles = [-1.0, -2.0, -3.0, -4.0];
        let placed = place_poles(a.as_ref(), b.as_ref(), &poles, &PlacementOptions::default());
        println!(
            "A[0, 1] = {big:e}: placement {:?}",
            placed.as_ref().map(Placement::accuracy)
        );
    }
    // Even f64::MAX is answered: balancing takes it down by 2¹⁰⁰⁰ before any norm is formed.
    let (a, b) = pair(f64::MAX);
    let report = controllability(a.as_ref(), b.as_ref(), &RankOptions::default()).unwrap();
    assert!(report.is_controllable());
    // A pair whose balanced norm still overflows is refused as an overflow, not as
    // uncontrollable: every entry of A at f64::MAX.
    let full = Mat::from_fn(4, 4, |_, _| f64::MAX);
    assert!(matches!(
        controllability(full.as_ref(), b.as_ref(), &RankOptions::default()),
        Err(DesignError::Overflow { .. })
    ));
}
