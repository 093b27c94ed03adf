//! The analytic Jacobian of paper A's motor (eqs 1–4, with the corrected back-EMF), its
//! five-state linearised form `ẋ = A x + b u + D F` of section 2, and the entry-wise
//! comparison of that A with the printed A_p of section 5.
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
//! Paper A's state `x = [∫(Δω_ref − Δω) dt, Δω, Δω', Δi_a, Δi_f]` puts the integral first,
//! whose row is `[0, −1, 0, 0, 0]` and whose disturbance input is `D = e1` (F = Δω_ref).
//!
//! # Why the result differs from the printed A_p
//!
//! The paper's symbolic A places `−f/J` (row 3) and `−K_e i_f/L_a` (row 4) in column 2, under
//! the load speed ω. Eq (3) has friction on the motor shaft, `−(f/J) ω'`, and the back-EMF of
//! eq (1) is `K_e i_f ω'`: both belong to column 3 (ω'). The two coincide only for a rigid
//! gear without backlash (ω = ω', i.e. K = 1 and T → 0). The printed numbers follow the
//! symbolic form, so the reconstructed motor's Jacobian reproduces every printed entry except
//! those four: `(3,2)` and `(4,2)` are zero in the Jacobian, `(3,3)` and `(4,3)` carry their
//! values. [`compare_with_printed_ap`] lists this.

use nalgebra::{SMatrix, SVector};
use vs_design::StateSpace;
use vs_design::dense::from_static;

use super::dc_motor::{DcMotor, OperatingPoint};
use super::paper_a::PAPER_A_AP;
use crate::PlantError;
use crate::block::LinearSystem;

/// Which voltage is the control input of paper A's linearised form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotorControl {
    /// `u = Δv_a`, `v_f` constant: `b = e4/L_a`.
    Armature,
    /// `u = Δv_f`, `v_a` constant: `b = e5/L_f`.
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

/// Paper A's five-state linearised form `ẋ = A x + b u + D F` (plus the load-torque column).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperAForm {
    /// A (5×5), state `[x1 … x5] = [∫(Δω_ref − Δω) dt, Δω, Δω', Δi_a, Δi_f]`.
    pub a: SMatrix<f64, 5, 5>,
    /// b: `e4/L_a` (armature control) or `e5/L_f` (field control).
    pub b: SVector<f64, 5>,
    /// D = e1, the input of the speed-reference change F = Δω_ref.
    pub d: SVector<f64, 5>,
    /// The column of a load-torque change Δτ_L, `−e3/J` (not in the paper).
    pub load_torque: SVector<f64, 5>,
}

impl PaperAForm {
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
    /// As [`PaperAForm::to_state_space`].
    pub fn to_linear_system(&self) -> Result<LinearSystem<5, 1, 5>, PlantError> {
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

    /// Paper A's five-state form at an operating point, for armature or field control.
    pub fn linearise(&self, op: &OperatingPoint, control: MotorControl) -> PaperAForm {
        let jac = self.jacobian(&op.state());
        let mut a = SMatrix::<f64, 5, 5>::zeros();
        // ẋ1 = −x2.
        a.m12 = -1.0;
        a.fixed_view_mut::<4, 4>(1, 1).copy_from(&jac.state);
        let column = match control {
            MotorControl::Armature => 0,
            MotorControl::Field => 1,
        };
        let mut b = SVector::<f64, 5>::zeros();
        b.fixed_rows_mut::<4>(1)
            .copy_from(&jac.input.column(column));
        let mut load_torque = SVector::<f64, 5>::zeros();
        load_torque
            .fixed_rows_mut::<4>(1)
            .copy_from(&jac.input.column(2));
        PaperAForm {
            a,
            b,
            d: SVector::<f64, 5>::new(1.0, 0.0, 0.0, 0.0, 0.0),
            load_torque,
        }
    }
}

/// One entry of A compared with the printed A_p (0-based indices).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EntryComparison {
    /// Row (0-based; the paper's row is `row + 1`).
    pub row: usize,
    /// Column (0-based; the paper's column is `col + 1`).
    pub col: usize,
    /// The entry of the given A.
    pub computed: f64,
    /// The printed entry.
    pub printed: f64,
}

