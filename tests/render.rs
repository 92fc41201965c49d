//! Figures, animation, plots and the MCAP recording: decoded back with the png, gif, roxmltree
//! and mcap crates, and checked pixel by pixel where the palette makes that exact.

use std::collections::BTreeMap;
use std::io::Cursor;

use thinmap::features::CornerKind;
use thinmap::frame::LaserScan;
use thinmap::geom::{CellState, Pose2, RasterFrame};
use thinmap::record::mcap_out::{RunRecorder, TOPICS};
use thinmap::render::{
    colour, indent_study_plot, timing_plot, BuildAnimation, CornerMark, FigureLimits, GraphLayer,
    IndentSample, MapFigure, MapRaster, Mark, MarkKind, Overlay,
};
use thinmap::thinning::BitGrid;
use thinmap::topology::graph_of_free_space;

const RESOLUTION_M: f64 = 0.05;

/// A 6 m × 4 m room with two pillars, walls one cell thick, unknown beyond x = 5 m; the graph is
/// the skeleton of its free space.
fn room_figure() -> MapFigure {
    let (w, h) = (120, 80);
    let frame = RasterFrame {
        width: w,
        height: h,
        resolution_m: RESOLUTION_M,
        origin_m: [0.0, 0.0],
    };
    let wall = |c: usize, r: usize| c == 0 || r == 0 || c == w - 1 || r == h - 1;
    let pillar = |c: usize, r: usize| {
        (50..60).contains(&c) && (35..45).contains(&r)
            || (20..26).contains(&c) && (20..60).contains(&r)
    };
    let occupied = BitGrid::from_fn(w, h, |c, r| wall(c, r) || pillar(c, r));
    let free = BitGrid::from_fn(w, h, |c, r| !wall(c, r) && !pillar(c, r) && c < 100);
    let raster = MapRaster::from_bitgrids(frame, &free, &occupied);
    let graph = graph_of_free_space(&free, &occupied, &frame).graph;
    // True walls along the centres of the wall cells.
    let (x1, y1) = (
        (w as f64 - 0.5) * RESOLUTION_M,
        (h as f64 - 0.5) * RESOLUTION_M,
    );
    let (x0, y0) = (0.5 * RESOLUTION_M, 0.5 * RESOLUTION_M);
    MapFigure {
        title: "room".into(),
        raster: Some(raster),
        walls_m: vec![
            [[x0, y0], [x1, y0]],
            [[x1, y0], [x1, y1]],
            [[x1, y1], [x0, y1]],
            [[x0, y1], [x0, y0]],
        ],
        graph: GraphLayer::from_graph(&graph),
        corners: vec![CornerMark {
            position_m: [0.1, 0.1],
            alpha_rad: std::f64::consts::FRAC_PI_4,
            kind: CornerKind::Concave,
        }],
        trajectory_m: vec![[1.0, 3.7], [2.0, 3.6], [3.0, 3.7]],
        world_from_robot: Some(Pose2::new(3.0, 3.7, 0.3)),
        seam_spacing_m: Some(2.5),
        ..MapFigure::default()
    }
}

