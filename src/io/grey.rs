//! Any PNG (every colour type and bit depth) or PGM as 8-bit grey, the way OpenCV's
//! `imread(..., IMREAD_GRAYSCALE)` reads it, as the room segmentation benchmark reads its plans:
//! colour weighted 0.299 R + 0.587 G + 0.114 B (OpenCV's fixed-point weights), alpha dropped,
//! 16-bit samples cut to their high byte.

use std::path::{Path, PathBuf};

use crate::geom::MAX_RASTER_CELLS;
use crate::io::pgm::{parse_pgm, PgmError};

/// Pixels in image order, row 0 at the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GreyImage {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<u8>,
}

#[derive(Debug, thiserror::Error)]
pub enum GreyImageError {
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: not a PNG image: {source}", path.display())]
    Png {
        path: PathBuf,
        source: png::DecodingError,
    },
    #[error(transparent)]
    Pgm(#[from] PgmError),
    #[error("{}: {width} × {height} pixels is more than {limit}", path.display())]
    TooLarge {
        path: PathBuf,
        width: usize,
        height: usize,
        limit: usize,
    },
    #[error("{}: the image holds {found} of its {expected} pixels", path.display())]
    Truncated {
        path: PathBuf,
        expected: usize,
        found: usize,
    },
}

const PNG_SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

/// Reads a PNG or a PGM (by its first bytes).
pub fn read_grey(path: &Path) -> Result<GreyImage, GreyImageError> {
    let bytes = std::fs::read(path).map_err(|source| GreyImageError::Io {
        path: path.to_owned(),
        source,
    })?;
    if !bytes.starts_with(PNG_SIGNATURE) {
        let pgm = parse_pgm(&bytes, path)?;
        let max = u32::from(pgm.maxval.max(1));
        let pixels = (pgm.pixels.iter())
            .map(|&v| ((u32::from(v) * 255 + max / 2) / max) as u8)
            .collect();
        return Ok(GreyImage {
            width: pgm.width,
            height: pgm.height,
            pixels,
        });
    }
    let png_error = |source| GreyImageError::Png {
        path: path.to_owned(),
        source,
    };
    let mut decoder = png::Decoder::new(std::io::Cursor::new(&bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let header = decoder.read_header_info().map_err(png_error)?;
    let (width, height) = (header.width as usize, header.height as usize);
    if width.saturating_mul(height) > MAX_RASTER_CELLS {
        return Err(GreyImageError::TooLarge {
            path: path.to_owned(),
            width,
            height,
            limit: MAX_RASTER_CELLS,
        });
    }
    let mut reader = decoder.read_info().map_err(png_error)?;
    let mut buffer = vec![0; reader.output_buffer_size().unwrap_or(0)];
    let frame = reader.next_frame(&mut buffer).map_err(png_error)?;
    let channels = frame.color_type.samples();
    let data = buffer.get(..frame.buffer_size()).unwrap_or(&[]);
    let pixels: Vec<u8> = data
        .chunks_exact(frame.line_size.max(1))
        .take(height)
        .flat_map(|row| row.chunks_exact(channels).take(width))
        .map(|px| match px.len() {
            1 | 2 => px[0],
            _ => opencv_grey(px[0], px[1], px[2]),
        })
        .collect();
    if pixels.len() != width * height {
        return Err(GreyImageError::Truncated {
            path: path.to_owned(),
            expected: width * height,
            found: pixels.len(),
        });
    }
    Ok(GreyImage {
        width,
        height,
        pixels,
    })
}

/// OpenCV's RGB → grey in fixed point (14 bits, rounded): 0.299 R + 0.587 G + 0.114 B.
fn opencv_grey(r: u8, g: u8, b: u8) -> u8 {
    let weighted = 4899 * u32::from(r) + 9617 * u32::from(g) + 1868 * u32::from(b);
    ((weighted + (1 << 13)) >> 14) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grey_follows_opencvs_weights() {
        assert_eq!(opencv_grey(255, 255, 255), 255);
        assert_eq!(opencv_grey(0, 0, 0), 0);
        assert_eq!(opencv_grey(255, 0, 0), 76);
        assert_eq!(opencv_grey(0, 255, 0), 150);
        assert_eq!(opencv_grey(0, 0, 255), 29);
    }
}
