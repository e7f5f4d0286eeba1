//! Mutation fuzz test of `mcdcm plan`: the shipped scenarios, robot files and scripts, mutated
//! (numbers replaced by extreme or non-finite values, lines dropped, duplicated or swapped,
//! keys and names misspelled, files cut short, imports made cyclic), each planned by the
//! binary in a fresh folder. Every mutant must end with exit status 0 (feasible), 1 (bad input)
//! or 2 (infeasible) within a time limit, with a clean message (no panic, no abort, no stack
//! overflow; a non-empty `error:` on stderr for 1), write nothing on 1, and a plan file whose
//! `feasible` matches the status on 0 and 2.
//!
//! The mutant set is fixed by a seed (our SplitMix64). Environment knobs:
//! `MCDCM_FUZZ_SEED` (default 0x6d63_6463_6d00_0011), `MCDCM_FUZZ_MUTANTS` (default 1000),
//! `MCDCM_FUZZ_ONLY` (one mutant index, to reproduce a failure), `MCDCM_FUZZ_JOBS` (parallel
//! processes, default 2), `MCDCM_FUZZ_TIME_LIMIT` (processor seconds per mutant, default 20). A failure prints the seed, the index, the mutation and the diff.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use common::root;

/// Most processor time (user + system) a mutant may take (s); `MCDCM_FUZZ_TIME_LIMIT`
/// overrides it. Processor time, not wall clock, so that a machine shared with other jobs
/// does not turn a slow-but-bounded plan into a failure; a wall-clock guard (the larger of
/// [`WALL_GUARD_S`] and 4 × the unmutated file's plan on this machine now) catches a process
/// that hangs without computing.
const TIME_LIMIT_S: u64 = 20;

/// Wall-clock guard per mutant (s), see [`TIME_LIMIT_S`]: past it a mutant that has gained no
/// processor time for [`STALL_S`] is a hang; one still computing runs on (a loaded machine
/// gives a 15-s plan a fraction of a core) up to [`HARD_CAP`] × the guard.
const WALL_GUARD_S: u64 = 120;

/// Seconds without any processor time that make a mutant past the wall-clock guard a hang.
const STALL_S: u64 = 20;

/// The wall-clock guard's multiple at which a mutant is killed regardless.
const HARD_CAP: u32 = 5;

/// The processor time (user + system) of process `pid` so far (s), from `/proc` (Linux; the
/// kernel's clock tick is 100 Hz there); `None` elsewhere.
fn cpu_seconds(pid: u32) -> Option<f64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // Fields after the command name (in parentheses): state is field 3, utime 14, stime 15.
    let rest = &stat[stat.rfind(')')? + 1..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: u64 = f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?;
    Some(ticks as f64 / 100.0)
}

/// SplitMix64 (Steele, Lea and Flood 2014): the mutant set depends on the seed only.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in 0..n (n > 0).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// The shipped files a mutant is made from, relative to the repository root, each with its
/// weight in the mutant set: the files that plan fast (wall_lean has hand-fixed durations)
/// get more mutants than those whose unmutated plan takes seconds, to keep the test within
/// the CI budget; every file gets mutants.
const SOURCES: &[(&str, usize)] = &[
    ("scenarios/step_over.yaml", 12),
    ("scenarios/wall_lean.yaml", 20),
    ("scenarios/robots/toro.yaml", 20),
    ("scripts/step_over.rhai", 11),
    ("scripts/wall_lean.rhai", 20),
    ("scripts/walk.rhai", 10),
    ("scripts/stairs_handrail.rhai", 3),
];

/// Numbers a YAML number is replaced by.
const YAML_NUMBERS: &[&str] = &[
    "1e308",
    "-1e308",
    "1e-320",
    "0",
    "-0",
    ".nan",
    ".inf",
    "-.inf",
    "nan",
    "1e999",
    "18446744073709551616",
    "-9223372036854775809",
    "123456789012",
    "1e-9",
    "1e9",
    "-1",
];

