//! The drawing layer every figure and plot shares: a display list in pixel coordinates (x right,
//! y down), drawn by [`super::Canvas`] to PNG and by [`Scene::to_svg`] to SVG, so both files
//! show the same elements.

use super::colour::Rgb;

/// How a line is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stroke {
    pub colour: Rgb,
    pub width_px: f64,
    /// Dash and gap lengths (px); `None` for a solid line.
    pub dash_px: Option<[f64; 2]>,
}

impl Stroke {
    pub fn solid(colour: Rgb, width_px: f64) -> Self {
        Self {
            colour,
            width_px,
            dash_px: None,
        }
    }

    pub fn dashed(colour: Rgb, width_px: f64, dash_px: f64, gap_px: f64) -> Self {
        Self {
            colour,
            width_px,
            dash_px: Some([dash_px, gap_px]),
        }
    }
}

/// Where a text's anchor point lies on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// The anchor is the left end of the text's baseline box (vertically centred).
    Start,
    Middle,
    End,
}

/// One element of a scene.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// A raster of square cells, row 0 at the top, `cell_px` pixels a side, from `origin_px`
    /// (its top-left corner).
    Raster {
        origin_px: [f64; 2],
        cell_px: f64,
        columns: usize,
        cells: Vec<Rgb>,
    },
    Polyline {
        points_px: Vec<[f64; 2]>,
        stroke: Stroke,
    },
    Polygon {
        points_px: Vec<[f64; 2]>,
        fill: Option<Rgb>,
        stroke: Option<Stroke>,
    },
    Circle {
        centre_px: [f64; 2],
        radius_px: f64,
        fill: Option<Rgb>,
        stroke: Option<Stroke>,
    },
    /// One line of text; `size_px` is the height of a capital letter.
    Text {
        position_px: [f64; 2],
        size_px: f64,
        colour: Rgb,
        anchor: Anchor,
        text: String,
    },
}

/// A picture: its size, background and items in drawing order (later ones on top).
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub width_px: usize,
    pub height_px: usize,
    pub background: Rgb,
    /// A one-line description (SVG `<title>`).
    pub title: String,
    pub items: Vec<Item>,
}

impl Scene {
    pub fn new(width_px: usize, height_px: usize, background: Rgb, title: &str) -> Self {
        Self {
            width_px,
            height_px,
            background,
            title: title.to_string(),
            items: Vec::new(),
        }
    }

    pub fn push(&mut self, item: Item) {
        self.items.push(item);
    }

    pub fn line(&mut self, from_px: [f64; 2], to_px: [f64; 2], stroke: Stroke) {
        self.push(Item::Polyline {
            points_px: vec![from_px, to_px],
            stroke,
        });
    }

    pub fn text(&mut self, position_px: [f64; 2], size_px: f64, anchor: Anchor, text: &str) {
        self.push(Item::Text {
            position_px,
            size_px,
            colour: super::colour::INK,
            anchor,
            text: text.to_string(),
        });
    }
}

/// What draws items, a method a kind: the PNG canvas and the SVG writer, handed each item's
/// fields by [`Item::paint`] so that items are taken apart in one place.
pub(super) trait Painter {
    /// Why drawing can fail (a canvas cannot).
    type Error;
    fn raster(
        &mut self,
        origin_px: [f64; 2],
        cell_px: f64,
        columns: usize,
        cells: &[Rgb],
    ) -> Result<(), Self::Error>;
    fn polyline(&mut self, points_px: &[[f64; 2]], stroke: &Stroke) -> Result<(), Self::Error>;
    fn polygon(
        &mut self,
        points_px: &[[f64; 2]],
        fill: Option<Rgb>,
        stroke: Option<&Stroke>,
    ) -> Result<(), Self::Error>;
    fn circle(
        &mut self,
        centre_px: [f64; 2],
        radius_px: f64,
        fill: Option<Rgb>,
        stroke: Option<&Stroke>,
    ) -> Result<(), Self::Error>;
    fn text(
        &mut self,
        position_px: [f64; 2],
        size_px: f64,
        colour: Rgb,
        anchor: Anchor,
        text: &str,
    ) -> Result<(), Self::Error>;
}

impl Item {
    /// Draws the item with `painter`.
    pub(super) fn paint<P: Painter>(&self, painter: &mut P) -> Result<(), P::Error> {
        match self {
            Item::Raster {
                origin_px,
                cell_px,
                columns,
                cells,
            } => painter.raster(*origin_px, *cell_px, *columns, cells),
            Item::Polyline { points_px, stroke } => painter.polyline(points_px, stroke),
            Item::Polygon {
                points_px,
                fill,
                stroke,
            } => painter.polygon(points_px, *fill, stroke.as_ref()),
            Item::Circle {
                centre_px,
                radius_px,
                fill,
                stroke,
            } => painter.circle(*centre_px, *radius_px, *fill, stroke.as_ref()),
            Item::Text {
                position_px,
                size_px,
                colour,
                anchor,
                text,
            } => painter.text(*position_px, *size_px, *colour, *anchor, text),
        }
    }
}
