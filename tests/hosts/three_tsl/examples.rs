//! Every example material through `createNodeMaterial` on both backends against the wgpu
//! (lavapipe) render of the `three` host's scene, the flat-normals brick wall, and the
//! hemisphere node fed from three's `HemisphereLight` and `AmbientLight` (see the parent's docs).

use super::page::{camera_json, render_in_browser, url};
use super::{BACKENDS, three_dir};
use crate::hosts::browser::{self, Difference, Exception, SIZE};
use crate::hosts::webgl2::textures;
use crate::hosts::{compile_with, example_materials, scratch, stem};
use glam::Vec3;
use shadeloom_core::back::{self, Target};
use shadeloom_wgpu::frame::Light;
use shadeloom_wgpu::{FrameUniform, GpuMaterial, TargetFormat, test_renderer};
use std::path::PathBuf;

/// Measured on three.js's WebGPURenderer (ANGLE or Dawn on SwiftShader) vs lavapipe, 48 x 48,
/// the `three` host's scene; each holds on both backends.
const EXCEPTIONS: [Exception; 8] = [
    Exception {
        material: "brick_wall",
        level_zero_only: false,
        // measured: webgl 53 pixels over, largest 49.5/255; webgpu 28 over, 46.9/255 (the
        // `three` host's ShaderMaterial: the same 53 over, 49.5/255); with the layer count
        // fixed at 32 the same (so not the floor() of the count), and the march alone
        // (albedo at its uv, no lighting) 20 over, 66/255 at the same bevels
        pixels_over: 60,
        bound: 52.0 / 255.0,
        reason: "not the host: the harness quad's corner normals (tilted 58 degrees, the \
                 tangent not orthogonal to them) put the eye at or below the tangent plane at \
                 every corner (normalized tangent-space view z 0.07, -0.03, -0.18, -0.12), so \
                 the march runs at the 0.05 view-z clamp over the whole quad: offsets up to \
                 0.8 UV, 32 layers of 6 texels, where the drivers' interpolation of the \
                 shrinking view vector (which agrees to 1.85/255 drawn as a colour, the uv to \
                 0.63/255) moves the intersection across a bevel; the flat-normals case, \
                 well-conditioned, gives 7.9/255",
    },
    crate::hosts::three::BRICK_WALL_BUMP_ONLY,
    crate::hosts::three::IBL_SUBGRAPH,
    crate::hosts::three::IBL,
    Exception {
        material: "gltf_ibl",
        level_zero_only: false,
        // measured: 208 pixels over, largest 34.7/255 on both backends (every cube level on
        // both: see the harness's cube faces; the WebGL one at level 0 only gave 189 over,
        // 225/255)
        pixels_over: 260,
        bound: 48.0 / 255.0,
        reason: "the brick normal map turns the lookup direction sharply at the bevels, where \
                 the drivers' filtering of the HDR sun in the specular cube differs (as for the \
                 `three` host)",
    },
    Exception {
        material: "gltf_pbr",
        level_zero_only: false,
        // measured: 96 pixels over, largest 37.8/255 on both backends
        pixels_over: 130,
        bound: 52.0 / 255.0,
        reason: "as gltf_ibl, under GGX highlights as well",
    },
    Exception {
        material: "mirror_cube",
        level_zero_only: true,
        // measured with mips: webgpu 272 pixels over, largest 185/255
        pixels_over: 140,
        bound: 72.0 / 255.0,
        reason: "a mirror magnifies the 32 px cube: at the HDR sky's edges a sub-texel \
                 difference in the drivers' cube lookup is a large colour step; level of detail \
                 left out",
    },
    Exception {
        material: "mirror_equirect",
        level_zero_only: false,
        // measured: 110 pixels over, largest 34.2/255 (both backends), as the `three` host's
        pixels_over: 140,
        bound: 48.0 / 255.0,
        reason: "as mirror_cube, on the equirect (and across its atan2 seam)",
    },
];

/// One example case: its material, backend, mesh and control.
struct Case {
    material: PathBuf,
    backend: &'static str,
    /// The harness quad with one normal everywhere (the vertex-stage tangent frame the same
    /// at every vertex).
    flat_normals: bool,
    /// `flip_y` (three's own flag, WebGL backend), `flipped_texture` (the texels handed over
    /// upside down), `rows_bottom_first` or `swapped_hemisphere` (the page's HemisphereLight
    /// with sky and ground swapped).
    control: Option<&'static str>,
    /// The page's scene also holds [`HEMISPHERE`]'s lights, which the module's scene-fed
    /// parameters read; the wgpu side gets the values they must become.
    hemisphere_lights: bool,
}

