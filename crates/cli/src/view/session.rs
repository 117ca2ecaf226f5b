//! The viewer's state apart from the window: the material (last good one and last error),
//! meshes and environments to switch between, the camera, live parameters, timings, and the
//! overlay that shows them.

use super::ViewError;
use super::controls::{Orbit, ParamEditor};
use super::overlay::{self, ERROR, HIGHLIGHT, Line, TEXT};
use crate::compile::try_load_and_compile;
use crate::heatmap::{Against, HeatmapKind, format_value, heatmap_graph, render_values};
use crate::render::studio_scene;
use shadeloom_assets::mesh::gltf_material::{GltfMaterial, load_mesh_with_material};
use shadeloom_assets::texture::srgb8_to_linear;
use shadeloom_core::heatmap::Picture;
use shadeloom_core::probe::{PortRef, Probed, probe_port};
use shadeloom_core::visualize::View;
use shadeloom_core::{Attribute, SceneInfo};
use shadeloom_wgpu::{
    Environment, EnvironmentOptions, FrameUniform, GltfMaterialUpload, GpuMaterial, GpuMesh,
    Renderer, TextureResources, WindowSurface,
};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const BACKGROUND: [f64; 4] = [0.02, 0.02, 0.025, 1.0];
const BUILTIN_MESHES: [&str; 4] = ["sphere", "cube", "torus", "plane"];

/// A mesh to switch to, loaded on first use.
struct MeshSlot {
    arg: String,
    loaded: Option<(Vec<Attribute>, GpuMesh, GltfMaterial)>,
}

/// An environment to switch to, baked on first use.
struct EnvSlot {
    path: PathBuf,
    loaded: Option<Environment>,
}

/// A material that compiled and is on the GPU, with its live parameters.
struct Loaded {
    material: GpuMaterial,
    editor: ParamEditor,
    /// Texture files it reads (sources that are not `@` roles).
    textures: Vec<PathBuf>,
}

/// What one reload did, for the log and the tests.
#[derive(Debug, Clone, PartialEq)]
pub struct Reload {
    /// Reloads so far, counting the first load as 0.
    pub number: u32,
    /// The located error when it failed (the previous material stays).
    pub error: Option<String>,
    pub took: Duration,
}

pub struct Session {
    renderer: Renderer,
    material_path: PathBuf,
    base_dir: PathBuf,
    meshes: Vec<MeshSlot>,
    mesh_index: usize,
    envs: Vec<EnvSlot>,
    env_index: usize,
    /// What the environments are baked with: the lecture's maps at first, widened by each
    /// material shown that reads more (`pbr`'s `@specular_ggx` and `@dfg`).
    env_options: EnvironmentOptions,
    pub orbit: Orbit,
    current: Option<Loaded>,
    /// The last reload's error, or a failed switch or parameter edit.
    error: Option<String>,
    last_reload: Option<Reload>,
    frame_time: Option<Duration>,
    /// Live nodes of the material (what the probe key cycles through), and the probed one.
    probe_nodes: Vec<String>,
    probe: Option<String>,
    /// The probed port's legend and the value read under the cursor.
    probe_legend: Option<String>,
    probe_readout: Option<String>,
    probe_view: Option<(View, [f32; 2])>,
    /// The heatmap shown instead of the colour (`H` cycles), and its legend.
    heatmap: Option<HeatmapKind>,
    heatmap_legend: Option<String>,
}

impl Session {
    /// Opens the renderer and the first mesh and environment (both must load: a typo there is
    /// better reported at once than in the window).
    pub fn new(
        renderer: Renderer,
        material: &Path,
        meshes: &[String],
        envs: &[PathBuf],
    ) -> Result<Self, ViewError> {
        let mut mesh_args: Vec<String> = meshes.to_vec();
        for builtin in BUILTIN_MESHES {
            if !mesh_args.iter().any(|m| m == builtin) {
                mesh_args.push(builtin.to_string());
            }
        }
        let base_dir = match material.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut session = Session {
            renderer,
            material_path: material.to_path_buf(),
            base_dir,
            meshes: mesh_args
                .into_iter()
                .map(|arg| MeshSlot { arg, loaded: None })
                .collect(),
            mesh_index: 0,
            envs: envs
                .iter()
                .map(|p| EnvSlot {
                    path: p.clone(),
                    loaded: None,
                })
                .collect(),
            env_index: 0,
            env_options: EnvironmentOptions::default(),
            orbit: Orbit::default(),
            current: None,
            error: None,
            last_reload: None,
            frame_time: None,
            probe_nodes: Vec::new(),
            probe: None,
            probe_legend: None,
            probe_readout: None,
            probe_view: None,
            heatmap: None,
            heatmap_legend: None,
        };
        session.ensure_mesh()?;
        session.ensure_env()?;
        Ok(session)
    }

    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// The material file and every texture file the current material reads.
    pub fn watched_files(&self) -> Vec<PathBuf> {
        let mut files = vec![self.material_path.clone()];
        if let Some(loaded) = &self.current {
            files.extend(loaded.textures.iter().cloned());
        }
        files
    }

