//! Paper A's printed example (section 5): the plant and reference-model matrices as printed,
//! the permutation M and the switching vector C, validated [`StateSpace`] constructors, the
//! reduced four-state reference model on which the switching vector is designed, and the
//! reconstruction of a physical motor (eqs 1–4) that reproduces the printed A_p and B_p.
//!
//! # Reconstruction of the physical parameters
//!
//! The paper prints only the linearised matrices. Reading the entries with the symbolic A of
//! section 2 (entries numbered from 1 as in the paper):
//!
//! | printed entry | meaning | gives |
//! | --- | --- | --- |
//! | `B_p[4] = 111.11` | `1/L_a` | `L_a = 1/111.11 ≈ 0.009 H` |
//! | `A_p[4,4] = −133.33` | `−R_a/L_a` | `R_a ≈ 1.2 Ω` |
//! | `A_p[2,2] = −11.76` | `−1/T` | `T ≈ 0.0850 s` |
//! | `A_p[2,3] = 11.3` | `K/T` | `K ≈ 0.961` |
//! | `A_p[4,5] = −6666.66` | `−K_e ω'_0/L_a` | `K_e ω'_0 ≈ 60 V` |
//! | `A_p[4,2] = −120` | `−K_e i_f0/L_a` | `K_e i_f0 ≈ 1.08 V·s/rad` |
//! | `A_p[3,4] = 6.197` | `K_e i_f0/J` | `J ≈ 0.174 kg·m²` |
//! | `A_p[3,2] = −0.355` | `−f/J` | `f ≈ 0.0619 N·m·s/rad` |
//! | `A_p[3,5] = 27.268` | `K_e i_a0/J` | `K_e i_a0 ≈ 4.75 N·m/A` |
//! | `A_p[5,5] = −1` | `−R_f/L_f` | `R_f/L_f = 1 s⁻¹` |
//!
//! Only products such as `K_e i_f0` are determined, so two choices close the set:
//!
//! - the motor speed at the operating point `ω'_0 = 180 rad/s`
//!   ([`PAPER_A_MOTOR_SPEED_CHOICE`]): section 6 equates 0.2 p.u. with 36 rad/s, so 1 p.u. is
//!   180 rad/s. Then `K_e ≈ 0.333`, `i_f0 ≈ 3.24 A`, `i_a0 ≈ 14.3 A`;
//! - the field resistance `R_f = 60 Ω` ([`PAPER_A_FIELD_RESISTANCE_CHOICE`]), hence
//!   `L_f = 60 H` and `v_f0 = R_f i_f0 ≈ 194 V`, a plausible field winding for a machine of a
//!   few kilowatts. It enters only the field-control input `b = e5/L_f`.
//!
//! Eq (3) at rest then needs a load torque: `τ_L0 = K_e i_f0 i_a0 − f ω'_0 ≈ 4.26 N·m`
//! (about 28 % of the electromagnetic torque, the rest is friction), and eq (1) gives
//! `v_a0 = R_a i_a0 + K_e i_f0 ω'_0 ≈ 211.5 V`. The motor of the example is indeed "loaded".
//! [`paper_a_reconstruction`] computes all of this from the printed constants.
//!
//! The entries `A_p[3,2]` and `A_p[4,2]` are printed in column 2 (ω) while eqs (3) and (1)
//! put them in column 3 (ω'); the reconstruction takes their magnitudes, and
//! [`super::form::compare_with_printed_ap`] reports the difference.

use vs_design::{Mat, StateSpace};

use vs_plant::PlantError;
use vs_plant::block::LinearSystem;
use vs_plant::models::dc_motor::{DcMotor, DcMotorParams, DcMotorValues, OperatingPoint};
use vs_plant::models::gear::{GearParams, GearTruthModel, GearValues};

/// The printed plant matrix A_p of section 5 (armature control), rows as printed.
pub const PAPER_A_AP: [[f64; 5]; 5] = [
    [0.0, -1.0, 0.0, 0.0, 0.0],
    [0.0, -11.76, 11.3, 0.0, 0.0],
    [0.0, -0.355, 0.0, 6.197, 27.268],
    [0.0, -120.0, 0.0, -133.33, -6666.66],
    [0.0, 0.0, 0.0, 0.0, -1.0],
];

