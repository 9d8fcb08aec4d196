codegen_macro::planar_chain! { name = arm, links = 3, params = baked }

fn main() {}
