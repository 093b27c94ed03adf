//! Paper A reads K = 0.961, T = 0.085 off the printed A_p: the backlash describing function
//! inverts them to an amplitude ratio and a frequency, and back.

use vs_plant::PlantError;
use vs_plant::describing_function::{BacklashSine, FirstOrderFit, backlash_operating_point};

/// Paper A reads K = 0.961, T = 0.085 off A_p row 2; with slope 1 they imply this D/M and ω.
#[test]
fn paper_a_first_order_values() {
    let fit = FirstOrderFit {
        gain: 0.961,
        time_constant: 0.085,
    };
    let point = backlash_operating_point(fit, 1.0).unwrap();
    let back = BacklashSine {
        half_width: point.ratio,
        slope: 1.0,
        amplitude: 1.0,
    }
    .first_order_fit(point.omega)
    .unwrap();
    assert!((back.gain - fit.gain).abs() < 1e-12);
    assert!((back.time_constant - fit.time_constant).abs() < 1e-12);
    println!(
        "K = 0.961, T = 0.085 (slope 1) imply D/M = {:.6}, ω = {:.6} rad/s (ωT = {:.6})",
        point.ratio,
        point.omega,
        point.omega * fit.time_constant
    );
    assert!(matches!(
        BacklashSine {
            half_width: 1.0,
            slope: 1.0,
            amplitude: 1.0
        }
        .first_order_fit(1.0),
        Err(PlantError::AmplitudeOutOfRange { .. })
    ));
}
