//! A compiled material on the GPU: shader module, pipeline layout and bind groups derived from
//! its [`Reflection`], the material uniform buffer (updated at run time without recompiling),
//! and the textures its bindings name, resolved through [`TextureResources`].

use crate::env::Environment;
use crate::error::{RenderError, TextureSourceError};
use crate::renderer::{DEPTH_FORMAT, Drawable, GpuMesh, GpuTexture, Renderer, TargetFormat};
use shadeloom_assets::TextureError;
use shadeloom_assets::texture::{self, dimension_name};
use shadeloom_core::reflect::{BindingKind, MATERIAL_GROUP, Reflection};
use shadeloom_core::{Attribute, ColorSpace, SamplerState, Stage, TextureDesc, TextureDimension};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Mutex;

/// Where material textures come from: files relative to `base_dir` (the material file's
/// folder), the scene [`Environment`] for its roles ([`ENVIRONMENT_ROLES`]), the
/// generated patterns of [`texture::PATTERNS`], and textures inserted by name (which take
/// precedence, e.g. a test cube under `@faces`). Loaded textures are cached by source, dimension
/// and color space.
#[derive(Debug, Default)]
pub struct TextureResources {
    base_dir: PathBuf,
    /// Where sources may point (default: `base_dir` only) and the limits their files obey.
    input: Option<(shadeloom_core::input::AssetRoots, shadeloom_core::Limits)>,
    environment: Option<Environment>,
    named: HashMap<String, GpuTexture>,
    /// Samplers that come with a named texture (a glTF asset's), instead of the binding's.
    named_samplers: HashMap<String, wgpu::SamplerDescriptor<'static>>,
    cache: HashMap<(String, TextureDimension, ColorSpace), GpuTexture>,
}

/// Roles the environment fills ([`Environment::role`]).
pub const ENVIRONMENT_ROLES: [&str; 5] = [
    "@environment",
    "@irradiance",
    crate::env::SPECULAR,
    crate::env::SPECULAR_GGX,
    crate::env::DFG,
];

impl TextureResources {
    pub fn new(base_dir: impl Into<PathBuf>) -> Self {
        TextureResources {
            base_dir: base_dir.into(),
            ..Default::default()
        }
    }

    /// Texture files must resolve inside `roots` and obey `limits` (default: inside the base
    /// directory, default limits).
    pub fn with_input(
        mut self,
        roots: shadeloom_core::input::AssetRoots,
        limits: shadeloom_core::Limits,
    ) -> Self {
        self.input = Some((roots, limits));
        self
    }

    pub fn with_environment(mut self, environment: Environment) -> Self {
        self.environment = Some(environment);
        self
    }

    pub fn set_environment(&mut self, environment: Environment) {
        self.environment = Some(environment);
    }

    pub fn environment(&self) -> Option<&Environment> {
        self.environment.as_ref()
    }

    /// Makes `source` (a path as written in materials, or an `@name`) resolve to `texture`.
    pub fn insert(&mut self, source: impl Into<String>, texture: GpuTexture) {
        self.named.insert(source.into(), texture);
    }

    /// Like [`TextureResources::insert`], with the sampler to bind it with (wrap and filter
    /// modes of its own, e.g. a glTF sampler) in place of the binding's address mode.
    pub fn insert_with_sampler(
        &mut self,
        source: impl Into<String>,
        texture: GpuTexture,
        sampler: wgpu::SamplerDescriptor<'static>,
    ) {
        let source = source.into();
        self.named_samplers.insert(source.clone(), sampler);
        self.named.insert(source, texture);
    }

    /// The sampler for a texture binding: the one inserted with its source, else the linear
    /// sampler core's [`SamplerState::for_texture`] gives the binding.
    pub fn sampler(&self, renderer: &Renderer, desc: &TextureDesc) -> wgpu::Sampler {
        match self.named_samplers.get(&desc.source) {
            Some(d) => renderer.device.create_sampler(d),
            None => renderer.sampler(SamplerState::for_texture(desc)),
        }
    }

