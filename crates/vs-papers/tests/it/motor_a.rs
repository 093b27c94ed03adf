//! The analytic Jacobian of paper A's motor against central finite differences of its
//! nonlinear dynamics, at the reconstructed operating point and at seeded random states.

use nalgebra::{SMatrix, SVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vs_papers::paper_a::form::PaperAForm;
use vs_papers::paper_a::printed::{paper_a_motor, paper_a_reconstruction};
use vs_plant::block::ContinuousBlock;
use vs_plant::models::{DcMotor, MotorControl};

/// Central differences of `f` at (x, u): columns for the 4 states then the 3 inputs.
fn finite_difference(
    motor: &DcMotor,
    x: &SVector<f64, 4>,
    u: &SVector<f64, 3>,
) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 3>) {
    let mut ax = SMatrix::<f64, 4, 4>::zeros();
    let mut au = SMatrix::<f64, 4, 3>::zeros();
    for j in 0..4 {
        let h = 1e-6 * x[j].abs().max(1.0);
        let (mut xp, mut xm) = (*x, *x);
        xp[j] += h;
        xm[j] -= h;
        let col = (motor.derivative(0.0, &xp, u) - motor.derivative(0.0, &xm, u)) / (2.0 * h);
        ax.set_column(j, &col);
    }
    for j in 0..3 {
        let h = 1e-6 * u[j].abs().max(1.0);
        let (mut up, mut um) = (*u, *u);
        up[j] += h;
        um[j] -= h;
        let col = (motor.derivative(0.0, x, &up) - motor.derivative(0.0, x, &um)) / (2.0 * h);
        au.set_column(j, &col);
    }
    (ax, au)
}

/// The dynamics are at most bilinear, so central differences have no truncation error; what
/// remains is rounding, about ε·|f|/h. With |f| up to ~1e5 (the armature equation divided by
/// L_a = 0.009) and h ≥ 1e-6, that is ~2e-5 in absolute terms: 1e-4 per entry, against
/// entries of size up to 6.7e3.
const FD_TOLERANCE: f64 = 1e-4;

fn assert_jacobian_matches(motor: &DcMotor, x: &SVector<f64, 4>, u: &SVector<f64, 3>) {
    let jac = motor.jacobian(x);
    let (ax, au) = finite_difference(motor, x, u);
    let ex = (jac.state - ax).abs().max();
    let eu = (jac.input - au).abs().max();
    assert!(ex < FD_TOLERANCE, "state Jacobian off by {ex} at {x}");
    assert!(eu < FD_TOLERANCE, "input Jacobian off by {eu} at {x}");
}

#[test]
fn analytic_jacobian_matches_finite_differences_at_the_operating_point() {
    let r = paper_a_reconstruction().unwrap();
    let motor = DcMotor::new(r.params);
    let op = r.operating_point;
    assert_jacobian_matches(&motor, &op.state(), &op.inputs());
}

#[test]
fn analytic_jacobian_matches_finite_differences_at_random_states() {
    let motor = paper_a_motor().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0a11);
    for _ in 0..200 {
        let x = SVector::<f64, 4>::from_fn(|i, _| {
            let scale = [200.0, 200.0, 30.0, 5.0][i];
            rng.random_range(-scale..scale)
        });
        let u = SVector::<f64, 3>::from_fn(|i, _| {
            let scale = [250.0, 250.0, 10.0][i];
            rng.random_range(-scale..scale)
        });
        assert_jacobian_matches(&motor, &x, &u);
    }
}

#[test]
fn paper_a_form_embeds_the_jacobian_and_the_integral_state() {
    let r = paper_a_reconstruction().unwrap();
    let motor = DcMotor::new(r.params);
    let op = r.operating_point;
    let (ax, au) = finite_difference(&motor, &op.state(), &op.inputs());
    for (control, column) in [(MotorControl::Armature, 0), (MotorControl::Field, 1)] {
        let form = PaperAForm::of_motor(&motor, &op, control).unwrap();
        // Row 1 is d/dt ∫(Δω_ref − Δω) = −x2 + F.
        assert_eq!(
            form.a.row(0).clone_owned(),
            SMatrix::<f64, 1, 5>::new(0.0, -1.0, 0.0, 0.0, 0.0)
        );
        assert_eq!(form.a.column(0).clone_owned(), SVector::<f64, 5>::zeros());
        assert!((form.a.fixed_view::<4, 4>(1, 1) - ax).abs().max() < FD_TOLERANCE);
        assert_eq!(form.b[0], 0.0);
        assert!((form.b.fixed_rows::<4>(1) - au.column(column)).abs().max() < FD_TOLERANCE);
        assert!(
            (form.load_torque.fixed_rows::<4>(1) - au.column(2))
                .abs()
                .max()
                < FD_TOLERANCE
        );
    }
}
