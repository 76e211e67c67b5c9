// The creature editor's panels: the property panel of the selected part, the parts list, the
// world / simulation / senses / terrain settings, the problems of the live check, and the drop
// preview (the body played with no program on the server, so it falls and settles).

import { el, fill, num, postJson } from "./common.js";
import { Scene } from "./scene.js";
import {
  FIELDS,
  SECTIONS,
  SECTION_NAMES,
  TERRAIN,
  TERRAIN_COMMON,
  entryOf,
  labelOf,
  list,
  placeholder,
} from "./editor-model.js";

let uid = 0;

/** The fields of a table: the kind's keys for a terrain feature. */
export function fieldsOf(section, entry) {
  if (section === "world.terrain") {
    const kind = entry && TERRAIN[entry.kind];
    return TERRAIN_COMMON.concat(kind ? kind.keys : []);
  }
  return FIELDS[section] || [];
}

const shown = (v) => (v === undefined || v === null ? "" : typeof v === "string" ? v : JSON.stringify(v));

/**
 * One key of a table as a labelled input. `ctx` = {ed, section, index, entry}; a committed
 * change calls `ed.setKey(section, index, key, value)` (value `undefined` removes the key).
 */
function field(spec, ctx) {
  const { ed, section, index, entry } = ctx;
  const doc = ed.doc;
  const value = entry ? entry[spec.key] : undefined;
  const id = `f${(uid += 1)}`;
  const set = (v) => ed.setKey(section, index, spec.key, v);
  const ph = placeholder(spec, doc, entry);
  let control;
  const names = list(doc, "particle").map((p) => String(p.name));
  const nameSelect = (current, i, onPick) => {
    const options = names.map((n) => el("option", { value: n, selected: n === current }, n));
    if (current !== undefined && !names.includes(String(current))) {
      options.unshift(el("option", { value: String(current), selected: true }, `${shown(current)} (no such particle)`));
    }
    const s = el("select", { name: spec.key, "data-pos": i, id: i === 0 ? id : null }, options);
    s.addEventListener("change", () => onPick(s.value));
    return s;
  };
  switch (spec.type) {
    case "vec2": {
      const v = Array.isArray(value) ? value : [];
      const phs = Array.isArray(ph) ? ph : [ph, ph];
      const inputs = ["x", "y"].map((axis, i) =>
        el("input", {
          type: "text",
          inputmode: "decimal",
          name: spec.key,
          "data-axis": axis,
          id: i === 0 ? id : `${id}y`,
          value: shown(v[i]),
          placeholder: phs[i],
          autocomplete: "off",
          "aria-label": `${spec.key} ${axis}`,
        }),
      );
      const commit = () => {
        const texts = inputs.map((x) => x.value.trim());
        if (texts.every((t) => t === "")) {
          set(undefined);
          return;
        }
        set(texts.map((t, i) => (t === "" ? Number(phs[i]) || 0 : ed.parseNumber(t))));
      };
      inputs.forEach((x) => x.addEventListener("change", commit));
      control = el("div", { class: "vec" }, el("span", { class: "axis" }, "x"), inputs[0], el("span", { class: "axis" }, "y"), inputs[1]);
      break;
    }
    case "names2":
    case "names3": {
      const n = spec.type === "names2" ? 2 : 3;
      const v = Array.isArray(value) ? value : [];
      const selects = [];
      for (let i = 0; i < n; i += 1) {
        selects.push(
          nameSelect(v[i], i, (picked) => {
            const next = v.slice();
            next[i] = picked;
            set(next);
          }),
        );
      }
      control = el("div", { class: "names" }, selects);
      break;
    }
    case "name":
      control = nameSelect(value, 0, (picked) => set(picked));
      break;
    case "bool": {
      const s = el(
        "select",
        { name: spec.key, id },
        el("option", { value: "", selected: value === undefined }, `default (${ph})`),
        el("option", { value: "true", selected: value === true }, "true"),
        el("option", { value: "false", selected: value === false }, "false"),
      );
      s.addEventListener("change", () => set(s.value === "" ? undefined : s.value === "true"));
      control = s;
      break;
    }
    case "kind": {
      const s = el(
        "select",
        { name: spec.key, id },
        Object.keys(TERRAIN).map((k) => el("option", { value: k, selected: k === value }, k)),
      );
      s.addEventListener("change", () => ed.setTerrainKind(index, s.value));
      control = s;
      break;
    }
    case "names": {
      const isDefault = value === undefined;
      const box = el("input", { type: "checkbox", name: `${spec.key}-default`, id, checked: isDefault });
      box.addEventListener("change", () => set(box.checked ? undefined : []));
      const picks = isDefault
        ? []
        : names.map((n) => {
            const c = el("input", { type: "checkbox", name: spec.key, value: n, checked: Array.isArray(value) && value.includes(n) });
            c.addEventListener("change", () => {
              const now = Array.isArray(value) ? value.slice() : [];
              const next = c.checked ? names.filter((m) => now.includes(m) || m === n) : now.filter((m) => m !== n);
              set(next);
            });
            return el("label", { class: "check" }, c, n);
          });
      control = el("div", { class: "touch" }, el("label", { class: "check" }, box, `default (${ph})`), picks);
      break;
    }
    default: {
      const input = el("input", {
        type: "text",
        inputmode: spec.type === "text" ? null : spec.type === "int" ? "numeric" : "decimal",
        name: spec.key,
        id,
        value: shown(value),
        placeholder: ph,
        autocomplete: "off",
        spellcheck: "false",
      });
      input.addEventListener("change", () => {
        const t = input.value;
        if (spec.type === "text") set(t.trim() === "" && !spec.required ? undefined : t);
        else set(ed.parseNumber(t));
      });
      control = input;
    }
  }
  return el(
    "div",
    { class: "prop", "data-key": spec.key },
    el("label", { for: id }, spec.key, spec.required ? el("span", { class: "req", title: "required" }, "*") : null, spec.unit ? el("span", { class: "unit" }, spec.unit) : null),
    control,
    el("div", { class: "help" }, spec.help || ""),
    el("div", { class: "prop-problems" }),
  );
}

