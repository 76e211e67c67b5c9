//! The [`Store`]: opening a run store file and reading and writing its runs.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rusqlite::{Connection, OpenFlags, OptionalExtension, Row, TransactionBehavior, params};

use crate::error::StoreError;
use crate::schema::{self, FileKind, Identity, MIGRATIONS, READABLE_FROM, SCHEMA_VERSION};
use crate::types::{
    Checkpoint, Distribution, GenerationRecord, GenerationStats, NewRun, RunDetail, RunId,
    RunStatus, RunSummary,
};

/// The store file used when no `--store PATH` is given: `sinew.db` in the current directory.
pub const DEFAULT_STORE_PATH: &str = "sinew.db";

/// How long one connection waits for another's lock before giving up: 5 seconds.
pub const BUSY_TIMEOUT: Duration = Duration::from_secs(5);

/// How long [`Store::open`] and [`Store::open_read_only`] wait before they try again after
/// "database is locked".
const OPEN_RETRY_PAUSE: Duration = Duration::from_millis(10);

/// The header row of [`Store::history_csv`].
pub const HISTORY_CSV_HEADER: &str =
    "generation,best,mean,median,worst,std_dev,mean_length,diversity,evaluations,wall_seconds";

/// The SQL timestamp expression: ISO-8601 UTC with milliseconds, from SQLite's clock.
const NOW: &str = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

/// The columns of `runs` that make a [`RunSummary`], in the order [`summary_from_row`] reads them.
const SUMMARY_COLUMNS: &str = "run_id, status, creature_name, task, seed, generations_done, \
                               best_fitness, created_at, updated_at";

/// The columns of `generations` that make a [`GenerationRecord`], in [`raw_record`]'s order.
/// (The column `best_fitness` is always `best`: it is written for older readers, never read.)
const RECORD_COLUMNS: &str = "generation, best, mean, median, worst, std_dev, mean_length, \
                              diversity, evaluations, wall_seconds, best_program_json, \
                              fitness_json, unstable, lengths_json";

/// [`RECORD_COLUMNS`] for a store of schema version 1, which has no distribution columns.
const RECORD_COLUMNS_V1: &str = "generation, best, mean, median, worst, std_dev, mean_length, \
                                 diversity, evaluations, wall_seconds, \
                                 best_program_json, NULL, NULL, NULL";

/// An open run store: one SQLite file holding runs, their histories and their checkpoints.
///
/// The file is in WAL mode, so any number of readers (such as a web server using
/// [`Store::open_read_only`]) can read while one process writes; writers from several
/// processes take turns, each waiting up to [`BUSY_TIMEOUT`] for the other.
///
/// Every write is one transaction: a crash (even `kill -9`) loses at most the write in flight.
#[derive(Debug)]
pub struct Store {
    conn: Connection,
    path: PathBuf,
    read_only: bool,
    /// The schema version of the file: [`SCHEMA_VERSION`], or older for a read-only open.
    version: u32,
}

impl Store {
    /// Opens the run store at `path` for reading and writing, creating it if it is missing or
    /// an empty (0-byte) file.
    ///
    /// A file that is not a sinew store (not SQLite, or another program's SQLite database) is
    /// refused with [`StoreError::NotAStore`] and a store written by a newer sinew with
    /// [`StoreError::TooNew`]; both are left byte-for-byte untouched. A store with an older
    /// schema is migrated, in one transaction, to [`SCHEMA_VERSION`].
    ///
    /// Sets `journal_mode=WAL`, `synchronous=FULL`, `foreign_keys=ON` and a busy timeout of
    /// [`BUSY_TIMEOUT`].
    pub fn open(path: impl AsRef<Path>) -> Result<Store, StoreError> {
        let path = path.as_ref();
        retry_while_busy(|| Self::open_once(path))
    }

