//! The regular form (QR-based or with a user transform M) and the switching-surface design on
//! arbitrary (A, B) with n ≤ 6, m ≤ 3, arbitrary sliding-pole requests, an optional C12 and
//! an optional placement tolerance.
//!
//! Invariants on `Ok`:
//! - regular form: `M M⁻¹ = I`, the top n − m rows of `M B` vanish (to rounding for the
//!   orthogonal M, to the zero tolerance for a given M), B2 is the bottom of `M B`, and
//!   `Ā M = M A`, each residual recomputed here with a plain product and bounded by rounding
//!   scaled with the condition of M; a QR-based M is orthogonal; the eigenvalues of A are
//!   eigenvalues of Ā;
//! - switching surface: `C = [C11 C12] M`, `C11 = C12 K` with K the placement gain on
//!   (A11, A12), `C B` as reported; every target pole is an eigenvalue of `A11 − A12 K` to the
//!   reported accuracy, and an invariant zero of (A, B, C), i.e. the Rosenbrock matrix
//!   `[[A − λI, B], [C, 0]]` is singular there (recomputed from A, B and the returned C).
//!
//! Shared by the fuzz target (`fuzz_targets/regular_form_surface.rs`) and the test that runs seeded random
//! inputs through the same checks in `cargo test`.

use super::shared::{
    ABS_FLOOR, CHECK_SCALE_LIMIT, Num, PoleRequest, all_finite, assert_places, checkable, dim,
    distance, frobenius, matrix, poles, product, rosenbrock_sigma_min, sigma_min_shifted, value_or,
};
use arbitrary::{Arbitrary, Unstructured};
use faer::{Mat, MatRef};
use vs_design::dense::eigenvalues;
use vs_design::regular_form::{RegularForm, RegularFormOptions};
use vs_design::switching_surface::{SwitchingSurfaceOptions, design_switching_surface};

#[derive(Debug, Arbitrary)]
enum Transform {
    Qr,
    /// The anti-identity (reverses the states), a regular-form M when B's top rows vanish.
    Reversal,
    Given(Vec<Num>),
}

#[derive(Debug, Arbitrary)]
pub struct Input {
    n: u8,
    m: u8,
    a: Vec<Num>,
    b: Vec<Num>,
    transform: Transform,
    zero_tolerance: Option<Num>,
    c12: Option<Vec<Num>>,
    poles: Vec<PoleRequest>,
    placement_tolerance: Option<Num>,
}

fn check_regular_form(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    rf: &RegularForm,
    zero_tolerance: Option<f64>,
) {
    let n = a.nrows();
    let m = b.ncols();
    assert_eq!(rf.n_inputs(), m);
    assert_eq!(rf.n_reduced(), n - m);
    let t = rf.transform();
    let t_inv = rf.inverse_transform();
    assert!(all_finite(t) && all_finite(t_inv) && all_finite(rf.a_transformed()));
    let (nt, ni, na, nb) = (frobenius(t), frobenius(t_inv), frobenius(a), frobenius(b));
    let in_range = [na, nb, nt, ni, nt * ni * na.max(nb)]
        .iter()
        .all(|&x| checkable(x));
    if !in_range {
        return;
    }
    let nf = n as f64;
    let eps = 1e3 * nf * f64::EPSILON;
    let kappa = nt * ni;
    let ident = product(t, t_inv);
    let err = distance(ident.as_ref(), Mat::<f64>::identity(n, n).as_ref());
    assert!(
        err <= eps * kappa + ABS_FLOOR,
        "‖M M⁻¹ − I‖ = {err:e}, κ = {kappa:e}"
    );
    let mb = product(t, b);
    let allowed = zero_tolerance.unwrap_or(0.0) * nt * nb + eps * nt * nb + ABS_FLOOR;
    for j in 0..m {
        for i in 0..n - m {
            assert!(
                mb[(i, j)].abs() <= allowed,
                "(M B)[{i},{j}] = {:e} above {allowed:e}",
                mb[(i, j)]
            );
        }
    }
    let b2_err = distance(rf.b2(), mb.as_ref().subrows(n - m, m));
    assert!(
        b2_err <= eps * nt * nb + ABS_FLOOR,
        "B2 is not the bottom of M B: {b2_err:e}"
    );
    let lhs = product(rf.a_transformed(), t);
    let rhs = product(t, a);
    let sim = distance(lhs.as_ref(), rhs.as_ref());
    assert!(
        sim <= eps * kappa * nt * na + ABS_FLOOR,
        "‖Ā M − M A‖ = {sim:e}"
    );
    if zero_tolerance.is_none() {
        let tt = product(t.transpose(), t);
        let orth = distance(tt.as_ref(), Mat::<f64>::identity(n, n).as_ref());
        assert!(orth <= eps, "the QR transform is not orthogonal: {orth:e}");
    }
    if let Ok(modes) = eigenvalues(a) {
        let abar_norm = frobenius(rf.a_transformed());
        for lambda in modes {
            if let Some(s) = sigma_min_shifted(rf.a_transformed(), lambda) {
                let bound = eps * kappa * (na + abar_norm + lambda.norm()) + ABS_FLOOR;
                assert!(
                    s <= bound,
                    "eigenvalue {lambda} of A lost by Ā: σ_min = {s:e}"
                );
            }
        }
    }
}

