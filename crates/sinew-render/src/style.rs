//! The visual language: every colour and size sinew's pictures use, in one place.
//!
//! Colours are plain sRGB. The legend in `docs/rendering.md` describes the same table; the GIF
//! palette is built from these colours (see `palette.rs`).

use sinew_core::MuscleState;

/// An opaque sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// `#rrggbb`, for SVG.
    #[must_use]
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }

    /// This colour mixed with `other`: `t = 0` is `self`, `t = 1` is `other`.
    #[must_use]
    pub fn mix(self, other: Rgb, t: f64) -> Rgb {
        let t = t.clamp(0.0, 1.0);
        let m = |a: u8, b: u8| {
            let v = f64::from(a) + (f64::from(b) - f64::from(a)) * t;
            v.round().clamp(0.0, 255.0) as u8
        };
        Rgb(m(self.0, other.0), m(self.1, other.1), m(self.2, other.2))
    }
}

/// The sky behind the scene.
pub const BACKGROUND: Rgb = Rgb(0xf5, 0xf6, 0xf8);
/// The ground below the floor line.
pub const GROUND: Rgb = Rgb(0xe8, 0xe1, 0xd3);
/// The floor line and world segments.
pub const SURFACE: Rgb = Rgb(0x6f, 0x64, 0x55);
/// Distance marks and their labels.
pub const TICK: Rgb = Rgb(0x8a, 0x7f, 0x6e);
/// Text panels.
pub const PANEL: Rgb = Rgb(0xff, 0xff, 0xff);
/// Text.
pub const INK: Rgb = Rgb(0x26, 0x30, 0x3d);
/// Secondary text.
pub const INK_LIGHT: Rgb = Rgb(0x6b, 0x73, 0x7d);
/// Bones, particles and joint rings.
pub const BONE: Rgb = Rgb(0x2b, 0x36, 0x45);
/// The inside of a joint ring.
pub const JOINT_FILL: Rgb = Rgb(0xff, 0xff, 0xff);
/// A contracted muscle (pulling in).
pub const CONTRACTED: Rgb = Rgb(0xe0, 0x3e, 0x2f);
/// A relaxed muscle (at rest).
pub const RELAXED: Rgb = Rgb(0x9a, 0xa3, 0xae);
/// A stretched muscle (pushing out).
pub const STRETCHED: Rgb = Rgb(0x23, 0x7f, 0xd8);
/// Claws.
pub const CLAW: Rgb = Rgb(0x80, 0x3d, 0xb5);
/// The path of the centre of mass.
pub const COM_PATH: Rgb = Rgb(0x14, 0x9c, 0x8c);
/// The dark quarters of the centre-of-mass symbol.
pub const COM_DARK: Rgb = Rgb(0x1c, 0x22, 0x2b);
/// Warnings (an unstable simulation).
pub const WARNING: Rgb = Rgb(0xc0, 0x28, 0x1c);

/// The chart's best-fitness line (green).
pub const CHART_BEST: Rgb = Rgb(0x2e, 0x9e, 0x44);
/// The chart's mean-fitness line (blue).
pub const CHART_MEAN: Rgb = Rgb(0x2f, 0x6f, 0xd6);
/// The chart's worst-fitness line (grey).
pub const CHART_WORST: Rgb = Rgb(0x9a, 0x9a, 0x9a);
/// The statistics charts' median line and 10-90% band (purple).
pub const CHART_MEDIAN: Rgb = Rgb(0x7c, 0x3a, 0xed);
/// The program-length chart's lines and band (teal).
pub const CHART_LENGTH: Rgb = Rgb(0x0f, 0x76, 0x6e);
/// The histogram's bars (blue, as the mean).
pub const CHART_BAR: Rgb = Rgb(0x2f, 0x6f, 0xd6);
/// The histogram's bar of values below its bins (grey, as the worst).
pub const CHART_BELOW: Rgb = Rgb(0x9a, 0x9a, 0x9a);
/// The chart's axes.
pub const CHART_AXIS: Rgb = Rgb(0x55, 0x5d, 0x66);
/// The chart's grid lines.
pub const CHART_GRID: Rgb = Rgb(0xe4, 0xe6, 0xe9);
/// The chart's background.
pub const CHART_BACKGROUND: Rgb = Rgb(0xff, 0xff, 0xff);

/// Every colour the scene drawings use in the foreground (for the GIF palette).
pub const FOREGROUND: [Rgb; 16] = [
    SURFACE, TICK, INK, INK_LIGHT, BONE, JOINT_FILL, CONTRACTED, RELAXED, STRETCHED, CLAW,
    COM_PATH, COM_DARK, WARNING, PANEL, GROUND, BACKGROUND,
];

/// The colour of a muscle in `state`.
#[must_use]
pub fn muscle_color(state: MuscleState) -> Rgb {
    match state {
        MuscleState::Contracted => CONTRACTED,
        MuscleState::Relaxed => RELAXED,
        MuscleState::Stretched => STRETCHED,
    }
}

/// Sizes in pixels, scaled with the picture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sizes {
    /// Bone stroke width.
    pub bone: f64,
    /// Spring stroke width.
    pub spring: f64,
    /// Half the width of a spring's zig-zag.
    pub coil: f64,
    /// Radius of a plain particle dot.
    pub particle: f64,
    /// Radius of a joint ring.
    pub joint: f64,
    /// Radius of a claw.
    pub claw: f64,
    /// Radius of the centre-of-mass symbol.
    pub com: f64,
    /// Width of the centre-of-mass path.
    pub path: f64,
    /// Width of the floor line and segments.
    pub surface: f64,
    /// Integer scale of the bitmap font for ordinary text.
    pub text: u32,
}

impl Sizes {
    /// Sizes for a picture of `width × height` pixels: the reference is 640 × 360, and every size
    /// grows with the geometric mean of the sides (so wide strips keep readable lines); text
    /// grows in whole font-pixel steps, 1 up to a mean of 839 pixels, 2 from 840, and so on.
    #[must_use]
    pub fn for_picture(width: u32, height: u32) -> Self {
        let mean = (f64::from(width) * f64::from(height)).sqrt();
        let u = (mean / 480.0).clamp(0.5, 6.0);
        let text = ((mean / 420.0).floor() as u32).clamp(1, 8);
        Self {
            bone: 3.2 * u,
            spring: 1.7 * u,
            coil: 3.2 * u,
            particle: 2.6 * u,
            joint: 3.4 * u,
            claw: 4.6 * u,
            com: 4.6 * u,
            path: 1.5 * u,
            surface: 2.0 * u,
            text,
        }
    }
}
