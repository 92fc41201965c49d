//! X-y plots with axes, units and a legend, on the shared drawing layer: a generic [`Plot`] (for
//! sweep results), per-scan timing over a run and the indent study.

use super::canvas::Canvas;
use super::colour::{self, Rgb};
use super::error::RenderError;
use super::scene::{Anchor, Item, Scene, Stroke};

/// How a marker looks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarkerShape {
    Circle,
    Square,
    Triangle,
    Diamond,
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SeriesStyle {
    Line,
    /// A marker at each point, filled or hollow.
    Markers {
        shape: MarkerShape,
        filled: bool,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<[f64; 2]>,
    pub colour: Rgb,
    pub style: SeriesStyle,
    /// Horizontal shift of the drawn markers (px), so that series sharing points stay visible.
    pub offset_px: f64,
}

/// A plot: axis labels carry the units, e.g. `time (ms)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Start the y axis at zero whatever the data (default true).
    pub y_from_zero: bool,
    pub width_px: usize,
    pub height_px: usize,
}

impl Plot {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            y_from_zero: true,
            width_px: 720,
            height_px: 440,
        }
    }

    /// Adds a series in the next series colour.
    pub fn add(&mut self, label: &str, points: Vec<[f64; 2]>, style: SeriesStyle) {
        let colour = colour::SERIES[self.series.len() % colour::SERIES.len()];
        self.series.push(Series {
            label: label.into(),
            points,
            colour,
            style,
            offset_px: 0.0,
        });
    }

    pub fn to_png(&self) -> Result<Vec<u8>, RenderError> {
        Canvas::draw(&self.scene()).to_png()
    }

    pub fn to_svg(&self) -> Result<String, RenderError> {
        self.scene().to_svg()
    }

    /// The plot laid out: axes with ticks and labels, the series, the legend.
    pub fn scene(&self) -> Scene {
        let (w, h) = (
            self.width_px.max(200) as f64,
            self.height_px.max(160) as f64,
        );
        let mut scene = Scene::new(w as usize, h as usize, colour::BACKGROUND, &self.title);
        let area = self.area(w, h);
        self.axes_items(&mut scene, &area, w, h);
        self.series_items(&mut scene, &area);
        self.legend_items(&mut scene, &area);
        scene
    }

    /// The axes' box in pixels and their ranges, over the finite points of every series.
    fn area(&self, w: f64, h: f64) -> PlotArea {
        let all: Vec<[f64; 2]> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().filter(finite).copied())
            .collect();
        PlotArea {
            box_px: [70.0, 40.0, w - 20.0, h - 50.0],
            x_axis: Axis::of(all.iter().map(|p| p[0]), false),
            y_axis: Axis::of(all.iter().map(|p| p[1]), self.y_from_zero),
        }
    }

    /// Gridlines and ticks at each axis's round values, the axes, the title and axis labels.
    fn axes_items(&self, scene: &mut Scene, area: &PlotArea, w: f64, h: f64) {
        let [x0, y0, x1, y1] = area.box_px;
        let (x_axis, y_axis) = (&area.x_axis, &area.y_axis);
        let grid = Stroke::solid(colour::PLOT_GRID, 1.0);
        let ink = Stroke::solid(colour::INK, 1.0);
        for v in x_axis.ticks() {
            let [x, _] = area.to_px([v, y_axis.lo]);
            scene.line([x, y0], [x, y1], grid);
            scene.line([x, y1], [x, y1 + 4.0], ink);
            scene.text([x, y1 + 12.0], 8.0, Anchor::Middle, &label(v));
        }
        for v in y_axis.ticks() {
            let [_, y] = area.to_px([x_axis.lo, v]);
            scene.line([x0, y], [x1, y], grid);
            scene.line([x0 - 4.0, y], [x0, y], ink);
            scene.text([x0 - 7.0, y], 8.0, Anchor::End, &label(v));
        }
        scene.push(Item::Polyline {
            points_px: vec![[x0, y0], [x0, y1], [x1, y1]],
            stroke: ink,
        });
        scene.text([w / 2.0, 16.0], 10.0, Anchor::Middle, &self.title);
        scene.text(
            [(x0 + x1) / 2.0, h - 16.0],
            8.0,
            Anchor::Middle,
            &self.x_label,
        );
        scene.text([x0 - 60.0, y0 - 14.0], 8.0, Anchor::Start, &self.y_label);
    }

    /// Each series' finite points, as a line or as markers.
    fn series_items(&self, scene: &mut Scene, area: &PlotArea) {
        for series in &self.series {
            let points: Vec<[f64; 2]> = series
                .points
                .iter()
                .filter(finite)
                .map(|&p| area.to_px(p))
                .collect();
            match series.style {
                SeriesStyle::Line => scene.push(Item::Polyline {
                    points_px: points,
                    stroke: Stroke::solid(series.colour, 1.5),
                }),
                SeriesStyle::Markers { shape, filled } => {
                    for p in points {
                        let at = [p[0] + series.offset_px, p[1]];
                        marker(scene, at, shape, filled, series.colour);
                    }
                }
            }
        }
    }

    /// The legend, in the plot's top-right corner: a boxed row a series.
    fn legend_items(&self, scene: &mut Scene, area: &PlotArea) {
        let [_, y0, x1, _] = area.box_px;
        let ink = Stroke::solid(colour::INK, 1.0);
        let width = self
            .series
            .iter()
            .map(|s| s.label.chars().count())
            .max()
            .unwrap_or(0) as f64
            * 8.0
            + 40.0;
        let (lx, ly) = (x1 - width - 6.0, y0 + 6.0);
        if !self.series.is_empty() {
            scene.push(Item::Polygon {
                points_px: vec![
                    [lx, ly],
                    [x1 - 6.0, ly],
                    [x1 - 6.0, ly + 16.0 * self.series.len() as f64 + 4.0],
                    [lx, ly + 16.0 * self.series.len() as f64 + 4.0],
                ],
                fill: Some(colour::BACKGROUND),
                stroke: Some(ink),
            });
        }
        for (i, series) in self.series.iter().enumerate() {
            let y = ly + 12.0 + 16.0 * i as f64;
            match series.style {
                SeriesStyle::Line => scene.line(
                    [lx + 6.0, y],
                    [lx + 24.0, y],
                    Stroke::solid(series.colour, 2.0),
                ),
                SeriesStyle::Markers { shape, filled } => {
                    marker(scene, [lx + 15.0, y], shape, filled, series.colour)
                }
            }
            scene.text([lx + 32.0, y], 8.0, Anchor::Start, &series.label);
        }
    }
}

