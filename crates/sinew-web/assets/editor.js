// The creature editor (/editor): draw a creature on a grid, edit every key of the file format,
// check it live with `sinew check`'s own code on the server, drop it under the real physics,
// and save it as TOML. The document is the creature file as JSON (docs/creature-format.md);
// the server turns it into TOML, keeping the comments and order of the file it came from.
//
// Element ids (for tests and docs):
//   #editor-canvas           the drawing board
//   [data-tool=NAME]         tools: select particle bone spring torsion joint claw segment
//   #hint                    what the current tool wants next
//   #grid-step #snap #names  grid step in m, snapping, particle names; #fit #zoom-in #zoom-out
//   #new #open               a new creature; open an example ("example:NAME") or a file ("file:NAME")
//   #undo #redo              undo and redo
//   #check-status            "ok" when valid, else "N problems" (or "checking…")
//   #summary                 mass, body length and op-codes of a valid creature
//   #problems                the problems, each an li.problem (.message, .help, .where)
//   #props                   the selected part's keys: inputs named by key (vec2: data-axis x|y)
//   #delete-part             delete the selected part
//   #parts                   the parts list: button.part[data-section][data-index]
//   #settings                creature name, [world], terrain (#add-terrain, #terrain-kind),
//                            [simulation], [senses] (#senses-on)
//   #source                  the TOML text (editable; #apply-source, #revert-source, #source-problems)
//   #drop #preview-canvas #preview-note   the passive drop
//   #download                download the .toml
//   #save-file #save #saved #evolve       save into the creatures folder, then evolve it
//   #dirty                   shown while there are unsaved changes

import { ApiError, api, banner, el, fill, num, postJson } from "./common.js";
import { Board } from "./editor-canvas.js";
import {
  SECTION_NAMES,
  bendOf,
  copy,
  deleteEntry,
  dependents,
  entryOf,
  freshParticleName,
  list,
  loadSchema,
  parseNumber,
  positionOf,
  renameParticle,
  round,
  TERRAIN,
} from "./editor-model.js";
import { Preview, renderMarks, renderParts, renderProblems, renderProps, renderSettings } from "./editor-panels.js";

const $ = (id) => document.getElementById(id);

const TOOLS = {
  select: { key: "v", hint: "Select: click a part (again to cycle through overlapping parts), drag a particle." },
  particle: { key: "p", hint: "Particle: click empty space to add one; drag a particle to move it." },
  bone: { key: "b", picks: 2, hint: "Bone: click two particles (empty space adds one)." },
  spring: { key: "s", picks: 2, hint: "Spring: click two particles (empty space adds one)." },
  torsion: { key: "t", picks: 3, hint: "Torsion spring: click three particles; the middle one is where it acts." },
  joint: { key: "j", picks: 3, hint: "Joint: click three particles; the middle one is the joint." },
  claw: { key: "c", picks: 1, hint: "Claw: click a particle." },
  segment: { key: "g", hint: "Segment: click its two ends (a static wall or ledge)." },
};
const TOOL_SECTION = { bone: "bone", spring: "spring", torsion: "torsion_spring", joint: "joint", claw: "claw" };
const READ_ONLY = "the server is read-only: start `sinew serve --allow-edit --creatures DIR` to save into a folder";

/** The editor: its state and the commands the board and panels call. */
const ed = {
  doc: { name: "creature" },
  base: "",
  source: null, // {kind, name} the document was opened from
  dirty: false,
  undo: [],
  redo: [],
  selection: null, // {section, index}
  tool: "select",
  pending: [], // particle names picked (or points, for the segment tool)
  grid: { step: 0.05, snap: true },
  showNames: true,
  openGroups: new Set(["Creature", "World"]),
  badParts: new Set(),
  terrainOutline: null,
  check: null,
  checkedJson: null,
  checkSeq: 0,
  inflight: null,
  text: "",
  server: { allow_edit: false, creatures_dir: null },
  parseNumber,
};

