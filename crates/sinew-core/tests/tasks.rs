//! Tasks score runs exactly as documented, and evaluation is a pure, reusable function.

use sinew_core::{
    Climb, Creature, Evaluator, Jump, Program, Scoring, Task, TaskKind, UNSTABLE_FITNESS, Walk,
    evaluate, play,
};

const HOPPER: &str = r#"
name = "spring-pair"
[[particle]]
name = "foot"
position = [0.0, 0.0]
[[particle]]
name = "head"
position = [0.0, 0.3]
[[spring]]
between = ["foot", "head"]
stiffness = 600.0
damping = 1.0
"#;

fn hopper() -> Creature {
    Creature::from_toml(HOPPER).expect("valid")
}

#[test]
fn each_task_scores_its_documented_measure() {
    let c = hopper();
    // Stretch (op-code 2) then relax (1) after 0.1 s: the body pushes off the floor once.
    let mut ops = vec![2];
    ops.extend(std::iter::repeat_n(99, 20));
    ops.push(1);
    let walk = evaluate(
        &c,
        &ops,
        &Walk {
            seconds: 2.0,
            scoring: Scoring::PAPER,
        },
    );
    let jump = evaluate(
        &c,
        &ops,
        &Jump {
            seconds: 2.0,
            scoring: Scoring::PAPER,
        },
    );
    let climb = evaluate(
        &c,
        &ops,
        &Climb {
            seconds: 2.0,
            scoring: Scoring::PAPER,
        },
    );
    let looped = play(&c, &Program::new(ops.clone(), true), 2.0);
    let once = play(&c, &Program::new(ops.clone(), false), 2.0);
    assert_eq!(walk.fitness, looped.displacement);
    assert_eq!(climb.fitness, looped.height_gain);
    assert_eq!(jump.fitness, once.max_height);
    assert!(
        jump.fitness > 0.05,
        "the push-off lifts the centre of mass, got {}",
        jump.fitness
    );
    assert!(
        Walk {
            seconds: 1.0,
            scoring: Scoring::PAPER
        }
        .looped()
            && Climb {
                seconds: 1.0,
                scoring: Scoring::PAPER
            }
            .looped()
    );
    assert!(
        !Jump {
            seconds: 1.0,
            scoring: Scoring::PAPER
        }
        .looped()
    );
}

#[test]
fn unstable_runs_score_worst() {
    let bomb = Creature::from_toml(&HOPPER.replace("stiffness = 600.0", "stiffness = 1e9"))
        .expect("valid");
    for kind in TaskKind::ALL {
        let task = kind.build(Some(1.0));
        let e = evaluate(&bomb, &[2], task.as_ref());
        assert!(e.report.unstable, "{kind}");
        assert_eq!(e.fitness, UNSTABLE_FITNESS, "{kind}");
    }
}

#[test]
fn a_reused_evaluator_equals_fresh_evaluation() {
    let c = hopper();
    let mut evaluator = Evaluator::new(&c);
    let programs: [&[u32]; 4] = [&[2, 99, 99, 0], &[], &[0, 1, 2, 1, 0], &[2; 50]];
    for kind in TaskKind::ALL {
        let task = kind.build(Some(1.5));
        for p in programs {
            assert_eq!(
                evaluator.evaluate(p, task.as_ref()),
                evaluate(&c, p, task.as_ref()),
                "{kind} {p:?}"
            );
        }
    }
}

#[test]
fn task_names_round_trip() {
    for kind in TaskKind::ALL {
        assert_eq!(kind.name().parse::<TaskKind>(), Ok(kind));
        assert_eq!(kind.build(None).name(), kind.name());
        assert_eq!(kind.build(None).seconds(), kind.default_seconds());
    }
    let e = "swim".parse::<TaskKind>().expect_err("unknown");
    assert!(e.to_string().contains("walk, jump, climb"));
}

#[test]
fn each_task_has_its_documented_default_gate() {
    // docs/evolution.md: the upright gate is 60° for walk and jump and off for climb.
    use sinew_core::{DEFAULT_MAX_TILT_DEG, Limit, TaskKind};
    for (kind, gate) in [
        (TaskKind::Walk, Some(DEFAULT_MAX_TILT_DEG)),
        (TaskKind::Jump, Some(DEFAULT_MAX_TILT_DEG)),
        (TaskKind::Climb, None),
    ] {
        assert_eq!(kind.build(None).tilt_gate(), gate, "{kind:?}");
        let expected = gate.map_or(Limit::Off, Limit::At);
        assert_eq!(kind.default_scoring().max_tilt, expected, "{kind:?}");
    }
    assert_eq!(DEFAULT_MAX_TILT_DEG, 60.0);
}

