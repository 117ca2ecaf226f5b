//! The plugin at run time: a headless Bevy 0.20 app (no window, lavapipe through Bevy's own
//! wgpu 30) draws every example material through [`ShadeloomPlugin`] and each image must match
//! the wgpu render of the same scene that the root package's `bevy_render_reference` test
//! wrote (see `tests/hosts/bevy_render.rs` there for the directory it reads;
//! `render-check.sh` runs both steps).
//!
//! One app renders every case at once: a camera per case, each on its own render layer and
//! rendering into its own 8-bit sRGB image, read back every frame with Bevy's `Readback`. The
//! materials are Bevy assets loaded from the `.ron` files by the plugin's loader (file
//! textures included); `@` textures are made from the reference's texels with the sampler
//! state [`ShadeloomMaterial::sampler`] gives. A case is done when its image has stopped
//! changing for a few frames after its material was drawn.
//!
//! Tolerance: every channel within 3/255 (both sides are lavapipe; what differs is float
//! rounding in Bevy's vertex shader, its quaternion-built light directions and its
//! reverse-Z projection). Controls, which must fail it: the light pointing the other way, the
//! model's transform left out, and a texture uploaded bottom row first.
//!
//! The `punctual` case is lit by Bevy's `PointLight`s and a `SpotLight` in lumens under a
//! camera at EV100 7 (no directional light), which the reference converts as Bevy does;
//! three lights for two slots, so it also checks that the slots keep the brightest at each
//! fragment. Its controls: the intensity given in candela where Bevy takes lumens, and the
//! spot light left out.
//!
//! `patterns_mipmapped` sets no texture: the loader makes its generated `@` patterns with
//! their mip chains, against a reference sampled with mips. Its control sets them by hand,
//! level 0 only.

use bevy::camera::Exposure;
use bevy::camera::visibility::RenderLayers;
use bevy::image::ImageSampler;
use bevy::prelude::*;
use shadeloom_bevy::ShadeloomMaterial;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

#[path = "common/harness.rs"]
mod harness;
#[path = "render/scene.rs"]
mod scene;
use harness::{Readbacks, View, save_png, settled, spawn_view, unpadded};
use scene::{
    CaseSpec, Check, bevy_mesh, check_adapter, reference_dir, reference_pixels, spawn_punctual,
    texture_image,
};

const TOLERANCE: u8 = 3;

// Every case must match within [`TOLERANCE`]. brick_wall used to be allowed 1700 pixels
// (measured 1555, mean 14.15/255): its vertex-stage `to-tangent-space` reads light 0, which
// Bevy binds for the fragment stage only, so it ran per fragment. Core's `bevy` host now gives
// the vertex stage the material's own lights uniform (src/vertex_lights.rs fills it), and the
// node runs per vertex as in the standalone host: measured 0 pixels over, worst 0/255.
const MAX_FRAMES: usize = 3000;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Control {
    LightReversed,
    NoModelTransform,
    TextureRowsFlipped,
    /// The punctual lights' intensity given in candela (lumens / 4 pi) where Bevy takes
    /// lumens: a unit conversion done twice.
    CandelaAsLumens,
    /// The punctual case without its spot light: the spot is in the picture (Bevy lists both
    /// point lights before it, and the material reads two slots).
    NoSpot,
    /// The mipmapped-patterns case with its patterns set by hand at level 0 only: the mip
    /// chains the loader made are in the picture.
    LevelZeroPatterns,
}

#[derive(Clone)]
struct Case {
    spec: CaseSpec,
    control: Option<Control>,
}

impl Case {
    fn label(&self) -> String {
        match self.control {
            Some(c) => format!("{} (control: {c:?})", self.spec.name),
            None => self.spec.name.clone(),
        }
    }
}

#[derive(Resource, Clone)]
struct Shared {
    dir: PathBuf,
    check: Check,
    cases: Vec<Case>,
    materials: Vec<Handle<ShadeloomMaterial>>,
    /// The mesh entity of each case.
    meshes: Vec<Entity>,
    readbacks: Readbacks,
    /// Per case: its `@` textures are set.
    textures_set: Arc<Mutex<Vec<bool>>>,
}

