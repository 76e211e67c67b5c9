//! Statistics charts of a run, as SVG or PNG: lines and shaded bands over generations (fitness
//! percentiles, program length), a histogram of one generation, and small multiples stacked
//! over one generation axis (the motion measures of each generation's best).
//!
//! They share the fitness chart's look ([`crate::chart_svg`]): a title, a legend above the plot,
//! grid lines at round ticks (1, 2 or 5 × 10ⁿ), the x axis "generation" (or the fitness, for a
//! histogram). A band is its colour mixed four fifths of the way to white, drawn under the
//! lines. Charts draw whatever they are given: a missing value leaves a gap in a line, and a
//! chart with nothing to show says so in its `note` instead of failing.

use crate::canvas::{Anchor, Canvas, Point, Stroke};
use crate::chart::{nice_step, tick_label};
use crate::error::RenderError;
use crate::font;
use crate::options::check_size;
use crate::raster::Raster;
use crate::style::{self, Rgb, Sizes};
use crate::svg::Svg;

/// A line over generations: `(generation, value)` points; a non-finite value leaves a gap.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// The SVG class and legend word, e.g. `median`.
    pub label: String,
    /// Its colour.
    pub color: Rgb,
    /// `(generation, value)` in generation order.
    pub points: Vec<(u32, f64)>,
}

/// A shaded band over generations between a low and a high value (e.g. the 10th and 90th
/// percentiles); a generation with a non-finite bound leaves a gap.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// The SVG class and legend word, e.g. `10-90%`.
    pub label: String,
    /// Its colour (drawn mixed with white).
    pub color: Rgb,
    /// `(generation, low, high)` in generation order.
    pub points: Vec<(u32, f64, f64)>,
}

/// A chart of bands and lines over generations.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LineChart {
    /// The title, e.g. `run 3: inchworm (walk)`.
    pub title: String,
    /// The y axis label, with its unit, e.g. `fitness (m)`.
    pub y_label: String,
    /// Bands, drawn first, in order.
    pub bands: Vec<Band>,
    /// Lines, drawn over the bands in order (the last on top).
    pub lines: Vec<Line>,
    /// A remark drawn under the plot (e.g. that an older sinew recorded no distribution).
    pub note: Option<String>,
}

/// A histogram of one generation's fitness on the run's bins.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HistogramChart {
    /// The title, e.g. `run 3: inchworm (walk), generation 12`.
    pub title: String,
    /// The x axis label, with its unit, e.g. `fitness (m)`.
    pub x_label: String,
    /// The bin edges, ascending (one more than `counts`).
    pub edges: Vec<f64>,
    /// Individuals per bin.
    pub counts: Vec<u32>,
    /// Individuals below the first edge, drawn as a bar of their own left of the axis when
    /// `Some` (the run's bins cut off far-out low values); `None`: no such bar.
    pub below: Option<u32>,
    /// The lowest top of the count axis, individuals: 0 scales the axis to this generation's
    /// tallest bar; the largest count of any generation keeps the scale while scrubbing.
    pub y_max: u32,
    /// A remark drawn under the plot (e.g. how many individuals were unstable).
    pub note: Option<String>,
}

/// Several line charts stacked over one generation axis, each with its own y axis.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PanelsChart {
    /// The title.
    pub title: String,
    /// The panels, top to bottom; each one's `title` is drawn as its heading.
    pub panels: Vec<LineChart>,
    /// A remark drawn under the last panel.
    pub note: Option<String>,
}

/// One of the statistics charts.
#[derive(Clone, Debug, PartialEq)]
pub enum StatsChart {
    /// Bands and lines over generations.
    Lines(LineChart),
    /// A histogram of one generation.
    Histogram(HistogramChart),
    /// Small multiples over generations.
    Panels(PanelsChart),
}

/// The chart as an SVG document of `size = (width, height)` pixels, each `16..=4096`.
///
/// # Errors
/// [`RenderError::InvalidSize`] for a size out of range.
pub fn stats_chart_svg(chart: &StatsChart, size: (u32, u32)) -> Result<String, RenderError> {
    check_size(size.0, size.1)?;
    let mut svg = Svg::new(size.0, size.1, style::CHART_BACKGROUND);
    draw(&mut svg, chart);
    Ok(svg.finish())
}

