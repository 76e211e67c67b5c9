//! The readers of user input: creature, terrain, program, settings files and run stores. Any
//! bytes give either a value or a typed error that says what and where; never a panic.

use sinew_core::terrain::{GroundProfile, MAX_TERRAIN_VERTICES, Terrain};
use sinew_core::{Creature, CreatureError, OpcodeTable, Program};
use sinew_evolve::{EvolveSettings, SettingsOptions};
use sinew_store::{Store, StoreError};

/// Every problem has a message, and its place lies inside the text.
fn check_problems(text: &[u8], err: &CreatureError) {
    assert!(!err.problems.is_empty(), "an error with no problem");
    let source = String::from_utf8_lossy(text);
    for p in &err.problems {
        assert!(!p.message.trim().is_empty(), "a problem with no message");
        if let Some(span) = &p.span {
            assert!(
                span.start <= span.end && span.end <= text.len(),
                "span {span:?} outside {} bytes",
                text.len()
            );
            // Naming the line must work for any span the reader gives.
            let _ = p.line_column(&source);
        }
    }
    assert!(!err.to_string().is_empty());
}

/// A creature file: parsed and validated, or refused with placed problems. A creature that is
/// read has as many op-codes as its table.
pub fn creature(data: &[u8]) {
    match Creature::from_toml_bytes(data) {
        Ok(c) => {
            assert_eq!(OpcodeTable::new(&c).len(), c.opcode_count());
            assert!(c.total_mass() > 0.0 && c.total_mass().is_finite());
            assert!(c.body_length().is_finite());
        }
        Err(e) => check_problems(data, &e),
    }
}

/// A terrain file (`--terrain`): read, or refused with placed problems.
pub fn terrain(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Terrain::from_toml(text, "fuzz") {
        Ok(t) => {
            for f in &t.features {
                assert!(!f.describe().is_empty());
            }
            // A terrain that reads builds its ground: finite corners in order of x, no more
            // than the reader allows (plus the two far ends of the flat extensions).
            let ground = GroundProfile::new(0.0, &t.features);
            let corners: Vec<_> = ground.vertices().collect();
            assert!(
                corners.len() <= MAX_TERRAIN_VERTICES + 2,
                "{} corners",
                corners.len()
            );
            assert!(corners.iter().all(|v| v.is_finite()), "a corner not finite");
            assert!(
                corners.windows(2).all(|w| w[0].x <= w[1].x),
                "corners out of order of x"
            );
            assert!(corners.iter().all(|v| ground.height_at(v.x).is_finite()));
        }
        Err(e) => check_problems(data, &e),
    }
}

/// A program file (JSON): read, or refused with a message; a program read survives its own
/// JSON unchanged.
pub fn program(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Program::from_json(text) {
        Ok(p) => {
            let again = Program::from_json(&p.to_json()).expect("a program's own JSON reads");
            assert_eq!(again, p, "a program changed through its own JSON");
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// A settings file (`--config`, TOML) or the web form's options (JSON, when the input starts
/// with `{`): read and validated, or refused with a message; valid settings build their task.
pub fn settings(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if text.trim_start().starts_with('{') {
        if let Ok(options) = serde_json::from_str::<SettingsOptions>(text) {
            let mut s = EvolveSettings::default();
            match options.apply(&mut s) {
                Ok(()) => {
                    let _ = s.build_task();
                }
                Err(e) => assert!(!e.to_string().is_empty()),
            }
        }
        return;
    }
    match EvolveSettings::from_toml(text) {
        Ok(s) => match s.validate() {
            Ok(()) => {
                let task = s.build_task();
                assert!(task.seconds() > 0.0);
                // What a run stores must read back as the same settings.
                let json = serde_json::to_string(&s.resolved()).expect("settings serialize");
                let back: EvolveSettings = serde_json::from_str(&json).expect("settings read");
                assert_eq!(back, s.resolved());
            }
            Err(e) => assert!(!e.to_string().is_empty()),
        },
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// A file given as a run store: opened read-only and listed, or refused with a typed error;
/// opened for writing, a file that is not a store is left byte for byte as it was.
pub fn store(data: &[u8]) {
    let Ok(dir) = tempfile::tempdir() else {
        return;
    };
    let path = dir.path().join("fuzz.db");
    if std::fs::write(&path, data).is_err() {
        return;
    }
    match Store::open_read_only(&path) {
        Ok(store) => {
            if let Ok(runs) = store.list_runs() {
                for run in runs.iter().take(8) {
                    let _ = store.run(run.run_id);
                    let _ = store.history(run.run_id);
                }
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
    match Store::open(&path) {
        Ok(_) => {}
        Err(e @ (StoreError::NotAStore { .. } | StoreError::TooNew { .. })) => {
            assert!(!e.to_string().is_empty());
            let now = std::fs::read(&path).unwrap_or_default();
            assert_eq!(now, data, "a refused file was changed");
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}
