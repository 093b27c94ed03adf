//! The builder of [`ClosedLoop`]: defaults for the parts a regulator does not need, and
//! methods that change one part (and its type) at a time.

use nalgebra::SVector;
use vs_control::{Controller, LoopMeasurement};
use vs_design::StateSpace;

use super::{ClosedLoop, sample_ratio};
use crate::SimError;
use crate::elements::{ElementBank, Passthrough};
use crate::propagator::{ExactZoh, NoBlock, Propagator};
use crate::signals::{LoadDisturbance, Signal};

/// A measurement with `P` measured outputs: lets
/// [`ClosedLoop::builder_from_state_space`] read the plant's output size from its
/// controller's type.
pub trait MeasuredOutputs<const P: usize> {}

impl<const NM: usize, const P: usize, const R: usize> MeasuredOutputs<P>
    for LoopMeasurement<NM, P, R>
{
}

/// The reference-model slot of a builder that has none: the loop gets a [`NoBlock`] with
/// the plant's step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NoReferenceModel;

/// The parts of a [`ClosedLoop`] being assembled, with defaults that make the common case
/// short: no reference model, no disturbance, pass-through actuator and sensor, the plant at
/// rest. A regulator needs a plant, a controller and an initial state:
///
/// ```
/// # use vs_sim::nalgebra::SVector;
/// # use vs_sim::adapters::FnController;
/// # use vs_sim::closed_loop::ClosedLoop;
/// # use vs_control::LoopMeasurement;
/// # use vs_design::{StateSpace, dense::from_rows};
/// # let sys = StateSpace::from_pair(from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]])?, from_rows("B", &[&[0.0], &[1.0]])?)?;
/// # let law = FnController::new(0.01, |m: &LoopMeasurement<0, 2, 0>| SVector::<f64, 1>::new(-m.measured_output.sum().signum()))?;
/// let sim = ClosedLoop::builder_from_state_space(&sys, 0.001, law)?
///     .initial_state(SVector::from([1.0, 0.0]))
///     .build()?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// The methods that change a part ([`ClosedLoopBuilder::actuator`],
/// [`ClosedLoopBuilder::sensor`], [`ClosedLoopBuilder::reference_model`]) change the
/// builder's type with it, so swapping the actuator is one call. The dimensions are
/// inferred: `NP` from the initial state or the plant, the controller's output and
/// measurement sizes from its types. [`ClosedLoopBuilder::build`] checks what
/// [`ClosedLoop::start`] would check, so a loop that builds also starts.
#[derive(Debug, Clone)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct ClosedLoopBuilder<
    Plant,
    Model,
    Actuator,
    Sensor,
    Ctrl,
    const NP: usize,
    const NM: usize,
    const R: usize,
> {
    plant: Plant,
    plant_initial: SVector<f64, NP>,
    model: Model,
    model_initial: SVector<f64, NM>,
    reference: [Signal; R],
    disturbances: Vec<LoadDisturbance<NP>>,
    actuator: Actuator,
    sensor: Sensor,
    controller: Ctrl,
}

/// A fresh builder around a plant and a controller.
type Fresh<Plant, Ctrl, const NP: usize> =
    ClosedLoopBuilder<Plant, NoReferenceModel, Passthrough, Passthrough, Ctrl, NP, 0, 0>;

impl<Plant, Ctrl, const NP: usize>
    ClosedLoop<Plant, NoBlock, Passthrough, Passthrough, Ctrl, NP, 0, 0>
{
    /// A builder for the loop of `plant` and `controller`, with no reference model, no
    /// disturbance, pass-through actuator and sensor and the plant at rest (`x_p(0) = 0`).
    pub fn builder(plant: Plant, controller: Ctrl) -> Fresh<Plant, Ctrl, NP> {
        ClosedLoopBuilder::new(plant, controller)
    }
}

impl<Ctrl, const NP: usize, const M: usize, const P: usize>
    ClosedLoop<ExactZoh<NP, M, P>, NoBlock, Passthrough, Passthrough, Ctrl, NP, 0, 0>
where
    Ctrl: Controller<Output = SVector<f64, M>>,
    Ctrl::Measurement: MeasuredOutputs<P>,
{
    /// A builder for the loop of the LTI plant `sys`, discretised exactly (zero-order hold)
    /// over `step` and named `"plant"`, and `controller`. `NP`, `M` and `P` are inferred
    /// from the initial state and the controller (or from the loop's use) and checked
    /// against `sys` here.
    ///
    /// # Errors
    /// As [`ExactZoh::from_state_space`]: [`SimError::Plant`] when the model's dimensions
    /// differ from `NP`, `M`, `P`; [`SimError::InvalidParameter`] for a bad step.
    pub fn builder_from_state_space(
        sys: &StateSpace,
        step: f64,
        controller: Ctrl,
    ) -> Result<Fresh<ExactZoh<NP, M, P>, Ctrl, NP>, SimError> {
        let plant = ExactZoh::from_state_space("plant", sys, step)?;
        Ok(ClosedLoopBuilder::new(plant, controller))
    }
}

impl<Plant, Ctrl, const NP: usize> Fresh<Plant, Ctrl, NP> {
    /// As [`ClosedLoop::builder`].
    pub fn new(plant: Plant, controller: Ctrl) -> Self {
        Self {
            plant,
            plant_initial: SVector::zeros(),
            model: NoReferenceModel,
            model_initial: SVector::zeros(),
            reference: [],
            disturbances: Vec::new(),
            actuator: Passthrough,
            sensor: Passthrough,
            controller,
        }
    }
}

