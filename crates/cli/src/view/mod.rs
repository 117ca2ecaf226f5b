//! `shadeloom view MATERIAL.ron [--mesh ...] [--env ...]`: a window that shows a material and
//! reloads it when the file, or a texture file it reads, changes on disk.
//!
//! * [`session`]: the state apart from the window (material, last error, meshes,
//!   environments, timings, overlay);
//! * [`app`]: the winit event loop (input, redraws, the reload timer, screenshots);
//! * [`watch`]: the file watcher and the debounce that turns a burst of saves into one reload;
//! * [`controls`]: orbit camera and live parameter edits;
//! * [`overlay`]: the text panels, on a fixed glyph grid.
//!
//! Drawing goes through `shadeloom_wgpu::WindowSurface`; the back end knows nothing of winit.

mod app;
mod controls;
mod overlay;
mod session;
mod watch;

use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Clone, Args)]
pub struct ViewArgs {
    /// The material file (RON), watched with every texture file it reads; or a glTF asset
    /// (.gltf / .glb), shown with its own material: the bundled `gltf_pbr.ron` (glTF's
    /// metallic-roughness GGX, reading the asset's textures and factors), the asset first among
    /// the meshes and, without --env, the bundled courtyard environment.
    pub material: PathBuf,
    /// Meshes to switch between with M (built-ins or .obj / .gltf / .glb files; repeatable).
    /// The built-ins not named follow.
    #[arg(long = "mesh", default_value = "sphere")]
    pub meshes: Vec<String>,
    /// Equirect HDR environments to switch between with E (repeatable), for @environment,
    /// @irradiance and @specular.
    #[arg(long = "env")]
    pub envs: Vec<PathBuf>,
    /// Window size, WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600", value_parser = crate::render::parse_size)]
    pub size: (u32, u32),
    /// Writes `DIR/shot-N.png` (N = 0, 1, ...), the window's picture, after the first frame,
    /// each reload and each edit from the keyboard, and prints `screenshot N PATH` (for tests
    /// and bug reports).
    #[arg(long)]
    pub screenshot_dir: Option<PathBuf>,
}

/// Why the viewer could not start or went on no further.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    #[error(transparent)]
    Render(#[from] shadeloom_wgpu::RenderError),
    #[error(transparent)]
    Mesh(#[from] shadeloom_assets::MeshError),
    #[error("cannot show the glTF asset `{path}` with its own material: {source}")]
    Asset {
        path: PathBuf,
        source: shadeloom_assets::MeshError,
    },
    #[error("cannot write the bundled glTF material to `{path}`: {message}")]
    BundledMaterial { path: PathBuf, message: String },
    #[error(transparent)]
    Watch(#[from] watch::WatchError),
    #[error("cannot open a window (is DISPLAY set to a running X server?): {0}")]
    EventLoop(#[from] winit::error::EventLoopError),
    #[error("cannot create the window: {0}")]
    Window(#[from] winit::error::OsError),
    #[error("cannot write the screenshot `{path}`: {message}")]
    Screenshot { path: PathBuf, message: String },
}

/// The bundled material a glTF asset is shown with (`examples/materials/gltf_pbr.ron`).
const GLTF_PBR: &str = include_str!("../../../../examples/materials/gltf_pbr.ron");

/// What the viewer opens for its arguments: the material file, the meshes (first shown first)
/// and the environments.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Opening {
    pub material: PathBuf,
    pub meshes: Vec<String>,
    pub envs: Vec<PathBuf>,
    /// The glTF asset named in place of a material.
    pub asset: Option<PathBuf>,
}

fn is_gltf(path: &std::path::Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

impl ViewArgs {
    /// A RON material as given; a glTF asset with the bundled `gltf_pbr.ron` (the repository's
    /// copy, watched, where it exists; else the copy built into the binary, written to the
    /// temporary directory), the asset as the first mesh, the bundled courtyard environment
    /// when no --env is given.
    pub(crate) fn opening(&self) -> Result<Opening, ViewError> {
        if !is_gltf(&self.material) {
            return Ok(Opening {
                material: self.material.clone(),
                meshes: self.meshes.clone(),
                envs: self.envs.clone(),
                asset: None,
            });
        }
        let root = crate::bundled::root();
        let mut material = root.join("examples/materials/gltf_pbr.ron");
        if !material.is_file() {
            material = std::env::temp_dir().join("shadeloom-gltf_pbr.ron");
            std::fs::write(&material, GLTF_PBR).map_err(|e| ViewError::BundledMaterial {
                path: material.clone(),
                message: e.to_string(),
            })?;
        }
        let asset = self.material.display().to_string();
        let mut meshes = vec![asset.clone()];
        meshes.extend(self.meshes.iter().filter(|m| **m != asset).cloned());
        let courtyard = root.join("assets/hdri/courtyard.hdr");
        let envs = if self.envs.is_empty() && courtyard.is_file() {
            vec![courtyard]
        } else {
            self.envs.clone()
        };
        Ok(Opening {
            material,
            meshes,
            envs,
            asset: Some(self.material.clone()),
        })
    }
}

impl Opening {
    /// A failure to load the asset named in place of a material, said as such.
    pub(crate) fn explain(&self, error: ViewError) -> ViewError {
        match (error, &self.asset) {
            (ViewError::Mesh(source), Some(path)) => ViewError::Asset {
                path: path.clone(),
                source,
            },
            (error, _) => error,
        }
    }
}

pub fn run(args: ViewArgs) -> Result<(), Box<dyn std::error::Error>> {
    Ok(app::run(args)?)
}