/// The chart as a PNG of `size = (width, height)` pixels, each `16..=4096`.
///
/// # Errors
/// [`RenderError::InvalidSize`] for a size out of range; [`RenderError::Encode`] if PNG
/// encoding fails.
pub fn stats_chart_png(chart: &StatsChart, size: (u32, u32)) -> Result<Vec<u8>, RenderError> {
    check_size(size.0, size.1)?;
    let mut raster = Raster::new(size.0, size.1, style::CHART_BACKGROUND)?;
    draw(&mut raster, chart);
    crate::encode_png(&mut raster)
}

/// The colour a band is filled with: `color` four fifths of the way to white.
#[must_use]
pub fn band_fill(color: Rgb) -> Rgb {
    color.mix(Rgb(0xff, 0xff, 0xff), 0.8)
}

/// Sizes shared by every part of a chart.
#[derive(Clone, Copy)]
struct Metrics {
    w: f64,
    h: f64,
    /// Text scale.
    t: u32,
    /// One font pixel, pixels.
    s: f64,
    /// Line width unit.
    u: f64,
    line_h: f64,
    pad: f64,
}

impl Metrics {
    fn of(canvas: &dyn Canvas) -> Self {
        let (w, h) = (f64::from(canvas.width()), f64::from(canvas.height()));
        let sizes = Sizes::for_picture(canvas.width(), canvas.height());
        let s = f64::from(sizes.text);
        Self {
            w,
            h,
            t: sizes.text,
            s,
            u: sizes.bone / 3.2,
            line_h: f64::from(font::LINE_HEIGHT) * s,
            pad: 10.0 * s,
        }
    }

    fn cap(&self) -> f64 {
        f64::from(font::CAP_HEIGHT) * self.s
    }
}

/// A plot area and the data range it shows.
#[derive(Clone, Copy, Debug)]
struct Frame {
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
    x: (f64, f64),
    y: (f64, f64),
}

impl Frame {
    fn px(&self, x: f64, y: f64) -> Point {
        let (x0, x1) = self.x;
        let (y0, y1) = self.y;
        (
            self.left + (x - x0) / (x1 - x0) * (self.right - self.left),
            self.bottom - (y - y0) / (y1 - y0) * (self.bottom - self.top),
        )
    }
}

/// A value range rounded out to whole ticks of about `target` steps: `(lo, hi, step)`.
fn round_range(values: impl Iterator<Item = f64>, target: f64) -> (f64, f64, f64) {
    let (mut lo, mut hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (0.0, 1.0);
    }
    if hi - lo < 1e-9 {
        let pad = (lo.abs() * 0.1).max(0.01);
        lo -= pad;
        hi += pad;
    }
    let step = nice_step(hi - lo, target);
    let lo = (lo / step).floor() * step;
    let hi = (hi / step).ceil() * step;
    (lo, hi.max(lo + step), step)
}

/// The generation range of a chart and its whole-number tick step.
fn generation_range(generations: impl Iterator<Item = u32>) -> (f64, f64, f64) {
    let (first, last) = generations.fold((u32::MAX, 0), |(a, b), g| (a.min(g), b.max(g)));
    let (first, last) = if first > last { (0, 1) } else { (first, last) };
    let (lo, hi) = (f64::from(first), f64::from(last.max(first + 1)));
    let step = nice_step(hi - lo, 8.0).max(1.0).round();
    (lo, hi, step)
}

/// Ticks from `lo` to `hi` by `step` (at most 100).
fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let n = ((hi - lo) / step).round();
    let n = if n.is_finite() {
        n.clamp(0.0, 100.0)
    } else {
        0.0
    };
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    (0..=n as usize).map(|i| lo + i as f64 * step).collect()
}

/// The title, larger when it fits; returns the height it took.
fn title(canvas: &mut dyn Canvas, m: &Metrics, text: &str) -> f64 {
    let scale = if f64::from(font::text_width(text, m.t + 1)) <= m.w - 2.0 * m.pad {
        m.t + 1
    } else {
        m.t
    };
    canvas.text(
        "title",
        (m.w / 2.0, m.pad),
        text,
        scale,
        style::INK,
        Anchor::Middle,
    );
    f64::from(font::LINE_HEIGHT * scale)
}

