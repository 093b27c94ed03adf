//! Perfect model-following conditions of Erzberger for a plant (A_p, B_p) and a reference
//! model (A_m, B_m), as assumed in section 4 of paper A.
//!
//! The error `e = x_m − x_p` can be driven to zero by a control that depends on the states
//! only if the model's difference from the plant lies in the range of B_p:
//!
//! ```text
//! (I − B_p B_p⁺)(A_m − A_p) = 0,     (I − B_p B_p⁺) B_m = 0,
//! ```
//!
//! with B_p⁺ the Moore–Penrose pseudo-inverse. The matched part `B_p B_p⁺ (A_m − A_p)` can be
//! cancelled by feedback; the residual is what no control through B_p can reach, and it leaves
//! a tracking error.

use faer::{Mat, MatRef};

use crate::DesignError;
use crate::dense::{check_finite, check_shape, check_square, frobenius, rank_tolerance};

/// One entry of a residual that exceeds the tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnmatchedEntry {
    /// Which residual: `"A_m - A_p"` or `"B_m"`.
    pub matrix: &'static str,
    /// Row index (0-based).
    pub row: usize,
    /// Column index (0-based).
    pub col: usize,
    /// The residual's value.
    pub value: f64,
}

/// The Erzberger conditions evaluated for one plant–model pair.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelFollowing {
    state_residual: Mat<f64>,
    input_residual: Mat<f64>,
    state_gain: Mat<f64>,
    input_gain: Mat<f64>,
    unmatched: Vec<UnmatchedEntry>,
    tolerance: f64,
}

impl ModelFollowing {
    /// `(I − B_p B_p⁺)(A_m − A_p)`, n×n.
    pub fn state_residual(&self) -> MatRef<'_, f64> {
        self.state_residual.as_ref()
    }
    /// `(I − B_p B_p⁺) B_m`, n×r.
    pub fn input_residual(&self) -> MatRef<'_, f64> {
        self.input_residual.as_ref()
    }
    /// Frobenius norm of the state residual.
    pub fn state_residual_norm(&self) -> f64 {
        frobenius(self.state_residual.as_ref())
    }
    /// Frobenius norm of the input residual.
    pub fn input_residual_norm(&self) -> f64 {
        frobenius(self.input_residual.as_ref())
    }
    /// `K_x = B_p⁺ (A_m − A_p)` (m×n): the feedback that cancels the matched part.
    pub fn state_gain(&self) -> MatRef<'_, f64> {
        self.state_gain.as_ref()
    }
    /// `K_r = B_p⁺ B_m` (m×r): the feedforward of the model input.
    pub fn input_gain(&self) -> MatRef<'_, f64> {
        self.input_gain.as_ref()
    }
    /// Residual entries above the tolerance, state residual first, column-major.
    pub fn unmatched_entries(&self) -> &[UnmatchedEntry] {
        &self.unmatched
    }
    /// The absolute tolerance used to list unmatched entries.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }
    /// Whether both conditions hold within the tolerance.
    pub fn is_perfect(&self) -> bool {
        self.unmatched.is_empty()
    }
}

/// Evaluates the Erzberger conditions.
///
/// `relative_tolerance` scales with the norms of the data: an entry is unmatched when its
/// magnitude exceeds `relative_tolerance · max(‖A_m − A_p‖_F, ‖B_m‖_F, 1)`.
///
/// # Errors
/// Dimension and finiteness errors; [`DesignError::RankDeficient`] when B_p lacks full column
/// rank; [`DesignError::InvalidOption`] for a negative or non-finite tolerance.
pub fn erzberger(
    a_p: MatRef<'_, f64>,
    b_p: MatRef<'_, f64>,
    a_m: MatRef<'_, f64>,
    b_m: MatRef<'_, f64>,
    relative_tolerance: f64,
) -> Result<ModelFollowing, DesignError> {
    let n = check_square("A_p", a_p)?;
    if n == 0 {
        return Err(DesignError::Empty { what: "A_p" });
    }
    let m = b_p.ncols();
    check_shape("B_p", b_p, n, m)?;
    check_shape("A_m", a_m, n, n)?;
    check_shape("B_m", b_m, n, b_m.ncols())?;
    for (what, x) in [("A_p", a_p), ("B_p", b_p), ("A_m", a_m), ("B_m", b_m)] {
        check_finite(what, x)?;
    }
    if !(relative_tolerance.is_finite() && relative_tolerance >= 0.0) {
        return Err(DesignError::InvalidOption {
            name: "relative_tolerance",
            requirement: "finite and non-negative",
            value: relative_tolerance,
        });
    }
    let pinv = pseudo_inverse_full_column_rank(b_p)?;
    let diff = a_m - a_p;
    let state_gain = &pinv * &diff;
    let input_gain = &pinv * b_m;
    let state_residual = &diff - b_p * &state_gain;
    let input_residual = b_m - b_p * &input_gain;
    let tolerance = relative_tolerance * frobenius(diff.as_ref()).max(frobenius(b_m)).max(1.0);
    let mut unmatched = Vec::new();
    for (matrix, r) in [
        ("A_m - A_p", state_residual.as_ref()),
        ("B_m", input_residual.as_ref()),
    ] {
        for col in 0..r.ncols() {
            for row in 0..r.nrows() {
                let value = r[(row, col)];
                if value.abs() > tolerance {
                    unmatched.push(UnmatchedEntry {
                        matrix,
                        row,
                        col,
                        value,
                    });
                }
            }
        }
    }
    Ok(ModelFollowing {
        state_residual,
        input_residual,
        state_gain,
        input_gain,
        unmatched,
        tolerance,
    })
}

