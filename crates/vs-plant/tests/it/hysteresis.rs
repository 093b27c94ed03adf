//! Property tests of the extended hysteresis (paper B, Section II, Remark 2.1,
//! Assumption 2.3), seeded.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use vs_plant::block::{ElementState, ScalarElement};
use vs_plant::nonlinear::{
    Backlash, Branch, DeadZone, Deviation, Hysteresis, HysteresisCoefficients, HysteresisParams,
    Parameter, ParameterBox,
};

fn config(seed: u64) -> Config {
    Config {
        cases: 256,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..Config::default()
    }
}

prop_compose! {
    fn coefficients()(
        m_l in 0.5..3.0_f64, m_r in 0.5..3.0_f64,
        m_t in 0.0..0.45_f64, m_b in 0.0..0.45_f64,
        m_s in 0.1..3.0_f64, m_i in 0.1..3.0_f64,
        c_t in 0.1..2.0_f64, c_b in -2.0..-0.1_f64,
        c_r in 0.1..2.0_f64, c_l in -2.0..-0.1_f64,
    ) -> HysteresisCoefficients {
        HysteresisCoefficients { m_t, m_l, m_r, m_b, m_s, m_i, c_t, c_l, c_r, c_b }
    }
}

fn inputs() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-8.0..8.0_f64, 1..150)
}

/// An initial state inside the loop: `u0 = F_asc(v0) + t (F_desc(v0) − F_asc(v0))`.
fn initial_output(p: &HysteresisParams, v0: f64, t: f64) -> f64 {
    let (lo, hi) = (p.ascending(v0), p.descending(v0));
    (lo + t * (hi - lo)).clamp(lo, hi)
}

proptest! {
    #![proptest_config(config(0x5eed_0001))]

    /// The output stays between the boundaries, and the boundaries are ordered.
    #[test]
    fn output_stays_in_the_loop(k in coefficients(), v0 in -8.0..8.0_f64, t in 0.0..1.0_f64, vs in inputs()) {
        let params = HysteresisParams::new(k);
        prop_assume!(params.is_ok());
        let params = params.unwrap();
        let mut h = Hysteresis::new(params, v0, initial_output(&params, v0, t)).unwrap();
        for &v in &vs {
            let u = h.step(v);
            let (lo, hi) = (params.ascending(v), params.descending(v));
            // Rounding of the corner coordinates can order the boundaries wrongly by a few
            // ulps near a corner; 1e-12 is far above that and far below any loop width here.
            prop_assert!(lo <= hi + 1e-12, "F_asc {lo} > F_desc {hi} at {v}");
            prop_assert!(u >= lo - 1e-12 && u <= hi + 1e-12, "u = {u} not in [{lo}, {hi}]");
        }
    }

    /// Refining the input sampling (linear interpolation between samples) does not change
    /// the output at the shared sample times.
    #[test]
    fn sampling_rate_does_not_matter(k in coefficients(), v0 in -8.0..8.0_f64, t in 0.0..1.0_f64,
                                     vs in inputs(), refine in 2..6_usize) {
        let params = HysteresisParams::new(k);
        prop_assume!(params.is_ok());
        let params = params.unwrap();
        let u0 = initial_output(&params, v0, t);
        let mut coarse = Hysteresis::new(params, v0, u0).unwrap();
        let mut fine = Hysteresis::new(params, v0, u0).unwrap();
        let mut previous = v0;
        for &v in &vs {
            let u_coarse = coarse.step(v);
            for j in 1..refine {
                let s = j as f64 / refine as f64;
                fine.step(previous + s * (v - previous));
            }
            let u_fine = fine.step(v);
            previous = v;
            // Outputs are O(10); splitting one increment into `refine` rounds at most a few
            // ulps per sample, and errors do not grow (the clamp is non-expansive).
            prop_assert!((u_coarse - u_fine).abs() <= 1e-11, "{u_coarse} vs {u_fine}");
        }
    }
}

