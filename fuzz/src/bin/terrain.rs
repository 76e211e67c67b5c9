//! AFL++ entry point of the `terrain` fuzz target (crates/sinew-fuzz).
fn main() {
    afl::fuzz!(|data: &[u8]| sinew_fuzz::terrain(data));
}
