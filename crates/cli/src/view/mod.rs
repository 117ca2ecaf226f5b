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
    /// The material file (RON); watched with every texture file it reads.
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
    #[error(transparent)]
    Watch(#[from] watch::WatchError),
    #[error("cannot open a window (is DISPLAY set to a running X server?): {0}")]
    EventLoop(#[from] winit::error::EventLoopError),
    #[error("cannot create the window: {0}")]
    Window(#[from] winit::error::OsError),
    #[error("cannot write the screenshot `{path}`: {message}")]
    Screenshot { path: PathBuf, message: String },
}

pub fn run(args: ViewArgs) -> Result<(), Box<dyn std::error::Error>> {
    Ok(app::run(args)?)
}
