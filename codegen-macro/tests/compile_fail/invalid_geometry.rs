// compile_fail.rs copies bad_geometry.toml into trybuild's project folder (the invoking
// crate's CARGO_MANIFEST_DIR here).
codegen_macro::planar_chain! {
    name = fish,
    geometry = "fixtures/bad_geometry.toml",
}

fn main() {
    let _ = fish::inertia(&[0.0; 4]);
}
