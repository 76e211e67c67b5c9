//! The drawing surface every picture is drawn on: one trait, a raster and an SVG implementation.
//!
//! Scene and chart code draws once, against [`Canvas`], in pixel coordinates (x right, y down,
//! origin at the top-left corner); [`crate::raster::Raster`] turns it into pixels with tiny-skia
//! and [`crate::svg::Svg`] into SVG elements, so the PNG and the SVG of a strobe are the same
//! picture. The `class` of each call becomes the SVG element's `class` (tests and style sheets
//! use it); the raster ignores it.

use crate::style::Rgb;

/// A point in pixels.
pub type Point = (f64, f64);

/// How a line is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stroke {
    /// Colour.
    pub color: Rgb,
    /// Width, pixels.
    pub width: f64,
    /// Dash and gap lengths, pixels; `None` for a solid line.
    pub dash: Option<[f64; 2]>,
}

impl Stroke {
    /// A solid line.
    #[must_use]
    pub fn solid(color: Rgb, width: f64) -> Self {
        Self {
            color,
            width,
            dash: None,
        }
    }

    /// A dashed line.
    #[must_use]
    pub fn dashed(color: Rgb, width: f64, dash: f64, gap: f64) -> Self {
        Self {
            color,
            width,
            dash: Some([dash, gap]),
        }
    }
}

/// Where a text's `x` is: at its start, middle or end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// `x` is the left edge.
    Start,
    /// `x` is the centre.
    Middle,
    /// `x` is the right edge.
    End,
}

/// A drawing surface in pixel coordinates.
pub trait Canvas {
    /// Width, pixels.
    fn width(&self) -> u32;
    /// Height, pixels.
    fn height(&self) -> u32;
    /// Fills an axis-aligned rectangle with its top-left corner `at` and `size` (width, height);
    /// `alpha` in `0..=1`.
    fn rect(&mut self, class: &str, at: Point, size: Point, fill: Rgb, alpha: f64);
    /// A straight line with round caps.
    fn line(&mut self, class: &str, a: Point, b: Point, stroke: &Stroke);
    /// An open polyline with round joins and caps.
    fn polyline(&mut self, class: &str, points: &[Point], stroke: &Stroke);
    /// A filled polygon (closed from the last point back to the first).
    fn polygon(&mut self, class: &str, points: &[Point], fill: Rgb);
    /// A circle of radius `r`, filled and/or outlined.
    fn circle(&mut self, class: &str, c: Point, r: f64, fill: Option<Rgb>, stroke: Option<&Stroke>);
    /// A circular arc from screen angle `start` sweeping by `sweep` radians (positive sweeps
    /// clockwise on screen, as y grows down).
    fn arc(&mut self, class: &str, c: Point, r: f64, start: f64, sweep: f64, stroke: &Stroke);
    /// A filled circular sector (pie slice), angles as for [`Canvas::arc`].
    fn sector(&mut self, class: &str, c: Point, r: f64, start: f64, sweep: f64, fill: Rgb);
    /// Text `at` `(x, top)`: `x` placed by `anchor`, the cap line at `top`; drawn with the bitmap font at integer `scale` (raster) or
    /// a monospace font of the same size (SVG).
    fn text(&mut self, class: &str, at: Point, text: &str, scale: u32, color: Rgb, anchor: Anchor);
    /// Starts a group drawn with `opacity` (`0..=1`) as a whole, like a layer.
    fn begin_group(&mut self, class: &str, opacity: f64);
    /// Ends the innermost group.
    fn end_group(&mut self);
}

/// Points along an arc, every ~0.15 rad, both ends included.
#[must_use]
pub fn arc_points(c: Point, r: f64, start: f64, sweep: f64) -> Vec<Point> {
    let n = ((sweep.abs() / 0.15).ceil() as usize).clamp(2, 256);
    (0..=n)
        .map(|i| {
            let a = start + sweep * (i as f64 / n as f64);
            (c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}
