//! Terrain features (stairs, slopes, rough ground, ledges, gaps, walls) and
//! a terrain file's terrain: what each is, as data, and how it describes itself.

use sinew_rng::SinewRng;

/// Largest number of vertices a terrain may build (rough ground with a tiny spacing over a long way).
pub const MAX_TERRAIN_VERTICES: usize = 100_000;

/// A terrain on its own, as read from a terrain file (`--terrain FILE`):
/// the features that replace a creature's `[[world.terrain]]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Terrain {
    /// The file's `name`, or `flat` for [`Terrain::flat`]; for listings and run records.
    pub name: String,
    /// Its features, in file order.
    pub features: Vec<TerrainFeature>,
}

impl Terrain {
    /// The flat floor: no features at all.
    #[must_use]
    pub fn flat() -> Self {
        Self {
            name: "flat".to_owned(),
            features: Vec::new(),
        }
    }
}

/// One feature of a terrain. Lengths in metres; `at` is where along x the
/// feature starts.
#[derive(Clone, Debug, PartialEq)]
pub enum TerrainFeature {
    /// `count` steps: a riser of `step_height` every `step_depth` from `at`;
    /// the ground stays at the top after the last riser. A negative
    /// `step_height` makes stairs down.
    Stairs {
        /// x of the first riser, m.
        at: f64,
        /// Rise of each step, m, non-zero, `|h| <= 10`; negative goes down.
        step_height: f64,
        /// Tread length, m, `> 0`.
        step_depth: f64,
        /// Number of steps, `1..=1000`.
        count: u32,
    },
    /// One riser of `height` at `at` (stairs of one step); negative goes down.
    Step {
        /// x of the riser, m.
        at: f64,
        /// Rise, m, non-zero, `|h| <= 10`.
        height: f64,
    },
    /// A straight incline over `length` (m, horizontal) at `angle` degrees
    /// (`-60..=60`, positive climbs to the right); the ground stays at the top after it.
    Slope {
        /// x where the incline starts, m.
        at: f64,
        /// Horizontal length, m, `> 0`.
        length: f64,
        /// Incline, degrees, `-60..=60`.
        angle: f64,
    },
    /// Seeded bumps: a height drawn uniformly from `[-amplitude, amplitude]`
    /// every `spacing` m over `length`, zero at both ends, straight between.
    Rough {
        /// x where the rough ground starts, m.
        at: f64,
        /// Horizontal length, m, `> 0`.
        length: f64,
        /// Largest bump, m, `0..=1`.
        amplitude: f64,
        /// Horizontal distance between bumps, m, `> 0` (rounded so a whole number fits in `length`).
        spacing: f64,
        /// Seed of the bumps (the same seed gives the same ground everywhere).
        seed: u64,
    },
    /// Seeded ledges side by side over `length` from `at`, each between
    /// `width / 2` and `width` wide and each `step_height / 3` to
    /// `step_height` higher or lower than the one before (either way at even
    /// odds, but the other way where the drawn one would leave 0 to
    /// `height` above the floor); the ground is back on the floor after
    /// `length`. Rough ground with edges: where [`TerrainFeature::Rough`] is
    /// bumps with slopes between them, every change here is a riser or a drop.
    Ledges {
        /// x of the first ledge's near edge, m.
        at: f64,
        /// Horizontal length, m, `> 0`.
        length: f64,
        /// Widest ledge, m, `> 0` (each is drawn from `width / 2` to `width`).
        width: f64,
        /// Largest edge, m, `0 < step_height <= height / 2`.
        step_height: f64,
        /// Highest ledge above the floor, m, `2 × step_height..=10`.
        height: f64,
        /// Seed of the ledges (the same seed gives the same ground everywhere).
        seed: u64,
    },
    /// A pit `width` wide and `depth` deep.
    Gap {
        /// x of the near edge, m.
        at: f64,
        /// Width, m, `> 0`.
        width: f64,
        /// Depth, m, `> 0`.
        depth: f64,
    },
    /// A block `height` high and `thickness` thick standing on the ground.
    Wall {
        /// x of the near face, m.
        at: f64,
        /// Height, m, `> 0`.
        height: f64,
        /// Thickness, m, `> 0`.
        thickness: f64,
    },
}

