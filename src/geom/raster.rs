use serde::{Deserialize, Serialize};

/// What a grid cell is, for thinning and drawing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CellState {
    Free,
    Occupied,
    Unknown,
}

/// Where a raster of `width × height` square cells lies in the world.
///
/// Rasters are stored in image order: row 0 is the top row (largest y), columns run with +x.
/// `origin_m` is the world position of the lower-left corner of the lower-left cell
/// (`col 0, row height − 1`), which is the map_server convention.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RasterFrame {
    pub width: usize,
    pub height: usize,
    pub resolution_m: f64,
    pub origin_m: [f64; 2],
}

impl RasterFrame {
    /// World position of the centre of cell (`col`, `row`).
    pub fn cell_center_in_world(&self, col: usize, row: usize) -> [f64; 2] {
        [
            self.origin_m[0] + (col as f64 + 0.5) * self.resolution_m,
            self.origin_m[1] + ((self.height - 1 - row) as f64 + 0.5) * self.resolution_m,
        ]
    }

    /// The cell that contains a world point, if it lies inside the raster.
    pub fn cell_of_world(&self, point_in_world: [f64; 2]) -> Option<(usize, usize)> {
        let fx = (point_in_world[0] - self.origin_m[0]) / self.resolution_m;
        let fy = (point_in_world[1] - self.origin_m[1]) / self.resolution_m;
        if !(fx >= 0.0 && fy >= 0.0) {
            return None;
        }
        let (col, row_from_bottom) = (fx.floor() as usize, fy.floor() as usize);
        (col < self.width && row_from_bottom < self.height)
            .then(|| (col, self.height - 1 - row_from_bottom))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_zero_is_the_top() {
        let f = RasterFrame {
            width: 4,
            height: 3,
            resolution_m: 0.5,
            origin_m: [-1.0, 2.0],
        };
        assert_eq!(f.cell_center_in_world(0, 2), [-0.75, 2.25]);
        assert_eq!(f.cell_center_in_world(3, 0), [0.75, 3.25]);
        assert_eq!(f.cell_of_world([0.75, 3.25]), Some((3, 0)));
        assert_eq!(f.cell_of_world([-1.01, 2.0]), None);
        assert_eq!(f.cell_of_world([1.0, 2.0]), None);
    }
}
