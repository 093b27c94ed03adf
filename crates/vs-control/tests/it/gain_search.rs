//! The influence-optimal observer gain on a third-order plant that is not the papers': the
//! search's objective against an independent quadrature (nalgebra's matrix exponential at
//! every node, composite Simpson, on a fixed fine grid), the optimum checked as a minimum
//! (no neighbour better; on this plant both optima are the kinks theory predicts, where
//! B_y(L) = 0 or B_u(L) = 0), A(L) Hurwitz, and the refusals.

use faer::Mat;
use nalgebra::{Matrix2, Vector2};
use vs_control::ControlError;
use vs_control::output_zeroing::{
    ForcedTerm, GainSearchOptions, InfluenceObjective, OutputCoordinates, ReducedOrderObserver,
    influence_objective, influence_optimal_gain, search_objective,
};
use vs_design::dense::from_rows;
use vs_design::placement::PlacementOptions;
use vs_design::{Complex64, StateSpace};

/// ẋ = A x + B u, y = x3, in output coordinates already (N = [I 0]): A11 is 2×2, m = 1.
/// CB = 1; the zero dynamics A11 − B1 A21 = [[−1.4, 0.7], [0.2, −2.1]] are stable.
fn coordinates() -> OutputCoordinates {
    let sys = StateSpace::strictly_proper(
        from_rows(
            "A",
            &[&[-1.0, 0.5, 1.0], &[0.0, -2.0, 0.5], &[1.0, -0.5, -0.3]],
        )
        .unwrap(),
        from_rows("B", &[&[0.4], &[-0.2], &[1.0]]).unwrap(),
        from_rows("C", &[&[0.0, 0.0, 1.0]]).unwrap(),
    )
    .unwrap();
    let n = from_rows("N", &[&[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0]]).unwrap();
    OutputCoordinates::with_complement(&sys, n.as_ref()).unwrap()
}

const W_Y: [f64; 1] = [0.05];
const W_U: [f64; 1] = [0.2];

/// J(L) = w_y ∫|A21 e^{A(L)t} B_y(L)| dt + w_u ∫|A21 e^{A(L)t} B_u(L)| dt by composite
/// Simpson on [0, 60] s with 120 000 intervals, e^{A t} from nalgebra at every node
/// (independent of the toolkit's stepping and of its exponential). +∞ if A(L) is not
/// Hurwitz.
fn reference_objective(coords: &OutputCoordinates, l: Vector2<f64>, w: (f64, f64)) -> f64 {
    let m2 = |m: faer::MatRef<'_, f64>| Matrix2::from_fn(|i, j| m[(i, j)]);
    let v2 = |m: faer::MatRef<'_, f64>| Vector2::new(m[(0, 0)], m[(1, 0)]);
    let a11 = m2(coords.a11());
    let a12 = v2(coords.a12());
    let a21 = Vector2::new(coords.a21()[(0, 0)], coords.a21()[(0, 1)]);
    let a22 = coords.a22()[(0, 0)];
    let b1 = v2(coords.b1());
    let b2 = coords.b2()[(0, 0)];
    let a_l = a11 + l * a21.transpose();
    if a_l.complex_eigenvalues().iter().any(|z| z.re >= 0.0) {
        return f64::INFINITY;
    }
    let b_y = a12 + l * a22 - a_l * l;
    let b_u = b1 + l * b2;
    let (horizon, intervals) = (60.0, 120_000);
    let h = horizon / intervals as f64;
    let mut total = 0.0;
    for s in 0..=intervals {
        let weight = if s == 0 || s == intervals {
            1.0
        } else if s % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let e = (a_l * (s as f64 * h)).exp();
        let hy = a21.dot(&(e * b_y)).abs();
        let hu = a21.dot(&(e * b_u)).abs();
        total += weight * (w.0 * hy + w.1 * hu);
    }
    total * h / 3.0
}

