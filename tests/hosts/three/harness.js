// three.js harness for the `three` host, as a three.js user writes it: a BufferGeometry with
// three's standard attribute names (position, normal, uv, uv1, tangent, color; occlusion as the
// module documents), three's PerspectiveCamera, DirectionalLight and PointLight, a Mesh whose
// material is the generated module's createMaterial(THREE, textures), and WebGLRenderer. It
// reads nothing of the reflection: every name it uses is three's or the module's.
// Input: CASES, a list of cases (one page renders them all: a Chromium start costs more than a
// case), each { module (the URL of the case's generated module), size, mesh: { <Attribute>:
// [[...], ...], indices }, model: [16, column major], camera: { eye, target, up, fovy_degrees,
// near, far }, lights: [{ type: "directional", towards, color } | { type: "point", position,
// color, distance } | { type: "hemisphere", sky, ground, intensity, position } | { type: "ambient", color, intensity }], textures: { <uniform>: { source,
// dimension, width, height, format, images: [layer][level] (base64) } }, output_srgb,
// level_zero_only, control }. `control` breaks one convention on purpose (the test expects the
// picture to differ): "light_in_view_space" (the module's light conversion undone),
// "back_side" (the other winding), "flip_y" (textures uploaded with three's default for
// images), "rows_bottom_first" (the read-back not turned upright).
// Output: in <pre id="out">, one line per case: its pixels, top row first, as hex RGBA8, or
// "ERROR: ..." (on one line).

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

// A texture from the page's texels as a three.js user makes one from data: DataTexture (or a
// CubeTexture of DataTextures), mip levels supplied. Sampler state and colour space are left to
// createMaterial.
function texture(THREE, t) {
  const float = t.format === "rgba32f" || t.format === "rgba16f";
  const type = float ? THREE.FloatType : THREE.UnsignedByteType;
  const level = (b64, i) => {
    const d = new THREE.DataTexture(decode(b64, float), Math.max(t.width >> i, 1), Math.max(t.height >> i, 1), THREE.RGBAFormat, type);
    if (t.format === "rgba16f") d.internalFormat = "RGBA16F";
    return d;
  };
  let tex;
  if (t.dimension === "cube") {
    // three's data cubes: level 0 per face in `images`, the rest per level in `mipmaps`.
    tex = new THREE.CubeTexture(t.images.map((levels) => level(levels[0], 0)));
    tex.mipmaps = t.images[0].slice(1).map((_, j) => ({ image: t.images.map((levels) => level(levels[j + 1], j + 1)) }));
  } else {
    const levels = t.images[0].map((b64, i) => level(b64, i).image);
    tex = new THREE.DataTexture(levels[0].data, t.width, t.height, THREE.RGBAFormat, type);
    tex.mipmaps = levels.length > 1 ? levels : [];
  }
  tex.format = THREE.RGBAFormat;
  tex.type = type;
  if (t.format === "rgba16f") tex.internalFormat = "RGBA16F";
  tex.generateMipmaps = false;
  tex.needsUpdate = true;
  return tex;
}

export function run(THREE, M, CASE) {
  return withRenderer(THREE, CASE.size, CASE.output_srgb, (renderer, check) => draw(THREE, M, CASE, renderer, check));
}

function draw(THREE, M, CASE, renderer, check) {
  const size = CASE.size;

  const geometry = new THREE.BufferGeometry();
  for (const [attribute, [name, itemSize]] of Object.entries(ATTRIBUTES)) {
    geometry.setAttribute(name, new THREE.Float32BufferAttribute(CASE.mesh[attribute].flat(), itemSize));
  }
  geometry.setIndex(CASE.mesh.indices);

  const maps = {};
  for (const [uniform, t] of Object.entries(CASE.textures)) maps[uniform] = texture(THREE, t);
  const material = M.createMaterial(THREE, maps);
  for (const t of Object.values(maps)) {
    if (CASE.level_zero_only) t.generateMipmaps = false;
    if (CASE.control === "flip_y") t.flipY = true;
  }
  if (CASE.control === "light_in_view_space") {
    const undo = (s) => s.split("view_to_world * directionalLights[i].direction").join("directionalLights[i].direction");
    if (undo(material.vertexShader) === material.vertexShader && undo(material.fragmentShader) === material.fragmentShader) {
      throw new Error("control: no light conversion found in the module");
    }
    material.vertexShader = undo(material.vertexShader);
    material.fragmentShader = undo(material.fragmentShader);
  }
  if (CASE.control === "back_side") material.side = THREE.BackSide;

  const mesh = new THREE.Mesh(geometry, material);
  mesh.matrixAutoUpdate = false;
  mesh.matrix.fromArray(CASE.model);
  const scene = new THREE.Scene();
  scene.add(mesh);
  addLights(THREE, scene, CASE.lights);
  const c = CASE.camera;
  const camera = new THREE.PerspectiveCamera(c.fovy_degrees, 1, c.near, c.far);
  camera.position.set(...c.eye);
  camera.up.set(...c.up);
  camera.lookAt(...c.target);

  renderer.render(scene, camera);
  check();
  return readRows(renderer, size, CASE.control === "rows_bottom_first");
}

