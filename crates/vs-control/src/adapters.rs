//! Closures as controllers: a sampled law written inline, without a type and a
//! [`Controller`] impl, for trying a law on a plant or for tests.
//!
//! [`FnController`] calls `law(&measurement)` at every sample; [`FnControllerWithDiagnostics`]
//! also lets the law write named internal signals (a sliding variable S) into a slice, which
//! the loop records in its trace like any controller's diagnostics.
//!
//! They live beside the [`Controller`] trait; vs-sim re-exports them as `vs_sim::adapters`,
//! where a closure law is usually wanted.
//!
//! A closure keeps its captured state across runs: [`Controller::reset`] (called at the
//! start of every run) clears the diagnostics but cannot rewind what the closure captured,
//! so a law with memory (an integral, a previous sample) is better written as a type.

use core::fmt;

use crate::{ControlError, Controller, LoopMeasurement};
use nalgebra::SVector;

/// Checks a controller's sample period.
fn check_period(period: f64) -> Result<f64, ControlError> {
    if period.is_finite() && period > 0.0 {
        Ok(period)
    } else {
        Err(ControlError::InvalidParameter {
            name: "controller period",
            value: period,
            requirement: "finite and positive",
        })
    }
}

/// A controller `v = law(measurement)` sampled every `period` seconds.
///
/// The dimensions come from the closure: `NM` model states, `P` measured outputs and `R`
/// references from its argument, `M` commands from its result.
///
/// ```
/// use vs_control::adapters::FnController;
/// use vs_control::nalgebra::SVector;
/// use vs_control::{Controller, LoopMeasurement};
///
/// let mut relay = FnController::new(0.01, |m: &LoopMeasurement<0, 2, 0>| {
///     SVector::<f64, 1>::new(-(m.measured_output[0] + m.measured_output[1]).signum())
/// })?;
/// let m = LoopMeasurement {
///     time: 0.0,
///     reference: SVector::zeros(),
///     model_state: SVector::zeros(),
///     measured_output: SVector::<f64, 2>::new(1.0, -3.0),
/// };
/// assert_eq!(relay.update(&m)[0], 1.0);
/// # Ok::<(), vs_control::ControlError>(())
/// ```
#[derive(Clone)]
pub struct FnController<F, const NM: usize, const P: usize, const R: usize, const M: usize> {
    period: f64,
    law: F,
}

impl<F, const NM: usize, const P: usize, const R: usize, const M: usize>
    FnController<F, NM, P, R, M>
where
    F: FnMut(&LoopMeasurement<NM, P, R>) -> SVector<f64, M>,
{
    /// The law `law` sampled every `period` seconds.
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `controller period` when `period` is not finite
    /// and positive.
    pub fn new(period: f64, law: F) -> Result<Self, ControlError> {
        Ok(Self {
            period: check_period(period)?,
            law,
        })
    }
}

impl<F, const NM: usize, const P: usize, const R: usize, const M: usize> Controller
    for FnController<F, NM, P, R, M>
where
    F: FnMut(&LoopMeasurement<NM, P, R>) -> SVector<f64, M>,
{
    type Measurement = LoopMeasurement<NM, P, R>;
    type Output = SVector<f64, M>;
    fn sample_period(&self) -> f64 {
        self.period
    }
    #[inline]
    fn update(&mut self, measurement: &Self::Measurement) -> Self::Output {
        (self.law)(measurement)
    }
    fn reset(&mut self) {}
}

impl<F, const NM: usize, const P: usize, const R: usize, const M: usize> fmt::Debug
    for FnController<F, NM, P, R, M>
{
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FnController")
            .field("period", &self.period)
            .finish_non_exhaustive()
    }
}

/// A controller `v = law(measurement, diagnostics)` sampled every `period` seconds, whose
/// law also writes one value per diagnostic name (a sliding variable S) into the slice it
/// is given; the loop records them under those names.
///
/// ```
/// use vs_control::adapters::FnControllerWithDiagnostics;
/// use vs_control::nalgebra::SVector;
/// use vs_control::{Controller, LoopMeasurement};
///
/// let mut relay = FnControllerWithDiagnostics::new(0.01, ["S"], |m: &LoopMeasurement<0, 2, 0>, out: &mut [f64]| {
///     let s = m.measured_output[0] + m.measured_output[1];
///     if let Some(slot) = out.first_mut() {
///         *slot = s;
///     }
///     SVector::<f64, 1>::new(-s.signum())
/// })?;
/// # let m = LoopMeasurement { time: 0.0, reference: SVector::zeros(), model_state: SVector::zeros(), measured_output: SVector::<f64, 2>::new(1.0, -3.0) };
/// relay.update(&m);
/// let mut s = [0.0];
/// relay.diagnostics(&mut s);
/// assert_eq!((relay.diagnostic_names(), s), (vec!["S".to_owned()], [-2.0]));
/// # Ok::<(), vs_control::ControlError>(())
/// ```
#[derive(Clone)]
pub struct FnControllerWithDiagnostics<
    F,
    const NM: usize,
    const P: usize,
    const R: usize,
    const M: usize,
> {
    period: f64,
    law: F,
    names: Vec<String>,
    /// The diagnostics of the last update, one per name.
    values: Vec<f64>,
}

impl<F, const NM: usize, const P: usize, const R: usize, const M: usize>
    FnControllerWithDiagnostics<F, NM, P, R, M>
where
    F: FnMut(&LoopMeasurement<NM, P, R>, &mut [f64]) -> SVector<f64, M>,
{
    /// The law `law` sampled every `period` seconds, with the diagnostics `names` (the slice
    /// the law is given has one entry per name, zero before it writes).
    ///
    /// # Errors
    /// [`ControlError::InvalidParameter`] named `controller period` when `period` is not finite
    /// and positive.
    pub fn new<I>(period: f64, names: I, law: F) -> Result<Self, ControlError>
    where
        I: IntoIterator,
        I::Item: Into<String>,
    {
        let names: Vec<String> = names.into_iter().map(Into::into).collect();
        Ok(Self {
            period: check_period(period)?,
            law,
            values: vec![0.0; names.len()],
            names,
        })
    }
}

impl<F, const NM: usize, const P: usize, const R: usize, const M: usize> Controller
    for FnControllerWithDiagnostics<F, NM, P, R, M>
where
    F: FnMut(&LoopMeasurement<NM, P, R>, &mut [f64]) -> SVector<f64, M>,
{
    type Measurement = LoopMeasurement<NM, P, R>;
    type Output = SVector<f64, M>;
    fn sample_period(&self) -> f64 {
        self.period
    }
    #[inline]
    fn update(&mut self, measurement: &Self::Measurement) -> Self::Output {
        (self.law)(measurement, &mut self.values)
    }
    fn reset(&mut self) {
        self.values.fill(0.0);
    }
    fn diagnostic_names(&self) -> Vec<String> {
        self.names.clone()
    }
    fn diagnostics(&self, out: &mut [f64]) {
        for (slot, value) in out.iter_mut().zip(&self.values) {
            *slot = *value;
        }
    }
}

impl<F, const NM: usize, const P: usize, const R: usize, const M: usize> fmt::Debug
    for FnControllerWithDiagnostics<F, NM, P, R, M>
{
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FnControllerWithDiagnostics")
            .field("period", &self.period)
            .field("names", &self.names)
            .finish_non_exhaustive()
    }
}
