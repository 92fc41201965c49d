//! Lays a [`MapFigure`] out as a [`Scene`]: the map scaled from its extent under a pixel cap,
//! then a band with the scale bar and the legend.

use crate::features::CornerKind;

use super::colour::{self, Rgb};
use super::error::RenderError;
use super::figure::{GraphLayer, MapFigure, MapRaster, MarkKind};
use super::scene::{Anchor, Item, Scene, Stroke};
use super::Canvas;

const MARGIN_PX: f64 = 12.0;
const TEXT_PX: f64 = 10.0;
const LEGEND_ENTRY_PX: f64 = 150.0;
const LEGEND_ROW_PX: f64 = 18.0;
/// Space kept for this many legend entries whatever a figure shows, so that every frame of an
/// animation has the same size.
const LEGEND_SLOTS: usize = 18;
const MIN_IMAGE_PX: usize = 200;

/// Size limits of the map area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureLimits {
    /// The map's longer side at most (px; default 1600), unless a grid cell would be drawn
    /// narrower than a pixel within `cells_visible_up_to_px`.
    pub max_side_px: usize,
    /// The map's shorter side at least, unless that breaks `max_side_px` (px; default 400).
    pub min_side_px: usize,
    /// A map with a grid is drawn at least a pixel a cell while its longer side stays within
    /// this (px; default 4000: 400 m of 10 cm cells), so that what made a node can be seen.
    pub cells_visible_up_to_px: usize,
    /// The scale, when set (`--px-per-cell`): pixels a grid cell whatever the map's size, the
    /// longer side kept within [`MAX_SIDE_PX`].
    pub px_per_cell: Option<f64>,
}

/// The longest map side drawn (px), whatever `--px-per-cell` asks: 16,384² RGB pixels are
/// 800 MB, as much as a figure may take.
pub const MAX_SIDE_PX: f64 = 16_384.0;

/// A node's mark is drawn this many cells in radius, within [`MARK_PX`], so that marks shrink
/// with the map rather than cover its corridors.
const MARK_RADIUS_CELLS: f64 = 1.0;
/// The smallest and largest mark radius (px).
const MARK_PX: (f64, f64) = (1.5, 4.5);

impl Default for FigureLimits {
    fn default() -> Self {
        Self {
            max_side_px: 1600,
            min_side_px: 400,
            cells_visible_up_to_px: 4000,
            px_per_cell: None,
        }
    }
}

/// Which world box is drawn, at what scale: pixels of a world point follow from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub min_m: [f64; 2],
    pub max_m: [f64; 2],
    pub px_per_m: f64,
}

impl View {
    /// The scale that fits `bounds_m` into `limits`.
    pub fn fit(bounds_m: [[f64; 2]; 2], limits: &FigureLimits) -> Self {
        let [min_m, max_m] = bounds_m;
        let w = (max_m[0] - min_m[0]).max(0.1);
        let h = (max_m[1] - min_m[1]).max(0.1);
        let cap = limits.max_side_px.max(1) as f64 / w.max(h);
        let floor = limits.min_side_px as f64 / w.min(h);
        Self {
            min_m,
            max_m: [min_m[0] + w, min_m[1] + h],
            px_per_m: floor.min(cap),
        }
    }

    /// As [`View::fit`], for a map of `cell_m` cells: at least a pixel a cell while the longer
    /// side stays within `limits.cells_visible_up_to_px`, or `limits.px_per_cell` exactly (within
    /// [`MAX_SIDE_PX`]).
    pub fn fit_cells(bounds_m: [[f64; 2]; 2], limits: &FigureLimits, cell_m: f64) -> Self {
        let fitted = View::fit(bounds_m, limits);
        let longest_m = (fitted.max_m[0] - fitted.min_m[0]).max(fitted.max_m[1] - fitted.min_m[1]);
        let px_per_m = match limits.px_per_cell {
            Some(px) => (px / cell_m).min(MAX_SIDE_PX / longest_m),
            None => {
                let visible = limits.cells_visible_up_to_px as f64 / longest_m;
                fitted.px_per_m.max(visible.min(1.0 / cell_m))
            }
        };
        Self { px_per_m, ..fitted }
    }

    /// Size of the map area (px).
    pub fn map_px(&self) -> [f64; 2] {
        [
            ((self.max_m[0] - self.min_m[0]) * self.px_per_m).ceil(),
            ((self.max_m[1] - self.min_m[1]) * self.px_per_m).ceil(),
        ]
    }

    /// Where a world point is drawn (px, y down).
    pub fn to_px(&self, p: [f64; 2]) -> [f64; 2] {
        [
            MARGIN_PX + (p[0] - self.min_m[0]) * self.px_per_m,
            MARGIN_PX + (self.max_m[1] - p[1]) * self.px_per_m,
        ]
    }

