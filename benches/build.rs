//! Compiles the SymPy-generated C reference (`reference/sympy_vcuuv.c`) the way the
//! performance bar was set: `-O3 -march=native` (see `src/reference.rs`).

fn main() {
    println!("cargo::rerun-if-changed=reference/sympy_vcuuv.c");
    cc::Build::new()
        .file("reference/sympy_vcuuv.c")
        .opt_level(3)
        .flag_if_supported("-march=native")
        .warnings(true)
        .compile("sympy_vcuuv");
}
