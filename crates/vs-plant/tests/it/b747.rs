//! The Boeing 747 lateral model against reference values computed with numpy/scipy
//! (`tests/reference/b747_reference.py`, output `b747_reference.rs`).

use nalgebra::DMatrix;
use vs_design::Complex64;
use vs_design::dense::relative_spectrum_distance;
use vs_plant::models::b747::{
    B747Inputs, B747Lateral, b747_rudder_to_yaw_rate, b747_rudder_to_yaw_rate_with_servo,
};

include!("../reference/b747_reference.rs");

fn reference(values: &[(f64, f64)]) -> Vec<Complex64> {
    values
        .iter()
        .map(|&(re, im)| Complex64::new(re, im))
        .collect()
}

/// `−C A⁻¹ B` of a single-input single-output model, by LU.
fn dc_gain(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>) -> f64 {
    let x = a.clone().lu().solve(b).unwrap();
    -(c * x)[(0, 0)]
}

#[test]
fn eigenvalues_match_scipy() {
    let sys = B747Lateral::new().build().unwrap();
    let ev = sys.poles().unwrap();
    // Two independent eigensolvers on a well-conditioned 4×4 matrix: 1e-10 relative.
    assert!(relative_spectrum_distance(&ev, &reference(&B747_EIGENVALUES)) < 1e-10);
    // The modes by name: a lightly damped Dutch-roll pair near 0.95 rad/s, the roll mode
    // near −0.56 and the slow spiral mode near −0.0073 (all stable).
    let dutch: Vec<_> = ev.iter().filter(|z| z.im.abs() > 0.1).collect();
    assert_eq!(dutch.len(), 2);
    let damping = -dutch[0].re / dutch[0].norm();
    assert!(damping > 0.0 && damping < 0.05);
    let servo = B747Lateral::new().rudder_servo().build().unwrap();
    assert!(
        relative_spectrum_distance(&servo.poles().unwrap(), &reference(&B747_SERVO_EIGENVALUES))
            < 1e-10
    );
}

#[test]
fn servo_keeps_the_dc_gain_and_has_unit_gain_itself() {
    let plain = b747_rudder_to_yaw_rate().unwrap().to_state_space().unwrap();
    let servo = b747_rudder_to_yaw_rate_with_servo()
        .unwrap()
        .to_state_space()
        .unwrap();
    let (a, b, c, _) = plain.to_nalgebra();
    let (sa, sb, sc, _) = servo.to_nalgebra();
    // The DC gain is ~15 and A is well-conditioned away from the spiral pole (−0.0073):
    // 1e-9 relative covers the LU rounding amplified by cond(A) ≈ 1e3.
    let g = dc_gain(&a, &b, &c);
    assert!((g - B747_RUDDER_YAW_DC_GAIN).abs() < 1e-9 * g.abs(), "{g}");
    let gs = dc_gain(&sa, &sb, &sc);
    assert!(
        (gs - B747_SERVO_RUDDER_YAW_DC_GAIN).abs() < 1e-9 * gs.abs(),
        "{gs}"
    );
    // The servo's own state as output: 10/(s + 10) at s = 0.
    let mut e5 = DMatrix::zeros(1, 5);
    e5[(0, 4)] = 1.0;
    let gain = dc_gain(&sa, &sb, &e5);
    assert!((gain - B747_SERVO_DC_GAIN).abs() < 1e-12);
    // Both inputs: the aileron column is not routed through the servo.
    let both = B747Lateral::new()
        .inputs(B747Inputs::RudderAndAileron)
        .rudder_servo()
        .build()
        .unwrap();
    assert_eq!(both.b()[(4, 1)], 0.0);
    assert_eq!(both.b()[(2, 1)], 0.143);
}
