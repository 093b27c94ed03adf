//! Eigenstructure-assigned surfaces against the independent numpy/scipy computation of
//! `tests/reference/eigenstructure.py`, the sliding motion's own figures recomputed from C,
//! and every refusal of the module.

use faer::{Mat, c64};
use vs_design::dense::{from_rows, relative_spectrum_distance};
use vs_design::eigenstructure::{
    DesiredEigenvector, EigenstructureOptions, design_eigenstructure_surface,
    design_robust_eigenstructure_surface,
};
use vs_design::sliding::sliding_mode_analysis;
use vs_design::{Complex64, DesignError};

use super::eigenstructure_reference_data::{CASES, Case};

fn rows(r: &[&[f64]]) -> Mat<f64> {
    from_rows("test", r).unwrap()
}

fn eigenvalues(case: &Case) -> Vec<Complex64> {
    case.eigenvalues
        .iter()
        .map(|&(re, im)| Complex64::new(re, im))
        .collect()
}

fn desired(case: &Case) -> Vec<DesiredEigenvector> {
    case.desired
        .iter()
        .map(|d| {
            DesiredEigenvector::new(
                d.iter()
                    .map(|e| e.map(|(re, im)| Complex64::new(re, im)))
                    .collect(),
            )
        })
        .collect()
}

/// `(C B)⁻¹ C`, the form of a surface independent of the left factor of C.
fn normalised(c: faer::MatRef<'_, f64>, b: faer::MatRef<'_, f64>) -> Mat<f64> {
    use faer::linalg::solvers::Solve;
    (c * b).partial_piv_lu().solve(c)
}

/// Direct assignment: each fitted eigenvector, the normalised surface, the distances on the
/// specified entries and the sliding eigenvalues agree with scipy's computation of the same
/// projection. Tolerances: 1e-9 relative for vectors and the surface (the data are O(1), the
/// pencils' null spaces and the V⁻¹ of the gain are well conditioned here: cond(V) < 1e3),
/// 1e-9 for the eigenvalues (recomputed on the original pair).
#[test]
fn direct_assignment_matches_scipy() {
    for case in CASES {
        let (a, b) = (rows(case.a), rows(case.b));
        let s = design_eigenstructure_surface(
            a.as_ref(),
            b.as_ref(),
            &eigenvalues(case),
            &desired(case),
            &EigenstructureOptions::default(),
        )
        .unwrap();
        assert!(
            s.accuracy() < 1e-9,
            "{}: accuracy {}",
            case.name,
            s.accuracy()
        );
        let x = s.eigenvectors();
        for (j, want) in case.eigenvectors.iter().enumerate() {
            let norm: f64 = want
                .iter()
                .map(|&(re, im)| re * re + im * im)
                .sum::<f64>()
                .sqrt();
            let err: f64 = want
                .iter()
                .enumerate()
                .map(|(i, &(re, im))| (x[(i, j)] - c64::new(re, im)).norm_sqr())
                .sum::<f64>()
                .sqrt();
            assert!(err <= 1e-9 * norm, "{}: vector {j} off by {err}", case.name);
        }
        for (j, (&got, &want)) in s
            .entry_distances()
            .iter()
            .zip(case.entry_distances)
            .enumerate()
        {
            assert!(
                (got - want).abs() < 1e-9,
                "{}: distance {j}: {got} vs {want}",
                case.name
            );
        }
        let f = normalised(s.c(), b.as_ref());
        let f_ref = rows(case.normalised_surface);
        let err = (&f - &f_ref).norm_l2() / f_ref.norm_l2();
        assert!(err < 1e-9, "{}: surface off by {err}", case.name);
        // Each achieved vector is an eigenvector of the equivalent dynamics recomputed from C.
        let analysis = sliding_mode_analysis(a.as_ref(), b.as_ref(), s.c()).unwrap();
        let aeq = analysis.equivalent_dynamics();
        for (j, &lambda) in s.vector_eigenvalues().iter().enumerate() {
            let col = x.col(j);
            let mut res = 0.0;
            for i in 0..a.nrows() {
                let mut acc = -c64::new(lambda.re, lambda.im) * col[i];
                for l in 0..a.ncols() {
                    acc += c64::new(aeq[(i, l)], 0.0) * col[l];
                }
                res += acc.norm_sqr();
            }
            assert!(
                res.sqrt() < 1e-10 * col.norm_l2(),
                "{}: residual {}",
                case.name,
                res.sqrt()
            );
        }
        // Up to m specified entries are met exactly (all cases have one vector with more).
        let m = b.ncols();
        for (j, d) in case.desired.iter().enumerate() {
            if d.iter().filter(|e| e.is_some()).count() <= m {
                assert!(s.entry_distances()[j] < 1e-12, "{}: vector {j}", case.name);
            }
        }
        assert!(s.eigenvector_condition().is_finite() && s.reduced_eigenvector_condition() >= 1.0);
    }
}

