//! Issue 23: the environment named in the RON file (`environment: "courtyard_256x128.hdr"`,
//! core's `EnvironmentSource`) as the source of the environment roles, in an app with no
//! `EnvironmentMapLight` at all. The plugin's loader reads the HDRI and bakes the roles the
//! material reads (src/hdri.rs: the wgpu back end's default bakes); the pictures are compared
//! with `shadeloom render --env` of the same HDRI (the root package's release binary, through
//! tests/pbr/phong.rs's `write`: same sphere as an OBJ, same camera, 64 x 64, black).
//!
//! Cases (the test writes each material: the example with an `environment` line added):
//! - `ibl`: examples/materials/ibl.ron (`@irradiance` and `@specular` cubes);
//! - `mirror_equirect`: examples/materials/mirror_equirect.ron (the 2D `@environment`);
//! - `lit_mirror_equirect`: tests/pbr/lit_mirror_equirect.ron, the same mirror as the engine-lit
//!   extension's `emissive` over a black StandardMaterial;
//! - controls: `mirror_equirect_sunset` names another bundled HDRI (must fail the tolerance);
//!   `ibl_unnamed` is ibl.ron without the line (must never be drawn: with no scene light
//!   nothing else fills its roles);
//! - `missing`: names a file that is not there: the load fails naming the RON position.
//!
//! Run with `render-check.sh` (or `cargo +nightly test --ignore-rust-version --test hdri`);
//! pictures in target/tmp/bevy-hdri-check/out.

use bevy::asset::LoadState;
use bevy::light::GlobalAmbientLight;
use bevy::prelude::*;
use shadeloom_bevy::ShadeloomMaterial;
use std::path::{Path, PathBuf};

#[allow(dead_code)]
#[path = "common/compare.rs"]
mod compare;
#[allow(dead_code)]
#[path = "common/harness.rs"]
mod harness;
#[allow(dead_code)]
#[path = "pbr/phong.rs"]
mod phong;
use compare::{CLEAR, compare, sphere};
use harness::{Readbacks, save_png, settled, unpadded};

const SIZE: u32 = 64;
const MIN_DRAWN: usize = 800;
const MAX_FRAMES: usize = 120;
const HDRI: &str = "courtyard_256x128.hdr";

#[derive(Clone, Copy, Debug, PartialEq)]
enum Expect {
    /// Within the tolerance of the wgpu render.
    Match,
    /// Drawn, and beyond the tolerance on the worst and the mean.
    Differ,
    /// Never drawn.
    Undrawn,
}

#[derive(Clone, Copy, Debug)]
struct Case {
    name: &'static str,
    /// The material: examples/materials/NAME.ron, or tests/pbr/NAME.ron when `lit`.
    source: &'static str,
    /// The wgpu reference (phong_ref_NAME.png).
    reference: &'static str,
    /// The HDRI named in the file, if any.
    hdri: Option<&'static str>,
    lit: bool,
    expect: Expect,
}

const CASES: [Case; 5] = [
    Case {
        name: "ibl",
        source: "ibl",
        reference: "ibl",
        hdri: Some(HDRI),
        lit: false,
        expect: Expect::Match,
    },
    Case {
        name: "mirror_equirect",
        source: "mirror_equirect",
        reference: "mirror_equirect",
        hdri: Some(HDRI),
        lit: false,
        expect: Expect::Match,
    },
    Case {
        name: "lit_mirror_equirect",
        source: "lit_mirror_equirect",
        reference: "mirror_equirect",
        hdri: Some(HDRI),
        lit: true,
        expect: Expect::Match,
    },
    Case {
        name: "mirror_equirect_sunset",
        source: "mirror_equirect",
        reference: "mirror_equirect",
        hdri: Some("sunset_256x128.hdr"),
        lit: false,
        expect: Expect::Differ,
    },
    Case {
        name: "ibl_unnamed",
        source: "ibl",
        reference: "ibl",
        hdri: None,
        lit: false,
        expect: Expect::Undrawn,
    },
];

/// The stated tolerance against the wgpu render: worst channel difference and mean (/255).
/// Measured (lavapipe, 2026-12-25): ibl worst 1/255 (56 pixels differ, mean 0.003/255),
/// mirror_equirect worst 1 (34 differ, mean 0.002), lit_mirror_equirect worst 1 (50 differ,
/// mean 0.003): the same bakes, stored RGBA16F here and RGBA32F there. The sunset control:
/// worst 249/255, mean 37.07/255.
const WORST: u8 = 2;
const MEAN: f64 = 0.05;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `text` with `environment: "hdri",` before its outputs.
fn with_environment(text: &str, hdri: &str) -> String {
    let named = text.replacen(
        "\n    outputs:",
        &format!("\n    environment: \"{hdri}\",\n    outputs:"),
        1,
    );
    assert_ne!(named, text, "the material has an `outputs:` line");
    named
}

