//! Criterion micro-benchmarks of sinew's physics on the example quadruped.
//!
//! - `step/quadruped_mid_walk`: one `Simulation::step` from a realistic
//!   mid-walk state (the walking program played for 1 s first), with the
//!   default number of relaxation passes. Every measured iteration steps a
//!   fresh copy of that same state, so the figure does not drift as the
//!   creature moves on.
//! - `step_iterations/{1,10}`: the same step with 1 and with 10 relaxation
//!   passes (`[simulation] iterations`). The relaxation (bones, joint limits,
//!   contacts) is private to the simulation, so it is measured by difference:
//!   `(t₁₀ − t₁) / 9` is the cost of one pass and `t₁ − that` the cost of
//!   everything else in a step (forces, integration, friction, claws,
//!   stability check).
//! - `step_lanes_iterations/{1,10}`: the same split for eight such
//!   simulations stepped together as vector lanes
//!   (`Simulation::step_together`); throughput is in simulation steps, so
//!   time / 8 is the cost of one simulation's step.
//! - `walk/quadruped_5s`: one full evaluation, `Evaluator::evaluate` of the
//!   walking program for the 5 s walk task (2,500 steps), one program alone.
//! - `walk_lanes/quadruped_5s_x8`: `Evaluator::evaluate_batch` of eight
//!   copies of it, stepped side by side as vector lanes, as evolution runs
//!   it; Criterion's throughput is in steps, so it reads as steps per second
//!   summed over the lanes.
//!
//! Run with `cargo bench -p sinew-bench` (about a minute after compiling).
//! Measurement time is kept short (3 s per benchmark) because the figures
//! are recorded in `BENCHMARKS.md` from medians of several runs anyway.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use sinew_bench::{WALK_SECONDS, quadruped, quadruped_program, quadruped_with_iterations};
use sinew_core::{
    Creature, Evaluator, LANE_WIDTH, LaneBuffers, Playback, Scoring, Simulation, Walk,
    steps_for_seconds,
};

/// Seconds of the walking program played before the step is measured.
const WARM_UP_SECONDS: f64 = 1.0;

/// The simulation of `creature` after the walking program has played for [`WARM_UP_SECONDS`].
fn mid_walk(creature: &Creature) -> Simulation {
    let program = quadruped_program().expect("the example program is valid");
    let mut playback = Playback::new(creature, &program);
    playback.run_steps(steps_for_seconds(
        WARM_UP_SECONDS,
        creature.simulation().physics_hz,
    ));
    assert!(
        !playback.is_unstable(),
        "the quadruped walks stably for {WARM_UP_SECONDS} s"
    );
    playback.simulation().clone()
}

fn bench_step(c: &mut Criterion) {
    let creature = quadruped().expect("the example quadruped is valid");
    let state = mid_walk(&creature);
    let mut group = c.benchmark_group("step");
    group.throughput(Throughput::Elements(1));
    group.bench_function("quadruped_mid_walk", |b| {
        b.iter_batched_ref(
            || state.clone(),
            |sim| {
                sim.step();
                black_box(sim.positions()[0])
            },
            BatchSize::SmallInput,
        );
    });
    group.finish();
}

fn bench_step_iterations(c: &mut Criterion) {
    let mut group = c.benchmark_group("step_iterations");
    group.throughput(Throughput::Elements(1));
    for iterations in [1_u32, 10] {
        let creature =
            quadruped_with_iterations(iterations).expect("the modified quadruped is valid");
        let state = mid_walk(&creature);
        group.bench_function(iterations.to_string(), |b| {
            b.iter_batched_ref(
                || state.clone(),
                |sim| {
                    sim.step();
                    black_box(sim.positions()[0])
                },
                BatchSize::SmallInput,
            );
        });
    }
    group.finish();
}

fn bench_step_lanes_iterations(c: &mut Criterion) {
    let mut group = c.benchmark_group("step_lanes_iterations");
    group.throughput(Throughput::Elements(LANE_WIDTH as u64));
    for iterations in [1_u32, 10] {
        let creature =
            quadruped_with_iterations(iterations).expect("the modified quadruped is valid");
        // Clones share one model, as an evaluator's lanes do.
        let lanes = vec![mid_walk(&creature); LANE_WIDTH];
        let mut buffers = LaneBuffers::new();
        group.bench_function(iterations.to_string(), |b| {
            b.iter_batched_ref(
                || lanes.clone(),
                |sims| {
                    Simulation::step_together(sims, |s| s, &mut buffers);
                    black_box(sims[0].positions()[0])
                },
                BatchSize::SmallInput,
            );
        });
    }
    group.finish();
}

fn bench_walk(c: &mut Criterion) {
    let creature = quadruped().expect("the example quadruped is valid");
    let program = quadruped_program().expect("the example program is valid");
    let task = Walk {
        seconds: WALK_SECONDS,
        scoring: Scoring::PAPER,
    };
    let steps = steps_for_seconds(WALK_SECONDS, creature.simulation().physics_hz);
    let mut evaluator = Evaluator::new(&creature);
    let mut group = c.benchmark_group("walk");
    group.throughput(Throughput::Elements(steps));
    group.bench_function("quadruped_5s", |b| {
        b.iter(|| {
            black_box(
                evaluator
                    .evaluate(black_box(&program.opcodes), &task)
                    .fitness,
            )
        });
    });
    group.finish();

    // As evolution runs it: LANE_WIDTH programs side by side as vector lanes.
    let batch = vec![program.opcodes.clone(); LANE_WIDTH];
    let mut results = Vec::with_capacity(LANE_WIDTH);
    let mut group = c.benchmark_group("walk_lanes");
    group.throughput(Throughput::Elements(steps * LANE_WIDTH as u64));
    group.bench_function(format!("quadruped_5s_x{LANE_WIDTH}"), |b| {
        b.iter(|| {
            results.clear();
            evaluator.evaluate_batch(black_box(&batch), &task, &mut results);
            black_box(results.len())
        });
    });
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
}

criterion_group! {
    name = physics;
    config = config();
    targets = bench_step, bench_step_iterations, bench_step_lanes_iterations, bench_walk
}
criterion_main!(physics);
