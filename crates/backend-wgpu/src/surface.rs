//! Presenting to a window: the material is drawn (by [`Renderer::render`]) into an offscreen
//! scene target, then one composite pass lays an RGBA overlay image (text, panels) over it into
//! the swap-chain texture. The same pass can write into an offscreen target and read it back,
//! so a screenshot is exactly the picture the window was given.
//!
//! The caller owns the window: anything that converts into a [`wgpu::SurfaceTarget`]
//! (a winit `Arc<Window>`, for instance) is accepted, so the back end depends on no windowing
//! crate.

use crate::error::RenderError;
use crate::renderer::{DEPTH_FORMAT, RenderTarget, Renderer, TargetFormat};

/// The composite pass: one full-screen triangle; `mix(scene, overlay, overlay.a)` in linear
/// light (both textures are sRGB, so sampling decodes and the target encodes).
const COMPOSITE_WGSL: &str = "
@group(0) @binding(0) var scene_texture: texture_2d<f32>;
@group(0) @binding(1) var overlay_texture: texture_2d<f32>;

struct VertexOut {
    @builtin(position) position: vec4<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOut {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    var out: VertexOut;
    out.position = vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let texel = vec2<i32>(in.position.xy);
    let scene = textureLoad(scene_texture, texel, 0);
    let overlay = textureLoad(overlay_texture, texel, 0);
    return vec4<f32>(mix(scene.rgb, overlay.rgb, overlay.a), 1.0);
}
";

/// A window's swap chain with its scene target, overlay texture and composite pipelines.
pub struct WindowSurface {
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// The format the composite pass writes (the sRGB view of the swap-chain format).
    view_format: wgpu::TextureFormat,
    scene: RenderTarget,
    overlay: wgpu::Texture,
    layout: wgpu::BindGroupLayout,
    bind_group: wgpu::BindGroup,
    module: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    pipelines: Vec<(wgpu::TextureFormat, wgpu::RenderPipeline)>,
}

impl std::fmt::Debug for WindowSurface {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WindowSurface")
            .field("format", &self.config.format)
            .field("size", &(self.config.width, self.config.height))
            .finish_non_exhaustive()
    }
}

