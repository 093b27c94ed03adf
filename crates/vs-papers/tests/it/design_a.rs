//! Paper A's design example (section 5): the reduced reference model, the printed M, poles
//! {−4, −6}; the C that the stated procedure gives, and the sliding eigenvalues of the
//! printed C. Reference values from `tests/reference/paper_a_design.py` (numpy/scipy).

use vs_design::dense::{from_rows, relative_spectrum_distance};
use vs_design::placement::PlacementOptions;
use vs_design::regular_form::{RegularForm, RegularFormOptions};
use vs_design::sliding::sliding_mode_analysis;
use vs_design::switching_surface::{SwitchingSurfaceOptions, design_switching_surface};
use vs_design::{Complex64, Mat};

use crate::reference::paper_a_design as reference;

/// The printed reference model (A_m, B_m) of section 5.
fn model() -> (Mat<f64>, Mat<f64>) {
    let a = from_rows(
        "A_m",
        &[
            &[0.0, -1.0, 0.0, 0.0, 0.0],
            &[0.0, -0.5336, 0.0, 5.769, 24.46],
            &[0.0, -0.5336, 0.0, 5.769, 24.46],
            &[0.0, -120.0, 0.0, -120.0, -5497.8],
            &[0.0, 0.0, 0.0, 0.0, -1.0],
        ],
    )
    .unwrap();
    let b = from_rows("B_m", &[&[0.0], &[0.0], &[0.0], &[100.0], &[0.0]]).unwrap();
    (a, b)
}

/// The reduced model on the states [x1, x2, x4, x5] (x3 duplicates x2).
fn reduced_model() -> (Mat<f64>, Mat<f64>) {
    let (a, b) = model();
    let keep = [0usize, 1, 3, 4];
    let ar = Mat::from_fn(4, 4, |i, j| a[(keep[i], keep[j])]);
    let br = Mat::from_fn(4, 1, |i, _| b[(keep[i], 0)]);
    (ar, br)
}

fn printed_m() -> Mat<f64> {
    from_rows(
        "M",
        &[
            &[1.0, 0.0, 0.0, 0.0],
            &[0.0, 1.0, 0.0, 0.0],
            &[0.0, 0.0, 0.0, 1.0],
            &[0.0, 0.0, 1.0, 0.0],
        ],
    )
    .unwrap()
}

fn pairs(v: &[(f64, f64)]) -> Vec<Complex64> {
    v.iter().map(|&(re, im)| Complex64::new(re, im)).collect()
}

#[test]
fn printed_m_gives_the_printed_regular_form() {
    let (a, b) = reduced_model();
    let rf = RegularForm::with_transform(
        a.as_ref(),
        b.as_ref(),
        printed_m().as_ref(),
        &RegularFormOptions::default(),
    )
    .unwrap();
    // The printed MAM⁻¹ of section 5.
    let printed = from_rows(
        "MAM^-1",
        &[
            &[0.0, -1.0, 0.0, 0.0],
            &[0.0, -0.5336, 24.46, 5.769],
            &[0.0, 0.0, -1.0, 0.0],
            &[0.0, -120.0, -5497.8, -120.0],
        ],
    )
    .unwrap();
    assert_eq!(rf.a_transformed(), printed.as_ref());
    assert_eq!(rf.b2()[(0, 0)], 100.0);
}

