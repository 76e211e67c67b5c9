//! The SVG [`Canvas`]: every call becomes one element, in drawing order.

use core::fmt::Write;

use crate::canvas::{Anchor, Canvas, Point, Stroke};
use crate::font;
use crate::style::Rgb;

/// Font stack for SVG text: monospace, so widths match the bitmap font's 6 pixels per character at
/// a font size of 10 pixels per scale step.
const FONT_FAMILY: &str = "DejaVu Sans Mono, Menlo, Consolas, monospace";

/// An SVG document being written.
pub struct Svg {
    width: u32,
    height: u32,
    body: String,
    depth: usize,
}

impl Svg {
    /// An empty `width × height` document with a `background` rectangle.
    #[must_use]
    pub fn new(width: u32, height: u32, background: Rgb) -> Self {
        let mut svg = Self {
            width,
            height,
            body: String::new(),
            depth: 0,
        };
        svg.rect(
            "background",
            (0.0, 0.0),
            (f64::from(width), f64::from(height)),
            background,
            1.0,
        );
        svg
    }

    /// The finished document (open groups are closed).
    #[must_use]
    pub fn finish(mut self) -> String {
        while self.depth > 0 {
            self.end_group();
        }
        format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
             <svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n\
             {body}</svg>\n",
            w = self.width,
            h = self.height,
            body = self.body
        )
    }

    fn push(&mut self, element: &str) {
        for _ in 0..=self.depth {
            self.body.push_str("  ");
        }
        self.body.push_str(element);
        self.body.push('\n');
    }
}

/// A number for an attribute: two decimals at most, no trailing zeros, never NaN.
fn num(v: f64) -> String {
    if !v.is_finite() {
        return "0".to_owned();
    }
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// Escapes text for XML content and attribute values.
#[must_use]
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Control characters are not allowed in XML 1.0.
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' => out.push('?'),
            c => out.push(c),
        }
    }
    out
}

fn stroke_attrs(s: &Stroke) -> String {
    let mut a = format!(
        "fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linecap=\"round\" stroke-linejoin=\"round\"",
        s.color.hex(),
        num(s.width)
    );
    if let Some([on, off]) = s.dash {
        let _ = write!(a, " stroke-dasharray=\"{} {}\"", num(on), num(off));
        a = a.replace("stroke-linecap=\"round\"", "stroke-linecap=\"butt\"");
    }
    a
}

fn paint_attrs(fill: Option<Rgb>, stroke: Option<&Stroke>) -> String {
    match (fill, stroke) {
        (Some(f), Some(s)) => {
            stroke_attrs(s).replace("fill=\"none\"", &format!("fill=\"{}\"", f.hex()))
        }
        (Some(f), None) => format!("fill=\"{}\"", f.hex()),
        (None, Some(s)) => stroke_attrs(s),
        (None, None) => "fill=\"none\"".to_owned(),
    }
}

fn points_attr(points: &[Point]) -> String {
    let mut out = String::new();
    for (x, y) in points
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
    {
        if !out.is_empty() {
            out.push(' ');
        }
        let _ = write!(out, "{},{}", num(*x), num(*y));
    }
    out
}

fn arc_path(c: Point, r: f64, start: f64, sweep: f64) -> (Point, Point, u8, u8) {
    // An SVG arc cannot draw a full circle in one command; 359.9° is indistinguishable.
    let sweep = sweep.clamp(-6.2814, 6.2814);
    let from = (c.0 + r * start.cos(), c.1 + r * start.sin());
    let end = start + sweep;
    let to = (c.0 + r * end.cos(), c.1 + r * end.sin());
    let large = u8::from(sweep.abs() > core::f64::consts::PI);
    let dir = u8::from(sweep > 0.0);
    (from, to, large, dir)
}

impl Canvas for Svg {
    fn width(&self) -> u32 {
        self.width
    }

    fn height(&self) -> u32 {
        self.height
    }

    fn rect(&mut self, class: &str, (x, y): Point, (w, h): Point, fill: Rgb, alpha: f64) {
        let opacity = if alpha < 1.0 {
            format!(" fill-opacity=\"{}\"", num(alpha.max(0.0)))
        } else {
            String::new()
        };
        self.push(&format!(
            "<rect class=\"{class}\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"{opacity}/>",
            num(x),
            num(y),
            num(w.max(0.0)),
            num(h.max(0.0)),
            fill.hex()
        ));
    }

