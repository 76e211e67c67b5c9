//! GIF animations: one frame per sampled pose, a camera that follows the creature, real-time delays.
//!
//! # Timing
//! Frame `i` shows pose `i` of the [`Scene`] (see its sampling rule) and lasts
//! `round(100 · t(i+1)) − round(100 · t(i))` hundredths of a second (at least 2), where `t` is the
//! pose's simulated time, so the animation plays in real time without drift. The last frame is
//! held for one second before the animation loops.
//!
//! # Camera
//! The scale (pixels per metre) is fixed for the whole animation: the creature's largest extent
//! takes at most 38 % of the width and half the height, and the floor stays at 82 % of the height
//! while the creature's highest point fits under the top edge. A creature that climbs or jumps
//! higher than that is followed upwards. Horizontally the view centres on the centre of mass
//! averaged over a one-second window (half a second before and after), which follows a walk
//! smoothly, and is nudged so the creature never leaves the picture.
//!
//! # Encoding
//! Frames are quantized to the fixed palette of `palette.rs` and each frame after the first only
//! stores the rectangle that changed, with unchanged pixels transparent, which keeps files small.

use std::borrow::Cow;

use sinew_core::{Creature, Program, Vec2};

use crate::canvas::{Anchor, Canvas, Stroke};
use crate::draw::{self, View};
use crate::error::RenderError;
use crate::font;
use crate::options::RenderOptions;
use crate::palette::{Palette, TRANSPARENT};
use crate::raster::Raster;
use crate::scene::Scene;
use crate::style::{self, Sizes};

/// Where the floor sits in a GIF frame, as a fraction of the height from the top.
const FLOOR_AT: f64 = 0.82;
/// How long the last frame is held, hundredths of a second.
const FINAL_HOLD: u16 = 100;
/// Peak height gain (m) above which the time stamp also shows the height of the centre of mass.
const CLIMBER_HEIGHT: f64 = 0.05;
/// Shortest frame delay, hundredths of a second (browsers slow shorter ones down).
const MIN_DELAY: u16 = 2;

/// Renders `program` played on `creature` as an animated GIF.
///
/// # Errors
/// A [`RenderError`] for options out of range, or if the encoder fails.
pub fn render_gif(
    creature: &Creature,
    program: &Program,
    options: &RenderOptions,
) -> Result<Vec<u8>, RenderError> {
    options.validate()?;
    let scene = Scene::new(creature, program, options.seconds, options.fps)?;
    scene_gif(creature, &scene, options)
}

/// Renders an already sampled scene as an animated GIF (`options.fps` and `seconds` are taken from
/// the scene; only the size is read).
///
/// # Errors
/// [`RenderError::InvalidSize`] or an encoder failure.
pub fn scene_gif(
    creature: &Creature,
    scene: &Scene,
    options: &RenderOptions,
) -> Result<Vec<u8>, RenderError> {
    crate::options::check_size(options.width, options.height)?;
    let (w, h) = (options.width, options.height);
    let (w16, h16) = (
        u16::try_from(w).map_err(|_| RenderError::InvalidSize {
            width: w,
            height: h,
        })?,
        u16::try_from(h).map_err(|_| RenderError::InvalidSize {
            width: w,
            height: h,
        })?,
    );
    let sizes = Sizes::for_picture(w, h);
    let camera = FollowCamera::new(creature, scene, w, h);
    let palette = Palette::get();
    let encode = |e: gif::EncodingError| RenderError::Encode {
        format: "GIF",
        message: e.to_string(),
    };
    let mut encoder = gif::Encoder::new(Vec::new(), w16, h16, &palette.table()).map_err(encode)?;
    encoder.set_repeat(gif::Repeat::Infinite).map_err(encode)?;

    let poses = scene.poses();
    let coms: Vec<Vec2> = poses.iter().map(|p| p.center_of_mass).collect();
    let start = scene.start_center_of_mass();
    let hz = f64::from(scene.physics_hz());
    let centis = |step: u64| (step as f64 * 100.0 / hz).round() as i64;
    let mut raster = Raster::new(w, h, style::BACKGROUND)?;
    let mut previous: Option<Vec<u8>> = None;
    let mut indices = vec![0u8; (w as usize) * (h as usize)];
    for (i, pose) in poses.iter().enumerate() {
        raster.clear(style::BACKGROUND);
        let view = camera.view(i);
        draw::world(&mut raster, creature, &view, &sizes);
        start_marker(&mut raster, &view, start.x, creature.world().ground, &sizes);
        draw::com_path(&mut raster, &coms[..=i], &view, &sizes);
        draw::pose(
            &mut raster,
            creature,
            pose,
            &view,
            &sizes,
            draw::Detail::Full,
        );
        let last = i + 1 == poses.len();
        hud(&mut raster, creature, scene, i, last, &sizes);

        for (slot, px) in indices.iter_mut().zip(raster.pixmap().pixels()) {
            *slot = palette.index(px.red(), px.green(), px.blue());
        }
        let delay = match poses.get(i + 1) {
            Some(next) => {
                let d = centis(next.step) - centis(pose.step);
                u16::try_from(d).unwrap_or(u16::MAX).max(MIN_DELAY)
            }
            None => FINAL_HOLD,
        };
        let mut frame = match &previous {
            None => full_frame(w16, h16, &indices),
            Some(prev) => changed_frame(w16, h16, prev, &indices),
        };
        frame.delay = delay;
        encoder.write_frame(&frame).map_err(encode)?;
        match &mut previous {
            Some(prev) => prev.copy_from_slice(&indices),
            None => previous = Some(indices.clone()),
        }
    }
    encoder.into_inner().map_err(encode)
}

