//! Figures, animation and plots. Everything is drawn through one layer: a [`Scene`] (a display
//! list in pixels) that [`Canvas`] rasterizes to PNG and [`Scene::to_svg`] writes as SVG, in the
//! colours of [`colour`].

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
mod svg;

pub use animation::BuildAnimation;
pub use canvas::Canvas;
pub use error::RenderError;
pub use figure::{CornerMark, GraphLayer, MapFigure, MapRaster, Mark, MarkKind, Overlay};
pub use map_scene::{FigureLimits, View, MAX_SIDE_PX};
pub use plot::{
    indent_study_plot, timing_plot, IndentSample, MarkerShape, Plot, Series, SeriesStyle,
};
pub use scene::{Anchor, Item, Scene, Stroke};
pub use svg::{graph_figure, graph_svg};
