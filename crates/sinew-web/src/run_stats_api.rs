//! The statistics endpoints: a run's percentiles, histograms and program length per generation
//! (`/api/runs/{id}/stats`), and the motion measures of each generation's best program
//! (`/api/runs/{id}/measures`), computed by sinew-evolve's statistics, as `sinew plot` draws them.

use axum::Router;
use axum::extract::rejection::{PathRejection, QueryRejection};
use axum::extract::{Path, Query, State};
use axum::response::Response;
use axum::routing::get;
use serde::{Deserialize, Serialize};
use sinew_evolve::{
    GenerationMeasures, MAX_MEASURED, MAX_MEASURED_STEPS, PERCENTILES, RunStats, StatsError,
    measure_generations, pick_generations, steps_per_replay, stored_creature, stored_task,
};

use crate::api::{json, path_error, query_error};
use crate::error::ApiError;
use crate::path::parse_run_id;
use crate::state::{AppState, blocking};

/// The statistics routes.
pub(crate) fn routes() -> Router<AppState> {
    Router::new()
        .route("/api/runs/{id}/stats", get(stats))
        .route("/api/runs/{id}/measures", get(measures))
}

/// What `GET /api/runs/{id}/stats` answers.
#[derive(Serialize)]
struct StatsJson {
    run_id: i64,
    /// The percentiles each generation has (`p10`, `p50`, `p90`).
    percentiles: [f64; 3],
    /// Why some or all generations have no distribution, or `null`.
    note: Option<String>,
    #[serde(flatten)]
    stats: RunStats,
}

/// `GET /api/runs/{id}/stats`: every generation's percentiles, best/mean/median/worst, program
/// length and fitness histogram on the run's bins.
async fn stats(
    State(state): State<AppState>,
    id: Result<Path<String>, PathRejection>,
) -> Result<Response, ApiError> {
    let Path(id) = id.map_err(|e| path_error(&e))?;
    let run_id = parse_run_id(&id)?;
    let history = state
        .with_store(move |store| Ok(store.history(run_id)?))
        .await?;
    let body = blocking(move || {
        let stats = RunStats::new(&history);
        Ok(StatsJson {
            run_id: run_id.0,
            percentiles: PERCENTILES,
            note: stats.missing_note(),
            stats,
        })
    })
    .await?;
    Ok(json(&body))
}

/// The query of the measures endpoint.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct MeasuresQuery {
    /// Replay every Nth generation (and the last), `>= 1`. Default: the smallest within the limit.
    every: Option<u32>,
}

/// What `GET /api/runs/{id}/measures` answers.
#[derive(Serialize)]
struct MeasuresJson {
    run_id: i64,
    task: &'static str,
    /// Simulated seconds of each replay: the run's evaluation time.
    seconds: f64,
    /// Generations recorded.
    generations: usize,
    /// The spacing of the replayed generations (the `every` asked for, or the one chosen).
    every: u32,
    /// Most generations one request replays.
    max_generations: usize,
    /// Most physics steps one request takes in all.
    max_steps: u64,
    /// The measures, in generation order.
    measured: Vec<GenerationMeasures>,
}

/// `GET /api/runs/{id}/measures?every=N`: the motion measures of each generation's best
/// program, replayed as the run's task scores it, at most [`MAX_MEASURED`] generations and
/// [`MAX_MEASURED_STEPS`] physics steps per request.
async fn measures(
    State(state): State<AppState>,
    id: Result<Path<String>, PathRejection>,
    query: Result<Query<MeasuresQuery>, QueryRejection>,
) -> Result<Response, ApiError> {
    let Path(id) = id.map_err(|e| path_error(&e))?;
    let Query(query) = query.map_err(|e| query_error(&e, "?every=5"))?;
    let run_id = parse_run_id(&id)?;
    let (detail, history) = state
        .with_store(move |store| Ok((store.run(run_id)?, store.history(run_id)?)))
        .await?;
    let body = blocking(move || {
        let creature = stored_creature(&detail).map_err(stats_error)?;
        let task = stored_task(&detail).map_err(stats_error)?;
        let steps = steps_per_replay(&creature, task.as_ref());
        let picked = pick_generations(&history, query.every, steps, true).map_err(stats_error)?;
        let every = match (query.every, picked.as_slice()) {
            (Some(e), _) => e,
            (None, [a, b, ..]) => history[*b].stats.generation - history[*a].stats.generation,
            (None, _) => 1,
        };
        let measured = measure_generations(&creature, task.as_ref(), &history, &picked)
            .map_err(stats_error)?;
        Ok(MeasuresJson {
            run_id: run_id.0,
            task: task.name(),
            seconds: task.seconds(),
            generations: history.len(),
            every,
            max_generations: MAX_MEASURED,
            max_steps: MAX_MEASURED_STEPS,
            measured,
        })
    })
    .await?;
    Ok(json(&body))
}

/// A request asking too much is the client's (400); a record this build cannot read is ours (500).
fn stats_error(e: StatsError) -> ApiError {
    match e {
        StatsError::EveryZero | StatsError::TooMany { .. } => ApiError::bad_request(e.to_string()),
        StatsError::Creature { .. } | StatsError::Task { .. } | StatsError::Program { .. } => {
            ApiError::internal(e.to_string())
        }
    }
}
