//! The pure breeding functions: initial population and next generation.

use sinew_rng::SinewRng;

use crate::clones::{ClonePolicy, mutate_clone};
use crate::config::GaConfig;

use crate::error::GaError;
use crate::fitness::rank_order;
use crate::genome::Genome;
use crate::sampler::GeneSampler;

/// A random genome: its length uniform in `min_len..=max_len` (one
/// [`SinewRng::range_inclusive`] draw; `min_len` if `max_len < min_len`),
/// then each gene from `sampler`, first to last.
#[must_use]
pub fn random_genome<G, S>(min_len: usize, max_len: usize, sampler: &S, rng: &mut SinewRng) -> G
where
    G: Genome,
    S: GeneSampler<G::Gene> + ?Sized,
{
    // usize fits in u64 on every supported platform, and the draw is <= max_len.
    let len =
        usize::try_from(rng.range_inclusive(min_len as u64, max_len as u64)).unwrap_or(min_len);
    G::from_genes((0..len).map(|_| sampler.sample(rng)).collect())
}

/// Generation 0: `first_generation_size` (by default `population_size`)
/// random programs whose lengths are uniform
/// in `initial_min_length..=initial_max_length`, made one after another with
/// [`random_genome`].
///
/// # Errors
///
/// [`GaError::Config`] if the configuration is invalid.
pub fn initial_population<G, S>(
    config: &GaConfig,
    sampler: &S,
    rng: &mut SinewRng,
) -> Result<Vec<G>, GaError>
where
    G: Genome,
    S: GeneSampler<G::Gene> + ?Sized,
{
    config.validate()?;
    let (shortest, longest) = config.resolved_initial_lengths();
    Ok((0..config.resolved_first_generation_size())
        .map(|_| random_genome(shortest, longest, sampler, rng))
        .collect())
}

