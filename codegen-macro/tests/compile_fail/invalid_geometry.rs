// The path is relative to trybuild's project folder, target/tests/trybuild/codegen-macro.
codegen_macro::planar_chain! {
    name = fish,
    geometry = "../../../../codegen-macro/tests/compile_fail/bad_geometry.toml",
}

fn main() {
    let _ = fish::inertia(&[0.0; 4]);
}