/// Searches from the placed gain with weights `(w_y, w_u)` and checks the optimum against
/// the independent objective; returns (L*, J*).
fn search_and_check(w: (f64, f64)) -> (Vector2<f64>, f64) {
    let coords = coordinates();
    let placed = ReducedOrderObserver::by_placement(
        &coords,
        &[Complex64::new(-1.0, 0.0), Complex64::new(-2.0, 0.0)],
        &PlacementOptions::default(),
    )
    .unwrap();
    let best = influence_optimal_gain(
        &coords,
        placed.gain(),
        &[w.0],
        &[w.1],
        &GainSearchOptions::default(),
    )
    .unwrap();
    assert!(best.converged, "{best:?}");
    // Stabilising: recomputed from the matrix, not from the search.
    let a_l = coords.a11() + best.observer.gain() * coords.a21();
    for z in vs_design::dense::eigenvalues(a_l.as_ref()).unwrap() {
        assert!(z.re < 0.0, "{z}");
    }
    let l = Vector2::new(best.observer.gain()[(0, 0)], best.observer.gain()[(1, 0)]);
    let j_star = reference_objective(&coords, l, w);
    let j_placed = reference_objective(
        &coords,
        Vector2::new(placed.gain()[(0, 0)], placed.gain()[(1, 0)]),
        w,
    );
    // The toolkit's trapezoid (200 steps per time constant) against Simpson on a far finer
    // grid: relative 1e-4 covers the trapezoid's ≈ 1e-5 and the kinks of |·|.
    assert!(
        (best.objective - j_star).abs() <= 1e-4 * j_star,
        "{} vs {j_star}",
        best.objective
    );
    assert!(
        (best.start_objective - j_placed).abs() <= 1e-4 * j_placed,
        "{} vs {j_placed}",
        best.start_objective
    );
    assert!(j_star < j_placed, "{j_star} vs placed {j_placed}");
    let j_eval = influence_objective(&best.observer, &[w.0], &[w.1]).unwrap();
    assert!((j_eval - best.objective).abs() <= 1e-12 * best.objective);
    // A minimum: no neighbour at ±δ along the axes and the diagonals is better (beyond the
    // reference's own rounding, 1e-9 relative).
    for d in directions() {
        for sign in [1.0, -1.0] {
            let near = reference_objective(&coords, l + d * (sign * DELTA), w);
            assert!(near >= j_star * (1.0 - 1e-9), "{d:?}: {near} < {j_star}");
        }
    }
    (l, j_star)
}

const DELTA: f64 = 1e-3;

fn directions() -> [Vector2<f64>; 4] {
    [
        Vector2::new(1.0, 0.0),
        Vector2::new(0.0, 1.0),
        Vector2::new(1.0, 1.0) / 2f64.sqrt(),
        Vector2::new(1.0, -1.0) / 2f64.sqrt(),
    ]
}

#[test]
fn sensor_weighted_optimum_is_where_b_y_vanishes() {
    // Sensor weight only: B_y(L) = A12 + L A22 − A(L) L is two quadratic equations in the two
    // entries of L; on this plant they have a stabilising real root, where G_y = 0 and J
    // attains its least possible value 0 (a kink, not a stationary point). The search must
    // find it: J* ≈ 0 by the independent quadrature, B_y(L*) ≈ 0 from the matrices.
    let w = (0.05, 0.0);
    let (l, j_star) = search_and_check_at_zero(w);
    let coords = coordinates();
    let gain = Mat::from_fn(2, 1, |i, _| l[i]);
    let obs = ReducedOrderObserver::with_gain(&coords, gain.as_ref()).unwrap();
    let b_y = obs.b_y();
    assert!(
        b_y[(0, 0)].abs() < 1e-6 && b_y[(1, 0)].abs() < 1e-6,
        "{b_y:?}"
    );
    assert!(j_star < 1e-6, "{j_star}");
    for d in directions() {
        for sign in [1.0, -1.0] {
            let near = reference_objective(&coords, l + d * (sign * DELTA), w);
            assert!(near > j_star, "{d:?} {sign}: {near} vs {j_star}");
        }
    }
}

