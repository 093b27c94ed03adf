//! The model-following law against its reaching condition: for random plants inside the
//! bounds, random states and inputs, `Ṡ` is computed directly from the true dynamics (eq. A.4)
//! and must satisfy `S_i Ṡ_i ≤ −η |S_i|`. This checks the derivation, not the code's formula.

use nalgebra::{SMatrix, SVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vs_control::ControlError;
use vs_control::model_following::design::ModelFollowingOptions;
use vs_control::model_following::{
    ModelFollowingMeasurement, SwitchingFunction, UncertainPlant, design_model_following,
};
use vs_design::Mat;
use vs_design::dense::from_static;

const N: usize = 4;
const M: usize = 2;

fn random_matrix<const R: usize, const C: usize>(
    rng: &mut ChaCha8Rng,
    scale: f64,
) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|_, _| rng.random_range(-scale..scale))
}

#[test]
fn reaching_condition_holds_for_every_plant_in_the_box() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let a_hat: SMatrix<f64, N, N> = random_matrix(&mut rng, 2.0);
    let b_hat = SMatrix::<f64, N, M>::from_row_slice(&[0.0, 0.0, 0.0, 0.0, 1.0, 0.2, -0.3, 1.5]);
    let d = SMatrix::<f64, N, 1>::from_row_slice(&[1.0, 0.0, 0.5, 0.0]);
    let a_m: SMatrix<f64, N, N> = random_matrix(&mut rng, 2.0);
    let b_m = SMatrix::<f64, N, 1>::from_row_slice(&[0.0, 0.0, 1.0, 0.5]);
    let c = SMatrix::<f64, M, N>::from_row_slice(&[1.0, 0.5, 1.0, 0.0, 0.2, 1.0, 0.0, 1.0]);
    let rel_a = 0.2;
    let rel_b = 0.1;
    let f_bar = 0.3;
    let plant = UncertainPlant::with_relative_bounds(
        from_static(&a_hat),
        from_static(&b_hat),
        from_static(&d),
        rel_a,
        rel_b,
        vec![f_bar],
    )
    .unwrap();
    let eta = 0.5;
    let options = ModelFollowingOptions {
        eta,
        ..ModelFollowingOptions::default()
    };
    let design = design_model_following(
        &plant,
        from_static(&a_m).as_ref(),
        from_static(&b_m).as_ref(),
        from_static(&c).as_ref(),
        &options,
    )
    .unwrap();
    assert!(design.beta() < 1.0);
    let mut ctrl = design.controller::<N, M, 1, 1>(1e-3).unwrap();
    let mut checked = 0;
    for _ in 0..2000 {
        // A plant inside the box: each entry moved by at most its bound.
        let a_p = a_hat.map(|x| x * (1.0 + rel_a * rng.random_range(-1.0..1.0)));
        let b_p = b_hat.map(|x| x * (1.0 + rel_b * rng.random_range(-1.0..1.0)));
        let x_m: SVector<f64, N> = random_matrix(&mut rng, 3.0);
        let x_p: SVector<f64, N> = random_matrix(&mut rng, 3.0);
        let r: SVector<f64, 1> = random_matrix(&mut rng, 2.0);
        let f: SVector<f64, 1> = random_matrix(&mut rng, 1.0);
        let f_hat = f + SVector::<f64, 1>::new(f_bar * rng.random_range(-1.0..1.0));
        let meas = ModelFollowingMeasurement { x_m, x_p, r, f_hat };
        let u = ctrl.control(&meas);
        // True error dynamics, eq. A.3, and Ṡ = C ė.
        let e_dot = a_m * x_m + b_m * r - (a_p * x_p + b_p * u + d * f);
        let s = c * (x_m - x_p);
        let s_dot = c * e_dot;
        for i in 0..M {
            if s[i].abs() > 1e-9 {
                // Rounding slack: 1e-9 relative to the size of the terms.
                let slack = 1e-9 * (1.0 + s_dot[i].abs()) * s[i].abs();
                assert!(
                    s[i] * s_dot[i] <= -eta * s[i].abs() + slack,
                    "S Ṡ = {} > −η|S| = {}",
                    s[i] * s_dot[i],
                    -eta * s[i].abs()
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 3000);
}

#[test]
fn bad_designs_are_refused() {
    let a = Mat::<f64>::identity(2, 2);
    let b = Mat::from_fn(2, 1, |i, _| i as f64);
    let d = Mat::from_fn(2, 1, |i, _| if i == 0 { 1.0 } else { 0.0 });
    // B uncertainty as large as B itself: β ≥ 1.
    let plant =
        UncertainPlant::with_relative_bounds(a.clone(), b.clone(), d.clone(), 0.1, 1.0, vec![0.0])
            .unwrap();
    let c = Mat::from_fn(1, 2, |_, j| 1.0 + j as f64);
    assert!(matches!(
        design_model_following(
            &plant,
            a.as_ref(),
            b.as_ref(),
            c.as_ref(),
            &ModelFollowingOptions::default()
        ),
        Err(ControlError::InputUncertaintyTooLarge { .. })
    ));
    // Singular CB.
    let plant =
        UncertainPlant::with_relative_bounds(a.clone(), b.clone(), d.clone(), 0.1, 0.1, vec![0.0])
            .unwrap();
    let c_bad = Mat::from_fn(1, 2, |_, j| if j == 0 { 1.0 } else { 0.0 });
    assert!(matches!(
        design_model_following(
            &plant,
            a.as_ref(),
            b.as_ref(),
            c_bad.as_ref(),
            &ModelFollowingOptions::default()
        ),
        Err(ControlError::Design(vs_design::DesignError::Singular {
            what: "CB",
            ..
        }))
    ));
    // Bad options and bounds.
    let opts = ModelFollowingOptions {
        eta: 0.0,
        ..ModelFollowingOptions::default()
    };
    assert!(matches!(
        design_model_following(&plant, a.as_ref(), b.as_ref(), c.as_ref(), &opts),
        Err(ControlError::InvalidParameter { name: "eta", .. })
    ));
    let opts = ModelFollowingOptions {
        switching: SwitchingFunction::BoundaryLayer { width: -1.0 },
        ..ModelFollowingOptions::default()
    };
    assert!(matches!(
        design_model_following(&plant, a.as_ref(), b.as_ref(), c.as_ref(), &opts),
        Err(ControlError::InvalidParameter {
            name: "boundary layer width",
            ..
        })
    ));
    let mut neg = Mat::<f64>::zeros(2, 2);
    neg[(1, 0)] = -0.1;
    assert!(matches!(
        UncertainPlant::new(
            a.clone(),
            b.clone(),
            d.clone(),
            neg,
            Mat::zeros(2, 1),
            vec![0.0]
        ),
        Err(ControlError::InvalidBound {
            what: "a_bound",
            row: 1,
            col: 0,
            ..
        })
    ));
    let upper = Mat::<f64>::zeros(2, 2);
    assert!(matches!(
        UncertainPlant::from_intervals(
            a.as_ref(),
            upper.as_ref(),
            b.as_ref(),
            b.as_ref(),
            d.clone(),
            vec![0.0]
        ),
        Err(ControlError::InvertedBounds {
            what: "A_p",
            row: 0,
            col: 0,
            ..
        })
    ));
    assert!(matches!(
        UncertainPlant::with_relative_bounds(a, b, d, f64::NAN, 0.0, vec![0.0]),
        Err(ControlError::InvalidParameter { name: "rel_a", .. })
    ));
}

#[test]
fn boundary_layer_saturates() {
    let s = SwitchingFunction::BoundaryLayer { width: 0.5 };
    assert_eq!(s.apply(0.25), 0.5);
    assert_eq!(s.apply(-3.0), -1.0);
    assert_eq!(SwitchingFunction::Sign.apply(-1e-300), -1.0);
    assert_eq!(SwitchingFunction::Sign.apply(0.0), 0.0);
}

#[test]
fn design_from_poles_gives_the_requested_sliding_motion() {
    use vs_control::model_following::design_model_following_from_poles;
    use vs_design::Complex64;
    use vs_design::dense::relative_spectrum_distance;
    use vs_design::switching_surface::SwitchingSurfaceOptions;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let a_m: SMatrix<f64, N, N> = random_matrix(&mut rng, 2.0);
    let b_hat = SMatrix::<f64, N, M>::from_row_slice(&[0.0, 0.0, 0.0, 0.0, 1.0, 0.2, -0.3, 1.5]);
    let b_m = SMatrix::<f64, N, 1>::from_row_slice(&[0.0, 0.0, 1.0, 0.5]);
    let d = SMatrix::<f64, N, 1>::from_row_slice(&[1.0, 0.0, 0.0, 0.0]);
    let plant = UncertainPlant::with_relative_bounds(
        from_static(&a_m),
        from_static(&b_hat),
        from_static(&d),
        0.1,
        0.05,
        vec![0.1],
    )
    .unwrap();
    let poles = [Complex64::new(-2.0, 1.0), Complex64::new(-2.0, -1.0)];
    let (surface, design) = design_model_following_from_poles(
        &plant,
        from_static(&a_m).as_ref(),
        from_static(&b_m).as_ref(),
        &poles,
        &SwitchingSurfaceOptions::default(),
        &ModelFollowingOptions::default(),
    )
    .unwrap();
    // The sliding eigenvalues recomputed from the final C on (A_m, B̂_p) (an eigenvalue
    // computation independent of the placement) are the requested ones.
    let s = design.sliding_on_model().sliding_eigenvalues();
    assert!(relative_spectrum_distance(s, &poles) < 1e-8, "{s:?}");
    assert_eq!(surface.c(), design.c());
}
