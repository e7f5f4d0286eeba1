//! `mcdcm`: plan dynamic multi-contact motions with the DCM from the command line.
//!
//! Exit codes: 0 success (feasible plan; for `run`, executed without a fall), 2 the scenario is
//! infeasible (the plan file is still written, with `feasible: false` and the failure), 3 (`run`)
//! the robot fell (the results are still written), 1 bad input or I/O error (nothing written),
//! including a malformed command line (clap's usage errors, which clap itself would end with 2);
//! `--help` and `--version` exit 0.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

use mcdcm_planner::{PlanOptions, PlanOutcome, Scenario, SolverKind};
use mcdcm_script::{Params, load_any};

mod capture;
mod cosim;
mod export;
mod outputs;
mod progress;
mod robot;
mod run;

#[derive(Parser)]
#[command(
    name = "mcdcm",
    version,
    about = "Dynamic multi-contact motions with the DCM"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plan a scenario: find segment durations and contact transition times (Sec. V).
    Plan {
        /// Scenario file (YAML, possibly naming a `script:`) or Rhai script (.rhai).
        scenario: PathBuf,
        /// Script parameter NAME=VALUE (repeatable); read by the script's `param(NAME, default)`.
        #[arg(long = "param", value_name = "NAME=VALUE", value_parser = parse_param)]
        params: Vec<(String, String)>,
        /// Seed of the randomized search (default: the scenario's `seed`).
        #[arg(long, allow_negative_numbers = true)]
        seed: Option<u64>,
        /// Where to write the plan JSON (default: out/NAME.plan.json, NAME the scenario name).
        #[arg(long)]
        json: Option<PathBuf>,
        /// Wrench QP solver.
        #[arg(long, value_enum, default_value_t = Solver::ActiveSet)]
        solver: Solver,
        /// Starts of the search, each from its own seed; the shortest feasible plan is kept
        /// (default: the scenario's `planner.starts`, 2 unless set).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1000))]
        starts: Option<u64>,
        /// Threads the starts run on (default: the machine's cores); the plan does not depend
        /// on it.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=256))]
        threads: Option<u64>,
        /// How far Algorithm 2 goes (default: the scenario's `planner.improve_mode`,
        /// fixed-point unless set).
        #[arg(long, value_enum)]
        improve_mode: Option<Improve>,
        /// No progress messages.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Plan a scenario, then execute it closed loop on the built-in rapier TORO until 1 s after
    /// the plan ends; write DIR/plan.json, DIR/summary.json, DIR/trajectory.csv, DIR/run.mcap
    /// (for Foxglove) and three PNG plots.
    Run {
        /// Scenario file (YAML, possibly naming a `script:`) or Rhai script (.rhai).
        scenario: PathBuf,
        /// Script parameter NAME=VALUE (repeatable).
        #[arg(long = "param", value_name = "NAME=VALUE", value_parser = parse_param)]
        params: Vec<(String, String)>,
        /// Seed of the randomized search (default: the scenario's `seed`).
        #[arg(long, allow_negative_numbers = true)]
        seed: Option<u64>,
        /// Output folder (default: out/NAME, NAME the scenario name).
        #[arg(long)]
        out: Option<PathBuf>,
        /// DCM gain K_ξ of (7), (13), (14), in 1/s, > 0 (default: the paper's 0.3 1/s).
        #[arg(long, default_value_t = mcdcm_sim::DEFAULT_K_XI, allow_negative_numbers = true)]
        k_xi: f64,
        /// Push the torso: a force (FX, FY[, FZ]) in N, world axes, from time T (s from the
        /// start of the run: plan time, or plan time + 4 s with --calibrate) for DURATION s
        /// (e.g. 7.2,150,0,0.1 is a 15 N·s push; FZ is 0 when left out), each component within
        /// ±10⁴ N; the run then lasts at least until 5 s after the push.
        #[arg(long, value_name = "T,FX,FY[,FZ],DURATION", value_parser = run::parse_push, allow_negative_numbers = true)]
        push: Option<mcdcm_sim::Push>,
        /// Coulomb friction μ of every contact of the simulated robot (feet, hands and every
        /// environment object), in (0, 2]; the planner and controller keep their model.
        #[arg(long, value_name = "MU", default_value_t = mcdcm_plant::ModelError::default().friction, value_parser = run::parse_friction, allow_negative_numbers = true)]
        friction: f64,
        /// Factor on every body's mass and inertia of the simulated robot, in [0.5, 2]; the
        /// planner and controller keep their model.
        #[arg(long, value_name = "S", default_value_t = 1.0, value_parser = run::parse_mass_scale, allow_negative_numbers = true)]
        mass_scale: f64,
        /// Shift of the simulated robot's torso centre of mass in the torso frame (m), each
        /// component within ±0.1 m; the planner and controller keep their model.
        #[arg(long, value_name = "X,Y,Z", value_parser = run::parse_com_offset, allow_negative_numbers = true)]
        com_offset: Option<[f64; 3]>,
        /// Run the plan on its own clock: never wait before a lift-off for the measured DCM
        /// (the re-timing of docs/run-format.md is on by default).
        #[arg(long)]
        no_retime: bool,
        /// Start with the standing calibration: 4 s in which the torso bows 4° forward and back
        /// while the robot stands, so that a CoM offset along the torso's z axis (which no
        /// moment of an upright robot reveals) is estimated and carried; the plan then starts
        /// at 4 s, and --push times count from the start of the run (docs/run-format.md).
        /// With --urdf-robot the robot's base link bows.
        #[arg(long)]
        calibrate: bool,
        /// Do not write DIR/run.mcap (the Foxglove recording).
        #[arg(long)]
        no_mcap: bool,
        /// Rate of the 3D scene (`/tf`, `/scene`) in DIR/run.mcap (Hz); the signal channels
        /// get every tick.
        #[arg(long, value_name = "HZ", default_value_t = mcdcm_record::DEFAULT_SCENE_RATE)]
        scene_rate: f64,
        /// Execute on this humanoid's own URDF tree instead of the built-in TORO plant: a robot
        /// description (YAML with a `urdf` key) whose derived planning model the scenario uses
        /// (its mass must match); docs/urdf-robots.md.
        #[arg(long, value_name = "FILE")]
        urdf_robot: Option<PathBuf>,
        /// A folder to look for that robot's URDF in (repeatable; before MCDCM_ROBOT_PATH).
        #[arg(long = "robot-path", value_name = "DIR")]
        robot_path: Vec<PathBuf>,
        /// No progress messages.
        #[arg(long, short)]
        quiet: bool,
    },
    /// The largest push impulse each planned stance absorbs without a new contact:
    /// J_max(t, u) = (m / b) s_max, s_max the largest s with the VRP ν = ξ_d(t) + s u feasible
    /// under the controller's contact limits; prints a table, writes JSON (docs/capture-format.md).
    Capture {
        /// Scenario file (YAML, possibly naming a `script:`) or Rhai script (.rhai).
        scenario: PathBuf,
        /// Script parameter NAME=VALUE (repeatable).
        #[arg(long = "param", value_name = "NAME=VALUE", value_parser = parse_param)]
        params: Vec<(String, String)>,
        /// Seed of the randomized search (default: the scenario's `seed`).
        #[arg(long, allow_negative_numbers = true)]
        seed: Option<u64>,
        /// Plan time in s, in [0, total] (repeatable, or comma-separated; default: the middle of
        /// each stance's fixed VRP segment).
        #[arg(
            long = "t",
            value_name = "T",
            value_delimiter = ',',
            allow_negative_numbers = true
        )]
        times: Vec<f64>,
        /// Number of horizontal directions, 360°·k/N from +x towards +y, 1 … 360.
        #[arg(
            long,
            default_value_t = 8,
            value_name = "N",
            allow_negative_numbers = true
        )]
        directions: i64,
        /// Where to write the capture JSON (default: out/NAME.capture.json).
        #[arg(long)]
        json: Option<PathBuf>,
        /// Use the contact margins of this URDF robot's tree controller (`mcdcm run
        /// --urdf-robot`'s; its CoP margin is at most a tenth of its narrowest sole): a robot
        /// description whose derived model the scenario uses (its mass must match).
        #[arg(long, value_name = "FILE")]
        urdf_robot: Option<PathBuf>,
        /// A folder to look for that robot's URDF in (repeatable; before MCDCM_ROBOT_PATH).
        #[arg(long = "robot-path", value_name = "DIR")]
        robot_path: Vec<PathBuf>,
        /// No progress messages.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Draw a plan file (from `mcdcm plan` or `mcdcm run`): the plan preview (x, y, z of VRP,
    /// DCM and CoM references with stance bands) and the top view of the stances, as PNG.
    Plot {
        /// The plan JSON.
        plan: PathBuf,
        /// Output folder (default: the plan file's folder).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write the plant's TORO as MJCF (MuJoCo: robot, the scenario's environment, a motor per
    /// joint, the keyframe `init` with the posture the closed loop starts from) and URDF; the
    /// scenario is planned for that posture (docs/robot-export.md).
    Export {
        /// Scenario file (YAML, possibly naming a `script:`) or Rhai script (.rhai).
        scenario: PathBuf,
        /// Script parameter NAME=VALUE (repeatable).
        #[arg(long = "param", value_name = "NAME=VALUE", value_parser = parse_param)]
        params: Vec<(String, String)>,
        /// Seed of the randomized search (default: the scenario's `seed`).
        #[arg(long, allow_negative_numbers = true)]
        seed: Option<u64>,
        /// Where to write the MJCF file.
        #[arg(long, value_name = "PATH")]
        mjcf: PathBuf,
        /// Where to write the URDF file.
        #[arg(long, value_name = "PATH")]
        urdf: Option<PathBuf>,
        /// Tests: write the rapier plant's mass, CoM, gravity torques and joint-space mass
        /// matrix at seeded random configurations as JSON.
        #[arg(long, value_name = "PATH", hide = true)]
        dynamics_json: Option<PathBuf>,
        /// Tests: number of configurations in --dynamics-json.
        #[arg(long, default_value_t = 100, hide = true)]
        dynamics_samples: usize,
        /// Tests: seed of the configurations in --dynamics-json.
        #[arg(long, default_value_t = 1, hide = true)]
        dynamics_seed: u64,
        /// Export this humanoid's own URDF tree instead of TORO (a robot description whose
        /// derived planning model the scenario uses): its MJCF with the scenario's environment,
        /// only the soles and palms touching it, keyframe `init` where the plan starts
        /// (docs/urdf-robots.md)
        #[arg(long, value_name = "FILE")]
        urdf_robot: Option<PathBuf>,
        /// A folder to look for that robot's URDF in (repeatable; before MCDCM_ROBOT_PATH)
        #[arg(long = "robot-path", value_name = "DIR")]
        robot_path: Vec<PathBuf>,
        /// No progress messages.
        #[arg(long, short)]
        quiet: bool,
    },
    /// A humanoid from its URDF: read a robot description with a `urdf` key (or a bare URDF),
    /// print the tree it builds, its mass and CoM at the nominal posture, each limb's chain,
    /// root and contact frame relative to the CoM, and the posture-controlled joints
    /// (docs/urdf-robots.md).
    Robot {
        /// Robot description (YAML with a `urdf` key) or a URDF file (.urdf).
        robot: PathBuf,
        /// A folder to look for the URDF in (repeatable; before MCDCM_ROBOT_PATH).
        #[arg(long = "robot-path", value_name = "DIR")]
        robot_path: Vec<PathBuf>,
        /// The floating base of a bare URDF (default: its root link).
        #[arg(long, value_name = "LINK")]
        base_link: Option<String>,
        /// Write the derived planning model (a robot file in robots/toro.yaml's format).
        #[arg(long, value_name = "PATH")]
        derive: Option<PathBuf>,
        /// Write the robot's tree as MJCF (MuJoCo: bodies, joints, collision primitives, a
        /// motor per joint, a ground plane).
        #[arg(long, value_name = "PATH")]
        mjcf: Option<PathBuf>,
        /// Tests: write the tree's mass, CoM, gravity and mass matrix at seeded random
        /// configurations as JSON.
        #[arg(long, value_name = "PATH", hide = true)]
        dynamics_json: Option<PathBuf>,
        /// Tests: number of configurations in --dynamics-json.
        #[arg(long, default_value_t = 100, hide = true)]
        dynamics_samples: usize,
        /// Tests: seed of the configurations in --dynamics-json.
        #[arg(long, default_value_t = 1, hide = true)]
        dynamics_seed: u64,
        /// Tests: --dynamics-json from rapier's multibody built from the tree.
        #[arg(long, hide = true)]
        dynamics_rapier: bool,
    },
    /// Benchmark the planner and the closed loop: the scenarios planned with both wrench solvers
    /// in one run, the per-sample check, then the closed loop's real-time factor and the cost of
    /// recording it.
    Bench {
        /// Scenarios to plan (default: scenarios/step_over.yaml and scenarios/wall_lean.yaml).
        scenarios: Vec<PathBuf>,
        /// Passes over each plan's samples when timing the per-sample check.
        #[arg(long, default_value_t = 20, allow_negative_numbers = true)]
        repeats: usize,
        /// Only the closed-loop real-time factor (skip the planner and its clarabel reference).
        #[arg(long)]
        closed_loop_only: bool,
        /// Candidates of each active-set plan checked again with clarabel, verdict by verdict
        /// (the last ones, closest to the final plan).
        #[arg(long, default_value_t = 8)]
        replay: usize,
        /// Also co-simulate this SSP with `mcdcm cosim` (Gauss-Seidel) after the closed loop,
        /// three times: the real-time factors and the master's own share of a step, in the
        /// same run.
        #[arg(long, value_name = "SYSTEM.ssp")]
        cosim: Option<PathBuf>,
        /// A --param COMPONENT.NAME=VALUE for the --cosim system (repeatable).
        #[arg(long = "cosim-param", value_name = "COMPONENT.NAME=VALUE")]
        cosim_params: Vec<String>,
        /// Only time one rapier step of this URDF robot's own tree (repeatable): standing on
        /// its soles at the nominal posture, no torques, 2000 steps of 1 ms, best of 3
        /// (`tests/fmu/bench_tree_step.py` puts MuJoCo's mj_step on its MJCF beside it).
        #[arg(long = "tree-step", value_name = "ROBOT.yaml")]
        tree_step: Vec<PathBuf>,
        /// A folder to look for the --tree-step robots' URDFs in (repeatable).
        #[arg(long = "robot-path", value_name = "DIR")]
        robot_path: Vec<PathBuf>,
    },
    /// Co-simulate an SSP of FMI 2.0 co-simulation FMUs with a fixed step: initialize until the
    /// connections settle, step Gauss-Seidel in the order of the FMUs' output dependencies (or
    /// Jacobi), write DIR/results.csv (time and every connected signal).
    Cosim {
        /// The system: an .ssp archive or the directory it unpacks to.
        system: PathBuf,
        /// Stop time in s (default: the SSD's DefaultExperiment, else the FMUs').
        #[arg(long, allow_negative_numbers = true)]
        stop: Option<f64>,
        /// Communication step in s (default: the FMUs' DefaultExperiment stepSize, else 0.001).
        #[arg(long, allow_negative_numbers = true)]
        step: Option<f64>,
        /// Output folder (default: out/cosim).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Gauss-Seidel: each input at t_k from its source at t_k, in dependency order; Jacobi:
        /// every FMU steps on the values of the previous communication point.
        #[arg(long, value_enum, default_value_t = CosimOrder::GaussSeidel)]
        order: CosimOrder,
        /// Set a parameter or input of a component, COMPONENT.NAME=VALUE (repeatable; over the
        /// SSD's value).
        #[arg(long = "param", value_name = "COMPONENT.NAME=VALUE")]
        params: Vec<String>,
        /// End the run (exit 3, results written) once this output is true / non-zero,
        /// COMPONENT.VARIABLE (repeatable).
        #[arg(long = "stop-on", value_name = "COMPONENT.VARIABLE")]
        stop_on: Vec<String>,
        /// Also record this output in results.csv, COMPONENT.VARIABLE, or COMPONENT.PREFIX* for
        /// every output whose name starts with PREFIX (repeatable).
        #[arg(long = "record", value_name = "COMPONENT.VARIABLE")]
        record: Vec<String>,
        /// No progress messages.
        #[arg(long, short)]
        quiet: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum CosimOrder {
    /// Inputs at t_k from their sources at t_k, components in dependency order.
    GaussSeidel,
    /// Every FMU steps on the values of the previous communication point.
    Jacobi,
}

#[derive(Clone, Copy, ValueEnum)]
enum Improve {
    /// One pass of Algorithm 2, as in the paper.
    Paper,
    /// Passes and transfers between neighbouring segments until nothing shortens.
    FixedPoint,
}

#[derive(Clone, Copy, ValueEnum)]
enum Solver {
    /// The clarabel interior-point reference.
    Clarabel,
    /// The dense dual active-set solver.
    ActiveSet,
}

/// Parses the command line; a usage error prints clap's message and ends with status 1 (2 means
/// "infeasible"), `--help` and `--version` print to stdout and end with 0.
fn parse_cli() -> Result<Cli, ExitCode> {
    use clap::error::ErrorKind;
    match Cli::try_parse() {
        Ok(cli) => Ok(cli),
        Err(e) => {
            let code = match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => ExitCode::SUCCESS,
                _ => ExitCode::from(1),
            };
            // clap writes help and version to stdout, usage errors (and the help shown for a
            // bare `mcdcm`) to stderr.
            let _ = e.print();
            Err(code)
        }
    }
}

fn main() -> ExitCode {
    let cli = match parse_cli() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    match cli.command {
        Command::Plan {
            scenario,
            params,
            seed,
            json,
            solver,
            starts,
            threads,
            improve_mode,
            quiet,
        } => {
            let improve_mode = improve_mode.map(|m| match m {
                Improve::Paper => mcdcm_planner::ImproveMode::Paper,
                Improve::FixedPoint => mcdcm_planner::ImproveMode::FixedPoint,
            });
            let solver = match solver {
                Solver::Clarabel => SolverKind::Clarabel,
                Solver::ActiveSet => SolverKind::ActiveSet,
            };
            let params: Params = params.into_iter().collect();
            let options = PlanOptions {
                seed,
                solver,
                starts: starts.map(|n| n as usize),
                threads: threads.map(|n| n as usize),
            };
            match run_plan(&scenario, &params, options, improve_mode, json, quiet) {
                Ok(true) => ExitCode::SUCCESS,
                Ok(false) => ExitCode::from(2),
                Err(msg) => {
                    eprintln!("error: {msg}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Run {
            scenario,
            params,
            seed,
            out,
            k_xi,
            push,
            friction,
            mass_scale,
            com_offset,
            no_retime,
            calibrate,
            no_mcap,
            scene_rate,
            urdf_robot,
            robot_path,
            quiet,
        } => {
            let params: Params = params.into_iter().collect();
            let urdf = urdf_robot.map(|description| run::UrdfRun {
                description,
                roots: robot_path,
            });
            let model_error = mcdcm_plant::ModelError {
                friction,
                mass_scale,
                com_offset: nalgebra::Vector3::from(com_offset.unwrap_or([0.0; 3])),
            };
            match run::run_scenario(
                &scenario,
                &params,
                seed,
                out,
                k_xi,
                push,
                model_error,
                !no_retime,
                calibrate,
                (!no_mcap).then_some(scene_rate),
                urdf.as_ref(),
                quiet,
            ) {
                Ok(run::RunStatus::Completed) => ExitCode::SUCCESS,
                Ok(run::RunStatus::Infeasible) => ExitCode::from(2),
                Ok(run::RunStatus::Fell) => ExitCode::from(3),
                Err(msg) => {
                    eprintln!("error: {msg}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Capture {
            scenario,
            params,
            seed,
            times,
            directions,
            json,
            urdf_robot,
            robot_path,
            quiet,
        } => {
            if urdf_robot.is_none() && !robot_path.is_empty() {
                eprintln!("error: --robot-path needs --urdf-robot");
                return ExitCode::from(1);
            }
            let request = capture::CaptureRequest {
                scenario,
                params: params.into_iter().collect(),
                seed,
                times,
                directions,
                urdf_robot: urdf_robot.map(|description| run::UrdfRun {
                    description,
                    roots: robot_path,
                }),
                json,
                quiet,
            };
            match capture::run_capture(&request) {
                Ok(capture::CaptureStatus::Written) => ExitCode::SUCCESS,
                Ok(capture::CaptureStatus::Infeasible) => ExitCode::from(2),
                Err(msg) => {
                    eprintln!("error: {msg}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Plot { plan, out } => match run::plot_plan(&plan, out) {
            Ok(()) => ExitCode::SUCCESS,
            Err(msg) => {
                eprintln!("error: {msg}");
                ExitCode::from(1)
            }
        },
        Command::Export {
            scenario,
            params,
            seed,
            mjcf,
            urdf,
            dynamics_json,
            dynamics_samples,
            dynamics_seed,
            urdf_robot,
            robot_path,
            quiet,
        } => {
            let params: Params = params.into_iter().collect();
            let request = export::ExportRequest {
                mjcf,
                urdf,
                dynamics: dynamics_json,
                samples: dynamics_samples,
                sample_seed: dynamics_seed,
                urdf_robot: urdf_robot.map(|description| run::UrdfRun {
                    description,
                    roots: robot_path,
                }),
            };
            match export::run_export(&scenario, &params, seed, &request, quiet) {
                Ok(export::ExportStatus::Written) => ExitCode::SUCCESS,
                Ok(export::ExportStatus::Infeasible(why)) => {
                    eprintln!(
                        "error: infeasible plan, so no initial posture; nothing written: {why}"
                    );
                    ExitCode::from(2)
                }
                Err(msg) => {
                    eprintln!("error: {msg}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Robot {
            robot,
            robot_path,
            base_link,
            derive,
            mjcf,
            dynamics_json,
            dynamics_samples,
            dynamics_seed,
            dynamics_rapier,
        } => {
            let request = robot::RobotRequest {
                rapier: dynamics_rapier,
                path: robot,
                roots: robot_path,
                base_link,
                derive,
                mjcf,
                dynamics: dynamics_json,
                samples: dynamics_samples,
                seed: dynamics_seed,
            };
            match robot::run_robot(&request) {
                Ok(table) => {
                    let _ = std::io::stdout().write_all(table.as_bytes());
                    ExitCode::SUCCESS
                }
                Err(msg) => {
                    eprintln!("error: {msg}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Bench {
            tree_step,
            robot_path,
            ..
        } if !tree_step.is_empty() => match run::bench_tree_step(&tree_step, &robot_path) {
            Ok(()) => ExitCode::SUCCESS,
            Err(msg) => {
                eprintln!("error: {msg}");
                ExitCode::from(1)
            }
        },
        Command::Bench {
            scenarios,
            repeats,
            closed_loop_only,
            replay,
            cosim,
            cosim_params,
            ..
        } => match run_bench(&scenarios, repeats, closed_loop_only, replay).and_then(|()| {
            cosim
                .as_deref()
                .map_or(Ok(()), |p| cosim::bench_cosim(p, &cosim_params))
        }) {
            Ok(()) => ExitCode::SUCCESS,
            Err(msg) => {
                eprintln!("error: {msg}");
                ExitCode::from(1)
            }
        },
        Command::Cosim {
            system,
            stop,
            step,
            out,
            order,
            params,
            stop_on,
            record,
            quiet,
        } => {
            let request = cosim::CosimRequest {
                system,
                stop,
                step,
                out,
                scheme: match order {
                    CosimOrder::GaussSeidel => mcdcm_cosim::Scheme::GaussSeidel,
                    CosimOrder::Jacobi => mcdcm_cosim::Scheme::Jacobi,
                },
                params,
                stop_on,
                record,
                quiet,
            };
            match cosim::run_cosim(&request) {
                Ok(cosim::CosimStatus::Completed) => ExitCode::SUCCESS,
                Ok(cosim::CosimStatus::Ended) => ExitCode::from(3),
                Err(msg) => {
                    eprintln!("error: {msg}");
                    ExitCode::from(1)
                }
            }
        }
    }
}

/// Planning runs per scenario and margin in `mcdcm bench`; the fastest is reported.
const PLAN_REPEATS: usize = 3;

#[allow(clippy::print_stdout)]
fn run_bench(
    paths: &[PathBuf],
    repeats: usize,
    closed_loop_only: bool,
    replay: usize,
) -> Result<(), String> {
    use mcdcm_planner::bench::{plan_run, replay_with_clarabel, sample_check_cost};
    let default = [
        PathBuf::from("scenarios/step_over.yaml"),
        PathBuf::from("scenarios/wall_lean.yaml"),
    ];
    let paths = if paths.is_empty() {
        &default[..]
    } else {
        paths
    };
    let mut scenarios = Vec::new();
    for p in paths {
        scenarios.push(load_any(p, &Params::new()).map_err(|e| e.to_string())?);
    }
    if closed_loop_only {
        return run::bench_closed_loop(&scenarios);
    }
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!(
        "mcdcm bench: wall clock, planning times best of {PLAN_REPEATS} runs on {cores} cores \
         (load average {}); the paper planned step_over in 0.345 s + 2.764 s to 7.92 s\n",
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    println!(
        "{:<11} {:<11} {:>7} {:>7} {:>7} {:>10} {:>10} {:>10} {:>9} {:>10} {:>9} {:>9} {:>7}",
        "scenario",
        "solver",
        "margin",
        "starts",
        "threads",
        "initial s",
        "improve s",
        "wall s",
        "QPs",
        "certified",
        "µs/QP",
        "duration",
        "paper"
    );
    let mut finals = Vec::new();
    for s in &scenarios {
        let mut zero_scenario = s.clone();
        zero_scenario.params.margin = 0.0;
        // Best of PLAN_REPEATS runs each, alternating, so all see the same load; every run
        // must give the same plan (determinism, whatever the thread count).
        let mut best: [Option<mcdcm_planner::bench::PlanRun>; 3] = [None, None, None];
        let cases = [(s, None), (s, Some(1)), (&zero_scenario, Some(1))];
        for i in 0..PLAN_REPEATS {
            eprintln!(
                "planning {} with active-set (run {}/{PLAN_REPEATS}) ...",
                s.name,
                i + 1
            );
            for (k, &(scenario, threads)) in cases.iter().enumerate() {
                let r = plan_run(scenario, SolverKind::ActiveSet, threads);
                // The margin-0 plan is another problem's; the two with the margin must agree.
                let reference = if k < 2 { &best[0] } else { &best[2] };
                if let Some(b) = reference {
                    if b.outcome.durations != r.outcome.durations {
                        return Err(format!("{}: two runs gave different plans", s.name));
                    }
                }
                if best[k]
                    .as_ref()
                    .is_none_or(|b| r.planning_s() < b.planning_s())
                {
                    best[k] = Some(r);
                }
            }
        }
        let [fast, one, zero] = best.map(|r| r.expect("one run"));
        let paper = if s.name == "step_over" { "7.92s" } else { "" };
        for (r, margin) in [
            (&fast, s.params.margin),
            (&one, s.params.margin),
            (&zero, 0.0),
        ] {
            let us_per_qp = if r.outcome.threads == 1 {
                format!("{:.2}", r.us_per_qp())
            } else {
                "-".to_string()
            };
            println!(
                "{:<11} {:<11} {:>5.1}mm {:>7} {:>7} {:>10.4} {:>10.4} {:>10.4} {:>9} {:>10} {:>9} {:>8.3}s {:>7}",
                r.scenario,
                r.outcome.solver,
                1e3 * margin,
                r.outcome.starts.len(),
                r.outcome.threads,
                r.outcome.initial_s,
                r.outcome.improve_s,
                r.planning_s(),
                r.outcome.qp_count,
                r.outcome.certified,
                us_per_qp,
                r.outcome.total,
                paper
            );
        }
        println!(
            "{:<11} one planning call: {:.3} s on {} threads, {:.3} s on one ({} starts; target for \
             step_over ≤ 0.5 s on the 2-core machine: {})",
            s.name,
            fast.planning_s(),
            fast.outcome.threads,
            one.planning_s(),
            fast.outcome.starts.len(),
            if fast.planning_s() <= 0.5 {
                "met"
            } else {
                "NOT met"
            }
        );
        if s.params.margin > 0.0 {
            println!(
                "{:<11} ratio margin {:.1} mm / margin 0: {:.2}x (planning time on one thread, this run)",
                s.name,
                1e3 * s.params.margin,
                one.planning_s() / zero.planning_s()
            );
        }
        eprintln!(
            "checking the last {replay} candidates of {} with clarabel (the reference; slow) ...",
            s.name
        );
        let r = replay_with_clarabel(s, &fast, replay);
        println!(
            "{:<11} clarabel replay of candidates {}..{} of {} ({} rejected): {}; {} QPs in {:.2} s",
            s.name,
            r.first + 1,
            r.candidates,
            r.candidates,
            r.rejected,
            match r.first_difference {
                None => "identical verdicts".to_string(),
                Some(i) => format!("DIFFERENT verdict at candidate {}", i + 1),
            },
            r.qp_count,
            r.seconds
        );
        println!(
            "{:<11} wrench checks per stance (margin {:.1} mm): checks / rejected / corners / \
             certified (plain, corrected, Newton, interpolated) / refuted / QPs (warm active set \
             confirmed, failed)",
            s.name,
            1e3 * s.params.margin
        );
        for (i, st) in fast.stats.stances.iter().enumerate() {
            println!(
                "  σ{:<2} {:>8} {:>6} {:>9} {:>9} ({:>7}, {:>7}, {:>7}, {:>8}) {:>5} {:>7} ({:>6}, {:>5})",
                i + 1,
                st.checks,
                st.rejected,
                st.corners,
                st.certified(),
                st.plain.iter().sum::<u64>(),
                st.corrected.iter().sum::<u64>(),
                st.newton,
                st.interpolated,
                st.refuted,
                st.qps,
                st.qps_reused,
                st.qps_failed
            );
        }
        println!();
        finals.push(fast.outcome);
    }
    println!("per-sample dynamic check on the final plan (µs per sample, mean over all samples):");
    println!(
        "{:<11} {:>6} {:>8} {:>12} {:>16} {:>12}",
        "scenario", "max K", "samples", "fast path", "active-set QP", "clarabel QP"
    );
    let mut margin_lines = Vec::new();
    for (s, mut plan) in scenarios.iter().zip(finals) {
        let c = sample_check_cost(s, &plan.durations, repeats);
        println!(
            "{:<11} {:>6} {:>8} {:>12.3} {:>16.3} {:>12.1}",
            c.scenario, c.max_contacts, c.samples, c.fast_us, c.active_set_us, c.clarabel_us
        );
        plan.compute_margins(s, SolverKind::ActiveSet);
        if let (Some((h, t, stance)), Some(m)) = (plan.min_margin(s), &plan.margins) {
            margin_lines.push(format!(
                "{:<11} min {:.1} mm at t = {t:.2} s in σ{}; {} QPs in {:.3} s (not planning time)",
                s.name,
                1e3 * h,
                stance + 1,
                m.qp_count,
                m.seconds
            ));
        }
    }
    println!("\nper-sample margins of the final plan (bisection to 0.01 mm, active-set):");
    for line in margin_lines {
        println!("{line}");
    }
    println!();
    run::bench_closed_loop(&scenarios)
}

fn parse_param(text: &str) -> Result<(String, String), String> {
    mcdcm_script::parse_param(text).map_err(|e| e.to_string())
}

fn run_plan(
    path: &Path,
    params: &Params,
    options: PlanOptions,
    improve_mode: Option<mcdcm_planner::ImproveMode>,
    json: Option<PathBuf>,
    quiet: bool,
) -> Result<bool, String> {
    let solver = options.solver;
    let (mut scenario, inputs) = outputs::load_input(path, params)?;
    if let Some(m) = improve_mode {
        scenario.params.improve_mode = m;
    }
    let json_path =
        json.unwrap_or_else(|| PathBuf::from(format!("out/{}.plan.json", scenario.name)));
    outputs::check_output_file(&json_path, &inputs)?;
    let mut outcome = progress::plan_reported(&scenario, options, quiet);
    outcome.compute_margins(&scenario, solver);
    let plan_json = outcome.to_json(&scenario);
    let text = serde_json::to_string_pretty(&plan_json).map_err(|e| e.to_string())?;
    outputs::write_atomically(&json_path, text.as_bytes())
        .map_err(|e| format!("{}: cannot write: {e}", json_path.display()))?;
    print_summary(&scenario, &outcome, &json_path);
    Ok(outcome.feasible)
}

/// Best, median and worst total of the feasible starts, and how many were feasible; `None` for
/// a single start or when none was feasible.
fn start_spread(o: &PlanOutcome) -> Option<(f64, f64, f64, usize)> {
    if o.starts.len() < 2 {
        return None;
    }
    let mut t: Vec<f64> = o
        .starts
        .iter()
        .filter(|s| s.feasible)
        .map(|s| s.total)
        .collect();
    if t.is_empty() {
        return None;
    }
    t.sort_by(f64::total_cmp);
    let n = t.len();
    let median = if n % 2 == 1 {
        t[n / 2]
    } else {
        0.5 * (t[n / 2 - 1] + t[n / 2])
    };
    Some((t[0], median, t[n - 1], n))
}

#[allow(clippy::print_stdout)]
fn print_summary(scenario: &Scenario, o: &PlanOutcome, json_path: &Path) {
    let mut out = String::new();
    use std::fmt::Write as _;
    let _ = writeln!(
        out,
        "scenario   {} ({})",
        scenario.name,
        scenario.path.display()
    );
    let _ = writeln!(
        out,
        "robot      {} (m = {} kg, b = {:.4} s)",
        scenario.robot.name,
        scenario.robot.mass,
        scenario.robot.time_constant()
    );
    if o.starts.len() > 1 {
        let _ = writeln!(
            out,
            "solver     {}   seed {} (kept start {} of {}, seed {}; {} threads)",
            o.solver,
            o.seed,
            o.kept_start + 1,
            o.starts.len(),
            o.kept_seed,
            o.threads
        );
    } else {
        let _ = writeln!(out, "solver     {}   seed {}", o.solver, o.seed);
    }
    let _ = writeln!(out, "stances    {}", scenario.stances.len());
    for (i, (s, v)) in scenario.stances.iter().zip(&scenario.vrps).enumerate() {
        let names: Vec<String> = s
            .contacts
            .iter()
            .map(|c| format!("{}:{}", c.limb, c.name))
            .collect();
        let how = if scenario.vrp_auto.get(i).copied().unwrap_or(false) {
            "auto "
        } else {
            "given"
        };
        let margin = match scenario.static_margins.get(i).copied().flatten() {
            Some(h) => format!("static margin {:5.1} mm", 1e3 * h),
            None => "not statically held".to_string(),
        };
        let _ = writeln!(
            out,
            "  σ{:<2} vrp ({:6.3} {:6.3} {:6.3}) m {how}  {margin}   {}",
            i + 1,
            v.x,
            v.y,
            v.z,
            names.join(" ")
        );
    }
    let fmt = |d: &[f64]| {
        d.iter()
            .map(|t| format!("{t:.3}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let _ = writeln!(out, "segments   initial  [{}] s", fmt(&o.initial_durations));
    let _ = writeln!(out, "           final    [{}] s", fmt(&o.durations));
    let _ = writeln!(out, "transitions         [{}] s", fmt(&o.transitions));
    let initial_total: f64 = o.initial_durations.iter().sum();
    let _ = writeln!(
        out,
        "duration   initial {initial_total:.3} s -> improved {:.3} s",
        o.total
    );
    if let Some((best, median, worst, feasible)) = start_spread(o) {
        let _ = writeln!(
            out,
            "starts     {} ({feasible} feasible): best {best:.3} s, median {median:.3} s, worst {worst:.3} s",
            o.starts.len()
        );
    }
    let _ = writeln!(
        out,
        "planning   {:.3} s wall; kept start: initial {:.3} s ({} iterations, {} candidates) + \
         improvement {:.3} s ({} checks, {} rounds, {} transfers, {})",
        o.wall_s,
        o.initial_s,
        o.iterations,
        o.evaluations,
        o.improve_s,
        o.improve_checks,
        o.improve_rounds,
        o.transfers,
        scenario.params.improve_mode.name()
    );
    let bound = mcdcm_planner::bound::lower_bound(scenario);
    let known = mcdcm_planner::best_known::best_known(scenario);
    let fixed = scenario.fixed_durations.is_some();
    let known = match &known {
        Some(k) if o.feasible => format!(
            "best known {:.3} s ({}), this plan {:+.1} %",
            k.total,
            k.found_by,
            100.0 * (o.total / k.total - 1.0)
        ),
        Some(k) => format!("best known {:.3} s ({})", k.total, k.found_by),
        None => format!(
            "no best known plan recorded for this problem (fingerprint {})",
            mcdcm_planner::best_known::fingerprint(scenario)
        ),
    };
    if !fixed {
        let _ = writeln!(
            out,
            "yardstick  lower bound {:.3} s (T_min per segment, swings at v_max); {known}",
            bound.total
        );
    }
    let _ = writeln!(out, "QPs        {}", o.qp_count);
    if let (Some((h, t, stance)), Some(m)) = (o.min_margin(scenario), &o.margins) {
        let _ = writeln!(
            out,
            "margin     planned {:.1} mm; min {:.1} mm at t = {t:.2} s in σ{} ({:.3} s to compute)",
            1e3 * scenario.params.margin,
            1e3 * h,
            stance + 1,
            m.seconds
        );
    }
    match &o.failure {
        None => {
            let _ = writeln!(out, "result     feasible");
        }
        Some(f) => {
            let _ = writeln!(out, "result     INFEASIBLE: {f}");
        }
    }
    let _ = writeln!(out, "plan       {}", json_path.display());
    let _ = std::io::stdout().write_all(out.as_bytes());
}
