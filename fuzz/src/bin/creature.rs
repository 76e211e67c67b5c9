//! AFL++ entry point of the `creature` fuzz target (crates/sinew-fuzz).
fn main() {
    afl::fuzz!(|data: &[u8]| sinew_fuzz::creature(data));
}
