//! Small dense helpers of the sliding-mode design on faer: a shape-and-finiteness check, the spectral norm,
//! the reciprocal condition number and a checked inverse that names its condition.

use faer::{Mat, MatRef};
use vs_design::DesignError;
use vs_design::dense::{check_finite, check_shape, inverse};

use crate::ControlError;

/// Reciprocal condition `σ_min/σ_max` below which C B (or G B) counts as singular: the
/// tolerance vs-design uses for C B in its sliding-mode analysis.
pub(crate) const MIN_RCOND_INPUT_GAIN: f64 = 1e-12;

/// Checks shape and finiteness.
pub(crate) fn check_matrix(
    what: &'static str,
    m: MatRef<'_, f64>,
    rows: usize,
    cols: usize,
) -> Result<(), ControlError> {
    check_shape(what, m, rows, cols)?;
    check_finite(what, m)?;
    Ok(())
}

/// Singular values, largest first.
pub(crate) fn singular_values(m: MatRef<'_, f64>) -> Result<Vec<f64>, ControlError> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Ok(Vec::new());
    }
    let mut s = m
        .singular_values()
        .map_err(|_| DesignError::NoConvergence {
            what: "singular value decomposition",
        })?;
    s.sort_by(|x, y| y.total_cmp(x));
    Ok(s)
}

/// The spectral norm ‖m‖₂ (0 for an empty matrix).
pub(crate) fn spectral_norm(m: MatRef<'_, f64>) -> Result<f64, ControlError> {
    Ok(singular_values(m)?.first().copied().unwrap_or(0.0))
}

/// `m⁻¹` for a square m (the input gain C B or G B), or
/// [`ControlError::SingularSurfaceInput`] naming `what` when its reciprocal condition is at
/// or below [`MIN_RCOND_INPUT_GAIN`]. Returns the inverse and the reciprocal condition.
pub(crate) fn input_gain_inverse(
    what: &'static str,
    m: MatRef<'_, f64>,
) -> Result<(Mat<f64>, f64), ControlError> {
    let s = singular_values(m)?;
    let rcond = match (s.first(), s.last()) {
        (Some(&max), Some(&min)) if max > 0.0 => min / max,
        _ => 0.0,
    };
    if rcond.is_nan() || rcond <= MIN_RCOND_INPUT_GAIN {
        return Err(ControlError::SingularSurfaceInput {
            what,
            rcond,
            limit: MIN_RCOND_INPUT_GAIN,
        });
    }
    Ok((inverse(what, m, 0.0)?, rcond))
}

/// A finite, positive value or [`ControlError::InvalidParameter`].
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, ControlError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ControlError::InvalidParameter {
            name,
            value,
            requirement: "finite and positive",
        })
    }
}

/// A finite, non-negative value or [`ControlError::InvalidParameter`].
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, ControlError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ControlError::InvalidParameter {
            name,
            value,
            requirement: "finite and non-negative",
        })
    }
}