/// Breeds the next generation from `parents` and their `fitness` (same order).
///
/// The result has `population_size` individuals: first the `elitism` best
/// parents unchanged (best first; ties broken by lower index; non-finite
/// fitness last), then children. Children come in pairs from selected
/// parents: with probability `crossover_rate` the pair is combined by
/// the configured crossover ([`GaConfig::crossover_kind`]: one-point by
/// default), otherwise both are copied; each child is then
/// brought within `min_length..=max_length` by
/// [`LengthBounds::repair`](crate::LengthBounds::repair) (truncating the tail,
/// or padding with random genes at the end) and mutated by
/// [`MutationRates::apply`](crate::MutationRates::apply); with
/// [`ClonePolicy::Mutate`] a child still identical to either parent of its
/// pair is then mutated until it differs ([`mutate_clone`]), so no
/// evaluation is spent on a program already scored. With an odd number
/// of children to make, the second child of the last pair is dropped.
///
/// Fitness may be any `f64`; non-finite values are the worst possible. The
/// generator draws happen in the order given in the crate documentation, so
/// equal inputs and generator state give an equal result.
///
/// # Errors
///
/// [`GaError::Config`] for an invalid configuration,
/// [`GaError::PopulationSizeMismatch`] if `parents.len() != population_size`,
/// [`GaError::FitnessLengthMismatch`] if `fitness.len() != parents.len()`.
/// Nothing is drawn from `rng` when an error is returned.
pub fn next_generation<G, S>(
    config: &GaConfig,
    parents: &[G],
    fitness: &[f64],
    sampler: &S,
    rng: &mut SinewRng,
) -> Result<Vec<G>, GaError>
where
    G: Genome,
    S: GeneSampler<G::Gene> + ?Sized,
{
    config.validate()?;
    if parents.len() != config.population_size {
        return Err(GaError::PopulationSizeMismatch {
            expected: config.population_size,
            actual: parents.len(),
        });
    }
    if fitness.len() != parents.len() {
        return Err(GaError::FitnessLengthMismatch {
            individuals: parents.len(),
            fitness: fitness.len(),
        });
    }
    let bounds = config.length_bounds()?;
    let selection = config.selection_strategy()?;
    let clones = config.resolved_clones();
    let crossover = config.crossover_kind.unwrap_or_default();
    let size = parents.len();

    let mut next: Vec<G> = Vec::with_capacity(size);
    next.extend(
        rank_order(fitness)
            .into_iter()
            .take(config.elitism)
            .map(|i| parents[i].clone()),
    );

    let children = size - next.len();
    let picks = selection.select(fitness, 2 * children.div_ceil(2), rng);
    for pair in picks.chunks_exact(2) {
        let (a, b) = (&parents[pair[0]], &parents[pair[1]]);
        let (first, second) = if rng.chance(config.crossover_rate) {
            crossover.crossover(a, b, rng)
        } else {
            (a.clone(), b.clone())
        };
        for mut child in [first, second] {
            if next.len() == size {
                break;
            }
            bounds.repair(&mut child, sampler, rng);
            config.mutation.apply(&mut child, bounds, sampler, rng);
            if clones == ClonePolicy::Mutate {
                mutate_clone(&mut child, a, b, &config.mutation, bounds, sampler, rng);
            }
            next.push(child);
        }
    }
    Ok(next)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{SelectionKind, Termination};
    use crate::mutation::{MutationRates, MutationScope};
    use crate::sampler::OpcodeSampler;

    fn small_config() -> GaConfig {
        GaConfig {
            population_size: 10,
            elitism: 2,
            min_length: 2,
            max_length: Some(12),
            initial_min_length: Some(3),
            initial_max_length: Some(8),
            ..GaConfig::default()
        }
    }

    fn sampler() -> OpcodeSampler {
        OpcodeSampler::new(12, 1.0 / 3.0).unwrap()
    }

    fn sevens(g: &[u32]) -> f64 {
        g.iter().filter(|&&x| x == 7).count() as f64
    }

    #[test]
    fn initial_population_has_configured_lengths_and_genes() {
        let config = small_config();
        let mut rng = SinewRng::from_seed(1);
        let pop: Vec<Vec<u32>> = initial_population(&config, &sampler(), &mut rng).unwrap();
        assert_eq!(pop.len(), 10);
        assert!(pop.iter().all(|g| (3..=8).contains(&g.len())));
        assert!(pop.iter().flatten().all(|&x| x < 18));

        // Exactly: length draw, then genes, individual by individual.
        let mut probe = SinewRng::from_seed(1);
        for g in &pop {
            let len = probe.range_inclusive(3, 8) as usize;
            let genes: Vec<u32> = (0..len).map(|_| sampler().sample(&mut probe)).collect();
            assert_eq!(g, &genes);
        }
        assert_eq!(rng.state(), probe.state());
    }

    #[test]
    fn initial_lengths_cover_the_range_uniformly() {
        let config = GaConfig {
            population_size: 6000,
            initial_min_length: Some(4),
            initial_max_length: Some(6),
            ..GaConfig::default()
        };
        let mut rng = SinewRng::from_seed(2);
        let pop: Vec<Vec<u32>> = initial_population(&config, &sampler(), &mut rng).unwrap();
        for len in 4..=6 {
            let count = pop.iter().filter(|g| g.len() == len).count();
            assert!((1800..2200).contains(&count), "length {len}: {count}");
        }
    }

    #[test]
    fn elites_are_copied_unchanged_best_first() {
        let config = small_config();
        let mut rng = SinewRng::from_seed(3);
        let parents: Vec<Vec<u32>> = initial_population(&config, &sampler(), &mut rng).unwrap();
        let mut fitness: Vec<f64> = (0..10).map(f64::from).collect();
        fitness[4] = 100.0;
        fitness[7] = f64::NAN;
        fitness[9] = f64::INFINITY;
        let next = next_generation(&config, &parents, &fitness, &sampler(), &mut rng).unwrap();
        assert_eq!(next.len(), 10);
        assert_eq!(next[0], parents[4]);
        assert_eq!(next[1], parents[8]);
    }

    #[test]
    fn exact_pipeline_without_crossover_or_mutation() {
        // No crossover, no mutation, tournament of size 1 (uniform): children are
        // copies of the parents drawn by `index`, in draw order.
        let config = GaConfig {
            crossover_rate: 0.0,
            mutation: MutationRates {
                per: MutationScope::Child,
                insert: 0.0,
                remove: 0.0,
                replace: 0.0,
                swap: 0.0,
            },
            selection: SelectionKind::Tournament,
            tournament_size: 1,
            elitism: 1,
            population_size: 6,
            ..small_config()
        };
        let parents: Vec<Vec<u32>> = (0..6).map(|i| vec![i; 3]).collect();
        let fitness = [1.0, 5.0, 2.0, 0.0, 3.0, 4.0];
        let mut rng = SinewRng::from_seed(4);
        let mut probe = rng.clone();
        let next = next_generation(&config, &parents, &fitness, &sampler(), &mut rng).unwrap();
        // 5 children -> 3 pairs -> 6 picks; the sixth child is dropped.
        let picks: Vec<usize> = (0..6).map(|_| probe.index(6)).collect();
        let mut expected = vec![parents[1].clone()];
        expected.extend(picks[..5].iter().map(|&i| parents[i].clone()));
        assert_eq!(next, expected);
        assert_eq!(rng.state(), probe.state());
    }

    #[test]
    fn exact_pipeline_with_certain_crossover() {
        let config = GaConfig {
            crossover_rate: 1.0,
            mutation: MutationRates {
                per: MutationScope::Child,
                insert: 0.0,
                remove: 0.0,
                replace: 0.0,
                swap: 0.0,
            },
            selection: SelectionKind::Tournament,
            tournament_size: 1,
            elitism: 0,
            population_size: 2,
            min_length: 0,
            max_length: Some(100),
            initial_min_length: Some(0),
            ..small_config()
        };
        let parents: Vec<Vec<u32>> = vec![vec![1, 2, 3, 4], vec![5, 6, 7]];
        let mut rng = SinewRng::from_seed(5);
        let mut probe = rng.clone();
        let next = next_generation(&config, &parents, &[1.0, 2.0], &sampler(), &mut rng).unwrap();
        let (pa, pb) = (probe.index(2), probe.index(2));
        let (a, b) = (&parents[pa], &parents[pb]);
        let (i, j) = (probe.index(a.len() + 1), probe.index(b.len() + 1));
        let mut c1 = a[..i].to_vec();
        c1.extend_from_slice(&b[j..]);
        let mut c2 = b[..j].to_vec();
        c2.extend_from_slice(&a[i..]);
        assert_eq!(next, vec![c1, c2]);
        assert_eq!(rng.state(), probe.state());
    }

    #[test]
    fn clones_are_mutated_or_kept_as_configured() {
        // No crossover: every child starts as a copy of a parent, and the
        // default rates leave about 77 % of them unchanged.
        let parents: Vec<Vec<u32>> = {
            let config = GaConfig {
                population_size: 40,
                ..small_config()
            };
            initial_population(&config, &sampler(), &mut SinewRng::from_seed(12)).unwrap()
        };
        let fitness: Vec<f64> = (0..40).map(f64::from).collect();
        let clones_of = |clones: ClonePolicy| {
            let config = GaConfig {
                population_size: 40,
                crossover_rate: 0.0,
                clones: Some(clones),
                ..small_config()
            };
            let next = next_generation(
                &config,
                &parents,
                &fitness,
                &sampler(),
                &mut SinewRng::from_seed(13),
            )
            .unwrap();
            next[config.elitism..]
                .iter()
                .filter(|child| parents.contains(child))
                .count()
        };
        let kept = clones_of(ClonePolicy::Keep);
        assert!(kept > 20, "{kept} of 38 children are clones when kept");
        assert_eq!(clones_of(ClonePolicy::Mutate), 0);
    }

    #[test]
    fn children_respect_length_bounds() {
        let config = GaConfig {
            population_size: 40,
            crossover_rate: 1.0,
            mutation: MutationRates {
                per: MutationScope::Child,
                insert: 1.0,
                remove: 0.0,
                replace: 0.5,
                swap: 0.5,
            },
            min_length: 4,
            max_length: Some(9),
            initial_min_length: Some(4),
            initial_max_length: Some(9),
            ..GaConfig::default()
        };
        let mut rng = SinewRng::from_seed(6);
        let mut pop: Vec<Vec<u32>> = initial_population(&config, &sampler(), &mut rng).unwrap();
        for _ in 0..30 {
            let fitness: Vec<f64> = pop.iter().map(|g| g.len() as f64).collect();
            pop = next_generation(&config, &pop, &fitness, &sampler(), &mut rng).unwrap();
            assert!(pop.iter().all(|g| (4..=9).contains(&g.len())), "{pop:?}");
        }
        // Insert always fires and longer is fitter: most of the population sits at
        // the cap (crossover of two capped parents can still make a short child).
        let lens: Vec<usize> = pop.iter().map(Vec::len).collect();
        assert!(pop.iter().filter(|g| g.len() == 9).count() > 20, "{lens:?}");
    }

    #[test]
    fn short_children_are_padded_and_never_empty() {
        let config = GaConfig {
            population_size: 30,
            crossover_rate: 1.0,
            mutation: MutationRates {
                per: MutationScope::Child,
                insert: 0.0,
                remove: 1.0,
                replace: 0.0,
                swap: 0.0,
            },
            min_length: 1,
            max_length: Some(10),
            initial_min_length: Some(1),
            initial_max_length: Some(2),
            ..GaConfig::default()
        };
        let mut rng = SinewRng::from_seed(7);
        let mut pop: Vec<Vec<u32>> = initial_population(&config, &sampler(), &mut rng).unwrap();
        for _ in 0..30 {
            let fitness: Vec<f64> = pop.iter().map(|g| -(g.len() as f64)).collect();
            pop = next_generation(&config, &pop, &fitness, &sampler(), &mut rng).unwrap();
            assert!(pop.iter().all(|g| !g.is_empty()));
        }
    }

    #[test]
    fn errors_draw_nothing() {
        let config = small_config();
        let parents: Vec<Vec<u32>> = vec![vec![1]; 10];
        let mut rng = SinewRng::from_seed(8);
        let before = rng.state();
        assert_eq!(
            next_generation(&config, &parents, &[0.0; 9], &sampler(), &mut rng),
            Err(GaError::FitnessLengthMismatch {
                individuals: 10,
                fitness: 9
            })
        );
        assert_eq!(
            next_generation(&config, &parents[..9], &[0.0; 9], &sampler(), &mut rng),
            Err(GaError::PopulationSizeMismatch {
                expected: 10,
                actual: 9
            })
        );
        let bad = GaConfig {
            termination: Termination {
                generations: None,
                target_fitness: None,
            },
            ..config
        };
        assert!(matches!(
            next_generation(&bad, &parents, &[0.0; 10], &sampler(), &mut rng),
            Err(GaError::Config(_))
        ));
        assert!(matches!(
            initial_population::<Vec<u32>, _>(&bad, &sampler(), &mut rng),
            Err(GaError::Config(_))
        ));
        assert_eq!(rng.state(), before);
    }

    #[test]
    fn elitism_keeps_best_fitness_monotone() {
        for selection in [
            SelectionKind::Roulette,
            SelectionKind::Tournament,
            SelectionKind::Rank,
        ] {
            let config = GaConfig {
                selection,
                population_size: 20,
                elitism: 3,
                ..small_config()
            };
            let mut rng = SinewRng::from_seed(9);
            let mut pop: Vec<Vec<u32>> = initial_population(&config, &sampler(), &mut rng).unwrap();
            let mut best = f64::NEG_INFINITY;
            for _ in 0..25 {
                let fitness: Vec<f64> = pop.iter().map(|g| sevens(g)).collect();
                let gen_best = fitness.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                assert!(
                    gen_best >= best,
                    "{selection}: best fell from {best} to {gen_best}"
                );
                best = gen_best;
                let top: Vec<Vec<u32>> = rank_order(&fitness)
                    .into_iter()
                    .take(3)
                    .map(|i| pop[i].clone())
                    .collect();
                pop = next_generation(&config, &pop, &fitness, &sampler(), &mut rng).unwrap();
                assert_eq!(
                    &pop[..3],
                    &top[..],
                    "{selection}: elites unchanged at the front"
                );
            }
        }
    }
}
