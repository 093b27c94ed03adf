//! Pole placement against scipy.signal.place_poles (values from `tests/reference/placement.py`).

use crate::placement_reference_data::CASES;
use crate::support::{closed_loop, independent_eigenvalues, relative_error};
use vs_design::Complex64;
use vs_design::dense::from_rows;
use vs_design::placement::{PlacementMethod, PlacementOptions, place_poles};

fn complex(p: &[(f64, f64)]) -> Vec<Complex64> {
    p.iter().map(|&(re, im)| Complex64::new(re, im)).collect()
}

#[test]
fn single_input_gains_match_scipy() {
    for case in CASES.iter().filter(|c| c.b[0].len() == 1) {
        let a = from_rows("A", case.a).unwrap();
        let b = from_rows("B", case.b).unwrap();
        let poles = complex(case.poles);
        for method in [
            PlacementMethod::Auto,
            PlacementMethod::Ackermann,
            PlacementMethod::Robust,
        ] {
            let options = PlacementOptions {
                method,
                ..PlacementOptions::default()
            };
            let p = place_poles(a.as_ref(), b.as_ref(), &poles, &options).unwrap();
            let k = p.gain();
            let norm: f64 = case.gain[0].iter().map(|x| x * x).sum::<f64>().sqrt();
            for (j, &expected) in case.gain[0].iter().enumerate() {
                // The single-input gain is unique; scipy's own closed loop misses its poles by
                // ~1e-13 relative, so 1e-9 of ‖K‖ leaves room for both sides' rounding.
                assert!(
                    (k[(0, j)] - expected).abs() <= 1e-9 * norm,
                    "{} {method:?}: K[{j}] = {} vs scipy {expected}",
                    case.name,
                    k[(0, j)]
                );
            }
        }
    }
}

#[test]
fn multi_input_placements_are_as_robust_as_scipy() {
    for case in CASES.iter().filter(|c| c.b[0].len() > 1) {
        let a = from_rows("A", case.a).unwrap();
        let b = from_rows("B", case.b).unwrap();
        let poles = complex(case.poles);
        let p = place_poles(a.as_ref(), b.as_ref(), &poles, &PlacementOptions::default()).unwrap();
        assert_eq!(p.method(), PlacementMethod::Robust);
        let ev = independent_eigenvalues(closed_loop(a.as_ref(), b.as_ref(), p.gain()).as_ref());
        let err = relative_error(&ev, &poles);
        let scipy_err = relative_error(&complex(case.achieved), &poles);
        // Repeated poles are met to ~√ε by any eigen-solver; distinct ones to ~1e-13.
        let bound = if case.name == "repeated_mimo" {
            1e-6
        } else {
            1e-10
        };
        assert!(
            err <= bound,
            "{}: error {err:e} (scipy {scipy_err:e})",
            case.name
        );
        // KNV method 0 and YT optimise different measures; ask for the same robustness up to a
        // factor 3 (the condition numbers themselves range from 2.5 to 34).
        assert!(
            p.eigenvector_condition() <= 3.0 * case.eigenvector_condition,
            "{}: cond {} vs scipy {}",
            case.name,
            p.eigenvector_condition(),
            case.eigenvector_condition
        );
    }
}
