//! The creature file format as data: every table and key, in the format's
//! order, with its type, unit, default and one line of help.
//!
//! This is the one home of the format's shape. The reader's error messages
//! (which tables are lists), the web editor's document (the order of new
//! keys, which numbers are whole) and the editor's property panels (served as
//! JSON by `sinew serve`) all read it. Tests tie it to the serde structs the
//! reader parses (`file.rs`) key by key, and its defaults to what the reader
//! fills in. `docs/creature-format.md` is its prose.

use KeyDefault::{Described, IfWorld, NameRule, Nothing, Required, RestOffset, World};
use KeyType::{
    Bool, Integer, Kind, Name, Names, Number, Point, Tables, Text, ThreeNames, TwoNames,
};
use serde::Serialize;

use crate::creature::model::{
    DEFAULT_CONTRACTED_RATIO, DEFAULT_CONTRACTION_TIME, DEFAULT_FRICTION, DEFAULT_GRAVITY,
    DEFAULT_GRIP_DISTANCE, DEFAULT_ITERATIONS, DEFAULT_OPCODE_HZ, DEFAULT_PHYSICS_HZ,
    DEFAULT_STRETCHED_RATIO, DEFAULT_TORSION_SWING_DEGREES,
};

/// A particle's mass when it sets none, kg.
pub(crate) const DEFAULT_MASS: f64 = 1.0;
/// A spring's or torsion spring's damping when it sets none.
pub(crate) const DEFAULT_DAMPING: f64 = 0.0;
/// The floor's height when `[world]` sets none, m.
pub(crate) const DEFAULT_GROUND: f64 = 0.0;
/// Air damping when `[world]` sets none, 1/s.
pub(crate) const DEFAULT_AIR_DAMPING: f64 = 0.0;
/// Rough ground's distance between bumps, m.
pub(crate) const DEFAULT_ROUGH_SPACING: f64 = 0.1;
/// The seed of rough ground and ledges.
pub(crate) const DEFAULT_TERRAIN_SEED: i64 = 1;
/// The widest ledge, m.
pub(crate) const DEFAULT_LEDGE_WIDTH: f64 = 0.3;
/// The largest ledge edge, m.
pub(crate) const DEFAULT_LEDGE_STEP_HEIGHT: f64 = 0.05;
/// How much higher than `step_height` the highest ledge may be, when `height` is not set.
pub(crate) const DEFAULT_LEDGE_HEIGHT_STEPS: f64 = 3.0;
/// A gap's depth, m.
pub(crate) const DEFAULT_GAP_DEPTH: f64 = 1.0;
/// A wall's thickness, m.
pub(crate) const DEFAULT_WALL_THICKNESS: f64 = 0.05;

/// How a table is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TableForm {
    /// The file itself (its top-level keys).
    Top,
    /// A table written once: `[world]`.
    Single,
    /// An array of tables, one per part: `[[particle]]`.
    List,
}

/// The type of a key's value. Serialized as the editor's field types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum KeyType {
    /// A string.
    #[serde(rename = "text")]
    Text,
    /// A finite number (integers are read as numbers too).
    #[serde(rename = "number")]
    Number,
    /// A whole number.
    #[serde(rename = "int")]
    Integer,
    /// `[x, y]`, two numbers.
    #[serde(rename = "vec2")]
    Point,
    /// Two particle names.
    #[serde(rename = "names2")]
    TwoNames,
    /// Three particle names, the middle one the vertex.
    #[serde(rename = "names3")]
    ThreeNames,
    /// One particle name.
    #[serde(rename = "name")]
    Name,
    /// Any number of particle names.
    #[serde(rename = "names")]
    Names,
    /// `true` or `false`.
    #[serde(rename = "bool")]
    Bool,
    /// A terrain feature's kind, one of [`TERRAIN_KINDS`].
    #[serde(rename = "kind")]
    Kind,
    /// A table written once (its keys are its own [`Table`]).
    #[serde(rename = "table")]
    Table,
    /// An array of tables (its keys are its own [`Table`]).
    #[serde(rename = "tables")]
    Tables,
}

