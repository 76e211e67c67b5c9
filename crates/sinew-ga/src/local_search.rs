//! Local search: one island that climbs from the run's best by edits that keep the timing of the rest of the program.
//!
//! # Why
//! An op-code's timing is its position, and a looped program's period is its
//! length. Insert, remove and a crossover that cuts each parent at its own
//! point shift every later op-code, so the operators that can reach a new
//! program from a good one mostly wreck its timing, and a population's mean
//! sits far below its best. Local search does what the GA cannot: it tries
//! small changes of the best program found so far that leave every other
//! op-code at its tick, and keeps one that scores higher.
//!
//! It is a (1 + λ) evolution strategy in the last island of a run with
//! islands ([`GaConfig::local_search`](crate::GaConfig::local_search)): each
//! generation that island holds the best program of the whole generation
//! before (its fitness is known, so it is not played again) and λ = the
//! island's size − 1 mutants of it. The best over the generation then
//! includes the best mutant, so the next generation climbs from it. The other
//! islands breed as before and migrate among themselves; the search island
//! stays out of the ring, so it never spreads the best family into them and
//! they keep exploring their own.
//!
//! # Edits
//! A mutant is the best program with 1 to [`MAX_EDITS`] edits, each one of:
//! - **replace** (half the edits): the op-code at one position becomes a
//!   random one: one command changes, every other keeps its tick;
//! - **shift** (a quarter): the op-codes at two neighbouring positions trade
//!   places: two commands move by one tick (5 ms at 200 op-codes a second);
//! - **period** (a quarter): one random op-code appended at the end, or the
//!   last one dropped: the period changes by one tick and every op-code keeps
//!   its time within the cycle. The one edit of the period that shifts none.
//!
//! A mutant that plays exactly as the best (a "nothing" op-code replaced by
//! another, say: [`GeneSampler::canonical`]) is edited again, at most
//! [`MAX_CLONE_ROUNDS`] rounds, so no evaluation is spent on a program
//! already scored.
//!
//! # Draw order
//! For each mutant in turn: the number of edits (one
//! [`range_inclusive`](SinewRng::range_inclusive)`(1, MAX_EDITS)`); then for
//! each edit one [`below`](SinewRng::below)`(4)` for its kind (0, 1 replace;
//! 2 shift; 3 period) and its own draws: replace, a position
//! ([`index`](SinewRng::index)) and a gene; shift, a position `index(len −
//! 1)`; period, one [`chance`](SinewRng::chance)`(0.5)` (append when it
//! fires) and, for an append, a gene. An edit that cannot apply (a shift of a
//! program of one op-code, a period change with both ends at the length
//! bounds) is skipped after its kind's draw. Then, while the mutant plays as
//! the best, another round of edits as above.

use sinew_rng::SinewRng;

use crate::bounds::LengthBounds;
use crate::clones::MAX_CLONE_ROUNDS;
use crate::genome::Genome;
use crate::sampler::{GeneSampler, canonical_genome};

/// The most edits one mutant of the local search gets: 3. One op-code's
/// change mostly scores like its parent (the clone policy's measurement,
/// `docs/evolution.md`), and more than a few starts to wreck the timing the
/// search is there to keep.
pub const MAX_EDITS: u64 = 3;

/// The local search island of `size` programs: `best` first, unchanged, then
/// `size − 1` mutants of it within `bounds`, made as the module documentation
/// says, in that draw order. Empty for `size` 0.
#[must_use]
pub fn local_search_island<G, S>(
    best: &G,
    size: usize,
    bounds: LengthBounds,
    sampler: &S,
    rng: &mut SinewRng,
) -> Vec<G>
where
    G: Genome,
    S: GeneSampler<G::Gene> + ?Sized,
{
    if size == 0 {
        return Vec::new();
    }
    let plays_as = canonical_genome(best, sampler);
    let mut island = Vec::with_capacity(size);
    island.push(best.clone());
    while island.len() < size {
        island.push(timed_mutant(best, &plays_as, bounds, sampler, rng));
    }
    island
}

/// One mutant of `parent` (whose canonical form, [`GeneSampler::canonical`]
/// gene by gene, is `plays_as`): rounds
/// of 1 to [`MAX_EDITS`] timing-safe edits until it plays differently, at
/// most [`MAX_CLONE_ROUNDS`] rounds. The one home of the edits, for the
/// local search island and the repertoire alike.
pub(crate) fn timed_mutant<G, S>(
    parent: &G,
    plays_as: &G,
    bounds: LengthBounds,
    sampler: &S,
    rng: &mut SinewRng,
) -> G
where
    G: Genome,
    S: GeneSampler<G::Gene> + ?Sized,
{
    let mut mutant = parent.clone();
    for _ in 0..MAX_CLONE_ROUNDS {
        edit(&mut mutant, bounds, sampler, rng);
        if canonical_genome(&mutant, sampler) != *plays_as {
            break;
        }
    }
    mutant
}