    fn columns_and_size(&self) -> (usize, [usize; 2]) {
        let [w, h] = self.map_px();
        let width = (w + 2.0 * MARGIN_PX).max(3.0 * LEGEND_ENTRY_PX + 2.0 * MARGIN_PX);
        let columns = (((width - 2.0 * MARGIN_PX) / LEGEND_ENTRY_PX) as usize).max(1);
        let rows = LEGEND_SLOTS.div_ceil(columns) as f64;
        let height = MARGIN_PX + h + 40.0 + rows * LEGEND_ROW_PX + MARGIN_PX;
        let size = [width as usize, height as usize].map(|s| s.max(MIN_IMAGE_PX));
        (columns, size)
    }

    /// Size of the whole image (px).
    pub fn image_px(&self) -> [usize; 2] {
        self.columns_and_size().1
    }
}

impl MapFigure {
    /// The view this figure is drawn in on its own.
    pub fn view(&self, limits: &FigureLimits) -> View {
        let bounds_m = self.bounds_m().unwrap_or([[0.0; 2], [1.0; 2]]);
        match &self.raster {
            Some(raster) => View::fit_cells(bounds_m, limits, raster.frame.resolution_m),
            None => View::fit(bounds_m, limits),
        }
    }

    pub fn scene(&self, limits: &FigureLimits) -> Scene {
        self.scene_in(&self.view(limits))
    }

    pub fn to_png(&self, limits: &FigureLimits) -> Result<Vec<u8>, RenderError> {
        Canvas::draw(&self.scene(limits)).to_png()
    }

    pub fn to_svg(&self, limits: &FigureLimits) -> Result<String, RenderError> {
        self.scene(limits).to_svg()
    }

    /// The figure drawn in `view` (an animation draws every frame in one view).
    pub fn scene_in(&self, view: &View) -> Scene {
        let (columns, [width, height]) = view.columns_and_size();
        let mut d = Drawing {
            scene: Scene::new(width, height, colour::BACKGROUND, &self.title),
            view,
            legend: Vec::new(),
        };
        if let Some(raster) = &self.raster {
            d.raster(raster);
        }
        d.lattice(
            self.reference_grid_m,
            Stroke::dashed(colour::REFERENCE_GRID, 1.0, 3.0, 3.0),
            format!("{} m grid", number(self.reference_grid_m.unwrap_or(0.0))),
        );
        d.lattice(
            self.seam_spacing_m,
            Stroke::dashed(colour::SEAM, 1.5, 8.0, 4.0),
            "window seam".into(),
        );
        d.lines(self);
        d.points(self);
        d.band(columns)
    }
}

/// A figure being drawn: its scene, the view it is drawn in and the legend entries so far, in
/// the order their layers were drawn.
struct Drawing<'v> {
    scene: Scene,
    view: &'v View,
    legend: Vec<(Swatch, String)>,
}

