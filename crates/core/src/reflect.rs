//! What a compiled material uses, for back ends and users to bind from: every binding, every
//! uniform field with its offset, the vertex attributes with their locations and the varyings.
//!
//! Fixed interface (all materials):
//! - group 0, binding 0: the frame uniform block ([`crate::frame`]: camera, model, lights);
//! - group 1, binding 0: the material uniform block, present only when a live node has a
//!   parameter; then for each live texture a texture binding followed by its sampler;
//! - vertex attribute locations assigned in [`Attribute::ALL`] order over the used ones, one
//!   vertex buffer per attribute;
//! - entry points [`VERTEX_ENTRY`] and [`FRAGMENT_ENTRY`]; the fragment writes one
//!   `vec4<f32>` to location 0.

use crate::signature::{Attribute, ParamDomain, TextureDesc};
use crate::types::{ParamType, ParamValue, ValueType};
use serde::Serialize;

pub const VERTEX_ENTRY: &str = "vs_main";
pub const FRAGMENT_ENTRY: &str = "fs_main";
/// The frame record's names, size and group live with its description ([`crate::frame`]).
pub use crate::frame::{FRAME_GROUP, FRAME_SIZE, FRAME_STRUCT, FRAME_VAR};
/// The material uniform block's WGSL struct and variable: the one place these names live.
pub const MATERIAL_STRUCT: &str = "Material";
pub const MATERIAL_VAR: &str = "material";
pub const MATERIAL_GROUP: u32 = 1;

#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Reflection {
    pub vertex_entry: String,
    pub fragment_entry: String,
    pub bindings: Vec<Binding>,
    /// Fields of the material uniform block, in memory order.
    pub uniforms: Vec<UniformField>,
    /// Size of the material uniform block in bytes (0 when absent).
    pub uniform_size: u64,
    pub vertex_attributes: Vec<VertexAttribute>,
    /// The interpolated values between the stages; in the function shape, the vertex-stage
    /// node outputs the functions read, by their value names there (see
    /// [`crate::emit::Shape::Functions`]).
    pub varyings: Vec<Varying>,
    /// Function shape ([`crate::emit::Shape::Functions`]): the surface record's fields.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub surface: Vec<SurfaceField>,
    /// Function shape: one function per material output.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub functions: Vec<OutputFunction>,
    /// Function shape: every function's parameter names in order (`surface`, `material`, then
    /// each texture followed by its sampler; absent ones left out).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub parameters: Vec<String>,
    /// Function shape, for a host with a vertex stage of its own
    /// ([`crate::emit::HostInterface::vertex_surface`]) and a graph with vertex-stage nodes:
    /// the function (same parameters as the output functions) that computes the `varyings`
    /// per vertex, returning `struct Varyings` (one field per varying, by its name). The host
    /// interpolates them and fills the surface record's fields of the same names, which the
    /// output functions read instead of running the vertex-stage nodes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vertex_function: Option<String>,
    /// The host interface it was compiled for.
    pub host: String,
    /// Hosts that feed an engine's lit material: the engine input each output feeds.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub slots: Vec<OutputSlot>,
    /// The frame block's layout, field by field (absent in the function shape).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frame: Option<BlockLayout>,
    /// How each texture is sampled: the sampler state the host creates and the mip levels it
    /// must provide.
    pub sampling: Vec<TextureSampling>,
    /// What the fragment stage (or the colour function) writes.
    pub output: OutputInfo,
    /// Clip space, depth and winding, per target.
    pub conventions: Vec<Conventions>,
    /// For every target: the name or slot of each binding, and of the vertex attributes.
    pub targets: Vec<TargetNames>,
}

/// A uniform block laid out by naga (WGSL host-shareable rules, equal to std140 for these
/// types).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct BlockLayout {
    pub size: u64,
    pub fields: Vec<FieldLayout>,
}

