//! Random creatures: plausible bodies nobody named, drawn from a seeded [`SinewRng`].
//!
//! [`random_creature`] draws a body of one of a few [`BodyKind`]s (a legged
//! walker on a braced trunk, a segmented worm or caterpillar, a crab with legs
//! on both ends), writes it as creature TOML with a header saying how it was
//! made, reads it back with [`Creature::from_toml`] (the same validation as
//! `sinew check`) and keeps it only if it **stands at rest**: with the empty
//! program, after [`STAND_SECONDS`] of simulated time, the simulation is
//! stable and the centre of mass is still at least [`STAND_FRACTION`] of its
//! starting height (see [`Standing`]). A draw that fails is drawn again from
//! the same stream, at most [`MAX_ATTEMPTS`] times.
//!
//! Plausible means: every knee bends one way (a joint whose range stays on
//! one side of straight), every hip is limited, every muscle spans a joint
//! (a lift spring from hip to foot across the knee, a swing torsion spring at
//! the hip, a belly spring across each hump), feet start on the floor
//! (`y = 0`) with the body above them, masses follow the body's size
//! (about 6 kg for a body 1 m long, as the cube of the length), and
//! stiffness and damping follow the load each muscle carries, so that the
//! body holds its pose under gravity.
//!
//! The result is a pure function of the stream and the options: no clock,
//! no global random state, no hash-map iteration; numbers are written with
//! fixed decimals, so the same seed gives the same text on every machine.

use core::f64::consts::PI;
use core::fmt::Write as _;

use serde::{Deserialize, Serialize};
use sinew_rng::SinewRng;

use super::model::{Creature, bend_angle};
use crate::playback::{Playback, steps_for_seconds};
use crate::program::Program;
use crate::vec2::Vec2;

/// Fewest legs a legged body or a crab may have (`--legs`).
pub const MIN_LEGS: u32 = 2;
/// Most legs a legged body or a crab may have (`--legs`).
pub const MAX_LEGS: u32 = 8;
/// Fewest segments a segmented body may have (`--segments`).
pub const MIN_SEGMENTS: u32 = 2;
/// Most segments a segmented body may have (`--segments`).
pub const MAX_SEGMENTS: u32 = 16;
/// Smallest body length a caller may ask for, m (`--size`).
pub const MIN_SIZE: f64 = 0.1;
/// Largest body length a caller may ask for, m (`--size`).
pub const MAX_SIZE: f64 = 10.0;
/// Draws tried before [`random_creature`] gives up with [`RandomCreatureError::NoneStood`].
pub const MAX_ATTEMPTS: u32 = 20;
/// Simulated time of the standing check, s.
pub const STAND_SECONDS: f64 = 3.0;
/// Least share of its starting height the centre of mass must keep after
/// [`STAND_SECONDS`] with the empty program, `0..1`.
pub const STAND_FRACTION: f64 = 0.5;
/// Farthest the centre of mass may move along the floor in the standing
/// check, as a share of the body length, `0..1`.
pub const STAND_DRIFT: f64 = 0.1;

/// The shape of a random body.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BodyKind {
    /// One of the others, drawn at random (among those the options allow:
    /// `legs` rules out `segmented`, `segments` rules out the legged kinds).
    /// The default.
    #[default]
    Any,
    /// A braced trunk (a truss of hips below and a back above) on
    /// [`MIN_LEGS`] to [`MAX_LEGS`] legs spread along it, each of 2 or 3
    /// segments, with a head in front and sometimes a tail.
    Legged,
    /// A worm or caterpillar: a chain of humps between feet on the floor,
    /// moved by belly springs or by torsion springs that arch the humps,
    /// sometimes with waist torsion springs between the segments and claws
    /// on the feet.
    Segmented,
    /// A wide, low, braced trunk with legs fanned out at both ends, their
    /// knees held high.
    Crab,
}

impl BodyKind {
    /// Every kind, `any` first, in the order of their names on the command line.
    pub const ALL: [Self; 4] = [Self::Any, Self::Legged, Self::Segmented, Self::Crab];

    /// The kind's name, as written on the command line and in the file header.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Any => "any",
            Self::Legged => "legged",
            Self::Segmented => "segmented",
            Self::Crab => "crab",
        }
    }

    /// The kind named `name` (`legged`, `segmented`, `crab` or `any`), if any.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// `true` for the kinds that have legs (`legged`, `crab`).
    #[must_use]
    pub fn has_legs(self) -> bool {
        matches!(self, Self::Legged | Self::Crab)
    }
}

/// What to draw. Every field is optional; what is left out is drawn at random.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RandomOptions {
    /// The kind of body. Default [`BodyKind::Any`].
    pub kind: BodyKind,
    /// Number of legs of a legged body or a crab, [`MIN_LEGS`] to
    /// [`MAX_LEGS`]. Default: drawn, 2 to 6 for a legged body, 4 or 6 for a
    /// crab (a crab's legs are split between its two ends, the extra one in front).
    pub legs: Option<u32>,
    /// Number of segments of a segmented body, [`MIN_SEGMENTS`] to
    /// [`MAX_SEGMENTS`]. Default: drawn, 3 to 8.
    pub segments: Option<u32>,
    /// Body length, m: the width of the rest pose's bounding box
    /// ([`Creature::body_length`]), [`MIN_SIZE`] to [`MAX_SIZE`]. Default:
    /// drawn, 0.3 to 1.2 m for a legged body or a crab, 0.3 to 1.5 m for a
    /// segmented body. Met to within 0.1 mm (positions are written to 0.1 mm).
    pub size: Option<f64>,
}

