//! Lane-parallel campaigns: the runs of a campaign are independent, so [`LANES`] of them
//! advance together, each closed-loop operation acting on SIMD registers that hold the value
//! of every lane. One run alone is bound by the latency of its step's chain of
//! dependent operations; [`LANES`] runs share that chain.
//!
//! [`run_lane_campaign`] takes the same sampler and the same loop as a scalar campaign
//! that runs `build(i, p)?.run_without_trace(horizon)` through
//! [`run_campaign`](super::run_campaign), and
//! returns the same [`Campaign`]: every run's outcome bit for bit (a lane performs the
//! scalar loop's floating-point operations in the same order, without fused
//! multiply–add; `tests/it/lanes.rs` asserts the identity over seeded campaigns).
//!
//! **What runs in lanes.** A loop whose plant is an [`ExactZoh`] without parameter changes
//! and with output equal to its state, whose reference model is an [`ExactZoh`] of that kind
//! or [`NoBlock`](crate::propagator::NoBlock), with [`Passthrough`] actuator and sensor and a
//! controller with a lane form ([`LaneController`]: the sliding-mode regulator on a linear
//! surface, the model-following law), with any reference and disturbance signals. The runs
//! of one group of [`LANES`] must share the step, the controller period and the number of
//! steps, and their controllers the switching function and reaching law (each with its own
//! parameters); the matrices, gains, signals and initial states are each run's own. A group
//! that does not qualify, the last group when the number of runs is not a multiple of
//! [`LANES`], and a run whose state or output turns non-finite (or whose state sum
//! overflows) run again through the scalar loop, which then gives the outcome (and the
//! error it names). [`Campaign::lane_runs`] counts the runs whose outcome came from lanes.
//!
//! **Dispatch.** The step loop is compiled for the widest instruction set the CPU has at
//! run time ([`pulp::Arch`]: AVX2 on x86-64-v3, SSE2 otherwise), in one binary.

use std::time::Instant;

use nalgebra::SVector;
use pulp::{Arch, Simd, WithSimd};
use rand_chacha::ChaCha8Rng;
use rayon::iter::{IntoParallelIterator, ParallelIterator};
use vs_control::lanes::{LaneController, Lanes, gather_vector, lane_vector};

use super::{Campaign, CampaignOptions, build_pool, progress_bar, run_rng};
use crate::SimError;
use crate::closed_loop::{ClosedLoop, LoopState, grid_steps};
use crate::elements::Passthrough;
use crate::propagator::{ExactZoh, LanePropagator, Propagator, ZohLanes};

/// Runs advanced together: eight `f64` lanes, two AVX2 registers (four SSE2 registers) per
/// value, so that two independent chains of dependent operations are in flight at once.
/// Against four lanes (one register), the paper-A campaign takes about 20 % less CPU time per
/// run (`docs/performance.md`, "Eight lanes").
pub const LANES: usize = 8;

/// The loop a lane-parallel campaign runs: an exactly discretised plant whose output is its
/// state, a reference model, pass-through actuator and sensor, and a controller.
pub type LaneLoop<Model, Ctrl, const NP: usize, const NM: usize, const R: usize, const M: usize> =
    ClosedLoop<ExactZoh<NP, M, NP>, Model, Passthrough, Passthrough, Ctrl, NP, NM, R>;

/// The outcome of one run: its final loop state, as [`ClosedLoop::run_without_trace`].
pub type LaneOutcome<const NP: usize, const NM: usize, const M: usize> =
    Result<LoopState<NP, NM, M>, SimError>;

/// Runs `options.runs` closed loops over `horizon`, [`LANES`] at a time, on a pool of its
/// own. Run `i` draws `p = sample(&mut run_rng(seed, i), i)`, builds its loop with
/// `build(i, &p)` and runs it from its initial state without a trace; its outcome is,
/// bit for bit, that of `build(i, &p)?.run_without_trace(horizon)` (see the module
/// documentation for what runs in lanes and what falls back to the scalar loop).
///
/// # Errors
/// As [`run_campaign`](super::run_campaign): [`SimError::InvalidCount`] when `runs = 0` or
/// `threads = Some(0)`, [`SimError::ThreadPool`] when the pool cannot be built. A run's
/// own errors (its build, its horizon, a non-finite state) are that run's outcome.
pub fn run_lane_campaign<
    P,
    Model,
    Ctrl,
    S,
    B,
    const NP: usize,
    const NM: usize,
    const R: usize,
    const M: usize,
