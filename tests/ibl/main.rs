//! GPU checks of the diffuse / environment work of issue 10 (sun extraction, lat-long LOD):
//! the `sh-lights` node against its CPU reference on a real bake, and the level of detail the
//! lat-long lookup picks near the poles. Rendered with the harness of
//! [`shadeloom_wgpu::harness`] into float targets.
//!
//! Without an adapter the tests return early through `test_renderer()`, which fails the test
//! under `CI=true`.

use glam::{Vec2, Vec3, Vec4};
use shadeloom_assets::env::load_equirect;
use shadeloom_assets::texture::{Texels, TextureData, full_mip_count, mip_extent};
use shadeloom_core::std_nodes::Texture;
use shadeloom_core::{ColorSpace, Graph, SceneInfo, TextureDimension, compile};
use shadeloom_techniques::env_lookup::{Direction, EnvLookup, Mapping, equirect_uv};
use shadeloom_techniques::precompute::lights::LightOptions;
use shadeloom_techniques::precompute::lights_fit::LitSh;
use shadeloom_techniques::sh_lights::{ShLights, directional_lights, params_from_bake};
use shadeloom_wgpu::harness::{Affine, Harness, HarnessScene};
use shadeloom_wgpu::{GpuMaterial, Renderer, TextureResources, test_renderer};

fn gpu_material(r: &Renderer, g: &Graph, res: &mut TextureResources) -> GpuMaterial {
    let compiled = compile(g, &SceneInfo::default()).unwrap_or_else(|e| panic!("{}: {e}", g.name));
    GpuMaterial::from_compiled(r, &compiled, res).unwrap_or_else(|e| panic!("{}: {e}", g.name))
}

/// Renders `m` and returns the float pixels, row-major, asserting none is NaN / Inf.
fn render(h: &Harness, m: &GpuMaterial) -> Vec<Vec4> {
    let rb = h.render_readback(m).expect("render");
    assert_eq!(rb.non_finite_count(), 0);
    rb.to_linear_f32()
        .pixels()
        .map(|p| Vec4::from_array(p.0))
        .collect()
}

#[test]
fn sh_lights_matches_its_reference_on_the_sunrise_bake() {
    let Some(r) = test_renderer() else { return };
    let env = load_equirect(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/hdri/sunrise_256x128.hdr"
    ))
    .expect("asset")
    .image;
    let lit = LitSh::bake(&env, &LightOptions::default()).expect("bake");
    let n = lit.lights.len();
    assert!(n >= 1, "sunrise has a sun");
    let node = ShLights::new(n).expect("light count");
    let (coefficients, lights) = params_from_bake(&lit, n);
    let mut g = Graph::new("sun");
    let s = g.add("sun", node);
    g.set_param(s, "coefficients", coefficients)
        .set_param(s, "lights", lights)
        .set_param(s, "scale", std::f32::consts::FRAC_1_PI);
    g.output("color", s.out("color"));
    let mut res = TextureResources::new(".");
    let m = gpu_material(&r, &g, &mut res);
    let coeffs = lit.sh.sh9();
    let dl = directional_lights(&lit);
    let sun = dl[0].direction;
    // Normals sweeping +-60 degrees around the sun and around its opposite: lit, terminator
    // and back side.
    for (side, axis) in [("sun side", sun), ("back side", -sun)] {
        let t = axis.any_orthonormal_vector();
        let b = axis.cross(t);
        let mut scene = HarnessScene::new(48, 48);
        scene.normal = Affine {
            origin: axis * 0.6,
            dx: t,
            dy: b,
        };
        let h = Harness::new(&r, scene).expect("harness");
        let img = render(&h, &m);
        let (w, hgt) = (h.scene().width, h.scene().height);
        let (mut max, mut sum) = (0.0f32, 0.0f64);
        for py in 0..hgt {
            for px in 0..w {
                let p = h.scene().inputs(px, py);
                let cpu = node.reference(&coeffs, &dl, p.normal, std::f32::consts::FRAC_1_PI);
                let gpu = img[(py * w + px) as usize].truncate();
                // Relative above 1/1000 of the sun's peak (f32 sums of terms near 8000 cancel).
                let floor = 1e-3 * dl[0].power.max_element() / std::f32::consts::PI;
                let d = ((gpu - cpu).abs() / cpu.abs().max(Vec3::splat(floor))).max_element();
                max = max.max(d);
                sum += f64::from(d);
            }
        }
        let mean = sum / f64::from(w * hgt);
        println!("sh-lights ({n} lights) {side}: max {max:.2e} mean {mean:.2e}");
        assert!(
            max <= 2.0 / 255.0 && mean <= 0.5 / 255.0,
            "{side}: {max} {mean}"
        );
    }
}

