//! Compiles the two SymPy-generated C references (`reference/sympy_vcuuv.c`, the trigsimp
//! form, and `reference/sympy_vcuuv_lagranges.c`, the LagrangesMethod form) the way the
//! performance bar was set: `-O3 -march=native` (see `src/reference.rs`), and the C that
//! `codegen::emit_c` emits for the baked VCUUV (`emitted_vcuuv.c`, written into `OUT_DIR`)
//! with the same flags and no floating-point contraction (`benches/c_emitted.rs`).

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
    emitted_c();
}

/// The baked VCUUV module in C, from the generator itself (so it is never stale).
fn emitted_c() {
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    let vehicle = geometry::Vehicle::vcuuv();
    let request = codegen::Request::new(
        "emitted_vcuuv",
        vehicle.links.len(),
        codegen::ParamMode::Baked(codegen::Parameters::from_vehicle(&vehicle)),
    )
    .with_origin("the embedded VCUUV geometry");
    let c = codegen::emit_c(
        &request,
        &["Emitted by benches/build.rs".into()],
        "emitted_vcuuv.h",
    )
    .expect("C emission of the VCUUV");
    std::fs::write(out.join("emitted_vcuuv.h"), c.header).expect("write the header");
    std::fs::write(out.join("emitted_vcuuv.c"), c.source).expect("write the source");
    cc::Build::new()
        .file(out.join("emitted_vcuuv.c"))
        .include(&out)
        .std("c99")
        .opt_level(3)
        .flag_if_supported("-march=native")
        .flag_if_supported("-ffp-contract=off")
        .warnings(true)
        .compile("emitted_vcuuv");
}
