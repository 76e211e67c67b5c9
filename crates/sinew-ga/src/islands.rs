//! Islands: one generation split into several populations bred apart, with a migrant now and then.
//!
//! # Why
//! One population of a variable-length GA converges on one family of
//! programs: a run is one draw, and the seed decides which. Islands (the
//! "island model" of parallel GAs) keep several families alive in one run:
//! each island selects and crosses only within itself, and every
//! `migration_interval` generations each island's best program replaces the
//! worst of the next island (a ring), so a good family spreads without
//! taking over at once. The run's best is the best over every island.
//!
//! # Draw order
//! Migration draws nothing. Then the islands are bred one after another, in
//! order, each with [`next_generation`] on its own slice, from the one
//! generator: the result is a pure function of the inputs and the generator
//! state, as with one island. With [`GaConfig::local_search`] the last island
//! is not bred: it is made last, by
//! [`local_search_island`](crate::local_search_island) from the best of the
//! whole generation.

use core::ops::Range;

use sinew_rng::SinewRng;

use crate::breed::next_generation;
use crate::config::GaConfig;
use crate::error::GaError;
use crate::fitness::rank_order;
use crate::genome::Genome;
use crate::local_search::local_search_island;
use crate::sampler::GeneSampler;

/// The index range of island `i` of `count` in a generation of `size`:
/// `i·size/count .. (i+1)·size/count`, so island sizes differ by at most one.
#[must_use]
pub fn island_range(i: usize, count: usize, size: usize) -> Range<usize> {
    (i * size / count)..((i + 1) * size / count)
}

/// `true` when generation `generation` is bred after a migration: every
/// `interval`-th generation after the first (`interval = 0`: never).
#[must_use]
pub fn migrates(generation: u32, interval: u32) -> bool {
    interval > 0 && generation > 0 && generation % interval == 0
}

/// Breeds the next generation of `parents` (generation number `generation`)
/// island by island: [`GaConfig::resolved_islands`] islands of nearly equal
/// size ([`island_range`]), each bred by [`next_generation`] with the
/// configuration's rates, `elitism` elites of its own and its own size, after
/// the ring migration of [`migrates`]. With one island this is exactly
/// [`next_generation`].
///
/// # Errors
/// As [`next_generation`], and [`GaError::Config`] for islands too small for
/// crossover and elitism.
pub fn next_generation_of_islands<G, S>(
    config: &GaConfig,
    parents: &[G],
    fitness: &[f64],
    generation: u32,
    sampler: &S,
    rng: &mut SinewRng,
) -> Result<Vec<G>, GaError>
where
    G: Genome,
    S: GeneSampler<G::Gene> + ?Sized,
{
    config.validate()?;
    let count = config.resolved_islands();
    if count == 1 {
        return next_generation(config, parents, fitness, sampler, rng);
    }
    if fitness.len() != parents.len() {
        return Err(GaError::FitnessLengthMismatch {
            individuals: parents.len(),
            fitness: fitness.len(),
        });
    }
    let size = parents.len();
    let mut pool = parents.to_vec();
    let mut pool_fitness = fitness.to_vec();
    // The local search island, when there is one, is the last; it stays out
    // of the ring, so the bred islands keep their own families (it climbs
    // from the best of them all anyway).
    let searching = config.resolved_local_search();
    let bred = if searching { count - 1 } else { count };
    if bred >= 2 && migrates(generation, config.migration_interval) {
        // Every island's best and worst are found before any migrant moves.
        let ends: Vec<(usize, usize)> = (0..bred)
            .map(|i| {
                let range = island_range(i, count, size);
                let order = rank_order(&fitness[range.clone()]);
                (range.start + order[0], range.start + order[order.len() - 1])
            })
            .collect();
        for (i, &(best, _)) in ends.iter().enumerate() {
            let (_, worst) = ends[(i + 1) % bred];
            pool[worst] = parents[best].clone();
            pool_fitness[worst] = fitness[best];
        }
    }
    let mut next = Vec::with_capacity(size);
    for i in 0..bred {
        let range = island_range(i, count, size);
        // `first_generation_size` is left as it is: breeding never reads
        // it, and it is at least the whole population, so at least an island.
        let island = GaConfig {
            population_size: range.len(),
            islands: Some(1),
            local_search: None,
            ..config.clone()
        };
        next.extend(next_generation(
            &island,
            &pool[range.clone()],
            &pool_fitness[range],
            sampler,
            rng,
        )?);
    }
    if searching {
        // The generation's best (ties: the lower index), from the parents as
        // they were scored, before any migrant moved.
        let best = &parents[rank_order(fitness)[0]];
        // The last island is what the bred ones left of the generation.
        next.extend(local_search_island(
            best,
            size - next.len(),
            config.length_bounds()?,
            sampler,
            rng,
        ));
    }
    Ok(next)
}

#[cfg(test)]
mod tests {
    use super::{island_range, migrates, next_generation_of_islands};
    use crate::breed::next_generation;
    use crate::config::GaConfig;
    use crate::sampler::OpcodeSampler;
    use sinew_rng::SinewRng;

    fn population(n: usize) -> (Vec<Vec<u32>>, Vec<f64>) {
        let genomes: Vec<Vec<u32>> = (0..n).map(|i| vec![i as u32; 3 + i % 4]).collect();
        let fitness = (0..n).map(|i| ((i * 7) % n) as f64).collect();
        (genomes, fitness)
    }