/// A 256 x 128 lat-long texture whose mip `k` holds the value `k` everywhere: the red channel of
/// a trilinear lookup is the level of detail the GPU used.
fn lod_probe() -> TextureData {
    let (w, h) = (256u32, 128u32);
    let levels = full_mip_count(w, h);
    let mut texels = Vec::new();
    for k in 0..levels {
        let count = mip_extent(w, k) * mip_extent(h, k);
        for _ in 0..count {
            texels.extend_from_slice(&[k as f32, 0.0, 0.0, 1.0]);
        }
    }
    TextureData::new(w, h, 1, levels, false, Texels::Float(texels)).expect("texture")
}

/// The level of detail of the pixel footprint on the sphere: `log2` of the larger of the
/// longitude step (times cos(latitude): a step in u spans that much less angle near the poles)
/// and the latitude step, in texels of the 256 x 128 map, from finite differences of the
/// lookup direction across the pixel's neighbours.
fn footprint_lod(h: &Harness, px: u32, py: u32, cos_scaled: bool) -> f32 {
    let uv = |x: u32, y: u32| equirect_uv(h.scene().inputs(x, y).normal.normalize());
    let (x0, y0) = (px & !1, py & !1); // the 2x2 quad the GPU differentiates over
    let a = uv(x0, y0);
    let wrap = |d: Vec2| Vec2::new(d.x - d.x.round(), d.y);
    let dx = wrap(uv(x0 + 1, y0) - a);
    let dy = wrap(uv(x0, y0 + 1) - a);
    // lavapipe computes one LOD per quad, from its first pixel's gradients.
    let d = h.scene().inputs(x0, y0).normal.normalize();
    let c = if cos_scaled {
        (1.0 - d.y * d.y).max(0.0).sqrt()
    } else {
        1.0
    };
    let texels = |g: Vec2| (g.x * 256.0 * c).hypot(g.y * 128.0);
    texels(dx).max(texels(dy)).log2().max(0.0)
}

#[test]
fn lat_long_lod_follows_the_footprint_on_the_sphere_near_the_poles() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    res.insert(
        "@lod_probe",
        r.upload_texture(&lod_probe(), "@lod_probe")
            .expect("upload"),
    );
    let mut g = Graph::new("lod");
    let t = g.add(
        "map",
        Texture::new("@lod_probe", TextureDimension::D2, ColorSpace::Linear),
    );
    let e = g.add("env", EnvLookup::new(Mapping::Equirect, Direction::Normal));
    g.connect(t, e, "map");
    g.output("color", e.out("color"));
    let m = gpu_material(&r, &g, &mut res);
    // Normals within ~19 degrees of +Y (steps of ~0.45 degrees, a third of a texel: LOD 0
    // on the sphere, up to 4 levels more from the stretched u derivative), within ~55 degrees
    // of either pole (steps up to ~1.8 degrees: fractional LODs), and around the equator
    // (steps up to ~3.6 degrees, LOD ~1.4, where the scaling changes little).
    for (name, origin, dx, dy) in [
        ("north pole, fine", Vec3::Y, Vec3::X * 0.25, Vec3::Z * 0.25),
        ("south pole, fine", -Vec3::Y, Vec3::Z * 0.25, Vec3::X * 0.25),
        ("north pole, coarse", Vec3::Y, Vec3::X, Vec3::Z),
        ("equator", Vec3::X, Vec3::Z * 2.0, Vec3::Y * 2.0),
    ] {
        let mut scene = HarnessScene::new(64, 64);
        scene.normal = Affine { origin, dx, dy };
        let h = Harness::new(&r, scene).expect("harness");
        let img = render(&h, &m);
        let (mut worst, mut sum, mut compared, mut old_off) = (0.0f32, 0.0f32, 0, 0);
        for py in 0..64 {
            for px in 0..64 {
                let d = h.scene().inputs(px, py).normal.normalize();
                // The pole texel row itself (and its quad) has no meaningful longitude step.
                if d.y.abs() > 2f32.to_radians().cos() {
                    continue;
                }
                let lod = img[(py * 64 + px) as usize].x;
                let want = footprint_lod(&h, px, py, true);
                worst = worst.max((lod - want).abs());
                sum += (lod - want).abs();
                compared += 1;
                if (lod - footprint_lod(&h, px, py, false)).abs() > 1.0 {
                    old_off += 1;
                }
            }
        }
        println!(
            "equirect LOD {name}: max |lod - footprint lod| = {worst:.3}, mean {:.4} over \
             {compared} px ({old_off} px more than 1 level from the uncorrected u-derivative LOD)",
            sum / compared as f32
        );
        assert!(compared > 3000, "{name}: {compared}");
        let mean_lod: f32 = img.iter().map(|p| p.x).sum::<f32>() / img.len() as f32;
        println!("equirect LOD {name}: mean GPU LOD {mean_lod:.3}");
        // The GPU's LOD arithmetic is a little coarser than this finite difference (measured:
        // max 0.28, mean 0.027 of a level); the uncorrected LOD is off by more than a level on
        // a quarter of the pole pixels.
        let mean = sum / compared as f32;
        assert!(
            worst <= 0.35 && mean <= 0.05,
            "{name}: LOD off by {worst} (mean {mean})"
        );
    }
}