/// As `search_and_check` for an optimum whose value is ≈ 0 (no relative comparison).
fn search_and_check_at_zero(w: (f64, f64)) -> (Vector2<f64>, f64) {
    let coords = coordinates();
    let placed = ReducedOrderObserver::by_placement(
        &coords,
        &[Complex64::new(-1.0, 0.0), Complex64::new(-2.0, 0.0)],
        &PlacementOptions::default(),
    )
    .unwrap();
    let best = influence_optimal_gain(
        &coords,
        placed.gain(),
        &[w.0],
        &[w.1],
        &GainSearchOptions::default(),
    )
    .unwrap();
    let a_l = coords.a11() + best.observer.gain() * coords.a21();
    for z in vs_design::dense::eigenvalues(a_l.as_ref()).unwrap() {
        assert!(z.re < 0.0, "{z}");
    }
    let l = Vector2::new(best.observer.gain()[(0, 0)], best.observer.gain()[(1, 0)]);
    let j_star = reference_objective(&coords, l, w);
    assert!(
        (best.objective - j_star).abs() < 1e-6,
        "{} vs {j_star}",
        best.objective
    );
    (l, j_star)
}

#[test]
fn with_actuator_weight_the_optimum_is_the_kink_where_b_u_vanishes() {
    // Theory (derivation, section 11): B_u(L) = B1 + L B2 = 0 at L = −B1/B2 = [−0.4, 0.2],
    // where A(L) is the zero-dynamics matrix (Hurwitz), and the actuator term w_u G_u has a
    // V-shaped minimum 0 there; with this weight it wins over the smooth sensor term. The
    // optimum is not a stationary point but a kink: every one-sided directional derivative
    // is positive (checked as no better neighbour in `search_and_check`, and here bounded
    // away from zero).
    let w = (W_Y[0], W_U[0]);
    let (l, j_star) = search_and_check(w);
    assert!((l - Vector2::new(-0.4, 0.2)).norm() < 1e-6, "{l:?}");
    let coords = coordinates();
    for d in directions() {
        for sign in [1.0, -1.0] {
            let near = reference_objective(&coords, l + d * (sign * DELTA), w);
            assert!(
                (near - j_star) / DELTA > 1e-3,
                "{d:?} {sign}: {near} vs {j_star}"
            );
        }
    }
}

#[test]
fn the_gain_search_refuses_bad_input() {
    let coords = coordinates();
    let start = Mat::<f64>::zeros(2, 1);
    let opts = GainSearchOptions::default();
    let run = |w_y: &[f64], w_u: &[f64], o: &GainSearchOptions| {
        influence_optimal_gain(&coords, start.as_ref(), w_y, w_u, o)
    };
    assert!(matches!(
        run(&[0.1, 0.1], &W_U, &opts),
        Err(ControlError::ChannelCountMismatch {
            what: "sensor influence weights",
            ..
        })
    ));
    assert!(matches!(
        run(&W_Y, &[-1.0], &opts),
        Err(ControlError::InvalidParameter {
            name: "influence weight",
            ..
        })
    ));
    assert!(matches!(
        run(&[0.0], &[0.0], &opts),
        Err(ControlError::InvalidParameter { .. })
    ));
    for bad in [
        GainSearchOptions {
            initial_step: 0.0,
            ..GainSearchOptions::default()
        },
        GainSearchOptions {
            gain_bound: f64::NAN,
            ..GainSearchOptions::default()
        },
        GainSearchOptions {
            tolerance: -1.0,
            ..GainSearchOptions::default()
        },
        GainSearchOptions {
            max_evaluations: 2,
            ..GainSearchOptions::default()
        },
    ] {
        assert!(matches!(
            run(&W_Y, &W_U, &bad),
            Err(ControlError::InvalidParameter { .. })
        ));
    }
    // A start beyond the bound, and an unstable start (A11 + L A21 not Hurwitz).
    let far = from_rows("L", &[&[5.0], &[0.0]]).unwrap();
    let tight = GainSearchOptions {
        gain_bound: 1.0,
        ..GainSearchOptions::default()
    };
    assert!(matches!(
        influence_optimal_gain(&coords, far.as_ref(), &W_Y, &W_U, &tight),
        Err(ControlError::InvalidParameter { .. })
    ));
    let unstable = from_rows("L", &[&[10.0], &[0.0]]).unwrap();
    assert!(matches!(
        influence_optimal_gain(&coords, unstable.as_ref(), &W_Y, &W_U, &opts),
        Err(ControlError::InvalidParameter { name, .. }) if name.starts_with("L (")
    ));
    assert!(matches!(
        influence_objective(
            &ReducedOrderObserver::with_gain(&coords, start.as_ref()).unwrap(),
            &W_Y,
            &[]
        ),
        Err(ControlError::ChannelCountMismatch { .. })
    ));
}

