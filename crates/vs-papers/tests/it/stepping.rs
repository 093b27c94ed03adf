//! The paper-A loop stepped without a trace visits the rows of its trace.

use vs_papers::paper_a::scenario::{PaperAOptions, paper_a_loop};
use vs_sim::closed_loop::RunOptions;

#[test]
fn stepped_states_are_the_rows_of_the_trace() {
    let mut sim = paper_a_loop(&PaperAOptions::figure_3a().unwrap()).unwrap();
    let horizon = 0.05;
    let trace = sim.run(&RunOptions::new(horizon)).unwrap();
    let mut state = sim.start().unwrap();
    let columns: Vec<_> = (1..=5)
        .map(|i| trace.column(&format!("xp{i}")).unwrap().to_vec())
        .collect();
    let model: Vec<_> = (1..=5)
        .map(|i| trace.column(&format!("xm{i}")).unwrap().to_vec())
        .collect();
    let u = trace.column("u1").unwrap().to_vec();
    for k in 0..trace.len() - 1 {
        // Both entry points perform the same floating-point operations in the same order,
        // so the states agree bit for bit.
        for i in 0..5 {
            assert_eq!(
                state.plant_state()[i],
                columns[i][k],
                "xp{} at k = {k}",
                i + 1
            );
            assert_eq!(
                state.model_state()[i],
                model[i][k],
                "xm{} at k = {k}",
                i + 1
            );
        }
        sim.step(&mut state).unwrap();
        // The row at t_k records the u applied over [t_k, t_{k+1}].
        assert_eq!(state.actuator_output()[0], u[k]);
    }
    let end = sim.run_without_trace(horizon).unwrap();
    assert_eq!(end, state);
    assert_eq!(end.step_index(), trace.len() - 1);
    assert!((end.time() - horizon).abs() < 1e-12);
}
