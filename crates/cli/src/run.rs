//! `mcdcm run`: plan, then execute closed loop on the built-in plant.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::progress::{Reporter, plan_line, simulate_line};
use mcdcm_control::BalanceGains;
use mcdcm_planner::Scenario;
use mcdcm_planner::{PlanOptions, Progress, SolverKind, plan};
use mcdcm_plant::ModelError;
use mcdcm_record::{BackgroundRecorder, McapRecorder, RecordError, RecordOptions};
use mcdcm_script::Params;
use mcdcm_sim::{
    ClosedLoop, ExecutionPlan, Push, RunOutput, Sample, SimOptions, Summary, plant_config,
};
use nalgebra::Vector3;

/// Time a run goes on after a `--push` ends (s), so that the recovery can be seen.
const AFTER_PUSH: f64 = 5.0;

/// Parses `--push T,FX,FY,DURATION` (s, N, N, s) or `T,FX,FY,FZ,DURATION` (s, N, N, N, s).
pub fn parse_push(text: &str) -> Result<Push, String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| {
            format!("{text:?}: {e} (expected T,FX,FY[,FZ],DURATION in s, N, N, [N,] s)")
        })?;
    let (start, force, duration) = match values[..] {
        [start, fx, fy, duration] => (start, [fx, fy, 0.0], duration),
        [start, fx, fy, fz, duration] => (start, [fx, fy, fz], duration),
        _ => {
            return Err(format!(
                "{text:?}: expected four or five numbers T,FX,FY[,FZ],DURATION (s, N, N, [N,] s)"
            ));
        }
    };
    let push = Push {
        start,
        force,
        duration,
    };
    push.validate().map_err(|e| e.to_string())?;
    Ok(push)
}

/// Parses one model-error number named `what`, checked by [`ModelError::validate`] with it
/// set by `set` on the defaults.
fn parse_model_error(
    text: &str,
    what: &str,
    set: impl FnOnce(&mut ModelError, f64),
) -> Result<f64, String> {
    let x = parse_number(text, what)?;
    let mut e = ModelError::default();
    set(&mut e, x);
    e.validate().map_err(|e| e.to_string())?;
    Ok(x)
}

/// Parses `--friction MU` (−): Coulomb μ of every contact of the plant, in (0, 2].
pub fn parse_friction(text: &str) -> Result<f64, String> {
    parse_model_error(text, "MU", |e, x| e.friction = x)
}

/// Parses `--mass-scale S` (−): factor on every body's mass and inertia, in [0.5, 2].
pub fn parse_mass_scale(text: &str) -> Result<f64, String> {
    parse_model_error(text, "S", |e, x| e.mass_scale = x)
}

/// Parses `--com-offset X,Y,Z` (m): the plant's torso CoM shift, each within ±0.1 m.
pub fn parse_com_offset(text: &str) -> Result<[f64; 3], String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("{text:?}: {e} (expected X,Y,Z in m)"))?;
    let [x, y, z] = values[..] else {
        return Err(format!("{text:?}: expected three numbers X,Y,Z (m)"));
    };
    let e = ModelError {
        com_offset: Vector3::new(x, y, z),
        ..ModelError::default()
    };
    e.validate().map_err(|e| e.to_string())?;
    Ok([x, y, z])
}

fn parse_number(text: &str, what: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .map_err(|e| format!("{text:?}: {e} (expected a number {what})"))
}

/// How a run ended.
pub enum RunStatus {
    /// Executed to the end without a fall.
    Completed,
    /// No feasible plan (plan.json written).
    Infeasible,
    /// The robot fell (results written).
    Fell,
}

/// The files `mcdcm run` writes into its folder.
const OUTPUT_FILES: &[&str] = &[
    "plan.json",
    "summary.json",
    "trajectory.csv",
    "run.mcap",
    "plan_preview.png",
    "top_view.png",
    "tracking.png",
];

/// `mcdcm run --urdf-robot FILE [--robot-path DIR]…`: execute on that robot's own tree.
#[derive(Debug, Clone)]
pub struct UrdfRun {
    /// The robot description.
    pub description: PathBuf,
    /// Extra search roots for its URDF.
    pub roots: Vec<PathBuf>,
}

