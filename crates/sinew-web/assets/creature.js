// The creature page: the body at rest with every part named, its parts and its op-codes.

import { api, banner, el, fill, num, runIdFromPath } from "./common.js";
import { Scene } from "./scene.js";

const runId = runIdFromPath();
const $ = (id) => document.getElementById(id);

function table(head, rows) {
  return el(
    "table",
    { class: "data compact" },
    el("thead", {}, el("tr", {}, head.map(([h, right]) => el("th", { class: right ? "r" : null }, h)))),
    el(
      "tbody",
      {},
      rows.map((r) => el("tr", {}, r.map((cell, i) => el("td", { class: head[i][1] ? "r num" : null }, cell)))),
    ),
  );
}

function group(title, content) {
  return el("div", { class: "parts-group" }, el("h3", {}, title), content);
}

async function main() {
  if (runId === null) {
    banner($("error"), "this page needs a run id: /runs/ID/creature");
    return;
  }
  $("run-crumb").href = `/runs/${runId}`;
  $("run-crumb").textContent = `Run ${runId}`;
  $("run-link").href = `/runs/${runId}`;
  $("edit-link").href = `/editor?run=${runId}`;
  let c;
  try {
    c = await api(`/api/runs/${runId}/creature`);
  } catch (e) {
    banner($("error"), e.message);
    return;
  }
  document.title = `${c.name} · creature · sinew`;
  $("title").textContent = c.name;
  $("meta").textContent =
    `${c.particles.length} particles · ${c.bones.length} bones · ${c.joints.length} joints · ` +
    `${c.springs.length} springs · ${c.torsion_springs.length} torsion springs · ${c.claws.length} claws · ` +
    `${num(c.total_mass, 2)} kg · ${num(c.body_length, 3)} m long`;

  const scene = new Scene($("scene"), c);
  scene.setLabels(true);
  scene.draw(0);
  $("source").textContent = c.source;

  const name = (i) => c.particles[i].name;
  const parts = [
    group(
      "Particles",
      table(
        [["name"], ["x (m)", true], ["y (m)", true], ["mass (kg)", true]],
        c.particles.map((p) => [p.name, num(p.position[0], 3), num(p.position[1], 3), num(p.mass, 2)]),
      ),
    ),
  ];
  if (c.bones.length) {
    parts.push(group("Bones", table([["between"], ["length (m)", true]], c.bones.map((b) => [`${name(b.a)} – ${name(b.b)}`, num(b.length, 3)]))));
  }
  if (c.joints.length) {
    parts.push(
      group(
        "Joints",
        table(
          [["particles"], ["bend limits (°)", true]],
          c.joints.map((j) => [j.particles.map(name).join(" · "), `${num(j.min_angle, 0)} … ${num(j.max_angle, 0)}`]),
        ),
      ),
    );
  }
  if (c.springs.length) {
    parts.push(
      group(
        "Springs",
        table(
          [["name"], ["between"], ["k (N/m)", true], ["rest (m)", true]],
          c.springs.map((s) => [s.name, `${name(s.a)} – ${name(s.b)}`, num(s.stiffness, 0), num(s.rest_length, 3)]),
        ),
      ),
    );
  }
  if (c.torsion_springs.length) {
    parts.push(
      group(
        "Torsion springs",
        table(
          [["name"], ["at"], ["rest (°)", true], ["contracted … stretched (°)", true]],
          c.torsion_springs.map((t) => [
            t.name,
            name(t.particles[1]),
            num(t.rest_angle, 0),
            `${num(t.contracted_angle, 0)} … ${num(t.stretched_angle, 0)}`,
          ]),
        ),
      ),
    );
  }
  if (c.claws.length) {
    parts.push(group("Claws", table([["name"], ["on"]], c.claws.map((k) => [k.name, name(k.particle)]))));
  }
  fill($("parts"), parts);
  $("opcode-meta").textContent = `${c.opcodes.length} valid · ≥ ${c.opcodes.length} is "nothing"`;
  fill(
    $("opcodes"),
    table(
      [["op-code", true], ["action"]],
      c.opcodes.map((o) => [String(o.opcode), o.text]).concat([[`≥ ${c.opcodes.length}`, "nothing"]]),
    ),
  );
}

main();
