//! The describing functions against the Fourier integral of the simulated elements
//! (paper A, Appendix I; textbook closed forms for dead zone and saturation; the loop-area
//! identity for the extended hysteresis of paper B).

use core::f64::consts::PI;

use num_complex::Complex64;

use vs_plant::describing_function::{
    BacklashSine, FirstOrderFit, FourierOptions, backlash_operating_point, describing_function,
};
use vs_plant::nonlinear::{
    Backlash, DeadZone, Hysteresis, HysteresisCoefficients, HysteresisParams, Saturation,
};

const SAMPLES: usize = 1 << 14;

pub(crate) fn config() -> FourierOptions {
    FourierOptions {
        samples_per_period: SAMPLES,
        transient_periods: 1,
        ..Default::default()
    }
}

/// A bound on the trapezoid-rule error in `N = (b1 + j a1)/M` for a piecewise-linear
/// output sampled exactly at N points per period (h = 2π/N).
///
/// The integrand `g = u sin θ` (or `u cos θ`) is C² between kinks with
/// `|g''| ≤ |u| + 2|u'| + |u''| ≤ u_max + 3 s M` (s the largest slope of the element, so
/// `|u'| ≤ s M`, `|u''| ≤ s M`), giving the composite error `2π h²/12 · max|g''|`; each of
/// the `kinks` sample intervals holding a jump J ≤ s M of `g'` adds at most `J h²/8`. Both
/// b1 and a1 carry this error over π, hence `√2/(π M)` on the complex gain. A factor 2
/// covers the neglected `O(h³)` terms.
pub(crate) fn trapezoid_bound(u_max: f64, slope: f64, amplitude: f64, kinks: f64) -> f64 {
    let h = 2.0 * PI / SAMPLES as f64;
    let smooth = 2.0 * PI * h * h / 12.0 * (u_max + 3.0 * slope * amplitude);
    let kinked = kinks * slope * amplitude * h * h / 8.0;
    2.0 * 2.0_f64.sqrt() / (PI * amplitude) * (smooth + kinked)
}

const RATIOS: [f64; 16] = [
    1.001, 1.003, 1.01, 1.03, 1.1, 1.3, 1.5, 2.0, 2.5, 3.0, 5.0, 10.0, 30.0, 100.0, 300.0, 1000.0,
];

/// The closed form (with the corrected quadrature term) against the Fourier integral of the
/// simulated play operator, from M → D⁺ to M ≫ D. Prints the worst relative error.
#[test]
fn backlash_closed_form_matches_the_simulated_play_operator() {
    let (d, m) = (0.2, 1.5);
    let mut worst = (0.0, 0.0);
    for ratio in RATIOS {
        let amplitude = ratio * d;
        let exact = BacklashSine {
            half_width: d,
            slope: m,
            amplitude,
        }
        .describing_function()
        .unwrap();
        let mut play = Backlash::new(d, m, 0.0, 0.0).unwrap();
        let numerical = describing_function(&mut play, amplitude, config()).unwrap();
        // Output ≤ m (M − D), slope m, two kinks per period (where the flanks engage; the
        // holds start at the input extrema with zero slope).
        let bound = trapezoid_bound(m * amplitude, m, amplitude, 2.0);
        let error = (exact - numerical).norm();
        assert!(
            error <= bound,
            "M/D = {ratio}: |ΔN| = {error:e} > {bound:e}"
        );
        // Backlash is a lag: both agree on the sign.
        assert!(exact.im < 0.0 && numerical.im < 0.0, "M/D = {ratio}");
        let relative = error / numerical.norm();
        println!(
            "M/D = {ratio:>7}: N = {:.12} {:+.12}j, Fourier {:.12} {:+.12}j, rel. error {relative:.2e}",
            exact.re, exact.im, numerical.re, numerical.im
        );
        if relative > worst.0 {
            worst = (relative, ratio);
        }
    }
    println!(
        "worst relative error of the closed form against the Fourier integral (N = {SAMPLES}): \
         {:.2e} at M/D = {}",
        worst.0, worst.1
    );
}

/// The paper's printed quadrature term `A1 = (2D/(πM)) (2D/M − 1) M` disagrees with the
/// simulated element: its sign flips at M = 2D, the simulation's does not.
#[test]
fn printed_quadrature_term_is_wrong() {
    let d = 1.0;
    let amplitude = 4.0; // 2D/M = 1/2
    let printed_a1_over_m = (2.0 * d / (PI * amplitude)) * (2.0 * d / amplitude - 1.0);
    let mut play = Backlash::new(d, 1.0, 0.0, 0.0).unwrap();
    let numerical = describing_function(&mut play, amplitude, config()).unwrap();
    // Printed: −1/(4π) ≈ −0.0796; simulated: −(4/π)(1/4)(3/4) ≈ −0.2387.
    assert!((printed_a1_over_m - numerical.im).abs() > 0.1);
    let amplitude = 1.5; // 2D/M = 4/3 > 1: the printed term turns positive (a lead)
    let printed_a1_over_m = (2.0 * d / (PI * amplitude)) * (2.0 * d / amplitude - 1.0);
    let numerical = describing_function(&mut play, amplitude, config()).unwrap();
    assert!(printed_a1_over_m > 0.0 && numerical.im < 0.0);
}

