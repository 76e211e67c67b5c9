//! Evolutions started from the browser: a queue run one at a time on a worker thread of its own,
//! each exactly as `sinew evolve` runs it ([`sinew_evolve::start`] and [`sinew_evolve::resume`]
//! into the server's store).
//!
//! One run at a time, because one run already uses every core (its evaluation pool has one
//! thread per core); the others wait in order. The HTTP side never waits for a run: it only
//! reads the queue's state under a short lock, and the store through its own read-only
//! connections, so pages stay responsive while a run keeps the cores busy. A stop is a flag the
//! run polls after each generation: the generation in progress is committed first, the run is
//! marked interrupted, and `resume` continues it bit for bit. A run that fails leaves the store
//! as its last committed generation left it (every generation is one transaction).

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{SystemTime, UNIX_EPOCH};

use serde::Serialize;
use sinew_evolve::{EvolveSettings, GenerationReport, Observer};
use sinew_store::{RunId, Store};

/// Most jobs waiting in the queue at once: 64. One more is refused (503) until one starts.
pub(crate) const MAX_QUEUED: usize = 64;
/// Most ended jobs the server remembers (for `GET /api/jobs`): 500; older ones are forgotten
/// (their runs stay in the store).
const MAX_REMEMBERED: usize = 500;

/// How far a job has come.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum JobState {
    /// Waiting for the runs before it.
    Queued,
    /// Evaluating generations.
    Running,
    /// Asked to stop; finishing its current generation.
    Stopping,
    /// Reached its last generation or target.
    Finished,
    /// Stopped by the user (the run is interrupted and can be resumed), or cancelled in the queue.
    Stopped,
    /// Ended by an error (the message says which); generations committed before it stay.
    Failed,
}

/// What a job runs.
#[derive(Clone, Debug)]
pub(crate) enum Work {
    /// A new run of this creature file with these settings.
    Start {
        /// The creature file.
        creature_text: String,
        /// The settings, validated.
        settings: Box<EvolveSettings>,
    },
    /// Continue this interrupted run.
    Resume(RunId),
}

/// One job, as `GET /api/jobs` shows it.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct JobJson {
    /// The job's number on this server (from 1).
    pub id: u64,
    /// `start` or `resume`.
    pub kind: &'static str,
    /// The creature's name.
    pub creature: String,
    /// Where it is.
    pub state: JobState,
    /// The run it records into, once it has one.
    pub run_id: Option<i64>,
    /// Generations recorded by the run so far.
    pub generations_done: u32,
    /// Generations it was asked for, if bounded.
    pub generations_planned: Option<u32>,
    /// The best fitness so far.
    pub best_fitness: Option<f64>,
    /// Why it failed.
    pub error: Option<String>,
    /// When it was queued, seconds since 1970.
    pub queued_at: u64,
}

struct Job {
    view: JobJson,
    work: Work,
    stop: Arc<AtomicBool>,
}

struct Queue {
    next_id: u64,
    jobs: Vec<Job>,
    worker: bool,
}

/// The queue of evolutions a server runs, shared by every request.
#[derive(Clone)]
pub(crate) struct Jobs {
    shared: Arc<(Mutex<Queue>, Condvar)>,
    store: PathBuf,
}

impl std::fmt::Debug for Jobs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Jobs")
            .field("store", &self.store)
            .finish_non_exhaustive()
    }
}

impl Jobs {
    /// An empty queue recording into the store at `store`. The worker thread starts with the
    /// first job.
    pub(crate) fn new(store: PathBuf) -> Self {
        Self {
            shared: Arc::new((
                Mutex::new(Queue {
                    next_id: 1,
                    jobs: Vec::new(),
                    worker: false,
                }),
                Condvar::new(),
            )),
            store,
        }
    }

