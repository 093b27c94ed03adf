//! The linearised lateral dynamics of a Boeing 747 in cruise (Franklin, Powell &
//! Emami-Naeini, section 10.3), the plant of paper B's simulation (section VI): state
//! `x = [β, r, p, φ]` (sideslip, yaw rate, roll rate, bank angle; rad, rad/s), inputs rudder
//! δr and aileron δa, with an optional rudder servo `a/(s + a)`, a = 10 rad/s, in front of the
//! rudder as a fifth state.
//!
//! [`B747Lateral`] builds a validated [`StateSpace`] for a chosen input set and output
//! selection; [`b747_rudder_to_yaw_rate`] and friends give the common cases as fixed-size
//! [`LinearSystem`]s.

use vs_design::{Mat, StateSpace};

use crate::PlantError;
use crate::block::LinearSystem;
use crate::error::positive;

/// The state matrix A, state `[β, r, p, φ]`.
pub const B747_A: [[f64; 4]; 4] = [
    [-0.0558, -0.9968, 0.0802, 0.0415],
    [0.598, -0.115, -0.0318, 0.0],
    [-3.05, 0.388, -0.4650, 0.0],
    [0.0, 0.0805, 1.0, 0.0],
];

/// The input matrix B, columns rudder δr and aileron δa.
pub const B747_B: [[f64; 2]; 4] = [
    [0.00729, 0.0],
    [-0.475, 0.00775],
    [0.153, 0.143],
    [0.0, 0.0],
];

/// The pole a of the textbook's rudder servo `a/(s + a)` (rad/s).
pub const RUDDER_SERVO_POLE: f64 = 10.0;

/// One of the four aircraft states, as a measured output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LateralOutput {
    /// Sideslip angle β (rad), state 0.
    Sideslip,
    /// Yaw rate r (rad/s), state 1 (paper B's measured output).
    YawRate,
    /// Roll rate p (rad/s), state 2.
    RollRate,
    /// Bank angle φ (rad), state 3.
    BankAngle,
}

impl LateralOutput {
    /// The index of the state in `[β, r, p, φ]`.
    pub fn state_index(self) -> usize {
        match self {
            Self::Sideslip => 0,
            Self::YawRate => 1,
            Self::RollRate => 2,
            Self::BankAngle => 3,
        }
    }

    /// The output's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Sideslip => "sideslip",
            Self::YawRate => "yaw rate",
            Self::RollRate => "roll rate",
            Self::BankAngle => "bank angle",
        }
    }
}

/// Which outputs the model measures.
#[derive(Debug, Clone, PartialEq)]
pub enum OutputSelection {
    /// A list of aircraft states, in this order (each at most once).
    States(Vec<LateralOutput>),
    /// A user-given C (p×n, n = 4, or 5 with the rudder servo, whose state comes last); D = 0.
    Matrix(Mat<f64>),
}

/// Which control surfaces are inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum B747Inputs {
    /// Rudder and aileron, in that order.
    RudderAndAileron,
    /// Rudder only.
    Rudder,
    /// Aileron only.
    Aileron,
}

/// Builder of the 747 lateral model.
///
/// Defaults (documented, chosen to match paper B's SISO case): yaw-rate output, rudder and
/// aileron inputs, no rudder servo.
///
/// ```
/// use vs_plant::models::b747::{B747Inputs, B747Lateral, LateralOutput};
/// let sys = B747Lateral::new()
///     .inputs(B747Inputs::Rudder)
///     .outputs(&[LateralOutput::YawRate, LateralOutput::Sideslip])
///     .rudder_servo()
///     .build()?;
/// assert_eq!((sys.n_states(), sys.n_inputs(), sys.n_outputs()), (5, 1, 2));
/// # Ok::<(), vs_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct B747Lateral {
    outputs: OutputSelection,
    inputs: B747Inputs,
    rudder_servo_pole: Option<f64>,
}

impl Default for B747Lateral {
    fn default() -> Self {
        Self::new()
    }
}

impl B747Lateral {
    /// The defaults: yaw-rate output, both inputs, no servo.
    pub fn new() -> Self {
        Self {
            outputs: OutputSelection::States(vec![LateralOutput::YawRate]),
            inputs: B747Inputs::RudderAndAileron,
            rudder_servo_pole: None,
        }
    }

    /// Measures these aircraft states, in this order.
    pub fn outputs(mut self, outputs: &[LateralOutput]) -> Self {
        self.outputs = OutputSelection::States(outputs.to_vec());
        self
    }

