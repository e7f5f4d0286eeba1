//! The 3D scene (`foxglove.SceneUpdate`): the static entities written once at t = 0 on
//! `/scene/static` — environment, robot links (frame-locked to their `/tf` frames), the planned
//! CoM/DCM/VRP paths — the per-sample entities on `/scene` — contact points, measured and
//! commanded force arrows, reference and measured CoM, DCM and VRP — and the trails of the
//! measured CoM, DCM and VRP on `/scene/trails`.
//!
//! The static entities have a topic of their own because Foxglove, after a seek, shows the
//! latest message of each topic: on a shared topic the t = 0 entities would be lost.

use std::collections::VecDeque;

use mcdcm_planner::scenario::EnvObject;
use mcdcm_plant::{JOINTS_PER_LIMB, LimbKind, NUM_LIMBS, PlantConfig};
use mcdcm_sim::{ExecutionPlan, Sample};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use crate::frames::{BASE_FRAME, WORLD_FRAME};
use crate::json::{self, Color, fixed};
use crate::tree::TreeShape;

const TORSO: Color = r#"{"r":0.55,"g":0.6,"b":0.72,"a":1}"#;
const LINK: Color = r#"{"r":0.78,"g":0.78,"b":0.82,"a":1}"#;
const JOINT: Color = r#"{"r":0.3,"g":0.3,"b":0.36,"a":1}"#;
const SOLE: Color = r#"{"r":0.2,"g":0.22,"b":0.28,"a":1}"#;
const GROUND: Color = r#"{"r":0.55,"g":0.55,"b":0.55,"a":0.35}"#;
const OBJECT: Color = r#"{"r":0.82,"g":0.7,"b":0.5,"a":0.6}"#;
const COM: Color = r#"{"r":0.15,"g":0.4,"b":1,"a":1}"#;
const COM_REF: Color = r#"{"r":0.15,"g":0.4,"b":1,"a":0.35}"#;
const COM_PATH: Color = r#"{"r":0.15,"g":0.4,"b":1,"a":0.5}"#;
const DCM: Color = r#"{"r":1,"g":0.55,"b":0,"a":1}"#;
const DCM_REF: Color = r#"{"r":1,"g":0.55,"b":0,"a":0.35}"#;
const DCM_PATH: Color = r#"{"r":1,"g":0.55,"b":0,"a":0.5}"#;
const VRP: Color = r#"{"r":0.8,"g":0.2,"b":0.8,"a":1}"#;
const VRP_REF: Color = r#"{"r":0.8,"g":0.2,"b":0.8,"a":0.35}"#;
const VRP_PATH: Color = r#"{"r":0.8,"g":0.2,"b":0.8,"a":0.5}"#;
const FORCE: Color = r#"{"r":0.9,"g":0.1,"b":0.1,"a":1}"#;
const FORCE_CMD: Color = r#"{"r":0.1,"g":0.6,"b":0.9,"a":0.6}"#;
const CONTACT_OK: Color = r#"{"r":0.1,"g":0.8,"b":0.2,"a":0.9}"#;
const CONTACT_UNPLANNED: Color = r#"{"r":0.9,"g":0.1,"b":0.1,"a":0.9}"#;
const CONTACT_MISSING: Color = r#"{"r":1,"g":0.85,"b":0,"a":0.9}"#;

/// The primitive arrays of a `foxglove.SceneEntity`, in the order they are written.
const SECTIONS: [&str; 8] = [
    "arrows",
    "cubes",
    "spheres",
    "cylinders",
    "lines",
    "triangles",
    "texts",
    "models",
];
const ARROWS: usize = 0;
const CUBES: usize = 1;
const SPHERES: usize = 2;
const LINES: usize = 4;

/// Streams one `foxglove.SceneUpdate` into a string: no intermediate buffers, every field
/// Foxglove's schema requires, entities with lifetime 0 (shown until replaced by the same id).
struct SceneWriter {
    entities: usize,
}

/// An entity being written: its primitive arrays open in [`SECTIONS`] order.
struct Entity {
    opened: usize,
    first: bool,
}

impl SceneWriter {
    fn begin(out: &mut String) -> Self {
        out.push_str("{\"deletions\":[],\"entities\":[");
        Self { entities: 0 }
    }

