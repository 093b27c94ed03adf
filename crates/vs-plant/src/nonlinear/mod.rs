//! Hard nonlinear elements sampled at the integration rate: the backlash (play operator) of
//! paper A, dead zone, saturation, Coulomb plus viscous friction, the relay with hysteresis,
//! and the extended piecewise-linear hysteresis of paper B (Section II, Fig. 2, Remark 2.1,
//! Assumption 2.3).
//!
//! Every element implements [`ScalarElement`](crate::block::ScalarElement); those with
//! memory also implement [`ElementState`](crate::block::ElementState) with a small `Copy`
//! state.

pub mod backlash;
pub mod dead_zone;
pub mod friction;
pub mod hysteresis;
pub mod relay;
pub mod saturation;

pub use backlash::{Backlash, PlayState};
pub use dead_zone::DeadZone;
pub use friction::{Friction, FrictionSign};
pub use hysteresis::{
    Branch, Deviation, Hysteresis, HysteresisCoefficients, HysteresisEnvelope, HysteresisParams,
    HysteresisState, Parameter, ParameterBox, SensorEstimate, SensorInverse,
};
pub use relay::{Relay, RelayState};
pub use saturation::Saturation;
