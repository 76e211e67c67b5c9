//! Recording a playback into keyframe tracks: particles, bones, the centre
//! of mass, and the actuators' states at every op-code tick.

use sinew_core::{Creature, Motion, MuscleState, Playback, Program, steps_for_seconds};

use crate::cycle::{Cycle, find_cycle};
use crate::error::ExportError;

/// What to record, and how.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportOptions {
    /// Simulated seconds to play, `(0, 3600]`. Default 5. With `cycle`, the
    /// time searched for a steady cycle.
    pub seconds: f64,
    /// Keyframes per second, `1..=500` (at most the physics rate). Default 60.
    pub fps: u32,
    /// Export one loopable cycle of a looped program (see [`Cycle`]). Default off.
    pub cycle: bool,
    /// Remove the root motion: every track relative to the centre of mass's
    /// horizontal position (the body walks on the spot). Default off.
    pub in_place: bool,
    /// The upright gate of the task the program was evolved for, degrees
    /// (the run stops where it tilts past it, as in evaluation); `None`: none.
    pub tilt_gate: Option<f64>,
    /// With `cycle`: accept a cycle that stands still (an idle animation).
    /// Default off: such a cycle is [`ExportError::StandsStill`].
    pub allow_still: bool,
}

impl Default for ExportOptions {
    fn default() -> Self {
        Self {
            seconds: 5.0,
            fps: 60,
            cycle: false,
            in_place: false,
            tilt_gate: None,
            allow_still: false,
        }
    }
}

/// A bone's track: its midpoint and its angle from the first particle to the second.
#[derive(Clone, Debug, PartialEq)]
pub struct BoneTrack {
    /// `"a-b"` from the particle names.
    pub name: String,
    /// Particle indices `[a, b]`.
    pub particles: [usize; 2],
    /// Rest length, m.
    pub length: f64,
    /// Midpoint x per keyframe, m.
    pub x: Vec<f64>,
    /// Midpoint y per keyframe, m.
    pub y: Vec<f64>,
    /// Angle per keyframe, radians, counter-clockwise from +x, unwrapped (continuous).
    pub angle: Vec<f64>,
}

/// A particle's track.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleTrack {
    /// The particle's name.
    pub name: String,
    /// x per keyframe, m.
    pub x: Vec<f64>,
    /// y per keyframe, m.
    pub y: Vec<f64>,
}

/// The actuators' states after one op-code tick.
#[derive(Clone, Debug, PartialEq)]
pub struct ActuatorFrame {
    /// Time of the tick, s (relative to the animation's start).
    pub time: f64,
    /// Each spring's state (`contract`, `relax`, `stretch`), file order.
    pub springs: Vec<&'static str>,
    /// Each torsion spring's state, file order.
    pub torsion_springs: Vec<&'static str>,
    /// Each claw's grip (`true`: sticky), file order.
    pub claws: Vec<bool>,
}

/// A recorded animation: keyframe times and tracks, ready to write as glTF or JSON.
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// The creature's name.
    pub creature: String,
    /// Keyframes per second asked for.
    pub fps: u32,
    /// Physics steps per second of the creature.
    pub physics_hz: u32,
    /// Keyframe times, s, from 0: each is the time of a simulated state
    /// (`step / physics_hz`), so keyframes fall on states, not between them.
    pub times: Vec<f64>,
    /// The physics step of each keyframe (from the start of the playback).
    pub steps: Vec<u64>,
    /// Per particle, file order.
    pub particles: Vec<ParticleTrack>,
    /// Per bone, file order.
    pub bones: Vec<BoneTrack>,
    /// The root: the centre of mass per keyframe (x, y, m); with `in_place`
    /// or a cycle, the root motion removed from the other tracks.
    pub root_x: Vec<f64>,
    /// See `root_x`.
    pub root_y: Vec<f64>,
    /// `true` if the tracks are relative to the root's horizontal position.
    pub in_place: bool,
    /// `true` for a cycle not exported in place: glTF then carries the root
    /// motion as the root node's own translation track.
    pub root_motion_track: bool,
    /// The actuators after every op-code tick within the animation.
    pub actuators: Vec<ActuatorFrame>,
    /// The loop found, with `cycle`.
    pub cycle: Option<Cycle>,
    /// The motion measures of the whole playback.
    pub motion: Motion,
}

impl Animation {
    /// Duration, s (the last keyframe's time).
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }
}

/// Every simulated state of a playback, with the actuators after each step.
struct Samples {
    positions: Vec<Vec<[f64; 2]>>,
    com: Vec<[f64; 2]>,
    ticks: Vec<(u64, ActuatorFrame)>,
    motion: Motion,
}

fn state_words(states: &[MuscleState]) -> Vec<&'static str> {
    states.iter().map(|s| s.verb()).collect()
}

fn play_all(creature: &Creature, program: &Program, steps: u64, gate: Option<f64>) -> Samples {
    let mut playback = Playback::new(creature, program);
    playback.set_tilt_gate(gate);
    let sample = |p: &Playback| -> (Vec<[f64; 2]>, [f64; 2]) {
        let sim = p.simulation();
        let c = sim.center_of_mass();
        (
            sim.positions().iter().map(|v| [v.x, v.y]).collect(),
            [c.x, c.y],
        )
    };
    let (pos, com) = sample(&playback);
    let mut positions = vec![pos];
    let mut coms = vec![com];
    let mut ticks = Vec::new();
    let mut issued = playback.opcodes_issued();
    for _ in 0..steps {
        if playback.is_stopped() {
            break;
        }
        playback.step();
        if playback.is_stopped() {
            break;
        }
        let (pos, com) = sample(&playback);
        positions.push(pos);
        coms.push(com);
        if playback.opcodes_issued() != issued {
            issued = playback.opcodes_issued();
            let sim = playback.simulation();
            ticks.push((
                playback.steps(),
                ActuatorFrame {
                    time: 0.0,
                    springs: state_words(sim.spring_states()),
                    torsion_springs: state_words(sim.torsion_states()),
                    claws: sim.claws_sticky().to_vec(),
                },
            ));
        }
    }
    Samples {
        positions,
        com: coms,
        ticks,
        motion: playback.report().motion,
    }
}

