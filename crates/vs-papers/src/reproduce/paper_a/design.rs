//! Paper A's printed data and the design computations: controllability, Erzberger
//! conditions, the Jacobian of eqs 1–4 against the printed A_p, and the switching vectors.

use crate::paper_a::form::{PaperAForm, compare_with_printed_ap};
use crate::paper_a::printed::{
    PAPER_A_C, PAPER_A_REDUCED_STATES, paper_a_m, paper_a_model, paper_a_plant,
    paper_a_reconstruction, paper_a_reduced_model,
};
use crate::paper_a::scenario::{PAPER_A_SLIDING_POLES, computed_surface};
use faer::Mat;
use num_complex::Complex64;
use vs_design::controllability::{RankOptions, controllability};
use vs_design::dense::{eigenvalues, from_static};
use vs_design::model_following::erzberger;
use vs_design::regular_form::RegularForm;
use vs_design::sliding::sliding_mode_analysis;
use vs_design::switching_surface::{SwitchingSurfaceOptions, design_switching_surface};
use vs_plant::models::DcMotor;
use vs_plant::models::linearisation::MotorControl;

use crate::reproduce::Context;
use crate::reproduce::e;
use crate::reproduce::report::{complex_list, matrix, num};
use crate::reproduce::summary::Check;

fn record_list(ctx: &mut Context, name: &str, zs: &[Complex64], check: Check) {
    for (k, z) in zs.iter().enumerate() {
        ctx.summary.number(format!("{name}[{k}].re"), z.re, check);
        ctx.summary.number(format!("{name}[{k}].im"), z.im, check);
    }
}

/// Eigenvalue check: absolute 1e-8 (eigenvalues of matrices with entries up to 6.7e3).
const EIG: Check = Check::Close {
    rel: 1e-8,
    abs: 1e-8,
};

