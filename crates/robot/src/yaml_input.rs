//! Reading configuration files safely: a bounded read, and a linear pre-scan of the YAML text
//! that rejects what the formats never need before the parser sees it.
//!
//! - Files larger than [`MAX_FILE_BYTES`] are refused while reading (a read of `/dev/zero`
//!   ends after that many bytes).
//! - Nesting deeper than [`MAX_NESTING`] levels is refused (the scenario and robot formats need
//!   at most five: `swings` → entry → `via` → point). Block indentation levels, compact
//!   sequence dashes (`- - -`) and flow brackets (`[`, `{`) all count.
//! - YAML aliases (`*name`) are refused: the formats have no use for them, and a few of them
//!   can expand a small file into an enormous one ("billion laughs").

use std::io::Read;
use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::{ConfigError, ConfigErrorKind};

/// Largest configuration file read (bytes): 16 MiB.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// Deepest nesting of collections accepted in a configuration file.
pub const MAX_NESTING: usize = 32;

/// Reads `path` as UTF-8 text of at most [`MAX_FILE_BYTES`] bytes and pre-scans it
/// ([`check_yaml_text`]).
pub fn read_config_text(path: &Path) -> Result<String, ConfigError> {
    let file = std::fs::File::open(path).map_err(|e| ConfigError::io(path, &e))?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| ConfigError::io(path, &e))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ConfigError {
            file: path.to_path_buf(),
            kind: ConfigErrorKind::TooLarge {
                limit_bytes: MAX_FILE_BYTES,
            },
        });
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        ConfigError::io(
            path,
            &std::io::Error::new(std::io::ErrorKind::InvalidData, e.utf8_error()),
        )
    })?;
    check_yaml_text(&text, path)?;
    Ok(text)
}

/// Pre-scans YAML `text` in one linear pass: rejects nesting deeper than [`MAX_NESTING`] and
/// aliases, with the line and column of the first offence. `path` names the file in errors.
pub fn check_yaml_text(text: &str, path: &Path) -> Result<(), ConfigError> {
    let at = |line: usize, column: usize, message: String| ConfigError {
        file: path.to_path_buf(),
        kind: ConfigErrorKind::Syntax {
            line: Some(line),
            column: Some(column),
            message,
        },
    };
    let too_deep = |line: usize, column: usize| {
        at(
            line,
            column,
            format!(
                "collections nested deeper than {MAX_NESTING} levels (the format needs at most 5)"
            ),
        )
    };
    // Indentation of the open block collections.
    let mut indents: Vec<usize> = Vec::new();
    // Open flow brackets.
    let mut flow = 0usize;
    // Inside a multi-line quoted scalar: the quote character.
    let mut quote: Option<char> = None;
    for (l, line) in text.lines().enumerate() {
        let line_no = l + 1;
        let chars: Vec<char> = line.chars().collect();
        let mut i = 0;
        if quote.is_none() && flow == 0 {
            let indent = chars.iter().take_while(|&&c| c == ' ').count();
            let rest = &chars[indent..];
            if rest.is_empty() || rest[0] == '#' {
                continue;
            }
            while indents.last().is_some_and(|&top| top >= indent) {
                indents.pop();
            }
            indents.push(indent);
            i = indent;
            // Compact nested sequences: "- - - x" opens one level per dash.
            while i < chars.len() && chars[i] == '-' && chars.get(i + 1).is_none_or(|c| *c == ' ') {
                i += 1;
                while i < chars.len() && chars[i] == ' ' {
                    i += 1;
                }
                indents.push(i);
                if indents.len() > MAX_NESTING {
                    return Err(too_deep(line_no, i));
                }
            }
            if indents.len() > MAX_NESTING {
                return Err(too_deep(line_no, indent + 1));
            }
        }
        let mut prev = if i == 0 { ' ' } else { chars[i - 1] };
        while i < chars.len() {
            let c = chars[i];
            if let Some(q) = quote {
                if q == '"' && c == '\\' {
                    i += 2;
                    prev = ' ';
                    continue;
                }
                if c == q {
                    if q == '\'' && chars.get(i + 1) == Some(&'\'') {
                        i += 2;
                        continue;
                    }
                    quote = None;
                }
                prev = c;
                i += 1;
                continue;
            }
            let token_start = prev == ' ' || prev == '\t' || "[{,:-?".contains(prev);
            match c {
                '#' if prev == ' ' || prev == '\t' || i == 0 => break,
                '"' | '\'' if token_start => quote = Some(c),
                '[' | '{' => {
                    flow += 1;
                    if indents.len() + flow > MAX_NESTING {
                        return Err(too_deep(line_no, i + 1));
                    }
                }
                ']' | '}' => flow = flow.saturating_sub(1),
                '*' if token_start
                    && chars
                        .get(i + 1)
                        .is_some_and(|n| !n.is_whitespace() && !",[]{}".contains(*n)) =>
                {
                    let name: String = chars[i + 1..]
                        .iter()
                        .take_while(|n| !n.is_whitespace() && !",[]{}".contains(**n))
                        .collect();
                    return Err(at(
                        line_no,
                        i + 1,
                        format!(
                            "YAML aliases (*{name}) are not supported in scenario and robot \
                             files: write the value out (aliases can expand a small file into \
                             an enormous one)"
                        ),
                    ));
                }
                _ => {}
            }
            prev = c;
            i += 1;
        }
    }
    Ok(())
}

/// Deserializes YAML `text` after [`check_yaml_text`]; errors carry `path` and the position.
pub fn parse_yaml<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T, ConfigError> {
    check_yaml_text(text, path)?;
    serde_yaml::from_str(text).map_err(|e| ConfigError::yaml(path, &e))
}
