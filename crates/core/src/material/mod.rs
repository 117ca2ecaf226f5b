//! RON material files: the schema, loading into a [`Graph`] with errors that carry
//! `file:line:col`, and saving a graph back (load -> save -> load is the identity).
//!
//! ```ron
//! // A textured, lit material. Node ids are free text: they name nodes in errors and in the
//! // reflection, and never reach the shader source.
//! Material(
//!     name: "textured",
//!     // Textures become `texture` nodes under these ids. `source` is a path relative to this
//!     // file, or a role the renderer fills: @environment, @irradiance, @specular, @checker...
//!     textures: {
//!         "albedo": (source: "textures/albedo.png", color_space: "srgb"),
//!     },
//!     // Named run-time values (fields of the material uniform block).
//!     uniforms: {
//!         "tint": (type: "vec3", default: [1.0, 0.9, 0.8]),
//!     },
//!     nodes: {
//!         // kind: a registered node kind (or a subgraph below); options are compile-time
//!         // choices, params override uniform defaults, inputs connect:
//!         //   "node"            first output of a node
//!         //   ("node", "port")  a named output
//!         //   "@uv0"            a builtin (position, normal, tangent, uv0, uv1, color,
//!         //                     occlusion, view_dir, light_dir0, light_color0, ...)
//!         //   0.5, [1, 0, 0]    a constant (f32, vec2, vec3, vec4 or mat3 by count)
//!         "base": (kind: "math", options: { "op": "multiply", "type": "vec3" },
//!                  inputs: { "a": "tint", "b": [0.5, 0.5, 0.5] }),
//!     },
//!     // `color` is required: vec4, vec3 (alpha 1) or f32.
//!     outputs: { "color": "base" },
//!     // Optional: an equirect `.hdr` / `.exr` (relative to this file) that a host without a
//!     // scene environment of its own bakes the environment roles from (the Bevy plugin).
//!     environment: "../hdri/courtyard_256x128.hdr",
//! )
//! ```
//!
//! Subgraphs are declared in `subgraphs: { "name": (nodes: {...}, inputs: { "x": [("node",
//! "port"), ...] }, outputs: { "y": ("node", "port") }) }` and used as `kind: "name"`.

mod by_shape;
mod checks;
mod errors;
mod loader;
mod strict_ron;
/// The RON position scanner lives below both loaders (materials and scenes).
pub use crate::locate;

pub use errors::{MaterialError, MaterialErrorKind, MaterialErrors, shown};

use crate::graph::{Graph, Location, Source};
use crate::input::{self, InputError};
use crate::limits::{Limit, LimitError, Limits};
use crate::registry::Registry;
use crate::signature::OptionValue;
use locate::Pos;
use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::path::Path;

/// Map entries in file order, duplicates kept (so they can be reported).
#[derive(Debug, Clone, PartialEq)]
pub struct Entries<T>(pub Vec<(String, T)>);

impl<T> Default for Entries<T> {
    fn default() -> Self {
        Entries(Vec::new())
    }
}

impl<T> Entries<T> {
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    pub fn get(&self, key: &str) -> Option<&T> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }
}

impl<T: Serialize> Serialize for Entries<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Entries<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Entries<T>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a map")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = a.next_entry()? {
                    out.push((k, v));
                }
                Ok(Entries(out))
            }
        }
        d.deserialize_map(V(std::marker::PhantomData))
    }
}

/// One or more floats, nested lists flattened (`[[1, 0, 0], [0, 1, 0], [0, 0, 1]]`). Read by
/// its shape ([`by_shape`]), written untagged.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Floats {
    One(f32),
    Many(Vec<Floats>),
}

impl Floats {
    pub fn flatten(&self) -> Vec<f32> {
        match self {
            Floats::One(x) => vec![*x],
            Floats::Many(v) => v.iter().flat_map(Floats::flatten).collect(),
        }
    }
    fn from_flat(v: &[f32]) -> Floats {
        if v.len() == 1 {
            Floats::One(v[0])
        } else {
            Floats::Many(v.iter().map(|x| Floats::One(*x)).collect())
        }
    }
}

