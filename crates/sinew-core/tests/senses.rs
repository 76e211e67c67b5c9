//! Senses: the conditional op-codes' table, their timing (a sense switches
//! behaviour at the first op-code tick after it changes) and their errors.
//! (Lanes against the scalar step with sensing programs: `determinism.rs`.)

use sinew_core::{
    Creature, Decoded, MuscleState, OpcodeTable, Playback, Program, Sense, Simulation,
};

/// A leg dropped from 0.3 m: a foot and a hip joined by a spring, a knee
/// joint between them through a shin particle, a torsion spring at the knee.
const DROP: &str = r#"
name = "drop"
[senses]
touch = ["foot"]
[[particle]]
name = "foot"
position = [0.0, 0.3]
[[particle]]
name = "knee"
position = [0.05, 0.45]
[[particle]]
name = "hip"
position = [0.0, 0.6]
[[bone]]
between = ["foot", "knee"]
[[bone]]
between = ["knee", "hip"]
[[joint]]
particles = ["foot", "knee", "hip"]
min_angle = -120.0
max_angle = 120.0
[[spring]]
name = "leg"
between = ["foot", "hip"]
stiffness = 300.0
[[torsion_spring]]
name = "knee"
particles = ["foot", "knee", "hip"]
stiffness = 2.0
"#;

fn drop_creature(senses: &str) -> Creature {
    let text = DROP.replace("[senses]\ntouch = [\"foot\"]\n", senses);
    Creature::from_toml(&text).expect("valid test creature")
}

#[test]
fn the_table_numbers_senses_after_the_actuators_two_op_codes_each() {
    let c = drop_creature("[senses]\ntouch = [\"foot\"]\n");
    let table = OpcodeTable::new(&c);
    // 3 spring + 3 torsion spring op-codes, then foot, knee joint, knee torsion spring.
    assert_eq!(table.actuator_count(), 6);
    assert_eq!(table.len(), 6 + 2 * 3);
    assert_eq!(c.opcode_count(), table.len());
    assert_eq!(c.sense_count(), 3);
    assert_eq!(
        c.conditional_opcode_count(),
        table.len() - table.actuator_count()
    );
    let foot = Sense::Touch { particle: 0 };
    assert_eq!(
        table.condition(6).map(|c| (c.sense, c.holds)),
        Some((foot, true))
    );
    assert_eq!(
        table.condition(7).map(|c| (c.sense, c.holds)),
        Some((foot, false))
    );
    assert_eq!(table.describe(6), "if foot touches");
    assert_eq!(table.describe(7), "if foot does not touch");
    assert_eq!(
        table.condition(8).map(|c| c.sense),
        Some(Sense::JointAbove { index: 0 })
    );
    assert_eq!(
        table.describe(10),
        "if torsion spring knee is bent above rest"
    );
    assert_eq!(table.decode_any(12), Decoded::Nothing);
    assert_eq!(table.decode(6), None, "a condition is not an action");

    // Without [senses] the program is blind: actuators only.
    let blind = drop_creature("");
    assert_eq!(OpcodeTable::new(&blind).len(), 6);
    assert!(blind.senses().is_none());
    // Joints and torsion springs can be left out; touch defaults to the feet.
    let c = drop_creature("[senses]\njoints = false\ntorsion_springs = false\n");
    assert_eq!(
        c.sense_count(),
        0,
        "nothing touches the ground at the start"
    );
    let standing = Creature::from_toml(&DROP.replace("0.3]", "0.0]")).expect("valid");
    assert_eq!(standing.senses().map(|s| s.touch.clone()), Some(vec![0]));
}

/// Steps `program` on `creature` one step at a time and returns, for every
/// step at which op-code `watched` was issued, whether `sense` held just
/// before the step and the spring's state just after.
fn watch(
    creature: &Creature,
    program: &[u32],
    watched: usize,
    sense: Sense,
) -> Vec<(bool, MuscleState)> {
    let mut p = Playback::new(creature, &Program::new(program.to_vec(), true));
    let mut seen = Vec::new();
    let mut last = None;
    for _ in 0..1500 {
        let before = p.simulation().senses(sense);
        p.step();
        if p.last_opcode_index() != last {
            last = p.last_opcode_index();
            if last == Some(watched) {
                seen.push((before, p.simulation().spring_states()[0]));
            }
        }
    }
    seen
}

