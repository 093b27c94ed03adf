//! The observer gain L chosen to minimise the influence of the sensor and actuator
//! uncertainty on the estimation error (derivation, sections 11 and 12).
//!
//! [`InfluenceObjective::PeakGains`] is the weighted sum of the peak (L1) gains from δ_y and
//! δ_u to the term `A21 e` that enters ẏ,
//!
//! ```text
//! J(L) = Σ_i Σ_j (G_y(L))_ij w_y,j + (G_u(L))_ij w_u,j,
//! G_y(L) = ∫₀^∞ |A21 e^{A(L)t} B_y(L)| dt,   G_u(L) = ∫₀^∞ |A21 e^{A(L)t} B_u(L)| dt,
//! ```
//!
//! which with the weights `w_y = sup δ̄_y`, `w_u = δ̄_u` is the sum over the outputs of the
//! constant forced bound `G_y δ̄_y + G_u δ̄_u`. [`InfluenceObjective::BoundPeak`] is the
//! largest value over time of the whole bound Ξ on the unknown part of ẏ, the initial-error
//! term through `ε0(L) = r0 + ‖L‖ ‖w_y‖` and the direct term `|A22 − A21 L| w_y` included,
//!
//! ```text
//! J_Ξ(L) = Σ_i sup_{t ≥ 0} Ξ_i(t),
//! Ξ_i(t) = ε0(L) ‖(A21 e^{A(L)t})_i‖₂ + F_i(t) + (|A22 − A21 L| w_y)_i,
//! ```
//!
//! with the forced part `F(t) = G_y w_y + G_u w_u` ([`ForcedTerm::Constant`]) or its
//! growth from an empty history `F(t) = ∫₀^t |A21 e^{A(L)s} B_y| w_y + |A21 e^{A(L)s} B_u| w_u
//! ds` ([`ForcedTerm::Accumulated`]). Either is minimised over every entry of L (for m > 1,
//! where L is not fixed by its poles, all (n − m) m entries are free) by Nelder–Mead with
//! restarts from the given gain; a candidate whose A(L) is not Hurwitz, or with an entry
//! beyond the search bound, has objective +∞.

use faer::{Mat, MatRef};

use vs_design::expm::matrix_exponential;

use super::coordinates::OutputCoordinates;
use super::observer::ReducedOrderObserver;
use crate::ControlError;

/// How the forced part of the bound enters [`InfluenceObjective::BoundPeak`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ForcedTerm {
    /// The peak gains times the weights from t = 0, `G_y w_y + G_u w_u`: the constant
    /// bounds of the design. The default.
    #[default]
    Constant,
    /// The forced bound of a run whose sensor and actuator bounds sit at the weights from
    /// t = 0, `∫₀^t |A21 e^{A(L)s} B_y| w_y + |A21 e^{A(L)s} B_u| w_u ds`, growing to the
    /// constant one: the history-dependent bounds for the worst history.
    Accumulated,
}

/// What [`influence_optimal_gain`] minimises (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum InfluenceObjective {
    /// The weighted peak gains J(L). The default.
    #[default]
    PeakGains,
    /// The largest value over time of the bound Ξ, summed over the outputs, with the
    /// initial-error and direct terms.
    BoundPeak {
        /// `r0 ≥ ‖x1(0)‖₂`, the start of ε0 (as the design's `initial_state_bound`).
        initial_state_bound: f64,
        /// Constant or accumulated forced part.
        forced: ForcedTerm,
    },
}

/// Options of [`influence_optimal_gain`], with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainSearchOptions {
    /// The objective. Default [`InfluenceObjective::PeakGains`].
    pub objective: InfluenceObjective,
    /// The first simplex's edge, relative to `max(1, |L_ij|)` of the start. Default 0.2.
    pub initial_step: f64,
    /// Bound on every entry `|L_ij|` of the candidates. Default 1e3.
    pub gain_bound: f64,
    /// Relative tolerance on the objective and the simplex size. Default 1e-10.
    pub tolerance: f64,
    /// Most objective evaluations. Default 20 000.
    pub max_evaluations: usize,
    /// Most restarts from the best point. Default 8.
    pub max_restarts: usize,
    /// Reserved for options to come: build with `..Default::default()`.
    #[doc(hidden)]
    pub non_exhaustive: vs_design::NonExhaustive,
}

