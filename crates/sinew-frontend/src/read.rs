//! Reading the user's files (creatures, terrains, programs) and checking
//! the values every command shares (seconds, output paths), with the
//! problems they have as [`Problems`].

use std::path::Path;
use std::sync::Arc;

use sinew_core::terrain::Terrain;
use sinew_core::{Creature, CreatureError, Program};
use sinew_evolve::TerrainSpec;

use crate::problem::{Names, Problem, Problems, Quote};

/// Reads a file's bytes, with a message that names the file and says what
/// to check; `what` names the kind of file (`creature`, `config`).
///
/// # Errors
/// The file cannot be read (missing, a folder, no permission).
pub fn read_bytes(path: &Path, what: &str) -> Result<Vec<u8>, Problems> {
    std::fs::read(path).map_err(|e| {
        let help = match e.kind() {
            std::io::ErrorKind::NotFound => {
                Some(format!("check the path; example {what}s are in examples/"))
            }
            std::io::ErrorKind::PermissionDenied => Some("check the file's permissions".to_owned()),
            _ if path.is_dir() => Some(format!("give the path of a {what} file, not a folder")),
            _ => None,
        };
        Problems::input(
            format!("could not read {what} file `{}`: {e}", path.display()),
            help,
        )
    })
}

/// Reads and validates a creature file; returns the creature and its text.
///
/// # Errors
/// The file cannot be read, or every problem of the creature, each with its place.
pub fn load_creature(path: &Path) -> Result<(Creature, String), Problems> {
    let bytes = read_bytes(path, "creature")?;
    creature_from_bytes(&path.display().to_string(), &bytes)
}

/// Validates a creature file's bytes; `name` (a path) labels the messages.
///
/// # Errors
/// Every problem of the creature, each with its place.
pub fn creature_from_bytes(name: &str, bytes: &[u8]) -> Result<(Creature, String), Problems> {
    match Creature::from_toml_bytes(bytes) {
        Ok(c) => {
            // from_toml_bytes succeeded, so the bytes are UTF-8.
            let text = String::from_utf8_lossy(bytes).into_owned();
            Ok((c, text))
        }
        Err(err) => Err(creature_problems(
            name,
            &String::from_utf8_lossy(bytes),
            &err,
        )),
    }
}

/// Every problem of a creature or terrain file, each naming the file, with
/// its line and column and the part of the text it points at.
fn creature_problems(name: &str, text: &str, err: &CreatureError) -> Problems {
    let shared: Arc<str> = Arc::from(text);
    let problems = err
        .problems
        .iter()
        .map(|p| {
            let place = p.line_column(text).map(|(l, c)| (name.to_owned(), l, c));
            let mut message = format!("{name}: {}", p.message);
            if let Some((_, l, c)) = &place {
                message.push_str(&format!(" (at {name}:{l}:{c})"));
            }
            // Quoting the lines of a binary file would only print garbage.
            let quote = (p.kind != sinew_core::ProblemKind::NotText)
                .then_some(p.span.as_ref())
                .flatten()
                .map(|span| Quote {
                    name: name.to_owned(),
                    text: Arc::clone(&shared),
                    offset: span.start,
                    len: span.len(),
                    label: (!p.label.is_empty()).then(|| p.label.clone()),
                });
            Problem {
                message,
                help: p.help.clone(),
                code: Some(format!("sinew::creature::{:?}", p.kind).to_lowercase()),
                place,
                quote,
            }
        })
        .collect();
    Problems {
        fault: crate::problem::Fault::Input,
        problems,
    }
}

/// Reads a terrain argument: `flat` (the flat floor) or a terrain file;
/// returns the run's record of it (name and text).
///
/// # Errors
/// The file cannot be read, is not text, or is not a valid terrain.
pub fn load_terrain(arg: &str) -> Result<TerrainSpec, Problems> {
    read_terrain(arg).map(|(spec, _)| spec)
}

