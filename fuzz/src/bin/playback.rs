//! AFL++ entry point of the `playback` fuzz target (crates/sinew-fuzz).
fn main() {
    afl::fuzz!(|data: &[u8]| sinew_fuzz::playback(data));
}
