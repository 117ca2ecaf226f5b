// shadeloom-loader.js, written by `shadeloom export-assets` next to the material modules it
// exports. `await loadMaterial(THREE, "brick_wall.js")` imports the module, loads every texture
// its manifest (`brick_wall.assets.json`) lists with three's own loaders, and returns the
// module's createMaterial(THREE, maps).
//
// The page needs an import map with "three" and "three/addons/" (three's usual setup):
//   <script type="importmap">{ "imports": { "three": "./three.module.js",
//     "three/addons/": "./jsm/" } }</script>
//
// Files: PNG for 8-bit 2D textures (THREE.TextureLoader; three makes their mips), KTX2 for
// float and cube textures (RGBA16F or RGBA8, every mip level baked). KTX2 is read with three's
// bundled ktx-parse: three's KTX2Loader turns an uncompressed cube into a 2D texture.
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

export async function loadMaterial(THREE, moduleUrl, options = {}) {
  const url = new URL(moduleUrl, document.baseURI);
  const [module, manifest] = await Promise.all([
    import(url.href),
    fetchOk(new URL(url.pathname.replace(/\.js$/, "") + ".assets.json", url)).then((r) => r.json()),
  ]);
  const maps = { ...(options.maps ?? {}) };
  const missing = [];
  await Promise.all(
    Object.entries(manifest.textures).map(async ([uniform, t]) => {
      if (maps[uniform]) return;
      if (!t.file) {
        missing.push(`${uniform} (${t.source})`);
        return;
      }
      maps[uniform] = await loadTexture(THREE, new URL(t.file, url), t, options);
    }),
  );
  if (missing.length > 0) {
    throw new Error(`${manifest.material}: pass options.maps for ${missing.join(", ")}: the mesh's own textures`);
  }
  return module.createMaterial(THREE, maps);
}

async function fetchOk(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  return response;
}

async function loadTexture(THREE, url, t, options) {
  if (t.format === "png") {
    const texture = await new THREE.TextureLoader().loadAsync(url.href);
    texture.flipY = options.flipY ?? true;
    texture.colorSpace = t.colorSpace === "srgb" ? THREE.SRGBColorSpace : THREE.NoColorSpace;
    return texture;
  }
  const container = readKtx2(new Uint8Array(await (await fetchOk(url)).arrayBuffer()));
  return ktx2Texture(THREE, container, `${url}`);
}

// An uncompressed KTX2 container as a DataTexture (2D) or a CubeTexture of DataTextures, every
// mip level as stored, rows top first (flipY false, the file's order).
function ktx2Texture(THREE, c, name) {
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
  // level[i].levelData holds every face of mip i, face after face.
  const image = (level, face) => {
    const bytes = c.levels[level].levelData;
    const all = new Typed(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
    const per = all.length / faces;
    const w = Math.max(c.pixelWidth >> level, 1);
    const h = Math.max(c.pixelHeight >> level, 1);
    return { data: all.subarray(face * per, (face + 1) * per), width: w, height: h };
  };
  const data = (level, face) => {
    const i = image(level, face);
    const d = new THREE.DataTexture(i.data, i.width, i.height, THREE.RGBAFormat, type);
    d.colorSpace = colorSpace;
    return d;
  };
  let texture;
  if (faces === 6) {
    texture = new THREE.CubeTexture([0, 1, 2, 3, 4, 5].map((f) => data(0, f)));
    texture.mipmaps = c.levels.slice(1).map((_, l) => ({ image: [0, 1, 2, 3, 4, 5].map((f) => data(l + 1, f)) }));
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
