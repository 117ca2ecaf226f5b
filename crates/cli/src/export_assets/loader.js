// shadeloom-loader.js, written by `shadeloom export-assets` next to the material modules it
// exports. It imports the module, loads every texture its manifest (`brick_wall.assets.json`)
// lists with three's own loaders, and returns what the module makes of them:
//   WebGLRenderer (`export-assets --host three`, a ShaderMaterial module):
//     import * as THREE from "three";
//     mesh.material = await loadMaterial(THREE, "brick_wall.js");        // createMaterial
//   WebGPURenderer, either backend (`export-assets --host three-tsl`, a TSL module):
//     import * as THREE from "three/webgpu"; import * as TSL from "three/tsl";
//     mesh.material = await loadNodeMaterial(THREE, TSL, "brick_wall.js"); // createNodeMaterial
//     const slots = await loadSlots(THREE, TSL, "brick_wall_lit.js");    // createSlots, then
//     module.applySlots(new THREE.MeshStandardNodeMaterial(), slots, TSL)
// Each function refuses a module exported for the other renderer (the manifest's `host`).
//
// The page needs an import map with "three/addons/" (three's usual setup) for ktx-parse:
//   <script type="importmap">{ "imports": { "three": "./three.module.js",
//     "three/addons/": "./jsm/" } }</script>
//
// Files: PNG for 8-bit 2D textures (THREE.TextureLoader; three makes their mips), KTX2 for
// float and cube textures (RGBA16F or RGBA8, every mip level baked). KTX2 is read with three's
// bundled ktx-parse: three's KTX2Loader turns an uncompressed cube into a 2D texture. The cube
// files hold their faces in shadeloom's (and WebGL's, WebGPU's) convention; three's node
// materials look a CubeTexture up with x negated, so for TSL modules the loader swaps +X and -X
// and mirrors each face, at every level.
//
// options:
//   flipY: for PNG textures (default true, TextureLoader's and three's built-in geometries'
//          convention, v = 0 at the bottom). Pass false for glTF meshes (GLTFLoader's).
//   maps:  textures you provide yourself, by uniform name: required for the `@mesh.*` sources
//          (a glTF material's own maps, e.g. from GLTFLoader), optional for the rest.
import { read as readKtx2 } from "three/addons/libs/ktx-parse.module.js";

const VK_R8G8B8A8_UNORM = 37;
const VK_R8G8B8A8_SRGB = 43;
const VK_R16G16B16A16_SFLOAT = 97;
const VK_R32G32B32A32_SFLOAT = 109;

/** WebGLRenderer: the `three` module's createMaterial(THREE, maps), a ShaderMaterial. */
export async function loadMaterial(THREE, moduleUrl, options = {}) {
  const { module, maps } = await load(THREE, moduleUrl, "three", "loadMaterial(THREE, url)", options);
  return module.createMaterial(THREE, maps);
}

/** WebGPURenderer: the `three-tsl` module's createNodeMaterial(THREE, TSL, maps). */
export async function loadNodeMaterial(THREE, TSL, moduleUrl, options = {}) {
  const { module, maps } = await load(THREE, moduleUrl, "three-tsl", "loadNodeMaterial(THREE, TSL, url)", options);
  return module.createNodeMaterial(THREE, TSL, maps);
}

/** WebGPURenderer: the `three-tsl` module's createSlots(THREE, TSL, maps), for its applySlots. */
export async function loadSlots(THREE, TSL, moduleUrl, options = {}) {
  const { module, maps } = await load(THREE, moduleUrl, "three-tsl", "loadSlots(THREE, TSL, url)", options);
  return module.createSlots(THREE, TSL, maps);
}

async function load(THREE, moduleUrl, host, call, options) {
  const url = new URL(moduleUrl, document.baseURI);
  const [module, manifest] = await Promise.all([
    import(url.href),
    fetchOk(new URL(url.pathname.replace(/\.js$/, "") + ".assets.json", url)).then((r) => r.json()),
  ]);
  // Manifests older than the `host` field were all written for the `three` host.
  const exported = manifest.host ?? "three";
  if (exported !== host) {
    const use = exported === "three" ? "loadMaterial(THREE, url) on WebGLRenderer" : "loadNodeMaterial(THREE, TSL, url) or loadSlots on WebGPURenderer";
    throw new Error(`${manifest.material} was exported with --host ${exported}: ${call} reads --host ${host} modules; use ${use}`);
  }
  const maps = { ...(options.maps ?? {}) };
  const missing = [];
  await Promise.all(
    Object.entries(manifest.textures).map(async ([uniform, t]) => {
      if (maps[uniform]) return;
      if (!t.file) {
        missing.push(`${uniform} (${t.source})`);
        return;
      }
      maps[uniform] = await loadTexture(THREE, new URL(t.file, url), t, host, options);
    }),
  );
  if (missing.length > 0) {
    throw new Error(`${manifest.material}: pass options.maps for ${missing.join(", ")}: the mesh's own textures`);
  }
  return { module, maps };
}

