//! Repertoire runs: MAP-Elites over a walk's steady speed (and a style), the best program of each cell.
//!
//! A repertoire run plays programs as evolution does (the same task,
//! scoring, lanes and threads) but keeps a [`sinew_ga::Archive`] instead of
//! one population: every playback is placed in a cell of a grid by what it
//! did (its [`Descriptor`]s), and each cell keeps the program that scored
//! highest there. The grid's first axis is always the steady speed, so the
//! filled cells are gaits of different speeds, which is what a game's blend
//! space blends.
//!
//! # A generation
//! Generation 0 is random, as evolution's is
//! ([`sinew_ga::initial_population`]). Every later generation is
//! `ga.population_size` offspring of elites drawn uniformly from the filled
//! cells ([`Archive::offspring`]: timing-safe edits), or random programs
//! again while no cell is filled. Every program is played, and inserted in
//! the order it was asked for, so the archive is the same at any thread
//! count.
//!
//! # What a cell keeps
//! A program enters the archive only if it walks: a finite fitness above 0
//! (so the upright gate did not end it, it went forwards, and its loop
//! closed), and a value on every axis. Its quality is the walk's own
//! fitness, with every believable-motion term of the run's scoring.

use serde::{Deserialize, Serialize};
use sinew_core::{Creature, Evaluation, Evaluator, Limit, Motion, Task, TaskKind};
use sinew_ga::{Archive, Axis, Insertion, LengthBounds, OpcodeSampler, initial_population};
use sinew_rng::SinewRng;

use crate::error::EvolveError;
use crate::evaluate::evaluate_kept;
use crate::grounds::Grounds;
use crate::run::opcode_sampler;
use crate::settings::EvolveSettings;

/// What an axis of a repertoire's grid reads from a playback.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Descriptor {
    /// The steady speed as a Froude speed, `v / √(g·h0)`, dimensionless: the
    /// pace over the loop closure's span (the gait the body settles into)
    /// over the speed of a pendulum of the centre of mass's starting height
    /// `h0`; the square root of the span's Froude number, negative for a
    /// walk backwards. Bodies of any size share one scale: walks of
    /// animals change to runs near 0.7 (Froude 0.5).
    Speed,
    /// Posture: the mean height of the centre of mass above the ground over
    /// the second half of the playback, over its starting height
    /// ([`Motion::height_mean`](sinew_core::Motion::height_mean)): a crouch
    /// below 1, upright at 1.
    Height,
    /// The share of steps in which nothing touches a surface,
    /// `0..=1` ([`Motion::airborne_share`](sinew_core::Motion::airborne_share)).
    Airborne,
}

impl Descriptor {
    /// Every descriptor, in the order `--style` lists them.
    pub const ALL: [Self; 3] = [Self::Speed, Self::Height, Self::Airborne];

    /// The descriptor's name in files and flags.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Speed => "speed",
            Self::Height => "height",
            Self::Airborne => "airborne",
        }
    }

    /// The value `evaluation` has on this axis; NaN when it has none (no
    /// closure, no gravity, a centre of mass that starts on the ground).
    #[must_use]
    pub fn value(self, evaluation: &Evaluation) -> f64 {
        let report = &evaluation.report;
        match self {
            Self::Speed => match report.closure.and_then(|c| c.froude.map(|f| (c, f))) {
                Some((c, froude)) => froude.sqrt().copysign(c.advance),
                None => f64::NAN,
            },
            Self::Height => report.motion.height_mean.unwrap_or(f64::NAN),
            Self::Airborne => report.motion.airborne_share,
        }
    }

    /// The range a style axis spans by default: height 0.4 to 1.2 of the
    /// starting height, airborne 0 to 0.3 (the believable-motion bar).
    #[must_use]
    pub fn default_range(self) -> (f64, f64) {
        match self {
            Self::Speed => (0.0, 1.0),
            Self::Height => (0.4, 1.2),
            Self::Airborne => (0.0, 0.3),
        }
    }
}

impl std::str::FromStr for Descriptor {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|d| d.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|d| d.name()).collect();
                format!("`{s}` is not a descriptor; use one of {}", names.join(", "))
            })
    }
}

/// The most cells along one axis of a repertoire's grid: 256.
pub const MAX_AXIS_CELLS: usize = 256;

