//! Issue 23: the standalone material's `@specular` (the lecture's Phong chain) and 2D
//! `@environment` (an equirect), which the plugin bakes from the `EnvironmentMapLight`'s
//! specular cube level 0 (src/bake.rs), against shadeloom's wgpu render of the same scene with
//! the environment baked from the HDRI itself (the root package's `shadeloom render --env`,
//! `EnvironmentOptions::default()`).
//!
//! Drawn in tests/pbr.rs's app, under its `EnvironmentMapLight` (the `--specular-size 64`
//! bake of courtyard_256x128.hdr): `examples/materials/ibl.ron` (`@irradiance` and `@specular`
//! at lod 2.2) and `examples/materials/mirror_equirect.ron` (the 2D `@environment` with its
//! mips, seam-safe gradients), on tests/pbr.rs's UV sphere, which the test writes as an OBJ
//! for the CLI, so both sides draw the same triangles; camera 3.2 m away on +Z, 40 degrees
//! (the CLI's orbit camera at yaw 0, pitch 0), black background, 64 x 64. Neither material
//! reads a light. The test sets no texture.
//!
//! Controls (must fail the tolerance on both the worst and the mean difference):
//! - `ibl_level0`: ibl.ron read at lod 0, the chain's mirror level where 2.2 is asked (a
//!   `@specular` without its filtered levels);
//! - `ibl_ggx`: ibl.ron with `@specular_ggx` as its `@specular` (the GGX chain of Bevy's own
//!   light, at the same lod: another lobe);
//! - `mirror_equirect_levo`: the equirect read with z negated (`levo`), i.e. in Bevy's axes.
//!
//! The engine-lit extension's 2D `@environment` (issue 23: its `@` roles load on their own):
//! `lit_mirror_equirect` is tests/pbr/lit_mirror_equirect.ron (the same mirror as the
//! extension's `emissive` over a black StandardMaterial, on a camera without the light, so Bevy
//! adds nothing), set no texture either; checked against the same wgpu reference and against
//! the standalone `mirror_equirect` in the same app ([`LIT_OVER`] pixels over [`LIT_WORST`]). Without the
//! plugin's filling it is never drawn (the drawn-pixel check fails); its control
//! `lit_mirror_equirect_levo` reads it in Bevy's axes.

use crate::compare::{compare, sphere};
use crate::harness::{Readbacks, sphere_view_through};
use bevy::camera::Exposure;
use bevy::mesh::{MeshVertexAttribute, VertexAttributeValues};
use bevy::prelude::*;
use shadeloom_bevy::{ShadeloomLit, ShadeloomMaterial};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug)]
pub struct Case {
    pub name: &'static str,
    /// The example material (examples/materials/NAME.ron) and its wgpu reference.
    example: &'static str,
    /// A text replacement in it (the controls).
    edit: Option<(&'static str, &'static str)>,
    control: bool,
    /// Drawn as the engine-lit extension (tests/pbr/lit_NAME.ron over a black
    /// StandardMaterial, its camera without the EnvironmentMapLight) instead of the example.
    lit: bool,
}

pub const CASES: [Case; 7] = [
    Case {
        name: "ibl",
        example: "ibl",
        edit: None,
        control: false,
        lit: false,
    },
    Case {
        name: "mirror_equirect",
        example: "mirror_equirect",
        edit: None,
        control: false,
        lit: false,
    },
    Case {
        name: "ibl_level0",
        example: "ibl",
        edit: Some(("\"lod\": 2.2", "\"lod\": 0.0")),
        control: true,
        lit: false,
    },
    Case {
        name: "ibl_ggx",
        example: "ibl",
        edit: Some(("source: \"@specular\"", "source: \"@specular_ggx\"")),
        control: true,
        lit: false,
    },
    Case {
        name: "mirror_equirect_levo",
        example: "mirror_equirect",
        edit: Some((
            "\"direction\": \"reflect\" }",
            "\"direction\": \"reflect\", \"levo\": true }",
        )),
        control: true,
        lit: false,
    },
    Case {
        name: "lit_mirror_equirect",
        example: "mirror_equirect",
        edit: None,
        control: false,
        lit: true,
    },
    Case {
        name: "lit_mirror_equirect_levo",
        example: "mirror_equirect",
        edit: Some((
            "\"direction\": \"reflect\" }",
            "\"direction\": \"reflect\", \"levo\": true }",
        )),
        control: true,
        lit: true,
    },
];