/// The printed plant input vector B_p of section 5 (`b = e4/L_a`).
pub const PAPER_A_BP: [f64; 5] = [0.0, 0.0, 0.0, 111.11, 0.0];

/// The printed reference-model matrix A_m of section 5 (rows 2 and 3 are identical: the
/// model is the motor without backlash, so x3 duplicates x2).
pub const PAPER_A_AM: [[f64; 5]; 5] = [
    [0.0, -1.0, 0.0, 0.0, 0.0],
    [0.0, -0.5336, 0.0, 5.769, 24.46],
    [0.0, -0.5336, 0.0, 5.769, 24.46],
    [0.0, -120.0, 0.0, -120.0, -5497.8],
    [0.0, 0.0, 0.0, 0.0, -1.0],
];

/// The printed reference-model input vector B_m of section 5.
pub const PAPER_A_BM: [f64; 5] = [0.0, 0.0, 0.0, 100.0, 0.0];

/// The disturbance vector D = e1 of section 2 (the disturbance F is the speed-reference
/// change, which enters through the integral state x1).
pub const PAPER_A_D: [f64; 5] = [1.0, 0.0, 0.0, 0.0, 0.0];

/// The printed 4×4 transformation M of section 5 (swaps the third and fourth states of the
/// reduced model [x1, x2, x4, x5], so that `MB = [0; B2]`).
pub const PAPER_A_M: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
    [0.0, 0.0, 1.0, 0.0],
];

/// The printed `MAM⁻¹` of section 5 (on the reduced model).
pub const PAPER_A_MAM_INV: [[f64; 4]; 4] = [
    [0.0, -1.0, 0.0, 0.0],
    [0.0, -0.5336, 24.46, 5.769],
    [0.0, 0.0, -1.0, 0.0],
    [0.0, -120.0, -5497.8, -120.0],
];

/// The printed switching vector `C = [−0.545, −0.398, −0.398, 1, 0]` of section 5 (five
/// entries, on the full state).
pub const PAPER_A_C: [f64; 5] = [-0.545, -0.398, -0.398, 1.0, 0.0];

/// The states of the full model kept in the reduced model (0-based, increasing): x1, x2, x4,
/// x5.
pub const PAPER_A_REDUCED_STATES: [usize; 4] = [0, 1, 3, 4];

/// Chosen motor speed at the operating point, ω'_0 = 1 p.u. = 180 rad/s (see the module doc).
pub const PAPER_A_MOTOR_SPEED_CHOICE: f64 = 180.0;

/// Chosen field resistance R_f = 60 Ω (only R_f/L_f is printed; see the module doc).
pub const PAPER_A_FIELD_RESISTANCE_CHOICE: f64 = 60.0;

/// The physical motor and operating point reconstructed from the printed A_p and B_p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperAReconstruction {
    /// The motor parameters.
    pub params: DcMotorParams,
    /// The loaded operating point (ω'_0 = 180 rad/s).
    pub operating_point: OperatingPoint,
}

