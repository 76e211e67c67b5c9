//! Motion measures: how a body moved, not only how far.
//!
//! Distance alone lies: a biped that curls into a ball and rolls covers more
//! ground than one that steps. These measures, taken after every physics
//! step of a playback (scalar or in vector lanes alike, since they read the
//! stepped [`Simulation`]), tell a walk from a roll, a tumble or a flight.
//! Each is defined exactly in `docs/physics.md`, "Motion measures".
//!
//! # Cost
//! They run once per step per playback, so they avoid transcendental
//! functions on the common path: the body's rotation is tracked as the
//! (cosine, sine) pair of its best-fit angle, its winding counted where that
//! pair crosses the negative x axis, and `atan2` is called only when the
//! tilt may have grown past its largest so far. Muscle work uses the force
//! and length (or torque and angle) the steps themselves recorded at their
//! start: the work of a step is known at the start of the next one (the
//! trapezoid rule between the two), so it needs no square root or `atan2`
//! of its own.

use core::f64::consts::TAU;

use serde::Serialize;

use crate::creature::Creature;
use crate::physics::{Simulation, StepSummary};
use crate::vec2::wrap_angle;

/// The motion measures of a playback; see `docs/physics.md` for each definition.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Motion {
    /// Largest absolute rotation of the body from its starting pose, degrees,
    /// `>= 0` (the mass-weighted best-fit angle about the centre of mass, unwrapped).
    pub max_tilt_deg: f64,
    /// Final rotation of the body, in full turns (counter-clockwise positive).
    pub turns: f64,
    /// Share of steps in which no particle touched the floor or a segment, `0..=1`.
    pub airborne_share: f64,
    /// Horizontal displacement of the centre of mass during those airborne
    /// steps, m (positive to the right): the distance covered in flight.
    pub flight_distance: f64,
    /// Peak rise of the centre of mass above its start, m, `>= 0`.
    pub peak_rise: f64,
    /// Mean horizontal speed of the centre of mass, m/s, `>= 0`: |displacement| / time played.
    pub speed: f64,
    /// `speed` over the body length (the width of the rest pose), 1/s; 0 for a body of no width.
    pub body_lengths_per_second: f64,
    /// Froude number `speed² / (g·h0)`, `h0` the starting height of the
    /// centre of mass above the floor; `None` when `g` or `h0` is 0.
    pub froude: Option<f64>,
    /// Positive mechanical work of all springs and torsion springs, J, `>= 0`.
    pub muscle_work: f64,
    /// `muscle_work / (m·g)`: the height the muscles' work would lift the
    /// body, m, `>= 0`; `None` without weight. The effort term of a task.
    pub muscle_work_per_weight: Option<f64>,
    /// `muscle_work / (m·g·|displacement|)`, dimensionless; `None` without weight or displacement.
    pub cost_of_transport: Option<f64>,
    /// Largest muscle force as a multiple of body weight, `>= 0`; `None` without weight.
    /// A torsion spring counts as the force at the end of its shorter rest arm.
    pub peak_muscle_force: Option<f64>,
    /// Persistence: the mean horizontal velocity of the centre of mass after
    /// the first quarter of the time played over its mean velocity in that
    /// first quarter (so played for 20 s, the pace from 5 s to 20 s over the
    /// pace of the first 5 s). 1 for a steady gait, near 0 for a walk that
    /// stops, negative for one that turns back. `None` when the first
    /// quarter moved the centre of mass less than [`STILL_DISTANCE`] or the
    /// playback is shorter than two samples ([`SAMPLE_STEPS`]). The quarter
    /// is taken at the sample nearest it.
    pub persistence: Option<f64>,
    /// Posture, low: the lowest height of the centre of mass above the
    /// ground (at the samples of [`SAMPLE_STEPS`]) over its starting
    /// height, `>= 0`; a collapse shows as a small value. `None` when the
    /// centre of mass starts on the ground.
    pub height_low: Option<f64>,
    /// Posture, mean: the mean height of the centre of mass above the ground
    /// over the second half of the time played, over its starting height,
    /// `>= 0` (played for 20 s: the mean from 10 s to 20 s). `None` as
    /// for `height_low`.
    pub height_mean: Option<f64>,
}

