//! The JSON endpoints under `/api/` (documented in `docs/web.md`).

use axum::extract::rejection::{PathRejection, QueryRejection};
use axum::extract::{Path, Query, State};
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::{Json, Router};
use serde::{Deserialize, Serialize};
use sinew_core::{Creature, OpcodeTable, Program, Task};
use sinew_evolve::{EvolveSettings, best_generation};
use sinew_store::{GenerationRecord, RunDetail, RunId, RunSummary, Store};

use crate::creature::CreatureJson;
use crate::error::ApiError;
use crate::path::parse_run_id;
use crate::replay::{DEFAULT_FPS, Replay, replay};
use crate::state::{AppState, StoreState, blocking};

/// The `/api` routes.
pub(crate) fn routes() -> Router<AppState> {
    Router::new()
        .route("/api/runs", get(list_runs))
        .route("/api/changes", get(changes))
        .route("/api/runs/{id}", get(run_detail))
        .route("/api/runs/{id}/history", get(history))
        .route("/api/runs/{id}/creature", get(creature))
        .route("/api/runs/{id}/generations/{g}/program", get(program))
        .route("/api/runs/{id}/generations/{g}/replay", get(replay_frames))
        .route("/api/runs/{id}/generations/{g}/replay.gif", get(replay_gif))
        .route("/api/runs/{id}/generations/{g}/export/{file}", get(export))
}

/// A path with one id, as extracted (rejections become 400 with a JSON error).
type OneId = Result<Path<String>, PathRejection>;
/// A path with a run id and a generation.
type TwoIds = Result<Path<(String, String)>, PathRejection>;

pub(crate) fn path_error(e: &PathRejection) -> ApiError {
    ApiError::bad_request(format!("malformed path: {}", e.body_text()))
}

pub(crate) fn query_error(e: &QueryRejection, example: &str) -> ApiError {
    ApiError::bad_request(format!(
        "malformed query parameters: {}; for example `{example}`",
        e.body_text()
    ))
}

/// Which generation a path names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pick {
    /// A generation number.
    Number(u32),
    /// The generation with the highest best fitness (the earliest of equals).
    Best,
    /// The last recorded generation.
    Latest,
}

fn parse_generation(text: &str) -> Result<Pick, ApiError> {
    match text {
        "best" => Ok(Pick::Best),
        "latest" => Ok(Pick::Latest),
        _ => text.parse::<u32>().map(Pick::Number).map_err(|_| {
            ApiError::bad_request(format!(
                "`{text}` is not a generation: give a generation number such as `0`, \
                 or `best` or `latest`"
            ))
        }),
    }
}

/// One line of the run list, and the head of a run's detail.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct RunJson {
    run_id: i64,
    status: &'static str,
    creature: String,
    task: String,
    /// As a string: a `u64` can exceed what JavaScript numbers hold exactly.
    seed: String,
    generations_done: u32,
    /// Generations the run was asked for (`ga.termination.generations`), if its settings say.
    generations_planned: Option<u32>,
    best_fitness: Option<f64>,
    created_at: String,
    updated_at: String,
}

fn run_json(summary: &RunSummary, settings: Option<&EvolveSettings>) -> RunJson {
    RunJson {
        run_id: summary.run_id.0,
        status: summary.status.as_str(),
        creature: summary.creature_name.clone(),
        task: summary.task.clone(),
        seed: summary.seed.to_string(),
        generations_done: summary.generations_done,
        generations_planned: settings.and_then(|s| s.ga.termination.generations),
        best_fitness: summary.best_fitness,
        created_at: summary.created_at.clone(),
        updated_at: summary.updated_at.clone(),
    }
}

fn settings_of(detail: &RunDetail) -> Option<EvolveSettings> {
    EvolveSettings::from_stored_json(&detail.settings_json).ok()
}

/// `GET /api/runs`: every run, newest first; an empty list while the store does not exist.
async fn list_runs(State(state): State<AppState>) -> Result<Response, ApiError> {
    let (_, runs) = state
        .with_optional_store(|store| {
            let Some(store) = store else {
                return Ok(Vec::new());
            };
            let mut rows = Vec::new();
            for summary in store.list_runs()? {
                let detail = store.run(summary.run_id)?;
                rows.push(run_json(&summary, settings_of(&detail).as_ref()));
            }
            Ok(rows)
        })
        .await?;
    Ok(json(&runs))
}

#[derive(Serialize)]
struct ChangesJson {
    change: u64,
    state: &'static str,
    store: String,
    hint: Option<String>,
}

