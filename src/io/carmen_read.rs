//! Reading CARMEN logs (plain or gzip) into [`SensorFrame`](crate::frame::SensorFrame)s.
//!
//! Line types read: `FLASER` (old style: readings and two poses, no angles), `ROBOTLASER1`
//! (self-describing angles, maximum range and laser pose), `ODOM`, `TRUEPOS` (thinmap's simulated
//! logs: the true pose, given to the scans after it until the next TRUEPOS) and `PARAM` (the
//! front laser's offset, maximum and resolution). Other types (`NEFF`, `RLASER`, `SYNC`…) are
//! skipped and counted by tag; `#` lines are comments.
//!
//! Conventions, where the format leaves them open:
//! - A FLASER line of 181 or 361 readings spans −90°..+90° inclusive. 180 or 360 readings are 1° or
//!   0.5° apart and start at `first_beam_angle_deg` (default −90°): CARMEN's own reader
//!   (`carmen_laser_guess_fov`: "179 degrees, last beam ignored") reads them as a 181/361-beam scan
//!   without its +90° beam. The logs' PARAM lines give no start angle (079 gives
//!   `laser_front_laser_resolution 0.5`), but the Intel corrected poses do: its map is sharpest
//!   with the first beam at −90°, worse at −89.5° (the centred fan) or −90.5° (tested).
//! - FLASER `x y theta` is the laser's pose in the world (CARMEN's `laser_pose`); the robot's
//!   logged (corrected) pose is that pose moved back by the PARAM laser offset, so the laser lands
//!   where the log put it. The Freiburg 079 corrected log (`robot_frontlaser_offset -0.04`) agrees:
//!   its map is sharpest with the laser exactly at `x y theta` (tested). ROBOTLASER1 logs both
//!   poses; their difference is the laser's offset.
//! - No-returns stay in the ranges as logged; [`LaserScan::is_return`](crate::frame::LaserScan)
//!   decides with the maximum: ROBOTLASER1's own, else PARAM `robot_front_laser_max`, else
//!   [`FLASER_DEFAULT_MAX_RANGE_M`], unless a setting overrides it.
//! - Timestamps are the IPC timestamps; [`LogSummary::duration_s`] is `None` when they are all
//!   equal (corrected logs may carry only zeros).

mod error;
mod fields;
mod line;
mod reader;
mod settings;
mod summary;

pub use error::{CarmenError, FieldProblem, LineKind};
pub use reader::{flaser_beams, read_log, CarmenLog, CarmenReader, FLASER_DEFAULT_MAX_RANGE_M};
pub use settings::{LogOptions, LogSettings, LogSettingsError, PoseSource};
pub use summary::{LaserParams, LogSummary};
