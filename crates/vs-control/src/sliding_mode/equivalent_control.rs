//! The equivalent control of the nominal model (Utkin 1977; Edwards and Spurgeon 1998,
//! sec. 3.3): the continuous input that keeps `Ṡ = 0`.
//!
//! ```text
//! regulator, S = C x:            u_eq = −(C B)⁻¹ C A x                          (E.1)
//! tracker,   S = C (x_ref − x):  u_eq = (C B)⁻¹ C (A_r x_ref + B_r r − A x)     (E.2)
//! ```
//!
//! for a reference model `ẋ_ref = A_r x_ref + B_r r` with as many states as the plant. Under
//! (E.1) the state moves as `ẋ = (I − B (C B)⁻¹ C) A x`, whose n − m non-zero eigenvalues
//! are the sliding poles. Under (E.2) the error `e = x_ref − x` moves as
//! `ė = (I − B (C B)⁻¹ C)(A e + (A_r − A) x_ref + B_r r)`; the reference terms drop out, and
//! e obeys the same sliding dynamics, exactly when `[A_r − A, B_r]` lies in range(B)
//! (Erzberger's perfect model-following condition), which [`reference_feedforward`] checks.

use faer::{Mat, MatRef};
use vs_design::StateSpace;

use super::gain::pseudo_inverse;
use super::numerics::check_matrix;
use super::surface::SwitchingMatrix;
use crate::ControlError;
use vs_design::dense::check_shape;

/// Relative tolerance of the reference-matching check: the residual
/// `‖(I − B B⁺)[A_r − A, B_r]‖_F` may be at most this times `max(1, ‖[A_r − A, B_r]‖_F)`.
pub const REFERENCE_MATCHING_TOLERANCE: f64 = 1e-9;

/// The gains of the equivalent control, `u_eq = F_x x + F_ref x_ref + F_r r`.
#[derive(Debug, Clone, PartialEq)]
pub struct EquivalentControl {
    state_gain: Mat<f64>,
    reference_state_gain: Mat<f64>,
    reference_input_gain: Mat<f64>,
}

impl EquivalentControl {
    /// (E.1): `F_x = −(C B)⁻¹ C A`, no reference terms.
    ///
    /// # Errors
    /// As [`SwitchingMatrix::new`] (C is checked against this plant).
    pub fn regulator(plant: &StateSpace, surface: &SwitchingMatrix) -> Result<Self, ControlError> {
        let checked = SwitchingMatrix::new(plant, surface.c())?;
        let m = plant.n_inputs();
        Ok(Self {
            state_gain: -(checked.cb_inverse() * checked.c() * plant.a()),
            reference_state_gain: Mat::zeros(m, plant.n_states()),
            reference_input_gain: Mat::zeros(m, 0),
        })
    }

    /// (E.2): `F_x = −(C B)⁻¹ C A`, `F_ref = (C B)⁻¹ C A_r`, `F_r = (C B)⁻¹ C B_r`.
    ///
    /// # Errors
    /// As [`SwitchingMatrix::new`]; those of [`reference_feedforward`].
    pub fn tracker(
        plant: &StateSpace,
        reference_model: &StateSpace,
        surface: &SwitchingMatrix,
    ) -> Result<Self, ControlError> {
        let checked = SwitchingMatrix::new(plant, surface.c())?;
        reference_feedforward(plant, reference_model)?;
        let cb_inv_c = checked.cb_inverse() * checked.c();
        Ok(Self {
            state_gain: -(&cb_inv_c * plant.a()),
            reference_state_gain: &cb_inv_c * reference_model.a(),
            reference_input_gain: &cb_inv_c * reference_model.b(),
        })
    }

    /// `F_x` (m×n).
    pub fn state_gain(&self) -> MatRef<'_, f64> {
        self.state_gain.as_ref()
    }
    /// `F_ref` (m×n; zero for the regulator).
    pub fn reference_state_gain(&self) -> MatRef<'_, f64> {
        self.reference_state_gain.as_ref()
    }
    /// `F_r` (m×R; m×0 for the regulator).
    pub fn reference_input_gain(&self) -> MatRef<'_, f64> {
        self.reference_input_gain.as_ref()
    }
}

/// The feedforward `(B⁺ (A_r − A), B⁺ B_r)` that makes `x_ref` a trajectory of the nominal
/// plant, after checking the matching condition `(I − B B⁺)[A_r − A, B_r] = 0`.
///
/// # Errors
/// `Design(DimensionMismatch { what: "A_r" })` when the reference model has ≠ n states;
/// [`ControlError::SingularSurfaceInput`] with `what = "Bᵀ B"`;
/// [`ControlError::UnmatchedReference`] when the residual exceeds
/// [`REFERENCE_MATCHING_TOLERANCE`] (relative).
pub fn reference_feedforward(
    plant: &StateSpace,
    reference_model: &StateSpace,
) -> Result<(Mat<f64>, Mat<f64>), ControlError> {
    let n = plant.n_states();
    check_shape("A_r", reference_model.a(), n, n)?;
    check_matrix("B_r", reference_model.b(), n, reference_model.n_inputs())?;
    let pinv = pseudo_inverse(plant.b())?;
    let drift = reference_model.a() - plant.a();
    let state_part = &pinv * &drift;
    let input_part = &pinv * reference_model.b();
    let residual_state = &drift - plant.b() * &state_part;
    let residual_input = reference_model.b() - plant.b() * &input_part;
    let residual = residual_state.norm_l2().hypot(residual_input.norm_l2());
    let scale = drift
        .norm_l2()
        .hypot(reference_model.b().norm_l2())
        .max(1.0);
    let tolerance = REFERENCE_MATCHING_TOLERANCE * scale;
    if residual > tolerance {
        return Err(ControlError::UnmatchedReference {
            residual,
            tolerance,
        });
    }
    Ok((state_part, input_part))
}
