// A geometry with armature (a geared motor's reflected rotor inertia): the emitted code
// does not carry it, so the macro refuses the geometry on its literal rather than drop it.
codegen_macro::planar_chain! {
    name = geared,
    geometry = "fixtures/armature_geometry.toml",
    params = baked,
}

fn main() {
    let _ = geared::gravity(&[0.0; 2]);
}
