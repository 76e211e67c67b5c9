//! Steady gaits: whether a looped program has settled into a cycle that goes on.
//!
//! # Why
//! A walk scored on a window of 5 s can earn its fitness from a lunge out of
//! the starting pose, or from a fall timed to the end of the window, and
//! evolution finds both: a gait that walks for 5 s and then stands still is
//! not a gait. A window alone does not fix it, since evolution times the
//! fall to the end of whatever window is scored.
//!
//! # The loop closure
//! A looped program of `n` op-codes issues the same commands every
//! `n / opcode_hz` s. The physics is deterministic, so if the body's state at
//! the end of a playback equals its state a whole number of program periods
//! earlier (up to a shift along the ground), the playback from there repeats
//! that span for ever on flat ground: the gait goes on. A [`Closure`]
//! compares the two states: the shape about the centre of mass, the
//! particle velocities, and the height of the centre of mass above the
//! ground. It also gives the centre of mass's advance over the span, which is
//! the pace the gait keeps, and the posture at the end over the height the
//! body holds at rest (a collapse shows; a body that cannot stand even at
//! rest is judged against the height it rests at).
//!
//! The span is the shortest whole number of program periods that lasts at
//! least [`MIN_SPAN_SECONDS`] and is a whole number of physics steps: short
//! enough to fit a 5 s playback, long enough that a slow collapse or a
//! slowing walk moves the state measurably.

use std::sync::{Arc, OnceLock};

use serde::Serialize;

use crate::physics::Simulation;
use crate::vec2::Vec2;

/// The shortest span a closure compares, s.
pub const MIN_SPAN_SECONDS: f64 = 1.0;
/// A velocity difference counts as the distance it covers in this time, s.
pub const VELOCITY_TIME: f64 = 0.1;
/// How long the body is left at rest (muscles relaxed) to find its resting height, s.
pub const REST_SECONDS: f64 = 2.0;
/// The closure error ([`Closure::shape_error`] plus the size of
/// [`Closure::height_change`]) at which a steady task pays half: a state that
/// misses its own repeat by a tenth of the body's size.
pub const CLOSURE_HALF: f64 = 0.1;
/// The posture ([`Closure::posture`]) below which a steady walk earns less:
/// half the height the body holds at rest.
pub const POSTURE_FLOOR: f64 = 0.5;

impl Closure {
    /// The share of its pace a steady task pays for this closure, `0..=1`:
    /// `1 / (1 + (e / CLOSURE_HALF)²)` with `e` the shape error plus the size
    /// of the height change (`with_height`; a climb's height changes by design).
    #[must_use]
    pub fn factor(&self, with_height: bool) -> f64 {
        let e = self.shape_error
            + if with_height {
                self.height_change.abs()
            } else {
                0.0
            };
        let r = e / CLOSURE_HALF;
        1.0 / (1.0 + r * r)
    }

    /// The share a steady walk pays for its posture, `0..=1`: the posture
    /// over [`POSTURE_FLOOR`], at most 1 (1 without a resting height).
    #[must_use]
    pub fn posture_factor(&self) -> f64 {
        self.posture.map_or(1.0, |p| (p / POSTURE_FLOOR).min(1.0))
    }
}

