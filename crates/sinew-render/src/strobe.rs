//! PNG and SVG strobes: one still picture of the motion, older poses fading.
//!
//! A strobe draws `options.poses` poses chosen evenly in time among the scene's sampled poses (the
//! first is the rest pose, the last the final pose) on one fixed view that fits every sampled
//! pose, with the whole path of the centre of mass. Pose `i` of `n` is drawn as a layer with
//! opacity `0.15 + 0.85 · i / (n − 1)`: the oldest faint, the last solid and on top. A header
//! holds a title line (creature, duration, distance moved) and a legend of the parts the creature
//! has. The PNG and the SVG are drawn by the same code, so they are the same picture.

use sinew_core::{Creature, Program, Vec2};

use crate::canvas::{Anchor, Canvas};
use crate::draw::{self, View};
use crate::error::RenderError;
use crate::font;
use crate::limits::MAX_POSES;
use crate::options::{RenderOptions, check_size};
use crate::raster::Raster;
use crate::scene::Scene;
use crate::style::{self, Sizes};
use crate::svg::Svg;

/// Renders `program` played on `creature` as a PNG strobe.
///
/// # Errors
/// A [`RenderError`] for options out of range, or if the encoder fails.
pub fn render_png(
    creature: &Creature,
    program: &Program,
    options: &RenderOptions,
) -> Result<Vec<u8>, RenderError> {
    options.validate()?;
    let scene = Scene::new(creature, program, options.seconds, options.fps)?;
    scene_png(creature, &scene, options)
}

/// Renders an already sampled scene as a PNG strobe (only `width`, `height` and `poses` of
/// `options` are read).
///
/// # Errors
/// A [`RenderError`] for a size or pose count out of range, or if the encoder fails.
pub fn scene_png(
    creature: &Creature,
    scene: &Scene,
    options: &RenderOptions,
) -> Result<Vec<u8>, RenderError> {
    check_picture(options)?;
    let mut raster = Raster::new(options.width, options.height, style::BACKGROUND)?;
    strobe(&mut raster, creature, scene, options.poses);
    crate::encode_png(&mut raster)
}

/// Renders `program` played on `creature` as an SVG strobe (the same picture as [`render_png`]).
///
/// # Errors
/// A [`RenderError`] for options out of range.
pub fn render_svg(
    creature: &Creature,
    program: &Program,
    options: &RenderOptions,
) -> Result<String, RenderError> {
    options.validate()?;
    let scene = Scene::new(creature, program, options.seconds, options.fps)?;
    scene_svg(creature, &scene, options)
}

/// Renders an already sampled scene as an SVG strobe (only `width`, `height` and `poses` of
/// `options` are read).
///
/// # Errors
/// A [`RenderError`] for a size or pose count out of range.
pub fn scene_svg(
    creature: &Creature,
    scene: &Scene,
    options: &RenderOptions,
) -> Result<String, RenderError> {
    check_picture(options)?;
    let mut svg = Svg::new(options.width, options.height, style::BACKGROUND);
    strobe(&mut svg, creature, scene, options.poses);
    Ok(svg.finish())
}

fn check_picture(options: &RenderOptions) -> Result<(), RenderError> {
    check_size(options.width, options.height)?;
    if (1..=MAX_POSES).contains(&options.poses) {
        Ok(())
    } else {
        Err(RenderError::InvalidPoses {
            poses: options.poses,
        })
    }
}

/// Indices of `n` poses evenly spaced in time among `count` sampled poses, first and last included.
#[must_use]
pub fn strobe_indices(count: usize, n: u32) -> Vec<usize> {
    if count == 0 {
        return Vec::new();
    }
    let n = (n.max(1) as usize).min(count);
    if n == 1 {
        return vec![count - 1];
    }
    let mut out: Vec<usize> = (0..n)
        .map(|i| ((i * (count - 1)) as f64 / (n - 1) as f64).round() as usize)
        .collect();
    out.dedup();
    out
}

/// The opacity of strobe pose `i` of `n`.
#[must_use]
pub fn strobe_opacity(i: usize, n: usize) -> f64 {
    if n <= 1 {
        1.0
    } else {
        0.15 + 0.85 * i as f64 / (n - 1) as f64
    }
}

