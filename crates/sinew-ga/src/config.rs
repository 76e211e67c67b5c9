//! The genetic algorithm's configuration, its defaults and its validation.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::bounds::LengthBounds;
use crate::clones::ClonePolicy;
use crate::crossover::CrossoverKind;
use crate::error::{GaConfigError, check_rate};
use crate::mutation::MutationRates;
use crate::scaling::{LinearScaling, NoScaling};
use crate::selection::{RankSelection, RouletteWheelSelection, Selection, TournamentSelection};

/// Which parent selection strategy to use; serialized in lowercase.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum SelectionKind {
    /// `"roulette"`: fitness-proportional, as in the paper, with `scaling`.
    Roulette,
    /// `"tournament"`: best of `tournament_size` uniform draws (default; see
    /// `docs/evolution.md`, "Choosing the GA's defaults").
    #[default]
    Tournament,
    /// `"rank"`: linear ranking, probability proportional to rank.
    Rank,
}

impl SelectionKind {
    /// The configuration name: `"roulette"`, `"tournament"` or `"rank"`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Roulette => "roulette",
            Self::Tournament => "tournament",
            Self::Rank => "rank",
        }
    }
}

impl fmt::Display for SelectionKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for SelectionKind {
    type Err = GaConfigError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "roulette" => Ok(Self::Roulette),
            "tournament" => Ok(Self::Tournament),
            "rank" => Ok(Self::Rank),
            other => Err(GaConfigError::UnknownSelection {
                name: other.to_owned(),
            }),
        }
    }
}

/// How roulette selection scales fitness into weights; serialized in lowercase.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum ScalingKind {
    /// `"linear"`: [`LinearScaling`] with `linear_scaling_multiplier` (default).
    #[default]
    Linear,
    /// `"none"`: [`NoScaling`], raw fitness (only positive values selectable).
    None,
}

impl ScalingKind {
    /// The configuration name: `"linear"` or `"none"`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::None => "none",
        }
    }
}

impl fmt::Display for ScalingKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ScalingKind {
    type Err = GaConfigError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "linear" => Ok(Self::Linear),
            "none" => Ok(Self::None),
            other => Err(GaConfigError::UnknownScaling {
                name: other.to_owned(),
            }),
        }
    }
}

/// When to stop: after a number of generations, on reaching a target fitness,
/// or whichever comes first. At least one must be set.
///
/// Generations are numbered from 0, the random first one, everywhere sinew
/// shows or takes a generation, so `generations = Some(50)` evaluates
/// generations 0 to 49. The Rust default is `Some(50)`, no target. When a
/// `termination` table is deserialized, a missing field means "no such
/// limit". Tables written by earlier versions gave `max_generations`, the last
/// generation's number, instead (`max_generations = 49` is `generations = 50`);
/// it is still read.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TerminationTable")]
pub struct Termination {
    /// Stop once this many generations have been evaluated, the random first
    /// one included. `1..=u32::MAX`; default `Some(50)`.
    pub generations: Option<u32>,
    /// Stop once the best fitness of an evaluated generation is `>=` this
    /// value. Any finite number; default `None`.
    pub target_fitness: Option<f64>,
}

/// A `termination` table as written, before the legacy `max_generations` is
/// turned into a count.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TerminationTable {
    #[serde(default)]
    generations: Option<u32>,
    #[serde(default)]
    max_generations: Option<u32>,
    #[serde(default)]
    target_fitness: Option<f64>,
}

impl TryFrom<TerminationTable> for Termination {
    type Error = String;

    fn try_from(t: TerminationTable) -> Result<Self, String> {
        let generations = match (t.generations, t.max_generations) {
            (Some(_), Some(_)) => {
                return Err("give `generations` (how many) or the older \
                            `max_generations` (the last one's number), not both"
                    .to_owned());
            }
            (Some(g), None) => Some(g),
            (None, Some(last)) => Some(last.checked_add(1).ok_or_else(|| {
                format!("`max_generations` {last} is too large: give `generations` instead")
            })?),
            (None, None) => None,
        };
        Ok(Self {
            generations,
            target_fitness: t.target_fitness,
        })
    }
}

impl Default for Termination {
    fn default() -> Self {
        Self {
            generations: Some(50),
            target_fitness: None,
        }
    }
}

