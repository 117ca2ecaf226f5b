//! The device, uploads (textures, meshes), offscreen targets, drawing and readback.

use crate::error::RenderError;
use crate::frame::FrameUniform;
use shadeloom_assets::MeshData;
use shadeloom_assets::texture::{Texels, TextureData, linear_to_srgb8, srgb8_to_linear};
use shadeloom_assets::{MeshError, MeshProblem};
use shadeloom_core::{Attribute, FilterMode, SamplerState, TextureDimension, WrapMode};
use std::sync::{Arc, Mutex};
use wgpu::util::DeviceExt;

/// Offscreen color formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TargetFormat {
    /// 8-bit sRGB: the fragment's linear output is encoded by the hardware; PNG output.
    Rgba8UnormSrgb,
    /// Half float, linear; EXR output and NaN / Inf checks.
    Rgba16Float,
    /// Full float, linear; used by the reference-comparison harness.
    Rgba32Float,
}

impl TargetFormat {
    pub fn wgpu(self) -> wgpu::TextureFormat {
        match self {
            TargetFormat::Rgba8UnormSrgb => wgpu::TextureFormat::Rgba8UnormSrgb,
            TargetFormat::Rgba16Float => wgpu::TextureFormat::Rgba16Float,
            TargetFormat::Rgba32Float => wgpu::TextureFormat::Rgba32Float,
        }
    }

    pub fn bytes_per_pixel(self) -> u32 {
        match self {
            TargetFormat::Rgba8UnormSrgb => 4,
            TargetFormat::Rgba16Float => 8,
            TargetFormat::Rgba32Float => 16,
        }
    }
}

pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// A texture on the GPU with a view of its whole mip chain (2D or cube).
#[derive(Debug, Clone)]
pub struct GpuTexture {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    pub dimension: TextureDimension,
    pub format: wgpu::TextureFormat,
    pub mip_levels: u32,
}

/// A mesh on the GPU: one vertex buffer per attribute it has, and a 32-bit index buffer.
#[derive(Debug, Clone)]
pub struct GpuMesh {
    pub name: String,
    buffers: Vec<(Attribute, wgpu::Buffer)>,
    index_buffer: wgpu::Buffer,
    index_count: u32,
}

impl GpuMesh {
    pub fn attributes(&self) -> Vec<Attribute> {
        self.buffers.iter().map(|(a, _)| *a).collect()
    }

    pub fn buffer(&self, attribute: Attribute) -> Option<&wgpu::Buffer> {
        self.buffers
            .iter()
            .find(|(a, _)| *a == attribute)
            .map(|(_, b)| b)
    }

    pub fn index_count(&self) -> u32 {
        self.index_count
    }
}

/// An offscreen color target with a depth buffer.
#[derive(Debug, Clone)]
pub struct RenderTarget {
    pub color: wgpu::Texture,
    pub color_view: wgpu::TextureView,
    pub depth_view: wgpu::TextureView,
    pub width: u32,
    pub height: u32,
    pub format: TargetFormat,
}

/// Pixels read back from a target, rows top first.
#[derive(Debug, Clone)]
pub enum Readback {
    /// The sRGB-encoded bytes of an [`TargetFormat::Rgba8UnormSrgb`] target.
    Srgb8(image::RgbaImage),
    /// Linear values of a float target.
    Float(image::Rgba32FImage),
}

impl Readback {
    pub fn width(&self) -> u32 {
        match self {
            Readback::Srgb8(i) => i.width(),
            Readback::Float(i) => i.width(),
        }
    }

    pub fn height(&self) -> u32 {
        match self {
            Readback::Srgb8(i) => i.height(),
            Readback::Float(i) => i.height(),
        }
    }

    /// sRGB-encoded 8-bit pixels (float values are clamped to [0, 1] and encoded).
    pub fn to_srgb8(&self) -> image::RgbaImage {
        match self {
            Readback::Srgb8(i) => i.clone(),
            Readback::Float(f) => image::RgbaImage::from_fn(f.width(), f.height(), |x, y| {
                let p = f.get_pixel(x, y).0;
                image::Rgba([
                    linear_to_srgb8(p[0]),
                    linear_to_srgb8(p[1]),
                    linear_to_srgb8(p[2]),
                    (p[3].clamp(0.0, 1.0) * 255.0).round() as u8,
                ])
            }),
        }
    }

