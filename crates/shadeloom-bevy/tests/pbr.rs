//! The project's `pbr` node against Bevy's StandardMaterial under the same environment (issue
//! 20 item 4, the Bevy half; issue 23 item 2, the environment roles).
//!
//! One headless Bevy 0.20.1 app draws UV spheres (48 x 24, radius 1) with the same camera,
//! the same directional light and the same `EnvironmentMapLight`: `diffuse.ktx2` and
//! `specular.ktx2` that `shadeloom bake-ibl --lobe ggx --layout bevy` bakes from the bundled
//! assets/hdri/courtyard_256x128.hdr (the test runs the root package's release binary). Each
//! sphere is drawn twice, by tests/pbr/pbr_sphere.ron (`pbr`, a `ShadeloomMaterial`) and by a
//! StandardMaterial with the same base colour, metallic and perceptual roughness.
//!
//! - Bevy's loader: this crate's Bevy has no `ktx2` feature (adding it rebuilds bevy_image and
//!   everything above it), so the test reads the files with the `ktx2` crate into `Image`s laid
//!   out exactly as bevy_image 0.20.1's `ktx2_buffer_to_image` lays them (every level's bytes
//!   in file order, `TextureDataOrder::MipMajor`, `Rgba16Float`, six layers viewed as a cube;
//!   `--layout bevy` writes no supercompression, so Bevy would need `ktx2` without `zstd`).
//! - The shadeloom material's `@irradiance`, `@specular_ggx` and `@dfg` are not set by the
//!   test: the plugin makes them from the camera's `EnvironmentMapLight` (src/environment.rs).
//!   Without that the material is never drawn, and the comparison's drawn-pixel check fails.
//! - Units: the camera keeps Bevy's default exposure (EV100 9.7); the light's illuminance and
//!   the environment's `intensity` are both given over `exposure`, so that Bevy's shading sees
//!   the HDR's radiance and an illuminance of 2; the plugin writes the roles times intensity x
//!   exposure, and the standalone host gives the light times exposure, so shadeloom sees the
//!   same. `GlobalAmbientLight` is off (Bevy adds it to the StandardMaterial only).
//!
//! Each sphere is also drawn with the light alone and the environment alone (shadeloom's
//! `lights: 0` / `diffuse`, `specular: "none"`; Bevy's camera outside the light's layers /
//! without the environment), and the metal r 0.3 with shadeloom's analytic DFG, to measure
//! where the differences come from. The tolerance is per sphere (worst and mean): the two are
//! different shading models. Bevy adds multiple-scattering energy compensation (the rough
//! metal's x1.7 direct specular), weights the environment's diffuse by Edss (darker dielectric
//! rims), reads its DFG fit (no `dfg_lut` feature) and looks the specular cube up along
//! Frostbite's dominant direction; README.md (The render check) has the figures.
//!
//! Controls (must fail): the shadeloom sphere read with the wrong roughness mapping (`max_lod`
//! 2.5 where the chain has 6 levels: the roughness-to-mip map halved), and with Bevy's
//! specular cube given as it is (its faces in Bevy's axes: +Z and -Z swapped and mirrored).
//!
//! The same app draws tests/pbr/phong.rs's pictures: the plugin's `@specular` (the lecture's
//! Phong chain) and 2D `@environment`, baked from this light's specular cube, against
//! shadeloom's wgpu render of the same HDRI.
//!
//! Run with `render-check.sh` (or `cargo +nightly test --ignore-rust-version --test pbr`);
//! pictures in target/tmp/bevy-pbr-check/out.

use bevy::asset::RenderAssetUsages;
use bevy::camera::Exposure;
use bevy::camera::visibility::RenderLayers;
use bevy::image::ImageSampler;
use bevy::light::{EnvironmentMapLight, GlobalAmbientLight};
use bevy::prelude::*;
use bevy::render::render_resource::{
    Extent3d, TextureDataOrder, TextureDimension, TextureFormat, TextureViewDescriptor,
    TextureViewDimension,
};
use shadeloom_bevy::ShadeloomMaterial;
use shadeloom_core::reflect::BindingKind;
use std::path::{Path, PathBuf};

