//! `mcdcm export`: the plant's TORO of a scenario as MJCF (with the scenario's environment and
//! the initial posture) and URDF, and, hidden for the model-equality tests, the rapier plant's
//! joint-space dynamics at seeded random configurations as JSON (`docs/robot-export.md`).

use std::path::{Path, PathBuf};

use mcdcm_planner::{PlanOptions, SolverKind};
use mcdcm_plant::export::{JointRanges, RobotExport, joint_name, to_mjcf, to_urdf};
use mcdcm_plant::{Environment, JOINTS_PER_LIMB, NUM_JOINTS, Plant, PlantConfig, Posture};
use mcdcm_robot::Limb;
use mcdcm_script::Params;
use mcdcm_sim::{ClosedLoop, ExecutionPlan, SimOptions, plant_config, plant_environment};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde_json::json;

use crate::outputs::check_output_file;

/// What to write.
pub struct ExportRequest {
    /// The MJCF file.
    pub mjcf: PathBuf,
    /// The URDF file, if wanted.
    pub urdf: Option<PathBuf>,
    /// The dynamics JSON, if wanted (tests).
    pub dynamics: Option<PathBuf>,
    /// Random configurations in the dynamics JSON.
    pub samples: usize,
    /// Seed of those configurations.
    pub sample_seed: u64,
    /// Export this URDF robot (its description; the scenario planned on its derived model)
    /// instead of TORO: the MJCF of its tree with the scenario's environment.
    pub urdf_robot: Option<crate::run::UrdfRun>,
}

/// How an export ended.
pub enum ExportStatus {
    /// Files written.
    Written,
    /// The scenario has no feasible plan, so no initial posture: nothing written.
    Infeasible(String),
}

/// Plans the scenario (the initial posture is where the closed loop starts, which depends on the
/// schedule), then writes the files; on any error nothing is written.
pub fn run_export(
    path: &Path,
    params: &Params,
    seed: Option<u64>,
    request: &ExportRequest,
    quiet: bool,
) -> Result<ExportStatus, String> {
    if request.dynamics.is_some() && !(1..=100_000).contains(&request.samples) {
        return Err(format!(
            "--dynamics-samples {}: must be in [1, 100000]",
            request.samples
        ));
    }
    let (scenario, inputs) = crate::outputs::load_input(path, params)?;
    // A URDF robot is checked before planning: its tree must be the scenario's robot model.
    let tree_robot = match &request.urdf_robot {
        Some(u) => {
            if request.urdf.is_some() || request.dynamics.is_some() {
                return Err(
                    "--urdf and --dynamics-json export TORO; with --urdf-robot only --mjcf".into(),
                );
            }
            Some(crate::run::load_tree_robot(u, &scenario)?)
        }
        None => None,
    };
    let outputs: Vec<&PathBuf> = std::iter::once(&request.mjcf)
        .chain(request.urdf.iter())
        .chain(request.dynamics.iter())
        .collect();
    for (i, out) in outputs.iter().enumerate() {
        check_output_file(out, &inputs)?;
        if outputs[..i].iter().any(|o| same_path(o, out)) {
            return Err(format!(
                "{}: given for two outputs; each file needs its own path",
                out.display()
            ));
        }
    }
    let outcome = crate::progress::plan_reported(
        &scenario,
        PlanOptions {
            seed,
            solver: SolverKind::ActiveSet,
            ..PlanOptions::default()
        },
        quiet,
    );
    if !outcome.feasible {
        let why = outcome.failure.map(|f| f.to_string()).unwrap_or_default();
        return Ok(ExportStatus::Infeasible(why));
    }
    let environment = plant_environment(&scenario.environment).map_err(|e| e.to_string())?;
    if let Some(robot) = &tree_robot {
        let text = tree_mjcf(robot, scenario, &outcome, &environment)?;
        write_all(&[(&request.mjcf, text)])?;
        return Ok(ExportStatus::Written);
    }
    let config = plant_config(&scenario.robot);
    let mut ranges = JointRanges::default();
    for limb in Limb::ALL {
        let p = scenario.robot.limb(limb);
        let base = JOINTS_PER_LIMB * limb.index();
        ranges.lower[base..base + 3].copy_from_slice(&p.q_min);
        ranges.upper[base..base + 3].copy_from_slice(&p.q_max);
    }
    let name = scenario.robot.name.clone();
    let exec = ExecutionPlan::from_outcome(scenario, &outcome).map_err(|e| e.to_string())?;
    let closed_loop = ClosedLoop::new(exec, SimOptions::default()).map_err(|e| e.to_string())?;
    let posture = Posture {
        base: closed_loop.plant().base_pose(),
        q: closed_loop.plant().joint_positions(),
    };
    let export = RobotExport {
        name: &name,
        config: &config,
        environment: &environment,
        posture: &posture,
        ranges: &ranges,
    };
    let mut files: Vec<(&PathBuf, String)> = Vec::new();
    files.push((
        &request.mjcf,
        to_mjcf(&export).map_err(|e| format!("MJCF: {e}"))?,
    ));
    if let Some(urdf) = &request.urdf {
        files.push((urdf, to_urdf(&export).map_err(|e| format!("URDF: {e}"))?));
    }
    if let Some(dynamics) = &request.dynamics {
        let value = dynamics_json(&config, &ranges, request.samples, request.sample_seed)?;
        files.push((dynamics, value));
    }
    write_all(&files)?;
    Ok(ExportStatus::Written)
}