async function fetchOk(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  return response;
}

async function loadTexture(THREE, url, t, host, options) {
  if (t.format === "png") {
    const texture = await new THREE.TextureLoader().loadAsync(url.href);
    texture.flipY = options.flipY ?? true;
    texture.colorSpace = t.colorSpace === "srgb" ? THREE.SRGBColorSpace : THREE.NoColorSpace;
    return texture;
  }
  const container = readKtx2(new Uint8Array(await (await fetchOk(url)).arrayBuffer()));
  return ktx2Texture(THREE, container, `${url}`, host === "three-tsl");
}

// An uncompressed KTX2 container as a DataTexture (2D) or a CubeTexture of DataTextures, every
// mip level as stored, rows top first (flipY false, the file's order). `threeCube`: the faces in
// the convention of three's node materials (see the header).
function ktx2Texture(THREE, c, name, threeCube) {
  const formats = {
    [VK_R8G8B8A8_UNORM]: [THREE.UnsignedByteType, Uint8Array, THREE.NoColorSpace],
    [VK_R8G8B8A8_SRGB]: [THREE.UnsignedByteType, Uint8Array, THREE.SRGBColorSpace],
    [VK_R16G16B16A16_SFLOAT]: [THREE.HalfFloatType, Uint16Array, THREE.NoColorSpace],
    [VK_R32G32B32A32_SFLOAT]: [THREE.FloatType, Float32Array, THREE.NoColorSpace],
  };
  const format = formats[c.vkFormat];
  if (!format || c.supercompressionScheme !== 0) throw new Error(`${name}: not an uncompressed RGBA KTX2 file (vkFormat ${c.vkFormat})`);
  const [type, Typed, colorSpace] = format;
  const faces = c.faceCount;
  if (faces !== 1 && faces !== 6) throw new Error(`${name}: ${faces} faces; a 2D texture has 1, a cube 6`);
  // level[i].levelData holds every face of mip i, face after face.
  const image = (level, face) => {
    const bytes = c.levels[level].levelData;
    const all = new Typed(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
    const per = all.length / faces;
    const w = Math.max(c.pixelWidth >> level, 1);
    const h = Math.max(c.pixelHeight >> level, 1);
    if (per !== w * h * 4) throw new Error(`${name}: level ${level} holds ${per} values per face, not ${w} x ${h} x 4`);
    return { data: all.subarray(face * per, (face + 1) * per), width: w, height: h };
  };
  // three's cube lookups negate x: +X and -X trade places and each face is mirrored.
  const cubeImage = (level, face) => {
    if (!threeCube) return image(level, face);
    const i = image(level, [1, 0, 2, 3, 4, 5][face]);
    const out = new Typed(i.data.length);
    for (let y = 0; y < i.height; y++) {
      for (let x = 0; x < i.width; x++) {
        const from = (y * i.width + (i.width - 1 - x)) * 4;
        out.set(i.data.subarray(from, from + 4), (y * i.width + x) * 4);
      }
    }
    return { data: out, width: i.width, height: i.height };
  };
  const data = (level, face) => {
    const i = cubeImage(level, face);
    // WebGPURenderer's WebGL 2 backend (r187) uploads a cube's mip level from the face's
    // `image.data` alone and reads its size from that array's own width and height.
    i.data.width = i.width;
    i.data.height = i.height;
    const d = new THREE.DataTexture(i.data, i.width, i.height, THREE.RGBAFormat, type);
    d.colorSpace = colorSpace;
    return d;
  };
  let texture;
  if (faces === 6) {
    texture = new THREE.CubeTexture([0, 1, 2, 3, 4, 5].map((f) => data(0, f)));
    // WebGLRenderer reads a cube's level j + 1 from mipmaps[j].image, WebGPURenderer (both
    // backends) from mipmaps[j].images.
    texture.mipmaps = c.levels.slice(1).map((_, l) => {
      const level = [0, 1, 2, 3, 4, 5].map((f) => data(l + 1, f));
      return { image: level, images: level };
    });
  } else {
    const levels = c.levels.map((_, l) => image(l, 0));
    texture = new THREE.DataTexture(levels[0].data, levels[0].width, levels[0].height, THREE.RGBAFormat, type);
    texture.mipmaps = levels.length > 1 ? levels : [];
  }
  texture.format = THREE.RGBAFormat;
  texture.type = type;
  texture.colorSpace = colorSpace;
  texture.flipY = false;
  texture.generateMipmaps = false;
  texture.magFilter = THREE.LinearFilter;
  texture.minFilter = c.levels.length > 1 ? THREE.LinearMipmapLinearFilter : THREE.LinearFilter;
  texture.needsUpdate = true;
  return texture;
}
