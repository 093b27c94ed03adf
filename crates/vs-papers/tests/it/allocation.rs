//! The papers' loops step without allocating: a counting global allocator sees no
//! allocation in thousands of closed-loop steps.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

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

#[test]
fn paper_a_loop_steps_without_allocating() {
    use vs_papers::paper_a::scenario::{PaperAOptions, paper_a_loop};
    let mut sim = paper_a_loop(&PaperAOptions::figure_3a().unwrap()).unwrap();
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
    use vs_papers::paper_b::scenario::{PaperBOptions, Variation, mimo_loop, siso_loop};
    // The SISO loop with actuator and sensor hysteresis (observer, tabulated envelope
    // inverses, hysteresis-aware command) and the 2×2 MIMO loop: 2,000 steps of 1 ms each.
    let mut siso = siso_loop(&PaperBOptions::demonstration(Variation::Perturbed)).unwrap();
    let mut state = siso.start().unwrap();
    let before = ALLOCATIONS.with(Cell::get);
    for _ in 0..2_000 {
        siso.step(&mut state).unwrap();
    }
    let after = ALLOCATIONS.with(Cell::get);
    assert_eq!(after - before, 0, "allocations in 2,000 SISO steps");
    let mut mimo = mimo_loop(&PaperBOptions::demonstration(Variation::IntersectionsOnly)).unwrap();
    let mut state = mimo.start().unwrap();
    let before = ALLOCATIONS.with(Cell::get);
    for _ in 0..2_000 {
        mimo.step(&mut state).unwrap();
    }
    let after = ALLOCATIONS.with(Cell::get);
    assert_eq!(after - before, 0, "allocations in 2,000 MIMO steps");
}
