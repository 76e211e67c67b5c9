//! Repertoire search (MAP-Elites): the best program in each cell of a grid of behaviours.
//!
//! # Why
//! A game blends a stroll, a walk, a trot and a run by speed. One best
//! program per run gives one of them; a repertoire keeps the best program of
//! every cell of a grid over behaviour descriptors (the steady speed, say,
//! and a style axis), which is what a blend space needs. This is MAP-Elites
//! (Mouret and Clune, *Illuminating search spaces by mapping elites*, 2015):
//! each generation breeds offspring from elites drawn uniformly from the
//! filled cells, and each offspring replaces the elite of its own cell when
//! it scores higher.
//!
//! # Variation
//! An offspring is one elite with the local search's timing-safe edits
//! ([`local_search_island`](crate::local_search_island) documents them):
//! replace one op-code, trade two neighbours, or lengthen or shorten the loop
//! at its end. A gait's timing is what makes it a gait, and the cells
//! neighbouring a good one are reached by nudging it, not by cutting it.
//!
//! # Determinism
//! The archive is a pure function of the programs inserted, in order: a
//! caller that inserts a generation's results in the order the programs
//! were asked for gets the same archive at any thread count. Ties keep the
//! elite already there. [`Archive::offspring`] draws, for each offspring in
//! turn, one [`index`](SinewRng::index) over the filled cells (in cell
//! order), then the edits as the local search draws them.

use serde::{Deserialize, Serialize};
use sinew_rng::SinewRng;

use crate::bounds::LengthBounds;
use crate::error::GaConfigError;
use crate::genome::Genome;
use crate::local_search::timed_mutant;
use crate::sampler::GeneSampler;
use crate::sampler::canonical_genome;

/// The most cells a grid may have: 65,536. A grid is stored with its run,
/// and a blend space of more gaits than this is no use to a game.
pub const MAX_CELLS: usize = 1 << 16;

/// One axis of a repertoire's grid: a behaviour descriptor's range
/// `low..high` split into `cells` equal cells.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The descriptor's name (`"speed"`), for people and files.
    pub name: String,
    /// The lower end of the first cell, in the descriptor's unit; finite.
    pub low: f64,
    /// The upper end of the last cell; finite and above `low`.
    pub high: f64,
    /// Cells along the axis, `>= 1`.
    pub cells: usize,
}

impl Axis {
    /// An axis, checked: `low < high`, both finite, `cells >= 1`.
    ///
    /// # Errors
    /// [`GaConfigError::OutOfRange`] naming `repertoire.low`,
    /// `repertoire.high` or `repertoire.cells`.
    pub fn new(name: &str, low: f64, high: f64, cells: usize) -> Result<Self, GaConfigError> {
        if !low.is_finite() {
            return Err(GaConfigError::out_of_range("repertoire.low", "finite", low));
        }
        if !(high.is_finite() && high > low) {
            return Err(GaConfigError::out_of_range(
                "repertoire.high",
                "finite and above the axis' low end",
                high,
            ));
        }
        if cells == 0 {
            return Err(GaConfigError::out_of_range(
                "repertoire.cells",
                ">= 1",
                cells,
            ));
        }
        Ok(Self {
            name: name.to_owned(),
            low,
            high,
            cells,
        })
    }

    /// The cell of `value`, `0..cells`: `⌊(value − low) / width⌋`, a value
    /// below `low` in the first cell and one at or above `high` in the last
    /// (MAP-Elites' usual clamp, so no behaviour is lost off the grid).
    /// `None` for NaN.
    #[must_use]
    pub fn cell(&self, value: f64) -> Option<usize> {
        if value.is_nan() {
            return None;
        }
        let share = (value - self.low) / (self.high - self.low);
        let scaled = share * self.cells as f64;
        if scaled <= 0.0 {
            return Some(0);
        }
        // Truncation is the floor here (scaled > 0); the clamp keeps the end.
        let cell = scaled as usize;
        Some(cell.min(self.cells - 1))
    }

    /// The centre of cell `cell`, in the descriptor's unit.
    #[must_use]
    pub fn centre(&self, cell: usize) -> f64 {
        let width = (self.high - self.low) / self.cells as f64;
        self.low + (cell as f64 + 0.5) * width
    }
}

/// The best program found for one cell, with what it scored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Elite<G> {
    /// The program.
    pub genome: G,
    /// Its fitness; always finite.
    pub fitness: f64,
    /// Its behaviour descriptors, one per axis, in the axes' units.
    pub descriptors: Vec<f64>,
}

/// What [`Archive::insert`] did with a program.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Insertion {
    /// It filled an empty cell.
    Filled,
    /// It replaced a cell's elite that scored lower.
    Improved,
    /// Its cell's elite scores as high or higher: not kept.
    Kept,
    /// A non-finite fitness or descriptor, or the wrong number of
    /// descriptors: not kept.
    Invalid,
}

