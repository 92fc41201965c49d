//! A map and its topological graph as one SVG: the raster as an embedded greyscale PNG, edges as
//! polylines, nodes as a shape per kind (junction: red circle, end: blue square, isolated: grey
//! diamond, ring: green triangle).

use std::fmt::Write;

use crate::geom::{CellState, RasterFrame};
use crate::topology::{Graph, NodeKind};

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("cannot encode the {width} × {height} map as PNG: {source}")]
    Png {
        width: usize,
        height: usize,
        source: png::EncodingError,
    },
}

/// Draws `cells` (row-major in image order over `frame`; a missing cell is drawn unknown) and
/// `graph` on them. User units are cells, so the picture keeps the raster's proportions.
pub fn graph_svg(
    frame: &RasterFrame,
    cells: &[CellState],
    graph: &Graph,
) -> Result<String, RenderError> {
    let (width, height) = (frame.width, frame.height);
    let png = map_png(width, height, cells)?;
    let longest = width.max(height).max(1) as f64;
    let scale = (1000.0 / longest).max(1.0).round();
    let stroke = (longest / 400.0).max(0.4);
    let size = (longest / 150.0).max(1.2);
    // World metres → SVG user units (cells, y down from the top row).
    let to_svg = |p: [f64; 2]| {
        let x = (p[0] - frame.origin_m[0]) / frame.resolution_m;
        let y = height as f64 - (p[1] - frame.origin_m[1]) / frame.resolution_m;
        (x, y)
    };
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="{}" height="{}" viewBox="0 0 {width} {height}">
<title>{} nodes ({} junctions, {} ends), {} edges, cycle rank {}</title>
<image x="0" y="0" width="{width}" height="{height}" preserveAspectRatio="none" style="image-rendering:pixelated" xlink:href="data:image/png;base64,{}"/>"#,
        width as f64 * scale,
        height as f64 * scale,
        graph.nodes.len(),
        graph.count_kind(NodeKind::Junction),
        graph.count_kind(NodeKind::End),
        graph.edges.len(),
        graph.cycle_rank(),
        base64(&png),
    );
    let _ = writeln!(
        out,
        r##"<g fill="none" stroke="#1f77b4" stroke-width="{stroke:.2}" stroke-linejoin="round" stroke-linecap="round">"##
    );
    for edge in &graph.edges {
        let points: Vec<String> = edge
            .polyline_m
            .iter()
            .map(|&p| {
                let (x, y) = to_svg(p);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let _ = writeln!(out, r#"<polyline points="{}"/>"#, points.join(" "));
    }
    out.push_str("</g>\n<g stroke=\"#000000\" stroke-width=\"0.2\">\n");
    for node in &graph.nodes {
        let (x, y) = to_svg(node.position_m);
        node_shape(&mut out, node.kind, x, y, size);
    }
    // A legend in the top-left corner, one line a kind.
    out.push_str("</g>\n<g stroke=\"#000000\" stroke-width=\"0.2\">\n");
    let _ = writeln!(
        out,
        r##"<rect x="0" y="0" width="{:.2}" height="{:.2}" fill="#ffffff" fill-opacity="0.85" stroke="none"/>"##,
        size * 14.0,
        size * 12.5
    );
    let kinds = [
        (NodeKind::Junction, "junction"),
        (NodeKind::End, "end"),
        (NodeKind::Isolated, "isolated"),
        (NodeKind::Ring, "ring"),
    ];
    for (line, (kind, name)) in kinds.into_iter().enumerate() {
        let y = size * (2.0 + 3.0 * line as f64);
        node_shape(&mut out, kind, size * 2.0, y, size);
        let _ = writeln!(
            out,
            r#"<text x="{:.2}" y="{:.2}" font-size="{:.2}" font-family="sans-serif" stroke="none">{name}</text>"#,
            size * 4.0,
            y + size * 0.8,
            size * 2.4
        );
    }
    out.push_str("</g>\n</svg>\n");
    Ok(out)
}

/// A node mark: junction red circle, end blue square, isolated grey diamond, ring green triangle.
fn node_shape(out: &mut String, kind: NodeKind, x: f64, y: f64, s: f64) {
    let _ = match kind {
        NodeKind::Junction => writeln!(
            out,
            r##"<circle cx="{x:.2}" cy="{y:.2}" r="{s:.2}" fill="#d62728"/>"##
        ),
        NodeKind::End => writeln!(
            out,
            r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#1f5fd4"/>"##,
            x - s * 0.8,
            y - s * 0.8,
            s * 1.6,
            s * 1.6
        ),
        NodeKind::Isolated => writeln!(
            out,
            r##"<polygon points="{x:.2},{:.2} {:.2},{y:.2} {x:.2},{:.2} {:.2},{y:.2}" fill="#7f7f7f"/>"##,
            y - s,
            x + s,
            y + s,
            x - s
        ),
        NodeKind::Ring => writeln!(
            out,
            r##"<polygon points="{x:.2},{:.2} {:.2},{:.2} {:.2},{:.2}" fill="#2ca02c"/>"##,
            y - s,
            x + s,
            y + s * 0.8,
            x - s,
            y + s * 0.8
        ),
    };
}

/// The raster as an 8-bit greyscale PNG: free light, unknown mid grey, occupied dark.
fn map_png(width: usize, height: usize, cells: &[CellState]) -> Result<Vec<u8>, RenderError> {
    let error = |source| RenderError::Png {
        width,
        height,
        source,
    };
    let pixels: Vec<u8> = (0..width * height)
        .map(|i| match cells.get(i) {
            Some(CellState::Free) => 250,
            Some(CellState::Occupied) => 40,
            Some(CellState::Unknown) | None => 190,
        })
        .collect();
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width as u32, height as u32);
    encoder.set_color(png::ColorType::Grayscale);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(error)?;
    writer.write_image_data(&pixels).map_err(error)?;
    writer.finish().map_err(error)?;
    Ok(bytes)
}

/// Standard base64 with padding (RFC 4648), for the data URI.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    }
}
