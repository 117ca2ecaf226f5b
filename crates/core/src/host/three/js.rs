//! The three host's JavaScript: the `textures` and `parameters` exports, `createMaterial` and
//! `setParameter`, and the literals (numbers, strings, GLSL as template literals) they are
//! written with. The GLSL itself comes from [`super`].

use crate::compiled::CompiledMaterial;
use crate::reflect::MATERIAL_VAR;
use crate::signature::{ColorSpace, TextureDimension};
use crate::types::{ParamType, ValueType};
use std::fmt::Write as _;

/// The `textures` export (the three-tsl module's too).
pub(in crate::host) fn textures_json(material: &CompiledMaterial) -> String {
    let r = &material.reflection;
    let mut map = serde_json::Map::new();
    for (binding, desc, _) in r.textures() {
        let sampling = r.sampling.iter().find(|s| s.texture == binding.name);
        map.insert(
            binding.name.clone(),
            serde_json::json!({
                "source": desc.source,
                "dimension": match desc.dimension {
                    TextureDimension::D2 => "2d",
                    TextureDimension::Cube => "cube",
                },
                "colorSpace": match desc.color_space {
                    ColorSpace::Srgb => "srgb",
                    ColorSpace::Linear => "linear",
                },
                "wrap": sampling.map_or("clamp_to_edge", |s| s.address_mode),
                "mipmaps": sampling.is_some_and(|s| s.needs_mips),
                "nodes": binding.nodes,
            }),
        );
    }
    serde_json::to_string_pretty(&serde_json::Value::Object(map)).unwrap_or_default()
}

/// The `parameters` export (the three-tsl module's too).
pub(in crate::host) fn parameters_json(material: &CompiledMaterial) -> String {
    let mut map = serde_json::Map::new();
    for u in &material.reflection.uniforms {
        let mut entry = serde_json::json!({
            "field": u.wgsl_name,
            "type": match u.ty {
                ParamType::Value(v) => v.name().to_string(),
                ParamType::Vec4Array(n) => format!("vec4[{n}]"),
            },
            "default": u.domain.apply(&u.default.0),
            "domain": u.domain,
        });
        // Only where set: what `sceneFeeds` fills it from.
        if let Some(feed) = u.scene {
            entry["scene"] = serde_json::json!(feed);
        }
        map.insert(u.name.clone(), entry);
    }
    serde_json::to_string_pretty(&serde_json::Value::Object(map)).unwrap_or_default()
}

/// A JS expression for `value` of type `ty` (`THREE` in scope).
pub(super) fn js_value(ty: ParamType, value: &[f32]) -> String {
    let list = value
        .iter()
        .map(|x| js_number(*x))
        .collect::<Vec<_>>()
        .join(", ");
    match ty {
        ParamType::Value(ValueType::Vec2) => format!("new THREE.Vector2({list})"),
        ParamType::Value(ValueType::Vec3) => format!("new THREE.Vector3({list})"),
        ParamType::Value(ValueType::Vec4) => format!("new THREE.Vector4({list})"),
        // Column by column, as three's Matrix3.fromArray reads it.
        ParamType::Value(ValueType::Mat3) => format!("new THREE.Matrix3().fromArray([{list}])"),
        ParamType::Vec4Array(_) => format!("new Float32Array([{list}])"),
        ParamType::Value(_) => value.first().map_or("0".into(), |x| js_number(*x)),
    }
}

pub(super) fn js_number(x: f32) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else if x.is_nan() {
        "NaN".into()
    } else if x > 0.0 {
        "Infinity".into()
    } else {
        "-Infinity".into()
    }
}

pub(super) fn json_string(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_default()
}

/// `text` as a JS template literal.
pub(super) fn template(text: &str) -> String {
    let escaped = text
        .replace('\\', "\\\\")
        .replace('`', "\\`")
        .replace("${", "\\${");
    format!("`{escaped}`")
}

