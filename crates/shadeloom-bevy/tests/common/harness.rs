//! What the headless checks (tests/render.rs, tests/lit.rs) share: the app (Bevy's default
//! plugins, no window, the plugin, pipelines compiled synchronously), one camera per picture
//! rendering into its own 8-bit sRGB image read back every frame with Bevy's `Readback`, and
//! the wait until every picture has stopped changing.

use bevy::app::PluginsState;
use bevy::asset::RenderAssetUsages;
use bevy::camera::visibility::RenderLayers;
use bevy::camera::{ClearColorConfig, Exposure, RenderTarget};
use bevy::prelude::*;
use bevy::render::RenderPlugin;
use bevy::render::gpu_readback::{Readback, ReadbackComplete};
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat, TextureUsages};
use bevy::render::view::{DebandDither, Msaa, Tonemapping};
use shadeloom_bevy::ShadeloomPlugin;
use std::path::Path;
use std::sync::{Arc, Mutex, MutexGuard};

/// Frames a picture must stay the same before it counts.
pub const STABLE_FRAMES: usize = 4;

/// Per picture, its last `STABLE_FRAMES + 1` read-backs (rows padded to 256 bytes).
#[derive(Clone)]
pub struct Readbacks(Arc<Mutex<Vec<Vec<Vec<u8>>>>>);

impl Readbacks {
    pub fn new(pictures: usize) -> Self {
        Self(Arc::new(Mutex::new(vec![Vec::new(); pictures])))
    }

    pub fn lock(&self) -> MutexGuard<'_, Vec<Vec<Vec<u8>>>> {
        self.0.lock().unwrap()
    }

    /// Each picture's last read-back.
    pub fn last(&self) -> Vec<Option<Vec<u8>>> {
        self.lock().iter().map(|f| f.last().cloned()).collect()
    }
}

/// Picture `index` has stopped changing, and something other than `clear` is in it.
pub fn settled(frames: &[Vec<u8>], clear: [u8; 4]) -> bool {
    frames.len() > STABLE_FRAMES
        && frames.windows(2).all(|w| w[0] == w[1])
        && frames.last().unwrap().chunks(4).any(|p| p != clear)
}

/// One picture: a camera on `layer` rendering `size` x `size` pixels into its own image,
/// read back into `readbacks[index]` every frame. No tone mapping (the pictures compare linear
/// colour; the view target encodes it to sRGB), no dithering, no MSAA; returns the camera, for a
/// test that wants other settings on it.
pub struct View {
    pub index: usize,
    pub size: u32,
    pub clear: Color,
    pub projection: PerspectiveProjection,
    pub transform: Transform,
    pub exposure: Exposure,
    pub layer: RenderLayers,
}

pub fn spawn_view(
    commands: &mut Commands,
    images: &mut Assets<Image>,
    readbacks: &Readbacks,
    view: View,
) -> Entity {
    let mut target =
        Image::new_target_texture(view.size, view.size, TextureFormat::Rgba8UnormSrgb, None);
    target.texture_descriptor.usage |= TextureUsages::COPY_SRC;
    let target = images.add(target);
    let camera = commands
        .spawn((
            Camera3d::default(),
            Camera {
                order: view.index as isize,
                clear_color: ClearColorConfig::Custom(view.clear),
                ..default()
            },
            RenderTarget::Image(target.clone().into()),
            Projection::Perspective(view.projection),
            view.transform,
            Tonemapping::None,
            DebandDither::Disabled,
            Msaa::Off,
            view.exposure,
            view.layer,
        ))
        .id();
    let (readbacks, i) = (readbacks.clone(), view.index);
    commands
        .spawn(Readback::texture(target))
        .observe(move |event: On<ReadbackComplete>| {
            let mut all = readbacks.lock();
            let frames = &mut all[i];
            frames.push(event.data.clone());
            if frames.len() > STABLE_FRAMES + 1 {
                frames.remove(0);
            }
        });
    camera
}

