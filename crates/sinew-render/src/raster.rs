//! The raster [`Canvas`]: tiny-skia paths, anti-aliased, plus the bitmap font for text.

use tiny_skia::{
    BlendMode, Color, FillRule, FilterQuality, LineCap, LineJoin, Paint, PathBuilder, Pixmap,
    PixmapPaint, PremultipliedColorU8, Rect, StrokeDash, Transform,
};

use crate::canvas::{Anchor, Canvas, Point, Stroke, arc_points};
use crate::error::RenderError;
use crate::font;
use crate::style::Rgb;

/// A raster picture being drawn; groups are layers composited when they end.
pub struct Raster {
    base: Pixmap,
    layers: Vec<Option<(Pixmap, f32)>>,
}

impl Raster {
    /// A `width × height` picture filled with `background`.
    ///
    /// # Errors
    /// [`RenderError::InvalidSize`] if tiny-skia cannot allocate it (zero or too large).
    pub fn new(width: u32, height: u32, background: Rgb) -> Result<Self, RenderError> {
        let mut base =
            Pixmap::new(width, height).ok_or(RenderError::InvalidSize { width, height })?;
        base.fill(color(background, 1.0));
        Ok(Self {
            base,
            layers: Vec::new(),
        })
    }

    /// Clears the picture to `background` (and drops any open group).
    pub fn clear(&mut self, background: Rgb) {
        self.layers.clear();
        self.base.fill(color(background, 1.0));
    }

    /// The finished pixels (open groups are composited first).
    pub fn pixmap(&mut self) -> &Pixmap {
        while !self.layers.is_empty() {
            self.end_group();
        }
        &self.base
    }

    /// Packed RGB bytes, row by row (the background is opaque, so alpha carries nothing).
    pub fn rgb(&mut self) -> Vec<u8> {
        let pixmap = self.pixmap();
        let mut out = Vec::with_capacity(pixmap.data().len() / 4 * 3);
        for px in pixmap.pixels() {
            let c = px.demultiply();
            out.extend_from_slice(&[c.red(), c.green(), c.blue()]);
        }
        out
    }

    fn target(&mut self) -> &mut Pixmap {
        match self.layers.iter_mut().rev().find_map(Option::as_mut) {
            Some((p, _)) => p,
            None => &mut self.base,
        }
    }

    fn stroke_path(&mut self, path: Option<tiny_skia::Path>, stroke: &Stroke) {
        let Some(path) = path else { return };
        let paint = paint(stroke.color, 1.0);
        let mut s = tiny_skia::Stroke {
            width: stroke.width as f32,
            line_cap: LineCap::Round,
            line_join: LineJoin::Round,
            ..tiny_skia::Stroke::default()
        };
        if let Some([on, off]) = stroke.dash {
            s.dash = StrokeDash::new(vec![on as f32, off as f32], 0.0);
            s.line_cap = LineCap::Butt;
        }
        self.target()
            .stroke_path(&path, &paint, &s, Transform::identity(), None);
    }

    fn fill_path(&mut self, path: Option<&tiny_skia::Path>, fill: Rgb, alpha: f64) {
        let Some(path) = path else { return };
        let paint = paint(fill, alpha);
        self.target()
            .fill_path(path, &paint, FillRule::Winding, Transform::identity(), None);
    }
}

fn color(c: Rgb, alpha: f64) -> Color {
    let a = (alpha.clamp(0.0, 1.0) * 255.0).round() as u8;
    Color::from_rgba8(c.0, c.1, c.2, a)
}

fn paint(c: Rgb, alpha: f64) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(color(c, alpha));
    p.anti_alias = true;
    p
}

fn finite(p: Point) -> bool {
    p.0.is_finite() && p.1.is_finite()
}

fn poly_path(points: &[Point], close: bool) -> Option<tiny_skia::Path> {
    let mut pb = PathBuilder::new();
    let mut started = false;
    for &(x, y) in points.iter().filter(|p| finite(**p)) {
        if started {
            pb.line_to(x as f32, y as f32);
        } else {
            pb.move_to(x as f32, y as f32);
            started = true;
        }
    }
    if close {
        pb.close();
    }
    pb.finish()
}

impl Canvas for Raster {
    fn width(&self) -> u32 {
        self.base.width()
    }