let board;
let preview;
let sourceEdited = false;
let saveNameTouched = false;
let drag = null;
let panelsTimer = 0;

// --- changing the document ---

/** Applies `mutate` to a copy of the document as one undo step; no step if nothing changed. */
function commit(mutate) {
  const next = copy(ed.doc);
  if (mutate(next) === false) return false;
  if (JSON.stringify(next) === JSON.stringify(ed.doc)) return false;
  ed.undo.push({ doc: ed.doc, base: ed.base });
  ed.redo = [];
  ed.doc = next;
  changed();
  return true;
}

/** After every change of the document: mark it unsaved, stop the preview, check it again. */
function changed() {
  ed.dirty = true;
  const sel = ed.selection;
  if (sel && !entryOf(ed.doc, sel.section, sel.index)) ed.selection = null;
  ed.pending = ed.tool === "segment" ? ed.pending : ed.pending.filter((n) => positionOf(ed.doc, n));
  preview.stop(true);
  scheduleCheck();
  render();
}

ed.setKey = (section, index, key, value) => {
  commit((doc) => {
    let table;
    if (section === "") table = doc;
    else if (section === "world" || section === "simulation" || section === "senses") {
      if (!doc[section]) doc[section] = {};
      table = doc[section];
    } else table = entryOf(doc, section, index);
    if (!table) return false;
    if (section === "particle" && key === "name" && typeof value === "string") {
      renameParticle(doc, index, value.trim() === "" ? value : value.trim());
      return true;
    }
    if (value === undefined) delete table[key];
    else table[key] = value;
    return true;
  });
};

ed.setTerrainKind = (index, kind) => {
  commit((doc) => {
    const f = list(doc, "world.terrain")[index];
    if (!f || f.kind === kind) return false;
    const keep = new Set(["kind", "at", "_origin", ...TERRAIN[kind].keys.map((k) => k.key)]);
    for (const key of Object.keys(f)) if (!keep.has(key)) delete f[key];
    f.kind = kind;
    for (const [key, value] of Object.entries(TERRAIN[kind].start)) if (f[key] === undefined) f[key] = value;
    return true;
  });
};

ed.addTerrain = (kind) => {
  commit((doc) => {
    const features = list(doc, "world.terrain", true);
    // Ahead of the body, so that it does not start inside the ground.
    const xs = list(doc, "particle").map((p) => (Array.isArray(p.position) && Number.isFinite(p.position[0]) ? p.position[0] : 0));
    const at = round((xs.length ? Math.max(...xs) : 0) + 0.5, 3);
    features.push({ kind, at, ...TERRAIN[kind].start });
    return true;
  });
};

ed.removeEntry = (section, index) => {
  commit((doc) => {
    deleteEntry(doc, section, index);
  });
};

ed.setSenses = (on) => {
  commit((doc) => {
    if (on) doc.senses = doc.senses || {};
    else delete doc.senses;
  });
};

ed.usesOf = (index) => {
  const d = dependents(ed.doc, index);
  return Object.entries(d)
    .map(([s, n]) => `${n} ${SECTION_NAMES[s][0]}${n > 1 ? "s" : ""}`)
    .join(", ");
};

ed.deleteSelection = () => {
  const sel = ed.selection;
  if (!sel) return;
  let what = "";
  const done = commit((doc) => {
    what = deleteEntry(doc, sel.section, sel.index);
    return what !== "";
  });
  if (done) {
    ed.selection = null;
    hint(`Deleted ${what}. Ctrl+Z brings it back.`);
    render();
  }
};

ed.moveEntry = (delta) => {
  const sel = ed.selection;
  if (!sel) return;
  const to = sel.index + delta;
  const done = commit((doc) => {
    const items = list(doc, sel.section);
    if (to < 0 || to >= items.length) return false;
    const [item] = items.splice(sel.index, 1);
    items.splice(to, 0, item);
    return true;
  });
  if (done) {
    ed.selection = { section: sel.section, index: to };
    render();
  }
};