    /// The texture for binding `binding` described by `desc`.
    pub fn resolve(
        &mut self,
        renderer: &Renderer,
        binding: &str,
        desc: &TextureDesc,
    ) -> Result<GpuTexture, RenderError> {
        let wrap = |error: TextureSourceError| RenderError::Texture {
            node: None,
            location: None,
            binding: binding.to_string(),
            source_name: desc.source.clone(),
            error: Box::new(error),
        };
        let check = |t: GpuTexture| {
            if t.dimension == desc.dimension {
                Ok(t)
            } else {
                Err(wrap(
                    TextureError::Dimension {
                        source_name: desc.source.clone(),
                        found: dimension_name(t.dimension),
                        wanted: dimension_name(desc.dimension),
                    }
                    .into(),
                ))
            }
        };
        if let Some(t) = self.named.get(&desc.source) {
            return check(t.clone());
        }
        if ENVIRONMENT_ROLES.contains(&desc.source.as_str()) {
            let env = self.environment.as_ref().ok_or_else(|| {
                wrap(TextureSourceError::NoEnvironment {
                    role: desc.source.clone(),
                })
            })?;
            match env.role(&desc.source, desc.dimension) {
                Some(Ok(t)) => return check(t),
                Some(Err(option)) => {
                    return Err(wrap(TextureSourceError::NotBaked {
                        role: desc.source.clone(),
                        option,
                    }));
                }
                // Not in the role table after all: reported as an unknown role below.
                None => {}
            }
        }
        let key = (desc.source.clone(), desc.dimension, desc.color_space);
        if let Some(t) = self.cache.get(&key) {
            return Ok(t.clone());
        }
        let data = if desc.source.starts_with('@') {
            texture::pattern_texture(&desc.source, desc.dimension, desc.color_space)
                .ok_or_else(|| {
                    let mut known: Vec<&str> = ENVIRONMENT_ROLES.to_vec();
                    known.extend(texture::PATTERNS);
                    known.extend(self.named.keys().map(String::as_str));
                    wrap(TextureSourceError::UnknownRole {
                        role: desc.source.clone(),
                        known: known.join(", "),
                    })
                })?
                .map_err(|e| wrap(e.into()))?
        } else {
            let (roots, limits) = self.input.clone().unwrap_or_else(|| {
                let roots = shadeloom_core::input::AssetRoots::new(&self.base_dir);
                (roots, shadeloom_core::Limits::default())
            });
            texture::file_texture(
                &roots,
                &desc.source,
                desc.dimension,
                desc.color_space,
                &limits,
            )
            .map_err(|e| wrap(e.into()))?
        };
        let t = renderer.upload_texture(&data, &desc.source)?;
        self.cache.insert(key, t.clone());
        Ok(t)
    }
}

fn vertex_format(attribute: Attribute) -> (wgpu::VertexFormat, u64) {
    match attribute {
        Attribute::Position | Attribute::Normal => (wgpu::VertexFormat::Float32x3, 12),
        Attribute::Tangent | Attribute::Color => (wgpu::VertexFormat::Float32x4, 16),
        Attribute::Uv0 | Attribute::Uv1 => (wgpu::VertexFormat::Float32x2, 8),
        Attribute::Occlusion => (wgpu::VertexFormat::Float32, 4),
    }
}

fn visibility(stages: &[Stage]) -> wgpu::ShaderStages {
    let mut v = wgpu::ShaderStages::NONE;
    for s in stages {
        v |= match s {
            Stage::Vertex => wgpu::ShaderStages::VERTEX,
            Stage::Fragment => wgpu::ShaderStages::FRAGMENT,
        };
    }
    // A reflection without stages (hand-made) must still bind.
    if v.is_empty() {
        wgpu::ShaderStages::VERTEX_FRAGMENT
    } else {
        v
    }
}

