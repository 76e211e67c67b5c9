//! Motion measures against hand-computed cases, and the tasks' gate, effort and speed target.

use core::f64::consts::PI;

use sinew_core::{
    Creature, Jump, Limit, Playback, Program, Scoring, TaskKind, Walk, evaluate, play,
};

mod common;
use common::example;

/// One particle and gravity pointing up at 1 m/s²: it rises `½·t²` and never touches the floor.
#[test]
fn a_lifted_body_rises_as_computed_and_is_airborne_throughout() {
    let c = Creature::from_toml(
        "name = \"balloon\"\n[world]\ngravity = [0.0, 1.0]\n\
         [[particle]]\nname = \"p\"\nposition = [0.0, 0.5]\n",
    )
    .expect("valid");
    let r = play(&c, &Program::new(vec![], true), 2.0);
    let m = r.motion;
    assert!((m.peak_rise - 2.0).abs() < 1e-9, "{}", m.peak_rise);
    assert_eq!(m.peak_rise, r.max_height);
    assert_eq!(m.airborne_share, 1.0);
    assert_eq!(m.max_tilt_deg, 0.0);
    assert_eq!(m.turns, 0.0);
    assert_eq!(m.speed, 0.0);
    assert_eq!(m.muscle_work, 0.0);
    assert_eq!(m.cost_of_transport, None, "no displacement");
    // h0 = 0.5 m and g = 1 m/s², so with no speed the Froude number is 0.
    assert_eq!(m.froude, Some(0.0));
}

/// A body blown sideways through the air covers all its distance in flight,
/// which a default walk does not count.
#[test]
fn distance_in_flight_is_measured_and_a_walk_does_not_count_it() {
    let c = Creature::from_toml(
        "name = \"leaf\"\n[world]\ngravity = [0.3, 0.1]\n\
         [[particle]]\nname = \"p\"\nposition = [0.0, 0.5]\n",
    )
    .expect("valid");
    let e = evaluate(&c, &[], TaskKind::Walk.build(Some(2.0)).as_ref());
    let m = e.report.motion;
    assert!((e.report.displacement - 0.5 * 0.3 * 4.0).abs() < 1e-9);
    assert!((m.flight_distance - e.report.displacement).abs() < 1e-12);
    assert!(
        e.fitness.abs() < 1e-12,
        "nothing walked on the ground: {}",
        e.fitness
    );
    let counted = Walk {
        seconds: 2.0,
        scoring: Scoring {
            count_flight: true,
            ..Scoring::PAPER
        },
    };
    assert_eq!(evaluate(&c, &[], &counted).fitness, e.report.displacement);
}

/// A body resting on the floor touches it in every step.
#[test]
fn a_resting_body_is_never_airborne() {
    let c = Creature::from_toml(
        "name = \"brick\"\n[[particle]]\nname = \"a\"\nposition = [0.0, 0.0]\n\
         [[particle]]\nname = \"b\"\nposition = [0.3, 0.0]\n[[bone]]\nbetween = [\"a\", \"b\"]\n",
    )
    .expect("valid");
    let m = play(&c, &Program::new(vec![], true), 1.0).motion;
    assert_eq!(m.airborne_share, 0.0);
    assert_eq!(
        m.froude, None,
        "the centre of mass starts on the floor (h0 = 0)"
    );
}

/// Two 1 kg particles in zero gravity joined by a spring (k = 200 N/m)
/// contracted at once to 0.75 of its 1 m rest length: it oscillates with
/// amplitude A = 0.25 m at ω = √(k/μ) = 20 rad/s (μ = 0.5 kg). In each half
/// period it does `½kA²` = 6.25 J of positive work (moving towards its
/// natural length) and as much negative work (away from it), so over `n`
/// full periods its positive work is `2n · 6.25` J.
#[test]
fn a_spring_does_its_known_work() {
    let c = Creature::from_toml(
        "name = \"pair\"\n[world]\ngravity = [0.0, 0.0]\ncontraction_time = 0.0\n\
         [[particle]]\nname = \"a\"\nposition = [0.0, 1.0]\n\
         [[particle]]\nname = \"b\"\nposition = [1.0, 1.0]\n\
         [[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = 200.0\ncontracted = 0.75\n",
    )
    .expect("valid");
    let period = 2.0 * PI / 20.0;
    let periods = 5.0;
    let m = play(&c, &Program::new(vec![0], false), periods * period).motion;
    let expected = 2.0 * periods * 0.5 * 200.0 * 0.25 * 0.25;
    assert!(
        (m.muscle_work - expected).abs() < 0.01 * expected,
        "muscle work {} J, expected {expected} J",
        m.muscle_work
    );
    // The largest force is k·A = 50 N; with no gravity there is no weight to compare it with.
    assert_eq!(m.peak_muscle_force, None);
    assert_eq!(m.muscle_work_per_weight, None);
}

