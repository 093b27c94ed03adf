//! The two-inertia backlash truth model: invariants checked by simulation against
//! independent hand-derived quantities (energy, free coasting, rigid-body motion, the static
//! torque balance).

use nalgebra::SVector;
use vs_papers::paper_a::printed::{
    paper_a_gear_params, paper_a_gear_truth_model, paper_a_reconstruction,
};
use vs_plant::block::ContinuousBlock;
use vs_plant::models::{DcMotor, DcMotorParams, GearParams, GearTruthModel, GearValues};

use crate::integrate::rk4;

fn model(edit: impl FnOnce(&mut GearValues)) -> GearTruthModel {
    let mut v = paper_a_gear_params().unwrap().values();
    edit(&mut v);
    GearTruthModel::new(GearParams::new(v).unwrap())
}

/// Kinetic plus elastic energy `½J_m ω_m² + ½J_l ω_l² + ½k_s dz(φ)²`.
fn energy(v: &GearValues, x: &SVector<f64, 5>) -> f64 {
    let a = v.backlash_half_width;
    let dz = if x[4] > a {
        x[4] - a
    } else if x[4] < -a {
        x[4] + a
    } else {
        0.0
    };
    0.5 * v.motor_inertia * x[1] * x[1]
        + 0.5 * v.load_inertia * x[0] * x[0]
        + 0.5 * v.shaft_stiffness * dz * dz
}

#[test]
fn undamped_frictionless_gear_conserves_energy_through_impacts() {
    let gear = model(|v| {
        v.motor_viscous_friction = 0.0;
        v.load_viscous_friction = 0.0;
        v.load_coulomb_friction = 0.0;
        v.shaft_damping = 0.0;
    });
    let v = gear.params().values();
    // No field: no electromagnetic torque and no EMF, the mechanics are isolated.
    let x0 = SVector::<f64, 5>::new(0.0, 5.0, 0.0, 0.0, 0.0);
    let e0 = energy(&v, &x0);
    let mut impacts = 0;
    let mut inside = true;
    let mut worst = 0.0_f64;
    rk4(&gear, x0, SVector::zeros(), 1e-5, 100_000, |_, x| {
        worst = worst.max((energy(&v, x) - e0).abs() / e0);
        let now_inside = x[4].abs() <= v.backlash_half_width;
        if inside && !now_inside {
            impacts += 1;
        }
        inside = now_inside;
    });
    // The twist runs through the gap and bounces off both flanks many times in 1 s.
    assert!(impacts > 10, "{impacts} impacts");
    // RK4 with h = 1e-5 s against the 200 rad/s contact mode is accurate to ~(hω)⁴ per unit
    // time away from the contact kinks; each kink costs O(h²)-order local error. 1e-6 leaves
    // room for a few hundred impacts and still detects any energy leak of the model.
    assert!(worst < 1e-6, "relative energy drift {worst}");
    eprintln!("energy: {impacts} impacts, relative drift {worst:.3e}");
    // Momentum J_m ω_m + n J_l ω_l is conserved too (n = 1, no external torque).
    let x = rk4(&gear, x0, SVector::zeros(), 1e-5, 100_000, |_, _| {});
    let p0 = v.motor_inertia * 5.0;
    let p1 = v.motor_inertia * x[1] + v.gear_ratio * v.load_inertia * x[0];
    assert!((p1 - p0).abs() < 1e-9 * p0);
}

#[test]
fn inside_the_gap_the_load_coasts_as_if_uncoupled() {
    let gear = model(|v| v.load_coulomb_friction = 0.0);
    let v = gear.params().values();
    let (w0, tau_l) = (10.0, 1.0);
    // The motor is driven hard (field and armature on) but the twist starts at −α: the motor
    // accelerates while the load decelerates, so the twist opens through the gap.
    let x0 = SVector::<f64, 5>::new(w0, w0, 20.0, 3.0, -v.backlash_half_width);
    let u = SVector::<f64, 3>::new(100.0, v.field_resistance * 3.0, tau_l);
    let (f, j) = (v.load_viscous_friction, v.load_inertia);
    let mut checked = 0;
    let mut contact = false;
    rk4(&gear, x0, u, 1e-5, 10_000, |t, x| {
        // Only until the first contact: afterwards the load has been pushed.
        contact |= checked > 0 && x[4].abs() >= v.backlash_half_width;
        if !contact && x[4].abs() < v.backlash_half_width {
            // Exact solution of J_l ω̇ = −f_l ω − τ_L.
            let decay = (-f * t / j).exp();
            let exact = w0 * decay - tau_l / f * (1.0 - decay);
            // RK4 error with h = 1e-5 s on a 2.8 s time constant is ~1e-15 per step.
            assert!((x[0] - exact).abs() < 1e-9, "t = {t}: {} vs {exact}", x[0]);
            checked += 1;
        }
    });
    // The crossing of the 4 mrad gap takes a few milliseconds.
    assert!(checked > 100, "only {checked} samples inside the gap");
    // And the derivative itself: no shaft term in the load equation inside the gap.
    let x = SVector::<f64, 5>::new(3.0, 50.0, 15.0, 3.0, 0.5 * v.backlash_half_width);
    let dx = gear.derivative(0.0, &x, &u);
    let free = (-f * 3.0 - tau_l) / j;
    assert!((dx[0] - free).abs() < 1e-12 * free.abs());
}

