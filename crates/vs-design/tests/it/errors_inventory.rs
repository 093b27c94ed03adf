//! The refusals listed in `docs/errors.md` that no other test reaches: each public fallible
//! function of vs-design is called with one bad input at a time and the `Err` variant and its
//! key fields are compared with the table.

use faer::Mat;
use nalgebra::DMatrix;
use vs_design::controllability::{
    RankOptions, controllability, controllability_matrix, kalman_decomposition, observability,
    observability_decomposition,
};
use vs_design::dense::{
    check_finite, check_shape, eigenvalues, from_nalgebra, from_rows, inverse, to_static,
};
use vs_design::expm::zoh_discretise;
use vs_design::model_following::erzberger;
use vs_design::placement::{PlacementOptions, place_observer, place_poles};
use vs_design::regular_form::{RegularForm, RegularFormOptions};
use vs_design::sliding::sliding_mode_analysis;
use vs_design::switching_surface::{SwitchingSurfaceOptions, design_switching_surface};
use vs_design::zeros::zero_dynamics_zeros;
use vs_design::{Complex64, DesignError, StateSpace};

fn mat(rows: &[&[f64]]) -> Mat<f64> {
    from_rows("test", rows).unwrap()
}

fn with_nan(rows: usize, cols: usize, at: (usize, usize)) -> Mat<f64> {
    let mut m = Mat::<f64>::identity(rows, cols);
    m[at] = f64::NAN;
    m
}

fn real(p: &[f64]) -> Vec<Complex64> {
    p.iter().map(|&x| Complex64::new(x, 0.0)).collect()
}

fn double_integrator() -> (Mat<f64>, Mat<f64>) {
    (mat(&[&[0.0, 1.0], &[0.0, 0.0]]), mat(&[&[0.0], &[1.0]]))
}

#[test]
fn dense_helpers() {
    assert!(matches!(
        check_shape("X", Mat::<f64>::zeros(2, 3).as_ref(), 3, 2),
        Err(DesignError::DimensionMismatch {
            what: "X",
            expected_rows: 3,
            expected_cols: 2,
            rows: 2,
            cols: 3,
        })
    ));
    assert!(check_shape("X", Mat::<f64>::zeros(2, 3).as_ref(), 2, 3).is_ok());
    assert!(matches!(
        check_finite("X", with_nan(2, 3, (1, 2)).as_ref()),
        Err(DesignError::NonFinite {
            what: "X",
            row: 1,
            col: 2,
            ..
        })
    ));
    assert!(matches!(
        inverse("M", Mat::<f64>::zeros(2, 3).as_ref(), 1e-12),
        Err(DesignError::NotSquare {
            what: "M",
            rows: 2,
            cols: 3
        })
    ));
    assert!(matches!(
        eigenvalues(Mat::<f64>::zeros(1, 2).as_ref()),
        Err(DesignError::NotSquare { what: "matrix", .. })
    ));
    assert!(matches!(
        eigenvalues(with_nan(2, 2, (0, 1)).as_ref()),
        Err(DesignError::NonFinite {
            what: "matrix",
            row: 0,
            col: 1,
            ..
        })
    ));
    let mut d = DMatrix::<f64>::zeros(2, 2);
    d[(1, 0)] = f64::INFINITY;
    assert!(matches!(
        from_nalgebra("A", &d),
        Err(DesignError::NonFinite {
            what: "A",
            row: 1,
            col: 0,
            ..
        })
    ));
    assert!(matches!(
        to_static::<2, 2>("K", Mat::<f64>::zeros(1, 2).as_ref()),
        Err(DesignError::DimensionMismatch {
            what: "K",
            expected_rows: 2,
            expected_cols: 2,
            rows: 1,
            cols: 2
        })
    ));
}

