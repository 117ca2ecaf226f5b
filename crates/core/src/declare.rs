//! A node kind declared once, as data (MaterialX's node definitions, naga's IR tables):
//! [`node_ports!`](crate::node_ports) turns one declaration of a kind's ports, options and
//! description into its [`Signature`](crate::Signature), its `from_options` and the option
//! round trip ([`DeclaredNode`]), the `expect_only` check, the registry description
//! ([`DeclaredNode::describe`]) and the typed port views the node's code reads. This module
//! holds what those pieces are made of: how a Rust type reads and writes one option
//! ([`OptionKind`]), the name table of an enum option ([`option_enum!`](crate::option_enum)),
//! and the option and port records the description is printed from.

use crate::node::Node;
use crate::signature::{
    AddressMode, Builtin, ColorSpace, InputDefault, OptionError, OptionValue, Options, Signature,
    TextureDimension,
};
use crate::types::ValueType;
use std::fmt::Write as _;
use std::ops::RangeInclusive;

/// One option of a node kind, as the description prints it.
#[derive(Debug, Clone, PartialEq)]
pub struct OptionSpec {
    pub key: &'static str,
    /// The declaration's doc comment (may be empty).
    pub doc: String,
    /// The values it takes as RON writes them (`cube|sphere`, `1..=4`, `true|false`).
    pub values: String,
    /// The default as RON writes it; `None` for a required option or one without a value.
    pub default: Option<String>,
}

/// One port of a node kind, as the description prints it.
#[derive(Debug, Clone, PartialEq)]
pub struct PortDoc {
    pub role: PortRole,
    pub name: &'static str,
    /// One port per light: `name0`, `name1`, ..; `name` is the first.
    pub per_light: bool,
    /// The declared type's name; options may change it (`typed_by_options`).
    pub ty: &'static str,
    pub typed_by_options: bool,
    /// Declared with a `when` condition: only some options have it.
    pub conditional: bool,
    pub doc: String,
}

/// Inputs, outputs and parameters, the three kinds of ports a declaration lists.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PortRole {
    Input,
    Output,
    Param,
}

/// What the declaration says of one option beyond its Rust type: its default, the subset of
/// names it allows, its integer range, what a required text holds, and the names of a `bool`
/// spelt as a choice (`specular: none|cube`).
#[derive(Debug, Clone)]
pub struct OptionRule<T: 'static> {
    pub default: Option<T>,
    pub allowed: Option<&'static [T]>,
    pub range: Option<RangeInclusive<u32>>,
    pub what: &'static str,
    pub names: Option<&'static [(T, &'static str)]>,
}

impl<T> Default for OptionRule<T> {
    fn default() -> Self {
        OptionRule {
            default: None,
            allowed: None,
            range: None,
            what: "a value",
            names: None,
        }
    }
}

/// A Rust type an option may have: how it is read from and written to [`Options`] and how the
/// description names its values. Enums get it from their name table
/// ([`option_enum!`](crate::option_enum)); `bool` is a flag, integers take a `range`,
/// `String` is free text, `Option<T>` may be absent.
pub trait OptionKind: Sized + Clone + 'static {
    /// The value of `key` in `o`, the rule's default when absent.
    fn read(o: &Options, key: &str, rule: &OptionRule<Self>) -> Result<Self, OptionError>;
    /// The value as RON writes it; `None` writes nothing (an absent `Option`).
    fn write(&self, rule: &OptionRule<Self>) -> Option<OptionValue>;
    /// The values the description lists.
    fn values(rule: &OptionRule<Self>) -> String;
}

/// The name table of an enum option: each variant with the one name RON spells it by.
pub trait OptionNames: Copy + PartialEq + 'static {
    const NAMES: &'static [(Self, &'static str)];

    /// The RON name of the value.
    fn option_name(self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(v, _)| *v == self)
            .map_or("", |(_, n)| n)
    }
    /// The value a RON name stands for.
    fn from_option_name(name: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .find(|(_, n)| *n == name)
            .map(|(v, _)| *v)
    }
}

fn missing(key: &str, what: &'static str) -> OptionError {
    OptionError::Missing {
        key: key.to_string(),
        what,
    }
}

