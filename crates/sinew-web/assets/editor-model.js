// The creature editor's document: the creature file as JSON (keys exactly as in
// docs/creature-format.md), the keys each part has with units, defaults and help, and the
// edits that keep references by name consistent (rename, delete, add).

/** The arrays of tables of the document, in the order the parts list shows them. */
export const SECTIONS = ["particle", "bone", "joint", "spring", "torsion_spring", "claw", "world.segment"];

/** Human names of the sections. */
export const SECTION_NAMES = {
  particle: ["particle", "Particles"],
  bone: ["bone", "Bones"],
  joint: ["joint", "Joints"],
  spring: ["spring", "Springs"],
  torsion_spring: ["torsion spring", "Torsion springs"],
  claw: ["claw", "Claws"],
  "world.segment": ["segment", "Segments"],
  "world.terrain": ["terrain feature", "Terrain"],
  world: ["world", "World"],
  simulation: ["simulation", "Simulation"],
  senses: ["senses", "Senses"],
  "": ["creature", "Creature"],
};

/**
 * The keys of every table. `type`: text | number | int | vec2 | names2 | names3 | name | bool |
 * kind | names. `required` keys have no default; `def` is the default shown as placeholder
 * (a string, or a function of the document and the entry).
 */
export const FIELDS = {
  "": [{ key: "name", type: "text", required: true, help: "the creature's name, used in listings and run stores" }],
  particle: [
    { key: "name", type: "text", required: true, help: "unique among particles; parts refer to it by this name" },
    { key: "position", type: "vec2", unit: "m", required: true, help: "starting position [x, y]; y is up" },
    { key: "mass", type: "number", unit: "kg", def: "1", help: "greater than 0" },
  ],
  bone: [{ key: "between", type: "names2", required: true, help: "a rigid rod; its length is the starting distance" }],
  joint: [
    { key: "particles", type: "names3", required: true, help: "[a, b, c]: b is the joint" },
    { key: "min_angle", type: "number", unit: "°", required: true, help: "smallest bend, −180 to 180, at most max_angle" },
    { key: "max_angle", type: "number", unit: "°", required: true, help: "largest bend, −180 to 180, at least min_angle" },
  ],
  spring: [
    { key: "name", type: "text", def: (d, e) => (e.between || []).join("-"), help: "unique among springs; default the two particle names joined by -" },
    { key: "between", type: "names2", required: true, help: "a linear muscle between two particles" },
    { key: "stiffness", type: "number", unit: "N/m", required: true, help: "spring constant, greater than 0" },
    { key: "damping", type: "number", unit: "N·s/m", def: "0", help: "0 or more" },
    { key: "contracted", type: "number", unit: "× rest", def: "0.5", help: "contracted length as a fraction of the rest length, above 0, at most 1" },
    { key: "stretched", type: "number", unit: "× rest", def: "2", help: "stretched length as a multiple of the rest length, 1 to 100" },
    { key: "contraction_time", type: "number", unit: "s", def: (d) => worldValue(d, "contraction_time", "0.15"), help: "relaxed to contracted time, 0 to 60; default [world] contraction_time" },
    { key: "max_force", type: "number", unit: "N", def: (d) => (worldHas(d, "muscle_strength") ? "muscle_strength × weight" : "none"), help: "force cap, greater than 0; default [world] muscle_strength × weight, or uncapped" },
  ],
  torsion_spring: [
    { key: "name", type: "text", def: (d, e) => (e.particles || [])[1] || "", help: "unique among torsion springs; default the middle particle's name" },
    { key: "particles", type: "names3", required: true, help: "[a, b, c]: the torque acts at b" },
    { key: "stiffness", type: "number", unit: "N·m/rad", required: true, help: "angular spring constant, greater than 0" },
    { key: "damping", type: "number", unit: "N·m·s/rad", def: "0", help: "0 or more" },
    { key: "contracted_angle", type: "number", unit: "°", def: (d, e) => restDefault(d, e, -45), help: "natural bend when contracted, −180 to 180; default rest − 45°" },
    { key: "stretched_angle", type: "number", unit: "°", def: (d, e) => restDefault(d, e, 45), help: "natural bend when stretched, −180 to 180; default rest + 45°" },
    { key: "contraction_time", type: "number", unit: "s", def: (d) => worldValue(d, "contraction_time", "0.15"), help: "0 to 60; default [world] contraction_time" },
    { key: "max_torque", type: "number", unit: "N·m", def: (d) => (worldHas(d, "muscle_strength") ? "muscle_strength × weight × arm" : "none"), help: "torque cap, greater than 0" },
  ],
  claw: [
    { key: "name", type: "text", def: (d, e) => e.particle || "", help: "unique among claws; default the particle's name" },
    { key: "particle", type: "name", required: true, help: "the particle that grips; at most one claw per particle" },
  ],
  "world.segment": [
    { key: "from", type: "vec2", unit: "m", required: true, help: "one end [x, y]" },
    { key: "to", type: "vec2", unit: "m", required: true, help: "the other end; a particle on the line counts as on the left of from → to" },
    { key: "friction", type: "number", unit: "0–1", def: (d) => worldValue(d, "friction", "0.8"), help: "default [world] friction" },
  ],
  world: [
    { key: "gravity", type: "vec2", unit: "m/s²", def: ["0", "-9.81"], help: "[x, y]; [0, 0] turns gravity off" },
    { key: "ground", type: "number", unit: "m", def: "0", help: "height of the floor" },
    { key: "friction", type: "number", unit: "0–1", def: "0.8", help: "floor friction, and of segments that set none" },
    { key: "air_damping", type: "number", unit: "1/s", def: "0", help: "air resistance, 0 or more" },
    { key: "grip_distance", type: "number", unit: "m", def: "0.01", help: "how close a gripping claw must be to anchor" },
    { key: "contraction_time", type: "number", unit: "s", def: "0.15", help: "every muscle's full contraction time, 0 to 60; 0 is the paper's instant switch" },
    { key: "muscle_strength", type: "number", unit: "body weights", def: "none", help: "every muscle's force cap as a multiple of the body's weight; default uncapped" },
  ],
  simulation: [
    { key: "physics_hz", type: "int", unit: "1/s", def: "500", help: "physics steps per second, 1 to 100000" },
    { key: "opcode_hz", type: "int", unit: "1/s", def: "200", help: "op-codes per second, 1 to 100000" },
    { key: "iterations", type: "int", unit: "passes", def: "4", help: "constraint passes per step, 1 to 1000" },
  ],
  senses: [
    { key: "touch", type: "names", def: "the feet", help: "particles whose touch is sensed; default the feet (near the ground at the start) and every claw's particle" },
    { key: "joints", type: "bool", def: "true", help: "sense each joint's bend (above the middle of its range or not)" },
    { key: "torsion_springs", type: "bool", def: "true", help: "sense each torsion spring's bend (above its rest angle or not)" },
  ],
};

