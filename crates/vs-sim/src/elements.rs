//! Banks of scalar nonlinear elements between controller and plant (actuator `u = f_u(v)`)
//! and between plant and controller (sensor `y_m = f_y(y)`), one element per channel, as in
//! paper B's square plant with m actuator and m sensor hysteresis blocks.
//!
//! The bank vocabulary lives beside [`ScalarElement`](vs_plant::block::ScalarElement) in
//! [`vs_plant::block::bank`] (coherence allows the blanket impls only there) and is
//! re-exported here: [`Passthrough`], a single element as a one-channel bank, arrays `[E; K]`,
//! tuples of 2 to 4 different element types, and [`Chain`]s of elements on one channel.
//!
//! A bank is stepped once per integration step with the current input, so an element with
//! memory (backlash, hysteresis) sees the signal at the integration rate, not only at the
//! controller's samples.

pub use vs_plant::block::{Chain, ElementBank, Passthrough};