    fn entity(
        &mut self,
        out: &mut String,
        time: &str,
        frame_id: &str,
        id: &str,
        frame_locked: bool,
    ) -> Entity {
        if self.entities > 0 {
            out.push(',');
        }
        self.entities += 1;
        out.push_str("{\"timestamp\":");
        out.push_str(time);
        out.push_str(",\"frame_id\":");
        json::string(out, frame_id);
        out.push_str(",\"id\":");
        json::string(out, id);
        out.push_str(",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":");
        json::boolean(out, frame_locked);
        out.push_str(",\"metadata\":[]");
        Entity {
            opened: 0,
            first: true,
        }
    }

    fn end(self, out: &mut String) {
        out.push_str("]}");
    }
}

impl Entity {
    /// Moves to primitive array `k` (opening the empty ones before it) and starts an item.
    fn item(&mut self, out: &mut String, k: usize) {
        debug_assert!(k + 1 >= self.opened, "primitives in SECTIONS order");
        while self.opened <= k {
            if self.opened > 0 {
                out.push(']');
            }
            out.push_str(",\"");
            out.push_str(SECTIONS[self.opened]);
            out.push_str("\":[");
            self.opened += 1;
            self.first = true;
        }
        if !self.first {
            out.push(',');
        }
        self.first = false;
    }

    fn end(mut self, out: &mut String) {
        if self.opened < SECTIONS.len() {
            self.item(out, SECTIONS.len() - 1);
        }
        out.push_str("]}");
    }

    /// A `foxglove.CubePrimitive` centred at `p`.
    fn cube(
        &mut self,
        out: &mut String,
        p: &Vector3<f64>,
        q: &UnitQuaternion<f64>,
        size: &Vector3<f64>,
        c: Color,
    ) {
        self.item(out, CUBES);
        out.push_str("{\"pose\":");
        json::pose(out, p, q);
        out.push_str(",\"size\":");
        json::vec3_fixed(out, size);
        out.push_str(",\"color\":");
        out.push_str(c);
        out.push('}');
    }

    /// A `foxglove.SpherePrimitive` of diameter `d` at `p`.
    fn sphere(&mut self, out: &mut String, p: &Vector3<f64>, d: f64, c: Color) {
        self.item(out, SPHERES);
        out.push_str("{\"pose\":");
        json::position(out, p);
        out.push_str(",\"size\":");
        json::vec3_fixed(out, &Vector3::repeat(d));
        out.push_str(",\"color\":");
        out.push_str(c);
        out.push('}');
    }

    /// A `foxglove.ArrowPrimitive` from `tail` along `v` (its length is |v|); nothing when
    /// |v| < 1 mm.
    fn arrow(
        &mut self,
        out: &mut String,
        tail: &Vector3<f64>,
        v: &Vector3<f64>,
        shaft: f64,
        c: Color,
    ) {
        let len = v.norm();
        if len.is_nan() || len < 1e-3 {
            return;
        }
        // Identity orientation points along +x.
        let q = UnitQuaternion::rotation_between(&Vector3::x(), v).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
        });
        let head = (0.3 * len).min(2.5 * shaft);
        self.item(out, ARROWS);
        out.push_str("{\"pose\":");
        json::pose(out, tail, &q);
        out.push_str(",\"shaft_length\":");
        fixed(out, len - head);
        out.push_str(",\"shaft_diameter\":");
        fixed(out, shaft);
        out.push_str(",\"head_length\":");
        fixed(out, head);
        out.push_str(",\"head_diameter\":");
        fixed(out, 2.0 * shaft);
        out.push_str(",\"color\":");
        out.push_str(c);
        out.push('}');
    }

    /// A `foxglove.LinePrimitive` line strip through `points` (in the entity's frame).
    fn line_strip<'a>(
        &mut self,
        out: &mut String,
        points: impl Iterator<Item = &'a Vector3<f64>>,
        thickness: f64,
        c: Color,
    ) {
        self.line_strip_by(out, points, json::vec3_fixed, thickness, c);
    }

    /// [`Self::line_strip`] through points already written as JSON (`json::vec3_fixed`).
    fn line_strip_json<'a>(
        &mut self,
        out: &mut String,
        points: impl Iterator<Item = &'a str>,
        thickness: f64,
        c: Color,
    ) {
        self.line_strip_by(out, points, |out, p| out.push_str(p), thickness, c);
    }

    /// A line strip whose points `write` appends, comma-separated.
    fn line_strip_by<T>(
        &mut self,
        out: &mut String,
        points: impl Iterator<Item = T>,
        write: impl Fn(&mut String, T),
        thickness: f64,
        c: Color,
    ) {
        self.line_strip_begin(out, thickness);
        for (i, p) in points.enumerate() {
            if i > 0 {
                out.push(',');
            }
            write(out, p);
        }
        line_strip_end(out, c);
    }

    fn line_strip_begin(&mut self, out: &mut String, thickness: f64) {
        self.item(out, LINES);
        out.push_str("{\"type\":0,\"pose\":");
        json::position(out, &Vector3::zeros());
        out.push_str(",\"thickness\":");
        fixed(out, thickness);
        out.push_str(",\"scale_invariant\":false,\"points\":[");
    }
}

