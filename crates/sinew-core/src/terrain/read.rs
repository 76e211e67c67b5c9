//! Reading terrain: a terrain file ([`Terrain::from_toml`]) and the checks
//! of every feature, for a terrain file and `[[world.terrain]]` alike. The
//! keys each kind takes are the format's schema's
//! ([`crate::creature::SCHEMA`]).

use core::ops::Range;

use toml::Spanned;

use super::feature::{MAX_TERRAIN_VERTICES, Terrain, TerrainFeature};
use crate::creature::file::{TerrainFeatureFile, TerrainFile};
use crate::creature::parse::{Validator, closest, toml_problem};
use crate::creature::schema::{
    DEFAULT_GAP_DEPTH, DEFAULT_LEDGE_HEIGHT_STEPS, DEFAULT_LEDGE_STEP_HEIGHT, DEFAULT_LEDGE_WIDTH,
    DEFAULT_ROUGH_SPACING, DEFAULT_TERRAIN_SEED, DEFAULT_WALL_THICKNESS, SCHEMA,
};
use crate::creature::{CreatureError, Problem, ProblemKind};

impl Terrain {
    /// Reads and validates a terrain file: an optional `name` and `[[terrain]]`
    /// tables with the keys of `[[world.terrain]]`. A file without a name is
    /// named `fallback_name` (the CLI passes the file's stem).
    ///
    /// # Errors
    /// A [`CreatureError`] listing every problem found, each with its byte span.
    pub fn from_toml(source: &str, fallback_name: &str) -> Result<Self, CreatureError> {
        let file: TerrainFile = toml::from_str(source).map_err(|e| toml_problem(&e, source))?;
        let mut v = Validator::new(source);
        let features = v.terrain_features(&file.terrain);
        let name = file
            .name
            .as_ref()
            .map_or(fallback_name, |n| n.get_ref().trim())
            .to_owned();
        v.finish(Self { name, features })
    }
}

