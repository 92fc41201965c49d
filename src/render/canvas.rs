//! Scenes to pixels: a plain RGB raster drawn without anti-aliasing, so every pixel has one of
//! the palette's colours (tests read them, the GIF indexes them), and encoded as PNG.

use std::convert::Infallible;

use super::colour::Rgb;
use super::error::RenderError;
use super::font;
use super::scene::{Anchor, Painter, Scene, Stroke};

/// An RGB image, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Canvas {
    width_px: usize,
    height_px: usize,
    pixels: Vec<Rgb>,
}

impl Canvas {
    pub fn new(width_px: usize, height_px: usize, background: Rgb) -> Self {
        Self {
            width_px,
            height_px,
            pixels: vec![background; width_px * height_px],
        }
    }

    /// Draws every item of `scene` in order.
    pub fn draw(scene: &Scene) -> Self {
        let mut canvas = Self::new(scene.width_px, scene.height_px, scene.background);
        for item in &scene.items {
            let Ok(()) = item.paint(&mut canvas);
        }
        canvas
    }

    pub fn width_px(&self) -> usize {
        self.width_px
    }

    pub fn height_px(&self) -> usize {
        self.height_px
    }

    /// Pixels row-major from the top-left.
    pub fn pixels(&self) -> &[Rgb] {
        &self.pixels
    }

    pub fn pixel(&self, x: usize, y: usize) -> Option<Rgb> {
        (x < self.width_px)
            .then(|| self.pixels.get(y * self.width_px + x).copied())
            .flatten()
    }

    /// An 8-bit RGB PNG.
    pub fn to_png(&self) -> Result<Vec<u8>, RenderError> {
        let bytes: Vec<u8> = self.pixels.iter().flat_map(|c| [c.0, c.1, c.2]).collect();
        encode_png(self.width_px, self.height_px, png::ColorType::Rgb, &bytes)
    }

    fn set(&mut self, x: i64, y: i64, colour: Rgb) {
        if x >= 0 && y >= 0 && (x as usize) < self.width_px && (y as usize) < self.height_px {
            self.pixels[y as usize * self.width_px + x as usize] = colour;
        }
    }

    /// Pixel range whose centres lie in [lo, hi), clipped to the canvas.
    fn span(lo: f64, hi: f64, limit: usize) -> std::ops::Range<usize> {
        let a = (lo - 0.5).ceil().clamp(0.0, limit as f64) as usize;
        let b = (hi - 0.5).ceil().clamp(0.0, limit as f64) as usize;
        a..b.max(a)
    }

    /// Colours the pixels around the segment `a`–`b` within `reach` px for which `paint`, given
    /// the squared distance of the pixel centre to the segment, says so.
    fn cover(&mut self, a: [f64; 2], b: [f64; 2], reach: f64, paint: impl Fn(f64) -> Option<Rgb>) {
        let xs = Self::span(
            a[0].min(b[0]) - reach,
            a[0].max(b[0]) + reach + 1.0,
            self.width_px,
        );
        let ys = Self::span(
            a[1].min(b[1]) - reach,
            a[1].max(b[1]) + reach + 1.0,
            self.height_px,
        );
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        for y in ys {
            for x in xs.clone() {
                let (px, py) = (x as f64 + 0.5 - a[0], y as f64 + 0.5 - a[1]);
                let t = if len2 > 0.0 {
                    ((px * dx + py * dy) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let (ex, ey) = (px - t * dx, py - t * dy);
                if let Some(colour) = paint(ex * ex + ey * ey) {
                    self.set(x as i64, y as i64, colour);
                }
            }
        }
    }

    fn segment(&mut self, a: [f64; 2], b: [f64; 2], stroke: &Stroke) {
        // Lines thinner than a pixel are drawn one pixel wide, so they never vanish.
        let half = stroke.width_px.max(1.0) / 2.0;
        let colour = stroke.colour;
        self.cover(a, b, half, |d2| (d2 <= half * half).then_some(colour));
    }

    /// Even-odd fill of the pixels whose centres lie inside the polygon.
    fn fill_polygon(&mut self, points: &[[f64; 2]], colour: Rgb) {
        if points.len() < 3 {
            return;
        }
        let (lo, hi) = points.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(p[1]), hi.max(p[1]))
        });
        let mut crossings = Vec::new();
        for y in Self::span(lo, hi, self.height_px) {
            let yc = y as f64 + 0.5;
            crossings.clear();
            for (i, a) in points.iter().enumerate() {
                let b = points[(i + 1) % points.len()];
                if (a[1] <= yc) != (b[1] <= yc) {
                    crossings.push(a[0] + (yc - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
                }
            }
            crossings.sort_by(f64::total_cmp);
            for pair in crossings.chunks_exact(2) {
                for x in Self::span(pair[0], pair[1], self.width_px) {
                    self.set(x as i64, y as i64, colour);
                }
            }
        }
    }
}

/// A canvas draws each item into its pixels.
impl Painter for Canvas {
    type Error = Infallible;

