//! Property tests of the regular form and of the switching-surface design on random
//! controllable systems (seeded).

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use vs_design::dense::{eigenvalues, relative_spectrum_distance};
use vs_design::regular_form::RegularForm;
use vs_design::switching_surface::{SwitchingSurfaceOptions, design_switching_surface};
use vs_design::{Complex64, Mat};

fn runner(cases: u32) -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]),
    )
}

/// (n, m, entries of A, entries of B) with n in 2..=12, m in 1..=min(3, n − 1).
fn system() -> impl Strategy<Value = (usize, usize, Vec<f64>, Vec<f64>)> {
    (2usize..=12)
        .prop_flat_map(|n| (Just(n), 1usize..=(n - 1).min(3)))
        .prop_flat_map(|(n, m)| {
            (
                Just(n),
                Just(m),
                proptest::collection::vec(-2.0f64..2.0, n * n),
                proptest::collection::vec(-2.0f64..2.0, n * m),
            )
        })
}

fn to_mats(n: usize, m: usize, a: &[f64], b: &[f64]) -> (Mat<f64>, Mat<f64>) {
    (
        Mat::from_fn(n, n, |i, j| a[i * n + j]),
        Mat::from_fn(n, m, |i, j| b[i * m + j]),
    )
}

#[test]
fn regular_form_zeros_and_spectrum() {
    runner(64)
        .run(&system(), |(n, m, a, b)| {
            let (a, b) = to_mats(n, m, &a, &b);
            let rf = RegularForm::from_qr(a.as_ref(), b.as_ref()).unwrap();
            let mb = rf.transform() * b.as_ref();
            let scale = b.norm_l2();
            // Orthogonal M: the top rows vanish to a few ulps of ‖B‖.
            for j in 0..m {
                for i in 0..n - m {
                    prop_assert!(mb[(i, j)].abs() <= 1e-14 * scale * n as f64);
                }
            }
            let e1 = eigenvalues(a.as_ref()).unwrap();
            let e2 = eigenvalues(rf.a_transformed()).unwrap();
            // An orthogonal similarity preserves eigenvalues up to their condition; random
            // matrices of this size are well conditioned enough for 1e-9.
            prop_assert!(relative_spectrum_distance(&e2, &e1) < 1e-9);
            Ok(())
        })
        .unwrap();
}

#[test]
fn designed_surfaces_have_the_requested_sliding_poles() {
    let refused = std::cell::Cell::new(0u32);
    let cases = 48;
    runner(cases)
        .run(&system(), |(n, m, a, b)| {
            let (a, b) = to_mats(n, m, &a, &b);
            let k = n - m;
            let poles: Vec<Complex64> = (0..k)
                .map(|i| Complex64::new(-1.0 - i as f64 * 0.7, 0.0))
                .collect();
            let surface = design_switching_surface(
                a.as_ref(),
                b.as_ref(),
                &poles,
                &SwitchingSurfaceOptions::default(),
            );
            // Random pairs are controllable with probability one; a rare ill-conditioned
            // draw is refused with a typed error, never a wrong C.
            match surface {
                Ok(surface) => {
                    let s = surface.sliding().sliding_eigenvalues();
                    prop_assert!(relative_spectrum_distance(s, &poles) < 1e-6);
                }
                Err(_) => refused.set(refused.get() + 1),
            }
            Ok(())
        })
        .unwrap();
    // At most one draw in eight may be refused as ill-conditioned.
    assert!(
        refused.get() * 8 <= cases,
        "{} of {cases} refused",
        refused.get()
    );
}