#[test]
fn state_space_constructors() {
    let (a, b) = double_integrator();
    let c = mat(&[&[1.0, 0.0]]);
    let d = mat(&[&[0.0]]);
    let new = |a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>, d: &Mat<f64>| {
        StateSpace::new(a.clone(), b.clone(), c.clone(), d.clone())
    };
    assert!(matches!(
        new(&Mat::zeros(2, 1), &b, &c, &d),
        Err(DesignError::NotSquare { what: "A", .. })
    ));
    assert!(matches!(
        new(&Mat::zeros(0, 0), &Mat::zeros(0, 1), &Mat::zeros(1, 0), &d),
        Err(DesignError::Empty { what: "A" })
    ));
    assert!(matches!(
        new(&a, &Mat::zeros(3, 1), &c, &d),
        Err(DesignError::DimensionMismatch { what: "B", .. })
    ));
    assert!(matches!(
        new(&a, &b, &Mat::zeros(1, 3), &d),
        Err(DesignError::DimensionMismatch {
            what: "C",
            expected_cols: 2,
            cols: 3,
            ..
        })
    ));
    assert!(matches!(
        new(&a, &b, &c, &Mat::zeros(2, 1)),
        Err(DesignError::DimensionMismatch {
            what: "D",
            expected_rows: 1,
            expected_cols: 1,
            ..
        })
    ));
    for (which, result) in [
        ("A", new(&with_nan(2, 2, (1, 1)), &b, &c, &d)),
        ("B", new(&a, &with_nan(2, 1, (1, 0)), &c, &d)),
        ("C", new(&a, &b, &with_nan(1, 2, (0, 1)), &d)),
        ("D", new(&a, &b, &c, &with_nan(1, 1, (0, 0)))),
    ] {
        assert!(matches!(result, Err(DesignError::NonFinite { what, .. }) if what == which));
    }
    assert!(matches!(
        StateSpace::strictly_proper(a.clone(), b.clone(), Mat::zeros(1, 3)),
        Err(DesignError::DimensionMismatch { what: "C", .. })
    ));
    let mut na = DMatrix::<f64>::zeros(2, 2);
    na[(0, 1)] = f64::NAN;
    let (_, nb, nc, nd) = StateSpace::from_pair(a.clone(), b.clone())
        .unwrap()
        .to_nalgebra();
    assert!(matches!(
        StateSpace::from_nalgebra(&na, &nb, &nc, &nd),
        Err(DesignError::NonFinite {
            what: "A",
            row: 0,
            col: 1,
            ..
        })
    ));
    let sys = StateSpace::from_pair(a, b).unwrap();
    assert!(matches!(
        sys.with_output(Mat::zeros(1, 3), Mat::zeros(1, 1)),
        Err(DesignError::DimensionMismatch { what: "C", .. })
    ));
    assert!(matches!(
        sys.with_output(Mat::zeros(1, 2), Mat::zeros(1, 2)),
        Err(DesignError::DimensionMismatch { what: "D", .. })
    ));
    // D = 0 passes; the first nonzero entry (column-major) is named with its value.
    assert_eq!(sys.require_strictly_proper("test"), Ok(()));
    let mut d = Mat::<f64>::zeros(2, 1);
    d[(1, 0)] = -3.0;
    let with_d = sys.with_output(Mat::identity(2, 2), d).unwrap();
    assert_eq!(
        with_d.require_strictly_proper("test"),
        Err(DesignError::NonzeroFeedthrough {
            what: "test",
            row: 1,
            col: 0,
            value: -3.0,
        })
    );
}

