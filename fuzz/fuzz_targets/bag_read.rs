// Included by bag_mcap_read.rs and bag_db3_read.rs: not a target of its own.

/// Reads every frame of the bag at `path`; an error must name the file and end the frames.
fn read(path: &std::path::Path) {
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    let reader = match BagReader::open(path, LogOptions::default(), &BagTopics::default()) {
        Ok(reader) => reader,
        Err(e) => return assert!(e.to_string().contains(&name), "{e}"),
    };
    let mut failed = false;
    for frame in reader.take(100_000) {
        assert!(!failed, "a frame after an error");
        match frame {
            Ok(frame) => assert!(frame.odom.is_finite() && frame.scan.angle_step_rad != 0.0),
            Err(e) => {
                assert!(e.to_string().contains(&name), "{e}");
                failed = true;
            }
        }
    }
}
