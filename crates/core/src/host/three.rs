//! The `three` host: an ES module for three.js (r187, `WebGLRenderer`) that exports
//! `createMaterial(THREE, textures)`, returning a ready `THREE.ShaderMaterial`
//! (`glslVersion: THREE.GLSL3`) whose GLSL ES 3.00 reads three's own built-ins:
//!
//! | shadeloom | three.js |
//! |---|---|
//! | `frame.model` | `modelMatrix` (the object's `matrixWorld`) |
//! | `frame.view` | `viewMatrix` (the camera's `matrixWorldInverse`) |
//! | `frame.view_proj` | `projectionMatrix * viewMatrix` (OpenGL clip space, as three's cameras make) |
//! | `frame.normal_matrix` | `transpose(mat3(viewMatrix)) * normalMatrix` (world space; see below) |
//! | `frame.camera_position` | `cameraPosition` |
//! | `frame.lights[i]` | three's `directionalLights`, `pointLights` then `spotLights` (`lights: true`), to world space |
//! | attribute position, normal, tangent, uv0, uv1, color | `position`, `normal`, `tangent`, `uv`, `uv1`, `color` |
//! | attribute occlusion | `occlusion` (a custom `BufferAttribute`, item size 1) |
//! | material block | struct uniform `material` (`uniforms.material.value.<field>`, the reflection's `wgsl_name`) |
//! | texture `tN` + its sampler | `uniforms.tN.value`: a `THREE.Texture` whose sampler state `createMaterial` sets |
//! | fragment output | `frag_color`, then three's tone mapping and `linearToOutputTexel` |
//!
//! The GLSL is written by core's GLSL ES writer ([`crate::back::glsl_es`]) with the `webgl2`
//! host's interface (the reflection's names, OpenGL clip space, counter-clockwise front faces,
//! three's `FrontSide`) changed where three declares its own: no `#version` or precision line
//! (three prepends its own prelude, which declares `position`, `normal`, `uv`, the matrices and
//! `cameraPosition`), the attributes under three's names and declared by this host, no uniform
//! blocks (three binds plain and struct uniforms by name: the material is `uniform Material
//! material;`, the frame a global this host fills), and the entry point written as
//! `shadeloom_main`, called by this host's `main` after the frame record is filled from
//! three's built-ins, before the colour leaves like three's built-in materials' (tone mapping
//! when the renderer has it, then the renderer's or render target's output colour space). The
//! host places its own declarations between the writer's types and its interface; it edits no
//! text the writer wrote.
//!
//! Conversions, the one place they live:
//! - three gives `directionalLights[i].direction` (towards the light, unit) and
//!   `pointLights[i].position` in *view* space; shadeloom's lights are in world space, so the
//!   direction is turned back with `transpose(mat3(viewMatrix))` and a point's position is
//!   `transpose(mat3(viewMatrix)) * p + cameraPosition`. Both assume a rigid view matrix (no
//!   scale on the camera), as three's own `inverseTransformDirection` does. Light colours are
//!   three's `color * intensity` (lux for directional lights, candela for points and spots:
//!   physical units, which `phong` / `blinn-phong` with `physical: true` and `pbr` read as
//!   three's own materials do). A point or spot light's `distance` is the frame's range
//!   (KHR_lights_punctual's window, three's cut-off: the same curve); its `decay` is not in the
//!   record: the falloff is the inverse square (three's `decay` 2), and `createMaterial` warns
//!   once about a light with another. A spot light's `coneCos` / `penumbraCos` become the
//!   frame's cone (outer / inner, KHR's scale and offset, `shadeloom_cone`): three's
//!   `smoothstep` across the penumbra is KHR's square there, equal for a hard cone.
//! - Slot order: directional, point, then spot lights, each in three's order (shadow
//!   casters first). The host fills only the slots the material reads (one past the highest
//!   `frame.lights[i]` in its module, all of them for a computed index); lights past them are
//!   left out in that order, and `createMaterial`'s `onBeforeCompile` says so once per
//!   program with `console.warn`, as it does for rect-area lights, which are not read, and for
//!   hemisphere lights where the material has no parameter they fill. Light probes are not
//!   read either.
//! - Hemisphere and ambient lights: parameters the reflection marks with a `scene` feed (core's
//!   `SceneFeed`: the `hemisphere-ambient` node's `sky_color`, `ground_color`,
//!   `sky_direction`) are set before each draw from the scene's first `HemisphereLight` plus
//!   every `AmbientLight` (`js::SCENE_FEEDS`, shared with the three-tsl host): three's
//!   irradiance divided by pi, since three's Lambert reflects `irradiance * albedo / pi` where
//!   the node's surface reflects `albedo * colour`; the sky's direction is the light's world
//!   position, normalized. A scene with neither keeps the values set (`setParameter`).
//! - `frame.normal_matrix` is world space: three's `normalMatrix` is the view-space inverse
//!   transpose of `modelViewMatrix`, and `transpose(mat3(viewMatrix))` takes it back to world.
//! - Textures are used as three configured them (`js::USE_TEXTURE`): `flipY` is never set, so
//!   uv addresses the texture as three's own materials do (three's geometries with
//!   `TextureLoader`'s `flipY = true`, glTF meshes with `GLTFLoader`'s `flipY = false`: both
//!   upright); a render target's texture is neither re-uploaded nor given other sampler
//!   state; a mip filter only where the texture has or generates mips; a PMREM texture is
//!   refused with an error naming the binding.
//! - Tangents: the `tangent` attribute as three's normal maps read it (`B = w * cross(N, T)`,
//!   green along B), so a shadeloom normal map shows as `MeshPhongMaterial({ normalMap })` with
//!   the same geometry: `computeTangents()` or `computeMikkTSpaceTangents`. A geometry without
//!   one reads a zero tangent (`defaultAttributeValues`) and `console.error` says so once.
//!
//! Not read (a three.js user's own work): instancing (`instanceMatrix`), skinning, morph
//! targets, fog, shadows, clipping planes and the logarithmic depth buffer; `WebGPURenderer`
//! (a `ShaderMaterial` is WebGL only).
//!
//! Names three's prelude declares and the names this host adds are reserved in the writer:
//! it never hands one out for the material's own items (a WGSL `normal` becomes `normal_1`).

