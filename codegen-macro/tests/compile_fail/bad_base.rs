codegen_macro::planar_chain! { name = arm, links = 2, base = free }

fn main() {}