impl<Plant, Model, Actuator, Sensor, Ctrl, const NP: usize, const NM: usize, const R: usize>
    ClosedLoopBuilder<Plant, Model, Actuator, Sensor, Ctrl, NP, NM, R>
{
    /// The plant's initial state `x_p(0)` (default 0).
    pub fn initial_state(mut self, initial: SVector<f64, NP>) -> Self {
        self.plant_initial = initial;
        self
    }

    /// Adds a disturbance to the plant's state derivative (they add up).
    pub fn disturbance(mut self, disturbance: LoadDisturbance<NP>) -> Self {
        self.disturbances.push(disturbance);
        self
    }

    /// The actuator bank `u = f_u(v)` (default [`Passthrough`]): any [`ElementBank`], such
    /// as a single element for one input, an array or a tuple of elements.
    pub fn actuator<A>(
        self,
        actuator: A,
    ) -> ClosedLoopBuilder<Plant, Model, A, Sensor, Ctrl, NP, NM, R> {
        ClosedLoopBuilder {
            plant: self.plant,
            plant_initial: self.plant_initial,
            model: self.model,
            model_initial: self.model_initial,
            reference: self.reference,
            disturbances: self.disturbances,
            actuator,
            sensor: self.sensor,
            controller: self.controller,
        }
    }

    /// The sensor bank `y_m = f_y(y)` (default [`Passthrough`]).
    pub fn sensor<S>(
        self,
        sensor: S,
    ) -> ClosedLoopBuilder<Plant, Model, Actuator, S, Ctrl, NP, NM, R> {
        ClosedLoopBuilder {
            plant: self.plant,
            plant_initial: self.plant_initial,
            model: self.model,
            model_initial: self.model_initial,
            reference: self.reference,
            disturbances: self.disturbances,
            actuator: self.actuator,
            sensor,
            controller: self.controller,
        }
    }

    /// The reference model `ẋm = f(xm, r)` (a block whose output is its state), its initial
    /// state and the reference signals r(t) that drive it.
    pub fn reference_model<Mdl, const NM2: usize, const R2: usize>(
        self,
        model: Mdl,
        initial: SVector<f64, NM2>,
        reference: [Signal; R2],
    ) -> ClosedLoopBuilder<Plant, Mdl, Actuator, Sensor, Ctrl, NP, NM2, R2> {
        ClosedLoopBuilder {
            plant: self.plant,
            plant_initial: self.plant_initial,
            model,
            model_initial: initial,
            reference,
            disturbances: self.disturbances,
            actuator: self.actuator,
            sensor: self.sensor,
            controller: self.controller,
        }
    }
}

impl<Plant, Actuator, Sensor, Ctrl, const NP: usize>
    ClosedLoopBuilder<Plant, NoReferenceModel, Actuator, Sensor, Ctrl, NP, 0, 0>
{
    /// The loop, with a [`NoBlock`] at the plant's step for the missing reference model,
    /// after the checks of [`ClosedLoop::start`].
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a plant step that is not finite and positive, or a
    /// controller period that is not; [`SimError::PeriodNotMultiple`] when the period is not
    /// an integer multiple of the step.
    pub fn build<const M: usize, const P: usize>(
        self,
    ) -> Result<ClosedLoop<Plant, NoBlock, Actuator, Sensor, Ctrl, NP, 0, 0>, SimError>
    where
        Plant: Propagator<NP, M, P>,
        Actuator: ElementBank<M>,
        Sensor: ElementBank<P>,
        Ctrl: Controller<Measurement = LoopMeasurement<0, P, 0>, Output = SVector<f64, M>>,
    {
        let model = NoBlock::new(self.plant.step_size())?;
        ClosedLoopBuilder {
            plant: self.plant,
            plant_initial: self.plant_initial,
            model,
            model_initial: self.model_initial,
            reference: self.reference,
            disturbances: self.disturbances,
            actuator: self.actuator,
            sensor: self.sensor,
            controller: self.controller,
        }
        .build()
    }
}

impl<Plant, Model, Actuator, Sensor, Ctrl, const NP: usize, const NM: usize, const R: usize>
    ClosedLoopBuilder<Plant, Model, Actuator, Sensor, Ctrl, NP, NM, R>
where
    Model: Propagator<NM, R, NM>,
{
    /// The loop with its reference model, after the checks of [`ClosedLoop::start`].
    ///
    /// # Errors
    /// [`SimError::StepMismatch`] when the model's step differs from the plant's;
    /// [`SimError::InvalidParameter`] for a controller period that is not finite and
    /// positive; [`SimError::PeriodNotMultiple`] when it is not an integer multiple of the
    /// step.
    pub fn build<const M: usize, const P: usize>(
        self,
    ) -> Result<ClosedLoop<Plant, Model, Actuator, Sensor, Ctrl, NP, NM, R>, SimError>
    where
        Plant: Propagator<NP, M, P>,
        Actuator: ElementBank<M>,
        Sensor: ElementBank<P>,
        Ctrl: Controller<Measurement = LoopMeasurement<NM, P, R>, Output = SVector<f64, M>>,
    {
        let sim = ClosedLoop {
            plant: self.plant,
            plant_initial: self.plant_initial,
            model: self.model,
            model_initial: self.model_initial,
            reference: self.reference,
            disturbances: self.disturbances,
            actuator: self.actuator,
            sensor: self.sensor,
            controller: self.controller,
        };
        sim.check_steps()?;
        sample_ratio(sim.controller.sample_period(), sim.plant.step_size())?;
        Ok(sim)
    }
}
