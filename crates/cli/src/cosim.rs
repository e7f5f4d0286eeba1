//! `mcdcm cosim SYSTEM.ssp`: the co-simulation master of `mcdcm-cosim` on the command line,
//! with progress on stderr, the run's summary, and its line in `mcdcm bench`.

use std::path::{Path, PathBuf};

use mcdcm_cosim::{Outcome, Report, Scheme, Settings, System};

use crate::progress::{Reporter, simulate_line};

/// How a co-simulation ended.
pub enum CosimStatus {
    /// Reached the stop time.
    Completed,
    /// An FMU discarded a step or a stop-on signal turned true (results written).
    Ended,
}

/// What the command line asks of a run.
pub struct CosimRequest {
    /// The SSP (zip or unpacked directory).
    pub system: PathBuf,
    /// `--stop`.
    pub stop: Option<f64>,
    /// `--step`.
    pub step: Option<f64>,
    /// `--out` (default out/cosim).
    pub out: Option<PathBuf>,
    /// Gauss–Seidel or Jacobi.
    pub scheme: Scheme,
    /// `--param COMPONENT.NAME=VALUE`.
    pub params: Vec<String>,
    /// `--stop-on COMPONENT.VARIABLE`.
    pub stop_on: Vec<String>,
    /// `--record COMPONENT.VARIABLE` or `COMPONENT.PREFIX*`.
    pub record: Vec<String>,
    /// No progress messages.
    pub quiet: bool,
}

/// Loads the system and applies the `--param` overrides.
fn load(path: &Path, params: &[String]) -> Result<System, String> {
    let mut system = System::load(path).map_err(|e| e.to_string())?;
    for p in params {
        system.set_param(p).map_err(|e| e.to_string())?;
    }
    Ok(system)
}

fn scheme_name(s: Scheme) -> &'static str {
    match s {
        Scheme::GaussSeidel => "Gauss-Seidel",
        Scheme::Jacobi => "Jacobi",
    }
}

/// The cost lines of a run's report.
pub fn cost_line(r: &Report) -> String {
    let n = r.steps.max(1) as f64;
    let total = r.total.as_secs_f64();
    let inside = r.do_step.as_secs_f64();
    let get_set = r.get_set.as_secs_f64();
    let by: Vec<String> = r
        .get_set_by_component
        .iter()
        .map(|(c, d)| format!("{c} {:.1}", d.as_secs_f64() / n * 1e6))
        .collect();
    format!(
        "{} steps of {} s in {:.3} s wall: {:.1} µs per step inside fmi2DoStep, {:.1} µs master \
         (gets, sets, results row) = {:.1} % of a step, of which {:.1} µs inside the FMUs' \
         get/set calls ({}) and {:.1} µs ({:.1} %) the master's own bookkeeping and row; {:.2}x \
         real time",
        r.steps,
        r.h,
        total,
        inside / n * 1e6,
        (total - inside).max(0.0) / n * 1e6,
        100.0 * r.master_share(),
        get_set / n * 1e6,
        by.join(", "),
        (total - inside - get_set).max(0.0) / n * 1e6,
        100.0 * r.bookkeeping_share(),
        r.real_time_factor()
    )
}

