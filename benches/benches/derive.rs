//! Printing at the speed of derivation: what `fishdyn derive --links N` costs for
//! N = 8 and 16, as the derivation of everything it lists alone, the derivation with its
//! text or JSON listing written into a buffered sink (the command's work without the
//! terminal or file), and the listing alone from a finished derivation.
//!
//! The derivations run in one process one after the other, so the symbolic store's
//! tables and memo caches are warm after the first: the times are those of a warm
//! derivation (a fresh `fishdyn` process also pays for filling them).

use std::hint::black_box;
use std::io::{BufWriter, Write};
use std::time::Duration;

use benches::catalogue as cat;
use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::derivation::{Derivation, Listing, Selection};

/// Output of a listing, as `fishdyn derive` writes it (a 64 KiB buffer) into a sink.
#[derive(Clone, Copy)]
enum Format {
    Text,
    Json,
}

fn print(d: &Derivation, description: &str, format: Format) {
    let mut out = BufWriter::with_capacity(1 << 16, std::io::sink());
    let listing = Listing::new(d, description);
    match format {
        Format::Text => listing.write_text(&mut out),
        Format::Json => listing.write_json(&mut out),
    }
    .and_then(|()| out.flush())
    .expect("a sink takes every byte");
}

fn listing(c: &mut Criterion) {
    let mut g = c.benchmark_group(cat::DERIVE_LISTING);
    // Each run takes tens to hundreds of milliseconds: ten samples of equal iteration
    // counts (criterion warns that N = 16 needs more than the target time).
    g.sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_secs(3));
    for n in cat::LISTING_LINKS {
        let chain = Chain::new(n).expect("1 ≤ n ≤ 64");
        let description = format!("{n}-link chain, symbolic parameters (SI)");
        let derive = || Derivation::derive(black_box(&chain), Selection::ALL);
        g.bench_function(BenchmarkId::new(cat::LISTING_DERIVE, n), |b| b.iter(derive));
        for (function, format) in [
            (cat::LISTING_TEXT, Format::Text),
            (cat::LISTING_JSON, Format::Json),
        ] {
            g.bench_function(BenchmarkId::new(function, n), |b| {
                b.iter(|| print(&derive(), &description, format))
            });
        }
        let done = derive();
        for (function, format) in [
            (cat::PRINT_TEXT, Format::Text),
            (cat::PRINT_JSON, Format::Json),
        ] {
            g.bench_function(BenchmarkId::new(function, n), |b| {
                b.iter(|| print(black_box(&done), &description, format))
            });
        }
    }
    g.finish();
}

criterion_group!(derive, listing);
criterion_main!(derive);
