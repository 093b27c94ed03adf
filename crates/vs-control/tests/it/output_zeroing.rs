//! Paper B's output-zeroing design on the Boeing 747: Assumption 2.1 against scipy's zeros
//! (`tests/reference/paper_b_zeros.py`), the observer's poles recomputed from A(L), the
//! influence integrals against the DC gains that bound them from below, one step of each law
//! against the sliding condition it was derived from, and every new error variant.

use faer::Mat;
use nalgebra::SVector;
use vs_control::output_zeroing::{
    KnownPart, LawInputs, OutputCoordinates, OutputZeroingOptions, ReducedOrderObserver,
    SensorChannel, SensorModel, SwitchingFunction, check_output_zeroing_plant,
    design_output_zeroing, design_output_zeroing_with_sensors,
};
use vs_control::{ControlError, Controller, LoopMeasurement};
use vs_design::dense::{eigenvalues, from_rows, inverse};
use vs_design::placement::PlacementOptions;
use vs_design::{Complex64, StateSpace};
use vs_plant::models::b747::{B747Inputs, B747Lateral, LateralOutput};
use vs_plant::nonlinear::{Deviation, HysteresisCoefficients, Parameter, ParameterBox};

fn rudder_to(output: LateralOutput) -> StateSpace {
    B747Lateral::new()
        .inputs(B747Inputs::Rudder)
        .outputs(&[output])
        .build()
        .unwrap()
}

fn sensor_box(relative: f64) -> ParameterBox {
    ParameterBox::new(
        sensor_nominal(),
        &Parameter::ALL.map(|p| (p, Deviation::Relative(relative))),
    )
    .unwrap()
}

fn sensor_nominal() -> HysteresisCoefficients {
    HysteresisCoefficients {
        m_t: 0.35,
        m_l: 1.3,
        m_r: 1.1,
        m_b: 0.3,
        m_s: 1.05,
        m_i: 0.95,
        c_t: 0.025,
        c_l: -0.015,
        c_r: 0.025,
        c_b: -0.03,
    }
}

fn close(a: Complex64, b: Complex64, tol: f64) -> bool {
    (a - b).norm() < tol
}

#[test]
fn plant_condition_on_the_747_matches_scipy() {
    // Values from tests/reference/paper_b_zeros.py (scipy QZ); 1e-8 covers the two QZ
    // implementations' rounding on a pencil of norm ≈ 3.
    let check = check_output_zeroing_plant(&rudder_to(LateralOutput::YawRate)).unwrap();
    let expected = [
        Complex64::new(-0.49807942502556013, 0.0),
        Complex64::new(-0.011892898013535769, -0.48778650683686625),
        Complex64::new(-0.011892898013535769, 0.4877865068368662),
    ];
    assert_eq!(check.invariant_zeros.len(), 3);
    for z in expected {
        assert!(
            check.invariant_zeros.iter().any(|w| close(*w, z, 1e-8)),
            "{z}"
        );
    }
    // Rudder to roll rate is non-minimum phase (zeros 0.0033 and 3.63).
    match check_output_zeroing_plant(&rudder_to(LateralOutput::RollRate)) {
        Err(ControlError::NonMinimumPhase { zero, zeros }) => {
            assert!((zero.re - 0.0033250159).abs() < 1e-8);
            assert_eq!(zeros.len(), 3);
        }
        other => panic!("expected NonMinimumPhase, got {other:?}"),
    }
    // Rudder to bank angle: CB = 0.
    assert!(matches!(
        check_output_zeroing_plant(&rudder_to(LateralOutput::BankAngle)),
        Err(ControlError::SingularOutputInputMatrix { .. })
    ));
    // Two inputs, one output: not square.
    let wide = B747Lateral::new()
        .outputs(&[LateralOutput::YawRate])
        .build()
        .unwrap();
    assert!(matches!(
        check_output_zeroing_plant(&wide),
        Err(ControlError::Design(_))
    ));
}

