//! Foxglove's JSON schemas (`jsonschema` encoding) for the four message types the recorder
//! writes, field for field as Foxglove defines them, built from shared parts.

use serde_json::{json, Value};

pub const LASER_SCAN: &str = "foxglove.LaserScan";
pub const GRID: &str = "foxglove.Grid";
pub const SCENE_UPDATE: &str = "foxglove.SceneUpdate";
pub const FRAME_TRANSFORM: &str = "foxglove.FrameTransform";

/// The schema named `name` (one of the constants above) as JSON bytes.
pub fn schema(name: &str) -> Option<Vec<u8>> {
    let value = match name {
        LASER_SCAN => laser_scan(),
        GRID => grid(),
        SCENE_UPDATE => scene_update(),
        FRAME_TRANSFORM => frame_transform(),
        _ => return None,
    };
    serde_json::to_vec(&value).ok()
}

fn object(title: &str, description: &str, properties: Value) -> Value {
    json!({ "title": title, "description": description, "type": "object", "properties": properties })
}

fn number(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

fn unsigned(description: &str) -> Value {
    json!({ "type": "integer", "minimum": 0, "description": description })
}

fn string(description: &str) -> Value {
    json!({ "type": "string", "description": description })
}

fn boolean(description: &str) -> Value {
    json!({ "type": "boolean", "description": description })
}

fn array(items: Value, description: &str) -> Value {
    json!({ "type": "array", "items": items, "description": description })
}

fn time(description: &str) -> Value {
    json!({
        "type": "object", "title": "time", "description": description,
        "properties": {
            "sec": { "type": "integer", "minimum": 0 },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 }
        }
    })
}

fn duration(description: &str) -> Value {
    json!({
        "type": "object", "title": "duration", "description": description,
        "properties": {
            "sec": { "type": "integer" },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 }
        }
    })
}

fn xyz(title: &str, description: &str) -> Value {
    object(
        title,
        description,
        json!({ "x": number("x coordinate length"), "y": number("y coordinate length"),
                "z": number("z coordinate length") }),
    )
}

fn vector3(description: &str) -> Value {
    xyz("foxglove.Vector3", description)
}

fn quaternion(description: &str) -> Value {
    object(
        "foxglove.Quaternion",
        description,
        json!({ "x": number("x value"), "y": number("y value"), "z": number("z value"),
                "w": number("w value") }),
    )
}

fn pose(description: &str) -> Value {
    object(
        "foxglove.Pose",
        description,
        json!({ "position": vector3("Point denoting position in 3D space"),
                "orientation": quaternion("Quaternion denoting orientation in 3D space") }),
    )
}

fn color(description: &str) -> Value {
    object(
        "foxglove.Color",
        description,
        json!({ "r": number("Red value between 0 and 1"), "g": number("Green value between 0 and 1"),
                "b": number("Blue value between 0 and 1"), "a": number("Alpha value between 0 and 1") }),
    )
}

fn point3() -> Value {
    xyz(
        "foxglove.Point3",
        "A point representing a position in 3D space",
    )
}

fn one_of(title: &str, description: &str, cases: &[(&str, u32)]) -> Value {
    let cases: Vec<Value> = cases
        .iter()
        .map(|(title, value)| json!({ "title": title, "const": value }))
        .collect();
    json!({ "title": title, "description": description, "oneOf": cases })
}

fn laser_scan() -> Value {
    object(
        LASER_SCAN,
        "A single scan from a planar laser range-finder",
        json!({
            "timestamp": time("Timestamp of scan"),
            "frame_id": string("Frame of reference"),
            "pose": pose("Origin of scan relative to frame of reference"),
            "start_angle": number("Bearing of first point, in radians"),
            "end_angle": number("Bearing of last point, in radians"),
            "ranges": array(json!({ "type": "number" }), "Distance of detections from origin"),
            "intensities": array(json!({ "type": "number" }), "Intensity of detections"),
        }),
    )
}

