//! The quadratic-minimisation surface against scipy's solution of the reduced Riccati
//! equation on the regular-form blocks (values from `tests/reference/quadratic_surface.py`),
//! and its refusals.

use crate::quadratic_surface_reference_data::CASES;
use crate::support::independent_eigenvalues;
use faer::Mat;
use vs_design::dense::{from_rows, relative_spectrum_distance};
use vs_design::quadratic_surface::{QuadraticSurfaceOptions, design_quadratic_surface};
use vs_design::{Complex64, DesignError};

#[test]
fn surfaces_match_scipy_on_the_regular_form_blocks() {
    for case in CASES {
        let a = from_rows("A", case.a).unwrap();
        let b = from_rows("B", case.b).unwrap();
        let q = from_rows("Q", case.q).unwrap();
        let n = a.nrows();
        // B = [0; B2]: M = I is a regular-form transformation, as in the script.
        let options = QuadraticSurfaceOptions {
            transform: Some(Mat::identity(n, n)),
            ..QuadraticSurfaceOptions::default()
        };
        let s = design_quadratic_surface(a.as_ref(), b.as_ref(), q.as_ref(), &options).unwrap();
        let c_ref = from_rows("C", case.c).unwrap();
        // Both CAREs are well conditioned here (κ below 1e3), so C agrees to ~1e-12.
        let diff = (s.c() - &c_ref).norm_l2() / c_ref.norm_l2();
        assert!(diff < 1e-11, "{}: ΔC {diff:.3e}", case.name);
        let expected: Vec<Complex64> = case
            .sliding_eigenvalues
            .iter()
            .map(|&(re, im)| Complex64::new(re, im))
            .collect();
        assert!(relative_spectrum_distance(s.sliding_eigenvalues(), &expected) < 1e-10);
        // The sliding eigenvalues equal the reduced LQ closed loop's …
        assert!(s.check_distance() < 1e-10, "{}", case.name);
        // … and nalgebra's eigenvalues of A11 − A12 K, computed here.
        let k = s.regular_form().n_reduced();
        let reduced = s.regular_form().a11() - s.regular_form().a12() * s.k();
        let ind = independent_eigenvalues(reduced.as_ref());
        assert!(relative_spectrum_distance(&ind, &expected) < 1e-10);
        assert_eq!(ind.len(), k);
        assert!(s.reduced_lqr().relative_residual() < 1e-14);
    }
}

#[test]
fn the_qr_regular_form_gives_the_same_sliding_motion() {
    // The optimal sliding motion does not depend on the choice of M.
    for case in CASES {
        let a = from_rows("A", case.a).unwrap();
        let b = from_rows("B", case.b).unwrap();
        let q = from_rows("Q", case.q).unwrap();
        let s = design_quadratic_surface(
            a.as_ref(),
            b.as_ref(),
            q.as_ref(),
            &QuadraticSurfaceOptions::default(),
        )
        .unwrap();
        let expected: Vec<Complex64> = case
            .sliding_eigenvalues
            .iter()
            .map(|&(re, im)| Complex64::new(re, im))
            .collect();
        assert!(relative_spectrum_distance(s.sliding_eigenvalues(), &expected) < 1e-9);
    }
}

#[test]
fn refusals() {
    let a = from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]]).unwrap();
    let b = from_rows("B", &[&[0.0], &[1.0]]).unwrap();
    let o = QuadraticSurfaceOptions {
        transform: Some(Mat::identity(2, 2)),
        ..QuadraticSurfaceOptions::default()
    };
    let e = design_quadratic_surface(
        a.as_ref(),
        b.as_ref(),
        Mat::<f64>::identity(3, 3).as_ref(),
        &o,
    )
    .unwrap_err();
    assert!(
        matches!(e, DesignError::DimensionMismatch { what: "Q", .. }),
        "{e}"
    );
    let mut q = Mat::<f64>::identity(2, 2);
    q[(0, 1)] = f64::NAN;
    let e = design_quadratic_surface(a.as_ref(), b.as_ref(), q.as_ref(), &o).unwrap_err();
    assert!(matches!(e, DesignError::NonFinite { what: "Q", .. }), "{e}");
    // Q that does not weigh y2: Q22 = 0.
    let q = from_rows("Q", &[&[1.0, 0.0], &[0.0, 0.0]]).unwrap();
    let e = design_quadratic_surface(a.as_ref(), b.as_ref(), q.as_ref(), &o).unwrap_err();
    assert!(
        matches!(e, DesignError::NotPositiveDefinite { what: "Q22", .. }),
        "{e}"
    );
    // n = m: nothing slides.
    let i2 = Mat::<f64>::identity(2, 2);
    let e = design_quadratic_surface(
        a.as_ref(),
        i2.as_ref(),
        i2.as_ref(),
        &QuadraticSurfaceOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, DesignError::Empty { what: "A11" }), "{e}");
    // (A11, A12) = (1, 0) is not stabilisable.
    let a = from_rows("A", &[&[1.0, 0.0], &[0.0, 0.0]]).unwrap();
    let e = design_quadratic_surface(a.as_ref(), b.as_ref(), i2.as_ref(), &o).unwrap_err();
    assert!(matches!(e, DesignError::Unstabilisable { .. }), "{e}");
}