/// Why [`random_creature`] made nothing.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RandomCreatureError {
    /// `legs` out of range.
    #[error("legs must be a whole number from {MIN_LEGS} to {MAX_LEGS}, not {0}")]
    Legs(u32),
    /// `segments` out of range.
    #[error("segments must be a whole number from {MIN_SEGMENTS} to {MAX_SEGMENTS}, not {0}")]
    Segments(u32),
    /// `size` out of range or not finite.
    #[error("size must be a body length from {MIN_SIZE} to {MAX_SIZE} m, not {0}")]
    Size(f64),
    /// An option that the kind of body does not have.
    #[error("{option} does not apply to a {kind} body")]
    DoesNotApply {
        /// The option's name (`legs` or `segments`).
        option: &'static str,
        /// The kind asked for (its [`BodyKind::name`]).
        kind: &'static str,
    },
    /// `legs` and `segments` together: no kind has both.
    #[error("legs and segments together fit no kind of body")]
    LegsAndSegments,
    /// Every draw failed the standing check.
    #[error("none of {attempts} draws stood at rest and stayed stable")]
    NoneStood {
        /// Draws tried ([`MAX_ATTEMPTS`]).
        attempts: u32,
    },
    /// A drawn body failed validation: a bug in the generator, never bad input.
    #[error("the generator drew an invalid creature (a bug): {0}")]
    Invalid(String),
}

impl RandomOptions {
    /// Checks every option's range and that the options fit the kind.
    ///
    /// # Errors
    /// The first option that is out of range or does not apply.
    pub fn validate(&self) -> Result<(), RandomCreatureError> {
        if let Some(legs) = self.legs
            && !(MIN_LEGS..=MAX_LEGS).contains(&legs)
        {
            return Err(RandomCreatureError::Legs(legs));
        }
        if let Some(segments) = self.segments
            && !(MIN_SEGMENTS..=MAX_SEGMENTS).contains(&segments)
        {
            return Err(RandomCreatureError::Segments(segments));
        }
        if let Some(size) = self.size
            && !(size.is_finite() && (MIN_SIZE..=MAX_SIZE).contains(&size))
        {
            return Err(RandomCreatureError::Size(size));
        }
        match self.kind {
            BodyKind::Any if self.legs.is_some() && self.segments.is_some() => {
                Err(RandomCreatureError::LegsAndSegments)
            }
            BodyKind::Segmented if self.legs.is_some() => Err(RandomCreatureError::DoesNotApply {
                option: "legs",
                kind: self.kind.name(),
            }),
            BodyKind::Legged | BodyKind::Crab if self.segments.is_some() => {
                Err(RandomCreatureError::DoesNotApply {
                    option: "segments",
                    kind: self.kind.name(),
                })
            }
            _ => Ok(()),
        }
    }

    /// The options as `sinew creature random` flags (those that are set), e.g. `--kind legged --legs 4`.
    #[must_use]
    pub fn to_flags(&self) -> String {
        let mut flags = format!("--kind {}", self.kind.name());
        if let Some(legs) = self.legs {
            let _ = write!(flags, " --legs {legs}");
        }
        if let Some(segments) = self.segments {
            let _ = write!(flags, " --segments {segments}");
        }
        if let Some(size) = self.size {
            let _ = write!(flags, " --size {size}");
        }
        flags
    }
}

/// How the muscles of a segmented body are made.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SegmentMuscles {
    /// A belly spring from foot to foot under each hump.
    Springs,
    /// A torsion spring at the top of each hump that arches or flattens it.
    Torsion,
}

/// Which feet of a segmented body carry claws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SegmentClaws {
    /// No claws.
    None,
    /// The tail foot and the head foot (an inchworm's grip).
    Ends,
    /// Every foot (a caterpillar's prolegs).
    All,
}

/// What was drawn: the body's plan, from which its parts and op-codes follow.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyPlan {
    /// The kind drawn (never [`BodyKind::Any`]).
    pub kind: BodyKind,
    /// Legs (legged, crab), else 0. Each leg has one swing torsion spring
    /// and `leg_segments - 1` springs (a lift spring, and a hock spring on a
    /// 3-segment leg).
    pub legs: u32,
    /// Bones per leg, 2 or 3 (legged, crab), else 0.
    pub leg_segments: u32,
    /// Segments (humps) of a segmented body, else 0.
    pub segments: u32,
    /// The muscles of a segmented body (`None` for the legged kinds).
    pub segment_muscles: Option<SegmentMuscles>,
    /// Waist torsion springs between the segments of a segmented body
    /// (one at each inner foot, `segments - 1`).
    pub waist: bool,
    /// The claws of a segmented body (`None` for the legged kinds).
    pub claws: Option<SegmentClaws>,
    /// A tail behind the trunk (legged only).
    pub tail: bool,
    /// Body length, m (the rest pose's bounding-box width).
    pub size: f64,
    /// Total mass, kg.
    pub mass: f64,
}

impl BodyPlan {
    /// Springs the body has.
    #[must_use]
    pub fn spring_count(&self) -> u32 {
        match self.kind {
            BodyKind::Segmented => match self.segment_muscles {
                Some(SegmentMuscles::Springs) => self.segments,
                _ => 0,
            },
            _ => self.legs * (self.leg_segments - 1),
        }
    }

    /// Torsion springs the body has.
    #[must_use]
    pub fn torsion_spring_count(&self) -> u32 {
        match self.kind {
            BodyKind::Segmented => {
                let humps = match self.segment_muscles {
                    Some(SegmentMuscles::Torsion) => self.segments,
                    _ => 0,
                };
                humps + if self.waist { self.segments - 1 } else { 0 }
            }
            _ => self.legs,
        }
    }