/// A spring whose force is capped never reports more than its cap, and does less work.
#[test]
fn a_capped_spring_stays_under_its_cap() {
    let text = "name = \"pair\"\n[world]\ncontraction_time = 0.0\n\
         [[particle]]\nname = \"a\"\nposition = [0.0, 0.0]\nmass = 0.5\n\
         [[particle]]\nname = \"b\"\nposition = [0.0, 0.4]\nmass = 0.5\n\
         [[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = 800.0\n";
    let free = Creature::from_toml(text).expect("valid");
    let capped = Creature::from_toml(
        &text.replace("stiffness = 800.0", "stiffness = 800.0\nmax_force = 4.905"),
    )
    .expect("valid");
    let program = Program::new(vec![2, 99, 99, 99, 99, 99, 99, 99, 99, 0], true);
    let a = play(&free, &program, 2.0).motion;
    let b = play(&capped, &program, 2.0).motion;
    // 4.905 N is exactly the body's weight (1 kg · 9.81 m/s² / 2).
    let weight = 9.81;
    assert!(a.peak_muscle_force.expect("weight") > 4.0, "{a:?}");
    assert!(
        b.peak_muscle_force.expect("weight") <= 4.905 / weight + 1e-12,
        "{b:?}"
    );
    assert!(b.muscle_work < a.muscle_work);
    assert!((b.muscle_work_per_weight.expect("weight") - b.muscle_work / weight).abs() < 1e-12);
}

/// A tall stick standing on one end falls over: with a gate the run stops
/// the moment the tilt passes it, and a walk scores its displacement there.
#[test]
fn the_upright_gate_stops_a_falling_body_where_it_tilts_past() {
    let c = Creature::from_toml(
        "name = \"stick\"\n[[particle]]\nname = \"foot\"\nposition = [0.0, 0.0]\n\
         [[particle]]\nname = \"head\"\nposition = [0.05, 1.0]\n\
         [[bone]]\nbetween = [\"foot\", \"head\"]\n",
    )
    .expect("valid");
    let gated = |degrees: f64| Walk {
        seconds: 3.0,
        scoring: Scoring {
            max_tilt: Limit::At(degrees),
            ..Scoring::PAPER
        },
    };
    let free = evaluate(
        &c,
        &[],
        &Walk {
            seconds: 3.0,
            scoring: Scoring::PAPER,
        },
    );
    assert!(
        free.report.motion.max_tilt_deg > 80.0,
        "it falls flat: {:?}",
        free.report.motion
    );
    assert_eq!(free.report.tilted_at, None);
    for gate in [10.0, 30.0, 60.0] {
        let e = evaluate(&c, &[], &gated(gate));
        let at = e.report.tilted_at.expect("the stick tilts past the gate");
        let m = e.report.motion;
        assert!(
            m.max_tilt_deg > gate && m.max_tilt_deg < gate + 2.0,
            "{gate}: {m:?}"
        );
        assert_eq!(e.report.seconds, at, "the run stops at the moment it tilts");
        assert!(at < free.report.seconds);
        assert_eq!(e.fitness, e.report.displacement);
    }
    // A jump that tilts past the gate scores 0, however high it got.
    let jump = Jump {
        seconds: 3.0,
        scoring: Scoring {
            max_tilt: Limit::At(30.0),
            ..Scoring::PAPER
        },
    };
    let e = evaluate(&c, &[], &jump);
    assert!(e.report.tilted_at.is_some());
    assert_eq!(e.fitness, 0.0);
}

