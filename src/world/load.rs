//! Reading a world file and validating its spec into a [`World`].

use std::path::{Path, PathBuf};

use super::movable::loop_length_m;
use super::polygon::{first_self_intersection, signed_area2};
use super::solid::{wall, MAX_WALL_TURN_DEG};
use super::spec::{MotionSpec, ShapeSpec};
use crate::out_of_range::{Located, OutOfRange};
use crate::ron_file::RonFile;

use super::{Motion, Movable, Solid, SolidKind, World, WorldError, WorldSpec, MAX_COORDINATE_M};

impl World {
    /// Reads and validates a RON world file.
    pub fn load(path: &Path) -> Result<World, WorldError> {
        let file = RonFile::read(path)?;
        let spec: WorldSpec = file.parse(&ron::Options::default())?;
        World::from_spec(&spec, path).map_err(|e| e.located(&file))
    }

    /// Validates a spec; `path` names the file in errors.
    pub fn from_spec(spec: &WorldSpec, path: &Path) -> Result<World, WorldError> {
        let v = Validator { path };
        let mut solids = Vec::new();
        for (i, w) in spec.walls.iter().enumerate() {
            let field = format!("walls[{i}]");
            let points = v.points(&format!("{field}.points"), &w.points, 2)?;
            let thickness = v.size(&format!("{field}.thickness"), w.thickness)?;
            if let Some(k) = (0..points.len() - 1).find(|&k| points[k] == points[k + 1]) {
                return Err(WorldError::BadWallSegment {
                    path: path.to_owned(),
                    field,
                    segment: k,
                    max_turn_deg: MAX_WALL_TURN_DEG,
                });
            }
            let closed = w.closed && points.len() >= 3;
            let solid = wall(w.name.clone(), &points, thickness, closed).map_err(|segment| {
                WorldError::BadWallSegment {
                    path: path.to_owned(),
                    field: field.clone(),
                    segment,
                    max_turn_deg: MAX_WALL_TURN_DEG,
                }
            })?;
            solids.push(solid);
        }
        for (i, b) in spec.boxes.iter().enumerate() {
            let field = format!("boxes[{i}]");
            solids.push(v.rectangle(
                &field,
                &b.name,
                SolidKind::Box,
                b.center,
                b.size,
                b.angle_deg,
            )?);
        }
        for (i, p) in spec.polygons.iter().enumerate() {
            let field = format!("polygons[{i}]");
            solids.push(v.polygon(&field, &p.name, &p.points)?);
        }
        for (i, c) in spec.circles.iter().enumerate() {
            let field = format!("circles[{i}]");
            solids.push(v.circle(&field, &c.name, c.center, c.radius)?);
        }
        let mut movables = Vec::new();
        for (i, m) in spec.movables.iter().enumerate() {
            let field = format!("movables[{i}]");
            let rest = match &m.shape {
                ShapeSpec::Box {
                    center,
                    size,
                    angle_deg,
                } => v.rectangle(
                    &format!("{field}.shape"),
                    &m.name,
                    SolidKind::Box,
                    *center,
                    *size,
                    *angle_deg,
                )?,
                ShapeSpec::Circle { center, radius } => {
                    v.circle(&format!("{field}.shape"), &m.name, *center, *radius)?
                }
                ShapeSpec::Polygon { points } => {
                    v.polygon(&format!("{field}.shape"), &m.name, points)?
                }
            };
            let motion = v.motion(&format!("{field}.motion"), &m.motion)?;
            movables.push(Movable {
                name: m.name.clone(),
                rest,
                motion,
            });
        }
        Ok(World::new(path.to_owned(), solids, movables))
    }
}

struct Validator<'a> {
    path: &'a Path,
}