/** The fields of one table, in a `.props-table` block marked with its section and index. */
function tableFields(ed, section, index, entry) {
  return el(
    "div",
    { class: "props-table", "data-section": section, "data-index": index === null ? "" : String(index) },
    el("div", { class: "prop-problems table-problems" }),
    fieldsOf(section, entry).map((spec) => field(spec, { ed, section, index, entry })),
  );
}

/** Fills the property panel with the selected part's keys. */
export function renderProps(node, ed) {
  const sel = ed.selection;
  const entry = sel ? entryOf(ed.doc, sel.section, sel.index) : null;
  if (!sel || !entry) {
    fill(
      node,
      el(
        "div",
        { class: "props-empty muted" },
        el("p", {}, "Select a part on the canvas or in the parts list to edit it."),
        el("p", {}, "World, simulation, senses and terrain are under ", el("b", {}, "Settings"), " below."),
      ),
    );
    return;
  }
  const kind = SECTION_NAMES[sel.section][0];
  const count = list(ed.doc, sel.section).length;
  const up = el("button", { type: "button", class: "icon small", title: "move up (order numbers op-codes)", disabled: sel.index === 0 }, "↑");
  const down = el("button", { type: "button", class: "icon small", title: "move down", disabled: sel.index >= count - 1 }, "↓");
  const del = el("button", { type: "button", class: "small danger", id: "delete-part", title: "delete (Delete)" }, "Delete");
  up.addEventListener("click", () => ed.moveEntry(-1));
  down.addEventListener("click", () => ed.moveEntry(1));
  del.addEventListener("click", () => ed.deleteSelection());
  const extra = [];
  if (sel.section === "particle") {
    const uses = ed.usesOf(sel.index);
    if (uses) extra.push(el("div", { class: "muted small-text" }, `used by ${uses}`));
  }
  fill(
    node,
    el(
      "div",
      { class: "props-head" },
      el("h3", {}, `${kind} ${sel.index + 1} of ${count}`),
      el("span", { class: "props-title" }, labelOf(ed.doc, sel.section, sel.index)),
      el("span", { class: "right" }, up, down, del),
    ),
    extra,
    tableFields(ed, sel.section, sel.index, entry),
  );
}

/** The parts list: every entry of every array, click to select. */
export function renderParts(node, ed) {
  const groups = SECTIONS.map((section) => {
    const items = list(ed.doc, section);
    if (items.length === 0) return null;
    return el(
      "div",
      { class: "parts-group" },
      el("h3", {}, `${SECTION_NAMES[section][1]} (${items.length})`),
      el(
        "ul",
        { class: "part-list" },
        items.map((_, i) => {
          const selected = ed.selection && ed.selection.section === section && ed.selection.index === i;
          const b = el(
            "button",
            {
              type: "button",
              class: `part${selected ? " selected" : ""}${ed.badParts.has(`${section}:${i}`) ? " bad" : ""}`,
              "data-section": section,
              "data-index": i,
            },
            labelOf(ed.doc, section, i),
          );
          b.addEventListener("click", () => ed.select({ section, index: i }));
          return el("li", {}, b);
        }),
      ),
    );
  }).filter(Boolean);
  fill(node, groups.length ? groups : el("p", { class: "muted" }, "No parts yet: pick the particle tool (P) and click the grid."));
}

