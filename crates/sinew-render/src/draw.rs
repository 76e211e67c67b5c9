//! Drawing a creature and its world on a [`Canvas`]: the visual language, written once for every
//! output format.
//!
//! | part | drawn as |
//! | --- | --- |
//! | bone | a thick dark line |
//! | particle | a small dark dot |
//! | joint | a white ring with a dark outline at its middle particle |
//! | spring | a zig-zag: red contracted, grey relaxed, blue stretched |
//! | torsion spring | an arc at its middle particle between its two arms, coloured by state like springs |
//! | claw | a purple ring when open, a ring with a dot when told to grip but touching nothing, a filled disc with four pin marks when gripping (anchored) |
//! | centre of mass | a quartered black-and-white disc; its path a thin teal line |
//! | floor | a line with the ground shaded below and distance marks with labels in metres |
//! | segment | a line like the floor |

use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use sinew_core::{Creature, MuscleState, Vec2};

use crate::canvas::{Anchor, Canvas, Point, Stroke};
use crate::font;
use crate::scene::Pose;
use crate::style::{self, Rgb, Sizes};

/// The mapping from world metres to picture pixels (uniform scale, y up in the world).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Pixels per metre, `> 0`.
    pub scale: f64,
    /// World x at the picture's left edge, m.
    pub left: f64,
    /// World y at the picture's top edge, m.
    pub top: f64,
}

impl View {
    /// The pixel position of a world point.
    #[must_use]
    pub fn px(&self, v: Vec2) -> Point {
        (
            (v.x - self.left) * self.scale,
            (self.top - v.y) * self.scale,
        )
    }

    /// The pixel row of world height `y`.
    #[must_use]
    pub fn py(&self, y: f64) -> f64 {
        (self.top - y) * self.scale
    }

    /// The world x of pixel column `x`.
    #[must_use]
    pub fn world_x(&self, x: f64) -> f64 {
        self.left + x / self.scale
    }
}

/// Draws the ground below the floor (or the terrain's solid ground), the
/// surface line, distance marks and the world's segments.
pub fn world(canvas: &mut dyn Canvas, creature: &Creature, view: &View, sizes: &Sizes) {
    let (w, h) = (f64::from(canvas.width()), f64::from(canvas.height()));
    let ground = creature.world().ground;
    let floor = view.py(ground);
    if let Some(profile) = creature.world().ground_profile() {
        let outline: Vec<Point> = profile
            .outline(view.world_x(-2.0), view.world_x(w + 2.0))
            .into_iter()
            .map(|v| view.px(v))
            .map(|(x, y)| (x, y.clamp(-4.0, h + 4.0)))
            .collect();
        let mut solid = outline.clone();
        solid.extend([(w + 2.0, h + 4.0), (-2.0, h + 4.0)]);
        canvas.polygon("ground", &solid, style::GROUND);
        canvas.polyline(
            "floor",
            &outline,
            &Stroke::solid(style::SURFACE, sizes.surface),
        );
        if (0.0..h).contains(&floor) {
            distance_marks(canvas, view, floor, sizes);
        }
    } else if floor < h {
        let top = floor.max(0.0);
        canvas.rect("ground", (0.0, top), (w, h - top), style::GROUND, 1.0);
        if floor >= 0.0 {
            canvas.line(
                "floor",
                (0.0, floor),
                (w, floor),
                &Stroke::solid(style::SURFACE, sizes.surface),
            );
            distance_marks(canvas, view, floor, sizes);
        }
    }
    for s in &creature.world().segments {
        canvas.line(
            "segment",
            view.px(s.from),
            view.px(s.to),
            &Stroke::solid(style::SURFACE, sizes.surface * 1.6),
        );
    }
}

/// The spacing of labelled distance marks: the first of 0.1, 0.2, 0.5, 1, 2, 5, 10, … m whose
/// labels are at least `min_px` pixels apart.
#[must_use]
pub fn mark_spacing(scale: f64, min_px: f64) -> f64 {
    let mut step = 0.1;
    for _ in 0..12 {
        for m in [1.0, 2.0, 5.0] {
            if step * m * scale >= min_px {
                return step * m;
            }
        }
        step *= 10.0;
    }
    step
}