impl Default for GainSearchOptions {
    /// Peak gains, step 0.2, bound 1e3, tolerance 1e-10, 20 000 evaluations, 8 restarts.
    fn default() -> Self {
        Self {
            objective: InfluenceObjective::PeakGains,
            initial_step: 0.2,
            gain_bound: 1e3,
            tolerance: 1e-10,
            max_evaluations: 20_000,
            max_restarts: 8,
            non_exhaustive: vs_design::NonExhaustive::default(),
        }
    }
}

/// The result of the search.
#[derive(Debug, Clone)]
pub struct InfluenceOptimalGain {
    /// The observer at the best gain found.
    pub observer: ReducedOrderObserver,
    /// The objective at the best gain.
    pub objective: f64,
    /// The objective at the starting gain.
    pub start_objective: f64,
    /// Objective evaluations used.
    pub evaluations: usize,
    /// Whether the last restart improved J by less than the tolerance (false when the
    /// evaluation budget ran out first).
    pub converged: bool,
}

/// The weighted influence objective J(L) of the observer (module documentation), from the
/// same quadrature as [`ReducedOrderObserver::influence`].
///
/// # Errors
/// [`ControlError::ChannelCountMismatch`] when a weight list does not have m entries;
/// [`ControlError::InvalidParameter`] naming `influence weight` for a negative or non-finite
/// weight; the errors of [`ReducedOrderObserver::influence`].
pub fn influence_objective(
    observer: &ReducedOrderObserver,
    sensor_weights: &[f64],
    actuator_weights: &[f64],
) -> Result<f64, ControlError> {
    let m = observer.b_y().ncols();
    check_weights(m, sensor_weights, actuator_weights)?;
    weighted(observer, sensor_weights, actuator_weights)
}

/// The objective of `objective` at the observer's gain: J(L) as [`influence_objective`], or
/// `J_Ξ(L)` (module documentation) by the trapezoid rule on a grid of
/// `1 / (200 · max(1, max |λ(A(L))|))` up to where `‖e^{A(L)t}‖` has fallen by 10⁷ (at
/// most 40 000 steps, the step lengthened beyond: for lightly damped A(L) the search trades
/// accuracy for time there).
///
/// # Errors
/// As [`influence_objective`]; [`ControlError::InvalidParameter`] naming
/// `initial_state_bound` when it is negative or not finite; [`ControlError::Design`] when
/// the observer's shapes do not match `coords` or the matrix exponential fails.
pub fn search_objective(
    coords: &OutputCoordinates,
    observer: &ReducedOrderObserver,
    sensor_weights: &[f64],
    actuator_weights: &[f64],
    objective: &InfluenceObjective,
) -> Result<f64, ControlError> {
    let m = observer.b_y().ncols();
    check_weights(m, sensor_weights, actuator_weights)?;
    check_objective(objective)?;
    if coords.n_outputs() != m || coords.n_reduced() != observer.a_l().nrows() {
        return Err(vs_design::DesignError::DimensionMismatch {
            what: "observer against the coordinates",
            expected_rows: coords.n_reduced(),
            expected_cols: coords.n_outputs(),
            rows: observer.a_l().nrows(),
            cols: m,
        }
        .into());
    }
    evaluate(
        coords,
        observer,
        sensor_weights,
        actuator_weights,
        objective,
    )
}

fn check_objective(objective: &InfluenceObjective) -> Result<(), ControlError> {
    if let InfluenceObjective::BoundPeak {
        initial_state_bound,
        ..
    } = *objective
    {
        if !(initial_state_bound.is_finite() && initial_state_bound >= 0.0) {
            return Err(ControlError::InvalidParameter {
                name: "initial_state_bound",
                value: initial_state_bound,
                requirement: "finite and non-negative",
            });
        }
    }
    Ok(())
}

fn evaluate(
    coords: &OutputCoordinates,
    observer: &ReducedOrderObserver,
    w_y: &[f64],
    w_u: &[f64],
    objective: &InfluenceObjective,
) -> Result<f64, ControlError> {
    match *objective {
        InfluenceObjective::PeakGains => weighted(observer, w_y, w_u),
        InfluenceObjective::BoundPeak {
            initial_state_bound,
            forced,
        } => bound_peak(coords, observer, w_y, w_u, initial_state_bound, forced),
    }
}

/// Steps per time constant of the fastest mode in `J_Ξ`'s quadrature.
const BOUND_STEPS_PER_TIME_CONSTANT: f64 = 200.0;
/// `J_Ξ`'s quadrature stops where `‖e^{A(L)t}‖` has fallen by this fraction.
const BOUND_TAIL_FRACTION: f64 = 1e-7;
/// At most this many steps in `J_Ξ`'s quadrature.
const BOUND_MAX_STEPS: usize = 40_000;