/// The stated tolerance per example: worst channel difference and mean (/255, over the whole
/// picture), the measured figures (lavapipe, 2026-12-25: ibl 2 / 0.051, mirror_equirect 91 /
/// 0.587) with a little room; README.md (The
/// render check) says where the differences come from.
fn tolerance(example: &str) -> (u8, f64) {
    match example {
        "ibl" => (4, 0.15),
        _ => (100, 0.7),
    }
}

/// The camera's distance on +Z (harness::sphere_view's).
const DISTANCE: f32 = 3.2;
const FOVY_DEGREES: f32 = 40.0;

/// Writes each case's material, the sphere as an OBJ, and the wgpu references
/// (`phong_ref_{example}.png`), rendered by the root package's release binary `bin`.
pub fn write(dir: &Path, root: &Path, bin: &Path) {
    for c in CASES {
        let source = if c.lit {
            Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/pbr/lit_{}.ron", c.example))
        } else {
            root.join(format!("examples/materials/{}.ron", c.example))
        };
        let text = std::fs::read_to_string(source).unwrap();
        let edited = match c.edit {
            Some((from, to)) => {
                let edited = text.replace(from, to);
                assert_ne!(edited, text, "{}: `{from}` is in {}.ron", c.name, c.example);
                edited
            }
            None => text,
        };
        std::fs::write(dir.join(format!("phong_{}.ron", c.name)), edited).unwrap();
    }
    let obj = dir.join("phong_sphere.obj");
    std::fs::write(&obj, obj_text(&sphere())).unwrap();
    for example in ["ibl", "mirror_equirect"] {
        let out = dir.join(format!("phong_ref_{example}.png"));
        let status = std::process::Command::new(bin)
            .arg("render")
            .arg(root.join(format!("examples/materials/{example}.ron")))
            .arg("--mesh")
            .arg(&obj)
            .arg("--env")
            .arg(root.join("assets/hdri/courtyard_256x128.hdr"))
            .args(["--size", "64x64", "--background", "0,0,0"])
            .arg("--distance")
            .arg(DISTANCE.to_string())
            .args(["--yaw", "0", "--pitch", "0"])
            .arg("-o")
            .arg(&out)
            .status()
            .unwrap_or_else(|e| panic!("{}: {e}", bin.display()));
        assert!(status.success(), "shadeloom render {example} failed");
    }
}

/// A Bevy mesh's positions, normals and UVs as OBJ text (one index per vertex; OBJ's v points
/// up, which the project's OBJ reader flips back).
fn obj_text(mesh: &Mesh) -> String {
    let attribute = |id: MeshVertexAttribute| match mesh.attribute(id.id) {
        Some(VertexAttributeValues::Float32x3(v)) => v.clone(),
        Some(VertexAttributeValues::Float32x2(v)) => v.iter().map(|t| [t[0], t[1], 0.0]).collect(),
        _ => panic!("the sphere has no {}", id.name),
    };
    let mut text = String::new();
    for p in attribute(Mesh::ATTRIBUTE_POSITION) {
        writeln!(text, "v {} {} {}", p[0], p[1], p[2]).unwrap();
    }
    for n in attribute(Mesh::ATTRIBUTE_NORMAL) {
        writeln!(text, "vn {} {} {}", n[0], n[1], n[2]).unwrap();
    }
    for t in attribute(Mesh::ATTRIBUTE_UV_0) {
        writeln!(text, "vt {} {}", t[0], 1.0 - t[1]).unwrap();
    }
    let indices: Vec<usize> = mesh
        .indices()
        .expect("the sphere is indexed")
        .iter()
        .collect();
    for f in indices.chunks(3) {
        let [a, b, c] = [f[0] + 1, f[1] + 1, f[2] + 1];
        writeln!(text, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}").unwrap();
    }
    text
}