    /// Measures `y = C x` with a user-given C (checked by [`B747Lateral::build`]).
    pub fn output_matrix(mut self, c: Mat<f64>) -> Self {
        self.outputs = OutputSelection::Matrix(c);
        self
    }

    /// Selects the inputs.
    pub fn inputs(mut self, inputs: B747Inputs) -> Self {
        self.inputs = inputs;
        self
    }

    /// Adds the textbook's rudder servo `10/(s + 10)` as a fifth state δr (the rudder input
    /// becomes the servo command).
    pub fn rudder_servo(self) -> Self {
        self.rudder_servo_with_pole(RUDDER_SERVO_POLE)
    }

    /// Adds a rudder servo `a/(s + a)` with the given pole a (> 0, checked by
    /// [`B747Lateral::build`]).
    pub fn rudder_servo_with_pole(mut self, pole: f64) -> Self {
        self.rudder_servo_pole = Some(pole);
        self
    }

    /// Builds the model.
    ///
    /// # Errors
    /// - [`PlantError::InvalidParameter`] naming `rudder_servo_pole` if it is not finite and
    ///   > 0;
    /// - [`PlantError::InconsistentOptions`] for a rudder servo without rudder input;
    /// - [`PlantError::EmptyOutputSelection`] for no outputs (an empty list, or a C without
    ///   rows);
    /// - [`PlantError::RepeatedOutput`] when a state is listed twice;
    /// - [`PlantError::Design`] for a user C with the wrong number of columns or a
    ///   non-finite entry.
    pub fn build(&self) -> Result<StateSpace, PlantError> {
        let pole = match self.rudder_servo_pole {
            Some(a) => Some(positive("rudder_servo_pole", a)?),
            None => None,
        };
        if pole.is_some() && self.inputs == B747Inputs::Aileron {
            return Err(PlantError::InconsistentOptions {
                reason: "a rudder servo needs the rudder among the inputs",
            });
        }
        let n = if pole.is_some() { 5 } else { 4 };
        let mut a = Mat::<f64>::zeros(n, n);
        let mut b_full = Mat::<f64>::zeros(n, 2);
        for (i, (a_row, &[rudder, aileron])) in B747_A.iter().zip(&B747_B).enumerate() {
            for (j, &entry) in a_row.iter().enumerate() {
                a[(i, j)] = entry;
            }
            b_full[(i, 1)] = aileron;
            // The rudder drives the servo state when there is one, the airframe otherwise.
            match pole {
                Some(_) => a[(i, 4)] = rudder,
                None => b_full[(i, 0)] = rudder,
            }
        }
        if let Some(p) = pole {
            a[(4, 4)] = -p;
            b_full[(4, 0)] = p;
        }
        let b = match self.inputs {
            B747Inputs::RudderAndAileron => b_full,
            B747Inputs::Rudder => b_full.as_ref().subcols(0, 1).to_owned(),
            B747Inputs::Aileron => b_full.as_ref().subcols(1, 1).to_owned(),
        };
        let c = match &self.outputs {
            OutputSelection::States(list) => selection_matrix(list, n)?,
            OutputSelection::Matrix(c) => {
                if c.nrows() == 0 {
                    return Err(PlantError::EmptyOutputSelection);
                }
                c.clone()
            }
        };
        Ok(StateSpace::strictly_proper(a, b, c)?)
    }
}

/// Rows of the identity picking the listed states, rejecting empty or repeated lists.
fn selection_matrix(list: &[LateralOutput], n_states: usize) -> Result<Mat<f64>, PlantError> {
    if list.is_empty() {
        return Err(PlantError::EmptyOutputSelection);
    }
    for (second, out) in list.iter().enumerate() {
        if let Some(first) = list.iter().take(second).position(|o| o == out) {
            return Err(PlantError::RepeatedOutput {
                output: out.name(),
                first,
                second,
            });
        }
    }
    let mut c = Mat::zeros(list.len(), n_states);
    for (i, out) in list.iter().enumerate() {
        c[(i, out.state_index())] = 1.0;
    }
    Ok(c)
}

/// Rudder to yaw rate, four states (paper B's SISO plant without servo).
///
/// # Errors
/// None in practice; the signature carries the validation of [`B747Lateral::build`].
pub fn b747_rudder_to_yaw_rate() -> Result<LinearSystem<4, 1, 1>, PlantError> {
    let sys = B747Lateral::new().inputs(B747Inputs::Rudder).build()?;
    LinearSystem::from_state_space(&sys)
}

