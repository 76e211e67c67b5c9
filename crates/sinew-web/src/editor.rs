//! The creature editor's endpoints: open a file, check a document as `sinew check` does, drop
//! the body for a passive preview, and save into the creatures folder.
//!
//! Checking uses sinew-core's own reader ([`Creature::from_toml`]), so the editor shows exactly
//! the problems `sinew check` prints, each with the part of the file it concerns. Saving writes
//! only plain `.toml` names directly inside the folder given with `--creatures`, through a
//! temporary file renamed into place, and only a creature that reads back without a problem.

use std::io::Write;
use std::path::{Path, PathBuf};

use axum::Router;
use axum::extract::rejection::QueryRejection;
use axum::extract::{Query, State};
use axum::http::StatusCode;
use axum::response::Response;
use axum::routing::{get, post};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value as Json};
use sinew_core::{Creature, CreatureError, Limit, Program, Scoring, TaskKind};

use crate::api::{creature_of, json};
use crate::creature::CreatureJson;
use crate::document::{self, PartMap, PartRef};
use crate::error::ApiError;
use crate::path::parse_run_id;
use crate::replay::{DEFAULT_FPS, replay};
use crate::state::{AppState, blocking};
use crate::write::{JsonBody, require_edit};

/// The example creatures, embedded: the editor opens them on any machine.
pub(crate) const EXAMPLES: &[(&str, &str)] = &[
    (
        "biped",
        include_str!("../../../examples/creatures/biped.toml"),
    ),
    (
        "caterpillar",
        include_str!("../../../examples/creatures/caterpillar.toml"),
    ),
    (
        "hopper",
        include_str!("../../../examples/creatures/hopper.toml"),
    ),
    (
        "inchworm",
        include_str!("../../../examples/creatures/inchworm.toml"),
    ),
    (
        "quadruped",
        include_str!("../../../examples/creatures/quadruped.toml"),
    ),
    (
        "star",
        include_str!("../../../examples/creatures/star.toml"),
    ),
    (
        "torsion_crawler",
        include_str!("../../../examples/creatures/torsion_crawler.toml"),
    ),
    (
        "wall_climber",
        include_str!("../../../examples/creatures/wall_climber.toml"),
    ),
];

/// Longest drop preview, simulated seconds: 20.
pub const MAX_DROP_SECONDS: f64 = 20.0;
/// Drop preview length when not asked, simulated seconds: 3.
pub const DEFAULT_DROP_SECONDS: f64 = 3.0;
/// Longest creature file name the editor saves, characters: 100.
const MAX_FILE_NAME: usize = 100;

/// The editor routes.
pub(crate) fn routes() -> Router<AppState> {
    Router::new()
        .route("/api/server", get(server))
        .route("/api/editor/files", get(files))
        .route("/api/editor/schema", get(schema))
        .route("/api/editor/open", get(open))
        .route("/api/editor/check", post(check))
        .route("/api/editor/drop", post(drop_preview))
        .route("/api/editor/save", post(save))
}

#[derive(Serialize)]
struct ServerJson {
    allow_edit: bool,
    creatures_dir: Option<String>,
    version: &'static str,
}

/// `GET /api/server`: whether this server writes, and where creatures are saved.
async fn server(State(state): State<AppState>) -> Response {
    json(&ServerJson {
        allow_edit: state.allow_edit(),
        creatures_dir: state.creatures_dir().map(|p| p.display().to_string()),
        version: env!("CARGO_PKG_VERSION"),
    })
}

#[derive(Serialize)]
struct FilesJson {
    examples: Vec<&'static str>,
    files: Vec<String>,
}

/// `GET /api/editor/schema`: the creature file format as data (every table
/// and key in order, with type, unit, default and help; the terrain kinds),
/// from which the editor builds its property panels.
async fn schema() -> Response {
    json(&sinew_core::creature::SCHEMA)
}

/// `GET /api/editor/files`: the example names and the `.toml` files of the creatures folder.
async fn files(State(state): State<AppState>) -> Result<Response, ApiError> {
    let dir = state.creatures_dir().map(Path::to_owned);
    let files = blocking(move || dir.map_or_else(|| Ok(Vec::new()), |d| list_files(&d))).await?;
    Ok(json(&FilesJson {
        examples: EXAMPLES.iter().map(|(name, _)| *name).collect(),
        files,
    }))
}

