//! `sinew runs list|show|export`, and the store helpers shared with `evolve`.

use std::path::Path;

use serde::Serialize;
use sinew_store::{RunId, Store, StoreError};

use super::{json_line, print_out};
use crate::cli::RunsCommand;
use crate::error::{CliError, CliResult};

/// Opens the store: read-write (created if missing) for `evolve`, read-only for reading commands.
pub fn open_store(path: &Path, read_only: bool) -> CliResult<Store> {
    if read_only {
        Store::open_read_only(path)
    } else {
        Store::open(path)
    }
    .map_err(store_error)
}

/// Maps store errors: the user's file or id is wrong (exit 2) or something else failed (exit 1).
pub fn store_error(e: StoreError) -> CliError {
    match e {
        StoreError::NotAStore { .. }
        | StoreError::TooNew { .. }
        | StoreError::NotFound { .. }
        | StoreError::Uninitialized { .. }
        | StoreError::UnknownRun { .. }
        | StoreError::UnknownGeneration { .. }
        | StoreError::NeedsUpgrade { .. } => CliError::input(e.to_string(), None),
        other => CliError::failure(other.to_string()),
    }
}

/// Parses a run id, with a clear message.
pub fn parse_run_id(text: &str) -> CliResult<RunId> {
    // The parse error says what a run id is and where to find one.
    text.trim()
        .parse::<RunId>()
        .map_err(|e| CliError::input(e.to_string(), None))
}

#[derive(Serialize)]
struct RunJson<'a> {
    run_id: i64,
    status: String,
    creature: &'a str,
    task: &'a str,
    seed: u64,
    generations_done: u32,
    best_fitness: Option<f64>,
    created_at: &'a str,
    updated_at: &'a str,
}

fn run_json(s: &sinew_store::RunSummary) -> RunJson<'_> {
    RunJson {
        run_id: s.run_id.0,
        status: s.status.to_string(),
        creature: &s.creature_name,
        task: &s.task,
        seed: s.seed,
        generations_done: s.generations_done,
        best_fitness: s.best_fitness,
        created_at: &s.created_at,
        updated_at: &s.updated_at,
    }
}

pub fn run(command: &RunsCommand) -> CliResult {
    match command {
        RunsCommand::List { store, json } => list(store, *json),
        RunsCommand::Show { run, store, json } => show(&parse_run_id(run.id())?, store, *json),
        RunsCommand::Export {
            run,
            store,
            best: _,
            history,
            output,
        } => export(&parse_run_id(run.id())?, store, !*history, output),
    }
}

fn list(path: &Path, json: bool) -> CliResult {
    let store = open_store(path, true)?;
    let runs = store.list_runs().map_err(store_error)?;
    if json {
        let rows: Vec<RunJson<'_>> = runs.iter().map(run_json).collect();
        return print_out(&json_line(&rows)?);
    }
    if runs.is_empty() {
        eprintln!(
            "no runs in {} yet; start one with `sinew evolve CREATURE.toml`",
            path.display()
        );
        return Ok(());
    }
    let mut out = format!(
        "{:>4}  {:<12} {:<16} {:<5} {:>5}  {:>10}  {}\n",
        "run", "status", "creature", "task", "gens", "best", "updated"
    );
    for r in &runs {
        out.push_str(&format!(
            "{:>4}  {:<12} {:<16} {:<5} {:>5}  {:>10}  {}\n",
            r.run_id.0,
            r.status.to_string(),
            r.creature_name,
            r.task,
            r.generations_done,
            r.best_fitness
                .map_or_else(|| "-".to_owned(), |b| format!("{b:.4}")),
            r.updated_at,
        ));
    }
    print_out(&out)
}

#[derive(Serialize)]
struct ShowJson<'a> {
    #[serde(flatten)]
    run: RunJson<'a>,
    creature_hash: &'a str,
    sinew_version: &'a str,
    settings: serde_json::Value,
    /// The motion measures of the run's best program, played as its task plays it.
    best_motion: Option<sinew_core::Motion>,
    history: &'a [sinew_store::GenerationRecord],
}

/// The run's scoring in words and its best program's evaluation, when its
/// settings, creature and best program can be read (a run from an older
/// or newer sinew may not have them).
fn best_evaluation(
    detail: &sinew_store::RunDetail,
    history: &[sinew_store::GenerationRecord],
) -> Option<(String, sinew_core::Evaluation)> {
    let settings: sinew_evolve::EvolveSettings =
        serde_json::from_str(&detail.settings_json).ok()?;
    let creature = sinew_evolve::stored_creature(detail).ok()?;
    let best = sinew_evolve::best_generation(history)?;
    let program = sinew_core::Program::from_json(&best.best_program_json).ok()?;
    let evaluation =
        sinew_core::evaluate(&creature, &program.opcodes, settings.build_task().as_ref());
    Some((super::report_text::describe(&settings), evaluation))
}

fn show(run_id: &RunId, path: &Path, json: bool) -> CliResult {
    let store = open_store(path, true)?;
    let detail = store.run(*run_id).map_err(store_error)?;
    let history = store.history(*run_id).map_err(store_error)?;
    let settings: serde_json::Value = serde_json::from_str(&detail.settings_json)
        .map_err(|e| CliError::failure(format!("stored settings are not JSON: {e}")))?;
    let best = best_evaluation(&detail, &history);
    if json {
        return print_out(&json_line(&ShowJson {
            run: run_json(&detail.summary),
            creature_hash: &detail.creature_hash,
            sinew_version: &detail.sinew_version,
            settings,
            best_motion: best.as_ref().map(|(_, e)| e.report.motion),
            history: &history,
        })?);
    }
    let s = &detail.summary;
    let mut out = format!(
        "run {}: {} {} ({}), seed {}, {} generations, created {}, sinew {}\ncreature hash {}\nsettings: {}\n\n{:>5} {:>10} {:>10} {:>10} {:>10} {:>8} {:>6} {:>8}\n",
        s.run_id,
        s.creature_name,
        s.task,
        s.status,
        s.seed,
        s.generations_done,
        s.created_at,
        detail.sinew_version,
        detail.creature_hash,
        detail.settings_json,
        "gen",
        "best",
        "mean",
        "median",
        "worst",
        "length",
        "unique",
        "evals"
    );
    for g in &history {
        out.push_str(&format!(
            "{:>5} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>8.1} {:>6} {:>8}\n",
            g.stats.generation,
            g.stats.best,
            g.stats.mean,
            g.stats.median,
            g.stats.worst,
            g.stats.mean_length,
            g.stats.diversity,
            g.stats.evaluations
        ));
    }
    if let Some((scoring, evaluation)) = &best {
        out.push_str(&format!(
            "\nscored with {scoring}\nthe best program (fitness {:.4}) moves like this:\n{}",
            evaluation.fitness,
            super::report_text::motion_text(&evaluation.report.motion)
        ));
    }
    print_out(&out)
}

fn export(run_id: &RunId, path: &Path, best: bool, output: &Path) -> CliResult {
    let store = open_store(path, true)?;
    let text = if best {
        let history = store.history(*run_id).map_err(store_error)?;
        let best = sinew_evolve::best_generation(&history)
            .ok_or_else(|| CliError::input(format!("run {run_id} has no generations yet"), None))?;
        best.best_program_json.clone() + "\n"
    } else {
        store.history_csv(*run_id).map_err(store_error)?
    };
    std::fs::write(output, text).map_err(|e| {
        CliError::input(
            format!("could not write `{}`: {e}", output.display()),
            Some("check that the folder exists and is writable".to_owned()),
        )
    })
}
