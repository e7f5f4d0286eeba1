//! `mcdcm run`: plan, then execute closed loop on the built-in plant.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::rc::Rc;

use mcdcm_control::BalanceGains;
use mcdcm_planner::Scenario;
use mcdcm_planner::{PlanOptions, Progress, SolverKind, plan};
use mcdcm_record::{BackgroundRecorder, McapRecorder};
use mcdcm_script::{Params, ScriptOptions, load_any_with};
use mcdcm_sim::{ClosedLoop, ExecutionPlan, RunOutput, SimOptions, Summary, plant_config};

/// How a run ended.
pub enum RunStatus {
    /// Executed to the end without a fall.
    Completed,
    /// No feasible plan (plan.json written).
    Infeasible,
    /// The robot fell (results written).
    Fell,
}

/// Plans `path` and runs it; see the `run` subcommand.
pub fn run_scenario(
    path: &Path,
    params: &Params,
    seed: Option<u64>,
    out: Option<PathBuf>,
    k_xi: f64,
    mcap: bool,
    quiet: bool,
) -> Result<RunStatus, String> {
    if !(k_xi.is_finite() && k_xi > 0.0) {
        return Err(format!("--k-xi {k_xi}: must be a positive number (1/s)"));
    }
    let options = ScriptOptions {
        on_print: Some(Rc::new(|line: &str| eprintln!("{line}"))),
        ..ScriptOptions::default()
    };
    let scenario = load_any_with(path, params, &options).map_err(|e| e.to_string())?;
    let dir = out.unwrap_or_else(|| PathBuf::from(format!("out/{}", scenario.name)));
    let tty = std::io::stderr().is_terminal();
    let say = |line: &str| {
        if quiet {
            return;
        }
        if tty {
            eprint!("\r\x1b[2K{line}");
        } else {
            eprintln!("{line}");
        }
    };
    let mut on_plan = |p: Progress| match p {
        Progress::Search(i, n, best) => say(&format!(
            "plan: search iteration {i}/{n}, fewest infeasible samples {best}"
        )),
        Progress::Improve(j, m) => say(&format!("plan: Algorithm 2, segment {j}/{m}")),
    };
    let outcome = plan(
        &scenario,
        &PlanOptions {
            seed,
            solver: SolverKind::ActiveSet,
        },
        &mut on_plan,
    );
    if tty && !quiet {
        eprintln!();
    }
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
        outcome.initial_s + outcome.improve_s,
        outcome.seed
    );
    let exec = ExecutionPlan::from_outcome(scenario, &outcome).map_err(|e| e.to_string())?;
    let options = SimOptions {
        gains: BalanceGains::with_k_xi(k_xi),
        ..SimOptions::default()
    };
    let width = 40;
    let mut on_step = |t: f64, t_end: f64| {
        if quiet {
            return;
        }
        let f = if t_end > 0.0 {
            (t / t_end).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let filled = (f * width as f64).round() as usize;
        let bar = format!(
            "simulate [{}{}] {:5.1}% t = {t:.2} / {t_end:.2} s",
            "#".repeat(filled),
            " ".repeat(width - filled),
            100.0 * f
        );
        if tty {
            eprint!("\r\x1b[2K{bar}");
        } else if (t * 1000.0).round() as u64 % 1000 == 0 || f >= 1.0 {
            eprintln!("{bar}");
        }
    };
    let mcap_path = dir.join("run.mcap");
    let mut recorder = if mcap {
        let config = plant_config(&exec.scenario.robot);
        let plan_value = serde_json::to_value(&plan_json).map_err(|e| e.to_string())?;
        let rec = McapRecorder::create(&mcap_path, &exec, &plan_value, &config)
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
    let mcap_line = match recorder {
        Some(r) => {
            let stats = r.finish().map_err(|e| e.to_string())?;
            format!(
                "recording  {} ({:.1} MB, open it in Foxglove)",
                mcap_path.display(),
                stats.file_bytes as f64 / 1e6
            )
        }
        None => "recording  none (--no-mcap)".to_string(),
    };
    if tty && !quiet {
        eprintln!();
    }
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

/// `mcdcm bench`'s closed-loop part: each scenario planned, then run closed loop on the plant
/// with the default options, one thread; real-time factor = simulated / wall-clock time of the
/// ticks (plant step, controller, schedule, metrics), best of three runs.
#[allow(clippy::print_stdout)]
pub fn bench_closed_loop(scenarios: &[Scenario]) -> Result<(), String> {
    println!("closed loop on the rapier plant (1 kHz, default gains), one thread, best of 3 runs:");
    println!(
        "{:<11} {:>10} {:>8} {:>9} {:>9} {:>12} {:>10}  target",
        "scenario", "simulated", "ticks", "wall s", "µs/tick", "plant µs", "real time"
    );
    let mut recording = Vec::new();
    for scenario in scenarios {
        let outcome = plan(scenario, &PlanOptions::default(), &mut |_| {});
        let exec =
            ExecutionPlan::from_outcome(scenario.clone(), &outcome).map_err(|e| e.to_string())?;
        let mut best = f64::INFINITY;
        let mut ticks = 0;
        let mut fallen = false;
        let mut plant = 0.0;
        for _ in 0..3 {
            let mut sim =
                ClosedLoop::new(exec.clone(), SimOptions::default()).map_err(|e| e.to_string())?;
            let start = std::time::Instant::now();
            while !sim.finished() {
                sim.step().map_err(|e| e.to_string())?;
            }
            let wall = start.elapsed().as_secs_f64();
            if wall < best {
                best = wall;
                plant = sim.plant_seconds();
            }
            ticks = sim.ticks();
            fallen = sim.fallen();
        }
        // The same loop recording every tick to MCAP (as `mcdcm run` and the FMU's
        // recordPath do): the samples are queued to the encoder thread.
        let mut best_recording = f64::INFINITY;
        let mcap = std::env::temp_dir().join(format!("mcdcm-bench-{}.mcap", std::process::id()));
        let plan_value =
            serde_json::to_value(outcome.to_json(scenario)).map_err(|e| e.to_string())?;
        for _ in 0..3 {
            let mut sim =
                ClosedLoop::new(exec.clone(), SimOptions::default()).map_err(|e| e.to_string())?;
            let config = sim.plant().config().clone();
            let rec = McapRecorder::create(&mcap, &exec, &plan_value, &config)
                .map_err(|e| e.to_string())?;
            let mut rec = BackgroundRecorder::start(rec).map_err(|e| e.to_string())?;
            let start = std::time::Instant::now();
            while !sim.finished() {
                let sample = sim.step().map_err(|e| e.to_string())?;
                rec.write(sample).map_err(|e| e.to_string())?;
            }
            best_recording = best_recording.min(start.elapsed().as_secs_f64());
            rec.finish().map_err(|e| e.to_string())?;
        }
        let _ = std::fs::remove_file(&mcap);
        recording.push((scenario.name.clone(), best, best_recording));
        let simulated = ticks as f64 * SimOptions::default().dt;
        let factor = simulated / best;
        println!(
            "{:<11} {:>9.3}s {:>8} {:>9.3} {:>9.1} {:>12.1} {:>9.2}x  {}{}",
            scenario.name,
            simulated,
            ticks,
            best,
            best / ticks as f64 * 1e6,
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
    println!("\nthe same loop recording every tick to MCAP (encoded on a worker thread):");
    println!(
        "{:<11} {:>12} {:>14} {:>10}  target",
        "scenario", "plain s", "recording s", "slowdown"
    );
    for (name, plain, rec) in recording {
        let slowdown = rec / plain - 1.0;
        println!(
            "{:<11} {:>12.3} {:>14.3} {:>9.1}%  {}",
            name,
            plain,
            rec,
            100.0 * slowdown,
            if slowdown <= 0.10 {
                "≤ 10 % met"
            } else {
                "≤ 10 % NOT met"
            }
        );
    }
    bench_rollback(scenarios)?;
    Ok(())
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
        let outcome = plan(scenario, &PlanOptions::default(), &mut |_| {});
        let exec =
            ExecutionPlan::from_outcome(scenario.clone(), &outcome).map_err(|e| e.to_string())?;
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
    let mut stance_start_times = vec![0.0];
    stance_start_times.extend_from_slice(&plan.transitions);
    mcdcm_plot::TrackingData {
        name: plan.scenario.clone(),
        t: samples.iter().map(|s| s.t).collect(),
        com_ref: samples.iter().map(|s| v3(&s.com_ref)).collect(),
        com_meas: samples.iter().map(|s| v3(&s.com)).collect(),
        dcm_ref: samples.iter().map(|s| v3(&s.dcm_ref)).collect(),
        dcm_meas: samples.iter().map(|s| v3(&s.dcm)).collect(),
        normal_force: std::array::from_fn(|l| samples.iter().map(|s| s.normal_force[l]).collect()),
        normal_force_limit: mcdcm_plot::LIMBS.map(limit),
        tau: samples.iter().map(|s| s.tau).collect(),
        stance_start_times,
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
    let stem = plan_path
        .file_name()
        .and_then(|n| n.to_str())
        .map_or("plan", |n| {
            n.trim_end_matches(".json").trim_end_matches(".plan")
        });
    let preview = dir.join(format!("{stem}.preview.png"));
    let top = dir.join(format!("{stem}.top_view.png"));
    mcdcm_plot::plan_preview(&plan, &preview).map_err(|e| e.to_string())?;
    mcdcm_plot::top_view(&plan, &top).map_err(|e| e.to_string())?;
    print_lines(&[
        format!("plan preview  {}", preview.display()),
        format!("top view      {}", top.display()),
    ]);
    Ok(())
}