/// `J_Ξ(L)`: one pass of the row block `R(t) = A21 e^{A(L)t}` (m × k), advanced by
/// `R(t + h) = R(t) e^{A(L)h}` on flat buffers; `h_y = R B_y`, `h_u = R B_u`.
fn bound_peak(
    coords: &OutputCoordinates,
    observer: &ReducedOrderObserver,
    w_y: &[f64],
    w_u: &[f64],
    r0: f64,
    forced: ForcedTerm,
) -> Result<f64, ControlError> {
    let a_l = observer.a_l();
    let (k, m) = (a_l.nrows(), w_y.len());
    let poles = observer.poles();
    let rate = poles.iter().map(|p| p.norm()).fold(1.0, f64::max);
    let slowest = poles.iter().map(|p| -p.re).fold(f64::INFINITY, f64::min);
    if !(slowest > 0.0 && slowest.is_finite()) {
        return Ok(f64::INFINITY);
    }
    let horizon = BOUND_TAIL_FRACTION.ln().abs() / slowest;
    let steps = ((horizon * BOUND_STEPS_PER_TIME_CONSTANT * rate).ceil() as usize)
        .clamp(1, BOUND_MAX_STEPS);
    let step = horizon / steps as f64;
    let phi = matrix_exponential((a_l * step).as_ref())?;
    let flat = |mat: MatRef<'_, f64>| -> Vec<f64> {
        (0..mat.nrows())
            .flat_map(|i| (0..mat.ncols()).map(move |j| mat[(i, j)]))
            .collect()
    };
    // Row-major copies: Φ (k × k), [B_y B_u] (k × 2m), R (m × k).
    let phi = flat(phi.as_ref());
    let b_y = observer.b_y();
    let b_u = observer.b_u();
    let inputs = Mat::from_fn(
        k,
        2 * m,
        |i, j| {
            if j < m { b_y[(i, j)] } else { b_u[(i, j - m)] }
        },
    );
    let inputs = flat(inputs.as_ref());
    let mut r = flat(coords.a21());
    let mut next = vec![0.0; m * k];
    let gain = observer.gain();
    let w_norm = w_y.iter().map(|w| w * w).sum::<f64>().sqrt();
    let eps0 = r0 + gain.norm_l2() * w_norm;
    let direct = coords.a22() - coords.a21() * gain;
    // Per output: the weighted |h| at the last node, its running integral, the running
    // supremum of the transient (constant forced part) or of the whole (accumulated).
    let mut last = vec![0.0; m];
    let mut integral = vec![0.0; m];
    let mut peak = vec![0.0_f64; m];
    for s in 0..=steps {
        for i in 0..m {
            let row = r.get(i * k..(i + 1) * k).unwrap_or(&[]);
            let mut weighted_h = 0.0;
            for j in 0..2 * m {
                let h: f64 = row
                    .iter()
                    .enumerate()
                    .map(|(c, rc)| rc * inputs.get(c * 2 * m + j).copied().unwrap_or(0.0))
                    .sum();
                let w = if j < m { w_y.get(j) } else { w_u.get(j - m) };
                weighted_h += h.abs() * w.copied().unwrap_or(0.0);
            }
            if let (Some(l), Some(acc)) = (last.get_mut(i), integral.get_mut(i)) {
                if s > 0 {
                    *acc += 0.5 * step * (*l + weighted_h);
                }
                *l = weighted_h;
            }
            let transient = eps0 * row.iter().map(|v| v * v).sum::<f64>().sqrt();
            let value = match forced {
                ForcedTerm::Constant => transient,
                ForcedTerm::Accumulated => transient + integral.get(i).copied().unwrap_or(0.0),
            };
            if let Some(p) = peak.get_mut(i) {
                *p = p.max(value);
            }
        }
        // R ← R Φ.
        for i in 0..m {
            for j in 0..k {
                let v: f64 = (0..k)
                    .map(|c| {
                        r.get(i * k + c).copied().unwrap_or(0.0)
                            * phi.get(c * k + j).copied().unwrap_or(0.0)
                    })
                    .sum();
                if let Some(slot) = next.get_mut(i * k + j) {
                    *slot = v;
                }
            }
        }
        std::mem::swap(&mut r, &mut next);
    }
    let mut total = 0.0;
    for i in 0..m {
        let direct_i: f64 = (0..m)
            .map(|j| direct[(i, j)].abs() * w_y.get(j).copied().unwrap_or(0.0))
            .sum();
        let p = peak.get(i).copied().unwrap_or(0.0);
        total += match forced {
            ForcedTerm::Constant => p + integral.get(i).copied().unwrap_or(0.0),
            ForcedTerm::Accumulated => p,
        } + direct_i;
    }
    Ok(total)
}