/// `createMaterial`, with `slots` the frame's light slots the material reads (0: unlit) and
/// `tangents` whether it reads the tangent attribute.
pub(super) fn create_material(material: &CompiledMaterial, slots: u8, tangents: bool) -> String {
    let r = &material.reflection;
    let scene_fed = has_scene_feeds(material);
    let mut fields = String::new();
    for u in &r.uniforms {
        let _ = writeln!(
            fields,
            "    {}: {},",
            u.wgsl_name,
            js_value(u.ty, &u.domain.apply(&u.default.0))
        );
    }
    let lights = slots > 0;
    let uniforms = if lights {
        "THREE.UniformsUtils.clone(THREE.UniformsLib.lights)"
    } else {
        "{}"
    };
    let material_uniform = if r.uniforms.is_empty() {
        String::new()
    } else {
        format!("  uniforms.{MATERIAL_VAR} = {{ value: {{\n{fields}  }} }};\n")
    };
    // A material with scene-fed parameters reads the hemisphere lights through them.
    let (unread, unread_what) = if scene_fed {
        ("p.numRectAreaLights", "rect-area lights are")
    } else {
        (
            "p.numHemiLights + p.numRectAreaLights",
            "hemisphere and rect-area lights are",
        )
    };
    let light_check = if lights {
        format!(
            "\x20 // Lights past the slots are left out in three's order (directional, point, spot;\n\
             \x20 // shadow casters first), said once per program.\n\
             \x20 material.onBeforeCompile = (p) => {{\n\
             \x20   const read = p.numDirLights + p.numPointLights + p.numSpotLights;\n\
             \x20   if (read > {slots}) console.warn(`${{name}}: the scene has ${{p.numDirLights}} directional + ${{p.numPointLights}} point + ${{p.numSpotLights}} spot lights; this material reads {slots} light slot(s) and uses the first {slots} (directional, then point, then spot, in three's order)`);\n\
             \x20   if ({unread} > 0) console.warn(`${{name}}: {unread_what} not read by this material`);\n\
             \x20 }};\n\
             \x20 // The falloff is KHR_lights_punctual's inverse square: three's decay 2.\n\
             \x20 let decayChecked = false;\n\
             \x20 checks.push((scene) => {{\n\
             \x20   if (decayChecked) return;\n\
             \x20   decayChecked = true;\n\
             \x20   scene.traverseVisible((light) => {{\n\
             \x20     if ((light.isPointLight || light.isSpotLight) && light.decay !== 2) console.warn(`${{name}}: light \"${{light.name}}\" has decay ${{light.decay}}; this material's falloff is the inverse square (decay 2)`);\n\
             \x20   }});\n\
             \x20 }});\n"
        )
    } else {
        String::new()
    };
    let tangent_check = if tangents {
        "\x20 // A geometry without a tangent attribute would read a zero tangent (no relief).\n\
         \x20 material.defaultAttributeValues.tangent = [0, 0, 0, 1];\n\
         \x20 const warned = new WeakSet();\n\
         \x20 checks.push((scene, geometry) => {\n\
         \x20   if (!geometry.attributes.tangent && !warned.has(geometry)) {\n\
         \x20     warned.add(geometry);\n\
         \x20     console.error(`${name}: geometry \"${geometry.name}\" has no tangent attribute, which this material's tangent frame reads: call geometry.computeTangents() (three's built-in geometries) or BufferGeometryUtils.computeMikkTSpaceTangents(geometry, MikkTSpace) (glTF meshes), or compile the material for a mesh without tangents (--attributes without tangent: perturb-normal then uses its per-pixel frame)`);\n\
         \x20   }\n\
         \x20 });\n"
    } else {
        ""
    };
    let scene_check = if scene_fed {
        "\x20 // The parameters marked `scene`, from three's hemisphere and ambient lights as drawn.\n\
         \x20 checks.push((scene) => {\n\
         \x20   const feeds = sceneFeeds(THREE, scene);\n\
         \x20   if (!feeds) return;\n\
         \x20   for (const [key, p] of Object.entries(parameters)) {\n\
         \x20     if (p.scene && feeds[p.scene]) setParameter(material, key, feeds[p.scene]);\n\
         \x20   }\n\
         \x20   material.uniformsNeedUpdate = true;\n\
         \x20 });\n"
    } else {
        ""
    };
    format!(
        "{USE_TEXTURE}\n\
         /** A THREE.ShaderMaterial of this material; `maps` holds a THREE.Texture per entry of\n \
         * `textures` (see useTexture for the kinds and what is set on them). */\n\
         export function createMaterial(THREE, maps = {{}}) {{\n\
         \x20 const uniforms = {uniforms};\n\
         {material_uniform}\
         \x20 for (const [uniform, t] of Object.entries(textures)) {{\n\
         \x20   uniforms[uniform] = {{ value: useTexture(THREE, uniform, t, maps[uniform]) }};\n\
         \x20 }}\n\
         \x20 const material = new THREE.ShaderMaterial({{\n\
         \x20   name, glslVersion: THREE.GLSL3, vertexShader, fragmentShader, uniforms,\n\
         \x20   lights: {lights}, side: THREE.FrontSide,\n\
         \x20 }});\n\
         \x20 // What three's scene and geometry must bring, checked as they are drawn (said once).\n\
         \x20 const checks = [];\n\
         {light_check}\
         {tangent_check}\
         {scene_check}\
         \x20 if (checks.length > 0) material.onBeforeRender = (renderer, scene, camera, geometry) => checks.forEach((check) => check(scene, geometry));\n\
         \x20 return material;\n\
         }}\n"
    )
}

