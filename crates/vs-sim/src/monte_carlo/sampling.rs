//! Sampling of a campaign's parameters: the per-run random generator, derived from the
//! campaign's seed and the run index only, and uniform sampling inside validated bounds
//! (the `ureal`-style uncertain parameters of a robustness study, e.g. the motor constants
//! of paper A or the backlash width of paper B varied within a tolerance).
//!
//! The generator of run `i` is ChaCha8 seeded with [`rand::SeedableRng::seed_from_u64`] from the
//! campaign's seed, with its stream set to `i`. ChaCha's streams are independent sequences of
//! the same key, so run `i` draws the same numbers whichever thread runs it and however many
//! runs the campaign has.

use rand::Rng;
use rand::SeedableRng;
use rand::distr::Uniform;
use rand_chacha::ChaCha8Rng;

use crate::SimError;

/// The random generator of run `run` of a campaign seeded with `seed`: ChaCha8 seeded from
/// `seed` with its stream set to `run`.
///
/// This is the generator [`run_campaign`](super::run_campaign) hands to the sampling function
/// of run `run`; it is public so that a caller can reproduce one run's draws on its own.
pub fn run_rng(seed: u64, run: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // usize is at most 64 bits on every supported target, so the cast is lossless.
    rng.set_stream(run as u64);
    rng
}

/// One parameter's validated bounds.
#[derive(Debug, Clone, PartialEq)]
struct Bound {
    name: String,
    lower: f64,
    upper: f64,
    uniform: Uniform<f64>,
}

/// Named parameters with closed intervals `[lower, upper]` and uniform sampling inside them.
///
/// Invariants checked by [`ParameterBounds::new`]: at least one parameter, unique names, both
/// bounds finite, `lower ≤ upper`, and a finite width `upper − lower`. `lower = upper` is
/// allowed and fixes the parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterBounds {
    bounds: Vec<Bound>,
}

impl ParameterBounds {
    /// Validates `(name, lower, upper)` triples.
    ///
    /// # Errors
    /// - [`SimError::InvalidCount`] when `entries` is empty;
    /// - [`SimError::InvalidBounds`], naming the parameter, when a bound is not finite, when
    ///   `lower > upper`, or when `upper − lower` overflows;
    /// - [`SimError::DuplicateParameter`] when a name appears twice.
    pub fn new(entries: &[(&str, f64, f64)]) -> Result<Self, SimError> {
        if entries.is_empty() {
            return Err(SimError::InvalidCount {
                name: "parameters",
                value: 0,
                requirement: "at least 1",
            });
        }
        let mut bounds: Vec<Bound> = Vec::with_capacity(entries.len());
        for &(name, lower, upper) in entries {
            let invalid = |requirement| SimError::InvalidBounds {
                name: name.to_owned(),
                lower,
                upper,
                requirement,
            };
            if !lower.is_finite() || !upper.is_finite() {
                return Err(invalid("both bounds must be finite"));
            }
            if lower > upper {
                return Err(invalid("lower must not exceed upper"));
            }
            if !(upper - lower).is_finite() {
                return Err(invalid("the width upper − lower must be finite"));
            }
            // rand also rejects a width whose scaling by 1/(1 − ε) overflows.
            let uniform = Uniform::new_inclusive(lower, upper)
                .map_err(|_| invalid("the width upper − lower must be finite"))?;
            if bounds.iter().any(|b| b.name == name) {
                return Err(SimError::DuplicateParameter {
                    name: name.to_owned(),
                });
            }
            bounds.push(Bound {
                name: name.to_owned(),
                lower,
                upper,
                uniform,
            });
        }
        Ok(Self { bounds })
    }

    /// The number of parameters.
    pub fn n_parameters(&self) -> usize {
        self.bounds.len()
    }

    /// The parameters' names, in order.
    pub fn names(&self) -> impl ExactSizeIterator<Item = &str> {
        self.bounds.iter().map(|b| b.name.as_str())
    }

    /// The lower bound of each parameter, in order.
    pub fn lower(&self) -> Vec<f64> {
        self.bounds.iter().map(|b| b.lower).collect()
    }

    /// The upper bound of each parameter, in order.
    pub fn upper(&self) -> Vec<f64> {
        self.bounds.iter().map(|b| b.upper).collect()
    }

    /// The position of the parameter called `name`, if any.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.bounds.iter().position(|b| b.name == name)
    }

    /// One draw of every parameter, independent and uniform on its `[lower, upper]`, in the
    /// order of the names. Every value lies inside its closed interval.
    pub fn sample_uniform<G: Rng + ?Sized>(&self, rng: &mut G) -> Vec<f64> {
        self.bounds.iter().map(|b| rng.sample(b.uniform)).collect()
    }

    /// A sampling function for [`run_campaign`](super::run_campaign) drawing
    /// [`ParameterBounds::sample_uniform`] for every run.
    pub fn uniform_sampler(&self) -> impl Fn(&mut ChaCha8Rng, usize) -> Vec<f64> + Sync + '_ {
        move |rng, _run| self.sample_uniform(rng)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_rng_depends_on_the_seed_and_the_run() {
        let draw = |seed, run| run_rng(seed, run).random::<u64>();
        assert_eq!(draw(7, 3), draw(7, 3));
        assert_ne!(draw(7, 3), draw(7, 4));
        assert_ne!(draw(7, 3), draw(8, 3));
    }

    #[test]
    fn accessors_report_the_validated_entries() {
        let bounds = ParameterBounds::new(&[("a", -1.0, 2.0), ("b", 3.0, 3.0)]).unwrap();
        assert_eq!(bounds.n_parameters(), 2);
        assert_eq!(bounds.names().collect::<Vec<_>>(), ["a", "b"]);
        assert_eq!(bounds.lower(), [-1.0, 3.0]);
        assert_eq!(bounds.upper(), [2.0, 3.0]);
        assert_eq!(bounds.index_of("b"), Some(1));
        assert_eq!(bounds.index_of("c"), None);
    }
}
