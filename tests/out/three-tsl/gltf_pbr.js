// shadeloom material `gltf pbr` for three.js WebGPURenderer (the `three-tsl` host: TSL, both backends);
// generated, do not edit.
// Usage: import * as THREE from "three/webgpu"; import * as TSL from "three/tsl";
//   mesh.material = createNodeMaterial(THREE, TSL, { t0: texture, t1: texture, t2: texture, t3: texture, t4: texture, t5: texture, t6: texture, t7: texture });
//   or: applySlots(new THREE.MeshStandardNodeMaterial(), createSlots(THREE, TSL, { ... }), TSL);
// Conventions: three's own (uv() as three's materials read it, textures as three configured
// them, cube lookups through cubeTexture()); world-space lighting from lightSlots().
// Tangents: the geometry's `tangent` attribute, bitangent = w * cross(normal, tangent) as three's
// normalMap reads it; on a geometry without `tangent`, the screen-space derivative frame three's
// normal map uses then (made orthonormal: see worldTangent). Vertex-stage nodes run in TSL's
// vertex stage (varying()).

export const name = "gltf pbr";
/** Textures by name: what to load, its kind and colour space, the wrap the body expects. */
export const textures = {
  "t0": {
    "colorSpace": "linear",
    "dimension": "2d",
    "mipmaps": true,
    "nodes": [
      "normal_map",
      "mesh_normal"
    ],
    "source": "@mesh.normal",
    "wrap": "repeat"
  },
  "t1": {
    "colorSpace": "srgb",
    "dimension": "2d",
    "mipmaps": true,
    "nodes": [
      "base_color_map",
      "base_texel"
    ],
    "source": "@mesh.base_color",
    "wrap": "repeat"
  },
  "t2": {
    "colorSpace": "linear",
    "dimension": "2d",
    "mipmaps": true,
    "nodes": [
      "metallic_roughness_map",
      "mr_texel"
    ],
    "source": "@mesh.metallic_roughness",
    "wrap": "repeat"
  },
  "t3": {
    "colorSpace": "linear",
    "dimension": "2d",
    "mipmaps": true,
    "nodes": [
      "occlusion_map",
      "ao_texel"
    ],
    "source": "@mesh.occlusion",
    "wrap": "repeat"
  },
  "t4": {
    "colorSpace": "srgb",
    "dimension": "2d",
    "mipmaps": true,
    "nodes": [
      "emissive_map",
      "emissive_texel"
    ],
    "source": "@mesh.emissive",
    "wrap": "repeat"
  },
  "t5": {
    "colorSpace": "linear",
    "dimension": "cube",
    "mipmaps": true,
    "nodes": [
      "specular_map",
      "lit"
    ],
    "source": "@specular_ggx",
    "wrap": "clamp_to_edge"
  },
  "t6": {
    "colorSpace": "linear",
    "dimension": "cube",
    "mipmaps": true,
    "nodes": [
      "irradiance_map",
      "lit"
    ],
    "source": "@irradiance",
    "wrap": "clamp_to_edge"
  },
  "t7": {
    "colorSpace": "linear",
    "dimension": "2d",
    "mipmaps": false,
    "nodes": [
      "dfg_map",
      "lit"
    ],
    "source": "@dfg",
    "wrap": "repeat"
  }
};
/** Parameters by the material's `node.param` name (setParameter brings values into the domain). */
export const parameters = {
  "lit.max_lod": {
    "default": [
      5.0
    ],
    "domain": "any",
    "field": "n32_max_lod",
    "type": "f32"
  },
  "lit.ranges": {
    "default": [
      0.0,
      0.0,
      0.0,
      0.0
    ],
    "domain": "any",
    "field": "n32_ranges",
    "type": "vec4"
  },
  "mesh_base_color_factor.value": {
    "default": [
      1.0,
      1.0,
      1.0
    ],
    "domain": "any",
    "field": "n11_value",
    "type": "vec3"
  },
  "mesh_base_color_uv_row0.value": {
    "default": [
      1.0,
      0.0,
      0.0
    ],
    "domain": "any",
    "field": "n1_value",
    "type": "vec3"
  },
  "mesh_base_color_uv_row1.value": {
    "default": [
      0.0,
      1.0,
      0.0
    ],
    "domain": "any",
    "field": "n5_value",
    "type": "vec3"
  },
  "mesh_emissive_factor.value": {
    "default": [
      0.0,
      0.0,
      0.0
    ],
    "domain": "any",
    "field": "n27_value",
    "type": "vec3"
  },
  "mesh_metallic_factor.value": {
    "default": [
      1.0
    ],
    "domain": "any",
    "field": "n16_value",
    "type": "f32"
  },
  "mesh_normal.strength": {
    "default": [
      1.0
    ],
    "domain": "any",
    "field": "n8_strength",
    "type": "f32"
  },
  "mesh_occlusion_strength.value": {
    "default": [
      1.0
    ],
    "domain": "any",
    "field": "n22_value",
    "type": "f32"
  },
  "mesh_roughness_factor.value": {
    "default": [
      1.0
    ],
    "domain": "any",
    "field": "n18_value",
    "type": "f32"
  }
};
/** The outputs that are slots of three's lit node materials, and what each feeds. */
export const slots = {};