/** Terrain kinds, their keys (after `kind` and `at`), and the values a new feature starts with. */
export const TERRAIN = {
  stairs: {
    keys: [
      { key: "step_height", type: "number", unit: "m", required: true, help: "non-zero, at most 10 either way; negative goes down" },
      { key: "step_depth", type: "number", unit: "m", required: true, help: "greater than 0" },
      { key: "count", type: "int", unit: "steps", required: true, help: "1 to 1000" },
    ],
    start: { step_height: 0.05, step_depth: 0.3, count: 5 },
  },
  step: { keys: [{ key: "height", type: "number", unit: "m", required: true, help: "non-zero, at most 10 either way" }], start: { height: 0.1 } },
  slope: {
    keys: [
      { key: "length", type: "number", unit: "m", required: true, help: "horizontal length, greater than 0" },
      { key: "angle", type: "number", unit: "°", required: true, help: "−60 to 60; positive climbs to the right" },
    ],
    start: { length: 1, angle: 10 },
  },
  rough: {
    keys: [
      { key: "length", type: "number", unit: "m", required: true, help: "greater than 0" },
      { key: "amplitude", type: "number", unit: "m", required: true, help: "0 to 1: heights drawn from ± amplitude" },
      { key: "spacing", type: "number", unit: "m", def: "0.1", help: "distance between bumps, greater than 0" },
      { key: "seed", type: "int", unit: "", def: "1", help: "whole number, 0 or more; the same seed gives the same ground" },
    ],
    start: { length: 2, amplitude: 0.02 },
  },
  ledges: {
    keys: [
      { key: "length", type: "number", unit: "m", required: true, help: "greater than 0" },
      { key: "width", type: "number", unit: "m", def: "0.3", help: "widest ledge, greater than 0: each is drawn from half of it to all of it" },
      { key: "step_height", type: "number", unit: "m", def: "0.05", help: "largest edge, greater than 0, at most 10: each is a third of it to all of it, up or down" },
      { key: "height", type: "number", unit: "m", def: "3 × step_height", help: "highest ledge above the floor, at least twice step_height, at most 10" },
      { key: "seed", type: "int", unit: "", def: "1", help: "whole number, 0 or more; the same seed gives the same ground" },
    ],
    start: { length: 2, step_height: 0.03 },
  },
  gap: {
    keys: [
      { key: "width", type: "number", unit: "m", required: true, help: "greater than 0" },
      { key: "depth", type: "number", unit: "m", def: "1", help: "greater than 0" },
    ],
    start: { width: 0.3 },
  },
  wall: {
    keys: [
      { key: "height", type: "number", unit: "m", required: true, help: "greater than 0" },
      { key: "thickness", type: "number", unit: "m", def: "0.05", help: "greater than 0" },
    ],
    start: { height: 0.1 },
  },
};
/** The keys every terrain feature has. */
export const TERRAIN_COMMON = [
  { key: "kind", type: "kind", required: true, help: "the shape of the feature" },
  { key: "at", type: "number", unit: "m", required: true, help: "where along x the feature starts" },
];

