//! The physics kernels: what one spring, one particle's Verlet step, one
//! bone, one floor or segment contact and one particle's friction do, written once for
//! [`Real`], so the scalar step (`simulation.rs`, with `f64`) and the vector
//! lanes (`lanes.rs`, with [`LaneF64`], eight simulations at once) run the
//! same IEEE-754 operations in the same order and give the same bits. The
//! joint-limit test is [`JointConstraint::contains`](super::model::JointConstraint::contains),
//! and the terrain's contact is `ground_contact.rs`.
//!
//! Each kernel returns what changed and leaves the writing to its driver,
//! which knows its layout (interleaved [`Vec2`]s, or structure-of-arrays
//! lanes) and, for the scalar step, may skip work a branch makes useless.
//!
//! Two kernels are scalar only, [`torsion_forces`] and [`joint_correction`]:
//! both need `atan2`, which has no vector form in `libm`, and a joint
//! outside its limits is rare. The lanes call them lane by lane.

use super::model::{AngularMuscle, EPSILON_LENGTH, JointConstraint, LinearMuscle, Surface};
#[cfg(doc)]
use super::real::LaneF64;
use super::real::Real;
use crate::vec2::{Vec2, wrap_angle};

/// A point or vector as its two coordinates (`f64`s, or lanes of them).
pub(super) type Xy<R> = [R; 2];

/// `value` clamped to `[-cap, cap]`, keeping its exact bits inside (and NaN as NaN).
#[inline(always)]
pub(super) fn cap<R: Real>(value: R, cap: R) -> R {
    let below = R::select(value.lt(-cap), -cap, value);
    R::select(value.gt(cap), cap, below)
}

/// `value` moved towards `target` by at most `rate` (`rate >= 0`), landing
/// on `target`'s exact bits once within reach: a muscle's natural length or
/// angle at the start of a step.
#[inline(always)]
pub(super) fn move_towards<R: Real>(value: R, target: R, rate: R) -> R {
    let up = value + rate;
    let down = value - rate;
    let rising = R::select(up.lt(target), up, target);
    let falling = R::select(down.gt(target), down, target);
    R::select(value.lt(target), rising, falling)
}

/// What one spring does this step.
#[derive(Clone, Copy)]
pub(super) struct SpringPull<R: Real> {
    /// Its length, m.
    pub(super) len: R,
    /// `false` where it is too short to have a direction: it then pulls nothing.
    pub(super) acts: R::Mask,
    /// The axial force after its cap, N (positive pushes the ends apart);
    /// meaningful where it `acts`.
    pub(super) magnitude: R,
    /// The force on its end `b` (its end `a` gets the opposite), N; meaningful where it `acts`.
    pub(super) on_b: Xy<R>,
}

/// Spring `s` between `a` and `b` (positions now, `qa` and `qb` a step ago)
/// with natural length `natural`: Hooke's force plus damping of the speed
/// along it, capped.
#[inline(always)]
pub(super) fn spring_pull<R: Real>(
    [a, b]: [Xy<R>; 2],
    [qa, qb]: [Xy<R>; 2],
    natural: R,
    s: &LinearMuscle,
    inv_dt: f64,
) -> SpringPull<R> {
    let dx = b[0] - a[0];
    let dy = b[1] - a[1];
    let len = (dx * dx + dy * dy).sqrt();
    let acts = !len.lt(R::splat(EPSILON_LENGTH));
    let inv_len = R::splat(1.0) / len;
    let (nx, ny) = (dx * inv_len, dy * inv_len);
    let rel_x = (b[0] - qb[0]) - (a[0] - qa[0]);
    let rel_y = (b[1] - qb[1]) - (a[1] - qa[1]);
    let rel_v = (rel_x * nx + rel_y * ny) * R::splat(inv_dt);
    let raw = R::splat(s.stiffness) * (natural - len) - R::splat(s.damping) * rel_v;
    let magnitude = cap(raw, R::splat(s.max_force));
    SpringPull {
        len,
        acts,
        magnitude,
        on_b: [nx * magnitude, ny * magnitude],
    }
}

