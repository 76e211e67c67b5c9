//! Determinism: the same inputs give the bit-identical state, offline or in real time.

use core::time::Duration;

use sinew_core::{Creature, GameTick, Playback, Program, play, steps_for_seconds};
use sinew_rng::SinewRng;

/// Exercises every part kind: bones, joint, spring, torsion spring, claws, a wall segment.
/// Shared with `crates/sinew-evolve/tests/preset.rs`, which plays it through `--preset paper`.
const CRITTER: &str = include_str!("../../../tests/fixtures/critter.toml");

fn critter() -> Creature {
    Creature::from_toml(CRITTER).expect("valid test creature")
}

/// The critter with `[world]` keys added (placed right after `[world]`).
fn critter_with(world_keys: &str) -> Creature {
    let text = CRITTER.replacen("[world]\n", &format!("[world]\n{world_keys}\n"), 1);
    assert_ne!(text, CRITTER);
    Creature::from_toml(&text).expect("valid test creature")
}

/// The critter with the paper's muscles: instant switches, no force cap.
fn paper_critter() -> Creature {
    critter_with("contraction_time = 0.0")
}

/// The critter with slow muscles whose force caps bind often.
fn capped_critter() -> Creature {
    critter_with("contraction_time = 0.05\nmuscle_strength = 0.3")
}

fn program() -> Program {
    // 10 valid op-codes; the paper's rule draws uniformly below ⌈1.5 × 10⌉ = 15.
    assert_eq!(critter().opcode_count(), 10);
    let mut rng = SinewRng::from_seed(2024);
    Program::new((0..40).map(|_| rng.below(15) as u32).collect(), true)
}

/// The pinned final state hash of `CRITTER` with the paper's muscles
/// (`contraction_time = 0`, no caps) playing `program()` for 5 s: the hash
/// of sinew before muscles had dynamics, unchanged since.
///
/// If a deliberate physics change moves it, update it in the same commit and
/// say why in the commit message; an accidental change is a determinism bug.
const GOLDEN_HASH_PAPER: u64 = 0x56f8_c05b_ce0c_319e;

/// The same with today's default muscles (`CRITTER` as written).
const GOLDEN_HASH: u64 = 0x55ac_1e87_64d5_916c;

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
fn the_papers_muscles_reproduce_the_hash_of_sinew_before_muscle_dynamics() {
    let report = play(&paper_critter(), &program(), 5.0);
    assert_eq!(
        report.state_hash, GOLDEN_HASH_PAPER,
        "state hash {:016x} differs from the pinned paper-exact hash",
        report.state_hash
    );
    // And the muscle settings matter: each one moves the state.
    let capped = play(&capped_critter(), &program(), 5.0);
    let default = play(&critter(), &program(), 5.0);
    assert_ne!(capped.state_hash, default.state_hash);
    assert_ne!(default.state_hash, report.state_hash);
}

#[test]
fn uncapped_instant_muscles_are_the_papers_whatever_the_file_says() {
    // What an evolve run's `contraction_time = 0` and `force_caps = "off"` do
    // (`--preset paper`): the creature as if its file asked for the paper's muscles.
    for c in [critter(), capped_critter()] {
        let paper = c.with_muscles(Some(0.0), true).expect("in range");
        assert_eq!(paper, paper_critter());
        assert_eq!(play(&paper, &program(), 5.0).state_hash, GOLDEN_HASH_PAPER);
    }
    assert_eq!(
        critter().with_muscles(None, false).expect("unchanged"),
        critter()
    );
    let capped_only = capped_critter().with_muscles(None, true).expect("in range");
    assert_eq!(capped_only.world().contraction_time, 0.05);
    assert!(capped_only.springs().iter().all(|s| s.max_force.is_none()));
    let e = critter()
        .with_muscles(Some(61.0), false)
        .expect_err("out of range");
    assert!(e.to_string().contains("contraction_time is 61 s"), "{e}");
    assert!(critter().with_muscles(Some(f64::NAN), false).is_err());
}

