//! A classical fixed-step RK4 for the tests (the simulator crate sits above this one).

use nalgebra::SVector;
use vs_plant::block::ContinuousBlock;

/// Integrates `block` from `x0` under the constant input `u` for `n_steps` steps of `h`,
/// calling `visit(t, x)` after every step.
pub(crate) fn rk4<B, const N: usize, const M: usize, const P: usize>(
    block: &B,
    x0: SVector<f64, N>,
    u: SVector<f64, M>,
    h: f64,
    n_steps: usize,
    mut visit: impl FnMut(f64, &SVector<f64, N>),
) -> SVector<f64, N>
where
    B: ContinuousBlock<N, M, P>,
{
    let mut x = x0;
    for k in 0..n_steps {
        let t = k as f64 * h;
        let k1 = block.derivative(t, &x, &u);
        let k2 = block.derivative(t + 0.5 * h, &(x + 0.5 * h * k1), &u);
        let k3 = block.derivative(t + 0.5 * h, &(x + 0.5 * h * k2), &u);
        let k4 = block.derivative(t + h, &(x + h * k3), &u);
        x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        visit(t + h, &x);
    }
    x
}
