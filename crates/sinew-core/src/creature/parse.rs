//! Turning creature-file text into a validated [`Creature`], collecting every problem with its place.

use core::ops::Range;
use std::collections::BTreeMap;

use toml::Spanned;

use super::error::{CreatureError, Problem, ProblemKind};
use super::file::{CreatureFile, Name, Names, Numbers};
use super::model::{
    Bone, Claw, Creature, DEFAULT_CONTRACTED_RATIO, DEFAULT_CONTRACTION_TIME, DEFAULT_FRICTION,
    DEFAULT_GRIP_DISTANCE, DEFAULT_ITERATIONS, DEFAULT_OPCODE_HZ, DEFAULT_PHYSICS_HZ,
    DEFAULT_STRETCHED_RATIO, DEFAULT_TORSION_SWING_DEGREES, Joint, MAX_CONTRACTION_TIME, Particle,
    Segment, Senses, SimulationSettings, Spring, TorsionSpring, World, bend_angle, clamp_angle,
};
use super::schema::{DEFAULT_AIR_DAMPING, DEFAULT_DAMPING, DEFAULT_MASS, SCHEMA};
use crate::terrain::{GroundProfile, Terrain};
use crate::vec2::Vec2;

/// Largest accepted `physics_hz` / `opcode_hz`.
const MAX_HZ: i64 = 100_000;
/// Largest accepted `iterations`.
const MAX_ITERATIONS: i64 = 1000;
/// Largest accepted stretched ratio of a spring.
const MAX_STRETCHED: f64 = 100.0;
/// Largest accepted coordinate magnitude, m: far beyond any creature, well inside f64's exact range.
const MAX_COORDINATE: f64 = 1.0e6;

impl Creature {
    /// Reads and validates a creature from TOML text.
    ///
    /// # Errors
    /// A [`CreatureError`] listing every problem found, each with its byte span.
    pub fn from_toml(source: &str) -> Result<Self, CreatureError> {
        let file: CreatureFile = toml::from_str(source).map_err(|e| toml_problem(&e, source))?;
        let mut v = Validator::new(source);
        let creature = v.creature(file);
        v.finish(creature)
    }

    /// Like [`Creature::from_toml`] for raw bytes, refusing anything that is not UTF-8 text.
    ///
    /// # Errors
    /// [`ProblemKind::NotText`] at the first byte that is not UTF-8 or is NUL, or any error of [`Creature::from_toml`].
    pub fn from_toml_bytes(bytes: &[u8]) -> Result<Self, CreatureError> {
        let not_text = |at: usize, what: String| {
            // The span is empty: it sits just after the last good byte, so it
            // is a valid offset into both the bytes and any lossy decoding of them.
            Err(CreatureError::single(
                Problem::new(
                    ProblemKind::NotText,
                    format!("the file is not text: {what}"),
                )
                .at(at..at, "not text")
                .help("a creature file is a UTF-8 TOML text file; see docs/creature-format.md"),
            ))
        };
        match core::str::from_utf8(bytes) {
            Ok(text) => match text.find('\0') {
                // TOML forbids control characters; a NUL byte means a binary file.
                Some(at) => not_text(at, format!("it has a NUL byte at offset {at}")),
                None => Self::from_toml(text),
            },
            Err(e) => {
                let at = e.valid_up_to();
                let byte = bytes.get(at).copied().unwrap_or_default();
                not_text(
                    at,
                    format!("byte 0x{byte:02X} at offset {at} is not valid UTF-8"),
                )
            }
        }
    }
}

impl Creature {
    /// This creature with its muscles changed as an evolve run may ask
    /// (`contraction_time` and `force_caps` of the run's settings):
    /// `contraction_time` (s, `0..=60`), if given, replaces `[world]
    /// contraction_time` and every spring's and torsion spring's own;
    /// `uncapped` removes every force cap (`max_force`, `max_torque` and
    /// `[world] muscle_strength`). With `Some(0.0)` and `true` the muscles
    /// are the paper's: the creature equals one whose file says
    /// `contraction_time = 0` and sets no cap.
    ///
    /// # Errors
    /// A [`CreatureError`] for a `contraction_time` outside `0..=60` s.
    pub fn with_muscles(
        &self,
        contraction_time: Option<f64>,
        uncapped: bool,
    ) -> Result<Self, CreatureError> {
        let mut out = self.clone();
        if let Some(t) = contraction_time {
            if !(0.0..=MAX_CONTRACTION_TIME).contains(&t) {
                return Err(CreatureError {
                    problems: vec![
                        Problem::new(
                            ProblemKind::OutOfRange,
                            format!(
                                "contraction_time is {t} s, but it must be from 0 to {MAX_CONTRACTION_TIME} s"
                            ),
                        )
                        .help("0 is the paper's instant switch; the default is 0.15"),
                    ],
                });
            }
            out.world.contraction_time = t;
            for s in &mut out.springs {
                s.contraction_time = t;
            }
            for s in &mut out.torsion_springs {
                s.contraction_time = t;
            }
        }
        if uncapped {
            out.world.muscle_strength = None;
            for s in &mut out.springs {
                s.max_force = None;
            }
            for s in &mut out.torsion_springs {
                s.max_torque = None;
            }
        }
        Ok(out)
    }

