//! The `three` host in three.js (npm `three` 0.187.0, `tests/hosts/three/package.json`,
//! installed by `.ci/run` with `npm ci`) in headless Chromium: each example material's
//! generated module is imported, in turn, by one page that renders it as a three.js user would
//! (`three/harness.js`: a `BufferGeometry` from the harness quad's mesh data under three's
//! attribute names, three's `PerspectiveCamera`, `DirectionalLight` and `PointLight`,
//! `mesh.material = createMaterial(THREE, textures)`), and the picture must match the wgpu
//! (lavapipe) render of the same scene: the same camera (a 40 degree perspective look-at from
//! off the axis), the same model matrix (turned, moved and scaled unevenly, so a wrong normal
//! matrix shows) and the same lights, upright, with the quad counter-clockwise on screen.
//! Textures are the webgl2 test's texels (`webgl2/textures.rs`), handed to three as
//! `DataTexture` / `CubeTexture` with no sampler state: the module sets it.
//!
//! Tolerance: every channel within 3/255, as for WebGL 2; the materials whose implicit level
//! of detail or bevel filtering differs between SwiftShader and lavapipe have measured
//! allowances in [`EXCEPTIONS`]. Besides the examples, a point-light scene (a lit material with
//! only a point light in slot 0) and sRGB output (three's `linearToOutputTexel` against the wgpu
//! image encoded to sRGB) must match, and four controls must not: the module's view-to-world
//! light conversion undone, the back faces drawn, textures uploaded with `flipY`, and the
//! read-back left bottom row first.

use super::browser::{self, Difference, Exception, SIZE};
use super::webgl2::textures;
use super::{compile_with, example_materials, scratch, stem};
use glam::{Mat4, Vec3};
use shadeloom_core::back::{self, Target};
use shadeloom_wgpu::frame::{Camera, Light, Projection};
use shadeloom_wgpu::{FrameUniform, GpuMaterial, Scene, TargetFormat, test_renderer};
use std::path::{Path, PathBuf};

/// Shared with the three-tsl test, which measured the same on both of WebGPURenderer's backends.
pub(super) const BRICK_WALL_BUMP_ONLY: Exception = Exception {
    material: "brick_wall_bump_only",
    level_zero_only: false,
    // measured: 28 pixels over, largest 5.9/255 (level 0 only: 54 over, 12.4/255); three-tsl: 28
    // over, 5.9/255 on both backends
    pixels_over: 40,
    bound: 10.0 / 255.0,
    reason: "the normal map's bevels under a slanted view: the drivers' implicit mip choice \
             differs there",
};

/// Shared with the three-tsl test: the same pixel and value on all three of three's renderers
/// (WebGLRenderer, and WebGPURenderer on both backends), so it is in the inputs they share.
pub(super) const IBL_SUBGRAPH: Exception = Exception {
    material: "ibl_subgraph",
    level_zero_only: false,
    // measured: 1 pixel over, 3.05/255 at (42, 24) on every renderer, since the Phong chain's
    // sharp levels are sampled from the cube pyramid (before: 0 over, 2.75/255); since its
    // levels are summed over box-filtered cube levels (sharper than the sampled filter's blur
    // at the sun's rim), three-tsl on both backends: 1 over, 3.37/255 at (27, 10)
    pixels_over: 3,
    bound: 4.0 / 255.0,
    reason: "the specular chain's sharpest levels: at one pixel of the sun's rim the drivers' \
             trilinear filtering of them differs by just over 3/255",
};

/// The `ibl` example reads the same chain as `ibl_subgraph` (see there).
pub(super) const IBL: Exception = Exception {
    material: "ibl",
    level_zero_only: false,
    // measured on three-tsl, both backends: 1 pixel over, 3.10/255 at (27, 11), next to
    // ibl_subgraph's, since the Phong chain's levels are summed (before: 0 over)
    pixels_over: 3,
    bound: 4.0 / 255.0,
    reason: "as ibl_subgraph: one pixel of the sun's rim in the specular chain",
};

