//! Drawing a large floor: 600 × 400 cells with a graph of 500 edges, walls, corners and a
//! trajectory, to PNG and SVG (the issue wants well under a second), and a short animation.

use criterion::{BenchmarkId, Criterion};
use thinmap::features::CornerKind;
use thinmap::geom::{CellState, Pose2, RasterFrame};
use thinmap::render::{
    BuildAnimation, CornerMark, FigureLimits, GraphLayer, MapFigure, MapRaster, Mark, MarkKind,
};

/// A 30 m × 20 m floor at 5 cm: rooms on a 2 m lattice, a graph edge along each lattice
/// segment (500 of them, three points each) and marks at the lattice nodes.
fn large_floor() -> MapFigure {
    let (w, h, res) = (600, 400, 0.05);
    let cells = (0..w * h)
        .map(|i| {
            let (c, r) = (i % w, i / w);
            match (c % 40, r % 40) {
                (0, _) | (_, 0) if (c / 7 + r / 11) % 5 != 0 => CellState::Occupied,
                _ if c > 540 => CellState::Unknown,
                _ => CellState::Free,
            }
        })
        .collect();
    let mut edges_m = Vec::new();
    let mut marks = Vec::new();
    'lattice: for j in 0..20 {
        for i in 0..30 {
            let (x, y) = (0.5 + i as f64, 0.5 + j as f64);
            marks.push(Mark {
                position_m: [x, y],
                kind: MarkKind::ALL[(i + j) % MarkKind::ALL.len()],
            });
            edges_m.push(vec![[x, y], [x + 0.4, y + 0.1], [x + 1.0, y]]);
            edges_m.push(vec![[x, y], [x + 0.1, y + 0.5], [x, y + 1.0]]);
            if edges_m.len() >= 500 {
                break 'lattice;
            }
        }
    }
    let walls_m = (0..=15)
        .flat_map(|k| {
            let v = 2.0 * k as f64;
            [
                [[v, 0.0], [v, 20.0]],
                [[0.0, v.min(20.0)], [30.0, v.min(20.0)]],
            ]
        })
        .collect();
    MapFigure {
        title: "large floor".into(),
        raster: Some(MapRaster {
            frame: RasterFrame {
                width: w,
                height: h,
                resolution_m: res,
                origin_m: [0.0, 0.0],
            },
            cells,
        }),
        walls_m,
        graph: GraphLayer { edges_m, marks },
        corners: (0..50)
            .map(|k| CornerMark {
                position_m: [0.6 * k as f64, 0.4 * k as f64 % 20.0],
                alpha_rad: 0.1 * k as f64,
                kind: if k % 2 == 0 {
                    CornerKind::Concave
                } else {
                    CornerKind::Convex
                },
            })
            .collect(),
        trajectory_m: (0..2000)
            .map(|k| [k as f64 * 0.014, 10.0 + (k as f64 * 0.01).sin()])
            .collect(),
        world_from_robot: Some(Pose2::new(28.0, 10.0, 0.5)),
        seam_spacing_m: Some(10.0),
        ..MapFigure::default()
    }
}

pub fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("render");
    let figure = large_floor();
    let limits = FigureLimits::default();
    group.bench_with_input(BenchmarkId::new("map_png", "600x400"), &figure, |b, f| {
        b.iter(|| f.to_png(&limits))
    });
    group.bench_with_input(BenchmarkId::new("map_svg", "600x400"), &figure, |b, f| {
        b.iter(|| f.to_svg(&limits))
    });
    let mut animation = BuildAnimation::new(1);
    for _ in 0..10 {
        animation.push(figure.clone());
    }
    group.sample_size(10);
    group.bench_with_input(
        BenchmarkId::new("build_gif", "10_frames"),
        &animation,
        |b, a| b.iter(|| a.to_gif()),
    );
    group.finish();
}
