// three.js's own materials as oracles for the `three` host's ShaderMaterial (tests/hosts/
// three_oracles.rs): each case draws one three.js scene twice with the same renderer, camera,
// geometry, lights and textures, once with the generated module's createMaterial(THREE, maps)
// and once with three's equivalent material, and reports both pictures. Everything is made as
// a three.js user makes it: three's geometries (SphereGeometry, uv v up), textures with three's
// defaults (a canvas THREE.Texture: flipY = true, as TextureLoader's), computeTangents() or
// BufferGeometryUtils.computeMikkTSpaceTangents(g, MikkTSpace), a float equirect DataTexture
// configured as HDRLoader's (flipY = true, no mips) turned into a cube by
// WebGLCubeRenderTarget.fromEquirectangularTexture.
// Input: CASES, a list of cases (one page renders them all: a Chromium start costs more than a
// case), each { size, kind, control, penumbra }. kind: "phong_directional", "phong_point",
// "phong_spot" (penumbra: the SpotLight's, 0 when left out),
// "normal_map_tangents", "normal_map_mikktspace", "env_reflect", "hemisphere". control breaks
// one convention on the shadeloom side only (the test expects the pictures to differ):
// "missing_decay" (three's point light with decay 0), "wrong_tangent_sign" (tangent.w
// negated), "flipped_texture" (the map with flipY toggled), "swapped_hemisphere" (the
// HemisphereLight's sky and ground colours swapped while the shadeloom side is drawn).
// Output: in <pre id="out">, one line per case: "<shadeloom hex>,<three hex>" (RGBA8, top row
// first), or "ERROR: ..." (on one line).

import { computeMikkTSpaceTangents } from "three/addons/utils/BufferGeometryUtils.js";
import * as MikkTSpace from "three/addons/libs/mikktspace.module.js";
import { batch, readRows, withRenderer } from "./harness.js";

const ALBEDO = [0.8, 0.5, 0.3];
const SPECULAR = [0.3, 0.3, 0.3];
const SHININESS = 30;

// A tangent-space normal map with no symmetry a flip or a sign could hide (OpenGL
// convention: green towards the image's up), in a canvas: a THREE.Texture with three's
// defaults, as TextureLoader gives.
function normalMap(THREE) {
  const n = 64;
  const canvas = document.createElement("canvas");
  canvas.width = canvas.height = n;
  const ctx = canvas.getContext("2d");
  const image = ctx.createImageData(n, n);
  for (let y = 0; y < n; y++) {
    for (let x = 0; x < n; x++) {
      const u = (x + 0.5) / n;
      const v = (y + 0.5) / n;
      let nx = 0.55 * Math.sin(2 * Math.PI * 3 * u);
      let ny = 0.55 * Math.sin(2 * Math.PI * 2 * v) + 0.25;
      let nz = 1;
      const len = Math.hypot(nx, ny, nz);
      const i = 4 * (y * n + x);
      image.data[i] = Math.round((nx / len * 0.5 + 0.5) * 255);
      image.data[i + 1] = Math.round((ny / len * 0.5 + 0.5) * 255);
      image.data[i + 2] = Math.round((nz / len * 0.5 + 0.5) * 255);
      image.data[i + 3] = 255;
    }
  }
  ctx.putImageData(image, 0, 0);
  const texture = new THREE.Texture(canvas);
  texture.needsUpdate = true;
  return texture;
}

// An HDR sky as HDRLoader delivers one: float RGBA rows, first row the sky's top, flipY =
// true, linear filtering, no mips, equirect mapping. Features on every side so a mirror or a
// flip shows.
function equirect(THREE) {
  const w = 128;
  const h = 64;
  const data = new Float32Array(w * h * 4);
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      const u = (x + 0.5) / w;
      const v = (y + 0.5) / h;
      const i = 4 * (y * w + x);
      const sky = 1 - v;
      data[i] = 0.2 + 0.8 * u * sky;
      data[i + 1] = 0.3 + 0.6 * sky + 0.2 * Math.sin(2 * Math.PI * 4 * u);
      data[i + 2] = 0.9 * sky + 0.3 * (1 - u);
      data[i + 3] = 1;
      // A warm sun up and to one side.
      if (Math.hypot(u - 0.3, v - 0.3) < 0.06) {
        data[i] = 1;
        data[i + 1] = 0.9;
        data[i + 2] = 0.5;
      }
    }
  }
  const texture = new THREE.DataTexture(data, w, h, THREE.RGBAFormat, THREE.FloatType);
  texture.flipY = true;
  texture.generateMipmaps = false;
  texture.minFilter = THREE.LinearFilter;
  texture.magFilter = THREE.LinearFilter;
  texture.colorSpace = THREE.LinearSRGBColorSpace;
  texture.mapping = THREE.EquirectangularReflectionMapping;
  texture.needsUpdate = true;
  return texture;
}

function draw(renderer, scene, camera, mesh, size) {
  scene.add(mesh);
  renderer.render(scene, camera);
  scene.remove(mesh);
  return readRows(renderer, size);
}

export function run(THREE, modules, CASE) {
  return withRenderer(THREE, CASE.size, false, (renderer, check) => drawBoth(THREE, modules, CASE, renderer, check));
}