    #[test]
    fn islands_cover_the_generation_in_order_with_sizes_one_apart() {
        for (count, size) in [(1, 60), (4, 60), (3, 61), (7, 20)] {
            let ranges: Vec<_> = (0..count).map(|i| island_range(i, count, size)).collect();
            assert_eq!(ranges[0].start, 0);
            assert_eq!(ranges[count - 1].end, size);
            for w in ranges.windows(2) {
                assert_eq!(w[0].end, w[1].start);
            }
            let (lo, hi) = ranges.iter().fold((usize::MAX, 0), |(lo, hi), r| {
                (lo.min(r.len()), hi.max(r.len()))
            });
            assert!(hi - lo <= 1, "{count} of {size}: {ranges:?}");
        }
        assert!(!migrates(0, 10) && !migrates(9, 10) && migrates(10, 10) && migrates(20, 10));
        assert!(!migrates(10, 0));
    }

    #[test]
    fn with_local_search_the_last_island_climbs_from_the_generations_best() {
        let (parents, fitness) = population(40);
        let sampler = OpcodeSampler::new(9, 1.0 / 3.0).expect("sampler");
        let off = GaConfig {
            population_size: 40,
            islands: Some(4),
            ..GaConfig::default()
        };
        let on = GaConfig {
            local_search: Some(true),
            ..off.clone()
        };
        let (mut a, mut b) = (SinewRng::from_seed(5), SinewRng::from_seed(5));
        let bred = next_generation_of_islands(&off, &parents, &fitness, 3, &sampler, &mut a)
            .expect("breeds");
        let searched = next_generation_of_islands(&on, &parents, &fitness, 3, &sampler, &mut b)
            .expect("breeds");
        // The first three islands breed exactly as without local search,
        // and the search island fills the generation.
        assert_eq!(searched.len(), 40);
        assert_eq!(searched[..30], bred[..30]);
        // The last holds the generation's best first, then mutants of it.
        let best = &parents[crate::fitness::rank_order(&fitness)[0]];
        assert_eq!(&searched[30], best);
        assert!(searched[31..].iter().all(|m| m != best));
        assert_ne!(searched[30..], bred[30..]);
        // On with one island is refused, naming the setting.
        let alone = GaConfig {
            islands: Some(1),
            ..on.clone()
        };
        let err = alone.validate().expect_err("needs two islands");
        assert!(err.to_string().contains("local_search"), "{err}");
    }

    #[test]
    fn one_island_is_the_single_population_bit_for_bit() {
        let (parents, fitness) = population(30);
        let sampler = OpcodeSampler::new(9, 1.0 / 3.0).expect("sampler");
        let config = GaConfig {
            population_size: 30,
            islands: Some(1),
            ..GaConfig::default()
        };
        let (mut a, mut b) = (SinewRng::from_seed(5), SinewRng::from_seed(5));
        let one = next_generation_of_islands(&config, &parents, &fitness, 10, &sampler, &mut a)
            .expect("breeds");
        let plain = next_generation(&config, &parents, &fitness, &sampler, &mut b).expect("breeds");
        assert_eq!(one, plain);
        assert_eq!(a.state(), b.state());
    }

    #[test]
    fn each_island_keeps_its_own_elites_and_migrants_move_around_the_ring() {
        // Four islands of 10; island i's genomes are all [i, …] and its best scores 100 + i.
        let n = 40;
        let parents: Vec<Vec<u32>> = (0..n).map(|k| vec![(k / 10) as u32, k as u32]).collect();
        let fitness: Vec<f64> = (0..n)
            .map(|k| {
                if k % 10 == 3 {
                    100.0 + (k / 10) as f64
                } else {
                    (k % 10) as f64
                }
            })
            .collect();
        let sampler = OpcodeSampler::new(50, 0.0).expect("sampler");
        let config = GaConfig {
            population_size: n,
            islands: Some(4),
            migration_interval: 5,
            elitism: 2,
            crossover_rate: 0.0,
            mutation: crate::MutationRates {
                insert: 0.0,
                remove: 0.0,
                replace: 0.0,
                swap: 0.0,
                ..crate::MutationRates::default()
            },
            clones: Some(crate::ClonePolicy::Keep),
            ..GaConfig::default()
        };
        let breed = |generation| {
            next_generation_of_islands(
                &config,
                &parents,
                &fitness,
                generation,
                &sampler,
                &mut SinewRng::from_seed(1),
            )
            .expect("breeds")
        };
        // No migration: each island breeds from itself only, its best first.
        let apart = breed(4);
        for i in 0..4 {
            let island = &apart[i * 10..(i + 1) * 10];
            assert!(
                island.iter().all(|g| g[0] == i as u32),
                "island {i}: {island:?}"
            );
            assert_eq!(
                island[0],
                parents[i * 10 + 3],
                "its best is its first elite"
            );
        }
        // Generation 5 migrates: island i + 1's worst became island i's best, and
        // (scoring 100 + i) it is the second elite of island i + 1, after its own best.
        let mixed = breed(5);
        for i in 0..4 {
            let to = (i + 1) % 4;
            let island = &mixed[to * 10..(to + 1) * 10];
            let migrant = &parents[i * 10 + 3];
            assert!(
                island.contains(migrant),
                "island {to} holds island {i}'s best"
            );
        }
        // With local search the last island (holding the best of all, 103)
        // is out of the ring: the three bred islands migrate among
        // themselves, and the last climbs from the best.
        let searching = GaConfig {
            local_search: Some(true),
            ..config.clone()
        };
        let ring = next_generation_of_islands(
            &searching,
            &parents,
            &fitness,
            5,
            &sampler,
            &mut SinewRng::from_seed(1),
        )
        .expect("breeds");
        let best = &parents[33];
        assert!(
            !ring[..30].contains(best),
            "no migrant from the search island"
        );
        for i in 0..3 {
            let to = (i + 1) % 3;
            assert!(ring[to * 10..(to + 1) * 10].contains(&parents[i * 10 + 3]));
        }
        assert_eq!(&ring[30], best);
    }
}
