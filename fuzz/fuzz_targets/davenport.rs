#![no_main]
//! Fuzz target `davenport`: see `dual_euler_fuzz_checks::davenport` for the properties checked.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| dual_euler_fuzz_checks::davenport(data));
