//! Integration tests: thinning. The OpenCV goldens, fast == reference as a law, and the CLI.

use std::path::{Path, PathBuf};
use std::process::Command;

use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use thinmap::io::pgm;
use thinmap::thinning::{thin, thin_reference, BitGrid, Thinner};

/// `../shared/golden/thinning` beside the repository.
fn golden_dir() -> PathBuf {
    crate::shared_path("golden/thinning")
}

/// The golden cases, `(name, NAME.in.pgm, NAME.zs.pgm)`, sorted by name.
fn golden_cases() -> Vec<(String, PathBuf, PathBuf)> {
    let dir = golden_dir();
    let entries = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: cannot list the golden cases: {e}", dir.display()));
    let mut cases: Vec<_> = entries
        .filter_map(|entry| {
            let name = entry.ok()?.file_name().into_string().ok()?;
            let case = name.strip_suffix(".in.pgm")?.to_owned();
            let expected = dir.join(format!("{case}.zs.pgm"));
            Some((case, dir.join(name), expected))
        })
        .collect();
    cases.sort();
    assert!(!cases.is_empty(), "{}: no NAME.in.pgm cases", dir.display());
    cases
}

fn read_free(path: &Path) -> BitGrid {
    pgm::read_pgm(path)
        .unwrap_or_else(|e| panic!("{e}"))
        .threshold(128)
}

/// `None` when equal, else the size mismatch or the first few differing cells.
fn difference(got: &BitGrid, expected: &BitGrid) -> Option<String> {
    if (got.width(), got.height()) != (expected.width(), expected.height()) {
        return Some(format!(
            "size {}x{}, expected {}x{}",
            got.width(),
            got.height(),
            expected.width(),
            expected.height()
        ));
    }
    let cells: Vec<String> = (0..got.height())
        .flat_map(|row| (0..got.width()).map(move |col| (col, row)))
        .filter(|&(col, row)| got.get(col, row) != expected.get(col, row))
        .take(5)
        .map(|(col, row)| {
            let state = |set| if set { "skeleton" } else { "empty" };
            format!(
                "(col {col}, row {row}) is {}, expected {}",
                state(got.get(col, row)),
                state(expected.get(col, row))
            )
        })
        .collect();
    (!cells.is_empty()).then(|| cells.join("; "))
}

