//! What a variant costs on the GPU: a material holding just that node drawn full-screen, timed
//! by the back end's clock ([`shadeloom_wgpu::timing`]), with the SPIR-V size and the texture
//! lookups of its fragment stage.

use serde::Serialize;
use shadeloom_core::back::{self, ShaderContents, Target};
use shadeloom_core::{
    Builtin, Graph, InputDefault, Node, Options, Registry, SceneInfo, Source, ValueType, compile,
};
use shadeloom_techniques::sweeps::NodeSpec;
use shadeloom_wgpu::harness::HarnessScene;
use shadeloom_wgpu::{Clock, Draw, GpuMaterial, Renderer, TargetFormat, TextureResources};
use std::sync::Arc;

/// Width and height of the timed pass.
pub const SIZE: u32 = 256;

/// GPU time one variant may take in all: a variant slower than this per `frames` frames is
/// timed over [`PROBE_FRAMES`] only, so the report stays a few seconds on a CPU rasterizer.
const BUDGET_MS: f64 = 150.0;
const PROBE_FRAMES: u32 = 3;

/// The cost of one variant.
#[derive(Debug, Clone, Serialize)]
pub struct Cost {
    /// Median over the timed frames, in milliseconds.
    pub gpu_ms: f64,
    /// Instructions of the SPIR-V module (both stages).
    pub spirv_instructions: usize,
    /// Texture lookups in the fragment stage's code (static: a loop's lookup counts once).
    pub fragment_samples: usize,
    /// Loops in the fragment stage (their lookups repeat per iteration).
    pub fragment_loops: usize,
    /// Frames the median is over.
    pub frames: usize,
}

pub struct Timer {
    pub renderer: Renderer,
    pub frames: u32,
    registry: Registry,
}

impl Timer {
    pub fn new(frames: u32) -> Result<Self, shadeloom_wgpu::RenderError> {
        Ok(Timer {
            renderer: Renderer::new()?,
            frames: frames.max(1),
            registry: shadeloom_techniques::registry(),
        })
    }

    pub fn clock(&self) -> Clock {
        self.renderer.draw_clock()
    }

    /// Builds, compiles, draws and times the node of `spec`.
    pub fn cost(&self, spec: &NodeSpec) -> Result<Cost, Box<dyn std::error::Error>> {
        let node = self.registry.create(&spec.kind, &spec.options)?;
        let g = self.material_for(node, spec)?;
        let compiled = compile(&g, &SceneInfo::default())?;
        self.cost_of(&compiled, &mut TextureResources::new("."))
    }

    /// Draws and times a compiled material on the full-screen quad (textures from
    /// `resources`), with its SPIR-V and static fragment counts.
    pub fn cost_of(
        &self,
        compiled: &shadeloom_core::CompiledMaterial,
        resources: &mut TextureResources,
    ) -> Result<Cost, Box<dyn std::error::Error>> {
        let spirv_instructions = match back::write(compiled, Target::SpirV)?
            .first()
            .map(|f| &f.contents)
        {
            Some(ShaderContents::SpirV(words)) => spirv_instructions(words),
            _ => 0,
        };
        let stats = shadeloom_core::inspect::fragment(compiled);
        let scene = HarnessScene::new(SIZE, SIZE);
        let material = GpuMaterial::from_compiled(&self.renderer, compiled, resources)?;
        let mesh = self.renderer.upload_mesh(&scene.mesh())?;
        let target = self
            .renderer
            .create_target(SIZE, SIZE, TargetFormat::Rgba16Float)?;
        let frame = scene.frame()?;
        let draw = Draw {
            material: &material,
            mesh: &mesh,
            frame: &frame,
            target: &target,
        };
        let probe = self
            .renderer
            .time_draws(self.clock(), &draw, PROBE_FRAMES)?;
        let timing = if probe.median_ms() * f64::from(self.frames) > BUDGET_MS {
            probe
        } else {
            self.renderer.time_draws(self.clock(), &draw, self.frames)?
        };
        Ok(Cost {
            gpu_ms: timing.median_ms(),
            frames: timing.frames_ms.len(),
            spirv_instructions,
            fragment_samples: stats.samples(),
            fragment_loops: stats.loops,
        })
    }

    /// A material whose color is the node's first numeric output, its texture inputs bound
    /// as `spec` says and its required vec3 inputs fed the view direction.
    fn material_for(
        &self,
        node: Arc<dyn Node>,
        spec: &NodeSpec,
    ) -> Result<Graph, Box<dyn std::error::Error>> {
        let sig = node.signature();
        let mut g = Graph::new(node.kind());
        let n = g.add_arc("node", node.clone());
        for t in &spec.textures {
            let options = Options::new()
                .with("source", t.source.as_str())
                .with("dimension", t.dimension.as_str());
            let texture = g.add_arc(
                &format!("texture_{}", t.port),
                self.registry.create("texture", &options)?,
            );
            g.connect(texture, n, &t.port);
        }
        for input in &sig.inputs {
            if input.default == InputDefault::Required
                && !input.ty.is_resource()
                && input.ty == ValueType::Vec3
            {
                // Tangent-space view for parallax: the world view is a fair stand-in for timing.
                g.connect(Builtin::ViewDir, n, input.name);
            }
        }
        let out = sig
            .outputs
            .iter()
            .find(|o| !o.ty.is_resource())
            .ok_or_else(|| format!("{} has no numeric output", node.kind()))?;
        let color: Source = match out.ty {
            ValueType::Vec2 => {
                let split = g.add_arc(
                    "split",
                    self.registry
                        .create("split", &Options::new().with("type", "vec2"))?,
                );
                let combine = g.add_arc(
                    "combine",
                    self.registry
                        .create("combine", &Options::new().with("type", "vec3"))?,
                );
                g.connect(n.out(out.name), split, "in");
                g.connect(split.out("x"), combine, "x")
                    .connect(split.out("y"), combine, "y");
                combine.into()
            }
            _ => n.out(out.name),
        };
        g.output("color", color);
        Ok(g)
    }
}

/// Instructions in a SPIR-V module: after the 5-word header, each instruction's first word
/// holds its length in the high 16 bits.
pub fn spirv_instructions(words: &[u32]) -> usize {
    let mut i = 5;
    let mut count = 0;
    while i < words.len() {
        let len = (words[i] >> 16) as usize;
        if len == 0 {
            break;
        }
        i += len;
        count += 1;
    }
    count
}