/// Steps between two samples of the centre of mass for persistence and
/// posture, at first: a playback keeps at most [`MAX_SAMPLES`] samples, and
/// each time they fill up it drops every other one and samples half as often
/// (so the step loop never allocates, and a playback of any length is
/// sampled at least [`MAX_SAMPLES`]` / 2` times).
pub const SAMPLE_STEPS: u64 = 10;
/// Most samples of the centre of mass a playback keeps (see [`SAMPLE_STEPS`]).
pub const MAX_SAMPLES: usize = 256;
/// A first quarter that moves the centre of mass less than this, m, has no persistence.
pub const STILL_DISTANCE: f64 = 1e-6;

/// The centre of mass after a multiple of [`SAMPLE_STEPS`] steps.
#[derive(Clone, Copy, Debug)]
struct Sample {
    /// Horizontal displacement from the start, m.
    dx: f64,
    /// Height above the ground under it, m.
    height: f64,
}

/// Running state of the motion measures, allocated once per playback.
#[derive(Clone, Debug)]
pub(crate) struct MotionTracker {
    /// Creature weight `m·|g|`, N, and `|g|`, m/s².
    weight: f64,
    gravity: f64,
    /// Starting position of the centre of mass, and its height above the floor, m.
    start_x: f64,
    start_height: f64,
    body_length: f64,
    /// `1 / shorter rest arm` of each torsion spring, 1/m.
    torsion_inv_arm: Vec<f64>,

    /// The best-fit rotation after the last step as an unnormalised
    /// (cosine, sine) pair, and how many times it wound past ±180°.
    cos_sum: f64,
    sin_sum: f64,
    winding: i64,
    /// Largest absolute unwrapped rotation so far, radians, and its cosine
    /// (`−∞` once it is past 180°, when no unwound angle can exceed it).
    max_tilt: f64,
    cos_max_tilt: f64,

    steps: u64,
    airborne_steps: u64,
    flight_distance: f64,
    muscle_work: f64,
    peak_force: f64,
    /// Force and length of each spring, torque and angle of each torsion
    /// spring, in the step before the last: their work is known one step later.
    last_force: Vec<f64>,
    last_length: Vec<f64>,
    last_torque: Vec<f64>,
    last_angle: Vec<f64>,
    /// The centre of mass at the start and after every `sample_every` steps
    /// (sample `j` after `j · sample_every` steps): the first `sample_count`
    /// of a fixed buffer of [`MAX_SAMPLES`], which a clone copies whole (a
    /// cloned `Vec` would keep only its length, and grow in the step loop).
    samples: Box<[Sample]>,
    sample_count: usize,
    sample_every: u64,
}

impl MotionTracker {
    pub(crate) fn new(creature: &Creature, sim: &Simulation) -> Self {
        let start = sim.center_of_mass();
        let weight = creature.weight();
        let springs = creature.springs().len();
        let torsions = creature.torsion_springs().len();
        Self {
            weight,
            gravity: creature.world().gravity.length(),
            start_x: start.x,
            start_height: start.y - sim.ground_height_at(start.x),
            body_length: creature.body_length(),
            torsion_inv_arm: sim.torsion_inv_arms().collect(),
            cos_sum: 0.0,
            sin_sum: 0.0,
            winding: 0,
            max_tilt: 0.0,
            cos_max_tilt: 1.0,
            steps: 0,
            airborne_steps: 0,
            flight_distance: 0.0,
            muscle_work: 0.0,
            peak_force: 0.0,
            last_force: vec![0.0; springs],
            last_length: vec![0.0; springs],
            last_torque: vec![0.0; torsions],
            last_angle: vec![0.0; torsions],
            samples: vec![
                Sample {
                    dx: 0.0,
                    height: 0.0
                };
                MAX_SAMPLES
            ]
            .into_boxed_slice(),
            sample_count: 1,
            sample_every: SAMPLE_STEPS,
        }
        .with_start_sample()
    }

