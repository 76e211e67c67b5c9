//! Physics against closed-form results. Each test states its tolerance and why.

use core::f64::consts::PI;

use sinew_core::{Action, ClawCommand, Creature, MuscleState, Simulation, Vec2};

fn creature(toml: &str) -> Creature {
    match Creature::from_toml(toml) {
        Ok(c) => c,
        Err(e) => panic!("test creature is invalid: {e:?}"),
    }
}

#[test]
fn free_fall_matches_closed_form() {
    // One particle far above a floor it never reaches.
    let c = creature(
        r#"
        name = "stone"
        [world]
        ground = -1000.0
        [[particle]]
        name = "p"
        position = [0.0, 10.0]
        mass = 2.0
        "#,
    );
    let mut sim = Simulation::new(&c);
    let g = 9.81;
    for n in 1..=1000u32 {
        sim.step();
        let t = f64::from(n) / 500.0;
        let expected = 10.0 - 0.5 * g * t * t;
        let y = sim.positions()[0].y;
        // Verlet with the exact ½·a·dt² start integrates constant acceleration
        // exactly; what remains is rounding, far below 1e-9 m over 1000 steps.
        assert!(
            (y - expected).abs() < 1e-9,
            "t={t}: y={y}, expected {expected}"
        );
        assert_eq!(sim.positions()[0].x, 0.0);
    }
}

#[test]
fn two_mass_spring_has_the_closed_form_period() {
    // No gravity, no floor in reach; the spring is set to "stretched" (natural
    // length 2L) at t = 0, so the pair oscillates about 2L with amplitude L.
    let (m1, m2, k): (f64, f64, f64) = (1.0, 3.0, 150.0);
    let c = creature(&format!(
        r#"
        name = "dumbbell"
        [world]
        gravity = [0.0, 0.0]
        ground = -1000.0
        [[particle]]
        name = "a"
        position = [0.0, 0.0]
        mass = {m1}
        [[particle]]
        name = "b"
        position = [0.5, 0.0]
        mass = {m2}
        [[spring]]
        between = ["a", "b"]
        stiffness = {k}
        "#
    ));
    let mut sim = Simulation::new(&c);
    sim.apply(Action::Spring {
        index: 0,
        state: MuscleState::Stretched,
    });
    let natural = 1.0;
    let dt = sim.dt();
    let mut last = -0.5; // length − natural at t = 0
    let mut crossings = Vec::new();
    for n in 1..=5000u32 {
        sim.step();
        let p = sim.positions();
        let e = (p[1] - p[0]).length() - natural;
        if last < 0.0 && e >= 0.0 {
            // Linear interpolation of the upward zero crossing.
            let t = (f64::from(n) - 1.0 + (-last) / (e - last)) * dt;
            crossings.push(t);
        }
        last = e;
    }
    let mu = m1 * m2 / (m1 + m2);
    let period = 2.0 * PI * (mu / k).sqrt();
    assert!(crossings.len() >= 5, "only {} crossings", crossings.len());
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    // Verlet's period error is about (ω·dt)²/24 ≈ 4e-5 here; crossing
    // interpolation adds < 1e-4 relative. 0.1 % covers both with margin.
    let rel = (measured - period).abs() / period;
    assert!(
        rel < 1e-3,
        "period {measured} s, expected {period} s (rel err {rel})"
    );
    // Momentum is conserved: the centre of mass does not move (rounding only).
    let com = sim.center_of_mass();
    let com0 = (0.5 * m2) / (m1 + m2);
    assert!(
        (com.x - com0).abs() < 1e-9 && com.y.abs() < 1e-12,
        "com moved to {com:?}"
    );
}

