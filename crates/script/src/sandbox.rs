//! The sandboxed engine: no file or network access except importing scripts of the script's
//! own folder by bare name, and resource limits on every run.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rhai::module_resolvers::FileModuleResolver;
use rhai::{Dynamic, Engine, EvalAltResult, Module, ModuleResolver, Position, Shared};

use crate::limits::Limits;

/// Resolves `import "name"` to `name.rhai` in one folder; rejects every other path.
#[derive(Debug)]
pub(crate) struct SameFolderResolver {
    dir: PathBuf,
    inner: FileModuleResolver,
}

impl SameFolderResolver {
    pub(crate) fn new(dir: &Path) -> Self {
        SameFolderResolver {
            dir: dir.to_path_buf(),
            inner: FileModuleResolver::new_with_path(dir),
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
        _source: Option<&str>,
        path: &str,
        pos: Position,
    ) -> Result<Shared<Module>, Box<EvalAltResult>> {
        if !is_bare_name(path) {
            return Err(EvalAltResult::ErrorRuntime(
                format!(
                    "import \"{path}\" is outside the sandbox: a script can only import scripts \
                     of its own folder ({}), by bare name, e.g. import \"steps\" for steps.rhai",
                    self.dir.display()
                )
                .into(),
                pos,
            )
            .into());
        }
        self.inner.resolve(engine, None, path, pos)
    }
}

/// A fresh engine with the limits and the sandbox for a script in `dir`.
pub(crate) fn engine(dir: &Path, limits: &Limits) -> Engine {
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
        .set_module_resolver(SameFolderResolver::new(dir));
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
