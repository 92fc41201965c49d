//! A map_server image as 8-bit shades with alpha: PGM through `io::pgm`, PNG through `png`.

use std::path::Path;

use super::MapServerError;
use crate::geom::MAX_RASTER_CELLS;
use crate::io::pgm::parse_pgm;

/// Pixels in image order, each `[shade, alpha]` on 0-255 (colour averaged over its channels).
pub(super) struct Shades {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<[u8; 2]>,
}

const PNG_SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

/// Reads the image at `image` (named by `yaml` in errors); the format comes from its first bytes.
pub(super) fn read_shades(yaml: &Path, image: &Path) -> Result<Shades, MapServerError> {
    let bytes = std::fs::read(image).map_err(|source| MapServerError::ReadImage {
        yaml: yaml.to_owned(),
        image: image.to_owned(),
        source,
    })?;
    if bytes.starts_with(PNG_SIGNATURE) {
        return decode_png(&bytes, yaml, image);
    }
    let gray = parse_pgm(&bytes, image).map_err(|source| MapServerError::Pgm {
        yaml: yaml.to_owned(),
        source,
    })?;
    let max = u32::from(gray.maxval);
    let pixels = gray
        .pixels
        .iter()
        .map(|&v| [((u32::from(v) * 255 + max / 2) / max) as u8, 255])
        .collect();
    Ok(Shades {
        width: gray.width,
        height: gray.height,
        pixels,
    })
}

fn decode_png(bytes: &[u8], yaml: &Path, image: &Path) -> Result<Shades, MapServerError> {
    let png_error = |source| MapServerError::Png {
        yaml: yaml.to_owned(),
        image: image.to_owned(),
        source,
    };
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let header = decoder.read_header_info().map_err(png_error)?;
    let (width, height) = (header.width as usize, header.height as usize);
    if width.saturating_mul(height) > MAX_RASTER_CELLS {
        return Err(MapServerError::TooLarge {
            yaml: yaml.to_owned(),
            image: image.to_owned(),
            width,
            height,
            limit: MAX_RASTER_CELLS,
        });
    }
    let mut reader = decoder.read_info().map_err(png_error)?;
    let size = reader.output_buffer_size().unwrap_or(0);
    let mut buffer = vec![0; size];
    let frame = reader.next_frame(&mut buffer).map_err(png_error)?;
    let channels = frame.color_type.samples();
    let data = buffer.get(..frame.buffer_size()).unwrap_or(&[]);
    let rows = data.chunks_exact(frame.line_size.max(1)).take(height);
    let pixels = rows
        .flat_map(|row| row.chunks_exact(channels).take(width))
        .map(|px| {
            let (colour, alpha) = match px.len() {
                2 | 4 => (&px[..px.len() - 1], px[px.len() - 1]),
                _ => (px, 255),
            };
            let sum: u32 = colour.iter().map(|&c| u32::from(c)).sum();
            [(sum / colour.len().max(1) as u32) as u8, alpha]
        })
        .collect::<Vec<_>>();
    if pixels.len() != width * height {
        return Err(MapServerError::Truncated {
            yaml: yaml.to_owned(),
            image: image.to_owned(),
            expected: width * height,
            found: pixels.len(),
        });
    }
    Ok(Shades {
        width,
        height,
        pixels,
    })
}