    /// One attempt of [`Store::open`].
    fn open_once(path: &Path) -> Result<Store, StoreError> {
        if schema::inspect_file(path)? == FileKind::Sqlite {
            // Identify it on a read-only connection first, so that nothing (not even a hot
            // journal rollback) touches a file that turns out not to be ours.
            let probe = open_connection(path, OpenFlags::SQLITE_OPEN_READ_ONLY)?;
            let identity = schema::identify(&probe).map_err(sqlite(path, "open"))?;
            schema::accept(path, identity)?;
            probe.close().map_err(|(_, e)| sqlite(path, "open")(e))?;
        }
        let flags = OpenFlags::SQLITE_OPEN_READ_WRITE | OpenFlags::SQLITE_OPEN_CREATE;
        let mut conn = open_connection(path, flags)?;
        let open_err = sqlite(path, "open");
        schema::accept(path, schema::identify(&conn).map_err(open_err)?)?;

        let mode: String = conn
            .pragma_update_and_check(None, "journal_mode", "wal", |r| r.get(0))
            .map_err(sqlite(path, "open"))?;
        if !mode.eq_ignore_ascii_case("wal") {
            return Err(StoreError::WalUnavailable {
                path: path.to_owned(),
                mode,
            });
        }
        // FULL: in WAL mode this costs one fsync of the WAL per commit (one per generation,
        // negligible next to evaluating a generation) and makes a recorded generation survive
        // power loss and OS crashes, not only process crashes.
        conn.pragma_update(None, "synchronous", "FULL")
            .map_err(sqlite(path, "open"))?;
        conn.pragma_update(None, "foreign_keys", "ON")
            .map_err(sqlite(path, "open"))?;

        // Initialize or migrate under the write lock, re-checking the identity inside it: another
        // process may have created or upgraded the store since we looked.
        let tx = conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .map_err(sqlite(path, "open"))?;
        let from = schema::accept(path, schema::identify(&tx).map_err(sqlite(path, "open"))?)?;
        if from < SCHEMA_VERSION {
            schema::apply_migrations(&tx, MIGRATIONS, from)
                .map_err(sqlite(path, "upgrade the schema of"))?;
        }
        tx.commit().map_err(sqlite(path, "open"))?;
        Ok(Store {
            conn,
            path: path.to_owned(),
            read_only: false,
            version: SCHEMA_VERSION,
        })
    }

    /// A new, empty run store in memory, gone when dropped: for runs nobody
    /// needs to keep (the Python package's `Evolution(store=None)`).
    pub fn in_memory() -> Result<Store, StoreError> {
        let path = Path::new(":memory:");
        let mut conn = Connection::open_in_memory().map_err(sqlite(path, "open"))?;
        conn.pragma_update(None, "foreign_keys", "ON")
            .map_err(sqlite(path, "open"))?;
        let tx = conn.transaction().map_err(sqlite(path, "open"))?;
        schema::apply_migrations(&tx, MIGRATIONS, 0)
            .map_err(sqlite(path, "upgrade the schema of"))?;
        tx.commit().map_err(sqlite(path, "open"))?;
        Ok(Store {
            conn,
            path: path.to_owned(),
            read_only: false,
            version: SCHEMA_VERSION,
        })
    }

    /// Opens the existing run store at `path` for reading only; nothing is ever written to it.
    ///
    /// Reads see every generation committed by a writer in another connection or process, up
    /// to the moment of each call. A store of an older schema version (from schema version 1
    /// on) is read as it is, without upgrading it: what it did not record reads as absent
    /// (a [`GenerationRecord::distribution`] of `None`). Fails with [`StoreError::NotFound`]
    /// if there is no file, [`StoreError::Uninitialized`] if it is empty or has no schema yet,
    /// [`StoreError::NeedsUpgrade`] if its schema is too old to be read as it is, and
    /// otherwise like [`Store::open`].
    pub fn open_read_only(path: impl AsRef<Path>) -> Result<Store, StoreError> {
        let path = path.as_ref();
        retry_while_busy(|| Self::open_read_only_once(path))
    }

    /// One attempt of [`Store::open_read_only`].
    fn open_read_only_once(path: &Path) -> Result<Store, StoreError> {
        match schema::inspect_file(path)? {
            FileKind::Missing => {
                return Err(StoreError::NotFound {
                    path: path.to_owned(),
                });
            }
            FileKind::Empty => {
                return Err(StoreError::Uninitialized {
                    path: path.to_owned(),
                });
            }
            FileKind::Sqlite => {}
        }
        let conn = open_connection(path, OpenFlags::SQLITE_OPEN_READ_ONLY)?;
        let identity = schema::identify(&conn).map_err(sqlite(path, "open"))?;
        if identity == Identity::Empty {
            return Err(StoreError::Uninitialized {
                path: path.to_owned(),
            });
        }
        let found = schema::accept(path, identity)?;
        if found < READABLE_FROM {
            return Err(StoreError::NeedsUpgrade {
                path: path.to_owned(),
                found,
                supported: SCHEMA_VERSION,
            });
        }
        conn.pragma_update(None, "query_only", "ON")
            .map_err(sqlite(path, "open"))?;
        Ok(Store {
            conn,
            path: path.to_owned(),
            read_only: true,
            version: found,
        })
    }