/// `J_Ξ(L) = sup_t Ξ(t)` for m = 1, independently: nalgebra's exponential at every node of
/// a fixed grid of 1 ms over 60 s, the forced integral by the composite trapezoid on that
/// grid, Λ and ε0 from the matrices. +∞ if A(L) is not Hurwitz.
fn reference_bound_peak(
    coords: &OutputCoordinates,
    l: Vector2<f64>,
    w: (f64, f64),
    r0: f64,
    accumulated: bool,
) -> f64 {
    let m2 = |m: faer::MatRef<'_, f64>| Matrix2::from_fn(|i, j| m[(i, j)]);
    let v2 = |m: faer::MatRef<'_, f64>| Vector2::new(m[(0, 0)], m[(1, 0)]);
    let a11 = m2(coords.a11());
    let a12 = v2(coords.a12());
    let a21 = Vector2::new(coords.a21()[(0, 0)], coords.a21()[(0, 1)]);
    let a22 = coords.a22()[(0, 0)];
    let b1 = v2(coords.b1());
    let b2 = coords.b2()[(0, 0)];
    let a_l = a11 + l * a21.transpose();
    if a_l.complex_eigenvalues().iter().any(|z| z.re >= 0.0) {
        return f64::INFINITY;
    }
    let b_y = a12 + l * a22 - a_l * l;
    let b_u = b1 + l * b2;
    let eps0 = r0 + l.norm() * w.0;
    let direct = (a22 - a21.dot(&l)).abs() * w.0;
    let (horizon, intervals) = (60.0, 60_000);
    let h = horizon / intervals as f64;
    let (mut integral, mut last, mut peak) = (0.0, 0.0, 0.0_f64);
    for s in 0..=intervals {
        let e = (a_l * (s as f64 * h)).exp();
        let row = e.transpose() * a21;
        let f = w.0 * row.dot(&b_y).abs() + w.1 * row.dot(&b_u).abs();
        if s > 0 {
            integral += 0.5 * h * (last + f);
        }
        last = f;
        let transient = eps0 * row.norm();
        peak = peak.max(if accumulated {
            transient + integral
        } else {
            transient
        });
    }
    if accumulated {
        peak + direct
    } else {
        peak + integral + direct
    }
}

const R0: f64 = 0.5;

fn bound_objective(accumulated: bool) -> InfluenceObjective {
    InfluenceObjective::BoundPeak {
        initial_state_bound: R0,
        forced: if accumulated {
            ForcedTerm::Accumulated
        } else {
            ForcedTerm::Constant
        },
    }
}

#[test]
fn the_bound_objective_matches_an_independent_quadrature() {
    let coords = coordinates();
    let w = (W_Y[0], W_U[0]);
    for l in [
        Vector2::new(0.0, 0.0),
        Vector2::new(-0.4, 0.2),
        Vector2::new(-2.0, 1.5),
        Vector2::new(0.5, -0.2),
    ] {
        let gain = Mat::from_fn(2, 1, |i, _| l[i]);
        let obs = ReducedOrderObserver::with_gain(&coords, gain.as_ref()).unwrap();
        for accumulated in [false, true] {
            let ours =
                search_objective(&coords, &obs, &W_Y, &W_U, &bound_objective(accumulated)).unwrap();
            let theirs = reference_bound_peak(&coords, l, w, R0, accumulated);
            // The toolkit's trapezoid (200 steps per time constant) and its grid's supremum
            // against a 1 ms grid: 1e-4 relative covers both.
            assert!(
                (ours - theirs).abs() <= 1e-4 * theirs,
                "{l:?} {accumulated}: {ours} vs {theirs}"
            );
        }
        // The constant form is never below the accumulated one (sup of a sum ≤ sum of sups,
        // and the integral only grows), and both exceed the peak-gain objective by at least
        // the initial-error term at t = 0 plus the direct term.
        let constant = reference_bound_peak(&coords, l, w, R0, false);
        let accumulated = reference_bound_peak(&coords, l, w, R0, true);
        let peak_gains = reference_objective(&coords, l, w);
        assert!(constant >= accumulated * (1.0 - 1e-12));
        assert!(
            constant
                >= peak_gains + (R0 + l.norm() * w.0) * coords.a21().norm_l2() - 1e-6 * constant
        );
    }
}

