//! Paper A's model-following design on the printed matrices.

use faer::Mat;
use vs_control::ControlError;
use vs_control::model_following::UncertainPlant;
use vs_control::model_following::design::ModelFollowingOptions;

#[test]
fn design_from_poles_refuses_paper_a_full_model() {
    use vs_control::model_following::design_model_following_from_poles;
    use vs_design::Complex64;
    use vs_design::switching_surface::SwitchingSurfaceOptions;
    use vs_papers::paper_a::printed::{paper_a_model, paper_a_plant};
    // The 5-state reference model duplicates the speed (x2 − x3 never moves: an
    // uncontrollable mode at 0), so a design on the full pair is refused as unstabilisable.
    let plant_ss = paper_a_plant().unwrap();
    let model = paper_a_model().unwrap();
    let plant = UncertainPlant::with_relative_bounds(
        plant_ss.a().to_owned(),
        plant_ss.b().to_owned(),
        Mat::from_fn(5, 1, |i, _| if i == 0 { 1.0 } else { 0.0 }),
        0.2,
        0.1,
        vec![0.2],
    )
    .unwrap();
    let poles = [-4.0, -6.0].map(|p| Complex64::new(p, 0.0));
    let err = design_model_following_from_poles(
        &plant,
        model.a(),
        model.b(),
        &poles,
        &SwitchingSurfaceOptions::default(),
        &ModelFollowingOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            ControlError::Design(vs_design::DesignError::Unstabilisable { .. })
        ),
        "{err:?}"
    );
}
