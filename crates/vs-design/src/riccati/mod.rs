//! The continuous-time algebraic Riccati equation (CARE)
//!
//! ```text
//! Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0,
//! ```
//!
//! its stabilising solution X (the one for which `A − B R⁻¹ Bᵀ X` is stable), and the
//! linear-quadratic regulator built on it.
//!
//! The solver first runs the structure-preserving doubling algorithm (Chu, Fan and Lin,
//! Linear Algebra Appl. 396, 2005) on the scaled equation, n×n steps that converge
//! quadratically, and keeps its X only if it passes the checks below (derivation and
//! acceptance rules in `docs/derivations/riccati-doubling.md`); otherwise, and for every
//! refusal, it is Laub's Schur method (IEEE TAC 24(6), 1979): the stable invariant subspace
//! `[U1; U2]` of the Hamiltonian `H = [A −G; −Q −Aᵀ]`, `G = B R⁻¹ Bᵀ`, gives `X = U2 U1⁻¹`.
//! Here the subspace comes from an ordered complex Schur form (`schur`), after an exact
//! symplectic balancing and a norm scaling of the equation (`balance`), and the solution is
//! then refined by Newton steps in the manner of Kleinman (IEEE TAC 13(1), 1968), each a
//! Lyapunov equation solved by Bartels and Stewart's method (`lyapunov`), kept only when they
//! lower the residual (`refine`).
//!
//! Each solution carries its relative residual
//! `‖AᵀX + XA − XGX + Q‖_F / (‖AᵀX‖_F + ‖XA‖_F + ‖XGX‖_F + ‖Q‖_F)` and an estimate of its
//! condition number (Kenney and Hewer, "The sensitivity of the algebraic and differential
//! Riccati equations", SIAM J. Control Optim. 28(1), 1990; Byers, "Numerical condition of the
//! algebraic Riccati equation", Contemp. Math. 47, 1985).
//!
//! No stabilising solution exists, and the solver refuses, when (A, B) is not stabilisable
//! ([`DesignError::Unstabilisable`]) or H has eigenvalues on the imaginary axis
//! ([`DesignError::ImaginaryAxisEigenvalue`], e.g. a mode of A on the axis that Q does not
//! see). Q must be symmetric positive semidefinite and R symmetric positive definite.
//!
//! ```
//! use vs_design::dense::from_rows;
//! use vs_design::riccati::{lqr, CareOptions};
//! // Double integrator, Q = I, R = 1: K = [1, √3].
//! let a = from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]])?;
//! let b = from_rows("B", &[&[0.0], &[1.0]])?;
//! let q = from_rows("Q", &[&[1.0, 0.0], &[0.0, 1.0]])?;
//! let r = from_rows("R", &[&[1.0]])?;
//! let lq = lqr(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), &CareOptions::default())?;
//! assert!((lq.gain()[(0, 0)] - 1.0).abs() < 1e-13);
//! assert!((lq.gain()[(0, 1)] - 3f64.sqrt()).abs() < 1e-13);
//! assert!(lq.care().relative_residual() < 1e-15);
//! # Ok::<(), vs_design::DesignError>(())
//! ```
//!
//! [`DesignError::Unstabilisable`]: crate::DesignError::Unstabilisable
//! [`DesignError::ImaginaryAxisEigenvalue`]: crate::DesignError::ImaginaryAxisEigenvalue

mod balance;
mod care;
mod doubling;
mod input;
mod lqr;
mod lyapunov;
mod refine;
mod schur;

use crate::DesignError;
use crate::controllability::RankOptions;

pub use care::{CareMethod, CareSolution, solve_care};
pub use lqr::{Lqr, lqr};
pub use lyapunov::solve_lyapunov;

/// Options of [`solve_care`] and [`lqr`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CareOptions {
    /// Balance the Hamiltonian by an exact symplectic diagonal scaling before the Schur form.
    /// Default `true`.
    pub balance: bool,
    /// Most Newton refinement steps after the Schur solution (each is kept only if it lowers
    /// the relative residual). Default 2; 0 returns the Schur solution.
    pub refinement_steps: usize,
    /// A Hamiltonian eigenvalue with `|Re λ| ≤ imaginary_axis_tolerance · ‖H‖_F` (of the
    /// scaled H) counts as lying on the imaginary axis, and the equation is refused. Default
    /// `1e-10`; must be finite and non-negative.
    pub imaginary_axis_tolerance: f64,
    /// Largest accepted `max |M_ij − M_ji|` of Q and R relative to `max |M_ij|`. Default
    /// `1e-10`; must be finite and non-negative.
    pub symmetry_tolerance: f64,
    /// Q may have eigenvalues down to `−definiteness_tolerance · max |λ(Q)|`; R's smallest
    /// eigenvalue must exceed `definiteness_tolerance · max |λ(R)|`. Default `1e-12`; must be
    /// finite and non-negative.
    pub definiteness_tolerance: f64,
    /// Rank decisions of the stabilisability test (the staircase decomposition of (A, B)).
    pub rank: RankOptions,
    /// Reserved for options to come: build with `..Default::default()` or a constructor.
    #[doc(hidden)]
    pub non_exhaustive: crate::NonExhaustive,
}

impl Default for CareOptions {
    /// Balancing on, 2 refinement steps, tolerances `1e-10` (imaginary axis, symmetry) and
    /// `1e-12` (definiteness), default rank options.
    fn default() -> Self {
        Self {
            balance: true,
            refinement_steps: 2,
            imaginary_axis_tolerance: 1e-10,
            symmetry_tolerance: 1e-10,
            definiteness_tolerance: 1e-12,
            rank: RankOptions::default(),
            non_exhaustive: crate::NonExhaustive::default(),
        }
    }
}

impl CareOptions {
    fn validate(&self) -> Result<(), DesignError> {
        for (name, value) in [
            ("imaginary_axis_tolerance", self.imaginary_axis_tolerance),
            ("symmetry_tolerance", self.symmetry_tolerance),
            ("definiteness_tolerance", self.definiteness_tolerance),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(DesignError::InvalidOption {
                    name,
                    requirement: "finite and non-negative",
                    value,
                });
            }
        }
        Ok(())
    }
}