/// A three `HemisphereLight` (sky, ground, intensity, position) and an `AmbientLight` (colour,
/// intensity) for the scene-fed hemisphere case.
struct HemisphereScene {
    sky: [f32; 3],
    ground: [f32; 3],
    intensity: f32,
    position: [f32; 3],
    ambient: [f32; 3],
    ambient_intensity: f32,
}

const HEMISPHERE: HemisphereScene = HemisphereScene {
    sky: [0.6, 0.72, 0.95],
    ground: [0.25, 0.2, 0.15],
    intensity: 2.0,
    position: [0.4, 1.0, 0.3],
    ambient: [0.1, 0.1, 0.12],
    ambient_intensity: 1.0,
};

impl HemisphereScene {
    /// The page's lights (harness.js `addLights`), sky and ground swapped when `swapped`.
    fn json(&self, swapped: bool) -> [serde_json::Value; 2] {
        let (sky, ground) = if swapped {
            (self.ground, self.sky)
        } else {
            (self.sky, self.ground)
        };
        [
            serde_json::json!({
                "type": "hemisphere", "sky": sky, "ground": ground,
                "intensity": self.intensity, "position": self.position,
            }),
            serde_json::json!({
                "type": "ambient", "color": self.ambient, "intensity": self.ambient_intensity,
            }),
        ]
    }

    /// The hemisphere node's parameters as three's lights must set them, worked out here from
    /// three's definitions (not from the module): irradiance = ambient + mix(ground, sky, w) *
    /// intensity, reflected as irradiance * albedo / pi, where the node reflects albedo *
    /// colour; up = the light's position, normalized.
    fn parameters(&self) -> [(&'static str, Vec<f32>); 3] {
        let radiance = |c: [f32; 3]| -> Vec<f32> {
            (0..3)
                .map(|k| {
                    (c[k] * self.intensity + self.ambient[k] * self.ambient_intensity)
                        / std::f32::consts::PI
                })
                .collect()
        };
        [
            ("sky.sky_color", radiance(self.sky)),
            ("sky.ground_color", radiance(self.ground)),
            (
                "sky.sky_direction",
                Vec3::from_array(self.position)
                    .normalize()
                    .to_array()
                    .to_vec(),
            ),
        ]
    }
}

/// The flat-normals brick wall, where the tangent frame is the same per vertex and per pixel.
const FLAT_BRICK_WALL: Exception = Exception {
    material: "brick_wall",
    level_zero_only: false,
    // measured: 83 pixels over, largest 7.9/255 (both backends)
    pixels_over: 110,
    bound: 12.0 / 255.0,
    reason: "with one normal the parallax march agrees; left: its bevels, where the drivers' \
             gradient lookups of the 256 px height map at 48 px differ (as brick_wall_bump_only)",
};

/// The measured allowance of `case`.
fn exception_for(case: &Case) -> Option<&'static Exception> {
    if case.control.is_some() {
        return None;
    }
    if case.flat_normals {
        return Some(&FLAT_BRICK_WALL);
    }
    EXCEPTIONS
        .iter()
        .find(|e| e.material == stem(&case.material))
}