    fn ensure_mesh(&mut self) -> Result<(), ViewError> {
        let slot = &mut self.meshes[self.mesh_index];
        if slot.loaded.is_none() {
            let (data, gltf) = load_mesh_with_material(&slot.arg)?;
            let gpu = self.renderer.upload_mesh(&data)?;
            slot.loaded = Some((data.attributes(), gpu, gltf));
        }
        Ok(())
    }

    fn ensure_env(&mut self) -> Result<(), ViewError> {
        if let Some(slot) = self.envs.get_mut(self.env_index)
            && slot.loaded.is_none()
        {
            let env = Environment::load(&self.renderer, &slot.path, &self.env_options)?;
            if !env.sanitized.is_clean() {
                eprintln!("warning: {}: {}", slot.path.display(), env.sanitized);
            }
            slot.loaded = Some(env);
        }
        Ok(())
    }

    /// Recompiles the material for the current mesh and builds it with the current environment.
    /// On failure the previous material stays on screen and the error is kept for the overlay;
    /// either way the outcome is returned (and its number counts up).
    pub fn reload(&mut self) -> Reload {
        let number = self.last_reload.as_ref().map_or(0, |r| r.number + 1);
        let start = Instant::now();
        let error = match self.build() {
            Ok(loaded) => {
                self.current = Some(loaded);
                None
            }
            Err(e) => Some(e),
        };
        self.error.clone_from(&error);
        let reload = Reload {
            number,
            error,
            took: start.elapsed(),
        };
        self.last_reload = Some(reload.clone());
        reload
    }

    fn build(&mut self) -> Result<Loaded, String> {
        let (attributes, _, _) = self.meshes[self.mesh_index]
            .loaded
            .as_ref()
            .ok_or("no mesh is loaded")?;
        let scene = SceneInfo {
            attributes: attributes.clone(),
        };
        let compiled = try_load_and_compile(&self.material_path, &scene).map_err(|e| {
            eprintln!("{}", e.diagnostic());
            e.headline()
        })?;
        self.probe_nodes = probe_candidates(&self.material_path, &compiled);
        let compiled = match &self.probe {
            None => {
                self.probe_legend = None;
                self.probe_view = None;
                compiled
            }
            Some(node) => {
                let (compiled, probed) = probed(&self.material_path, node, &scene)?;
                println!("{}", probed.legend());
                self.probe_legend = Some(probed.legend());
                self.probe_view = Some((probed.view, probed.range));
                compiled
            }
        };
        let compiled = match self.heatmap {
            None => {
                self.heatmap_legend = None;
                compiled
            }
            Some(kind) => self.heatmap_material(kind, &scene)?,
        };
        let material = self.gpu_material(&compiled)?;
        let textures = compiled
            .reflection
            .textures()
            .filter(|(_, desc, _)| !desc.source.starts_with('@'))
            .map(|(_, desc, _)| self.base_dir.join(&desc.source))
            .collect();
        Ok(Loaded {
            editor: ParamEditor::new(material.reflection()),
            material,
            textures,
        })
    }