/// The effort term and the speed target change a walk's fitness exactly as documented.
#[test]
fn effort_and_speed_target_score_as_documented() {
    let (worm, program) = example("inchworm");
    let walk = |scoring: Scoring| Walk {
        seconds: 5.0,
        scoring,
    };
    let plain = evaluate(&worm, &program.opcodes, &walk(Scoring::PAPER));
    let d = plain.report.displacement;
    assert!(d > 0.2, "the example inchworm walks: {d}");
    assert_eq!(plain.fitness, d);

    let effort = evaluate(
        &worm,
        &program.opcodes,
        &walk(Scoring {
            effort: 0.01,
            ..Scoring::PAPER
        }),
    );
    let per_weight = plain.report.motion.muscle_work_per_weight.expect("weight");
    assert!(per_weight > 0.0);
    assert_eq!(effort.fitness, d - 0.01 * per_weight);

    let slow = evaluate(
        &worm,
        &program.opcodes,
        &walk(Scoring {
            target_speed: Some(0.04),
            ..Scoring::PAPER
        }),
    );
    assert_eq!(slow.fitness, 0.04 * 5.0, "capped at 0.04 m/s for 5 s");
    let fast = evaluate(
        &worm,
        &program.opcodes,
        &walk(Scoring {
            target_speed: Some(10.0),
            ..Scoring::PAPER
        }),
    );
    assert_eq!(fast.fitness, d, "below the target nothing changes");

    // The default walk without steady scoring: the 60° gate (the inchworm
    // stays upright), the Froude limit 0.5 (it walks slower), flight not
    // counted and the effort weight 0.1.
    let whole = evaluate(
        &worm,
        &program.opcodes,
        &walk(Scoring {
            steady: false,
            ..TaskKind::Walk.default_scoring()
        }),
    );
    assert_eq!(TaskKind::Walk.build(None).tilt_gate(), Some(60.0));
    assert_eq!(TaskKind::Climb.build(None).tilt_gate(), None);
    assert!(whole.report.motion.froude.expect("h0 > 0") < 0.5);
    // The inchworm hardly leaves the floor, but what it covers in flight does not count.
    let flight = whole.report.motion.flight_distance;
    assert!(flight.abs() < 0.1 * d, "{flight}");
    assert_eq!(whole.fitness, (d - flight) - 0.1 * per_weight);

    // The default walk is steady: the pace of the closure's span, less its
    // flight, over the 5 s, paid by the closure's and the posture's factors.
    let default = evaluate(
        &worm,
        &program.opcodes,
        TaskKind::Walk.build(Some(5.0)).as_ref(),
    );
    assert!(TaskKind::Walk.default_scoring().steady);
    let c = default
        .report
        .closure
        .expect("a looped walk of 5 s closes a span");
    assert!(c.froude.expect("h0 > 0") < 0.5);
    let steady = (c.advance - c.flight_distance) * 5.0 / c.span_seconds
        * c.factor(true)
        * c.posture_factor();
    assert_eq!(default.fitness, steady - 0.1 * per_weight);
    // The hand-made inchworm gait repeats itself: nearly all of its pace is paid.
    assert!(c.factor(true) > 0.95, "{c:?}");
    assert!(
        (default.fitness - whole.fitness).abs() < 0.2 * d,
        "{} vs {}",
        default.fitness,
        whole.fitness
    );

    // A Froude limit below the walk's Froude number scales the distance by √(F/f).
    let froude = plain.report.motion.froude.expect("h0 > 0");
    let limited = evaluate(
        &worm,
        &program.opcodes,
        &walk(Scoring {
            max_froude: Limit::At(froude / 4.0),
            ..Scoring::PAPER
        }),
    );
    assert!(
        (limited.fitness - d / 2.0).abs() < 1e-12,
        "{} vs {}",
        limited.fitness,
        d / 2.0
    );
}

/// Derived measures follow their definitions from the primary ones.
#[test]
fn derived_measures_follow_their_definitions() {
    let (c, program) = example("quadruped");
    let r = play(&c, &program, 5.0);
    let m = r.motion;
    let weight = c.total_mass() * 9.81;
    let h0 = {
        let total: f64 = c.particles().iter().map(|p| p.mass * p.position.y).sum();
        total / c.total_mass()
    };
    assert!((m.speed - r.displacement.abs() / 5.0).abs() < 1e-12);
    assert!((m.body_lengths_per_second - m.speed / c.body_length()).abs() < 1e-12);
    assert!((m.froude.expect("h0 > 0") - m.speed * m.speed / (9.81 * h0)).abs() < 1e-9);
    let cot = m.muscle_work / (weight * r.displacement.abs());
    assert!((m.cost_of_transport.expect("moved") - cot).abs() < 1e-9);
    assert!(m.muscle_work > 0.0 && m.peak_muscle_force.expect("weight") > 0.0);
    assert!(
        m.airborne_share < 0.5,
        "the quadruped trots on the ground: {m:?}"
    );
}

