//! `mcdcm robot`: a humanoid from its URDF (a robot description with a `urdf` key, or a bare
//! URDF): the tree it builds, its mass and CoM at the nominal posture, each limb's chain, root
//! and contact frame relative to the CoM, the posture-controlled joints; and, hidden for the
//! Pinocchio tests, its mass, CoM, gravity and mass matrix at seeded random configurations as
//! JSON (`docs/urdf-robots.md`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use mcdcm_urdf::{
    BASE_DOF, DeriveOptions, DerivedModel, Motion, Tree, UrdfRobot, derive_planning_model,
    load_urdf_robot, planning_model_yaml, read_urdf, search_roots,
};
use nalgebra::{Isometry3, Point3, Vector3};
use serde_json::json;

use crate::export::{SplitMix64, base_pose, write_all};
use crate::outputs::check_output_file;

/// What `mcdcm robot` was asked.
pub struct RobotRequest {
    /// A robot description (`.yaml`) or a URDF (`.urdf`).
    pub path: PathBuf,
    /// URDF search roots given with `--robot-path`.
    pub roots: Vec<PathBuf>,
    /// The floating base of a bare URDF (default: its root link).
    pub base_link: Option<String>,
    /// The dynamics JSON, if wanted (tests).
    pub dynamics: Option<PathBuf>,
    /// Random configurations in it.
    pub samples: usize,
    /// Their seed.
    pub seed: u64,
    /// Whose dynamics the JSON holds: the tree's own (`false`) or rapier's multibody built from
    /// it (`true`).
    pub rapier: bool,
    /// Where to write the tree as MJCF (MuJoCo).
    pub mjcf: Option<PathBuf>,
    /// Where to write the derived planning model (a robot file in `robots/toro.yaml`'s format).
    pub derive: Option<PathBuf>,
}

/// Thickness of the sole and palm boxes written into the MJCF (m).
const SOLE_THICKNESS: f64 = 0.01;

/// Range of the random continuous joints (rad).
const CONTINUOUS_RANGE: f64 = std::f64::consts::PI;

/// Loads the robot and returns its table; writes the dynamics JSON if asked (nothing written
/// on an error).
pub fn run_robot(request: &RobotRequest) -> Result<String, String> {
    if request.dynamics.is_some() && !(1..=100_000).contains(&request.samples) {
        return Err(format!(
            "--dynamics-samples {}: must be in [1, 100000]",
            request.samples
        ));
    }
    let is_urdf = request
        .path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
    let (robot, tree): (Option<UrdfRobot>, Tree) = if is_urdf {
        let urdf = read_urdf(&request.path).map_err(|e| e.to_string())?;
        let tree =
            Tree::new(&urdf, request.base_link.as_deref(), &[]).map_err(|e| e.to_string())?;
        (None, tree)
    } else {
        if request.base_link.is_some() {
            return Err(
                "--base-link: only for a bare URDF; a robot description names its `base_link`"
                    .into(),
            );
        }
        let robot = load_urdf_robot(&request.path, &search_roots(&request.roots))
            .map_err(|e| e.to_string())?;
        let tree = robot.tree.clone();
        (Some(robot), tree)
    };
    let mut inputs = vec![request.path.clone()];
    inputs.extend(robot.as_ref().map(|r| r.urdf.clone()));
    let outputs: Vec<&PathBuf> = request
        .dynamics
        .iter()
        .chain(request.derive.iter())
        .collect();
    for out in &outputs {
        check_output_file(out, &inputs)?;
    }
    if outputs.len() == 2 && outputs[0] == outputs[1] {
        return Err(format!(
            "{}: given for two outputs; each file needs its own path",
            outputs[0].display()
        ));
    }
    if request.derive.is_some() && robot.is_none() {
        return Err(
            "--derive: needs a robot description (a bare URDF names no end effectors)".into(),
        );
    }
    let mut text = table(&request.path, robot.as_ref(), &tree);
    let mut files = Vec::new();
    if let Some(robot) = &robot {
        let started = std::time::Instant::now();
        if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            eprintln!(
                "deriving {}'s planning model: a chain solve per grid point of each limb (seconds) ...",
                robot.name
            );
        }
        let model = derive_planning_model(robot, &DeriveOptions::default());
        text += &model_table(&model, started.elapsed().as_secs_f64());
        // The derived file must load as a planning model: a value out of its range is an error
        // here, not in a later `mcdcm plan`.
        let name = request
            .derive
            .clone()
            .unwrap_or_else(|| PathBuf::from("derived planning model"));
        let checked = planning_model_yaml(&model, robot).and_then(|yaml| {
            mcdcm_robot::parse_robot(&yaml, &name)
                .map(|_| yaml)
                .map_err(|e| format!("it does not load: {e}"))
        });
        match (checked, &request.derive) {
            (Ok(yaml), Some(out)) => files.push((out, yaml)),
            (Ok(_), None) => {}
            (Err(e), Some(_)) => {
                return Err(format!(
                    "{}: no planning model can be derived: {e}",
                    request.path.display()
                ));
            }
            (Err(e), None) => {
                let _ = writeln!(text, "no planning model can be derived: {e}");
            }
        }
    }
    if let Some(out) = &request.mjcf {
        let urdf_path = robot.as_ref().map_or(&request.path, |r| &r.urdf);
        let urdf = read_urdf(urdf_path).map_err(|e| e.to_string())?;
        let gravity = robot.as_ref().map_or(9.81, |r| r.gravity);
        let name = robot
            .as_ref()
            .map_or(tree.name.as_str(), |r| r.name.as_str());
        // A description's robot starts from its nominal posture, standing: the base raised
        // until the lower foot contact is on the ground (z = 0).
        let init = robot.as_ref().map(|r| {
            let poses = tree.body_poses(&r.upright, &r.nominal);
            let lowest = r
                .end_effectors
                .iter()
                .filter(|e| e.limb.starts_with("foot"))
                .map(|e| (poses[e.body] * e.placement).translation.z)
                .fold(f64::INFINITY, f64::min);
            (Isometry3::translation(0.0, 0.0, -lowest), r.nominal.clone())
        });
        let posture = init.as_ref().map(|(b, q)| (b, q.as_slice()));
        let soles = contact_boxes(robot.as_ref());
        let options = mcdcm_plant::export::TreeMjcfOptions::default();
        let text = mcdcm_plant::export::tree_to_mjcf(
            &tree, &urdf, name, gravity, &soles, posture, &options,
        )
        .map_err(|e| format!("MJCF: {e}"))?;
        files.push((out, text));
    }
    if let Some(out) = &request.dynamics {
        let text = if request.rapier {
            rapier_dynamics_json(&tree, request.samples, request.seed)?
        } else {
            dynamics_json(&tree, request.samples, request.seed)?
        };
        files.push((out, text));
    }
    let refs: Vec<(&PathBuf, String)> = files.into_iter().collect();
    write_all(&refs)?;
    Ok(text)
}