/// Plans `path` and runs it; see the `run` subcommand. `mcap`: record DIR/run.mcap with the 3D
/// scene at this rate (Hz), or not at all.
pub fn run_scenario(
    path: &Path,
    params: &Params,
    seed: Option<u64>,
    out: Option<PathBuf>,
    k_xi: f64,
    push: Option<Push>,
    model_error: ModelError,
    retime: bool,
    calibrate: bool,
    mcap: Option<f64>,
    urdf: Option<&UrdfRun>,
    quiet: bool,
) -> Result<RunStatus, String> {
    if !(k_xi.is_finite() && k_xi > 0.0) {
        return Err(format!("--k-xi {k_xi}: must be a positive number (1/s)"));
    }
    model_error.validate().map_err(|e| e.to_string())?;
    if let Some(rate) = mcap.filter(|r| !(r.is_finite() && *r > 0.0)) {
        return Err(format!(
            "--scene-rate {rate}: must be a positive number (Hz)"
        ));
    }
    let (scenario, inputs) = crate::outputs::load_input(path, params)?;
    let tree_robot = match urdf {
        Some(u) => Some(load_tree_robot(u, &scenario)?),
        None => None,
    };
    let dir = out.unwrap_or_else(|| PathBuf::from(format!("out/{}", scenario.name)));
    crate::outputs::check_output_dir(&dir, OUTPUT_FILES, &inputs)?;
    let mut reporter = Reporter::new(quiet);
    let outcome = plan(
        &scenario,
        &PlanOptions {
            seed,
            solver: SolverKind::ActiveSet,
            ..PlanOptions::default()
        },
        &mut |p: Progress| reporter.say(&plan_line(p)),
    );
    reporter.finish_line();
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let plan_path = dir.join("plan.json");
    let plan_json = outcome.to_json(&scenario);
    let text = serde_json::to_string_pretty(&plan_json).map_err(|e| e.to_string())?;
    std::fs::write(&plan_path, text).map_err(|e| format!("{}: {e}", plan_path.display()))?;
    if !outcome.feasible {
        let why = outcome.failure.map(|f| f.to_string()).unwrap_or_default();
        print_lines(&[
            format!("scenario   {} ({})", scenario.name, path.display()),
            format!("result     INFEASIBLE: {why}"),
            format!("plan       {}", plan_path.display()),
        ]);
        return Ok(RunStatus::Infeasible);
    }
    let planned = format!(
        "plan       {:.3} s over {} stances, planned in {:.3} s (seed {})",
        outcome.total,
        scenario.stance_count(),
        outcome.wall_s,
        outcome.seed
    );
    let exec = ExecutionPlan::from_outcome(scenario, &outcome).map_err(|e| e.to_string())?;
    let defaults = SimOptions::default();
    let calibration = mcdcm_sim::CalibrationOptions::with_enabled(calibrate);
    // A push's times are run times: with the calibration the plan ends its duration later.
    let settle_time = push.map_or(defaults.settle_time, |p| {
        defaults
            .settle_time
            .max(p.end() + AFTER_PUSH - exec.total - calibration.duration())
    });
    let options = SimOptions {
        gains: BalanceGains::with_k_xi(k_xi),
        settle_time,
        push,
        model_error,
        retime: mcdcm_sim::RetimeOptions {
            enabled: retime,
            ..defaults.retime
        },
        calibration,
        ..defaults
    };
    let tty = reporter.is_terminal();
    let mut on_step = |t: f64, t_end: f64| {
        // On a terminal the bar follows every report; in a log, a line per simulated second
        // and the last one.
        if tty || (t * 1000.0).round() as u64 % 1000 == 0 || t >= t_end {
            reporter.say(&simulate_line(t, t_end, 40));
        }
    };
    let mcap_path = dir.join("run.mcap");
    if let Some(robot) = &tree_robot {
        let mut recorder = match mcap {
            Some(scene_rate) => {
                let plan_value = serde_json::to_value(&plan_json).map_err(|e| e.to_string())?;
                let record = RecordOptions {
                    scene_rate,
                    ..RecordOptions::default()
                };
                let shape = mcdcm_record::TreeShape::of(robot);
                Some(
                    McapRecorder::create_tree(&mcap_path, &exec, &plan_value, shape, &record)
                        .map_err(|e| e.to_string())?,
                )
            }
            None => None,
        };
        let result = mcdcm_sim::run_tree_with(
            exec,
            options,
            robot,
            mcdcm_plant::TreeWorldSettings::default(),
            RunOutput {
                dir: Some(&dir),
                keep_samples: true,
            },
            &mut on_step,
            &mut |sample, q| match recorder.as_mut() {
                Some(r) => r.write_tree(sample, q).map_err(|e| e.to_string()),
                None => Ok(()),
            },
        )
        .map_err(|e| e.to_string())?;
        let stats = recorder.map(|r| r.finish()).transpose();
        let mcap_line = recording_line(
            stats.map_err(|e| e.to_string())?,
            &mcap_path,
            "; the robot drawn as its bodies' inertia boxes",
        );
        reporter.finish_line();
        let pngs = draw_plots(&plan_json, &result, &dir)?;
        let s = &result.summary;
        let mut lines = summary_lines(path, &planned, s, &dir);
        lines.insert(
            1,
            format!(
                "robot      {} ({}, its own URDF tree)",
                robot.name,
                robot.description.display()
            ),
        );
        lines.push(format!("plots      {}", pngs.join(", ")));
        lines.push(mcap_line);
        print_lines(&lines);
        return Ok(if s.fallen {
            RunStatus::Fell
        } else {
            RunStatus::Completed
        });
    }
    let mut recorder = if let Some(scene_rate) = mcap {
        let config = plant_config(&exec.scenario.robot);
        let plan_value = serde_json::to_value(&plan_json).map_err(|e| e.to_string())?;
        let record = RecordOptions {
            scene_rate,
            ..RecordOptions::default()
        };
        let rec = McapRecorder::create_with(&mcap_path, &exec, &plan_value, &config, &record)
            .map_err(|e| e.to_string())?;
        Some(BackgroundRecorder::start(rec).map_err(|e| e.to_string())?)
    } else {
        None
    };
    let result = mcdcm_sim::run_with(
        exec,
        options,
        RunOutput {
            dir: Some(&dir),
            keep_samples: true,
        },
        &mut on_step,
        &mut |sample| match recorder.as_mut() {
            Some(r) => r.write(sample).map_err(|e| e.to_string()),
            None => Ok(()),
        },
    )
    .map_err(|e| e.to_string())?;
    let stats = recorder.map(|r| r.finish()).transpose();
    let mcap_line = recording_line(stats.map_err(|e| e.to_string())?, &mcap_path, "");
    reporter.finish_line();
    let pngs = draw_plots(&plan_json, &result, &dir)?;
    let s = &result.summary;
    let mut lines = summary_lines(path, &planned, s, &dir);
    lines.push(format!("plots      {}", pngs.join(", ")));
    lines.push(mcap_line);
    print_lines(&lines);
    Ok(if s.fallen {
        RunStatus::Fell
    } else {
        RunStatus::Completed
    })
}