/// What a legend entry looks like.
#[derive(Clone, Copy)]
enum Swatch {
    Line,
    Band,
    Bar,
}

/// A legend, right-aligned at `(right, y)`, read left to right in the order given.
fn legend(canvas: &mut dyn Canvas, m: &Metrics, right: f64, y: f64, items: &[(&str, Rgb, Swatch)]) {
    let swatch = 18.0 * m.s;
    let mut x = right;
    let mid = y + m.cap() / 2.0;
    for (label, color, kind) in items.iter().rev() {
        let tw = f64::from(font::text_width(label, m.t));
        x -= tw;
        canvas.text("legend", (x, y), label, m.t, style::INK, Anchor::Start);
        x -= 4.0 * m.s + swatch;
        let class = format!("legend {}", class_of(label));
        match kind {
            Swatch::Line => canvas.line(
                &class,
                (x, mid),
                (x + swatch, mid),
                &Stroke::solid(*color, 2.2 * m.u),
            ),
            Swatch::Band => canvas.rect(
                &class,
                (x, mid - 4.0 * m.s),
                (swatch, 8.0 * m.s),
                band_fill(*color),
                1.0,
            ),
            Swatch::Bar => canvas.rect(
                &class,
                (x, mid - 4.0 * m.s),
                (swatch, 8.0 * m.s),
                *color,
                1.0,
            ),
        }
        x -= 12.0 * m.s;
    }
}

/// A label turned into an SVG class: letters and digits, other characters as `-`.
fn class_of(label: &str) -> String {
    let class: String = label
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    class.trim_matches('-').to_owned()
}

/// Grid lines and labels of the y ticks, the left and bottom axes.
fn y_axis(canvas: &mut dyn Canvas, m: &Metrics, f: &Frame, y_ticks: &[f64], step: f64) {
    let grid = Stroke::solid(style::CHART_GRID, m.u.max(1.0));
    for v in y_ticks {
        let y = f.px(f.x.0, *v).1;
        canvas.line("grid", (f.left, y), (f.right, y), &grid);
        canvas.text(
            "tick",
            (f.left - 5.0 * m.s, y - m.cap() / 2.0),
            &tick_label(*v, step),
            m.t,
            style::INK_LIGHT,
            Anchor::End,
        );
    }
    let axis = Stroke::solid(style::CHART_AXIS, m.u.max(1.0));
    canvas.line("axis", (f.left, f.top), (f.left, f.bottom), &axis);
    canvas.line("axis", (f.left, f.bottom), (f.right, f.bottom), &axis);
}

/// x ticks below the plot, labelled when `labels`; `whole`: integer labels.
fn x_ticks(canvas: &mut dyn Canvas, m: &Metrics, f: &Frame, step: f64, labels: bool, whole: bool) {
    let axis = Stroke::solid(style::CHART_AXIS, m.u.max(1.0));
    let (lo, hi) = f.x;
    let mut v = (lo / step).ceil() * step;
    let mut n = 0;
    while v <= hi + step * 1e-9 && n <= 100 {
        let x = f.px(v, f.y.0).0;
        canvas.line("tick", (x, f.bottom), (x, f.bottom + 4.0 * m.s), &axis);
        if labels {
            canvas.text(
                "tick",
                (x, f.bottom + 6.0 * m.s),
                &tick_label(v, if whole { 1.0 } else { step }),
                m.t,
                style::INK_LIGHT,
                Anchor::Middle,
            );
        }
        v += step;
        n += 1;
    }
}