impl Termination {
    /// Checks that at least one limit is set and the target is finite.
    ///
    /// # Errors
    ///
    /// [`GaConfigError::NoTermination`], or [`GaConfigError::OutOfRange`]
    /// naming `termination.generations` (0) or `termination.target_fitness`.
    pub fn validate(&self) -> Result<(), GaConfigError> {
        if self.generations.is_none() && self.target_fitness.is_none() {
            return Err(GaConfigError::NoTermination);
        }
        if self.generations == Some(0) {
            return Err(GaConfigError::out_of_range(
                "termination.generations",
                ">= 1",
                0,
            ));
        }
        if let Some(target) = self.target_fitness {
            if !target.is_finite() {
                return Err(GaConfigError::out_of_range(
                    "termination.target_fitness",
                    "a finite number",
                    target,
                ));
            }
        }
        Ok(())
    }

    /// `true` when a run that has just evaluated generation `generation` with
    /// best fitness `best` should stop. A NaN `best` never meets the target.
    #[must_use]
    pub fn is_met(&self, generation: u32, best: f64) -> bool {
        self.generations
            .is_some_and(|count| u64::from(generation) + 1 >= u64::from(count))
            || self.target_fitness.is_some_and(|target| best >= target)
    }
}

/// The longest allowed genome when `max_length` is not given, in genes.
pub const DEFAULT_MAX_LENGTH: usize = 256;
/// The length range of initial random programs when it is not given, in
/// genes: 16 to 64 op-codes, 0.08 to 0.32 s of a sinew program.
pub const DEFAULT_INITIAL_LENGTHS: (usize, usize) = (16, 64);

/// The share of conditional op-codes among a sensing creature's random
/// valid op-codes that sinew's runs use ([`GaConfig::conditional_ratio`]):
/// 0.15, measured in `experiments/2026-12-21-senses-on-unseen-ground/`.
pub const DEFAULT_CONDITIONAL_RATIO: f64 = 0.15;

/// The programs per island of sinew's runs: a run that sets no `islands`
/// breeds its population as `population_size / 60` islands (at least one),
/// so the default 480 is eight islands of 60 ([`GaConfig::default_islands`]).
/// Chosen on the generated training half: at 12,000 evaluations, four
/// islands of 60 kept every body's worst seed within 0.7 of its best, one
/// population of 240 did so on 5 of 8 bodies
/// (`experiments/2026-12-23-aligned-crossover-and-islands`).
pub const DEFAULT_ISLAND_SIZE: usize = 60;

/// The crossover sinew's runs use when none is set: aligned cuts, which
/// keep the timing of both tails. Chosen on the generated training half
/// under the default islands (`experiments/2026-12-23-default-run`).
pub const DEFAULT_CROSSOVER_KIND: CrossoverKind = CrossoverKind::Aligned;