/// `mcdcm bench --tree-step ROBOT.yaml…`: one rapier step of each robot's own tree, standing on
/// its soles on flat ground at the nominal posture, no torques, 2000 steps of 1 ms from rest,
/// best of 3 runs (µs per step); then one tick of the tree balance controller (a run's gains,
/// `mcdcm_sim::tree_gains`; both feet supporting, the CoM held where it starts) on the states
/// of 2000 steps of that controller standing the robot (µs per tick, best of 3 passes).
pub fn bench_tree_step(robots: &[PathBuf], roots: &[PathBuf]) -> Result<(), String> {
    use mcdcm_control::{ComReference, LimbTask, TreeBalanceController, TreeJointGains, TreeRobot};
    const STEPS: usize = 2000;
    let search = mcdcm_urdf::search_roots(roots);
    let mut lines = vec![format!(
        "mcdcm bench --tree-step: {STEPS} steps of 1 ms from standing, no torques, best of 3; \
         the controller's tick standing (load {})",
        load_average().unwrap_or_else(|| "unknown".into())
    )];
    for path in robots {
        let robot = mcdcm_urdf::load_urdf_robot(path, &search).map_err(|e| e.to_string())?;
        let base = mcdcm_sim::standing_base(&robot, &robot.nominal, 0.0);
        let new_plant = || -> Result<mcdcm_plant::TreePlant, String> {
            let mut plant = mcdcm_sim::tree_plant(
                &robot,
                &mcdcm_plant::Environment::default(),
                mcdcm_plant::TreeWorldSettings::default(),
            )
            .map_err(|e| e.to_string())?;
            plant
                .set_configuration(&base, &robot.nominal)
                .map_err(|e| e.to_string())?;
            Ok(plant)
        };
        let tau = vec![0.0; robot.tree.joint_count()];
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let mut plant = new_plant()?;
            let start = std::time::Instant::now();
            for _ in 0..STEPS {
                plant.step(&tau, 1e-3).map_err(|e| e.to_string())?;
            }
            best = best.min(start.elapsed().as_secs_f64() / STEPS as f64);
        }
        // The controller standing the robot: record the states, then time the ticks alone.
        let b = (robot
            .tree
            .com(&robot.tree.body_poses(&base, &robot.nominal))
            .z
            / robot.gravity)
            .sqrt();
        let gains = mcdcm_sim::tree_gains(&robot, BalanceGains::default(), b, 1e-3);
        let mut controller = TreeBalanceController::new(
            TreeRobot::from_urdf(&robot),
            gains,
            TreeJointGains::default(),
        )
        .map_err(|e| e.to_string())?;
        for (l, ee) in robot.end_effectors.iter().enumerate().take(2) {
            let limits = mcdcm_control::end_effector_limits(ee);
            controller
                .set_limb_task(l, LimbTask::Contact { limits, scale: 1.0 })
                .map_err(|e| e.to_string())?;
        }
        let reference = ComReference::constant(
            robot
                .tree
                .com(&robot.tree.body_poses(&base, &robot.nominal)),
        );
        let mut plant = new_plant()?;
        let mut measured = mcdcm_control::TreeMeasured::at_rest(base, robot.nominal.clone());
        let mut states = Vec::with_capacity(STEPS);
        for _ in 0..STEPS {
            mcdcm_sim::measure(&plant, &mut measured);
            let tau = controller.tick(&measured, &reference).to_vec();
            plant.step(&tau, 1e-3).map_err(|e| e.to_string())?;
            states.push(measured.clone());
        }
        let mut tick = f64::INFINITY;
        let mut checksum = 0.0;
        for _ in 0..3 {
            let mut c = controller.clone();
            let start = std::time::Instant::now();
            for s in &states {
                checksum += c.tick(s, &reference)[0];
            }
            tick = tick.min(start.elapsed().as_secs_f64() / STEPS as f64);
        }
        std::hint::black_box(checksum);
        lines.push(format!(
            "tree step  {}: {} bodies, {} joints: {:.1} µs per step; controller tick {:.1} µs",
            robot.name,
            robot.tree.bodies.len(),
            robot.tree.joint_count(),
            best * 1e6,
            tick * 1e6
        ));
    }
    print_lines(&lines);
    Ok(())
}

