// shadeloom material `mirror equirect` for three.js WebGPURenderer (the `three-tsl` host: TSL, both backends);
// generated, do not edit.
// Usage: import * as THREE from "three/webgpu"; import * as TSL from "three/tsl";
//   mesh.material = createNodeMaterial(THREE, TSL, { t0: texture });
//   or: applySlots(new THREE.MeshStandardNodeMaterial(), createSlots(THREE, TSL, { ... }), TSL);
// Conventions: three's own (uv() as three's materials read it, textures as three configured
// them, cube lookups through cubeTexture()); world-space lighting from lightSlots().
// Tangents: the geometry's `tangent` attribute, bitangent = w * cross(normal, tangent) as three's
// normalMap reads it; on a geometry without `tangent`, the screen-space derivative frame three's
// normal map uses then (made orthonormal: see worldTangent). Vertex-stage nodes run in TSL's
// vertex stage (varying()).

export const name = "mirror equirect";
/** Textures by name: what to load, its kind and colour space, the wrap the body expects. */
export const textures = {
  "t0": {
    "colorSpace": "linear",
    "dimension": "2d",
    "mipmaps": true,
    "nodes": [
      "environment",
      "mirror"
    ],
    "source": "@environment",
    "wrap": "repeat"
  }
};
/** Parameters by the material's `node.param` name (setParameter brings values into the domain). */
export const parameters = {
  "mirror.scale": {
    "default": [
      1.0,
      1.0,
      1.0
    ],
    "domain": "any",
    "field": "n1_scale",
    "type": "vec3"
  }
};
/** The outputs that are slots of three's lit node materials, and what each feeds. */
export const slots = {};

/** The material's body, translated from its validated naga module: one function per
 * WGSL function, building TSL nodes onto the stack of the Fn it is called in. */
function program(TSL) {
  const { abs, asin, atan, clamp, dFdx, dFdy, dot, float, fract, int, inverseSqrt, max, normalize, reflect, select, sin, textureSize, vec2 } = TSL;
  function shadeloom_color(surface, material, t0, t0_sampler) {
    const world_position = surface.world_position.toConst();
    const b_normal_raw = surface.world_normal.toConst();
    const b_normal = b_normal_raw.mul(inverseSqrt(max(dot(b_normal_raw, b_normal_raw), float(1e-30)))).toConst();
    const b_view_dir = normalize(surface.camera_position.xyz.sub(world_position)).toConst();
    const n1_dir = reflect(b_view_dir.negate(), b_normal).toConst();
    const n1_uv_x = n1_dir.x.add(select(n1_dir.x.lessThan(float(0.0)), float(-1e-30), float(1e-30))).toConst();
    const n1_uv_h = float(0.5).div(float(textureSize(t0, int(0)).y)).toConst();
    const n1_uv = vec2(float(0.5).add(atan(n1_dir.z, n1_uv_x).mul(float(0.15915494))), clamp(float(0.5).sub(asin(clamp(n1_dir.y, float(-1.0), float(1.0))).mul(float(0.31830987))), n1_uv_h, float(1.0).sub(n1_uv_h))).toConst();
    const n1_texel_u2 = fract(n1_uv.x.add(float(0.5))).toConst();
    const n1_texel_dx = dFdx(n1_uv).toConst();
    const n1_texel_dy = dFdy(n1_uv).toConst();
    const n1_texel_dx2 = dFdx(n1_texel_u2).toConst();
    const n1_texel_dy2 = dFdy(n1_texel_u2).toConst();
    const n1_texel_c = sin(float(3.1415927).mul(n1_uv.y)).toConst();
    const n1_texel_gx = vec2(select(abs(n1_texel_dx2).lessThan(abs(n1_texel_dx.x)), n1_texel_dx2, n1_texel_dx.x).mul(n1_texel_c), n1_texel_dx.y).toConst();
    const n1_texel_gy = vec2(select(abs(n1_texel_dy2).lessThan(abs(n1_texel_dy.x)), n1_texel_dy2, n1_texel_dy.x).mul(n1_texel_c), n1_texel_dy.y).toConst();
    const n1_texel = t0.sample(n1_uv).grad(n1_texel_gx, n1_texel_gy).toConst();
    const n1_color = n1_texel.xyz.mul(material.n1_scale).toConst();
    return n1_color;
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
  const n1_scale = uniform(new THREE.Vector3(1.0, 1.0, 1.0));
  block["n1_scale"] = n1_scale;
  byName["mirror.scale"] = n1_scale;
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
  const args = [surface, uniforms.block, maps["t0"], null];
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
