#![no_main]
//! Fuzz target `three_c`: see `dual_euler_fuzz_checks::three_c` for the properties checked.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| dual_euler_fuzz_checks::three_c(data));