fn full_frame(w: u16, h: u16, indices: &[u8]) -> gif::Frame<'static> {
    gif::Frame {
        width: w,
        height: h,
        buffer: Cow::Owned(indices.to_vec()),
        dispose: gif::DisposalMethod::Keep,
        ..gif::Frame::default()
    }
}

/// The smallest rectangle that changed since `prev`, with unchanged pixels transparent.
fn changed_frame(w: u16, h: u16, prev: &[u8], now: &[u8]) -> gif::Frame<'static> {
    let (wu, hu) = (usize::from(w), usize::from(h));
    let (mut x0, mut y0, mut x1, mut y1) = (wu, hu, 0usize, 0usize);
    for y in 0..hu {
        let row = y * wu;
        let (a, b) = (&prev[row..row + wu], &now[row..row + wu]);
        if a == b {
            continue;
        }
        let first = a.iter().zip(b).position(|(p, q)| p != q).unwrap_or(0);
        let last = a.iter().zip(b).rposition(|(p, q)| p != q).unwrap_or(0);
        x0 = x0.min(first);
        x1 = x1.max(last);
        y0 = y0.min(y);
        y1 = y;
    }
    let mut frame = gif::Frame {
        dispose: gif::DisposalMethod::Keep,
        transparent: Some(TRANSPARENT),
        ..gif::Frame::default()
    };
    if x0 > x1 || y0 > y1 {
        // Nothing changed: one transparent pixel keeps the frame (and its timing).
        frame.width = 1;
        frame.height = 1;
        frame.buffer = Cow::Owned(vec![TRANSPARENT]);
        return frame;
    }
    let mut buffer = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
    for y in y0..=y1 {
        let row = y * wu;
        for x in x0..=x1 {
            let q = now[row + x];
            buffer.push(if prev[row + x] == q { TRANSPARENT } else { q });
        }
    }
    frame.left = u16::try_from(x0).unwrap_or(0);
    frame.top = u16::try_from(y0).unwrap_or(0);
    frame.width = u16::try_from(x1 - x0 + 1).unwrap_or(w);
    frame.height = u16::try_from(y1 - y0 + 1).unwrap_or(h);
    frame.buffer = Cow::Owned(buffer);
    frame
}

/// A dashed line where the centre of mass started, with the word `start`.
fn start_marker(canvas: &mut dyn Canvas, view: &View, x: f64, ground: f64, sizes: &Sizes) {
    let floor = view.py(ground);
    let px = view.px(Vec2::new(x, ground)).0;
    let s = f64::from(sizes.text);
    let top = floor - 22.0 * s;
    canvas.line(
        "start",
        (px, floor),
        (px, top),
        &Stroke::dashed(
            style::TICK,
            (sizes.surface * 0.6).max(1.0),
            3.0 * s,
            2.0 * s,
        ),
    );
    canvas.text(
        "start",
        (px, top - 10.0 * s),
        "start",
        sizes.text,
        style::TICK,
        Anchor::Middle,
    );
}

/// The time stamp (large), the distance moved, the creature's name and any warning.
fn hud(
    canvas: &mut dyn Canvas,
    creature: &Creature,
    scene: &Scene,
    i: usize,
    last: bool,
    sizes: &Sizes,
) {
    let Some(pose) = scene.poses().get(i) else {
        return;
    };
    let (small, large) = (sizes.text, sizes.text * 2);
    let margin = 6.0 * f64::from(small);
    let distance = pose.center_of_mass.x - scene.start_center_of_mass().x;
    let time = format!("t = {:.2} s", pose.time);
    let moved = format!("distance {distance:+.2} m");
    let mut lines = vec![
        (time.as_str(), style::INK, large),
        (moved.as_str(), style::INK_LIGHT, small),
    ];
    // Height only for creatures that rise (jumpers, climbers): for walkers it is noise.
    let height = format!(
        "height {:+.2} m",
        pose.center_of_mass.y - scene.start_center_of_mass().y
    );
    if scene.report().max_height > CLIMBER_HEIGHT {
        lines.push((height.as_str(), style::INK_LIGHT, small));
    }
    let warning = scene
        .report()
        .unstable_at
        .filter(|_| last)
        .map(|t| format!("unstable at t = {t:.3} s"));
    if let Some(wt) = &warning {
        lines.push((wt.as_str(), style::WARNING, small));
    }
    draw::panel(canvas, margin, margin, &lines, Anchor::Start);
    let name: String = creature.name().chars().take(40).collect();
    let w = f64::from(canvas.width());
    if f64::from(font::text_width(&name, small)) < w / 2.0 {
        draw::panel(
            canvas,
            w - margin,
            margin,
            &[(name.as_str(), style::INK_LIGHT, small)],
            Anchor::End,
        );
    }
}

