//! Steady gaits: the loop closure, persistence and posture, and the steady walk's score.

use sinew_core::{
    Creature, MAX_SAMPLES, Playback, Program, Scoring, TaskKind, Walk, evaluate, play,
    steps_for_seconds,
};

mod common;
use common::example;

/// The tail hopper, and a walk evolved for it with the whole playback scored
/// (`sinew evolve tests/creatures/tail_hopper.toml --steady off`, seed 1):
/// 6.7 m in its first 5 s, then it falls over and lies nearly still.
fn a_walk_that_stops() -> (Creature, Program) {
    let creature = Creature::from_toml(include_str!("../../../tests/creatures/tail_hopper.toml"))
        .expect("valid");
    let program = Program::from_json(include_str!(
        "../../../tests/fixtures/tail_hopper_stops.json"
    ))
    .expect("valid");
    (creature, program)
}

#[test]
fn a_hand_made_trot_closes_its_loop_and_keeps_its_pace() {
    let (c, p) = example("quadruped");
    let five = play(&c, &p, 5.0);
    let closure = five.closure.expect("a looped walk of 5 s closes a span");
    // 120 op-codes a period (0.6 s): two periods make the first whole span of 1 s or more.
    assert_eq!(p.opcodes.len(), 120);
    assert!((closure.span_seconds - 1.2).abs() < 1e-12, "{closure:?}");
    assert!(closure.shape_error < 0.02, "{closure:?}");
    assert!(closure.height_change.abs() < 0.01, "{closure:?}");
    assert!(closure.factor(true) > 0.95);
    assert!(closure.posture.expect("it stands") > 0.9);
    // The span's pace is the pace the gait keeps: played for 20 s it is the same.
    let twenty = play(&c, &p, 20.0);
    let later = twenty.closure.expect("closes");
    let (pace5, pace20) = (
        closure.advance / closure.span_seconds,
        later.advance / later.span_seconds,
    );
    assert!((pace5 - pace20).abs() < 0.02 * pace5, "{pace5} vs {pace20}");
    let persistence = twenty
        .motion
        .persistence
        .expect("it moved in the first 5 s");
    assert!((0.9..1.1).contains(&persistence), "{persistence}");
    assert!(twenty.motion.height_mean.expect("h0 > 0") > 0.5);
}

#[test]
fn a_walk_that_stops_shows_in_persistence_posture_and_the_steady_score() {
    let (c, p) = a_walk_that_stops();
    let twenty = play(&c, &p, 20.0);
    let persistence = twenty.motion.persistence.expect("it moved at first");
    assert!(persistence < 0.2, "it stops: {persistence}");
    let closure = twenty.closure.expect("it lies in a repeating state");
    assert!(
        (closure.advance / closure.span_seconds).abs() < 0.01,
        "no pace at 20 s: {closure:?}"
    );
    // Over 20 s the steady walk pays it almost nothing; the whole playback pays it metres.
    let steady = TaskKind::Walk.build(Some(20.0));
    let whole = Walk {
        seconds: 20.0,
        scoring: Scoring {
            steady: false,
            ..TaskKind::Walk.default_scoring()
        },
    };
    let (s, w) = (
        evaluate(&c, &p.opcodes, steady.as_ref()).fitness,
        evaluate(&c, &p.opcodes, &whole).fitness,
    );
    assert!(w > 4.0 && s < 0.2 * w, "steady {s}, whole {w}");
}

#[test]
fn a_program_played_once_an_empty_one_or_a_gated_run_has_no_closure() {
    let (c, p) = example("quadruped");
    let once = Program::new(p.opcodes.clone(), false);
    assert_eq!(play(&c, &once, 5.0).closure, None);
    assert_eq!(play(&c, &Program::new(Vec::new(), true), 5.0).closure, None);
    // A run shorter than its span has none either.
    assert_eq!(play(&c, &p, 0.5).closure, None);
    // A closure is read only at the step it was asked for.
    let mut playback = Playback::new(&c, &p);
    playback.set_closure_end(Some(1000));
    playback.run_steps(999);
    assert_eq!(playback.report().closure, None);
    playback.run_steps(1);
    assert!(playback.report().closure.is_some());
    playback.run_steps(1);
    assert_eq!(playback.report().closure, None);
    // The steady walk scores a run without a closure as no progress.
    let gated = Walk {
        seconds: 5.0,
        scoring: Scoring {
            max_tilt: sinew_core::Limit::At(0.5),
            effort: 0.0,
            ..TaskKind::Walk.default_scoring()
        },
    };
    let e = evaluate(&c, &p.opcodes, &gated);
    assert!(e.report.tilted_at.is_some());
    assert_eq!(e.report.closure, None);
    assert_eq!(e.fitness, 0.0);
}