    /// The heatmap of the material: rendered raw once (a small image from the current
    /// camera) for its range, then compiled in false colour over that range.
    fn heatmap_material(
        &mut self,
        kind: HeatmapKind,
        scene: &SceneInfo,
    ) -> Result<shadeloom_core::CompiledMaterial, String> {
        const RANGE_PROBE: (u32, u32) = (96, 96);
        let registry = shadeloom_techniques::registry();
        let limits = shadeloom_core::Limits::default();
        let graph = crate::compile::load_material(&self.material_path, &registry, &limits)
            .map_err(|e| e.to_string())?;
        let against = Against::Reference;
        let compile = |picture| -> Result<shadeloom_core::CompiledMaterial, String> {
            let (g, _) = heatmap_graph(&graph, &[], &registry, kind, against, picture)
                .map_err(|e| e.to_string())?;
            shadeloom_core::compile(&g, scene).map_err(|e| e.to_string())
        };
        let raw = self.gpu_material(&compile(Picture::Raw)?)?;
        let (_, mesh, _) = self.meshes[self.mesh_index]
            .loaded
            .as_ref()
            .ok_or("no mesh is loaded")?;
        let studio = studio_scene(self.orbit.distance, self.orbit.yaw, self.orbit.pitch);
        let frame = FrameUniform::new(&studio, 1.0).map_err(|e| e.to_string())?;
        let values = render_values(&self.renderer, &raw, mesh, &frame, RANGE_PROBE)
            .map_err(|e| e.to_string())?;
        let range = values.auto_range(kind);
        let legend = format!(
            "heatmap {}: {}, {} (violet) to {} (yellow)",
            kind.name(),
            kind.describe(against),
            format_value(range[0]),
            format_value(range[1])
        );
        println!("{legend}");
        self.heatmap_legend = Some(legend);
        compile(Picture::Scalar { range })
    }

    /// `compiled` on the GPU with the environment, the mesh's glTF material and the files.
    fn gpu_material(
        &mut self,
        compiled: &shadeloom_core::CompiledMaterial,
    ) -> Result<GpuMaterial, String> {
        // A material reading a map the environments were baked without: bake again (the
        // current one now, the others when switched to).
        if self.env_options.widen_for(&compiled.reflection) {
            for slot in &mut self.envs {
                slot.loaded = None;
            }
            self.ensure_env().map_err(|e| e.to_string())?;
        }
        let (_, _, gltf) = self.meshes[self.mesh_index]
            .loaded
            .as_ref()
            .ok_or("no mesh is loaded")?;
        let mut resources = TextureResources::new(&self.base_dir);
        if let Some(env) = self.environment() {
            resources.set_environment(env.clone());
        }
        let gpu_error = |e: shadeloom_wgpu::RenderError| {
            let text = format!("{}: {e}", self.material_path.display());
            eprintln!("error: {text}");
            text
        };
        gltf.register(&self.renderer, &mut resources)
            .map_err(gpu_error)?;
        let mut material = GpuMaterial::from_compiled(&self.renderer, compiled, &mut resources)
            .map_err(gpu_error)?;
        gltf.apply(&mut material).map_err(gpu_error)?;
        Ok(material)
    }

    /// Shows the next heatmap (colour, then each of [`HeatmapKind::ALL`], then colour again);
    /// true when the material must be recompiled. A heatmap replaces a probe.
    pub fn next_heatmap(&mut self) -> bool {
        let all = HeatmapKind::ALL;
        self.heatmap = match self.heatmap {
            None => all.first().copied(),
            Some(k) => all
                .iter()
                .position(|x| *x == k)
                .and_then(|i| all.get(i + 1))
                .copied(),
        };
        if self.heatmap.is_some() {
            self.probe = None;
            self.probe_readout = None;
        }
        true
    }

    /// Probes the next live node (after the last, none again); true when the material must be
    /// recompiled.
    pub fn next_probe(&mut self) -> bool {
        let next = match &self.probe {
            None => self.probe_nodes.first().cloned(),
            Some(current) => {
                let at = self.probe_nodes.iter().position(|n| n == current);
                at.and_then(|k| self.probe_nodes.get(k + 1)).cloned()
            }
        };
        self.probe = next;
        self.probe_readout = None;
        if self.probe.is_some() {
            self.heatmap = None;
        }
        true
    }

    /// Reads the probed value under the cursor (window pixel `x`, `y`) back from what is on
    /// screen and prints it; false (nothing read) without a probe.
    pub fn read_probe(
        &mut self,
        surface: &mut WindowSurface,
        x: u32,
        y: u32,
    ) -> Result<bool, ViewError> {
        let (Some(node), Some((view, range))) = (self.probe.clone(), self.probe_view) else {
            return Ok(false);
        };
        let image = self.capture(surface)?;
        let Some(p) = image.get_pixel_checked(x, y) else {
            return Ok(false);
        };
        // The window holds sRGB bytes of the linear picture.
        let linear = [0, 1, 2].map(|c| srgb8_to_linear(p.0[c]));
        let text = format!(
            "probe {node} at ({x}, {y}): {}",
            view.read_back(linear, range)
        );
        println!("{text}");
        self.probe_readout = Some(text);
        Ok(true)
    }

