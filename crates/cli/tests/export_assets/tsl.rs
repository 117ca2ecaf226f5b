//! `shadeloom export-assets --host three-tsl` end to end on `WebGPURenderer`, both backends
//! (WebGPU on Dawn / SwiftShader, and `forceWebGL: true`), in one page: the page calls
//! `await loadNodeMaterial(THREE, TSL, url)` and three draws the result through the
//! `three-tsl` host's test harness (`tests/hosts/three/tsl_harness.js`, which builds no
//! textures of its own here), against the wgpu (lavapipe) render of the same material on the
//! standalone host with the renderer's own texels. The loader must carry every texel, mip,
//! colour space and cube face, and turn the cube files into the convention of three's node
//! materials (+X and -X swapped, each face mirrored). Controls that must differ: the ibl cubes'
//! +X and -X faces swapped in the files (measured 161/255 on 355 pixels, both backends), the
//! normal map's rows upside down in the file (115/255); and `loadNodeMaterial` must refuse a
//! `--host three` export with its message. `loadSlots` on the slot example
//! (`examples/slots/brick_wall_lit.ron`) on three's `MeshStandardNodeMaterial` (three lights
//! it: no wgpu picture to match), on both backends, against the same module's `createSlots`
//! given the harness's texels in the page (`tests/hosts/webgl2/textures.rs`, rows bottom
//! first as `TextureLoader` uploads a PNG with three's default `flipY`), within
//! [`SLOT_ALLOWANCE`]; controls: the export's PNGs upside down (measured 36/255 on 1307
//! pixels), and the loaded slots on a sphere with its tangents' w negated (45/255 on 825).

use super::{
    Difference, Environment, EnvironmentMaps, EnvironmentOptions, altered_copy, browser, case_json,
    export, page_results, root, serve, wgpu_render, within,
};

/// One case: the material exported, the module the page loads (the material's, or a
/// control's copy), the backend, and how closely it must match (`None`: a control, which must
/// differ by more than [`browser::TOLERANCE`]).
struct Case {
    material: &'static str,
    module: &'static str,
    backend: &'static str,
    /// Pixels allowed over [`browser::TOLERANCE`] and the bound on those.
    allowance: Option<(usize, f32)>,
}

/// The backends of `WebGPURenderer`, by the harness's name.
const BACKENDS: [&str; 2] = ["webgl", "webgpu"];

/// The materials and their allowances on both backends (measured here, 48 x 48, against
/// lavapipe, as the `three-tsl` host test measures the same materials with the harness's
/// texels).
const MATERIALS: [(&str, usize, f32); 4] = [
    // measured: webgl 28 pixels over, webgpu 35, largest 6.6/255 on both: the normal map's
    // bevels under a slanted view, where the drivers' implicit mip choice differs.
    ("brick_wall_bump_only", 40, 10.0 / 255.0),
    // measured: webgl 53 over, 49.5/255; webgpu 28 over, 46.9/255 (as the host test's
    // brick_wall: the harness quad's normals put the eye below the tangent plane, so the
    // march runs at its view-z clamp and magnifies the drivers' interpolation differences).
    ("brick_wall", 60, 52.0 / 255.0),
    // measured: 3 over, 4.5/255 on both backends (the WebGL one with every mip level of the
    // cubes: see the loader's note on r187's WebGL backend): the KTX2 files' half floats
    // against the baked f32 texels, between two levels of the specular cube.
    ("ibl", 8, 8.0 / 255.0),
    // measured: 110 over, 34.2/255 on both backends: a mirror magnifies the equirect's texels
    // (and its atan2 seam), where the drivers' lookups differ by a sub-texel.
    ("mirror_equirect", 140, 48.0 / 255.0),
];

/// Swaps the +X and -X faces of every level of an uncompressed cube KTX2 file, in place
/// (KTX 2.0: faceCount at byte 36, levelCount at 40, the level index from byte 80, 24 bytes a
/// level: byteOffset, byteLength, uncompressedByteLength as u64; a level's faces in order).
fn swap_cube_x(bytes: &[u8]) -> Vec<u8> {
    let u32_at = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
    let u64_at = |at: usize| u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap()) as usize;
    assert_eq!(u32_at(36), 6, "a cube file");
    let mut out = bytes.to_vec();
    for level in 0..u32_at(40).max(1) as usize {
        let offset = u64_at(80 + 24 * level);
        let face = u64_at(80 + 24 * level + 8) / 6;
        let (x_plus, x_minus) = (offset..offset + face, offset + face..offset + 2 * face);
        out[x_plus.clone()].copy_from_slice(&bytes[x_minus.clone()]);
        out[x_minus].copy_from_slice(&bytes[x_plus]);
    }
    out
}