/// The per-frame views of a GIF (see the module docs).
struct FollowCamera {
    scale: f64,
    half_width: f64,
    centers: Vec<f64>,
    tops: Vec<f64>,
}

impl FollowCamera {
    fn new(creature: &Creature, scene: &Scene, w: u32, h: u32) -> Self {
        let (wf, hf) = (f64::from(w), f64::from(h));
        let ground = creature.world().ground;
        let poses = scene.poses();
        let bounds: Vec<Option<(Vec2, Vec2)>> = poses.iter().map(|p| p.bounds()).collect();
        let (mut body_w, mut body_h, mut highest) = (0.0f64, 0.0f64, ground);
        for (lo, hi) in bounds.iter().flatten() {
            body_w = body_w.max(hi.x - lo.x);
            body_h = body_h.max(hi.y - lo.y);
            highest = highest.max(hi.y);
        }
        let fit = (0.38 * wf / body_w.max(0.05)).min(0.5 * hf / body_h.max(0.05));
        let margin_px = 0.1 * hf;
        let vertical = (FLOOR_AT * hf - margin_px) / (highest - ground).max(0.05);
        let scale = fit.min(vertical).max(0.35 * fit);
        let floor_top = ground + FLOOR_AT * hf / scale;
        let margin = margin_px / scale;

        let raw_tops: Vec<f64> = bounds
            .iter()
            .map(|b| match b {
                Some((_, hi)) if hi.y + margin > floor_top => hi.y + margin,
                _ => floor_top,
            })
            .collect();
        let raw_centers: Vec<f64> = poses
            .iter()
            .map(|p| p.center_of_mass.x)
            .map(|x| if x.is_finite() { x } else { 0.0 })
            .collect();
        let per_second = f64::from(scene.physics_hz()) / scene.steps_per_frame() as f64;
        let window = (0.5 * per_second).round() as usize;
        let mut tops = moving_average(&raw_tops, window);
        // The floor view never drifts below its resting place.
        for t in &mut tops {
            *t = t.max(floor_top);
        }
        let half_width = wf / (2.0 * scale);
        let mut centers = moving_average(&raw_centers, window);
        let edge = 0.04 * wf / scale;
        for (c, b) in centers.iter_mut().zip(&bounds) {
            if let Some((lo, hi)) = b {
                if hi.x - lo.x < 2.0 * (half_width - edge) {
                    if lo.x < *c - half_width + edge {
                        *c = lo.x + half_width - edge;
                    }
                    if hi.x > *c + half_width - edge {
                        *c = hi.x - half_width + edge;
                    }
                }
            }
        }
        Self {
            scale,
            half_width,
            centers,
            tops,
        }
    }

    fn view(&self, i: usize) -> View {
        let center = self.centers.get(i).copied().unwrap_or(0.0);
        let top = self.tops.get(i).copied().unwrap_or(0.0);
        View {
            scale: self.scale,
            left: center - self.half_width,
            top,
        }
    }
}

/// The centred moving average over `±window` samples (fewer at the ends).
fn moving_average(values: &[f64], window: usize) -> Vec<f64> {
    let n = values.len();
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0);
    for v in values {
        let last = prefix.last().copied().unwrap_or(0.0);
        prefix.push(last + v);
    }
    (0..n)
        .map(|i| {
            let lo = i.saturating_sub(window);
            let hi = (i + window + 1).min(n);
            (prefix[hi] - prefix[lo]) / (hi - lo) as f64
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moving_average_is_centred_and_keeps_constants() {
        assert_eq!(moving_average(&[1.0, 1.0, 1.0], 5), vec![1.0, 1.0, 1.0]);
        let ramp: Vec<f64> = (0..10).map(f64::from).collect();
        let avg = moving_average(&ramp, 2);
        assert_eq!(avg[5], 5.0, "no lag on a straight walk");
        assert_eq!(avg[0], 1.0);
    }

    #[test]
    fn unchanged_frames_are_one_transparent_pixel() {
        let a = vec![3u8; 20];
        let f = changed_frame(5, 4, &a, &a);
        assert_eq!((f.width, f.height), (1, 1));
        let mut b = a.clone();
        b[7] = 9; // x = 2, y = 1
        b[13] = 9; // x = 3, y = 2
        let f = changed_frame(5, 4, &a, &b);
        assert_eq!((f.left, f.top, f.width, f.height), (2, 1, 2, 2));
        assert_eq!(f.buffer.as_ref(), &[9, TRANSPARENT, TRANSPARENT, 9]);
    }
}
