//! shadeloom's `pbr` node against three.js's `MeshStandardMaterial` (npm `three` 0.187.0,
//! headless Chromium, `three/pbr.js`): the glTF metal-rough spheres of a roughness x metallic
//! grid, drawn by `examples/materials/gltf_pbr.ron` on the wgpu back end (lavapipe) with each
//! sphere's factors in the glTF material it reads (the viewer's path: `GltfMaterialUpload`),
//! and by three with the same factors, the same sphere mesh, camera and light, and the same
//! equirect (courtyard_256x128 halved to 128x64: shadeloom bakes its irradiance cube and GGX
//! chain from it, three its PMREM). Both pictures are linear float (three: a float render target, no tone
//! mapping, no output encoding; the base colour is linear on both sides, three's `Color(r, g,
//! b)` being in its linear working space), compared per sphere over the pixels both cover.
//!
//! Direct light first, the environment off (the node compiled for a scene without one): the
//! BRDF is compared exactly against three's material with three's additions to glTF's appendix B
//! switched off (`gltf` variant, `onBeforeCompile`: the specular anti-aliasing that adds the
//! normal's screen derivative to the roughness, the direct multi-scattering compensation, the
//! indirect multi-scattering term, the reflection vector bent towards the normal by `r^4`).
//! Within [`DIRECT`]; what is left is three's spherical-Gaussian Schlick (`exp2((-5.55473 x -
//! 6.98316) x)` for `(1 - x)^5`), view-space against world-space arithmetic and the
//! rasterizers. Three's units: a `DirectionalLight`'s irradiance is colour x intensity (no pi
//! since r155), the same as the frame block's light colour. The stock material is measured and
//! printed (its multi-scattering compensation lifts rough metals by up to 48%, its
//! anti-aliasing widens the roughness-0.15 highlight).
//!
//! Then the environment alone, `gltf_pbr` as it ships (the DFG table, `dfg: lut`, bound as
//! `@dfg`) within [`IBL`] ([`IBL_ROUGHEST`] at roughness 1), and with Karis' analytic fit in
//! its place within the looser [`IBL_ANALYTIC`], for these measured reasons:
//! PMREM against the GGX cube chain (three's mip k at `1 - sqrt(1 - k/max)` read at `r (2 - r)`,
//! on a cube-UV atlas, VNDF-sampled; shadeloom's at `k / 5`, 32 px); three's irradiance is its
//! PMREM at roughness 1 times pi (a GGX lobe, not the cosine convolution of shadeloom's
//! irradiance cube), and it scales the diffuse by `1 - (0.04 A + B)` (energy the specular lobe
//! took: dielectrics 3-7% brighter here, 10% at the rim); Karis' fit gives metals an 8-16% lower
//! split-sum factor than the table three reads (with the table, metals' summed energy agrees
//! within 1% below roughness 1). The environment is baked as `render --env` and the viewer
//! bake it (`EnvironmentMaps::from_equirect`, smaller sizes): `@specular_ggx` the GGX chain,
//! `@dfg` the table, `@irradiance` the cosine convolution.

//! Controls that must fail the tolerance by far: roughness squared once more on the shadeloom
//! side (alpha = r^4), metallic swapped, three's light at pi times the intensity (the units of
//! three before r155), and the environment upside down (the IBL comparison).

use super::browser;
use super::scratch;
use super::three::{PAGE_FLAGS, three_module};
use glam::{Mat4, Vec3};
use shadeloom_assets::MeshData;
use shadeloom_assets::env::{EquirectImage, load_equirect};
use shadeloom_assets::mesh::gltf_material::GltfMaterial;
use shadeloom_core::material::load_str;
use shadeloom_core::scene::{Environment as SceneEnvironment, LightKind, Scene as CompileScene};
use shadeloom_core::{CompiledMaterial, SceneInfo, compile_in};
use shadeloom_techniques::precompute::ggx::GgxOptions;
use shadeloom_wgpu::env::DfgOptions;
use shadeloom_wgpu::frame::{Camera, Light, Projection};
use shadeloom_wgpu::{
    Environment, EnvironmentMaps, EnvironmentOptions, FrameUniform, GltfMaterialUpload,
    GpuMaterial, GpuMesh, RenderTarget, Renderer, Scene, TargetFormat, TextureResources,
    test_renderer,
};
use std::path::Path;

