//! Reading the user's files (creatures, programs) and turning their problems into diagnostics.

use std::path::Path;

use miette::{LabeledSpan, MietteDiagnostic, NamedSource, Report};
use sinew_core::creature::Terrain;
use sinew_core::{Creature, ProblemKind, Program};
use sinew_evolve::TerrainSpec;

use crate::error::{CliError, CliResult};

/// Reads a file's bytes, with an error that names the file and says what to check.
pub fn read_bytes(path: &Path, what: &str) -> CliResult<Vec<u8>> {
    std::fs::read(path).map_err(|e| {
        let help = match e.kind() {
            std::io::ErrorKind::NotFound => {
                Some(format!("check the path; example {what}s are in examples/"))
            }
            std::io::ErrorKind::PermissionDenied => Some("check the file's permissions".to_owned()),
            _ if path.is_dir() => Some(format!("give the path of a {what} file, not a folder")),
            _ => None,
        };
        CliError::input(
            format!("could not read {what} file `{}`: {e}", path.display()),
            help,
        )
    })
}

/// Reads and validates a creature file; returns the creature and its source text.
pub fn load_creature(path: &Path) -> CliResult<(Creature, String)> {
    let bytes = read_bytes(path, "creature")?;
    creature_from_bytes(&path.display().to_string(), &bytes)
}

/// Validates a creature file's bytes; `name` (a path) labels the messages.
pub fn creature_from_bytes(name: &str, bytes: &[u8]) -> CliResult<(Creature, String)> {
    let name = name.to_owned();
    match Creature::from_toml_bytes(bytes) {
        Ok(c) => {
            // from_toml_bytes succeeded, so the bytes are UTF-8.
            let text = String::from_utf8_lossy(bytes).into_owned();
            Ok((c, text))
        }
        Err(err) => Err(problems_error(&name, &String::from_utf8_lossy(bytes), &err)),
    }
}

/// Every problem of a creature or terrain file as a diagnostic naming the
/// file, with the line and column and the quoted source.
fn problems_error(name: &str, text: &str, err: &sinew_core::CreatureError) -> CliError {
    let reports = err
        .problems
        .iter()
        .map(|p| {
            let mut d = MietteDiagnostic::new(format!("{name}: {}", p.message))
                .with_code(format!("sinew::creature::{:?}", p.kind).to_lowercase());
            // Quoting the lines of a binary file would only print garbage.
            let quote = p.kind != ProblemKind::NotText;
            if let Some(span) = p.span.as_ref().filter(|_| quote) {
                let label = if p.label.is_empty() {
                    None
                } else {
                    Some(p.label.clone())
                };
                d = d.with_label(LabeledSpan::new(label, span.start, span.len()));
            }
            if let Some(h) = &p.help {
                d = d.with_help(h.clone());
            }
            let place = p
                .line_column(text)
                .map(|(l, c)| format!(" (at {name}:{l}:{c})"))
                .unwrap_or_default();
            d.message.push_str(&place);
            if quote && p.span.is_some() {
                Report::new(d).with_source_code(NamedSource::new(name, text.to_owned()))
            } else {
                Report::new(d)
            }
        })
        .collect();
    CliError::Input(reports)
}

/// Reads a `--terrain` argument: `flat` (the flat floor) or a terrain file;
/// returns the run's record of it (name and text).
pub fn load_terrain(arg: &str) -> CliResult<TerrainSpec> {
    read_terrain(arg).map(|(spec, _)| spec)
}

/// A `--terrain` argument read and validated once: the run's record of it
/// and the terrain itself.
fn read_terrain(arg: &str) -> CliResult<(TerrainSpec, Terrain)> {
    if arg == "flat" {
        return Ok((TerrainSpec::flat(), Terrain::flat()));
    }
    let path = Path::new(arg);
    let bytes = read_bytes(path, "terrain")?;
    let name = path.display().to_string();
    let text = String::from_utf8(bytes).map_err(|_| {
        CliError::input(
            format!("terrain file `{name}` is not UTF-8 text"),
            Some(
                "a terrain file is a TOML text file of [[terrain]] tables; see docs/terrain.md"
                    .to_owned(),
            ),
        )
    })?;
    let stem = path
        .file_stem()
        .map_or_else(|| name.clone(), |s| s.to_string_lossy().into_owned());
    let terrain = Terrain::from_toml(&text, &stem).map_err(|e| problems_error(&name, &text, &e))?;
    let spec = TerrainSpec {
        name: terrain.name.clone(),
        toml: text,
    };
    Ok((spec, terrain))
}

/// `creature` on the terrain of a `--terrain` argument, if one is given.
pub fn on_terrain(creature: Creature, terrain: Option<&str>) -> CliResult<Creature> {
    let Some(arg) = terrain else {
        return Ok(creature);
    };
    let (spec, terrain) = read_terrain(arg)?;
    creature
        .with_terrain(&terrain)
        .map_err(|e| problems_error(arg, &spec.toml, &e))
}

/// Reads a program file.
pub fn load_program(path: &Path) -> CliResult<Program> {
    let bytes = read_bytes(path, "program")?;
    program_from_bytes(&path.display().to_string(), bytes)
}