/// The MJCF of `robot`'s tree for a closed loop on `scenario`: the scenario's environment, the
/// soles and palms as the only geoms touching it, the rapier tree plant's joint armature and
/// damping ([`mcdcm_plant::TreeWorldSettings`]), keyframe `init` at the posture the plan starts
/// from ([`mcdcm_sim::TreePlanController::initial_posture`]).
fn tree_mjcf(
    robot: &mcdcm_urdf::UrdfRobot,
    scenario: mcdcm_planner::Scenario,
    outcome: &mcdcm_planner::PlanOutcome,
    environment: &Environment,
) -> Result<String, String> {
    let exec = ExecutionPlan::from_outcome(scenario, outcome).map_err(|e| e.to_string())?;
    let control = mcdcm_sim::TreePlanController::new(exec, SimOptions::default(), robot)
        .map_err(|e| e.to_string())?;
    let (base, q) = control.initial_posture();
    let urdf = mcdcm_urdf::read_urdf(&robot.urdf).map_err(|e| e.to_string())?;
    let settings = mcdcm_plant::TreeWorldSettings::default();
    let options = mcdcm_plant::export::TreeMjcfOptions {
        environment: Some(environment),
        armature: settings.armature,
        damping: settings.damping,
        urdf_collisions: false,
    };
    let soles = crate::robot::contact_boxes(Some(robot));
    mcdcm_plant::export::tree_to_mjcf(
        &robot.tree,
        &urdf,
        &robot.name,
        robot.gravity,
        &soles,
        Some((base, q)),
        &options,
    )
    .map_err(|e| format!("MJCF: {e}"))
}

/// Whether two output paths name the same file.
fn same_path(a: &Path, b: &Path) -> bool {
    let canon = |p: &Path| {
        let parent = p
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        parent
            .canonicalize()
            .ok()
            .map(|d| d.join(p.file_name().unwrap_or_default()))
    };
    a == b || matches!((canon(a), canon(b)), (Some(x), Some(y)) if x == y)
}

