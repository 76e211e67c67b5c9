//! The statistics of a run's populations, shared by the web app and `sinew plot`: percentiles,
//! fitness histograms on one set of bins per run, program length, and the motion measures of
//! each generation's best program, replayed on demand.
//!
//! # Definitions
//! - **Percentile** ([`percentile`]): linear interpolation between closest ranks (NumPy's
//!   default, Excel's `PERCENTILE.INC`, Hyndman and Fan's type 7). For `n` sorted values
//!   `x₀ ≤ … ≤ xₙ₋₁` and `p` in `0..=100`, `h = (n − 1)·p/100` and the percentile is
//!   `x⌊h⌋ + (h − ⌊h⌋)·(x⌊h⌋₊₁ − x⌊h⌋)`: `p = 0` is the worst, `p = 100` the best, and `p = 50`
//!   the median.
//! - **Which values**: the finite fitness values of a generation, as the recorded best, mean,
//!   median and worst are. An unstable simulation scores −∞; such individuals are counted
//!   apart ([`PopulationStats::unstable`]), never binned and never in a percentile.
//! - **Histogram bins** ([`Bins::for_run`]): one set for the whole run, so scrubbing through
//!   generations compares like with like. The bins span the run's pooled finite fitness from
//!   the *low fence* to the best value, in equal bins of a round width (1, 2, 2.5 or 5 × 10ⁿ)
//!   with edges on multiples of the width. Their number aims at Rice's rule for one
//!   generation, `2·∛n` for a population of `n` (10 for 100 individuals): the width is the
//!   round width nearest (by ratio) to the span over that number, and there are at most
//!   [`MAX_BINS`] bins. The low fence is Tukey's far-out fence of the pooled values,
//!   `Q1 − 3·(Q3 − Q1)`, or the lowest value if that is higher: creatures that fall can score
//!   far below the rest, and one such value must not squeeze every other into one bin.
//!   Values below the first edge are counted in [`Counts::below`], drawn as one bar of their
//!   own. The top is never cut: the best is always in the last bin.
//! - **Program length**: the mean as recorded ([`GenerationRecord::mean_length`]), and the
//!   shortest, median and longest program from the recorded lengths.
//! - **Motion measures** ([`measure_generations`]): each picked generation's best program
//!   evaluated as the run's task evaluates it ([`sinew_core::Evaluator`], the task's time and
//!   scoring), on the creature's own world, the one the web app's replay plays on. Nothing is
//!   stored; at most [`MAX_MEASURED`] generations are replayed per call when a limit is asked
//!   for ([`pick_generations`]).

use serde::Serialize;
use sinew_core::{Creature, Evaluator, Motion, Program, Task, TaskKind, steps_for_seconds};
use sinew_store::{GenerationRecord, RunDetail, RunId};

use crate::settings::EvolveSettings;

/// The percentiles the web app and `sinew plot --kind percentiles` show: 10, 50 and 90.
pub const PERCENTILES: [f64; 3] = [10.0, 50.0, 90.0];

/// Most bins a histogram has: 40 (Rice's rule asks for that many at 8,000 individuals).
pub const MAX_BINS: usize = 40;

/// Fewest bins a histogram aims at: 5 (for populations of up to 15).
pub const MIN_BINS: usize = 5;

/// How far below the lower quartile the low fence is, in interquartile ranges: 3 (Tukey's
/// "far out").
pub const FENCE_IQR: f64 = 3.0;

/// Most generations one limited call of [`pick_generations`] picks to replay: 200.
pub const MAX_MEASURED: usize = 200;

/// Most physics steps one limited call may replay in all: 2,000,000, what the web app lets one
/// replay take (200 replays of 10 s at 1 kHz; a few seconds of one core for a small creature).
pub const MAX_MEASURED_STEPS: u64 = 2_000_000;

/// The `p`-th percentile (`0..=100`) of `sorted` (ascending, finite), by linear interpolation
/// between closest ranks (see the module docs); `None` for no values or a `p` out of range.
#[must_use]
pub fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() || !(0.0..=100.0).contains(&p) {
        return None;
    }
    let last = sorted.len() - 1;
    #[allow(clippy::cast_precision_loss)]
    let h = last as f64 * p / 100.0;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let below = (h.floor() as usize).min(last);
    let frac = h - h.floor();
    let lo = sorted[below];
    if frac == 0.0 || below == last {
        return Some(lo);
    }
    let hi = sorted[below + 1];
    let step = hi - lo;
    // For values near ±f64::MAX the difference overflows; the weighted sum does not.
    let value = if step.is_finite() {
        lo + frac * step
    } else {
        lo * (1.0 - frac) + hi * frac
    };
    Some(value.clamp(lo, hi))
}