fn line_strip_end(out: &mut String, c: Color) {
    out.push_str("],\"color\":");
    out.push_str(c);
    out.push_str(",\"colors\":[],\"indices\":[]}");
}

/// `{"sec":0,"nsec":0}`.
const TIME_ZERO: &str = "{\"sec\":0,\"nsec\":0}";

/// Box with the torso's principal inertia I and mass m: edge² = 6/m (I_j + I_k − I_i).
fn torso_box(config: &PlantConfig) -> Vector3<f64> {
    let m = config.torso_mass();
    let i = &config.torso_inertia;
    let edge = |a: f64, b: f64, c: f64| {
        let e2 = 6.0 / m * (b + c - a);
        if e2.is_finite() && e2 > 0.0 {
            e2.sqrt()
        } else {
            0.1
        }
    };
    Vector3::new(
        edge(i.x, i.y, i.z),
        edge(i.y, i.z, i.x),
        edge(i.z, i.x, i.y),
    )
}

/// The `/scene/static` message at t = 0.
///
/// * Environment in `world`: the ground as an 8 m × 8 m slab whose top is the plane, boxes,
///   spheres.
/// * Torso: the box with the torso's mass and principal inertia, at its CoM, in `base`.
/// * Each limb link in its own frame, frame-locked: a sphere at the hip/shoulder (α link); the
///   β link (thigh, upper arm) and the `d` link (shank, forearm) as boxes centred at their CoM
///   and twice as long as the CoM's distance from the joint, so they telescope as `d` changes;
///   the contact box of the LimbSpec (Table I CoP limits × thickness) on the last link.
/// * The planned x_d, ξ_d, ν_d (15-21) over the plan, every 10 ms, in `world`.
pub(crate) fn static_scene(
    plan: &ExecutionPlan,
    config: &PlantConfig,
    ids: &[[String; JOINTS_PER_LIMB]],
) -> String {
    let mut out = String::new();
    let out = &mut out;
    let identity = UnitQuaternion::identity();
    let mut scene = SceneWriter::begin(out);
    environment(&mut scene, out, plan);
    let mut e = scene.entity(out, TIME_ZERO, BASE_FRAME, "robot/torso", true);
    e.cube(
        out,
        &config.torso_com(),
        &identity,
        &torso_box(config),
        TORSO,
    );
    e.end(out);
    for (l, limb) in config.limbs.iter().enumerate() {
        let width = match limb.kind {
            LimbKind::Foot => 0.08,
            LimbKind::Hand => 0.06,
        };
        for k in 0..JOINTS_PER_LIMB {
            let c = limb.links[k].com;
            let segment = (k == 1 || k == 2) && c.norm() > 1e-9;
            let sole = k == JOINTS_PER_LIMB - 1;
            if !(k == 0 || segment || sole) {
                continue;
            }
            let id = format!("robot/{}", ids[l][k]);
            let mut e = scene.entity(out, TIME_ZERO, &ids[l][k], &id, true);
            if segment {
                let q = UnitQuaternion::rotation_between(&Vector3::z(), &c).unwrap_or_else(|| {
                    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
                });
                let size = Vector3::new(width, width, 2.0 * c.norm());
                e.cube(out, &c, &q, &size, LINK);
            }
            if sole {
                let mid = (limb.sole_min + limb.sole_max) / 2.0;
                let ext = limb.sole_max - limb.sole_min;
                let t = limb.sole_thickness;
                e.cube(
                    out,
                    &Vector3::new(mid.x, mid.y, t / 2.0),
                    &identity,
                    &Vector3::new(ext.x, ext.y, t),
                    SOLE,
                );
            }
            if k == 0 {
                e.sphere(out, &Vector3::zeros(), 1.3 * width, JOINT);
            } else if k == 2 {
                e.sphere(out, &Vector3::zeros(), width, JOINT);
            }
            e.end(out);
        }
    }
    planned_paths(&mut scene, out, plan);
    scene.end(out);
    std::mem::take(out)
}

