//! End-to-end runs: thread-count invariance, interrupt and resume, instability, GA against random search.

use std::path::PathBuf;

use sinew_core::{Creature, TaskKind, evaluate};
use sinew_evolve::{
    Driver, EvolveError, EvolveSettings, GenerationReport, Observer, extend, resume, start,
};
use sinew_ga::{OpcodeSampler, random_genome};
use sinew_rng::SinewRng;
use sinew_store::{RunStatus, Store};

fn example(name: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/creatures")
        .join(format!("{name}.toml"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn small_settings(threads: usize) -> EvolveSettings {
    let mut s = EvolveSettings {
        seed: 42,
        threads,
        seconds: Some(2.0),
        ..EvolveSettings::default()
    };
    s.ga.population_size = 16;
    s.ga.termination.generations = Some(6);
    s
}

struct Quiet;
impl Observer for Quiet {
    fn generation(&mut self, _: &GenerationReport<'_>) {}
}

/// Asks to stop after `after` generations have been reported.
struct StopAfter {
    after: u32,
    seen: u32,
}
impl Observer for StopAfter {
    fn generation(&mut self, _: &GenerationReport<'_>) {
        self.seen += 1;
    }
    fn stop_requested(&self) -> bool {
        self.seen >= self.after
    }
}

fn store() -> (tempfile::TempDir, Store) {
    let dir = tempfile::tempdir().expect("temp dir");
    let store = Store::open(dir.path().join("runs.db")).expect("new store");
    (dir, store)
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let text = example("inchworm");
    let mut outcomes = Vec::new();
    for threads in [1, 2, 8] {
        let (_dir, mut store) = store();
        let o = start(&mut store, &text, &small_settings(threads), &mut Quiet).expect("runs");
        assert_eq!(o.status, RunStatus::Finished);
        outcomes.push(o);
    }
    for o in &outcomes[1..] {
        assert_eq!(o.best_program, outcomes[0].best_program);
        assert_eq!(o.best_fitness.to_bits(), outcomes[0].best_fitness.to_bits());
        let strip = |h: &[sinew_store::GenerationRecord]| {
            h.iter()
                .map(|g| {
                    (
                        g.stats.generation,
                        g.stats.best.to_bits(),
                        g.stats.mean.to_bits(),
                        g.stats.worst.to_bits(),
                        g.best_program_json.clone(),
                        g.distribution.clone(),
                    )
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(strip(&o.history), strip(&outcomes[0].history));
    }
    assert_eq!(outcomes[0].generations, 6);
    for o in &outcomes {
        assert_eq!(o.evaluations, outcomes[0].evaluations);
    }
    // The elites (2) are not scored again in generations 1 to 5.
    assert!(outcomes[0].evaluations <= 6 * 16 - 5 * 2);
}

/// Counts the programs it is given, and scores them on this machine.
struct Counting {
    local: sinew_evolve::LocalEvaluator,
    programs: u64,
}
impl sinew_evolve::PopulationEvaluator for Counting {
    fn evaluate(
        &mut self,
        grounds: &sinew_evolve::Grounds,
        task: &dyn sinew_core::Task,
        programs: &[Vec<u32>],
    ) -> Result<Vec<f64>, EvolveError> {
        self.programs += programs.len() as u64;
        self.local.evaluate(grounds, task, programs)
    }
}

/// A program scored in one generation and carried into the next (an
/// elite) is not played again, and the run is the one a caller gets who
/// plays every program of every generation through ask and tell.
#[test]
fn a_program_already_scored_is_not_played_again() {
    let text = example("inchworm");
    let settings = small_settings(2);
    let mut counting = Counting {
        local: sinew_evolve::LocalEvaluator::new(2).expect("threads"),
        programs: 0,
    };
    let (_dir, mut first) = store();
    let skipped = sinew_evolve::start_with(&mut first, &text, &settings, &mut Quiet, &mut counting)
        .expect("runs");
    assert_eq!(counting.programs, skipped.evaluations);
    assert!(skipped.evaluations < 6 * 16);

    let (_dir2, mut store2) = store();
    let mut driver = sinew_evolve::Driver::start(&mut store2, &text, &settings).expect("starts");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("pool");
    while !driver.is_finished() {
        let programs = driver.ask().expect("asks").to_vec();
        let known = driver.known_fitness();
        let unscored = driver.unscored();
        assert_eq!(unscored.len(), known.iter().filter(|k| k.is_none()).count());
        // One value short is refused by name, not filled in.
        let short = vec![0.0; unscored.len() - 1];
        assert!(matches!(
            driver.with_known(short),
            Err(EvolveError::Evaluator(_))
        ));
        let fitness = driver.grounds().evaluate(&pool, driver.task(), &programs);
        for (k, f) in known.iter().zip(&fitness) {
            if let Some(k) = k {
                assert_eq!(
                    k.to_bits(),
                    f.to_bits(),
                    "a known fitness is the program's own"
                );
            }
        }
        driver.tell(&fitness).expect("tells");
    }
    let every = driver.outcome().expect("outcome");
    assert_eq!(every.evaluations, skipped.evaluations);
    assert_eq!(every.best_program, skipped.best_program);
    for (a, b) in every.history.iter().zip(&skipped.history) {
        assert_eq!(
            (
                a.stats.best.to_bits(),
                a.stats.mean.to_bits(),
                a.stats.evaluations
            ),
            (
                b.stats.best.to_bits(),
                b.stats.mean.to_bits(),
                b.stats.evaluations
            )
        );
    }
}

#[test]
fn the_best_program_plays_back_to_the_reported_fitness() {
    let text = example("inchworm");
    let (_dir, mut store) = store();
    let settings = small_settings(2);
    let o = start(&mut store, &text, &settings, &mut Quiet).expect("runs");
    let creature = Creature::from_toml(&text).expect("valid");
    let task = settings.build_task();
    let replay = evaluate(&creature, &o.best_program.opcodes, task.as_ref());
    assert_eq!(replay.fitness.to_bits(), o.best_fitness.to_bits());
    assert!(o.best_program.looped, "walk programs loop");
}

#[test]
fn an_interrupted_run_resumes_to_the_identical_result() {
    let text = example("inchworm");
    let (_dir, mut store) = store();
    let uninterrupted = start(&mut store, &text, &small_settings(2), &mut Quiet).expect("runs");

    let mut stopper = StopAfter { after: 2, seen: 0 };
    let partial = start(&mut store, &text, &small_settings(2), &mut stopper).expect("runs");
    assert_eq!(partial.status, RunStatus::Interrupted);
    assert_eq!(partial.generations, 2);
    assert_eq!(
        store.run(partial.run_id).expect("stored").summary.status,
        RunStatus::Interrupted
    );

    // Resume with a different thread count: the result must not change.
    let resumed = resume(&mut store, partial.run_id, Some(1), &mut Quiet).expect("resumes");
    assert_eq!(resumed.status, RunStatus::Finished);
    assert_eq!(resumed.best_program, uninterrupted.best_program);
    assert_eq!(
        resumed.best_fitness.to_bits(),
        uninterrupted.best_fitness.to_bits()
    );
    assert_eq!(resumed.history.len(), uninterrupted.history.len());
    for (a, b) in resumed.history.iter().zip(&uninterrupted.history) {
        assert_eq!(
            (
                a.stats.generation,
                a.stats.best.to_bits(),
                a.stats.mean.to_bits()
            ),
            (
                b.stats.generation,
                b.stats.best.to_bits(),
                b.stats.mean.to_bits()
            )
        );
        assert_eq!(a.best_program_json, b.best_program_json);
        // The recorded populations too, bit for bit: recording them changes nothing.
        assert_eq!(a.distribution, b.distribution);
        assert!(a.distribution.is_some());
    }
    // A finished run cannot be resumed.
    assert!(matches!(
        resume(&mut store, partial.run_id, None, &mut Quiet),
        Err(EvolveError::NotResumable { .. })
    ));
}

/// The parts of a run an extension must reproduce bit for bit.
fn history_bits(o: &sinew_evolve::Outcome) -> Vec<(u32, u64, u64, u64, String)> {
    o.history
        .iter()
        .map(|g| {
            (
                g.stats.generation,
                g.stats.best.to_bits(),
                g.stats.mean.to_bits(),
                g.stats.evaluations,
                g.best_program_json.clone(),
            )
        })
        .collect()
}

#[test]
fn a_run_extended_finished_or_interrupted_is_the_longer_run() {
    let text = example("inchworm");
    let (_dir, mut store) = store();
    let mut longer = small_settings(2);
    longer.ga.termination.generations = Some(9);
    let whole = start(&mut store, &text, &longer, &mut Quiet).expect("runs");
    assert_eq!(whole.generations, 9);

    // Finished at 6, extended to 9: generation 5 is scored again, not counted.
    let short = start(&mut store, &text, &small_settings(2), &mut Quiet).expect("runs");
    assert_eq!(short.status, RunStatus::Finished);
    let extended = extend(&mut store, short.run_id, 9, Some(1), &mut Quiet).expect("extends");
    assert_eq!(extended.status, RunStatus::Finished);
    assert_eq!(history_bits(&extended), history_bits(&whole));
    assert_eq!(extended.best_program, whole.best_program);
    let stored = store.run(short.run_id).expect("stored");
    let settings = EvolveSettings::from_stored_json(&stored.settings_json).expect("readable");
    assert_eq!(settings.ga.termination.generations, Some(9));

    // Interrupted at 2 of 6, extended to 9: the same longer run.
    let mut stopper = StopAfter { after: 2, seen: 0 };
    let partial = start(&mut store, &text, &small_settings(2), &mut stopper).expect("runs");
    assert_eq!(partial.status, RunStatus::Interrupted);
    let extended = extend(&mut store, partial.run_id, 9, None, &mut Quiet).expect("extends");
    assert_eq!(history_bits(&extended), history_bits(&whole));

    // Not more than it has: refused, the run left as it was.
    let refused = extend(&mut store, partial.run_id, 9, None, &mut Quiet);
    assert!(
        matches!(&refused, Err(EvolveError::NotResumable { reason, .. }) if reason.contains("9 generations already")),
        "{refused:?}"
    );
    assert_eq!(
        store.run(partial.run_id).expect("stored").summary.status,
        RunStatus::Finished
    );
    // A driver of a run that is not being reopened refuses reopen().
    let (_d2, mut other) = self::store();
    let fresh = start(&mut other, &text, &small_settings(1), &mut Quiet).expect("runs");
    let mut driver = Driver::extend(&mut other, fresh.run_id, 7, None).expect("extends");
    assert!(driver.reopen_pending());
    let programs = driver.last_programs().to_vec();
    assert_eq!(programs.len(), 16);
    assert!(driver.reopen(&[0.0; 3]).is_err(), "wrong number of values");
    assert!(
        driver.reopen_pending(),
        "still pending after a refused reopen"
    );
}

#[test]
fn runs_with_a_gate_a_froude_limit_an_effort_term_or_a_speed_target_resume_bit_identically() {
    use sinew_core::Limit;
    let text = example("biped");
    /// A scoring setting to try: its name and how to set it.
    type Variant = (&'static str, fn(&mut EvolveSettings));
    let variants: [Variant; 7] = [
        ("gate 20", |s| s.max_tilt = Some(Limit::At(20.0))),
        ("gate 8", |s| s.max_tilt = Some(Limit::At(8.0))),
        ("froude 0.001", |s| s.max_froude = Some(Limit::At(0.001))),
        ("effort 2", |s| s.effort = Some(2.0)),
        ("flight counts", |s| s.count_flight = Some(true)),
        ("speed 0.002", |s| s.target_speed = Some(0.002)),
        ("steady off", |s| s.steady = Some(false)),
    ];
    let (_dir, mut store) = store();
    let plain = start(&mut store, &text, &small_settings(2), &mut Quiet).expect("runs");
    for (name, set) in variants {
        let mut settings = small_settings(2);
        set(&mut settings);
        let whole = start(&mut store, &text, &settings, &mut Quiet).expect("runs");
        // The setting is stored with the run, resolved, and it matters.
        let stored: EvolveSettings =
            serde_json::from_str(&store.run(whole.run_id).expect("stored").settings_json)
                .expect("settings JSON");
        assert_eq!(stored.scoring(), settings.scoring(), "{name}");
        assert_eq!(stored, settings.resolved(), "{name}");
        let bits = |o: &sinew_evolve::Outcome| -> Vec<u64> {
            o.history.iter().map(|g| g.stats.mean.to_bits()).collect()
        };
        // Some program of the run scores differently (the best need not).
        assert_ne!(bits(&whole), bits(&plain), "{name} changes the result");
        let mut stopper = StopAfter { after: 2, seen: 0 };
        let partial = start(&mut store, &text, &settings, &mut stopper).expect("runs");
        assert_eq!(partial.status, RunStatus::Interrupted);
        let resumed = resume(&mut store, partial.run_id, Some(1), &mut Quiet).expect("resumes");
        assert_eq!(resumed.best_program, whole.best_program, "{name}");
        assert_eq!(
            resumed.best_fitness.to_bits(),
            whole.best_fitness.to_bits(),
            "{name}"
        );
        assert_eq!(bits(&resumed), bits(&whole), "{name}");
    }
}

#[test]
fn a_creature_that_always_blows_up_is_reported_not_evolved() {
    let bomb = include_str!("../../../tests/fixtures/bomb.toml");
    let (_dir, mut store) = store();
    let mut settings = small_settings(1);
    // With no "nothing" op-codes every random program sets the spring's
    // state within its first few op-codes; either new natural length puts a
    // k = 1e9 N/m spring on 1 g masses out of balance, which blows up.
    settings.ga.nothing_ratio = 0.0;
    let result = start(&mut store, bomb, &settings, &mut Quiet);
    match result {
        Err(EvolveError::AllUnstable { generation }) => assert_eq!(generation, 0),
        other => panic!("expected AllUnstable, got {other:?}"),
    }
    let runs = store.list_runs().expect("listed");
    assert_eq!(runs[0].status, RunStatus::Interrupted);
}

#[test]
fn bad_settings_are_refused_before_anything_is_written() {
    let (_dir, mut store) = store();
    let mut s = small_settings(1);
    s.ga.crossover_rate = 1.5;
    assert!(matches!(
        start(&mut store, &example("inchworm"), &s, &mut Quiet),
        Err(EvolveError::Settings(_))
    ));
    assert!(matches!(
        start(&mut store, "name = 3", &small_settings(1), &mut Quiet),
        Err(EvolveError::Creature(_))
    ));
    assert!(store.list_runs().expect("listed").is_empty());
}

/// Best of `n` random programs drawn like the GA's initial population.
fn random_search_best(text: &str, settings: &EvolveSettings, n: usize) -> f64 {
    let creature = Creature::from_toml(text).expect("valid");
    let sampler = OpcodeSampler::new(creature.opcode_count(), settings.ga.nothing_ratio)
        .expect("valid ratio");
    let task = settings.build_task();
    let mut rng = SinewRng::from_seed(settings.seed ^ 0x5eed);
    let (shortest, longest) = settings.resolved_ga().resolved_initial_lengths();
    (0..n)
        .map(|_| {
            let genome: Vec<u32> = random_genome(shortest, longest, &sampler, &mut rng);
            evaluate(&creature, &genome, task.as_ref()).fitness
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn the_ga_beats_random_search_at_equal_evaluations() {
    // The default budget: the steady walk's landscape is flat for short
    // runs (most random programs keep no pace), so a smaller one proves little.
    // Judged by the median over seeds 1 to 3, as docs/evolution.md judges
    // defaults: one seed is one draw. Random search draws once per body, as
    // many programs as the longest of the three runs scored.
    for (name, task) in [("inchworm", TaskKind::Walk), ("biped", TaskKind::Walk)] {
        let text = example(name);
        let (mut ga, mut evaluations) = (Vec::new(), 0);
        for seed in 1..=3 {
            let settings = EvolveSettings {
                task,
                seed,
                threads: 2,
                ..EvolveSettings::default()
            };
            let (_dir, mut store) = store();
            let run = start(&mut store, &text, &settings, &mut Quiet).expect("runs");
            ga.push(run.best_fitness);
            evaluations = evaluations.max(run.evaluations);
        }
        let settings = EvolveSettings {
            task,
            ..EvolveSettings::default()
        };
        let random = random_search_best(
            &text,
            &settings,
            usize::try_from(evaluations).expect("fits"),
        );
        ga.sort_by(f64::total_cmp);
        let ga = ga[1];
        assert!(
            ga > random,
            "{name}: the GA's median best {ga} should beat random search's {random} at {evaluations} evaluations"
        );
    }
}

#[test]
fn runs_on_several_terrains_are_stored_scored_by_their_rule_and_resume_bit_identically() {
    use sinew_evolve::{Grounds, TerrainScore, TerrainSpec};
    let text = format!("{}\n[senses]\n", example("quadruped"));
    let rough = TerrainSpec {
        name: "rough".to_owned(),
        toml: "[[terrain]]\nkind = \"rough\"\nat = 0.7\nlength = 5.0\namplitude = 0.03\nspacing = 0.1\nseed = 3\n"
            .to_owned(),
    };
    let stairs = TerrainSpec {
        name: "stairs".to_owned(),
        toml: "[[terrain]]\nkind = \"stairs\"\nat = 0.7\nstep_height = 0.02\nstep_depth = 0.2\ncount = 10\n"
            .to_owned(),
    };
    let (_dir, mut store) = store();
    let own = start(&mut store, &text, &small_settings(2), &mut Quiet).expect("runs");
    for score in [TerrainScore::Mean, TerrainScore::Min] {
        let mut settings = small_settings(2);
        settings.terrains = vec![TerrainSpec::flat(), rough.clone(), stairs.clone()];
        settings.terrain_score = score;
        let whole = start(&mut store, &text, &settings, &mut Quiet).expect("runs");
        let stored: EvolveSettings =
            serde_json::from_str(&store.run(whole.run_id).expect("stored").settings_json)
                .expect("settings JSON");
        assert_eq!(
            stored.terrains, settings.terrains,
            "the terrains' text is stored"
        );
        assert_eq!(stored.terrain_score, score);
        assert_ne!(whole.best_fitness.to_bits(), own.best_fitness.to_bits());
        // The best fitness is the rule applied to the best program's fitness on each ground.
        let creature = Creature::from_toml(&text).expect("valid");
        let grounds = Grounds::new(&creature, &settings).expect("valid grounds");
        let task = settings.build_task();
        let each: Vec<f64> = grounds
            .creatures()
            .iter()
            .map(|c| evaluate(c, &whole.best_program.opcodes, task.as_ref()).fitness)
            .collect();
        let expected = match score {
            TerrainScore::Mean => each.iter().sum::<f64>() / 3.0,
            TerrainScore::Min => each.iter().copied().fold(f64::INFINITY, f64::min),
        };
        assert_eq!(
            whole.best_fitness.to_bits(),
            expected.to_bits(),
            "{score:?}: {each:?}"
        );
        let mut stopper = StopAfter { after: 2, seen: 0 };
        let partial = start(&mut store, &text, &settings, &mut stopper).expect("runs");
        assert_eq!(partial.status, RunStatus::Interrupted);
        let resumed = resume(&mut store, partial.run_id, Some(1), &mut Quiet).expect("resumes");
        assert_eq!(resumed.best_program, whole.best_program);
        assert_eq!(resumed.best_fitness.to_bits(), whole.best_fitness.to_bits());
    }
    // A terrain the creature starts inside is refused before anything is written.
    let mut settings = small_settings(2);
    settings.terrains = vec![TerrainSpec {
        name: "wall".to_owned(),
        toml: "[[terrain]]\nkind = \"wall\"\nat = -1.0\nheight = 1.0\nthickness = 5.0\n".to_owned(),
    }];
    let runs_before = store.list_runs().expect("lists").len();
    let e = start(&mut store, &text, &settings, &mut Quiet).expect_err("refused");
    assert!(e.to_string().contains("starts inside"), "{e}");
    assert_eq!(store.list_runs().expect("lists").len(), runs_before);
}

#[test]
fn a_climb_starts_from_its_longer_programs_and_stores_them() {
    let mut settings = EvolveSettings {
        task: TaskKind::Climb,
        seconds: Some(0.2),
        seed: 3,
        threads: 1,
        ..EvolveSettings::default()
    };
    settings.ga.population_size = 8;
    settings.ga.termination.generations = Some(1);
    let (_dir, mut store) = store();
    let climb = start(&mut store, &example("wall_climber"), &settings, &mut Quiet).expect("runs");
    // Generation 0 is all there is, so its best program is one of the first random ones.
    let len = climb.best_program.opcodes.len();
    assert!(
        (64..=256).contains(&len),
        "a first climb program of {len} op-codes"
    );
    let stored: EvolveSettings =
        serde_json::from_str(&store.run(climb.run_id).expect("stored").settings_json)
            .expect("stored settings read");
    assert_eq!(
        (
            stored.ga.initial_min_length,
            stored.ga.initial_max_length,
            stored.ga.max_length
        ),
        (Some(64), Some(256), Some(512))
    );
}

/// A first generation larger than the population: generation 0 evaluates
/// all of it, later ones the population, and an interrupted run resumes to
/// the same result.
#[test]
fn a_larger_first_generation_is_evaluated_stored_and_resumed() {
    let text = example("quadruped");
    let mut settings = small_settings(2);
    settings.ga.first_generation_size = Some(40);
    let (_dir, mut store) = store();
    let whole = start(&mut store, &text, &settings, &mut Quiet).expect("runs");
    let evaluations: Vec<u64> = whole.history.iter().map(|g| g.stats.evaluations).collect();
    assert_eq!(evaluations[0], 40);
    for pair in evaluations.windows(2) {
        // 16 programs, of which the 2 elites are already scored.
        assert!((1..=14).contains(&(pair[1] - pair[0])), "{evaluations:?}");
    }
    let stored: EvolveSettings =
        serde_json::from_str(&store.run(whole.run_id).expect("stored").settings_json)
            .expect("stored settings read");
    assert_eq!(stored.ga.first_generation_size, Some(40));

    for after in [1, 3] {
        let mut stopper = StopAfter { after, seen: 0 };
        let partial = start(&mut store, &text, &settings, &mut stopper).expect("runs");
        assert_eq!(partial.status, RunStatus::Interrupted);
        let resumed = resume(&mut store, partial.run_id, Some(1), &mut Quiet).expect("resumes");
        assert_eq!(resumed.best_program, whole.best_program);
        assert_eq!(resumed.best_fitness.to_bits(), whole.best_fitness.to_bits());
        for (a, b) in resumed.history.iter().zip(&whole.history) {
            assert_eq!(
                (
                    a.stats.generation,
                    a.stats.best.to_bits(),
                    a.stats.evaluations
                ),
                (
                    b.stats.generation,
                    b.stats.best.to_bits(),
                    b.stats.evaluations
                )
            );
        }
    }

    // Smaller than the population is refused before anything is written.
    settings.ga.first_generation_size = Some(15);
    let before = store.list_runs().expect("listed").len();
    let err = start(&mut store, &text, &settings, &mut Quiet).expect_err("refused");
    assert!(err.to_string().contains("first_generation_size"), "{err}");
    assert_eq!(store.list_runs().expect("listed").len(), before);
}

/// A run with local search (two islands of 8, the last one climbing from
/// the best) is stored with it, is the same on one thread and on two,
/// resumes to the same result, and never loses its best: every
/// generation's best is at least the one before (the bred island keeps its
/// elites, the search island the best of all).
#[test]
fn a_run_with_local_search_is_the_same_at_any_thread_count_resumed_and_never_loses_its_best() {
    let text = example("quadruped");
    let mut settings = small_settings(1);
    settings.ga.islands = Some(2);
    settings.ga.local_search = Some(true);
    let (_dir, mut store) = store();
    let whole = start(&mut store, &text, &settings, &mut Quiet).expect("runs");
    let stored: EvolveSettings =
        serde_json::from_str(&store.run(whole.run_id).expect("stored").settings_json)
            .expect("stored settings read");
    assert_eq!(stored.ga.local_search, Some(true));
    for pair in whole.history.windows(2) {
        assert!(pair[1].stats.best >= pair[0].stats.best, "the best is kept");
    }
    let off = EvolveSettings {
        ga: sinew_ga::GaConfig {
            local_search: Some(false),
            ..settings.ga.clone()
        },
        ..settings.clone()
    };
    let bred = start(&mut store, &text, &off, &mut Quiet).expect("runs");
    assert_ne!(
        history_bits(&bred),
        history_bits(&whole),
        "the search island changes the run"
    );

    let two = EvolveSettings {
        threads: 2,
        ..settings.clone()
    };
    let on_two = start(&mut store, &text, &two, &mut Quiet).expect("runs");
    assert_eq!(history_bits(&on_two), history_bits(&whole));

    let mut stopper = StopAfter { after: 3, seen: 0 };
    let partial = start(&mut store, &text, &settings, &mut stopper).expect("runs");
    assert_eq!(partial.status, RunStatus::Interrupted);
    let resumed = resume(&mut store, partial.run_id, Some(2), &mut Quiet).expect("resumes");
    assert_eq!(resumed.best_program, whole.best_program);
    assert_eq!(history_bits(&resumed), history_bits(&whole));

    // On with one island is refused before anything is written.
    settings.ga.islands = Some(1);
    let before = store.list_runs().expect("listed").len();
    let err = start(&mut store, &text, &settings, &mut Quiet).expect_err("refused");
    assert!(err.to_string().contains("local_search"), "{err}");
    assert_eq!(store.list_runs().expect("listed").len(), before);
}
