//! Checks on a requested pole set: finiteness, complex-conjugate pairing, multiplicity against
//! rank(B); and its arrangement into real poles and conjugate pairs for the methods.

use std::borrow::Cow;

use num_complex::Complex64;

use crate::DesignError;

/// A requested pole set, as a user writes it: real poles as plain `f64`s (`&[-4.0, -6.0]`),
/// or complex ones as [`Complex64`] (both members of a conjugate pair given), in a slice, an
/// array or a `Vec`. Every function that places poles takes `&impl PoleSet`.
pub trait PoleSet {
    /// The poles as complex numbers (borrowed when they already are).
    fn to_poles(&self) -> Cow<'_, [Complex64]>;
}

impl PoleSet for [Complex64] {
    fn to_poles(&self) -> Cow<'_, [Complex64]> {
        Cow::Borrowed(self)
    }
}

impl PoleSet for [f64] {
    fn to_poles(&self) -> Cow<'_, [Complex64]> {
        Cow::Owned(self.iter().map(|&re| Complex64::new(re, 0.0)).collect())
    }
}

impl<const N: usize> PoleSet for [Complex64; N] {
    fn to_poles(&self) -> Cow<'_, [Complex64]> {
        Cow::Borrowed(self)
    }
}

impl<const N: usize> PoleSet for [f64; N] {
    fn to_poles(&self) -> Cow<'_, [Complex64]> {
        self[..].to_poles()
    }
}

impl PoleSet for Vec<Complex64> {
    fn to_poles(&self) -> Cow<'_, [Complex64]> {
        Cow::Borrowed(self)
    }
}

impl PoleSet for Vec<f64> {
    fn to_poles(&self) -> Cow<'_, [Complex64]> {
        self[..].to_poles()
    }
}

/// Relative distance within which the partner of a complex pole λ must lie from `conj(λ)`:
/// `|μ − conj(λ)| ≤ CONJUGATE_TOLERANCE · max(1, |λ|)`. Poles computed by an eigenvalue
/// routine are exact conjugates; the tolerance only absorbs rounding in user arithmetic. A
/// pole is real when its imaginary part is exactly zero.
pub const CONJUGATE_TOLERANCE: f64 = 1e-12;

/// Relative distance within which two requested poles count as the same pole for the
/// multiplicity check: `|λ − μ| ≤ MULTIPLICITY_TOLERANCE · max(1, |λ|, |μ|)`, applied
/// transitively (a chain of poles each this close to the next is one cluster). Poles this close
/// have eigenvectors that the closed loop cannot keep apart with fewer inputs than copies.
pub const MULTIPLICITY_TOLERANCE: f64 = 1e-8;

/// One entry of the pole set as the methods use it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Slot {
    /// A real pole: one real eigenvector.
    Real(f64),
    /// A conjugate pair λ, conj(λ), stored by the member with `Im λ > 0`: one complex
    /// eigenvector and its conjugate.
    Pair(Complex64),
}

impl Slot {
    /// Number of eigenvalues (1 or 2).
    pub(crate) fn size(self) -> usize {
        match self {
            Slot::Real(_) => 1,
            Slot::Pair(_) => 2,
        }
    }
}

/// Checks finiteness and conjugate pairing of a request.
pub(crate) fn check_request(poles: &[Complex64]) -> Result<(), DesignError> {
    for (index, &pole) in poles.iter().enumerate() {
        if !(pole.re.is_finite() && pole.im.is_finite()) {
            return Err(DesignError::NonFinitePole { index, pole });
        }
    }
    pair_up(poles).map(|_| ())
}

/// Arranges a finite request into real poles and conjugate pairs, matching each pole with
/// positive imaginary part to the nearest unused pole with negative imaginary part.
pub(crate) fn pair_up(poles: &[Complex64]) -> Result<Vec<Slot>, DesignError> {
    let mut slots = Vec::with_capacity(poles.len());
    // The members with negative imaginary part, each with a flag: already matched.
    let mut negatives: Vec<(Complex64, bool)> = poles
        .iter()
        .filter(|p| p.im < 0.0)
        .map(|&p| (p, false))
        .collect();
    for &p in poles {
        if p.im == 0.0 {
            slots.push(Slot::Real(p.re));
        } else if p.im > 0.0 {
            let limit = CONJUGATE_TOLERANCE * p.norm().max(1.0);
            let best = negatives
                .iter_mut()
                .filter(|(_, used)| !*used)
                .map(|(q, used)| ((*q - p.conj()).norm(), used))
                .filter(|&(d, _)| d <= limit)
                .min_by(|x, y| x.0.total_cmp(&y.0));
            match best {
                Some((_, used)) => {
                    *used = true;
                    slots.push(Slot::Pair(p));
                }
                None => return Err(DesignError::MissingConjugate { pole: p }),
            }
        }
    }
    if let Some(&(pole, _)) = negatives.iter().find(|(_, used)| !used) {
        return Err(DesignError::MissingConjugate { pole });
    }
    Ok(slots)
}