use super::Host;
use super::webgl2::FRAGMENT_OUTPUT;
use crate::back::reach::elements_read;
use crate::back::{ShaderContents, ShaderFile, ShaderStage, Target, glsl_es};
use crate::compiled::CompiledMaterial;
use crate::emit::Shape;
use crate::error::CompileError;
use crate::frame::{FrameField, LightField};
use crate::reflect::{
    BindingKind, Conventions, FRAME_GROUP, FRAME_VAR, MATERIAL_VAR, TargetNames, TargetSlot,
};
use crate::signature::Attribute;
use std::fmt::Write as _;

mod js;

/// How three's hemisphere and ambient lights fill scene-fed parameters, shared likewise.
pub(super) use js::{SCENE_FEEDS, SCENE_FEEDS_HEADER, has_scene_feeds};
use js::{SET_PARAMETER, create_material, json_string, template};
/// The `textures` and `parameters` exports, shared with the three-tsl module.
pub(super) use js::{parameters_json, textures_json};

#[derive(Debug, Clone, Copy, Default)]
pub struct Three;

/// The frame slots three's lights fill (core's `MAX_LIGHTS`).
const LIGHT_SLOTS: u8 = crate::signature::MAX_LIGHTS;
/// `main` of the webgl2 GLSL, called by the wrapper `main`.
const BODY_MAIN: &str = "shadeloom_main";
const FRAME_FN: &str = "shadeloom_frame";
/// The frame's spot record from three's cone (GLSL helper).
const CONE_FN: &str = "shadeloom_cone";

/// Names three's prelude (vertex and fragment, r187) declares or defines, and those this host
/// adds: the generated code must not use any of them for its own.
const RESERVED: &[&str] = &[
    "position",
    "normal",
    "uv",
    "uv1",
    "uv2",
    "uv3",
    "tangent",
    "color",
    "occlusion",
    "modelMatrix",
    "modelViewMatrix",
    "projectionMatrix",
    "viewMatrix",
    "normalMatrix",
    "cameraPosition",
    "isOrthographic",
    "directionalLights",
    "pointLights",
    "spotLights",
    "DirectionalLight",
    "PointLight",
    "SpotLight",
    "attribute",
    "varying",
    "pc_fragColor",
    "toneMapping",
    "toneMappingExposure",
    "linearToOutputTexel",
    "LinearTransferOETF",
    "sRGBTransferOETF",
    "sRGBTransferEOTF",
    "luminance",
    "saturate",
    BODY_MAIN,
    FRAME_FN,
    CONE_FN,
];

