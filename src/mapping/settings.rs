//! The mapper's settings: the grid's, and how far around each scan the skeleton is redone.

use serde::{Deserialize, Serialize};

use crate::grid::{GridConfig, GridSettings, HoleLimits};
use crate::out_of_range::OutOfRange;

use super::MAX_STORE_WINDOW_CELLS;

/// The mapper's settings as written in scenario files; [`MappingConfig::try_from`] checks them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MappingSettings {
    /// The occupancy grid (cells, windows, sensor model, eviction of far windows: on by default
    /// with `evict_far_windows`, beyond `keep_radius_m`).
    pub grid: GridSettings,
    /// How far beyond the cells a scan touched the global skeleton is replaced, metres: thinning
    /// moves the skeleton up to about the local clearance away from a change of free space
    /// (default: 1.0).
    pub influence_m: f64,
    /// How far beyond the replaced zone free space is thinned with it, metres, so that the thinned
    /// region's border neither creates nor cuts branches inside the zone; it should exceed the
    /// clearance of the widest corridor the map has (default: 2.5).
    pub margin_m: f64,
    /// The widest the zone grows beyond the cells a scan touched, metres: where the new skeleton
    /// differs from the stored one just outside the zone, the change reached beyond it, and the
    /// zone grows up to this (default: 4.0; at least `influence_m`).
    pub influence_max_m: f64,
    /// The widest the margin grows, metres: where a skeleton cell of the zone is nearer the
    /// region's border than to any cell that is not free, the border may have shaped it, and
    /// the margin grows up to this (default: 8.0, the clearance of a 16 m hall; at least the
    /// thinned margin).
    pub margin_max_m: f64,
    /// A node re-derived within this distance of a node of the same kind that the scan replaced
    /// takes over that node's id, metres (default: 0.15, one and a half cells).
    pub id_match_radius_m: f64,
    /// Holes of the free space closed before thinning: stages, not the paper's, each one loop
    /// fewer (see `topology.stages` in the reports).
    pub holes: HoleSettings,
    /// Find the final map's rooms and doors (rooms.png, rooms.json, rooms_overlay.png beside
    /// graph.json, and room and door nodes in it) (default: false). Left out of reports when off.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub rooms: bool,
    /// With `rooms`: what makes a door and a room (default: [`RoomSettings`]'s, doors 0.7 to
    /// 1.6 m). Left out of reports at its defaults.
    #[serde(skip_serializing_if = "RoomSettings::is_default")]
    pub room_settings: RoomSettings,
}

/// What makes a door and a room (the `rooms` stage after a map is made, `crate::rooms`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RoomSettings {
    /// A door's free width, metres (default: 0.7 to 1.6, doors of buildings).
    pub door_min_m: f64,
    pub door_max_m: f64,
    /// A door's clearance is at most this share of the clearance of the spaces on both sides
    /// (default: 0.8).
    pub narrower_ratio: f64,
    /// Regions smaller than this are given to the rooms around them, m² (default: 1.0).
    pub min_room_m2: f64,
}

impl Default for RoomSettings {
    fn default() -> Self {
        Self {
            door_min_m: 0.7,
            door_max_m: 1.6,
            narrower_ratio: 0.8,
            min_room_m2: 1.0,
        }
    }
}

impl RoomSettings {
    /// Each number in its range: a door 0 to 10 m wide, its narrowest no wider than its widest;
    /// the ratio in (0, 1]; rooms of 0 to 10⁶ m².
    pub fn check(&self) -> Result<(), OutOfRange> {
        check(
            "door_min_m",
            self.door_min_m,
            self.door_min_m > 0.0 && self.door_min_m <= 10.0,
            || "a width in (0, 10] metres".into(),
        )?;
        check(
            "door_max_m",
            self.door_max_m,
            self.door_max_m >= self.door_min_m && self.door_max_m <= 10.0,
            || "a width in [door_min_m, 10] metres".into(),
        )?;
        check(
            "narrower_ratio",
            self.narrower_ratio,
            self.narrower_ratio > 0.0 && self.narrower_ratio <= 1.0,
            || "a ratio in (0, 1]".into(),
        )?;
        check(
            "min_room_m2",
            self.min_room_m2,
            (0.0..=1e6).contains(&self.min_room_m2),
            || "an area in [0, 1000000] m²".into(),
        )
    }

