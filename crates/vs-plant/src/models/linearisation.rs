//! The analytic Jacobian of the separately excited DC motor of [`super::dc_motor`] (eqs 1–4
//! of its module doc, with the back-EMF `K_e i_f ω'`), and its linear model at an operating
//! point in the motor's own physical state order.
//!
//! With the physical state `[ω, ω', i_a, i_f]` and inputs `[v_a, v_f, τ_L]` of
//! [`super::dc_motor::DcMotor`], the Jacobian at `(ω_0, ω'_0, i_a0, i_f0)` is
//!
//! ```text
//!        ω       ω'            i_a        i_f                 v_a    v_f    τ_L
//! ω   [ −1/T     K/T           0          0           ]    [  0      0      0    ]
//! ω'  [  0      −f/J           K_e i_f0/J K_e i_a0/J  ]    [  0      0     −1/J  ]
//! i_a [  0      −K_e i_f0/L_a −R_a/L_a   −K_e ω'_0/L_a]    [  1/L_a  0      0    ]
//! i_f [  0       0             0         −R_f/L_f     ]    [  0      1/L_f  0    ]
//! ```
//!
//! A speed loop that must hold the speed without steady-state error augments this model
//! with the integral of the speed error ([`vs_design::augmentation`]).

use nalgebra::{SMatrix, SVector};
use vs_design::StateSpace;
use vs_design::dense::from_static;

use super::dc_motor::{DcMotor, OperatingPoint};
use crate::PlantError;
use crate::block::LinearSystem;

/// Which voltage is the control input of the linear model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotorControl {
    /// `u = Δv_a`, `v_f` constant: `b = e3/L_a`.
    Armature,
    /// `u = Δv_f`, `v_a` constant: `b = e4/L_f`.
    Field,
}

/// The Jacobian `(∂f/∂x, ∂f/∂u)` of the physical four-state motor at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorJacobian {
    /// `∂f/∂x`, 4×4, state order `[ω, ω', i_a, i_f]`.
    pub state: SMatrix<f64, 4, 4>,
    /// `∂f/∂u`, 4×3, input order `[v_a, v_f, τ_L]`.
    pub input: SMatrix<f64, 4, 3>,
}

/// The motor's linear model at an operating point, `Δẋ = A Δx + b Δu + l Δτ_L`, in the
/// physical state order `[ω, ω', i_a, i_f]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearisedMotor {
    /// A (4×4), the Jacobian `∂f/∂x`.
    pub a: SMatrix<f64, 4, 4>,
    /// b: the column of the chosen control voltage, `e3/L_a` (armature) or `e4/L_f` (field).
    pub b: SVector<f64, 4>,
    /// l: the column of a load-torque change Δτ_L, `−e2/J`.
    pub load_torque: SVector<f64, 4>,
}

impl LinearisedMotor {
    /// The pair (A, b) as a validated model with full-state output.
    ///
    /// # Errors
    /// [`PlantError::Design`] if an entry is non-finite (only for an operating point with
    /// overflowing values).
    pub fn to_state_space(&self) -> Result<StateSpace, PlantError> {
        Ok(StateSpace::from_pair(
            from_static(&self.a),
            from_static(&self.b),
        )?)
    }

    /// The pair (A, b) as a fixed-size run-time system with full-state output.
    ///
    /// # Errors
    /// As [`LinearisedMotor::to_state_space`].
    pub fn to_linear_system(&self) -> Result<LinearSystem<4, 1, 4>, PlantError> {
        LinearSystem::from_state_space(&self.to_state_space()?)
    }
}

impl DcMotor {
    /// The analytic Jacobian of [`DcMotor`]'s dynamics at state `x = [ω, ω', i_a, i_f]` (it
    /// does not depend on the inputs: they enter linearly).
    pub fn jacobian(&self, x: &SVector<f64, 4>) -> MotorJacobian {
        let p = self.params().values();
        let (w_m, i_a, i_f) = (x[1], x[2], x[3]);
        let (l_a, j, t) = (p.armature_inductance, p.inertia, p.backlash_time_constant);
        let k_e = p.motor_constant;
        #[rustfmt::skip]
        let state = SMatrix::<f64, 4, 4>::new(
            -1.0 / t, p.backlash_gain / t,        0.0,                          0.0,
            0.0,      -p.viscous_friction / j,    k_e * i_f / j,                k_e * i_a / j,
            0.0,      -k_e * i_f / l_a,           -p.armature_resistance / l_a, -k_e * w_m / l_a,
            0.0,      0.0,                        0.0,                          -p.field_resistance / p.field_inductance,
        );
        #[rustfmt::skip]
        let input = SMatrix::<f64, 4, 3>::new(
            0.0,       0.0,                       0.0,
            0.0,       0.0,                       -1.0 / j,
            1.0 / l_a, 0.0,                       0.0,
            0.0,       1.0 / p.field_inductance,  0.0,
        );
        MotorJacobian { state, input }
    }

    /// The linear model at an operating point, for armature or field control.
    pub fn linearise(&self, op: &OperatingPoint, control: MotorControl) -> LinearisedMotor {
        let jac = self.jacobian(&op.state());
        let column = match control {
            MotorControl::Armature => 0,
            MotorControl::Field => 1,
        };
        LinearisedMotor {
            a: jac.state,
            b: jac.input.column(column).into_owned(),
            load_torque: jac.input.column(2).into_owned(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::block::ContinuousBlock;
    use crate::models::dc_motor::{DcMotorParams, DcMotorValues};

    /// A small motor of plausible size (not any paper's).
    fn motor() -> DcMotor {
        DcMotor::new(
            DcMotorParams::new(DcMotorValues {
                armature_resistance: 0.8,
                armature_inductance: 0.004,
                field_resistance: 40.0,
                field_inductance: 20.0,
                motor_constant: 0.5,
                inertia: 0.05,
                viscous_friction: 0.01,
                backlash_gain: 0.95,
                backlash_time_constant: 0.05,
            })
            .unwrap(),
        )
    }

    /// The analytic A and b against central finite differences of the nonlinear derivative.
    #[test]
    fn linear_model_matches_finite_differences_of_the_motor() {
        let m = motor();
        let op = m.at_motor_speed(100.0, 120.0, 1.0).unwrap();
        for control in [MotorControl::Armature, MotorControl::Field] {
            let lin = m.linearise(&op, control);
            let (x0, u0) = (op.state(), op.inputs());
            for j in 0..4 {
                let h = 1e-6 * x0[j].abs().max(1.0);
                let mut xp = x0;
                let mut xm = x0;
                xp[j] += h;
                xm[j] -= h;
                let col = (m.derivative(0.0, &xp, &u0) - m.derivative(0.0, &xm, &u0)) / (2.0 * h);
                for i in 0..4 {
                    let scale = lin.a[(i, j)].abs().max(1.0);
                    assert!((col[i] - lin.a[(i, j)]).abs() < 1e-6 * scale, "A[{i},{j}]");
                }
            }
            let k = match control {
                MotorControl::Armature => 0,
                MotorControl::Field => 1,
            };
            for (column, k) in [(lin.b, k), (lin.load_torque, 2)] {
                let mut up = u0;
                let mut um = u0;
                up[k] += 1e-3;
                um[k] -= 1e-3;
                let d = (m.derivative(0.0, &x0, &up) - m.derivative(0.0, &x0, &um)) / 2e-3;
                assert!((d - column).norm() < 1e-9 * column.norm().max(1.0));
            }
            let sys = lin.to_linear_system().unwrap();
            assert_eq!(sys.to_state_space().unwrap(), lin.to_state_space().unwrap());
        }
    }
}