fn weighted(
    observer: &ReducedOrderObserver,
    w_y: &[f64],
    w_u: &[f64],
) -> Result<f64, ControlError> {
    let inf = observer.influence()?;
    let (g_y, g_u) = (&inf.output_from_sensor, &inf.output_from_actuator);
    let mut total = 0.0;
    for i in 0..g_y.nrows() {
        for (j, (wy, wu)) in w_y.iter().zip(w_u).enumerate() {
            total += g_y[(i, j)] * wy + g_u[(i, j)] * wu;
        }
    }
    Ok(total)
}

fn check_weights(m: usize, w_y: &[f64], w_u: &[f64]) -> Result<(), ControlError> {
    for (what, list) in [
        ("sensor influence weights", w_y),
        ("actuator influence weights", w_u),
    ] {
        if list.len() != m {
            return Err(ControlError::ChannelCountMismatch {
                what,
                expected: m,
                found: list.len(),
            });
        }
        if let Some(&w) = list.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
            return Err(ControlError::InvalidParameter {
                name: "influence weight",
                value: w,
                requirement: "finite and non-negative",
            });
        }
    }
    if w_y.iter().chain(w_u).all(|w| *w == 0.0) {
        return Err(ControlError::InvalidParameter {
            name: "influence weights (all zero: every L would be optimal)",
            value: 0.0,
            requirement: "at least one positive",
        });
    }
    Ok(())
}

/// Minimises the options' objective (J(L) by default) over the stabilising L, starting from
/// `start` (which must make A(L) Hurwitz, e.g. a pole-placed gain).
///
/// # Errors
/// As [`search_objective`]; the errors of [`ReducedOrderObserver::with_gain`] for the
/// start; [`ControlError::InvalidParameter`] naming the option for an `initial_step` or
/// `gain_bound` that is not finite and positive, a `tolerance` that is not finite and
/// positive, or `max_evaluations` below 2 (n − m) m + 1, and naming `start` when an entry
/// of the start exceeds `gain_bound`.
pub fn influence_optimal_gain(
    coords: &OutputCoordinates,
    start: MatRef<'_, f64>,
    sensor_weights: &[f64],
    actuator_weights: &[f64],
    options: &GainSearchOptions,
) -> Result<InfluenceOptimalGain, ControlError> {
    let (k, m) = (coords.n_reduced(), coords.n_outputs());
    check_weights(m, sensor_weights, actuator_weights)?;
    check_objective(&options.objective)?;
    let dim = k * m;
    for (name, value) in [
        ("initial_step", options.initial_step),
        ("gain_bound", options.gain_bound),
        ("tolerance", options.tolerance),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(ControlError::InvalidParameter {
                name,
                value,
                requirement: "finite and positive",
            });
        }
    }
    if options.max_evaluations < 2 * dim + 1 {
        return Err(ControlError::InvalidParameter {
            name: "max_evaluations",
            value: options.max_evaluations as f64,
            requirement: "at least 2 (n − m) m + 1",
        });
    }
    ReducedOrderObserver::with_gain(coords, start)?;
    let x0: Vec<f64> = (0..dim).map(|p| start[(p % k, p / k)]).collect();
    if let Some(&v) = x0.iter().find(|v| v.abs() > options.gain_bound) {
        return Err(ControlError::InvalidParameter {
            name: "start (an entry beyond gain_bound)",
            value: v,
            requirement: "within gain_bound",
        });
    }
    let mut evaluations = 0_usize;
    let mut eval = |x: &[f64]| -> Result<f64, ControlError> {
        evaluations += 1;
        if x.iter().any(|v| v.is_nan() || v.abs() > options.gain_bound) {
            return Ok(f64::INFINITY);
        }
        let gain = Mat::from_fn(k, m, |i, j| x.get(i + k * j).copied().unwrap_or(0.0));
        match ReducedOrderObserver::with_gain(coords, gain.as_ref()) {
            Ok(obs) => {
                let j = evaluate(
                    coords,
                    &obs,
                    sensor_weights,
                    actuator_weights,
                    &options.objective,
                )?;
                Ok(if j.is_finite() { j } else { f64::INFINITY })
            }
            Err(ControlError::InvalidParameter { .. }) => Ok(f64::INFINITY),
            Err(other) => Err(other),
        }
    };
    let start_objective = eval(&x0)?;
    let mut best = (x0, start_objective);
    let mut converged = false;
    for _ in 0..=options.max_restarts {
        let before = best.1;
        best = nelder_mead(&mut eval, best, options)?;
        if before - best.1 <= options.tolerance * best.1.abs() {
            converged = true;
            break;
        }
    }
    let evaluations_used = evaluations;
    let gain = Mat::from_fn(k, m, |i, j| best.0.get(i + k * j).copied().unwrap_or(0.0));
    let observer = ReducedOrderObserver::with_gain(coords, gain.as_ref())?;
    Ok(InfluenceOptimalGain {
        observer,
        objective: best.1,
        start_objective,
        evaluations: evaluations_used,
        converged: converged && evaluations_used < options.max_evaluations,
    })
}

