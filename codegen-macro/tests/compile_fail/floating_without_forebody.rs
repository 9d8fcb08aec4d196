// The servo robot's geometry has no [forebody]; compile_fail.rs copies it into trybuild's
// project folder (the invoking crate's CARGO_MANIFEST_DIR here).
codegen_macro::planar_chain! {
    name = servo,
    geometry = "fixtures/servo-robot.toml",
    base = floating,
}

fn main() {
    let _ = servo::floating_inertia(&[0.0; 6]);
}