/// What a key is when the file leaves it out.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum KeyDefault {
    /// The key must be given.
    Required,
    /// This number.
    Number(f64),
    /// This point, `[x, y]`.
    Point([f64; 2]),
    /// This truth value.
    Bool(bool),
    /// `[world]`'s key of this name when the file sets it, else `otherwise`.
    World {
        /// The `[world]` key.
        key: &'static str,
        /// The value without it.
        otherwise: f64,
    },
    /// The key's rest value moved by this much (a torsion spring's angles:
    /// its starting bend plus or minus the swing), degrees.
    RestOffset(f64),
    /// A name made from the part's particles: `joined_between` (the two
    /// names joined by `-`), `middle_particle`, `particle`.
    NameRule(&'static str),
    /// `[world]`'s `key` scales it when set (`text` says how); else none.
    IfWorld {
        /// The `[world]` key.
        key: &'static str,
        /// What the default is with it (`muscle_strength × weight`).
        text: &'static str,
    },
    /// A default that depends on the rest of the file, described (`the feet`).
    Described(&'static str),
    /// No value: the feature is off (no force cap).
    Nothing,
}

/// One key of a table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Key {
    /// Its name in the file.
    pub key: &'static str,
    /// Its type.
    #[serde(rename = "type")]
    pub kind: KeyType,
    /// Its unit (`m`, `N/m`, `°`); empty when none.
    pub unit: &'static str,
    /// What it is when left out.
    pub default: KeyDefault,
    /// One line: what it does and its range.
    pub help: &'static str,
}

/// One table of the format.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Table {
    /// Its dotted path (`world.segment`); empty for the top level.
    pub path: &'static str,
    /// How it is written.
    pub form: TableForm,
    /// One of its parts, in words (`torsion spring`).
    pub singular: &'static str,
    /// Its heading (`Torsion springs`).
    pub plural: &'static str,
    /// Its keys, in the format's order.
    pub keys: &'static [Key],
}

/// One kind of terrain feature: the keys it takes after `kind` and `at`
/// ([`TERRAIN_COMMON`]), and the values the editor starts a new one with.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TerrainKind {
    /// Its `kind`.
    pub kind: &'static str,
    /// Its own keys, in the format's order.
    pub keys: &'static [Key],
    /// The values a new feature of this kind starts with (its required keys).
    pub start: &'static [(&'static str, f64)],
}

const fn key(
    key: &'static str,
    kind: KeyType,
    unit: &'static str,
    default: KeyDefault,
    help: &'static str,
) -> Key {
    Key {
        key,
        kind,
        unit,
        default,
        help,
    }
}

const fn number(v: f64) -> KeyDefault {
    KeyDefault::Number(v)
}

/// The keys every terrain feature has, `[[world.terrain]]` or a terrain file's `[[terrain]]`.
pub const TERRAIN_COMMON: &[Key] = &[
    key("kind", Kind, "", Required, "the shape of the feature"),
    key(
        "at",
        Number,
        "m",
        Required,
        "where along x the feature starts",
    ),
];