/// Whether two poles count as the same pole: `|λ − μ| ≤ MULTIPLICITY_TOLERANCE · max(1, |λ|, |μ|)`.
fn close(p: Complex64, q: Complex64) -> bool {
    (p - q).norm() <= MULTIPLICITY_TOLERANCE * p.norm().max(q.norm()).max(1.0)
}

/// The cluster of each pole: the connected components of the relation [`close`], so that
/// closeness is counted transitively (−2, −2 − 2e-8, −2 − 4e-8 is one cluster of three, though
/// the outer two are 4e-8 apart). Each entry is the index of the cluster's first member.
pub(crate) fn clusters(poles: &[Complex64]) -> Vec<usize> {
    let mut id: Vec<usize> = (0..poles.len()).collect();
    // Relabel until stable: O(n³) at worst, for n poles of one system.
    let mut changed = true;
    while changed {
        changed = false;
        for (i, &p) in poles.iter().enumerate() {
            for (j, &q) in poles.iter().enumerate() {
                if close(p, q) {
                    let (a, b) = (id.get(i).copied(), id.get(j).copied());
                    if let (Some(a), Some(b)) = (a, b) {
                        if b < a {
                            if let Some(slot) = id.get_mut(i) {
                                *slot = b;
                                changed = true;
                            }
                        }
                    }
                }
            }
        }
    }
    id
}

/// Refuses a cluster of more than `rank_b` poles (poles within [`MULTIPLICITY_TOLERANCE`] of
/// each other, counted transitively, see [`clusters`]).
pub(crate) fn check_multiplicity(poles: &[Complex64], rank_b: usize) -> Result<(), DesignError> {
    let ids = clusters(poles);
    for (i, &p) in poles.iter().enumerate() {
        let multiplicity = ids.iter().filter(|&&c| Some(&c) == ids.get(i)).count();
        if multiplicity > rank_b {
            return Err(DesignError::PoleMultiplicity {
                pole: p,
                multiplicity,
                rank_b,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod pole_set_tests {
    use super::*;

    #[test]
    fn reals_and_complexes_give_the_same_request() {
        let reals = [-4.0, -6.0];
        let complexes = [Complex64::new(-4.0, 0.0), Complex64::new(-6.0, 0.0)];
        assert_eq!(reals.to_poles(), complexes.to_poles());
        assert_eq!(reals[..].to_poles(), vec![-4.0, -6.0].to_poles());
        assert_eq!(complexes.to_vec().to_poles(), complexes[..].to_poles());
        assert!(matches!(complexes.to_poles(), Cow::Borrowed(_)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    #[test]
    fn pairs_conjugates_in_any_order() {
        let s = pair_up(&[c(-1.0, -2.0), c(-3.0, 0.0), c(-1.0, 2.0)]).unwrap();
        assert_eq!(s, vec![Slot::Real(-3.0), Slot::Pair(c(-1.0, 2.0))]);
    }

    #[test]
    fn unmatched_negative_member_is_named() {
        assert!(matches!(
            pair_up(&[c(-1.0, 2.0), c(-1.0, -2.0), c(-5.0, -1.0)]),
            Err(DesignError::MissingConjugate { pole }) if pole == c(-5.0, -1.0)
        ));
    }

    #[test]
    fn multiplicity_counts_clustered_poles() {
        let p = [c(-1.0, 0.0), c(-1.0 - 1e-12, 0.0), c(-2.0, 0.0)];
        assert!(check_multiplicity(&p, 2).is_ok());
        assert!(matches!(
            check_multiplicity(&p, 1),
            Err(DesignError::PoleMultiplicity {
                multiplicity: 2,
                rank_b: 1,
                ..
            })
        ));
    }

    #[test]
    fn multiplicity_is_counted_transitively() {
        let p = [
            c(-2.0, 0.0),
            c(-2.0 - 2e-8, 0.0),
            c(-2.0 - 4e-8, 0.0),
            c(-5.0, 0.0),
        ];
        assert_eq!(clusters(&p), vec![0, 0, 0, 3]);
        assert!(check_multiplicity(&p, 3).is_ok());
        assert!(matches!(
            check_multiplicity(&p, 2),
            Err(DesignError::PoleMultiplicity {
                multiplicity: 3,
                rank_b: 2,
                ..
            })
        ));
    }
}