/// A distance label: `0 m`, `0.5 m`, `-1 m`, `2 m` (as few decimals as the spacing needs).
#[must_use]
pub fn distance_label(x: f64, spacing: f64) -> String {
    let decimals = if spacing >= 1.0 - 1e-9 {
        0
    } else if spacing >= 0.1 - 1e-9 {
        1
    } else {
        2
    };
    let s = format!("{x:.decimals$}");
    let s = if s.starts_with('-') && s.trim_start_matches(['-', '0', '.']).is_empty() {
        s[1..].to_owned()
    } else {
        s
    };
    format!("{s} m")
}

fn distance_marks(canvas: &mut dyn Canvas, view: &View, floor: f64, sizes: &Sizes) {
    let w = f64::from(canvas.width());
    let text = sizes.text;
    let label_w = f64::from(font::text_width("-00.0 m", text));
    let spacing = mark_spacing(view.scale, label_w + 14.0 * f64::from(text));
    // Minor marks: five per label where they are at least 6 px apart, else two, else none.
    let minor = [spacing / 5.0, spacing / 2.0]
        .into_iter()
        .find(|m| m * view.scale >= 6.0);
    let tick = Stroke::solid(style::TICK, (sizes.surface * 0.6).max(1.0));
    let (x0, x1) = (view.world_x(0.0), view.world_x(w));
    if let Some(minor) = minor {
        let first = (x0 / minor).floor() as i64;
        let last = (x1 / minor).ceil() as i64;
        for i in first..=last {
            let x = view.px(Vec2::new(i as f64 * minor, 0.0)).0;
            canvas.line(
                "mark",
                (x, floor),
                (x, floor + 3.0 * f64::from(text)),
                &tick,
            );
        }
    }
    let first = (x0 / spacing).floor() as i64;
    let last = (x1 / spacing).ceil() as i64;
    for i in first..=last {
        let xm = i as f64 * spacing;
        let x = view.px(Vec2::new(xm, 0.0)).0;
        canvas.line(
            "mark",
            (x, floor),
            (x, floor + 6.0 * f64::from(text)),
            &tick,
        );
        canvas.text(
            "mark-label",
            (x, floor + 8.0 * f64::from(text)),
            &distance_label(xm, spacing),
            text,
            style::TICK,
            Anchor::Middle,
        );
    }
}

/// The points of a spring's zig-zag from `a` to `b`: straight leads of 15 % at each end and two
/// to six coils of half-width `coil` between them (more on longer springs).
#[must_use]
pub fn zigzag(a: Point, b: Point, coil: f64) -> Vec<Point> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = (dx * dx + dy * dy).sqrt();
    if len.is_nan() || len <= 4.0 * coil.max(0.5) || !len.is_finite() {
        return vec![a, b];
    }
    let (ux, uy) = (dx / len, dy / len);
    let (nx, ny) = (-uy, ux);
    let at = |t: f64, side: f64| {
        (
            a.0 + ux * len * t + nx * side,
            a.1 + uy * len * t + ny * side,
        )
    };
    // About one zig per 2.2 coil widths of the coiled part, 4 to 12, even.
    let zigs = (((0.7 * len) / (2.2 * coil.max(0.5))).floor() as u32).clamp(4, 12) & !1;
    let mut points = vec![a, at(0.15, 0.0)];
    for i in 0..zigs {
        let t = 0.15 + 0.7 * (i as f64 + 0.5) / f64::from(zigs);
        let side = if i % 2 == 0 { coil } else { -coil };
        points.push(at(t, side));
    }
    points.push(at(0.85, 0.0));
    points.push(b);
    points
}

/// Draws one spring from `a` to `b` in the colour of `state`.
pub fn spring(canvas: &mut dyn Canvas, a: Point, b: Point, state: MuscleState, sizes: &Sizes) {
    let class = match state {
        MuscleState::Contracted => "spring contracted",
        MuscleState::Relaxed => "spring relaxed",
        MuscleState::Stretched => "spring stretched",
    };
    canvas.polyline(
        class,
        &zigzag(a, b, sizes.coil),
        &Stroke::solid(style::muscle_color(state), sizes.spring),
    );
}

