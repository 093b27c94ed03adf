//! The surface designs of vs-design under arbitrary (A, B) and requests: shared by the fuzz
//! target `surface_designs` and by vs-design's test that replays the target's committed seeds
//! (`crates/vs-design/tests/it/fuzz_corpus.rs` includes this file and `shared.rs`).
//!
//! Calls, on n ≤ 5 states, m ≤ 2 inputs, p ≤ 3 outputs: `design_quadratic_surface` (a weight
//! Lᵀ L or an arbitrary Q), `design_eigenstructure_surface` (poles and desired eigenvectors,
//! the members of a conjugate pair given conjugate vectors unless the input says otherwise),
//! `design_robust_eigenstructure_surface`, `design_output_surface` and
//! `design_static_output_surface`, each with the QR-based regular form or a user transform.
//! Required, of every returned switching matrix C (m×n):
//!
//! - no panic; C finite; C B nonsingular (the reference SVD) and equal to the reported C B;
//! - the n − m reported sliding eigenvalues are the invariant zeros of (A, B, C): the
//!   Rosenbrock matrix `[[A − λI, B], [C, 0]]` is singular at each (σ_min within the backward
//!   error of an eigenvalue of the equivalent dynamics, `‖A‖ (1 + ‖B‖ ‖C‖ / σ_min(C B))` times
//!   rounding), recomputed here from A, B and C alone;
//! - a requested eigenvalue is within the reported accuracy of the sliding eigenvalues (an
//!   optimal matching), and its Rosenbrock matrix is singular to that accuracy plus rounding;
//! - the quadratic surface's sliding motion is stable (the reduced LQ closed loop), and its
//!   gain satisfies `C = [K I] M`;
//! - an eigenstructure surface's eigenvectors lie on the surface (`C x = 0`) and its accuracy
//!   is within the tolerance;
//! - an output surface is `F C_y` with `F C_y B = I`.

use arbitrary::{Arbitrary, Unstructured};
use faer::{Mat, MatRef};
use nalgebra::DMatrix;
use num_complex::Complex64;
use vs_design::StateSpace;
use vs_design::eigenstructure::{
    DesiredEigenvector, EigenstructureOptions, design_eigenstructure_surface,
    design_robust_eigenstructure_surface,
};
use vs_design::output_surface::{
    OutputSurfaceOptions, design_output_surface, design_static_output_surface,
};
use vs_design::quadratic_surface::{QuadraticSurfaceOptions, design_quadratic_surface};
use vs_design::sliding::SlidingAnalysis;

use super::shared::{
    ABS_FLOOR, CHECK_SCALE_LIMIT, Num, PoleRequest, all_finite, bottleneck_distance, checkable,
    dim, distance, frobenius, matrix, poles, product, rosenbrock_sigma_min,
    smallest_singular_value, value_or,
};

#[derive(Debug, Arbitrary)]
enum Weight {
    /// `Q = Lᵀ L`: symmetric positive semidefinite.
    Gram(Vec<Num>),
    /// Any Q (usually refused as not symmetric PSD).
    Given(Vec<Num>),
}

#[derive(Debug, Arbitrary)]
enum Design {
    Quadratic(Weight),
    Eigenstructure {
        vectors: Vec<Vec<Option<(Num, Num)>>>,
        /// Keep the drawn vector of the second member of a pair instead of conjugating.
        unpaired_vectors: bool,
    },
    RobustEigenstructure,
    Output,
    StaticOutput,
}

/// One input of the target.
#[derive(Debug, Arbitrary)]
pub struct Input {
    n: u8,
    m: u8,
    p: u8,
    a: Vec<Num>,
    b: Vec<Num>,
    c: Vec<Num>,
    transform: Option<Vec<Num>>,
    poles: Vec<PoleRequest>,
    tolerance: Option<Num>,
    max_condition: Option<Num>,
    design: Design,
}

/// The figures of the problem in which the rounding bounds are stated.
struct Scale {
    na: f64,
    nb: f64,
    nc: f64,
    /// `‖B‖ ‖C‖ / σ_min(C B)`: how much the equivalent control amplifies.
    amplification: f64,
}

