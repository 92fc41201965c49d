//! Thinning: the fast `Thinner` over office maps of 100² to 4000² cells, and the reference
//! transcription beside it where it finishes in reasonable time.

use std::path::{Path, PathBuf};

use criterion::{BatchSize, BenchmarkId, Criterion};
use thinmap::io::pgm;
use thinmap::thinning::{thin_reference, BitGrid, Thinner};

/// The golden office maps, `../shared/golden/thinning` beside the repository
/// (`THINMAP_SHARED_DIR` names another `shared` folder).
fn golden(name: &str) -> PathBuf {
    let shared = std::env::var_os("THINMAP_SHARED_DIR").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared"),
        PathBuf::from,
    );
    shared.join("golden/thinning").join(name)
}

/// An office map of `size` × `size` cells: `office_200` (for ≤ 200) or `office_1000` resampled by
/// nearest neighbour, each target cell taking the source cell under its centre (the same rule as
/// `benches/make_maps.py`).
fn office(size: usize) -> BitGrid {
    let source = if size <= 200 {
        "office_200"
    } else {
        "office_1000"
    };
    let path = golden(&format!("{source}.in.pgm"));
    let free = pgm::read_pgm(&path)
        .unwrap_or_else(|e| panic!("{e}"))
        .threshold(128);
    let nearest = |i: usize, from: usize| (2 * i + 1) * from / (2 * size);
    BitGrid::from_fn(size, size, |col, row| {
        free.get(nearest(col, free.width()), nearest(row, free.height()))
    })
}

pub fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("thinning");
    for size in [100, 200, 1000, 4000] {
        let input = office(size);
        if size >= 1000 {
            group.sample_size(10);
        }
        group.bench_with_input(BenchmarkId::new("fast", size), &input, |b, input| {
            let mut thinner = Thinner::new();
            b.iter_batched_ref(
                || input.clone(),
                |grid| thinner.thin_in_place(grid),
                BatchSize::SmallInput,
            );
        });
        if size <= 200 {
            group.bench_with_input(BenchmarkId::new("reference", size), &input, |b, input| {
                b.iter(|| thin_reference(input));
            });
        }
    }
    group.finish();
}