    /// This creature on another ground: `terrain`'s features replace the
    /// world's `[[world.terrain]]` (segments, floor height and friction stay).
    ///
    /// # Errors
    /// A [`CreatureError`] when a particle would start inside the terrain
    /// (the problems carry no span: the place is the creature's pose).
    pub fn with_terrain(&self, terrain: &Terrain) -> Result<Self, CreatureError> {
        let mut out = self.clone();
        out.world.terrain.clone_from(&terrain.features);
        let mut v = Validator::new("");
        v.placed = vec![true; out.particles.len()];
        v.particles_above(
            &out.particles,
            &out.world,
            0..0,
            &format!("terrain `{}`", terrain.name),
        );
        if v.problems.is_empty() {
            Ok(out)
        } else {
            for p in &mut v.problems {
                p.span = None;
            }
            Err(CreatureError {
                problems: v.problems,
            })
        }
    }
}

/// Translates a TOML/serde error into a [`Problem`] that names the key, with a "did you mean" for unknown keys.
pub(crate) fn toml_problem(e: &toml::de::Error, source: &str) -> CreatureError {
    let message = e.message().trim().to_owned();
    let span = e.span();
    let text = span
        .as_ref()
        .and_then(|s| source.get(s.clone()))
        .unwrap_or("");
    let path = key_path(e);
    let problem = if let Some(rest) = message.strip_prefix("unknown field `") {
        let (key, expected) = rest.split_once('`').unwrap_or((rest, ""));
        let candidates: Vec<&str> = expected
            .split('`')
            .skip(1)
            .step_by(2)
            .filter(|c| !c.is_empty())
            .collect();
        let is_table = span
            .as_ref()
            .and_then(|s| source.get(..s.start))
            .is_some_and(|before| before.ends_with('['));
        let what = if is_table { "table" } else { "key" };
        let p = Problem::new(
            ProblemKind::UnknownKey,
            format!("unknown {what} `{key}` {}", place(&path)),
        );
        let help = match closest(key, &candidates) {
            Some(best) => format!("did you mean `{best}`?"),
            None if candidates.is_empty() => format!("remove this {what}"),
            None => format!("the keys allowed here are: {}", candidates.join(", ")),
        };
        p.help(help)
    } else if let Some(rest) = message.strip_prefix("missing field `") {
        let key = rest.split('`').next().unwrap_or(rest);
        Problem::new(
            ProblemKind::MissingKey,
            format!("missing required key `{key}` {}", place(&path)),
        )
        .help(format!(
            "add `{key} = ...` to this table; see docs/creature-format.md"
        ))
    } else if let Some(p) = header_problem(text) {
        p
    } else if let Some(rest) = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "))
    {
        let (found, expected) = rest.rsplit_once(", expected ").unwrap_or((rest, ""));
        let (key, within) = match path.rsplit_once('.') {
            Some((parent, key)) => (key, format!(" {}", place(parent))),
            None if path.is_empty() => ("value", String::new()),
            None => (path.as_str(), String::new()),
        };
        let expected = describe_expected(expected, &path);
        let found = describe_found(found);
        if span.as_ref().is_some_and(|s| inside_list(source, s.start)) {
            // The value is one entry of a list such as `position = [1.0, "x"]`.
            Problem::new(
                ProblemKind::WrongType,
                format!("every entry of `{key}`{within} must be {expected}, but one is {found}"),
            )
            .help(format!(
                "write each entry of `{key}` as {expected}; see docs/creature-format.md"
            ))
        } else {
            Problem::new(
                ProblemKind::WrongType,
                format!("`{key}`{within} must be {expected}, not {found}"),
            )
            .help(format!(
                "write `{key}` as {expected}; see docs/creature-format.md"
            ))
        }
    } else if message == "duplicate key" {
        Problem::new(
            ProblemKind::Syntax,
            format!("TOML syntax error: duplicate key `{text}`"),
        )
        .help("each key may appear only once in a table; remove one of them")
    } else {
        Problem::new(ProblemKind::Syntax, format!("TOML syntax error: {message}")).help(
            "TOML is `key = value` lines, strings in double quotes, lists in [ ], and tables \
             under [name] or [[name]] headers; see docs/creature-format.md",
        )
    };
    let problem = match span {
        Some(s) => problem.at(s, "here"),
        None => problem,
    };
    CreatureError::single(problem)
}

/// The dotted key path (`particle.mass`) that toml records for a deserialization error; empty at the top level.
fn key_path(e: &toml::de::Error) -> String {
    // toml prints the path ("in `particle.mass`") only when it has no source text to quote.
    let mut bare = e.clone();
    bare.set_input(None);
    bare.to_string()
        .lines()
        .find_map(|l| l.strip_prefix("in `")?.strip_suffix('`').map(str::to_owned))
        .unwrap_or_default()
}

/// `true` when the value at `offset` follows an opening `[` after the `=` on its line (an entry of a list).
fn inside_list(source: &str, offset: usize) -> bool {
    let before = source.get(..offset).unwrap_or("");
    let line = before.rsplit('\n').next().unwrap_or("");
    line.split_once('=')
        .is_some_and(|(_, value)| value.contains('['))
}

/// Where a key lives, for messages: "in a [[spring]] table", "in [world]", "at the top level".
fn place(path: &str) -> String {
    if path.is_empty() {
        "at the top level".to_owned()
    } else if SCHEMA.is_table_list(path) {
        format!("in a [[{path}]] table")
    } else if SCHEMA.is_single_table(path) {
        format!("in [{path}]")
    } else {
        format!("in `{path}`")
    }
}