/// Each end effector's sole or palm of `robot` as a 1 cm box standing on its contact plane
/// (the MJCF's `<limb>_contact` geoms).
pub(crate) fn contact_boxes(robot: Option<&UrdfRobot>) -> Vec<mcdcm_plant::export::ContactBox> {
    robot
        .iter()
        .flat_map(|r| &r.end_effectors)
        .map(|e| {
            let h = SOLE_THICKNESS;
            let centre = Vector3::new(
                0.5 * (e.cop_min[0] + e.cop_max[0]),
                0.5 * (e.cop_min[1] + e.cop_max[1]),
                0.5 * h,
            );
            mcdcm_plant::export::ContactBox {
                name: format!("{}_contact", e.limb),
                body: e.body,
                pose: e.placement * Isometry3::translation(centre.x, centre.y, centre.z),
                half: [
                    0.5 * (e.cop_max[0] - e.cop_min[0]),
                    0.5 * (e.cop_max[1] - e.cop_min[1]),
                    0.5 * h,
                ],
            }
        })
        .collect()
}

/// The derived planning model beside Table I's form.
fn model_table(model: &DerivedModel, seconds: f64) -> String {
    let mut s = String::new();
    let solves: usize = model.limbs.iter().map(|l| l.solves).sum();
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "planning model (Sec. V, Table I's form), derived in {seconds:.2} s ({solves} IK solves): m = {:.3} kg, dz_vrp = {:.4} m (b = {:.4} s)",
        model.mass,
        model.dz_vrp,
        (model.dz_vrp / model.gravity).sqrt()
    );
    let _ = writeln!(
        s,
        "limb    joint_offset (m)             alpha (deg)       beta (deg)        d (m)           v_max (m/s)            inside    around"
    );
    for l in &model.limbs {
        let o = l.joint_offset;
        let _ = writeln!(
            s,
            "{:<7} ({:7.4}, {:7.4}, {:7.4})  [{:6.1}, {:6.1}]  [{:6.1}, {:6.1}]  [{:.3}, {:.3}]  ({:.2}, {:.2}, {:.2})  {:>4}/{:<4} {:>4}/{:<4}",
            l.limb,
            o.x,
            o.y,
            o.z,
            l.q_min[0].to_degrees(),
            l.q_max[0].to_degrees(),
            l.q_min[1].to_degrees(),
            l.q_max[1].to_degrees(),
            l.q_min[2],
            l.q_max[2],
            l.v_max.x,
            l.v_max.y,
            l.v_max.z,
            l.inside.0,
            l.inside.1,
            l.covered.0,
            l.covered.1,
        );
    }
    let _ = writeln!(
        s,
        "inside: random (alpha, beta, d) in the box the chain reaches; around: reached points of the region around the box that the box holds"
    );
    s
}