/// The environment in `world`: the ground as an 8 m × 8 m slab whose top is the plane, boxes,
/// spheres.
fn environment(scene: &mut SceneWriter, out: &mut String, plan: &ExecutionPlan) {
    let identity = UnitQuaternion::identity();
    for (n, obj) in plan.scenario.environment.iter().enumerate() {
        match obj {
            EnvObject::Ground { height } => {
                let id = format!("env/{n}/ground");
                let mut e = scene.entity(out, TIME_ZERO, WORLD_FRAME, &id, false);
                e.cube(
                    out,
                    &Vector3::new(0.0, 0.0, height - 0.005),
                    &identity,
                    &Vector3::new(8.0, 8.0, 0.01),
                    GROUND,
                );
                e.end(out);
            }
            EnvObject::Box {
                name,
                center,
                size,
                rotation,
            } => {
                let id = format!("env/{n}/{name}");
                let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(
                    &orthonormal(rotation),
                ));
                let mut e = scene.entity(out, TIME_ZERO, WORLD_FRAME, &id, false);
                e.cube(out, center, &q, size, OBJECT);
                e.end(out);
            }
            EnvObject::Sphere {
                name,
                center,
                radius,
            } => {
                let id = format!("env/{n}/{name}");
                let mut e = scene.entity(out, TIME_ZERO, WORLD_FRAME, &id, false);
                e.sphere(out, center, 2.0 * radius, OBJECT);
                e.end(out);
            }
        }
    }
}

/// The planned x_d, ξ_d, ν_d (15-21) over the plan, every 10 ms, in `world`.
fn planned_paths(scene: &mut SceneWriter, out: &mut String, plan: &ExecutionPlan) {
    let n = (plan.total / 0.01).ceil().max(1.0) as usize;
    let states: Vec<_> = (0..=n)
        .map(|i| plan.trajectory.eval(plan.total * i as f64 / n as f64))
        .collect();
    let mut e = scene.entity(out, TIME_ZERO, WORLD_FRAME, "plan/reference_paths", false);
    let com: Vec<_> = states.iter().map(|s| s.com).collect();
    let dcm: Vec<_> = states.iter().map(|s| s.dcm).collect();
    let vrp: Vec<_> = states.iter().map(|s| s.vrp).collect();
    e.line_strip(out, com.iter(), 0.004, COM_PATH);
    e.line_strip(out, dcm.iter(), 0.004, DCM_PATH);
    e.line_strip(out, vrp.iter(), 0.004, VRP_PATH);
    e.end(out);
}

/// The `/scene/static` message at t = 0 of a URDF robot ([`TreeShape`]): the environment, each
/// body's inertia box and each sole or palm box frame-locked in the body's frame, the planned
/// paths.
pub(crate) fn tree_static_scene(plan: &ExecutionPlan, shape: &TreeShape) -> String {
    let mut out = String::new();
    let out = &mut out;
    let mut scene = SceneWriter::begin(out);
    environment(&mut scene, out, plan);
    for b in &shape.bodies {
        let frame = &shape.frame_ids[b.body];
        let id = format!("robot/{frame}");
        let mut e = scene.entity(out, TIME_ZERO, frame, &id, true);
        e.cube(
            out,
            &b.centre,
            &b.rotation,
            &b.size,
            if b.body == 0 { TORSO } else { LINK },
        );
        e.sphere(out, &Vector3::zeros(), 0.025, JOINT);
        e.end(out);
    }
    for (k, (body, pose, size)) in shape.contacts.iter().enumerate() {
        let frame = &shape.frame_ids[*body];
        let id = format!("robot/contact_{k}");
        let mut e = scene.entity(out, TIME_ZERO, frame, &id, true);
        e.cube(out, &pose.translation.vector, &pose.rotation, size, SOLE);
        e.end(out);
    }
    planned_paths(&mut scene, out, plan);
    scene.end(out);
    std::mem::take(out)
}

/// The nearest rotation to `m` (scenario rotations are orthonormal already; this guards
/// rounding).
fn orthonormal(m: &Matrix3<f64>) -> Matrix3<f64> {
    Rotation3::from_matrix_eps(m, 1e-12, 20, Rotation3::identity()).into_inner()
}

/// The per-sample scene writer.
#[derive(Debug)]
pub(crate) struct DynamicScene {
    /// Force arrow length per newton (m/N).
    force_scale: f64,
}

impl DynamicScene {
    pub(crate) fn new(force_scale: f64) -> Self {
        Self { force_scale }
    }

