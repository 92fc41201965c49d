//! Scenes to SVG: the same items as the PNG, as vector elements; rasters are embedded as PNG
//! images one pixel a cell, drawn pixelated.

use std::fmt::Write;

use base64::Engine;

use super::canvas::encode_png;
use super::colour::Rgb;
use super::error::RenderError;
use super::scene::{Anchor, Painter, Scene, Stroke};

impl Scene {
    /// The scene as a standalone SVG document.
    pub fn to_svg(&self) -> Result<String, RenderError> {
        let (w, h) = (self.width_px, self.height_px);
        let mut out = String::new();
        let _ = writeln!(
            out,
            r#"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="{w}" height="{h}" viewBox="0 0 {w} {h}">
<title>{}</title>
<rect x="0" y="0" width="{w}" height="{h}" fill="{}"/>"#,
            escape(&self.title),
            self.background.hex()
        );
        let mut writer = SvgWriter(&mut out);
        for item in &self.items {
            item.paint(&mut writer)?;
        }
        out.push_str("</svg>\n");
        Ok(out)
    }
}

/// Writes each item as an SVG element.
struct SvgWriter<'a>(&'a mut String);

impl Painter for SvgWriter<'_> {
    type Error = RenderError;

    fn raster(
        &mut self,
        origin_px: [f64; 2],
        cell_px: f64,
        columns: usize,
        cells: &[Rgb],
    ) -> Result<(), RenderError> {
        let rows = cells.len().checked_div(columns).unwrap_or(0);
        if rows == 0 {
            return Ok(());
        }
        let samples: Vec<u8> = cells.iter().flat_map(|c| [c.0, c.1, c.2]).collect();
        let png = encode_png(columns, rows, png::ColorType::Rgb, &samples)?;
        let _ = writeln!(
            self.0,
            r#"<image x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" preserveAspectRatio="none" style="image-rendering:pixelated" xlink:href="data:image/png;base64,{}"/>"#,
            origin_px[0],
            origin_px[1],
            columns as f64 * cell_px,
            rows as f64 * cell_px,
            base64::engine::general_purpose::STANDARD.encode(png)
        );
        Ok(())
    }

    fn polyline(&mut self, points_px: &[[f64; 2]], stroke: &Stroke) -> Result<(), RenderError> {
        let _ = writeln!(
            self.0,
            r#"<polyline points="{}" fill="none" {}/>"#,
            points(points_px),
            stroke_attributes(stroke)
        );
        Ok(())
    }

    fn polygon(
        &mut self,
        points_px: &[[f64; 2]],
        fill: Option<Rgb>,
        stroke: Option<&Stroke>,
    ) -> Result<(), RenderError> {
        let _ = writeln!(
            self.0,
            r#"<polygon points="{}" fill="{}" {}/>"#,
            points(points_px),
            fill.map_or("none".to_string(), |c| c.hex()),
            stroke.map_or(String::new(), stroke_attributes)
        );
        Ok(())
    }

    fn circle(
        &mut self,
        centre_px: [f64; 2],
        radius_px: f64,
        fill: Option<Rgb>,
        stroke: Option<&Stroke>,
    ) -> Result<(), RenderError> {
        let _ = writeln!(
            self.0,
            r#"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="{}" {}/>"#,
            centre_px[0],
            centre_px[1],
            radius_px,
            fill.map_or("none".to_string(), |c| c.hex()),
            stroke.map_or(String::new(), stroke_attributes)
        );
        Ok(())
    }

    fn text(
        &mut self,
        position_px: [f64; 2],
        size_px: f64,
        colour: Rgb,
        anchor: Anchor,
        text: &str,
    ) -> Result<(), RenderError> {
        let anchor = match anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        // A sans-serif capital is about 0.72 em tall.
        let _ = writeln!(
            self.0,
            r#"<text x="{:.2}" y="{:.2}" font-family="sans-serif" font-size="{:.1}" fill="{}" text-anchor="{anchor}" dominant-baseline="central">{}</text>"#,
            position_px[0],
            position_px[1],
            size_px / 0.72,
            colour.hex(),
            escape(text)
        );
        Ok(())
    }
}

fn points(points_px: &[[f64; 2]]) -> String {
    let mut out = String::with_capacity(points_px.len() * 14);
    for (i, p) in points_px.iter().enumerate() {
        let _ = write!(
            out,
            "{}{:.2},{:.2}",
            if i > 0 { " " } else { "" },
            p[0],
            p[1]
        );
    }
    out
}

fn stroke_attributes(stroke: &Stroke) -> String {
    let mut out = format!(
        r#"stroke="{}" stroke-width="{:.2}" stroke-linejoin="round" stroke-linecap="round""#,
        stroke.colour.hex(),
        stroke.width_px
    );
    if let Some([dash, gap]) = stroke.dash_px {
        let _ = write!(out, r#" stroke-dasharray="{dash:.1} {gap:.1}""#);
    }
    out
}

/// Escapes the five XML special characters.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}
