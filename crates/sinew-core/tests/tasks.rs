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
