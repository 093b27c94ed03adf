//! The loop allocates nothing per step: the number of heap allocations of a run does not
//! depend on its length (only the set-up allocates: column names, the pre-allocated trace).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use vs_sim::closed_loop::RunOptions;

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
    let config = RunOptions::new(horizon);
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
