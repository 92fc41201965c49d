//! `poses.txt`: the pose each scan of a run or replay was inserted at, one line per scan,
//! `timestamp x y theta` (seconds, metres, radians), the format of the shared
//! `*.poses_at_raw_timestamps.txt` files too, so any of them can be scored against relations.
//!
//! Timestamps are written as the log wrote them ([`Stamp`]): relations name scans by their
//! stamp's text, and `{}` of the parsed `f64` drops a log's trailing zeros (`976052857.33753` for
//! `976052857.337530`). Poses are written at 6 decimals (1 µm, 1 µrad), so the same poses give
//! the same bytes on every machine.

use std::fmt::Write as _;
use std::io;
use std::path::Path;

use super::table::{read_text, rows, TableError};
pub use crate::frame::Stamp;
use crate::geom::Pose2;
use crate::io::write_atomically;

/// A poses.txt file's error: the file, the line and the field.
pub type PosesTxtError = TableError;

const FIELDS: [&str; 4] = ["timestamp", "x", "y", "theta"];

/// The first line of every poses.txt (readers skip `#` lines).
const HEADER: &str = "# timestamp x y theta (s, m, m, rad): the pose each scan was inserted at\n";

/// Writes `rows` (a scan's stamp and the pose it was inserted at) to `path`, atomically: see
/// [`poses_txt`].
pub fn write_poses_txt(path: &Path, rows: &[(Stamp, Pose2)]) -> io::Result<()> {
    write_atomically(path, poses_txt(rows, path)?.as_bytes())
}

/// The text of poses.txt for `rows`. A stamp or pose that is not finite is refused, naming its
/// row (and `path`, the file it was for), since no reader could take it back.
pub fn poses_txt(rows: &[(Stamp, Pose2)], path: &Path) -> io::Result<String> {
    let mut text = String::from(HEADER);
    for (k, (stamp, pose)) in rows.iter().enumerate() {
        if !(stamp.time_s.is_finite() && pose.is_finite()) {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "{}: row {}: {stamp} {pose:?} is not finite",
                    path.display(),
                    k + 1
                ),
            ));
        }
        let _ = writeln!(
            text,
            "{stamp} {:.6} {:.6} {:.6}",
            pose.x, pose.y, pose.theta
        );
    }
    Ok(text)
}

/// The first line of every loops.txt.
const LOOPS_HEADER: &str =
    "# t1 t2 x y z roll pitch yaw (s, s, m, m, m, rad, rad, rad): each loop accepted, \
     the pose of t2's scan in t1's frame, as a relations file writes it\n";

/// The text of loops.txt for `rows` (the stamps of a loop's two keyframe scans and the pose
/// of the second in the first's frame): the relations format of Kümmerle et al., so the loops
/// can be scored against any poses as relations are. A row that is not finite is refused, as
/// in [`poses_txt`].
pub fn loops_txt(rows: &[(Stamp, Stamp, Pose2)], path: &Path) -> io::Result<String> {
    let mut text = String::from(LOOPS_HEADER);
    for (k, (from, to, pose)) in rows.iter().enumerate() {
        if !(from.time_s.is_finite() && to.time_s.is_finite() && pose.is_finite()) {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "{}: row {}: {from} {to} {pose:?} is not finite",
                    path.display(),
                    k + 1
                ),
            ));
        }
        let _ = writeln!(
            text,
            "{from} {to} {:.6} {:.6} 0 0 0 {:.6}",
            pose.x, pose.y, pose.theta
        );
    }
    Ok(text)
}

/// Reads a poses.txt (or any file of `timestamp x y theta` lines) as (timestamp,
/// `world_from_robot`), in file order.
pub fn read_poses_txt(path: &Path) -> Result<Vec<(f64, Pose2)>, PosesTxtError> {
    parse_poses_txt(&read_text(path)?, path)
}

