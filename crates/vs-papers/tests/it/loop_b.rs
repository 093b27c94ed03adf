//! Paper B's 747 demonstrations (section VI) as invariant tests: the band |y_m| ≤ φ + a
//! sampling allowance is entered within the reaching time (B.9) predicts and kept; the
//! estimation error of x1 stays inside the bound of eqs (4)–(5) recomputed here from the
//! trace; the states stay inside the zero-dynamics bound of (7). The figures asked for by the
//! reproduction are printed (run with `--nocapture`); the contrast yaw damper is reported,
//! not asserted against.

use faer::Mat;
use nalgebra::{DMatrix, DVector};
use vs_control::output_zeroing::OutputZeroingDesign;
use vs_design::dense::{inverse, to_nalgebra};
use vs_design::expm::matrix_exponential;
use vs_papers::paper_b::scenario::{
    COMMAND_RANGE, DESIGN_SLOPE_UNCERTAINTY, MIMO_COMMAND_RANGE, PaperBOptions, SENSOR_NOMINAL,
    Variation, mimo_design, mimo_loop, sensor_only_loop, siso_design, siso_loop, yaw_damper_loop,
};
use vs_sim::closed_loop::RunOptions;
use vs_sim::trace::Trace;

/// Horizon of every run: long enough to reach and hold the band, short enough for the
/// test budget (10⁴ steps of 1 ms).
const HORIZON: f64 = 8.0;
const BAND_WIDTH: f64 = 0.02;

struct Channel {
    /// First time after which |y_m| stays in the band, if any.
    enter_time: Option<f64>,
    /// The band asserted: φ + T_c · s_max · max|ẏ|.
    band: f64,
    /// max |y_m| from the enter time on.
    held: f64,
}

fn column(trace: &Trace, name: &str) -> Vec<f64> {
    trace.column(name).unwrap().to_vec()
}

/// The largest slope of the sensor over the design box.
fn sensor_slope_max() -> f64 {
    let k = SENSOR_NOMINAL;
    [k.m_t, k.m_l, k.m_r, k.m_b, k.m_s, k.m_i]
        .into_iter()
        .fold(0.0, f64::max)
        * (1.0 + DESIGN_SLOPE_UNCERTAINTY)
}

/// The smallest slope of the sensor over the design box.
fn sensor_slope_min() -> f64 {
    let k = SENSOR_NOMINAL;
    [k.m_t, k.m_l, k.m_r, k.m_b, k.m_s, k.m_i]
        .into_iter()
        .fold(f64::INFINITY, f64::min)
        * (1.0 - DESIGN_SLOPE_UNCERTAINTY)
}

fn channel(trace: &Trace, ym: &str, y: &[f64], period: f64) -> Channel {
    let t = column(trace, "t");
    let ym = column(trace, ym);
    let h = t[1] - t[0];
    // Between two samples the held command moves y at most max|ẏ| T_c, and y_m at most
    // s_max times that: the allowance of the sampled band (section 4 of the derivation).
    let ydot = y
        .windows(2)
        .map(|w| ((w[1] - w[0]) / h).abs())
        .fold(0.0, f64::max);
    let band = BAND_WIDTH + period * sensor_slope_max() * ydot;
    let last_out = ym.iter().rposition(|v| v.abs() > band);
    let enter = match last_out {
        None => Some(0),
        Some(k) if k + 1 < ym.len() => Some(k + 1),
        Some(_) => None,
    };
    Channel {
        enter_time: enter.map(|k| t[k]),
        band,
        held: enter.map_or(f64::INFINITY, |k| {
            ym[k..].iter().fold(0.0, |m, v| m.max(v.abs()))
        }),
    }
}

/// The reaching-time bound (B.9), plus one controller period for the first sample.
fn reaching_bound(ym0: f64, eta: f64, period: f64) -> f64 {
    (ym0.abs() - BAND_WIDTH).max(0.0) / (sensor_slope_min() * eta) + period
}

fn nalgebra(m: faer::MatRef<'_, f64>) -> DMatrix<f64> {
    to_nalgebra(m)
}