fn setup(
    mut commands: Commands,
    mut shared: ResMut<Shared>,
    assets: Res<AssetServer>,
    mut images: ResMut<Assets<Image>>,
    mut meshes: ResMut<Assets<Mesh>>,
) {
    let check = shared.check.clone();
    let c = &check.camera;
    let quad = meshes.add(bevy_mesh(&check.mesh));
    let flat = meshes.add(bevy_mesh(&check.flat_mesh));
    let model = Transform::from_matrix(Mat4::from_cols_array(&check.model));
    let exposure = Exposure::default();
    for (reversed, (index, light)) in [false, true]
        .into_iter()
        .flat_map(|r| check.lights.iter().enumerate().map(move |l| (r, l)))
    {
        let towards = Vec3::from_array(light.towards).normalize();
        // Each camera sees the lights its case takes, reversed only for that control.
        let light_layers: Vec<usize> = shared
            .cases
            .iter()
            .enumerate()
            .filter(|(_, case)| {
                (case.control == Some(Control::LightReversed)) == reversed
                    && index < case.spec.lights
            })
            .map(|(i, _)| i + 1)
            .collect();
        commands.spawn((
            DirectionalLight {
                color: Color::linear_rgb(light.color[0], light.color[1], light.color[2]),
                // Bevy's body reads colour x illuminance x the camera's exposure.
                illuminance: 1.0 / exposure.exposure(),
                shadow_maps_enabled: false,
                ..default()
            },
            Transform::IDENTITY.looking_to(if reversed { towards } else { -towards }, Vec3::Y),
            RenderLayers::from_layers(&light_layers),
        ));
    }
    let mut handles = Vec::new();
    let mut meshes_spawned = Vec::new();
    for (i, case) in shared.cases.iter().enumerate() {
        let layer = RenderLayers::layer(i + 1);
        // Bevy 0.20.1's clustering hands every view the point and spot lights of every render
        // layer (measured: the punctual cases saw each other's lights), so each punctual case
        // has its own place too, 100 m from the others (its lights reach 8 m).
        let offset = if case.spec.punctual {
            Vec3::X * 100.0 * (i + 1) as f32
        } else {
            Vec3::ZERO
        };
        spawn_view(
            &mut commands,
            &mut images,
            &shared.readbacks,
            View {
                index: i,
                size: check.size,
                clear: Color::linear_rgba(
                    check.clear[0],
                    check.clear[1],
                    check.clear[2],
                    check.clear[3],
                ),
                projection: PerspectiveProjection {
                    fov: c.fovy_degrees.to_radians(),
                    aspect_ratio: 1.0,
                    near: c.near,
                    far: c.far,
                    ..default()
                },
                transform: Transform::from_translation(Vec3::from_array(c.eye) + offset)
                    .looking_at(Vec3::from_array(c.target) + offset, Vec3::from_array(c.up)),
                exposure: if case.spec.punctual {
                    Exposure {
                        ev100: check.punctual.ev100,
                    }
                } else {
                    exposure
                },
                layer: layer.clone(),
            },
        );
        if case.spec.punctual {
            for light in &check.punctual.lights {
                if case.control == Some(Control::NoSpot) && light.spot.is_some() {
                    continue;
                }
                let lumens = if case.control == Some(Control::CandelaAsLumens) {
                    light.lumens / (4.0 * std::f32::consts::PI)
                } else {
                    light.lumens
                };
                spawn_punctual(&mut commands, light, offset, lumens, layer.clone());
            }
        }
        let material: Handle<ShadeloomMaterial> = assets.load(case.spec.material.clone());
        handles.push(material.clone());
        let transform = if case.control == Some(Control::NoModelTransform) {
            Transform::IDENTITY
        } else {
            Transform::from_translation(offset) * model
        };
        let mesh = if case.spec.flat_normals { &flat } else { &quad };
        let entity = commands
            .spawn((
                Mesh3d(mesh.clone()),
                MeshMaterial3d(material),
                transform,
                layer,
            ))
            .id();
        meshes_spawned.push(entity);
    }
    shared.materials = handles;
    shared.meshes = meshes_spawned;
}

