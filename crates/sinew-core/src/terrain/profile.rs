//! The solid ground a terrain builds ([`GroundProfile`]): its height, its outline and the nearest point of its surface.
//!
//! # Design
//! A terrain is a list of features, each an *offset* added to the flat floor
//! (`[world] ground`) over part of the x axis: stairs raise the ground by
//! `step_height` at each riser and keep it raised after the last one, a slope
//! raises it linearly, rough ground adds seeded bumps that start and end at
//! zero, ledges raise it by a seeded level that changes at every ledge's
//! edge, a gap lowers it by `depth` over its width, a wall raises it by
//! `height` over its thickness. Features simply add where they overlap, so a
//! course is written feature by feature, each placed with `at` (m along x).
//!
//! The sum is a piecewise-linear height `y(x)` with vertical jumps (the
//! risers and the walls), stored once as a polyline whose x never decreases
//! ([`GroundProfile`]). Everything *below* it is solid. That, and not thin
//! two-sided segments, is what makes stairs climbable: a foot that lifts
//! above a tread lands on it, a foot that swings into a riser is stopped by
//! it, and there is no per-particle state to go stale. A particle found
//! inside the ground after a relaxation pass is moved to the nearest point of
//! the profile (the shortest way out), which at a riser is sideways and on a
//! tread is up; at the speeds the stability check allows (under 2 mm a step
//! at 1 m/s) a particle never gets deep enough to pick the wrong way out.
//!
//! Only `+ − × ÷`, `sqrt` and `libm::tan` are used, so profile and contacts
//! are bit-identical on every machine.

use sinew_rng::SinewRng;

use super::feature::TerrainFeature;
use crate::vec2::Vec2;

/// The profile is extended flat this far (m) beyond its first and last
/// vertex: twice the largest coordinate a stable simulation can reach.
const PROFILE_REACH: f64 = 2.0e6;

/// The bumps of rough ground: heights at its `n + 1` points, zero at both ends.
fn rough_heights(amplitude: f64, seed: u64, n: usize) -> Vec<f64> {
    let mut rng = SinewRng::from_seed(seed);
    (0..=n)
        .map(|i| {
            let u = rng.unit();
            if i == 0 || i == n {
                0.0
            } else {
                amplitude * (2.0 * u - 1.0)
            }
        })
        .collect()
}

/// Which one-sided value of a piecewise function to take at a jump.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Limit {
    Left,
    Right,
}

/// A feature with what it needs precomputed (the bumps of rough ground, the ledges of ledges).
struct Offset<'a> {
    feature: &'a TerrainFeature,
    bumps: Vec<f64>,
    ledges: Vec<(f64, f64)>,
}

impl Offset<'_> {
    /// Appends the x positions where the feature's offset bends or jumps
    /// (a ledge ground's from the ledges drawn once for this offset).
    fn breakpoints(&self, out: &mut Vec<f64>) {
        match *self.feature {
            TerrainFeature::Stairs {
                at,
                step_depth,
                count,
                ..
            } => out.extend((0..count).map(|i| at + f64::from(i) * step_depth)),
            TerrainFeature::Step { at, .. } => out.push(at),
            TerrainFeature::Slope { at, length, .. } => out.extend([at, at + length]),
            TerrainFeature::Rough { at, length, .. } => {
                let n = self.feature.rough_points();
                out.extend((0..=n).map(|i| at + length * (i as f64) / (n as f64)));
            }
            TerrainFeature::Ledges { at, length, .. } => {
                out.extend(self.ledges.iter().map(|&(x, _)| x));
                out.push(at + length);
            }
            TerrainFeature::Gap { at, width, .. } => out.extend([at, at + width]),
            TerrainFeature::Wall { at, thickness, .. } => out.extend([at, at + thickness]),
        }
    }

    /// The feature's height offset at `x`, m, taking the `limit` side at a jump.
    fn at(&self, x: f64, limit: Limit) -> f64 {
        // `past(e)`: x is beyond the edge e, on the side `limit` asks for.
        let past = |e: f64| match limit {
            Limit::Left => x > e,
            Limit::Right => x >= e,
        };
        match *self.feature {
            TerrainFeature::Stairs {
                at,
                step_height,
                step_depth,
                count,
            } => {
                let riser = |i: u32| at + f64::from(i) * step_depth;
                let risen = if step_depth > 0.0 {
                    // The risers stand in order of x, so x is past the first
                    // `risen` of them: a binary search finds that count (the
                    // profile asks at every corner of the terrain, and a
                    // terrain may have 100,000).
                    let (mut lo, mut hi) = (0, count);
                    while lo < hi {
                        let mid = lo + (hi - lo) / 2;
                        if past(riser(mid)) {
                            lo = mid + 1;
                        } else {
                            hi = mid;
                        }
                    }
                    f64::from(lo)
                } else {
                    // Only a program can build stairs of no depth (the file
                    // reader refuses them): count every riser.
                    (0..count).filter(|&i| past(riser(i))).count() as f64
                };
                step_height * risen
            }
            TerrainFeature::Step { at, height } => {
                if past(at) {
                    height
                } else {
                    0.0
                }
            }
            TerrainFeature::Slope { at, length, angle } => {
                let rise = length * libm::tan(angle.to_radians());
                if x <= at {
                    0.0
                } else if x >= at + length {
                    rise
                } else {
                    rise * ((x - at) / length)
                }
            }
            TerrainFeature::Rough { at, length, .. } => {
                let n = self.bumps.len() - 1;
                if x <= at || x >= at + length {
                    return 0.0;
                }
                let f = (x - at) / length * n as f64;
                let i = (libm::floor(f) as usize).min(n - 1);
                let x0 = at + length * (i as f64) / (n as f64);
                let x1 = at + length * ((i + 1) as f64) / (n as f64);
                let (y0, y1) = (self.bumps[i], self.bumps[i + 1]);
                if x1 > x0 {
                    y0 + (y1 - y0) * ((x - x0) / (x1 - x0))
                } else {
                    y0
                }
            }
            TerrainFeature::Ledges { at, length, .. } => {
                if !past(at) || past(at + length) {
                    return 0.0;
                }
                // The ledges stand in order of x: the one x is on is the last whose near edge x is past.
                let on = self.ledges.partition_point(|&(edge, _)| past(edge));
                on.checked_sub(1).map_or(0.0, |i| self.ledges[i].1)
            }
            TerrainFeature::Gap { at, width, depth } => {
                if past(at) && !past(at + width) {
                    -depth
                } else {
                    0.0
                }
            }
            TerrainFeature::Wall {
                at,
                height,
                thickness,
            } => {
                if past(at) && !past(at + thickness) {
                    height
                } else {
                    0.0
                }
            }
        }
    }
}