/// How nearly the end of a looped playback repeats the state one span
/// earlier; see the module documentation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Closure {
    /// The compared span, s: a whole number of program periods, at least
    /// [`MIN_SPAN_SECONDS`] where the program's period allows.
    pub span_seconds: f64,
    /// How far the body's shape and velocities at the end are from those one
    /// span earlier, over the body's size, `>= 0`: the mass-weighted RMS
    /// difference of the particles' positions about the centre of mass,
    /// plus that of their velocities times [`VELOCITY_TIME`], over the
    /// larger side of the rest pose's bounding box. 0 for a state that repeats exactly.
    pub shape_error: f64,
    /// The change in height of the centre of mass above the ground over the
    /// span, over the body's size (signed: negative when it sank).
    pub height_change: f64,
    /// Horizontal displacement of the centre of mass over the span, m.
    pub advance: f64,
    /// Vertical displacement of the centre of mass over the span, m.
    pub rise: f64,
    /// Horizontal displacement of the centre of mass over the span during
    /// steps in which nothing touched a surface, m (see [`Motion::flight_distance`](crate::Motion::flight_distance)).
    pub flight_distance: f64,
    /// The Froude number of the pace over the span, `(advance/span)² / (g·h0)`
    /// with `h0` the starting height of the centre of mass above the ground;
    /// `None` without gravity or with the centre of mass starting on the ground.
    pub froude: Option<f64>,
    /// Height of the centre of mass above the ground at the end over the
    /// height it holds at rest (after [`REST_SECONDS`] with every muscle
    /// relaxed), `>= 0`; `None` when the body rests on the ground.
    pub posture: Option<f64>,
}

/// The state of a playback at the start of the span, and what is needed to
/// compare the end with it. Allocated once per playback.
#[derive(Clone, Debug)]
pub(crate) struct ClosureWatch {
    /// The step count at which the playback's closure is read; `None`: never.
    end_step: Option<u64>,
    /// Steps in the span; 0 when no whole period fits before `end_step`.
    span_steps: u64,
    taken: bool,
    positions: Vec<Vec2>,
    previous: Vec<Vec2>,
    com: Vec2,
    height: f64,
    /// The playback's flight distance when the span began, m.
    flight: f64,
    /// `|g|·h0`, m²/s² (see [`Closure::froude`]).
    g_h0: f64,
    /// `mᵢ / M` of each particle.
    weights: Vec<f64>,
    size: f64,
    /// The height of the centre of mass above the ground at rest, m;
    /// computed on first use. A function of the creature alone, so every
    /// clone of a watch shares it: an evaluator's lanes are clones of one
    /// playback, and find the resting height once between them, not once
    /// each (it is 2 s of scalar steps).
    rest_height: Arc<OnceLock<f64>>,
}

impl ClosureWatch {
    pub(crate) fn new(sim: &Simulation) -> Self {
        let n = sim.positions().len();
        let total: f64 = sim.masses().iter().sum();
        let (lo, hi) = sim.positions().iter().fold(
            (
                Vec2::new(f64::INFINITY, f64::INFINITY),
                Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
            ),
            |(lo, hi), p| {
                (
                    Vec2::new(lo.x.min(p.x), lo.y.min(p.y)),
                    Vec2::new(hi.x.max(p.x), hi.y.max(p.y)),
                )
            },
        );
        let size = (hi.x - lo.x).max(hi.y - lo.y);
        let start = sim.center_of_mass();
        let g_h0 = sim.gravity().length() * (start.y - sim.ground_height_at(start.x));
        Self {
            end_step: None,
            span_steps: 0,
            taken: false,
            positions: vec![Vec2::ZERO; n],
            previous: vec![Vec2::ZERO; n],
            com: Vec2::ZERO,
            height: 0.0,
            flight: 0.0,
            g_h0,
            weights: sim.masses().iter().map(|m| m / total).collect(),
            size: if size.is_finite() && size > 0.0 {
                size
            } else {
                1.0
            },
            rest_height: Arc::new(OnceLock::new()),
        }
    }

    /// Reads the closure at step `end_step` (`None`: never) of a program of
    /// `opcodes` op-codes, looped or not, at the given rates; `sim` is at its
    /// start (used once to find the resting height).
    pub(crate) fn watch(
        &mut self,
        end_step: Option<u64>,
        (opcodes, looped): (usize, bool),
        (physics_hz, opcode_hz): (u64, u64),
        sim: &Simulation,
    ) {
        self.taken = false;
        self.end_step = end_step.filter(|_| looped && opcodes > 0);
        self.span_steps = match self.end_step {
            Some(end) => span_steps(opcodes as u64, physics_hz, opcode_hz)
                .filter(|s| *s <= end)
                .unwrap_or(0),
            None => 0,
        };
        if self.span_steps > 0 {
            self.rest_height
                .get_or_init(|| rest_height(sim, physics_hz));
        }
        self.reset(sim);
    }

