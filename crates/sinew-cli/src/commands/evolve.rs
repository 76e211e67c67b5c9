//! `sinew evolve`: run the genetic algorithm, with progress, Ctrl-C handling and a crash-safe store.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use sinew_evolve::{
    EvolveError, EvolveSettings, GenerationReport, Observer, Outcome, PopulationEvaluator,
};
use sinew_store::{RunId, RunStatus};

use super::runs::{open_store, parse_run_id, store_error};
use super::{json_line, print_out, report_text};
use crate::cli::{EvolveArgs, SettingsArgs};
use crate::error::{CliError, CliResult};
use crate::input::{check_output, load_creature};
use sinew_frontend::{Names, settings_problem};

/// Exit code after Ctrl-C (128 + SIGINT), as shells expect.
const EXIT_INTERRUPTED: u8 = 130;

/// `sinew evolve`; `evaluator`, if given, evaluates the generations instead
/// of this machine's cores (a cluster, from the Python package).
pub fn run(args: &EvolveArgs, evaluator: Option<&mut dyn PopulationEvaluator>) -> CliResult {
    // Everything the user gave is checked before any work or any write.
    let resume = args.resume.as_deref().map(parse_run_id).transpose()?;
    let creature_input = match (&resume, &args.creature) {
        (None, Some(path)) => {
            let settings = settings_from_args(&args.settings)?;
            let (creature, text) = load_creature(path)?;
            Some((settings, creature, text, path.clone()))
        }
        _ => None,
    };
    if let Some(output) = &args.output {
        check_output(output)?;
    }
    let mut store = open_store(&args.store, false)?;
    let stop = install_ctrl_c()?;
    let mut observer = Progress::new(args.quiet, Arc::clone(&stop));
    let threads = args.settings.threads;
    // With --resume, --generations extends the run to that many in all.
    let extend_to = args.settings.generations.filter(|_| resume.is_some());
    let result = match (resume, creature_input, evaluator) {
        (Some(run_id), _, None) => match extend_to {
            Some(g) => sinew_evolve::extend(&mut store, run_id, g, threads, &mut observer),
            None => sinew_evolve::resume(&mut store, run_id, threads, &mut observer),
        },
        (Some(run_id), _, Some(evaluator)) => match extend_to {
            Some(g) => {
                sinew_evolve::extend_with(&mut store, run_id, g, threads, &mut observer, evaluator)
            }
            None => {
                sinew_evolve::resume_with(&mut store, run_id, threads, &mut observer, evaluator)
            }
        },
        (None, Some((settings, _, text, _)), None) => {
            sinew_evolve::start(&mut store, &text, &settings, &mut observer)
        }
        (None, Some((settings, _, text, _)), Some(evaluator)) => {
            sinew_evolve::start_with(&mut store, &text, &settings, &mut observer, evaluator)
        }
        (None, None, _) => {
            return Err(CliError::input(
                "give a creature file to evolve, or --resume RUN_ID",
                Some("for example: sinew evolve examples/creatures/inchworm.toml".to_owned()),
            ));
        }
    };
    observer.finish();
    let outcome = result.map_err(|e| evolve_error(e, &args.store))?;
    let detail = store.run(outcome.run_id).map_err(store_error)?;
    let settings: EvolveSettings = serde_json::from_str(&detail.settings_json)
        .map_err(|e| CliError::failure(format!("stored settings cannot be read: {e}")))?;
    let creature = sinew_evolve::stored_creature(&detail)
        .map_err(|e| CliError::failure(format!("stored creature cannot be read: {e}")))?;
    let best = sinew_core::evaluate(
        &creature,
        &outcome.best_program.opcodes,
        settings.build_task().as_ref(),
    );
    if let Some(out) = &args.output {
        std::fs::write(out, outcome.best_program.to_json() + "\n")
            .map_err(|e| CliError::failure(format!("could not write `{}`: {e}", out.display())))?;
    }
    if args.json {
        print_out(&json_line(&ResultJson::new(
            &outcome,
            &detail.summary.creature_name,
            &settings,
            best.report.motion,
        ))?)?;
    }
    if args.quiet {
        // The one line --quiet keeps: the run id and the result.
        eprintln!("{}", summary_line(&outcome));
    } else {
        tell_how_to_watch(&outcome, &settings, args);
        eprint!(
            "  scored with {}\n  the best program's motion:\n{}",
            report_text::describe(&settings),
            report_text::motion_text(&best.report.motion)
        );
    }
    if outcome.status == RunStatus::Interrupted {
        return Err(CliError::Exit(EXIT_INTERRUPTED));
    }
    Ok(())
}

