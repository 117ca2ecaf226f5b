//! shadeloom-wgpu: a compiled material and its [`Reflection`](shadeloom_core::Reflection) in,
//! pixels out, headless (lavapipe here, any Vulkan / GL / Metal / DX12 GPU elsewhere).
//!
//! The back end holds no graph logic: it binds what the reflection lists, following core's
//! fixed interface (group 0 = the frame block written from [`FrameUniform`]; group 1 = the
//! material uniform block, then each texture followed by its sampler; one vertex buffer per
//! attribute at the reflected locations; `vs_main` / `fs_main`).
//!
//! ```no_run
//! use shadeloom_wgpu::*;
//! # fn demo(compiled: &shadeloom_core::CompiledMaterial) -> Result<(), RenderError> {
//! let renderer = Renderer::new()?;
//! let mesh = renderer.upload_mesh(&shadeloom_assets::MeshData::builtin("sphere")?)?;
//! let mut resources = TextureResources::new("."); // textures relative to the material file
//! let mut material = GpuMaterial::from_compiled(&renderer, compiled, &mut resources)?;
//! material.set_param("tint.value", &[1.0, 0.2, 0.2])?; // no recompilation
//! let target = renderer.create_target(256, 256, TargetFormat::Rgba8UnormSrgb)?;
//! let frame = FrameUniform::new(&Scene::default(), 1.0)?;
//! renderer.render(&material, &mesh, &frame, &target, [0.0, 0.0, 0.0, 1.0])?;
//! renderer.read_target(&target)?.save("out.png".as_ref())?;
//! # Ok(()) }
//! ```
//!
//! Modules:
//! * [`renderer`]: device (lavapipe found without configuration; `WGPU_BACKEND` honoured),
//!   uploads, offscreen `Rgba8UnormSrgb` / `Rgba16Float` / `Rgba32Float` targets with depth,
//!   readback (256-byte row padding removed), PNG / EXR writing; [`test_renderer`] for tests.
//! * [`material`]: pipelines and bind groups from the reflection; [`TextureResources`] resolves
//!   texture sources (files, `@` roles and patterns).
//! * [`gltf_material`]: a glTF asset's own material (read by `shadeloom_assets`) uploaded:
//!   `@mesh.*` textures with their samplers, factors and texture parameters as uniform values.
//! * [`env`](mod@env): the scene environment (`@environment`, `@irradiance`, `@specular`).
//! * [`frame`]: camera, lights and the frame block.
//! * [`surface`]: presenting to a window (a swap chain, the scene target, a text overlay
//!   composited over it, and screenshots of exactly what the window shows).
//! * [`timing`]: GPU time of repeated draws from timestamp queries (host wall-clock only where
//!   the device has none, labelled [`Clock::HostWallClock`]).
//! * [`harness`]: renders a material with analytically known per-pixel inputs and compares it
//!   with a CPU reference, pixel by pixel — the GPU-vs-CPU test harness for techniques.
//!
//! Texture data and meshes come from `shadeloom_assets` (files, patterns, mips, cube resampling,
//! the one mesh type); this crate only uploads and draws them.
//!
//! Errors are typed ([`RenderError`], [`TextureSourceError`], and the assets crate's
//! `TextureError` and `MeshError` they wrap) and name the binding and file at fault; wgpu
//! validation errors are captured in error scopes and returned, not panicked.

/// The wgpu this back end is built on, for callers that name its types (texture formats,
/// features) without depending on a matching version themselves.
pub use wgpu;

pub mod env;
pub mod error;
pub mod frame;
pub mod gltf_material;
pub mod harness;
pub mod material;
mod readback;
pub mod renderer;
pub mod surface;
pub mod timing;

pub use env::{Environment, EnvironmentMaps, EnvironmentOptions};
pub use error::{ComparisonError, RenderError, TextureSourceError};
pub use frame::{Camera, FrameUniform, Light, LightUniform, Projection, Scene};
pub use gltf_material::GltfMaterialUpload;
pub use material::{GpuMaterial, TextureResources};
pub use renderer::{
    Draw, Drawable, GpuMesh, GpuTexture, Readback, RenderTarget, Renderer, TargetFormat,
    test_renderer,
};
pub use surface::WindowSurface;
pub use timing::{Clock, DrawTiming};
