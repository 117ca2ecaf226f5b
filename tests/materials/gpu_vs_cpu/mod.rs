//! GPU vs CPU reference images for every technique node (issue 4, item 5), one file per
//! technique; this module holds the harness they share.
//!
//! Each case builds a material whose `color` output is the node's output, renders it with the
//! harness ([`shadeloom_wgpu::harness`]) onto a quad whose per-pixel inputs are affine fields
//! known in closed form, evaluates the technique's public CPU reference on the same inputs and
//! compares pixel by pixel against a stated bound. Outputs are written raw into `Rgba32Float`
//! targets (no 0.5 * n + 0.5 encoding is needed: float targets keep signs).
//!
//! Textures are analytic and uploaded here with a single mip level, so implicit-derivative
//! sampling reads level 0 and the CPU bilinear samplers ([`Image`], `CubeImage`,
//! `EquirectImage`) read exactly the texels the GPU filters. Pixels are skipped (`None`) only
//! where the CPU sampler is defined differently from the GPU's: near cube-face edges (seamless
//! filtering), equirect rows past the pole clamp, the sphere-map singularity.
//!
//! Bounds: "abs" is the maximum / mean absolute error per channel; "rel" divides each channel's
//! error by `max(floor, |cpu|)` (absolute below `floor`, relative above it, for HDR values).
//! Default LDR bound: max 2/255, mean 0.5/255. Run with `--nocapture` for the table.
//!
//! Every technique file has three kinds of test: the comparisons proper, the hard cases (float
//! targets, zero NaN / Inf, degenerate inputs matching their documented fallbacks) and the
//! wrong references (each bound rejects a plausible mistake, so the comparisons can fail).
//!
//! Without an adapter the tests return early through `test_renderer()`, which fails the test
//! under `CI=true`.

mod ao_modulate;
mod env_lookup;
mod heatmaps;
mod hemisphere;
mod ibl_combine;
mod long_bodies;
mod parallax;
mod pbr;
mod pbr_env;
mod perturb_normal;
mod phong;
mod probes;
mod sh_eval;
mod texture_sample;

use glam::{Mat3, Vec2, Vec3, Vec4, Vec4Swizzles};
use shadeloom_assets::texture::{Texels, TextureData, srgb8_to_linear};
use shadeloom_core::std_nodes::{Combine, Split, Swizzle, Texture, Uniform};
use shadeloom_core::{
    ColorSpace, CompiledMaterial, Graph, NodeRef, SceneInfo, Source, TextureDimension, Value,
    ValueType, compile,
};
use shadeloom_techniques::env_lookup as envl;
use shadeloom_techniques::precompute::{CubeImage, EquirectImage};
use shadeloom_techniques::texture_sample::reference::Image;
use shadeloom_wgpu::harness::{Affine, Comparison, Harness, HarnessScene, PixelInputs};
use shadeloom_wgpu::{GpuMaterial, Light, Renderer, TextureResources, test_renderer};
use std::f32::consts::{FRAC_1_PI, TAU};

// ---------------------------------------------------------------------------------------------
// Bounds, comparison and the printed table
// ---------------------------------------------------------------------------------------------

#[derive(Debug, Clone, Copy)]
enum Bound {
    /// Max and mean absolute error per channel.
    Abs { max: f32, mean: f32 },
    /// Error / max(floor, |cpu|) per channel.
    Rel { floor: f32, max: f32, mean: f32 },
}

/// 8-bit-like outputs: max 2/255, mean 0.5/255 (the bound).
const LDR: Bound = Bound::Abs {
    max: 2.0 / 255.0,
    mean: 0.5 / 255.0,
};

/// HDR outputs: 2/255 of the value above 1, absolute below.
const HDR: Bound = Bound::Rel {
    floor: 1.0,
    max: 2.0 / 255.0,
    mean: 0.5 / 255.0,
};

impl Bound {
    fn text(&self) -> String {
        match *self {
            Bound::Abs { max, mean } => format!("abs {max:.1e}/{mean:.1e}"),
            Bound::Rel { floor, max, mean } => {
                format!("rel {max:.1e}/{mean:.1e} (floor {floor:.0e})")
            }
        }
    }
}

