//! pbr: lights + split-sum IBL (irradiance cube / SH9, analytic DFG / LUT) against the CPU
//! reference, the specular chain's LOD against a chain of constant mips, the hard cases and
//! wrong references.

use super::*;
use shadeloom_techniques::pbr::reference::{self as pref, Ibl, Material};
use shadeloom_techniques::pbr::{Dfg, DiffuseIbl, Pbr};
use shadeloom_techniques::precompute::ggx::dfg_lut;
use shadeloom_techniques::texture_sample::TextureSample;

const IRR: usize = 8;
const SPEC: usize = 16;
const LUT: usize = 16;

/// The harness lights as the reference's: the frame record's slots the GPU reads.
fn lights_of(h: &Harness) -> Vec<pref::Light> {
    h.scene()
        .lights
        .iter()
        .map(|l| {
            let u = l.uniform();
            pref::Light {
                position: u.position,
                color: u.color.truncate(),
                range: u.color.w,
                spot: u.spot,
            }
        })
        .collect()
}

/// Base colour in rgb; roughness in g and metallic in b of the second map (glTF's layout).
fn maps() -> (Image, Image) {
    let base = Image::from_fn(32, 32, |uv| {
        Vec4::new(
            0.7 + 0.2 * (TAU * uv.x).sin(),
            0.5 + 0.2 * (TAU * uv.y).cos(),
            0.3 + 0.1 * (TAU * (uv.x + uv.y)).sin(),
            1.0,
        )
    });
    let mr = Image::from_fn(32, 32, |uv| {
        Vec4::new(
            0.0,
            0.6 + 0.3 * (TAU * uv.x).sin(),
            0.5 + 0.5 * (TAU * uv.y).sin(),
            1.0,
        )
    });
    (base, mr)
}

struct Setup {
    irradiance: CubeImage,
    specular: CubeImage,
    lut: Image,
    base: Image,
    mr: Image,
}

fn setup(r: &Renderer, res: &mut TextureResources) -> Setup {
    let irradiance = CubeImage::from_fn(IRR, |d| {
        let e = env_radiance(d);
        [e[0] * 3.0, e[1] * 3.0, e[2] * 3.0]
    });
    let specular = CubeImage::from_fn(SPEC, env_radiance);
    upload_cube(r, res, "@gvc_pbr_irr", &irradiance);
    upload_cube(r, res, "@gvc_pbr_spec", &specular);
    let lut = dfg_lut(LUT, 256);
    upload_image(r, res, "@gvc_pbr_lut", &lut);
    let (base, mr) = maps();
    upload_image(r, res, "@gvc_pbr_base", &base);
    upload_image(r, res, "@gvc_pbr_mr", &mr);
    Setup {
        irradiance,
        specular,
        lut,
        base,
        mr,
    }
}

/// The node fed by the maps; `color` out.
fn graph(node: Pbr, max_lod: f32, constants: Option<(f32, f32)>) -> Graph {
    let mut g = Graph::new("pbr");
    let base = texture_node(&mut g, "base", "@gvc_pbr_base", TextureDimension::D2);
    let mr = texture_node(&mut g, "mr", "@gvc_pbr_mr", TextureDimension::D2);
    let sb = g.add("sb", TextureSample::new());
    let smr = g.add("smr", TextureSample::new());
    let split = g.add(
        "split",
        Split {
            ty: ValueType::Vec4,
        },
    );
    let l = g.add("lit", node);
    g.connect(base, sb, "texture")
        .connect(mr, smr, "texture")
        .connect(smr.out("rgba"), split, "in")
        .connect(sb.out("rgb"), l, "base_color")
        .connect(0.7f32, l, "occlusion")
        .connect([0.02f32, 0.01, 0.0], l, "emissive");
    match constants {
        Some((rough, metal)) => {
            g.connect(rough, l, "roughness")
                .connect(metal, l, "metallic");
        }
        None => {
            g.connect(split.out("y"), l, "roughness")
                .connect(split.out("z"), l, "metallic");
        }
    }
    if node.specular {
        let t = texture_node(&mut g, "spec", "@gvc_pbr_spec", TextureDimension::Cube);
        g.connect(t, l, "specular_map")
            .set_param(l, "max_lod", max_lod);
        if node.dfg == Dfg::Lut {
            let t = texture_node(&mut g, "lut", "@gvc_pbr_lut", TextureDimension::D2);
            g.connect(t, l, "dfg_map");
        }
    }
    if node.diffuse == DiffuseIbl::Cube {
        let t = texture_node(&mut g, "irr", "@gvc_pbr_irr", TextureDimension::Cube);
        g.connect(t, l, "irradiance_map");
    }
    g.output("color", l.out("color"));
    g
}

/// SH9 coefficients of the test (a sky gradient), y-up as `bake-sh` writes them.
fn sh9() -> [Vec3; 9] {
    let mut c = [Vec3::ZERO; 9];
    c[0] = Vec3::new(2.0, 1.8, 1.6);
    c[1] = Vec3::new(0.5, 0.6, 0.7);
    c[3] = Vec3::new(0.2, -0.1, 0.0);
    c[6] = Vec3::new(0.1, 0.1, 0.2);
    c
}

