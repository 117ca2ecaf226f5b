//! `shadeloom export-assets` end to end, as a three.js user would use it: the command writes a
//! material's module, its textures and `shadeloom-loader.js` into a directory served over HTTP
//! (a page's `fetch` cannot read `file://`), a page calls `await loadMaterial(THREE, url)`, and
//! three.js draws the result through the `three` host's test harness
//! (`tests/hosts/three/harness.js`, which builds no textures of its own here); every case in
//! one page (one Chromium start). The `three-tsl` export on both backends of
//! `WebGPURenderer` is [`tsl`]. The picture
//! must match the wgpu (lavapipe) render of the same material with the texels the renderer
//! makes itself (patterns, and the environment baked from the same HDR), within the three
//! host test's tolerances: the files and the loader must carry every texel, mip, colour space
//! and cube face unchanged. Two controls must differ: the same material with its normal map's
//! rows turned upside down in the file, and the PNGs loaded with three's default
//! `flipY = true` (three's geometries' convention) on the glTF-convention harness quad.

#[path = "../../../tests/hosts/browser.rs"]
#[allow(dead_code)]
mod browser;

use browser::{Difference, SIZE};
use glam::{Mat4, Vec3};
use shadeloom_wgpu::env::{Environment, EnvironmentMaps, EnvironmentOptions};
use shadeloom_wgpu::frame::{Camera, Light, Projection};
use shadeloom_wgpu::{FrameUniform, GpuMaterial, Scene, TargetFormat, TextureResources};
use std::io::{BufRead, BufReader, Write};
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[path = "export_assets/tsl.rs"]
mod tsl;
// The harness's texels (the renderer's own patterns), for the loadSlots oracle.
#[path = "../../../tests/hosts/webgl2/textures.rs"]
#[allow(dead_code)]
mod textures;

/// A command-line tool; with CI=true a missing one fails the test instead of skipping it.
fn tool(name: &str, package: &str) -> Option<Command> {
    let found = Command::new(name).arg("--version").output().is_ok();
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    assert!(
        found || !ci,
        "`{name}` is not installed; CI must install {package}"
    );
    found.then(|| Command::new(name))
}

fn run_ok(mut cmd: Command, what: &str) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{what}: {e}"));
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    assert!(
        out.status.success(),
        "{what}: {}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    text(&out.stdout)
}

/// Serves `mounts` (URL prefix -> directory) on 127.0.0.1 until the process ends, with the
/// CORS header a `file://` page needs; returns the base URL.
fn serve(mounts: Vec<(&'static str, PathBuf)>) -> String {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let base = format!("http://{}", listener.local_addr().unwrap());
    std::thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            let mut reader = BufReader::new(&stream);
            let mut request = String::new();
            if reader.read_line(&mut request).is_err() {
                continue;
            }
            let path = request.split(' ').nth(1).unwrap_or("/").to_string();
            let file = mounts.iter().find_map(|(prefix, dir)| {
                let rest = path.strip_prefix(prefix)?;
                (!rest.split('/').any(|s| s == "..")).then(|| dir.join(rest))
            });
            let body = file.and_then(|f| std::fs::read(&f).ok().map(|b| (f, b)));
            let mut stream = &stream;
            let _ = match body {
                Some((file, bytes)) => {
                    let kind = match file.extension().and_then(|e| e.to_str()) {
                        Some("js") => "text/javascript",
                        Some("json") => "application/json",
                        Some("png") => "image/png",
                        _ => "application/octet-stream",
                    };
                    write!(
                        stream,
                        "HTTP/1.0 200 OK\r\nContent-Type: {kind}\r\nContent-Length: {}\r\n\
                         Access-Control-Allow-Origin: *\r\n\r\n",
                        bytes.len()
                    )
                    .and_then(|()| stream.write_all(&bytes))
                }
                None => write!(
                    stream,
                    "HTTP/1.0 404 Not Found\r\nAccess-Control-Allow-Origin: *\r\n\r\n"
                ),
            };
        }
    });
    base
}