/// Numbers (expressions) a script number is replaced by.
const RHAI_NUMBERS: &[&str] = &[
    "1e308",
    "-1e308",
    "1e-320",
    "0",
    "-0",
    "0.0",
    "-0.0",
    "(0.0/0.0)",
    "(1.0/0.0)",
    "(-1.0/0.0)",
    "9223372036854775807",
    "99999999999999999999",
    "1e-9",
    "1e9",
    "100000000",
    "-1",
];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Number,
    Numbers,
    DropLine,
    DuplicateLine,
    SwapLines,
    Misspell,
    Truncate,
    ImportSelf,
    ImportPair,
    ImportTriple,
}

/// A mutant: the files that differ from the shipped ones and the file to plan.
struct Mutant {
    index: usize,
    kind: Kind,
    file: &'static str,
    description: String,
    /// (path relative to the folder, new text); a path not in `SOURCES` is a new file.
    files: Vec<(String, String)>,
    target: String,
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// Whether byte `at` of `text` lies in a comment (`#` in YAML, `//` in a script): changes
/// there change nothing, so they are not worth a planner run.
fn in_comment(text: &str, at: usize, yaml: bool) -> bool {
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let before = &text[line_start..at];
    if yaml {
        before.contains('#')
    } else {
        before.contains("//")
    }
}

/// Whether a line is blank or a comment only.
fn idle_line(line: &str, yaml: bool) -> bool {
    let t = line.trim_start();
    t.is_empty() || t.starts_with(if yaml { "#" } else { "//" })
}

/// Byte ranges of the numbers in `text` (not parts of names: `vec3`, `σ1`, `foot_r2`).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let prev_ok = i == 0 || !(is_ident(b[i - 1]) || b[i - 1] == b'.' || b[i - 1] >= 0x80);
        if b[i].is_ascii_digit() && prev_ok {
            let mut start = i;
            if i > 0 && b[i - 1] == b'-' {
                start = i - 1;
            }
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b[j] == b'.' || b[j] == b'_') {
                j += 1;
            }
            if j < b.len() && (b[j] == b'e' || b[j] == b'E') {
                let mut k = j + 1;
                if k < b.len() && (b[k] == b'-' || b[k] == b'+') {
                    k += 1;
                }
                if k < b.len() && b[k].is_ascii_digit() {
                    while k < b.len() && b[k].is_ascii_digit() {
                        k += 1;
                    }
                    j = k;
                }
            }
            // "1." followed by a method name (`1.max(x)`) is not part of the number.
            while j > i && b[j - 1] == b'.' {
                j -= 1;
            }
            if j == b.len() || !is_ident(b[j]) {
                out.push((start, j));
            }
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    out
}