/// Loads the robot description of `--urdf-robot` and checks that `scenario`'s robot model is
/// its derived one (the same total mass to 10⁻⁹ relative).
pub(crate) fn load_tree_robot(
    u: &UrdfRun,
    scenario: &Scenario,
) -> Result<mcdcm_urdf::UrdfRobot, String> {
    if u.description
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
    {
        return Err(format!(
            "--urdf-robot {}: needs a robot description (YAML with a `urdf` key naming this \
             URDF, its base link and its four end effectors; docs/urdf-robots.md), not the URDF itself",
            u.description.display()
        ));
    }
    let roots = mcdcm_urdf::search_roots(&u.roots);
    let robot = mcdcm_urdf::load_urdf_robot(&u.description, &roots).map_err(|e| e.to_string())?;
    let (tree_mass, model_mass) = (robot.tree.mass(), scenario.robot.mass);
    if ((tree_mass - model_mass) / tree_mass).abs() > 1e-9 {
        return Err(format!(
            "--urdf-robot {}: its tree weighs {tree_mass} kg but the scenario's robot model {model_mass} kg; \
             plan with its derived model (mcdcm robot {} --derive MODEL.yaml)",
            u.description.display(),
            u.description.display()
        ));
    }
    Ok(robot)
}

/// The summary's `recording` line: the MCAP file and its size (`drawn` appended to the
/// Foxglove hint), or that none was written.
fn recording_line(stats: Option<mcdcm_record::RecordStats>, path: &Path, drawn: &str) -> String {
    match stats {
        Some(stats) => format!(
            "recording  {} ({:.1} MB, open it in Foxglove{drawn})",
            path.display(),
            stats.file_bytes as f64 / 1e6
        ),
        None => "recording  none (--no-mcap)".to_string(),
    }
}

fn opt(v: Option<f64>, scale: f64, unit: &str) -> String {
    v.map_or_else(|| "n/a".to_string(), |v| format!("{:.2} {unit}", v * scale))
}

fn summary_lines(path: &Path, planned: &str, s: &Summary, dir: &Path) -> Vec<String> {
    vec![
        format!("scenario   {} ({})", s.scenario, path.display()),
        planned.to_string(),
        format!(
            "simulated  {:.3} s in {:.2} s wall clock ({:.1}x real time), {} ticks of {} ms",
            s.simulated_s,
            s.wall_s,
            s.real_time_factor,
            s.ticks,
            s.dt_s * 1e3
        ),
        match s.fall_time_s {
            Some(t) => format!("result     FELL at t = {t:.3} s"),
            None => "result     completed, not fallen".to_string(),
        },
        format!(
            "CoM error  rms {:.2} mm, max {:.2} mm, final {:.2} mm",
            s.com_rms_m * 1e3,
            s.com_max_m * 1e3,
            s.final_com_error_m * 1e3
        ),
        format!(
            "torso      max tilt {:.2} deg; slip feet {:.2} mm, hands {:.2} mm",
            s.max_torso_tilt_deg,
            s.max_foot_slip_m * 1e3,
            s.max_hand_slip_m * 1e3
        ),
        format!(
            "contacts   timing error {} ({} events, {} missed); swing clearance {}; max force / f_z,max {:.2}",
            opt(s.contact_timing_error_s, 1e3, "ms"),
            s.contact_events_planned,
            s.contact_events_missed,
            opt(s.min_swing_clearance_m, 1e3, "mm"),
            s.max_contact_force_ratio
        ),
        format!(
            "clock      {}",
            if s.retiming.holds == 0 {
                "on plan (no wait at a lift-off)".to_string()
            } else {
                format!(
                    "waited {:.3} s in {} hold(s) before lift-offs for the DCM (summary.json retiming)",
                    s.retiming.delay_s, s.retiming.holds
                )
            }
        ),
        format!(
            "results    {}/summary.json, {}/trajectory.csv, {}/plan.json",
            dir.display(),
            dir.display(),
            dir.display()
        ),
    ]
}

#[allow(clippy::print_stdout)]
fn print_lines(lines: &[String]) {
    let mut text = lines.join("\n");
    text.push('\n');
    let _ = std::io::stdout().write_all(text.as_bytes());
}

/// How the bench's closed loop records.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Recording {
    /// Not at all.
    Off,
    /// `McapRecorder::write` after every tick, on the loop's thread.
    Caller,
    /// `BackgroundRecorder::write` after every tick: the sample queued to the encoder thread.
    Worker,
}

/// CPU time of this process so far, all its threads (exited ones included), in s, from
/// `/proc/self/stat` (utime + stime at USER_HZ = 100, so to 10 ms); `None` off Linux.
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i)?.parse::<f64>().ok();
    Some((ticks(11)? + ticks(12)?) / 100.0)
}

/// CPU time of the calling thread so far, in s, to the nanosecond: the first field of
/// `/proc/thread-self/schedstat` (time on a CPU, ns); `None` off Linux.
fn thread_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    Some(stat.split_whitespace().next()?.parse::<f64>().ok()? * 1e-9)
}

