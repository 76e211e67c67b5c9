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

/// A validated creature (opaque).
pub struct SinewCreature {
    creature: Creature,
}

/// A program: op-codes and whether they loop (opaque).
pub struct SinewProgram {
    program: Program,
}

/// A creature playing a program in real time (opaque).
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
        Ok(creature) => unsafe { give(out, SinewCreature { creature }) },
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
        // SAFETY: null or live, by contract.
        let (Some(c), Some(p)) = (unsafe { creature.as_ref() }, unsafe { program.as_ref() }) else {
            return null(if creature.is_null() {
                "creature"
            } else {
                "program"
            });
        };
        let tick = GameTick::new(Playback::new(&c.creature, &p.program));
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
/// hour) and runs every physics step and op-code now due; writes the number
/// of steps run to `*steps_run` if it is not null. Frame times are
/// accumulated in integer nanoseconds, so any frames that add up to the
/// same time have run the same steps, bit for bit.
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

/// Copies the particle positions (m), as x, y pairs in creature file order,
/// into `xy`, which holds `capacity` doubles (at least 2 × particle count).
///
/// # Safety
/// `player` must be live; `xy` valid for `capacity` writes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_positions(
    player: *const SinewPlayer,
    xy: *mut f64,
    capacity: usize,
) -> SinewStatus {
    guard(|| {
        // SAFETY: null or live, by contract.
        let Some(p) = (unsafe { player.as_ref() }) else {
            return null("player");
        };
        let positions = p.tick.playback().simulation().positions();
        let needed = positions.len() * 2;
        if xy.is_null() {
            return null("xy");
        }
        if capacity < needed {
            return fail(
                SinewStatus::BufferTooSmall,
                format!(
                    "the positions buffer holds {capacity} doubles but {} particles need {needed}",
                    positions.len()
                ),
            );
        }
        // SAFETY: non-null and valid for `capacity >= needed` writes, by contract.
        let out = unsafe { std::slice::from_raw_parts_mut(xy, needed) };
        for (pair, p) in out.chunks_exact_mut(2).zip(positions) {
            pair[0] = p.x;
            pair[1] = p.y;
        }
        SinewStatus::Ok
    })
}

/// Copies each bone's transform, in creature file order, into `out` (which
/// holds `capacity` doubles, at least 3 × bone count): the midpoint x, y (m)
/// and the angle (radians, counter-clockwise from +x) of the direction from
/// its first particle to its second. A rigid 2-D limb drawn at that
/// transform follows the bone.
///
/// # Safety
/// `player` must be live; `out` valid for `capacity` writes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sinew_player_bone_transforms(
    player: *const SinewPlayer,
    out: *mut f64,
    capacity: usize,
) -> SinewStatus {
    guard(|| {
        // SAFETY: null or live, by contract.
        let Some(p) = (unsafe { player.as_ref() }) else {
            return null("player");
        };
        let bones = p.creature.bones();
        let needed = bones.len() * 3;
        if out.is_null() {
            return null("out");
        }
        if capacity < needed {
            return fail(
                SinewStatus::BufferTooSmall,
                format!(
                    "the bone buffer holds {capacity} doubles but {} bones need {needed}",
                    bones.len()
                ),
            );
        }
        let positions = p.tick.playback().simulation().positions();
        // SAFETY: non-null and valid for `capacity >= needed` writes, by contract.
        let buffer = unsafe { std::slice::from_raw_parts_mut(out, needed) };
        for (t, bone) in buffer.chunks_exact_mut(3).zip(bones) {
            let (a, b) = (positions[bone.a], positions[bone.b]);
            t[0] = 0.5 * (a.x + b.x);
            t[1] = 0.5 * (a.y + b.y);
            // libm, not the platform's atan2: the same bits on every machine.
            t[2] = libm::atan2(b.y - a.y, b.x - a.x);
        }
        SinewStatus::Ok
    })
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
