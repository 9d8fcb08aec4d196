//! Measures how long `planar_chain!` takes to expand (derivation + emission), per link
//! count, in the build profile it is run with (proc-macros run as optimized as the
//! profile builds them: `cargo run --release -p codegen --example expand_time`).
use codegen::{ParamMode, Request, emit};
use std::time::Instant;

fn main() {
    println!("| N | run-time params expansion | emitted functions |");
    println!("|---|---|---|");
    for n in [1, 2, 4, 8, 12, 16] {
        let req = Request::new("m", n, ParamMode::Runtime).with_origin("timing");
        let start = Instant::now();
        let mut runs = 0;
        let mut count = 0;
        while start.elapsed().as_secs_f64() < 1.0 || runs < 3 {
            count = emit(&req).map(|e| e.stats.len()).unwrap_or(0);
            runs += 1;
        }
        let per = start.elapsed().as_secs_f64() / runs as f64;
        println!("| {n} | {:.1} ms | {count} |", per * 1e3);
    }
}
