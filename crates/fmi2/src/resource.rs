//! The resource location of fmi2Instantiate: a `file:` URI of the unpacked FMU's resources/
//! folder, in any of the forms importers pass; and file parameters relative to it.

use std::path::{Path, PathBuf};

/// The file a path parameter `name` = `param` names: an absolute path as it is, a relative one
/// inside the resources folder (an error when the importer gave none).
pub fn resource_path(name: &str, param: &str, resources: Option<&Path>) -> Result<PathBuf, String> {
    let p = Path::new(param);
    if p.is_absolute() {
        return Ok(p.to_path_buf());
    }
    match resources {
        Some(r) => Ok(r.join(p)),
        None => Err(format!(
            "{name} '{param}' is a relative path but the importer gave no resource location; \
             give an absolute path"
        )),
    }
}

/// The folder a resource URI names, or why it names none.
///
/// Accepted: `file:///abs/path`, `file:/abs/path`, `file://localhost/abs/path`, a trailing
/// slash, percent-encoded bytes (`%20`), and a plain absolute path. `None` (a NULL location)
/// gives `Ok(None)`.
pub fn resource_dir(uri: Option<&str>) -> Result<Option<PathBuf>, String> {
    let Some(uri) = uri else { return Ok(None) };
    if uri.is_empty() {
        return Ok(None);
    }
    let rest = if let Some(r) = uri.strip_prefix("file://") {
        // An authority: empty or localhost.
        if r.starts_with('/') {
            r
        } else if let Some(r) = r.strip_prefix("localhost") {
            r
        } else {
            return Err(format!(
                "resource location '{uri}' names a remote host; only local file: URIs are supported"
            ));
        }
    } else if let Some(r) = uri.strip_prefix("file:") {
        r
    } else if uri.starts_with('/') {
        uri
    } else {
        return Err(format!(
            "resource location '{uri}' is not a file: URI or an absolute path"
        ));
    };
    if !rest.starts_with('/') {
        return Err(format!("resource location '{uri}' has no absolute path"));
    }
    let decoded = percent_decode(rest).ok_or_else(|| {
        format!("resource location '{uri}' has a malformed percent escape or is not UTF-8")
    })?;
    let trimmed = decoded.trim_end_matches('/');
    Ok(Some(PathBuf::from(if trimmed.is_empty() {
        "/"
    } else {
        trimmed
    })))
}

fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(s: &str) -> Option<PathBuf> {
        resource_dir(Some(s)).unwrap()
    }

    #[test]
    fn every_uri_form_names_the_same_folder() {
        let want = Some(PathBuf::from("/tmp/a b/resources"));
        for s in [
            "file:///tmp/a%20b/resources",
            "file:/tmp/a%20b/resources",
            "file:///tmp/a%20b/resources/",
            "file://localhost/tmp/a%20b/resources",
            "file:///tmp/a b/resources",
            "/tmp/a b/resources/",
        ] {
            assert_eq!(dir(s), want, "{s}");
        }
        assert_eq!(resource_dir(None).unwrap(), None);
    }

    #[test]
    fn remote_and_malformed_locations_are_errors() {
        assert!(resource_dir(Some("file://server/share")).is_err());
        assert!(resource_dir(Some("http://x/y")).is_err());
        assert!(resource_dir(Some("file:///a%2")).is_err());
        assert!(resource_dir(Some("file:relative")).is_err());
    }
}
