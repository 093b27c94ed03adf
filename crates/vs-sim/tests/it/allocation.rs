//! The loop allocates nothing per step: the number of heap allocations of a run does not
//! depend on its length (only the set-up allocates: column names, the pre-allocated trace).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use vs_sim::closed_loop::RunConfig;

use crate::common::unit_sign_loop;

thread_local! {
    /// Allocations made by this thread (tests run on several threads).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// The system allocator, counting allocations per thread.
struct Counting;

// SAFETY: every call is forwarded unchanged to the system allocator; the thread-local
// counter is a `const`-initialised `Cell` that itself never allocates.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

fn allocations_of_run(horizon: f64) -> usize {
    let h = 1e-3;
    let mut sim = unit_sign_loop(h, 1e-2);
    let config = RunConfig {
        horizon,
        decimation: 1,
    };
    let before = ALLOCATIONS.with(Cell::get);
    let trace = sim.run(&config).unwrap();
    let after = ALLOCATIONS.with(Cell::get);
    assert_eq!(trace.len(), (horizon / h).round() as usize + 1);
    after - before
}

#[test]
fn run_allocations_do_not_grow_with_the_horizon() {
    let short = allocations_of_run(0.1);
    let long = allocations_of_run(5.0);
    // 100 steps against 5000: any per-step or per-row allocation would show here.
    assert!(short > 0, "the counter sees the set-up allocations");
    assert_eq!(short, long);
}

#[test]
fn paper_a_loop_steps_without_allocating() {
    use vs_sim::scenarios::paper_a::{PaperAConfig, paper_a_loop};
    let mut sim = paper_a_loop(&PaperAConfig::figure_3a().unwrap()).unwrap();
    let mut state = sim.start().unwrap();
    // The full Fig. 3a horizon, 2 s at h = 1e-4 s: 20,000 closed-loop steps with the
    // reference model, the VSMFC, the disturbance term and both exact-ZOH blocks.
    let before = ALLOCATIONS.with(Cell::get);
    for _ in 0..20_000 {
        sim.step(&mut state).unwrap();
    }
    let after = ALLOCATIONS.with(Cell::get);
    assert_eq!(after - before, 0, "allocations in 20,000 steps");
    assert_eq!(state.step_index(), 20_000);
    // The whole of run_without_trace (checks, reset, 20,000 steps) allocates nothing either:
    // there is no trace and no column names.
    let before = ALLOCATIONS.with(Cell::get);
    let end = sim.run_without_trace(2.0).unwrap();
    let after = ALLOCATIONS.with(Cell::get);
    assert_eq!(after - before, 0, "allocations of run_without_trace");
    assert_eq!(end, state);
}

#[test]
fn paper_b_loops_step_without_allocating() {
    use vs_sim::scenarios::paper_b::{PaperBConfig, Variation, mimo_loop, siso_loop};
    // The SISO loop with actuator and sensor hysteresis (observer, tabulated envelope
    // inverses, hysteresis-aware command) and the 2×2 MIMO loop: 2,000 steps of 1 ms each.
    let mut siso = siso_loop(&PaperBConfig::demonstration(Variation::Perturbed)).unwrap();
    let mut state = siso.start().unwrap();
    let before = ALLOCATIONS.with(Cell::get);
    for _ in 0..2_000 {
        siso.step(&mut state).unwrap();
    }
    let after = ALLOCATIONS.with(Cell::get);
    assert_eq!(after - before, 0, "allocations in 2,000 SISO steps");
    let mut mimo = mimo_loop(&PaperBConfig::demonstration(Variation::IntersectionsOnly)).unwrap();
    let mut state = mimo.start().unwrap();
    let before = ALLOCATIONS.with(Cell::get);
    for _ in 0..2_000 {
        mimo.step(&mut state).unwrap();
    }
    let after = ALLOCATIONS.with(Cell::get);
    assert_eq!(after - before, 0, "allocations in 2,000 MIMO steps");
}