    /// Whether these are the defaults (reports leave them out then).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// The free-space stages before thinning, in pipeline order: the opening, then the two
/// hole-closing stages. A hole (a bounded 4-connected patch of cells that are not free) is
/// closed, made free for thinning, when its bounding box is at most the size given a side;
/// `None` turns a stage off. The grid keeps its cells, and clearance still sees the occupied
/// ones: an edge through a closed obstacle has clearance 0 there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HoleSettings {
    /// `open_free_space`: free space narrower than a square's side is taken out before
    /// thinning (a morphological opening by that square), the square's side being the largest
    /// odd number of cells within this width, metres (at least three cells): the notches of a
    /// wall whose face lies on a cell boundary, whose returns fall on both sides of it, and
    /// slits between returns. `Some(0.3)` ([`Self::OPEN_FREE_SPACE_M`]:
    /// three 10 cm cells, below any robot's width; a door or a passage between furniture is
    /// wider) turns it on. Default: off, and reported beside (`stability.shift_batch`): it also
    /// cuts the tips of acute corners of free space, so it moves the ends of the branches that
    /// thinning grows into them past the boundary-edge clearance, and the paper's claims are
    /// judged without it.
    pub open_free_space_m: Option<f64>,
    /// `close_unknown_holes`: artefact holes, unknown cells only, that the laser never saw into
    /// although it saw free space all round (cells between two rays, a shadow the robot never
    /// looked behind, cells whose evidence is split), metres (default: 3.0, a small room's
    /// side; larger islands stay loops and are counted as artefact holes).
    pub unknown_only_max_m: Option<f64>,
    /// `small_obstacles`: holes holding an occupied cell, a chair or table leg, a stray return,
    /// with the unknown cells behind it, metres (default: 0.3: a pillar, a person, a table is
    /// larger and keeps its loop).
    pub small_obstacle_max_m: Option<f64>,
}

impl Default for HoleSettings {
    fn default() -> Self {
        Self {
            open_free_space_m: None,
            unknown_only_max_m: Some(3.0),
            small_obstacle_max_m: Some(0.3),
        }
    }
}

impl HoleSettings {
    /// The width `open_free_space` takes out where a report measures it beside a run that has
    /// it off, metres.
    pub const OPEN_FREE_SPACE_M: f64 = 0.3;

    /// The widest `open_free_space` a setting or a flag may ask for, metres: wider would take
    /// whole rooms out, and the opening's cost grows with its width.
    pub const OPEN_FREE_SPACE_MAX_M: f64 = 10.0;

    /// The opening's radius for a width of `width_m` on cells of `cell_m`: the largest odd
    /// side within the width, as a radius about the centre cell.
    pub fn open_radius(width_m: f64, cell_m: f64) -> usize {
        ((width_m / cell_m + 1e-9).floor().max(0.0) as usize).saturating_sub(1) / 2
    }

    /// The widths `open_free_space` takes on cells of `cell_m`: from three cells (under three
    /// the square is one cell and opens nothing) to [`Self::OPEN_FREE_SPACE_MAX_M`].
    pub fn open_free_space_range(cell_m: f64) -> std::ops::RangeInclusive<f64> {
        3.0 * cell_m - 1e-9..=Self::OPEN_FREE_SPACE_MAX_M
    }

    /// No stage: the raw thinning.
    pub fn none() -> Self {
        Self {
            open_free_space_m: None,
            unknown_only_max_m: None,
            small_obstacle_max_m: None,
        }
    }

    /// The sides in cells of `cell_m` (a side that is a whole number of cells, up to rounding,
    /// is that number).
    pub fn limits(&self, cell_m: f64) -> HoleLimits {
        let cells = |m: Option<f64>| m.map(|m| (m / cell_m + 1e-9).floor().max(0.0) as usize);
        HoleLimits {
            open_radius: self.open_free_space_m.map(|m| Self::open_radius(m, cell_m)),
            unknown_only: cells(self.unknown_only_max_m),
            with_occupied: cells(self.small_obstacle_max_m),
        }
    }
}

impl Default for MappingSettings {
    fn default() -> Self {
        Self {
            grid: GridSettings::default(),
            influence_m: 1.0,
            margin_m: 2.5,
            influence_max_m: 4.0,
            margin_max_m: 8.0,
            id_match_radius_m: 0.15,
            holes: HoleSettings::default(),
            rooms: false,
            room_settings: RoomSettings::default(),
        }
    }
}

impl MappingSettings {
    /// How far beyond the replaced zone free space is thinned, metres: `margin_m`, or the
    /// largest hole closed and the opening's reach and a cell, whichever is wider. The region
    /// opens as the whole map does wherever it lies `2 · radius` cells inside its border (cells
    /// beyond it count as not free), so every hole that reaches into the zone and is small
    /// enough to close lies whole where the opening is exact, and the region closes it as the
    /// whole map would.
    pub fn thinned_margin_m(&self) -> f64 {
        let cell_m = self.grid.cell_m;
        let widest = [
            self.holes.unknown_only_max_m,
            self.holes.small_obstacle_max_m,
        ]
        .into_iter()
        .flatten()
        .fold(0.0, f64::max);
        let reach = self.holes.limits(cell_m).open_radius.unwrap_or(0) as f64 * 2.0 * cell_m;
        self.margin_m.max(widest + reach + cell_m)
    }

