//! The statistics of a real run: the recorded populations, their percentiles and histograms,
//! and the motion measures of each generation's best, replayed to the recorded fitness.

use std::path::PathBuf;

use sinew_core::{Creature, Program, evaluate};
use sinew_evolve::{
    EvolveSettings, GenerationReport, Observer, RunStats, measure_generations, percentile,
    pick_generations, start, steps_per_replay, stored_creature, stored_task,
};
use sinew_store::Store;

fn inchworm() -> String {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/creatures/inchworm.toml");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

struct Quiet;
impl Observer for Quiet {
    fn generation(&mut self, _: &GenerationReport<'_>) {}
}

fn settings() -> EvolveSettings {
    let mut s = EvolveSettings {
        seed: 7,
        threads: 2,
        seconds: Some(2.0),
        ..EvolveSettings::default()
    };
    s.ga.population_size = 20;
    s.ga.termination.generations = Some(6);
    s
}

#[test]
fn every_generation_records_its_whole_population() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut store = Store::open(dir.path().join("runs.db")).expect("store");
    let text = inchworm();
    let outcome = start(&mut store, &text, &settings(), &mut Quiet).expect("runs");
    assert_eq!(outcome.history.len(), 6);
    for g in &outcome.history {
        let d = g.distribution.as_ref().expect("a distribution");
        assert_eq!(d.population(), 20, "generation {}", g.stats.generation);
        assert_eq!(d.lengths.len(), 20);
        assert!(d.fitness.windows(2).all(|w| w[0] <= w[1]));
        assert!(d.lengths.windows(2).all(|w| w[0] <= w[1]));
        // The summary statistics are those of the same finite values.
        assert_eq!(
            d.fitness.last().map(|f| f.to_bits()),
            Some(g.stats.best.to_bits())
        );
        assert_eq!(
            d.fitness.first().map(|f| f.to_bits()),
            Some(g.stats.worst.to_bits())
        );
        let median = percentile(&d.fitness, 50.0).expect("a median");
        assert!(
            (median - g.stats.median).abs() <= 1e-12 * g.stats.median.abs().max(1.0),
            "{median} {}",
            g.stats.median
        );
        let mean_length =
            d.lengths.iter().map(|&l| f64::from(l)).sum::<f64>() / d.lengths.len() as f64;
        assert_eq!(mean_length, g.stats.mean_length);
    }
    // The best program is the one with the best fitness: evaluate it.
    let creature = Creature::from_toml(&text).expect("creature");
    let task = settings().build_task();
    let last = outcome.history.last().expect("a last generation");
    let program = Program::from_json(&last.best_program_json).expect("program");
    let e = evaluate(&creature, &program.opcodes, task.as_ref());
    assert_eq!(e.fitness.to_bits(), last.stats.best.to_bits());
}

#[test]
fn stats_and_measures_of_a_stored_run() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut store = Store::open(dir.path().join("runs.db")).expect("store");
    let outcome = start(&mut store, &inchworm(), &settings(), &mut Quiet).expect("runs");
    let detail = store.run(outcome.run_id).expect("detail");
    let history = store.history(outcome.run_id).expect("history");

    let stats = RunStats::new(&history);
    assert_eq!(stats.recorded, 6);
    assert_eq!(stats.missing_note(), None);
    let bins = stats.bins.as_ref().expect("bins");
    let best = history
        .iter()
        .map(|g| g.stats.best)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(bins.edges.last().is_some_and(|&top| top >= best));
    for (g, row) in history.iter().zip(&stats.generations) {
        let h = row.histogram.as_ref().expect("a histogram");
        let d = g.distribution.as_ref().expect("a distribution");
        assert_eq!(h.counts.len(), bins.len());
        assert_eq!(
            h.counts.iter().sum::<u32>() + h.below,
            u32::try_from(d.fitness.len()).expect("small")
        );
        let (p10, p50, p90) = (
            row.p10.expect("p10"),
            row.p50.expect("p50"),
            row.p90.expect("p90"),
        );
        assert!(g.stats.worst <= p10 && p10 <= p50 && p50 <= p90 && p90 <= g.stats.best);
    }

    let creature = stored_creature(&detail).expect("creature");
    let task = stored_task(&detail).expect("task");
    assert_eq!(task.seconds(), 2.0);
    let steps = steps_per_replay(&creature, task.as_ref());
    assert_eq!(steps, 1000, "2 s at 500 Hz");
    let picked = pick_generations(&history, Some(2), steps, true).expect("picked");
    assert_eq!(picked, vec![0, 2, 4, 5]);
    let measured =
        measure_generations(&creature, task.as_ref(), &history, &picked).expect("measured");
    assert_eq!(measured.len(), 4);
    for (m, &i) in measured.iter().zip(&picked) {
        let g = &history[i];
        assert_eq!(m.generation, g.stats.generation);
        // Replayed as the task scores it: the recorded fitness, bit for bit.
        assert_eq!(m.fitness.map(f64::to_bits), Some(g.stats.best.to_bits()));
        let program = Program::from_json(&g.best_program_json).expect("program");
        assert_eq!(m.length, program.opcodes.len());
        let alone = evaluate(&creature, &program.opcodes, task.as_ref());
        assert_eq!(m.motion, alone.report.motion);
        assert!(m.motion.airborne_share >= 0.0 && m.motion.airborne_share <= 1.0);
    }
}
