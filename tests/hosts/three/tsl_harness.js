// three.js harness for the `three-tsl` host, as a three.js user writes it for WebGPURenderer:
// a BufferGeometry with three's attribute names (or three's SphereGeometry), three's
// PerspectiveCamera, DirectionalLight and PointLight, a Mesh whose material is the generated
// module's createNodeMaterial(THREE, TSL, textures) (or three's own MeshStandardNodeMaterial
// with the module's slots), rendered by WebGPURenderer on the backend the case names into a
// RenderTarget and read back with readRenderTargetPixelsAsync. It reads nothing of the
// reflection: every name it uses is three's or the module's.
// Input: CASES, a list of { size, backend: "webgl" | "webgpu", module (the generated module's
// URL, or null), scene: "quad" | "plain_sphere" | "normal_oracle" | "normal_slot" |
// "slots_only" | "phong_oracle" | "phong" | "shadow_oracle" | "shadow_slots" | "gltf_oracle" |
// "gltf_slot" (the shadow and glTF scenes build their own meshes: see addShadowScene and
// addGltfScene, the glTF ones from CASE.gltf), geometry (for the sphere scenes: "sphere",
// SphereGeometry with computeTangents(), the default; "sphere_no_tangents", the same without
// a tangent attribute; "plane_no_tangents", a square PlaneGeometry without one), mesh, model,
// camera, lights, textures (as the three harness; the normal cases' map is their only
// texture), control }. The phong scenes are lit by PHONG_LIGHTS, not `lights`: three's own
// MeshPhongNodeMaterial ("phong_oracle") against the module's material ("phong").
// `control` breaks one thing on purpose (the test expects the picture to differ):
// "flip_y" (textures uploaded with flipY), "tangent_sign" (the tangents' w negated),
// "rows_bottom_first" (the read-back not turned upright), "missing_decay" (the phong scenes'
// point light with decay 0, which the module does not follow), "no_shadows" (the shadow
// scenes' plane receives no shadow).
// Output: <pre id="out"> holds a JSON list, per case its pixels (top row first, hex RGBA8) or
// "ERROR: ...".

import { addLights } from "./harness.js";

const ATTRIBUTES = {
  Position: ["position", 3],
  Normal: ["normal", 3],
  Tangent: ["tangent", 4],
  Uv0: ["uv", 2],
  Uv1: ["uv1", 2],
  Color: ["color", 4],
  Occlusion: ["occlusion", 1],
};

function decode(b64, float) {
  const raw = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
  return float ? new Float32Array(raw.buffer) : raw;
}

// three's cube lookups (cubeTexture(), envMap) negate x for a CubeTexture: the faces that give
// the wgpu render's lookup are +X and -X swapped, each face mirrored left to right.
function threeCubeFaces(faces, width) {
  const mirror = (data, w) => {
    const out = new data.constructor(data.length);
    const h = data.length / (4 * w);
    for (let y = 0; y < h; y++) {
      for (let x = 0; x < w; x++) {
        for (let c = 0; c < 4; c++) out[(y * w + x) * 4 + c] = data[(y * w + (w - 1 - x)) * 4 + c];
      }
    }
    return out;
  };
  const swapped = [faces[1], faces[0], faces[2], faces[3], faces[4], faces[5]];
  return swapped.map((levels) => levels.map((data, level) => mirror(data, Math.max(width >> level, 1))));
}

