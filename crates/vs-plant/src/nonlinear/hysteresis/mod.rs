//! The extended piecewise-linear hysteresis of paper B (Section II, Fig. 2): ten parameters
//! (slopes `m_t, m_l, m_r, m_b, m_s, m_i`, intersections `c_t, c_l, c_r, c_b`), four lines
//! bounding the loop, two memoryless outer branches, backlash and dead zone as exact special
//! cases (Remark 2.1), the uncertain parameter box of Assumption 2.3 with its per-branch
//! bounds, and the inverses the controllers of Theorems 4.1 and 5.1 need.
//!
//! - [`params`]: the validated [`HysteresisParams`], its corners and boundaries
//!   `F_asc`, `F_desc`;
//! - [`motion`]: the motion rule and the [`Hysteresis`] element;
//! - [`inverse`]: branch inverses and the nominal sensor inverse `f̂_y⁻¹`;
//! - [`uncertainty`]: the [`ParameterBox`] and the bounds on `f − f̂`;
//! - [`envelope`]: the guaranteed envelopes of a box, `L ≤ F_asc,p` and `U ≥ F_desc,p` for
//!   every parameter set p in it, and their inverses (the inputs that guarantee an output
//!   level, and the inputs consistent with a reading), in [`HysteresisEnvelope`].

mod coefficients;
pub mod envelope;
pub mod inverse;
pub mod motion;
pub mod params;
mod piecewise;
pub mod uncertainty;

pub use envelope::HysteresisEnvelope;
pub use inverse::{SensorEstimate, SensorInverse};
pub use motion::{Hysteresis, HysteresisState};
pub use params::{Branch, Corners, HysteresisCoefficients, HysteresisParams, Parameter, Point};
pub use uncertainty::{Deviation, ParameterBox};
