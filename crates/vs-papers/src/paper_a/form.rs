//! Paper A's five-state linearised form `ẋ = A x + b u + D F` of section 2, built from the
//! motor's own linear model ([`vs_plant::models::linearisation`], state `[ω, ω', i_a, i_f]`)
//! by the general integral augmentation ([`vs_design::augmentation`]) with the load speed ω
//! tracked, and the entry-wise comparison of that A with the printed A_p of section 5.
//!
//! The paper's state `x = [∫(Δω_ref − Δω) dt, Δω, Δω', Δi_a, Δi_f]` puts the integral first,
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
use vs_design::augmentation::integral_augmentation;
use vs_design::dense::{from_static, to_static};
use vs_plant::PlantError;
use vs_plant::block::LinearSystem;
use vs_plant::models::dc_motor::{DcMotor, OperatingPoint};
use vs_plant::models::linearisation::MotorControl;

use super::printed::PAPER_A_AP;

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
    /// The form of `motor` at `op`: its linear model augmented with the integral of the
    /// load-speed error, `ẋ1 = F − Δω`.
    ///
    /// # Errors
    /// [`PlantError::Design`] if an entry is non-finite (only for an operating point with
    /// overflowing values).
    pub fn of_motor(
        motor: &DcMotor,
        op: &OperatingPoint,
        control: MotorControl,
    ) -> Result<Self, PlantError> {
        let lin = motor.linearise(op, control);
        let sys = lin.to_state_space()?;
        // The tracked output is the load speed ω, the first physical state.
        let tracked = from_static(&SMatrix::<f64, 1, 4>::new(1.0, 0.0, 0.0, 0.0));
        let aug = integral_augmentation(&sys, tracked.as_ref())?;
        let mut load_torque = SVector::<f64, 5>::zeros();
        load_torque
            .fixed_rows_mut::<4>(1)
            .copy_from(&lin.load_torque);
        Ok(Self {
            a: to_static("A", aug.system().a())?,
            b: to_static("b", aug.system().b())?,
            d: to_static("D", aug.reference_input())?,
            load_torque,
        })
    }

    /// The pair (A, b) as a validated model with full-state output.
    ///
    /// # Errors
    /// [`PlantError::Design`] if an entry is non-finite.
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
/// Applied to the form of the reconstructed motor ([`super::printed::paper_a_reconstruction`]
/// at its operating point) with a tolerance of a few 1e-12 it returns exactly the entries (3,2), (3,3), (4,2)
/// and (4,3) in the paper's numbering; the module doc explains why.
///
/// # Errors
/// [`PlantError::InvalidParameter`] naming `relative_tolerance` if it is negative or
/// non-finite.
pub fn compare_with_printed_ap(
    a: &SMatrix<f64, 5, 5>,
    relative_tolerance: f64,
) -> Result<Vec<EntryComparison>, PlantError> {
    if !(relative_tolerance.is_finite() && relative_tolerance >= 0.0) {
        return Err(PlantError::InvalidParameter {
            name: "relative_tolerance",
            value: relative_tolerance,
            requirement: "finite and non-negative",
        });
    }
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
    use crate::paper_a::printed::paper_a_reconstruction;

    #[test]
    fn jacobian_differs_from_the_print_exactly_where_the_symbolic_a_misplaces_terms() {
        let r = paper_a_reconstruction().unwrap();
        let motor = DcMotor::new(r.params);
        let form =
            PaperAForm::of_motor(&motor, &r.operating_point, MotorControl::Armature).unwrap();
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
        let r = paper_a_reconstruction().unwrap();
        let motor = DcMotor::new(r.params);
        let form = PaperAForm::of_motor(&motor, &r.operating_point, MotorControl::Field).unwrap();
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