    /// Claws the body has.
    #[must_use]
    pub fn claw_count(&self) -> u32 {
        match self.claws {
            Some(SegmentClaws::Ends) => 2,
            Some(SegmentClaws::All) => self.segments + 1,
            _ => 0,
        }
    }

    /// Valid op-codes: `3 × springs + 3 × torsion springs + 2 × claws` (no senses).
    #[must_use]
    pub fn opcode_count(&self) -> u32 {
        3 * self.spring_count() + 3 * self.torsion_spring_count() + 2 * self.claw_count()
    }
}

/// How a body fared in the standing check ([`standing`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Standing {
    /// The simulation stayed stable for the whole check.
    pub stable: bool,
    /// Height of the centre of mass at the start, m.
    pub start_height: f64,
    /// Height of the centre of mass at the end, m.
    pub end_height: f64,
    /// Fastest particle at the end, m/s.
    pub end_speed: f64,
    /// How far the centre of mass moved along the floor, m (positive to the right).
    pub drift: f64,
    /// The body length, m ([`Creature::body_length`]).
    pub body_length: f64,
}

impl Standing {
    /// `true` when stable, the centre of mass kept at least
    /// [`STAND_FRACTION`] of its starting height, and it moved along the
    /// floor by at most [`STAND_DRIFT`] of the body length (standing still
    /// is not crawling).
    #[must_use]
    pub fn stands(&self) -> bool {
        self.stable
            && self.end_height >= STAND_FRACTION * self.start_height
            && self.drift.abs() <= STAND_DRIFT * self.body_length
    }
}

/// Plays the empty program on `creature` for `seconds` and reports how it stood.
#[must_use]
pub fn standing(creature: &Creature, seconds: f64) -> Standing {
    let mut playback = Playback::new(creature, &Program::new(Vec::new(), false));
    let ground = creature.world().ground;
    let start = playback.simulation().center_of_mass();
    playback.run_steps(steps_for_seconds(seconds, creature.simulation().physics_hz));
    let report = playback.report();
    let end_speed = playback
        .simulation()
        .velocities()
        .map(Vec2::length)
        .fold(0.0, f64::max);
    Standing {
        stable: !report.unstable,
        start_height: start.y - ground,
        end_height: report.final_center_of_mass.y - ground,
        end_speed,
        drift: report.final_center_of_mass.x - start.x,
        body_length: creature.body_length(),
    }
}

/// A random creature: its file text, the creature read from it, and what was drawn.
#[derive(Clone, Debug)]
pub struct RandomCreature {
    /// The creature file (TOML), with a comment header saying how it was made.
    pub text: String,
    /// The creature read back from [`text`](Self::text) with [`Creature::from_toml`].
    pub creature: Creature,
    /// What was drawn.
    pub plan: BodyPlan,
    /// The draw that stood, counted from 1 (at most [`MAX_ATTEMPTS`]).
    pub attempt: u32,
    /// Its standing check.
    pub standing: Standing,
}

/// Draws a random creature from `rng` with `options`.
///
/// The header of the text gives the options; [`random_creature_from_seed`]
/// also gives the seed, so that `sinew creature random` reproduces it.
///
/// # Errors
/// [`RandomCreatureError`] when an option is out of range or does not fit the
/// kind, or when no draw of [`MAX_ATTEMPTS`] stood.
pub fn random_creature(
    rng: &mut SinewRng,
    options: &RandomOptions,
) -> Result<RandomCreature, RandomCreatureError> {
    generate(rng, options, None)
}

/// Draws a random creature from a new [`SinewRng::from_seed`]`(seed)`: what
/// `sinew creature random --seed SEED` prints. Its header names the seed and
/// the options, and its name is `random-KIND-SEED`.
///
/// # Errors
/// As [`random_creature`].
pub fn random_creature_from_seed(
    seed: u64,
    options: &RandomOptions,
) -> Result<RandomCreature, RandomCreatureError> {
    generate(&mut SinewRng::from_seed(seed), options, Some(seed))
}

fn generate(
    rng: &mut SinewRng,
    options: &RandomOptions,
    seed: Option<u64>,
) -> Result<RandomCreature, RandomCreatureError> {
    options.validate()?;
    let kind = match options.kind {
        BodyKind::Any => {
            let allowed: &[BodyKind] = if options.legs.is_some() {
                &[BodyKind::Legged, BodyKind::Crab]
            } else if options.segments.is_some() {
                &[BodyKind::Segmented]
            } else {
                &[BodyKind::Legged, BodyKind::Segmented, BodyKind::Crab]
            };
            allowed[rng.index(allowed.len())]
        }
        kind => kind,
    };
    let name = match seed {
        Some(seed) => format!("random-{}-{seed}", kind.name()),
        None => format!("random-{}", kind.name()),
    };
    for attempt in 1..=MAX_ATTEMPTS {
        let (plan, body) = match kind {
            BodyKind::Segmented => segmented(rng, options),
            BodyKind::Crab => legged(rng, options, true),
            _ => legged(rng, options, false),
        };
        let header = header(seed, options, &plan, attempt);
        let text = body.to_toml(&header, &name);
        let creature =
            Creature::from_toml(&text).map_err(|e| RandomCreatureError::Invalid(e.to_string()))?;
        let standing = standing(&creature, STAND_SECONDS);
        if standing.stands() {
            return Ok(RandomCreature {
                text,
                creature,
                plan,
                attempt,
                standing,
            });
        }
    }
    Err(RandomCreatureError::NoneStood {
        attempts: MAX_ATTEMPTS,
    })
}

