//! pbr lit by the renderer's own environment: the maps `render --env`, the viewer and the
//! showcase bake (`EnvironmentMaps::from_equirect` with `EnvironmentOptions::for_materials`),
//! bound through their roles, against the CPU reference fed with brute-force integrals of the
//! same HDR (`GgxReference::ld`: the f64 GGX prefiltered radiance over every source texel;
//! `dfg_texel` with many samples).
//!
//! The material is `gltf_pbr`'s IBL as it ships: a roughness-0.4 metal reading `@specular_ggx`
//! at lod `roughness * 5` and `@dfg`. The control binds `@specular`, the lecture's Phong chain,
//! which `pbr` read before the GGX role existed (its lobe at the same mip is narrower than
//! GGX's: the reflection of the courtyard's sky comes out too sharp), and must fail the bound.

use super::*;
use shadeloom_techniques::pbr::reference::{self as pref, Ibl, Material};
use shadeloom_techniques::pbr::{Dfg, DiffuseIbl, Pbr};
use shadeloom_techniques::precompute::ggx::dfg_texel;
use shadeloom_techniques::precompute::ggx_error::GgxReference;
use shadeloom_wgpu::env::{DFG, SPECULAR, SPECULAR_GGX};
use shadeloom_wgpu::{Environment, EnvironmentMaps, EnvironmentOptions};

const ROUGHNESS: f32 = 0.4;
const BASE: [f32; 3] = [0.9, 0.6, 0.3];
/// Mean relative error (per channel, floor 0.05) the GGX chain must meet. Measured on
/// lavapipe: 2.4% (max 22%, at the courtyard's sharpest sky edges, where the chain's 16 px mip
/// 2 is read bilinearly); the Phong chain in its place: 31% (max 97%).
const MEAN: f32 = 0.04;
/// The Phong chain must be off by at least this many times [`MEAN`].
const CONTROL_FACTOR: f32 = 3.0;

/// The courtyard at 256 x 128 (peak 56): a real sky with sharp structure for the lobe width to
/// show in.
fn courtyard() -> EquirectImage {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/hdri/courtyard_256x128.hdr");
    shadeloom_assets::env::load_equirect(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .image
}

/// The environment-lit metal, its chain read from `specular`, the table from `@dfg`.
fn graph(specular: &str) -> Graph {
    let mut g = Graph::new("pbr env");
    let node = Pbr::new()
        .lights(0)
        .expect("0 lights")
        .with_diffuse(DiffuseIbl::None)
        .with_dfg(Dfg::Lut);
    let l = g.add("lit", node);
    let spec = texture_node(&mut g, "spec", specular, TextureDimension::Cube);
    let lut = texture_node(&mut g, "lut", DFG, TextureDimension::D2);
    g.connect(BASE, l, "base_color")
        .connect(ROUGHNESS, l, "roughness")
        .connect(1.0f32, l, "metallic")
        .connect(spec, l, "specular_map")
        .connect(lut, l, "dfg_map")
        .set_param(l, "max_lod", 5.0);
    g.output("color", l.out("color"));
    g
}

#[test]
fn pbr_reads_the_renderers_ggx_chain_and_dfg_table() {
    let Some(r) = test_renderer() else { return };
    let sky = courtyard();
    let compiled = |g: &Graph| compile(g, &SceneInfo::default()).expect("pbr env compiles");
    let ggx = compiled(&graph(SPECULAR_GGX));
    let phong = compiled(&graph(SPECULAR));
    // What `render --env` bakes for each: the GGX chain and the table only where read.
    let opts = EnvironmentOptions::default().for_materials([&ggx.reflection]);
    assert!(
        opts.specular_ggx.is_some() && opts.dfg.is_some(),
        "{opts:?}"
    );
    let lecture = EnvironmentOptions::default().for_materials([&phong.reflection]);
    assert!(
        lecture.specular_ggx.is_none() && !lecture.equirect,
        "{lecture:?}"
    );
    let maps = EnvironmentMaps::from_equirect(&sky, &opts).expect("bake");
    assert_eq!(maps.specular_ggx_roughness, [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
    let mut res = TextureResources::new(".")
        .with_environment(Environment::upload(&r, &maps).expect("upload"));
    let ggx = GpuMaterial::from_compiled(&r, &ggx, &mut res).expect("ggx material");
    let phong = GpuMaterial::from_compiled(&r, &phong, &mut res).expect("phong material");

    let truth = GgxReference::from_equirect(&sky);
    let h = Harness::new(&r, wide_normals(32, Mat3::IDENTITY, 0.6)).unwrap();
    let m = Material {
        base_color: Vec3::from_array(BASE),
        metallic: 1.0,
        roughness: ROUGHNESS,
        occlusion: 1.0,
        emissive: Vec3::ZERO,
    };
    let reference = |p: &PixelInputs| {
        let s = pref::surface(p.normal, p.view_dir, &m);
        let ld = truth.ld(
            pref::reflected(&s).as_dvec3().normalize(),
            f64::from(ROUGHNESS),
        );
        let ibl = Ibl {
            irradiance: None,
            prefiltered: Some(Vec3::from_array(ld.map(|c| c as f32))),
            dfg: Some(dfg_texel(s.nov, ROUGHNESS, 2048)),
        };
        Some(
            pref::shade(p.normal, p.view_dir, p.position, &[], &m, &ibl)
                .color
                .extend(1.0),
        )
    };
    let bound = Bound::Rel {
        floor: 0.05,
        max: f32::INFINITY,
        mean: MEAN,
    };
    let n = (h.scene().width * h.scene().height) as usize;
    row(
        "pbr metal r 0.4, @specular_ggx + @dfg vs brute force",
        &measure(&h, &ggx, bound, reference),
        bound,
        n,
    );
    let wrong = Bound::Rel {
        floor: 0.05,
        max: f32::INFINITY,
        mean: MEAN * CONTROL_FACTOR,
    };
    rejected(
        "pbr metal r 0.4 on @specular (Phong chain)",
        &measure(&h, &phong, bound, reference),
        wrong,
    );
}

/// A material reading `@specular_ggx` or `@dfg` from an environment baked without them is a
/// typed error naming the role and the option, not the Phong chain in its place.
#[test]
fn ggx_roles_not_baked_are_an_error() {
    let Some(r) = test_renderer() else { return };
    let sky = EquirectImage::from_fn(32, 16, |d| [0.5 + 0.5 * d.y, 0.5, 0.5]);
    let opts = EnvironmentOptions {
        cube_size: 8,
        irradiance_size: 4,
        ..EnvironmentOptions::default()
    };
    let maps = EnvironmentMaps::from_equirect(&sky, &opts).expect("bake");
    assert!(maps.specular_ggx.is_none() && maps.dfg.is_none());
    let mut res = TextureResources::new(".")
        .with_environment(Environment::upload(&r, &maps).expect("upload"));
    let compiled = compile(&graph(SPECULAR_GGX), &SceneInfo::default()).expect("compiles");
    let Err(error) = GpuMaterial::from_compiled(&r, &compiled, &mut res) else {
        panic!("the GGX chain was not baked, yet the material was made");
    };
    let error = error.to_string();
    assert!(
        error.contains("@specular_ggx") && error.contains("specular_ggx is off"),
        "{error}"
    );
}
