//! Running generations: evaluate, record (statistics, best program, checkpoint) atomically, report, repeat.
//!
//! # Crash safety and resume
//! After generation `g` is evaluated, the GA breeds generation `g + 1` and the
//! store commits, in one transaction, `g`'s statistics and best program with
//! a checkpoint holding the *unevaluated* generation `g + 1` and the random
//! generator's state. A crash at any moment therefore loses at most the
//! generation being evaluated, and [`resume`] continues from the checkpoint
//! exactly as the uninterrupted run would have: evaluation is a pure
//! function and the generator state is restored bit for bit.

use std::time::Instant;

use sinew_core::{Creature, Program, Task, physics::StateHasher};
use sinew_ga::{
    Checkpoint as GaCheckpoint, Evolution, GenerationStats, OpcodeGenome, OpcodeSampler,
};
use sinew_rng::SinewRng;
use sinew_store::{Checkpoint, GenerationRecord, NewRun, RunId, RunStatus, Store};

use crate::error::EvolveError;
use crate::evaluate::{evaluate_population, thread_pool};
use crate::settings::EvolveSettings;

/// What an observer is told after each generation is committed.
#[derive(Clone, Debug)]
pub struct GenerationReport<'a> {
    /// The run.
    pub run_id: RunId,
    /// The generation's statistics (with `wall_seconds` filled in).
    pub stats: &'a GenerationStats,
    /// The generation's best program.
    pub best_program: &'a [u32],
    /// The last generation number the run will reach if no target stops it earlier.
    pub last_generation: Option<u32>,
}

/// Watches a run: progress output, and the request to stop (Ctrl-C).
pub trait Observer {
    /// Called once before the first generation this process evaluates:
    /// `resumed_at` is its number (0 for a new run), `evaluations_before` the
    /// evaluations done by earlier processes.
    fn started(&mut self, run_id: RunId, resumed_at: u32, evaluations_before: u64) {
        let _ = (run_id, resumed_at, evaluations_before);
    }
    /// Called after each generation is committed to the store.
    fn generation(&mut self, report: &GenerationReport<'_>);
    /// Polled after each generation; `true` stops the run there (marked interrupted).
    fn stop_requested(&self) -> bool {
        false
    }
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The run.
    pub run_id: RunId,
    /// `Finished`, or `Interrupted` if the observer asked to stop.
    pub status: RunStatus,
    /// Generations recorded so far (including those of earlier processes).
    pub generations: u32,
    /// Fitness evaluations so far.
    pub evaluations: u64,
    /// The best fitness of any recorded generation.
    pub best_fitness: f64,
    /// The program that scored it, with the task's loop setting.
    pub best_program: Program,
    /// Every recorded generation, in order.
    pub history: Vec<GenerationRecord>,
}

/// The generation with the highest best fitness (the earliest of equals);
/// with elitism, always the last one.
#[must_use]
pub fn best_generation(history: &[GenerationRecord]) -> Option<&GenerationRecord> {
    history
        .iter()
        .fold(None, |acc: Option<&GenerationRecord>, g| match acc {
            Some(b) if b.best_fitness >= g.best_fitness => Some(b),
            _ => Some(g),
        })
}

/// One generation's statistics without its program: the JSON shape of a
/// history entry, shared by `sinew evolve --json` and the web app.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct HistoryEntry {
    /// Generation number, from 0 (the random one).
    pub generation: u32,
    /// Best fitness of the generation.
    pub best: f64,
    /// Mean fitness (finite values only).
    pub mean: f64,
    /// Median fitness.
    pub median: f64,
    /// Worst finite fitness.
    pub worst: f64,
    /// Population standard deviation of the fitness.
    pub std_dev: f64,
    /// Mean program length, op-codes.
    pub mean_length: f64,
    /// Distinct programs in the generation.
    pub diversity: u32,
    /// Evaluations so far, this generation included.
    pub evaluations: u64,
    /// Wall time the generation took, s.
    pub wall_seconds: f64,
    /// The fitness of the generation's best program (equal to `best`).
    pub best_fitness: f64,
}