/// `GET /api/changes`: the store's change counter, for cheap polling.
async fn changes(State(state): State<AppState>) -> Result<Response, ApiError> {
    let (store_state, change) = state
        .with_optional_store(|store| store.map_or(Ok(0), |s| Ok(s.latest_change()?)))
        .await?;
    let path = state.store_path().display().to_string();
    let hint = match store_state {
        StoreState::Ready => None,
        StoreState::Missing => Some(format!(
            "the run store `{path}` does not exist yet; start a run with \
             `sinew evolve CREATURE.toml --store {path}` and it appears here"
        )),
        StoreState::Empty => Some(format!(
            "the run store `{path}` has no runs yet; start one with \
             `sinew evolve CREATURE.toml --store {path}`"
        )),
    };
    Ok(json(&ChangesJson {
        change,
        state: store_state.as_str(),
        store: path,
        hint,
    }))
}

#[derive(Serialize)]
struct DetailJson {
    #[serde(flatten)]
    run: RunJson,
    sinew_version: String,
    creature_hash: String,
    /// Simulated seconds of one evaluation.
    seconds: Option<f64>,
    /// What the fitness measures, with its unit.
    fitness_description: Option<&'static str>,
    /// The generation with the best fitness so far.
    best_generation: Option<u32>,
    /// The settings exactly as recorded (JSON).
    settings: serde_json::Value,
}

/// `GET /api/runs/{id}`.
async fn run_detail(State(state): State<AppState>, id: OneId) -> Result<Response, ApiError> {
    let Path(id) = id.map_err(|e| path_error(&e))?;
    let run_id = parse_run_id(&id)?;
    let detail = state
        .with_store(move |store| {
            let detail = store.run(run_id)?;
            let history = store.history(run_id)?;
            let settings = settings_of(&detail);
            let task = task_of(&detail).ok();
            Ok(DetailJson {
                run: run_json(&detail.summary, settings.as_ref()),
                sinew_version: detail.sinew_version.clone(),
                creature_hash: detail.creature_hash.clone(),
                seconds: task.as_ref().map(|t| t.seconds()),
                fitness_description: task.as_ref().map(|t| t.fitness_description()),
                best_generation: best_generation(&history).map(|g| g.stats.generation),
                settings: serde_json::from_str(&detail.settings_json)
                    .unwrap_or(serde_json::Value::Null),
            })
        })
        .await?;
    Ok(json(&detail))
}

/// `GET /api/runs/{id}/history`: per-generation statistics, in generation order.
async fn history(State(state): State<AppState>, id: OneId) -> Result<Response, ApiError> {
    let Path(id) = id.map_err(|e| path_error(&e))?;
    let run_id = parse_run_id(&id)?;
    let rows = state
        .with_store(move |store| {
            Ok(store
                .history(run_id)?
                .into_iter()
                .map(|g| g.stats)
                .collect::<Vec<_>>())
        })
        .await?;
    Ok(json(&rows))
}

/// `GET /api/runs/{id}/creature`: the run's creature, drawn at rest by the creature page.
async fn creature(State(state): State<AppState>, id: OneId) -> Result<Response, ApiError> {
    let Path(id) = id.map_err(|e| path_error(&e))?;
    let run_id = parse_run_id(&id)?;
    let body = state
        .with_store(move |store| {
            let detail = store.run(run_id)?;
            let creature = creature_of(&detail)?;
            Ok(CreatureJson::new(&creature, &detail.creature_text))
        })
        .await?;
    Ok(json(&body))
}

/// `GET /api/runs/{id}/generations/{g}/program`: the generation's best program file.
async fn program(State(state): State<AppState>, ids: TwoIds) -> Result<Response, ApiError> {
    let Path((id, g)) = ids.map_err(|e| path_error(&e))?;
    let run_id = parse_run_id(&id)?;
    let pick = parse_generation(&g)?;
    let (detail, record) = state
        .with_store(move |store| load_generation(store, run_id, pick))
        .await?;
    let program = program_of(&detail, &record)?;
    let mut response = json(&program);
    let name = format!(
        "{}-run{}-gen{}.json",
        file_stem(&detail.summary.creature_name),
        run_id,
        record.stats.generation
    );
    if let Ok(value) = HeaderValue::from_str(&format!("inline; filename=\"{name}\"")) {
        response
            .headers_mut()
            .insert(header::CONTENT_DISPOSITION, value);
    }
    Ok(response)
}

/// The query of the replay endpoints.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReplayQuery {
    /// Frames per second, `1..=120`. Default 30.
    fps: Option<u32>,
    /// Simulated seconds, `(0, 120]`. Default: the run's evaluation time.
    seconds: Option<f64>,
}