fn table(path: &Path, robot: Option<&UrdfRobot>, tree: &Tree) -> String {
    let mut s = String::new();
    let joints: Vec<_> = tree.bodies[1..]
        .iter()
        .map(|b| b.joint.as_ref().expect("joint"))
        .collect();
    let count =
        |f: &dyn Fn(&&mcdcm_urdf::TreeJoint) -> bool| joints.iter().filter(|j| f(j)).count();
    let name = robot.map_or(tree.name.as_str(), |r| r.name.as_str());
    let _ = writeln!(s, "{name} — {}", path.display());
    if let Some(r) = robot {
        let _ = writeln!(
            s,
            "URDF      {} (robot \"{}\")",
            r.urdf.display(),
            tree.name
        );
    }
    let _ = writeln!(
        s,
        "tree      {} bodies below the base \"{}\": {} movable joints ({} revolute, {} prismatic; {} continuous, {} mimic, treated as independent), {} merged",
        tree.bodies.len(),
        tree.bodies[0].link,
        joints.len(),
        count(&|j| j.motion == Motion::Revolute),
        count(&|j| j.motion == Motion::Prismatic),
        count(&|j| j.continuous),
        count(&|j| j.mimic),
        tree.merged.len(),
    );
    let nominal = robot.map_or_else(
        || {
            joints
                .iter()
                .map(|j| {
                    if (j.lower..=j.upper).contains(&0.0) {
                        0.0
                    } else {
                        0.5 * (j.lower + j.upper)
                    }
                })
                .collect()
        },
        |r| r.nominal.clone(),
    );
    let upright = robot.map_or(Isometry3::identity(), |r| r.upright);
    let poses = tree.body_poses(&upright, &nominal);
    let com = tree.com(&poses);
    let _ = writeln!(s, "mass      {:.3} kg", tree.mass());
    let _ = writeln!(
        s,
        "CoM       ({:.4}, {:.4}, {:.4}) m in the body frame at the nominal posture{}",
        com.x,
        com.y,
        com.z,
        if robot.is_some() {
            ""
        } else {
            " (joints at 0, or mid-range where 0 is outside)"
        }
    );
    let Some(robot) = robot else {
        return s;
    };
    let _ = writeln!(s, "gravity   {} m/s²", robot.gravity);
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "limb    link                          joints  root rel. CoM (m)            contact rel. CoM (m)         mu    fz (N)        tau_z (N·m)  sole/palm x, y (m)"
    );
    let mut in_chain = vec![false; joints.len()];
    for e in &robot.end_effectors {
        for &j in &e.chain {
            in_chain[j] = true;
        }
        let root = e
            .chain
            .first()
            .map_or(Vector3::zeros(), |&j| poses[j + 1].translation.vector)
            - com;
        let contact = (poses[e.body] * e.placement * Point3::origin()).coords - com;
        let v = |p: Vector3<f64>| format!("({:7.4}, {:7.4}, {:7.4})", p.x, p.y, p.z);
        let _ = writeln!(
            s,
            "{:<7} {:<29} {:>6}  {}  {}  {:<4}  {:>5}..{:<5}  {:>11}  [{}, {}] × [{}, {}]",
            e.limb,
            e.link,
            e.chain.len(),
            v(root),
            v(contact),
            e.mu,
            e.fz_min,
            e.fz_max,
            e.tau_z_max,
            e.cop_min[0],
            e.cop_max[0],
            e.cop_min[1],
            e.cop_max[1],
        );
    }
    let posture: Vec<&str> = joints
        .iter()
        .zip(&in_chain)
        .filter(|(_, c)| !**c)
        .map(|(j, _)| j.name.as_str())
        .collect();
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "posture-controlled joints (in no limb's chain): {}{}",
        posture.len(),
        if posture.is_empty() {
            String::new()
        } else {
            format!(": {}", posture.join(", "))
        }
    );
    s
}

