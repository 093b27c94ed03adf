//! The reference plants of the project, in one place for tests, benches and the
//! reproduction:
//!
//! - [`dc_motor`]: paper A's separately excited DC motor with the first-order backlash
//!   approximation (eqs 1–4), nonlinear, with its operating points;
//! - [`linearisation`]: its analytic Jacobian, paper A's five-state linearised form, and the
//!   comparison with the printed A_p;
//! - [`paper_a`]: the matrices printed in paper A's example (section 5), the reduced
//!   reference model, and the reconstruction of physical parameters from the print;
//! - [`gear`]: a truth model of the motor and a two-inertia gear with a real backlash gap;
//! - [`b747`]: the Boeing 747 lateral dynamics of paper B's simulation.
//!
//! ```
//! use vs_plant::models::{DcMotor, MotorControl};
//! use vs_plant::models::linearisation::compare_with_printed_ap;
//! use vs_plant::models::paper_a::paper_a_reconstruction;
//!
//! // Paper A's motor, reconstructed from the printed matrices, linearised at its loaded
//! // operating point: the Jacobian differs from the printed A_p in four entries only.
//! let r = paper_a_reconstruction();
//! let form = DcMotor::new(r.params).linearise(&r.operating_point, MotorControl::Armature);
//! let differing = compare_with_printed_ap(&form.a, 1e-12)?;
//! assert_eq!(differing.len(), 4);
//! # Ok::<(), vs_plant::PlantError>(())
//! ```

pub mod b747;
pub mod dc_motor;
pub mod gear;
pub mod linearisation;
pub mod paper_a;

pub use b747::{B747Inputs, B747Lateral, LateralOutput, OutputSelection};
pub use dc_motor::{DcMotor, DcMotorParams, DcMotorValues, OperatingPoint};
pub use gear::{GearEquilibrium, GearParams, GearTruthModel, GearValues};
pub use linearisation::{EntryComparison, MotorControl, MotorJacobian, PaperAForm};