/// One line of a program listing.
#[derive(Serialize)]
struct ListingRow {
    /// Position in the program.
    index: usize,
    /// The op-code.
    opcode: u32,
    /// What it does (`nothing` for op-codes beyond the table).
    text: String,
    /// When it is first issued, s.
    t: f64,
}

#[derive(Serialize)]
struct ReplayJson {
    run_id: i64,
    generation: u32,
    /// The generation's best fitness as recorded by the run.
    recorded_fitness: f64,
    task: &'static str,
    fitness_description: &'static str,
    program: Program,
    listing: Vec<ListingRow>,
    #[serde(flatten)]
    replay: Replay,
}

/// `GET /api/runs/{id}/generations/{g}/replay?fps=30&seconds=5`: frames of the best program.
async fn replay_frames(
    State(state): State<AppState>,
    ids: TwoIds,
    query: Result<Query<ReplayQuery>, QueryRejection>,
) -> Result<Response, ApiError> {
    let Path((id, g)) = ids.map_err(|e| path_error(&e))?;
    let Query(query) = query.map_err(|e| query_error(&e, "?fps=30&seconds=5"))?;
    let run_id = parse_run_id(&id)?;
    let pick = parse_generation(&g)?;
    let (detail, record) = state
        .with_store(move |store| load_generation(store, run_id, pick))
        .await?;
    let body = blocking(move || {
        let creature = creature_of(&detail)?;
        let program = program_of(&detail, &record)?;
        let task = task_of(&detail)?;
        let fps = query.fps.unwrap_or(DEFAULT_FPS);
        let seconds = query.seconds.unwrap_or_else(|| task.seconds());
        let replay = replay(&creature, &program, task.as_ref(), fps, seconds)
            .map_err(|e| ApiError::bad_request(e.to_string()))?;
        let table = OpcodeTable::new(&creature);
        let opcode_hz = f64::from(creature.simulation().opcode_hz);
        let listing = program
            .opcodes
            .iter()
            .enumerate()
            .map(|(index, &opcode)| ListingRow {
                index,
                opcode,
                text: table.describe(opcode).to_owned(),
                t: (index as f64 + 1.0) / opcode_hz,
            })
            .collect();
        Ok(ReplayJson {
            run_id: run_id.0,
            generation: record.stats.generation,
            recorded_fitness: record.stats.best,
            task: task.name(),
            fitness_description: task.fitness_description(),
            program,
            listing,
            replay,
        })
    })
    .await?;
    Ok(json(&body))
}

/// Widest or tallest GIF the server renders, pixels: 1280.
const MAX_GIF_SIDE: u32 = 1280;
/// Longest GIF the server renders, simulated seconds: 60.
const MAX_GIF_SECONDS: f64 = 60.0;
/// Most pixels (width × height × frames) one GIF request may render: 250 million.
const MAX_GIF_PIXELS: f64 = 250.0e6;

/// The query of the GIF endpoint.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct GifQuery {
    /// Width, pixels, `16..=1280`. Default 640.
    width: Option<u32>,
    /// Height, pixels, `16..=1280`. Default 360.
    height: Option<u32>,
    /// Frames per second, `1..=50`. Default 30.
    fps: Option<u32>,
    /// Simulated seconds, `(0, 60]`. Default: the run's evaluation time.
    seconds: Option<f64>,
}

/// `GET /api/runs/{id}/generations/{g}/replay.gif?width=640&height=360&fps=30&seconds=5`:
/// the replay as an animated GIF, drawn by sinew-render.
async fn replay_gif(
    State(state): State<AppState>,
    ids: TwoIds,
    query: Result<Query<GifQuery>, QueryRejection>,
) -> Result<Response, ApiError> {
    let Path((id, g)) = ids.map_err(|e| path_error(&e))?;
    let Query(query) = query.map_err(|e| query_error(&e, "?width=640&height=360&fps=30"))?;
    let run_id = parse_run_id(&id)?;
    let pick = parse_generation(&g)?;
    let (detail, record) = state
        .with_store(move |store| load_generation(store, run_id, pick))
        .await?;
    let name = format!(
        "{}-run{}-gen{}.gif",
        file_stem(&detail.summary.creature_name),
        run_id,
        record.stats.generation
    );
    let bytes = blocking(move || {
        let creature = creature_of(&detail)?;
        let program = program_of(&detail, &record)?;
        let task = task_of(&detail)?;
        let defaults = sinew_render::RenderOptions::default();
        let options = sinew_render::RenderOptions::default()
            .size(
                query.width.unwrap_or(defaults.width),
                query.height.unwrap_or(defaults.height),
            )
            .fps(query.fps.unwrap_or(defaults.fps))
            .seconds(query.seconds.unwrap_or_else(|| task.seconds()));
        check_gif_limits(&options)?;
        sinew_render::render_gif(&creature, &program, &options).map_err(|e| {
            if e.is_invalid_input() {
                ApiError::bad_request(e.to_string())
            } else {
                ApiError::internal(e.to_string())
            }
        })
    })
    .await?;
    let mut response = (
        [(header::CONTENT_TYPE, HeaderValue::from_static("image/gif"))],
        bytes,
    )
        .into_response();
    crate::respond::no_store(&mut response);
    if let Ok(value) = HeaderValue::from_str(&format!("inline; filename=\"{name}\"")) {
        response
            .headers_mut()
            .insert(header::CONTENT_DISPOSITION, value);
    }
    Ok(response)
}