impl<T: OptionNames> OptionKind for T {
    fn read(o: &Options, key: &str, rule: &OptionRule<Self>) -> Result<Self, OptionError> {
        let allowed: Vec<&'static str> = match rule.allowed {
            Some(subset) => subset.iter().map(|v| v.option_name()).collect(),
            None => T::NAMES.iter().map(|(_, n)| *n).collect(),
        };
        let name = match (o.get(key), rule.default) {
            (None, None) => return Err(missing(key, rule.what)),
            (_, default) => o.choice(key, &allowed, default.map_or("", |d| d.option_name()))?,
        };
        // `choice` returned a name of the table, so this finds it.
        T::from_option_name(name)
            .ok_or_else(|| OptionError::invalid(format!("option `{key}` has no value `{name}`")))
    }
    fn write(&self, _: &OptionRule<Self>) -> Option<OptionValue> {
        Some(OptionValue::Text(self.option_name().to_string()))
    }
    fn values(rule: &OptionRule<Self>) -> String {
        match rule.allowed {
            Some(subset) => join(subset.iter().map(|v| v.option_name())),
            None => join(T::NAMES.iter().map(|(_, n)| *n)),
        }
    }
}

fn join<'a>(names: impl Iterator<Item = &'a str>) -> String {
    names.collect::<Vec<_>>().join("|")
}

/// A flag, or with `names` a choice of two names.
impl OptionKind for bool {
    fn read(o: &Options, key: &str, rule: &OptionRule<Self>) -> Result<Self, OptionError> {
        if o.get(key).is_none() && rule.default.is_none() {
            return Err(missing(key, rule.what));
        }
        let default = rule.default.unwrap_or(false);
        let Some(names) = rule.names else {
            return o.flag(key, default);
        };
        let name_of = |b: bool| names.iter().find(|(v, _)| *v == b).map_or("", |(_, n)| *n);
        let allowed: Vec<&str> = names.iter().map(|(_, n)| *n).collect();
        let name = o.choice(key, &allowed, name_of(default))?;
        Ok(names.iter().any(|(v, n)| *v && *n == name))
    }
    fn write(&self, rule: &OptionRule<Self>) -> Option<OptionValue> {
        Some(match rule.names {
            Some(names) => {
                let name = names
                    .iter()
                    .find(|(v, _)| v == self)
                    .map_or("", |(_, n)| *n);
                OptionValue::Text(name.to_string())
            }
            None => OptionValue::Bool(*self),
        })
    }
    fn values(rule: &OptionRule<Self>) -> String {
        match rule.names {
            Some(names) => join(names.iter().map(|(_, n)| *n)),
            None => "true|false".into(),
        }
    }
}

macro_rules! integer_options {
    ($($t:ty),*) => {$(
        impl OptionKind for $t {
            fn read(o: &Options, key: &str, rule: &OptionRule<Self>) -> Result<Self, OptionError> {
                let range = integer_range::<$t>(rule);
                let Some(default) = rule.default else {
                    if o.get(key).is_none() {
                        return Err(missing(key, rule.what));
                    }
                    let n = o.integer(key, *range.start(), range)?;
                    return <$t>::try_from(n).map_err(OptionError::invalid);
                };
                let default = u32::try_from(default).map_err(OptionError::invalid)?;
                let n = o.integer(key, default, range)?;
                <$t>::try_from(n).map_err(OptionError::invalid)
            }
            fn write(&self, _: &OptionRule<Self>) -> Option<OptionValue> {
                Some(OptionValue::Number(*self as f64))
            }
            fn values(rule: &OptionRule<Self>) -> String {
                let range = integer_range::<$t>(rule);
                format!("{}..={}", range.start(), range.end())
            }
        }
    )*};
}
integer_options!(u8, u32, usize);

/// The declared range, within what the type holds.
fn integer_range<T: TryFrom<u32>>(rule: &OptionRule<T>) -> RangeInclusive<u32> {
    let mut end = u32::MAX;
    while T::try_from(end).is_err() {
        end >>= 1;
    }
    match &rule.range {
        Some(r) => *r.start()..=(*r.end()).min(end),
        None => 0..=end,
    }
}

impl OptionKind for String {
    fn read(o: &Options, key: &str, rule: &OptionRule<Self>) -> Result<Self, OptionError> {
        match &rule.default {
            None => o.required_text(key, rule.what).map(str::to_string),
            Some(default) => Ok(o.text(key)?.unwrap_or(default).to_string()),
        }
    }
    fn write(&self, _: &OptionRule<Self>) -> Option<OptionValue> {
        Some(OptionValue::Text(self.clone()))
    }
    fn values(rule: &OptionRule<Self>) -> String {
        format!("text: {}", rule.what)
    }
}

