//! three.js's own materials as oracles for the `three` host (npm `three` 0.187.0, headless
//! Chromium, `three/oracles.js`): the same three.js scene (three's `SphereGeometry`, lights,
//! camera and textures, made with three's defaults) drawn with the generated module's
//! `createMaterial` and with three's equivalent material must give the same picture:
//!
//! - physical Blinn-Phong (`tests/hosts/three/oracles/phong.ron`) against `MeshPhongMaterial`
//!   with the same colour, specular and shininess under a `DirectionalLight` and under a
//!   `PointLight` with `decay` 2 and a `distance` (the frame record's range) and under a
//!   `SpotLight` (angle, penumbra 0: a hard cone; with a penumbra the difference of three's
//!   smoothstep to the project's KHR_lights_punctual cone is measured and printed);
//! - perturb-normal under it (`oracles/normal_map.ron`) against `MeshPhongMaterial({ normalMap
//!   })`, the same map (a canvas texture: three's `flipY = true`, as `TextureLoader`'s) on the
//!   sphere with `computeTangents()` and with `computeMikkTSpaceTangents(g, MikkTSpace)`;
//! - `mirror_cube.ron` (env-lookup reflect) against `MeshBasicMaterial({ envMap })`, both on
//!   the texture of a `WebGLCubeRenderTarget` made by `fromEquirectangularTexture` from a float
//!   equirect configured as `HDRLoader`'s;
//! - `hemisphere.ron` (the lecture's hemisphere ambient), its sky, ground and direction filled
//!   by the module from a tilted `HemisphereLight` plus an `AmbientLight`, against
//!   `MeshLambertMaterial` of the same albedo under them.
//!
//! Tolerance: [`ORACLE_TOLERANCE`] per channel on every pixel, for the reasons given there.
//! Each oracle has a control that must differ by more: three's point light without decay, the
//! tangents' sign flipped, the map (or the equirect) with `flipY` toggled on the shadeloom side,
//! the hemisphere light's sky and ground swapped while the shadeloom side is drawn.

use super::browser::{self, Difference, SIZE};
use super::{compile_with, scratch};
use shadeloom_core::back::{self, Target};
use std::path::{Path, PathBuf};

/// Every channel within 4/255 on every pixel. Both pictures come from the same browser, driver
/// and scene, so only the shaders' arithmetic differs: three lights in view space and
/// interpolates its bitangent per vertex, shadeloom works in world space with a per-pixel
/// bitangent, three floors the point light's d^2 at 0.01 and shadeloom at 1e-4 (the light is
/// 1.5 or more away), and `MeshBasicMaterial` reflects per vertex (on 256 x 128 segments); then
/// both round to 8 bits.
const ORACLE_TOLERANCE: f32 = 4.0 / 255.0;

/// Pixels a hard spot cone's edge may flip: three's `smoothstep(cos, cos, x)` is a step, the
/// project's cone ramps over 1e-4 in cosine (KHR_lights_punctual's floor), so a pixel centre
/// within that of the edge is lit in one and dark in the other (measured: 2).
const SPOT_EDGE_PIXELS: usize = 6;

/// A control must differ by more than this somewhere: far over the tolerance.
const CONTROL_MIN: f32 = 12.0 / 255.0;

struct Oracle {
    kind: &'static str,
    control: Option<&'static str>,
    /// The spot light's penumbra (`phong_spot`).
    penumbra: f32,
}

/// The page: an import map for three and its addons, the cases, the three modules; the cases
/// are drawn one after another (one Chromium start), one line each.
fn page(cases: &[serde_json::Value], three: &Path, modules: &[(&str, PathBuf)]) -> String {
    let json = serde_json::Value::from(cases.to_vec())
        .to_string()
        .replace("</", "<\\/");
    let imports: String = modules
        .iter()
        .map(|(name, path)| format!("import * as {name} from \"file://{}\";", path.display()))
        .collect();
    let names: Vec<&str> = modules.iter().map(|(n, _)| *n).collect();
    format!(
        "<!doctype html><html><body><pre id=\"out\">NOT RUN</pre>\
         <script type=\"importmap\">{{\"imports\": {{\
         \"three\": \"file://{three}/node_modules/three/build/three.module.js\", \
         \"three/addons/\": \"file://{three}/node_modules/three/examples/jsm/\"}}}}</script>\
         <script>window.CASES = {json};</script>\
         <script type=\"module\">\
         import * as THREE from \"three\";\
         {imports}\
         import {{ report }} from \"file://{three}/oracles.js\";\
         const keepAlive = setInterval(() => {{}}, 1);\
         await report(THREE, {{ {names} }}, window.CASES);\
         clearInterval(keepAlive);\
         </script></body></html>",
        three = three.display(),
        names = names.join(", "),
    )
}

