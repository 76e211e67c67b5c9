//! Playback's clock and its two early ends: a body that tilts past the
//! upright gate and a simulation that blows up both stop the run there.

use sinew_core::{Creature, Playback, Program, steps_for_seconds};

/// A stick leaning 6° off the vertical: it falls over under gravity.
const STICK: &str = r#"
name = "stick"
[[particle]]
name = "foot"
position = [0.0, 0.0]
[[particle]]
name = "head"
position = [0.05, 0.5]
[[bone]]
between = ["foot", "head"]
"#;

/// A spring of 1e9 N/m between two 1 g masses: any new natural length blows it up.
const BOMB: &str = include_str!("../../../tests/fixtures/bomb.toml");

#[test]
fn seconds_become_the_nearest_whole_number_of_steps_or_none() {
    assert_eq!(steps_for_seconds(1.0, 500), 500);
    assert_eq!(steps_for_seconds(0.0031, 1000), 3);
    assert_eq!(steps_for_seconds(0.0035, 1000), 4);
    for nothing in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(steps_for_seconds(nothing, 500), 0, "{nothing}");
    }
}

#[test]
fn a_body_past_the_gate_stops_the_run_and_stays_stopped() {
    let stick = Creature::from_toml(STICK).expect("valid");
    let mut playback = Playback::new(&stick, &Program::new(Vec::new(), true));
    playback.set_tilt_gate(Some(20.0));
    playback.run_steps(5_000);
    assert!(playback.is_stopped(), "the stick falls past 20°");
    assert!(!playback.is_unstable(), "falling over is not blowing up");
    let report = playback.report();
    let tilted = report.tilted_at.expect("the gate tripped");
    let steps = playback.steps();
    assert!(
        steps < 5_000 && tilted > 0.0,
        "stopped at {tilted} s, step {steps}"
    );
    playback.step();
    playback.run_steps(100);
    assert_eq!(playback.steps(), steps, "no step after the gate");
    assert_eq!(
        playback.report().final_center_of_mass,
        report.final_center_of_mass
    );
    // Without the gate the same stick plays every step.
    let mut free = Playback::new(&stick, &Program::new(vec![7, 7], true));
    free.run_steps(5_000);
    assert!(!free.is_stopped());
    assert_eq!(free.steps(), 5_000);
    // 10 s at 200 op-codes a second.
    assert_eq!(free.opcodes_issued(), 2_000);
}

#[test]
fn a_simulation_that_blows_up_stops_the_run_and_says_so() {
    let bomb = Creature::from_toml(BOMB).expect("valid");
    // Op-code 0 contracts the spring.
    let mut playback = Playback::new(&bomb, &Program::new(vec![0], true));
    playback.run_steps(2_000);
    assert!(playback.is_unstable());
    assert!(playback.is_stopped());
    let steps = playback.steps();
    assert!(steps < 2_000, "stopped at step {steps}");
    playback.step();
    assert_eq!(playback.steps(), steps, "no step after the blow-up");
    let report = playback.report();
    assert!(report.unstable);
    assert_eq!(
        report.unstable_at,
        Some(steps as f64 / 500.0),
        "seconds at 500 steps a second"
    );
    assert_eq!(report.seconds, steps as f64 / 500.0);
}

#[test]
fn displacement_and_height_gain_are_measured_from_where_the_body_started() {
    // The stick 3 m along the floor: it falls to the right and down.
    let far = STICK
        .replace("[0.0, 0.0]", "[3.0, 0.0]")
        .replace("[0.05, 0.5]", "[3.05, 0.5]");
    let stick = Creature::from_toml(&far).expect("valid");
    let mut playback = Playback::new(&stick, &Program::new(Vec::new(), true));
    let start = playback.simulation().center_of_mass();
    playback.run_steps(2_000);
    let report = playback.report();
    let end = report.final_center_of_mass;
    assert_eq!(report.displacement, end.x - start.x);
    assert_eq!(report.height_gain, end.y - start.y);
    assert!(
        report.displacement > 0.0 && report.displacement < 0.5,
        "{}",
        report.displacement
    );
    assert!(report.height_gain < -0.1, "it fell: {}", report.height_gain);
}