/// Renders `m` and compares it with `reference` under `bound`'s error measure.
fn measure(
    h: &Harness,
    m: &GpuMaterial,
    bound: Bound,
    reference: impl Fn(&PixelInputs) -> Option<Vec4>,
) -> Comparison {
    let img = h.render(m).expect("render");
    let floor = match bound {
        Bound::Abs { .. } => return h.compare(&img, reference),
        Bound::Rel { floor, .. } => floor,
    };
    let scene = h.scene();
    let mut cmp = Comparison {
        max_abs: 0.0,
        mean_abs: 0.0,
        worst: None,
        compared: 0,
        skipped: 0,
        non_finite: 0,
    };
    let mut sum = 0.0f64;
    for py in 0..scene.height {
        for px in 0..scene.width {
            let Some(cpu) = reference(&scene.inputs(px, py)) else {
                cmp.skipped += 1;
                continue;
            };
            let gpu = Vec4::from_array(img.get_pixel(px, py).0);
            if !gpu.is_finite() || !cpu.is_finite() {
                cmp.non_finite += 1;
                continue;
            }
            let d = (gpu - cpu).abs() / cpu.abs().max(Vec4::splat(floor));
            sum += f64::from(d.x + d.y + d.z + d.w) / 4.0;
            cmp.compared += 1;
            if cmp.worst.is_none() || d.max_element() > cmp.max_abs {
                cmp.max_abs = d.max_element();
                cmp.worst = Some(((px, py), gpu, cpu));
            }
        }
    }
    if cmp.compared > 0 {
        cmp.mean_abs = (sum / cmp.compared as f64) as f32;
    }
    cmp
}

fn check_bound(cmp: &Comparison, bound: Bound) -> Result<(), shadeloom_wgpu::ComparisonError> {
    match bound {
        Bound::Abs { max, mean } | Bound::Rel { max, mean, .. } => cmp.check(max, mean),
    }
}

/// Prints one table row and asserts the bound; `min_compared` guards against vacuous passes.
fn row(name: &str, cmp: &Comparison, bound: Bound, min_compared: usize) {
    println!(
        "gpu_vs_cpu | {name:<56} | max {:>9.2e} | mean {:>9.2e} | {:<30} | {:>5} px, {:>4} skipped",
        cmp.max_abs,
        cmp.mean_abs,
        bound.text(),
        cmp.compared,
        cmp.skipped
    );
    check_bound(cmp, bound).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(
        cmp.compared >= min_compared,
        "{name}: only {} pixels compared (want >= {min_compared})",
        cmp.compared
    );
}

/// Renders and compares in one go, then reports.
fn case(
    name: &str,
    h: &Harness,
    m: &GpuMaterial,
    bound: Bound,
    reference: impl Fn(&PixelInputs) -> Option<Vec4>,
) -> Comparison {
    let cmp = measure(h, m, bound, reference);
    let n = (h.scene().width * h.scene().height) as usize;
    row(name, &cmp, bound, n / 2);
    cmp
}

