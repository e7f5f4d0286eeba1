//! `mcdcm-fmu-package`: builds `MultiContactDcm.fmu` from the library built beside this
//! program. Output: `$CARGO_TARGET_DIR/fmu/MultiContactDcm.fmu` when CARGO_TARGET_DIR is set,
//! else `target/fmu/MultiContactDcm.fmu` in the workspace; `--out PATH` overrides.

use std::path::PathBuf;
use std::process::ExitCode;

use MultiContactDcm::package::{PackageSpec, package};

fn main() -> ExitCode {
    let workspace = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    // Canonical, so the paths printed read `/…/target/fmu/…`, not `/…/fmu/../target/fmu/…`.
    let workspace = workspace.canonicalize().unwrap_or(workspace);
    let args: Vec<String> = std::env::args().skip(1).collect();
    let output = match args.as_slice() {
        [] => std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| workspace.join("target"))
            .join("fmu/MultiContactDcm.fmu"),
        [flag, path] if flag == "--out" => PathBuf::from(path),
        _ => {
            eprintln!("usage: mcdcm-fmu-package [--out PATH]");
            return ExitCode::from(1);
        }
    };
    // The library built with this program: cargo leaves it in deps/ and copies it up a folder
    // only when the library itself is the target of the command, so take the newer of the two.
    let exe = std::env::current_exe().expect("own path");
    let dir = exe.parent().expect("a folder");
    let library = [dir.join("deps"), dir.to_path_buf()]
        .into_iter()
        .map(|d| d.join("libMultiContactDcm.so"))
        .filter_map(|p| Some((std::fs::metadata(&p).ok()?.modified().ok()?, p)))
        .max()
        .map(|(_, p)| p)
        .unwrap_or_else(|| dir.join("libMultiContactDcm.so"));
    match package(&PackageSpec {
        library,
        workspace,
        output: output.clone(),
    }) {
        Ok(r) => {
            let output = output.canonicalize().unwrap_or(output);
            eprintln!("{}", r.plan_line);
            eprintln!(
                "wrote {} ({} files; DefaultExperiment stopTime {:?} s, stepSize {:?} s)",
                output.display(),
                r.files.len(),
                r.experiment.stop_time,
                r.experiment.step_size
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}
