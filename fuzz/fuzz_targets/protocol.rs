#![no_main]
//! Fuzz target `protocol`: see `dual_euler_fuzz_checks::protocol` for the properties checked.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| dual_euler_fuzz_checks::protocol(data));