/// What [`timed_run`] measured.
struct Timing {
    /// Wall time of the loop (recording included, finishing the file excluded), s.
    wall: f64,
    /// CPU time of the loop's own thread over the loop (recording included when it is on
    /// that thread), s.
    cpu_loop: Option<f64>,
    /// CPU time of every thread over the loop and the finishing of the file, s (10 ms steps).
    cpu_all: Option<f64>,
    /// Wall time inside the recorder's `write` calls, s (each call between two
    /// `Instant::now()`, interleaved with the ticks, so load changes hit both alike).
    in_write: f64,
}

/// What [`ticks_timed`] hands each sample to: a recorder's `write`.
type SampleSink<'a> = &'a mut dyn FnMut(&Sample) -> Result<(), RecordError>;

/// Runs `sim` to its end, handing each sample to `write` if given; returns the wall time of
/// the loop, the CPU time of this thread over it, and the wall time inside `write` (each call
/// between two `Instant::now()`), all in s.
fn ticks_timed(
    sim: &mut ClosedLoop,
    mut write: Option<SampleSink<'_>>,
) -> Result<(f64, Option<f64>, f64), String> {
    let cpu0 = thread_cpu_seconds();
    let start = std::time::Instant::now();
    let mut in_write = 0.0;
    while !sim.finished() {
        let sample = sim.step().map_err(|e| e.to_string())?;
        if let Some(write) = write.as_mut() {
            let t0 = std::time::Instant::now();
            write(sample).map_err(|e| e.to_string())?;
            in_write += t0.elapsed().as_secs_f64();
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let cpu = cpu0.zip(thread_cpu_seconds()).map(|(a, b)| b - a);
    Ok((wall, cpu, in_write))
}

/// One closed-loop run of `exec` to its end, recording as `mode` to `mcap`.
fn timed_run(
    exec: &ExecutionPlan,
    plan_value: &serde_json::Value,
    mode: Recording,
    mcap: &Path,
) -> Result<(Timing, ClosedLoop), String> {
    let mut sim =
        ClosedLoop::new(exec.clone(), SimOptions::default()).map_err(|e| e.to_string())?;
    let config = sim.plant().config().clone();
    let create =
        || McapRecorder::create(mcap, exec, plan_value, &config).map_err(|e| e.to_string());
    let cpu_start = process_cpu_seconds();
    let (wall, cpu_loop, in_write) = match mode {
        Recording::Off => ticks_timed(&mut sim, None)?,
        Recording::Caller => {
            let mut rec = create()?;
            let timed = ticks_timed(&mut sim, Some(&mut |s| rec.write(s)))?;
            rec.finish().map_err(|e| e.to_string())?;
            timed
        }
        Recording::Worker => {
            let mut rec = BackgroundRecorder::start(create()?).map_err(|e| e.to_string())?;
            let timed = ticks_timed(&mut sim, Some(&mut |s| rec.write(s)))?;
            rec.finish().map_err(|e| e.to_string())?;
            timed
        }
    };
    let cpu_all = cpu_start.zip(process_cpu_seconds()).map(|(a, b)| b - a);
    Ok((
        Timing {
            wall,
            cpu_loop,
            cpu_all,
            in_write,
        },
        sim,
    ))
}

/// `secs` after 1970-01-01 00:00 UTC as "YYYY-MM-DD HH:MM" (the proleptic Gregorian calendar,
/// days to a date by the civil-from-days algorithm).
fn utc_time(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let (hour, minute) = ((secs % 86_400) / 3600, (secs % 3600) / 60);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02} {hour:02}:{minute:02}")
}

/// The 1-minute load average, if the system tells it.
fn load_average() -> Option<String> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    text.split_whitespace().next().map(str::to_string)
}

/// Recording's targets in `mcdcm bench`: the encoder on the loop's own thread may cost it at
/// most this share of CPU time (the worst case: no core free for a worker) …
const RECORD_CPU_TARGET: f64 = 0.05;
/// … and the encoder on its worker thread at most this share of wall time.
const RECORD_WALL_TARGET: f64 = 0.02;

