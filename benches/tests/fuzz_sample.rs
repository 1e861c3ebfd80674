//! A small sample of the fuzz bench (`benches/benches/fuzz.rs`) in the default `cargo test` run:
//! the same targets with 300 inputs each (FD_FUZZ_CASES to change), 0 panics and 0 non-finite
//! results required.

#[path = "../fuzz_impl.rs"]
mod fuzz_impl;

fn main() {
    fuzz_impl::main();
}