/// Draws a torsion spring's arc at `b` between the arms to `a` and `c`, radius `r` pixels.
pub fn torsion(
    canvas: &mut dyn Canvas,
    a: Point,
    b: Point,
    c: Point,
    r: f64,
    state: MuscleState,
    sizes: &Sizes,
) {
    let start = (a.1 - b.1).atan2(a.0 - b.0);
    let end = (c.1 - b.1).atan2(c.0 - b.0);
    let mut sweep = end - start;
    while sweep > PI {
        sweep -= 2.0 * PI;
    }
    while sweep <= -PI {
        sweep += 2.0 * PI;
    }
    canvas.arc(
        "torsion",
        b,
        r,
        start,
        sweep,
        &Stroke::solid(style::muscle_color(state), sizes.spring * 1.4),
    );
}

/// How a claw is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClawLook {
    /// Released: a ring.
    Open,
    /// Told to grip but touching nothing yet: a ring with a dot.
    Ready,
    /// Anchored to a surface: a filled disc with pin marks.
    Gripping,
}

/// Draws a claw at `p`.
pub fn claw(canvas: &mut dyn Canvas, p: Point, look: ClawLook, sizes: &Sizes) {
    let r = sizes.claw;
    let ring = Stroke::solid(style::CLAW, (sizes.spring * 1.1).max(1.0));
    match look {
        ClawLook::Open => canvas.circle("claw open", p, r, Some(style::JOINT_FILL), Some(&ring)),
        ClawLook::Ready => {
            canvas.circle("claw ready", p, r, Some(style::JOINT_FILL), Some(&ring));
            canvas.circle("claw ready", p, r * 0.38, Some(style::CLAW), None);
        }
        ClawLook::Gripping => {
            canvas.circle("claw gripping", p, r, Some(style::CLAW), Some(&ring));
            for i in 0..4 {
                let a = FRAC_PI_4 + f64::from(i) * FRAC_PI_2;
                let (c, s) = (a.cos(), a.sin());
                canvas.line(
                    "claw anchor",
                    (p.0 + c * r * 1.25, p.1 + s * r * 1.25),
                    (p.0 + c * r * 1.8, p.1 + s * r * 1.8),
                    &ring,
                );
            }
        }
    }
}

/// Draws the centre-of-mass symbol at `p`: a disc with two dark quarters.
pub fn center_of_mass(canvas: &mut dyn Canvas, p: Point, sizes: &Sizes) {
    let r = sizes.com;
    canvas.circle("com", p, r, Some(style::JOINT_FILL), None);
    canvas.sector("com", p, r, -FRAC_PI_2, FRAC_PI_2, style::COM_DARK);
    canvas.sector("com", p, r, FRAC_PI_2, FRAC_PI_2, style::COM_DARK);
    canvas.circle(
        "com",
        p,
        r,
        None,
        Some(&Stroke::solid(
            style::COM_DARK,
            (sizes.spring * 0.7).max(0.8),
        )),
    );
}

/// Draws the path of the centre of mass through `points` (world metres).
pub fn com_path(canvas: &mut dyn Canvas, points: &[Vec2], view: &View, sizes: &Sizes) {
    if points.len() < 2 {
        return;
    }
    let px: Vec<Point> = points.iter().map(|p| view.px(*p)).collect();
    canvas.polyline("com-path", &px, &Stroke::solid(style::COM_PATH, sizes.path));
}

/// How much of a pose to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Detail {
    /// Everything; springs as zig-zags.
    Full,
    /// A strobe's older pose: springs as thin straight lines in their state's colour, so that
    /// overlapping poses stay readable.
    Ghost,
}

