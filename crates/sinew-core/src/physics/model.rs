//! The fixed part of a simulation ([`Model`]): world constants, masses,
//! constraints, muscles and surfaces, built once from a creature and shared
//! by every clone of its simulation and by the vector lanes.

#[cfg(doc)]
use super::real::LaneF64;
use super::real::Real;
use crate::creature::Creature;
use crate::terrain::GroundProfile;
use crate::vec2::Vec2;

/// A particle farther than this from the origin (m) makes the simulation unstable.
pub const MAX_COORDINATE: f64 = 1.0e6;
/// A particle faster than this (m/s) makes the simulation unstable.
pub const MAX_SPEED: f64 = 1.0e3;
/// Lengths below this (m) are treated as degenerate and skipped by constraints and forces.
pub(super) const EPSILON_LENGTH: f64 = 1.0e-12;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct BoneConstraint {
    pub(super) a: usize,
    pub(super) b: usize,
    /// Rest length squared, m².
    pub(super) rest2: f64,
    /// The inverse masses of `a` and `b` and their sum, 1/kg: the ends'
    /// weights while neither is anchored, which the vector lanes use
    /// instead of reading the weights (the same numbers, fewer loads).
    pub(super) free_weights: [f64; 2],
    pub(super) free_weight_sum: f64,
}

/// A joint limit, with the allowed range also stored as a cone (mid-angle
/// direction and the cosine of the half-width) so the common case, a bend
/// inside its limits, is decided with a few multiplications instead of an
/// `atan2`. The angle itself is computed only when the limit is violated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct JointConstraint {
    pub(super) a: usize,
    pub(super) b: usize,
    pub(super) c: usize,
    /// The limits, radians.
    pub(super) min: f64,
    pub(super) max: f64,
    pub(super) cos_mid: f64,
    pub(super) sin_mid: f64,
    pub(super) cos_half: f64,
}

impl JointConstraint {
    fn new(particles: [usize; 3], min: f64, max: f64) -> Self {
        let mid = 0.5 * (min + max);
        let half = 0.5 * (max - min);
        Self {
            a: particles[0],
            b: particles[1],
            c: particles[2],
            min,
            max,
            cos_mid: libm::cos(mid),
            sin_mid: libm::sin(mid),
            cos_half: libm::cos(half),
        }
    }

