//! The `bevy` host's Rust file: the `AsBindGroup` material struct matching the `.wesl`, its
//! material-block struct (`ShaderType`, the defaults) and `impl Material`; for `bevy-lit` the
//! same struct as a `MaterialExtension` of `StandardMaterial`, at the extension's bindings.

use super::{BevyBinding, BevyBindingKind, layout, surface_feeds};
use crate::compiled::CompiledMaterial;
use crate::error::CompileError;
use crate::reflect::{BindingKind, MATERIAL_STRUCT};
use crate::signature::TextureDimension;
use crate::types::{ParamType, ValueType};
use std::fmt::Write as _;

/// `, dimension = "cube"` for a cube texture's `#[texture]`.
pub(super) fn texture_dimension_arg(d: TextureDimension) -> &'static str {
    match d {
        TextureDimension::D2 => "",
        TextureDimension::Cube => ", dimension = \"cube\"",
    }
}

/// The Rust type names generated for a material.
pub(super) struct MaterialNames {
    pub(super) material: String,
    pub(super) uniforms: String,
    /// `shaders/<snake_name>.wesl`, under Bevy's `assets/`.
    pub(super) shader_path: String,
}

pub(super) fn material_names(name: &str) -> MaterialNames {
    let words: Vec<String> = name
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(str::to_ascii_lowercase)
        .collect();
    let camel: String = words
        .iter()
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
                .unwrap_or_default()
        })
        .collect();
    let camel = match camel.chars().next() {
        Some(c) if c.is_ascii_alphabetic() => camel,
        _ => format!("Shadeloom{camel}"),
    };
    let snake = if words.is_empty() {
        "material".to_string()
    } else {
        words.join("_")
    };
    MaterialNames {
        material: format!("{camel}Material"),
        uniforms: format!("{camel}Uniforms"),
        shader_path: format!("shaders/{snake}.wesl"),
    }
}

/// A Rust field identifier from a node id or name: lower case, `_` for anything else, never
/// a keyword or a leading digit.
pub(super) fn rust_ident(s: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    const KEYWORDS: &[&str] = &[
        "as", "async", "await", "box", "break", "const", "continue", "crate", "dyn", "else",
        "enum", "extern", "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match",
        "mod", "move", "mut", "pub", "ref", "return", "self", "static", "struct", "super", "trait",
        "true", "try", "type", "unsafe", "use", "where", "while", "yield", "_", "uniforms",
    ];
    if KEYWORDS.contains(&out.as_str()) {
        out.push('_');
    }
    out
}

/// `base`, or `base_2`, `base_3`, ... when taken; records the result in `taken`.
pub(super) fn unique(taken: &mut Vec<String>, base: &str) -> String {
    let mut name = base.to_string();
    let mut k = 2;
    while taken.contains(&name) {
        name = format!("{base}_{k}");
        k += 1;
    }
    taken.push(name.clone());
    name
}

/// The Rust type of a material-block field (glam's types through `bevy::prelude`; encase's
/// `ShaderType` lays them out as WGSL does).
fn rust_type(ty: ParamType) -> String {
    match ty {
        ParamType::Value(ValueType::F32) => "f32".into(),
        ParamType::Value(ValueType::Vec2) => "Vec2".into(),
        ParamType::Value(ValueType::Vec3) => "Vec3".into(),
        ParamType::Value(ValueType::Vec4) => "Vec4".into(),
        ParamType::Value(ValueType::Mat3) => "Mat3".into(),
        ParamType::Vec4Array(n) => format!("[Vec4; {n}]"),
        // Uniforms hold only the numeric types above (see `ParamType`).
        ParamType::Value(other) => other.wgsl().into(),
    }
}