    fn with_start_sample(mut self) -> Self {
        self.samples[0] = Sample {
            dx: 0.0,
            height: self.start_height,
        };
        self
    }

    /// The samples taken so far.
    fn samples(&self) -> &[Sample] {
        &self.samples[..self.sample_count]
    }

    /// Back to the start, without allocating.
    pub(crate) fn reset(&mut self) {
        self.cos_sum = 0.0;
        self.sin_sum = 0.0;
        self.winding = 0;
        self.max_tilt = 0.0;
        self.cos_max_tilt = 1.0;
        self.steps = 0;
        self.airborne_steps = 0;
        self.flight_distance = 0.0;
        self.muscle_work = 0.0;
        self.peak_force = 0.0;
        self.sample_count = 1;
        self.sample_every = SAMPLE_STEPS;
    }

    /// Horizontal distance covered in flight so far, m.
    pub(crate) fn flight_distance(&self) -> f64 {
        self.flight_distance
    }

    /// Largest absolute rotation so far, radians.
    pub(crate) fn max_tilt(&self) -> f64 {
        self.max_tilt
    }

    /// Takes the measures of the step `sim` has just taken, whose
    /// [`StepSummary`] is `summary` and in which the centre of mass moved
    /// `advance` m horizontally.
    ///
    /// `muscles`: whether to sum the muscles' work and peak force from the
    /// forces and lengths `sim` recorded; `false` when the vector lanes sum
    /// them (see [`MotionTracker::set_muscles`]).
    pub(crate) fn after_step(
        &mut self,
        sim: &Simulation,
        summary: &StepSummary,
        advance: f64,
        muscles: bool,
    ) {
        let com = summary.com;
        self.track_rotation(summary.rotation);
        if !summary.touches {
            self.airborne_steps += 1;
            self.flight_distance += advance;
        }
        if muscles {
            self.track_muscles(sim);
        }
        self.steps += 1;
        if self.steps % self.sample_every == 0 {
            if self.sample_count == MAX_SAMPLES {
                // Keep the samples at multiples of twice the interval, in place.
                let kept = MAX_SAMPLES.div_ceil(2);
                for j in 1..kept {
                    self.samples[j] = self.samples[2 * j];
                }
                self.sample_count = kept;
                self.sample_every *= 2;
            }
            if self.steps % self.sample_every == 0 {
                self.samples[self.sample_count] = Sample {
                    dx: com.x - self.start_x,
                    height: com.y - sim.ground_height_at(com.x),
                };
                self.sample_count += 1;
            }
        }
    }

    /// Persistence (see [`Motion::persistence`]) of a playback whose centre
    /// of mass ended `displacement` m from its start.
    fn persistence(&self, displacement: f64) -> Option<f64> {
        // The sample nearest the first quarter; at least one, and before the end.
        let every = self.sample_every;
        let quarter = ((self.steps + 2 * every) / (4 * every)).max(1);
        let split = self.samples().get(usize::try_from(quarter).ok()?)?;
        let split_steps = quarter * every;
        if split_steps >= self.steps || split.dx.abs() < STILL_DISTANCE {
            return None;
        }
        let earlier = split.dx / split_steps as f64;
        let later = (displacement - split.dx) / (self.steps - split_steps) as f64;
        Some(later / earlier)
    }