/// Computes the motor parameters and the operating point from [`PAPER_A_AP`] and
/// [`PAPER_A_BP`] with the two documented choices, following the table of the module doc.
///
/// # Errors
/// None in practice: every value is a quotient of two printed non-zero entries of the right
/// sign, and the point balances eqs (1)–(4) to rounding; the signature carries the
/// validation of [`DcMotorParams::new`] and [`DcMotor::operating_point`].
pub fn paper_a_reconstruction() -> Result<PaperAReconstruction, PlantError> {
    let ap = PAPER_A_AP;
    let l_a = 1.0 / PAPER_A_BP[3];
    let r_a = -ap[3][3] * l_a;
    let t = -1.0 / ap[1][1];
    let k = ap[1][2] * t;
    let motor_speed = PAPER_A_MOTOR_SPEED_CHOICE;
    let k_e = -ap[3][4] * l_a / motor_speed;
    // K_e i_f0, printed in column 2 of row 4.
    let flux = -ap[3][1] * l_a;
    let i_f0 = flux / k_e;
    let j = flux / ap[2][3];
    // −f/J, printed in column 2 of row 3.
    let f = -ap[2][1] * j;
    let i_a0 = ap[2][4] * j / k_e;
    let r_f = PAPER_A_FIELD_RESISTANCE_CHOICE;
    let l_f = r_f / -ap[4][4];
    let load_torque = flux * i_a0 - f * motor_speed;
    let v_a0 = r_a * i_a0 + flux * motor_speed;
    let v_f0 = r_f * i_f0;
    let params = DcMotorParams::new(DcMotorValues {
        armature_resistance: r_a,
        armature_inductance: l_a,
        field_resistance: r_f,
        field_inductance: l_f,
        motor_constant: k_e,
        inertia: j,
        viscous_friction: f,
        backlash_gain: k,
        backlash_time_constant: t,
    })?;
    // 1e-12: the point is an equilibrium by construction, up to rounding of its quotients.
    let operating_point = DcMotor::new(params).operating_point(
        [k * motor_speed, motor_speed, i_a0, i_f0],
        [v_a0, v_f0, load_torque],
        1e-12,
    )?;
    Ok(PaperAReconstruction {
        params,
        operating_point,
    })
}

/// The motor of the example: [`paper_a_reconstruction`]'s parameters.
///
/// # Errors
/// As [`paper_a_reconstruction`].
pub fn paper_a_motor() -> Result<DcMotor, PlantError> {
    Ok(DcMotor::new(paper_a_reconstruction()?.params))
}

/// Gear parameters of a truth model consistent with the reconstructed motor
/// ([`paper_a_reconstruction`]), with these documented choices:
///
/// - electrical parameters and K_e as in the reconstruction;
/// - gear ratio n = 1: paper A's speeds ω and ω' are both measured in the same per-unit
///   (1 p.u. = 180 rad/s), and its K ≈ 0.961 is the describing-function gain of the
///   backlash, not a ratio (a real gear in steady contact has ω_l = ω_m/n exactly);
/// - inertia split J_m = 0.6 J, J_l = 0.4 J n², so `J_m + J_l/n² = J`;
/// - viscous friction split equally, f_m = f/2, f_l = n² f/2, so the total is f;
/// - Coulomb friction on the load F_c = 5 % of the operating-point load torque
///   (≈ 0.21 N·m), smoothed with ω_c = 0.1 rad/s;
/// - a stiff shaft: the locked two-inertia mode at ω_n = 200 rad/s (17 times the paper's
///   backlash pole 1/T = 11.76 rad/s) with damping ratio ζ = 0.1, i.e.
///   `k_s = ω_n² / (1/(n² J_m) + 1/J_l)` ≈ 1.67 kN·m/rad, `c_s = 2 ζ ω_n / (1/(n² J_m) + 1/J_l)`;
/// - backlash half-width α = 2 mrad (a gap of 4 mrad ≈ 0.23°), damping engaged over
///   δ = α/10.
///
/// # Errors
/// As [`paper_a_reconstruction`]; the derived values pass [`GearParams::new`].
pub fn paper_a_gear_params() -> Result<GearParams, PlantError> {
    let r = paper_a_reconstruction()?;
    let m = r.params.values();
    let n = 1.0;
    let j_m = 0.6 * m.inertia;
    let j_l = 0.4 * m.inertia * n * n;
    let compliance = 1.0 / (n * n * j_m) + 1.0 / j_l;
    let (omega_n, zeta) = (200.0, 0.1);
    let alpha = 2e-3;
    GearParams::new(GearValues {
        armature_resistance: m.armature_resistance,
        armature_inductance: m.armature_inductance,
        field_resistance: m.field_resistance,
        field_inductance: m.field_inductance,
        motor_constant: m.motor_constant,
        motor_inertia: j_m,
        motor_viscous_friction: 0.5 * m.viscous_friction,
        load_inertia: j_l,
        load_viscous_friction: 0.5 * m.viscous_friction * n * n,
        load_coulomb_friction: 0.05 * r.operating_point.load_torque(),
        coulomb_smoothing_speed: 0.1,
        gear_ratio: n,
        shaft_stiffness: omega_n * omega_n / compliance,
        shaft_damping: 2.0 * zeta * omega_n / compliance,
        backlash_half_width: alpha,
        damping_engagement_depth: alpha / 10.0,
    })
}