/// Every parameter of the genetic algorithm.
///
/// Deserializes with unknown fields refused and missing fields defaulted.
/// Call [`GaConfig::validate`] (the breeding functions do) before use.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaConfig {
    /// Individuals per generation, over all islands, `>= 2` (crossover
    /// works on pairs); default 480 (eight islands of 60). Chosen on the
    /// generated training half against 240: +12 % median fitness at the same
    /// spread between seeds, and better on every summary line of the held-out
    /// half (`experiments/2026-12-24-larger-budget`).
    pub population_size: usize,
    /// Random programs drawn and evaluated in generation 0,
    /// `>= population_size`; `None` (the default) means `population_size`,
    /// the paper's GA. With more, generation 1 is bred from the best
    /// `population_size` of them, so the search starts from the best of a
    /// larger random sample; the extra evaluations count like any others.
    /// See [`resolved_first_generation_size`](Self::resolved_first_generation_size).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_generation_size: Option<usize>,
    /// Best individuals copied unchanged into the next generation,
    /// `0..population_size`; default 2.
    pub elitism: usize,
    /// Parent selection: `"roulette"`, `"tournament"` or `"rank"`; default
    /// `"tournament"` (measured to beat the paper's roulette; see `docs/evolution.md`).
    pub selection: SelectionKind,
    /// Fitness scaling for roulette selection: `"linear"` or `"none"`;
    /// default `"linear"`. Ignored by tournament and rank selection.
    pub scaling: ScalingKind,
    /// Linear scaling multiplier (best weight over mean weight), finite and
    /// `> 1`; default 1.2 (GALib's default).
    pub linear_scaling_multiplier: f64,
    /// Contestants per tournament, `>= 1`; default 3. Used by tournament selection only.
    pub tournament_size: usize,
    /// Probability that a selected pair is crossed, `0..=1`; default 0.7
    /// (measured with [`ClonePolicy::Mutate`]; the paper advises "usually 80%
    /// or more", see `docs/paper.md`). Uncrossed pairs are copied, then
    /// mutated.
    pub crossover_rate: f64,
    /// What to do with a child identical to one of its parents (an uncrossed
    /// pair that no mutator changed, say): [`ClonePolicy::Mutate`] it again
    /// until it differs, or [`ClonePolicy::Keep`] it. Default
    /// `Some(Mutate)`; `None`, which a stored run or a config file without
    /// the key reads as, means `Keep`, the GA of runs stored before this
    /// setting (sinew fills in `Mutate` for a new run). See
    /// [`resolved_clones`](Self::resolved_clones).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clones: Option<ClonePolicy>,
    /// Per-child mutator probabilities, each `0..=1`; defaults insert 0.05,
    /// remove 0.05, replace 0.1, swap 0.05.
    pub mutation: MutationRates,
    /// Shortest allowed genome, in genes, `0..=max_length`; default 1. 0 allows
    /// empty programs.
    pub min_length: usize,
    /// Longest allowed genome, in genes, `>= min_length`; `None` (the
    /// default) means [`DEFAULT_MAX_LENGTH`] (256). A user of the GA that
    /// knows better (sinew's climb task) fills it in; see
    /// [`resolved_max_length`](Self::resolved_max_length).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_length: Option<usize>,
    /// Shortest initial random program, in genes,
    /// `min_length..=initial_max_length`; `None` (the default) means
    /// [`DEFAULT_INITIAL_LENGTHS`]`.0` (16).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_min_length: Option<usize>,
    /// Longest initial random program, in genes,
    /// `initial_min_length..=max_length`; `None` (the default) means
    /// [`DEFAULT_INITIAL_LENGTHS`]`.1` (64).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_max_length: Option<usize>,
    /// Target share of "nothing" op-codes in random genes, `[0, 1)`; default
    /// 1/3 (the paper's recommendation). Used to build an
    /// [`OpcodeSampler`](crate::OpcodeSampler).
    pub nothing_ratio: f64,
    /// For a creature with senses: the share of random genes that are not
    /// "nothing" drawn from its conditional op-codes, `[0, 1]`
    /// ([`OpcodeSampler::with_conditional_ratio`](crate::OpcodeSampler::with_conditional_ratio)).
    /// `None` (the default here, and in runs stored before this setting)
    /// draws every valid op-code alike; sinew's runs fill in
    /// [`DEFAULT_CONDITIONAL_RATIO`] (0.15). Ignored for a blind creature.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub conditional_ratio: Option<f64>,
    /// When to stop; default after generation 49 (50 generations, 12,000
    /// programs at the default population, of which the elites' are known
    /// after the first), no target fitness.
    pub termination: Termination,
    /// Islands the generation is split into, bred apart
    /// ([`next_generation_of_islands`](crate::next_generation_of_islands)),
    /// `1..`, each of at least 2 and more than `elitism` programs; `elitism`
    /// is per island. `None` (the default here, and in runs stored before
    /// this setting) means 1, one population; see
    /// [`resolved_islands`](Self::resolved_islands). sinew's runs fill in
    /// [`default_islands`](Self::default_islands) (4 at the default
    /// population).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub islands: Option<usize>,
    /// With islands: generations between migrations, when each island's best
    /// replaces the worst of the next island; 0 never migrates. Default 10.
    pub migration_interval: u32,
    /// Which crossover crosses a pair: [`CrossoverKind::OnePoint`] (each
    /// parent cut at its own point, the paper's) or [`CrossoverKind::Aligned`]
    /// (the same index in both, so the tails keep their timing). `None` (the
    /// default here, and in runs stored before this setting) means
    /// one-point; sinew's runs fill in [`DEFAULT_CROSSOVER_KIND`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crossover_kind: Option<CrossoverKind>,
    /// With islands: the last island climbs from the generation's best by
    /// edits that keep the timing of the rest of the program, instead of
    /// breeding ([`local_search_island`](crate::local_search_island)).
    /// `Some(true)` needs at least 2 islands. `None` (the default here, and
    /// in runs stored before this setting) means off, and sinew's runs fill
    /// in off: measured no better than breeding every island
    /// (`experiments/2026-12-24-local-search`). See
    /// [`resolved_local_search`](Self::resolved_local_search).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub local_search: Option<bool>,
}

