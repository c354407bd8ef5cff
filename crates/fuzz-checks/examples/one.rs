//! Runs one target's check on the given input files: `cargo run --example one -- TARGET FILE...`.
fn main() {
    let mut a = std::env::args().skip(1);
    let t = a.next().unwrap_or_default();
    for p in a {
        let d = std::fs::read(&p).unwrap_or_default();
        let r = std::panic::catch_unwind(|| match t.as_str() {
            "euler" => dual_euler_fuzz_checks::euler(&d),
            "davenport" => dual_euler_fuzz_checks::davenport(&d),
            "three_c" => dual_euler_fuzz_checks::three_c(&d),
            "screw" => dual_euler_fuzz_checks::screw(&d),
            "protocol" => dual_euler_fuzz_checks::protocol(&d),
            _ => eprintln!("unknown target {t}"),
        });
        println!("{p}: {}", if r.is_ok() { "ok" } else { "FAIL" });
    }
}