/// One `loadSlots` case: the slot example on three's `MeshStandardNodeMaterial`, its slots
/// loaded from the export (`loaded`, from `module`'s files) or made in the page by the module's
/// `createSlots` from the harness's texels (the oracle); `control` as the harness names it.
struct SlotCase {
    backend: &'static str,
    module: &'static str,
    loaded: bool,
    control: Option<&'static str>,
}

/// Per backend the oracle, then the loaded slots; then the controls, which must differ from
/// the WebGPU oracle: the export's PNGs with their rows upside down, and the loaded slots on
/// a sphere whose tangents' w is negated.
const SLOT_CASES: [SlotCase; 6] = [
    slot_case("webgl", "brick_wall_lit", false, None),
    slot_case("webgl", "brick_wall_lit", true, None),
    slot_case("webgpu", "brick_wall_lit", false, None),
    slot_case("webgpu", "brick_wall_lit", true, None),
    slot_case("webgpu", "control_slots_flipped_rows", true, None),
    slot_case("webgpu", "brick_wall_lit", true, Some("tangent_sign")),
];
const SLOT_CONTROLS: usize = 2;

const fn slot_case(
    backend: &'static str,
    module: &'static str,
    loaded: bool,
    control: Option<&'static str>,
) -> SlotCase {
    SlotCase {
        backend,
        module,
        loaded,
        control,
    }
}

/// How closely the loaded slots must match the page-made ones: pixels over
/// [`browser::TOLERANCE`] and their bound. Measured: webgl 1 pixel over, 10/255; webgpu 2
/// over, 4/255. The one thing the two cases do differently is where the texels come from,
/// and so their mips: three makes the loaded PNGs' (TextureLoader), the page-made textures
/// get the renderer's chain; the module, mesh and lights are the same.
const SLOT_ALLOWANCE: (usize, f32) = (4, 14.0 / 255.0);

/// The harness's texels of the slot example (`tests/hosts/webgl2/textures.rs`, the renderer's
/// own patterns) as the page takes them, rows bottom first: what `TextureLoader` with three's
/// default `flipY` makes of the exported PNGs, the convention of three's SphereGeometry.
fn slot_textures(
    renderer: &shadeloom_wgpu::renderer::Renderer,
    env: &EnvironmentMaps,
) -> serde_json::Value {
    let path = root().join("examples/slots/brick_wall_lit.ron");
    let registry = shadeloom_techniques::registry();
    let text = std::fs::read_to_string(&path).unwrap();
    let graph = shadeloom_core::material::load_str(&text, "m.ron", &registry).unwrap();
    let host = shadeloom_core::Hosts::with_std().get("three-tsl").unwrap();
    let m = shadeloom_core::compile_for(&graph, &Default::default(), host).unwrap();
    super::textures::textures(renderer, &m, env, path.parent().unwrap(), true, false).1
}