/// The truth model with [`paper_a_gear_params`].
///
/// # Errors
/// As [`paper_a_reconstruction`].
pub fn paper_a_gear_truth_model() -> Result<GearTruthModel, PlantError> {
    Ok(GearTruthModel::new(paper_a_gear_params()?))
}

fn square<const N: usize>(rows: &[[f64; N]; N]) -> Mat<f64> {
    let mut m = Mat::zeros(N, N);
    for (i, row) in rows.iter().enumerate() {
        for (j, &entry) in row.iter().enumerate() {
            m[(i, j)] = entry;
        }
    }
    m
}

fn column<const N: usize>(entries: &[f64; N]) -> Mat<f64> {
    let mut m = Mat::zeros(N, 1);
    for (i, &entry) in entries.iter().enumerate() {
        m[(i, 0)] = entry;
    }
    m
}

/// The printed plant (A_p, B_p) with the full state as output (C = I, D = 0).
///
/// # Errors
/// None in practice (the printed matrices are finite); the signature carries the validation
/// of [`StateSpace::new`].
pub fn paper_a_plant() -> Result<StateSpace, PlantError> {
    Ok(StateSpace::from_pair(
        square(&PAPER_A_AP),
        column(&PAPER_A_BP),
    )?)
}

/// The printed reference model (A_m, B_m) with the full state as output.
///
/// # Errors
/// As [`paper_a_plant`].
pub fn paper_a_model() -> Result<StateSpace, PlantError> {
    Ok(StateSpace::from_pair(
        square(&PAPER_A_AM),
        column(&PAPER_A_BM),
    )?)
}

/// The printed plant as a fixed-size run-time system.
///
/// # Errors
/// As [`paper_a_plant`].
pub fn paper_a_plant_system() -> Result<LinearSystem<5, 1, 5>, PlantError> {
    LinearSystem::from_state_space(&paper_a_plant()?)
}

/// The printed reference model as a fixed-size run-time system.
///
/// # Errors
/// As [`paper_a_plant`].
pub fn paper_a_model_system() -> Result<LinearSystem<5, 1, 5>, PlantError> {
    LinearSystem::from_state_space(&paper_a_model()?)
}

/// The reduced reference model of the design example: A_m and B_m restricted to the states
/// [x1, x2, x4, x5] ([`PAPER_A_REDUCED_STATES`]; x3 is dropped because it duplicates x2),
/// full-state output.
///
/// # Errors
/// As [`paper_a_plant`].
pub fn paper_a_reduced_model() -> Result<StateSpace, PlantError> {
    // The kept states in increasing order, as `PAPER_A_REDUCED_STATES` lists them.
    fn kept<T>(entries: &[T]) -> impl Iterator<Item = &T> {
        entries
            .iter()
            .enumerate()
            .filter(|(k, _)| PAPER_A_REDUCED_STATES.contains(k))
            .map(|(_, entry)| entry)
    }
    let n = PAPER_A_REDUCED_STATES.len();
    let mut a = Mat::zeros(n, n);
    let mut b = Mat::zeros(n, 1);
    for (i, (row, &b_entry)) in kept(&PAPER_A_AM).zip(kept(&PAPER_A_BM)).enumerate() {
        for (j, &entry) in kept(row).enumerate() {
            a[(i, j)] = entry;
        }
        b[(i, 0)] = b_entry;
    }
    Ok(StateSpace::from_pair(a, b)?)
}

/// The printed transformation M as a matrix.
pub fn paper_a_m() -> Mat<f64> {
    square(&PAPER_A_M)
}

