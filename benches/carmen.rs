//! CARMEN log reading: scans per second from the raw Intel log (180 readings a FLASER line,
//! ODOM lines between), the first lines decompressed into memory outside the timed closure.

use std::io::{BufRead, BufReader};

use criterion::{BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use thinmap::io::carmen_read::{CarmenReader, LogOptions};

const INTEL_RAW: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../shared/data/intel/intel.clf.gz"
);

fn first_lines(n: usize) -> Vec<u8> {
    let file = std::fs::File::open(INTEL_RAW).expect("../shared/data/intel/intel.clf.gz");
    let text = BufReader::new(flate2::read::MultiGzDecoder::new(file));
    let mut out = Vec::new();
    for line in text.lines().take(n) {
        out.extend(line.expect("intel.clf.gz is text").bytes());
        out.push(b'\n');
    }
    out
}

pub fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("carmen/read_intel_raw");
    for lines in [3_000, 30_000] {
        let bytes = first_lines(lines);
        let count = |bytes: &[u8]| {
            CarmenReader::from_reader(bytes, "intel.clf", LogOptions::default())
                .expect("in memory")
                .map(|frame| frame.expect("the Intel log parses").scan.ranges_m.len())
                .filter(|&beams| beams > 0)
                .count()
        };
        let scans = count(&bytes);
        group.throughput(Throughput::Elements(scans as u64));
        group.bench_with_input(BenchmarkId::from_parameter(lines), &bytes, |b, bytes| {
            b.iter(|| black_box(count(black_box(bytes))))
        });
    }
    group.finish();
}