#[test]
fn controllability_functions() {
    let (a, b) = double_integrator();
    let opts = RankOptions::default();
    // Finite entries near f64::MAX: ‖[A B]‖ overflows, and so would the tolerance; refused
    // rather than reported as "nothing controllable".
    let huge = mat(&[&[f64::MAX, f64::MAX], &[f64::MAX, -f64::MAX]]);
    let unit = mat(&[&[1.0], &[0.0]]);
    assert_eq!(
        kalman_decomposition(huge.as_ref(), unit.as_ref(), &opts).map(|_| ()),
        Err(DesignError::Overflow {
            what: "‖[A B]‖_F"
        })
    );
    assert!(matches!(
        controllability(huge.as_ref(), unit.as_ref(), &opts),
        Err(DesignError::Overflow { .. })
    ));
    assert!(matches!(
        place_poles(
            huge.as_ref(),
            unit.as_ref(),
            &real(&[-1.0, -2.0]),
            &PlacementOptions::default()
        ),
        Err(DesignError::Overflow { .. })
    ));
    let bad_tolerance = RankOptions {
        relative_tolerance: Some(f64::NAN),
        ..Default::default()
    };
    assert!(matches!(
        kalman_decomposition(a.as_ref(), b.as_ref(), &bad_tolerance),
        Err(DesignError::InvalidOption {
            name: "relative_tolerance",
            ..
        })
    ));
    assert!(matches!(
        observability_decomposition(a.as_ref(), b.transpose(), &bad_tolerance),
        Err(DesignError::InvalidOption {
            name: "relative_tolerance",
            ..
        })
    ));
    let not_square = Mat::<f64>::zeros(2, 1);
    let empty = Mat::<f64>::zeros(0, 0);
    let b_rows3 = Mat::<f64>::zeros(3, 1);
    let nan_a = with_nan(2, 2, (0, 1));
    let nan_b = with_nan(2, 1, (1, 0));
    for (a, b, expect) in [
        (&not_square, &b, "NotSquare A"),
        (&empty, &Mat::zeros(0, 1), "Empty A"),
        (&a, &b_rows3, "DimensionMismatch B"),
        (&nan_a, &b, "NonFinite A"),
        (&a, &nan_b, "NonFinite B"),
    ] {
        let results = [
            kalman_decomposition(a.as_ref(), b.as_ref(), &opts).map(|_| ()),
            controllability_matrix(a.as_ref(), b.as_ref()).map(|_| ()),
            controllability(a.as_ref(), b.as_ref(), &opts).map(|_| ()),
        ];
        for r in results {
            let ok = match expect {
                "NotSquare A" => matches!(r, Err(DesignError::NotSquare { what: "A", .. })),
                "Empty A" => matches!(r, Err(DesignError::Empty { what: "A" })),
                "DimensionMismatch B" => {
                    matches!(r, Err(DesignError::DimensionMismatch { what: "B", .. }))
                }
                "NonFinite A" => matches!(
                    r,
                    Err(DesignError::NonFinite {
                        what: "A",
                        row: 0,
                        col: 1,
                        ..
                    })
                ),
                _ => matches!(
                    r,
                    Err(DesignError::NonFinite {
                        what: "B",
                        row: 1,
                        col: 0,
                        ..
                    })
                ),
            };
            assert!(ok, "{expect}: {r:?}");
        }
    }
    // The observability functions check A and C in their own names before dualising.
    let c_wrong = Mat::<f64>::zeros(1, 3);
    for r in [
        observability(not_square.as_ref(), c_wrong.as_ref(), &opts).map(|_| ()),
        observability_decomposition(not_square.as_ref(), c_wrong.as_ref(), &opts).map(|_| ()),
    ] {
        assert!(matches!(r, Err(DesignError::NotSquare { what: "A", .. })));
    }
    for r in [
        observability(a.as_ref(), c_wrong.as_ref(), &opts).map(|_| ()),
        observability_decomposition(a.as_ref(), c_wrong.as_ref(), &opts).map(|_| ()),
    ] {
        assert!(matches!(
            r,
            Err(DesignError::DimensionMismatch {
                what: "C",
                expected_cols: 2,
                cols: 3,
                ..
            })
        ));
    }
    // A non-finite entry of C is reported in C's own name and indices.
    let nan_c = with_nan(1, 2, (0, 1));
    for r in [
        observability(a.as_ref(), nan_c.as_ref(), &opts).map(|_| ()),
        observability_decomposition(a.as_ref(), nan_c.as_ref(), &opts).map(|_| ()),
    ] {
        assert!(matches!(
            r,
            Err(DesignError::NonFinite {
                what: "C",
                row: 0,
                col: 1,
                ..
            })
        ));
    }
}

