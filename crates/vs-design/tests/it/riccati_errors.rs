//! Every refusal of `solve_care` and `lqr` that the reference suite does not reach.

use faer::Mat;
use vs_design::DesignError;
use vs_design::dense::from_rows;
use vs_design::riccati::{CareOptions, lqr, solve_care};

fn m(rows: &[&[f64]]) -> Mat<f64> {
    from_rows("test", rows).unwrap()
}

fn care(a: &Mat<f64>, b: &Mat<f64>, q: &Mat<f64>, r: &Mat<f64>) -> DesignError {
    solve_care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        &CareOptions::default(),
    )
    .unwrap_err()
}

#[test]
fn shapes_and_finiteness() {
    let a = m(&[&[0.0, 1.0], &[0.0, 0.0]]);
    let b = m(&[&[0.0], &[1.0]]);
    let q = Mat::<f64>::identity(2, 2);
    let r = m(&[&[1.0]]);
    let e = care(&Mat::zeros(2, 3), &b, &q, &r);
    assert!(matches!(e, DesignError::NotSquare { what: "A", .. }), "{e}");
    let e = care(&Mat::zeros(0, 0), &b, &q, &r);
    assert!(matches!(e, DesignError::Empty { what: "A" }), "{e}");
    let e = care(&a, &Mat::zeros(2, 0), &q, &r);
    assert!(matches!(e, DesignError::Empty { what: "B" }), "{e}");
    let e = care(&a, &Mat::zeros(3, 1), &q, &r);
    assert!(
        matches!(e, DesignError::DimensionMismatch { what: "B", .. }),
        "{e}"
    );
    let e = care(&a, &b, &Mat::identity(3, 3), &r);
    assert!(
        matches!(e, DesignError::DimensionMismatch { what: "Q", .. }),
        "{e}"
    );
    let e = care(&a, &b, &q, &Mat::identity(2, 2));
    assert!(
        matches!(e, DesignError::DimensionMismatch { what: "R", .. }),
        "{e}"
    );
    let mut bad = q.clone();
    bad[(1, 0)] = f64::NAN;
    let e = care(&a, &b, &bad, &r);
    assert!(
        matches!(
            e,
            DesignError::NonFinite {
                what: "Q",
                row: 1,
                col: 0,
                ..
            }
        ),
        "{e}"
    );
    let mut r_inf = r.clone();
    r_inf[(0, 0)] = f64::INFINITY;
    let e = care(&a, &b, &q, &r_inf);
    assert!(matches!(e, DesignError::NonFinite { what: "R", .. }), "{e}");
}

#[test]
fn weights_must_be_symmetric_and_definite() {
    let a = m(&[&[0.0, 1.0], &[0.0, 0.0]]);
    let b = m(&[&[0.0], &[1.0]]);
    let r = m(&[&[1.0]]);
    let e = care(&a, &b, &m(&[&[1.0, 0.5], &[0.0, 1.0]]), &r);
    assert!(
        matches!(e, DesignError::NotSymmetric { what: "Q", .. }),
        "{e}"
    );
    let e = care(&a, &b, &m(&[&[1.0, 0.0], &[0.0, -1e-3]]), &r);
    assert!(
        matches!(e, DesignError::NotPositiveSemidefinite { what: "Q", min_eigenvalue, .. } if (min_eigenvalue + 1e-3).abs() < 1e-15),
        "{e}"
    );
    let q = Mat::<f64>::identity(2, 2);
    let e = care(&a, &b, &q, &m(&[&[0.0]]));
    assert!(
        matches!(e, DesignError::NotPositiveDefinite { what: "R", .. }),
        "{e}"
    );
    let b2 = m(&[&[1.0, 0.0], &[0.0, 1.0]]);
    let e = care(&a, &b2, &q, &m(&[&[1.0, 2.0], &[2.0, 1.0]]));
    assert!(
        matches!(e, DesignError::NotPositiveDefinite { what: "R", min_eigenvalue, .. } if (min_eigenvalue + 1.0).abs() < 1e-12),
        "{e}"
    );
    let e = care(&a, &b2, &q, &m(&[&[1.0, 2.0], &[0.0, 1.0]]));
    assert!(
        matches!(e, DesignError::NotSymmetric { what: "R", .. }),
        "{e}"
    );
}

#[test]
fn options_are_validated_and_lqr_forwards_the_refusals() {
    let a = m(&[&[0.0, 1.0], &[0.0, 0.0]]);
    let b = m(&[&[0.0], &[1.0]]);
    let q = Mat::<f64>::identity(2, 2);
    let r = m(&[&[1.0]]);
    for (options, name) in [
        (
            CareOptions {
                imaginary_axis_tolerance: f64::NAN,
                ..CareOptions::default()
            },
            "imaginary_axis_tolerance",
        ),
        (
            CareOptions {
                symmetry_tolerance: -1.0,
                ..CareOptions::default()
            },
            "symmetry_tolerance",
        ),
        (
            CareOptions {
                definiteness_tolerance: f64::INFINITY,
                ..CareOptions::default()
            },
            "definiteness_tolerance",
        ),
    ] {
        let e = solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), &options).unwrap_err();
        assert!(
            matches!(e, DesignError::InvalidOption { name: n, .. } if n == name),
            "{e}"
        );
    }
    let e = lqr(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        m(&[&[-1.0]]).as_ref(),
        &CareOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(e, DesignError::NotPositiveDefinite { what: "R", .. }),
        "{e}"
    );
    // An uncontrollable mode exactly on the axis is unstabilisable (Re λ ≥ 0).
    let e = lqr(
        m(&[&[0.0, 0.0], &[0.0, -1.0]]).as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        &CareOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(e, DesignError::Unstabilisable { mode } if mode.re == 0.0),
        "{e}"
    );
}

#[test]
fn stable_uncontrollable_modes_and_zero_weight_are_accepted() {
    // A stable A, Q = 0: X = 0, K = 0, and the closed loop is A itself.
    let a = m(&[&[-1.0, 0.0], &[0.0, -2.0]]);
    let b = m(&[&[0.0], &[1.0]]);
    let lq = lqr(
        a.as_ref(),
        b.as_ref(),
        Mat::<f64>::zeros(2, 2).as_ref(),
        m(&[&[1.0]]).as_ref(),
        &CareOptions::default(),
    )
    .unwrap();
    assert!(lq.x().norm_l2() < 1e-15 && lq.gain().norm_l2() < 1e-15);
    assert!((lq.closed_loop_poles()[0].re + 2.0).abs() < 1e-14);
    assert!((lq.closed_loop_poles()[1].re + 1.0).abs() < 1e-14);
}
