//! The sandboxed engine: no file or network access except importing scripts of the script's
//! own folder by bare name (no cycles), and resource limits on every run.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use rhai::module_resolvers::FileModuleResolver;
use rhai::{Dynamic, Engine, EvalAltResult, Module, ModuleResolver, Position, Shared};

use crate::limits::Limits;

/// One import being evaluated: `importer` imports `name` (the file `file`) at `line`:`column`.
#[derive(Debug, Clone)]
struct Link {
    importer: PathBuf,
    name: String,
    file: PathBuf,
    pos: Position,
}

/// The imports of one script run: the chain being evaluated (to detect cycles, which would
/// otherwise recurse until the stack overflows) and every file imported (the run's inputs).
#[derive(Debug)]
pub(crate) struct Imports {
    main: PathBuf,
    dir: PathBuf,
    max_bytes: u64,
    active: Mutex<Vec<Link>>,
    files: Mutex<Vec<PathBuf>>,
}

impl Imports {
    /// The imports of a run of the script `main`, whose folder is `dir`; an imported file may
    /// have at most `max_bytes` bytes.
    pub(crate) fn new(main: &Path, dir: &Path, max_bytes: u64) -> Arc<Self> {
        Arc::new(Imports {
            main: main.to_path_buf(),
            dir: dir.to_path_buf(),
            max_bytes,
            active: Mutex::new(Vec::new()),
            files: Mutex::new(Vec::new()),
        })
    }

    /// Every file imported so far, in order, each once.
    pub(crate) fn files(&self) -> Vec<PathBuf> {
        self.files.lock().map(|f| f.clone()).unwrap_or_default()
    }

    fn file_of(&self, name: &str) -> PathBuf {
        let file = format!("{name}.rhai");
        if self.dir == Path::new(".") {
            PathBuf::from(file)
        } else {
            self.dir.join(file)
        }
    }

    /// The file a module source names: bare names are scripts of the folder, no source is the
    /// main script.
    fn source_file(&self, source: Option<&str>) -> PathBuf {
        match source {
            Some(s) if is_bare_name(s) => self.file_of(s),
            Some(s) if !s.is_empty() => PathBuf::from(s),
            _ => self.main.clone(),
        }
    }

    /// Whether `file` is the main script (same folder, same file name).
    fn is_main(&self, file: &Path) -> bool {
        file.file_name().is_some() && file.file_name() == self.main.file_name()
    }
}

fn at(file: &Path, pos: Position) -> String {
    match (pos.line(), pos.position()) {
        (Some(l), Some(c)) => format!("{}:{l}:{c}", file.display()),
        (Some(l), None) => format!("{}:{l}", file.display()),
        _ => file.display().to_string(),
    }
}

/// The message of an import cycle: each import of the cycle with its file and position, from
/// the first import of the file that is imported again.
fn cycle_message(links: &[Link]) -> String {
    let steps: Vec<String> = links
        .iter()
        .map(|l| {
            format!(
                "{} imports \"{}\" ({})",
                at(&l.importer, l.pos),
                l.name,
                l.file.display()
            )
        })
        .collect();
    format!(
        "import cycle: {}, a script already being run; a script cannot import itself, directly \
         or through other scripts",
        steps.join(", then ")
    )
}

/// Resolves `import "name"` to `name.rhai` in one folder; rejects every other path, imports
/// that close a cycle, and files larger than the limit.
#[derive(Debug)]
pub(crate) struct SameFolderResolver {
    imports: Arc<Imports>,
    inner: FileModuleResolver,
}

impl SameFolderResolver {
    pub(crate) fn new(imports: Arc<Imports>) -> Self {
        SameFolderResolver {
            inner: FileModuleResolver::new_with_path(&imports.dir),
            imports,
        }
    }
}

/// Whether `name` is a bare script name: letters, digits, `_` and `-` only.
pub(crate) fn is_bare_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

impl ModuleResolver for SameFolderResolver {
    fn resolve(
        &self,
        engine: &Engine,
        source: Option<&str>,
        path: &str,
        pos: Position,
    ) -> Result<Shared<Module>, Box<EvalAltResult>> {
        if !is_bare_name(path) {
            return Err(EvalAltResult::ErrorRuntime(
                format!(
                    "import \"{path}\" is outside the sandbox: a script can only import scripts \
                     of its own folder ({}), by bare name, e.g. import \"steps\" for steps.rhai",
                    self.imports.dir.display()
                )
                .into(),
                pos,
            )
            .into());
        }
        let file = self.imports.file_of(path);
        let link = Link {
            importer: self.imports.source_file(source),
            name: path.to_string(),
            file: file.clone(),
            pos,
        };
        {
            let Ok(mut active) = self.imports.active.lock() else {
                return Err(
                    EvalAltResult::ErrorRuntime("import state poisoned".into(), pos).into(),
                );
            };
            let from = if self.imports.is_main(&file) {
                Some(0)
            } else {
                active.iter().position(|l| l.file == file)
            };
            if let Some(from) = from {
                let mut cycle: Vec<Link> = active[from..].to_vec();
                cycle.push(link);
                return Err(EvalAltResult::ErrorRuntime(cycle_message(&cycle).into(), pos).into());
            }
            if let Ok(meta) = std::fs::metadata(&file) {
                if meta.len() > self.imports.max_bytes {
                    return Err(EvalAltResult::ErrorRuntime(
                        format!(
                            "import \"{path}\": {} has {} bytes, more than the {} a script may \
                             have (limit max_script_bytes)",
                            file.display(),
                            meta.len(),
                            self.imports.max_bytes
                        )
                        .into(),
                        pos,
                    )
                    .into());
                }
            }
            active.push(link);
        }
        let result = self.inner.resolve(engine, None, path, pos);
        if let Ok(mut active) = self.imports.active.lock() {
            active.pop();
        }
        if result.is_ok() {
            if let Ok(mut files) = self.imports.files.lock() {
                if !files.contains(&file) {
                    files.push(file);
                }
            }
        }
        result
    }
}

/// A fresh engine with the limits and the sandbox for a script in `dir`.
pub(crate) fn engine(imports: Arc<Imports>, limits: &Limits) -> Engine {
    let mut engine = Engine::new();
    engine
        .set_max_operations(limits.max_operations)
        .set_max_call_levels(limits.max_call_levels)
        .set_max_string_size(limits.max_string_size)
        .set_max_array_size(limits.max_array_size)
        .set_max_map_size(limits.max_map_size)
        .set_max_modules(limits.max_modules)
        .set_max_expr_depths(128, 64)
        .set_strict_variables(true)
        .set_fail_on_invalid_map_property(true)
        .set_module_resolver(SameFolderResolver::new(imports));
    // `eval` compiles strings at run time outside the position tracking; scripts do not need it.
    engine.disable_symbol("eval");
    let start = Instant::now();
    let max_seconds = limits.max_seconds;
    engine.on_progress(move |ops| {
        if ops % 4096 == 0 && start.elapsed().as_secs_f64() > max_seconds {
            Some(Dynamic::from(format!(
                "the script ran longer than {max_seconds} s (limit max_seconds)"
            )))
        } else {
            None
        }
    });
    engine.on_print(|_| {});
    engine.on_debug(|_, _, _| {});
    engine
}