ed.select = (selection) => {
  ed.selection = selection;
  render();
};

/** A click on overlapping parts: the next one after the selected one, else the first. */
ed.cycleSelect = (hits) => {
  if (hits.length === 0) return ed.select(null);
  const sel = ed.selection;
  const at = sel ? hits.findIndex((h) => h.section === sel.section && h.index === sel.index) : -1;
  const next = hits[(at + 1) % hits.length];
  ed.select({ section: next.section, index: next.index });
};

ed.addParticle = (point) => {
  const name = freshParticleName(ed.doc);
  commit((doc) => {
    list(doc, "particle", true).push({ name, position: point });
  });
  ed.selection = { section: "particle", index: list(ed.doc, "particle").length - 1 };
  hint(`Added particle ${name} at [${point.join(", ")}] m.`);
  render();
  return name;
};

/** A click with a part tool: picks a particle (adding one on empty space) or a segment end. */
ed.toolClick = (point, particle) => {
  const tool = ed.tool;
  if (tool === "segment") {
    if (ed.pending.length === 0) {
      ed.pending = [point];
      hint("Segment: now click its other end (Esc cancels).");
      board.draw();
      return;
    }
    const from = ed.pending[0];
    ed.pending = [];
    if (from[0] === point[0] && from[1] === point[1]) {
      hint("A segment needs two different ends; click its first end again.", true);
      board.draw();
      return;
    }
    commit((doc) => {
      list(doc, "world.segment", true).push({ from, to: point });
    });
    ed.selection = { section: "world.segment", index: list(ed.doc, "world.segment").length - 1 };
    hint("Added a segment. Click again for another one.");
    render();
    return;
  }
  const spec = TOOLS[tool];
  let name;
  if (particle >= 0) name = list(ed.doc, "particle")[particle].name;
  else if (tool === "claw") {
    hint("Claw: click a particle.", true);
    return;
  } else name = ed.addParticle(point);
  if (ed.pending.includes(name)) {
    hint(`${name} is picked already: pick a different particle.`, true);
    return;
  }
  if (tool === "claw") {
    const existing = list(ed.doc, "claw").findIndex((k) => k.particle === name);
    if (existing >= 0) {
      ed.select({ section: "claw", index: existing });
      hint(`${name} has a claw already (a particle carries at most one).`, true);
      return;
    }
  }
  ed.pending.push(name);
  if (ed.pending.length < spec.picks) {
    hint(`${spec.hint.split(":")[0]}: ${ed.pending.join(", ")} picked, ${spec.picks - ed.pending.length} to go (Esc cancels).`);
    render();
    return;
  }
  const names = ed.pending;
  ed.pending = [];
  const section = TOOL_SECTION[tool];
  commit((doc) => {
    list(doc, section, true).push(newPart(doc, tool, names));
  });
  ed.selection = { section, index: list(ed.doc, section).length - 1 };
  hint(`Added a ${SECTION_NAMES[section][0]} (${names.join(" – ")}). Its keys are in the property panel.`);
  render();
};

function newPart(doc, tool, names) {
  switch (tool) {
    case "bone":
      return { between: names };
    case "spring":
      return { between: names, stiffness: 400 };
    case "torsion":
      return { particles: names, stiffness: 5 };
    case "joint": {
      // Room to bend both ways round the starting bend; every bend if it starts folded back.
      const bend = bendOf(doc, names);
      return bend !== null && Math.abs(bend) > 150 ? { particles: names, min_angle: -180, max_angle: 180 } : { particles: names, min_angle: -150, max_angle: 150 };
    }
    default:
      return { particle: names[0] };
  }
}

ed.beginDrag = (index) => {
  drag = { before: { doc: copy(ed.doc), base: ed.base }, index };
  ed.selection = { section: "particle", index };
};

ed.dragParticle = (index, point) => {
  const p = list(ed.doc, "particle")[index];
  if (!p) return;
  const old = p.position;
  if (Array.isArray(old) && old[0] === point[0] && old[1] === point[1]) return;
  p.position = point; // live; endDrag makes the whole drag one undo step
  renderSoon();
};