/// The common checks of a switching matrix C on (A, B) with its sliding analysis; `None` when
/// the figures are outside the range where rounding bounds apply (the design still ran, for
/// panics).
fn check_surface(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    sliding: &SlidingAnalysis,
    what: &str,
) -> Option<Scale> {
    let (n, m) = (a.nrows(), b.ncols());
    assert_eq!(
        (c.nrows(), c.ncols()),
        (m, n),
        "{what}: C has the wrong shape"
    );
    assert!(all_finite(c), "{what}: non-finite C");
    let eigenvalues = sliding.sliding_eigenvalues();
    assert_eq!(
        eigenvalues.len(),
        n - m,
        "{what}: {} sliding eigenvalues for n − m = {}",
        eigenvalues.len(),
        n - m
    );
    assert!(
        eigenvalues
            .iter()
            .all(|l| l.re.is_finite() && l.im.is_finite()),
        "{what}: non-finite sliding eigenvalue {eigenvalues:?}"
    );
    let (na, nb, nc) = (frobenius(a), frobenius(b), frobenius(c));
    if !([na, nb, nc].iter().all(|&x| checkable(x)) && na.max(nb).max(nc) < CHECK_SCALE_LIMIT) {
        return None;
    }
    let cb = product(c, b);
    let eps = 1e3 * (n as f64) * f64::EPSILON;
    let cb_err = distance(cb.as_ref(), sliding.cb());
    assert!(
        cb_err <= eps * nc * nb + ABS_FLOOR,
        "{what}: reported C B differs from C B by {cb_err:e}"
    );
    let sigma_cb = smallest_singular_value(&to_complex(cb.as_ref()))?;
    assert!(
        sigma_cb > 0.0,
        "{what}: C B is singular (σ_min 0; ‖B‖ = {nb:e}, ‖C‖ = {nc:e}, C B = {cb:?}, reported {:?})",
        sliding.cb()
    );
    let amplification = nb * nc / sigma_cb;
    if amplification.is_nan() || amplification >= 1e8 {
        return None;
    }
    let scale = Scale {
        na,
        nb,
        nc,
        amplification,
    };
    for &lambda in eigenvalues {
        if let Some(s) = rosenbrock_sigma_min(a, b, c, lambda) {
            let bound = rounding_bound(&scale, n, lambda);
            assert!(
                s <= bound,
                "{what}: sliding eigenvalue {lambda} is not an invariant zero of (A, B, C): \
                 σ_min = {s:e} > {bound:e}"
            );
        }
    }
    Some(scale)
}

/// The backward error of a computed eigenvalue of the equivalent dynamics (formed from A, B
/// and `(C B)⁻¹ C`), as it shows in the Rosenbrock matrix.
fn rounding_bound(scale: &Scale, n: usize, lambda: Complex64) -> f64 {
    let eps = 1e3 * (n as f64) * f64::EPSILON;
    eps * (scale.na * (1.0 + scale.amplification) + scale.nb + scale.nc + lambda.norm()) + ABS_FLOOR
}

/// Checks that each requested eigenvalue is matched by a sliding eigenvalue within
/// `accuracy · max(1, max |λ|)` and is an invariant zero to that accuracy.
fn check_requested(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    scale: &Scale,
    requested: &[Complex64],
    accuracy: f64,
    what: &str,
) {
    let n = a.nrows();
    let size = requested.iter().map(|p| p.norm()).fold(1.0_f64, f64::max);
    if size >= CHECK_SCALE_LIMIT {
        return;
    }
    let allowed = accuracy * size * (1.0 + 1e-9);
    for &lambda in requested {
        if let Some(s) = rosenbrock_sigma_min(a, b, c, lambda) {
            let bound = allowed + rounding_bound(scale, n, lambda);
            assert!(
                s <= bound,
                "{what}: requested eigenvalue {lambda} is not an invariant zero: σ_min = {s:e} \
                 > {bound:e} (accuracy {accuracy:e})"
            );
        }
    }
}

fn to_complex(m: MatRef<'_, f64>) -> DMatrix<Complex64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| Complex64::new(m[(i, j)], 0.0))
}

/// The desired vectors of an eigenstructure request: one per pole, n entries each; the second
/// member of a conjugate pair gets the conjugate of the first's unless `unpaired`.
fn desired_vectors(
    drawn: &[Vec<Option<(Num, Num)>>],
    requested: &[Complex64],
    n: usize,
    unpaired: bool,
) -> Vec<DesiredEigenvector> {
    let mut out: Vec<Vec<Option<Complex64>>> = Vec::new();
    for (i, &lambda) in requested.iter().enumerate() {
        let previous = i.checked_sub(1).and_then(|j| requested.get(j).copied());
        if let (false, Some(prev), Some(last)) = (unpaired, previous, out.last()) {
            if lambda.im != 0.0 && prev == lambda.conj() {
                let conjugate: Vec<_> = last.iter().map(|e| e.map(|z| z.conj())).collect();
                out.push(conjugate);
                continue;
            }
        }
        let entries = drawn.get(i).map(Vec::as_slice).unwrap_or(&[]);
        let vector = (0..n)
            .map(|j| {
                entries.get(j).copied().flatten().map(|(re, im)| {
                    let im = if lambda.im == 0.0 { 0.0 } else { im.value() };
                    Complex64::new(re.value(), im)
                })
            })
            .collect();
        out.push(vector);
    }
    out.into_iter().map(DesiredEigenvector::new).collect()
}

