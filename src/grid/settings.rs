use serde::{Deserialize, Serialize};

use super::log_odds::log_odds_of;
use super::{GridSettingsError, LogOddsModel, WindowGeometry};

/// The occupancy grid's settings as written in scenario files; [`GridConfig::try_from`] checks them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GridSettings {
    /// Side of a square cell, metres (default: 0.1).
    pub cell_m: f64,
    /// Side of a square window, cells (default: 100, so 10 m windows at 0.1 m cells).
    pub window_cells: u32,
    /// Occupancy probability a hit moves a cell towards, per hit (default: 0.7, OctoMap's).
    pub hit_probability: f64,
    /// Occupancy probability a miss moves a cell towards, per miss (default: 0.4, OctoMap's).
    pub miss_probability: f64,
    /// Lowest occupancy probability a cell can hold, so that a wall can reappear quickly
    /// (default: 0.12, OctoMap's).
    pub clamp_min_probability: f64,
    /// Highest occupancy probability a cell can hold, so that a moved obstacle can clear quickly
    /// (default: 0.97, OctoMap's).
    pub clamp_max_probability: f64,
    /// A cell is free when its probability is below this (default: 0.45: one miss of 0.4 from the
    /// unknown prior makes a cell free, so thinning sees free space from the first scan on).
    pub free_below: f64,
    /// A cell is occupied when its probability is above this (default: 0.55: one hit makes a cell
    /// occupied). Cells in between, and cells never observed, are unknown.
    pub occupied_above: f64,
    /// How far a no-return beam clears free space, metres, at most the scan's maximum range; it
    /// marks nothing (default: 4.0).
    pub no_return_clear_m: f64,
    /// Whether a no-return beam's clearing stops at the first cell the map already holds
    /// occupied (or this scan hits): a beam that met nothing cannot have passed a wall it would
    /// have returned from. Off, an LMS200 dropout in front of a wall clears a line of unknown
    /// space behind it, which thinning turns into spurious branches and cycles (default: true).
    pub no_return_stops_at_occupied: bool,
    /// Whether the wedge between two consecutive returns is free too, out to a cell short of
    /// the nearer return, as scan-polygon insertion does (default: true, a stage, not the
    /// paper's). Beams 1° apart land 14 cm apart at 8 m; the cells between two rays are never
    /// crossed, stay unknown inside seen free space, and each such island is a loop of the
    /// skeleton. Cells the map holds occupied keep their evidence: only rays clear them. The
    /// wedge is trusted as far as the returns are (`max_range_m`): an obstacle narrower than
    /// the gap between two beams could stand in it unseen, and is what the mapping's
    /// `holes.small_obstacle_max_m` stage ignores anyway.
    pub free_wedge: bool,
    /// Returns at or beyond this range are treated as no-returns, metres; the scan's own maximum
    /// applies too, whichever is shorter (default: 8.0, just under the LMS200's 8.192 m).
    pub max_range_m: f64,
    /// Whether scan insertion drops the cells of windows far from the robot (default: true).
    pub evict_far_windows: bool,
    /// Windows farther than this from the robot drop their cells, metres; must cover the laser's
    /// reach and the local region the caller thins (default: 20.0).
    pub keep_radius_m: f64,
    /// What a window keeps of its cells when it drops them (default: `run_length`, so that
    /// eviction changes memory and nothing else and incremental = batch holds on a revisit;
    /// `forget` is the paper's way).
    pub evicted_cells: EvictedCells,
}

/// What an evicted window keeps of its cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EvictedCells {
    /// Nothing, as the paper does: only the topology stays, and a revisit maps the window again
    /// from unobserved cells.
    Forget,
    /// Its log-odds, run-length coded (an optional stage, not the paper's): a scan near the
    /// window again restores them exactly, so eviction changes memory and nothing else.
    RunLength,
    /// Each cell's state (free, occupied, unknown), coded row by row against the row before (an
    /// optional stage, not the paper's; a few bits a row of a room): a scan near the window
    /// again restores each cell at the clamp of its state. The evidence's strength is lost,
    /// what thinning reads is not.
    States,
}

impl Default for GridSettings {
    fn default() -> Self {
        Self {
            cell_m: 0.1,
            window_cells: 100,
            hit_probability: 0.7,
            miss_probability: 0.4,
            clamp_min_probability: 0.12,
            clamp_max_probability: 0.97,
            free_below: 0.45,
            occupied_above: 0.55,
            no_return_clear_m: 4.0,
            no_return_stops_at_occupied: true,
            free_wedge: true,
            max_range_m: 8.0,
            evict_far_windows: true,
            keep_radius_m: 20.0,
            evicted_cells: EvictedCells::RunLength,
        }
    }
}