/// The histogram bins of a run: equal-width bins between `edges[0]` and the last edge.
///
/// Bin `i` holds values in `[edges[i], edges[i + 1])`; the last bin is closed at both ends.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bins {
    /// The `bins + 1` edges, ascending, fitness units (m for walk and jump).
    pub edges: Vec<f64>,
    /// The width of each bin, fitness units, `> 0`: 1, 2, 2.5 or 5 × 10ⁿ.
    pub width: f64,
    /// `true` when the low fence cut off some of the run's values: they are counted in
    /// [`Counts::below`], and a chart keeps a bar for them in every generation.
    pub cut_below: bool,
}

/// How many of one generation's values fall in each bin of a [`Bins`].
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// One count per bin, in order; a value above the last edge (which the run's own bins
    /// never see) is counted in the last bin.
    pub counts: Vec<u32>,
    /// Values below the first edge: the far-out low values cut off by the fence.
    pub below: u32,
}

impl Bins {
    /// The bins of a run's recorded generations (see the module docs for the rule), or `None`
    /// if no generation recorded its distribution.
    #[must_use]
    pub fn for_run(history: &[GenerationRecord]) -> Option<Bins> {
        let mut pooled: Vec<f64> = Vec::new();
        let mut population = 0;
        for d in history.iter().filter_map(|g| g.distribution.as_ref()) {
            pooled.extend_from_slice(&d.fitness);
            population = population.max(d.population());
        }
        pooled.sort_by(f64::total_cmp);
        Bins::for_values(&pooled, population)
    }

    /// The bins for `sorted` (ascending, finite) values pooled from generations of at most
    /// `population` individuals; `None` for no values.
    #[must_use]
    pub fn for_values(sorted: &[f64], population: usize) -> Option<Bins> {
        let (&min, &max) = (sorted.first()?, sorted.last()?);
        if !(min.is_finite() && max.is_finite()) {
            return None;
        }
        let (q1, q3) = (percentile(sorted, 25.0)?, percentile(sorted, 75.0)?);
        let fence = q1 - FENCE_IQR * (q3 - q1);
        let lo = if fence.is_finite() {
            fence.max(min)
        } else {
            min
        };
        let mut bins = Bins::spanning(lo, max, target_bins(population));
        bins.cut_below = bins.edges.first().is_some_and(|&first| min < first);
        Some(bins)
    }

    /// Equal bins of a round width covering `lo..=hi`, about `target` of them.
    fn spanning(lo: f64, hi: f64, target: usize) -> Bins {
        let span = hi - lo;
        #[allow(clippy::cast_precision_loss)]
        let raw = if span > 0.0 {
            span / target as f64
        } else {
            // One value: a bin a tenth of its size (or 0.1 around 0).
            lo.abs().max(1.0) / 10.0
        };
        let Some(width) = RoundWidth::nearest(raw, span) else {
            // The span overflows: one bin, exactly the data's range.
            return Bins {
                edges: vec![lo, hi],
                width: f64::MAX,
                cut_below: false,
            };
        };
        let w = width.value();
        #[allow(clippy::cast_possible_truncation)]
        let mut first = (lo / w).floor() as i64;
        while width.edge(first) > lo {
            first -= 1;
        }
        while width.edge(first + 1) <= lo {
            first += 1;
        }
        let mut last = first + 1;
        while width.edge(last) < hi && last - first < MAX_BINS as i64 * 3 {
            last += 1;
        }
        Bins {
            edges: (first..=last).map(|k| width.edge(k)).collect(),
            width: w,
            cut_below: false,
        }
    }

    /// The number of bins.
    #[must_use]
    pub fn len(&self) -> usize {
        self.edges.len().saturating_sub(1)
    }

    /// `true` if there are no bins (never, for bins made by this module).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Counts `values` (finite, in any order) into the bins.
    #[must_use]
    pub fn count(&self, values: &[f64]) -> Counts {
        let n = self.len();
        let mut out = Counts {
            counts: vec![0; n],
            below: 0,
        };
        let (Some(&first), true) = (self.edges.first(), n > 0) else {
            return out;
        };
        for &x in values {
            if !x.is_finite() {
                continue;
            }
            if x < first {
                out.below += 1;
                continue;
            }
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let mut i = (((x - first) / self.width) as usize).min(n - 1);
            // The division may land one bin off an edge; the edges decide.
            while i > 0 && x < self.edges[i] {
                i -= 1;
            }
            while i + 1 < n && x >= self.edges[i + 1] {
                i += 1;
            }
            out.counts[i] += 1;
        }
        out
    }
}

