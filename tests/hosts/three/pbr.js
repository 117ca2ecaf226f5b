// three.js's MeshStandardMaterial as the oracle of shadeloom's `pbr` node (tests/hosts/
// three_pbr.rs): spheres of the test's roughness x metallic grid, drawn as a three.js user
// draws a glTF metal-rough material: a BufferGeometry of the test's sphere, one
// DirectionalLight (intensity in three's units: irradiance = color x intensity, no pi), and
// for the image-based cases `envMap` from PMREMGenerator.fromEquirectangular of the test's
// equirect (a float DataTexture configured as HDRLoader's). Each picture goes to a float
// render target (linear, no tone mapping, no sRGB encoding) and is read back as float.
// Input: SCENE { size, mesh: { Position, Normal, indices }, camera: { eye, target, up,
// fovy_degrees, near, far }, light: { towards, color }, equirect: { width, height, rgba
// (base64 f32) } } and CASES, a list of { base_color, roughness, metallic, ibl, three,
// light_scale }. three: "stock" (MeshStandardMaterial as it is) or "gltf" (three's additions
// to glTF's BRDF taken out with onBeforeCompile: the specular anti-aliasing that adds the
// normal's screen derivative to the roughness, the direct multi-scattering compensation, the
// indirect multi-scattering term and the reflection vector bent towards the normal by r^4);
// light_scale multiplies the light's intensity (a control: pi, three's units before r155).
// Output: in <pre id="out">, one line per case: its pixels, top row first, RGBA f32 as base64,
// or "ERROR: ..." (on one line).

import { batch, makeRenderer } from "./harness.js";

function decodeFloats(b64) {
  const raw = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
  return new Float32Array(raw.buffer);
}

function encodeFloats(floats) {
  const bytes = new Uint8Array(floats.buffer);
  let s = "";
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
  return btoa(s);
}

// One replacement that must happen: a three.js update that moves the line fails the case.
function replaceOnce(source, from, to, what) {
  if (!source.includes(from)) throw new Error(`gltf variant: no \`${from}\` in ${what}`);
  return source.replace(from, to);
}

// MeshStandardMaterial with three's additions to glTF's appendix B BRDF switched off.
function gltfVariant(THREE, material) {
  const chunks = THREE.ShaderChunk;
  const physical = replaceOnce(chunks.lights_physical_fragment, "material.roughness += geometryRoughness;", "", "lights_physical_fragment");
  const begin = replaceOnce(
    chunks.lights_fragment_begin,
    "material.multiScatteringCompensation = 1.0 + material.specularColorBlended * ( 1.0 / EssMs - 1.0 );",
    "material.multiScatteringCompensation = vec3( 1.0 );",
    "lights_fragment_begin",
  );
  const pars = replaceOnce(chunks.lights_physical_pars_fragment, "multiScatter += Fms * Ems;", "", "lights_physical_pars_fragment");
  const envmap = replaceOnce(
    chunks.envmap_physical_pars_fragment,
    "reflectVec = normalize( mix( reflectVec, normal, pow4( roughness ) ) );",
    "",
    "envmap_physical_pars_fragment",
  );
  material.onBeforeCompile = (shader) => {
    let fs = shader.fragmentShader;
    fs = replaceOnce(fs, "#include <lights_physical_fragment>", physical, "the fragment shader");
    fs = replaceOnce(fs, "#include <lights_fragment_begin>", begin, "the fragment shader");
    fs = replaceOnce(fs, "#include <lights_physical_pars_fragment>", pars, "the fragment shader");
    fs = replaceOnce(fs, "#include <envmap_physical_pars_fragment>", envmap, "the fragment shader");
    shader.fragmentShader = fs;
  };
  material.customProgramCacheKey = () => "shadeloom-gltf-variant";
}

function equirect(THREE, e) {
  const texture = new THREE.DataTexture(decodeFloats(e.rgba), e.width, e.height, THREE.RGBAFormat, THREE.FloatType);
  texture.flipY = true;
  texture.generateMipmaps = false;
  texture.minFilter = THREE.LinearFilter;
  texture.magFilter = THREE.LinearFilter;
  texture.colorSpace = THREE.LinearSRGBColorSpace;
  texture.mapping = THREE.EquirectangularReflectionMapping;
  texture.needsUpdate = true;
  return texture;
}

function draw(THREE, ctx, SCENE, CASE) {
  const { renderer, check, geometry, target, envMap } = ctx;
  const size = SCENE.size;
  const material = new THREE.MeshStandardMaterial({
    color: new THREE.Color(...CASE.base_color),
    roughness: CASE.roughness,
    metalness: CASE.metallic,
    envMap: CASE.ibl ? envMap : null,
    envMapIntensity: 1,
  });
  if (CASE.three === "gltf") gltfVariant(THREE, material);
  else if (CASE.three !== "stock") throw new Error(`no variant ${CASE.three}`);
  const scene = new THREE.Scene();
  scene.add(new THREE.Mesh(geometry, material));
  if (!CASE.ibl) {
    const l = SCENE.light;
    const light = new THREE.DirectionalLight(new THREE.Color(...l.color), CASE.light_scale ?? 1);
    light.position.set(...l.towards);
    scene.add(light);
  }
  const c = SCENE.camera;
  const camera = new THREE.PerspectiveCamera(c.fovy_degrees, 1, c.near, c.far);
  camera.position.set(...c.eye);
  camera.up.set(...c.up);
  camera.lookAt(...c.target);
  renderer.setRenderTarget(target);
  renderer.clear();
  renderer.render(scene, camera);
  check();
  const pixels = new Float32Array(size * size * 4);
  renderer.readRenderTargetPixels(target, 0, 0, size, size, pixels);
  renderer.setRenderTarget(null);
  material.dispose();
  // GL's rows start at the bottom; the report starts at the top like the wgpu image.
  const upright = new Float32Array(size * size * 4);
  for (let row = 0; row < size; row++) {
    const y = size - 1 - row;
    upright.set(pixels.subarray(y * size * 4, (y + 1) * size * 4), row * size * 4);
  }
  return encodeFloats(upright);
}

export async function report(THREE, SCENE, CASES) {
  const { renderer, check } = makeRenderer(THREE, SCENE.size, false);
  try {
    renderer.toneMapping = THREE.NoToneMapping;
    renderer.setClearColor(new THREE.Color(0, 0, 0), 0);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.Float32BufferAttribute(SCENE.mesh.Position.flat(), 3));
    geometry.setAttribute("normal", new THREE.Float32BufferAttribute(SCENE.mesh.Normal.flat(), 3));
    geometry.setIndex(SCENE.mesh.indices);
    const target = new THREE.WebGLRenderTarget(SCENE.size, SCENE.size, { type: THREE.FloatType, depthBuffer: true });
    // PMREM only when a case reads it (its GGX filtering is most of the page's time).
    let pmrem = null;
    let envMap = null;
    if (CASES.some((c) => c.ibl)) {
      pmrem = new THREE.PMREMGenerator(renderer);
      envMap = pmrem.fromEquirectangular(equirect(THREE, SCENE.equirect)).texture;
    }
    const ctx = { renderer, check, geometry, target, envMap };
    await batch(CASES, (CASE) => draw(THREE, ctx, SCENE, CASE));
    pmrem?.dispose();
  } finally {
    renderer.dispose();
    renderer.forceContextLoss();
  }
}
