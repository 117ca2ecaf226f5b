//! The scene's RON form ([`SceneFile`]), read with located errors (`file:line:col`, with a
//! did-you-mean for attribute names) and written canonically (the scene key hashes that text).

use super::{Budget, Constant, Environment, LightKind, Scene, TargetClass, TextureState};
use crate::input::{self, InputError};
use crate::limits::{Limit, LimitError, Limits};
use crate::location::Location;
use crate::signature::{Attribute, SceneInfo};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::BTreeMap;
use std::path::Path;

/// A scene file, as written:
///
/// ```ron
/// Scene(
///     attributes: ["normal", "uv0"],            // left out: every attribute
///     textures: { "ao_map": Missing, "albedo": Constant([0.8, 0.8, 0.8, 1.0]) },
///     constants: { "pom.scale": Value([0.0]), "tint": Material },
///     lights: [Directional],                    // left out: unknown (four slots kept)
///     environment: Absent,                      // Unknown | Absent | Present((..))
///     target: Desktop,                          // Desktop | Mobile | Web
///     budgets: [(sweep: "parallax-offset", measure: "mean err 60°", max: 0.001)],
/// )
/// ```
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename = "Scene", default, deny_unknown_fields)]
pub struct SceneFile {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attributes: Option<Vec<AttributeName>>,
    pub textures: BTreeMap<String, TextureEntry>,
    pub constants: BTreeMap<String, Constant>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lights: Option<Vec<LightKind>>,
    pub environment: Environment,
    pub target: TargetClass,
    pub budgets: Vec<Budget>,
}

/// A mesh attribute by its name (`normal`, `tangent`, `uv0`, `uv1`, `color`, `occlusion`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AttributeName(pub Attribute);

impl Serialize for AttributeName {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.0.ident())
    }
}

impl<'de> Deserialize<'de> for AttributeName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        let names = Attribute::ALL.iter().map(|a| a.ident());
        match Attribute::ALL.into_iter().find(|a| a.ident() == name) {
            Some(a) => Ok(AttributeName(a)),
            None => Err(serde::de::Error::custom(format!(
                "unknown attribute `{name}`{}; attributes: {}",
                crate::suggest::did_you_mean(
                    &crate::suggest::closest(&name, names.clone()).map(str::to_string)
                ),
                names.collect::<Vec<_>>().join(", ")
            ))),
        }
    }
}

/// A texture's state as written; a constant colour must have four components.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TextureEntry(pub TextureState);

impl<'de> Deserialize<'de> for TextureEntry {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        enum Written {
            Bound,
            Constant(Vec<f32>),
            Missing,
        }
        Ok(TextureEntry(match Written::deserialize(d)? {
            Written::Bound => TextureState::Bound,
            Written::Missing => TextureState::Missing,
            Written::Constant(c) => match <[f32; 4]>::try_from(c.as_slice()) {
                Ok(rgba) if rgba.iter().all(|x| x.is_finite()) => TextureState::Constant(rgba),
                _ => {
                    return Err(serde::de::Error::custom(format!(
                        "a constant texture is four finite numbers (linear RGBA), not {c:?}"
                    )));
                }
            },
        }))
    }
}

/// Why a scene file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be opened or read (not a regular file, I/O).
    #[error(transparent)]
    Read(InputError),
    #[error("`{file}` is not UTF-8 text")]
    NotUtf8 { file: String },
    #[error("{location}: {error}")]
    Limit {
        location: Location,
        error: LimitError,
    },
    /// Syntax, shape or value errors with their position.
    #[error("{location}: {message}")]
    Invalid { location: Location, message: String },
}

impl SceneError {
    /// Where in the file, when the error has a position.
    pub fn location(&self) -> Option<&Location> {
        match self {
            SceneError::Read(_) | SceneError::NotUtf8 { .. } => None,
            SceneError::Limit { location, .. } | SceneError::Invalid { location, .. } => {
                Some(location)
            }
        }
    }
}

/// Reads and parses a scene file (regular files only, at most `limits.max_material_bytes`).
pub fn load_file(path: &Path, limits: &Limits) -> Result<Scene, SceneError> {
    let file = path.display().to_string();
    let bytes = input::read_bounded(path, Limit::MaterialBytes, limits.max_material_bytes)
        .map_err(|e| match e {
            InputError::Limit { error, .. } => SceneError::Limit {
                location: Location {
                    file: file.clone(),
                    line: 0,
                    column: 0,
                },
                error,
            },
            other => SceneError::Read(other),
        })?;
    let text = String::from_utf8(bytes).map_err(|_| SceneError::NotUtf8 { file: file.clone() })?;
    load_str(&text, &file, limits)
}

/// Parses scene RON text (`file` names it in errors).
pub fn load_str(text: &str, file: &str, limits: &Limits) -> Result<Scene, SceneError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let at = |line, column| Location {
        file: file.to_string(),
        line,
        column,
    };
    if let Some(pos) = crate::locate::too_deep(text, limits.max_nesting) {
        return Err(SceneError::Limit {
            location: at(pos.line, pos.column),
            error: LimitError {
                which: Limit::Nesting,
                what: "the nesting depth of brackets".into(),
                found: limits.max_nesting as u64 + 1,
                limit: limits.max_nesting as u64,
            },
        });
    }
    // `lights: [Directional]` rather than `lights: Some([Directional])`, as in materials.
    let parsed: SceneFile = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .with_recursion_limit(limits.max_nesting.saturating_mul(4).saturating_add(32))
        .from_str(text)
        .map_err(|e| SceneError::Invalid {
            location: at(e.span.start.line, e.span.start.col),
            message: e.code.to_string(),
        })?;
    Ok(parsed.into())
}

impl From<SceneFile> for Scene {
    fn from(f: SceneFile) -> Self {
        Scene {
            mesh: match f.attributes {
                Some(list) => SceneInfo {
                    attributes: list.into_iter().map(|a| a.0).collect(),
                },
                None => SceneInfo::default(),
            },
            textures: f.textures.into_iter().map(|(k, v)| (k, v.0)).collect(),
            constants: f.constants,
            lights: f.lights,
            environment: f.environment,
            target: f.target,
            budgets: f.budgets,
        }
    }
}

impl From<&Scene> for SceneFile {
    fn from(s: &Scene) -> Self {
        let mut attributes: Vec<Attribute> = s.mesh.attributes.clone();
        attributes.sort();
        attributes.dedup();
        SceneFile {
            attributes: Some(attributes.into_iter().map(AttributeName).collect()),
            textures: s
                .textures
                .iter()
                .map(|(k, v)| (k.clone(), TextureEntry(v.clone())))
                .collect(),
            constants: s.constants.clone(),
            lights: s.lights.clone(),
            environment: s.environment.clone(),
            target: s.target,
            budgets: s.budgets.clone(),
        }
    }
}

/// The canonical RON text of `scene` (sorted maps and attributes, one line).
pub fn to_string(scene: &Scene) -> String {
    ron::to_string(&SceneFile::from(scene)).unwrap_or_default()
}