/// What feeds an input: see the module docs. Read by its shape ([`by_shape`]), written
/// untagged.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum InputRef {
    Port(String, String),
    Node(String),
    Value(Floats),
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TextureDecl {
    pub source: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dimension: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color_space: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub address: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UniformDecl {
    #[serde(rename = "type")]
    pub ty: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub default: Option<Floats>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeDecl {
    pub kind: String,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub options: Entries<OptionValue>,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub params: Entries<Floats>,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub inputs: Entries<InputRef>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubgraphDecl {
    pub nodes: Entries<NodeDecl>,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub inputs: Entries<Vec<(String, String)>>,
    pub outputs: Entries<InputRef>,
}

/// The file format.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Material", deny_unknown_fields)]
pub struct MaterialFile {
    pub name: String,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub textures: Entries<TextureDecl>,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub uniforms: Entries<UniformDecl>,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub subgraphs: Entries<SubgraphDecl>,
    #[serde(default)]
    pub nodes: Entries<NodeDecl>,
    pub outputs: Entries<InputRef>,
    /// An equirect HDR / EXR image, relative to the file, that the environment roles are baked
    /// from where the host has no scene environment ([`crate::EnvironmentSource`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub environment: Option<String>,
}

/// Reads and loads a material file (limits: [`Limits::default`]).
pub fn load_file(path: &Path, registry: &Registry) -> Result<Graph, MaterialError> {
    load_file_with(path, registry, &Limits::default()).map_err(MaterialErrors::first)
}

/// Reads and loads a material file under `limits`, reporting every independent error. Only a
/// regular file is read (a FIFO or device is refused), at most `limits.max_material_bytes`.
pub fn load_file_with(
    path: &Path,
    registry: &Registry,
    limits: &Limits,
) -> Result<Graph, MaterialErrors> {
    let file = path.display().to_string();
    let text = read_text(path, limits)?;
    let graph = load_str_with(&text, &file, registry, limits)?;
    check_environment_file(&graph, path)?;
    Ok(graph)
}

/// The `environment` image a graph loaded from `path` names is a readable file (relative to
/// the material file's folder); otherwise an error at the line that names it.
fn check_environment_file(graph: &Graph, path: &Path) -> Result<(), MaterialErrors> {
    let Some(env) = &graph.environment else {
        return Ok(());
    };
    let image = path.parent().unwrap_or(Path::new("")).join(&env.path);
    match std::fs::File::open(&image).and_then(|f| f.metadata()) {
        Ok(m) if m.is_file() => Ok(()),
        result => {
            let message = match result {
                Ok(_) => format!("{} is not a file", image.display()),
                Err(e) => format!("cannot read {}: {e}", image.display()),
            };
            Err(MaterialErrors(vec![MaterialError {
                location: env.location.clone().unwrap_or_else(|| Location {
                    file: path.display().to_string(),
                    line: 0,
                    column: 0,
                }),
                kind: MaterialErrorKind::BadEnvironment {
                    path: env.path.clone(),
                    message,
                },
            }]))
        }
    }
}

/// The graph's [`crate::EnvironmentSource`] from the file's `environment`, located; an empty
/// path is an error.
fn environment_source(
    decl: &MaterialFile,
    file: &str,
    spans: &locate::SpanTree<'_>,
) -> Result<Option<crate::EnvironmentSource>, MaterialError> {
    let Some(path) = &decl.environment else {
        return Ok(None);
    };
    let pos = spans.find(&["environment"]);
    let location = Location {
        file: file.to_string(),
        line: pos.line,
        column: pos.column,
    };
    if path.trim().is_empty() {
        return Err(MaterialError {
            location,
            kind: MaterialErrorKind::BadEnvironment {
                path: path.clone(),
                message: "the path is empty (name an equirect .hdr or .exr file)".into(),
            },
        });
    }
    Ok(Some(crate::EnvironmentSource {
        path: path.clone(),
        location: Some(location),
    }))
}

/// The text of a material file: bounded, regular files only, UTF-8 (the first invalid byte
/// located). Errors about the whole file have line 0.
pub fn read_text(path: &Path, limits: &Limits) -> Result<String, MaterialErrors> {
    let file = path.display().to_string();
    let at = |line, column, kind| {
        MaterialErrors(vec![MaterialError {
            location: Location {
                file: file.clone(),
                line,
                column,
            },
            kind,
        }])
    };
    let bytes = input::read_bounded(path, Limit::MaterialBytes, limits.max_material_bytes)
        .map_err(|e| match e {
            InputError::Limit { error, .. } => at(0, 0, MaterialErrorKind::Limit(error)),
            other => at(0, 0, MaterialErrorKind::Io(other.to_string())),
        })?;
    String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        // Valid up to here, so this cannot fail; columns count characters.
        let good = std::str::from_utf8(good).unwrap_or_default();
        let line = good.matches('\n').count() + 1;
        let column = good.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        at(line, column, MaterialErrorKind::NotUtf8)
    })
}

/// `default: [1, 2, 3]` rather than `default: Some([1, 2, 3])`, in reading and writing.
fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// `ron` with the nesting limit: nested values recurse about twice per bracket, and the bound
/// keeps its descent short even before `too_deep` has answered.
fn ron_under(limits: &Limits) -> ron::Options {
    ron_options().with_recursion_limit(limits.max_nesting.saturating_mul(4).saturating_add(32))
}

/// Parses RON text into a material file (syntax and shape errors with line:col).
pub fn parse(text: &str, file: &str) -> Result<MaterialFile, MaterialError> {
    parse_with(text, file, &Limits::default())
}

/// [`parse`] under `limits` (nesting depth). A UTF-8 byte-order mark is skipped.
pub fn parse_with(text: &str, file: &str, limits: &Limits) -> Result<MaterialFile, MaterialError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // Most files lie in the strict reader's subset of RON ([`strict_ron`]), which reads them
    // in one pass. It counts the same brackets as the depth check and gives up past the same
    // depth, so a file it reads needs no depth check; for any other file `ron` answers, and
    // reports every error.
    if let Some(decl) = strict_ron::from_str(text, limits.max_nesting) {
        return Ok(decl);
    }
    let too_deep = locate::too_deep(text, limits.max_nesting);
    parse_checked(text, file, limits, too_deep)
}

