//! AFL++ entry point of the `store` fuzz target (crates/sinew-fuzz).
fn main() {
    afl::fuzz!(|data: &[u8]| sinew_fuzz::store(data));
}