/// A task of a user's own, which says nothing about an upright gate.
#[derive(Debug)]
struct Height;

impl Task for Height {
    fn name(&self) -> &'static str {
        "height"
    }
    fn looped(&self) -> bool {
        false
    }
    fn seconds(&self) -> f64 {
        0.1
    }
    fn fitness(&self, report: &sinew_core::RunReport) -> f64 {
        report.displacement
    }
    fn fitness_description(&self) -> &'static str {
        "the displacement, m"
    }
}

#[test]
fn a_task_that_names_no_gate_has_none() {
    assert_eq!(Height.tilt_gate(), None);
}

#[test]
fn limits_print_as_they_are_written() {
    use sinew_core::Limit;
    assert_eq!(Limit::Off.to_string(), "off");
    assert_eq!(Limit::At(60.0).to_string(), "60");
    assert_eq!(Limit::At(0.5).to_string(), "0.5");
    for text in ["off", "60", "0.5"] {
        assert_eq!(text.parse::<Limit>().expect(text).to_string(), text);
    }
}

#[test]
fn a_jump_pays_for_its_effort_and_a_climb_can_be_gated() {
    let c = Creature::from_toml(HOPPER).expect("valid");
    let ops = [0, 0, 0, 0, 2, 2, 2, 2];
    let paper = evaluate(
        &c,
        &ops,
        &Jump {
            seconds: 1.0,
            scoring: Scoring::PAPER,
        },
    );
    let thrifty = Jump {
        seconds: 1.0,
        scoring: Scoring {
            effort: 0.5,
            ..Scoring::PAPER
        },
    };
    let paid = evaluate(&c, &ops, &thrifty);
    let cost = 0.5
        * paid
            .report
            .motion
            .muscle_work_per_weight
            .expect("the hopper has weight");
    assert!(cost > 0.0, "the spring did work");
    assert_eq!(paid.fitness, paper.fitness - cost);
    let gated = Climb {
        seconds: 1.0,
        scoring: Scoring {
            max_tilt: sinew_core::Limit::At(30.0),
            ..Scoring::PAPER
        },
    };
    assert_eq!(gated.tilt_gate(), Some(30.0));
    assert_eq!(
        Climb {
            seconds: 1.0,
            scoring: Scoring::PAPER
        }
        .tilt_gate(),
        None
    );
}

#[test]
fn each_task_says_what_its_fitness_measures_and_how_long_it_plays() {
    let says = |kind: TaskKind| kind.build(None).fitness_description();
    // By default walk and climb score the steady gait; without it, the whole playback.
    let whole = |kind: TaskKind| {
        let scoring = Scoring {
            steady: false,
            ..kind.default_scoring()
        };
        kind.build_with(None, scoring).fitness_description()
    };
    assert!(says(TaskKind::Walk).starts_with("distance the gait the body settles into covers"));
    assert!(whole(TaskKind::Walk).starts_with("horizontal displacement of the centre of mass, m"));
    assert!(says(TaskKind::Jump).starts_with("peak height gain of the centre of mass"));
    assert!(says(TaskKind::Climb).starts_with("height the climb the body settles into gains"));
    assert!(whole(TaskKind::Climb).starts_with("height gain of the centre of mass at the end"));
    assert_eq!(TaskKind::Walk.default_seconds(), 5.0);
    assert_eq!(TaskKind::Jump.default_seconds(), 3.0);
    assert_eq!(TaskKind::Climb.default_seconds(), 5.0);
    for kind in TaskKind::ALL {
        assert_eq!(kind.build(None).seconds(), kind.default_seconds());
        assert_eq!(kind.to_string(), kind.name());
        assert_eq!(
            kind.to_string().parse::<TaskKind>().expect("reads back"),
            kind
        );
    }
}

#[test]
fn a_limit_of_the_wrong_kind_says_what_it_expects() {
    use serde::Deserialize;
    use serde::de::IntoDeserializer;
    use serde::de::value::Error;
    let wrong: serde::de::value::BoolDeserializer<Error> = true.into_deserializer();
    let err = sinew_core::Limit::deserialize(wrong).expect_err("a boolean is not a limit");
    assert!(
        err.to_string().contains("expected a number or \"off\""),
        "{err}"
    );
}