#[test]
fn a_touch_switches_behaviour_at_the_first_tick_after_contact() {
    let c = drop_creature("[senses]\ntouch = [\"foot\"]\n");
    let foot = Sense::Touch { particle: 0 };
    // [if foot touches, contract leg, relax leg]: the leg contracts only on
    // ticks at which the foot touches, and is relaxed again one tick later.
    let seen = watch(&c, &[6, 0, 1], 1, foot);
    let first_contact = seen.iter().position(|(touching, _)| *touching);
    let first = first_contact.expect("the foot lands within 3 s");
    assert!(first > 10, "the foot starts in the air ({first} ticks)");
    for (tick, (touching, state)) in seen.iter().enumerate() {
        let expected = if *touching {
            MuscleState::Contracted
        } else {
            MuscleState::Relaxed
        };
        assert_eq!(*state, expected, "tick {tick}: touching {touching}");
    }
    // The opposite condition does the opposite.
    let seen = watch(&c, &[7, 0, 1], 1, foot);
    assert!(seen.iter().any(|(t, _)| *t) && seen.iter().any(|(t, _)| !*t));
    for (touching, state) in &seen {
        let contracted = *state == MuscleState::Contracted;
        assert_eq!(contracted, !*touching);
    }
}

#[test]
fn a_joint_angle_switches_behaviour_at_the_first_tick_after_it_crosses_mid_range() {
    let c = drop_creature("[senses]\ntouch = [\"foot\"]\n");
    let knee = Sense::JointAbove { index: 0 };
    // Stretch and relax the knee's torsion spring in turn so the bend
    // crosses its mid-range both ways; the leg contracts only while it is above.
    let program = [3, 3, 3, 8, 0, 1, 5, 5, 5, 8, 0, 1];
    let mut p = Playback::new(&c, &Program::new(program.to_vec(), true));
    let (mut above, mut below) = (0, 0);
    let mut last = None;
    for _ in 0..3000 {
        let before = p.simulation().senses(knee);
        p.step();
        if p.last_opcode_index() != last {
            last = p.last_opcode_index();
            if matches!(last, Some(4 | 10)) {
                let contracted = p.simulation().spring_states()[0] == MuscleState::Contracted;
                assert_eq!(contracted, before);
                if before { above += 1 } else { below += 1 }
            }
        }
    }
    assert!(above > 0 && below > 0, "above {above}, below {below}");
}

#[test]
fn several_conditions_in_a_row_must_all_hold_and_a_blind_op_code_clears_them() {
    let c = drop_creature("[senses]\ntouch = [\"foot\"]\n");
    // "if foot touches, if foot does not touch" can never both hold.
    let seen = watch(&c, &[6, 7, 0, 1], 2, Sense::Touch { particle: 0 });
    assert!(seen.iter().any(|(t, _)| *t));
    assert!(seen.iter().all(|(_, s)| *s == MuscleState::Relaxed));
    // A "nothing" op-code after a condition consumes it: the contract after it is unconditional.
    let seen = watch(&c, &[7, 99, 0, 1], 2, Sense::Touch { particle: 0 });
    assert!(seen.iter().any(|(t, _)| *t));
    assert!(seen.iter().all(|(_, s)| *s == MuscleState::Contracted));
}

#[test]
fn a_sense_of_a_missing_part_never_holds() {
    let c = drop_creature("");
    let sim = Simulation::new(&c);
    assert!(!sim.senses(Sense::Touch { particle: 99 }));
    assert!(!sim.senses(Sense::JointAbove { index: 5 }));
    assert!(!sim.senses(Sense::TorsionAbove { index: 5 }));
}

