// The fitness chart: best (green), mean (blue) and worst (grey) per generation, on a canvas.

import { COLORS, drawAxes, fitCanvas, niceStep, stepDecimals } from "./common.js";

const MARGIN = { top: 14, right: 18, bottom: 42, left: 64 };

/**
 * A fitness chart on `canvas`. `onPick(generation)` is called when a generation is clicked.
 * Hovering shows a tooltip in `tip` (an absolutely positioned element over the canvas).
 */
export class FitnessChart {
  constructor(canvas, tip, onPick) {
    this.canvas = canvas;
    this.tip = tip;
    this.onPick = onPick;
    this.history = [];
    this.selected = null;
    this.hover = null;
    this.layout = null;
    canvas.addEventListener("mousemove", (e) => this.pointer(e));
    canvas.addEventListener("mouseleave", () => {
      this.hover = null;
      this.draw();
    });
    canvas.addEventListener("click", (e) => {
      const g = this.generationAt(e);
      if (g !== null && this.onPick) this.onPick(g);
    });
    new ResizeObserver(() => this.draw()).observe(canvas);
  }

  /** Sets the history rows (as /api/runs/{id}/history returns them) and redraws. */
  setHistory(history) {
    this.history = history;
    this.draw();
  }

  /** Marks one generation (the one being replayed). */
  select(generation) {
    this.selected = generation;
    this.draw();
  }

  generationAt(event) {
    if (!this.layout || this.history.length === 0) return null;
    const rect = this.canvas.getBoundingClientRect();
    const x = event.clientX - rect.left;
    const { x0, x1, g0, g1 } = this.layout;
    if (x < x0 - 12 || x > x1 + 12) return null;
    const g = Math.round(g0 + ((x - x0) / Math.max(1, x1 - x0)) * (g1 - g0));
    const row = nearest(this.history, g);
    return row ? row.generation : null;
  }

  pointer(event) {
    const g = this.generationAt(event);
    const changed = g !== this.hover;
    this.hover = g;
    this.canvas.style.cursor = g === null ? "default" : "pointer";
    if (changed) this.draw();
  }