// Shared with tests/lit.rs and tests/tonemap.rs, which use its texture helpers.
#[allow(dead_code)]
#[path = "common/compare.rs"]
mod compare;
#[path = "common/harness.rs"]
mod harness;
#[path = "pbr/phong.rs"]
mod phong;
use compare::{CLEAR, compare, sphere};
use harness::{Readbacks, save_png, settled, unpadded};

const SIZE: u32 = 64;
// Every picture settles in about 10 frames; a material that fails to load never does.
const MAX_FRAMES: usize = 120;
const MIN_DRAWN: usize = 800;
/// Illuminance of the directional light as Bevy's shading sees it (times exposure).
const SUN: f32 = 2.0;

/// A sphere's material: linear base colour, metallic, perceptual roughness.
#[derive(Clone, Copy, Debug)]
struct Sphere {
    name: &'static str,
    base: [f32; 3],
    metallic: f32,
    roughness: f32,
    /// The stated tolerance against the StandardMaterial: worst channel difference and mean
    /// (both /255, over the whole picture), the measured figures (lavapipe, 2026-12-24) with
    /// a little room. Not rounding: the two are different shading models (module docs).
    worst: u8,
    mean: f64,
}

const SPHERES: [Sphere; 4] = [
    Sphere {
        name: "dielectric_r0.5",
        worst: 36,
        mean: 1.0,
        base: [0.8, 0.3, 0.2],
        metallic: 0.0,
        roughness: 0.5,
    },
    Sphere {
        name: "metal_r0.3",
        worst: 50,
        mean: 4.5,
        base: [0.95, 0.75, 0.4],
        metallic: 1.0,
        roughness: 0.3,
    },
    Sphere {
        name: "metal_r0.8",
        worst: 120,
        mean: 14.0,
        base: [0.9, 0.9, 0.9],
        metallic: 1.0,
        roughness: 0.8,
    },
    Sphere {
        name: "dielectric_r0.15",
        worst: 85,
        mean: 1.5,
        base: [0.2, 0.4, 0.8],
        metallic: 0.0,
        roughness: 0.15,
    },
];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Side {
    /// pbr_sphere.ron, the DFG table (`dfg: "lut"`), `max_lod` 5.
    Shadeloom,
    /// The same with `dfg: "analytic"` (Karis' fit, the one Bevy uses without `dfg_lut`).
    ShadeloomAnalytic,
    /// Control: `max_lod` 2.5.
    ShadeloomWrongLod,
    /// Control: `@specular_ggx` set by the test to Bevy's specular cube as it is.
    ShadeloomBevyAxes,
    Standard,
}

/// Which light the picture has: the sum, or one term alone (to measure where each sphere's
/// difference comes from).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Terms {
    /// The directional light and the environment.
    All,
    /// The environment only: shadeloom's `lights: 0`, Bevy's camera outside the light's layers.
    Ibl,
    /// The light only: shadeloom's `diffuse: "none"`, `specular: "none"`, Bevy's camera without
    /// an `EnvironmentMapLight`.
    Direct,
}

#[derive(Clone, Copy, Debug)]
struct Case {
    sphere: Sphere,
    side: Side,
    terms: Terms,
}

fn cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for terms in [Terms::All, Terms::Ibl, Terms::Direct] {
        for side in [Side::Shadeloom, Side::Standard] {
            for sphere in SPHERES {
                cases.push(Case {
                    sphere,
                    side,
                    terms,
                });
            }
        }
    }
    for side in [
        Side::ShadeloomAnalytic,
        Side::ShadeloomWrongLod,
        Side::ShadeloomBevyAxes,
    ] {
        cases.push(Case {
            sphere: SPHERES[1],
            side,
            terms: Terms::All,
        });
    }
    cases
}

/// The pixel count the report gives besides the worst and mean.
const TOLERANCE: u8 = 12;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The root package's release binary (`SHADELOOM_BIN` overrides).
fn shadeloom_bin() -> PathBuf {
    std::env::var_os("SHADELOOM_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target/release/shadeloom"))
}

