//! The exported C functions. Every one checks its pointers, catches panics
//! and returns a [`SinewStatus`]; the objects behind the opaque handles are
//! Rust values boxed on creation and dropped by the matching `_free`.
// The C ABI needs `#[unsafe(no_mangle)]` and raw-pointer access; all of it
// is in this module, each dereference after a null check.
#![allow(unsafe_code)]

use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Duration;

use sinew_core::{Creature, GameTick, Playback, Program};

use crate::error::{SinewStatus, fail, last_error_ptr};

/// A validated creature (opaque). Immutable once made: it may be read from
/// several threads at once.
pub struct SinewCreature {
    creature: Creature,
    // The particle names as C strings, kept for `sinew_creature_particle_name`.
    names: Vec<std::ffi::CString>,
}

impl SinewCreature {
    fn new(creature: Creature) -> Self {
        let names = creature
            .particles()
            .iter()
            // A name with a NUL cannot be a C string: it reads as empty.
            .map(|p| std::ffi::CString::new(p.name.clone()).unwrap_or_default())
            .collect();
        Self { creature, names }
    }
}

/// A program: op-codes and whether they loop (opaque). Immutable once made:
/// it may be read from several threads at once.
pub struct SinewProgram {
    program: Program,
}

/// A creature playing a program in real time (opaque). Not shared: one
/// thread at a time may call functions on a player (players of the same
/// creature on different threads are independent).
pub struct SinewPlayer {
    creature: Creature,
    tick: GameTick,
}

/// The library version as `major * 10000 + minor * 100 + patch` (0.1.0 is 100).
#[unsafe(no_mangle)]
pub extern "C" fn sinew_version() -> u32 {
    let part = |s: &str| s.parse::<u32>().unwrap_or(0);
    part(env!("CARGO_PKG_VERSION_MAJOR")) * 10_000
        + part(env!("CARGO_PKG_VERSION_MINOR")) * 100
        + part(env!("CARGO_PKG_VERSION_PATCH"))
}

/// The message of the last failed call on this thread (UTF-8, never null;
/// empty if nothing failed). Valid until the next failing call on this thread.
#[unsafe(no_mangle)]
pub extern "C" fn sinew_last_error() -> *const c_char {
    last_error_ptr()
}

/// Runs `f`, turning a panic into [`SinewStatus::Panic`].
fn guard(f: impl FnOnce() -> SinewStatus) -> SinewStatus {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(status) => status,
        Err(_) => fail(
            SinewStatus::Panic,
            "internal error in libsinew (caught before it reached the caller); please report it",
        ),
    }
}

/// A C string argument as UTF-8 text.
///
/// # Safety
/// `ptr` must be null or point to a NUL-terminated string.
unsafe fn text<'a>(ptr: *const c_char, what: &str) -> Result<&'a str, SinewStatus> {
    if ptr.is_null() {
        return Err(fail(
            SinewStatus::NullPointer,
            format!("{what} is null: pass a NUL-terminated UTF-8 string"),
        ));
    }
    // SAFETY: non-null, and the caller promises a NUL-terminated string.
    let c = unsafe { CStr::from_ptr(ptr) };
    c.to_str().map_err(|e| {
        fail(
            SinewStatus::InvalidArgument,
            format!("{what} is not UTF-8 text: {e}"),
        )
    })
}

/// The text of the file named by the C string `path` (`what`: "creature", "program"),
/// with the path itself for messages.
///
/// # Safety
/// `path` must be null or point to a NUL-terminated string.
unsafe fn file_text<'a>(path: *const c_char, what: &str) -> Result<(&'a str, String), SinewStatus> {
    // SAFETY: the caller's contract on `path`.
    let path = unsafe { text(path, "path") }?;
    match std::fs::read_to_string(path) {
        Ok(t) => Ok((path, t)),
        Err(e) => Err(fail(
            SinewStatus::Io,
            format!("could not read {what} file `{path}`: {e}"),
        )),
    }
}