/** The material's body, translated from its validated naga module: one function per
 * WGSL function, building TSL nodes onto the stack of the Fn it is called in. */
function program(TSL) {
  const { cross, dot, float, int, inverseSqrt, max, mix, normalize, reflect, saturate, select, sqrt, textureSize, vec2, vec3, vec4 } = TSL;
  function shadeloom_color(surface, material, t0, t0_sampler, t1, t1_sampler, t2, t2_sampler, t3, t3_sampler, t4, t4_sampler, t5, t5_sampler, t6, t6_sampler, t7, t7_sampler) {
    const b_position = surface.world_position.toConst();
    const b_normal_raw = surface.world_normal.toConst();
    const b_normal = b_normal_raw.mul(inverseSqrt(max(dot(b_normal_raw, b_normal_raw), float(1e-30)))).toConst();
    const b_tangent_xyz_raw = surface.world_tangent.xyz.toConst();
    const b_tangent_xyz = b_tangent_xyz_raw.mul(inverseSqrt(max(dot(b_tangent_xyz_raw, b_tangent_xyz_raw), float(1e-30)))).toConst();
    const b_tangent = vec4(b_tangent_xyz, select(surface.world_tangent.w.greaterThanEqual(float(0.0)), float(1.0), float(-1.0))).toConst();
    const b_uv0 = surface.uv.toConst();
    const b_view_dir = normalize(surface.camera_position.xyz.sub(b_position)).toConst();
    const b_light_color0 = surface.lights[0].color.xyz.toConst();
    const b_light_position0 = surface.lights[0].position.toConst();
    const b_light_range0 = surface.lights[0].color.w.toConst();
    const b_light_spot0 = surface.lights[0].spot.toConst();
    const n1_value = material.n1_value.toConst();
    const n2_x = b_uv0.x.toConst();
    const n2_y = b_uv0.y.toConst();
    const n3_out = vec3(n2_x, n2_y, float(1.0)).toConst();
    const n4_out = dot(n1_value, n3_out).toConst();
    const n5_value = material.n5_value.toConst();
    const n6_out = dot(n5_value, n3_out).toConst();
    const n7_out = vec2(n4_out, n6_out).toConst();
    const _e68 = t0.sample(n7_out).toConst();
    const n8_d = _e68.xyz.mul(float(2.0)).sub(vec3(float(1.0), float(1.0), float(1.0))).toConst();
    const n8_s = material.n8_strength.toConst();
    const n8_m = n8_d.mul(vec3(n8_s, n8_s, float(1.0))).toConst();
    const n8_m2 = dot(n8_m, n8_m).toConst();
    const n8_tangent_normal = select(dot(n8_d, n8_d).greaterThanEqual(float(0.0001)).and(n8_m2.greaterThan(float(1e-12))), normalize(n8_m), vec3(float(0.0), float(0.0), float(1.0))).toConst();
    const n8_frame_b = b_tangent.w.mul(cross(b_normal, b_tangent.xyz)).toConst();
    const n8_frame_p = b_tangent.xyz.mul(n8_tangent_normal.x).add(n8_frame_b.mul(n8_tangent_normal.y)).add(b_normal.mul(n8_tangent_normal.z)).toConst();
    const n8_frame_p2 = dot(n8_frame_p, n8_frame_p).toConst();
    const n8_normal = select(n8_frame_p2.greaterThan(float(1e-12)), normalize(n8_frame_p), b_normal).toConst();
    const n10_rgba = t1.sample(n7_out).toConst();
    const n10_rgb = n10_rgba.xyz.toConst();
    const n11_value = material.n11_value.toConst();
    const n12_out = n10_rgb.mul(n11_value).toConst();
    const n14_rgba = t2.sample(n7_out).toConst();
    const n15_y = n14_rgba.y.toConst();
    const n15_z = n14_rgba.z.toConst();
    const n16_value = material.n16_value.toConst();
    const n17_out = n15_z.mul(n16_value).toConst();
    const n18_value = material.n18_value.toConst();
    const n19_out = n15_y.mul(n18_value).toConst();
    const n21_rgba = t3.sample(n7_out).toConst();
    const n21_r = n21_rgba.x.toConst();
    const n22_value = material.n22_value.toConst();
    const n23_out = float(1.0).sub(n22_value).toConst();
    const n24_out = mix(n21_r, float(1.0), n23_out).toConst();
    const n26_rgba = t4.sample(n7_out).toConst();
    const n26_rgb = n26_rgba.xyz.toConst();
    const n27_value = material.n27_value.toConst();
    const n28_out = n26_rgb.mul(n27_value).toConst();
    const n32_base = saturate(n12_out).toConst();
    const n32_metallic = saturate(n17_out).toConst();
    const n32_roughness = saturate(n19_out).toConst();
    const n32_nov = max(dot(n8_normal, b_view_dir), float(0.0001)).toConst();
    const n32_c_diff = n32_base.mul(float(1.0).sub(n32_metallic)).toConst();
    const n32_f0 = mix(vec3(float(0.04), float(0.04), float(0.04)), n32_base, n32_metallic).toConst();
    const n32_r_lights = max(n32_roughness, float(0.045)).toConst();
    const n32_alpha = n32_r_lights.mul(n32_r_lights).toConst();
    const n32_a2 = n32_alpha.mul(n32_alpha).toConst();
    const n32_one_minus_a2 = float(1.0).sub(n32_a2).toConst();
    const n32_vis_v = sqrt(n32_nov.mul(n32_nov).mul(n32_one_minus_a2).add(n32_a2)).toConst();
    const n32_to0 = b_light_position0.xyz.sub(b_position.mul(b_light_position0.w)).toConst();
    const n32_d2_0 = dot(n32_to0, n32_to0).toConst();
    const n32_l0 = n32_to0.mul(inverseSqrt(max(n32_d2_0, float(1e-30)))).toConst();
    const n32_range0 = select(b_light_range0.greaterThan(float(0.0)), b_light_range0, material.n32_ranges.x).toConst();
    const n32_q0 = n32_d2_0.div(max(n32_range0.mul(n32_range0), float(1e-30))).toConst();
    const n32_window0 = saturate(float(1.0).sub(n32_q0.mul(n32_q0))).toConst();
    const n32_falloff0 = select(b_light_position0.w.greaterThan(float(0.0)), select(n32_range0.greaterThan(float(0.0)), n32_window0.mul(n32_window0), float(1.0)).div(max(n32_d2_0, float(0.0001))), float(1.0)).toConst();
    const n32_cone0 = saturate(dot(n32_l0.negate(), b_light_spot0.xyz).add(b_light_spot0.w).add(float(1.0))).toConst();
    const n32_attenuation0 = n32_falloff0.mul(n32_cone0.mul(n32_cone0)).toConst();
    const n32_h0_raw = n32_l0.add(b_view_dir).toConst();
    const n32_h0 = n32_h0_raw.mul(inverseSqrt(max(dot(n32_h0_raw, n32_h0_raw), float(1e-30)))).toConst();
    const n32_nol0 = max(dot(n8_normal, n32_l0), float(0.0)).toConst();
    const n32_noh0 = saturate(dot(n8_normal, n32_h0)).toConst();
    const n32_dd0 = n32_noh0.mul(n32_noh0).mul(n32_a2.sub(float(1.0))).add(float(1.0)).toConst();
    const n32_spec0 = n32_a2.div(float(3.1415927).mul(n32_dd0).mul(n32_dd0)).mul(float(0.5).div(max(n32_nol0.mul(n32_vis_v).add(n32_nov.mul(sqrt(n32_nol0.mul(n32_nol0).mul(n32_one_minus_a2).add(n32_a2)))), float(1e-30)))).toConst();
    const n32_fc0 = float(1.0).sub(saturate(dot(b_view_dir, n32_h0))).toConst();
    const n32_fc5_0 = n32_fc0.mul(n32_fc0).mul(n32_fc0.mul(n32_fc0)).mul(n32_fc0).toConst();
    const n32_fresnel0 = n32_f0.add(vec3(float(1.0), float(1.0), float(1.0)).sub(n32_f0).mul(n32_fc5_0)).toConst();
    const n32_direct = vec3(float(1.0), float(1.0), float(1.0)).sub(n32_fresnel0).mul(n32_c_diff).mul(float(0.31830987)).add(n32_fresnel0.mul(n32_spec0)).mul(b_light_color0).mul(n32_attenuation0.mul(n32_nol0)).toConst();
    const _e264 = t6.sample(n8_normal).toConst();
    const n32_irradiance = _e264.xyz.toConst();
    const n32_reflected = reflect(b_view_dir.negate(), n8_normal).toConst();
    const n32_lod = n32_roughness.mul(material.n32_max_lod).toConst();
    const _e270 = t5.sample(n32_reflected).level(n32_lod).toConst();
    const n32_prefiltered = _e270.xyz.toConst();
    const n32_dfg_size = float(textureSize(t7, int(0)).x).toConst();
    const _e286 = t7.sample(vec2(n32_nov, n32_roughness).mul(n32_dfg_size.sub(float(1.0))).add(vec2(float(0.5))).div(vec2(n32_dfg_size))).level(float(0.0)).toConst();
    const n32_dfg = max(_e286.xy, vec2(float(0.0), float(0.0))).toConst();
    const n32_indirect = n32_c_diff.mul(n32_irradiance).mul(float(0.31830987)).add(n32_prefiltered.mul(n32_f0.mul(n32_dfg.x).add(vec3(n32_dfg.y)))).mul(saturate(n24_out)).toConst();
    const n32_color = n32_direct.add(n32_indirect).add(n28_out).toConst();
    return n32_color;
  }
  return {
    "color": (...args) => {
      return shadeloom_color(...args);
    },
  };
}