#[test]
fn zoh_discretise_checks_a_and_b() {
    let (a, b) = double_integrator();
    assert!(matches!(
        zoh_discretise(Mat::<f64>::zeros(2, 1).as_ref(), b.as_ref(), 0.1),
        Err(DesignError::NotSquare { what: "A", .. })
    ));
    assert!(matches!(
        zoh_discretise(with_nan(2, 2, (1, 0)).as_ref(), b.as_ref(), 0.1),
        Err(DesignError::NonFinite {
            what: "A",
            row: 1,
            col: 0,
            ..
        })
    ));
    assert!(matches!(
        zoh_discretise(a.as_ref(), with_nan(2, 1, (0, 0)).as_ref(), 0.1),
        Err(DesignError::NonFinite { what: "B", .. })
    ));
    // e^{800·1} overflows f64, as for matrix_exponential.
    assert!(matches!(
        zoh_discretise(mat(&[&[800.0]]).as_ref(), mat(&[&[1.0]]).as_ref(), 1.0),
        Err(DesignError::NonFinite {
            what: "matrix exponential",
            ..
        })
    ));
}

#[test]
fn erzberger_checks_every_matrix() {
    let ap = mat(&[&[0.0, 1.0], &[-1.0, -1.0]]);
    let bp = mat(&[&[0.0], &[1.0]]);
    let call = |a_p: &Mat<f64>, b_p: &Mat<f64>, a_m: &Mat<f64>, b_m: &Mat<f64>| {
        erzberger(
            a_p.as_ref(),
            b_p.as_ref(),
            a_m.as_ref(),
            b_m.as_ref(),
            1e-12,
        )
    };
    assert!(matches!(
        call(&Mat::zeros(2, 1), &bp, &ap, &bp),
        Err(DesignError::NotSquare { what: "A_p", .. })
    ));
    assert!(matches!(
        call(
            &Mat::zeros(0, 0),
            &Mat::zeros(0, 1),
            &Mat::zeros(0, 0),
            &Mat::zeros(0, 1)
        ),
        Err(DesignError::Empty { what: "A_p" })
    ));
    assert!(matches!(
        call(&ap, &Mat::zeros(3, 1), &ap, &bp),
        Err(DesignError::DimensionMismatch { what: "B_p", .. })
    ));
    assert!(matches!(
        call(&ap, &bp, &ap, &Mat::zeros(3, 1)),
        Err(DesignError::DimensionMismatch { what: "B_m", .. })
    ));
    assert!(matches!(
        call(&ap, &Mat::zeros(2, 0), &ap, &bp),
        Err(DesignError::Empty { what: "B_p" })
    ));
    for (which, result) in [
        ("A_p", call(&with_nan(2, 2, (0, 0)), &bp, &ap, &bp)),
        ("B_p", call(&ap, &with_nan(2, 1, (0, 0)), &ap, &bp)),
        ("A_m", call(&ap, &bp, &with_nan(2, 2, (0, 0)), &bp)),
        ("B_m", call(&ap, &bp, &ap, &with_nan(2, 1, (0, 0)))),
    ] {
        assert!(matches!(result, Err(DesignError::NonFinite { what, .. }) if what == which));
    }
}

/// A large input matrix alone used to set the number of squarings of the block exponential,
/// and the squarings amplified the rounding of the Padé approximant: with A = 0 and
/// B h = 5.5e300, Φ and Γ came out as zero; with the double integrator and B h = [0; 1e10],
/// Φ's diagonal was 1 − 2.4e-7 (found by the `simulation_config` fuzz target). The results
/// are now the closed forms, to rounding.
#[test]
fn zoh_discretise_with_a_large_input_matrix_is_accurate() {
    let zero = Mat::<f64>::zeros(2, 2);
    let b = from_rows("B", &[&[1e300, 0.0], &[0.0, 0.0]]).unwrap();
    let (phi, gamma) = zoh_discretise(zero.as_ref(), b.as_ref(), 5.5).unwrap();
    assert_eq!(phi, Mat::<f64>::identity(2, 2));
    assert!((gamma[(0, 0)] / 5.5e300 - 1.0).abs() < 1e-15);
    let (a, b) = double_integrator();
    let b = Mat::<f64>::from_fn(2, 1, |i, _| b[(i, 0)] * 1e10);
    let (phi, gamma) = zoh_discretise(a.as_ref(), b.as_ref(), 1.0).unwrap();
    // Φ = [[1, h], [0, 1]], Γ = [h²/2, h] · 1e10.
    let exact_phi = from_rows("Φ", &[&[1.0, 1.0], &[0.0, 1.0]]).unwrap();
    assert!((&phi - &exact_phi).norm_max() < 1e-14, "Φ = {phi:?}");
    assert!(
        (gamma[(0, 0)] / 0.5e10 - 1.0).abs() < 1e-14,
        "Γ = {gamma:?}"
    );
    assert!((gamma[(1, 0)] / 1e10 - 1.0).abs() < 1e-14, "Γ = {gamma:?}");
}