/// A table header written with the wrong number of brackets (`[[world]]`, `[particle]`).
fn header_problem(text: &str) -> Option<Problem> {
    let inner = text.strip_prefix('[')?.strip_suffix(']')?;
    let (double, name) = match inner.strip_prefix('[').and_then(|i| i.strip_suffix(']')) {
        Some(name) => (true, name.trim()),
        None => (false, inner.trim()),
    };
    if double && SCHEMA.is_single_table(name) {
        Some(
            Problem::new(
                ProblemKind::WrongType,
                format!("`{name}` is a single table, but it is written [[{name}]]"),
            )
            .help(format!("write the header as [{name}], and only once")),
        )
    } else if !double && SCHEMA.is_table_list(name) {
        Some(
            Problem::new(
                ProblemKind::WrongType,
                format!("`{name}` is a list of tables, but it is written [{name}]"),
            )
            .help(format!(
                "write the header as [[{name}]], once for each {name}"
            )),
        )
    } else {
        None
    }
}

/// serde's name for an expected type, in the words of the format.
fn describe_expected(expected: &str, path: &str) -> String {
    match expected {
        "f64" | "f32" => "a number".to_owned(),
        "i64" | "i32" | "u64" | "u32" => "a whole number".to_owned(),
        "a string" => "a string in double quotes".to_owned(),
        "a sequence" if SCHEMA.is_table_list(path) => {
            format!("a list of tables, each written under a [[{path}]] header")
        }
        "a sequence" => "a list in square brackets".to_owned(),
        "a map" => "a table".to_owned(),
        e if e.starts_with("struct ") => "a table".to_owned(),
        "" => "something else".to_owned(),
        e => e.to_owned(),
    }
}

/// serde's description of a value found, in the words of the format (`string "x"` → `the string "x"`).
fn describe_found(found: &str) -> String {
    let found = found.replace('`', "");
    for (serde, ours) in [
        ("string ", "the string "),
        ("integer ", "the whole number "),
        ("floating point ", "the number "),
        ("boolean ", "the boolean "),
    ] {
        if let Some(rest) = found.strip_prefix(serde) {
            return format!("{ours}{rest}");
        }
    }
    match found.as_str() {
        "map" => "a table".to_owned(),
        "sequence" => "a list".to_owned(),
        other => other.to_owned(),
    }
}

/// The candidate most like `key`, if any is close enough to be a plausible typo.
pub(crate) fn closest<'a>(key: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|c| (strsim::damerau_levenshtein(key, c), *c))
        .filter(|(d, c)| *d <= 2.max(c.len() / 3) && *d < c.len().max(key.len()))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

pub(crate) struct Validator<'s> {
    /// The file's text, to turn byte offsets into line numbers in messages.
    source: &'s str,
    problems: Vec<Problem>,
    particle_index: BTreeMap<String, usize>,
    names: Vec<String>,
    positions: Vec<Vec2>,
    /// `false` for a particle whose position was refused (it stands in at the origin).
    placed: Vec<bool>,
    /// `[world] contraction_time`: the default of every muscle's.
    world_contraction_time: f64,
}

impl<'s> Validator<'s> {
    pub(crate) fn new(source: &'s str) -> Self {
        Self {
            source,
            problems: Vec::new(),
            particle_index: BTreeMap::new(),
            names: Vec::new(),
            positions: Vec::new(),
            placed: Vec::new(),
            world_contraction_time: DEFAULT_CONTRACTION_TIME,
        }
    }

    /// `value` when no problem was found, else every problem in the order of the file.
    pub(crate) fn finish<T>(mut self, value: T) -> Result<T, CreatureError> {
        if self.problems.is_empty() {
            Ok(value)
        } else {
            self.problems
                .sort_by_key(|p| p.span.as_ref().map_or(usize::MAX, |s| s.start));
            Err(CreatureError {
                problems: self.problems,
            })
        }
    }

    pub(crate) fn push(&mut self, p: Problem) {
        self.problems.push(p);
    }

    /// The 1-based line of a byte offset in the source.
    fn line_of(&self, offset: usize) -> usize {
        let end = offset.min(self.source.len());
        self.source.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }

    fn creature(&mut self, file: CreatureFile) -> Creature {
        let name = file.name.get_ref().trim().to_owned();
        if name.is_empty() {
            self.push(
                Problem::new(ProblemKind::OutOfRange, "the creature's `name` is empty")
                    .at(file.name.span(), "empty name")
                    .help("give the creature a name, e.g. name = \"inchworm\""),
            );
        }
        let world = self.world(file.world.as_ref());
        let simulation = self.simulation(file.simulation.as_ref());
        let particles = self.particles(&file.particles);
        if particles.is_empty() {
            self.push(
                Problem::new(ProblemKind::Empty, "the creature has no particles")
                    .at(file.name.span(), "this creature")
                    .help("add at least one [[particle]] table with a name and a position"),
            );
        }
        let bones = file.bones.iter().filter_map(|b| self.bone(b)).collect();
        let joints = file.joints.iter().filter_map(|j| self.joint(j)).collect();
        let mut springs: Vec<Spring> = file.springs.iter().filter_map(|s| self.spring(s)).collect();
        let mut torsion_springs: Vec<TorsionSpring> = file
            .torsion_springs
            .iter()
            .filter_map(|t| self.torsion_spring(t))
            .collect();
        let mut claws: Vec<Claw> = file.claws.iter().filter_map(|c| self.claw(c)).collect();
        let names = |particles: &[Particle], i: usize| particles[i].name.clone();
        self.unique_names(
            "spring",
            file.springs.iter().map(|s| s.get_ref().name.as_ref()),
            springs.iter_mut().map(|s| {
                let default = format!("{}-{}", names(&particles, s.a), names(&particles, s.b));
                (&mut s.name, default)
            }),
        );
        self.unique_names(
            "torsion spring",
            file.torsion_springs
                .iter()
                .map(|s| s.get_ref().name.as_ref()),
            torsion_springs.iter_mut().map(|s| {
                let default = names(&particles, s.particles[1]);
                (&mut s.name, default)
            }),
        );
        if let Some(strength) = world.muscle_strength {
            let weight = particles.iter().map(|p| p.mass).sum::<f64>() * world.gravity.length();
            for s in springs.iter_mut().filter(|s| s.max_force.is_none()) {
                s.max_force = Some(strength * weight);
            }
            for t in torsion_springs
                .iter_mut()
                .filter(|t| t.max_torque.is_none())
            {
                let [a, b, c] = t.particles.map(|i| particles[i].position);
                let arm = 0.5 * ((b - a).length() + (c - b).length());
                t.max_torque = Some(strength * weight * arm);
            }
        }
        if let Some(first) = file
            .world
            .as_ref()
            .and_then(|w| w.get_ref().terrain.first())
        {
            self.particles_above(&particles, &world, first.span(), "the terrain");
        }
        self.claw_particles_unique(&file.claws);
        self.unique_names(
            "claw",
            file.claws.iter().map(|s| s.get_ref().name.as_ref()),
            claws.iter_mut().map(|c| {
                let default = names(&particles, c.particle);
                (&mut c.name, default)
            }),
        );
        let senses = file
            .senses
            .as_ref()
            .map(|s| self.senses(s.get_ref(), &particles, &world, &claws));
        Creature {
            name,
            world,
            simulation,
            particles,
            bones,
            joints,
            springs,
            torsion_springs,
            claws,
            senses,
        }
    }

    /// Assigns names (explicit or default) and reports explicit duplicates.
    ///
    /// Only runs when every part parsed (otherwise indices would not line up).
    fn unique_names<'a>(
        &mut self,
        kind: &str,
        explicit: impl Iterator<Item = Option<&'a Name>>,
        slots: impl Iterator<Item = (&'a mut String, String)>,
    ) {
        let explicit: Vec<Option<&Name>> = explicit.collect();
        let slots: Vec<(&mut String, String)> = slots.collect();
        let mut seen: BTreeMap<String, Range<usize>> = BTreeMap::new();
        for n in explicit.iter().flatten() {
            let text = n.get_ref().trim().to_owned();
            if text.is_empty() {
                self.push(
                    Problem::new(ProblemKind::OutOfRange, format!("empty {kind} name"))
                        .at(n.span(), "empty")
                        .help("give it a name or remove the `name` key to use the default"),
                );
            } else if let Some(first) = seen.get(&text) {
                let line_hint = format!(
                    "the first {kind} named `{text}` is on line {}",
                    self.line_of(first.start)
                );
                self.push(
                    Problem::new(
                        ProblemKind::DuplicateName,
                        format!("duplicate {kind} name `{text}`"),
                    )
                    .at(n.span(), "used again here")
                    .help(format!("{line_hint}; names of {kind}s must be unique")),
                );
            } else {
                seen.insert(text, n.span());
            }
        }
        // Default names need every part: with one missing, the slots no longer line up.
        if explicit.len() != slots.len() {
            return;
        }
        let mut taken: BTreeMap<String, ()> = seen.keys().map(|k| (k.clone(), ())).collect();
        for (i, (given, (slot, default))) in explicit.iter().zip(slots).enumerate() {
            let name = match given {
                Some(n) if !n.get_ref().trim().is_empty() => n.get_ref().trim().to_owned(),
                _ => {
                    let mut name = default;
                    if taken.contains_key(&name) {
                        name = format!("{name}#{}", i + 1);
                    }
                    taken.insert(name.clone(), ());
                    name
                }
            };
            *slot = name;
        }
    }

    fn claw_particles_unique(&mut self, claws: &[Spanned<crate::creature::file::ClawFile>]) {
        let mut seen: BTreeMap<&str, ()> = BTreeMap::new();
        for c in claws {
            let p = c.get_ref().particle.get_ref().trim();
            if seen.insert(p, ()).is_some() && self.particle_index.contains_key(p) {
                self.push(
                    Problem::new(
                        ProblemKind::DuplicateName,
                        format!("particle `{p}` has more than one claw"),
                    )
                    .at(c.get_ref().particle.span(), "second claw here")
                    .help("a particle can carry at most one claw; remove one of them"),
                );
            }
        }
    }

    pub(crate) fn number(&mut self, n: &Spanned<f64>, what: &str) -> Option<f64> {
        let v = *n.get_ref();
        if v.is_finite() {
            Some(v)
        } else {
            self.push(
                Problem::new(
                    ProblemKind::NotFinite,
                    format!("{what} is {v}, not a finite number"),
                )
                .at(n.span(), "not finite")
                .help("use an ordinary number; nan and inf are not allowed"),
            );
            None
        }
    }