#[test]
fn standing_still_closes_with_no_pace_and_full_posture() {
    let (c, _) = example("quadruped");
    // Only "nothing" op-codes: the body settles and stands.
    let idle = Program::new(vec![c.opcode_count(); 40], true);
    let r = play(&c, &idle, 5.0);
    let closure = r.closure.expect("closes");
    assert!(closure.advance.abs() < 1e-3, "{closure:?}");
    assert!(closure.shape_error < 1e-3, "{closure:?}");
    let posture = closure.posture.expect("it stands");
    assert!(
        (posture - 1.0).abs() < 0.01,
        "its own resting height: {posture}"
    );
    // It sags onto its knees at rest: lower than it starts, but not lying down.
    let (low, mean) = (
        r.motion.height_low.expect("h0 > 0"),
        r.motion.height_mean.expect("h0 > 0"),
    );
    assert!(low > 0.4 && low <= mean && mean < 1.0, "{low} {mean}");
}

#[test]
fn persistence_and_posture_of_a_long_playback_follow_their_definitions() {
    // 60 s are 30,000 steps: more samples than a playback keeps, so they were
    // halved four times (every 160 steps), and the quarter is the sample nearest it.
    let (c, p) = example("quadruped");
    let steps = steps_for_seconds(60.0, 500);
    assert!(steps / 10 > MAX_SAMPLES as u64);
    let long = play(&c, &p, 60.0);
    let every = 160;
    let quarter = (steps + 2 * every) / (4 * every) * every;
    assert_eq!(quarter, 7520);
    let mut playback = Playback::new(&c, &p);
    playback.run_steps(quarter);
    let early = playback.report().displacement;
    let expected =
        ((long.displacement - early) / (steps - quarter) as f64) / (early / quarter as f64);
    let persistence = long.motion.persistence.expect("moved");
    assert!(
        (persistence - expected).abs() < 1e-12 * expected.abs(),
        "{persistence} vs {expected}"
    );
    // The mean height of the second half lies between the lowest and the highest sample.
    let (low, mean) = (
        long.motion.height_low.expect("h0 > 0"),
        long.motion.height_mean.expect("h0 > 0"),
    );
    assert!(low <= mean && mean < 1.5, "{low} {mean}");
}

/// A playback exactly one span long compares its end with the starting pose
/// itself (a state no step reports), also when the playback is played again.
#[test]
fn a_span_from_step_zero_compares_with_the_starting_pose() {
    let (c, p) = example("quadruped");
    // 200 op-codes: one period of exactly 1 s, a span of one period.
    let p = Program::new(p.opcodes.iter().copied().cycle().take(200).collect(), true);
    let once = play(&c, &p, 1.0);
    let closure = once.closure.expect("one whole span");
    assert!((closure.span_seconds - 1.0).abs() < 1e-12, "{closure:?}");
    assert!(
        (closure.advance - once.displacement).abs() < 1e-12,
        "the span's advance {} is the playback's displacement {}",
        closure.advance,
        once.displacement
    );
    assert!(
        closure.shape_error > 0.0,
        "the body moved off its starting pose"
    );
    // Played again in the same playback, after another program, the same closure.
    let mut playback = Playback::new(&c, &p);
    playback.set_closure_end(Some(steps_for_seconds(1.0, 500)));
    playback.run_steps(steps_for_seconds(0.5, 500));
    playback.restart(&Program::new(vec![0, 1, 2], true));
    playback.run_steps(steps_for_seconds(1.0, 500));
    playback.restart(&p);
    playback.run_steps(steps_for_seconds(1.0, 500));
    assert_eq!(playback.report().closure, Some(closure));
}

