#![no_main]
//! Fuzz target `euler`: see `dual_euler_fuzz_checks::euler` for the properties checked.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| dual_euler_fuzz_checks::euler(data));
