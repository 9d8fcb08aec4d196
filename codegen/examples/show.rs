//! Prints the generated module for an N-link chain with run-time parameters.
//!
//! `cargo run -p codegen --example show -- 4`
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(4);
    let req = codegen::Request::new(format!("chain{n}"), n, codegen::ParamMode::Runtime)
        .with_origin(format!("a generic {n}-link chain"))
        .with_support(codegen::Support::Inline);
    match codegen::emit(&req)
        .and_then(|e| codegen::render_file(&e.tokens, &[]).map(|s| (s, e.stats)))
    {
        Ok((text, stats)) => {
            println!("{text}");
            for (f, c) in stats {
                eprintln!("{f}: {c:?}");
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    }
}