#[test]
fn three_host_matches_threes_own_materials() {
    if !browser::have_chromium() {
        return;
    }
    if super::three::three_module().is_none() {
        return;
    }
    let three = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/hosts/three");
    let dir = scratch("three-oracles");
    let oracles = three.join("oracles");
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/materials");
    let mut modules = Vec::new();
    for (name, path) in [
        ("phong", oracles.join("phong.ron")),
        ("normal_map", oracles.join("normal_map.ron")),
        ("mirror", examples.join("mirror_cube.ron")),
        ("hemisphere", examples.join("hemisphere.ron")),
    ] {
        let m = compile_with(&path, "three");
        let files = back::write(&m, Target::GlslEs300).unwrap();
        let js = dir.join(format!("{name}.js"));
        std::fs::write(&js, files[0].contents.as_bytes()).unwrap();
        modules.push((name, js));
    }
    let case = |kind, control| Oracle {
        kind,
        control,
        penumbra: 0.0,
    };
    let cases = [
        case("phong_directional", None),
        case("phong_point", None),
        case("phong_point", Some("missing_decay")),
        case("phong_spot", None),
        case("phong_spot", Some("missing_decay")),
        // Measured, not matched: inside the penumbra three's smoothstep and the project's
        // KHR_lights_punctual square differ by up to 2 t^2 (1 - t) of the light (t = 2/3).
        Oracle {
            penumbra: 0.3,
            ..case("phong_spot", Some("penumbra_measured"))
        },
        case("normal_map_tangents", None),
        case("normal_map_tangents", Some("wrong_tangent_sign")),
        case("normal_map_tangents", Some("flipped_texture")),
        case("normal_map_mikktspace", None),
        case("normal_map_mikktspace", Some("wrong_tangent_sign")),
        case("env_reflect", None),
        case("env_reflect", Some("flipped_texture")),
        case("hemisphere", None),
        case("hemisphere", Some("swapped_hemisphere")),
    ];
    // One page draws every case (one Chromium start); each case also gets a page of its own to
    // open when it fails.
    let mut page_cases = Vec::new();
    let mut pages = Vec::new();
    for (i, c) in cases.iter().enumerate() {
        let json = serde_json::json!({
            "size": SIZE, "kind": c.kind, "control": c.control, "penumbra": c.penumbra,
        });
        let html = dir.join(format!("case{i}_{}.html", c.kind));
        std::fs::write(&html, page(std::slice::from_ref(&json), &three, &modules)).unwrap();
        page_cases.push(json);
        pages.push(html);
    }
    let all = dir.join("all.html");
    std::fs::write(&all, page(&page_cases, &three, &modules)).unwrap();
    let out = browser::chromium(&all, &super::three::PAGE_FLAGS);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), cases.len(), "one line per case: {out:.200}");
    let mut failures = Vec::new();
    for ((c, html), out) in cases.iter().zip(pages).zip(lines) {
        let name = match c.control {
            Some(control) => format!("{} (control: {control})", c.kind),
            None => c.kind.to_string(),
        };
        let (ours, theirs) = out
            .split_once(',')
            .unwrap_or_else(|| panic!("{name}: {out}"));
        let ours = browser::pixels(&name, ours);
        let theirs = browser::pixels(&name, theirs);
        let d = Difference::between(
            |x, y, c| f32::from(theirs[((y * SIZE + x) * 4) as usize + c]) / 255.0,
            &ours,
        );
        // Not blank: the sphere covers a good part of the picture in both.
        let covered = (0..(SIZE * SIZE) as usize)
            .filter(|p| theirs[p * 4..p * 4 + 3] != [255, 0, 255])
            .count();
        println!(
            "{} (tolerance {:.0}/255); sphere on {covered} pixels",
            d.report(&name),
            ORACLE_TOLERANCE * 255.0
        );
        assert!(
            covered > (SIZE * SIZE / 4) as usize,
            "{name}: the sphere is missing"
        );
        let edge = if c.kind == "phong_spot" {
            SPOT_EDGE_PIXELS
        } else {
            0
        };
        // Pixels with a channel over the oracle's tolerance (`d.over` counts over 3/255).
        let over = ours
            .chunks(4)
            .zip(theirs.chunks(4))
            .filter(|(a, b)| {
                a.iter()
                    .zip(b.iter())
                    .any(|(x, y)| f32::from(x.abs_diff(*y)) / 255.0 > ORACLE_TOLERANCE)
            })
            .count();
        match c.control {
            None if over > edge => failures.push(format!(
                "{name}: differs from three's own material by {:.2}/255 at {:?} ({over} pixels \
                 over {:.0}/255, {edge} allowed); page {}",
                d.worst * 255.0,
                d.at,
                ORACLE_TOLERANCE * 255.0,
                html.display()
            )),
            // Three's own cone curve, reported above.
            Some("penumbra_measured") => {}
            Some(_) if d.worst <= CONTROL_MIN => failures.push(format!(
                "{name}: the broken convention still matches ({:.2}/255): the oracle cannot see it",
                d.worst * 255.0
            )),
            _ => {}
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    std::fs::remove_dir_all(&dir).ok();
}
