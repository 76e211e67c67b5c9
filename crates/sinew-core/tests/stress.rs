//! Numeric stress: creatures at the edges of every documented range (stiffness, masses over six
//! orders of magnitude, tiny bones, hundreds of particles, gravity off and huge) and programs of
//! extreme lengths. Whatever happens, nothing panics, nothing reports NaN or infinity unless the
//! run is flagged unstable, an unstable run scores the worst fitness for every task, and the
//! vector lanes that evolution uses agree with the scalar step bit for bit.

use std::fmt::Write;

use sinew_core::{
    Creature, Evaluator, Playback, Program, RunReport, TaskKind, UNSTABLE_FITNESS,
    steps_for_seconds,
};

/// A chain of `n` particles `step` m apart at height `height`, with masses from `masses`,
/// bones between every other pair, a spring across each pair of links, and `gravity`.
fn chain(
    n: usize,
    step: f64,
    height: f64,
    masses: &dyn Fn(usize) -> f64,
    stiffness: f64,
    gravity: f64,
) -> String {
    let mut t = format!("name = \"stress\"\n[world]\ngravity = [0.0, {gravity:?}]\n");
    for i in 0..n {
        let _ = write!(
            t,
            "\n[[particle]]\nname = \"p{i}\"\nposition = [{:?}, {height:?}]\nmass = {:?}\n",
            i as f64 * step,
            masses(i)
        );
    }
    for i in 0..n.saturating_sub(1) {
        if i % 2 == 0 {
            let _ = write!(t, "\n[[bone]]\nbetween = [\"p{i}\", \"p{}\"]\n", i + 1);
        } else {
            let _ = write!(
                t,
                "\n[[spring]]\nbetween = [\"p{i}\", \"p{}\"]\nstiffness = {stiffness:?}\n",
                i + 1
            );
        }
    }
    for i in 0..n.saturating_sub(2) {
        if i % 3 == 0 {
            let _ = write!(
                t,
                "\n[[spring]]\nbetween = [\"p{i}\", \"p{}\"]\nstiffness = {stiffness:?}\n",
                i + 2
            );
        }
    }
    t
}

/// A report is finite throughout unless flagged unstable.
fn assert_sane(what: &str, r: &RunReport) {
    if r.unstable {
        assert!(r.unstable_at.is_some(), "{what}: unstable without a time");
        return;
    }
    let m = &r.motion;
    for (name, v) in [
        ("displacement", r.displacement),
        ("max_height", r.max_height),
        ("height_gain", r.height_gain),
        ("max_tilt_deg", m.max_tilt_deg),
        ("turns", m.turns),
        ("airborne_share", m.airborne_share),
        ("speed", m.speed),
        ("muscle_work", m.muscle_work),
        ("com x", r.final_center_of_mass.x),
        ("com y", r.final_center_of_mass.y),
    ] {
        assert!(
            v.is_finite(),
            "{what}: {name} = {v} in a run not flagged unstable"
        );
    }
    for v in [
        m.froude,
        m.cost_of_transport,
        m.muscle_work_per_weight,
        m.peak_muscle_force,
    ]
    .into_iter()
    .flatten()
    {
        assert!(
            v.is_finite(),
            "{what}: a measure is {v} in a run not flagged unstable"
        );
    }
}

/// Plays `programs` on the creature for `seconds` with every task, alone (scalar) and side by
/// side (lanes), and checks every promise. Returns how many runs were unstable.
fn stress(what: &str, text: &str, programs: &[Vec<u32>], seconds: f64) -> usize {
    let creature = Creature::from_toml(text).unwrap_or_else(|e| panic!("{what}: {e}"));
    let mut unstable = 0;
    for kind in [TaskKind::Walk, TaskKind::Jump, TaskKind::Climb] {
        let task = kind.build(Some(seconds));
        let mut evaluator = Evaluator::new(&creature);
        let mut batch = Vec::new();
        evaluator.evaluate_batch(programs, task.as_ref(), &mut batch);
        for (program, lanes) in programs.iter().zip(&batch) {
            let mut alone = Playback::new(&creature, &Program::new(program.clone(), task.looped()));
            let steps = steps_for_seconds(seconds, creature.simulation().physics_hz);
            alone.set_tilt_gate(task.tilt_gate());
            alone.set_closure_end(task.reads_closure().then_some(steps));
            alone.run_steps(steps);
            let report = alone.report();
            assert_sane(what, &report);
            assert_eq!(
                report.state_hash, lanes.report.state_hash,
                "{what}: the lanes and the scalar step differ ({kind:?})"
            );
            let fitness = task.fitness(&report);
            assert!(!fitness.is_nan(), "{what}: {kind:?} scored NaN");
            assert_eq!(
                fitness.to_bits(),
                lanes.fitness.to_bits(),
                "{what}: {kind:?}"
            );
            if report.unstable {
                assert_eq!(
                    fitness, UNSTABLE_FITNESS,
                    "{what}: an unstable run must score worst"
                );
                unstable += 1;
            }
        }
    }
    unstable
}

