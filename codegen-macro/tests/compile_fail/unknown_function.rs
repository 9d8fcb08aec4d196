codegen_macro::planar_chain! { name = arm, links = 2, functions = [inertia, jacobian] }

fn main() {}