/// [`parse_with`] by `ron`, once the depth check's answer `too_deep` is known.
fn parse_checked(
    text: &str,
    file: &str,
    limits: &Limits,
    too_deep: Option<Pos>,
) -> Result<MaterialFile, MaterialError> {
    let at = |pos: Pos, kind| MaterialError {
        location: Location {
            file: file.to_string(),
            line: pos.line,
            column: pos.column,
        },
        kind,
    };
    let too_deep_error = |pos| {
        let error = LimitError {
            which: Limit::Nesting,
            what: "the nesting depth of brackets".into(),
            found: limits.max_nesting as u64 + 1,
            limit: limits.max_nesting as u64,
        };
        at(pos, MaterialErrorKind::Limit(error))
    };
    if let Some(pos) = too_deep {
        return Err(too_deep_error(pos));
    }
    ron_under(limits)
        .from_str::<MaterialFile>(text)
        .map_err(|e| {
            let pos = Pos {
                line: e.span.start.line,
                column: e.span.start.col,
            };
            match locate::string_spanning_lines(text, pos) {
                Some(start) => at(
                    start,
                    MaterialErrorKind::Syntax(
                        "this string is not closed on its line (missing `\"`)".into(),
                    ),
                ),
                None => at(pos, errors::from_ron(&e.code, limits.max_nesting)),
            }
        })
}

/// Loads RON text (`file` names it in errors) into a graph (limits: [`Limits::default`]).
pub fn load_str(text: &str, file: &str, registry: &Registry) -> Result<Graph, MaterialError> {
    load_str_with(text, file, registry, &Limits::default()).map_err(MaterialErrors::first)
}

/// Material files at least this long (bytes) are parsed and position-scanned on two threads:
/// below it a thread costs more than it saves.
const SCAN_BESIDE_ABOVE: usize = 256 * 1024;