    /// The path the store was opened with.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Whether the store was opened with [`Store::open_read_only`].
    #[must_use]
    pub fn is_read_only(&self) -> bool {
        self.read_only
    }

    /// The schema version of the file as opened: [`SCHEMA_VERSION`] after [`Store::open`]
    /// (which upgrades), possibly older after [`Store::open_read_only`] (which never writes).
    #[must_use]
    pub fn schema_version(&self) -> u32 {
        self.version
    }

    /// Records a new run with status [`RunStatus::Running`] and no generations; returns its id.
    pub fn create_run(&mut self, run: &NewRun) -> Result<RunId, StoreError> {
        self.check_writable()?;
        let path = self.path.clone();
        let err = sqlite(&path, "create a run in");
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .map_err(&err)?;
        tx.execute(
            "INSERT INTO runs (status, creature_name, creature_text, creature_hash, task, seed,
                               sinew_version, settings_json)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
            params![
                RunStatus::Running.as_str(),
                run.creature_name,
                run.creature_text,
                run.creature_hash,
                run.task,
                run.seed.to_string(),
                run.sinew_version,
                run.settings_json,
            ],
        )
        .map_err(&err)?;
        let run_id = RunId(tx.last_insert_rowid());
        bump_change_counter(&tx).map_err(&err)?;
        tx.commit().map_err(&err)?;
        Ok(run_id)
    }

    /// Records one generation of a run in a single transaction: its statistics and best program,
    /// the run's new `generations_done`, `best_fitness` (the highest `stats.best` recorded) and
    /// `updated_at`, and `checkpoint` in place of the run's previous checkpoint.
    ///
    /// Either all of it is committed or none of it. Recording a generation that is already
    /// recorded replaces it and removes any later generations (this happens when a run resumes
    /// from its checkpoint after a crash), so the history always ends at the checkpoint.
    ///
    /// Refused with [`StoreError::InvalidRecord`] before anything is written if a statistic is
    /// NaN or infinite, `evaluations` exceeds `i64::MAX`, `checkpoint.generation` differs
    /// from `record.generation`, or the [`Distribution`] is not sorted, holds a non-finite
    /// fitness or has a different number of lengths than of individuals. A record without a
    /// distribution is stored without one (as generations before schema version 2 were).
    pub fn record_generation(
        &mut self,
        run_id: RunId,
        record: &GenerationRecord,
        checkpoint: &Checkpoint,
    ) -> Result<(), StoreError> {
        self.check_writable()?;
        let evaluations = self.validate(run_id, record, checkpoint)?;
        let path = self.path.clone();
        let err = sqlite(&path, "record a generation in");
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .map_err(&err)?;
        if !run_exists(&tx, run_id).map_err(&err)? {
            return Err(StoreError::UnknownRun { path, run_id });
        }
        tx.execute(
            "DELETE FROM generations WHERE run_id = ?1 AND generation > ?2",
            params![run_id.0, record.stats.generation],
        )
        .map_err(&err)?;
        let distribution = record.distribution.as_ref();
        let stats = &record.stats;
        // Checked by `validate`: the diversity is at most the population.
        let diversity = i64::try_from(stats.diversity).unwrap_or(i64::MAX);
        tx.execute(
            "INSERT OR REPLACE INTO generations
                 (run_id, generation, best, mean, median, worst, std_dev, mean_length,
                  diversity, evaluations, wall_seconds, best_fitness, best_program_json,
                  fitness_json, unstable, lengths_json)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)",
            params![
                run_id.0,
                stats.generation,
                stats.best,
                stats.mean,
                stats.median,
                stats.worst,
                stats.std_dev,
                stats.mean_length,
                diversity,
                evaluations,
                stats.wall_seconds,
                // The column `best_fitness` is `best`, kept for older readers of the schema.
                stats.best,
                record.best_program_json,
                distribution.map(|d| json_array(&d.fitness, |v| format!("{v:?}"))),
                distribution.map(|d| d.unstable),
                distribution.map(|d| json_array(&d.lengths, u32::to_string)),
            ],
        )
        .map_err(&err)?;
        tx.execute(
            "INSERT OR REPLACE INTO checkpoints (run_id, generation, data) VALUES (?1, ?2, ?3)",
            params![run_id.0, checkpoint.generation, checkpoint.data],
        )
        .map_err(&err)?;
        tx.execute(
            &format!(
                "UPDATE runs SET
                     generations_done = (SELECT count(*) FROM generations WHERE run_id = ?1),
                     best_fitness = (SELECT max(best) FROM generations WHERE run_id = ?1),
                     updated_at = {NOW}
                 WHERE run_id = ?1"
            ),
            params![run_id.0],
        )
        .map_err(&err)?;
        bump_change_counter(&tx).map_err(&err)?;
        tx.commit().map_err(&err)?;
        Ok(())
    }

    /// Extends a run: its settings become `settings_json` (the same settings
    /// with a larger generation limit) and its status `running`, in one
    /// transaction, so a crash leaves either the old run or the extended one.
    pub fn extend_run(&mut self, run_id: RunId, settings_json: &str) -> Result<(), StoreError> {
        self.update_run(
            run_id,
            "extend a run in",
            "settings_json = ?2, status = ?3",
            params![run_id.0, settings_json, RunStatus::Running.as_str()],
        )
    }

    /// Sets a run's status (and its `updated_at`), e.g. to [`RunStatus::Interrupted`] after
    /// Ctrl-C, [`RunStatus::Finished`] at the end, or back to [`RunStatus::Running`] on resume.
    pub fn set_status(&mut self, run_id: RunId, status: RunStatus) -> Result<(), StoreError> {
        self.update_run(
            run_id,
            "set a run's status in",
            "status = ?2",
            params![run_id.0, status.as_str()],
        )
    }

    /// Sets `columns` (SQL `name = ?2, ...`; `?1` is the run id) and `updated_at` of run
    /// `run_id` in one transaction, with `doing` in a failure's message.
    fn update_run(
        &mut self,
        run_id: RunId,
        doing: &'static str,
        columns: &str,
        values: &[&dyn rusqlite::ToSql],
    ) -> Result<(), StoreError> {
        self.check_writable()?;
        let path = self.path.clone();
        let err = sqlite(&path, doing);
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .map_err(&err)?;
        let changed = tx
            .execute(
                &format!("UPDATE runs SET {columns}, updated_at = {NOW} WHERE run_id = ?1"),
                values,
            )
            .map_err(&err)?;
        if changed == 0 {
            return Err(StoreError::UnknownRun { path, run_id });
        }
        bump_change_counter(&tx).map_err(&err)?;
        tx.commit().map_err(&err)?;
        Ok(())
    }

    /// All runs, newest (largest id) first.
    pub fn list_runs(&self) -> Result<Vec<RunSummary>, StoreError> {
        let err = sqlite(&self.path, "list the runs of");
        let mut stmt = self
            .conn
            .prepare(&format!(
                "SELECT {SUMMARY_COLUMNS} FROM runs ORDER BY run_id DESC"
            ))
            .map_err(&err)?;
        let rows = stmt.query_map([], raw_summary).map_err(&err)?;
        let mut out = Vec::new();
        for row in rows {
            out.push(self.summary(row.map_err(&err)?)?);
        }
        Ok(out)
    }

    /// One run's settings, creature and summary; [`StoreError::UnknownRun`] if there is none.
    pub fn run(&self, run_id: RunId) -> Result<RunDetail, StoreError> {
        let err = sqlite(&self.path, "read a run from");
        let found = self
            .conn
            .query_row(
                &format!(
                    "SELECT {SUMMARY_COLUMNS}, settings_json, creature_text, creature_hash,
                            sinew_version
                     FROM runs WHERE run_id = ?1"
                ),
                [run_id.0],
                |row| {
                    Ok((
                        raw_summary(row)?,
                        row.get::<_, String>(9)?,
                        row.get::<_, String>(10)?,
                        row.get::<_, String>(11)?,
                        row.get::<_, String>(12)?,
                    ))
                },
            )
            .optional()
            .map_err(&err)?;
        let Some((raw, settings_json, creature_text, creature_hash, sinew_version)) = found else {
            return Err(self.unknown_run(run_id));
        };
        Ok(RunDetail {
            summary: self.summary(raw)?,
            settings_json,
            creature_text,
            creature_hash,
            sinew_version,
        })
    }

    /// A run's recorded generations, in generation order (empty before the first is recorded).
    pub fn history(&self, run_id: RunId) -> Result<Vec<GenerationRecord>, StoreError> {
        let err = sqlite(&self.path, "read a run's history from");
        // One read transaction, so the existence check and the rows are one snapshot.
        let tx = self.conn.unchecked_transaction().map_err(&err)?;
        if !run_exists(&tx, run_id).map_err(&err)? {
            return Err(self.unknown_run(run_id));
        }
        let mut stmt = tx
            .prepare(&format!(
                "SELECT {} FROM generations WHERE run_id = ?1 ORDER BY generation",
                self.record_columns()
            ))
            .map_err(&err)?;
        let rows = stmt.query_map([run_id.0], raw_record).map_err(&err)?;
        let mut out = Vec::new();
        for row in rows {
            out.push(self.record(row.map_err(&err)?)?);
        }
        Ok(out)
    }

    /// One recorded generation of a run; [`StoreError::UnknownGeneration`] (naming the recorded
    /// range) if it is not recorded.
    pub fn generation(
        &self,
        run_id: RunId,
        generation: u32,
    ) -> Result<GenerationRecord, StoreError> {
        let err = sqlite(&self.path, "read a generation from");
        let tx = self.conn.unchecked_transaction().map_err(&err)?;
        if !run_exists(&tx, run_id).map_err(&err)? {
            return Err(self.unknown_run(run_id));
        }
        let found = tx
            .query_row(
                &format!(
                    "SELECT {} FROM generations WHERE run_id = ?1 AND generation = ?2",
                    self.record_columns()
                ),
                params![run_id.0, generation],
                raw_record,
            )
            .optional()
            .map_err(&err)?;
        if let Some(raw) = found {
            return self.record(raw);
        }
        let range: (Option<i64>, Option<i64>) = tx
            .query_row(
                "SELECT min(generation), max(generation) FROM generations WHERE run_id = ?1",
                [run_id.0],
                |r| Ok((r.get(0)?, r.get(1)?)),
            )
            .map_err(&err)?;
        let available = match range {
            (Some(first), Some(last)) => Some((
                self.to_u32(first, "a generation number")?,
                self.to_u32(last, "a generation number")?,
            )),
            _ => None,
        };
        Err(StoreError::UnknownGeneration {
            path: self.path.clone(),
            run_id,
            generation,
            available,
        })
    }

    /// A run's checkpoint (the state after its latest recorded generation), or `None` if no
    /// generation has been recorded.
    pub fn checkpoint(&self, run_id: RunId) -> Result<Option<Checkpoint>, StoreError> {
        let err = sqlite(&self.path, "read a checkpoint from");
        let tx = self.conn.unchecked_transaction().map_err(&err)?;
        if !run_exists(&tx, run_id).map_err(&err)? {
            return Err(self.unknown_run(run_id));
        }
        let found: Option<(i64, Vec<u8>)> = tx
            .query_row(
                "SELECT generation, data FROM checkpoints WHERE run_id = ?1",
                [run_id.0],
                |r| Ok((r.get(0)?, r.get(1)?)),
            )
            .optional()
            .map_err(&err)?;
        match found {
            Some((generation, data)) => Ok(Some(Checkpoint {
                generation: self.to_u32(generation, "a checkpoint's generation")?,
                data,
            })),
            None => Ok(None),
        }
    }

    /// A counter that grows by one with every committed write to the store (by any process).
    ///
    /// Cheap to read (one row), so a web server can poll it and re-read only when it changed.
    /// Starts at 0 in a new store.
    pub fn latest_change(&self) -> Result<u64, StoreError> {
        let value: i64 = self
            .conn
            .query_row(
                "SELECT change_counter FROM store_info WHERE id = 1",
                [],
                |r| r.get(0),
            )
            .map_err(sqlite(&self.path, "read the change counter of"))?;
        u64::try_from(value).map_err(|_| self.corrupt(format!("the change counter is {value}")))
    }

    /// A run's history as CSV: the header [`HISTORY_CSV_HEADER`], then one line per recorded
    /// generation in order, each ending in `\n`. Floats use Rust's shortest round-trip `{}` form.
    pub fn history_csv(&self, run_id: RunId) -> Result<String, StoreError> {
        let mut csv = String::from(HISTORY_CSV_HEADER);
        csv.push('\n');
        for g in self.history(run_id)? {
            // Writing to a String cannot fail.
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{},{}",
                g.stats.generation,
                g.stats.best,
                g.stats.mean,
                g.stats.median,
                g.stats.worst,
                g.stats.std_dev,
                g.stats.mean_length,
                g.stats.diversity,
                g.stats.evaluations,
                g.stats.wall_seconds
            );
        }
        Ok(csv)
    }

    /// The columns that make a [`GenerationRecord`] in this store's schema version.
    fn record_columns(&self) -> &'static str {
        if self.version >= 2 {
            RECORD_COLUMNS
        } else {
            RECORD_COLUMNS_V1
        }
    }

    fn check_writable(&self) -> Result<(), StoreError> {
        if self.read_only {
            return Err(StoreError::ReadOnly {
                path: self.path.clone(),
            });
        }
        Ok(())
    }

    /// Checks a record before writing it; returns `evaluations` as SQLite's integer type.
    fn validate(
        &self,
        run_id: RunId,
        record: &GenerationRecord,
        checkpoint: &Checkpoint,
    ) -> Result<i64, StoreError> {
        let invalid = |reason: String| StoreError::InvalidRecord {
            path: self.path.clone(),
            run_id,
            generation: record.stats.generation,
            reason,
        };
        let stats = &record.stats;
        let fields = [
            ("best", stats.best),
            ("mean", stats.mean),
            ("median", stats.median),
            ("worst", stats.worst),
            ("std_dev", stats.std_dev),
            ("mean_length", stats.mean_length),
            ("wall_seconds", stats.wall_seconds),
        ];
        for (name, value) in fields {
            if !value.is_finite() {
                return Err(invalid(format!(
                    "`{name}` is {value}; every statistic must be a finite number, so clamp or \
                     replace non-finite fitness values before recording"
                )));
            }
        }
        let unstable = record.distribution.as_ref().map_or(0, |d| d.unstable);
        if u32::try_from(stats.non_finite).ok() != Some(unstable) {
            return Err(invalid(format!(
                "`non_finite` is {} but the distribution counts {unstable} unstable programs; \
                 the store keeps one count, so give both from the same population",
                stats.non_finite
            )));
        }
        if let Some(d) = &record.distribution {
            check_distribution(d).map_err(invalid)?;
        }
        if checkpoint.generation != stats.generation {
            return Err(invalid(format!(
                "the checkpoint is for generation {}; record a generation together with the \
                 checkpoint taken right after it",
                checkpoint.generation
            )));
        }
        if i64::try_from(stats.diversity).is_err() {
            return Err(invalid(format!("`diversity` is {}", stats.diversity)));
        }
        i64::try_from(stats.evaluations).map_err(|_| {
            invalid(format!(
                "`evaluations` is {}, more than the largest storable count {}",
                stats.evaluations,
                i64::MAX
            ))
        })
    }

    fn unknown_run(&self, run_id: RunId) -> StoreError {
        StoreError::UnknownRun {
            path: self.path.clone(),
            run_id,
        }
    }

    fn corrupt(&self, what: String) -> StoreError {
        StoreError::Corrupt {
            path: self.path.clone(),
            what,
        }
    }

    fn to_u32(&self, value: i64, what: &str) -> Result<u32, StoreError> {
        u32::try_from(value).map_err(|_| self.corrupt(format!("{what} is {value}")))
    }

    fn summary(&self, raw: RawSummary) -> Result<RunSummary, StoreError> {
        let run_id = RunId(raw.run_id);
        let status = raw
            .status
            .parse::<RunStatus>()
            .map_err(|e| self.corrupt(format!("run {run_id} has an unknown status: {e}")))?;
        let seed = raw.seed.parse::<u64>().map_err(|_| {
            self.corrupt(format!(
                "run {run_id} has the seed `{}`, not a u64",
                raw.seed
            ))
        })?;
        Ok(RunSummary {
            run_id,
            status,
            creature_name: raw.creature_name,
            task: raw.task,
            seed,
            generations_done: self.to_u32(
                raw.generations_done,
                &format!("run {run_id}'s generations_done"),
            )?,
            best_fitness: raw.best_fitness,
            created_at: raw.created_at,
            updated_at: raw.updated_at,
        })
    }

    fn record(&self, raw: RawRecord) -> Result<GenerationRecord, StoreError> {
        let distribution = self.distribution(&raw)?;
        let stats = GenerationStats {
            generation: self.to_u32(raw.generation, "a generation number")?,
            best: raw.best,
            mean: raw.mean,
            median: raw.median,
            worst: raw.worst,
            std_dev: raw.std_dev,
            mean_length: raw.mean_length,
            diversity: usize::try_from(raw.diversity).map_err(|_| {
                self.corrupt(format!("a generation's diversity is {}", raw.diversity))
            })?,
            evaluations: u64::try_from(raw.evaluations).map_err(|_| {
                self.corrupt(format!("a generation's evaluations is {}", raw.evaluations))
            })?,
            non_finite: distribution.as_ref().map_or(0, |d| d.unstable as usize),
            wall_seconds: raw.wall_seconds,
        };
        Ok(GenerationRecord {
            stats,
            distribution,
            best_program_json: raw.best_program_json,
        })
    }

    /// The distribution of a row: `None` when it was recorded without one.
    fn distribution(&self, raw: &RawRecord) -> Result<Option<Distribution>, StoreError> {
        let (Some(fitness), Some(unstable), Some(lengths)) =
            (&raw.fitness_json, raw.unstable, &raw.lengths_json)
        else {
            return Ok(None);
        };
        let damaged = |what: &str| {
            self.corrupt(format!(
                "generation {}'s {what} is not what sinew writes",
                raw.generation
            ))
        };
        let distribution = Distribution {
            fitness: parse_json_array(fitness, |t| t.parse::<f64>().ok().filter(|v| v.is_finite()))
                .ok_or_else(|| damaged("fitness_json"))?,
            unstable: u32::try_from(unstable).map_err(|_| damaged("unstable count"))?,
            lengths: parse_json_array(lengths, |t| t.parse::<u32>().ok())
                .ok_or_else(|| damaged("lengths_json"))?,
        };
        check_distribution(&distribution).map_err(|reason| {
            self.corrupt(format!(
                "generation {}'s distribution is damaged: {reason}",
                raw.generation
            ))
        })?;
        Ok(Some(distribution))
    }
}