/** The surface record the body reads, from three's built-ins. */
function surfaceNodes(THREE, TSL) {
  const { attribute, cameraPosition, cameraViewMatrix, modelNormalMatrix, normalLocal, positionWorld, uv, varying, vec4 } = TSL;
  return {
    world_position: positionWorld,
    world_normal: varying(modelNormalMatrix.mul(normalLocal).normalize()),
    world_tangent: worldTangent(TSL),
    uv: uv(),
    camera_position: vec4(cameraPosition, 1),
    lights: lightUniforms(THREE, TSL),
  };
}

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

/** The material block as uniform() nodes: by field (what the body reads) and by `node.param`. */
function materialUniforms(THREE, TSL) {
  const { uniform, uniformArray } = TSL;
  const block = {};
  const byName = {};
  const n1_value = uniform(new THREE.Vector3(1.0, 0.0, 0.0));
  block["n1_value"] = n1_value;
  byName["mesh_base_color_uv_row0.value"] = n1_value;
  const n5_value = uniform(new THREE.Vector3(0.0, 1.0, 0.0));
  block["n5_value"] = n5_value;
  byName["mesh_base_color_uv_row1.value"] = n5_value;
  const n8_strength = uniform(1.0);
  block["n8_strength"] = n8_strength;
  byName["mesh_normal.strength"] = n8_strength;
  const n11_value = uniform(new THREE.Vector3(1.0, 1.0, 1.0));
  block["n11_value"] = n11_value;
  byName["mesh_base_color_factor.value"] = n11_value;
  const n16_value = uniform(1.0);
  block["n16_value"] = n16_value;
  byName["mesh_metallic_factor.value"] = n16_value;
  const n18_value = uniform(1.0);
  block["n18_value"] = n18_value;
  byName["mesh_roughness_factor.value"] = n18_value;
  const n22_value = uniform(1.0);
  block["n22_value"] = n22_value;
  byName["mesh_occlusion_strength.value"] = n22_value;
  const n27_value = uniform(new THREE.Vector3(0.0, 0.0, 0.0));
  block["n27_value"] = n27_value;
  byName["mesh_emissive_factor.value"] = n27_value;
  const n32_ranges = uniform(new THREE.Vector4(0.0, 0.0, 0.0, 0.0));
  block["n32_ranges"] = n32_ranges;
  byName["lit.ranges"] = n32_ranges;
  const n32_max_lod = uniform(5.0);
  block["n32_max_lod"] = n32_max_lod;
  byName["lit.max_lod"] = n32_max_lod;
  return { block, byName };
}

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