impl GridConfig {
    /// Why the incremental map may differ from the batch map by design, `None` where eviction
    /// changes memory only: a revisited window that forgot its cells, or kept only their states,
    /// is mapped again from other cells than the full grid holds.
    pub fn why_not_exact(&self) -> Option<&'static str> {
        if !self.evict_far_windows {
            return None;
        }
        match self.evicted_cells {
            EvictedCells::RunLength => None,
            EvictedCells::Forget => Some(
                "forget: a revisited window is mapped again from its stored skeleton's free \
                 radii and the revisit's scans, not from the cells it dropped",
            ),
            EvictedCells::States => Some(
                "states: a revisited window's cells come back at their state's clamp, so later \
                 scans move them differently from the full grid's",
            ),
        }
    }
}

impl GridSettings {
    /// The inverse sensor model and thresholds in log-odds steps (probabilities strictly inside
    /// (0, 1): checked settings).
    pub(crate) fn log_odds_model(&self) -> LogOddsModel {
        LogOddsModel {
            hit: log_odds_of(self.hit_probability),
            miss: log_odds_of(self.miss_probability),
            min: log_odds_of(self.clamp_min_probability),
            max: log_odds_of(self.clamp_max_probability),
            free_below: log_odds_of(self.free_below),
            occupied_above: log_odds_of(self.occupied_above),
        }
    }
}

/// Checked grid settings: geometry, the quantized sensor model, and the range limits.
#[derive(Clone, Debug, PartialEq)]
pub struct GridConfig {
    pub geometry: WindowGeometry,
    pub model: LogOddsModel,
    pub no_return_clear_m: f64,
    pub max_range_m: f64,
    pub evict_far_windows: bool,
    pub no_return_stops_at_occupied: bool,
    pub free_wedge: bool,
    pub keep_radius_m: f64,
    pub evicted_cells: EvictedCells,
    /// The settings these were checked from, for reports.
    pub settings: GridSettings,
}

/// The longest beam, in cells, insertion accepts: it bounds the per-scan scratch raster
/// ((2 · 2048 + 1)² bytes, 16 MB) whatever the settings say.
const MAX_RANGE_CELLS: f64 = 2048.0;

/// The largest window side, cells: 1024² cells of 2 bytes are 2 MB a window.
const MAX_WINDOW_CELLS: u32 = 1024;

fn check(
    field: &'static str,
    value: f64,
    ok: bool,
    bound: impl FnOnce() -> String,
) -> Result<(), GridSettingsError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(GridSettingsError::new(field, value, bound()))
    }
}

impl TryFrom<GridSettings> for GridConfig {
    type Error = GridSettingsError;

    fn try_from(s: GridSettings) -> Result<Self, Self::Error> {
        check(
            "cell_m",
            s.cell_m,
            s.cell_m > 0.0 && s.cell_m <= 10.0,
            || "a number in (0, 10] metres".into(),
        )?;
        let window_cells = f64::from(s.window_cells);
        check(
            "window_cells",
            window_cells,
            (1..=MAX_WINDOW_CELLS).contains(&s.window_cells),
            || format!("an integer in [1, {MAX_WINDOW_CELLS}]"),
        )?;
        check_probabilities(&s)?;
        check_ranges(&s)?;
        // Quantized, a threshold must still lie strictly inside the clamp, or a cell as sure as
        // the grid lets it be would not read free (occupied), and cells kept as states would
        // come back unknown.
        let model = s.log_odds_model();
        let (lo, hi) = (s.clamp_min_probability, s.clamp_max_probability);
        check(
            "free_below",
            s.free_below,
            model.min < model.free_below,
            || format!("a probability a log-odds step (1/1024) above clamp_min_probability = {lo}"),
        )?;
        check(
            "occupied_above",
            s.occupied_above,
            model.occupied_above < model.max,
            || format!("a probability a log-odds step (1/1024) below clamp_max_probability = {hi}"),
        )?;
        Ok(Self {
            geometry: WindowGeometry::new(s.cell_m, s.window_cells),
            model,
            no_return_clear_m: s.no_return_clear_m,
            max_range_m: s.max_range_m,
            evict_far_windows: s.evict_far_windows,
            no_return_stops_at_occupied: s.no_return_stops_at_occupied,
            free_wedge: s.free_wedge,
            keep_radius_m: s.keep_radius_m,
            evicted_cells: s.evicted_cells,
            settings: s,
        })
    }
}