    /// Back to the start of a playback (`sim` at its initial state) with the same watch.
    pub(crate) fn reset(&mut self, sim: &Simulation) {
        self.taken = false;
        self.flight = 0.0;
        // A span that starts at step 0 compares with the initial state, which no step reports.
        if self.span_steps > 0 && self.end_step == Some(self.span_steps) {
            self.keep(sim);
        }
    }

    /// Called after each step, with the playback's flight distance so far:
    /// keeps the state at the start of the span.
    pub(crate) fn after_step(&mut self, sim: &Simulation, flight: f64) {
        if self.keeps_at(sim.steps()) {
            self.keep(sim);
            self.flight = flight;
        }
    }

    /// `true` when [`ClosureWatch::after_step`] keeps the state after step
    /// `step`: the start of the span, which it reads from the simulation.
    pub(crate) fn keeps_at(&self, step: u64) -> bool {
        self.end_step
            .is_some_and(|end| self.span_steps > 0 && step == end - self.span_steps)
    }

    fn keep(&mut self, sim: &Simulation) {
        self.positions.copy_from_slice(sim.positions());
        self.previous.copy_from_slice(sim.previous_positions());
        self.com = sim.center_of_mass();
        self.height = self.com.y - sim.ground_height_at(self.com.x);
        self.taken = true;
    }

    /// The closure, once the playback has reached its end step with the
    /// start of the span kept; `None` otherwise (not looped, too short for a
    /// period, stopped early, or not at its end step).
    pub(crate) fn closure(
        &self,
        sim: &Simulation,
        physics_hz: u64,
        flight: f64,
    ) -> Option<Closure> {
        if !self.taken || Some(sim.steps()) != self.end_step || sim.is_unstable() {
            return None;
        }
        let com = sim.center_of_mass();
        let height = com.y - sim.ground_height_at(com.x);
        let (mut shape, mut velocity) = (0.0, 0.0);
        for (i, w) in self.weights.iter().enumerate() {
            let now = sim.positions()[i];
            let then = self.positions[i];
            shape += w * ((now - com) - (then - self.com)).length_squared();
            let dv = (now - sim.previous_positions()[i]) - (then - self.previous[i]);
            velocity += w * dv.length_squared();
        }
        let per_second = physics_hz as f64;
        let shape_error = (shape.sqrt() + velocity.sqrt() * per_second * VELOCITY_TIME) / self.size;
        let rest = self.rest_height.get().copied().unwrap_or(0.0);
        let span_seconds = self.span_steps as f64 / per_second;
        let pace = (com.x - self.com.x) / span_seconds;
        Some(Closure {
            span_seconds,
            flight_distance: flight - self.flight,
            froude: (self.g_h0 > 0.0).then(|| pace * pace / self.g_h0),
            shape_error,
            height_change: (height - self.height) / self.size,
            advance: com.x - self.com.x,
            rise: com.y - self.com.y,
            posture: (rest > 0.0).then(|| height.max(0.0) / rest),
        })
    }
}

/// The span of a program of `opcodes` op-codes, in physics steps: the
/// shortest whole number `m` of periods with `m·opcodes·physics_hz`
/// divisible by `opcode_hz` (a whole number of steps, after which the
/// op-code schedule repeats exactly) and `m·opcodes / opcode_hz >=`
/// [`MIN_SPAN_SECONDS`]. `None` for an empty program or bad rates.
#[must_use]
pub fn span_steps(opcodes: u64, physics_hz: u64, opcode_hz: u64) -> Option<u64> {
    if opcodes == 0 || physics_hz == 0 || opcode_hz == 0 {
        return None;
    }
    // At most opcode_hz periods make a whole number of steps; the loop ends well before.
    let min_opcodes = libm::ceil(MIN_SPAN_SECONDS * opcode_hz as f64) as u64;
    let mut m = opcodes.max(min_opcodes).div_ceil(opcodes).max(1);
    loop {
        let op_ticks = m.checked_mul(opcodes)?;
        if op_ticks.checked_mul(physics_hz)? % opcode_hz == 0 {
            return Some(op_ticks * physics_hz / opcode_hz);
        }
        m += 1;
    }
}

