//! The refusals listed in `docs/errors.md` that no other test reaches: each public fallible
//! function of vs-plant is called with one bad input at a time and the `Err` variant and its
//! key fields are compared with the table.

use nalgebra::SMatrix;
use vs_design::{Complex64, DesignError};
use vs_plant::PlantError;
use vs_plant::block::{ElementState, ScalarElement};
use vs_plant::describing_function::{BacklashSine, first_order_fit};
use vs_plant::models::LinearisedMotor;
use vs_plant::nonlinear::{
    Backlash, DeadZone, Deviation, Hysteresis, HysteresisCoefficients, HysteresisParams,
    HysteresisState, Parameter, ParameterBox, PlayState, Relay, Saturation,
};

fn name_of<T: std::fmt::Debug>(r: Result<T, PlantError>) -> &'static str {
    match r {
        Err(PlantError::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn first_order_fits() {
    // N = 0 (the amplitude is inside the gap): what fails is Re N > 0, reported with Re N.
    assert!(matches!(
        first_order_fit(Complex64::new(0.0, 0.0), 1.0),
        Err(PlantError::InvalidParameter {
            name: "Re N",
            value: 0.0,
            requirement: "finite and > 0",
        })
    ));
    assert!(matches!(
        first_order_fit(Complex64::new(-0.5, -0.1), 1.0),
        Err(PlantError::InvalidParameter {
            name: "Re N",
            value: -0.5,
            ..
        })
    ));
    assert_eq!(
        name_of(first_order_fit(Complex64::new(f64::NAN, -0.1), 1.0)),
        "Re N"
    );
    assert_eq!(
        name_of(first_order_fit(Complex64::new(0.5, f64::INFINITY), 1.0)),
        "Im N"
    );
    // A phase lead with Re N > 0 is a phase error, reported with the phase.
    assert!(matches!(
        first_order_fit(Complex64::new(1.0, 1.0), 1.0),
        Err(PlantError::InvalidParameter { name: "arg N", value, .. })
            if (value - std::f64::consts::FRAC_PI_4).abs() < 1e-15
    ));
    // The describing function's own checks come first.
    assert_eq!(
        name_of(
            BacklashSine {
                half_width: -1.0,
                slope: 1.0,
                amplitude: 2.0
            }
            .first_order_fit(1.0)
        ),
        "D"
    );
    assert_eq!(
        name_of(
            BacklashSine {
                half_width: 1.0,
                slope: 0.0,
                amplitude: 2.0
            }
            .first_order_fit(1.0)
        ),
        "m"
    );
    assert_eq!(
        name_of(
            BacklashSine {
                half_width: 1.0,
                slope: 1.0,
                amplitude: -2.0
            }
            .first_order_fit(1.0)
        ),
        "M"
    );
    assert_eq!(
        name_of(
            BacklashSine {
                half_width: 1.0,
                slope: 1.0,
                amplitude: 2.0
            }
            .first_order_fit(0.0)
        ),
        "ω"
    );
}

#[test]
fn linearised_motor_with_a_non_finite_entry() {
    let mut a = SMatrix::<f64, 4, 4>::identity();
    a[(2, 3)] = f64::INFINITY;
    let form = LinearisedMotor {
        a,
        b: nalgebra::SVector::<f64, 4>::zeros(),
        load_torque: nalgebra::SVector::<f64, 4>::zeros(),
    };
    assert!(matches!(
        form.to_state_space(),
        Err(PlantError::Design(DesignError::NonFinite {
            what: "A",
            row: 2,
            col: 3,
            ..
        }))
    ));
    assert!(matches!(
        form.to_linear_system(),
        Err(PlantError::Design(DesignError::NonFinite { what: "A", .. }))
    ));
}

#[test]
fn memoryless_elements() {
    assert_eq!(name_of(Saturation::new(-1.0, f64::NAN)), "upper");
    assert_eq!(name_of(DeadZone::new(-1.0, 1.0, 0.0, 1.0)), "m_l");
    assert_eq!(name_of(DeadZone::new(f64::NAN, 1.0, 1.0, 1.0)), "c_l");
    assert_eq!(
        name_of(Relay::new(f64::NAN, -1.0, 1.0, 0.0, false)),
        "on_threshold"
    );
    assert_eq!(
        name_of(Relay::new(1.0, -1.0, 1.0, f64::NEG_INFINITY, false)),
        "off_level"
    );
}

#[test]
fn play_operator_states() {
    assert_eq!(name_of(Backlash::new(1.0, 1.0, 0.0, f64::NAN)), "u0");
    let mut play = Backlash::new(1.0, 1.0, 0.0, 0.0).unwrap();
    assert_eq!(
        name_of(play.set_state(PlayState {
            input: f64::NAN,
            output: 0.0
        })),
        "v"
    );
    assert_eq!(
        name_of(play.set_state(PlayState {
            input: 0.0,
            output: f64::INFINITY
        })),
        "u"
    );
}

fn loop_coefficients() -> HysteresisCoefficients {
    HysteresisCoefficients {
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
    }
}

#[test]
fn hysteresis_constructors_and_states() {
    assert_eq!(
        name_of(HysteresisParams::dead_zone(-1.0, 1.0, 0.0, 1.0)),
        "m_l"
    );
    assert_eq!(
        name_of(HysteresisParams::dead_zone(-1.0, 1.0, 1.0, -1.0)),
        "m_r"
    );
    let k = loop_coefficients();
    assert_eq!(
        name_of(HysteresisParams::new(k.with(Parameter::ML, 0.0))),
        "m_l"
    );
    assert_eq!(
        name_of(HysteresisParams::new(k.with(Parameter::MI, -1.0))),
        "m_i"
    );
    let params = HysteresisParams::new(k).unwrap();
    assert_eq!(name_of(Hysteresis::new(params, 0.0, f64::NAN)), "u0");
    let mut element = Hysteresis::new(params, 0.0, 0.0).unwrap();
    assert_eq!(
        name_of(element.set_state(HysteresisState {
            input: f64::NAN,
            output: 0.0
        })),
        "input"
    );
    assert_eq!(
        name_of(element.set_state(HysteresisState {
            input: 0.0,
            output: f64::INFINITY
        })),
        "output"
    );
    // The nominal coefficients are checked first, under their own names.
    assert_eq!(
        name_of(ParameterBox::new(
            k.with(Parameter::MR, 0.0),
            &[(Parameter::CR, Deviation::Relative(0.1))]
        )),
        "m_r"
    );
    // Δm_r = m_r makes the lowest slope of the box zero.
    assert_eq!(
        name_of(ParameterBox::new(
            k,
            &[(Parameter::MR, Deviation::Absolute(1.0))]
        )),
        "Δm_r"
    );
    // c_r ± 300 % admits c_r < c_l: refused, naming Δc_r (an envelope was built from it before).
    let wide = ParameterBox::new(k, &[(Parameter::CR, Deviation::Relative(3.0))]);
    assert_eq!(name_of(wide), "Δc_r");
    // Likewise c_b ≤ c_t over the box.
    let gap = k.c_t - k.c_b;
    assert_eq!(
        name_of(ParameterBox::new(
            k,
            &[(Parameter::CB, Deviation::Absolute(1.5 * gap))]
        )),
        "Δc_b"
    );
}

/// At a corner the two boundaries meet in exact arithmetic but not always in floating point:
/// here `P_bl = L ∩ B` lies at v = c_l = −24.25 (the intercept c_b = 2.8e-81 moves it by less
/// than an ulp), where `F_asc` (branch I) gives c_b and `F_desc` (branch L) gives 0. The motion
/// rule then put the output at 0, and `set_state` refused the state the element had just
/// reported, as an output below its loop (found by the `nonlinear_elements` fuzz target).
#[test]
fn hysteresis_state_at_a_rounded_corner_is_restored() {
    let params = HysteresisParams::new(HysteresisCoefficients {
        m_t: 0.0,
        m_l: 11.75,
        m_r: 11.75,
        m_b: 0.0,
        m_s: 2.0,
        m_i: 2.0,
        c_t: 11.75,
        c_l: -24.25,
        c_r: 11.75,
        c_b: 2.7916153622793077e-81,
    })
    .unwrap();
    // The boundaries disagree by rounding at the corner.
    assert!(params.ascending(-24.25) > params.descending(-24.25));
    let mut h = Hysteresis::new(params, 11.75, 11.75).unwrap();
    h.step(11.75);
    let u = h.step(-24.25);
    assert!(u.abs() <= 1e-80, "output {u} at the corner");
    let state = h.state();
    assert_eq!(h.set_state(state), Ok(()));
    // A state clearly outside the loop is still refused.
    assert!(matches!(
        h.set_state(HysteresisState {
            input: -24.25,
            output: 1.0
        }),
        Err(PlantError::InitialOutputOutsideLoop { .. })
    ));
}

#[test]
fn backlash_describing_function_arguments() {
    use vs_plant::describing_function::BacklashSine;
    let df = |half_width, slope, amplitude| {
        BacklashSine {
            half_width,
            slope,
            amplitude,
        }
        .describing_function()
    };
    assert_eq!(name_of(df(-0.1, 1.0, 1.0)), "D");
    assert_eq!(name_of(df(f64::NAN, 1.0, 1.0)), "D");
    assert_eq!(name_of(df(0.1, 0.0, 1.0)), "m");
    assert_eq!(name_of(df(0.1, 1.0, f64::INFINITY)), "M");
    assert!(matches!(
        BacklashSine {
            half_width: 1.0,
            slope: 1.0,
            amplitude: 0.5
        }
        .first_order_fit(1.0),
        Err(PlantError::AmplitudeOutOfRange {
            amplitude: 0.5,
            minimum: 1.0
        })
    ));
}
