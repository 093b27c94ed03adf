//! Fixed-step closed-loop simulator with exact ZOH discretisation, sampled controllers, metrics and Monte Carlo campaigns.

pub mod closed_loop;
pub mod elements;
mod error;
pub mod integrator;
pub mod metrics;
pub mod propagator;
pub mod signals;
pub mod trace;

pub use error::SimError;