/// Bakes the environment with the root package's release binary (`shadeloom bake-ibl --lobe
/// ggx --layout bevy`) and writes one material file per case.
fn asset_dir(cases: &[Case]) -> PathBuf {
    let dir = root().join("target/tmp/bevy-pbr-check");
    let ibl = dir.join("ibl");
    std::fs::create_dir_all(&ibl).unwrap();
    let bin = shadeloom_bin();
    let status = std::process::Command::new(&bin)
        .args(["bake-ibl", "--lobe", "ggx", "--layout", "bevy"])
        .args(["--specular-size", "64", "--levels", "6", "--samples", "512"])
        .args(["--irradiance-size", "32", "-o"])
        .arg(&ibl)
        .arg(root().join("assets/hdri/courtyard_256x128.hdr"))
        .status()
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e} (build it: cargo test --workspace --release --no-run, or set SHADELOOM_BIN)",
                bin.display()
            )
        });
    assert!(status.success(), "bake-ibl failed");
    let template = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/pbr/pbr_sphere.ron"),
    )
    .unwrap();
    for (i, c) in cases.iter().enumerate() {
        if c.side == Side::Standard {
            continue;
        }
        let s = c.sphere;
        let ron = template
            .replace(
                "BASE",
                &format!("[{:?}, {:?}, {:?}]", s.base[0], s.base[1], s.base[2]),
            )
            .replace("METALLIC", &format!("{:?}", s.metallic))
            .replace("ROUGHNESS", &format!("{:?}", s.roughness))
            .replace(
                "\"DFG\"",
                if c.side == Side::ShadeloomAnalytic {
                    "\"analytic\""
                } else {
                    "\"lut\""
                },
            )
            .replace(
                "\"lights\": 1, \"diffuse\": \"cube\", \"specular\": \"cube\"",
                match c.terms {
                    Terms::All => "\"lights\": 1, \"diffuse\": \"cube\", \"specular\": \"cube\"",
                    Terms::Ibl => "\"lights\": 0, \"diffuse\": \"cube\", \"specular\": \"cube\"",
                    Terms::Direct => "\"lights\": 1, \"diffuse\": \"none\", \"specular\": \"none\"",
                },
            )
            .replace(
                "MAX_LOD",
                if c.side == Side::ShadeloomWrongLod {
                    "2.5"
                } else {
                    "5.0"
                },
            );
        // The analytic fit reads no table, a picture without the environment no map.
        let unread: &[&str] = match (c.terms, c.side) {
            (Terms::Direct, _) => &["dfg_map", "irradiance_map", "specular_map", "max_lod"],
            (_, Side::ShadeloomAnalytic) => &["dfg_map"],
            _ => &[],
        };
        let ron = if !unread.is_empty() {
            ron.lines()
                .filter(|l| !unread.iter().any(|u| l.contains(u)))
                .collect::<Vec<_>>()
                .join("\n")
        } else {
            ron
        };
        std::fs::write(dir.join(format!("case{i}.ron")), ron).unwrap();
    }
    phong::write(&dir, &root(), &bin);
    dir
}

/// A `--layout bevy` KTX2 cube as bevy_image 0.20.1's `ktx2_buffer_to_image` makes it (no
/// supercompression, no transcoding: the levels' bytes back to back, mip-major).
fn load_ktx2_as_bevy(path: &Path) -> Image {
    let bytes = std::fs::read(path).unwrap();
    let reader = ktx2::Reader::new(&bytes[..]).unwrap();
    let header = reader.header();
    assert_eq!(header.format, Some(ktx2::Format::R16G16B16A16_SFLOAT));
    assert!(header.supercompression_scheme.is_none());
    assert_eq!(header.face_count, 6);
    let mut data = Vec::new();
    for level in reader.levels() {
        data.extend_from_slice(level.data);
    }
    let mut image = Image::new_uninit(
        Extent3d {
            width: header.pixel_width,
            height: header.pixel_height,
            depth_or_array_layers: 6,
        },
        TextureDimension::D2,
        TextureFormat::Rgba16Float,
        // Bevy's loader default (both worlds): the plugin reads the texels on the CPU.
        RenderAssetUsages::default(),
    );
    image.data = Some(data);
    image.data_order = TextureDataOrder::MipMajor;
    image.texture_descriptor.mip_level_count = header.level_count.max(1);
    image.texture_view_descriptor = Some(TextureViewDescriptor {
        dimension: Some(TextureViewDimension::Cube),
        ..default()
    });
    image
}

#[derive(Resource, Clone)]
struct Shared {
    cases: Vec<Case>,
    readbacks: Readbacks,
    dir: PathBuf,
}

/// The control whose `@specular_ggx` the test sets by hand, and the image it gets.
#[derive(Resource)]
struct BevyAxesControl {
    material: Handle<ShadeloomMaterial>,
    specular: Handle<Image>,
    done: bool,
}