/// One coordinate after a position-Verlet step: from `x` (and `prev` a step
/// ago), keeping `keep` of the velocity, with `force` times `scale`
/// (`inv_mass × dt²`, or half of it on the first step).
#[inline(always)]
pub(super) fn verlet<R: Real>(x: R, prev: R, force: R, scale: R, keep: R) -> R {
    x + (x - prev) * keep + force * scale
}

/// A bone's ends `a` and `b` after one relaxation, with their weights
/// (inverse masses, 0 when anchored) and the weights' sum, which must not
/// be 0. Jakobsen's square-root-free projection: the correction factor
/// `(d² − r²)/(d² + r²)` replaces the exact `1 − r/|d|`. Both are 0 exactly
/// when `|d| = r`, so the fixed point the passes converge to is the same;
/// they differ by `O(ε²)` for a bone stretched by a fraction `ε`, which only
/// changes how fast the passes converge, not where. It saves a square root
/// per bone per pass.
#[inline(always)]
pub(super) fn bone_ends<R: Real>(
    [a, b]: [Xy<R>; 2],
    [wa, wb, wsum]: [R; 3],
    rest2: R,
) -> [Xy<R>; 2] {
    let dx = b[0] - a[0];
    let dy = b[1] - a[1];
    let d2 = dx * dx + dy * dy;
    let k = (d2 - rest2) / ((d2 + rest2) * wsum);
    let (ka, kb) = (wa * k, wb * k);
    [
        [a[0] + dx * ka, a[1] + dy * ka],
        [b[0] - dx * kb, b[1] - dy * kb],
    ]
}

/// Where Coulomb friction leaves a particle at `p` (at `q` a step ago)
/// pushed out along the unit normal `n` with friction `limit` (`μ × push`):
/// its tangential motion of the step cancelled if it is at most `limit`
/// (static), else shortened by `limit` (kinetic).
#[inline(always)]
pub(super) fn friction_slip<R: Real>(p: Xy<R>, q: Xy<R>, n: Xy<R>, limit: R) -> Xy<R> {
    let mx = p[0] - q[0];
    let my = p[1] - q[1];
    let along = mx * n[0] + my * n[1];
    let tx = mx - n[0] * along;
    let ty = my - n[1] * along;
    let slide = (tx * tx + ty * ty).sqrt();
    let sticks = slide.le(limit);
    let fraction = limit / slide;
    [
        R::select(sticks, p[0] - tx, p[0] - tx * fraction),
        R::select(sticks, p[1] - ty, p[1] - ty * fraction),
    ]
}

/// How the flat floor at height `ground` pushes a particle at height `y`:
/// `(hits, depth)`, `hits` where it is below the floor, by `depth`, m, straight up.
#[inline(always)]
pub(super) fn floor_push<R: Real>(y: R, ground: R) -> (R::Mask, R) {
    (y.lt(ground), ground - y)
}

/// How a segment pushes a particle.
#[derive(Clone, Copy)]
pub(super) struct SurfacePush<R: Real> {
    /// `true` where the particle is beside the segment and on its far side.
    pub(super) hits: R::Mask,
    /// How far it is pushed, m (`> 0` where it `hits`).
    pub(super) depth: R,
    /// The unit normal it is pushed along (towards the side it came from).
    pub(super) normal: Xy<R>,
}

/// How `surface` pushes a particle at `p` that was on `side` (+1 or −1) of it.
#[inline(always)]
pub(super) fn surface_push<R: Real>(p: Xy<R>, surface: &Surface, side: R) -> SurfacePush<R> {
    let rel_x = p[0] - R::splat(surface.from.x);
    let rel_y = p[1] - R::splat(surface.from.y);
    let t = (rel_x * R::splat(surface.dir.x) + rel_y * R::splat(surface.dir.y))
        * R::splat(surface.inv_len2);
    let within = t.ge(R::splat(0.0)) & t.le(R::splat(1.0));
    let depth = -(rel_x * R::splat(surface.normal.x) + rel_y * R::splat(surface.normal.y)) * side;
    SurfacePush {
        hits: within & depth.gt(R::splat(0.0)),
        depth,
        normal: [
            R::splat(surface.normal.x) * side,
            R::splat(surface.normal.y) * side,
        ],
    }
}

