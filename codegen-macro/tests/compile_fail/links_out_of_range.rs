codegen_macro::planar_chain! { name = arm, links = 0 }

fn main() {
    let p = arm::Params::new((), (), 0.0).ok().unwrap();
    let _ = p.inertia(&[0.0]);
}
