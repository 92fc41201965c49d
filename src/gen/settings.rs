//! Generator settings: the serde form (for files and sweeps) and its validated form.

use serde::{Deserialize, Serialize};

use super::GenError;

/// Smallest floor side (metres): one corridor with a band of rooms on each side.
pub const MIN_SIDE_M: f64 = 12.0;
/// Largest floor side (metres): a 500 m floor already holds thousands of rooms.
pub const MAX_SIDE_M: f64 = 500.0;
/// Rooms are at least this wide along their corridor (metres).
pub const MIN_ROOM_WIDTH_M: f64 = 3.0;
/// Rooms are at least this deep, away from their corridor (metres).
pub const MIN_ROOM_DEPTH_M: f64 = 3.5;
/// The deepest indent (metres): deeper ones would reach the tour's lane through a shallow room.
pub const MAX_INDENT_DEPTH_M: f64 = 1.0;
/// The shallowest indent (metres): half a 10 cm cell.
pub const MIN_INDENT_DEPTH_M: f64 = 0.05;

/// How to generate an office floor. Lengths in metres.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct GenSpec {
    /// Floor size (width along x, height along y), metres, each in [12, 500] (default: (40, 30)).
    pub size_m: (f64, f64),
    /// Number of rooms; `None` fits rooms about 5 m wide (default: None).
    pub rooms: Option<usize>,
    /// Corridor width between wall centre lines, metres, in [1.5, 5] (default: 2.0).
    pub corridor_width_m: f64,
    /// Door width (free gap), metres, in [0.8, 2.0] (default: 1.0).
    pub door_width_m: f64,
    /// Depths the indents in corridor walls are drawn from, metres, each in [0.05, 1.0];
    /// empty for no indents (default: [0.1, 0.2, 0.3, 0.5, 0.8]).
    pub indent_depths_m: Vec<f64>,
    /// Mean spacing of indents along a room's corridor wall, metres, in [1, 1000]
    /// (default: 6.0).
    pub indent_spacing_m: f64,
    /// Furniture (boxes) and pillars (circles) in the rooms (default: true).
    pub furniture: bool,
}

impl Default for GenSpec {
    fn default() -> Self {
        Self {
            size_m: (40.0, 30.0),
            rooms: None,
            corridor_width_m: 2.0,
            door_width_m: 1.0,
            indent_depths_m: vec![0.1, 0.2, 0.3, 0.5, 0.8],
            indent_spacing_m: 6.0,
            furniture: true,
        }
    }
}

/// A [`GenSpec`] whose numbers are in range (the room count is checked against the layout when
/// generating); its fields read through it.
#[derive(Clone, Debug, PartialEq)]
pub struct GenSettings(GenSpec);

impl GenSettings {
    /// Floor width along x, metres.
    pub fn width_m(&self) -> f64 {
        self.0.size_m.0
    }

    /// Floor height along y, metres.
    pub fn height_m(&self) -> f64 {
        self.0.size_m.1
    }
}

impl std::ops::Deref for GenSettings {
    type Target = GenSpec;

    fn deref(&self) -> &GenSpec {
        &self.0
    }
}

fn in_range(field: &str, value: f64, min: f64, max: f64) -> Result<f64, GenError> {
    Ok(crate::out_of_range::in_range(field, value, min, max)?)
}

impl TryFrom<&GenSpec> for GenSettings {
    type Error = GenError;

    fn try_from(s: &GenSpec) -> Result<Self, GenError> {
        let indent_depths_m = s
            .indent_depths_m
            .iter()
            .enumerate()
            .map(|(index, &value)| {
                in_range(
                    &format!("indent_depths_m[{index}]"),
                    value,
                    MIN_INDENT_DEPTH_M,
                    MAX_INDENT_DEPTH_M,
                )
            })
            .collect::<Result<Vec<f64>, GenError>>()?;
        let size_m = (
            in_range("size_m.0", s.size_m.0, MIN_SIDE_M, MAX_SIDE_M)?,
            in_range("size_m.1", s.size_m.1, MIN_SIDE_M, MAX_SIDE_M)?,
        );
        Ok(GenSettings(GenSpec {
            size_m,
            rooms: s.rooms,
            corridor_width_m: in_range("corridor_width_m", s.corridor_width_m, 1.5, 5.0)?,
            door_width_m: in_range("door_width_m", s.door_width_m, 0.8, 2.0)?,
            indent_depths_m,
            indent_spacing_m: in_range("indent_spacing_m", s.indent_spacing_m, 1.0, 1000.0)?,
            furniture: s.furniture,
        }))
    }
}