/// Byte ranges of the names worth misspelling: YAML keys (`name:`) and script calls or
/// properties (`name(`, `.name`).
fn names(text: &str, yaml: bool) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_alphabetic() && (i == 0 || !is_ident(b[i - 1])) {
            let mut j = i;
            while j < b.len() && is_ident(b[j]) {
                j += 1;
            }
            let next = b.get(j).copied();
            let keep = if yaml {
                next == Some(b':')
            } else {
                next == Some(b'(') || (i > 0 && b[i - 1] == b'.')
            };
            if keep && j - i >= 2 {
                out.push((i, j));
            }
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

fn misspell(name: &str, rng: &mut SplitMix64) -> String {
    let mut c: Vec<char> = name.chars().collect();
    let i = rng.below(c.len());
    match rng.below(4) {
        0 if c.len() > 1 => {
            let j = if i + 1 < c.len() { i + 1 } else { i - 1 };
            c.swap(i, j);
        }
        1 if c.len() > 1 => {
            c.remove(i);
        }
        2 => c.insert(i, 'x'),
        _ => c[i] = if c[i] == 'q' { 'z' } else { 'q' },
    }
    let s: String = c.into_iter().collect();
    if s == name { format!("{name}x") } else { s }
}

fn stem(file: &str) -> &str {
    Path::new(file)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or_default()
}

/// The text of a file with one line (not blank, not only a comment) changed by `f` (its
/// index, the lines).
fn mutate_lines(
    text: &str,
    yaml: bool,
    rng: &mut SplitMix64,
    f: impl Fn(usize, &mut Vec<String>),
) -> Option<String> {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let busy: Vec<usize> = (0..lines.len())
        .filter(|&i| !idle_line(&lines[i], yaml))
        .collect();
    if lines.len() < 2 || busy.is_empty() {
        return None;
    }
    let i = *rng.pick(&busy);
    f(i, &mut lines);
    let mut out = lines.join("\n");
    out.push('\n');
    Some(out)
}

/// Mutant `index` of the set of `seed`.
fn mutant(seed: u64, index: usize, sources: &[(&'static str, String)]) -> Mutant {
    let mut rng = SplitMix64(seed ^ (index as u64).wrapping_mul(0xd1b5_4a32_d192_ed03));
    rng.next();
    let total: usize = SOURCES.iter().map(|s| s.1).sum();
    loop {
        let mut r = rng.below(total);
        let mut k = 0;
        while r >= SOURCES[k].1 {
            r -= SOURCES[k].1;
            k += 1;
        }
        let (file, text) = &sources[k];
        let yaml = file.ends_with(".yaml");
        let kinds: &[Kind] = if yaml {
            &[
                Kind::Number,
                Kind::Number,
                Kind::Number,
                Kind::Numbers,
                Kind::DropLine,
                Kind::DuplicateLine,
                Kind::SwapLines,
                Kind::Misspell,
                Kind::Misspell,
                Kind::Truncate,
            ]
        } else {
            &[
                Kind::Number,
                Kind::Number,
                Kind::Number,
                Kind::Numbers,
                Kind::DropLine,
                Kind::DuplicateLine,
                Kind::SwapLines,
                Kind::Misspell,
                Kind::Truncate,
                Kind::ImportSelf,
                Kind::ImportPair,
                Kind::ImportTriple,
            ]
        };
        let kind = *rng.pick(kinds);
        let me = stem(file).to_string();
        let mut extra = Vec::new();
        let (new, description) = match kind {
            Kind::Number | Kind::Numbers => {
                let spans: Vec<(usize, usize)> = numbers(text)
                    .into_iter()
                    .filter(|&(a, _)| !in_comment(text, a, yaml))
                    .collect();
                if spans.is_empty() {
                    continue;
                }
                let count = if kind == Kind::Number {
                    1
                } else {
                    2 + rng.below(3)
                };
                let mut chosen: Vec<(usize, usize, &str)> = (0..count)
                    .map(|_| {
                        let (a, b) = *rng.pick(&spans);
                        (
                            a,
                            b,
                            *rng.pick(if yaml { YAML_NUMBERS } else { RHAI_NUMBERS }),
                        )
                    })
                    .collect();
                chosen.sort_by_key(|c| std::cmp::Reverse(c.0));
                chosen.dedup_by_key(|c| c.0);
                let mut new = text.clone();
                let mut what = Vec::new();
                for (a, b, v) in chosen {
                    what.push(format!("'{}' -> '{v}'", &text[a..b]));
                    new.replace_range(a..b, v);
                }
                (new, format!("numbers {}", what.join(", ")))
            }
            Kind::DropLine => match mutate_lines(text, yaml, &mut rng, |i, l| {
                l.remove(i);
            }) {
                Some(t) => (t, "a line dropped".to_string()),
                None => continue,
            },
            Kind::DuplicateLine => match mutate_lines(text, yaml, &mut rng, |i, l| {
                let line = l[i].clone();
                l.insert(i, line);
            }) {
                Some(t) => (t, "a line duplicated".to_string()),
                None => continue,
            },
            Kind::SwapLines => match mutate_lines(text, yaml, &mut rng, |i, l| {
                let j = if i + 1 < l.len() { i + 1 } else { i - 1 };
                l.swap(i, j);
            }) {
                Some(t) => (t, "two lines swapped".to_string()),
                None => continue,
            },
            Kind::Misspell => {
                let spans: Vec<(usize, usize)> = names(text, yaml)
                    .into_iter()
                    .filter(|&(a, _)| !in_comment(text, a, yaml))
                    .collect();
                if spans.is_empty() {
                    continue;
                }
                let (a, b) = *rng.pick(&spans);
                let wrong = misspell(&text[a..b], &mut rng);
                let mut new = text.clone();
                new.replace_range(a..b, &wrong);
                (new, format!("'{}' misspelled '{wrong}'", &text[a..b]))
            }
            Kind::Truncate => {
                let mut cut = rng.below(text.len().max(1));
                while !text.is_char_boundary(cut) {
                    cut -= 1;
                }
                (text[..cut].to_string(), format!("cut after {cut} bytes"))
            }
            Kind::ImportSelf => (
                format!("import \"{me}\" as me;\n{text}"),
                format!("imports itself (import \"{me}\")"),
            ),
            Kind::ImportPair => {
                extra.push((
                    "scripts/cycle_a.rhai".to_string(),
                    format!("// imports the script that imports it\nimport \"{me}\" as back;\n"),
                ));
                (
                    format!("import \"cycle_a\" as a;\n{text}"),
                    format!("{me} and cycle_a import each other"),
                )
            }
            Kind::ImportTriple => {
                extra.push((
                    "scripts/cycle_a.rhai".to_string(),
                    "let x = 1;\nimport \"cycle_b\" as b;\n".to_string(),
                ));
                extra.push((
                    "scripts/cycle_b.rhai".to_string(),
                    format!("fn f() {{ 1 }}\n\nimport \"{me}\" as back;\n"),
                ));
                (
                    format!("// a cycle of three\nimport \"cycle_a\" as a;\n{text}"),
                    format!("{me} -> cycle_a -> cycle_b -> {me}"),
                )
            }
        };
        if new == *text {
            continue;
        }
        let target = if *file == "scenarios/robots/toro.yaml" {
            // Mostly through the fast scenario; a quarter through step_over.
            (*rng.pick(&[
                "scenarios/step_over.yaml",
                "scenarios/wall_lean.yaml",
                "scenarios/wall_lean.yaml",
                "scenarios/wall_lean.yaml",
            ]))
            .to_string()
        } else {
            (*file).to_string()
        };
        let mut files = vec![((*file).to_string(), new)];
        files.extend(extra);
        return Mutant {
            index,
            kind,
            file,
            description,
            files,
            target,
        };
    }
}

/// Every file under `dir`, relative to it, sorted.
fn tree(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                todo.push(p.clone());
            }
            out.push(p.strip_prefix(dir).unwrap_or(&p).to_path_buf());
        }
    }
    out.sort();
    out
}

