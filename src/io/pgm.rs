//! Netpbm greyscale images (PGM), binary `P5` and plain `P2`, 8 or 16 bits.

use std::path::{Path, PathBuf};

use crate::geom::MAX_RASTER_CELLS;
use crate::thinning::BitGrid;

/// A greyscale image in image order (row 0 at the top).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GrayImage {
    pub width: usize,
    pub height: usize,
    pub maxval: u16,
    pub pixels: Vec<u16>,
}

#[derive(Debug, thiserror::Error)]
pub enum PgmError {
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: empty file, expected a PGM image", path.display())]
    Empty { path: PathBuf },
    #[error("{}: not a PGM image: magic number {found:?}, expected \"P5\" (binary) or \"P2\" (plain)", path.display())]
    BadMagic { path: PathBuf, found: String },
    #[error("{}: header field `{field}`: {problem}", path.display())]
    Header {
        path: PathBuf,
        field: &'static str,
        problem: String,
    },
    #[error("{}: image of {width} × {height} cells exceeds the limit of {limit} cells", path.display())]
    TooLarge {
        path: PathBuf,
        width: usize,
        height: usize,
        limit: usize,
    },
    #[error("{}: pixel data truncated: {expected} pixels declared, {found} present", path.display())]
    Truncated {
        path: PathBuf,
        expected: usize,
        found: usize,
    },
    #[error("{}: pixel {index} has value {value}, above the declared maximum {maxval}", path.display())]
    PixelAboveMax {
        path: PathBuf,
        index: usize,
        value: u32,
        maxval: u16,
    },
}

/// Reads a PGM file.
pub fn read_pgm(path: &Path) -> Result<GrayImage, PgmError> {
    let bytes = std::fs::read(path).map_err(|source| PgmError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_pgm(&bytes, path)
}

/// Parses PGM bytes; `path` only names the source in errors.
pub fn parse_pgm(bytes: &[u8], path: &Path) -> Result<GrayImage, PgmError> {
    let plain = read_magic(bytes, path)?;
    let mut cursor = Tokens { bytes, pos: 2 };
    let Header {
        width,
        height,
        maxval,
        cells,
    } = read_header(&mut cursor, path)?;
    let pixels = if plain {
        read_plain_pixels(&mut cursor, cells, path)?
    } else {
        read_binary_pixels(bytes, cursor.pos, cells, maxval, path)?
    };
    if let Some((index, &value)) = pixels.iter().enumerate().find(|(_, &v)| v > maxval) {
        return Err(PgmError::PixelAboveMax {
            path: path.to_owned(),
            index,
            value: value as u32,
            maxval,
        });
    }
    Ok(GrayImage {
        width,
        height,
        maxval,
        pixels,
    })
}

/// Whether the image is plain (`P2`) or binary (`P5`), from its magic number.
fn read_magic(bytes: &[u8], path: &Path) -> Result<bool, PgmError> {
    if bytes.is_empty() {
        return Err(PgmError::Empty {
            path: path.to_owned(),
        });
    }
    let magic = &bytes[..bytes.len().min(2)];
    match magic {
        b"P5" => Ok(false),
        b"P2" => Ok(true),
        _ => Err(PgmError::BadMagic {
            path: path.to_owned(),
            found: String::from_utf8_lossy(magic).into_owned(),
        }),
    }
}

/// A PGM header's size and depth, checked against the raster cell limit.
struct Header {
    width: usize,
    height: usize,
    maxval: u16,
    cells: usize,
}

/// Reads width, height and maxval after the magic number and checks them.
fn read_header(cursor: &mut Tokens, path: &Path) -> Result<Header, PgmError> {
    let header = |field: &'static str, problem: String| PgmError::Header {
        path: path.to_owned(),
        field,
        problem,
    };
    let mut number = |field: &'static str| -> Result<u64, PgmError> {
        let token = cursor
            .next_token()
            .ok_or_else(|| header(field, "missing".into()))?;
        let text = String::from_utf8_lossy(token).into_owned();
        text.parse::<u64>()
            .map_err(|_| header(field, format!("{text:?} is not a non-negative integer")))
    };
    let width = number("width")?;
    let height = number("height")?;
    let maxval = number("maxval")?;
    if width == 0 || height == 0 {
        return Err(header(
            "width",
            format!("image is {width} × {height}, expected at least 1 × 1"),
        ));
    }
    if !(1..=65535).contains(&maxval) {
        return Err(header("maxval", format!("{maxval}, expected 1 to 65535")));
    }
    let cells = width.saturating_mul(height);
    if cells > MAX_RASTER_CELLS as u64 {
        return Err(PgmError::TooLarge {
            path: path.to_owned(),
            width: width as usize,
            height: height as usize,
            limit: MAX_RASTER_CELLS,
        });
    }
    Ok(Header {
        width: width as usize,
        height: height as usize,
        maxval: maxval as u16,
        cells: cells as usize,
    })
}

/// A binary image's pixels, one byte each or two (big-endian) above maxval 255, from the
/// byte after the header's last token at `header_end`.
fn read_binary_pixels(
    bytes: &[u8],
    header_end: usize,
    cells: usize,
    maxval: u16,
    path: &Path,
) -> Result<Vec<u16>, PgmError> {
    // Exactly one whitespace byte separates the header from binary data.
    let start = header_end + 1;
    let bytes_per_pixel = if maxval > 255 { 2 } else { 1 };
    let data = bytes.get(start..).unwrap_or(&[]);
    if data.len() < cells * bytes_per_pixel {
        return Err(PgmError::Truncated {
            path: path.to_owned(),
            expected: cells,
            found: data.len() / bytes_per_pixel,
        });
    }
    Ok(if bytes_per_pixel == 1 {
        data[..cells].iter().map(|&b| b as u16).collect()
    } else {
        data[..2 * cells]
            .chunks_exact(2)
            .map(|p| u16::from_be_bytes([p[0], p[1]]))
            .collect()
    })
}

