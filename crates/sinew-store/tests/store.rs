//! Integration tests of the run store: opening, refusing, recording, reading, sharing, crashing.

use std::error::Error;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread;
use std::time::{Duration, Instant};

use rusqlite::Connection;
use sinew_store::{
    APPLICATION_ID, Checkpoint, Distribution, GenerationRecord, GenerationStats,
    HISTORY_CSV_HEADER, NewRun, RunId, RunStatus, SCHEMA_VERSION, Store, StoreError,
};
use tempfile::TempDir;

type TestResult = Result<(), Box<dyn Error>>;

fn db(dir: &TempDir) -> PathBuf {
    dir.path().join("sinew.db")
}

fn new_run(name: &str, seed: u64) -> NewRun {
    NewRun {
        creature_name: name.to_owned(),
        creature_text: format!("creature {name} {{ legs 4 }}\n"),
        creature_hash: "0123456789abcdef".to_owned(),
        task: "walk".to_owned(),
        seed,
        sinew_version: "0.1.0".to_owned(),
        settings_json: r#"{"population":100,"generations":50}"#.to_owned(),
    }
}

fn record(g: u32) -> GenerationRecord {
    let x = f64::from(g);
    GenerationRecord {
        stats: GenerationStats {
            generation: g,
            best: 10.0 + x * 0.1,
            mean: 5.0 + x / 3.0,
            median: 4.5 + x,
            worst: -1.25,
            std_dev: 0.1 + x * 1e-3,
            mean_length: 12.5,
            diversity: usize::try_from(90 - g).unwrap(),
            evaluations: 100 * (u64::from(g) + 1),
            non_finite: 1,
            wall_seconds: 0.25,
        },
        best_program_json: format!(r#"{{"ops":[{g}]}}"#),
        distribution: Some(Distribution {
            fitness: vec![-1.25, 0.5, 4.5 + x * 0.1, 10.0 + x * 0.1],
            unstable: 1,
            lengths: vec![3, 12, 12, 20, 21],
        }),
    }
}

fn checkpoint(g: u32) -> Checkpoint {
    Checkpoint {
        generation: g,
        data: vec![g as u8, 0, 255, 7],
    }
}

fn record_n(store: &mut Store, run: RunId, n: u32) -> Result<(), StoreError> {
    for g in 0..n {
        store.record_generation(run, &record(g), &checkpoint(g))?;
    }
    Ok(())
}

fn bytes(path: &Path) -> Result<Vec<u8>, std::io::Error> {
    std::fs::read(path)
}

#[test]
fn create_and_reopen_round_trip() -> TestResult {
    let dir = TempDir::new()?;
    let path = db(&dir);
    let run = {
        let mut store = Store::open(&path)?;
        assert!(!store.is_read_only());
        assert_eq!(store.path(), path.as_path());
        let run = store.create_run(&new_run("worm", 42))?;
        record_n(&mut store, run, 3)?;
        run
    };
    let store = Store::open(&path)?;
    let detail = store.run(run)?;
    let want = new_run("worm", 42);
    assert_eq!(detail.summary.run_id, run);
    assert_eq!(detail.summary.status, RunStatus::Running);
    assert_eq!(detail.summary.creature_name, want.creature_name);
    assert_eq!(detail.summary.task, want.task);
    assert_eq!(detail.summary.seed, 42);
    assert_eq!(detail.summary.generations_done, 3);
    assert_eq!(detail.summary.best_fitness, Some(record(2).stats.best));
    assert_eq!(detail.settings_json, want.settings_json);
    assert_eq!(detail.creature_text, want.creature_text);
    assert_eq!(detail.creature_hash, want.creature_hash);
    assert_eq!(detail.sinew_version, want.sinew_version);
    assert_eq!(store.history(run)?, vec![record(0), record(1), record(2)]);
    assert_eq!(store.generation(run, 1)?, record(1));
    assert_eq!(store.checkpoint(run)?, Some(checkpoint(2)));

    let raw = Connection::open(&path)?;
    let app: i32 = raw.query_row("PRAGMA application_id", [], |r| r.get(0))?;
    let version: u32 = raw.query_row("PRAGMA user_version", [], |r| r.get(0))?;
    let mode: String = raw.query_row("PRAGMA journal_mode", [], |r| r.get(0))?;
    assert_eq!(app, APPLICATION_ID);
    assert_eq!(version, SCHEMA_VERSION);
    assert_eq!(mode, "wal");
    Ok(())
}

#[test]
fn timestamps_are_iso_8601_utc() -> TestResult {
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    let run = store.create_run(&new_run("worm", 1))?;
    let summary = store.run(run)?.summary;
    for stamp in [&summary.created_at, &summary.updated_at] {
        let b = stamp.as_bytes();
        assert_eq!(b.len(), 24, "{stamp}");
        for (i, c) in b.iter().enumerate() {
            let want_digit = !matches!(i, 4 | 7 | 10 | 13 | 16 | 19 | 23);
            assert_eq!(c.is_ascii_digit(), want_digit, "{stamp} at {i}");
        }
        assert_eq!(&stamp[10..11], "T");
        assert!(stamp.ends_with('Z'), "{stamp}");
    }
    Ok(())
}

#[test]
fn a_store_from_a_newer_sinew_is_refused_untouched() -> TestResult {
    let dir = TempDir::new()?;
    let path = db(&dir);
    {
        let mut store = Store::open(&path)?;
        let run = store.create_run(&new_run("worm", 1))?;
        record_n(&mut store, run, 2)?;
    }
    {
        let raw = Connection::open(&path)?;
        raw.pragma_update(None, "user_version", SCHEMA_VERSION + 1)?;
    }
    let before = bytes(&path)?;
    match Store::open(&path) {
        Err(StoreError::TooNew {
            path: p,
            found,
            supported,
        }) => {
            assert_eq!(p, path);
            assert_eq!(found, SCHEMA_VERSION + 1);
            assert_eq!(supported, SCHEMA_VERSION);
        }
        other => panic!("expected TooNew, got {other:?}"),
    }
    assert_eq!(bytes(&path)?, before);
    let err = Store::open_read_only(&path).err();
    assert!(matches!(err, Some(StoreError::TooNew { .. })), "{err:?}");
    assert_eq!(bytes(&path)?, before);
    let message = Store::open(&path)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(message.contains("sinew.db"), "{message}");
    assert!(message.contains("upgrade sinew"), "{message}");
    Ok(())
}

#[test]
fn a_text_file_is_refused_untouched() -> TestResult {
    let dir = TempDir::new()?;
    for (name, content) in [
        ("notes.txt", &b"these are my notes, not a database\n"[..]),
        ("short.db", &b"SQLite"[..]),
        (
            "almost.db",
            &b"SQLite format 3 but not really a database"[..],
        ),
    ] {
        let path = dir.path().join(name);
        std::fs::write(&path, content)?;
        let err = Store::open(&path).err();
        assert!(
            matches!(&err, Some(StoreError::NotAStore { path: p, .. }) if p == &path),
            "{name}: {err:?}"
        );
        let message = err.map(|e| e.to_string()).unwrap_or_default();
        assert!(
            message.contains(name) && message.contains("--store"),
            "{message}"
        );
        assert!(matches!(
            Store::open_read_only(&path),
            Err(StoreError::NotAStore { .. })
        ));
        assert_eq!(bytes(&path)?, content, "{name} was changed");
    }
    Ok(())
}

#[test]
fn a_directory_is_refused() -> TestResult {
    let dir = TempDir::new()?;
    assert!(matches!(
        Store::open(dir.path()),
        Err(StoreError::NotAStore { .. })
    ));
    Ok(())
}

#[test]
fn a_foreign_sqlite_database_is_refused_untouched() -> TestResult {
    let dir = TempDir::new()?;
    let with_table = dir.path().join("other.db");
    {
        let raw = Connection::open(&with_table)?;
        raw.execute_batch(
            "CREATE TABLE contacts (name TEXT); INSERT INTO contacts VALUES ('ada');",
        )?;
    }
    let with_app_id = dir.path().join("app.db");
    {
        let raw = Connection::open(&with_app_id)?;
        raw.pragma_update(None, "application_id", 0x1234_5678)?;
    }
    let with_version = dir.path().join("versioned.db");
    {
        let raw = Connection::open(&with_version)?;
        raw.pragma_update(None, "user_version", 3)?;
    }
    for path in [&with_table, &with_app_id, &with_version] {
        let before = bytes(path)?;
        assert!(!before.is_empty());
        let err = Store::open(path).err();
        assert!(matches!(err, Some(StoreError::NotAStore { .. })), "{err:?}");
        let err = Store::open_read_only(path).err();
        assert!(matches!(err, Some(StoreError::NotAStore { .. })), "{err:?}");
        assert_eq!(&bytes(path)?, &before, "{} was changed", path.display());
    }
    Ok(())
}

#[test]
fn an_empty_file_becomes_a_new_store() -> TestResult {
    let dir = TempDir::new()?;
    let path = db(&dir);
    std::fs::write(&path, b"")?;
    assert!(matches!(
        Store::open_read_only(&path),
        Err(StoreError::Uninitialized { .. })
    ));
    assert_eq!(bytes(&path)?.len(), 0, "a read-only open wrote to the file");
    let mut store = Store::open(&path)?;
    let run = store.create_run(&new_run("worm", 3))?;
    assert_eq!(store.list_runs()?.len(), 1);
    assert_eq!(store.run(run)?.summary.seed, 3);
    Ok(())
}

#[test]
fn an_empty_sqlite_database_becomes_a_new_store() -> TestResult {
    let dir = TempDir::new()?;
    let path = db(&dir);
    {
        let raw = Connection::open(&path)?;
        raw.execute_batch("VACUUM")?;
    }
    assert!(matches!(
        Store::open_read_only(&path),
        Err(StoreError::Uninitialized { .. })
    ));
    let mut store = Store::open(&path)?;
    store.create_run(&new_run("worm", 3))?;
    Ok(())
}

#[test]
fn reopening_a_current_store_keeps_it() -> TestResult {
    let dir = TempDir::new()?;
    let path = db(&dir);
    let run = Store::open(&path)?.create_run(&new_run("worm", 5))?;
    for _ in 0..3 {
        let store = Store::open(&path)?;
        assert_eq!(store.run(run)?.summary.seed, 5);
    }
    let raw = Connection::open(&path)?;
    let version: u32 = raw.query_row("PRAGMA user_version", [], |r| r.get(0))?;
    assert_eq!(version, SCHEMA_VERSION);
    Ok(())
}

#[test]
fn a_generation_and_its_checkpoint_commit_together() -> TestResult {
    let dir = TempDir::new()?;
    let path = db(&dir);
    let mut store = Store::open(&path)?;
    let run = store.create_run(&new_run("worm", 9))?;
    record_n(&mut store, run, 3)?;
    let change_before = store.latest_change()?;

    // Make the checkpoint write of generation 3 fail, after its generation row was written.
    {
        let raw = Connection::open(&path)?;
        raw.execute_batch(
            "CREATE TRIGGER fail_checkpoint BEFORE INSERT ON checkpoints
             WHEN NEW.generation = 3 BEGIN SELECT RAISE(ABORT, 'simulated failure'); END;",
        )?;
    }
    let err = store
        .record_generation(run, &record(3), &checkpoint(3))
        .err();
    assert!(matches!(err, Some(StoreError::Sqlite { .. })), "{err:?}");
    assert_eq!(
        store.history(run)?.len(),
        3,
        "the generation row outlived its failed commit"
    );
    assert_eq!(store.checkpoint(run)?, Some(checkpoint(2)));
    assert_eq!(store.run(run)?.summary.generations_done, 3);
    assert_eq!(store.latest_change()?, change_before);

    // Make the generation write fail: the checkpoint must stay at generation 2.
    {
        let raw = Connection::open(&path)?;
        raw.execute_batch(
            "DROP TRIGGER fail_checkpoint;
             CREATE TRIGGER fail_generation BEFORE INSERT ON generations
             WHEN NEW.generation = 3 BEGIN SELECT RAISE(ABORT, 'simulated failure'); END;",
        )?;
    }
    assert!(
        store
            .record_generation(run, &record(3), &checkpoint(3))
            .is_err()
    );
    assert_eq!(store.checkpoint(run)?, Some(checkpoint(2)));
    assert_eq!(store.history(run)?.len(), 3);

    {
        let raw = Connection::open(&path)?;
        raw.execute_batch("DROP TRIGGER fail_generation;")?;
    }
    store.record_generation(run, &record(3), &checkpoint(3))?;
    assert_eq!(store.checkpoint(run)?, Some(checkpoint(3)));
    assert_eq!(store.history(run)?.len(), 4);
    assert_eq!(store.latest_change()?, change_before + 1);
    Ok(())
}

#[test]
fn re_recording_a_generation_replaces_it_and_drops_later_ones() -> TestResult {
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    let run = store.create_run(&new_run("worm", 9))?;
    record_n(&mut store, run, 5)?;

    let mut again = record(2);
    again.stats.best = 99.5;
    again.stats.best = 99.5;
    again.best_program_json = r#"{"ops":["again"]}"#.to_owned();
    let ckpt = Checkpoint {
        generation: 2,
        data: b"resumed".to_vec(),
    };
    store.record_generation(run, &again, &ckpt)?;

    assert_eq!(
        store.history(run)?,
        vec![record(0), record(1), again.clone()]
    );
    assert_eq!(store.checkpoint(run)?, Some(ckpt));
    let summary = store.run(run)?.summary;
    assert_eq!(summary.generations_done, 3);
    assert_eq!(summary.best_fitness, Some(99.5));
    assert_eq!(store.generation(run, 2)?, again);
    Ok(())
}

#[test]
fn runs_are_listed_newest_first() -> TestResult {
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    assert!(store.list_runs()?.is_empty());
    let a = store.create_run(&new_run("ant", 1))?;
    let b = store.create_run(&new_run("bee", 2))?;
    let c = store.create_run(&new_run("cat", 3))?;
    record_n(&mut store, a, 2)?;
    let list = store.list_runs()?;
    let ids: Vec<RunId> = list.iter().map(|r| r.run_id).collect();
    assert_eq!(ids, vec![c, b, a]);
    assert!(a < b && b < c);
    assert_eq!(list[2].creature_name, "ant");
    assert_eq!(list[2].generations_done, 2);
    assert_eq!(list[2].best_fitness, Some(record(1).stats.best));
    assert_eq!(list[0].generations_done, 0);
    assert_eq!(list[0].best_fitness, None);
    assert_eq!(list[0].task, "walk");
    Ok(())
}

#[test]
fn every_u64_seed_round_trips() -> TestResult {
    let dir = TempDir::new()?;
    let path = db(&dir);
    let seeds = [
        0,
        1,
        i64::MAX as u64,
        i64::MAX as u64 + 1,
        u64::MAX - 1,
        u64::MAX,
    ];
    let mut ids = Vec::new();
    {
        let mut store = Store::open(&path)?;
        for seed in seeds {
            ids.push(store.create_run(&new_run("worm", seed))?);
        }
    }
    let store = Store::open_read_only(&path)?;
    for (id, seed) in ids.iter().zip(seeds) {
        assert_eq!(store.run(*id)?.summary.seed, seed);
    }
    Ok(())
}

#[test]
fn floats_round_trip_bit_for_bit() -> TestResult {
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    let run = store.create_run(&new_run("worm", 1))?;
    let mut r = record(0);
    r.stats.best = 0.1 + 0.2;
    r.stats.mean = f64::MIN_POSITIVE;
    r.stats.median = f64::MAX;
    r.stats.worst = -f64::MAX;
    r.stats.wall_seconds = -0.0;
    r.stats.std_dev = 5e-324;
    r.stats.mean_length = 1.0 / 3.0;
    r.stats.evaluations = i64::MAX as u64;
    r.stats.diversity = i64::MAX as usize;
    store.record_generation(run, &r, &checkpoint(0))?;
    let back = store.generation(run, 0)?;
    for (a, b) in [
        (r.stats.best, back.stats.best),
        (r.stats.mean, back.stats.mean),
        (r.stats.median, back.stats.median),
        (r.stats.worst, back.stats.worst),
        (r.stats.std_dev, back.stats.std_dev),
        (r.stats.mean_length, back.stats.mean_length),
        (r.stats.wall_seconds, back.stats.wall_seconds),
    ] {
        assert_eq!(a.to_bits(), b.to_bits());
    }
    assert_eq!(back, r);
    Ok(())
}

#[test]
fn a_distribution_round_trips_bit_for_bit_and_none_stays_none() -> TestResult {
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    let run = store.create_run(&new_run("worm", 1))?;
    let fitness = [
        -f64::MAX,
        -1e300,
        -0.0,
        5e-324,
        1e-7,
        0.1 + 0.2,
        1.0 / 3.0,
        1e21,
        f64::MAX,
    ];
    let mut r = record(0);
    r.distribution = Some(Distribution {
        fitness: fitness.to_vec(),
        unstable: 2,
        lengths: vec![0, 1, 1, 7, 8, 9, 10, 11, 12, 13, u32::MAX],
    });
    r.stats.non_finite = 2;
    store.record_generation(run, &r, &checkpoint(0))?;
    let back = store.generation(run, 0)?;
    let d = back
        .distribution
        .clone()
        .ok_or("the distribution was lost")?;
    assert_eq!(d.fitness.len(), fitness.len());
    for (a, b) in fitness.iter().zip(&d.fitness) {
        assert_eq!(a.to_bits(), b.to_bits(), "{a} read back as {b}");
    }
    assert_eq!(back, r);

    let mut empty = record(1);
    empty.distribution = None;
    // Without a distribution the store keeps no count of unstable programs.
    empty.stats.non_finite = 0;
    store.record_generation(run, &empty, &checkpoint(1))?;
    assert_eq!(store.generation(run, 1)?.distribution, None);
    assert_eq!(store.history(run)?, vec![r, empty]);
    Ok(())
}

#[test]
fn a_population_becomes_a_sorted_distribution() {
    let d = Distribution::from_population(
        &[3.0, f64::NEG_INFINITY, -1.0, f64::NAN, 2.0],
        &[9, 4, 7, 4, 1],
    );
    assert_eq!(d.fitness, vec![-1.0, 2.0, 3.0]);
    assert_eq!(d.unstable, 2);
    assert_eq!(d.lengths, vec![1, 4, 4, 7, 9]);
    assert_eq!(d.population(), 5);
}

#[test]
fn a_bad_distribution_is_refused_before_anything_is_written() -> TestResult {
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    let run = store.create_run(&new_run("worm", 1))?;
    let change = store.latest_change()?;
    let cases = [
        (vec![2.0, 1.0], 0, vec![1, 2], "not sorted"),
        (
            vec![1.0, f64::INFINITY],
            0,
            vec![1, 2],
            "finite values only",
        ),
        (vec![f64::NAN], 0, vec![1], "finite values only"),
        (vec![1.0, 2.0], 1, vec![1, 2], "2 lengths for 3 individuals"),
        (vec![1.0, 2.0], 0, vec![3, 2], "lengths are not sorted"),
    ];
    for (fitness, unstable, lengths, says) in cases {
        let mut r = record(0);
        r.stats.non_finite = unstable as usize;
        r.distribution = Some(Distribution {
            fitness,
            unstable,
            lengths,
        });
        let err = store.record_generation(run, &r, &checkpoint(0)).err();
        let message = err.as_ref().map(ToString::to_string).unwrap_or_default();
        assert!(
            matches!(err, Some(StoreError::InvalidRecord { generation: 0, .. })),
            "{err:?}"
        );
        assert!(message.contains(says), "{says:?} in {message}");
    }
    assert!(store.history(run)?.is_empty());
    assert_eq!(store.latest_change()?, change);
    Ok(())
}

#[test]
fn a_runs_best_fitness_is_the_best_of_any_generation() -> TestResult {
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    let run = store.create_run(&new_run("worm", 1))?;
    // Without elitism a generation's best may fall below an earlier one's.
    let mut falls = record(1);
    falls.stats.best = record(0).stats.best - 5.0;
    store.record_generation(run, &record(0), &checkpoint(0))?;
    store.record_generation(run, &falls, &checkpoint(1))?;
    let best = store.run(run)?.summary.best_fitness;
    assert_eq!(best, Some(record(0).stats.best));
    // A generation recorded again (a resume after a crash) drops the later ones.
    let mut lower = record(0);
    lower.stats.best = falls.stats.best - 1.0;
    store.record_generation(run, &lower, &checkpoint(0))?;
    assert_eq!(store.run(run)?.summary.best_fitness, Some(lower.stats.best));
    Ok(())
}

#[test]
fn the_unstable_count_is_one_count() -> TestResult {
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    let run = store.create_run(&new_run("worm", 1))?;
    let mut r = record(0);
    r.stats.non_finite = 3;
    let err = store.record_generation(run, &r, &checkpoint(0)).err();
    let message = err.as_ref().map(ToString::to_string).unwrap_or_default();
    assert!(
        message.contains("`non_finite` is 3 but the distribution counts 1"),
        "{message}"
    );
    let mut bare = record(0);
    bare.distribution = None;
    assert!(store.record_generation(run, &bare, &checkpoint(0)).is_err());
    bare.stats.non_finite = 0;
    store.record_generation(run, &bare, &checkpoint(0))?;
    assert_eq!(store.generation(run, 0)?, bare);
    Ok(())
}

#[test]
fn a_damaged_distribution_is_reported_not_misread() -> TestResult {
    let dir = TempDir::new()?;
    let path = db(&dir);
    let mut store = Store::open(&path)?;
    let run = store.create_run(&new_run("worm", 1))?;
    record_n(&mut store, run, 1)?;
    let raw = Connection::open(&path)?;
    for (column, value) in [
        ("fitness_json", "[1.0, oops]"),
        ("fitness_json", "[1.0, inf]"),
        ("fitness_json", "1.0"),
        ("lengths_json", "[-1]"),
        ("fitness_json", "[2.0, 1.0]"),
    ] {
        let before: String = raw.query_row(
            &format!("SELECT {column} FROM generations WHERE run_id = ?1"),
            [run.0],
            |r| r.get(0),
        )?;
        raw.execute(
            &format!("UPDATE generations SET {column} = ?1 WHERE run_id = ?2"),
            rusqlite::params![value, run.0],
        )?;
        let err = store.history(run).err();
        assert!(
            matches!(err, Some(StoreError::Corrupt { .. })),
            "{column} = {value}: {err:?}"
        );
        raw.execute(
            &format!("UPDATE generations SET {column} = ?1 WHERE run_id = ?2"),
            rusqlite::params![before, run.0],
        )?;
    }
    assert_eq!(store.history(run)?, vec![record(0)]);
    Ok(())
}

/// The schema of version 1 exactly as sinew 0.1 created it (before the distribution columns),
/// with a run of two generations in it.
fn version_1_store(path: &Path) -> TestResult {
    let raw = Connection::open(path)?;
    raw.execute_batch(
        "
        CREATE TABLE runs (
            run_id            INTEGER PRIMARY KEY AUTOINCREMENT,
            status            TEXT    NOT NULL
                              CHECK (status IN ('running', 'finished', 'interrupted')),
            creature_name     TEXT    NOT NULL,
            creature_text     TEXT    NOT NULL,
            creature_hash     TEXT    NOT NULL,
            task              TEXT    NOT NULL,
            seed              TEXT    NOT NULL,
            sinew_version     TEXT    NOT NULL,
            settings_json     TEXT    NOT NULL,
            generations_done  INTEGER NOT NULL DEFAULT 0,
            best_fitness      REAL,
            created_at        TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
            updated_at        TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
        );
        CREATE TABLE generations (
            run_id            INTEGER NOT NULL REFERENCES runs (run_id) ON DELETE CASCADE,
            generation        INTEGER NOT NULL CHECK (generation >= 0),
            best              REAL    NOT NULL,
            mean              REAL    NOT NULL,
            median            REAL    NOT NULL,
            worst             REAL    NOT NULL,
            std_dev           REAL    NOT NULL,
            mean_length       REAL    NOT NULL,
            diversity         INTEGER NOT NULL CHECK (diversity >= 0),
            evaluations       INTEGER NOT NULL CHECK (evaluations >= 0),
            wall_seconds      REAL    NOT NULL,
            best_fitness      REAL    NOT NULL,
            best_program_json TEXT    NOT NULL,
            PRIMARY KEY (run_id, generation)
        );
        CREATE TABLE checkpoints (
            run_id            INTEGER PRIMARY KEY REFERENCES runs (run_id) ON DELETE CASCADE,
            generation        INTEGER NOT NULL CHECK (generation >= 0),
            data              BLOB    NOT NULL
        );
        CREATE TABLE store_info (
            id                INTEGER PRIMARY KEY CHECK (id = 1),
            change_counter    INTEGER NOT NULL
        );
        INSERT INTO store_info (id, change_counter) VALUES (1, 3);
        INSERT INTO runs (status, creature_name, creature_text, creature_hash, task, seed,
                          sinew_version, settings_json, generations_done, best_fitness)
        VALUES ('interrupted', 'worm', 'creature worm { legs 4 }', '0123456789abcdef', 'walk',
                '7', '0.1.0', '{}', 2, 10.1);
        INSERT INTO generations VALUES (1, 0, 10.0, 5.0, 4.5, -1.25, 0.1, 12.5, 90, 100, 0.25,
                                        10.0, '{\"ops\":[0]}');
        INSERT INTO generations VALUES (1, 1, 10.1, 5.5, 5.5, -1.25, 0.1, 12.5, 89, 200, 0.25,
                                        10.1, '{\"ops\":[1]}');
        INSERT INTO checkpoints VALUES (1, 1, x'01');
        PRAGMA application_id = 1397313111;
        PRAGMA user_version = 1;
        ",
    )?;
    Ok(())
}

#[test]
fn a_version_1_store_is_read_as_it_is_and_upgraded_by_a_write_open() -> TestResult {
    let dir = TempDir::new()?;
    let path = db(&dir);
    version_1_store(&path)?;
    let run = RunId(1);

    // Reading commands (the web app, `sinew plot`) read it without changing a byte.
    let before = bytes(&path)?;
    {
        let reader = Store::open_read_only(&path)?;
        assert_eq!(reader.schema_version(), 1);
        let history = reader.history(run)?;
        assert_eq!(history.len(), 2);
        assert_eq!(history[1].stats.best, 10.1);
        assert_eq!(history[1].best_program_json, r#"{"ops":[1]}"#);
        assert!(history.iter().all(|g| g.distribution.is_none()));
        assert_eq!(reader.generation(run, 0)?.distribution, None);
    }
    assert_eq!(bytes(&path)?, before);

    // A writer upgrades it; the old rows keep their statistics and have no distribution.
    let mut store = Store::open(&path)?;
    assert_eq!(store.schema_version(), SCHEMA_VERSION);
    let old = store.history(run)?;
    assert_eq!(old.len(), 2);
    assert_eq!(
        (
            old[0].stats.generation,
            old[0].stats.best,
            old[0].stats.diversity
        ),
        (0, 10.0, 90)
    );
    assert!(old.iter().all(|g| g.distribution.is_none()));
    let raw = Connection::open(&path)?;
    let version: u32 = raw.query_row("PRAGMA user_version", [], |r| r.get(0))?;
    assert_eq!(version, SCHEMA_VERSION);
    let columns: i64 = raw.query_row(
        "SELECT count(*) FROM pragma_table_info('generations')
         WHERE name IN ('fitness_json', 'unstable', 'lengths_json')",
        [],
        |r| r.get(0),
    )?;
    assert_eq!(columns, 3);

    // The run goes on (as a resume would): the new generation has its distribution.
    store.record_generation(run, &record(2), &checkpoint(2))?;
    let history = Store::open_read_only(&path)?.history(run)?;
    assert_eq!(history.len(), 3);
    assert_eq!(history[2], record(2));
    assert!(history[2].distribution.is_some());
    assert!(history[..2].iter().all(|g| g.distribution.is_none()));
    Ok(())
}

#[test]
fn non_finite_statistics_and_mismatched_checkpoints_are_refused() -> TestResult {
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    let run = store.create_run(&new_run("worm", 1))?;
    let change = store.latest_change()?;
    let mut bad = Vec::new();
    for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut r = record(0);
        r.stats.mean = value;
        bad.push(r);
        let mut r = record(0);
        r.stats.best = value;
        bad.push(r);
    }
    let mut r = record(0);
    r.stats.evaluations = u64::MAX;
    bad.push(r);
    for r in &bad {
        let err = store.record_generation(run, r, &checkpoint(0)).err();
        assert!(
            matches!(err, Some(StoreError::InvalidRecord { generation: 0, .. })),
            "{err:?}"
        );
    }
    let err = store
        .record_generation(run, &record(1), &checkpoint(0))
        .err();
    assert!(
        matches!(err, Some(StoreError::InvalidRecord { .. })),
        "{err:?}"
    );
    let message = err.map(|e| e.to_string()).unwrap_or_default();
    assert!(message.contains("sinew.db"), "{message}");

    let mut nan = record(0);
    nan.stats.worst = f64::NAN;
    let message = store
        .record_generation(run, &nan, &checkpoint(0))
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(message.contains("`worst` is NaN"), "{message}");

    assert!(store.history(run)?.is_empty());
    assert_eq!(store.checkpoint(run)?, None);
    assert_eq!(store.latest_change()?, change);
    Ok(())
}

#[test]
fn unknown_runs_and_generations_are_reported() -> TestResult {
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    let run = store.create_run(&new_run("worm", 1))?;
    let missing = RunId(run.0 + 100);

    let message = store
        .run(missing)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(message.contains("sinew runs list"), "{message}");
    assert!(message.contains(&missing.to_string()), "{message}");
    assert!(matches!(
        store.history(missing),
        Err(StoreError::UnknownRun { run_id, .. }) if run_id == missing
    ));
    assert!(matches!(
        store.checkpoint(missing),
        Err(StoreError::UnknownRun { .. })
    ));
    assert!(matches!(
        store.history_csv(missing),
        Err(StoreError::UnknownRun { .. })
    ));
    assert!(matches!(
        store.set_status(missing, RunStatus::Finished),
        Err(StoreError::UnknownRun { .. })
    ));
    assert!(matches!(
        store.record_generation(missing, &record(0), &checkpoint(0)),
        Err(StoreError::UnknownRun { .. })
    ));
    assert!(matches!(
        store.generation(missing, 0),
        Err(StoreError::UnknownRun { .. })
    ));

    match store.generation(run, 0) {
        Err(StoreError::UnknownGeneration { available, .. }) => assert_eq!(available, None),
        other => panic!("expected UnknownGeneration, got {other:?}"),
    }
    record_n(&mut store, run, 1)?;
    match store.generation(run, 5) {
        Err(e @ StoreError::UnknownGeneration { .. }) => {
            let message = e.to_string();
            assert!(
                message.contains("only generation 0 is recorded"),
                "{message}"
            );
        }
        other => panic!("expected UnknownGeneration, got {other:?}"),
    }
    record_n(&mut store, run, 4)?;
    match store.generation(run, 7) {
        Err(e @ StoreError::UnknownGeneration { .. }) => {
            let message = e.to_string();
            assert!(message.contains("generations 0 to 3"), "{message}");
            assert!(matches!(
                e,
                StoreError::UnknownGeneration {
                    generation: 7,
                    available: Some((0, 3)),
                    ..
                }
            ));
        }
        other => panic!("expected UnknownGeneration, got {other:?}"),
    }
    Ok(())
}

#[test]
fn status_changes_are_recorded() -> TestResult {
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    let run = store.create_run(&new_run("worm", 1))?;
    let before = store.latest_change()?;
    for status in [
        RunStatus::Interrupted,
        RunStatus::Running,
        RunStatus::Finished,
    ] {
        store.set_status(run, status)?;
        assert_eq!(store.run(run)?.summary.status, status);
    }
    assert_eq!(store.latest_change()?, before + 3);
    Ok(())
}

#[test]
fn run_ids_and_statuses_parse_and_display() {
    assert_eq!("42".parse::<RunId>(), Ok(RunId(42)));
    assert_eq!(" 7 ".parse::<RunId>(), Ok(RunId(7)));
    assert_eq!(RunId(42).to_string(), "42");
    for bad in ["", "0", "-3", "abc", "1.5", "99999999999999999999"] {
        let err = bad.parse::<RunId>().err();
        let message = err.map(|e| e.to_string()).unwrap_or_default();
        assert!(message.contains("sinew runs list"), "{bad:?}: {message}");
    }
    for status in [
        RunStatus::Running,
        RunStatus::Finished,
        RunStatus::Interrupted,
    ] {
        assert_eq!(status.to_string().parse::<RunStatus>(), Ok(status));
    }
    assert_eq!(RunStatus::Interrupted.to_string(), "interrupted");
    assert!("done".parse::<RunStatus>().is_err());
}

#[test]
fn history_csv_lists_every_generation() -> TestResult {
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    let run = store.create_run(&new_run("worm", 1))?;
    assert_eq!(store.history_csv(run)?, format!("{HISTORY_CSV_HEADER}\n"));
    let mut first = record(0);
    first.stats.best = 0.1 + 0.2;
    first.stats.mean = 2.0;
    first.stats.median = -0.5;
    first.stats.worst = -3.0;
    first.stats.std_dev = 1e-7;
    first.stats.mean_length = 12.25;
    first.stats.diversity = 17;
    first.stats.evaluations = 1000;
    first.stats.wall_seconds = 1.5;
    store.record_generation(run, &first, &checkpoint(0))?;
    store.record_generation(run, &record(1), &checkpoint(1))?;
    let csv = store.history_csv(run)?;
    let r1 = record(1);
    let expected = format!(
        "generation,best,mean,median,worst,std_dev,mean_length,diversity,evaluations,wall_seconds\n\
         0,0.30000000000000004,2,-0.5,-3,0.0000001,12.25,17,1000,1.5\n\
         1,{},{},{},{},{},{},{},{},{}\n",
        r1.stats.best,
        r1.stats.mean,
        r1.stats.median,
        r1.stats.worst,
        r1.stats.std_dev,
        r1.stats.mean_length,
        r1.stats.diversity,
        r1.stats.evaluations,
        r1.stats.wall_seconds
    );
    assert_eq!(csv, expected);
    Ok(())
}

#[test]
fn a_read_only_store_needs_an_existing_file_and_never_writes() -> TestResult {
    let dir = TempDir::new()?;
    let path = db(&dir);
    match Store::open_read_only(&path) {
        Err(StoreError::NotFound { path: p }) => assert_eq!(p, path),
        other => panic!("expected NotFound, got {other:?}"),
    }
    assert!(!path.exists(), "a read-only open created the store");

    let run = {
        let mut store = Store::open(&path)?;
        let run = store.create_run(&new_run("worm", 1))?;
        record_n(&mut store, run, 2)?;
        run
    };
    let before = bytes(&path)?;
    {
        let mut reader = Store::open_read_only(&path)?;
        assert!(reader.is_read_only());
        assert_eq!(reader.history(run)?.len(), 2);
        assert_eq!(reader.list_runs()?.len(), 1);
        assert!(matches!(
            reader.create_run(&new_run("x", 1)),
            Err(StoreError::ReadOnly { .. })
        ));
        assert!(matches!(
            reader.set_status(run, RunStatus::Finished),
            Err(StoreError::ReadOnly { .. })
        ));
        assert!(matches!(
            reader.record_generation(run, &record(2), &checkpoint(2)),
            Err(StoreError::ReadOnly { .. })
        ));
    }
    assert_eq!(bytes(&path)?, before);
    Ok(())
}

#[test]
fn a_reader_sees_a_writers_generations_as_they_commit() -> TestResult {
    let dir = TempDir::new()?;
    let path = db(&dir);
    let mut writer = Store::open(&path)?;
    let run = writer.create_run(&new_run("worm", 1))?;
    let reader = Store::open_read_only(&path)?;
    assert!(reader.history(run)?.is_empty());
    let mut last_change = reader.latest_change()?;
    for g in 0..10 {
        writer.record_generation(run, &record(g), &checkpoint(g))?;
        let history = reader.history(run)?;
        assert_eq!(history.len(), g as usize + 1);
        assert_eq!(history.last(), Some(&record(g)));
        assert_eq!(reader.checkpoint(run)?, Some(checkpoint(g)));
        let change = reader.latest_change()?;
        assert!(change > last_change);
        last_change = change;
    }
    writer.set_status(run, RunStatus::Finished)?;
    assert_eq!(reader.run(run)?.summary.status, RunStatus::Finished);
    Ok(())
}

#[test]
fn two_writers_and_a_reader_share_one_store() -> TestResult {
    const GENERATIONS: u32 = 40;
    let dir = TempDir::new()?;
    let path = db(&dir);
    Store::open(&path)?;
    let reader = Store::open_read_only(&path)?;
    let done = AtomicBool::new(false);

    let (runs, reads) = thread::scope(|s| -> Result<(Vec<RunId>, usize), String> {
        let writers: Vec<_> = ["ant", "bee"]
            .into_iter()
            .map(|name| {
                let path = path.clone();
                s.spawn(move || -> Result<RunId, StoreError> {
                    let mut store = Store::open(&path)?;
                    let run = store.create_run(&new_run(name, 1))?;
                    record_n(&mut store, run, GENERATIONS)?;
                    store.set_status(run, RunStatus::Finished)?;
                    Ok(run)
                })
            })
            .collect();
        let polling = s.spawn(|| -> Result<usize, StoreError> {
            // A reader in its own thread: lengths only ever grow, and each history is whole.
            let store = Store::open_read_only(&path)?;
            let mut reads = 0;
            while !done.load(Ordering::SeqCst) {
                for summary in store.list_runs()? {
                    let history = store.history(summary.run_id)?;
                    for (i, r) in history.iter().enumerate() {
                        assert_eq!(r, &record(i as u32));
                    }
                    reads += 1;
                }
            }
            Ok(reads)
        });
        // Every writer is joined and the reader told to stop before any error is returned:
        // the scope joins the reader, so returning early would wait for it forever.
        let joined: Vec<_> = writers.into_iter().map(|w| w.join()).collect();
        done.store(true, Ordering::SeqCst);
        let mut runs = Vec::new();
        for w in joined {
            runs.push(
                w.map_err(|_| "a writer panicked".to_owned())?
                    .map_err(|e| e.to_string())?,
            );
        }
        let reads = polling
            .join()
            .map_err(|_| "the reader panicked".to_owned())?
            .map_err(|e| e.to_string())?;
        Ok((runs, reads))
    })?;
    assert!(reads > 0);
    for run in runs {
        assert_eq!(reader.history(run)?.len(), GENERATIONS as usize);
        let summary = reader.run(run)?.summary;
        assert_eq!(summary.status, RunStatus::Finished);
        assert_eq!(summary.generations_done, GENERATIONS);
        assert_eq!(reader.checkpoint(run)?, Some(checkpoint(GENERATIONS - 1)));
    }
    assert_eq!(reader.list_runs()?.len(), 2);
    Ok(())
}

/// The environment variable that makes [`crash_child`] act: the store path to crash in.
const CRASH_ENV: &str = "SINEW_STORE_CRASH_CHILD";

/// Run only as a child of [`a_killed_process_loses_at_most_the_generation_in_flight`]: records
/// five generations, starts writing a sixth, and dies mid-transaction without unwinding.
#[test]
#[ignore = "run by a_killed_process_loses_at_most_the_generation_in_flight"]
fn crash_child() -> TestResult {
    let Some(path) = std::env::var_os(CRASH_ENV) else {
        return Ok(());
    };
    let mut store = Store::open(&path)?;
    let run = store.create_run(&new_run("worm", 1))?;
    record_n(&mut store, run, 5)?;
    let raw = Connection::open(&path)?;
    raw.execute_batch("BEGIN IMMEDIATE")?;
    raw.execute(
        "INSERT INTO generations SELECT run_id, 5, best, mean, median, worst, std_dev,
             mean_length, diversity, evaluations, wall_seconds, best_fitness, best_program_json,
             fitness_json, unstable, lengths_json
         FROM generations WHERE generation = 4",
        [],
    )?;
    raw.execute("UPDATE checkpoints SET generation = 5, data = x'00'", [])?;
    raw.execute("UPDATE runs SET generations_done = 6", [])?;
    raw.cache_flush()?;
    std::process::abort();
}

#[test]
fn a_killed_process_loses_at_most_the_generation_in_flight() -> TestResult {
    let dir = TempDir::new()?;
    let path = db(&dir);
    let output = Command::new(std::env::current_exe()?)
        .args(["--exact", "crash_child", "--ignored", "--test-threads=1"])
        .env(CRASH_ENV, &path)
        .output()?;
    assert!(
        !output.status.success(),
        "the child did not crash: {}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stdout)
    );
    // Aborted mid-write, not failed early with an error (a schema change can do that).
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        assert_eq!(
            output.status.signal(),
            Some(6),
            "the child did not abort: {}\n{}",
            output.status,
            String::from_utf8_lossy(&output.stdout)
        );
    }
    let mut store = Store::open(&path)?;
    let runs = store.list_runs()?;
    assert_eq!(runs.len(), 1);
    let run = runs[0].run_id;
    assert_eq!(runs[0].generations_done, 5);
    assert_eq!(runs[0].status, RunStatus::Running);
    assert_eq!(store.history(run)?, (0..5).map(record).collect::<Vec<_>>());
    assert_eq!(store.checkpoint(run)?, Some(checkpoint(4)));
    // Resuming re-records the lost generation.
    store.record_generation(run, &record(5), &checkpoint(5))?;
    assert_eq!(store.history(run)?.len(), 6);
    Ok(())
}