ed.endDrag = () => {
  if (!drag) return;
  const before = drag.before;
  drag = null;
  if (JSON.stringify(before.doc) === JSON.stringify(ed.doc)) return;
  ed.undo.push(before);
  ed.redo = [];
  changed();
};

function nudge(dx, dy) {
  const sel = ed.selection;
  if (!sel) return;
  const step = ed.grid.step > 0 ? ed.grid.step : 0.01;
  const move = (v) => (Array.isArray(v) && Number.isFinite(v[0]) && Number.isFinite(v[1]) ? [round(v[0] + dx * step), round(v[1] + dy * step)] : v);
  commit((doc) => {
    const e = entryOf(doc, sel.section, sel.index);
    if (!e) return false;
    if (sel.section === "particle") e.position = move(e.position);
    else if (sel.section === "world.segment") {
      e.from = move(e.from);
      e.to = move(e.to);
    } else return false;
    return true;
  });
}

function undo() {
  if (ed.undo.length === 0) return;
  ed.redo.push({ doc: ed.doc, base: ed.base });
  ({ doc: ed.doc, base: ed.base } = ed.undo.pop());
  hint(`Undone (${ed.undo.length} more to undo). Ctrl+Shift+Z or Ctrl+Y redoes it.`);
  changed();
}

function redo() {
  if (ed.redo.length === 0) return;
  ed.undo.push({ doc: ed.doc, base: ed.base });
  ({ doc: ed.doc, base: ed.base } = ed.redo.pop());
  hint(`Redone (${ed.redo.length} more to redo).`);
  changed();
}

function setTool(tool) {
  ed.tool = tool;
  ed.pending = [];
  for (const b of document.querySelectorAll("[data-tool]")) b.setAttribute("aria-pressed", String(b.dataset.tool === tool));
  board.canvas.classList.toggle("tool-select", tool === "select");
  hint(TOOLS[tool].hint);
  board.draw();
}

function hint(text, warn = false) {
  const node = $("hint");
  node.textContent = text;
  node.classList.toggle("warn", warn);
}

// --- rendering ---

function render() {
  board.draw();
  // A change committed from a field (Enter, Tab, leaving it) rebuilds the panels after the
  // event, so that focus can move on first; anything else shows at once.
  const active = document.activeElement;
  if (active && active.closest && active.closest("#props, #settings")) renderSoon();
  else {
    clearTimeout(panelsTimer);
    panelsTimer = 0;
    renderPanels();
  }
}

/** The panels are rebuilt after the event that changed them, keeping the focused field. */
function renderSoon() {
  if (panelsTimer) return;
  panelsTimer = setTimeout(() => {
    panelsTimer = 0;
    renderPanels();
  }, 0);
}

function renderPanels() {
  const active = document.activeElement;
  const keep = active && active.closest && active.closest("#props, #settings") ? focusKey(active) : null;
  renderProps($("props"), ed);
  renderParts($("parts"), ed);
  renderSettings($("settings"), ed);
  if (keep) {
    const again = [...document.querySelectorAll(`${keep.root} [name="${CSS.escape(keep.name)}"]`)].find((n) => focusKey(n).id === keep.id);
    if (again) again.focus({ preventScroll: true });
  }
  renderMarks(document.body, (ed.check && ed.checkedJson === JSON.stringify(ed.doc) && ed.check.problems) || (ed.check && ed.check.problems) || []);
  $("undo").disabled = ed.undo.length === 0;
  $("redo").disabled = ed.redo.length === 0;
  $("dirty").classList.toggle("hidden", !ed.dirty);
  const name = typeof ed.doc.name === "string" && ed.doc.name.trim() ? ed.doc.name.trim() : "creature";
  $("title").textContent = name;
  $("doc-crumb").textContent = ed.source ? `${ed.source.kind} ${ed.source.name}` : "new";
  document.title = `${name} · editor · sinew`;
  if (!saveNameTouched) $("save-file").value = defaultFileName();
  const counts = ["particle", "bone", "joint", "spring", "torsion_spring", "claw", "world.segment"]
    .map((s) => [list(ed.doc, s).length, SECTION_NAMES[s][0]])
    .filter(([n]) => n > 0)
    .map(([n, w]) => `${n} ${w}${n > 1 ? "s" : ""}`);
  $("meta").textContent = `${ed.source ? `from ${ed.source.kind} ${ed.source.name} · ` : ""}${counts.join(" · ") || "empty"}`;
}

