//! A small XML writer: elements with attributes, indentation, attribute values escaped.

use std::fmt::Write as _;

/// Builds an XML document line by line.
pub(crate) struct XmlWriter {
    out: String,
    open: Vec<&'static str>,
}

impl XmlWriter {
    /// A document starting with the XML declaration.
    pub(crate) fn new() -> Self {
        Self {
            out: String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"),
            open: Vec::new(),
        }
    }

    fn start(&mut self, name: &str, attributes: &[(&str, String)]) {
        let indent = "  ".repeat(self.open.len());
        let _ = write!(self.out, "{indent}<{name}");
        for (key, value) in attributes {
            let _ = write!(self.out, " {key}=\"{}\"", escape(value));
        }
    }

    /// Opens `<name attributes…>`; closed by [`Self::close`].
    pub(crate) fn open(&mut self, name: &'static str, attributes: &[(&str, String)]) {
        self.start(name, attributes);
        self.out.push_str(">\n");
        self.open.push(name);
    }

    /// Writes an empty element `<name attributes…/>`.
    pub(crate) fn empty(&mut self, name: &str, attributes: &[(&str, String)]) {
        self.start(name, attributes);
        self.out.push_str("/>\n");
    }

    /// Writes a comment line (`--` is replaced so the comment stays well formed).
    pub(crate) fn comment(&mut self, text: &str) {
        let indent = "  ".repeat(self.open.len());
        let _ = writeln!(self.out, "{indent}<!-- {} -->", text.replace("--", "- -"));
    }

    /// Closes the innermost open element.
    pub(crate) fn close(&mut self) {
        if let Some(name) = self.open.pop() {
            let indent = "  ".repeat(self.open.len());
            let _ = writeln!(self.out, "{indent}</{name}>");
        }
    }

    /// The document, every open element closed.
    pub(crate) fn finish(mut self) -> String {
        while !self.open.is_empty() {
            self.close();
        }
        self.out
    }
}

/// `value` with `& < > " '` replaced by their entities.
pub(crate) fn escape(value: &str) -> String {
    let mut out = String::with_capacity(value.len());
    for c in value.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// Numbers separated by spaces, each in Rust's shortest round-trip form (no exponent), so the
/// file carries every f64 exactly.
pub(crate) fn nums(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v}"))
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attributes_are_escaped() {
        let mut w = XmlWriter::new();
        w.open("a", &[("name", "x\"<&>'y".into())]);
        w.empty("b", &[("v", nums(&[0.1, -2.0, 1e-4]))]);
        let text = w.finish();
        assert!(
            text.contains("name=\"x&quot;&lt;&amp;&gt;&apos;y\""),
            "{text}"
        );
        assert!(text.contains("v=\"0.1 -2 0.0001\""), "{text}");
        assert!(text.ends_with("</a>\n"), "{text}");
    }

    #[test]
    fn numbers_round_trip() {
        for v in [0.113_f64, 1.0 / 3.0, -0.2, 2e-4, 76.4 - 51.8] {
            assert_eq!(nums(&[v]).parse::<f64>().unwrap(), v);
        }
    }
}