/// The solid ground a terrain builds: a polyline of vertices whose x never
/// decreases (two vertices at one x make a vertical face), extended flat far
/// beyond both ends; everything below it is solid.
///
/// # Layout
/// Vertices are two flat arrays (`xs`, `ys`) so a search over x walks one
/// dense array; a contact looks at the few edges within its depth, starting
/// from the vertex its bucket of x records (`bucket_vertex`).
///
/// Most particles of a body are well above the ground at any moment, so a
/// contact first looks up the highest point of the profile in the particle's
/// bucket of x (`bucket_top`, `BUCKETS` equal buckets over the vertices'
/// span): a particle at or above it cannot be inside, whatever the search
/// would find, so the answer is the same and the search is skipped.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundProfile {
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// x of the first finite vertex (after the far left end), m.
    bucket_from: f64,
    /// Buckets per metre.
    bucket_scale: f64,
    /// The highest point of the profile over each bucket, m.
    bucket_top: Vec<f64>,
    /// For each bucket, the index of the first vertex at or past its left
    /// edge: where the search for an x in the next bucket starts.
    bucket_vertex: Vec<usize>,
}

/// Buckets of the quick "above the ground" test.
const BUCKETS: usize = 1024;

impl GroundProfile {
    /// The profile of `features` over a floor at height `ground` (m).
    #[must_use]
    pub fn new(ground: f64, features: &[TerrainFeature]) -> Self {
        let offsets: Vec<Offset<'_>> = features
            .iter()
            .map(|feature| Offset {
                feature,
                bumps: match *feature {
                    TerrainFeature::Rough {
                        amplitude, seed, ..
                    } => rough_heights(amplitude, seed, feature.rough_points()),
                    _ => Vec::new(),
                },
                ledges: feature.ledges(),
            })
            .collect();
        let mut breaks = Vec::new();
        for offset in &offsets {
            offset.breakpoints(&mut breaks);
        }
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let height = |x: f64, limit: Limit| {
            offsets
                .iter()
                .fold(ground, |y, offset| y + offset.at(x, limit))
        };
        let mut xs = Vec::with_capacity(2 * breaks.len() + 2);
        let mut ys = Vec::with_capacity(2 * breaks.len() + 2);
        let first = breaks.first().copied().unwrap_or(0.0);
        let last = breaks.last().copied().unwrap_or(0.0);
        xs.push(first - PROFILE_REACH);
        ys.push(height(first - PROFILE_REACH, Limit::Left));
        for &x in &breaks {
            let (left, right) = (height(x, Limit::Left), height(x, Limit::Right));
            xs.push(x);
            ys.push(left);
            if right != left {
                xs.push(x);
                ys.push(right);
            }
        }
        xs.push(last + PROFILE_REACH);
        ys.push(height(last + PROFILE_REACH, Limit::Right));
        let mut profile = Self {
            xs,
            ys,
            bucket_from: first,
            bucket_scale: 0.0,
            bucket_top: Vec::new(),
            bucket_vertex: Vec::new(),
        };
        profile.build_buckets(first, last);
        profile
    }