impl Default for GaConfig {
    fn default() -> Self {
        Self {
            population_size: 480,
            first_generation_size: None,
            elitism: 2,
            selection: SelectionKind::Tournament,
            scaling: ScalingKind::Linear,
            linear_scaling_multiplier: 1.2,
            tournament_size: 3,
            crossover_rate: 0.7,
            clones: Some(ClonePolicy::Mutate),
            mutation: MutationRates::default(),
            min_length: 1,
            max_length: None,
            initial_min_length: None,
            initial_max_length: None,
            nothing_ratio: 1.0 / 3.0,
            conditional_ratio: None,
            termination: Termination::default(),
            islands: None,
            migration_interval: 10,
            crossover_kind: None,
            local_search: None,
        }
    }
}

impl GaConfig {
    /// Checks every field against its documented range.
    ///
    /// # Errors
    ///
    /// The first violated rule, in field order, as a [`GaConfigError`] naming
    /// the field and its allowed range.
    pub fn validate(&self) -> Result<(), GaConfigError> {
        if self.population_size < 2 {
            return Err(GaConfigError::out_of_range(
                "population_size",
                ">= 2",
                self.population_size,
            ));
        }
        let first = self.resolved_first_generation_size();
        if first < self.population_size {
            return Err(GaConfigError::out_of_range(
                "first_generation_size",
                ">= population_size",
                first,
            ));
        }
        if self.elitism >= self.population_size {
            return Err(GaConfigError::ElitismTooLarge {
                elitism: self.elitism,
                population_size: self.population_size,
            });
        }
        self.check_islands(self.resolved_islands())?;
        if self.resolved_local_search() && self.resolved_islands() < 2 {
            return Err(GaConfigError::out_of_range(
                "local_search",
                "off with one island (it takes the last island: set islands to 2 or more)",
                "on",
            ));
        }
        LinearScaling::new(self.linear_scaling_multiplier)?;
        TournamentSelection::new(self.tournament_size)?;
        check_rate("crossover_rate", self.crossover_rate)?;
        self.mutation.validate()?;
        let max_length = self.resolved_max_length();
        LengthBounds::new(self.min_length, max_length)?;
        let (initial_min_length, initial_max_length) = self.resolved_initial_lengths();
        if initial_min_length > initial_max_length
            || initial_min_length < self.min_length
            || initial_max_length > max_length
        {
            return Err(GaConfigError::InitialLengthOutOfBounds {
                initial_min_length,
                initial_max_length,
                min_length: self.min_length,
                max_length,
            });
        }
        if !(0.0..1.0).contains(&self.nothing_ratio) {
            return Err(GaConfigError::out_of_range(
                "nothing_ratio",
                "in [0, 1)",
                self.nothing_ratio,
            ));
        }
        if let Some(ratio) = self.conditional_ratio {
            check_rate("conditional_ratio", ratio)?;
        }
        self.termination.validate()
    }

    /// The number of programs in generation 0: `first_generation_size`, else
    /// `population_size`.
    #[must_use]
    pub fn resolved_first_generation_size(&self) -> usize {
        self.first_generation_size.unwrap_or(self.population_size)
    }

    /// The islands sinew's runs breed when none are set: one per
    /// [`DEFAULT_ISLAND_SIZE`] (60) programs of `population_size`, at least 1.
    #[must_use]
    pub fn default_islands(&self) -> usize {
        (self.population_size / DEFAULT_ISLAND_SIZE).max(1)
    }

