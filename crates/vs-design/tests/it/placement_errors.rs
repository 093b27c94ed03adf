//! Every refusal of the placement API, reached with bad input, and the accepted variants of
//! partially controllable and rank-deficient requests.

use crate::support::{closed_loop, independent_eigenvalues, relative_error};
use faer::Mat;
use vs_design::dense::from_rows;
use vs_design::placement::{PlacementMethod, PlacementOptions, place_observer, place_poles};
use vs_design::{Complex64, DesignError};

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

fn real(p: &[f64]) -> Vec<Complex64> {
    p.iter().map(|&x| c(x, 0.0)).collect()
}

fn double_integrator() -> (Mat<f64>, Mat<f64>) {
    (
        from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]]).unwrap(),
        from_rows("B", &[&[0.0], &[1.0]]).unwrap(),
    )
}

/// Modes −1 and −3 driven, −2 not (`sign` = −1), or +2 not (`sign` = +1).
fn diagonal_with_undriven_mode(undriven: f64) -> (Mat<f64>, Mat<f64>) {
    (
        from_rows(
            "A",
            &[&[-1.0, 0.0, 0.0], &[0.0, undriven, 0.0], &[0.0, 0.0, -3.0]],
        )
        .unwrap(),
        from_rows("B", &[&[1.0], &[0.0], &[1.0]]).unwrap(),
    )
}

fn place(
    a: &Mat<f64>,
    b: &Mat<f64>,
    poles: &[Complex64],
) -> Result<vs_design::placement::Placement, DesignError> {
    place_poles(a.as_ref(), b.as_ref(), poles, &PlacementOptions::default())
}

#[test]
fn request_errors() {
    let (a, b) = double_integrator();
    assert!(matches!(
        place(&a, &b, &[c(-1.0, 0.0), c(f64::NAN, 0.0)]),
        Err(DesignError::NonFinitePole { index: 1, .. })
    ));
    assert!(matches!(
        place(&a, &b, &real(&[-1.0, -2.0, -3.0])),
        Err(DesignError::PoleCountMismatch {
            requested: 3,
            assignable: 2,
            n_states: 2
        })
    ));
    assert!(matches!(
        place(&a, &b, &[c(-1.0, 1.0), c(-2.0, 0.0)]),
        Err(DesignError::MissingConjugate { pole }) if pole == c(-1.0, 1.0)
    ));
    assert!(matches!(
        place(&a, &b, &real(&[-1.0, -1.0])),
        Err(DesignError::PoleMultiplicity {
            multiplicity: 2,
            rank_b: 1,
            ..
        })
    ));
    // With two independent inputs the same double pole is allowed.
    let b2 = Mat::<f64>::identity(2, 2);
    let p = place(&a, &b2, &real(&[-1.0, -1.0])).unwrap();
    assert!(p.accuracy() < 1e-12);
}

#[test]
fn shape_errors() {
    let (a, _) = double_integrator();
    let b_bad = from_rows("B", &[&[1.0]]).unwrap();
    assert!(matches!(
        place(&a, &b_bad, &real(&[-1.0, -2.0])),
        Err(DesignError::DimensionMismatch { what: "B", .. })
    ));
    let empty = Mat::<f64>::zeros(2, 0);
    assert!(matches!(
        place(&a, &empty, &real(&[-1.0, -2.0])),
        Err(DesignError::Empty { what: "B" })
    ));
    let c_bad = from_rows("C", &[&[1.0, 0.0, 0.0]]).unwrap();
    assert!(matches!(
        place_observer(
            a.as_ref(),
            c_bad.as_ref(),
            &real(&[-1.0, -2.0]),
            &PlacementOptions::default()
        ),
        Err(DesignError::DimensionMismatch { what: "C", .. })
    ));
}

