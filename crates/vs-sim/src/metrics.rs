//! Metrics of a run, computed from trace columns: the sliding-mode quantities of both
//! papers (reaching time of S, the band |S| stays in after reaching, switching frequency and
//! chattering amplitude of the control), tracking error integrals (paper A: `xm − xp`), and
//! settling time.
//!
//! Definitions (samples `t_k`, values `s_k`, `u_k` of the recorded, possibly decimated trace):
//!
//! - reaching time: the first `t_k` with `|s_k| ≤ band`;
//! - sliding band: `max |s_k|` over `t_k ≥` reaching time;
//! - switching frequency: the number of sign changes of u (zeros skipped) after reaching,
//!   divided by the time from reaching to the end;
//! - chattering: the peak-to-peak of u after reaching, and the RMS of its high-frequency
//!   part `u_k − ū_k`, with `ū_k` the mean of u over the samples within `±window/2` of `t_k`
//!   (clipped to the after-reaching part). A window of several switching periods leaves in
//!   `ū` the equivalent control and removes the switching;
//! - tracking: `max |e|`, `RMS = sqrt(∫e² dt / T)`, `IAE = ∫|e| dt`, `ITAE = ∫ t |e| dt`,
//!   trapezoidal rule over the samples;
//! - settling time: the first `t_k` after which `|y − y_final| ≤ band` holds to the end.
//!
//! A quantity that is undefined for this run (S never reached the band) is `None`: it is an
//! outcome, not an error.

use crate::SimError;

/// Sliding-mode metrics of one channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingMetrics {
    /// First time `|S| ≤ band`; `None` if never.
    pub reaching_time: Option<f64>,
    /// `max |S|` from the reaching time on.
    pub sliding_band: Option<f64>,
    /// Sign changes of the sliding variable per second after reaching — the switching of
    /// `sgn(S)` — (`None` if not reached or if reaching happens at the last sample).
    pub switching_frequency: Option<f64>,
    /// Peak-to-peak of the control after reaching.
    pub control_peak_to_peak: Option<f64>,
    /// RMS of the control's high-frequency part after reaching.
    pub control_high_frequency_rms: Option<f64>,
}

/// Settings of [`sliding_metrics`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingMetricsOptions {
    /// The band |S| ≤ band that counts as reached (> 0).
    pub band: f64,
    /// The window (seconds, > 0) of the moving mean removed from the control to obtain its
    /// high-frequency part.
    pub window: f64,
    /// Reserved for options to come: build with `..Default::default()` or a constructor.
    #[doc(hidden)]
    pub non_exhaustive: vs_design::NonExhaustive,
}

impl SlidingMetricsOptions {
    /// The band |S| ≤ `band` that counts as reached and the `window` (seconds) of the moving
    /// mean removed from the control; both are checked by [`sliding_metrics`].
    pub fn new(band: f64, window: f64) -> Self {
        Self {
            band,
            window,
            non_exhaustive: vs_design::NonExhaustive::default(),
        }
    }
}

/// Tracking-error integrals of one channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingMetrics {
    /// `max |e|`.
    pub max_abs: f64,
    /// `sqrt(∫ e² dt / T)`.
    pub rms: f64,
    /// `∫ |e| dt`.
    pub iae: f64,
    /// `∫ t |e| dt`.
    pub itae: f64,
}

/// The ends of a series accepted by [`check_series`].
#[derive(Debug, Clone, Copy)]
struct SeriesEnds {
    /// The first sample time.
    t_first: f64,
    /// The last sample time.
    t_last: f64,
    /// The first value.
    first_value: f64,
}