#[test]
fn restart_reuses_buffers_and_equals_a_fresh_playback() {
    let c = critter();
    let p = program();
    let other = Program::new(vec![0, 5, 9, 2, 7], true);
    let steps = steps_for_seconds(5.0, 500);
    let mut playback = Playback::new(&c, &other);
    // `play` reads the loop closure at its end: a restart must watch it for the new program.
    playback.set_closure_end(Some(steps));
    playback.run_steps(777);
    playback.restart(&p);
    playback.run_steps(steps);
    let report = playback.report();
    assert!(report.closure.is_some(), "the closure of the new program");
    assert_eq!(report, play(&c, &p, 5.0));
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
fn a_reset_game_tick_replays_the_same_run() {
    let c = critter();
    let p = program();
    let mut tick = GameTick::new(Playback::new(&c, &p));
    tick.advance(Duration::from_millis(1234));
    let first = tick.playback().report();
    tick.advance(Duration::from_millis(500));
    tick.reset();
    assert_eq!(tick.playback().steps(), 0);
    tick.advance(Duration::from_millis(1234));
    assert_eq!(tick.playback().report(), first);
}

#[test]
fn switching_programs_keeps_the_body_and_starts_the_new_program() {
    let c = critter();
    let walk = program();
    let other = Program::new(vec![1, 0, 3, 2], true);
    let mut switched = Playback::new(&c, &walk);
    switched.run_steps(400);
    let before = switched.simulation().positions().to_vec();
    switched.switch_program(&other);
    // The body is where it was: switching moves nothing by itself.
    assert_eq!(switched.simulation().positions(), before.as_slice());
    assert_eq!(switched.steps(), 400);
    switched.run_steps(400);
    // The new program's first op-code is the first issued after the switch.
    let mut after_switch = Playback::new(&c, &walk);
    after_switch.run_steps(400);
    after_switch.switch_program(&other);
    assert_eq!(after_switch.last_opcode_index(), None);
    // At 500 Hz and 200 op-codes/s the next op-code falls in the third step.
    after_switch.run_steps(3);
    assert_eq!(after_switch.last_opcode_index(), Some(0));
    assert_ne!(
        switched.report().state_hash,
        {
            let mut kept = Playback::new(&c, &walk);
            kept.run_steps(800);
            kept.report().state_hash
        },
        "the new program must change the motion"
    );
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

/// Every example creature, each with the path it was read from.
/// The text of every example creature, in file name order.
fn example_texts() -> Vec<String> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/creatures");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .expect("examples exist")
        .map(|e| e.expect("readable").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 8, "found {} examples", paths.len());
    paths
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("readable"))
        .collect()
}

