//! Operation counts of the general emission path beside the templates, for the VCUUV:
//! `cargo run -p codegen --example general_stats`.
fn main() {
    let v = geometry::Vehicle::vcuuv();
    let req = codegen::Request::new(
        "vcuuv",
        4,
        codegen::ParamMode::Baked(codegen::Parameters::from_vehicle(&v)),
    )
    .with_origin("the embedded VCUUV")
    .with_general(codegen::GeneralFunction::ALL);
    let e = codegen::emit(&req).expect("emits");
    for (name, c) in &e.stats {
        println!(
            "{name:32} add {:4} mul {:4} div {:3} trig {:3}",
            c.add, c.mul, c.div, c.trig
        );
    }
    if std::env::args().any(|a| a == "--code") {
        println!("{}", codegen::render_file(&e.tokens, &[]).expect("renders"));
    }
}
