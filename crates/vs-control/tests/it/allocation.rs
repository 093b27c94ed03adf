//! The run-time sliding-mode controllers allocate nothing in `update` or `diagnostics`: a
//! counting allocator (per thread) sees no allocation over thousands of updates.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use nalgebra::{SVector, Vector2, Vector4};
use vs_control::sliding_mode::{
    IntegralSurfaceDesign, ReachingLaw, SlidingModeOptions, SwitchingFunction, SwitchingMatrix,
    design_integral_tracker, design_regulator,
};
use vs_control::{Controller, LoopMeasurement};
use vs_design::StateSpace;
use vs_design::dense::from_rows;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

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

fn four_state_two_input() -> StateSpace {
    StateSpace::from_pair(
        from_rows(
            "A",
            &[
                &[0.0, 1.0, 0.0, 0.0],
                &[-1.0, -0.2, 0.5, 0.0],
                &[0.0, 0.0, 0.0, 1.0],
                &[0.3, 0.0, -2.0, -0.1],
            ],
        )
        .unwrap(),
        from_rows("B", &[&[0.0, 0.0], &[1.0, 0.0], &[0.0, 0.0], &[0.2, 1.0]]).unwrap(),
    )
    .unwrap()
}

#[test]
fn regulator_and_tracker_updates_do_not_allocate() {
    let sys = four_state_two_input();
    let c = SwitchingMatrix::from_poles(&sys, &[-1.0, -2.0], &Default::default()).unwrap();
    let options = SlidingModeOptions::new(1e-3, ReachingLaw::power_rate(1.0, 0.5).unwrap())
        .with_switching(SwitchingFunction::unit_vector(0.01).unwrap());
    let mut regulator = design_regulator(&sys, &c, &options)
        .unwrap()
        .controller::<4, 2>()
        .unwrap();
    let motor = StateSpace::from_pair(
        from_rows("A", &[&[0.0, 1.0], &[0.0, -20.0]]).unwrap(),
        from_rows("B", &[&[0.0], &[400.0]]).unwrap(),
    )
    .unwrap();
    let reference = StateSpace::from_pair(
        from_rows("A_r", &[&[0.0, 1.0], &[-64.0, -14.4]]).unwrap(),
        from_rows("B_r", &[&[0.0], &[64.0]]).unwrap(),
    )
    .unwrap();
    let surface =
        IntegralSurfaceDesign::from_poles(&motor, &[-10.0, -12.0], &Default::default()).unwrap();
    let mut tracker = design_integral_tracker(&motor, &reference, &surface, &options)
        .unwrap()
        .controller::<2, 1, 1>()
        .unwrap();
    let names = (regulator.diagnostic_names(), tracker.diagnostic_names());
    let mut out_r = vec![0.0; names.0.len()];
    let mut out_t = vec![0.0; names.1.len()];
    let mut m = LoopMeasurement {
        time: 0.0,
        reference: SVector::<f64, 0>::zeros(),
        model_state: SVector::<f64, 0>::zeros(),
        measured_output: Vector4::new(0.1, 0.0, -0.2, 0.0),
    };
    let mut mt = LoopMeasurement {
        time: 0.0,
        reference: SVector::<f64, 1>::new(1.0),
        model_state: Vector2::new(0.5, 0.0),
        measured_output: Vector2::zeros(),
    };
    let before = ALLOCATIONS.with(Cell::get);
    let mut acc = 0.0_f64;
    for k in 0..10_000 {
        m.measured_output[0] = 0.1 * (k as f64 * 1e-3).cos();
        mt.measured_output[0] = 0.4 * (k as f64 * 1e-3).sin();
        acc += regulator.update(&m)[0] + tracker.update(&mt)[0];
        regulator.diagnostics(&mut out_r);
        tracker.diagnostics(&mut out_t);
    }
    let after = ALLOCATIONS.with(Cell::get);
    assert!(acc.is_finite());
    assert_eq!(after - before, 0, "allocations in 10,000 updates");
    assert_eq!(names.0, ["S1", "S2", "ueq1", "ueq2", "k"]);
    assert_eq!(names.1, ["S1", "u01", "k"]);
}

#[test]
fn higher_order_updates_do_not_allocate() {
    use vs_control::higher_order::{
        Discretisation, GainCondition, GaoReachingLaw, GaoRegulator, QuasiContinuous,
        RobustExactDifferentiator, SignLawOptions, SignLawRegulator, SuperTwistingGains,
        SuperTwistingOptions, SuperTwistingRegulator,
    };
    let sys = four_state_two_input();
    let c = SwitchingMatrix::from_poles(&sys, &[-1.0, -2.0], &Default::default()).unwrap();
    let gains = SuperTwistingGains::from_lipschitz_bound(1.0, GainCondition::Levant).unwrap();
    let explicit = SuperTwistingOptions::new(1e-3, gains);
    let mut st_explicit = SuperTwistingRegulator::<4, 2>::new(&sys, &c, &explicit).unwrap();
    let implicit = explicit.with_discretisation(Discretisation::Implicit);
    let mut st_implicit = SuperTwistingRegulator::<4, 2>::new(&sys, &c, &implicit).unwrap();
    let mut sign =
        SignLawRegulator::<4, 2>::new(&sys, &c, &SignLawOptions::new(1e-3, 1.0)).unwrap();
    let gao_law = GaoReachingLaw::new(1.0, 2.0).unwrap();
    let mut gao = GaoRegulator::<4, 2>::new(&sys, &c, gao_law, 1e-3).unwrap();
    let mut qc = QuasiContinuous::<4>::new(10.0, 1e-3).unwrap();
    let mut red = RobustExactDifferentiator::<6>::new(1.0, 1e-3, [0.0; 6]).unwrap();
    let names = [
        st_explicit.diagnostic_names(),
        st_implicit.diagnostic_names(),
        sign.diagnostic_names(),
        gao.diagnostic_names(),
    ];
    let mut outs: Vec<Vec<f64>> = names.iter().map(|n| vec![0.0; n.len()]).collect();
    let mut m = LoopMeasurement {
        time: 0.0,
        reference: SVector::<f64, 0>::zeros(),
        model_state: SVector::<f64, 0>::zeros(),
        measured_output: Vector4::new(0.1, 0.0, -0.2, 0.0),
    };
    let before = ALLOCATIONS.with(Cell::get);
    let mut acc = 0.0_f64;
    for k in 0..10_000 {
        m.measured_output[0] = 0.1 * (k as f64 * 1e-3).cos();
        acc += st_explicit.update(&m)[0] + st_implicit.update(&m)[1];
        acc += sign.update(&m)[0] + gao.update(&m)[1] + qc.update(&m)[0];
        acc += red.update(m.measured_output[0])[5];
        st_explicit.diagnostics(&mut outs[0]);
        st_implicit.diagnostics(&mut outs[1]);
        sign.diagnostics(&mut outs[2]);
        gao.diagnostics(&mut outs[3]);
    }
    let after = ALLOCATIONS.with(Cell::get);
    assert!(acc.is_finite());
    assert_eq!(after - before, 0, "allocations in 10,000 updates");
}
