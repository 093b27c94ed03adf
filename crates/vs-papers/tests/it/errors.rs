//! Refusals of the papers' scenario constructors, each matched by variant (listed in
//! `docs/errors.md`).

use vs_control::ControlError;
use vs_papers::paper_a::scenario::{PaperAOptions, paper_a_design, paper_a_loop};
use vs_papers::paper_a::truth::truth_loop;
use vs_papers::paper_b::scenario::{
    PaperBOptions, Variation, YawDamper, mimo_design, mimo_loop, sensor_only_loop, siso_design,
    siso_loop, uncertainty_box, yaw_damper_loop,
};
use vs_plant::PlantError;
use vs_sim::SimError;
use vs_sim::signals::Signal;

fn parameter_of<T: std::fmt::Debug>(r: Result<T, SimError>) -> &'static str {
    match r {
        Err(SimError::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn paper_a_scenarios() {
    assert_eq!(
        parameter_of(PaperAOptions::figure_3b(f64::NAN)),
        "step level"
    );
    let base = PaperAOptions::figure_3a().unwrap();
    let loose = PaperAOptions {
        a_relative_bound: f64::NAN,
        ..base.clone()
    };
    assert!(matches!(
        paper_a_design(&loose),
        Err(SimError::Control(ControlError::InvalidParameter {
            name: "rel_a",
            ..
        }))
    ));
    let no_eta = PaperAOptions {
        eta: 0.0,
        ..base.clone()
    };
    assert!(matches!(
        paper_a_loop(&no_eta),
        Err(SimError::Control(ControlError::InvalidParameter {
            name: "eta",
            ..
        }))
    ));
    let no_period = PaperAOptions {
        controller_period: 0.0,
        ..base.clone()
    };
    assert!(matches!(
        paper_a_loop(&no_period),
        Err(SimError::Control(ControlError::InvalidParameter {
            name: "sample_period",
            ..
        }))
    ));
    let no_step = PaperAOptions {
        step: -1e-4,
        ..base
    };
    assert_eq!(parameter_of(paper_a_loop(&no_step)), "step");
    assert_eq!(
        parameter_of(truth_loop(&no_step, Signal::constant(0.0).unwrap())),
        "step"
    );
}

#[test]
fn paper_b_scenarios() {
    let nominal = vs_plant::nonlinear::HysteresisCoefficients {
        m_t: 0.3,
        m_l: 1.2,
        m_r: 1.0,
        m_b: 0.25,
        m_s: 1.0,
        m_i: 1.0,
        c_t: 0.02,
        c_l: -0.02,
        c_r: 0.02,
        c_b: -0.02,
    };
    assert!(matches!(
        uncertainty_box(nominal, f64::NAN),
        Err(SimError::Plant(PlantError::InvalidParameter { .. }))
    ));
    assert_eq!(parameter_of(YawDamper::new(f64::NAN, 1.0, 0.01)), "gain");
    assert_eq!(parameter_of(YawDamper::new(1.0, 0.0, 0.01)), "washout pole");
    assert_eq!(parameter_of(YawDamper::new(1.0, 1.0, -0.01)), "period");
    let base = PaperBOptions::demonstration(Variation::Nominal);
    let no_eta = PaperBOptions { eta: -1.0, ..base };
    let eta_refused = |r: Result<(), SimError>| {
        assert!(matches!(
            r,
            Err(SimError::Control(ControlError::InvalidParameter {
                name: "eta",
                ..
            }))
        ));
    };
    eta_refused(siso_design(&no_eta, false).map(|_| ()));
    eta_refused(mimo_design(&no_eta).map(|_| ()));
    eta_refused(sensor_only_loop(&no_eta).map(|_| ()));
    eta_refused(siso_loop(&no_eta).map(|_| ()));
    eta_refused(mimo_loop(&no_eta).map(|_| ()));
    let no_step = PaperBOptions { step: 0.0, ..base };
    assert_eq!(parameter_of(yaw_damper_loop(&no_step)), "step");
}
