// End-to-end test of the creature editor (/editor) in a real headless Chromium (Debian's
// /usr/bin/chromium, driven by playwright-core), against `sinew serve --allow-edit --creatures`.
//
// As a person would, by clicks on the canvas and typing into the panels: it draws three
// particles, two bones and a spring, makes a problem appear beside its field and go again,
// undoes and redoes, drops the body (the preview canvas moves), saves into the creatures folder
// and checks the file with `sinew check`; then it saves an example unchanged and compares the
// bytes, edits the TOML text itself, and opens a run's creature on a read-only server. No page may log a console error.
// Screenshots go to target/browser/editor-*.png. Run with scripts/browser-test.

import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { chromiumPath, launch, out, root, serve, sinew, stop } from "./support.mjs";

const store = join(out, "editor.db");

/** Pixels of a canvas: how many are drawn (not white), how many are red (a problem), a checksum. */
async function canvasStats(page, selector) {
  return page.$eval(selector, (canvas) => {
    const { width, height } = canvas;
    const data = canvas.getContext("2d").getImageData(0, 0, width, height).data;
    let drawn = 0;
    let red = 0;
    let sum = 0;
    for (let i = 0; i < data.length; i += 4) {
      const [r, g, b, a] = [data[i], data[i + 1], data[i + 2], data[i + 3]];
      if (a > 0 && !(r > 245 && g > 245 && b > 245)) drawn += 1;
      // The problem colour, #e03131 (also half transparent over white, ~#ef9898), not the
      // selection's orange.
      if (a > 200 && r > 200 && g < 170 && r - g > 60 && Math.abs(g - b) < 30) red += 1;
      sum = (sum * 31 + r * 3 + g * 5 + b * 7 + a) % 2147483647;
    }
    return { width, height, drawn, red, sum };
  });
}

/** Waits until #check-status matches `pattern` (the check is debounced and asynchronous). */
async function status(page, pattern) {
  await page.waitForFunction(
    (source) => new RegExp(source).test(document.getElementById("check-status").textContent),
    pattern.source,
    { timeout: 10000 },
  );
  return page.locator("#check-status").innerText();
}

/** How many elements match `selector`, once there are `n` (the panels render after the event), or after 5 s. */
async function count(page, selector, n) {
  await page
    .waitForFunction(([sel, want]) => document.querySelectorAll(sel).length === want, [selector, n], { timeout: 5000 })
    .catch(() => {});
  return page.locator(selector).count();
}

/** The value of the first input matching `selector`, once it is `want`, or after 5 s. */
async function valueOf(page, selector, want) {
  await page
    .waitForFunction(([sel, v]) => document.querySelector(sel)?.value === v, [selector, want], { timeout: 5000 })
    .catch(() => {});
  return page.locator(selector).first().inputValue();
}

/** The TOML the server made of the current document (the Source panel). */
const source = (page) => page.locator("#source").inputValue();