    /// Checks that `islands` islands leave every island at least 2 programs
    /// and more than `elitism`.
    ///
    /// # Errors
    ///
    /// [`GaConfigError::OutOfRange`] for 0 islands or islands of fewer than
    /// 2 programs, [`GaConfigError::ElitismFillsIsland`] for elites that
    /// leave an island no child.
    pub fn check_islands(&self, islands: usize) -> Result<(), GaConfigError> {
        // The smallest island holds ⌊population / islands⌋ programs.
        let smallest = self.population_size / islands.max(1);
        if islands == 0 || smallest < 2 {
            return Err(GaConfigError::out_of_range(
                "islands",
                "from 1 to a number that leaves every island at least 2 programs",
                islands,
            ));
        }
        if smallest <= self.elitism {
            return Err(GaConfigError::ElitismFillsIsland {
                elitism: self.elitism,
                islands,
                population_size: self.population_size,
                smallest,
            });
        }
        Ok(())
    }

    /// How many islands breed apart: `islands`, else 1.
    #[must_use]
    pub fn resolved_islands(&self) -> usize {
        self.islands.unwrap_or(1)
    }

    /// Whether the last island is the local search: `local_search`, else off.
    #[must_use]
    pub fn resolved_local_search(&self) -> bool {
        self.local_search.unwrap_or(false)
    }

    /// What breeding does with a clone: `clones`, else [`ClonePolicy::Keep`].
    #[must_use]
    pub fn resolved_clones(&self) -> ClonePolicy {
        self.clones.unwrap_or(ClonePolicy::Keep)
    }

    /// The genome length bounds `min_length..=max_length`.
    ///
    /// # Errors
    ///
    /// [`GaConfigError::LengthBoundsInverted`] when `min_length > max_length`.
    pub fn length_bounds(&self) -> Result<LengthBounds, GaConfigError> {
        LengthBounds::new(self.min_length, self.resolved_max_length())
    }

    /// The longest allowed genome: `max_length`, else [`DEFAULT_MAX_LENGTH`].
    #[must_use]
    pub fn resolved_max_length(&self) -> usize {
        self.max_length.unwrap_or(DEFAULT_MAX_LENGTH)
    }

    /// The length range of initial random programs, `(shortest, longest)`:
    /// each of `initial_min_length` and `initial_max_length`, else its
    /// [`DEFAULT_INITIAL_LENGTHS`] value.
    #[must_use]
    pub fn resolved_initial_lengths(&self) -> (usize, usize) {
        (
            self.initial_min_length.unwrap_or(DEFAULT_INITIAL_LENGTHS.0),
            self.initial_max_length.unwrap_or(DEFAULT_INITIAL_LENGTHS.1),
        )
    }

    /// The configured selection strategy, ready to use.
    ///
    /// # Errors
    ///
    /// [`GaConfigError::OutOfRange`] for a bad `linear_scaling_multiplier`
    /// (roulette with linear scaling) or `tournament_size` (tournament).
    pub fn selection_strategy(&self) -> Result<Box<dyn Selection + Send + Sync>, GaConfigError> {
        Ok(match (self.selection, self.scaling) {
            (SelectionKind::Roulette, ScalingKind::Linear) => Box::new(
                RouletteWheelSelection::new(LinearScaling::new(self.linear_scaling_multiplier)?),
            ),
            (SelectionKind::Roulette, ScalingKind::None) => {
                Box::new(RouletteWheelSelection::new(NoScaling))
            }
            (SelectionKind::Tournament, _) => {
                Box::new(TournamentSelection::new(self.tournament_size)?)
            }
            (SelectionKind::Rank, _) => Box::new(RankSelection),
        })
    }
}

#[cfg(test)]
mod tests {
    use serde::de::IntoDeserializer;
    use serde::de::value::{Error as DeError, F64Deserializer, MapDeserializer, StrDeserializer};

    use super::*;

    #[test]
    fn initial_lengths_may_touch_their_bounds() {
        // Every boundary is inclusive: a fixed initial length, and initial lengths equal to
        // the overall bounds, are valid.
        let mut c = GaConfig {
            initial_min_length: Some(10),
            initial_max_length: Some(10),
            ..GaConfig::default()
        };
        assert!(c.validate().is_ok());
        c.min_length = 10;
        c.max_length = Some(10);
        assert!(c.validate().is_ok());
        c.initial_max_length = Some(11);
        assert!(c.validate().is_err());
    }

