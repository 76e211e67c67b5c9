//! End-to-end behaviour of the public API: determinism, elitism and a toy optimisation.

use sinew_ga::{
    Evolution, GaConfig, GenerationStats, OpcodeGenome, OpcodeSampler, SelectionKind, Termination,
    initial_population, next_generation, random_genome,
};
use sinew_rng::SinewRng;

const TARGET_GENE: u32 = 7;

fn sampler() -> OpcodeSampler {
    OpcodeSampler::new(12, 1.0 / 3.0).expect("valid ratio")
}

fn count_target(g: &OpcodeGenome) -> f64 {
    f64::from(u32::try_from(g.iter().filter(|&&x| x == TARGET_GENE).count()).expect("small"))
}

fn toy_config(selection: SelectionKind) -> GaConfig {
    GaConfig {
        population_size: 50,
        elitism: 2,
        selection,
        min_length: 1,
        max_length: Some(32),
        initial_min_length: Some(8),
        initial_max_length: Some(32),
        termination: Termination {
            generations: Some(41),
            target_fitness: None,
        },
        ..GaConfig::default()
    }
}

/// Runs the pure API for `generations` breeding steps and returns every population.
fn run(config: &GaConfig, seed: u64, generations: usize) -> Vec<Vec<OpcodeGenome>> {
    let mut rng = SinewRng::from_seed(seed);
    let mut pop: Vec<OpcodeGenome> =
        initial_population(config, &sampler(), &mut rng).expect("valid");
    let mut history = vec![pop.clone()];
    for _ in 0..generations {
        let fitness: Vec<f64> = pop.iter().map(count_target).collect();
        pop = next_generation(config, &pop, &fitness, &sampler(), &mut rng).expect("valid");
        history.push(pop.clone());
    }
    history
}

#[test]
fn same_seed_same_populations_for_20_generations() {
    for selection in [
        SelectionKind::Roulette,
        SelectionKind::Tournament,
        SelectionKind::Rank,
    ] {
        let config = toy_config(selection);
        let a = run(&config, 42, 20);
        let b = run(&config, 42, 20);
        assert_eq!(a, b, "{selection}");
        let c = run(&config, 43, 20);
        assert_ne!(
            a[0], c[0],
            "{selection}: different seeds give different initial populations"
        );
        assert_ne!(a[20], c[20], "{selection}: and different later populations");
    }
}

#[test]
fn evolution_driver_matches_pure_functions() {
    let config = toy_config(SelectionKind::Roulette);
    let pure = run(&config, 5, 10);
    let mut evo = Evolution::new(config, sampler(), SinewRng::from_seed(5)).expect("valid");
    for expected in &pure[..10] {
        assert_eq!(&evo.population().individuals, expected);
        evo.step(|pop| pop.iter().map(count_target).collect())
            .expect("steps");
    }
    assert_eq!(&evo.population().individuals, &pure[10]);
    assert_eq!(evo.population().generation, 10);
}

#[test]
fn best_fitness_never_decreases_with_elitism() {
    let config = toy_config(SelectionKind::Roulette);
    let history = run(&config, 7, 40);
    let bests: Vec<f64> = history
        .iter()
        .map(|pop| {
            pop.iter()
                .map(count_target)
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect();
    assert!(bests.windows(2).all(|w| w[1] >= w[0]), "{bests:?}");
}

#[test]
fn negative_and_non_finite_fitness_are_handled() {
    // Fitness = -(distance of the count of 7s from 10), with every tenth individual NaN.
    let config = toy_config(SelectionKind::Roulette);
    let mut rng = SinewRng::from_seed(11);
    let mut pop: Vec<OpcodeGenome> =
        initial_population(&config, &sampler(), &mut rng).expect("valid");
    let mut last = None;
    for _ in 0..30 {
        let fitness: Vec<f64> = pop
            .iter()
            .enumerate()
            .map(|(i, g)| {
                if i % 10 == 9 {
                    f64::NAN
                } else {
                    -(count_target(g) - 10.0).abs()
                }
            })
            .collect();
        let stats = GenerationStats::compute(0, &pop, &fitness, 0).expect("same length");
        assert!(stats.mean.is_finite() && stats.std_dev.is_finite());
        assert_eq!(stats.non_finite, 5);
        last = Some(stats.best);
        pop = next_generation(&config, &pop, &fitness, &sampler(), &mut rng).expect("valid");
    }
    assert_eq!(
        last,
        Some(0.0),
        "the GA reaches the optimum despite negative fitness"
    );
}

#[test]
fn ga_beats_random_sampling_at_equal_evaluations() {
    for (selection, seed) in [
        (SelectionKind::Roulette, 1),
        (SelectionKind::Tournament, 2),
        (SelectionKind::Rank, 3),
    ] {
        let config = toy_config(selection);
        let mut evo =
            Evolution::new(config.clone(), sampler(), SinewRng::from_seed(seed)).expect("valid");
        let mut ga_best = f64::NEG_INFINITY;
        while !evo.is_finished() {
            let stats = evo
                .step(|pop| pop.iter().map(count_target).collect())
                .expect("steps");
            ga_best = ga_best.max(stats.best);
        }
        // Programs carried over unchanged (the elites at least) are not scored again.
        let evaluations = evo.evaluations();
        assert!(
            evaluations < 41 * 50 && evaluations > 41 * 50 - 40 * config.population_size as u64 / 2,
            "{evaluations} evaluations"
        );

        let mut rng = SinewRng::from_seed(seed + 1000);
        let random_best = (0..evaluations)
            .map(|_| {
                let g: OpcodeGenome = random_genome(8, 32, &sampler(), &mut rng);
                count_target(&g)
            })
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            ga_best >= 2.0 * random_best,
            "{selection}: GA {ga_best} vs random {random_best}"
        );
    }
}