// A texture from the page's texels as a three.js user makes one from data: DataTexture (or a
// CubeTexture of DataTextures), mip levels supplied; 32-bit floats as half floats (filterable on
// every WebGPU adapter). Sampler state and colour space are left to the module.
function texture(THREE, t) {
  const float = t.format === "rgba32f" || t.format === "rgba16f";
  const type = float ? THREE.HalfFloatType : THREE.UnsignedByteType;
  const texels = (b64) => {
    const d = decode(b64, float);
    return float ? Uint16Array.from(d, (x) => THREE.DataUtils.toHalfFloat(x)) : d;
  };
  const image = (data, i) => ({ data, width: Math.max(t.width >> i, 1), height: Math.max(t.height >> i, 1) });
  let tex;
  if (t.dimension === "cube") {
    const faces = threeCubeFaces(t.images.map((levels) => levels.map(texels)), t.width);
    const face = (data, i) => {
      // r187's WebGL 2 backend uploads a cube's mip level from the face's `image.data` alone,
      // sized by that array's own width and height (without them: a size of 0, nothing).
      data.width = Math.max(t.width >> i, 1);
      data.height = Math.max(t.height >> i, 1);
      const d = new THREE.DataTexture(data, data.width, data.height, THREE.RGBAFormat, type);
      d.needsUpdate = true;
      return d;
    };
    tex = new THREE.CubeTexture(faces.map((levels) => face(levels[0], 0)));
    // WebGPURenderer reads a cube's level j + 1 from mipmaps[j].images (WebGLRenderer: .image).
    tex.mipmaps = faces[0].slice(1).map((_, j) => ({ images: faces.map((levels) => face(levels[j + 1], j + 1)) }));
  } else {
    const levels = t.images[0].map((b64, i) => image(texels(b64), i));
    tex = new THREE.DataTexture(levels[0].data, t.width, t.height, THREE.RGBAFormat, type);
    tex.mipmaps = levels.length > 1 ? levels : [];
  }
  tex.format = THREE.RGBAFormat;
  tex.type = type;
  tex.generateMipmaps = false;
  tex.minFilter = tex.mipmaps.length > 1 ? THREE.LinearMipmapLinearFilter : THREE.LinearFilter;
  tex.magFilter = THREE.LinearFilter;
  tex.needsUpdate = true;
  return tex;
}

function quadGeometry(THREE, CASE) {
  const geometry = new THREE.BufferGeometry();
  for (const [attribute, [name, itemSize]] of Object.entries(ATTRIBUTES)) {
    geometry.setAttribute(name, new THREE.Float32BufferAttribute(CASE.mesh[attribute].flat(), itemSize));
  }
  geometry.setIndex(CASE.mesh.indices);
  return geometry;
}

function sphereGeometry(THREE, CASE) {
  const kind = CASE.geometry ?? "sphere";
  if (kind === "plane_no_tangents") return new THREE.PlaneGeometry(1.2, 1.2);
  const geometry = new THREE.SphereGeometry(0.8, 48, 32);
  if (kind === "sphere_no_tangents") return geometry;
  geometry.computeTangents();
  if (CASE.control === "tangent_sign") {
    const t = geometry.getAttribute("tangent");
    for (let i = 0; i < t.count; i++) t.setW(i, -t.getW(i));
  }
  return geometry;
}

// The slot case's normal map (its only texture) as three's own MeshStandardNodeMaterial takes
// it: repeat, data (no colour space), as the module sets it for its own lookup.
function normalMap(THREE, CASE) {
  const map = texture(THREE, Object.values(CASE.textures)[0]);
  map.wrapS = map.wrapT = THREE.RepeatWrapping;
  map.colorSpace = THREE.NoColorSpace;
  return map;
}

// The phong oracle's material and lights: the colour, specular and shininess of
// tests/hosts/three/oracles/phong_lights.ron, a DirectionalLight and a PointLight with a
// distance and three's decay 2 (0 for the "missing_decay" control).
const PHONG = { color: [0.8, 0.5, 0.3], specular: [0.3, 0.3, 0.3], shininess: 30 };

function addPhongLights(THREE, scene, CASE) {
  const sun = new THREE.DirectionalLight(new THREE.Color(1.0, 0.95, 0.9), 1.8);
  sun.position.set(-1.0, 1.2, 1.5);
  scene.add(sun);
  const point = new THREE.PointLight(new THREE.Color(0.9, 0.8, 1.0), 6.0, 4.0, CASE.control === "missing_decay" ? 0 : 2);
  point.position.set(1.2, 0.9, 1.4);
  scene.add(point);
}

function material(THREE, TSL, M, CASE) {
  if (CASE.scene === "phong_oracle") {
    return new THREE.MeshPhongNodeMaterial({ color: new THREE.Color(...PHONG.color), specular: new THREE.Color(...PHONG.specular), shininess: PHONG.shininess });
  }
  if (CASE.scene === "phong") {
    const m = M.createNodeMaterial(THREE, TSL, {});
    M.setParameter(m, "albedo.value", PHONG.color);
    return m;
  }
  if (CASE.scene === "plain_sphere") {
    // three's own lit material, the same on both backends (checked first).
    return new THREE.MeshStandardNodeMaterial({ color: 0xb09070, roughness: 0.45, metalness: 0.1 });
  }
  if (CASE.scene === "normal_oracle") {
    // three's own normal mapping: the same map, tangents and light.
    return new THREE.MeshStandardNodeMaterial({ color: 0xb09070, roughness: 0.45, metalness: 0.1, normalMap: normalMap(THREE, CASE) });
  }
  const maps = {};
  for (const [key, t] of Object.entries(CASE.textures)) maps[key] = texture(THREE, t);
  if (CASE.control === "flip_y") for (const t of Object.values(maps)) t.flipY = true;
  if (CASE.scene === "normal_slot" || CASE.scene === "slots_only") {
    const m = new THREE.MeshStandardNodeMaterial({ color: 0xb09070, roughness: 0.45, metalness: 0.1 });
    return M.applySlots(m, M.createSlots(THREE, TSL, maps), TSL);
  }
  return M.createNodeMaterial(THREE, TSL, maps);
}