const BOX: &str = r#"
    name = "box"
    [world]
    friction = 0.7
    [[particle]]
    name = "a"
    position = [0.0, 0.6]
    [[particle]]
    name = "b"
    position = [0.4, 0.5]
    mass = 2.0
    [[particle]]
    name = "c"
    position = [0.45, 0.9]
    [[particle]]
    name = "d"
    position = [0.05, 1.0]
    mass = 0.5
    [[bone]]
    between = ["a", "b"]
    [[bone]]
    between = ["b", "c"]
    [[bone]]
    between = ["c", "d"]
    [[bone]]
    between = ["d", "a"]
    [[bone]]
    between = ["a", "c"]
    [[bone]]
    between = ["b", "d"]
"#;

#[test]
fn dropped_rigid_body_comes_to_rest_on_the_floor() {
    let c = creature(BOX);
    let rest: Vec<f64> = c.bones().iter().map(|b| b.length).collect();
    let mut sim = Simulation::new(&c);
    for _ in 0..2500 {
        sim.step();
        // Contacts are the last projection of every relaxation pass, so no
        // particle ever ends a step below the floor: exactly, not approximately.
        for p in sim.positions() {
            assert!(p.y >= 0.0, "particle below the floor: {p:?}");
        }
    }
    assert!(!sim.is_unstable());
    // After 5 s the body is at rest: every speed below 1 mm/s.
    for v in sim.velocities() {
        assert!(v.length() < 1e-3, "still moving at {v:?}");
    }
    // Bones keep their lengths: 10 relaxation passes leave residuals of
    // micrometres on a resting body; 1e-4 m is 0.025 % of the shortest bone.
    for (b, r) in c.bones().iter().zip(&rest) {
        let p = sim.positions();
        let len = (p[b.b] - p[b.a]).length();
        assert!(
            (len - r).abs() < 1e-4,
            "bone {}-{}: {len} vs rest {r}",
            b.a,
            b.b
        );
    }
    // It rests on the floor, not above it: the lowest particle touches.
    let lowest = sim
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f64::INFINITY, f64::min);
    assert!(lowest.abs() < 1e-6, "lowest particle at {lowest}");
}

#[test]
fn passive_undamped_body_does_not_gain_energy() {
    // Frictionless floor, no damping: energy can only be lost by inelastic
    // contact, never gained. The Verlet velocity estimate lags by half a step,
    // so the measured energy dips slightly below the true one; any *growth*
    // beyond rounding (1e-9 of E0) would mean the integrator injects energy.
    let c = creature(&BOX.replace("friction = 0.7", "friction = 0.0"));
    let mut sim = Simulation::new(&c);
    let e0 = sim.mechanical_energy();
    let mut max_e = e0;
    for _ in 0..2500 {
        sim.step();
        max_e = max_e.max(sim.mechanical_energy());
    }
    assert!(
        max_e <= e0 * (1.0 + 1e-9),
        "energy grew from {e0} to {max_e}"
    );
    assert!(sim.mechanical_energy() > 0.0);
}

const LEG: &str = r#"
    name = "leg"
    [world]
    friction = 1.0
    [[particle]]
    name = "foot"
    position = [0.0, 0.0]
    [[particle]]
    name = "knee"
    position = [0.3, 0.3]
    [[particle]]
    name = "hip"
    position = [0.6, 0.3]
    [[bone]]
    between = ["foot", "knee"]
    [[bone]]
    between = ["knee", "hip"]
    [[joint]]
    particles = ["foot", "knee", "hip"]
    min_angle = -60.0
    max_angle = 60.0
    [[spring]]
    name = "push"
    between = ["foot", "hip"]
    stiffness = 800.0
    [[claw]]
    particle = "foot"
"#;

