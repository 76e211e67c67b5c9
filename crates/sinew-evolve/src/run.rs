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

use std::borrow::BorrowMut;
use std::time::Instant;

use sinew_core::{Creature, Program, Task, physics::StateHasher};
use sinew_ga::{
    Checkpoint as GaCheckpoint, Evolution, GaConfig, GenerationStats, OpcodeGenome, OpcodeSampler,
};
use sinew_rng::SinewRng;
use sinew_store::{Checkpoint, Distribution, GenerationRecord, NewRun, RunId, RunStatus, Store};

use crate::error::EvolveError;
use crate::evaluate::thread_pool;
use crate::grounds::Grounds;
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
            Some(b) if b.stats.best >= g.stats.best => Some(b),
            _ => Some(g),
        })
}

/// Where a run's random op-codes come from: the paper's rule with
/// `ga.nothing_ratio`, and for a creature with senses its conditional
/// op-codes drawn with `ga.conditional_ratio` when that is set.
pub(crate) fn opcode_sampler(
    creature: &Creature,
    ga: &GaConfig,
) -> Result<OpcodeSampler, EvolveError> {
    let sampler = OpcodeSampler::new(creature.opcode_count(), ga.nothing_ratio)
        .map_err(sinew_ga::GaError::from)?;
    let Some(ratio) = ga.conditional_ratio else {
        return Ok(sampler);
    };
    Ok(sampler
        .with_conditional_ratio(creature.conditional_opcode_count(), ratio)
        .map_err(sinew_ga::GaError::from)?)
}

/// A hex fingerprint (FNV-1a 64) of a creature file's text, recorded with the run.
#[must_use]
pub fn creature_hash(text: &str) -> String {
    let mut h = StateHasher::new();
    h.write_bytes(text.as_bytes());
    format!("{:016x}", h.finish())
}

/// Evaluates the programs of one generation: the local rayon pool
/// ([`LocalEvaluator`]) or anything else, a cluster for example, that
/// returns the same fitness for the same programs.
///
/// The result must be one fitness per program, in the order given; a run's
/// result depends only on those values, never on where or in what order
/// they were computed.
pub trait PopulationEvaluator {
    /// Called once before the first generation with the run's creature file
    /// text and resolved settings, so that remote workers can build the same
    /// creature and task. The default does nothing.
    ///
    /// # Errors
    /// Whatever keeps the evaluator from starting; the run stops before its
    /// first generation.
    fn begin(&mut self, creature_text: &str, settings: &EvolveSettings) -> Result<(), EvolveError> {
        let _ = (creature_text, settings);
        Ok(())
    }

    /// The fitness of each program of `programs`, in order, for `task` on
    /// the run's `grounds` (the creature on each terrain, combined by the
    /// run's rule: [`Grounds::evaluate`]).
    ///
    /// # Errors
    /// [`EvolveError::Evaluator`] (or any other) if the generation cannot be
    /// evaluated; the run stops there, its store still consistent.
    fn evaluate(
        &mut self,
        grounds: &Grounds,
        task: &dyn Task,
        programs: &[Vec<u32>],
    ) -> Result<Vec<f64>, EvolveError>;
}

/// The default evaluator: this machine's cores, through [`evaluate_population`](crate::evaluate_population).
#[derive(Debug)]
pub struct LocalEvaluator {
    pool: rayon::ThreadPool,
}

impl LocalEvaluator {
    /// An evaluator with `threads` worker threads (0: one per core).
    ///
    /// # Errors
    /// [`EvolveError::Threads`] if the OS refuses the threads.
    pub fn new(threads: usize) -> Result<Self, EvolveError> {
        Ok(Self {
            pool: thread_pool(threads)?,
        })
    }
}

impl PopulationEvaluator for LocalEvaluator {
    fn evaluate(
        &mut self,
        grounds: &Grounds,
        task: &dyn Task,
        programs: &[Vec<u32>],
    ) -> Result<Vec<f64>, EvolveError> {
        Ok(grounds.evaluate(&self.pool, task, programs))
    }
}