/// three's name for a mesh attribute.
pub fn attribute_name(attribute: Attribute) -> &'static str {
    match attribute {
        Attribute::Uv0 => "uv",
        other => other.ident(),
    }
}

impl Host for Three {
    fn name(&self) -> &'static str {
        "three"
    }
    fn summary(&self) -> &'static str {
        "an ES module for three.js: createMaterial(THREE, textures) returns a THREE.ShaderMaterial \
         (GLSL3) on three's built-in matrices, attributes and lights"
    }
    fn targets(&self) -> &'static [Target] {
        &[Target::GlslEs300]
    }
    fn shape(&self) -> Shape {
        Shape::EntryPoints
    }
    /// One file: the module (`NAME.js`).
    fn write(
        &self,
        material: &CompiledMaterial,
        target: Target,
    ) -> Result<Vec<ShaderFile>, CompileError> {
        match target {
            Target::GlslEs300 => Ok(vec![ShaderFile {
                stage: None,
                extension: "js",
                contents: ShaderContents::Text(module(material)?),
            }]),
            other => Err(super::unsupported(self, other)),
        }
    }
    fn target_names(&self, material: &CompiledMaterial) -> Result<Vec<TargetNames>, CompileError> {
        let r = &material.reflection;
        let mut names = TargetNames {
            target: Target::GlslEs300.name().into(),
            ..TargetNames::default()
        };
        for b in &r.bindings {
            let (name, note) = match (b.group, &b.kind) {
                (FRAME_GROUP, _) => (
                    None,
                    "three.js's built-ins, set by WebGLRenderer: modelMatrix, viewMatrix, \
                     projectionMatrix, normalMatrix, cameraPosition, directionalLights, \
                     pointLights",
                ),
                (_, BindingKind::UniformBuffer { .. }) => (
                    Some(MATERIAL_VAR.to_string()),
                    "struct uniform: material.uniforms.material.value[<uniform wgsl_name>]",
                ),
                (_, BindingKind::Texture { .. }) => (
                    Some(b.name.clone()),
                    "sampler uniform: material.uniforms[<name>].value is the THREE.Texture",
                ),
                (_, BindingKind::Sampler { .. }) => (
                    None,
                    "the texture's own sampler state (wrap, filters, mipmaps)",
                ),
            };
            names.bindings.push(TargetSlot {
                group: b.group,
                binding: b.binding,
                name,
                note: Some(note.into()),
                ..TargetSlot::default()
            });
        }
        names.attributes = r
            .vertex_attributes
            .iter()
            .map(|a| (a.location, attribute_name(a.attribute).to_string()))
            .collect();
        names.fragment_output = Some(FRAGMENT_OUTPUT.into());
        Ok(vec![names])
    }
    fn conventions(&self) -> Vec<Conventions> {
        vec![Conventions {
            target: Target::GlslEs300.name().into(),
            clip_space: "gl_Position = projectionMatrix * viewMatrix * modelMatrix * position: \
                         three's cameras (OpenGL clip space) give an upright picture",
            depth: "NDC z in [-1, 1] from three's projection matrices",
            front_face: "counter-clockwise (three's FrontSide); back faces culled",
        }]
    }
}

fn error(message: impl std::fmt::Display) -> CompileError {
    crate::back::backend_error(Target::GlslEs300, format!("three host: {message}"))
}

/// The ES module.
fn module(material: &CompiledMaterial) -> Result<String, CompileError> {
    let vert = write_stage(material, ShaderStage::Vertex)?;
    let frag = write_stage(material, ShaderStage::Fragment)?;
    let slots = light_slots(material);
    let tangents = material
        .reflection
        .vertex_attributes
        .iter()
        .any(|a| a.attribute == Attribute::Tangent);
    let name = &material.name;
    let vertex = stage(material, ShaderStage::Vertex, &vert, slots)?;
    let fragment = stage(material, ShaderStage::Fragment, &frag, slots)?;
    let mut js = String::new();
    let _ = writeln!(
        js,
        "// shadeloom material `{name}` for three.js (the `three` host); generated, do not edit.\n\
         // Usage: mesh.material = createMaterial(THREE, {{ {} }});\n{}",
        material
            .reflection
            .textures()
            .map(|(b, _, _)| format!("{}: texture", b.name))
            .collect::<Vec<_>>()
            .join(", "),
        header_conventions(slots, tangents, has_scene_feeds(material))
    );
    let _ = writeln!(js, "export const name = {};", json_string(name));
    let _ = writeln!(js, "export const vertexShader = {};", template(&vertex));
    let _ = writeln!(js, "export const fragmentShader = {};", template(&fragment));
    let _ = writeln!(
        js,
        "/** Textures by uniform name: what to load, and the sampler state createMaterial sets. */\n\
         export const textures = {};",
        textures_json(material)
    );
    let _ = writeln!(
        js,
        "/** Parameters by the material's `node.param` name: the field of the `material` uniform,\n \
         * its type, default and domain (setParameter brings values into it). */\n\
         export const parameters = {};",
        parameters_json(material)
    );
    js.push_str(&create_material(material, slots, tangents));
    if has_scene_feeds(material) {
        js.push_str(SCENE_FEEDS);
    }
    js.push_str(SET_PARAMETER);
    Ok(js)
}

