//! Repertoire runs: cells filled by walks of different speeds, the same archive at any thread count, and clear refusals.

use std::path::PathBuf;

use sinew_core::{Creature, Limit, TaskKind, evaluate};
use sinew_evolve::{
    Descriptor, EvolveError, EvolveSettings, Grid, Repertoire, TerrainSpec, thread_pool,
};

fn example(name: &str) -> Creature {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/creatures")
        .join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Creature::from_toml(&text).expect("a valid example")
}

fn small_settings() -> EvolveSettings {
    let mut s = EvolveSettings {
        seed: 7,
        ..EvolveSettings::default()
    };
    s.ga.population_size = 40;
    s.ga.termination.generations = Some(10);
    s
}

fn played(
    creature: &Creature,
    settings: &EvolveSettings,
    grid: &Grid,
    threads: usize,
) -> Repertoire {
    let mut r = Repertoire::new(creature, settings, grid).expect("a valid repertoire");
    let pool = thread_pool(threads).expect("threads");
    while !r.is_finished() {
        r.step(&pool).expect("a generation");
    }
    r
}

#[test]
fn a_repertoire_fills_cells_of_different_speeds_with_walks_that_score_as_stored() {
    let creature = example("quadruped");
    let settings = small_settings();
    let r = played(&creature, &settings, &Grid::default(), 2);
    assert_eq!(r.history().len(), 10);
    let last = r.history().last().expect("history");
    assert_eq!(
        last.evaluations,
        10 * 40,
        "every program of every generation is played"
    );
    assert!(last.filled >= 2, "more than one speed: {last:?}");
    assert_eq!(last.filled, r.archive().filled_count());
    // Coverage and filled cells only grow.
    for pair in r.history().windows(2) {
        assert!(pair[1].filled >= pair[0].filled, "{pair:?}");
        assert!(pair[1].qd_score >= pair[0].qd_score, "{pair:?}");
    }
    let task = r.settings().build_task();
    let axis = &r.archive().axes()[0];
    let mut speeds = Vec::new();
    for (index, elite) in r.archive().filled() {
        // Each elite scores as stored, and sits in the cell its speed names.
        let e = evaluate(r.creature(), &elite.genome, task.as_ref());
        assert_eq!(e.fitness.to_bits(), elite.fitness.to_bits());
        assert!(elite.fitness > 0.0);
        let speed = Descriptor::Speed.value(&e);
        assert_eq!(speed.to_bits(), elite.descriptors[0].to_bits());
        assert_eq!(axis.cell(speed), Some(index));
        speeds.push(speed);
    }
    assert!(
        speeds.windows(2).all(|w| w[0] < w[1]),
        "cell order is speed order: {speeds:?}"
    );
    // Each program that filled a cell was counted once.
    let filled: usize = r.history().iter().map(|g| g.new_cells).sum();
    assert_eq!(filled, last.filled);
    assert!(
        r.history().iter().any(|g| g.improved > 0),
        "{:?}",
        r.history()
    );
    assert_eq!(r.settings().ga.population_size, 40);
    assert_eq!(r.grid(), &Grid::default());
    // The cells' replays: the scored playback again, and one of 20 s.
    let long = EvolveSettings {
        seconds: Some(sinew_evolve::PLAY_SECONDS),
        ..r.settings().clone()
    }
    .build_task();
    let cells = r.cells();
    assert_eq!(cells.len(), last.filled);
    for c in &cells {
        let scored = evaluate(r.creature(), &c.opcodes, task.as_ref());
        let closure = scored.report.closure.expect("a walk's loop closed");
        assert_eq!(c.pace, closure.advance / closure.span_seconds);
        assert!(c.pace > 0.0, "{c:?}");
        assert_eq!(c.motion, scored.report.motion);
        let played = evaluate(r.creature(), &c.opcodes, long.as_ref());
        assert_eq!(c.long_motion, played.report.motion);
        assert!(c.long_motion.persistence.is_some(), "{c:?}");
    }
}