/// Rice's rule for one generation of `population`: `⌈2·∛n⌉` bins, from [`MIN_BINS`] to
/// [`MAX_BINS`]; computed in integers, so the same on every machine.
fn target_bins(population: usize) -> usize {
    // The smallest c with c³ ≥ n is ⌈∛n⌉; 2·⌈∛n⌉ is within one bin of ⌈2·∛n⌉ and never below.
    let mut c: usize = 0;
    while c.saturating_mul(c).saturating_mul(c) < population {
        c += 1;
    }
    (2 * c).clamp(MIN_BINS, MAX_BINS)
}

/// A round bin width `m × 10^e` (`m` one of 1, 2, 2.5, 5), with edges computed from integers
/// so that they print as short decimals (0.25, not 0.25000000000000006).
#[derive(Clone, Copy, Debug, PartialEq)]
struct RoundWidth {
    /// Ten times the mantissa: 10, 20, 25 or 50.
    tenths: i64,
    /// The power of ten of the tenths: the width is `tenths × 10^(power)`.
    power: i32,
}

impl RoundWidth {
    /// The smallest round width `>= raw` (`raw > 0` and finite), or `None` if there is none
    /// that is finite.
    fn at_least(raw: f64) -> Option<Self> {
        if !(raw.is_finite() && raw > 0.0) {
            return None;
        }
        // 10^e ≤ raw < 10^(e+1), found by exact steps of ten (no logarithm).
        let mut e: i32 = 0;
        while pow10(e + 1) <= raw && e < 320 {
            e += 1;
        }
        while pow10(e) > raw && e > -330 {
            e -= 1;
        }
        [10, 20, 25, 50, 100]
            .into_iter()
            .map(|tenths| RoundWidth {
                tenths,
                power: e - 1,
            })
            .find(|w| w.value() >= raw)
            .filter(|w| w.value().is_finite() && w.value() > 0.0)
    }

    /// Of the round widths next to `raw` (the largest below it and the smallest at or above
    /// it), the nearer one by ratio (the wider one on a tie), unless the narrower one would
    /// make more than [`MAX_BINS`] bins over `span`.
    fn nearest(raw: f64, span: f64) -> Option<Self> {
        let above = Self::at_least(raw)?;
        let Some(below) = above
            .narrower()
            .filter(|b| b.value() > 0.0 && b.value() < raw && span > 0.0)
        else {
            return Some(above);
        };
        #[allow(clippy::cast_precision_loss)]
        let fits = (span / below.value()).ceil() <= MAX_BINS as f64 - 1.0;
        // raw / below < above / raw, without a division that could overflow.
        let nearer = raw / below.value() < above.value() / raw;
        Some(if fits && nearer { below } else { above })
    }

    /// The next round width below this one (5 → 2.5 → 2 → 1 → 0.5 ...).
    fn narrower(self) -> Option<Self> {
        let (tenths, power) = match self.tenths {
            100 => (50, self.power),
            50 => (25, self.power),
            25 => (20, self.power),
            20 => (10, self.power),
            _ => (50, self.power.checked_sub(1)?),
        };
        Some(Self { tenths, power })
    }

    /// The width.
    fn value(self) -> f64 {
        self.edge(1)
    }

    /// Edge number `k`: `k × width`, rounded once from the exact decimal.
    fn edge(self, k: i64) -> f64 {
        #[allow(clippy::cast_precision_loss)]
        match k.checked_mul(self.tenths) {
            Some(units) if units.unsigned_abs() < (1 << 53) => {
                let units = units as f64;
                if (0..=22).contains(&self.power) {
                    units * pow10(self.power)
                } else if (-22..0).contains(&self.power) {
                    units / pow10(-self.power)
                } else {
                    units * pow10(self.power)
                }
            }
            _ => k as f64 * self.tenths as f64 * pow10(self.power),
        }
    }
}

/// `10^e` by repeated multiplication or division (exact for `0 ≤ e ≤ 22`).
fn pow10(e: i32) -> f64 {
    let mut v = 1.0_f64;
    if e >= 0 {
        for _ in 0..e {
            v *= 10.0;
        }
    } else {
        for _ in 0..e.unsigned_abs() {
            v /= 10.0;
        }
    }
    v
}

