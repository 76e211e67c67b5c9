//! `--preset paper` end to end: the paper's physics (the pinned paper hash), stored and resumed.

use sinew_core::{Creature, Program, play};
use sinew_evolve::{
    EvolveSettings, GenerationReport, Grounds, Observer, Preset, SettingsOptions, resume, start,
    stored_creature,
};
use sinew_rng::SinewRng;
use sinew_store::{RunStatus, Store};

/// The critter `GOLDEN_HASH` and `GOLDEN_HASH_PAPER` are pinned on, as its file is written
/// (today's default muscles, 0.15 s).
const CRITTER: &str = include_str!("../../../tests/fixtures/critter.toml");

/// `GOLDEN_HASH_PAPER`, read from where it is pinned, so that there is one pin.
fn golden_hash_paper() -> u64 {
    let source = include_str!("../../sinew-core/tests/determinism.rs");
    let line = source
        .lines()
        .find(|l| l.starts_with("const GOLDEN_HASH_PAPER: u64 = 0x"))
        .expect("the pinned paper hash");
    let hex = line
        .trim_start_matches("const GOLDEN_HASH_PAPER: u64 = 0x")
        .trim_end_matches(';')
        .replace('_', "");
    u64::from_str_radix(&hex, 16).expect("a hex hash")
}

/// The program the paper hash is pinned on (`program()` of the determinism tests).
fn program() -> Program {
    let mut rng = SinewRng::from_seed(2024);
    Program::new((0..40).map(|_| rng.below(15) as u32).collect(), true)
}

fn paper_settings(extra: SettingsOptions) -> EvolveSettings {
    let mut s = EvolveSettings::default();
    SettingsOptions {
        preset: Some("paper".to_owned()),
        ..extra
    }
    .apply(&mut s)
    .expect("valid");
    s
}

#[test]
fn the_preset_plays_the_pinned_paper_hash() {
    let critter = Creature::from_toml(CRITTER).expect("valid");
    assert_eq!(critter.opcode_count(), 10);
    let settings = paper_settings(SettingsOptions::default());
    // The creature as the run evaluates it: on its grounds, through the settings.
    let grounds = Grounds::new(&critter, &settings).expect("grounds");
    let played = play(&grounds.creatures()[0], &program(), 5.0);
    assert_eq!(
        played.state_hash,
        golden_hash_paper(),
        "state hash {:016x} differs from GOLDEN_HASH_PAPER",
        played.state_hash
    );
    // Without the preset the file's own muscles play, and the hash is another.
    let own = Grounds::new(&critter, &EvolveSettings::default()).expect("grounds");
    assert_ne!(
        play(&own.creatures()[0], &program(), 5.0).state_hash,
        golden_hash_paper()
    );
    // The task scores what the paper's creature file would score.
    let paper_file = CRITTER.replacen("[world]\n", "[world]\ncontraction_time = 0.0\n", 1);
    let paper_critter = Creature::from_toml(&paper_file).expect("valid");
    assert_eq!(grounds.creatures()[0], paper_critter);
    let task = settings.build_task();
    assert_eq!(
        sinew_core::evaluate(&grounds.creatures()[0], &program().opcodes, task.as_ref())
            .fitness
            .to_bits(),
        sinew_core::evaluate(&paper_critter, &program().opcodes, task.as_ref())
            .fitness
            .to_bits()
    );
}

struct Quiet;
impl Observer for Quiet {
    fn generation(&mut self, _: &GenerationReport<'_>) {}
}

struct StopAfter(u32);
impl Observer for StopAfter {
    fn generation(&mut self, _: &GenerationReport<'_>) {
        self.0 = self.0.saturating_sub(1);
    }
    fn stop_requested(&self) -> bool {
        self.0 == 0
    }
}

#[test]
fn a_paper_run_stores_its_preset_replays_its_muscles_and_resumes_bit_for_bit() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut store = Store::open(dir.path().join("runs.db")).expect("store");
    let small = || SettingsOptions {
        population: Some(16),
        generations: Some(6),
        seconds: Some(2.0),
        seed: Some(3),
        threads: Some(2),
        ..SettingsOptions::default()
    };
    let settings = paper_settings(small());
    let whole = start(&mut store, CRITTER, &settings, &mut Quiet).expect("runs");
    let detail = store.run(whole.run_id).expect("stored");
    let json: serde_json::Value = serde_json::from_str(&detail.settings_json).expect("JSON");
    assert_eq!(json["preset"], "paper");
    assert_eq!(json["contraction_time"], 0.0);
    assert_eq!(json["force_caps"], "off");
    let stored: EvolveSettings = serde_json::from_str(&detail.settings_json).expect("settings");
    assert_eq!(stored, settings.resolved());
    assert_eq!(stored.preset, Some(Preset::Paper));
    // The stored creature text is the file as given; replays get the run's muscles.
    assert_eq!(detail.creature_text, CRITTER);
    let replayed = stored_creature(&detail).expect("creature");
    assert_eq!(replayed.world().contraction_time, 0.0);
    let best = sinew_core::evaluate(
        &replayed,
        &whole.best_program.opcodes,
        stored.build_task().as_ref(),
    );
    assert_eq!(best.fitness.to_bits(), whole.best_fitness.to_bits());

    // The same run without the preset is another run.
    let mut plain = EvolveSettings::default();
    small().apply(&mut plain).expect("valid");
    let other = start(&mut store, CRITTER, &plain, &mut Quiet).expect("runs");
    let means = |o: &sinew_evolve::Outcome| -> Vec<u64> {
        o.history.iter().map(|g| g.stats.mean.to_bits()).collect()
    };
    assert_ne!(means(&other), means(&whole));
    let other_json: serde_json::Value =
        serde_json::from_str(&store.run(other.run_id).expect("stored").settings_json)
            .expect("JSON");
    assert_eq!(other_json["preset"], "default");

    // Interrupted after 2 generations and resumed: the uninterrupted run, bit for bit.
    let partial = start(&mut store, CRITTER, &settings, &mut StopAfter(2)).expect("runs");
    assert_eq!(partial.status, RunStatus::Interrupted);
    assert_eq!(partial.history.len(), 2);
    let resumed = resume(&mut store, partial.run_id, Some(1), &mut Quiet).expect("resumes");
    assert_eq!(resumed.status, RunStatus::Finished);
    assert_eq!(resumed.best_program, whole.best_program);
    assert_eq!(resumed.best_fitness.to_bits(), whole.best_fitness.to_bits());
    assert_eq!(means(&resumed), means(&whole));
}