/// The three host test's scene (`tests/hosts/three.rs`), two lights.
fn scene() -> Scene {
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
        lights: vec![Light::directional(
            Vec3::new(0.4, 0.6, 1.0),
            Vec3::new(1.0, 0.9, 0.8),
        )],
    }
}

/// A material, and how closely three.js must match wgpu (the three host test's measured
/// allowances for the same materials; `None`: every channel within 3/255).
struct Case {
    material: &'static str,
    /// The module the page loads: the material's own, or the control's copy.
    module: &'static str,
    /// The loader's `flipY` for PNGs (false: glTF's convention, the harness quad's).
    flip_y: bool,
    allowance: Option<(usize, f32)>,
}

/// A control: `material`'s export copied as `module`, every texture file its manifest lists
/// with extension `ext` stored as `alter` changes its bytes.
fn altered_copy(out: &Path, material: &str, module: &str, ext: &str, alter: fn(&[u8]) -> Vec<u8>) {
    std::fs::copy(
        out.join(format!("{material}.js")),
        out.join(format!("{module}.js")),
    )
    .unwrap();
    let manifest = std::fs::read_to_string(out.join(format!("{material}.assets.json"))).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&manifest).unwrap();
    let mut altered = 0;
    for t in json["textures"].as_object_mut().unwrap().values_mut() {
        let Some(file) = t["file"]
            .as_str()
            .filter(|f| f.ends_with(&format!(".{ext}")))
        else {
            continue;
        };
        let copy = format!("{module}.{}", file.replace('/', "_"));
        std::fs::write(
            out.join(&copy),
            alter(&std::fs::read(out.join(file)).unwrap()),
        )
        .unwrap();
        t["file"] = copy.into();
        altered += 1;
    }
    assert!(altered > 0, "{material} has no .{ext} file to alter");
    std::fs::write(out.join(format!("{module}.assets.json")), json.to_string()).unwrap();
}

/// A PNG file with its rows reversed.
fn flipped_png(bytes: &[u8]) -> Vec<u8> {
    let image = image::load_from_memory(bytes).unwrap().flipv();
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    png
}

/// `shadeloom export-assets` of each material (examples/materials/<name>.ron) into `out` for
/// `host`.
fn export(host: &str, materials: &[&str], out: &Path, hdr: &Path) {
    for material in materials {
        let material = root().join(format!("examples/materials/{material}.ron"));
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_shadeloom"));
        cmd.arg("export-assets")
            .arg(&material)
            .arg("-o")
            .arg(out)
            .arg("--host")
            .arg(host)
            .arg("--env")
            .arg(hdr);
        run_ok(cmd, "shadeloom export-assets");
    }
}

/// three.js's npm install, or `None` (a failure with CI=true) when it is missing.
fn three_dir() -> Option<PathBuf> {
    let three = root().join("tests/hosts/three/node_modules/three");
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    if !three.join("build/three.module.js").is_file() {
        assert!(
            !ci,
            "three.js is missing; CI must run `npm ci --prefix tests/hosts/three`"
        );
        return None;
    }
    Some(three)
}

/// The page's report: one line per case (the harnesses' `batch`), or a JSON list of them
/// (`tsl_harness.js`'s `report`), as pixels or the page's error.
fn page_results(name: &str, out: &str, cases: usize) -> Vec<Result<Vec<u8>, String>> {
    let out = out
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let lines: Vec<String> = if out.starts_with('[') {
        serde_json::from_str(&out).unwrap_or_else(|e| panic!("{name}: {out:.300} ({e})"))
    } else {
        out.lines().map(str::to_string).collect()
    };
    assert_eq!(
        lines.len(),
        cases,
        "{name}: one result per case: {out:.300}"
    );
    lines
        .into_iter()
        .enumerate()
        .map(|(i, r)| {
            if r.starts_with("ERROR") {
                Err(r)
            } else {
                Ok(browser::pixels(&format!("{name} case {i}"), &r))
            }
        })
        .collect()
}

