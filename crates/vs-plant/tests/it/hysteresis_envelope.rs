//! The guaranteed envelopes of an uncertain hysteresis and their inverses, against the
//! element itself: simulated elements of the box (its vertices and random interior parameter
//! sets) driven by dense command sweeps never leave `[L(v), U(v)]`; the commands the inverses
//! return hold the output on the demanded side from any state of the loop; and each inverse
//! undoes its envelope (`L⁻¹(L(v)) = v` where L strictly increases). Seeded.

use rand::{Rng, SeedableRng};
use vs_plant::block::ScalarElement;
use vs_plant::nonlinear::{
    Deviation, Hysteresis, HysteresisCoefficients, HysteresisEnvelope, HysteresisParams, Parameter,
    ParameterBox,
};

fn nominal() -> HysteresisCoefficients {
    HysteresisCoefficients {
        m_t: 0.25,
        m_l: 2.2,
        m_r: 1.8,
        m_b: 0.15,
        m_s: 1.1,
        m_i: 1.3,
        c_t: 0.18,
        c_l: -0.1,
        c_r: 0.12,
        c_b: -0.22,
    }
}

/// Slopes ±15 %, intercepts ±35 % about [`nominal`].
fn uncertain() -> ParameterBox {
    let mut d = Vec::new();
    for p in Parameter::ALL {
        let r = match p {
            Parameter::CT | Parameter::CL | Parameter::CR | Parameter::CB => 0.35,
            _ => 0.15,
        };
        d.push((p, Deviation::Relative(r)));
    }
    ParameterBox::new(nominal(), &d).unwrap()
}

/// Vertices of the full box that are valid parameter sets (corner order may fail at a
/// few; those are not hystereses of the model and are skipped).
fn vertices(bx: &ParameterBox) -> Vec<HysteresisParams> {
    let k0 = nominal();
    (0..1024_u32)
        .filter_map(|vertex| {
            let mut k = k0;
            for (bit, &p) in Parameter::ALL.iter().enumerate() {
                let s = if vertex & (1 << bit) == 0 { -1.0 } else { 1.0 };
                k = k.with(p, k0.get(p) + s * bx.radius(p));
            }
            HysteresisParams::new(k).ok()
        })
        .collect()
}

#[test]
fn guaranteed_inputs_hold_for_simulated_elements() {
    let bx = uncertain();
    let env = HysteresisEnvelope::new(bx);
    for &target in &[-1.0, -0.3, -0.1, 0.0, 0.12, 0.5, 1.5] {
        let up = env.input_guaranteeing_at_least(target).unwrap();
        let down = env.input_guaranteeing_at_most(target).unwrap();
        assert!(env.lower(up) >= target - 1e-9);
        assert!(env.upper(down) <= target + 1e-9);
        for p in vertices(&bx) {
            // Start at either extreme of the loop, then move to the guaranteed input.
            for start in [-3.0, 3.0] {
                let mut h = Hysteresis::new(p, start, p.ascending(start)).unwrap();
                assert!(h.step(up) >= target - 1e-9);
                assert!(h.step(down) <= target + 1e-9);
            }
        }
    }
    // The slice of a sensor reading contains the simulated inputs.
    let (lo, hi) = env.inputs_consistent_with(0.05).unwrap();
    for p in vertices(&bx) {
        let y_low = p.descending_inverse(0.05);
        let y_high = p.ascending_inverse(0.05);
        assert!(lo <= y_low + 1e-9 && y_high <= hi + 1e-9);
    }
    assert!(env.largest_width(1.0, 101) > nominal().c_t - nominal().c_b);
}

#[test]
fn random_commands_hold_for_simulated_vertex_elements() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let bx = uncertain();
    let env = HysteresisEnvelope::new(bx);
    let sets = vertices(&bx);
    for _ in 0..40 {
        let target = rng.random_range(-2.0..2.0);
        let up = env.input_guaranteeing_at_least(target).unwrap();
        let down = env.input_guaranteeing_at_most(target).unwrap();
        for p in &sets {
            // Independent of the envelope: the element's own boundaries and motion.
            assert!(p.ascending(up) >= target - 1e-12);
            assert!(p.descending(down) <= target + 1e-12);
            let start = rng.random_range(-3.0..3.0);
            let mut h = Hysteresis::new(*p, start, p.descending(start)).unwrap();
            assert!(h.step(up) >= target - 1e-12);
            assert!(h.step(down) <= target + 1e-12);
        }
        // The slice of a reading contains every vertex's consistent inputs.
        let w = 0.5 * target;
        let (lo, hi) = env.inputs_consistent_with(w).unwrap();
        for p in &sets {
            let margin = 1e-12;
            assert!(lo <= p.descending_inverse(w) + margin);
            assert!(p.ascending_inverse(w) <= hi + margin);
        }
    }
}