    /// `true` when the bend whose (cosine, sine) direction is `(dot, cross)`
    /// (unnormalised) lies within the limits: `cos(θ − mid) >= cos(half)`,
    /// tested without a square root by comparing squares with signs. The
    /// joint-limit kernel of both steps: per lane for [`LaneF64`].
    #[inline(always)]
    pub(super) fn contains<R: Real>(&self, dot: R, cross: R) -> R::Mask {
        let proj = dot * R::splat(self.cos_mid) + cross * R::splat(self.sin_mid);
        let r2 = dot * dot + cross * cross;
        let bound2 = R::splat(self.cos_half * self.cos_half) * r2;
        let proj2 = proj * proj;
        let ahead = proj.ge(R::splat(0.0));
        if self.cos_half >= 0.0 {
            ahead & proj2.ge(bound2)
        } else {
            ahead | proj2.le(bound2)
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct LinearMuscle {
    pub(super) a: usize,
    pub(super) b: usize,
    pub(super) stiffness: f64,
    pub(super) damping: f64,
    /// Natural length per state, indexed by `MuscleState::code()`.
    pub(super) lengths: [f64; 3],
    /// Largest change of the natural length in one step, m (`∞`: instant).
    pub(super) rate: f64,
    /// Force cap, N (`∞`: none).
    pub(super) max_force: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct AngularMuscle {
    pub(super) a: usize,
    pub(super) b: usize,
    pub(super) c: usize,
    pub(super) stiffness: f64,
    pub(super) damping: f64,
    /// Natural angle per state, indexed by `MuscleState::code()`.
    pub(super) angles: [f64; 3],
    /// Largest change of the natural angle in one step, radians (`∞`: instant).
    pub(super) rate: f64,
    /// Torque cap, N·m (`∞`: none).
    pub(super) max_torque: f64,
    /// `1 / shorter rest arm`, 1/m: the force at the end of that arm per
    /// unit torque (the motion measures' peak muscle force).
    pub(super) inv_arm: f64,
}

/// How far a muscle's natural length or angle may move in one step of `dt`
/// s: a full relaxed-to-contracted change (`contracted` from `relaxed`, or
/// the relaxed-to-stretched one when those two are equal) in
/// `contraction_time` s. Infinite for `contraction_time = 0`, the paper's
/// instant switch.
fn muscle_rate([contracted, relaxed, stretched]: [f64; 3], contraction_time: f64, dt: f64) -> f64 {
    if contraction_time == 0.0 {
        return f64::INFINITY;
    }
    let full = if contracted == relaxed {
        (stretched - relaxed).abs()
    } else {
        (relaxed - contracted).abs()
    };
    full * dt / contraction_time
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Surface {
    pub(super) from: Vec2,
    pub(super) dir: Vec2,
    pub(super) inv_len2: f64,
    /// Unit normal, counter-clockwise of `dir` (the segment's "left" side).
    pub(super) normal: Vec2,
    pub(super) friction: f64,
}

/// The fixed part of a simulation: everything a step reads that never
/// changes during a run (world constants, masses, constraints, muscles and
/// surfaces).
///
/// Shared behind an `Arc` by every clone of a [`Simulation`], so
/// [`Simulation::step_together`] can tell with one pointer comparison that
/// its lanes simulate the same creature and may share one copy of it.
#[derive(Debug, PartialEq)]
pub(super) struct Model {
    pub(super) iterations: u32,
    /// Step length, s.
    pub(super) dt: f64,
    pub(super) dt2: f64,
    /// Physics frequency, Hz (`1/dt`).
    pub(super) inv_dt: f64,
    /// Fraction of velocity kept per step after air damping, `e^(−c·dt)`.
    pub(super) velocity_keep: f64,
    pub(super) gravity: Vec2,
    pub(super) ground: f64,
    /// The terrain's solid ground; `None`: the flat floor at `ground`.
    pub(super) terrain: Option<GroundProfile>,
    pub(super) friction: f64,
    pub(super) grip_distance: f64,
    pub(super) total_mass: f64,
    pub(super) initial: Vec<Vec2>,
    /// `mᵢ·(xᵢ⁰ − c₀)` of each particle, `xᵢ⁰` its starting position and
    /// `c₀` the starting centre of mass: the weights of the body's best-fit
    /// rotation (`rotation_sums` in `simulation.rs`).
    pub(super) arms: Vec<Vec2>,
    pub(super) mass: Vec<f64>,
    pub(super) inv_mass: Vec<f64>,
    pub(super) bones: Vec<BoneConstraint>,
    pub(super) joints: Vec<JointConstraint>,
    pub(super) springs: Vec<LinearMuscle>,
    pub(super) torsions: Vec<AngularMuscle>,
    pub(super) claw_particle: Vec<usize>,
    pub(super) surfaces: Vec<Surface>,
}

impl Model {
    pub(super) fn new(creature: &Creature) -> Self {
        let settings = creature.simulation();
        let world = creature.world();
        let dt = 1.0 / f64::from(settings.physics_hz);
        let particles = creature.particles();
        let mass: Vec<f64> = particles.iter().map(|p| p.mass).collect();
        let total_mass: f64 = mass.iter().sum();
        let initial: Vec<Vec2> = particles.iter().map(|p| p.position).collect();
        let start = mass_centre(&initial, &mass, total_mass);
        let inv_mass: Vec<f64> = mass.iter().map(|m| 1.0 / m).collect();
        Self {
            iterations: settings.iterations,
            dt,
            dt2: dt * dt,
            inv_dt: f64::from(settings.physics_hz),
            velocity_keep: libm::exp(-world.air_damping * dt),
            gravity: world.gravity,
            ground: world.ground,
            terrain: world.ground_profile(),
            friction: world.friction,
            grip_distance: world.grip_distance,
            total_mass,
            arms: initial
                .iter()
                .zip(&mass)
                .map(|(p, m)| (*p - start) * *m)
                .collect(),
            initial,
            bones: creature
                .bones()
                .iter()
                .map(|b| BoneConstraint {
                    a: b.a,
                    b: b.b,
                    rest2: b.length * b.length,
                    free_weights: [inv_mass[b.a], inv_mass[b.b]],
                    free_weight_sum: inv_mass[b.a] + inv_mass[b.b],
                })
                .collect(),
            inv_mass,
            mass,
            joints: creature
                .joints()
                .iter()
                .map(|j| JointConstraint::new(j.particles, j.min_angle, j.max_angle))
                .collect(),
            springs: creature
                .springs()
                .iter()
                .map(|s| LinearMuscle {
                    a: s.a,
                    b: s.b,
                    stiffness: s.stiffness,
                    damping: s.damping,
                    lengths: s.natural_lengths(),
                    rate: muscle_rate(s.natural_lengths(), s.contraction_time, dt),
                    max_force: s.max_force.unwrap_or(f64::INFINITY),
                })
                .collect(),
            torsions: creature
                .torsion_springs()
                .iter()
                .map(|t| AngularMuscle {
                    a: t.particles[0],
                    b: t.particles[1],
                    c: t.particles[2],
                    stiffness: t.stiffness,
                    damping: t.damping,
                    angles: t.natural_angles(),
                    rate: muscle_rate(t.natural_angles(), t.contraction_time, dt),
                    max_torque: t.max_torque.unwrap_or(f64::INFINITY),
                    inv_arm: {
                        let [a, b, c] = t.particles.map(|i| particles[i].position);
                        1.0 / (b - a).length().min((c - b).length())
                    },
                })
                .collect(),
            claw_particle: creature.claws().iter().map(|c| c.particle).collect(),
            surfaces: world
                .segments
                .iter()
                .map(|s| {
                    let dir = s.to - s.from;
                    let len2 = dir.length_squared();
                    Surface {
                        from: s.from,
                        dir,
                        inv_len2: 1.0 / len2,
                        normal: dir.perp() * (1.0 / len2.sqrt()),
                        friction: s.friction,
                    }
                })
                .collect(),
        }
    }

    /// Number of particles.
    pub(super) fn particle_count(&self) -> usize {
        self.initial.len()
    }
}

/// `Σ mᵢ·xᵢ / M`, summed in particle order: the centre of mass of `positions`.
pub(super) fn mass_centre(positions: &[Vec2], mass: &[f64], total_mass: f64) -> Vec2 {
    let mut sum = Vec2::ZERO;
    for (p, m) in positions.iter().zip(mass) {
        sum += *p * *m;
    }
    sum * (1.0 / total_mass)
}