    #[test]
    fn kinds_are_named_as_they_are_read() {
        for kind in [ScalingKind::Linear, ScalingKind::None] {
            assert_eq!(kind.to_string(), kind.name());
            assert_eq!(kind.name().parse::<ScalingKind>().ok(), Some(kind));
        }
        assert_eq!(ScalingKind::Linear.name(), "linear");
        assert_eq!(ScalingKind::None.name(), "none");
        for kind in [
            SelectionKind::Roulette,
            SelectionKind::Tournament,
            SelectionKind::Rank,
        ] {
            assert_eq!(kind.to_string(), kind.name());
            assert_eq!(kind.name().parse::<SelectionKind>().ok(), Some(kind));
        }
    }

    fn field_of(err: &GaConfigError) -> &'static str {
        match err {
            GaConfigError::OutOfRange { field, .. } => field,
            _ => "",
        }
    }

    fn rejected(edit: impl FnOnce(&mut GaConfig)) -> GaConfigError {
        let mut c = GaConfig::default();
        edit(&mut c);
        c.validate().expect_err("config should be rejected")
    }

    fn accepted(edit: impl FnOnce(&mut GaConfig)) {
        let mut c = GaConfig::default();
        edit(&mut c);
        assert_eq!(c.validate(), Ok(()), "{c:?}");
    }

    #[test]
    fn defaults_are_valid_and_match_the_docs() {
        let c = GaConfig::default();
        assert_eq!(c.validate(), Ok(()));
        assert_eq!(c.population_size, 480);
        assert_eq!(c.default_islands(), 8, "eight islands of 60");
        assert_eq!(c.elitism, 2);
        assert_eq!(c.selection, SelectionKind::Tournament);
        assert_eq!(c.tournament_size, 3);
        assert_eq!(c.crossover_rate, 0.7);
        assert_eq!(c.clones, Some(ClonePolicy::Mutate));
        assert_eq!(c.resolved_clones(), ClonePolicy::Mutate);
        assert_eq!(c.linear_scaling_multiplier, 1.2);
        let m = c.mutation;
        assert_eq!(
            (m.insert, m.remove, m.replace, m.swap),
            (0.05, 0.05, 0.1, 0.05)
        );
        assert!(
            [m.insert, m.remove, m.replace, m.swap]
                .iter()
                .all(|&r| r <= 0.1)
        );
        assert_eq!((c.min_length, c.max_length), (1, None));
        assert_eq!(c.resolved_max_length(), 256);
        assert_eq!(c.resolved_initial_lengths(), (16, 64));
        assert_eq!(c.termination.generations, Some(50));
    }

    #[test]
    fn islands_leave_every_island_room_for_a_child() {
        let c = GaConfig {
            population_size: 240,
            elitism: 2,
            ..GaConfig::default()
        };
        assert_eq!(c.check_islands(4), Ok(()));
        assert_eq!(c.check_islands(80), Ok(()), "islands of 3, 2 elites each");
        assert!(matches!(
            c.check_islands(120),
            Err(GaConfigError::ElitismFillsIsland { smallest: 2, .. })
        ));
        let err = c.check_islands(121).expect_err("islands of 1");
        assert_eq!(field_of(&err), "islands");
        assert_eq!(field_of(&c.check_islands(0).expect_err("none")), "islands");
        // One island per 60 programs, at least one.
        for (n, islands) in [(2, 1), (119, 1), (120, 2), (240, 4), (600, 10)] {
            let c = GaConfig {
                population_size: n,
                elitism: 0,
                ..GaConfig::default()
            };
            assert_eq!(c.default_islands(), islands, "population {n}");
        }
        let too_many = GaConfig {
            population_size: 240,
            elitism: 60,
            ..GaConfig::default()
        };
        assert!(
            too_many
                .check_islands(4)
                .expect_err("60 of 60")
                .to_string()
                .contains("fewer `islands`")
        );
    }

    #[test]
    fn rejects_small_populations() {
        for n in [0, 1] {
            let err = rejected(|c| {
                c.population_size = n;
                c.elitism = 0;
            });
            assert_eq!(field_of(&err), "population_size");
            assert!(err.to_string().contains(">= 2"), "{err}");
        }
    }

    #[test]
    fn a_conditional_ratio_is_a_share() {
        let mut c = GaConfig::default();
        assert_eq!(c.conditional_ratio, None);
        for ok in [0.0, 0.15, 1.0] {
            c.conditional_ratio = Some(ok);
            assert_eq!(c.validate(), Ok(()));
        }
        for bad in [-0.01, 1.01, f64::NAN] {
            let err = rejected(|c| c.conditional_ratio = Some(bad));
            assert_eq!(field_of(&err), "conditional_ratio");
        }
    }

    #[test]
    fn first_generation_size_defaults_to_the_population_and_may_not_be_smaller() {
        let mut c = GaConfig::default();
        assert_eq!(c.resolved_first_generation_size(), 480);
        c.first_generation_size = Some(480);
        assert_eq!(c.validate(), Ok(()));
        c.first_generation_size = Some(600);
        assert_eq!(c.validate(), Ok(()));
        assert_eq!(c.resolved_first_generation_size(), 600);
        let err = rejected(|c| c.first_generation_size = Some(479));
        assert_eq!(field_of(&err), "first_generation_size");
        assert!(err.to_string().contains(">= population_size"), "{err}");
    }

    #[test]
    fn rejects_elitism_at_or_above_population() {
        let err = rejected(|c| {
            c.population_size = 10;
            c.elitism = 10;
        });
        assert_eq!(
            err,
            GaConfigError::ElitismTooLarge {
                elitism: 10,
                population_size: 10
            }
        );
        accepted(|c| {
            c.population_size = 10;
            c.elitism = 9;
        });
        accepted(|c| {
            c.population_size = 10;
            c.elitism = 0;
        });
    }

    #[test]
    fn rejects_rates_outside_unit_interval() {
        for bad in [-0.01, 1.01, f64::NAN, f64::INFINITY] {
            assert_eq!(
                field_of(&rejected(|c| c.crossover_rate = bad)),
                "crossover_rate"
            );
            assert_eq!(
                field_of(&rejected(|c| c.mutation.insert = bad)),
                "mutation.insert"
            );
            assert_eq!(
                field_of(&rejected(|c| c.mutation.remove = bad)),
                "mutation.remove"
            );
            assert_eq!(
                field_of(&rejected(|c| c.mutation.replace = bad)),
                "mutation.replace"
            );
            assert_eq!(
                field_of(&rejected(|c| c.mutation.swap = bad)),
                "mutation.swap"
            );
        }
        let err = rejected(|c| c.crossover_rate = 2.0);
        assert_eq!(err.to_string(), "`crossover_rate` must be in 0..=1, got 2");
        accepted(|c| {
            c.crossover_rate = 0.0;
            c.mutation.replace = 1.0;
        });
    }

    #[test]
    fn rejects_bad_lengths() {
        let err = rejected(|c| {
            c.min_length = 10;
            c.max_length = Some(5);
            c.initial_min_length = Some(5);
            c.initial_max_length = Some(5);
        });
        assert_eq!(
            err,
            GaConfigError::LengthBoundsInverted {
                min_length: 10,
                max_length: 5
            }
        );
        for (lo, hi) in [(0, 64), (16, 300), (40, 20)] {
            let err = rejected(|c| {
                c.initial_min_length = Some(lo);
                c.initial_max_length = Some(hi);
            });
            assert!(
                matches!(err, GaConfigError::InitialLengthOutOfBounds { .. }),
                "{err}"
            );
            assert!(err.to_string().contains("min_length..=max_length"), "{err}");
        }
        accepted(|c| {
            c.min_length = 0;
            c.initial_min_length = Some(0);
        });
    }

    #[test]
    fn rejects_bad_selection_parameters() {
        assert_eq!(
            field_of(&rejected(|c| c.tournament_size = 0)),
            "tournament_size"
        );
        assert_eq!(
            field_of(&rejected(|c| c.linear_scaling_multiplier = 1.0)),
            "linear_scaling_multiplier"
        );
        assert_eq!(
            "roulete".parse::<SelectionKind>(),
            Err(GaConfigError::UnknownSelection {
                name: "roulete".into()
            })
        );
        assert_eq!(
            "tournament".parse::<SelectionKind>(),
            Ok(SelectionKind::Tournament)
        );
        assert_eq!("rank".parse::<SelectionKind>(), Ok(SelectionKind::Rank));
        assert_eq!("none".parse::<ScalingKind>(), Ok(ScalingKind::None));
        assert!(matches!(
            "log".parse::<ScalingKind>(),
            Err(GaConfigError::UnknownScaling { .. })
        ));
    }

    #[test]
    fn rejects_bad_nothing_ratio() {
        for bad in [1.0, -0.5, f64::NAN] {
            assert_eq!(
                field_of(&rejected(|c| c.nothing_ratio = bad)),
                "nothing_ratio"
            );
        }
    }

    #[test]
    fn rejects_missing_or_bad_termination() {
        let err = rejected(|c| {
            c.termination = Termination {
                generations: None,
                target_fitness: None,
            }
        });
        assert_eq!(err, GaConfigError::NoTermination);
        let err = rejected(|c| c.termination.target_fitness = Some(f64::NAN));
        assert_eq!(field_of(&err), "termination.target_fitness");
        accepted(|c| {
            c.termination = Termination {
                generations: None,
                target_fitness: Some(3.0),
            }
        });
    }

    #[test]
    fn termination_logic() {
        let t = Termination {
            generations: Some(6),
            target_fitness: Some(10.0),
        };
        assert!(!t.is_met(4, 9.9));
        assert!(t.is_met(5, 0.0));
        assert!(t.is_met(0, 10.0));
        assert!(!t.is_met(0, f64::NAN));
        let only_target = Termination {
            generations: None,
            target_fitness: Some(1.0),
        };
        assert!(!only_target.is_met(u32::MAX, 0.5));
    }

    #[test]
    fn selection_names_deserialize_lowercase_only() {
        let parse = |s: &str| SelectionKind::deserialize(StrDeserializer::<DeError>::new(s));
        assert_eq!(parse("roulette").unwrap(), SelectionKind::Roulette);
        assert_eq!(parse("tournament").unwrap(), SelectionKind::Tournament);
        assert_eq!(parse("rank").unwrap(), SelectionKind::Rank);
        assert!(parse("Roulette").is_err());
        assert!(parse("elitist").is_err());
        assert_eq!(
            ScalingKind::deserialize(StrDeserializer::<DeError>::new("none")).unwrap(),
            ScalingKind::None
        );
    }

    #[test]
    fn config_deserialization_defaults_and_denies_unknown_fields() {
        let entries = vec![("population_size", 7u32.into_deserializer())];
        let c =
            GaConfig::deserialize(MapDeserializer::<_, DeError>::new(entries.into_iter())).unwrap();
        assert_eq!(c.population_size, 7);
        assert_eq!(c.max_length, None);
        assert_eq!(c.resolved_max_length(), 256);
        // A config without `clones` (a run stored before it existed) keeps
        // clones, where a config built in code mutates them.
        assert_eq!(c.clones, None);
        assert_eq!(c.resolved_clones(), ClonePolicy::Keep);

        let unknown = vec![("populaton_size", 7u32.into_deserializer())];
        let err = GaConfig::deserialize(MapDeserializer::<_, DeError>::new(unknown.into_iter()))
            .unwrap_err();
        assert!(
            err.to_string().contains("unknown field `populaton_size`"),
            "{err}"
        );

        // An explicit but empty termination table sets no limit at all, which validation refuses.
        let empty: Vec<(&str, F64Deserializer<DeError>)> = Vec::new();
        let t = Termination::deserialize(MapDeserializer::<_, DeError>::new(empty.into_iter()))
            .unwrap();
        assert_eq!(
            t,
            Termination {
                generations: None,
                target_fitness: None
            }
        );
        assert_eq!(t.validate(), Err(GaConfigError::NoTermination));
    }

    #[test]
    fn strategies_follow_the_config() {
        let mut c = GaConfig::default();
        for kind in [
            SelectionKind::Roulette,
            SelectionKind::Tournament,
            SelectionKind::Rank,
        ] {
            c.selection = kind;
            assert!(c.selection_strategy().is_ok());
            assert_eq!(kind.to_string().parse::<SelectionKind>(), Ok(kind));
        }
        c.selection = SelectionKind::Tournament;
        c.tournament_size = 0;
        assert!(c.selection_strategy().is_err());
        assert_eq!(
            c.length_bounds().unwrap(),
            LengthBounds::new(1, 256).unwrap()
        );
    }
}