/// Every kind of terrain feature, in the format's order.
pub const TERRAIN_KINDS: &[TerrainKind] = &[
    TerrainKind {
        kind: "stairs",
        keys: &[
            key(
                "step_height",
                Number,
                "m",
                Required,
                "non-zero, at most 10 either way; negative goes down",
            ),
            key("step_depth", Number, "m", Required, "greater than 0"),
            key("count", Integer, "steps", Required, "1 to 1000"),
        ],
        start: &[("step_height", 0.05), ("step_depth", 0.3), ("count", 5.0)],
    },
    TerrainKind {
        kind: "step",
        keys: &[key(
            "height",
            Number,
            "m",
            Required,
            "non-zero, at most 10 either way",
        )],
        start: &[("height", 0.1)],
    },
    TerrainKind {
        kind: "slope",
        keys: &[
            key(
                "length",
                Number,
                "m",
                Required,
                "horizontal length, greater than 0",
            ),
            key(
                "angle",
                Number,
                "°",
                Required,
                "−60 to 60; positive climbs to the right",
            ),
        ],
        start: &[("length", 1.0), ("angle", 10.0)],
    },
    TerrainKind {
        kind: "rough",
        keys: &[
            key("length", Number, "m", Required, "greater than 0"),
            key(
                "amplitude",
                Number,
                "m",
                Required,
                "0 to 1: heights drawn from ± amplitude",
            ),
            key(
                "spacing",
                Number,
                "m",
                number(DEFAULT_ROUGH_SPACING),
                "distance between bumps, greater than 0",
            ),
            key(
                "seed",
                Integer,
                "",
                number(DEFAULT_TERRAIN_SEED as f64),
                "whole number, 0 or more; the same seed gives the same ground",
            ),
        ],
        start: &[("length", 2.0), ("amplitude", 0.02)],
    },
    TerrainKind {
        kind: "ledges",
        keys: &[
            key("length", Number, "m", Required, "greater than 0"),
            key(
                "width",
                Number,
                "m",
                number(DEFAULT_LEDGE_WIDTH),
                "widest ledge, greater than 0: each is drawn from half of it to all of it",
            ),
            key(
                "step_height",
                Number,
                "m",
                number(DEFAULT_LEDGE_STEP_HEIGHT),
                "largest edge, greater than 0, at most 10: each is a third of it to all of it, up or down",
            ),
            key(
                "height",
                Number,
                "m",
                Described("3 × step_height"),
                "highest ledge above the floor, at least twice step_height, at most 10",
            ),
            key(
                "seed",
                Integer,
                "",
                number(DEFAULT_TERRAIN_SEED as f64),
                "whole number, 0 or more; the same seed gives the same ground",
            ),
        ],
        start: &[("length", 2.0), ("step_height", 0.03)],
    },
    TerrainKind {
        kind: "gap",
        keys: &[
            key("width", Number, "m", Required, "greater than 0"),
            key(
                "depth",
                Number,
                "m",
                number(DEFAULT_GAP_DEPTH),
                "greater than 0",
            ),
        ],
        start: &[("width", 0.3)],
    },
    TerrainKind {
        kind: "wall",
        keys: &[
            key("height", Number, "m", Required, "greater than 0"),
            key(
                "thickness",
                Number,
                "m",
                number(DEFAULT_WALL_THICKNESS),
                "greater than 0",
            ),
        ],
        start: &[("height", 0.1)],
    },
];

const TABLE: KeyDefault = Nothing;