/// A rod lifted by gravity pointing up keeps its shape but not its speed:
/// the closure's velocity term alone is the error, and the height change is
/// measured from the floor wherever the floor is.
#[test]
fn a_rod_rising_from_rest_differs_only_in_velocity_and_height() {
    let c = Creature::from_toml(
        "name = \"rod\"\n[world]\ngravity = [0.0, 1.0]\nground = -1.0\n\
         [[particle]]\nname = \"a\"\nposition = [0.0, 0.5]\n\
         [[particle]]\nname = \"b\"\nposition = [0.3, 0.5]\n[[bone]]\nbetween = [\"a\", \"b\"]\n",
    )
    .expect("valid");
    // 200 op-codes that do nothing (the rod has no muscles): one span of 1 s from step 0.
    let closure = play(&c, &Program::new(vec![0; 200], true), 1.0)
        .closure
        .expect("one whole span");
    // After 1 s at 1 m/s² it moves 1 m/s faster: over 0.1 s, 0.1 m, over the rod's 0.3 m.
    assert!(
        (closure.shape_error - 0.1 / 0.3).abs() < 0.01,
        "{closure:?}"
    );
    // It rose ½·1·1² = 0.5 m above a floor 1 m down.
    assert!(
        (closure.height_change - 0.5 / 0.3).abs() < 0.01,
        "{closure:?}"
    );
    assert!((closure.rise - 0.5).abs() < 0.01, "{closure:?}");
}

/// Two particles joined by a spring that contracts and then rests: the
/// shape alone differs from the start, by a quarter of the length at each
/// end (the closure's shape term).
#[test]
fn a_contracted_spring_at_rest_differs_only_in_shape() {
    let c = Creature::from_toml(
        "name = \"pair\"\n\
         [[particle]]\nname = \"a\"\nposition = [0.0, 0.0]\n\
         [[particle]]\nname = \"b\"\nposition = [0.4, 0.0]\n\
         [[spring]]\nname = \"s\"\nbetween = [\"a\", \"b\"]\nstiffness = 300.0\ndamping = 10.0\n",
    )
    .expect("valid");
    // Op-code 0 contracts the spring to half its length; the rest do nothing.
    let mut opcodes = vec![5; 200];
    opcodes[0] = 0;
    let once = play(&c, &Program::new(opcodes, true), 1.0);
    let closure = once.closure.expect("one whole span");
    let m = once.motion;
    assert!(m.muscle_work > 0.0, "the spring worked");
    // Each end moved 0.1 m towards the middle: an RMS of 0.1 m over the 0.4 m body.
    assert!((closure.shape_error - 0.25).abs() < 0.03, "{closure:?}");
}

/// A rod blown sideways through the air from rest: over the span from 1 s
/// to 2 s it advances `0.15·(2² − 1²)` m, all of it in flight, at the Froude
/// number of that pace over `|g|·h0`.
#[test]
fn a_rod_blown_through_the_air_advances_in_flight_at_its_froude_number() {
    let c = Creature::from_toml(
        "name = \"leaf\"\n[world]\ngravity = [0.3, 0.1]\n\
         [[particle]]\nname = \"a\"\nposition = [0.0, 0.5]\n\
         [[particle]]\nname = \"b\"\nposition = [0.3, 0.5]\n[[bone]]\nbetween = [\"a\", \"b\"]\n",
    )
    .expect("valid");
    let closure = play(&c, &Program::new(vec![0; 200], true), 2.0)
        .closure
        .expect("one span of 1 s, from 1 s to 2 s");
    assert!((closure.span_seconds - 1.0).abs() < 1e-12);
    assert!((closure.advance - 0.45).abs() < 0.005, "{closure:?}");
    assert!(
        (closure.flight_distance - closure.advance).abs() < 1e-9,
        "{closure:?}"
    );
    let g_h0 = (0.3_f64 * 0.3 + 0.1 * 0.1).sqrt() * 0.5;
    let froude = closure
        .froude
        .expect("gravity, and the rod starts above the floor");
    assert!(
        (froude - closure.advance * closure.advance / g_h0).abs() < 1e-9,
        "{froude}"
    );
}