/// One stage's GLSL parts with three's interface: the webgl2 host's, with three's attribute
/// names (declared by three or this host), the material a struct uniform, the frame a global
/// this host declares and fills, no header, the entry point `shadeloom_main`.
fn write_stage(
    material: &CompiledMaterial,
    stage: ShaderStage,
) -> Result<glsl_es::Written, CompileError> {
    let mut options = super::webgl2::options(material, stage, BODY_MAIN);
    options.header = false;
    for uniform in options.uniforms.values_mut() {
        *uniform = match uniform.name() {
            FRAME_VAR => glsl_es::Uniform::Host(FRAME_VAR.into()),
            _ => glsl_es::Uniform::Plain(MATERIAL_VAR.into()),
        };
    }
    if let (ShaderStage::Vertex, Some(entry)) = (stage, &mut options.entry) {
        for a in &material.reflection.vertex_attributes {
            entry.inputs.insert(
                a.location,
                glsl_es::Io {
                    name: attribute_name(a.attribute).into(),
                    by_host: true,
                },
            );
        }
    }
    options.reserved = RESERVED.iter().map(|r| r.to_string()).collect();
    glsl_es::write(&material.module, &material.info, &options)
        .map_err(|e| error(format!("{stage:?} stage: {e}")))
}

/// One stage's GLSL for three: the writer's types, this host's frame record and attributes,
/// the writer's interface and functions, then this host's `main`.
fn stage(
    material: &CompiledMaterial,
    stage: ShaderStage,
    written: &glsl_es::Written,
    slots: u8,
) -> Result<String, CompileError> {
    let mut out = written.declarations.clone();
    let frame = material
        .reflection
        .bindings
        .iter()
        .find(|b| b.group == FRAME_GROUP)
        .is_some_and(|b| written.reads.contains(&(b.group, b.binding)));
    if frame {
        let frame_type = written
            .types
            .get("Frame")
            .ok_or_else(|| error("the frame record's struct `Frame` is not written"))?;
        out.push_str(&frame_interface(stage, slots, frame_type));
        out.push('\n');
    }
    if stage == ShaderStage::Vertex {
        out.push_str(&attribute_declarations(material));
    }
    out.push_str(&written.interface);
    out.push_str(&written.functions);
    out.push_str(&wrapper_main(stage, frame, &material.name));
    Ok(out)
}

/// The vertex inputs three's prelude does not always declare.
fn attribute_declarations(material: &CompiledMaterial) -> String {
    let mut out = String::new();
    for a in &material.reflection.vertex_attributes {
        out.push_str(match a.attribute {
            // Declared by three's prelude for every ShaderMaterial.
            Attribute::Position | Attribute::Normal | Attribute::Uv0 => "",
            Attribute::Uv1 => "#ifndef USE_UV1\nin vec2 uv1;\n#endif\n",
            Attribute::Tangent => "#ifndef USE_TANGENT\nin vec4 tangent;\n#endif\n",
            // three declares a vec3 `color` for vertexColors with a 3-component attribute.
            Attribute::Color => {
                "#if defined(USE_COLOR) && !defined(USE_COLOR_ALPHA)\n\
                 #error \"shadeloom: the color attribute is a vec4 (RGBA); give the geometry a 4-component color or leave vertexColors off\"\n\
                 #elif !defined(USE_COLOR_ALPHA)\nin vec4 color;\n#endif\n"
            }
            Attribute::Occlusion => "in float occlusion;\n",
        });
    }
    out
}