    /// Linear float pixels (8-bit data is sRGB decoded).
    pub fn to_linear_f32(&self) -> image::Rgba32FImage {
        match self {
            Readback::Float(f) => f.clone(),
            Readback::Srgb8(i) => image::Rgba32FImage::from_fn(i.width(), i.height(), |x, y| {
                let p = i.get_pixel(x, y).0;
                image::Rgba([
                    srgb8_to_linear(p[0]),
                    srgb8_to_linear(p[1]),
                    srgb8_to_linear(p[2]),
                    f32::from(p[3]) / 255.0,
                ])
            }),
        }
    }

    /// Number of pixels with a NaN or infinite channel (always 0 for 8-bit data).
    pub fn non_finite_count(&self) -> usize {
        match self {
            Readback::Srgb8(_) => 0,
            Readback::Float(f) => f
                .pixels()
                .filter(|p| p.0.iter().any(|c| !c.is_finite()))
                .count(),
        }
    }

    /// Writes PNG (8-bit sRGB) or EXR (32-bit float, linear) by the extension of `path`.
    pub fn save(&self, path: &std::path::Path) -> Result<(), RenderError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        let write_err = |message: String| RenderError::Write {
            path: path.to_path_buf(),
            message,
        };
        match ext.as_str() {
            "png" => self
                .to_srgb8()
                .save_with_format(path, image::ImageFormat::Png)
                .map_err(|e| write_err(e.to_string())),
            "exr" => self
                .to_linear_f32()
                .save_with_format(path, image::ImageFormat::OpenExr)
                .map_err(|e| write_err(e.to_string())),
            other => Err(write_err(format!(
                "unknown image extension `{other}` (use .png or .exr)"
            ))),
        }
    }
}

/// One draw: a material on a mesh with a frame block into a target, as
/// [`Renderer::render`] takes it and [`crate::timing`] repeats it.
pub struct Draw<'a, M: Drawable> {
    pub material: &'a M,
    pub mesh: &'a GpuMesh,
    pub frame: &'a FrameUniform,
    pub target: &'a RenderTarget,
}

/// The wgpu device and queue plus the shared frame block.
pub struct Renderer {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub(crate) frame_layout: wgpu::BindGroupLayout,
    frame_buffer: wgpu::Buffer,
    frame_bind_group: wgpu::BindGroup,
    float32_filterable: bool,
    /// The device was opened with `TIMESTAMP_QUERY` (see [`crate::timing`]).
    pub(crate) timestamp_query: bool,
    uncaptured: Arc<Mutex<Vec<String>>>,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("adapter", &self.adapter.get_info())
            .finish_non_exhaustive()
    }
}

/// A renderer for tests: `None` when the machine has no adapter, but with the environment
/// variable `CI=true` a missing adapter panics, so CI never skips GPU tests silently.
pub fn test_renderer() -> Option<Renderer> {
    match Renderer::new() {
        Ok(r) => Some(r),
        Err(e) => {
            if std::env::var("CI").is_ok_and(|v| v == "true") {
                panic!("CI=true but no GPU adapter is usable: {e}");
            }
            eprintln!("skipping GPU test: {e}");
            None
        }
    }
}

