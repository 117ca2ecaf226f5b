//! The wgpu back end's GPU tests, one test binary (each links the whole stack; two binaries
//! cost the CI a second link): the renderer, its pipelines and uploads (`gpu`), and a glTF
//! asset's own material on the GPU (`gltf_material`).

// What both share (the small courtyard environment).
mod support;

#[path = "gltf_material.rs"]
mod gltf_material;
#[path = "gpu.rs"]
mod gpu;
