// The run page's statistics: percentile bands, a histogram per generation with a scrubber,
// program length, and the motion measures of each generation's best (a chart and a table).
// The numbers come from /api/runs/{id}/stats and /api/runs/{id}/measures (docs/web.md,
// "Statistics"), the same ones `sinew plot --kind ...` draws.

import { COLORS, api, banner, drawAxes, el, fill, fitCanvas, niceStep, num, stepDecimals } from "./common.js";

const MARGIN = { top: 12, right: 16, bottom: 40, left: 64 };

/** The colours of the statistics (the same as sinew-render's chart colours). */
export const STAT_COLORS = {
  median: "#7c3aed",
  band: "#e5d8fb", // the median's purple four fifths of the way to white
  length: "#0f766e",
  lengthBand: "#cfe4e2",
  bar: COLORS.mean,
  below: COLORS.worst,
};

/** The measures of each generation's best: key in the API, label, unit, digits. */
const MEASURES = [
  { key: "max_tilt_deg", label: "max tilt", unit: "°", digits: 1 },
  { key: "turns", label: "turns", unit: "", digits: 2 },
  { key: "airborne_share", label: "airborne share", unit: "", digits: 2 },
  { key: "froude", label: "Froude", unit: "", digits: 3 },
  { key: "cost_of_transport", label: "cost of transport", unit: "", digits: 2 },
];

/** Measures are replayed on the server: refetch at most this often while a run grows, ms. */
const MEASURES_EVERY_MS = 5000;

/** Draws axes, grid and labels on a canvas; returns the scales, or null for nothing to show. */
function frame(canvas, { xs, ys, yLabel, xLabel = "generation", empty, wholeY = false }) {
  const { ctx, width, height } = fitCanvas(canvas);
  ctx.clearRect(0, 0, width, height);
  ctx.font = "12px system-ui, sans-serif";
  const finite = ys.filter((v) => Number.isFinite(v));
  if (xs.length === 0 || finite.length === 0) {
    ctx.fillStyle = COLORS.muted;
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.fillText(empty, width / 2, height / 2);
    return null;
  }
  const x0 = MARGIN.left;
  const x1 = width - MARGIN.right;
  const y0 = height - MARGIN.bottom;
  const y1 = MARGIN.top;
  let g0 = Math.min(...xs);
  let g1 = Math.max(...xs);
  if (!(g1 > g0)) g1 = g0 + 1;
  let lo = Math.min(...finite);
  let hi = Math.max(...finite);
  if (!(hi > lo)) {
    const pad = Math.abs(hi) > 0 ? Math.abs(hi) * 0.1 : 0.1;
    lo -= pad;
    hi += pad;
  }
  let yStep = niceStep(hi - lo, 4);
  if (wholeY) yStep = Math.max(1, Math.round(yStep));
  lo = Math.floor(lo / yStep) * yStep;
  hi = Math.ceil(hi / yStep) * yStep;
  const sx = (g) => x0 + ((g - g0) / (g1 - g0)) * (x1 - x0);
  const sy = (v) => y0 - ((v - lo) / (hi - lo)) * (y0 - y1);

  ctx.lineWidth = 1;
  ctx.textAlign = "right";
  ctx.textBaseline = "middle";
  const yDecimals = wholeY ? 0 : stepDecimals(yStep);
  for (let v = lo; v <= hi + yStep / 2; v += yStep) {
    const y = Math.round(sy(v)) + 0.5;
    ctx.strokeStyle = COLORS.grid;
    ctx.beginPath();
    ctx.moveTo(x0, y);
    ctx.lineTo(x1, y);
    ctx.stroke();
    ctx.fillStyle = COLORS.muted;
    ctx.fillText((Math.abs(v) < yStep / 1e6 ? 0 : v).toFixed(yDecimals), x0 - 8, y);
  }
  const span = g1 - g0;
  const whole = xLabel === "generation";
  let xStep = niceStep(span, Math.max(2, Math.floor((x1 - x0) / 70)));
  if (whole) xStep = Math.max(1, Math.round(xStep));
  const xDecimals = whole ? 0 : stepDecimals(xStep);
  ctx.textAlign = "center";
  ctx.textBaseline = "top";
  for (let g = Math.ceil(g0 / xStep - 1e-9) * xStep; g <= g1 + xStep * 1e-9; g += xStep) {
    const x = Math.round(sx(g)) + 0.5;
    ctx.strokeStyle = COLORS.axis;
    ctx.beginPath();
    ctx.moveTo(x, y0);
    ctx.lineTo(x, y0 + 5);
    ctx.stroke();
    ctx.fillStyle = COLORS.muted;
    ctx.fillText((Math.abs(g) < xStep / 1e6 ? 0 : g).toFixed(xDecimals), x, y0 + 8);
  }
  drawAxes(ctx, { left: x0, right: x1, top: y1, bottom: y0, height, xTitle: xLabel, yTitle: yLabel, yTitleX: 13 });
  return { ctx, sx, sy, x0, x1, y0, y1, g0, g1, lo, hi };
}