/// How the module takes a texture (see the module header's list of kinds).
const USE_TEXTURE: &str = r#"
const WRAP = { repeat: "RepeatWrapping", clamp_to_edge: "ClampToEdgeWrapping", mirror_repeat: "MirroredRepeatWrapping" };

/** `texture` for the binding `uniform` (`t`, its entry of `textures`), used as three configured
 * it: flipY, mapping and the mips it has are left alone. A render target's texture (a
 * WebGLCubeRenderTarget's, from fromEquirectangularTexture or a CubeCamera) is used as it is:
 * three set its sampler state when it made the target, and it is never re-uploaded. On other
 * textures the wrap, the filters (a mip filter only where the texture has or generates mips)
 * and the colour space are set from the reflection, and needsUpdate only when one of them
 * changed on a texture that already holds its image. */
function useTexture(THREE, uniform, t, texture) {
  const fail = (why) => {
    const message = `${name}: textures.${uniform} (${t.source}, ${t.dimension}) ${why}`;
    console.error(message);
    throw new Error(message);
  };
  if (!texture || !texture.isTexture) fail("is missing: createMaterial needs a THREE.Texture");
  if (texture.mapping === THREE.CubeUVReflectionMapping) fail("is a PMREM texture (CubeUVReflectionMapping), which this material cannot sample: give it the cube the PMREM was made from (a CubeTexture, or a WebGLCubeRenderTarget's texture)");
  if (t.dimension === "cube" && !texture.isCubeTexture) fail("must be a THREE.CubeTexture or a WebGLCubeRenderTarget's texture; an equirect (HDRLoader, TextureLoader) becomes one with new THREE.WebGLCubeRenderTarget(size).fromEquirectangularTexture(renderer, texture)");
  if (t.dimension === "2d" && (texture.isCubeTexture || texture.isData3DTexture || texture.isDataArrayTexture)) fail("must be a 2D THREE.Texture");
  if (texture.isRenderTargetTexture) {
    const mips = texture.generateMipmaps && texture.minFilter !== THREE.LinearFilter && texture.minFilter !== THREE.NearestFilter;
    if (t.mipmaps && !mips) console.warn(`${name}: textures.${uniform} is a render target without mips; lookups that want a level above 0 read level 0`);
    return texture;
  }
  // three's mipmaps: a cube's hold levels 1 and up, a 2D texture's start at level 0.
  const supplied = texture.mipmaps.length > (texture.isCubeTexture ? 0 : 1);
  const hasMips = supplied || (texture.mipmaps.length === 0 && texture.generateMipmaps);
  const state = {
    wrapS: THREE[WRAP[t.wrap]],
    wrapT: THREE[WRAP[t.wrap]],
    magFilter: THREE.LinearFilter,
    minFilter: hasMips || (t.mipmaps && texture.mipmaps.length === 0) ? THREE.LinearMipmapLinearFilter : THREE.LinearFilter,
    // Only where the material's lookups want mips and the texture brings none.
    generateMipmaps: t.mipmaps && texture.mipmaps.length === 0 ? true : texture.generateMipmaps,
    colorSpace: t.colorSpace === "srgb" ? THREE.SRGBColorSpace : THREE.NoColorSpace,
  };
  let changed = false;
  for (const [key, value] of Object.entries(state)) {
    if (texture[key] !== value) {
      texture[key] = value;
      changed = true;
    }
  }
  const hasImage = Array.isArray(texture.image) ? texture.image.length > 0 : Boolean(texture.image);
  if (changed && hasImage) texture.needsUpdate = true;
  return texture;
}
"#;

/// The module header's line about [`SCENE_FEEDS`], for a material that has scene-fed parameters.
pub(in crate::host) const SCENE_FEEDS_HEADER: &str = "\
// Hemisphere and ambient lights: the parameters marked `scene` in `parameters` (the hemisphere\n\
// node's sky_color, ground_color, sky_direction) follow, at each draw, the scene's first\n\
// HemisphereLight plus every AmbientLight: three's irradiance / pi (three's Lambert reflects\n\
// irradiance * albedo / pi, the node's surface albedo * colour); the sky's direction is the\n\
// light's world position, normalized. A scene with neither keeps the values set.\n";