/// The `loadSlots` cases' pictures (in [`SLOT_CASES`] order) checked: per backend the loaded
/// slots within [`SLOT_ALLOWANCE`] of the page-made ones, each control over
/// [`browser::TOLERANCE`] from the WebGPU oracle. Returns the controls that ran.
fn check_slots(
    results: Vec<Result<Vec<u8>, String>>,
    page: &std::path::Path,
    failures: &mut Vec<String>,
) -> usize {
    let mut pictures = Vec::new();
    for (case, result) in SLOT_CASES.iter().zip(results) {
        match result {
            Ok(p) => pictures.push(p),
            Err(e) => {
                failures.push(format!(
                    "loadSlots ({}): {e}; page {}",
                    case.module,
                    page.display()
                ));
                return 0;
            }
        }
    }
    let between = |a: &[u8], b: &[u8]| {
        Difference::between(
            |x, y, c| f32::from(a[((y * browser::SIZE + x) * 4) as usize + c]) / 255.0,
            b,
        )
    };
    let mut controls = 0;
    for (i, case) in SLOT_CASES.iter().enumerate() {
        // The oracle of this backend (the controls: WebGPU's).
        let oracle = SLOT_CASES
            .iter()
            .position(|c| c.backend == case.backend && !c.loaded)
            .unwrap();
        if i == oracle {
            // Two blank pictures would match: the oracle must draw the sphere.
            let drawn = pictures[i]
                .chunks(4)
                .filter(|p| *p != [255, 0, 255, 255])
                .count();
            println!(
                "createSlots(brick_wall_lit) in the page ({}): {drawn} pixels drawn",
                case.backend
            );
            if drawn < (browser::SIZE * browser::SIZE / 2) as usize {
                failures.push(format!(
                    "the slot oracle ({}) drew {drawn} pixels",
                    case.backend
                ));
            }
            continue;
        }
        let d = between(&pictures[oracle], &pictures[i]);
        let name = format!(
            "loadSlots({}) vs createSlots with the harness's texels ({}{})",
            case.module,
            case.backend,
            case.control
                .map(|c| format!(", control: {c}"))
                .unwrap_or_default()
        );
        println!("{}", d.report(&name));
        if case.module == "brick_wall_lit" && case.control.is_none() {
            let (pixels_over, bound) = SLOT_ALLOWANCE;
            if d.worst > bound || d.over > pixels_over {
                failures.push(format!(
                    "{name}: differs by {:.1}/255, {} pixels over (allowed {pixels_over} over, \
                     bound {:.1}/255); page {}",
                    d.worst * 255.0,
                    d.over,
                    bound * 255.0,
                    page.display()
                ));
            }
        } else {
            if d.worst <= browser::TOLERANCE {
                failures.push(format!(
                    "{name}: the control still matches; the test is blind"
                ));
            }
            controls += 1;
        }
    }
    controls
}

