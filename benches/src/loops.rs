//! Paper A's closed loop (section 6 of paper A: printed A_p, B_p, D, reference model
//! A_m, B_m, the VSMFC of eqs A.5–A.10) in the forms the benchmarks compare: exact ZOH (the
//! scenario of `vs_papers::paper_a::scenario`), both LTI blocks integrated by RK4, and exact
//! ZOH with a backlash element in the actuator path.

use nalgebra::{SMatrix, SVector};
use vs_control::model_following::ModelFollowingController;
use vs_design::dense::from_static;
use vs_design::{Mat, StateSpace};
use vs_papers::paper_a::printed::PAPER_A_D;
use vs_papers::paper_a::scenario::{
    PaperALoop, PaperAOptions, paper_a_design, paper_a_loop, printed_model, printed_plant,
};
use vs_plant::block::LinearSystem;
use vs_plant::nonlinear::Backlash;
use vs_sim::SimError;
use vs_sim::closed_loop::ClosedLoop;
use vs_sim::elements::Passthrough;
use vs_sim::integrator::Integrator;
use vs_sim::propagator::{ExactZoh, ExplicitBlock};
use vs_sim::signals::LoadDisturbance;

/// Paper A's loop with plant and model integrated by classical RK4 at the configuration's
/// step.
pub type PaperARk4Loop = ClosedLoop<
    ExplicitBlock<LinearSystem<5, 1, 5>>,
    ExplicitBlock<LinearSystem<5, 1, 5>>,
    Passthrough,
    Passthrough,
    ModelFollowingController<5, 1, 1, 1>,
    5,
    5,
    1,
>;

/// Paper A's exact-ZOH loop with a backlash between the controller and the plant input.
pub type PaperABacklashLoop = ClosedLoop<
    ExactZoh<5, 1, 5>,
    ExactZoh<5, 1, 5>,
    [Backlash; 1],
    Passthrough,
    ModelFollowingController<5, 1, 1, 1>,
    5,
    5,
    1,
>;

/// Half-width of the actuator backlash of [`paper_a_backlash_loop`] (p.u. of the
/// controller output; small against the switching gain, so the loop still slides).
pub const ACTUATOR_BACKLASH: f64 = 0.01;

/// The exact-ZOH loop of Fig. 3a (a 1 p.u. step of r from rest).
///
/// # Errors
/// Errors of the design, control and simulation layers.
pub fn paper_a_zoh_loop() -> Result<PaperALoop, SimError> {
    paper_a_loop(&PaperAOptions::figure_3a()?)
}

/// An LTI block `(A, B, I, 0)` with five states and one input.
fn identity_output_block(
    a: &SMatrix<f64, 5, 5>,
    b: &SVector<f64, 5>,
) -> Result<LinearSystem<5, 1, 5>, SimError> {
    let sys = StateSpace::new(
        from_static(a),
        from_static(b),
        from_static(&SMatrix::<f64, 5, 5>::identity()),
        Mat::zeros(5, 1),
    )?;
    Ok(LinearSystem::from_state_space(&sys)?)
}

/// The loop of Fig. 3a with plant and reference model integrated by RK4 (the input held over
/// the step), the step checked against RK4's stability region.
///
/// # Errors
/// Errors of the design, control and simulation layers ([`SimError::UnstableStep`] if the
/// step left RK4's region).
pub fn paper_a_rk4_loop() -> Result<PaperARk4Loop, SimError> {
    let config = PaperAOptions::figure_3a()?;
    let design = paper_a_design(&config)?;
    let (ap, bp) = printed_plant();
    let (am, bm) = printed_model();
    let plant = identity_output_block(&ap, &bp)?;
    let model = identity_output_block(&am, &bm)?;
    let d = SVector::<f64, 5>::from_fn(|i, _| PAPER_A_D[i]);
    Ok(ClosedLoop {
        plant: ExplicitBlock::linear("plant", plant, Integrator::Rk4, config.step)?,
        plant_initial: SVector::zeros(),
        model: ExplicitBlock::linear("reference model", model, Integrator::Rk4, config.step)?,
        model_initial: SVector::zeros(),
        reference: [config.model_input.clone()],
        disturbances: vec![LoadDisturbance::new(d, config.plant_reference.clone())?],
        actuator: Passthrough,
        sensor: Passthrough,
        controller: design.controller::<5, 1, 1, 1>(config.controller_period)?,
    })
}

/// The exact-ZOH loop of Fig. 3a with a unit-slope backlash of half-width
/// [`ACTUATOR_BACKLASH`] in the actuator path, stepped at every integration step.
///
/// # Errors
/// Errors of the design, control, plant and simulation layers.
pub fn paper_a_backlash_loop() -> Result<PaperABacklashLoop, SimError> {
    let base = paper_a_zoh_loop()?;
    Ok(ClosedLoop {
        plant: base.plant,
        plant_initial: base.plant_initial,
        model: base.model,
        model_initial: base.model_initial,
        reference: base.reference,
        disturbances: base.disturbances,
        actuator: [Backlash::new(ACTUATOR_BACKLASH, 1.0, 0.0, 0.0)?],
        sensor: base.sensor,
        controller: base.controller,
    })
}