/** What identifies a field across a rebuild: its panel, table, key and axis or place. */
function focusKey(node) {
  const table = node.closest(".props-table");
  const root = node.closest("#props") ? "#props" : "#settings";
  return {
    root,
    name: node.getAttribute("name") || "",
    id: `${root}|${table ? `${table.dataset.section}:${table.dataset.index}` : ""}|${node.getAttribute("name")}|${node.dataset.axis || node.dataset.pos || node.value || ""}`,
  };
}

function defaultFileName() {
  if (ed.source && ed.source.kind === "file") return ed.source.name;
  const name = typeof ed.doc.name === "string" ? ed.doc.name.trim() : "";
  return `${name.replace(/[^A-Za-z0-9_.-]+/g, "_").replace(/^[._]+/, "") || "creature"}.toml`;
}

// --- the live check ---

let checkTimer = 0;

function scheduleCheck() {
  clearTimeout(checkTimer);
  setStatus("checking…", "");
  checkTimer = setTimeout(() => runCheck(), 200);
}

/** POSTs the document to /api/editor/check; the latest request wins. Resolves with the CHECK or null if superseded. */
function runCheck() {
  clearTimeout(checkTimer);
  const seq = (ed.checkSeq += 1);
  const json = JSON.stringify(ed.doc);
  const promise = postJson("/api/editor/check", { base: ed.base, document: ed.doc })
    .then((check) => {
      if (seq !== ed.checkSeq) return null;
      applyCheck(check, json);
      return check;
    })
    .catch((e) => {
      if (seq !== ed.checkSeq) return null;
      setStatus("check failed", "bad");
      banner($("error"), `checking the creature failed: ${e.message}`);
      throw e;
    });
  ed.inflight = promise;
  return promise;
}

/** The CHECK of the current document: the last one if it is current, else a fresh one. */
async function checked() {
  for (let tries = 0; tries < 5; tries += 1) {
    const json = JSON.stringify(ed.doc);
    if (ed.check && ed.checkedJson === json) return ed.check;
    const check = await runCheck();
    if (check && ed.checkedJson === JSON.stringify(ed.doc)) return check;
  }
  throw new Error("the creature keeps changing; try again");
}

function applyCheck(check, json) {
  banner($("error"), null);
  ed.check = check;
  ed.checkedJson = json;
  ed.text = check.text || "";
  const problems = check.problems || [];
  ed.badParts = new Set(
    problems.filter((p) => p.part && p.part.index !== null && p.part.index !== undefined).map((p) => `${p.part.section}:${p.part.index}`),
  );
  if (check.ok && check.creature) ed.terrainOutline = check.creature.world.terrain;
  else if (!(ed.doc.world && Array.isArray(ed.doc.world.terrain) && ed.doc.world.terrain.length)) ed.terrainOutline = null;
  if (check.ok) setStatus("ok", "ok");
  else setStatus(`${problems.length} problem${problems.length === 1 ? "" : "s"}`, "bad");
  renderProblems($("problems"), ed, problems);
  const c = check.creature;
  if (check.ok && c) {
    fill(
      $("summary"),
      `mass ${num(c.total_mass, 3)} kg · body length ${num(c.body_length, 3)} m · ${c.opcodes.length} op-code${c.opcodes.length === 1 ? "" : "s"}`,
      el("br"),
      `${c.particles.length} particles · ${c.bones.length} bones · ${c.joints.length} joints · ${c.springs.length} springs · ${c.torsion_springs.length} torsion springs · ${c.claws.length} claws · ${c.world.segments.length} segments`,
    );
  } else fill($("summary"));
  if (!sourceEdited) $("source").value = ed.text;
  renderMarks(document.body, problems);
  renderParts($("parts"), ed);
  board.draw();
}