>(
    options: &CampaignOptions,
    horizon: f64,
    sample: S,
    build: B,
) -> Result<Campaign<P, LoopState<NP, NM, M>, SimError>, SimError>
where
    P: Send,
    Model: LanePropagator<LANES, NM, R, NM> + Send,
    Ctrl: LaneController<LANES, NM, NP, R, M> + Send,
    S: Fn(&mut ChaCha8Rng, usize) -> P + Sync,
    B: Fn(usize, &P) -> Result<LaneLoop<Model, Ctrl, NP, NM, R, M>, SimError> + Sync,
{
    super::check_counts(options)?;
    let pool = build_pool(options.threads, None)?;
    let bar = progress_bar(options.progress, options.runs);
    let seed = options.seed;
    let groups = options.runs.div_ceil(LANES);
    let start = Instant::now();
    let records: Vec<Vec<(P, LaneOutcome<NP, NM, M>, bool)>> = pool.install(|| {
        (0..groups)
            .into_par_iter()
            .map(|g| {
                let first = g * LANES;
                let last = (first + LANES).min(options.runs);
                let group: Vec<(usize, P)> = (first..last)
                    .map(|i| (i, sample(&mut run_rng(seed, i), i)))
                    .collect();
                let outcomes = run_group(&group, horizon, &build);
                bar.inc((last - first) as u64);
                group
                    .into_iter()
                    .zip(outcomes)
                    .map(|((_, p), (outcome, laned))| (p, outcome, laned))
                    .collect()
            })
            .collect()
    });
    let wall_time = start.elapsed();
    bar.finish();
    let mut parameters = Vec::with_capacity(options.runs);
    let mut outcomes = Vec::with_capacity(options.runs);
    let mut lane_runs = 0;
    for (p, outcome, laned) in records.into_iter().flatten() {
        parameters.push(p);
        outcomes.push(outcome);
        lane_runs += usize::from(laned);
    }
    Ok(Campaign {
        seed,
        parameters,
        outcomes,
        threads: pool.current_num_threads(),
        wall_time,
        lane_runs,
    })
}

/// The outcomes of one group of runs, each with whether it came from lanes.
fn run_group<P, Model, Ctrl, B, const NP: usize, const NM: usize, const R: usize, const M: usize>(
    group: &[(usize, P)],
    horizon: f64,
    build: &B,
) -> Vec<(LaneOutcome<NP, NM, M>, bool)>
where
    Model: LanePropagator<LANES, NM, R, NM>,
    Ctrl: LaneController<LANES, NM, NP, R, M>,
    B: Fn(usize, &P) -> Result<LaneLoop<Model, Ctrl, NP, NM, R, M>, SimError>,
{
    let built: Vec<Result<LaneLoop<Model, Ctrl, NP, NM, R, M>, SimError>> =
        group.iter().map(|(i, p)| build(*i, p)).collect();
    let scalar = |sim: Result<LaneLoop<Model, Ctrl, NP, NM, R, M>, SimError>| {
        sim.and_then(|mut sim| sim.run_without_trace(horizon))
    };
    if built.len() != LANES || built.iter().any(Result::is_err) {
        return built.into_iter().map(|sim| (scalar(sim), false)).collect();
    }
    let loops: Vec<LaneLoop<Model, Ctrl, NP, NM, R, M>> =
        built.into_iter().filter_map(Result::ok).collect();
    let Ok(mut loops) = <[LaneLoop<Model, Ctrl, NP, NM, R, M>; LANES]>::try_from(loops) else {
        // Not reached: the group has LANES loops, all built.
        return Vec::new();
    };
    match run_in_lanes(&mut loops, horizon) {
        Some(states) => loops
            .into_iter()
            .zip(states)
            .map(|(mut sim, state)| match state {
                Some(state) => (Ok(state), true),
                // A lane that turned non-finite: the scalar loop gives its outcome.
                None => (sim.run_without_trace(horizon), false),
            })
            .collect(),
        None => loops
            .into_iter()
            .map(|mut sim| (sim.run_without_trace(horizon), false))
            .collect(),
    }
}