#[test]
fn a_path_through_a_file_is_an_io_error_not_a_missing_store() -> TestResult {
    // `file.txt/runs.db`: the parent is a file, so the store can neither exist nor be made.
    let dir = TempDir::new()?;
    let file = dir.path().join("file.txt");
    std::fs::write(&file, "not a folder")?;
    let path = file.join("runs.db");
    for result in [
        Store::open_read_only(&path).map(|_| ()),
        Store::open(&path).map(|_| ()),
    ] {
        match result {
            Err(StoreError::Io { .. }) => {}
            other => panic!("expected an I/O error, got {other:?}"),
        }
    }
    assert_eq!(std::fs::read_to_string(&file)?, "not a folder");
    Ok(())
}

#[test]
fn equal_fitness_values_are_sorted_too() -> TestResult {
    // Many individuals of a generation often score the same; ties are in order.
    let dir = TempDir::new()?;
    let mut store = Store::open(db(&dir))?;
    let run = store.create_run(&new_run("ties", 1))?;
    let mut r = record(0);
    r.distribution = Some(Distribution {
        fitness: vec![-1.0, 0.5, 0.5, 0.5, 2.0],
        unstable: 0,
        lengths: vec![3, 3, 4, 9, 9],
    });
    r.stats.non_finite = 0;
    store.record_generation(run, &r, &checkpoint(0))?;
    assert_eq!(store.generation(run, 0)?, r);
    Ok(())
}