#[test]
fn gripping_claw_does_not_move() {
    // The paper's instant muscles, so each switch is a hard kick; with slow
    // muscles the cycling below folds the leg flat on the floor, where a
    // released foot has nothing to move it.
    let c = creature(&LEG.replace("[world]\n", "[world]\n    contraction_time = 0.0\n"));
    let mut sim = Simulation::new(&c);
    let claw = c.claws()[0].particle;
    sim.apply(Action::Claw {
        index: 0,
        command: ClawCommand::Grip,
    });
    let anchor = sim.claw_anchors()[0].expect("the foot touches the floor, so it anchors at once");
    // Stretch and contract the muscle hard while gripping: the foot must stay
    // exactly (bit for bit) where it gripped.
    for n in 0..1500 {
        let state = if (n / 100) % 2 == 0 {
            MuscleState::Stretched
        } else {
            MuscleState::Contracted
        };
        sim.apply(Action::Spring { index: 0, state });
        sim.step();
        assert_eq!(sim.positions()[claw], anchor, "step {n}");
    }
    // Released, the foot moves again under the same loads.
    sim.apply(Action::Claw {
        index: 0,
        command: ClawCommand::Release,
    });
    assert!(sim.claw_anchors()[0].is_none());
    sim.apply(Action::Spring {
        index: 0,
        state: MuscleState::Stretched,
    });
    for _ in 0..200 {
        sim.step();
    }
    assert_ne!(sim.positions()[claw], anchor);
}

#[test]
fn sticky_claw_in_the_air_is_unaffected() {
    let air = LEG
        .replace("position = [0.0, 0.0]", "position = [0.0, 1.0]")
        .replace("position = [0.3, 0.3]", "position = [0.3, 1.3]")
        .replace("position = [0.6, 0.3]", "position = [0.6, 1.3]");
    let c = creature(&air);
    let mut gripping = Simulation::new(&c);
    let mut free = Simulation::new(&c);
    gripping.apply(Action::Claw {
        index: 0,
        command: ClawCommand::Grip,
    });
    // In the air, a sticky claw moves exactly like a released one...
    for _ in 0..100 {
        gripping.step();
        free.step();
        assert_eq!(gripping.positions(), free.positions());
    }
    assert!(gripping.claw_anchors()[0].is_none());
    // ...until it lands, where it anchors.
    for _ in 0..500 {
        gripping.step();
    }
    assert!(gripping.claw_anchors()[0].is_some());
}

#[test]
fn joint_limits_hold_against_a_muscle() {
    // Contracting the foot–hip spring folds the knee; the joint stops it at 60°.
    let c = creature(LEG);
    let mut sim = Simulation::new(&c);
    sim.apply(Action::Spring {
        index: 0,
        state: MuscleState::Contracted,
    });
    let joint = c.joints()[0];
    let mut worst: f64 = 0.0;
    for _ in 0..1500 {
        sim.step();
        worst = worst.max(sim.bend(joint.particles).abs());
    }
    let limit = joint.max_angle;
    // Without the limit the spring (natural length 0.33 m) would fold the knee
    // to about 130°. Relaxation is iterative, so a stiff muscle can press the
    // joint a little past its limit within a step: 2° is the stated tolerance.
    assert!(
        worst <= limit + 2f64.to_radians(),
        "bend reached {}°",
        worst.to_degrees()
    );
    assert!(
        worst >= limit - 2f64.to_radians(),
        "the muscle should reach the limit, reached {}°",
        worst.to_degrees()
    );
}

#[test]
fn claws_grip_walls() {
    // A single particle with a claw pressed against a vertical wall by
    // sideways gravity: gripping, it stays; with vertical gravity it would fall.
    let c = creature(
        r#"
        name = "gecko"
        [world]
        gravity = [0.0, -9.81]
        [[world.segment]]
        from = [1.0, 0.0]
        to = [1.0, 3.0]
        [[particle]]
        name = "toe"
        position = [0.995, 2.0]
        [[claw]]
        particle = "toe"
        "#,
    );
    let mut sim = Simulation::new(&c);
    sim.apply(Action::Claw {
        index: 0,
        command: ClawCommand::Grip,
    });
    for _ in 0..500 {
        sim.step();
    }
    assert_eq!(
        sim.positions()[0],
        Vec2::new(0.995, 2.0),
        "the claw holds on the wall"
    );
    sim.apply(Action::Claw {
        index: 0,
        command: ClawCommand::Release,
    });
    for _ in 0..500 {
        sim.step();
    }
    assert!(sim.positions()[0].y < 1.0, "released, it falls");
}