    /// A finite number that satisfies `ok`, else a problem saying `range`.
    pub(crate) fn ranged(
        &mut self,
        n: &Spanned<f64>,
        what: &str,
        range: &str,
        ok: impl Fn(f64) -> bool,
    ) -> Option<f64> {
        let v = self.number(n, what)?;
        if ok(v) {
            Some(v)
        } else {
            self.push(
                Problem::new(
                    ProblemKind::OutOfRange,
                    format!("{what} is {v}, but it must be {range}"),
                )
                .at(n.span(), "out of range")
                .help(format!("set {what} to a value {range}")),
            );
            None
        }
    }

    pub(crate) fn optional(
        &mut self,
        n: Option<&Spanned<f64>>,
        default: f64,
        what: &str,
        range: &str,
        ok: impl Fn(f64) -> bool,
    ) -> f64 {
        match n {
            Some(n) => self.ranged(n, what, range, ok).unwrap_or(default),
            None => default,
        }
    }

    fn point(&mut self, n: &Numbers, what: &str) -> Option<Vec2> {
        let values = n.get_ref();
        if values.len() != 2 {
            self.push(
                Problem::new(
                    ProblemKind::WrongCount,
                    format!(
                        "{what} must be two numbers [x, y], but it has {}",
                        values.len()
                    ),
                )
                .at(n.span(), "expected [x, y]")
                .help(format!("write {what} as [x, y], e.g. [0.0, 0.5]")),
            );
            return None;
        }
        let x = self.number(&values[0], what)?;
        let y = self.number(&values[1], what)?;
        if x.abs() > MAX_COORDINATE || y.abs() > MAX_COORDINATE {
            self.push(
                Problem::new(
                    ProblemKind::OutOfRange,
                    format!("{what} [{x}, {y}] is farther than {MAX_COORDINATE} m from the origin"),
                )
                .at(n.span(), "too far")
                .help("keep coordinates within ±1e6 m"),
            );
            return None;
        }
        Some(Vec2::new(x, y))
    }

    fn integer(&mut self, n: Option<&Spanned<i64>>, default: u32, what: &str, max: i64) -> u32 {
        let Some(n) = n else { return default };
        let v = *n.get_ref();
        match u32::try_from(v) {
            Ok(u) if v >= 1 && v <= max => u,
            _ => {
                self.push(
                    Problem::new(
                        ProblemKind::OutOfRange,
                        format!("{what} is {v}, but it must be a whole number from 1 to {max}"),
                    )
                    .at(n.span(), "out of range")
                    .help(format!(
                        "set {what} to a whole number from 1 to {max}, or remove it to use the default {default}"
                    )),
                );
                default
            }
        }
    }

    fn world(&mut self, file: Option<&Spanned<crate::creature::file::WorldFile>>) -> World {
        let mut world = World::default();
        let Some(file) = file.map(Spanned::get_ref) else {
            return world;
        };
        if let Some(g) = &file.gravity {
            world.gravity = self.point(g, "gravity").unwrap_or(world.gravity);
        }
        if let Some(g) = &file.ground {
            world.ground = self.number(g, "ground").unwrap_or(0.0);
        }
        world.friction = self.optional(
            file.friction.as_ref(),
            DEFAULT_FRICTION,
            "friction",
            "from 0 to 1",
            |v| (0.0..=1.0).contains(&v),
        );
        world.air_damping = self.optional(
            file.air_damping.as_ref(),
            DEFAULT_AIR_DAMPING,
            "air_damping",
            "0 or more (per second)",
            |v| v >= 0.0,
        );
        world.grip_distance = self.optional(
            file.grip_distance.as_ref(),
            DEFAULT_GRIP_DISTANCE,
            "grip_distance",
            "0 or more (metres)",
            |v| v >= 0.0,
        );
        world.contraction_time =
            self.contraction_time(file.contraction_time.as_ref(), DEFAULT_CONTRACTION_TIME);
        self.world_contraction_time = world.contraction_time;
        if let Some(strength) = &file.muscle_strength {
            world.muscle_strength = self.ranged(
                strength,
                "muscle_strength",
                "greater than 0 (a multiple of the creature's weight)",
                |v| v > 0.0,
            );
            if world.muscle_strength.is_some() && world.gravity.length() == 0.0 {
                self.push(
                    Problem::new(
                        ProblemKind::OutOfRange,
                        "muscle_strength is a multiple of the creature's weight, but gravity is zero",
                    )
                    .at(strength.span(), "no weight to multiply")
                    .help(
                        "set max_force on each [[spring]] and max_torque on each \
                         [[torsion_spring]] in newtons instead, or remove muscle_strength",
                    ),
                );
                world.muscle_strength = None;
            }
        }
        for seg in &file.segments {
            let s = seg.get_ref();
            let from = self.point(&s.from, "segment `from`");
            let to = self.point(&s.to, "segment `to`");
            let friction = self.optional(
                s.friction.as_ref(),
                world.friction,
                "segment friction",
                "from 0 to 1",
                |v| (0.0..=1.0).contains(&v),
            );
            if let (Some(from), Some(to)) = (from, to) {
                if from == to {
                    self.push(
                        Problem::new(
                            ProblemKind::ZeroLength,
                            "segment has zero length (`from` equals `to`)",
                        )
                        .at(seg.span(), "zero-length segment")
                        .help("give the segment two different end points"),
                    );
                } else {
                    world.segments.push(Segment { from, to, friction });
                }
            }
        }
        world.terrain = self.terrain_features(&file.terrain);
        world
    }