    /// The `/scene` message of `s` at time `time` (a Foxglove `time`), entities in `world`:
    /// `contacts` (a sphere per end effector that holds or measures a contact: green both, red
    /// measured only, yellow planned only), `forces` (measured force arrows red, commanded blue,
    /// `force_scale` m/N, from the end-effector point), `com`, `dcm`, `vrp` (reference
    /// translucent and larger, measured solid).
    pub(crate) fn write(&self, out: &mut String, time: &str, s: &Sample) {
        let mut scene = SceneWriter::begin(out);
        let mut e = scene.entity(out, time, WORLD_FRAME, "contacts", false);
        for l in 0..NUM_LIMBS {
            let color = match (s.planned_contact[l], s.measured_contact[l]) {
                (true, true) => CONTACT_OK,
                (false, true) => CONTACT_UNPLANNED,
                (true, false) => CONTACT_MISSING,
                (false, false) => continue,
            };
            e.sphere(out, &s.ee_position[l], 0.035, color);
        }
        e.end(out);

        let mut e = scene.entity(out, time, WORLD_FRAME, "forces", false);
        for l in 0..NUM_LIMBS {
            let f = s.wrench[l].fixed_rows::<3>(0).into_owned();
            let f_cmd = s.wrench_cmd[l].fixed_rows::<3>(0).into_owned();
            e.arrow(
                out,
                &s.ee_position[l],
                &(f * self.force_scale),
                0.012,
                FORCE,
            );
            e.arrow(
                out,
                &s.ee_position[l],
                &(f_cmd * self.force_scale),
                0.007,
                FORCE_CMD,
            );
        }
        e.end(out);

        for (id, reference, measured, faded, color) in [
            ("com", &s.com_ref, &s.com, COM_REF, COM),
            ("dcm", &s.dcm_ref, &s.dcm, DCM_REF, DCM),
            ("vrp", &s.vrp_ref, &s.vrp, VRP_REF, VRP),
        ] {
            let mut e = scene.entity(out, time, WORLD_FRAME, id, false);
            e.sphere(out, reference, 0.05, faded);
            e.sphere(out, measured, 0.03, color);
            e.end(out);
        }
        scene.end(out);
    }
}

/// The measured CoM, DCM and VRP at the last `len` trail messages.
#[derive(Debug)]
pub(crate) struct Trails {
    len: usize,
    /// The points of each trail, each written as JSON once, when it is added: a message
    /// repeats the last `len` points, so formatting them anew each time would cost `len` times
    /// as much. The strings are reused once a trail is full, so nothing is allocated then.
    points: [VecDeque<String>; 3],
}

impl Trails {
    pub(crate) fn new(len: usize) -> Self {
        Self {
            len: len.max(2),
            points: std::array::from_fn(|_| VecDeque::with_capacity(len.max(2))),
        }
    }

    /// Adds `s` and writes the `/scene/trails` message: one entity `trails` with a line strip
    /// each for the measured CoM, DCM and VRP.
    pub(crate) fn write(&mut self, out: &mut String, time: &str, s: &Sample) {
        for (trail, v) in self.points.iter_mut().zip([s.com, s.dcm, s.vrp]) {
            let mut point = if trail.len() == self.len {
                trail.pop_front().unwrap_or_default()
            } else {
                String::with_capacity(48)
            };
            point.clear();
            json::vec3_fixed(&mut point, &v);
            trail.push_back(point);
        }
        let mut scene = SceneWriter::begin(out);
        let mut e = scene.entity(out, time, WORLD_FRAME, "trails", false);
        for (trail, color) in self.points.iter().zip([COM, DCM, VRP]) {
            e.line_strip_json(out, trail.iter().map(String::as_str), 0.006, color);
        }
        e.end(out);
        scene.end(out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The trail message with each point formatted once equals the one formatted anew from
    /// the last `len` samples, before and after the trail is full.
    #[test]
    fn cached_trail_points_are_the_points() {
        let len = 5;
        let mut trails = Trails::new(len);
        let mut history: Vec<[Vector3<f64>; 3]> = Vec::new();
        for k in 0..12 {
            let t = f64::from(k);
            let s = Sample {
                com: Vector3::new(0.1 * t, -0.25 * t, 0.9 + 1e-7 * t),
                dcm: Vector3::new(0.3 * t, 0.0, -1.5),
                vrp: Vector3::new(-t, 2.0 / (t + 1.0), 0.123_456_789),
                ..Sample::default()
            };
            history.push([s.com, s.dcm, s.vrp]);
            let mut got = String::new();
            trails.write(&mut got, "T", &s);
            let last = &history[history.len().saturating_sub(len)..];
            let mut want = String::new();
            let mut scene = SceneWriter::begin(&mut want);
            let mut e = scene.entity(&mut want, "T", WORLD_FRAME, "trails", false);
            for (i, color) in [COM, DCM, VRP].into_iter().enumerate() {
                e.line_strip(&mut want, last.iter().map(|p| &p[i]), 0.006, color);
            }
            e.end(&mut want);
            scene.end(&mut want);
            assert_eq!(got, want, "sample {k}");
        }
    }
}