/// Measured on ANGLE/SwiftShader (three.js) vs lavapipe, 48 x 48, this scene.
const EXCEPTIONS: [Exception; 7] = [
    IBL_SUBGRAPH,
    Exception {
        material: "gltf_pbr",
        level_zero_only: false,
        // measured: 118 pixels over, largest 39.8/255
        pixels_over: 160,
        bound: 48.0 / 255.0,
        reason: "as gltf_ibl: the brick normal map (stand-in for the glTF asset's) turns the \
                 lookup direction sharply at the bevels, where the drivers' filtering of the \
                 HDR sun in the specular cube differs, here under GGX highlights as well",
    },
    Exception {
        material: "brick_wall",
        level_zero_only: false,
        // measured: 53 pixels over, largest 49.5/255 (level 0 only: 74 over, 49.9/255)
        pixels_over: 70,
        bound: 64.0 / 255.0,
        reason: "parallax + normal map on the 256 px bricks at 48 px, seen at a slant: at the \
                 bevels the drivers' mip choice and gradient lookups differ; the pictures agree \
                 by eye",
    },
    BRICK_WALL_BUMP_ONLY,
    Exception {
        material: "gltf_ibl",
        level_zero_only: false,
        // measured: 319 pixels over, largest 35.7/255 (level 0 only: 189 over, 225/255)
        pixels_over: 400,
        bound: 48.0 / 255.0,
        reason: "the brick normal map turns the lookup direction sharply at the bevels, where \
                 the drivers' filtering of the HDR sun in the specular cube differs; the \
                 pictures agree by eye",
    },
    Exception {
        material: "mirror_cube",
        level_zero_only: true,
        // measured: level 0 only 110 pixels over, largest 56.2/255 (with mips 271, 185/255)
        pixels_over: 140,
        bound: 72.0 / 255.0,
        reason: "a mirror magnifies the 32 px cube: at the HDR sky's edges a sub-texel \
                 difference in the drivers' cube lookup (GL allows 8 bits of sub-texel \
                 precision) is a large colour step; level of detail left out",
    },
    Exception {
        material: "mirror_equirect",
        level_zero_only: false,
        // measured: 110 pixels over, largest 34.2/255 (level 0 only: 170 over, 102/255)
        pixels_over: 140,
        bound: 48.0 / 255.0,
        reason: "as mirror_cube, on the equirect (and across its atan2 seam)",
    },
];

/// One way to break a convention; the picture must then differ.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Control {
    LightInViewSpace,
    BackSide,
    FlipY,
    RowsBottomFirst,
}

impl Control {
    fn name(self) -> &'static str {
        match self {
            Control::LightInViewSpace => "light_in_view_space",
            Control::BackSide => "back_side",
            Control::FlipY => "flip_y",
            Control::RowsBottomFirst => "rows_bottom_first",
        }
    }
}

struct Case {
    material: PathBuf,
    lights: Vec<Light>,
    output_srgb: bool,
    control: Option<Control>,
}

impl Case {
    fn name(&self) -> String {
        let mut name = stem(&self.material);
        if self.lights.iter().all(|l| matches!(l, Light::Point { .. })) {
            name.push_str(" (point light)");
        }
        if self.output_srgb {
            name.push_str(" (sRGB output)");
        }
        if let Some(c) = self.control {
            name.push_str(&format!(" (control: {})", c.name()));
        }
        name
    }
}

/// The scene of the three.js check (the Bevy render check draws the same).
pub(super) fn scene(lights: Vec<Light>) -> Scene {
    Scene {
        camera: Camera {
            eye: Vec3::new(0.35, 0.25, 1.9),
            target: Vec3::ZERO,
            up: Vec3::Y,
            projection: Projection::Perspective {
                fovy: 40f32.to_radians(),
                near: 0.05,
                far: 100.0,
            },
        },
        model: Mat4::from_translation(Vec3::new(0.05, -0.04, 0.0))
            * Mat4::from_rotation_y(0.3)
            * Mat4::from_scale(Vec3::new(1.3, 1.0, 1.0)),
        lights,
    }
}

/// The case's lights as the harnesses' `lights` (harness.js `addLights`).
pub(super) fn lights_json(lights: &[Light]) -> serde_json::Value {
    lights
        .iter()
        .map(|l| match *l {
            Light::Directional { towards, color } => serde_json::json!({
                "type": "directional", "towards": towards.to_array(), "color": color.to_array(),
            }),
            Light::Point {
                position,
                color,
                range,
            } => serde_json::json!({
                "type": "point", "position": position.to_array(), "color": color.to_array(),
                "distance": range,
            }),
            Light::Spot { .. } => unreachable!("the wgpu comparisons have no spot light"),
        })
        .collect()
}

/// The directory of the npm install, or `None` (a failure with CI=true) when three is missing.
pub(super) fn three_module() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/hosts/three");
    let module = dir.join("node_modules/three/build/three.module.js");
    if module.is_file() {
        return Some(module);
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!(
            "{} is missing; CI must run `npm ci --prefix {}`",
            module.display(),
            dir.display()
        );
    }
    eprintln!("skipping: three.js is not installed (npm ci --prefix tests/hosts/three)");
    None
}