/// A repertoire's grid: cells over the steady speed, and optionally over a
/// style.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Grid {
    /// Cells along the speed axis, `1..=256`; default 10.
    pub speed_cells: usize,
    /// The top of the speed axis, a Froude speed (`v / √(g·h0)`), finite and
    /// above 0. Default `None`: the square root of the run's Froude limit
    /// (0.71 at the default limit 0.5, where a faster gait earns less), or
    /// 1.0 with the limit off. The axis starts at 0; a gait faster than the
    /// top lands in the last cell.
    pub max_speed: Option<f64>,
    /// The style axis, `height` or `airborne`; default `None`, speed alone.
    pub style: Option<Descriptor>,
    /// Cells along the style axis, `1..=256`; default 3. Its range is
    /// [`Descriptor::default_range`].
    pub style_cells: usize,
}

impl Default for Grid {
    fn default() -> Self {
        Self {
            speed_cells: 10,
            max_speed: None,
            style: None,
            style_cells: 3,
        }
    }
}

impl Grid {
    /// The grid's axes for a run scored with `max_froude`: speed first, then the style.
    ///
    /// # Errors
    /// [`EvolveError::Repertoire`] for cells out of `1..=256`, a `max_speed`
    /// not finite and above 0, or `speed` as the style.
    pub fn axes(&self, max_froude: Limit) -> Result<Vec<Axis>, EvolveError> {
        let cells = |name: &str, n: usize| {
            if (1..=MAX_AXIS_CELLS).contains(&n) {
                Ok(n)
            } else {
                Err(EvolveError::Repertoire(format!(
                    "{name} is {n}, but must be 1 to {MAX_AXIS_CELLS}"
                )))
            }
        };
        let top = match (self.max_speed, max_froude) {
            (Some(v), _) => v,
            (None, Limit::At(froude)) => froude.sqrt(),
            (None, Limit::Off) => 1.0,
        };
        if !(top.is_finite() && top > 0.0) {
            return Err(EvolveError::Repertoire(format!(
                "max_speed is {top}, but must be a finite Froude speed above 0 (0.71 is the walk-to-run change)"
            )));
        }
        let invalid = |e: sinew_ga::GaConfigError| EvolveError::Repertoire(e.to_string());
        let mut axes = vec![
            Axis::new("speed", 0.0, top, cells("speed_cells", self.speed_cells)?)
                .map_err(invalid)?,
        ];
        if let Some(style) = self.style {
            if style == Descriptor::Speed {
                return Err(EvolveError::Repertoire(
                    "the style axis cannot be speed, the first axis already is; use height or airborne"
                        .to_owned(),
                ));
            }
            let (low, high) = style.default_range();
            axes.push(
                Axis::new(
                    style.name(),
                    low,
                    high,
                    cells("style_cells", self.style_cells)?,
                )
                .map_err(invalid)?,
            );
        }
        Ok(axes)
    }

    /// The descriptors of the grid's axes, in order.
    #[must_use]
    pub fn descriptors(&self) -> Vec<Descriptor> {
        std::iter::once(Descriptor::Speed)
            .chain(self.style)
            .collect()
    }
}

/// One generation of a repertoire run, as it ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RepertoireGeneration {
    /// The generation, counted from 0.
    pub generation: u32,
    /// Programs played so far, over every generation.
    pub evaluations: u64,
    /// Cells holding a program.
    pub filled: usize,
    /// Filled cells over all cells, `0..=1`.
    pub coverage: f64,
    /// The QD-score: the sum of the elites' fitness (each above 0), m.
    pub qd_score: f64,
    /// The best elite's fitness, m; 0 with no cell filled.
    pub best: f64,
    /// Programs of this generation that filled an empty cell.
    pub new_cells: usize,
    /// Programs of this generation that replaced a cell's elite.
    pub improved: usize,
}

/// Seconds [`Repertoire::cells`] plays each elite for to judge whether it
/// keeps going: 20, four times a walk's scored window.
pub const PLAY_SECONDS: f64 = 20.0;