function worldHas(doc, key) {
  return doc.world && doc.world[key] !== undefined;
}

function worldValue(doc, key, fallback) {
  return worldHas(doc, key) ? String(doc.world[key]) : fallback;
}

function restDefault(doc, entry, offset) {
  const bend = bendOf(doc, entry.particles);
  if (bend === null) return `rest ${offset < 0 ? "−" : "+"} 45°`;
  return String(round(Math.max(-180, Math.min(180, bend + offset)), 1));
}

/** The placeholder of a field for an entry: its default, or "required". */
export function placeholder(field, doc, entry) {
  if (field.required) return "required";
  const def = typeof field.def === "function" ? field.def(doc, entry || {}) : field.def;
  return def === undefined ? "" : def;
}

/** `value` rounded to `digits` decimals, without float noise (0.15000000000000002 → 0.15). */
export function round(value, digits = 6) {
  return Number(value.toFixed(digits));
}

/** The array of a section ("world.segment" lives under world), creating it when `create`. */
export function list(doc, section, create = false) {
  if (section === "world.segment" || section === "world.terrain") {
    const key = section.slice(6);
    if (!doc.world) {
      if (!create) return [];
      doc.world = {};
    }
    if (!Array.isArray(doc.world[key])) {
      if (!create) return [];
      doc.world[key] = [];
    }
    return doc.world[key];
  }
  if (!Array.isArray(doc[section])) {
    if (!create) return [];
    doc[section] = [];
  }
  return doc[section];
}

/** The table a selection names: an entry of an array, or world / simulation / senses / the top level. */
export function entryOf(doc, section, index) {
  if (section === "") return doc;
  if (section === "world" || section === "simulation" || section === "senses") return doc[section] || null;
  const items = list(doc, section);
  return index !== null && index >= 0 && index < items.length ? items[index] : null;
}

/** Particle index by name (the first one with that name), or -1. */
export function particleIndex(doc, name) {
  return list(doc, "particle").findIndex((p) => p.name === name);
}

/** The position of a named particle as finite numbers, or null. */
export function positionOf(doc, name) {
  const p = list(doc, "particle").find((q) => q.name === name);
  return p ? finitePoint(p.position) : null;
}

/** `[x, y]` if both are finite numbers, else null. */
export function finitePoint(v) {
  return Array.isArray(v) && v.length === 2 && Number.isFinite(v[0]) && Number.isFinite(v[1]) ? v : null;
}

/** The bend at the middle of three named particles, degrees in (−180, 180], or null. */
export function bendOf(doc, names) {
  if (!Array.isArray(names) || names.length !== 3) return null;
  const [a, b, c] = names.map((n) => positionOf(doc, n));
  if (!a || !b || !c) return null;
  const u = [b[0] - a[0], b[1] - a[1]];
  const v = [c[0] - b[0], c[1] - b[1]];
  if (Math.hypot(...u) === 0 || Math.hypot(...v) === 0) return null;
  let angle = (Math.atan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]) * 180) / Math.PI;
  if (angle <= -180) angle += 360;
  return angle;
}

/** The particle names an entry refers to (with the key and position in that key). */
export function references(section, entry) {
  switch (section) {
    case "bone":
    case "spring":
      return Array.isArray(entry.between) ? entry.between : [];
    case "joint":
    case "torsion_spring":
      return Array.isArray(entry.particles) ? entry.particles : [];
    case "claw":
      return [entry.particle];
    default:
      return [];
  }
}

