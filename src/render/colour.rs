//! The palette: every colour a figure or plot uses, as constants, so tests can check pixels and
//! the animation can index frames into one fixed GIF palette without quantizing.

/// An opaque 8-bit sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// `#rrggbb`, as SVG writes it.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }

    /// Components in [0, 1], as Foxglove's colours are.
    pub fn unit(self) -> [f64; 3] {
        [self.0, self.1, self.2].map(|c| f64::from(c) / 255.0)
    }
}

/// The figure's background, outside the map and behind the legend.
pub const BACKGROUND: Rgb = Rgb(255, 255, 255);
/// Free cells: light grey.
pub const FREE: Rgb = Rgb(242, 242, 242);
/// Occupied cells: dark grey.
pub const OCCUPIED: Rgb = Rgb(64, 64, 64);
/// Unknown cells: a mid grey distinct from both.
pub const UNKNOWN: Rgb = Rgb(178, 178, 178);
/// The 1 m reference grid (dashed).
pub const REFERENCE_GRID: Rgb = Rgb(150, 170, 200);
/// Window seams (dashed).
pub const SEAM: Rgb = Rgb(200, 120, 40);
/// True walls where the world is known.
pub const WALL: Rgb = Rgb(0, 0, 0);
/// Topological edges.
pub const EDGE: Rgb = Rgb(31, 119, 180);
/// The overlay (baseline) graph's edges and nodes.
pub const OVERLAY: Rgb = Rgb(227, 119, 194);
/// The robot's trajectory.
pub const TRAJECTORY: Rgb = Rgb(44, 160, 44);
/// The robot's final pose: the circle and its heading.
pub const ROBOT: Rgb = Rgb(148, 103, 189);
/// Corner features and their orientation ticks.
pub const CORNER: Rgb = Rgb(255, 127, 14);
/// Node marks by kind.
pub const JUNCTION: Rgb = Rgb(214, 39, 40);
pub const END: Rgb = Rgb(23, 80, 200);
pub const FRONTIER_END: Rgb = Rgb(23, 190, 207);
pub const FEATURE: Rgb = Rgb(188, 189, 34);
pub const ISOLATED: Rgb = Rgb(127, 127, 127);
pub const RING: Rgb = Rgb(140, 86, 75);
/// Text, axes, outlines of marks.
pub const INK: Rgb = Rgb(20, 20, 20);
/// Plot gridlines.
pub const PLOT_GRID: Rgb = Rgb(225, 225, 225);
/// Plot series colours, in order.
pub const SERIES: [Rgb; 6] = [
    Rgb(31, 119, 180),
    Rgb(214, 39, 40),
    Rgb(44, 160, 44),
    Rgb(255, 127, 14),
    Rgb(148, 103, 189),
    Rgb(140, 86, 75),
];

/// Every colour above, in a fixed order: the animation's GIF palette.
pub const PALETTE: [Rgb; 26] = [
    BACKGROUND,
    FREE,
    OCCUPIED,
    UNKNOWN,
    REFERENCE_GRID,
    SEAM,
    WALL,
    EDGE,
    OVERLAY,
    TRAJECTORY,
    ROBOT,
    CORNER,
    JUNCTION,
    END,
    FRONTIER_END,
    FEATURE,
    ISOLATED,
    RING,
    INK,
    PLOT_GRID,
    SERIES[0],
    SERIES[1],
    SERIES[2],
    SERIES[3],
    SERIES[4],
    SERIES[5],
];
