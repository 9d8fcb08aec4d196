// A geometry with gravity, asked for with run-time parameters: `Params::new` takes links
// and moments, no loads, so the macro refuses rather than drop the gravity.
codegen_macro::planar_chain! {
    name = geared,
    geometry = "fixtures/loaded_geometry.toml",
    params = runtime,
}

fn main() {
    let _ = geared::Params::new(&[0.0; 2], &[0.0; 2], 0.0);
}
