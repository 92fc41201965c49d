//! Figures: the map and its graph as SVG.

mod svg;

pub use svg::{graph_svg, RenderError};