    /// Posture (see [`Motion::height_low`] and [`Motion::height_mean`]): the
    /// lowest sampled height, and the mean of the samples of the second half,
    /// over the starting height.
    fn posture(&self) -> (Option<f64>, Option<f64>) {
        if self.start_height <= 0.0 || self.steps == 0 {
            return (None, None);
        }
        let low = self
            .samples()
            .iter()
            .map(|s| s.height)
            .fold(f64::INFINITY, f64::min);
        // Samples at or after half the steps played (sample j is after j·sample_every steps).
        let from =
            usize::try_from(self.steps.div_ceil(2 * self.sample_every)).unwrap_or(usize::MAX);
        let later = self.samples().get(from..).filter(|s| !s.is_empty());
        let mean = later.map(|s| s.iter().map(|s| s.height).sum::<f64>() / s.len() as f64);
        (
            Some(low / self.start_height),
            mean.map(|m| m / self.start_height),
        )
    }

    /// Follows the rotation to the pose whose [`rotation_sums`] are `(c, s)`.
    fn track_rotation(&mut self, (c, s): (f64, f64)) {
        if c < 0.0 && (s < 0.0) != (self.sin_sum < 0.0) {
            // Crossed the negative x axis: past +180° (counter-clockwise) or −180°.
            self.winding += if s < 0.0 { 1 } else { -1 };
        }
        self.cos_sum = c;
        self.sin_sum = s;
        if self.winding == 0 {
            let r = (c * c + s * s).sqrt();
            // |θ| > max exactly when cos θ < cos(max); no atan2 otherwise.
            if r > 0.0 && c < self.cos_max_tilt * r {
                self.max_tilt = libm::atan2(s, c).abs();
                self.cos_max_tilt = c / r;
            }
        } else {
            let tilt = self.rotation().abs();
            if tilt > self.max_tilt {
                self.max_tilt = tilt;
                self.cos_max_tilt = f64::NEG_INFINITY;
            }
        }
    }

    /// The body's unwrapped rotation now, radians.
    fn rotation(&self) -> f64 {
        libm::atan2(self.sin_sum, self.cos_sum) + TAU * self.winding as f64
    }

    fn track_muscles(&mut self, sim: &Simulation) {
        let first = self.steps == 0;
        let (forces, lengths) = (sim.spring_forces(), sim.spring_lengths());
        for i in 0..forces.len() {
            if !first {
                // The trapezoid rule over the last step, whose two ends this and the previous step saw.
                let force = 0.5 * (self.last_force[i] + forces[i]);
                let work = force * (lengths[i] - self.last_length[i]);
                if work > 0.0 {
                    self.muscle_work += work;
                }
            }
            self.peak_force = self.peak_force.max(forces[i].abs());
            self.last_force[i] = forces[i];
            self.last_length[i] = lengths[i];
        }
        let (torques, angles) = (sim.torsion_torques(), sim.torsion_angles());
        for i in 0..torques.len() {
            if !first {
                let torque = 0.5 * (self.last_torque[i] + torques[i]);
                let work = torque * wrap_angle(angles[i] - self.last_angle[i]);
                if work > 0.0 {
                    self.muscle_work += work;
                }
            }
            self.peak_force = self
                .peak_force
                .max(torques[i].abs() * self.torsion_inv_arm[i]);
            self.last_torque[i] = torques[i];
            self.last_angle[i] = angles[i];
        }
    }

    /// Takes the muscle work and peak force the vector lanes summed for this
    /// playback, `(work, peak)` as [`MotionTracker::track_muscles`] would
    /// have summed them, and each muscle's force and length (or torque and
    /// angle) in the last step from `sim`, as that would have kept them.
    pub(crate) fn set_muscles(&mut self, (work, peak): (f64, f64), sim: &Simulation) {
        self.muscle_work = work;
        self.peak_force = peak;
        self.last_force.copy_from_slice(sim.spring_forces());
        self.last_length.copy_from_slice(sim.spring_lengths());
        self.last_torque.copy_from_slice(sim.torsion_torques());
        self.last_angle.copy_from_slice(sim.torsion_angles());
    }