/// Rudder command to yaw rate through the servo `10/(s + 10)`, five states.
///
/// # Errors
/// As [`b747_rudder_to_yaw_rate`].
pub fn b747_rudder_to_yaw_rate_with_servo() -> Result<LinearSystem<5, 1, 1>, PlantError> {
    let sys = B747Lateral::new()
        .inputs(B747Inputs::Rudder)
        .rudder_servo()
        .build()?;
    LinearSystem::from_state_space(&sys)
}

/// Both inputs, full-state output, four states.
///
/// # Errors
/// As [`b747_rudder_to_yaw_rate`].
pub fn b747_lateral_full_state() -> Result<LinearSystem<4, 2, 4>, PlantError> {
    let sys = B747Lateral::new()
        .outputs(&[
            LateralOutput::Sideslip,
            LateralOutput::YawRate,
            LateralOutput::RollRate,
            LateralOutput::BankAngle,
        ])
        .build()?;
    LinearSystem::from_state_space(&sys)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::block::LinearBlock;

    #[test]
    fn builds_the_printed_matrices() {
        let sys = b747_lateral_full_state().unwrap();
        for (i, (a_row, b_row)) in B747_A.iter().zip(&B747_B).enumerate() {
            for (j, &a_ij) in a_row.iter().enumerate() {
                assert_eq!(sys.a()[(i, j)], a_ij);
                assert_eq!(sys.c()[(i, j)], if i == j { 1.0 } else { 0.0 });
            }
            assert_eq!(sys.b()[(i, 0)], b_row[0]);
            assert_eq!(sys.b()[(i, 1)], b_row[1]);
        }
        let siso = b747_rudder_to_yaw_rate().unwrap();
        assert_eq!(siso.c()[(0, 1)], 1.0);
        assert_eq!(siso.b()[(1, 0)], -0.475);
        let servo = b747_rudder_to_yaw_rate_with_servo().unwrap();
        assert_eq!(servo.a()[(4, 4)], -10.0);
        assert_eq!(servo.a()[(1, 4)], -0.475);
        assert_eq!(servo.b()[(4, 0)], 10.0);
        assert_eq!(servo.b()[(1, 0)], 0.0);
        let aileron = B747Lateral::new()
            .inputs(B747Inputs::Aileron)
            .build()
            .unwrap();
        assert_eq!(aileron.b()[(2, 0)], 0.143);
    }

    #[test]
    fn output_selection_errors() {
        use LateralOutput::*;
        assert!(matches!(
            B747Lateral::new().outputs(&[]).build(),
            Err(PlantError::EmptyOutputSelection)
        ));
        assert!(matches!(
            B747Lateral::new().output_matrix(Mat::zeros(0, 4)).build(),
            Err(PlantError::EmptyOutputSelection)
        ));
        assert_eq!(
            B747Lateral::new()
                .outputs(&[YawRate, RollRate, YawRate])
                .build(),
            Err(PlantError::RepeatedOutput {
                output: "yaw rate",
                first: 0,
                second: 2
            })
        );
        assert!(matches!(
            B747Lateral::new().output_matrix(Mat::zeros(1, 5)).build(),
            Err(PlantError::Design(
                vs_design::DesignError::DimensionMismatch { what: "C", .. }
            ))
        ));
        let mut c = Mat::<f64>::zeros(1, 4);
        c[(0, 2)] = f64::NAN;
        assert!(matches!(
            B747Lateral::new().output_matrix(c).build(),
            Err(PlantError::Design(vs_design::DesignError::NonFinite {
                what: "C",
                ..
            }))
        ));
        // With the servo, C has five columns.
        let sys = B747Lateral::new()
            .rudder_servo()
            .output_matrix(Mat::from_fn(1, 5, |_, j| if j == 4 { 1.0 } else { 0.0 }))
            .build()
            .unwrap();
        assert_eq!(sys.n_states(), 5);
        for bad in [0.0, -10.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                B747Lateral::new().rudder_servo_with_pole(bad).build(),
                Err(PlantError::InvalidParameter {
                    name: "rudder_servo_pole",
                    ..
                })
            ));
        }
        assert!(matches!(
            B747Lateral::new()
                .inputs(B747Inputs::Aileron)
                .rudder_servo()
                .build(),
            Err(PlantError::InconsistentOptions { .. })
        ));
    }
}