/// The tables of item 1.
pub fn data_tables(ctx: &mut Context) -> Result<(), String> {
    let plant = paper_a_plant().map_err(e)?;
    let model = paper_a_model().map_err(e)?;
    let reduced = paper_a_reduced_model().map_err(e)?;
    ctx.report
        .heading(3, "A.1 The printed data and what it satisfies");
    ctx.report.para(
        "Printed plant (A_p, B_p) and reference model (A_m, B_m), section 5; state \
         x = [∫(Δω_ref − Δω) dt, Δω, Δω', Δi_a, Δi_f], armature control, D = e1.",
    );
    ctx.report.code(&format!(
        "A_p =\n{}\nB_p^T = {}\n\nA_m =\n{}\nB_m^T = {}",
        matrix(plant.a(), 5),
        matrix(plant.b().transpose(), 5).trim(),
        matrix(model.a(), 5),
        matrix(model.b().transpose(), 5).trim()
    ));

    // Controllability.
    let mut rows = Vec::new();
    for (label, key, sys) in [
        ("plant (A_p, B_p)", "plant", &plant),
        ("model (A_m, B_m)", "model", &model),
        (
            "reduced model, states [x1, x2, x4, x5]",
            "reduced_model",
            &reduced,
        ),
    ] {
        let r = controllability(sys.a(), sys.b(), &RankOptions::default()).map_err(e)?;
        let poles = eigenvalues(sys.a()).map_err(e)?;
        let flagged: Vec<Complex64> = r
            .pbh
            .iter()
            .filter(|t| !t.controllable)
            .map(|t| t.eigenvalue)
            .collect();
        ctx.summary.number(
            format!("paper_a.controllability.{key}.rank"),
            r.rank as f64,
            Check::EXACTISH,
        );
        record_list(
            ctx,
            &format!("paper_a.controllability.{key}.uncontrollable_modes"),
            &r.uncontrollable_modes,
            EIG,
        );
        record_list(ctx, &format!("paper_a.open_loop.{key}.poles"), &poles, EIG);
        rows.push(vec![
            label.to_string(),
            complex_list(&poles, 4),
            format!("{} of {}", r.rank, r.n_states),
            if r.uncontrollable_modes.is_empty() {
                "—".into()
            } else {
                complex_list(&r.uncontrollable_modes, 4)
            },
            complex_list(&flagged, 4),
        ]);
    }
    ctx.report.table(
        &[
            "pair",
            "eigenvalues of A",
            "controllable dimension (staircase)",
            "uncontrollable modes",
            "PBH: modes failing rank [λI − A, B] = n",
        ],
        &rows,
    );
    ctx.report.para(
        "The paper assumes both pairs stabilisable (section 4). The model has two \
         uncontrollable modes: the field current (x5, −1: nothing drives it) and the \
         difference x2 − x3 (0: rows 2 and 3 of A_m are identical, so that difference never \
         moves). The 0 mode makes the full model pair not stabilisable in the strict sense; \
         it is harmless because it is the duplicated speed state, which is why the paper \
         designs on the reduced model without x3.",
    );

    // Erzberger.
    let mf = erzberger(plant.a(), plant.b(), model.a(), model.b(), 1e-9).map_err(e)?;
    ctx.summary.number(
        "paper_a.erzberger.state_residual_norm",
        mf.state_residual_norm(),
        Check::EXACTISH,
    );
    ctx.summary.number(
        "paper_a.erzberger.input_residual_norm",
        mf.input_residual_norm(),
        Check::EXACTISH,
    );
    ctx.summary.number(
        "paper_a.erzberger.unmatched_entries",
        mf.unmatched_entries().len() as f64,
        Check::EXACTISH,
    );
    let rows: Vec<Vec<String>> = mf
        .unmatched_entries()
        .iter()
        .map(|u| {
            vec![
                u.matrix.to_string(),
                format!("({}, {})", u.row + 1, u.col + 1),
                num(u.value, 5),
            ]
        })
        .collect();
    ctx.report.para(&format!(
        "**Perfect model following does not hold.** Section 4 assumes the Erzberger conditions \
         `(I − B B⁺)(A_m − A_p) = 0`, `(I − B B⁺) B_m = 0`. On the printed matrices the first \
         residual has Frobenius norm {} and the second {}: the input residual vanishes \
         (B_m = 0.9 B_p), but {} entries of A_m − A_p lie outside the range of B_p = b e4 and no \
         control can cancel them. They are the mechanical rows (2 and 3), where the model is \
         the motor without backlash and the plant carries the first-order lag:",
        num(mf.state_residual_norm(), 5),
        num(mf.input_residual_norm(), 3),
        mf.unmatched_entries().len()
    ));
    ctx.report
        .table(&["residual", "entry (row, col), 1-based", "value"], &rows);
    ctx.report.para(
        "The sliding mode therefore cannot make the error vanish: the simulations below show \
         the remaining tracking error, and that it is what the ideal sliding motion \
         predicts (to about 1 %, section A.4 and the vs-sim tests).",
    );

    // Jacobian against the printed A_p.
    let rec = paper_a_reconstruction().map_err(e)?;
    let motor = DcMotor::new(rec.params);
    let lin =
        PaperAForm::of_motor(&motor, &rec.operating_point, MotorControl::Armature).map_err(e)?;
    let diffs = compare_with_printed_ap(&lin.a, 1e-3).map_err(e)?;
    let op = rec.operating_point;
    ctx.report.para(&format!(
        "**Linearisation of eqs (1)–(4).** A physical motor and operating point reproducing the \
         printed A_p and B_p (computed from their entries, with two documented choices: \
         ω'_0 = 180 rad/s = 1 p.u., R_f = 60 Ω): ω'_0 = {} rad/s, i_a0 = {} A, i_f0 = {} A, \
         v_a0 = {} V, and a load torque τ_L0 = {} N·m that eq (3) needs for equilibrium. With the \
         back-EMF corrected to K_e i_f ω' (the print has K_e i_a ω), the Jacobian agrees with the \
         printed A_p except in {} entries:",
        num(op.motor_speed(), 5),
        num(op.armature_current(), 5),
        num(op.field_current(), 5),
        num(op.armature_voltage(), 5),
        num(op.load_torque(), 4),
        diffs.len()
    ));
    let rows: Vec<Vec<String>> = diffs
        .iter()
        .map(|d| {
            vec![
                format!("({}, {})", d.row + 1, d.col + 1),
                num(d.computed, 5),
                num(d.printed, 5),
            ]
        })
        .collect();
    ctx.report.table(
        &["entry (row, col)", "Jacobian of eqs 1–4", "printed A_p"],
        &rows,
    );
    ctx.summary.number(
        "paper_a.jacobian.differing_entries",
        diffs.len() as f64,
        Check::EXACTISH,
    );
    let jac_poles = eigenvalues(from_static(&lin.a).as_ref()).map_err(e)?;
    let printed_poles = eigenvalues(plant.a()).map_err(e)?;
    record_list(ctx, "paper_a.jacobian.poles", &jac_poles, EIG);
    ctx.report.para(&format!(
        "The print's symbolic A puts friction (−f/J) and back-EMF (−K_e i_f/L_a) under the load \
         speed ω (column 2) where eqs (3) and (1) put them under the motor speed ω' (column 3). \
         The two agree only for a rigid gear. The difference matters: the printed A_p has \
         eigenvalues {}, the Jacobian {}. The reproduction runs on the printed matrices, as the \
         paper did.",
        complex_list(&printed_poles, 4),
        complex_list(&jac_poles, 4)
    ));
    Ok(())
}