// The shadow scenes: three's PlaneGeometry (computeTangents()) lying in y = 0 under a box, lit
// by a DirectionalLight that casts shadows (PCF, 256 px map) and an AmbientLight (which the
// occlusion darkens); shadows on in the renderer, the box casting, the plane receiving (not
// with the "no_shadows" control). The plane's material: "shadow_oracle", three's own
// MeshStandardMaterial with the slot material's textures as map, normalMap and aoMap
// (CASE.oracle_maps: three's property -> the module's texture key); "shadow_slots", a
// MeshStandardNodeMaterial with the same factors given the module's slots.
function addShadowScene(THREE, TSL, M, CASE, renderer, scene) {
  renderer.shadowMap.enabled = true;
  const maps = {};
  for (const [key, t] of Object.entries(CASE.textures)) maps[key] = texture(THREE, t);
  const factors = { color: 0xffffff, roughness: 0.6, metalness: 0.0 };
  let material;
  if (CASE.scene === "shadow_oracle") {
    const own = {};
    for (const [property, key] of Object.entries(CASE.oracle_maps)) {
      const map = maps[key];
      map.wrapS = map.wrapT = THREE.RepeatWrapping;
      map.colorSpace = property === "map" ? THREE.SRGBColorSpace : THREE.NoColorSpace;
      own[property] = map;
    }
    material = new THREE.MeshStandardMaterial({ ...factors, ...own });
  } else {
    material = M.applySlots(new THREE.MeshStandardNodeMaterial(factors), M.createSlots(THREE, TSL, maps), TSL);
  }
  const geometry = new THREE.PlaneGeometry(2, 2);
  geometry.computeTangents();
  const plane = new THREE.Mesh(geometry, material);
  plane.rotation.x = -Math.PI / 2;
  plane.receiveShadow = CASE.control !== "no_shadows";
  const box = new THREE.Mesh(new THREE.BoxGeometry(0.5, 0.5, 0.5), new THREE.MeshStandardMaterial({ color: 0x8899aa, roughness: 0.8 }));
  box.position.set(-0.1, 0.55, -0.1);
  box.castShadow = true;
  const sun = new THREE.DirectionalLight(0xffffff, 2.5);
  sun.position.set(1.2, 2.0, 0.9);
  sun.castShadow = true;
  sun.shadow.mapSize.set(256, 256);
  Object.assign(sun.shadow.camera, { left: -1.5, right: 1.5, top: 1.5, bottom: -1.5, near: 0.1, far: 8 });
  scene.add(plane, box, sun, new THREE.AmbientLight(0xffffff, 0.8));
}

// The glTF scenes: CASE.gltf (a glTF 2.0 asset, buffers and normal map embedded) loaded with
// three's GLTFLoader as a user loads one: "gltf_oracle" draws its mesh with GLTFLoader's own
// MeshStandardMaterial (normalMap from the asset's normalTexture, flipY false, the file's
// tangents); "gltf_slot" gives the same mesh a MeshStandardNodeMaterial with the same factors
// and the module's slots, made from the asset's own normal texture. Lit by CASE.lights.
// Control "tangent_sign": the slot mesh's tangents' w negated.
async function addGltfScene(THREE, TSL, M, CASE, scene) {
  const { GLTFLoader } = await import("three/addons/loaders/GLTFLoader.js");
  const gltf = await new GLTFLoader().parseAsync(JSON.stringify(CASE.gltf), "");
  const meshes = [];
  gltf.scene.traverse((o) => o.isMesh && meshes.push(o));
  if (meshes.length !== 1) throw new Error(`the glTF asset holds ${meshes.length} meshes, not 1`);
  const [mesh] = meshes;
  const own = mesh.material;
  if (!own.normalMap || !mesh.geometry.getAttribute("tangent")) throw new Error("GLTFLoader gave no normalMap or tangents");
  if (CASE.scene === "gltf_slot") {
    if (CASE.control === "tangent_sign") {
      const t = mesh.geometry.getAttribute("tangent");
      for (let i = 0; i < t.count; i++) t.setW(i, -t.getW(i));
    }
    const keys = Object.keys(M.textures);
    if (keys.length !== 1) throw new Error(`the normal slot reads ${keys.length} textures, not 1`);
    const m = new THREE.MeshStandardNodeMaterial({ color: own.color, roughness: own.roughness, metalness: own.metalness });
    mesh.material = M.applySlots(m, M.createSlots(THREE, TSL, { [keys[0]]: own.normalMap }), TSL);
  }
  scene.add(gltf.scene);
  addLights(THREE, scene, CASE.lights);
}