    /// Fills `bucket_top`: for each bucket, the highest of the profile's
    /// heights at its two edges and of every vertex inside it (the profile
    /// is straight between vertices, so nothing in the bucket is higher).
    fn build_buckets(&mut self, first: f64, last: f64) {
        let span = last - first;
        if span.is_nan() || span <= 0.0 {
            return;
        }
        self.bucket_scale = BUCKETS as f64 / span;
        let edge = |i: usize| first + span * (i as f64) / (BUCKETS as f64);
        let mut top: Vec<f64> = (0..BUCKETS)
            .map(|i| self.height_at(edge(i)).max(self.height_at(edge(i + 1))))
            .collect();
        for (&x, &y) in self.xs.iter().zip(&self.ys) {
            // A vertex on a bucket edge counts in the bucket right of it
            // only: the bucket left of it holds the height at that edge
            // already (the top of a face there), and `surely_above` reads a
            // bucket's two neighbours too.
            let f = (x - first) * self.bucket_scale;
            if !(0.0..=BUCKETS as f64).contains(&f) {
                continue;
            }
            let i = (libm::floor(f) as usize).min(BUCKETS - 1);
            top[i] = top[i].max(y);
        }
        self.bucket_top = top;
        self.bucket_vertex = (0..BUCKETS)
            .map(|i| {
                let x = edge(i);
                self.xs.partition_point(|&v| v < x)
            })
            .collect();
    }

    /// The index of the first vertex at or past `x` (`xs.partition_point(v < x)`),
    /// found from the bucket of `x` in a step or two instead of a binary search.
    fn first_vertex_from(&self, x: f64) -> usize {
        let f = (x - self.bucket_from) * self.bucket_scale;
        if !(f >= 0.0 && f < BUCKETS as f64) || self.bucket_vertex.is_empty() {
            return self.xs.partition_point(|&v| v < x);
        }
        // The bucket before x's: its left edge is below x even after rounding.
        let mut i = self.bucket_vertex[(f as usize).saturating_sub(1)];
        while i < self.xs.len() && self.xs[i] < x {
            i += 1;
        }
        i
    }

    /// `true` when `p` is surely not inside the ground: at or above the
    /// highest point of the profile in its bucket (or beyond the buckets,
    /// where the profile is flat, at or above that flat height).
    pub(crate) fn surely_above(&self, p: Vec2) -> bool {
        if self.bucket_top.is_empty() {
            return false;
        }
        let f = (p.x - self.bucket_from) * self.bucket_scale;
        // The last bucket's right edge is the last vertex's x, where a
        // vertical face may stand: it belongs to the buckets, not to the
        // flat extension beyond them.
        if f >= 0.0 && f <= BUCKETS as f64 {
            // Rounding can put x one bucket off near an edge: look at both neighbours.
            let i = (f as usize).min(BUCKETS - 1);
            let lo = i.saturating_sub(1);
            let hi = (i + 1).min(BUCKETS - 1);
            let top = self.bucket_top[lo]
                .max(self.bucket_top[i])
                .max(self.bucket_top[hi]);
            p.y >= top
        } else if f < 0.0 {
            // Left of every vertex the surface is the flat extension's.
            p.y >= self.ys[0]
        } else if f > BUCKETS as f64 {
            // Right of every vertex: the flat extension's, which every
            // feature leaves at the height its last vertex has.
            p.y >= self.ys[self.ys.len() - 1]
        } else {
            // NaN.
            false
        }
    }