/// Stores `value` boxed into `*out`.
///
/// # Safety
/// `out` must be null or valid for a write of one pointer.
unsafe fn give<T>(out: *mut *mut T, value: T) -> SinewStatus {
    // SAFETY: checked non-null by the callers before any work is done.
    unsafe { *out = Box::into_raw(Box::new(value)) };
    SinewStatus::Ok
}

fn null(what: &str) -> SinewStatus {
    fail(
        SinewStatus::NullPointer,
        format!("{what} is null: pass a valid pointer"),
    )
}

fn creature_message(name: &str, text: &str, err: &sinew_core::CreatureError) -> String {
    err.problems
        .iter()
        .map(|p| {
            let place = p
                .line_column(text)
                .map(|(l, c)| format!(" (at {name}:{l}:{c})"))
                .unwrap_or_default();
            let help = p
                .help
                .as_ref()
                .map(|h| format!("\n  help: {h}"))
                .unwrap_or_default();
            format!("{name}: {}{place}{help}", p.message)
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn parse_creature(name: &str, text: &str, out: *mut *mut SinewCreature) -> SinewStatus {
    match Creature::from_toml(text) {
        // SAFETY: `out` was checked non-null by the caller.
        Ok(creature) => unsafe { give(out, SinewCreature::new(creature)) },
        Err(e) => fail(
            SinewStatus::InvalidCreature,
            creature_message(name, text, &e),
        ),
    }
}

/// Reads a creature from TOML text. On success `*out` holds a creature to
/// free with `sinew_creature_free`.
///
/// # Safety
/// `toml` must be a NUL-terminated string and `out` valid for one pointer write (or null: reported).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_creature_from_toml(
    toml: *const c_char,
    out: *mut *mut SinewCreature,
) -> SinewStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        // SAFETY: checked non-null; a failed call leaves `*out` null.
        unsafe { *out = std::ptr::null_mut() };
        // SAFETY: the caller's contract on `toml`.
        match unsafe { text(toml, "toml") } {
            Ok(t) => parse_creature("<creature>", t, out),
            Err(status) => status,
        }
    })
}

/// Reads a creature file (TOML). On success `*out` holds a creature to free
/// with `sinew_creature_free`.
///
/// # Safety
/// `path` must be a NUL-terminated string and `out` valid for one pointer write (or null: reported).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_creature_from_file(
    path: *const c_char,
    out: *mut *mut SinewCreature,
) -> SinewStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        // SAFETY: checked non-null; a failed call leaves `*out` null.
        unsafe { *out = std::ptr::null_mut() };
        // SAFETY: the caller's contract on `path`.
        match unsafe { file_text(path, "creature") } {
            Ok((path, t)) => parse_creature(path, &t, out),
            Err(status) => status,
        }
    })
}

/// Frees a creature (null is ignored).
///
/// # Safety
/// `creature` must come from `sinew_creature_from_*` and not be freed before.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_creature_free(creature: *mut SinewCreature) {
    if !creature.is_null() {
        // SAFETY: made by Box::into_raw in `give`, freed once.
        drop(unsafe { Box::from_raw(creature) });
    }
}

/// The number of particles (0 for null): the length, in (x, y) pairs, of
/// the buffer `sinew_player_positions` fills.
///
/// # Safety
/// `creature` must be null or a live creature.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_creature_particle_count(creature: *const SinewCreature) -> usize {
    // SAFETY: null or live, by contract.
    unsafe { creature.as_ref() }.map_or(0, |c| c.creature.particles().len())
}

/// The number of bones (0 for null): the length, in (x, y, angle) triples,
/// of the buffer `sinew_player_bone_transforms` fills.
///
/// # Safety
/// `creature` must be null or a live creature.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_creature_bone_count(creature: *const SinewCreature) -> usize {
    // SAFETY: null or live, by contract.
    unsafe { creature.as_ref() }.map_or(0, |c| c.creature.bones().len())
}

/// The name of particle `index` (from 0, in file order) as a NUL-terminated
/// UTF-8 string owned by the creature (valid until it is freed), or null
/// when `creature` is null or `index` is not below the particle count.
///
/// # Safety
/// `creature` must be null or a live creature.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_creature_particle_name(
    creature: *const SinewCreature,
    index: usize,
) -> *const c_char {
    // SAFETY: null or live, by contract.
    unsafe { creature.as_ref() }
        .and_then(|c| c.names.get(index))
        .map_or(std::ptr::null(), |n| n.as_ptr())
}