#[test]
fn computed_c_for_poles_minus_4_and_minus_6() {
    let (a, b) = reduced_model();
    let options = SwitchingSurfaceOptions {
        transform: Some(printed_m()),
        ..SwitchingSurfaceOptions::default()
    };
    let poles = [Complex64::new(-4.0, 0.0), Complex64::new(-6.0, 0.0)];
    let surface = design_switching_surface(a.as_ref(), b.as_ref(), &poles, &options).unwrap();
    // The field-current mode x5 is uncontrollable in (A11, A12) and stays at −1.
    let placement = surface.placement().unwrap();
    assert_eq!(placement.uncontrollable_modes().len(), 1);
    assert!((placement.uncontrollable_modes()[0] - Complex64::new(-1.0, 0.0)).norm() < 1e-12);
    // C against scipy's place_poles on the controllable part (SISO: the gain is unique).
    // Tolerance 1e-9 relative: both solve the same 2×2 problem in double precision.
    for (j, want) in reference::C_REDUCED_COMPUTED.iter().enumerate() {
        let got = surface.c()[(0, j)];
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "C[{j}] = {got}, reference {want}"
        );
    }
    for (j, want) in reference::C11_COMPUTED.iter().enumerate() {
        let got = surface.c11()[(0, j)];
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "C11[{j}] = {got}, reference {want}"
        );
    }
    // Sliding eigenvalues recomputed from the final C against numpy's.
    let want = pairs(&reference::SLIDING_REDUCED_COMPUTED);
    assert!(relative_spectrum_distance(surface.sliding().sliding_eigenvalues(), &want) < 1e-9);
}

#[test]
fn printed_c_has_the_sliding_eigenvalues_numpy_finds() {
    let printed_c = from_rows("C", &[&[-0.545, -0.398, -0.398, 1.0, 0.0]]).unwrap();
    let keep = [0usize, 1, 3, 4];
    let c_reduced = Mat::from_fn(1, 4, |_, j| printed_c[(0, keep[j])]);
    let (ar, br) = reduced_model();
    let s = sliding_mode_analysis(ar.as_ref(), br.as_ref(), c_reduced.as_ref()).unwrap();
    let want = pairs(&reference::SLIDING_PRINTED_C_REDUCED);
    assert!(relative_spectrum_distance(s.sliding_eigenvalues(), &want) < 1e-9);
    // The printed C does not give the poles −4 and −6 it claims: on the reduced model its
    // sliding motion has a complex pair in the right half-plane.
    assert!(s.sliding_eigenvalues().iter().any(|l| l.re > 0.0));

    let (am, bm) = model();
    let s5 = sliding_mode_analysis(am.as_ref(), bm.as_ref(), printed_c.as_ref()).unwrap();
    let want5 = pairs(&reference::SLIDING_PRINTED_C_MODEL);
    assert!(relative_spectrum_distance(s5.sliding_eigenvalues(), &want5) < 1e-9);

    // And on the printed plant (A_p, B_p).
    let ap = from_rows(
        "A_p",
        &[
            &[0.0, -1.0, 0.0, 0.0, 0.0],
            &[0.0, -11.76, 11.3, 0.0, 0.0],
            &[0.0, -0.355, 0.0, 6.197, 27.268],
            &[0.0, -120.0, 0.0, -133.33, -6666.66],
            &[0.0, 0.0, 0.0, 0.0, -1.0],
        ],
    )
    .unwrap();
    let bp = from_rows("B_p", &[&[0.0], &[0.0], &[0.0], &[111.11], &[0.0]]).unwrap();
    let sp = sliding_mode_analysis(ap.as_ref(), bp.as_ref(), printed_c.as_ref()).unwrap();
    let want_p = pairs(&reference::SLIDING_PRINTED_C_PLANT);
    assert!(relative_spectrum_distance(sp.sliding_eigenvalues(), &want_p) < 1e-9);
}

#[test]
fn asking_to_move_the_field_mode_is_refused() {
    let (a, b) = reduced_model();
    let options = SwitchingSurfaceOptions {
        transform: Some(printed_m()),
        placement: PlacementOptions::default(),
        ..SwitchingSurfaceOptions::default()
    };
    let poles = [
        Complex64::new(-4.0, 0.0),
        Complex64::new(-6.0, 0.0),
        Complex64::new(-8.0, 0.0),
    ];
    assert!(matches!(
        design_switching_surface(a.as_ref(), b.as_ref(), &poles, &options),
        Err(vs_design::DesignError::UncontrollableModeMoved { .. })
    ));
}