#[test]
fn segments_stop_particles_from_both_sides() {
    // A particle "falls" sideways into a two-sided wall from 20 m away (about
    // 20 m/s, 4 cm per step at impact), once from each side. It must stop on
    // the side it came from, resting against the wall, at every step.
    for (start, gravity) in [(-20.0, 9.81), (20.0, -9.81)] {
        let c = creature(&format!(
            r#"
            name = "pebble"
            [world]
            gravity = [{gravity}, 0.0]
            ground = -100.0
            [[world.segment]]
            from = [0.0, -1.0]
            to = [0.0, 1.0]
            [[particle]]
            name = "p"
            position = [{start}, 0.0]
            "#
        ));
        let mut sim = Simulation::new(&c);
        for _ in 0..2000 {
            sim.step();
            let x = sim.positions()[0].x;
            assert!(
                x * start >= 0.0,
                "crossed the wall: x = {x} coming from {start}"
            );
        }
        assert!(sim.positions()[0].x.abs() < 1e-9, "rests against the wall");
    }
}

#[test]
fn a_stiff_spring_blows_up_and_is_reported_unstable() {
    let c = creature(include_str!("../../../tests/fixtures/bomb.toml"));
    let program = sinew_core::Program::new(vec![2], true);
    let report = sinew_core::play(&c, &program, 2.0);
    assert!(report.unstable, "ω·dt ≈ 2800 must blow up");
    assert!(report.unstable_at.is_some_and(f64::is_finite));
    assert!(report.displacement.is_finite() && report.max_height.is_finite());
    assert!(report.steps < 1000, "the run stops when it blows up");
}

/// A joint whose range is wider than 180° (here −150° to 150°, so its
/// half-range has a negative cosine): a bend of 120° is inside it and left
/// alone, and a torsion spring pushing the bend towards 180° is stopped at
/// 150°.
#[test]
fn a_joint_wider_than_a_half_turn_allows_its_whole_range() {
    let limb = |torsion: &str| {
        creature(&format!(
            r#"
            name = "wide"
            [world]
            gravity = [0.0, 0.0]
            ground = -1000.0
            contraction_time = 0.0
            [[particle]]
            name = "a"
            position = [0.0, 0.0]
            [[particle]]
            name = "b"
            position = [1.0, 0.0]
            [[particle]]
            name = "c"
            position = [0.5, 0.8660254037844386]
            [[bone]]
            between = ["a", "b"]
            [[bone]]
            between = ["b", "c"]
            [[joint]]
            particles = ["a", "b", "c"]
            min_angle = -150.0
            max_angle = 150.0
            {torsion}
            "#
        ))
    };
    // At rest inside the range: the bend stays (the bones' relaxation moves
    // the particles by a rounding step, 1e-16 m, and nothing else does).
    let still = limb("");
    let mut sim = Simulation::new(&still);
    for _ in 0..100 {
        sim.step();
        let bend = sim.bend([0, 1, 2]).to_degrees();
        assert!((bend - 120.0).abs() < 1e-9, "the bend moved to {bend}°");
    }

    // Pushed towards 180°: stopped at the 150° limit (the 2° tolerance of
    // `joint_limits_hold_against_a_muscle`).
    let pushed = limb(
        "[[torsion_spring]]\nparticles = [\"a\", \"b\", \"c\"]\nstiffness = 20.0\nstretched_angle = 180.0\n",
    );
    let mut sim = Simulation::new(&pushed);
    sim.apply(Action::TorsionSpring {
        index: 0,
        state: MuscleState::Stretched,
    });
    let mut largest: f64 = 0.0;
    for _ in 0..1000 {
        sim.step();
        largest = largest.max(sim.bend([0, 1, 2]).to_degrees());
    }
    assert!(
        (148.0..=152.0).contains(&largest),
        "the bend reached {largest}°"
    );
}

