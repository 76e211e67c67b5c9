//! Ground contact: a particle found inside a terrain's solid ground is
//! pushed out to the nearest point of its surface, with the depth and the
//! outward normal that friction uses. The geometry
//! (heights, nearest points) is the profile's (`terrain/profile.rs`).

use crate::terrain::GroundProfile;
use crate::vec2::Vec2;

/// A point pushed out of the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct GroundContact {
    /// Where the point goes: the nearest point of the profile, m.
    pub point: Vec2,
    /// How far it moved, m, `> 0`.
    pub depth: f64,
    /// Unit direction it moved in: the surface's outward normal there.
    pub normal: Vec2,
}

/// `p` pushed out of the ground, or `None` when it is not inside.
pub(crate) fn ground_contact(ground: &GroundProfile, p: Vec2) -> Option<GroundContact> {
    if ground.surely_above(p) {
        return None;
    }
    let (surface, edge) = ground.height_and_edge(p.x);
    if p.y >= surface {
        return None;
    }
    // The surface straight above is at most `surface − p.y` away, so no
    // nearer point lies outside that reach.
    let (point, d2) = ground.nearest(p, surface - p.y, edge);
    let depth = d2.sqrt();
    if depth > 0.0 {
        Some(GroundContact {
            point,
            depth,
            normal: (point - p) * (1.0 / depth),
        })
    } else {
        None
    }
}