fn list_files(dir: &Path) -> Result<Vec<String>, ApiError> {
    let entries = std::fs::read_dir(dir).map_err(|e| {
        ApiError::unavailable(format!(
            "cannot list the creatures folder `{}`: {e}",
            dir.display()
        ))
    })?;
    let mut names: Vec<String> = entries
        .filter_map(Result::ok)
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .filter_map(|e| e.file_name().into_string().ok())
        .filter(|n| check_file_name(n).is_ok())
        .collect();
    names.sort();
    Ok(names)
}

/// The query of `GET /api/editor/open`: exactly one of the three.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct OpenQuery {
    example: Option<String>,
    file: Option<String>,
    run: Option<String>,
}

#[derive(Serialize)]
struct SourceJson {
    kind: &'static str,
    name: String,
}

#[derive(Serialize)]
struct OpenJson {
    source: SourceJson,
    text: String,
    document: Option<Json>,
    check: CheckJson,
}

/// `GET /api/editor/open?example=NAME|file=NAME.toml|run=ID`: a creature file to edit.
async fn open(
    State(state): State<AppState>,
    query: Result<Query<OpenQuery>, QueryRejection>,
) -> Result<Response, ApiError> {
    let Query(query) = query.map_err(|e| {
        ApiError::bad_request(format!(
            "malformed query parameters: {}; for example `?example=quadruped`",
            e.body_text()
        ))
    })?;
    let (source, text) = match (query.example, query.file, query.run) {
        (Some(name), None, None) => {
            let text = EXAMPLES
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, t)| (*t).to_owned())
                .ok_or_else(|| {
                    ApiError::not_found(format!(
                        "there is no example creature `{name}`; the examples are {}",
                        EXAMPLES
                            .iter()
                            .map(|(n, _)| *n)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ))
                })?;
            (
                SourceJson {
                    kind: "example",
                    name,
                },
                text,
            )
        }
        (None, Some(file), None) => {
            let path = creature_path(&state, &file)?;
            let name = file.clone();
            let text = blocking(move || {
                std::fs::read_to_string(&path).map_err(|e| match e.kind() {
                    std::io::ErrorKind::NotFound => ApiError::not_found(format!(
                        "there is no creature file `{file}` in the creatures folder"
                    )),
                    _ => ApiError::unavailable(format!("cannot read `{}`: {e}", path.display())),
                })
            })
            .await?;
            (SourceJson { kind: "file", name }, text)
        }
        (None, None, Some(run)) => {
            let run_id = parse_run_id(&run)?;
            let detail = state.with_store(move |s| Ok(s.run(run_id)?)).await?;
            // The run's creature must still read; otherwise say so now.
            creature_of(&detail)?;
            (
                SourceJson {
                    kind: "run",
                    name: format!("run {run_id}"),
                },
                detail.creature_text,
            )
        }
        _ => {
            return Err(ApiError::bad_request(
                "give exactly one of `example`, `file` or `run`, for example \
                 `/api/editor/open?example=quadruped`",
            ));
        }
    };
    let document = document::to_json(&text).ok();
    let check = blocking({
        let text = text.clone();
        move || Ok(check_text(text, document::to_json))
    })
    .await?;
    Ok(json(&OpenJson {
        source,
        text,
        document,
        check,
    }))
}

/// The body of `POST /api/editor/check`: a document and the text it was opened from, or a
/// whole text.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckRequest {
    /// The text the document was opened from; empty for a new creature.
    #[serde(default)]
    base: String,
    /// The document (the creature file as JSON).
    document: Option<Map<String, Json>>,
    /// A whole creature file, instead of `base` and `document`.
    text: Option<String>,
}

/// One problem of a creature file, as `sinew check` reports it, with the part it concerns.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct ProblemJson {
    /// What is wrong (the CLI's words).
    message: String,
    /// How to fix it.
    help: Option<String>,
    /// The short label of the place.
    label: String,
    /// Stable kind (`unknownparticle`, `outofrange`, ...).
    kind: String,
    /// 1-based line of the place.
    line: Option<usize>,
    /// 1-based column of the place.
    column: Option<usize>,
    /// The part of the file it concerns.
    part: Option<PartRef>,
}

