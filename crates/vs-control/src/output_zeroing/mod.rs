//! Paper B's observer-based sliding-mode output zeroing of a square plant with uncertain
//! hysteresis in its actuators and sensors (Parlangeli and Corradini, IEEE TAC 50(9), 2005),
//! derived in `docs/derivations/paper-b-control-laws.md`.
//!
//! - [`plant_check`]: Assumption 2.1 (`det(CB) ≠ 0`, invariant zeros in the open left
//!   half-plane), refused with a typed error naming the condition.
//! - [`coordinates`]: the transformation `[x1; y] = [N; C] x` and the partition
//!   (A11, A12, A21, A22, B1, B2) of section III.
//! - [`observer`]: the reduced-order observer (4) on `η = x1 + L y`, L by pole placement on
//!   the dual pair, and the peak gains of its error system from the uncertainties.
//! - [`gain_search`]: L chosen to minimise the weighted peak gains from the uncertainties, or
//!   the peak of the whole bound Ξ (initial-error and direct terms included).
//! - [`channels`]: the sensor and actuator channels, built on the guaranteed envelopes of an
//!   uncertain hysteresis and the inverses law (10) rests on
//!   ([`vs_plant::nonlinear::hysteresis::envelope`], re-exported here as
//!   [`HysteresisEnvelope`]).
//! - [`runtime`]: the sampled observer (exact ZOH at the controller period), the known part
//!   φ0 of ẏ (the paper's Ψ) and its uncertainty bound Ξ, and the controller shell.
//! - [`sensor_only`] (Theorem 4.1), [`siso`] (Theorem 5.1, law (10)), [`mimo`]
//!   (Proposition 5.1, Theorem 5.2): the laws, each with `sign` or a boundary layer of
//!   width φ ([`SwitchingFunction`]).
//! - [`design`]: from the plant, the observer and the parameter boxes to the controllers.

pub mod channels;
pub mod coordinates;
pub mod design;
pub mod gain_search;
mod history;
pub mod mimo;
pub mod observer;
pub mod plant_check;
pub mod runtime;
pub mod sensor_only;
pub mod siso;

pub use crate::sliding_mode::SwitchingFunction;
pub use channels::{ActuatorChannel, NominalActuator, SensorChannel, SensorModel};
pub use coordinates::OutputCoordinates;
pub use design::{
    BoundMemory, KnownPart, MAX_HISTORY_SAMPLES, OutputZeroingDesign, OutputZeroingOptions,
    design_output_zeroing, design_output_zeroing_with_sensors,
};
pub use gain_search::{
    ForcedTerm, GainSearchOptions, InfluenceObjective, InfluenceOptimalGain, influence_objective,
    influence_optimal_gain, search_objective,
};
pub use mimo::MimoHysteresisLaw;
pub use observer::{ObserverInfluence, ReducedOrderObserver};
pub use plant_check::{PlantCheck, check_output_zeroing_plant};
pub use runtime::{LawInputs, OutputZeroingController, ZeroingLaw};
pub use sensor_only::SensorOnlyLaw;
pub use siso::SisoHysteresisLaw;
pub use vs_plant::nonlinear::HysteresisEnvelope;