/// Finite A and B whose transformed matrix overflows: with B = [1; 1] the QR transform is a
/// 45° rotation, and M A Mᵀ has the entry 2 · f64::MAX. It was returned as a regular form
/// with an infinite Ā (found by the `regular_form_surface` fuzz target).
#[test]
fn regular_form_refuses_an_overflowing_transformed_a() {
    let big = f64::MAX;
    let a = from_rows("A", &[&[big, big], &[big, big]]).unwrap();
    let b = from_rows("B", &[&[1.0], &[1.0]]).unwrap();
    assert!(matches!(
        RegularForm::from_qr(a.as_ref(), b.as_ref()),
        Err(DesignError::NonFinite {
            what: "M A M⁻¹",
            ..
        })
    ));
    // A given transform takes the same checks: M = f64::MAX · I is well conditioned and keeps
    // Ā = A, but M B overflows for B = [0; 2].
    let b = from_rows("B", &[&[0.0], &[2.0]]).unwrap();
    let opts = RegularFormOptions::default();
    let small_a = from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]]).unwrap();
    let huge = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { big } else { 0.0 });
    assert!(matches!(
        RegularForm::with_transform(small_a.as_ref(), b.as_ref(), huge.as_ref(), &opts),
        Err(DesignError::NonFinite { what: "M B", .. })
    ));
}

#[test]
fn regular_form_checks_a_b_and_m() {
    let (a, b) = double_integrator();
    let opts = RegularFormOptions::default();
    let eye = Mat::<f64>::identity(2, 2);
    assert!(matches!(
        RegularForm::from_qr(Mat::<f64>::zeros(2, 1).as_ref(), b.as_ref()),
        Err(DesignError::NotSquare { what: "A", .. })
    ));
    assert!(matches!(
        RegularForm::from_qr(
            Mat::<f64>::zeros(0, 0).as_ref(),
            Mat::<f64>::zeros(0, 1).as_ref()
        ),
        Err(DesignError::Empty { what: "A" })
    ));
    assert!(matches!(
        RegularForm::from_qr(a.as_ref(), Mat::<f64>::zeros(3, 1).as_ref()),
        Err(DesignError::DimensionMismatch { what: "B", .. })
    ));
    assert!(matches!(
        RegularForm::from_qr(with_nan(2, 2, (0, 0)).as_ref(), b.as_ref()),
        Err(DesignError::NonFinite { what: "A", .. })
    ));
    assert!(matches!(
        RegularForm::from_qr(a.as_ref(), with_nan(2, 1, (1, 0)).as_ref()),
        Err(DesignError::NonFinite { what: "B", .. })
    ));
    assert!(matches!(
        RegularForm::with_transform(
            a.as_ref(),
            Mat::<f64>::zeros(2, 1).as_ref(),
            eye.as_ref(),
            &opts
        ),
        Err(DesignError::RankDeficient {
            what: "B",
            rank: 0,
            n_cols: 1
        })
    ));
    assert!(matches!(
        RegularForm::with_transform(
            a.as_ref(),
            b.as_ref(),
            Mat::<f64>::identity(3, 3).as_ref(),
            &opts
        ),
        Err(DesignError::DimensionMismatch { what: "M", .. })
    ));
    assert!(matches!(
        RegularForm::with_transform(
            a.as_ref(),
            b.as_ref(),
            with_nan(2, 2, (1, 1)).as_ref(),
            &opts
        ),
        Err(DesignError::NonFinite { what: "M", .. })
    ));
    assert!(matches!(
        RegularForm::with_transform(
            a.as_ref(),
            b.as_ref(),
            eye.as_ref(),
            &RegularFormOptions {
                zero_tolerance: -1.0,
                ..Default::default()
            }
        ),
        Err(DesignError::InvalidOption {
            name: "zero_tolerance",
            ..
        })
    ));
}

