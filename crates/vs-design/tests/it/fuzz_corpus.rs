//! The committed seeds of the fuzz target `surface_designs` replayed through the target's own
//! checks (`crates/fuzz/src/surfaces.rs`, with the shared inputs and references of
//! `crates/fuzz/src/shared.rs`), so that `cargo test` runs them without libFuzzer; then
//! seeded random inputs through the same checks, and the reference SVD of the targets
//! against singular values known in closed form. The targets `state_space`, `placement` and
//! `regular_form_surface` (no committed seeds) get seeded random inputs through their checks.

use std::path::Path;

use nalgebra::DMatrix;
use num_complex::Complex64;

#[path = "../../../fuzz/src/placement.rs"]
#[allow(unreachable_pub, dead_code)]
mod placement;
#[path = "../../../fuzz/src/random_pass.rs"]
#[allow(unreachable_pub)]
mod random_pass;
#[path = "../../../fuzz/src/regular_form_surface.rs"]
#[allow(unreachable_pub, dead_code)]
mod regular_form_surface;

use random_pass::{random_pass, replay_seeds};
#[path = "../../../fuzz/src/shared.rs"]
#[allow(unreachable_pub, dead_code, missing_docs)]
mod shared;
#[path = "../../../fuzz/src/state_space.rs"]
#[allow(unreachable_pub, dead_code)]
mod state_space;
#[path = "../../../fuzz/src/surfaces.rs"]
#[allow(unreachable_pub, dead_code)]
mod surfaces;

/// The committed seeds of the three targets (libFuzzer's minimised corpus after a short
/// coverage-guided run, `crates/fuzz/smoke`) through their checks.
#[test]
fn the_design_fuzz_seeds_replay_without_failures() {
    for (target, check) in [
        ("state_space", state_space::check as fn(&[u8])),
        ("placement", placement::check),
        ("regular_form_surface", regular_form_surface::check),
    ] {
        let count = replay_seeds(target, check);
        assert!(count >= 100, "{count} seeds of {target}");
    }
}

#[test]
fn random_inputs_pass_the_state_space_checks() {
    random_pass(1801, 10000, 600, state_space::check);
}

#[test]
fn random_inputs_pass_the_placement_checks() {
    // About 1 in 40 of these inputs is a valid request that is placed (measured once by
    // counting in the check: 284 placements out of 10,923 calls): most random pole lists do
    // not have n or n_c entries.
    random_pass(1802, 20000, 400, placement::check);
}

#[test]
fn random_inputs_pass_the_regular_form_checks() {
    random_pass(1803, 20000, 400, regular_form_surface::check);
}

#[test]
fn the_surface_fuzz_seeds_replay_without_failures() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/seeds/surface_designs");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        surfaces::check(&std::fs::read(entry.unwrap().path()).unwrap());
        count += 1;
    }
    assert!(count >= 20, "{count} seeds in {}", dir.display());
}

/// Seeded random inputs through the target's checks (`crates/fuzz/src/random_pass.rs`).
#[test]
fn random_inputs_pass_the_surface_checks() {
    random_pass(18, 600, 400, surfaces::check);
}

/// The targets' reference SVD (one-sided Jacobi) on matrices whose singular values are known:
/// `U diag(σ) Vᴴ` from two complex plane rotations, with σ spanning 1e-120 to 5e25 (nalgebra
/// 0.35's SVD, the reference before, panics with "Singular value was NaN" on entries of such
/// mixed sizes), a zero matrix, a wide matrix, and a non-finite one (no answer, no panic).
#[test]
fn the_reference_svd_meets_known_singular_values() {
    let rotation = |n: usize, p: usize, q: usize, angle: f64, phase: f64| {
        let mut r = DMatrix::<Complex64>::identity(n, n);
        let (c, s) = (angle.cos(), angle.sin());
        let e = Complex64::from_polar(1.0, phase);
        r[(p, p)] = Complex64::new(c, 0.0);
        r[(q, q)] = Complex64::new(c, 0.0);
        r[(p, q)] = -e * s;
        r[(q, p)] = e.conj() * s;
        r
    };
    for sigma in [
        [3.0, 2.0, 1.0],
        [5e25, 1.0, 4e-120],
        [1.0, 1e-8, 1e-16],
        [7.5, 7.5, 7.5],
    ] {
        let u = rotation(3, 0, 2, 0.7, 0.3) * rotation(3, 0, 1, -1.1, 2.0);
        let v = rotation(3, 1, 2, 0.4, -0.9) * rotation(3, 0, 1, 2.2, 0.1);
        let d = DMatrix::from_fn(3, 3, |i, j| {
            Complex64::new(if i == j { sigma[i] } else { 0.0 }, 0.0)
        });
        let a = &u * d * v.adjoint();
        let smallest = sigma.iter().copied().fold(f64::INFINITY, f64::min);
        let computed = shared::smallest_singular_value(&a).unwrap();
        // One-sided Jacobi has a backward error of rounding times the largest σ.
        let allowed = 64.0 * f64::EPSILON * sigma[0];
        assert!(
            (computed - smallest).abs() <= allowed,
            "σ = {sigma:?}: computed σ_min {computed:e}"
        );
    }
    assert_eq!(
        shared::smallest_singular_value(&DMatrix::zeros(2, 3)),
        Some(0.0)
    );
    let wide = DMatrix::from_fn(2, 3, |i, j| {
        Complex64::new(f64::from(u8::from(i == j)) * 2.0, 0.0)
    });
    assert_eq!(shared::smallest_singular_value(&wide), Some(2.0));
    let mut bad = DMatrix::<Complex64>::identity(2, 2);
    bad[(0, 1)] = Complex64::new(f64::NAN, 0.0);
    assert_eq!(shared::smallest_singular_value(&bad), None);
}