pub(crate) fn decode_png(bytes: &[u8]) -> (usize, usize, Vec<u8>) {
    let decoder = png::Decoder::new(Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("PNG header");
    let mut pixels = vec![0; reader.output_buffer_size().expect("buffer size")];
    let info = reader.next_frame(&mut pixels).expect("PNG data");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    (info.width as usize, info.height as usize, pixels)
}

pub(crate) fn pixel_at(image: &(usize, usize, Vec<u8>), p: [f64; 2]) -> colour::Rgb {
    let (x, y) = (p[0] as usize, p[1] as usize);
    let i = 3 * (y * image.0 + x);
    colour::Rgb(image.2[i], image.2[i + 1], image.2[i + 2])
}

#[test]
fn map_png_shows_walls_skeleton_and_cells_in_their_colours() {
    let figure = room_figure();
    let limits = FigureLimits::default();
    let image = decode_png(&figure.to_png(&limits).unwrap());
    assert!(
        image.0 >= 200 && image.1 >= 200,
        "{} × {}",
        image.0,
        image.1
    );
    let view = figure.view(&limits);
    assert!(image.0 as f64 >= view.map_px()[0] && image.0 <= 1600 + 100);
    // Midway along the bottom wall, away from the seams and the reference grid's dashes.
    assert_eq!(pixel_at(&image, view.to_px([1.7, 0.025])), colour::WALL);
    // Midway along the longest edge's longest segment.
    let segment = figure
        .graph
        .edges_m
        .iter()
        .flat_map(|e| e.windows(2))
        .max_by(|a, b| length(a).total_cmp(&length(b)))
        .expect("the room has edges");
    let mid = [
        (segment[0][0] + segment[1][0]) / 2.0,
        (segment[0][1] + segment[1][1]) / 2.0,
    ];
    assert_eq!(pixel_at(&image, view.to_px(mid)), colour::EDGE);
    // Unknown beyond x = 5 m, occupied in the pillar, free in the open.
    assert_eq!(pixel_at(&image, view.to_px([5.43, 2.37])), colour::UNKNOWN);
    assert_eq!(pixel_at(&image, view.to_px([2.73, 1.97])), colour::OCCUPIED);
    assert_eq!(pixel_at(&image, view.to_px([0.63, 3.37])), colour::FREE);
}

fn length(s: &[[f64; 2]]) -> f64 {
    (s[1][0] - s[0][0]).hypot(s[1][1] - s[0][1])
}

#[test]
fn re_kinded_marks_and_overlays_are_drawn_in_their_own_colours() {
    let mut figure = room_figure();
    figure.graph.marks.push(Mark {
        position_m: [4.5, 3.5],
        kind: MarkKind::FrontierEnd,
    });
    figure.overlay = Some(Overlay {
        name: "gvg".into(),
        graph: GraphLayer {
            edges_m: vec![vec![[0.6, 3.3], [1.4, 3.3]]],
            marks: Vec::new(),
        },
    });
    let limits = FigureLimits::default();
    let image = decode_png(&figure.to_png(&limits).unwrap());
    let view = figure.view(&limits);
    assert_eq!(
        pixel_at(&image, view.to_px([4.5, 3.5])),
        colour::FRONTIER_END
    );
    assert_eq!(pixel_at(&image, view.to_px([1.1, 3.3])), colour::OVERLAY);
}

#[test]
fn a_tiny_map_is_still_at_least_200_px_a_side_and_a_huge_one_is_capped() {
    let tiny = MapFigure {
        raster: Some(MapRaster {
            frame: RasterFrame {
                width: 3,
                height: 2,
                resolution_m: 0.05,
                origin_m: [0.0, 0.0],
            },
            cells: vec![CellState::Free; 6],
        }),
        ..MapFigure::default()
    };
    let (w, h, _) = decode_png(&tiny.to_png(&FigureLimits::default()).unwrap());
    assert!(w >= 200 && h >= 200);
    let huge = MapFigure {
        walls_m: vec![[[0.0, 0.0], [500.0, 300.0]]],
        ..MapFigure::default()
    };
    let limits = FigureLimits::default();
    assert!(huge.view(&limits).map_px()[0] <= limits.max_side_px as f64);
}

#[test]
fn map_svg_is_well_formed_and_has_every_element() {
    let figure = room_figure();
    let svg = figure.to_svg(&FigureLimits::default()).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let count = |name: &str| doc.descendants().filter(|n| n.has_tag_name(name)).count();
    assert_eq!(count("image"), 1, "the raster");
    assert!(count("polyline") >= figure.graph.edges_m.len() + figure.walls_m.len());
    assert!(count("circle") >= 2, "the robot and the corner");
    let labels: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .collect();
    for expected in [
        "edge",
        "true wall",
        "window seam",
        "1 m grid",
        "robot",
        "junction",
    ] {
        assert!(
            labels.contains(&expected),
            "legend lacks {expected}: {labels:?}"
        );
    }
    assert!(labels.iter().any(|l| l.ends_with(" m")), "scale bar label");
}

pub(crate) fn count_gif_frames(bytes: &[u8]) -> (u16, u16, usize) {
    let mut decoder = gif::DecodeOptions::new()
        .read_info(Cursor::new(bytes))
        .expect("GIF header");
    let (w, h) = (decoder.width(), decoder.height());
    let mut frames = 0;
    while let Some(frame) = decoder.read_next_frame().expect("GIF frame") {
        assert_eq!((frame.width, frame.height), (w, h));
        frames += 1;
    }
    (w, h, frames)
}

#[test]
fn animation_has_a_frame_every_k_scans_and_is_bounded() {
    let full = room_figure();
    let mut animation = BuildAnimation::new(10);
    for scan in 0..45 {
        animation.offer(scan, || {
            let mut figure = full.clone();
            figure.trajectory_m.truncate(1 + scan / 20);
            figure
        });
    }
    assert_eq!(animation.frame_count(), 5);
    let bytes = animation.to_gif().unwrap();
    let (w, h, frames) = count_gif_frames(&bytes);
    assert_eq!(frames, 5);
    assert!(w >= 200 && h >= 200 && w <= 800);
    animation.max_frames = 3;
    assert_eq!(count_gif_frames(&animation.to_gif().unwrap()).2, 3);
    assert_eq!(
        count_gif_frames(&BuildAnimation::new(3).to_gif().unwrap()).2,
        1
    );
}

#[test]
fn plots_render_to_png_and_well_formed_svg() {
    let grid: Vec<f64> = (0..50).map(|i| 1.0 + (i as f64 * 0.3).sin()).collect();
    let thinning: Vec<f64> = (0..50).map(|i| 0.5 + i as f64 * 0.01).collect();
    let timing = timing_plot(&[("grid", &grid), ("thinning", &thinning)]);
    let samples: Vec<IndentSample> = (1..6)
        .flat_map(|depth| {
            ["thinning", "gvg"].map(|graph| IndentSample {
                depth_cells: depth as f64,
                width_cells: 4.0,
                graph: graph.into(),
                grew_meet_point: graph == "gvg" || depth >= 3,
            })
        })
        .collect();
    let indents = indent_study_plot(&samples);
    assert_eq!(indents.series.len(), 3, "gvg never lacks a meet point here");
    for plot in [timing, indents] {
        let (w, h, _) = decode_png(&plot.to_png().unwrap());
        assert_eq!((w, h), (plot.width_px, plot.height_px));
        let svg = plot.to_svg().unwrap();
        let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
        let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
        assert!(texts.contains(&plot.x_label.as_str()) && texts.contains(&plot.y_label.as_str()));
        for series in &plot.series {
            assert!(
                texts.contains(&series.label.as_str()),
                "legend lacks {}",
                series.label
            );
        }
    }
}

fn record_run() -> Vec<u8> {
    let figure = room_figure();
    let raster = figure.raster.clone().expect("room raster");
    let scan = LaserScan {
        start_angle_rad: -std::f64::consts::FRAC_PI_2,
        angle_step_rad: std::f64::consts::PI / 180.0,
        max_range_m: 8.0,
        ranges_m: (0..181)
            .map(|i| if i % 7 == 0 { f64::INFINITY } else { 2.0 })
            .collect(),
        robot_from_laser: Pose2::new(0.1, 0.0, 0.0),
    };
    let mut recorder = RunRecorder::new(Cursor::new(Vec::new())).unwrap();
    for i in 0..20 {
        let t = 1.5 + i as f64 * 0.2;
        let pose = Pose2::new(1.0 + i as f64 * 0.1, 1.0, 0.1 * i as f64);
        recorder.tf(t, "world", "robot", &pose).unwrap();
        recorder.tf(t, "world", "robot_true", &pose).unwrap();
        recorder
            .scan(t, "robot", &scan.robot_from_laser, &scan)
            .unwrap();
        if i % 5 == 0 {
            recorder.map(t, &raster).unwrap();
        }
        if i % 10 == 0 {
            recorder
                .topology(t, &figure.graph, &figure.corners)
                .unwrap();
        }
    }
    recorder.finish().unwrap().into_inner()
}

#[test]
fn mcap_round_trip_has_the_four_topics_with_foxglove_schemas() {
    let bytes = record_run();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        let channel = &message.channel;
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        let expected = TOPICS
            .iter()
            .find(|(t, _)| *t == channel.topic)
            .expect("known topic");
        assert_eq!(schema.name, expected.1);
        assert_eq!(schema.encoding, "jsonschema");
        assert_eq!(channel.message_encoding, "json");
        let schema_json: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
        assert_eq!(schema_json["title"], expected.1);
        let body: serde_json::Value = serde_json::from_slice(&message.data).unwrap();
        match channel.topic.as_str() {
            "/scan" => assert_eq!(body["ranges"].as_array().unwrap().len(), 181),
            "/map" => {
                let data = base64::Engine::decode(
                    &base64::engine::general_purpose::STANDARD,
                    body["data"].as_str().unwrap(),
                )
                .unwrap();
                assert_eq!(body["column_count"], 120);
                assert_eq!(data.len(), 120 * 80 * 5);
                assert_eq!(body["row_stride"], 600);
            }
            "/topology" => assert!(!body["entities"][0]["lines"].as_array().unwrap().is_empty()),
            _ => assert_eq!(body["parent_frame_id"], "world"),
        }
        if channel.topic != "/topology" {
            let stamp = &body["timestamp"];
            let sec = stamp["sec"].as_u64().unwrap();
            assert_eq!(
                sec * 1_000_000_000 + stamp["nsec"].as_u64().unwrap(),
                message.log_time
            );
        }
        *counts.entry(channel.topic.clone()).or_default() += 1;
    }
    let expected: BTreeMap<String, usize> =
        [("/map", 4), ("/scan", 20), ("/tf", 40), ("/topology", 2)]
            .map(|(t, n)| (t.to_string(), n))
            .into();
    assert_eq!(counts, expected);
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    assert_eq!(summary.stats.expect("statistics").message_count, 66);
    assert_eq!(record_run(), bytes, "the same inputs give the same bytes");
}

