//! The plant condition of sliding-mode output zeroing (Assumption 2.1 of Parlangeli and Corradini, IEEE TAC 2005): a square plant `ẋ = A x + B u`, `y = C x` admits a stable
//! sliding motion on `y = 0` driven by output information only when i) `det(CB) ≠ 0` and
//! ii) every invariant zero of (A, B, C) lies in the open left half-plane (Edwards and
//! Spurgeon's conditions, the paper's reference \[22\]). [`check_output_zeroing_plant`] checks both
//! and refuses a plant that fails one, naming which.

use vs_design::dense::{eigenvalues, inverse};
use vs_design::zeros::invariant_zeros;
use vs_design::{Complex64, DesignError, StateSpace};

use crate::ControlError;

/// Reciprocal condition of CB below which it counts as singular.
pub const MIN_RCOND_CB: f64 = 1e-10;

/// What the check found for a plant that passes it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantCheck {
    /// The invariant zeros (Rosenbrock pencil), sorted; all have negative real parts.
    pub invariant_zeros: Vec<Complex64>,
    /// The largest real part among them (negative), the decay rate of the zero dynamics.
    pub slowest_zero_real_part: f64,
}

/// Checks Assumption 2.1 for `sys` (D must be zero, p = m).
///
/// # Errors
/// - [`ControlError::Design`] with [`DesignError::DimensionMismatch`] for a non-square plant
///   or a nonzero D;
/// - [`ControlError::SingularOutputInputMatrix`] when `det(CB) = 0` (condition i));
/// - [`ControlError::NonMinimumPhase`] naming the first invariant zero with `Re z ≥ 0`
///   (condition ii)).
pub fn check_output_zeroing_plant(sys: &StateSpace) -> Result<PlantCheck, ControlError> {
    let (n, m, p) = (sys.n_states(), sys.n_inputs(), sys.n_outputs());
    if p != m {
        return Err(DesignError::DimensionMismatch {
            what: "C (output zeroing needs as many outputs as inputs)",
            expected_rows: m,
            expected_cols: n,
            rows: p,
            cols: n,
        }
        .into());
    }
    sys.require_strictly_proper("output zeroing (a strictly proper plant)")?;
    let cb = sys.c() * sys.b();
    if let Err(DesignError::Singular { rcond, .. }) = inverse("CB", cb.as_ref(), MIN_RCOND_CB) {
        return Err(ControlError::SingularOutputInputMatrix { rcond });
    }
    let zeros = invariant_zeros(sys)?;
    if let Some(&zero) = zeros.iter().find(|z| z.re >= 0.0) {
        return Err(ControlError::NonMinimumPhase { zero, zeros });
    }
    let slowest = zeros.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    Ok(PlantCheck {
        invariant_zeros: zeros,
        slowest_zero_real_part: slowest,
    })
}

/// The eigenvalues of a square matrix, sorted (a re-export for the reports of this module).
pub(crate) fn spectrum(m: faer::MatRef<'_, f64>) -> Result<Vec<Complex64>, ControlError> {
    Ok(eigenvalues(m)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use vs_design::dense::from_rows;

    #[test]
    fn accepts_a_minimum_phase_plant_with_the_zero_of_its_transfer_function() {
        // G(s) = (s + 2)/((s + 1)(s + 3)): CB = 1, one zero at −2.
        let sys = StateSpace::strictly_proper(
            from_rows("A", &[&[-4.0, 1.0], &[-3.0, 0.0]]).unwrap(),
            from_rows("B", &[&[1.0], &[2.0]]).unwrap(),
            from_rows("C", &[&[1.0, 0.0]]).unwrap(),
        )
        .unwrap();
        let check = check_output_zeroing_plant(&sys).unwrap();
        assert_eq!(check.invariant_zeros.len(), 1);
        assert!((check.slowest_zero_real_part + 2.0).abs() < 1e-10);
    }

    #[test]
    fn names_the_failing_condition() {
        // (s − 2)/((s + 1)(s + 3)): B = [1; −2] gives the zero at +2.
        let nmp = StateSpace::strictly_proper(
            from_rows("A", &[&[-4.0, 1.0], &[-3.0, 0.0]]).unwrap(),
            from_rows("B", &[&[1.0], &[-2.0]]).unwrap(),
            from_rows("C", &[&[1.0, 0.0]]).unwrap(),
        )
        .unwrap();
        match check_output_zeroing_plant(&nmp) {
            Err(ControlError::NonMinimumPhase { zero, .. }) => {
                assert!((zero.re - 2.0).abs() < 1e-10)
            }
            other => panic!("expected NonMinimumPhase, got {other:?}"),
        }
        // Relative degree two: CB = 0.
        let double = StateSpace::strictly_proper(
            from_rows("A", &[&[0.0, 1.0], &[0.0, 0.0]]).unwrap(),
            from_rows("B", &[&[0.0], &[1.0]]).unwrap(),
            from_rows("C", &[&[1.0, 0.0]]).unwrap(),
        )
        .unwrap();
        assert!(matches!(
            check_output_zeroing_plant(&double),
            Err(ControlError::SingularOutputInputMatrix { .. })
        ));
    }
}
