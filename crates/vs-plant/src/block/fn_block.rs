//! A continuous block from two closures: the state derivative `f(t, x, u)` and the output
//! `h(t, x, u)` of `ẋ = f(t, x, u)`, `y = h(t, x, u)`, for a plant of one's own without a
//! new type and trait impl. The dimensions `N`, `M`, `P` come from the closures' argument
//! and return types (or from the loop the block is put in).

use core::fmt;

use nalgebra::SVector;

use super::ContinuousBlock;

/// The output map of [`FnBlock::state_output`]: `y = x`.
pub type StateOutputMap<const N: usize, const M: usize> =
    fn(f64, &SVector<f64, N>, &SVector<f64, M>) -> SVector<f64, N>;

/// `y = x`, the output map of a fully measured block.
fn state_as_output<const N: usize, const M: usize>(
    _t: f64,
    x: &SVector<f64, N>,
    _u: &SVector<f64, M>,
) -> SVector<f64, N> {
    *x
}

/// A [`ContinuousBlock`] whose derivative and output are closures. Evaluating it calls
/// them and nothing else; it allocates nothing unless they do.
///
/// ```
/// use nalgebra::SVector;
/// use vs_plant::block::{ContinuousBlock, FnBlock};
///
/// // A pendulum θ̈ = −sin θ + u, measured angle.
/// let pendulum = FnBlock::new(
///     |_t, x: &SVector<f64, 2>, u: &SVector<f64, 1>| SVector::<f64, 2>::new(x[1], -x[0].sin() + u[0]),
///     |_t, x: &SVector<f64, 2>, _u: &SVector<f64, 1>| SVector::<f64, 1>::new(x[0]),
/// );
/// let x = SVector::<f64, 2>::new(0.0, 1.0);
/// assert_eq!(pendulum.derivative(0.0, &x, &SVector::<f64, 1>::new(2.0)), SVector::<f64, 2>::new(1.0, 2.0));
/// ```
#[derive(Clone, Copy)]
pub struct FnBlock<F, H, const N: usize, const M: usize, const P: usize> {
    derivative: F,
    output: H,
}

impl<F, H, const N: usize, const M: usize, const P: usize> FnBlock<F, H, N, M, P>
where
    F: Fn(f64, &SVector<f64, N>, &SVector<f64, M>) -> SVector<f64, N>,
    H: Fn(f64, &SVector<f64, N>, &SVector<f64, M>) -> SVector<f64, P>,
{
    /// The block `ẋ = derivative(t, x, u)`, `y = output(t, x, u)`.
    pub fn new(derivative: F, output: H) -> Self {
        Self { derivative, output }
    }
}

impl<F, const N: usize, const M: usize> FnBlock<F, StateOutputMap<N, M>, N, M, N>
where
    F: Fn(f64, &SVector<f64, N>, &SVector<f64, M>) -> SVector<f64, N>,
{
    /// The block `ẋ = derivative(t, x, u)` whose output is its whole state, `y = x`.
    pub fn state_output(derivative: F) -> Self {
        Self {
            derivative,
            output: state_as_output::<N, M>,
        }
    }
}

impl<F, H, const N: usize, const M: usize, const P: usize> ContinuousBlock<N, M, P>
    for FnBlock<F, H, N, M, P>
where
    F: Fn(f64, &SVector<f64, N>, &SVector<f64, M>) -> SVector<f64, N>,
    H: Fn(f64, &SVector<f64, N>, &SVector<f64, M>) -> SVector<f64, P>,
{
    #[inline]
    fn derivative(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        (self.derivative)(t, x, u)
    }
    #[inline]
    fn output(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, P> {
        (self.output)(t, x, u)
    }
}

impl<F, H, const N: usize, const M: usize, const P: usize> fmt::Debug for FnBlock<F, H, N, M, P> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FnBlock")
            .field("states", &N)
            .field("inputs", &M)
            .field("outputs", &P)
            .finish_non_exhaustive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closures_are_called_with_time_state_and_input() {
        let block = FnBlock::new(
            |t, x: &SVector<f64, 1>, u: &SVector<f64, 1>| SVector::<f64, 1>::new(t * x[0] + u[0]),
            |t, x: &SVector<f64, 1>, u: &SVector<f64, 1>| SVector::<f64, 2>::new(x[0], t - u[0]),
        );
        let (x, u) = (SVector::<f64, 1>::new(3.0), SVector::<f64, 1>::new(0.5));
        assert_eq!(block.derivative(2.0, &x, &u)[0], 6.5);
        assert_eq!(block.output(2.0, &x, &u), SVector::<f64, 2>::new(3.0, 1.5));
        let full = FnBlock::state_output(|_t, x: &SVector<f64, 2>, _u: &SVector<f64, 1>| -x);
        let x = SVector::<f64, 2>::new(1.0, -2.0);
        assert_eq!(full.output(0.0, &x, &u), x);
        assert_eq!(full.derivative(0.0, &x, &u), -x);
        assert_eq!(
            format!("{full:?}"),
            "FnBlock { states: 2, inputs: 1, outputs: 2, .. }"
        );
    }
}