/// Renders into the float target and asserts no NaN / Inf pixel; returns the image as floats.
fn finite(name: &str, h: &Harness, m: &GpuMaterial) -> Vec<Vec4> {
    let rb = h.render_readback(m).expect("render");
    let bad = rb.non_finite_count();
    println!("gpu_vs_cpu | hard: {name:<50} | {bad} non-finite pixels");
    assert_eq!(bad, 0, "{name}: {bad} NaN/Inf pixels");
    rb.to_linear_f32()
        .pixels()
        .map(|p| Vec4::from_array(p.0))
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Materials and textures
// ---------------------------------------------------------------------------------------------

fn gpu_material(r: &Renderer, g: &Graph, res: &mut TextureResources) -> GpuMaterial {
    let compiled = compile(g, &SceneInfo::default()).unwrap_or_else(|e| panic!("{}: {e}", g.name));
    GpuMaterial::from_compiled(r, &compiled, res).unwrap_or_else(|e| panic!("{}: {e}", g.name))
}

fn texture_node(g: &mut Graph, id: &str, source: &str, dimension: TextureDimension) -> NodeRef {
    g.add(id, Texture::new(source, dimension, ColorSpace::Linear))
}

fn uniform(g: &mut Graph, id: &str, ty: ValueType, default: Vec<f32>) -> NodeRef {
    g.add(id, Uniform::new(ty, default))
}

/// `color = (v.x, v.y, 0)` for a vec2 source.
fn output_vec2(g: &mut Graph, source: Source) {
    let s = g.add(
        "out_split",
        Split {
            ty: ValueType::Vec2,
        },
    );
    g.connect(source, s, "in");
    let c = g.add(
        "out_combine",
        Combine {
            ty: ValueType::Vec3,
        },
    );
    g.connect(s.out("x"), c, "x")
        .connect(s.out("y"), c, "y")
        .connect(0.0f32, c, "z");
    g.output("color", c);
}

/// `@color.xyz` as a vec3 source.
fn color_rgb(g: &mut Graph) -> Source {
    let s = g.add(
        "color_rgb",
        Swizzle::new(ValueType::Vec4, "xyz").expect("swizzle"),
    );
    g.connect(shadeloom_core::Builtin::COLOR, s, "in");
    s.out("out")
}

/// Uploads `img` as a single-level float texture under `source`.
fn upload_image(r: &Renderer, res: &mut TextureResources, source: &str, img: &Image) {
    let rgba: Vec<f32> = img.texels.iter().flat_map(|t| t.to_array()).collect();
    let data =
        TextureData::from_rgba32f(img.width as u32, img.height as u32, rgba).expect("texture data");
    res.insert(source, r.upload_texture(&data, source).expect("upload"));
}

/// An 8-bit texture (single level) and the linear texels the GPU decodes from it.
fn upload_unorm8(
    r: &Renderer,
    res: &mut TextureResources,
    source: &str,
    (width, height): (usize, usize),
    bytes: Vec<u8>,
    srgb: bool,
) -> Image {
    let dec = |b: u8, channel: usize| {
        if srgb && channel < 3 {
            srgb8_to_linear(b)
        } else {
            f32::from(b) / 255.0
        }
    };
    let texels = bytes
        .chunks(4)
        .map(|c| Vec4::new(dec(c[0], 0), dec(c[1], 1), dec(c[2], 2), dec(c[3], 3)))
        .collect();
    let data =
        TextureData::from_rgba8(width as u32, height as u32, bytes, srgb).expect("texture data");
    res.insert(source, r.upload_texture(&data, source).expect("upload"));
    Image {
        width,
        height,
        texels,
    }
}

fn upload_cube(r: &Renderer, res: &mut TextureResources, source: &str, cube: &CubeImage) {
    let data = shadeloom_wgpu::env::cube_texture(cube);
    res.insert(source, r.upload_texture(&data, source).expect("upload"));
}

fn upload_equirect(r: &Renderer, res: &mut TextureResources, source: &str, e: &EquirectImage) {
    let data = shadeloom_wgpu::env::equirect_texture(e);
    res.insert(source, r.upload_texture(&data, source).expect("upload"));
}

/// A deterministic hash in [0, 1).
fn hash(i: u32) -> f32 {
    let mut x = i.wrapping_mul(0x9E37_79B9) ^ 0x85EB_CA6B;
    x ^= x >> 15;
    x = x.wrapping_mul(0x2C1B_3C6D);
    x ^= x >> 12;
    x = x.wrapping_mul(0x297A_2D39);
    x ^= x >> 15;
    (x >> 8) as f32 / (1u32 << 24) as f32
}

/// Tangent-space normal of the bump field h = A sin(K u) sin(K v) (tileable on [0,1]^2),
/// tilts up to ~32 degrees.
fn bump_normal(uv: Vec2) -> Vec3 {
    const A: f32 = 0.05;
    const K: f32 = TAU * 2.0;
    let dhdu = A * K * (K * uv.x).cos() * (K * uv.y).sin();
    let dhdv = A * K * (K * uv.x).sin() * (K * uv.y).cos();
    Vec3::new(-dhdu, -dhdv, 1.0).normalize()
}

/// A smooth tileable height field in [0, 1].
fn height(uv: Vec2) -> f32 {
    0.5 + 0.25 * (TAU * 2.0 * uv.x + 0.3).sin() + 0.25 * (TAU * 3.0 * uv.y).sin()
}

/// A smooth HDR environment: a colored gradient plus a bright lobe (peak ~6).
fn env_radiance(d: Vec3) -> [f32; 3] {
    let lobe = d.dot(Vec3::new(0.48, 0.6, 0.64)).max(0.0).powi(8) * 5.0;
    [
        0.6 + 0.4 * d.x + lobe,
        0.5 + 0.3 * d.y + 0.8 * lobe,
        0.4 - 0.3 * d.z + 0.5 * lobe,
    ]
}

fn rgb(a: [f32; 3]) -> Vec3 {
    Vec3::from_array(a)
}

/// How far `d` is from the nearest cube-face edge, in face texels of a `size` cube.
fn cube_edge_texels(d: Vec3, size: usize) -> f32 {
    let (_, s, t) = envl::cube_face_st(d);
    s.min(1.0 - s).min(t).min(1.0 - t) * size as f32
}

// ---------------------------------------------------------------------------------------------
// Scenes
// ---------------------------------------------------------------------------------------------

/// A tilted, off-centre quad with normals sweeping around its geometric normal, the tangent
/// along dP/du (w = +1: B = N x T follows -dP/dv, the image's up, as the meshes' tangents do),
/// a close camera and two lights.
fn tilted_scene(size: u32) -> HarnessScene {
    let mut s = HarnessScene::new(size, size);
    s.position = Affine {
        origin: Vec3::new(0.1, -0.05, 0.2),
        dx: Vec3::new(1.0, 0.0, 0.25),
        dy: Vec3::new(0.0, 0.9, -0.15),
    };
    let n = s.position.dx.cross(s.position.dy).normalize();
    s.normal = Affine {
        origin: n,
        dx: Vec3::new(0.45, 0.0, 0.0),
        dy: Vec3::new(0.0, 0.4, 0.05),
    };
    s.tangent = Affine::constant(s.position.dx.normalize().extend(1.0));
    s.uv1 = Affine {
        origin: Vec2::new(0.3, 0.6),
        dx: Vec2::new(0.6, 0.15),
        dy: Vec2::new(-0.1, -0.5),
    };
    s.color = Affine {
        origin: Vec4::new(0.5, 0.45, 0.4, 1.0),
        dx: Vec4::new(0.4, 0.0, -0.2, 0.0),
        dy: Vec4::new(0.0, 0.35, 0.15, 0.0),
    };
    s.camera_position = Vec3::new(0.35, 0.25, 1.6);
    s.lights = vec![
        Light::point(Vec3::new(-0.6, 0.8, 1.0), Vec3::new(1.0, 0.9, 0.8)),
        Light::directional(Vec3::new(0.5, -0.3, 1.0), Vec3::new(0.3, 0.4, 0.6)),
    ];
    s
}

/// Normals over most of the sphere of directions: corners (+-1, +-1, z0) normalized and
/// interpolated (z0 small: down to ~85 degrees from +Z; the rotation puts them anywhere).
fn wide_normals(size: u32, rotation: Mat3, z0: f32) -> HarnessScene {
    let mut s = HarnessScene::new(size, size);
    s.normal = Affine {
        origin: rotation * Vec3::new(0.0, 0.0, z0),
        dx: rotation * Vec3::X,
        dy: rotation * Vec3::Y,
    };
    s
}

// ---------------------------------------------------------------------------------------------
// Hard cases and wrong references
// ---------------------------------------------------------------------------------------------

/// Zero, denormal, huge and axis-aligned vectors for the normal (and view) uniforms of the
/// hard cases.
const HARD_VECTORS: [(&str, Vec3); 6] = [
    ("0", Vec3::ZERO),
    ("1e-30", Vec3::splat(1e-30)),
    ("3e30", Vec3::new(3e30, -2e30, 1e30)),
    ("+Y", Vec3::Y),
    ("-Y", Vec3::NEG_Y),
    ("-Z", Vec3::NEG_Z),
];

/// Renders `m` for every normal of [`HARD_VECTORS`] in its `n.value` uniform (and, with
/// `has_view`, every view in `v.value`): no NaN / Inf pixel, and where `reference(n, v)` gives
/// a value, every pixel equals it under the HDR bound.
fn hard_vector_cases(
    h: &Harness,
    name: &str,
    m: &mut GpuMaterial,
    has_view: bool,
    reference: impl Fn(Vec3, Vec3) -> Option<Vec3>,
) {
    for (nl, nv) in HARD_VECTORS {
        m.set_param("n.value", &nv.to_array()).unwrap();
        let views: &[(&str, Vec3)] = if has_view {
            &HARD_VECTORS
        } else {
            &[("+Z", Vec3::Z)]
        };
        for &(vl, vv) in views {
            if has_view {
                m.set_param("v.value", &vv.to_array()).unwrap();
            }
            let label = format!("{name} N={nl} V={vl}");
            finite(&label, h, m);
            if let Some(want) = reference(nv, vv) {
                let cmp = measure(h, m, HDR, |_| Some(want.extend(1.0)));
                row(&label, &cmp, HDR, 16 * 16);
            }
        }
    }
}

/// Prints the row of a wrong reference and asserts that `bound` rejects it.
fn rejected(name: &str, cmp: &Comparison, bound: Bound) {
    println!(
        "gpu_vs_cpu | wrong: {name:<49} | max {:>9.2e} | mean {:>9.2e} | {:<30} | rejected: {}",
        cmp.max_abs,
        cmp.mean_abs,
        bound.text(),
        check_bound(cmp, bound).is_err()
    );
    assert!(check_bound(cmp, bound).is_err(), "{name} passed: {cmp:?}");
}
