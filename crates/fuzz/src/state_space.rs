//! `StateSpace::new` from arbitrary dimensions (n ≤ 8, m, p ≤ 3, sometimes one matrix of the
//! wrong shape) and arbitrary entries, then the staircase decomposition, the controllability
//! and observability reports and the poles of what is accepted.
//!
//! Invariants: an accepted model is square, non-empty, consistent and finite, and hands back
//! its matrices unchanged; its dual transposes them; the poles are n eigenvalues of A; the
//! staircase transform is the balancing times an orthogonal matrix, its inverse is exact,
//! and it reproduces the balanced A and B up to the entries it zeroes (each below its rank
//! tolerance) and splits the modes n_c + (n − n_c); the reports agree with
//! the decomposition. On a validated model the only admissible errors are a bad tolerance
//! option and a decomposition that does not converge.
//!
//! Shared by the fuzz target (`fuzz_targets/state_space.rs`) and the test that runs seeded random
//! inputs through the same checks in `cargo test`.

use super::shared::{
    ABS_FLOOR, CHECK_SCALE_LIMIT, Num, all_finite, checkable, dim, distance, frobenius, matrix,
    product, sigma_min_shifted,
};
use arbitrary::{Arbitrary, Unstructured};
use faer::{Mat, MatRef};
use vs_design::controllability::{
    KalmanDecomposition, RankOptions, controllability, kalman_decomposition, observability,
    observability_decomposition,
};
use vs_design::{DesignError, StateSpace};

#[derive(Debug, Arbitrary)]
pub struct Input {
    n: u8,
    m: u8,
    p: u8,
    shape_error: u8,
    a: Vec<Num>,
    b: Vec<Num>,
    c: Vec<Num>,
    d: Vec<Num>,
    relative_tolerance: Option<Num>,
}

fn admissible(e: &DesignError) -> bool {
    matches!(
        e,
        DesignError::InvalidOption {
            name: "relative_tolerance",
            ..
        } | DesignError::NoConvergence { .. }
            | DesignError::Overflow { .. }
    )
}

