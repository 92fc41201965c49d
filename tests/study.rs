//! The indent study on a reduced grid: the library's finding, and `thinmap study indents`'s files.

use std::process::Command;

use thinmap::study::{indent_world, run_indent_study, smallest_branching_depth, IndentStudy};

fn grew(results: &[thinmap::study::IndentResult], graph: &str, depth_m: f64, noise: bool) -> bool {
    results
        .iter()
        .find(|r| r.graph == graph && r.case.depth_m == depth_m && r.case.noise == noise)
        .unwrap_or_else(|| panic!("{graph} at {depth_m} m, noise {noise} was run"))
        .grew_meet_point()
}

#[test]
fn thinning_branches_from_three_cells_deep_and_the_gvg_at_every_depth() {
    let study = IndentStudy {
        depths_m: vec![0.2, 0.3, 1.0],
        widths_m: vec![0.9],
        noise: vec![false, true],
    };
    let results = run_indent_study(&study).unwrap();
    assert_eq!(
        results.len(),
        3 * 3 + 3 * 2,
        "three graphs noise off, two on"
    );
    for noise in [false, true] {
        assert!(!grew(&results, "thinning", 0.2, noise), "noise {noise}");
        assert!(grew(&results, "thinning", 0.3, noise), "noise {noise}");
        assert_eq!(
            smallest_branching_depth(&results, "thinning", noise),
            Some(0.3)
        );
    }
    // Pruning removes the 0.3 m branch (it ends within clearance + τ) but not the 1 m one.
    assert!(!grew(&results, "pruned", 0.3, false));
    assert!(grew(&results, "pruned", 1.0, false));
    for depth_m in [0.2, 0.3, 1.0] {
        assert!(grew(&results, "gvg", depth_m, false), "gvg at {depth_m} m");
    }
}

#[test]
fn indent_worlds_refuse_sizes_out_of_range() {
    assert!(indent_world(0.0, 1.0).is_err());
    assert!(indent_world(0.5, f64::NAN).is_err());
    assert!(indent_world(0.5, 1.0).is_ok());
}

#[test]
fn cli_writes_the_table_and_plots_and_prints_the_smallest_depth() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("study");
    let output = Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .args(["study", "indents", "--depths", "0.1,0.4", "--widths", "0.6"])
        .args(["--noise", "off", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(
        stdout.contains("noise off: thinning grows a meet point from 0.4 m deep"),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(dir.join("indents.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 3, "{csv}");
    assert!(csv.starts_with("depth_m,width_m,noise,graph,meet_points,grew_meet_point\n"));
    assert!(csv.contains("0.4,0.6,false,thinning,1,true"), "{csv}");
    for plot in ["indents.png", "indents.svg"] {
        assert!(
            std::fs::metadata(dir.join(plot)).unwrap().len() > 0,
            "{plot}"
        );
    }
    // A folder thinmap did not write is refused, and left as it was.
    let mine = tmp.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "keep").unwrap();
    let refused = Command::new(env!("CARGO_BIN_EXE_thinmap"))
        .args([
            "study", "indents", "--depths", "0.1", "--widths", "0.6", "--noise", "off",
        ])
        .args(["--out", mine.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(mine.join("notes.txt")).unwrap(),
        "keep"
    );
    assert!(!mine.join("indents.csv").exists());
}