/** The settings: the creature's name, [world], [[world.terrain]], [simulation] and [senses]. */
export function renderSettings(node, ed) {
  const doc = ed.doc;
  // Which groups are open survives the rebuilds (Creature and World start open).
  const group = (title, ...children) => {
    const d = el("details", { class: "settings-group", open: ed.openGroups.has(title), "data-group": title }, el("summary", {}, title), children);
    d.addEventListener("toggle", () => (d.open ? ed.openGroups.add(title) : ed.openGroups.delete(title)));
    return d;
  };
  const terrain = list(doc, "world.terrain").map((feature, i) => {
    const remove = el("button", { type: "button", class: "small danger", title: "remove this feature" }, "Remove");
    remove.addEventListener("click", () => ed.removeEntry("world.terrain", i));
    return el(
      "div",
      { class: "terrain-feature" },
      el("div", { class: "props-head" }, el("h3", {}, `feature ${i + 1}`), el("span", { class: "right" }, remove)),
      tableFields(ed, "world.terrain", i, feature),
    );
  });
  const kind = el("select", { id: "terrain-kind", "aria-label": "kind of the new feature" }, Object.keys(TERRAIN).map((k) => el("option", { value: k }, k)));
  const add = el("button", { type: "button", class: "small", id: "add-terrain" }, "Add feature");
  add.addEventListener("click", () => ed.addTerrain(kind.value));
  const sensesOn = doc.senses !== undefined;
  const sensesBox = el("input", { type: "checkbox", id: "senses-on", checked: sensesOn });
  sensesBox.addEventListener("change", () => ed.setSenses(sensesBox.checked));
  fill(
    node,
    group("Creature", tableFields(ed, "", null, doc)),
    group("World", tableFields(ed, "world", null, doc.world || {})),
    group(
      "Terrain",
      el("p", { class: "muted small-text" }, "Ground features from `at` on, added to the floor; solid below. Segments (G) are thin walls and ledges."),
      terrain,
      el("div", { class: "row" }, kind, add),
    ),
    group("Simulation", tableFields(ed, "simulation", null, doc.simulation || {})),
    group(
      "Senses",
      el("label", { class: "check" }, sensesBox, "the program senses touch and bends ([senses])"),
      sensesOn ? tableFields(ed, "senses", null, doc.senses) : el("p", { class: "muted small-text" }, "blind: the paper's model, op-codes drive the actuators only"),
    ),
  );
}

/** Where a problem is: "spring 2 · stiffness", "line 9:1". */
export function whereOf(ed, problem) {
  const bits = [];
  const part = problem.part;
  if (part && SECTION_NAMES[part.section] !== undefined) {
    let s = SECTION_NAMES[part.section][0];
    if (part.index !== null && part.index !== undefined) s += ` ${part.index + 1} (${labelOf(ed.doc, part.section, part.index)})`;
    if (part.key) s += ` · ${part.key}`;
    bits.push(s);
  }
  if (problem.line) bits.push(`line ${problem.line}${problem.column ? `:${problem.column}` : ""}`);
  return bits.join(" · ");
}

/** The problems list. */
export function renderProblems(node, ed, problems) {
  fill(
    node,
    problems.map((p) => {
      const item = el(
        "li",
        { class: "problem", tabindex: 0, "data-kind": p.kind || "" },
        el("div", { class: "message" }, p.message),
        p.help ? el("div", { class: "help" }, p.help) : null,
        el("div", { class: "where" }, whereOf(ed, p)),
      );
      item.addEventListener("click", () => ed.focusProblem(p));
      item.addEventListener("keydown", (e) => {
        if (e.key === "Enter") ed.focusProblem(p);
      });
      return item;
    }),
  );
}

/**
 * Marks the fields that problems concern, in every `.props-table` under `root`: the field's
 * `.prop` gets class `invalid` and the message; a problem without a key goes above the table.
 */
export function renderMarks(root, problems) {
  for (const table of root.querySelectorAll(".props-table")) {
    const section = table.dataset.section;
    const index = table.dataset.index === "" ? null : Number(table.dataset.index);
    const mine = problems.filter((p) => p.part && p.part.section === section && (p.part.index ?? null) === index);
    for (const prop of table.querySelectorAll(":scope > .prop")) {
      const here = mine.filter((p) => p.part.key === prop.dataset.key);
      prop.classList.toggle("invalid", here.length > 0);
      fill(prop.querySelector(".prop-problems"), here.map((p) => el("div", {}, p.message, p.help ? el("span", { class: "muted" }, ` — ${p.help}`) : null)));
    }
    const keys = new Set([...table.querySelectorAll(":scope > .prop")].map((p) => p.dataset.key));
    const rest = mine.filter((p) => !p.part.key || !keys.has(p.part.key));
    fill(table.querySelector(".table-problems"), rest.map((p) => el("div", {}, p.message, p.help ? el("span", { class: "muted" }, ` — ${p.help}`) : null)));
  }
}