    fn environment(&self) -> Option<&Environment> {
        self.envs
            .get(self.env_index)
            .and_then(|s| s.loaded.as_ref())
    }

    /// Switches to the next mesh; true when the material must be recompiled for it.
    pub fn next_mesh(&mut self) -> bool {
        let previous = self.mesh_index;
        self.mesh_index = (self.mesh_index + 1) % self.meshes.len();
        self.switched(previous, |s, i| s.mesh_index = i, Self::ensure_mesh)
    }

    /// Switches to the next environment; true when the material must be rebuilt for it.
    pub fn next_env(&mut self) -> bool {
        if self.envs.len() < 2 {
            return false;
        }
        let previous = self.env_index;
        self.env_index = (self.env_index + 1) % self.envs.len();
        self.switched(previous, |s, i| s.env_index = i, Self::ensure_env)
    }

    /// Loads what a switch needs; on failure goes back to `previous` and shows the error.
    fn switched(
        &mut self,
        previous: usize,
        restore: impl Fn(&mut Self, usize),
        load: impl Fn(&mut Self) -> Result<(), ViewError>,
    ) -> bool {
        match load(self) {
            Ok(()) => true,
            Err(e) => {
                eprintln!("error: {e}");
                self.error = Some(e.to_string());
                restore(self, previous);
                false
            }
        }
    }

    /// Applies `edit` to the live parameters and uploads what it returns.
    pub fn edit_params(&mut self, edit: impl FnOnce(&mut ParamEditor) -> Vec<(String, Vec<f32>)>) {
        let Some(loaded) = &mut self.current else {
            return;
        };
        for (name, value) in edit(&mut loaded.editor) {
            if let Err(e) = loaded.material.set_param(&name, &value) {
                self.error = Some(e.to_string());
            }
        }
    }

    /// Draws the material (or the background when none has compiled yet) and presents it with
    /// the overlay; the frame time shown next is this frame's, GPU work included.
    pub fn draw(&mut self, surface: &mut WindowSurface) -> Result<(), ViewError> {
        let start = Instant::now();
        self.draw_scene(surface)?;
        let (width, height) = surface.size();
        let overlay = self.overlay(width, height);
        surface.present(&self.renderer, &overlay)?;
        self.renderer.wait()?;
        self.frame_time = Some(start.elapsed());
        Ok(())
    }

    /// Exactly what [`Session::draw`] presents, read back.
    pub fn capture(&mut self, surface: &mut WindowSurface) -> Result<image::RgbaImage, ViewError> {
        self.draw_scene(surface)?;
        let (width, height) = surface.size();
        let overlay = self.overlay(width, height);
        Ok(surface.capture(&self.renderer, &overlay)?)
    }

    fn draw_scene(&mut self, surface: &WindowSurface) -> Result<(), ViewError> {
        let (width, height) = surface.size();
        let Some(loaded) = &self.current else {
            surface.clear_scene(&self.renderer, BACKGROUND)?;
            return Ok(());
        };
        let Some((_, mesh, _)) = &self.meshes[self.mesh_index].loaded else {
            surface.clear_scene(&self.renderer, BACKGROUND)?;
            return Ok(());
        };
        let scene = studio_scene(self.orbit.distance, self.orbit.yaw, self.orbit.pitch);
        let frame = FrameUniform::new(&scene, width as f32 / height as f32)?;
        if let Err(e) = self.renderer.render(
            &loaded.material,
            mesh,
            &frame,
            surface.scene_target(),
            BACKGROUND,
        ) {
            // A material that built but cannot draw this mesh: say so, show the background.
            self.error = Some(e.to_string());
            surface.clear_scene(&self.renderer, BACKGROUND)?;
        }
        Ok(())
    }