/// The two particles bone `index` joins (indices from 0, in file order;
/// `*a` is its first, the one its transform's angle points away from).
///
/// # Safety
/// `creature` must be live (or null: reported); `a` and `b` valid for one write each.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_creature_bone_particles(
    creature: *const SinewCreature,
    index: usize,
    a: *mut usize,
    b: *mut usize,
) -> SinewStatus {
    guard(|| {
        // SAFETY: null or live, by contract.
        let Some(c) = (unsafe { creature.as_ref() }) else {
            return null("creature");
        };
        if a.is_null() || b.is_null() {
            return null(if a.is_null() { "a" } else { "b" });
        }
        let bones = c.creature.bones();
        let Some(bone) = bones.get(index) else {
            return fail(
                SinewStatus::InvalidArgument,
                format!(
                    "bone {index} does not exist: the creature has {} bones (0 to {})",
                    bones.len(),
                    bones.len().saturating_sub(1)
                ),
            );
        };
        // SAFETY: both checked non-null; valid for one write each, by contract.
        unsafe {
            *a = bone.a;
            *b = bone.b;
        }
        SinewStatus::Ok
    })
}

/// The number of valid op-codes (actuators first, then conditional ones);
/// every op-code from this number up is "nothing" (0 for null).
///
/// # Safety
/// `creature` must be null or a live creature.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_creature_opcode_count(creature: *const SinewCreature) -> u32 {
    // SAFETY: null or live, by contract.
    unsafe { creature.as_ref() }.map_or(0, |c| c.creature.opcode_count())
}

/// Physics steps per simulated second (`[simulation] physics_hz`; 0 for null).
///
/// # Safety
/// `creature` must be null or a live creature.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_creature_physics_hz(creature: *const SinewCreature) -> u32 {
    // SAFETY: null or live, by contract.
    unsafe { creature.as_ref() }.map_or(0, |c| c.creature.simulation().physics_hz)
}

/// Op-codes issued per simulated second (`[simulation] opcode_hz`; 0 for null).
///
/// # Safety
/// `creature` must be null or a live creature.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_creature_opcode_hz(creature: *const SinewCreature) -> u32 {
    // SAFETY: null or live, by contract.
    unsafe { creature.as_ref() }.map_or(0, |c| c.creature.simulation().opcode_hz)
}

fn parse_program(name: &str, text: &str, out: *mut *mut SinewProgram) -> SinewStatus {
    match Program::from_json(text) {
        // SAFETY: `out` was checked non-null by the caller.
        Ok(program) => unsafe { give(out, SinewProgram { program }) },
        Err(e) => fail(
            SinewStatus::InvalidProgram,
            format!(
                "{name}: invalid program: {} (at {name}:{}:{})",
                e.message, e.line, e.column
            ),
        ),
    }
}

/// Reads a program from JSON text (`{"opcodes": [...], "loop": true}`). On
/// success `*out` holds a program to free with `sinew_program_free`.
///
/// # Safety
/// `json` must be a NUL-terminated string and `out` valid for one pointer write (or null: reported).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_program_from_json(
    json: *const c_char,
    out: *mut *mut SinewProgram,
) -> SinewStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        // SAFETY: checked non-null; a failed call leaves `*out` null.
        unsafe { *out = std::ptr::null_mut() };
        // SAFETY: the caller's contract on `json`.
        match unsafe { text(json, "json") } {
            Ok(t) => parse_program("<program>", t, out),
            Err(status) => status,
        }
    })
}

/// Reads a program file (JSON). On success `*out` holds a program to free
/// with `sinew_program_free`.
///
/// # Safety
/// `path` must be a NUL-terminated string and `out` valid for one pointer write (or null: reported).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_program_from_file(
    path: *const c_char,
    out: *mut *mut SinewProgram,
) -> SinewStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        // SAFETY: checked non-null; a failed call leaves `*out` null.
        unsafe { *out = std::ptr::null_mut() };
        // SAFETY: the caller's contract on `path`.
        match unsafe { file_text(path, "program") } {
            Ok((path, t)) => parse_program(path, &t, out),
            Err(status) => status,
        }
    })
}