/// Two 1 kg particles 1 m apart in zero gravity, joined by a spring of
/// 200 N/m contracted at once to 0.75 m. With op-codes at 500 Hz the
/// contraction comes before the first physics step.
const PAIR: &str = "name = \"pair\"\n[world]\ngravity = [0.0, 0.0]\ncontraction_time = 0.0\n\
     [simulation]\nopcode_hz = 500\n\
     [[particle]]\nname = \"a\"\nposition = [0.0, 1.0]\n\
     [[particle]]\nname = \"b\"\nposition = [1.0, 1.0]\n\
     [[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = 200.0\ncontracted = 0.75\n";

/// The first steps' work, by hand. The spring pulls each particle with
/// `F₀ = 200 · 0.25 = 50 N`; the exact start moves each `½·F₀/m·dt²`, so
/// step 1 shortens the spring by `Δℓ₁ = F₀·dt²` and does `F₀·Δℓ₁` (the last
/// step of a report is counted with the force at its start). Step 2 moves
/// each particle `½F₀dt² + F₁dt²` with `F₁ = 200 · (0.25 − Δℓ₁)`; the
/// report then counts step 1 by the trapezoid rule and step 2 with `F₁`.
#[test]
fn the_first_steps_of_a_spring_do_their_hand_computed_work() {
    let c = Creature::from_toml(PAIR).expect("valid");
    let dt: f64 = 1.0 / 500.0;
    let program = Program::new(vec![0], false);
    let f0 = 50.0;
    let dl1 = f0 * dt * dt;
    let one = play(&c, &program, dt).motion;
    let expected_one = f0 * dl1;
    assert!(
        (one.muscle_work - expected_one).abs() < 1e-9 * expected_one,
        "one step: {} J, expected {expected_one} J",
        one.muscle_work
    );
    let f1 = 200.0 * (0.25 - dl1);
    let dl2 = 2.0 * (0.5 * f0 * dt * dt + f1 * dt * dt);
    let two = play(&c, &program, 2.0 * dt).motion;
    let expected_two = 0.5 * (f0 + f1) * dl1 + f1 * dl2;
    assert!(
        (two.muscle_work - expected_two).abs() < 1e-9 * expected_two,
        "two steps: {} J, expected {expected_two} J",
        two.muscle_work
    );
}

/// A report of no time at all measures nothing, and no measure is NaN.
#[test]
fn a_report_of_no_steps_is_all_zeros() {
    let c = Creature::from_toml(PAIR).expect("valid");
    let m = play(&c, &Program::new(vec![0], false), 0.0).motion;
    assert_eq!(m.speed, 0.0);
    assert_eq!(m.body_lengths_per_second, 0.0);
    assert_eq!(m.turns, 0.0);
    assert_eq!(m.airborne_share, 0.0);
    assert_eq!(m.muscle_work, 0.0);
    assert_eq!(m.max_tilt_deg, 0.0);
}