/// Settings from `--config` (if any), then each flag on top.
pub fn settings_from_args(args: &SettingsArgs) -> CliResult<EvolveSettings> {
    Ok(args.input().resolve(Names::Flags)?)
}

fn evolve_error(e: EvolveError, store: &Path) -> CliError {
    match e {
        EvolveError::Store(s) => store_error(s),
        EvolveError::Settings(s) => settings_problem(&s, None, Names::Flags).into(),
        EvolveError::NothingToEvolve { .. } => CliError::input(e.to_string(), None),
        EvolveError::NotResumable { .. } | EvolveError::Creature(_) => CliError::input(
            e.to_string(),
            Some(format!("see `sinew runs list --store {}`", store.display())),
        ),
        EvolveError::Terrain { .. } => CliError::input(
            e.to_string(),
            Some(
                "start the creature on open ground: move the terrain's first feature (`at`) \
                 ahead of the creature, or raise the creature"
                    .to_owned(),
            ),
        ),
        other => CliError::failure(other.to_string()),
    }
}

/// Ctrl-C once: stop after the current generation. Twice: exit at once (the store is still consistent).
///
/// The handler is installed once per process and its flag reset for each
/// run, so a host (the Python package) can run `evolve` more than once.
fn install_ctrl_c() -> CliResult<Arc<AtomicBool>> {
    static STOP: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    static PRESSES: AtomicU32 = AtomicU32::new(0);
    if let Some(stop) = STOP.get() {
        stop.store(false, Ordering::SeqCst);
        PRESSES.store(0, Ordering::SeqCst);
        return Ok(Arc::clone(stop));
    }
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    ctrlc::set_handler(move || {
        if PRESSES.fetch_add(1, Ordering::SeqCst) == 0 {
            flag.store(true, Ordering::SeqCst);
            eprintln!("\nstopping after this generation (Ctrl-C again to quit now; the store stays consistent)");
        } else {
            std::process::exit(i32::from(EXIT_INTERRUPTED));
        }
    })
    .map_err(|e| CliError::failure(format!("could not install the Ctrl-C handler: {e}")))?;
    Ok(Arc::clone(STOP.get_or_init(|| stop)))
}

/// Progress: a bar on a terminal, one line per generation otherwise, nothing with --quiet.
struct Progress {
    quiet: bool,
    bar: Option<ProgressBar>,
    stop: Arc<AtomicBool>,
    started: Instant,
    evaluations_before: u64,
}