function setStatus(text, kind) {
  const node = $("check-status");
  node.textContent = text;
  node.className = `check-status ${kind}`;
}

ed.focusProblem = (problem) => {
  const part = problem.part;
  if (!part) return;
  const inList = ["particle", "bone", "joint", "spring", "torsion_spring", "claw", "world.segment"].includes(part.section);
  if (inList && part.index !== null && part.index !== undefined && entryOf(ed.doc, part.section, part.index)) {
    ed.select({ section: part.section, index: part.index });
    if (part.key) setTimeout(() => focusField("#props", part.section, part.index, part.key), 0);
    return;
  }
  focusField("#settings", part.section, part.index ?? null, part.key);
};

function focusField(root, section, index, key) {
  const table = [...document.querySelectorAll(`${root} .props-table`)].find(
    (t) => t.dataset.section === section && t.dataset.index === (index === null ? "" : String(index)),
  );
  if (!table) return;
  const details = table.closest("details");
  if (details) {
    details.open = true;
    ed.openGroups.add(details.dataset.group);
  }
  const target = (key && table.querySelector(`.prop[data-key="${CSS.escape(key)}"] input, .prop[data-key="${CSS.escape(key)}"] select`)) || table;
  target.scrollIntoView({ block: "center", behavior: "smooth" });
  if (target.focus) target.focus({ preventScroll: true });
}

// --- the source text ---

async function applySource() {
  const text = $("source").value;
  let check;
  try {
    check = await postJson("/api/editor/check", { text });
  } catch (e) {
    banner($("error"), `checking the text failed: ${e.message}`);
    return;
  }
  if (!check.document) {
    renderProblems($("source-problems"), ed, check.problems || []);
    return;
  }
  fill($("source-problems"));
  sourceEdited = false;
  $("source").classList.remove("edited");
  $("apply-source").disabled = true;
  $("revert-source").disabled = true;
  ed.undo.push({ doc: ed.doc, base: ed.base });
  ed.redo = [];
  ed.doc = check.document;
  ed.base = text;
  changed();
}

function revertSource() {
  sourceEdited = false;
  $("source").classList.remove("edited");
  $("source").value = ed.text;
  $("apply-source").disabled = true;
  $("revert-source").disabled = true;
  fill($("source-problems"));
}

// --- open and save ---

async function loadFiles() {
  let files;
  try {
    files = await api("/api/editor/files");
  } catch (e) {
    banner($("error"), `the list of examples and files could not be read: ${e.message}`);
    return;
  }
  const select = $("open");
  fill(
    select,
    el("option", { value: "" }, "Open…"),
    el("optgroup", { label: "Examples" }, (files.examples || []).map((n) => el("option", { value: `example:${n}` }, n))),
    files.files && files.files.length
      ? el("optgroup", { label: "Creatures folder" }, files.files.map((n) => el("option", { value: `file:${n}` }, n)))
      : null,
  );
}

function discardOk() {
  return !ed.dirty || window.confirm("Discard the unsaved changes to this creature?");
}