/// What [`Driver::tell`] returns: the generation just recorded.
#[derive(Clone, Debug, PartialEq)]
pub struct Told {
    /// The generation's statistics (with `wall_seconds`, from `ask` to `tell`).
    pub stats: GenerationStats,
    /// The generation's best program.
    pub best_program: Vec<u32>,
}

/// A run driven one generation at a time: [`Driver::ask`] gives the
/// programs to evaluate, [`Driver::tell`] takes their fitness, records the
/// generation and its checkpoint in the store (one transaction) and breeds
/// the next. `sinew evolve` drives it with a [`PopulationEvaluator`]; the
/// Python package drives it from `ask()`/`tell()`. Both give the same run
/// for the same fitness values.
///
/// `S` is the store, owned or borrowed.
pub struct Driver<S: BorrowMut<Store>> {
    store: S,
    run_id: RunId,
    creature_text: String,
    creature: Creature,
    grounds: Grounds,
    settings: EvolveSettings,
    task: Box<dyn Task>,
    evolution: Evolution<OpcodeGenome, OpcodeSampler>,
    asked_at: Option<Instant>,
    // The run was finished and has been extended: its last generation must
    // be scored again (fitness is a pure function of the program) to breed
    // the next one, as the longer run would have (`Evolution::reopen`).
    reopen_pending: bool,
}

impl<S: BorrowMut<Store>> std::fmt::Debug for Driver<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Driver")
            .field("run_id", &self.run_id)
            .field("generation", &self.generation())
            .field("finished", &self.is_finished())
            .finish_non_exhaustive()
    }
}

impl<S: BorrowMut<Store>> Driver<S> {
    /// Starts a new run of `settings` on the creature in `creature_text`,
    /// recording it in `store`. The stored settings are
    /// [`EvolveSettings::resolved`], so a resume never depends on a later
    /// version's defaults.
    ///
    /// # Errors
    /// Bad settings or creature (before anything is written), or a store failure.
    pub fn start(
        mut store: S,
        creature_text: &str,
        settings: &EvolveSettings,
    ) -> Result<Self, EvolveError> {
        settings.validate()?;
        let creature = Creature::from_toml(creature_text)?;
        if sinew_core::OpcodeTable::new(&creature).actuator_count() == 0 {
            return Err(EvolveError::NothingToEvolve {
                creature: creature.name().to_owned(),
            });
        }
        let grounds = Grounds::new(&creature, settings)?;
        let resolved = settings.resolved();
        let sampler = opcode_sampler(&creature, &resolved.ga)?;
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
        let run_id = store.borrow_mut().create_run(&NewRun {
            creature_name: creature.name().to_owned(),
            creature_text: creature_text.to_owned(),
            creature_hash: creature_hash(creature_text),
            task: resolved.task.name().to_owned(),
            seed: resolved.seed,
            sinew_version: env!("CARGO_PKG_VERSION").to_owned(),
            settings_json,
        })?;
        Ok(Self::new(
            store,
            run_id,
            (creature_text.to_owned(), creature, grounds),
            resolved,
            evolution,
        ))
    }

