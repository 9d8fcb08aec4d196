codegen_macro::planar_chain! { name = arm, geometry = "x.toml", links = 3 }

fn main() {}
