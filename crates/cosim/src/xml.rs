//! XML helpers over roxmltree: parsing with positioned errors, elements by local name (the
//! SSP and FMI namespaces' prefixes vary between tools), required and typed attributes.

use roxmltree::{Document, Node};

use crate::error::{CosimError, Pos, Result};

/// Parses `text` (the contents of `file`), mapping a syntax error to [`CosimError::Xml`].
pub fn parse<'a>(file: &str, text: &'a str) -> Result<Document<'a>> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        ..Default::default()
    };
    Document::parse_with_options(text, options).map_err(|e| {
        let p = e.pos();
        CosimError::Xml {
            file: file.to_string(),
            pos: Pos {
                line: p.row,
                col: p.col,
            },
            message: e.to_string(),
        }
    })
}

/// Where `node` starts.
pub fn pos(node: Node) -> Pos {
    let p = node.document().text_pos_at(node.range().start);
    Pos {
        line: p.row,
        col: p.col,
    }
}

/// The element children of `node` with local name `name`.
pub fn children<'a, 'i>(
    node: Node<'a, 'i>,
    name: &'static str,
) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

/// The first element child of `node` named `name`, if any.
pub fn child<'a, 'i>(node: Node<'a, 'i>, name: &'static str) -> Option<Node<'a, 'i>> {
    children(node, name).next()
}

/// An [`CosimError::Invalid`] about `node`.
pub fn invalid(file: &str, node: Node, message: impl Into<String>) -> CosimError {
    CosimError::Invalid {
        file: file.to_string(),
        pos: pos(node),
        element: node.tag_name().name().to_string(),
        message: message.into(),
    }
}

/// The attribute `name` of `node`, or an error naming both.
pub fn required<'a>(file: &str, node: Node<'a, '_>, name: &str) -> Result<&'a str> {
    node.attribute(name)
        .ok_or_else(|| invalid(file, node, format!("missing attribute `{name}`")))
}

/// The attribute `name` of `node` parsed as `T`, if present.
pub fn parsed<T: std::str::FromStr>(file: &str, node: Node, name: &str) -> Result<Option<T>> {
    match node.attribute(name) {
        None => Ok(None),
        Some(text) => text.trim().parse::<T>().map(Some).map_err(|_| {
            invalid(
                file,
                node,
                format!(
                    "attribute `{name}` = \"{text}\" is not a valid {}",
                    std::any::type_name::<T>()
                ),
            )
        }),
    }
}

/// An xs:boolean: `true`, `false`, `1` or `0`.
pub fn boolean(file: &str, node: Node, name: &str) -> Result<Option<bool>> {
    match node.attribute(name).map(str::trim) {
        None => Ok(None),
        Some("true" | "1") => Ok(Some(true)),
        Some("false" | "0") => Ok(Some(false)),
        Some(other) => Err(invalid(
            file,
            node,
            format!("attribute `{name}` = \"{other}\" is not a boolean (true, false, 1, 0)"),
        )),
    }
}
