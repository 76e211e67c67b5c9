// `sinew export` checked by real consumers: the Khronos glTF validator (gltf-validator) must
// report 0 errors on every glTF sinew writes, the keyframe JSON must match its JSON Schema
// (docs/sinew-animation.schema.json, with ajv) and `sinew trace` exactly, and a --cycle must
// loop with the error it reports. Run with scripts/browser-test.

import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import validator from "gltf-validator";
import Ajv from "ajv";

const root = resolve(dirname(fileURLToPath(import.meta.url)), "..", "..");
const sinew = process.env.SINEW_BIN || join(root, "target", "debug", "sinew");
const work = mkdtempSync(join(tmpdir(), "sinew-export-"));
process.on("exit", () => rmSync(work, { recursive: true, force: true }));

function creature(name) {
  return [`examples/creatures/${name}.toml`, "-p", `examples/programs/${name}.json`];
}

/** Runs `sinew export ...` and returns what it printed on stderr. */
function exportTo(out, ...args) {
  return execFileSync(sinew, ["export", ...args, "-o", out], { cwd: root, encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] })
    + "";
}

function exportStderr(out, ...args) {
  const r = execFileSync("sh", ["-c", `"$0" export "$@" 2>&1 >/dev/null`, sinew, ...args, "-o", out], { cwd: root, encoding: "utf8" });
  return r;
}

/** `sinew trace` rows as a map from step to particle positions, in particle order. */
function trace(name, seconds) {
  const csv = join(work, `${name}.csv`);
  execFileSync(sinew, ["trace", ...creature(name), "--seconds", String(seconds), "-o", csv], { cwd: root });
  const rows = readFileSync(csv, "utf8").trim().split("\n").slice(1);
  const byTime = new Map();
  for (const row of rows) {
    const [t, particle, x, y] = row.split(",");
    if (!byTime.has(t)) byTime.set(t, []);
    byTime.get(t).push({ particle, x: Number(x), y: Number(y) });
  }
  return byTime;
}

async function validate(path) {
  const bytes = new Uint8Array(readFileSync(path));
  const report = await validator.validateBytes(bytes, { uri: path, maxIssues: 100 });
  return report;
}

test("every glTF sinew writes passes the Khronos validator with 0 errors", async () => {
  const cases = [
    ["quadruped.glb", [...creature("quadruped")]],
    ["biped-particles.gltf", [...creature("biped"), "--particles", "--fps", "30"]],
    ["quadruped-cycle.glb", [...creature("quadruped"), "--cycle"]],
    ["inchworm-cycle-in-place.gltf", [...creature("inchworm"), "--cycle", "--in-place"]],
    ["hopper-jump.glb", [...creature("hopper"), "--seconds", "3"]],
    ["wall-climber.glb", [...creature("wall_climber"), "--seconds", "2"]],
  ];
  for (const [file, args] of cases) {
    const path = join(work, file);
    exportTo(path, ...args);
    const report = await validate(path);
    const errors = report.issues.messages.filter((m) => m.severity === 0);
    assert.equal(report.issues.numErrors, 0, `${file}: ${JSON.stringify(errors, null, 1)}`);
    assert.ok(report.info.animationCount === 1, `${file} has one animation`);
    assert.ok(report.info.drawCallCount > 1, `${file} draws its bones`);
    assert.equal(report.issues.numWarnings, 0, `${file}: ${JSON.stringify(report.issues.messages)}`);
  }
});

test("the keyframe JSON matches its schema and `sinew trace` exactly", () => {
  const schema = JSON.parse(readFileSync(join(root, "docs", "sinew-animation.schema.json"), "utf8"));
  const ajv = new Ajv({ allErrors: true });
  const check = ajv.compile(schema);
  const path = join(work, "quadruped.json");
  exportTo(path, ...creature("quadruped"), "--seconds", "2", "--fps", "50");
  const doc = JSON.parse(readFileSync(path, "utf8"));
  assert.ok(check(doc), JSON.stringify(check.errors));
  assert.equal(doc.format, "sinew-animation");
  assert.equal(doc.version, 1);
  assert.equal(doc.times.length, 101);
  const rows = trace("quadruped", 2);
  doc.steps.forEach((step, k) => {
    const t = String(step / doc.physics_hz);
    const state = rows.get(t);
    assert.ok(state, `no trace row at t = ${t}`);
    doc.particles.forEach((p, i) => {
      assert.equal(state[i].particle, p.name);
      assert.equal(p.x[k], state[i].x, `${p.name} x at step ${step}`);
      assert.equal(p.y[k], state[i].y, `${p.name} y at step ${step}`);
    });
    for (const b of doc.bones) {
      const [a, c] = b.particles;
      assert.equal(b.x[k], 0.5 * (state[a].x + state[c].x));
    }
  });
  // Actuator states at op-code ticks, and the measures of `sinew run`.
  assert.ok(doc.actuators.length >= 399 && doc.actuators.length <= 401, `${doc.actuators.length} ticks in 2 s`);
  assert.ok(["contract", "relax", "stretch"].includes(doc.actuators[0].springs[0]));
  const run = JSON.parse(execFileSync(sinew, ["run", ...creature("quadruped"), "--seconds", "2", "--json"], { cwd: root }));
  assert.deepEqual(doc.measures, run.motion);
  // A document that breaks the schema is caught.
  assert.equal(check({ ...doc, version: 2 }), false);
});

test("a cycle loops with the error it reports, and carries its root motion", () => {
  const path = join(work, "quadruped-cycle.json");
  const printed = exportStderr(path, ...creature("quadruped"), "--cycle");
  const doc = JSON.parse(readFileSync(path, "utf8"));
  assert.ok(doc.cycle, "a cycle was found");
  const { loop_error: error, period, root_motion: rootMotion } = doc.cycle;
  assert.match(printed, new RegExp(`loop error ${error.toFixed(6)} m`));
  assert.ok(error < 0.01, `the quadruped's walk cycle loops within 1 cm (${error} m)`);
  assert.ok(Math.abs(doc.duration - period) < 1e-12);
  // The reported error is the largest particle distance between the first and last poses,
  // both relative to the centre of mass (x is already relative: the cycle is in place).
  const last = doc.times.length - 1;
  let worst = 0;
  for (const p of doc.particles) {
    const dx = p.x[last] - p.x[0];
    const dy = (p.y[last] - doc.root.y[last]) - (p.y[0] - doc.root.y[0]);
    worst = Math.max(worst, Math.hypot(dx, dy));
  }
  assert.ok(Math.abs(worst - error) < 1e-9, `recomputed ${worst}, reported ${error}`);
  assert.ok(Math.abs(doc.root.x[last] - doc.root.x[0] - rootMotion[0]) < 1e-12);
  assert.ok(rootMotion[0] > 0, "the quadruped walks forward");
  // A program played once has no cycle: a clear error, exit 2.
  assert.throws(
    () => execFileSync(sinew, ["export", ...creature("hopper"), "--cycle", "-o", join(work, "x.glb")], { cwd: root, stdio: "pipe" }),
    (e) => e.status === 2 && /needs a looped program/.test(String(e.stderr)),
  );
});