const OPEN_ENV: &str = "SINEW_STORE_OPEN_CHILD";

/// Set to `read` for a child that reads the store instead of writing to it.
const OPEN_MODE_ENV: &str = "SINEW_STORE_OPEN_CHILD_MODE";

/// Run only as a child of [`processes_that_create_one_store_at_once_all_open_it`]: opens the
/// store, which may not exist yet, and records one run; or, as a reader, opens it read-only
/// until it holds a run. A reader may find no store yet, or one whose schema is not written
/// yet (both say so, and it tries again), but nothing else.
#[test]
#[ignore = "run by processes_that_create_one_store_at_once_all_open_it"]
fn open_child() -> TestResult {
    let Some(path) = std::env::var_os(OPEN_ENV) else {
        return Ok(());
    };
    if std::env::var_os(OPEN_MODE_ENV).is_some_and(|m| m == "read") {
        let deadline = Instant::now() + Duration::from_secs(30);
        loop {
            match Store::open_read_only(&path) {
                Ok(store) if !store.list_runs()?.is_empty() => return Ok(()),
                Ok(_) | Err(StoreError::NotFound { .. } | StoreError::Uninitialized { .. }) => {}
                Err(e) => return Err(e.into()),
            }
            assert!(Instant::now() < deadline, "no run was recorded in 30 s");
            thread::sleep(Duration::from_millis(1));
        }
    }
    let mut store = Store::open(&path)?;
    store.create_run(&new_run("worm", 1))?;
    Ok(())
}

