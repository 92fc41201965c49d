//! What can go wrong while drawing: only encoding, since every scene can be drawn.

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("cannot encode the {width} × {height} map as PNG: {source}")]
    Png {
        width: usize,
        height: usize,
        source: png::EncodingError,
    },
    #[error("a {width} × {height} px image is larger than the format allows")]
    TooLarge { width: usize, height: usize },
    #[error("cannot encode frame {frame} of the animation as GIF: {source}")]
    Gif {
        frame: usize,
        source: gif::EncodingError,
    },
}
