//! The state-feedback sliding-mode tracker: the plant state x follows the state `x_ref` of a
//! reference model `ẋ_ref = A_r x_ref + B_r r` (model following in the sense of Young 1978,
//! without the model-error bounds of paper A's law), on the tracking surface
//! `S = C (x_ref − x)` with the equivalent control (E.2), or on the integral surface of
//! Utkin and Shi (1996) with the nominal control
//!
//! ```text
//! u₀ = B⁺ ((A_r − A) x_ref + B_r r) + K (x_ref − x)
//! ```
//!
//! (feedforward that makes x_ref a nominal trajectory, plus the feedback of `A − B K` on the
//! error). Both laws have the form `u = F_x x + F_ref x_ref + F_r r + (C B)⁻¹ ν(S, x)`
//! (`(G B)⁻¹` and the sign of S reversed, `S = −G (x − ξ)`, on the integral surface), so
//! that `Ṡ = −ν − C B w`. The reference model must satisfy the matching condition of
//! [`super::equivalent_control::reference_feedforward`].
//!
//! The controller reads the loop's reference-model state as `x_ref`, its reference as r and
//! its measured output as the full plant state: `Measurement = LoopMeasurement<N, N, R>`.

use faer::Mat;
use nalgebra::{SMatrix, SVector};
use vs_design::dense::{eigenvalues, to_static};
use vs_design::{Complex64, StateSpace};

use super::equivalent_control::{EquivalentControl, reference_feedforward};
use super::gain::SwitchingGain;
use super::integral_surface::{IntegralSurface, IntegralSurfaceDesign};
use super::options::SlidingModeOptions;
use super::regulator::{
    diagnostic_names, reaching_time_bound, require_same_plant, switching_term, write_diagnostics,
};
use super::surface::{SwitchingMatrix, TrackingSurface};
use super::switching_term::SwitchingTerm;
use crate::{ControlError, Controller, LoopMeasurement};

/// Which surface a tracker design uses.
#[derive(Debug, Clone, PartialEq)]
enum TrackerSurface {
    Linear(SwitchingMatrix),
    Integral(IntegralSurfaceDesign),
}

/// A tracker designed on faer.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerDesign {
    surface: TrackerSurface,
    state_gain: Mat<f64>,
    reference_state_gain: Mat<f64>,
    reference_input_gain: Mat<f64>,
    input_inverse: Mat<f64>,
    term: SwitchingTerm,
    sample_period: f64,
    sliding_eigenvalues: Vec<Complex64>,
}

/// Designs the tracker on `S = C (x_ref − x)`.
///
/// # Errors
/// Those of [`SlidingModeOptions::validate`], [`SwitchingMatrix::new`],
/// [`reference_feedforward`] ([`ControlError::UnmatchedReference`]) and
/// [`SwitchingGain::design`].
pub fn design_tracker(
    plant: &StateSpace,
    reference_model: &StateSpace,
    surface: &SwitchingMatrix,
    options: &SlidingModeOptions,
) -> Result<TrackerDesign, ControlError> {
    options.validate()?;
    let checked = SwitchingMatrix::new(plant, surface.c())?;
    let equivalent = EquivalentControl::tracker(plant, reference_model, &checked)?;
    let term = switching_term(checked.cb_norm(), options)?;
    Ok(TrackerDesign {
        state_gain: equivalent.state_gain().to_owned(),
        reference_state_gain: equivalent.reference_state_gain().to_owned(),
        reference_input_gain: equivalent.reference_input_gain().to_owned(),
        input_inverse: checked.cb_inverse().to_owned(),
        sliding_eigenvalues: checked.sliding_eigenvalues().to_vec(),
        surface: TrackerSurface::Linear(checked),
        term,
        sample_period: options.sample_period,
    })
}

/// Designs the tracker on an integral surface, with the nominal control of the module
/// documentation (K of the surface design).
///
/// # Errors
/// As [`design_tracker`]; [`ControlError::PlantMismatch`] when the surface was designed for
/// another (A, B).
pub fn design_integral_tracker(
    plant: &StateSpace,
    reference_model: &StateSpace,
    surface: &IntegralSurfaceDesign,
    options: &SlidingModeOptions,
) -> Result<TrackerDesign, ControlError> {
    options.validate()?;
    require_same_plant(plant, surface)?;
    let (state_feedforward, input_feedforward) = reference_feedforward(plant, reference_model)?;
    let term = switching_term(surface.gb_norm(), options)?;
    let k = surface.nominal_gain();
    let nominal = plant.a() - plant.b() * k;
    Ok(TrackerDesign {
        state_gain: -k.to_owned(),
        reference_state_gain: state_feedforward + k,
        reference_input_gain: input_feedforward,
        input_inverse: surface.gb_inverse().to_owned(),
        sliding_eigenvalues: eigenvalues(nominal.as_ref())?,
        surface: TrackerSurface::Integral(surface.clone()),
        term,
        sample_period: options.sample_period,
    })
}

