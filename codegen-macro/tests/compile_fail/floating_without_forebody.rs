// The servo robot's geometry has no [forebody]; the path is relative to trybuild's project
// folder, target/tests/trybuild/codegen-macro.
codegen_macro::planar_chain! {
    name = servo,
    geometry = "../../../../geometry/servo-robot.toml",
    base = floating,
}

fn main() {
    let _ = servo::floating_inertia(&[0.0; 6]);
}