    /// The work of the last step, whose end is the current pose: the one
    /// piece [`MotionTracker::after_step`] has not counted yet (with the
    /// force at its start only, since the force at its end is never computed).
    fn last_step_work(&self, sim: &Simulation) -> f64 {
        if self.steps == 0 {
            return 0.0;
        }
        let pos = sim.positions();
        let mut work = 0.0;
        for (i, s) in sim.spring_ends().enumerate() {
            let length = (pos[s[1]] - pos[s[0]]).length();
            work += (self.last_force[i] * (length - self.last_length[i])).max(0.0);
        }
        for (i, p) in sim.torsion_particles().enumerate() {
            let angle = sim.bend(p);
            work += (self.last_torque[i] * wrap_angle(angle - self.last_angle[i])).max(0.0);
        }
        work
    }

    /// The measures of a playback that has played `seconds` with the given
    /// centre-of-mass `displacement` (m) and `peak_rise` (m), its last pose in `sim`.
    pub(crate) fn measures(
        &self,
        sim: &Simulation,
        seconds: f64,
        displacement: f64,
        peak_rise: f64,
    ) -> Motion {
        let speed = if seconds > 0.0 {
            displacement.abs() / seconds
        } else {
            0.0
        };
        // An unstable simulation's pose is the exploded one: its last step did no measurable work.
        let muscle_work = if sim.is_unstable() {
            self.muscle_work
        } else {
            self.muscle_work + self.last_step_work(sim)
        };
        let distance = displacement.abs();
        let (height_low, height_mean) = self.posture();
        Motion {
            max_tilt_deg: self.max_tilt.to_degrees(),
            turns: if self.steps == 0 {
                0.0
            } else {
                self.rotation() / TAU
            },
            airborne_share: if self.steps == 0 {
                0.0
            } else {
                self.airborne_steps as f64 / self.steps as f64
            },
            flight_distance: self.flight_distance,
            peak_rise,
            speed,
            body_lengths_per_second: if self.body_length > 0.0 {
                speed / self.body_length
            } else {
                0.0
            },
            froude: (self.gravity > 0.0 && self.start_height > 0.0)
                .then(|| speed * speed / (self.gravity * self.start_height)),
            muscle_work,
            muscle_work_per_weight: (self.weight > 0.0).then(|| muscle_work / self.weight),
            cost_of_transport: (self.weight > 0.0 && distance > 0.0)
                .then(|| muscle_work / (self.weight * distance)),
            peak_muscle_force: (self.weight > 0.0).then(|| self.peak_force / self.weight),
            persistence: self.persistence(displacement),
            height_low,
            height_mean,
        }
    }
}

#[cfg(test)]
mod tests {
    use core::f64::consts::PI;

    use super::MotionTracker;
    use crate::creature::Creature;
    use crate::physics::{Simulation, rotation_sums};
    use crate::vec2::Vec2;

    /// An L-shaped body of unequal masses (its best-fit angle is well defined).
    fn body() -> Creature {
        Creature::from_toml(
            "name = \"ell\"\n\
             [[particle]]\nname = \"a\"\nposition = [0.0, 0.5]\nmass = 1.0\n\
             [[particle]]\nname = \"b\"\nposition = [0.4, 0.5]\nmass = 2.0\n\
             [[particle]]\nname = \"c\"\nposition = [0.4, 0.9]\nmass = 0.5\n",
        )
        .expect("valid")
    }

    /// The body's rest pose turned by `angle` about its centre of mass and moved by `shift`.
    fn turned(creature: &Creature, angle: f64, shift: Vec2) -> Vec<Vec2> {
        let sim = Simulation::new(creature);
        let c = sim.center_of_mass();
        let (cos, sin) = (angle.cos(), angle.sin());
        creature
            .particles()
            .iter()
            .map(|p| {
                let r = p.position - c;
                c + shift + Vec2::new(cos * r.x - sin * r.y, sin * r.x + cos * r.y)
            })
            .collect()
    }