/// Each sphere's picture is `SIZE` x `SIZE`.
const SIZE: u32 = 96;
const ROUGHNESS: [f32; 4] = [0.15, 0.4, 0.7, 1.0];
const METALLIC: [f32; 2] = [0.0, 1.0];
/// glTF's baseColorFactor (linear).
const BASE_COLOR: [f32; 3] = [0.9, 0.55, 0.3];
const LIGHT_TOWARDS: Vec3 = Vec3::new(-0.5, 0.6, 1.0);
const LIGHT_COLOR: Vec3 = Vec3::new(2.5, 2.5, 2.5);
/// Levels of the GGX chain: `gltf_pbr` reads mip `roughness * 5`.
const SPECULAR_LEVELS: usize = 6;
/// The DFG table's size (`bake-ibl`'s default is 64).
const DFG_SIZE: usize = 32;

/// How far a sphere may be from three's.
#[derive(Debug, Clone, Copy)]
struct Tolerance {
    /// Sum of |difference| over the sum of three's values (every channel, every covered pixel).
    mean: f32,
    /// The largest channel difference over three's brightest channel on the sphere.
    max: f32,
}

/// Direct light, the `gltf` variant (module docs). Measured: at most 0.17% mean, 1.5% max,
/// except the sharpest lobe (roughness 0.15, metallic 1: 2.1% mean, 2.3% max; roughness 0.15,
/// metallic 0: 2.9% max), where a 1e-4 rad difference in the interpolated normal moves D by
/// about 1%.
const DIRECT: Tolerance = Tolerance {
    mean: 0.03,
    max: 0.04,
};
/// The environment alone, `gltf_pbr` with the DFG table (`dfg: lut`) against the `gltf`
/// variant, roughness below 1. Measured: mean 1.7-9.3%, max 5.7-16.4% (module docs).
const IBL: Tolerance = Tolerance {
    mean: 0.12,
    max: 0.22,
};
/// The same at roughness 1, where three reads its PMREM's coarsest level (a GGX lobe on a cube-UV
/// atlas 8 px a side) and shadeloom its 1 px mip 5 (summed over the 8 px source level, see
/// `precompute::ggx`). Measured: metallic 1 mean 20.8%, max 25.7% (21.1% / 28.8% sampled)
/// (brighter at the centre, darker at the rim); metallic 0 1.7%, 5.7%.
const IBL_ROUGHEST: Tolerance = Tolerance {
    mean: 0.25,
    max: 0.35,
};
/// `gltf_pbr` with Karis' analytic DFG fit in place of its table: the split-sum factor is 8-16% low for
/// metals against the table three reads (measured, metals: mean 12.6-28.9%, max 19.0-60.0%;
/// dielectrics as with the table). Held to this bound; the table's numbers are the comparison.
const IBL_ANALYTIC: Tolerance = Tolerance {
    mean: 0.32,
    max: 0.65,
};
/// A control must be off by at least this many times the tolerance's mean.
const CONTROL_FACTOR: f32 = 3.0;
/// Pixels covered by one picture and not the other: the silhouette's edge, where the two
/// rasterizers may decide a pixel centre differently.
const EDGE_PIXELS: usize = 24;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Variant {
    Gltf,
    Stock,
}

/// One picture three draws.
#[derive(Debug, Clone, Copy)]
struct ThreeCase {
    roughness: f32,
    metallic: f32,
    ibl: bool,
    variant: Variant,
    light_scale: f32,
}

impl ThreeCase {
    fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "base_color": BASE_COLOR, "roughness": self.roughness, "metallic": self.metallic,
            "ibl": self.ibl, "light_scale": self.light_scale,
            "three": match self.variant { Variant::Gltf => "gltf", Variant::Stock => "stock" },
        })
    }
}