fn setup(
    mut commands: Commands,
    shared: Res<Shared>,
    assets: Res<AssetServer>,
    mut images: ResMut<Assets<Image>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let exposure = Exposure::default();
    let diffuse = images.add(load_ktx2_as_bevy(&shared.dir.join("ibl/diffuse.ktx2")));
    let specular_image = load_ktx2_as_bevy(&shared.dir.join("ibl/specular.ktx2"));
    let specular = images.add(specular_image.clone());
    let mesh = meshes.add(sphere());
    // One light on every picture's layer: Bevy draws at most 10 directional lights in all,
    // whatever their layers.
    commands.spawn((
        DirectionalLight {
            illuminance: SUN / exposure.exposure(),
            shadow_maps_enabled: false,
            ..default()
        },
        Transform::IDENTITY.looking_to(Vec3::new(-0.6, -0.5, -0.8), Vec3::Y),
        RenderLayers::from_layers(
            &(0..shared.cases.len())
                .filter(|&i| shared.cases[i].terms != Terms::Ibl)
                .map(|i| i + 1)
                .collect::<Vec<_>>(),
        ),
    ));
    for (i, case) in shared.cases.iter().enumerate() {
        let (camera, layer, origin) = harness::sphere_view(
            &mut commands,
            &mut images,
            &shared.readbacks,
            i,
            SIZE,
            exposure,
        );
        if case.terms != Terms::Direct {
            commands.entity(camera).insert(EnvironmentMapLight {
                diffuse_map: diffuse.clone(),
                specular_map: specular.clone(),
                intensity: 1.0 / exposure.exposure(),
                rotation: Quat::IDENTITY,
                affects_lightmapped_mesh_diffuse: true,
            });
        }
        let entity = commands
            .spawn((
                Mesh3d(mesh.clone()),
                Transform::from_translation(origin),
                layer,
            ))
            .id();
        let s = case.sphere;
        if case.side == Side::Standard {
            commands
                .entity(entity)
                .insert(MeshMaterial3d(materials.add(StandardMaterial {
                    base_color: Color::linear_rgb(s.base[0], s.base[1], s.base[2]),
                    metallic: s.metallic,
                    perceptual_roughness: s.roughness,
                    ..default()
                })));
        } else {
            let material: Handle<ShadeloomMaterial> = assets.load(format!("case{i}.ron"));
            if case.side == Side::ShadeloomBevyAxes {
                commands.insert_resource(BevyAxesControl {
                    material: material.clone(),
                    specular: images.add(specular_image.clone()),
                    done: false,
                });
            }
            commands.entity(entity).insert(MeshMaterial3d(material));
        }
    }
    let light = EnvironmentMapLight {
        diffuse_map: diffuse,
        specular_map: specular,
        intensity: 1.0 / exposure.exposure(),
        rotation: Quat::IDENTITY,
        affects_lightmapped_mesh_diffuse: true,
    };
    phong::spawn(
        &mut commands,
        &mut images,
        &mut meshes,
        &assets,
        &shared.readbacks,
        shared.cases.len(),
        &light,
    );
}

/// The faces-swapped control: once its material has loaded, its `@specular_ggx` binding gets
/// Bevy's specular cube itself (in Bevy's axes), with the sampler the binding asks for.
fn set_bevy_axes_control(
    control: Option<ResMut<BevyAxesControl>>,
    mut materials: ResMut<Assets<ShadeloomMaterial>>,
    mut images: ResMut<Assets<Image>>,
) {
    let Some(mut control) = control else { return };
    if control.done {
        return;
    }
    let Some(mut material) = materials.get_mut(&control.material) else {
        return;
    };
    let binding = material
        .reflection
        .bindings
        .iter()
        .find_map(|b| match &b.kind {
            BindingKind::Texture { texture, .. } if texture.source == "@specular_ggx" => {
                Some(b.name.clone())
            }
            _ => None,
        })
        .expect("pbr_sphere.ron reads @specular_ggx");
    if let Some(mut image) = images.get_mut(&control.specular) {
        image.sampler = ImageSampler::Descriptor(material.sampler(&binding));
    }
    material
        .set_texture(&binding, control.specular.clone())
        .unwrap();
    control.done = true;
}

