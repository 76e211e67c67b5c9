//! A convenience driver owning the configuration, generator and population.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};
use sinew_rng::{RngState, SinewRng};

use crate::breed::initial_population;
use crate::config::GaConfig;
use crate::error::GaError;
use crate::fitness::rank_order;
use crate::generation_stats::GenerationStats;
use crate::genome::Genome;
use crate::islands::next_generation_of_islands;
use crate::population::Population;
use crate::sampler::{GeneSampler, canonical_genome};

/// Everything needed to resume an [`Evolution`] bit for bit (with the same
/// configuration and sampler).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint<G> {
    /// The current, not yet evaluated, population.
    pub population: Population<G>,
    /// The generator state after breeding `population`.
    pub rng: RngState,
    /// Cumulative fitness evaluations so far.
    pub evaluations: u64,
    /// `true` once the termination condition was met.
    pub finished: bool,
    /// The fitness already known of each individual of `population`, in
    /// order: `Some` for a program the last generation scored (elites and
    /// unchanged copies), `None` for one not yet scored. Empty (the default,
    /// and what a checkpoint written before this field reads as) means none
    /// is known.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub known: Vec<Option<f64>>,
}

/// A running genetic algorithm: configuration, gene sampler, generator and
/// the current population.
///
/// Each [`Evolution::step`] evaluates the current population with the
/// caller's closure (which may evaluate in parallel), records statistics and,
/// unless the termination condition is met, breeds the next generation with
/// [`next_generation_of_islands`](crate::next_generation_of_islands).
#[derive(Clone, Debug)]
pub struct Evolution<G, S> {
    config: GaConfig,
    sampler: S,
    rng: SinewRng,
    population: Population<G>,
    // One entry per individual of `population`, or empty when none is known.
    known: Vec<Option<f64>>,
    evaluations: u64,
    finished: bool,
}