/// How one shadeloom picture differs from three's.
#[derive(Debug, Clone, Copy)]
struct Stats {
    covered: usize,
    edge: usize,
    mean: f32,
    max: f32,
}

impl Stats {
    fn between(ours: &[f32], theirs: &[f32]) -> Stats {
        let (mut covered, mut edge) = (0, 0);
        let (mut diff, mut sum, mut worst, mut peak) = (0.0f64, 0.0f64, 0.0f32, 0.0f32);
        for (a, b) in ours.chunks(4).zip(theirs.chunks(4)) {
            match (a[3] > 0.5, b[3] > 0.5) {
                (true, true) => {
                    covered += 1;
                    for c in 0..3 {
                        let d = (a[c] - b[c]).abs();
                        diff += f64::from(d);
                        sum += f64::from(b[c].abs());
                        worst = worst.max(d);
                        peak = peak.max(b[c]);
                    }
                }
                (false, false) => {}
                _ => edge += 1,
            }
        }
        Stats {
            covered,
            edge,
            mean: (diff / sum.max(1e-12)) as f32,
            max: worst / peak.max(1e-12),
        }
    }

    fn within(&self, t: Tolerance) -> bool {
        self.mean <= t.mean && self.max <= t.max && self.edge <= EDGE_PIXELS
    }

    fn line(&self) -> String {
        format!(
            "mean {:.2}%, max {:.2}% of the peak over {} pixels ({} edge pixels)",
            self.mean * 100.0,
            self.max * 100.0,
            self.covered,
            self.edge
        )
    }
}

fn camera_scene(lights: Vec<Light>) -> Scene {
    Scene {
        camera: Camera {
            eye: Vec3::new(0.0, 0.0, 3.2),
            target: Vec3::ZERO,
            up: Vec3::Y,
            projection: Projection::Perspective {
                fovy: 40f32.to_radians(),
                near: 0.1,
                far: 100.0,
            },
        },
        model: Mat4::IDENTITY,
        lights,
    }
}

/// `gltf_pbr.ron` compiled for the sphere, with the directional light and no environment, or
/// with the environment and no light; `analytic`: with Karis' fit in place of the DFG table.
fn gltf_pbr(mesh: &MeshData, ibl: bool, analytic: bool) -> CompiledMaterial {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/materials/gltf_pbr.ron");
    let registry = shadeloom::registry();
    let mut text = std::fs::read_to_string(&path).unwrap();
    if analytic {
        // The node's other DFG variant: Karis' fit, with no table to bind.
        for (from, to) in [
            ("\"dfg\": \"lut\"", "\"dfg\": \"analytic\""),
            ("\"dfg_map\": \"dfg_map\",", ""),
            (
                "\"dfg_map\": (source: \"@dfg\", color_space: \"linear\"),",
                "",
            ),
        ] {
            assert_eq!(text.matches(from).count(), 1, "gltf_pbr.ron: `{from}`");
            text = text.replace(from, to);
        }
    }
    let graph =
        load_str(&text, &path.display().to_string(), &registry).unwrap_or_else(|e| panic!("{e}"));
    let scene = CompileScene {
        mesh: SceneInfo {
            attributes: mesh.attributes(),
        },
        lights: Some(if ibl {
            vec![]
        } else {
            vec![LightKind::Directional]
        }),
        environment: if ibl {
            SceneEnvironment::Unknown
        } else {
            SceneEnvironment::Absent
        },
        ..CompileScene::default()
    };
    compile_in(&graph, &scene, shadeloom_core::host::standalone())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The environment `gltf_pbr` reads, baked by the renderer's own path: the irradiance cube,
/// the GGX chain (mip k at perceptual roughness k/5, 32 px, 128 samples) and the DFG table.
fn environment(renderer: &Renderer, sky: &EquirectImage) -> Environment {
    let opts = EnvironmentOptions {
        cube_size: 8,
        irradiance_size: 16,
        specular_ggx: Some(GgxOptions {
            base_size: 32,
            levels: SPECULAR_LEVELS,
            samples: 128,
            ..GgxOptions::default()
        }),
        dfg: Some(DfgOptions {
            size: DFG_SIZE,
            samples: 256,
        }),
        ..EnvironmentOptions::default()
    };
    let maps = EnvironmentMaps::from_equirect(sky, &opts).unwrap();
    assert_eq!(maps.specular_ggx_roughness.len(), SPECULAR_LEVELS);
    Environment::upload(renderer, &maps).unwrap()
}

/// The shadeloom pictures: one `gltf_pbr` on the GPU per lighting, each sphere's factors
/// written into it as the viewer writes a glTF asset's (`GltfMaterialUpload::apply`).
struct Shadeloom<'a> {
    renderer: &'a Renderer,
    gpu_mesh: GpuMesh,
    target: RenderTarget,
}