/// Checks what [`Store::record_generation`] promises of a [`Distribution`]; the reason if not.
fn check_distribution(d: &Distribution) -> Result<(), String> {
    if let Some(bad) = d.fitness.iter().find(|v| !v.is_finite()) {
        return Err(format!(
            "the distribution lists the fitness {bad}; list finite values only and count the \
             others in `unstable` (Distribution::from_population does)"
        ));
    }
    if d.fitness.windows(2).any(|w| w[0] > w[1]) {
        return Err(
            "the distribution's fitness is not sorted ascending (Distribution::from_population \
             sorts it)"
                .to_owned(),
        );
    }
    if d.lengths.windows(2).any(|w| w[0] > w[1]) {
        return Err(
            "the distribution's lengths are not sorted ascending (Distribution::from_population \
             sorts them)"
                .to_owned(),
        );
    }
    if d.lengths.len() != d.population() {
        return Err(format!(
            "the distribution has {} lengths for {} individuals ({} fitness values and {} \
             unstable); give one length per individual",
            d.lengths.len(),
            d.population(),
            d.fitness.len(),
            d.unstable
        ));
    }
    Ok(())
}

/// `values` as a JSON array, each written by `write` (which must give a JSON number).
fn json_array<T>(values: &[T], write: impl Fn(&T) -> String) -> String {
    let mut out = String::with_capacity(values.len() * 8 + 2);
    out.push('[');
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str(&write(v));
    }
    out.push(']');
    out
}