impl From<&GenerationRecord> for HistoryEntry {
    fn from(g: &GenerationRecord) -> Self {
        Self {
            generation: g.generation,
            best: g.best,
            mean: g.mean,
            median: g.median,
            worst: g.worst,
            std_dev: g.std_dev,
            mean_length: g.mean_length,
            diversity: g.diversity,
            evaluations: g.evaluations,
            wall_seconds: g.wall_seconds,
            best_fitness: g.best_fitness,
        }
    }
}

/// A hex fingerprint (FNV-1a 64) of a creature file's text, recorded with the run.
#[must_use]
pub fn creature_hash(text: &str) -> String {
    let mut h = StateHasher::new();
    h.write_bytes(text.as_bytes());
    format!("{:016x}", h.finish())
}

/// Starts a new run of `settings` on the creature in `creature_text`, recording it in `store`.
///
/// # Errors
/// Bad settings or creature (before anything is written), store failures,
/// or a generation in which every program was unstable.
pub fn start(
    store: &mut Store,
    creature_text: &str,
    settings: &EvolveSettings,
    observer: &mut dyn Observer,
) -> Result<Outcome, EvolveError> {
    settings.validate()?;
    let creature = Creature::from_toml(creature_text)?;
    let sampler = OpcodeSampler::new(creature.opcode_count(), settings.ga.nothing_ratio)
        .map_err(sinew_ga::GaError::from)?;
    let pool = thread_pool(settings.threads)?;
    // Store the resolved settings, so a resume never depends on today's defaults.
    let resolved = settings.resolved();
    let settings_json =
        serde_json::to_string(&resolved).map_err(|e| EvolveError::NotResumable {
            run_id: RunId(0),
            reason: format!("settings could not be encoded: {e}"),
        })?;
    let evolution = Evolution::new(
        resolved.ga.clone(),
        sampler,
        SinewRng::from_seed(resolved.seed),
    )?;
    let run_id = store.create_run(&NewRun {
        creature_name: creature.name().to_owned(),
        creature_text: creature_text.to_owned(),
        creature_hash: creature_hash(creature_text),
        task: resolved.task.name().to_owned(),
        seed: resolved.seed,
        sinew_version: env!("CARGO_PKG_VERSION").to_owned(),
        settings_json,
    })?;
    drive(
        store, run_id, &creature, &resolved, evolution, &pool, observer,
    )
}

/// Continues run `run_id` from its last checkpoint. `threads` (if given)
/// overrides the stored thread count; it never changes the result.
///
/// # Errors
/// Unknown run, a finished run, a checkpoint this version cannot read, or any error of [`start`].
pub fn resume(
    store: &mut Store,
    run_id: RunId,
    threads: Option<usize>,
    observer: &mut dyn Observer,
) -> Result<Outcome, EvolveError> {
    let detail = store.run(run_id)?;
    let not_resumable = |reason: String| EvolveError::NotResumable { run_id, reason };
    if detail.summary.status == RunStatus::Finished {
        return Err(not_resumable(
            "it has already finished; start a new run with `sinew evolve`".to_owned(),
        ));
    }
    let mut settings: EvolveSettings = serde_json::from_str(&detail.settings_json)
        .map_err(|e| not_resumable(format!("its stored settings cannot be read: {e}")))?;
    if let Some(t) = threads {
        settings.threads = t;
    }
    settings.validate()?;
    let creature = Creature::from_toml(&detail.creature_text)?;
    let sampler = OpcodeSampler::new(creature.opcode_count(), settings.ga.nothing_ratio)
        .map_err(sinew_ga::GaError::from)?;
    let pool = thread_pool(settings.threads)?;
    let evolution = match store.checkpoint(run_id)? {
        Some(cp) => {
            let checkpoint: GaCheckpoint<OpcodeGenome> = serde_json::from_slice(&cp.data)
                .map_err(|e| not_resumable(format!("its checkpoint cannot be read: {e}")))?;
            Evolution::resume(settings.ga.clone(), sampler, checkpoint)?
        }
        // Killed before generation 0 was recorded: start over from the seed, which is exactly what it had done.
        None => Evolution::new(
            settings.ga.clone(),
            sampler,
            SinewRng::from_seed(settings.seed),
        )?,
    };
    store.set_status(run_id, RunStatus::Running)?;
    drive(
        store, run_id, &creature, &settings, evolution, &pool, observer,
    )
}

