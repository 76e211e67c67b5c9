// The creature editor's document: the creature file as JSON (keys exactly as in
// docs/creature-format.md), the keys each part has with units, defaults and help (from the
// server's schema), and the edits that keep references by name consistent (rename, delete, add).

/**
 * The format's tables and keys come from Rust (`sinew_core::creature::SCHEMA`, served at
 * /api/editor/schema): `loadSchema` fills the tables below before the editor starts.
 */

/** The arrays of tables of the document, in the order the parts list shows them. */
export let SECTIONS = [];

/** Human names of the sections: `{section: [singular, heading]}`. */
export let SECTION_NAMES = {};

/**
 * The keys of every table. `type`: text | number | int | vec2 | names2 | names3 | name | bool |
 * kind | names. `required` keys have no default; `def` is the default shown as placeholder
 * (a string, or a function of the document and the entry).
 */
export let FIELDS = {};

/** Terrain kinds, their keys (after `kind` and `at`), and the values a new feature starts with. */
export let TERRAIN = {};
/** The keys every terrain feature has. */
export let TERRAIN_COMMON = [];

/** Defaults made from a part's particles, by the schema's rule name. */
const NAME_RULES = {
  joined_between: (d, e) => (e.between || []).join("-"),
  middle_particle: (d, e) => (e.particles || [])[1] || "",
  particle: (d, e) => e.particle || "",
};

/** A schema default as the editor's `required` / `def`. Throws on a kind it does not know. */
function fieldDefault(d) {
  if (d === "required") return { required: true };
  if (d === "nothing") return { def: "none" };
  const [[kind, value]] = Object.entries(d);
  switch (kind) {
    case "number":
      return { def: String(value) };
    case "bool":
      return { def: String(value) };
    case "point":
      return { def: value.map(String) };
    case "world":
      return { def: (doc) => worldValue(doc, value.key, String(value.otherwise)) };
    case "rest_offset":
      return { def: (doc, e) => restDefault(doc, e, value) };
    case "if_world":
      return { def: (doc) => (worldHas(doc, value.key) ? value.text : "none") };
    case "described":
      return { def: value };
    case "name_rule":
      if (!NAME_RULES[value]) throw new Error(`the editor has no name rule \`${value}\``);
      return { def: NAME_RULES[value] };
    default:
      throw new Error(`the editor does not know the default kind \`${kind}\``);
  }
}

function fieldOf(k) {
  return { key: k.key, type: k.type, unit: k.unit, help: k.help, ...fieldDefault(k.default) };
}

/** Fills the tables above from the schema /api/editor/schema serves. */
export function loadSchema(schema) {
  const lists = schema.tables.filter((t) => t.form === "list" && t.path !== "world.terrain");
  SECTIONS = lists.map((t) => t.path);
  SECTION_NAMES = Object.fromEntries(schema.tables.map((t) => [t.path, [t.singular, t.plural]]));
  FIELDS = Object.fromEntries(
    schema.tables.map((t) => [t.path, t.keys.filter((k) => k.type !== "table" && k.type !== "tables").map(fieldOf)]),
  );
  TERRAIN_COMMON = schema.terrain_common.map(fieldOf);
  TERRAIN = Object.fromEntries(
    schema.terrain_kinds.map((k) => [k.kind, { keys: k.keys.map(fieldOf), start: Object.fromEntries(k.start) }]),
  );
}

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
