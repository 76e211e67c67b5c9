// The screenshots of docs/web.md (docs/images/web/), taken from a real server in headless
// Chromium: a run evolved from the browser, its page and statistics, a creature, the editor and
// the evolve page. Run with scripts/web-screenshots (not part of the tests).

import { copyFileSync, mkdirSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { launch, out, root, serve, stop } from "./support.mjs";

const docs = join(root, "docs", "images", "web");
mkdirSync(docs, { recursive: true });
mkdirSync(out, { recursive: true });
const store = join(out, "screenshots.db");
for (const suffix of ["", "-wal", "-shm"]) rmSync(store + suffix, { force: true });
const creatures = mkdtempSync(join(tmpdir(), "sinew-shots-"));
copyFileSync(join(root, "examples/creatures/quadruped.toml"), join(creatures, "quadruped.toml"));
const server = serve(store, ["--allow-edit", "--creatures", creatures]);
const base = await server.url;
const { context, profile } = await launch({ viewport: { width: 1280, height: 860 } });
const page = context.pages()[0] || (await context.newPage());
const shot = (name) => page.screenshot({ path: join(docs, `${name}.png`) });
try {
  // A run, started as a person would on the evolve page.
  await page.goto(`${base}/evolve?file=quadruped.toml`);
  await page.waitForFunction(() => document.querySelector('#fields input[name="population"]')?.placeholder);
  await page.fill('#fields input[name="population"]', "60");
  await page.fill('#fields input[name="generations"]', "40");
  await page.click("#start");
  await page.waitForFunction(() => /finished/.test(document.querySelector("#jobs .job-state")?.textContent ?? ""), null, { timeout: 300000, polling: 500 });
  await shot("evolve");
  await page.goto(base);
  await page.waitForSelector("#runs tr");
  await shot("runs");
  await page.goto(`${base}/runs/1`);
  await page.waitForFunction(() => document.querySelectorAll("#generation option").length === 40);
  await page.waitForTimeout(800);
  await shot("run");
  await page.locator("#stats-card").scrollIntoViewIfNeeded();
  await page.waitForTimeout(800);
  await page.locator("#stats-card").screenshot({ path: join(docs, "statistics.png") });
  await page.goto(`${base}/runs/1/creature`);
  await page.waitForTimeout(800);
  await shot("creature");
  await page.goto(`${base}/editor?file=quadruped.toml`);
  await page.waitForFunction(() => document.getElementById("check-status")?.textContent === "ok");
  // A problem, to show where it appears: a negative mass on the first particle.
  await page.locator('#parts button.part[data-section="particle"]').first().click();
  await page.fill('#props input[name="mass"]', "-1");
  await page.keyboard.press("Enter");
  await page.waitForFunction(() => document.querySelectorAll("#problems .problem").length > 0);
  await page.waitForTimeout(400);
  await shot("editor");
} finally {
  await context.close();
  await stop(server.child);
  rmSync(profile, { recursive: true, force: true });
  rmSync(creatures, { recursive: true, force: true });
}
console.log(`screenshots written to ${docs}`);
