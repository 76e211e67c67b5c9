//! Fitness charts: best, mean and worst fitness per generation, as SVG or PNG.
//!
//! The look is deliberately plain so a browser can draw the same chart: a title, a legend, three
//! lines (best [`CHART_BEST`](crate::CHART_BEST) green, mean [`CHART_MEAN`](crate::CHART_MEAN)
//! blue, worst [`CHART_WORST`](crate::CHART_WORST) grey) with a dot per generation when there are
//! at most 40, horizontal grid lines at the fitness ticks, the x axis "generation" with whole
//! ticks, the y axis "fitness (m)". Ticks are round numbers (1, 2 or 5 × 10ⁿ), about six per axis.

use crate::canvas::{Anchor, Canvas, Point, Stroke};
use crate::error::RenderError;
use crate::font;
use crate::options::check_size;
use crate::raster::Raster;
use crate::style::{self, Rgb, Sizes};
use crate::svg::Svg;

/// Width of [`chart_svg`]'s picture, pixels (it scales freely: it has a `viewBox`).
pub const CHART_WIDTH: u32 = 640;
/// Height of [`chart_svg`]'s picture, pixels.
pub const CHART_HEIGHT: u32 = 360;
/// Most generations drawn with a dot each.
const MAX_DOTS: usize = 40;

/// What a chart shows: a title and one `(generation, best, mean, worst)` row per generation,
/// fitness in metres. Rows with a non-finite value are skipped for that line.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChartData {
    /// The chart's title, e.g. `run 3: inchworm (walk)`.
    pub title: String,
    /// `(generation, best, mean, worst)` per generation, in generation order; fitness in m.
    pub points: Vec<(u32, f64, f64, f64)>,
}

impl ChartData {
    /// A chart of `points` titled `title`.
    #[must_use]
    pub fn new(title: impl Into<String>, points: Vec<(u32, f64, f64, f64)>) -> Self {
        Self {
            title: title.into(),
            points,
        }
    }
}

/// The chart as an SVG document of 640 × 360 pixels (it has a `viewBox`, so it scales).
#[must_use]
pub fn chart_svg(data: &ChartData) -> String {
    let mut svg = Svg::new(CHART_WIDTH, CHART_HEIGHT, style::CHART_BACKGROUND);
    chart(&mut svg, data);
    svg.finish()
}

/// The chart as an SVG document of `size = (width, height)` pixels, each `16..=4096`.
///
/// # Errors
/// [`RenderError::InvalidSize`] for a size out of range.
pub fn chart_svg_sized(data: &ChartData, size: (u32, u32)) -> Result<String, RenderError> {
    check_size(size.0, size.1)?;
    let mut svg = Svg::new(size.0, size.1, style::CHART_BACKGROUND);
    chart(&mut svg, data);
    Ok(svg.finish())
}

/// The chart as a PNG of `size = (width, height)` pixels, each `16..=4096`.
///
/// # Errors
/// [`RenderError::InvalidSize`] for a size out of range; [`RenderError::Encode`] if PNG encoding
/// fails.
pub fn chart_png(data: &ChartData, size: (u32, u32)) -> Result<Vec<u8>, RenderError> {
    check_size(size.0, size.1)?;
    let mut raster = Raster::new(size.0, size.1, style::CHART_BACKGROUND)?;
    chart(&mut raster, data);
    crate::encode_png(&mut raster)
}

/// A round tick step for `range` with about `target` ticks: 1, 2 or 5 × 10ⁿ (`range > 0`).
#[must_use]
pub fn nice_step(range: f64, target: f64) -> f64 {
    if !(range.is_finite() && range > 0.0) {
        return 1.0;
    }
    let raw = range / target.max(1.0);
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let m = if norm <= 1.0 {
        1.0
    } else if norm <= 2.0 {
        2.0
    } else if norm <= 5.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

/// A tick label with as many decimals as `step` needs.
#[must_use]
pub fn tick_label(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        ((-step.log10()).ceil() as usize).min(6)
    };
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s.trim_start_matches(['-', '0', '.']).is_empty() {
        s[1..].to_owned()
    } else {
        s
    }
}

