//! The `three-tsl` host: an ES module for three.js r187's `WebGPURenderer` whose material body
//! is TSL (`three/tsl`), so one module runs on both of its backends (WebGPU, and WebGL 2 with
//! `forceWebGL` or where WebGPU is missing). It exports
//!
//! - `createNodeMaterial(THREE, TSL, textures)`: the whole material. A material with a
//!   `color` output is a `MeshBasicNodeMaterial` whose `colorNode` is that colour (the
//!   material brings its own lighting); a material of slots only is a
//!   `MeshStandardNodeMaterial` with the slots set, lit by three;
//! - `createSlots(THREE, TSL, textures)`: each output with a meaning in three as the node to
//!   give three's lit materials (`MeshStandardNodeMaterial`, `MeshPhongNodeMaterial`):
//!
//! | output | type | three.js |
//! |---|---|---|
//! | `normal` | vec3 (world) | `normalNode` (view space: turned by `cameraViewMatrix` here) |
//! | `base_color` | vec3 / vec4 | `colorNode` |
//! | `occlusion` | f32 | `aoNode` |
//! | `emissive` | vec3 | `emissiveNode` |
//! | `metallic` | f32 | `metalnessNode` |
//! | `roughness` | f32 | `roughnessNode` |
//! | `uv` | vec2 | `uvNode`: `applySlots` sets `material.contextNode = context({ getUV })`, so every texture of three's material without its own uv reads the shifted UV (parallax) |
//!
//!   and `applySlots(material, slots, TSL)`, which assigns them;
//! - `lightSlots(THREE, scene)`: the four light slots the body reads, from three's lights;
//! - `textures`, `parameters`, `slots` (what each output feeds) and `setParameter`.
//!
//! The body is the validated naga module of the function shape (one function per output over
//! a `Surface` record), translated to TSL by [`writer`]: naga IR is the only complete typed
//! form of a material (node bodies carry checked WGSL snippets the builder does not see into),
//! and the translation follows naga's own rule for when a value is evaluated. The surface
//! record is filled from three's built-ins ([`SURFACE`], the one home of that mapping), the
//! material block from `uniform()`s named by the reflection, textures from the `textures`
//! argument by the reflection's names.

use super::Host;
use super::slot::{Slot, check_slot, slot_names};
use crate::back::{ShaderContents, ShaderFile, Target};
use crate::compiled::CompiledMaterial;
use crate::emit::{HostInterface, Shape};
use crate::error::CompileError;
use crate::reflect::{BindingKind, Conventions, MATERIAL_GROUP, TargetNames, TargetSlot};
use crate::types::ValueType;
use std::collections::BTreeMap;

mod js;
mod names;
pub mod writer;

#[derive(Debug, Clone, Copy, Default)]
pub struct ThreeTsl;

/// One surface field and the TSL that fills it from three's built-ins (`TSL` destructured).
pub struct SurfaceFeed {
    pub field: &'static str,
    pub value: &'static str,
}

/// The surface record from three: world-space values as shadeloom's vertex prologue makes
/// them (the normal and tangent turned to world space and made unit per vertex, then
/// interpolated), through three's `normalLocal` / `tangentLocal` / `positionWorld`, so
/// skinning and morphing apply. The tangent (the module's `worldTangent`) is the geometry's
/// `tangent` attribute with its `w` (three's `computeTangents()` and
/// `computeMikkTSpaceTangents` differ in its sign, SPEC §5), or on a geometry without one the
/// screen-space derivative frame three's own normal map uses then.
pub const SURFACE: &[SurfaceFeed] = &[
    SurfaceFeed {
        field: "world_position",
        value: "positionWorld",
    },
    SurfaceFeed {
        field: "world_normal",
        value: "varying(modelNormalMatrix.mul(normalLocal).normalize())",
    },
    SurfaceFeed {
        field: "world_tangent",
        value: "worldTangent(TSL)",
    },
    SurfaceFeed {
        field: "uv",
        value: "uv()",
    },
    SurfaceFeed {
        field: "second_uv",
        value: "uv(1)",
    },
    SurfaceFeed {
        field: "color",
        value: "attribute(\"color\", \"vec4\")",
    },
    SurfaceFeed {
        field: "occlusion",
        value: "attribute(\"occlusion\", \"float\")",
    },
    SurfaceFeed {
        field: "camera_position",
        value: "vec4(cameraPosition, 1)",
    },
    SurfaceFeed {
        field: "view",
        value: "cameraViewMatrix",
    },
    SurfaceFeed {
        field: "lights",
        value: "lightUniforms(THREE, TSL)",
    },
];

/// The TSL names [`SURFACE`]'s values use.
const SURFACE_TSL: &[&str] = &[
    "attribute",
    "cameraPosition",
    "cameraViewMatrix",
    "modelNormalMatrix",
    "normalLocal",
    "positionWorld",
    "uv",
    "varying",
    "vec4",
];

/// The slots of three's lit node materials (the property each output becomes).
const SLOTS: &[Slot] = &[
    Slot {
        output: "uv",
        types: &[ValueType::Vec2],
        feeds: "uvNode (material.contextNode getUV: every texture of three's material)",
    },
    Slot {
        output: "normal",
        types: &[ValueType::Vec3],
        feeds: "normalNode",
    },
    Slot {
        output: "base_color",
        types: &[ValueType::Vec3, ValueType::Vec4],
        feeds: "colorNode",
    },
    Slot {
        output: "occlusion",
        types: &[ValueType::F32],
        feeds: "aoNode",
    },
    Slot {
        output: "emissive",
        types: &[ValueType::Vec3],
        feeds: "emissiveNode",
    },
    Slot {
        output: "metallic",
        types: &[ValueType::F32],
        feeds: "metalnessNode",
    },
    Slot {
        output: "roughness",
        types: &[ValueType::F32],
        feeds: "roughnessNode",
    },
];

