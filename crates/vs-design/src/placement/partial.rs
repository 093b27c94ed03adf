//! Pairs that are not completely controllable, and input matrices with dependent columns.
//!
//! With the staircase decomposition `Tᵀ A T = [[A_c, A_12], [0, A_u]]`, `Tᵀ B = [B_c; 0]`, any
//! gain `K = [K_c K_u] Tᵀ` gives `eig(A − B K) = eig(A_c − B_c K_c) ∪ eig(A_u)`: the modes of
//! A_u cannot move. The poles are therefore placed on (A_c, B_c) and the gain is returned as
//! `K = [K_c 0] Tᵀ`. This module decides which requested poles go to A_c.

use faer::{Mat, MatRef};
use num_complex::Complex64;

use super::PlacementOptions;
use super::poles::pair_up;
use crate::DesignError;

/// The poles to assign on the controllable part.
///
/// - `poles.len() == n`: each uncontrollable mode must coincide with a requested pole within
///   `tolerance · max(1, max |λ_requested|)`; the nearest such pole is consumed, the rest are
///   assigned. A mode with no request that close is [`DesignError::UncontrollableModeMoved`].
/// - `poles.len() == n_c`: all are assigned and the modes stay.
/// - any other count is [`DesignError::PoleCountMismatch`].
///
/// A mode with `Re λ ≥ −tolerance · max(1, |λ|)` is [`DesignError::Unstabilisable`] unless
/// the options allow it: a mode on the imaginary axis computes with a real part of rounding
/// size and either sign, and must not pass as stable by luck.
pub(super) fn assigned_poles(
    poles: &[Complex64],
    modes: &[Complex64],
    n: usize,
    n_c: usize,
    options: &PlacementOptions,
) -> Result<Vec<Complex64>, DesignError> {
    if poles.len() != n && poles.len() != n_c {
        return Err(DesignError::PoleCountMismatch {
            requested: poles.len(),
            assignable: n_c,
            n_states: n,
        });
    }
    if !options.allow_unstabilisable {
        if let Some(&mode) = modes
            .iter()
            .find(|m| m.re >= -options.tolerance * m.norm().max(1.0))
        {
            return Err(DesignError::Unstabilisable { mode });
        }
    }
    if poles.len() == n_c {
        return Ok(poles.to_vec());
    }
    let scale = poles.iter().map(|p| p.norm()).fold(1.0_f64, f64::max);
    let limit = options.tolerance * scale;
    // Each request with a flag: consumed by an uncontrollable mode.
    let mut requests: Vec<(Complex64, bool)> = poles.iter().map(|&p| (p, false)).collect();
    for &mode in modes {
        let nearest = requests
            .iter_mut()
            .filter(|(_, used)| !*used)
            .map(|(p, used)| ((*p - mode).norm(), *p, used))
            .min_by(|x, y| x.0.total_cmp(&y.0));
        match nearest {
            Some((d, _, used)) if d <= limit => *used = true,
            Some((_, nearest_request, _)) => {
                return Err(DesignError::UncontrollableModeMoved {
                    mode,
                    nearest_request,
                });
            }
            // Unreachable: there are n ≥ number of modes requests.
            None => {
                return Err(DesignError::PoleCountMismatch {
                    requested: poles.len(),
                    assignable: n_c,
                    n_states: n,
                });
            }
        }
    }
    let assigned: Vec<Complex64> = requests
        .iter()
        .filter(|(_, used)| !used)
        .map(|&(p, _)| p)
        .collect();
    // Consuming a mode must not leave half of a conjugate pair behind.
    pair_up(&assigned)?;
    Ok(assigned)
}

/// An input matrix of full column rank with the same range as `b`, and the map back:
/// `b = b_reduced · input_mapᵀ`, so a gain K̂ for `b_reduced` is `K = input_map · K̂` for `b`.
///
/// When `b` has full column rank (singular values above `tolerance`) it is kept as it is and
/// the map is the identity; otherwise `b_reduced = U_r Σ_r` and `input_map = V_r` from the SVD.
pub(super) fn independent_inputs(
    b: MatRef<'_, f64>,
    tolerance: f64,
) -> Result<(Mat<f64>, Mat<f64>), DesignError> {
    let (rows, m) = (b.nrows(), b.ncols());
    if rows == 0 {
        return Ok((Mat::zeros(0, 0), Mat::zeros(m, 0)));
    }
    let svd = b.svd().map_err(|_| DesignError::NoConvergence {
        what: "singular value decomposition",
    })?;
    let s = svd.S().column_vector();
    let r = (0..s.nrows()).filter(|&i| s[i] > tolerance).count();
    if r == m {
        return Ok((b.to_owned(), Mat::identity(m, m)));
    }
    let b_reduced = Mat::from_fn(rows, r, |i, j| svd.U()[(i, j)] * s[j]);
    let input_map = svd.V().subcols(0, r).to_owned();
    Ok((b_reduced, input_map))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dependent_columns_are_reduced_without_changing_the_range() {
        let b = Mat::from_fn(3, 2, |i, j| [[1.0, 2.0], [0.0, 0.0], [1.0, 2.0]][i][j]);
        let (br, map) = independent_inputs(b.as_ref(), 1e-12).unwrap();
        assert_eq!(br.ncols(), 1);
        let back = &br * map.transpose();
        assert!((&back - &b).norm_l2() < 1e-14);
    }
}
