codegen_macro::planar_chain! { name = fish, geometry = "no/such/geometry.toml" }

fn main() {
    // The stub keeps this use from adding a second error.
    let _ = fish::inertia(&[0.0; 4]);
}