/// The statistics of one generation's population.
///
/// The fields of the distribution are `None` for a generation recorded without one (by a sinew
/// before schema version 2): its summary statistics are still there.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PopulationStats {
    /// The generation number.
    pub generation: u32,
    /// The best fitness, as recorded.
    pub best: f64,
    /// The mean of the finite fitness values, as recorded.
    pub mean: f64,
    /// The median of the finite fitness values, as recorded.
    pub median: f64,
    /// The worst finite fitness, as recorded.
    pub worst: f64,
    /// Whether the generation's distribution is recorded (`false`: recorded before schema
    /// version 2, so the fields below are `None`).
    pub recorded: bool,
    /// Individuals in the generation.
    pub population: Option<u32>,
    /// Individuals whose simulation was unstable (fitness −∞), left out of the percentiles and
    /// the histogram.
    pub unstable: Option<u32>,
    /// The 10th percentile of the finite fitness.
    pub p10: Option<f64>,
    /// The 50th percentile (the median) of the finite fitness.
    pub p50: Option<f64>,
    /// The 90th percentile of the finite fitness.
    pub p90: Option<f64>,
    /// The mean program length, op-codes, as recorded.
    pub length_mean: f64,
    /// The shortest program, op-codes.
    pub length_min: Option<u32>,
    /// The median program length, op-codes.
    pub length_median: Option<f64>,
    /// The longest program, op-codes.
    pub length_max: Option<u32>,
    /// The fitness histogram on the run's [`Bins`].
    pub histogram: Option<Counts>,
}

impl PopulationStats {
    /// The statistics of `record`, its histogram counted on `bins` (if any).
    #[must_use]
    pub fn new(record: &GenerationRecord, bins: Option<&Bins>) -> Self {
        let d = record.distribution.as_ref();
        let fitness = d.map(|d| d.fitness.as_slice());
        let at = |p: f64| fitness.and_then(|f| percentile(f, p));
        let lengths: Option<Vec<f64>> =
            d.map(|d| d.lengths.iter().map(|&l| f64::from(l)).collect());
        Self {
            generation: record.stats.generation,
            best: record.stats.best,
            mean: record.stats.mean,
            median: record.stats.median,
            worst: record.stats.worst,
            recorded: d.is_some(),
            population: d.map(|d| u32::try_from(d.population()).unwrap_or(u32::MAX)),
            unstable: d.map(|d| d.unstable),
            p10: at(PERCENTILES[0]),
            p50: at(PERCENTILES[1]),
            p90: at(PERCENTILES[2]),
            length_mean: record.stats.mean_length,
            length_min: d.and_then(|d| d.lengths.first().copied()),
            length_median: lengths.as_deref().and_then(|l| percentile(l, 50.0)),
            length_max: d.and_then(|d| d.lengths.last().copied()),
            histogram: match (fitness, bins) {
                (Some(f), Some(b)) => Some(b.count(f)),
                _ => None,
            },
        }
    }
}

/// The statistics of a whole run: one [`PopulationStats`] per recorded generation, all
/// histograms on the same [`Bins`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunStats {
    /// The histogram bins of the run; `None` when no generation recorded its distribution.
    pub bins: Option<Bins>,
    /// How many generations recorded their distribution.
    pub recorded: usize,
    /// One entry per recorded generation, in generation order.
    pub generations: Vec<PopulationStats>,
}

impl RunStats {
    /// The statistics of `history` (a run's recorded generations, in order).
    #[must_use]
    pub fn new(history: &[GenerationRecord]) -> Self {
        let bins = Bins::for_run(history);
        let generations: Vec<PopulationStats> = history
            .iter()
            .map(|g| PopulationStats::new(g, bins.as_ref()))
            .collect();
        Self {
            recorded: generations.iter().filter(|g| g.recorded).count(),
            bins,
            generations,
        }
    }

    /// Words for a run whose distributions are missing, or `None` when all are recorded:
    /// what a chart says instead of failing.
    #[must_use]
    pub fn missing_note(&self) -> Option<String> {
        let total = self.generations.len();
        if total == 0 || self.recorded == total {
            return None;
        }
        Some(if self.recorded == 0 {
            "the fitness of every individual was not recorded for this run (it was recorded by \
             an older sinew, which kept only best, mean, median and worst)"
                .to_owned()
        } else {
            format!(
                "the fitness of every individual was recorded for {} of this run's {total} \
                 generations (the others were recorded by an older sinew)",
                self.recorded
            )
        })
    }
}