/// A light particle on a 0.5 m arm about two heavy ones (1,000 kg each, so
/// they hardly move; the other arm is 1 m): a pendulum of moment
/// `I = m·L² = 0.25 kg·m²` driven by a torsion spring of `k = 100 N·m/rad`
/// contracted at once by `A = 45°`. It swings with `ω = √(k/I) = 20 rad/s`,
/// and in its first half period (0.157 s) it does `½kA²` of positive work
/// swinging in, then as much negative work swinging out, so at 0.125 s the
/// positive work is `½kA²`. (Later periods do a little less: the bones'
/// relaxation takes about 1 % of a swing's energy a period.) The body falls
/// freely from 100 m, which changes nothing inside it but gives it a
/// weight: the largest muscle force is the first torque `k·A` over the
/// shorter arm, 0.5 m.
#[test]
fn a_torsion_spring_does_its_known_work() {
    let c = Creature::from_toml(
        "name = \"pendulum\"\n[world]\ncontraction_time = 0.0\n\
         [[particle]]\nname = \"a\"\nposition = [-0.5, 100.0]\nmass = 1.0\n\
         [[particle]]\nname = \"b\"\nposition = [0.0, 100.0]\nmass = 1000.0\n\
         [[particle]]\nname = \"c\"\nposition = [0.0, 99.0]\nmass = 1000.0\n\
         [[bone]]\nbetween = [\"a\", \"b\"]\n[[bone]]\nbetween = [\"b\", \"c\"]\n\
         [[torsion_spring]]\nparticles = [\"a\", \"b\", \"c\"]\nstiffness = 100.0\n",
    )
    .expect("valid");
    let amplitude = PI / 4.0;
    let m = play(&c, &Program::new(vec![0], false), 0.125).motion;
    let expected = 0.5 * 100.0 * amplitude * amplitude;
    assert!(
        (m.muscle_work - expected).abs() < 0.005 * expected,
        "muscle work {} J, expected {expected} J",
        m.muscle_work
    );
    assert_eq!(m.airborne_share, 1.0, "it falls freely: {m:?}");
    let weight = 2001.0 * 9.81;
    let peak = m.peak_muscle_force.expect("a weight");
    let expected_peak = 100.0 * amplitude / 0.5 / weight;
    assert!(
        (peak - expected_peak).abs() < 1e-9 * expected_peak,
        "peak {peak}, expected {expected_peak}"
    );
    // Its first steps, from the torque and bend the playback reports at
    // the start of each step: the trapezoid rule over each step, and the
    // last step with the torque at its start only.
    let mut playback = Playback::new(&c, &Program::new(vec![0], false));
    let mut starts = Vec::new();
    for _ in 0..8 {
        playback.step();
        let sim = playback.simulation();
        starts.push((sim.torsion_torques()[0], sim.torsion_angles()[0]));
    }
    let end = playback.simulation().bend([0, 1, 2]);
    let mut expected = 0.0;
    for pair in starts.windows(2) {
        let ((t0, b0), (t1, b1)) = (pair[0], pair[1]);
        expected += f64::max(0.0, 0.5 * (t0 + t1) * (b1 - b0));
    }
    let (t, b) = starts[starts.len() - 1];
    expected += f64::max(0.0, t * (end - b));
    let measured = playback.report().motion.muscle_work;
    assert!(expected > 0.0, "the spring has pulled for six steps");
    assert!(
        (measured - expected).abs() < 1e-12 * expected,
        "{measured} J, expected {expected} J"
    );
}

/// A rigid hexagon of radius R rolls and bounces down a floor with gravity
/// tilted to the right (past tan 30°, so it tips from side to side). It
/// turns clockwise the whole way, so its final rotation is its largest; and
/// since a polygon rolling without slipping advances one side (R) per sixth
/// of a turn, its turns are at most `displacement / (6R)`, less by what it
/// covers in its bounces.
#[test]
fn a_rolling_wheel_reports_its_turns() {
    let r = 0.2;
    let hub = 0.2 * 3.0_f64.sqrt() / 2.0;
    let mut text = format!(
        "name = \"hexagon\"\n[world]\ngravity = [6.0, -9.81]\nfriction = 1.0\n\
         [[particle]]\nname = \"hub\"\nposition = [0.0, {hub}]\n"
    );
    for k in 0..6 {
        let angle = PI / 3.0 * f64::from(k) - PI / 3.0;
        text.push_str(&format!(
            "[[particle]]\nname = \"rim{k}\"\nposition = [{}, {}]\n",
            r * angle.cos(),
            hub + r * angle.sin()
        ));
    }
    for k in 0..6 {
        text.push_str(&format!(
            "[[bone]]\nbetween = [\"rim{k}\", \"rim{}\"]\n[[bone]]\nbetween = [\"hub\", \"rim{k}\"]\n",
            (k + 1) % 6
        ));
    }
    let c = Creature::from_toml(&text).expect("valid");
    let report = play(&c, &Program::new(vec![], true), 2.0);
    let m = report.motion;
    let rolled = -report.displacement / (6.0 * r);
    assert!(
        m.turns < -1.5,
        "it rolls more than one and a half turns: {m:?}"
    );
    assert!(
        (m.turns * 360.0 + m.max_tilt_deg).abs() < 1.0,
        "turns {} against the largest tilt {}°",
        m.turns,
        m.max_tilt_deg
    );
    assert!(
        m.turns >= rolled && m.turns < 0.75 * rolled,
        "turns {}, rolled {rolled}",
        m.turns
    );
}
