// shadeloom material `hemisphere legacy-sin` for three.js WebGPURenderer (the `three-tsl` host: TSL, both backends);
// generated, do not edit.
// Usage: import * as THREE from "three/webgpu"; import * as TSL from "three/tsl";
//   mesh.material = createNodeMaterial(THREE, TSL, {  });
//   or: applySlots(new THREE.MeshStandardNodeMaterial(), createSlots(THREE, TSL, { ... }), TSL);
// Conventions: three's own (uv() as three's materials read it, textures as three configured
// them, cube lookups through cubeTexture()); world-space lighting from lightSlots().
// Tangents: the geometry's `tangent` attribute, bitangent = w * cross(normal, tangent) as three's
// normalMap reads it; on a geometry without `tangent`, the screen-space derivative frame three's
// normal map uses then (made orthonormal: see worldTangent). Vertex-stage nodes run in TSL's
// vertex stage (varying()).
// Hemisphere and ambient lights: the parameters marked `scene` in `parameters` (the hemisphere
// node's sky_color, ground_color, sky_direction) follow, at each draw, the scene's first
// HemisphereLight plus every AmbientLight: three's irradiance / pi (three's Lambert reflects
// irradiance * albedo / pi, the node's surface albedo * colour); the sky's direction is the
// light's world position, normalized. A scene with neither keeps the values set.

export const name = "hemisphere legacy-sin";
/** Textures by name: what to load, its kind and colour space, the wrap the body expects. */
export const textures = {};
/** Parameters by the material's `node.param` name (setParameter brings values into the domain). */
export const parameters = {
  "albedo.value": {
    "default": [
      0.800000011920929,
      0.800000011920929,
      0.800000011920929
    ],
    "domain": "any",
    "field": "n0_value",
    "type": "vec3"
  },
  "sky.ground_color": {
    "default": [
      0.25,
      0.20000000298023224,
      0.15000000596046448
    ],
    "domain": "any",
    "field": "n1_ground_color",
    "scene": "hemisphere_ground",
    "type": "vec3"
  },
  "sky.sky_color": {
    "default": [
      0.6000000238418579,
      0.7200000286102295,
      0.949999988079071
    ],
    "domain": "any",
    "field": "n1_sky_color",
    "scene": "hemisphere_sky",
    "type": "vec3"
  },
  "sky.sky_direction": {
    "default": [
      0.0,
      1.0,
      0.0
    ],
    "domain": {
      "unit_vector": {
        "fallback": [
          0.0,
          1.0,
          0.0
        ]
      }
    },
    "field": "n1_sky_direction",
    "scene": "hemisphere_up",
    "type": "vec3"
  }
};
/** The outputs that are slots of three's lit node materials, and what each feeds. */
export const slots = {};

/** The material's body, translated from its validated naga module: one function per
 * WGSL function, building TSL nodes onto the stack of the Fn it is called in. */
function program(TSL) {
  const { dot, float, inverseSqrt, max, mix, select, sqrt } = TSL;
  function shadeloom_color(surface, material) {
    const b_normal_raw = surface.world_normal.toConst();
    const b_normal = b_normal_raw.mul(inverseSqrt(max(dot(b_normal_raw, b_normal_raw), float(1e-30)))).toConst();
    const n0_value = material.n0_value.toConst();
    const n1_cos = dot(b_normal, material.n1_sky_direction).toConst();
    const n1_sin = sqrt(max(float(1.0).sub(n1_cos.mul(n1_cos)), float(0.0))).toConst();
    const n1_sky_weight = select(n1_cos.greaterThanEqual(float(0.0)), float(1.0).sub(float(0.5).mul(n1_sin)), float(0.5).mul(n1_sin)).toConst();
    const n1_color = mix(material.n1_ground_color, material.n1_sky_color, n1_sky_weight).toConst();
    const n2_out = n0_value.mul(n1_color).toConst();
    return n2_out;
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
    world_normal: varying(modelNormalMatrix.mul(normalLocal).normalize()),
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
  const n0_value = uniform(new THREE.Vector3(0.8, 0.8, 0.8));
  block["n0_value"] = n0_value;
  byName["albedo.value"] = n0_value;
  const n1_sky_color = uniform(new THREE.Vector3(0.6, 0.72, 0.95));
  block["n1_sky_color"] = n1_sky_color;
  byName["sky.sky_color"] = n1_sky_color;
  const n1_ground_color = uniform(new THREE.Vector3(0.25, 0.2, 0.15));
  block["n1_ground_color"] = n1_ground_color;
  byName["sky.ground_color"] = n1_ground_color;
  const n1_sky_direction = uniform(new THREE.Vector3(0.0, 1.0, 0.0));
  block["n1_sky_direction"] = n1_sky_direction;
  byName["sky.sky_direction"] = n1_sky_direction;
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
  feedFromScene(THREE, uniforms.byName);
  const surface = surfaceNodes(THREE, TSL);
  const body = program(TSL);
  const args = [surface, uniforms.block];
  return { output: (key) => body[key](...args), parameters: uniforms.byName };
}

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
