//! A run as an MCAP recording for Foxglove: JSON messages with Foxglove's schemas on `/scan`
//! (`foxglove.LaserScan`), `/map` (`foxglove.Grid`), `/topology` (`foxglove.SceneUpdate`) and
//! `/tf` (`foxglove.FrameTransform`). Times come from the run; the same inputs give the same bytes.

mod schemas;

use std::collections::BTreeMap;
use std::io::{Seek, Write};

use base64::Engine;
use serde_json::{json, Value};

pub use schemas::{schema, FRAME_TRANSFORM, GRID, LASER_SCAN, SCENE_UPDATE};

use crate::features::CornerKind;
use crate::frame::LaserScan;
use crate::geom::{CellState, Pose2};
use crate::render::{colour, CornerMark, GraphLayer, MapRaster, MarkKind};

/// The fixed frame maps, graphs and poses are given in.
pub const WORLD_FRAME: &str = "world";

/// Topics in the order their channels are added, with their schemas.
pub const TOPICS: [(&str, &str); 4] = [
    ("/scan", LASER_SCAN),
    ("/map", GRID),
    ("/topology", SCENE_UPDATE),
    ("/tf", FRAME_TRANSFORM),
];

#[derive(Debug, thiserror::Error)]
pub enum McapOutError {
    #[error("cannot write the MCAP recording ({topic}): {source}")]
    Mcap {
        topic: &'static str,
        source: mcap::McapError,
    },
    #[error(
        "message time {time_s} s on {topic} is not a finite time ≥ 0 that fits in u64 nanoseconds"
    )]
    Time { topic: &'static str, time_s: f64 },
}

/// Writes a run's messages into an MCAP file as they come.
pub struct RunRecorder<W: Write + Seek> {
    writer: mcap::Writer<W>,
    /// Channel id and next sequence number, by topic index in [`TOPICS`].
    channels: [(u16, u32); 4],
}

const SCAN: usize = 0;
const MAP: usize = 1;
const TOPOLOGY: usize = 2;
const TF: usize = 3;

impl<W: Write + Seek> RunRecorder<W> {
    /// Starts a recording with the four channels; uncompressed, so no codec is needed to read it.
    pub fn new(sink: W) -> Result<Self, McapOutError> {
        let error = |source| McapOutError::Mcap {
            topic: "header",
            source,
        };
        let options = mcap::WriteOptions::new()
            .compression(None)
            .library("thinmap");
        let mut writer = options.create(sink).map_err(error)?;
        let mut channels = [(0, 0); 4];
        for (slot, (topic, name)) in channels.iter_mut().zip(TOPICS) {
            let data = schema(name).unwrap_or_default();
            let schema_id = writer
                .add_schema(name, "jsonschema", &data)
                .map_err(error)?;
            let id = writer
                .add_channel(schema_id, topic, "json", &BTreeMap::new())
                .map_err(error)?;
            *slot = (id, 0);
        }
        Ok(Self { writer, channels })
    }

    /// One scan, its origin at `pose` in `frame_id` (e.g. the laser's mount on `robot`).
    /// No-returns are written as range 0 with intensity 0 (JSON has no infinity); returns have
    /// intensity 1.
    pub fn scan(
        &mut self,
        time_s: f64,
        frame_id: &str,
        pose: &Pose2,
        scan: &LaserScan,
    ) -> Result<(), McapOutError> {
        let (ranges, intensities): (Vec<f64>, Vec<f64>) = scan
            .ranges_m
            .iter()
            .map(|&r| {
                if scan.is_return(r) {
                    (r, 1.0)
                } else {
                    (0.0, 0.0)
                }
            })
            .unzip();
        let last = scan.beam_angle_rad(scan.ranges_m.len().saturating_sub(1));
        let message = json!({
            "timestamp": stamp(time_s),
            "frame_id": frame_id,
            "pose": pose_json(pose),
            "start_angle": scan.start_angle_rad,
            "end_angle": last,
            "ranges": ranges,
            "intensities": intensities,
        });
        self.write(SCAN, time_s, &message)
    }