/// Three processes open one new store at the same moment, 20 times over, while three more
/// read it: each writer must open it (none may read a store being created as another
/// program's database, or give up on "database is locked"), a reader must never fail
/// but for a store not created yet (it retries a locked one, as a writer does), and the
/// store must hold the three runs.
#[test]
fn processes_that_create_one_store_at_once_all_open_it() -> TestResult {
    let dir = TempDir::new()?;
    for round in 0..20 {
        let path = dir.path().join(format!("shared-{round}.db"));
        let children = ["read", "write", "read", "write", "read", "write"]
            .into_iter()
            .map(|mode| {
                Command::new(std::env::current_exe()?)
                    .args(["--exact", "open_child", "--ignored", "--test-threads=1"])
                    .env(OPEN_ENV, &path)
                    .env(OPEN_MODE_ENV, mode)
                    .stdout(std::process::Stdio::piped())
                    .spawn()
            })
            .collect::<Result<Vec<_>, _>>()?;
        for child in children {
            let output = child.wait_with_output()?;
            assert!(
                output.status.success(),
                "round {round}: a process could not open the store:\n{}",
                String::from_utf8_lossy(&output.stdout)
            );
        }
        assert_eq!(Store::open(&path)?.list_runs()?.len(), 3, "round {round}");
    }
    Ok(())
}
