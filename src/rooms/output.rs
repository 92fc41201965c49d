//! A segmentation's files: rooms.png (16-bit labels), rooms.json, rooms_overlay.png.

use serde::Serialize;

use super::doors::distance;
use super::segment::door_sides;
use super::Rooms;
use crate::geom::round_m;
use crate::grid::CellRay;
use crate::io::graph_json::{EdgeJson, GraphJson, NodeJson, NodeJsonKind};

/// rooms.json.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RoomsJson {
    pub rooms: Vec<RoomJson>,
    pub doors: Vec<DoorJson>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RoomJson {
    /// Its label in rooms.png.
    pub id: u32,
    pub area_m2: f64,
    pub centroid: [f64; 2],
    /// Lower-left and upper-right corners (m).
    pub bbox: [[f64; 2]; 2],
    /// Indices into `doors`.
    pub doors: Vec<usize>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DoorJson {
    pub ends: [[f64; 2]; 2],
    pub width_m: f64,
    /// The two rooms it joins (0 where a side has none).
    pub rooms: [u32; 2],
}

impl RoomsJson {
    pub fn of(rooms: &Rooms) -> Self {
        let f = &rooms.frame;
        let mut sums = vec![
            (
                0usize,
                [0.0f64; 2],
                [[f64::INFINITY; 2], [f64::NEG_INFINITY; 2]]
            );
            rooms.count + 1
        ];
        for (i, &l) in rooms.labels.iter().enumerate().filter(|(_, l)| **l != 0) {
            let p = f.cell_center_in_world(i % f.width, i / f.width);
            let s = &mut sums[l as usize];
            s.0 += 1;
            s.1 = [s.1[0] + p[0], s.1[1] + p[1]];
            let half = f.resolution_m / 2.0;
            s.2[0] = [s.2[0][0].min(p[0] - half), s.2[0][1].min(p[1] - half)];
            s.2[1] = [s.2[1][0].max(p[0] + half), s.2[1][1].max(p[1] + half)];
        }
        let doors: Vec<DoorJson> = rooms
            .doors
            .iter()
            .map(|d| DoorJson {
                ends: d.ends_m.map(|p| p.map(round_m)),
                width_m: round_m(d.width_m),
                rooms: door_sides(&rooms.labels, &rooms.frame, d),
            })
            .collect();
        let room_list = (1..=rooms.count)
            .map(|l| {
                let (n, sum, bbox) = sums[l];
                RoomJson {
                    id: l as u32,
                    area_m2: round_m(n as f64 * f.resolution_m * f.resolution_m),
                    centroid: sum.map(|s| round_m(s / n.max(1) as f64)),
                    bbox: bbox.map(|p| p.map(round_m)),
                    doors: (doors.iter().enumerate())
                        .filter(|(_, d)| d.rooms.contains(&(l as u32)))
                        .map(|(k, _)| k)
                        .collect(),
                }
            })
            .collect();
        Self {
            rooms: room_list,
            doors,
        }
    }
}

impl RoomsJson {
    /// Adds the room graph to a graph file: a node a room (at its centroid) and a door (at its
    /// middle), an edge from each door to each room beside it; ids go on above the file's.
    pub fn add_to(&self, graph: &mut GraphJson) {
        let node_base = graph.nodes.iter().map(|n| n.id + 1).max().unwrap_or(0);
        let mut edge_id = graph.edges.iter().map(|e| e.id + 1).max().unwrap_or(0);
        let room_node = |room: u32| node_base + room - 1;
        for room in &self.rooms {
            graph.nodes.push(NodeJson {
                id: room_node(room.id),
                kind: NodeJsonKind::Room,
                x: room.centroid[0],
                y: room.centroid[1],
                clearance_m: None,
                corner: None,
            });
        }
        let door_base = node_base + self.rooms.len() as u32;
        for (k, door) in self.doors.iter().enumerate() {
            let id = door_base + k as u32;
            let at = [
                round_m((door.ends[0][0] + door.ends[1][0]) / 2.0),
                round_m((door.ends[0][1] + door.ends[1][1]) / 2.0),
            ];
            graph.nodes.push(NodeJson {
                id,
                kind: NodeJsonKind::Door,
                x: at[0],
                y: at[1],
                clearance_m: Some(round_m(door.width_m / 2.0)),
                corner: None,
            });
            for &room in door.rooms.iter().filter(|&&r| r != 0) {
                let centroid = self.rooms[room as usize - 1].centroid;
                graph.edges.push(EdgeJson {
                    id: edge_id,
                    from: room_node(room),
                    to: id,
                    length_m: round_m(distance(centroid, at)),
                    min_clearance_m: None,
                    mean_clearance_m: None,
                    polyline: vec![centroid, at],
                });
                edge_id += 1;
            }
        }
    }
}

/// rooms.png: 16-bit grey, the label of each pixel (0: no room; labels past 65,535 saturate).
pub fn label_png(rooms: &Rooms) -> Result<Vec<u8>, png::EncodingError> {
    let f = &rooms.frame;
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, f.width as u32, f.height as u32);
    encoder.set_color(png::ColorType::Grayscale);
    encoder.set_depth(png::BitDepth::Sixteen);
    let mut writer = encoder.write_header()?;
    let data: Vec<u8> = (rooms.labels.iter())
        .flat_map(|&l| (l.min(u32::from(u16::MAX)) as u16).to_be_bytes())
        .collect();
    writer.write_image_data(&data)?;
    writer.finish()?;
    Ok(bytes)
}

/// rooms_overlay.png: each room a colour, walls dark, the rest light grey, doors black.
pub fn overlay_png(
    rooms: &Rooms,
    occupied: &crate::thinning::BitGrid,
) -> Result<Vec<u8>, png::EncodingError> {
    let f = &rooms.frame;
    let mut rgb: Vec<[u8; 3]> = (0..f.width * f.height)
        .map(|i| match rooms.labels[i] {
            0 if occupied.get(i % f.width, i / f.width) => [40, 40, 40],
            0 => [210, 210, 210],
            l => colour(l),
        })
        .collect();
    for door in &rooms.doors {
        let in_cells = |p: [f64; 2]| {
            [
                (p[0] - f.origin_m[0]) / f.resolution_m,
                (p[1] - f.origin_m[1]) / f.resolution_m,
            ]
        };
        for cell in CellRay::new(in_cells(door.ends_m[0]), in_cells(door.ends_m[1])) {
            if cell.x >= 0
                && cell.y >= 0
                && (cell.x as usize) < f.width
                && (cell.y as usize) < f.height
            {
                rgb[(f.height - 1 - cell.y as usize) * f.width + cell.x as usize] = [0, 0, 0];
            }
        }
    }
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, f.width as u32, f.height as u32);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&rgb.concat())?;
    writer.finish()?;
    Ok(bytes)
}

/// A light colour per label, spread round the hue circle by the golden angle.
fn colour(label: u32) -> [u8; 3] {
    let hue = (label as f64 * 137.508) % 360.0;
    let (c, x) = (0.55, 0.55 * (1.0 - ((hue / 60.0) % 2.0 - 1.0).abs()));
    let (r, g, b) = match (hue / 60.0) as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    [r, g, b].map(|v| ((v + 0.4) * 255.0).min(255.0) as u8)
}