/// Checks the estimation error at every controller sample against
/// `|x1 − x̂1| ≤ |e^{A(L)t}| |e0| + E_y δ̄'_y + E_u δ̄_u + |L| δ̄'_y` (entry-wise), with
/// e0 = x1(0) + L (y(0) − ŷ(0)) from the trace and `δ̄'_y = δ̄_y + max|ẏ| T_c` (the hold of ŷ
/// between samples). Returns the largest |x1 − x̂1|.
fn check_estimation(
    trace: &Trace,
    design: &OutputZeroingDesign,
    x1_states: &[usize],
    y_columns: &[Vec<f64>],
    period: f64,
) -> f64 {
    let obs = design.observer();
    let l = nalgebra(obs.gain());
    let abs_l = l.abs();
    let e_y = nalgebra(design.influence().error_from_sensor.as_ref());
    let e_u = nalgebra(design.influence().error_from_actuator.as_ref());
    let phi = nalgebra(
        matrix_exponential((obs.a_l() * period).as_ref())
            .unwrap()
            .as_ref(),
    );
    let t = column(trace, "t");
    let h = t[1] - t[0];
    let ratio = (period / h).round() as usize;
    let m = y_columns.len();
    let dy = DVector::from_fn(m, |j, _| {
        let ydot = y_columns[j]
            .windows(2)
            .map(|w| ((w[1] - w[0]) / h).abs())
            .fold(0.0, f64::max);
        design.sensor_error_bound()[j] + ydot * period
    });
    let du = DVector::from_fn(m, |j, _| design.actuator_error_bound()[j]);
    let forced = (&e_y * &dy + &e_u * &du) * 1.01 + &abs_l * &dy;
    let x1 = |k: usize| {
        DVector::from_fn(x1_states.len(), |i, _| {
            column(trace, &format!("xp{}", x1_states[i] + 1))[k]
        })
    };
    let x1_hat = |k: usize| {
        DVector::from_fn(x1_states.len(), |i, _| {
            column(trace, &format!("x1_hat{}", i + 1))[k]
        })
    };
    let y0 = DVector::from_fn(m, |j, _| y_columns[j][0]);
    let yhat0 = DVector::from_fn(m, |j, _| column(trace, &format!("y_hat{}", j + 1))[0]);
    let e0 = x1(0) + &l * (y0 - yhat0);
    let mut power = DMatrix::<f64>::identity(x1_states.len(), x1_states.len());
    let mut largest = 0.0_f64;
    let mut k = 0;
    while k < t.len() {
        let err = x1(k) - x1_hat(k);
        let bound = power.abs() * e0.abs() + &forced;
        for i in 0..err.len() {
            assert!(
                err[i].abs() <= bound[i],
                "t = {}: |e{}| = {} > {}",
                t[k],
                i,
                err[i].abs(),
                bound[i]
            );
            largest = largest.max(err[i].abs());
        }
        power = &power * &phi;
        k += ratio;
    }
    largest
}

/// Checks (7) in the boundary-layer form `ξ = x1 − B1 B2⁻¹ y`,
/// `ξ̇ = A_s ξ + (A_s B1 B2⁻¹ + B_s) y`, from the enter time t_r on:
/// `|ξ(t)| ≤ ‖e^{A_s (t − t_r)}‖ |ξ(t_r)| + ∫₀^{t−t_r} ‖e^{A_s τ} w‖ dτ · sup|y|`.
/// Returns the largest ‖x1‖∞ of the run.
fn check_state_bound(
    trace: &Trace,
    design: &OutputZeroingDesign,
    x1_states: &[usize],
    y_columns: &[Vec<f64>],
    enter: f64,
) -> f64 {
    let coords = design.coordinates();
    let (a_s, b_s) = coords.zero_dynamics().unwrap();
    let b2_inv = inverse("B2", coords.b2(), 1e-12).unwrap();
    let g = coords.b1() * &b2_inv;
    let w: Mat<f64> = &a_s * &g + &b_s;
    let (a_s, g, w) = (
        nalgebra(a_s.as_ref()),
        nalgebra(g.as_ref()),
        nalgebra(w.as_ref()),
    );
    let t = column(trace, "t");
    let h = t[1] - t[0];
    let step = nalgebra(
        matrix_exponential(from_dm(&(&a_s * h)).as_ref())
            .unwrap()
            .as_ref(),
    );
    let n1 = x1_states.len();
    let x1 = |k: usize| {
        DVector::from_fn(n1, |i, _| {
            column(trace, &format!("xp{}", x1_states[i] + 1))[k]
        })
    };
    let y = |k: usize| DVector::from_fn(y_columns.len(), |j, _| y_columns[j][k]);
    let kr = t.iter().position(|&s| s >= enter).unwrap();
    let sup_y = (kr..t.len()).map(|k| y(k).amax()).fold(0.0, f64::max);
    let xi_r = x1(kr) - &g * y(kr);
    let mut power = DMatrix::<f64>::identity(n1, n1);
    let mut integral = 0.0;
    let mut largest = 0.0_f64;
    for k in 0..t.len() {
        largest = largest.max(x1(k).amax());
    }
    for (k, &time) in t.iter().enumerate().skip(kr) {
        let xi = x1(k) - &g * y(k);
        // Column norm ‖e^{A_s τ} w‖₂ (w has m columns: the induced 2-norm bound ‖·‖_F).
        let bound =
            power.norm() * xi_r.norm() + 1.01 * integral * sup_y * (y_columns.len() as f64).sqrt();
        // 1e-9 absolute: rounding of the exponential powers.
        assert!(
            xi.norm() <= bound + 1e-9,
            "t = {}: |ξ| = {} > {}",
            time,
            xi.norm(),
            bound
        );
        integral += (&power * &w).norm() * h;
        power = &power * &step;
    }
    largest
}