/// Draws one pose: springs, bones, torsion arcs, particles, joints, claws and the centre of mass.
pub fn pose(
    canvas: &mut dyn Canvas,
    creature: &Creature,
    pose: &Pose,
    view: &View,
    sizes: &Sizes,
    detail: Detail,
) {
    let at = |i: usize| pose.positions.get(i).map(|p| view.px(*p));
    for (s, state) in creature.springs().iter().zip(&pose.springs) {
        if let (Some(a), Some(b)) = (at(s.a), at(s.b)) {
            match detail {
                Detail::Full => spring(canvas, a, b, *state, sizes),
                Detail::Ghost => canvas.line(
                    "spring ghost",
                    a,
                    b,
                    &Stroke::solid(style::muscle_color(*state), sizes.spring * 0.6),
                ),
            }
        }
    }
    for b in creature.bones() {
        if let (Some(p), Some(q)) = (at(b.a), at(b.b)) {
            canvas.line("bone", p, q, &Stroke::solid(style::BONE, sizes.bone));
        }
    }
    for (t, state) in creature.torsion_springs().iter().zip(&pose.torsion_springs) {
        let [a, b, c] = t.particles;
        if let (Some(a), Some(b), Some(c)) = (at(a), at(b), at(c)) {
            let arm = dist(a, b).min(dist(b, c));
            let r = (0.25 * arm).clamp(2.0 * sizes.joint, 3.2 * sizes.joint);
            torsion(canvas, a, b, c, r, *state, sizes);
        }
    }
    let n = pose.positions.len();
    let mut is_joint = vec![false; n];
    for j in creature.joints() {
        if let Some(flag) = is_joint.get_mut(j.particles[1]) {
            *flag = true;
        }
    }
    let mut is_claw = vec![false; n];
    for c in creature.claws() {
        if let Some(flag) = is_claw.get_mut(c.particle) {
            *flag = true;
        }
    }
    for i in 0..n {
        let Some(p) = at(i) else { continue };
        if is_claw[i] {
            continue;
        }
        if is_joint[i] {
            canvas.circle(
                "joint",
                p,
                sizes.joint,
                Some(style::JOINT_FILL),
                Some(&Stroke::solid(style::BONE, (sizes.bone * 0.5).max(1.0))),
            );
        } else {
            canvas.circle("particle", p, sizes.particle, Some(style::BONE), None);
        }
    }
    for (i, c) in creature.claws().iter().enumerate() {
        let Some(p) = at(c.particle) else { continue };
        let anchored = pose.claw_anchors.get(i).is_some_and(Option::is_some);
        let sticky = pose.claws_sticky.get(i).copied().unwrap_or(false);
        let look = if anchored {
            ClawLook::Gripping
        } else if sticky {
            ClawLook::Ready
        } else {
            ClawLook::Open
        };
        claw(canvas, p, look, sizes);
    }
    center_of_mass(canvas, view.px(pose.center_of_mass), sizes);
}

fn dist(a: Point, b: Point) -> f64 {
    ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()
}

/// One legend entry: an icon and its words.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LegendItem {
    /// A bone.
    Bone,
    /// A joint ring.
    Joint,
    /// A spring in a state.
    Spring(MuscleState),
    /// A torsion-spring arc.
    Torsion,
    /// A claw.
    Claw(ClawLook),
    /// The centre-of-mass symbol.
    CenterOfMass,
    /// The centre-of-mass path.
    Path,
}

impl LegendItem {
    /// The entry's words.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Bone => "bone",
            Self::Joint => "joint",
            Self::Spring(MuscleState::Contracted) => "contracted",
            Self::Spring(MuscleState::Relaxed) => "relaxed",
            Self::Spring(MuscleState::Stretched) => "stretched",
            Self::Torsion => "torsion spring",
            Self::Claw(ClawLook::Open) => "claw open",
            Self::Claw(ClawLook::Ready) => "claw ready",
            Self::Claw(ClawLook::Gripping) => "claw gripping",
            Self::CenterOfMass => "centre of mass",
            Self::Path => "its path",
        }
    }

    /// Every entry, in legend order.
    #[cfg(test)]
    pub const ALL: [LegendItem; 11] = [
        Self::Bone,
        Self::Joint,
        Self::Spring(MuscleState::Contracted),
        Self::Spring(MuscleState::Relaxed),
        Self::Spring(MuscleState::Stretched),
        Self::Torsion,
        Self::Claw(ClawLook::Open),
        Self::Claw(ClawLook::Ready),
        Self::Claw(ClawLook::Gripping),
        Self::CenterOfMass,
        Self::Path,
    ];
}