    fn lock(&self) -> MutexGuard<'_, Queue> {
        // A panic while holding the lock would be a bug; the queue's data stays usable.
        self.shared
            .0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// Queues `work` and returns the job as it stands.
    ///
    /// # Errors
    /// 503 when [`MAX_QUEUED`] jobs wait already, or the OS refused the worker thread.
    pub(crate) fn submit(
        &self,
        work: Work,
        creature: String,
        planned: Option<u32>,
    ) -> Result<JobJson, crate::error::ApiError> {
        let mut queue = self.lock();
        let waiting = queue
            .jobs
            .iter()
            .filter(|j| j.view.state == JobState::Queued)
            .count();
        if waiting >= MAX_QUEUED {
            return Err(crate::error::ApiError::unavailable(format!(
                "{waiting} runs are waiting already, the most this server queues; start this \
                 one when one of them has started, or stop some"
            )));
        }
        // Forget the oldest ended jobs beyond the memory's bound (their runs stay stored).
        let ended = |j: &Job| {
            matches!(
                j.view.state,
                JobState::Finished | JobState::Stopped | JobState::Failed
            )
        };
        while queue.jobs.len() >= MAX_REMEMBERED {
            match queue.jobs.iter().position(ended) {
                Some(i) => {
                    queue.jobs.remove(i);
                }
                None => break,
            }
        }
        let id = queue.next_id;
        queue.next_id += 1;
        let view = JobJson {
            id,
            kind: match work {
                Work::Start { .. } => "start",
                Work::Resume(_) => "resume",
            },
            creature,
            state: JobState::Queued,
            run_id: match work {
                Work::Resume(run) => Some(run.0),
                Work::Start { .. } => None,
            },
            generations_done: 0,
            generations_planned: planned,
            best_fitness: None,
            error: None,
            queued_at: SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map_or(0, |d| d.as_secs()),
        };
        queue.jobs.push(Job {
            view: view.clone(),
            work,
            stop: Arc::new(AtomicBool::new(false)),
        });
        if !queue.worker {
            let jobs = self.clone();
            std::thread::Builder::new()
                .name("sinew-evolve".to_owned())
                .spawn(move || jobs.work())
                .map_err(|e| {
                    crate::error::ApiError::unavailable(format!(
                        "could not start the evolution thread: {e}"
                    ))
                })?;
            queue.worker = true;
        }
        self.shared.1.notify_all();
        Ok(view)
    }

    /// Every job, newest first.
    pub(crate) fn list(&self) -> Vec<JobJson> {
        self.lock()
            .jobs
            .iter()
            .rev()
            .map(|j| j.view.clone())
            .collect()
    }

    /// `true` when a queued or running job works on run `run`.
    pub(crate) fn busy_with(&self, run: RunId) -> bool {
        self.lock().jobs.iter().any(|j| {
            j.view.run_id == Some(run.0)
                && matches!(
                    j.view.state,
                    JobState::Queued | JobState::Running | JobState::Stopping
                )
        })
    }

    /// Asks job `id` to stop (a queued job is dropped from the queue); `None` for an unknown
    /// job. Stopping a job that has ended changes nothing.
    pub(crate) fn stop(&self, id: u64) -> Option<JobJson> {
        let mut queue = self.lock();
        let job = queue.jobs.iter_mut().find(|j| j.view.id == id)?;
        job.stop.store(true, Ordering::SeqCst);
        match job.view.state {
            JobState::Queued => job.view.state = JobState::Stopped,
            JobState::Running => job.view.state = JobState::Stopping,
            _ => {}
        }
        Some(job.view.clone())
    }

    /// Asks the job recording run `run` to stop; `None` when no job runs it.
    pub(crate) fn stop_run(&self, run: RunId) -> Option<JobJson> {
        let id = self.lock().jobs.iter().rev().find_map(|j| {
            (j.view.run_id == Some(run.0)
                && matches!(j.view.state, JobState::Queued | JobState::Running))
            .then_some(j.view.id)
        })?;
        self.stop(id)
    }

    fn update(&self, id: u64, f: impl FnOnce(&mut JobJson)) {
        if let Some(job) = self.lock().jobs.iter_mut().find(|j| j.view.id == id) {
            f(&mut job.view);
        }
    }

