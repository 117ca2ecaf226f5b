//! The three host's JavaScript: the `textures` and `parameters` exports, `createMaterial` and
//! `setParameter`, and the literals (numbers, strings, GLSL as template literals) they are
//! written with. The GLSL itself comes from [`super`].

use crate::compiled::CompiledMaterial;
use crate::reflect::MATERIAL_VAR;
use crate::signature::{ColorSpace, TextureDimension};
use crate::types::{ParamType, ValueType};
use std::fmt::Write as _;

/// The `textures` export.
pub(super) fn textures_json(material: &CompiledMaterial) -> String {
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

/// The `parameters` export.
pub(super) fn parameters_json(material: &CompiledMaterial) -> String {
    let mut map = serde_json::Map::new();
    for u in &material.reflection.uniforms {
        map.insert(
            u.name.clone(),
            serde_json::json!({
                "field": u.wgsl_name,
                "type": match u.ty {
                    ParamType::Value(v) => v.name().to_string(),
                    ParamType::Vec4Array(n) => format!("vec4[{n}]"),
                },
                "default": u.domain.apply(&u.default.0),
                "domain": u.domain,
            }),
        );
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

pub(super) fn create_material(material: &CompiledMaterial, lights: bool) -> String {
    let r = &material.reflection;
    let mut fields = String::new();
    for u in &r.uniforms {
        let _ = writeln!(
            fields,
            "    {}: {},",
            u.wgsl_name,
            js_value(u.ty, &u.domain.apply(&u.default.0))
        );
    }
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
    format!(
        "\n/** A THREE.ShaderMaterial of this material; `maps` holds a THREE.Texture (a\n \
         * THREE.CubeTexture for a cube binding) per entry of `textures`, whose sampler state it\n \
         * sets: wrap, trilinear filtering, mipmaps, colour space, flipY = false. */\n\
         export function createMaterial(THREE, maps = {{}}) {{\n\
         \x20 const uniforms = {uniforms};\n\
         {material_uniform}\
         \x20 const wrap = {{ repeat: THREE.RepeatWrapping, clamp_to_edge: THREE.ClampToEdgeWrapping, mirror_repeat: THREE.MirroredRepeatWrapping }};\n\
         \x20 for (const [uniform, t] of Object.entries(textures)) {{\n\
         \x20   const texture = maps[uniform];\n\
         \x20   if (!texture || !texture.isTexture) throw new Error(`${{name}}: createMaterial needs textures.${{uniform}}, a THREE.Texture (${{t.source}})`);\n\
         \x20   if ((t.dimension === \"cube\") !== Boolean(texture.isCubeTexture)) throw new Error(`${{name}}: textures.${{uniform}} must be a ${{t.dimension === \"cube\" ? \"THREE.CubeTexture\" : \"2D THREE.Texture\"}}`);\n\
         \x20   texture.wrapS = texture.wrapT = wrap[t.wrap];\n\
         \x20   texture.magFilter = THREE.LinearFilter;\n\
         \x20   texture.minFilter = THREE.LinearMipmapLinearFilter;\n\
         \x20   if (t.mipmaps && texture.mipmaps.length === 0) texture.generateMipmaps = true;\n\
         \x20   texture.colorSpace = t.colorSpace === \"srgb\" ? THREE.SRGBColorSpace : THREE.NoColorSpace;\n\
         \x20   texture.flipY = false;\n\
         \x20   if (texture.image) texture.needsUpdate = true;\n\
         \x20   uniforms[uniform] = {{ value: texture }};\n\
         \x20 }}\n\
         \x20 return new THREE.ShaderMaterial({{\n\
         \x20   name, glslVersion: THREE.GLSL3, vertexShader, fragmentShader, uniforms,\n\
         \x20   lights: {lights}, side: THREE.FrontSide,\n\
         \x20 }});\n\
         }}\n"
    )
}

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
