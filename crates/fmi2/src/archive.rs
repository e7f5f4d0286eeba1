//! The `.fmu` archive: modelDescription.xml at the root, the shared library under
//! binaries/linux64/, resource files under resources/. Also writes other zips of named entries
//! (an SSP). The archive is written to `<output>.partial` and renamed when complete, so a
//! failure leaves no half-written file under the output's name.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;

/// One entry of a zip: its name in the archive and where its bytes come from.
#[derive(Debug, Clone)]
pub enum Entry {
    /// Bytes in memory.
    Bytes(String, Vec<u8>),
    /// A file on disk.
    File(String, PathBuf),
    /// A file on disk, executable (a shared library).
    Executable(String, PathBuf),
}

impl Entry {
    /// The name in the archive.
    pub fn name(&self) -> &str {
        match self {
            Entry::Bytes(n, _) | Entry::File(n, _) | Entry::Executable(n, _) => n,
        }
    }
}

/// Every file under `dir` (sorted, recursively) as an entry named `prefix/…`; nothing when
/// `dir` is not a folder.
pub fn collect(dir: &Path, prefix: &str, out: &mut Vec<Entry>) -> std::io::Result<()> {
    if !dir.is_dir() {
        return Ok(());
    }
    let mut entries: Vec<_> = std::fs::read_dir(dir)?.collect::<Result<_, _>>()?;
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let name = format!("{prefix}/{}", e.file_name().to_string_lossy());
        if e.file_type()?.is_dir() {
            collect(&e.path(), &name, out)?;
        } else {
            out.push(Entry::File(name, e.path()));
        }
    }
    Ok(())
}

/// The entries of an FMU: modelDescription.xml, `binaries/linux64/<model_identifier>.so` from
/// `library`, then `resources`.
pub fn fmu_entries(
    model_description: &str,
    model_identifier: &str,
    library: &Path,
    resources: Vec<Entry>,
) -> Vec<Entry> {
    let mut e = vec![
        Entry::Bytes(
            "modelDescription.xml".into(),
            model_description.as_bytes().to_vec(),
        ),
        Entry::Executable(
            format!("binaries/linux64/{model_identifier}.so"),
            library.to_path_buf(),
        ),
    ];
    e.extend(resources);
    e
}

/// The zip of `entries` (deflated), in memory.
pub fn zip_bytes(entries: &[Entry]) -> Result<Vec<u8>, String> {
    let mut cursor = std::io::Cursor::new(Vec::new());
    write_entries(&mut cursor, entries)?;
    Ok(cursor.into_inner())
}

/// Writes `entries` (deflated) to `output`, creating its folder; returns the names written.
pub fn write_zip(output: &Path, entries: &[Entry]) -> Result<Vec<String>, String> {
    if let Some(dir) = output.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let mut partial = output.as_os_str().to_owned();
    partial.push(".partial");
    let partial = PathBuf::from(partial);
    let result = File::create(&partial)
        .map_err(|e| format!("{}: {e}", partial.display()))
        .and_then(|f| write_entries(f, entries));
    match result {
        Ok(names) => {
            std::fs::rename(&partial, output).map_err(|e| format!("{}: {e}", output.display()))?;
            Ok(names)
        }
        Err(e) => {
            let _ = std::fs::remove_file(&partial);
            Err(e)
        }
    }
}

fn write_entries<W: Write + std::io::Seek>(
    out: W,
    entries: &[Entry],
) -> Result<Vec<String>, String> {
    let mut zip = zip::ZipWriter::new(out);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let err = |e: zip::result::ZipError| e.to_string();
    let mut names = Vec::with_capacity(entries.len());
    for entry in entries {
        let (data, mode) = match entry {
            Entry::Bytes(_, b) => (b.clone(), 0o644),
            Entry::File(_, p) | Entry::Executable(_, p) => (
                std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()))?,
                if matches!(entry, Entry::Executable(..)) {
                    0o755
                } else {
                    0o644
                },
            ),
        };
        zip.start_file(entry.name(), opts.unix_permissions(mode))
            .map_err(err)?;
        zip.write_all(&data).map_err(|e| e.to_string())?;
        names.push(entry.name().to_string());
    }
    zip.finish().map_err(err)?;
    Ok(names)
}
/// The entries of a model's `.fmu` whose resources are the files of the folders `dirs` of
/// `workspace`, each under `resources/<dir>` (a missing folder adds nothing).
pub fn model_fmu_entries(
    model_description: &str,
    model_identifier: &str,
    library: &Path,
    workspace: &Path,
    dirs: &[&str],
) -> Result<Vec<Entry>, String> {
    let mut resources = Vec::new();
    for dir in dirs {
        collect(
            &workspace.join(dir),
            &format!("resources/{dir}"),
            &mut resources,
        )
        .map_err(|e| format!("{}: {e}", workspace.join(dir).display()))?;
    }
    Ok(fmu_entries(
        model_description,
        model_identifier,
        library,
        resources,
    ))
}