    /// The vertices, in order of x (vertical faces as two vertices at one x),
    /// including the two far ends of the flat extensions.
    pub fn vertices(&self) -> impl Iterator<Item = Vec2> + '_ {
        self.xs.iter().zip(&self.ys).map(|(&x, &y)| Vec2::new(x, y))
    }

    /// The vertices whose x lies within `[from, to]`, plus the profile's
    /// height at both ends: the part of the ground a drawing of that range shows.
    #[must_use]
    pub fn outline(&self, from: f64, to: f64) -> Vec<Vec2> {
        let mut out = vec![Vec2::new(from, self.height_at(from))];
        out.extend(self.vertices().filter(|v| v.x > from && v.x < to));
        out.push(Vec2::new(to, self.height_at(to)));
        out
    }

    /// The height of the surface at `x`, m; at a vertical face, its top.
    #[must_use]
    pub fn height_at(&self, x: f64) -> f64 {
        self.height_and_edge(x).0
    }

    /// The height at `x` and the index of the first edge (counted by its
    /// right vertex) that reaches `x`.
    pub(crate) fn height_and_edge(&self, x: f64) -> (f64, usize) {
        let n = self.xs.len();
        // The first edge whose right end is at or past x.
        let i = self.first_vertex_from(x).clamp(1, n - 1);
        let mut top = f64::NEG_INFINITY;
        // Every edge touching x: one, or more at a vertical face (the loop
        // ends at the first edge whose left end is past x).
        let mut e = i;
        while e < n && self.xs[e - 1] <= x {
            let (x0, x1, y0, y1) = (self.xs[e - 1], self.xs[e], self.ys[e - 1], self.ys[e]);
            let y = if x1 > x0 {
                y0 + (y1 - y0) * ((x - x0) / (x1 - x0))
            } else {
                y0.max(y1)
            };
            top = top.max(y);
            e += 1;
        }
        if top == f64::NEG_INFINITY {
            (self.ys[i], i)
        } else {
            (top, i)
        }
    }

    /// The nearest point of the profile to `p` among the edges that reach
    /// into `[p.x − reach, p.x + reach]`, with its squared distance; `edge`
    /// is the first edge reaching `p.x` ([`GroundProfile::height_and_edge`]).
    pub(crate) fn nearest(&self, p: Vec2, reach: f64, edge: usize) -> (Vec2, f64) {
        let n = self.xs.len();
        let lo = p.x - reach;
        let hi = p.x + reach;
        // Back from p's edge to the first edge whose right end reaches lo:
        // the same edge a binary search for lo finds, found in a step or two.
        let mut e = edge;
        while e > 1 && self.xs[e - 1] >= lo {
            e -= 1;
        }
        let mut best = (p, f64::INFINITY);
        while e < n && self.xs[e - 1] <= hi {
            let a = Vec2::new(self.xs[e - 1], self.ys[e - 1]);
            let b = Vec2::new(self.xs[e], self.ys[e]);
            let ab = b - a;
            let len2 = ab.length_squared();
            let q = if len2 > 0.0 {
                // The first and last edges are the flat extensions: they go
                // on past their far vertices, so they are not clamped there.
                let from = if e == 1 { f64::NEG_INFINITY } else { 0.0 };
                let to = if e == n - 1 { f64::INFINITY } else { 1.0 };
                let t = ((p - a).dot(ab) / len2).clamp(from, to);
                a + ab * t
            } else {
                a
            };
            let d2 = (q - p).length_squared();
            if d2 < best.1 {
                best = (q, d2);
            }
            e += 1;
        }
        best
    }

    /// `true` when `p` is inside the ground or within `distance` (m) of its surface.
    #[must_use]
    pub fn within(&self, p: Vec2, distance: f64) -> bool {
        let (surface, edge) = self.height_and_edge(p.x);
        if p.y < surface {
            return true;
        }
        self.nearest(p, distance, edge).1 <= distance * distance
    }
}

#[cfg(test)]
mod tests {
    use super::{GroundProfile, TerrainFeature};
    use crate::physics::ground_contact::ground_contact;
    use crate::terrain::feature::{MAX_TERRAIN_VERTICES, short};
    use crate::vec2::Vec2;

    /// (near edge x, height) of `ledges_of_a_seed_are_pinned`'s ledges, m, to a micrometre.
    const PINNED_LEDGES: [&str; 4] = [
        "0.000000 0.023215",
        "0.280497 0.054563",
        "0.524362 0.028457",
        "0.816580 0.067787",
    ];

    fn stairs(count: u32, h: f64) -> GroundProfile {
        GroundProfile::new(
            0.0,
            &[TerrainFeature::Stairs {
                at: 1.0,
                step_height: h,
                step_depth: 0.5,
                count,
            }],
        )
    }

    #[test]
    fn stairs_rise_by_a_step_at_each_riser_and_stay_at_the_top() {
        let g = stairs(3, 0.25);
        assert_eq!(g.height_at(0.0), 0.0);
        assert_eq!(g.height_at(0.99), 0.0);
        assert_eq!(g.height_at(1.0), 0.25, "a riser's own x counts as its top");
        assert_eq!(g.height_at(1.2), 0.25);
        assert_eq!(g.height_at(1.7), 0.5);
        assert_eq!(g.height_at(2.2), 0.75);
        assert_eq!(g.height_at(100.0), 0.75);
        let v: Vec<Vec2> = g.vertices().collect();
        // Two far ends plus two vertices per riser.
        assert_eq!(v.len(), 2 + 6);
        assert_eq!(v[1], Vec2::new(1.0, 0.0));
        assert_eq!(v[2], Vec2::new(1.0, 0.25));
    }

    #[test]
    fn a_foot_under_a_tread_goes_up_and_a_foot_in_a_riser_goes_back() {
        let g = stairs(2, 0.2);
        // Landing on the first tread from above: straight up.
        let c = ground_contact(&g, Vec2::new(1.3, 0.19)).expect("inside");
        assert!((c.point.y - 0.2).abs() < 1e-12 && (c.point.x - 1.3).abs() < 1e-12);
        assert!((c.normal.y - 1.0).abs() < 1e-12);
        // Walking into the first riser at floor height: pushed back to x = 1.
        let c = ground_contact(&g, Vec2::new(1.004, 0.05)).expect("inside");
        assert_eq!(c.point, Vec2::new(1.0, 0.05));
        assert!((c.normal.x + 1.0).abs() < 1e-12);
        assert!((c.depth - 0.004).abs() < 1e-12);
        // Above the ground: no contact.
        assert!(ground_contact(&g, Vec2::new(1.3, 0.21)).is_none());
        assert!(ground_contact(&g, Vec2::new(0.5, 0.0)).is_none());
    }