#[test]
fn exported_tsl_assets_load_in_webgpu_renderer_and_render_like_wgpu() {
    let Some((three, renderer, hdr, out)) = super::prerequisites("tsl") else {
        return;
    };
    let tsl = out.join("tsl");
    let materials: Vec<&str> = MATERIALS.iter().map(|m| m.0).collect();
    export("three-tsl", &materials, &tsl, &hdr);
    // A `--host three` export, which loadNodeMaterial must refuse.
    // The slot example, for loadSlots.
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_shadeloom"));
    cmd.arg("export-assets")
        .arg(root().join("examples/slots/brick_wall_lit.ron"))
        .args(["--host", "three-tsl", "-o"])
        .arg(&tsl);
    super::run_ok(cmd, "shadeloom export-assets (slots)");
    let webgl_only = out.join("three");
    export("three", &["brick_wall_bump_only"], &webgl_only, &hdr);
    altered_copy(&tsl, "ibl", "control_cube_x", "ktx2", swap_cube_x);
    altered_copy(
        &tsl,
        "brick_wall_lit",
        "control_slots_flipped_rows",
        "png",
        super::flipped_png,
    );
    altered_copy(
        &tsl,
        "brick_wall_bump_only",
        "control_flipped_rows",
        "png",
        super::flipped_png,
    );

    let mut cases = Vec::new();
    for backend in BACKENDS {
        for &(material, over, bound) in &MATERIALS {
            cases.push(Case {
                material,
                module: material,
                backend,
                allowance: Some((over, bound)),
            });
        }
        cases.push(Case {
            material: "ibl",
            module: "control_cube_x",
            backend,
            allowance: None,
        });
    }
    cases.push(Case {
        material: "brick_wall_bump_only",
        module: "control_flipped_rows",
        backend: "webgpu",
        allowance: None,
    });

    let base = serve(vec![
        ("/three/", three.clone()),
        ("/harness/", root().join("tests/hosts/three")),
        ("/export/", out.clone()),
    ]);
    let quad = browser::harness_scene().mesh();
    let mut page_cases: Vec<serde_json::Value> = cases
        .iter()
        .map(|case| {
            let mut json = case_json(&quad);
            json["backend"] = case.backend.into();
            json["scene"] = "quad".into();
            json["module_url"] = format!("{base}/export/tsl/{}.js", case.module).into();
            json
        })
        .collect();
    // loadSlots on three's own MeshStandardNodeMaterial (the harness's "slots_only" scene,
    // a SphereGeometry with computeTangents(), lit by three) against the same module's
    // createSlots given the harness's texels built in the page (SLOT_CASES).
    let maps = EnvironmentMaps::load(&hdr, &EnvironmentOptions::default()).unwrap();
    let slot_textures = slot_textures(&renderer, &maps);
    for slot in &SLOT_CASES {
        let mut json = case_json(&quad);
        json["backend"] = slot.backend.into();
        json["scene"] = "slots_only".into();
        json["control"] = slot.control.into();
        json["module_url"] = format!("{base}/export/tsl/{}.js", slot.module).into();
        if slot.loaded {
            json["slots"] = true.into();
        } else {
            json["textures"] = slot_textures.clone();
        }
        page_cases.push(json);
    }
    let mut refused = case_json(&quad);
    refused["backend"] = "webgpu".into();
    refused["scene"] = "quad".into();
    refused["module_url"] = format!("{base}/export/three/brick_wall_bump_only.js").into();
    page_cases.push(refused);

    let page = out.join("tsl.html");
    let cases_json = serde_json::Value::from(page_cases.clone())
        .to_string()
        .replace("</", "<\\/");
    let build = format!("{base}/three/build");
    std::fs::write(
        &page,
        format!(
            "<!doctype html><html><body><pre id=\"out\">NOT RUN</pre>\
             <script type=\"importmap\">{{\"imports\": {{\"three/webgpu\": \"{build}/three.webgpu.js\", \
             \"three/tsl\": \"{build}/three.tsl.js\", \"three/addons/\": \"{base}/three/examples/jsm/\"}}}}</script>\
             <script>window.CASES = {cases_json};</script>\
             <script type=\"module\">\
             import * as THREE from \"three/webgpu\";\
             import * as TSL from \"three/tsl\";\
             import {{ loadNodeMaterial, loadSlots }} from \"{base}/export/tsl/shadeloom-loader.js\";\
             import {{ report }} from \"{base}/harness/tsl_harness.js\";\
             const keepAlive = setInterval(() => {{}}, 1);\
             await report(THREE, TSL, window.CASES, async (CASE) => {{\
               if (CASE.scene === \"slots_only\" && !CASE.slots) return import(CASE.module_url);\
               if (CASE.slots) {{\
                 const slots = await loadSlots(THREE, TSL, CASE.module_url);\
                 const {{ applySlots }} = await import(CASE.module_url);\
                 return {{ createSlots: () => slots, applySlots }};\
               }}\
               const material = await loadNodeMaterial(THREE, TSL, CASE.module_url, {{ flipY: false }});\
               return {{ createNodeMaterial: () => material }};\
             }});\
             clearInterval(keepAlive);\
             </script></body></html>"
        ),
    )
    .unwrap();
    let mut results = page_results(
        "three-tsl export",
        &browser::chromium(
            &page,
            &["--enable-unsafe-webgpu", "--virtual-time-budget=100000000"],
        ),
        page_cases.len(),
    );

    let mut failures = Vec::new();
    let mut controls = 0;
    match results.pop().expect("the refusal's result") {
        Err(e) if e.contains("was exported with --host three") => {
            println!("loadNodeMaterial on a --host three export: {e:.160}")
        }
        other => failures.push(format!(
            "loadNodeMaterial took a --host three export: {:?}",
            other.map(|p| p.len())
        )),
    }
    let slots: Vec<_> = results.split_off(results.len() - SLOT_CASES.len());
    controls += check_slots(slots, &page, &mut failures);
    let environment = Environment::upload(&renderer, &maps).unwrap();
    let gpu_mesh = renderer.upload_mesh(&quad).unwrap();
    let mut checked = 0;
    for (case, result) in cases.iter().zip(results) {
        let name = format!("{} ({})", case.module, case.backend);
        let pixels = match result {
            Ok(p) => p,
            Err(e) => {
                failures.push(format!("{name}: {e}; page {}", page.display()));
                continue;
            }
        };
        let image = wgpu_render(
            &renderer,
            &environment,
            &gpu_mesh,
            case.material,
            "standalone",
        );
        let d = Difference::between(|x, y, ch| image.get_pixel(x, y).0[ch], &pixels);
        println!("{}", d.report(&name));
        let Some(allowance) = case.allowance else {
            if d.worst <= browser::TOLERANCE {
                failures.push(format!(
                    "{name}: the control still matches ({:.1}/255); the test is blind",
                    d.worst * 255.0
                ));
            }
            controls += 1;
            continue;
        };
        checked += usize::from(within(&name, &d, allowance, &page, &mut failures));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(checked, MATERIALS.len() * BACKENDS.len());
    assert_eq!(controls, BACKENDS.len() + 1 + SLOT_CONTROLS);
    std::fs::remove_dir_all(&out).ok();
}