export async function run(THREE, TSL, M, CASE) {
  const size = CASE.size;
  const errors = [];
  const log = console.error;
  console.error = (...args) => {
    errors.push(args.map(String).join(" "));
    log(...args);
  };
  const renderer = new THREE.WebGPURenderer({ forceWebGL: CASE.backend === "webgl", antialias: false, alpha: true });
  await renderer.init();
  const isWebGPU = Boolean(renderer.backend.isWebGPUBackend);
  if (isWebGPU !== (CASE.backend === "webgpu")) {
    throw new Error(`asked for the ${CASE.backend} backend, got ${isWebGPU ? "webgpu" : "webgl"} (navigator.gpu: ${Boolean(navigator.gpu)})`);
  }
  renderer.setPixelRatio(1);
  renderer.setSize(size, size, false);
  renderer.setClearColor(new THREE.Color(1, 0, 1), 1);
  const target = new THREE.RenderTarget(size, size, { type: THREE.UnsignedByteType, depthBuffer: true });

  const scene = new THREE.Scene();
  if (CASE.scene.startsWith("shadow")) {
    addShadowScene(THREE, TSL, M, CASE, renderer, scene);
  } else if (CASE.scene.startsWith("gltf")) {
    await addGltfScene(THREE, TSL, M, CASE, scene);
  } else {
    const sphere = CASE.scene !== "quad";
    const geometry = sphere ? sphereGeometry(THREE, CASE) : quadGeometry(THREE, CASE);
    const mesh = new THREE.Mesh(geometry, material(THREE, TSL, M, CASE));
    mesh.matrixAutoUpdate = false;
    mesh.matrix.fromArray(CASE.model);
    scene.add(mesh);
    if (CASE.scene.startsWith("phong")) addPhongLights(THREE, scene, CASE);
    else addLights(THREE, scene, CASE.lights);
  }
  const c = CASE.camera;
  const camera = new THREE.PerspectiveCamera(c.fovy_degrees, 1, c.near, c.far);
  camera.position.set(...c.eye);
  camera.up.set(...c.up);
  camera.lookAt(...c.target);

  renderer.setRenderTarget(target);
  // render() after init() (renderAsync is deprecated in r187), then the asynchronous read-back.
  renderer.render(scene, camera);
  const pixels = await renderer.readRenderTargetPixelsAsync(target, 0, 0, size, size);
  console.error = log;
  renderer.dispose();
  if (errors.length > 0) throw new Error(errors.join("; "));
  // The WebGL 2 backend reads rows bottom first, WebGPU top first; the report starts at the top.
  const bottomFirst = !isWebGPU;
  const flip = CASE.control === "rows_bottom_first" ? !bottomFirst : bottomFirst;
  let hex = "";
  for (let row = 0; row < size; row++) {
    const y = flip ? size - 1 - row : row;
    for (let i = y * size * 4; i < (y + 1) * size * 4; i++) hex += pixels[i].toString(16).padStart(2, "0");
  }
  return hex;
}

// `load(CASE)` gives the case's module (by default CASE.module imported; the export test's
// page hands over what shadeloom-loader.js loaded instead).
export async function report(THREE, TSL, CASES, load = (CASE) => (CASE.module ? import(CASE.module) : {})) {
  const out = document.getElementById("out");
  const results = [];
  for (const CASE of CASES) {
    try {
      const M = await load(CASE);
      results.push(await run(THREE, TSL, M, CASE));
    } catch (e) {
      const where = e && e.stack ? ` (at ${e.stack.split("\n").slice(1, 3).map((l) => l.trim()).join(" < ")})` : "";
      results.push("ERROR: " + (e && e.message ? e.message : String(e)) + where);
    }
  }
  out.textContent = JSON.stringify(results);
}