/// Once a material has loaded, gives it its `@` textures. A control draws its own copy: the
/// asset server hands every load of one path the same asset.
fn set_textures(
    mut commands: Commands,
    mut shared: ResMut<Shared>,
    mut materials: ResMut<Assets<ShadeloomMaterial>>,
    mut images: ResMut<Assets<Image>>,
) {
    let shared = &mut *shared;
    let mut textures_set = shared.textures_set.lock().unwrap();
    for (i, case) in shared.cases.iter().enumerate() {
        if textures_set[i] {
            continue;
        }
        let Some(loaded) = materials.get(&shared.materials[i]).cloned() else {
            continue;
        };
        if case.control.is_some() {
            let copy = materials.add(loaded);
            commands
                .entity(shared.meshes[i])
                .insert(MeshMaterial3d(copy.clone()));
            shared.materials[i] = copy;
        }
        let mut material = materials.get_mut(&shared.materials[i]).unwrap();
        for t in &case.spec.textures {
            let flip = case.control == Some(Control::TextureRowsFlipped);
            let mut image = texture_image(&shared.dir, t, flip);
            image.sampler = ImageSampler::Descriptor(material.sampler(&t.binding));
            let handle = images.add(image);
            material
                .set_texture(&t.binding, handle)
                .unwrap_or_else(|e| panic!("{}: {e}", case.label()));
        }
        textures_set[i] = true;
    }
}