/// The final states of [`LANES`] loops run together, `None` for a lane that turned
/// non-finite; `None` altogether when the loops cannot share lanes (or one cannot start).
fn run_in_lanes<Model, Ctrl, const NP: usize, const NM: usize, const R: usize, const M: usize>(
    loops: &mut [LaneLoop<Model, Ctrl, NP, NM, R, M>; LANES],
    horizon: f64,
) -> Option<[Option<LoopState<NP, NM, M>>; LANES]>
where
    Model: LanePropagator<LANES, NM, R, NM>,
    Ctrl: LaneController<LANES, NM, NP, R, M>,
{
    // What `run_without_trace` checks, lane by lane; the lanes must agree on the grid.
    let mut starts = Vec::with_capacity(LANES);
    for sim in loops.iter_mut() {
        sim.check_steps().ok()?;
        let n_steps = grid_steps(horizon, sim.plant.step_size()).ok()?;
        let state = sim.start().ok()?;
        starts.push((n_steps, state));
    }
    let starts: [(usize, LoopState<NP, NM, M>); LANES] = starts.try_into().ok()?;
    let (n_steps, first) = starts.first()?;
    if starts.iter().any(|(n, s)| {
        n != n_steps
            || s.step.to_bits() != first.step.to_bits()
            || s.sample_ratio != first.sample_ratio
    }) {
        return None;
    }
    let plant = <ExactZoh<NP, M, NP> as LanePropagator<LANES, NP, M, NP>>::gather(
        loops.each_ref().map(|sim| &sim.plant),
    )?;
    let model = Model::gather(loops.each_ref().map(|sim| &sim.model))?;
    let mut controller = Ctrl::gather(loops.each_ref().map(|sim| &sim.controller))?;
    let kernel = Kernel {
        loops,
        plant,
        model,
        controller: &mut controller,
        n_steps: *n_steps,
        step: first.step,
        sample_ratio: first.sample_ratio,
        disturbed: starts.each_ref().map(|(_, s)| s.disturbed),
        plant_state: gather_vector(starts.each_ref().map(|(_, s)| &s.plant_state)),
        model_state: gather_vector(starts.each_ref().map(|(_, s)| &s.model_state)),
    };
    let finished = Arch::new().dispatch(kernel);
    let mut out = [None; LANES];
    for (l, (slot, (_, start))) in out.iter_mut().zip(starts).enumerate() {
        if finished.finite.get(l).is_some_and(|&f| f) {
            *slot = Some(LoopState {
                step_index: finished.steps,
                grid_index: finished.grid_index,
                until_sample: finished.until_sample,
                plant_state: lane_vector(&finished.plant_state, l),
                model_state: lane_vector(&finished.model_state, l),
                controller_output: lane_vector(&finished.output, l),
                actuator_output: lane_vector(&finished.output, l),
                ..start
            });
        }
    }
    Some(out)
}

/// Everything the step loop reads, gathered once per group.
struct Kernel<'a, Model, Ctrl, const NP: usize, const NM: usize, const R: usize, const M: usize>
where
    Model: LanePropagator<LANES, NM, R, NM>,
    Ctrl: LaneController<LANES, NM, NP, R, M>,
{
    loops: &'a [LaneLoop<Model, Ctrl, NP, NM, R, M>; LANES],
    plant: ZohLanes<NP, M, LANES>,
    model: Model::Lanes,
    controller: &'a mut Ctrl::Lanes,
    n_steps: usize,
    step: f64,
    sample_ratio: usize,
    disturbed: [bool; LANES],
    plant_state: [Lanes<LANES>; NP],
    model_state: [Lanes<LANES>; NM],
}

/// The state of the lanes after the last step.
struct Finished<const NP: usize, const NM: usize, const M: usize> {
    steps: usize,
    grid_index: f64,
    until_sample: usize,
    plant_state: [Lanes<LANES>; NP],
    model_state: [Lanes<LANES>; NM],
    output: [Lanes<LANES>; M],
    finite: [bool; LANES],
}