/// A muscle's natural length moves at the documented rate: a spring of rest
/// length 1 m contracted to 0.5 with `contraction_time = 0.1` s moves
/// `0.5 m / 0.1 s`, 0.01 m a step of 2 ms, and lands on 0.5 m after 50
/// steps. One whose contracted length equals its rest length takes its rate
/// from the stretch instead (1 m to 2 m: 0.02 m a step).
#[test]
fn a_muscle_moves_at_its_documented_rate() {
    let pair = |spring: &str| {
        creature(&format!(
            r#"
            name = "pair"
            [world]
            gravity = [0.0, 0.0]
            ground = -1000.0
            contraction_time = 0.1
            [[particle]]
            name = "a"
            position = [0.0, 0.0]
            mass = 1000.0
            [[particle]]
            name = "b"
            position = [1.0, 0.0]
            mass = 1000.0
            [[spring]]
            between = ["a", "b"]
            stiffness = 1.0
            {spring}
            "#
        ))
    };
    let mut sim = Simulation::new(&pair("contracted = 0.5"));
    sim.apply(Action::Spring {
        index: 0,
        state: MuscleState::Contracted,
    });
    for k in 1..=60 {
        sim.step();
        let expected = f64::max(0.5, 1.0 - 0.01 * f64::from(k));
        let natural = sim.spring_natural_lengths()[0];
        assert!(
            (natural - expected).abs() < 1e-12,
            "step {k}: {natural} m, expected {expected} m"
        );
    }
    assert_eq!(sim.spring_natural_lengths()[0], 0.5, "lands exactly");

    let mut sim = Simulation::new(&pair("contracted = 1.0\nstretched = 2.0"));
    sim.apply(Action::Spring {
        index: 0,
        state: MuscleState::Stretched,
    });
    for k in 1..=10 {
        sim.step();
        let expected = 1.0 + 0.02 * f64::from(k);
        let natural = sim.spring_natural_lengths()[0];
        assert!(
            (natural - expected).abs() < 1e-12,
            "step {k}: {natural} m, expected {expected} m"
        );
    }
}

/// Segments are two-sided: a particle that starts below one is held below
/// it. Gravity points up; particle `a` starts between two horizontal
/// segments (below the upper, above the lower) and `b` below both, so each
/// side of each segment holds a particle from the first step.
#[test]
fn a_segment_holds_a_particle_on_either_side() {
    let c = creature(
        r#"
        name = "rising"
        [world]
        gravity = [0.0, 9.81]
        ground = -1000.0
        [[world.segment]]
        from = [-1.0, 1.0]
        to = [1.0, 1.0]
        [[world.segment]]
        from = [-1.0, -1.0]
        to = [1.0, -1.0]
        [[particle]]
        name = "a"
        position = [0.0, 0.5]
        [[particle]]
        name = "b"
        position = [0.5, -1.5]
        "#,
    );
    let mut sim = Simulation::new(&c);
    for n in 0..1000 {
        sim.step();
        let [a, b] = [sim.positions()[0], sim.positions()[1]];
        assert!(
            a.y <= 1.0,
            "step {n}: a went through the upper segment to {a:?}"
        );
        assert!(
            b.y <= -1.0,
            "step {n}: b went through the lower segment to {b:?}"
        );
    }
    let [a, b] = [sim.positions()[0], sim.positions()[1]];
    assert!(
        a.y > 0.99 && b.y > -1.01,
        "both rose to a segment: {a:?}, {b:?}"
    );
}