/// A JSON array of numbers as [`json_array`] writes it, each read by `read`; `None` if the
/// text is not such an array or `read` refuses an element.
///
/// Read here rather than with serde_json because its default float parser may be one unit in
/// the last place off, and Rust's `f64` parser is exact: a stored fitness reads back bit for bit.
fn parse_json_array<T>(text: &str, read: impl Fn(&str) -> Option<T>) -> Option<Vec<T>> {
    let inner = text.trim().strip_prefix('[')?.strip_suffix(']')?.trim();
    if inner.is_empty() {
        return Some(Vec::new());
    }
    inner.split(',').map(|t| read(t.trim())).collect()
}

/// `attempt`, tried again while it fails with "database is locked", up to [`BUSY_TIMEOUT`].
///
/// SQLite's busy handler does not cover every wait while opening: a process that finds a
/// store being created by another (its journal mode switching to WAL, its schema being
/// written) can get "database is locked" at once. Opening, to write or to read, changes
/// nothing until its one transaction commits, so it is tried again like any other wait for
/// the lock.
fn retry_while_busy<T>(
    mut attempt: impl FnMut() -> Result<T, StoreError>,
) -> Result<T, StoreError> {
    let started = Instant::now();
    loop {
        match attempt() {
            Err(e) if e.is_busy() && started.elapsed() < BUSY_TIMEOUT => {
                std::thread::sleep(OPEN_RETRY_PAUSE);
            }
            result => return result,
        }
    }
}