/// Every table of a creature file, the top level first, each in the format's order.
pub const TABLES: &[Table] = &[
    Table {
        path: "",
        form: TableForm::Top,
        singular: "creature",
        plural: "Creature",
        keys: &[
            key(
                "name",
                Text,
                "",
                Required,
                "the creature's name, used in listings and run stores",
            ),
            key(
                "world",
                KeyType::Table,
                "",
                TABLE,
                "the world: gravity, floor, muscles",
            ),
            key(
                "simulation",
                KeyType::Table,
                "",
                TABLE,
                "step rates and solver passes",
            ),
            key("particle", Tables, "", TABLE, "the body's point masses"),
            key("bone", Tables, "", TABLE, "rigid rods between particles"),
            key(
                "joint",
                Tables,
                "",
                TABLE,
                "limits of the bend between two bones",
            ),
            key("spring", Tables, "", TABLE, "linear muscles"),
            key("torsion_spring", Tables, "", TABLE, "angular muscles"),
            key("claw", Tables, "", TABLE, "particles that grip"),
            key(
                "senses",
                KeyType::Table,
                "",
                TABLE,
                "what the program may sense",
            ),
        ],
    },
    Table {
        path: "world",
        form: TableForm::Single,
        singular: "world",
        plural: "World",
        keys: &[
            key(
                "gravity",
                Point,
                "m/s²",
                KeyDefault::Point([DEFAULT_GRAVITY.x, DEFAULT_GRAVITY.y]),
                "[x, y]; [0, 0] turns gravity off",
            ),
            key(
                "ground",
                Number,
                "m",
                number(DEFAULT_GROUND),
                "height of the floor",
            ),
            key(
                "friction",
                Number,
                "0–1",
                number(DEFAULT_FRICTION),
                "floor friction, and of segments that set none",
            ),
            key(
                "air_damping",
                Number,
                "1/s",
                number(DEFAULT_AIR_DAMPING),
                "air resistance, 0 or more",
            ),
            key(
                "grip_distance",
                Number,
                "m",
                number(DEFAULT_GRIP_DISTANCE),
                "how close a gripping claw must be to anchor",
            ),
            key(
                "contraction_time",
                Number,
                "s",
                number(DEFAULT_CONTRACTION_TIME),
                "every muscle's full contraction time, 0 to 60; 0 is the paper's instant switch",
            ),
            key(
                "muscle_strength",
                Number,
                "body weights",
                Nothing,
                "every muscle's force cap as a multiple of the body's weight; default uncapped",
            ),
            key(
                "segment",
                Tables,
                "",
                TABLE,
                "solid line segments: walls and ramps",
            ),
            key(
                "terrain",
                Tables,
                "",
                TABLE,
                "terrain features along the floor",
            ),
        ],
    },
    Table {
        path: "simulation",
        form: TableForm::Single,
        singular: "simulation",
        plural: "Simulation",
        keys: &[
            key(
                "physics_hz",
                Integer,
                "1/s",
                number(DEFAULT_PHYSICS_HZ as f64),
                "physics steps per second, 1 to 100000",
            ),
            key(
                "opcode_hz",
                Integer,
                "1/s",
                number(DEFAULT_OPCODE_HZ as f64),
                "op-codes per second, 1 to 100000",
            ),
            key(
                "iterations",
                Integer,
                "passes",
                number(DEFAULT_ITERATIONS as f64),
                "constraint passes per step, 1 to 1000",
            ),
        ],
    },
    Table {
        path: "particle",
        form: TableForm::List,
        singular: "particle",
        plural: "Particles",
        keys: &[
            key(
                "name",
                Text,
                "",
                Required,
                "unique among particles; parts refer to it by this name",
            ),
            key(
                "position",
                Point,
                "m",
                Required,
                "starting position [x, y]; y is up",
            ),
            key("mass", Number, "kg", number(DEFAULT_MASS), "greater than 0"),
        ],
    },
    Table {
        path: "bone",
        form: TableForm::List,
        singular: "bone",
        plural: "Bones",
        keys: &[key(
            "between",
            TwoNames,
            "",
            Required,
            "a rigid rod; its length is the starting distance",
        )],
    },
    Table {
        path: "joint",
        form: TableForm::List,
        singular: "joint",
        plural: "Joints",
        keys: &[
            key(
                "particles",
                ThreeNames,
                "",
                Required,
                "[a, b, c]: b is the joint",
            ),
            key(
                "min_angle",
                Number,
                "°",
                Required,
                "smallest bend, −180 to 180, at most max_angle",
            ),
            key(
                "max_angle",
                Number,
                "°",
                Required,
                "largest bend, −180 to 180, at least min_angle",
            ),
        ],
    },
    Table {
        path: "spring",
        form: TableForm::List,
        singular: "spring",
        plural: "Springs",
        keys: &[
            key(
                "name",
                Text,
                "",
                NameRule("joined_between"),
                "unique among springs; default the two particle names joined by -",
            ),
            key(
                "between",
                TwoNames,
                "",
                Required,
                "a linear muscle between two particles",
            ),
            key(
                "stiffness",
                Number,
                "N/m",
                Required,
                "spring constant, greater than 0",
            ),
            key(
                "damping",
                Number,
                "N·s/m",
                number(DEFAULT_DAMPING),
                "0 or more",
            ),
            key(
                "contracted",
                Number,
                "× rest",
                number(DEFAULT_CONTRACTED_RATIO),
                "contracted length as a fraction of the rest length, above 0, at most 1",
            ),
            key(
                "stretched",
                Number,
                "× rest",
                number(DEFAULT_STRETCHED_RATIO),
                "stretched length as a multiple of the rest length, 1 to 100",
            ),
            key(
                "contraction_time",
                Number,
                "s",
                World {
                    key: "contraction_time",
                    otherwise: DEFAULT_CONTRACTION_TIME,
                },
                "relaxed to contracted time, 0 to 60; default [world] contraction_time",
            ),
            key(
                "max_force",
                Number,
                "N",
                IfWorld {
                    key: "muscle_strength",
                    text: "muscle_strength × weight",
                },
                "force cap, greater than 0; default [world] muscle_strength × weight, or uncapped",
            ),
        ],
    },
    Table {
        path: "torsion_spring",
        form: TableForm::List,
        singular: "torsion spring",
        plural: "Torsion springs",
        keys: &[
            key(
                "name",
                Text,
                "",
                NameRule("middle_particle"),
                "unique among torsion springs; default the middle particle's name",
            ),
            key(
                "particles",
                ThreeNames,
                "",
                Required,
                "[a, b, c]: the torque acts at b",
            ),
            key(
                "stiffness",
                Number,
                "N·m/rad",
                Required,
                "angular spring constant, greater than 0",
            ),
            key(
                "damping",
                Number,
                "N·m·s/rad",
                number(DEFAULT_DAMPING),
                "0 or more",
            ),
            key(
                "contracted_angle",
                Number,
                "°",
                RestOffset(-DEFAULT_TORSION_SWING_DEGREES),
                "natural bend when contracted, −180 to 180; default rest − 45°",
            ),
            key(
                "stretched_angle",
                Number,
                "°",
                RestOffset(DEFAULT_TORSION_SWING_DEGREES),
                "natural bend when stretched, −180 to 180; default rest + 45°",
            ),
            key(
                "contraction_time",
                Number,
                "s",
                World {
                    key: "contraction_time",
                    otherwise: DEFAULT_CONTRACTION_TIME,
                },
                "0 to 60; default [world] contraction_time",
            ),
            key(
                "max_torque",
                Number,
                "N·m",
                IfWorld {
                    key: "muscle_strength",
                    text: "muscle_strength × weight × arm",
                },
                "torque cap, greater than 0",
            ),
        ],
    },
    Table {
        path: "claw",
        form: TableForm::List,
        singular: "claw",
        plural: "Claws",
        keys: &[
            key(
                "name",
                Text,
                "",
                NameRule("particle"),
                "unique among claws; default the particle's name",
            ),
            key(
                "particle",
                Name,
                "",
                Required,
                "the particle that grips; at most one claw per particle",
            ),
        ],
    },
    Table {
        path: "world.segment",
        form: TableForm::List,
        singular: "segment",
        plural: "Segments",
        keys: &[
            key("from", Point, "m", Required, "one end [x, y]"),
            key(
                "to",
                Point,
                "m",
                Required,
                "the other end; a particle on the line counts as on the left of from → to",
            ),
            key(
                "friction",
                Number,
                "0–1",
                World {
                    key: "friction",
                    otherwise: DEFAULT_FRICTION,
                },
                "default [world] friction",
            ),
        ],
    },
    Table {
        path: "world.terrain",
        form: TableForm::List,
        singular: "terrain feature",
        plural: "Terrain",
        // `kind`, `at`, then the keys of the kind: see [`TERRAIN_KINDS`].
        keys: TERRAIN_COMMON,
    },
    Table {
        path: "senses",
        form: TableForm::Single,
        singular: "senses",
        plural: "Senses",
        keys: &[
            key(
                "touch",
                Names,
                "",
                Described("the feet"),
                "particles whose touch is sensed; default the feet (near the ground at the start) and every claw's particle",
            ),
            key(
                "joints",
                Bool,
                "",
                KeyDefault::Bool(true),
                "sense each joint's bend (above the middle of its range or not)",
            ),
            key(
                "torsion_springs",
                Bool,
                "",
                KeyDefault::Bool(true),
                "sense each torsion spring's bend (above its rest angle or not)",
            ),
        ],
    },
];