/// What one torsion spring does in one step.
pub(super) struct TorsionEffect {
    /// The bend, radians (0 when an arm is degenerate).
    pub(super) angle: f64,
    /// The torque after the cap, N·m (0 when an arm is degenerate).
    pub(super) torque: f64,
    /// The forces on particles `a`, `b` and `c`; `None` when an arm is degenerate.
    pub(super) forces: Option<[Vec2; 3]>,
}

/// What torsion spring `t` with natural angle `natural` does to its
/// particles `a`, `b` and `c`, given their positions now and one step ago.
/// Shared by the scalar step and the vector lanes.
pub(super) fn torsion_forces(
    t: &AngularMuscle,
    natural: f64,
    [pa, pb, pc]: [Vec2; 3],
    [qa, qb, qc]: [Vec2; 3],
    inv_dt: f64,
) -> TorsionEffect {
    let Some((theta, ga, gb, gc)) = angle_gradients(pa, pb, pc) else {
        return TorsionEffect {
            angle: 0.0,
            torque: 0.0,
            forces: None,
        };
    };
    let rate = (ga.dot(pa - qa) + gb.dot(pb - qb) + gc.dot(pc - qc)) * inv_dt;
    let torque = cap(
        t.stiffness * wrap_angle(natural - theta) - t.damping * rate,
        t.max_torque,
    );
    TorsionEffect {
        angle: theta,
        torque,
        forces: Some([ga * torque, gb * torque, gc * torque]),
    }
}

/// The moves of particles `a`, `b` and `c` that bring a joint whose bend is
/// outside its limits to the nearer limit, given their positions and
/// weights (inverse masses, 0 when anchored); `None` when no move is
/// possible (a degenerate arm, or all three anchored). Shared by
/// the scalar step and the vector lanes, which call it for the lanes whose
/// bend is outside.
pub(super) fn joint_correction(
    j: &JointConstraint,
    [pa, pb, pc]: [Vec2; 3],
    [wa, wb, wc]: [f64; 3],
) -> Option<[Vec2; 3]> {
    let (theta, ga, gb, gc) = angle_gradients(pa, pb, pc)?;
    // Distance to each limit the short way round; move to the nearer one.
    let to_min = wrap_angle(theta - j.min);
    let to_max = wrap_angle(theta - j.max);
    let error = if to_min.abs() < to_max.abs() {
        to_min
    } else {
        to_max
    };
    let denom = wa * ga.length_squared() + wb * gb.length_squared() + wc * gc.length_squared();
    if denom < EPSILON_LENGTH {
        return None;
    }
    let lambda = -error / denom;
    Some([ga * (wa * lambda), gb * (wb * lambda), gc * (wc * lambda)])
}