impl Renderer {
    /// Opens an adapter: `WGPU_BACKEND` if set, else the primary backends (Vulkan, Metal,
    /// DX12; lavapipe here), then GL as a fallback (Mesa's llvmpipe through EGL also works).
    /// Mesa's Vulkan driver prints `XDG_RUNTIME_DIR is invalid` to stderr when that variable is
    /// unset; it is harmless. Instance flags drop `DEBUG` and `VALIDATION`: the Vulkan
    /// validation layer on Debian misreports naga's SPIR-V, while wgpu's own validation stays on.
    pub fn new() -> Result<Self, RenderError> {
        let tries = match wgpu::Backends::from_env() {
            Some(b) => vec![b],
            None => vec![wgpu::Backends::PRIMARY, wgpu::Backends::GL],
        };
        let mut found = None;
        for backends in tries {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
            desc.backends = backends;
            desc.flags
                .remove(wgpu::InstanceFlags::DEBUG | wgpu::InstanceFlags::VALIDATION);
            let instance = wgpu::Instance::new(desc);
            let adapter =
                pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::HighPerformance,
                    force_fallback_adapter: false,
                    compatible_surface: None,
                    ..Default::default()
                }));
            if let Ok(adapter) = adapter {
                found = Some((instance, adapter));
                break;
            }
        }
        let (instance, adapter) = found.ok_or(RenderError::NoAdapter)?;
        let float32_filterable = adapter
            .features()
            .contains(wgpu::Features::FLOAT32_FILTERABLE);
        let mut required_features = wgpu::Features::empty();
        if float32_filterable {
            required_features |= wgpu::Features::FLOAT32_FILTERABLE;
        }
        let timestamp_query = adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        if timestamp_query {
            required_features |= wgpu::Features::TIMESTAMP_QUERY;
        }
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shadeloom"),
            required_features,
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device {
            adapter: info.name.clone(),
            message: e.to_string(),
        })?;
        // Errors outside an error scope would otherwise panic inside wgpu; keep them for the
        // next scoped operation to report.
        let uncaptured = Arc::new(Mutex::new(Vec::new()));
        let sink = uncaptured.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(e.to_string());
            }
        }));
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: std::num::NonZeroU64::new(
                        shadeloom_core::reflect::FRAME_SIZE,
                    ),
                },
                count: None,
            }],
        });
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame"),
            size: shadeloom_core::reflect::FRAME_SIZE,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &frame_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: frame_buffer.as_entire_binding(),
            }],
        });
        Ok(Renderer {
            instance,
            adapter,
            device,
            queue,
            frame_layout,
            frame_buffer,
            frame_bind_group,
            float32_filterable,
            timestamp_query,
            uncaptured,
        })
    }

    pub fn adapter_info(&self) -> wgpu::AdapterInfo {
        self.adapter.get_info()
    }

    /// The format float textures are uploaded in: `Rgba32Float` where the device filters it
    /// (lavapipe does), else `Rgba16Float`.
    pub fn float_texture_format(&self) -> wgpu::TextureFormat {
        if self.float32_filterable {
            wgpu::TextureFormat::Rgba32Float
        } else {
            wgpu::TextureFormat::Rgba16Float
        }
    }

    /// Runs `f` inside validation and out-of-memory error scopes and turns whatever wgpu
    /// reports (including earlier uncaptured errors) into [`RenderError::Gpu`].
    pub(crate) fn scoped<T>(&self, context: &str, f: impl FnOnce() -> T) -> Result<T, RenderError> {
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = f();
        let v = pollster::block_on(validation.pop());
        let o = pollster::block_on(oom.pop());
        if let Some(e) = v.or(o) {
            return Err(RenderError::gpu(context, error_text(&e)));
        }
        if let Ok(mut pending) = self.uncaptured.lock()
            && !pending.is_empty()
        {
            let message = pending.join("; ");
            pending.clear();
            return Err(RenderError::gpu(context, message));
        }
        Ok(value)
    }

    /// Waits until the GPU has finished all submitted work.
    pub fn wait(&self) -> Result<(), RenderError> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| RenderError::gpu("waiting for the GPU", e))
    }

    /// Uploads a 2D texture or cube map with every level it carries.
    pub fn upload_texture(
        &self,
        data: &TextureData,
        label: &str,
    ) -> Result<GpuTexture, RenderError> {
        let max = self.device.limits().max_texture_dimension_2d;
        if data.width > max || data.height > max {
            return Err(RenderError::gpu(
                format!("uploading texture `{label}`"),
                format!(
                    "{}x{} exceeds the device limit {max}",
                    data.width, data.height
                ),
            ));
        }
        // Borrowed where the layout already is the texture's (a copy of an 8192 x 4096 float
        // environment is 715 MB more at the peak, next to wgpu's staging copy).
        let (format, bytes): (_, std::borrow::Cow<[u8]>) = match &data.texels {
            Texels::Unorm8(v) => (
                if data.srgb {
                    wgpu::TextureFormat::Rgba8UnormSrgb
                } else {
                    wgpu::TextureFormat::Rgba8Unorm
                },
                v.as_slice().into(),
            ),
            Texels::Float(v) => {
                let format = self.float_texture_format();
                let bytes = if format == wgpu::TextureFormat::Rgba32Float {
                    bytemuck::cast_slice::<f32, u8>(v).into()
                } else {
                    v.iter()
                        .flat_map(|x| half::f16::from_f32(*x).to_le_bytes())
                        .collect::<Vec<u8>>()
                        .into()
                };
                (format, bytes)
            }
        };
        let dimension = data.dimension();
        self.scoped(&format!("uploading texture `{label}`"), || {
            let texture = self.device.create_texture_with_data(
                &self.queue,
                &wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: data.width,
                        height: data.height,
                        depth_or_array_layers: data.layers,
                    },
                    mip_level_count: data.mip_levels,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::TEXTURE_BINDING
                        | wgpu::TextureUsages::COPY_DST
                        | wgpu::TextureUsages::COPY_SRC,
                    view_formats: &[],
                },
                wgpu::util::TextureDataOrder::LayerMajor,
                &bytes,
            );
            let view = texture.create_view(&wgpu::TextureViewDescriptor {
                label: Some(label),
                dimension: Some(match dimension {
                    TextureDimension::D2 => wgpu::TextureViewDimension::D2,
                    TextureDimension::Cube => wgpu::TextureViewDimension::Cube,
                }),
                ..Default::default()
            });
            GpuTexture {
                texture,
                view,
                dimension,
                format,
                mip_levels: data.mip_levels,
            }
        })
    }

    /// The sampler for `state` (core's [`SamplerState::for_texture`] decides it).
    pub fn sampler(&self, state: SamplerState) -> wgpu::Sampler {
        let wrap = match state.wrap {
            WrapMode::Repeat => wgpu::AddressMode::Repeat,
            WrapMode::ClampToEdge => wgpu::AddressMode::ClampToEdge,
            WrapMode::MirrorRepeat => wgpu::AddressMode::MirrorRepeat,
        };
        let filter = |f: FilterMode| match f {
            FilterMode::Nearest => wgpu::FilterMode::Nearest,
            FilterMode::Linear => wgpu::FilterMode::Linear,
        };
        self.device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("material sampler"),
            address_mode_u: wrap,
            address_mode_v: wrap,
            address_mode_w: wrap,
            mag_filter: filter(state.mag_filter),
            min_filter: filter(state.min_filter),
            mipmap_filter: match state.mipmap_filter {
                FilterMode::Nearest => wgpu::MipmapFilterMode::Nearest,
                FilterMode::Linear => wgpu::MipmapFilterMode::Linear,
            },
            ..Default::default()
        })
    }

    /// Uploads a mesh after validating it.
    pub fn upload_mesh(&self, mesh: &MeshData) -> Result<GpuMesh, RenderError> {
        mesh.validate_drawable()?;
        if mesh.indices.len() > u32::MAX as usize {
            return Err(MeshError::Invalid {
                mesh: mesh.name.clone(),
                problem: MeshProblem::TooManyIndices(mesh.indices.len()),
            }
            .into());
        }
        self.scoped(&format!("uploading mesh `{}`", mesh.name), || {
            let make = |label: &str, bytes: &[u8], usage| {
                self.device
                    .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some(label),
                        contents: bytes,
                        usage,
                    })
            };
            let v = wgpu::BufferUsages::VERTEX;
            let mut buffers = vec![(
                Attribute::Position,
                make("position", bytemuck::cast_slice(&mesh.positions), v),
            )];
            let normals = mesh.upload_normals();
            let optional: [(Attribute, Option<&[u8]>); 6] = [
                (
                    Attribute::Normal,
                    normals.as_deref().map(bytemuck::cast_slice),
                ),
                (
                    Attribute::Tangent,
                    mesh.tangents.as_deref().map(bytemuck::cast_slice),
                ),
                (
                    Attribute::Uv0,
                    mesh.uv0.as_deref().map(bytemuck::cast_slice),
                ),
                (
                    Attribute::Uv1,
                    mesh.uv1.as_deref().map(bytemuck::cast_slice),
                ),
                (
                    Attribute::Color,
                    mesh.colors.as_deref().map(bytemuck::cast_slice),
                ),
                (
                    Attribute::Occlusion,
                    mesh.occlusion.as_deref().map(bytemuck::cast_slice),
                ),
            ];
            for (attribute, bytes) in optional {
                if let Some(bytes) = bytes {
                    buffers.push((attribute, make(attribute.ident(), bytes, v)));
                }
            }
            GpuMesh {
                name: mesh.name.clone(),
                buffers,
                index_buffer: make(
                    "indices",
                    bytemuck::cast_slice(&mesh.indices),
                    wgpu::BufferUsages::INDEX,
                ),
                index_count: mesh.indices.len() as u32,
            }
        })
    }

    /// An offscreen target of `width` x `height` with a `Depth32Float` depth buffer.
    pub fn create_target(
        &self,
        width: u32,
        height: u32,
        format: TargetFormat,
    ) -> Result<RenderTarget, RenderError> {
        let max = self.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::TargetSize { width, height, max });
        }
        self.scoped("creating the render target", || {
            let size = wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            };
            let color = self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("target color"),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: format.wgpu(),
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
            let depth = self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("target depth"),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: DEPTH_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            });
            RenderTarget {
                color_view: color.create_view(&Default::default()),
                depth_view: depth.create_view(&Default::default()),
                color,
                width,
                height,
                format,
            }
        })
    }

    /// Draws `mesh` with `material` into `target`, cleared to `clear` (linear RGBA) first.
    /// Submits without waiting; [`Renderer::read_target`] or [`Renderer::wait`] wait.
    pub fn render(
        &self,
        material: &impl Drawable,
        mesh: &GpuMesh,
        frame: &FrameUniform,
        target: &RenderTarget,
        clear: [f64; 4],
    ) -> Result<(), RenderError> {
        let draw = Draw {
            material,
            mesh,
            frame,
            target,
        };
        self.render_with_timestamps(&draw, clear, None)
    }

    /// [`Renderer::render`] with the pass's timestamps written where `timestamps` says
    /// ([`crate::timing`]).
    pub(crate) fn render_with_timestamps<M: Drawable>(
        &self,
        &Draw {
            material,
            mesh,
            frame,
            target,
        }: &Draw<'_, M>,
        clear: [f64; 4],
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> Result<(), RenderError> {
        let buffers = material.vertex_buffers_for(mesh)?;
        let pipeline = material.pipeline_for(self, target.format)?;
        self.scoped(
            &format!(
                "drawing `{}` with material `{}`",
                mesh.name,
                material.name()
            ),
            || {
                self.queue
                    .write_buffer(&self.frame_buffer, 0, &frame.to_bytes());
                let mut encoder =
                    self.device
                        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                            label: Some("draw"),
                        });
                {
                    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: Some("draw"),
                        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                            view: &target.color_view,
                            depth_slice: None,
                            resolve_target: None,
                            ops: wgpu::Operations {
                                load: wgpu::LoadOp::Clear(wgpu::Color {
                                    r: clear[0],
                                    g: clear[1],
                                    b: clear[2],
                                    a: clear[3],
                                }),
                                store: wgpu::StoreOp::Store,
                            },
                        })],
                        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                            view: &target.depth_view,
                            depth_ops: Some(wgpu::Operations {
                                load: wgpu::LoadOp::Clear(1.0),
                                store: wgpu::StoreOp::Store,
                            }),
                            stencil_ops: None,
                        }),
                        timestamp_writes: timestamps,
                        occlusion_query_set: None,
                        multiview_mask: None,
                    });
                    pass.set_pipeline(&pipeline);
                    pass.set_bind_group(0, &self.frame_bind_group, &[]);
                    if let Some(group) = material.bind_group() {
                        pass.set_bind_group(1, group, &[]);
                    }
                    for (slot, buffer) in buffers.iter().enumerate() {
                        pass.set_vertex_buffer(slot as u32, buffer.slice(..));
                    }
                    pass.set_index_buffer(mesh.index_buffer.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..mesh.index_count, 0, 0..1);
                }
                self.queue.submit([encoder.finish()]);
            },
        )
    }
}

fn error_text(e: &wgpu::Error) -> String {
    // The Display of a wgpu error is terse; its source chain carries the useful part (e.g. the
    // naga diagnostic of a shader that fails to compile).
    let mut text = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        let s_text = s.to_string();
        if !text.contains(&s_text) {
            text.push_str(": ");
            text.push_str(&s_text);
        }
        source = s.source();
    }
    text
}

/// What [`Renderer::render`] draws with (a [`crate::GpuMaterial`]): the renderer knows only
/// this interface, so the material module depends on the renderer and not the other way round.
pub trait Drawable {
    fn name(&self) -> &str;
    /// The render pipeline for a target format.
    fn pipeline_for(
        &self,
        renderer: &Renderer,
        format: TargetFormat,
    ) -> Result<wgpu::RenderPipeline, RenderError>;
    /// The material's bind group (group 1), if it has bindings.
    fn bind_group(&self) -> Option<&wgpu::BindGroup>;
    /// The mesh's vertex buffers in pipeline slot order.
    fn vertex_buffers_for<'m>(
        &self,
        mesh: &'m GpuMesh,
    ) -> Result<Vec<&'m wgpu::Buffer>, RenderError>;
}