/// The path of a terrain file's own array of tables (`[[terrain]]`), whose
/// keys are those of `world.terrain`.
pub const TERRAIN_FILE_LIST: &str = "terrain";

/// The whole schema, as `sinew serve` gives it to the editor.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Schema {
    /// [`TABLES`].
    pub tables: &'static [Table],
    /// [`TERRAIN_COMMON`].
    pub terrain_common: &'static [Key],
    /// [`TERRAIN_KINDS`].
    pub terrain_kinds: &'static [TerrainKind],
}

/// The whole schema.
pub const SCHEMA: Schema = Schema {
    tables: TABLES,
    terrain_common: TERRAIN_COMMON,
    terrain_kinds: TERRAIN_KINDS,
};

impl Schema {
    /// The table at `path` (`world.segment`), if the format has one.
    #[must_use]
    pub fn table(&self, path: &str) -> Option<&'static Table> {
        self.tables.iter().find(|t| t.path == path)
    }

    /// The terrain kind named `kind`, if there is one.
    #[must_use]
    pub fn terrain_kind(&self, kind: &str) -> Option<&'static TerrainKind> {
        self.terrain_kinds.iter().find(|k| k.kind == kind)
    }

    /// `true` when `path` is written as an array of tables (`particle`,
    /// `world.segment`, or a terrain file's `terrain`).
    #[must_use]
    pub fn is_table_list(&self, path: &str) -> bool {
        path == TERRAIN_FILE_LIST || self.table(path).is_some_and(|t| t.form == TableForm::List)
    }

    /// `true` when `path` is a table written once (`world`).
    #[must_use]
    pub fn is_single_table(&self, path: &str) -> bool {
        self.table(path)
            .is_some_and(|t| t.form == TableForm::Single)
    }

    /// Every key of a terrain feature: the common ones, then each kind's in
    /// order, each once.
    #[must_use]
    pub fn terrain_keys(&self) -> Vec<&'static str> {
        let mut keys: Vec<&'static str> = self.terrain_common.iter().map(|k| k.key).collect();
        for kind in self.terrain_kinds {
            for k in kind.keys {
                if !keys.contains(&k.key) {
                    keys.push(k.key);
                }
            }
        }
        keys
    }

    /// The keys of the table at `path` in the format's order (for
    /// `world.terrain` and a terrain file's `terrain`, every terrain key).
    #[must_use]
    pub fn key_order(&self, path: &str) -> Vec<&'static str> {
        if path == "world.terrain" || path == TERRAIN_FILE_LIST {
            return self.terrain_keys();
        }
        self.table(path)
            .map_or_else(Vec::new, |t| t.keys.iter().map(|k| k.key).collect())
    }

    /// `true` when the key `key` of any table is a whole number.
    #[must_use]
    pub fn is_integer_key(&self, key: &str) -> bool {
        self.tables
            .iter()
            .flat_map(|t| t.keys)
            .chain(self.terrain_kinds.iter().flat_map(|k| k.keys))
            .any(|k| k.key == key && k.kind == KeyType::Integer)
    }
}