/** Adds the case's `lights` to `scene` as three's lights (THREE of either renderer). */
export function addLights(THREE, scene, lights) {
  for (const l of lights) {
    if (l.type === "hemisphere") {
      const light = new THREE.HemisphereLight(new THREE.Color(...l.sky), new THREE.Color(...l.ground), l.intensity);
      light.position.set(...l.position);
      scene.add(light);
    } else if (l.type === "ambient") {
      scene.add(new THREE.AmbientLight(new THREE.Color(...l.color), l.intensity));
    } else if (l.type === "directional") {
      // Shines from `position` towards its target (the origin).
      const light = new THREE.DirectionalLight(new THREE.Color(...l.color), 1);
      light.position.set(...l.towards);
      scene.add(light);
    } else {
      // No decay: the material's own falloff applies; three's distance is the frame's range.
      const light = new THREE.PointLight(new THREE.Color(...l.color), 1, l.distance, 0);
      light.position.set(...l.position);
      scene.add(light);
    }
  }
}

/** A WebGLRenderer on a `size` x `size` canvas, as both pages draw with: no antialiasing,
 * pixel ratio 1, magenta clear, linear (or sRGB) output; `check()` throws on a shader or GL
 * error since the last call. */
export function makeRenderer(THREE, size, outputSrgb) {
  const canvas = document.createElement("canvas");
  canvas.width = size;
  canvas.height = size;
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, alpha: true, premultipliedAlpha: false, preserveDrawingBuffer: true });
  let shaderError = null;
  renderer.debug.onShaderError = (gl, program, vs, fs) => {
    shaderError = `${gl.getProgramInfoLog(program)} ${gl.getShaderInfoLog(vs)} ${gl.getShaderInfoLog(fs)}`;
  };
  renderer.setPixelRatio(1);
  renderer.setSize(size, size, false);
  renderer.outputColorSpace = outputSrgb ? THREE.SRGBColorSpace : THREE.LinearSRGBColorSpace;
  renderer.setClearColor(new THREE.Color(1, 0, 1), 1);
  const check = () => {
    if (shaderError !== null) throw new Error("shader: " + shaderError);
    const gl = renderer.getContext();
    const err = gl.getError();
    if (err !== gl.NO_ERROR) throw new Error("GL error " + err);
  };
  return { renderer, check };
}

/** `draw(renderer, check)` on a renderer of makeRenderer's, which is then disposed of with its
 * WebGL context, thrown or not (Chromium keeps at most 16 live contexts; the next case makes a
 * fresh one). */
export function withRenderer(THREE, size, outputSrgb, draw) {
  const { renderer, check } = makeRenderer(THREE, size, outputSrgb);
  try {
    return draw(renderer, check);
  } finally {
    renderer.dispose();
    renderer.forceContextLoss();
  }
}

/** The drawing buffer as hex RGBA8, top row first (GL's rows start at the bottom; the report
 * starts at the top like the wgpu image), or bottom row first when `bottomFirst`. */
export function readRows(renderer, size, bottomFirst = false) {
  const gl = renderer.getContext();
  const pixels = new Uint8Array(size * size * 4);
  gl.readPixels(0, 0, size, size, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  let hex = "";
  for (let row = 0; row < size; row++) {
    const y = bottomFirst ? row : size - 1 - row;
    for (let i = y * size * 4; i < (y + 1) * size * 4; i++) hex += pixels[i].toString(16).padStart(2, "0");
  }
  return hex;
}

/** Each case's line from `render(CASE)` (awaited), or "ERROR: ..." when it throws, one after
 * another; then all the lines in <pre id="out">, so the page reports only once every case is
 * done. */
export async function batch(CASES, render) {
  const lines = [];
  for (const CASE of CASES) {
    try {
      lines.push(await render(CASE));
    } catch (e) {
      lines.push(("ERROR: " + e.message + " " + (e.stack ?? "")).replace(/\s+/g, " "));
    }
  }
  document.getElementById("out").textContent = lines.join("\n");
}

/** Every case, its generated module imported when its turn comes. */
export async function report(THREE, CASES) {
  await batch(CASES, async (CASE) => run(THREE, await import(CASE.module), CASE));
}