    /// The worker: takes the oldest queued job, runs it, forever.
    fn work(&self) {
        loop {
            let (id, work, stop) = {
                let mut queue = self.lock();
                loop {
                    if let Some(job) = queue
                        .jobs
                        .iter_mut()
                        .find(|j| j.view.state == JobState::Queued)
                    {
                        job.view.state = JobState::Running;
                        break (job.view.id, job.work.clone(), Arc::clone(&job.stop));
                    }
                    queue = self
                        .shared
                        .1
                        .wait(queue)
                        .unwrap_or_else(std::sync::PoisonError::into_inner);
                }
            };
            let result = self.run(id, &work, &stop);
            self.update(id, |view| match result {
                Ok(status) => {
                    view.state = if status == sinew_store::RunStatus::Finished {
                        JobState::Finished
                    } else {
                        JobState::Stopped
                    };
                }
                Err(e) => {
                    view.state = JobState::Failed;
                    view.error = Some(e);
                }
            });
            self.shared.1.notify_all();
        }
    }

    /// Stops every job (queued ones never start; the running one finishes its generation and
    /// is marked interrupted, so `sinew evolve --resume` or a later server continues it) and
    /// waits at most `timeout` for that. Returns the runs that were stopped mid-way.
    pub(crate) fn shutdown(&self, timeout: std::time::Duration) -> Vec<i64> {
        let deadline = std::time::Instant::now() + timeout;
        let mut queue = self.lock();
        let mut stopped = Vec::new();
        for job in &mut queue.jobs {
            match job.view.state {
                JobState::Queued => job.view.state = JobState::Stopped,
                JobState::Running | JobState::Stopping => {
                    job.stop.store(true, Ordering::SeqCst);
                    job.view.state = JobState::Stopping;
                    stopped.extend(job.view.run_id);
                }
                _ => {}
            }
        }
        while queue
            .jobs
            .iter()
            .any(|j| j.view.state == JobState::Stopping)
        {
            let now = std::time::Instant::now();
            if now >= deadline {
                break;
            }
            queue = self
                .shared
                .1
                .wait_timeout(queue, deadline - now)
                .map(|(q, _)| q)
                .unwrap_or_else(|e| e.into_inner().0);
        }
        stopped
    }

    fn run(
        &self,
        id: u64,
        work: &Work,
        stop: &Arc<AtomicBool>,
    ) -> Result<sinew_store::RunStatus, String> {
        let mut store = Store::open(&self.store).map_err(|e| e.to_string())?;
        let mut observer = JobObserver {
            jobs: self.clone(),
            id,
            stop: Arc::clone(stop),
        };
        let outcome = match work {
            Work::Start {
                creature_text,
                settings,
            } => sinew_evolve::start(&mut store, creature_text, settings, &mut observer),
            Work::Resume(run) => sinew_evolve::resume(&mut store, *run, None, &mut observer),
        }
        .map_err(|e| e.to_string())?;
        Ok(outcome.status)
    }
}

/// Tells the queue how a run goes, and asks it whether to stop.
struct JobObserver {
    jobs: Jobs,
    id: u64,
    stop: Arc<AtomicBool>,
}

impl Observer for JobObserver {
    fn started(&mut self, run_id: RunId, resumed_at: u32, _evaluations_before: u64) {
        self.jobs.update(self.id, |view| {
            view.run_id = Some(run_id.0);
            view.generations_done = resumed_at;
        });
    }

    fn generation(&mut self, report: &GenerationReport<'_>) {
        let done = report.stats.generation + 1;
        let best = report.stats.best;
        let planned = report.last_generation.map(|g| g + 1);
        self.jobs.update(self.id, |view| {
            view.generations_done = done;
            view.best_fitness = Some(view.best_fitness.map_or(best, |b| b.max(best)));
            view.generations_planned = planned;
        });
    }

    fn stop_requested(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }
}