/// The sensor model's probabilities and the thresholds that read a cell free or occupied, each
/// on its side of even odds and the thresholds inside the clamp.
fn check_probabilities(s: &GridSettings) -> Result<(), GridSettingsError> {
    let p = s.hit_probability;
    check("hit_probability", p, p > 0.5 && p < 1.0, || {
        "a probability in (0.5, 1)".into()
    })?;
    let p = s.miss_probability;
    check("miss_probability", p, p > 0.0 && p < 0.5, || {
        "a probability in (0, 0.5)".into()
    })?;
    let p = s.clamp_min_probability;
    check("clamp_min_probability", p, p > 0.0 && p < 0.5, || {
        "a probability in (0, 0.5)".into()
    })?;
    let p = s.clamp_max_probability;
    check("clamp_max_probability", p, p > 0.5 && p < 1.0, || {
        "a probability in (0.5, 1)".into()
    })?;
    let p = s.free_below;
    let lo = s.clamp_min_probability;
    check("free_below", p, p > lo && p <= 0.5, || {
        format!("a probability in (clamp_min_probability = {lo}, 0.5]")
    })?;
    let p = s.occupied_above;
    let hi = s.clamp_max_probability;
    check("occupied_above", p, p >= 0.5 && p < hi, || {
        format!("a probability in [0.5, clamp_max_probability = {hi})")
    })?;
    Ok(())
}

/// The ranges: the longest beam inserted (within the ray caster's cells), the stretch a no-return
/// clears (within it) and the radius kept around the robot (beyond it).
fn check_ranges(s: &GridSettings) -> Result<(), GridSettingsError> {
    let max_m = MAX_RANGE_CELLS * s.cell_m;
    check(
        "max_range_m",
        s.max_range_m,
        s.max_range_m > 0.0 && s.max_range_m <= max_m,
        || format!("a range in (0, {max_m}] metres ({MAX_RANGE_CELLS} cells)"),
    )?;
    check(
        "no_return_clear_m",
        s.no_return_clear_m,
        s.no_return_clear_m >= 0.0 && s.no_return_clear_m <= s.max_range_m,
        || format!("a length in [0, max_range_m = {}] metres", s.max_range_m),
    )?;
    check(
        "keep_radius_m",
        s.keep_radius_m,
        s.keep_radius_m >= s.max_range_m,
        || format!("a radius ≥ max_range_m = {} metres", s.max_range_m),
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_octomaps_model() {
        assert!(GridConfig::try_from(GridSettings::default()).is_ok());
        let m = GridSettings::default().log_odds_model();
        assert_eq!((m.hit, m.miss, m.min, m.max), (868, -415, -2040, 3560));
        assert_eq!((m.free_below, m.occupied_above), (-205, 205));
    }

    #[test]
    fn thresholds_stay_inside_the_clamp_once_quantized() {
        // 0.12 and 0.12 + 1e-7 are apart as probabilities, one log-odds step as values.
        let bad = GridSettings {
            free_below: 0.120_000_1,
            ..GridSettings::default()
        };
        let error = GridConfig::try_from(bad).unwrap_err();
        assert!(error.to_string().contains("free_below"), "{error}");
        let bad = GridSettings {
            occupied_above: 0.969_999_9,
            ..GridSettings::default()
        };
        let error = GridConfig::try_from(bad).unwrap_err();
        assert!(error.to_string().contains("occupied_above"), "{error}");
        let model = GridConfig::try_from(GridSettings::default()).unwrap().model;
        assert_eq!(model.state(model.min), crate::geom::CellState::Free);
        assert_eq!(model.state(model.max), crate::geom::CellState::Occupied);
    }

    #[test]
    fn errors_name_field_and_bound() {
        let bad = GridSettings {
            keep_radius_m: 5.0,
            ..GridSettings::default()
        };
        let err = GridConfig::try_from(bad).unwrap_err();
        assert_eq!(err.field, "keep_radius_m");
        assert_eq!(
            err.to_string(),
            "keep_radius_m = 5: expected a radius ≥ max_range_m = 8 metres"
        );
        let nan = GridSettings {
            cell_m: f64::NAN,
            ..GridSettings::default()
        };
        assert_eq!(GridConfig::try_from(nan).unwrap_err().field, "cell_m");
    }

    #[test]
    fn unknown_fields_are_rejected() {
        let parsed: Result<GridSettings, _> = ron::from_str("(cell_m: 0.05, cell_size: 1.0)");
        assert!(parsed.is_err());
        let parsed: GridSettings = ron::from_str("(cell_m: 0.05)").unwrap();
        assert_eq!(parsed.cell_m, 0.05);
        assert_eq!(parsed.window_cells, 100);
    }
}