/// A plain image's pixels, one decimal token each.
fn read_plain_pixels(cursor: &mut Tokens, cells: usize, path: &Path) -> Result<Vec<u16>, PgmError> {
    let mut pixels = Vec::with_capacity(cells);
    while pixels.len() < cells {
        let Some(token) = cursor.next_token() else {
            return Err(PgmError::Truncated {
                path: path.to_owned(),
                expected: cells,
                found: pixels.len(),
            });
        };
        let value = std::str::from_utf8(token)
            .ok()
            .and_then(|t| t.parse::<u32>().ok())
            .ok_or_else(|| PgmError::Header {
                path: path.to_owned(),
                field: "pixel",
                problem: format!(
                    "pixel {} is {:?}, not a number",
                    pixels.len(),
                    String::from_utf8_lossy(token)
                ),
            })?;
        pixels.push(value.min(u16::MAX as u32 + 1) as u16);
        if value > u16::MAX as u32 {
            return Err(PgmError::PixelAboveMax {
                path: path.to_owned(),
                index: pixels.len() - 1,
                value,
                maxval: u16::MAX,
            });
        }
    }
    Ok(pixels)
}

/// Whitespace-separated header tokens, skipping `#` comments.
struct Tokens<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Tokens<'a> {
    fn next_token(&mut self) -> Option<&'a [u8]> {
        loop {
            match self.bytes.get(self.pos)? {
                b'#' => {
                    while self.bytes.get(self.pos).is_some_and(|&b| b != b'\n') {
                        self.pos += 1;
                    }
                }
                b if b.is_ascii_whitespace() => self.pos += 1,
                _ => break,
            }
        }
        let start = self.pos;
        while self
            .bytes
            .get(self.pos)
            .is_some_and(|b| !b.is_ascii_whitespace())
        {
            self.pos += 1;
        }
        Some(&self.bytes[start..self.pos])
    }
}

impl GrayImage {
    /// The cells at or above `threshold` on a 0-255 scale (scaled for other maxvals) as set cells:
    /// with the default 128, a PGM's free space.
    pub fn threshold(&self, threshold: u8) -> BitGrid {
        let (t, m) = (threshold as u32, self.maxval as u32);
        BitGrid::from_fn(self.width, self.height, |c, r| {
            self.pixels[r * self.width + c] as u32 * 255 >= t * m
        })
    }
}

/// Encodes an 8-bit binary PGM (P5).
pub fn encode_pgm(width: usize, height: usize, pixels: &[u8]) -> Vec<u8> {
    assert_eq!(
        pixels.len(),
        width * height,
        "pixel count must match the size"
    );
    let mut out = format!("P5\n{width} {height}\n255\n").into_bytes();
    out.extend_from_slice(pixels);
    out
}

/// Encodes a bit grid as a P5 image: 255 for set cells, 0 else.
pub fn encode_bitgrid(grid: &BitGrid) -> Vec<u8> {
    let mut pixels = vec![0u8; grid.width() * grid.height()];
    for (c, r) in grid.iter_ones() {
        pixels[r * grid.width() + c] = 255;
    }
    encode_pgm(grid.width(), grid.height(), &pixels)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(bytes: &[u8]) -> Result<GrayImage, PgmError> {
        parse_pgm(bytes, Path::new("t.pgm"))
    }

    #[test]
    fn reads_binary_and_plain_alike() {
        let binary = parse(b"P5\n# comment\n3 1\n255\n\x00\x80\xff").unwrap();
        let plain = parse(b"P2 3 1 255\n0 128 # c\n 255\n").unwrap();
        assert_eq!(binary, plain);
        assert_eq!(binary.threshold(128).to_ascii('o', '.'), ".oo\n");
    }

    #[test]
    fn round_trips_a_bitgrid() {
        let g = BitGrid::from_ascii(".o.\noo.", "o");
        let img = parse(&encode_bitgrid(&g)).unwrap();
        assert_eq!(img.threshold(128), g);
    }

    #[test]
    fn reads_sixteen_bit() {
        let img = parse(b"P5 2 1 65535\n\x00\x01\xff\xff").unwrap();
        assert_eq!(img.pixels, vec![1, 65535]);
        assert_eq!(img.threshold(128).to_ascii('o', '.'), ".o\n");
    }

    #[test]
    fn bad_input_is_named() {
        let msg = |b: &[u8]| parse(b).unwrap_err().to_string();
        assert!(msg(b"").contains("empty file"));
        assert!(msg(b"P6 1 1 255\n\x00").contains("magic number \"P6\""));
        assert!(msg(b"P5 2 2 255\n\x00").contains("truncated: 4 pixels declared, 1 present"));
        assert!(msg(b"P5 2 2 0\n\x00").contains("`maxval`"));
        assert!(msg(b"P5 2 x 255\n").contains("`height`"));
        assert!(msg(b"P5 100000 100000 255\n").contains("exceeds the limit"));
        assert!(msg(b"P2 1 1 10\n11").contains("above the declared maximum"));
        assert!(msg(b"P5 0 3 255\n").contains("`width`"));
    }
}
