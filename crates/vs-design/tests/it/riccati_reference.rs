//! The CARE solver and the LQ regulator against scipy.linalg.solve_continuous_are (values
//! from `tests/reference/riccati.py`).

use crate::riccati_reference_data::{CASES, Case, Scipy};
use crate::support::independent_eigenvalues;
use faer::Mat;
use faer::linalg::solvers::Solve;
use vs_design::DesignError;
use vs_design::dense::from_rows;
use vs_design::riccati::{CareOptions, CareSolution, lqr, solve_care};

fn solve(case: &Case) -> Result<CareSolution, DesignError> {
    let a = from_rows("A", case.a).unwrap();
    let b = from_rows("B", case.b).unwrap();
    let q = from_rows("Q", case.q).unwrap();
    let r = from_rows("R", case.r).unwrap();
    solve_care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        &CareOptions::default(),
    )
}

/// The residual bound: scipy's residual times 4, or `n ε`, whichever is larger. Both solvers
/// are backward stable at best, so their residuals are of the same order; the factor 4 covers
/// the rounding of the residual's own evaluation (the same formula in numpy and faer sums in a
/// different order), and `n ε` is the floor of that evaluation on an exact solution.
fn residual_bound(n: usize, scipy_residual: f64) -> f64 {
    (4.0 * scipy_residual).max(n as f64 * f64::EPSILON)
}

#[test]
fn residuals_are_no_worse_than_scipy_and_x_agrees() {
    for case in CASES {
        let Scipy::Solved {
            x: x_scipy,
            relative_residual,
            stabilising: true,
            ..
        } = &case.scipy
        else {
            continue;
        };
        let n = case.a.len();
        let sol = solve(case).unwrap_or_else(|e| panic!("{}: {e}", case.name));
        let x_scipy = from_rows("X", x_scipy).unwrap();
        let diff = (sol.x() - &x_scipy).norm_l2() / x_scipy.norm_l2();
        println!(
            "{:32} n={n:2} ours {:.2e} (schur {:.2e}, {} steps) scipy {:.2e} ΔX {:.2e} κ {:.2e} rcond(U1) {:.1e}",
            case.name,
            sol.relative_residual(),
            sol.schur_relative_residual(),
            sol.refinement_steps(),
            relative_residual,
            diff,
            sol.condition_estimate(),
            sol.basis_rcond()
        );
        assert!(
            sol.relative_residual() <= residual_bound(n, *relative_residual),
            "{}: residual {:.3e} vs scipy {:.3e}",
            case.name,
            sol.relative_residual(),
            relative_residual
        );
        // First-order perturbation theory: both solutions are exact for data perturbed by
        // about their residuals, so they differ by at most κ times the sum (κ estimated).
        let bound = (sol.condition_estimate() * (sol.relative_residual() + relative_residual))
            .clamp(1e-13, 1.0);
        assert!(diff <= bound, "{}: ΔX {diff:.3e} > {bound:.3e}", case.name);
    }
}

#[test]
fn lqr_closed_loops_match_scipy_and_are_recomputed() {
    for case in CASES {
        let Scipy::Solved {
            max_closed_loop_real_part,
            stabilising: true,
            ..
        } = &case.scipy
        else {
            continue;
        };
        let a = from_rows("A", case.a).unwrap();
        let b = from_rows("B", case.b).unwrap();
        let q = from_rows("Q", case.q).unwrap();
        let r = from_rows("R", case.r).unwrap();
        let lq = lqr(
            a.as_ref(),
            b.as_ref(),
            q.as_ref(),
            r.as_ref(),
            &CareOptions::default(),
        )
        .unwrap();
        let ours = lq
            .closed_loop_poles()
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(ours < 0.0, "{}", case.name);
        // K = R⁻¹ Bᵀ X, recomputed here in another order; the two roundings differ by
        // ~ε ‖R⁻¹‖ ‖B‖ ‖X‖ (not ε ‖K‖: cheap control cancels in Bᵀ X).
        let lu = r.as_ref().full_piv_lu();
        let k: Mat<f64> = lu.solve(b.transpose() * lq.x());
        let r_inv: Mat<f64> = lu.solve(Mat::<f64>::identity(r.nrows(), r.nrows()));
        let tol = 1e-13 * r_inv.norm_l2() * b.norm_l2() * lq.x().norm_l2();
        assert!((&k - lq.gain()).norm_l2() <= tol, "{}", case.name);
        // The slowest pole agrees with scipy's where X is determined to 1e-6 (the two
        // ill-conditioned cases excepted, where neither X is accurate).
        if lq.care().condition_estimate() * lq.relative_residual() < 1e-8 {
            let tol = 1e-6 * max_closed_loop_real_part.abs().max(1.0);
            assert!(
                (ours - max_closed_loop_real_part).abs() <= tol,
                "{}: {ours} vs scipy {max_closed_loop_real_part}",
                case.name
            );
            // Independently of faer: nalgebra's eigenvalues of A − B K, where they are not
            // spoilt by bad scaling (nalgebra does not balance).
            if case.name != "badly_scaled_states" {
                let closed = &a - &b * lq.gain();
                let ind = independent_eigenvalues(closed.as_ref());
                let max_ind = ind.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
                assert!((max_ind - ours).abs() <= tol, "{}", case.name);
            }
        }
    }
}

#[test]
fn refusals_where_scipy_finds_no_stabilising_solution() {
    for case in CASES {
        let scipy_stabilising = matches!(
            case.scipy,
            Scipy::Solved {
                stabilising: true,
                ..
            }
        );
        if scipy_stabilising {
            continue;
        }
        if let Scipy::Failed(message) = case.scipy {
            assert!(message.contains("finite solution"), "{message}");
        }
        let err = solve(case).unwrap_err();
        match case.name {
            "unstabilisable_mode" => {
                assert!(
                    matches!(err, DesignError::Unstabilisable { mode } if (mode.re - 1.0).abs() < 1e-12),
                    "{err}"
                );
            }
            "undamped_oscillator_unweighted" | "integrator_unweighted" => {
                assert!(
                    matches!(err, DesignError::ImaginaryAxisEigenvalue { .. }),
                    "{}: {err}",
                    case.name
                );
            }
            other => panic!("unexpected refusal case {other}"),
        }
    }
}

#[test]
fn unbalanced_badly_scaled_equation_breaks_the_split() {
    let case = CASES
        .iter()
        .find(|c| c.name == "badly_scaled_states")
        .unwrap();
    let a = from_rows("A", case.a).unwrap();
    let b = from_rows("B", case.b).unwrap();
    let q = from_rows("Q", case.q).unwrap();
    let r = from_rows("R", case.r).unwrap();
    let options = CareOptions {
        balance: false,
        ..CareOptions::default()
    };
    let err = solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), &options).unwrap_err();
    assert!(
        matches!(err, DesignError::HamiltonianSplit { n_states: 8, .. }),
        "{err}"
    );
}

#[test]
fn doubling_is_the_fast_path_and_the_schur_method_the_fallback() {
    use vs_design::riccati::CareMethod;
    // Well-conditioned cases take the doubling path (their residuals are checked against
    // scipy's above). The fallback is seen in `unbalanced_badly_scaled_equation_breaks_the_split`:
    // only the Schur method reports a broken split.
    for (name, method) in [
        ("double_integrator", CareMethod::Doubling),
        ("random_n50_m6", CareMethod::Doubling),
        ("lightly_damped_oscillators", CareMethod::Doubling),
    ] {
        let case = CASES.iter().find(|c| c.name == name).unwrap();
        let sol = solve(case).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(sol.method(), method, "{name}");
    }
}