/// Writes the cases' materials, the HDRIs beside them and the wgpu references.
fn asset_dir() -> PathBuf {
    let dir = root().join("target/tmp/bevy-hdri-check");
    std::fs::create_dir_all(&dir).unwrap();
    for hdri in [HDRI, "sunset_256x128.hdr"] {
        std::fs::copy(root().join("assets/hdri").join(hdri), dir.join(hdri)).unwrap();
    }
    for c in CASES {
        let source = if c.lit {
            Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/pbr/{}.ron", c.source))
        } else {
            root().join(format!("examples/materials/{}.ron", c.source))
        };
        let text = std::fs::read_to_string(source).unwrap();
        let text = match c.hdri {
            Some(hdri) => with_environment(&text, hdri),
            None => text,
        };
        std::fs::write(dir.join(format!("hdri_{}.ron", c.name)), text).unwrap();
    }
    let missing =
        std::fs::read_to_string(root().join("examples/materials/mirror_equirect.ron")).unwrap();
    std::fs::write(
        dir.join("hdri_missing.ron"),
        with_environment(&missing, "not_there.hdr"),
    )
    .unwrap();
    let bin = std::env::var_os("SHADELOOM_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target/release/shadeloom"));
    phong::write(&dir, &root(), &bin);
    dir
}

#[derive(Resource, Clone)]
struct Shared {
    readbacks: Readbacks,
}

#[derive(Resource)]
struct Missing(Handle<ShadeloomMaterial>);

fn setup(
    mut commands: Commands,
    shared: Res<Shared>,
    assets: Res<AssetServer>,
    mut images: ResMut<Assets<Image>>,
    mut meshes: ResMut<Assets<Mesh>>,
) {
    let mesh = meshes.add(sphere());
    for (i, c) in CASES.iter().enumerate() {
        phong::spawn_sphere(
            &mut commands,
            &mut images,
            &shared.readbacks,
            i,
            &mesh,
            &assets,
            format!("hdri_{}.ron", c.name),
            c.lit,
        );
    }
    commands.insert_resource(Missing(assets.load("hdri_missing.ron")));
}

#[test]
fn the_environment_named_in_the_ron_file_lights_the_material() {
    let dir = asset_dir();
    let readbacks = Readbacks::new(CASES.len());
    let mut app = harness::headless_app(&dir, false);
    app.insert_resource(GlobalAmbientLight {
        brightness: 0.0,
        ..default()
    })
    .insert_resource(Shared {
        readbacks: readbacks.clone(),
    })
    .add_systems(Startup, setup);
    harness::start(&mut app);
    harness::run_until(&mut app, MAX_FRAMES, || {
        let frames = readbacks.lock();
        CASES
            .iter()
            .zip(frames.iter())
            .all(|(c, f)| c.expect == Expect::Undrawn || settled(f, CLEAR))
    });
    // The undrawn control gets as many frames again to show up.
    harness::run_until(&mut app, 20, || false);

    let mut failures = Vec::new();
    let handle = app.world().resource::<Missing>().0.clone();
    match app.world().resource::<AssetServer>().load_state(&handle) {
        LoadState::Failed(e) => {
            let message = e.to_string();
            println!("hdri_missing.ron: {message}");
            if !(message.contains("hdri_missing.ron:") && message.contains("`not_there.hdr`")) {
                failures.push(format!(
                    "hdri_missing.ron failed without its position: {message}"
                ));
            }
        }
        other => failures.push(format!("hdri_missing.ron did not fail: {other:?}")),
    }

    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    for (c, data) in CASES.iter().zip(readbacks.last()) {
        let picture = data
            .map(|d| unpadded(&d, SIZE))
            .unwrap_or_else(|| vec![0; (SIZE * SIZE * 4) as usize]);
        save_png(&out.join(format!("{}.png", c.name)), SIZE, picture.clone());
        let reference = phong::read_png(&dir.join(format!("phong_ref_{}.png", c.reference)));
        let r = compare(&picture, &reference, WORST);
        let differ = compare(&picture, &reference, 0).over;
        println!(
            "{} ({:?}) vs the wgpu render of {} under {}: {} pixels drawn on both sides, \
             {differ} differ, {} over {WORST}/255, worst {}/255, mean {:.3}/255",
            c.name, c.expect, c.reference, HDRI, r.drawn, r.over, r.worst, r.mean
        );
        let within = r.worst <= WORST && r.mean <= MEAN;
        let drawn = r.drawn >= MIN_DRAWN;
        let ok = match c.expect {
            Expect::Match => drawn && within,
            Expect::Differ => drawn && r.worst > WORST && r.mean > MEAN,
            Expect::Undrawn => r.drawn == 0,
        };
        if !ok {
            failures.push(format!(
                "{}: expected {:?}; {} pixels drawn, worst {}/255, mean {:.3}/255",
                c.name, c.expect, r.drawn, r.worst, r.mean
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    std::mem::forget(app);
}
