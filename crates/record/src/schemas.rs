//! JSON Schemas written into the file's Schema records (encoding `jsonschema`).
//!
//! The `foxglove.*` ones are written from Foxglove's documented message definitions
//! (docs.foxglove.dev, "Message schemas": SceneUpdate, SceneEntity, the primitives,
//! FrameTransforms): same field names, types and required lists, every object inline (no
//! `$ref`), so Foxglove's schema-name lookup and its JSON-schema field parser both work.
//! `mcdcm.Plan` describes the plan file's identifying fields. (The signal channels are
//! protobuf, `crate::descriptor`.)

use serde_json::{Value, json};

/// Schema name of the 3D scene messages.
pub const SCENE_UPDATE: &str = "foxglove.SceneUpdate";
/// Schema name of the transform tree messages.
pub const FRAME_TRANSFORMS: &str = "foxglove.FrameTransforms";

fn obj(title: &str, description: &str, props: Value) -> Value {
    let required: Vec<Value> = props
        .as_object()
        .expect("properties are an object")
        .keys()
        .map(|k| Value::String(k.clone()))
        .collect();
    json!({
        "title": title,
        "description": description,
        "type": "object",
        "properties": props,
        "required": required,
    })
}

fn number(description: &str) -> Value {
    json!({"type": "number", "description": description})
}

fn boolean(description: &str) -> Value {
    json!({"type": "boolean", "description": description})
}

fn string(description: &str) -> Value {
    json!({"type": "string", "description": description})
}

fn array(items: Value, description: &str) -> Value {
    json!({"type": "array", "items": items, "description": description})
}

fn time(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "time",
        "description": description,
        "properties": {
            "sec": {"type": "integer", "minimum": 0},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999},
        },
        "required": ["sec", "nsec"],
    })
}

fn duration(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "duration",
        "description": description,
        "properties": {
            "sec": {"type": "integer"},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999},
        },
        "required": ["sec", "nsec"],
    })
}

fn vector3(title: &str, description: &str) -> Value {
    obj(
        title,
        description,
        json!({
            "x": number("x coordinate length"),
            "y": number("y coordinate length"),
            "z": number("z coordinate length"),
        }),
    )
}

fn quaternion(description: &str) -> Value {
    obj(
        "foxglove.Quaternion",
        description,
        json!({
            "x": number("x value"),
            "y": number("y value"),
            "z": number("z value"),
            "w": number("w value"),
        }),
    )
}

fn pose(description: &str) -> Value {
    obj(
        "foxglove.Pose",
        description,
        json!({
            "position": vector3("foxglove.Vector3", "Point denoting position in 3D space"),
            "orientation": quaternion("Quaternion denoting orientation in 3D space"),
        }),
    )
}

fn color(description: &str) -> Value {
    obj(
        "foxglove.Color",
        description,
        json!({
            "r": number("Red value between 0 and 1"),
            "g": number("Green value between 0 and 1"),
            "b": number("Blue value between 0 and 1"),
            "a": number("Alpha value between 0 and 1"),
        }),
    )
}

fn point3() -> Value {
    obj(
        "foxglove.Point3",
        "A point representing a position in 3D space",
        json!({
            "x": number("x coordinate position"),
            "y": number("y coordinate position"),
            "z": number("z coordinate position"),
        }),
    )
}

fn arrow() -> Value {
    obj(
        "foxglove.ArrowPrimitive",
        "A primitive representing an arrow",
        json!({
            "pose": pose("Position of the arrow's tail and orientation of the arrow. Identity orientation means the arrow points in the +x direction."),
            "shaft_length": number("Length of the arrow shaft"),
            "shaft_diameter": number("Diameter of the arrow shaft"),
            "head_length": number("Length of the arrow head"),
            "head_diameter": number("Diameter of the arrow head"),
            "color": color("Color of the arrow"),
        }),
    )
}

fn cube() -> Value {
    obj(
        "foxglove.CubePrimitive",
        "A primitive representing a cube or rectangular prism",
        json!({
            "pose": pose("Position of the center of the cube and orientation of the cube"),
            "size": vector3("foxglove.Vector3", "Size of the cube along each axis"),
            "color": color("Color of the cube"),
        }),
    )
}

