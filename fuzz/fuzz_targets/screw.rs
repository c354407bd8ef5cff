#![no_main]
//! Fuzz target `screw`: see `dual_euler_fuzz_checks::screw` for the properties checked.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| dual_euler_fuzz_checks::screw(data));