/// A Rust float literal (always with a point or exponent).
fn rust_float(x: f32) -> String {
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// The Rust value of `values` as type `ty`.
fn rust_value(ty: ParamType, values: &[f32]) -> String {
    let list = |xs: &[f32]| {
        xs.iter()
            .map(|x| rust_float(*x))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match ty {
        ParamType::Value(ValueType::F32) => rust_float(values.first().copied().unwrap_or(0.0)),
        ParamType::Value(ValueType::Vec2) => format!("Vec2::new({})", list(values)),
        ParamType::Value(ValueType::Vec3) => format!("Vec3::new({})", list(values)),
        ParamType::Value(ValueType::Vec4) => format!("Vec4::new({})", list(values)),
        ParamType::Value(ValueType::Mat3) => format!("Mat3::from_cols_array(&[{}])", list(values)),
        ParamType::Vec4Array(_) => {
            let items: Vec<String> = values
                .chunks(4)
                .map(|c| format!("Vec4::new({})", list(c)))
                .collect();
            format!(
                "[\n                {},\n            ]",
                items.join(",\n                ")
            )
        }
        ParamType::Value(_) => list(values),
    }
}

/// What the Rust file declares.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum RustKind {
    /// `--host bevy`: a `Material`.
    Material,
    /// `--host bevy-lit`: a `MaterialExtension` of `StandardMaterial`.
    Extension,
}

/// The generated Rust source: the `AsBindGroup` material, its uniform struct with the
/// defaults, and `impl Material`.
pub(super) fn write_rust(material: &CompiledMaterial) -> Result<String, CompileError> {
    surface_feeds(material)?;
    write_rust_for(material, &layout(&material.reflection), RustKind::Material)
}

/// The Rust source for `layout` (the `Material`'s, or the extension's from binding 100).
pub(crate) fn write_rust_for(
    material: &CompiledMaterial,
    layout: &[BevyBinding],
    kind: RustKind,
) -> Result<String, CompileError> {
    let r = &material.reflection;
    let mut names = material_names(&material.name);
    // The `Material` a mesh draws with: this struct, or the `ExtendedMaterial` of it.
    let drawn = names.material.clone();
    let mut w = String::with_capacity(4096);
    match kind {
        RustKind::Material => {
            let _ = writeln!(
                w,
                "//! Generated by shadeloom (`--host bevy`) for Bevy 0.20: the `{}` material's bind group,\n\
                 //! matching the `.wesl` written with it (Bevy's material bind group, 3). Put the shader at\n\
                 //! `assets/{}` (or change `SHADER_PATH`) and add\n\
                 //! `MaterialPlugin::<{}>::default()` to the app.\n",
                material.name, names.shader_path, names.material
            );
            w.push_str("use bevy::pbr::Material;\nuse bevy::prelude::*;\n");
        }
        RustKind::Extension => {
            // `FooMaterial` -> `FooExtension`: it is half of `ExtendedMaterial`.
            names.material = names.material.trim_end_matches("Material").to_string() + "Extension";
            let _ = writeln!(
                w,
                "//! Generated by shadeloom (`--host bevy-lit`) for Bevy 0.20: material `{0}` as a\n\
                 //! `MaterialExtension` of `StandardMaterial`, matching the `.wesl` written with it (its\n\
                 //! bindings from 100 in Bevy's material bind group). Put the shader at `assets/{1}` (or\n\
                 //! change `SHADER_PATH`), add\n\
                 //! `MaterialPlugin::<{3}>::default()` to the app and draw with\n\
                 //! `MeshMaterial3d(materials.add({3} {{ base, extension: {2}::default() }}))`. Bevy's\n\
                 //! prepass, deferred and shadow passes keep the StandardMaterial's shaders.\n",
                material.name, names.shader_path, names.material, drawn
            );
            w.push_str(
                "use bevy::pbr::{ExtendedMaterial, MaterialExtension};\nuse bevy::prelude::*;\n",
            );
        }
    }
    let vertex_lights = layout
        .iter()
        .any(|b| matches!(b.kind, BevyBindingKind::VertexLights { .. }));
    if r.uniform_size > 0 || vertex_lights {
        w.push_str("use bevy::render::render_resource::{AsBindGroup, ShaderType};\n");
    } else {
        w.push_str("use bevy::render::render_resource::AsBindGroup;\n");
    }
    w.push_str("use bevy::shader::ShaderRef;\n\n");
    let _ = writeln!(
        w,
        "/// Where Bevy's asset server finds the fragment shader.\npub const SHADER_PATH: &str = \"{}\";\n",
        names.shader_path
    );
    let mut taken = Vec::new();
    if r.uniform_size > 0 {
        let _ = writeln!(
            w,
            "/// The material block (`{MATERIAL_STRUCT}` in the shader, {} bytes in WGSL layout).",
            r.uniform_size
        );
        let _ = writeln!(
            w,
            "#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]\npub struct {} {{",
            names.uniforms
        );
        let mut fields = Vec::new();
        for u in &r.uniforms {
            let field = unique(&mut taken, &rust_ident(&u.name));
            let _ = writeln!(
                w,
                "    /// `{}` (`{}` in the shader).\n    pub {field}: {},",
                u.name,
                u.wgsl_name,
                rust_type(u.ty)
            );
            fields.push((field, u));
        }
        w.push_str("}\n\n");
        let _ = writeln!(
            w,
            "impl Default for {} {{\n    /// The material's defaults.\n    fn default() -> Self {{\n        Self {{",
            names.uniforms
        );
        for (field, u) in &fields {
            let value = u.domain.apply(&u.default.0);
            let _ = writeln!(w, "            {field}: {},", rust_value(u.ty, &value));
        }
        w.push_str("        }\n    }\n}\n\n");
    }
    if vertex_lights {
        let _ = writeln!(
            w,
            "/// One light of the vertex stage's (the shader's `Light`, a frame-record slot).
#[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
pub struct ShadeloomVertexLight {{
    /// A directional light's direction towards it (w 0), or a position (w 1).
    pub position: Vec4,
    /// Colour times intensity (lux; candela = lumens / 4 pi) times the camera's exposure; w
    /// the range (0: none).
    pub color: Vec4,
    /// A spot light's cone (`shadeloom_core::frame::spot_cone`), else zero.
    pub spot: Vec4,
}}

/// The lights the vertex stage reads (`{}` in the shader): Bevy binds its own
/// lights for the fragment stage only, so the app fills these each frame (the shadeloom-bevy
/// plugin does: src/vertex_lights.rs).
#[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
pub struct {0} {{
    pub lights: [ShadeloomVertexLight; {}],
}}
",
            super::vertex::VERTEX_LIGHTS_STRUCT,
            crate::frame::MAX_LIGHTS
        );
    }
    let what = match kind {
        RustKind::Material => "material for `MeshMaterial3d`",
        RustKind::Extension => "extension of a `StandardMaterial` (`ExtendedMaterial`)",
    };
    let _ = writeln!(
        w,
        "/// The `{}` {what}.\n#[derive(Asset, TypePath, AsBindGroup, Clone, Debug, Default)]\npub struct {} {{",
        material.name, names.material
    );
    for b in layout {
        match &b.kind {
            BevyBindingKind::Uniform { .. } => {
                let _ = writeln!(
                    w,
                    "    #[uniform({})]\n    pub {}: {},",
                    b.binding, b.field, names.uniforms
                );
            }
            BevyBindingKind::Texture {
                dimension,
                sampler_binding,
            } => {
                let sampling = r.sampling.iter().find(|s| s.texture == b.wgsl_name);
                let about = match (r.bindings.iter().find(|x| x.name == b.wgsl_name), sampling) {
                    (Some(x), Some(s)) => format!(
                        "`{}` in the shader; {:?}; address mode {}, {} filtering{}; {} data.",
                        b.wgsl_name,
                        match &x.kind {
                            BindingKind::Texture { texture, .. } => texture.source.clone(),
                            _ => String::new(),
                        },
                        s.address_mode,
                        s.filter,
                        if s.needs_mips {
                            ", with mip levels"
                        } else {
                            ""
                        },
                        match s.color_space {
                            crate::ColorSpace::Srgb => "sRGB (an `*Srgb` format)",
                            crate::ColorSpace::Linear => "linear",
                        }
                    ),
                    _ => format!("`{}` in the shader.", b.wgsl_name),
                };
                let _ = writeln!(
                    w,
                    "    /// {about}\n    #[texture({}{})]\n    #[sampler({sampler_binding})]\n    pub {}: Handle<Image>,",
                    b.binding,
                    texture_dimension_arg(*dimension),
                    b.field
                );
            }
            BevyBindingKind::Sampler { .. } => {}
            BevyBindingKind::VertexLights { .. } => {
                let _ = writeln!(
                    w,
                    "    /// The lights the vertex stage reads (`{}` in the shader).\n    #[uniform({})]\n    pub {}: {},",
                    b.wgsl_name,
                    b.binding,
                    b.field,
                    super::vertex::VERTEX_LIGHTS_STRUCT
                );
            }
        }
    }
    w.push_str("}\n\n");
    // A vertex stage of the host's own (the `.wesl`'s `vertex`, reading Bevy's attribute
    // locations) replaces Bevy's mesh vertex shader.
    let vertex = if kind == RustKind::Material && super::vertex::has_vertex_stage(r) {
        "    fn vertex_shader() -> ShaderRef {\n        SHADER_PATH.into()\n    }\n"
    } else {
        ""
    };
    let _ = writeln!(
        w,
        "impl {} for {} {{\n{vertex}    fn fragment_shader() -> ShaderRef {{\n        SHADER_PATH.into()\n    }}\n}}",
        match kind {
            RustKind::Material => "Material",
            RustKind::Extension => "MaterialExtension",
        },
        names.material
    );
    if kind == RustKind::Extension {
        let _ = writeln!(
            w,
            "\n/// What a mesh draws with (`MeshMaterial3d<{drawn}>`).\npub type {drawn} = \
             ExtendedMaterial<StandardMaterial, {}>;",
            names.material
        );
    }
    Ok(w)
}