/// `mcdcm bench`'s closed-loop part: each scenario planned, then run closed loop on the plant
/// with the default options, one thread; real-time factor = simulated / wall-clock time of the
/// ticks (plant step, controller, schedule, metrics), best of five runs. The same loop also
/// runs recording every tick to MCAP (default `RecordOptions`: signal channels per tick, the 3D
/// scene at 50 Hz, its trails at 25 Hz) with the encoder on the loop's thread and on a worker
/// thread; the three kinds of run alternate (order rotated each round), so load changes hit
/// them alike, and the slowdowns compare the best of each: the CPU time of the loop's own
/// thread (to the nanosecond; with the encoder on it, what recording costs when no core is
/// free for a worker) against [`RECORD_CPU_TARGET`], and the wall time with the worker against
/// [`RECORD_WALL_TARGET`]. Printed with the load average before and after.
#[allow(clippy::print_stdout)]
pub fn bench_closed_loop(scenarios: &[Scenario]) -> Result<(), String> {
    const ROUNDS: usize = 5;
    let started = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    println!(
        "closed loop on the rapier plant (1 kHz, default gains), one thread, best of {ROUNDS} runs \
         (started {} UTC, load average {}):",
        utc_time(started),
        load_average().unwrap_or_else(|| "unknown".into())
    );
    println!(
        "{:<11} {:>10} {:>8} {:>9} {:>9} {:>12} {:>10}  target",
        "scenario", "simulated", "ticks", "wall s", "µs/tick", "plant µs", "real time"
    );
    let load_before = load_average();
    let mut recording = Vec::new();
    let mcap = std::env::temp_dir().join(format!("mcdcm-bench-{}.mcap", std::process::id()));
    for scenario in scenarios {
        let outcome = plan(scenario, &PlanOptions::default(), &mut |_| {});
        let exec =
            ExecutionPlan::from_outcome(scenario.clone(), &outcome).map_err(|e| e.to_string())?;
        let plan_value =
            serde_json::to_value(outcome.to_json(scenario)).map_err(|e| e.to_string())?;
        let modes = [Recording::Off, Recording::Caller, Recording::Worker];
        // Best wall, loop-thread CPU and all-thread CPU of each mode, and each run's share of
        // the loop's time spent in the recorder's write (in_write / the rest of the loop).
        let mut best = [[f64::INFINITY; 3]; 3];
        let mut shares: [Vec<f64>; 3] = Default::default();
        let mut ticks = 0;
        let mut fallen = false;
        let mut plant = 0.0;
        for round in 0..ROUNDS {
            for i in 0..modes.len() {
                let m = (i + round) % modes.len();
                let (timing, sim) = timed_run(&exec, &plan_value, modes[m], &mcap)?;
                if modes[m] == Recording::Off {
                    if timing.wall < best[m][0] {
                        plant = sim.plant_seconds();
                    }
                    ticks = sim.ticks();
                    fallen = sim.fallen();
                }
                best[m][0] = best[m][0].min(timing.wall);
                best[m][1] = best[m][1].min(timing.cpu_loop.unwrap_or(f64::NAN));
                best[m][2] = best[m][2].min(timing.cpu_all.unwrap_or(f64::NAN));
                shares[m].push(timing.in_write / (timing.wall - timing.in_write));
            }
        }
        let _ = std::fs::remove_file(&mcap);
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let share = [0.0, median(&mut shares[1]), median(&mut shares[2])];
        recording.push((scenario.name.clone(), best, share));
        let simulated = ticks as f64 * SimOptions::default().dt;
        let wall = best[0][0];
        let factor = simulated / wall;
        println!(
            "{:<11} {:>9.3}s {:>8} {:>9.3} {:>9.1} {:>12.1} {:>9.2}x  {}{}",
            scenario.name,
            simulated,
            ticks,
            wall,
            wall / ticks as f64 * 1e6,
            plant / ticks as f64 * 1e6,
            factor,
            if factor >= 3.0 {
                "≥ 3x met"
            } else {
                "≥ 3x NOT met"
            },
            if fallen { " (fell)" } else { "" }
        );
    }
    println!(
        "\nthe same loop recording every tick to MCAP (default options: signals per tick, 3D scene \
         at {} Hz), runs alternating, {ROUNDS} of each.\n\
         in write: the time inside the recorder's write calls over the rest of the loop, timed \
         around each call (interleaved with the ticks, so load hits both alike), median of the \
         runs; the target's measure. best-of: the best run against the plain loop's best (the \
         spread of the plain loop's own runs shows in the worker's loop-thread CPU, which does \
         almost nothing more):",
        mcdcm_record::DEFAULT_SCENE_RATE
    );
    println!(
        "{:<11} {:>9} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "",
        "plain",
        "encoder on",
        "loop thread",
        "encoder on",
        "worker",
        "worker loop",
        "worker all"
    );
    println!(
        "{:<11} {:>9} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "scenario",
        "wall s",
        "loop: write",
        "best-of CPU",
        "worker: write",
        "best-of wall",
        "best-of CPU",
        "best-of CPU"
    );
    let pct = |a: f64, b: f64| 100.0 * (a / b - 1.0);
    let verdict = |share: f64, target: f64, what: &str| {
        if share <= target {
            format!("{what} ≤ {:.0} % met", 100.0 * target)
        } else {
            format!("{what} ≤ {:.0} % NOT met", 100.0 * target)
        }
    };
    for (name, [plain, caller, worker], [_, caller_share, worker_share]) in recording {
        println!(
            "{:<11} {:>9.3} {:>+11.2}% {:>+11.2}% {:>+11.2}% {:>+11.2}% {:>+11.2}% {:>+11.1}%",
            name,
            plain[0],
            100.0 * caller_share,
            pct(caller[1], plain[1]),
            100.0 * worker_share,
            pct(worker[0], plain[0]),
            pct(worker[1], plain[1]),
            pct(worker[2], plain[2]),
        );
        println!(
            "{:<11} {}; {}",
            "",
            verdict(
                caller_share,
                RECORD_CPU_TARGET,
                "encoder on the loop's thread"
            ),
            verdict(worker_share, RECORD_WALL_TARGET, "wall with the worker"),
        );
    }
    if let (Some(before), Some(after)) = (load_before, load_average()) {
        println!("load average (1 min): {before} before, {after} after");
    }
    bench_rollback(scenarios)?;
    bench_mass_matrix(scenarios)?;
    Ok(())
}

