//! The three-tsl host's JavaScript around the translated body: the exports (`textures`,
//! `parameters`, `slots`), the surface record from three's built-ins, the light slots from
//! three's lights, the material's uniforms, and `createSlots` / `applySlots` /
//! `createNodeMaterial` / `setParameter`.

use super::names::js_f32;
use crate::compiled::CompiledMaterial;
use crate::reflect::{BindingKind, MATERIAL_VAR};
use crate::types::{ParamType, ValueType};
use std::fmt::Write as _;

/// How each slot output becomes the node three's material takes (`call` is the output's
/// value); the slot names are [`super::SLOTS`]'.
fn slot_node(output: &str, ty: ValueType) -> Option<(&'static str, String)> {
    Some(match (output, ty) {
        // three's normalNode is in view space.
        ("normal", _) => (
            "normalNode",
            "transformDirection(call, cameraViewMatrix)".into(),
        ),
        ("base_color", ValueType::Vec3) => ("colorNode", "vec4(call, 1)".into()),
        ("base_color", _) => ("colorNode", "call".into()),
        ("occlusion", _) => ("aoNode", "call".into()),
        ("emissive", _) => ("emissiveNode", "call".into()),
        ("metallic", _) => ("metalnessNode", "call".into()),
        ("roughness", _) => ("roughnessNode", "call".into()),
        ("uv", _) => ("uvNode", "call".into()),
        _ => return None,
    })
}

fn json(value: &serde_json::Value) -> String {
    serde_json::to_string_pretty(value).unwrap_or_default()
}