fn header(seed: Option<u64>, options: &RandomOptions, plan: &BodyPlan, attempt: u32) -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "# A random {} body, drawn by sinew's generator.",
        plan.kind.name()
    );
    match seed {
        Some(seed) => {
            let _ = writeln!(
                h,
                "# Made with: sinew creature random --seed {seed} {}",
                options.to_flags()
            );
        }
        None => {
            let _ = writeln!(
                h,
                "# Made from a caller's random stream with options: {}",
                options.to_flags()
            );
        }
    }
    let what = match plan.kind {
        BodyKind::Segmented => {
            let muscles = match plan.segment_muscles {
                Some(SegmentMuscles::Torsion) => "hump torsion springs",
                _ => "belly springs",
            };
            let claws = match plan.claws {
                Some(SegmentClaws::All) => ", a claw on every foot",
                Some(SegmentClaws::Ends) => ", claws on the end feet",
                _ => "",
            };
            let waist = if plan.waist {
                ", waist torsion springs"
            } else {
                ""
            };
            format!("{} segments, {muscles}{waist}{claws}", plan.segments)
        }
        _ => format!(
            "{} legs of {} segments{}",
            plan.legs,
            plan.leg_segments,
            if plan.tail { ", a tail" } else { "" }
        ),
    };
    let _ = writeln!(
        h,
        "# Drawn: {what}; body length {:.3} m, mass {:.3} kg; draw {attempt}.",
        plan.size, plan.mass
    );
    let _ = writeln!(
        h,
        "# It stands at rest with the empty program; op-codes: {} (sinew check lists them).",
        plan.opcode_count()
    );
    h
}

// ---------------------------------------------------------------------------
// Drawing helpers
// ---------------------------------------------------------------------------

const GRAVITY: f64 = 9.81;
/// Mass of a body 1 m long, kg (mass goes as the cube of the length).
const DENSITY: f64 = 6.0;
/// The physics step the damping caps assume, s (the default 500 Hz).
const DT: f64 = 1.0 / 500.0;
/// Largest damping per step relative to the lightest end's mass.
const DAMPING_CAP: f64 = 0.5;
/// Hip torsion stiffness per leg, in units of the leg's load times its length.
const SWING: f64 = 8.0;
/// Damping of every torsion spring, as a share of critical.
const TORSION_DAMPING: f64 = 1.0;

fn uniform(rng: &mut SinewRng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.unit()
}

/// Rounds to 0.1 mm, the precision positions are written with.
fn round4(x: f64) -> f64 {
    let r = libm::round(x * 1e4) / 1e4;
    if r == 0.0 { 0.0 } else { r }
}

/// Four significant figures, for stiffness, damping and masses.
fn sig4(x: f64) -> String {
    if x == 0.0 {
        return "0.0".to_owned();
    }
    let magnitude = libm::floor(libm::log10(x.abs()));
    let decimals = (3.0 - magnitude).clamp(1.0, 12.0) as usize;
    format!("{x:.decimals$}")
}

fn degrees(radians: f64) -> f64 {
    radians * 180.0 / PI
}

/// The limits of a knee that bends one way: from nearly straight to folded
/// further than at rest, never through straight. `rest` in radians, result in degrees.
fn one_way(rest: f64, fold: f64) -> (f64, f64) {
    let r = degrees(rest);
    if r >= 0.0 {
        (2.0_f64.min(r), (r + fold).min(170.0))
    } else {
        ((r - fold).max(-170.0), (-2.0_f64).max(r))
    }
}

/// Limits `swing` degrees either side of `rest` (radians), within ±179°.
fn either_way(rest: f64, swing: f64) -> (f64, f64) {
    let r = degrees(rest);
    ((r - swing).max(-179.0), (r + swing).min(179.0))
}

// ---------------------------------------------------------------------------
// The body under construction, and its TOML
// ---------------------------------------------------------------------------

struct Part {
    name: String,
    position: Vec2,
    mass: f64,
}

struct JointLine {
    particles: [usize; 3],
    min: f64,
    max: f64,
}

struct SpringLine {
    name: String,
    between: [usize; 2],
    stiffness: f64,
    damping: f64,
    contracted: f64,
    stretched: f64,
}

struct TorsionLine {
    name: String,
    particles: [usize; 3],
    stiffness: f64,
    damping: f64,
    contracted: f64,
    stretched: f64,
}

/// A body being drawn: parts in file order, each group with its comment.
#[derive(Default)]
struct Body {
    particles: Vec<Part>,
    bones: Vec<[usize; 2]>,
    joints: Vec<(String, Vec<JointLine>)>,
    springs: Vec<(String, Vec<SpringLine>)>,
    torsions: Vec<(String, Vec<TorsionLine>)>,
    claws: Vec<usize>,
    particle_comment: String,
    bone_comment: String,
}

impl Body {
    fn particle(&mut self, name: String, position: Vec2) -> usize {
        self.particles.push(Part {
            name,
            position,
            mass: 0.0,
        });
        self.particles.len() - 1
    }

    fn pos(&self, i: usize) -> Vec2 {
        self.particles[i].position
    }

    fn dist(&self, a: usize, b: usize) -> f64 {
        (self.pos(a) - self.pos(b)).length()
    }

    fn bend(&self, [a, b, c]: [usize; 3]) -> f64 {
        bend_angle(self.pos(a), self.pos(b), self.pos(c))
    }