/// Robust assignment: the eigenvalues are met, and the reduced eigenvector condition is no
/// worse than scipy's robust placement on the same reduced pair (KNV0, or YT when the set has
/// a complex pair, since scipy's KNV0 takes real poles only), within 1 % for the different
/// stopping rules of the sweeps. With a repeated eigenvalue (the third case, −1 twice) the
/// condition is that of an orthonormal basis of the repeated eigenspace, as scipy's `X` has
/// it (2.4737335002579 in both; an arbitrary basis from the eigenvalue solver gave 2.738, the
/// "11 % gap" recorded before).
#[test]
fn robust_assignment_is_no_worse_than_scipy() {
    for case in CASES {
        let (a, b) = (rows(case.a), rows(case.b));
        let s = design_robust_eigenstructure_surface(
            a.as_ref(),
            b.as_ref(),
            &eigenvalues(case),
            &EigenstructureOptions::default(),
        )
        .unwrap();
        let mut want = eigenvalues(case);
        vs_design::dense::sort_eigenvalues(&mut want);
        assert!(
            relative_spectrum_distance(s.achieved(), &want) < 1e-9,
            "{}",
            case.name
        );
        assert!(
            s.reduced_eigenvector_condition() <= 1.01 * case.scipy_condition,
            "{}: {} vs scipy {} {}",
            case.name,
            s.reduced_eigenvector_condition(),
            case.scipy_method,
            case.scipy_condition
        );
        // The robust vectors are at least as well conditioned as the directly assigned ones.
        let direct = design_eigenstructure_surface(
            a.as_ref(),
            b.as_ref(),
            &eigenvalues(case),
            &desired(case),
            &EigenstructureOptions::default(),
        )
        .unwrap();
        assert!(s.reduced_eigenvector_condition() <= direct.reduced_eigenvector_condition() * 1.01);
    }
}

fn carts() -> (Mat<f64>, Mat<f64>) {
    let c = &CASES[0];
    (rows(c.a), rows(c.b))
}

fn spec(entries: &[Option<f64>]) -> DesiredEigenvector {
    DesiredEigenvector::real(entries)
}