proptest! {
    #![proptest_config(config(0x5eed_0002))]

    /// Backlash (Remark 2.1): the hysteresis with the backlash parameters reproduces the play
    /// operator `u = clamp(u_prev, m (v − D), m (v + D))` to machine precision. The two
    /// evaluate the same floating-point expressions, so equality is exact.
    #[test]
    fn backlash_case_is_the_play_operator(m in 0.1..5.0_f64, d in 0.01..2.0_f64,
                                          v0 in -3.0..3.0_f64, t in 0.0..1.0_f64, vs in inputs()) {
        let params = HysteresisParams::backlash(m, d).unwrap();
        let u0 = initial_output(&params, v0, t);
        let mut h = Hysteresis::new(params, v0, u0).unwrap();
        let mut play = Backlash::new(d, m, v0, u0).unwrap();
        for &v in &vs {
            prop_assert_eq!(h.step(v), play.step(v));
        }
        prop_assert_eq!(h.state().output, play.state().output);
    }

    /// Dead zone (Remark 2.1): the collapsed loop reproduces the memoryless dead zone to
    /// machine precision (again the same expressions, so exactly).
    #[test]
    fn dead_zone_case_is_the_dead_zone(c_l in -2.0..-0.01_f64, c_r in 0.01..2.0_f64,
                                       m_l in 0.1..5.0_f64, m_r in 0.1..5.0_f64, vs in inputs()) {
        let params = HysteresisParams::dead_zone(c_l, c_r, m_l, m_r).unwrap();
        let mut h = Hysteresis::new(params, 0.0, 0.0).unwrap();
        let mut dz = DeadZone::new(c_l, c_r, m_l, m_r).unwrap();
        for &v in &vs {
            prop_assert_eq!(h.step(v), dz.step(v));
        }
    }

    /// Assumption 2.3: for random parameters inside the box, every branch differs from the
    /// nominal one by at most the computed bound.
    #[test]
    fn branch_bounds_hold_inside_the_box(k in coefficients(),
                                         rel in prop::array::uniform10(0.0..0.15_f64),
                                         pick in prop::array::uniform10(-1.0..=1.0_f64),
                                         v in -6.0..6.0_f64) {
        let deviations: Vec<(Parameter, Deviation)> = Parameter::ALL
            .iter()
            .zip(rel)
            .map(|(&p, r)| (p, Deviation::Relative(r)))
            .collect();
        let bx = ParameterBox::new(k, &deviations);
        prop_assume!(bx.is_ok());
        let bx = bx.unwrap();
        let mut sample = k;
        for (&p, s) in Parameter::ALL.iter().zip(pick) {
            sample = sample.with(p, k.get(p) + s * bx.radius(p));
        }
        prop_assert!(bx.contains(&sample));
        for b in Branch::ALL {
            let deviation = (sample.branch_value(b, v) - bx.nominal_branch(b, v)).abs();
            prop_assert!(deviation <= bx.deviation_bound(b, v),
                "branch {:?} at v = {}: |f − f̂| = {} > {}", b, v, deviation, bx.deviation_bound(b, v));
        }
    }
}

/// The corner of the box is attained on the affine branches: the bound is tight there.
#[test]
fn affine_bounds_are_attained() {
    let k = HysteresisCoefficients {
        m_t: 0.2,
        m_l: 1.5,
        m_r: 1.0,
        m_b: 0.1,
        m_s: 0.5,
        m_i: 0.7,
        c_t: 1.0,
        c_l: -0.5,
        c_r: 0.5,
        c_b: -1.0,
    };
    let deviations = [
        (Parameter::MT, Deviation::Absolute(0.05)),
        (Parameter::CT, Deviation::Relative(0.1)),
    ];
    let bx = ParameterBox::new(k, &deviations).unwrap();
    // Vertex m_t = 0.25, c_t = 1.1 at v = 2: 0.25·2 + 1.1 − (0.2·2 + 1) = 0.2.
    let vertex = k.with(Parameter::MT, 0.25).with(Parameter::CT, 1.1);
    let attained = vertex.branch_value(Branch::Top, 2.0) - bx.nominal_branch(Branch::Top, 2.0);
    let bound = bx.deviation_bound(Branch::Top, 2.0);
    assert!((attained - 0.2).abs() < 1e-15);
    assert!(bound >= attained && bound - attained < 1e-14);
}