    /// The occupancy raster in the world frame. Each cell is 5 bytes: `red`, `green`, `blue`,
    /// `alpha` (the figures' greys, which Foxglove draws as they are) and `occupancy` (INT8: −1
    /// unknown, 0 free, 100 occupied, as ROS maps have it); rows run from the bottom (y-major).
    pub fn map(&mut self, time_s: f64, raster: &MapRaster) -> Result<(), McapOutError> {
        let f = &raster.frame;
        let mut data = Vec::with_capacity(f.width * f.height * 5);
        for row in (0..f.height).rev() {
            for col in 0..f.width {
                let state = raster.cells.get(row * f.width + col);
                let (c, occupancy) = match state {
                    Some(CellState::Free) => (colour::FREE, 0i8),
                    Some(CellState::Occupied) => (colour::OCCUPIED, 100),
                    _ => (colour::UNKNOWN, -1),
                };
                data.extend([c.0, c.1, c.2, 255, occupancy as u8]);
            }
        }
        let field = |name: &str, offset: usize, kind: u8| json!({ "name": name, "offset": offset, "type": kind });
        let message = json!({
            "timestamp": stamp(time_s),
            "frame_id": WORLD_FRAME,
            "pose": pose_json(&Pose2::new(f.origin_m[0], f.origin_m[1], 0.0)),
            "column_count": f.width,
            "cell_size": { "x": f.resolution_m, "y": f.resolution_m },
            "row_stride": f.width * 5,
            "cell_stride": 5,
            "fields": [field("red", 0, 1), field("green", 1, 1), field("blue", 2, 1),
                       field("alpha", 3, 1), field("occupancy", 4, 2)],
            "data": base64::engine::general_purpose::STANDARD.encode(&data),
        });
        self.write(MAP, time_s, &message)
    }

    /// The graph and corners in the world frame, replacing the previous update: entity `edges`
    /// (one line strip an edge), one entity a node kind (`node/junction`, …; spheres) and
    /// `corners` (spheres, with an arrow along α), in the figures' colours.
    pub fn topology(
        &mut self,
        time_s: f64,
        graph: &GraphLayer,
        corners: &[CornerMark],
    ) -> Result<(), McapOutError> {
        let t = stamp(time_s);
        let entity = |id: String, extra: Value| {
            let mut e = json!({
                "timestamp": t, "frame_id": WORLD_FRAME, "id": id,
                "lifetime": { "sec": 0, "nsec": 0 }, "frame_locked": false, "metadata": [],
                "arrows": [], "cubes": [], "spheres": [], "cylinders": [], "lines": [],
                "triangles": [], "models": [], "texts": [],
            });
            if let (Some(e), Some(extra)) = (e.as_object_mut(), extra.as_object()) {
                e.extend(extra.clone());
            }
            e
        };
        let lines: Vec<Value> = graph
            .edges_m
            .iter()
            .map(|edge| {
                let points: Vec<Value> = edge.iter().map(|p| point(*p, 0.0)).collect();
                json!({ "type": 0, "pose": pose_json(&Pose2::IDENTITY), "thickness": 0.05,
                        "scale_invariant": false, "points": points,
                        "color": rgba(colour::EDGE), "colors": [], "indices": [] })
            })
            .collect();
        let mut entities = vec![entity("edges".into(), json!({ "lines": lines }))];
        for kind in MarkKind::ALL {
            let spheres: Vec<Value> = graph
                .marks
                .iter()
                .filter(|m| m.kind == kind)
                .map(|m| sphere(m.position_m, 0.15, kind.colour()))
                .collect();
            if !spheres.is_empty() {
                let id = format!("node/{}", kind.label().replace(' ', "_"));
                entities.push(entity(id, json!({ "spheres": spheres })));
            }
        }
        if !corners.is_empty() {
            let spheres: Vec<Value> = corners
                .iter()
                .map(|c| {
                    let size = if c.kind == CornerKind::Concave {
                        0.12
                    } else {
                        0.08
                    };
                    sphere(c.position_m, size, colour::CORNER)
                })
                .collect();
            let arrows: Vec<Value> = corners
                .iter()
                .map(|c| {
                    let at = Pose2::new(c.position_m[0], c.position_m[1], c.alpha_rad);
                    json!({ "pose": pose_json(&at), "shaft_length": 0.2, "shaft_diameter": 0.03,
                            "head_length": 0.08, "head_diameter": 0.07,
                            "color": rgba(colour::CORNER) })
                })
                .collect();
            entities.push(entity(
                "corners".into(),
                json!({ "spheres": spheres, "arrows": arrows }),
            ));
        }
        let message = json!({
            "deletions": [{ "timestamp": t, "type": 1, "id": "" }],
            "entities": entities,
        });
        self.write(TOPOLOGY, time_s, &message)
    }