/// One mutant's round: 1 to [`MAX_EDITS`] edits of `genome`.
fn edit<G, S>(genome: &mut G, bounds: LengthBounds, sampler: &S, rng: &mut SinewRng)
where
    G: Genome,
    S: GeneSampler<G::Gene> + ?Sized,
{
    for _ in 0..rng.range_inclusive(1, MAX_EDITS) {
        let len = genome.len();
        match rng.below(4) {
            0 | 1 => {
                if len > 0 {
                    let at = rng.index(len);
                    genome.genes_mut()[at] = sampler.sample(rng);
                }
            }
            2 => {
                if len >= 2 {
                    let at = rng.index(len - 1);
                    genome.genes_mut().swap(at, at + 1);
                }
            }
            _ => {
                let longer = len < bounds.max();
                let shorter = len > bounds.min();
                if longer || shorter {
                    let append = rng.chance(0.5);
                    if (append && longer) || !shorter {
                        let gene = sampler.sample(rng);
                        genome.genes_mut().push(gene);
                    } else {
                        genome.genes_mut().pop();
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{MAX_EDITS, local_search_island};
    use crate::bounds::LengthBounds;
    use crate::genome::Genome;
    use crate::sampler::canonical_genome;
    use crate::sampler::{GeneSampler, OpcodeSampler};
    use sinew_rng::SinewRng;

    /// 12 valid op-codes, a third of the draws "nothing" (codes 12 to 17).
    fn sampler() -> OpcodeSampler {
        OpcodeSampler::new(12, 1.0 / 3.0).expect("a valid sampler")
    }

    fn best() -> Vec<u32> {
        vec![0, 13, 4, 4, 7, 15, 2, 9, 11, 16, 1, 3]
    }

    /// The positions at which `a` and `b` (equal length) play differently.
    fn changed(a: &[u32], b: &[u32], s: &OpcodeSampler) -> Vec<usize> {
        (0..a.len())
            .filter(|&i| s.canonical(a[i]) != s.canonical(b[i]))
            .collect()
    }

    #[test]
    fn the_island_is_the_best_then_mutants_that_all_play_differently() {
        let s = sampler();
        let bounds = LengthBounds::new(1, 64).expect("bounds");
        for seed in 0..20 {
            let mut rng = SinewRng::from_seed(seed);
            let island = local_search_island(&best(), 30, bounds, &s, &mut rng);
            assert_eq!(island.len(), 30);
            assert_eq!(island[0], best(), "the best comes first, unchanged");
            for mutant in &island[1..] {
                assert_ne!(canonical_genome(mutant, &s), canonical_genome(&best(), &s));
                assert!(bounds.contains(mutant.len()));
            }
        }
    }

    #[test]
    fn edits_keep_the_timing_of_every_other_opcode() {
        // With at most MAX_EDITS edits, a mutant of the same length differs
        // from the best at no more than 2 · MAX_EDITS positions (a shift
        // moves two), and a mutant of another length is the best with its
        // tail changed: every op-code before the last MAX_EDITS positions
        // of the shorter one but 2 · MAX_EDITS keeps its tick. An insert
        // in the middle would move half the program.
        let s = sampler();
        let bounds = LengthBounds::new(1, 64).expect("bounds");
        let b = best();
        let most = 2 * usize::try_from(MAX_EDITS).expect("small");
        let mut lengths_changed = 0;
        for seed in 0..40 {
            let mut rng = SinewRng::from_seed(seed);
            for mutant in &local_search_island(&b, 20, bounds, &s, &mut rng)[1..] {
                let common = mutant.len().min(b.len());
                let differ = changed(&mutant[..common], &b[..common], &s).len();
                assert!(
                    differ <= most,
                    "{mutant:?} differs from {b:?} at {differ} positions"
                );
                if mutant.len() != b.len() {
                    lengths_changed += 1;
                    assert!(mutant.len().abs_diff(b.len()) <= most / 2);
                }
            }
        }
        assert!(lengths_changed > 0, "period edits change the length");
    }

    #[test]
    fn every_kind_of_edit_happens() {
        // One edit at a time: a mutant that differs at one position is a
        // replace, at two neighbours with the genes traded a shift, with
        // one gene more or less a period change.
        let s = sampler();
        let bounds = LengthBounds::new(1, 64).expect("bounds");
        let b = best();
        let (mut replaced, mut shifted, mut period) = (0, 0, 0);
        for seed in 0..60 {
            let mut rng = SinewRng::from_seed(seed);
            for m in &local_search_island(&b, 20, bounds, &s, &mut rng)[1..] {
                if m.len() != b.len() {
                    period += 1;
                    continue;
                }
                let at = changed(m, &b, &s);
                if at.len() == 1 {
                    replaced += 1;
                }
                if at.len() == 2 && at[1] == at[0] + 1 && m[at[0]] == b[at[1]] {
                    shifted += 1;
                }
            }
        }
        assert!(replaced > 0 && shifted > 0 && period > 0);
    }

    /// What one edit of `genome` must give, read from a clone of the
    /// generator in the documented draw order; `None` unless that generator
    /// draws a single edit.
    fn expected_single_edit(
        genome: &[u32],
        bounds: LengthBounds,
        s: &OpcodeSampler,
        mut probe: SinewRng,
    ) -> Option<(u64, Vec<u32>)> {
        if probe.range_inclusive(1, MAX_EDITS) != 1 {
            return None;
        }
        let kind = probe.below(4);
        let mut out = genome.to_vec();
        let len = out.len();
        match kind {
            0 | 1 if len > 0 => {
                let at = probe.index(len);
                out[at] = s.sample(&mut probe);
            }
            2 if len >= 2 => {
                let at = probe.index(len - 1);
                out.swap(at, at + 1);
            }
            3 if len < bounds.max() || len > bounds.min() => {
                let append = probe.chance(0.5);
                if (append && len < bounds.max()) || len <= bounds.min() {
                    out.push(s.sample(&mut probe));
                } else {
                    out.pop();
                }
            }
            _ => {}
        }
        Some((kind, out))
    }

    #[test]
    fn one_edit_is_exactly_what_the_draw_order_says() {
        // For every seed whose first draw asks for one edit: the edit of each
        // kind, at the drawn place, with the drawn gene, for a program well
        // inside its bounds, at its longest, at its shortest, of one op-code
        // and empty.
        let s = sampler();
        let cases: [(Vec<u32>, (usize, usize)); 5] = [
            (best(), (1, 64)),
            (best(), (1, best().len())),
            (best(), (best().len(), 64)),
            (vec![7], (1, 1)),
            (Vec::new(), (0, 4)),
        ];
        let mut kinds = [0usize; 4];
        for (genome, (lo, hi)) in cases {
            let bounds = LengthBounds::new(lo, hi).expect("bounds");
            for seed in 0..400 {
                let rng = SinewRng::from_seed(seed);
                let Some((kind, expected)) = expected_single_edit(&genome, bounds, &s, rng.clone())
                else {
                    continue;
                };
                kinds[usize::try_from(kind).expect("small")] += 1;
                let mut edited = genome.clone();
                super::edit(&mut edited, bounds, &s, &mut rng.clone());
                assert_eq!(
                    edited, expected,
                    "seed {seed}, kind {kind}, {genome:?} in {lo}..={hi}"
                );
                assert!(bounds.contains(edited.len()) || edited.len() == genome.len());
            }
        }
        assert!(kinds.iter().all(|&k| k > 20), "every kind drawn: {kinds:?}");
    }

    #[test]
    fn the_length_bounds_hold_at_both_ends() {
        let s = sampler();
        let b = best();
        let exact = LengthBounds::new(b.len(), b.len()).expect("bounds");
        let mut rng = SinewRng::from_seed(3);
        for m in local_search_island(&b, 40, exact, &s, &mut rng) {
            assert_eq!(m.len(), b.len(), "no period edit fits between equal bounds");
        }
        let one = vec![5u32];
        let mut rng = SinewRng::from_seed(4);
        for m in local_search_island(&one, 40, LengthBounds::new(1, 2).expect("b"), &s, &mut rng) {
            assert!((1..=2).contains(&m.len()));
        }
    }

    #[test]
    fn same_generator_state_same_island_and_size_zero_draws_nothing() {
        let s = sampler();
        let bounds = LengthBounds::new(1, 64).expect("bounds");
        let a = local_search_island(&best(), 25, bounds, &s, &mut SinewRng::from_seed(9));
        let b = local_search_island(&best(), 25, bounds, &s, &mut SinewRng::from_seed(9));
        assert_eq!(a, b);
        let mut rng = SinewRng::from_seed(9);
        let before = rng.state();
        assert!(local_search_island(&best(), 0, bounds, &s, &mut rng).is_empty());
        assert_eq!(rng.state(), before);
        // One program: the best alone, nothing drawn.
        assert_eq!(
            local_search_island(&best(), 1, bounds, &s, &mut rng),
            vec![best()]
        );
        assert_eq!(rng.state(), before);
    }

    #[test]
    fn a_program_with_no_other_way_to_play_is_kept_after_the_rounds() {
        // Every gene "nothing", no valid op-code and the bounds exact: every
        // edit plays the same, and the rounds end without a hang.
        let s = OpcodeSampler::new(0, 0.5).expect("a sampler with no commands");
        let b: Vec<u32> = vec![0, 0, 0];
        let bounds = LengthBounds::new(3, 3).expect("bounds");
        let island = local_search_island(&b, 4, bounds, &s, &mut SinewRng::from_seed(1));
        assert_eq!(island.len(), 4);
        assert!(island.iter().all(|m| Genome::len(m) == 3));
    }
}