impl<Model, Ctrl, const NP: usize, const NM: usize, const R: usize, const M: usize> WithSimd
    for Kernel<'_, Model, Ctrl, NP, NM, R, M>
where
    Model: LanePropagator<LANES, NM, R, NM>,
    Ctrl: LaneController<LANES, NM, NP, R, M>,
{
    type Output = Finished<NP, NM, M>;

    // Always inlined into the dispatch's function, so that the step loop is compiled with the
    // instruction set the dispatch selected.
    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) -> Self::Output {
        self.run()
    }
}

impl<Model, Ctrl, const NP: usize, const NM: usize, const R: usize, const M: usize>
    Kernel<'_, Model, Ctrl, NP, NM, R, M>
where
    Model: LanePropagator<LANES, NM, R, NM>,
    Ctrl: LaneController<LANES, NM, NP, R, M>,
{
    /// The steps of [`ClosedLoop::step`] in every lane.
    #[inline(always)]
    fn run(self) -> Finished<NP, NM, M> {
        let mut plant_state = self.plant_state;
        let mut model_state = self.model_state;
        let mut output = [[0.0; LANES]; M];
        let mut grid_index = 0.0;
        let mut until_sample = 0;
        // Stays 0 while every value of the lane is finite, NaN from the first that is not
        // (0 · ±∞ and 0 · NaN are NaN): one multiply–add per value instead of a branch.
        let mut poison = [0.0; LANES];
        let any_disturbed = self.disturbed.iter().any(|&d| d);
        let mut reference = [[0.0; LANES]; R];
        let mut disturbance = [[0.0; LANES]; NP];
        let mut pushed = [false; LANES];
        for _ in 0..self.n_steps {
            let t = grid_index * self.step;
            for (l, sim) in self.loops.iter().enumerate() {
                for (value, signal) in reference.iter_mut().zip(&sim.reference) {
                    if let Some(v) = value.get_mut(l) {
                        *v = signal.value(t);
                    }
                }
            }
            if until_sample == 0 {
                until_sample = self.sample_ratio;
                output =
                    Ctrl::update_lanes(self.controller, &reference, &model_state, &plant_state);
                for v in &output {
                    for (p, &v) in poison.iter_mut().zip(v) {
                        *p += v * 0.0;
                    }
                }
            }
            until_sample -= 1;
            let d = if any_disturbed {
                self.sum_disturbances(t, &mut disturbance, &mut pushed);
                Some((&disturbance, &pushed))
            } else {
                None
            };
            <ExactZoh<NP, M, NP> as LanePropagator<LANES, NP, M, NP>>::advance_lanes(
                &self.plant,
                &mut plant_state,
                &output,
                d,
            );
            Model::advance_lanes(&self.model, &mut model_state, &reference, None);
            grid_index += 1.0;
            for x in plant_state.iter().chain(&model_state) {
                for (p, &x) in poison.iter_mut().zip(x) {
                    *p += x * 0.0;
                }
            }
        }
        Finished {
            steps: self.n_steps,
            grid_index,
            until_sample,
            plant_state,
            model_state,
            output,
            finite: poison.map(|p| p == 0.0),
        }
    }

    /// Lane by lane, the disturbances' sum at t as the scalar loop forms it (levels that are
    /// zero at t left out), and whether any of its entries is non-zero.
    #[inline(always)]
    fn sum_disturbances(
        &self,
        t: f64,
        disturbance: &mut [Lanes<LANES>; NP],
        pushed: &mut [bool; LANES],
    ) {
        for (l, (sim, (&disturbed, pushed))) in self
            .loops
            .iter()
            .zip(self.disturbed.iter().zip(pushed.iter_mut()))
            .enumerate()
        {
            let mut d: SVector<f64, NP> = SVector::zeros();
            let mut any = false;
            if disturbed {
                for source in &sim.disturbances {
                    let level = source.level(t);
                    if level != 0.0 {
                        d += source.direction() * level;
                        any = true;
                    }
                }
            }
            *pushed = any && d.iter().any(|&value| value != 0.0);
            for (lanes, &value) in disturbance.iter_mut().zip(d.iter()) {
                if let Some(slot) = lanes.get_mut(l) {
                    *slot = value;
                }
            }
        }
    }
}