/// Checks that `values` has one sample per time, at least two samples and strictly
/// increasing times, and returns the ends of the series.
fn check_series(t: &[f64], values: &[f64]) -> Result<SeriesEnds, SimError> {
    if values.len() != t.len() {
        return Err(SimError::LengthMismatch {
            what: "samples and times",
            expected: t.len(),
            found: values.len(),
        });
    }
    let (&[t_first, .., t_last], &[first_value, ..]) = (t, values) else {
        return Err(SimError::LengthMismatch {
            what: "samples (at least 2)",
            expected: 2,
            found: t.len(),
        });
    };
    for (previous, &next) in t.iter().zip(t.iter().skip(1)) {
        if next.partial_cmp(previous) != Some(core::cmp::Ordering::Greater) {
            return Err(SimError::InvalidParameter {
                name: "sample time",
                value: next,
                requirement: "strictly increasing",
            });
        }
    }
    Ok(SeriesEnds {
        t_first,
        t_last,
        first_value,
    })
}

fn positive(name: &'static str, value: f64) -> Result<(), SimError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SimError::InvalidParameter {
            name,
            value,
            requirement: "finite and positive",
        })
    }
}

/// The sliding-mode metrics of the sliding variable `s` and the control `u` sampled at `t`.
///
/// # Errors
/// [`SimError::LengthMismatch`] for series of different lengths or fewer than 2 samples;
/// [`SimError::InvalidParameter`] for times not strictly increasing or a non-positive band
/// or window.
pub fn sliding_metrics(
    t: &[f64],
    s: &[f64],
    u: &[f64],
    config: &SlidingMetricsOptions,
) -> Result<SlidingMetrics, SimError> {
    let ends = check_series(t, s)?;
    check_series(t, u)?;
    positive("band", config.band)?;
    positive("window", config.window)?;
    let reaching = t
        .iter()
        .zip(s)
        .enumerate()
        .find_map(|(k, (&t_k, v))| (v.abs() <= config.band).then_some((k, t_k)));
    let Some((reached, reaching_time)) = reaching else {
        return Ok(SlidingMetrics {
            reaching_time: None,
            sliding_band: None,
            switching_frequency: None,
            control_peak_to_peak: None,
            control_high_frequency_rms: None,
        });
    };
    // Invariant: `check_series` gave t, s and u one length, and `reached` indexes t.
    #[allow(clippy::indexing_slicing)]
    let (t_after, s_after, u_after) = (&t[reached..], &s[reached..], &u[reached..]);
    let sliding_band = s_after.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let duration = ends.t_last - reaching_time;
    // The switching term is sgn(S): count the sign changes of S (the control itself may keep
    // one sign when the equivalent control exceeds the switching amplitude).
    let mut changes = 0usize;
    let mut last_sign = 0.0;
    for &v in s_after {
        if v != 0.0 {
            let sign = v.signum();
            if last_sign != 0.0 && sign != last_sign {
                changes += 1;
            }
            last_sign = sign;
        }
    }
    let switching_frequency = (duration > 0.0).then(|| changes as f64 / duration);
    let (low, high) = u_after
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    Ok(SlidingMetrics {
        reaching_time: Some(reaching_time),
        sliding_band: Some(sliding_band),
        switching_frequency,
        control_peak_to_peak: Some(high - low),
        control_high_frequency_rms: Some(high_frequency_rms(t_after, u_after, config.window)),
    })
}

/// RMS over the samples of `u_k − mean(u over |t − t_k| ≤ window/2)`, by prefix sums: the
/// window `[lo, hi)` only moves right, and each end carries the sum of u before it.
fn high_frequency_rms(t: &[f64], u: &[f64], window: f64) -> f64 {
    let half = window / 2.0;
    let mut lows = t.iter().zip(u).peekable();
    let mut highs = lows.clone();
    let (mut lo, mut hi) = (0usize, 0usize);
    let (mut prefix_lo, mut prefix_hi) = (0.0, 0.0);
    let mut sum_sq = 0.0;
    for (&t_k, &u_k) in t.iter().zip(u) {
        while let Some((_, &u_j)) = lows.next_if(|&(&t_j, _)| t_j < t_k - half) {
            lo += 1;
            prefix_lo += u_j;
        }
        while let Some((_, &u_j)) = highs.next_if(|&(&t_j, _)| t_j <= t_k + half) {
            hi += 1;
            prefix_hi += u_j;
        }
        // lo ≤ k < hi: sample k lies in its own window.
        let mean = (prefix_hi - prefix_lo) / (hi - lo) as f64;
        sum_sq += (u_k - mean).powi(2);
    }
    (sum_sq / u.len() as f64).sqrt()
}