/// Runs every check on one input.
pub fn check_input(input: &Input) {
    let n = dim(input.n, 5).max(1);
    let m = dim(input.m, 2).clamp(1, n);
    let p = dim(input.p, 3).max(1);
    let a = matrix(n, n, &input.a);
    let b = matrix(n, m, &input.b);
    let transform = input.transform.as_ref().map(|t| matrix(n, n, t));
    let requested = poles(&input.poles, 6);
    let eigenstructure_options = EigenstructureOptions {
        transform: transform.clone(),
        tolerance: value_or(input.tolerance, 1e-6),
        max_condition: value_or(input.max_condition, 1e12),
        ..Default::default()
    };
    match &input.design {
        Design::Quadratic(weight) => {
            let q = match weight {
                Weight::Gram(entries) => {
                    let l = matrix(n, n, entries);
                    product(l.transpose(), l.as_ref())
                }
                Weight::Given(entries) => matrix(n, n, entries),
            };
            let options = QuadraticSurfaceOptions {
                transform,
                ..Default::default()
            };
            let Ok(s) = design_quadratic_surface(a.as_ref(), b.as_ref(), q.as_ref(), &options)
            else {
                return;
            };
            let what = "quadratic surface";
            let Some(scale) = check_surface(a.as_ref(), b.as_ref(), s.c(), s.sliding(), what)
            else {
                return;
            };
            let k = s.k();
            let ck = Mat::from_fn(m, n, |i, j| {
                if j < n - m {
                    k[(i, j)]
                } else {
                    f64::from(u8::from(j - (n - m) == i))
                }
            });
            let t = s.regular_form().transform();
            let (nk, nt) = (frobenius(k), frobenius(t));
            if checkable(nk) && checkable(nt) {
                let err = distance(product(ck.as_ref(), t).as_ref(), s.c());
                let eps = 1e3 * (n as f64) * f64::EPSILON;
                assert!(
                    err <= eps * (nk + 1.0) * nt + ABS_FLOOR,
                    "{what}: C ≠ [K I] M by {err:e}"
                );
            }
            for &lambda in s.sliding_eigenvalues() {
                let bound = rounding_bound(&scale, n, lambda);
                assert!(
                    lambda.re < bound,
                    "{what}: unstable sliding eigenvalue {lambda}"
                );
            }
        }
        Design::Eigenstructure {
            vectors,
            unpaired_vectors,
        } => {
            let desired = desired_vectors(vectors, &requested, n, *unpaired_vectors);
            let Ok(s) = design_eigenstructure_surface(
                a.as_ref(),
                b.as_ref(),
                &requested,
                &desired,
                &eigenstructure_options,
            ) else {
                return;
            };
            check_eigenstructure(
                a.as_ref(),
                b.as_ref(),
                &s,
                &requested,
                &eigenstructure_options,
            );
            let c = s.c();
            let x = s.eigenvectors();
            let (nc, eps) = (frobenius(c), 1e3 * (n as f64) * f64::EPSILON);
            // x is fitted in the regular-form coordinates and mapped back by M⁻¹; K solves
            // K V = −W, with a residual of rounding times the condition of V.
            let rf = s.regular_form();
            let kappa_m = frobenius(rf.transform()) * frobenius(rf.inverse_transform());
            for j in 0..x.ncols() {
                let column: Vec<Complex64> = (0..n)
                    .map(|i| Complex64::new(x[(i, j)].re, x[(i, j)].im))
                    .collect();
                let norm = column.iter().map(|z| z.norm()).fold(0.0, f64::max);
                if !(checkable(norm) && checkable(nc) && kappa_m < CHECK_SCALE_LIMIT) {
                    continue;
                }
                for row in 0..m {
                    let value: Complex64 = (0..n).map(|i| column[i] * c[(row, i)]).sum();
                    let condition = 1.0 + s.reduced_eigenvector_condition();
                    let allowed = eps * nc * norm * condition * kappa_m * (n as f64) + ABS_FLOOR;
                    assert!(
                        value.norm() <= allowed,
                        "eigenstructure: eigenvector {j} is off the surface, (C x)[{row}] = {value}"
                    );
                }
            }
        }
        Design::RobustEigenstructure => {
            let Ok(s) = design_robust_eigenstructure_surface(
                a.as_ref(),
                b.as_ref(),
                &requested,
                &eigenstructure_options,
            ) else {
                return;
            };
            check_eigenstructure(
                a.as_ref(),
                b.as_ref(),
                &s,
                &requested,
                &eigenstructure_options,
            );
        }
        Design::Output | Design::StaticOutput => {
            let c_out = matrix(p, n, &input.c);
            let Ok(sys) = StateSpace::new(a.clone(), b.clone(), c_out.clone(), Mat::zeros(p, m))
            else {
                return;
            };
            let (f, c, sliding, requested_accuracy) = if matches!(input.design, Design::Output) {
                let Ok(s) = design_output_surface(&sys) else {
                    return;
                };
                (
                    s.output_gain().to_owned(),
                    s.c().to_owned(),
                    s.sliding().clone(),
                    None,
                )
            } else {
                let options = OutputSurfaceOptions {
                    tolerance: value_or(input.tolerance, 1e-6),
                    ..Default::default()
                };
                let Ok(s) = design_static_output_surface(&sys, &requested, &options) else {
                    return;
                };
                assert!(s.accuracy() <= options.tolerance, "static output: accuracy");
                (
                    s.output_gain().to_owned(),
                    s.c().to_owned(),
                    s.sliding().clone(),
                    Some((s.requested().to_vec(), s.accuracy())),
                )
            };
            let what = "output surface";
            let Some(scale) = check_surface(a.as_ref(), b.as_ref(), c.as_ref(), &sliding, what)
            else {
                return;
            };
            let (nf, ny) = (frobenius(f.as_ref()), frobenius(c_out.as_ref()));
            if !(checkable(nf) && checkable(ny)) {
                return;
            }
            let eps = 1e3 * (n as f64) * f64::EPSILON;
            let err = distance(product(f.as_ref(), c_out.as_ref()).as_ref(), c.as_ref());
            assert!(
                err <= eps * nf * ny + ABS_FLOOR,
                "{what}: C ≠ F C_y by {err:e}"
            );
            let fcb = product(c.as_ref(), b.as_ref());
            let err = distance(fcb.as_ref(), Mat::<f64>::identity(m, m).as_ref());
            let allowed = eps * nf * ny * scale.nb + ABS_FLOOR;
            assert!(err <= allowed, "{what}: F C_y B ≠ I by {err:e}");
            if let Some((assigned, accuracy)) = requested_accuracy {
                check_requested(
                    a.as_ref(),
                    b.as_ref(),
                    c.as_ref(),
                    &scale,
                    &assigned,
                    accuracy,
                    what,
                );
            }
        }
    }
}