function drawBoth(THREE, modules, CASE, renderer, check) {
  const size = CASE.size;
  const control = CASE.control;
  const camera = new THREE.PerspectiveCamera(40, 1, 0.1, 100);
  camera.position.set(0.4, 0.5, 3.0);
  camera.lookAt(0, 0, 0);
  const scene = new THREE.Scene();

  let ours;
  let theirs;
  if (CASE.kind.startsWith("phong_") || CASE.kind.startsWith("normal_map_")) {
    const geometry = new THREE.SphereGeometry(1, 96, 48);
    let oursGeometry = geometry;
    const phong = { color: new THREE.Color(...ALBEDO), specular: new THREE.Color(...SPECULAR), shininess: SHININESS };
    const sun = new THREE.DirectionalLight(new THREE.Color(1.0, 0.95, 0.9), 1.8);
    sun.position.set(-1.0, 1.2, 1.5);
    if (CASE.kind === "phong_point") {
      const point = new THREE.PointLight(new THREE.Color(0.9, 0.8, 1.0), 6.0, 4.0, control === "missing_decay" ? 0 : 2);
      point.position.set(1.2, 0.9, 1.4);
      scene.add(point);
    } else if (CASE.kind === "phong_spot") {
      // A hard-edged cone (penumbra 0): three's smoothstep and KHR_lights_punctual's square
      // agree there; with a penumbra they differ inside it (see the test's report).
      const spot = new THREE.SpotLight(new THREE.Color(1.0, 0.9, 0.8), 8.0, 6.0, 0.35, CASE.penumbra ?? 0, control === "missing_decay" ? 0 : 2);
      spot.position.set(0.8, 1.4, 1.8);
      spot.target.position.set(-0.1, 0.1, 0);
      scene.add(spot);
      scene.add(spot.target);
    } else {
      scene.add(sun);
    }
    let material;
    if (CASE.kind.startsWith("normal_map_")) {
      if (CASE.kind === "normal_map_tangents") geometry.computeTangents();
      else computeMikkTSpaceTangents(geometry, MikkTSpace);
      const map = normalMap(THREE);
      theirs = new THREE.MeshPhongMaterial({ ...phong, normalMap: map });
      let oursMap = map;
      if (control === "flipped_texture") {
        oursMap = map.clone();
        oursMap.flipY = !map.flipY;
        oursMap.needsUpdate = true;
      }
      if (control === "wrong_tangent_sign") {
        oursGeometry = geometry.clone();
        const t = oursGeometry.attributes.tangent;
        for (let i = 0; i < t.count; i++) t.setW(i, -t.getW(i));
      }
      material = modules.normal_map.createMaterial(THREE, { t0: oursMap });
      modules.normal_map.setParameter(material, "albedo.value", ALBEDO);
    } else {
      theirs = new THREE.MeshPhongMaterial(phong);
      material = modules.phong.createMaterial(THREE, {});
      modules.phong.setParameter(material, "albedo.value", ALBEDO);
    }
    ours = new THREE.Mesh(oursGeometry, material);
    theirs = new THREE.Mesh(geometry, theirs);
  } else if (CASE.kind === "hemisphere") {
    // The lecture's hemisphere ambient (examples/materials/hemisphere.ron) against
    // MeshLambertMaterial under a tilted HemisphereLight plus an AmbientLight: the module
    // fills the node's sky, ground and direction from them (its sceneFeeds).
    const geometry = new THREE.SphereGeometry(1, 96, 48);
    const hemi = new THREE.HemisphereLight(new THREE.Color(0.6, 0.72, 0.95), new THREE.Color(0.25, 0.2, 0.15), 2.0);
    hemi.position.set(0.4, 1.0, 0.3);
    scene.add(hemi);
    scene.add(new THREE.AmbientLight(new THREE.Color(0.1, 0.1, 0.12), 1.0));
    const material = modules.hemisphere.createMaterial(THREE, {});
    modules.hemisphere.setParameter(material, "albedo.value", ALBEDO);
    ours = new THREE.Mesh(geometry, material);
    theirs = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ color: new THREE.Color(...ALBEDO) }));
    if (control === "swapped_hemisphere") {
      // The shadeloom side drawn under the light with sky and ground swapped.
      const swap = () => {
        const sky = hemi.color.clone();
        hemi.color.copy(hemi.groundColor);
        hemi.groundColor.copy(sky);
      };
      swap();
      const a = draw(renderer, scene, camera, ours, size);
      swap();
      const b = draw(renderer, scene, camera, theirs, size);
      check();
      return `${a},${b}`;
    }
  } else if (CASE.kind === "env_reflect") {
    const geometry = new THREE.SphereGeometry(1, 256, 128);
    const sky = equirect(THREE);
    const cube = new THREE.WebGLCubeRenderTarget(64).fromEquirectangularTexture(renderer, sky);
    let oursCube = cube;
    if (control === "flipped_texture") {
      const flipped = sky.clone();
      flipped.flipY = !sky.flipY;
      flipped.needsUpdate = true;
      oursCube = new THREE.WebGLCubeRenderTarget(64).fromEquirectangularTexture(renderer, flipped);
    }
    ours = new THREE.Mesh(geometry, modules.mirror.createMaterial(THREE, { t0: oursCube.texture }));
    theirs = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ envMap: cube.texture }));
  } else {
    throw new Error(`no case ${CASE.kind}`);
  }
  const a = draw(renderer, scene, camera, ours, size);
  const b = draw(renderer, scene, camera, theirs, size);
  check();
  return `${a},${b}`;
}

export async function report(THREE, modules, CASES) {
  await batch(CASES, (CASE) => run(THREE, modules, CASE));
}