/// The read-only views of the state that front ends (Python, the C library,
/// the web app) show: the clock, the pose before the last step, each
/// muscle's commanded state and natural angle.
#[test]
fn the_state_views_report_the_state() {
    let c = creature(
        r#"
        name = "arm"
        [world]
        contraction_time = 0.0
        [[particle]]
        name = "a"
        position = [0.0, 1.0]
        [[particle]]
        name = "b"
        position = [1.0, 1.0]
        [[particle]]
        name = "c"
        position = [1.0, 2.0]
        [[bone]]
        between = ["a", "b"]
        [[bone]]
        between = ["b", "c"]
        [[torsion_spring]]
        particles = ["a", "b", "c"]
        stiffness = 1.0
        "#,
    );
    let mut sim = Simulation::new(&c);
    assert_eq!(sim.time(), 0.0);
    assert_eq!(sim.previous_positions(), sim.positions());
    assert_eq!(sim.torsion_states(), &[MuscleState::Relaxed]);
    let rest = sim.bend([0, 1, 2]);
    assert!((rest.to_degrees() - 90.0).abs() < 1e-9);
    assert_eq!(sim.torsion_natural_angles(), &[rest]);
    sim.apply(Action::TorsionSpring {
        index: 0,
        state: MuscleState::Stretched,
    });
    assert_eq!(sim.torsion_states(), &[MuscleState::Stretched]);
    for k in 1..=7u32 {
        let before = sim.positions().to_vec();
        sim.step();
        assert_eq!(sim.previous_positions(), &before[..], "step {k}");
        assert_ne!(sim.positions(), &before[..], "step {k}: it falls");
        assert!((sim.time() - f64::from(k) / 500.0).abs() < 1e-15);
    }
    // Stretched: rest + 45° (contraction time 0, so there at once).
    let natural = sim.torsion_natural_angles()[0];
    assert!((natural - (rest + PI / 4.0)).abs() < 1e-12, "{natural}");
}

/// Mechanical energy is `Σ ½·m·|v|² + m·g·(y − ground)`, with the velocities
/// the simulation reports; here for two unequal masses falling towards a
/// floor at −0.5 m. (Masses of 2 and 0.25 kg: with 2 and 0.5, `½·m` and
/// `½ / m` would give the same sum for two bodies falling at one speed.)
#[test]
fn mechanical_energy_is_kinetic_plus_potential_above_the_floor() {
    let c = creature(
        r#"
        name = "pair"
        [world]
        ground = -0.5
        [[particle]]
        name = "a"
        position = [0.0, 3.0]
        mass = 2.0
        [[particle]]
        name = "b"
        position = [1.0, 2.0]
        mass = 0.25
        "#,
    );
    let mut sim = Simulation::new(&c);
    let by_hand = |sim: &Simulation| -> f64 {
        let masses = [2.0, 0.25];
        sim.positions()
            .iter()
            .zip(sim.velocities())
            .zip(masses)
            .map(|((p, v), m)| 0.5 * m * v.length_squared() + m * 9.81 * (p.y + 0.5))
            .sum()
    };
    assert!((sim.mechanical_energy() - (2.0 * 9.81 * 3.5 + 0.25 * 9.81 * 2.5)).abs() < 1e-12);
    for _ in 0..200 {
        sim.step();
        let e = sim.mechanical_energy();
        assert!((e - by_hand(&sim)).abs() < 1e-9 * e, "{e} J");
    }
    assert!(sim.velocities().all(|v| v.y < -1.0), "both are falling");
}

/// A claw grips only within `grip_distance` of the ground wherever the
/// ground is: above a floor lowered to −1 m it stays free until it lands,
/// and `claws_sticky` reports what it was told.
#[test]
fn a_claw_over_a_lowered_floor_grips_only_when_it_lands() {
    let c = creature(
        r#"
        name = "claw"
        [world]
        ground = -1.0
        [[particle]]
        name = "p"
        position = [0.0, 0.0]
        [[claw]]
        particle = "p"
        "#,
    );
    let mut sim = Simulation::new(&c);
    assert_eq!(sim.claws_sticky(), &[false]);
    sim.apply(Action::Claw {
        index: 0,
        command: ClawCommand::Grip,
    });
    assert_eq!(sim.claws_sticky(), &[true]);
    assert!(sim.claw_anchors()[0].is_none(), "1 m above the floor");
    let mut landed = None;
    for n in 0..500 {
        sim.step();
        match sim.claw_anchors()[0] {
            None => assert!(
                sim.positions()[0].y > -0.99,
                "step {n}: free near the floor"
            ),
            Some(at) => {
                landed.get_or_insert(n);
                assert!(
                    at.y < -0.99,
                    "step {n}: anchored at {at:?}, above the floor"
                );
            }
        }
    }
    assert!(landed.is_some(), "it lands within a second");
    sim.apply(Action::Claw {
        index: 0,
        command: ClawCommand::Release,
    });
    assert_eq!(sim.claws_sticky(), &[false]);
}