    /// Scales every position about the origin so that the bounding box is
    /// `size` wide, shifted so that it starts at x = 0, rounded to 0.1 mm.
    fn fit_to(&mut self, size: f64) {
        let (lo, hi) = self
            .particles
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.position.x), hi.max(p.position.x))
            });
        let scale = size / (hi - lo);
        for p in &mut self.particles {
            p.position = Vec2::new(
                round4((p.position.x - lo) * scale),
                round4(p.position.y * scale),
            );
        }
    }

    /// A spring's damping: `ratio` of critical for `mass`, capped for the lighter end.
    fn spring_damping(&self, [a, b]: [usize; 2], stiffness: f64, mass: f64, ratio: f64) -> f64 {
        let lightest = self.particles[a].mass.min(self.particles[b].mass);
        (ratio * 2.0 * libm::sqrt(stiffness * mass)).min(DAMPING_CAP * lightest / DT)
    }

    /// A torsion spring's damping, likewise, over the shorter arm.
    fn torsion_damping(&self, [a, b, c]: [usize; 3], stiffness: f64, inertia: f64) -> f64 {
        let arm = self.dist(a, b).min(self.dist(b, c));
        let lightest = self.particles[a].mass.min(self.particles[c].mass);
        (TORSION_DAMPING * 2.0 * libm::sqrt(stiffness * inertia))
            .min(DAMPING_CAP * lightest * arm * arm / DT)
    }

    fn to_toml(&self, header: &str, name: &str) -> String {
        let mut t = String::new();
        t.push_str(header);
        let _ = writeln!(t, "\nname = \"{name}\"\n");
        let _ = writeln!(t, "# --- {} ---\n", self.particle_comment);
        for p in &self.particles {
            let _ = writeln!(
                t,
                "[[particle]]\nname = \"{}\"\nposition = [{:.4}, {:.4}]\nmass = {}\n",
                p.name,
                p.position.x,
                p.position.y,
                sig4(p.mass)
            );
        }
        let _ = writeln!(t, "# --- {} ---\n", self.bone_comment);
        for [a, b] in &self.bones {
            let _ = writeln!(
                t,
                "[[bone]]\nbetween = [\"{}\", \"{}\"]\n",
                self.particles[*a].name, self.particles[*b].name
            );
        }
        for (comment, joints) in &self.joints {
            let _ = writeln!(t, "# --- {comment} ---\n");
            for j in joints {
                let [a, b, c] = j.particles.map(|i| self.particles[i].name.as_str());
                let _ = writeln!(
                    t,
                    "[[joint]]\nparticles = [\"{a}\", \"{b}\", \"{c}\"]\nmin_angle = {:.1}\nmax_angle = {:.1}\n",
                    j.min, j.max
                );
            }
        }
        for (comment, springs) in &self.springs {
            let _ = writeln!(t, "# --- {comment} ---\n");
            for s in springs {
                let [a, b] = s.between.map(|i| self.particles[i].name.as_str());
                let _ = writeln!(
                    t,
                    "[[spring]]\nname = \"{}\"\nbetween = [\"{a}\", \"{b}\"]\nstiffness = {}\ndamping = {}\ncontracted = {:.2}\nstretched = {:.2}\n",
                    s.name,
                    sig4(s.stiffness),
                    sig4(s.damping),
                    s.contracted,
                    s.stretched
                );
            }
        }
        for (comment, torsions) in &self.torsions {
            let _ = writeln!(t, "# --- {comment} ---\n");
            for s in torsions {
                let [a, b, c] = s.particles.map(|i| self.particles[i].name.as_str());
                let _ = writeln!(
                    t,
                    "[[torsion_spring]]\nname = \"{}\"\nparticles = [\"{a}\", \"{b}\", \"{c}\"]\nstiffness = {}\ndamping = {}\ncontracted_angle = {:.1}\nstretched_angle = {:.1}\n",
                    s.name,
                    sig4(s.stiffness),
                    sig4(s.damping),
                    s.contracted,
                    s.stretched
                );
            }
        }
        if !self.claws.is_empty() {
            let _ = writeln!(t, "# --- claws ---\n");
            for &c in &self.claws {
                let n = &self.particles[c].name;
                let _ = writeln!(
                    t,
                    "[[claw]]\nname = \"claw_{}\"\nparticle = \"{n}\"\n",
                    n.trim_start_matches("foot_")
                );
            }
        }
        while t.ends_with("\n\n") {
            t.pop();
        }
        t
    }
}

// ---------------------------------------------------------------------------
// Legged bodies and crabs
// ---------------------------------------------------------------------------

/// One leg's particles from hip to foot (knee, and ankle on a 3-segment leg).
struct Leg {
    hip: usize,
    /// The trunk particle the hip's angle is measured from.
    reference: usize,
    knee: usize,
    ankle: Option<usize>,
    foot: usize,
    label: String,
}

