//! The evolve endpoints: the defaults a form shows, starting a run with the options
//! `sinew evolve` takes, the queue, stop and resume.
//!
//! Options become settings through [`SettingsOptions::apply`], the rule `sinew evolve` and
//! Python use, on the same defaults, so a run started here is the run `sinew evolve` starts
//! with the same options (tested bit for bit in the CLI's tests).

use axum::Router;
use axum::extract::rejection::PathRejection;
use axum::extract::{Path, Query, State};
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use serde::{Deserialize, Serialize};
use sinew_core::{Creature, TaskKind};
use sinew_evolve::{
    ApplyError, EvolveSettings, Grounds, OptionScope, OptionSpec, SettingsOptions, TerrainSpec,
};
use sinew_store::RunStatus;

use crate::api::json;
use crate::editor::{EXAMPLES, check_file_name};
use crate::error::ApiError;
use crate::jobs::Work;
use crate::path::parse_run_id;
use crate::state::{AppState, blocking};
use crate::write::{JsonBody, require_edit};

/// The example terrain files, embedded, by name (`--terrain` takes them as files).
pub(crate) const TERRAINS: &[(&str, &str)] = &[
    (
        "course",
        include_str!("../../../examples/terrains/course.toml"),
    ),
    (
        "ledges",
        include_str!("../../../examples/terrains/ledges.toml"),
    ),
    (
        "rough",
        include_str!("../../../examples/terrains/rough.toml"),
    ),
    (
        "stairs_down",
        include_str!("../../../examples/terrains/stairs_down.toml"),
    ),
    (
        "stairs_up",
        include_str!("../../../examples/terrains/stairs_up.toml"),
    ),
];

/// The evolve routes.
pub(crate) fn routes() -> Router<AppState> {
    Router::new()
        .route("/api/evolve/defaults", get(defaults))
        .route("/api/jobs", get(list_jobs).post(start))
        .route("/api/jobs/{id}/stop", post(stop))
        .route("/api/runs/{id}/stop", post(stop_run))
        .route("/api/runs/{id}/resume", post(resume))
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DefaultsQuery {
    task: Option<String>,
}

/// The options a run of a task gets when none is given, and the form that asks for them.
#[derive(Serialize)]
struct DefaultsJson {
    /// Every option's value when not given ([`SettingsOptions::of`]), a key
    /// per option; `null` where there is none (no speed target).
    #[serde(flatten)]
    defaults: SettingsOptions,
    /// The four mutation rates' lowest and highest (the `mutation` option sets all four).
    mutation_range: [f64; 2],
    /// The options a run started here may set, in order: every option of
    /// [`SettingsOptions::LIST`] but the worker threads, which are the server's.
    options: Vec<&'static OptionSpec>,
    /// The terrains a run may be evaluated on: `flat` and the example terrain files.
    terrains: Vec<&'static str>,
}

/// `GET /api/evolve/defaults?task=walk`: what each option is when not given,
/// and the list of options the evolve form shows.
async fn defaults(
    query: Result<Query<DefaultsQuery>, axum::extract::rejection::QueryRejection>,
) -> Result<Response, ApiError> {
    let Query(query) = query.map_err(|e| {
        ApiError::bad_request(format!(
            "malformed query parameters: {}; for example `?task=walk`",
            e.body_text()
        ))
    })?;
    let mut s = EvolveSettings::default();
    if let Some(task) = &query.task {
        s.task = task
            .parse::<TaskKind>()
            .map_err(|e| ApiError::bad_request(e.to_string()))?;
    }
    let m = &s.ga.mutation;
    let rates = [m.insert, m.remove, m.replace, m.swap];
    Ok(json(&DefaultsJson {
        defaults: SettingsOptions::of(&s),
        mutation_range: [
            rates.iter().copied().fold(f64::INFINITY, f64::min),
            rates.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ],
        options: SettingsOptions::LIST
            .iter()
            .filter(|o| o.scope != OptionScope::Machine)
            .collect(),
        terrains: std::iter::once("flat")
            .chain(TERRAINS.iter().map(|(n, _)| *n))
            .collect(),
    }))
}

/// The creature of a new run: one of the three.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CreatureChoice {
    /// An example's name.
    example: Option<String>,
    /// A file of the creatures folder.
    file: Option<String>,
    /// A whole creature file.
    text: Option<String>,
}

