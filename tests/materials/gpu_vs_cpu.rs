//! GPU vs CPU reference images for every technique node (issue 4, item 5).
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
//! Without an adapter the tests return early through `test_renderer()`, which fails the test
//! under `CI=true`.

use glam::{Mat3, Vec2, Vec3, Vec4, Vec4Swizzles};
use shadeloom_core::std_nodes::{Combine, Split, Swizzle, Texture, Uniform};
use shadeloom_core::{
    ColorSpace, Graph, NodeRef, SceneInfo, Source, TextureDimension, Value, ValueType, compile,
};
use shadeloom_techniques::ao::AoModulate;
use shadeloom_techniques::env::{self as envl, Direction, EnvLookup, EnvSource, Mapping};
use shadeloom_techniques::hemisphere::{HemisphereAmbient, HemisphereForm, sky_weight};
use shadeloom_techniques::ibl::{IblCombine, ibl_combine};
use shadeloom_techniques::normal::reference as nref;
use shadeloom_techniques::normal::{Encoding, Frame, PerturbNormal, ToTangentSpace};
use shadeloom_techniques::parallax::{self, ParallaxOffset};
use shadeloom_techniques::phong::{self, Lighting, Model};
use shadeloom_techniques::precompute::sh::ShCoefficients;
use shadeloom_techniques::precompute::{CubeFace, CubeImage, EquirectImage};
use shadeloom_techniques::sh::{ShAxes, ShEval, UFFIZI, coefficients_param};
use shadeloom_techniques::texture::TextureSample;
use shadeloom_techniques::texture::reference::Image;
use shadeloom_wgpu::harness::{Affine, Comparison, Harness, HarnessScene, PixelInputs};
use shadeloom_wgpu::texture::{Texels, TextureData, srgb8_to_linear};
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

fn check_bound(cmp: &Comparison, bound: Bound) -> Result<(), String> {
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
    let s = g.add("out_split", Split(ValueType::Vec2));
    g.connect(source, s, "in");
    let c = g.add("out_combine", Combine(ValueType::Vec3));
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
    g.connect(shadeloom_core::Builtin::Color, s, "in");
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
// perturb-normal
// ---------------------------------------------------------------------------------------------

/// The texel a map of `encoding` stores for the tangent-space normal `n` (float maps).
fn encode(n: Vec3, encoding: Encoding) -> Vec4 {
    let n = match encoding {
        Encoding::DirectX | Encoding::TwoChannelDirectX => Vec3::new(n.x, -n.y, n.z),
        _ => n,
    };
    let z = match encoding {
        // Two-channel maps carry no z; write a wrong one to prove it is reconstructed.
        Encoding::TwoChannel | Encoding::TwoChannelDirectX => -0.3,
        _ => n.z,
    };
    (Vec3::new(n.x, n.y, z) * 0.5 + Vec3::splat(0.5)).extend(1.0)
}

/// Screen-space derivatives of position and uv0 as the GPU sees them: one pixel is 2 / size
/// in NDC, and the framebuffer's y points down (NDC y up).
#[derive(Debug, Clone, Copy)]
struct Derivatives {
    dp1: Vec3,
    dp2: Vec3,
    duv1: Vec2,
    duv2: Vec2,
}

fn derivatives(s: &HarnessScene) -> Derivatives {
    let (kx, ky) = (2.0 / s.width as f32, -2.0 / s.height as f32);
    Derivatives {
        dp1: s.position.dx * kx,
        dp2: s.position.dy * ky,
        duv1: s.uv0.dx * kx,
        duv2: s.uv0.dy * ky,
    }
}

fn perturb_graph(node: PerturbNormal, strength: f32, map: &str) -> Graph {
    let mut g = Graph::new(&format!("perturb-{}", node.encoding.name()));
    let t = texture_node(&mut g, "map", map, TextureDimension::D2);
    let p = g.add("pn", node);
    g.connect(t, p, "map").set_param(p, "strength", strength);
    g.output("color", p.out("normal"));
    g
}

#[test]
fn perturb_normal_matches_reference_for_every_encoding_and_frame() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let mut maps = Vec::new();
    for e in Encoding::ALL {
        let img = Image::from_fn(64, 64, |uv| encode(bump_normal(uv), e));
        let src = format!("@gvc_normal_{}", e.name());
        upload_image(&r, &mut res, &src, &img);
        maps.push((e, src, img));
    }
    // The realistic 8-bit map: a baker's round-to-nearest texels (rgb encoding).
    let bytes: Vec<u8> = (0..64 * 64)
        .flat_map(|i| {
            let uv = Vec2::new(
                ((i % 64) as f32 + 0.5) / 64.0,
                ((i / 64) as f32 + 0.5) / 64.0,
            );
            let c = nref::encode_unorm8(bump_normal(uv)) * 255.0;
            [c.x as u8, c.y as u8, c.z as u8, 255]
        })
        .collect();
    let img8 = upload_unorm8(&r, &mut res, "@gvc_normal8", (64, 64), bytes, false);

    let scene = tilted_scene(48);
    // Mirrored UVs: u runs the other way, the tangent is -dP/dx with w = -1 (same B).
    let mut mirrored = scene.clone();
    mirrored.tangent = Affine::constant((-mirrored.position.dx.normalize()).extend(-1.0));
    mirrored.uv0.dx = -mirrored.uv0.dx;
    let (d, dm) = (derivatives(&scene), derivatives(&mirrored));
    let h = Harness::new(&r, scene).unwrap();
    let hm = Harness::new(&r, mirrored).unwrap();

    let world = |n_ts: Vec3, p: &PixelInputs, frame: Frame, d: Derivatives| match frame {
        Frame::Vertex => nref::vertex_frame(n_ts, p.normal, p.tangent),
        Frame::Cotangent => nref::cotangent_frame(n_ts, p.normal, d.dp1, d.dp2, d.duv1, d.duv2),
    };
    for (e, src, img) in &maps {
        for frame in [Frame::Vertex, Frame::Cotangent] {
            let strength = if *e == Encoding::Rgb { 0.7 } else { 1.0 };
            let m = gpu_material(
                &r,
                &perturb_graph(
                    PerturbNormal::new().encoding(*e).frame(frame),
                    strength,
                    src,
                ),
                &mut res,
            );
            let name = format!("perturb-normal {} {frame:?}", e.name());
            case(&name, &h, &m, LDR, |p| {
                let n_ts = nref::decode(img.sample(p.uv0).xyz(), *e, strength);
                Some(world(n_ts, p, frame, d).extend(1.0))
            });
            case(&format!("{name} mirrored"), &hm, &m, LDR, |p| {
                let n_ts = nref::decode(img.sample(p.uv0).xyz(), *e, strength);
                Some(world(n_ts, p, frame, dm).extend(1.0))
            });
        }
    }
    // Tangent-space output (the lecture's per-vertex L and V path).
    let (_, src, img) = &maps[0];
    let m = gpu_material(
        &r,
        &perturb_graph(PerturbNormal::tangent_space(), 1.0, src),
        &mut res,
    );
    case("perturb-normal rgb space=tangent", &h, &m, LDR, |p| {
        Some(nref::decode(img.sample(p.uv0).xyz(), Encoding::Rgb, 1.0).extend(1.0))
    });
    // 8-bit map. lavapipe returns filtered Rgba8Unorm texels snapped to the 1/255 grid (every
    // value of `texture-sample unorm8` lies on it; up to 1.27/255 from the exact bilinear
    // value), which Vulkan allows. Decoding doubles that (n = 2c - 1): up to ~2.6/255 per
    // component, hence max 3/255 here; the mean stays within the 0.5/255 bound.
    let bound8 = Bound::Abs {
        max: 3.0 / 255.0,
        mean: 0.5 / 255.0,
    };
    let m = gpu_material(
        &r,
        &perturb_graph(PerturbNormal::new(), 1.0, "@gvc_normal8"),
        &mut res,
    );
    case("perturb-normal rgb 8-bit map Vertex", &h, &m, bound8, |p| {
        let n_ts = nref::decode(img8.sample(p.uv0).xyz(), Encoding::Rgb, 1.0);
        Some(nref::vertex_frame(n_ts, p.normal, p.tangent).extend(1.0))
    });
}