/// Draws the whole strobe on `canvas`.
fn strobe(canvas: &mut dyn Canvas, creature: &Creature, scene: &Scene, poses: u32) {
    let (w, h) = (f64::from(canvas.width()), f64::from(canvas.height()));
    let sizes = Sizes::for_picture(canvas.width(), canvas.height());
    let s = f64::from(sizes.text);
    let pad = 6.0 * s;

    let chosen = strobe_indices(scene.poses().len(), poses);
    let report = scene.report();
    let mut title = format!(
        "{}: {} s, {} poses, moved {:+.2} m",
        creature.name(),
        trim_number(report.seconds),
        chosen.len(),
        report.displacement
    );
    if report.max_height > 0.05 {
        title.push_str(&format!(", peak height +{:.2} m", report.max_height));
    }
    if let Some(t) = report.unstable_at {
        title.push_str(&format!(" (unstable at t = {t:.3} s)"));
    }
    let items = draw::legend_items(creature);
    let legend_top = pad + f64::from(font::LINE_HEIGHT) * s + 2.0 * s;
    let legend_h = draw::legend(
        canvas,
        &items,
        pad,
        legend_top,
        w - 2.0 * pad,
        &sizes,
        false,
    );
    let header = legend_top + legend_h + pad;

    let view = fit_view(creature, scene, w, h, header, &sizes);
    draw::world(canvas, creature, &view, &sizes);
    let coms: Vec<Vec2> = scene.poses().iter().map(|p| p.center_of_mass).collect();
    draw::com_path(canvas, &coms, &view, &sizes);
    let n = chosen.len();
    for (k, &i) in chosen.iter().enumerate() {
        if let Some(pose) = scene.poses().get(i) {
            canvas.begin_group("pose", strobe_opacity(k, n));
            let detail = if k + 1 == n {
                draw::Detail::Full
            } else {
                draw::Detail::Ghost
            };
            draw::pose(canvas, creature, pose, &view, &sizes, detail);
            canvas.end_group();
        }
    }

    canvas.rect("header", (0.0, 0.0), (w, header), style::BACKGROUND, 0.9);
    let color = if report.unstable {
        style::WARNING
    } else {
        style::INK
    };
    canvas.text(
        "title",
        (pad, pad),
        &title,
        sizes.text,
        color,
        Anchor::Start,
    );
    draw::legend(canvas, &items, pad, legend_top, w - 2.0 * pad, &sizes, true);
}

/// A number without trailing zeros: `5`, `0.5`, `2.25`.
fn trim_number(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// The fixed view of a strobe: every sampled pose fits below the header, with the floor and its
/// marks at the bottom.
fn fit_view(
    creature: &Creature,
    scene: &Scene,
    w: f64,
    h: f64,
    header: f64,
    sizes: &Sizes,
) -> View {
    let ground = creature.world().ground;
    let mut lo = Vec2::new(f64::INFINITY, ground);
    let mut hi = Vec2::new(f64::NEG_INFINITY, ground);
    for (a, b) in scene.poses().iter().filter_map(|p| p.bounds()) {
        lo = Vec2::new(lo.x.min(a.x), lo.y.min(a.y));
        hi = Vec2::new(hi.x.max(b.x), hi.y.max(b.y));
    }
    if !(lo.x.is_finite() && hi.x.is_finite()) {
        lo.x = -0.5;
        hi.x = 0.5;
    }
    let s = f64::from(sizes.text);
    let band = 22.0 * s; // the ground band under the floor, for distance labels
    let margin = 3.0 * sizes.claw + 4.0 * s;
    let span_x = (hi.x - lo.x).max(0.05);
    let span_y = (hi.y - lo.y).max(0.05);
    let avail_w = (w - 2.0 * margin).max(1.0);
    let avail_h = (h - header - band - 2.0 * margin).max(1.0);
    let scale = (avail_w / span_x).min(avail_h / span_y);
    // Floor (or lowest point) just above the band; centred horizontally.
    let bottom_px = h - band - margin;
    let top = lo.y + bottom_px / scale;
    let left = (lo.x + hi.x) / 2.0 - w / (2.0 * scale);
    View { scale, left, top }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_include_both_ends_and_are_even() {
        assert_eq!(
            strobe_indices(149, 10),
            vec![0, 16, 33, 49, 66, 82, 99, 115, 132, 148]
        );
        assert_eq!(strobe_indices(3, 10), vec![0, 1, 2]);
        assert_eq!(strobe_indices(5, 1), vec![4]);
        assert!(strobe_indices(0, 4).is_empty());
    }

    #[test]
    fn opacity_rises_to_one() {
        assert_eq!(strobe_opacity(0, 1), 1.0);
        assert!((strobe_opacity(0, 10) - 0.15).abs() < 1e-12);
        assert_eq!(strobe_opacity(9, 10), 1.0);
    }
}