/// Writes every file through `NAME.partial` and renames them only when all were written; on a
/// failure every partial file is removed, so nothing is left.
pub(crate) fn write_all(files: &[(&PathBuf, String)]) -> Result<(), String> {
    let partial = |p: &Path| {
        let mut name = p.file_name().unwrap_or_default().to_os_string();
        name.push(".partial");
        p.with_file_name(name)
    };
    let mut written: Vec<PathBuf> = Vec::new();
    for (path, text) in files {
        let tmp = partial(path);
        if let Err(e) = std::fs::write(&tmp, text.as_bytes()) {
            for t in &written {
                let _ = std::fs::remove_file(t);
            }
            let _ = std::fs::remove_file(&tmp);
            return Err(format!("{}: cannot write: {e}", path.display()));
        }
        written.push(tmp);
    }
    for ((path, _), tmp) in files.iter().zip(&written) {
        std::fs::rename(tmp, path).map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    }
    Ok(())
}

pub(crate) use mcdcm_robot::rng::SplitMix64;

/// A base pose for the dynamics JSONs: position in [−1, 1]² × [0.5, 1.5] m, a uniformly random
/// orientation (Shoemake's three-uniform method).
pub(crate) fn base_pose(rng: &mut SplitMix64) -> Isometry3<f64> {
    let p = Vector3::new(
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        rng.range(0.5, 1.5),
    );
    let (u1, u2, u3) = (rng.uniform(), rng.uniform(), rng.uniform());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = UnitQuaternion::from_quaternion(Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    ));
    Isometry3::from_parts(Translation3::from(p), q)
}
/// Range of the random γ joints (rad), which have no range in the robot file.
const GAMMA_RANGE: f64 = 1.0;

/// The rapier plant's total mass, CoM, gravity torques and joint-space mass matrix at `samples`
/// seeded configurations: base position in [−1, 1]² × [0.5, 1.5] m, a uniformly random base
/// orientation (Shoemake), α, β, d uniform in their ranges, γ in [−1, 1] rad.
fn dynamics_json(
    config: &PlantConfig,
    ranges: &JointRanges,
    samples: usize,
    seed: u64,
) -> Result<String, String> {
    let empty = Environment {
        ground_height: None,
        boxes: Vec::new(),
        spheres: Vec::new(),
    };
    let mut plant = Plant::new(config, &empty).map_err(|e| e.to_string())?;
    // rapier reads the masses of bodies with only additional mass properties after a step.
    plant
        .step(&[0.0; NUM_JOINTS], 1e-3)
        .map_err(|e| e.to_string())?;
    let mut rng = SplitMix64::new(seed);
    let mut list = Vec::with_capacity(samples);
    for _ in 0..samples {
        let base = base_pose(&mut rng);
        let mut joints = [0.0; NUM_JOINTS];
        for (j, v) in joints.iter_mut().enumerate() {
            let (lo, hi) = (ranges.lower[j], ranges.upper[j]);
            *v = if lo.is_finite() && hi.is_finite() {
                rng.range(lo, hi)
            } else {
                rng.range(-GAMMA_RANGE, GAMMA_RANGE)
            };
        }
        plant
            .set_configuration(&base, &joints)
            .map_err(|e| e.to_string())?;
        let dynamics = plant
            .joint_space_dynamics()
            .ok_or("the plant's multibody has no mass matrix")?;
        // Read back what rapier holds (its quaternion renormalised, its joint coordinates).
        let pose = plant.base_pose();
        let rq = pose.rotation.quaternion();
        let t = pose.translation.vector;
        let com = plant.com();
        list.push(json!({
            "base_position": [t.x, t.y, t.z],
            "base_quaternion_wxyz": [rq.w, rq.i, rq.j, rq.k],
            "q": plant.joint_positions().to_vec(),
            "total_mass": plant.total_mass(),
            "com": [com.x, com.y, com.z],
            "gravity_torques": dynamics.gravity_torques.to_vec(),
            "mass_matrix": dynamics.mass_matrix.iter().map(|r| r.to_vec()).collect::<Vec<_>>(),
        }));
    }
    let names: Vec<String> = (0..NUM_JOINTS).map(|j| joint_name(config, j)).collect();
    let value = json!({
        "format": "mcdcm robot dynamics 1",
        "seed": seed,
        "joints": names,
        "samples": list,
    });
    serde_json::to_string(&value).map_err(|e| e.to_string())
}
