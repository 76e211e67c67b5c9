//! Playback of arbitrary valid creatures with arbitrary programs: the physics never reports NaN
//! or infinity without flagging the run unstable, and no task scores NaN.

use std::fmt::Write;

use sinew_core::{Creature, Playback, Program, RunReport, TaskKind, steps_for_seconds};

use crate::bytes::Bytes;

/// Builds a creature file from the bytes: 1 to 12 particles anywhere in a 4 m box with masses
/// over six orders of magnitude, bones, springs (stiffness over six orders of magnitude),
/// joints, torsion springs and claws between them, sometimes senses, any gravity. Then plays
/// a program of up to 400 op-codes (looped or once) for up to 2 s and checks the report.
pub fn playback(data: &[u8]) {
    let mut b = Bytes::new(data);
    let text = creature_text(&mut b);
    play(&text, &mut b);
}

/// The creature file that `data` describes to [`playback`] (to read a crash's creature).
#[must_use]
pub fn playback_creature(data: &[u8]) -> String {
    creature_text(&mut Bytes::new(data))
}

fn play(text: &str, b: &mut Bytes<'_>) {
    let Ok(creature) = Creature::from_toml(text) else {
        // Two particles at one place and the like: refused, as it should be; nothing to play.
        return;
    };
    let looped = b.byte() % 2 == 0;
    let length = b.below(401);
    let range = creature.opcode_count().saturating_add(4);
    let opcodes: Vec<u32> = (0..length)
        .map(|_| u32::try_from(b.below(range as usize)).unwrap_or(0))
        .collect();
    let program = Program::new(opcodes, looped);
    let seconds = b.range(0.05, 2.0);
    let mut playback = Playback::new(&creature, &program);
    playback.run_steps(steps_for_seconds(seconds, creature.simulation().physics_hz));
    check_report(&playback.report());
    for kind in [TaskKind::Walk, TaskKind::Jump, TaskKind::Climb] {
        let fitness = kind.build(Some(seconds)).fitness(&playback.report());
        assert!(!fitness.is_nan(), "{kind:?} scored NaN\n{text}");
    }
}

/// A report is finite throughout unless it says the run became unstable.
fn check_report(r: &RunReport) {
    if r.unstable {
        assert!(r.unstable_at.is_some(), "unstable without a time");
        return;
    }
    let m = &r.motion;
    let figures = [
        ("displacement", r.displacement),
        ("max_height", r.max_height),
        ("height_gain", r.height_gain),
        ("max_tilt_deg", m.max_tilt_deg),
        ("turns", m.turns),
        ("airborne_share", m.airborne_share),
        ("flight_distance", m.flight_distance),
        ("peak_rise", m.peak_rise),
        ("speed", m.speed),
        ("body_lengths_per_second", m.body_lengths_per_second),
        ("muscle_work", m.muscle_work),
        ("com x", r.final_center_of_mass.x),
        ("com y", r.final_center_of_mass.y),
    ];
    for (name, v) in figures {
        assert!(v.is_finite(), "{name} is {v} in a run not flagged unstable");
    }
    for (name, v) in [
        ("froude", m.froude),
        ("muscle_work_per_weight", m.muscle_work_per_weight),
        ("cost_of_transport", m.cost_of_transport),
        ("peak_muscle_force", m.peak_muscle_force),
    ] {
        if let Some(v) = v {
            assert!(v.is_finite(), "{name} is {v} in a run not flagged unstable");
        }
    }
}

fn creature_text(b: &mut Bytes<'_>) -> String {
    let n = 1 + b.below(12);
    let mut t = String::from("name = \"fuzz\"\n\n[world]\n");
    let gravity = match b.byte() % 4 {
        0 => 0.0,
        1 => -9.81,
        2 => -b.magnitude(-2.0, 3.0),
        _ => b.range(-50.0, 50.0),
    };
    let _ = writeln!(t, "gravity = [{:?}, {gravity:?}]", b.range(-2.0, 2.0));
    let _ = writeln!(t, "friction = {:?}", b.range(0.0, 1.0));
    if b.byte() % 3 == 0 {
        let _ = writeln!(t, "contraction_time = {:?}", b.range(0.0, 0.5));
    }
    if b.byte() % 2 == 0 {
        let _ = writeln!(t, "[simulation]\niterations = {}", 1 + b.below(12));
    }
    for i in 0..n {
        let _ = writeln!(
            t,
            "\n[[particle]]\nname = \"p{i}\"\nposition = [{:?}, {:?}]\nmass = {:?}",
            b.range(-2.0, 2.0),
            b.range(0.0, 2.0),
            b.magnitude(-3.0, 3.0)
        );
    }
    if n < 3 {
        return t;
    }
    // Parts join distinct particles (a part that uses one twice is refused, as it should be).
    let pair = |b: &mut Bytes<'_>| {
        let a = b.below(n);
        (a, (a + 1 + b.below(n - 1)) % n)
    };
    let triple = |b: &mut Bytes<'_>| {
        let a = b.below(n);
        let m = (a + 1 + b.below(n - 1)) % n;
        let mut c = (m + 1 + b.below(n - 1)) % n;
        if c == a {
            c = (0..n).find(|&k| k != a && k != m).unwrap_or(c);
        }
        (a, m, c)
    };
    let pick = |b: &mut Bytes<'_>| b.below(n);
    for _ in 0..b.below(2 * n + 1) {
        let (a, c) = pair(b);
        let _ = writeln!(t, "\n[[bone]]\nbetween = [\"p{a}\", \"p{c}\"]");
    }
    for i in 0..b.below(n + 1) {
        let (a, c) = pair(b);
        let _ = writeln!(
            t,
            "\n[[spring]]\nname = \"s{i}\"\nbetween = [\"p{a}\", \"p{c}\"]\nstiffness = {:?}\ndamping = {:?}",
            b.magnitude(0.0, 6.0),
            b.range(0.0, 1.0)
        );
        if b.byte() % 3 == 0 {
            let _ = writeln!(t, "max_force = {:?}", b.magnitude(-1.0, 4.0));
        }
    }
    for _ in 0..b.below(n / 2 + 1) {
        let lo = b.range(-180.0, 180.0);
        let (a, m, c) = triple(b);
        let _ = writeln!(
            t,
            "\n[[joint]]\nparticles = [\"p{a}\", \"p{m}\", \"p{c}\"]\nmin_angle = {lo:?}\nmax_angle = {:?}",
            b.range(lo, 180.0)
        );
    }
    for i in 0..b.below(n / 2 + 1) {
        let (a, m, c) = triple(b);
        let _ = writeln!(
            t,
            "\n[[torsion_spring]]\nname = \"t{i}\"\nparticles = [\"p{a}\", \"p{m}\", \"p{c}\"]\nstiffness = {:?}",
            b.magnitude(-2.0, 4.0)
        );
    }
    for i in 0..b.below(3) {
        let _ = writeln!(
            t,
            "\n[[claw]]\nname = \"c{i}\"\nparticle = \"p{}\"",
            pick(b)
        );
    }
    if b.byte() % 2 == 0 {
        t.push_str("\n[senses]\n");
    }
    t
}