/// The switching-vector table of item 2.
pub fn switching_vectors(ctx: &mut Context) -> Result<(), String> {
    let plant = paper_a_plant().map_err(e)?;
    let model = paper_a_model().map_err(e)?;
    let reduced = paper_a_reduced_model().map_err(e)?;
    ctx.report
        .heading(3, "A.2 The switching vector (section 4-2, section 5)");
    let printed_m = paper_a_m();
    let rf_printed = RegularForm::with_transform(
        reduced.a(),
        reduced.b(),
        printed_m.as_ref(),
        &Default::default(),
    )
    .map_err(e)?;
    let rf_qr = RegularForm::from_qr(reduced.a(), reduced.b()).map_err(e)?;
    ctx.report.para(
        "The printed M (4×4) only fits the reduced reference model on [x1, x2, x4, x5] (x3 \
         duplicates x2): it swaps x4 and x5 so that MB = [0; B2], and `MAM⁻¹` computed with it \
         equals the printed matrix exactly. The QR-based M of `vs-design` gives an orthogonal \
         alternative:",
    );
    ctx.report.code(&format!(
        "printed M:\n{}\nM A M^-1 (printed M):\n{}\nQR-based M:\n{}\nB2 (printed M) = {}, B2 (QR) = {}",
        matrix(printed_m.as_ref(), 4),
        matrix(rf_printed.a_transformed(), 5),
        matrix(rf_qr.transform(), 5),
        num(rf_printed.b2()[(0, 0)], 5),
        num(rf_qr.b2()[(0, 0)], 5)
    ));

    let surface = computed_surface().map_err(e)?;
    let placement = surface.placement().ok_or("no sliding subsystem")?;
    let poles = PAPER_A_SLIDING_POLES.map(|p| Complex64::new(p, 0.0));
    let qr_surface = design_switching_surface(
        reduced.a(),
        reduced.b(),
        &poles,
        &SwitchingSurfaceOptions::default(),
    )
    .map_err(e)?;
    let mut c_computed = [0.0; 5];
    let mut c_qr = [0.0; 5];
    for (k, &s) in PAPER_A_REDUCED_STATES.iter().enumerate() {
        c_computed[s] = surface.c()[(0, k)];
        c_qr[s] = qr_surface.c()[(0, k)];
    }
    // Normalise the QR-based C like the printed one (coefficient of x4 = 1) to compare.
    let scale = c_qr[3];
    let c_qr: Vec<f64> = c_qr.iter().map(|x| x / scale).collect();
    for (k, v) in c_computed.iter().enumerate() {
        ctx.summary.number(
            format!("paper_a.switching.c_computed[{k}]"),
            *v,
            Check::EXACTISH,
        );
    }
    ctx.report.para(&format!(
        "Poles −4 and −6 asked for the pair (A11, A12). That pair has one uncontrollable mode, \
         {} (the field current: its row of A11 is [0 0 −1] and A12 has no entry there), which \
         placement detects, leaves where it is and reports; only two poles can be assigned, as \
         the paper's choice of two implies. The placement accuracy is {} (largest relative \
         distance of the achieved poles to the requested set).",
        complex_list(placement.uncontrollable_modes(), 4),
        num(placement.accuracy(), 2)
    ));

    let printed_c = Mat::from_fn(1, 5, |_, j| PAPER_A_C[j]);
    let computed_c = Mat::from_fn(1, 5, |_, j| c_computed[j]);
    let reduce = |c: &Mat<f64>| Mat::from_fn(1, 4, |_, j| c[(0, PAPER_A_REDUCED_STATES[j])]);
    let mut rows = Vec::new();
    for (label, key, c) in [
        ("printed", "printed", &printed_c),
        ("computed", "computed", &computed_c),
    ] {
        let on_reduced =
            sliding_mode_analysis(reduced.a(), reduced.b(), reduce(c).as_ref()).map_err(e)?;
        let on_model = sliding_mode_analysis(model.a(), plant.b(), c.as_ref()).map_err(e)?;
        let on_plant = sliding_mode_analysis(plant.a(), plant.b(), c.as_ref()).map_err(e)?;
        record_list(
            ctx,
            &format!("paper_a.switching.{key}.sliding_reduced"),
            on_reduced.sliding_eigenvalues(),
            EIG,
        );
        record_list(
            ctx,
            &format!("paper_a.switching.{key}.sliding_model"),
            on_model.sliding_eigenvalues(),
            EIG,
        );
        record_list(
            ctx,
            &format!("paper_a.switching.{key}.sliding_plant"),
            on_plant.sliding_eigenvalues(),
            EIG,
        );
        let cstr: Vec<String> = (0..5).map(|j| num(c[(0, j)], 4)).collect();
        rows.push(vec![
            label.to_string(),
            format!("[{}]", cstr.join(", ")),
            complex_list(on_reduced.sliding_eigenvalues(), 4),
            complex_list(on_model.sliding_eigenvalues(), 4),
            complex_list(on_plant.sliding_eigenvalues(), 4),
        ]);
    }
    // The same procedure on the full five-state pair (A_m, B_p), whose uncontrollable 0 mode
    // (x2 − x3) must be explicitly allowed.
    let full_options = SwitchingSurfaceOptions {
        placement: vs_design::placement::PlacementOptions {
            allow_unstabilisable: true,
            ..Default::default()
        },
        ..SwitchingSurfaceOptions::default()
    };
    let full = design_switching_surface(model.a(), plant.b(), &poles, &full_options).map_err(e)?;
    let scale_full = full.c()[(0, 3)];
    let c_full = Mat::from_fn(1, 5, |_, j| full.c()[(0, j)] / scale_full);
    let on_plant_full = sliding_mode_analysis(plant.a(), plant.b(), c_full.as_ref()).map_err(e)?;
    for k in 0..5 {
        ctx.summary.number(
            format!("paper_a.switching.c_full_model[{k}]"),
            c_full[(0, k)],
            Check::EXACTISH,
        );
    }
    let full_placement = full.placement().ok_or("no sliding subsystem")?;
    let cstr: Vec<String> = (0..5).map(|j| num(c_full[(0, j)], 4)).collect();
    rows.push(vec![
        "computed on the 5-state (A_m, B_p), marginal mode allowed".into(),
        format!("[{}]", cstr.join(", ")),
        "—".into(),
        complex_list(full.sliding().sliding_eigenvalues(), 4),
        complex_list(on_plant_full.sliding_eigenvalues(), 4),
    ]);
    let cstr: Vec<String> = c_qr.iter().map(|v| num(*v, 4)).collect();
    rows.push(vec![
        "computed, QR-based M".into(),
        format!("[{}]", cstr.join(", ")),
        complex_list(qr_surface.sliding().sliding_eigenvalues(), 4),
        "—".into(),
        "—".into(),
    ]);
    ctx.report.table(
        &[
            "C",
            "C = [c1 … c5]",
            "sliding eigenvalues, reduced model",
            "on (A_m, B_p), 5 states",
            "on (A_p, B_p), 5 states",
        ],
        &rows,
    );
    ctx.report.para(&format!(
        "On the full five-state pair the procedure finds the uncontrollable modes {} of \
         (A11, A12) and, once the marginal one is explicitly allowed, splits the speed \
         coefficient equally between x2 and x3: the printed C has exactly that structure (equal \
         x2 and x3 entries, 0 on x5), which suggests the paper designed on the full model; its \
         numbers still differ from what the procedure gives.",
        complex_list(full_placement.uncontrollable_modes(), 3)
    ));
    ctx.report.para(
        "**The printed C does not give the poles it claims.** On the reduced model it yields a \
         complex pair in the right half-plane; on the five-state pairs, eigenvalues near +1 and \
         +3. The C computed by the stated procedure gives exactly −4, −6 and the fixed field \
         mode −1 on the reduced model; on the five-state model it adds the 0 mode of the \
         duplicated speed. With the printed M and with the QR-based M the procedure gives the \
         same surface (the same C after normalising the x4 coefficient to 1), as it must: the \
         sliding dynamics do not depend on the choice of M. Independent check: \
         `crates/vs-design/tests/reference/paper_a_design.py` (scipy `place_poles`, numpy \
         eigenvalues) gives the same C and eigenvalues to 1e-9. On the reduced model the \
         sliding motion of x1, x2 has the characteristic polynomial \
         s² + (0.5336 + 5.769 c2) s − 5.769 c1 (x5 decays on its own), so a stable surface \
         needs c1 < 0 and c2 > −0.0925; the printed c2 = −0.398 violates the second.",
    );
    Ok(())
}
