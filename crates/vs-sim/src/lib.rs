//! Fixed-step closed-loop simulator with exact ZOH discretisation, sampled controllers, metrics and Monte Carlo campaigns.
//!
//! Work in progress: see the project's issues for what this crate will hold.