/// Points of `(x, value)` split where a value is not finite.
fn segments(points: impl Iterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (x, v) in points {
        if v.is_finite() {
            if let Some(last) = out.last_mut() {
                last.push((x, v));
            }
        } else if out.last().is_some_and(|l| !l.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

/// The bands and lines of `chart` in frame `f`.
fn plot_lines(canvas: &mut dyn Canvas, m: &Metrics, f: &Frame, chart: &LineChart) {
    for band in &chart.bands {
        let class = class_of(&band.label);
        let fill = band_fill(band.color);
        let mut run: Vec<(u32, f64, f64)> = Vec::new();
        let gap = (0, f64::NAN, f64::NAN);
        for &(g, lo, hi) in band.points.iter().chain(std::iter::once(&gap)) {
            if lo.is_finite() && hi.is_finite() {
                run.push((g, lo, hi));
                continue;
            }
            match run.as_slice() {
                [] => {}
                [(g, lo, hi)] => {
                    // One generation: a short vertical bar.
                    let (x, y_hi) = f.px(f64::from(*g), *hi);
                    let y_lo = f.px(f64::from(*g), *lo).1;
                    canvas.rect(
                        &class,
                        (x - 2.0 * m.u, y_hi),
                        (4.0 * m.u, y_lo - y_hi),
                        fill,
                        1.0,
                    );
                }
                part => {
                    // Along the highs, back along the lows.
                    let mut poly: Vec<Point> = part
                        .iter()
                        .map(|&(g, _, hi)| f.px(f64::from(g), hi))
                        .collect();
                    poly.extend(part.iter().rev().map(|&(g, lo, _)| f.px(f64::from(g), lo)));
                    canvas.polygon(&class, &poly, fill);
                }
            }
            run.clear();
        }
    }
    let dots = chart
        .lines
        .iter()
        .map(|l| l.points.len())
        .max()
        .unwrap_or(0)
        <= 40;
    for line in &chart.lines {
        let class = class_of(&line.label);
        let stroke = Stroke::solid(line.color, 2.2 * m.u);
        for run in segments(line.points.iter().map(|&(g, v)| (f64::from(g), v))) {
            let points: Vec<Point> = run.iter().map(|&(x, v)| f.px(x, v)).collect();
            canvas.polyline(&class, &points, &stroke);
            if dots {
                for p in &points {
                    canvas.circle(
                        &format!("{class} dot"),
                        *p,
                        2.6 * m.u,
                        Some(line.color),
                        None,
                    );
                }
            }
        }
    }
}

/// A note under the plot, or in its middle when the plot is empty.
fn note(canvas: &mut dyn Canvas, m: &Metrics, at: Point, text: &str) {
    // Long notes are cut to the picture's width; the start says what matters.
    let most = ((m.w - 2.0 * m.pad) / (f64::from(font::ADVANCE) * m.s)).floor();
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let most = most.max(4.0) as usize;
    let shown: String = if text.chars().count() > most {
        let mut s: String = text.chars().take(most - 3).collect();
        s.push_str("...");
        s
    } else {
        text.to_owned()
    };
    canvas.text("note", at, &shown, m.t, style::INK_LIGHT, Anchor::Middle);
}

fn draw(canvas: &mut dyn Canvas, chart: &StatsChart) {
    match chart {
        StatsChart::Lines(c) => draw_lines(canvas, c),
        StatsChart::Histogram(c) => draw_histogram(canvas, c),
        StatsChart::Panels(c) => draw_panels(canvas, c),
    }
}

/// The legend of a chart: its bands, then its lines best first, leaving out those with no
/// value to draw.
fn legend_items(chart: &LineChart) -> Vec<(&str, Rgb, Swatch)> {
    let mut items: Vec<(&str, Rgb, Swatch)> = chart
        .bands
        .iter()
        .filter(|b| b.points.iter().any(|p| p.1.is_finite() && p.2.is_finite()))
        .map(|b| (b.label.as_str(), b.color, Swatch::Band))
        .collect();
    // Lines are drawn worst first; the legend reads best first.
    items.extend(
        chart
            .lines
            .iter()
            .rev()
            .filter(|l| l.points.iter().any(|p| p.1.is_finite()))
            .map(|l| (l.label.as_str(), l.color, Swatch::Line)),
    );
    items
}

fn y_values(chart: &LineChart) -> impl Iterator<Item = f64> + '_ {
    chart
        .bands
        .iter()
        .flat_map(|b| b.points.iter().flat_map(|p| [p.1, p.2]))
        .chain(
            chart
                .lines
                .iter()
                .flat_map(|l| l.points.iter().map(|p| p.1)),
        )
}

fn generations(chart: &LineChart) -> impl Iterator<Item = u32> + '_ {
    chart
        .bands
        .iter()
        .flat_map(|b| b.points.iter().map(|p| p.0))
        .chain(
            chart
                .lines
                .iter()
                .flat_map(|l| l.points.iter().map(|p| p.0)),
        )
}

fn draw_lines(canvas: &mut dyn Canvas, chart: &LineChart) {
    let m = Metrics::of(canvas);
    let title_h = title(canvas, &m, &chart.title);
    let (y_lo, y_hi, y_step) = round_range(y_values(chart), 5.0);
    let (x_lo, x_hi, x_step) = generation_range(generations(chart));
    let y_ticks = ticks(y_lo, y_hi, y_step);
    let label_w = y_ticks
        .iter()
        .map(|v| font::text_width(&tick_label(*v, y_step), m.t))
        .max()
        .unwrap_or(0);
    let note_h = if chart.note.is_some() { m.line_h } else { 0.0 };
    let f = Frame {
        left: m.pad + f64::from(label_w) + 6.0 * m.s,
        right: m.w - m.pad - 4.0 * m.s,
        top: m.pad + title_h + m.line_h + 12.0 * m.s,
        bottom: m.h - m.pad - 2.0 * m.line_h - 2.0 * m.s - note_h,
        x: (x_lo, x_hi),
        y: (y_lo, y_hi),
    };
    let f = Frame {
        bottom: f.bottom.max(f.top + 1.0),
        right: f.right.max(f.left + 1.0),
        ..f
    };
    let ly = f.top - m.line_h - 4.0 * m.s;
    legend(canvas, &m, f.right, ly, &legend_items(chart));
    canvas.text(
        "axis-label",
        (m.pad, ly),
        &chart.y_label,
        m.t,
        style::INK_LIGHT,
        Anchor::Start,
    );
    // Bands under the grid would hide it: grid first, then bands and lines, then the axes.
    y_axis(canvas, &m, &f, &y_ticks, y_step);
    plot_lines(canvas, &m, &f, chart);
    let axis = Stroke::solid(style::CHART_AXIS, m.u.max(1.0));
    canvas.line("axis", (f.left, f.bottom), (f.right, f.bottom), &axis);
    x_ticks(canvas, &m, &f, x_step, true, true);
    canvas.text(
        "axis-label",
        ((f.left + f.right) / 2.0, f.bottom + 6.0 * m.s + m.line_h),
        "generation",
        m.t,
        style::INK_LIGHT,
        Anchor::Middle,
    );
    if chart.lines.iter().all(|l| l.points.is_empty()) && chart.bands.is_empty() {
        note(
            canvas,
            &m,
            ((f.left + f.right) / 2.0, (f.top + f.bottom) / 2.0),
            "no generations recorded yet",
        );
    }
    if let Some(text) = &chart.note {
        note(
            canvas,
            &m,
            (m.w / 2.0, m.h - m.pad - m.line_h + 2.0 * m.s),
            text,
        );
    }
}

fn draw_histogram(canvas: &mut dyn Canvas, chart: &HistogramChart) {
    let m = Metrics::of(canvas);
    let title_h = title(canvas, &m, &chart.title);
    let bins = chart.counts.len().min(chart.edges.len().saturating_sub(1));
    let tallest = chart
        .counts
        .iter()
        .copied()
        .chain(chart.below)
        .max()
        .unwrap_or(0)
        .max(chart.y_max)
        .max(1);
    let y_step = nice_step(f64::from(tallest), 5.0).max(1.0).round();
    let y_hi = (f64::from(tallest) / y_step).ceil() * y_step;
    let y_ticks = ticks(0.0, y_hi, y_step);
    let label_w = y_ticks
        .iter()
        .map(|v| font::text_width(&tick_label(*v, 1.0), m.t))
        .max()
        .unwrap_or(0);
    let (x_lo, x_hi) = match (chart.edges.first(), chart.edges.get(bins)) {
        (Some(&a), Some(&b)) if bins > 0 && b > a && (b - a).is_finite() => (a, b),
        _ => (0.0, 1.0),
    };
    let note_h = if chart.note.is_some() { m.line_h } else { 0.0 };
    let left = m.pad + f64::from(label_w) + 6.0 * m.s;
    let right = m.w - m.pad - 4.0 * m.s;
    // The bar of values below the first edge sits left of the axis, one bin wide and apart.
    let slot = if chart.below.is_some() && bins > 0 {
        ((right - left) / (bins as f64 + 2.0)).min(60.0 * m.s)
    } else {
        0.0
    };
    let f = Frame {
        left: left + 1.5 * slot,
        right: right.max(left + 1.5 * slot + 1.0),
        top: m.pad + title_h + m.line_h + 12.0 * m.s,
        bottom: (m.h - m.pad - 2.0 * m.line_h - 2.0 * m.s - note_h)
            .max(m.pad + title_h + m.line_h + 13.0 * m.s),
        x: (x_lo, x_hi),
        y: (0.0, y_hi),
    };
    let ly = f.top - m.line_h - 4.0 * m.s;
    if chart.below.is_some() {
        let items = [
            ("in the bins", style::CHART_BAR, Swatch::Bar),
            ("below the bins", style::CHART_BELOW, Swatch::Bar),
        ];
        legend(canvas, &m, f.right, ly, &items);
    }
    canvas.text(
        "axis-label",
        (m.pad, ly),
        "individuals",
        m.t,
        style::INK_LIGHT,
        Anchor::Start,
    );
    let y_frame = Frame { left, ..f };
    y_axis(canvas, &m, &y_frame, &y_ticks, 1.0);
    let gap = (0.5 * m.u).max(0.5);
    for i in 0..bins {
        let (x0, y) = f.px(chart.edges[i], f64::from(chart.counts[i]));
        let x1 = f.px(chart.edges[i + 1], 0.0).0;
        if chart.counts[i] > 0 {
            canvas.rect(
                "bar",
                (x0 + gap, y),
                ((x1 - x0 - 2.0 * gap).max(1.0), f.bottom - y),
                style::CHART_BAR,
                1.0,
            );
        }
    }
    if let Some(below) = chart.below {
        let y = f.px(x_lo, f64::from(below)).1;
        let x = left + 0.25 * slot;
        if below > 0 {
            canvas.rect(
                "bar below",
                (x, y),
                (slot, f.bottom - y),
                style::CHART_BELOW,
                1.0,
            );
        }
        canvas.text(
            "tick",
            (x + slot / 2.0, f.bottom + 6.0 * m.s),
            "less",
            m.t,
            style::INK_LIGHT,
            Anchor::Middle,
        );
    }
    let x_step = nice_step(
        x_hi - x_lo,
        ((f.right - f.left) / (70.0 * m.s)).clamp(2.0, 8.0),
    );
    x_ticks(canvas, &m, &f, x_step, true, false);
    canvas.text(
        "axis-label",
        ((f.left + f.right) / 2.0, f.bottom + 6.0 * m.s + m.line_h),
        &chart.x_label,
        m.t,
        style::INK_LIGHT,
        Anchor::Middle,
    );
    if bins == 0 {
        note(
            canvas,
            &m,
            ((f.left + f.right) / 2.0, (f.top + f.bottom) / 2.0),
            "no fitness distribution to show",
        );
    }
    if let Some(text) = &chart.note {
        note(
            canvas,
            &m,
            (m.w / 2.0, m.h - m.pad - m.line_h + 2.0 * m.s),
            text,
        );
    }
}

fn draw_panels(canvas: &mut dyn Canvas, chart: &PanelsChart) {
    let m = Metrics::of(canvas);
    let title_h = title(canvas, &m, &chart.title);
    let (x_lo, x_hi, x_step) = generation_range(chart.panels.iter().flat_map(generations));
    let n = chart.panels.len().max(1);
    let note_h = if chart.note.is_some() { m.line_h } else { 0.0 };
    let top = m.pad + title_h + 6.0 * m.s;
    let bottom = m.h - m.pad - 2.0 * m.line_h - 2.0 * m.s - note_h;
    #[allow(clippy::cast_precision_loss)]
    let panel_h = ((bottom - top) / n as f64).max(1.0);
    // One left margin for all, so the plots line up.
    let ranges: Vec<(f64, f64, f64)> = chart
        .panels
        .iter()
        .map(|p| round_range(y_values(p), 2.0))
        .collect();
    let label_w = ranges
        .iter()
        .flat_map(|&(lo, hi, step)| {
            ticks(lo, hi, step)
                .into_iter()
                .map(move |v| font::text_width(&tick_label(v, step), m.t))
        })
        .max()
        .unwrap_or(0);
    let left = m.pad + f64::from(label_w) + 6.0 * m.s;
    let right = (m.w - m.pad - 4.0 * m.s).max(left + 1.0);
    let mut last_frame = None;
    for (i, (panel, &(y_lo, y_hi, y_step))) in chart.panels.iter().zip(&ranges).enumerate() {
        #[allow(clippy::cast_precision_loss)]
        let panel_top = top + i as f64 * panel_h;
        let f = Frame {
            left,
            right,
            top: panel_top + m.line_h + 2.0 * m.s,
            bottom: (panel_top + panel_h - 6.0 * m.s).max(panel_top + m.line_h + 3.0 * m.s),
            x: (x_lo, x_hi),
            y: (y_lo, y_hi),
        };
        canvas.begin_group(&format!("panel {}", class_of(&panel.title)), 1.0);
        canvas.text(
            "panel-title",
            (left, panel_top),
            &panel.title,
            m.t,
            style::INK,
            Anchor::Start,
        );
        if !panel.y_label.is_empty() {
            canvas.text(
                "axis-label",
                (right, panel_top),
                &panel.y_label,
                m.t,
                style::INK_LIGHT,
                Anchor::End,
            );
        }
        y_axis(canvas, &m, &f, &ticks(y_lo, y_hi, y_step), y_step);
        plot_lines(canvas, &m, &f, panel);
        x_ticks(canvas, &m, &f, x_step, i + 1 == chart.panels.len(), true);
        if panel
            .lines
            .iter()
            .all(|l| l.points.iter().all(|p| !p.1.is_finite()))
        {
            note(
                canvas,
                &m,
                (
                    (f.left + f.right) / 2.0,
                    (f.top + f.bottom) / 2.0 - m.cap() / 2.0,
                ),
                panel.note.as_deref().unwrap_or("no values"),
            );
        }
        canvas.end_group();
        last_frame = Some(f);
    }
    let f = last_frame.unwrap_or(Frame {
        left,
        right,
        top,
        bottom,
        x: (x_lo, x_hi),
        y: (0.0, 1.0),
    });
    canvas.text(
        "axis-label",
        ((f.left + f.right) / 2.0, f.bottom + 6.0 * m.s + m.line_h),
        "generation",
        m.t,
        style::INK_LIGHT,
        Anchor::Middle,
    );
    if chart.panels.is_empty() {
        note(
            canvas,
            &m,
            (m.w / 2.0, (top + bottom) / 2.0),
            "no generations recorded yet",
        );
    }
    if let Some(text) = &chart.note {
        note(
            canvas,
            &m,
            (m.w / 2.0, m.h - m.pad - m.line_h + 2.0 * m.s),
            text,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_split_at_missing_values() {
        let runs = segments(
            [
                (0.0, 1.0),
                (1.0, f64::NAN),
                (2.0, 2.0),
                (3.0, 3.0),
                (4.0, f64::INFINITY),
            ]
            .into_iter(),
        );
        assert_eq!(runs, vec![vec![(0.0, 1.0)], vec![(2.0, 2.0), (3.0, 3.0)]]);
        assert!(segments([(0.0, f64::NAN)].into_iter()).is_empty());
    }

    #[test]
    fn classes_are_plain_words() {
        assert_eq!(class_of("10-90%"), "10-90");
        assert_eq!(class_of("min-max"), "min-max");
        assert_eq!(class_of("max tilt (deg)"), "max-tilt--deg");
    }

    #[test]
    fn band_fills_are_light() {
        let Rgb(r, g, b) = band_fill(Rgb(0, 0, 0));
        assert_eq!((r, g, b), (204, 204, 204));
    }
}
