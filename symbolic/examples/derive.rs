//! Derives the symbolic dynamics of an N-link chain and prints its size and timing.
//!
//! `cargo run --release -p symbolic --example derive -- 8`
use symbolic::mechanics::{chain::Chain, lagrange::Dynamics};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(4);
    let chain = match Chain::new(n) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let start = std::time::Instant::now();
    let d = Dynamics::derive(&chain);
    println!(
        "N = {n}: {} terms in H and h_ijk, derived in {:?}",
        d.size(),
        start.elapsed()
    );
}