/// On an isotropic, orthogonal UV layout the per-pixel cotangent frame must reproduce the frame
/// of the mesh's own tangents (T = dP/du, B = w N x T = -dP/dv, the convention of the built-in
/// meshes and of `@bricks_normal`: green = the image's up).
#[test]
fn cotangent_frame_agrees_with_the_mesh_tangent_frame() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let img = Image::from_fn(64, 64, |uv| encode(bump_normal(uv), Encoding::Rgb));
    upload_image(&r, &mut res, "@gvc_normal_frame", &img);
    let rot = Mat3::from_axis_angle(Vec3::new(0.3, -0.8, 0.5).normalize(), 0.6);
    let mut scene = HarnessScene::new(32, 32);
    scene.position = Affine {
        origin: Vec3::ZERO,
        dx: rot * Vec3::X,
        dy: rot * Vec3::Y,
    };
    scene.normal = Affine::constant(rot * Vec3::Z);
    scene.tangent = Affine::constant((rot * Vec3::X).extend(1.0));
    scene.camera_position = rot * Vec3::new(0.0, 0.0, 2.0);
    let h = Harness::new(&r, scene).unwrap();
    let m = gpu_material(
        &r,
        &perturb_graph(
            PerturbNormal::new().frame(Frame::Cotangent),
            1.0,
            "@gvc_normal_frame",
        ),
        &mut res,
    );
    // What the GPU does today: T = -dP/du with B unchanged (the frame (-T, w = -1)).
    let flipped = measure(&h, &m, LDR, |p| {
        let n_ts = nref::decode(img.sample(p.uv0).xyz(), Encoding::Rgb, 1.0);
        let t = (-p.tangent.xyz()).extend(-p.tangent.w);
        Some(nref::vertex_frame(n_ts, p.normal, t).extend(1.0))
    });
    println!(
        "gpu_vs_cpu | cotangent frame vs (-T, w = -1) frame               | max {:>9.2e} | mean {:>9.2e}",
        flipped.max_abs, flipped.mean_abs
    );
    case("cotangent frame vs mesh tangent frame", &h, &m, LDR, |p| {
        let n_ts = nref::decode(img.sample(p.uv0).xyz(), Encoding::Rgb, 1.0);
        Some(nref::vertex_frame(n_ts, p.normal, p.tangent).extend(1.0))
    });
}

// ---------------------------------------------------------------------------------------------
// parallax-offset
// ---------------------------------------------------------------------------------------------

const PARALLAX_SCALE: f32 = 0.08;
const PARALLAX_BIAS: f32 = 0.04;

fn parallax_variants() -> Vec<ParallaxOffset> {
    vec![
        ParallaxOffset::offset_limiting(),
        ParallaxOffset::kaneko(),
        ParallaxOffset::iterative(4).unwrap(),
        ParallaxOffset::steep(16).unwrap(),
        ParallaxOffset::occlusion(8, 32).unwrap(),
        ParallaxOffset::relief(16, 6).unwrap(),
    ]
}

fn variant_name(v: &ParallaxOffset) -> String {
    format!("{:?}", v.variant)
}

