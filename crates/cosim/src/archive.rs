//! Reading an SSP: a zip archive or the directory it unpacks to, with `SystemStructure.ssd` at
//! its root and the FMUs at the components' `source` paths; and an FMU's `modelDescription.xml`
//! without unpacking the rest.

use std::io::{Cursor, Read};
use std::path::{Path, PathBuf};

use crate::error::{CosimError, Result};

/// An FMU as the SSP holds it.
#[derive(Debug, Clone)]
pub enum FmuFile {
    /// The archive's bytes (from inside a zipped SSP).
    Bytes(Vec<u8>),
    /// A file on disk (an unpacked SSP).
    Path(PathBuf),
}

/// An opened SSP.
pub struct Ssp {
    path: PathBuf,
    zip: Option<zip::ZipArchive<std::fs::File>>,
}

fn io(path: &Path, e: impl std::fmt::Display) -> CosimError {
    CosimError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// `source` as a path inside the archive: no leading `./`, forward slashes.
fn entry_name(source: &str) -> String {
    let s = source.trim_start_matches("./");
    s.replace('\\', "/")
}

impl Ssp {
    /// Opens `path`, a `.ssp` zip archive or a directory.
    pub fn open(path: &Path) -> Result<Ssp> {
        let meta = std::fs::metadata(path).map_err(|e| io(path, e))?;
        let zip = if meta.is_dir() {
            None
        } else {
            let f = std::fs::File::open(path).map_err(|e| io(path, e))?;
            Some(
                zip::ZipArchive::new(f)
                    .map_err(|e| io(path, format!("not an SSP archive: {e}")))?,
            )
        };
        Ok(Ssp {
            path: path.to_path_buf(),
            zip,
        })
    }

    /// The name of a file of the SSP, for messages.
    pub fn display(&self, inner: &str) -> String {
        format!("{}/{}", self.path.display(), inner)
    }

    /// The text of `SystemStructure.ssd`.
    pub fn ssd_text(&mut self) -> Result<String> {
        let bytes = self.read("SystemStructure.ssd")?;
        String::from_utf8(bytes).map_err(|_| {
            io(
                &self.path.join("SystemStructure.ssd"),
                "SystemStructure.ssd is not UTF-8",
            )
        })
    }

    fn read(&mut self, inner: &str) -> Result<Vec<u8>> {
        let name = entry_name(inner);
        match &mut self.zip {
            None => {
                let p = self.path.join(&name);
                std::fs::read(&p).map_err(|e| io(&p, e))
            }
            Some(z) => {
                let mut entry = z
                    .by_name(&name)
                    .map_err(|e| io(&self.path, format!("{name}: {e}")))?;
                let mut out = Vec::with_capacity(entry.size() as usize);
                entry
                    .read_to_end(&mut out)
                    .map_err(|e| io(&self.path, format!("{name}: {e}")))?;
                Ok(out)
            }
        }
    }

    /// The FMU at `source`.
    pub fn fmu(&mut self, source: &str) -> Result<FmuFile> {
        match &self.zip {
            None => {
                let p = self.path.join(entry_name(source));
                if p.is_file() {
                    Ok(FmuFile::Path(p))
                } else {
                    Err(io(&p, "no such FMU file (the component's source)"))
                }
            }
            Some(_) => Ok(FmuFile::Bytes(self.read(source)?)),
        }
    }
}

impl FmuFile {
    /// The FMU's `modelDescription.xml`; `name` is used in messages.
    pub fn model_description(&self, name: &str) -> Result<String> {
        let err = |e: &dyn std::fmt::Display| CosimError::Io {
            path: PathBuf::from(name),
            message: e.to_string(),
        };
        let mut text = String::new();
        match self {
            FmuFile::Bytes(b) => {
                let mut z = zip::ZipArchive::new(Cursor::new(b.as_slice()))
                    .map_err(|e| err(&format!("not an FMU archive: {e}")))?;
                z.by_name("modelDescription.xml")
                    .map_err(|e| err(&format!("modelDescription.xml: {e}")))?
                    .read_to_string(&mut text)
                    .map_err(|e| err(&e))?;
            }
            FmuFile::Path(p) => {
                let f = std::fs::File::open(p).map_err(|e| err(&e))?;
                let mut z = zip::ZipArchive::new(f)
                    .map_err(|e| err(&format!("not an FMU archive: {e}")))?;
                z.by_name("modelDescription.xml")
                    .map_err(|e| err(&format!("modelDescription.xml: {e}")))?
                    .read_to_string(&mut text)
                    .map_err(|e| err(&e))?;
            }
        }
        Ok(text)
    }
}
