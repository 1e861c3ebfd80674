//! Fuzzing at scale of every reader and validation layer of the pure crates: the profile readers
//! (CSV, SIMPACK, MiniProf .ban/.whl), the TOML model reader with its compile and plausibility
//! checks, the Hertz, Kalker, FASTSIM and grid validations. Each input must give a result or a
//! typed error, never a panic; a result must be finite (no silent nonsense).
//!
//! Run at scale (the count in `benches/RESULTS.md`):
//! `cargo bench -p freightdyn-benches --bench fuzz` (FD_FUZZ_CASES inputs per target, default
//! 25 000, over 6 targets). `cargo test` runs the same file as the test `fuzz_sample` with 300
//! inputs per target. Deterministic: a fixed xorshift seed (FD_FUZZ_SEED to change it).

#[path = "../fuzz_impl.rs"]
mod fuzz_impl;

fn main() {
    fuzz_impl::main();
}