/// A material ready to draw.
#[derive(Debug)]
pub struct GpuMaterial {
    name: String,
    reflection: Reflection,
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    bind_group: Option<wgpu::BindGroup>,
    uniform_buffer: Option<wgpu::Buffer>,
    uniform_bytes: Vec<u8>,
    queue: wgpu::Queue,
    textures: Vec<(String, GpuTexture)>,
    pipelines: Mutex<HashMap<TargetFormat, wgpu::RenderPipeline>>,
}

impl GpuMaterial {
    /// A compiled material from core.
    pub fn from_compiled(
        renderer: &Renderer,
        material: &shadeloom_core::CompiledMaterial,
        resources: &mut TextureResources,
    ) -> Result<Self, RenderError> {
        Self::new(
            renderer,
            &material.name,
            &material.wgsl,
            &material.reflection,
            resources,
        )
        .map_err(|e| match e {
            // The texture's node as the RON file has it: where it is written.
            RenderError::Texture {
                node: Some(node),
                location: None,
                binding,
                source_name,
                error,
            } => RenderError::Texture {
                location: material
                    .source_map
                    .node(&node)
                    .and_then(|n| n.location.clone()),
                node: Some(node),
                binding,
                source_name,
                error,
            },
            other => other,
        })
    }

    /// Any WGSL following core's fixed interface, described by `reflection`.
    pub fn new(
        renderer: &Renderer,
        name: &str,
        wgsl: &str,
        reflection: &Reflection,
        resources: &mut TextureResources,
    ) -> Result<Self, RenderError> {
        let mat_err = |message: String| RenderError::Material {
            material: name.to_string(),
            message,
        };
        let device = &renderer.device;
        let mut entries = Vec::new();
        let mut uniform_size = None;
        let mut textures = Vec::new();
        let mut texture_descs: HashMap<u32, (&TextureDesc, String)> = HashMap::new();
        for b in &reflection.bindings {
            if b.group == shadeloom_core::reflect::FRAME_GROUP {
                if b.binding != 0 {
                    return Err(mat_err(format!(
                        "binding `{}` at group 0 binding {}; group 0 holds only the frame block",
                        b.name, b.binding
                    )));
                }
                continue;
            }
            if b.group != MATERIAL_GROUP {
                return Err(mat_err(format!(
                    "binding `{}` is in group {}; materials use groups 0 and 1",
                    b.name, b.group
                )));
            }
            let ty = match &b.kind {
                BindingKind::UniformBuffer { size } => {
                    if *size == 0 || *size < reflection.uniform_size {
                        return Err(mat_err(format!(
                            "uniform block `{}` is {size} bytes but the reflection's fields need {}",
                            b.name, reflection.uniform_size
                        )));
                    }
                    uniform_size = Some((b.binding, *size));
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: std::num::NonZeroU64::new(*size),
                    }
                }
                BindingKind::Texture { texture, .. } => {
                    // People know the texture by its node's id, not by the binding core named.
                    let t = resources
                        .resolve(renderer, &b.name, texture)
                        .map_err(|e| match e {
                            RenderError::Texture {
                                binding,
                                source_name,
                                error,
                                ..
                            } => RenderError::Texture {
                                node: b.nodes.first().cloned(),
                                location: None,
                                binding,
                                source_name,
                                error,
                            },
                            other => other,
                        })?;
                    texture_descs.insert(b.binding, (texture, b.name.clone()));
                    let filterable = t.format != wgpu::TextureFormat::Rgba32Float
                        || device
                            .features()
                            .contains(wgpu::Features::FLOAT32_FILTERABLE);
                    textures.push((b.name.clone(), t));
                    wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable },
                        view_dimension: match texture.dimension {
                            TextureDimension::D2 => wgpu::TextureViewDimension::D2,
                            TextureDimension::Cube => wgpu::TextureViewDimension::Cube,
                        },
                        multisampled: false,
                    }
                }
                BindingKind::Sampler { .. } => {
                    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)
                }
            };
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: b.binding,
                visibility: visibility(&b.stages),
                ty,
                count: None,
            });
        }
        let mut samplers = Vec::new();
        for b in &reflection.bindings {
            if let BindingKind::Sampler { texture_binding } = b.kind {
                let (desc, _) = texture_descs.get(&texture_binding).ok_or_else(|| {
                    mat_err(format!(
                        "sampler `{}` refers to texture binding {texture_binding}, which is not a texture",
                        b.name
                    ))
                })?;
                samplers.push((b.binding, resources.sampler(renderer, desc)));
            }
        }
        let uniform_bytes = match uniform_size {
            Some((_, size)) => {
                let mut bytes = reflection.default_uniform_bytes();
                bytes.resize(size as usize, 0);
                bytes
            }
            None => Vec::new(),
        };
        renderer.scoped(&format!("creating material `{name}`"), || {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(name),
                source: wgpu::ShaderSource::Wgsl(wgsl.into()),
            });
            let uniform_buffer = uniform_size.map(|(_, size)| {
                let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("material uniforms"),
                    size,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                renderer.queue.write_buffer(&buffer, 0, &uniform_bytes);
                buffer
            });
            let (material_layout, bind_group) = if entries.is_empty() {
                (None, None)
            } else {
                let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: Some("material"),
                    entries: &entries,
                });
                let mut bg_entries = Vec::new();
                for e in &entries {
                    let resource = match e.ty {
                        wgpu::BindingType::Buffer { .. } => match &uniform_buffer {
                            Some(b) => b.as_entire_binding(),
                            None => continue,
                        },
                        wgpu::BindingType::Texture { .. } => {
                            let Some((_, desc_name)) = texture_descs.get(&e.binding) else {
                                continue;
                            };
                            let Some((_, t)) = textures.iter().find(|(n, _)| n == desc_name) else {
                                continue;
                            };
                            wgpu::BindingResource::TextureView(&t.view)
                        }
                        _ => match samplers.iter().find(|(b, _)| *b == e.binding) {
                            Some((_, s)) => wgpu::BindingResource::Sampler(s),
                            None => continue,
                        },
                    };
                    bg_entries.push(wgpu::BindGroupEntry {
                        binding: e.binding,
                        resource,
                    });
                }
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("material"),
                    layout: &layout,
                    entries: &bg_entries,
                });
                (Some(layout), Some(group))
            };
            let layouts: Vec<Option<&wgpu::BindGroupLayout>> = match &material_layout {
                Some(l) => vec![Some(&renderer.frame_layout), Some(l)],
                None => vec![Some(&renderer.frame_layout)],
            };
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(name),
                bind_group_layouts: &layouts,
                immediate_size: 0,
            });
            GpuMaterial {
                name: name.to_string(),
                reflection: reflection.clone(),
                module,
                layout,
                bind_group,
                uniform_buffer,
                uniform_bytes,
                queue: renderer.queue.clone(),
                textures,
                pipelines: Mutex::new(HashMap::new()),
            }
        })
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn reflection(&self) -> &Reflection {
        &self.reflection
    }

    /// The textures bound, by binding name.
    pub fn textures(&self) -> &[(String, GpuTexture)] {
        &self.textures
    }

    /// The current bytes of the material uniform block.
    pub fn uniform_bytes(&self) -> &[u8] {
        &self.uniform_bytes
    }

    /// Sets parameter `name` (`node.param`) to `value` (all floats of the type, matrices by
    /// column) and uploads the block; takes effect on the next draw, no recompilation.
    pub fn set_param(&mut self, name: &str, value: &[f32]) -> Result<(), RenderError> {
        if value.iter().any(|v| !v.is_finite()) {
            return Err(RenderError::Param {
                name: name.to_string(),
                message: format!("non-finite value {value:?}"),
            });
        }
        self.reflection
            .write_uniform(&mut self.uniform_bytes, name, value)
            .map_err(|message| RenderError::Param {
                name: name.to_string(),
                message,
            })?;
        if let Some(buffer) = &self.uniform_buffer {
            self.queue.write_buffer(buffer, 0, &self.uniform_bytes);
        }
        Ok(())
    }

    /// The vertex buffers in pipeline slot order, or which attribute `mesh` lacks.
    fn vertex_buffers<'m>(&self, mesh: &'m GpuMesh) -> Result<Vec<&'m wgpu::Buffer>, RenderError> {
        let mut attrs = self.reflection.vertex_attributes.clone();
        attrs.sort_by_key(|a| a.location);
        attrs
            .iter()
            .map(|a| {
                mesh.buffer(a.attribute)
                    .ok_or_else(|| RenderError::MissingAttribute {
                        material: self.name.clone(),
                        mesh: mesh.name.clone(),
                        attribute: a.attribute,
                        available: format!("{:?}", mesh.attributes()),
                    })
            })
            .collect()
    }

    /// The render pipeline for a target format, created on first use.
    fn pipeline(
        &self,
        renderer: &Renderer,
        format: TargetFormat,
    ) -> Result<wgpu::RenderPipeline, RenderError> {
        if let Ok(cache) = self.pipelines.lock()
            && let Some(p) = cache.get(&format)
        {
            return Ok(p.clone());
        }
        let mut attrs = self.reflection.vertex_attributes.clone();
        attrs.sort_by_key(|a| a.location);
        let attributes: Vec<[wgpu::VertexAttribute; 1]> = attrs
            .iter()
            .map(|a| {
                [wgpu::VertexAttribute {
                    format: vertex_format(a.attribute).0,
                    offset: 0,
                    shader_location: a.location,
                }]
            })
            .collect();
        let buffers: Vec<Option<wgpu::VertexBufferLayout>> = attrs
            .iter()
            .zip(&attributes)
            .map(|(a, attr)| {
                Some(wgpu::VertexBufferLayout {
                    array_stride: vertex_format(a.attribute).1,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: attr,
                })
            })
            .collect();
        let pipeline = renderer.scoped(
            &format!("creating the pipeline of material `{}`", self.name),
            || {
                renderer
                    .device
                    .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                        label: Some(&self.name),
                        layout: Some(&self.layout),
                        vertex: wgpu::VertexState {
                            module: &self.module,
                            entry_point: Some(&self.reflection.vertex_entry),
                            compilation_options: Default::default(),
                            buffers: &buffers,
                        },
                        primitive: wgpu::PrimitiveState {
                            topology: wgpu::PrimitiveTopology::TriangleList,
                            front_face: wgpu::FrontFace::Ccw,
                            cull_mode: Some(wgpu::Face::Back),
                            ..Default::default()
                        },
                        depth_stencil: Some(wgpu::DepthStencilState {
                            format: DEPTH_FORMAT,
                            depth_write_enabled: Some(true),
                            depth_compare: Some(wgpu::CompareFunction::Less),
                            stencil: Default::default(),
                            bias: Default::default(),
                        }),
                        multisample: Default::default(),
                        fragment: Some(wgpu::FragmentState {
                            module: &self.module,
                            entry_point: Some(&self.reflection.fragment_entry),
                            compilation_options: Default::default(),
                            targets: &[Some(wgpu::ColorTargetState {
                                format: format.wgpu(),
                                blend: None,
                                write_mask: wgpu::ColorWrites::ALL,
                            })],
                        }),
                        multiview_mask: None,
                        cache: None,
                    })
            },
        )?;
        if let Ok(mut cache) = self.pipelines.lock() {
            cache.insert(format, pipeline.clone());
        }
        Ok(pipeline)
    }
}

impl Drawable for GpuMaterial {
    fn name(&self) -> &str {
        &self.name
    }
    fn pipeline_for(
        &self,
        renderer: &Renderer,
        format: TargetFormat,
    ) -> Result<wgpu::RenderPipeline, RenderError> {
        self.pipeline(renderer, format)
    }
    fn bind_group(&self) -> Option<&wgpu::BindGroup> {
        self.bind_group.as_ref()
    }
    fn vertex_buffers_for<'m>(
        &self,
        mesh: &'m GpuMesh,
    ) -> Result<Vec<&'m wgpu::Buffer>, RenderError> {
        self.vertex_buffers(mesh)
    }
}