    /// Continues run `run_id` of `store` from its last checkpoint, with its
    /// stored settings. `threads` (if given) overrides the stored thread
    /// count; it never changes the result.
    ///
    /// # Errors
    /// Unknown run, a finished run, a checkpoint this version cannot read,
    /// or a store failure.
    pub fn resume(
        mut store: S,
        run_id: RunId,
        threads: Option<usize>,
    ) -> Result<Self, EvolveError> {
        let detail = store.borrow_mut().run(run_id)?;
        let not_resumable = |reason: String| EvolveError::NotResumable { run_id, reason };
        if detail.summary.status == RunStatus::Finished {
            return Err(not_resumable(
                "it has already finished; extend it with `--resume ID --generations N` (more than it has), or start a new run".to_owned(),
            ));
        }
        let mut settings = EvolveSettings::from_stored_json(&detail.settings_json)
            .map_err(|e| not_resumable(format!("its stored settings cannot be read: {e}")))?;
        if let Some(t) = threads {
            settings.threads = t;
        }
        settings.validate()?;
        let creature = Creature::from_toml(&detail.creature_text)?;
        let grounds = Grounds::new(&creature, &settings)?;
        // The stored settings as they are: a run stored before
        // `conditional_ratio` existed keeps drawing every op-code alike.
        let sampler = opcode_sampler(&creature, &settings.ga)?;
        let evolution = match store.borrow_mut().checkpoint(run_id)? {
            Some(cp) => {
                let checkpoint: GaCheckpoint<OpcodeGenome> = serde_json::from_slice(&cp.data)
                    .map_err(|e| not_resumable(format!("its checkpoint cannot be read: {e}")))?;
                Evolution::resume(settings.resolved_ga(), sampler, checkpoint)?
            }
            // Killed before generation 0 was recorded: start over from the seed, which is exactly what it had done.
            None => Evolution::new(
                settings.resolved_ga(),
                sampler,
                SinewRng::from_seed(settings.seed),
            )?,
        };
        store.borrow_mut().set_status(run_id, RunStatus::Running)?;
        // Finished under a limit the (extended) settings have raised since.
        let reopen_pending = evolution.is_finished()
            && settings
                .ga
                .termination
                .generations
                .is_some_and(|limit| detail.summary.generations_done < limit);
        let mut driver = Self::new(
            store,
            run_id,
            (detail.creature_text, creature, grounds),
            settings,
            evolution,
        );
        driver.reopen_pending = reopen_pending;
        Ok(driver)
    }

    /// Extends run `run_id` of `store` to `generations` generations in all
    /// (more than it has), finished or not, and continues it as
    /// [`Driver::resume`] does. The result is the run it would have been had
    /// it been started with `generations`, bit for bit.
    ///
    /// # Errors
    /// As [`Driver::resume`], and [`EvolveError::NotResumable`] when the run
    /// has `generations` generations or more already.
    pub fn extend(
        mut store: S,
        run_id: RunId,
        generations: u32,
        threads: Option<usize>,
    ) -> Result<Self, EvolveError> {
        let detail = store.borrow_mut().run(run_id)?;
        let not_resumable = |reason: String| EvolveError::NotResumable { run_id, reason };
        let done = detail.summary.generations_done;
        if generations <= done {
            return Err(not_resumable(format!(
                "it has {done} generations already (0 to {}); give a larger --generations, \
                 such as {}",
                done.saturating_sub(1),
                done.saturating_mul(2).max(1)
            )));
        }
        let mut settings = EvolveSettings::from_stored_json(&detail.settings_json)
            .map_err(|e| not_resumable(format!("its stored settings cannot be read: {e}")))?;
        settings.ga.termination.generations = Some(generations);
        settings.validate()?;
        let json = serde_json::to_string(&settings)
            .map_err(|e| not_resumable(format!("settings could not be encoded: {e}")))?;
        store.borrow_mut().extend_run(run_id, &json)?;
        Self::resume(store, run_id, threads)
    }

    /// `true` when an extended run must score its last finished generation
    /// again before it goes on: give that fitness to [`Driver::reopen`].
    #[must_use]
    pub fn reopen_pending(&self) -> bool {
        self.reopen_pending
    }