impl<T: OptionKind> OptionKind for Option<T> {
    fn read(o: &Options, key: &str, rule: &OptionRule<Self>) -> Result<Self, OptionError> {
        if o.get(key).is_none() {
            return Ok(rule.default.clone().flatten());
        }
        T::read(o, key, &inner_rule(rule)).map(Some)
    }
    fn write(&self, rule: &OptionRule<Self>) -> Option<OptionValue> {
        let inner = inner_rule(rule);
        self.as_ref().and_then(|v| v.write(&inner))
    }
    fn values(rule: &OptionRule<Self>) -> String {
        T::values(&inner_rule(rule))
    }
}

/// The rule of `Option<T>`'s value: the range and what it holds (no default, no names).
fn inner_rule<T>(rule: &OptionRule<Option<T>>) -> OptionRule<T> {
    OptionRule {
        range: rule.range.clone(),
        what: rule.what,
        ..OptionRule::default()
    }
}

/// A builtin by its name (`normal`, `uv0`, `light_dir1`, ...): too many to list as a table.
impl OptionKind for Builtin {
    fn read(o: &Options, key: &str, rule: &OptionRule<Self>) -> Result<Self, OptionError> {
        let name = match (o.text(key)?, rule.default) {
            (Some(name), _) => name,
            (None, Some(default)) => return Ok(default),
            (None, None) => return Err(missing(key, rule.what)),
        };
        Builtin::from_name(name)
            .ok_or_else(|| OptionError::invalid(format!("unknown {key} `{name}`")))
    }
    fn write(&self, _: &OptionRule<Self>) -> Option<OptionValue> {
        Some(OptionValue::Text(self.name()))
    }
    fn values(rule: &OptionRule<Self>) -> String {
        format!("text: {}", rule.what)
    }
}

impl OptionNames for ValueType {
    const NAMES: &'static [(Self, &'static str)] = &[
        (ValueType::F32, "f32"),
        (ValueType::Vec2, "vec2"),
        (ValueType::Vec3, "vec3"),
        (ValueType::Vec4, "vec4"),
        (ValueType::Mat3, "mat3"),
        (ValueType::Bool, "bool"),
        (ValueType::Texture2d, "texture_2d"),
        (ValueType::TextureCube, "texture_cube"),
        (ValueType::Sampler, "sampler"),
    ];
}

impl OptionNames for TextureDimension {
    const NAMES: &'static [(Self, &'static str)] = &[
        (TextureDimension::D2, "2d"),
        (TextureDimension::Cube, "cube"),
    ];
}

impl OptionNames for ColorSpace {
    const NAMES: &'static [(Self, &'static str)] =
        &[(ColorSpace::Srgb, "srgb"), (ColorSpace::Linear, "linear")];
}

impl OptionNames for AddressMode {
    const NAMES: &'static [(Self, &'static str)] = &[
        (AddressMode::Repeat, "repeat"),
        (AddressMode::Clamp, "clamp"),
        (AddressMode::Mirror, "mirror"),
    ];
}

/// The default of an option as the description prints it.
pub fn show_default<T: OptionKind>(rule: &OptionRule<T>) -> Option<String> {
    let value = rule.default.as_ref()?.write(rule)?;
    Some(match value {
        OptionValue::Text(s) => s,
        other => other.to_string(),
    })
}

/// Options declared as a set: read all at once with the unknown-key check, and written back.
pub trait OptionSet: Sized {
    /// The declared options in declaration order.
    fn option_specs() -> Vec<OptionSpec>;
    /// Reads every declared option, failing on keys the declaration does not list.
    fn read_options(o: &Options) -> Result<Self, OptionError>;
    /// The options that read back as `self`.
    fn write_options(&self) -> Options;
}