fn check_kalman(a: MatRef<'_, f64>, b: MatRef<'_, f64>, k: &KalmanDecomposition, what: &str) {
    let n = a.nrows();
    let m = b.ncols();
    let n_c = k.n_controllable();
    assert!(n_c <= n, "{what}: n_c = {n_c} > n = {n}");
    assert_eq!(
        k.controllable_modes().len(),
        n_c,
        "{what}: controllable modes"
    );
    assert_eq!(
        k.uncontrollable_modes().len(),
        n - n_c,
        "{what}: uncontrollable modes"
    );
    let t = k.transform();
    assert_eq!((t.nrows(), t.ncols()), (n, n));
    assert_eq!((k.b_tilde().nrows(), k.b_tilde().ncols()), (n, m));
    // The blocks that are zero by construction are exactly zero.
    for j in 0..n_c {
        for i in n_c..n {
            assert_eq!(
                k.a_tilde()[(i, j)],
                0.0,
                "{what}: Ã[{i},{j}] below the staircase"
            );
        }
    }
    for j in 0..m {
        for i in n_c..n {
            assert_eq!(k.b_tilde()[(i, j)], 0.0, "{what}: B̃[{i},{j}] below n_c");
        }
    }
    let norm = frobenius(a).hypot(frobenius(b));
    if !checkable(norm) {
        // Beyond f64's range ‖[A B]‖_F overflows and the rank tolerance is ∞ or NaN.
        return;
    }
    let tol = k.tolerance();
    assert!(
        tol >= 0.0,
        "{what}: tolerance {tol} for ‖[A B]‖_F = {norm:e}"
    );
    if !(tol < CHECK_SCALE_LIMIT && all_finite(t)) {
        return;
    }
    let nf = n as f64;
    // T = D Q with D the balancing (powers of two, the row norms of T) and Q orthogonal:
    // the checks are taken in the balanced coordinates, where the rank tolerance applies.
    let d: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| t[(i, j)] * t[(i, j)]).sum::<f64>().sqrt())
        .collect();
    if d.iter().any(|&v| !(v.is_finite() && v > 0.0)) {
        return;
    }
    let q = Mat::from_fn(n, n, |i, j| t[(i, j)] / d[i]);
    let orth = distance(
        product(q.transpose(), q.as_ref()).as_ref(),
        Mat::<f64>::identity(n, n).as_ref(),
    );
    assert!(
        orth <= 1e3 * nf * nf * f64::EPSILON + ABS_FLOOR,
        "{what}: ‖QᵀQ − I‖ = {orth:e}"
    );
    let ti = k.transform_inverse();
    let inv = distance(product(ti, t).as_ref(), Mat::<f64>::identity(n, n).as_ref());
    assert!(
        inv <= 1e3 * nf * nf * f64::EPSILON + ABS_FLOOR,
        "{what}: ‖T⁻¹T − I‖ = {inv:e}"
    );
    let ab = Mat::from_fn(n, n, |i, j| a[(i, j)] / d[i] * d[j]);
    let bb = Mat::from_fn(n, b.ncols(), |i, j| b[(i, j)] / d[i]);
    let norm_b = frobenius(ab.as_ref()).hypot(frobenius(bb.as_ref()));
    if !checkable(norm_b) {
        return;
    }
    // Q Ã Qᵀ = D⁻¹ A D and Q B̃ = D⁻¹ B, up to the zeroed entries (each step discards
    // singular values below tol, at most n of them, over at most n steps) and rounding.
    let rounding = 1e3 * nf * nf * f64::EPSILON * norm_b + ABS_FLOOR;
    let zeroed = 2.0 * nf * nf.sqrt() * tol;
    let back_a = product(product(q.as_ref(), k.a_tilde()).as_ref(), q.transpose());
    let err_a = distance(back_a.as_ref(), ab.as_ref());
    assert!(
        err_a <= zeroed + rounding,
        "{what}: ‖Q Ã Qᵀ − D⁻¹AD‖ = {err_a:e} > {:e} (tol {tol:e})",
        zeroed + rounding
    );
    let back_b = product(q.as_ref(), k.b_tilde());
    let err_b = distance(back_b.as_ref(), bb.as_ref());
    assert!(
        err_b <= zeroed + rounding,
        "{what}: ‖Q B̃ − D⁻¹B‖ = {err_b:e} > {:e}",
        zeroed + rounding
    );
}