impl Validator<'_> {
    fn path(&self) -> PathBuf {
        self.path.to_owned()
    }

    fn out_of_range(&self, field: &str, value: f64, expected: String) -> WorldError {
        WorldError::OutOfRange {
            at: Located {
                path: self.path(),
                line: None,
            },
            error: Box::new(OutOfRange::new(field, value, expected)),
        }
    }

    fn number(&self, field: &str, value: f64) -> Result<f64, WorldError> {
        if value.is_finite() && value.abs() <= MAX_COORDINATE_M {
            return Ok(value);
        }
        let m = MAX_COORDINATE_M;
        Err(self.out_of_range(field, value, format!("a finite number in [-{m}, {m}]")))
    }

    fn size(&self, field: &str, value: f64) -> Result<f64, WorldError> {
        if value.is_finite() && value > 0.0 && value <= MAX_COORDINATE_M {
            return Ok(value);
        }
        let m = MAX_COORDINATE_M;
        Err(self.out_of_range(field, value, format!("a size in (0, {m}]")))
    }

    fn point(&self, field: &str, p: (f64, f64)) -> Result<[f64; 2], WorldError> {
        Ok([
            self.number(&format!("{field}.0"), p.0)?,
            self.number(&format!("{field}.1"), p.1)?,
        ])
    }

    fn points(
        &self,
        field: &str,
        points: &[(f64, f64)],
        min: usize,
    ) -> Result<Vec<[f64; 2]>, WorldError> {
        if points.len() < min {
            return Err(WorldError::TooFewPoints {
                path: self.path(),
                field: field.to_owned(),
                found: points.len(),
                min,
            });
        }
        points
            .iter()
            .enumerate()
            .map(|(k, &p)| self.point(&format!("{field}[{k}]"), p))
            .collect()
    }

    fn rectangle(
        &self,
        field: &str,
        name: &str,
        kind: SolidKind,
        center: (f64, f64),
        size: (f64, f64),
        angle_deg: f64,
    ) -> Result<Solid, WorldError> {
        let center = self.point(&format!("{field}.center"), center)?;
        let size = [
            self.size(&format!("{field}.size.0"), size.0)?,
            self.size(&format!("{field}.size.1"), size.1)?,
        ];
        let angle_deg = self.number(&format!("{field}.angle_deg"), angle_deg)?;
        Ok(Solid::rectangle(
            name.to_owned(),
            kind,
            center,
            size,
            angle_deg.to_radians(),
        ))
    }

    fn polygon(&self, field: &str, name: &str, points: &[(f64, f64)]) -> Result<Solid, WorldError> {
        let ring = self.points(&format!("{field}.points"), points, 3)?;
        if let Some((first, second)) = first_self_intersection(&ring) {
            return Err(WorldError::SelfIntersecting {
                path: self.path(),
                field: format!("{field}.points"),
                first,
                second,
            });
        }
        if signed_area2(&ring).abs() <= 1e-12 {
            return Err(WorldError::Degenerate {
                path: self.path(),
                field: format!("{field}.points"),
            });
        }
        Ok(Solid::polygon(name.to_owned(), SolidKind::Polygon, ring))
    }

    fn circle(
        &self,
        field: &str,
        name: &str,
        center: (f64, f64),
        radius: f64,
    ) -> Result<Solid, WorldError> {
        let center = self.point(&format!("{field}.center"), center)?;
        let radius = self.size(&format!("{field}.radius"), radius)?;
        Ok(Solid::circle(name.to_owned(), center, radius))
    }

    fn motion(&self, field: &str, spec: &MotionSpec) -> Result<Motion, WorldError> {
        Ok(match spec {
            MotionSpec::Slide {
                offset,
                start_s,
                duration_s,
            } => Motion::Slide {
                offset_m: self.point(&format!("{field}.offset"), *offset)?,
                start_s: self.number(&format!("{field}.start_s"), *start_s)?,
                duration_s: self.size(&format!("{field}.duration_s"), *duration_s)?,
            },
            MotionSpec::Swing {
                hinge,
                angle_deg,
                start_s,
                duration_s,
            } => Motion::Swing {
                hinge_m: self.point(&format!("{field}.hinge"), *hinge)?,
                angle_rad: self
                    .number(&format!("{field}.angle_deg"), *angle_deg)?
                    .to_radians(),
                start_s: self.number(&format!("{field}.start_s"), *start_s)?,
                duration_s: self.size(&format!("{field}.duration_s"), *duration_s)?,
            },
            MotionSpec::Loop { path, speed_m_s } => {
                let path_m = self.points(&format!("{field}.path"), path, 2)?;
                if loop_length_m(&path_m) <= 0.0 {
                    return Err(WorldError::Degenerate {
                        path: self.path(),
                        field: format!("{field}.path"),
                    });
                }
                Motion::Loop {
                    path_m,
                    speed_m_s: self.number(&format!("{field}.speed_m_s"), *speed_m_s)?,
                }
            }
        })
    }
}