#[test]
fn pbr_matches_bevys_standard_material_under_the_same_environment() {
    let cases = cases();
    let dir = asset_dir(&cases);
    let shared = Shared {
        readbacks: Readbacks::new(cases.len() + phong::CASES.len()),
        cases: cases.clone(),
        dir: dir.clone(),
    };
    let readbacks = shared.readbacks.clone();
    let mut app = harness::headless_app(&dir, false);
    app.insert_resource(GlobalAmbientLight {
        brightness: 0.0,
        ..default()
    })
    .insert_resource(shared)
    .add_systems(Startup, setup)
    .add_systems(Update, set_bevy_axes_control);
    harness::start(&mut app);
    harness::run_until(&mut app, MAX_FRAMES, || {
        readbacks.lock().iter().all(|frames| settled(frames, CLEAR))
    });
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let pictures: Vec<Vec<u8>> = readbacks
        .last()
        .into_iter()
        .enumerate()
        .map(|(i, data)| {
            let pixels = data
                .map(|d| unpadded(&d, SIZE))
                .unwrap_or_else(|| vec![0; (SIZE * SIZE * 4) as usize]);
            let name = match cases.get(i) {
                Some(c) => format!("{i}_{}_{:?}_{:?}.png", c.sphere.name, c.side, c.terms),
                None => format!("{i}_phong_{}.png", phong::CASES[i - cases.len()].name),
            };
            save_png(&out.join(name), SIZE, pixels.clone());
            pixels
        })
        .collect();
    let index_terms = |name: &str, side: Side, terms: Terms| {
        cases
            .iter()
            .position(|c| c.sphere.name == name && c.side == side && c.terms == terms)
            .unwrap()
    };
    let index = |name: &str, side: Side| index_terms(name, side, Terms::All);
    let mut failures = Vec::new();
    let report = |label: &str, a: usize, b: usize| {
        let c = compare(&pictures[a], &pictures[b], TOLERANCE);
        let differ = compare(&pictures[a], &pictures[b], 1).over;
        println!(
            "{label}: {} pixels drawn on both sides, {differ} over 1/255, {} over \
             {TOLERANCE}/255, worst {}/255, mean {:.3}/255",
            c.drawn, c.over, c.worst, c.mean
        );
        c
    };
    for s in SPHERES {
        let std = index(s.name, Side::Standard);
        let c = report(
            &format!("{} pbr vs StandardMaterial", s.name),
            index(s.name, Side::Shadeloom),
            std,
        );
        if c.drawn < MIN_DRAWN {
            failures.push(format!("{}: only {} pixels drawn", s.name, c.drawn));
        } else if c.worst > s.worst || c.mean > s.mean {
            failures.push(format!(
                "{}: worst {}/255 (allowed {}), mean {:.3}/255 (allowed {})",
                s.name, c.worst, s.worst, c.mean, s.mean
            ));
        }
    }
    for s in SPHERES {
        for terms in [Terms::Ibl, Terms::Direct] {
            report(
                &format!("{} {terms:?} alone", s.name),
                index_terms(s.name, Side::Shadeloom, terms),
                index_terms(s.name, Side::Standard, terms),
            );
        }
    }
    let b = SPHERES[1].name;
    let std = index(b, Side::Standard);
    report(
        &format!("{b} analytic DFG vs StandardMaterial"),
        index(b, Side::ShadeloomAnalytic),
        std,
    );
    report(
        &format!("{b} analytic DFG vs the DFG table"),
        index(b, Side::ShadeloomAnalytic),
        index(b, Side::Shadeloom),
    );
    for side in [Side::ShadeloomWrongLod, Side::ShadeloomBevyAxes] {
        let c = report(
            &format!("control {side:?} vs StandardMaterial"),
            index(b, side),
            std,
        );
        // It must fail the sphere's own tolerance, on the worst and on the mean.
        let sphere = SPHERES[1];
        if c.drawn < MIN_DRAWN || c.worst <= sphere.worst || c.mean <= sphere.mean {
            failures.push(format!(
                "control {side:?}: {} pixels drawn, worst {}/255, mean {:.3}/255: within \
                 the tolerance",
                c.drawn, c.worst, c.mean
            ));
        }
    }
    phong::check(&pictures[cases.len()..], &dir, &mut failures);
    phong::report_equirect_resampling(&root());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    std::mem::forget(app);
}