/// One filled cell of a repertoire, its elite played again.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    /// The cell's index in the archive (row-major, the last axis fastest).
    pub index: usize,
    /// The cell's coordinate on each axis, counted from 0.
    pub coordinates: Vec<usize>,
    /// The elite's value on each axis (speed first, as a Froude speed).
    pub descriptors: Vec<f64>,
    /// The elite's fitness, m, above 0.
    pub fitness: f64,
    /// The elite's op-codes (played looped).
    pub opcodes: Vec<u32>,
    /// The steady pace of the scored playback, m/s: the loop closure's
    /// advance over its span.
    pub pace: f64,
    /// How the scored playback moved.
    pub motion: Motion,
    /// How it moved played for [`PLAY_SECONDS`]: its
    /// [`persistence`](Motion::persistence) is the pace after the first 5 s
    /// over the pace in them.
    pub long_motion: Motion,
}

/// A repertoire run: the archive, the run's random generator and its
/// history, one generation at a time ([`Repertoire::step`]).
#[derive(Debug)]
pub struct Repertoire {
    settings: EvolveSettings,
    grid: Grid,
    descriptors: Vec<Descriptor>,
    creature: Creature,
    task: Box<dyn Task>,
    template: Evaluator,
    sampler: OpcodeSampler,
    bounds: LengthBounds,
    rng: SinewRng,
    archive: Archive<Vec<u32>>,
    history: Vec<RepertoireGeneration>,
}

impl Repertoire {
    /// A repertoire run of `creature` with `settings` (its task, scoring,
    /// seed, program lengths, `ga.population_size` programs a generation
    /// and `ga.termination.generations` generations) over `grid`.
    ///
    /// # Errors
    /// Settings out of range; [`EvolveError::Repertoire`] for a task other
    /// than a steady walk, terrains, a target fitness, or a grid out of
    /// range; [`EvolveError::NothingToEvolve`] for a creature without
    /// muscles or claws.
    pub fn new(
        creature: &Creature,
        settings: &EvolveSettings,
        grid: &Grid,
    ) -> Result<Self, EvolveError> {
        settings.validate()?;
        let resolved = settings.resolved();
        let scoring = resolved.scoring();
        if resolved.task != TaskKind::Walk || !scoring.steady {
            return Err(EvolveError::Repertoire(
                "a repertoire is of walks scored steady: use --task walk with --steady on (the defaults)"
                    .to_owned(),
            ));
        }
        if !resolved.terrains.is_empty() {
            return Err(EvolveError::Repertoire(
                "a repertoire plays on the creature's own ground; drop --terrain".to_owned(),
            ));
        }
        if resolved.ga.termination.target_fitness.is_some() {
            return Err(EvolveError::Repertoire(
                "a repertoire runs its generations to the end; drop --target-fitness".to_owned(),
            ));
        }
        if sinew_core::OpcodeTable::new(creature).actuator_count() == 0 {
            return Err(EvolveError::NothingToEvolve {
                creature: creature.name().to_owned(),
            });
        }
        let axes = grid.axes(scoring.max_froude)?;
        let archive = Archive::new(axes).map_err(|e| EvolveError::Repertoire(e.to_string()))?;
        let grounds = Grounds::new(creature, &resolved)?;
        let played = &grounds.creatures()[0];
        let sampler = opcode_sampler(played, &resolved.ga)?;
        let bounds = resolved
            .ga
            .length_bounds()
            .map_err(sinew_ga::GaError::from)?;
        Ok(Self {
            task: resolved.build_task(),
            template: Evaluator::new(played),
            creature: played.clone(),
            descriptors: grid.descriptors(),
            rng: SinewRng::from_seed(resolved.seed),
            settings: resolved,
            grid: grid.clone(),
            sampler,
            bounds,
            archive,
            history: Vec::new(),
        })
    }

    /// The archive as it stands.
    #[must_use]
    pub fn archive(&self) -> &Archive<Vec<u32>> {
        &self.archive
    }

    /// Every generation played, in order.
    #[must_use]
    pub fn history(&self) -> &[RepertoireGeneration] {
        &self.history
    }

    /// The settings with every default made explicit.
    #[must_use]
    pub fn settings(&self) -> &EvolveSettings {
        &self.settings
    }