    fn line(&mut self, class: &str, a: Point, b: Point, stroke: &Stroke) {
        if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
            return;
        }
        self.push(&format!(
            "<line class=\"{class}\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" {}/>",
            num(a.0),
            num(a.1),
            num(b.0),
            num(b.1),
            stroke_attrs(stroke)
        ));
    }

    fn polyline(&mut self, class: &str, points: &[Point], stroke: &Stroke) {
        self.push(&format!(
            "<polyline class=\"{class}\" points=\"{}\" {}/>",
            points_attr(points),
            stroke_attrs(stroke)
        ));
    }

    fn polygon(&mut self, class: &str, points: &[Point], fill: Rgb) {
        self.push(&format!(
            "<polygon class=\"{class}\" points=\"{}\" fill=\"{}\"/>",
            points_attr(points),
            fill.hex()
        ));
    }

    fn circle(
        &mut self,
        class: &str,
        c: Point,
        r: f64,
        fill: Option<Rgb>,
        stroke: Option<&Stroke>,
    ) {
        if !(c.0.is_finite() && c.1.is_finite()) {
            return;
        }
        self.push(&format!(
            "<circle class=\"{class}\" cx=\"{}\" cy=\"{}\" r=\"{}\" {}/>",
            num(c.0),
            num(c.1),
            num(r.max(0.0)),
            paint_attrs(fill, stroke)
        ));
    }

    fn arc(&mut self, class: &str, c: Point, r: f64, start: f64, sweep: f64, stroke: &Stroke) {
        if !(c.0.is_finite()
            && c.1.is_finite()
            && r > 0.0
            && start.is_finite()
            && sweep.is_finite())
        {
            return;
        }
        let (from, to, large, dir) = arc_path(c, r, start, sweep);
        self.push(&format!(
            "<path class=\"{class}\" d=\"M {} {} A {} {} 0 {large} {dir} {} {}\" {}/>",
            num(from.0),
            num(from.1),
            num(r),
            num(r),
            num(to.0),
            num(to.1),
            stroke_attrs(stroke)
        ));
    }

    fn sector(&mut self, class: &str, c: Point, r: f64, start: f64, sweep: f64, fill: Rgb) {
        if !(c.0.is_finite()
            && c.1.is_finite()
            && r > 0.0
            && start.is_finite()
            && sweep.is_finite())
        {
            return;
        }
        let (from, to, large, dir) = arc_path(c, r, start, sweep);
        self.push(&format!(
            "<path class=\"{class}\" d=\"M {} {} L {} {} A {} {} 0 {large} {dir} {} {} Z\" fill=\"{}\"/>",
            num(c.0),
            num(c.1),
            num(from.0),
            num(from.1),
            num(r),
            num(r),
            num(to.0),
            num(to.1),
            fill.hex()
        ));
    }

    fn text(
        &mut self,
        class: &str,
        (x, top): Point,
        text: &str,
        scale: u32,
        color: Rgb,
        anchor: Anchor,
    ) {
        let scale = f64::from(scale.max(1));
        let baseline = top + f64::from(font::CAP_HEIGHT) * scale;
        let anchor = match anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        self.push(&format!(
            "<text class=\"{class}\" x=\"{}\" y=\"{}\" font-family=\"{FONT_FAMILY}\" font-size=\"{}\" text-anchor=\"{anchor}\" fill=\"{}\">{}</text>",
            num(x),
            num(baseline),
            num(10.0 * scale),
            color.hex(),
            escape(text)
        ));
    }

    fn begin_group(&mut self, class: &str, opacity: f64) {
        self.push(&format!(
            "<g class=\"{class}\" opacity=\"{}\">",
            num(opacity.clamp(0.0, 1.0))
        ));
        self.depth += 1;
    }

    fn end_group(&mut self) {
        if self.depth > 0 {
            self.depth -= 1;
            self.push("</g>");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_finite() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(1.256), "1.26");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(f64::NAN), "0");
        assert_eq!(num(120.5), "120.5");
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        let mut svg = Svg::new(10, 10, Rgb(0, 0, 0));
        svg.text("t", (0.0, 0.0), "<script>", 1, Rgb(1, 2, 3), Anchor::Start);
        let doc = svg.finish();
        assert!(doc.contains("&lt;script&gt;"));
        assert!(!doc.contains("<script>"));
    }
}