#[test]
fn observer_poles_and_influence() {
    let coords = OutputCoordinates::new(&rudder_to(LateralOutput::YawRate)).unwrap();
    let requested = [-1.0, -1.5, -2.0].map(|p| Complex64::new(p, 0.0));
    let obs = ReducedOrderObserver::by_placement(&coords, &requested, &PlacementOptions::default())
        .unwrap();
    // Independent: eigenvalues recomputed from A11 + L A21 built here.
    let a_l = coords.a11() + obs.gain() * coords.a21();
    let achieved = eigenvalues(a_l.as_ref()).unwrap();
    for p in requested {
        assert!(achieved.iter().any(|a| close(*a, p, 1e-8)));
    }
    let inf = obs.influence().unwrap();
    // ∫|h| ≥ |∫h| = |H(0)| with H(0) = −A21 A(L)⁻¹ B: the DC gain bounds each integral from
    // below (equality when h keeps its sign); 1e-6 covers the trapezoid error.
    let a_inv = inverse("A(L)", a_l.as_ref(), 1e-12).unwrap();
    let dc_y = coords.a21() * &a_inv * obs.b_y();
    let dc_u = coords.a21() * &a_inv * obs.b_u();
    assert!(inf.output_from_sensor[(0, 0)] >= dc_y[(0, 0)].abs() - 1e-6);
    assert!(inf.output_from_actuator[(0, 0)] >= dc_u[(0, 0)].abs() - 1e-6);
    // The figure that compares choices of L: print it for three pole sets.
    for scale in [0.5, 1.0, 2.0] {
        let poles = requested.map(|p| p * scale);
        let o = ReducedOrderObserver::by_placement(&coords, &poles, &PlacementOptions::default())
            .unwrap();
        let i = o.influence().unwrap();
        eprintln!(
            "observer poles x{scale}: G_y = {:.4}, G_u = {:.4}",
            i.sensor_peak_gain(),
            i.actuator_peak_gain()
        );
    }
}

#[test]
fn sensor_only_law_meets_the_sliding_condition_at_a_sample() {
    let coords = OutputCoordinates::new(&rudder_to(LateralOutput::YawRate)).unwrap();
    let b2 = coords.b2()[(0, 0)];
    let obs = ReducedOrderObserver::by_placement(
        &coords,
        &[-1.0, -1.5, -2.0].map(|p| Complex64::new(p, 0.0)),
        &PlacementOptions::default(),
    )
    .unwrap();
    // Both forms of the known part, with a common γ and with a per-channel one: the worst
    // case must meet the margin γ η, and the cancelled form must leave exactly
    // sgn(y_m) (φ0 + B2 u) = −γ (Ξ + η).
    for (known_part, gamma) in [
        (KnownPart::Dominated, 1.0),
        (KnownPart::Cancelled, 1.0),
        (KnownPart::Cancelled, 1.5),
    ] {
        let options = OutputZeroingOptions {
            eta: 0.2,
            known_part,
            ..OutputZeroingOptions::default()
        };
        let design = design_output_zeroing(
            coords.clone(),
            obs.clone(),
            &[sensor_box(0.35)],
            None,
            &options,
        )
        .unwrap()
        .with_channel_gains(&[gamma])
        .unwrap();
        let mut c = design.sensor_only_controller::<3, 1>(0.01).unwrap();
        for y_m in [0.08, -0.05] {
            c.reset();
            let v = c.update(&LoopMeasurement {
                time: 0.0,
                reference: SVector::zeros(),
                model_state: SVector::zeros(),
                measured_output: SVector::<f64, 1>::new(y_m),
            });
            let LawInputs { known, bound, .. } = *c.last_law_inputs();
            // Worst case over |ψ| ≤ Ξ of sgn(y_m) ẏ = sgn(y_m)(φ0 + ψ + B2 u), computed here.
            let worst = y_m.signum() * (known[0] + b2 * v[0]) + bound[0];
            assert!(worst <= -0.2 * gamma + 1e-12, "worst {worst}");
            if known_part == KnownPart::Cancelled {
                let left = y_m.signum() * (known[0] + b2 * v[0]);
                let expected = -gamma * (bound[0] + 0.2);
                assert!(
                    (left - expected).abs() <= 1e-12 * expected.abs(),
                    "{left} {expected}"
                );
            }
        }
    }
}