    /// Continues an extended run: `fitness` is the fitness of the programs
    /// of its last recorded generation ([`Driver::last_programs`]), in order.
    ///
    /// # Errors
    /// [`EvolveError::OutOfTurn`] when no reopening is pending, or the GA's
    /// error (a wrong number of values, a target fitness already met).
    pub fn reopen(&mut self, fitness: &[f64]) -> Result<(), EvolveError> {
        if !self.reopen_pending {
            return Err(EvolveError::OutOfTurn(
                "reopen() is only for an extended run that had finished",
            ));
        }
        self.evolution
            .reopen(self.settings.resolved_ga(), fitness)
            .map_err(|e| match e {
                sinew_ga::GaError::Finished => EvolveError::NotResumable {
                    run_id: self.run_id,
                    reason: "its last generation already meets the run's target fitness".to_owned(),
                },
                other => EvolveError::from(other),
            })?;
        self.reopen_pending = false;
        Ok(())
    }

    /// The programs of the generation the run finished on (what
    /// [`Driver::reopen`] needs the fitness of).
    #[must_use]
    pub fn last_programs(&self) -> &[Vec<u32>] {
        &self.evolution.population().individuals
    }

    fn new(
        store: S,
        run_id: RunId,
        (creature_text, creature, grounds): (String, Creature, Grounds),
        settings: EvolveSettings,
        evolution: Evolution<OpcodeGenome, OpcodeSampler>,
    ) -> Self {
        let task = settings.build_task();
        Self {
            store,
            run_id,
            creature_text,
            creature,
            grounds,
            settings,
            task,
            evolution,
            asked_at: None,
            reopen_pending: false,
        }
    }

    /// The run's id in the store.
    #[must_use]
    pub fn run_id(&self) -> RunId {
        self.run_id
    }

    /// The run's settings, resolved (as stored).
    #[must_use]
    pub fn settings(&self) -> &EvolveSettings {
        &self.settings
    }

    /// The creature file's text, as stored with the run.
    #[must_use]
    pub fn creature_text(&self) -> &str {
        &self.creature_text
    }

    /// The grounds every program is evaluated on (the creature on each of
    /// the run's terrains, or on its own world).
    #[must_use]
    pub fn grounds(&self) -> &Grounds {
        &self.grounds
    }

    /// The creature being evolved.
    #[must_use]
    pub fn creature(&self) -> &Creature {
        &self.creature
    }

    /// The task that scores the programs, built from the settings.
    #[must_use]
    pub fn task(&self) -> &dyn Task {
        self.task.as_ref()
    }

    /// The store the run is recorded in.
    #[must_use]
    pub fn store(&self) -> &Store {
        self.store.borrow()
    }

    /// The number of the generation `ask` gives (0 is the random one); after
    /// the run finishes, the last one evaluated.
    #[must_use]
    pub fn generation(&self) -> u32 {
        self.evolution.population().generation
    }

    /// Fitness evaluations so far, of this and earlier processes.
    #[must_use]
    pub fn evaluations(&self) -> u64 {
        self.evolution.evaluations()
    }

    /// The fitness already known of each program [`Driver::ask`] gives, in
    /// the same order: `Some` for a program the generation before scored
    /// (an elite, or a copy left unchanged), `None` for one to evaluate.
    /// `sinew evolve` evaluates only the `None`s; a caller of
    /// [`Driver::tell`] may pass the known values back for the others.
    /// Those are not counted as evaluations.
    #[must_use]
    pub fn known_fitness(&self) -> Vec<Option<f64>> {
        (0..self.evolution.population().len())
            .map(|i| self.evolution.known_fitness(i))
            .collect()
    }

    /// The programs [`Driver::ask`] gives whose fitness is not known
    /// ([`Driver::known_fitness`] is `None`), in order: what an evaluator
    /// must score. Give their fitness to [`Driver::with_known`].
    #[must_use]
    pub fn unscored(&self) -> Vec<Vec<u32>> {
        let population = self.evolution.population();
        (0..population.len())
            .filter(|&i| self.evolution.known_fitness(i).is_none())
            .map(|i| population.individuals[i].clone())
            .collect()
    }