/// Whether any parameter is filled from three's scene (the module then holds [`SCENE_FEEDS`]).
pub(in crate::host) fn has_scene_feeds(material: &CompiledMaterial) -> bool {
    material
        .reflection
        .uniforms
        .iter()
        .any(|u| u.scene.is_some())
}

/// The one home of how three's hemisphere and ambient lights become the parameters the
/// reflection marks with a `scene` feed (core's `SceneFeed`), for both three modules.
pub(in crate::host) const SCENE_FEEDS: &str = r#"
const warnedFeeds = new WeakSet();

/** The values of the parameters marked `scene` (see `parameters`) from three's `scene`, or null
 * where it has neither a HemisphereLight nor an AmbientLight (they keep the values set). three
 * adds every AmbientLight's color * intensity to the irradiance of each HemisphereLight,
 * mix(groundColor, color, 0.5 * dot(N, up) + 0.5) * intensity, and a Lambertian surface
 * reflects irradiance * albedo / pi (BRDF_Lambert); the hemisphere node's colours are radiance
 * (its surface reflects albedo * colour), so each is three's irradiance / pi. Up is the light's
 * world position, normalized, as three's own lighting reads it. One hemisphere is read, the
 * first in scene order; more are said once per scene with console.warn (three sums them). */
function sceneFeeds(THREE, scene) {
  const hemispheres = [];
  const ambient = [0, 0, 0];
  let ambients = 0;
  scene.traverseVisible((o) => {
    if (o.isHemisphereLight) hemispheres.push(o);
    else if (o.isAmbientLight) {
      ambients++;
      ambient[0] += o.color.r * o.intensity;
      ambient[1] += o.color.g * o.intensity;
      ambient[2] += o.color.b * o.intensity;
    }
  });
  if (hemispheres.length === 0 && ambients === 0) return null;
  if (hemispheres.length > 1 && !warnedFeeds.has(scene)) {
    warnedFeeds.add(scene);
    console.warn(`${name}: the scene has ${hemispheres.length} hemisphere lights; this material reads the first`);
  }
  const radiance = (color, intensity) => [0, 1, 2].map((k) => ((color ? color[k] * intensity : 0) + ambient[k]) / Math.PI);
  const h = hemispheres[0];
  const feeds = {
    hemisphere_sky: radiance(h && [h.color.r, h.color.g, h.color.b], h ? h.intensity : 0),
    hemisphere_ground: radiance(h && [h.groundColor.r, h.groundColor.g, h.groundColor.b], h ? h.intensity : 0),
  };
  if (h) feeds.hemisphere_up = new THREE.Vector3().setFromMatrixPosition(h.matrixWorld).normalize().toArray();
  return feeds;
}
"#;

pub(super) const SET_PARAMETER: &str = r#"
/** Sets parameter `key` (`node.param`, see `parameters`) of a material from createMaterial,
 * brought into its domain first as the shader expects; `value` is a number or an array. */
export function setParameter(material, key, value) {
  const p = parameters[key];
  if (!p) throw new Error(`${name}: no parameter ${key}; parameters: ${Object.keys(parameters).join(", ")}`);
  let v = typeof value === "number" ? [value] : Array.from(value);
  if (v.length !== p.default.length) throw new Error(`${name}: ${key} takes ${p.default.length} numbers, got ${v.length}`);
  if (p.domain.unit_vector) {
    const len = Math.hypot(...v);
    v = len > 0 && isFinite(len) ? v.map((x) => x / len) : p.domain.unit_vector.fallback.slice();
  } else if (p.domain.range) {
    v = v.map((x) => (isNaN(x) ? p.domain.range.min : Math.min(Math.max(x, p.domain.range.min), p.domain.range.max)));
  }
  const fields = material.uniforms.material.value;
  const current = fields[p.field];
  if (typeof current === "number") fields[p.field] = v[0];
  else if (current.fromArray) current.fromArray(v);
  else current.set(v);
}
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glsl_text_becomes_a_template_literal_that_cannot_end_early() {
        assert_eq!(template("a`b${c}\\d"), "`a\\`b\\${c}\\\\d`");
    }

    #[test]
    fn parameter_values_are_three_objects() {
        let v3 = ParamType::Value(ValueType::Vec3);
        assert_eq!(
            js_value(v3, &[1.0, 0.5, 0.0]),
            "new THREE.Vector3(1.0, 0.5, 0.0)"
        );
        assert_eq!(js_value(ParamType::Value(ValueType::F32), &[0.25]), "0.25");
        assert_eq!(js_number(f32::INFINITY), "Infinity");
    }
}