    /// `parent_from_child` as a transform (world → robot; world → robot_true in simulation).
    pub fn tf(
        &mut self,
        time_s: f64,
        parent: &str,
        child: &str,
        parent_from_child: &Pose2,
    ) -> Result<(), McapOutError> {
        let pose = pose_json(parent_from_child);
        let message = json!({
            "timestamp": stamp(time_s),
            "parent_frame_id": parent,
            "child_frame_id": child,
            "translation": pose["position"],
            "rotation": pose["orientation"],
        });
        self.write(TF, time_s, &message)
    }

    /// Writes the summary and hands back the sink.
    pub fn finish(mut self) -> Result<W, McapOutError> {
        let error = |source| McapOutError::Mcap {
            topic: "summary",
            source,
        };
        self.writer.finish().map_err(error)?;
        Ok(self.writer.into_inner())
    }

    fn write(&mut self, topic: usize, time_s: f64, message: &Value) -> Result<(), McapOutError> {
        let name = TOPICS[topic].0;
        let time_ns = nanoseconds(time_s).ok_or(McapOutError::Time {
            topic: name,
            time_s,
        })?;
        let (channel_id, sequence) = &mut self.channels[topic];
        let header = mcap::records::MessageHeader {
            channel_id: *channel_id,
            sequence: *sequence,
            log_time: time_ns,
            publish_time: time_ns,
        };
        *sequence += 1;
        // A `Value` always serializes.
        let data = serde_json::to_vec(message).unwrap_or_default();
        self.writer
            .write_to_known_channel(&header, &data)
            .map_err(|source| McapOutError::Mcap {
                topic: name,
                source,
            })
    }
}

fn nanoseconds(time_s: f64) -> Option<u64> {
    let ns = (time_s * 1e9).round();
    (ns.is_finite() && ns >= 0.0 && ns < u64::MAX as f64).then_some(ns as u64)
}

/// `{sec, nsec}`; an invalid time (rejected when written) stamps as zero.
fn stamp(time_s: f64) -> Value {
    let ns = nanoseconds(time_s).unwrap_or(0);
    json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

fn point(p: [f64; 2], z: f64) -> Value {
    json!({ "x": p[0], "y": p[1], "z": z })
}

fn pose_json(pose: &Pose2) -> Value {
    let half = pose.theta / 2.0;
    json!({
        "position": point([pose.x, pose.y], 0.0),
        "orientation": { "x": 0.0, "y": 0.0, "z": half.sin(), "w": half.cos() },
    })
}

fn rgba(c: colour::Rgb) -> Value {
    let [r, g, b] = c.unit();
    json!({ "r": r, "g": g, "b": b, "a": 1.0 })
}

fn sphere(p: [f64; 2], diameter_m: f64, c: colour::Rgb) -> Value {
    json!({
        "pose": pose_json(&Pose2::new(p[0], p[1], 0.0)),
        "size": { "x": diameter_m, "y": diameter_m, "z": diameter_m },
        "color": rgba(c),
    })
}