impl TerrainFeature {
    /// The kind as written in files: `stairs`, `step`, `slope`, `rough`, `ledges`, `gap` or `wall`.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Stairs { .. } => "stairs",
            Self::Step { .. } => "step",
            Self::Slope { .. } => "slope",
            Self::Rough { .. } => "rough",
            Self::Ledges { .. } => "ledges",
            Self::Gap { .. } => "gap",
            Self::Wall { .. } => "wall",
        }
    }

    /// One line in words, for listings: `stairs at 1 m: 5 steps of 0.05 m × 0.3 m`.
    #[must_use]
    pub fn describe(&self) -> String {
        match *self {
            Self::Stairs {
                at,
                step_height,
                step_depth,
                count,
            } => format!(
                "stairs {} at {at} m: {count} steps of {} m, {step_depth} m deep",
                if step_height > 0.0 { "up" } else { "down" },
                step_height.abs()
            ),
            Self::Step { at, height } => format!(
                "step {} at {at} m: {} m",
                if height > 0.0 { "up" } else { "down" },
                height.abs()
            ),
            Self::Slope { at, length, angle } => {
                format!("slope at {at} m: {angle}° over {length} m")
            }
            Self::Rough {
                at,
                length,
                amplitude,
                spacing,
                seed,
            } => format!(
                "rough ground at {at} m: ±{amplitude} m every {spacing} m over {length} m (seed {seed})"
            ),
            Self::Ledges {
                at,
                length,
                width,
                step_height,
                height,
                seed,
            } => format!(
                "ledges at {at} m: up to {width} m wide, edges up to {step_height} m, within {} m of the floor, over {length} m (seed {seed})",
                // The default height is 3 × step_height, which may print as 0.15000000000000002.
                short(height)
            ),
            Self::Gap { at, width, depth } => {
                format!("gap at {at} m: {width} m wide, {depth} m deep")
            }
            Self::Wall {
                at,
                height,
                thickness,
            } => format!("wall at {at} m: {height} m high, {thickness} m thick"),
        }
    }

    /// The ledges of [`TerrainFeature::Ledges`] as (near edge x, height
    /// above the floor) pairs in order of x, the first at `at`; empty for
    /// every other kind. Draws from `SinewRng::from_seed(seed)`, three draws
    /// a ledge (width, edge height, up or down), so a seed gives one ground
    /// on every machine. At most [`MAX_TERRAIN_VERTICES`] / 2 ledges.
    pub(super) fn ledges(&self) -> Vec<(f64, f64)> {
        let Self::Ledges {
            at,
            length,
            width,
            step_height,
            height,
            seed,
        } = *self
        else {
            return Vec::new();
        };
        let mut rng = SinewRng::from_seed(seed);
        let mut out = Vec::new();
        let (mut x, mut level) = (at, 0.0_f64);
        while x < at + length && out.len() < MAX_TERRAIN_VERTICES / 2 {
            let wide = width * (0.5 + 0.5 * rng.unit());
            let edge = step_height * (1.0 + 2.0 * rng.unit()) / 3.0;
            let up = rng.unit() < 0.5;
            // With `height >= 2 × edge` one of the two ways always stays within 0..=height.
            level = if (up && level + edge <= height) || level - edge < 0.0 {
                level + edge
            } else {
                level - edge
            };
            out.push((x, level));
            x += wide;
        }
        out
    }

    /// Number of intervals of rough ground (`length / spacing`, rounded, at least 1).
    pub(super) fn rough_points(&self) -> usize {
        match *self {
            Self::Rough {
                length, spacing, ..
            } => {
                let n = libm::round(length / spacing);
                if n.is_finite() && n >= 1.0 {
                    (n as usize).min(MAX_TERRAIN_VERTICES)
                } else {
                    1
                }
            }
            _ => 0,
        }
    }

    /// The number of vertices this feature adds to a profile (for the size check).
    pub(crate) fn vertex_count(&self) -> usize {
        match *self {
            Self::Stairs { count, .. } => 2 * count as usize,
            Self::Rough { .. } => self.rough_points() + 1,
            Self::Ledges { length, width, .. } => {
                // Every ledge is at least width / 2 wide: at most 2·length/width + 1 of them.
                let most = libm::ceil(2.0 * length / width) + 1.0;
                if most.is_finite() && most < MAX_TERRAIN_VERTICES as f64 {
                    2 * most as usize + 2
                } else {
                    MAX_TERRAIN_VERTICES + 1
                }
            }
            _ => 4,
        }
    }
}

/// `v` with at most nine decimals and no trailing zeros, for listings.
pub(super) fn short(v: f64) -> String {
    let text = format!("{v:.9}");
    text.trim_end_matches('0').trim_end_matches('.').to_owned()
}