/// The target's calls and checks on one structured input.
pub fn check_input(input: &Input) {
    let n = dim(input.n, 8);
    let m = dim(input.m, 3);
    let p = dim(input.p, 3);
    let (mut a_cols, mut b_rows, mut c_cols, mut d_rows) = (n, n, n, p);
    match input.shape_error % 12 {
        0 => a_cols = n + 1,
        1 => b_rows = n + 1,
        2 => c_cols = n.saturating_sub(1),
        3 => d_rows = p + 1,
        _ => {}
    }
    let a = matrix(n, a_cols, &input.a);
    let b = matrix(b_rows, m, &input.b);
    let c = matrix(p, c_cols, &input.c);
    let d = matrix(d_rows, m, &input.d);
    let Ok(sys) = StateSpace::new(a.clone(), b.clone(), c.clone(), d.clone()) else {
        return;
    };
    // Accepted: the shapes are consistent and every entry is finite.
    assert!(n > 0 && a_cols == n && b_rows == n && c_cols == n && d_rows == p);
    for x in [&a, &b, &c, &d] {
        assert!(all_finite(x.as_ref()), "a non-finite entry was accepted");
    }
    assert_eq!((sys.n_states(), sys.n_inputs(), sys.n_outputs()), (n, m, p));
    assert_eq!(sys.a(), a.as_ref());
    assert_eq!(sys.b(), b.as_ref());
    assert_eq!(sys.c(), c.as_ref());
    assert_eq!(sys.d(), d.as_ref());
    let dual = sys.dual();
    assert_eq!(dual.a(), a.transpose());
    assert_eq!(dual.b(), c.transpose());
    assert_eq!(dual.c(), b.transpose());
    assert_eq!(dual.d(), d.transpose());

    match sys.poles() {
        Ok(poles) => {
            assert_eq!(poles.len(), n, "poles of an n = {n} model");
            let norm = frobenius(a.as_ref());
            if checkable(norm) {
                for &lambda in &poles {
                    if let Some(sigma) = sigma_min_shifted(a.as_ref(), lambda) {
                        let bound =
                            1e3 * (n as f64) * f64::EPSILON * (norm + lambda.norm()) + ABS_FLOOR;
                        assert!(
                            sigma <= bound,
                            "pole {lambda} of A: σ_min = {sigma:e} > {bound:e}"
                        );
                    }
                }
            }
        }
        Err(e) => assert!(admissible(&e), "poles of a validated model: {e:?}"),
    }

    let options = RankOptions {
        relative_tolerance: input.relative_tolerance.map(Num::value),
        ..Default::default()
    };
    let kalman = kalman_decomposition(a.as_ref(), b.as_ref(), &options);
    match &kalman {
        Ok(k) => check_kalman(a.as_ref(), b.as_ref(), k, "staircase of (A, B)"),
        Err(e) => assert!(admissible(e), "staircase of a validated pair: {e:?}"),
    }
    match (controllability(a.as_ref(), b.as_ref(), &options), &kalman) {
        (Ok(report), Ok(k)) => {
            assert_eq!(report.n_states, n);
            assert_eq!(
                report.rank,
                k.n_controllable(),
                "report and staircase disagree"
            );
            assert_eq!(report.uncontrollable_modes, k.uncontrollable_modes());
            assert_eq!(report.is_controllable(), k.n_controllable() == n);
            assert_eq!(report.pbh.len(), n, "one PBH test per eigenvalue");
            assert!(report.matrix_rank <= n, "rank of 𝒞 above n");
            assert_eq!(report.matrix_singular_values.len(), n.min(n * m));
            for w in report.matrix_singular_values.windows(2) {
                assert!(
                    w[0] >= w[1] || w[0].is_nan() || w[1].is_nan(),
                    "singular values not sorted: {w:?}"
                );
            }
        }
        (Ok(_), Err(e)) => panic!("controllability accepted what the staircase refused: {e:?}"),
        (Err(e), _) => assert!(admissible(&e), "controllability of a validated pair: {e:?}"),
    }
    let dual_kalman = observability_decomposition(a.as_ref(), c.as_ref(), &options);
    match &dual_kalman {
        Ok(k) => check_kalman(a.transpose(), c.transpose(), k, "staircase of (Aᵀ, Cᵀ)"),
        Err(e) => assert!(admissible(e), "observability staircase: {e:?}"),
    }
    match (
        observability(a.as_ref(), c.as_ref(), &options),
        &dual_kalman,
    ) {
        (Ok(report), Ok(k)) => {
            assert_eq!(
                report.rank,
                k.n_controllable(),
                "observability report and staircase"
            );
            assert_eq!(report.uncontrollable_modes, k.uncontrollable_modes());
        }
        (Ok(_), Err(e)) => panic!("observability accepted what its staircase refused: {e:?}"),
        (Err(e), _) => assert!(admissible(&e), "observability of a validated pair: {e:?}"),
    }
}

/// Decodes the bytes as libFuzzer's structured input does (`arbitrary_take_rest`) and runs
/// [`check_input`]; bytes that do not decode are skipped, as libFuzzer skips them.
pub fn check(data: &[u8]) {
    if let Ok(input) = Input::arbitrary_take_rest(Unstructured::new(data)) {
        check_input(&input);
    }
}