/// The height of the centre of mass above the ground after [`REST_SECONDS`]
/// of the body at rest from its initial pose (a copy of `sim`, reset), m;
/// the starting height if the body blows up at rest.
fn rest_height(sim: &Simulation, physics_hz: u64) -> f64 {
    let mut rest = sim.clone();
    rest.reset();
    let start = rest.center_of_mass();
    let start_height = start.y - rest.ground_height_at(start.x);
    for _ in 0..libm::round(REST_SECONDS * physics_hz as f64) as u64 {
        rest.step();
    }
    if rest.is_unstable() {
        return start_height;
    }
    let c = rest.center_of_mass();
    c.y - rest.ground_height_at(c.x)
}

#[cfg(test)]
mod tests {
    use super::{Closure, span_steps};

    fn closure(shape_error: f64, height_change: f64, posture: Option<f64>) -> Closure {
        Closure {
            span_seconds: 1.0,
            shape_error,
            height_change,
            advance: 0.5,
            rise: 0.0,
            flight_distance: 0.0,
            froude: None,
            posture,
        }
    }

    #[test]
    fn the_closure_pays_by_how_nearly_the_span_repeats() {
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert_eq!(closure(0.0, 0.0, None).factor(true), 1.0);
        // A tenth of the body's size pays half, two tenths a fifth.
        assert!(close(closure(0.1, 0.0, None).factor(true), 0.5));
        assert!(close(closure(0.2, 0.0, None).factor(false), 0.2));
        // The height change adds its size to the error, for a walk only.
        assert!(close(closure(0.05, -0.05, None).factor(true), 0.5));
        assert!(close(closure(0.05, 0.05, None).factor(true), 0.5));
        assert!(close(closure(0.05, -0.05, None).factor(false), 0.8));
        assert!(close(closure(0.0, 0.3, None).factor(false), 1.0));
        // Posture: full pay from half the resting height up, less in proportion below.
        assert_eq!(closure(0.0, 0.0, None).posture_factor(), 1.0);
        assert_eq!(closure(0.0, 0.0, Some(0.8)).posture_factor(), 1.0);
        assert_eq!(closure(0.0, 0.0, Some(0.5)).posture_factor(), 1.0);
        assert!(close(closure(0.0, 0.0, Some(0.25)).posture_factor(), 0.5));
        assert_eq!(closure(0.0, 0.0, Some(0.0)).posture_factor(), 0.0);
    }

    #[test]
    fn a_span_is_whole_periods_of_whole_steps_lasting_a_second() {
        // 500 Hz physics, 200 Hz op-codes: 2.5 steps per op-code.
        assert_eq!(
            span_steps(200, 500, 200),
            Some(500),
            "one period of exactly 1 s"
        );
        assert_eq!(span_steps(100, 500, 200), Some(500), "two periods of 0.5 s");
        assert_eq!(span_steps(300, 500, 200), Some(750), "one period of 1.5 s");
        // 201 op-codes: one period is 502.5 steps, so two are needed.
        assert_eq!(span_steps(201, 500, 200), Some(1005));
        // 3 op-codes: 67 periods reach 1 s (201 op-codes) but are 502.5 steps; 68 are 510.
        assert_eq!(span_steps(3, 500, 200), Some(510));
        assert_eq!(span_steps(0, 500, 200), None);
        assert_eq!(span_steps(5, 0, 200), None);
        for n in 1..400 {
            let s = span_steps(n, 500, 200).expect("a span");
            assert_eq!((s * 200) % (500 * n), 0, "{n}: whole periods");
            assert!(s as f64 / 500.0 >= 1.0, "{n}: at least a second");
        }
    }
}