/// Spawns the cases' pictures `first..first + CASES.len()` (tests/pbr.rs's row of scenes 100 m
/// apart, each camera 3.2 m in front of its sphere: the CLI's `--distance`), each camera under
/// `light`.
pub fn spawn(
    commands: &mut Commands,
    images: &mut Assets<Image>,
    meshes: &mut Assets<Mesh>,
    assets: &AssetServer,
    readbacks: &Readbacks,
    first: usize,
    light: &bevy::light::EnvironmentMapLight,
) {
    let mesh = meshes.add(sphere());
    for (k, c) in CASES.iter().enumerate() {
        let camera = spawn_sphere(
            commands,
            images,
            readbacks,
            first + k,
            &mesh,
            assets,
            format!("phong_{}.ron", c.name),
            c.lit,
        );
        if !c.lit {
            commands.entity(camera).insert(light.clone());
        }
    }
}

/// Picture `index`: its camera (the CLI's 40 degrees, 3.2 m away) and `mesh` drawn with the
/// material `file` loads, as the engine-lit extension over a black StandardMaterial when `lit`
/// (Bevy adds nothing to its emissive there without lights), else as a standalone
/// `ShadeloomMaterial`. Returns the camera. Shared with tests/hdri.rs.
#[allow(clippy::too_many_arguments)]
pub fn spawn_sphere(
    commands: &mut Commands,
    images: &mut Assets<Image>,
    readbacks: &Readbacks,
    index: usize,
    mesh: &Handle<Mesh>,
    assets: &AssetServer,
    file: String,
    lit: bool,
) -> Entity {
    let (camera, layer, origin) = sphere_view_through(
        commands,
        images,
        readbacks,
        index,
        crate::SIZE,
        Exposure::default(),
        FOVY_DEGREES,
    );
    let mut sphere = commands.spawn((
        Mesh3d(mesh.clone()),
        Transform::from_translation(origin),
        layer,
    ));
    if lit {
        sphere.insert(ShadeloomLit {
            base: StandardMaterial {
                base_color: Color::BLACK,
                ..default()
            },
            extension: assets.load(file),
        });
    } else {
        sphere.insert(MeshMaterial3d::<ShadeloomMaterial>(assets.load(file)));
    }
    camera
}

/// An 8-bit RGBA PNG's bytes.
pub fn read_png(path: &Path) -> Vec<u8> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(
        (info.color_type, info.bit_depth),
        (png::ColorType::Rgba, png::BitDepth::Eight),
        "{}",
        path.display()
    );
    buf.truncate(info.buffer_size());
    buf
}

/// Compares the cases' pictures (`pictures[k]` is case k) with their references; what fails
/// goes into `failures`.
pub fn check(pictures: &[Vec<u8>], dir: &Path, failures: &mut Vec<String>) {
    for (c, picture) in CASES.iter().zip(pictures) {
        let reference = read_png(&dir.join(format!("phong_ref_{}.png", c.example)));
        let (worst, mean) = tolerance(c.example);
        let r = compare(picture, &reference, worst);
        let differ = compare(picture, &reference, 0).over;
        println!(
            "phong {}{} vs the wgpu render of {}.ron: {} pixels drawn on both sides, {differ} \
             differ, {} over {worst}/255, worst {}/255, mean {:.3}/255",
            c.name,
            if c.control { " (control)" } else { "" },
            c.example,
            r.drawn,
            r.over,
            r.worst,
            r.mean
        );
        let within = r.worst <= worst && r.mean <= mean;
        if r.drawn < super::MIN_DRAWN {
            failures.push(format!("phong {}: only {} pixels drawn", c.name, r.drawn));
        } else if c.control && (r.worst <= worst || r.mean <= mean) {
            failures.push(format!(
                "phong control {}: worst {}/255, mean {:.3}/255: not beyond the tolerance \
                 ({worst}, {mean})",
                c.name, r.worst, r.mean
            ));
        } else if !c.control && !within {
            failures.push(format!(
                "phong {}: worst {}/255 (allowed {worst}), mean {:.3}/255 (allowed {mean})",
                c.name, r.worst, r.mean
            ));
        }
    }
    check_lit(pictures, failures);
}

