//! Compiles the two SymPy-generated C references (`reference/sympy_vcuuv.c`, the trigsimp
//! form, and `reference/sympy_vcuuv_lagranges.c`, the LagrangesMethod form) the way the
//! performance bar was set: `-O3 -march=native` (see `src/reference.rs`).

const SOURCES: [&str; 2] = [
    "reference/sympy_vcuuv.c",
    "reference/sympy_vcuuv_lagranges.c",
];

fn main() {
    for source in SOURCES {
        println!("cargo::rerun-if-changed={source}");
    }
    cc::Build::new()
        .files(SOURCES)
        .opt_level(3)
        .flag_if_supported("-march=native")
        .warnings(true)
        .compile("sympy_vcuuv");
}