#[test]
fn sliding_mode_analysis_checks_a_b_c() {
    let (a, b) = double_integrator();
    let c = mat(&[&[2.0, 1.0]]);
    let call = |a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>| {
        sliding_mode_analysis(a.as_ref(), b.as_ref(), c.as_ref())
    };
    assert!(matches!(
        call(&Mat::zeros(2, 1), &b, &c),
        Err(DesignError::NotSquare { what: "A", .. })
    ));
    assert!(matches!(
        call(&Mat::zeros(0, 0), &Mat::zeros(0, 1), &Mat::zeros(1, 0)),
        Err(DesignError::Empty { what: "A" })
    ));
    assert!(matches!(
        call(&a, &Mat::zeros(2, 0), &Mat::zeros(0, 2)),
        Err(DesignError::Empty { what: "B" })
    ));
    assert!(matches!(
        call(&a, &Mat::zeros(3, 1), &c),
        Err(DesignError::DimensionMismatch { what: "B", .. })
    ));
    for (which, result) in [
        ("A", call(&with_nan(2, 2, (0, 0)), &b, &c)),
        ("B", call(&a, &with_nan(2, 1, (0, 0)), &c)),
        ("C", call(&a, &b, &with_nan(1, 2, (0, 0)))),
    ] {
        assert!(matches!(result, Err(DesignError::NonFinite { what, .. }) if what == which));
    }
}

#[test]
fn switching_surface_checks_c12_and_pole_count() {
    let (a, b) = double_integrator();
    let with_c12 = |c12: Mat<f64>| SwitchingSurfaceOptions {
        c12: Some(c12),
        ..SwitchingSurfaceOptions::default()
    };
    let poles = real(&[-2.0]);
    let design = |options: &SwitchingSurfaceOptions| {
        design_switching_surface(a.as_ref(), b.as_ref(), &poles, options)
    };
    assert!(matches!(
        design(&with_c12(Mat::identity(2, 2))),
        Err(DesignError::DimensionMismatch { what: "C12", .. })
    ));
    assert!(matches!(
        design(&with_c12(with_nan(1, 1, (0, 0)))),
        Err(DesignError::NonFinite { what: "C12", .. })
    ));
    assert!(matches!(
        design(&with_c12(Mat::zeros(1, 1))),
        Err(DesignError::Singular { what: "C12", .. })
    ));
    // Errors of the regular form and of the placement pass through unchanged.
    assert!(matches!(
        design_switching_surface(
            a.as_ref(),
            Mat::<f64>::zeros(2, 1).as_ref(),
            &poles,
            &SwitchingSurfaceOptions::default()
        ),
        Err(DesignError::RankDeficient { what: "B", .. })
    ));
    let swap = SwitchingSurfaceOptions {
        transform: Some(mat(&[&[0.0, 1.0], &[1.0, 0.0]])),
        ..SwitchingSurfaceOptions::default()
    };
    assert!(matches!(
        design(&swap),
        Err(DesignError::NotRegularForm { n_zero_rows: 1, .. })
    ));
    assert!(matches!(
        design_switching_surface(
            a.as_ref(),
            b.as_ref(),
            &real(&[-2.0, -3.0]),
            &SwitchingSurfaceOptions::default()
        ),
        Err(DesignError::PoleCountMismatch {
            requested: 2,
            assignable: 1,
            n_states: 1
        })
    ));
    let exact = SwitchingSurfaceOptions {
        placement: PlacementOptions {
            tolerance: 1e-300,
            ..PlacementOptions::default()
        },
        ..SwitchingSurfaceOptions::default()
    };
    // −2.5 is not exactly representable after the regular-form rotation: rounding alone
    // misses it by more than 1e-300.
    let third = mat(&[&[0.3, 1.0, 0.0], &[0.0, 0.1, 1.0], &[-1.0, -2.0, -3.0]]);
    let b3 = mat(&[&[0.2], &[0.7], &[1.0]]);
    assert!(matches!(
        design_switching_surface(third.as_ref(), b3.as_ref(), &real(&[-2.5, -3.5]), &exact),
        Err(DesignError::PlacementInaccurate { tolerance, .. }) if tolerance == 1e-300
    ));
    // n = m: the reduced order is 0 and no pole can be requested.
    let eye = Mat::<f64>::identity(2, 2);
    assert!(matches!(
        design_switching_surface(
            a.as_ref(),
            eye.as_ref(),
            &poles,
            &SwitchingSurfaceOptions::default()
        ),
        Err(DesignError::PoleCountMismatch {
            requested: 1,
            assignable: 0,
            n_states: 0
        })
    ));
}