/// The page: the cases (each naming its generated module), then a module importing three and
/// the harness, which renders the cases one after another. A timer keeps Chromium's virtual
/// clock ticking while the page works, so `--dump-dom` waits for every case.
fn page(cases: &[serde_json::Value], three: &Path) -> String {
    let harness = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/hosts/three/harness.js");
    let json = serde_json::Value::from(cases.to_vec())
        .to_string()
        .replace("</", "<\\/");
    format!(
        "<!doctype html><html><body><pre id=\"out\">NOT RUN</pre>\
         <script>window.CASES = {json};</script>\
         <script type=\"module\">\
         import * as THREE from \"file://{}\";\
         import {{ report }} from \"file://{}\";\
         const keepAlive = setInterval(() => {{}}, 1);\
         await report(THREE, window.CASES);\
         clearInterval(keepAlive);\
         </script></body></html>",
        three.display(),
        harness.display()
    )
}

/// The Chromium flags of the three.js pages: file modules, and a virtual clock for
/// `--dump-dom` to wait on: the page's timer ticks it (a millisecond a tick, while the page
/// waits on a module import) until every case is done, far under this budget.
pub(super) const PAGE_FLAGS: [&str; 2] = [
    "--allow-file-access-from-files",
    "--virtual-time-budget=1000000",
];

#[test]
fn three_host_renders_like_wgpu_in_three_js() {
    if !browser::have_chromium() {
        return;
    }
    let Some(three) = three_module() else {
        return;
    };
    let Some(renderer) = test_renderer() else {
        return;
    };
    let dir = scratch("three");
    let quad = browser::harness_scene().mesh();
    let mesh_json = browser::mesh_json(&quad);
    let gpu_mesh = renderer.upload_mesh(&quad).unwrap();
    let target = renderer
        .create_target(SIZE, SIZE, TargetFormat::Rgba32Float)
        .unwrap();
    let env = textures::environment();
    let lights = vec![
        Light::directional(Vec3::new(0.4, 0.6, 1.0), Vec3::new(1.0, 0.9, 0.8)),
        Light::point(Vec3::new(-0.6, 0.8, 1.2), Vec3::new(0.5, 0.6, 0.9)),
    ];
    let example = |name: &str| {
        example_materials()
            .into_iter()
            .find(|p| stem(p) == name)
            .unwrap_or_else(|| panic!("no example {name}"))
    };
    let mut cases: Vec<Case> = example_materials()
        .into_iter()
        .map(|material| Case {
            material,
            lights: lights.clone(),
            output_srgb: false,
            control: None,
        })
        .collect();
    let point_only = vec![Light::point(
        Vec3::new(-0.6, 0.8, 1.2),
        Vec3::new(0.5, 0.6, 0.9),
    )];
    cases.push(Case {
        material: example("ao_off"),
        lights: point_only,
        output_srgb: false,
        control: None,
    });
    cases.push(Case {
        material: example("ao_ambient"),
        lights: lights.clone(),
        output_srgb: true,
        control: None,
    });
    for (material, control) in [
        ("ao_off", Control::LightInViewSpace),
        ("ao_off", Control::BackSide),
        ("brick_wall_bump_only", Control::FlipY),
        ("ao_ambient", Control::RowsBottomFirst),
    ] {
        cases.push(Case {
            material: example(material),
            lights: lights.clone(),
            output_srgb: false,
            control: Some(control),
        });
    }

    // Every case is rendered with wgpu first, then the browser renders them all in one page
    // (one Chromium start); each case also gets a page of its own to open when it fails.
    let mut pending = Vec::new();
    let mut page_cases = Vec::new();
    for (i, case) in cases.iter().enumerate() {
        let m = compile_with(&case.material, "three");
        let exception = EXCEPTIONS
            .iter()
            .find(|e| e.material == stem(&case.material))
            .filter(|_| case.control.is_none());
        let level_zero_only = exception.is_some_and(|e| e.level_zero_only);
        let (mut resources, texture_json) = textures::textures(
            &renderer,
            &m,
            &env,
            case.material.parent().unwrap(),
            false,
            level_zero_only,
        );
        let files = back::write(&m, Target::GlslEs300).unwrap();
        let generated = dir.join(format!("case{i}_{}.js", stem(&case.material)));
        std::fs::write(&generated, files[0].contents.as_bytes()).unwrap();
        let scene = scene(case.lights.clone());
        let c = scene.camera;
        let Projection::Perspective { fovy, near, far } = c.projection else {
            unreachable!("a perspective camera")
        };
        let json = serde_json::json!({
            "module": format!("file://{}", generated.display()),
            "size": SIZE,
            "mesh": mesh_json,
            "model": scene.model.to_cols_array(),
            "camera": {
                "eye": c.eye.to_array(), "target": c.target.to_array(), "up": c.up.to_array(),
                "fovy_degrees": fovy.to_degrees(), "near": near, "far": far,
            },
            "lights": lights_json(&case.lights),
            "textures": texture_json,
            "output_srgb": case.output_srgb,
            "level_zero_only": level_zero_only,
            "control": case.control.map(Control::name),
        });
        let html = dir.join(format!("case{i}_{}.html", stem(&case.material)));
        std::fs::write(&html, page(std::slice::from_ref(&json), &three)).unwrap();
        page_cases.push(json);

        let material = GpuMaterial::from_compiled(&renderer, &m, &mut resources).unwrap();
        let frame = FrameUniform::new(&scene, 1.0).unwrap();
        renderer
            .render(&material, &gpu_mesh, &frame, &target, [1.0, 0.0, 1.0, 1.0])
            .unwrap();
        let readback = renderer.read_target(&target).unwrap();
        let textured = m.reflection.textures().next().is_some();
        pending.push((case, exception, textured, html, readback));
    }
    let all = dir.join("all.html");
    std::fs::write(&all, page(&page_cases, &three)).unwrap();
    let out = browser::chromium(&all, &PAGE_FLAGS);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), pending.len(), "one line per case: {out:.200}");

    let mut tally = browser::Tally::default();
    for ((case, exception, textured, html, readback), line) in pending.into_iter().zip(lines) {
        let name = case.name();
        let pixels = browser::pixels(&name, line);
        let d = if case.output_srgb {
            let image = readback.to_srgb8();
            Difference::between(
                |x, y, c| f32::from(image.get_pixel(x, y).0[c]) / 255.0,
                &pixels,
            )
        } else {
            let image = readback.to_linear_f32();
            Difference::between(|x, y, c| image.get_pixel(x, y).0[c], &pixels)
        };
        println!("{}", d.report(&name));
        if case.control.is_some() {
            tally.control(&name, &d);
            continue;
        }
        tally.check("three.js", &name, &d, exception, textured, &html);
    }
    assert_eq!(tally.controls(), 4, "every control ran");
    tally.finish(15, 8);
    std::fs::remove_dir_all(&dir).ok();
}