/// The tree's mass, CoM, gravity and mass matrix at `samples` seeded configurations: base
/// position in [−1, 1]² × [0.5, 1.5] m, a uniformly random base orientation (Shoemake), each
/// joint uniform in its limits (continuous joints in [−π, π]).
fn dynamics_json(tree: &Tree, samples: usize, seed: u64) -> Result<String, String> {
    let gravity = 9.81;
    let n = tree.joint_count();
    let mut rng = SplitMix64::new(seed);
    let mut list = Vec::with_capacity(samples);
    for _ in 0..samples {
        let base = base_pose(&mut rng);
        let q = random_joints(tree, &mut rng);
        let poses = tree.body_poses(&base, &q);
        let g = tree.gravity(&poses, gravity);
        let m = tree.mass_matrix(&poses);
        let com = tree.com(&poses);
        let rq = base.rotation.quaternion();
        let p = base.translation.vector;
        let rows = |r0: usize| -> Vec<Vec<f64>> {
            (r0..BASE_DOF + n)
                .map(|i| (r0..BASE_DOF + n).map(|j| m[(i, j)]).collect())
                .collect()
        };
        list.push(json!({
            "base_position": [p.x, p.y, p.z],
            "base_quaternion_wxyz": [rq.w, rq.i, rq.j, rq.k],
            "q": q,
            "total_mass": tree.mass(),
            "com": [com.x, com.y, com.z],
            "gravity_torques": g.as_slice()[BASE_DOF..].to_vec(),
            "mass_matrix": rows(BASE_DOF),
            "gravity_full": g.as_slice().to_vec(),
            "mass_matrix_full": rows(0),
        }));
    }
    let joints: Vec<_> = tree.bodies[1..]
        .iter()
        .map(|b| {
            let j = b.joint.as_ref().expect("joint");
            json!({
                "name": j.name,
                "kind": if j.continuous { "continuous" } else if j.motion == Motion::Prismatic { "prismatic" } else { "revolute" },
            })
        })
        .collect();
    let names = joint_names(tree);
    let value = json!({
        "format": "mcdcm robot dynamics 1",
        "seed": seed,
        "gravity": gravity,
        "base_link": tree.bodies[0].link,
        "joints": names,
        "joint_kinds": joints,
        "velocity_coordinates": "base linear and angular velocity in the base frame (6), then the joints",
        "samples": list,
    });
    serde_json::to_string(&value).map_err(|e| e.to_string())
}

/// As [`dynamics_json`] (the same configurations for a seed), but what rapier's multibody built
/// from the tree ([`mcdcm_plant::TreePlant`]) holds: its bodies' total mass and CoM, its
/// joint-space gravity torques and mass matrix, the joint positions it reads back.
fn rapier_dynamics_json(tree: &Tree, samples: usize, seed: u64) -> Result<String, String> {
    let gravity = 9.81;
    let mut plant = mcdcm_plant::TreePlant::new(tree, gravity).map_err(|e| e.to_string())?;
    let mut rng = SplitMix64::new(seed);
    let mut list = Vec::with_capacity(samples);
    for _ in 0..samples {
        let base = base_pose(&mut rng);
        let q = random_joints(tree, &mut rng);
        plant
            .set_configuration(&base, &q)
            .map_err(|e| e.to_string())?;
        let (m, g) = plant
            .joint_space_dynamics()
            .ok_or("rapier's multibody has no mass matrix")?;
        let com = plant.com();
        let rq = base.rotation.quaternion();
        let p = base.translation.vector;
        list.push(json!({
            "base_position": [p.x, p.y, p.z],
            "base_quaternion_wxyz": [rq.w, rq.i, rq.j, rq.k],
            "q": plant.joint_positions(),
            "total_mass": plant.total_mass(),
            "com": [com.x, com.y, com.z],
            "gravity_torques": g.as_slice().to_vec(),
            "mass_matrix": m.row_iter().map(|r| r.iter().copied().collect::<Vec<f64>>()).collect::<Vec<_>>(),
        }));
    }
    let names = joint_names(tree);
    let value = json!({
        "format": "mcdcm robot dynamics 1",
        "source": "rapier",
        "seed": seed,
        "gravity": gravity,
        "base_link": tree.bodies[0].link,
        "joints": names,
        "samples": list,
    });
    serde_json::to_string(&value).map_err(|e| e.to_string())
}

/// Every joint uniform within its limits (continuous ones in [−π, π]).
fn random_joints(tree: &Tree, rng: &mut SplitMix64) -> Vec<f64> {
    tree.bodies[1..]
        .iter()
        .map(|body| {
            let j = body.joint.as_ref().expect("joint");
            if j.continuous {
                rng.range(-CONTINUOUS_RANGE, CONTINUOUS_RANGE)
            } else {
                rng.range(j.lower, j.upper)
            }
        })
        .collect()
}

/// The tree's joint names, in its order.
fn joint_names(tree: &Tree) -> Vec<&str> {
    tree.bodies[1..]
        .iter()
        .map(|b| b.joint.as_ref().expect("joint").name.as_str())
        .collect()
}