/// The body of `POST /api/jobs`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StartRequest {
    creature: CreatureChoice,
    /// The options, named as `sinew evolve`'s flags (`population`, `max_tilt`, ...).
    #[serde(default)]
    options: SettingsOptions,
    /// Terrains by name (`flat` or an example terrain), as `--terrain`; empty: the creature's own.
    #[serde(default)]
    terrains: Vec<String>,
}

/// `GET /api/jobs`: every evolution this server ran or queued, newest first.
async fn list_jobs(State(state): State<AppState>) -> Response {
    #[derive(Serialize)]
    struct JobsJson {
        allow_edit: bool,
        jobs: Vec<crate::jobs::JobJson>,
    }
    json(&JobsJson {
        allow_edit: state.allow_edit(),
        jobs: state.jobs().list(),
    })
}

fn unprocessable(message: String) -> ApiError {
    ApiError::with_status(StatusCode::UNPROCESSABLE_ENTITY, message)
}

fn option_error(e: &ApplyError) -> ApiError {
    match e {
        // A settings problem that names the option already (`population` must be >= 2).
        ApplyError::Option(o) if o.problem.contains(&format!("`{}`", o.option)) => {
            unprocessable(o.problem.clone())
        }
        ApplyError::Option(o) if o.help.is_empty() => {
            unprocessable(format!("{}: {}", o.option, o.problem))
        }
        ApplyError::Option(o) => unprocessable(format!("{}: {} ({})", o.option, o.problem, o.help)),
        ApplyError::Settings(s) => unprocessable(format!("invalid setting: {s}")),
    }
}

/// The settings `sinew evolve` would use with these options and terrains.
fn settings_for(
    options: &SettingsOptions,
    terrains: &[String],
) -> Result<EvolveSettings, ApiError> {
    let terrains = terrains
        .iter()
        .map(|name| {
            if name == "flat" {
                return Ok(TerrainSpec::flat());
            }
            TERRAINS
                .iter()
                .find(|(n, _)| n == name)
                .map(|(n, text)| TerrainSpec {
                    name: (*n).to_owned(),
                    toml: (*text).to_owned(),
                })
                .ok_or_else(|| {
                    unprocessable(format!(
                        "there is no terrain `{name}`: choose flat or one of {}",
                        TERRAINS
                            .iter()
                            .map(|(n, _)| *n)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ))
                })
        })
        .collect::<Result<_, _>>()?;
    let mut s = EvolveSettings {
        terrains,
        ..EvolveSettings::default()
    };
    options.apply(&mut s).map_err(|e| option_error(&e))?;
    Ok(s)
}