/// The changed lines between `old` and `new` (common first and last lines left out).
fn diff(old: &str, new: &str) -> String {
    let a: Vec<&str> = old.lines().collect();
    let b: Vec<&str> = new.lines().collect();
    let head = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let tail = a[head..]
        .iter()
        .rev()
        .zip(b[head..].iter().rev())
        .take_while(|(x, y)| x == y)
        .count();
    let mut out = format!("@@ line {}\n", head + 1);
    for l in a[head..a.len() - tail].iter().take(8) {
        out.push_str(&format!("-{l}\n"));
    }
    for l in b[head..b.len() - tail].iter().take(8) {
        out.push_str(&format!("+{l}\n"));
    }
    out
}

/// Writes the shipped tree (and `changed` files) into a fresh `dir`.
fn write_tree(dir: &Path, sources: &[(&'static str, String)], changed: &[(String, String)]) {
    let _ = std::fs::remove_dir_all(dir);
    for (rel, text) in sources {
        let p = dir.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, text).unwrap();
    }
    for (rel, text) in changed {
        std::fs::write(dir.join(rel), text).unwrap();
    }
}

/// Plans the unmutated `target` and returns the wall-clock time (s); it must be feasible.
fn baseline(target: &str, base: &Path, sources: &[(&'static str, String)]) -> f64 {
    let dir = base.join(format!("baseline-{}", target.replace('/', "_")));
    write_tree(&dir, sources, &[]);
    let start = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_mcdcm"))
        .args(["plan", target, "--json", "out/plan.json", "-q"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let took = start.elapsed().as_secs_f64();
    assert_eq!(
        out.status.code(),
        Some(0),
        "the shipped {target} does not plan: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
    took
}

/// What a mutant's run did wrong, if anything.
fn check(
    m: &Mutant,
    base: &Path,
    sources: &[(&'static str, String)],
    cpu_limit: f64,
    wall_guard: Duration,
) -> Result<i32, String> {
    let dir = base.join(format!("m{}", m.index));
    write_tree(&dir, sources, &m.files);
    let before = tree(&dir);
    let stdout = dir.join("stdout.txt");
    let stderr = dir.join("stderr.txt");
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_mcdcm"))
        .args(["plan", &m.target, "--json", "out/plan.json", "-q"])
        .current_dir(&dir)
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&stdout).unwrap())
        .stderr(std::fs::File::create(&stderr).unwrap())
        .spawn()
        .unwrap();
    let mut cpu = 0.0;
    let mut over = None;
    // When the process last gained processor time: past the wall-clock guard a mutant is
    // killed only once it has stalled for STALL_S (a hang), or at HARD_CAP × the guard; a
    // process that computes on a loaded machine is judged by its processor time alone.
    let mut progress = (Instant::now(), 0.0);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break Some(s);
        }
        // Wall clock where /proc is missing.
        cpu = cpu_seconds(child.id()).unwrap_or_else(|| start.elapsed().as_secs_f64());
        if cpu > progress.1 + 0.05 {
            progress = (Instant::now(), cpu);
        }
        let stalled = progress.0.elapsed() > Duration::from_secs(STALL_S);
        if cpu > cpu_limit {
            over = Some(format!("more than {cpu_limit} s of processor time"));
        } else if start.elapsed() > wall_guard && stalled || start.elapsed() > HARD_CAP * wall_guard
        {
            over = Some(format!(
                "no exit within {} s of wall clock ({cpu:.1} s processor time, none gained in \
                 the last {:.0} s)",
                start.elapsed().as_secs(),
                progress.0.elapsed().as_secs_f64()
            ));
        }
        if over.is_some() {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let took = start.elapsed().as_secs_f64();
    let out = std::fs::read_to_string(&stdout).unwrap_or_default();
    let err = std::fs::read_to_string(&stderr).unwrap_or_default();
    let _ = std::fs::remove_file(&stdout);
    let _ = std::fs::remove_file(&stderr);
    let after: Vec<PathBuf> = tree(&dir)
        .into_iter()
        .filter(|p| !p.starts_with("stdout.txt") && !p.starts_with("stderr.txt"))
        .collect();
    let before: Vec<PathBuf> = before
        .into_iter()
        .filter(|p| !p.starts_with("stdout.txt") && !p.starts_with("stderr.txt"))
        .collect();
    let tail = |s: &str| {
        let lines: Vec<&str> = s.lines().collect();
        lines[lines.len().saturating_sub(12)..].join("\n")
    };
    let fail = |what: String| {
        Err(format!(
            "{what} after {took:.2} s (processor time ≥ {cpu:.2} s)\n  stderr:\n{}\n  stdout:\n{}",
            tail(&err),
            tail(&out)
        ))
    };
    let Some(status) = status else {
        return fail(over.unwrap_or_default());
    };
    let Some(code) = status.code() else {
        return fail(format!("killed by a signal ({status})"));
    };
    let text = format!("{out}\n{err}");
    for bad in [
        "panicked",
        "RUST_BACKTRACE",
        "stack overflow",
        "overflowed its stack",
        "Aborted",
        "internal error",
    ] {
        if text.contains(bad) {
            return fail(format!("exit {code} with '{bad}'"));
        }
    }
    let json = dir.join("out/plan.json");
    match code {
        1 => {
            // Warnings may come first; the error is a line of its own.
            if !err
                .lines()
                .any(|l| l.starts_with("error:") && l.trim().len() > "error:".len())
            {
                return fail("exit 1 without an 'error: …' message".into());
            }
            if after != before {
                let new: Vec<_> = after.iter().filter(|p| !before.contains(p)).collect();
                return fail(format!("exit 1 but wrote {new:?}"));
            }
        }
        0 | 2 => {
            let plan: serde_json::Value = match std::fs::read(&json)
                .ok()
                .and_then(|b| serde_json::from_slice(&b).ok())
            {
                Some(p) => p,
                None => return fail(format!("exit {code} without a readable plan file")),
            };
            if plan["feasible"] != serde_json::Value::Bool(code == 0) {
                return fail(format!(
                    "exit {code} but the plan says feasible = {}",
                    plan["feasible"]
                ));
            }
        }
        other => return fail(format!("exit status {other}")),
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(code)
}

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| {
            let v = v.trim().to_string();
            match v.strip_prefix("0x") {
                Some(hex) => u64::from_str_radix(hex, 16)
                    .ok()
                    .and_then(|n| n.to_string().parse().ok()),
                None => v.parse().ok(),
            }
        })
        .unwrap_or(default)
}

#[test]
fn mutated_shipped_files_end_cleanly() {
    let seed: u64 = env_or("MCDCM_FUZZ_SEED", 0x6d63_6463_6d00_0011);
    let count: usize = env_or("MCDCM_FUZZ_MUTANTS", 1000);
    let jobs: usize = env_or("MCDCM_FUZZ_JOBS", 2).max(1);
    let cpu_limit = env_or("MCDCM_FUZZ_TIME_LIMIT", TIME_LIMIT_S) as f64;
    let limit = Duration::from_secs(WALL_GUARD_S);
    let only: Option<usize> = std::env::var("MCDCM_FUZZ_ONLY")
        .ok()
        .and_then(|v| v.trim().parse().ok());
    let sources: Vec<(&'static str, String)> = SOURCES
        .iter()
        .map(|(f, _)| (*f, std::fs::read_to_string(root().join(f)).unwrap()))
        .collect();
    let indices: Vec<usize> = match only {
        Some(i) => vec![i],
        None => (0..count).collect(),
    };
    let mutants: Vec<Mutant> = indices.iter().map(|&i| mutant(seed, i, &sources)).collect();
    let base = std::env::temp_dir().join(format!("mcdcm-fuzz-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();

    // The wall-clock guard: WALL_GUARD_S, or four times the unmutated file's plan on this
    // machine now, whichever is longer (a loaded machine plans slower).
    let mut targets: Vec<&str> = mutants.iter().map(|m| m.target.as_str()).collect();
    targets.sort_unstable();
    targets.dedup();
    let limits: Vec<(String, Duration)> = std::thread::scope(|scope| {
        let handles: Vec<_> = targets
            .chunks(targets.len().div_ceil(jobs).max(1))
            .map(|chunk| {
                let (base, sources) = (&base, &sources);
                scope.spawn(move || {
                    chunk
                        .iter()
                        .map(|t| {
                            let own = Duration::from_secs_f64(4.0 * baseline(t, base, sources));
                            (t.to_string(), own.max(limit))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    for (t, l) in &limits {
        eprintln!(
            "limits per mutant of {t}: {cpu_limit} s processor time, {:.0} s wall clock",
            l.as_secs_f64()
        );
    }
    let limit_of = |target: &str| {
        limits
            .iter()
            .find(|(t, _)| t == target)
            .map_or(limit, |(_, l)| *l)
    };
    let next = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::new());
    let codes = Mutex::new([0usize; 3]);
    let start = Instant::now();
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(m) = mutants.get(k) else { break };
                    match check(m, &base, &sources, cpu_limit, limit_of(&m.target)) {
                        Ok(code) => codes.lock().unwrap()[code as usize] += 1,
                        Err(why) => failures.lock().unwrap().push((m.index, why)),
                    }
                }
            });
        }
    });
    let _ = std::fs::remove_dir_all(&base);
    let codes = codes.into_inner().unwrap();
    let mut failures = failures.into_inner().unwrap();
    failures.sort_by_key(|f| f.0);
    eprintln!(
        "{} mutants (seed {seed:#x}) in {:.1} s with {jobs} processes: exit 0 {}, exit 1 {}, \
         exit 2 {}, failed {}",
        mutants.len(),
        start.elapsed().as_secs_f64(),
        codes[0],
        codes[1],
        codes[2],
        failures.len()
    );
    let mut report = String::new();
    for (index, why) in &failures {
        let m = mutants.iter().find(|m| m.index == *index).unwrap();
        let original = &sources.iter().find(|s| s.0 == m.file).unwrap().1;
        report.push_str(&format!(
            "\nmutant {index} (seed {seed:#x}; MCDCM_FUZZ_SEED={seed:#x} MCDCM_FUZZ_ONLY={index}): \
             {:?} in {}: {}; planned {}\n{}",
            m.kind,
            m.file,
            m.description,
            m.target,
            diff(original, &m.files[0].1)
        ));
        for (rel, text) in &m.files[1..] {
            report.push_str(&format!("new file {rel}:\n{text}"));
        }
        report.push_str(&format!("  {why}\n"));
    }
    assert!(
        failures.is_empty(),
        "{} of {} mutants failed:{report}",
        failures.len(),
        mutants.len()
    );
}
