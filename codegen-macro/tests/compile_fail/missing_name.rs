codegen_macro::planar_chain! { links = 2 }

fn main() {}
