codegen_macro::planar_chain! { name = arm, links = 2, colour = red }

fn main() {}