/// The extended hysteresis in its backlash case gets the same describing function.
#[test]
fn hysteresis_backlash_case_matches_the_closed_form() {
    let (d, m) = (0.5, 2.0);
    let params = HysteresisParams::backlash(m, d).unwrap();
    for ratio in [1.01, 2.0, 50.0] {
        let amplitude = ratio * d;
        let mut h = Hysteresis::new(params, 0.0, 0.0).unwrap();
        let numerical = describing_function(&mut h, amplitude, config()).unwrap();
        let exact = BacklashSine {
            half_width: d,
            slope: m,
            amplitude,
        }
        .describing_function()
        .unwrap();
        let bound = trapezoid_bound(m * amplitude, m, amplitude, 2.0);
        assert!((exact - numerical).norm() <= bound);
    }
}

/// A general loop, driven beyond all its corners, traces the major loop; the quadrature
/// part is then fixed by the loop area: `∮ u dv = π M a1`, so `Im N = −Area/(π M²)`, with the
/// area of the quadrilateral `P_bl P_br P_tr P_tl` from the shoelace formula.
#[test]
fn hysteresis_quadrature_part_is_the_loop_area() {
    let k = HysteresisCoefficients {
        m_t: 0.2,
        m_l: 1.5,
        m_r: 1.0,
        m_b: 0.1,
        m_s: 0.5,
        m_i: 0.7,
        c_t: 1.0,
        c_l: -0.5,
        c_r: 0.5,
        c_b: -1.0,
    };
    let params = HysteresisParams::new(k).unwrap();
    let c = params.corners().unwrap();
    let polygon = [c.bottom_left, c.bottom_right, c.top_right, c.top_left];
    let area = 0.5
        * (0..4)
            .map(|i| {
                let (p, q) = (polygon[i], polygon[(i + 1) % 4]);
                p.v * q.u - q.v * p.u
            })
            .sum::<f64>();
    for amplitude in [4.0, 10.0] {
        let mut h = Hysteresis::new(params, 0.0, params.ascending(0.0)).unwrap();
        let numerical = describing_function(&mut h, amplitude, config()).unwrap();
        let expected = -area / (PI * amplitude * amplitude);
        // Outputs up to about 6, slopes ≤ 1.5, six kinks (the corners, P_tr and P_bl twice).
        let bound = trapezoid_bound(8.0, 1.5, amplitude, 6.0);
        assert!(
            (numerical.im - expected).abs() <= bound,
            "M = {amplitude}: {} vs {expected}",
            numerical.im
        );
    }
}

/// Textbook describing functions of the memoryless elements against the numerical one.
#[test]
fn dead_zone_and_saturation_match_textbook_forms() {
    let (c, m) = (0.4, 1.7);
    let mut dz = DeadZone::new(-c, c, m, m).unwrap();
    let mut sat = Saturation::with_slope(-m * c, m * c, m).unwrap();
    for ratio in [1.001, 1.1, 2.0, 10.0, 1000.0] {
        let amplitude = ratio * c;
        let r = c / amplitude;
        let shape = (2.0 / PI) * (r.asin() + r * (1.0 - r * r).sqrt());
        // Dead zone: N = m (1 − shape); saturation at input c: N = m shape.
        let dz_exact = Complex64::new(m * (1.0 - shape), 0.0);
        let sat_exact = Complex64::new(m * shape, 0.0);
        let dz_num = describing_function(&mut dz, amplitude, config()).unwrap();
        let sat_num = describing_function(&mut sat, amplitude, config()).unwrap();
        // Four kinks per period, |u| ≤ m M.
        let bound = trapezoid_bound(m * amplitude, m, amplitude, 4.0);
        assert!(
            (dz_exact - dz_num).norm() <= bound,
            "dead zone at M/c = {ratio}"
        );
        assert!(
            (sat_exact - sat_num).norm() <= bound,
            "saturation at M/c = {ratio}"
        );
    }
}