/** A line through the finite points of `rows` (value from `get`), broken where one is missing. */
function line(f, rows, get, color, widthPx) {
  const { ctx, sx, sy } = f;
  ctx.strokeStyle = color;
  ctx.lineWidth = widthPx;
  ctx.lineJoin = "round";
  ctx.beginPath();
  let open = false;
  for (const r of rows) {
    const v = get(r);
    if (v === null || v === undefined || !Number.isFinite(v)) {
      open = false;
      continue;
    }
    if (open) ctx.lineTo(sx(r.generation), sy(v));
    else ctx.moveTo(sx(r.generation), sy(v));
    open = true;
  }
  ctx.stroke();
  if (rows.length <= 60) {
    ctx.fillStyle = color;
    for (const r of rows) {
      const v = get(r);
      if (v === null || v === undefined || !Number.isFinite(v)) continue;
      ctx.beginPath();
      ctx.arc(sx(r.generation), sy(v), 2.2, 0, Math.PI * 2);
      ctx.fill();
    }
  }
}

/** A shaded band between `low` and `high`, one polygon per run of generations that have both. */
function band(f, rows, low, high, color) {
  const { ctx, sx, sy } = f;
  ctx.fillStyle = color;
  let run = [];
  const flush = () => {
    if (run.length === 1) {
      const r = run[0];
      ctx.fillRect(sx(r.generation) - 2, sy(high(r)), 4, sy(low(r)) - sy(high(r)));
    } else if (run.length > 1) {
      ctx.beginPath();
      run.forEach((r, i) => (i === 0 ? ctx.moveTo(sx(r.generation), sy(high(r))) : ctx.lineTo(sx(r.generation), sy(high(r)))));
      for (const r of run.slice().reverse()) ctx.lineTo(sx(r.generation), sy(low(r)));
      ctx.closePath();
      ctx.fill();
    }
    run = [];
  };
  for (const r of rows) {
    const a = low(r);
    const b = high(r);
    if (a === null || b === null || !Number.isFinite(a) || !Number.isFinite(b)) flush();
    else run.push(r);
  }
  flush();
}

/** A dashed vertical guide at `generation` (the one the histogram shows). */
function guide(f, generation) {
  if (generation === null || generation < f.g0 || generation > f.g1) return;
  const { ctx } = f;
  const x = Math.round(f.sx(generation)) + 0.5;
  ctx.strokeStyle = "#f59f00";
  ctx.lineWidth = 1;
  ctx.setLineDash([4, 4]);
  ctx.beginPath();
  ctx.moveTo(x, f.y1);
  ctx.lineTo(x, f.y0);
  ctx.stroke();
  ctx.setLineDash([]);
}

/**
 * The statistics of one run on the run page. `ui` holds the elements (see run.html);
 * `refresh()` is called whenever the store changed.
 */