impl Shadeloom<'_> {
    /// `compiled` on the GPU with the environment (or none) and glTF's default material's
    /// textures.
    fn material(&self, compiled: &CompiledMaterial, env: Option<&Environment>) -> GpuMaterial {
        let mut resources = TextureResources::new(".");
        if let Some(env) = env {
            resources.set_environment(env.clone());
        }
        GltfMaterial::default()
            .register(self.renderer, &mut resources)
            .unwrap();
        GpuMaterial::from_compiled(self.renderer, compiled, &mut resources)
            .unwrap_or_else(|e| panic!("gltf_pbr: {e}"))
    }

    /// One sphere, linear RGBA f32, top row first: under the light, or (`ibl`) under the
    /// environment alone.
    fn render(
        &self,
        material: &mut GpuMaterial,
        ibl: bool,
        roughness: f32,
        metallic: f32,
    ) -> Vec<f32> {
        let gltf = GltfMaterial {
            base_color_factor: [BASE_COLOR[0], BASE_COLOR[1], BASE_COLOR[2], 1.0],
            roughness_factor: roughness,
            metallic_factor: metallic,
            ..GltfMaterial::default()
        };
        gltf.apply(material).unwrap();
        let lights = if ibl {
            vec![]
        } else {
            vec![Light::directional(LIGHT_TOWARDS, LIGHT_COLOR)]
        };
        let frame = FrameUniform::new(&camera_scene(lights), 1.0).unwrap();
        self.renderer
            .render(material, &self.gpu_mesh, &frame, &self.target, [0.0; 4])
            .unwrap();
        let image = self.renderer.read_target(&self.target).unwrap();
        image.to_linear_f32().into_raw()
    }
}

/// The page: three, the harness, the scene and the cases; one Chromium start draws them all.
fn page(scene: &serde_json::Value, cases: &[serde_json::Value], three: &Path) -> String {
    let data = serde_json::json!({ "scene": scene, "cases": cases })
        .to_string()
        .replace("</", "<\\/");
    format!(
        "<!doctype html><html><body><pre id=\"out\">NOT RUN</pre>\
         <script>window.DATA = {data};</script>\
         <script type=\"module\">\
         import * as THREE from \"file://{three}/node_modules/three/build/three.module.js\";\
         import {{ report }} from \"file://{three}/pbr.js\";\
         const keepAlive = setInterval(() => {{}}, 1);\
         await report(THREE, window.DATA.scene, window.DATA.cases);\
         clearInterval(keepAlive);\
         </script></body></html>",
        three = three.display(),
    )
}

