//! The plan as files: a world file in the format of `worlds/*.ron` and a scenario that tours it.
//!
//! Written by hand rather than through a serializer so the text is stable and readable: numbers
//! to the millimetre with trailing zeros trimmed, one item a line.

use std::fmt::Write;

use super::FloorPlan;

/// Cruise speed a waypoint gets when the scenario does not say (m/s), as in `sim::Waypoint`.
const DEFAULT_SPEED_M_S: f64 = 0.5;
/// Time allowed per waypoint for turning and slowing down (seconds).
const TURN_ALLOWANCE_S: f64 = 3.0;

/// A length in metres to the millimetre, without trailing zeros ("12.4", "3", "-0.05").
fn metres(v: f64) -> String {
    let s = format!("{:.3}", v + 0.0);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

fn point(p: [f64; 2]) -> String {
    format!("({}, {})", metres(p[0]), metres(p[1]))
}

impl FloorPlan {
    /// The world file; `header` lines become `//` comments at the top.
    pub fn world_ron(&self, header: &[String]) -> String {
        let mut out = String::new();
        for line in header {
            let _ = writeln!(out, "// {line}");
        }
        out.push_str("(\n    walls: [\n");
        for w in &self.walls {
            let points: Vec<String> = w.points_m.iter().map(|&p| point(p)).collect();
            let name = if w.name.is_empty() {
                String::new()
            } else {
                format!("name: {:?}, ", w.name)
            };
            let closed = if w.closed { ", closed: true" } else { "" };
            let _ = writeln!(
                out,
                "        ({name}points: [{}], thickness: {}{closed}),",
                points.join(", "),
                metres(w.thickness_m)
            );
        }
        out.push_str("    ],\n    boxes: [\n");
        for f in &self.furniture {
            let _ = writeln!(
                out,
                "        (name: {:?}, center: {}, size: {}),",
                f.name,
                point(f.center_m),
                point(f.size_m)
            );
        }
        out.push_str("    ],\n    circles: [\n");
        for p in &self.pillars {
            let _ = writeln!(
                out,
                "        (name: {:?}, center: {}, radius: {}),",
                p.name,
                point(p.center_m),
                metres(p.radius_m)
            );
        }
        out.push_str("    ],\n)\n");
        out
    }

    /// Robot time the tour needs at the default waypoint speed, with time to turn (seconds).
    pub fn tour_duration_s(&self) -> f64 {
        let s = self.tour_length_m() / DEFAULT_SPEED_M_S
            + TURN_ALLOWANCE_S * self.tour_m.len() as f64
            + 10.0;
        s.ceil()
    }

    /// A scenario that drives the tour once through the world file `world` (a path relative to
    /// the scenario file), with the default robot, laser and odometry.
    pub fn scenario_ron(&self, world: &str, header: &[String]) -> String {
        let mut out = String::new();
        for line in header {
            let _ = writeln!(out, "// {line}");
        }
        let _ = writeln!(out, "(\n    world: {world:?},");
        let _ = writeln!(
            out,
            "    start: (x: {}, y: {}, heading_deg: {}),",
            metres(self.start[0]),
            metres(self.start[1]),
            metres(self.start[2].to_degrees())
        );
        out.push_str("    drive: (\n        waypoints: [\n");
        for p in &self.tour_m {
            let _ = writeln!(
                out,
                "            (x: {}, y: {}),",
                metres(p[0]),
                metres(p[1])
            );
        }
        out.push_str("        ],\n        at_end: Stop,\n    ),\n");
        let _ = writeln!(out, "    duration_s: {},", self.tour_duration_s());
        let _ = writeln!(out, "    seed: {},\n)", self.seed);
        out
    }
}