#[allow(clippy::too_many_lines)]
fn legged(rng: &mut SinewRng, options: &RandomOptions, crab: bool) -> (BodyPlan, Body) {
    let legs = options.legs.unwrap_or_else(|| {
        if crab {
            2 * rng.range_inclusive(2, 3) as u32
        } else {
            rng.range_inclusive(2, 6) as u32
        }
    });
    let size = options.size.unwrap_or_else(|| uniform(rng, 0.3, 1.2));
    let leg_segments = rng.range_inclusive(2, 3) as u32;
    let mut body = Body::default();
    let mut legs_out: Vec<Leg> = Vec::new();
    let mut tail = false;
    let mut head = None;
    let mut tail_index = None;

    // The trunk: stations along x, each a hip below and a back above. Drawn
    // with the trunk 1 long and scaled to `size` at the end.
    let stations = if crab { 3 } else { legs.max(2) as usize };
    let trunk_height = if crab {
        uniform(rng, 0.12, 0.22)
    } else {
        uniform(rng, 0.12, 0.25)
    };
    let hip_height = if crab {
        uniform(rng, 0.25, 0.45)
    } else {
        uniform(rng, 0.35, 0.8)
    };
    let mut hips = Vec::new();
    let mut backs = Vec::new();
    let station_name = |i: usize| -> String {
        if crab {
            ["rear", "mid", "front"][i].to_owned()
        } else {
            format!("{}", i + 1)
        }
    };
    for i in 0..stations {
        let x = i as f64 / (stations - 1) as f64;
        hips.push(body.particle(format!("hip_{}", station_name(i)), Vec2::new(x, hip_height)));
        backs.push(body.particle(
            format!("back_{}", station_name(i)),
            Vec2::new(x, hip_height + trunk_height),
        ));
    }
    if !crab {
        let h = body.particle(
            "head".to_owned(),
            Vec2::new(
                1.0 + uniform(rng, 0.08, 0.22),
                hip_height + trunk_height * uniform(rng, 0.4, 1.3),
            ),
        );
        head = Some(h);
        tail = rng.chance(0.5);
        if tail {
            tail_index = Some(body.particle(
                "tail".to_owned(),
                Vec2::new(
                    -uniform(rng, 0.1, 0.3),
                    hip_height + trunk_height * uniform(rng, 0.2, 1.0),
                ),
            ));
        }
    }

    // The legs.
    let knee_forward = rng.chance(0.5);
    let splay = uniform(rng, 0.1, 0.4);
    let bend = uniform(rng, 0.12, 0.25);
    if crab {
        let rear = legs / 2;
        let front = legs - rear;
        let mut number = 0;
        for (end, count, out) in [(0usize, rear, -1.0), (2usize, front, 1.0)] {
            let hip = hips[end];
            let reference = hips[1];
            let hx = body.pos(hip).x;
            let knee_rise = uniform(rng, 0.25, 0.6) * hip_height;
            for j in 0..count {
                number += 1;
                let label = format!("{number}");
                let fan = if count == 1 {
                    0.5
                } else {
                    f64::from(j) / f64::from(count - 1)
                };
                let reach = hip_height * (0.6 + 0.8 * fan) * uniform(rng, 0.9, 1.1);
                let foot_x = hx + out * reach;
                let knee = body.particle(
                    format!("knee_{label}"),
                    Vec2::new(
                        hx + out * reach * 0.45,
                        hip_height + knee_rise * (1.0 - 0.3 * fan),
                    ),
                );
                let ankle = (leg_segments == 3).then(|| {
                    body.particle(
                        format!("ankle_{label}"),
                        Vec2::new(hx + out * reach * 0.85, hip_height * 0.55),
                    )
                });
                let foot = body.particle(format!("foot_{label}"), Vec2::new(foot_x, 0.0));
                legs_out.push(Leg {
                    hip,
                    reference,
                    knee,
                    ankle,
                    foot,
                    label,
                });
            }
        }
    } else {
        for i in 0..legs as usize {
            let label = format!("{}", i + 1);
            let hip = hips[i];
            let hp = body.pos(hip);
            let t = if legs == 1 {
                0.5
            } else {
                i as f64 / f64::from(legs - 1)
            };
            let dx = splay * hip_height * (2.0 * t - 1.0) + uniform(rng, -0.03, 0.03);
            let foot_p = Vec2::new(hp.x + dx, 0.0);
            let along = foot_p - hp;
            let d = along.length();
            // Counter-clockwise normal of hip -> foot: forward for a leg straight down.
            let normal = Vec2::new(-along.y, along.x) * (1.0 / d);
            let side = if knee_forward { 1.0 } else { -1.0 };
            let (knee, ankle) = if leg_segments == 2 {
                let k = hp + along * 0.5 + normal * (side * bend * d);
                (body.particle(format!("knee_{label}"), k), None)
            } else {
                let k = hp + along * (1.0 / 3.0) + normal * (side * bend * d);
                let a = hp + along * (2.0 / 3.0) - normal * (side * bend * d);
                let knee = body.particle(format!("knee_{label}"), k);
                (knee, Some(body.particle(format!("ankle_{label}"), a)))
            };
            let foot = body.particle(format!("foot_{label}"), foot_p);
            legs_out.push(Leg {
                hip,
                reference: backs[i],
                knee,
                ankle,
                foot,
                label,
            });
        }
    }
    body.fit_to(size);

    // Masses: 70 % in the trunk (a head 10 %, a tail 5 %), 30 % in the legs.
    let mass = DENSITY * size * size * size * uniform(rng, 0.6, 1.5);
    let leg_mass = 0.3 * mass / f64::from(legs);
    let mut trunk_mass = 0.7 * mass;
    if let Some(h) = head {
        body.particles[h].mass = 0.1 * mass;
        trunk_mass -= 0.1 * mass;
    }
    if let Some(t) = tail_index {
        body.particles[t].mass = 0.05 * mass;
        trunk_mass -= 0.05 * mass;
    }
    for &i in hips.iter().chain(&backs) {
        body.particles[i].mass = trunk_mass / (2 * stations) as f64;
    }
    for leg in &legs_out {
        match leg.ankle {
            None => {
                body.particles[leg.knee].mass = 0.55 * leg_mass;
                body.particles[leg.foot].mass = 0.45 * leg_mass;
            }
            Some(a) => {
                body.particles[leg.knee].mass = 0.4 * leg_mass;
                body.particles[a].mass = 0.3 * leg_mass;
                body.particles[leg.foot].mass = 0.3 * leg_mass;
            }
        }
    }

    // Bones: the trunk truss, head and tail, the legs.
    for i in 0..stations {
        body.bones.push([hips[i], backs[i]]);
        if i + 1 < stations {
            body.bones.push([hips[i], hips[i + 1]]);
            body.bones.push([backs[i], backs[i + 1]]);
            body.bones.push([hips[i], backs[i + 1]]);
            body.bones.push([backs[i], hips[i + 1]]);
        }
    }
    if let Some(h) = head {
        let last = stations - 1;
        body.bones.push([hips[last], h]);
        body.bones.push([backs[last], h]);
    }
    if let Some(t) = tail_index {
        body.bones.push([t, hips[0]]);
        body.bones.push([t, backs[0]]);
    }
    for leg in &legs_out {
        match leg.ankle {
            None => {
                body.bones.push([leg.hip, leg.knee]);
                body.bones.push([leg.knee, leg.foot]);
            }
            Some(a) => {
                body.bones.push([leg.hip, leg.knee]);
                body.bones.push([leg.knee, a]);
                body.bones.push([a, leg.foot]);
            }
        }
    }

    // Joints: knees (and ankles) bend one way; hips swing at most 40° from rest.
    let fold = uniform(rng, 40.0, 70.0);
    let mut knees = Vec::new();
    let mut hip_joints = Vec::new();
    for leg in &legs_out {
        let below = leg.ankle.unwrap_or(leg.foot);
        let k = [leg.hip, leg.knee, below];
        let (min, max) = one_way(body.bend(k), fold);
        knees.push(JointLine {
            particles: k,
            min,
            max,
        });
        if let Some(a) = leg.ankle {
            let k = [leg.knee, a, leg.foot];
            let (min, max) = one_way(body.bend(k), fold);
            knees.push(JointLine {
                particles: k,
                min,
                max,
            });
        }
        let h = [leg.reference, leg.hip, leg.knee];
        let (min, max) = either_way(body.bend(h), 40.0);
        hip_joints.push(JointLine {
            particles: h,
            min,
            max,
        });
    }
    let knee_word = if leg_segments == 3 {
        "knees and ankles bend one way only, never through straight"
    } else {
        "knees bend one way only, never through straight"
    };
    body.joints.push((knee_word.to_owned(), knees));
    body.joints.push((
        "hips: each thigh swings at most 40 deg either way from rest".to_owned(),
        hip_joints,
    ));

    // Muscles, scaled to each leg's share of the weight.
    let load = mass * GRAVITY / f64::from(legs);
    let carried = mass / f64::from(legs);
    let lift_contracted = uniform(rng, 0.6, 0.8);
    let lift_stretched = uniform(rng, 1.1, 1.25);
    let swing = uniform(rng, 15.0, 30.0);
    let mut lifts = Vec::new();
    let mut hocks = Vec::new();
    let mut swings = Vec::new();
    for leg in &legs_out {
        let between = [leg.hip, leg.foot];
        let d = body.dist(leg.hip, leg.foot);
        let stiffness = 40.0 * load / d;
        lifts.push(SpringLine {
            name: format!("lift_{}", leg.label),
            between,
            stiffness,
            damping: body.spring_damping(between, stiffness, carried, 0.4),
            contracted: lift_contracted,
            stretched: lift_stretched,
        });
        if leg.ankle.is_some() {
            let between = [leg.knee, leg.foot];
            let d = body.dist(leg.knee, leg.foot);
            let stiffness = 40.0 * load / d;
            hocks.push(SpringLine {
                name: format!("hock_{}", leg.label),
                between,
                stiffness,
                damping: body.spring_damping(between, stiffness, carried, 0.4),
                contracted: lift_contracted,
                stretched: lift_stretched,
            });
        }
        let p = [leg.reference, leg.hip, leg.knee];
        let rest = degrees(body.bend(p));
        let stiffness = SWING * load * d;
        swings.push(TorsionLine {
            name: format!("swing_{}", leg.label),
            particles: p,
            stiffness,
            damping: body.torsion_damping(p, stiffness, carried * d * d),
            contracted: rest - swing,
            stretched: rest + swing,
        });
    }
    body.springs.push((
        format!(
            "lift muscles, hip to foot: contract ({lift_contracted:.2} x rest) folds the leg, stretch opens it"
        ),
        lifts,
    ));
    if !hocks.is_empty() {
        body.springs.push((
            "hock muscles, knee to foot: contract folds the ankle, stretch opens it".to_owned(),
            hocks,
        ));
    }
    body.torsions.push((
        format!(
            "swing muscles at the hips: contract turns the thigh {swing:.0} deg clockwise, stretch counter-clockwise"
        ),
        swings,
    ));
    body.particle_comment = if crab {
        "a low, wide trunk (hips below, a back above) and legs fanned out at both ends, knees high"
            .to_owned()
    } else {
        "the trunk (hips below, a back above), a head in front, the legs: hip, knee, foot on the floor"
            .to_owned()
    };
    body.bone_comment =
        "the trunk truss (chains, uprights and both diagonals of each bay), then the legs"
            .to_owned();
    let plan = BodyPlan {
        kind: if crab {
            BodyKind::Crab
        } else {
            BodyKind::Legged
        },
        legs,
        leg_segments,
        segments: 0,
        segment_muscles: None,
        waist: false,
        claws: None,
        tail,
        size,
        mass: body.particles.iter().map(|p| p.mass).sum(),
    };
    (plan, body)
}