/// `mcdcm bench`'s check of the patched rapier (`third_party/rapier3d-f64/PATCHED.md`): the
/// first 3 s of each scenario's closed loop with rapier's released dense mass-matrix assembly
/// and with the patched one (each link's ancestor joints only), runs alternating, best of 3
/// each; the plant's time per step, their ratio, and whether the two runs' states (plant and
/// metrics, every tick) are bitwise the same.
#[allow(clippy::print_stdout)]
fn bench_mass_matrix(scenarios: &[Scenario]) -> Result<(), String> {
    const ROUNDS: usize = 3;
    const TICKS: u64 = 3000;
    println!(
        "\nrapier's multibody mass matrix, released dense assembly vs patched (ancestor joints \
         only), first {} s of the closed loop, runs alternating, best of {ROUNDS}:",
        TICKS as f64 * SimOptions::default().dt
    );
    println!(
        "{:<11} {:>14} {:>14} {:>9}  same motion",
        "scenario", "dense µs/step", "patched µs/step", "speed-up"
    );
    let err = |e: mcdcm_sim::SimError| e.to_string();
    for scenario in scenarios {
        let exec = planned(scenario)?;
        let mut best = [f64::INFINITY; 2];
        let mut traces: [Vec<u64>; 2] = [Vec::new(), Vec::new()];
        let mut ticks = 0;
        for round in 0..ROUNDS {
            for i in 0..2 {
                let dense = (i + round) % 2 == 0;
                let mut sim = ClosedLoop::new(exec.clone(), SimOptions::default()).map_err(err)?;
                sim.plant_mut().set_dense_mass_matrix(dense);
                let mut trace = Vec::new();
                while sim.ticks() < TICKS && !sim.finished() {
                    sim.step().map_err(err)?;
                    let p = sim.plant();
                    let pose = p.base_pose();
                    trace.extend(
                        pose.translation
                            .vector
                            .iter()
                            .chain(pose.rotation.coords.iter())
                            .chain(p.joint_positions().iter())
                            .chain(p.joint_velocities().iter())
                            .map(|x| x.to_bits()),
                    );
                }
                ticks = sim.ticks();
                let m = usize::from(!dense);
                best[m] = best[m].min(sim.plant_seconds());
                traces[m] = trace;
            }
        }
        let per = |s: f64| s / ticks.max(1) as f64 * 1e6;
        println!(
            "{:<11} {:>14.1} {:>15.1} {:>8.2}x  {}",
            scenario.name,
            per(best[0]),
            per(best[1]),
            best[0] / best[1],
            if traces[0] == traces[1] {
                format!("bitwise ({ticks} ticks)")
            } else {
                "DIFFERENT".to_string()
            }
        );
    }
    if let Some(load) = load_average() {
        println!("load average (1 min): {load}");
    }
    Ok(())
}

/// The scenario planned with the default options, as the closed loop executes it.
fn planned(scenario: &Scenario) -> Result<ExecutionPlan, String> {
    let outcome = plan(scenario, &PlanOptions::default(), &mut |_| {});
    ExecutionPlan::from_outcome(scenario.clone(), &outcome).map_err(|e| e.to_string())
}

/// `mcdcm bench`'s rollback cost: the closed loop of each scenario that runs past 7.2 s, with
/// the FMU's [`mcdcm_sim::Checkpoints`] (a copy every 200 ticks, one at each FMU state), run to
/// t = 7 s; there a state is taken (a checkpoint), one 1 ms step is run, and the loop goes back
/// to the state — what an importer rolling back one step asks of the FMU — best of 20. Also the
/// same without the state's checkpoint (from the periodic copy 199 ticks back, the worst case)
/// and the replay from tick 0 that a restore cost before checkpoints.
#[allow(clippy::print_stdout)]
fn bench_rollback(scenarios: &[Scenario]) -> Result<(), String> {
    println!("\nrolling the closed loop back one 1 ms step at t = 7 s (FMU state restore):");
    println!(
        "{:<11} {:>13} {:>18} {:>16}  target",
        "scenario", "rollback ms", "periodic only ms", "from tick 0 s"
    );
    let err = |e: mcdcm_sim::SimError| e.to_string();
    for scenario in scenarios {
        let exec = planned(scenario)?;
        let mut sim = ClosedLoop::new(exec, SimOptions::default()).map_err(err)?;
        let at = (7.0 / sim.options().dt).round() as u64;
        if sim.total_ticks() <= at + 200 {
            println!("{:<11} (the run ends before 7.2 s)", scenario.name);
            continue;
        }
        let mut store = mcdcm_sim::Checkpoints::default();
        let start = std::time::Instant::now();
        while sim.ticks() < at {
            sim.step().map_err(err)?;
            store.offer(&sim);
        }
        let from_zero = start.elapsed().as_secs_f64();
        // The worst restore without the state's own copy: 199 ticks after a periodic one.
        let mut periodic = f64::INFINITY;
        for _ in 0..3 {
            let start = std::time::Instant::now();
            let mut back = store.latest_up_to(at - 1).ok_or("no checkpoint")?;
            while back.ticks() < at - 1 {
                back.step().map_err(err)?;
            }
            periodic = periodic.min(start.elapsed().as_secs_f64());
        }
        store.save(&sim); // fmi2GetFMUstate at 7 s
        let mut rollback = f64::INFINITY;
        for _ in 0..20 {
            let mut ahead = sim.clone();
            ahead.step().map_err(err)?; // the step to be undone
            let start = std::time::Instant::now();
            let back = store.latest_up_to(at).ok_or("no checkpoint")?;
            rollback = rollback.min(start.elapsed().as_secs_f64());
            if back.ticks() != at {
                return Err(format!("checkpoint at {} ticks, not {at}", back.ticks()));
            }
        }
        println!(
            "{:<11} {:>13.3} {:>18.1} {:>16.3}  {}",
            scenario.name,
            rollback * 1e3,
            periodic * 1e3,
            from_zero,
            if rollback <= 5e-3 {
                "≤ 5 ms met"
            } else {
                "≤ 5 ms NOT met"
            }
        );
    }
    Ok(())
}