/// The bend angle `θ` at `b` and its gradients with respect to `a`, `b` and `c`.
///
/// `θ = angle(c − b) − angle(b − a)`, so `∂θ/∂a = ⊥(b − a)/|b − a|²`,
/// `∂θ/∂c = ⊥(c − b)/|c − b|²`, and `∂θ/∂b = −∂θ/∂a − ∂θ/∂c` (the three sum
/// to zero, so forces along them carry no net force). `None` when an arm is
/// degenerate.
fn angle_gradients(a: Vec2, b: Vec2, c: Vec2) -> Option<(f64, Vec2, Vec2, Vec2)> {
    let d1 = b - a;
    let d2 = c - b;
    let l1 = d1.length_squared();
    let l2 = d2.length_squared();
    if l1 < EPSILON_LENGTH || l2 < EPSILON_LENGTH {
        return None;
    }
    let theta = libm::atan2(d1.cross(d2), d1.dot(d2));
    let ga = d1.perp() * (1.0 / l1);
    let gc = d2.perp() * (1.0 / l2);
    let gb = -(ga + gc);
    Some((theta, ga, gb, gc))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::real::{LANE_WIDTH, LaneF64};

    /// Eight scalar cases as lanes, and each lane's scalar answer beside the lanes' answer.
    fn lanes(values: [f64; LANE_WIDTH]) -> LaneF64 {
        LaneF64(values)
    }

    /// Numbers of many signs and sizes, a zero of each sign and a NaN, by lane.
    const SPREAD: [[f64; LANE_WIDTH]; 4] = [
        [-3.5, -0.0, 0.0, 1e-13, 0.7, 2.0, 1e9, f64::NAN],
        [1.25, -2.0, 0.5, -1e-3, 0.7, -7.0, 3.0, 0.1],
        [0.0, 4.0, -0.25, 2.5, -0.7, 1e-12, -1e9, 5.0],
        [2.0, 0.5, 1.5, 0.0, 0.7, 3.0, f64::INFINITY, 1.0],
    ];

    /// A number's bits, with every NaN as one: IEEE-754 leaves the sign and
    /// payload of a NaN that an invalid operation makes to the hardware (and
    /// to constant folding), and a NaN ends a simulation as unstable whatever
    /// its bits.
    fn bits(x: f64) -> u64 {
        if x.is_nan() {
            f64::NAN.to_bits()
        } else {
            x.to_bits()
        }
    }

    fn same_bits(lane: LaneF64, scalar: impl Fn(usize) -> f64, what: &str) {
        for i in 0..LANE_WIDTH {
            assert_eq!(bits(lane.0[i]), bits(scalar(i)), "{what}, lane {i}");
        }
    }

    #[test]
    fn cap_clamps_both_ways_and_keeps_the_bits_inside() {
        assert_eq!(cap(5.0, 2.0), 2.0);
        assert_eq!(cap(-5.0, 2.0), -2.0);
        assert_eq!(cap(1.5, 2.0), 1.5);
        assert_eq!(cap(-0.0, 2.0).to_bits(), (-0.0f64).to_bits());
        assert!(cap(f64::NAN, 2.0).is_nan());
        assert_eq!(cap(-1e300, f64::INFINITY), -1e300);
        let [v, c, ..] = SPREAD;
        let c = c.map(f64::abs);
        same_bits(cap(lanes(v), lanes(c)), |i| cap(v[i], c[i]), "cap");
    }

    #[test]
    fn move_towards_steps_by_the_rate_and_lands_on_the_target() {
        assert_eq!(move_towards(1.0, 2.0, 0.25), 1.25);
        assert_eq!(move_towards(1.0, 0.0, 0.25), 0.75);
        assert_eq!(move_towards(1.9, 2.0, 0.25), 2.0);
        assert_eq!(move_towards(0.1, 0.0, 0.25), 0.0);
        assert_eq!(move_towards(0.5, 2.0, f64::INFINITY), 2.0);
        assert_eq!(move_towards(2.0, 2.0, 0.25), 2.0);
        let [v, t, r, _] = SPREAD;
        let r = r.map(f64::abs);
        same_bits(
            move_towards(lanes(v), lanes(t), lanes(r)),
            |i| move_towards(v[i], t[i], r[i]),
            "move_towards",
        );
    }

    fn spring(max_force: f64) -> LinearMuscle {
        LinearMuscle {
            a: 0,
            b: 1,
            stiffness: 100.0,
            damping: 2.0,
            lengths: [0.5, 1.0, 2.0],
            rate: f64::INFINITY,
            max_force,
        }
    }

    #[test]
    fn a_spring_pulls_along_itself_by_hooke_and_damping_within_its_cap() {
        // 1 m apart along x, natural 0.5 m, the ends closing at 0.5 m per step of 0.01 s.
        let pull = spring_pull(
            [[0.0, 0.0], [1.0, 0.0]],
            [[-0.25, 0.0], [1.25, 0.0]],
            0.5,
            &spring(f64::INFINITY),
            100.0,
        );
        assert!(pull.acts);
        assert_eq!(pull.len, 1.0);
        // 100·(0.5 − 1) − 2·(−50) = 50: the damping of the closing wins, pushing b away.
        assert_eq!(pull.magnitude, 50.0);
        assert_eq!(pull.on_b, [50.0, 0.0]);
        let capped = spring_pull(
            [[0.0, 0.0], [0.0, 3.0]],
            [[0.0, 0.0], [0.0, 3.0]],
            1.0,
            &spring(50.0),
            100.0,
        );
        assert_eq!((capped.magnitude, capped.on_b), (-50.0, [0.0, -50.0]));
        let pushed = spring_pull(
            [[0.0, 0.0], [0.0, 0.1]],
            [[0.0, 0.0], [0.0, 0.1]],
            1.0,
            &spring(50.0),
            100.0,
        );
        assert_eq!(
            pushed.magnitude, 50.0,
            "compressed: the cap holds the other way too"
        );
        let too_short = spring_pull([[1.0, 1.0]; 2], [[1.0, 1.0]; 2], 1.0, &spring(50.0), 100.0);
        assert!(!too_short.acts);
    }

    #[test]
    fn every_kernel_gives_each_lane_the_scalar_bits() {
        let [a, b, c, d] = SPREAD;
        let (la, lb, lc, ld) = (lanes(a), lanes(b), lanes(c), lanes(d));
        let s = spring(40.0);
        let lane_pull = spring_pull([[la, lb], [lc, ld]], [[lb, la], [ld, lc]], lb, &s, 500.0);
        for i in 0..LANE_WIDTH {
            let one = spring_pull(
                [[a[i], b[i]], [c[i], d[i]]],
                [[b[i], a[i]], [d[i], c[i]]],
                b[i],
                &s,
                500.0,
            );
            assert_eq!(lane_pull.acts.lane(i), one.acts, "acts, lane {i}");
            assert_eq!(bits(lane_pull.len.0[i]), bits(one.len), "len, lane {i}");
            if one.acts {
                assert_eq!(bits(lane_pull.magnitude.0[i]), bits(one.magnitude));
                assert_eq!(bits(lane_pull.on_b[0].0[i]), bits(one.on_b[0]));
                assert_eq!(bits(lane_pull.on_b[1].0[i]), bits(one.on_b[1]));
            }
        }
        let keep = lanes([0.999; LANE_WIDTH]);
        same_bits(
            verlet(la, lb, lc, ld, keep),
            |i| verlet(a[i], b[i], c[i], d[i], 0.999),
            "verlet",
        );
        let w = d.map(|x| x.abs() + 0.5);
        let lw = lanes(w);
        let [[xa, ya], [xb, yb]] = bone_ends([[la, lb], [lc, ld]], [lw, lw, lw + lw], la * la);
        for i in 0..LANE_WIDTH {
            let one = bone_ends(
                [[a[i], b[i]], [c[i], d[i]]],
                [w[i], w[i], w[i] + w[i]],
                a[i] * a[i],
            );
            assert_eq!(
                [xa.0[i], ya.0[i], xb.0[i], yb.0[i]].map(bits),
                [one[0][0], one[0][1], one[1][0], one[1][1]].map(bits),
                "bone, lane {i}"
            );
        }
        let n = [lanes([0.6; LANE_WIDTH]), lanes([0.8; LANE_WIDTH])];
        let limit = lanes(w.map(|x| x * 0.01));
        let [fx, fy] = friction_slip([la, lb], [lc, ld], n, limit);
        for i in 0..LANE_WIDTH {
            let one = friction_slip([a[i], b[i]], [c[i], d[i]], [0.6, 0.8], w[i] * 0.01);
            assert_eq!(
                [bits(fx.0[i]), bits(fy.0[i])],
                one.map(bits),
                "friction, lane {i}"
            );
        }
        let (under, depth) = floor_push(la, lb);
        for i in 0..LANE_WIDTH {
            assert_eq!(under.lane(i), floor_push(a[i], b[i]).0, "floor, lane {i}");
            assert_eq!(bits(depth.0[i]), bits(floor_push(a[i], b[i]).1));
        }
        let surface = segment([0.0, 0.0], [2.0, 1.0]);
        let side = lanes([1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0]);
        let push = surface_push([la, lb], &surface, side);
        for i in 0..LANE_WIDTH {
            let one = surface_push([a[i], b[i]], &surface, side.0[i]);
            assert_eq!(push.hits.lane(i), one.hits, "surface, lane {i}");
            assert_eq!(bits(push.depth.0[i]), bits(one.depth));
            assert_eq!(push.normal.map(|v| bits(v.0[i])), one.normal.map(bits));
        }
    }

    #[test]
    fn friction_holds_a_slow_slide_and_shortens_a_fast_one() {
        // The floor's normal is up: a move of (0.25, −0.25) slides 0.25 along it.
        let held = friction_slip([1.25, -0.25], [1.0, 0.0], [0.0, 1.0], 0.5);
        assert_eq!(held, [1.0, -0.25]);
        let slid = friction_slip([1.25, -0.25], [1.0, 0.0], [0.0, 1.0], 0.125);
        assert_eq!(slid, [1.125, -0.25]);
        assert_eq!(
            friction_slip([1.5, 0.0], [1.0, 0.0], [0.0, 1.0], 0.5),
            [1.0, 0.0]
        );
    }

    fn segment(from: [f64; 2], to: [f64; 2]) -> Surface {
        let from = Vec2::new(from[0], from[1]);
        let dir = Vec2::new(to[0], to[1]) - from;
        Surface {
            from,
            dir,
            inv_len2: 1.0 / dir.length_squared(),
            normal: dir.perp() * (1.0 / dir.length()),
            friction: 0.5,
        }
    }

    #[test]
    fn a_segment_pushes_only_beside_it_and_only_from_the_far_side() {
        let floor = segment([0.0, 0.0], [2.0, 0.0]);
        // Normal up (left of from → to); a particle that was above (side +1) and is now 5 cm under.
        let hit = surface_push([1.0, -0.05], &floor, 1.0);
        assert!(hit.hits);
        assert!((hit.depth - 0.05).abs() < 1e-15);
        assert_eq!(hit.normal, [0.0, 1.0]);
        assert!(
            !surface_push([1.0, 0.05], &floor, 1.0).hits,
            "still on its side"
        );
        assert!(
            !surface_push([2.5, -0.05], &floor, 1.0).hits,
            "past the end"
        );
        assert!(
            !surface_push([-0.5, -0.05], &floor, 1.0).hits,
            "before the start"
        );
        assert!(
            surface_push([2.0, -0.05], &floor, 1.0).hits,
            "at the end itself"
        );
        let from_below = surface_push([1.0, 0.05], &floor, -1.0);
        assert!(from_below.hits);
        assert_eq!(from_below.normal, [0.0, -1.0]);
        // A ramp from (0, 0) to (1, 1): beside it is along its slope, not along x.
        let ramp = segment([0.0, 0.0], [1.0, 1.0]);
        assert!(
            surface_push([0.9, 0.8], &ramp, 1.0).hits,
            "under the ramp near its top"
        );
        assert!(!surface_push([1.3, 1.2], &ramp, 1.0).hits, "past its top");
        assert!(
            !surface_push([0.9, 0.8], &ramp, -1.0).hits,
            "on the side it came from"
        );
        assert_eq!(floor_push(-0.25, 0.0), (true, 0.25));
        assert!(!floor_push(0.0, 0.0).0);
    }

    #[test]
    fn a_bone_is_restored_to_its_length_by_its_ends_weights() {
        // 2 m apart, rest 1 m, equal weights: both ends move, the bone shortens.
        let [a, b] = bone_ends([[0.0, 0.0], [2.0, 0.0]], [1.0, 1.0, 2.0], 1.0);
        assert!(a[0] > 0.0 && b[0] < 2.0 && (a[0] - (2.0 - b[0])).abs() < 1e-15);
        // One end anchored (weight 0): only the other moves.
        let [a, b] = bone_ends([[0.0, 0.0], [2.0, 0.0]], [0.0, 1.0, 1.0], 1.0);
        assert_eq!(a, [0.0, 0.0]);
        assert_eq!(
            b,
            [0.8, 0.0],
            "the square-root-free factor (4 − 1)/(4 + 1) of the 2 m"
        );
        // At its length it stays.
        assert_eq!(
            bone_ends([[0.0, 0.0], [0.0, 1.0]], [1.0, 1.0, 2.0], 1.0),
            [[0.0, 0.0], [0.0, 1.0]]
        );
        assert_eq!(verlet(1.0, 0.5, 2.0, 0.25, 1.0), 2.0);
        assert_eq!(verlet(1.0, 0.5, 0.0, 0.25, 0.5), 1.25);
    }
}