export class RunStatistics {
  constructor(runId, ui) {
    this.runId = runId;
    this.ui = ui;
    this.stats = null;
    this.measures = null;
    this.shown = null; // the generation the histogram shows
    this.follow = true; // the histogram follows the latest generation until moved
    this.measuresAt = 0;
    this.measuresTimer = null;
    this.measuresFor = null;
    ui.scrubber.addEventListener("input", () => {
      const rows = this.rows();
      const i = Number(ui.scrubber.value);
      if (!rows[i]) return;
      this.follow = i === rows.length - 1;
      this.shown = rows[i].generation;
      this.drawHistogram();
      this.drawPercentiles();
      this.drawLength();
    });
    ui.measureKind.addEventListener("change", () => this.drawMeasures());
    for (const canvas of [ui.percentiles, ui.histogram, ui.length, ui.measuresChart]) {
      new ResizeObserver(() => this.draw()).observe(canvas);
    }
  }

  rows() {
    return this.stats ? this.stats.generations : [];
  }

  async refresh() {
    let stats;
    try {
      stats = await api(`/api/runs/${this.runId}/stats`);
      banner(this.ui.error, null);
    } catch (e) {
      banner(this.ui.error, `Statistics: ${e.message}`);
      return;
    }
    this.stats = stats;
    const rows = this.rows();
    const s = this.ui.scrubber;
    s.max = String(Math.max(0, rows.length - 1));
    s.disabled = rows.length === 0;
    if (this.follow || !rows.some((r) => r.generation === this.shown)) {
      this.shown = rows.length ? rows[rows.length - 1].generation : null;
      this.follow = true;
    }
    const index = rows.findIndex((r) => r.generation === this.shown);
    s.value = String(Math.max(0, index));
    if (stats.note) banner(this.ui.note, stats.note, "info");
    else banner(this.ui.note, null);
    this.draw();
    this.scheduleMeasures(rows.length);
  }

  /** Refetches the measures when the run has grown, at most every MEASURES_EVERY_MS. */
  scheduleMeasures(count) {
    if (count === this.measuresFor || this.measuresTimer !== null) return;
    const wait = Math.max(0, this.measuresAt + MEASURES_EVERY_MS - Date.now());
    this.measuresTimer = setTimeout(async () => {
      this.measuresTimer = null;
      this.measuresAt = Date.now();
      const wanted = this.rows().length;
      try {
        this.measures = await api(`/api/runs/${this.runId}/measures`);
        this.measuresFor = wanted;
        banner(this.ui.measuresError, null);
      } catch (e) {
        banner(this.ui.measuresError, `Motion measures: ${e.message}`);
        this.measuresFor = wanted;
      }
      this.drawMeasures();
      this.renderMeasuresTable();
      if (this.rows().length !== this.measuresFor) this.scheduleMeasures(this.rows().length);
    }, wait);
  }

  draw() {
    this.drawPercentiles();
    this.drawHistogram();
    this.drawLength();
    this.drawMeasures();
  }

  drawPercentiles() {
    const rows = this.rows();
    const keys = ["best", "mean", "worst", "p10", "p50", "p90"];
    const f = frame(this.ui.percentiles, {
      xs: rows.map((r) => r.generation),
      ys: rows.flatMap((r) => keys.map((k) => r[k])).filter((v) => v !== null),
      yLabel: "fitness (m)",
      empty: "no generation recorded yet",
    });
    if (!f) return;
    band(f, rows, (r) => r.p10, (r) => r.p90, STAT_COLORS.band);
    guide(f, this.shown);
    line(f, rows, (r) => r.worst, COLORS.worst, 1.5);
    line(f, rows, (r) => r.mean, COLORS.mean, 1.75);
    line(f, rows, (r) => r.p50, STAT_COLORS.median, 1.75);
    line(f, rows, (r) => r.best, COLORS.best, 2.5);
  }