#[test]
fn bevy_renders_the_examples_like_wgpu() {
    let dir = reference_dir();
    let scene = dir.join("scene.json");
    let text = std::fs::read_to_string(&scene).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; run render-check.sh (it writes the reference first)",
            scene.display()
        )
    });
    let check: Check = serde_json::from_str(&text).unwrap();
    let mut cases: Vec<Case> = check
        .cases
        .iter()
        .map(|spec| Case {
            spec: spec.clone(),
            control: None,
        })
        .collect();
    let spec = |name: &str| {
        check
            .cases
            .iter()
            .find(|c| c.name == name)
            .unwrap_or_else(|| panic!("no case {name}"))
            .clone()
    };
    for (name, control) in [
        ("ao_off", Control::LightReversed),
        ("brick_wall_bump_only", Control::LightReversed),
        ("brick_wall_bump_only", Control::NoModelTransform),
        ("brick_wall_bump_only", Control::TextureRowsFlipped),
        ("punctual", Control::CandelaAsLumens),
        ("punctual", Control::NoSpot),
    ] {
        cases.push(Case {
            spec: spec(name),
            control: Some(control),
        });
    }
    // The patterns the loader made, replaced by hand with the level-0 images of the same
    // material's unmipmapped case.
    cases.push(Case {
        spec: CaseSpec {
            textures: spec("brick_wall_bump_only").textures,
            ..spec("patterns_mipmapped")
        },
        control: Some(Control::LevelZeroPatterns),
    });
    let shared = Shared {
        dir: dir.clone(),
        check: check.clone(),
        readbacks: Readbacks::new(cases.len()),
        textures_set: Arc::new(Mutex::new(vec![false; cases.len()])),
        cases: cases.clone(),
        materials: Vec::new(),
        meshes: Vec::new(),
    };
    let (readbacks, textures_set) = (shared.readbacks.clone(), shared.textures_set.clone());

    // Hot reload: the app starts from `hot_reload_before.ron`'s text, and once every case is
    // drawn the file gets `hot_reload_after.ron`'s.
    let hot_file = dir.join("materials/hot_reload.ron");
    let read = |name: &str| {
        let path = dir.join("materials").join(name);
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    };
    let (hot_before, hot_after) = (read("hot_reload_before.ron"), read("hot_reload_after.ron"));
    std::fs::write(&hot_file, &hot_before).unwrap();
    let hot = cases
        .iter()
        .position(|c| c.spec.name == "hot_reload" && c.control.is_none())
        .expect("a hot_reload case");
    let hot_reference = check
        .cases
        .iter()
        .find(|c| c.name == "hot_reload_after")
        .expect("a hot_reload_after case")
        .reference
        .clone();

    let mut app = harness::headless_app(&dir, true); // the hot-reload case edits its file
    // The `file_textures` reference (the root package's tests/hosts/bevy_render.rs) samples
    // its PNG files at level 0, as Bevy's image loader leaves them; tests/mips.rs checks the
    // plugin's chains.
    app.insert_resource(shadeloom_bevy::MipFileTextures(false))
        .insert_resource(shared)
        .add_systems(Startup, setup)
        .add_systems(Update, set_textures);
    harness::start(&mut app);
    let adapter = app
        .world()
        .resource::<bevy::render::renderer::RenderAdapterInfo>();
    check_adapter(&check, adapter);
    println!(
        "adapter: {:?}, {} ({})",
        adapter.backend, adapter.name, adapter.driver_info
    );

    let clear = [255u8, 0, 255, 255];
    let drawn = |frame: &[u8]| frame.chunks(4).filter(|p| *p != clear).count();
    harness::run_until(&mut app, MAX_FRAMES, || {
        let textures_set = textures_set.lock().unwrap();
        readbacks
            .lock()
            .iter()
            .zip(textures_set.iter())
            .all(|(frames, set)| *set && settled(frames, clear))
    });
    let first = readbacks.last();

    // The edit reaches the app through Bevy's file watcher and asset server, which reload the
    // `.ron`; the plugin's loader recompiles it and the material is drawn with its new shader.
    std::fs::write(&hot_file, &hot_after).unwrap();
    let edited = std::time::Instant::now();
    let mut reloaded = None;
    while edited.elapsed().as_secs() < 60 {
        app.update();
        let all = readbacks.lock();
        let frames = &all[hot];
        let last = frames.last();
        if settled(frames, clear) && last != first[hot].as_ref() {
            reloaded = last.cloned();
            break;
        }
    }
    std::fs::write(&hot_file, &hot_before).unwrap();
    println!(
        "hot reload: {} after the edit",
        match &reloaded {
            Some(_) => format!("redrawn {:.1} s", edited.elapsed().as_secs_f32()),
            None => "never redrawn in 60 s".into(),
        }
    );

    let out = dir.join("bevy");
    std::fs::create_dir_all(&out).unwrap();
    let mut failures = Vec::new();
    let mut compared = 0;
    let hot_case = Case {
        spec: CaseSpec {
            name: "hot_reload (after the edit)".into(),
            reference: hot_reference,
            ..cases[hot].spec.clone()
        },
        control: None,
    };
    let results = cases
        .iter()
        .zip(first.iter())
        .chain([(&hot_case, &reloaded)]);
    for (case, last) in results {
        let label = case.label();
        let Some(last) = last else {
            failures.push(format!("{label}: never read back"));
            continue;
        };
        let bevy = unpadded(last, check.size);
        let reference = reference_pixels(&dir, &case.spec.reference);
        assert_eq!(bevy.len(), reference.len(), "{label}");
        let file = match case.control {
            Some(c) => format!("{}_control_{c:?}.png", case.spec.name),
            None => format!("{}.png", case.spec.name.replace([' ', '(', ')'], "_")),
        };
        save_png(&out.join(file), check.size, bevy.clone());
        let diffs: Vec<u8> = bevy
            .iter()
            .zip(&reference)
            .map(|(a, b)| a.abs_diff(*b))
            .collect();
        let worst = diffs.iter().copied().max().unwrap_or(0);
        let over = diffs
            .chunks(4)
            .filter(|p| p.iter().any(|d| *d > TOLERANCE))
            .count();
        let mean = diffs.iter().map(|d| f64::from(*d)).sum::<f64>() / diffs.len() as f64;
        let pixels = drawn(&bevy);
        let reference_pixels = drawn(&reference);
        println!(
            "{label}: {pixels} pixels drawn (reference {reference_pixels}), worst {worst}/255, \
             mean {mean:.3}/255, {over} pixels over {TOLERANCE}/255"
        );
        if case.control.is_some() {
            if over == 0 {
                failures.push(format!(
                    "{label}: the broken convention still matches; the comparison cannot see it"
                ));
            }
            continue;
        }
        // Enough of the picture is the material: a blank or missing draw cannot pass.
        if pixels < 200 || reference_pixels < 200 {
            failures.push(format!(
                "{label}: too little drawn ({pixels} pixels, reference {reference_pixels})"
            ));
        } else if over > 0 {
            failures.push(format!(
                "{label}: {over} pixels differ by more than {TOLERANCE}/255 (worst {worst}/255)"
            ));
        }
        compared += 1;
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(
        compared,
        check.cases.len() + 1,
        "every case compared, and the reload"
    );
    assert!(compared >= 21, "{compared} cases compared");
    for name in ["punctual", "patterns_mipmapped"] {
        assert!(
            check.cases.iter().any(|c| c.name == name),
            "the reference has the {name} case"
        );
    }
    // Bevy's file watcher thread panics when the app it reports to is gone: the app lives on
    // until the test process ends.
    std::mem::forget(app);
}
