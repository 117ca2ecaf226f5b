//! Errors of material files: what went wrong and where, in words for the person who wrote the
//! file. Names taken from the file are shown with non-ASCII characters escaped, so that
//! look-alikes (`аlbedo` with a Cyrillic `а`) never read as the name they imitate; messages of
//! the `ron` and `serde` internals are translated.

use crate::error::GraphError;
use crate::graph::Location;
use crate::limits::LimitError;
use crate::suggest::closest;
use crate::suggest::did_you_mean as suggest;

/// A problem in a material file, with where it is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{location}: {}", shown(&.kind.to_string()))]
pub struct MaterialError {
    pub location: Location,
    pub kind: MaterialErrorKind,
}

impl MaterialError {
    /// The message without the location, names from the file escaped (see [`shown`]).
    pub fn message(&self) -> String {
        shown(&self.kind.to_string())
    }
}

/// Every error of one file, in file order (independent problems are all reported).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n"))]
pub struct MaterialErrors(pub Vec<MaterialError>);

impl MaterialErrors {
    /// The first error (there is always one).
    pub fn first(self) -> MaterialError {
        self.0.into_iter().next().unwrap_or_else(|| MaterialError {
            location: Location {
                file: String::new(),
                line: 0,
                column: 0,
            },
            kind: MaterialErrorKind::Compile("unknown error".into()),
        })
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialErrorKind {
    #[error("syntax error: {0}")]
    Syntax(String),
    #[error("cannot read the file: {0}")]
    Io(String),
    #[error("the file is not valid UTF-8 (first bad byte here)")]
    NotUtf8,
    #[error("{0}")]
    Limit(LimitError),
    #[error("{context} has no field `{field}`{}; fields: {known}", suggest(.suggestion))]
    UnknownField {
        context: String,
        field: String,
        known: String,
        suggestion: Option<String>,
    },
    #[error("key `{key}` appears twice in {section} (first at line {first_line})")]
    DuplicateKey {
        section: String,
        key: String,
        first_line: usize,
    },
    #[error("node id `{id}` is declared twice (first at line {first_line})")]
    DuplicateId { id: String, first_line: usize },
    #[error(
        "node id `{id}` is used by two nodes after subgraph expansion (an instance `{instance}` creates `{id}` too)"
    )]
    DuplicateExpandedId { id: String, instance: String },
    #[error("node id `{id}` may not start with `@` (reserved for builtins)")]
    ReservedId { id: String },
    #[error("unknown node kind `{kind}`{}", suggest(.suggestion))]
    UnknownKind {
        kind: String,
        suggestion: Option<String>,
    },
    #[error("node `{node}`: {message}")]
    BadOptions { node: String, message: String },
    #[error("node `{node}` input `{port}` refers to `{target}`, which is not declared{}", suggest(.suggestion))]
    DanglingReference {
        node: String,
        port: String,
        target: String,
        suggestion: Option<String>,
    },
    #[error("unknown builtin `@{name}`{}; builtins: {known}", suggest(.suggestion))]
    UnknownBuiltin {
        name: String,
        suggestion: Option<String>,
        known: String,
    },
    #[error("a constant of {count} floats matches no type (1 = f32, 2-4 = vecN, 9 = mat3)")]
    BadConstant { count: usize },
    #[error("uniform `{id}`: {message}")]
    BadUniform { id: String, message: String },
    #[error("subgraph `{name}`: {message}")]
    BadSubgraph { name: String, message: String },
    /// The `environment` image cannot be used: an empty path, or (when the file is read from
    /// disk) a file that is missing or unreadable.
    #[error("environment `{path}`: {message}")]
    BadEnvironment { path: String, message: String },
    /// A check the linker owns (ports, the `color` output, cycles), located in the file.
    #[error("{0}")]
    Graph(GraphError),
    #[error("{0}")]
    Compile(String),
}

/// `text` with every character outside printable ASCII written as `\u{...}`.
pub fn shown(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_ascii_graphic() || c == ' ' || c == '\n' {
            out.push(c);
        } else {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        }
    }
    out
}

pub(crate) use crate::link::list;

/// What a Rust schema struct is called in words.
fn context_name(outer: Option<&str>) -> String {
    match outer {
        Some("Material") | None => "the material".into(),
        Some("NodeDecl") => "a node".into(),
        Some("SubgraphDecl") => "a subgraph".into(),
        Some("TextureDecl") => "a texture".into(),
        Some("UniformDecl") => "a uniform".into(),
        Some(other) => format!("`{other}`"),
    }
}

/// Translates a `ron` error into words about the material file.
pub(crate) fn from_ron(code: &ron::Error, max_nesting: usize) -> MaterialErrorKind {
    use ron::Error as E;
    match code {
        E::NoSuchStructField {
            expected,
            found,
            outer,
        } => MaterialErrorKind::UnknownField {
            context: context_name(outer.as_deref()),
            field: found.clone(),
            known: list(expected),
            suggestion: closest(found, expected.iter().copied()).map(str::to_string),
        },
        E::MissingStructField { field, outer } => MaterialErrorKind::Syntax(format!(
            "{} needs the field `{field}`",
            context_name(outer.as_deref())
        )),
        E::DuplicateStructField { field, outer } => MaterialErrorKind::Syntax(format!(
            "field `{field}` appears twice in {}",
            context_name(outer.as_deref())
        )),
        E::ExceededRecursionLimit => MaterialErrorKind::Syntax(format!(
            "values nest too deeply (more than the limit of {max_nesting})"
        )),
        E::ExpectedDifferentStructName { expected, found } => {
            MaterialErrorKind::Syntax(format!("expected `{expected}(...)`, found `{found}(...)`"))
        }
        E::ExpectedStringEnd => {
            MaterialErrorKind::Syntax("a string is not closed (missing `\"`)".into())
        }
        other => MaterialErrorKind::Syntax(other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_alikes_and_controls_are_escaped() {
        assert_eq!(shown("albedo"), "albedo");
        assert_eq!(shown("\u{430}lbedo"), "\\u{430}lbedo");
        assert_eq!(shown("a\tb\u{202e}"), "a\\u{9}b\\u{202e}");
    }
}