/// The output a material that brings its own lighting draws with.
const COLOR: &str = "color";

fn check_output(output: &str, ty: ValueType) -> Result<(), String> {
    if output == COLOR {
        return match ty {
            ValueType::Vec3 | ValueType::Vec4 => Ok(()),
            other => Err(format!(
                "colorNode takes vec3 or vec4, the output is {other}"
            )),
        };
    }
    if check_slot(SLOTS, output, ty, "three's")? {
        return Ok(());
    }
    Err(format!(
        "three's node materials have no slot for it ({COLOR}, {})",
        slot_names(SLOTS)
    ))
}

impl Host for ThreeTsl {
    fn name(&self) -> &'static str {
        "three-tsl"
    }
    fn summary(&self) -> &'static str {
        "an ES module for three.js WebGPURenderer (WebGPU and WebGL 2): the material body as \
         TSL, createNodeMaterial(THREE, TSL, textures) and createSlots for three's lit node \
         materials (normalNode, colorNode, aoNode, emissiveNode, uv)"
    }
    fn shape(&self) -> Shape {
        Shape::Functions
    }
    fn interface(&self) -> HostInterface {
        HostInterface {
            feeds_surface: |field| SURFACE.iter().any(|f| f.field == field),
            check_output,
            ..HostInterface::new(Shape::Functions)
        }
    }
    fn output_slots(&self) -> Vec<(&'static str, &'static str)> {
        SLOTS.iter().map(|s| (s.output, s.feeds)).collect()
    }
    fn targets(&self) -> &'static [Target] {
        &[Target::Wgsl]
    }
    /// One file: the module (`NAME.js`).
    fn write(
        &self,
        material: &CompiledMaterial,
        target: Target,
    ) -> Result<Vec<ShaderFile>, CompileError> {
        if target != Target::Wgsl {
            return Err(super::unsupported(self, target));
        }
        Ok(vec![ShaderFile {
            stage: None,
            extension: "js",
            contents: ShaderContents::Text(module(material)?),
        }])
    }
    fn target_names(&self, material: &CompiledMaterial) -> Result<Vec<TargetNames>, CompileError> {
        let bindings = material
            .reflection
            .bindings
            .iter()
            .map(|b| {
                let (name, note) = match &b.kind {
                    BindingKind::UniformBuffer { .. } => (
                        None,
                        "uniform() nodes, one per field: parameters[<node.param>], set with \
                         setParameter",
                    ),
                    BindingKind::Texture { .. } => (
                        Some(b.name.clone()),
                        "textures[<name>]: a THREE.Texture (CubeTexture for a cube), read through \
                         texture() / cubeTexture()",
                    ),
                    BindingKind::Sampler { .. } => (
                        None,
                        "the texture's own sampler state (wrap, filters, mipmaps)",
                    ),
                };
                TargetSlot {
                    group: MATERIAL_GROUP,
                    binding: b.binding,
                    name,
                    note: Some(note.into()),
                    ..TargetSlot::default()
                }
            })
            .collect();
        Ok(vec![TargetNames {
            target: Target::Wgsl.name().into(),
            bindings,
            attributes: Vec::new(),
            fragment_output: Some(
                "colorNode of createNodeMaterial, or the slots of createSlots".into(),
            ),
        }])
    }
    fn conventions(&self) -> Vec<Conventions> {
        vec![Conventions {
            target: Target::Wgsl.name().into(),
            clip_space: "three's own vertex stage (positionNode untouched): three's cameras",
            depth: "three's (per backend)",
            front_face: "three's material.side (FrontSide by default)",
        }]
    }
}

fn error(message: impl std::fmt::Display) -> CompileError {
    crate::back::backend_error(Target::Wgsl, format!("three-tsl host: {message}"))
}

/// The ES module.
fn module(material: &CompiledMaterial) -> Result<String, CompileError> {
    let r = &material.reflection;
    let exports: BTreeMap<String, String> = r
        .functions
        .iter()
        .map(|f| (f.name.clone(), f.output.clone()))
        .collect();
    let options = writer::Options {
        exports,
        varyings: r.varyings.iter().map(|v| v.name.clone()).collect(),
    };
    let written = writer::Writer::new(&material.module, &material.info, &options)
        .write()
        .map_err(|e| {
            let node = e
                .span
                .as_ref()
                .and_then(|s| material.source_map.node_at(s.start))
                .map(|n| format!(" ({n})"))
                .unwrap_or_default();
            error(format!("{e}{node}"))
        })?;
    let mut surface = Vec::new();
    for f in &r.surface {
        let feed = SURFACE
            .iter()
            .find(|s| s.field == f.name)
            .ok_or_else(|| error(format!("no three.js value for surface field `{}`", f.name)))?;
        surface.push((feed.field, feed.value));
    }
    Ok(js::module(material, &written.text, &surface, SURFACE_TSL))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_and_colour_are_the_outputs_three_takes() {
        check_output("color", ValueType::Vec4).unwrap();
        check_output("normal", ValueType::Vec3).unwrap();
        let e = check_output("normal", ValueType::F32).unwrap_err();
        assert!(e.contains("normalNode"), "{e}");
        let e = check_output("sheen", ValueType::F32).unwrap_err();
        assert!(e.contains("no slot"), "{e}");
    }
}