impl Progress {
    fn new(quiet: bool, stop: Arc<AtomicBool>) -> Self {
        Self {
            quiet,
            bar: None,
            stop,
            started: Instant::now(),
            evaluations_before: 0,
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

impl Observer for Progress {
    fn started(&mut self, run_id: RunId, resumed_at: u32, evaluations_before: u64) {
        self.evaluations_before = evaluations_before;
        if self.quiet {
            return;
        }
        if resumed_at > 0 {
            eprintln!(
                "run {run_id}: resuming at generation {resumed_at} (generations 0 to {} are recorded)",
                resumed_at - 1
            );
        } else {
            eprintln!("run {run_id}: evolving");
        }
        self.started = Instant::now();
        if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(0);
            let style = ProgressStyle::with_template(
                "{spinner} gen {pos} of 0..{len} [{bar:20}] {msg} ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
            bar.set_style(style);
            bar.set_position(u64::from(resumed_at));
            bar.enable_steady_tick(Duration::from_millis(200));
            self.bar = Some(bar);
        }
    }

    fn generation(&mut self, r: &GenerationReport<'_>) {
        if self.quiet {
            return;
        }
        let s = r.stats;
        let elapsed = self.started.elapsed().as_secs_f64().max(1e-9);
        let rate = s.evaluations.saturating_sub(self.evaluations_before) as f64 / elapsed;
        // Generations are numbered from 0 (the random first one) here as
        // everywhere: the bar runs from 0 to the last generation's number.
        match &self.bar {
            Some(bar) => {
                if let Some(last) = r.last_generation {
                    bar.set_length(u64::from(last));
                }
                bar.set_position(u64::from(s.generation));
                bar.set_message(format!(
                    "best {:+.3} mean {:+.3} {rate:.0} ev/s",
                    s.best, s.mean
                ));
            }
            None => {
                let of = r
                    .last_generation
                    .map(|last| format!(" of 0..{last}"))
                    .unwrap_or_default();
                eprintln!(
                    "gen {}{of}  best {:+.4}  mean {:+.4}  worst {:+.4}  {rate:.0} evals/s  evaluations {}",
                    s.generation, s.best, s.mean, s.worst, s.evaluations
                );
            }
        }
    }

    fn stop_requested(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }
}

/// "run 3: finished after 50 generations, 0 to 49 (12000 evaluations); best fitness 2.7900".
fn summary_line(outcome: &Outcome) -> String {
    let status = match outcome.status {
        RunStatus::Interrupted => "interrupted",
        _ => "finished",
    };
    format!(
        "run {}: {status} after {} ({} evaluations); best fitness {:.4}",
        outcome.run_id,
        generations_done(outcome.generations),
        outcome.evaluations,
        outcome.best_fitness,
    )
}

fn tell_how_to_watch(outcome: &Outcome, settings: &EvolveSettings, args: &EvolveArgs) {
    let seconds = settings.resolved_seconds();
    eprintln!(
        "{}\n  fitness = {}",
        summary_line(outcome),
        settings.build_task().fitness_description(),
    );
    let store = if args.store == Path::new("sinew.db") {
        String::new()
    } else {
        format!(" --store {}", args.store.display())
    };
    if outcome.status == RunStatus::Interrupted {
        eprintln!(
            "continue it with: sinew evolve --resume {}{store}",
            outcome.run_id
        );
    }
    // `sinew run` plays a creature file with its own muscles. A resumed run
    // has no file here, and a run with its own muscle settings plays them
    // only from the store: both are watched from the store.
    let custom_muscles = settings.contraction_time.is_some() || settings.force_caps.is_some();
    let creature = match &args.creature {
        Some(path) if !custom_muscles => path.display().to_string(),
        _ => {
            let why = if custom_muscles {
                "   (with the run's muscles)"
            } else {
                ""
            };
            eprintln!(
                "watch it:  sinew render --run {}{store} -o best.gif{why}",
                outcome.run_id
            );
            return;
        }
    };
    match &args.output {
        Some(out) => eprintln!(
            "watch it:  sinew run {creature} --program {} --seconds {seconds} --task {}",
            out.display(),
            settings.task
        ),
        None => eprintln!(
            "watch it:  sinew runs export --run {}{store} -o best.json && sinew run {creature} --program best.json --seconds {seconds} --task {}",
            outcome.run_id, settings.task
        ),
    }
}

/// `count` generations and their numbers (from 0): "50 generations, 0 to 49".
pub(crate) fn generations_done(count: u32) -> String {
    match count {
        0 => "0 generations".to_owned(),
        1 => "1 generation, generation 0".to_owned(),
        n => format!("{n} generations, 0 to {}", n - 1),
    }
}

/// The `--json` result object.
#[derive(Serialize)]
struct ResultJson<'a> {
    run_id: i64,
    status: String,
    creature: &'a str,
    task: &'a str,
    seconds: f64,
    max_tilt: sinew_core::Limit,
    max_froude: sinew_core::Limit,
    count_flight: bool,
    effort: f64,
    target_speed: Option<f64>,
    seed: u64,
    generations: u32,
    evaluations: u64,
    best_fitness: f64,
    best_program: &'a sinew_core::Program,
    /// The motion measures of the best program, played as the task plays it.
    best_motion: sinew_core::Motion,
    history: Vec<&'a sinew_store::GenerationStats>,
}

impl<'a> ResultJson<'a> {
    fn new(
        o: &'a Outcome,
        creature: &'a str,
        settings: &'a EvolveSettings,
        best_motion: sinew_core::Motion,
    ) -> Self {
        let scoring = settings.scoring();
        Self {
            run_id: o.run_id.0,
            status: o.status.to_string(),
            creature,
            task: settings.task.name(),
            seconds: settings.resolved_seconds(),
            max_tilt: scoring.max_tilt,
            max_froude: scoring.max_froude,
            count_flight: scoring.count_flight,
            effort: scoring.effort,
            target_speed: scoring.target_speed,
            seed: settings.seed,
            generations: o.generations,
            evaluations: o.evaluations,
            best_fitness: o.best_fitness,
            best_program: &o.best_program,
            best_motion,
            history: o.history.iter().map(|g| &g.stats).collect(),
        }
    }
}
