//! The quadratic-minimisation switching surface of a linearised cart-pole (Q = I).
//!
//! Cart mass M = 1 kg, point mass m = 0.1 kg at the end of a massless pole of length
//! l = 0.5 m, g = 9.81 m/s², state [x, ẋ, θ, θ̇] (θ from upright), input the force on the
//! cart. Linearised about the upright equilibrium:
//!
//! ```text
//! ẍ = F / M − (m g / M) θ,   θ̈ = ((M + m) g / (M l)) θ − F / (M l).
//! ```
//!
//! Run with `cargo run --release -p vs-design --example lq_surface`; the last line is JSON.
#![allow(clippy::print_stdout)]

use faer::Mat;
use vs_design::quadratic_surface::{
    QuadraticSurface, QuadraticSurfaceOptions, design_quadratic_surface,
};
use vs_design::{DesignError, dense::from_rows};

/// The cart-pole's (A, B) with the weight Q = I, and the designed surface.
pub struct LqSurfaceExample {
    /// A (4×4).
    pub a: Mat<f64>,
    /// B (4×1).
    pub b: Mat<f64>,
    /// Q (4×4).
    pub q: Mat<f64>,
    /// The design.
    pub surface: QuadraticSurface,
}

/// Builds the plant and designs the surface.
pub fn lq_surface_example() -> Result<LqSurfaceExample, DesignError> {
    let (cart, bob, length, gravity) = (1.0_f64, 0.1_f64, 0.5_f64, 9.81_f64);
    let a = from_rows(
        "A",
        &[
            &[0.0, 1.0, 0.0, 0.0],
            &[0.0, 0.0, -bob * gravity / cart, 0.0],
            &[0.0, 0.0, 0.0, 1.0],
            &[0.0, 0.0, (cart + bob) * gravity / (cart * length), 0.0],
        ],
    )?;
    let b = from_rows(
        "B",
        &[&[0.0], &[1.0 / cart], &[0.0], &[-1.0 / (cart * length)]],
    )?;
    let q = Mat::<f64>::identity(4, 4);
    let surface = design_quadratic_surface(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        &QuadraticSurfaceOptions::default(),
    )?;
    Ok(LqSurfaceExample { a, b, q, surface })
}

fn rows(m: faer::MatRef<'_, f64>) -> String {
    let rows: Vec<String> = (0..m.nrows())
        .map(|i| {
            let row: Vec<String> = (0..m.ncols()).map(|j| format!("{}", m[(i, j)])).collect();
            format!("[{}]", row.join(", "))
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

#[allow(dead_code)]
fn main() -> Result<(), DesignError> {
    let ex = lq_surface_example()?;
    let s = &ex.surface;
    println!("switching matrix C = {}", rows(s.c()));
    for l in s.sliding_eigenvalues() {
        println!("sliding eigenvalue {:+.6} {:+.6}i", l.re, l.im);
    }
    let care = s.reduced_lqr().care();
    println!(
        "reduced CARE: relative residual {:.3e}, condition estimate {:.3e}, {} Newton steps",
        care.relative_residual(),
        care.condition_estimate(),
        care.refinement_steps()
    );
    let list = |f: fn(&vs_design::Complex64) -> f64| {
        let v: Vec<String> = s
            .sliding_eigenvalues()
            .iter()
            .map(|l| format!("{}", f(l)))
            .collect();
        format!("[{}]", v.join(", "))
    };
    println!(
        "{{\"a\": {}, \"b\": {}, \"q\": {}, \"switching_matrix\": {}, \"sliding_eigenvalues_re\": {}, \"sliding_eigenvalues_im\": {}, \"care_relative_residual\": {}}}",
        rows(ex.a.as_ref()),
        rows(ex.b.as_ref()),
        rows(ex.q.as_ref()),
        rows(s.c()),
        list(|l| l.re),
        list(|l| l.im),
        care.relative_residual()
    );
    Ok(())
}