#[test]
fn refusals() {
    let (a, b) = carts();
    let (a, b) = (a.as_ref(), b.as_ref());
    let o = EigenstructureOptions::default();
    let free = [None; 6];
    let one = |i: usize| {
        let mut e = [None; 6];
        e[i] = Some(1.0);
        spec(&e)
    };
    let four: Vec<DesiredEigenvector> = (0..4).map(one).collect();
    // Wrong number of eigenvalues, of desired vectors, of entries.
    assert!(matches!(
        design_eigenstructure_surface(a, b, &[-1.0, -2.0, -3.0], &four[..3], &o),
        Err(DesignError::PoleCountMismatch {
            requested: 3,
            assignable: 4,
            ..
        })
    ));
    assert!(matches!(
        design_eigenstructure_surface(a, b, &[-1.0, -2.0, -3.0, -4.0], &four[..3], &o),
        Err(DesignError::DimensionMismatch {
            what: "desired eigenvectors",
            cols: 3,
            ..
        })
    ));
    let mut short = four.clone();
    short[1] = spec(&[Some(1.0)]);
    assert!(matches!(
        design_eigenstructure_surface(a, b, &[-1.0, -2.0, -3.0, -4.0], &short, &o),
        Err(DesignError::DimensionMismatch {
            what: "desired eigenvectors",
            rows: 1,
            ..
        })
    ));
    // A non-finite entry.
    let mut nan = four.clone();
    nan[2] = spec(&[None, None, Some(f64::NAN), None, None, None]);
    assert!(matches!(
        design_eigenstructure_surface(a, b, &[-1.0, -2.0, -3.0, -4.0], &nan, &o),
        Err(DesignError::NonFinite {
            what: "desired eigenvectors",
            row: 2,
            col: 2,
            ..
        })
    ));
    // No specified entry.
    let mut none = four.clone();
    none[3] = spec(&free);
    assert!(matches!(
        design_eigenstructure_surface(a, b, &[-1.0, -2.0, -3.0, -4.0], &none, &o),
        Err(DesignError::NoSpecifiedEntries { index: 3 })
    ));
    // Specified entries all zero: no eigenvector.
    let mut zero = four.clone();
    zero[0] = spec(&[Some(0.0), None, None, None, None, None]);
    assert!(matches!(
        design_eigenstructure_surface(a, b, &[-1.0, -2.0, -3.0, -4.0], &zero, &o),
        Err(DesignError::EigenvectorNotAchievable { index: 0, .. })
    ));
    // A complex entry for a real eigenvalue.
    let mut complex = four.clone();
    complex[1] = DesiredEigenvector::new(vec![
        None,
        Some(Complex64::new(1.0, 0.5)),
        None,
        None,
        None,
        None,
    ]);
    assert!(matches!(
        design_eigenstructure_surface(a, b, &[-1.0, -2.0, -3.0, -4.0], &complex, &o),
        Err(DesignError::ComplexEntryForRealEigenvalue { index: 1, row: 1 })
    ));
    // A complex eigenvalue without its conjugate, and a pair with non-conjugate vectors.
    let pair = [
        Complex64::new(-1.0, 1.0),
        Complex64::new(-1.0, -1.0),
        Complex64::new(-2.0, 0.0),
        Complex64::new(-3.0, 0.0),
    ];
    let lonely = [pair[0], pair[0], pair[2], pair[3]];
    assert!(matches!(
        design_eigenstructure_surface(a, b, &lonely, &four, &o),
        Err(DesignError::MissingConjugate { .. })
    ));
    assert!(matches!(
        design_eigenstructure_surface(a, b, &pair, &four, &o),
        Err(DesignError::NonConjugateEigenvectors {
            index: 1,
            partner: 0,
            row: 0
        })
    ));
    // An eigenvalue repeated beyond m = 2.
    assert!(matches!(
        design_eigenstructure_surface(a, b, &[-1.0, -1.0, -1.0, -4.0], &four, &o),
        Err(DesignError::PoleMultiplicity {
            multiplicity: 3,
            rank_b: 2,
            ..
        })
    ));
    assert!(matches!(
        design_robust_eigenstructure_surface(a, b, &[-1.0, -1.0, -1.0, -4.0], &o),
        Err(DesignError::PoleMultiplicity {
            multiplicity: 3,
            rank_b: 2,
            ..
        })
    ));
    // Repeated twice with the same desired vector: dependent eigenvectors.
    let same = vec![one(0), one(0), one(1), one(2)];
    assert!(matches!(
        design_eigenstructure_surface(a, b, &[-1.0, -1.0, -3.0, -4.0], &same, &o),
        Err(DesignError::IllConditioned {
            what: "sliding eigenvector matrix",
            ..
        })
    ));
    // Options.
    let bad = EigenstructureOptions {
        tolerance: 0.0,
        ..Default::default()
    };
    assert!(matches!(
        design_robust_eigenstructure_surface(a, b, &[-1.0, -2.0, -3.0, -4.0], &bad),
        Err(DesignError::InvalidOption {
            name: "tolerance",
            ..
        })
    ));
    let bad = EigenstructureOptions {
        max_condition: 0.5,
        ..Default::default()
    };
    assert!(matches!(
        design_eigenstructure_surface(a, b, &[-1.0, -2.0, -3.0, -4.0], &four, &bad),
        Err(DesignError::InvalidOption {
            name: "max_condition",
            ..
        })
    ));
    // n = m: no sliding motion to assign.
    let i2 = Mat::<f64>::identity(2, 2);
    assert!(matches!(
        design_robust_eigenstructure_surface(i2.as_ref(), i2.as_ref(), &[-1.0, -2.0], &o),
        Err(DesignError::Empty { what: "A11" })
    ));
}

/// A reduced pair with an uncontrollable mode: the mode must be among the request, and then
/// the design succeeds and keeps it.
#[test]
fn uncontrollable_mode_of_the_reduced_pair() {
    // x1' = −5 x1 (no input reaches it), x2' = x3, x3' = u.
    let a = rows(&[&[-5.0, 0.0, 0.0], &[0.0, 0.0, 1.0], &[0.0, 0.0, 0.0]]);
    let b = rows(&[&[0.0], &[0.0], &[1.0]]);
    let o = EigenstructureOptions::default();
    let d = [
        spec(&[Some(1.0), None, None]),
        spec(&[None, Some(1.0), None]),
    ];
    assert!(matches!(
        design_eigenstructure_surface(a.as_ref(), b.as_ref(), &[-1.0, -2.0], &d, &o),
        Err(DesignError::UncontrollableModeMoved { .. })
    ));
    let s = design_eigenstructure_surface(a.as_ref(), b.as_ref(), &[-5.0, -2.0], &d, &o).unwrap();
    let want = [Complex64::new(-5.0, 0.0), Complex64::new(-2.0, 0.0)];
    assert!(relative_spectrum_distance(s.achieved(), &want) < 1e-10);
    assert!(s.entry_distances().iter().all(|&e| e < 1e-12));
}