/// How many of the frame's light slots the two stages read, from the module: one past the
/// highest constant index of `frame.lights` in what the entry points reach, every slot where an
/// index is computed (0: none).
fn light_slots(material: &CompiledMaterial) -> u8 {
    let r = &material.reflection;
    let read = elements_read(
        &material.module,
        &[r.vertex_entry.as_str(), r.fragment_entry.as_str()],
        FRAME_VAR,
        FrameField::Lights.name(),
    );
    if read.computed {
        return LIGHT_SLOTS;
    }
    read.constant.last().map_or(0, |&i| {
        u8::try_from(i)
            .unwrap_or(u8::MAX)
            .saturating_add(1)
            .min(LIGHT_SLOTS)
    })
}

/// The module header's conventions, the rules a three.js page can rely on.
fn header_conventions(slots: u8, tangents: bool, scene_fed: bool) -> String {
    let mut out = String::from(
        "// Conventions: OpenGL clip space from three's cameras, counter-clockwise front faces.\n\
         // Textures are used as three configured them (flipY, mapping, mips): uv as the geometry\n\
         // has it, so TextureLoader's (flipY = true) on three's geometries and GLTFLoader's\n\
         // (flipY = false) on glTF meshes are upright. Accepted: 2D textures (TextureLoader,\n\
         // DataTexture, HDRLoader's float / half DataTexture, compressed), CubeTexture and a\n\
         // WebGLCubeRenderTarget's texture for cube bindings (read along the direction as a cube\n\
         // render target is, GL's face orientation); a PMREM texture is refused with an error.\n",
    );
    if tangents {
        out.push_str(
            "// Tangent frame: three's, from the geometry's `tangent` attribute as three's own\n\
             // normal maps read it: B = tangent.w * cross(N, T), a normal map's green along B.\n\
             // computeTangents() (B towards +v) suits three's geometries with TextureLoader maps,\n\
             // computeMikkTSpaceTangents(g, MikkTSpace) (glTF's, B towards -v) glTF meshes with\n\
             // GLTFLoader's. A geometry without `tangent` is reported once (console.error).\n",
        );
    }
    if slots > 0 {
        let _ = writeln!(
            out,
            "// Lights: three's directional, point and spot lights in world space (distance: the\n\
             // range; falloff: inverse square, three's decay 2), {slots} slot(s) read; more are\n\
             // left out in three's order (directional, point, spot), with one warning."
        );
    }
    if scene_fed {
        out.push_str(SCENE_FEEDS_HEADER);
    }
    out
}