/// Whether a point can be drawn: NaN and infinite values are left out.
fn finite(p: &&[f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

/// Where a plot's data goes: the axes' box `[x0, y0, x1, y1]` (px, y down) and their ranges.
struct PlotArea {
    box_px: [f64; 4],
    x_axis: Axis,
    y_axis: Axis,
}

impl PlotArea {
    /// Where a data point is drawn (px).
    fn to_px(&self, p: [f64; 2]) -> [f64; 2] {
        let [x0, y0, x1, y1] = self.box_px;
        let (x_axis, y_axis) = (&self.x_axis, &self.y_axis);
        [
            x0 + (p[0] - x_axis.lo) / (x_axis.hi - x_axis.lo) * (x1 - x0),
            y1 - (p[1] - y_axis.lo) / (y_axis.hi - y_axis.lo) * (y1 - y0),
        ]
    }
}

fn marker(scene: &mut Scene, c: [f64; 2], shape: MarkerShape, filled: bool, colour: Rgb) {
    let fill = filled.then_some(colour);
    let stroke = Some(Stroke::solid(colour, 1.5));
    let s = 4.5;
    let points_px = match shape {
        MarkerShape::Circle => {
            scene.push(Item::Circle {
                centre_px: c,
                radius_px: s,
                fill,
                stroke,
            });
            return;
        }
        MarkerShape::Square => vec![
            [c[0] - s, c[1] - s],
            [c[0] + s, c[1] - s],
            [c[0] + s, c[1] + s],
            [c[0] - s, c[1] + s],
        ],
        MarkerShape::Triangle => vec![
            [c[0], c[1] - s * 1.2],
            [c[0] + s, c[1] + s * 0.8],
            [c[0] - s, c[1] + s * 0.8],
        ],
        MarkerShape::Diamond => vec![
            [c[0], c[1] - s * 1.2],
            [c[0] + s, c[1]],
            [c[0], c[1] + s * 1.2],
            [c[0] - s, c[1]],
        ],
    };
    scene.push(Item::Polygon {
        points_px,
        fill,
        stroke,
    });
}

/// An axis range widened to round tick values.
struct Axis {
    lo: f64,
    hi: f64,
    step: f64,
}

impl Axis {
    fn of(values: impl Iterator<Item = f64>, from_zero: bool) -> Self {
        let (mut lo, mut hi) =
            values.fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
        if lo > hi {
            (lo, hi) = (0.0, 1.0);
        }
        if from_zero {
            lo = lo.min(0.0);
            hi = hi.max(0.0);
        }
        if hi - lo < 1e-12 {
            (lo, hi) = (lo - 0.5, hi + 0.5);
        }
        let raw = (hi - lo) / 5.0;
        let decade = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .map(|k| k * decade)
            .find(|&s| s >= raw)
            .unwrap_or(10.0 * decade);
        Self {
            lo: (lo / step).floor() * step,
            hi: (hi / step).ceil() * step,
            step,
        }
    }

    fn ticks(&self) -> impl Iterator<Item = f64> + '_ {
        let n = ((self.hi - self.lo) / self.step).round() as usize;
        (0..=n).map(move |i| self.lo + i as f64 * self.step)
    }
}

fn label(v: f64) -> String {
    let s = format!("{:.3}", if v.abs() < 1e-9 { 0.0 } else { v });
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Time per scan over a run: one line per stage, `(stage, ms for scan 0, 1, …)`.
pub fn timing_plot(stages: &[(&str, &[f64])]) -> Plot {
    let mut plot = Plot::new("time per scan", "scan index", "time (ms)");
    for (stage, ms) in stages {
        let points = ms.iter().enumerate().map(|(i, &t)| [i as f64, t]).collect();
        plot.add(stage, points, SeriesStyle::Line);
    }
    plot
}

/// One indent of the indent study, and whether a graph grew a meet point at it.
#[derive(Clone, Debug, PartialEq)]
pub struct IndentSample {
    pub depth_cells: f64,
    pub width_cells: f64,
    /// `thinning`, `gvg`, …
    pub graph: String,
    pub grew_meet_point: bool,
}

/// Depth × width of indents, a marker shape per graph, filled where it grew a meet point.
pub fn indent_study_plot(samples: &[IndentSample]) -> Plot {
    let mut plot = Plot::new(
        "indent study",
        "indent depth (cells)",
        "indent width (cells)",
    );
    let mut graphs: Vec<&str> = Vec::new();
    for s in samples {
        if !graphs.contains(&s.graph.as_str()) {
            graphs.push(&s.graph);
        }
    }
    let shapes = [
        MarkerShape::Circle,
        MarkerShape::Square,
        MarkerShape::Triangle,
        MarkerShape::Diamond,
    ];
    for (g, graph) in graphs.iter().enumerate() {
        for grew in [true, false] {
            let points: Vec<[f64; 2]> = samples
                .iter()
                .filter(|s| s.graph == *graph && s.grew_meet_point == grew)
                .map(|s| [s.depth_cells, s.width_cells])
                .collect();
            if points.is_empty() {
                continue;
            }
            let outcome = if grew { "meet point" } else { "none" };
            plot.series.push(Series {
                label: format!("{graph}: {outcome}"),
                points,
                colour: colour::SERIES[g % colour::SERIES.len()],
                style: SeriesStyle::Markers {
                    shape: shapes[g % shapes.len()],
                    filled: grew,
                },
                offset_px: (g as f64 - (graphs.len() as f64 - 1.0) / 2.0) * 6.0,
            });
        }
    }
    plot
}