fn sphere() -> Value {
    obj(
        "foxglove.SpherePrimitive",
        "A primitive representing a sphere or ellipsoid",
        json!({
            "pose": pose("Position of the center of the sphere and orientation of the sphere"),
            "size": vector3("foxglove.Vector3", "Size (diameter) of the sphere along each axis"),
            "color": color("Color of the sphere"),
        }),
    )
}

fn cylinder() -> Value {
    obj(
        "foxglove.CylinderPrimitive",
        "A primitive representing a cylinder, elliptic cylinder, or truncated cone",
        json!({
            "pose": pose("Position of the center of the cylinder and orientation of the cylinder. The flat face(s) are perpendicular to the z-axis."),
            "size": vector3("foxglove.Vector3", "Size of the cylinder's bounding box"),
            "bottom_scale": number("0-1, ratio of the diameter of the cylinder's bottom face (min z) to the bottom of the bounding box"),
            "top_scale": number("0-1, ratio of the diameter of the cylinder's top face (max z) to the top of the bounding box"),
            "color": color("Color of the cylinder"),
        }),
    )
}

fn line() -> Value {
    obj(
        "foxglove.LinePrimitive",
        "A primitive representing a series of points connected by lines",
        json!({
            "type": {
                "title": "foxglove.LineType",
                "description": "Drawing primitive to use for lines",
                "oneOf": [
                    {"title": "LINE_STRIP", "const": 0, "description": "Connected line segments: 0-1, 1-2, ..., (n-1)-n"},
                    {"title": "LINE_LOOP", "const": 1, "description": "Closed polygon: 0-1, 1-2, ..., (n-1)-n, n-0"},
                    {"title": "LINE_LIST", "const": 2, "description": "Individual line segments: 0-1, 2-3, 4-5, ..."},
                ],
            },
            "pose": pose("Origin of lines relative to reference frame"),
            "thickness": {"type": "number", "minimum": 0, "description": "Line thickness"},
            "scale_invariant": boolean("Indicates whether `thickness` is a fixed size in screen pixels (true), or specified in world coordinates and scales with distance from the camera (false)"),
            "points": array(point3(), "Points along the line"),
            "color": color("Solid color to use for the whole line. One of `color` or `colors` must be provided."),
            "colors": array(color("Color"), "Per-point colors (if specified, must have the same length as `points`). One of `color` or `colors` must be provided."),
            "indices": array(json!({"type": "integer", "minimum": 0}), "Indices into the `points` and `colors` attribute arrays, which can be used to avoid duplicating attribute data."),
        }),
    )
}

fn triangles() -> Value {
    obj(
        "foxglove.TriangleListPrimitive",
        "A primitive representing a set of triangles or a surface tiled by triangles",
        json!({
            "pose": pose("Origin of triangles relative to reference frame"),
            "points": array(point3(), "Vertices to use for triangles, interpreted as a list of triples (0-1-2, 3-4-5, ...)"),
            "color": color("Solid color to use for the whole shape. One of `color` or `colors` must be provided."),
            "colors": array(color("Color"), "Per-vertex colors (if specified, must have the same length as `points`)."),
            "indices": array(json!({"type": "integer", "minimum": 0}), "Indices into the `points` and `colors` attribute arrays"),
        }),
    )
}

fn text() -> Value {
    obj(
        "foxglove.TextPrimitive",
        "A primitive representing a text label",
        json!({
            "pose": pose("Position of the center of the text box and orientation of the text. Identity orientation means the text is oriented in the xy-plane and flows from -x to +x."),
            "billboard": boolean("Whether the text should respect `pose.orientation` (false) or always face the camera (true)"),
            "font_size": number("Font size (height of one line of text)"),
            "scale_invariant": boolean("Indicates whether `font_size` is a fixed size in screen pixels (true), or specified in world coordinates and scales with distance from the camera (false)"),
            "color": color("Color of the text"),
            "text": string("Text"),
        }),
    )
}

fn model() -> Value {
    obj(
        "foxglove.ModelPrimitive",
        "A primitive representing a 3D model file loaded from an external URL or embedded data",
        json!({
            "pose": pose("Origin of model relative to reference frame"),
            "scale": vector3("foxglove.Vector3", "Scale factor to apply to the model along each axis"),
            "color": color("Solid color to use for the whole model if `override_color` is true."),
            "override_color": boolean("Whether to use the color specified in `color` instead of any materials embedded in the original model."),
            "url": string("URL pointing to model file. One of `url` or `data` should be provided."),
            "media_type": string("[Media type](https://developer.mozilla.org/en-US/docs/Web/HTTP/Basics_of_HTTP/MIME_types) of embedded model (e.g. `model/gltf-binary`). Required if `data` is provided instead of `url`. Overrides the inferred media type if `url` is provided."),
            "data": {"type": "string", "contentEncoding": "base64", "description": "Embedded model. One of `url` or `data` should be provided. If `data` is provided, `media_type` must be set to indicate the type of the data."},
        }),
    )
}

