//! The incremental build as an animated GIF (the paper's Fig. 11): a map snapshot every K
//! scans, all drawn in one view (the union of their extents) and indexed into the fixed palette.

use super::canvas::Canvas;
use super::colour::{Rgb, PALETTE};
use super::error::RenderError;
use super::figure::MapFigure;
use super::map_scene::{FigureLimits, View};

/// Collects snapshots during a run and encodes them at the end.
#[derive(Clone, Debug)]
pub struct BuildAnimation {
    every_scans: usize,
    /// Frames kept at most; beyond it the snapshots are thinned evenly (default 150).
    pub max_frames: usize,
    /// Size of the animation's map area (default: 640 px the longer side).
    pub limits: FigureLimits,
    /// Time each frame shows (1/100 s; default 12); the last one shows 2 s.
    pub frame_delay_cs: u16,
    snapshots: Vec<MapFigure>,
}

impl BuildAnimation {
    /// A frame every `every_scans` scans (at least 1).
    pub fn new(every_scans: usize) -> Self {
        Self {
            every_scans: every_scans.max(1),
            max_frames: 150,
            limits: FigureLimits {
                max_side_px: 640,
                min_side_px: 200,
                ..FigureLimits::default()
            },
            frame_delay_cs: 12,
            snapshots: Vec::new(),
        }
    }

    /// Whether the scan with this index (from 0) gets a frame.
    pub fn wants(&self, scan_index: usize) -> bool {
        scan_index.is_multiple_of(self.every_scans)
    }

    /// Takes a snapshot after scan `scan_index` if it wants one; `figure` is only built then.
    pub fn offer(&mut self, scan_index: usize, figure: impl FnOnce() -> MapFigure) {
        if self.wants(scan_index) {
            self.snapshots.push(figure());
        }
    }

    /// Adds a snapshot unconditionally (the final map, say).
    pub fn push(&mut self, figure: MapFigure) {
        self.snapshots.push(figure);
    }

    /// Frames the GIF will have.
    pub fn frame_count(&self) -> usize {
        self.snapshots.len().min(self.max_frames.max(1))
    }

    /// The view every frame is drawn in.
    pub fn view(&self) -> View {
        let bounds = self
            .snapshots
            .iter()
            .filter_map(MapFigure::bounds_m)
            .reduce(|a, b| {
                [
                    [a[0][0].min(b[0][0]), a[0][1].min(b[0][1])],
                    [a[1][0].max(b[1][0]), a[1][1].max(b[1][1])],
                ]
            });
        View::fit(bounds.unwrap_or([[0.0; 2], [1.0; 2]]), &self.limits)
    }

    /// The animation, looping; an empty one is a single blank frame.
    pub fn to_gif(&self) -> Result<Vec<u8>, RenderError> {
        let view = self.view();
        let [width, height] = view.image_px();
        let too_large = RenderError::TooLarge { width, height };
        let w = u16::try_from(width).map_err(|_| too_large)?;
        let h = u16::try_from(height).map_err(|_| RenderError::TooLarge { width, height })?;
        let palette: Vec<u8> = PALETTE.iter().flat_map(|c| [c.0, c.1, c.2]).collect();
        let error = |frame| move |source| RenderError::Gif { frame, source };
        let mut bytes = Vec::new();
        let mut encoder = gif::Encoder::new(&mut bytes, w, h, &palette).map_err(error(0))?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(error(0))?;
        let chosen = self.chosen();
        let blank = [MapFigure::default()];
        let figures: Vec<&MapFigure> = if chosen.is_empty() {
            blank.iter().collect()
        } else {
            chosen
                .iter()
                .filter_map(|&i| self.snapshots.get(i))
                .collect()
        };
        let last = figures.len() - 1;
        for (i, figure) in figures.into_iter().enumerate() {
            let canvas = Canvas::draw(&figure.scene_in(&view));
            let mut frame = gif::Frame::from_indexed_pixels(w, h, indices(&canvas), None);
            frame.delay = if i == last { 200 } else { self.frame_delay_cs };
            encoder.write_frame(&frame).map_err(error(i))?;
        }
        drop(encoder);
        Ok(bytes)
    }

    /// Indices of the snapshots drawn: all, or `max_frames` spread evenly, first and last kept.
    fn chosen(&self) -> Vec<usize> {
        let (n, m) = (self.snapshots.len(), self.max_frames.max(1));
        if n <= m {
            return (0..n).collect();
        }
        if m == 1 {
            return vec![n - 1];
        }
        (0..m).map(|i| i * (n - 1) / (m - 1)).collect()
    }
}

/// Palette indices of a canvas's pixels. Every drawn colour is a palette colour; anything else
/// would take the nearest.
fn indices(canvas: &Canvas) -> Vec<u8> {
    let mut last = (PALETTE[0], 0u8);
    canvas
        .pixels()
        .iter()
        .map(|&c| {
            if c != last.0 {
                last = (c, nearest(c));
            }
            last.1
        })
        .collect()
}

fn nearest(c: Rgb) -> u8 {
    let distance = |p: &Rgb| {
        let d = |a: u8, b: u8| (i32::from(a) - i32::from(b)).pow(2);
        d(c.0, p.0) + d(c.1, p.1) + d(c.2, p.2)
    };
    let best = PALETTE.iter().enumerate().min_by_key(|(_, p)| distance(p));
    best.map_or(0, |(i, _)| i as u8)
}