fn check_goldens(name: &str, thinning: impl Fn(&BitGrid) -> BitGrid) {
    let failures: Vec<String> = golden_cases()
        .into_iter()
        .filter_map(|(case, input, expected)| {
            let diff = difference(&thinning(&read_free(&input)), &read_free(&expected))?;
            Some(format!("{case}: {diff}"))
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{name} differs from OpenCV:\n{}",
        failures.join("\n")
    );
}

#[test]
fn fast_thinning_reproduces_every_opencv_golden() {
    check_goldens("thin", thin);
}

#[test]
fn reference_thinning_reproduces_every_opencv_golden() {
    check_goldens("thin_reference", thin_reference);
}

#[test]
fn one_thinner_serves_grids_of_every_size_in_turn() {
    let mut thinner = Thinner::new();
    for (case, input, expected) in golden_cases() {
        let mut grid = read_free(&input);
        thinner.thin_in_place(&mut grid);
        assert_eq!(difference(&grid, &read_free(&expected)), None, "{case}");
    }
}

/// A random grid: noise of a random density, or filled discs and rectangles (the shapes of rooms
/// and corridors) with some noise punched in.
fn random_grid(width: usize, height: usize, seed: u64, blobs: bool) -> BitGrid {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let density: f64 = rng.random_range(0.0..1.0);
    if !blobs {
        return BitGrid::from_fn(width, height, |_, _| rng.random_bool(density));
    }
    let shapes: Vec<(bool, f64, f64, f64, f64)> = (0..rng.random_range(1..8))
        .map(|_| {
            let (w, h) = (width as f64, height as f64);
            (
                rng.random_bool(0.5),
                rng.random_range(0.0..w),
                rng.random_range(0.0..h),
                rng.random_range(1.0..w.max(2.0)),
                rng.random_range(1.0..h.max(2.0)),
            )
        })
        .collect();
    let holes = density * 0.1;
    BitGrid::from_fn(width, height, |col, row| {
        let (x, y) = (col as f64, row as f64);
        let inside = shapes.iter().any(|&(disc, cx, cy, sx, sy)| {
            if disc {
                ((x - cx) / sx).powi(2) + ((y - cy) / sy).powi(2) <= 0.25
            } else {
                (x - cx).abs() <= sx / 2.0 && (y - cy).abs() <= sy / 2.0
            }
        });
        inside && !rng.random_bool(holes)
    })
}

/// Widths anywhere up to ~150, often at a word boundary (63, 64, 65, 127, 128, 129).
fn width() -> impl Strategy<Value = usize> {
    prop_oneof![1usize..150, 62usize..67, 126usize..131]
}

fn grid() -> impl Strategy<Value = BitGrid> {
    (width(), 1usize..60, any::<u64>(), any::<bool>())
        .prop_map(|(w, h, seed, blobs)| random_grid(w, h, seed, blobs))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn fast_equals_reference(grid in grid()) {
        prop_assert_eq!(thin(&grid), thin_reference(&grid));
    }

    #[test]
    fn thinning_a_skeleton_changes_nothing(grid in grid()) {
        let skeleton = thin(&grid);
        prop_assert_eq!(thin(&skeleton), skeleton);
    }

    #[test]
    fn the_skeleton_lies_inside_the_input(grid in grid()) {
        let skeleton = thin(&grid);
        prop_assert!(skeleton.iter_ones().all(|(col, row)| grid.get(col, row)));
    }

    #[test]
    fn a_reused_thinner_forgets_the_previous_grid(first in grid(), second in grid()) {
        let mut thinner = Thinner::new();
        let mut grid = first;
        thinner.thin_in_place(&mut grid);
        let mut grid = second.clone();
        thinner.thin_in_place(&mut grid);
        prop_assert_eq!(grid, thin_reference(&second));
    }
}

fn thinmap(args: &[&Path]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .arg("thin")
        .args(args)
        .output()
        .expect("the thinmap binary runs")
}

#[test]
fn cli_thins_a_golden_input_to_its_skeleton() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let output = dir.path().join("skeleton.pgm");
    let golden = golden_dir();
    let run = thinmap(&[&golden.join("office_200.in.pgm"), &output]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let written = pgm::read_pgm(&output).expect("a PGM");
    assert!(written.pixels.iter().all(|&v| v == 0 || v == 255));
    let expected = read_free(&golden.join("office_200.zs.pgm"));
    assert_eq!(difference(&written.threshold(128), &expected), None);
}

#[test]
fn cli_bench_prints_the_median() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let input = golden_dir().join("t_shape.in.pgm");
    let output = dir.path().join("out.pgm");
    let run = Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .arg("thin")
        .args([&input, &output])
        .args(["--bench", "3"])
        .output()
        .expect("the thinmap binary runs");
    assert!(run.status.success());
    let stdout = String::from_utf8_lossy(&run.stdout);
    let median = stdout
        .lines()
        .find_map(|line| line.strip_prefix("thinning_median_ms="))
        .and_then(|ms| ms.parse::<f64>().ok());
    assert!(median.is_some_and(|ms| ms >= 0.0), "stdout: {stdout}");
    assert_eq!(read_free(&output), thin(&read_free(&input)));
}

#[test]
fn cli_refuses_a_bad_pgm_naming_the_file() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let bad = dir.path().join("broken.pgm");
    std::fs::write(&bad, b"P5\n4 4\n255\n\x00\x00").expect("writable");
    let output = dir.path().join("out.pgm");
    for input in [bad, dir.path().join("missing.pgm")] {
        let run = thinmap(&[&input, &output]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(&input.display().to_string()), "{stderr}");
        assert!(!output.exists());
    }
}