fn floats(name: &str, line: &str) -> Vec<f32> {
    assert!(!line.starts_with("ERROR"), "{name}: {line}");
    let bytes = base64::decode(line).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(
        bytes.len(),
        (SIZE * SIZE * 16) as usize,
        "{name}: picture size"
    );
    bytes
        .chunks(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect()
}

fn equirect_json(env: &EquirectImage) -> serde_json::Value {
    let mut bytes = Vec::with_capacity(env.texels().len() * 16);
    for t in env.texels() {
        for v in [t[0], t[1], t[2], 1.0f32] {
            bytes.extend(v.to_le_bytes());
        }
    }
    serde_json::json!({
        "width": env.width(), "height": env.height(), "rgba": base64::encode(&bytes),
    })
}

#[test]
fn pbr_matches_threes_mesh_standard_material() {
    if !browser::have_chromium() || three_module().is_none() {
        return;
    }
    let Some(renderer) = test_renderer() else {
        return;
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let three = root.join("tests/hosts/three");
    // Halved to 128 x 64: three's PMREM then filters a 32 px cube (its GGX filtering is most
    // of the page's time).
    let sky = load_equirect(root.join("assets/hdri/courtyard_256x128.hdr"))
        .unwrap()
        .image
        .downsample2()
        .unwrap();
    let mesh = MeshData::builtin("sphere").unwrap();
    let ours = Shadeloom {
        renderer: &renderer,
        gpu_mesh: renderer.upload_mesh(&mesh).unwrap(),
        target: renderer
            .create_target(SIZE, SIZE, TargetFormat::Rgba32Float)
            .unwrap(),
    };

    // The three.js pictures: the grid direct and with the environment, each as the `gltf`
    // variant and stock, then the light-units control.
    let grid: Vec<(f32, f32)> = METALLIC
        .iter()
        .flat_map(|&m| ROUGHNESS.iter().map(move |&r| (r, m)))
        .collect();
    let mut three_cases = Vec::new();
    for (ibl, variants) in [
        (false, &[Variant::Gltf, Variant::Stock][..]),
        (true, &[Variant::Gltf][..]),
    ] {
        for &variant in variants {
            for &(roughness, metallic) in &grid {
                three_cases.push(ThreeCase {
                    roughness,
                    metallic,
                    ibl,
                    variant,
                    light_scale: 1.0,
                });
            }
        }
    }
    let units_control = three_cases.len();
    three_cases.push(ThreeCase {
        roughness: 0.4,
        metallic: 0.0,
        ibl: false,
        variant: Variant::Gltf,
        light_scale: std::f32::consts::PI,
    });
    let find = |r: f32, m: f32, ibl: bool, variant: Variant| {
        three_cases
            .iter()
            .position(|c| {
                c.roughness == r
                    && c.metallic == m
                    && c.ibl == ibl
                    && c.variant == variant
                    && c.light_scale == 1.0
            })
            .unwrap()
    };
    let mesh_json = browser::mesh_json(&mesh);
    let scene = serde_json::json!({
        "size": SIZE,
        "mesh": { "Position": mesh_json["Position"], "Normal": mesh_json["Normal"],
                  "indices": mesh_json["indices"] },
        "camera": { "eye": [0.0, 0.0, 3.2], "target": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0],
                    "fovy_degrees": 40.0, "near": 0.1, "far": 100.0 },
        "light": { "towards": LIGHT_TOWARDS.to_array(), "color": LIGHT_COLOR.to_array() },
        "equirect": equirect_json(&sky),
    });
    let dir = scratch("three-pbr");
    let html = dir.join("pbr.html");
    let cases: Vec<serde_json::Value> = three_cases.iter().map(ThreeCase::json).collect();
    std::fs::write(&html, page(&scene, &cases, &three)).unwrap();
    let out = browser::chromium(&html, &PAGE_FLAGS);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines.len(),
        three_cases.len(),
        "one line per case: {out:.300}"
    );
    let theirs: Vec<Vec<f32>> = lines
        .iter()
        .enumerate()
        .map(|(i, l)| floats(&format!("three case {i}"), l))
        .collect();

    let env = environment(&renderer, &sky);
    let mut direct = ours.material(&gltf_pbr(&mesh, false, false), None);
    let mut lit_lut = ours.material(&gltf_pbr(&mesh, true, false), Some(&env));
    let mut lit = ours.material(&gltf_pbr(&mesh, true, true), Some(&env));
    let mut failures = Vec::new();
    let mut checked = 0;
    for ibl in [false, true] {
        for &(r, m) in &grid {
            let material = if ibl { &mut lit } else { &mut direct };
            let picture = ours.render(material, ibl, r, m);
            let name = format!(
                "roughness {r} metallic {m}, {}",
                if ibl { "environment" } else { "direct light" }
            );
            let theirs_gltf = &theirs[find(r, m, ibl, Variant::Gltf)];
            let fit = Stats::between(&picture, theirs_gltf);
            let mut checks = vec![];
            if ibl {
                let lut = Stats::between(&ours.render(&mut lit_lut, ibl, r, m), theirs_gltf);
                println!(
                    "{name}: against three's glTF variant: with the DFG table (gltf_pbr as it \
                     ships) {}; with Karis' fit {}",
                    lut.line(),
                    fit.line()
                );
                let table = if r == 1.0 { IBL_ROUGHEST } else { IBL };
                checks.push(("with the DFG table", lut, table));
                checks.push(("with Karis' fit", fit, IBL_ANALYTIC));
            } else {
                let stock = Stats::between(&picture, &theirs[find(r, m, ibl, Variant::Stock)]);
                println!(
                    "{name}: against three's glTF variant {}; against stock \
                     MeshStandardMaterial {}",
                    fit.line(),
                    stock.line()
                );
                checks.push(("", fit, DIRECT));
            }
            assert!(
                fit.covered > (SIZE * SIZE / 3) as usize,
                "{name}: the sphere covers only {} pixels",
                fit.covered
            );
            for (how, stats, tolerance) in checks {
                if !stats.within(tolerance) {
                    failures.push(format!(
                        "{name} {how}: {} (tolerance mean {:.1}%, max {:.1}%); page {}",
                        stats.line(),
                        tolerance.mean * 100.0,
                        tolerance.max * 100.0,
                        html.display()
                    ));
                }
            }
            checked += 1;
        }
    }
    // Controls: each must be far outside the direct tolerance.
    let controls = [
        (
            "roughness squared twice",
            ours.render(&mut direct, false, 0.4 * 0.4, 1.0),
            find(0.4, 1.0, false, Variant::Gltf),
        ),
        (
            "metallic swapped",
            ours.render(&mut direct, false, 0.4, 1.0),
            find(0.4, 0.0, false, Variant::Gltf),
        ),
        (
            "three's light at pi x (pre-r155 units)",
            ours.render(&mut direct, false, 0.4, 0.0),
            units_control,
        ),
    ];
    // The environment upside down (its rows reversed) on the shadeloom side.
    let flipped = {
        let (w, h) = (sky.width(), sky.height());
        let rows: Vec<_> = (0..h)
            .rev()
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .collect();
        let texels = rows.into_iter().map(|(x, y)| sky.texel(x, y)).collect();
        EquirectImage::new(w, h, texels).unwrap()
    };
    let mut upside_down = ours.material(
        &gltf_pbr(&mesh, true, true),
        Some(&environment(&renderer, &flipped)),
    );
    let ibl_controls = [(0.4, 1.0), (1.0, 0.0)].map(|(r, m)| {
        let s = Stats::between(
            &ours.render(&mut upside_down, true, r, m),
            &theirs[find(r, m, true, Variant::Gltf)],
        );
        println!(
            "control environment upside down, roughness {r} metallic {m}: {}",
            s.line()
        );
        s
    });
    for s in ibl_controls {
        if s.mean < 2.0 * IBL.mean {
            failures.push(format!(
                "control environment upside down still matches ({}): the comparison cannot see it",
                s.line()
            ));
        }
    }
    for (name, picture, case) in &controls {
        let s = Stats::between(picture, &theirs[*case]);
        println!("control {name}: {}", s.line());
        if s.mean < CONTROL_FACTOR * DIRECT.mean {
            failures.push(format!(
                "control {name} still matches ({}): the comparison cannot see it",
                s.line()
            ));
        }
    }
    assert_eq!(checked, 2 * grid.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    std::fs::remove_dir_all(&dir).ok();
}