/// Records `program` on `creature` as `options` says.
///
/// # Errors
/// [`ExportError::Options`] for options out of range, [`ExportError::NotLooped`]
/// for a cycle of a program played once, [`ExportError::NoCycle`] when the
/// playback is too short (or stopped too early) to hold two cycles,
/// [`ExportError::StandsStill`] for a cycle of a body that has stopped
/// (unless `allow_still`).
pub fn record(
    creature: &Creature,
    program: &Program,
    options: &ExportOptions,
) -> Result<Animation, ExportError> {
    let physics_hz = creature.simulation().physics_hz;
    if !(options.seconds.is_finite() && options.seconds > 0.0 && options.seconds <= 3600.0) {
        return Err(ExportError::Options(format!(
            "--seconds must be greater than 0 and at most 3600, not {}",
            options.seconds
        )));
    }
    if options.fps == 0 || options.fps > physics_hz.min(500) {
        return Err(ExportError::Options(format!(
            "--fps must be from 1 to {} (the physics rate), not {}",
            physics_hz.min(500),
            options.fps
        )));
    }
    if options.cycle && !program.looped {
        return Err(ExportError::NotLooped);
    }
    let total = steps_for_seconds(options.seconds, physics_hz);
    let samples = play_all(creature, program, total, options.tilt_gate);
    let last = (samples.positions.len() - 1) as u64;
    let (first, end, cycle) = if options.cycle {
        let c = find_cycle(
            creature,
            program,
            &samples.positions,
            &samples.com,
            options.allow_still,
        )?;
        (c.start_step, c.start_step + c.period_steps, Some(c))
    } else {
        (0, last, None)
    };
    let hz = f64::from(physics_hz);
    let fps = u64::from(options.fps);
    // Keyframe k is the state at step first + ⌊k·physics_hz/fps⌋, and the last one is `end`.
    let mut steps = Vec::new();
    let mut k = 0u64;
    loop {
        let s = first + k * u64::from(physics_hz) / fps;
        if s >= end {
            break;
        }
        steps.push(s);
        k += 1;
    }
    steps.push(end);
    let root_shift = |s: u64| -> f64 {
        if cycle.is_some() || options.in_place {
            samples.com[s as usize][0]
        } else {
            0.0
        }
    };
    let times: Vec<f64> = steps.iter().map(|&s| (s - first) as f64 / hz).collect();
    let particles = creature
        .particles()
        .iter()
        .enumerate()
        .map(|(i, p)| ParticleTrack {
            name: p.name.clone(),
            x: steps
                .iter()
                .map(|&s| samples.positions[s as usize][i][0] - root_shift(s))
                .collect(),
            y: steps
                .iter()
                .map(|&s| samples.positions[s as usize][i][1])
                .collect(),
        })
        .collect();
    let names = creature.particles();
    let bones = creature
        .bones()
        .iter()
        .map(|b| {
            let mut angle: Vec<f64> = Vec::with_capacity(steps.len());
            let mut x = Vec::with_capacity(steps.len());
            let mut y = Vec::with_capacity(steps.len());
            for &s in &steps {
                let (pa, pb) = (
                    samples.positions[s as usize][b.a],
                    samples.positions[s as usize][b.b],
                );
                x.push(0.5 * (pa[0] + pb[0]) - root_shift(s));
                y.push(0.5 * (pa[1] + pb[1]));
                let raw = libm::atan2(pb[1] - pa[1], pb[0] - pa[0]);
                // Unwrap, so that interpolation between keyframes never spins the long way round.
                let a = match angle.last() {
                    Some(&prev) => {
                        let mut d = raw - prev;
                        d -= core::f64::consts::TAU * libm::round(d / core::f64::consts::TAU);
                        prev + d
                    }
                    None => raw,
                };
                angle.push(a);
            }
            BoneTrack {
                name: format!("{}-{}", names[b.a].name, names[b.b].name),
                particles: [b.a, b.b],
                length: b.length,
                x,
                y,
                angle,
            }
        })
        .collect();
    let root_x = steps.iter().map(|&s| samples.com[s as usize][0]).collect();
    let root_y = steps.iter().map(|&s| samples.com[s as usize][1]).collect();
    let actuators = samples
        .ticks
        .into_iter()
        .filter(|(s, _)| *s >= first && *s <= end)
        .map(|(s, mut f)| {
            f.time = (s - first) as f64 / hz;
            f
        })
        .collect();
    Ok(Animation {
        creature: creature.name().to_owned(),
        fps: options.fps,
        physics_hz,
        times,
        steps,
        particles,
        bones,
        root_x,
        root_y,
        in_place: cycle.is_some() || options.in_place,
        root_motion_track: cycle.is_some() && !options.in_place,
        actuators,
        cycle,
        motion: samples.motion,
    })
}