/// A program from `len` op-codes at `opcodes` (null with `len` 0 for an
/// empty program); `looped` plays it in a loop, else once.
///
/// # Safety
/// `opcodes` must be valid for reads of `len` values, and `out` for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_program_from_opcodes(
    opcodes: *const u32,
    len: usize,
    looped: bool,
    out: *mut *mut SinewProgram,
) -> SinewStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        // SAFETY: checked non-null; a failed call leaves `*out` null.
        unsafe { *out = std::ptr::null_mut() };
        let ops = if len == 0 {
            Vec::new()
        } else if opcodes.is_null() {
            return null("opcodes");
        } else {
            // SAFETY: non-null and valid for `len` reads, by contract.
            unsafe { std::slice::from_raw_parts(opcodes, len) }.to_vec()
        };
        // SAFETY: checked non-null above.
        unsafe {
            give(
                out,
                SinewProgram {
                    program: Program::new(ops, looped),
                },
            )
        }
    })
}

/// Frees a program (null is ignored).
///
/// # Safety
/// `program` must come from `sinew_program_from_*` and not be freed before.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_program_free(program: *mut SinewProgram) {
    if !program.is_null() {
        // SAFETY: made by Box::into_raw in `give`, freed once.
        drop(unsafe { Box::from_raw(program) });
    }
}

/// A player of `program` on `creature`, at the starting pose. The player
/// keeps its own copies: the creature and program may be freed after.
///
/// # Safety
/// `creature` and `program` must be live (or null: reported), `out` valid for one pointer write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_new(
    creature: *const SinewCreature,
    program: *const SinewProgram,
    out: *mut *mut SinewPlayer,
) -> SinewStatus {
    guard(|| {
        if out.is_null() {
            return null("out");
        }
        // SAFETY: checked non-null; a failed call leaves `*out` null.
        unsafe { *out = std::ptr::null_mut() };
        // SAFETY: null or live, by contract.
        let (Some(c), Some(p)) = (unsafe { creature.as_ref() }, unsafe { program.as_ref() }) else {
            return null(if creature.is_null() {
                "creature"
            } else {
                "program"
            });
        };
        let mut tick = GameTick::new(Playback::new(&c.creature, &p.program));
        // Half a second of steps: see `sinew_player_set_max_steps_per_tick`.
        let half_second = u64::from(c.creature.simulation().physics_hz).div_ceil(2);
        tick.set_max_steps_per_advance(Some(half_second.max(1)));
        // SAFETY: checked non-null above.
        unsafe {
            give(
                out,
                SinewPlayer {
                    creature: c.creature.clone(),
                    tick,
                },
            )
        }
    })
}

/// Frees a player (null is ignored).
///
/// # Safety
/// `player` must come from `sinew_player_new` and not be freed before.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_free(player: *mut SinewPlayer) {
    if !player.is_null() {
        // SAFETY: made by Box::into_raw in `give`, freed once.
        drop(unsafe { Box::from_raw(player) });
    }
}

/// Accounts for one frame of `frame_seconds` (>= 0, finite, at most one
/// hour) and runs every physics step and op-code now due, up to the cap on
/// steps per tick (`sinew_player_set_max_steps_per_tick`); writes the number
/// of steps run to `*steps_run` if it is not null. Frame times are
/// accumulated in integer nanoseconds, so any frames that add up to the
/// same time have run the same steps, bit for bit, while no frame meets the cap.
///
/// # Safety
/// `player` must be live (or null: reported); `steps_run` null or valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_tick(
    player: *mut SinewPlayer,
    frame_seconds: f64,
    steps_run: *mut u64,
) -> SinewStatus {
    guard(|| {
        // SAFETY: null or live and not aliased, by contract.
        let Some(p) = (unsafe { player.as_mut() }) else {
            return null("player");
        };
        if !(frame_seconds.is_finite() && (0.0..=3600.0).contains(&frame_seconds)) {
            return fail(
                SinewStatus::InvalidArgument,
                format!(
                    "frame_seconds must be a finite number from 0 to 3600, not {frame_seconds}"
                ),
            );
        }
        let steps = p.tick.advance(Duration::from_secs_f64(frame_seconds));
        if !steps_run.is_null() {
            // SAFETY: non-null and valid for one write, by contract.
            unsafe { *steps_run = steps };
        }
        SinewStatus::Ok
    })
}