/// Opens a connection with `flags` and the busy timeout; never interprets `path` as a URI.
fn open_connection(path: &Path, flags: OpenFlags) -> Result<Connection, StoreError> {
    let conn = Connection::open_with_flags(path, flags | OpenFlags::SQLITE_OPEN_NO_MUTEX)
        .map_err(sqlite(path, "open"))?;
    conn.busy_timeout(BUSY_TIMEOUT)
        .map_err(sqlite(path, "open"))?;
    Ok(conn)
}

/// Makes a function wrapping an SQLite error into [`StoreError::Sqlite`] for `path`.
fn sqlite(path: &Path, action: &'static str) -> impl Fn(rusqlite::Error) -> StoreError + use<> {
    let path = path.to_owned();
    move |source| StoreError::Sqlite {
        path: path.clone(),
        action,
        source,
    }
}

fn run_exists(conn: &Connection, run_id: RunId) -> rusqlite::Result<bool> {
    conn.query_row("SELECT 1 FROM runs WHERE run_id = ?1", [run_id.0], |_| {
        Ok(())
    })
    .optional()
    .map(|found| found.is_some())
}

fn bump_change_counter(conn: &Connection) -> rusqlite::Result<()> {
    conn.execute(
        "UPDATE store_info SET change_counter = change_counter + 1 WHERE id = 1",
        [],
    )
    .map(|_| ())
}

