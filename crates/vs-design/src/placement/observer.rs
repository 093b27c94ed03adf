//! Observer gains by duality: `eig(A − L C) = eig(Aᵀ − Cᵀ Lᵀ)`, so L is the transpose of the
//! state-feedback gain that places the same poles for the pair (Aᵀ, Cᵀ).
//!
//! Paper B writes its reduced-order observer error as `ė = (A₁₁ + L A₂₁) e`; with the
//! convention here that is `place_observer(A₁₁, A₂₁, …)` and `L_paper = −L`.

use faer::{Mat, MatRef};
use num_complex::Complex64;

use super::check::check_closed_loop;
use super::{Placement, PlacementMethod, PlacementOptions, place_poles};
use crate::DesignError;
use crate::PoleSet;
use crate::dense::{check_finite, check_shape};

/// An observer gain L (n×p) with `eig(A − L C)` = requested ∪ unobservable modes.
#[derive(Debug, Clone, PartialEq)]
pub struct ObserverPlacement {
    gain: Mat<f64>,
    achieved: Vec<Complex64>,
    accuracy: f64,
    dual: Placement,
}

impl ObserverPlacement {
    /// The gain L (n×p) of the observer `x̂' = A x̂ + B u + L (y − C x̂)`, returned as L itself
    /// (not Lᵀ).
    pub fn gain(&self) -> MatRef<'_, f64> {
        self.gain.as_ref()
    }
    /// The poles that were assigned, sorted.
    pub fn requested(&self) -> &[Complex64] {
        self.dual.requested()
    }
    /// The unobservable modes of (A, C), left where they are, sorted.
    pub fn unobservable_modes(&self) -> &[Complex64] {
        self.dual.uncontrollable_modes()
    }
    /// The eigenvalues of `A − L C`, recomputed from that matrix (balanced and refined, as for
    /// [`Placement::achieved`]), sorted.
    pub fn achieved(&self) -> &[Complex64] {
        &self.achieved
    }
    /// Relative distance between [`ObserverPlacement::achieved`] and requested ∪ unobservable,
    /// normalised as [`Placement::accuracy`].
    pub fn accuracy(&self) -> f64 {
        self.accuracy
    }
    /// Condition number of the eigenvector matrix of the observable part of the dual closed loop.
    pub fn eigenvector_condition(&self) -> f64 {
        self.dual.eigenvector_condition()
    }
    /// The method actually used.
    pub fn method(&self) -> PlacementMethod {
        self.dual.method()
    }
    /// Sweeps of the robust method.
    pub fn sweeps(&self) -> usize {
        self.dual.sweeps()
    }
    /// The state-feedback placement of the dual pair (Aᵀ, Cᵀ), whose gain is Lᵀ.
    pub fn dual(&self) -> &Placement {
        &self.dual
    }
}

/// Places the poles of `A − L C` by placing those of `Aᵀ − Cᵀ K` and returning `L = Kᵀ`.
///
/// The rules of [`place_poles`] apply with C in the role of Bᵀ: the variants
/// [`DesignError::Uncontrollable`], [`DesignError::Unstabilisable`] and
/// [`DesignError::UncontrollableModeMoved`] then speak of the unobservable modes of (A, C).
///
/// # Errors
/// As [`place_poles`]; a C whose column count differs from A's order is
/// [`DesignError::DimensionMismatch`] naming `C`, a non-finite entry of C is
/// [`DesignError::NonFinite`] naming `C` with its own row and column.
///
/// ```
/// use vs_design::{Complex64, dense::from_rows};
/// use vs_design::placement::{place_observer, PlacementOptions};
/// let a = from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]])?;
/// let c = from_rows("C", &[&[1.0, 0.0]])?;
/// let poles = [Complex64::new(-3.0, 0.0), Complex64::new(-4.0, 0.0)];
/// let obs = place_observer(a.as_ref(), c.as_ref(), &poles, &PlacementOptions::default())?;
/// // (s + 3)(s + 4) = s² + 7 s + 12: L = [7; 12].
/// assert!((obs.gain()[(0, 0)] - 7.0).abs() < 1e-12 && (obs.gain()[(1, 0)] - 12.0).abs() < 1e-12);
/// # Ok::<(), vs_design::DesignError>(())
/// ```
pub fn place_observer(
    a: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    poles: &(impl PoleSet + ?Sized),
    options: &PlacementOptions,
) -> Result<ObserverPlacement, DesignError> {
    let poles = &*poles.to_poles();
    if a.nrows() == a.ncols() {
        check_shape("C", c, c.nrows(), a.nrows())?;
    }
    // Checked here so that a bad entry is reported in A's and C's own names and indices, not
    // as an entry of the dual problem's Aᵀ or Bᵀ.
    check_finite("A", a)?;
    check_finite("C", c)?;
    if c.nrows() == 0 {
        return Err(DesignError::Empty { what: "C" });
    }
    let dual = place_poles(a.transpose(), c.transpose(), poles, options)?;
    let gain = dual.gain().transpose().to_owned();
    let mut target = dual.requested().to_vec();
    target.extend_from_slice(dual.uncontrollable_modes());
    let check = check_closed_loop(a, gain.as_ref(), c, &target, options.tolerance)?;
    let (achieved, accuracy) = (check.achieved, check.accuracy);
    Ok(ObserverPlacement {
        gain,
        achieved,
        accuracy,
        dual,
    })
}
