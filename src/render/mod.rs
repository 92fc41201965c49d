//! Figures: the map and its graph as SVG.

mod svg;

pub use svg::{graph_svg, RenderError};

mod animation;
mod canvas;
pub mod colour;
mod error;
mod figure;
mod font;
mod map_scene;
mod plot;
mod scene;
mod scene_svg;

pub use animation::BuildAnimation;
pub use canvas::Canvas;
pub use figure::{CornerMark, GraphLayer, MapFigure, MapRaster, Mark, MarkKind, Overlay};
pub use map_scene::{FigureLimits, View};
pub use plot::{
    indent_study_plot, timing_plot, IndentSample, MarkerShape, Plot, Series, SeriesStyle,
};
pub use scene::{Anchor, Item, Scene, Stroke};