fn from_dm(m: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// The design's δ̄_u holds for |v| ≤ V only: check the run stayed inside. Returns max |v|.
fn check_command_range(trace: &Trace, inputs: usize, range: f64) -> f64 {
    let mut largest = 0.0_f64;
    for j in 1..=inputs {
        largest = column(trace, &format!("v{j}"))
            .iter()
            .fold(largest, |m, v| m.max(v.abs()));
    }
    assert!(largest <= range, "max |v| = {largest} > V = {range}");
    largest
}

fn report(name: &str, ch: &Channel, est: f64, states: f64) {
    eprintln!(
        "{name}: enter band {:.4} at t = {:?} s (held max |y_m| = {:.4}); max |x1 − x̂1| = {:.4}; max |x1| = {:.4}",
        ch.band, ch.enter_time, ch.held, est, states
    );
}

fn run_siso(actuator: bool, variation: Variation) {
    let config = PaperBOptions::demonstration(variation);
    let run = RunOptions::new(HORIZON);
    let trace = if actuator {
        siso_loop(&config).unwrap().run(&run).unwrap()
    } else {
        sensor_only_loop(&config).unwrap().run(&run).unwrap()
    };
    let design = siso_design(&config, actuator).unwrap();
    let y = column(&trace, "xp2");
    let ch = channel(&trace, "ym1", &y, config.controller_period);
    let ym0 = column(&trace, "ym1")[0];
    let enter = ch.enter_time.expect("the band is entered and kept");
    assert!(
        enter <= reaching_bound(ym0, config.eta, config.controller_period),
        "{enter}"
    );
    assert!(ch.held <= ch.band);
    let est = check_estimation(
        &trace,
        &design,
        &[0, 2, 3],
        std::slice::from_ref(&y),
        config.controller_period,
    );
    let states = check_state_bound(&trace, &design, &[0, 2, 3], &[y], enter);
    let name = format!(
        "SISO {} {:?}",
        if actuator {
            "actuator+sensor"
        } else {
            "sensor-only"
        },
        variation
    );
    report(&name, &ch, est, states);
    let v_max = if actuator {
        check_command_range(&trace, 1, COMMAND_RANGE)
    } else {
        f64::NAN
    };
    let u_max = column(&trace, "u1")
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    eprintln!("  max |v| = {v_max:.4}, max |u| = {u_max:.4}");
    eprintln!(
        "  design: sup δ̄_y = {:.4}, δ̄_u = {:.4}, ε0 = {:.4}, forced Ψ = {:.4}",
        design.sensor_error_bound()[0],
        design.actuator_error_bound()[0],
        design.initial_error_bound(),
        design.forced_bound()[0]
    );
}

#[test]
fn siso_sensor_hysteresis_only() {
    run_siso(false, Variation::Nominal);
    run_siso(false, Variation::Perturbed);
}

#[test]
fn siso_actuator_and_sensor_hysteresis() {
    run_siso(true, Variation::Nominal);
    run_siso(true, Variation::Perturbed);
}

#[test]
fn mimo_rudder_and_aileron() {
    let config = PaperBOptions::demonstration(Variation::IntersectionsOnly);
    let trace = mimo_loop(&config)
        .unwrap()
        .run(&RunOptions::new(HORIZON))
        .unwrap();
    let design = mimo_design(&config).unwrap();
    let y1 = column(&trace, "xp2");
    let y2: Vec<f64> = column(&trace, "xp3")
        .iter()
        .zip(column(&trace, "xp4"))
        .map(|(p, f)| p + f)
        .collect();
    let mut enter: f64 = 0.0;
    for (j, y) in [&y1, &y2].into_iter().enumerate() {
        let name = format!("ym{}", j + 1);
        let ch = channel(&trace, &name, y, config.controller_period);
        let ym0 = column(&trace, &name)[0];
        let t = ch.enter_time.expect("the band is entered and kept");
        assert!(
            t <= reaching_bound(ym0, config.eta, config.controller_period),
            "{t}"
        );
        assert!(ch.held <= ch.band);
        enter = enter.max(t);
        report(&format!("MIMO channel {}", j + 1), &ch, f64::NAN, f64::NAN);
    }
    let v_max = check_command_range(&trace, 2, MIMO_COMMAND_RANGE);
    eprintln!("MIMO: max |v| = {v_max:.4}");
    let ys = [y1, y2];
    let est = check_estimation(&trace, &design, &[0, 3], &ys, config.controller_period);
    let states = check_state_bound(&trace, &design, &[0, 3], &ys, enter);
    eprintln!(
        "MIMO: max |x1 − x̂1| = {est:.4}, max |x1| = {states:.4}, Δ = {:?}",
        design.actuator_error_bound()
    );
}

#[test]
fn contrast_yaw_damper() {
    let config = PaperBOptions::demonstration(Variation::Perturbed);
    let trace = yaw_damper_loop(&config)
        .unwrap()
        .run(&RunOptions::new(HORIZON))
        .unwrap();
    let y = column(&trace, "xp2");
    let ch = channel(&trace, "ym1", &y, config.controller_period);
    let ym = column(&trace, "ym1");
    let last = &ym[ym.len() * 3 / 4..];
    let tail = last.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    eprintln!(
        "contrast yaw damper: band {:.4} entered at {:?}; max |y_m| over the last quarter = {tail:.4}",
        ch.band, ch.enter_time
    );
    // Reported, not asserted against: only that the run is finite.
    assert!(tail.is_finite());
}
