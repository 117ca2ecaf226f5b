//! perturb-normal: every encoding and frame against the CPU reference, the cotangent frame
//! against the mesh's tangent frame, the hard cases and the wrong references.

use super::*;
use shadeloom_techniques::perturb_normal::reference as nref;
use shadeloom_techniques::perturb_normal::{Encoding, Frame, PerturbNormal};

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

/// Mid-gray maps, a zero tangent and a constant UV: finite, and the geometric normal.
#[test]
fn perturb_normal_hard_cases_render_finite_and_fall_back_to_the_geometric_normal() {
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
}

/// The DirectX green flip on an OpenGL map, and the plain normalized normal field in place of
/// the per-vertex normalized one (what core's vertex stage does), exceed the LDR bound.
#[test]
fn perturb_normal_wrong_references_exceed_the_bound() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let img = Image::from_fn(64, 64, |uv| encode(bump_normal(uv), Encoding::Rgb));
    upload_image(&r, &mut res, "@gvc_wrong_normal", &img);
    let h = Harness::new(&r, tilted_scene(32)).unwrap();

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
    rejected("perturb-normal decoded as directx", &wrong, LDR);
    let s = h.scene().clone();
    let naive = measure(&h, &m, LDR, |p| {
        let n = nref::decode(img.sample(p.uv0).xyz(), Encoding::Rgb, 1.0);
        let plain = s.normal.at(p.ndc.x, p.ndc.y).normalize();
        Some(nref::vertex_frame(n, plain, p.tangent).extend(1.0))
    });
    rejected("perturb-normal, naively normalized N", &naive, LDR);
}
