//! Paper A's closed loop (printed matrices, sampled VSMFC, exact ZOH): invariants of the
//! 1 p.u. step with the computed and the printed C, and with plants perturbed inside the
//! design bounds.

use nalgebra::{SMatrix, SVector};
use vs_design::dense::{from_static, to_static};
use vs_design::expm::matrix_exponential;
use vs_papers::paper_a::scenario::{
    PaperAOptions, SurfaceChoice, paper_a_loop, printed_model, printed_plant, switching_vector,
};
use vs_sim::closed_loop::RunOptions;
use vs_sim::metrics::{SlidingMetricsOptions, sliding_metrics, tracking_metrics};

/// The ideal sliding motion (continuous time, S ≡ 0, u = u_eq with the true matrices) from
/// rest under a constant model input r, solved in closed form with a matrix exponential of
/// the augmented system w = [x_m; x_p; r]. Returns the speed error e2 = x_m2 − x_p2 at `t`.
fn ideal_sliding_speed_error(
    plant: (SMatrix<f64, 5, 5>, SVector<f64, 5>),
    c: [f64; 5],
    r: f64,
    t: f64,
) -> f64 {
    let (ap, bp) = plant;
    let (am, bm) = printed_model();
    let c = SMatrix::<f64, 1, 5>::from_row_slice(&c);
    let cb = (c * bp)[0];
    // u_eq = (CB)⁻¹ C [A_m x_m − A_m x_p + (A_m − A_p) x_p + B_m r] = g_m x_m + g_p x_p + g_r r
    let g_m = c * am / cb;
    let g_p = c * (-ap) / cb;
    let g_r = (c * bm)[0] / cb;
    let mut f = SMatrix::<f64, 11, 11>::zeros();
    f.fixed_view_mut::<5, 5>(0, 0).copy_from(&am);
    f.fixed_view_mut::<5, 1>(0, 10).copy_from(&bm);
    f.fixed_view_mut::<5, 5>(5, 0).copy_from(&(bp * g_m));
    f.fixed_view_mut::<5, 5>(5, 5).copy_from(&(ap + bp * g_p));
    f.fixed_view_mut::<5, 1>(5, 10).copy_from(&(bp * g_r));
    let phi = matrix_exponential(from_static(&(f * t)).as_ref()).unwrap();
    let phi: SMatrix<f64, 11, 11> = to_static("phi", phi.as_ref()).unwrap();
    let mut w0 = SVector::<f64, 11>::zeros();
    w0[10] = r;
    let w = phi * w0;
    w[1] - w[6]
}

struct Outcome {
    reaching: Option<f64>,
    band: Option<f64>,
    speed_error_after: f64,
    speed_error_final: f64,
    speed_error_half: f64,
    gain_max: f64,
    model_speed_final: f64,
}

fn run(config: &PaperAOptions, horizon: f64, settle: f64) -> Outcome {
    let mut sim = paper_a_loop(config).unwrap();
    let trace = sim.run(&RunOptions::new(horizon)).unwrap();
    let t = trace.column("t").unwrap();
    let s = trace.column("S1").unwrap();
    let u = trace.column("u1").unwrap();
    let k = trace.column("k").unwrap();
    let xm2 = trace.column("xm2").unwrap();
    let xp2 = trace.column("xp2").unwrap();
    let gain_max = k.iter().copied().fold(0.0, f64::max);
    let band = 2.0 * gain_max * config.controller_period;
    let m = sliding_metrics(t, s, u, &SlidingMetricsOptions::new(band, 0.01)).unwrap();
    let start = t.iter().position(|&x| x >= settle).unwrap();
    let half = t.iter().position(|&x| x >= 0.5 - 1e-9).unwrap();
    let e: Vec<f64> = xm2[start..]
        .iter()
        .zip(&xp2[start..])
        .map(|(a, b)| a - b)
        .collect();
    let tracking = tracking_metrics(&t[start..], &e).unwrap();
    Outcome {
        reaching: m.reaching_time,
        band: m.sliding_band,
        speed_error_after: tracking.max_abs,
        speed_error_final: *e.last().unwrap(),
        speed_error_half: xm2[half] - xp2[half],
        gain_max,
        model_speed_final: *xm2.last().unwrap(),
    }
}