    /// The fitness of every program of the generation, to [`Driver::tell`]:
    /// `scored` (one value per program of [`Driver::unscored`], in order)
    /// with the known values in their places.
    ///
    /// # Errors
    /// [`EvolveError::Evaluator`] if `scored` has not one value per unscored program.
    pub fn with_known(&self, scored: Vec<f64>) -> Result<Vec<f64>, EvolveError> {
        let known = self.known_fitness();
        let wanted = known.iter().filter(|k| k.is_none()).count();
        if scored.len() != wanted {
            return Err(EvolveError::Evaluator(format!(
                "the evaluator returned {} fitness values for the {wanted} programs of generation {}; \
                 it must return one per program, in order",
                scored.len(),
                self.generation()
            )));
        }
        let mut scored = scored.into_iter();
        Ok(known
            .iter()
            .map(|k| k.or_else(|| scored.next()).unwrap_or(f64::NAN))
            .collect())
    }

    /// `true` once the last generation has been told (generation limit or target fitness).
    #[must_use]
    pub fn is_finished(&self) -> bool {
        self.evolution.is_finished()
    }

    /// The programs of the current generation, to be evaluated and told in this order.
    ///
    /// # Errors
    /// [`EvolveError::OutOfTurn`] after the run has finished.
    pub fn ask(&mut self) -> Result<&[Vec<u32>], EvolveError> {
        if self.is_finished() {
            return Err(EvolveError::OutOfTurn(
                "the run has finished: there is no generation left to ask for",
            ));
        }
        if self.asked_at.is_none() {
            self.asked_at = Some(Instant::now());
        }
        Ok(&self.evolution.population().individuals)
    }

    /// Takes the fitness of every program [`Driver::ask`] gave (in the same
    /// order; NaN or infinite counts as unstable), records the generation
    /// and a checkpoint of the next one in one store transaction, and breeds
    /// the next generation unless the run is finished.
    ///
    /// # Errors
    /// [`EvolveError::OutOfTurn`] if not asked first, [`EvolveError::FitnessCount`]
    /// for a wrong number of values, [`EvolveError::AllUnstable`] if no value
    /// is finite (the run is then marked interrupted), or a store failure.
    pub fn tell(&mut self, fitness: &[f64]) -> Result<Told, EvolveError> {
        let Some(asked_at) = self.asked_at else {
            return Err(EvolveError::OutOfTurn(if self.is_finished() {
                "the run has finished: there is no generation left to tell"
            } else {
                "tell() before ask(): ask for the generation's programs first"
            }));
        };
        let generation = self.generation();
        let evaluated = self.evolution.population().individuals.clone();
        if fitness.len() != evaluated.len() {
            return Err(EvolveError::FitnessCount {
                generation,
                expected: evaluated.len(),
                got: fitness.len(),
            });
        }
        let mut stats = self.evolution.step(|_| fitness.to_vec())?;
        self.asked_at = None;
        if stats.non_finite == evaluated.len() {
            self.store
                .borrow_mut()
                .set_status(self.run_id, RunStatus::Interrupted)?;
            return Err(EvolveError::AllUnstable {
                generation: stats.generation,
            });
        }
        stats.wall_seconds = asked_at.elapsed().as_secs_f64();
        let best = evaluated[sinew_ga::best_index(fitness)].clone();
        let record = GenerationRecord {
            stats: stats.clone(),
            best_program_json: Program::new(best.clone(), self.task.looped()).to_json(),
            // An output only: nothing reads it back into evolution (a resume reads the checkpoint).
            distribution: Some(Distribution::from_population(
                fitness,
                &evaluated
                    .iter()
                    .map(|p| u32::try_from(p.len()).unwrap_or(u32::MAX))
                    .collect::<Vec<_>>(),
            )),
        };
        let data = serde_json::to_vec(&self.evolution.checkpoint()).map_err(|e| {
            EvolveError::NotResumable {
                run_id: self.run_id,
                reason: format!("checkpoint could not be encoded: {e}"),
            }
        })?;
        self.store.borrow_mut().record_generation(
            self.run_id,
            &record,
            &Checkpoint {
                generation: stats.generation,
                data,
            },
        )?;
        if self.is_finished() {
            self.store
                .borrow_mut()
                .set_status(self.run_id, RunStatus::Finished)?;
        }
        Ok(Told {
            stats,
            best_program: best,
        })
    }