/// Reads a program from a file's bytes; `name` (a path) labels the messages.
pub fn program_from_bytes(name: &str, bytes: Vec<u8>) -> CliResult<Program> {
    let name = name.to_owned();
    let text = match String::from_utf8(bytes) {
        Ok(text) => text,
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let bytes = e.as_bytes();
            let (line, column) = line_column(&bytes[..at]);
            let byte = bytes.get(at).copied().unwrap_or_default();
            return Err(CliError::input(
                format!(
                    "{name}: the program file is not text: byte 0x{byte:02X} is not valid UTF-8 (at {name}:{line}:{column})"
                ),
                Some(
                    "a program is a JSON text file such as {\"opcodes\": [0, 1, 2], \"loop\": true}"
                        .to_owned(),
                ),
            ));
        }
    };
    Program::from_json(&text).map_err(|e| {
        let mut d = MietteDiagnostic::new(format!(
            "{name}: invalid program: {} (at {name}:{}:{})",
            e.message, e.line, e.column
        ))
        .with_code("sinew::program");
        if let Some(h) = &e.help {
            d = d.with_help(h.clone());
        }
        let report = match offset_of(&text, e.line, e.column) {
            Some(at) => Report::new(d.with_label(LabeledSpan::new(Some("here".to_owned()), at, 0)))
                .with_source_code(NamedSource::new(name.clone(), text.clone())),
            None => Report::new(d),
        };
        CliError::Input(vec![report])
    })
}

/// The 1-based line and column just after `before` (the valid start of a file).
fn line_column(before: &[u8]) -> (usize, usize) {
    sinew_core::line_column(&String::from_utf8_lossy(before))
}

/// The byte offset of a 1-based line and column (as serde_json counts them), on a character boundary.
fn offset_of(text: &str, line: usize, column: usize) -> Option<usize> {
    let start = if line <= 1 {
        0
    } else {
        text.match_indices('\n').nth(line - 2)?.0 + 1
    };
    let mut at = (start + column.saturating_sub(1)).min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    Some(at)
}

/// Checks a `--seconds` value: finite and in `(0, 1e6]`.
pub fn check_seconds(seconds: f64) -> CliResult<f64> {
    if seconds.is_finite() && seconds > 0.0 && seconds <= 1.0e6 {
        Ok(seconds)
    } else {
        Err(CliError::input(
            format!("--seconds must be a number greater than 0 and at most 1000000, not {seconds}"),
            Some("for example --seconds 5".to_owned()),
        ))
    }
}

/// Checks, before any work, that `path` can be written: `-o/--output` of
/// every command, so a long run never ends on an output it cannot save.
///
/// A file that exists is opened for writing without truncating it; a missing
/// one is created and removed again, so the check leaves no trace.
pub fn check_output(path: &Path) -> CliResult {
    let fail = |e: std::io::Error| {
        let help = if path.is_dir() {
            "give a file name, not a folder".to_owned()
        } else {
            match e.kind() {
                std::io::ErrorKind::NotFound => match path.parent() {
                    Some(dir) if !dir.as_os_str().is_empty() => {
                        format!("create the folder `{}` first", dir.display())
                    }
                    _ => "check the path".to_owned(),
                },
                std::io::ErrorKind::PermissionDenied => {
                    "check the permissions of the file or its folder".to_owned()
                }
                _ => "choose another path".to_owned(),
            }
        };
        CliError::input(
            format!("cannot write the output `{}`: {e}", path.display()),
            Some(help),
        )
    };
    if path.is_dir() {
        return Err(fail(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "it is a folder",
        )));
    }
    let existed = path.exists();
    std::fs::OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(false)
        .open(path)
        .map_err(fail)?;
    if !existed {
        // Created only to test it: the command writes it when its work is done.
        let _ = std::fs::remove_file(path);
    }
    Ok(())
}

/// The largest share of "nothing" op-codes below which [`load_program_for`]
/// stays silent: op-codes from `N` up are "nothing" by the paper's rule, and
/// random or evolved programs draw them below `N / (1 - share)`.
const NOTHING_SHARE_WARNED_ABOVE: f64 = 0.9;

/// Reads a program to play on `creature`, warning on stderr (it still plays)
/// about what plays as "nothing" without saying so: op-codes far outside the
/// creature's table (no draw of sinew's makes them for it: was the program
/// made for another creature?), or no op-codes at all.
pub fn load_program_for(path: &Path, creature: &Creature) -> CliResult<Program> {
    let program = load_program(path)?;
    let valid = sinew_core::OpcodeTable::new(creature).len();
    let drawn_below = sinew_ga::OpcodeSampler::new(valid, NOTHING_SHARE_WARNED_ABOVE)
        .map_or(u64::MAX, |s| s.bound());
    let outside: Vec<(usize, u32)> = program
        .opcodes
        .iter()
        .copied()
        .enumerate()
        .filter(|&(_, op)| u64::from(op) >= drawn_below)
        .collect();
    if program.opcodes.is_empty() {
        eprintln!(
            "warning: {}: the program has no op-codes, so the creature does nothing",
            path.display()
        );
    } else if let Some(&(at, op)) = outside.first() {
        eprintln!(
            "warning: {}: {} of its {} op-codes (the first: {op} at position {at}) are far \
             outside this creature's {valid} op-codes and play as \"nothing\" (sinew draws \
             this creature's \"nothing\" op-codes below {drawn_below}); was the program made \
             for another creature? `sinew check` lists the op-codes",
            path.display(),
            outside.len(),
            program.opcodes.len(),
        );
    }
    Ok(program)
}
