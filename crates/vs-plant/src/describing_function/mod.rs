//! Describing functions: the closed form for backlash of paper A's appendix (with the
//! quadrature term corrected), its first-order approximation `K/(Ts + 1)` and the inverse of
//! that fit, and a numerical describing function of any [`ScalarElement`] from the Fourier
//! integral of its simulated periodic response.
//!
//! Convention: for the input `v = M sin ωt` the first harmonic of the output is
//! `b1 sin ωt + a1 cos ωt`, and the describing function is the complex gain
//! `N = (b1 + j a1)/M`, so a phase lag has `Im N < 0`.
//!
//! [`ScalarElement`]: crate::block::ScalarElement

pub mod backlash;
pub mod first_order;
pub mod numerical;

pub use backlash::BacklashSine;
pub use first_order::{
    BacklashOperatingPoint, FirstOrderFit, backlash_operating_point, first_order_fit,
};
pub use numerical::{FourierOptions, describing_function};