#[test]
fn the_bound_peak_search_finds_a_minimum_that_weighs_the_gain() {
    let coords = coordinates();
    let w = (W_Y[0], W_U[0]);
    let placed = ReducedOrderObserver::by_placement(
        &coords,
        &[Complex64::new(-1.0, 0.0), Complex64::new(-2.0, 0.0)],
        &PlacementOptions::default(),
    )
    .unwrap();
    for accumulated in [false, true] {
        let options = GainSearchOptions {
            objective: bound_objective(accumulated),
            ..GainSearchOptions::default()
        };
        let best = influence_optimal_gain(&coords, placed.gain(), &W_Y, &W_U, &options).unwrap();
        assert!(best.converged, "{best:?}");
        let a_l = coords.a11() + best.observer.gain() * coords.a21();
        for z in vs_design::dense::eigenvalues(a_l.as_ref()).unwrap() {
            assert!(z.re < 0.0, "{z}");
        }
        let l = Vector2::new(best.observer.gain()[(0, 0)], best.observer.gain()[(1, 0)]);
        let j_star = reference_bound_peak(&coords, l, w, R0, accumulated);
        assert!(
            (best.objective - j_star).abs() <= 1e-4 * j_star,
            "{} vs {j_star}",
            best.objective
        );
        // Better than the placed start and than the peak-gain optimum L = −B1/B2, which
        // ignores the initial-error and direct terms.
        let j_placed = reference_bound_peak(
            &coords,
            Vector2::new(placed.gain()[(0, 0)], placed.gain()[(1, 0)]),
            w,
            R0,
            accumulated,
        );
        let j_kink = reference_bound_peak(&coords, Vector2::new(-0.4, 0.2), w, R0, accumulated);
        assert!(j_star < j_placed, "{j_star} vs placed {j_placed}");
        assert!(j_star <= j_kink * (1.0 + 1e-6), "{j_star} vs {j_kink}");
        // A minimum of the independent objective up to the quadratures' disagreement: no
        // neighbour at ±δ along the axes and the diagonals is better by more than 1e-4.
        for d in directions() {
            for sign in [1.0, -1.0] {
                let near =
                    reference_bound_peak(&coords, l + d * (sign * DELTA), w, R0, accumulated);
                assert!(near >= j_star * (1.0 - 1e-4), "{d:?}: {near} < {j_star}");
            }
        }
    }
}

#[test]
fn the_bound_objective_refuses_a_bad_initial_state_bound() {
    let coords = coordinates();
    let start = Mat::<f64>::zeros(2, 1);
    for r0 in [-1.0, f64::NAN, f64::INFINITY] {
        let objective = InfluenceObjective::BoundPeak {
            initial_state_bound: r0,
            forced: ForcedTerm::Constant,
        };
        let options = GainSearchOptions {
            objective,
            ..GainSearchOptions::default()
        };
        assert!(matches!(
            influence_optimal_gain(&coords, start.as_ref(), &W_Y, &W_U, &options),
            Err(ControlError::InvalidParameter {
                name: "initial_state_bound",
                ..
            })
        ));
        let obs = ReducedOrderObserver::with_gain(&coords, start.as_ref()).unwrap();
        assert!(matches!(
            search_objective(&coords, &obs, &W_Y, &W_U, &objective),
            Err(ControlError::InvalidParameter {
                name: "initial_state_bound",
                ..
            })
        ));
    }
    // An observer of another plant (one reduced state, not two).
    let small = StateSpace::strictly_proper(
        from_rows("A", &[&[-1.0, 1.0], &[1.0, -1.0]]).unwrap(),
        from_rows("B", &[&[1.0], &[1.0]]).unwrap(),
        from_rows("C", &[&[0.0, 1.0]]).unwrap(),
    )
    .unwrap();
    let n = from_rows("N", &[&[1.0, 0.0]]).unwrap();
    let small = OutputCoordinates::with_complement(&small, n.as_ref()).unwrap();
    let other = ReducedOrderObserver::with_gain(&small, Mat::zeros(1, 1).as_ref()).unwrap();
    assert!(matches!(
        search_objective(&coords, &other, &W_Y, &W_U, &bound_objective(true)),
        Err(ControlError::Design(_))
    ));
}