test("the creature editor in a real browser", { timeout: 240000 }, async (t) => {
  assert.ok(existsSync(sinew), `no sinew binary at ${sinew}: run cargo build -p sinew-cli`);
  assert.ok(existsSync(chromiumPath), `no Chromium at ${chromiumPath}: apt-get install -y chromium`);
  mkdirSync(out, { recursive: true });
  for (const suffix of ["", "-wal", "-shm"]) rmSync(store + suffix, { force: true });
  const creatures = mkdtempSync(join(tmpdir(), "sinew-creatures-"));
  // A run, so that the editor can open the creature recorded with it (?run=1).
  execFileSync(
    sinew,
    ["evolve", "examples/creatures/inchworm.toml", "--population", "8", "--generations", "1", "--seconds", "1", "--seed", "1", "--store", store, "--quiet"],
    { cwd: root, stdio: ["ignore", "ignore", "inherit"] },
  );

  const server = serve(store, ["--allow-edit", "--creatures", creatures]);
  const base = await server.url;
  const { context, profile } = await launch({ viewport: { width: 1280, height: 800 }, acceptDownloads: true });
  const problems = [];
  const page = context.pages()[0] || (await context.newPage());
  page.on("console", (message) => {
    if (message.type() === "error") problems.push(`console error: ${message.text()}`);
  });
  page.on("pageerror", (error) => problems.push(`page error: ${error.message}`));
  page.on("requestfailed", (request) => {
    const why = request.failure()?.errorText ?? "";
    if (!why.includes("ERR_ABORTED")) problems.push(`request failed: ${request.url()} (${why})`);
  });
  const dialogs = [];
  page.on("dialog", (dialog) => {
    dialogs.push(dialog.message());
    dialog.accept();
  });
  const canvas = page.locator("#editor-canvas");
  const click = (x, y) => canvas.click({ position: { x, y } });
  // Canvas pixels of the three particles: a triangle above the floor.
  const A = [240, 200];
  const B = [440, 200];
  const C = [340, 330];

  try {
    await t.test("an empty editor opens and says what is missing", async () => {
      await page.goto(`${base}/editor`);
      assert.match(await status(page, /problem/), /^1 problem$/);
      assert.match(await page.locator("#problems .problem").first().innerText(), /the creature has no particles/);
      assert.equal(await page.locator("#title").innerText(), "creature");
      for (const tool of ["select", "particle", "bone", "spring", "torsion", "joint", "claw", "segment"]) {
        const title = await page.locator(`[data-tool=${tool}]`).getAttribute("title");
        assert.match(title, /\([A-Z]\)$/, `the ${tool} button's title shows its shortcut: ${title}`);
      }
    });

    await t.test("three particles, two bones and a spring, drawn by clicks on the canvas", async () => {
      await page.locator("[data-tool=particle]").click();
      for (const [x, y] of [A, B, C]) await click(x, y);
      assert.equal(await count(page, "#parts button.part[data-section=particle]", 3), 3);
      await page.keyboard.press("b");
      assert.equal(await page.locator("[data-tool=bone]").getAttribute("aria-pressed"), "true");
      await click(...A);
      await click(...B);
      await click(...B);
      await click(...C);
      // Esc cancels a half-made spring.
      await page.keyboard.press("s");
      await click(...A);
      assert.match(await page.locator("#hint").innerText(), /1 to go/);
      await page.keyboard.press("Escape");
      await click(...A);
      await click(...C);
      assert.equal(await status(page, /^ok$/), "ok");
      assert.equal(await count(page, "#parts button.part[data-section=bone]", 2), 2);
      assert.equal(await count(page, "#parts button.part[data-section=spring]", 1), 1);
      const summary = await page.locator("#summary").innerText();
      assert.match(summary, /mass 3\.000 kg/);
      assert.match(summary, /3 op-codes/);
      const text = await source(page);
      assert.equal((text.match(/^\[\[particle\]\]$/gm) || []).length, 3, text);
      assert.equal((text.match(/^\[\[bone\]\]$/gm) || []).length, 2, text);
      assert.match(text, /^between = \["p1", "p3"\]$/m);
      assert.match(text, /^stiffness = 400(\.0)?$/m);
      // The new spring is selected: its keys, units and defaults are in the property panel.
      assert.equal(await page.locator("#props input[name=damping]").getAttribute("placeholder"), "0");
      assert.match(await page.locator('#props .prop[data-key="stiffness"]').innerText(), /N\/m/);
      // Every key of the panel, its unit and its default come from the format's schema in Rust.
      const schema = await (await page.request.get(`${base}/api/editor/schema`)).json();
      const spring = schema.tables.find((t) => t.path === "spring");
      for (const key of spring.keys) {
        assert.equal(await page.locator(`#props .prop[data-key="${key.key}"]`).count(), 1, key.key);
      }
      assert.equal(await page.locator("#props .prop[data-key]").count(), spring.keys.length);
      const time = spring.keys.find((k) => k.key === "contraction_time").default.world.otherwise;
      assert.equal(await page.locator("#props input[name=contraction_time]").getAttribute("placeholder"), String(time));
      await page.screenshot({ path: join(out, "editor-drawn.png") });
    });

    await t.test("a problem shows beside its field and on the canvas, and goes when fixed", async () => {
      await page.keyboard.press("v");
      await click(...A);
      assert.equal(await valueOf(page, "#props input[name=name]", "p1"), "p1");
      const before = await canvasStats(page, "#editor-canvas");
      await page.locator("#props input[name=mass]").fill("-1");
      await page.locator("#props input[name=mass]").press("Enter");
      assert.equal(await status(page, /problem/), "1 problem");
      const problem = page.locator("#problems .problem");
      assert.match(await problem.innerText(), /particle `p1` has mass -1, but mass must be greater than 0/);
      assert.match(await problem.innerText(), /give the particle a positive mass/);
      await page.locator('#props .prop[data-key="mass"].invalid').waitFor({ timeout: 5000 });
      assert.match(await page.locator('#props .prop[data-key="mass"] .prop-problems').innerText(), /mass must be greater than 0/);
      const bad = await canvasStats(page, "#editor-canvas");
      assert.ok(bad.red > before.red + 20, `the particle is drawn red: ${before.red} -> ${bad.red} red pixels`);
      await page.screenshot({ path: join(out, "editor-problem.png") });
      // Clicking the problem selects its part.
      await page.locator("#parts button.part[data-section=spring]").click();
      assert.equal(await count(page, "#props input[name=mass]", 0), 0);
      await problem.click();
      assert.equal(await valueOf(page, "#props input[name=name]", "p1"), "p1");
      await page.locator("#props input[name=mass]").fill("0.5");
      await page.locator("#props input[name=mass]").press("Enter");
      assert.equal(await status(page, /^ok$/), "ok");
      assert.equal(await count(page, "#problems .problem", 0), 0);
      assert.match(await source(page), /^mass = 0\.5$/m);
      assert.match(await page.locator("#summary").innerText(), /mass 2\.500 kg/);
    });

    await t.test("undo and redo move the document back and forth", async () => {
      await canvas.focus();
      await page.keyboard.press("Control+z");
      await page.waitForFunction(() => !/^mass = 0\.5$/m.test(document.getElementById("source").value));
      assert.match(await source(page), /^mass = -1(\.0)?$/m);
      assert.equal(await status(page, /problem/), "1 problem");
      await page.keyboard.press("Control+z");
      await page.waitForFunction(() => !/^mass = /m.test(document.getElementById("source").value));
      assert.equal(await status(page, /^ok$/), "ok");
      await page.keyboard.press("Control+Shift+z");
      await page.waitForFunction(() => /^mass = -1/m.test(document.getElementById("source").value));
      await page.locator("#redo").click();
      await page.waitForFunction(() => /^mass = 0\.5$/m.test(document.getElementById("source").value));
      assert.equal(await status(page, /^ok$/), "ok");
      assert.equal(await page.locator("#redo").isDisabled(), true);
      // A drag is one undo step; an arrow key nudges by one grid step.
      await page.keyboard.press("v");
      const box = await canvas.boundingBox();
      await page.mouse.move(box.x + C[0], box.y + C[1]);
      await page.mouse.down();
      for (let k = 1; k <= 5; k += 1) await page.mouse.move(box.x + C[0] + 10 * k, box.y + C[1]);
      await page.mouse.up();
      const xy = () =>
        page.evaluate(() => ["x", "y"].map((axis) => document.querySelector(`#props input[name=position][data-axis="${axis}"]`).value));
      const dragged = await xy();
      const start = dragged.slice();
      assert.equal(await valueOf(page, "#props input[name=name]", "p3"), "p3");
      await page.keyboard.press("ArrowUp");
      const up = String(Math.round((Number(dragged[1]) + 0.05) * 1e6) / 1e6);
      await page.waitForFunction((y) => document.querySelector('#props input[name=position][data-axis="y"]').value === y, up);
      await page.keyboard.press("Control+z");
      await page.waitForFunction((y) => document.querySelector('#props input[name=position][data-axis="y"]').value === y, dragged[1]);
      await page.keyboard.press("Control+z");
      const back = await xy();
      assert.equal(Math.round((Number(start[0]) - Number(back[0])) * 1e6) / 1e6, 0.1, `one undo takes back the whole drag: ${start} -> ${back}`);
      await page.keyboard.press("Control+y");
      await page.keyboard.press("Control+y");
      await page.waitForFunction((y) => document.querySelector('#props input[name=position][data-axis="y"]').value === y, up);
      await status(page, /^ok$/);
    });

    await t.test("deleting a particle takes its parts with it, and undo brings them back", async () => {
      await page.locator("#parts button.part[data-section=particle][data-index='2']").click();
      await canvas.focus();
      await page.keyboard.press("Delete");
      assert.match(await page.locator("#hint").innerText(), /Deleted particle p3 with 1 bone, 1 spring/);
      assert.equal(await count(page, "#parts button.part[data-section=spring]", 0), 0);
      await page.keyboard.press("Control+z");
      assert.equal(await count(page, "#parts button.part[data-section=spring]", 1), 1);
      assert.equal(await count(page, "#parts button.part[data-section=bone]", 2), 2);
      // Renaming a particle renames every reference to it.
      await page.locator("#parts button.part[data-section=particle][data-index='2']").click();
      await page.locator("#props input[name=name]").fill("foot");
      await page.locator("#props input[name=name]").press("Enter");
      await page.waitForFunction(() => /^between = \["p1", "foot"\]$/m.test(document.getElementById("source").value));
      assert.equal(await status(page, /^ok$/), "ok");
    });

    await t.test("drop: the body falls and settles in the preview", async () => {
      // Every animation frame for 2 s: how many different pictures the preview shows.
      const pictures = page.evaluate(
        () =>
          new Promise((resolvePictures) => {
            const seen = new Set();
            const start = performance.now();
            const tick = () => {
              const canvas = document.getElementById("preview-canvas");
              const data = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
              let sum = 0;
              for (let i = 0; i < data.length; i += 4) sum = (sum * 31 + data[i] * 3 + data[i + 1] * 5 + data[i + 2] * 7) % 2147483647;
              seen.add(sum);
              if (performance.now() - start < 2000) requestAnimationFrame(tick);
              else resolvePictures(seen.size);
            };
            tick();
          }),
      );
      await page.locator("#drop").click();
      await page.waitForFunction(() => /^t = /.test(document.getElementById("preview-note").textContent), null, { timeout: 15000 });
      const shown = await pictures;
      assert.ok(shown >= 5, `the preview showed ${shown} different pictures in 2 s`);
      const drawn = await canvasStats(page, "#preview-canvas");
      assert.ok(drawn.drawn > 1000, `the preview has ${drawn.drawn} drawn pixels`);
      await page.waitForFunction(() => /^After 3\.0 s/.test(document.getElementById("preview-note").textContent), null, { timeout: 10000 });
      assert.equal(await page.locator("#drop").innerText(), "Drop again");
      await page.screenshot({ path: join(out, "editor-drop.png"), fullPage: true });
    });

    await t.test("download gives the server's text", async () => {
      const [download] = await Promise.all([page.waitForEvent("download"), page.locator("#download").click()]);
      assert.equal(download.suggestedFilename(), "creature.toml");
      const text = readFileSync(await download.path(), "utf8");
      assert.equal(text, await source(page));
    });

    await t.test("save into the creatures folder, and `sinew check` reads the file", async () => {
      await page.locator("#settings input[name=name]").fill("triangle");
      await page.locator("#settings input[name=name]").press("Enter");
      await page.waitForFunction(() => document.getElementById("save-file").value === "triangle.toml");
      await page.locator("#save").click();
      await page.waitForFunction(() => /^Saved to /.test(document.getElementById("saved").textContent));
      const path = join(creatures, "triangle.toml");
      assert.ok((await page.locator("#saved").innerText()).includes(path));
      assert.equal(readFileSync(path, "utf8"), await source(page));
      assert.equal(await page.locator("#evolve").getAttribute("href"), "/evolve?file=triangle.toml");
      assert.equal(await page.locator("#dirty").isHidden(), true);
      const report = execFileSync(sinew, ["check", path], { cwd: root, encoding: "utf8" });
      assert.match(report, /^triangle: ok$/m);
      assert.match(report, /3 particles, 2 bones, 0 joints, 1 springs, 0 torsion springs, 0 claws, 0 segments/);
      assert.match(report, /mass 2\.500 kg/);
      assert.match(report, /spring p1-foot: contract/);
      // Saving again under the same name asks before overwriting.
      await page.locator("#props input[name=name]").fill("toe");
      await page.locator("#props input[name=name]").press("Enter");
      await status(page, /^ok$/);
      const seen = problems.length;
      await page.locator("#save").click();
      await page.waitForFunction(() => /^Saved to /.test(document.getElementById("saved").textContent) && !document.getElementById("dirty").offsetParent);
      assert.match(dialogs[dialogs.length - 1], /triangle\.toml exists/);
      assert.match(readFileSync(path, "utf8"), /"toe"/);
      // The browser logs the 409 answer that made it ask; that one is expected.
      const fresh = problems.splice(seen).filter((p) => !/status of 409/.test(p));
      problems.push(...fresh);
      // The file is in the Open menu and opens again.
      await page.goto(`${base}/editor?file=triangle.toml`);
      assert.equal(await status(page, /^ok$/), "ok");
      assert.equal(await page.locator("#title").innerText(), "triangle");
      assert.ok(await page.locator('#open option[value="file:triangle.toml"]').count());
    });

    await t.test("an example saved unchanged keeps every byte, comments included", async () => {
      await page.goto(`${base}/editor?example=quadruped`);
      assert.equal(await status(page, /^ok$/), "ok");
      assert.equal(await count(page, "#parts button.part[data-section=particle]", 12), 12);
      assert.match(await page.locator("#summary").innerText(), /24 op-codes/);
      await page.screenshot({ path: join(out, "editor-quadruped.png") });
      await page.locator("#save-file").fill("quadruped_copy.toml");
      await page.locator("#save").click();
      await page.waitForFunction(() => /^Saved to /.test(document.getElementById("saved").textContent));
      const saved = readFileSync(join(creatures, "quadruped_copy.toml"));
      const original = readFileSync(join(root, "examples", "creatures", "quadruped.toml"));
      assert.ok(saved.equals(original), "the saved quadruped differs from examples/creatures/quadruped.toml");
      // One edit changes one line: the rest, comments too, stays.
      await page.locator('#parts button.part[data-section=spring][data-index="0"]').click();
      await page.locator("#props input[name=stiffness]").fill("450");
      await page.locator("#props input[name=stiffness]").press("Enter");
      await page.waitForFunction(() => /^stiffness = 450/m.test(document.getElementById("source").value));
      const edited = (await source(page)).split("\n");
      const lines = original.toString("utf8").split("\n");
      assert.equal(edited.length, lines.length);
      assert.equal(edited.filter((line, i) => line !== lines[i]).length, 1);
    });

    await t.test("the other tools: torsion spring, joint, claw and segment", async () => {
      await page.goto(`${base}/editor`);
      await status(page, /problem/);
      await page.keyboard.press("p");
      for (const [x, y] of [A, B, C]) await click(x, y);
      await page.keyboard.press("t");
      for (const [x, y] of [A, C, B]) await click(x, y);
      await page.keyboard.press("j");
      for (const [x, y] of [A, C, B]) await click(x, y);
      await page.keyboard.press("c");
      await click(...C);
      await page.keyboard.press("g");
      await click(520, 380);
      await click(620, 300);
      assert.equal(await status(page, /^ok$/), "ok");
      const text = await source(page);
      assert.match(text, /^\[\[torsion_spring\]\]$/m);
      assert.match(text, /^\[\[joint\]\]\nparticles = \["p1", "p3", "p2"\]\nmin_angle = -150(\.0)?\nmax_angle = 150(\.0)?$/m);
      assert.match(text, /^\[\[claw\]\]\nparticle = "p3"$/m);
      assert.match(text, /^\[\[world\.segment\]\]$/m);
      assert.match(await page.locator("#summary").innerText(), /5 op-codes/);
      // A terrain feature from the settings.
      await page.locator('#settings details[data-group="Terrain"] > summary').click();
      await page.locator("#terrain-kind").selectOption("step");
      await page.locator("#add-terrain").click();
      await page.waitForFunction(() => /^kind = "step"$/m.test(document.getElementById("source").value));
      assert.equal(await status(page, /^ok$/), "ok");
      await page.screenshot({ path: join(out, "editor-tools.png"), fullPage: true });
    });

    await t.test("the Source panel: edit the TOML, apply it, undo it", async () => {
      const text = await source(page);
      await page.locator("#source").fill(text.replace('name = "creature"', 'name = "typed"'));
      await page.locator("#apply-source").click();
      await page.waitForFunction(() => document.getElementById("title").textContent === "typed");
      assert.equal(await status(page, /^ok$/), "ok");
      assert.equal(await valueOf(page, "#settings input[name=name]", "typed"), "typed");
      // Text that is not TOML: its problem shows under the text, the document stays.
      await page.locator("#source").fill('name = "typed"\n[[particle]\n');
      await page.locator("#apply-source").click();
      await page.locator("#source-problems .problem").first().waitFor({ timeout: 5000 });
      assert.match(await page.locator("#source-problems").innerText(), /syntax/i);
      assert.equal(await page.locator("#title").innerText(), "typed");
      await page.locator("#revert-source").click();
      assert.match(await source(page), /^name = "typed"$/m);
      await canvas.focus();
      await page.keyboard.press("Control+z");
      await page.waitForFunction(() => document.getElementById("title").textContent === "creature");
      assert.equal(await status(page, /^ok$/), "ok");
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

  await t.test("a read-only server: check, drop and download work, saving says how to allow it", async () => {
    const readOnly = serve(store);
    const url = await readOnly.url;
    const { context: browser, profile: profile2 } = await launch({ viewport: { width: 1280, height: 800 } });
    const errors = [];
    try {
      const p = browser.pages()[0] || (await browser.newPage());
      p.on("console", (m) => m.type() === "error" && errors.push(m.text()));
      p.on("pageerror", (e) => errors.push(e.message));
      await p.goto(`${url}/editor?run=1`);
      assert.equal(await status(p, /^ok$/), "ok");
      assert.equal(await p.locator("#title").innerText(), "inchworm");
      assert.match(await p.locator("#doc-crumb").innerText(), /run 1/);
      assert.equal(await p.locator("#save").isDisabled(), true);
      assert.match(await p.locator("#save").getAttribute("title"), /sinew serve --allow-edit --creatures DIR/);
      assert.match(await p.locator("#evolve").getAttribute("title"), /--allow-edit/);
      assert.equal(await p.locator("#evolve").getAttribute("href"), null);
      await p.locator("#drop").click();
      await p.waitForFunction(() => /^After /.test(document.getElementById("preview-note").textContent), null, { timeout: 15000 });
      await p.screenshot({ path: join(out, "editor-read-only.png") });
      assert.deepEqual(errors, []);
    } finally {
      await browser.close();
      rmSync(profile2, { recursive: true, force: true });
      await stop(readOnly.child);
      rmSync(creatures, { recursive: true, force: true });
    }
  });
});