/// A parameter set drawn uniformly from the box, if it is a valid loop (corner order can
/// fail near some vertices).
fn random_member(bx: &ParameterBox, rng: &mut impl Rng) -> Option<HysteresisParams> {
    let centre = bx.nominal_coefficients();
    let mut k = centre;
    for p in Parameter::ALL {
        let r = bx.radius(p);
        let offset = if r > 0.0 {
            rng.random_range(-r..=r)
        } else {
            0.0
        };
        k = k.with(p, centre.get(p) + offset);
    }
    assert!(bx.contains(&k));
    HysteresisParams::new(k).ok()
}

/// A dense command sweep: a triangle wave through random turning points in `[−2.5, 2.5]`,
/// in steps of 0.005, so that minor loops start anywhere inside the major one.
fn sweep(rng: &mut impl Rng) -> Vec<f64> {
    let mut commands = Vec::new();
    let mut v = 0.0_f64;
    for _ in 0..12 {
        let turn: f64 = rng.random_range(-2.5..2.5);
        let steps = ((turn - v).abs() / 0.005).ceil().max(1.0) as usize;
        for k in 1..=steps {
            commands.push(v + (turn - v) * k as f64 / steps as f64);
        }
        v = turn;
    }
    commands
}

#[test]
fn simulated_elements_stay_between_the_envelopes() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(23);
    let bx = uncertain();
    let env = HysteresisEnvelope::new(bx);
    let mut members = vertices(&bx);
    let wanted = members.len() + 200;
    while members.len() < wanted {
        if let Some(p) = random_member(&bx, &mut rng) {
            members.push(p);
        }
    }
    let commands = sweep(&mut rng);
    assert!(commands.len() > 2000);
    for p in &members {
        // Start inside the loop at v = 0, halfway between the boundaries.
        let u0 = 0.5 * (p.ascending(0.0) + p.descending(0.0));
        let mut h = Hysteresis::new(*p, 0.0, u0).unwrap();
        for &v in &commands {
            let u = h.step(v);
            // The envelopes carry a 16 ε rounding margin; 1e-12 covers the element's own
            // rounding of the branch formulas at |v| ≤ 2.5.
            assert!(
                env.lower(v) <= u + 1e-12,
                "L({v}) = {} > u = {u}",
                env.lower(v)
            );
            assert!(
                env.upper(v) >= u - 1e-12,
                "U({v}) = {} < u = {u}",
                env.upper(v)
            );
        }
    }
}

#[test]
fn inverses_undo_their_envelopes() {
    let env = HysteresisEnvelope::new(uncertain());
    let mut strict = 0;
    for k in 0..=800 {
        let v = -2.0 + 4.0 * k as f64 / 800.0;
        let scale = v.abs().max(1.0);
        // The inverses keep 1e-10 (relative) from a region end; allow twice that.
        let clear = 2e-10 * scale;
        // Where the envelope rises over [v − h, v], its inverse must land within h of v.
        let h = 1e-6 * scale;

        let t = env.lower(v);
        let back = env.input_guaranteeing_at_least(t).unwrap();
        assert!(env.lower(back) >= t, "L(L⁻¹({t})) < {t}");
        assert!(back <= v + clear, "L⁻¹(L({v})) = {back}");
        if env.lower(v - h) < t {
            assert!(back >= v - h, "L⁻¹(L({v})) = {back}");
            strict += 1;
        }

        let t = env.upper(v);
        let back = env.input_guaranteeing_at_most(t).unwrap();
        assert!(env.upper(back) <= t, "U(U⁻¹({t})) > {t}");
        assert!(back >= v - clear, "U⁻¹(U({v})) = {back}");
        if env.upper(v + h) > t {
            assert!(back <= v + h, "U⁻¹(U({v})) = {back}");
            strict += 1;
        }
    }
    // Both envelopes rise almost everywhere (they are flat only where a corner clamps).
    assert!(strict > 1400, "{strict} strict points of 1602");
}