/// The printed `MAM⁻¹` as a matrix.
pub fn paper_a_mam_inv() -> Mat<f64> {
    square(&PAPER_A_MAM_INV)
}

#[cfg(test)]
mod tests {
    use super::*;
    use vs_plant::block::ContinuousBlock;

    #[test]
    fn reconstruction_passes_validation_and_matches_the_hand_derivation() {
        let r = paper_a_reconstruction().unwrap();
        let v = r.params.values();
        assert_eq!(DcMotorParams::new(v).unwrap(), r.params);
        // Hand values from the module doc, to the digits the paper prints (4–5 significant).
        let close = |x: f64, y: f64, rel: f64| (x - y).abs() <= rel * y.abs();
        assert!(close(v.armature_inductance, 0.009, 1e-4));
        assert!(close(v.armature_resistance, 1.2, 1e-4));
        assert!(close(v.backlash_time_constant, 0.085, 1e-3));
        assert!(close(v.backlash_gain, 0.961, 1e-3));
        assert!(close(v.motor_constant, 1.0 / 3.0, 1e-4));
        assert!(close(v.inertia, 0.17428, 1e-4));
        assert!(close(v.viscous_friction, 0.06187, 1e-3));
        assert!(close(v.field_inductance, 60.0, 1e-12));
        let op = r.operating_point;
        assert!(close(op.field_current(), 3.24, 1e-4));
        assert!(close(op.armature_current(), 14.257, 1e-4));
        assert!(close(op.load_torque(), 4.260, 1e-3));
        assert!(close(op.armature_voltage(), 211.5, 1e-3));
        assert!(close(op.field_voltage(), 194.4, 1e-4));
    }

    #[test]
    fn reconstructed_operating_point_is_an_equilibrium() {
        let r = paper_a_reconstruction().unwrap();
        let motor = DcMotor::new(r.params);
        let op = r.operating_point;
        let dx = motor.derivative(0.0, &op.state(), &op.inputs());
        // Terms of eq (3) are ~90 rad/s², of eq (1) ~2e4 A/s: 1e-9 is rounding.
        assert!(dx.norm() < 1e-9, "{dx}");
        // The independent construction from the desired speed gives the same point.
        let again = motor
            .at_motor_speed(
                PAPER_A_MOTOR_SPEED_CHOICE,
                op.field_voltage(),
                op.load_torque(),
            )
            .unwrap();
        assert!((again.state() - op.state()).norm() < 1e-9);
        assert!((again.inputs() - op.inputs()).norm() < 1e-9);
    }

    #[test]
    fn gear_choices_keep_the_totals_of_the_reconstruction() {
        let m = paper_a_reconstruction().unwrap().params;
        let g = paper_a_gear_params().unwrap().values();
        let n2 = g.gear_ratio * g.gear_ratio;
        assert!((g.motor_inertia + g.load_inertia / n2 - m.inertia()).abs() < 1e-15);
        assert!(
            (g.motor_viscous_friction + g.load_viscous_friction / n2 - m.viscous_friction()).abs()
                < 1e-15
        );
        // The locked mode: eigenvalues of the undamped two-inertia shaft, recomputed from
        // k_s and the inertias, sit at ±200j rad/s.
        let omega2 = g.shaft_stiffness * (1.0 / (n2 * g.motor_inertia) + 1.0 / g.load_inertia);
        assert!((omega2.sqrt() - 200.0).abs() < 1e-9);
    }

    #[test]
    fn printed_matrices_build_validated_models() {
        let plant = paper_a_plant().unwrap();
        let model = paper_a_model().unwrap();
        assert_eq!((plant.n_states(), plant.n_inputs()), (5, 1));
        assert_eq!(model.a()[(3, 4)], -5497.8);
        assert_eq!(plant.b()[(3, 0)], 111.11);
        let sys = paper_a_plant_system().unwrap();
        assert_eq!(sys.to_state_space().unwrap(), plant);
        let msys = paper_a_model_system().unwrap();
        assert_eq!(msys.to_state_space().unwrap(), model);
    }
}