/// A `uniform()` (or `uniformArray()`) holding `value`.
fn uniform_node(ty: ParamType, value: &[f32]) -> String {
    let list = |v: &[f32]| v.iter().map(|x| js_f32(*x)).collect::<Vec<_>>().join(", ");
    match ty {
        ParamType::Value(ValueType::Vec2) => format!("uniform(new THREE.Vector2({}))", list(value)),
        ParamType::Value(ValueType::Vec3) => format!("uniform(new THREE.Vector3({}))", list(value)),
        ParamType::Value(ValueType::Vec4) => format!("uniform(new THREE.Vector4({}))", list(value)),
        // Column by column, as three's Matrix3.fromArray reads it.
        ParamType::Value(ValueType::Mat3) => {
            format!("uniform(new THREE.Matrix3().fromArray([{}]))", list(value))
        }
        ParamType::Value(ValueType::Bool) => {
            format!("uniform({})", value.first().is_some_and(|x| *x != 0.0))
        }
        ParamType::Vec4Array(_) => format!(
            "uniformArray([{}], \"vec4\")",
            value
                .chunks(4)
                .map(|c| format!("new THREE.Vector4({})", list(c)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        ParamType::Value(_) => format!(
            "uniform({})",
            value.first().map_or("0".into(), |x| js_f32(*x))
        ),
    }
}

/// The module: header, exports, the translated `program`, and the host's functions.
pub(super) fn module(
    material: &CompiledMaterial,
    program: &str,
    surface: &[(&str, &str)],
    surface_tsl: &[&str],
) -> String {
    let r = &material.reflection;
    let name = &material.name;
    let texture_list = r
        .textures()
        .map(|(b, _, _)| format!("{}: texture", b.name))
        .collect::<Vec<_>>()
        .join(", ");
    let color = r.functions.iter().find(|f| f.output == super::COLOR);
    let scene_fed = crate::host::three::has_scene_feeds(material);
    let mut js = String::new();
    let _ = writeln!(
        js,
        "// shadeloom material `{name}` for three.js WebGPURenderer (the `three-tsl` host: TSL, both backends);\n\
         // generated, do not edit.\n\
         // Usage: import * as THREE from \"three/webgpu\"; import * as TSL from \"three/tsl\";\n\
         //   mesh.material = createNodeMaterial(THREE, TSL, {{ {texture_list} }});\n\
         //   or: applySlots(new THREE.MeshStandardNodeMaterial(), createSlots(THREE, TSL, {{ ... }}), TSL);\n\
         // Conventions: three's own (uv() as three's materials read it, textures as three configured\n\
         // them, cube lookups through cubeTexture()); world-space lighting from lightSlots().\n\
         // Tangents: the geometry's `tangent` attribute, bitangent = w * cross(normal, tangent) as three's\n\
         // normalMap reads it; on a geometry without `tangent`, the screen-space derivative frame three's\n\
         // normal map uses then (made orthonormal: see worldTangent). Vertex-stage nodes run in TSL's\n\
         // vertex stage (varying())."
    );
    if scene_fed {
        js.push_str(crate::host::three::SCENE_FEEDS_HEADER);
    }
    let _ = writeln!(
        js,
        "\nexport const name = {};",
        serde_json::to_string(name).unwrap_or_default()
    );
    let _ = writeln!(
        js,
        "/** Textures by name: what to load, its kind and colour space, the wrap the body expects. */\n\
         export const textures = {};",
        crate::host::three::textures_json(material)
    );
    let _ = writeln!(
        js,
        "/** Parameters by the material's `node.param` name (setParameter brings values into the domain). */\n\
         export const parameters = {};",
        crate::host::three::parameters_json(material)
    );
    let slots: serde_json::Map<String, serde_json::Value> = r
        .slots
        .iter()
        .map(|s| (s.output.clone(), serde_json::Value::from(s.feeds)))
        .collect();
    let _ = writeln!(
        js,
        "/** The outputs that are slots of three's lit node materials, and what each feeds. */\n\
         export const slots = {};",
        json(&serde_json::Value::Object(slots))
    );
    let _ = write!(
        js,
        "\n/** The material's body, translated from its validated naga module: one function per\n \
         * WGSL function, building TSL nodes onto the stack of the Fn it is called in. */\n\
         function program(TSL) {{\n{program}}}\n"
    );
    // The surface record.
    let fields: String = surface
        .iter()
        .map(|(f, v)| format!("    {f}: {v},\n"))
        .collect();
    let _ = write!(
        js,
        "\n/** The surface record the body reads, from three's built-ins. */\n\
         function surfaceNodes(THREE, TSL) {{\n\
         \x20 const {{ {} }} = TSL;\n\
         \x20 return {{\n{fields}  }};\n}}\n",
        surface_tsl.join(", ")
    );
    if surface.iter().any(|(f, _)| *f == "world_tangent") {
        js.push_str(WORLD_TANGENT);
    }
    js.push_str(LIGHTS);
    // The material block.
    let mut uniforms = String::new();
    for u in &r.uniforms {
        let _ = writeln!(
            uniforms,
            "  const {} = {};\n  block[{}] = {0};\n  byName[{}] = {0};",
            u.wgsl_name,
            uniform_node(u.ty, &u.domain.apply(&u.default.0)),
            serde_json::to_string(&u.wgsl_name).unwrap_or_default(),
            serde_json::to_string(&u.name).unwrap_or_default(),
        );
    }
    let _ = write!(
        js,
        "\n/** The material block as uniform() nodes: by field (what the body reads) and by `node.param`. */\n\
         function materialUniforms(THREE, TSL) {{\n\
         \x20 const {{ uniform, uniformArray }} = TSL;\n\
         \x20 const block = {{}};\n\
         \x20 const byName = {{}};\n\
         {uniforms}\
         \x20 return {{ block, byName }};\n}}\n"
    );
    js.push_str(TEXTURES);
    // Arguments of every output function, in the reflection's order.
    let args: Vec<String> = r
        .parameters
        .iter()
        .enumerate()
        .map(|(k, p)| {
            if k == 0 && !r.surface.is_empty() {
                return "surface".to_string();
            }
            if p == MATERIAL_VAR {
                return "uniforms.block".to_string();
            }
            match r.bindings.iter().find(|b| &b.name == p).map(|b| &b.kind) {
                Some(BindingKind::Texture { .. }) => {
                    format!("maps[{}]", serde_json::to_string(p).unwrap_or_default())
                }
                _ => "null".to_string(),
            }
        })
        .collect();
    let feed = if scene_fed {
        "\x20 feedFromScene(THREE, uniforms.byName);\n"
    } else {
        ""
    };
    let _ = write!(
        js,
        "\n/** The body's outputs as TSL nodes, over one surface record, one set of uniforms and textures. */\n\
         function build(THREE, TSL, textureMaps) {{\n\
         \x20 const maps = textureNodes(THREE, TSL, textureMaps);\n\
         \x20 const uniforms = materialUniforms(THREE, TSL);\n\
         {feed}\
         \x20 const surface = surfaceNodes(THREE, TSL);\n\
         \x20 const body = program(TSL);\n\
         \x20 const args = [{}];\n\
         \x20 return {{ output: (key) => body[key](...args), parameters: uniforms.byName }};\n}}\n",
        args.join(", ")
    );
    if scene_fed {
        js.push_str(crate::host::three::SCENE_FEEDS);
        js.push_str(FEED_FROM_SCENE);
    }
    // Slots.
    let mut slot_lines = String::new();
    for f in &r.functions {
        if let Some((property, node)) = slot_node(&f.output, f.ty) {
            let call = format!(
                "b.output({})",
                serde_json::to_string(&f.output).unwrap_or_default()
            );
            let _ = writeln!(
                slot_lines,
                "  slots.{property} = Fn(() => {})();",
                node.replace("call", &call)
            );
        }
    }
    let _ = write!(
        js,
        "\n/** The outputs that feed three's lit node materials, as the nodes they take: {}. */\n\
         export function createSlots(THREE, TSL, textureMaps = {{}}) {{\n\
         \x20 const {{ Fn, vec4, transformDirection, cameraViewMatrix }} = TSL;\n\
         \x20 const b = build(THREE, TSL, textureMaps);\n\
         \x20 const slots = {{ parameters: b.parameters }};\n\
         {slot_lines}\
         \x20 return slots;\n}}\n",
        if r.slots.is_empty() {
            "none (this material brings its own lighting: createNodeMaterial)".to_string()
        } else {
            r.slots
                .iter()
                .map(|s| s.output.clone())
                .collect::<Vec<_>>()
                .join(", ")
        }
    );
    js.push_str(APPLY_SLOTS);
    let whole = match color {
        Some(f) => {
            let node = match f.ty {
                ValueType::Vec3 => "vec4(b.output(\"color\"), 1)",
                _ => "b.output(\"color\")",
            };
            format!(
                "\x20 const {{ Fn, vec4 }} = TSL;\n\
                 \x20 const b = build(THREE, TSL, textureMaps);\n\
                 \x20 const material = new THREE.MeshBasicNodeMaterial({{ name }});\n\
                 \x20 material.colorNode = Fn(() => {node})();\n\
                 \x20 material.userData.shadeloom = {{ parameters: b.parameters }};\n\
                 \x20 return material;\n"
            )
        }
        None => "\x20 const slots = createSlots(THREE, TSL, textureMaps);\n\
                 \x20 const material = new THREE.MeshStandardNodeMaterial({ name });\n\
                 \x20 applySlots(material, slots, TSL);\n\
                 \x20 material.userData.shadeloom = { parameters: slots.parameters };\n\
                 \x20 return material;\n"
            .to_string(),
    };
    let _ = write!(
        js,
        "\n/** The whole material: {}. */\n\
         export function createNodeMaterial(THREE, TSL, textureMaps = {{}}) {{\n{whole}}}\n",
        if color.is_some() {
            "a MeshBasicNodeMaterial whose colorNode is the material's colour (its own lighting)"
        } else {
            "a MeshStandardNodeMaterial with the slots set, lit by three"
        }
    );
    js.push_str(SET_PARAMETER);
    js
}

/// The surface's world tangent: the geometry's, or the derivative frame.
const WORLD_TANGENT: &str = r#"
/** The surface's world tangent, w the bitangent's sign (bitangent = w * cross(normal, tangent)).
 * A geometry with a `tangent` attribute: that, as three's normalMap reads it. Without one: the
 * screen-space derivative frame three's own normal map uses then (three's TangentUtils, after
 * http://www.thetenthplanet.de/archives/1180), in world space: the tangent made unit, w the sign
 * that turns cross(normal, tangent) towards its bitangent. three keeps that frame's two lengths
 * (tangent-space x and y scaled apart where the UV map stretches one direction more than the
 * other, as on a SphereGeometry); this frame is orthonormal, so the two agree where the UV map
 * has equal scales (a square PlaneGeometry, BoxGeometry's faces). The vertex stage has no
 * derivatives: a vertex-stage node reads the attribute, which the geometry must then have. */
function worldTangent(TSL) {
  const { Fn, varying, vec4, float, cross, dot, dFdx, dFdy, inverseSqrt, max, select, modelNormalMatrix, modelWorldMatrix, normalLocal, positionWorld, tangentGeometry, tangentLocal, uv } = TSL;
  const attributeTangent = varying(vec4(modelWorldMatrix.mul(vec4(tangentLocal, 0)).xyz.normalize(), tangentGeometry.w));
  return Fn((builder) => {
    const hasTangent = builder.geometry && builder.geometry.hasAttribute("tangent");
    if (hasTangent || builder.shaderStage !== "fragment") return attributeTangent;
    const n = varying(modelNormalMatrix.mul(normalLocal).normalize()).normalize();
    const q0 = dFdx(positionWorld);
    const q1 = dFdy(positionWorld);
    const st0 = dFdx(uv());
    const st1 = dFdy(uv());
    const q1perp = cross(q1, n);
    const q0perp = cross(n, q0);
    const t = q1perp.mul(st0.x).add(q0perp.mul(st1.x));
    const b = q1perp.mul(st0.y).add(q0perp.mul(st1.y));
    const unit = t.mul(inverseSqrt(max(dot(t, t), float(1e-30))));
    return vec4(unit, select(dot(cross(n, unit), b).greaterThanEqual(float(0)), float(1), float(-1)));
  }, "vec4")();
}
"#;

/// The one home of the mapping from three's lights to the body's light slots.
const LIGHTS: &str = r#"
const warnedScenes = new WeakSet();

/** The four light slots the body reads, from three's lights, mapped as the `three` host's module
 * maps them: directional, point, then spot lights, each in scene order with shadow casters
 * first; lights past the fourth are left out. position: a directional light's world direction
 * towards the light (w = 0), a point or spot light's world position (w = 1); color: color *
 * intensity, w the range (three's `distance`, KHR_lights_punctual's window; 0: none); spot: a
 * spot light's cone (KHR's scale and offset along the world direction it shines, from three's
 * `angle` and `penumbra`; zero: no cone). The falloff is the inverse square (three's `decay`
 * 2). Said once per scene with console.warn: lights left out, a light with another decay, and
 * rect-area lights, which are not read. */
export function lightSlots(THREE, scene) {
  const directional = [];
  const point = [];
  const spot = [];
  const unread = [];
  if (scene) {
    scene.traverseVisible((o) => {
      if (o.isDirectionalLight) directional.push(o);
      else if (o.isPointLight) point.push(o);
      else if (o.isSpotLight) spot.push(o);
      else if (o.isRectAreaLight) unread.push(o);
    });
  }
  const castersFirst = (list) => list.filter((l) => l.castShadow).concat(list.filter((l) => !l.castShadow));
  const lights = castersFirst(directional).concat(castersFirst(point), castersFirst(spot));
  if (scene && !warnedScenes.has(scene)) {
    warnedScenes.add(scene);
    if (lights.length > 4) console.warn(`${name}: the material reads 4 lights; the scene has ${directional.length} directional + ${point.length} point + ${spot.length} spot lights, the last ${lights.length - 4} (directional, then point, then spot) are left out`);
    for (const l of point.concat(spot)) {
      if (l.decay !== 2) console.warn(`${name}: light "${l.name}" has decay ${l.decay}; this material's falloff is the inverse square (decay 2)`);
    }
    if (unread.length > 0) console.warn(`${name}: rect-area lights are not read by this material`);
  }
  const slots = [];
  for (let i = 0; i < 4; i++) {
    const light = lights[i];
    const position = new THREE.Vector4(0, 0, 0, 0);
    const color = new THREE.Vector4(0, 0, 0, 0);
    const cone = new THREE.Vector4(0, 0, 0, 0);
    if (light) {
      const at = new THREE.Vector3().setFromMatrixPosition(light.matrixWorld);
      const target = light.target ? new THREE.Vector3().setFromMatrixPosition(light.target.matrixWorld) : null;
      const range = light.isDirectionalLight ? 0 : light.distance;
      if (light.isDirectionalLight) {
        const towards = at.clone().sub(target).normalize();
        position.set(towards.x, towards.y, towards.z, 0);
      } else {
        position.set(at.x, at.y, at.z, 1);
      }
      if (light.isSpotLight) {
        // three's coneCos and penumbraCos (WebGLLights), the outer and inner cosines.
        const cosOuter = Math.cos(light.angle);
        const cosInner = Math.cos(light.angle * (1 - light.penumbra));
        const scale = 1 / Math.max(cosInner - cosOuter, 1e-4);
        const shines = target.sub(at).normalize().multiplyScalar(scale);
        cone.set(shines.x, shines.y, shines.z, -cosOuter * scale - 1);
      }
      color.set(light.color.r * light.intensity, light.color.g * light.intensity, light.color.b * light.intensity, range);
    }
    slots.push({ position, color, spot: cone });
  }
  return slots;
}

/** The light slots as uniforms, refreshed from the rendered scene once per render. */
function lightUniforms(THREE, TSL) {
  const { uniform } = TSL;
  let cache = null;
  const current = (frame) => {
    if (cache === null || cache.scene !== frame.scene || cache.renderId !== frame.renderId) {
      cache = { scene: frame.scene, renderId: frame.renderId, slots: lightSlots(THREE, frame.scene) };
    }
    return cache.slots;
  };
  return [0, 1, 2, 3].map((i) => ({
    position: uniform(new THREE.Vector4()).onRenderUpdate((frame) => current(frame)[i].position),
    color: uniform(new THREE.Vector4()).onRenderUpdate((frame) => current(frame)[i].color),
    spot: uniform(new THREE.Vector4()).onRenderUpdate((frame) => current(frame)[i].spot),
  }));
}
"#;

/// Hooks the scene-fed parameters' uniforms to three's hemisphere and ambient lights.
const FEED_FROM_SCENE: &str = r#"
/** The parameters marked `scene` (see `parameters`) follow three's hemisphere and ambient
 * lights (sceneFeeds), read once per render of a scene. */
function feedFromScene(THREE, byName) {
  let cache = null;
  for (const [key, p] of Object.entries(parameters)) {
    if (!p.scene || !byName[key]) continue;
    byName[key].onRenderUpdate((frame) => {
      if (!frame.scene) return undefined;
      if (cache === null || cache.scene !== frame.scene || cache.renderId !== frame.renderId) {
        cache = { scene: frame.scene, renderId: frame.renderId, feeds: sceneFeeds(THREE, frame.scene) };
      }
      const value = cache.feeds && cache.feeds[p.scene];
      if (value) setParameter({ parameters: byName }, key, value);
      return undefined;
    });
  }
}
"#;

const TEXTURES: &str = r#"
/** The texture nodes of `textureMaps` (a THREE.Texture per entry of `textures`, a CubeTexture
 * for a cube). A texture is used as three configured it (filters, mipmaps, flipY, a render
 * target's or PMREM's own state); only what the body relies on is set where it differs, on
 * textures three uploads from an image: the wrap mode, and the colour space (sRGB decoded by
 * the sampler, or data as is). */
function textureNodes(THREE, TSL, textureMaps) {
  const { texture, cubeTexture } = TSL;
  const wraps = { repeat: THREE.RepeatWrapping, clamp_to_edge: THREE.ClampToEdgeWrapping, mirror_repeat: THREE.MirroredRepeatWrapping };
  const nodes = {};
  for (const [key, t] of Object.entries(textures)) {
    const map = textureMaps[key];
    if (!map || !map.isTexture) throw new Error(`${name}: needs textures.${key}, a THREE.Texture (${t.source})`);
    const cube = t.dimension === "cube";
    if (cube !== Boolean(map.isCubeTexture)) throw new Error(`${name}: textures.${key} must be a ${cube ? "THREE.CubeTexture" : "2D THREE.Texture"}`);
    if (!map.isRenderTargetTexture && map.image) {
      const wrap = wraps[t.wrap];
      const colorSpace = t.colorSpace === "srgb" ? THREE.SRGBColorSpace : THREE.NoColorSpace;
      const linear = colorSpace === THREE.NoColorSpace && map.colorSpace === THREE.LinearSRGBColorSpace;
      if ((!cube && (map.wrapS !== wrap || map.wrapT !== wrap)) || (map.colorSpace !== colorSpace && !linear)) {
        if (!cube) map.wrapS = map.wrapT = wrap;
        if (!linear) map.colorSpace = colorSpace;
        map.needsUpdate = true;
      }
    }
    nodes[key] = cube ? cubeTexture(map) : texture(map);
  }
  return nodes;
}
"#;

const APPLY_SLOTS: &str = r#"
/** Gives three's lit node material (MeshStandardNodeMaterial, MeshPhongNodeMaterial, ...)
 * the slots of createSlots; `uvNode` becomes the UV every texture of that material reads. */
export function applySlots(material, slots, TSL) {
  for (const key of ["normalNode", "colorNode", "aoNode", "emissiveNode", "metalnessNode", "roughnessNode"]) {
    if (slots[key]) material[key] = slots[key];
  }
  if (slots.uvNode) material.contextNode = TSL.context({ getUV: () => slots.uvNode });
  material.needsUpdate = true;
  return material;
}
"#;

const SET_PARAMETER: &str = r#"
/** Sets parameter `key` (`node.param`, see `parameters`) of a material from createNodeMaterial
 * (or of the object createSlots returned), brought into its domain first as the body expects;
 * `value` is a number or an array. */
export function setParameter(target, key, value) {
  const p = parameters[key];
  if (!p) throw new Error(`${name}: no parameter ${key}; parameters: ${Object.keys(parameters).join(", ")}`);
  const nodes = target.isMaterial ? target.userData.shadeloom.parameters : target.parameters;
  let v = typeof value === "number" ? [value] : Array.from(value);
  if (v.length !== p.default.length) throw new Error(`${name}: ${key} takes ${p.default.length} numbers, got ${v.length}`);
  if (p.domain.unit_vector) {
    const len = Math.hypot(...v);
    v = len > 0 && isFinite(len) ? v.map((x) => x / len) : p.domain.unit_vector.fallback.slice();
  } else if (p.domain.range) {
    v = v.map((x) => (isNaN(x) ? p.domain.range.min : Math.min(Math.max(x, p.domain.range.min), p.domain.range.max)));
  }
  const node = nodes[key];
  if (node.array) node.array.forEach((e, i) => e.fromArray(v, 4 * i));
  else if (typeof node.value === "number") node.value = v[0];
  else if (typeof node.value === "boolean") node.value = v[0] !== 0;
  else node.value.fromArray(v);
}
"#;
