//! The step loop allocates nothing: proved with a counting global allocator.
//!
//! The allocator counts per thread, so the test harness's own threads cannot
//! disturb the count of the thread running the simulation.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use sinew_core::{Creature, Evaluator, LaneBuffers, Playback, Program, TaskKind, Walk};

/// Counts every allocation and reallocation, then forwards to the system allocator.
struct Counting;

thread_local! {
    // Const-initialised and without a destructor: using it never allocates.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    ALLOCATIONS.with(|c| c.set(c.get() + 1));
}

// SAFETY: every method forwards its arguments unchanged to `System`, which
// upholds the `GlobalAlloc` contract; the only addition is a thread-local
// counter increment, which neither allocates nor touches the memory handed out.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as our caller's; forwarded unchanged.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` via `alloc` above with this `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: `ptr` came from `System` with `layout`; forwarded unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

fn example(name: &str) -> String {
    let path = format!(
        "{}/../../examples/creatures/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).expect("example exists")
}

#[test]
fn stepping_and_reevaluating_allocate_nothing() {
    steps_allocate_nothing(&example("wall_climber"));
}

#[test]
fn sensing_programs_on_terrain_allocate_nothing() {
    let text = format!(
        "{}
[senses]

[[world.terrain]]
kind = \"rough\"
at = 0.7
length = 5.0
amplitude = 0.02

[[world.terrain]]
kind = \"stairs\"
at = 1.5
step_height = 0.02
step_depth = 0.2
count = 5
",
        example("quadruped")
    );
    let creature = Creature::from_toml(&text).expect("valid");
    assert!(creature.sense_count() > 0 && !creature.world().terrain.is_empty());
    steps_allocate_nothing(&text);
}

fn steps_allocate_nothing(text: &str) {
    let creature = Creature::from_toml(text).expect("valid");
    let n = creature.opcode_count();
    let program = Program::new((0..64).map(|i| (i * 7) % (n + 5)).collect(), true);

    let mut playback = Playback::new(&creature, &program);
    playback.step();
    let before = allocations();
    for _ in 0..2500 {
        playback.step();
    }
    let report = playback.report();
    assert_eq!(allocations() - before, 0, "the step loop allocated");
    assert!(!report.unstable);

    // An evaluator reused for programs no longer than its longest so far allocates nothing either.
    let task = Walk {
        seconds: 5.0,
        scoring: TaskKind::Walk.default_scoring(),
    };
    let mut evaluator = Evaluator::new(&creature);
    let _ = evaluator.evaluate(&program.opcodes, &task);
    let before = allocations();
    let shorter: Vec<u32> = program.opcodes[..40].to_vec();
    let after_setup = allocations();
    for ops in [&program.opcodes, &shorter] {
        let _ = evaluator.evaluate(ops, &task);
    }
    assert_eq!(allocations() - after_setup, 0, "re-evaluation allocated");
    assert_eq!(
        after_setup - before,
        1,
        "the counter sees the one allocation of `to_vec`"
    );

    // Side by side: lanes of vectors, once the buffers have seen this creature.
    let mut lanes = vec![Playback::new(&creature, &program); 11];
    let mut buffers = LaneBuffers::new();
    Playback::step_together(&mut lanes, &mut buffers);
    let before = allocations();
    for _ in 0..2500 {
        Playback::step_together(&mut lanes, &mut buffers);
    }
    assert_eq!(allocations() - before, 0, "stepping side by side allocated");
    assert!(lanes.iter().all(|p| !p.is_unstable()));

    let programs = vec![program.opcodes.clone(); 11];
    let mut results = Vec::with_capacity(2 * programs.len());
    evaluator.evaluate_batch(&programs, &task, &mut results);
    let before = allocations();
    evaluator.evaluate_batch(&programs, &task, &mut results);
    assert_eq!(allocations() - before, 0, "batch re-evaluation allocated");
    assert_eq!(results.len(), 2 * programs.len());
}