/// A terrain argument read and validated once: the run's record of it and
/// the terrain itself.
fn read_terrain(arg: &str) -> Result<(TerrainSpec, Terrain), Problems> {
    if arg == "flat" {
        return Ok((TerrainSpec::flat(), Terrain::flat()));
    }
    let path = Path::new(arg);
    let bytes = read_bytes(path, "terrain")?;
    let name = path.display().to_string();
    let text = String::from_utf8(bytes).map_err(|_| {
        Problems::input(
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
    let terrain =
        Terrain::from_toml(&text, &stem).map_err(|e| creature_problems(&name, &text, &e))?;
    let spec = TerrainSpec {
        name: terrain.name.clone(),
        toml: text,
    };
    Ok((spec, terrain))
}

/// `creature` on the terrain of a terrain argument, if one is given.
///
/// # Errors
/// The terrain cannot be read, or the creature does not start clear of it.
pub fn on_terrain(creature: Creature, terrain: Option<&str>) -> Result<Creature, Problems> {
    let Some(arg) = terrain else {
        return Ok(creature);
    };
    let (spec, terrain) = read_terrain(arg)?;
    creature
        .with_terrain(&terrain)
        .map_err(|e| creature_problems(arg, &spec.toml, &e))
}

/// Reads a program file (JSON).
///
/// # Errors
/// The file cannot be read, or it is not a valid program (with the place).
pub fn load_program(path: &Path) -> Result<Program, Problems> {
    let bytes = read_bytes(path, "program")?;
    program_from_bytes(&path.display().to_string(), bytes)
}

/// Reads a program from a file's bytes; `name` (a path) labels the messages.
///
/// # Errors
/// The bytes are not UTF-8, or not a valid program (with the place).
pub fn program_from_bytes(name: &str, bytes: Vec<u8>) -> Result<Program, Problems> {
    let text = match String::from_utf8(bytes) {
        Ok(text) => text,
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let bytes = e.as_bytes();
            let (line, column) = sinew_core::line_column(&String::from_utf8_lossy(&bytes[..at]));
            let byte = bytes.get(at).copied().unwrap_or_default();
            let mut problems = Problems::input(
                format!(
                    "{name}: the program file is not text: byte 0x{byte:02X} is not valid UTF-8 (at {name}:{line}:{column})"
                ),
                Some(
                    "a program is a JSON text file such as {\"opcodes\": [0, 1, 2], \"loop\": true}"
                        .to_owned(),
                ),
            );
            problems.problems[0].place = Some((name.to_owned(), line, column));
            return Err(problems);
        }
    };
    Program::from_json(&text).map_err(|e| {
        let quote = offset_of(&text, e.line, e.column).map(|at| Quote {
            name: name.to_owned(),
            text: Arc::from(text.as_str()),
            offset: at,
            len: 0,
            label: Some("here".to_owned()),
        });
        Problems {
            fault: crate::problem::Fault::Input,
            problems: vec![Problem {
                message: format!(
                    "{name}: invalid program: {} (at {name}:{}:{})",
                    e.message, e.line, e.column
                ),
                help: e.help.clone(),
                code: Some("sinew::program".to_owned()),
                place: Some((name.to_owned(), e.line, e.column)),
                quote,
            }],
        }
    })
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

/// The longest simulated time any command plays, s.
pub const MAX_SECONDS: f64 = 1.0e6;

/// Checks a number of simulated seconds as every command does: finite and
/// in `(0, 1e6]`.
///
/// # Errors
/// Out of range, with the message naming the option as `names` spells it.
pub fn check_seconds(seconds: f64, names: Names) -> Result<f64, Problems> {
    if seconds.is_finite() && seconds > 0.0 && seconds <= MAX_SECONDS {
        Ok(seconds)
    } else {
        Err(Problems::input(
            format!(
                "{} must be a number greater than 0 and at most 1000000, not {seconds}",
                names.option("seconds")
            ),
            Some(format!("for example {}", names.example("seconds", "5"))),
        ))
    }
}

/// Checks, before any work, that `path` can be written: `-o/--output` of
/// every command, so a long run never ends on an output it cannot save.
///
/// A file that exists is opened for writing without truncating it; a missing
/// one is created and removed again, so the check leaves no trace.
///
/// # Errors
/// The path is a folder, its folder is missing, or it cannot be written.
pub fn check_output(path: &Path) -> Result<(), Problems> {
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
        Problems::input(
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

/// The largest share of "nothing" op-codes below which [`program_warning`]
/// stays silent: op-codes from `N` up are "nothing" by the paper's rule, and
/// random or evolved programs draw them below `N / (1 - share)`.
const NOTHING_SHARE_WARNED_ABOVE: f64 = 0.9;

/// A warning (the program still plays) about what plays as "nothing"
/// without saying so: no op-codes at all, or op-codes far outside the
/// creature's table (no draw of sinew's makes them for it: was the program
/// made for another creature?). `name` labels it as a path would.
#[must_use]
pub fn program_warning(name: &str, program: &Program, creature: &Creature) -> Option<String> {
    let valid = sinew_core::OpcodeTable::new(creature).len();
    let drawn_below = sinew_ga::OpcodeSampler::new(valid, NOTHING_SHARE_WARNED_ABOVE)
        .map_or(u64::MAX, |s| s.bound());
    if program.opcodes.is_empty() {
        return Some(format!(
            "{name}: the program has no op-codes, so the creature does nothing"
        ));
    }
    let mut outside = program
        .opcodes
        .iter()
        .copied()
        .enumerate()
        .filter(|&(_, op)| u64::from(op) >= drawn_below);
    let (at, op) = outside.next()?;
    Some(format!(
        "{name}: {} of its {} op-codes (the first: {op} at position {at}) are far \
         outside this creature's {valid} op-codes and play as \"nothing\" (sinew draws \
         this creature's \"nothing\" op-codes below {drawn_below}); was the program made \
         for another creature? `sinew check` lists the op-codes",
        outside.count() + 1,
        program.opcodes.len(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn creature_problems_carry_their_place_and_quote() {
        let err = creature_from_bytes("bad.toml", b"[world]\ngravity = \"down\"\n").unwrap_err();
        assert_eq!(err.fault, crate::problem::Fault::Input);
        let p = &err.problems[0];
        assert!(p.message.starts_with("bad.toml: "), "{}", p.message);
        let (file, line, column) = p.place.clone().expect("a place");
        assert_eq!((file.as_str(), line), ("bad.toml", 2));
        assert!(
            p.message.ends_with(&format!("(at bad.toml:2:{column})")),
            "{}",
            p.message
        );
        let quote = p.quote.as_ref().expect("a quote");
        assert!(quote.text.contains("gravity"));
        assert!(
            p.code
                .as_deref()
                .is_some_and(|c| c.starts_with("sinew::creature::"))
        );
    }

    #[test]
    fn the_quoted_place_is_the_byte_of_the_line_and_column() {
        let text = "ab\ncdé\nfg";
        assert_eq!(offset_of(text, 1, 1), Some(0));
        assert_eq!(offset_of(text, 1, 2), Some(1));
        assert_eq!(offset_of(text, 2, 1), Some(3));
        assert_eq!(offset_of(text, 3, 2), Some(9));
        // Inside a two-byte character: back to its start.
        assert_eq!(offset_of(text, 2, 4), Some(5));
        assert_eq!(offset_of(text, 9, 1), None);
        assert_eq!(offset_of(text, 3, 99), Some(text.len()));
        let err = program_from_bytes("p.json", b"{\"opcodes\": [1,\n x]}".to_vec()).unwrap_err();
        let quote = err.problems[0].quote.clone().expect("a quote");
        assert_eq!(&quote.text[quote.offset..=quote.offset], "x");
    }

    #[test]
    fn flat_is_the_flat_floor_and_a_missing_terrain_says_so() {
        let flat = load_terrain("flat").unwrap();
        assert_eq!(flat, TerrainSpec::flat());
        let err = load_terrain("no/such/ground.toml").unwrap_err();
        assert!(
            err.to_string().contains("could not read terrain file"),
            "{err}"
        );
    }

    #[test]
    fn a_problem_with_a_label_quotes_it() {
        let text = b"[[particle]]\nname = \"a\"\nx = 0\ny = 0\n[[bone]]\na = \"a\"\nb = \"zz\"\n";
        let err = creature_from_bytes("c.toml", text).unwrap_err();
        let labelled = err
            .problems
            .iter()
            .filter_map(|p| p.quote.as_ref())
            .find(|q| q.label.is_some());
        let quote = labelled.expect("a labelled quote");
        assert!(quote.label.as_deref().is_some_and(|l| !l.is_empty()));
        assert!(
            err.problems
                .iter()
                .filter_map(|p| p.quote.as_ref())
                .all(|q| q.label.as_deref() != Some(""))
        );
    }

    #[test]
    fn binary_files_are_not_quoted() {
        let err = creature_from_bytes("bin.toml", &[0xff, 0xfe, 0x00]).unwrap_err();
        assert!(err.problems.iter().all(|p| p.quote.is_none()));
    }

    #[test]
    fn program_problems_point_at_the_place() {
        let err = program_from_bytes("p.json", b"{\"opcodes\": [1,\n x]}".to_vec()).unwrap_err();
        let p = &err.problems[0];
        let (_, line, _) = p.place.clone().expect("a place");
        assert_eq!(line, 2);
        assert_eq!(
            p.quote.as_ref().map(|q| q.label.as_deref()),
            Some(Some("here"))
        );
        let err = program_from_bytes("p.json", vec![b'{', 0xff]).unwrap_err();
        assert_eq!(err.problems[0].place, Some(("p.json".to_owned(), 1, 2)));
    }

    #[test]
    fn seconds_are_checked_in_the_callers_names() {
        assert_eq!(check_seconds(5.0, Names::Flags), Ok(5.0));
        assert_eq!(check_seconds(MAX_SECONDS, Names::Flags), Ok(MAX_SECONDS));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, MAX_SECONDS * 1.5] {
            let flag = check_seconds(bad, Names::Flags).unwrap_err().to_string();
            assert!(flag.starts_with("--seconds must be"), "{flag}");
            assert!(flag.contains("--seconds 5"), "{flag}");
            let keyword = check_seconds(bad, Names::Keywords).unwrap_err().to_string();
            assert!(keyword.starts_with("seconds must be"), "{keyword}");
            assert!(keyword.contains("seconds=5"), "{keyword}");
        }
    }

    #[test]
    fn programs_that_play_as_nothing_are_warned_of() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/creatures/inchworm.toml"
        );
        let (c, _) = load_creature(Path::new(path)).unwrap();
        let n = c.opcode_count();
        assert_eq!(
            program_warning("p.json", &Program::new(vec![0, 1, n], true), &c),
            None
        );
        let empty = program_warning("p.json", &Program::new(Vec::new(), true), &c).unwrap();
        assert!(
            empty.starts_with("p.json: the program has no op-codes"),
            "{empty}"
        );
        let far = Program::new(vec![0, 100 * n, 1, 200 * n], true);
        let warned = program_warning("p.json", &far, &c).unwrap();
        assert!(
            warned.starts_with("p.json: 2 of its 4 op-codes (the first:"),
            "{warned}"
        );
        assert!(
            warned.contains(&format!("{} at position 1", 100 * n)),
            "{warned}"
        );
    }

    #[test]
    fn unreadable_files_say_what_to_check() {
        let dir = tempfile::tempdir().unwrap();
        let missing = read_bytes(&dir.path().join("nope.toml"), "creature").unwrap_err();
        let p = &missing.problems[0];
        assert!(
            p.message.starts_with("could not read creature file"),
            "{}",
            p.message
        );
        assert_eq!(
            p.help.as_deref(),
            Some("check the path; example creatures are in examples/")
        );
        let folder = read_bytes(dir.path(), "program").unwrap_err();
        assert_eq!(
            folder.problems[0].help.as_deref(),
            Some("give the path of a program file, not a folder")
        );
    }

    #[test]
    fn outputs_are_checked_without_a_trace() {
        let dir = tempfile::tempdir().unwrap();
        let fresh = dir.path().join("best.json");
        check_output(&fresh).unwrap();
        assert!(!fresh.exists(), "the check leaves no file behind");
        std::fs::write(&fresh, "kept").unwrap();
        check_output(&fresh).unwrap();
        assert_eq!(std::fs::read_to_string(&fresh).unwrap(), "kept");
        let err = check_output(dir.path()).unwrap_err();
        assert_eq!(
            err.problems[0].help.as_deref(),
            Some("give a file name, not a folder")
        );
        let err = check_output(&dir.path().join("missing/best.json")).unwrap_err();
        assert!(
            err.problems[0]
                .help
                .as_deref()
                .unwrap_or("")
                .starts_with("create the folder")
        );
    }
}
