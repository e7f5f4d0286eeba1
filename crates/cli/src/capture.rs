//! `mcdcm capture`: the largest push impulse J_max(t, u) = (m / b) s_max that each planned
//! stance absorbs without a new contact (`mcdcm_planner::capture`), under the contact limits
//! the whole-body controller uses (`mcdcm_control::conservative_limits` with the default
//! gains, or with `--urdf-robot` the gains `mcdcm run --urdf-robot` gives that robot's tree
//! controller, `mcdcm_sim::tree_gains`: a narrow sole keeps a smaller CoP margin). Plans the
//! scenario as `mcdcm plan` does, prints a table on stdout and writes the capture file
//! (`docs/capture-format.md`).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use mcdcm_control::{BalanceGains, conservative_limits};
use mcdcm_planner::capture::{self, Capture, S_RESOLUTION, S_UPPER};
use mcdcm_planner::capture_json::{
    CAPTURE_FORMAT_VERSION, CaptureJson, CaptureRecordJson, CriterionJson, MarginsJson,
};
use mcdcm_planner::{CapturePoint, PlanOptions, PlanOutcome, Scenario, SolverKind};
use mcdcm_script::Params;

use crate::{outputs, progress};

/// Most directions `--directions` takes (1° apart).
pub const MAX_DIRECTIONS: usize = 360;

/// Most times `--t` takes.
pub const MAX_TIMES: usize = 1000;

/// What `mcdcm capture` was asked.
pub struct CaptureRequest {
    /// Scenario file or script.
    pub scenario: PathBuf,
    /// Script parameters.
    pub params: Params,
    /// Seed of the plan (default: the scenario's).
    pub seed: Option<u64>,
    /// Plan times (s); empty: the middle of each stance's fixed segment.
    pub times: Vec<f64>,
    /// Number of directions, 2π k / n (checked here: 1 … [`MAX_DIRECTIONS`]).
    pub directions: i64,
    /// The URDF robot whose tree controller's margins to use (`None`: TORO's controller).
    pub urdf_robot: Option<crate::run::UrdfRun>,
    /// Where to write the capture file (default out/NAME.capture.json).
    pub json: Option<PathBuf>,
    /// No progress messages.
    pub quiet: bool,
}

/// How a capture ended (bad input is an `Err`).
pub enum CaptureStatus {
    /// Computed and written.
    Written,
    /// The plan is infeasible: reported, the file written without records.
    Infeasible,
}

/// Runs `mcdcm capture`; nothing is written on `Err`.
pub fn run_capture(req: &CaptureRequest) -> Result<CaptureStatus, String> {
    let Some(n_directions) = usize::try_from(req.directions)
        .ok()
        .filter(|n| (1..=MAX_DIRECTIONS).contains(n))
    else {
        return Err(format!(
            "--directions {}: expected 1 … {MAX_DIRECTIONS} (evenly spaced from +x towards +y)",
            req.directions
        ));
    };
    if req.times.len() > MAX_TIMES {
        return Err(format!(
            "--t: {} times given, at most {MAX_TIMES}",
            req.times.len()
        ));
    }
    if let Some(t) = req.times.iter().find(|t| !t.is_finite()) {
        return Err(format!("--t {t}: expected a finite time in s"));
    }
    let (scenario, inputs) = outputs::load_input(&req.scenario, &req.params)?;
    let json_path = req
        .json
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/{}.capture.json", scenario.name)));
    outputs::check_output_file(&json_path, &inputs)?;
    let solver = SolverKind::ActiveSet;
    let options = PlanOptions {
        seed: req.seed,
        solver,
        ..PlanOptions::default()
    };
    let gains = match &req.urdf_robot {
        // The tree controller's gains at `mcdcm run`'s 1 kHz (only the CoP margin changes).
        Some(u) => {
            let robot = crate::run::load_tree_robot(u, &scenario)?;
            let b = scenario.robot.time_constant();
            mcdcm_sim::tree_gains(&robot, BalanceGains::default(), b, 1e-3)
        }
        None => BalanceGains::default(),
    };
    let outcome = progress::plan_reported(&scenario, options, req.quiet);
    let mut file = CaptureJson {
        format: "mcdcm-capture".into(),
        version: CAPTURE_FORMAT_VERSION,
        scenario: scenario.name.clone(),
        seed: outcome.seed,
        feasible: outcome.feasible,
        failure: outcome.failure.as_ref().map(|f| f.to_string()),
        mass: scenario.robot.mass,
        b: scenario.robot.time_constant(),
        total: outcome.total,
        transitions: outcome.transitions.clone(),
        margins: MarginsJson {
            cop_margin: gains.cop_margin,
            friction_scale: gains.friction_scale,
            hand_friction_scale: gains.hand_friction_scale,
            tau_z_scale: gains.tau_z_scale,
        },
        criterion: CriterionJson::new(&scenario.params, "active-set"),
        records: Vec::new(),
    };
    let status = if outcome.feasible {
        let points = capture_points(&scenario, &outcome, req, n_directions, &gains, solver)?;
        file.records = points.iter().map(CaptureRecordJson::from).collect();
        print_table(&scenario, &file, &points);
        CaptureStatus::Written
    } else {
        #[allow(clippy::print_stdout)]
        {
            println!(
                "result     INFEASIBLE: {}",
                file.failure.as_deref().unwrap_or("")
            );
        }
        CaptureStatus::Infeasible
    };
    let text = serde_json::to_string_pretty(&file).map_err(|e| e.to_string())?;
    outputs::write_atomically(&json_path, text.as_bytes())
        .map_err(|e| format!("{}: cannot write: {e}", json_path.display()))?;
    #[allow(clippy::print_stdout)]
    {
        println!("capture    {}", json_path.display());
    }
    Ok(status)
}