    /// `[senses]`: named touch particles (or the feet and claws), joints and torsion springs on or off.
    fn senses(
        &mut self,
        file: &crate::creature::file::SensesFile,
        particles: &[Particle],
        world: &World,
        claws: &[Claw],
    ) -> Senses {
        let touch = match &file.touch {
            Some(names) => {
                let mut touch = Vec::new();
                for n in names.get_ref() {
                    let name = n.get_ref().trim();
                    match self.particle_index.get(name) {
                        Some(&i) if touch.contains(&i) => self.push(
                            Problem::new(
                                ProblemKind::DuplicateName,
                                format!("particle `{name}` is listed twice in `touch`"),
                            )
                            .at(n.span(), "listed again")
                            .help("list each particle once"),
                        ),
                        Some(&i) => touch.push(i),
                        None => {
                            let help = self.unknown_particle_help(name);
                            self.push(
                                Problem::new(
                                    ProblemKind::UnknownParticle,
                                    format!("`touch` names particle `{name}`, which the creature does not have"),
                                )
                                .at(n.span(), "unknown particle")
                                .help(help),
                            );
                        }
                    }
                }
                touch
            }
            None => {
                let ground = world.ground_profile();
                (0..particles.len())
                    .filter(|&i| {
                        let p = particles[i].position;
                        let height = ground.as_ref().map_or(world.ground, |g| g.height_at(p.x));
                        p.y - height <= world.grip_distance || claws.iter().any(|c| c.particle == i)
                    })
                    .collect()
            }
        };
        Senses {
            touch,
            joints: file.joints.as_ref().is_none_or(|j| *j.get_ref()),
            torsion_springs: file.torsion_springs.as_ref().is_none_or(|t| *t.get_ref()),
        }
    }

    /// Problems for particles that start inside the terrain's solid ground.
    fn particles_above(
        &mut self,
        particles: &[Particle],
        world: &World,
        span: Range<usize>,
        what: &str,
    ) {
        if world.terrain.is_empty() {
            return;
        }
        let ground = GroundProfile::new(world.ground, &world.terrain);
        for (i, p) in particles.iter().enumerate() {
            if !self.placed.get(i).copied().unwrap_or(true) {
                continue;
            }
            let surface = ground.height_at(p.position.x);
            if p.position.y < surface {
                self.push(
                    Problem::new(
                        ProblemKind::OutOfRange,
                        format!(
                            "particle `{}` starts inside {what}: {:.3} m below its surface at x = {} m",
                            p.name,
                            surface - p.position.y,
                            p.position.x
                        ),
                    )
                    .at(span.clone(), "this terrain")
                    .help("start the creature on open ground: move the feature's `at`, or raise the creature"),
                );
            }
        }
    }

    fn simulation(
        &mut self,
        file: Option<&Spanned<crate::creature::file::SimulationFile>>,
    ) -> SimulationSettings {
        let Some(file) = file.map(Spanned::get_ref) else {
            return SimulationSettings::default();
        };
        SimulationSettings {
            physics_hz: self.integer(
                file.physics_hz.as_ref(),
                DEFAULT_PHYSICS_HZ,
                "physics_hz",
                MAX_HZ,
            ),
            opcode_hz: self.integer(
                file.opcode_hz.as_ref(),
                DEFAULT_OPCODE_HZ,
                "opcode_hz",
                MAX_HZ,
            ),
            iterations: self.integer(
                file.iterations.as_ref(),
                DEFAULT_ITERATIONS,
                "iterations",
                MAX_ITERATIONS,
            ),
        }
    }

    fn particles(
        &mut self,
        file: &[Spanned<crate::creature::file::ParticleFile>],
    ) -> Vec<Particle> {
        let mut out = Vec::with_capacity(file.len());
        let mut first_span: BTreeMap<String, Range<usize>> = BTreeMap::new();
        for p in file {
            let f = p.get_ref();
            let name = f.name.get_ref().trim().to_owned();
            let position = self.point(&f.position, &format!("position of particle `{name}`"));
            let mass = match &f.mass {
                Some(m) => self.number(m, &format!("mass of particle `{name}`")).and_then(|v| {
                    if v > 0.0 {
                        Some(v)
                    } else {
                        self.push(
                            Problem::new(
                                ProblemKind::NonPositiveMass,
                                format!("particle `{name}` has mass {v}, but mass must be greater than 0"),
                            )
                            .at(m.span(), "not positive")
                            .help("give the particle a positive mass in kg (the default is 1)"),
                        );
                        None
                    }
                }),
                None => Some(1.0),
            };
            if name.is_empty() {
                self.push(
                    Problem::new(ProblemKind::OutOfRange, "particle name is empty")
                        .at(f.name.span(), "empty")
                        .help("every particle needs a unique, non-empty name"),
                );
                continue;
            }
            if let Some(first) = first_span.get(&name) {
                let first = first.clone();
                self.push(
                    Problem::new(
                        ProblemKind::DuplicateName,
                        format!("duplicate particle name `{name}`"),
                    )
                    .at(f.name.span(), "defined again here")
                    .help(format!(
                        "particle names must be unique; `{name}` is first defined on line {}",
                        self.line_of(first.start)
                    )),
                );
                continue;
            }
            first_span.insert(name.clone(), f.name.span());
            // A particle with a bad position or mass still gets an index, so
            // references to it are not reported as unknown.
            self.particle_index.insert(name.clone(), out.len());
            self.names.push(name.clone());
            self.placed.push(position.is_some());
            let position = position.unwrap_or(Vec2::ZERO);
            self.positions.push(position);
            out.push(Particle {
                name,
                position,
                mass: mass.unwrap_or(DEFAULT_MASS),
            });
        }
        out
    }

