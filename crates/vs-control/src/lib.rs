//! Sliding-mode controllers for any linear plant, and the two published laws the project
//! reproduces.
//!
//! A sliding-mode regulator for a mass-spring-damper `m ẍ + c ẋ + k x = u` (m = 1 kg,
//! c = 0.4 N s/m, k = 4 N/m), sliding pole −3, constant-rate reaching η = 2, from x = 1 m:
//!
//! ```
//! use nalgebra::{SVector, Vector2};
//! use vs_control::sliding_mode::{ReachingLaw, SlidingModeOptions, SlidingModeRegulator, SwitchingMatrix};
//! use vs_design::{StateSpace, dense::from_rows};
//! use vs_sim::closed_loop::{ClosedLoop, RunConfig};
//! use vs_sim::elements::Passthrough;
//! use vs_sim::propagator::{ExactZoh, NoBlock};
//!
//! let plant = StateSpace::from_pair(
//!     from_rows("A", &[&[0.0, 1.0], &[-4.0, -0.4]])?,
//!     from_rows("B", &[&[0.0], &[1.0]])?,
//! )?;
//! let surface = SwitchingMatrix::from_real_poles(&plant, &[-3.0])?;
//! let options = SlidingModeOptions::new(1e-3, ReachingLaw::constant_rate(2.0)?);
//! let h = 1e-3;
//! let mut sim = ClosedLoop {
//!     plant: ExactZoh::<2, 1, 2>::from_state_space("mass-spring-damper", &plant.with_output(
//!         faer::Mat::identity(2, 2), faer::Mat::zeros(2, 1))?, h)?,
//!     plant_initial: Vector2::new(1.0, 0.0),
//!     model: NoBlock::new(h)?,
//!     model_initial: SVector::zeros(),
//!     reference: [],
//!     disturbances: Vec::new(),
//!     actuator: Passthrough,
//!     sensor: Passthrough,
//!     controller: SlidingModeRegulator::new(&plant, &surface, &options)?,
//! };
//! let trace = sim.run(&RunConfig { horizon: 4.0, decimation: 1 })?;
//! // |S(0)| / η bounds the reaching time; then x decays as e^{−3 t}.
//! let s = trace.column("S1")?;
//! let s0 = s[0].abs();
//! let reached = s.iter().position(|v| v.abs() <= 3.0 * 2.0 * 1e-3).unwrap() as f64 * h;
//! assert!(reached <= s0 / 2.0 + h);
//! assert!(trace.column("xp1")?.last().unwrap().abs() < 1e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! - [`sliding_mode`]: the composable parts (surfaces, the integral surface, switching
//!   functions, reaching laws, equivalent control, the gain from stated bounds) and the
//!   regulator and tracker built from them, for any (A, B) with m ≥ 1 inputs.
//! - [`controller`]: the [`Controller`] trait that the simulator's sampled loop calls, and the
//!   [`LoopMeasurement`] it hands over.
//! - [`model_following`]: paper A's VSMFC (design and run-time law).
//! - [`output_zeroing`]: paper B's reduced-order observer and the laws of Theorems 4.1, 5.1
//!   and 5.2.

pub mod controller;
mod error;
pub mod higher_order;
pub mod model_following;
pub mod output_zeroing;
pub mod sliding_mode;

pub use controller::{Controller, LoopMeasurement};
pub use error::ControlError;
