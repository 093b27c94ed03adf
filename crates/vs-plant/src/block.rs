//! The run-time interface between plant models, nonlinear elements and the simulator.
//!
//! - [`ContinuousBlock`]: `ẋ = f(t, x, u)`, `y = h(t, x, u)` on const-generic nalgebra
//!   vectors, no allocation per call.
//! - [`LinearBlock`]: an LTI block that also exposes (A, B, C, D), so the simulator can
//!   discretise it exactly; [`LinearSystem`] is the standard one, built from a validated
//!   [`StateSpace`].
//! - [`ScalarElement`]: a scalar nonlinear element sampled at the integration rate; elements
//!   with memory expose their state through [`ElementState`] so it can be reset, copied and
//!   inspected; [`ScalarElement::then`] chains two of them ([`Chain`]).
//! - [`ElementBank`]: `K` element channels stepped together, from [`Passthrough`], a single
//!   element, an array or a tuple of elements ([`bank`]).
//! - [`FnBlock`]: a [`ContinuousBlock`] from a pair of closures ([`fn_block`]).

pub mod bank;
pub mod fn_block;

pub use bank::{Chain, ElementBank, Passthrough};
pub use fn_block::{FnBlock, StateOutputMap};

use nalgebra::{SMatrix, SVector};
use vs_design::StateSpace;
use vs_design::dense::to_static;

use crate::PlantError;

/// A continuous-time block with `N` states, `M` inputs and `P` outputs.
pub trait ContinuousBlock<const N: usize, const M: usize, const P: usize> {
    /// The state derivative `f(t, x, u)`.
    fn derivative(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N>;
    /// The output `h(t, x, u)`.
    fn output(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, P>;
}

/// A linear time-invariant block: `f = A x + B u`, `h = C x + D u`.
pub trait LinearBlock<const N: usize, const M: usize, const P: usize>:
    ContinuousBlock<N, M, P>
{
    /// The state matrix A.
    fn a(&self) -> &SMatrix<f64, N, N>;
    /// The input matrix B.
    fn b(&self) -> &SMatrix<f64, N, M>;
    /// The output matrix C.
    fn c(&self) -> &SMatrix<f64, P, N>;
    /// The feedthrough matrix D.
    fn d(&self) -> &SMatrix<f64, P, M>;
}

/// An LTI model on fixed-size matrices, for the run-time loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearSystem<const N: usize, const M: usize, const P: usize> {
    a: SMatrix<f64, N, N>,
    b: SMatrix<f64, N, M>,
    c: SMatrix<f64, P, N>,
    d: SMatrix<f64, P, M>,
}

impl<const N: usize, const M: usize, const P: usize> LinearSystem<N, M, P> {
    /// Converts a validated [`StateSpace`] into fixed-size matrices.
    ///
    /// # Errors
    /// [`PlantError::Design`] with a dimension mismatch when the model's sizes differ from
    /// `N`, `M`, `P`.
    pub fn from_state_space(sys: &StateSpace) -> Result<Self, PlantError> {
        Ok(Self {
            a: to_static("A", sys.a())?,
            b: to_static("B", sys.b())?,
            c: to_static("C", sys.c())?,
            d: to_static("D", sys.d())?,
        })
    }