/// A MAP-Elites archive: the grid of [`Axis`] and the elite of each cell,
/// stored flat in row-major order (the last axis varies fastest), so that a
/// cell's index is a pure function of its coordinates and iteration is in
/// one fixed order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Archive<G> {
    axes: Vec<Axis>,
    cells: Vec<Option<Elite<G>>>,
}

impl<G: Genome> Archive<G> {
    /// An empty archive over `axes`.
    ///
    /// # Errors
    /// [`GaConfigError::OutOfRange`] naming `repertoire.axes` for no axis or
    /// a grid of more than [`MAX_CELLS`] cells.
    pub fn new(axes: Vec<Axis>) -> Result<Self, GaConfigError> {
        let total = axes
            .iter()
            .try_fold(1usize, |n, a| n.checked_mul(a.cells))
            .filter(|&n| n <= MAX_CELLS);
        match (axes.is_empty(), total) {
            (false, Some(total)) => Ok(Self {
                axes,
                cells: vec![None; total],
            }),
            _ => Err(GaConfigError::out_of_range(
                "repertoire.axes",
                "1 or more axes of at most 65536 cells in all",
                axes.len(),
            )),
        }
    }

    /// The grid's axes.
    #[must_use]
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// Cells in the grid, filled or not, `1..=`[`MAX_CELLS`].
    #[must_use]
    pub fn cell_count(&self) -> usize {
        self.cells.len()
    }

    /// Cells holding an elite, `0..=cell_count()`.
    #[must_use]
    pub fn filled_count(&self) -> usize {
        self.filled().count()
    }

    /// The flat index of the cell of `descriptors` (one per axis), or
    /// `None` for the wrong count or a NaN.
    #[must_use]
    pub fn cell_of(&self, descriptors: &[f64]) -> Option<usize> {
        if descriptors.len() != self.axes.len() {
            return None;
        }
        self.axes
            .iter()
            .zip(descriptors)
            .try_fold(0usize, |index, (axis, &d)| {
                Some(index * axis.cells + axis.cell(d)?)
            })
    }

    /// The coordinates (one cell per axis) of flat cell `index`.
    #[must_use]
    pub fn coordinates(&self, mut index: usize) -> Vec<usize> {
        let mut out = vec![0; self.axes.len()];
        for (k, axis) in self.axes.iter().enumerate().rev() {
            out[k] = index % axis.cells;
            index /= axis.cells;
        }
        out
    }

    /// The elite of flat cell `index`, if it is filled.
    #[must_use]
    pub fn elite(&self, index: usize) -> Option<&Elite<G>> {
        self.cells.get(index).and_then(Option::as_ref)
    }

    /// Every filled cell, as (flat index, elite), in index order.
    pub fn filled(&self) -> impl Iterator<Item = (usize, &Elite<G>)> {
        self.cells
            .iter()
            .enumerate()
            .filter_map(|(i, c)| c.as_ref().map(|e| (i, e)))
    }

    /// The share of cells filled, `0..=1`.
    #[must_use]
    pub fn coverage(&self) -> f64 {
        self.filled_count() as f64 / self.cell_count() as f64
    }

    /// The QD-score: the sum over filled cells of `fitness − floor`, each
    /// term at least 0, so filling a cell never lowers it. `floor` is the
    /// lowest fitness that counts (0 for a walk's distance).
    #[must_use]
    pub fn qd_score(&self, floor: f64) -> f64 {
        self.filled()
            .map(|(_, e)| (e.fitness - floor).max(0.0))
            .sum()
    }

    /// The elite with the highest fitness (the lower index on a tie).
    #[must_use]
    pub fn best(&self) -> Option<(usize, &Elite<G>)> {
        self.filled().fold(None, |best, (i, e)| match best {
            Some((_, b)) if b.fitness >= e.fitness => best,
            _ => Some((i, e)),
        })
    }

    /// Offers `genome`, which scored `fitness` with `descriptors`, to its
    /// cell: kept when the cell is empty or its elite scores lower.
    pub fn insert(&mut self, genome: G, fitness: f64, descriptors: Vec<f64>) -> Insertion {
        if !fitness.is_finite() || descriptors.iter().any(|d| !d.is_finite()) {
            return Insertion::Invalid;
        }
        let Some(index) = self.cell_of(&descriptors) else {
            return Insertion::Invalid;
        };
        let elite = Elite {
            genome,
            fitness,
            descriptors,
        };
        match &self.cells[index] {
            None => {
                self.cells[index] = Some(elite);
                Insertion::Filled
            }
            Some(old) if old.fitness < fitness => {
                self.cells[index] = Some(elite);
                Insertion::Improved
            }
            Some(_) => Insertion::Kept,
        }
    }