#[test]
fn a_game_tick_runs_the_steps_each_frame_is_due_and_says_how_far_into_the_next() {
    use sinew_core::GameTick;
    use std::time::Duration;
    let stick = Creature::from_toml(STICK).expect("valid");
    let mut tick = GameTick::new(Playback::new(&stick, &Program::new(Vec::new(), true)));
    let frame = Duration::from_nanos(16_666_667); // one 60 Hz frame: 8.33 steps at 500 Hz
    assert_eq!(tick.advance(frame), 8);
    assert!(
        (tick.alpha() - 0.333_333_5).abs() < 1e-9,
        "{}",
        tick.alpha()
    );
    assert_eq!(tick.advance(frame), 8, "steps of this frame only");
    assert_eq!(tick.advance(frame), 9, "the fractions add up to a ninth");
    assert_eq!(tick.playback().steps(), 25);
    assert!((tick.alpha() - 0.0).abs() < 1e-6, "{}", tick.alpha());
    tick.reset();
    assert_eq!(tick.playback().steps(), 0);
    assert_eq!(tick.advance(Duration::from_millis(2)), 1);
    assert_eq!(tick.alpha(), 0.0);
}

#[test]
fn a_capped_game_tick_drops_the_time_of_a_long_frame_and_goes_on_from_there() {
    use sinew_core::GameTick;
    use std::time::Duration;
    let stick = Creature::from_toml(STICK).expect("valid");
    let mut tick = GameTick::new(Playback::new(&stick, &Program::new(Vec::new(), true)));
    let mut uncapped = tick.clone();
    tick.set_max_steps_per_advance(Some(250));
    assert_eq!(tick.max_steps_per_advance(), Some(250));
    // A 60 s hitch: 30,000 steps due, 250 run, the rest of the time dropped.
    assert_eq!(uncapped.advance(Duration::from_secs(60)), 30_000);
    assert_eq!(tick.advance(Duration::from_secs(60)), 250);
    assert_eq!(tick.alpha(), 0.0, "nothing carried over");
    // The next frames run from there as if the game had started 250 steps ago.
    assert_eq!(tick.advance(Duration::from_millis(10)), 5);
    assert_eq!(tick.playback().steps(), 255);
    // Under the cap, frames are as without it.
    assert_eq!(tick.advance(Duration::from_nanos(16_666_667)), 8);
    let mut fresh = GameTick::new(Playback::new(&stick, &Program::new(Vec::new(), true)));
    fresh.set_max_steps_per_advance(Some(250));
    assert_eq!(fresh.advance(Duration::from_nanos(16_666_667)), 8);
    assert!((tick.alpha() - fresh.alpha()).abs() < 1e-12);
    // Exactly the cap's steps due is not over it: the frame's fraction is kept.
    let mut at_cap = GameTick::new(Playback::new(&stick, &Program::new(Vec::new(), true)));
    at_cap.set_max_steps_per_advance(Some(250));
    assert_eq!(at_cap.advance(Duration::from_millis(501)), 250);
    assert!((at_cap.alpha() - 0.5).abs() < 1e-9, "{}", at_cap.alpha());
    // The capped body is where an uncapped one is after the same 263 steps.
    let mut same = GameTick::new(Playback::new(&stick, &Program::new(Vec::new(), true)));
    same.advance(Duration::from_millis(526));
    assert_eq!(same.playback().steps(), 263);
    assert_eq!(
        same.playback().simulation().state_hash(),
        tick.playback().simulation().state_hash()
    );
}

#[test]
fn a_game_tick_switches_programs_without_a_restart() {
    use sinew_core::GameTick;
    use std::time::Duration;
    let bomb = Creature::from_toml(BOMB).expect("valid");
    // Op-code 7 is "nothing": the bomb rests.
    let mut tick = GameTick::new(Playback::new(&bomb, &Program::new(vec![7], true)));
    tick.advance(Duration::from_millis(100));
    assert!(!tick.playback().is_unstable());
    tick.switch_program(&Program::new(vec![0], true));
    tick.advance(Duration::from_millis(1_000));
    assert!(
        tick.playback().is_unstable(),
        "the new program contracts the spring"
    );
}