/// A node kind whose ports, options and description come from one
/// [`node_ports!`](crate::node_ports) declaration.
pub trait DeclaredNode: Node + Sized + 'static {
    /// The registry name (`"env-lookup"`).
    const KIND: &'static str;
    /// What the kind does, the first part of [`describe`](Self::describe).
    const SUMMARY: &'static str;
    /// The node an instance's [`Options`] describe; unknown keys and values are errors.
    fn from_options(o: &Options) -> Result<Self, OptionError>;
    /// The options this instance reads back from.
    fn to_options(&self) -> Options;
    /// The declared options.
    fn option_specs() -> Vec<OptionSpec>;
    /// Every declared port, conditional ones included.
    fn port_docs() -> Vec<PortDoc>;
    /// The registry description: the summary, then each option and port, with the defaults
    /// of the node the empty options make (when they make one).
    fn describe() -> String {
        let typical = Self::from_options(&Options::new()).ok();
        let defaults = typical.map(|n| n.signature());
        describe(
            Self::SUMMARY,
            &Self::option_specs(),
            &Self::port_docs(),
            defaults.as_ref(),
        )
    }
}

/// The description people read (`shadeloom nodes`, node editors): the summary, the options with
/// their values and defaults, and the ports with their types, each with its declared doc; port
/// defaults come from `defaults`, the signature of a typical instance.
pub fn describe(
    summary: &str,
    options: &[OptionSpec],
    ports: &[PortDoc],
    defaults: Option<&Signature>,
) -> String {
    let mut out = summary.trim().to_string();
    if !options.is_empty() {
        out.push_str(" Options:");
        for (i, o) in options.iter().enumerate() {
            let sep = if i == 0 { " " } else { "; " };
            let _ = write!(out, "{sep}`{}` {}", o.key, o.values);
            match &o.default {
                Some(d) => {
                    let _ = write!(out, " (default {d})");
                }
                None if o.values.starts_with("text") => out.push_str(" (required)"),
                None => {}
            }
            if !o.doc.is_empty() {
                let _ = write!(out, ": {}", o.doc.trim_end_matches('.'));
            }
        }
        end_sentence(&mut out);
    }
    for (role, title) in [
        (PortRole::Input, "Inputs"),
        (PortRole::Param, "Params"),
        (PortRole::Output, "Outputs"),
    ] {
        let of_role: Vec<&PortDoc> = ports.iter().filter(|p| p.role == role).collect();
        if of_role.is_empty() {
            continue;
        }
        let _ = write!(out, " {title}:");
        for (i, p) in of_role.iter().enumerate() {
            let sep = if i == 0 { " " } else { ", " };
            let ty = if p.typed_by_options {
                format!("{} or as options say", p.ty)
            } else {
                p.ty.to_string()
            };
            let more = if p.per_light { ".." } else { "" };
            let _ = write!(out, "{sep}`{}`{more} ({ty}", p.name);
            if let Some(default) = defaults.and_then(|d| port_default(d, p)) {
                let _ = write!(out, ", {default}");
            }
            if p.conditional {
                out.push_str(", with some options");
            }
            out.push(')');
            if !p.doc.is_empty() {
                let _ = write!(out, " {}", p.doc.trim_end_matches('.'));
            }
        }
        end_sentence(&mut out);
    }
    out
}

/// Ends a part of the description with one full stop (a doc may end with its own).
fn end_sentence(out: &mut String) {
    if !out.ends_with('.') {
        out.push('.');
    }
}

/// A port's default in `signature` as the description prints it (`@normal`, `0.5`,
/// `(1, 1, 1)`, `required`); long arrays are left out.
fn port_default(signature: &Signature, port: &PortDoc) -> Option<String> {
    let floats = |v: &[f32]| match v {
        [x] => Some(format!("{x}")),
        v if v.len() <= 4 => Some(format!(
            "({})",
            v.iter().map(f32::to_string).collect::<Vec<_>>().join(", ")
        )),
        _ => None,
    };
    match port.role {
        PortRole::Input => match &signature.input(port.name)?.default {
            InputDefault::Required => Some("required".into()),
            InputDefault::Builtin(b) => Some(format!("default @{}", b.name())),
            InputDefault::Value(v) => floats(&v.to_floats()).map(|v| format!("default {v}")),
        },
        PortRole::Param => {
            floats(&signature.param(port.name)?.default.0).map(|v| format!("default {v}"))
        }
        PortRole::Output => None,
    }
}

