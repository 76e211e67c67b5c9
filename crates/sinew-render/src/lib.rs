//! Pictures of sinew runs: GIF animations, PNG and SVG strobes, and fitness charts.
//!
//! - [`Scene`] plays a program on a creature with the same deterministic playback as
//!   `sinew run` and samples [`Pose`]s at a frame rate (the exact rule is in [`Scene`]'s module
//!   docs: a pose every `max(1, round(physics_hz / fps))` steps, plus the final state).
//!   Rendering only reads the simulation, so a rendered run ends in the same state as a played
//!   one (same `state_hash`).
//! - [`render_gif`]: an animation with a camera that follows the creature, the floor with
//!   distance marks, world segments and a time stamp.
//! - [`render_png`] and [`render_svg`]: one strobe picture of the motion, older poses fading, with
//!   a title and a legend; the PNG and the SVG are drawn by the same code.
//! - [`chart_svg`] and [`chart_png`]: best, mean and worst fitness per generation ([`ChartData`]).
//! - [`stats_chart_svg`] and [`stats_chart_png`]: the statistics charts of a run
//!   ([`StatsChart`]): shaded bands and lines over generations, a histogram of one
//!   generation, and small multiples over one generation axis.
//!
//! Text in GIFs and PNGs uses a built-in 5×7 bitmap font (no system fonts needed); SVGs use
//! `<text>`. Sizes and the frame rate are [`RenderOptions`] (default 640 × 360 pixels, 30 fps,
//! 5 s, 10 strobe poses). The visual language is documented in `docs/rendering.md`.
#![warn(missing_docs)]

mod canvas;
mod chart;
mod draw;
mod error;
mod font;
mod gif;
mod limits;
mod options;
mod palette;
mod raster;
mod run_charts;
mod scene;
mod strobe;
mod style;
mod svg;

pub use chart::{CHART_HEIGHT, CHART_WIDTH, ChartData, chart_png, chart_svg, chart_svg_sized};
pub use error::RenderError;
pub use gif::{render_gif, scene_gif};
pub use limits::{
    DEFAULT_FPS, DEFAULT_HEIGHT, DEFAULT_POSES, DEFAULT_SECONDS, DEFAULT_WIDTH, MAX_FPS,
    MAX_FRAMES, MAX_POSES, MAX_SECONDS, MAX_SIDE, MIN_SIDE,
};
pub use options::RenderOptions;
pub use run_charts::{
    Band, HistogramChart, Line, LineChart, PanelsChart, StatsChart, band_fill, stats_chart_png,
    stats_chart_svg,
};
pub use scene::{Pose, Scene, frame_count, steps_per_frame};
pub use strobe::{render_png, render_svg, scene_png, scene_svg};
pub use style::{
    CHART_BAR, CHART_BELOW, CHART_BEST, CHART_LENGTH, CHART_MEAN, CHART_MEDIAN, CHART_WORST, Rgb,
};

/// Every string the renderer draws itself (labels, legend words, units), for the font test.
#[cfg(test)]
pub(crate) const FIXED_TEXT: &[&str] = &[
    "t = 0.00 s",
    "distance +0.00 m",
    "unstable at t = 0.000 s",
    "start",
    "-00.0 m",
    "fitness (m)",
    "generation",
    "best",
    "mean",
    "worst",
    "no generations recorded yet",
    "no fitness distribution to show",
    "no values",
    "individuals",
    "below the bins",
    "in the bins",
    "less",
    "...",
    "moved -0.00 m, peak height +0.00 m (unstable at t = 0.000 s)",
    "0123456789",
];

/// Encodes a finished raster as an 8-bit RGB PNG.
fn encode_png(raster: &mut raster::Raster) -> Result<Vec<u8>, RenderError> {
    let (w, h) = {
        let p = raster.pixmap();
        (p.width(), p.height())
    };
    let rgb = raster.rgb();
    let encode = |e: png::EncodingError| RenderError::Encode {
        format: "PNG",
        message: e.to_string(),
    };
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::High);
        let mut writer = encoder.write_header().map_err(encode)?;
        writer.write_image_data(&rgb).map_err(encode)?;
        writer.finish().map_err(encode)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bitmap_font_has_a_glyph_for_every_character_the_renderer_draws() {
        let mut texts: Vec<String> = FIXED_TEXT.iter().map(|t| (*t).to_owned()).collect();
        texts.extend(draw::LegendItem::ALL.iter().map(|i| i.label().to_owned()));
        for x in [-1.5, 0.0, 2.25, 10.0] {
            texts.push(draw::distance_label(x, 0.5));
            texts.push(chart::tick_label(x, 0.25));
        }
        for text in &texts {
            for c in text.chars() {
                assert!(font::glyph(c).is_some(), "no glyph for {c:?} in {text:?}");
            }
        }
    }
}
