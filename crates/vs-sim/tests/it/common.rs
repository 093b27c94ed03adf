//! Small plants and controllers shared by the tests.

use nalgebra::SVector;
use vs_control::sliding_mode::SwitchingFunction;
use vs_control::{Controller, LoopMeasurement};
use vs_design::StateSpace;
use vs_design::dense::from_rows;
use vs_plant::block::LinearSystem;
use vs_sim::closed_loop::ClosedLoop;
use vs_sim::elements::Passthrough;
use vs_sim::propagator::{ExactZoh, NoBlock};

/// An LTI model from rows, with C = I.
pub(crate) fn linear<const N: usize, const M: usize>(
    a: &[&[f64]],
    b: &[&[f64]],
) -> LinearSystem<N, M, N> {
    let sys =
        StateSpace::from_pair(from_rows("A", a).unwrap(), from_rows("B", b).unwrap()).unwrap();
    LinearSystem::from_state_space(&sys).unwrap()
}

/// The double integrator `ẋ1 = x2`, `ẋ2 = u`, full state measured.
pub(crate) fn double_integrator() -> LinearSystem<2, 1, 2> {
    linear(&[&[0.0, 1.0], &[0.0, 0.0]], &[&[0.0], &[1.0]])
}

/// `u = −k sign(s)`, `s = c x1 + x2`, on the measured state of a double integrator.
pub(crate) struct SignLaw {
    pub(crate) c: f64,
    pub(crate) k: f64,
    pub(crate) period: f64,
    pub(crate) s: f64,
}

impl Controller for SignLaw {
    type Measurement = LoopMeasurement<0, 2, 0>;
    type Output = SVector<f64, 1>;
    fn sample_period(&self) -> f64 {
        self.period
    }
    fn update(&mut self, m: &Self::Measurement) -> Self::Output {
        self.s = self.c * m.measured_output[0] + m.measured_output[1];
        SVector::<f64, 1>::new(-self.k * SwitchingFunction::Sign.apply(self.s))
    }
    fn reset(&mut self) {
        self.s = 0.0;
    }
    fn diagnostic_names(&self) -> Vec<String> {
        vec!["S".to_owned()]
    }
    fn diagnostics(&self, out: &mut [f64]) {
        out[0] = self.s;
    }
}

/// The double integrator from x = (1, 0), discretised exactly at `h`, under the unit sign law
/// (c = k = 1) sampled every `period`: the loop the run-error, stepping and allocation tests
/// share.
pub(crate) type UnitSignLoop =
    ClosedLoop<ExactZoh<2, 1, 2>, NoBlock, Passthrough, Passthrough, SignLaw, 2, 0, 0>;

/// Builds [`UnitSignLoop`].
pub(crate) fn unit_sign_loop(h: f64, period: f64) -> UnitSignLoop {
    ClosedLoop {
        plant: ExactZoh::new("plant", &double_integrator(), h).unwrap(),
        plant_initial: SVector::<f64, 2>::new(1.0, 0.0),
        model: NoBlock::new(h).unwrap(),
        model_initial: SVector::zeros(),
        reference: [],
        disturbances: Vec::new(),
        actuator: Passthrough,
        sensor: Passthrough,
        controller: unit_sign_law(period),
    }
}

/// The unit sign law (c = k = 1) sampled every `period`.
pub(crate) fn unit_sign_law(period: f64) -> SignLaw {
    SignLaw {
        c: 1.0,
        k: 1.0,
        period,
        s: 0.0,
    }
}
