//! three.js's own node materials as oracles for the `three-tsl` module, on both backends of
//! `WebGPURenderer`, in one page (one Chromium start): the same scene drawn with the module and
//! with three's equivalent material must give the same pixels.
//!
//! - Slots: perturb-normal (`three/normal_slot.ron`) as `normalNode` of three's
//!   `MeshStandardNodeMaterial` against three's own `normalMap` with the same map, sphere,
//!   `computeTangents()` tangents and light (control: the slot side's tangent sign negated);
//!   the slot example (`examples/slots/brick_wall_lit.ron`) renders without error.
//! - The derivative frame: the same pair on a square `PlaneGeometry` without a `tangent`
//!   attribute, where the module's orthonormal screen-space frame and three's cotangent frame
//!   agree (control: the map's rows handed over upside down on the slot side); on a
//!   `SphereGeometry` without tangents, where three's frame keeps the UV map's unequal scales,
//!   the difference is measured and printed, not matched.
//! - Phong: `three/oracles/phong_lights.ron` (physical Blinn-Phong, two lights) through
//!   `createNodeMaterial` against `MeshPhongNodeMaterial` with the same colour, specular and
//!   shininess under a `DirectionalLight` and a `PointLight` with a distance and decay 2
//!   (control: the point light's decay 0, which three follows and the module does not).
//! - A glTF mesh: the project's own asset ([`gltf`]: a torus with MikkTSpace tangents and
//!   the brick normal map as its `normalTexture`) loaded by three's `GLTFLoader`, its own
//!   `MeshStandardMaterial` against the normal slot made from the asset's own texture on the
//!   same mesh (control: the slot mesh's tangent sign negated).
//! - Shadows where three lights the slots: `three/shadow_slots.ron` (base colour,
//!   perturb-normal, occlusion) as `colorNode`, `normalNode`, `aoNode` of a
//!   `MeshStandardNodeMaterial` plane under a box and a shadow-casting `DirectionalLight` (plus
//!   an `AmbientLight` for the occlusion), against three's `MeshStandardMaterial` with the same
//!   textures as `map`, `normalMap`, `aoMap`: within [`TOLERANCE`] (control: the slot plane
//!   receiving no shadow, which must differ on at least [`SHADOW_PIXELS`] pixels, so the
//!   shadow was there and compared).

use super::{BACKENDS, all_rendered, between_browsers, sphere_case};
use crate::hosts::browser::{Difference, SIZE, TOLERANCE};
use crate::hosts::webgl2::textures;
use crate::hosts::{compile_with, scratch, stem};
use glam::Mat4;
use shadeloom_core::back::{self, Target};
use shadeloom_wgpu::test_renderer;
use std::path::{Path, PathBuf};

/// One case of the page and how the test reads it.
struct Oracle {
    scene: &'static str,
    geometry: &'static str,
    /// The module the case draws with (an index into the test's modules), or three's own.
    module: Option<usize>,
    /// The module whose textures the case gets (three's own material takes them too).
    textures: usize,
    /// The case draws the control's texels (the map's rows upside down).
    flipped_rows: bool,
    /// The page's control (`tangent_sign`, `missing_decay`), or `None`.
    control: Option<&'static str>,
}

const fn case(scene: &'static str, geometry: &'static str, module: Option<usize>) -> Oracle {
    Oracle {
        scene,
        geometry,
        module,
        // three's own materials take the normal slot's map.
        textures: match module {
            Some(k) => k,
            None => NORMAL,
        },
        flipped_rows: false,
        control: None,
    }
}

/// The modules, by index: the normal slot, the slot example, the two-light phong, the shadow
/// plane's slots.
const NORMAL: usize = 0;
const LIT: usize = 1;
const PHONG: usize = 2;
const SHADOW: usize = 3;

/// A shadow scene's case (the shadow slot material's textures).
const fn shadow(scene: &'static str, module: Option<usize>) -> Oracle {
    Oracle {
        textures: SHADOW,
        ..case(scene, "plane", module)
    }
}

/// A glTF scene's case (its textures come from the asset).
const fn gltf(scene: &'static str, module: Option<usize>) -> Oracle {
    case(scene, "gltf", module)
}

/// Pixels the box's shadow must cover on the plane, where the slot plane without shadows
/// differs from three's with them (measured: 86 of the plane's 1825, 71/255 at most, on both
/// backends).
const SHADOW_PIXELS: usize = 60;