    /// The model back as a validated [`StateSpace`].
    ///
    /// # Errors
    /// [`PlantError::Design`] if an entry is non-finite (impossible for a value built by
    /// [`LinearSystem::from_state_space`]).
    pub fn to_state_space(&self) -> Result<StateSpace, PlantError> {
        use vs_design::dense::from_static;
        Ok(StateSpace::new(
            from_static(&self.a),
            from_static(&self.b),
            from_static(&self.c),
            from_static(&self.d),
        )?)
    }
}

impl<const N: usize, const M: usize, const P: usize> ContinuousBlock<N, M, P>
    for LinearSystem<N, M, P>
{
    #[inline]
    fn derivative(&self, _t: f64, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        self.a * x + self.b * u
    }
    #[inline]
    fn output(&self, _t: f64, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, P> {
        self.c * x + self.d * u
    }
}

impl<const N: usize, const M: usize, const P: usize> LinearBlock<N, M, P>
    for LinearSystem<N, M, P>
{
    fn a(&self) -> &SMatrix<f64, N, N> {
        &self.a
    }
    fn b(&self) -> &SMatrix<f64, N, M> {
        &self.b
    }
    fn c(&self) -> &SMatrix<f64, P, N> {
        &self.c
    }
    fn d(&self) -> &SMatrix<f64, P, M> {
        &self.d
    }
}

/// A scalar element `u = F(v)` stepped once per integration step with the current input.
///
/// Memoryless elements ignore their (empty) state; elements with memory update it. Stepping
/// allocates nothing.
pub trait ScalarElement {
    /// Applies the input `v` at this sample and returns the output.
    fn step(&mut self, v: f64) -> f64;
    /// The output at the current state without moving (the last output for elements with
    /// memory, `F(v)` of the last input for memoryless ones).
    fn current_output(&self) -> f64;
    /// Returns the element to its initial state.
    fn reset(&mut self);

    /// This element followed by `next` on the same channel: `next(self(v))`.
    ///
    /// ```
    /// use vs_plant::block::ScalarElement;
    /// use vs_plant::nonlinear::{Backlash, Saturation};
    /// // Saturation at ±1, then a backlash of half-width 0.1.
    /// let mut actuator = Saturation::new(-1.0, 1.0)?.then(Backlash::new(0.1, 1.0, 0.0, 0.0)?);
    /// assert_eq!(actuator.step(5.0), 0.9);
    /// # Ok::<(), vs_plant::PlantError>(())
    /// ```
    fn then<B: ScalarElement>(self, next: B) -> Chain<Self, B>
    where
        Self: Sized,
    {
        Chain::new(self, next)
    }
}

/// Explicit access to the memory of an element, so it can be copied, inspected and restored.
pub trait ElementState: ScalarElement {
    /// The element's state (last input and output for the play operator and the hysteresis).
    type State: Copy + core::fmt::Debug + PartialEq;
    /// The current state.
    fn state(&self) -> Self::State;
    /// Restores a state previously read by [`ElementState::state`] or built by the user.
    ///
    /// # Errors
    /// [`PlantError::InvalidParameter`] when the state is not admissible for this element
    /// (e.g. an output outside the hysteresis loop at that input).
    fn set_state(&mut self, state: Self::State) -> Result<(), PlantError>;
}

#[cfg(test)]
mod tests {
    use super::*;
    use vs_design::dense::from_rows;

    #[test]
    fn linear_system_matches_state_space() {
        let sys = StateSpace::new(
            from_rows("A", &[&[0.0, 1.0], &[-2.0, -3.0]]).unwrap(),
            from_rows("B", &[&[0.0], &[1.0]]).unwrap(),
            from_rows("C", &[&[1.0, 0.0]]).unwrap(),
            from_rows("D", &[&[0.0]]).unwrap(),
        )
        .unwrap();
        let lin = LinearSystem::<2, 1, 1>::from_state_space(&sys).unwrap();
        let x = SVector::<f64, 2>::new(1.0, 2.0);
        let u = SVector::<f64, 1>::new(3.0);
        let dx = lin.derivative(0.0, &x, &u);
        assert_eq!(dx, SVector::<f64, 2>::new(2.0, -2.0 - 6.0 + 3.0));
        assert_eq!(lin.output(0.0, &x, &u)[0], 1.0);
        assert_eq!(lin.to_state_space().unwrap(), sys);
        assert!(matches!(
            LinearSystem::<3, 1, 1>::from_state_space(&sys),
            Err(PlantError::Design(
                vs_design::DesignError::DimensionMismatch { what: "A", .. }
            ))
        ));
    }
}