/// `POST /api/jobs`: queues a new run. Everything is checked first (creature, options,
/// terrains), so a request that is answered 202 starts a run that can start.
async fn start(
    State(state): State<AppState>,
    JsonBody(request): JsonBody<StartRequest>,
) -> Result<Response, ApiError> {
    require_edit(&state)?;
    let creature_text = match (
        request.creature.example,
        request.creature.file,
        request.creature.text,
    ) {
        (Some(name), None, None) => EXAMPLES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| (*t).to_owned())
            .ok_or_else(|| unprocessable(format!("there is no example creature `{name}`")))?,
        (None, Some(file), None) => {
            check_file_name(&file)?;
            let dir = state
                .creatures_dir()
                .map(std::path::Path::to_owned)
                .ok_or_else(|| {
                    unprocessable(
                        "this server has no creatures folder: start it with `--creatures DIR`"
                            .to_owned(),
                    )
                })?;
            blocking(move || {
                std::fs::read_to_string(dir.join(&file)).map_err(|e| {
                    unprocessable(format!("cannot read the creature file `{file}`: {e}"))
                })
            })
            .await?
        }
        (None, None, Some(text)) => text,
        _ => {
            return Err(ApiError::bad_request(
                "give the creature as exactly one of `example`, `file` or `text`",
            ));
        }
    };
    let settings = settings_for(&request.options, &request.terrains)?;
    let (name, settings) = blocking(move || {
        let creature = Creature::from_toml(&creature_text).map_err(|e| {
            unprocessable(format!(
                "the creature is not valid: {e}; open it in the editor to see every problem"
            ))
        })?;
        Grounds::new(&creature, &settings).map_err(|e| unprocessable(e.to_string()))?;
        Ok((creature.name().to_owned(), (creature_text, settings)))
    })
    .await?;
    let (creature_text, settings) = settings;
    let planned = settings.ga.termination.generations;
    let job = state.jobs().submit(
        Work::Start {
            creature_text,
            settings: Box::new(settings),
        },
        name,
        planned,
    )?;
    Ok((StatusCode::ACCEPTED, json(&job)).into_response())
}

/// `POST /api/jobs/{id}/stop`: stop after the current generation (a queued job is dropped).
async fn stop(
    State(state): State<AppState>,
    id: Result<Path<String>, PathRejection>,
) -> Result<Response, ApiError> {
    require_edit(&state)?;
    let Path(id) = id.map_err(|e| ApiError::bad_request(e.body_text()))?;
    let id: u64 = id
        .parse()
        .map_err(|_| ApiError::bad_request(format!("`{id}` is not a job number")))?;
    let job = state
        .jobs()
        .stop(id)
        .ok_or_else(|| ApiError::not_found(format!("there is no job {id} on this server")))?;
    Ok(json(&job))
}

/// `POST /api/runs/{id}/stop`: stop the job that records this run.
async fn stop_run(
    State(state): State<AppState>,
    id: Result<Path<String>, PathRejection>,
) -> Result<Response, ApiError> {
    require_edit(&state)?;
    let Path(id) = id.map_err(|e| ApiError::bad_request(e.body_text()))?;
    let run_id = parse_run_id(&id)?;
    let job = state.jobs().stop_run(run_id).ok_or_else(|| {
        ApiError::with_status(
            StatusCode::CONFLICT,
            format!(
                "run {run_id} is not being evolved by this server; a run started by \
                 `sinew evolve` stops with Ctrl-C in its terminal"
            ),
        )
    })?;
    Ok(json(&job))
}

/// `POST /api/runs/{id}/resume`: queue an interrupted run to continue where it stopped.
async fn resume(
    State(state): State<AppState>,
    id: Result<Path<String>, PathRejection>,
) -> Result<Response, ApiError> {
    require_edit(&state)?;
    let Path(id) = id.map_err(|e| ApiError::bad_request(e.body_text()))?;
    let run_id = parse_run_id(&id)?;
    if state.jobs().busy_with(run_id) {
        return Err(ApiError::with_status(
            StatusCode::CONFLICT,
            format!("run {run_id} is already queued or running here"),
        ));
    }
    let detail = state.with_store(move |s| Ok(s.run(run_id)?)).await?;
    if detail.summary.status != RunStatus::Interrupted {
        return Err(ApiError::with_status(
            StatusCode::CONFLICT,
            format!(
                "run {run_id} is {}, so there is nothing to resume: only an interrupted run continues",
                detail.summary.status.as_str()
            ),
        ));
    }
    let planned: Option<u32> = serde_json::from_str::<EvolveSettings>(&detail.settings_json)
        .ok()
        .and_then(|s| s.ga.termination.generations);
    let job = state
        .jobs()
        .submit(Work::Resume(run_id), detail.summary.creature_name, planned)?;
    Ok((StatusCode::ACCEPTED, json(&job)).into_response())
}
