// WebGL 2 harness for the `webgl2` host. It knows nothing of shadeloom but the reflection JSON:
// attribute names and locations, uniform block names, the frame block's and the material
// block's layouts, and the conventions (OpenGL clip space, counter-clockwise front faces).
// Input: CASES, a list of cases (one page renders them all: a Chromium start costs more than a
// case), each { reflection, vert, frag, width, height, mesh: { <Attribute>: [[...], ...],
// indices }, frame: { <field>: [...], lights: [{ position, color, spot }] }, textures: { <texture
// binding name>: { source, dimension, width, height, format, images: [layer][level] } } }.
// Texture images are base64 texels, rows in the order uploaded (row 0 is t = 0, as in WebGPU),
// layers in GL's face order +X, -X, +Y, -Y, +Z, -Z; `format` is rgba8, srgb8_alpha8 (8-bit) or
// rgba32f / rgba16f (little-endian f32 texels).
// Output: in <pre id="out">, one line per case: its pixels, top row first, as hex RGBA8, or
// "ERROR: ...".
"use strict";
function run(CASE) {
  const r = CASE.reflection;
  const names = r.targets.find((t) => t.target === "glsl-es300");
  if (!names) throw new Error("no glsl-es300 names in the reflection");
  const canvas = document.createElement("canvas");
  canvas.width = CASE.width;
  canvas.height = CASE.height;
  const gl = canvas.getContext("webgl2", { antialias: false, premultipliedAlpha: false, preserveDrawingBuffer: true });
  if (!gl) throw new Error("no WebGL 2 context");
  const shader = (type, text) => {
    const s = gl.createShader(type);
    gl.shaderSource(s, text);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error("compile: " + gl.getShaderInfoLog(s));
    return s;
  };
  const program = gl.createProgram();
  gl.attachShader(program, shader(gl.VERTEX_SHADER, CASE.vert));
  gl.attachShader(program, shader(gl.FRAGMENT_SHADER, CASE.frag));
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error("link: " + gl.getProgramInfoLog(program));
  gl.useProgram(program);

  // Vertex attributes by the reflection's names; the location must be the reflection's too.
  const components = { F32: 1, Vec2: 2, Vec3: 3, Vec4: 4 };
  for (const a of r.vertex_attributes) {
    const entry = names.attributes.find(([location]) => location === a.location);
    const location = gl.getAttribLocation(program, entry[1]);
    if (location !== a.location) throw new Error(`attribute ${entry[1]} at ${location}, reflection says ${a.location}`);
    const data = CASE.mesh[a.attribute];
    if (!data) throw new Error("the mesh lacks " + a.attribute);
    const buffer = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(data.flat()), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(location);
    gl.vertexAttribPointer(location, components[a.ty], gl.FLOAT, false, 0, 0);
  }

  // Uniform blocks: the frame block field by field from the reflection's layout, the material
  // block from its uniforms (defaults brought into their domain, as the reflection says).
  const blocks = [];
  const frame = new Float32Array(r.frame.size / 4);
  for (const f of r.frame.fields) {
    if (f.element && f.element.length) {
      CASE.frame[f.name].forEach((item, i) => {
        for (const e of f.element) frame.set(item[e.name], (f.offset + i * f.stride + e.offset) / 4);
      });
    } else {
      frame.set(CASE.frame[f.name], f.offset / 4);
    }
  }
  blocks.push([0, frame]);
  if (r.uniforms.length) {
    const material = new Float32Array(Math.ceil(r.uniform_size / 16) * 4);
    for (const u of r.uniforms) {
      let v = u.default.slice();
      if (u.domain.unit_vector) {
        const len = Math.hypot(...v);
        v = len > 0 && isFinite(len) ? v.map((x) => x / len) : u.domain.unit_vector.fallback;
      } else if (u.domain.range) {
        v = v.map((x) => Math.min(Math.max(x, u.domain.range.min), u.domain.range.max));
      }
      const mat3 = u.ty.Value === "Mat3";
      v.forEach((x, i) => {
        const at = mat3 ? Math.floor(i / 3) * 4 + (i % 3) : i;
        material[u.offset / 4 + at] = x;
      });
    }
    blocks.push([1, material]);
  }
  for (const [group, data] of blocks) {
    const slot = names.bindings.find((b) => b.group === group && b.binding === 0);
    const index = gl.getUniformBlockIndex(program, slot.name);
    if (index === gl.INVALID_INDEX) throw new Error("no uniform block " + slot.name);
    gl.uniformBlockBinding(program, index, group);
    const buffer = gl.createBuffer();
    gl.bindBuffer(gl.UNIFORM_BUFFER, buffer);
    gl.bufferData(gl.UNIFORM_BUFFER, data, gl.STATIC_DRAW);
    gl.bindBufferBase(gl.UNIFORM_BUFFER, group, buffer);
  }

  // Textures: each texture binding of the reflection, its combined sampler by the reflection's
  // GLSL name, its sampler state from the reflection's `sampling` entry. Every uploaded level is
  // used (TEXTURE_MAX_LEVEL), so explicit-LOD lookups read the uploaded chain.
  const wrap = { repeat: gl.REPEAT, clamp_to_edge: gl.CLAMP_TO_EDGE, mirror_repeat: gl.MIRRORED_REPEAT };
  let unit = 0;
  for (const b of r.bindings) {
    if (b.kind.type !== "texture") continue;
    const desc = b.kind.texture;
    const sampling = r.sampling.find((s) => s.texture === b.name);
    if (!sampling) throw new Error("no sampling entry for " + b.name);
    const slot = names.bindings.find((n) => n.group === b.group && n.binding === b.binding);
    const data = CASE.textures[b.name];
    if (!data) throw new Error("no texels for " + b.name);
    if (data.source !== desc.source || data.dimension !== desc.dimension) {
      throw new Error(`${b.name}: texels of ${data.source} (${data.dimension}), reflection wants ${desc.source} (${desc.dimension})`);
    }
    const srgb = sampling.color_space === "srgb";
    if ((data.format === "srgb8_alpha8") !== srgb) throw new Error(`${b.name}: ${data.format} texels, reflection says ${sampling.color_space}`);
    const float = data.format === "rgba32f" || data.format === "rgba16f";
    if (data.format === "rgba32f" && !gl.getExtension("OES_texture_float_linear")) throw new Error("RGBA32F cannot filter here");
    const internal = { rgba8: gl.RGBA8, srgb8_alpha8: gl.SRGB8_ALPHA8, rgba32f: gl.RGBA32F, rgba16f: gl.RGBA16F }[data.format];
    const cube = desc.dimension === "cube";
    const target = cube ? gl.TEXTURE_CUBE_MAP : gl.TEXTURE_2D;
    const texture = gl.createTexture();
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(target, texture);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    data.images.forEach((levels, layer) => {
      levels.forEach((b64, level) => {
        const raw = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
        const texels = float ? new Float32Array(raw.buffer) : raw;
        const w = Math.max(data.width >> level, 1);
        const h = Math.max(data.height >> level, 1);
        const face = cube ? gl.TEXTURE_CUBE_MAP_POSITIVE_X + layer : gl.TEXTURE_2D;
        gl.texImage2D(face, level, internal, w, h, 0, gl.RGBA, float ? gl.FLOAT : gl.UNSIGNED_BYTE, texels);
      });
    });
    gl.texParameteri(target, gl.TEXTURE_MAX_LEVEL, data.images[0].length - 1);
    if (sampling.filter !== "linear") throw new Error("unknown filter " + sampling.filter);
    gl.texParameteri(target, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(target, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
    const mode = wrap[sampling.address_mode];
    if (mode === undefined) throw new Error("unknown address mode " + sampling.address_mode);
    for (const p of [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T, gl.TEXTURE_WRAP_R]) gl.texParameteri(target, p, mode);
    const location = gl.getUniformLocation(program, slot.name);
    if (location === null) throw new Error("no sampler uniform " + slot.name);
    gl.uniform1i(location, unit);
    unit += 1;
  }

  const indices = gl.createBuffer();
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, indices);
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint16Array(CASE.mesh.indices), gl.STATIC_DRAW);
  gl.viewport(0, 0, CASE.width, CASE.height);
  gl.clearColor(1, 0, 1, 1);
  gl.clear(gl.COLOR_BUFFER_BIT);
  // The host's conventions: counter-clockwise front faces, back faces culled.
  gl.enable(gl.CULL_FACE);
  gl.cullFace(gl.BACK);
  gl.frontFace(gl.CCW);
  gl.drawElements(gl.TRIANGLES, CASE.mesh.indices.length, gl.UNSIGNED_SHORT, 0);
  const err = gl.getError();
  if (err !== gl.NO_ERROR) throw new Error("GL error " + err);
  const pixels = new Uint8Array(CASE.width * CASE.height * 4);
  gl.readPixels(0, 0, CASE.width, CASE.height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  // Chromium keeps at most 16 live WebGL contexts; the next case gets a fresh one.
  gl.getExtension("WEBGL_lose_context")?.loseContext();
  // GL's rows start at the bottom; the report starts at the top like the wgpu image.
  let hex = "";
  for (let y = CASE.height - 1; y >= 0; y--) {
    for (let i = y * CASE.width * 4; i < (y + 1) * CASE.width * 4; i++) {
      hex += pixels[i].toString(16).padStart(2, "0");
    }
  }
  return hex;
}
document.getElementById("out").textContent = CASES.map((CASE) => {
  try {
    return run(CASE);
  } catch (e) {
    return "ERROR: " + e.message;
  }
}).join("\n");
