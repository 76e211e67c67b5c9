//! The store's schema: its identity marks, its versions, and the migrations between them.

use std::fs::File;
use std::io::{ErrorKind, Read};
use std::path::Path;

use rusqlite::Connection;

use crate::error::StoreError;

/// The SQLite `application_id` that marks a file as a sinew run store: `0x5349_4E57`, "SINW" in ASCII.
pub const APPLICATION_ID: i32 = 0x5349_4E57;

/// The first 16 bytes of every SQLite database file.
const SQLITE_HEADER: &[u8; 16] = b"SQLite format 3\0";

/// The schema migrations, in order: entry `i` takes a store from version `i` to version `i + 1`.
///
/// Version 1 is the initial schema. To change the schema, append one entry; never edit an
/// entry that has shipped. Each entry runs inside the transaction that also sets the new
/// `user_version`, so a failed migration leaves the store as it was.
pub(crate) const MIGRATIONS: &[&str] = &[
    // Version 1: the initial schema.
    "
    CREATE TABLE runs (
        run_id            INTEGER PRIMARY KEY AUTOINCREMENT,
        status            TEXT    NOT NULL
                          CHECK (status IN ('running', 'finished', 'interrupted')),
        creature_name     TEXT    NOT NULL,
        creature_text     TEXT    NOT NULL,
        creature_hash     TEXT    NOT NULL,
        task              TEXT    NOT NULL,
        seed              TEXT    NOT NULL,  -- u64 in decimal: SQLite integers are i64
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
    INSERT INTO store_info (id, change_counter) VALUES (1, 0);
    ",
    // Version 2: the whole population of each generation, for histograms and percentiles.
    // NULL in rows recorded before (they kept only the summary statistics).
    "
    -- The finite fitness of every individual, sorted ascending, as a JSON array of numbers
    -- in Rust's shortest round-trip form (read back bit for bit).
    ALTER TABLE generations ADD COLUMN fitness_json TEXT;
    -- How many individuals had a non-finite fitness (unstable), left out of fitness_json.
    ALTER TABLE generations ADD COLUMN unstable INTEGER CHECK (unstable >= 0);
    -- Every individual's program length in op-codes, sorted ascending, as a JSON array.
    ALTER TABLE generations ADD COLUMN lengths_json TEXT;
    ",
];

/// The oldest schema version a read-only open can read as it is (the columns added since then
/// read as absent). Older stores must be upgraded by a read-write open first.
pub(crate) const READABLE_FROM: u32 = 1;

/// The schema version this build writes and reads: the number of migrations.
pub const SCHEMA_VERSION: u32 = MIGRATIONS.len() as u32;

/// What an SQLite database turned out to be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Identity {
    /// No schema, no application id, no user version: free to become a store.
    Empty,
    /// A sinew store with this schema version.
    Sinew(u32),
    /// Some other program's database.
    Foreign {
        /// Its `application_id`.
        application_id: i32,
        /// Its `user_version`.
        user_version: i32,
        /// How many schema objects (tables, indexes, ...) it has.
        objects: i64,
    },
}

/// What the first bytes of a file say, read without SQLite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FileKind {
    /// There is no file.
    Missing,
    /// The file has no bytes.
    Empty,
    /// The file starts with the SQLite header.
    Sqlite,
}

/// Looks at the file at `path` without SQLite: missing, empty, or an SQLite database.
///
/// Anything else (a directory, a text file, a short file) is refused with
/// [`StoreError::NotAStore`]; the file is only read, never written.
pub(crate) fn inspect_file(path: &Path) -> Result<FileKind, StoreError> {
    let io = |source| StoreError::Io {
        path: path.to_owned(),
        source,
    };
    let not_a_store = |reason: &str| StoreError::NotAStore {
        path: path.to_owned(),
        reason: reason.to_owned(),
    };
    let meta = match std::fs::metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == ErrorKind::NotFound => return Ok(FileKind::Missing),
        Err(e) => return Err(io(e)),
    };
    if meta.is_dir() {
        return Err(not_a_store("it is a directory"));
    }
    if meta.len() == 0 {
        return Ok(FileKind::Empty);
    }
    // The first 16 bytes, or all there are (read_to_end retries interrupted reads).
    let mut head = Vec::with_capacity(SQLITE_HEADER.len());
    File::open(path)
        .map_err(io)?
        .take(SQLITE_HEADER.len() as u64)
        .read_to_end(&mut head)
        .map_err(io)?;
    if head.is_empty() {
        // The file was emptied between the metadata and the read.
        return Ok(FileKind::Empty);
    }
    if head.as_slice() != SQLITE_HEADER.as_slice() {
        return Err(not_a_store(
            "it does not begin with the SQLite database header",
        ));
    }
    Ok(FileKind::Sqlite)
}

/// Reads the identity marks of the database open on `conn`, without writing.
pub(crate) fn identify(conn: &Connection) -> rusqlite::Result<Identity> {
    // One statement, so one snapshot: read one by one, the three could straddle another
    // process's commit of a new store's schema (no mark yet, then its tables), and a store
    // being created would read as another program's database.
    let (application_id, user_version, objects): (i32, i32, i64) = conn.query_row(
        "SELECT (SELECT application_id FROM pragma_application_id), \
                (SELECT user_version FROM pragma_user_version), \
                (SELECT count(*) FROM sqlite_master)",
        [],
        |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)),
    )?;
    Ok(match (application_id, u32::try_from(user_version)) {
        (APPLICATION_ID, Ok(version)) => Identity::Sinew(version),
        (0, _) if user_version == 0 && objects == 0 => Identity::Empty,
        _ => Identity::Foreign {
            application_id,
            user_version,
            objects,
        },
    })
}

