//! Paper A's simulation (section 6): the printed plant (A_p, B_p, D) and reference model
//! (A_m, B_m), the model-following sliding-mode controller with a switching vector C that is
//! either the printed one or the one the stated procedure gives, exact ZOH discretisation of
//! both LTI blocks, and the controller sampled at its own period.
//!
//! Signals (documented choices, since the paper's figures are missing): the model input r is
//! the commanded change (Fig. 3a: a 1 p.u. step), the plant's exogenous input F enters the
//! integral state through D = e1 (Fig. 3b: ±0.2 p.u. steps of the speed reference). F is not
//! measured by the controller; its bound f̄ is part of the design.

use crate::paper_a::printed::{
    PAPER_A_AM, PAPER_A_AP, PAPER_A_BM, PAPER_A_BP, PAPER_A_C, PAPER_A_D, PAPER_A_REDUCED_STATES,
    paper_a_m, paper_a_reduced_model,
};
use faer::Mat;
use nalgebra::{SMatrix, SVector};
use num_complex::Complex64;
use vs_control::model_following::design::ModelFollowingOptions;
use vs_control::model_following::{
    ModelFollowingController, ModelFollowingDesign, SwitchingFunction, UncertainPlant,
    design_model_following,
};
use vs_design::dense::from_static;
use vs_design::switching_surface::{
    SwitchingSurface, SwitchingSurfaceOptions, design_switching_surface,
};
use vs_plant::block::LinearSystem;

use vs_sim::SimError;
use vs_sim::closed_loop::ClosedLoop;
use vs_sim::elements::Passthrough;
use vs_sim::propagator::ExactZoh;
use vs_sim::signals::{LoadDisturbance, Signal};

/// The paper's requested sliding poles.
pub const PAPER_A_SLIDING_POLES: [f64; 2] = [-4.0, -6.0];

/// Which switching vector the controller uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SurfaceChoice {
    /// `C = [−0.545, −0.398, −0.398, 1, 0]` as printed.
    Printed,
    /// The Utkin–Young design on the reduced model with the printed M and poles {−4, −6},
    /// mapped back to the five states with a zero coefficient on x3.
    Computed,
    /// A user-given C.
    Given([f64; 5]),
}

/// The closed loop of paper A on fixed-size blocks.
pub type PaperALoop = ClosedLoop<
    ExactZoh<5, 1, 5>,
    ExactZoh<5, 1, 5>,
    Passthrough,
    Passthrough,
    ModelFollowingController<5, 1, 1, 1>,
    5,
    5,
    1,
>;

/// Settings of a paper-A run; the named constructors give the paper's two experiments.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperAOptions {
    /// The switching vector.
    pub surface: SurfaceChoice,
    /// `sign` or a boundary layer.
    pub switching: SwitchingFunction,
    /// Integration step h.
    pub step: f64,
    /// Controller period T_c (a multiple of h).
    pub controller_period: f64,
    /// The model input r(t).
    pub model_input: Signal,
    /// The plant's exogenous input F(t) through D = e1.
    pub plant_reference: Signal,
    /// Bound f̄ on |F| used by the design.
    pub f_bound: f64,
    /// Relative element-wise bound on A_p used by the design.
    pub a_relative_bound: f64,
    /// Relative element-wise bound on B_p used by the design.
    pub b_relative_bound: f64,
    /// Reaching margin η.
    pub eta: f64,
    /// The true plant matrices (A_p, B_p), e.g. perturbed inside the bounds; `None` uses the
    /// printed (nominal) ones.
    pub true_plant: Option<(SMatrix<f64, 5, 5>, SVector<f64, 5>)>,
}

impl PaperAOptions {
    /// Fig. 3a: a 1 p.u. step of the model input r from rest, F = 0, with the computed C,
    /// `sign`, h = T_c = 1e-4 s, bounds 20 % on A_p, 10 % on B_p, f̄ = 0.2, η = 1.
    ///
    /// # Errors
    /// None in practice (the signals are built from finite constants).
    pub fn figure_3a() -> Result<Self, SimError> {
        Ok(Self {
            surface: SurfaceChoice::Computed,
            switching: SwitchingFunction::Sign,
            step: 1e-4,
            controller_period: 1e-4,
            model_input: Signal::step(0.0, 0.0, 1.0)?,
            plant_reference: Signal::constant(0.0)?,
            f_bound: 0.2,
            a_relative_bound: 0.2,
            b_relative_bound: 0.1,
            eta: 1.0,
            true_plant: None,
        })
    }

    /// Fig. 3b: a step of `change` p.u. (±0.2 in the paper) of the plant's speed reference F
    /// at t = 0 with r = 0; otherwise as [`PaperAOptions::figure_3a`].
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite change.
    pub fn figure_3b(change: f64) -> Result<Self, SimError> {
        Ok(Self {
            model_input: Signal::constant(0.0)?,
            plant_reference: Signal::step(0.0, 0.0, change)?,
            ..Self::figure_3a()?
        })
    }
}