/// Why statistics of a stored run could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StatsError {
    /// The run's creature text is not a creature this sinew can read.
    #[error("the creature recorded with run {run_id} cannot be read by this sinew: {message}")]
    Creature {
        /// The run.
        run_id: RunId,
        /// What is wrong with it.
        message: String,
    },
    /// The run's task is not one this sinew knows (and its settings cannot be read).
    #[error("run {run_id} has the task `{task}`, which this sinew does not know")]
    Task {
        /// The run.
        run_id: RunId,
        /// The task's name as recorded.
        task: String,
    },
    /// A recorded best program cannot be read.
    #[error("the best program recorded for generation {generation} cannot be read: {message}")]
    Program {
        /// The generation.
        generation: u32,
        /// What is wrong with it.
        message: String,
    },
    /// `every` is 0.
    #[error("every is 0, but it must be a whole number of generations, 1 or more")]
    EveryZero,
    /// Replaying every `every`-th generation would take too much work for one request.
    #[error(
        "replaying every {every} generation(s) of this run is {picked} replays of {steps} \
         physics steps each, more than one request may ask for (at most {MAX_MEASURED} replays \
         and {MAX_MEASURED_STEPS} steps); ask for every={least} or more"
    )]
    TooMany {
        /// The `every` asked for.
        every: u32,
        /// How many generations it picks.
        picked: usize,
        /// Physics steps per replay.
        steps: u64,
        /// The smallest `every` within the limit.
        least: u32,
    },
}

/// The creature of a stored run as the run played it (on its own world): the creature text
/// recorded with it, with the muscles of its recorded settings
/// ([`EvolveSettings::run_creature`]: a `--preset paper` run's instant, uncapped muscles).
/// Settings that cannot be read leave the creature as written.
///
/// # Errors
/// [`StatsError::Creature`] if this sinew cannot read it.
pub fn stored_creature(detail: &RunDetail) -> Result<Creature, StatsError> {
    let problem = |e: sinew_core::CreatureError| StatsError::Creature {
        run_id: detail.summary.run_id,
        message: e.to_string(),
    };
    let creature = Creature::from_toml(&detail.creature_text).map_err(problem)?;
    match serde_json::from_str::<EvolveSettings>(&detail.settings_json) {
        Ok(settings) => settings.run_creature(&creature).map_err(problem),
        Err(_) => Ok(creature),
    }
}

/// The task of a stored run with its evaluation time and scoring, from its recorded settings;
/// if they cannot be read, its task name with that task's defaults.
///
/// # Errors
/// [`StatsError::Task`] when neither the settings nor the task name can be read.
pub fn stored_task(detail: &RunDetail) -> Result<Box<dyn Task>, StatsError> {
    if let Ok(settings) = EvolveSettings::from_stored_json(&detail.settings_json) {
        return Ok(settings.build_task());
    }
    detail
        .summary
        .task
        .parse::<TaskKind>()
        .map(|kind| kind.build(None))
        .map_err(|_| StatsError::Task {
            run_id: detail.summary.run_id,
            task: detail.summary.task.clone(),
        })
}