/// `B⁺ = V Σ⁻¹ Uᵀ` for a matrix of full column rank.
fn pseudo_inverse_full_column_rank(b: MatRef<'_, f64>) -> Result<Mat<f64>, DesignError> {
    let (n, m) = (b.nrows(), b.ncols());
    if m == 0 {
        return Err(DesignError::Empty { what: "B_p" });
    }
    let svd = b.thin_svd().map_err(|_| DesignError::NoConvergence {
        what: "singular value decomposition",
    })?;
    let s = svd.S().column_vector();
    let sigma: Vec<f64> = (0..s.nrows()).map(|i| s[i]).collect();
    let mut sorted = sigma.clone();
    sorted.sort_by(|x, y| y.total_cmp(x));
    let tol = rank_tolerance(n, m, &sorted);
    let rank = sigma.iter().filter(|&&x| x > tol).count();
    if rank < m {
        return Err(DesignError::RankDeficient {
            what: "B_p",
            rank,
            n_cols: m,
        });
    }
    let u = svd.U();
    let v = svd.V();
    Ok(Mat::from_fn(m, n, |i, j| {
        sigma
            .iter()
            .take(m)
            .enumerate()
            .map(|(k, &s_k)| v[(i, k)] * u[(j, k)] / s_k)
            .sum()
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dense::from_rows;

    fn mat(rows: &[&[f64]]) -> Mat<f64> {
        from_rows("test", rows).unwrap()
    }

    #[test]
    fn companion_pair_is_perfectly_matched() {
        // Plant and model differ only in the last row, which B reaches.
        let ap = mat(&[&[0.0, 1.0], &[-1.0, -1.0]]);
        let am = mat(&[&[0.0, 1.0], &[-4.0, -4.0]]);
        let b = mat(&[&[0.0], &[2.0]]);
        let bm = mat(&[&[0.0], &[4.0]]);
        let mf = erzberger(ap.as_ref(), b.as_ref(), am.as_ref(), bm.as_ref(), 1e-12).unwrap();
        assert!(mf.is_perfect());
        // K_x = B⁺ (A_m − A_p) = [−3/2, −3/2]; K_r = 2.
        assert!((mf.state_gain()[(0, 0)] + 1.5).abs() < 1e-14);
        assert!((mf.state_gain()[(0, 1)] + 1.5).abs() < 1e-14);
        assert!((mf.input_gain()[(0, 0)] - 2.0).abs() < 1e-14);
    }

    #[test]
    fn unmatched_entry_is_named() {
        let ap = mat(&[&[0.0, 1.0], &[-1.0, -1.0]]);
        let am = mat(&[&[0.0, 2.0], &[-1.0, -1.0]]);
        let b = mat(&[&[0.0], &[1.0]]);
        let bm = mat(&[&[1.0], &[1.0]]);
        let mf = erzberger(ap.as_ref(), b.as_ref(), am.as_ref(), bm.as_ref(), 1e-12).unwrap();
        assert_eq!(
            mf.unmatched_entries(),
            &[
                UnmatchedEntry {
                    matrix: "A_m - A_p",
                    row: 0,
                    col: 1,
                    value: 1.0
                },
                UnmatchedEntry {
                    matrix: "B_m",
                    row: 0,
                    col: 0,
                    value: 1.0
                },
            ]
        );
        assert!((mf.state_residual_norm() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn bad_inputs_are_refused() {
        let ap = Mat::<f64>::identity(2, 2);
        let b0 = Mat::<f64>::zeros(2, 1);
        let bm = mat(&[&[0.0], &[1.0]]);
        assert!(matches!(
            erzberger(ap.as_ref(), b0.as_ref(), ap.as_ref(), bm.as_ref(), 1e-12),
            Err(DesignError::RankDeficient {
                what: "B_p",
                rank: 0,
                ..
            })
        ));
        assert!(matches!(
            erzberger(ap.as_ref(), bm.as_ref(), ap.as_ref(), bm.as_ref(), -1.0),
            Err(DesignError::InvalidOption { .. })
        ));
        let am3 = Mat::<f64>::identity(3, 3);
        assert!(matches!(
            erzberger(ap.as_ref(), bm.as_ref(), am3.as_ref(), bm.as_ref(), 1e-12),
            Err(DesignError::DimensionMismatch { what: "A_m", .. })
        ));
    }
}