    /// Marks an unfinished run interrupted, so `resume` can continue it
    /// (a finished run stays finished).
    ///
    /// # Errors
    /// A store failure.
    pub fn interrupt(&mut self) -> Result<(), EvolveError> {
        if !self.is_finished() {
            self.store
                .borrow_mut()
                .set_status(self.run_id, RunStatus::Interrupted)?;
        }
        Ok(())
    }

    /// The run so far, read back from the store: status, best program and
    /// fitness, and every recorded generation.
    ///
    /// # Errors
    /// A store failure, or a stored program that cannot be read.
    pub fn outcome(&self) -> Result<Outcome, EvolveError> {
        let status = if self.is_finished() {
            RunStatus::Finished
        } else {
            self.store().run(self.run_id)?.summary.status
        };
        outcome(self.store(), self.run_id, status, self.task.looped())
    }

    /// Gives back the store.
    pub fn into_store(self) -> S {
        self.store
    }
}

/// Starts a new run of `settings` on the creature in `creature_text`,
/// recording it in `store` and evaluating on this machine's cores.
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
    let mut evaluator = LocalEvaluator::new(settings.threads)?;
    start_with(store, creature_text, settings, observer, &mut evaluator)
}

/// [`start`] with another evaluator (a cluster): the same run, bit for bit,
/// as long as the evaluator returns the same fitness values.
///
/// # Errors
/// As [`start`], and the evaluator's own.
pub fn start_with(
    store: &mut Store,
    creature_text: &str,
    settings: &EvolveSettings,
    observer: &mut dyn Observer,
    evaluator: &mut dyn PopulationEvaluator,
) -> Result<Outcome, EvolveError> {
    let driver = Driver::start(store, creature_text, settings)?;
    drive(driver, observer, evaluator)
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
    let driver = Driver::resume(store, run_id, threads)?;
    let mut evaluator = LocalEvaluator::new(driver.settings().threads)?;
    drive(driver, observer, &mut evaluator)
}

/// Extends run `run_id` to `generations` generations in all and continues
/// it: a finished run goes on from its last generation, exactly as if it had
/// been started with `generations`. `threads` as in [`resume`].
///
/// # Errors
/// As [`resume`], and a `generations` not above the run's count.
pub fn extend(
    store: &mut Store,
    run_id: RunId,
    generations: u32,
    threads: Option<usize>,
    observer: &mut dyn Observer,
) -> Result<Outcome, EvolveError> {
    let driver = Driver::extend(store, run_id, generations, threads)?;
    let mut evaluator = LocalEvaluator::new(driver.settings().threads)?;
    drive(driver, observer, &mut evaluator)
}

/// [`extend`] with another evaluator (a cluster).
///
/// # Errors
/// As [`extend`], and the evaluator's own.
pub fn extend_with(
    store: &mut Store,
    run_id: RunId,
    generations: u32,
    threads: Option<usize>,
    observer: &mut dyn Observer,
    evaluator: &mut dyn PopulationEvaluator,
) -> Result<Outcome, EvolveError> {
    let driver = Driver::extend(store, run_id, generations, threads)?;
    drive(driver, observer, evaluator)
}

/// [`resume`] with another evaluator (a cluster).
///
/// # Errors
/// As [`resume`], and the evaluator's own.
pub fn resume_with(
    store: &mut Store,
    run_id: RunId,
    threads: Option<usize>,
    observer: &mut dyn Observer,
    evaluator: &mut dyn PopulationEvaluator,
) -> Result<Outcome, EvolveError> {
    let driver = Driver::resume(store, run_id, threads)?;
    drive(driver, observer, evaluator)
}