    /// Half the side of the largest square region thinned around the laser, metres: the laser's
    /// reach, the zone and the margin both grown to their caps.
    pub fn largest_region_half_side_m(&self) -> f64 {
        self.grid.max_range_m
            + self.influence_max_m.max(self.influence_m)
            + self.margin_max_m.max(self.thinned_margin_m())
    }
}

/// A mapping setting outside its valid range (the crate's one range error); `field` is its
/// path in a settings file, e.g. `grid.cell_m`.
pub type MappingSettingsError = crate::out_of_range::OutOfRange;

/// The most cells the zone and the margin may each add around a scan.
const MAX_GROWTH_CELLS: f64 = 1024.0;

/// Checked mapping settings.
#[derive(Clone, Debug, PartialEq)]
pub struct MappingConfig {
    pub grid: GridConfig,
    pub influence_m: f64,
    pub margin_m: f64,
    /// [`MappingSettings::thinned_margin_m`].
    pub thinned_margin_m: f64,
    pub influence_max_m: f64,
    pub margin_max_m: f64,
    pub id_match_radius_m: f64,
    pub holes: HoleSettings,
    /// The holes closed, in cells.
    pub hole_limits: HoleLimits,
    pub rooms: bool,
    pub room_settings: RoomSettings,
}

impl MappingConfig {
    /// Half the side of the square region thinned around the laser, metres: the laser's reach,
    /// the replaced zone beyond it and the margin.
    pub fn region_half_side_m(&self) -> f64 {
        self.grid.max_range_m + self.influence_m + self.thinned_margin_m
    }

    /// The settings these were checked from, for reports.
    pub fn settings(&self) -> MappingSettings {
        MappingSettings {
            grid: self.grid.settings.clone(),
            influence_m: self.influence_m,
            margin_m: self.margin_m,
            influence_max_m: self.influence_max_m,
            margin_max_m: self.margin_max_m,
            id_match_radius_m: self.id_match_radius_m,
            holes: self.holes.clone(),
            rooms: self.rooms,
            room_settings: self.room_settings,
        }
    }
}

fn check(
    field: &'static str,
    value: f64,
    ok: bool,
    bound: impl FnOnce() -> String,
) -> Result<(), MappingSettingsError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(MappingSettingsError::new(field, value, bound()))
    }
}

/// The free-space stages' sizes: each hole side in [0, `most_m`], the opening's width from three
/// cells to [`HoleSettings::OPEN_FREE_SPACE_MAX_M`].
fn check_holes(holes: &HoleSettings, cell_m: f64, most_m: f64) -> Result<(), MappingSettingsError> {
    for (field, side) in [
        ("holes.unknown_only_max_m", holes.unknown_only_max_m),
        ("holes.small_obstacle_max_m", holes.small_obstacle_max_m),
    ] {
        if let Some(side) = side {
            check(field, side, (0.0..=most_m).contains(&side), || {
                format!("a side in [0, {most_m}] metres ({MAX_GROWTH_CELLS} cells), or None")
            })?;
        }
    }
    if let Some(width) = holes.open_free_space_m {
        let widths = HoleSettings::open_free_space_range(cell_m);
        check(
            "holes.open_free_space_m",
            width,
            widths.contains(&width),
            || {
                format!(
                    "a width in [{}, {}] metres (three cells to a room), or None",
                    (3.0 * cell_m * 1e6).round() / 1e6, // 3 × 0.1 prints as 0.3
                    HoleSettings::OPEN_FREE_SPACE_MAX_M
                )
            },
        )?;
    }
    Ok(())
}

/// The caps of the adaptive zone and margin: no narrower than what they grow from, and at most
/// `most_m` (the raster bound). The default region must fit the keep radius (checked below); a
/// grown one is clipped to it as the robot moves (see `Mapper::local_patch`).
fn check_caps(
    s: &MappingSettings,
    thinned_margin_m: f64,
    most_m: f64,
) -> Result<(), MappingSettingsError> {
    check(
        "influence_max_m",
        s.influence_max_m,
        (s.influence_m..=most_m).contains(&s.influence_max_m),
        || {
            format!(
                "a length in [influence_m = {}, {most_m}] metres",
                s.influence_m
            )
        },
    )?;
    check(
        "margin_max_m",
        s.margin_max_m,
        (thinned_margin_m..=most_m).contains(&s.margin_max_m),
        || format!("a length in [thinned margin {thinned_margin_m}, {most_m}] metres"),
    )
}