fn grid() -> Value {
    let numeric = one_of(
        "foxglove.NumericType",
        "Type of data in the field. Integers are stored using little-endian byte order.",
        &[
            ("UNKNOWN", 0),
            ("UINT8", 1),
            ("INT8", 2),
            ("UINT16", 3),
            ("INT16", 4),
            ("UINT32", 5),
            ("INT32", 6),
            ("FLOAT32", 7),
            ("FLOAT64", 8),
        ],
    );
    let field = object(
        "foxglove.PackedElementField",
        "A field present within each element in a byte array of packed elements.",
        json!({ "name": string("Name of the field"),
                "offset": unsigned("Byte offset from start of data buffer"),
                "type": numeric }),
    );
    let cell_size = object(
        "foxglove.Vector2",
        "Size of single grid cell along x and y axes, relative to `pose`",
        json!({ "x": number("x coordinate length"), "y": number("y coordinate length") }),
    );
    object(
        GRID,
        "A 2D grid of data",
        json!({
            "timestamp": time("Timestamp of grid"),
            "frame_id": string("Frame of reference"),
            "pose": pose("Origin of grid's corner relative to frame of reference"),
            "column_count": unsigned("Number of grid columns"),
            "cell_size": cell_size,
            "row_stride": unsigned("Number of bytes between rows in `data`"),
            "cell_stride": unsigned("Number of bytes between cells within a row in `data`"),
            "fields": array(field, "Fields in `data`"),
            "data": { "type": "string", "contentEncoding": "base64",
                      "description": "Grid cell data, interpreted using `fields`, in row-major (y-major) order" },
        }),
    )
}

fn frame_transform() -> Value {
    object(
        FRAME_TRANSFORM,
        "A transform between two reference frames in 3D space",
        json!({
            "timestamp": time("Timestamp of transform"),
            "parent_frame_id": string("Name of the parent frame"),
            "child_frame_id": string("Name of the child frame"),
            "translation": vector3("Translation component of the transform"),
            "rotation": quaternion("Rotation component of the transform"),
        }),
    )
}

/// A scene update: entities to add or replace and entities to delete.
fn scene_update() -> Value {
    object(
        SCENE_UPDATE,
        "An update to the entities displayed in a 3D scene",
        json!({
            "deletions": array(scene_entity_deletion(), "Scene entities to delete"),
            "entities": array(scene_entity(), "Scene entities to add or replace"),
        }),
    )
}

/// An entity of a scene: its frame, id and lifetime, and its primitives by kind.
fn scene_entity() -> Value {
    object(
        "foxglove.SceneEntity",
        "A visual element in a 3D scene. An entity may be composed of multiple primitives which all share the same frame of reference.",
        json!({
            "timestamp": time("Timestamp of the entity"),
            "frame_id": string("Frame of reference"),
            "id": string("Identifier for the entity"),
            "lifetime": duration("Length of time after which the entity is removed; zero keeps it"),
            "frame_locked": boolean("Whether the entity should keep its location in the fixed frame"),
            "metadata": array(object("foxglove.KeyValuePair", "A key with its associated value",
                json!({ "key": string("Key"), "value": string("Value") })), "Additional user-provided metadata"),
            "arrows": array(arrow_primitive(), "Arrow primitives"),
            "cubes": array(sized("foxglove.CubePrimitive", "A primitive representing a cube or rectangular prism"), "Cube primitives"),
            "spheres": array(sized("foxglove.SpherePrimitive", "A primitive representing a sphere or ellipsoid"), "Sphere primitives"),
            "cylinders": array(cylinder_primitive(), "Cylinder primitives"),
            "lines": array(line_primitive(), "Line primitives"),
            "triangles": array(triangle_list_primitive(), "Triangle list primitives"),
            "texts": array(text_primitive(), "Text primitives"),
            "models": array(model_primitive(), "Model primitives"),
        }),
    )
}

/// A primitive's object: its own fields, then the pose every primitive has.
fn posed(title: &str, description: &str, mut extra: Value) -> Value {
    if let Some(map) = extra.as_object_mut() {
        map.insert("pose".into(), pose("Position and orientation"));
    }
    object(title, description, extra)
}

/// A primitive with only a size and a colour (a cube, a sphere).
fn sized(title: &str, description: &str) -> Value {
    posed(
        title,
        description,
        json!({ "size": vector3("Size along each axis"), "color": color("Color") }),
    )
}

