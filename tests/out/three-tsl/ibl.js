// shadeloom material `ibl` for three.js WebGPURenderer (the `three-tsl` host: TSL, both backends);
// generated, do not edit.
// Usage: import * as THREE from "three/webgpu"; import * as TSL from "three/tsl";
//   mesh.material = createNodeMaterial(THREE, TSL, { t0: texture, t1: texture });
//   or: applySlots(new THREE.MeshStandardNodeMaterial(), createSlots(THREE, TSL, { ... }), TSL);
// Conventions: three's own (uv() as three's materials read it, textures as three configured
// them, cube lookups through cubeTexture()); world-space lighting from lightSlots().
// Tangents: the geometry's `tangent` attribute, bitangent = w * cross(normal, tangent) as three's
// normalMap reads it; on a geometry without `tangent`, the screen-space derivative frame three's
// normal map uses then (made orthonormal: see worldTangent). Vertex-stage nodes run in TSL's
// vertex stage (varying()).

export const name = "ibl";
/** Textures by name: what to load, its kind and colour space, the wrap the body expects. */
export const textures = {
  "t0": {
    "colorSpace": "linear",
    "dimension": "cube",
    "mipmaps": true,
    "nodes": [
      "irradiance_map",
      "diffuse"
    ],
    "source": "@irradiance",
    "wrap": "clamp_to_edge"
  },
  "t1": {
    "colorSpace": "linear",
    "dimension": "cube",
    "mipmaps": true,
    "nodes": [
      "specular_map",
      "specular"
    ],
    "source": "@specular",
    "wrap": "clamp_to_edge"
  }
};
/** Parameters by the material's `node.param` name (setParameter brings values into the domain). */
export const parameters = {
  "base.value": {
    "default": [
      0.8999999761581421,
      0.6000000238418579,
      0.30000001192092896
    ],
    "domain": "any",
    "field": "n0_value",
    "type": "vec3"
  },
  "combine.diffuse_percent": {
    "default": [
      1.0
    ],
    "domain": {
      "range": {
        "max": 1.0,
        "min": 0.0
      }
    },
    "field": "n5_diffuse_percent",
    "type": "f32"
  },
  "combine.specular_percent": {
    "default": [
      0.3499999940395355
    ],
    "domain": {
      "range": {
        "max": 1.0,
        "min": 0.0
      }
    },
    "field": "n5_specular_percent",
    "type": "f32"
  },
  "diffuse.scale": {
    "default": [
      0.31830987334251404,
      0.31830987334251404,
      0.31830987334251404
    ],
    "domain": "any",
    "field": "n2_scale",
    "type": "vec3"
  },
  "specular.lod": {
    "default": [
      2.200000047683716
    ],
    "domain": "any",
    "field": "n4_lod",
    "type": "f32"
  },
  "specular.scale": {
    "default": [
      1.0,
      1.0,
      1.0
    ],
    "domain": "any",
    "field": "n4_scale",
    "type": "vec3"
  }
};
/** The outputs that are slots of three's lit node materials, and what each feeds. */
export const slots = {};

/** The material's body, translated from its validated naga module: one function per
 * WGSL function, building TSL nodes onto the stack of the Fn it is called in. */
function program(TSL) {
  const { dot, float, inverseSqrt, max, mix, normalize, reflect } = TSL;
  function shadeloom_color(surface, material, t0, t0_sampler, t1, t1_sampler) {
    const world_position = surface.world_position.toConst();
    const b_normal_raw = surface.world_normal.toConst();
    const b_normal = b_normal_raw.mul(inverseSqrt(max(dot(b_normal_raw, b_normal_raw), float(1e-30)))).toConst();
    const b_view_dir = normalize(surface.camera_position.xyz.sub(world_position)).toConst();
    const n0_value = material.n0_value.toConst();
    const _e18 = t0.sample(b_normal).toConst();
    const n2_color = _e18.xyz.mul(material.n2_scale).toConst();
    const n4_dir = reflect(b_view_dir.negate(), b_normal).toConst();
    const _e25 = t1.sample(n4_dir).level(material.n4_lod).toConst();
    const n4_color = _e25.xyz.mul(material.n4_scale).toConst();
    const n5_diffuse_mix = mix(n0_value, n2_color.mul(n0_value), material.n5_diffuse_percent).toConst();
    const n5_color = mix(n5_diffuse_mix, n4_color.add(n5_diffuse_mix), material.n5_specular_percent).toConst();
    return n5_color;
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
    camera_position: vec4(cameraPosition, 1),
  };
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
  const n0_value = uniform(new THREE.Vector3(0.9, 0.6, 0.3));
  block["n0_value"] = n0_value;
  byName["base.value"] = n0_value;
  const n2_scale = uniform(new THREE.Vector3(0.31830987, 0.31830987, 0.31830987));
  block["n2_scale"] = n2_scale;
  byName["diffuse.scale"] = n2_scale;
  const n4_scale = uniform(new THREE.Vector3(1.0, 1.0, 1.0));
  block["n4_scale"] = n4_scale;
  byName["specular.scale"] = n4_scale;
  const n4_lod = uniform(2.2);
  block["n4_lod"] = n4_lod;
  byName["specular.lod"] = n4_lod;
  const n5_diffuse_percent = uniform(1.0);
  block["n5_diffuse_percent"] = n5_diffuse_percent;
  byName["combine.diffuse_percent"] = n5_diffuse_percent;
  const n5_specular_percent = uniform(0.35);
  block["n5_specular_percent"] = n5_specular_percent;
  byName["combine.specular_percent"] = n5_specular_percent;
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
  const args = [surface, uniforms.block, maps["t0"], null, maps["t1"], null];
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