impl Drawing<'_> {
    /// The occupancy raster, one colour a cell state, and its three legend entries.
    fn raster(&mut self, raster: &MapRaster) {
        let f = &raster.frame;
        let top_left = [
            f.origin_m[0],
            f.origin_m[1] + f.height as f64 * f.resolution_m,
        ];
        let cells = (0..f.width * f.height)
            .map(|i| match raster.cells.get(i) {
                Some(crate::geom::CellState::Free) => colour::FREE,
                Some(crate::geom::CellState::Occupied) => colour::OCCUPIED,
                _ => colour::UNKNOWN,
            })
            .collect();
        self.scene.push(Item::Raster {
            origin_px: self.view.to_px(top_left),
            cell_px: f.resolution_m * self.view.px_per_m,
            columns: f.width,
            cells,
        });
        for (c, label) in [
            (colour::FREE, "free"),
            (colour::OCCUPIED, "occupied"),
            (colour::UNKNOWN, "unknown"),
        ] {
            self.legend.push((Swatch::Cell(c), label.into()));
        }
    }

    /// Lines every `spacing_m` across the view in both axes, when they are at least 4 px apart.
    fn lattice(&mut self, spacing_m: Option<f64>, stroke: Stroke, label: String) {
        let view = self.view;
        let s = view.px_per_m;
        let Some(step) = spacing_m.filter(|d| *d > 0.0 && (s * d) >= 4.0) else {
            return;
        };
        let (lo, hi) = (view.min_m, view.max_m);
        for axis in 0..2 {
            let mut k = (lo[axis] / step).ceil();
            while k * step <= hi[axis] {
                let v = k * step;
                let (a, b) = if axis == 0 {
                    ([v, lo[1]], [v, hi[1]])
                } else {
                    ([lo[0], v], [hi[0], v])
                };
                self.scene.line(view.to_px(a), view.to_px(b), stroke);
                k += 1.0;
            }
        }
        self.legend.push((Swatch::Line(stroke), label));
    }

    /// The figure's lines: true walls, the baseline overlay, the graph's edges, the trajectory.
    fn lines(&mut self, fig: &MapFigure) {
        let view = self.view;
        if !fig.walls_m.is_empty() {
            let stroke = Stroke::solid(colour::WALL, 2.0);
            for [a, b] in &fig.walls_m {
                self.scene.line(view.to_px(*a), view.to_px(*b), stroke);
            }
            self.legend.push((Swatch::Line(stroke), "true wall".into()));
        }
        if let Some(overlay) = &fig.overlay {
            let stroke = Stroke::solid(colour::OVERLAY, 1.5);
            layer_items(&mut self.scene, view, &overlay.graph, stroke, true);
            self.legend
                .push((Swatch::Line(stroke), overlay.name.clone()));
        }
        let edge = Stroke::solid(colour::EDGE, 2.0);
        layer_items(&mut self.scene, view, &fig.graph, edge, false);
        if !fig.graph.edges_m.is_empty() {
            self.legend.push((Swatch::Line(edge), "edge".into()));
        }
        if fig.trajectory_m.len() > 1 {
            let stroke = Stroke::solid(colour::TRAJECTORY, 1.5);
            self.scene.push(Item::Polyline {
                points_px: fig.trajectory_m.iter().map(|&p| view.to_px(p)).collect(),
                stroke,
            });
            self.legend
                .push((Swatch::Line(stroke), "trajectory".into()));
        }
    }

    /// The figure's points over its lines: corners, the graph's marks by kind, the robot.
    fn points(&mut self, fig: &MapFigure) {
        let view = self.view;
        let s = view.px_per_m;
        let tick_px = (0.3 * s).max(8.0);
        for corner in &fig.corners {
            let at = view.to_px(corner.position_m);
            corner_items(&mut self.scene, at, corner.alpha_rad, corner.kind, tick_px);
        }
        for kind in [CornerKind::Concave, CornerKind::Convex] {
            if fig.corners.iter().any(|c| c.kind == kind) {
                let label = format!("{} corner", format!("{kind:?}").to_lowercase());
                self.legend.push((Swatch::Corner(kind), label));
            }
        }
        let mark_px = fig.raster.as_ref().map_or(MARK_PX.1, |r| {
            (MARK_RADIUS_CELLS * r.frame.resolution_m * s).clamp(MARK_PX.0, MARK_PX.1)
        });
        for kind in MarkKind::ALL {
            let marks = fig.graph.marks.iter().filter(|m| m.kind == kind);
            for mark in marks.clone() {
                mark_item(&mut self.scene, view.to_px(mark.position_m), kind, mark_px);
            }
            if marks.count() > 0 {
                self.legend.push((Swatch::Mark(kind), kind.label().into()));
            }
        }
        if let Some(pose) = fig.world_from_robot {
            let r = (fig.robot_radius_m * s).max(5.0);
            robot_items(&mut self.scene, view.to_px([pose.x, pose.y]), pose.theta, r);
            self.legend.push((Swatch::Robot, "robot".into()));
        }
    }

    /// The band under the map: the scale bar, then the legend in `columns` columns.
    fn band(mut self, columns: usize) -> Scene {
        let view = self.view;
        let band_top = MARGIN_PX + view.map_px()[1] + 10.0;
        scale_bar(&mut self.scene, view, band_top + 8.0);
        for (i, (swatch, label)) in self.legend.iter().enumerate() {
            let x = MARGIN_PX + (i % columns) as f64 * LEGEND_ENTRY_PX;
            let y = band_top + 32.0 + (i / columns) as f64 * LEGEND_ROW_PX;
            swatch_items(&mut self.scene, *swatch, [x + 10.0, y]);
            self.scene
                .text([x + 26.0, y], TEXT_PX, Anchor::Start, label);
        }
        self.scene
    }
}

/// A legend entry's sample.
#[derive(Clone, Copy, Debug)]
enum Swatch {
    Cell(Rgb),
    Line(Stroke),
    Mark(MarkKind),
    Corner(CornerKind),
    Robot,
}

fn swatch_items(scene: &mut Scene, swatch: Swatch, c: [f64; 2]) {
    match swatch {
        Swatch::Cell(fill) => scene.push(Item::Polygon {
            points_px: square(c, 6.0),
            fill: Some(fill),
            stroke: Some(Stroke::solid(colour::INK, 1.0)),
        }),
        Swatch::Line(stroke) => scene.line([c[0] - 9.0, c[1]], [c[0] + 9.0, c[1]], stroke),
        Swatch::Mark(kind) => mark_item(scene, c, kind, MARK_PX.1),
        Swatch::Corner(kind) => corner_items(scene, [c[0] - 4.0, c[1] + 3.0], 0.8, kind, 10.0),
        Swatch::Robot => robot_items(scene, c, 0.0, 6.0),
    }
}