/// Query of the export endpoint.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExportQuery {
    /// Keyframes per second, `1..=500`. Default 60.
    fps: Option<u32>,
    /// Simulated seconds, `(0, 60]`. Default: the run's evaluation time (10 with `cycle`).
    seconds: Option<f64>,
    /// `true`: one loopable cycle of the gait.
    cycle: Option<bool>,
    /// `true`: the root motion removed.
    in_place: Option<bool>,
}

/// `GET /api/runs/{id}/generations/{g}/export/{name}.glb|.gltf|.json?fps=60&cycle=true&in_place=false`:
/// the generation's best program as `sinew export` writes it (format from the name's extension).
async fn export(
    State(state): State<AppState>,
    path: Result<Path<(String, String, String)>, PathRejection>,
    query: Result<Query<ExportQuery>, QueryRejection>,
) -> Result<Response, ApiError> {
    let Path((id, g, file)) = path.map_err(|e| path_error(&e))?;
    let Query(query) = query.map_err(|e| query_error(&e, "?fps=60&cycle=true"))?;
    let run_id = parse_run_id(&id)?;
    let pick = parse_generation(&g)?;
    let format = match file.rsplit_once('.').map(|(_, ext)| ext) {
        Some("glb") => "glb",
        Some("gltf") => "gltf",
        Some("json") => "json",
        _ => {
            return Err(ApiError::bad_request(format!(
                "`{file}` does not end in .glb, .gltf or .json: the extension picks the format"
            )));
        }
    };
    if let Some(s) = query.seconds {
        if !(s.is_finite() && s > 0.0 && s <= 60.0) {
            return Err(ApiError::bad_request(format!(
                "seconds must be greater than 0 and at most 60, not {s}"
            )));
        }
    }
    let (detail, record) = state
        .with_store(move |store| load_generation(store, run_id, pick))
        .await?;
    let bytes = blocking(move || {
        let creature = creature_of(&detail)?;
        let program = program_of(&detail, &record)?;
        let task = task_of(&detail)?;
        let cycle = query.cycle.unwrap_or(false);
        let seconds = query.seconds.unwrap_or(if cycle {
            task.seconds().max(10.0)
        } else {
            task.seconds()
        });
        let options = sinew_export::ExportOptions {
            seconds,
            fps: query.fps.unwrap_or(60),
            cycle,
            in_place: query.in_place.unwrap_or(false),
            tilt_gate: task.tilt_gate(),
            allow_still: false,
        };
        let bad = |e: sinew_export::ExportError| match e {
            sinew_export::ExportError::Encode(_) => ApiError::internal(e.to_string()),
            _ => ApiError::bad_request(e.to_string()),
        };
        let animation = sinew_export::record(&creature, &program, &options).map_err(bad)?;
        let gltf = sinew_export::GltfOptions::default();
        match format {
            "glb" => sinew_export::to_glb(&animation, gltf),
            "gltf" => sinew_export::to_gltf(&animation, gltf).map(String::into_bytes),
            _ => sinew_export::to_json(&animation).map(String::into_bytes),
        }
        .map_err(bad)
    })
    .await?;
    let content_type = match format {
        "glb" => "model/gltf-binary",
        "gltf" => "model/gltf+json",
        _ => "application/json",
    };
    let mut response = (
        [(header::CONTENT_TYPE, HeaderValue::from_static(content_type))],
        bytes,
    )
        .into_response();
    crate::respond::no_store(&mut response);
    let name = file_stem(
        file.rsplit_once('.')
            .map_or(file.as_str(), |(stem, _)| stem),
    );
    if let Ok(value) = HeaderValue::from_str(&format!("attachment; filename=\"{name}.{format}\"")) {
        response
            .headers_mut()
            .insert(header::CONTENT_DISPOSITION, value);
    }
    Ok(response)
}