/// `view` from `to-tangent-space` (per vertex, interpolated) or from a uniform `view.value`.
fn parallax_graph(node: ParallaxOffset, map: &str, uniform_view: bool) -> Graph {
    let mut g = Graph::new("parallax");
    let t = texture_node(&mut g, "map", map, TextureDimension::D2);
    let p = g.add("px", node);
    if uniform_view {
        let v = uniform(&mut g, "view", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
        g.connect(v, p, "view");
    } else {
        let tts = g.add("tts", ToTangentSpace::new(1).unwrap());
        g.connect(tts.out("view"), p, "view");
    }
    g.connect(t, p, "map")
        .set_param(p, "scale", PARALLAX_SCALE)
        .set_param(p, "bias", PARALLAX_BIAS);
    output_vec2(&mut g, p.out("uv"));
    g
}

/// Texture coordinates: the offsets reach ~0.04 (head-on) to ~1.6 (grazing, Kaneko), the
/// height texture is 64 texels wide. 2e-4 uv is 1/80 texel, 0.5% of the head-on offset; the
/// GPU and CPU differ by float rounding of the interpolated uv and view and by the GPU's
/// bilinear weight precision (~1e-6 measured on lavapipe). The searches (steep, POM, relief)
/// are discontinuous where a layer test `h >= z` flips: a rounding-level difference there
/// would move the result by a whole layer step. None flips here; a GPU where one does fails
/// this bound on purpose, and the failure names the pixel.
const UV_BOUND: Bound = Bound::Abs {
    max: 2e-4,
    mean: 2e-5,
};

#[test]
fn parallax_offset_matches_reference_for_every_variant() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let img = Image::from_fn(64, 64, |uv| Vec4::new(height(uv), 0.0, 0.0, 1.0));
    upload_image(&r, &mut res, "@gvc_height", &img);
    let hfn = |p: Vec2| img.sample(p).x;

    let mut oblique = HarnessScene::new(48, 48);
    oblique.camera_position = Vec3::new(0.9, -0.6, 1.1);
    let mut grazing = HarnessScene::new(48, 48);
    // V.z from ~0.044 (clamped to 0.05) at x = -1 to ~0.07 at x = 1.
    grazing.camera_position = Vec3::new(4.0, 0.5, 0.22);
    for (scene_name, scene) in [("oblique", oblique), ("grazing", grazing)] {
        let h = Harness::new(&r, scene).unwrap();
        for node in parallax_variants() {
            let m = gpu_material(&r, &parallax_graph(node, "@gvc_height", false), &mut res);
            let name = format!("parallax {} {scene_name}", variant_name(&node));
            let reference = |p: &PixelInputs| {
                let view =
                    nref::to_tangent_space(p.camera_position - p.position, p.normal, p.tangent);
                let uv = parallax::reference::parallax_uv(
                    &node,
                    p.uv0,
                    view,
                    PARALLAX_SCALE,
                    PARALLAX_BIAS,
                    &hfn,
                );
                Some(Vec4::new(uv.x, uv.y, 0.0, 1.0))
            };
            case(&name, &h, &m, UV_BOUND, reference);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// texture-sample
// ---------------------------------------------------------------------------------------------

#[test]
fn texture_sample_matches_the_bilinear_reference() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    // Smooth float texture and a hashed (every texel independent) sRGB 8-bit one.
    let smooth = Image::from_fn(32, 16, |uv| {
        Vec4::new(
            0.5 + 0.5 * (TAU * uv.x).sin(),
            0.5 + 0.5 * (TAU * 2.0 * uv.y).cos(),
            uv.x * uv.y,
            0.25 + 0.5 * uv.y,
        )
    });
    upload_image(&r, &mut res, "@gvc_smooth", &smooth);
    let bytes: Vec<u8> = (0..32 * 32 * 4).map(|i| (hash(i) * 256.0) as u8).collect();
    let noisy = upload_unorm8(
        &r,
        &mut res,
        "@gvc_noise_srgb",
        (32, 32),
        bytes.clone(),
        true,
    );
    // lavapipe snaps filtered Rgba8Unorm results to the 1/255 grid: up to 1.27/255 off the
    // exact bilinear value, inside the 2/255 bound.
    let noisy_unorm = upload_unorm8(&r, &mut res, "@gvc_noise_unorm", (32, 32), bytes, false);
    // Two levels with unrelated content, so an explicit lod 1 proves which level is read.
    let level0: Vec<f32> = (0..16 * 16 * 4).map(|i| hash(1000 + i)).collect();
    let level1: Vec<f32> = (0..8 * 8 * 4).map(|i| hash(5000 + i)).collect();
    let lv1 = Image {
        width: 8,
        height: 8,
        texels: level1.chunks(4).map(|c| Vec4::from_slice(c)).collect(),
    };
    let data = TextureData::new(
        16,
        16,
        1,
        2,
        false,
        Texels::Float([level0, level1].concat()),
    )
    .unwrap();
    res.insert(
        "@gvc_two_levels",
        r.upload_texture(&data, "two levels").unwrap(),
    );

    let mut scene = HarnessScene::new(48, 48);
    // uv over [-0.35, 1.45] x [-0.2, 1.3] with some shear: repeat addressing on both sides.
    scene.uv0 = Affine {
        origin: Vec2::new(0.55, 0.55),
        dx: Vec2::new(0.9, 0.1),
        dy: Vec2::new(0.05, -0.75),
    };
    let h = Harness::new(&r, scene).unwrap();
    let build = |node: TextureSample, src: &str, lod: Option<f32>| {
        let mut g = Graph::new("texture-sample");
        let t = texture_node(&mut g, "tex", src, TextureDimension::D2);
        let s = g.add("ts", node);
        g.connect(t, s, "texture");
        if let Some(l) = lod {
            g.connect(l, s, "lod");
        }
        g.output("color", s.out("rgba"));
        g
    };
    let m = gpu_material(
        &r,
        &build(TextureSample::new(), "@gvc_smooth", None),
        &mut res,
    );
    case("texture-sample float auto-lod", &h, &m, LDR, |p| {
        Some(smooth.sample(p.uv0))
    });
    let m = gpu_material(
        &r,
        &build(TextureSample::new(), "@gvc_noise_srgb", None),
        &mut res,
    );
    case("texture-sample srgb8 (hashed texels)", &h, &m, LDR, |p| {
        Some(noisy.sample(p.uv0))
    });
    let m = gpu_material(
        &r,
        &build(TextureSample::new(), "@gvc_noise_unorm", None),
        &mut res,
    );
    case("texture-sample unorm8 (hashed texels)", &h, &m, LDR, |p| {
        Some(noisy_unorm.sample(p.uv0))
    });
    let m = gpu_material(
        &r,
        &build(TextureSample::explicit_lod(), "@gvc_two_levels", Some(1.0)),
        &mut res,
    );
    case("texture-sample explicit lod 1", &h, &m, LDR, |p| {
        Some(lv1.sample(p.uv0))
    });
    let m = gpu_material(
        &r,
        &build(TextureSample::grad(), "@gvc_smooth", None),
        &mut res,
    );
    case("texture-sample grad", &h, &m, LDR, |p| {
        Some(smooth.sample(p.uv0))
    });
}

// ---------------------------------------------------------------------------------------------
// phong / blinn-phong
// ---------------------------------------------------------------------------------------------

/// The `phong` / `blinn-phong` node with two lights.
fn lighting(model: Model, normalized: bool) -> Lighting {
    match model {
        Model::Phong => Lighting::phong(),
        Model::BlinnPhong => Lighting::blinn_phong(),
    }
    .lights(2)
    .expect("2 lights")
    .normalized(normalized)
}

#[test]
fn phong_and_blinn_phong_match_reference() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    // Base color in rgb, gloss in a.
    let albedo = Image::from_fn(32, 32, |uv| {
        Vec4::new(
            0.7 + 0.2 * (TAU * uv.x).sin(),
            0.5 + 0.2 * (TAU * uv.y).cos(),
            0.3 + 0.1 * (TAU * (uv.x + uv.y)).sin(),
            0.6 + 0.4 * (TAU * 2.0 * uv.x).sin() * (TAU * uv.y).sin(),
        )
    });
    upload_image(&r, &mut res, "@gvc_albedo_gloss", &albedo);
    let scene = tilted_scene(48);
    let h = Harness::new(&r, scene).unwrap();
    let specular_color = Vec3::new(0.6, 0.55, 0.5);
    let ambient = Vec3::new(0.05, 0.06, 0.07);
    let exponent = 40.0;
    for model in [Model::Phong, Model::BlinnPhong] {
        for normalized in [false, true] {
            let node = lighting(model, normalized);
            let mut g = Graph::new("lighting");
            let t = texture_node(&mut g, "albedo", "@gvc_albedo_gloss", TextureDimension::D2);
            let s = g.add("sample", TextureSample::new());
            let l = g.add("light", node);
            g.connect(t, s, "texture")
                .connect(s.out("rgb"), l, "base_color")
                .connect(s.out("a"), l, "gloss")
                .set_param(l, "specular_color", specular_color.to_array())
                .set_param(l, "exponent", exponent)
                .set_param(l, "ambient", ambient.to_array());
            g.output("color", l.out("color"));
            let m = gpu_material(&r, &g, &mut res);
            let name = format!(
                "{} normalized={normalized} 2 lights, maps",
                shadeloom_core::Node::kind(&node)
            );
            // Normalized lobes reach (n+2)/2 = 21 times the specular color: HDR.
            let bound = if normalized { HDR } else { LDR };
            case(&name, &h, &m, bound, |p| {
                let tex = albedo.sample(p.uv0);
                let lights = [0, 1].map(|i| phong::reference::Light {
                    dir: p.light_dirs[i],
                    color: p.light_colors[i],
                });
                let surface = phong::reference::Surface {
                    base_color: tex.xyz(),
                    gloss: tex.w,
                    specular_color,
                    exponent,
                    ambient,
                };
                let s = phong::reference::shade(
                    model, normalized, p.normal, p.view_dir, &lights, &surface,
                );
                Some(s.color.extend(1.0))
            });
        }
    }
}

// ---------------------------------------------------------------------------------------------
// hemisphere-ambient
// ---------------------------------------------------------------------------------------------

#[test]
fn hemisphere_ambient_matches_reference_in_both_forms() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let sky = Vec3::new(0.6, 0.7, 0.9);
    let ground = Vec3::new(0.2, 0.17, 0.13);
    let sky_dir = Vec3::new(0.2, 1.0, 0.3);
    // Normals from straight up the sky direction to straight down (rotation: +Z -> sky).
    let rot = Mat3::from_quat(glam::Quat::from_rotation_arc(Vec3::Z, sky_dir.normalize()));
    for (scene_name, z0) in [("upper", 0.3), ("lower", -0.3)] {
        let h = Harness::new(&r, wide_normals(48, rot, z0)).unwrap();
        for form in [HemisphereForm::Cosine, HemisphereForm::LegacySin] {
            let node = HemisphereAmbient::new(form);
            let mut g = Graph::new("hemisphere");
            let n = g.add("hemi", node);
            g.set_param(n, "sky_color", sky.to_array())
                .set_param(n, "ground_color", ground.to_array())
                .set_param(n, "sky_direction", sky_dir.to_array());
            g.output("color", n.out("color"));
            let m = gpu_material(&r, &g, &mut res);
            case(
                &format!("hemisphere-ambient {form:?} {scene_name}"),
                &h,
                &m,
                LDR,
                |p| Some(node.reference(p.normal, sky_dir, sky, ground).extend(1.0)),
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// env-lookup
// ---------------------------------------------------------------------------------------------

fn env_graph(node: EnvLookup, map: &str, dim: TextureDimension, scale: Vec3) -> Graph {
    let mut g = Graph::new("env");
    let t = texture_node(&mut g, "map", map, dim);
    let e = g.add("env", node);
    g.connect(t, e, "map")
        .set_param(e, "scale", scale.to_array());
    g.output("color", e.out("color"));
    g
}

/// Reflection vectors over all six faces: normals sweeping +-55 degrees, a close camera.
fn reflect_scene(size: u32) -> HarnessScene {
    let mut s = HarnessScene::new(size, size);
    s.normal = Affine {
        origin: Vec3::new(0.0, 0.0, 1.0),
        dx: Vec3::new(1.4, 0.0, 0.0),
        dy: Vec3::new(0.0, 1.4, 0.3),
    };
    s.camera_position = Vec3::new(0.2, 0.1, 1.2);
    s
}

#[test]
fn env_lookup_matches_reference_for_cube_equirect_and_sphere() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    const CUBE: usize = 32;
    let cube = CubeImage::from_fn(CUBE, env_radiance);
    upload_cube(&r, &mut res, "@gvc_cube", &cube);
    let eq = EquirectImage::from_fn(64, 32, env_radiance);
    upload_equirect(&r, &mut res, "@gvc_equirect", &eq);
    let sphere = Image::from_fn(64, 64, |uv| {
        rgb(env_radiance(envl::sphere_uv_to_dir(uv))).extend(1.0)
    });
    upload_image(&r, &mut res, "@gvc_sphere", &sphere);

    let reflect = Harness::new(&r, reflect_scene(48)).unwrap();
    let rot = Mat3::from_axis_angle(Vec3::new(1.0, 0.4, -0.3).normalize(), 2.2);
    let normals = Harness::new(&r, wide_normals(48, rot, 0.15)).unwrap();
    let scale = Vec3::new(1.0, 0.8, 1.2);
    let lookups = [
        ("cube reflect", EnvLookup::mirror_cube(), &reflect),
        (
            "cube reflect levo",
            EnvLookup::mirror_cube().with_levo(true),
            &reflect,
        ),
        ("cube normal", EnvLookup::irradiance_cube(), &normals),
        (
            "equirect reflect",
            EnvLookup::new(Mapping::Equirect, Direction::Reflect),
            &reflect,
        ),
        (
            "equirect normal",
            EnvLookup::new(Mapping::Equirect, Direction::Normal),
            &normals,
        ),
        (
            "sphere reflect",
            EnvLookup::new(Mapping::Sphere, Direction::Reflect),
            &reflect,
        ),
        (
            "sphere normal",
            EnvLookup::new(Mapping::Sphere, Direction::Normal),
            &normals,
        ),
    ];
    for (name, node, h) in lookups {
        let (resource, dimension) = match node.mapping {
            Mapping::Cube => ("@gvc_cube", TextureDimension::Cube),
            Mapping::Equirect => ("@gvc_equirect", TextureDimension::D2),
            Mapping::Sphere => ("@gvc_sphere", TextureDimension::D2),
        };
        let m = gpu_material(&r, &env_graph(node, resource, dimension, scale), &mut res);
        case(&format!("env-lookup {name}"), h, &m, HDR, |p| {
            let d = node.lookup_direction(p.normal, p.view_dir, p.view_rotation);
            let reference = |source| {
                node.reference(source, p.normal, p.view_dir, p.view_rotation, scale)
                    .unwrap()
            };
            let c = match node.mapping {
                // Seamless cross-face filtering differs from the CPU's extended-plane taps.
                Mapping::Cube if cube_edge_texels(d, CUBE) < 1.5 => return None,
                Mapping::Cube => reference(EnvSource::Cube(&cube)),
                Mapping::Equirect => {
                    // The GPU clamps v to the first / last row centres; the CPU continues
                    // over the pole.
                    let v = envl::equirect_uv(d).y * eq.height() as f32;
                    if v < 1.0 || v > eq.height() as f32 - 1.0 {
                        return None;
                    }
                    reference(EnvSource::Equirect(&eq))
                }
                // Near R = (0, 0, -1) the map is singular (the whole rim is one direction).
                Mapping::Sphere if d.z < -0.9 => return None,
                Mapping::Sphere => sphere.sample(node.texture_uv(d).unwrap()).xyz() * scale,
            };
            Some(c.extend(1.0))
        });
    }
}

/// The SPEC's face table through the real `env-lookup` node: texel (i, j) of face f holds
/// (s, t, (f + 1) / 8) at its centre, so bilinear filtering returns the sampled (s, t) exactly.
#[test]
fn env_lookup_cube_face_selection_follows_the_spec_table() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let n = 16usize;
    let cube = CubeImage::from_texel_fn(n, |face, i, j| {
        [
            (i as f32 + 0.5) / n as f32,
            (j as f32 + 0.5) / n as f32,
            (face.index() + 1) as f32 / 8.0,
        ]
    });
    upload_cube(&r, &mut res, "@gvc_faces", &cube);
    let mut g = Graph::new("faces");
    let t = texture_node(&mut g, "map", "@gvc_faces", TextureDimension::Cube);
    let d = uniform(&mut g, "dir", ValueType::Vec3, vec![1.0, 0.0, 0.0]);
    let e = g.add("env", EnvLookup::irradiance_cube());
    g.connect(t, e, "map").connect(d, e, "normal");
    g.output("color", e.out("color"));
    let mut m = gpu_material(&r, &g, &mut res);
    let h = Harness::new(&r, HarnessScene::new(4, 4)).unwrap();
    let dirs = [
        (Vec3::new(-0.78, 0.3, -0.5), CubeFace::NegX),
        (Vec3::new(0.9, 0.2, -0.3), CubeFace::PosX),
        (Vec3::new(0.3, 0.8, -0.45), CubeFace::PosY),
        (Vec3::new(-0.2, -0.7, 0.6), CubeFace::NegY),
        (Vec3::new(0.35, -0.25, 0.8), CubeFace::PosZ),
        (Vec3::new(-0.5, 0.4, -0.9), CubeFace::NegZ),
    ];
    for (dir, want_face) in dirs {
        m.set_param("dir.value", &dir.to_array()).unwrap();
        let px = finite(&format!("cube face {dir}"), &h, &m)[5];
        let (face, s, t) = envl::cube_face_st(dir);
        assert_eq!(face, want_face, "CPU face of {dir}");
        let gpu_face = (px.z * 8.0).round() as usize - 1;
        println!(
            "gpu_vs_cpu | cube face {dir:<28} | GPU {} s={:.4} t={:.4} | table {} s={s:.4} t={t:.4}",
            CubeFace::ALL[gpu_face].name(),
            px.x,
            px.y,
            face.name()
        );
        assert_eq!(gpu_face, face.index(), "GPU face of {dir}");
        assert!(
            (px.x - s).abs() < 2e-3 && (px.y - t).abs() < 2e-3,
            "{dir}: GPU ({}, {}) vs table ({s}, {t})",
            px.x,
            px.y
        );
    }
    // The SPEC's worked example.
    let (face, s, t) = envl::cube_face_st(Vec3::new(-0.78, 0.3, -0.5));
    assert_eq!(face, CubeFace::NegX);
    assert!(
        (s - 0.18).abs() < 0.005 && (t - 0.31).abs() < 0.005,
        "{s} {t}"
    );
}

// ---------------------------------------------------------------------------------------------
// sh-eval
// ---------------------------------------------------------------------------------------------

fn sh_graph(node: ShEval, coeffs: &[Vec3], scale: f32) -> Graph {
    let mut g = Graph::new("sh");
    let s = g.add("sh", node);
    g.set_param(s, "coefficients", coefficients_param(coeffs))
        .set_param(s, "scale", scale);
    g.output("color", s.out("color"));
    g
}

#[test]
fn sh_eval_matches_reference_for_orders_axes_and_clamp() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let uffizi: Vec<Vec3> = UFFIZI.iter().map(|c| rgb(*c)).collect();
    // A sun of the bundled HDRIs' strength (~34000) from world +X; normals reach 134 degrees
    // from it, past the ringing minimum at 122 degrees.
    let sun_dir = Vec3::new(1.0, 0.15, 0.1).normalize();
    let sun = ShCoefficients::directional(2, sun_dir, [34000.0, 30000.0, 26000.0])
        .unwrap()
        .sh9()
        .to_vec();
    let rot = Mat3::from_axis_angle(Vec3::Y, -std::f32::consts::FRAC_PI_2);
    let h_up = Harness::new(&r, wide_normals(48, Mat3::IDENTITY, 0.2)).unwrap();
    // +Z -> -X: normals around -X, away from the sun.
    let h_back = Harness::new(&r, wide_normals(48, rot, 0.2)).unwrap();
    // With scale 1/pi the sun's E peaks near 34000; the f32 sums of terms that large cancel to
    // ~1e-6 of them (measured ~4e-5 relative), so errors are relative above 1e-3 of the peak.
    let sun_bound = Bound::Rel {
        floor: 34.0,
        max: 2.0 / 255.0,
        mean: 0.5 / 255.0,
    };
    let cases: Vec<(&str, ShEval, Vec<Vec3>, f32, Bound)> = vec![
        (
            "order 1 y-up (uffizi bands 0-1)",
            ShEval::irradiance(1).unwrap(),
            uffizi[..4].to_vec(),
            1.0,
            LDR,
        ),
        (
            "order 1 direct",
            ShEval::irradiance(1).unwrap().with_axes(ShAxes::Direct),
            uffizi[..4].to_vec(),
            FRAC_1_PI,
            LDR,
        ),
        (
            "order 2 lecture (uffizi, direct)",
            ShEval::lecture(),
            uffizi.clone(),
            1.0,
            LDR,
        ),
        (
            "order 2 y-up clamp",
            ShEval::irradiance(2).unwrap().with_clamp(true),
            uffizi.clone(),
            1.0,
            LDR,
        ),
        (
            "order 2 y-up HDR sun, no clamp",
            ShEval::irradiance(2).unwrap(),
            sun.clone(),
            FRAC_1_PI,
            sun_bound,
        ),
        (
            "order 2 y-up HDR sun, clamp",
            ShEval::irradiance(2).unwrap().with_clamp(true),
            sun.clone(),
            FRAC_1_PI,
            sun_bound,
        ),
    ];
    for (name, node, coeffs, scale, bound) in cases {
        let m = gpu_material(&r, &sh_graph(node, &coeffs, scale), &mut res);
        for (side, h) in [("front", &h_up), ("back", &h_back)] {
            case(&format!("sh-eval {name} {side}"), h, &m, bound, |p| {
                Some(
                    node.reference(&coeffs, p.normal, scale)
                        .unwrap()
                        .extend(1.0),
                )
            });
        }
    }
}

// ---------------------------------------------------------------------------------------------
// ao-modulate
// ---------------------------------------------------------------------------------------------

#[test]
fn ao_modulate_matches_reference_for_vertex_and_texture_sources() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let ao_map = Image::from_fn(32, 32, |uv| {
        Vec4::new(
            0.2,
            0.5 + 0.45 * (TAU * uv.x).sin() * (TAU * uv.y).cos(),
            0.9,
            0.3 + 0.6 * uv.x,
        )
    });
    upload_image(&r, &mut res, "@gvc_ao", &ao_map);
    let mut scene = tilted_scene(48);
    // Occlusion from -0.55 to 1.55: clamped to [0, 1] on both sides.
    scene.occlusion = Affine {
        origin: 0.5,
        dx: 0.75,
        dy: 0.3,
    };
    let h = Harness::new(&r, scene).unwrap();
    let direct = Vec3::new(0.1, 0.05, 0.02);
    let albedo = Vec3::new(0.8, 0.5, 0.25);
    let strength = 0.8;
    let cases = [
        ("vertex", AoModulate::vertex(), None),
        (
            "vertex multibounce",
            AoModulate::vertex().with_multibounce(true),
            None,
        ),
        ("texture g (uv1)", AoModulate::texture(1), Some(1)),
        (
            "texture a multibounce (uv1)",
            AoModulate::texture(3).with_multibounce(true),
            Some(3),
        ),
    ];
    for (name, node, channel) in cases {
        let mut g = Graph::new("ao");
        let ambient = color_rgb(&mut g);
        let a = g.add("ao", node);
        g.connect(ambient, a, "ambient")
            .connect(direct.to_array(), a, "direct")
            .set_param(a, "strength", strength);
        if node.multibounce {
            g.connect(albedo.to_array(), a, "albedo");
        }
        if channel.is_some() {
            let t = texture_node(&mut g, "ao_map", "@gvc_ao", TextureDimension::D2);
            g.connect(t, a, "ao_map");
        }
        g.output("color", a.out("color"));
        let m = gpu_material(&r, &g, &mut res);
        case(&format!("ao-modulate {name}"), &h, &m, LDR, |p| {
            let ao = match channel {
                None => p.occlusion,
                Some(c) => ao_map.sample(p.uv1)[c],
            };
            let (color, _) = node.reference(p.color.xyz(), direct, ao, strength, albedo);
            Some(color.extend(1.0))
        });
    }
}