/// The frame record built from three's built-ins, in place of the frame block; `slots` of
/// its lights filled from three's.
fn frame_interface(stage: ShaderStage, slots: u8, frame_type: &str) -> String {
    let lights = slots > 0;
    let mut out = String::new();
    if stage == ShaderStage::Fragment {
        // three's fragment prelude declares only viewMatrix and cameraPosition.
        out.push_str("uniform mat4 modelMatrix;\nuniform mat4 projectionMatrix;\nuniform mat3 normalMatrix;\n");
    }
    if lights {
        let _ = write!(
            out,
            "#if NUM_DIR_LIGHTS > 0\n\
             struct DirectionalLight {{ vec3 direction; vec3 color; }};\n\
             uniform DirectionalLight directionalLights[NUM_DIR_LIGHTS];\n\
             #endif\n\
             #if NUM_POINT_LIGHTS > 0\n\
             struct PointLight {{ vec3 position; vec3 color; float distance; float decay; }};\n\
             uniform PointLight pointLights[NUM_POINT_LIGHTS];\n\
             #endif\n\
             #if NUM_SPOT_LIGHTS > 0\n\
             struct SpotLight {{ vec3 position; vec3 direction; vec3 color; float distance; float decay; float coneCos; float penumbraCos; }};\n\
             uniform SpotLight spotLights[NUM_SPOT_LIGHTS];\n\
             // The frame's spot record (KHR_lights_punctual's scale and offset) from three's\n\
             // cone: the outer cosine coneCos = cos(angle), the inner penumbraCos.\n\
             vec4 {CONE_FN}(vec3 shines, float cos_outer, float cos_inner) {{\n\
             \x20   float scale = 1.0 / max(cos_inner - cos_outer, 1e-4);\n\
             \x20   return vec4(normalize(shines) * scale, -cos_outer * scale - 1.0);\n\
             }}\n\
             #endif\n"
        );
    }
    let _ = write!(
        out,
        "{frame_type} {FRAME_VAR};\n\
         // shadeloom's frame record (world space) from three's built-ins.\n\
         {frame_type} {FRAME_FN}() {{\n\
         \x20   // viewMatrix is rigid (the camera's matrixWorldInverse): its inverse rotation is its transpose.\n\
         \x20   mat3 view_to_world = transpose(mat3(viewMatrix));\n\
         \x20   {frame_type} f;\n"
    );
    // Every field of the frame record, from three's built-ins.
    for field in FrameField::ALL {
        let name = field.name();
        let value = match field {
            FrameField::ViewProj => "projectionMatrix * viewMatrix",
            FrameField::View => "viewMatrix",
            FrameField::Model => "modelMatrix",
            FrameField::NormalMatrix => "mat4(view_to_world * normalMatrix)",
            FrameField::CameraPosition => "vec4(cameraPosition, 1.0)",
            FrameField::Lights => {
                let _ = writeln!(out, "    for (int i = 0; i < {LIGHT_SLOTS}; i++) {{");
                for l in LightField::ALL {
                    let _ = writeln!(out, "        f.{name}[i].{} = vec4(0.0);", l.name());
                }
                out.push_str("    }\n");
                continue;
            }
        };
        let _ = writeln!(out, "    f.{name} = {value};");
    }
    if lights {
        let lights = FrameField::Lights.name();
        // three's light records, field by field of the frame's.
        let slot = |source: &str, value: &dyn Fn(LightField) -> &'static str| {
            // Past the slots the material reads, lights are left out (createMaterial warns).
            let mut text = format!(
                "#if NUM_{source}_LIGHTS > 0\n\
                 \x20   for (int i = 0; i < NUM_{source}_LIGHTS && slot < {slots}; i++) {{\n"
            );
            if source != "POINT" {
                text.push_str("        // three: view space, towards the light.\n");
            }
            for l in LightField::ALL {
                let _ = writeln!(
                    text,
                    "        f.{lights}[slot].{} = {};",
                    l.name(),
                    value(l)
                );
            }
            text.push_str("        slot++;\n    }\n#endif\n");
            text
        };
        out.push_str("    int slot = 0;\n");
        out.push_str(&slot("DIR", &|l| match l {
            LightField::Position => {
                "vec4(normalize(view_to_world * directionalLights[i].direction), 0.0)"
            }
            LightField::Color => "vec4(directionalLights[i].color, 0.0)",
            LightField::Spot => "vec4(0.0)",
        }));
        out.push_str(&slot("POINT", &|l| match l {
            LightField::Position => {
                "vec4(view_to_world * pointLights[i].position + cameraPosition, 1.0)"
            }
            // distance: three's cut-off, KHR_lights_punctual's range (0: none).
            LightField::Color => "vec4(pointLights[i].color, pointLights[i].distance)",
            LightField::Spot => "vec4(0.0)",
        }));
        out.push_str(&slot("SPOT", &|l| match l {
            LightField::Position => {
                "vec4(view_to_world * spotLights[i].position + cameraPosition, 1.0)"
            }
            LightField::Color => "vec4(spotLights[i].color, spotLights[i].distance)",
            LightField::Spot => {
                "shadeloom_cone(view_to_world * -spotLights[i].direction, spotLights[i].coneCos, spotLights[i].penumbraCos)"
            }
        }));
    }
    out.push_str("    return f;\n}\n");
    out
}

fn wrapper_main(stage: ShaderStage, has_frame: bool, name: &str) -> String {
    let frame = if has_frame {
        format!("    {FRAME_VAR} = {FRAME_FN}();\n")
    } else {
        String::new()
    };
    let colour = match stage {
        ShaderStage::Vertex => String::new(),
        // As three's built-in materials end (tonemapping_fragment, colorspace_fragment).
        ShaderStage::Fragment => format!(
            "#ifdef TONE_MAPPING\n\
             \x20   {FRAGMENT_OUTPUT}.rgb = toneMapping({FRAGMENT_OUTPUT}.rgb);\n\
             #endif\n\
             \x20   {FRAGMENT_OUTPUT} = linearToOutputTexel({FRAGMENT_OUTPUT});\n"
        ),
    };
    format!(
        "\n// three.js entry point of `{name}`: frame from three's built-ins, body, colour out.\n\
         void main() {{\n{frame}    {BODY_MAIN}();\n{colour}}}\n"
    )
}