impl BlockLayout {
    /// The frame record's layout, from its description: every field with its offset, size and
    /// meaning.
    pub fn frame() -> BlockLayout {
        use crate::frame::{FRAME_SIZE, FrameField, FrameValue, LIGHT_SIZE, LightField};
        let light = LightField::ALL
            .iter()
            .map(|l| FieldLayout {
                name: l.name().into(),
                ty: "vec4<f32>".into(),
                offset: l.offset(),
                size: 16,
                stride: None,
                element: Vec::new(),
                doc: l.doc(),
            })
            .collect::<Vec<_>>();
        BlockLayout {
            size: FRAME_SIZE,
            fields: FrameField::ALL
                .iter()
                .map(|f| FieldLayout {
                    name: f.name().into(),
                    ty: f.value().wgsl(),
                    offset: f.offset(),
                    size: f.value().size(),
                    stride: (f.value() == FrameValue::Lights).then_some(LIGHT_SIZE),
                    element: if f.value() == FrameValue::Lights {
                        light.clone()
                    } else {
                        Vec::new()
                    },
                    doc: f.doc(),
                })
                .collect(),
        }
    }
}

#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct FieldLayout {
    pub name: String,
    /// The WGSL type.
    pub ty: String,
    pub offset: u64,
    pub size: u64,
    /// Arrays: the element stride and, for arrays of structs, the element's fields (offsets
    /// from the element's start).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stride: Option<u64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub element: Vec<FieldLayout>,
    /// What the value means and how a host fills it.
    #[serde(skip_serializing_if = "str::is_empty")]
    pub doc: &'static str,
}

/// The sampler state of one texture binding and what its lookups need.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TextureSampling {
    /// The texture binding's WGSL name.
    pub texture: String,
    pub sampler: String,
    /// `linear` for magnification, minification and between mip levels (trilinear).
    pub filter: &'static str,
    /// `repeat`, `clamp_to_edge` or `mirror_repeat`; cube maps always clamp.
    pub address_mode: &'static str,
    /// `srgb`: 8-bit sRGB data that the texture format decodes (`*Srgb`); `linear`: data or
    /// HDR as is.
    pub color_space: crate::ColorSpace,
    /// Lookups by kind in the material's code: `implicit` (screen-space derivatives),
    /// `gradient`, `level` (explicit level of detail).
    pub lookups: Vec<&'static str>,
    /// Explicit levels of detail: a constant, or a uniform with its default (ibl's specular
    /// cube at `lod` 2.2): the texture needs at least `ceil(level) + 1` mip levels.
    pub levels: Vec<LevelOfDetail>,
    /// Whether the texture must carry a full mip chain: any lookup other than level 0.
    pub needs_mips: bool,
}

/// Where an explicit level of detail comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LevelOfDetail {
    /// The uniform (`node.param`) it reads, when not a constant.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub uniform: Option<String>,
    /// The constant, or the uniform's default; absent when computed in the shader.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f32>,
}

/// The material's output as the host receives it.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct OutputInfo {
    /// `linear`: the colour is scene-linear; write it to an sRGB framebuffer (or encode it) for
    /// display.
    pub color_space: &'static str,
    /// Fragment output location (entry-point shape) and its type.
    pub location: u32,
    pub ty: String,
}

/// Clip-space and raster conventions of one target's output.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Conventions {
    pub target: String,
    /// What the vertex stage writes to the clip position, and what the host's `view_proj`
    /// must be for an upright picture.
    pub clip_space: &'static str,
    /// Depth range of NDC z the shader produces from `view_proj`.
    pub depth: &'static str,
    /// Which triangles face the viewer, in the host's framebuffer.
    pub front_face: &'static str,
}

/// How one target names and numbers the bindings.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TargetNames {
    pub target: String,
    pub bindings: Vec<TargetSlot>,
    /// Vertex attributes: location and the input's name in the target's text.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub attributes: Vec<(u32, String)>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fragment_output: Option<String>,
}

/// One binding (by its WGSL group and binding) as a target sees it; only the fields the target
/// has are present.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TargetSlot {
    pub group: u32,
    pub binding: u32,
    /// The name the host binds by, the same in both stages.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Names that differ per stage (naga's GLSL: `Frame_block_0Vertex`, ...); absent when the
    /// stage does not use the binding.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vertex_name: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fragment_name: Option<String>,
    /// GLSL 4.50 `layout(binding)`, SPIR-V `Binding`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slot: Option<u32>,
    /// SPIR-V `DescriptorSet`, HLSL `space`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub set: Option<u32>,
    /// HLSL register (`b0`, `t1`) or MSL attribute (`buffer(0)`, `texture(0)`, `sampler(0)`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub register: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// A field of the function shape's `Surface` record (world space throughout).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurfaceField {
    pub name: String,
    pub wgsl_type: String,
    /// Ids of the nodes that read it, in graph order (empty when only a material output
    /// does).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub nodes: Vec<String>,
}