fn examples() -> Vec<Creature> {
    example_texts()
        .iter()
        .map(|t| Creature::from_toml(t).unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

/// A creature that explodes within a few steps (a stiff spring between feather-light particles).
fn bomb() -> Creature {
    Creature::from_toml(
        "name = \"bomb\"\n[[particle]]\nname = \"a\"\nposition = [0.0, 1.0]\nmass = 0.001\n\
         [[particle]]\nname = \"b\"\nposition = [0.1, 1.0]\nmass = 0.001\n\
         [[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = 1e7\n",
    )
    .expect("valid")
}

#[test]
fn playing_programs_side_by_side_is_bit_identical_to_playing_them_alone() {
    use sinew_core::{Evaluator, TaskKind, evaluate};
    // Every example (springs, torsion springs, joints, claws, walls), the
    // critter and a creature that blows up; 19 programs fill two full
    // chunks of lanes and one partly idle chunk, and lanes blow up at
    // different times. Every task for 1 s (a loop closure's span then
    // starts at step 0), the walk for 2.3 s too (its span starts part-way,
    // where the lanes must hand the state over) and for 0 s (no step).
    let mut rng = SinewRng::from_seed(5);
    let mut creatures = examples();
    creatures.push(critter());
    creatures.push(paper_critter());
    creatures.push(capped_critter());
    creatures.push(bomb());
    for creature in creatures {
        let n = u64::from(creature.opcode_count()) * 3 / 2 + 1;
        let programs: Vec<Vec<u32>> = (0..19)
            .map(|i| (0..(3 + i * 7)).map(|_| rng.below(n) as u32).collect())
            .collect();
        let runs = TaskKind::ALL.map(|kind| (kind, 1.0));
        for (kind, seconds) in runs
            .into_iter()
            .chain([(TaskKind::Walk, 2.3), (TaskKind::Walk, 0.0)])
        {
            let task = kind.build(Some(seconds));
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

#[test]
fn simulations_stepped_together_match_alone_every_step_whatever_their_mix() {
    use sinew_core::{Action, LaneBuffers, MuscleState, Simulation};
    // Lanes that started at different times (their first step differs),
    // lanes of two different creatures in one call (stepped alone), and one
    // set of buffers reused for creatures of different sizes.
    let mut creatures = examples();
    creatures.push(critter());
    let mut buffers = LaneBuffers::new();
    for pair in creatures.windows(2) {
        let make = |c: &Creature, program: u64| {
            let mut p = Playback::new(c, &Program::new(vec![0], true));
            let opcodes: Vec<u32> = {
                let mut rng = SinewRng::from_seed(program);
                let n = u64::from(c.opcode_count()) * 3 / 2 + 1;
                (0..40).map(|_| rng.below(n) as u32).collect()
            };
            p.restart_with(&opcodes, true);
            p
        };
        // Lanes 0..8: one creature, each built on its own (equal models, not
        // shared ones). Lanes 8..12: the two creatures alternating.
        let mut together: Vec<Playback> = (0..12)
            .map(|i| make(&pair[usize::from(i >= 8 && i % 2 == 1)], i as u64))
            .collect();
        let mut alone = together.clone();
        // Stagger: lane i has already taken i steps.
        for (i, (t, a)) in together.iter_mut().zip(alone.iter_mut()).enumerate() {
            t.run_steps(i as u64);
            a.run_steps(i as u64);
        }
        for step in 0..300 {
            Playback::step_together(&mut together, &mut buffers);
            for a in alone.iter_mut() {
                a.step();
            }
            for (lane, (t, a)) in together.iter().zip(&alone).enumerate() {
                assert_eq!(
                    t.simulation().state_hash(),
                    a.simulation().state_hash(),
                    "{} / {}: lane {lane} differs after step {step}",
                    pair[0].name(),
                    pair[1].name()
                );
            }
        }
    }
    // The bare simulation API: a chunk whose first lane is unstable.
    let mut sims: Vec<Simulation> = vec![Simulation::new(&bomb()); 3];
    let contract = Action::Spring {
        index: 0,
        state: MuscleState::Contracted,
    };
    sims[0].apply(contract);
    let mut reference = sims.clone();
    for _ in 0..50 {
        sims[0].step();
        reference[0].step();
    }
    assert!(sims[0].is_unstable());
    assert!(!sims[1].is_unstable());
    for _ in 0..100 {
        Simulation::step_together(&mut sims, |s| s, &mut buffers);
        for r in reference.iter_mut() {
            r.step();
        }
    }
    for (s, r) in sims.iter().zip(&reference) {
        assert_eq!(s.state_hash(), r.state_hash());
    }
}

#[test]
fn lanes_match_alone_when_both_ends_of_a_bone_are_anchored() {
    // Two clawed feet joined by a bone, under a body: when both claws grip,
    // that bone has no movable end, the case the lanes guard with a select.
    let creature = Creature::from_toml(
        r#"
name = "stapler"
[world]
friction = 0.7
[[particle]]
name = "left"
position = [0.0, 0.0]
[[particle]]
name = "right"
position = [0.3, 0.0]
[[particle]]
name = "top"
position = [0.15, 0.2]
[[bone]]
between = ["left", "right"]
[[bone]]
between = ["left", "top"]
[[joint]]
particles = ["right", "left", "top"]
min_angle = -170.0
max_angle = -10.0
[[spring]]
between = ["top", "right"]
stiffness = 500.0
damping = 5.0
contracted = 0.5
stretched = 1.5
[[torsion_spring]]
particles = ["right", "left", "top"]
stiffness = 20.0
[[claw]]
particle = "left"
[[claw]]
particle = "right"
"#,
    )
    .expect("valid");
    let mut both_anchored_steps = 0;
    let programs = random_programs(&creature);
    assert_lanes_match_alone_watching(&creature, &programs, "stapled", |sim| {
        if sim.claw_anchors().iter().all(Option::is_some) {
            both_anchored_steps += 1;
        }
    });
    assert!(
        both_anchored_steps > 100,
        "the case was exercised only {both_anchored_steps} times"
    );
}

/// A course under and ahead of every example: stairs down from behind the
/// creature (so it starts in the air and lands on treads and risers), then
/// rough ground, a slope up and a wall.
const COURSE: &str = r#"
name = "course"
[[terrain]]
kind = "stairs"
at = -1.0
step_height = -0.03
step_depth = 0.2
count = 10
[[terrain]]
kind = "rough"
at = 1.0
length = 2.0
amplitude = 0.02
spacing = 0.05
seed = 7
[[terrain]]
kind = "slope"
at = 3.0
length = 1.0
angle = 20.0
[[terrain]]
kind = "wall"
at = 4.5
height = 0.5
"#;

fn on_course(c: &Creature) -> Creature {
    let course = sinew_core::terrain::Terrain::from_toml(COURSE, "course").expect("valid course");
    c.with_terrain(&course)
        .expect("every example starts above the course")
}

/// The pinned final state hash of `CRITTER` on `COURSE` playing `program()`
/// for 5 s: guards the terrain contact (the profile search and push-out).
const GOLDEN_HASH_TERRAIN: u64 = 0xa7b5_a548_1ab0_1d20;

#[test]
fn the_terrain_hash_is_pinned_and_the_course_changes_the_run() {
    let report = play(&on_course(&critter()), &program(), 5.0);
    assert!(!report.unstable);
    assert_eq!(
        report.state_hash, GOLDEN_HASH_TERRAIN,
        "state hash {:016x} differs from the pinned terrain hash",
        report.state_hash
    );
    assert_ne!(
        report.state_hash,
        play(&critter(), &program(), 5.0).state_hash
    );
}

/// Steps eight random programs of `creature` side by side and alone for
/// 1,500 steps, asserting equal state hashes after every step; returns
/// whether any lane touched a surface.
fn assert_lanes_match_alone(creature: &Creature, label: &str) -> bool {
    let mut touched = false;
    assert_lanes_match_alone_watching(creature, &random_programs(creature), label, |sim| {
        touched |= sim.touches_a_surface();
    });
    touched
}

/// Eight random looped programs of 40 op-codes for `creature` (seeds 0 to 7).
fn random_programs(creature: &Creature) -> Vec<Program> {
    (0..8)
        .map(|seed| {
            let mut rng = SinewRng::from_seed(seed);
            let n = u64::from(creature.opcode_count()) * 3 / 2 + 1;
            Program::new((0..40).map(|_| rng.below(n) as u32).collect(), true)
        })
        .collect()
}

/// Steps `programs` of `creature` side by side and alone for 1,500 steps,
/// asserting equal state hashes after every step and showing `watch` every
/// lane's simulation after every step.
fn assert_lanes_match_alone_watching(
    creature: &Creature,
    programs: &[Program],
    label: &str,
    mut watch: impl FnMut(&sinew_core::Simulation),
) {
    let mut buffers = sinew_core::LaneBuffers::new();
    let mut together: Vec<Playback> = programs
        .iter()
        .map(|program| Playback::new(creature, program))
        .collect();
    let mut alone = together.clone();
    for step in 0..1500 {
        Playback::step_together(&mut together, &mut buffers);
        for a in alone.iter_mut() {
            a.step();
        }
        for (lane, (t, a)) in together.iter().zip(&alone).enumerate() {
            assert_eq!(
                t.simulation().state_hash(),
                a.simulation().state_hash(),
                "{} {label}: lane {lane} differs after step {step}",
                creature.name()
            );
            watch(t.simulation());
        }
    }
}

/// Two clawed feet and nothing else: when both grip, every particle of every
/// lane is anchored, the one case in which no loaded particle can move and
/// the lanes must still guard the bone between them.
#[test]
fn lanes_match_alone_when_every_particle_is_anchored() {
    let creature = Creature::from_toml(
        r#"
name = "staple"
[[particle]]
name = "left"
position = [0.0, 0.0]
[[particle]]
name = "right"
position = [0.3, 0.0]
[[bone]]
between = ["left", "right"]
[[spring]]
between = ["left", "right"]
stiffness = 300.0
[[claw]]
particle = "left"
[[claw]]
particle = "right"
"#,
    )
    .expect("valid");
    // Every lane plays one program (grip with both feet, then pull and push
    // with the spring), so every lane is anchored at once; the lanes differ
    // in how long each lets go in between (release both, then nothing).
    assert_eq!(creature.opcode_count(), 7);
    let programs: Vec<Program> = (0..8)
        .map(|pause| {
            let mut opcodes = vec![3, 5, 0, 0, 0, 2, 2, 2, 4, 6];
            opcodes.extend(std::iter::repeat_n(7, pause));
            Program::new(opcodes, true)
        })
        .collect();
    let mut all_anchored = 0;
    assert_lanes_match_alone_watching(&creature, &programs, "anchored", |sim| {
        if sim.claw_anchors().iter().all(Option::is_some) {
            all_anchored += 1;
        }
    });
    assert!(
        all_anchored > 100,
        "both feet gripped in {all_anchored} lane steps"
    );
}

/// Several segments: the critter's wall and a low ceiling over its back, so
/// the lanes keep a side per particle and segment (more sides than
/// particles and segments together) and resolve contacts with both.
#[test]
fn lanes_match_alone_under_a_ceiling_beside_a_wall() {
    let text = CRITTER.replacen(
        "to = [1.5, 2.0]\n",
        "to = [1.5, 2.0]\n[[world.segment]]\nfrom = [-1.0, 0.31]\nto = [2.0, 0.31]\n",
        1,
    );
    let creature = Creature::from_toml(&text).expect("valid test creature");
    assert_eq!(creature.world().segments.len(), 2);
    let mut under_the_ceiling = 0;
    let programs = random_programs(&creature);
    assert_lanes_match_alone_watching(&creature, &programs, "under a ceiling", |sim| {
        under_the_ceiling += sim
            .contacts()
            .zip(sim.positions())
            .filter(|(touching, p)| *touching && p.y > 0.25)
            .count();
    });
    assert!(
        under_the_ceiling > 100,
        "the ceiling held a particle in {under_the_ceiling} lane steps"
    );
}

/// Particles that fall past a segment's two ends, just beyond them, cross
/// its line there but are not held: the lanes must find them outside the
/// segment's extent exactly as the scalar step does.
#[test]
fn lanes_match_alone_when_particles_fall_past_a_segments_ends() {
    let creature = Creature::from_toml(
        r#"
name = "hail"
[[world.segment]]
from = [0.0, 1.0]
to = [1.0, 1.0]
[[particle]]
name = "left of it"
position = [-0.5, 1.3]
[[particle]]
name = "right of it"
position = [1.5, 1.3]
"#,
    )
    .expect("valid");
    let programs = vec![Program::new(vec![0], true); 8];
    let mut on_the_floor = 0;
    assert_lanes_match_alone_watching(&creature, &programs, "past the ends", |sim| {
        on_the_floor += sim.positions().iter().filter(|p| p.y < 0.01).count();
    });
    assert!(
        on_the_floor > 1000,
        "both particles fell to the floor: {on_the_floor} lane steps"
    );
}

/// A joint whose range is wider than a half turn (−150° to 150°) decides
/// "inside" by the other branch of its test, an `or` of two conditions: a
/// bend of 30° to 90° meets both, a bend past 150° neither (the muscle
/// stretches it towards 180°, and the joint holds it at about 150°). Lanes
/// and scalar steps must agree through all of it.
#[test]
fn lanes_match_alone_across_a_joint_wider_than_a_half_turn() {
    let creature = Creature::from_toml(
        r#"
name = "wide elbow"
[[particle]]
name = "a"
position = [0.0, 0.3]
[[particle]]
name = "b"
position = [0.3, 0.3]
[[particle]]
name = "c"
position = [0.45, 0.5598076211353316]
[[bone]]
between = ["a", "b"]
[[bone]]
between = ["b", "c"]
[[joint]]
particles = ["a", "b", "c"]
min_angle = -150.0
max_angle = 150.0
[[torsion_spring]]
particles = ["a", "b", "c"]
stiffness = 30.0
contracted_angle = 10.0
stretched_angle = 180.0
"#,
    )
    .expect("valid");
    let (mut both, mut at_limit) = (0, 0);
    let programs = random_programs(&creature);
    assert_lanes_match_alone_watching(&creature, &programs, "with a wide joint", |sim| {
        let bend = sim.bend([0, 1, 2]).to_degrees().abs();
        if (30.0..90.0).contains(&bend) {
            both += 1;
        }
        if bend > 148.0 {
            at_limit += 1;
        }
    });
    assert!(both > 100, "bends of 30° to 90°: {both} lane steps");
    assert!(
        at_limit > 100,
        "bends held at the limit: {at_limit} lane steps"
    );
}

#[test]
fn lanes_match_alone_on_terrain() {
    for creature in examples().iter().map(on_course) {
        let touched = assert_lanes_match_alone(&creature, "on the course");
        assert!(touched, "{} never touched the course", creature.name());
    }
}

#[test]
fn sensing_programs_step_the_same_in_lanes_as_alone() {
    for creature in example_texts()
        .iter()
        .map(|text| Creature::from_toml(&format!("{text}\n[senses]\n")).expect("valid with senses"))
    {
        let table = sinew_core::OpcodeTable::new(&creature);
        assert!(table.len() > table.actuator_count(), "{}", creature.name());
        assert_lanes_match_alone(&creature, "with senses");
    }
}

#[test]
fn every_example_terrain_fits_under_every_example_creature() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/terrains");
    let mut terrains = 0;
    for entry in std::fs::read_dir(dir).expect("examples/terrains exists") {
        let path = entry.expect("readable").path();
        let text = std::fs::read_to_string(&path).expect("readable");
        let terrain = sinew_core::terrain::Terrain::from_toml(&text, "example")
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(!terrain.features.is_empty(), "{}", path.display());
        for c in examples() {
            c.with_terrain(&terrain)
                .unwrap_or_else(|e| panic!("{} on {}: {e}", c.name(), path.display()));
        }
        terrains += 1;
    }
    assert!(terrains >= 4, "found {terrains} example terrains");
}

/// `Simulation::step_together` given simulations of two creatures of the
/// same shape but different springs in one chunk: each must still step by
/// its own creature (the chunk falls back to stepping alone), bit for bit.
#[test]
fn simulations_of_two_creatures_in_one_chunk_each_step_by_their_own() {
    use sinew_core::{Action, LaneBuffers, MuscleState, Simulation};
    let pair = |stiffness: f64| {
        Creature::from_toml(&format!(
            "name = \"pair\"\n[[particle]]\nname = \"a\"\nposition = [0.0, 0.5]\n\
             [[particle]]\nname = \"b\"\nposition = [0.4, 0.5]\n\
             [[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = {stiffness}\n"
        ))
        .expect("valid")
    };
    let (soft, stiff) = (pair(100.0), pair(300.0));
    // Clones share their creature's constraints, so the chunk holds one
    // creature twice and another twice, not four creatures.
    let (one, other) = (Simulation::new(&soft), Simulation::new(&stiff));
    let mut sims = vec![one.clone(), other.clone(), one, other];
    for s in &mut sims {
        s.apply(Action::Spring {
            index: 0,
            state: MuscleState::Contracted,
        });
    }
    let mut alone = sims.clone();
    let mut buffers = LaneBuffers::new();
    for step in 0..200 {
        Simulation::step_together(&mut sims, |s| s, &mut buffers);
        for a in &mut alone {
            a.step();
        }
        for (lane, (t, a)) in sims.iter().zip(&alone).enumerate() {
            assert_eq!(t.state_hash(), a.state_hash(), "lane {lane}, step {step}");
        }
    }
    assert_ne!(
        sims[0].positions(),
        sims[1].positions(),
        "the two creatures move differently"
    );
}