    /// Resolves a list of particle names that must have exactly `N` distinct entries.
    fn resolve<const N: usize>(&mut self, names: &Names, what: &str) -> Option<[usize; N]> {
        let list = names.get_ref();
        if list.len() != N {
            let noun = if N == 2 { "two" } else { "three" };
            self.push(
                Problem::new(
                    ProblemKind::WrongCount,
                    format!("a {what} names exactly {noun} particles, but this one names {}", list.len()),
                )
                .at(names.span(), format!("expected {noun} names"))
                .help(if N == 2 {
                    format!("write the {what} as between = [\"a\", \"b\"]")
                } else {
                    format!("write the {what} as particles = [\"a\", \"b\", \"c\"] with the joint particle in the middle")
                }),
            );
            return None;
        }
        let mut out = [0usize; N];
        let mut ok = true;
        for (slot, n) in out.iter_mut().zip(list) {
            let key = n.get_ref().trim();
            if let Some(&i) = self.particle_index.get(key) {
                *slot = i;
            } else {
                ok = false;
                let help = self.unknown_particle_help(key);
                self.push(
                    Problem::new(
                        ProblemKind::UnknownParticle,
                        format!("{what} refers to unknown particle `{key}`"),
                    )
                    .at(n.span(), "unknown particle")
                    .help(help),
                );
            }
        }
        if !ok {
            return None;
        }
        for i in 0..N {
            for j in i + 1..N {
                if out[i] == out[j] {
                    self.push(
                        Problem::new(
                            ProblemKind::SelfReference,
                            format!("{what} uses particle `{}` twice", list[j].get_ref().trim()),
                        )
                        .at(list[j].span(), "used again here")
                        .help(format!("a {what} joins different particles")),
                    );
                    return None;
                }
            }
        }
        Some(out)
    }

    /// "did you mean" the closest particle name, else the list of names.
    fn unknown_particle_help(&self, key: &str) -> String {
        let known: Vec<&str> = self.names.iter().map(String::as_str).collect();
        match closest(key, &known) {
            Some(c) => format!("did you mean `{c}`?"),
            None if known.is_empty() => {
                "define the particle with a [[particle]] table first".to_owned()
            }
            None => format!("the particles are: {}", known.join(", ")),
        }
    }

    fn length(&mut self, a: usize, b: usize, names: &Names, what: &str) -> Option<f64> {
        if !(self.placed[a] && self.placed[b]) {
            // The bad position is reported already; its stand-in says nothing about this length.
            return None;
        }
        let d = (self.positions[b] - self.positions[a]).length();
        if d > 0.0 {
            Some(d)
        } else {
            let at = self.positions[a];
            self.push(
                Problem::new(
                    ProblemKind::ZeroLength,
                    format!(
                        "{what} from `{}` to `{}` has zero length: both particles start at [{}, {}]",
                        self.names[a], self.names[b], at.x, at.y
                    ),
                )
                .at(names.span(), "zero length")
                .help("move one of the particles; rest lengths are the initial distances"),
            );
            None
        }
    }

    fn bone(&mut self, b: &Spanned<crate::creature::file::BoneFile>) -> Option<Bone> {
        let between = &b.get_ref().between;
        let [a, c] = self.resolve::<2>(between, "bone")?;
        let length = self.length(a, c, between, "bone")?;
        Some(Bone { a, b: c, length })
    }

    fn three_arms(&mut self, p: [usize; 3], names: &Names, what: &str) -> Option<()> {
        let arm = format!("{what} arm");
        self.length(p[0], p[1], names, &arm)?;
        self.length(p[1], p[2], names, &arm)?;
        Some(())
    }

    fn joint(&mut self, j: &Spanned<crate::creature::file::JointFile>) -> Option<Joint> {
        let f = j.get_ref();
        let p = self.resolve::<3>(&f.particles, "joint");
        let range = "from -180 to 180 (degrees)";
        let in_range = |v: f64| (-180.0..=180.0).contains(&v);
        let min = self.ranged(&f.min_angle, "min_angle", range, in_range);
        let max = self.ranged(&f.max_angle, "max_angle", range, in_range);
        let p = p?;
        self.three_arms(p, &f.particles, "joint")?;
        let (min, max) = (min?, max?);
        if min > max {
            self.push(
                Problem::new(
                    ProblemKind::JointRange,
                    format!("joint min_angle ({min}°) is greater than max_angle ({max}°)"),
                )
                .at(f.min_angle.span(), "greater than max_angle")
                .help("swap the two values: min_angle must be less than or equal to max_angle"),
            );
            return None;
        }
        Some(Joint {
            particles: p,
            min_angle: min.to_radians(),
            max_angle: max.to_radians(),
        })
    }

