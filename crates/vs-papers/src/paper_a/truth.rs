//! Paper A's controller on a truth model instead of the linearised first-order backlash: the
//! nonlinear separately excited motor (bilinear terms kept) driving the load through a gear
//! with a real backlash gap and a compliant shaft (`vs_plant::models::gear`), around the
//! loaded operating point reconstructed from the printed A_p.
//!
//! The controller is the one designed on the printed matrices, unchanged. It measures the
//! truth model's deviations in paper A's coordinates
//! `x_p = [∫(Δω_ref − Δω_l) dt, Δω_l, Δω_m, Δi_a, Δi_f]`, with the integral state kept by
//! the plant block itself. Everything is in SI units (rad/s, A, V): 1 p.u. = 180 rad/s.

use nalgebra::SVector;
use vs_plant::PlantError;
use vs_plant::block::ContinuousBlock;
use vs_plant::models::gear::{GearEquilibrium, GearTruthModel};

use crate::paper_a::printed::{paper_a_gear_truth_model, paper_a_reconstruction};

use crate::paper_a::scenario::{PaperAOptions, paper_a_loop};
use vs_control::model_following::ModelFollowingController;
use vs_sim::SimError;
use vs_sim::closed_loop::ClosedLoop;
use vs_sim::elements::Passthrough;
use vs_sim::integrator::Integrator;
use vs_sim::propagator::{ExactZoh, ExplicitBlock};
use vs_sim::signals::{LoadDisturbance, Signal};

/// One per-unit of speed, rad/s (paper A: 0.2 p.u. = 36 rad/s).
pub const SPEED_PER_UNIT: f64 = 180.0;

/// The truth model in paper A's deviation coordinates: state
/// `z = [x1, ω_l, ω_m, i_a, i_f, φ]` (absolute values except the integral x1), input Δv_a,
/// output `[x1, Δω_l, Δω_m, Δi_a, Δi_f]`. The reference change F and load-torque steps enter
/// as additive derivative terms (the loop's disturbances).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthPlant {
    gear: GearTruthModel,
    equilibrium: GearEquilibrium,
}

impl TruthPlant {
    /// The paper-A gear at the reconstructed operating point (ω'_0 = 180 rad/s, the loaded
    /// field voltage and load torque of the reconstruction).
    ///
    /// # Errors
    /// [`PlantError`] if the equilibrium cannot be computed.
    pub fn paper_a() -> Result<Self, PlantError> {
        let gear = paper_a_gear_truth_model()?;
        let op = paper_a_reconstruction()?.operating_point;
        let equilibrium = gear.params().equilibrium_at_motor_speed(
            op.motor_speed(),
            op.field_voltage(),
            op.load_torque(),
        )?;
        Ok(Self { gear, equilibrium })
    }

    /// The equilibrium the deviations are taken from.
    pub fn equilibrium(&self) -> &GearEquilibrium {
        &self.equilibrium
    }

    /// The initial state at the equilibrium (x1 = 0).
    pub fn initial_state(&self) -> SVector<f64, 6> {
        let [s0, s1, s2, s3, s4]: [f64; 5] = self.equilibrium.state.into();
        SVector::<f64, 6>::new(0.0, s0, s1, s2, s3, s4)
    }

    /// The derivative direction of a load-torque change (only ω_l: −1/J_l).
    pub fn load_torque_direction(&self) -> SVector<f64, 6> {
        let load_inertia = self.gear.params().values().load_inertia;
        SVector::<f64, 6>::new(0.0, -1.0 / load_inertia, 0.0, 0.0, 0.0, 0.0)
    }
}

impl ContinuousBlock<6, 1, 5> for TruthPlant {
    #[inline]
    fn derivative(&self, t: f64, z: &SVector<f64, 6>, u: &SVector<f64, 1>) -> SVector<f64, 6> {
        let x = SVector::<f64, 5>::new(z[1], z[2], z[3], z[4], z[5]);
        let mut inputs = self.equilibrium.inputs;
        inputs.x += u.x;
        let [d0, d1, d2, d3, d4]: [f64; 5] = self.gear.derivative(t, &x, &inputs).into();
        SVector::<f64, 6>::new(-(z[1] - self.equilibrium.state.x), d0, d1, d2, d3, d4)
    }

    #[inline]
    fn output(&self, _t: f64, z: &SVector<f64, 6>, _u: &SVector<f64, 1>) -> SVector<f64, 5> {
        let s = &self.equilibrium.state;
        SVector::<f64, 5>::new(z[0], z[1] - s[0], z[2] - s[1], z[3] - s[2], z[4] - s[3])
    }
}

/// The closed loop with the truth plant (RK4 at the configuration's step).
pub type TruthLoop = ClosedLoop<
    ExplicitBlock<TruthPlant>,
    ExactZoh<5, 1, 5>,
    Passthrough,
    Passthrough,
    ModelFollowingController<5, 1, 1, 1>,
    6,
    5,
    1,
>;

/// Builds the truth-model loop: the controller and reference model of `config` (designed on
/// the printed matrices), the plant replaced by [`TruthPlant`] integrated by RK4, the
/// reference change `config.plant_reference` (rad/s) on x1 and the given load-torque change
/// (N·m) on the load.
///
/// # Errors
/// Errors of the design and simulation layers.
pub fn truth_loop(config: &PaperAOptions, load_torque: Signal) -> Result<TruthLoop, SimError> {
    let linear = paper_a_loop(config)?;
    let plant = TruthPlant::paper_a()?;
    let e1 = SVector::<f64, 6>::x();
    Ok(ClosedLoop {
        plant_initial: plant.initial_state(),
        disturbances: vec![
            LoadDisturbance::new(e1, config.plant_reference.clone())?,
            LoadDisturbance::new(plant.load_torque_direction(), load_torque)?,
        ],
        plant: ExplicitBlock::new("truth plant", plant, Integrator::Rk4, config.step)?,
        model: linear.model,
        model_initial: linear.model_initial,
        reference: linear.reference,
        actuator: Passthrough,
        sensor: Passthrough,
        controller: linear.controller,
    })
}