impl TryFrom<MappingSettings> for MappingConfig {
    type Error = MappingSettingsError;

    fn try_from(s: MappingSettings) -> Result<Self, Self::Error> {
        let grid = GridConfig::try_from(s.grid.clone()).map_err(|e| e.within("grid"))?;
        let cell_m = grid.geometry.cell_m();
        let window_cells = s.grid.window_cells;
        check(
            "grid.window_cells",
            f64::from(window_cells),
            window_cells <= MAX_STORE_WINDOW_CELLS,
            || {
                format!("at most {MAX_STORE_WINDOW_CELLS} cells: the skeleton store packs a cell's place in its window in 16 bits")
            },
        )?;
        // At most 1024 cells each, so the thinned region (laser reach of at most 2048 cells,
        // both added on every side) stays below the raster limit.
        let most_m = MAX_GROWTH_CELLS * cell_m;
        check(
            "influence_m",
            s.influence_m,
            (0.0..=most_m).contains(&s.influence_m),
            || format!("a length in [0, {most_m}] metres ({MAX_GROWTH_CELLS} cells)"),
        )?;
        check(
            "margin_m",
            s.margin_m,
            (2.0 * cell_m..=most_m).contains(&s.margin_m),
            || {
                format!(
                    "a length in [{}, {most_m}] metres (two to {MAX_GROWTH_CELLS} cells)",
                    2.0 * cell_m
                )
            },
        )?;
        check_holes(&s.holes, cell_m, most_m)?;
        let thinned_margin_m = s.thinned_margin_m();
        check_caps(&s, thinned_margin_m, most_m)?;
        check(
            "id_match_radius_m",
            s.id_match_radius_m,
            s.id_match_radius_m >= 0.0,
            || "a length ≥ 0 metres".into(),
        )?;
        // The thinned square must lie in windows that still hold their cells: its corners are
        // √2 half-sides from the laser.
        let reach_m =
            std::f64::consts::SQRT_2 * (grid.max_range_m + s.influence_m + thinned_margin_m);
        if grid.evict_far_windows {
            check(
                "grid.keep_radius_m",
                grid.keep_radius_m,
                grid.keep_radius_m >= reach_m,
                || {
                    format!(
                        "a radius ≥ √2 · (max_range_m + influence_m + thinned margin {thinned_margin_m}) \
                         = {reach_m:.3} metres, so the thinned region keeps its grid"
                    )
                },
            )?;
        }
        s.room_settings
            .check()
            .map_err(|e| e.within("room_settings"))?;
        Ok(Self {
            hole_limits: s.holes.limits(cell_m),
            rooms: s.rooms,
            room_settings: s.room_settings,
            grid,
            influence_m: s.influence_m,
            margin_m: s.margin_m,
            thinned_margin_m,
            influence_max_m: s.influence_max_m,
            margin_max_m: s.margin_max_m,
            id_match_radius_m: s.id_match_radius_m,
            holes: s.holes,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_errors_name_the_field() {
        assert!(MappingConfig::try_from(MappingSettings::default()).is_ok());
        let bad = MappingSettings {
            margin_m: 0.05,
            ..MappingSettings::default()
        };
        let err = MappingConfig::try_from(bad).unwrap_err();
        assert_eq!(err.field, "margin_m");
        let mut near = MappingSettings::default();
        near.grid.keep_radius_m = 10.0;
        let err = MappingConfig::try_from(near).unwrap_err();
        assert!(err.to_string().contains("grid.keep_radius_m"), "{err}");
        let narrow = MappingSettings {
            margin_max_m: 3.0,
            ..MappingSettings::default()
        };
        assert_eq!(
            MappingConfig::try_from(narrow).unwrap_err().field,
            "margin_max_m"
        );
        let narrow = MappingSettings {
            influence_max_m: 0.5,
            ..MappingSettings::default()
        };
        assert_eq!(
            MappingConfig::try_from(narrow).unwrap_err().field,
            "influence_max_m"
        );
    }

    #[test]
    fn unknown_fields_are_rejected() {
        assert!(ron::from_str::<MappingSettings>("(margin: 1.0)").is_err());
        let s: MappingSettings = ron::from_str("(margin_m: 3.0, grid: (cell_m: 0.05))").unwrap();
        assert_eq!((s.margin_m, s.grid.cell_m, s.influence_m), (3.0, 0.05, 1.0));
    }
}