/// A colour a vertex.
fn colors() -> Value {
    array(color("A color in RGBA format"), "Per-vertex colors")
}

/// Indices into a primitive's points.
fn indices() -> Value {
    array(
        json!({ "type": "integer", "minimum": 0 }),
        "Indices into `points`",
    )
}

/// An arrow: its shaft's and head's sizes and a colour.
fn arrow_primitive() -> Value {
    posed(
        "foxglove.ArrowPrimitive",
        "A primitive representing an arrow",
        json!({ "shaft_length": number("Length of the arrow shaft"),
                "shaft_diameter": number("Diameter of the arrow shaft"),
                "head_length": number("Length of the arrow head"),
                "head_diameter": number("Diameter of the arrow head"),
                "color": color("Color of the arrow") }),
    )
}

/// A cylinder or cone: its bounding box, the scales of its two faces and a colour.
fn cylinder_primitive() -> Value {
    posed(
        "foxglove.CylinderPrimitive",
        "A primitive representing a cylinder, elliptic cylinder, or truncated cone",
        json!({ "size": vector3("Size of the cylinder's bounding box"),
                "bottom_scale": number("0-1, ratio of the diameter of the cylinder's bottom face"),
                "top_scale": number("0-1, ratio of the diameter of the cylinder's top face"),
                "color": color("Color of the cylinder") }),
    )
}

/// A line strip, loop or list: its points, thickness and colours.
fn line_primitive() -> Value {
    let line_type = one_of(
        "foxglove.LineType",
        "Drawing primitive to use for lines",
        &[("LINE_STRIP", 0), ("LINE_LOOP", 1), ("LINE_LIST", 2)],
    );
    posed(
        "foxglove.LinePrimitive",
        "A primitive representing a series of points connected by lines",
        json!({ "type": line_type,
                "thickness": number("Line thickness"),
                "scale_invariant": boolean("Whether thickness is in pixels instead of scene units"),
                "points": array(point3(), "Points along the line"),
                "color": color("Solid color to use for the whole line"),
                "colors": colors(),
                "indices": indices() }),
    )
}

/// Triangles: their vertices, by threes, and colours.
fn triangle_list_primitive() -> Value {
    posed(
        "foxglove.TriangleListPrimitive",
        "A primitive representing a set of triangles or a surface tiled by triangles",
        json!({ "points": array(point3(), "Vertices to use for triangles, interpreted as a list of triples"),
                "color": color("Solid color to use for the whole shape"),
                "colors": colors(),
                "indices": indices() }),
    )
}

/// A text label: its text, font size and colour.
fn text_primitive() -> Value {
    posed(
        "foxglove.TextPrimitive",
        "A primitive representing a text label",
        json!({ "billboard": boolean("Whether the text should respect `pose.orientation` or face the camera"),
                "font_size": number("Font size (height of one line of text)"),
                "scale_invariant": boolean("Whether the font size is in pixels instead of scene units"),
                "color": color("Color of the text"),
                "text": string("Text") }),
    )
}

/// A 3D model, from a URL or embedded.
fn model_primitive() -> Value {
    posed(
        "foxglove.ModelPrimitive",
        "A primitive representing a 3D model file loaded from an external URL or embedded data",
        json!({ "scale": vector3("Scale factor to apply to the model along each axis"),
                "color": color("Solid color to use for the whole model if `override_color` is true"),
                "override_color": boolean("Whether to use the color specified in `color` instead of any materials embedded in the original model"),
                "url": string("URL pointing to model file"),
                "media_type": string("Model's media type"),
                "data": { "type": "string", "contentEncoding": "base64", "description": "Embedded model" } }),
    )
}

/// A deletion of one entity (by id) or of all.
fn scene_entity_deletion() -> Value {
    object(
        "foxglove.SceneEntityDeletion",
        "Command to remove previously published entities",
        json!({
            "timestamp": time("Timestamp of the deletion"),
            "type": one_of("foxglove.SceneEntityDeletionType", "Type of deletion action to perform",
                &[("MATCHING_ID", 0), ("ALL", 1)]),
            "id": string("Identifier which must match if `type` is `MATCHING_ID`"),
        }),
    )
}