/// Reads a poses.txt's text; `path` names it in errors.
pub fn parse_poses_txt(text: &str, path: &Path) -> Result<Vec<(f64, Pose2)>, PosesTxtError> {
    Ok(rows(text, path, &FIELDS)?
        .into_iter()
        .map(|[t, x, y, theta]| (t, Pose2::new(x, y, theta)))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stamp(text: &str) -> Stamp {
        Stamp::parse(text).unwrap()
    }

    #[test]
    fn a_stamp_keeps_the_decimals_its_log_wrote() {
        for text in [
            "976052857.337530",
            "976052857.000000",
            "0.2",
            "1216.630413",
            "12",
            "-3.50",
        ] {
            let s = stamp(text);
            assert_eq!(s.to_string(), text);
            assert_eq!(s.time_s, text.parse::<f64>().unwrap());
        }
        assert_eq!(stamp("976052857.337530").decimals, 6);
        assert_eq!(
            format!("{}", stamp("976052857.337530").time_s),
            "976052857.33753"
        );
        for bad in [
            "",
            ".",
            "-",
            "1e3",
            "inf",
            "NaN",
            "1.2.3",
            " 1",
            "0x10",
            &"9".repeat(400),
        ] {
            assert_eq!(Stamp::parse(bad), None, "{bad:?}");
        }
        assert_eq!(Stamp::parse(&format!("1.{}", "0".repeat(256))), None);
    }

    #[test]
    fn written_poses_read_back_with_their_stamps_text() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("poses.txt");
        let rows = [
            (
                stamp("976052857.337530"),
                Pose2::new(1.234_567_8, -0.5, 3.1),
            ),
            (stamp("0.2"), Pose2::new(-12_345.6, 0.000_000_4, -1e-9)),
        ];
        write_poses_txt(&path, &rows).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text,
            format!(
                "{HEADER}976052857.337530 1.234568 -0.500000 3.100000\n\
                 0.2 -12345.600000 0.000000 -0.000000\n"
            )
        );
        let back = read_poses_txt(&path).unwrap();
        assert_eq!(back.len(), 2);
        for ((s, pose), (t, read)) in rows.iter().zip(&back) {
            assert_eq!(s.time_s, *t);
            for (a, b) in [(pose.x, read.x), (pose.y, read.y), (pose.theta, read.theta)] {
                assert!((a - b).abs() <= 0.5e-6, "{pose:?} {read:?}");
            }
        }
        write_poses_txt(&path, &rows).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            text,
            "deterministic"
        );
    }

    #[test]
    fn a_pose_that_is_not_finite_is_not_written() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("poses.txt");
        let rows = [
            (stamp("1.0"), Pose2::IDENTITY),
            (stamp("2.0"), Pose2::new(f64::NAN, 0.0, 0.0)),
        ];
        let e = write_poses_txt(&path, &rows).unwrap_err();
        assert!(e.to_string().contains("row 2"), "{e}");
        assert!(!path.exists());
    }

    #[test]
    fn bad_lines_name_the_file_the_line_and_the_field() {
        let error = |text: &str| {
            parse_poses_txt(text, Path::new("poses.txt"))
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            error("# header\n1 0 0 0\n2 0 0\n"),
            "poses.txt:3: 3 fields, expected 4 (timestamp x y theta)"
        );
        assert_eq!(
            error("1 0 0 0\n\n2 0 north 0\n"),
            "poses.txt:3: field 3 (y): \"north\" is not a number"
        );
        assert_eq!(
            error("nan 0 0 0\n"),
            "poses.txt:1: field 1 (timestamp): \"nan\" is not finite"
        );
        let missing = read_poses_txt(Path::new("/nonexistent/poses.txt")).unwrap_err();
        assert!(missing
            .to_string()
            .starts_with("/nonexistent/poses.txt: cannot read"));
    }

    proptest::proptest! {
        /// Any text gives poses or a located error, never a panic; any text a stamp.
        #[test]
        fn arbitrary_text_never_panics(text in "\\PC*") {
            if let Err(e) = parse_poses_txt(&text, Path::new("poses.txt")) {
                proptest::prop_assert!(e.to_string().starts_with("poses.txt:"));
            }
            let _ = Stamp::parse(&text);
        }

        /// A stamp of up to 9 whole digits and 6 decimals, as CARMEN writes them, reads back to
        /// the same text.
        #[test]
        fn carmen_stamps_print_as_written(whole in 0u64..1_000_000_000, micros in 0u32..1_000_000) {
            let text = format!("{whole}.{micros:06}");
            proptest::prop_assert_eq!(stamp(&text).to_string(), text);
        }
    }
}