/// What the editor gets back for a document or a text.
#[derive(Serialize)]
pub(crate) struct CheckJson {
    /// The creature file the document becomes.
    text: String,
    /// That file as a document (absent when it is not TOML).
    document: Option<Json>,
    /// `true` when the file is a valid creature.
    ok: bool,
    /// Everything wrong with it, in file order.
    problems: Vec<ProblemJson>,
    /// The creature, to draw, when it is valid.
    creature: Option<CreatureJson>,
}

/// Every problem of `text` with its place and part.
pub(crate) fn problems_of(text: &str, err: &CreatureError) -> Vec<ProblemJson> {
    let parts = PartMap::new(text);
    err.problems
        .iter()
        .map(|p| {
            let place = p.line_column(text);
            ProblemJson {
                message: p.message.clone(),
                help: p.help.clone(),
                label: p.label.clone(),
                kind: format!("{:?}", p.kind).to_lowercase(),
                line: place.map(|(l, _)| l),
                column: place.map(|(_, c)| c),
                part: p
                    .span
                    .as_ref()
                    .and_then(|s| parts.as_ref().map(|m| m.locate(s.start))),
            }
        })
        .collect()
}

fn check_text(text: String, to_document: fn(&str) -> Result<Json, String>) -> CheckJson {
    let document = to_document(&text).ok();
    match Creature::from_toml(&text) {
        Ok(creature) => CheckJson {
            creature: Some(CreatureJson::new(&creature, &text)),
            text,
            document,
            ok: true,
            problems: Vec::new(),
        },
        Err(err) => CheckJson {
            problems: problems_of(&text, &err),
            text,
            document,
            ok: false,
            creature: None,
        },
    }
}

/// `POST /api/editor/check`: the TOML a document becomes, and its problems.
async fn check(JsonBody(request): JsonBody<CheckRequest>) -> Result<Response, ApiError> {
    let text = match (request.text, request.document) {
        (Some(text), None) => text,
        (None, Some(document)) => document::merge(&request.base, &document)
            .map_err(|e| ApiError::bad_request(e.to_string()))?,
        _ => {
            return Err(ApiError::bad_request(
                "send either `document` (with the `base` text it was opened from) or `text`",
            ));
        }
    };
    let body = blocking(move || Ok(check_text(text, document::to_json))).await?;
    Ok(json(&body))
}

/// The body of `POST /api/editor/drop`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DropRequest {
    /// The creature file.
    text: String,
    /// Simulated seconds, `(0, 20]`. Default 3.
    seconds: Option<f64>,
    /// Frames per second, `1..=120`. Default 30.
    fps: Option<u32>,
}

#[derive(Serialize)]
struct DropJson {
    creature: CreatureJson,
    #[serde(flatten)]
    replay: crate::replay::Replay,
}

/// A creature's text that does not read as a creature: 422 with every problem.
fn invalid_creature(text: &str, err: &CreatureError) -> ApiError {
    let mut e = ApiError::with_status(
        StatusCode::UNPROCESSABLE_ENTITY,
        format!("the creature is not valid: {err}"),
    );
    e.problems = problems_of(text, err)
        .into_iter()
        .filter_map(|p| serde_json::to_value(p).ok())
        .collect();
    e
}

/// `POST /api/editor/drop`: the body played with no program, so it falls and settles.
async fn drop_preview(JsonBody(request): JsonBody<DropRequest>) -> Result<Response, ApiError> {
    let seconds = request.seconds.unwrap_or(DEFAULT_DROP_SECONDS);
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= MAX_DROP_SECONDS) {
        return Err(ApiError::bad_request(format!(
            "seconds is {seconds}, but a drop lasts more than 0 and at most {MAX_DROP_SECONDS} s"
        )));
    }
    let body = blocking(move || {
        let creature =
            Creature::from_toml(&request.text).map_err(|e| invalid_creature(&request.text, &e))?;
        // No program and no upright gate: the body only falls, however it lands.
        let task = TaskKind::Walk.build_with(
            Some(seconds),
            Scoring {
                max_tilt: Limit::Off,
                ..TaskKind::Walk.default_scoring()
            },
        );
        let program = Program::new(Vec::new(), true);
        let replay = replay(
            &creature,
            &program,
            task.as_ref(),
            request.fps.unwrap_or(DEFAULT_FPS),
            seconds,
        )
        .map_err(|e| ApiError::bad_request(e.to_string()))?;
        Ok(DropJson {
            creature: CreatureJson::new(&creature, &request.text),
            replay,
        })
    })
    .await?;
    Ok(json(&body))
}

