//! The printed matrices of paper A's example and the reduced reference model.

use nalgebra::DMatrix;
use vs_design::dense::{relative_spectrum_distance, to_nalgebra};
use vs_papers::paper_a::printed::{
    PAPER_A_AM, PAPER_A_MAM_INV, paper_a_m, paper_a_mam_inv, paper_a_model, paper_a_reduced_model,
};

#[test]
fn permuted_reduced_model_equals_the_printed_mam_inverse() {
    let reduced = paper_a_reduced_model().unwrap();
    let (a, b, _, _) = reduced.to_nalgebra();
    let m = to_nalgebra(paper_a_m().as_ref());
    // M⁻¹ by LU, not by the knowledge that M is a permutation.
    let m_inv = m.clone().try_inverse().unwrap();
    let mam = &m * &a * &m_inv;
    // A permutation moves entries without arithmetic: equality is exact.
    assert_eq!(mam, to_nalgebra(paper_a_mam_inv().as_ref()));
    for (i, row) in PAPER_A_MAM_INV.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            assert_eq!(mam[(i, j)], v);
        }
    }
    // MB = [0; B2] with B2 = 100 (regular form, eq 9).
    let mb = &m * &b;
    assert_eq!(
        mb,
        DMatrix::from_column_slice(4, 1, &[0.0, 0.0, 0.0, 100.0])
    );
}

#[test]
fn reduction_drops_only_the_duplicated_state() {
    // Rows 2 and 3 of A_m coincide, so x3 − x2 stays zero; the reduced model keeps every
    // other eigenvalue of A_m and loses the zero eigenvalue of x3 (column 3 of A_m is zero).
    assert_eq!(PAPER_A_AM[1], PAPER_A_AM[2]);
    let full = paper_a_model().unwrap();
    let reduced = paper_a_reduced_model().unwrap();
    let mut full_ev = full.poles().unwrap();
    let reduced_ev = reduced.poles().unwrap();
    // Remove one zero eigenvalue from the full set and compare the rest.
    let zero = full_ev.iter().position(|z| z.norm() < 1e-9).unwrap();
    full_ev.remove(zero);
    // The same spectrum computed from a 5×5 and a 4×4 matrix: agreement to 1e-9 relative to
    // the largest eigenvalue (~120) covers the eigensolver's backward error.
    assert!(relative_spectrum_distance(&reduced_ev, &full_ev) < 1e-9);
}