/** A short label of an entry for lists and messages. */
export function labelOf(doc, section, index) {
  const e = entryOf(doc, section, index);
  if (!e) return SECTION_NAMES[section] ? SECTION_NAMES[section][0] : section;
  const names = (xs) => (Array.isArray(xs) ? xs.map(String).join(" – ") : "?");
  switch (section) {
    case "particle":
      return String(e.name ?? "?");
    case "bone":
      return names(e.between);
    case "joint":
      return names(e.particles);
    case "spring":
      return e.name ? `${e.name} (${names(e.between)})` : names(e.between);
    case "torsion_spring":
      return e.name ? `${e.name} (${names(e.particles)})` : names(e.particles);
    case "claw":
      return e.name ? `${e.name} (on ${e.particle})` : `on ${e.particle}`;
    case "world.segment": {
      const f = finitePoint(e.from);
      const t = finitePoint(e.to);
      return f && t ? `[${f.join(", ")}] → [${t.join(", ")}]` : "segment";
    }
    case "world.terrain":
      return `${e.kind} at ${e.at} m`;
    default:
      return section;
  }
}

/** A particle name not used yet: p1, p2, ... */
export function freshParticleName(doc) {
  const used = new Set(list(doc, "particle").map((p) => p.name));
  for (let i = 1; ; i += 1) {
    if (!used.has(`p${i}`)) return `p${i}`;
  }
}

/**
 * Renames particle `index` to `name` in `doc` (in place), and every reference to it, when
 * both names are its own alone (a name another particle has is ambiguous: then only the
 * particle is renamed, and renaming it back undoes it).
 */
export function renameParticle(doc, index, name) {
  const particles = list(doc, "particle");
  const old = particles[index].name;
  const taken = (n) => particles.some((p, i) => i !== index && p.name === n);
  particles[index].name = name;
  if (typeof old !== "string" || taken(old) || taken(name)) return;
  const swap = (n) => (n === old ? name : n);
  for (const e of list(doc, "bone")) if (Array.isArray(e.between)) e.between = e.between.map(swap);
  for (const e of list(doc, "spring")) if (Array.isArray(e.between)) e.between = e.between.map(swap);
  for (const e of list(doc, "joint")) if (Array.isArray(e.particles)) e.particles = e.particles.map(swap);
  for (const e of list(doc, "torsion_spring")) if (Array.isArray(e.particles)) e.particles = e.particles.map(swap);
  for (const e of list(doc, "claw")) if (e.particle === old) e.particle = name;
  if (doc.senses && Array.isArray(doc.senses.touch)) doc.senses.touch = doc.senses.touch.map(swap);
}

/** What deleting particle `index` takes with it: `{section: count}` of the parts that use it. */
export function dependents(doc, index) {
  const particles = list(doc, "particle");
  const name = particles[index].name;
  if (particles.filter((p) => p.name === name).length > 1) return {};
  const out = {};
  for (const section of ["bone", "joint", "spring", "torsion_spring", "claw"]) {
    const n = list(doc, section).filter((e) => references(section, e).includes(name)).length;
    if (n > 0) out[section] = n;
  }
  return out;
}

/**
 * Deletes entry `index` of `section` (in place). A particle takes with it every part that
 * refers to it (and its place in `[senses] touch`). Returns what went, as text.
 */
export function deleteEntry(doc, section, index) {
  const items = list(doc, section);
  if (index < 0 || index >= items.length) return "";
  if (section !== "particle") {
    items.splice(index, 1);
    return `a ${SECTION_NAMES[section][0]}`;
  }
  const gone = dependents(doc, index);
  const name = items[index].name;
  items.splice(index, 1);
  const unique = !items.some((p) => p.name === name);
  if (unique) {
    for (const s of Object.keys(gone)) {
      const kept = list(doc, s).filter((e) => !references(s, e).includes(name));
      if (s === "claw" || s === "bone" || s === "joint" || s === "spring" || s === "torsion_spring") doc[s] = kept;
    }
    if (doc.senses && Array.isArray(doc.senses.touch)) doc.senses.touch = doc.senses.touch.filter((n) => n !== name);
  }
  const parts = Object.entries(gone).map(([s, n]) => `${n} ${SECTION_NAMES[s][0]}${n > 1 ? "s" : ""}`);
  return `particle ${name}${parts.length ? ` with ${parts.join(", ")}` : ""}`;
}

/** The value typed into a number field: a number, or the text itself (the check says what is wrong). */
export function parseNumber(text) {
  const t = text.trim();
  if (t === "") return undefined;
  const n = Number(t);
  return Number.isFinite(n) && /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(t) ? n : t;
}

/** Deep copy of a document. */
export function copy(doc) {
  return structuredClone(doc);
}