    /// The status rows at the top (file, reload, timings; mesh and environment; parameters;
    /// keys) and the error, in red, at the bottom.
    pub fn overlay(&self, width: u32, height: u32) -> image::RgbaImage {
        let ms = |d: Option<Duration>| {
            d.map_or("-".to_string(), |d| {
                format!("{:.1} ms", d.as_secs_f64() * 1e3)
            })
        };
        let status = match &self.last_reload {
            Some(r) if r.error.is_some() => format!("reload {} FAILED", r.number),
            Some(r) => format!("reload {} ok", r.number),
            None => "loading".to_string(),
        };
        let name = self.current.as_ref().map_or("-", |l| l.material.name());
        let mut top = vec![
            Line::new(
                format!(
                    "{} `{name}`  {status}  compile {}  frame {}",
                    self.material_path.display(),
                    ms(self.last_reload.as_ref().map(|r| r.took)),
                    ms(self.frame_time),
                ),
                TEXT,
            ),
            Line::new(
                format!(
                    "[M] mesh {}  [E] env {}  drag: orbit  wheel: zoom",
                    self.meshes[self.mesh_index].arg,
                    self.envs
                        .get(self.env_index)
                        .map_or("none".to_string(), |e| e.path.display().to_string()),
                ),
                TEXT,
            ),
        ];
        top.push(Line::new(
            match (&self.probe, &self.probe_legend) {
                (Some(_), Some(legend)) => format!("[P] {legend}"),
                (Some(node), None) => format!("[P] probe: {node}"),
                _ => "[P] probe a node".to_string(),
            },
            TEXT,
        ));
        top.push(Line::new(
            match (&self.heatmap, &self.heatmap_legend) {
                (Some(_), Some(legend)) => format!("[H] {legend}"),
                (Some(k), None) => format!("[H] heatmap {}", k.name()),
                _ => "[H] heatmap: cost, error".to_string(),
            },
            TEXT,
        ));
        if let Some(r) = &self.probe_readout {
            top.push(Line::new(r.clone(), HIGHLIGHT));
        }
        if let Some(loaded) = &self.current
            && !loaded.editor.params.is_empty()
        {
            for (text, selected) in loaded.editor.rows() {
                top.push(Line::new(text, if selected { HIGHLIGHT } else { TEXT }));
            }
            top.push(Line::new(
                "Up/Down: parameter  Left/Right: change (Shift: fine)  C: component  R: reset",
                TEXT,
            ));
        }
        let bottom: Vec<Line> = self
            .error
            .iter()
            .flat_map(|e| overlay::wrap(e, overlay::columns(width)))
            .map(|row| Line::new(row, ERROR))
            .collect();
        overlay::compose(width, height, &top, &bottom)
    }
}

/// The material at `path` with `node`'s first output as its picture.
fn probed(
    path: &Path,
    node: &str,
    scene: &SceneInfo,
) -> Result<(shadeloom_core::CompiledMaterial, Probed), String> {
    let registry = shadeloom_techniques::registry();
    let limits = shadeloom_core::Limits::default();
    let graph =
        crate::compile::load_material(path, &registry, &limits).map_err(|e| e.to_string())?;
    let target = PortRef {
        node: node.to_string(),
        port: None,
    };
    let probed = probe_port(&graph, &target, None, [0.0, 1.0]).map_err(|e| e.to_string())?;
    let compiled = shadeloom_core::compile(&probed.graph, scene).map_err(|e| e.to_string())?;
    Ok((compiled, probed))
}

/// The live nodes (in the order their code is written) whose first output has a picture: what
/// the probe key cycles through (texture nodes and matrices are skipped).
fn probe_candidates(path: &Path, compiled: &shadeloom_core::CompiledMaterial) -> Vec<String> {
    let registry = shadeloom_techniques::registry();
    let Ok(graph) =
        crate::compile::load_material(path, &registry, &shadeloom_core::Limits::default())
    else {
        return Vec::new();
    };
    let mut nodes: Vec<String> = Vec::new();
    for (_, id) in compiled.source_map.entries() {
        let picturable = graph.find(id).is_some_and(|r| {
            let signature = graph.node(r).node.signature();
            signature
                .outputs
                .first()
                .is_some_and(|o| !View::for_type(o.ty).is_empty())
        });
        if picturable && !nodes.iter().any(|n| n == id) {
            nodes.push(id.to_string());
        }
    }
    nodes
}

#[cfg(test)]
#[path = "session_tests.rs"]
mod tests;