/// Picture `index` of a row of sphere scenes 100 m apart (tests/tonemap.rs, tests/pbr.rs):
/// its layer (`index + 1`), its origin, and its camera ([`spawn_view`], black clear colour),
/// 3.2 m in front of the origin looking at it through a square 45-degree frustum.
// tests/lit.rs and tests/render.rs place their cameras themselves.
#[allow(dead_code)]
pub fn sphere_view(
    commands: &mut Commands,
    images: &mut Assets<Image>,
    readbacks: &Readbacks,
    index: usize,
    size: u32,
    exposure: Exposure,
) -> (Entity, RenderLayers, Vec3) {
    sphere_view_through(commands, images, readbacks, index, size, exposure, 45.0)
}

/// [`sphere_view`] with a vertical field of view of `fovy_degrees` (tests/pbr/phong.rs: the
/// CLI's 40 degrees).
#[allow(dead_code)]
pub fn sphere_view_through(
    commands: &mut Commands,
    images: &mut Assets<Image>,
    readbacks: &Readbacks,
    index: usize,
    size: u32,
    exposure: Exposure,
    fovy_degrees: f32,
) -> (Entity, RenderLayers, Vec3) {
    let layer = RenderLayers::layer(index + 1);
    let origin = Vec3::new(100.0 * index as f32, 0.0, 0.0);
    let camera = spawn_view(
        commands,
        images,
        readbacks,
        View {
            index,
            size,
            clear: Color::BLACK,
            projection: PerspectiveProjection {
                fov: fovy_degrees.to_radians(),
                aspect_ratio: 1.0,
                ..default()
            },
            transform: Transform::from_translation(origin + Vec3::new(0.0, 0.0, 3.2))
                .looking_at(origin, Vec3::Y),
            exposure,
            layer: layer.clone(),
        },
    );
    (camera, layer, origin)
}

/// A headless app reading its assets from `dir`, with the plugin; `watch` turns on Bevy's
/// file watcher (hot reload). Add resources and systems, then [`start`].
pub fn headless_app(dir: &Path, watch: bool) -> App {
    let mut app = App::new();
    app.add_plugins(
        DefaultPlugins
            .set(AssetPlugin {
                file_path: dir.to_string_lossy().into_owned(),
                watch_for_changes_override: Some(watch),
                ..default()
            })
            .set(RenderPlugin {
                synchronous_pipeline_compilation: true,
                ..default()
            }),
    )
    .add_plugins(ShadeloomPlugin);
    app
}

/// Waits for the render plugin's device, then finishes the app's plugins.
pub fn start(app: &mut App) {
    while app.plugins_state() == PluginsState::Adding {
        bevy::tasks::tick_global_task_pools_on_main_thread();
    }
    app.finish();
    app.cleanup();
}

/// Updates the app until `done` (asked after every frame) or `max_frames`; prints and returns
/// how many frames that took.
pub fn run_until(app: &mut App, max_frames: usize, mut done: impl FnMut() -> bool) -> usize {
    let started = std::time::Instant::now();
    let mut frames = 0;
    loop {
        app.update();
        frames += 1;
        if done() || frames >= max_frames {
            break;
        }
    }
    println!(
        "{frames} frames in {:.1} s",
        started.elapsed().as_secs_f32()
    );
    frames
}

/// A read-back without its rows' padding.
pub fn unpadded(data: &[u8], size: u32) -> Vec<u8> {
    let row = size as usize * 4;
    let pitch = data.len() / size as usize;
    data.chunks(pitch).flat_map(|r| r[..row].to_vec()).collect()
}

/// Writes 8-bit RGBA bytes as a PNG. The bytes are stored as they are: whether they are read
/// as sRGB is the loader's `is_srgb` (Bevy's `try_into_dynamic` converts only the sRGB
/// format of the two).
pub fn save_png(path: &Path, size: u32, rgba: Vec<u8>) {
    Image::new(
        Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        rgba,
        TextureFormat::Rgba8UnormSrgb,
        RenderAssetUsages::MAIN_WORLD,
    )
    .try_into_dynamic()
    .unwrap()
    .save(path)
    .unwrap();
}