    /// A muscle's `contraction_time` (s), or `default` when absent.
    fn contraction_time(&mut self, n: Option<&Spanned<f64>>, default: f64) -> f64 {
        self.optional(
            n,
            default,
            "contraction_time",
            &format!("from 0 to {MAX_CONTRACTION_TIME} (seconds; 0 switches at once)"),
            |v| (0.0..=MAX_CONTRACTION_TIME).contains(&v),
        )
    }

    fn stiffness_damping(
        &mut self,
        k: &Spanned<f64>,
        c: Option<&Spanned<f64>>,
        unit_k: &str,
        unit_c: &str,
    ) -> (Option<f64>, f64) {
        let k = self.ranged(k, "stiffness", &format!("greater than 0 ({unit_k})"), |v| {
            v > 0.0
        });
        let c = self.optional(
            c,
            DEFAULT_DAMPING,
            "damping",
            &format!("0 or more ({unit_c})"),
            |v| v >= 0.0,
        );
        (k, c)
    }

    fn spring(&mut self, s: &Spanned<crate::creature::file::SpringFile>) -> Option<Spring> {
        let f = s.get_ref();
        let ends = self.resolve::<2>(&f.between, "spring");
        let (k, damping) = self.stiffness_damping(&f.stiffness, f.damping.as_ref(), "N/m", "N·s/m");
        let contracted = self.optional(
            f.contracted.as_ref(),
            DEFAULT_CONTRACTED_RATIO,
            "contracted",
            "greater than 0 and at most 1 (a fraction of the rest length)",
            |v| v > 0.0 && v <= 1.0,
        );
        let stretched = self.optional(
            f.stretched.as_ref(),
            DEFAULT_STRETCHED_RATIO,
            "stretched",
            "from 1 to 100 (a multiple of the rest length)",
            |v| (1.0..=MAX_STRETCHED).contains(&v),
        );
        let contraction_time =
            self.contraction_time(f.contraction_time.as_ref(), self.world_contraction_time);
        let max_force = f
            .max_force
            .as_ref()
            .map(|m| self.ranged(m, "max_force", "greater than 0 (newtons)", |v| v > 0.0));
        let [a, b] = ends?;
        let rest_length = self.length(a, b, &f.between, "spring")?;
        Some(Spring {
            name: String::new(),
            a,
            b,
            stiffness: k?,
            damping,
            rest_length,
            contracted,
            stretched,
            contraction_time,
            max_force: match max_force {
                Some(cap) => Some(cap?),
                None => None,
            },
        })
    }

    fn torsion_spring(
        &mut self,
        t: &Spanned<crate::creature::file::TorsionSpringFile>,
    ) -> Option<TorsionSpring> {
        let f = t.get_ref();
        let p = self.resolve::<3>(&f.particles, "torsion spring");
        let (k, damping) =
            self.stiffness_damping(&f.stiffness, f.damping.as_ref(), "N·m/rad", "N·m·s/rad");
        let range = "from -180 to 180 (degrees)";
        let in_range = |v: f64| (-180.0..=180.0).contains(&v);
        let contracted = f
            .contracted_angle
            .as_ref()
            .map(|a| self.ranged(a, "contracted_angle", range, in_range));
        let stretched = f
            .stretched_angle
            .as_ref()
            .map(|a| self.ranged(a, "stretched_angle", range, in_range));
        let contraction_time =
            self.contraction_time(f.contraction_time.as_ref(), self.world_contraction_time);
        let max_torque = f.max_torque.as_ref().map(|m| {
            self.ranged(m, "max_torque", "greater than 0 (newton metres)", |v| {
                v > 0.0
            })
        });
        let p = p?;
        self.three_arms(p, &f.particles, "torsion spring")?;
        let rest = bend_angle(
            self.positions[p[0]],
            self.positions[p[1]],
            self.positions[p[2]],
        );
        let swing = DEFAULT_TORSION_SWING_DEGREES.to_radians();
        let contracted = match contracted {
            Some(v) => v?.to_radians(),
            None => clamp_angle(rest - swing),
        };
        let stretched = match stretched {
            Some(v) => v?.to_radians(),
            None => clamp_angle(rest + swing),
        };
        Some(TorsionSpring {
            name: String::new(),
            particles: p,
            stiffness: k?,
            damping,
            rest_angle: rest,
            contracted_angle: contracted,
            stretched_angle: stretched,
            contraction_time,
            max_torque: match max_torque {
                Some(cap) => Some(cap?),
                None => None,
            },
        })
    }

    fn claw(&mut self, c: &Spanned<crate::creature::file::ClawFile>) -> Option<Claw> {
        let f = c.get_ref();
        let key = f.particle.get_ref().trim();
        match self.particle_index.get(key) {
            Some(&particle) => Some(Claw {
                name: String::new(),
                particle,
            }),
            None => {
                let help = self.unknown_particle_help(key);
                self.push(
                    Problem::new(
                        ProblemKind::UnknownParticle,
                        format!("claw refers to unknown particle `{key}`"),
                    )
                    .at(f.particle.span(), "unknown particle")
                    .help(help),
                );
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_finds_typos_only() {
        let keys = ["stiffness", "damping", "between", "name"];
        assert_eq!(closest("stifness", &keys), Some("stiffness"));
        assert_eq!(closest("dampign", &keys), Some("damping"));
        assert_eq!(closest("colour", &keys), None);
    }
}