fn drive(
    mut driver: Driver<&mut Store>,
    observer: &mut dyn Observer,
    evaluator: &mut dyn PopulationEvaluator,
) -> Result<Outcome, EvolveError> {
    let last_generation = driver
        .settings()
        .ga
        .termination
        .generations
        .map(|count| count.saturating_sub(1));
    if !driver.is_finished() || driver.reopen_pending() {
        if let Err(e) = evaluator.begin(driver.creature_text(), driver.settings()) {
            driver.interrupt()?;
            return Err(e);
        }
    }
    if driver.reopen_pending() {
        let programs = driver.last_programs().to_vec();
        let fitness = evaluator.evaluate(driver.grounds(), driver.task(), &programs)?;
        driver.reopen(&fitness)?;
    }
    observer.started(driver.run_id(), driver.generation(), driver.evaluations());
    while !driver.is_finished() {
        driver.ask()?;
        let to_score = driver.unscored();
        let scored = match evaluator.evaluate(driver.grounds(), driver.task(), &to_score) {
            Ok(f) => f,
            Err(e) => {
                driver.interrupt()?;
                return Err(e);
            }
        };
        let fitness = match driver.with_known(scored) {
            Ok(f) => f,
            Err(e) => {
                driver.interrupt()?;
                return Err(e);
            }
        };
        let told = driver.tell(&fitness)?;
        observer.generation(&GenerationReport {
            run_id: driver.run_id(),
            stats: &told.stats,
            best_program: &told.best_program,
            last_generation,
        });
        if observer.stop_requested() && !driver.is_finished() {
            driver.interrupt()?;
            return driver.outcome();
        }
    }
    driver.outcome()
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
            (g.stats.best, program)
        }
        None => (f64::NAN, Program::new(Vec::new(), looped)),
    };
    Ok(Outcome {
        run_id,
        status,
        generations: u32::try_from(history.len()).unwrap_or(u32::MAX),
        evaluations: history.last().map_or(0, |g| g.stats.evaluations),
        best_fitness,
        best_program,
        history,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sensing_creatures_conditional_op_codes_are_drawn_with_the_stored_share() {
        let text = "name = \"feeler\"\n[[particle]]\nname = \"a\"\nposition = [0.0, 0.0]\n\
            [[particle]]\nname = \"b\"\nposition = [0.5, 0.0]\n\
            [[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = 100.0\n\
            [senses]\ntouch = [\"a\", \"b\"]\n";
        let creature = Creature::from_toml(text).expect("valid");
        // Three spring op-codes, then two conditional ones per touch sense.
        assert_eq!(
            (creature.opcode_count(), creature.conditional_opcode_count()),
            (7, 4)
        );
        let mut ga = GaConfig::default();
        let uniform = opcode_sampler(&creature, &ga).expect("sampler");
        assert_eq!(
            uniform,
            OpcodeSampler::new(7, ga.nothing_ratio).expect("plain")
        );
        ga.conditional_ratio = Some(0.15);
        let shared = opcode_sampler(&creature, &ga).expect("sampler");
        assert_eq!(
            shared,
            OpcodeSampler::new(7, ga.nothing_ratio)
                .and_then(|s| s.with_conditional_ratio(4, 0.15))
                .expect("with the share")
        );
        assert_ne!(shared, uniform);
        // A blind creature draws by the paper's rule whatever the setting.
        let blind =
            Creature::from_toml(text.split("[senses]").next().unwrap_or(text)).expect("valid");
        assert_eq!(
            opcode_sampler(&blind, &ga).expect("sampler"),
            OpcodeSampler::new(3, ga.nothing_ratio).expect("plain")
        );
    }
}