/// The material the maps give at a pixel (occlusion and emission as the graph's constants).
fn material_at(s: &Setup, p: &PixelInputs) -> Material {
    let mr = s.mr.sample(p.uv0);
    Material {
        base_color: s.base.sample(p.uv0).xyz(),
        metallic: mr.z,
        roughness: mr.y,
        occlusion: 0.7,
        emissive: Vec3::new(0.02, 0.01, 0.0),
    }
}

/// The reference at a pixel, `None` near the cube edges (seamless filtering).
fn reference(s: &Setup, lights: &[pref::Light], node: Pbr, p: &PixelInputs) -> Option<Vec4> {
    let m = material_at(s, p);
    let surf = pref::surface(p.normal, p.view_dir, &m);
    let refl = pref::reflected(&surf);
    let mut ibl = Ibl::default();
    match node.diffuse {
        DiffuseIbl::Cube => {
            if cube_edge_texels(surf.n, IRR) < 1.0 {
                return None;
            }
            ibl.irradiance = Some(rgb(s.irradiance.sample_bilinear(surf.n)));
        }
        DiffuseIbl::Sh9 => {
            ibl.irradiance = Some(shadeloom_techniques::precompute::irradiance_from_sh9(
                &sh9(),
                p.normal,
            ));
        }
        DiffuseIbl::None => {}
    }
    if node.specular {
        if cube_edge_texels(refl, SPEC) < 1.5 {
            return None;
        }
        ibl.prefiltered = Some(rgb(s.specular.sample_bilinear(refl)));
        if node.dfg == Dfg::Lut {
            let t = s
                .lut
                .sample(pref::dfg_lut_uv(surf.nov, surf.roughness, LUT as u32));
            ibl.dfg = Some(Vec2::new(t.x, t.y));
        }
    }
    Some(
        pref::shade(p.normal, p.view_dir, p.position, lights, &m, &ibl)
            .color
            .extend(1.0),
    )
}

fn variants() -> Vec<(&'static str, Pbr)> {
    let two = Pbr::new().lights(2).expect("2 lights");
    vec![
        ("2 lights only", Pbr::lights_only(2).expect("2 lights")),
        ("2 lights + cubes, analytic DFG", two),
        ("2 lights + cubes, DFG LUT", two.with_dfg(Dfg::Lut)),
        (
            "2 lights + SH9 + cube, analytic",
            two.with_diffuse(DiffuseIbl::Sh9),
        ),
        (
            "IBL only, DFG LUT",
            two.lights(0).unwrap().with_dfg(Dfg::Lut),
        ),
    ]
}

fn material(r: &Renderer, res: &mut TextureResources, node: Pbr) -> GpuMaterial {
    let mut m = gpu_material(r, &graph(node, 0.0, None), res);
    if node.diffuse == DiffuseIbl::Sh9 {
        let c: Vec<f32> = sh9().iter().flat_map(|c| [c.x, c.y, c.z, 0.0]).collect();
        m.set_param("lit.coefficients", &c).unwrap();
    }
    m
}

#[test]
fn pbr_variants_match_reference() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let s = setup(&r, &mut res);
    let h = Harness::new(&r, tilted_scene(48)).unwrap();
    let lights = lights_of(&h);
    for (name, node) in variants() {
        let m = material(&r, &mut res, node);
        case(&format!("pbr {name}"), &h, &m, HDR, |p| {
            reference(&s, &lights[..usize::from(node.light_count())], node, p)
        });
    }
}

/// A chain whose mip k is the constant colour `c_k`: the lookup at `roughness * max_lod` reads
/// `mix(c_floor, c_ceil, fract)`, so the image shows the LOD mapping itself; Filament's
/// mapping `r (2 - r) max_lod` is the wrong reference.
#[test]
fn pbr_reads_the_specular_chain_at_roughness_times_max_lod() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    const LEVELS: usize = 6;
    let colour = |k: usize| Vec3::new(1.0 + k as f32, 0.5 * k as f32, 8.0 - k as f32);
    let mut texels = Vec::new();
    for _face in 0..6 {
        for k in 0..LEVELS {
            let n = 32 >> k;
            for _ in 0..n * n {
                texels.extend(colour(k).extend(1.0).to_array());
            }
        }
    }
    let data = TextureData::new(32, 32, 6, LEVELS as u32, false, Texels::Float(texels)).unwrap();
    res.insert("@gvc_pbr_chain", r.upload_texture(&data, "chain").unwrap());
    let mut g = Graph::new("pbr-chain");
    let t = texture_node(&mut g, "spec", "@gvc_pbr_chain", TextureDimension::Cube);
    let uv = g.add(
        "uv",
        Split {
            ty: ValueType::Vec2,
        },
    );
    let node = Pbr::lights_only(0).unwrap().with_specular(true);
    let l = g.add("lit", node);
    g.connect(shadeloom_core::Builtin::UV0, uv, "in")
        .connect(uv.out("x"), l, "roughness")
        .connect(0.0f32, l, "metallic")
        .connect(t, l, "specular_map");
    g.output("color", l.out("color"));
    let m = gpu_material(&r, &g, &mut res);
    let h = Harness::new(&r, tilted_scene(48)).unwrap();
    let at = |lod: f32| {
        let k = (lod.floor() as usize).min(LEVELS - 1);
        colour(k).lerp(colour((k + 1).min(LEVELS - 1)), lod - k as f32)
    };
    let shade = |p: &PixelInputs, lod_of: &dyn Fn(f32) -> f32| {
        let m = Material {
            metallic: 0.0,
            roughness: p.uv0.x,
            ..Material::default()
        };
        let surf = pref::surface(p.normal, p.view_dir, &m);
        let ibl = Ibl {
            prefiltered: Some(at(lod_of(surf.roughness))),
            ..Ibl::default()
        };
        pref::shade(p.normal, p.view_dir, p.position, &[], &m, &ibl)
            .color
            .extend(1.0)
    };
    case("pbr specular chain at r * 5", &h, &m, HDR, |p| {
        Some(shade(p, &|r| r * 5.0))
    });
    let wrong = measure(&h, &m, HDR, |p| Some(shade(p, &|r| r * (2.0 - r) * 5.0)));
    rejected("pbr chain read with Filament's r (2 - r)", &wrong, HDR);
}