/// The fitness range and tick step: rounded out to whole ticks.
fn y_range(data: &ChartData) -> (f64, f64, f64) {
    let values = data
        .points
        .iter()
        .flat_map(|p| [p.1, p.2, p.3])
        .filter(|v| v.is_finite());
    let (mut lo, mut hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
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
    let step = nice_step(hi - lo, 5.0);
    let lo = (lo / step).floor() * step;
    let hi = (hi / step).ceil() * step;
    (lo, hi.max(lo + step), step)
}

fn x_range(data: &ChartData) -> (f64, f64, f64) {
    let first = data.points.iter().map(|p| p.0).min().unwrap_or(0);
    let last = data.points.iter().map(|p| p.0).max().unwrap_or(1);
    let (lo, hi) = (f64::from(first), f64::from(last.max(first + 1)));
    let step = nice_step(hi - lo, 8.0).max(1.0).round();
    (lo, hi, step)
}

/// The three series: class, label and colour, with the value each takes from a row.
type Series = (
    &'static str,
    &'static str,
    Rgb,
    fn(&(u32, f64, f64, f64)) -> f64,
);

const SERIES: [Series; 3] = [
    ("worst", "worst", style::CHART_WORST, |p| p.3),
    ("mean", "mean", style::CHART_MEAN, |p| p.2),
    ("best", "best", style::CHART_BEST, |p| p.1),
];

fn chart(canvas: &mut dyn Canvas, data: &ChartData) {
    let (w, h) = (f64::from(canvas.width()), f64::from(canvas.height()));
    let sizes = Sizes::for_picture(canvas.width(), canvas.height());
    let t = sizes.text;
    let s = f64::from(t);
    let u = sizes.bone / 3.2;
    let line_h = f64::from(font::LINE_HEIGHT) * s;
    let pad = 10.0 * s;

    // Title, larger when it fits.
    let title_scale = if f64::from(font::text_width(&data.title, t + 1)) <= w - 2.0 * pad {
        t + 1
    } else {
        t
    };
    canvas.text(
        "title",
        (w / 2.0, pad),
        &data.title,
        title_scale,
        style::INK,
        Anchor::Middle,
    );
    let title_h = f64::from(font::LINE_HEIGHT * title_scale);

    let (y_lo, y_hi, y_step) = y_range(data);
    let (x_lo, x_hi, x_step) = x_range(data);
    let y_ticks: Vec<f64> = {
        let n = ((y_hi - y_lo) / y_step).round() as i64;
        (0..=n.clamp(0, 100))
            .map(|i| y_lo + i as f64 * y_step)
            .collect()
    };
    let label_w = y_ticks
        .iter()
        .map(|v| font::text_width(&tick_label(*v, y_step), t))
        .max()
        .unwrap_or(0);
    let left = pad + f64::from(label_w) + 6.0 * s;
    let right = w - pad - 4.0 * s;
    let top = pad + title_h + line_h + 12.0 * s;
    let bottom = h - pad - 2.0 * line_h - 2.0 * s;
    let (pw, ph) = ((right - left).max(1.0), (bottom - top).max(1.0));
    let px = |g: f64, v: f64| -> Point {
        (
            left + (g - x_lo) / (x_hi - x_lo) * pw,
            bottom - (v - y_lo) / (y_hi - y_lo) * ph,
        )
    };

    // Legend: three short lines with words, right-aligned above the plot.
    let swatch = 18.0 * s;
    let mut lx = right;
    let ly = top - line_h - 4.0 * s;
    // Right to left: worst, mean, best, so it reads best, mean, worst.
    for (class, label, color, _) in &SERIES {
        let tw = f64::from(font::text_width(label, t));
        lx -= tw;
        canvas.text("legend", (lx, ly), label, t, style::INK, Anchor::Start);
        lx -= 4.0 * s + swatch;
        let mid = ly + f64::from(font::CAP_HEIGHT) * s / 2.0;
        canvas.line(
            &format!("legend {class}"),
            (lx, mid),
            (lx + swatch, mid),
            &Stroke::solid(*color, 2.2 * u),
        );
        lx -= 12.0 * s;
    }
    canvas.text(
        "axis-label",
        (pad, ly),
        "fitness (m)",
        t,
        style::INK_LIGHT,
        Anchor::Start,
    );

    // Grid and y ticks.
    let grid = Stroke::solid(style::CHART_GRID, u.max(1.0));
    for v in &y_ticks {
        let y = px(x_lo, *v).1;
        canvas.line("grid", (left, y), (right, y), &grid);
        canvas.text(
            "tick",
            (left - 5.0 * s, y - f64::from(font::CAP_HEIGHT) * s / 2.0),
            &tick_label(*v, y_step),
            t,
            style::INK_LIGHT,
            Anchor::End,
        );
    }
    let axis = Stroke::solid(style::CHART_AXIS, u.max(1.0));
    canvas.line("axis", (left, top), (left, bottom), &axis);
    canvas.line("axis", (left, bottom), (right, bottom), &axis);
    // x ticks.
    let mut g = (x_lo / x_step).ceil() * x_step;
    while g <= x_hi + 1e-9 {
        let x = px(g, y_lo).0;
        canvas.line("tick", (x, bottom), (x, bottom + 4.0 * s), &axis);
        canvas.text(
            "tick",
            (x, bottom + 6.0 * s),
            &tick_label(g, 1.0),
            t,
            style::INK_LIGHT,
            Anchor::Middle,
        );
        g += x_step;
    }
    canvas.text(
        "axis-label",
        (left + pw / 2.0, bottom + 6.0 * s + line_h),
        "generation",
        t,
        style::INK_LIGHT,
        Anchor::Middle,
    );

    if data.points.is_empty() {
        canvas.text(
            "empty",
            (left + pw / 2.0, top + ph / 2.0),
            "no generations recorded yet",
            t,
            style::INK_LIGHT,
            Anchor::Middle,
        );
    }
    for (class, _, color, value) in SERIES {
        let points: Vec<Point> = data
            .points
            .iter()
            .filter(|p| value(p).is_finite())
            .map(|p| px(f64::from(p.0), value(p)))
            .collect();
        canvas.polyline(class, &points, &Stroke::solid(color, 2.2 * u));
        if points.len() <= MAX_DOTS {
            for p in &points {
                canvas.circle(&format!("{class} dot"), *p, 2.6 * u, Some(color), None);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_round() {
        assert_eq!(nice_step(10.0, 5.0), 2.0);
        assert_eq!(nice_step(1.0, 5.0), 0.2);
        assert_eq!(nice_step(7.0, 5.0), 2.0);
        assert!((nice_step(0.03, 5.0) - 0.01).abs() < 1e-15);
        assert_eq!(nice_step(0.0, 5.0), 1.0);
    }

    #[test]
    fn labels_have_the_decimals_the_step_needs() {
        assert_eq!(tick_label(1.0, 0.2), "1.0");
        assert_eq!(tick_label(0.05, 0.01), "0.05");
        assert_eq!(tick_label(-0.0, 0.5), "0.0");
        assert_eq!(tick_label(20.0, 5.0), "20");
    }

    #[test]
    fn y_range_covers_the_data_in_whole_ticks() {
        let data = ChartData::new("t", vec![(0, 1.3, 0.4, -0.2), (1, 1.9, 0.8, 0.1)]);
        let (lo, hi, step) = y_range(&data);
        assert!(lo <= -0.2 && hi >= 1.9);
        assert!(((hi - lo) / step - ((hi - lo) / step).round()).abs() < 1e-9);
        let flat = ChartData::new("t", vec![(0, 2.0, 2.0, 2.0)]);
        let (lo, hi, _) = y_range(&flat);
        assert!(lo < 2.0 && hi > 2.0);
    }
}