fn layer_items(scene: &mut Scene, view: &View, layer: &GraphLayer, stroke: Stroke, plain: bool) {
    for edge in &layer.edges_m {
        scene.push(Item::Polyline {
            points_px: edge.iter().map(|&p| view.to_px(p)).collect(),
            stroke,
        });
    }
    if plain {
        // A baseline's nodes are drawn small and in its colour, to tell them from ours.
        for mark in &layer.marks {
            scene.push(Item::Circle {
                centre_px: view.to_px(mark.position_m),
                radius_px: 2.5,
                fill: Some(stroke.colour),
                stroke: None,
            });
        }
    }
}

fn square(c: [f64; 2], half: f64) -> Vec<[f64; 2]> {
    vec![
        [c[0] - half, c[1] - half],
        [c[0] + half, c[1] - half],
        [c[0] + half, c[1] + half],
        [c[0] - half, c[1] + half],
    ]
}

/// A node's mark: junction disc, end square, frontier-end triangle, feature diamond, isolated
/// small disc, ring hollow circle; all outlined in ink.
fn mark_item(scene: &mut Scene, c: [f64; 2], kind: MarkKind, size: f64) {
    let fill = Some(kind.colour());
    let stroke = Some(Stroke::solid(colour::INK, 1.0));
    let polygon = |points_px| Item::Polygon {
        points_px,
        fill,
        stroke,
    };
    scene.push(match kind {
        MarkKind::Junction => Item::Circle {
            centre_px: c,
            radius_px: size,
            fill,
            stroke,
        },
        MarkKind::End => polygon(square(c, size * 0.8)),
        MarkKind::FrontierEnd => polygon(vec![
            [c[0], c[1] - size * 1.2],
            [c[0] + size, c[1] + size * 0.7],
            [c[0] - size, c[1] + size * 0.7],
        ]),
        MarkKind::Feature => polygon(vec![
            [c[0], c[1] - size * 1.2],
            [c[0] + size, c[1]],
            [c[0], c[1] + size * 1.2],
            [c[0] - size, c[1]],
        ]),
        MarkKind::Isolated => Item::Circle {
            centre_px: c,
            radius_px: size * 0.6,
            fill,
            stroke,
        },
        MarkKind::Ring => Item::Circle {
            centre_px: c,
            radius_px: size,
            fill: None,
            stroke: Some(Stroke::solid(kind.colour(), 2.0)),
        },
    });
}

/// A corner: a disc (filled concave, hollow convex) and a tick along α, into free space.
fn corner_items(scene: &mut Scene, c: [f64; 2], alpha_rad: f64, kind: CornerKind, tick: f64) {
    let stroke = Stroke::solid(colour::CORNER, 2.0);
    let tip = [c[0] + tick * alpha_rad.cos(), c[1] - tick * alpha_rad.sin()];
    scene.line(c, tip, stroke);
    scene.push(Item::Circle {
        centre_px: c,
        radius_px: 3.5,
        fill: (kind == CornerKind::Concave).then_some(colour::CORNER),
        stroke: Some(stroke),
    });
}

/// The robot as the paper draws it: a circle and a radius along its heading.
fn robot_items(scene: &mut Scene, c: [f64; 2], heading_rad: f64, r: f64) {
    let stroke = Stroke::solid(colour::ROBOT, 2.0);
    scene.push(Item::Circle {
        centre_px: c,
        radius_px: r,
        fill: None,
        stroke: Some(stroke),
    });
    let tip = [c[0] + r * heading_rad.cos(), c[1] - r * heading_rad.sin()];
    scene.line(c, tip, stroke);
}

/// A bar of a round length (1, 2 or 5 × 10^k m) near a fifth of the map's width.
fn scale_bar(scene: &mut Scene, view: &View, y: f64) {
    let target_m = (view.max_m[0] - view.min_m[0]) / 5.0;
    let decade = 10f64.powf(target_m.log10().floor());
    let length_m = [5.0, 2.0, 1.0]
        .into_iter()
        .map(|k| k * decade)
        .find(|&l| l <= target_m)
        .unwrap_or(decade);
    let (x0, x1) = (MARGIN_PX, MARGIN_PX + length_m * view.px_per_m);
    let ink = Stroke::solid(colour::INK, 3.0);
    scene.line([x0, y], [x1, y], ink);
    for x in [x0, x1] {
        scene.line([x, y - 5.0], [x, y + 5.0], Stroke::solid(colour::INK, 1.0));
    }
    scene.text(
        [x1 + 8.0, y],
        TEXT_PX,
        Anchor::Start,
        &format!("{} m", number(length_m)),
    );
}

/// A length as few digits as it needs.
fn number(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