/// Runs `mcdcm cosim`.
pub fn run_cosim(req: &CosimRequest) -> Result<CosimStatus, String> {
    let system = load(&req.system, &req.params)?;
    let settings = Settings {
        stop: req.stop,
        step: req.step,
        scheme: req.scheme,
        stop_on: req.stop_on.clone(),
        record: req.record.clone(),
        ..Settings::default()
    };
    let out = req
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/cosim"));
    let mut reporter = Reporter::new(req.quiet);
    let width = if reporter.is_terminal() { 30 } else { 20 };
    let mut last_shown = f64::NEG_INFINITY;
    let tty = reporter.is_terminal();
    let report = mcdcm_cosim::run_to_dir(&system, &settings, &out, &mut |t, end| {
        // On a terminal every report; otherwise one line per simulated second.
        if tty || t - last_shown >= 1.0 || t >= end {
            reporter.say(&simulate_line(t, end, width));
            last_shown = t;
        }
    });
    reporter.finish_line();
    let report = report.map_err(|e| e.to_string())?;
    if !req.quiet {
        eprintln!(
            "cosim: {} ({}, order {}), t = {} .. {:.6} s, {} initialization passes{}",
            system.name,
            scheme_name(req.scheme),
            report.order,
            report.start,
            report.start + report.steps as f64 * report.h,
            report.init_passes,
            if report.delayed.is_empty() {
                String::new()
            } else {
                format!(
                    "; algebraic loop cut, delayed: {}",
                    report.delayed.join(", ")
                )
            }
        );
        eprintln!("cosim: {}", cost_line(&report));
        eprintln!("cosim: wrote {}", out.join(mcdcm_cosim::RESULTS).display());
    }
    match report.outcome {
        Outcome::Completed => Ok(CosimStatus::Completed),
        Outcome::Discarded {
            component,
            time,
            log,
        } => {
            eprintln!(
                "cosim: component `{component}` discarded the step at t = {time} s; the run ends there{}",
                if log.is_empty() {
                    String::new()
                } else {
                    format!(": {}", log.join("; "))
                }
            );
            Ok(CosimStatus::Ended)
        }
        Outcome::Stopped { signal, time } => {
            eprintln!("cosim: `{signal}` became true at t = {time} s; the run ends there");
            Ok(CosimStatus::Ended)
        }
    }
}

/// `mcdcm bench --cosim SYSTEM`: three Gauss–Seidel runs of the system (results written to a
/// temporary directory, so the CSV is part of the cost), as the closed loop's bench takes the
/// best of three: each run's real-time factor, and for the fastest its cost per step and the
/// master's own share of a step (outside every FMU call; also shown with the FMUs' get/set).
#[allow(clippy::print_stdout)]
pub fn bench_cosim(path: &Path, params: &[String]) -> Result<(), String> {
    const RUNS: usize = 3;
    let system = load(path, params)?;
    let dir = std::env::temp_dir().join(format!("mcdcm-bench-cosim-{}", std::process::id()));
    let load_before = load_average();
    let mut reports = Vec::with_capacity(RUNS);
    for _ in 0..RUNS {
        let report = mcdcm_cosim::run_to_dir(&system, &Settings::default(), &dir, &mut |_, _| {});
        let _ = std::fs::remove_dir_all(&dir);
        reports.push(report.map_err(|e| e.to_string())?);
    }
    let factors: Vec<String> = reports
        .iter()
        .map(|r| format!("{:.2}x", r.real_time_factor()))
        .collect();
    let best = reports
        .iter()
        .max_by(|a, b| a.real_time_factor().total_cmp(&b.real_time_factor()))
        .ok_or("no run")?;
    // The master's own cost is the time outside every FMU call. The FMUs' get/set calls are
    // theirs: the controller computes its feedthrough outputs (the control law) when its torques
    // are got, after the sensors are set, as FMI 2.0 allows.
    let share = best.bookkeeping_share();
    let rtf = best.real_time_factor();
    println!(
        "\nco-simulation {} (mcdcm cosim, Gauss-Seidel, order {}), {RUNS} runs: {} real time; \
         load average {} before, {} after; the fastest:",
        path.display(),
        best.order,
        factors.join(", "),
        load_before,
        load_average()
    );
    println!("{}", cost_line(best));
    println!(
        "targets: master's own cost (outside every FMU call) ≤ 10 % of a step {} ({:.1} %; \
         {:.1} % with the FMUs' get/set calls, where the controller computes its torques), \
         ≥ 3x real time {}{}",
        if share <= 0.10 { "met" } else { "NOT met" },
        100.0 * share,
        100.0 * best.master_share(),
        if rtf >= 3.0 { "met" } else { "NOT met" },
        match &best.outcome {
            Outcome::Completed => String::new(),
            other => format!(" (ended early: {other:?})"),
        }
    );
    Ok(())
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|t| t.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "unknown".to_string())
}
