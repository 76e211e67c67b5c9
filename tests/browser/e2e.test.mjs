// End-to-end test of `sinew serve` in a real headless Chromium (Debian's /usr/bin/chromium,
// driven by playwright-core; no browser is downloaded).
//
// It evolves a small run with the real binary, serves it on 127.0.0.1 with a free port, and
// checks as a person would: the runs page lists the run and picks up a second run live, the
// run page draws its fitness chart and its statistics (percentile bands, a histogram whose
// scrubber picks the generation, program length, the motion of each generation's best), the
// replay plays (the canvas changes), the creature page
// draws the body, the downloads answer, and no page logs a console error or throws.
// Screenshots go to target/browser/. Run with scripts/browser-test.

import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { existsSync, mkdirSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { chromiumPath, launch, out, root, serve as serveStore, sinew, stop } from "./support.mjs";

const store = join(out, "e2e.db");

/** `sinew evolve` of the example inchworm into the test store (a few tenths of a second). */
function evolve(seed) {
  execFileSync(
    sinew,
    [
      "evolve",
      "examples/creatures/inchworm.toml",
      "--population", "8",
      "--generations", "3",
      "--seconds", "1",
      "--seed", String(seed),
      "--store", store,
      "--quiet",
    ],
    { cwd: root, stdio: ["ignore", "ignore", "inherit"] },
  );
}

/** Starts `sinew serve` on the test store. */
const serve = () => serveStore(store);

/**
 * Pixels of a canvas: how many are drawn (not transparent, not white), how many are green-ish,
 * how many are close to the colour `rgb` (if given), a checksum.
 */
async function canvasStats(page, selector, rgb = null) {
  return page.$eval(
    selector,
    (canvas, rgb) => {
      const { width, height } = canvas;
      const data = canvas.getContext("2d").getImageData(0, 0, width, height).data;
      let drawn = 0;
      let green = 0;
      let match = 0;
      let sum = 0;
      for (let i = 0; i < data.length; i += 4) {
        const [r, g, b, a] = [data[i], data[i + 1], data[i + 2], data[i + 3]];
        if (a > 0 && !(r > 245 && g > 245 && b > 245)) drawn += 1;
        // The best line, #16a34a.
        if (a > 200 && Math.abs(r - 22) < 30 && Math.abs(g - 163) < 30 && Math.abs(b - 74) < 30) green += 1;
        if (rgb && a > 200 && Math.abs(r - rgb[0]) < 8 && Math.abs(g - rgb[1]) < 8 && Math.abs(b - rgb[2]) < 8) match += 1;
        sum = (sum * 31 + r * 3 + g * 5 + b * 7 + a) % 2147483647;
      }
      return { width, height, drawn, green, match, sum };
    },
    rgb,
  );
}

test("sinew serve in a real browser", { timeout: 180000 }, async (t) => {
  assert.ok(existsSync(sinew), `no sinew binary at ${sinew}: run cargo build -p sinew-cli`);
  assert.ok(existsSync(chromiumPath), `no Chromium at ${chromiumPath}: apt-get install -y chromium`);
  mkdirSync(out, { recursive: true });
  for (const suffix of ["", "-wal", "-shm"]) rmSync(store + suffix, { force: true });
  evolve(1);

  const server = serve();
  const base = await server.url;
  const { context, profile } = await launch({ viewport: { width: 1400, height: 1000 } });
  const problems = [];
  const page = context.pages()[0] || (await context.newPage());
  page.on("console", (message) => {
    if (message.type() === "error") problems.push(`console error: ${message.text()}`);
  });
  page.on("pageerror", (error) => problems.push(`page error: ${error.message}`));
  page.on("requestfailed", (request) => {
    // Leaving a page aborts its poll in flight (net::ERR_ABORTED); any other failure counts.
    const why = request.failure()?.errorText ?? "";
    if (!why.includes("ERR_ABORTED")) problems.push(`request failed: ${request.url()} (${why})`);
  });

  try {
    await t.test("the runs page lists the run", async () => {
      await page.goto(`${base}/`);
      const row = page.locator('tr[data-run="1"]');
      await row.waitFor({ timeout: 15000 });
      const text = await row.innerText();
      assert.match(text, /inchworm/);
      assert.match(text, /walk/);
      assert.match(text, /finished/);
      assert.match(text, /3 \/ 3/);
      assert.match(text, /\d+\.\d{4} m/);
      await page.locator("#live.on").waitFor({ timeout: 5000 });
      await page.screenshot({ path: join(out, "runs.png"), fullPage: true });
    });

    await t.test("a run evolving into the same store appears without a reload", async () => {
      const marker = await page.evaluate(() => (window.__sameDocument = Math.random()));
      evolve(2);
      await page.locator('tr[data-run="2"]').waitFor({ timeout: 10000 });
      assert.equal(await page.evaluate(() => window.__sameDocument), marker, "the page was not reloaded");
      assert.equal(await page.locator("#runs tr").count(), 2);
      await page.screenshot({ path: join(out, "runs-live.png"), fullPage: true });
    });

    await t.test("the run page draws the fitness chart", async () => {
      await page.locator('tr[data-run="1"] a.run-link').click();
      await page.waitForURL(`${base}/runs/1`);
      await page.locator("#generation option").nth(2).waitFor({ state: "attached", timeout: 15000 });
      assert.equal(await page.locator("#generation option").count(), 3);
      await page.waitForFunction(() => document.getElementById("title").textContent.includes("inchworm"));
      const chart = await canvasStats(page, "#chart");
      assert.ok(chart.width > 100 && chart.height > 100, JSON.stringify(chart));
      assert.ok(chart.drawn > 2000, `chart has ${chart.drawn} drawn pixels`);
      assert.ok(chart.green > 50, `chart has ${chart.green} pixels of the best line`);
      const settings = await page.locator("#ga-settings").innerText();
      assert.match(settings, /population size\s+8/);
    });

    await t.test("the run page draws the statistics: percentiles, histogram, length, measures", async () => {
      // The measures are replayed on the server: their table fills last.
      await page.locator("#measures-table tbody tr").nth(2).waitFor({ state: "attached", timeout: 15000 });
      for (const id of ["#chart-percentiles", "#chart-histogram", "#chart-length", "#chart-measures"]) {
        const stats = await canvasStats(page, id);
        assert.ok(stats.width > 100 && stats.height > 100, `${id}: ${JSON.stringify(stats)}`);
        assert.ok(stats.drawn > 1000, `${id} has ${stats.drawn} drawn pixels`);
      }
      // The 10-90 % band (#e5d8fb) and the best line are in the percentile chart.
      const band = await canvasStats(page, "#chart-percentiles", [0xe5, 0xd8, 0xfb]);
      assert.ok(band.match > 100, `the percentile band has ${band.match} pixels`);
      assert.ok(band.green > 20, `the percentile chart has ${band.green} pixels of the best line`);
      // Bars of the histogram (#2f6fd6).
      const bars = await canvasStats(page, "#chart-histogram", [0x2f, 0x6f, 0xd6]);
      assert.ok(bars.match > 200, `the histogram has ${bars.match} bar pixels`);

      // The histogram shows the latest generation; the scrubber picks another.
      const scrubber = page.locator("#histogram-generation");
      assert.equal(await scrubber.getAttribute("max"), "2");
      assert.equal(await scrubber.inputValue(), "2");
      assert.equal(await page.locator("#histogram-label").innerText(), "generation 2");
      assert.equal(await page.locator("#chart-histogram").getAttribute("data-generation"), "2");
      const readoutBefore = await page.locator("#histogram-readout").innerText();
      assert.match(readoutBefore, /^8 individuals · p10 -?\d+\.\d{3} · median/);
      const before = await canvasStats(page, "#chart-histogram");
      await page.$eval("#histogram-generation", (input) => {
        input.value = "0";
        input.dispatchEvent(new Event("input", { bubbles: true }));
      });
      assert.equal(await page.locator("#histogram-label").innerText(), "generation 0");
      assert.equal(await page.locator("#chart-histogram").getAttribute("data-generation"), "0");
      const after = await canvasStats(page, "#chart-histogram");
      const readoutAfter = await page.locator("#histogram-readout").innerText();
      assert.ok(after.sum !== before.sum || readoutAfter !== readoutBefore, "the histogram did not change with the generation");

      // The motion measures of each generation's best, newest first.
      const table = page.locator("#measures-table");
      const head = await table.locator("thead").textContent();
      for (const label of ["gen", "fitness", "max tilt", "turns", "airborne share", "Froude", "cost of transport"]) {
        assert.ok(head.includes(label), `the measures table has a ${label} column: ${head}`);
      }
      assert.equal(await table.locator("tbody tr").count(), 3);
      assert.equal(await table.locator("tbody tr").first().getAttribute("data-generation"), "2");
      assert.match(await table.locator("tbody tr").first().innerText(), /\d+\.\d{4} m/);
      assert.match(await page.locator("#measures-meta").innerText(), /^3 replays of 1\.00 s \(every generation\)$/);
      // Another measure in the chart.
      const tilt = await canvasStats(page, "#chart-measures");
      await page.locator("#measures-kind").selectOption("airborne_share");
      const airborne = await canvasStats(page, "#chart-measures");
      assert.notEqual(airborne.sum, tilt.sum, "the measures chart did not change with the measure");
      assert.ok(await page.locator("#stats-note").isHidden(), "no note: every generation recorded its population");
      await page.locator("#stats-card").screenshot({ path: join(out, "stats.png") });
    });

    await t.test("the replay plays: the canvas changes and the listing follows", async () => {
      await page.waitForFunction(() => Number(document.getElementById("scrub").max) > 10, null, { timeout: 15000 });
      const before = await canvasStats(page, "#scene");
      assert.ok(before.drawn > 1000, `scene has ${before.drawn} drawn pixels`);
      const timeBefore = await page.locator("#time").innerText();
      await page.locator("#play").click();
      await page.waitForFunction(() => document.getElementById("scrub").value !== "0", null, { timeout: 5000 });
      await page.waitForTimeout(600);
      const during = await canvasStats(page, "#scene");
      assert.notEqual(during.sum, before.sum, "the replay canvas did not change while playing");
      assert.notEqual(await page.locator("#time").innerText(), timeBefore);
      assert.equal(await page.locator("#play").innerText(), "Pause");
      assert.equal(await page.locator(".listing li.current").count(), 1);
      await page.screenshot({ path: join(out, "run.png"), fullPage: true });
      await page.locator("#play").click();
      assert.equal(await page.locator("#play").innerText(), "Play");
      // Scrub and step.
      const scrubTo = (frame) =>
        page.$eval(
          "#scrub",
          (input, value) => {
            input.value = String(value);
            input.dispatchEvent(new Event("input", { bubbles: true }));
          },
          frame,
        );
      await scrubTo(5);
      await page.locator("#forward").click();
      assert.equal(await page.locator("#scrub").inputValue(), "6");
      await page.locator("#back").click();
      await page.locator("#back").click();
      assert.equal(await page.locator("#scrub").inputValue(), "4");
      await scrubTo(0);
      assert.match(await page.locator("#time").innerText(), /^0\.00 \//);
      assert.match(await page.locator("#distance").innerText(), /^-?0\.000 m$/);
      // The motion measures of the whole replay.
      const motion = await page.locator("#motion").innerText();
      for (const label of ["max tilt", "turns", "airborne", "Froude", "cost of transport"]) {
        assert.ok(motion.includes(label), `the motion readout shows ${label}: ${motion}`);
      }
      assert.match(motion, /\d+\.\d°/);
      // Another generation.
      await page.locator("#generation").selectOption("0");
      await page.waitForFunction(() => document.getElementById("dl-program").href.includes("/generations/0/"));
    });

    await t.test("downloads answer with a program and a GIF", async () => {
      const program = await page.evaluate(async () => {
        const response = await fetch(document.getElementById("dl-program").href);
        return { status: response.status, body: await response.json() };
      });
      assert.equal(program.status, 200);
      assert.ok(Array.isArray(program.body.opcodes) && program.body.opcodes.length > 0);
      assert.equal(program.body.loop, true);
      const gif = await page.evaluate(async () => {
        const response = await fetch(document.getElementById("dl-gif").href);
        const bytes = new Uint8Array(await response.arrayBuffer());
        return { status: response.status, type: response.headers.get("content-type"), head: String.fromCharCode(...bytes.slice(0, 6)) };
      });
      assert.deepEqual(gif, { status: 200, type: "image/gif", head: "GIF89a" });
    });

    await t.test("the Export panel's glTF plays in three.js and matches `sinew trace` within 1 mm", async () => {
      const links = await page.evaluate(() =>
        ["dl-glb", "dl-json", "dl-cycle"].map((id) => {
          const a = document.getElementById(id);
          return { href: a.href, hidden: a.hidden, download: a.getAttribute("download") };
        }),
      );
      assert.ok(links.every((l) => l.href.includes("/generations/0/export/") && !l.hidden), JSON.stringify(links));
      assert.match(links[2].href, /cycle=true/);
      // The reference: the same program (generation 0's best) through `sinew trace`.
      const program = await page.evaluate(async () => (await fetch(document.getElementById("dl-program").href)).text());
      const programPath = join(out, "export-gen0.json");
      writeFileSync(programPath, program);
      const csv = join(out, "export-gen0.csv");
      execFileSync(sinew, ["trace", "examples/creatures/inchworm.toml", "-p", programPath, "--seconds", "1", "-o", csv], { cwd: root });
      const rows = new Map();
      for (const row of readFileSync(csv, "utf8").trim().split("\n").slice(1)) {
        const [time, , x, y] = row.split(",");
        if (!rows.has(time)) rows.set(time, []);
        rows.get(time).push([Number(x), Number(y)]);
      }
      const doc = await page.evaluate(async () => (await fetch(document.getElementById("dl-json").href)).json());
      assert.equal(doc.format, "sinew-animation");
      // three.js from tests/browser/node_modules, served on the app's origin for this test only.
      const threeDir = join(root, "tests", "browser", "node_modules", "three");
      await page.route(`${base}/__three/**`, (route) => {
        const path = new URL(route.request().url()).pathname.replace("/__three/", "");
        if (path === "test.html") {
          return route.fulfill({
            contentType: "text/html",
            body: `<!doctype html><script type="importmap">{"imports": {"three": "/__three/build/three.module.js", "three/addons/": "/__three/examples/jsm/"}}</script><p>three.js test</p>`,
          });
        }
        return route.fulfill({ contentType: "text/javascript", body: readFileSync(join(threeDir, path)) });
      });
      await page.goto(`${base}/__three/test.html`);
      // Keyframe times that fall on steps 100, 250 and 450 (0.2, 0.5, 0.9 s at 60 fps and 500 Hz).
      const times = [0.2, 0.5, 0.9];
      const seen = await page.evaluate(
        async ({ url, times, names }) => {
          const THREE = await import("three");
          const { GLTFLoader } = await import("three/addons/loaders/GLTFLoader.js");
          const buffer = await (await fetch(url)).arrayBuffer();
          const gltf = await new GLTFLoader().parseAsync(buffer, "");
          const mixer = new THREE.AnimationMixer(gltf.scene);
          mixer.clipAction(gltf.animations[0]).play();
          const out = [];
          for (const t of times) {
            mixer.setTime(t);
            gltf.scene.updateMatrixWorld(true);
            out.push(
              names.map((name) => {
                const node = gltf.scene.getObjectByName(name);
                if (!node) return null;
                const v = node.getWorldPosition(new THREE.Vector3());
                return [v.x, v.y, v.z];
              }),
            );
          }
          return { clips: gltf.animations.length, duration: gltf.animations[0].duration, out };
        },
        { url: links[0].href, times, names: doc.bones.map((b) => b.name) },
      );
      assert.equal(seen.clips, 1);
      assert.ok(Math.abs(seen.duration - doc.duration) < 1e-6, `clip ${seen.duration} s, export ${doc.duration} s`);
      times.forEach((time, k) => {
        const state = rows.get(String(time));
        assert.ok(state, `no trace row at t = ${time}`);
        doc.bones.forEach((bone, i) => {
          const [a, b] = bone.particles;
          const expected = [0.5 * (state[a][0] + state[b][0]), 0.5 * (state[a][1] + state[b][1])];
          const got = seen.out[k][i];
          assert.ok(got, `three.js found no node ${bone.name}`);
          const error = Math.hypot(got[0] - expected[0], got[1] - expected[1], got[2]);
          assert.ok(error < 0.001, `${bone.name} at ${time} s: three.js ${got}, trace ${expected} (${error} m apart)`);
        });
      });
      await page.unroute(`${base}/__three/**`);
      await page.goto(`${base}/runs/1`);
      await page.locator("#dl-glb").waitFor({ timeout: 15000 });
    });

    await t.test("the creature page draws the body with its parts", async () => {
      await page.goto(`${base}/runs/1/creature`);
      await page.waitForFunction(() => document.getElementById("title").textContent === "inchworm");
      const scene = await canvasStats(page, "#scene");
      assert.ok(scene.drawn > 1000, `creature canvas has ${scene.drawn} drawn pixels`);
      const parts = await page.locator("#parts").innerText();
      for (const name of ["tail", "middle", "head", "belly", "back_foot", "front_foot"]) {
        assert.ok(parts.includes(name), `${name} missing from the parts`);
      }
      assert.match(await page.locator("#opcodes").innerText(), /claw front_foot: grip/);
      await page.screenshot({ path: join(out, "creature.png"), fullPage: true });
    });

    await t.test("unknown runs show an error page, not a broken app", async () => {
      const seen = problems.length;
      const response = await page.goto(`${base}/runs/999`);
      assert.equal(response.status(), 404);
      assert.match(await page.locator("body").innerText(), /no run 999/);
      // The browser logs the 404 of the page itself; that one is expected.
      const fresh = problems.splice(seen).filter((p) => !/status of 404/.test(p));
      problems.push(...fresh);
    });

    await t.test("no console errors and no page errors", () => {
      assert.deepEqual(problems, []);
    });
  } finally {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
    const code = await stop(server.child);
    assert.equal(code, 0, `sinew serve exited with ${code} after SIGTERM:\n${server.log()}`);
  }
});