#[test]
fn the_archive_is_the_same_at_any_thread_count() {
    let creature = example("quadruped");
    let settings = small_settings();
    let grid = Grid {
        style: Some(Descriptor::Height),
        ..Grid::default()
    };
    let one = played(&creature, &settings, &grid, 1);
    let two = played(&creature, &settings, &grid, 2);
    assert_eq!(one.archive(), two.archive());
    assert_eq!(one.history(), two.history());
    assert_eq!(one.archive().axes().len(), 2);
    assert_eq!(one.grid(), &grid);
    let height = &one.archive().axes()[1];
    assert_eq!(
        (height.name.as_str(), height.low, height.high, height.cells),
        ("height", 0.4, 1.2, 3)
    );
    assert!(one.archive().filled_count() >= 2, "{:?}", one.history());
    // Another seed is another run.
    let other = played(
        &creature,
        &EvolveSettings {
            seed: 8,
            ..settings
        },
        &grid,
        2,
    );
    assert_ne!(one.archive(), other.archive());
}

#[test]
fn the_speed_axis_ends_at_the_froude_limit_unless_given() {
    let creature = example("inchworm");
    let axes = |settings: &EvolveSettings, grid: &Grid| {
        Repertoire::new(&creature, settings, grid)
            .expect("valid")
            .archive()
            .axes()
            .to_vec()
    };
    let default = axes(&small_settings(), &Grid::default());
    assert_eq!(default.len(), 1);
    assert_eq!(default[0].name, "speed");
    assert_eq!((default[0].low, default[0].cells), (0.0, 10));
    assert_eq!(default[0].high, 0.5_f64.sqrt());
    let off = EvolveSettings {
        max_froude: Some(Limit::Off),
        ..small_settings()
    };
    assert_eq!(axes(&off, &Grid::default())[0].high, 1.0);
    let given = Grid {
        max_speed: Some(0.4),
        speed_cells: 4,
        ..Grid::default()
    };
    let a = &axes(&small_settings(), &given)[0];
    assert_eq!((a.high, a.cells), (0.4, 4));
    let airborne = Grid {
        style: Some(Descriptor::Airborne),
        style_cells: 5,
        ..Grid::default()
    };
    let a = &axes(&small_settings(), &airborne)[1];
    assert_eq!(
        (a.name.as_str(), a.low, a.high, a.cells),
        ("airborne", 0.0, 0.3, 5)
    );
}

#[test]
fn what_cannot_make_a_repertoire_is_refused_with_the_reason() {
    let creature = example("inchworm");
    let refused =
        |settings: EvolveSettings, grid: Grid| match Repertoire::new(&creature, &settings, &grid) {
            Err(EvolveError::Repertoire(m)) => m,
            other => panic!("expected a refusal, got {other:?}"),
        };
    let jump = EvolveSettings {
        task: TaskKind::Jump,
        ..small_settings()
    };
    assert!(refused(jump, Grid::default()).contains("walk"));
    let unsteady = EvolveSettings {
        steady: Some(false),
        ..small_settings()
    };
    assert!(refused(unsteady, Grid::default()).contains("--steady on"));
    let terrain = EvolveSettings {
        terrains: vec![TerrainSpec::flat()],
        ..small_settings()
    };
    assert!(refused(terrain, Grid::default()).contains("--terrain"));
    let mut target = small_settings();
    target.ga.termination.target_fitness = Some(1.0);
    assert!(refused(target, Grid::default()).contains("--target-fitness"));
    for (grid, word) in [
        (
            Grid {
                speed_cells: 0,
                ..Grid::default()
            },
            "speed_cells is 0",
        ),
        (
            Grid {
                speed_cells: 257,
                ..Grid::default()
            },
            "1 to 256",
        ),
        (
            Grid {
                max_speed: Some(0.0),
                ..Grid::default()
            },
            "max_speed",
        ),
        (
            Grid {
                max_speed: Some(f64::NAN),
                ..Grid::default()
            },
            "max_speed",
        ),
        (
            Grid {
                style: Some(Descriptor::Height),
                style_cells: 0,
                ..Grid::default()
            },
            "style_cells",
        ),
        (
            Grid {
                style: Some(Descriptor::Speed),
                ..Grid::default()
            },
            "cannot be speed",
        ),
    ] {
        let m = refused(small_settings(), grid);
        assert!(m.contains(word), "{m}");
    }
}

#[test]
fn descriptors_are_read_by_name_and_unknown_names_are_refused() {
    for d in Descriptor::ALL {
        assert_eq!(d.name().parse::<Descriptor>(), Ok(d));
    }
    let e = "speeed".parse::<Descriptor>().expect_err("unknown");
    assert!(e.contains("speed, height, airborne"), "{e}");
}