    fn raster(
        &mut self,
        origin_px: [f64; 2],
        cell_px: f64,
        columns: usize,
        cells: &[Rgb],
    ) -> Result<(), Infallible> {
        let rows = cells.len().checked_div(columns).unwrap_or(0);
        if rows == 0 || cell_px.is_nan() || cell_px <= 0.0 {
            return Ok(());
        }
        let xs = Self::span(
            origin_px[0],
            origin_px[0] + columns as f64 * cell_px,
            self.width_px,
        );
        let ys = Self::span(
            origin_px[1],
            origin_px[1] + rows as f64 * cell_px,
            self.height_px,
        );
        let col_of: Vec<usize> = xs
            .clone()
            .map(|x| (((x as f64 + 0.5 - origin_px[0]) / cell_px) as usize).min(columns - 1))
            .collect();
        for y in ys {
            let row = (((y as f64 + 0.5 - origin_px[1]) / cell_px) as usize).min(rows - 1);
            let src = &cells[row * columns..(row + 1) * columns];
            let dst = &mut self.pixels[y * self.width_px..][xs.clone()];
            for (d, &c) in dst.iter_mut().zip(&col_of) {
                *d = src[c];
            }
        }
        Ok(())
    }

    fn polyline(&mut self, points: &[[f64; 2]], stroke: &Stroke) -> Result<(), Infallible> {
        let Some([dash, gap]) = stroke.dash_px.filter(|d| d[0] > 0.0 && d[1] >= 0.0) else {
            for pair in points.windows(2) {
                self.segment(pair[0], pair[1], stroke);
            }
            return Ok(());
        };
        // The dash pattern runs on along the whole polyline.
        let period = dash + gap;
        let mut phase = 0.0;
        for pair in points.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let length = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            let at = |s: f64| {
                let t = if length > 0.0 { s / length } else { 0.0 };
                [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
            };
            let mut s = 0.0;
            while s < length {
                let in_dash = phase < dash;
                let step = (if in_dash {
                    dash - phase
                } else {
                    period - phase
                })
                .min(length - s);
                if in_dash {
                    self.segment(at(s), at(s + step), stroke);
                }
                s += step;
                phase = (phase + step) % period;
            }
        }
        Ok(())
    }

    fn polygon(
        &mut self,
        points_px: &[[f64; 2]],
        fill: Option<Rgb>,
        stroke: Option<&Stroke>,
    ) -> Result<(), Infallible> {
        if let Some(colour) = fill {
            self.fill_polygon(points_px, colour);
        }
        if let (Some(stroke), Some(&first)) = (stroke, points_px.first()) {
            let mut closed = points_px.to_vec();
            closed.push(first);
            self.polyline(&closed, stroke)?;
        }
        Ok(())
    }

    fn circle(
        &mut self,
        centre_px: [f64; 2],
        radius_px: f64,
        fill: Option<Rgb>,
        stroke: Option<&Stroke>,
    ) -> Result<(), Infallible> {
        let (r, half) = (radius_px, stroke.map_or(0.0, |s| s.width_px.max(1.0) / 2.0));
        self.cover(centre_px, centre_px, r + half, |d2| {
            let d = d2.sqrt();
            match (stroke, fill) {
                (Some(s), _) if (d - r).abs() <= half => Some(s.colour),
                (_, Some(colour)) if d <= r => Some(colour),
                _ => None,
            }
        });
        Ok(())
    }

    fn text(
        &mut self,
        at: [f64; 2],
        size_px: f64,
        colour: Rgb,
        anchor: Anchor,
        text: &str,
    ) -> Result<(), Infallible> {
        let dot = font::dot_px(size_px);
        let width = font::text_width_px(text, size_px);
        let left = match anchor {
            Anchor::Start => at[0],
            Anchor::Middle => at[0] - width / 2.0,
            Anchor::End => at[0] - width,
        }
        .round() as i64;
        let top = (at[1] - (font::GLYPH_ROWS * dot) as f64 / 2.0).round() as i64;
        for (col, row) in font::dots(text) {
            for dy in 0..dot {
                for dx in 0..dot {
                    let x = left + (col * dot + dx) as i64;
                    let y = top + (row * dot + dy) as i64;
                    self.set(x, y, colour);
                }
            }
        }
        Ok(())
    }
}

/// Encodes 8-bit samples of `colour` type as PNG.
pub(crate) fn encode_png(
    width: usize,
    height: usize,
    colour: png::ColorType,
    samples: &[u8],
) -> Result<Vec<u8>, RenderError> {
    let error = |source| RenderError::Png {
        width,
        height,
        source,
    };
    let (w, h) = (
        u32::try_from(width).map_err(|_| RenderError::TooLarge { width, height })?,
        u32::try_from(height).map_err(|_| RenderError::TooLarge { width, height })?,
    );
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, w, h);
    encoder.set_color(colour);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Fast);
    let mut writer = encoder.write_header().map_err(error)?;
    writer.write_image_data(samples).map_err(error)?;
    writer.finish().map_err(error)?;
    Ok(bytes)
}