/// The reflection's three.js names (uniforms, textures, attributes, output) are the ones the
/// module's GLSL declares or three's prelude declares for it; no `#version`, GLSL3 selected.
#[test]
fn three_reflection_names_are_the_modules() {
    let prelude = ["position", "normal", "uv"];
    for path in example_materials() {
        let name = stem(&path);
        let m = compile_with(&path, "three");
        let files = back::write(&m, Target::GlslEs300).unwrap();
        assert_eq!(files.len(), 1, "{name}: one module");
        assert_eq!(files[0].extension, "js");
        let js = files[0].contents.text().unwrap();
        assert!(!js.contains("#version"), "{name}: three adds #version");
        assert!(js.contains("glslVersion: THREE.GLSL3"), "{name}");
        assert!(
            js.contains("export function createMaterial(THREE"),
            "{name}"
        );
        let names = m
            .reflection
            .targets
            .iter()
            .find(|t| t.target == Target::GlslEs300.name())
            .unwrap_or_else(|| panic!("{name}: no glsl-es300 names"));
        assert_eq!(names.bindings.len(), m.reflection.bindings.len());
        for slot in &names.bindings {
            if let Some(n) = &slot.name {
                assert!(
                    js.contains(&format!("uniform Material {n};"))
                        || js.contains(&format!("sampler2D {n};"))
                        || js.contains(&format!("samplerCube {n};")),
                    "{name}: uniform {n} not declared"
                );
            }
        }
        for (_, a) in &names.attributes {
            assert!(
                prelude.contains(&a.as_str()) || js.contains(&format!(" {a};")),
                "{name}: attribute {a} not declared"
            );
        }
        let output = names.fragment_output.as_deref().unwrap();
        assert!(js.contains(&format!("out vec4 {output};")), "{name}");
    }
}