impl TrackerDesign {
    /// The run-time tracker (N states, M inputs, R reference channels; usually inferred).
    ///
    /// # Errors
    /// `Design(DimensionMismatch)` when N, M or R are not the design's; for an integral
    /// surface the errors of [`IntegralSurfaceDesign::surface`].
    pub fn controller<const N: usize, const M: usize, const R: usize>(
        &self,
    ) -> Result<SlidingModeTracker<N, M, R>, ControlError> {
        let surface = match &self.surface {
            TrackerSurface::Linear(c) => RuntimeSurface::Linear(c.tracking_surface()?),
            TrackerSurface::Integral(i) => RuntimeSurface::Integral(i.surface(self.sample_period)?),
        };
        Ok(SlidingModeTracker {
            state_gain: to_static("F_x", self.state_gain.as_ref())?,
            reference_state_gain: to_static("F_ref", self.reference_state_gain.as_ref())?,
            reference_input_gain: to_static("F_r", self.reference_input_gain.as_ref())?,
            input_inverse: to_static("(C B)⁻¹", self.input_inverse.as_ref())?,
            surface,
            term: self.term,
            sample_period: self.sample_period,
            last_s: SVector::zeros(),
            last_base: SVector::zeros(),
            last_gain: 0.0,
        })
    }

    /// The gain k(x) of the design.
    pub fn switching_gain(&self) -> SwitchingGain {
        self.term.gain
    }
    /// The error dynamics' eigenvalues (linear: the n − m sliding poles; integral: the n
    /// poles of `A − B K`).
    pub fn sliding_eigenvalues(&self) -> &[Complex64] {
        &self.sliding_eigenvalues
    }
    /// The reaching-time bound from `S(0) = s0`, as for the regulator; zero on the integral
    /// surface.
    pub fn reaching_time_bound(&self, s0: &[f64]) -> f64 {
        match self.surface {
            TrackerSurface::Linear(_) => reaching_time_bound(&self.term, s0),
            TrackerSurface::Integral(_) => 0.0,
        }
    }
    /// The sample period.
    pub fn sample_period(&self) -> f64 {
        self.sample_period
    }
}

/// The tracker's run-time surface.
#[derive(Debug, Clone, Copy, PartialEq)]
enum RuntimeSurface<const M: usize, const N: usize> {
    Linear(TrackingSurface<M, N>),
    Integral(IntegralSurface<M, N>),
}

/// The sliding-mode tracker on fixed-size matrices. Allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingModeTracker<const N: usize, const M: usize, const R: usize> {
    state_gain: SMatrix<f64, M, N>,
    reference_state_gain: SMatrix<f64, M, N>,
    reference_input_gain: SMatrix<f64, M, R>,
    input_inverse: SMatrix<f64, M, M>,
    surface: RuntimeSurface<M, N>,
    term: SwitchingTerm,
    sample_period: f64,
    last_s: SVector<f64, M>,
    last_base: SVector<f64, M>,
    last_gain: f64,
}

impl<const N: usize, const M: usize, const R: usize> SlidingModeTracker<N, M, R> {
    /// The control for the plant state x, reference state `x_ref` and reference r.
    #[inline]
    pub fn control(
        &mut self,
        x: &SVector<f64, N>,
        x_ref: &SVector<f64, N>,
        r: &SVector<f64, R>,
    ) -> SVector<f64, M> {
        let base =
            self.state_gain * x + self.reference_state_gain * x_ref + self.reference_input_gain * r;
        let s = match &mut self.surface {
            RuntimeSurface::Linear(surface) => surface.value(x_ref, x),
            RuntimeSurface::Integral(surface) => -surface.update(x, &base),
        };
        let (nu, gain) = self.term.evaluate(&s, x.norm());
        self.last_s = s;
        self.last_base = base;
        self.last_gain = gain;
        base + self.input_inverse * nu
    }

    /// S at the last sample.
    pub fn last_sliding_variable(&self) -> SVector<f64, M> {
        self.last_s
    }
    /// The equivalent or nominal control at the last sample.
    pub fn last_equivalent_control(&self) -> SVector<f64, M> {
        self.last_base
    }
    /// The switching gain at the last sample.
    pub fn last_gain(&self) -> f64 {
        self.last_gain
    }
}

/// Reads `x_ref` from the loop's model state, r from its reference and x from its measured
/// output.
impl<const N: usize, const M: usize, const R: usize> Controller for SlidingModeTracker<N, M, R> {
    type Measurement = LoopMeasurement<N, N, R>;
    type Output = SVector<f64, M>;

    fn sample_period(&self) -> f64 {
        self.sample_period
    }

    #[inline]
    fn update(&mut self, measurement: &Self::Measurement) -> Self::Output {
        self.control(
            &measurement.measured_output,
            &measurement.model_state,
            &measurement.reference,
        )
    }

    fn reset(&mut self) {
        if let RuntimeSurface::Integral(surface) = &mut self.surface {
            surface.reset();
        }
        self.last_s = SVector::zeros();
        self.last_base = SVector::zeros();
        self.last_gain = 0.0;
    }

    /// `S1 … Sm`, `ueq1 … ueqm` (`u01 …` on an integral surface), then `k`.
    fn diagnostic_names(&self) -> Vec<String> {
        let base = match self.surface {
            RuntimeSurface::Linear(_) => "ueq",
            RuntimeSurface::Integral(_) => "u0",
        };
        diagnostic_names(M, base)
    }

    fn diagnostics(&self, out: &mut [f64]) {
        write_diagnostics(out, &self.last_s, &self.last_base, self.last_gain);
    }
}