/// The target's calls and checks on one structured input.
pub fn check_input(input: &Input) {
    let n = dim(input.n, 6).max(1);
    let m = dim(input.m, 3);
    let a = matrix(n, n, &input.a);
    let b = matrix(n, m, &input.b);
    let transform = match &input.transform {
        Transform::Qr => None,
        Transform::Reversal => Some(Mat::from_fn(n, n, |i, j| {
            f64::from(u8::from(i + j == n - 1))
        })),
        Transform::Given(entries) => Some(matrix(n, n, entries)),
    };
    let rf_options = RegularFormOptions {
        zero_tolerance: value_or(
            input.zero_tolerance,
            RegularFormOptions::default().zero_tolerance,
        ),
        ..Default::default()
    };
    let rf = match &transform {
        None => RegularForm::from_qr(a.as_ref(), b.as_ref()),
        Some(t) => RegularForm::with_transform(a.as_ref(), b.as_ref(), t.as_ref(), &rf_options),
    };
    if let Ok(rf) = &rf {
        let zero_tolerance = transform.as_ref().map(|_| rf_options.zero_tolerance);
        check_regular_form(a.as_ref(), b.as_ref(), rf, zero_tolerance);
    }

    let mut options = SwitchingSurfaceOptions {
        transform,
        c12: input.c12.as_ref().map(|e| matrix(m, m, e)),
        regular_form: rf_options,
        ..SwitchingSurfaceOptions::default()
    };
    options.placement.tolerance = value_or(input.placement_tolerance, 1e-6);
    let requested = poles(&input.poles, 8);
    let Ok(surface) = design_switching_surface(a.as_ref(), b.as_ref(), &requested, &options) else {
        return;
    };
    assert!(
        rf.is_ok(),
        "a surface was designed on a pair the regular form refuses"
    );
    let k = n - m;
    let c = surface.c();
    assert_eq!((c.nrows(), c.ncols()), (m, n));
    assert!(all_finite(c), "non-finite C");
    let (c11, c12) = (surface.c11(), surface.c12());
    assert_eq!(
        (c11.nrows(), c11.ncols(), c12.nrows(), c12.ncols()),
        (m, k, m, m)
    );
    let c_bar = Mat::from_fn(
        m,
        n,
        |i, j| if j < k { c11[(i, j)] } else { c12[(i, j - k)] },
    );
    let t = surface.regular_form().transform();
    let (na, nb, nc, nt) = (
        frobenius(a.as_ref()),
        frobenius(b.as_ref()),
        frobenius(c),
        frobenius(t),
    );
    let nti = frobenius(surface.regular_form().inverse_transform());
    let in_range = [na, nb, nc, nt, nti].iter().all(|&x| checkable(x))
        && na.max(nb).max(nc) * nt * nti < CHECK_SCALE_LIMIT
        && frobenius(c_bar.as_ref()) < CHECK_SCALE_LIMIT;
    if !in_range {
        return;
    }
    let eps = 1e3 * (n as f64) * f64::EPSILON;
    let err = distance(product(c_bar.as_ref(), t).as_ref(), c);
    assert!(
        err <= eps * frobenius(c_bar.as_ref()) * nt + ABS_FLOOR,
        "C ≠ [C11 C12] M: {err:e}"
    );
    let cb_err = distance(product(c, b.as_ref()).as_ref(), surface.sliding().cb());
    assert!(
        cb_err <= eps * nc * nb + ABS_FLOOR,
        "reported C B differs from C B: {cb_err:e}"
    );
    let Some(placement) = surface.placement() else {
        assert_eq!(k, 0, "no placement although n > m");
        assert!(requested.is_empty());
        return;
    };
    let gain = placement.gain();
    let nk = frobenius(gain);
    let c11_err = distance(product(c12, gain).as_ref(), c11);
    assert!(
        c11_err <= eps * frobenius(c12) * nk + ABS_FLOOR,
        "C11 ≠ C12 K: {c11_err:e}"
    );
    let rf = surface.regular_form();
    let closed = rf.a11().to_owned() - product(rf.a12(), gain);
    let mut target = placement.requested().to_vec();
    target.extend_from_slice(placement.uncontrollable_modes());
    let formation = frobenius(rf.a11()) + frobenius(rf.a12()) * nk;
    assert_places(
        closed.as_ref(),
        &target,
        placement.accuracy(),
        formation,
        "A11 − A12 K",
    );
    assert!(surface.check_distance() <= options.placement.tolerance);
    // The sliding poles are the invariant zeros of (A, B, C).
    let scale = target.iter().map(|p| p.norm()).fold(1.0_f64, f64::max);
    let accuracy = placement.accuracy().max(surface.check_distance());
    for &lambda in &target {
        if let Some(s) = rosenbrock_sigma_min(a.as_ref(), b.as_ref(), c, lambda) {
            let bound = accuracy * scale * (1.0 + 1e-9)
                + 10.0 * eps * nt * nti * (na + nb + nc + lambda.norm()) * (1.0 + nk)
                + ABS_FLOOR;
            assert!(
                s <= bound,
                "sliding pole {lambda} is not an invariant zero of (A, B, C): σ_min = {s:e} > {bound:e}"
            );
        }
    }
}

/// Decodes the bytes as libFuzzer's structured input does (`arbitrary_take_rest`) and runs
/// [`check_input`]; bytes that do not decode are skipped, as libFuzzer skips them.
pub fn check(data: &[u8]) {
    if let Ok(input) = Input::arbitrary_take_rest(Unstructured::new(data)) {
        check_input(&input);
    }
}