impl Validator<'_> {
    /// Validates terrain features, and their total size.
    pub(crate) fn terrain_features(
        &mut self,
        file: &[Spanned<TerrainFeatureFile>],
    ) -> Vec<TerrainFeature> {
        let features: Vec<TerrainFeature> = file
            .iter()
            .filter_map(|f| self.terrain_feature(f))
            .collect();
        let vertices: usize = features.iter().map(TerrainFeature::vertex_count).sum();
        if vertices > MAX_TERRAIN_VERTICES {
            if let Some(first) = file.first() {
                self.push(
                    Problem::new(
                        ProblemKind::OutOfRange,
                        format!(
                            "the terrain has {vertices} corners, more than the {MAX_TERRAIN_VERTICES} allowed"
                        ),
                    )
                    .at(first.span(), "this terrain")
                    .help("use fewer steps, a larger `spacing` for rough ground, or a larger `width` for ledges"),
                );
            }
            return Vec::new();
        }
        features
    }

    /// One `[[world.terrain]]` or `[[terrain]]` table: its kind, the keys that kind takes, their ranges.
    fn terrain_feature(&mut self, f: &Spanned<TerrainFeatureFile>) -> Option<TerrainFeature> {
        let t = f.get_ref();
        let kind = t.kind.get_ref().trim();
        let Some(schema) = SCHEMA.terrain_kind(kind) else {
            let names: Vec<&str> = SCHEMA.terrain_kinds.iter().map(|k| k.kind).collect();
            let help = match closest(kind, &names) {
                Some(best) => format!("did you mean `{best}`?"),
                None => format!("the kinds of terrain are: {}", names.join(", ")),
            };
            self.push(
                Problem::new(
                    ProblemKind::OutOfRange,
                    format!("unknown terrain kind `{kind}`"),
                )
                .at(t.kind.span(), "unknown kind")
                .help(help),
            );
            return None;
        };
        // `at`, then the kind's own keys (`kind` itself is read above).
        let allowed: Vec<&str> = ["at"]
            .into_iter()
            .chain(schema.keys.iter().map(|k| k.key))
            .collect();
        let given: [(&str, Option<Range<usize>>); 13] = [
            ("at", t.at.as_ref().map(Spanned::span)),
            ("step_height", t.step_height.as_ref().map(Spanned::span)),
            ("step_depth", t.step_depth.as_ref().map(Spanned::span)),
            ("count", t.count.as_ref().map(Spanned::span)),
            ("height", t.height.as_ref().map(Spanned::span)),
            ("length", t.length.as_ref().map(Spanned::span)),
            ("angle", t.angle.as_ref().map(Spanned::span)),
            ("amplitude", t.amplitude.as_ref().map(Spanned::span)),
            ("spacing", t.spacing.as_ref().map(Spanned::span)),
            ("seed", t.seed.as_ref().map(Spanned::span)),
            ("width", t.width.as_ref().map(Spanned::span)),
            ("depth", t.depth.as_ref().map(Spanned::span)),
            ("thickness", t.thickness.as_ref().map(Spanned::span)),
        ];
        let mut ok = true;
        for (key, span) in &given {
            if let Some(span) = span {
                if !allowed.contains(key) {
                    ok = false;
                    self.push(
                        Problem::new(
                            ProblemKind::UnknownKey,
                            format!("a `{kind}` terrain has no key `{key}`"),
                        )
                        .at(span.clone(), "not a key of this kind")
                        .help(format!("a `{kind}` takes: {}", allowed.join(", "))),
                    );
                }
            }
        }
        let span = f.span();
        let required = |v: &mut Self,
                        n: Option<&Spanned<f64>>,
                        key: &str,
                        range: &str,
                        check: fn(f64) -> bool|
         -> Option<f64> {
            match n {
                Some(n) => v.ranged(n, &format!("terrain `{key}`"), range, check),
                None => {
                    v.push(
                        Problem::new(
                            ProblemKind::MissingKey,
                            format!("a `{kind}` terrain needs `{key}`"),
                        )
                        .at(span.clone(), "this terrain")
                        .help(format!(
                            "add `{key} = ...` ({range}); a `{kind}` takes: {}",
                            allowed.join(", ")
                        )),
                    );
                    None
                }
            }
        };
        let any = |_: f64| true;
        let positive = |v: f64| v > 0.0;
        // A required length: greater than 0, in metres.
        let metres = |v: &mut Self, n: Option<&Spanned<f64>>, key: &str| {
            required(v, n, key, "greater than 0 (metres)", positive)
        };
        let rise = |v: f64| v != 0.0 && v.abs() <= 10.0;
        let at = required(
            self,
            t.at.as_ref(),
            "at",
            "a finite x position in metres",
            any,
        );
        let feature = match kind {
            "stairs" => {
                let step_height = required(
                    self,
                    t.step_height.as_ref(),
                    "step_height",
                    "non-zero, at most 10 m either way (negative goes down)",
                    rise,
                );
                let step_depth = metres(self, t.step_depth.as_ref(), "step_depth");
                let count = match &t.count {
                    Some(c) => {
                        let v = *c.get_ref();
                        match u32::try_from(v) {
                            Ok(n) if (1..=1000).contains(&n) => Some(n),
                            _ => {
                                self.push(
                                    Problem::new(
                                        ProblemKind::OutOfRange,
                                        format!("terrain `count` is {v}, but it must be a whole number from 1 to 1000"),
                                    )
                                    .at(c.span(), "out of range")
                                    .help("set `count` to the number of steps, from 1 to 1000"),
                                );
                                None
                            }
                        }
                    }
                    None => {
                        self.push(
                            Problem::new(
                                ProblemKind::MissingKey,
                                "a `stairs` terrain needs `count`",
                            )
                            .at(span.clone(), "this terrain")
                            .help("add `count = ...`, the number of steps (1 to 1000)"),
                        );
                        None
                    }
                };
                Some(TerrainFeature::Stairs {
                    at: at?,
                    step_height: step_height?,
                    step_depth: step_depth?,
                    count: count?,
                })
            }
            "step" => {
                let height = required(
                    self,
                    t.height.as_ref(),
                    "height",
                    "non-zero, at most 10 m either way (negative goes down)",
                    rise,
                );
                Some(TerrainFeature::Step {
                    at: at?,
                    height: height?,
                })
            }
            "slope" => {
                let length = metres(self, t.length.as_ref(), "length");
                let angle = required(
                    self,
                    t.angle.as_ref(),
                    "angle",
                    "from -60 to 60 (degrees)",
                    |v| (-60.0..=60.0).contains(&v),
                );
                Some(TerrainFeature::Slope {
                    at: at?,
                    length: length?,
                    angle: angle?,
                })
            }
            "rough" => {
                let length = metres(self, t.length.as_ref(), "length");
                let amplitude = required(
                    self,
                    t.amplitude.as_ref(),
                    "amplitude",
                    "from 0 to 1 (metres)",
                    |v| (0.0..=1.0).contains(&v),
                );
                let spacing = self.optional(
                    t.spacing.as_ref(),
                    DEFAULT_ROUGH_SPACING,
                    "terrain `spacing`",
                    "greater than 0 (metres)",
                    positive,
                );
                let seed = self.terrain_seed(t.seed.as_ref());
                let (length, amplitude, seed) = (length?, amplitude?, seed?);
                if length / spacing > MAX_TERRAIN_VERTICES as f64 {
                    self.push(
                        Problem::new(
                            ProblemKind::OutOfRange,
                            format!("rough ground {length} m long with a bump every {spacing} m has more than {MAX_TERRAIN_VERTICES} bumps"),
                        )
                        .at(span.clone(), "this terrain")
                        .help("use a larger `spacing` or a shorter `length`"),
                    );
                    return None;
                }
                Some(TerrainFeature::Rough {
                    at: at?,
                    length,
                    amplitude,
                    spacing,
                    seed,
                })
            }
            "ledges" => {
                let length = metres(self, t.length.as_ref(), "length");
                let width = self.optional(
                    t.width.as_ref(),
                    DEFAULT_LEDGE_WIDTH,
                    "terrain `width`",
                    "greater than 0 (metres)",
                    positive,
                );
                let up_to_ten = |v: f64| v > 0.0 && v <= 10.0;
                let step_height = self.optional(
                    t.step_height.as_ref(),
                    DEFAULT_LEDGE_STEP_HEIGHT,
                    "terrain `step_height`",
                    "greater than 0, at most 10 (metres)",
                    up_to_ten,
                );
                let height = match &t.height {
                    Some(h) => self.ranged(
                        h,
                        "terrain `height`",
                        "greater than 0, at most 10 (metres)",
                        up_to_ten,
                    ),
                    None => Some(DEFAULT_LEDGE_HEIGHT_STEPS * step_height),
                };
                let seed = self.terrain_seed(t.seed.as_ref());
                let (length, height, seed) = (length?, height?, seed?);
                if let Some(h) = &t.height {
                    if height < 2.0 * step_height {
                        self.push(
                            Problem::new(
                                ProblemKind::OutOfRange,
                                format!("terrain `height` is {height}, less than twice `step_height` ({step_height} m)"),
                            )
                            .at(h.span(), "under twice `step_height`")
                            .help(format!("ledges need room for an edge either way: set `height` to {} or more, or lower `step_height`", 2.0 * step_height)),
                        );
                        return None;
                    }
                }
                let ledges = TerrainFeature::Ledges {
                    at: at?,
                    length,
                    width,
                    step_height,
                    height,
                    seed,
                };
                if ledges.vertex_count() > MAX_TERRAIN_VERTICES {
                    self.push(
                        Problem::new(
                            ProblemKind::OutOfRange,
                            format!("ledges {length} m long and as narrow as {} m may need more than {MAX_TERRAIN_VERTICES} corners", width / 2.0),
                        )
                        .at(span.clone(), "this terrain")
                        .help("use a larger `width` or a shorter `length`"),
                    );
                    return None;
                }
                Some(ledges)
            }
            "gap" => {
                let width = metres(self, t.width.as_ref(), "width");
                let depth = self.optional(
                    t.depth.as_ref(),
                    DEFAULT_GAP_DEPTH,
                    "terrain `depth`",
                    "greater than 0 (metres)",
                    positive,
                );
                Some(TerrainFeature::Gap {
                    at: at?,
                    width: width?,
                    depth,
                })
            }
            _ => {
                let height = metres(self, t.height.as_ref(), "height");
                let thickness = self.optional(
                    t.thickness.as_ref(),
                    DEFAULT_WALL_THICKNESS,
                    "terrain `thickness`",
                    "greater than 0 (metres)",
                    positive,
                );
                Some(TerrainFeature::Wall {
                    at: at?,
                    height: height?,
                    thickness,
                })
            }
        };
        if ok { feature } else { None }
    }

    /// A terrain's `seed`: a whole number 0 or more, 1 when not given.
    fn terrain_seed(&mut self, seed: Option<&Spanned<i64>>) -> Option<u64> {
        let Some(s) = seed else {
            return Some(DEFAULT_TERRAIN_SEED.unsigned_abs());
        };
        match u64::try_from(*s.get_ref()) {
            Ok(seed) => Some(seed),
            Err(_) => {
                self.push(
                    Problem::new(
                        ProblemKind::OutOfRange,
                        format!(
                            "terrain `seed` is {}, but it must be 0 or more",
                            s.get_ref()
                        ),
                    )
                    .at(s.span(), "negative")
                    .help("use a whole number 0 or more"),
                );
                None
            }
        }
    }
}
