//! Reference plants with known answers, in one place for tests, benches and examples:
//!
//! - [`dc_motor`]: a separately excited DC motor with a first-order backlash approximation,
//!   nonlinear, with its operating points;
//! - [`linearisation`]: its analytic Jacobian and linear model at an operating point;
//! - [`gear`]: a truth model of the motor and a two-inertia gear with a real backlash gap;
//! - [`b747`]: the Boeing 747 lateral dynamics (Franklin, Powell and Emami-Naeini).
//!
//! ```
//! use vs_plant::models::{DcMotor, DcMotorParams, DcMotorValues, MotorControl};
//!
//! let motor = DcMotor::new(DcMotorParams::new(DcMotorValues {
//!     armature_resistance: 0.8,
//!     armature_inductance: 0.004,
//!     field_resistance: 40.0,
//!     field_inductance: 20.0,
//!     motor_constant: 0.5,
//!     inertia: 0.05,
//!     viscous_friction: 0.01,
//!     backlash_gain: 0.95,
//!     backlash_time_constant: 0.05,
//! })?);
//! // Linearised at 100 rad/s with 120 V on the field and 1 N·m of load: the armature
//! // voltage drives the armature current at 1/L_a.
//! let op = motor.at_motor_speed(100.0, 120.0, 1.0)?;
//! let lin = motor.linearise(&op, MotorControl::Armature);
//! assert!((lin.b[2] - 250.0).abs() < 1e-12);
//! # Ok::<(), vs_plant::PlantError>(())
//! ```

pub mod b747;
pub mod dc_motor;
pub mod gear;
pub mod linearisation;

pub use b747::{B747Inputs, B747Lateral, LateralOutput, OutputSelection};
pub use dc_motor::{DcMotor, DcMotorParams, DcMotorValues, OperatingPoint};
pub use gear::{GearEquilibrium, GearParams, GearTruthModel, GearValues};
pub use linearisation::{LinearisedMotor, MotorControl, MotorJacobian};