/// The legend entries for the parts `creature` has, in legend order.
#[must_use]
pub fn legend_items(creature: &Creature) -> Vec<LegendItem> {
    let mut items = Vec::new();
    if !creature.bones().is_empty() {
        items.push(LegendItem::Bone);
    }
    if !creature.joints().is_empty() {
        items.push(LegendItem::Joint);
    }
    if !creature.springs().is_empty() || !creature.torsion_springs().is_empty() {
        items.push(LegendItem::Spring(MuscleState::Contracted));
        items.push(LegendItem::Spring(MuscleState::Relaxed));
        items.push(LegendItem::Spring(MuscleState::Stretched));
    }
    if !creature.torsion_springs().is_empty() {
        items.push(LegendItem::Torsion);
    }
    if !creature.claws().is_empty() {
        items.push(LegendItem::Claw(ClawLook::Open));
        items.push(LegendItem::Claw(ClawLook::Ready));
        items.push(LegendItem::Claw(ClawLook::Gripping));
    }
    items.push(LegendItem::CenterOfMass);
    items.push(LegendItem::Path);
    items
}

/// Width of a legend icon, pixels.
fn icon_width(sizes: &Sizes) -> f64 {
    (5.0 * sizes.claw).max(14.0)
}

/// Draws one legend icon centred vertically on `y`, starting at `x`.
fn icon(canvas: &mut dyn Canvas, item: LegendItem, x: f64, y: f64, sizes: &Sizes) {
    let w = icon_width(sizes);
    let (a, b) = ((x + 1.0, y), (x + w - 1.0, y));
    let mid = (x + w / 2.0, y);
    match item {
        LegendItem::Bone => canvas.line(
            "legend bone-icon",
            a,
            b,
            &Stroke::solid(style::BONE, sizes.bone),
        ),
        LegendItem::Joint => {
            canvas.line(
                "legend bone-icon",
                a,
                b,
                &Stroke::solid(style::BONE, sizes.bone),
            );
            canvas.circle(
                "legend joint-icon",
                mid,
                sizes.joint,
                Some(style::JOINT_FILL),
                Some(&Stroke::solid(style::BONE, (sizes.bone * 0.5).max(1.0))),
            );
        }
        LegendItem::Spring(state) => canvas.polyline(
            "legend spring-icon",
            &zigzag(a, b, sizes.coil),
            &Stroke::solid(style::muscle_color(state), sizes.spring),
        ),
        LegendItem::Torsion => {
            let r = w * 0.42;
            let c = (x + w * 0.15, y + r * 0.45);
            let bone = Stroke::solid(style::BONE, sizes.bone * 0.8);
            canvas.line("legend bone-icon", c, (x + w - 1.0, c.1), &bone);
            canvas.line("legend bone-icon", c, (c.0 + r * 1.2, c.1 - r * 1.1), &bone);
            canvas.arc(
                "legend torsion-icon",
                c,
                r * 0.8,
                0.0,
                -0.74,
                &Stroke::solid(style::RELAXED, sizes.spring * 1.4),
            );
        }
        LegendItem::Claw(look) => claw(canvas, mid, look, sizes),
        LegendItem::CenterOfMass => center_of_mass(canvas, mid, sizes),
        LegendItem::Path => canvas.line(
            "legend path-icon",
            a,
            b,
            &Stroke::solid(style::COM_PATH, sizes.path),
        ),
    }
}