    /// The grid.
    #[must_use]
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The creature as the run plays it (with the settings' muscles).
    #[must_use]
    pub fn creature(&self) -> &Creature {
        &self.creature
    }

    /// The task every program is played for.
    #[must_use]
    pub fn task(&self) -> &dyn Task {
        self.task.as_ref()
    }

    /// Generations to play in all.
    #[must_use]
    pub fn generations(&self) -> u32 {
        self.settings.ga.termination.generations.unwrap_or(1)
    }

    /// Whether every generation has been played.
    #[must_use]
    pub fn is_finished(&self) -> bool {
        self.history.len() >= self.generations() as usize
    }

    /// Plays one generation on `pool` and inserts it into the archive.
    ///
    /// # Errors
    /// [`EvolveError::OutOfTurn`] after the last generation;
    /// [`EvolveError::Ga`] if generation 0 cannot be drawn.
    pub fn step(&mut self, pool: &rayon::ThreadPool) -> Result<&RepertoireGeneration, EvolveError> {
        if self.is_finished() {
            return Err(EvolveError::OutOfTurn(
                "the repertoire has played all its generations",
            ));
        }
        let programs = self.programs()?;
        let played = programs.len() as u64;
        let descriptors = &self.descriptors;
        let placed = evaluate_kept(pool, &self.template, self.task.as_ref(), &programs, |e| {
            let values: Vec<f64> = descriptors.iter().map(|d| d.value(&e)).collect();
            (e.fitness, values)
        });
        let (mut new_cells, mut improved) = (0, 0);
        for (program, (fitness, values)) in programs.into_iter().zip(placed) {
            // Only a walk enters: above 0 the gate did not end it and it went forwards.
            if !(fitness.is_finite() && fitness > 0.0) {
                continue;
            }
            match self.archive.insert(program, fitness, values) {
                Insertion::Filled => new_cells += 1,
                Insertion::Improved => improved += 1,
                Insertion::Kept | Insertion::Invalid => {}
            }
        }
        let before = self.history.last().map_or(0, |g| g.evaluations);
        self.history.push(RepertoireGeneration {
            generation: u32::try_from(self.history.len()).unwrap_or(u32::MAX),
            evaluations: before + played,
            filled: self.archive.filled_count(),
            coverage: self.archive.coverage(),
            qd_score: self.archive.qd_score(0.0),
            best: self.archive.best().map_or(0.0, |(_, e)| e.fitness),
            new_cells,
            improved,
        });
        Ok(self.history.last().expect("just pushed"))
    }

    /// Every filled cell in cell order, each elite played again for the
    /// run's time (its scored playback) and for [`PLAY_SECONDS`], to show
    /// how it moves and whether it keeps going.
    #[must_use]
    pub fn cells(&self) -> Vec<Cell> {
        let long = EvolveSettings {
            seconds: Some(PLAY_SECONDS),
            ..self.settings.clone()
        }
        .build_task();
        let mut evaluator = self.template.clone();
        self.archive
            .filled()
            .map(|(index, elite)| {
                let scored = evaluator.evaluate(&elite.genome, self.task.as_ref());
                let played = evaluator.evaluate(&elite.genome, long.as_ref());
                let pace = scored
                    .report
                    .closure
                    .map_or(f64::NAN, |c| c.advance / c.span_seconds);
                Cell {
                    index,
                    coordinates: self.archive.coordinates(index),
                    descriptors: elite.descriptors.clone(),
                    fitness: elite.fitness,
                    opcodes: elite.genome.clone(),
                    pace,
                    motion: scored.report.motion,
                    long_motion: played.report.motion,
                }
            })
            .collect()
    }

    /// The programs of the next generation: random at first and while no
    /// cell is filled, else offspring of the elites.
    fn programs(&mut self) -> Result<Vec<Vec<u32>>, EvolveError> {
        let count = self.settings.ga.population_size;
        if self.history.is_empty() {
            return Ok(initial_population(
                &self.settings.ga,
                &self.sampler,
                &mut self.rng,
            )?);
        }
        let offspring = self
            .archive
            .offspring(count, self.bounds, &self.sampler, &mut self.rng);
        if !offspring.is_empty() {
            return Ok(offspring);
        }
        let (shortest, longest) = self.settings.ga.resolved_initial_lengths();
        Ok((0..count)
            .map(|_| sinew_ga::random_genome(shortest, longest, &self.sampler, &mut self.rng))
            .collect())
    }
}