/// The tracking metrics of the error `e` sampled at `t`.
///
/// # Errors
/// As [`sliding_metrics`] for the series.
pub fn tracking_metrics(t: &[f64], e: &[f64]) -> Result<TrackingMetrics, SimError> {
    let ends = check_series(t, e)?;
    let max_abs = e.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let (mut sq, mut iae, mut itae) = (0.0, 0.0, 0.0);
    let times = t.iter().zip(t.iter().skip(1));
    let errors = e.iter().zip(e.iter().skip(1));
    for ((&t_prev, &t_k), (&e_prev, &e_k)) in times.zip(errors) {
        let dt = t_k - t_prev;
        sq += 0.5 * dt * (e_k.powi(2) + e_prev.powi(2));
        iae += 0.5 * dt * (e_k.abs() + e_prev.abs());
        itae += 0.5 * dt * (t_k * e_k.abs() + t_prev * e_prev.abs());
    }
    let span = ends.t_last - ends.t_first;
    Ok(TrackingMetrics {
        max_abs,
        rms: (sq / span).sqrt(),
        iae,
        itae,
    })
}

/// The first time after which `|y − final_value| ≤ band` holds to the end of the trace;
/// `None` when the last sample is outside the band.
///
/// # Errors
/// As [`sliding_metrics`] for the series; [`SimError::InvalidParameter`] for a band that is
/// not finite and positive.
pub fn settling_time(
    t: &[f64],
    y: &[f64],
    final_value: f64,
    band: f64,
) -> Result<Option<f64>, SimError> {
    let ends = check_series(t, y)?;
    positive("band", band)?;
    let outside = |v: f64| (v - final_value).abs() > band;
    match y.iter().rposition(|&v| outside(v)) {
        None => Ok(Some(ends.t_first)),
        // The sample after the last one outside; none when that is the last sample.
        Some(last) => Ok(t.get(last + 1).copied()),
    }
}