/// The cases per backend, in page order; [`check`] reads them by these positions.
const CASES: [Oracle; 19] = [
    case("normal_oracle", "sphere", None),
    case("normal_slot", "sphere", Some(NORMAL)),
    Oracle {
        control: Some("tangent_sign"),
        ..case("normal_slot", "sphere", Some(NORMAL))
    },
    case("slots_only", "sphere", Some(LIT)),
    case("normal_oracle", "plane_no_tangents", None),
    case("normal_slot", "plane_no_tangents", Some(NORMAL)),
    Oracle {
        flipped_rows: true,
        ..case("normal_slot", "plane_no_tangents", Some(NORMAL))
    },
    case("normal_oracle", "sphere_no_tangents", None),
    case("normal_slot", "sphere_no_tangents", Some(NORMAL)),
    case("phong_oracle", "sphere", None),
    case("phong", "sphere", Some(PHONG)),
    Oracle {
        control: Some("missing_decay"),
        ..case("phong_oracle", "sphere", None)
    },
    Oracle {
        control: Some("missing_decay"),
        ..case("phong", "sphere", Some(PHONG))
    },
    shadow("shadow_oracle", None),
    shadow("shadow_slots", Some(SHADOW)),
    Oracle {
        control: Some("no_shadows"),
        ..shadow("shadow_slots", Some(SHADOW))
    },
    gltf("gltf_oracle", None),
    gltf("gltf_slot", Some(NORMAL)),
    Oracle {
        control: Some("tangent_sign"),
        ..gltf("gltf_slot", Some(NORMAL))
    },
];

/// The plane's model matrix: tilted, so the frame is not the screen's.
fn plane_model() -> Mat4 {
    Mat4::from_rotation_y(0.5) * Mat4::from_rotation_x(-0.6)
}