/// `foxglove.SceneUpdate`: deletions and entities of the 3D panel.
pub fn scene_update() -> Value {
    let deletion = obj(
        "foxglove.SceneEntityDeletion",
        "Command to remove previously published entities",
        json!({
            "timestamp": time("Timestamp of the deletion. Only matching entities earlier than this timestamp will be deleted."),
            "type": {
                "title": "foxglove.SceneEntityDeletionType",
                "description": "Type of deletion action to perform",
                "oneOf": [
                    {"title": "MATCHING_ID", "const": 0, "description": "Delete the existing entity on the same topic that has the provided `id`"},
                    {"title": "ALL", "const": 1, "description": "Delete all existing entities on the same topic"},
                ],
            },
            "id": string("Identifier which must match if `type` is `MATCHING_ID`."),
        }),
    );
    let key_value = obj(
        "foxglove.KeyValuePair",
        "A key with its associated value",
        json!({"key": string("Key"), "value": string("Value")}),
    );
    let entity = obj(
        "foxglove.SceneEntity",
        "A visual element in a 3D scene. An entity may be composed of multiple primitives which all share the same frame of reference.",
        json!({
            "timestamp": time("Timestamp of the entity"),
            "frame_id": string("Frame of reference"),
            "id": string("Identifier for the entity. A entity will replace any prior entity on the same topic with the same `id`."),
            "lifetime": duration("Length of time (relative to `timestamp`) after which the entity should be automatically removed. Zero value indicates the entity should remain visible until it is replaced or deleted."),
            "frame_locked": boolean("Whether the entity should keep its location in the fixed frame (false) or follow the frame specified in `frame_id` as it moves relative to the fixed frame (true)"),
            "metadata": array(key_value, "Additional user-provided metadata associated with the entity. Keys must be unique."),
            "arrows": array(arrow(), "Arrow primitives"),
            "cubes": array(cube(), "Cube primitives"),
            "spheres": array(sphere(), "Sphere primitives"),
            "cylinders": array(cylinder(), "Cylinder primitives"),
            "lines": array(line(), "Line primitives"),
            "triangles": array(triangles(), "Triangle list primitives"),
            "texts": array(text(), "Text primitives"),
            "models": array(model(), "Model primitives"),
        }),
    );
    obj(
        SCENE_UPDATE,
        "An update to the entities displayed in a 3D scene",
        json!({
            "deletions": array(deletion, "Scene entities to delete"),
            "entities": array(entity, "Scene entities to add or replace"),
        }),
    )
}

/// `foxglove.FrameTransforms`: an array of `foxglove.FrameTransform`.
pub fn frame_transforms() -> Value {
    let transform = obj(
        "foxglove.FrameTransform",
        "A transform between two reference frames in 3D space",
        json!({
            "timestamp": time("Timestamp of transform"),
            "parent_frame_id": string("Name of the parent frame"),
            "child_frame_id": string("Name of the child frame"),
            "translation": vector3("foxglove.Vector3", "Translation component of the transform, representing the position of the child frame's origin in the parent frame."),
            "rotation": quaternion("Rotation component of the transform, representing the orientation of the child frame in the parent frame"),
        }),
    );
    obj(
        FRAME_TRANSFORMS,
        "An array of FrameTransform messages",
        json!({"transforms": array(transform, "Array of transforms")}),
    )
}

/// `mcdcm.Plan`: the plan file (`docs/plan-format.md`); only its identifying fields are
/// constrained here.
pub fn plan() -> Value {
    json!({
        "title": "mcdcm.Plan",
        "description": "The plan file the run executes (docs/plan-format.md), as written by `mcdcm plan`",
        "type": "object",
        "properties": {
            "format": {"const": "mcdcm-plan"},
            "version": {"type": "integer", "minimum": 1},
            "scenario": {"type": "string"},
            "seed": {"type": "integer", "minimum": 0},
            "feasible": {"type": "boolean"},
        },
        "required": ["format", "version", "scenario", "feasible"],
    })
}