/// The printed plant matrices as fixed-size matrices.
pub fn printed_plant() -> (SMatrix<f64, 5, 5>, SVector<f64, 5>) {
    (
        // nalgebra reads an array of arrays as columns: the printed rows need a transpose.
        SMatrix::<f64, 5, 5>::from(PAPER_A_AP).transpose(),
        SVector::<f64, 5>::from(PAPER_A_BP),
    )
}

/// The printed reference model as fixed-size matrices.
pub fn printed_model() -> (SMatrix<f64, 5, 5>, SVector<f64, 5>) {
    (
        SMatrix::<f64, 5, 5>::from(PAPER_A_AM).transpose(),
        SVector::<f64, 5>::from(PAPER_A_BM),
    )
}

/// The Utkin–Young design on the reduced model with the printed M and poles {−4, −6}.
///
/// # Errors
/// Errors of the design layer.
pub fn computed_surface() -> Result<SwitchingSurface, SimError> {
    let reduced = paper_a_reduced_model()?;
    let options = SwitchingSurfaceOptions {
        transform: Some(paper_a_m()),
        ..SwitchingSurfaceOptions::default()
    };
    let poles = PAPER_A_SLIDING_POLES.map(|p| Complex64::new(p, 0.0));
    Ok(design_switching_surface(
        reduced.a(),
        reduced.b(),
        &poles,
        &options,
    )?)
}

/// The 5-state switching vector of a choice.
///
/// # Errors
/// Errors of the design layer for [`SurfaceChoice::Computed`].
pub fn switching_vector(choice: SurfaceChoice) -> Result<[f64; 5], SimError> {
    match choice {
        SurfaceChoice::Printed => Ok(PAPER_A_C),
        SurfaceChoice::Given(c) => Ok(c),
        SurfaceChoice::Computed => {
            let surface = computed_surface()?;
            // State j takes the coefficient of its place k in the reduced model, 0 if the
            // reduced model leaves it out (x3).
            Ok(core::array::from_fn(|j| {
                PAPER_A_REDUCED_STATES
                    .iter()
                    .position(|&state| state == j)
                    .map_or(0.0, |k| surface.c()[(0, k)])
            }))
        }
    }
}

/// The controller design of a configuration (nominal plant = printed A_p, B_p).
///
/// # Errors
/// Errors of the design and control layers.
pub fn paper_a_design(config: &PaperAOptions) -> Result<ModelFollowingDesign, SimError> {
    let (ap, bp) = printed_plant();
    let (am, bm) = printed_model();
    let d = SVector::<f64, 5>::from(PAPER_A_D);
    let plant = UncertainPlant::with_relative_bounds(
        from_static(&ap),
        from_static(&bp),
        from_static(&d),
        config.a_relative_bound,
        config.b_relative_bound,
        vec![config.f_bound],
    )?;
    let c = switching_vector(config.surface)?;
    let c = Mat::from_fn(1, c.len(), |_, j| c.get(j).copied().unwrap_or(0.0));
    let options = ModelFollowingOptions {
        eta: config.eta,
        switching: config.switching,
        ..ModelFollowingOptions::default()
    };
    Ok(design_model_following(
        &plant,
        from_static(&am).as_ref(),
        from_static(&bm).as_ref(),
        c.as_ref(),
        &options,
    )?)
}

/// Builds the closed loop of a configuration.
///
/// # Errors
/// Errors of the design, control and simulation layers (bad steps or periods).
pub fn paper_a_loop(config: &PaperAOptions) -> Result<PaperALoop, SimError> {
    let design = paper_a_design(config)?;
    let controller = design.controller::<5, 1, 1, 1>(config.controller_period)?;
    let (ap, bp) = config.true_plant.unwrap_or_else(printed_plant);
    let (am, bm) = printed_model();
    let identity = SMatrix::<f64, 5, 5>::identity();
    let plant = LinearSystem::<5, 1, 5>::from_state_space(&vs_design::StateSpace::new(
        from_static(&ap),
        from_static(&bp),
        from_static(&identity),
        Mat::zeros(5, 1),
    )?)?;
    let model = LinearSystem::<5, 1, 5>::from_state_space(&vs_design::StateSpace::new(
        from_static(&am),
        from_static(&bm),
        from_static(&identity),
        Mat::zeros(5, 1),
    )?)?;
    let d = SVector::<f64, 5>::from(PAPER_A_D);
    Ok(ClosedLoop {
        plant: ExactZoh::new("plant", &plant, config.step)?,
        plant_initial: SVector::zeros(),
        model: ExactZoh::new("reference model", &model, config.step)?,
        model_initial: SVector::zeros(),
        reference: [config.model_input.clone()],
        disturbances: vec![LoadDisturbance::new(d, config.plant_reference.clone())?],
        actuator: Passthrough,
        sensor: Passthrough,
        controller,
    })
}