#[test]
fn mcap_rejects_negative_times() {
    let mut recorder = RunRecorder::new(Cursor::new(Vec::new())).unwrap();
    let err = recorder
        .tf(-1.0, "world", "robot", &Pose2::IDENTITY)
        .unwrap_err();
    assert!(err.to_string().contains("/tf"), "{err}");
}

/// A map of `cells` × 10 cells of 10 cm, free, with one junction mark in its middle.
fn strip_figure(cells: usize) -> MapFigure {
    MapFigure {
        raster: Some(MapRaster {
            frame: RasterFrame {
                width: cells,
                height: 10,
                resolution_m: 0.1,
                origin_m: [0.0, 0.0],
            },
            cells: vec![CellState::Free; cells * 10],
        }),
        graph: GraphLayer {
            edges_m: Vec::new(),
            marks: vec![Mark {
                position_m: [cells as f64 * 0.05, 0.5],
                kind: MarkKind::Junction,
            }],
        },
        ..MapFigure::default()
    }
}

/// The junction disc's radius in the figure's scene (px).
fn junction_radius_px(figure: &MapFigure, limits: &FigureLimits) -> f64 {
    let junction = colour::JUNCTION;
    (figure.scene(limits).items.iter())
        .find_map(|item| match item {
            thinmap::render::Item::Circle {
                radius_px, fill, ..
            } if *fill == Some(junction) => Some(*radius_px),
            _ => None,
        })
        .expect("the junction is drawn")
}