/// The wgpu (lavapipe) render of `material` compiled for `host`, in the export scene.
fn wgpu_render(
    renderer: &shadeloom_wgpu::renderer::Renderer,
    environment: &Environment,
    mesh: &shadeloom_wgpu::renderer::GpuMesh,
    material: &str,
    host: &str,
) -> image::Rgba32FImage {
    let path = root().join(format!("examples/materials/{material}.ron"));
    let registry = shadeloom_techniques::registry();
    let text = std::fs::read_to_string(&path).unwrap();
    let graph = shadeloom_core::material::load_str(&text, "m.ron", &registry).unwrap();
    let host = shadeloom_core::Hosts::with_std().get(host).unwrap();
    let m = shadeloom_core::compile_for(&graph, &Default::default(), host).unwrap();
    let mut resources = TextureResources::new(path.parent().unwrap());
    resources.set_environment(environment.clone());
    let gpu = GpuMaterial::from_compiled(renderer, &m, &mut resources).unwrap();
    let frame = FrameUniform::new(&scene(), 1.0).unwrap();
    let target = renderer
        .create_target(SIZE, SIZE, TargetFormat::Rgba32Float)
        .unwrap();
    renderer
        .render(&gpu, mesh, &frame, &target, [1.0, 0.0, 1.0, 1.0])
        .unwrap();
    renderer.read_target(&target).unwrap().to_linear_f32()
}

/// The page's case JSON for the export scene (the harness quad, one directional light).
fn case_json(quad: &shadeloom_assets::MeshData) -> serde_json::Value {
    let scene = scene();
    let c = scene.camera;
    let Projection::Perspective { fovy, near, far } = c.projection else {
        unreachable!("a perspective camera")
    };
    serde_json::json!({
        "size": SIZE,
        "mesh": browser::mesh_json(quad),
        "model": scene.model.to_cols_array(),
        "camera": {
            "eye": c.eye.to_array(), "target": c.target.to_array(), "up": c.up.to_array(),
            "fovy_degrees": fovy.to_degrees(), "near": near, "far": far,
        },
        "lights": [{ "type": "directional", "towards": [0.4, 0.6, 1.0], "color": [1.0, 0.9, 0.8] }],
        "textures": {},
        "output_srgb": false,
        "level_zero_only": false,
        "control": null,
    })
}

/// Whether `d` keeps within `pixels_over` pixels over [`browser::TOLERANCE`] and `bound`;
/// otherwise a failure naming the `page` to open.
fn within(
    name: &str,
    d: &Difference,
    (pixels_over, bound): (usize, f32),
    page: &Path,
    failures: &mut Vec<String>,
) -> bool {
    if d.worst > bound || d.over > pixels_over {
        failures.push(format!(
            "{name}: differs from wgpu by {:.1}/255, {} pixels over (allowed {pixels_over} \
             over, bound {:.1}/255); page {}",
            d.worst * 255.0,
            d.over,
            bound * 255.0,
            page.display()
        ));
        return false;
    }
    true
}

/// What both export tests need: Chromium, three's npm install and a wgpu adapter (each a
/// failure with CI=true when missing), the HDR the environment is baked from, and a scratch
/// directory named after `test`.
fn prerequisites(
    test: &str,
) -> Option<(
    PathBuf,
    shadeloom_wgpu::renderer::Renderer,
    PathBuf,
    PathBuf,
)> {
    tool("chromium", "chromium")?;
    let three = three_dir()?;
    let renderer = shadeloom_wgpu::test_renderer()?;
    let hdr = root().join("assets/hdri/courtyard_256x128.hdr");
    let out = std::env::temp_dir().join(format!("shadeloom-export-{test}-{}", std::process::id()));
    Some((three, renderer, hdr, out))
}