/// A few programs: contract everything, alternate, and a pseudo-random one of `len` op-codes.
fn programs(opcodes: u32, len: usize) -> Vec<Vec<u32>> {
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut random = Vec::with_capacity(len);
    for _ in 0..len {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        random.push(u32::try_from(x % u64::from(opcodes + 3)).unwrap_or(0));
    }
    vec![
        (0..opcodes).step_by(3).collect(),
        (0..opcodes).flat_map(|o| [o, o + 2 - (o % 3)]).collect(),
        random,
    ]
}

#[test]
fn masses_over_six_orders_of_magnitude() {
    // 1 g to 1 t along one chain, at soft, usual and very stiff springs.
    let masses = |i: usize| 10f64.powf(-3.0 + 6.0 * i as f64 / 6.0);
    for stiffness in [1e-3, 500.0, 1e6] {
        let text = chain(7, 0.1, 0.3, &masses, stiffness, -9.81);
        let n = Creature::from_toml(&text).expect("valid").opcode_count();
        let unstable = stress(
            &format!("masses, k = {stiffness}"),
            &text,
            &programs(n, 200),
            2.0,
        );
        eprintln!("masses 1 g..1 t, k = {stiffness} N/m: {unstable} of 9 runs unstable");
    }
}

#[test]
fn tiny_bones_and_extreme_stiffness() {
    let unit = |_| 1.0;
    // Links of 0.1 mm.
    let tiny = chain(6, 1e-4, 0.01, &unit, 2000.0, -9.81);
    let n = Creature::from_toml(&tiny).expect("valid").opcode_count();
    let unstable = stress("tiny bones", &tiny, &programs(n, 100), 1.0);
    eprintln!("0.1 mm links: {unstable} of 9 runs unstable");
    // A spring far too stiff for its step must be caught as unstable, never reported as NaN.
    let stiff = chain(
        4,
        0.1,
        0.3,
        &|i| if i == 0 { 1e-3 } else { 1e3 },
        1e12,
        -9.81,
    );
    let n = Creature::from_toml(&stiff).expect("valid").opcode_count();
    let unstable = stress("k = 1e12", &stiff, &programs(n, 50), 1.0);
    assert!(unstable > 0, "a spring of 1e12 N/m on 1 g should blow up");
}

#[test]
fn hundreds_of_particles() {
    let text = chain(
        300,
        0.02,
        0.2,
        &|i| 0.1 + (i % 5) as f64 * 0.2,
        800.0,
        -9.81,
    );
    let creature = Creature::from_toml(&text).expect("valid");
    assert_eq!(creature.particles().len(), 300);
    let n = creature.opcode_count();
    let unstable = stress("300 particles", &text, &programs(n, 300), 0.5);
    assert_eq!(unstable, 0, "a soft 300-particle chain stays stable");
}

#[test]
fn gravity_off_and_huge() {
    let unit = |_| 1.0;
    for gravity in [0.0, -1e4, 1e3] {
        let text = chain(8, 0.1, 0.3, &unit, 2000.0, gravity);
        let n = Creature::from_toml(&text).expect("valid").opcode_count();
        let unstable = stress(&format!("gravity {gravity}"), &text, &programs(n, 100), 1.0);
        eprintln!("gravity {gravity} m/s²: {unstable} of 9 runs unstable");
    }
}

#[test]
fn programs_of_extreme_lengths() {
    let text = include_str!("../../../examples/creatures/quadruped.toml");
    let n = Creature::from_toml(text).expect("valid").opcode_count();
    let long: Vec<u32> = (0..100_000u32)
        .map(|i| i.wrapping_mul(2_654_435_761) % (n + 5))
        .collect();
    // Nothing at all, one op-code, op-codes far beyond the table, and 100,000 of them.
    let cases = vec![
        Vec::new(),
        vec![0],
        vec![u32::MAX, u32::MAX - 1, n, n + 1],
        long,
    ];
    let unstable = stress("extreme programs", text, &cases, 3.0);
    assert_eq!(unstable, 0, "the quadruped is stable whatever it is told");
}