#[test]
fn three_tsl_renders_like_wgpu_on_both_backends() {
    if !browser::have_chromium() || three_dir().is_none() {
        return;
    }
    let Some(renderer) = test_renderer() else {
        return;
    };
    let dir = scratch("three-tsl");
    let quad = browser::harness_scene().mesh();
    let mut flat = browser::harness_scene();
    flat.normal.dx = Vec3::ZERO;
    flat.normal.dy = Vec3::ZERO;
    let flat = flat.mesh();
    let meshes = [
        (
            browser::mesh_json(&quad),
            renderer.upload_mesh(&quad).unwrap(),
        ),
        (
            browser::mesh_json(&flat),
            renderer.upload_mesh(&flat).unwrap(),
        ),
    ];
    let target = renderer
        .create_target(SIZE, SIZE, TargetFormat::Rgba32Float)
        .unwrap();
    let env = textures::environment();
    let lights = vec![
        Light::directional(Vec3::new(0.4, 0.6, 1.0), Vec3::new(1.0, 0.9, 0.8)),
        Light::point(Vec3::new(-0.6, 0.8, 1.2), Vec3::new(0.5, 0.6, 0.9)),
    ];
    let scene = crate::hosts::three::scene(lights.clone());
    let example = |name: &str| {
        example_materials()
            .into_iter()
            .find(|p| stem(p) == name)
            .unwrap_or_else(|| panic!("no example {name}"))
    };
    let mut cases = Vec::new();
    for backend in BACKENDS {
        for material in example_materials() {
            cases.push(Case {
                material,
                backend,
                flat_normals: false,
                control: None,
                hemisphere_lights: false,
            });
        }
        cases.push(Case {
            material: example("brick_wall"),
            backend,
            flat_normals: true,
            control: None,
            hemisphere_lights: false,
        });
        // The hemisphere node's colours and direction from three's HemisphereLight and
        // AmbientLight (the module's feedFromScene), and its control.
        for control in [None, Some("swapped_hemisphere")] {
            cases.push(Case {
                material: example("hemisphere"),
                backend,
                flat_normals: false,
                control,
                hemisphere_lights: true,
            });
        }
        let flip = if backend == "webgl" {
            "flip_y"
        } else {
            // WebGPU uploads a DataTexture as it is, whatever its flipY.
            "flipped_texture"
        };
        for (material, control) in [
            ("brick_wall_bump_only", flip),
            ("ao_ambient", "rows_bottom_first"),
        ] {
            cases.push(Case {
                material: example(material),
                backend,
                flat_normals: false,
                control: Some(control),
                hemisphere_lights: false,
            });
        }
    }

    // The wgpu side and the page's cases.
    let mut expected = Vec::new();
    let mut page_cases = Vec::new();
    let mut textured = Vec::new();
    for (i, case) in cases.iter().enumerate() {
        let m = compile_with(&case.material, "three-tsl");
        let exception = exception_for(case);
        let level_zero_only = exception.is_some_and(|e| e.level_zero_only);
        let (mut resources, texture_json) = textures::textures(
            &renderer,
            &m,
            &env,
            case.material.parent().unwrap(),
            case.control == Some("flipped_texture"),
            level_zero_only,
        );
        let (mesh_json, gpu_mesh) = &meshes[usize::from(case.flat_normals)];
        let files = back::write(&m, Target::Wgsl).unwrap();
        let generated = dir.join(format!("case{i}_{}.js", stem(&case.material)));
        std::fs::write(&generated, files[0].contents.as_bytes()).unwrap();
        let mut page_lights = crate::hosts::three::lights_json(&lights);
        if case.hemisphere_lights {
            let swapped = case.control == Some("swapped_hemisphere");
            if let serde_json::Value::Array(list) = &mut page_lights {
                list.extend(HEMISPHERE.json(swapped));
            }
        }
        page_cases.push(serde_json::json!({
            "size": SIZE,
            "backend": case.backend,
            "scene": "quad",
            "module": url(&generated),
            "mesh": mesh_json,
            "model": scene.model.to_cols_array(),
            "camera": camera_json(&scene.camera),
            "lights": page_lights,
            "textures": texture_json,
            "control": case.control,
        }));
        // The same material on the standalone host, drawn by wgpu.
        let standalone = compile_with(&case.material, "standalone");
        let mut material =
            GpuMaterial::from_compiled(&renderer, &standalone, &mut resources).unwrap();
        if case.hemisphere_lights {
            for (name, value) in HEMISPHERE.parameters() {
                material.set_param(name, &value).unwrap();
            }
        }
        let frame = FrameUniform::new(&scene, 1.0).unwrap();
        renderer
            .render(&material, gpu_mesh, &frame, &target, [1.0, 0.0, 1.0, 1.0])
            .unwrap();
        expected.push(renderer.read_target(&target).unwrap().to_linear_f32());
        textured.push(m.reflection.textures().next().is_some());
    }
    let pixels = render_in_browser(&dir, "examples", &page_cases);

    let mut tally = browser::Tally::default();
    for (i, case) in cases.iter().enumerate() {
        let name = format!(
            "{}{} ({}{})",
            stem(&case.material),
            if case.hemisphere_lights {
                " under three's HemisphereLight + AmbientLight"
            } else {
                ""
            },
            case.backend,
            case.control
                .map(|c| format!(", control: {c}"))
                .unwrap_or_default()
        );
        let image = &expected[i];
        let browser_pixels = match &pixels[i] {
            Ok(p) => p,
            Err(e) => {
                tally.fail(format!("{name}: {e}"));
                continue;
            }
        };
        let d = Difference::between(|x, y, c| image.get_pixel(x, y).0[c], browser_pixels);
        println!("{}", d.report(&name));
        if case.control.is_some() {
            tally.control(&name, &d);
            continue;
        }
        let exception = exception_for(case);
        let html = dir.join("examples.html");
        tally.check("three-tsl", &name, &d, exception, textured[i], &html);
    }
    if tally.controls() != 3 * BACKENDS.len() {
        tally.fail(format!("only {} controls ran", tally.controls()));
    }
    // The examples, the flat-normals brick wall and the scene-fed hemisphere.
    let examples = example_materials().len() + 2;
    tally.finish(examples * BACKENDS.len(), 8 * BACKENDS.len());
    std::fs::remove_dir_all(&dir).ok();
}