/// Which generations [`measure_generations`] replays: every `every`-th from the first, and
/// always the last, as positions in `history`.
///
/// With `limit`, at most [`MAX_MEASURED`] generations and [`MAX_MEASURED_STEPS`] physics steps
/// (`steps_per_replay` each) are picked: without `every`, the smallest `every` within the
/// limit is chosen; an `every` given that picks more is refused. Without `limit` (offline),
/// `every` defaults to 1: every generation.
///
/// # Errors
/// [`StatsError::EveryZero`] for `every = 0`; [`StatsError::TooMany`] for an `every` beyond
/// the limit.
pub fn pick_generations(
    history: &[GenerationRecord],
    every: Option<u32>,
    steps_per_replay: u64,
    limit: bool,
) -> Result<Vec<usize>, StatsError> {
    let n = history.len();
    let most = if limit {
        let by_steps = MAX_MEASURED_STEPS / steps_per_replay.max(1);
        MAX_MEASURED.min(usize::try_from(by_steps).unwrap_or(usize::MAX).max(1))
    } else {
        usize::MAX
    };
    let picked = |every: u32| -> Vec<usize> {
        let first = history.first().map_or(0, |g| g.stats.generation);
        let mut out: Vec<usize> = history
            .iter()
            .enumerate()
            .filter(|(_, g)| (g.stats.generation - first) % every == 0)
            .map(|(i, _)| i)
            .collect();
        if n > 0 && out.last() != Some(&(n - 1)) {
            out.push(n - 1);
        }
        out
    };
    let least = || {
        let mut e: u32 = 1;
        while picked(e).len() > most && e < u32::MAX / 2 {
            e = e.saturating_mul(2).max(e + 1);
        }
        // Halving back down to the smallest that fits.
        let mut lo = e / 2;
        let mut hi = e;
        while lo + 1 < hi {
            let mid = lo + (hi - lo) / 2;
            if picked(mid).len() > most {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi.max(1)
    };
    match every {
        Some(0) => Err(StatsError::EveryZero),
        Some(e) => {
            let out = picked(e);
            if out.len() > most {
                return Err(StatsError::TooMany {
                    every: e,
                    picked: out.len(),
                    steps: steps_per_replay,
                    least: least(),
                });
            }
            Ok(out)
        }
        None => Ok(picked(least())),
    }
}

/// The motion measures of one generation's best program.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GenerationMeasures {
    /// The generation.
    pub generation: u32,
    /// The best fitness as the run recorded it.
    pub recorded_fitness: f64,
    /// The fitness of this replay (`None` when the simulation became unstable); equal to
    /// `recorded_fitness` unless the run was scored on several terrains.
    pub fitness: Option<f64>,
    /// The best program's length, op-codes.
    pub length: usize,
    /// When the body tilted past the task's upright gate and the run stopped, s.
    pub tilted_at: Option<f64>,
    /// `true` when the simulation became unstable.
    pub unstable: bool,
    /// The motion measures: tilt, turns, airborne share, speed, Froude number, effort.
    pub motion: Motion,
}

/// Physics steps one evaluation of `task` takes on `creature`.
#[must_use]
pub fn steps_per_replay(creature: &Creature, task: &dyn Task) -> u64 {
    steps_for_seconds(task.seconds(), creature.simulation().physics_hz)
}

/// Evaluates the best program of each generation `picked` (positions in `history`, as
/// [`pick_generations`] gives them) on `creature` as `task` scores it, and returns their
/// measures in the same order. Bit-identical to `sinew run` of each program with the task.
///
/// # Errors
/// [`StatsError::Program`] if a recorded program cannot be read.
pub fn measure_generations(
    creature: &Creature,
    task: &dyn Task,
    history: &[GenerationRecord],
    picked: &[usize],
) -> Result<Vec<GenerationMeasures>, StatsError> {
    let records: Vec<&GenerationRecord> = picked.iter().filter_map(|&i| history.get(i)).collect();
    let programs = records
        .iter()
        .map(|g| {
            Program::from_json(&g.best_program_json).map_err(|e| StatsError::Program {
                generation: g.stats.generation,
                message: e.to_string(),
            })
        })
        .collect::<Result<Vec<Program>, StatsError>>()?;
    let opcodes: Vec<&[u32]> = programs.iter().map(|p| p.opcodes.as_slice()).collect();
    let mut evaluations = Vec::with_capacity(opcodes.len());
    Evaluator::new(creature).evaluate_batch(&opcodes, task, &mut evaluations);
    Ok(records
        .iter()
        .zip(&programs)
        .zip(evaluations)
        .map(|((g, program), e)| GenerationMeasures {
            generation: g.stats.generation,
            recorded_fitness: g.stats.best,
            fitness: e.fitness.is_finite().then_some(e.fitness),
            length: program.opcodes.len(),
            tilted_at: e.report.tilted_at,
            unstable: e.report.unstable,
            motion: e.report.motion,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use sinew_store::Distribution;

    use super::*;

    fn record(generation: u32, fitness: &[f64], lengths: &[u32]) -> GenerationRecord {
        let d = Distribution::from_population(fitness, lengths);
        GenerationRecord {
            stats: sinew_store::GenerationStats {
                generation,
                best: d.fitness.last().copied().unwrap_or(0.0),
                mean: 0.0,
                median: 0.0,
                worst: d.fitness.first().copied().unwrap_or(0.0),
                std_dev: 0.0,
                mean_length: 0.0,
                diversity: 1,
                evaluations: 1,
                non_finite: d.unstable as usize,
                wall_seconds: 0.0,
            },
            best_program_json: "{\"opcodes\":[],\"loop\":true}".to_owned(),
            distribution: Some(d),
        }
    }

    #[test]
    fn percentiles_interpolate_between_closest_ranks() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        // h = 4 p / 100: 0, 0.4, 2, 3.6, 4.
        assert_eq!(percentile(&x, 0.0), Some(1.0));
        assert_eq!(percentile(&x, 10.0), Some(1.4));
        assert_eq!(percentile(&x, 50.0), Some(3.0));
        assert_eq!(percentile(&x, 90.0), Some(4.6));
        assert_eq!(percentile(&x, 100.0), Some(5.0));
        // Even count: the median is the mean of the middle pair; h = 1.5.
        assert_eq!(percentile(&[10.0, 20.0, 30.0, 40.0], 50.0), Some(25.0));
        // h = 3 · 0.1 = 0.3: 10 + 0.3 · 10.
        assert_eq!(percentile(&[10.0, 20.0, 30.0, 40.0], 10.0), Some(13.0));
        assert_eq!(percentile(&[7.0], 90.0), Some(7.0));
        assert_eq!(percentile(&[], 50.0), None);
        assert_eq!(percentile(&x, 101.0), None);
        assert_eq!(percentile(&x, f64::NAN), None);
        // Extremes do not overflow.
        let wide = [-f64::MAX, f64::MAX];
        assert_eq!(percentile(&wide, 50.0), Some(0.0));
    }

    #[test]
    fn bin_widths_are_round_and_edges_are_short_decimals() {
        let w = |raw: f64| RoundWidth::at_least(raw).map(RoundWidth::value);
        assert_eq!(w(0.3), Some(0.5));
        assert_eq!(w(0.21), Some(0.25));
        assert_eq!(w(0.2), Some(0.2));
        assert_eq!(w(1.0), Some(1.0));
        assert_eq!(w(3.0), Some(5.0));
        assert_eq!(w(7.0), Some(10.0));
        assert_eq!(w(1234.0), Some(2000.0));
        assert_eq!(w(0.0004), Some(0.0005));
        assert_eq!(w(0.0), None);
        assert_eq!(w(f64::INFINITY), None);
        let tenth = RoundWidth::at_least(0.1).expect("a width");
        assert_eq!(tenth.edge(3), 0.3, "not 0.30000000000000004");
        assert_eq!(tenth.edge(-7), -0.7);
    }

    #[test]
    fn rice_rule_in_integers() {
        assert_eq!(target_bins(0), MIN_BINS);
        assert_eq!(target_bins(8), MIN_BINS);
        // ∛100 ≈ 4.64: 2 · 5 = 10 bins.
        assert_eq!(target_bins(100), 10);
        assert_eq!(target_bins(1000), 20);
        assert_eq!(target_bins(1_000_000), MAX_BINS);
    }

    #[test]
    fn bins_cover_the_data_on_round_edges() {
        // 0..=3 aiming at 10 bins: raw width 0.3 lies between the round widths 0.25 and 0.5,
        // and nearer (by ratio) to 0.25: 12 bins.
        let values: Vec<f64> = (0..=30).map(|i| f64::from(i) / 10.0).collect();
        let bins = Bins::for_values(&values, 100).expect("bins");
        assert_eq!(bins.width, 0.25);
        let want: Vec<f64> = (0..=12).map(|k| f64::from(k) / 4.0).collect();
        assert_eq!(bins.edges, want);
        assert_eq!(bins.edges[1], 0.25);
        assert!(!bins.cut_below);
        let counts = bins.count(&values);
        // [0, 0.25) holds 0.0, 0.1, 0.2; [0.25, 0.5) holds 0.3, 0.4; ...; the last bin
        // [2.75, 3.0] is closed: 2.8, 2.9, 3.0.
        assert_eq!(counts.counts, vec![3, 2, 3, 2, 3, 2, 3, 2, 3, 2, 3, 3]);
        assert_eq!(counts.below, 0);
        assert_eq!(counts.counts.iter().sum::<u32>(), 31);
        // Values exactly on an edge go to the bin that starts there.
        let on_edges = bins.count(&[0.5, 1.0]).counts;
        assert_eq!(
            (on_edges[2], on_edges[4], on_edges.iter().sum::<u32>()),
            (1, 1, 2)
        );
        // A narrower width is not taken when it would make more than MAX_BINS bins.
        let wide: Vec<f64> = (0..=1000).map(f64::from).collect();
        assert!(Bins::for_values(&wide, 1_000_000).expect("bins").len() <= MAX_BINS);
    }

    #[test]
    fn a_creature_that_fell_far_is_counted_below_not_stretching_the_bins() {
        // 99 values between 1 and 2, and one fall at −1000.
        let mut values: Vec<f64> = (0..99).map(|i| 1.0 + f64::from(i) / 98.0).collect();
        values.push(-1000.0);
        values.sort_by(f64::total_cmp);
        let bins = Bins::for_values(&values, 100).expect("bins");
        let first = bins.edges[0];
        assert!(
            first > -10.0 && first <= 1.0,
            "the fall is cut off: {bins:?}"
        );
        assert_eq!(
            bins.edges.last().copied(),
            Some(2.0),
            "the best is never cut"
        );
        assert!(bins.cut_below);
        let counts = bins.count(&values);
        assert_eq!(counts.below, 1);
        assert_eq!(counts.counts.iter().sum::<u32>(), 99);
        assert!(bins.len() >= 4, "the 99 are spread over bins: {bins:?}");
    }

    #[test]
    fn one_value_or_one_bin_still_bins() {
        let bins = Bins::for_values(&[0.0], 1).expect("bins");
        assert_eq!(bins.edges, vec![0.0, 0.1]);
        assert_eq!(bins.count(&[0.0]).counts, vec![1]);
        let bins = Bins::for_values(&[2.5, 2.5], 2).expect("bins");
        assert!(bins.edges[0] <= 2.5 && bins.edges[bins.len()] >= 2.5);
        assert_eq!(bins.count(&[2.5, 2.5]).counts.iter().sum::<u32>(), 2);
        let wide = Bins::for_values(&[-f64::MAX, f64::MAX], 2).expect("bins");
        assert_eq!(wide.count(&[-f64::MAX, 0.0, f64::MAX]).counts, vec![3]);
        assert_eq!(Bins::for_values(&[], 10), None);
    }

    #[test]
    fn run_stats_share_bins_and_say_when_nothing_was_recorded() {
        let mut history = vec![
            record(
                0,
                &[0.0, 1.0, 2.0, 3.0, f64::NEG_INFINITY],
                &[4, 5, 6, 7, 8],
            ),
            record(1, &[2.0, 3.0, 4.0, 5.0, 6.0], &[10, 10, 12, 14, 20]),
        ];
        let stats = RunStats::new(&history);
        let bins = stats.bins.clone().expect("bins");
        assert_eq!(bins.edges.first().copied(), Some(0.0));
        assert_eq!(bins.edges.last().copied(), Some(6.0));
        let g0 = &stats.generations[0];
        assert_eq!((g0.population, g0.unstable), (Some(5), Some(1)));
        // Four finite values 0..3: h = 0.3, 1.5, 2.7.
        assert_eq!(g0.p10, Some(0.3));
        assert_eq!(g0.p50, Some(1.5));
        assert_eq!(g0.p90, Some(2.7));
        let g1 = &stats.generations[1];
        assert_eq!(
            (g1.length_min, g1.length_median, g1.length_max),
            (Some(10), Some(12.0), Some(20))
        );
        for g in &stats.generations {
            let h = g.histogram.as_ref().expect("a histogram");
            assert_eq!(h.counts.len(), bins.len());
        }
        assert_eq!(
            g1.histogram.as_ref().map(|h| h.counts.iter().sum::<u32>()),
            Some(5)
        );
        assert_eq!(stats.missing_note(), None);

        history[0].distribution = None;
        let partly = RunStats::new(&history);
        assert_eq!(partly.recorded, 1);
        assert!(!partly.generations[0].recorded);
        assert_eq!(partly.generations[0].p50, None);
        assert_eq!(partly.generations[0].histogram, None);
        assert!(
            partly
                .missing_note()
                .is_some_and(|n| n.contains("1 of this run's 2"))
        );
        history[1].distribution = None;
        let none = RunStats::new(&history);
        assert_eq!(none.bins, None);
        assert!(
            none.missing_note()
                .is_some_and(|n| n.contains("not recorded for this run"))
        );
    }

    #[test]
    fn generations_are_picked_every_so_often_and_always_the_last() {
        let history: Vec<GenerationRecord> = (0..10).map(|g| record(g, &[1.0], &[1])).collect();
        assert_eq!(
            pick_generations(&history, Some(4), 1, true),
            Ok(vec![0, 4, 8, 9])
        );
        assert_eq!(
            pick_generations(&history, None, 1, false),
            Ok((0..10).collect())
        );
        assert_eq!(
            pick_generations(&history, Some(0), 1, true),
            Err(StatsError::EveryZero)
        );
        // 10 generations at 400,000 steps each: 5 fit the step budget.
        let picked = pick_generations(&history, None, 400_000, true).expect("picked");
        assert!(picked.len() <= 5, "{picked:?}");
        assert_eq!(picked, vec![0, 3, 6, 9]);
        match pick_generations(&history, Some(1), 400_000, true) {
            Err(StatsError::TooMany { least, picked, .. }) => {
                assert_eq!((least, picked), (3, 10));
            }
            other => panic!("{other:?}"),
        }
        let many: Vec<GenerationRecord> = (0..1000).map(|g| record(g, &[1.0], &[1])).collect();
        let picked = pick_generations(&many, None, 1, true).expect("picked");
        assert!(picked.len() <= MAX_MEASURED && picked.len() > MAX_MEASURED / 2);
        assert_eq!(picked.last(), Some(&999));
        assert_eq!(pick_generations(&[], None, 1, true), Ok(vec![]));
    }
}