/// One Nelder–Mead run (reflection 1, expansion 2, contraction ½, shrink ½) from a fresh
/// simplex around `start`, until the spread of the objective and the simplex size fall below
/// the tolerance or the evaluation budget is spent.
fn nelder_mead(
    eval: &mut impl FnMut(&[f64]) -> Result<f64, ControlError>,
    start: (Vec<f64>, f64),
    options: &GainSearchOptions,
) -> Result<(Vec<f64>, f64), ControlError> {
    let dim = start.0.len();
    let mut simplex: Vec<(Vec<f64>, f64)> = vec![start.clone()];
    for p in 0..dim {
        let mut x = start.0.clone();
        if let Some(v) = x.get_mut(p) {
            *v += options.initial_step * v.abs().max(1.0);
        }
        let f = eval(&x)?;
        simplex.push((x, f));
    }
    let mut used = dim + 1;
    let budget = options.max_evaluations / (options.max_restarts + 1).max(1);
    while used < budget.max(2 * dim + 2) {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (lo, hi) = match (simplex.first(), simplex.last()) {
            (Some(a), Some(b)) => (a.clone(), b.clone()),
            _ => break,
        };
        let size = simplex
            .iter()
            .map(|(x, _)| {
                x.iter()
                    .zip(&lo.0)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        let scale = lo.0.iter().map(|v| v.abs()).fold(1.0, f64::max);
        if hi.1 - lo.1 <= options.tolerance * lo.1.abs() && size <= options.tolerance.sqrt() * scale
        {
            break;
        }
        // Centroid of all but the worst.
        let mut centroid = vec![0.0; dim];
        for (x, _) in simplex.iter().take(dim) {
            for (c, v) in centroid.iter_mut().zip(x) {
                *c += v / dim as f64;
            }
        }
        let along = |t: f64| -> Vec<f64> {
            centroid
                .iter()
                .zip(&hi.0)
                .map(|(c, w)| c + t * (c - w))
                .collect()
        };
        let second = simplex.get(dim - 1).map_or(f64::INFINITY, |s| s.1);
        let xr = along(1.0);
        let fr = eval(&xr)?;
        used += 1;
        let replacement = if fr < lo.1 {
            let xe = along(2.0);
            let fe = eval(&xe)?;
            used += 1;
            Some(if fe < fr { (xe, fe) } else { (xr, fr) })
        } else if fr < second {
            Some((xr, fr))
        } else {
            let (xc, fc) = if fr < hi.1 {
                let xc = along(0.5);
                let fc = eval(&xc)?;
                (xc, fc)
            } else {
                let xc = along(-0.5);
                let fc = eval(&xc)?;
                (xc, fc)
            };
            used += 1;
            if fc < fr.min(hi.1) {
                Some((xc, fc))
            } else {
                None
            }
        };
        match replacement {
            Some(p) => {
                if let Some(last) = simplex.last_mut() {
                    *last = p;
                }
            }
            None => {
                for point in simplex.iter_mut().skip(1) {
                    let x: Vec<f64> = point
                        .0
                        .iter()
                        .zip(&lo.0)
                        .map(|(v, b)| b + 0.5 * (v - b))
                        .collect();
                    let f = eval(&x)?;
                    *point = (x, f);
                }
                used += dim;
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    Ok(simplex.into_iter().next().unwrap_or(start))
}