/// The first-order fit reproduces N at ω, and its inverse returns D/M and ω.
#[test]
fn first_order_fit_round_trips() {
    let m = 1.3;
    for ratio in [0.02, 0.1, 0.3, 0.5, 0.7, 0.9, 0.98] {
        for omega in [0.5, 10.0, 377.0] {
            let fit = BacklashSine {
                half_width: ratio,
                slope: m,
                amplitude: 1.0,
            }
            .first_order_fit(omega)
            .unwrap();
            let n = BacklashSine {
                half_width: ratio,
                slope: m,
                amplitude: 1.0,
            }
            .describing_function()
            .unwrap();
            // Magnitude K/√(1 + ω²T²) and phase −atan(ωT) reproduce N.
            let magnitude = fit.gain / (1.0 + (omega * fit.time_constant).powi(2)).sqrt();
            let phase = -(omega * fit.time_constant).atan();
            assert!((magnitude - n.norm()).abs() < 1e-14 * m);
            assert!((phase - n.arg()).abs() < 1e-13);
            let point = backlash_operating_point(fit, m).unwrap();
            // Bisection to 1e-15 in r; the gain map is flat (dK/dr ≈ 0) only as r → 0,
            // where an error δK ~ 1e-16 moves r by δK/|dK/dr|, still below 1e-9 at r = 0.02.
            assert!(
                (point.ratio - ratio).abs() < 1e-9,
                "r = {ratio}: {}",
                point.ratio
            );
            assert!(
                (point.omega - omega).abs() < 1e-7 * omega,
                "ω = {omega}: {}",
                point.omega
            );
        }
    }
}

/// The inverse relies on `r ↦ K/m` strictly decreasing and `r ↦ ωT` strictly increasing.
#[test]
fn first_order_fit_is_monotone_in_the_ratio() {
    let mut previous = FirstOrderFit {
        gain: 1.0,
        time_constant: 0.0,
    };
    for i in 1..20_000 {
        let r = f64::from(i) / 20_000.0;
        let fit = BacklashSine {
            half_width: r,
            slope: 1.0,
            amplitude: 1.0,
        }
        .first_order_fit(1.0)
        .unwrap();
        assert!(fit.gain < previous.gain, "K not decreasing at r = {r}");
        assert!(
            fit.time_constant > previous.time_constant,
            "ωT not increasing at r = {r}"
        );
        previous = fit;
    }
}

/// Property: over random half-widths, slopes and amplitudes the closed form stays within the
/// trapezoid bound of the Fourier integral of the simulated play operator (seeded).
#[test]
fn backlash_closed_form_matches_fourier_on_random_cases() {
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: 48,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[11; 32]),
    );
    let cases = (0.01f64..10.0, 0.1f64..10.0, 0.0f64..3.0);
    runner
        .run(&cases, |(d, m, log_ratio)| {
            // M/D from 1.001 to 1000, log-uniform.
            let ratio = 1.001 * 10f64.powf(log_ratio);
            let amplitude = ratio * d;
            let exact = BacklashSine {
                half_width: d,
                slope: m,
                amplitude,
            }
            .describing_function()
            .unwrap();
            let mut play = Backlash::new(d, m, 0.0, 0.0).unwrap();
            let numerical = describing_function(&mut play, amplitude, config()).unwrap();
            let bound = trapezoid_bound(m * amplitude, m, amplitude, 2.0);
            prop_assert!(
                (exact - numerical).norm() <= bound,
                "D = {d}, m = {m}, M/D = {ratio}: |ΔN| = {:e} > {bound:e}",
                (exact - numerical).norm()
            );
            Ok(())
        })
        .unwrap();
}

/// A gap small against the amplitude (r = D/M → 0): the in-phase gain is
/// `1 − 16/(3π) r^{3/2} + O(r^{5/2})` (expand `π/2 + asin x + x √(1 − x²)` with `x = 1 − 2r`),
/// so it never exceeds m and differs from m by less than an ulp for r ≤ 1e-10. Evaluating
/// `2 asin √(1 − r)` there (asin at 1, where its derivative is unbounded) gave errors of
/// 3e-9 · m and `Re N > m` (found by the `nonlinear_elements` fuzz target, where a slope
/// m = 1.6759765625e-19 gave Re N = 1.6759765630e-19).
#[test]
fn backlash_gain_is_accurate_for_a_small_gap() {
    for r in [1e-16, 3e-16, 1e-14, 3e-13, 1e-12, 1e-10, 1e-8, 1e-6] {
        let n = BacklashSine {
            half_width: r,
            slope: 1.0,
            amplitude: 1.0,
        }
        .describing_function()
        .unwrap();
        let reference = 1.0 - 16.0 / (3.0 * PI) * r.powf(1.5);
        let tail = r.powf(2.5) * 10.0;
        assert!(n.re <= 1.0, "Re N = {} above m at r = {r}", n.re);
        assert!(
            (n.re - reference).abs() <= 4.0 * f64::EPSILON + tail,
            "Re N = {} at r = {r}, series {reference}",
            n.re
        );
        // The quadrature part −(4/π) r (1 − r) has no cancellation.
        let quadrature = -4.0 / PI * r * (1.0 - r);
        assert!((n.im - quadrature).abs() <= 4.0 * f64::EPSILON * quadrature.abs());
    }
}