/// Physics steps run since the start (0 for null).
///
/// # Safety
/// `player` must be null or live.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_steps(player: *const SinewPlayer) -> u64 {
    // SAFETY: null or live, by contract.
    unsafe { player.as_ref() }.map_or(0, |p| p.tick.playback().steps())
}

/// Simulated seconds since the start (steps / physics_hz; 0 for null).
///
/// # Safety
/// `player` must be null or live.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_time(player: *const SinewPlayer) -> f64 {
    // SAFETY: null or live, by contract.
    unsafe { player.as_ref() }.map_or(0.0, |p| p.tick.playback().simulation().time())
}

/// The fraction (0..1) of a physics step accumulated beyond the last step
/// run, for interpolating a drawing between two states (0 for null).
///
/// # Safety
/// `player` must be null or live.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_alpha(player: *const SinewPlayer) -> f64 {
    // SAFETY: null or live, by contract.
    unsafe { player.as_ref() }.map_or(0.0, |p| p.tick.alpha())
}

/// `true` once the simulation has become unstable (it then stops moving).
///
/// # Safety
/// `player` must be null or live.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_is_unstable(player: *const SinewPlayer) -> bool {
    // SAFETY: null or live, by contract.
    unsafe { player.as_ref() }.is_some_and(|p| p.tick.playback().is_unstable())
}

/// The caller's buffer of `capacity` doubles at `ptr` for `needed` of them
/// (`what` names it in messages): writes `needed` to `*needed_out` when that
/// is not null, whatever happens. A null buffer of capacity 0 with
/// `needed_out` given is a question: the answer is `*needed_out`, the status
/// OK, and nothing else is written. A buffer of no doubles may be null.
///
/// # Safety
/// `ptr` must be null or valid for `capacity` writes; `needed_out` null or
/// valid for one write.
unsafe fn buffer<'a>(
    ptr: *mut f64,
    capacity: usize,
    needed: usize,
    needed_out: *mut usize,
    what: &str,
) -> Result<&'a mut [f64], SinewStatus> {
    if !needed_out.is_null() {
        // SAFETY: non-null and valid for one write, by contract.
        unsafe { *needed_out = needed };
    }
    if needed == 0 || (ptr.is_null() && capacity == 0 && !needed_out.is_null()) {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(null(what));
    }
    if capacity < needed {
        return Err(fail(
            SinewStatus::BufferTooSmall,
            format!("the {what} buffer holds {capacity} doubles but {needed} are needed"),
        ));
    }
    // SAFETY: non-null and valid for `capacity >= needed` writes, by contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, needed) })
}

/// Which state of the player to read: the current one, the one a step
/// before, or a blend of the two.
#[derive(Clone, Copy)]
enum Pose {
    Current,
    Previous,
    Between(f64),
}

impl Pose {
    /// `alpha` as a blend, checked: finite, `0..=1`.
    fn between(alpha: f64) -> Result<Self, SinewStatus> {
        if alpha.is_finite() && (0.0..=1.0).contains(&alpha) {
            Ok(Self::Between(alpha))
        } else {
            Err(fail(
                SinewStatus::InvalidArgument,
                format!(
                    "alpha must be a number from 0 (the previous state) to 1 (the current one), \
                     not {alpha}; sinew_player_alpha() gives the one for this frame"
                ),
            ))
        }
    }

    /// Particle `i`'s position in this pose, read in place (a game calls
    /// this every frame: nothing is allocated).
    fn at(self, sim: &sinew_core::Simulation, i: usize) -> sinew_core::Vec2 {
        let (now, before) = (sim.positions()[i], sim.previous_positions()[i]);
        match self {
            Self::Current => now,
            Self::Previous => before,
            Self::Between(alpha) => before + (now - before) * alpha,
        }
    }
}