/// Steps `c` for 2 s, checking that it never turns unstable or non-finite
/// and that its first two particles land on the same point.
fn land_first_two_together(c: &Creature) -> Simulation {
    let mut sim = Simulation::new(c);
    let mut met = false;
    for _ in 0..1000 {
        sim.step();
        met |= sim.positions()[0] == sim.positions()[1];
        assert!(!sim.is_unstable());
        assert!(
            sim.positions()
                .iter()
                .all(|p| p.x.is_finite() && p.y.is_finite())
        );
    }
    assert!(met, "the first two particles land on the same point");
    sim
}

/// Two particles on one vertical line, joined by a weak spring, fall onto
/// the floor and land on the same point: a spring of zero length has no
/// direction to push along, so it exerts nothing, and nothing turns NaN.
#[test]
fn a_spring_whose_ends_meet_pushes_nothing_and_stays_finite() {
    let c = creature(
        r#"
        name = "stack"
        [world]
        friction = 1.0
        [[particle]]
        name = "a"
        position = [0.0, 0.5]
        [[particle]]
        name = "b"
        position = [0.0, 0.6]
        [[spring]]
        between = ["a", "b"]
        stiffness = 0.001
        "#,
    );
    let sim = land_first_two_together(&c);
    assert_eq!(sim.spring_forces(), &[0.0]);
}

/// Particles that pass round the end of a segment change sides there, and
/// the segment then holds them on their new side. Each of two particles
/// falls down and to the left past the right end of its own short
/// horizontal segment (1 m wide at 1 m height), then slides under it along
/// the floor: it must never be lifted back through to the top. They start
/// at different heights, so `a` is under its segment while `b` is still
/// above both lines: each particle's sides are its own.
#[test]
fn a_particle_that_passes_a_segment_end_is_held_on_its_new_side() {
    let c = creature(
        r#"
        name = "two"
        [world]
        gravity = [-4.0, -9.81]
        friction = 0.0
        [[world.segment]]
        from = [0.0, 1.0]
        to = [1.0, 1.0]
        [[world.segment]]
        from = [4.0, 1.0]
        to = [5.0, 1.0]
        [[particle]]
        name = "a"
        position = [1.5, 1.3]
        [[particle]]
        name = "b"
        position = [7.5, 3.0]
        "#,
    );
    let mut sim = Simulation::new(&c);
    let mut under = [0; 2];
    for n in 0..1000 {
        sim.step();
        for (k, (p, left)) in sim.positions().iter().zip([0.0, 4.0]).enumerate() {
            if (left..=left + 1.0).contains(&p.x) {
                assert!(
                    p.y < 1.0,
                    "step {n}: particle {k} is above its segment at {p:?}"
                );
                under[k] += 1;
            }
        }
    }
    assert!(
        under.iter().all(|&n| n > 10),
        "both passed under: {under:?}"
    );
}