#[test]
fn zero_dynamics_zeros_checks_shape_and_cb() {
    let (a, b) = double_integrator();
    let two_outputs = StateSpace::from_pair(a.clone(), b.clone()).unwrap();
    assert!(matches!(
        zero_dynamics_zeros(&two_outputs),
        Err(DesignError::DimensionMismatch {
            what: "C",
            expected_rows: 1,
            rows: 2,
            ..
        })
    ));
    // C = [1 0]: CB = 0, the relative degree is 2.
    let position = StateSpace::strictly_proper(a, b, mat(&[&[1.0, 0.0]])).unwrap();
    assert!(matches!(
        zero_dynamics_zeros(&position),
        Err(DesignError::Singular { what: "CB", .. })
    ));
}

#[test]
fn placement_checks_a_b_and_rank_options() {
    let (a, b) = double_integrator();
    let opts = PlacementOptions::default();
    let poles = real(&[-1.0, -2.0]);
    assert!(matches!(
        place_poles(Mat::<f64>::zeros(2, 1).as_ref(), b.as_ref(), &poles, &opts),
        Err(DesignError::NotSquare { what: "A", .. })
    ));
    assert!(matches!(
        place_poles(
            Mat::<f64>::zeros(0, 0).as_ref(),
            Mat::<f64>::zeros(0, 1).as_ref(),
            &[0.0; 0],
            &opts
        ),
        Err(DesignError::Empty { what: "A" })
    ));
    assert!(matches!(
        place_poles(with_nan(2, 2, (1, 0)).as_ref(), b.as_ref(), &poles, &opts),
        Err(DesignError::NonFinite {
            what: "A",
            row: 1,
            col: 0,
            ..
        })
    ));
    assert!(matches!(
        place_poles(a.as_ref(), with_nan(2, 1, (0, 0)).as_ref(), &poles, &opts),
        Err(DesignError::NonFinite { what: "B", .. })
    ));
    let bad_rank = PlacementOptions {
        rank: RankOptions {
            relative_tolerance: Some(-1.0),
            ..Default::default()
        },
        ..PlacementOptions::default()
    };
    assert!(matches!(
        place_poles(a.as_ref(), b.as_ref(), &poles, &bad_rank),
        Err(DesignError::InvalidOption {
            name: "relative_tolerance",
            ..
        })
    ));
    // The observer reports bad A and C in their own names and indices.
    let c = mat(&[&[1.0, 0.0]]);
    assert!(matches!(
        place_observer(with_nan(2, 2, (1, 0)).as_ref(), c.as_ref(), &poles, &opts),
        Err(DesignError::NonFinite {
            what: "A",
            row: 1,
            col: 0,
            ..
        })
    ));
    assert!(matches!(
        place_observer(a.as_ref(), Mat::<f64>::zeros(0, 2).as_ref(), &poles, &opts),
        Err(DesignError::Empty { what: "C" })
    ));
    assert!(matches!(
        place_observer(a.as_ref(), c.as_ref(), &real(&[-1.0, -1.0]), &opts),
        Err(DesignError::PoleMultiplicity { rank_b: 1, .. })
    ));
}