// ---------------------------------------------------------------------------------------------
// ibl-combine
// ---------------------------------------------------------------------------------------------

#[test]
fn ibl_combine_matches_reference_alone_and_fed_by_env_lookups() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    const CUBE: usize = 32;
    let cube = CubeImage::from_fn(CUBE, env_radiance);
    upload_cube(&r, &mut res, "@gvc_ibl_cube", &cube);
    let h = Harness::new(&r, reflect_scene(48)).unwrap();
    let (dp, sp) = (0.8, 0.6);

    // Alone, on exactly known inputs: base = @color.rgb, diffuse = @normal, specular = @view_dir.
    let mut g = Graph::new("ibl-alone");
    let base = color_rgb(&mut g);
    let c = g.add("combine", IblCombine);
    g.connect(base, c, "base")
        .connect(shadeloom_core::Builtin::Normal, c, "diffuse")
        .connect(shadeloom_core::Builtin::ViewDir, c, "specular")
        .set_param(c, "diffuse_percent", dp)
        .set_param(c, "specular_percent", sp);
    g.output("color", c.out("color"));
    let m = gpu_material(&r, &g, &mut res);
    let mut hs = reflect_scene(48);
    hs.color = tilted_scene(48).color;
    let h_alone = Harness::new(&r, hs).unwrap();
    case("ibl-combine on builtins", &h_alone, &m, LDR, |p| {
        Some(ibl_combine(p.color.xyz(), p.normal, p.view_dir, dp, sp).extend(1.0))
    });

    // The lecture's chain: diffuse = env(N) / pi, specular = env(R), base = a constant.
    let base = Vec3::new(0.8, 0.6, 0.4);
    let mut g = Graph::new("ibl-chain");
    let t = texture_node(&mut g, "map", "@gvc_ibl_cube", TextureDimension::Cube);
    let diffuse = g.add("diffuse", EnvLookup::irradiance_cube());
    let specular = g.add("specular", EnvLookup::mirror_cube());
    let c = g.add("combine", IblCombine);
    g.connect(t, diffuse, "map")
        .connect(t, specular, "map")
        .set_param(diffuse, "scale", [FRAC_1_PI; 3])
        .connect(base.to_array(), c, "base")
        .connect(diffuse.out("color"), c, "diffuse")
        .connect(specular.out("color"), c, "specular")
        .set_param(c, "diffuse_percent", dp)
        .set_param(c, "specular_percent", sp);
    g.output("color", c.out("color"));
    let m = gpu_material(&r, &g, &mut res);
    let (dn, sr) = (EnvLookup::irradiance_cube(), EnvLookup::mirror_cube());
    case("ibl-combine <- env-lookup cube (N, R)", &h, &m, HDR, |p| {
        let nd = dn.lookup_direction(p.normal, p.view_dir, p.view_rotation);
        let rd = sr.lookup_direction(p.normal, p.view_dir, p.view_rotation);
        if cube_edge_texels(nd, CUBE) < 1.5 || cube_edge_texels(rd, CUBE) < 1.5 {
            return None;
        }
        let d = rgb(cube.sample_bilinear(nd)) * FRAC_1_PI;
        let s = rgb(cube.sample_bilinear(rd));
        Some(ibl_combine(base, d, s, dp, sp).extend(1.0))
    });
}