/// The stability check's speed limit: a particle in free fall under
/// 1,000 m/s², stepped at 400 Hz, moves `(k − ½)·g·dt² = (k − ½)·0.00625`
/// m in step k (the exact start), so it passes `MAX_SPEED` (1,000 m/s, 2.5 m
/// a step) in step 401, and is marked unstable in exactly that step, the
/// first that moved more than 2.5 m. (A limit of 1 or 2 m a step would not
/// tell `limit · limit` from `limit / limit` or `limit + limit`.)
#[test]
fn a_body_is_unstable_from_the_first_step_faster_than_the_speed_limit() {
    let c = creature(
        r#"
        name = "meteor"
        [world]
        gravity = [0.0, -1000.0]
        ground = -1000000.0
        [simulation]
        physics_hz = 400
        [[particle]]
        name = "p"
        position = [0.0, 0.0]
        "#,
    );
    let mut sim = Simulation::new(&c);
    let limit = sinew_core::physics::MAX_SPEED * sim.dt();
    assert!((limit - 2.5).abs() < 1e-12, "{limit}");
    let mut fastest_stable: f64 = 0.0;
    for _ in 0..2000 {
        sim.step();
        let moved = (sim.positions()[0] - sim.previous_positions()[0]).length();
        if sim.is_unstable() {
            assert!(moved > limit, "unstable after a step of {moved} m");
            assert!(fastest_stable <= limit && fastest_stable > 0.99 * limit);
            assert_eq!(sim.steps(), 401);
            return;
        }
        fastest_stable = fastest_stable.max(moved);
    }
    panic!("never unstable; fastest step {fastest_stable} m");
}

/// A torsion spring one of whose arms collapses to nothing (its two
/// particles land on the same point) has no bend to act on: it exerts
/// nothing, and nothing turns NaN. Two springs, listed `[a, b, c]` and
/// `[c, b, a]`, so the collapsed arm is the first of one and the second of
/// the other.
#[test]
fn a_torsion_spring_whose_arm_collapses_stays_finite() {
    let c = creature(
        r#"
        name = "fold"
        [world]
        friction = 1.0
        [[particle]]
        name = "a"
        position = [0.0, 0.5]
        [[particle]]
        name = "b"
        position = [0.0, 0.6]
        [[particle]]
        name = "c"
        position = [0.3, 0.6]
        [[torsion_spring]]
        particles = ["a", "b", "c"]
        stiffness = 0.01
        [[torsion_spring]]
        particles = ["c", "b", "a"]
        stiffness = 0.01
        "#,
    );
    land_first_two_together(&c);
}

/// A joint outside its limits whose three particles are all held by claws
/// cannot be corrected (nothing can move): it is left as it is, and nothing
/// turns NaN.
#[test]
fn a_joint_that_nothing_can_move_is_left_alone() {
    let c = creature(
        r#"
        name = "pinned"
        [[particle]]
        name = "a"
        position = [0.0, 0.0]
        [[particle]]
        name = "b"
        position = [0.3, 0.0]
        [[particle]]
        name = "c"
        position = [0.6, 0.0]
        [[joint]]
        particles = ["a", "b", "c"]
        min_angle = 10.0
        max_angle = 20.0
        [[claw]]
        particle = "a"
        [[claw]]
        particle = "b"
        [[claw]]
        particle = "c"
        "#,
    );
    let mut sim = Simulation::new(&c);
    for index in 0..3 {
        sim.apply(Action::Claw {
            index,
            command: ClawCommand::Grip,
        });
    }
    assert!(
        sim.claw_anchors().iter().all(Option::is_some),
        "all three on the floor"
    );
    let start = sim.positions().to_vec();
    for _ in 0..100 {
        sim.step();
        assert!(!sim.is_unstable());
        assert_eq!(sim.positions(), &start[..]);
    }
}

/// A particle that starts exactly on a segment's line counts as on its left
/// (counter-clockwise normal) side (`docs/physics.md`): on a segment drawn
/// left to right, whose left is up, it stands on top and is held there.
#[test]
fn a_particle_starting_on_a_segment_stands_on_its_left_side() {
    let c = creature(
        r#"
        name = "perch"
        [[world.segment]]
        from = [-1.0, 1.0]
        to = [1.0, 1.0]
        [[particle]]
        name = "p"
        position = [0.0, 1.0]
        "#,
    );
    let mut sim = Simulation::new(&c);
    for n in 0..500 {
        sim.step();
        let y = sim.positions()[0].y;
        assert!((y - 1.0).abs() < 1e-12, "step {n}: at {y} m");
    }
    assert!(sim.touches_a_surface());
}
