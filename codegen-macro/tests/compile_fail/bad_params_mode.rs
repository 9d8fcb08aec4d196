codegen_macro::planar_chain! { name = arm, links = 2, params = compiled }

fn main() {}