/// The plan preview, top view and tracking plots of a run, into `dir`; returns their paths.
fn draw_plots(
    plan: &mcdcm_planner::PlanJson,
    result: &mcdcm_sim::RunResult,
    dir: &Path,
) -> Result<Vec<String>, String> {
    let preview = dir.join("plan_preview.png");
    let top = dir.join("top_view.png");
    let track = dir.join("tracking.png");
    mcdcm_plot::plan_preview(plan, &preview).map_err(|e| e.to_string())?;
    mcdcm_plot::top_view(plan, &top).map_err(|e| e.to_string())?;
    mcdcm_plot::tracking(&tracking_data(plan, result), &track).map_err(|e| e.to_string())?;
    Ok([preview, top, track]
        .iter()
        .map(|p| p.display().to_string())
        .collect())
}

/// The signals of the tracking plot from a run's samples.
fn tracking_data(
    plan: &mcdcm_planner::PlanJson,
    result: &mcdcm_sim::RunResult,
) -> mcdcm_plot::TrackingData {
    let samples = &result.samples;
    let v3 = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
    let limit = |name: &str| plan.robot.limbs.get(name).map_or(0.0, |l| l.fz_max);
    // Where the run's stance changed, on its own time axis: with the re-timing's waits and the
    // calibration's 4 s the plan's transition times are not the run's.
    let mut stance_start_times = vec![samples.first().map_or(0.0, |s| s.t)];
    stance_start_times.extend(
        samples
            .windows(2)
            .filter(|w| w[1].stance != w[0].stance)
            .map(|w| w[1].t),
    );
    mcdcm_plot::TrackingData {
        name: plan.scenario.clone(),
        t: samples.iter().map(|s| s.t).collect(),
        com_ref: samples.iter().map(|s| v3(&s.com_ref)).collect(),
        com_meas: samples.iter().map(|s| v3(&s.com_true)).collect(),
        dcm_ref: samples.iter().map(|s| v3(&s.dcm_ref)).collect(),
        dcm_meas: samples.iter().map(|s| v3(&s.dcm)).collect(),
        normal_force: std::array::from_fn(|l| samples.iter().map(|s| s.normal_force[l]).collect()),
        normal_force_limit: mcdcm_plot::LIMBS.map(limit),
        tau: samples.iter().map(|s| s.tau).collect(),
        stance_start_times,
        fall_time: result.summary.fall_time_s,
        com_offset_estimate: samples.iter().map(|s| v3(&s.com_offset_estimate)).collect(),
        com_shift: samples.iter().map(|s| v3(&s.com_shift)).collect(),
        force_estimate: samples.iter().map(|s| v3(&s.force_estimate)).collect(),
    }
}

/// `mcdcm plot PLAN.json`: the plan preview and the top view into `out` (default: the plan
/// file's folder).
pub fn plot_plan(plan_path: &Path, out: Option<PathBuf>) -> Result<(), String> {
    let plan = mcdcm_plot::load_plan(plan_path).map_err(|e| e.to_string())?;
    let dir = out.unwrap_or_else(|| {
        plan_path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
    });
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    // The same names as `mcdcm run` writes.
    let preview = dir.join("plan_preview.png");
    let top = dir.join("top_view.png");
    mcdcm_plot::plan_preview(&plan, &preview).map_err(|e| e.to_string())?;
    mcdcm_plot::top_view(&plan, &top).map_err(|e| e.to_string())?;
    print_lines(&[
        format!("plan preview  {}", preview.display()),
        format!("top view      {}", top.display()),
    ]);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::utc_time;

    #[test]
    fn utc_times_of_known_instants() {
        // `date -u -d @SECS '+%F %H:%M'`.
        assert_eq!(utc_time(0), "1970-01-01 00:00");
        assert_eq!(utc_time(951_782_400), "2000-02-29 00:00");
        assert_eq!(utc_time(1_798_060_500), "2026-12-23 21:15");
        assert_eq!(utc_time(4_107_542_399), "2100-02-28 23:59");
    }
}
