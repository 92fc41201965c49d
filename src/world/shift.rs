//! Moving a whole world: `thinmap run --shift` lands the same building on other window seams.

use super::{Motion, Movable, Part, Segment, Solid, World};

fn moved(p: [f64; 2], offset_m: [f64; 2]) -> [f64; 2] {
    [p[0] + offset_m[0], p[1] + offset_m[1]]
}

impl Solid {
    /// The same solid moved by `offset_m`.
    pub fn translated(&self, offset_m: [f64; 2]) -> Solid {
        let ring = |r: &[[f64; 2]]| r.iter().map(|&p| moved(p, offset_m)).collect();
        Solid {
            name: self.name.clone(),
            kind: self.kind,
            parts: self
                .parts
                .iter()
                .map(|part| match part {
                    Part::Convex(r) => Part::Convex(ring(r)),
                    Part::Concave(r) => Part::Concave(ring(r)),
                    Part::Circle { center_m, radius_m } => Part::Circle {
                        center_m: moved(*center_m, offset_m),
                        radius_m: *radius_m,
                    },
                })
                .collect(),
            boundary: self
                .boundary
                .iter()
                .map(|s| Segment {
                    a: moved(s.a, offset_m),
                    b: moved(s.b, offset_m),
                })
                .collect(),
            aabb: [
                self.aabb[0] + offset_m[0],
                self.aabb[1] + offset_m[1],
                self.aabb[2] + offset_m[0],
                self.aabb[3] + offset_m[1],
            ],
        }
    }
}

impl World {
    /// The same world moved by `offset_m`: solids, movables and their scripts alike; the truth
    /// (outline, corners) is derived again from the moved solids.
    pub fn translated(&self, offset_m: [f64; 2]) -> World {
        let solids = self.solids.iter().map(|s| s.translated(offset_m)).collect();
        let movables = self
            .movables
            .iter()
            .map(|m| Movable {
                name: m.name.clone(),
                rest: m.rest.translated(offset_m),
                motion: match &m.motion {
                    Motion::Slide { .. } => m.motion.clone(),
                    Motion::Swing {
                        hinge_m,
                        angle_rad,
                        start_s,
                        duration_s,
                    } => Motion::Swing {
                        hinge_m: moved(*hinge_m, offset_m),
                        angle_rad: *angle_rad,
                        start_s: *start_s,
                        duration_s: *duration_s,
                    },
                    Motion::Loop { path_m, speed_m_s } => Motion::Loop {
                        path_m: path_m.iter().map(|&p| moved(p, offset_m)).collect(),
                        speed_m_s: *speed_m_s,
                    },
                },
            })
            .collect();
        World::new(self.source.clone(), solids, movables)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    #[test]
    fn truth_moves_with_the_world() {
        let spec: crate::world::WorldSpec = ron::from_str(
            "(boxes: [(center: (1.0, 2.0), size: (2.0, 1.0), angle_deg: 30.0)], \
             circles: [(center: (-3.0, 0.5), radius: 0.4)])",
        )
        .expect("test world parses");
        let world = World::from_spec(&spec, &PathBuf::from("t.ron")).expect("valid test world");
        let offset = [3.37, -7.91];
        let shifted = world.translated(offset);
        assert_eq!(world.wall_segments().len(), shifted.wall_segments().len());
        for (a, b) in world.wall_segments().iter().zip(shifted.wall_segments()) {
            let d = moved(a.a, offset);
            assert!((d[0] - b.a[0]).abs() < 1e-9 && (d[1] - b.a[1]).abs() < 1e-9);
        }
        assert!(shifted.is_inside_solid(moved([1.0, 2.0], offset)));
        assert!(!shifted.is_inside_solid([1.0, 2.0]));
    }
}