  draw() {
    const { ctx, width, height } = fitCanvas(this.canvas);
    ctx.clearRect(0, 0, width, height);
    const rows = this.history;
    const x0 = MARGIN.left;
    const x1 = width - MARGIN.right;
    const y0 = height - MARGIN.bottom;
    const y1 = MARGIN.top;
    ctx.font = "12px system-ui, sans-serif";

    if (rows.length === 0) {
      this.layout = null;
      ctx.fillStyle = COLORS.muted;
      ctx.textAlign = "center";
      ctx.textBaseline = "middle";
      ctx.fillText("no generation recorded yet", width / 2, height / 2);
      this.tip.classList.add("hidden");
      return;
    }

    const g0 = rows[0].generation;
    const g1 = Math.max(rows[rows.length - 1].generation, g0 + 1);
    let lo = Infinity;
    let hi = -Infinity;
    for (const r of rows) {
      lo = Math.min(lo, r.worst, r.mean, r.best);
      hi = Math.max(hi, r.worst, r.mean, r.best);
    }
    if (!(hi > lo)) {
      const pad = Math.abs(hi) > 0 ? Math.abs(hi) * 0.1 : 0.1;
      lo -= pad;
      hi += pad;
    }
    const yStep = niceStep(hi - lo, 5);
    lo = Math.floor(lo / yStep) * yStep;
    hi = Math.ceil(hi / yStep) * yStep;
    const sx = (g) => x0 + ((g - g0) / (g1 - g0)) * (x1 - x0);
    const sy = (v) => y0 - ((v - lo) / (hi - lo)) * (y0 - y1);
    this.layout = { x0, x1, g0, g1 };

    // Grid and y axis labels.
    ctx.lineWidth = 1;
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    const yDecimals = stepDecimals(yStep);
    for (let v = lo; v <= hi + yStep / 2; v += yStep) {
      const y = Math.round(sy(v)) + 0.5;
      ctx.strokeStyle = Math.abs(v) < yStep / 1e6 ? "#d5dbe1" : COLORS.grid;
      ctx.beginPath();
      ctx.moveTo(x0, y);
      ctx.lineTo(x1, y);
      ctx.stroke();
      ctx.fillStyle = COLORS.muted;
      ctx.fillText((Math.abs(v) < yStep / 1e6 ? 0 : v).toFixed(yDecimals), x0 - 8, y);
    }
    // X axis ticks (whole generations).
    const xStep = Math.max(1, Math.round(niceStep(g1 - g0, Math.max(2, Math.floor((x1 - x0) / 70)))));
    ctx.textAlign = "center";
    ctx.textBaseline = "top";
    for (let g = Math.ceil(g0 / xStep) * xStep; g <= g1; g += xStep) {
      const x = Math.round(sx(g)) + 0.5;
      ctx.strokeStyle = COLORS.axis;
      ctx.beginPath();
      ctx.moveTo(x, y0);
      ctx.lineTo(x, y0 + 5);
      ctx.stroke();
      ctx.fillStyle = COLORS.muted;
      ctx.fillText(String(g), x, y0 + 8);
    }
    drawAxes(ctx, { left: x0, right: x1, top: y1, bottom: y0, height, xTitle: "generation", yTitle: "fitness (m)" });

    // Selected generation.
    if (this.selected !== null && this.selected >= g0 && this.selected <= g1) {
      const x = Math.round(sx(this.selected)) + 0.5;
      ctx.strokeStyle = "#f59f00";
      ctx.setLineDash([4, 4]);
      ctx.beginPath();
      ctx.moveTo(x, y1);
      ctx.lineTo(x, y0);
      ctx.stroke();
      ctx.setLineDash([]);
    }

    // Series: worst, mean, then best on top.
    const dots = rows.length <= 80;
    for (const [key, color, widthPx] of [
      ["worst", COLORS.worst, 1.5],
      ["mean", COLORS.mean, 1.75],
      ["best", COLORS.best, 2.5],
    ]) {
      ctx.strokeStyle = color;
      ctx.lineWidth = widthPx;
      ctx.lineJoin = "round";
      ctx.beginPath();
      rows.forEach((r, i) => {
        const x = sx(r.generation);
        const y = sy(r[key]);
        if (i === 0) ctx.moveTo(x, y);
        else ctx.lineTo(x, y);
      });
      ctx.stroke();
      if (dots) {
        ctx.fillStyle = color;
        for (const r of rows) {
          ctx.beginPath();
          ctx.arc(sx(r.generation), sy(r[key]), key === "best" ? 3 : 2.2, 0, Math.PI * 2);
          ctx.fill();
        }
      }
    }

    // Hover: a guide and the values.
    const row = this.hover === null ? null : rows.find((r) => r.generation === this.hover);
    if (row) {
      const x = sx(row.generation);
      ctx.strokeStyle = "rgba(29, 38, 48, 0.25)";
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(Math.round(x) + 0.5, y1);
      ctx.lineTo(Math.round(x) + 0.5, y0);
      ctx.stroke();
      for (const [key, color] of [["worst", COLORS.worst], ["mean", COLORS.mean], ["best", COLORS.best]]) {
        ctx.fillStyle = "#fff";
        ctx.strokeStyle = color;
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.arc(x, sy(row[key]), 4.5, 0, Math.PI * 2);
        ctx.fill();
        ctx.stroke();
      }
      this.showTip(row, x, sy(row.best));
    } else {
      this.tip.classList.add("hidden");
    }
  }

  showTip(row, x, y) {
    const line = (color, label, value) => {
      const div = document.createElement("div");
      const key = document.createElement("span");
      key.className = "k";
      key.style.background = color;
      div.append(key, `${label} ${value.toFixed(4)} m`);
      return div;
    };
    const head = document.createElement("b");
    head.textContent = `generation ${row.generation}`;
    this.tip.replaceChildren(
      head,
      line(COLORS.best, "best", row.best),
      line(COLORS.mean, "mean", row.mean),
      line(COLORS.worst, "worst", row.worst),
    );
    this.tip.classList.remove("hidden");
    const width = this.canvas.getBoundingClientRect().width;
    this.tip.style.left = `${Math.min(Math.max(x, 80), width - 80)}px`;
    this.tip.style.top = `${Math.max(y, 70)}px`;
  }
}

function nearest(rows, g) {
  let best = null;
  for (const r of rows) {
    if (best === null || Math.abs(r.generation - g) < Math.abs(best.generation - g)) best = r;
  }
  return best;
}