/** The body's outputs as TSL nodes, over one surface record, one set of uniforms and textures. */
function build(THREE, TSL, textureMaps) {
  const maps = textureNodes(THREE, TSL, textureMaps);
  const uniforms = materialUniforms(THREE, TSL);
  const surface = surfaceNodes(THREE, TSL);
  const body = program(TSL);
  const args = [surface, uniforms.block, maps["t0"], null, maps["t1"], null, maps["t2"], null, maps["t3"], null, maps["t4"], null, maps["t5"], null, maps["t6"], null, maps["t7"], null];
  return { output: (key) => body[key](...args), parameters: uniforms.byName };
}

/** The outputs that feed three's lit node materials, as the nodes they take: none (this material brings its own lighting: createNodeMaterial). */
export function createSlots(THREE, TSL, textureMaps = {}) {
  const { Fn, vec4, transformDirection, cameraViewMatrix } = TSL;
  const b = build(THREE, TSL, textureMaps);
  const slots = { parameters: b.parameters };
  return slots;
}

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

/** The whole material: a MeshBasicNodeMaterial whose colorNode is the material's colour (its own lighting). */
export function createNodeMaterial(THREE, TSL, textureMaps = {}) {
  const { Fn, vec4 } = TSL;
  const b = build(THREE, TSL, textureMaps);
  const material = new THREE.MeshBasicNodeMaterial({ name });
  material.colorNode = Fn(() => vec4(b.output("color"), 1))();
  material.userData.shadeloom = { parameters: b.parameters };
  return material;
}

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