  drawLength() {
    const rows = this.rows();
    const f = frame(this.ui.length, {
      xs: rows.map((r) => r.generation),
      ys: rows.flatMap((r) => [r.length_mean, r.length_min, r.length_max]).filter((v) => v !== null),
      yLabel: "op-codes",
      empty: "no generation recorded yet",
    });
    if (!f) return;
    band(f, rows, (r) => r.length_min, (r) => r.length_max, STAT_COLORS.lengthBand);
    guide(f, this.shown);
    line(f, rows, (r) => r.length_median, STAT_COLORS.length, 1.75);
    line(f, rows, (r) => r.length_mean, COLORS.mean, 2);
  }

  drawHistogram() {
    const ui = this.ui;
    const stats = this.stats;
    const row = this.rows().find((r) => r.generation === this.shown) || null;
    const { ctx, width, height } = fitCanvas(ui.histogram);
    ctx.clearRect(0, 0, width, height);
    ctx.font = "12px system-ui, sans-serif";
    const say = (text) => {
      ctx.fillStyle = COLORS.muted;
      ctx.textAlign = "center";
      ctx.textBaseline = "middle";
      ctx.fillText(text, width / 2, height / 2);
    };
    if (!row) {
      ui.histogramLabel.textContent = "–";
      ui.histogramReadout.textContent = "";
      say("no generation recorded yet");
      return;
    }
    ui.histogramLabel.textContent = `generation ${row.generation}`;
    ui.histogram.dataset.generation = String(row.generation);
    if (!row.histogram || !stats.bins) {
      ui.histogramReadout.textContent = `best ${num(row.best, 4)} m · mean ${num(row.mean, 4)} m · worst ${num(row.worst, 4)} m`;
      say("the fitness of every individual was not recorded for this generation");
      return;
    }
    const edges = stats.bins.edges;
    const counts = row.histogram.counts;
    const cut = stats.bins.cut_below;
    // Each generation on its own scale: the random first one would flatten the rest.
    const top = Math.max(1, row.histogram.below, ...counts);
    const yStep = Math.max(1, Math.round(niceStep(top, 4)));
    const yHi = Math.ceil(top / yStep) * yStep;
    const left = MARGIN.left;
    const right = width - MARGIN.right;
    const slot = cut ? Math.min(40, (right - left) / (counts.length + 2)) : 0;
    const x0 = left + 2 * slot;
    const x1 = right;
    const y0 = height - MARGIN.bottom;
    const y1 = MARGIN.top;
    const e0 = edges[0];
    const e1 = edges[edges.length - 1];
    const sx = (v) => x0 + ((v - e0) / (e1 - e0)) * (x1 - x0);
    const sy = (c) => y0 - (c / yHi) * (y0 - y1);
    ctx.lineWidth = 1;
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    for (let c = 0; c <= yHi; c += yStep) {
      const y = Math.round(sy(c)) + 0.5;
      ctx.strokeStyle = COLORS.grid;
      ctx.beginPath();
      ctx.moveTo(left, y);
      ctx.lineTo(right, y);
      ctx.stroke();
      ctx.fillStyle = COLORS.muted;
      ctx.fillText(String(c), left - 8, y);
    }
    ctx.fillStyle = STAT_COLORS.bar;
    counts.forEach((c, i) => {
      if (c === 0) return;
      const a = sx(edges[i]);
      const b = sx(edges[i + 1]);
      ctx.fillRect(a + 0.5, sy(c), Math.max(1, b - a - 1), y0 - sy(c));
    });
    ctx.textAlign = "center";
    ctx.textBaseline = "top";
    if (cut) {
      const b = row.histogram.below;
      ctx.fillStyle = STAT_COLORS.below;
      if (b > 0) ctx.fillRect(left + 0.25 * slot, sy(b), slot, y0 - sy(b));
      ctx.fillStyle = COLORS.muted;
      ctx.fillText(`< ${fmt(e0)}`, left + 0.75 * slot, y0 + 8);
    }
    const xStep = niceStep(e1 - e0, Math.max(2, Math.floor((x1 - x0) / 70)));
    const decimals = stepDecimals(xStep);
    for (let v = Math.ceil(e0 / xStep - 1e-9) * xStep; v <= e1 + xStep * 1e-9; v += xStep) {
      const x = Math.round(sx(v)) + 0.5;
      ctx.strokeStyle = COLORS.axis;
      ctx.beginPath();
      ctx.moveTo(x, y0);
      ctx.lineTo(x, y0 + 5);
      ctx.stroke();
      ctx.fillStyle = COLORS.muted;
      ctx.fillText((Math.abs(v) < xStep / 1e6 ? 0 : v).toFixed(decimals), x, y0 + 8);
    }
    drawAxes(ctx, {
      left, right, top: y1, bottom: y0, height,
      xTitle: "fitness (m)", yTitle: "individuals", xTitleAt: (x0 + x1) / 2, yTitleX: 13,
    });
    const parts = [
      `${row.population} individuals`,
      `p10 ${signed(row.p10, 3)} · median ${signed(row.p50, 3)} · p90 ${signed(row.p90, 3)} m`,
    ];
    if (row.unstable > 0) parts.push(`${row.unstable} unstable (not shown)`);
    if (cut && row.histogram.below > 0) parts.push(`${row.histogram.below} below ${fmt(e0)} m`);
    parts.push(`bins of ${fmt(stats.bins.width)} m`);
    ui.histogramReadout.textContent = parts.join(" · ");
  }

