//! The master's stepping loop allocates nothing: over 1 s of the packaged closed_loop.ssp
//! (MultiContactDcm and ToroPlant, Gauss–Seidel and Jacobi), the allocations the master's
//! thread makes between the first and the last progress report are counted (the FMUs are
//! shared libraries with their own allocator, so only the master and the fmi crate count).
//!
//! The SSP comes from the packager in the same target folder (`mcdcm-fmu-package`, built with
//! the workspace), or from `MCDCM_SSP`.

use std::io::BufWriter;
use std::path::PathBuf;
use std::process::Command;

use mcdcm_cosim::{Master, Scheme, Settings, System};

#[global_allocator]
static GLOBAL: mcdcm_testkit::CountingAllocator = mcdcm_testkit::CountingAllocator;

fn ssp() -> PathBuf {
    if let Some(p) = std::env::var_os("MCDCM_SSP") {
        return PathBuf::from(p);
    }
    // target/release/deps/this-test → target/release/mcdcm-fmu-package.
    let exe = std::env::current_exe().unwrap();
    let packager = exe
        .parent()
        .and_then(|d| d.parent())
        .unwrap()
        .join("mcdcm-fmu-package");
    assert!(
        packager.exists(),
        "{} is missing: build the workspace (cargo build --release) or set MCDCM_SSP",
        packager.display()
    );
    let dir = std::env::temp_dir().join(format!("mcdcm-cosim-alloc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("closed_loop.ssp");
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let status = Command::new(&packager)
        .arg("--ssp-out")
        .arg(&out)
        .current_dir(root)
        .status()
        .expect("run the packager");
    assert!(status.success());
    out
}

#[test]
fn the_stepping_loop_allocates_nothing() {
    let path = ssp();
    let system = System::load(&path).expect("load the SSP");
    for scheme in [Scheme::GaussSeidel, Scheme::Jacobi] {
        let settings = Settings {
            stop: Some(1.0),
            scheme,
            record: vec!["plant.com.*".into(), "plant.fallen".into()],
            ..Settings::default()
        };
        let master = Master::new(&system, &settings).expect("instantiate and initialize");
        let steps = master.steps();
        let mut marks: Vec<usize> = Vec::with_capacity(1000);
        let mut sink = BufWriter::with_capacity(1 << 16, std::io::sink());
        let report = master
            .run(&mut sink, &mut |_, _| {
                marks.push(mcdcm_testkit::allocations())
            })
            .expect("run");
        assert_eq!(report.steps, steps);
        assert!(marks.len() > 100, "{} progress reports", marks.len());
        let during = marks[marks.len() - 1] - marks[0];
        eprintln!(
            "{scheme:?}: {} steps, {during} allocations between the first and last of {} progress reports",
            report.steps,
            marks.len()
        );
        assert_eq!(during, 0, "{scheme:?}");
    }
}