impl EntryComparison {
    /// `computed − printed`.
    pub fn difference(&self) -> f64 {
        self.computed - self.printed
    }

    /// `|computed − printed| / max(|printed|, |computed|)`, zero when both vanish, NaN when
    /// the computed entry is NaN.
    pub fn relative_difference(&self) -> f64 {
        let diff = self.difference();
        let scale = self.printed.abs().max(self.computed.abs());
        if diff.is_nan() {
            f64::NAN
        } else if scale == 0.0 {
            0.0
        } else {
            self.difference().abs() / scale
        }
    }
}

/// Compares every entry of `a` with [`PAPER_A_AP`] and returns those whose
/// [`EntryComparison::relative_difference`] exceeds `relative_tolerance`, in row-major order.
///
/// Applied to the Jacobian of the reconstructed motor ([`DcMotor::paper_a`] at its operating
/// point) with a tolerance of a few 1e-12 it returns exactly the entries (3,2), (3,3), (4,2)
/// and (4,3) in the paper's numbering; the module doc explains why.
///
/// # Errors
/// [`PlantError::InvalidParameter`] naming `relative_tolerance` if it is negative or
/// non-finite.
pub fn compare_with_printed_ap(
    a: &SMatrix<f64, 5, 5>,
    relative_tolerance: f64,
) -> Result<Vec<EntryComparison>, PlantError> {
    crate::error::non_negative("relative_tolerance", relative_tolerance)?;
    let mut out = Vec::new();
    for (row, printed_row) in PAPER_A_AP.iter().enumerate() {
        for (col, &printed) in printed_row.iter().enumerate() {
            let entry = EntryComparison {
                row,
                col,
                computed: a[(row, col)],
                printed,
            };
            let rel = entry.relative_difference();
            // A NaN difference counts as differing.
            if rel.is_nan() || rel > relative_tolerance {
                out.push(entry);
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_differs_from_the_print_exactly_where_the_symbolic_a_misplaces_terms() {
        let motor = DcMotor::paper_a();
        let op = super::super::paper_a::paper_a_reconstruction().operating_point;
        let form = motor.linearise(&op, MotorControl::Armature);
        // 1e-12: the parameters are quotients of the printed entries, so a matching entry
        // differs by rounding only.
        let diff = compare_with_printed_ap(&form.a, 1e-12).unwrap();
        let places: Vec<(usize, usize)> = diff.iter().map(|e| (e.row, e.col)).collect();
        assert_eq!(places, vec![(2, 1), (2, 2), (3, 1), (3, 2)]);
        // The misplaced values move from column 2 to column 3.
        assert_eq!(diff[0].computed, 0.0);
        assert!((diff[1].computed - -0.355).abs() < 1e-12);
        assert_eq!(diff[2].computed, 0.0);
        assert!((diff[3].computed - -120.0).abs() < 1e-10);
        assert!(diff.iter().all(|e| e.relative_difference() == 1.0));
        // b = e4/L_a reproduces B_p.
        assert!((form.b[3] - 111.11).abs() < 1e-10);
        assert_eq!(form.d, SVector::<f64, 5>::new(1.0, 0.0, 0.0, 0.0, 0.0));
        assert!(matches!(
            compare_with_printed_ap(&form.a, -1.0),
            Err(PlantError::InvalidParameter {
                name: "relative_tolerance",
                ..
            })
        ));
        let mut nan = form.a;
        nan[(0, 0)] = f64::NAN;
        assert_eq!(compare_with_printed_ap(&nan, 1e-12).unwrap().len(), 5);
    }

    #[test]
    fn field_control_drives_the_field_current() {
        let motor = DcMotor::paper_a();
        let op = super::super::paper_a::paper_a_reconstruction().operating_point;
        let form = motor.linearise(&op, MotorControl::Field);
        let l_f = motor.params().field_inductance();
        assert_eq!(
            form.b,
            SVector::<f64, 5>::new(0.0, 0.0, 0.0, 0.0, 1.0 / l_f)
        );
        assert!((form.load_torque[2] + 1.0 / motor.params().inertia()).abs() < 1e-15);
        let sys = form.to_linear_system().unwrap();
        assert_eq!(
            sys.to_state_space().unwrap(),
            form.to_state_space().unwrap()
        );
    }
}