impl WindowSurface {
    /// Creates the surface on the renderer's instance and configures it at `width` x `height`
    /// (clamped to at least 1). Fails when the adapter cannot present to `window`.
    pub fn new(
        renderer: &Renderer,
        window: impl Into<wgpu::SurfaceTarget<'static>>,
        width: u32,
        height: u32,
    ) -> Result<Self, RenderError> {
        let surface = renderer
            .instance
            .create_surface(window)
            .map_err(|e| RenderError::gpu("creating the window surface", e))?;
        let (width, height) = (width.max(1), height.max(1));
        let mut config = surface
            .get_default_config(&renderer.adapter, width, height)
            .ok_or_else(|| {
                RenderError::gpu(
                    "creating the window surface",
                    format!(
                        "adapter `{}` cannot present to this window",
                        renderer.adapter_info().name
                    ),
                )
            })?;
        let caps = surface.get_capabilities(&renderer.adapter);
        // An sRGB swap chain when offered; otherwise the sRGB view of a linear one, so the
        // composite always writes linear values that the hardware encodes.
        if let Some(srgb) = caps.formats.iter().find(|f| f.is_srgb()) {
            config.format = *srgb;
        }
        let view_format = config.format.add_srgb_suffix();
        if view_format != config.format {
            config.view_formats = vec![view_format];
        }
        // Fifo waits for presentation; with no compositor (Xvfb) Mailbox / Immediate keep a
        // redraw from blocking when they exist.
        config.present_mode = [wgpu::PresentMode::Mailbox, wgpu::PresentMode::Immediate]
            .into_iter()
            .find(|m| caps.present_modes.contains(m))
            .unwrap_or(wgpu::PresentMode::Fifo);
        let device = &renderer.device;
        let (layout, module, pipeline_layout) =
            renderer.scoped("creating the composite pass", || {
                let entry = |binding| wgpu::BindGroupLayoutEntry {
                    binding,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                };
                let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: Some("composite"),
                    entries: &[entry(0), entry(1)],
                });
                let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some("composite"),
                    source: wgpu::ShaderSource::Wgsl(COMPOSITE_WGSL.into()),
                });
                let pipeline_layout =
                    device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                        label: Some("composite"),
                        bind_group_layouts: &[Some(&layout)],
                        immediate_size: 0,
                    });
                (layout, module, pipeline_layout)
            })?;
        let (scene, overlay, bind_group) = Self::size_dependent(renderer, &layout, width, height)?;
        renderer.scoped("configuring the window surface", || {
            surface.configure(device, &config)
        })?;
        Ok(WindowSurface {
            surface,
            config,
            view_format,
            scene,
            overlay,
            layout,
            bind_group,
            module,
            pipeline_layout,
            pipelines: Vec::new(),
        })
    }

    /// The current size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// The swap-chain format and present mode chosen.
    pub fn format(&self) -> (wgpu::TextureFormat, wgpu::PresentMode) {
        (self.config.format, self.config.present_mode)
    }

    /// Where to draw the material before [`WindowSurface::present`]: an `Rgba8UnormSrgb`
    /// target of the window's size with depth.
    pub fn scene_target(&self) -> &RenderTarget {
        &self.scene
    }

    /// Clears the scene target to `clear` (linear RGBA): the picture when there is no material
    /// to draw.
    pub fn clear_scene(&self, renderer: &Renderer, clear: [f64; 4]) -> Result<(), RenderError> {
        renderer.scoped("clearing the scene", || {
            let mut encoder =
                renderer
                    .device
                    .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                        label: Some("clear"),
                    });
            let [r, g, b, a] = clear;
            color_pass(
                &mut encoder,
                &self.scene.color_view,
                wgpu::Color { r, g, b, a },
            );
            renderer.queue.submit([encoder.finish()]);
        })
    }

    /// Follows a window resize (sizes are clamped to at least 1).
    pub fn resize(
        &mut self,
        renderer: &Renderer,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        let (width, height) = (width.max(1), height.max(1));
        if (width, height) == self.size() {
            return Ok(());
        }
        let (scene, overlay, bind_group) =
            Self::size_dependent(renderer, &self.layout, width, height)?;
        self.scene = scene;
        self.overlay = overlay;
        self.bind_group = bind_group;
        self.config.width = width;
        self.config.height = height;
        renderer.scoped("configuring the window surface", || {
            self.surface.configure(&renderer.device, &self.config)
        })
    }

    /// Composites the scene target and `overlay` (sRGB RGBA, straight alpha, the window's size)
    /// into the next swap-chain texture and presents it. A surface that went out of date is
    /// reconfigured and the frame skipped (`Ok(false)`); the caller redraws.
    pub fn present(
        &mut self,
        renderer: &Renderer,
        overlay: &image::RgbaImage,
    ) -> Result<bool, RenderError> {
        self.upload_overlay(renderer, overlay)?;
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                renderer.scoped("reconfiguring the window surface", || {
                    self.surface.configure(&renderer.device, &self.config)
                })?;
                return Ok(false);
            }
            other => {
                return Err(RenderError::gpu(
                    "acquiring the next window image",
                    format!("{other:?}"),
                ));
            }
        };
        let view = frame.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(self.view_format),
            ..Default::default()
        });
        self.composite(renderer, &view, self.view_format)?;
        renderer.queue.present(frame);
        Ok(true)
    }

    /// The picture [`WindowSurface::present`] would show with `overlay`, read back (sRGB).
    pub fn capture(
        &mut self,
        renderer: &Renderer,
        overlay: &image::RgbaImage,
    ) -> Result<image::RgbaImage, RenderError> {
        self.upload_overlay(renderer, overlay)?;
        let (width, height) = self.size();
        let target = renderer.create_target(width, height, TargetFormat::Rgba8UnormSrgb)?;
        self.composite(renderer, &target.color_view, target.format.wgpu())?;
        Ok(renderer.read_target(&target)?.to_srgb8())
    }

    fn composite(
        &mut self,
        renderer: &Renderer,
        view: &wgpu::TextureView,
        format: wgpu::TextureFormat,
    ) -> Result<(), RenderError> {
        let pipeline = self.pipeline(renderer, format)?;
        renderer.scoped("compositing the window image", || {
            let mut encoder =
                renderer
                    .device
                    .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                        label: Some("composite"),
                    });
            {
                let mut pass = color_pass(&mut encoder, view, wgpu::Color::BLACK);
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &self.bind_group, &[]);
                pass.draw(0..3, 0..1);
            }
            renderer.queue.submit([encoder.finish()]);
        })
    }

    fn pipeline(
        &mut self,
        renderer: &Renderer,
        format: wgpu::TextureFormat,
    ) -> Result<wgpu::RenderPipeline, RenderError> {
        if let Some((_, p)) = self.pipelines.iter().find(|(f, _)| *f == format) {
            return Ok(p.clone());
        }
        let pipeline = renderer.scoped("creating the composite pipeline", || {
            renderer
                .device
                .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some("composite"),
                    layout: Some(&self.pipeline_layout),
                    vertex: wgpu::VertexState {
                        module: &self.module,
                        entry_point: Some("vs_main"),
                        compilation_options: Default::default(),
                        buffers: &[],
                    },
                    primitive: Default::default(),
                    depth_stencil: None,
                    multisample: Default::default(),
                    fragment: Some(wgpu::FragmentState {
                        module: &self.module,
                        entry_point: Some("fs_main"),
                        compilation_options: Default::default(),
                        targets: &[Some(wgpu::ColorTargetState {
                            format,
                            blend: None,
                            write_mask: wgpu::ColorWrites::ALL,
                        })],
                    }),
                    multiview_mask: None,
                    cache: None,
                })
        })?;
        self.pipelines.push((format, pipeline.clone()));
        Ok(pipeline)
    }

    fn upload_overlay(
        &self,
        renderer: &Renderer,
        overlay: &image::RgbaImage,
    ) -> Result<(), RenderError> {
        let (width, height) = self.size();
        if overlay.dimensions() != (width, height) {
            return Err(RenderError::gpu(
                "uploading the overlay",
                format!(
                    "overlay is {}x{} but the window is {width}x{height}",
                    overlay.width(),
                    overlay.height()
                ),
            ));
        }
        renderer.scoped("uploading the overlay", || {
            renderer.queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &self.overlay,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                overlay.as_raw(),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(4 * width),
                    rows_per_image: Some(height),
                },
                wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
            )
        })
    }

    /// The scene target (sampled by the composite, so not [`Renderer::create_target`]'s), the
    /// overlay texture and their bind group at one size.
    fn size_dependent(
        renderer: &Renderer,
        layout: &wgpu::BindGroupLayout,
        width: u32,
        height: u32,
    ) -> Result<(RenderTarget, wgpu::Texture, wgpu::BindGroup), RenderError> {
        let max = renderer.device.limits().max_texture_dimension_2d;
        if width > max || height > max {
            return Err(RenderError::TargetSize { width, height, max });
        }
        renderer.scoped("creating the window targets", || {
            let device = &renderer.device;
            let size = wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            };
            let texture = |label, format, usage| {
                device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
            };
            let sampled = wgpu::TextureUsages::TEXTURE_BINDING;
            let color = texture(
                "scene color",
                TargetFormat::Rgba8UnormSrgb.wgpu(),
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC | sampled,
            );
            let depth = texture(
                "scene depth",
                DEPTH_FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            );
            let overlay = texture(
                "overlay",
                wgpu::TextureFormat::Rgba8UnormSrgb,
                wgpu::TextureUsages::COPY_DST | sampled,
            );
            let color_view = color.create_view(&Default::default());
            let overlay_view = overlay.create_view(&Default::default());
            let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("composite"),
                layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&color_view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(&overlay_view),
                    },
                ],
            });
            let scene = RenderTarget {
                color,
                color_view,
                depth_view: depth.create_view(&Default::default()),
                width,
                height,
                format: TargetFormat::Rgba8UnormSrgb,
            };
            (scene, overlay, bind_group)
        })
    }
}

/// A render pass over one color attachment, cleared to `clear`, no depth.
fn color_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
    clear: wgpu::Color,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("window"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(clear),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}
