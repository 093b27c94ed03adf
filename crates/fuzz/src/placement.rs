//! `place_poles` and `place_observer` on arbitrary (A, B) / (A, C) with n ≤ 6 and up to three
//! inputs or outputs, arbitrary pole requests (real poles, conjugate pairs, unpaired complex
//! poles, repeats, nearly conjugate pairs, NaN, huge values) and arbitrary options.
//!
//! Invariants on `Ok`:
//! - the gain is finite and of the right shape, the reported accuracy is within the
//!   requested tolerance, and the assigned poles plus the kept uncontrollable modes are n
//!   values;
//! - the request was honoured: with n poles requested, they match the assigned poles plus the
//!   uncontrollable modes (within the tolerance, by an optimal matching); with `n_c`
//!   requested, they match the assigned poles (within the conjugate tolerance);
//! - every target pole is an eigenvalue of the closed loop `A − B K` (`A − L C`) to the
//!   reported accuracy, checked by an SVD of `A − BK − λI` that does not depend on eigenvector
//!   conditioning (`vs_fuzz::assert_places`).
//!
//! Shared by the fuzz target (`fuzz_targets/placement.rs`) and the test that runs seeded random
//! inputs through the same checks in `cargo test`.

use super::shared::{
    Num, PoleRequest, all_finite, assert_places, bottleneck_distance, dim, frobenius, matrix,
    poles, product, value_or,
};
use arbitrary::{Arbitrary, Unstructured};
use num_complex::Complex64;
use vs_design::controllability::RankOptions;
use vs_design::placement::{
    CONJUGATE_TOLERANCE, PlacementMethod, PlacementOptions, place_observer, place_poles,
};

#[derive(Debug, Arbitrary)]
pub struct Input {
    n: u8,
    m: u8,
    observer: bool,
    a: Vec<Num>,
    b: Vec<Num>,
    poles: Vec<PoleRequest>,
    method: u8,
    tolerance: Option<Num>,
    max_condition: Option<Num>,
    max_sweeps: u8,
    allow_unstabilisable: bool,
    require_controllable: bool,
    rank_tolerance: Option<Num>,
}

/// Checks that the user's request was honoured by the assigned poles and kept modes.
fn check_request(
    user: &[Complex64],
    assigned: &[Complex64],
    modes: &[Complex64],
    n: usize,
    tolerance: f64,
    what: &str,
) {
    let scale = user.iter().map(|p| p.norm()).fold(1.0_f64, f64::max);
    // The member of a pair with Im > 0 and its exact conjugate are assigned: the partner moves
    // by at most the conjugate tolerance.
    let conj = 2.0 * CONJUGATE_TOLERANCE * scale;
    if user.len() == n {
        let mut target = assigned.to_vec();
        target.extend_from_slice(modes);
        let d = bottleneck_distance(user, &target);
        assert!(
            d <= tolerance * scale + conj,
            "{what}: the n requested poles {user:?} differ from assigned ∪ uncontrollable \
             {target:?} by {d:e}"
        );
    } else {
        assert_eq!(user.len(), assigned.len(), "{what}: n_c poles requested");
        let d = bottleneck_distance(user, assigned);
        assert!(
            d <= conj,
            "{what}: the requested poles {user:?} differ from the assigned {assigned:?} by {d:e}"
        );
    }
}

/// The target's calls and checks on one structured input.
pub fn check_input(input: &Input) {
    let n = dim(input.n, 6).max(1);
    let m = dim(input.m, 3);
    let a = matrix(n, n, &input.a);
    let requested = poles(&input.poles, 8);
    let options = PlacementOptions {
        method: match input.method % 8 {
            0 => PlacementMethod::Ackermann,
            1 => PlacementMethod::ControllerHessenberg,
            2 => PlacementMethod::Robust,
            _ => PlacementMethod::Auto,
        },
        tolerance: value_or(input.tolerance, 1e-6),
        max_condition: value_or(input.max_condition, 1e12),
        max_sweeps: usize::from(input.max_sweeps % 60),
        allow_unstabilisable: input.allow_unstabilisable,
        require_controllable: input.require_controllable,
        rank: RankOptions {
            relative_tolerance: input.rank_tolerance.map(Num::value),
            ..Default::default()
        },
        ..Default::default()
    };
    if input.observer {
        let c = matrix(m, n, &input.b);
        let Ok(obs) = place_observer(a.as_ref(), c.as_ref(), &requested, &options) else {
            return;
        };
        let l = obs.gain();
        assert_eq!((l.nrows(), l.ncols()), (n, m), "observer gain shape");
        assert!(all_finite(l), "non-finite observer gain");
        assert!(
            obs.accuracy() <= options.tolerance,
            "observer accuracy {} above tolerance {}",
            obs.accuracy(),
            options.tolerance
        );
        let dual = obs.dual();
        check_request(
            &requested,
            dual.requested(),
            dual.uncontrollable_modes(),
            n,
            options.tolerance,
            "observer",
        );
        let mut target = dual.requested().to_vec();
        target.extend_from_slice(obs.unobservable_modes());
        let closed = &a - product(l, c.as_ref());
        let formation = frobenius(a.as_ref()) + frobenius(l) * frobenius(c.as_ref());
        assert_places(
            closed.as_ref(),
            &target,
            obs.accuracy(),
            formation,
            "A − L C",
        );
    } else {
        let b = matrix(n, m, &input.b);
        let Ok(p) = place_poles(a.as_ref(), b.as_ref(), &requested, &options) else {
            return;
        };
        let k = p.gain();
        assert_eq!((k.nrows(), k.ncols()), (m, n), "gain shape");
        assert!(all_finite(k), "non-finite gain");
        assert!(
            p.accuracy() <= options.tolerance,
            "accuracy {} above tolerance {}",
            p.accuracy(),
            options.tolerance
        );
        assert_ne!(
            p.method(),
            PlacementMethod::Auto,
            "the method used is never Auto"
        );
        check_request(
            &requested,
            p.requested(),
            p.uncontrollable_modes(),
            n,
            options.tolerance,
            "state feedback",
        );
        let mut target = p.requested().to_vec();
        target.extend_from_slice(p.uncontrollable_modes());
        let closed = &a - product(b.as_ref(), k);
        let formation = frobenius(a.as_ref()) + frobenius(b.as_ref()) * frobenius(k);
        assert_places(closed.as_ref(), &target, p.accuracy(), formation, "A − B K");
    }
}

/// Decodes the bytes as libFuzzer's structured input does (`arbitrary_take_rest`) and runs
/// [`check_input`]; bytes that do not decode are skipped, as libFuzzer skips them.
pub fn check(data: &[u8]) {
    if let Ok(input) = Input::arbitrary_take_rest(Unstructured::new(data)) {
        check_input(&input);
    }
}