#[test]
fn zero_gap_stiff_shaft_moves_as_the_rigid_motor() {
    // A stiff, well-damped shaft without gap and without Coulomb friction against the lumped
    // motor of eqs (1)–(3) with the total inertia and friction.
    let gear = model(|v| {
        v.backlash_half_width = 0.0;
        v.load_coulomb_friction = 0.0;
        v.shaft_stiffness = 1e5;
        v.shaft_damping = 60.0;
    });
    let v = gear.params().values();
    let mut rigid_values = paper_a_reconstruction().unwrap().params.values();
    rigid_values.inertia = v.motor_inertia + v.load_inertia;
    rigid_values.viscous_friction = v.motor_viscous_friction + v.load_viscous_friction;
    let rigid = DcMotor::new(DcMotorParams::new(rigid_values).unwrap());
    let op = paper_a_reconstruction().unwrap().operating_point;
    let i_f = op.field_current();
    let u = SVector::<f64, 3>::new(op.armature_voltage(), op.field_voltage(), op.load_torque());
    // Start from rest with the field established and the armature voltage switched on.
    let h = 2e-5;
    let n = 25_000;
    let mut truth = Vec::with_capacity(n);
    rk4(
        &gear,
        SVector::<f64, 5>::new(0.0, 0.0, 0.0, i_f, 0.0),
        u,
        h,
        n,
        |_, x| truth.push(*x),
    );
    let mut worst_track = 0.0_f64;
    let mut worst_rigid = 0.0_f64;
    let mut k = 0;
    rk4(
        &rigid,
        SVector::<f64, 4>::new(0.0, 0.0, 0.0, i_f),
        u,
        h,
        n,
        |t, x| {
            let g = truth[k];
            k += 1;
            if t > 0.02 {
                worst_track = worst_track.max((g[0] - g[1]).abs());
                worst_rigid = worst_rigid.max((g[0] - x[1]).abs());
            }
        },
    );
    // Shaft mode at √(k_s(1/J_m + 1/J_l)) ≈ 1.5 krad/s with ζ ≈ 0.5: after 20 ms the twist
    // rate is the acceleration torque divided by k_s, far below 0.05 rad/s (speeds reach
    // ~180 rad/s, accelerations ~1e3 rad/s²).
    assert!(
        worst_track < 0.05,
        "load and motor speed differ by {worst_track}"
    );
    assert!(
        worst_rigid < 0.05,
        "load and rigid motor differ by {worst_rigid}"
    );
    // The comparison covers the whole run-up: after 0.5 s the speed is above 150 rad/s.
    let last = truth[n - 1];
    assert!(last[1] > 150.0, "final speed {}", last[1]);
    eprintln!(
        "zero gap: |ω_l − ω_m| ≤ {worst_track:.3e}, |ω_l − ω'_rigid| ≤ {worst_rigid:.3e} rad/s"
    );
}

#[test]
fn steady_state_under_load_matches_the_hand_balance() {
    let gear = paper_a_gear_truth_model().unwrap();
    let v = gear.params().values();
    let op = paper_a_reconstruction().unwrap().operating_point;
    let (v_a, v_f, tau_l) = (
        op.armature_voltage(),
        op.field_voltage(),
        1.1 * op.load_torque(),
    );
    let i_f = v_f / v.field_resistance;
    let flux = v.motor_constant * i_f;
    let n = v.gear_ratio;
    // Hand balance at rest with tanh(ω_l/ω_c) = 1 (ω_l/ω_c ≈ 1800, so the error is e^-3600):
    // motor   K_e i_f i_a = f_m ω_m + τ_s/n,   i_a = (v_a − K_e i_f ω_m)/R_a,
    // load    τ_s = f_l ω_m/n + F_c + τ_L.
    let w_m = (flux * v_a / v.armature_resistance - (v.load_coulomb_friction + tau_l) / n)
        / (flux * flux / v.armature_resistance
            + v.motor_viscous_friction
            + v.load_viscous_friction / (n * n));
    let tau_s = v.load_viscous_friction * w_m / n + v.load_coulomb_friction + tau_l;
    let twist = tau_s / v.shaft_stiffness + v.backlash_half_width;
    let i_a = (v_a - flux * w_m) / v.armature_resistance;
    let x0 = SVector::<f64, 5>::new(0.0, 0.0, 0.0, i_f, 0.0);
    let u = SVector::<f64, 3>::new(v_a, v_f, tau_l);
    let x = rk4(&gear, x0, u, 2e-4, 20_000, |_, _| {});
    // After 4 s (≈ 20 mechanical time constants of 0.18 s) the transient is below 1e-8 of
    // the speed; the tolerances are relative 1e-6.
    assert!((x[1] - w_m).abs() < 1e-6 * w_m, "{} vs {w_m}", x[1]);
    assert!((x[0] - w_m / n).abs() < 1e-6 * w_m);
    assert!((x[2] - i_a).abs() < 1e-6 * i_a);
    assert!((x[4] - twist).abs() < 1e-6 * twist, "{} vs {twist}", x[4]);
    // The library's closed-form equilibrium at that speed is the same point.
    let eq = gear
        .params()
        .equilibrium_at_motor_speed(w_m, v_f, tau_l)
        .unwrap();
    assert!((eq.state - x).abs().max() < 1e-6 * w_m);
    assert!((eq.inputs[0] - v_a).abs() < 1e-9 * v_a);
    assert!(gear.derivative(0.0, &eq.state, &eq.inputs).norm() < 1e-9);
}
