//! The zip writer: an archive is complete or absent — a missing input file is an error naming
//! it and leaves neither the archive nor its `.partial`; a good one reads back entry by entry,
//! the library executable.

use mcdcm_fmi2::archive::{Entry, fmu_entries, write_zip, zip_bytes};

#[test]
fn a_failed_archive_leaves_nothing_and_a_good_one_reads_back() {
    let dir = std::env::temp_dir().join(format!("mcdcm-fmi2-archive-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let lib = dir.join("libX.so");
    std::fs::write(&lib, b"\x7fELF...").unwrap();
    let out = dir.join("out/X.fmu");

    let missing = dir.join("no-such-file.yaml");
    let bad = fmu_entries(
        "<xml/>",
        "X",
        &lib,
        vec![Entry::File("resources/a.yaml".into(), missing.clone())],
    );
    let err = write_zip(&out, &bad).unwrap_err();
    assert!(err.contains("no-such-file.yaml"), "{err}");
    assert!(!out.exists() && !dir.join("out/X.fmu.partial").exists());

    let good = fmu_entries(
        "<xml/>",
        "X",
        &lib,
        vec![Entry::Bytes("resources/b.txt".into(), b"b".to_vec())],
    );
    let names = write_zip(&out, &good).unwrap();
    assert_eq!(
        names,
        [
            "modelDescription.xml",
            "binaries/linux64/X.so",
            "resources/b.txt"
        ]
    );
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(
        bytes,
        zip_bytes(&good).unwrap(),
        "the file is the in-memory zip"
    );
    let mut z = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let so = z.by_name("binaries/linux64/X.so").unwrap();
    assert_eq!(so.unix_mode().map(|m| m & 0o777), Some(0o755));
    drop(so);
    let mut text = String::new();
    std::io::Read::read_to_string(&mut z.by_name("modelDescription.xml").unwrap(), &mut text)
        .unwrap();
    assert_eq!(text, "<xml/>");
    let _ = std::fs::remove_dir_all(&dir);
}
