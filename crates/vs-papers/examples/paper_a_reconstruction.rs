//! Prints the physical motor reconstructed from paper A's printed A_p and B_p, its operating
//! point, the entries where the Jacobian of eqs (1)–(4) differs from the print, and the
//! eigenvalues of both matrices.
//!
//! `cargo run -p vs-plant --example paper_a_reconstruction`
#![allow(clippy::print_stdout)]

use vs_design::dense::{eigenvalues, from_static};
use vs_papers::paper_a::form::{PaperAForm, compare_with_printed_ap};
use vs_papers::paper_a::printed::{paper_a_plant, paper_a_reconstruction};
use vs_plant::PlantError;
use vs_plant::models::{DcMotor, MotorControl};

fn main() -> Result<(), PlantError> {
    let r = paper_a_reconstruction()?;
    let v = r.params.values();
    println!(
        "R_a = {:.6} Ω, L_a = {:.6e} H",
        v.armature_resistance, v.armature_inductance
    );
    println!(
        "R_f = {:.6} Ω, L_f = {:.6} H",
        v.field_resistance, v.field_inductance
    );
    println!(
        "K_e = {:.6}, J = {:.6} kg m², f = {:.6e} N m s/rad",
        v.motor_constant, v.inertia, v.viscous_friction
    );
    println!(
        "K = {:.6}, T = {:.6} s",
        v.backlash_gain, v.backlash_time_constant
    );
    let op = r.operating_point;
    println!(
        "ω'_0 = {:.4} rad/s, ω_0 = {:.4} rad/s, i_a0 = {:.5} A, i_f0 = {:.5} A",
        op.motor_speed(),
        op.load_speed(),
        op.armature_current(),
        op.field_current()
    );
    println!(
        "v_a0 = {:.4} V, v_f0 = {:.4} V, τ_L0 = {:.5} N m",
        op.armature_voltage(),
        op.field_voltage(),
        op.load_torque()
    );
    let form = PaperAForm::of_motor(&DcMotor::new(r.params), &op, MotorControl::Armature)?;
    println!("entries of the Jacobian that differ from the printed A_p (paper's numbering):");
    for e in compare_with_printed_ap(&form.a, 1e-12)? {
        println!(
            "  ({}, {}): computed {:.6}, printed {:.6}, difference {:.6}",
            e.row + 1,
            e.col + 1,
            e.computed,
            e.printed,
            e.difference()
        );
    }
    let printed = eigenvalues(paper_a_plant()?.a()).map_err(PlantError::from)?;
    let jacobian = eigenvalues(from_static(&form.a).as_ref()).map_err(PlantError::from)?;
    println!("eigenvalues of the printed A_p: {printed:.4?}");
    println!("eigenvalues of the Jacobian:    {jacobian:.4?}");
    Ok(())
}
