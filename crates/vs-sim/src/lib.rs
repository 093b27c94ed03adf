//! Fixed-step closed-loop simulator for sampled sliding-mode control, with exact ZOH
//! discretisation of LTI blocks.
//!
//! - [`integrator`]: explicit Euler, Heun and RK4 with the input held over a step, and the
//!   check of a step against each method's stability region.
//! - [`propagator`]: per-block stepping, explicit ([`propagator::ExplicitBlock`]) or exact
//!   ([`propagator::ExactZoh`], with parameter changes discretised at build time).
//! - [`signals`]: steps, step sequences, ramps, sines, pulse trains and load disturbances.
//! - [`elements`]: actuator and sensor banks of scalar nonlinear elements.
//! - [`closed_loop`]: the sampled loop of both papers (reference model, controller at its own
//!   period with held output, actuator, plant, sensor).
//! - [`trace`]: decimated columnar traces and their CSV form.
//! - [`metrics`]: reaching time, sliding band, switching frequency, chattering, tracking
//!   error integrals, settling time.
//! - [`monte_carlo`]: reproducible parallel campaigns over sampled parameters, and the
//!   summary statistics and histograms of their metrics.
//!
//! Every fallible function returns [`SimError`].
//!
//! A sampled relay `u = −sign(x1 + x2)` on the double integrator, control every 10 steps:
//!
//! ```
//! use nalgebra::SVector;
//! use vs_control::{Controller, LoopMeasurement};
//! use vs_design::{StateSpace, dense::from_rows};
//! use vs_sim::closed_loop::{ClosedLoop, RunConfig};
//! use vs_sim::elements::Passthrough;
//! use vs_sim::metrics::{SlidingMetricsConfig, sliding_metrics};
//! use vs_sim::propagator::{ExactZoh, NoBlock};
//!
//! struct Relay;
//! impl Controller for Relay {
//!     type Measurement = LoopMeasurement<0, 2, 0>;
//!     type Output = SVector<f64, 1>;
//!     fn sample_period(&self) -> f64 { 0.01 }
//!     fn update(&mut self, m: &Self::Measurement) -> Self::Output {
//!         let y = m.measured_output;
//!         SVector::<f64, 1>::new(-(y[0] + y[1]).signum())
//!     }
//!     fn reset(&mut self) {}
//! }
//!
//! let sys = StateSpace::from_pair(
//!     from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]])?,
//!     from_rows("B", &[&[0.0], &[1.0]])?,
//! )?;
//! let h = 0.001;
//! let mut sim = ClosedLoop {
//!     plant: ExactZoh::<2, 1, 2>::from_state_space("plant", &sys, h)?,
//!     plant_initial: SVector::<f64, 2>::new(1.0, 0.0),
//!     model: NoBlock::new(h)?,
//!     model_initial: SVector::zeros(),
//!     reference: [],
//!     disturbances: Vec::new(),
//!     actuator: Passthrough,
//!     sensor: Passthrough,
//!     controller: Relay,
//! };
//! let trace = sim.run(&RunConfig { horizon: 3.0, decimation: 1 })?;
//! let (x1, x2) = (trace.column("xp1")?, trace.column("xp2")?);
//! let s: Vec<f64> = x1.iter().zip(x2).map(|(a, b)| a + b).collect();
//! let config = SlidingMetricsConfig { band: 0.02, window: 0.1 };
//! let m = sliding_metrics(trace.column("t")?, &s, trace.column("u1")?, &config)?;
//! // Reaching at √3 − 1 ≈ 0.732 s in continuous time.
//! assert!((m.reaching_time.unwrap() - 0.72).abs() < 0.02);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod closed_loop;
pub mod elements;
mod error;
pub mod integrator;
pub mod metrics;
pub mod monte_carlo;
pub mod propagator;
pub mod signals;
pub mod trace;

pub use error::SimError;