impl<G, S> Evolution<G, S>
where
    G: Genome,
    S: GeneSampler<G::Gene>,
{
    /// Validates `config` and creates generation 0 with [`initial_population`],
    /// drawing from `rng`.
    ///
    /// # Errors
    ///
    /// [`GaError::Config`] for an invalid configuration.
    pub fn new(config: GaConfig, sampler: S, mut rng: SinewRng) -> Result<Self, GaError> {
        let individuals = initial_population(&config, &sampler, &mut rng)?;
        Ok(Self {
            config,
            sampler,
            rng,
            population: Population::new(individuals, 0),
            known: Vec::new(),
            evaluations: 0,
            finished: false,
        })
    }

    /// Resumes from a [`Checkpoint`].
    ///
    /// # Errors
    ///
    /// [`GaError::Config`] for an invalid configuration, or
    /// [`GaError::PopulationSizeMismatch`] if the checkpoint's population does
    /// not have `population_size` individuals (generation 0:
    /// [`GaConfig::resolved_first_generation_size`]).
    pub fn resume(
        config: GaConfig,
        sampler: S,
        checkpoint: Checkpoint<G>,
    ) -> Result<Self, GaError> {
        config.validate()?;
        let expected = if checkpoint.population.generation == 0 {
            config.resolved_first_generation_size()
        } else {
            config.population_size
        };
        if checkpoint.population.len() != expected {
            return Err(GaError::PopulationSizeMismatch {
                expected,
                actual: checkpoint.population.len(),
            });
        }
        if !checkpoint.known.is_empty() && checkpoint.known.len() != expected {
            return Err(GaError::PopulationSizeMismatch {
                expected,
                actual: checkpoint.known.len(),
            });
        }
        Ok(Self {
            config,
            sampler,
            rng: SinewRng::from_state(&checkpoint.rng),
            population: checkpoint.population,
            known: checkpoint.known,
            evaluations: checkpoint.evaluations,
            finished: checkpoint.finished,
        })
    }

    /// A snapshot from which [`Evolution::resume`] continues identically.
    #[must_use]
    pub fn checkpoint(&self) -> Checkpoint<G> {
        Checkpoint {
            population: self.population.clone(),
            rng: self.rng.state(),
            evaluations: self.evaluations,
            finished: self.finished,
            known: self.known.clone(),
        }
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &GaConfig {
        &self.config
    }

    /// The current population (the one the next [`Evolution::step`] evaluates,
    /// or the last evaluated one once finished).
    #[must_use]
    pub fn population(&self) -> &Population<G> {
        &self.population
    }

    /// The fitness already known of individual `index` of the current
    /// population: `Some` when the generation before scored the very same
    /// program (an elite, or a copy left unchanged by crossover and
    /// mutation), `None` when it must be evaluated. Fitness is a pure
    /// function of the program, so a caller need not evaluate a known one
    /// again; [`Evolution::step`] does not count it as an evaluation.
    #[must_use]
    pub fn known_fitness(&self, index: usize) -> Option<f64> {
        self.known.get(index).copied().flatten()
    }

    /// Cumulative fitness evaluations so far: programs scored, not counting
    /// those whose fitness was already known ([`Evolution::known_fitness`]).
    #[must_use]
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// `true` once the termination condition has been met.
    #[must_use]
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// Evaluates the current generation with `evaluate` (one fitness per
    /// individual, in order; see [`Evolution::known_fitness`] for those it
    /// need not compute again), returns its statistics, and breeds the next
    /// generation (from the best `population_size` of a larger generation 0)
    /// unless the termination condition is met (then
    /// [`Evolution::is_finished`] becomes `true` and the population is kept).
    /// `wall_seconds` in the result is 0; the caller can time the call.
    ///
    /// # Errors
    ///
    /// [`GaError::Finished`] if called after finishing, or
    /// [`GaError::FitnessLengthMismatch`] if `evaluate` returns the wrong
    /// number of values; the state is then unchanged.
    pub fn step<F>(&mut self, evaluate: F) -> Result<GenerationStats, GaError>
    where
        F: FnOnce(&[G]) -> Vec<f64>,
    {
        if self.finished {
            return Err(GaError::Finished);
        }
        let individuals = &self.population.individuals;
        let fitness = evaluate(individuals);
        let scored = individuals.len()
            - self
                .known
                .iter()
                .filter(|k| k.is_some())
                .count()
                .min(individuals.len());
        let evaluations = self.evaluations.saturating_add(scored as u64);
        let generation = self.population.generation;
        let mut stats = GenerationStats::compute(generation, individuals, &fitness, evaluations)?;
        stats.diversity = individuals
            .iter()
            .map(|g| canonical_genome(g, &self.sampler))
            .collect::<std::collections::BTreeSet<_>>()
            .len();
        let next_number = generation.checked_add(1);
        match next_number {
            Some(number) if !self.config.termination.is_met(generation, stats.best) => {
                self.breed(&fitness, number)?;
            }
            _ => self.finished = true,
        }
        self.evaluations = evaluations;
        Ok(stats)
    }

    /// Continues a finished evolution whose configuration now asks for more
    /// generations (`config`, the same but for `termination`): breeds the
    /// next generation from the current one, whose fitness is `fitness` (the
    /// same values [`Evolution::step`] was given for it), exactly as `step`
    /// would have had the termination not been met. Evaluations are not
    /// counted again.
    ///
    /// # Errors
    ///
    /// [`GaError::Config`] for an invalid configuration,
    /// [`GaError::FitnessLengthMismatch`], or [`GaError::Finished`] when the
    /// new termination is met by the current generation too (nothing to
    /// continue). The state is then unchanged.
    pub fn reopen(&mut self, config: GaConfig, fitness: &[f64]) -> Result<(), GaError> {
        config.validate()?;
        let individuals = self.population.individuals.len();
        if fitness.len() != individuals {
            return Err(GaError::FitnessLengthMismatch {
                individuals,
                fitness: fitness.len(),
            });
        }
        let generation = self.population.generation;
        let best = fitness.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let Some(number) = generation.checked_add(1) else {
            return Err(GaError::Finished);
        };
        if config.termination.is_met(generation, best) {
            return Err(GaError::Finished);
        }
        let before = (self.config.clone(), self.rng.clone());
        self.config = config;
        if let Err(e) = self.breed(fitness, number) {
            (self.config, self.rng) = before;
            return Err(e);
        }
        self.finished = false;
        Ok(())
    }

    /// Breeds generation `number` from the current population and its `fitness`.
    fn breed(&mut self, fitness: &[f64], number: u32) -> Result<(), GaError> {
        let generation = self.population.generation;
        let individuals = &self.population.individuals;
        let size = self.config.population_size;
        // A first generation larger than `population_size` breeds
        // from its best `population_size` (ties by lower index).
        let (parents, parent_fitness): (Cow<'_, [G]>, Cow<'_, [f64]>) = if individuals.len() > size
        {
            let best = &rank_order(fitness)[..size];
            (
                best.iter().map(|&i| individuals[i].clone()).collect(),
                best.iter().map(|&i| fitness[i]).collect(),
            )
        } else {
            (Cow::Borrowed(individuals), Cow::Borrowed(fitness))
        };
        let next = next_generation_of_islands(
            &self.config,
            &parents,
            &parent_fitness,
            generation,
            &self.sampler,
            &mut self.rng,
        )?;
        self.known = known_fitness(individuals, fitness, &next);
        self.population = Population::new(next, number);
        Ok(())
    }
}

/// The fitness of each of `next` that is a program of `evaluated` (the
/// first such, in order), with a finite fitness; a lookup, never an
/// iteration over the map, so the result depends on nothing but the inputs.
fn known_fitness<G: Ord>(evaluated: &[G], fitness: &[f64], next: &[G]) -> Vec<Option<f64>> {
    let mut scored = std::collections::BTreeMap::new();
    for (g, &f) in evaluated.iter().zip(fitness) {
        if f.is_finite() {
            scored.entry(g).or_insert(f);
        }
    }
    next.iter().map(|g| scored.get(g).copied()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Termination;
    use crate::sampler::OpcodeSampler;

    fn config() -> GaConfig {
        GaConfig {
            population_size: 12,
            initial_min_length: Some(4),
            initial_max_length: Some(10),
            max_length: Some(20),
            termination: Termination {
                generations: Some(6),
                target_fitness: None,
            },
            ..GaConfig::default()
        }
    }

    fn sevens(pop: &[Vec<u32>]) -> Vec<f64> {
        pop.iter()
            .map(|g| g.iter().filter(|&&x| x == 7).count() as f64)
            .collect()
    }

    fn sampler() -> OpcodeSampler {
        OpcodeSampler::new(12, 1.0 / 3.0).unwrap()
    }

    #[test]
    fn a_reopened_finished_evolution_continues_as_a_longer_one_would() {
        let mut longer = config();
        longer.termination.generations = Some(10);
        let mut whole = Evolution::new(longer.clone(), sampler(), SinewRng::from_seed(4)).unwrap();
        let mut expected = Vec::new();
        while !whole.is_finished() {
            expected.push(whole.step(sevens).unwrap());
        }
        let mut short = Evolution::new(config(), sampler(), SinewRng::from_seed(4)).unwrap();
        let mut got = Vec::new();
        while !short.is_finished() {
            got.push(short.step(sevens).unwrap());
        }
        assert_eq!(got.len(), 6);
        // Nothing to continue under the same limit, and the state is kept.
        let fitness = sevens(&short.population().individuals);
        assert_eq!(short.reopen(config(), &fitness), Err(GaError::Finished));
        assert!(short.is_finished());
        assert_eq!(
            short.reopen(longer.clone(), &fitness[1..]),
            Err(GaError::FitnessLengthMismatch {
                individuals: 12,
                fitness: 11
            })
        );
        short.reopen(longer, &fitness).unwrap();
        while !short.is_finished() {
            got.push(short.step(sevens).unwrap());
        }
        assert_eq!(
            got, expected,
            "the reopened run is the longer run, statistics included"
        );
        assert_eq!(short.checkpoint(), whole.checkpoint());
    }

    #[test]
    fn diversity_counts_programs_that_play_differently() {
        // 12 valid op-codes: 12 and 17 are both "nothing", so the first two play alike.
        let population = vec![
            vec![1, 12, 3],
            vec![1, 17, 3],
            vec![1, 11, 3],
            vec![1, 12, 3],
        ];
        let checkpoint = Checkpoint {
            population: Population::new(population, 3),
            rng: SinewRng::from_seed(1).state(),
            evaluations: 0,
            finished: false,
            known: Vec::new(),
        };
        let config = GaConfig {
            population_size: 4,
            ..config()
        };
        let mut evolution: Evolution<Vec<u32>, _> =
            Evolution::resume(config, sampler(), checkpoint).expect("resumes");
        let stats = evolution.step(|p| vec![1.0; p.len()]).expect("steps");
        assert_eq!(stats.diversity, 2);
    }

    #[test]
    fn islands_resume_bit_identically_and_differ_from_one_population() {
        let islands = GaConfig {
            population_size: 24,
            islands: Some(3),
            migration_interval: 2,
            ..config()
        };
        let run = |config: &GaConfig, stop: Option<u32>| {
            let mut e: Evolution<Vec<u32>, _> =
                Evolution::new(config.clone(), sampler(), SinewRng::from_seed(3)).expect("valid");
            let mut bests = Vec::new();
            while !e.is_finished() {
                if stop == Some(e.population().generation) {
                    e = Evolution::resume(config.clone(), sampler(), e.checkpoint())
                        .expect("resumes");
                }
                bests.push(e.step(sevens).expect("steps").best.to_bits());
            }
            (bests, e.population().individuals.clone())
        };
        let whole = run(&islands, None);
        assert_eq!(run(&islands, Some(3)), whole, "resumed after generation 2");
        let one = GaConfig {
            islands: None,
            ..islands.clone()
        };
        assert_ne!(run(&one, None).1, whole.1);
        // Islands too small for crossover and elitism are refused.
        let tiny = GaConfig {
            islands: Some(12),
            ..islands
        };
        assert!(tiny.validate().is_err());
    }

    #[test]
    fn an_evolution_reports_its_config_and_a_full_population() {
        let evo: Evolution<Vec<u32>, _> =
            Evolution::new(config(), sampler(), SinewRng::from_seed(1)).unwrap();
        assert_eq!(evo.config(), &config());
        assert_eq!(evo.population().len(), 12);
        assert!(!evo.population().is_empty());
        assert!(Population::<Vec<u32>>::new(Vec::new(), 0).is_empty());
    }

    #[test]
    fn runs_as_many_generations_as_asked_numbered_from_zero() {
        let mut evo = Evolution::new(config(), sampler(), SinewRng::from_seed(1)).unwrap();
        let mut generations = Vec::new();
        while !evo.is_finished() {
            let stats = evo.step(sevens).unwrap();
            generations.push(stats.generation);
        }
        assert_eq!(generations, vec![0, 1, 2, 3, 4, 5]);
        assert_eq!(evo.step(sevens), Err(GaError::Finished));
    }

    #[test]
    fn a_program_scored_the_generation_before_is_known_and_not_counted() {
        let mut evo = Evolution::new(config(), sampler(), SinewRng::from_seed(1)).unwrap();
        let (mut known_total, mut counted) = (0_u64, 0_u64);
        while !evo.is_finished() {
            let known: Vec<Option<f64>> = (0..evo.population().len())
                .map(|i| evo.known_fitness(i))
                .collect();
            if evo.population().generation == 0 {
                assert!(known.iter().all(Option::is_none), "nothing known at first");
            } else {
                // At least the elites were scored the generation before.
                let elites = known.iter().filter(|k| k.is_some()).count();
                assert!(elites >= config().elitism, "{elites} known");
            }
            let before = evo.evaluations();
            let truth = sevens(&evo.population().individuals);
            for (k, t) in known.iter().zip(&truth) {
                if let Some(k) = k {
                    assert_eq!(k.to_bits(), t.to_bits(), "a known fitness is the program's");
                }
            }
            evo.step(sevens).unwrap();
            let new = known.iter().filter(|k| k.is_none()).count() as u64;
            assert_eq!(evo.evaluations() - before, new);
            known_total += known.iter().filter(|k| k.is_some()).count() as u64;
            counted += new;
        }
        assert_eq!(evo.evaluations(), counted);
        assert_eq!(counted + known_total, 72, "six generations of 12");
        // The known values survive a checkpoint.
        let mut evo = Evolution::new(config(), sampler(), SinewRng::from_seed(1)).unwrap();
        evo.step(sevens).unwrap();
        let resumed = Evolution::resume(config(), sampler(), evo.checkpoint()).unwrap();
        for i in 0..12 {
            assert_eq!(
                resumed.known_fitness(i).map(f64::to_bits),
                evo.known_fitness(i).map(f64::to_bits)
            );
        }
        // A checkpoint whose list does not match its population is refused.
        let mut bad = evo.checkpoint();
        bad.known.pop();
        assert!(Evolution::resume(config(), sampler(), bad).is_err());
    }

    #[test]
    fn an_unstable_program_is_never_known() {
        let evaluated = vec![vec![1_u32], vec![2]];
        let next = vec![vec![2_u32], vec![1], vec![3]];
        assert_eq!(
            known_fitness(&evaluated, &[f64::NAN, 0.5], &next),
            vec![Some(0.5), None, None]
        );
    }

    #[test]
    fn stops_at_target_fitness() {
        let cfg = GaConfig {
            termination: Termination {
                generations: None,
                target_fitness: Some(0.0),
            },
            ..config()
        };
        let mut evo = Evolution::new(cfg, sampler(), SinewRng::from_seed(1)).unwrap();
        let stats = evo.step(sevens).unwrap();
        assert!(stats.best >= 0.0);
        assert!(evo.is_finished());
    }

    #[test]
    fn bad_fitness_length_leaves_state_unchanged() {
        let mut evo = Evolution::new(config(), sampler(), SinewRng::from_seed(1)).unwrap();
        let before = evo.checkpoint();
        assert!(matches!(
            evo.step(|_: &[Vec<u32>]| vec![1.0]),
            Err(GaError::FitnessLengthMismatch { .. })
        ));
        assert_eq!(evo.checkpoint(), before);
    }

    #[test]
    fn checkpoint_resume_continues_identically() {
        let mut a = Evolution::new(config(), sampler(), SinewRng::from_seed(3)).unwrap();
        a.step(sevens).unwrap();
        a.step(sevens).unwrap();
        let mut b = Evolution::resume(config(), sampler(), a.checkpoint()).unwrap();
        while !a.is_finished() {
            assert_eq!(a.step(sevens).unwrap(), b.step(sevens).unwrap());
            assert_eq!(a.population(), b.population());
        }
        assert!(b.is_finished());

        let mut small = a.checkpoint();
        small.population.individuals.pop();
        assert!(matches!(
            Evolution::resume(config(), sampler(), small),
            Err(GaError::PopulationSizeMismatch {
                expected: 12,
                actual: 11
            })
        ));
    }

    #[test]
    fn a_larger_first_generation_breeds_from_its_best() {
        let cfg = GaConfig {
            first_generation_size: Some(40),
            elitism: 3,
            ..config()
        };
        let mut evo = Evolution::new(cfg.clone(), sampler(), SinewRng::from_seed(5)).unwrap();
        assert_eq!(evo.population().len(), 40);
        let first = evo.population().individuals.clone();
        let fitness = sevens(&first);
        let stats = evo.step(sevens).unwrap();
        assert_eq!(stats.generation, 0);
        assert_eq!(evo.evaluations(), 40);
        // Generation 1 has population_size programs, led by the elites: the
        // three best of all 40, not of the first 12.
        assert_eq!(evo.population().len(), 12);
        let best = crate::fitness::rank_order(&fitness);
        for (k, &i) in best.iter().take(3).enumerate() {
            assert_eq!(evo.population().individuals[k], first[i]);
        }
        assert!(
            best[..3].iter().any(|&i| i >= 12),
            "a best program past index 12"
        );
        // A generation-0 checkpoint resumes with 40, a later one with 12.
        let mut again = Evolution::new(cfg.clone(), sampler(), SinewRng::from_seed(5)).unwrap();
        let mut resumed = Evolution::resume(cfg.clone(), sampler(), again.checkpoint()).unwrap();
        assert_eq!(again.step(sevens).unwrap(), resumed.step(sevens).unwrap());
        assert_eq!(again.population(), resumed.population());
        let mut known = 0;
        while !evo.is_finished() {
            known += (0..12).filter(|&i| evo.known_fitness(i).is_some()).count() as u64;
            evo.step(sevens).unwrap();
        }
        assert_eq!(evo.evaluations(), 40 + 5 * 12 - known);
        let mut wrong =
            Evolution::<Vec<u32>, _>::new(cfg.clone(), sampler(), SinewRng::from_seed(5))
                .unwrap()
                .checkpoint();
        wrong.population.individuals.truncate(12);
        assert!(matches!(
            Evolution::resume(cfg, sampler(), wrong),
            Err(GaError::PopulationSizeMismatch {
                expected: 40,
                actual: 12
            })
        ));
    }
}
