//! Determinism: the same inputs give the bit-identical state, offline or in real time.

use core::time::Duration;

use sinew_core::{Creature, GameTick, Playback, Program, play, steps_for_seconds};
use sinew_rng::SinewRng;

/// Exercises every part kind: bones, joint, spring, torsion spring, claws, a wall segment.
const CRITTER: &str = r#"
name = "critter"
[world]
friction = 0.9
air_damping = 0.1
[[world.segment]]
from = [1.5, 0.0]
to = [1.5, 2.0]
[[particle]]
name = "back"
position = [0.0, 0.05]
[[particle]]
name = "hip"
position = [0.2, 0.3]
mass = 1.5
[[particle]]
name = "shoulder"
position = [0.5, 0.3]
mass = 1.5
[[particle]]
name = "front"
position = [0.7, 0.05]
[[bone]]
between = ["back", "hip"]
[[bone]]
between = ["hip", "shoulder"]
[[bone]]
between = ["shoulder", "front"]
[[joint]]
particles = ["back", "hip", "shoulder"]
min_angle = -90.0
max_angle = 90.0
[[spring]]
name = "belly"
between = ["back", "front"]
stiffness = 400.0
damping = 1.0
[[torsion_spring]]
name = "neck"
particles = ["hip", "shoulder", "front"]
stiffness = 20.0
damping = 0.2
[[claw]]
particle = "back"
[[claw]]
particle = "front"
"#;

fn critter() -> Creature {
    Creature::from_toml(CRITTER).expect("valid test creature")
}

fn program() -> Program {
    // 10 valid op-codes; the paper's rule draws uniformly below ⌈1.5 × 10⌉ = 15.
    assert_eq!(critter().opcode_count(), 10);
    let mut rng = SinewRng::from_seed(2024);
    Program::new((0..40).map(|_| rng.below(15) as u32).collect(), true)
}

/// The pinned final state hash of `CRITTER` playing `program()` for 5 s.
///
/// If a deliberate physics change moves it, update it in the same commit and
/// say why in the commit message; an accidental change is a determinism bug.
const GOLDEN_HASH: u64 = 0x56f8_c05b_ce0c_319e;

#[test]
fn repeated_runs_are_bit_identical() {
    let c = critter();
    let p = program();
    let first = play(&c, &p, 5.0);
    for _ in 0..3 {
        assert_eq!(play(&c, &p, 5.0), first);
    }
    assert!(!first.unstable);
}

#[test]
fn golden_hash_is_pinned() {
    let report = play(&critter(), &program(), 5.0);
    assert_eq!(
        report.state_hash, GOLDEN_HASH,
        "state hash {:016x} differs from the pinned golden hash",
        report.state_hash
    );
}

#[test]
fn restart_reuses_buffers_and_equals_a_fresh_playback() {
    let c = critter();
    let p = program();
    let other = Program::new(vec![0, 5, 9, 2, 7], true);
    let mut playback = Playback::new(&c, &other);
    playback.run_steps(777);
    playback.restart(&p);
    playback.run_steps(steps_for_seconds(5.0, 500));
    assert_eq!(playback.report(), play(&c, &p, 5.0));
}

#[test]
fn real_time_playback_equals_offline_playback() {
    let c = critter();
    let p = program();
    let total_steps = steps_for_seconds(3.0, 500);
    let mut offline = Playback::new(&c, &p);
    offline.run_steps(total_steps);

    // Irregular frame times (1 to 40 ms, with sub-step jitter), summing to exactly 3 s.
    let mut tick = GameTick::new(Playback::new(&c, &p));
    let mut rng = SinewRng::from_seed(99);
    let mut remaining: u64 = 3_000_000_000;
    let mut frames = 0;
    while remaining > 0 {
        let frame = (1_000_000 + rng.below(39_000_000) + rng.below(1000)).min(remaining);
        remaining -= frame;
        tick.advance(Duration::from_nanos(frame));
        frames += 1;
    }
    assert!(
        frames > 100,
        "the test should use many irregular frames, used {frames}"
    );
    assert_eq!(tick.playback().steps(), total_steps);
    assert_eq!(tick.playback().report(), offline.report());
}

#[test]
fn opcode_timing_is_exact_over_long_runs() {
    // 200 op-codes per second at 500 steps per second: after exactly one hour
    // of simulated time, exactly 720,000 op-codes have been issued.
    let c = Creature::from_toml(
        r#"
        name = "dot"
        [[particle]]
        name = "p"
        position = [0.0, 0.0]
        "#,
    )
    .expect("valid");
    let mut playback = Playback::new(&c, &Program::new(vec![0], true));
    playback.run_steps(steps_for_seconds(3600.0, 500));
    let r = playback.report();
    assert_eq!(r.steps, 1_800_000);
    assert_eq!(r.opcodes_issued, 720_000);
}

#[test]
fn playing_programs_side_by_side_is_bit_identical_to_playing_them_alone() {
    use sinew_core::{Evaluator, TaskKind, evaluate};
    // Lanes that finish, lanes that blow up at different times, a climber with claws and a wall.
    let climber_path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/creatures/wall_climber.toml"
    );
    let climber =
        Creature::from_toml(&std::fs::read_to_string(climber_path).expect("example exists"))
            .expect("valid example");
    let bomb = Creature::from_toml(
        "name = \"bomb\"\n[[particle]]\nname = \"a\"\nposition = [0.0, 1.0]\nmass = 0.001\n\
         [[particle]]\nname = \"b\"\nposition = [0.1, 1.0]\nmass = 0.001\n\
         [[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = 1e7\n",
    )
    .expect("valid");
    let mut rng = SinewRng::from_seed(5);
    for creature in [critter(), climber, bomb] {
        let n = u64::from(creature.opcode_count()) * 3 / 2 + 1;
        let programs: Vec<Vec<u32>> = (0..11)
            .map(|i| (0..(3 + i * 7)).map(|_| rng.below(n) as u32).collect())
            .collect();
        for kind in TaskKind::ALL {
            let task = kind.build(Some(2.0));
            let mut batch = Vec::new();
            Evaluator::new(&creature).evaluate_batch(&programs, task.as_ref(), &mut batch);
            assert_eq!(batch.len(), programs.len());
            for (p, together) in programs.iter().zip(&batch) {
                let alone = evaluate(&creature, p, task.as_ref());
                assert_eq!(together, &alone, "{} {kind}: {p:?}", creature.name());
            }
        }
    }
}