/// s_max at every (t, θ) asked of the feasible plan `outcome`; a time outside the plan is an
/// error.
fn capture_points(
    scenario: &Scenario,
    outcome: &PlanOutcome,
    req: &CaptureRequest,
    n_directions: usize,
    gains: &BalanceGains,
    solver: SolverKind,
) -> Result<Vec<CapturePoint>, String> {
    let limits = |limb: mcdcm_robot::Limb, l| conservative_limits(l, gains, !limb.is_foot());
    let mut probe = Capture::new(
        scenario,
        &outcome.durations,
        &outcome.transitions,
        &limits,
        solver,
    )
    .map_err(|e| format!("{}: the plan's trajectory: {e}", scenario.path.display()))?;
    let total = probe.duration();
    let times = if req.times.is_empty() {
        capture::default_times(&outcome.durations)
    } else {
        req.times.clone()
    };
    if let Some(t) = times.iter().find(|&&t| !(0.0..=total).contains(&t)) {
        return Err(format!(
            "--t {t}: outside the plan, [0, {total:.4}] s ({} as planned with seed {})",
            scenario.name, outcome.seed
        ));
    }
    let directions = capture::directions(n_directions);
    if !req.quiet {
        eprintln!(
            "capture: {} times × {} directions, bisection of s on [0, {S_UPPER}] m to {} mm",
            times.len(),
            directions.len(),
            1e3 * S_RESOLUTION
        );
    }
    let mut points = Vec::with_capacity(times.len() * directions.len());
    for &t in &times {
        for &theta in &directions {
            points.push(probe.point(t, theta));
        }
    }
    Ok(points)
}

#[allow(clippy::print_stdout)]
fn print_table(scenario: &Scenario, file: &CaptureJson, points: &[CapturePoint]) {
    let mut out = String::new();
    let m = &file.margins;
    let _ = writeln!(
        out,
        "scenario   {} ({}), seed {}",
        scenario.name,
        scenario.path.display(),
        file.seed
    );
    let _ = writeln!(
        out,
        "robot      {} (m = {} kg, b = {:.4} s); J_max = (m / b) s_max",
        scenario.robot.name, file.mass, file.b
    );
    let _ = writeln!(
        out,
        "limits     the controller's: CoP boxes {:.0} mm in on every side, μ × {} (hands × {} more), τ_z,max × {}",
        1e3 * m.cop_margin,
        m.friction_scale,
        m.hand_friction_scale,
        m.tau_z_scale
    );
    let c = &file.criterion;
    let _ = writeln!(
        out,
        "check      ν = ξ_d(t) + s u at x_d(t): wrench QP ({}) with |w_div| ≤ {} N; s by bisection on [0, {}] m to {} mm",
        c.solver,
        c.w_div_max,
        c.s_upper,
        1e3 * c.s_resolution
    );
    let _ = writeln!(
        out,
        "{:>8}  {:<6} {:>15} {:>10} {:>12}",
        "t (s)", "stance", "direction (deg)", "s_max (m)", "J_max (N·s)"
    );
    for p in points {
        let note = if !p.holds_at_zero {
            "  ν = ξ_d infeasible: s_max = 0"
        } else if p.at_upper {
            "  feasible at s_upper: a lower bound"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "{:>8.3}  σ{:<5} {:>15.1} {:>10.4} {:>12.2}{note}",
            p.t,
            p.stance + 1,
            p.direction.to_degrees(),
            p.s_max,
            p.j_max
        );
    }
    let _ = std::io::stdout().write_all(out.as_bytes());
}
