//! The `lq_surface` example, run as a test: properties that follow from the theory, each
//! checked by an independent computation.

#[allow(dead_code, unreachable_pub)]
#[path = "../../examples/lq_surface.rs"]
mod example;

use crate::support::independent_eigenvalues;
use nalgebra::DMatrix;
use vs_design::dense::relative_spectrum_distance;
use vs_design::sliding::sliding_mode_analysis;

/// The cost `y1₀ᵀ P y1₀` of the reduced motion `ẏ1 = (A11 − A12 K) y1` with weight
/// `[I; −K]ᵀ Q_y [I; −K]`, from the Lyapunov equation solved by Kronecker vectorisation
/// (nalgebra's LU; independent of the crate's solvers).
fn sliding_cost(a_cl: &DMatrix<f64>, w: &DMatrix<f64>, y0: &[f64]) -> f64 {
    let k = a_cl.nrows();
    let id = DMatrix::<f64>::identity(k, k);
    let op = a_cl.transpose().kronecker(&id) + id.kronecker(&a_cl.transpose());
    let rhs = DMatrix::from_iterator(k * k, 1, (-w).iter().copied());
    let p = op.lu().solve(&rhs).unwrap();
    let p = DMatrix::from_column_slice(k, k, p.as_slice());
    let y = DMatrix::from_column_slice(k, 1, y0);
    (y.transpose() * p * y)[(0, 0)]
}

#[test]
fn the_cart_pole_surface_is_optimal_and_stable() {
    let ex = example::lq_surface_example().unwrap();
    let s = &ex.surface;
    // Sliding eigenvalues: stable, those of the reduced LQ loop, and those of C on (A, B)
    // recomputed here with nalgebra.
    assert_eq!(s.sliding_eigenvalues().len(), 3);
    assert!(s.sliding_eigenvalues().iter().all(|l| l.re < 0.0));
    assert!(s.check_distance() < 1e-10);
    let analysis = sliding_mode_analysis(ex.a.as_ref(), ex.b.as_ref(), s.c()).unwrap();
    let rf = s.regular_form();
    let reduced = rf.a11() - rf.a12() * s.k();
    let ind = independent_eigenvalues(reduced.as_ref());
    assert!(relative_spectrum_distance(&ind, analysis.sliding_eigenvalues()) < 1e-10);
    // C B is nonzero (a sliding mode exists) and the CARE is solved to rounding.
    assert!((s.c() * ex.b.as_ref())[(0, 0)].abs() > 1e-3);
    assert!(s.reduced_lqr().relative_residual() < 1e-14);
    // Optimality: any perturbation of K raises the cost of the sliding motion from every
    // initial reduced state (the LQ solution minimises it for all y1₀).
    let m_inv = rf.inverse_transform();
    let qy = m_inv.transpose() * ex.q.as_ref() * m_inv;
    let qy = DMatrix::from_fn(4, 4, |i, j| qy[(i, j)]);
    let a11 = DMatrix::from_fn(3, 3, |i, j| rf.a11()[(i, j)]);
    let a12 = DMatrix::from_fn(3, 1, |i, j| rf.a12()[(i, j)]);
    let cost = |k: &DMatrix<f64>, y0: &[f64]| {
        let mut t = DMatrix::<f64>::zeros(4, 3);
        t.view_mut((0, 0), (3, 3))
            .copy_from(&DMatrix::identity(3, 3));
        t.view_mut((3, 0), (1, 3)).copy_from(&(-k));
        let w = t.transpose() * &qy * &t;
        sliding_cost(&(&a11 - &a12 * k), &w, y0)
    };
    let k0 = DMatrix::from_fn(1, 3, |i, j| s.k()[(i, j)]);
    for y0 in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.3, -0.2, 1.0]] {
        let best = cost(&k0, &y0);
        // The optimal cost is y1₀ᵀ P y1₀ with P the reduced CARE solution.
        let p = s.reduced_lqr().x();
        let direct: f64 = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| y0[i] * p[(i, j)] * y0[j])
            .sum();
        assert!(
            (best - direct).abs() <= 1e-9 * direct.abs(),
            "{best} vs {direct}"
        );
        for j in 0..3 {
            for delta in [1e-2, -1e-2] {
                let mut k = k0.clone();
                k[(0, j)] += delta * k0.norm().max(1.0);
                assert!(
                    cost(&k, &y0) > best,
                    "perturbing K[{j}] by {delta} lowered the cost"
                );
            }
        }
    }
}