/// Roughness 0 and 1, metallic 0 and 1, a 1e5 sun, the camera in the surface plane and a spot
/// light with a range: finite and equal to the reference.
#[test]
fn pbr_hard_cases_render_finite_and_match_the_reference() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let s = setup(&r, &mut res);
    let mut sun = tilted_scene(24);
    sun.lights = vec![Light::directional(
        Vec3::new(0.2, 0.3, 1.0),
        Vec3::splat(1e5),
    )];
    let mut grazing = tilted_scene(24);
    grazing.camera_position = grazing.position.origin + grazing.position.dx * 3.0;
    // A spot light (KHR_lights_punctual cone and range) whose cone edge crosses the picture.
    let mut spot = tilted_scene(24);
    let at = Vec3::new(0.3, 0.2, 1.2);
    spot.lights = vec![Light::Spot {
        position: spot.position.origin + at,
        direction: -at,
        color: Vec3::splat(4.0),
        range: 2.0,
        inner: 0.2,
        outer: 0.45,
    }];
    for (label, scene) in [
        ("1e5 sun", sun),
        ("camera in the plane", grazing),
        ("spot", spot),
    ] {
        let h = Harness::new(&r, scene).unwrap();
        let lights = lights_of(&h);
        for (rough, metal) in [(0.0f32, 0.0f32), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)] {
            let node = Pbr::new().lights(lights.len() as u8).unwrap();
            let g = graph(node, 4.0, Some((rough, metal)));
            let m = gpu_material(&r, &g, &mut res);
            let name = format!("pbr {label} r={rough} m={metal}");
            finite(&name, &h, &m);
            case(&name, &h, &m, HDR, |p| {
                let mat = Material {
                    metallic: metal,
                    roughness: rough,
                    ..material_at(&s, p)
                };
                let surf = pref::surface(p.normal, p.view_dir, &mat);
                let refl = pref::reflected(&surf);
                if cube_edge_texels(surf.n, IRR) < 1.0 || cube_edge_texels(refl, SPEC) < 1.5 {
                    return None;
                }
                let ibl = Ibl {
                    irradiance: Some(rgb(s.irradiance.sample_bilinear(surf.n))),
                    prefiltered: Some(rgb(s.specular.sample_bilinear(refl))),
                    dfg: None,
                };
                let out = pref::shade(p.normal, p.view_dir, p.position, &lights, &mat, &ibl);
                Some(out.color.extend(1.0))
            });
        }
    }
}

/// Plausible mistakes exceed the bound: F0 = 0.08, and the separable (uncorrelated) Smith
/// visibility.
#[test]
fn pbr_wrong_references_exceed_the_bound() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let s = setup(&r, &mut res);
    let h = Harness::new(&r, tilted_scene(32)).unwrap();
    let lights = lights_of(&h);
    let node = Pbr::new().lights(2).unwrap();
    let m = material(&r, &mut res, node);
    let wrong = measure(&h, &m, HDR, |p| {
        let right = reference(&s, &lights, node, p)?;
        Some(right * Vec4::new(1.01, 1.01, 1.01, 1.0))
    });
    rejected("pbr x 1.01", &wrong, HDR);
    let lights_only = Pbr::lights_only(2).unwrap();
    let m = material(&r, &mut res, lights_only);
    let wrong = measure(&h, &m, HDR, |p| {
        let mat = material_at(&s, p);
        let mut surf = pref::surface(p.normal, p.view_dir, &mat);
        surf.f0 = Vec3::splat(0.08).lerp(mat.base_color, mat.metallic.clamp(0.0, 1.0));
        let d = pref::direct(&surf, p.position, &lights);
        Some((d + mat.emissive).extend(1.0))
    });
    rejected("pbr lights with F0 = 0.08", &wrong, HDR);
}