    #[test]
    fn gaps_walls_and_slopes_add_up() {
        let g = GroundProfile::new(
            0.1,
            &[
                TerrainFeature::Gap {
                    at: 1.0,
                    width: 0.5,
                    depth: 2.0,
                },
                TerrainFeature::Wall {
                    at: 3.0,
                    height: 0.4,
                    thickness: 0.1,
                },
                // 2 m long at 30°: on an edge 1 m long, `(x - x0) / (x1 - x0)`
                // and `(x - x0) * (x1 - x0)` are the same number, and at 45°
                // `length * tan` and `length / tan` are.
                TerrainFeature::Slope {
                    at: 5.0,
                    length: 2.0,
                    angle: 30.0,
                },
            ],
        );
        assert_eq!(g.height_at(1.2), 0.1 - 2.0);
        assert_eq!(g.height_at(2.0), 0.1);
        assert_eq!(g.height_at(3.05), 0.1 + 0.4);
        assert_eq!(g.height_at(4.0), 0.1);
        let tan = 30f64.to_radians().tan();
        assert!((g.height_at(5.5) - (0.1 + 0.5 * tan)).abs() < 1e-12);
        assert!((g.height_at(6.75) - (0.1 + 1.75 * tan)).abs() < 1e-12);
        assert!((g.height_at(9.0) - (0.1 + 2.0 * tan)).abs() < 1e-12);
        // Under the slope the way out is along its normal, (-sin 30°, cos 30°).
        let c = ground_contact(&g, Vec2::new(5.5, 0.3)).expect("inside");
        assert!((c.normal.x + 0.5).abs() < 1e-9 && (c.normal.y - 0.75f64.sqrt()).abs() < 1e-9);
        assert!((c.depth - (0.1 + 0.5 * tan - 0.3) * 0.75f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn rough_ground_is_seeded_and_starts_and_ends_flat() {
        let rough = |seed| {
            GroundProfile::new(
                0.0,
                &[TerrainFeature::Rough {
                    at: 0.0,
                    length: 2.0,
                    amplitude: 0.03,
                    spacing: 0.1,
                    seed,
                }],
            )
        };
        assert_eq!(rough(4), rough(4));
        assert_ne!(rough(4), rough(5));
        let g = rough(4);
        assert_eq!(g.height_at(0.0), 0.0);
        assert_eq!(g.height_at(2.0), 0.0);
        let heights: Vec<f64> = (1..20).map(|i| g.height_at(0.1 * f64::from(i))).collect();
        assert!(heights.iter().all(|h| h.abs() <= 0.03));
        assert!(heights.iter().any(|h| h.abs() > 0.005), "{heights:?}");
    }

    #[test]
    fn ledges_describe_their_default_height_shortly() {
        let ledges = TerrainFeature::Ledges {
            at: 1.0,
            length: 5.0,
            width: 0.3,
            step_height: 0.05,
            height: 3.0 * 0.05,
            seed: 1,
        };
        assert_eq!(
            ledges.describe(),
            "ledges at 1 m: up to 0.3 m wide, edges up to 0.05 m, within 0.15 m of the floor, over 5 m (seed 1)"
        );
        assert_eq!(short(2.0), "2");
        assert_eq!(short(-0.125), "-0.125");
    }

    /// The first ledges of one seed, pinned: `SinewRng` is portable, so a
    /// seed gives these numbers on every machine, and a change to how the
    /// ledges are drawn (the order of the draws, the odds of up and down)
    /// shows here.
    #[test]
    fn ledges_of_a_seed_are_pinned() {
        let ledges = TerrainFeature::Ledges {
            at: 0.0,
            length: 1.0,
            width: 0.4,
            step_height: 0.06,
            height: 0.12,
            seed: 1,
        };
        let got: Vec<String> = ledges
            .ledges()
            .iter()
            .map(|(x, y)| format!("{x:.6} {y:.6}"))
            .collect();
        assert_eq!(got, PINNED_LEDGES, "{got:?}");
    }

    /// Up and down at even odds: with 10 m of room for edges of at most
    /// 1 cm, about as many edges rise as drop, and the ground wanders off the floor.
    #[test]
    fn ledges_rise_and_drop_at_even_odds() {
        let ledges = TerrainFeature::Ledges {
            at: 0.0,
            length: 400.0,
            width: 0.2,
            step_height: 0.01,
            height: 10.0,
            seed: 9,
        }
        .ledges();
        let rises = ledges.windows(2).filter(|w| w[1].1 > w[0].1).count();
        let share = rises as f64 / (ledges.len() - 1) as f64;
        assert!(ledges.len() > 2000, "{}", ledges.len());
        assert!(
            (0.45..=0.55).contains(&share),
            "{rises} of {} edges rise",
            ledges.len() - 1
        );
        // And the ground wanders as a walk of even odds does, far from the
        // floor it starts on (always down unless forced up would stay within 1 cm).
        let highest = ledges.iter().map(|&(_, y)| y).fold(0.0, f64::max);
        assert!(highest > 0.1, "highest {highest} m");
    }

    /// A feature built in code with no width still ends: at most
    /// `MAX_TERRAIN_VERTICES / 2` ledges.
    #[test]
    fn ledges_of_no_width_stop_at_the_most_ledges() {
        let ledges = TerrainFeature::Ledges {
            at: 0.0,
            length: 1.0,
            width: 0.0,
            step_height: 0.01,
            height: 0.05,
            seed: 3,
        };
        assert_eq!(ledges.ledges().len(), MAX_TERRAIN_VERTICES / 2);
    }

    /// Ledges: seeded, every edge a riser or a drop of `step_height / 3` to
    /// `step_height`, every ledge `width / 2` to `width` wide (but the last,
    /// cut at `length`) and within 0 and `height` of the floor, on the floor
    /// outside `at..at + length`.
    #[test]
    fn ledges_are_seeded_edges_within_their_bounds() {
        let ledges = |seed| TerrainFeature::Ledges {
            at: 1.0,
            length: 6.0,
            width: 0.3,
            step_height: 0.06,
            height: 0.12,
            seed,
        };
        let g = |seed| GroundProfile::new(0.2, &[ledges(seed)]);
        assert_eq!(g(7), g(7));
        assert_ne!(g(7), g(8));
        let list = ledges(7).ledges();
        assert!(list.len() >= 20 && list.len() <= 41, "{}", list.len());
        assert_eq!(list[0].0, 1.0);
        let profile = g(7);
        let mut before = 0.0;
        for (i, &(x, level)) in list.iter().enumerate() {
            let end = list.get(i + 1).map_or(7.0, |next| next.0);
            if i + 1 < list.len() {
                let wide = end - x;
                assert!((0.15..=0.3).contains(&wide), "ledge {i}: {wide} m wide");
            }
            assert!((0.0..=0.12).contains(&level), "ledge {i}: {level} m high");
            let edge = (level - before).abs();
            assert!(
                (0.02 - 1e-12..=0.06 + 1e-12).contains(&edge),
                "edge {i}: {edge} m"
            );
            // The profile is the ledge's level (over the floor at 0.2) across its width.
            assert_eq!(profile.height_at(0.5 * (x + end)), 0.2 + level);
            before = level;
        }
        // The ground goes both ways and uses its height.
        assert!(list.iter().any(|&(_, l)| l > 0.09), "{list:?}");
        assert!(list.windows(2).any(|w| w[1].1 < w[0].1), "{list:?}");
        // The ledges run to the end: the last starts within a ledge's width of it.
        assert!(list[list.len() - 1].0 > 7.0 - 0.3, "{list:?}");
        assert_eq!(profile.height_at(0.99), 0.2);
        assert_eq!(profile.height_at(7.01), 0.2);
        assert_eq!(profile.height_at(100.0), 0.2);
    }

    /// Features add where they overlap: a wall and rough ground on a slope,
    /// a step and a gap in the rough ground. The profile samples each
    /// feature at every other feature's breakpoints too, so between them the
    /// sum of the single features' grounds is the ground of all of them.
    #[test]
    fn overlapping_features_add_up() {
        let features = [
            TerrainFeature::Slope {
                at: 0.3,
                length: 4.0,
                angle: 20.0,
            },
            TerrainFeature::Wall {
                at: 1.3,
                height: 0.1,
                thickness: 0.2,
            },
            TerrainFeature::Rough {
                at: 2.5,
                length: 1.0,
                amplitude: 0.04,
                spacing: 0.1,
                seed: 9,
            },
            // In the rough ground's first interval, where it rises from 0.
            TerrainFeature::Step {
                at: 2.55,
                height: 0.07,
            },
            TerrainFeature::Gap {
                at: 3.23,
                width: 0.11,
                depth: 0.3,
            },
        ];
        let all = GroundProfile::new(0.2, &features);
        let each: Vec<GroundProfile> = features
            .iter()
            .map(|f| GroundProfile::new(0.0, core::slice::from_ref(f)))
            .collect();
        let mut differs = 0;
        for i in 0..=10_007 {
            let x = -0.5 + 5.0 * f64::from(i) / 10_007.0;
            let sum: f64 = 0.2 + each.iter().map(|g| g.height_at(x)).sum::<f64>();
            assert!(
                (all.height_at(x) - sum).abs() < 1e-9,
                "x = {x}: {} against {sum}",
                all.height_at(x)
            );
            if (all.height_at(x) - each[0].height_at(x) - 0.2).abs() > 1e-3 {
                differs += 1;
            }
        }
        // The other features do change the slope's ground.
        assert!(differs > 1_000, "{differs}");
    }

    /// Stairs of no depth, which only a program can build (the file reader
    /// refuses them), are one riser as high as all their steps.
    #[test]
    fn stairs_of_no_depth_are_one_riser_of_every_step() {
        let g = GroundProfile::new(
            0.0,
            &[TerrainFeature::Stairs {
                at: 1.0,
                step_height: 0.02,
                step_depth: 0.0,
                count: 5,
            }],
        );
        assert_eq!(g.height_at(0.9), 0.0);
        assert!((g.height_at(1.1) - 0.1).abs() < 1e-15);
        assert!(
            (g.height_at(1.0) - 0.1).abs() < 1e-15,
            "the top of the riser"
        );
    }

    /// Rough ground shorter than half its spacing rounds to no interval:
    /// it gets one, flat, since its two ends are zero.
    #[test]
    fn rough_ground_shorter_than_its_spacing_is_one_flat_interval() {
        let short = TerrainFeature::Rough {
            at: 1.0,
            length: 0.04,
            amplitude: 0.03,
            spacing: 0.1,
            seed: 3,
        };
        assert_eq!(short.rough_points(), 1);
        let g = GroundProfile::new(0.0, &[short]);
        assert!(g.vertices().all(|v| v.x.is_finite() && v.y.is_finite()));
        assert_eq!(g.height_at(1.02), 0.0);
    }

    /// A course of every feature kind, its vertices spread unevenly over the
    /// buckets (dense rough ground, a lone wall far off, stairs down).
    fn course() -> GroundProfile {
        GroundProfile::new(
            0.05,
            &[
                TerrainFeature::Stairs {
                    at: -2.0,
                    step_height: -0.03,
                    step_depth: 0.2,
                    count: 10,
                },
                TerrainFeature::Rough {
                    at: 1.0,
                    length: 2.0,
                    amplitude: 0.02,
                    spacing: 0.01,
                    seed: 7,
                },
                TerrainFeature::Gap {
                    at: 3.5,
                    width: 0.3,
                    depth: 0.5,
                },
                TerrainFeature::Slope {
                    at: 4.0,
                    length: 1.0,
                    angle: 20.0,
                },
                TerrainFeature::Wall {
                    at: 9.0,
                    height: 0.5,
                    thickness: 0.05,
                },
            ],
        )
    }

    /// The x values to probe: every vertex, a hair either side of it, and a
    /// fine even grid from beyond the first vertex to beyond the last.
    fn probes(g: &GroundProfile) -> Vec<f64> {
        let mut xs: Vec<f64> = g
            .vertices()
            .skip(1)
            .take(g.xs.len() - 2)
            .flat_map(|v| [v.x, v.x - 1e-9, v.x + 1e-9])
            .collect();
        let (lo, hi) = (g.xs[1] - 1.0, g.xs[g.xs.len() - 2] + 1.0);
        xs.extend((0..=40_000).map(|i| lo + (hi - lo) * f64::from(i) / 40_000.0));
        xs
    }

    /// A course 2 km long: its buckets are 2 m wide (`course`'s are 1 cm),
    /// so each holds several stairs.
    fn long_course() -> GroundProfile {
        GroundProfile::new(
            0.0,
            &[
                TerrainFeature::Stairs {
                    at: 0.0,
                    step_height: 0.02,
                    step_depth: 0.3,
                    count: 100,
                },
                TerrainFeature::Wall {
                    at: 2000.0,
                    height: 0.5,
                    thickness: 0.05,
                },
            ],
        )
    }

    #[test]
    fn the_bucket_search_finds_what_a_binary_search_finds() {
        for g in [course(), long_course()] {
            let n = g.xs.len();
            // The far ends too, and past them, where the buckets do not reach.
            let ends = [g.xs[0] - 1.0, g.xs[0], g.xs[n - 1], g.xs[n - 1] + 1.0];
            for x in probes(&g).into_iter().chain(ends) {
                assert_eq!(
                    g.first_vertex_from(x),
                    g.xs.partition_point(|&v| v < x),
                    "x = {x}"
                );
            }
        }
    }

    /// `surely_above` is the early way out of every contact test: it must
    /// never say so of a point under the surface, and it must say so of
    /// every point above the highest ground near it (or the shortcut is
    /// gone and every particle pays for the full search).
    #[test]
    fn surely_above_is_right_and_is_used() {
        let g = course();
        let highest = g.ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mut sure = 0;
        for x in probes(&g) {
            let surface = g.height_at(x);
            for dy in [-1e-6, -1e-9, 0.0, 1e-9, 1e-3, 0.02] {
                let p = Vec2::new(x, surface + dy);
                if g.surely_above(p) {
                    assert!(dy >= 0.0, "{p:?} is under the surface {surface}");
                    sure += 1;
                }
            }
            // Above the highest point of the whole course: surely above.
            assert!(g.surely_above(Vec2::new(x, highest + 1e-9)), "x = {x}");
            // Not inside the ground, whatever the shortcut says.
            assert!(
                ground_contact(&g, Vec2::new(x, surface + 1e-9)).is_none(),
                "x = {x}"
            );
        }
        // Left and right of the buckets: the flat extensions' heights.
        assert!(g.surely_above(Vec2::new(g.xs[0] - 5.0, g.ys[0])));
        assert!(!g.surely_above(Vec2::new(g.xs[0] - 5.0, g.ys[0] - 1e-9)));
        let n = g.ys.len();
        assert!(g.surely_above(Vec2::new(g.xs[n - 1] + 5.0, g.ys[n - 1])));
        assert!(!g.surely_above(Vec2::new(g.xs[n - 1] + 5.0, g.ys[n - 1] - 1e-9)));
        // Most points a millimetre or more above the surface are sure; the
        // shortcut is tight enough to be worth having.
        assert!(sure > 40_000, "{sure} sure points");
    }

    /// The distance from `p` to the nearest point of any edge, found the
    /// slow way: every edge of the profile.
    fn nearest_by_every_edge(g: &GroundProfile, p: Vec2) -> f64 {
        let mut best = f64::INFINITY;
        for e in 1..g.xs.len() {
            let a = Vec2::new(g.xs[e - 1], g.ys[e - 1]);
            let ab = Vec2::new(g.xs[e], g.ys[e]) - a;
            let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
            best = best.min((a + ab * t - p).length());
        }
        best
    }

    /// A point under the surface is pushed to the nearest point of the
    /// whole profile, however deep it is (the edges searched are only
    /// those within reach of it), and along a unit normal.
    #[test]
    fn a_point_inside_goes_to_the_nearest_point_of_the_whole_surface() {
        let g = course();
        for x in probes(&g).into_iter().step_by(7) {
            let surface = g.height_at(x);
            for dy in [1e-6, 1e-3, 0.01, 0.05, 0.3, 2.0] {
                let p = Vec2::new(x, surface - dy);
                let slow = nearest_by_every_edge(&g, p);
                if slow == 0.0 {
                    // On a vertical face: on the surface, not in it.
                    assert!(ground_contact(&g, p).is_none(), "{p:?}");
                    continue;
                }
                let c = ground_contact(&g, p).unwrap_or_else(|| panic!("{p:?} is inside"));
                assert!(
                    (c.depth - slow).abs() < 1e-12,
                    "{p:?}: {} against {slow}",
                    c.depth
                );
                assert!(c.depth <= dy + 1e-12, "{p:?}");
                assert!(((c.point - p).length() - c.depth).abs() < 1e-12, "{p:?}");
                assert!((c.normal.length() - 1.0).abs() < 1e-12, "{p:?}");
            }
        }
        // On a riser's face, below its top, a point is on the surface, not in it.
        let riser =
            g.xs.windows(2)
                .position(|w| w[0] == w[1])
                .expect("a vertical face");
        let (x, y) = (g.xs[riser], 0.5 * (g.ys[riser] + g.ys[riser + 1]));
        assert!(ground_contact(&g, Vec2::new(x, y)).is_none());
    }

    /// Past the profile's two far ends (2,000 km out), the ground goes on
    /// flat at its extensions' heights: no edge past the last is read.
    #[test]
    fn beyond_the_far_ends_the_ground_is_flat() {
        let g = course();
        let n = g.xs.len();
        for x in [g.xs[n - 1], g.xs[n - 1] + 1.0, 2.0 * g.xs[n - 1], 1e9] {
            assert_eq!(g.height_at(x), g.ys[n - 1], "x = {x}");
            assert!(ground_contact(&g, Vec2::new(x, g.ys[n - 1] + 1e-9)).is_none());
            let inside = ground_contact(&g, Vec2::new(x, g.ys[n - 1] - 0.01));
            assert!(
                inside.is_some_and(|c| (c.depth - 0.01).abs() < 1e-12),
                "x = {x}"
            );
        }
        for x in [g.xs[0], g.xs[0] - 1.0, 2.0 * g.xs[0], -1e9] {
            assert_eq!(g.height_at(x), g.ys[0], "x = {x}");
            assert!(!g.within(Vec2::new(x, g.ys[0] + 0.02), 0.01), "x = {x}");
        }
    }

    #[test]
    fn within_sees_walls_beside_and_floors_below() {
        let g = stairs(1, 0.3);
        assert!(g.within(Vec2::new(0.995, 0.1), 0.01), "beside the riser");
        assert!(!g.within(Vec2::new(0.9, 0.1), 0.01));
        assert!(
            g.within(Vec2::new(0.5, 0.005), 0.01),
            "just above the floor"
        );
        assert!(g.within(Vec2::new(1.5, -1.0), 0.01), "deep inside");
    }
}