#[test]
fn bad_input_is_refused_with_its_variant() {
    let coords = OutputCoordinates::new(&rudder_to(LateralOutput::YawRate)).unwrap();
    let obs = ReducedOrderObserver::by_placement(
        &coords,
        &[-1.0, -1.5, -2.0].map(|p| Complex64::new(p, 0.0)),
        &PlacementOptions::default(),
    )
    .unwrap();
    let options = OutputZeroingOptions::default();
    // Two sensor boxes for one output.
    assert!(matches!(
        design_output_zeroing(
            coords.clone(),
            obs.clone(),
            &[sensor_box(0.1), sensor_box(0.1)],
            None,
            &options
        ),
        Err(ControlError::ChannelCountMismatch {
            expected: 1,
            found: 2,
            ..
        })
    ));
    // A sensor whose m_t may reach zero over the box.
    let flat = ParameterBox::new(
        sensor_nominal(),
        &[(Parameter::MT, Deviation::Relative(1.0))],
    )
    .unwrap();
    assert!(matches!(
        design_output_zeroing(coords.clone(), obs.clone(), &[flat], None, &options),
        Err(ControlError::UnsupportedHysteresis {
            role: "sensor",
            channel: 0,
            ..
        })
    ));
    // γ < 1 and a bad boundary layer.
    for bad in [
        OutputZeroingOptions {
            gamma: 0.5,
            ..options
        },
        OutputZeroingOptions {
            switching: SwitchingFunction::BoundaryLayer { width: 0.0 },
            ..options
        },
    ] {
        assert!(matches!(
            design_output_zeroing(coords.clone(), obs.clone(), &[sensor_box(0.1)], None, &bad),
            Err(ControlError::InvalidParameter { .. })
        ));
    }
    // Theorem 5.1 without actuator boxes, and Theorem 4.1 with them.
    let sensor_only = design_output_zeroing(
        coords.clone(),
        obs.clone(),
        &[sensor_box(0.1)],
        None,
        &options,
    )
    .unwrap();
    assert!(matches!(
        sensor_only.siso_controller::<3>(0.01, (0.0, 0.0)),
        Err(ControlError::ChannelCountMismatch { found: 0, .. })
    ));
    let with_actuator = design_output_zeroing(
        coords.clone(),
        obs.clone(),
        &[sensor_box(0.1)],
        Some(&[sensor_box(0.1)]),
        &options,
    )
    .unwrap();
    assert!(matches!(
        with_actuator.sensor_only_controller::<3, 1>(0.01),
        Err(ControlError::ChannelCountMismatch {
            expected: 0,
            found: 1,
            ..
        })
    ));
    // An initial actuator output outside the nominal loop.
    assert!(matches!(
        with_actuator.siso_controller::<3>(0.01, (0.0, 5.0)),
        Err(ControlError::HysteresisChannel {
            role: "actuator",
            channel: 0,
            source,
        }) if matches!(*source, vs_plant::PlantError::InitialOutputOutsideLoop { .. })
    ));
    // A complement that makes [N; C] singular, and an unstable L.
    let sys = rudder_to(LateralOutput::YawRate);
    let n = Mat::from_fn(3, 4, |i, j| {
        if j == 1 || (i == 0 && j == 0) {
            1.0
        } else {
            0.0
        }
    });
    assert!(matches!(
        OutputCoordinates::with_complement(&sys, n.as_ref()),
        Err(ControlError::SingularTransformation { .. })
    ));
    // L = 0 leaves A11 + L A21 = A11: accepted exactly when A11 is Hurwitz, which is
    // decided here from A11's own eigenvalues.
    let a11_stable = vs_design::dense::eigenvalues(coords.a11())
        .unwrap()
        .iter()
        .all(|l| l.re < 0.0);
    let zero_gain = ReducedOrderObserver::with_gain(&coords, Mat::<f64>::zeros(3, 1).as_ref());
    if a11_stable {
        assert!(zero_gain.is_ok(), "{zero_gain:?}");
    } else {
        assert!(
            matches!(zero_gain, Err(ControlError::InvalidParameter { .. })),
            "{zero_gain:?}"
        );
    }
    let unstable = Mat::from_fn(3, 1, |_, _| 100.0);
    assert!(matches!(
        ReducedOrderObserver::with_gain(&coords, unstable.as_ref()),
        Err(ControlError::InvalidParameter { .. })
    ));
}