  drawMeasures() {
    const ui = this.ui;
    const m = MEASURES.find((x) => x.key === ui.measureKind.value) || MEASURES[0];
    const rows = this.measures ? this.measures.measured.map((r) => ({ generation: r.generation, v: r.motion[m.key] })) : [];
    const f = frame(ui.measuresChart, {
      xs: rows.map((r) => r.generation),
      ys: rows.map((r) => r.v).filter((v) => v !== null),
      yLabel: m.unit ? `${m.label} (${m.unit})` : m.label,
      empty: this.measures ? `no ${m.label} to show` : "replaying each generation's best…",
    });
    if (!f) return;
    guide(f, this.shown);
    line(f, rows, (r) => r.v, COLORS.best, 2);
  }

  renderMeasuresTable() {
    const ui = this.ui;
    const data = this.measures;
    if (!data) return;
    const head = el(
      "tr",
      {},
      el("th", { class: "r" }, "gen"),
      el("th", { class: "r" }, "fitness"),
      el("th", { class: "r" }, "length"),
      MEASURES.map((m) => el("th", { class: "r" }, m.label)),
    );
    const rows = data.measured
      .slice()
      .reverse()
      .map((r) =>
        el(
          "tr",
          { "data-generation": r.generation },
          el("td", { class: "r" }, r.generation),
          el("td", { class: "r" }, r.fitness === null ? "unstable" : `${signed(r.fitness, 4)} m`),
          el("td", { class: "r" }, r.length),
          MEASURES.map((m) => {
            const v = r.motion[m.key];
            return el("td", { class: "r" }, v === null ? "–" : `${signed(v, m.digits)}${m.unit}`);
          }),
        ),
      );
    fill(ui.measuresTable, el("thead", {}, head), el("tbody", {}, rows));
    const every = data.every > 1 ? `every ${data.every}th generation and the last` : "every generation";
    ui.measuresMeta.textContent = `${data.measured.length} replays of ${num(data.seconds, 2)} s (${every})`;
  }
}

/** `num(v, digits)`, but "0.00" rather than "-0.00" for a tiny negative value. */
function signed(v, digits) {
  const text = num(v, digits);
  return /^-0(\.0+)?$/.test(text) ? text.slice(1) : text;
}

/** A bin edge or width without float noise (0.25, not 0.25000000000000006). */
function fmt(v) {
  return String(+v.toPrecision(6));
}
