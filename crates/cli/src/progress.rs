//! Progress messages of `mcdcm plan` and `mcdcm run`, on stderr, in one style: `plan: …` for
//! the planner's phases, `simulate: […]` for the closed loop. On a terminal each message
//! replaces the previous one on the same line; otherwise every message is a line of its own,
//! and a message equal to the previous one is not repeated (the closed loop reports its last
//! tick twice when the run ends on a multiple of its reporting period).

use std::io::IsTerminal;

use mcdcm_planner::Progress;

/// Writes progress messages to stderr.
pub struct Reporter {
    quiet: bool,
    tty: bool,
    last: Option<String>,
    /// Whether the cursor stands after a message on a terminal (a newline ends it).
    open: bool,
}

impl Reporter {
    /// A reporter; `quiet` silences it.
    pub fn new(quiet: bool) -> Self {
        Reporter {
            quiet,
            tty: std::io::stderr().is_terminal(),
            last: None,
            open: false,
        }
    }

    /// Whether stderr is a terminal.
    pub fn is_terminal(&self) -> bool {
        self.tty
    }

    /// Shows `line`, unless it equals the previous message.
    pub fn say(&mut self, line: &str) {
        if self.quiet || self.last.as_deref() == Some(line) {
            return;
        }
        if self.tty {
            eprint!("\r\x1b[2K{line}");
            self.open = true;
        } else {
            eprintln!("{line}");
        }
        self.last = Some(line.to_string());
    }

    /// Ends the current terminal line (before a summary or another phase).
    pub fn finish_line(&mut self) {
        if self.open {
            eprintln!();
            self.open = false;
        }
        self.last = None;
    }
}

/// The message of a planner progress report.
pub fn plan_line(p: Progress) -> String {
    match p {
        Progress::Search(i, n, best) => {
            format!("plan: search iteration {i}/{n}, fewest infeasible samples {best}")
        }
        Progress::Improve(j, m) => format!("plan: Algorithm 2, segment {j}/{m}"),
        Progress::Start(k, n, best) => match best {
            Some(t) => format!("plan: start {k}/{n} done, shortest feasible {t:.3} s"),
            None => format!("plan: start {k}/{n} done, none feasible yet"),
        },
    }
}

/// The message of the closed loop at time `t` of `t_end` (s), with a bar of `width` characters.
pub fn simulate_line(t: f64, t_end: f64, width: usize) -> String {
    let f = if t_end > 0.0 {
        (t / t_end).clamp(0.0, 1.0)
    } else {
        1.0
    };
    let filled = ((f * width as f64).round() as usize).min(width);
    format!(
        "simulate: [{}{}] {:5.1}% t = {t:.2} / {t_end:.2} s",
        "#".repeat(filled),
        " ".repeat(width - filled),
        100.0 * f
    )
}

/// Plans `scenario` with `options`, reporting Algorithm 1/2 progress in the one style unless
/// `quiet`.
pub fn plan_reported(
    scenario: &mcdcm_planner::Scenario,
    options: mcdcm_planner::PlanOptions,
    quiet: bool,
) -> mcdcm_planner::PlanOutcome {
    let mut reporter = Reporter::new(quiet);
    let outcome = mcdcm_planner::plan(scenario, &options, &mut |p: Progress| {
        reporter.say(&plan_line(p))
    });
    reporter.finish_line();
    outcome
}