#[test]
fn bad_senses_are_refused_with_their_place() {
    let text = DROP.replace(
        "touch = [\"foot\"]",
        "touch = [\"fot\", \"hip\", \"hip\"]\nsmell = true",
    );
    let e = Creature::from_toml(&text).expect_err("unknown key");
    assert!(e.problems[0].message.contains("unknown key `smell`"), "{e}");
    let text = DROP.replace("touch = [\"foot\"]", "touch = [\"fot\", \"hip\", \"hip\"]");
    let e = Creature::from_toml(&text).expect_err("bad names");
    let messages: Vec<&str> = e.problems.iter().map(|p| p.message.as_str()).collect();
    assert!(
        messages[0].contains("`touch` names particle `fot`"),
        "{messages:?}"
    );
    assert_eq!(e.problems[0].help.as_deref(), Some("did you mean `foot`?"));
    assert!(
        messages[1].contains("`hip` is listed twice"),
        "{messages:?}"
    );
    assert!(e.problems.iter().all(|p| p.span.is_some()));
    let text = DROP.replace("[senses]\n", "[[senses]]\n");
    let e = Creature::from_toml(&text).expect_err("array of senses");
    assert!(e.problems[0].message.contains("single table"), "{e}");
}

/// Each sense agrees with the pose it describes, computed here from the
/// positions and the creature file, not through the simulation's own
/// reading: a joint is above the middle of its limits (−60° to 100°, so
/// 20°) when its bend is; a torsion spring is above when its bend exceeds
/// its rest bend; and a particle touches only when it lies on the floor or
/// its claw holds it (a particle well above the floor never touches). The
/// foot's claw grips as it lands, and holds it while the knee is in the air.
#[test]
fn every_sense_agrees_with_the_pose() {
    let text = DROP
        .replace("[senses]\ntouch = [\"foot\"]\n", "")
        .replace("min_angle = -120.0", "min_angle = -60.0")
        .replace("max_angle = 120.0", "max_angle = 100.0")
        + "[[claw]]\nparticle = \"foot\"\n";
    let c = Creature::from_toml(&text).expect("valid");
    let joint = c.joints()[0];
    let middle = 0.5 * (joint.min_angle + joint.max_angle);
    assert!((middle.to_degrees() - 20.0).abs() < 1e-9);
    let knee = c.torsion_springs()[0].particles;
    let rest = Simulation::new(&c).bend(knee);
    // Grip (op-code 6), then contract and stretch the knee in turn.
    let program = Program::new(vec![6, 3, 3, 3, 3, 3, 3, 5, 5, 5, 5, 5, 5], true);
    let mut p = Playback::new(&c, &program);
    let (mut joint_seen, mut torsion_seen, mut touch_seen) = ([0; 2], [0; 2], [0; 2]);
    let mut knee_up_while_held = 0;
    for step in 0..2000 {
        p.step();
        let sim = p.simulation();
        let above = sim.bend(joint.particles) > middle;
        assert_eq!(
            sim.senses(Sense::JointAbove { index: 0 }),
            above,
            "step {step}"
        );
        joint_seen[usize::from(above)] += 1;
        // The joint keeps the bend within −60° to 100° of a rest bend of
        // about 37°, so the difference needs no wrapping.
        let bent = sim.bend(knee) - rest > 0.0;
        assert_eq!(
            sim.senses(Sense::TorsionAbove { index: 0 }),
            bent,
            "step {step}"
        );
        torsion_seen[usize::from(bent)] += 1;
        let contacts: Vec<bool> = sim.contacts().collect();
        assert_eq!(contacts.len(), 3);
        let anchored = sim.claw_anchors()[0].is_some();
        for (i, &touching) in contacts.iter().enumerate() {
            assert_eq!(sim.senses(Sense::Touch { particle: i }), touching);
            // A surface's push can be followed, within the step, by the
            // bones' relaxation lifting the particle a little: "on the floor"
            // is within 5 cm of it here, or held by the claw (which anchors
            // where the relaxed step left the foot).
            let y = sim.positions()[i].y;
            let held = i == 0 && anchored;
            assert!(
                !touching || held || y < 0.05,
                "step {step}: particle {i} at {y} m touches"
            );
        }
        touch_seen[usize::from(contacts[0])] += 1;
        if anchored && sim.positions()[1].y > 0.05 {
            knee_up_while_held += 1;
        }
    }
    assert!(knee_up_while_held > 100, "{knee_up_while_held} steps");
    for (name, seen) in [
        ("joint", joint_seen),
        ("torsion", torsion_seen),
        ("touch", touch_seen),
    ] {
        assert!(
            seen[0] > 0 && seen[1] > 0,
            "{name}: held {} and not {} steps",
            seen[1],
            seen[0]
        );
    }
}
