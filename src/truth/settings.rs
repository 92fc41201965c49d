//! Settings of the claim metrics and of the exact GVG: serde specs and their validated forms.

use crate::out_of_range::OutOfRange;
use serde::{Deserialize, Serialize};

use super::TruthError;

/// The tolerances in the GUIDE's definitions, as read from a file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ClaimSpec {
    /// δ: an end point whose clearance is at most this is on the wall, so its edge is a boundary
    /// edge; in cells of the graph's raster (default: 1.5).
    pub boundary_clearance_cells: f64,
    /// τ: a dead-end branch ending within clearance(junction) + τ of its junction was grown by a
    /// shallow indent (m) (default: 0.3).
    pub indent_tolerance_m: f64,
    /// Two junctions this close are the same one when a graph's junctions are matched against a
    /// reference graph's (m) (default: 0.5, a corridor's half width).
    pub junction_tolerance_m: f64,
}

impl Default for ClaimSpec {
    fn default() -> Self {
        Self {
            boundary_clearance_cells: 1.5,
            indent_tolerance_m: 0.3,
            junction_tolerance_m: 0.5,
        }
    }
}

/// [`ClaimSpec`], checked: both tolerances finite and not negative.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClaimSettings {
    boundary_clearance_cells: f64,
    indent_tolerance_m: f64,
    junction_tolerance_m: f64,
}

impl ClaimSettings {
    /// δ in cells.
    pub fn boundary_clearance_cells(&self) -> f64 {
        self.boundary_clearance_cells
    }

    /// τ in metres.
    pub fn indent_tolerance_m(&self) -> f64 {
        self.indent_tolerance_m
    }

    /// The junction matching tolerance in metres.
    pub fn junction_tolerance_m(&self) -> f64 {
        self.junction_tolerance_m
    }
}

impl Default for ClaimSettings {
    fn default() -> Self {
        let spec = ClaimSpec::default();
        Self {
            boundary_clearance_cells: spec.boundary_clearance_cells,
            indent_tolerance_m: spec.indent_tolerance_m,
            junction_tolerance_m: spec.junction_tolerance_m,
        }
    }
}

impl TryFrom<ClaimSpec> for ClaimSettings {
    type Error = TruthError;

    fn try_from(spec: ClaimSpec) -> Result<Self, TruthError> {
        Ok(Self {
            boundary_clearance_cells: non_negative(
                "boundary_clearance_cells",
                spec.boundary_clearance_cells,
            )?,
            indent_tolerance_m: non_negative("indent_tolerance_m", spec.indent_tolerance_m)?,
            junction_tolerance_m: positive("junction_tolerance_m", spec.junction_tolerance_m)?,
        })
    }
}

/// How the exact GVG is drawn, as read from a file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GvgSpec {
    /// Largest distance between a parabolic arc and the polyline standing in for it (m)
    /// (default: 0.005).
    pub arc_tolerance_m: f64,
    /// Drop the Voronoi edges of the unbounded face: the outside of a building whose walls
    /// enclose it. Turn off for open worlds, and let the free-space test bound space instead
    /// (default: true).
    pub drop_unbounded_face: bool,
}

impl Default for GvgSpec {
    fn default() -> Self {
        Self {
            arc_tolerance_m: 0.005,
            drop_unbounded_face: true,
        }
    }
}

/// [`GvgSpec`], checked: the arc tolerance positive and finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GvgSettings {
    arc_tolerance_m: f64,
    drop_unbounded_face: bool,
}

impl GvgSettings {
    pub fn arc_tolerance_m(&self) -> f64 {
        self.arc_tolerance_m
    }

    pub fn drop_unbounded_face(&self) -> bool {
        self.drop_unbounded_face
    }
}

impl Default for GvgSettings {
    fn default() -> Self {
        let spec = GvgSpec::default();
        Self {
            arc_tolerance_m: spec.arc_tolerance_m,
            drop_unbounded_face: spec.drop_unbounded_face,
        }
    }
}

impl TryFrom<GvgSpec> for GvgSettings {
    type Error = TruthError;

    fn try_from(spec: GvgSpec) -> Result<Self, TruthError> {
        let arc_tolerance_m = spec.arc_tolerance_m;
        if !(arc_tolerance_m.is_finite() && arc_tolerance_m > 0.0) {
            return Err(TruthError::Setting(OutOfRange::new(
                "arc_tolerance_m",
                arc_tolerance_m,
                "a finite number > 0",
            )));
        }
        Ok(Self {
            arc_tolerance_m,
            drop_unbounded_face: spec.drop_unbounded_face,
        })
    }
}

fn positive(field: &'static str, value: f64) -> Result<f64, TruthError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(TruthError::Setting(OutOfRange::new(
            field,
            value,
            "a finite number > 0",
        )))
    }
}

fn non_negative(field: &'static str, value: f64) -> Result<f64, TruthError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(TruthError::Setting(OutOfRange::new(
            field,
            value,
            "a finite number ≥ 0",
        )))
    }
}