/// Writes `pose`'s positions as x, y pairs.
fn write_positions(player: &SinewPlayer, pose: Pose, out: &mut [f64]) {
    let sim = player.tick.playback().simulation();
    for (i, pair) in out.chunks_exact_mut(2).enumerate() {
        let p = pose.at(sim, i);
        pair[0] = p.x;
        pair[1] = p.y;
    }
}

/// Writes `pose`'s bone transforms as midpoint x, y and angle triples.
fn write_bones(player: &SinewPlayer, pose: Pose, out: &mut [f64]) {
    let sim = player.tick.playback().simulation();
    for (t, bone) in out.chunks_exact_mut(3).zip(player.creature.bones()) {
        let (a, b) = (pose.at(sim, bone.a), pose.at(sim, bone.b));
        t[0] = 0.5 * (a.x + b.x);
        t[1] = 0.5 * (a.y + b.y);
        // libm, not the platform's atan2: the same bits on every machine.
        t[2] = libm::atan2(b.y - a.y, b.x - a.x);
    }
}

/// The positions of `pose` into the caller's buffer.
///
/// # Safety
/// As [`buffer`]; `player` null or live.
unsafe fn positions_of(
    player: *const SinewPlayer,
    pose: Result<Pose, SinewStatus>,
    xy: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> SinewStatus {
    guard(|| {
        // SAFETY: null or live, by contract.
        let Some(p) = (unsafe { player.as_ref() }) else {
            return null("player");
        };
        let count = p.creature.particles().len() * 2;
        // SAFETY: the caller's contract on `xy` and `needed`.
        let out = match unsafe { buffer(xy, capacity, count, needed, "positions") } {
            Ok(out) => out,
            Err(status) => return status,
        };
        match pose {
            Ok(pose) => {
                write_positions(p, pose, out);
                SinewStatus::Ok
            }
            Err(status) => status,
        }
    })
}

/// The bone transforms of `pose` into the caller's buffer.
///
/// # Safety
/// As [`buffer`]; `player` null or live.
unsafe fn bones_of(
    player: *const SinewPlayer,
    pose: Result<Pose, SinewStatus>,
    out: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> SinewStatus {
    guard(|| {
        // SAFETY: null or live, by contract.
        let Some(p) = (unsafe { player.as_ref() }) else {
            return null("player");
        };
        let count = p.creature.bones().len() * 3;
        // SAFETY: the caller's contract on `out` and `needed`.
        let out = match unsafe { buffer(out, capacity, count, needed, "bone") } {
            Ok(out) => out,
            Err(status) => return status,
        };
        match pose {
            Ok(pose) => {
                write_bones(p, pose, out);
                SinewStatus::Ok
            }
            Err(status) => status,
        }
    })
}

/// Copies the particle positions (m), as x, y pairs in creature file order,
/// into `xy`, which holds `capacity` doubles (at least 2 × particle count).
/// Writes the doubles needed to `*needed` if it is not null, even when the
/// buffer is too small: call with `xy` null, `capacity` 0 and `needed` to
/// ask (OK, and nothing else written).
///
/// # Safety
/// `player` must be live; `xy` valid for `capacity` writes; `needed` null or valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_positions(
    player: *const SinewPlayer,
    xy: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> SinewStatus {
    // SAFETY: the caller's contract.
    unsafe { positions_of(player, Ok(Pose::Current), xy, capacity, needed) }
}

/// The particle positions one physics step before the current ones, as
/// [`sinew_player_positions`] writes them (at the start, the starting pose;
/// a particle a claw holds is where it is held). Draw between this state and
/// the current one with `sinew_player_alpha()`.
///
/// # Safety
/// As `sinew_player_positions`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_previous_positions(
    player: *const SinewPlayer,
    xy: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> SinewStatus {
    // SAFETY: the caller's contract.
    unsafe { positions_of(player, Ok(Pose::Previous), xy, capacity, needed) }
}

/// The positions blended between the previous state (`alpha` 0) and the
/// current one (`alpha` 1), each coordinate `previous + alpha × (current −
/// previous)`: pass `sinew_player_alpha()` to draw the body where it is
/// between two physics steps at this frame's time. `alpha` must be in 0..=1.
///
/// # Safety
/// As `sinew_player_positions`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_interpolated_positions(
    player: *const SinewPlayer,
    alpha: f64,
    xy: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> SinewStatus {
    // SAFETY: the caller's contract.
    unsafe { positions_of(player, Pose::between(alpha), xy, capacity, needed) }
}

/// Copies each bone's transform, in creature file order, into `out` (which
/// holds `capacity` doubles, at least 3 × bone count): the midpoint x, y (m)
/// and the angle (radians, counter-clockwise from +x) of the direction from
/// its first particle to its second. A rigid 2-D limb drawn at that
/// transform follows the bone. `*needed`, if not null, gets the doubles
/// needed; a creature without bones needs none, and `out` may then be null.
///
/// # Safety
/// `player` must be live; `out` valid for `capacity` writes; `needed` null or valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_bone_transforms(
    player: *const SinewPlayer,
    out: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> SinewStatus {
    // SAFETY: the caller's contract.
    unsafe { bones_of(player, Ok(Pose::Current), out, capacity, needed) }
}

/// The bone transforms of the positions `sinew_player_interpolated_positions`
/// gives for `alpha` (each bone's midpoint and angle from the blended ends).
///
/// # Safety
/// As `sinew_player_bone_transforms`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_interpolated_bone_transforms(
    player: *const SinewPlayer,
    alpha: f64,
    out: *mut f64,
    capacity: usize,
    needed: *mut usize,
) -> SinewStatus {
    // SAFETY: the caller's contract.
    unsafe { bones_of(player, Pose::between(alpha), out, capacity, needed) }
}

/// Caps the physics steps one `sinew_player_tick` runs: a frame longer than
/// `max_steps` steps (a debugger pause, a level load) runs `max_steps` and
/// drops the rest of its time, so the game does not freeze while thousands
/// of steps run and the body goes on from where it was. `0` removes the cap.
/// The default is half a second of steps (250 at the default 500 Hz). Frames
/// under the cap are unaffected: any that add up to the same time run the
/// same steps, bit for bit.
///
/// # Safety
/// `player` must be live (or null: reported).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_set_max_steps_per_tick(
    player: *mut SinewPlayer,
    max_steps: u64,
) -> SinewStatus {
    guard(|| {
        // SAFETY: null or live, by contract.
        let Some(p) = (unsafe { player.as_mut() }) else {
            return null("player");
        };
        p.tick
            .set_max_steps_per_advance((max_steps > 0).then_some(max_steps));
        SinewStatus::Ok
    })
}

