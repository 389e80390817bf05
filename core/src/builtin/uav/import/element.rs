//! An element of the authors' XML configs, read with its path for messages (`layer[2].uav[1]`),
//! and its values read strictly.

use std::str::FromStr;

use roxmltree::Node;

use crate::error::Problem;

pub(super) fn problem(location: impl Into<String>, message: impl Into<String>) -> Problem {
    Problem::new(location, message)
}

/// An XML element with its path, for messages.
pub(super) struct Element<'a, 'input> {
    pub(super) node: Node<'a, 'input>,
    pub(super) path: String,
}

impl<'a, 'input> Element<'a, 'input> {
    pub(super) fn root(node: Node<'a, 'input>) -> Result<Self, Problem> {
        if node.tag_name().name() != "UAVSim" {
            return Err(problem(
                "file",
                format!(
                    "the root element is <{}>; expected <UAVSim> (one of the authors' simulator configs)",
                    node.tag_name().name()
                ),
            ));
        }
        Ok(Self { node, path: String::new() })
    }

    /// The path of a field of this element.
    pub(super) fn at(&self, field: &str) -> String {
        if self.path.is_empty() { field.to_string() } else { format!("{}.{field}", self.path) }
    }

    /// Every child element of that name, in document order, with indexed paths.
    pub(super) fn children(&self, name: &str) -> Vec<Self> {
        self.node
            .children()
            .filter(|n| n.is_element() && n.tag_name().name() == name)
            .enumerate()
            .map(|(i, node)| Self { node, path: self.at(&format!("{name}[{i}]")) })
            .collect()
    }

    /// The child element of that name, if any; one that appears twice is refused (which one
    /// would count is not for the importer to guess).
    pub(super) fn find(&self, name: &str) -> Result<Option<Self>, Problem> {
        let mut found = self.node.children().filter(|n| n.is_element() && n.tag_name().name() == name);
        let Some(node) = found.next() else { return Ok(None) };
        if let Some(again) = found.next() {
            let line = again.document().text_pos_at(again.range().start).row;
            return Err(problem(
                self.at(name),
                format!("appears more than once (again on line {line}); expected once"),
            ));
        }
        Ok(Some(Self { node, path: self.at(name) }))
    }

    /// The child element of that name.
    pub(super) fn child(&self, name: &str) -> Result<Self, Problem> {
        self.find(name)?.ok_or_else(|| problem(self.at(name), "is required but missing"))
    }

    /// The trimmed text of this element, which holds only text (a comment or an element
    /// inside a value is refused rather than read as part of it or not).
    pub(super) fn own_text(&self) -> Result<&'a str, Problem> {
        if self.node.children().any(|n| !n.is_text()) {
            return Err(problem(&self.path, "holds a comment or an element inside its value; expected plain text"));
        }
        Ok(self.node.text().unwrap_or_default().trim())
    }

    /// The trimmed text of a required child element.
    pub(super) fn text(&self, name: &str) -> Result<&'a str, Problem> {
        self.child(name)?.own_text()
    }

    /// A required child element read as a value of `T`, described as `kind` in errors.
    pub(super) fn number<T: FromStr>(&self, name: &str, kind: &str) -> Result<T, Problem> {
        let text = self.text(name)?;
        text.parse().map_err(|_| problem(self.at(name), format!("expected {kind}, got {text:?}")))
    }

    /// A required child element read as a finite number.
    pub(super) fn real(&self, name: &str) -> Result<f64, Problem> {
        let value: f64 = self.number(name, "a number")?;
        if value.is_finite() { Ok(value) } else { Err(problem(self.at(name), format!("must be finite, got {value}"))) }
    }

    /// A required child element read as `true` or `false`.
    pub(super) fn flag(&self, name: &str) -> Result<bool, Problem> {
        let text = self.text(name)?;
        match text.to_ascii_lowercase().as_str() {
            "true" => Ok(true),
            "false" => Ok(false),
            _ => Err(problem(self.at(name), format!("expected true or false, got {text:?}"))),
        }
    }
}

pub(super) const WHOLE: &str = "a whole number of 0 or more";
pub(super) const INTEGER: &str = "a whole number";