/** Opens `?example=`, `?file=` or `?run=` (kind, name), or a new creature when kind is null. */
async function open(kind, name) {
  let doc = { name: "creature" };
  let base = "";
  let source = null;
  let check = null;
  let fromServer = false;
  revertSource();
  if (kind) {
    let result;
    try {
      result = await api(`/api/editor/open?${kind}=${encodeURIComponent(name)}`);
    } catch (e) {
      banner($("error"), `could not open ${kind} ${name}: ${e.message}`);
      return false;
    }
    base = result.text;
    source = result.source;
    check = result.check;
    if (result.document) {
      doc = result.document;
      fromServer = true;
    } else {
      // The file cannot be read as a document: show its text and problems to fix in Source.
      sourceEdited = true;
      $("source").value = result.text;
      $("source").classList.add("edited");
      $("apply-source").disabled = false;
      $("revert-source").disabled = true;
      renderProblems($("source-problems"), ed, (check && check.problems) || []);
      base = "";
    }
  }
  ed.doc = doc;
  ed.base = base;
  ed.source = source;
  ed.undo = [];
  ed.redo = [];
  ed.selection = null;
  ed.pending = [];
  ed.dirty = false;
  ed.check = null;
  ed.checkedJson = null;
  ed.terrainOutline = null;
  saveNameTouched = false;
  fill($("saved"));
  setEvolve(null);
  preview.reset();
  if (check && fromServer) {
    ed.checkSeq += 1;
    applyCheck(check, JSON.stringify(ed.doc));
  } else scheduleCheck();
  board.fit();
  render();
  return true;
}

async function save(overwrite = false) {
  const file = $("save-file").value.trim();
  const saved = $("saved");
  saved.className = "saved muted";
  saved.textContent = "saving…";
  let check;
  try {
    check = await checked();
  } catch (e) {
    saved.className = "saved error";
    saved.textContent = e.message;
    return;
  }
  try {
    const result = await postJson("/api/editor/save", { file, text: check.text, overwrite });
    saved.className = "saved ok";
    fill(saved, "Saved to ", el("code", {}, result.path));
    ed.dirty = false;
    setEvolve(result.file);
    render();
    loadFiles();
  } catch (e) {
    if (e instanceof ApiError && e.status === 409 && !overwrite) {
      if (window.confirm(`${file} exists in the creatures folder. Overwrite it?`)) return save(true);
      saved.className = "saved muted";
      saved.textContent = "Not saved: choose another file name.";
      return;
    }
    saved.className = "saved error";
    const problems = e.problems && e.problems.length ? `: ${e.problems.map((p) => p.message).join("; ")}` : "";
    saved.textContent = `Not saved: ${e.message}${problems}`;
  }
}

function setEvolve(file) {
  const a = $("evolve");
  if (file && ed.server.allow_edit) {
    a.href = `/evolve?file=${encodeURIComponent(file)}`;
    a.classList.remove("disabled");
    a.removeAttribute("aria-disabled");
    a.title = `evolve programs for ${file}`;
  } else {
    a.removeAttribute("href");
    a.classList.add("disabled");
    a.setAttribute("aria-disabled", "true");
    a.title = ed.server.allow_edit ? "save into the creatures folder first" : READ_ONLY.replace("to save into a folder", "to save and evolve");
  }
}