#[cfg(test)]
mod tests {
    use serde_aux::serde_introspection::serde_introspect;

    use super::*;
    use crate::creature::file::{
        BoneFile, ClawFile, CreatureFile, JointFile, ParticleFile, SegmentFile, SensesFile,
        SimulationFile, SpringFile, TerrainFeatureFile, TerrainFile, TorsionSpringFile, WorldFile,
    };
    use crate::terrain::{Terrain, TerrainFeature};
    use crate::{Creature, Vec2};

    fn keys(path: &str) -> Vec<&'static str> {
        SCHEMA.key_order(path)
    }

    #[test]
    fn every_table_has_the_keys_the_reader_reads_in_order() {
        let read: [(&str, &[&str]); 11] = [
            ("", serde_introspect::<CreatureFile>()),
            ("world", serde_introspect::<WorldFile>()),
            ("simulation", serde_introspect::<SimulationFile>()),
            ("particle", serde_introspect::<ParticleFile>()),
            ("bone", serde_introspect::<BoneFile>()),
            ("joint", serde_introspect::<JointFile>()),
            ("spring", serde_introspect::<SpringFile>()),
            ("torsion_spring", serde_introspect::<TorsionSpringFile>()),
            ("claw", serde_introspect::<ClawFile>()),
            ("world.segment", serde_introspect::<SegmentFile>()),
            ("senses", serde_introspect::<SensesFile>()),
        ];
        for (path, fields) in read {
            assert_eq!(keys(path), fields, "[{path}]");
        }
        assert_eq!(
            keys("world.terrain"),
            serde_introspect::<TerrainFeatureFile>()
        );
        assert_eq!(
            serde_introspect::<TerrainFile>(),
            ["name", TERRAIN_FILE_LIST]
        );
        // Every table but the top level is a key of its parent, with its form.
        let mut listed: Vec<&str> = TABLES.iter().map(|t| t.path).collect();
        listed.sort_unstable();
        let mut from_keys: Vec<String> = vec![String::new()];
        for t in TABLES {
            for k in t
                .keys
                .iter()
                .filter(|k| matches!(k.kind, KeyType::Table | Tables))
            {
                let path = if t.path.is_empty() {
                    k.key.to_owned()
                } else {
                    format!("{}.{}", t.path, k.key)
                };
                let form = SCHEMA.table(&path).expect(&path).form;
                assert_eq!(form == TableForm::List, k.kind == Tables, "{path}");
                from_keys.push(path);
            }
        }
        from_keys.sort_unstable();
        assert_eq!(listed, from_keys);
    }

    #[test]
    fn every_terrain_kind_is_read_with_its_keys_alone() {
        for kind in TERRAIN_KINDS {
            // The editor's start values are a feature the reader takes.
            let mut text = format!("[[terrain]]\nkind = \"{}\"\nat = 1.0\n", kind.kind);
            for (key, value) in kind.start {
                let integer = SCHEMA.is_integer_key(key);
                text += &if integer {
                    format!("{key} = {value:.0}\n")
                } else {
                    format!("{key} = {value:?}\n")
                };
            }
            let terrain = Terrain::from_toml(&text, "t").unwrap_or_else(|e| panic!("{text}\n{e}"));
            assert_eq!(terrain.features.len(), 1);
            // A key of another kind is refused.
            let other = terrain_keys_of_others(kind);
            let bad = format!("{text}{} = 1\n", other);
            let err = Terrain::from_toml(&bad, "t").expect_err(&bad);
            assert!(
                err.to_string().contains(&format!("has no key `{other}`")),
                "{err}"
            );
        }
        assert!(SCHEMA.terrain_kind("stairs").is_some());
        assert!(SCHEMA.terrain_kind("nonsense").is_none());
    }

    fn terrain_keys_of_others(kind: &TerrainKind) -> &'static str {
        SCHEMA
            .terrain_keys()
            .into_iter()
            .find(|k| *k != "kind" && *k != "at" && !kind.keys.iter().any(|o| o.key == *k))
            .expect("a key of another kind")
    }

    fn number(path: &str, key: &str) -> f64 {
        let found = SCHEMA
            .table(path)
            .and_then(|t| t.keys.iter().find(|k| k.key == key))
            .or_else(|| {
                TERRAIN_KINDS
                    .iter()
                    .flat_map(|k| k.keys)
                    .find(|k| format!("terrain.{}", k.key) == format!("{path}.{key}"))
            })
            .unwrap_or_else(|| panic!("no key {path}.{key}"));
        match found.default {
            KeyDefault::Number(v) | KeyDefault::World { otherwise: v, .. } => v,
            other => panic!("{path}.{key} has the default {other:?}"),
        }
    }

    const MINIMAL: &str = r#"