/// A material output and the engine input it feeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputSlot {
    pub output: String,
    pub feeds: &'static str,
}

/// The function computing one material output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputFunction {
    /// The output's name in the material (`color`).
    pub output: String,
    /// The function's identifier.
    pub name: String,
    /// Its return type.
    pub ty: ValueType,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Binding {
    pub group: u32,
    pub binding: u32,
    pub kind: BindingKind,
    /// The WGSL type as declared.
    pub wgsl_type: String,
    /// The WGSL identifier.
    pub name: String,
    /// Ids of the nodes that need it (empty for the frame block).
    pub nodes: Vec<String>,
    pub stages: Vec<crate::Stage>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum BindingKind {
    UniformBuffer {
        size: u64,
    },
    Texture {
        texture: TextureDesc,
        sampler_binding: u32,
    },
    Sampler {
        texture_binding: u32,
    },
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UniformField {
    /// `node_id.param` as a person wrote it.
    pub name: String,
    pub node: String,
    pub param: String,
    /// Field identifier in the WGSL struct.
    pub wgsl_name: String,
    pub ty: ParamType,
    pub offset: u64,
    pub size: u64,
    pub default: ParamValue,
    /// Written values are brought into this first; the shader relies on it.
    pub domain: ParamDomain,
    /// The scene quantity hosts fill it from where their scene has it (absent: none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scene: Option<crate::SceneFeed>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VertexAttribute {
    pub attribute: Attribute,
    pub location: u32,
    pub ty: ValueType,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Varying {
    pub name: String,
    pub location: u32,
    pub ty: ValueType,
}

impl Reflection {
    pub fn uniform(&self, name: &str) -> Option<&UniformField> {
        self.uniforms.iter().find(|u| u.name == name)
    }

    pub fn textures(&self) -> impl Iterator<Item = (&Binding, &TextureDesc, u32)> {
        self.bindings.iter().filter_map(|b| match &b.kind {
            BindingKind::Texture {
                texture,
                sampler_binding,
            } => Some((b, texture, *sampler_binding)),
            _ => None,
        })
    }

    pub fn uses_attribute(&self, attribute: Attribute) -> bool {
        self.vertex_attributes
            .iter()
            .any(|a| a.attribute == attribute)
    }

    /// The material uniform block filled with every field's default.
    pub fn default_uniform_bytes(&self) -> Vec<u8> {
        let mut bytes = vec![0u8; self.uniform_size as usize];
        for field in &self.uniforms {
            // Defaults were checked against the type when the graph was built.
            let _ = self.write_uniform(&mut bytes, &field.name, &field.default.0);
        }
        bytes
    }

    /// Writes one field into a uniform byte buffer following WGSL host-shareable layout
    /// (matrix columns and array elements on 16-byte strides).
    pub fn write_uniform(&self, bytes: &mut [u8], name: &str, value: &[f32]) -> Result<(), String> {
        let field = self
            .uniform(name)
            .ok_or_else(|| format!("the material has no uniform `{name}`"))?;
        if value.len() != field.ty.float_count() {
            return Err(format!(
                "uniform `{name}` is {} ({} floats), got {} floats",
                field.ty,
                field.ty.float_count(),
                value.len()
            ));
        }
        let (group, stride) = match field.ty {
            ParamType::Value(ValueType::Mat3) => (3, 16),
            ParamType::Vec4Array(_) => (4, 16),
            ParamType::Value(v) => (v.components().unwrap_or(1), 0),
        };
        if (field.offset + field.size) as usize > bytes.len() {
            return Err(format!("uniform buffer too small for `{name}`"));
        }
        for (i, x) in field.domain.apply(value).iter().enumerate() {
            let at = field.offset as usize + (i / group) * stride + (i % group) * 4;
            bytes[at..at + 4].copy_from_slice(&x.to_le_bytes());
        }
        Ok(())
    }

    /// JSON text of the reflection (the CLI's `--reflect`).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}