#[test]
fn three_tsl_matches_threes_own_node_materials() {
    if !crate::hosts::browser::have_chromium() || super::three_dir().is_none() {
        return;
    }
    let Some(renderer) = test_renderer() else {
        return;
    };
    let dir = scratch("three-tsl-oracles");
    let env = textures::environment();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let paths = [
        root.join("tests/hosts/three/normal_slot.ron"),
        root.join("examples/slots/brick_wall_lit.ron"),
        root.join("tests/hosts/three/oracles/phong_lights.ron"),
        root.join("tests/hosts/three/shadow_slots.ron"),
    ];
    // Per module: its file, its textures, and its textures with the rows upside down.
    let mut modules: Vec<(PathBuf, serde_json::Value, serde_json::Value)> = Vec::new();
    // three's MeshStandardMaterial maps for the shadow slots' textures, by source.
    let mut oracle_maps = serde_json::Map::new();
    for (k, path) in paths.iter().enumerate() {
        let m = compile_with(path, "three-tsl");
        if k == SHADOW {
            for (binding, desc, _) in m.reflection.textures() {
                let property = match desc.source.as_str() {
                    "@bricks_albedo" => "map",
                    "@bricks_normal" => "normalMap",
                    "@bricks_height" => "aoMap",
                    other => panic!("shadow_slots.ron: no MeshStandardMaterial map for {other}"),
                };
                oracle_maps.insert(property.into(), binding.name.clone().into());
            }
        }
        let base = path.parent().unwrap();
        let (_, upright) = textures::textures(&renderer, &m, &env, base, false, false);
        let (_, flipped) = textures::textures(&renderer, &m, &env, base, true, false);
        let file = dir.join(format!("oracle{k}_{}.js", stem(path)));
        let files = back::write(&m, Target::Wgsl).unwrap();
        std::fs::write(&file, files[0].contents.as_bytes()).unwrap();
        modules.push((file, upright, flipped));
    }
    assert!(
        !compile_with(&paths[LIT], "three-tsl")
            .reflection
            .slots
            .is_empty(),
        "the slot example has slots"
    );
    let asset = super::gltf::asset(&super::gltf::torus());
    let mut page = Vec::new();
    for backend in BACKENDS {
        for c in &CASES {
            let (_, upright, flipped) = &modules[c.textures];
            let texture_json = if c.flipped_rows { flipped } else { upright };
            let module = c.module.map(|k| modules[k].0.as_path());
            let mut json = sphere_case(backend, c.scene, module, texture_json, c.control);
            json["geometry"] = c.geometry.into();
            if c.geometry.starts_with("plane") {
                json["model"] = plane_model().to_cols_array().to_vec().into();
            }
            if c.scene.starts_with("shadow") {
                // Looking down at the plane, the box and its shadow.
                json["camera"]["eye"] = serde_json::json!([0.3, 2.1, 1.8]);
                json["oracle_maps"] = oracle_maps.clone().into();
            }
            if c.geometry == "gltf" {
                json["gltf"] = asset.clone();
            }
            page.push(json);
        }
    }
    let pixels = all_rendered(super::render_in_browser(&dir, "oracles", &page));
    let mut failures = Vec::new();
    for (b, backend) in BACKENDS.iter().enumerate() {
        check(
            backend,
            &pixels[b * CASES.len()..(b + 1) * CASES.len()],
            &mut failures,
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Pixels not the clear colour.
fn drawn(p: &[u8]) -> usize {
    p.chunks(4).filter(|p| *p != [255, 0, 255, 255]).count()
}

/// `ours` against three's own picture: within [`TOLERANCE`] everywhere, three's not blank.
fn matched(backend: &str, name: &str, three: &[u8], ours: &[u8], failures: &mut Vec<String>) {
    let d = between_browsers(three, ours);
    let name = format!("{name} ({backend})");
    println!("{}; drawn on {} pixels", d.report(&name), drawn(three));
    if drawn(three) < (SIZE * SIZE / 8) as usize {
        failures.push(format!("{name}: three's picture is nearly empty"));
    }
    if let Err(e) = d.check(&name, None) {
        failures.push(e);
    }
}

/// A control: must differ by more than [`TOLERANCE`] somewhere.
fn control(backend: &str, name: &str, d: Difference, failures: &mut Vec<String>) {
    println!("{}", d.report(&format!("control: {name} ({backend})")));
    if d.worst <= TOLERANCE {
        failures.push(format!(
            "{backend}: the {name} control still matches: the comparison cannot see it"
        ));
    }
}

/// One backend's pictures, in [`CASES`] order.
fn check(backend: &str, p: &[Vec<u8>], failures: &mut Vec<String>) {
    let b = backend;
    matched(
        b,
        "normalNode vs three's normalMap, computeTangents()",
        &p[0],
        &p[1],
        failures,
    );
    control(
        b,
        "tangent sign negated",
        between_browsers(&p[0], &p[2]),
        failures,
    );
    let lit = drawn(&p[3]);
    println!("brick_wall_lit ({backend}): {lit} pixels drawn");
    if lit < (SIZE * SIZE / 2) as usize {
        failures.push(format!("{backend}: brick_wall_lit drew {lit} pixels"));
    }
    matched(
        b,
        "normalNode vs three's normalMap, plane without tangents (derivative frames)",
        &p[4],
        &p[5],
        failures,
    );
    control(
        b,
        "map rows upside down",
        between_browsers(&p[4], &p[6]),
        failures,
    );
    // Measured only: three's cotangent frame keeps the sphere's unequal UV scales.
    let sphere = between_browsers(&p[7], &p[8]);
    println!(
        "{} (measured, not matched: three's frame is not orthonormal there)",
        sphere.report(&format!(
            "normalNode vs three's normalMap, sphere without tangents ({backend})"
        ))
    );
    if drawn(&p[8]) < (SIZE * SIZE / 2) as usize {
        failures.push(format!("{backend}: the sphere without tangents is missing"));
    }
    matched(
        b,
        "phong vs MeshPhongNodeMaterial, directional + point",
        &p[9],
        &p[10],
        failures,
    );
    control(
        b,
        "point light decay 0",
        between_browsers(&p[11], &p[12]),
        failures,
    );
    matched(
        b,
        "slots (colorNode, normalNode, aoNode) vs MeshStandardMaterial maps, shadowed plane",
        &p[13],
        &p[14],
        failures,
    );
    let unshadowed = between_browsers(&p[13], &p[15]);
    if unshadowed.over < SHADOW_PIXELS {
        failures.push(format!(
            "{backend}: the plane without shadows differs on {} pixels; the box's shadow \
             must cover at least {SHADOW_PIXELS}",
            unshadowed.over
        ));
    }
    control(b, "slot plane receives no shadow", unshadowed, failures);
    matched(
        b,
        "normalNode vs GLTFLoader's MeshStandardMaterial normalMap, glTF torus",
        &p[16],
        &p[17],
        failures,
    );
    control(
        b,
        "glTF tangent sign negated",
        between_browsers(&p[16], &p[18]),
        failures,
    );
}