/// The ports of `signature` as the description lists them (no docs): for kinds whose ports
/// follow their options ([`node_kind!`](crate::node_kind)).
pub fn port_docs_of(signature: &crate::Signature) -> Vec<PortDoc> {
    let port = |role, name, ty: &'static str| PortDoc {
        role,
        name,
        per_light: false,
        ty,
        typed_by_options: true,
        conditional: false,
        doc: String::new(),
    };
    let inputs = signature
        .inputs
        .iter()
        .map(|i| port(PortRole::Input, i.name, i.ty.name()));
    let outputs = signature
        .outputs
        .iter()
        .map(|o| port(PortRole::Output, o.name, o.ty.name()));
    let params = signature.params.iter().map(|p| {
        let ty = p.ty.value_type().map_or("array<vec4>", ValueType::name);
        port(PortRole::Param, p.name, ty)
    });
    inputs.chain(outputs).chain(params).collect()
}

/// The doc comments of a declaration joined into one line (`#[doc]` lines, trimmed).
pub fn doc_line(lines: &[&str]) -> String {
    lines
        .iter()
        .map(|l| l.trim())
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Declares an enum option's type with its name table: the enum, `ALL`, `name()`,
/// `from_name()` and [`OptionNames`], so the variants and their RON names are written once.
///
/// ```
/// shadeloom_core::option_enum! {
///     /// Which vector looks up the map.
///     pub enum Direction {
///         /// `reflect(-V, N)`.
///         Reflect = "reflect",
///         Normal = "normal",
///     }
/// }
/// assert_eq!(Direction::from_name("normal"), Some(Direction::Normal));
/// assert_eq!(Direction::Reflect.name(), "reflect");
/// ```
#[macro_export]
macro_rules! option_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $( $(#[$vmeta:meta])* $variant:ident = $ron:literal ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        $vis enum $name {
            $( $(#[$vmeta])* $variant, )*
        }

        #[allow(dead_code)]
        impl $name {
            /// Every value, in declaration order.
            pub const ALL: [$name; [$(::core::stringify!($variant)),*].len()] =
                [$($name::$variant),*];
            /// The name RON files spell the value by.
            pub fn name(self) -> &'static str {
                $crate::declare::OptionNames::option_name(self)
            }
            /// The value a RON name stands for.
            pub fn from_name(name: &str) -> ::core::option::Option<Self> {
                $crate::declare::OptionNames::from_option_name(name)
            }
        }

        impl $crate::declare::OptionNames for $name {
            const NAMES: &'static [(Self, &'static str)] = &[$(($name::$variant, $ron)),*];
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::option_enum! {
        enum Shape {
            Round = "round",
            Square = "square",
        }
    }

    fn rule<T>(default: Option<T>) -> OptionRule<T> {
        OptionRule {
            default,
            ..OptionRule::default()
        }
    }

    #[test]
    fn enums_read_by_name_and_report_the_table() {
        let o = Options::new().with("shape", "square");
        assert_eq!(
            Shape::read(&o, "shape", &rule(Some(Shape::Round))).unwrap(),
            Shape::Square
        );
        let bad = Options::new().with("shape", "squar");
        match Shape::read(&bad, "shape", &rule(Some(Shape::Round))) {
            Err(OptionError::NotAllowed { allowed, .. }) => {
                assert_eq!(allowed, ["round", "square"])
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            Shape::read(&Options::new(), "shape", &rule(None)),
            Err(OptionError::Missing { .. })
        ));
        assert_eq!(Shape::values(&rule(None)), "round|square");
    }

    #[test]
    fn integers_keep_their_range_and_type() {
        let r = OptionRule {
            default: Some(1u8),
            range: Some(1..=4),
            ..OptionRule::default()
        };
        assert_eq!(u8::read(&Options::new(), "n", &r).unwrap(), 1);
        assert!(matches!(
            u8::read(&Options::new().with("n", 5.0), "n", &r),
            Err(OptionError::OutOfRange { .. })
        ));
        assert_eq!(u8::values(&rule(None)), "0..=255");
    }

    #[test]
    fn a_description_names_options_and_ports() {
        let options = [OptionSpec {
            key: "shape",
            doc: "The outline.".into(),
            values: "round|square".into(),
            default: Some("round".into()),
        }];
        let ports = [PortDoc {
            role: PortRole::Input,
            name: "size",
            per_light: false,
            ty: "f32",
            typed_by_options: false,
            conditional: true,
            doc: "In metres.".into(),
        }];
        assert_eq!(
            describe("Draws a shape.", &options, &ports, None),
            "Draws a shape. Options: `shape` round|square (default round): The outline. \
             Inputs: `size` (f32, with some options) In metres."
        );
    }
}