/// The engine-lit mirror against the standalone one drawn in the same app (the same lookup of
/// the same role image, through Bevy's emissive): at most [`LIT_OVER`] pixels over
/// [`LIT_WORST`]/255 and a mean of at most [`LIT_MEAN`]/255. Measured (lavapipe, 2026-12-25):
/// 9 of 2608 pixels over 2/255, all on the silhouette's last pixel or two, where the mirror
/// direction turns fastest (the extension reflects about Bevy's `PbrInput` normal and view,
/// the standalone host about its own; worst 69/255 at a pixel next to the sun), mean 0.049/255;
/// the `levo` control: 2362 over, mean 24.99/255.
const LIT_WORST: u8 = 2;
const LIT_OVER: usize = 16;
const LIT_MEAN: f64 = 0.1;

/// The engine-lit cases against their standalone twins in the same app: the lookup must agree,
/// its `levo` control must not.
fn check_lit(pictures: &[Vec<u8>], failures: &mut Vec<String>) {
    let at = |name: &str| CASES.iter().position(|c| c.name == name).unwrap();
    let standalone = &pictures[at("mirror_equirect")];
    for (name, control) in [
        ("lit_mirror_equirect", false),
        ("lit_mirror_equirect_levo", true),
    ] {
        let r = compare(&pictures[at(name)], standalone, LIT_WORST);
        println!(
            "phong {name} (engine-lit) vs the standalone mirror_equirect in Bevy: {} pixels \
             drawn on both sides, {} over {LIT_WORST}/255, worst {}/255, mean {:.3}/255",
            r.drawn, r.over, r.worst, r.mean
        );
        let within = r.over <= LIT_OVER && r.mean <= LIT_MEAN;
        if r.drawn < super::MIN_DRAWN {
            failures.push(format!("phong {name}: only {} pixels drawn", r.drawn));
        } else if within == control {
            failures.push(format!(
                "phong {name}: {} pixels over {LIT_WORST}/255, mean {:.3}/255 against the \
                 standalone material (bound {LIT_OVER} pixels, {LIT_MEAN}; control: {control})",
                r.over, r.mean
            ));
        }
    }
}

/// What resampling to a cube of `n` and back to the plugin's equirect (src/bake.rs) does to
/// the HDRI the wgpu back end reads as it is, in the 8-bit sRGB the pictures store (each
/// channel clipped at 1): printed, for README.md. `shadeloom bake-ibl` makes Bevy's level 0
/// from the same area-filtered resampling to a cube.
pub fn report_equirect_resampling(root: &Path) {
    let hdri: PathBuf = root.join("assets/hdri/courtyard_256x128.hdr");
    let source = shadeloom_assets::env::load_equirect(&hdri).unwrap().image;
    let encode = shadeloom_assets::texture::linear_to_srgb8;
    for n in [64, 128] {
        let back = shadeloom_bevy::bake::equirect(&source.to_cube(n));
        let (mut worst, mut sum, mut over, mut count) = (0u8, 0u64, 0usize, 0usize);
        for y in 0..source.height() {
            for x in 0..source.width() {
                let a = source.texel(x, y);
                let b = back.sample_bilinear(source.texel_dir(x, y));
                for ch in 0..3 {
                    let d = encode(a[ch]).abs_diff(encode(b[ch]));
                    worst = worst.max(d);
                    sum += u64::from(d);
                    over += usize::from(d > 3);
                    count += 1;
                }
            }
        }
        println!(
            "phong: courtyard_256x128 through a cube of {n} and the {}x{} equirect: worst \
             {worst}/255, mean {:.3}/255, {over} of {count} channel values over 3/255 (8-bit \
             sRGB, clipped at 1)",
            back.width(),
            back.height(),
            sum as f64 / count as f64
        );
    }
}