#[test]
fn a_cell_stays_visible_on_maps_up_to_400_m_and_marks_shrink_with_the_scale() {
    let limits = FigureLimits::default();
    let px_per_cell =
        |figure: &MapFigure, limits: &FigureLimits| figure.view(limits).px_per_m * 0.1;
    // 400 m: a pixel a cell, past the 1600 px the fit alone would give.
    let building = strip_figure(4000);
    assert!(px_per_cell(&building, &limits) >= 1.0 - 1e-9);
    // 800 m: the longer side held to 4000 px.
    let campus = strip_figure(8000);
    assert!((campus.view(&limits).map_px()[0] - 4000.0).abs() <= 1.0);
    // A 60 m building at a pixel or two a cell: its junctions one cell in radius, not 4.5 px.
    let floor = strip_figure(600);
    let scale = px_per_cell(&floor, &limits);
    assert!((junction_radius_px(&floor, &limits) - scale.max(1.5)).abs() < 1e-9);
    // A small room: the mark at its largest.
    assert_eq!(junction_radius_px(&strip_figure(50), &limits), 4.5);
    // --px-per-cell sets the scale, within 16,384 px a side.
    let asked = FigureLimits {
        px_per_cell: Some(3.0),
        ..limits
    };
    assert!((px_per_cell(&building, &asked) - 3.0).abs() < 1e-9);
    let too_many = FigureLimits {
        px_per_cell: Some(100.0),
        ..limits
    };
    assert!(building.view(&too_many).map_px()[0] <= 16_384.0);
}