// --- the drop preview ---

const SECONDS = 3;
const FPS = 30;
const IDLE = `Press Drop to see the body fall and settle (${SECONDS} s, no program).`;

/** The preview card: `#drop`, `#preview-canvas`, `#preview-note`. */
export class Preview {
  /**
   * `checked()` resolves with the CHECK of the current document; `current()` is the current
   * document as JSON text (a drop is shown only while the document is the one dropped).
   */
  constructor(checked, current) {
    this.checked = checked;
    this.current = current;
    this.scene = null;
    this.frames = null;
    this.json = null;
    this.raf = 0;
    this.note = document.getElementById("preview-note");
    this.button = document.getElementById("drop");
    this.button.addEventListener("click", () => this.drop());
  }

  async drop() {
    this.stop(false);
    const note = this.note;
    note.textContent = "checking…";
    let check;
    try {
      check = await this.checked();
    } catch (e) {
      note.textContent = e.message;
      return;
    }
    if (!check.ok) {
      const n = check.problems.length;
      note.textContent = `The creature has ${n} problem${n === 1 ? "" : "s"}: fix ${n === 1 ? "it" : "them"} to drop it.`;
      return;
    }
    const json = this.current();
    note.textContent = "simulating…";
    let result;
    try {
      result = await postJson("/api/editor/drop", { text: check.text, seconds: SECONDS, fps: FPS });
    } catch (e) {
      note.textContent = e.problems && e.problems.length ? e.problems.map((p) => p.message).join("; ") : e.message;
      return;
    }
    if (json !== this.current()) {
      note.textContent = "The creature changed while it was simulated: drop again.";
      return;
    }
    if (!this.scene) this.scene = new Scene(document.getElementById("preview-canvas"), result.creature);
    this.scene.creature = result.creature;
    this.scene.setFrames(result.frames);
    this.frames = result.frames;
    this.summary = result.summary;
    this.json = json;
    this.play();
  }

  play() {
    const frames = this.frames;
    const start = performance.now();
    this.button.textContent = "Drop again";
    const tick = (now) => {
      const t = (now - start) / 1000;
      let i = 0;
      while (i + 1 < frames.length && frames[i + 1].t <= t) i += 1;
      this.scene.draw(i);
      const f = frames[i];
      this.note.textContent = `t = ${num(f.t, 2)} s · centre of mass at [${num(f.com[0], 3)}, ${num(f.com[1], 3)}] m`;
      if (i + 1 < frames.length) this.raf = requestAnimationFrame(tick);
      else {
        this.raf = 0;
        this.note.textContent = this.settled();
      }
    };
    this.raf = requestAnimationFrame(tick);
  }

  settled() {
    const frames = this.frames;
    const s = this.summary;
    if (s && s.unstable) {
      return `The simulation became unstable at ${num(s.unstable_at, 2)} s: softer springs, heavier particles or more [simulation] iterations may help.`;
    }
    const first = frames[0].com;
    const last = frames[frames.length - 1].com;
    const m = (v) => num(Math.abs(v) < 0.0005 ? 0 : v, 3);
    return (
      `After ${num(frames[frames.length - 1].t, 1)} s the centre of mass is at [${num(last[0], 3)}, ${num(last[1], 3)}] m: ` +
      `it fell ${m(first[1] - last[1])} m and moved ${m(last[0] - first[0])} m sideways.`
    );
  }

  /** Stops playing; `stale` when called because the document changed. */
  stop(stale) {
    if (this.raf) cancelAnimationFrame(this.raf);
    this.raf = 0;
    if (stale && this.frames && this.json !== this.current()) {
      this.note.textContent = "The creature changed since this drop: press Drop again.";
    }
  }

  /** Back to the empty card (another creature was opened). */
  reset() {
    this.stop(false);
    this.frames = null;
    this.json = null;
    this.button.textContent = "Drop";
    this.note.textContent = IDLE;
    if (this.scene) {
      // A fresh canvas: the old Scene keeps observing the old one.
      this.scene = null;
      const old = document.getElementById("preview-canvas");
      old.replaceWith(el("canvas", { id: "preview-canvas", "aria-label": old.getAttribute("aria-label") }));
    }
  }
}