/// Refuses GIFs too big for one request, before any work.
fn check_gif_limits(options: &sinew_render::RenderOptions) -> Result<(), ApiError> {
    if options.width > MAX_GIF_SIDE || options.height > MAX_GIF_SIDE {
        return Err(ApiError::bad_request(format!(
            "a GIF of {}x{} pixels is too big: width and height must each be at most \
             {MAX_GIF_SIDE} pixels (for example width=640&height=360)",
            options.width, options.height
        )));
    }
    if !(options.seconds.is_finite() && options.seconds > 0.0 && options.seconds <= MAX_GIF_SECONDS)
    {
        return Err(ApiError::bad_request(format!(
            "seconds is {}, but a GIF must last more than 0 and at most {MAX_GIF_SECONDS} s",
            options.seconds
        )));
    }
    let frames = options.seconds * f64::from(options.fps) + 1.0;
    let pixels = f64::from(options.width) * f64::from(options.height) * frames;
    if pixels > MAX_GIF_PIXELS {
        return Err(ApiError::bad_request(format!(
            "that GIF would draw {pixels:.0} pixels (width × height × frames), more than the \
             {MAX_GIF_PIXELS:.0} one request may; lower the size, the frame rate or the seconds"
        )));
    }
    Ok(())
}

/// Reads the generation a path picks, with its run.
fn load_generation(
    store: &Store,
    run_id: RunId,
    pick: Pick,
) -> Result<(RunDetail, GenerationRecord), ApiError> {
    let detail = store.run(run_id)?;
    let record = match pick {
        Pick::Number(n) => store.generation(run_id, n)?,
        Pick::Best | Pick::Latest => {
            let history = store.history(run_id)?;
            let found = if pick == Pick::Best {
                best_generation(&history).cloned()
            } else {
                history.last().cloned()
            };
            found.ok_or_else(|| {
                ApiError::not_found(format!(
                    "run {run_id} has no generation recorded yet; wait for its first generation"
                ))
            })?
        }
    };
    Ok((detail, record))
}

/// The run's creature as the run played it: [`sinew_evolve::stored_creature`] (the text
/// recorded with it, with its settings' muscles).
pub(crate) fn creature_of(detail: &RunDetail) -> Result<Creature, ApiError> {
    sinew_evolve::stored_creature(detail).map_err(|e| {
        ApiError::internal(format!(
            "the creature recorded with run {} cannot be read by this sinew: {e}",
            detail.summary.run_id
        ))
    })
}

/// A generation's best program, parsed from the JSON recorded with it.
fn program_of(detail: &RunDetail, record: &GenerationRecord) -> Result<Program, ApiError> {
    Program::from_json(&record.best_program_json).map_err(|e| {
        ApiError::internal(format!(
            "the best program recorded for generation {} of run {} cannot be read: {e}",
            record.stats.generation, detail.summary.run_id
        ))
    })
}

/// The run's task with its evaluation time and scoring, from its recorded settings (or its task
/// name): [`sinew_evolve::stored_task`], the one home of that rule.
pub(crate) fn task_of(detail: &RunDetail) -> Result<Box<dyn Task>, ApiError> {
    sinew_evolve::stored_task(detail).map_err(|e| ApiError::internal(e.to_string()))
}

/// A creature name reduced to characters safe in a file name.
fn file_stem(name: &str) -> String {
    let stem: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .take(60)
        .collect();
    if stem.is_empty() {
        "creature".to_owned()
    } else {
        stem
    }
}

/// A JSON response that is never cached (the store changes under it).
pub(crate) fn json<T: Serialize>(value: &T) -> Response {
    let mut response = Json(value).into_response();
    crate::respond::no_store(&mut response);
    response
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generations_parse() {
        assert_eq!(parse_generation("0").ok(), Some(Pick::Number(0)));
        assert_eq!(parse_generation("best").ok(), Some(Pick::Best));
        assert_eq!(parse_generation("latest").ok(), Some(Pick::Latest));
        for bad in ["-1", "x", "", "1.5", "99999999999"] {
            let e = parse_generation(bad).expect_err(bad);
            assert_eq!(e.status, axum::http::StatusCode::BAD_REQUEST);
        }
    }

    #[test]
    fn file_stems_are_safe() {
        assert_eq!(file_stem("inch worm/../x"), "inch_worm____x");
        assert_eq!(file_stem(""), "creature");
    }
}
