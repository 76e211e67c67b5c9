//! AFL++ entry point of the `settings` fuzz target (crates/sinew-fuzz).
fn main() {
    afl::fuzz!(|data: &[u8]| sinew_fuzz::settings(data));
}
