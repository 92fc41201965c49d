//! The serde form of a world file (`worlds/*.ron`), before validation.
//!
//! Lengths in metres, angles in degrees (the file's unit; radians inside). Lists default to empty;
//! the geometry of an item (its points, centre, size) has no default, so forgetting it is an error.

use serde::Deserialize;

/// A world file.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorldSpec {
    /// Walls: polylines with a thickness (default: none).
    pub walls: Vec<WallSpec>,
    /// Boxes, optionally rotated (default: none).
    pub boxes: Vec<BoxSpec>,
    /// Simple polygons, convex or not (default: none).
    pub polygons: Vec<PolygonSpec>,
    /// Circles, e.g. pillars (default: none).
    pub circles: Vec<CircleSpec>,
    /// Kinematic objects with a scripted motion (default: none).
    pub movables: Vec<MovableSpec>,
}

/// A wall: a polyline of at least two points, thickened symmetrically, with mitred joints.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Name for checks and messages (default: "", unnamed).
    #[serde(default)]
    pub name: String,
    /// The wall's centre line, in metres (required).
    pub points: Vec<(f64, f64)>,
    /// Full thickness in metres (default: 0.1).
    #[serde(default = "default_thickness")]
    pub thickness: f64,
    /// Joins the last point back to the first, making a closed ring of wall (default: false).
    #[serde(default)]
    pub closed: bool,
}

fn default_thickness() -> f64 {
    0.1
}

/// A rectangle, `size` = (width along its x, height along its y), rotated about its centre.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Name for checks and messages (default: "", unnamed).
    #[serde(default)]
    pub name: String,
    /// Centre in metres (required).
    pub center: (f64, f64),
    /// (width, height) in metres (required).
    pub size: (f64, f64),
    /// Rotation counter-clockwise in degrees (default: 0).
    #[serde(default)]
    pub angle_deg: f64,
}

/// A simple polygon (no self-intersection), in either orientation.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolygonSpec {
    /// Name for checks and messages (default: "", unnamed).
    #[serde(default)]
    pub name: String,
    /// Vertices in metres, at least three (required).
    pub points: Vec<(f64, f64)>,
}

/// A disc.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircleSpec {
    /// Name for checks and messages (default: "", unnamed).
    #[serde(default)]
    pub name: String,
    /// Centre in metres (required).
    pub center: (f64, f64),
    /// Radius in metres (required).
    pub radius: f64,
}

/// The shape of a movable object, as it stands at time 0.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ShapeSpec {
    Box {
        center: (f64, f64),
        size: (f64, f64),
        #[serde(default)]
        angle_deg: f64,
    },
    Circle {
        center: (f64, f64),
        radius: f64,
    },
    Polygon {
        points: Vec<(f64, f64)>,
    },
}

/// A scripted motion: a pure function of time, applied to the shape as it stands at time 0.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum MotionSpec {
    /// Translates by `offset` (metres) at constant speed during [`start_s`, `start_s + duration_s`],
    /// then stays (a sliding door, a box that is moved).
    Slide {
        offset: (f64, f64),
        start_s: f64,
        duration_s: f64,
    },
    /// Rotates by `angle_deg` about `hinge` (metres) during [`start_s`, `start_s + duration_s`],
    /// then stays (a swinging door).
    Swing {
        hinge: (f64, f64),
        angle_deg: f64,
        start_s: f64,
        duration_s: f64,
    },
    /// Walks a closed loop through `path` (metres; the shape's position at time 0 is `path[0]`)
    /// at `speed_m_s`, forever (a person).
    Loop {
        path: Vec<(f64, f64)>,
        speed_m_s: f64,
    },
}

/// A kinematic object: it moves by its script and pushes nothing (the robot stops at it).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovableSpec {
    /// Name for checks and messages (default: "", unnamed).
    #[serde(default)]
    pub name: String,
    /// The shape at time 0 (required).
    pub shape: ShapeSpec,
    /// How it moves (required).
    pub motion: MotionSpec,
}