#[test]
fn computed_c_step_reaches_and_tracks() {
    let config = PaperAOptions::figure_3a().unwrap();
    let o = run(&config, 2.0, 0.5);
    eprintln!(
        "computed C: reaching {:?}, band {:?}, max speed error after 0.5 s {:.3e}, k_max {:.3}, xm2(end) {:.4}",
        o.reaching, o.band, o.speed_error_after, o.gain_max, o.model_speed_final
    );
    let reaching = o.reaching.unwrap();
    // From rest S(0) = 0, so the state starts on the surface; r's step drives it off for at
    // most a few samples before the switching term dominates.
    assert!(reaching < 0.01, "reaching {reaching}");
    // After reaching, the sampled switching keeps |S| within about one sample of the full
    // rate k·T_c (derivation, "Chattering with a sampled controller"); 2 k T_c is allowed.
    assert!(o.band.unwrap() <= 2.0 * o.gain_max * config.controller_period);
    // The printed matrices violate the Erzberger conditions (rows 2 and 3 of A_m − A_p are
    // not in the range of B_p), so the plant does not follow the model exactly even in the
    // sliding mode. The remaining speed error is predicted by the ideal sliding motion; the
    // sampled sign law must agree with it to 2 % of the model's speed change.
    // Tolerance: 5 % of the prediction plus 2e-5 (0.003 % of the speed change) for the
    // sampled chattering about the surface.
    let c = switching_vector(config.surface).unwrap();
    for (t, err) in [(0.5, o.speed_error_half), (2.0, o.speed_error_final)] {
        let predicted = ideal_sliding_speed_error(printed_plant(), c, 1.0, t);
        eprintln!("computed C: speed error at {t} s {err:.4e}, ideal sliding {predicted:.4e}");
        assert!(
            (err - predicted).abs() <= 0.05 * predicted.abs() + 2e-5,
            "{err} vs {predicted}"
        );
    }
}

#[test]
fn printed_c_follows_its_unstable_sliding_motion() {
    // The printed C's sliding eigenvalues on the 5-state pair include +1.04 and +3.02
    // (vs-design's tests): the error grows like e^{3t}, as the ideal sliding motion predicts.
    let config = PaperAOptions {
        surface: SurfaceChoice::Printed,
        ..PaperAOptions::figure_3a().unwrap()
    };
    let o = run(&config, 1.0, 0.5);
    let predicted = ideal_sliding_speed_error(
        printed_plant(),
        switching_vector(config.surface).unwrap(),
        1.0,
        1.0,
    );
    eprintln!(
        "printed C: speed error at 1 s {:.4e}, ideal sliding {predicted:.4e}",
        o.speed_error_final
    );
    assert!(o.reaching.is_some());
    assert!((o.speed_error_final - predicted).abs() <= 0.05 * predicted.abs() + 2e-5);
    // And it grows: the error at 1 s is more than three times the error at 0.5 s.
    assert!(o.speed_error_final.abs() > 3.0 * o.speed_error_half.abs());
}

#[test]
fn perturbed_plants_inside_the_bounds_keep_the_sliding_mode() {
    // Vertices of the design box: every nonzero entry of A_p moved by ±20 % and B_p by ∓10 %
    // (the weakest and strongest input), with alternating signs.
    let (ap0, bp0) = printed_plant();
    for (sa, sb) in [(1.0, -1.0), (-1.0, 1.0)] {
        let mut ap = ap0;
        for (k, x) in ap.iter_mut().enumerate() {
            let sign = if k % 2 == 0 { sa } else { -sa };
            *x *= 1.0 + 0.2 * sign;
        }
        let bp = bp0 * (1.0 + 0.1 * sb);
        let config = PaperAOptions {
            true_plant: Some((ap, bp)),
            ..PaperAOptions::figure_3a().unwrap()
        };
        let o = run(&config, 2.0, 0.5);
        let predicted = ideal_sliding_speed_error(
            (ap, bp),
            switching_vector(config.surface).unwrap(),
            1.0,
            2.0,
        );
        eprintln!(
            "perturbed ({sa}, {sb}): reaching {:?}, band {:?}, speed error at 2 s {:.4e}, ideal {predicted:.4e}",
            o.reaching, o.band, o.speed_error_final
        );
        assert!(o.reaching.unwrap() < 0.01);
        assert!(o.band.unwrap() <= 2.0 * o.gain_max * config.controller_period);
        assert!((o.speed_error_final - predicted).abs() <= 0.05 * predicted.abs() + 2e-5);
    }
}