fn drive(
    store: &mut Store,
    run_id: RunId,
    creature: &Creature,
    settings: &EvolveSettings,
    mut evolution: Evolution<OpcodeGenome, OpcodeSampler>,
    pool: &rayon::ThreadPool,
    observer: &mut dyn Observer,
) -> Result<Outcome, EvolveError> {
    let task: Box<dyn Task> = settings.build_task();
    let last_generation = settings.ga.termination.max_generations;
    observer.started(
        run_id,
        evolution.population().generation,
        evolution.evaluations(),
    );
    while !evolution.is_finished() {
        let started = Instant::now();
        let mut evaluated: Vec<OpcodeGenome> = Vec::new();
        let mut stats = evolution.step(|programs| {
            evaluated = programs.to_vec();
            evaluate_population(pool, creature, task.as_ref(), programs)
        })?;
        if stats.non_finite == evaluated.len() {
            store.set_status(run_id, RunStatus::Interrupted)?;
            return Err(EvolveError::AllUnstable {
                generation: stats.generation,
            });
        }
        stats.wall_seconds = started.elapsed().as_secs_f64();
        let best = &evaluated[stats.best_index];
        let record = GenerationRecord {
            generation: stats.generation,
            best: stats.best,
            mean: stats.mean,
            median: stats.median,
            worst: stats.worst,
            std_dev: stats.std_dev,
            mean_length: stats.mean_length,
            diversity: u32::try_from(stats.diversity).unwrap_or(u32::MAX),
            evaluations: stats.evaluations,
            wall_seconds: stats.wall_seconds,
            best_fitness: stats.best,
            best_program_json: Program::new(best.clone(), task.looped()).to_json(),
        };
        let data =
            serde_json::to_vec(&evolution.checkpoint()).map_err(|e| EvolveError::NotResumable {
                run_id,
                reason: format!("checkpoint could not be encoded: {e}"),
            })?;
        store.record_generation(
            run_id,
            &record,
            &Checkpoint {
                generation: stats.generation,
                data,
            },
        )?;
        observer.generation(&GenerationReport {
            run_id,
            stats: &stats,
            best_program: best,
            last_generation,
        });
        if observer.stop_requested() && !evolution.is_finished() {
            store.set_status(run_id, RunStatus::Interrupted)?;
            return outcome(store, run_id, RunStatus::Interrupted, task.looped());
        }
    }
    store.set_status(run_id, RunStatus::Finished)?;
    outcome(store, run_id, RunStatus::Finished, task.looped())
}

fn outcome(
    store: &Store,
    run_id: RunId,
    status: RunStatus,
    looped: bool,
) -> Result<Outcome, EvolveError> {
    let history = store.history(run_id)?;
    let best = best_generation(&history);
    let (best_fitness, best_program) = match best {
        Some(g) => {
            let program = Program::from_json(&g.best_program_json).map_err(|e| {
                EvolveError::NotResumable {
                    run_id,
                    reason: format!("stored best program cannot be read: {e}"),
                }
            })?;
            (g.best_fitness, program)
        }
        None => (f64::NAN, Program::new(Vec::new(), looped)),
    };
    Ok(Outcome {
        run_id,
        status,
        generations: u32::try_from(history.len()).unwrap_or(u32::MAX),
        evaluations: history.last().map_or(0, |g| g.evaluations),
        best_fitness,
        best_program,
        history,
    })
}