name = "minimal"
[world]
terrain = [{ kind = "rough", at = 5.0, length = 1.0, amplitude = 0.01 },
           { kind = "ledges", at = 7.0, length = 1.0 },
           { kind = "gap", at = 9.0, width = 0.2 },
           { kind = "wall", at = 11.0, height = 0.1 }]
segment = [{ from = [-5.0, 1.0], to = [-4.0, 1.0] }]
[[particle]]
name = "a"
position = [0.0, 0.5]
[[particle]]
name = "b"
position = [0.5, 0.5]
[[particle]]
name = "c"
position = [1.0, 0.6]
[[bone]]
between = ["a", "b"]
[[spring]]
between = ["b", "c"]
stiffness = 100.0
[[torsion_spring]]
particles = ["a", "b", "c"]
stiffness = 1.0
[[claw]]
particle = "a"
"#;

    #[test]
    fn the_defaults_are_what_the_reader_fills_in() {
        let c = Creature::from_toml(MINIMAL).expect("a creature");
        let w = c.world();
        let KeyDefault::Point(g) = SCHEMA.table("world").unwrap().keys[0].default else {
            panic!("gravity's default is a point");
        };
        assert_eq!(w.gravity, Vec2::new(g[0], g[1]));
        assert_eq!(w.ground, number("world", "ground"));
        assert_eq!(w.friction, number("world", "friction"));
        assert_eq!(w.air_damping, number("world", "air_damping"));
        assert_eq!(w.grip_distance, number("world", "grip_distance"));
        assert_eq!(w.contraction_time, number("world", "contraction_time"));
        assert_eq!(w.muscle_strength, None);
        assert_eq!(w.segments[0].friction, number("world.segment", "friction"));
        let s = c.simulation();
        assert_eq!(f64::from(s.physics_hz), number("simulation", "physics_hz"));
        assert_eq!(f64::from(s.opcode_hz), number("simulation", "opcode_hz"));
        assert_eq!(f64::from(s.iterations), number("simulation", "iterations"));
        assert_eq!(c.particles()[0].mass, number("particle", "mass"));
        let spring = &c.springs()[0];
        assert_eq!(spring.name, "b-c");
        assert_eq!(spring.damping, number("spring", "damping"));
        assert_eq!(spring.contracted, number("spring", "contracted"));
        assert_eq!(spring.stretched, number("spring", "stretched"));
        assert_eq!(
            spring.contraction_time,
            number("spring", "contraction_time")
        );
        assert_eq!(spring.max_force, None);
        let t = &c.torsion_springs()[0];
        assert_eq!(t.name, "b");
        assert_eq!(t.damping, number("torsion_spring", "damping"));
        let swing = |key| match SCHEMA
            .table("torsion_spring")
            .unwrap()
            .keys
            .iter()
            .find(|k| k.key == key)
            .unwrap()
            .default
        {
            KeyDefault::RestOffset(d) => d.to_radians(),
            other => panic!("{other:?}"),
        };
        assert!((t.contracted_angle - (t.rest_angle + swing("contracted_angle"))).abs() < 1e-12);
        assert!((t.stretched_angle - (t.rest_angle + swing("stretched_angle"))).abs() < 1e-12);
        assert_eq!(t.max_torque, None);
        assert_eq!(c.claws()[0].name, "a");
        let features = &w.terrain;
        let TerrainFeature::Rough { spacing, seed, .. } = features[0] else {
            panic!("rough first");
        };
        assert_eq!(spacing, number("terrain", "spacing"));
        assert_eq!(seed as f64, number("terrain", "seed"));
        let TerrainFeature::Ledges {
            width,
            step_height,
            height,
            ..
        } = features[1]
        else {
            panic!("ledges second");
        };
        let ledges = SCHEMA.terrain_kind("ledges").unwrap();
        let default = |key| match ledges.keys.iter().find(|k| k.key == key).unwrap().default {
            KeyDefault::Number(v) => v,
            other => panic!("{other:?}"),
        };
        assert_eq!(width, default("width"));
        assert_eq!(step_height, default("step_height"));
        assert_eq!(height, DEFAULT_LEDGE_HEIGHT_STEPS * step_height);
        let TerrainFeature::Gap { depth, .. } = features[2] else {
            panic!("gap third");
        };
        assert_eq!(depth, number("terrain", "depth"));
        let TerrainFeature::Wall { thickness, .. } = features[3] else {
            panic!("wall fourth");
        };
        assert_eq!(thickness, number("terrain", "thickness"));
        let senses = SCHEMA.table("senses").unwrap();
        assert!(
            senses
                .keys
                .iter()
                .all(|k| k.default != KeyDefault::Bool(false))
        );
    }

    #[test]
    fn world_defaults_name_world_keys() {
        let world = keys("world");
        for t in TABLES {
            for k in t.keys {
                if let KeyDefault::World { key, .. } | KeyDefault::IfWorld { key, .. } = k.default {
                    assert!(
                        world.contains(&key),
                        "{}.{} names [world] {key}",
                        t.path,
                        k.key
                    );
                }
            }
        }
        assert!(SCHEMA.is_integer_key("count") && SCHEMA.is_integer_key("physics_hz"));
        assert!(!SCHEMA.is_integer_key("mass"));
        assert!(SCHEMA.is_table_list("world.segment") && SCHEMA.is_table_list("terrain"));
        assert!(SCHEMA.is_single_table("senses") && !SCHEMA.is_single_table("particle"));
    }
}