// ---------------------------------------------------------------------------
// Segmented bodies
// ---------------------------------------------------------------------------

fn segmented(rng: &mut SinewRng, options: &RandomOptions) -> (BodyPlan, Body) {
    let segments = options
        .segments
        .unwrap_or_else(|| rng.range_inclusive(3, 8) as u32);
    let size = options.size.unwrap_or_else(|| uniform(rng, 0.3, 1.5));
    let n = segments as usize;
    let muscles = if rng.chance(0.5) {
        SegmentMuscles::Springs
    } else {
        SegmentMuscles::Torsion
    };
    let waist = rng.chance(0.5);
    let claws = match rng.index(3) {
        0 => SegmentClaws::None,
        1 => SegmentClaws::Ends,
        _ => SegmentClaws::All,
    };
    let hump = uniform(rng, 0.15, 0.5);
    let mut body = Body::default();
    let feet: Vec<usize> = (0..=n)
        .map(|i| body.particle(format!("foot_{i}"), Vec2::new(i as f64, 0.0)))
        .collect();
    let humps: Vec<usize> = (0..n)
        .map(|i| {
            body.particle(
                format!("hump_{}", i + 1),
                Vec2::new(i as f64 + 0.5, hump * uniform(rng, 0.85, 1.15)),
            )
        })
        .collect();
    body.fit_to(size);
    let mass = DENSITY * size * size * size * uniform(rng, 0.6, 1.5);
    let each = mass / (2 * n + 1) as f64;
    for p in &mut body.particles {
        p.mass = each;
    }
    for i in 0..n {
        body.bones.push([feet[i], humps[i]]);
        body.bones.push([humps[i], feet[i + 1]]);
    }
    let fold = uniform(rng, 30.0, 60.0);
    let arches = (0..n)
        .map(|i| {
            let p = [feet[i], humps[i], feet[i + 1]];
            let rest = degrees(body.bend(p));
            JointLine {
                particles: p,
                min: (rest - fold).max(-170.0),
                max: -10.0_f64.max(rest),
            }
        })
        .collect();
    body.joints.push((
        "humps stay arched: a contracted muscle always buckles a hump upwards".to_owned(),
        arches,
    ));
    let spine = (1..n)
        .map(|i| {
            let p = [humps[i - 1], feet[i], humps[i]];
            let (min, max) = either_way(body.bend(p), 50.0);
            JointLine {
                particles: p,
                min,
                max,
            }
        })
        .collect();
    if n > 1 {
        body.joints.push((
            "between segments the body bends at most 50 deg either way".to_owned(),
            spine,
        ));
    }
    let load = mass * GRAVITY / n as f64;
    let carried = mass / n as f64;
    let seg_len = size / n as f64;
    let contracted = uniform(rng, 0.5, 0.7);
    let stretched = uniform(rng, 1.15, 1.3);
    match muscles {
        SegmentMuscles::Springs => {
            let bellies = (0..n)
                .map(|i| {
                    let between = [feet[i], feet[i + 1]];
                    let stiffness = 15.0 * load / seg_len;
                    SpringLine {
                        name: format!("belly_{}", i + 1),
                        between,
                        stiffness,
                        damping: body.spring_damping(between, stiffness, carried, 0.4),
                        contracted,
                        stretched,
                    }
                })
                .collect();
            body.springs.push((
                format!("belly muscles, foot to foot under each hump: contract ({contracted:.2} x rest) pulls the feet together"),
                bellies,
            ));
        }
        SegmentMuscles::Torsion => {
            let swing = uniform(rng, 20.0, 35.0);
            let arch = (0..n)
                .map(|i| {
                    let p = [feet[i], humps[i], feet[i + 1]];
                    let rest = degrees(body.bend(p));
                    let stiffness = 2.0 * load * seg_len;
                    TorsionLine {
                        name: format!("arch_{}", i + 1),
                        particles: p,
                        stiffness,
                        damping: body.torsion_damping(p, stiffness, carried * seg_len * seg_len),
                        contracted: (rest - swing).max(-170.0),
                        stretched: (rest + swing).min(-5.0),
                    }
                })
                .collect();
            body.torsions.push((
                format!("arch muscles at the top of each hump: contract arches it ({swing:.0} deg), pulling the feet together; stretch flattens it"),
                arch,
            ));
        }
    }
    if waist {
        let swing = uniform(rng, 15.0, 30.0);
        let waists = (1..n)
            .map(|i| {
                let p = [humps[i - 1], feet[i], humps[i]];
                let rest = degrees(body.bend(p));
                let stiffness = 3.0 * load * seg_len;
                TorsionLine {
                    name: format!("waist_{i}"),
                    particles: p,
                    stiffness,
                    damping: body.torsion_damping(p, stiffness, carried * seg_len * seg_len),
                    contracted: rest - swing,
                    stretched: rest + swing,
                }
            })
            .collect();
        if n > 1 {
            body.torsions.push((
                format!("waist muscles at the inner feet: bend the body {swing:.0} deg between segments, lifting feet"),
                waists,
            ));
        }
    }
    body.claws = match claws {
        SegmentClaws::None => Vec::new(),
        SegmentClaws::Ends => vec![feet[0], feet[n]],
        SegmentClaws::All => feet.clone(),
    };
    body.particle_comment =
        "feet on the floor (foot_0 is the tail), then a hump over each segment".to_owned();
    body.bone_comment = "each segment: foot, hump, foot".to_owned();
    let plan = BodyPlan {
        kind: BodyKind::Segmented,
        legs: 0,
        leg_segments: 0,
        segments,
        segment_muscles: Some(muscles),
        waist: waist && n > 1,
        claws: Some(claws),
        tail: false,
        size,
        mass: body.particles.iter().map(|p| p.mass).sum(),
    };
    (plan, body)
}