/// A `runs` row as SQLite returns it, before the checks that need the store's path.
struct RawSummary {
    run_id: i64,
    status: String,
    creature_name: String,
    task: String,
    seed: String,
    generations_done: i64,
    best_fitness: Option<f64>,
    created_at: String,
    updated_at: String,
}

fn raw_summary(row: &Row<'_>) -> rusqlite::Result<RawSummary> {
    Ok(RawSummary {
        run_id: row.get(0)?,
        status: row.get(1)?,
        creature_name: row.get(2)?,
        task: row.get(3)?,
        seed: row.get(4)?,
        generations_done: row.get(5)?,
        best_fitness: row.get(6)?,
        created_at: row.get(7)?,
        updated_at: row.get(8)?,
    })
}

/// A `generations` row as SQLite returns it.
struct RawRecord {
    generation: i64,
    best: f64,
    mean: f64,
    median: f64,
    worst: f64,
    std_dev: f64,
    mean_length: f64,
    diversity: i64,
    evaluations: i64,
    wall_seconds: f64,
    best_program_json: String,
    fitness_json: Option<String>,
    unstable: Option<i64>,
    lengths_json: Option<String>,
}

fn raw_record(row: &Row<'_>) -> rusqlite::Result<RawRecord> {
    Ok(RawRecord {
        generation: row.get(0)?,
        best: row.get(1)?,
        mean: row.get(2)?,
        median: row.get(3)?,
        worst: row.get(4)?,
        std_dev: row.get(5)?,
        mean_length: row.get(6)?,
        diversity: row.get(7)?,
        evaluations: row.get(8)?,
        wall_seconds: row.get(9)?,
        best_program_json: row.get(10)?,
        fitness_json: row.get(11)?,
        unstable: row.get(12)?,
        lengths_json: row.get(13)?,
    })
}