/// Loads RON text under `limits`, reporting every independent error in file order.
pub fn load_str_with(
    text: &str,
    file: &str,
    registry: &Registry,
    limits: &Limits,
) -> Result<Graph, MaterialErrors> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // The reader and the position scanner read the same text independently; a large file has
    // them run side by side.
    let failed = |e| MaterialErrors(vec![e]);
    let (decl, spans) = if text.len() >= SCAN_BESIDE_ABOVE {
        std::thread::scope(|scope| {
            let scanned = scope.spawn(|| locate::scan(text));
            let decl = parse_with(text, file, limits);
            // The scanner does not panic on any text (its tests feed it malformed files).
            let spans = scanned
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            Ok((decl.map_err(failed)?, spans))
        })?
    } else {
        let decl = parse_with(text, file, limits).map_err(failed)?;
        (decl, locate::scan(text))
    };
    if let Some((pos, len)) = spans.long_key(limits.max_identifier_len) {
        let error = limits
            .check(Limit::IdentifierLen, "the length of a name", len as u64)
            .err()
            .map_or(
                MaterialErrorKind::Syntax("name too long".into()),
                MaterialErrorKind::Limit,
            );
        return Err(MaterialErrors(vec![MaterialError {
            location: Location {
                file: file.to_string(),
                line: pos.line,
                column: pos.column,
            },
            kind: error,
        }]));
    }
    let root = spans.child("0").map(|_| &spans).unwrap_or(&spans);
    let environment = environment_source(&decl, file, root).map_err(failed)?;
    let loader = loader::Loader::new(registry, file, root, &decl.subgraphs, limits);
    match loader.build(&decl) {
        Some(mut graph) => {
            graph.environment = environment;
            Ok(graph)
        }
        None => {
            let mut errors = loader.errors.into_inner();
            errors.sort_by(|a, b| {
                (a.location.line, a.location.column).cmp(&(b.location.line, b.location.column))
            });
            Err(MaterialErrors(errors))
        }
    }
}

/// The file form of a graph. Subgraph instances are written expanded (ids `instance/inner`).
pub fn to_file(graph: &Graph) -> MaterialFile {
    let mut file = MaterialFile {
        name: graph.name.clone(),
        textures: Entries::default(),
        uniforms: Entries::default(),
        subgraphs: Entries::default(),
        nodes: Entries::default(),
        outputs: Entries::default(),
        environment: graph.environment.as_ref().map(|e| e.path.clone()),
    };
    let source_ref = |s: &Source| -> InputRef {
        match s {
            Source::Output { node, port: None } => InputRef::Node(graph.node(*node).id.clone()),
            Source::Output {
                node,
                port: Some(p),
            } => InputRef::Port(graph.node(*node).id.clone(), p.clone()),
            Source::Value(v) => InputRef::Value(Floats::from_flat(&v.to_floats())),
            Source::Builtin(b) => InputRef::Node(format!("@{}", b.name())),
        }
    };
    for (_, n) in graph.nodes() {
        let options = n.node.options();
        let text = |k: &str| match options.get(k) {
            Some(OptionValue::Text(s)) => Some(s.clone()),
            _ => None,
        };
        match n.node.kind() {
            "texture" if n.inputs.is_empty() && n.params.is_empty() => {
                file.textures.0.push((
                    n.id.clone(),
                    TextureDecl {
                        source: text("source").unwrap_or_default(),
                        dimension: text("dimension"),
                        color_space: text("color_space"),
                        address: text("address"),
                    },
                ));
            }
            "uniform" if n.inputs.is_empty() => {
                file.uniforms.0.push((
                    n.id.clone(),
                    UniformDecl {
                        ty: text("type").unwrap_or_else(|| "f32".into()),
                        default: n.params.get("value").map(|v| Floats::from_flat(&v.0)),
                    },
                ));
            }
            kind => {
                file.nodes.0.push((
                    n.id.clone(),
                    NodeDecl {
                        kind: kind.to_string(),
                        options: Entries(options.0.into_iter().collect()),
                        params: Entries(
                            n.params
                                .iter()
                                .map(|(k, v)| (k.clone(), Floats::from_flat(&v.0)))
                                .collect(),
                        ),
                        inputs: Entries(
                            n.inputs
                                .iter()
                                .map(|(k, s)| (k.clone(), source_ref(s)))
                                .collect(),
                        ),
                    },
                ));
            }
        }
    }
    for (name, s) in graph.outputs() {
        file.outputs.0.push((name.clone(), source_ref(s)));
    }
    file
}

/// RON text of a graph.
pub fn save_str(graph: &Graph) -> String {
    let config = ron::ser::PrettyConfig::new()
        .struct_names(true)
        .indentor("    ".to_string());
    ron_options()
        .to_string_pretty(&to_file(graph), config)
        .unwrap_or_else(|e| format!("// cannot serialize: {e}"))
}