// ---------------------------------------------------------------------------------------------
// Hard cases: float targets, zero NaN / Inf
// ---------------------------------------------------------------------------------------------

#[test]
fn hard_cases_render_finite_and_match_their_fallbacks() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let h = Harness::new(&r, tilted_scene(16)).unwrap();

    // perturb-normal: mid-gray maps (0.5 exactly in float, 128/255 and 127/255 in 8 bit) decode
    // to no direction and fall back to the geometric normal, in every encoding and frame.
    upload_image(
        &r,
        &mut res,
        "@gvc_gray",
        &Image::from_fn(4, 4, |_| Vec4::new(0.5, 0.5, 0.5, 1.0)),
    );
    for (src, b) in [("@gvc_gray128", 128u8), ("@gvc_gray127", 127)] {
        upload_unorm8(&r, &mut res, src, (4, 4), [b, b, b, 255].repeat(16), false);
    }
    for src in ["@gvc_gray", "@gvc_gray128", "@gvc_gray127"] {
        for e in Encoding::ALL {
            for frame in [Frame::Vertex, Frame::Cotangent] {
                let node = PerturbNormal::new().encoding(e).frame(frame);
                let m = gpu_material(&r, &perturb_graph(node, 1.0, src), &mut res);
                let name = format!("perturb-normal {} {frame:?} {src}", e.name());
                finite(&name, &h, &m);
                if matches!(e, Encoding::Rgb | Encoding::DirectX) {
                    // Three-channel mid-gray: exactly the geometric normal.
                    case(&name, &h, &m, LDR, |p| Some(p.normal.extend(1.0)));
                }
            }
        }
    }
    // Zero tangent (degenerate tangent generation) and constant UV across the pixel
    // (zero-UV-area triangle): both keep the geometric normal.
    let img = Image::from_fn(64, 64, |uv| encode(bump_normal(uv), Encoding::Rgb));
    upload_image(&r, &mut res, "@gvc_hard_normal", &img);
    let mut g = perturb_graph(PerturbNormal::new(), 1.0, "@gvc_hard_normal");
    let pn = g.find("pn").unwrap();
    g.connect([0.0f32; 4], pn, "tangent");
    let m = gpu_material(&r, &g, &mut res);
    finite("perturb-normal zero tangent", &h, &m);
    case("perturb-normal zero tangent -> N", &h, &m, LDR, |p| {
        Some(p.normal.extend(1.0))
    });
    let mut g = perturb_graph(
        PerturbNormal::new().frame(Frame::Cotangent),
        1.0,
        "@gvc_hard_normal",
    );
    let pn = g.find("pn").unwrap();
    g.connect(Value::Vec2([0.3, 0.3]), pn, "frame_uv");
    let m = gpu_material(&r, &g, &mut res);
    finite("perturb-normal cotangent, constant frame uv", &h, &m);
    case(
        "perturb-normal cotangent constant uv -> N",
        &h,
        &m,
        LDR,
        |p| Some(p.normal.extend(1.0)),
    );

    // parallax-offset: V.z = 0, V.z < 0 (silhouette interpolation), a zero view vector; height
    // maps of all 0 and all 1 and scale 0.
    let hfield = Image::from_fn(32, 32, |uv| Vec4::new(height(uv), 0.0, 0.0, 1.0));
    upload_image(&r, &mut res, "@gvc_hard_height", &hfield);
    upload_image(&r, &mut res, "@gvc_h0", &Image::from_fn(4, 4, |_| Vec4::W));
    upload_image(
        &r,
        &mut res,
        "@gvc_h1",
        &Image::from_fn(4, 4, |_| Vec4::ONE),
    );
    let views = [
        ("V.z=0", Vec3::new(1.0, 0.3, 0.0)),
        ("V.z<0", Vec3::new(0.7, -0.4, -0.3)),
        ("V=-Z", Vec3::new(0.0, 0.0, -1.0)),
        ("V=0", Vec3::ZERO),
        ("V=1e-22 X", Vec3::new(1e-22, 0.0, 0.0)),
    ];
    for node in parallax_variants() {
        for (src, map) in [
            ("@gvc_hard_height", &hfield),
            ("@gvc_h0", &Image::from_fn(4, 4, |_| Vec4::W)),
            ("@gvc_h1", &Image::from_fn(4, 4, |_| Vec4::ONE)),
        ] {
            let mut m = gpu_material(&r, &parallax_graph(node, src, true), &mut res);
            for (label, view) in views {
                m.set_param("view.value", &view.to_array()).unwrap();
                let name = format!("parallax {} {src} {label}", variant_name(&node));
                finite(&name, &h, &m);
                let hfn = |p: Vec2| map.sample(p).x;
                let cmp = measure(&h, &m, UV_BOUND, |p| {
                    let uv = parallax::reference::parallax_uv(
                        &node,
                        p.uv0,
                        view,
                        PARALLAX_SCALE,
                        PARALLAX_BIAS,
                        &hfn,
                    );
                    Some(Vec4::new(uv.x, uv.y, 0.0, 1.0))
                });
                row(&name, &cmp, UV_BOUND, 16 * 16);
            }
            // Scale 0: no offset at all.
            m.set_param("px.scale", &[0.0]).unwrap();
            m.set_param("px.bias", &[0.0]).unwrap();
            m.set_param("view.value", &[0.6, 0.2, 0.1]).unwrap();
            finite(
                &format!("parallax {} {src} scale 0", variant_name(&node)),
                &h,
                &m,
            );
            let cmp = measure(&h, &m, UV_BOUND, |p| Some(p.uv0.extend(0.0).extend(1.0)));
            check_bound(&cmp, UV_BOUND).unwrap_or_else(|e| panic!("scale 0: {e}"));
        }
    }

    // Lighting: zero / huge / denormal normals and views (uniforms), views in the surface
    // plane and just below it, a light below the surface and one exactly in the plane N.L = 0
    // (directional lights: constant directions, so no pixel sits on the lecture lobe's N.L = 0
    // discontinuity by rounding alone).
    let mut hard_lights = tilted_scene(16);
    hard_lights.lights = vec![
        Light::directional(-Vec3::Z, Vec3::ONE),
        Light::directional(Vec3::new(1.0, 0.2, 0.0), Vec3::ONE),
    ];
    let hg = Harness::new(&r, hard_lights).unwrap();
    for model in [Model::Phong, Model::BlinnPhong] {
        for normalized in [false, true] {
            let node = lighting(model, normalized);
            let mut g = Graph::new("lighting-hard");
            let n = uniform(&mut g, "n", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
            let v = uniform(&mut g, "v", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
            let l = g.add("light", node);
            g.connect(n, l, "normal")
                .connect(v, l, "view")
                .set_param(l, "exponent", 0.0f32);
            g.output("color", l.out("color"));
            let mut m = gpu_material(&r, &g, &mut res);
            for (label, nv, vv) in [
                ("N=0", Vec3::ZERO, Vec3::Z),
                ("V=0", Vec3::Z, Vec3::ZERO),
                ("N=V=0", Vec3::ZERO, Vec3::ZERO),
                ("V in the plane", Vec3::Z, Vec3::new(1.0, 0.0, 0.0)),
                ("V below the plane", Vec3::Z, Vec3::new(1.0, 0.0, -1e-3)),
                ("N=1e-30, V=1e30", Vec3::splat(1e-30), Vec3::splat(1e30)),
            ] {
                m.set_param("n.value", &nv.to_array()).unwrap();
                m.set_param("v.value", &vv.to_array()).unwrap();
                let name = format!(
                    "{} normalized={normalized} {label}",
                    shadeloom_core::Node::kind(&node)
                );
                finite(&name, &hg, &m);
                let surface = phong::reference::Surface {
                    exponent: 0.0,
                    ..Default::default()
                };
                case(&name, &hg, &m, HDR, |p| {
                    let lights = [0, 1].map(|i| phong::reference::Light {
                        dir: p.light_dirs[i],
                        color: p.light_colors[i],
                    });
                    let s = phong::reference::shade(model, normalized, nv, vv, &lights, &surface);
                    Some(s.color.extend(1.0))
                });
            }
        }
    }

    // Builtin vectors with the camera in the surface plane: V is perpendicular to the
    // geometric normal everywhere (N.V of the swept normals on both sides of 0).
    let mut grazing = tilted_scene(16);
    grazing.camera_position = grazing.position.origin + grazing.position.dx * 3.0;
    let n0 = grazing.normal.origin;
    grazing.lights = vec![
        Light::directional(-n0, Vec3::ONE),
        Light::directional(n0 + grazing.position.dx.normalize() * 0.5, Vec3::ONE),
    ];
    let hgz = Harness::new(&r, grazing).unwrap();
    for model in [Model::Phong, Model::BlinnPhong] {
        let mut g = Graph::new("lighting-grazing");
        let l = g.add("light", lighting(model, false));
        g.output("color", l.out("color"));
        let m = gpu_material(&r, &g, &mut res);
        let name = format!("{model:?} camera in the surface plane");
        finite(&name, &hgz, &m);
        case(&name, &hgz, &m, HDR, |p| {
            let lights = [0, 1].map(|i| phong::reference::Light {
                dir: p.light_dirs[i],
                color: p.light_colors[i],
            });
            let s = phong::reference::shade(
                model,
                false,
                p.normal,
                p.view_dir,
                &lights,
                &Default::default(),
            );
            Some(s.color.extend(1.0))
        });
    }

    // Zero / huge / denormal normals and views for hemisphere, env-lookup and sh-eval.
    let cube = CubeImage::from_fn(8, env_radiance);
    upload_cube(&r, &mut res, "@gvc_hard_cube", &cube);
    let eq = EquirectImage::from_fn(32, 16, env_radiance);
    upload_equirect(&r, &mut res, "@gvc_hard_eq", &eq);
    let sphere_img = Image::from_fn(16, 16, |uv| {
        rgb(env_radiance(envl::sphere_uv_to_dir(uv))).extend(1.0)
    });
    upload_image(&r, &mut res, "@gvc_hard_sphere", &sphere_img);
    let vectors = [
        ("0", Vec3::ZERO),
        ("1e-30", Vec3::splat(1e-30)),
        ("3e30", Vec3::new(3e30, -2e30, 1e30)),
        ("+Y", Vec3::Y),
        ("-Y", Vec3::NEG_Y),
        ("-Z", Vec3::NEG_Z),
    ];
    let (sky, ground) = (Vec3::new(0.6, 0.7, 0.9), Vec3::new(0.2, 0.17, 0.13));
    let sh_default = {
        let mut c = vec![Vec3::ZERO; 9];
        c[0] = Vec3::splat(2.0 / std::f32::consts::PI.sqrt());
        c
    };
    /// CPU reference of a hard-case material for uniform (normal, view); `None` skips.
    type HardRef<'a> = Box<dyn Fn(Vec3, Vec3) -> Option<Vec3> + 'a>;
    let mut targets: Vec<(String, GpuMaterial, bool, HardRef)> = Vec::new();
    for form in [HemisphereForm::Cosine, HemisphereForm::LegacySin] {
        let mut g = Graph::new("hemi-hard");
        let n = uniform(&mut g, "n", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
        let e = g.add("hemi", HemisphereAmbient::new(form));
        g.connect(n, e, "normal");
        g.output("color", e.out("color"));
        targets.push((
            format!("hemisphere {form:?}"),
            gpu_material(&r, &g, &mut res),
            false,
            Box::new(move |n, _| {
                if n == Vec3::ZERO {
                    // The zero normal: a = 1/2 in both forms.
                    assert_eq!(sky_weight(form, n, Vec3::Y), 0.5);
                }
                Some(HemisphereAmbient::new(form).reference(n, Vec3::Y, sky, ground))
            }),
        ));
    }
    {
        let mut g = Graph::new("sh-hard");
        let n = uniform(&mut g, "n", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
        let e = g.add("sh", ShEval::lecture());
        g.connect(n, e, "normal")
            .set_param(e, "coefficients", coefficients_param(&sh_default));
        g.output("color", e.out("color"));
        let c = sh_default.clone();
        targets.push((
            "sh-eval".into(),
            gpu_material(&r, &g, &mut res),
            false,
            Box::new(move |n, _| Some(ShEval::lecture().reference(&c, n, 1.0).unwrap())),
        ));
    }
    let (cube_ref, eq_ref, sphere_ref) = (&cube, &eq, &sphere_img);
    for (mapping, src, dim) in [
        (Mapping::Cube, "@gvc_hard_cube", TextureDimension::Cube),
        (Mapping::Equirect, "@gvc_hard_eq", TextureDimension::D2),
        (Mapping::Sphere, "@gvc_hard_sphere", TextureDimension::D2),
    ] {
        for direction in [Direction::Normal, Direction::Reflect] {
            let node = EnvLookup::new(mapping, direction);
            let mut g = Graph::new("env-hard");
            let t = texture_node(&mut g, "map", src, dim);
            let n = uniform(&mut g, "n", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
            let e = g.add("env", node);
            g.connect(t, e, "map").connect(n, e, "normal");
            if direction == Direction::Reflect {
                let v = uniform(&mut g, "v", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
                g.connect(v, e, "view");
            }
            g.output("color", e.out("color"));
            let reference: HardRef = Box::new(move |n, v| {
                let d = node.lookup_direction(n, v, Mat3::IDENTITY);
                let src = match mapping {
                    Mapping::Cube => {
                        // (1e-30, 1e-30, 1e-30) looks at a cube corner: seamless filtering.
                        if cube_edge_texels(d, cube_ref.size()) < 1.5 {
                            return None;
                        }
                        EnvSource::Cube(cube_ref)
                    }
                    Mapping::Equirect => {
                        // Poles: the GPU clamps v to the row centres, the CPU does not.
                        if d.y.abs() > 0.99 {
                            return None;
                        }
                        EnvSource::Equirect(eq_ref)
                    }
                    Mapping::Sphere => {
                        // The singular direction maps to the rim point (1, 0.5) on both.
                        let uv = node.texture_uv(d).unwrap();
                        return Some(sphere_ref.sample(uv).xyz());
                    }
                };
                Some(
                    node.reference(src, n, v, Mat3::IDENTITY, Vec3::ONE)
                        .unwrap(),
                )
            });
            targets.push((
                format!("env-lookup {mapping:?} {direction:?}"),
                gpu_material(&r, &g, &mut res),
                direction == Direction::Reflect,
                reference,
            ));
        }
    }
    for (name, m, has_view, reference) in &mut targets {
        for (nl, nv) in vectors {
            m.set_param("n.value", &nv.to_array()).unwrap();
            let views: &[(&str, Vec3)] = if *has_view {
                &vectors
            } else {
                &[("+Z", Vec3::Z)]
            };
            for &(vl, vv) in views {
                if *has_view {
                    m.set_param("v.value", &vv.to_array()).unwrap();
                }
                let label = format!("{name} N={nl} V={vl}");
                finite(&label, &h, m);
                let want = reference(nv, vv);
                if let Some(want) = want {
                    let cmp = measure(&h, m, HDR, |_| Some(want.extend(1.0)));
                    row(&label, &cmp, HDR, 16 * 16);
                }
            }
        }
    }

    // HDR sun without clamp: rings negative behind the sun, stays finite; clamp removes it.
    let sun = ShCoefficients::directional(2, Vec3::X, [34000.0; 3])
        .unwrap()
        .sh9();
    let h_wide = Harness::new(&r, wide_normals(32, Mat3::IDENTITY, 0.05)).unwrap();
    for clamp in [false, true] {
        let m = gpu_material(
            &r,
            &sh_graph(ShEval::irradiance(2).unwrap().with_clamp(clamp), &sun, 1.0),
            &mut res,
        );
        let px = finite(&format!("sh-eval HDR sun clamp={clamp}"), &h_wide, &m);
        let min = px
            .iter()
            .map(|p| p.x.min(p.y).min(p.z))
            .fold(f32::MAX, f32::min);
        let max = px
            .iter()
            .map(|p| p.x.max(p.y).max(p.z))
            .fold(f32::MIN, f32::max);
        println!(
            "gpu_vs_cpu | hard: sh-eval HDR sun clamp={clamp:<5}                    | min {min:.1} max {max:.1}"
        );
        if clamp {
            assert!(min >= 0.0, "{min}");
        } else {
            assert!(min < -0.01 * max, "ringing must show: min {min}, max {max}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The comparisons can fail
// ---------------------------------------------------------------------------------------------

/// Each bound used above rejects a plausible mistake: the DirectX green flip on an OpenGL map,
/// the legacy sky weight in place of the cosine one, Kaneko's division by V.z in place of
/// offset limiting, a one-step-of-the-bound bias on a phong image, and the plain normalized
/// normal field in place of the per-vertex normalized one (what core's vertex stage does).
#[test]
fn wrong_references_exceed_the_bounds() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let img = Image::from_fn(64, 64, |uv| encode(bump_normal(uv), Encoding::Rgb));
    upload_image(&r, &mut res, "@gvc_wrong_normal", &img);
    let h = Harness::new(&r, tilted_scene(32)).unwrap();
    let report = |name: &str, cmp: &Comparison, bound: Bound| {
        println!(
            "gpu_vs_cpu | wrong: {name:<49} | max {:>9.2e} | mean {:>9.2e} | {:<30} | rejected: {}",
            cmp.max_abs,
            cmp.mean_abs,
            bound.text(),
            check_bound(cmp, bound).is_err()
        );
        assert!(check_bound(cmp, bound).is_err(), "{name} passed: {cmp:?}");
    };

    let m = gpu_material(
        &r,
        &perturb_graph(PerturbNormal::new(), 1.0, "@gvc_wrong_normal"),
        &mut res,
    );
    let right = measure(&h, &m, LDR, |p| {
        let n = nref::decode(img.sample(p.uv0).xyz(), Encoding::Rgb, 1.0);
        Some(nref::vertex_frame(n, p.normal, p.tangent).extend(1.0))
    });
    check_bound(&right, LDR).unwrap();
    let wrong = measure(&h, &m, LDR, |p| {
        let n = nref::decode(img.sample(p.uv0).xyz(), Encoding::DirectX, 1.0);
        Some(nref::vertex_frame(n, p.normal, p.tangent).extend(1.0))
    });
    report("perturb-normal decoded as directx", &wrong, LDR);
    let s = h.scene().clone();
    let naive = measure(&h, &m, LDR, |p| {
        let n = nref::decode(img.sample(p.uv0).xyz(), Encoding::Rgb, 1.0);
        let plain = s.normal.at(p.ndc.x, p.ndc.y).normalize();
        Some(nref::vertex_frame(n, plain, p.tangent).extend(1.0))
    });
    report("perturb-normal, naively normalized N", &naive, LDR);

    let hs = Harness::new(&r, wide_normals(32, Mat3::IDENTITY, 0.3)).unwrap();
    let mut g = Graph::new("hemi");
    let n = g.add("hemi", HemisphereAmbient::cosine());
    g.output("color", n.out("color"));
    let m = gpu_material(&r, &g, &mut res);
    let (sky, ground) = (Vec3::new(0.6, 0.7, 0.9), Vec3::new(0.2, 0.17, 0.13));
    let wrong = measure(&hs, &m, LDR, |p| {
        Some(
            HemisphereAmbient::legacy_sin()
                .reference(p.normal, Vec3::Y, sky, ground)
                .extend(1.0),
        )
    });
    report("hemisphere cosine vs legacy reference", &wrong, LDR);

    let hf = Image::from_fn(64, 64, |uv| Vec4::new(height(uv), 0.0, 0.0, 1.0));
    upload_image(&r, &mut res, "@gvc_wrong_height", &hf);
    let mut oblique = HarnessScene::new(32, 32);
    oblique.camera_position = Vec3::new(0.9, -0.6, 1.1);
    let hp = Harness::new(&r, oblique).unwrap();
    let m = gpu_material(
        &r,
        &parallax_graph(
            ParallaxOffset::offset_limiting(),
            "@gvc_wrong_height",
            false,
        ),
        &mut res,
    );
    let wrong = measure(&hp, &m, UV_BOUND, |p| {
        let view = nref::to_tangent_space(p.camera_position - p.position, p.normal, p.tangent);
        let uv = parallax::reference::parallax_uv(
            &ParallaxOffset::kaneko(),
            p.uv0,
            view,
            PARALLAX_SCALE,
            PARALLAX_BIAS,
            &|q| hf.sample(q).x,
        );
        Some(Vec4::new(uv.x, uv.y, 0.0, 1.0))
    });
    report("parallax offset-limiting vs kaneko", &wrong, UV_BOUND);

    let mut g = Graph::new("phong");
    let l = g.add("light", Lighting::phong().lights(2).unwrap());
    g.output("color", l.out("color"));
    let m = gpu_material(&r, &g, &mut res);
    let wrong = measure(&h, &m, LDR, |p| {
        let lights = [0, 1].map(|i| phong::reference::Light {
            dir: p.light_dirs[i],
            color: p.light_colors[i],
        });
        let s = phong::reference::shade(
            Model::Phong,
            false,
            p.normal,
            p.view_dir,
            &lights,
            &Default::default(),
        );
        Some((s.color + Vec3::splat(2.5 / 255.0)).extend(1.0))
    });
    report("phong + 2.5/255 bias", &wrong, LDR);
}