    /// `count` offspring, each a timing-safe mutant of an elite drawn
    /// uniformly from the filled cells, within `bounds`. Empty when no cell
    /// is filled (the caller then draws random programs).
    pub fn offspring<S>(
        &self,
        count: usize,
        bounds: LengthBounds,
        sampler: &S,
        rng: &mut SinewRng,
    ) -> Vec<G>
    where
        S: GeneSampler<G::Gene> + ?Sized,
    {
        let parents: Vec<&G> = self.filled().map(|(_, e)| &e.genome).collect();
        if parents.is_empty() {
            return Vec::new();
        }
        (0..count)
            .map(|_| {
                let parent = parents[rng.index(parents.len())];
                let plays_as = canonical_genome(parent, sampler);
                timed_mutant(parent, &plays_as, bounds, sampler, rng)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::{Archive, Axis, Insertion, MAX_CELLS};
    use crate::bounds::LengthBounds;
    use crate::sampler::OpcodeSampler;
    use sinew_rng::SinewRng;

    fn grid() -> Archive<Vec<u32>> {
        Archive::new(vec![
            Axis::new("speed", 0.0, 1.0, 5).expect("axis"),
            Axis::new("height", 0.5, 1.5, 2).expect("axis"),
        ])
        .expect("grid")
    }

    #[test]
    fn an_axis_maps_values_to_cells_and_clamps_the_ends() {
        let a = Axis::new("speed", 0.0, 1.0, 4).expect("axis");
        assert_eq!(a.cell(0.0), Some(0));
        assert_eq!(a.cell(0.2499), Some(0));
        assert_eq!(a.cell(0.25), Some(1));
        assert_eq!(a.cell(0.99), Some(3));
        assert_eq!(a.cell(1.0), Some(3), "the top end is in the last cell");
        assert_eq!(a.cell(-3.0), Some(0), "below: the first cell");
        assert_eq!(a.cell(7.0), Some(3), "above: the last cell");
        assert_eq!(a.cell(f64::INFINITY), Some(3));
        assert_eq!(a.cell(f64::NAN), None);
        let wide = Axis::new("stride", 2.0, 6.0, 4).expect("axis");
        assert_eq!(wide.cell(2.9), Some(0));
        assert_eq!(wide.cell(3.0), Some(1));
        assert_eq!(wide.cell(4.5), Some(2));
        assert_eq!(wide.cell(5.99), Some(3));
        assert!((wide.centre(1) - 3.5).abs() < 1e-12);
        assert!((a.centre(0) - 0.125).abs() < 1e-12);
        assert!((a.centre(3) - 0.875).abs() < 1e-12);
        for bad in [
            Axis::new("x", 1.0, 1.0, 3),
            Axis::new("x", 0.0, f64::NAN, 3),
            Axis::new("x", f64::NEG_INFINITY, 1.0, 3),
            Axis::new("x", 0.0, 1.0, 0),
        ] {
            let e = bad.expect_err("refused");
            assert!(e.to_string().contains("repertoire."), "{e}");
        }
    }

    #[test]
    fn cells_are_row_major_and_their_coordinates_round_trip() {
        let g = grid();
        assert_eq!(g.cell_count(), 10);
        assert_eq!(g.cell_of(&[0.1, 0.6]), Some(0));
        assert_eq!(g.cell_of(&[0.1, 1.2]), Some(1));
        assert_eq!(g.cell_of(&[0.3, 0.6]), Some(2));
        assert_eq!(g.cell_of(&[0.95, 1.4]), Some(9));
        assert_eq!(g.cell_of(&[0.5]), None, "one descriptor per axis");
        assert_eq!(g.cell_of(&[f64::NAN, 1.0]), None);
        for i in 0..g.cell_count() {
            let c = g.coordinates(i);
            let d: Vec<f64> = g.axes().iter().zip(&c).map(|(a, &k)| a.centre(k)).collect();
            assert_eq!(g.cell_of(&d), Some(i));
        }
        let too_big = Archive::<Vec<u32>>::new(vec![
            Axis::new("a", 0.0, 1.0, MAX_CELLS).expect("axis"),
            Axis::new("b", 0.0, 1.0, 2).expect("axis"),
        ]);
        assert!(too_big.is_err());
        assert!(Archive::<Vec<u32>>::new(Vec::new()).is_err());
    }

    #[test]
    fn a_cell_keeps_its_best_and_ties_keep_the_incumbent() {
        let mut g = grid();
        assert_eq!(g.filled_count(), 0);
        assert_eq!(g.insert(vec![1], 0.5, vec![0.1, 0.6]), Insertion::Filled);
        assert_eq!(g.filled_count(), 1);
        assert_eq!(g.insert(vec![2], 0.4, vec![0.15, 0.7]), Insertion::Kept);
        assert_eq!(g.insert(vec![3], 0.5, vec![0.1, 0.6]), Insertion::Kept);
        assert_eq!(g.elite(0).expect("filled").genome, vec![1]);
        assert_eq!(g.insert(vec![4], 0.9, vec![0.0, 0.5]), Insertion::Improved);
        assert_eq!(g.elite(0).expect("filled").genome, vec![4]);
        assert_eq!(g.elite(0).expect("filled").descriptors, vec![0.0, 0.5]);
        assert_eq!(g.insert(vec![5], 2.0, vec![0.9, 1.4]), Insertion::Filled);
        assert_eq!(
            g.insert(vec![6], f64::NAN, vec![0.5, 1.0]),
            Insertion::Invalid
        );
        assert_eq!(
            g.insert(vec![6], 1.0, vec![0.5, f64::INFINITY]),
            Insertion::Invalid
        );
        assert_eq!(g.insert(vec![6], 1.0, vec![0.5]), Insertion::Invalid);
        assert_eq!(g.filled().map(|(i, _)| i).collect::<Vec<_>>(), vec![0, 9]);
        assert!((g.coverage() - 0.2).abs() < 1e-12);
        assert!((g.qd_score(0.0) - 2.9).abs() < 1e-12);
        assert!(
            (g.qd_score(1.0) - 1.0).abs() < 1e-12,
            "terms below the floor add 0"
        );
        assert_eq!(g.best().map(|(i, _)| i), Some(9));
        // The best need not be the last filled; on a tie, the lower index.
        g.insert(vec![7], 2.0, vec![0.0, 0.5]);
        assert_eq!(g.best().map(|(i, _)| i), Some(0));
        g.insert(vec![8], 2.5, vec![0.5, 1.0]);
        assert_eq!(g.best().map(|(i, _)| i), Some(5));
        g.insert(vec![9], 2.5, vec![0.9, 0.6]);
        assert_eq!(
            g.best().map(|(i, _)| i),
            Some(5),
            "a tie keeps the lower index"
        );
    }

    #[test]
    fn the_archive_depends_on_the_order_of_insertion_only_through_ties() {
        // Distinct fitness: any order gives the same archive.
        let offers = [
            (vec![1u32], 0.3, vec![0.1, 0.6]),
            (vec![2], 0.7, vec![0.12, 0.62]),
            (vec![3], 0.2, vec![0.5, 1.2]),
            (vec![4], 0.9, vec![0.52, 1.3]),
            (vec![5], 0.1, vec![0.9, 0.6]),
        ];
        let mut forward = grid();
        for (g, f, d) in offers.iter().cloned() {
            forward.insert(g, f, d);
        }
        let mut backward = grid();
        for (g, f, d) in offers.iter().rev().cloned() {
            backward.insert(g, f, d);
        }
        assert_eq!(forward, backward);
    }

    #[test]
    fn offspring_are_timed_mutants_of_filled_cells_and_reproducible() {
        let sampler = OpcodeSampler::new(12, 1.0 / 3.0).expect("sampler");
        let bounds = LengthBounds::new(1, 64).expect("bounds");
        let mut g = grid();
        let mut rng = SinewRng::from_seed(1);
        assert!(g.offspring(5, bounds, &sampler, &mut rng).is_empty());
        let a = vec![0u32, 1, 2, 3, 4, 5, 6, 7];
        let b = vec![11u32, 10, 9, 8, 7, 6, 5, 4, 3, 2];
        g.insert(a.clone(), 1.0, vec![0.1, 0.6]);
        g.insert(b.clone(), 2.0, vec![0.9, 1.4]);
        let kids = g.offspring(200, bounds, &sampler, &mut SinewRng::from_seed(7));
        assert_eq!(
            kids,
            g.offspring(200, bounds, &sampler, &mut SinewRng::from_seed(7))
        );
        let (mut from_a, mut from_b) = (0, 0);
        for kid in &kids {
            assert!(kid != &a && kid != &b, "an offspring plays differently");
            // Nearer one parent than the other by the positions kept.
            let same = |p: &[u32]| kid.iter().zip(p).filter(|(x, y)| x == y).count();
            if same(&a) > same(&b) {
                from_a += 1;
            } else {
                from_b += 1;
            }
        }
        assert!(
            from_a > 60 && from_b > 60,
            "parents drawn uniformly: {from_a} {from_b}"
        );
    }

    #[test]
    fn an_archive_round_trips_through_json() {
        let mut g = grid();
        g.insert(vec![3, 1, 4], 0.25, vec![0.3, 0.9]);
        let text = serde_json::to_string(&g).expect("serializes");
        let back: Archive<Vec<u32>> = serde_json::from_str(&text).expect("reads");
        assert_eq!(back, g);
    }
}