#[test]
fn option_errors() {
    let (a, b) = double_integrator();
    let poles = real(&[-1.0, -2.0]);
    let bad = [
        (
            "tolerance",
            PlacementOptions {
                tolerance: 0.0,
                ..Default::default()
            },
        ),
        (
            "tolerance",
            PlacementOptions {
                tolerance: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "max_condition",
            PlacementOptions {
                max_condition: 0.5,
                ..Default::default()
            },
        ),
        (
            "max_sweeps",
            PlacementOptions {
                max_sweeps: 0,
                ..Default::default()
            },
        ),
    ];
    for (field, options) in bad {
        assert!(matches!(
            place_poles(a.as_ref(), b.as_ref(), &poles, &options),
            Err(DesignError::InvalidOption { name, .. }) if name == field
        ));
    }
    let options = PlacementOptions {
        method: PlacementMethod::Ackermann,
        ..Default::default()
    };
    let b2 = Mat::<f64>::identity(2, 2);
    assert!(matches!(
        place_poles(a.as_ref(), b2.as_ref(), &poles, &options),
        Err(DesignError::InvalidOption { name: "method", value, .. }) if value == 2.0
    ));
}

#[test]
fn outcome_errors() {
    let a = from_rows(
        "A",
        &[
            &[0.0, 1.0, 0.0, 0.0],
            &[-2.0, -0.5, 1.0, 0.0],
            &[0.0, 0.0, 0.0, 1.0],
            &[1.0, 0.0, -3.0, -0.2],
        ],
    )
    .unwrap();
    let b = from_rows("B", &[&[0.0], &[1.0], &[0.0], &[0.5]]).unwrap();
    let poles = [c(-1.0, 2.0), c(-1.0, -2.0), c(-3.0, 0.0), c(-5.0, 0.0)];
    // The closed loop's eigenvectors have condition ~3e2 (scipy agrees), above a limit of 10.
    let strict = PlacementOptions {
        method: PlacementMethod::ControllerHessenberg,
        max_condition: 10.0,
        ..Default::default()
    };
    assert!(matches!(
        place_poles(a.as_ref(), b.as_ref(), &poles, &strict),
        Err(DesignError::IllConditioned { what: "closed-loop eigenvector matrix", limit, .. }) if limit == 10.0
    ));
    for method in [
        PlacementMethod::Ackermann,
        PlacementMethod::Robust,
        PlacementMethod::Auto,
    ] {
        let options = PlacementOptions {
            method,
            max_condition: 10.0,
            ..Default::default()
        };
        assert!(matches!(
            place_poles(a.as_ref(), b.as_ref(), &poles, &options),
            Err(DesignError::IllConditioned { .. })
        ));
    }
    // Rounding alone misses the poles by ~1e-15: a tolerance of 1e-300 cannot be met.
    let exact = PlacementOptions {
        tolerance: 1e-300,
        ..Default::default()
    };
    match place_poles(a.as_ref(), b.as_ref(), &poles, &exact) {
        Err(DesignError::PlacementInaccurate {
            accuracy,
            tolerance,
            achieved,
            backward_error,
        }) => {
            assert!(accuracy > tolerance && accuracy < 1e-10);
            assert!(backward_error < 1e-14, "{backward_error:e}");
            assert_eq!(achieved.len(), 4);
        }
        other => panic!("expected PlacementInaccurate, got {other:?}"),
    }
}

#[test]
fn uncontrollable_pairs() {
    let (a, b) = diagonal_with_undriven_mode(-2.0);
    // Strict mode refuses the pair outright.
    let strict = PlacementOptions {
        require_controllable: true,
        ..Default::default()
    };
    assert!(matches!(
        place_poles(a.as_ref(), b.as_ref(), &real(&[-4.0, -5.0]), &strict),
        Err(DesignError::Uncontrollable {
            rank: 2,
            n_states: 3,
            ..
        })
    ));
    // n requests that leave out the mode −2.
    assert!(matches!(
        place(&a, &b, &real(&[-4.0, -5.0, -6.0])),
        Err(DesignError::UncontrollableModeMoved { mode, nearest_request })
            if (mode.re + 2.0).abs() < 1e-12 && nearest_request == c(-4.0, 0.0)
    ));
    // n requests that include it: −2 is consumed, −4 and −5 are assigned.
    let p = place(&a, &b, &real(&[-4.0, -2.0, -5.0])).unwrap();
    assert_eq!(p.requested(), &real(&[-5.0, -4.0])[..]);
    assert_eq!(p.uncontrollable_modes().len(), 1);
    let ev = independent_eigenvalues(closed_loop(a.as_ref(), b.as_ref(), p.gain()).as_ref());
    assert!(relative_error(&ev, &real(&[-5.0, -4.0, -2.0])) < 1e-12);
    // n_c requests: the mode stays and is reported.
    let p = place(&a, &b, &real(&[-7.0, -8.0])).unwrap();
    assert!((p.uncontrollable_modes()[0].re + 2.0).abs() < 1e-12);
    let ev = independent_eigenvalues(closed_loop(a.as_ref(), b.as_ref(), p.gain()).as_ref());
    assert!(relative_error(&ev, &real(&[-8.0, -7.0, -2.0])) < 1e-12);
    // Any other count.
    assert!(matches!(
        place(&a, &b, &real(&[-7.0])),
        Err(DesignError::PoleCountMismatch {
            requested: 1,
            assignable: 2,
            n_states: 3
        })
    ));

    let (a, b) = diagonal_with_undriven_mode(2.0);
    assert!(matches!(
        place(&a, &b, &real(&[-7.0, -8.0])),
        Err(DesignError::Unstabilisable { mode }) if (mode.re - 2.0).abs() < 1e-12
    ));
    let lenient = PlacementOptions {
        allow_unstabilisable: true,
        ..Default::default()
    };
    let p = place_poles(a.as_ref(), b.as_ref(), &real(&[-7.0, -8.0]), &lenient).unwrap();
    let ev = independent_eigenvalues(closed_loop(a.as_ref(), b.as_ref(), p.gain()).as_ref());
    assert!(relative_error(&ev, &real(&[-8.0, -7.0, 2.0])) < 1e-12);
}

#[test]
fn nothing_controllable_gives_zero_gain() {
    let a = from_rows("A", &[&[-1.0, 0.0], &[0.0, -2.0]]).unwrap();
    let b = Mat::<f64>::zeros(2, 1);
    let p = place(&a, &b, &real(&[-2.0, -1.0])).unwrap();
    assert_eq!(p.gain().norm_l2(), 0.0);
    assert!(p.requested().is_empty());
    let p = place(&a, &b, &[]).unwrap();
    assert_eq!(p.uncontrollable_modes().len(), 2);
}

#[test]
fn dependent_input_columns_are_handled() {
    // B = [b, 2b]: rank 1, so this is a single-input problem, solved on the range of B.
    let a = from_rows(
        "A",
        &[&[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0], &[-1.0, 2.0, 0.5]],
    )
    .unwrap();
    let b = from_rows("B", &[&[0.0, 0.0], &[1.0, 2.0], &[1.0, 2.0]]).unwrap();
    let poles = [c(-1.0, 1.0), c(-1.0, -1.0), c(-3.0, 0.0)];
    let p = place(&a, &b, &poles).unwrap();
    assert_eq!(p.method(), PlacementMethod::Robust);
    assert!(p.controllability_condition().is_some());
    let ev = independent_eigenvalues(closed_loop(a.as_ref(), b.as_ref(), p.gain()).as_ref());
    assert!(relative_error(&ev, &poles) < 1e-10);
    // Rank 1 forbids a double pole even though B has two columns.
    assert!(matches!(
        place(&a, &b, &real(&[-1.0, -1.0, -2.0])),
        Err(DesignError::PoleMultiplicity { rank_b: 1, .. })
    ));
}

#[test]
fn observer_is_the_dual_placement() {
    let a = from_rows(
        "A",
        &[&[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0], &[-6.0, -11.0, -6.0]],
    )
    .unwrap();
    let cm = from_rows("C", &[&[1.0, 0.0, 0.0], &[0.0, 1.0, 1.0]]).unwrap();
    let poles = [c(-4.0, 2.0), c(-4.0, -2.0), c(-9.0, 0.0)];
    let obs = place_observer(
        a.as_ref(),
        cm.as_ref(),
        &poles,
        &PlacementOptions::default(),
    )
    .unwrap();
    assert_eq!(obs.gain().nrows(), 3);
    assert_eq!(obs.gain().ncols(), 2);
    let closed = a.as_ref() - obs.gain() * cm.as_ref();
    let ev = independent_eigenvalues(closed.as_ref());
    assert!(relative_error(&ev, &poles) < 1e-10);
    assert!(obs.unobservable_modes().is_empty());
    assert!(obs.accuracy() < 1e-10 && obs.dual().gain().nrows() == 2);
}

#[test]
fn observer_names_a_non_finite_entry_of_c_in_its_own_indices() {
    let a = from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]]).unwrap();
    let mut c = vs_design::Mat::<f64>::zeros(1, 2);
    c[(0, 1)] = f64::NAN;
    let poles = [
        vs_design::Complex64::new(-3.0, 0.0),
        vs_design::Complex64::new(-4.0, 0.0),
    ];
    assert!(matches!(
        place_observer(a.as_ref(), c.as_ref(), &poles, &PlacementOptions::default()),
        Err(DesignError::NonFinite {
            what: "C",
            row: 0,
            col: 1,
            ..
        })
    ));
}