/// Lays out and draws `items` as a flowing legend inside `x .. x + max_w`, from `top` down, and
/// returns the height used, pixels. With `draw = false` it only measures.
pub fn legend(
    canvas: &mut dyn Canvas,
    items: &[LegendItem],
    x: f64,
    top: f64,
    max_w: f64,
    sizes: &Sizes,
    draw: bool,
) -> f64 {
    let s = f64::from(sizes.text);
    let row_h = (f64::from(font::LINE_HEIGHT) * s).max(sizes.claw * 3.4);
    let gap = 4.0 * s;
    let spacing = 12.0 * s;
    let (mut cx, mut cy) = (x, top);
    for item in items {
        let label = item.label();
        let w = icon_width(sizes) + gap + f64::from(font::text_width(label, sizes.text));
        if cx > x && cx + w > x + max_w {
            cx = x;
            cy += row_h;
        }
        if draw {
            let mid = cy + row_h / 2.0;
            icon(canvas, *item, cx, mid, sizes);
            canvas.text(
                "legend",
                (
                    cx + icon_width(sizes) + gap,
                    mid - f64::from(font::CAP_HEIGHT) * s / 2.0,
                ),
                label,
                sizes.text,
                style::INK,
                Anchor::Start,
            );
        }
        cx += w + spacing;
    }
    cy + row_h - top
}

/// Draws a text panel: a translucent white box behind `lines` (text, colour, font scale) with its
/// top-left corner at (`x`, `top`) for [`Anchor::Start`], or its top-right corner for
/// [`Anchor::End`].
pub fn panel(
    canvas: &mut dyn Canvas,
    x: f64,
    top: f64,
    lines: &[(&str, Rgb, u32)],
    anchor: Anchor,
) {
    let Some(first) = lines.first() else { return };
    let pad = 4.0 * f64::from(first.2.max(1));
    let line_h = |scale: u32| f64::from(font::LINE_HEIGHT * scale.max(1));
    let w = lines
        .iter()
        .map(|(t, _, scale)| f64::from(font::text_width(t, *scale)))
        .fold(0.0, f64::max);
    let last_gap = lines.last().map_or(0.0, |l| 2.0 * f64::from(l.2.max(1)));
    let h: f64 = lines.iter().map(|l| line_h(l.2)).sum::<f64>() - last_gap;
    let left = match anchor {
        Anchor::Start => x,
        Anchor::Middle => x - w / 2.0 - pad,
        Anchor::End => x - w - 2.0 * pad,
    };
    canvas.rect(
        "panel",
        (left, top),
        (w + 2.0 * pad, h + 2.0 * pad),
        style::PANEL,
        0.85,
    );
    let mut y = top + pad;
    for (text, color, scale) in lines {
        canvas.text("hud", (left + pad, y), text, *scale, *color, Anchor::Start);
        y += line_h(*scale);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mark_spacing_picks_round_numbers() {
        assert_eq!(mark_spacing(100.0, 60.0), 1.0);
        assert_eq!(mark_spacing(200.0, 60.0), 0.5);
        assert!((mark_spacing(1000.0, 60.0) - 0.1).abs() < 1e-12);
        assert_eq!(mark_spacing(10.0, 60.0), 10.0);
    }

    #[test]
    fn distance_labels_are_short() {
        assert_eq!(distance_label(1.0, 1.0), "1 m");
        assert_eq!(distance_label(1.5, 0.5), "1.5 m");
        assert_eq!(distance_label(-0.0, 0.5), "0.0 m");
        assert_eq!(distance_label(-2.0, 1.0), "-2 m");
    }

    #[test]
    fn zigzag_spans_its_ends() {
        let z = zigzag((0.0, 0.0), (200.0, 0.0), 3.0);
        assert_eq!(z.first(), Some(&(0.0, 0.0)));
        assert_eq!(z.last(), Some(&(200.0, 0.0)));
        assert_eq!(z.len(), 16, "12 zigs on a long spring");
        assert_eq!(
            zigzag((0.0, 0.0), (30.0, 0.0), 3.0).len(),
            8,
            "4 on a short one"
        );
        assert!(z.iter().all(|p| p.1.abs() <= 3.0 + 1e-9));
        assert_eq!(
            zigzag((0.0, 0.0), (1.0, 0.0), 3.0).len(),
            2,
            "too short to coil"
        );
    }
}