    fn height(&self) -> u32 {
        self.base.height()
    }

    fn rect(&mut self, _class: &str, (x, y): Point, (w, h): Point, fill: Rgb, alpha: f64) {
        if let Some(r) = Rect::from_xywh(x as f32, y as f32, w as f32, h as f32) {
            let paint = paint(fill, alpha);
            self.target()
                .fill_rect(r, &paint, Transform::identity(), None);
        }
    }

    fn line(&mut self, _class: &str, a: Point, b: Point, stroke: &Stroke) {
        if finite(a) && finite(b) {
            self.stroke_path(poly_path(&[a, b], false), stroke);
        }
    }

    fn polyline(&mut self, _class: &str, points: &[Point], stroke: &Stroke) {
        self.stroke_path(poly_path(points, false), stroke);
    }

    fn polygon(&mut self, _class: &str, points: &[Point], fill: Rgb) {
        self.fill_path(poly_path(points, true).as_ref(), fill, 1.0);
    }

    fn circle(
        &mut self,
        _class: &str,
        c: Point,
        r: f64,
        fill: Option<Rgb>,
        stroke: Option<&Stroke>,
    ) {
        if !finite(c) || r.is_nan() || r <= 0.0 {
            return;
        }
        let path = PathBuilder::from_circle(c.0 as f32, c.1 as f32, r as f32);
        if let Some(f) = fill {
            self.fill_path(path.as_ref(), f, 1.0);
        }
        if let Some(s) = stroke {
            self.stroke_path(path, s);
        }
    }

    fn arc(&mut self, _class: &str, c: Point, r: f64, start: f64, sweep: f64, stroke: &Stroke) {
        if finite(c) && r > 0.0 && sweep.is_finite() && start.is_finite() {
            self.stroke_path(poly_path(&arc_points(c, r, start, sweep), false), stroke);
        }
    }

    fn sector(&mut self, _class: &str, c: Point, r: f64, start: f64, sweep: f64, fill: Rgb) {
        if finite(c) && r > 0.0 && sweep.is_finite() && start.is_finite() {
            let mut points = vec![c];
            points.extend(arc_points(c, r, start, sweep));
            self.fill_path(poly_path(&points, true).as_ref(), fill, 1.0);
        }
    }

    fn text(
        &mut self,
        _class: &str,
        (x, top): Point,
        text: &str,
        scale: u32,
        color: Rgb,
        anchor: Anchor,
    ) {
        if !(x.is_finite() && top.is_finite()) {
            return;
        }
        let scale = scale.max(1);
        let width = f64::from(font::text_width(text, scale));
        let left = match anchor {
            Anchor::Start => x,
            Anchor::Middle => x - width / 2.0,
            Anchor::End => x - width,
        };
        let (x0, y0) = (left.round() as i64, top.round() as i64);
        let target = self.target();
        let (w, h) = (i64::from(target.width()), i64::from(target.height()));
        let px = PremultipliedColorU8::from_rgba(color.0, color.1, color.2, 255);
        let Some(px) = px else { return };
        let pixels = target.pixels_mut();
        let s = i64::from(scale);
        font::for_each_pixel(text, |fx, fy| {
            for dy in 0..s {
                let y = y0 + i64::from(fy) * s + dy;
                if !(0..h).contains(&y) {
                    continue;
                }
                for dx in 0..s {
                    let x = x0 + i64::from(fx) * s + dx;
                    if (0..w).contains(&x) {
                        pixels[(y * w + x) as usize] = px;
                    }
                }
            }
        });
    }

    fn begin_group(&mut self, _class: &str, opacity: f64) {
        let (w, h) = (self.base.width(), self.base.height());
        // A layer that cannot be allocated is drawn straight onto its parent.
        self.layers
            .push(Pixmap::new(w, h).map(|layer| (layer, opacity.clamp(0.0, 1.0) as f32)));
    }

    fn end_group(&mut self) {
        let Some(Some((layer, opacity))) = self.layers.pop() else {
            return;
        };
        let paint = PixmapPaint {
            opacity,
            blend_mode: BlendMode::SourceOver,
            quality: FilterQuality::Nearest,
        };
        self.target()
            .draw_pixmap(0, 0, layer.as_ref(), &paint, Transform::identity(), None);
    }
}
