//! Output paths: refused when they are a folder where a file is expected or one of the files the
//! command read (the scenario, the script and its imports, the robot file), checked before
//! anything is written; files are written through a temporary `NAME.partial` beside them and
//! renamed, and the temporary is removed when that fails, so bad output paths leave nothing.

use std::path::{Path, PathBuf};

/// `path` made absolute with symbolic links resolved, also when it does not exist yet (its
/// folder resolved, its name kept); `None` when its folder does not exist either (then it
/// cannot be a file that was read).
fn resolved(path: &Path) -> Option<PathBuf> {
    if let Ok(p) = path.canonicalize() {
        return Some(p);
    }
    let name = path.file_name()?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    parent.canonicalize().ok().map(|p| p.join(name))
}

/// The input among `inputs` that `output` would overwrite, if any.
fn clashing_input<'a>(output: &Path, inputs: &'a [PathBuf]) -> Option<&'a PathBuf> {
    let out = resolved(output)?;
    inputs
        .iter()
        .find(|i| resolved(i).is_some_and(|i| i == out))
}

/// Checks an output file path before the command writes it: not a folder, not an input.
pub fn check_output_file(path: &Path, inputs: &[PathBuf]) -> Result<(), String> {
    if path.is_dir() {
        return Err(format!(
            "{}: is a folder; give the path of the file to write",
            path.display()
        ));
    }
    if let Some(input) = clashing_input(path, inputs) {
        return Err(format!(
            "{}: is an input of this command ({}); refusing to overwrite it",
            path.display(),
            input.display()
        ));
    }
    Ok(())
}

/// Checks an output folder before the command writes `names` into it: not an existing file,
/// and none of `DIR/NAME` an input.
pub fn check_output_dir(dir: &Path, names: &[&str], inputs: &[PathBuf]) -> Result<(), String> {
    if dir.exists() && !dir.is_dir() {
        return Err(format!(
            "{}: is a file, not a folder; give the folder to write the results into",
            dir.display()
        ));
    }
    for name in names {
        let path = dir.join(name);
        if let Some(input) = clashing_input(&path, inputs) {
            return Err(format!(
                "{}: would overwrite an input of this command ({}); choose another --out folder",
                path.display(),
                input.display()
            ));
        }
    }
    Ok(())
}

/// Writes `bytes` to `path` through `path.partial` (created folders included); on failure the
/// temporary file is removed.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let mut tmp_name = path.file_name().unwrap_or_default().to_os_string();
    tmp_name.push(".partial");
    let tmp = path.with_file_name(tmp_name);
    let result = std::fs::write(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Loads a scenario YAML or Rhai script for a command: the script's print() and debug() go to
/// stderr like the progress messages, load-time warnings are printed there as `warning:` lines.
/// Returns the scenario and every file it read (outputs may not overwrite them).
pub fn load_input(
    path: &Path,
    params: &mcdcm_script::Params,
) -> Result<(mcdcm_planner::Scenario, Vec<PathBuf>), String> {
    let options = mcdcm_script::ScriptOptions {
        on_print: Some(std::rc::Rc::new(|line: &str| eprintln!("{line}"))),
        ..mcdcm_script::ScriptOptions::default()
    };
    let (scenario, inputs) =
        mcdcm_script::load_any_with_inputs(path, params, &options).map_err(|e| e.to_string())?;
    for w in &scenario.warnings {
        eprintln!("warning: {}: {w}", scenario.path.display());
    }
    Ok((scenario, inputs))
}