fn check_eigenstructure(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    s: &vs_design::eigenstructure::EigenstructureSurface,
    requested: &[Complex64],
    options: &EigenstructureOptions,
) {
    let what = "eigenstructure surface";
    assert!(
        s.accuracy() <= options.tolerance,
        "{what}: accuracy {:e} above the tolerance {:e}",
        s.accuracy(),
        options.tolerance
    );
    let size = requested.iter().map(|p| p.norm()).fold(1.0_f64, f64::max);
    let d = bottleneck_distance(requested, s.sliding().sliding_eigenvalues());
    if size < CHECK_SCALE_LIMIT {
        assert!(
            d <= s.accuracy() * size * (1.0 + 1e-9) + ABS_FLOOR,
            "{what}: the sliding eigenvalues are {d:e} from the request, accuracy {:e}",
            s.accuracy()
        );
    }
    let Some(scale) = check_surface(a, b, s.c(), s.sliding(), what) else {
        return;
    };
    check_requested(a, b, s.c(), &scale, requested, s.accuracy(), what);
}

/// Decodes the bytes as libFuzzer's structured input does (`arbitrary_take_rest`) and runs
/// every check; bytes that do not decode are ignored, as the fuzz target ignores them.
pub fn check(data: &[u8]) {
    if let Ok(input) = Input::arbitrary_take_rest(Unstructured::new(data)) {
        check_input(&input);
    }
}
