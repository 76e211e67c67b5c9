//! The fixed GIF palette: sinew's colours and their anti-aliasing blends, with a fast lookup.
//!
//! Every colour a scene uses is known in advance ([`style::FOREGROUND`]), so GIF frames need no
//! per-frame colour quantizer: the palette holds those colours, their blends over the sky, the
//! ground and white at 20 %, 40 %, 60 % and 80 % (the edge pixels anti-aliasing makes), and a grey
//! ramp. A 6-bit-per-channel lookup table (262,144 entries, built once per process) maps any pixel
//! to its nearest entry. Index [`TRANSPARENT`] is reserved for "unchanged since the last frame".

use std::sync::OnceLock;

use crate::style::{self, Rgb};

/// The palette index that means "transparent": the previous frame shows through.
pub const TRANSPARENT: u8 = 255;

/// The palette and its lookup table.
pub struct Palette {
    colors: Vec<Rgb>,
    lut: Vec<u8>,
}

/// The colours of the palette, at most 255 (index 255 is transparent), without repeats.
fn colors() -> Vec<Rgb> {
    let mut out: Vec<Rgb> = Vec::new();
    let mut add = |c: Rgb| {
        if !out.contains(&c) {
            out.push(c);
        }
    };
    for c in style::FOREGROUND {
        add(c);
    }
    let backgrounds = [style::BACKGROUND, style::GROUND, style::JOINT_FILL];
    for c in style::FOREGROUND {
        for b in backgrounds {
            for t in [0.2, 0.4, 0.6, 0.8] {
                add(c.mix(b, t));
            }
        }
    }
    for i in 0..16u8 {
        add(Rgb(i * 17, i * 17, i * 17));
    }
    out.truncate(usize::from(TRANSPARENT));
    out
}

fn distance(a: Rgb, r: i32, g: i32, b: i32) -> i32 {
    let (dr, dg, db) = (i32::from(a.0) - r, i32::from(a.1) - g, i32::from(a.2) - b);
    2 * dr * dr + 4 * dg * dg + 3 * db * db
}

fn nearest(colors: &[Rgb], r: i32, g: i32, b: i32) -> u8 {
    let mut best = (i32::MAX, 0usize);
    for (i, c) in colors.iter().enumerate() {
        let d = distance(*c, r, g, b);
        if d < best.0 {
            best = (d, i);
        }
    }
    u8::try_from(best.1).unwrap_or(0)
}

impl Palette {
    fn build() -> Self {
        let colors = colors();
        let mut lut = vec![0u8; 1 << 18];
        for (key, slot) in lut.iter_mut().enumerate() {
            let (r, g, b) = ((key >> 12) & 63, (key >> 6) & 63, key & 63);
            let centre = |v: usize| (v << 2 | 2) as i32;
            *slot = nearest(&colors, centre(r), centre(g), centre(b));
        }
        // Exact colours map to themselves, whatever their neighbours in the same cell; the base
        // colours (first in the palette) win over blends.
        for (i, c) in colors.iter().enumerate().rev() {
            if let Ok(i) = u8::try_from(i) {
                lut[key(c.0, c.1, c.2)] = i;
            }
        }
        Self { colors, lut }
    }

    /// The palette, built on first use.
    pub fn get() -> &'static Palette {
        static PALETTE: OnceLock<Palette> = OnceLock::new();
        PALETTE.get_or_init(Palette::build)
    }

    /// The palette's colours (index order).
    #[cfg(test)]
    pub fn colors(&self) -> &[Rgb] {
        &self.colors
    }

    /// The index nearest to a colour.
    pub fn index(&self, r: u8, g: u8, b: u8) -> u8 {
        self.lut[key(r, g, b)]
    }

    /// The GIF global colour table: 256 RGB triples (unused entries and the transparent one black).
    pub fn table(&self) -> Vec<u8> {
        let mut out = vec![0u8; 256 * 3];
        for (i, c) in self.colors.iter().enumerate() {
            out[i * 3..i * 3 + 3].copy_from_slice(&[c.0, c.1, c.2]);
        }
        out
    }
}

fn key(r: u8, g: u8, b: u8) -> usize {
    (usize::from(r >> 2) << 12) | (usize::from(g >> 2) << 6) | usize::from(b >> 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_fits_and_maps_its_own_colours_to_themselves() {
        let p = Palette::get();
        assert!(p.colors().len() <= 255);
        for c in style::FOREGROUND {
            let i = p.index(c.0, c.1, c.2);
            assert_eq!(p.colors()[usize::from(i)], c, "{c:?}");
        }
        assert_eq!(p.table().len(), 768);
    }

    #[test]
    fn nearby_colours_map_close() {
        let p = Palette::get();
        let i = p.index(0xe1, 0x3f, 0x2e); // almost CONTRACTED
        let c = p.colors()[usize::from(i)];
        assert!(distance(c, 0xe1, 0x3f, 0x2e) < 40, "{c:?}");
    }
}