/// The body of `POST /api/editor/save`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SaveRequest {
    /// A plain file name ending in `.toml`, written in the creatures folder.
    file: String,
    /// The creature file.
    text: String,
    /// `true` replaces a file of that name. Default false.
    #[serde(default)]
    overwrite: bool,
}

#[derive(Serialize)]
struct SavedJson {
    file: String,
    path: String,
}

/// Refuses anything but a plain `NAME.toml` (letters, digits, `_`, `-`, `.`; no folders).
pub(crate) fn check_file_name(name: &str) -> Result<(), ApiError> {
    let stem = name.strip_suffix(".toml").unwrap_or("");
    let plain = !stem.is_empty()
        && name.len() <= MAX_FILE_NAME
        && !stem.starts_with('.')
        && !name.contains("..")
        && stem
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if plain {
        Ok(())
    } else {
        Err(ApiError::bad_request(format!(
            "`{name}` is not a creature file name: give a plain name ending in .toml, of letters, \
             digits, `_`, `-` and `.` (at most {MAX_FILE_NAME} characters, no folders), for \
             example `my_walker.toml`"
        )))
    }
}

/// The path of `name` in the creatures folder, refusing names that could leave it.
fn creature_path(state: &AppState, name: &str) -> Result<PathBuf, ApiError> {
    let dir = state.creatures_dir().ok_or_else(|| {
        ApiError::not_found(
            "this server has no creatures folder: start it with \
             `sinew serve --creatures DIR` to open and save files there",
        )
    })?;
    check_file_name(name)?;
    Ok(dir.join(name))
}

/// `POST /api/editor/save`: writes a valid creature file into the creatures folder.
async fn save(
    State(state): State<AppState>,
    JsonBody(request): JsonBody<SaveRequest>,
) -> Result<Response, ApiError> {
    require_edit(&state)?;
    let path = creature_path(&state, &request.file)?;
    let body = blocking(move || {
        Creature::from_toml(&request.text).map_err(|e| invalid_creature(&request.text, &e))?;
        write_file(&path, &request.text, request.overwrite)?;
        Ok(SavedJson {
            file: request.file,
            path: path.display().to_string(),
        })
    })
    .await?;
    Ok(json(&body))
}

/// Writes `text` to `path` through a temporary file in the same folder renamed into place, so
/// a reader never sees half a file and a failure leaves the old file as it was. A symbolic link
/// at `path` is refused (it could point out of the folder).
fn write_file(path: &Path, text: &str, overwrite: bool) -> Result<(), ApiError> {
    let shown = path.display();
    match std::fs::symlink_metadata(path) {
        Ok(meta) if meta.file_type().is_symlink() || !meta.is_file() => {
            return Err(ApiError::forbidden(format!(
                "`{shown}` is not a plain file (a link or a folder); the editor only writes plain files"
            )));
        }
        Ok(_) if !overwrite => {
            return Err(ApiError::with_status(
                StatusCode::CONFLICT,
                format!("`{shown}` exists already; save with overwrite to replace it"),
            ));
        }
        _ => {}
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temp = dir.join(format!(".{file_name}.{}.tmp", std::process::id()));
    let failed = |e: std::io::Error| {
        ApiError::unavailable(format!("cannot write `{shown}`: {e}; nothing was changed"))
    };
    let result = (|| {
        let mut f = std::fs::File::create(&temp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&temp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&temp);
        return Err(failed(e));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_names_stay_in_the_folder() {
        for ok in ["walker.toml", "my-walker_2.toml", "a.b.toml"] {
            assert!(check_file_name(ok).is_ok(), "{ok}");
        }
        for bad in [
            "../x.toml",
            "a/b.toml",
            "/etc/x.toml",
            ".hidden.toml",
            "x.txt",
            ".toml",
            "a\\b.toml",
            "..toml",
            "",
        ] {
            assert!(check_file_name(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn every_example_reads() {
        for (name, text) in EXAMPLES {
            assert!(Creature::from_toml(text).is_ok(), "{name}");
        }
    }
}