#[test]
fn exported_assets_load_in_three_js_and_render_like_wgpu() {
    let Some((three, renderer, hdr, out)) = prerequisites("three") else {
        return;
    };
    let cases = [
        Case {
            material: "brick_wall_bump_only",
            module: "brick_wall_bump_only",
            flip_y: false,
            allowance: Some((40, 10.0 / 255.0)),
        },
        Case {
            material: "brick_wall",
            module: "brick_wall",
            flip_y: false,
            allowance: Some((70, 64.0 / 255.0)),
        },
        Case {
            material: "ibl",
            module: "ibl",
            flip_y: false,
            // measured: 3 pixels over, largest 4.5/255. The page samples the KTX2 files' half
            // floats, wgpu the baked f32 texels, between two levels of the specular cube.
            allowance: Some((8, 8.0 / 255.0)),
        },
        Case {
            material: "mirror_equirect",
            module: "mirror_equirect",
            flip_y: false,
            allowance: Some((140, 48.0 / 255.0)),
        },
    ];
    let materials: Vec<&str> = cases.iter().map(|c| c.material).collect();
    export("three", &materials, &out, &hdr);
    let controls = [
        Case {
            material: "brick_wall_bump_only",
            module: "control_flipped_rows",
            flip_y: false,
            allowance: None,
        },
        Case {
            material: "brick_wall_bump_only",
            module: "brick_wall_bump_only",
            flip_y: true,
            allowance: None,
        },
    ];
    altered_copy(
        &out,
        controls[0].material,
        controls[0].module,
        "png",
        flipped_png,
    );
    let base = serve(vec![
        ("/three/", three.clone()),
        ("/harness/", root().join("tests/hosts/three")),
        ("/export/", out.clone()),
    ]);

    let environment = Environment::upload(
        &renderer,
        &EnvironmentMaps::load(&hdr, &EnvironmentOptions::default()).unwrap(),
    )
    .unwrap();
    let quad = browser::harness_scene().mesh();
    let gpu_mesh = renderer.upload_mesh(&quad).unwrap();
    let page_cases: Vec<serde_json::Value> = cases
        .iter()
        .chain(&controls)
        .map(|case| {
            let mut json = case_json(&quad);
            json["module_url"] = format!("{base}/export/{}.js", case.module).into();
            json["flip_y"] = case.flip_y.into();
            json
        })
        .collect();
    let page = out.join("three.html");
    let cases_json = serde_json::Value::from(page_cases.clone())
        .to_string()
        .replace("</", "<\\/");
    std::fs::write(
        &page,
        format!(
            "<!doctype html><html><body><pre id=\"out\">NOT RUN</pre>\
             <script type=\"importmap\">{{\"imports\": {{\"three\": \"{base}/three/build/three.module.js\", \
             \"three/addons/\": \"{base}/three/examples/jsm/\"}}}}</script>\
             <script>window.CASES = {cases_json};</script>\
             <script type=\"module\">\
             import * as THREE from \"three\";\
             import {{ loadMaterial }} from \"{base}/export/shadeloom-loader.js\";\
             import {{ batch, run }} from \"{base}/harness/harness.js\";\
             await batch(window.CASES, async (CASE) => {{\
               const material = await loadMaterial(THREE, CASE.module_url, {{ flipY: CASE.flip_y }});\
               return run(THREE, {{ createMaterial: () => material }}, CASE);\
             }});\
             </script></body></html>"
        ),
    )
    .unwrap();
    let results = page_results(
        "three",
        &browser::chromium(&page, &["--virtual-time-budget=60000"]),
        page_cases.len(),
    );

    let mut failures = Vec::new();
    let mut checked = 0;
    for (case, result) in cases.iter().chain(&controls).zip(results) {
        let is_control = case.module != case.material || case.flip_y;
        let name = format!(
            "{}{}",
            case.module,
            if case.flip_y { " (control: flipY)" } else { "" }
        );
        let pixels = match result {
            Ok(p) => p,
            Err(e) => {
                failures.push(format!("{name}: {e}; page {}", page.display()));
                continue;
            }
        };
        let image = wgpu_render(&renderer, &environment, &gpu_mesh, case.material, "three");
        let d = Difference::between(|x, y, ch| image.get_pixel(x, y).0[ch], &pixels);
        println!("{}", d.report(&name));
        if is_control {
            if d.worst <= 0.1 {
                failures.push(format!(
                    "{name}: a normal map upside down differs by only {:.1}/255; the test is blind",
                    d.worst * 255.0
                ));
            }
            continue;
        }
        let allowance = case.allowance.unwrap_or((0, browser::TOLERANCE));
        checked += usize::from(within(&name, &d, allowance, &page, &mut failures));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(checked, cases.len());
    std::fs::remove_dir_all(&out).ok();
}
