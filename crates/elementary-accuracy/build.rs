//! Compiles the C shim around `atan2l` (the reference for `f64`).
fn main() {
    println!("cargo::rerun-if-changed=csrc/reference.c");
    cc::Build::new()
        .file("csrc/reference.c")
        .flag_if_supported("-fno-fast-math")
        .compile("elementary_reference");
    println!("cargo::rustc-link-lib=m");
}