/// Turns an [`Identity`] into the schema version to migrate from (0 for an empty database),
/// refusing foreign databases and stores newer than this build.
pub(crate) fn accept(path: &Path, identity: Identity) -> Result<u32, StoreError> {
    match identity {
        Identity::Empty => Ok(0),
        Identity::Sinew(found) if found > SCHEMA_VERSION => Err(StoreError::TooNew {
            path: path.to_owned(),
            found,
            supported: SCHEMA_VERSION,
        }),
        Identity::Sinew(found) => Ok(found),
        Identity::Foreign {
            application_id,
            user_version,
            objects,
        } => Err(StoreError::NotAStore {
            path: path.to_owned(),
            reason: format!(
                "it is an SQLite database of another program: application_id {application_id:#x} \
                 (sinew's is {APPLICATION_ID:#x}), user_version {user_version}, \
                 {objects} schema objects"
            ),
        }),
    }
}

/// Brings the database on `conn` from schema version `from` to `migrations.len()`, marking it
/// as a sinew store. Call inside a transaction so that a failure changes nothing.
pub(crate) fn apply_migrations(
    conn: &Connection,
    migrations: &[&str],
    from: u32,
) -> rusqlite::Result<()> {
    let from_index = usize::try_from(from).unwrap_or(usize::MAX);
    if from_index >= migrations.len() {
        return Ok(());
    }
    for step in &migrations[from_index..] {
        conn.execute_batch(step)?;
    }
    let target = i64::try_from(migrations.len()).unwrap_or(i64::MAX);
    if from == 0 {
        conn.pragma_update(None, "application_id", APPLICATION_ID)?;
    }
    conn.pragma_update(None, "user_version", target)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fresh(migrations: &[&str]) -> rusqlite::Result<Connection> {
        let mut conn = Connection::open_in_memory()?;
        let tx = conn.transaction()?;
        apply_migrations(&tx, migrations, 0)?;
        tx.commit()?;
        Ok(conn)
    }

    #[test]
    fn initial_schema_marks_the_database() -> rusqlite::Result<()> {
        let conn = fresh(MIGRATIONS)?;
        assert_eq!(identify(&conn)?, Identity::Sinew(SCHEMA_VERSION));
        assert_eq!(SCHEMA_VERSION, 2);
        Ok(())
    }

    #[test]
    fn an_older_store_is_migrated_and_keeps_its_data() -> rusqlite::Result<()> {
        let v1 = &MIGRATIONS[..1];
        let mut conn = fresh(v1)?;
        assert_eq!(identify(&conn)?, Identity::Sinew(1));
        conn.execute(
            "INSERT INTO runs (status, creature_name, creature_text, creature_hash, task, seed,
                               sinew_version, settings_json)
             VALUES ('finished', 'worm', 'text', 'ab', 'walk', '7', '0.1.0', '{}')",
            [],
        )?;
        let v2 = [
            MIGRATIONS[0],
            "ALTER TABLE runs ADD COLUMN note TEXT NOT NULL DEFAULT 'none';",
        ];
        let from = accept(Path::new("mem"), identify(&conn)?).map_err(|_| {
            rusqlite::Error::InvalidParameterName("a v1 store must be accepted".into())
        })?;
        assert_eq!(from, 1);
        let tx = conn.transaction()?;
        apply_migrations(&tx, &v2, from)?;
        tx.commit()?;
        assert_eq!(identify(&conn)?, Identity::Sinew(2));
        let (name, note): (String, String) =
            conn.query_row("SELECT creature_name, note FROM runs", [], |r| {
                Ok((r.get(0)?, r.get(1)?))
            })?;
        assert_eq!((name.as_str(), note.as_str()), ("worm", "none"));
        Ok(())
    }

    #[test]
    fn a_failing_migration_changes_nothing() -> rusqlite::Result<()> {
        let mut conn = fresh(&MIGRATIONS[..1])?;
        let broken = [
            MIGRATIONS[0],
            "ALTER TABLE runs ADD COLUMN x TEXT; SELECT * FROM nope;",
        ];
        let tx = conn.transaction()?;
        assert!(apply_migrations(&tx, &broken, 1).is_err());
        drop(tx);
        assert_eq!(identify(&conn)?, Identity::Sinew(1));
        let has_x: i64 = conn.query_row(
            "SELECT count(*) FROM pragma_table_info('runs') WHERE name = 'x'",
            [],
            |r| r.get(0),
        )?;
        assert_eq!(has_x, 0);
        Ok(())
    }

    #[test]
    fn foreign_and_newer_databases_are_refused() {
        let path = Path::new("x.db");
        assert!(matches!(
            accept(path, Identity::Sinew(SCHEMA_VERSION + 1)),
            Err(StoreError::TooNew { found, supported, .. })
                if found == SCHEMA_VERSION + 1 && supported == SCHEMA_VERSION
        ));
        assert!(matches!(
            accept(
                path,
                Identity::Foreign {
                    application_id: 0,
                    user_version: 0,
                    objects: 1
                }
            ),
            Err(StoreError::NotAStore { .. })
        ));
        assert!(matches!(accept(path, Identity::Empty), Ok(0)));
    }
}