    #[test]
    fn a_rigid_turn_by_a_known_angle_is_measured_exactly() {
        let creature = body();
        let sim = Simulation::new(&creature);
        for degrees in [-170.0, -30.0, 0.0, 12.5, 90.0, 179.0] {
            let mut tracker = MotionTracker::new(&creature, &sim);
            // Turn there in 50 small steps while drifting sideways and up.
            for k in 1..=50 {
                let f = f64::from(k) / 50.0;
                let angle = f64::to_radians(degrees) * f;
                tracker.track_rotation(rotation_sums(
                    sim.rotation_arms(),
                    &turned(&creature, angle, Vec2::new(3.0 * f, 0.2 * f)),
                ));
            }
            assert!(
                (tracker.rotation().to_degrees() - degrees).abs() < 1e-9,
                "{degrees}: {}",
                tracker.rotation().to_degrees()
            );
            assert!((tracker.max_tilt().to_degrees() - f64::abs(degrees)).abs() < 1e-9);
        }
    }

    #[test]
    fn the_largest_tilt_is_kept_when_the_body_rights_itself() {
        let creature = body();
        let sim = Simulation::new(&creature);
        let c0 = sim.center_of_mass();
        for (peak, end) in [(40.0, 10.0), (-75.0, -5.0), (120.0, -30.0), (15.0, 0.0)] {
            let mut tracker = MotionTracker::new(&creature, &sim);
            // Out to the peak in 40 steps, then back to the end in 60 while the body folds to a
            // fifth of its size (the measure must not mistake a smaller body for a tilt).
            let out = (1..=40).map(|k| (f64::from(k) / 40.0 * peak, 1.0));
            let back = (1..=60).map(|k| {
                let f = f64::from(k) / 60.0;
                (peak + (end - peak) * f, 1.0 - 0.8 * f)
            });
            for (degrees, scale) in out.chain(back) {
                let posed: Vec<Vec2> = turned(&creature, f64::to_radians(degrees), Vec2::ZERO)
                    .into_iter()
                    .map(|p| c0 + (p - c0) * scale)
                    .collect();
                tracker.track_rotation(rotation_sums(sim.rotation_arms(), &posed));
            }
            let (max, now) = (
                tracker.max_tilt().to_degrees(),
                tracker.rotation().to_degrees(),
            );
            assert!(
                (max - f64::abs(peak)).abs() < 1e-9,
                "peak {peak}: max tilt {max}"
            );
            assert!((now - end).abs() < 1e-9, "end {end}: rotation {now}");
        }
    }

    #[test]
    fn a_cartwheel_is_one_turn_and_back_again_is_none() {
        let creature = body();
        let sim = Simulation::new(&creature);
        let mut tracker = MotionTracker::new(&creature, &sim);
        // One full clockwise turn (a cartwheel to the right) in 200 steps...
        for k in 1..=200 {
            let angle = -2.0 * PI * f64::from(k) / 200.0;
            tracker.track_rotation(rotation_sums(
                sim.rotation_arms(),
                &turned(&creature, angle, Vec2::new(0.01 * f64::from(k), 0.0)),
            ));
        }
        assert!((tracker.rotation() / (2.0 * PI) + 1.0).abs() < 1e-12);
        assert!((tracker.max_tilt().to_degrees() - 360.0).abs() < 1e-9);
        // ... then one and a quarter turns back: the largest tilt stays 360°.
        for k in 1..=250 {
            let angle = -2.0 * PI + 2.0 * PI * f64::from(k) / 200.0;
            tracker.track_rotation(rotation_sums(
                sim.rotation_arms(),
                &turned(&creature, angle, Vec2::ZERO),
            ));
        }
        assert!((tracker.rotation().to_degrees() - 90.0).abs() < 1e-9);
        assert!((tracker.max_tilt().to_degrees() - 360.0).abs() < 1e-9);
    }
}