async function download() {
  let check;
  try {
    check = await checked();
  } catch (e) {
    banner($("error"), e.message);
    return;
  }
  const blob = new Blob([check.text], { type: "application/toml" });
  const url = URL.createObjectURL(blob);
  const a = el("a", { href: url, download: defaultFileName().replace(/^.*\//, "") });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

// --- keyboard ---

function typing(target) {
  return target && (target.isContentEditable || ["INPUT", "TEXTAREA", "SELECT"].includes(target.tagName));
}

function onKey(e) {
  if (typing(e.target)) return;
  const mod = e.ctrlKey || e.metaKey;
  const key = e.key.toLowerCase();
  if (mod && key === "z") {
    e.preventDefault();
    if (e.shiftKey) redo();
    else undo();
    return;
  }
  if (mod && key === "y") {
    e.preventDefault();
    redo();
    return;
  }
  if (mod || e.altKey) return;
  const tool = Object.entries(TOOLS).find(([, t]) => t.key === key);
  if (tool) {
    setTool(tool[0]);
    return;
  }
  switch (e.key) {
    case "Escape":
      if (ed.pending.length) {
        ed.pending = [];
        hint(`Cancelled. ${TOOLS[ed.tool].hint}`);
        board.draw();
      } else ed.select(null);
      return;
    case "Delete":
    case "Backspace":
      e.preventDefault();
      ed.deleteSelection();
      return;
    case "ArrowLeft":
    case "ArrowRight":
    case "ArrowUp":
    case "ArrowDown":
      if (!ed.selection) return;
      e.preventDefault();
      nudge({ ArrowLeft: -1, ArrowRight: 1 }[e.key] || 0, { ArrowDown: -1, ArrowUp: 1 }[e.key] || 0);
      return;
    case " ":
      if (board.mouse) {
        e.preventDefault();
        board.space = true;
      }
      return;
    case "f":
      board.fit();
      return;
    case "+":
    case "=":
      board.zoom(1.25);
      return;
    case "-":
      board.zoom(0.8);
      return;
    default:
  }
}

// --- start ---

async function main() {
  board = new Board($("editor-canvas"), ed);
  for (const b of document.querySelectorAll("[data-tool]")) b.addEventListener("click", () => setTool(b.dataset.tool));
  setTool("select");
  document.addEventListener("keydown", onKey);
  document.addEventListener("keyup", (e) => {
    if (e.key === " ") board.space = false;
  });
  $("undo").addEventListener("click", undo);
  $("redo").addEventListener("click", redo);
  $("grid-step").addEventListener("change", () => {
    const v = Number($("grid-step").value);
    if (Number.isFinite(v) && v > 0) ed.grid.step = v;
    else $("grid-step").value = String(ed.grid.step);
    board.draw();
  });
  $("snap").addEventListener("change", () => {
    ed.grid.snap = $("snap").checked;
    board.draw();
  });
  $("names").addEventListener("change", () => {
    ed.showNames = $("names").checked;
    board.draw();
  });
  $("fit").addEventListener("click", () => board.fit());
  $("zoom-in").addEventListener("click", () => board.zoom(1.25));
  $("zoom-out").addEventListener("click", () => board.zoom(0.8));
  preview = new Preview(checked, () => JSON.stringify(ed.doc));
  $("download").addEventListener("click", download);
  $("save").addEventListener("click", () => save(false));
  $("save-file").addEventListener("input", () => (saveNameTouched = true));
  $("source").addEventListener("input", () => {
    sourceEdited = true;
    $("source").classList.add("edited");
    $("apply-source").disabled = false;
    $("revert-source").disabled = false;
  });
  $("apply-source").addEventListener("click", applySource);
  $("revert-source").addEventListener("click", revertSource);
  $("new").addEventListener("click", async () => {
    if (!discardOk()) return;
    if (await open(null, null)) history.replaceState(null, "", "/editor");
  });
  $("open").addEventListener("change", async () => {
    const value = $("open").value;
    $("open").value = "";
    if (!value || !discardOk()) return;
    const [kind, ...rest] = value.split(":");
    const name = rest.join(":");
    if (await open(kind, name)) history.replaceState(null, "", `/editor?${kind}=${encodeURIComponent(name)}`);
  });
  window.addEventListener("beforeunload", (e) => {
    if (ed.dirty) e.preventDefault();
  });

  try {
    loadSchema(await api("/api/editor/schema"));
  } catch (e) {
    hint(`The editor could not load the creature format: ${e.message || e}`, true);
    return;
  }
  try {
    ed.server = await api("/api/server");
  } catch (e) {
    ed.server = { allow_edit: false, creatures_dir: null };
  }
  const canSave = ed.server.allow_edit && ed.server.creatures_dir;
  $("save").disabled = !canSave;
  $("save-file").disabled = !canSave;
  $("save").title = canSave ? `save into ${ed.server.creatures_dir}` : READ_ONLY;
  $("save-file").title = $("save").title;
  setEvolve(null);
  loadFiles();

  const params = new URLSearchParams(window.location.search);
  const kind = ["example", "file", "run"].find((k) => params.has(k));
  if (!kind || !(await open(kind, params.get(kind)))) await open(null, null);
}

main();
