//! AFL++ entry point of the `program` fuzz target (crates/sinew-fuzz).
fn main() {
    afl::fuzz!(|data: &[u8]| sinew_fuzz::program(data));
}