/// The settling time into the band `fraction · |final_value − y(0)|` (the usual 2 % band
/// with `fraction = 0.02`).
///
/// # Errors
/// As [`settling_time`]; [`SimError::InvalidParameter`] for a non-positive fraction or a
/// zero step `final_value = y(0)`.
pub fn settling_time_relative(
    t: &[f64],
    y: &[f64],
    final_value: f64,
    fraction: f64,
) -> Result<Option<f64>, SimError> {
    let ends = check_series(t, y)?;
    positive("fraction", fraction)?;
    let step = (final_value - ends.first_value).abs();
    positive("step size |final − initial|", step)?;
    settling_time(t, y, final_value, fraction * step)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, h: f64) -> Vec<f64> {
        (0..n).map(|k| k as f64 * h).collect()
    }

    #[test]
    fn tracking_integrals_of_a_decaying_exponential() {
        // e(t) = e^{−t} on [0, 10]: ∫|e| = 1 − e^{−10}, ∫ t|e| = 1 − 11 e^{−10},
        // ∫ e² = (1 − e^{−20})/2. Trapezoid error with h = 1e-3 is h²/12 · |f'| ≈ 1e-7.
        let t = grid(10_001, 1e-3);
        let e: Vec<f64> = t.iter().map(|t| (-t).exp()).collect();
        let m = tracking_metrics(&t, &e).unwrap();
        assert_eq!(m.max_abs, 1.0);
        assert!((m.iae - (1.0 - (-10.0_f64).exp())).abs() < 1e-6);
        assert!((m.itae - (1.0 - 11.0 * (-10.0_f64).exp())).abs() < 1e-6);
        let rms = ((1.0 - (-20.0_f64).exp()) / 2.0 / 10.0).sqrt();
        assert!((m.rms - rms).abs() < 1e-6);
    }

    #[test]
    fn settling_time_of_a_first_order_step() {
        // y = 1 − e^{−t}: inside the 2 % band from t = ln 50 ≈ 3.912 on; h = 1e-3 bounds
        // the discretisation of the answer.
        let t = grid(10_001, 1e-3);
        let y: Vec<f64> = t.iter().map(|t| 1.0 - (-t).exp()).collect();
        let ts = settling_time_relative(&t, &y, 1.0, 0.02).unwrap().unwrap();
        assert!((ts - 50.0_f64.ln()).abs() <= 1e-3);
        assert_eq!(settling_time(&t, &y, 2.0, 0.1).unwrap(), None);
        assert_eq!(settling_time(&t, &y, 0.5, 1.0).unwrap(), Some(0.0));
    }

    #[test]
    fn sliding_metrics_of_a_synthetic_square_wave() {
        // S decays linearly from 1 to 0 at t = 1, then switches between ∓0.01 every 0.05 s
        // (20 sign changes per second); u = −200 S is the matching ±2 square wave around a
        // mean of 0 (before t = 1, u = −2).
        let h = 1e-3;
        let t = grid(3001, h);
        let s: Vec<f64> = t
            .iter()
            .map(|&t| {
                if t < 1.0 {
                    1.0 - t
                } else if ((t - 1.0) / 0.05 + 1e-9).floor() as i64 % 2 == 0 {
                    -0.01
                } else {
                    0.01
                }
            })
            .collect();
        let u: Vec<f64> = t
            .iter()
            .zip(&s)
            .map(|(&t, &s)| if t < 1.0 { -2.0 } else { -200.0 * s })
            .collect();
        let config = SlidingMetricsOptions::new(0.02, 0.5);
        let m = sliding_metrics(&t, &s, &u, &config).unwrap();
        // |1 − t| ≤ 0.02 first at t = 0.98 (within one sample).
        assert!((m.reaching_time.unwrap() - 0.98).abs() <= 1.5 * h);
        // The largest |S| after reaching is S at the reaching sample, within one sample
        // (slope 1, h = 1e-3) below the band.
        let sliding_band = m.sliding_band.unwrap();
        assert!(
            sliding_band <= 0.02 && sliding_band >= 0.02 - 1.5 * h,
            "{sliding_band}"
        );
        // 40 switches in the 2 s after t = 1, plus the one at t = 1 after reaching at 0.98.
        let f = m.switching_frequency.unwrap();
        assert!((f - 41.0 / 2.02).abs() < 0.1, "{f}");
        assert_eq!(m.control_peak_to_peak, Some(4.0));
        // The RMS of a ±2 square wave about its (nearly zero) mean is 2.
        let rms = m.control_high_frequency_rms.unwrap();
        assert!((rms - 2.0).abs() < 0.05, "{rms}");
        let never = sliding_metrics(&t, &s, &u, &SlidingMetricsOptions::new(1e-3, 0.5)).unwrap();
        assert_eq!(never.reaching_time, None);
        assert_eq!(never.sliding_band, None);
    }

    #[test]
    fn bad_series_are_refused() {
        let t = [0.0, 1.0, 1.0];
        assert!(matches!(
            tracking_metrics(&t, &[0.0; 3]),
            Err(SimError::InvalidParameter {
                name: "sample time",
                ..
            })
        ));
        assert!(matches!(
            tracking_metrics(&[0.0, 1.0], &[0.0; 3]),
            Err(SimError::LengthMismatch { .. })
        ));
        assert!(matches!(
            tracking_metrics(&[0.0], &[0.0]),
            Err(SimError::LengthMismatch { .. })
        ));
        let config = SlidingMetricsOptions::new(0.0, 1.0);
        assert!(matches!(
            sliding_metrics(&[0.0, 1.0], &[0.0; 2], &[0.0; 2], &config),
            Err(SimError::InvalidParameter { name: "band", .. })
        ));
        assert!(matches!(
            settling_time_relative(&[0.0, 1.0], &[1.0, 1.0], 1.0, 0.02),
            Err(SimError::InvalidParameter { .. })
        ));
    }
}