/// The cap on steps per tick (0: none; 0 for null).
///
/// # Safety
/// `player` must be null or live.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_max_steps_per_tick(player: *const SinewPlayer) -> u64 {
    // SAFETY: null or live, by contract.
    unsafe { player.as_ref() }.map_or(0, |p| p.tick.max_steps_per_advance().unwrap_or(0))
}

/// Switches to `program` from the next op-code on, keeping the body where it
/// is (the op-code clock restarts at the program's first op-code).
///
/// # Safety
/// `player` and `program` must be live (or null: reported).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_set_program(
    player: *mut SinewPlayer,
    program: *const SinewProgram,
) -> SinewStatus {
    guard(|| {
        // SAFETY: null or live, by contract.
        let (Some(p), Some(prog)) = (unsafe { player.as_mut() }, unsafe { program.as_ref() })
        else {
            return null(if player.is_null() {
                "player"
            } else {
                "program"
            });
        };
        p.tick.switch_program(&prog.program);
        SinewStatus::Ok
    })
}

/// Back to the starting pose and time 0, with the same program.
///
/// # Safety
/// `player` must be live (or null: reported).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_reset(player: *mut SinewPlayer) -> SinewStatus {
    guard(|| {
        // SAFETY: null or live, by contract.
        let Some(p) = (unsafe { player.as_mut() }) else {
            return null("player");
        };
        p.tick.reset();
        SinewStatus::Ok
    })
}