/// A third-order plant that is not the papers' (y = x3, CB = 1, stable zero dynamics).
fn third_order() -> OutputCoordinates {
    let sys = StateSpace::strictly_proper(
        from_rows(
            "A",
            &[&[-1.0, 0.5, 1.0], &[0.0, -2.0, 0.5], &[1.0, -0.5, -0.3]],
        )
        .unwrap(),
        from_rows("B", &[&[0.4], &[-0.2], &[1.0]]).unwrap(),
        from_rows("C", &[&[0.0, 0.0, 1.0]]).unwrap(),
    )
    .unwrap();
    let n = from_rows("N", &[&[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0]]).unwrap();
    OutputCoordinates::with_complement(&sys, n.as_ref()).unwrap()
}

#[test]
fn an_ideal_sensor_channel_removes_the_sensor_terms() {
    let ideal = SensorChannel::ideal();
    assert!(ideal.is_ideal() && ideal.envelope().is_none());
    assert_eq!(ideal.estimate(0.7), (0.7, 0.0));
    assert!(ideal.estimate(f64::NAN).1.is_infinite());
    assert_eq!(ideal.largest_bound(1.0, 11), 0.0);
    let coords = third_order();
    let obs = ReducedOrderObserver::by_placement(
        &coords,
        &[Complex64::new(-1.0, 0.0), Complex64::new(-2.0, 0.0)],
        &PlacementOptions::default(),
    )
    .unwrap();
    let r0 = 0.3;
    let options = OutputZeroingOptions {
        eta: 0.0,
        known_part: KnownPart::Cancelled,
        initial_state_bound: r0,
        ..OutputZeroingOptions::default()
    };
    let design = design_output_zeroing_with_sensors(
        coords.clone(),
        obs.clone(),
        &[SensorModel::Ideal],
        None,
        &options,
    )
    .unwrap();
    assert_eq!(design.sensor_error_bound(), &[0.0]);
    // ε0 = r0 + ‖L‖ δ̄_y = r0 exactly.
    assert_eq!(design.initial_error_bound(), r0);
    let mut c = design.sensor_only_controller::<2, 1>(0.01).unwrap();
    let y_m = 0.2;
    let v = c.update(&LoopMeasurement {
        time: 0.0,
        reference: SVector::zeros(),
        model_state: SVector::zeros(),
        measured_output: SVector::<f64, 1>::new(y_m),
    });
    let LawInputs { known, bound, .. } = *c.last_law_inputs();
    // From the matrices: η̂(0) = L ŷ with ŷ = y_m, so φ0 = A22 y_m; without sensor and
    // actuator uncertainty Ξ(0) is the initial-error term alone, ‖A21‖₂ r0; and law (6)
    // gives B2 v = −(φ0 + Ξ sgn y_m).
    let a21 = coords.a21();
    let a21_norm = (a21[(0, 0)].powi(2) + a21[(0, 1)].powi(2)).sqrt();
    assert!((known[0] - coords.a22()[(0, 0)] * y_m).abs() <= 1e-12);
    assert!((bound[0] - a21_norm * r0).abs() <= 1e-12, "{}", bound[0]);
    let b2 = coords.b2()[(0, 0)];
    assert!((b2 * v[0] + known[0] + bound[0]).abs() <= 1e-12);
    // The same plant with an uncertain sensor: the bound is larger by at least the direct
    // term Λ δ̄_y(y_m) and the sensor's share of ε0.
    let uncertain =
        design_output_zeroing(coords.clone(), obs, &[sensor_box(0.35)], None, &options).unwrap();
    let mut c = uncertain.sensor_only_controller::<2, 1>(0.01).unwrap();
    c.update(&LoopMeasurement {
        time: 0.0,
        reference: SVector::zeros(),
        model_state: SVector::zeros(),
        measured_output: SVector::<f64, 1>::new(y_m),
    });
    assert!(uncertain.sensor_error_bound()[0] > 0.0);
    assert!(
        c.last_law_inputs().bound[0]
            > bound[0] + a21_norm * (uncertain.initial_error_bound() - r0) - 1e-12
    );
    // One model per output.
    assert!(matches!(
        design_output_zeroing_with_sensors(
            coords,
            design.observer().clone(),
            &[SensorModel::Ideal, SensorModel::Ideal],
            None,
            &options
        ),
        Err(ControlError::ChannelCountMismatch { .. })
    ));
}
