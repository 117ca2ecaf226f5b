//! GPU tests (lavapipe here). Without an adapter each test returns early, except with `CI=true`,
//! where `test_renderer` fails the test.

use glam::{Vec2, Vec3, Vec4};
use shadeloom_assets::MeshData;
use shadeloom_assets::texture::{self, Texels, TextureData};
use shadeloom_core::reflect::{
    Binding, BindingKind, FRAME_SIZE, Reflection, UniformField, VertexAttribute,
};
use shadeloom_core::{
    AddressMode, Attribute, Builtin, ColorSpace, Graph, Options, ParamType, ParamValue, Registry,
    SceneInfo, Stage, TextureDesc, TextureDimension, ValueType, compile,
};
use shadeloom_wgpu::harness::{Affine, Harness, HarnessScene};
use shadeloom_wgpu::*;

use crate::support;

fn frame_binding() -> Binding {
    Binding {
        group: 0,
        binding: 0,
        kind: BindingKind::UniformBuffer { size: FRAME_SIZE },
        wgsl_type: "Frame".into(),
        name: "frame".into(),
        nodes: vec![],
        stages: vec![Stage::Vertex, Stage::Fragment],
    }
}

/// A reflection for hand-written WGSL following core's interface.
fn reflection(
    attrs: &[Attribute],
    mut bindings: Vec<Binding>,
    uniforms: Vec<UniformField>,
) -> Reflection {
    let uniform_size = bindings
        .iter()
        .find_map(|b| match b.kind {
            BindingKind::UniformBuffer { size } if b.group == 1 => Some(size),
            _ => None,
        })
        .unwrap_or(0);
    bindings.insert(0, frame_binding());
    Reflection {
        vertex_entry: "vs_main".into(),
        fragment_entry: "fs_main".into(),
        bindings,
        uniforms,
        uniform_size,
        vertex_attributes: attrs
            .iter()
            .enumerate()
            .map(|(i, a)| VertexAttribute {
                attribute: *a,
                location: i as u32,
                ty: a.ty(),
            })
            .collect(),
        varyings: vec![],
        ..Reflection::default()
    }
}

fn vec4_uniform(name: &str, offset: u64) -> UniformField {
    let (node, param) = name.split_once('.').unwrap();
    UniformField {
        name: name.into(),
        node: node.into(),
        param: param.into(),
        wgsl_name: param.into(),
        ty: ParamType::Value(ValueType::Vec4),
        offset,
        size: 16,
        default: ParamValue(vec![0.0; 4]),
        domain: shadeloom_core::ParamDomain::Any,
        scene: None,
    }
}

fn uniform_binding(size: u64) -> Binding {
    Binding {
        group: 1,
        binding: 0,
        kind: BindingKind::UniformBuffer { size },
        wgsl_type: "Material".into(),
        name: "material".into(),
        nodes: vec!["probe".into()],
        stages: vec![Stage::Fragment],
    }
}

/// A vertex stage that passes world position only.
const POSITION_VS: &str = "
struct VsOut { @builtin(position) clip: vec4<f32>, @location(0) world: vec3<f32> }
@vertex fn vs_main(@location(0) position: vec3<f32>) -> VsOut {
    var o: VsOut;
    let w = frame.model * vec4<f32>(position, 1.0);
    o.clip = frame.view_proj * w;
    o.world = w.xyz;
    return o;
}
";

fn material(
    renderer: &Renderer,
    name: &str,
    fs: &str,
    refl: &Reflection,
    res: &mut TextureResources,
) -> Result<GpuMaterial, RenderError> {
    let frame_wgsl = shadeloom_core::frame::frame_wgsl();
    let wgsl = format!("{frame_wgsl}\n{POSITION_VS}\n{fs}");
    GpuMaterial::new(renderer, name, &wgsl, refl, res)
}

fn default_resources() -> TextureResources {
    TextureResources::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn constant_color_material_from_core_gives_exact_pixels_and_updates_without_recompiling() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    let registry = Registry::with_std();
    let mut g = Graph::new("tint");
    let tint = g.add_arc(
        "tint",
        registry
            .create("uniform", &Options::new().with("type", "vec4"))
            .unwrap(),
    );
    g.set_param(tint, "value", [0.25, 0.5, 0.75, 1.0]);
    g.output("color", tint);
    let mesh_data = MeshData::plane(2.0);
    let compiled = compile(
        &g,
        &SceneInfo {
            attributes: mesh_data.attributes(),
        },
    )
    .unwrap();
    let mut mat =
        GpuMaterial::from_compiled(&renderer, &compiled, &mut default_resources()).unwrap();
    let mesh = renderer.upload_mesh(&mesh_data).unwrap();
    let frame = FrameUniform::new(&Scene::default(), 1.0).unwrap();
    let float = renderer
        .create_target(33, 33, TargetFormat::Rgba32Float)
        .unwrap();
    let srgb = renderer
        .create_target(33, 33, TargetFormat::Rgba8UnormSrgb)
        .unwrap();
    let clear = [0.1, 0.2, 0.3, 1.0];
    for t in [&float, &srgb] {
        renderer.render(&mat, &mesh, &frame, t, clear).unwrap();
    }
    let Readback::Float(f) = renderer.read_target(&float).unwrap() else {
        panic!("float readback")
    };
    assert_eq!(f.get_pixel(16, 16).0, [0.25, 0.5, 0.75, 1.0]);
    assert_eq!(
        f.get_pixel(0, 0).0,
        [0.1, 0.2, 0.3, 1.0],
        "outside the plane: clear color"
    );
    let Readback::Srgb8(s) = renderer.read_target(&srgb).unwrap() else {
        panic!("8-bit readback")
    };
    // The hardware's sRGB encoding may round either way (0.5 encodes to 187.52): 1 LSB.
    let want = [0.25f32, 0.5, 0.75].map(texture::linear_to_srgb8);
    let got = s.get_pixel(16, 16).0;
    for i in 0..3 {
        assert!(
            got[i].abs_diff(want[i]) <= 1,
            "sRGB pixel {got:?} vs {want:?}"
        );
    }
    assert_eq!(got[3], 255);
    let clear_want = [0.1f32, 0.2, 0.3].map(texture::linear_to_srgb8);
    let clear_got = s.get_pixel(0, 0).0;
    for i in 0..3 {
        assert!(
            clear_got[i].abs_diff(clear_want[i]) <= 1,
            "clear {clear_got:?} vs {clear_want:?}"
        );
    }

    mat.set_param("tint.value", &[1.0, 0.0, 0.125, 0.5])
        .unwrap();
    renderer.render(&mat, &mesh, &frame, &float, clear).unwrap();
    let Readback::Float(f) = renderer.read_target(&float).unwrap() else {
        panic!()
    };
    assert_eq!(f.get_pixel(16, 16).0, [1.0, 0.0, 0.125, 0.5]);

    assert!(matches!(
        mat.set_param("tint.nope", &[1.0]),
        Err(RenderError::Param { .. })
    ));
    assert!(matches!(
        mat.set_param("tint.value", &[1.0]),
        Err(RenderError::Param { .. })
    ));
}

#[test]
fn readback_removes_row_padding_at_odd_widths() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    let fs = "@fragment fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
        let x = floor(p.x);
        let y = floor(p.y);
        return vec4<f32>(x, y, x + 256.0 * y, select(0.0, 1.0, (u32(x) + u32(y)) % 2u == 0u));
    }";
    let refl = reflection(&[Attribute::Position], vec![], vec![]);
    let mat = material(&renderer, "coords", fs, &refl, &mut default_resources()).unwrap();
    for (w, h) in [(1, 1), (3, 2), (17, 5), (63, 3), (65, 4), (257, 2)] {
        for format in [
            TargetFormat::Rgba32Float,
            TargetFormat::Rgba16Float,
            TargetFormat::Rgba8UnormSrgb,
        ] {
            let mut scene = HarnessScene::new(w, h);
            scene.format = format;
            let harness = Harness::new(&renderer, scene).unwrap();
            let rb = harness.render_readback(&mat).unwrap();
            assert_eq!((rb.width(), rb.height()), (w, h));
            match rb {
                Readback::Float(img) => {
                    for y in 0..h {
                        for x in 0..w {
                            let p = img.get_pixel(x, y).0;
                            // At most 1280 here: exact in half floats too.
                            let z = (x + 256 * y) as f32;
                            assert_eq!(
                                p[..3],
                                [x as f32, y as f32, z],
                                "{format:?} {w}x{h} at ({x}, {y})"
                            );
                        }
                    }
                }
                Readback::Srgb8(img) => {
                    for y in 0..h {
                        for x in 0..w {
                            let a = if (x + y) % 2 == 0 { 255 } else { 0 };
                            assert_eq!(img.get_pixel(x, y).0[3], a, "{w}x{h} at ({x}, {y})");
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn textures_round_trip_through_the_gpu_and_through_dds_and_ktx2_files() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    // Odd 2D size with a full mip chain, sRGB bytes.
    let bytes: Vec<u8> = (0..5 * 3 * 4).map(|i| (i * 37 % 256) as u8).collect();
    let tex = TextureData::from_rgba8(5, 3, bytes, true)
        .unwrap()
        .with_mips();
    assert_eq!(tex.mip_levels, 3);
    let gpu = renderer.upload_texture(&tex, "rt2d").unwrap();
    assert_eq!(gpu.format, wgpu::TextureFormat::Rgba8UnormSrgb);
    for level in 0..tex.mip_levels {
        let back = renderer.read_texture(&gpu, 0, level).unwrap();
        let Texels::Unorm8(v) = &tex.texels else {
            unreachable!()
        };
        let want: Vec<f32> = v[tex.level_range(0, level)]
            .iter()
            .map(|b| f32::from(*b) / 255.0)
            .collect();
        assert_eq!(back.concat(), want, "level {level}");
    }
    // Float cube with distinct values per face, texel and level.
    let n = 4u32;
    let mut vals = Vec::new();
    for face in 0..6 {
        for level in 0..3u32 {
            let s = n >> level;
            for i in 0..s * s {
                vals.extend([face as f32, level as f32, i as f32 * 0.5, -1.5e3]);
            }
        }
    }
    let cube = TextureData::new(n, n, 6, 3, false, Texels::Float(vals)).unwrap();
    let dir = std::env::temp_dir().join(format!("shadeloom-wgpu-rt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for ext in ["dds", "ktx2"] {
        let path = dir.join(format!("cube.{ext}"));
        match ext {
            "dds" => texture::save_dds(&path, &cube).unwrap(),
            _ => texture::save_ktx2(&path, &cube).unwrap(),
        }
        let loaded = texture::load_file(&path, TextureDimension::Cube, ColorSpace::Linear).unwrap();
        assert_eq!(loaded, cube, "{ext} file round trip");
        let gpu = renderer.upload_texture(&loaded, ext).unwrap();
        for face in 0..6 {
            for level in 0..3 {
                let back = renderer.read_texture(&gpu, face, level).unwrap().concat();
                let Texels::Float(v) = &cube.texels else {
                    unreachable!()
                };
                let want = &v[cube.level_range(face, level)];
                if gpu.format == wgpu::TextureFormat::Rgba32Float {
                    assert_eq!(&back[..], want, "{ext} face {face} level {level}");
                } else {
                    for (a, b) in back.iter().zip(want) {
                        assert!((a - b).abs() <= b.abs() * 1e-3, "{ext}: {a} vs {b}");
                    }
                }
            }
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Face, s, t by the SPEC table (written out independently of the library).
fn spec_face(r: Vec3) -> (u32, f32, f32) {
    let a = r.abs();
    let (face, sc, tc, ma) = if a.x >= a.y && a.x >= a.z {
        if r.x > 0.0 {
            (0, -r.z, -r.y, r.x)
        } else {
            (1, r.z, -r.y, r.x)
        }
    } else if a.y >= a.z {
        if r.y > 0.0 {
            (2, r.x, r.z, r.y)
        } else {
            (3, r.x, -r.z, r.y)
        }
    } else if r.z > 0.0 {
        (4, r.x, -r.y, r.z)
    } else {
        (5, -r.x, -r.y, r.z)
    };
    (
        face,
        (sc / ma.abs() + 1.0) / 2.0,
        (tc / ma.abs() + 1.0) / 2.0,
    )
}

#[test]
fn cube_map_face_selection_on_the_gpu_follows_the_spec_table() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    // Texel (i, j) of face f holds (s, t, (f + 1) / 8) at its centre: bilinear filtering of
    // this affine field returns the sampled (s, t) exactly away from the face edges.
    let n = 16u32;
    let mut vals = Vec::new();
    for f in 0..6 {
        for j in 0..n {
            for i in 0..n {
                vals.extend([
                    (i as f32 + 0.5) / n as f32,
                    (j as f32 + 0.5) / n as f32,
                    (f + 1) as f32 / 8.0,
                    1.0,
                ]);
            }
        }
    }
    let cube = TextureData::new(n, n, 6, 1, false, Texels::Float(vals)).unwrap();
    let mut res = default_resources();
    res.insert("@faces", renderer.upload_texture(&cube, "faces").unwrap());
    let desc = TextureDesc {
        dimension: TextureDimension::Cube,
        color_space: ColorSpace::Linear,
        source: "@faces".into(),
        address: AddressMode::Clamp,
    };
    let refl = reflection(
        &[Attribute::Position],
        vec![
            uniform_binding(16),
            Binding {
                group: 1,
                binding: 1,
                kind: BindingKind::Texture {
                    texture: desc,
                    sampler_binding: 2,
                },
                wgsl_type: "texture_cube<f32>".into(),
                name: "faces".into(),
                nodes: vec!["probe".into()],
                stages: vec![Stage::Fragment],
            },
            Binding {
                group: 1,
                binding: 2,
                kind: BindingKind::Sampler { texture_binding: 1 },
                wgsl_type: "sampler".into(),
                name: "faces_sampler".into(),
                nodes: vec!["probe".into()],
                stages: vec![Stage::Fragment],
            },
        ],
        vec![vec4_uniform("probe.dir", 0)],
    );
    let fs = "struct Material { dir: vec4<f32> }
        @group(1) @binding(0) var<uniform> material: Material;
        @group(1) @binding(1) var faces: texture_cube<f32>;
        @group(1) @binding(2) var faces_sampler: sampler;
        @fragment fn fs_main() -> @location(0) vec4<f32> {
            return textureSampleLevel(faces, faces_sampler, material.dir.xyz, 0.0);
        }";
    let mut mat = material(&renderer, "cube probe", fs, &refl, &mut res).unwrap();
    let harness = Harness::new(&renderer, HarnessScene::new(2, 2)).unwrap();
    let dirs = [
        Vec3::new(-0.78, 0.3, -0.5),
        Vec3::new(0.9, 0.2, -0.3),
        Vec3::new(-0.9, -0.4, 0.35),
        Vec3::new(0.3, 0.8, -0.45),
        Vec3::new(-0.2, -0.7, 0.6),
        Vec3::new(0.35, -0.25, 0.8),
        Vec3::new(-0.5, 0.4, -0.9),
    ];
    for r in dirs {
        mat.set_param("probe.dir", &[r.x, r.y, r.z, 0.0]).unwrap();
        let img = harness.render(&mat).unwrap();
        let p = img.get_pixel(0, 0).0;
        let (face, s, t) = spec_face(r);
        let gpu_face = (p[2] * 8.0).round() as u32 - 1;
        assert_eq!(gpu_face, face, "face for {r}");
        assert!(
            (p[0] - s).abs() < 2e-3 && (p[1] - t).abs() < 2e-3,
            "{r}: GPU (s, t) = ({}, {}), table ({s}, {t})",
            p[0],
            p[1]
        );
    }
    let (face, s, t) = spec_face(Vec3::new(-0.78, 0.3, -0.5));
    assert_eq!(face, 1, "-X");
    assert!((s - 0.18).abs() < 0.005 && (t - 0.31).abs() < 0.005);
}

#[test]
fn float_targets_detect_non_finite_pixels_and_hard_cases_stay_finite() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    let refl = reflection(
        &[Attribute::Position],
        vec![uniform_binding(16)],
        vec![vec4_uniform("probe.v", 0)],
    );
    let head = "struct Material { v: vec4<f32> }
        @group(1) @binding(0) var<uniform> material: Material;";
    // Unguarded: normalize of a zero vector and 0 / 0 from a run-time zero.
    let bad = format!(
        "{head}
        @fragment fn fs_main() -> @location(0) vec4<f32> {{
            let n = normalize(material.v.xyz);
            return vec4<f32>(n, material.v.w / material.v.w);
        }}"
    );
    // Guarded as techniques must be (SPEC: a zero decoded normal falls back to +Z).
    let good = format!(
        "{head}
        @fragment fn fs_main() -> @location(0) vec4<f32> {{
            let l = length(material.v.xyz);
            let n = select(vec3<f32>(0.0, 0.0, 1.0), material.v.xyz / l, l > 1e-8);
            return vec4<f32>(n, 1.0);
        }}"
    );
    let mut scene = HarnessScene::new(8, 8);
    scene.format = TargetFormat::Rgba16Float;
    let harness = Harness::new(&renderer, scene).unwrap();
    let mut bad = material(&renderer, "bad", &bad, &refl, &mut default_resources()).unwrap();
    let mut good = material(&renderer, "good", &good, &refl, &mut default_resources()).unwrap();
    bad.set_param("probe.v", &[0.0; 4]).unwrap();
    good.set_param("probe.v", &[0.0; 4]).unwrap();
    assert_eq!(
        harness.render_readback(&bad).unwrap().non_finite_count(),
        64
    );
    let rb = harness.render_readback(&good).unwrap();
    assert_eq!(rb.non_finite_count(), 0);
    assert_eq!(rb.to_linear_f32().get_pixel(3, 3).0, [0.0, 0.0, 1.0, 1.0]);
}

#[test]
fn harness_inputs_match_what_core_materials_see_per_pixel() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    let registry = Registry::with_std();
    let build = |a: Builtin, b: Builtin| {
        let mut g = Graph::new("probe");
        let sa = g.add_arc(
            "sa",
            registry
                .create("split", &Options::new().with("type", "vec3"))
                .unwrap(),
        );
        g.connect(a, sa, "in");
        let w_src: shadeloom_core::graph::Source = match b.ty() {
            ValueType::Vec2 => {
                let sb = g.add_arc(
                    "sb",
                    registry
                        .create("split", &Options::new().with("type", "vec2"))
                        .unwrap(),
                );
                g.connect(b, sb, "in");
                sb.out("y")
            }
            _ => {
                let sb = g.add_arc(
                    "sb",
                    registry
                        .create("split", &Options::new().with("type", "vec3"))
                        .unwrap(),
                );
                g.connect(b, sb, "in");
                sb.out("x")
            }
        };
        let c = g.add_arc(
            "c",
            registry
                .create("combine", &Options::new().with("type", "vec4"))
                .unwrap(),
        );
        g.connect(sa.out("x"), c, "x")
            .connect(sa.out("y"), c, "y")
            .connect(sa.out("z"), c, "z")
            .connect(w_src, c, "w");
        g.output("color", c);
        compile(&g, &SceneInfo::default()).unwrap()
    };
    let mut scene = HarnessScene::new(48, 32);
    // A tilted, off-centre quad; normals sweeping unevenly (corner lengths differ, so the
    // per-triangle interpolation matters); a camera close to the surface; a point light.
    scene.position = Affine {
        origin: Vec3::new(0.2, -0.1, 0.3),
        dx: Vec3::new(1.0, 0.0, 0.3),
        dy: Vec3::new(0.0, 0.8, -0.2),
    };
    scene.normal = Affine {
        origin: Vec3::new(0.1, 0.0, 1.0),
        dx: Vec3::new(2.0, 0.0, 0.0),
        dy: Vec3::new(0.0, 0.5, 0.4),
    };
    scene.uv0 = Affine {
        origin: Vec2::new(0.3, 0.6),
        dx: Vec2::new(0.7, 0.1),
        dy: Vec2::new(0.0, -0.4),
    };
    scene.camera_position = Vec3::new(0.4, 0.3, 0.9);
    scene.lights = vec![Light::point(
        Vec3::new(-0.5, 1.0, 0.8),
        Vec3::new(1.0, 0.5, 0.25),
    )];
    let harness = Harness::new(&renderer, scene).unwrap();
    let mut res = default_resources();
    type Reference = fn(&harness::PixelInputs) -> Vec4;
    let cases: [(Builtin, Builtin, Reference); 3] = [
        (Builtin::ViewDir, Builtin::UV0, |p| {
            p.view_dir.extend(p.uv0.y)
        }),
        (Builtin::NORMAL, Builtin::LightColor(0), |p| {
            p.normal.extend(p.light_colors[0].x)
        }),
        (Builtin::LightDir(0), Builtin::POSITION, |p| {
            p.light_dirs[0].extend(p.position.x)
        }),
    ];
    for (a, b, reference) in cases {
        let mat = GpuMaterial::from_compiled(&renderer, &build(a, b), &mut res).unwrap();
        let img = harness.render(&mat).unwrap();
        let cmp = harness.compare(&img, |p| Some(reference(p)));
        cmp.check(2e-5, 2e-6)
            .unwrap_or_else(|e| panic!("{a:?}/{b:?}: {e}"));
        assert_eq!(cmp.compared, 48 * 32);
    }
    // The comparison is not vacuous: the plainly normalized field (ignoring per-vertex
    // normalization) is measurably off for these uneven normals.
    let mat = GpuMaterial::from_compiled(
        &renderer,
        &build(Builtin::NORMAL, Builtin::LightColor(0)),
        &mut res,
    )
    .unwrap();
    let img = harness.render(&mat).unwrap();
    let s = harness.scene().clone();
    let naive = harness.compare(&img, |p| {
        let n = s.normal.at(p.ndc.x, p.ndc.y).normalize();
        Some(n.extend(1.0))
    });
    assert!(naive.check(2e-5, 2e-6).is_err(), "{naive:?}");
}

/// Generated materials normalize the vertex normal without a zero guard; the back end keeps
/// that safe: zero and NaN mesh normals are replaced on upload, and singular, tiny and huge
/// models get a full-rank normal matrix of order 1.
#[test]
fn degenerate_normals_and_models_render_finite() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    let mut data = MeshData::builtin("sphere").unwrap();
    let normals = data.normals.as_mut().unwrap();
    for (i, n) in normals.iter_mut().enumerate() {
        match i % 3 {
            0 => *n = [0.0; 3],
            1 => *n = [f32::NAN, 0.0, 1.0],
            _ => {}
        }
    }
    let mesh = renderer.upload_mesh(&data).unwrap();
    let mut g = Graph::new("normal as color");
    g.output("color", Builtin::NORMAL);
    let compiled = compile(
        &g,
        &SceneInfo {
            attributes: data.attributes(),
        },
    )
    .unwrap();
    // The vertex stage normalizes normal_matrix * normal once, without a zero guard.
    assert_eq!(
        shadeloom_core::inspect::vertex(&compiled).math("Normalize"),
        1
    );
    let mat = GpuMaterial::from_compiled(&renderer, &compiled, &mut default_resources()).unwrap();
    let target = renderer
        .create_target(48, 48, TargetFormat::Rgba32Float)
        .unwrap();
    for model in [
        glam::Mat4::IDENTITY,
        // Flattened along the poles' normals (seen from above, below).
        glam::Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0)),
        glam::Mat4::from_scale(Vec3::splat(1e-19)),
        glam::Mat4::from_scale(Vec3::new(1e19, 1e19, 1e18)),
    ] {
        let scene = Scene {
            model,
            camera: Camera::look_at(Vec3::new(0.0, 3.0, 1.5), Vec3::ZERO),
            ..Scene::default()
        };
        let frame = FrameUniform::new(&scene, 1.0).unwrap();
        renderer
            .render(&mat, &mesh, &frame, &target, [0.0; 4])
            .unwrap();
        let rb = renderer.read_target(&target).unwrap();
        assert_eq!(rb.non_finite_count(), 0, "{model}");
    }
}

#[test]
fn built_in_meshes_render_with_sane_normals() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    let fs_attrs = [
        Attribute::Position,
        Attribute::Normal,
        Attribute::Tangent,
        Attribute::Uv0,
    ];
    let refl = reflection(&fs_attrs, vec![], vec![]);
    let frame_wgsl = shadeloom_core::frame::frame_wgsl();
    let wgsl = format!("{frame_wgsl}
        struct VsOut {{ @builtin(position) clip: vec4<f32>, @location(0) n: vec3<f32>, @location(1) t: vec4<f32> }}
        @vertex fn vs_main(@location(0) p: vec3<f32>, @location(1) n: vec3<f32>, @location(2) t: vec4<f32>, @location(3) uv: vec2<f32>) -> VsOut {{
            var o: VsOut;
            o.clip = frame.view_proj * frame.model * vec4<f32>(p, 1.0);
            o.n = (frame.normal_matrix * vec4<f32>(n, 0.0)).xyz;
            o.t = t;
            return o;
        }}
        @fragment fn fs_main(i: VsOut) -> @location(0) vec4<f32> {{
            return vec4<f32>(normalize(i.n), abs(dot(normalize(i.n), normalize(i.t.xyz))));
        }}");
    let mat =
        GpuMaterial::new(&renderer, "normals", &wgsl, &refl, &mut default_resources()).unwrap();
    let target = renderer
        .create_target(64, 64, TargetFormat::Rgba16Float)
        .unwrap();
    let frame = FrameUniform::new(&Scene::default(), 1.0).unwrap();
    for name in ["plane", "sphere", "cube", "torus"] {
        let mesh = renderer
            .upload_mesh(&MeshData::builtin(name).unwrap())
            .unwrap();
        renderer
            .render(&mat, &mesh, &frame, &target, [0.0; 4])
            .unwrap();
        let rb = renderer.read_target(&target).unwrap();
        assert_eq!(rb.non_finite_count(), 0, "{name}");
        let img = rb.to_linear_f32();
        let covered = img
            .pixels()
            .filter(|p| p.0[0] != 0.0 || p.0[1] != 0.0 || p.0[2] != 0.0)
            .count();
        assert!(covered > 64 * 64 / 10, "{name}: {covered} pixels covered");
        // Visible surfaces face the camera (+Z side) and tangents are perpendicular to normals.
        for p in img.pixels().filter(|p| p.0[2] != 0.0 || p.0[0] != 0.0) {
            assert!(p.0[3] < 0.05, "{name}: N.T = {}", p.0[3]);
        }
        let c = img.get_pixel(32, 32).0;
        if name != "torus" {
            assert!(
                c[2] > 0.9,
                "{name}: centre normal {c:?} should face the camera"
            );
        }
    }
}

#[test]
fn bad_inputs_are_typed_errors_naming_what_failed() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    // A material reading tangents on a positions-only mesh.
    let refl = reflection(&[Attribute::Position, Attribute::Tangent], vec![], vec![]);
    let frame_wgsl = shadeloom_core::frame::frame_wgsl();
    let wgsl = format!("{frame_wgsl}
        @vertex fn vs_main(@location(0) p: vec3<f32>, @location(1) t: vec4<f32>) -> @builtin(position) vec4<f32> {{
            return frame.view_proj * vec4<f32>(p + t.xyz * 0.0, 1.0);
        }}
        @fragment fn fs_main() -> @location(0) vec4<f32> {{ return vec4<f32>(1.0); }}");
    let mat = GpuMaterial::new(
        &renderer,
        "needs-tangents",
        &wgsl,
        &refl,
        &mut default_resources(),
    )
    .unwrap();
    let mut bare = MeshData::plane(2.0);
    bare.name = "bare".into();
    bare.tangents = None;
    let mesh = renderer.upload_mesh(&bare).unwrap();
    let target = renderer
        .create_target(8, 8, TargetFormat::Rgba8UnormSrgb)
        .unwrap();
    let frame = FrameUniform::new(&Scene::default(), 1.0).unwrap();
    let err = renderer
        .render(&mat, &mesh, &frame, &target, [0.0; 4])
        .unwrap_err();
    assert!(
        matches!(
            err,
            RenderError::MissingAttribute {
                attribute: Attribute::Tangent,
                ..
            }
        ),
        "{err}"
    );
    assert!(
        err.to_string().contains("bare") && err.to_string().contains("needs-tangents"),
        "{err}"
    );

    // A missing texture file: the error names the binding and the file.
    let tex_binding = |source: &str| {
        vec![
            Binding {
                group: 1,
                binding: 0,
                kind: BindingKind::Texture {
                    texture: TextureDesc {
                        dimension: TextureDimension::D2,
                        color_space: ColorSpace::Srgb,
                        source: source.into(),
                        address: AddressMode::Repeat,
                    },
                    sampler_binding: 1,
                },
                wgsl_type: "texture_2d<f32>".into(),
                name: "albedo_tex".into(),
                nodes: vec!["albedo".into()],
                stages: vec![Stage::Fragment],
            },
            Binding {
                group: 1,
                binding: 1,
                kind: BindingKind::Sampler { texture_binding: 0 },
                wgsl_type: "sampler".into(),
                name: "albedo_smp".into(),
                nodes: vec!["albedo".into()],
                stages: vec![Stage::Fragment],
            },
        ]
    };
    let fs = "@group(1) @binding(0) var albedo_tex: texture_2d<f32>;
        @group(1) @binding(1) var albedo_smp: sampler;
        @fragment fn fs_main(i: VsOut) -> @location(0) vec4<f32> {
            return textureSample(albedo_tex, albedo_smp, i.world.xy);
        }";
    for (source, needle) in [
        ("textures/does-not-exist.png", "does-not-exist.png"),
        ("@no-such-role", "@checker"),
        ("@environment", "environment"),
    ] {
        let refl = reflection(&[Attribute::Position], tex_binding(source), vec![]);
        let err = material(&renderer, "textured", fs, &refl, &mut default_resources()).unwrap_err();
        let text = err.to_string();
        assert!(matches!(err, RenderError::Texture { .. }), "{text}");
        // Named by the texture node's id (what the RON file says), the binding beside it.
        assert!(
            text.contains("node `albedo`") && text.contains("albedo_tex") && text.contains(needle),
            "{text}"
        );
    }
    // A corrupt image file.
    let dir = std::env::temp_dir().join(format!("shadeloom-wgpu-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("broken.png"), b"\x89PNG\r\n\x1a\nnot really").unwrap();
    let refl = reflection(&[Attribute::Position], tex_binding("broken.png"), vec![]);
    let err = material(
        &renderer,
        "textured",
        fs,
        &refl,
        &mut TextureResources::new(&dir),
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("broken.png") && err.to_string().contains("albedo_tex"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
    // A pattern works in the same slot.
    let refl = reflection(&[Attribute::Position], tex_binding("@checker"), vec![]);
    material(&renderer, "textured", fs, &refl, &mut default_resources()).unwrap();

    // WGSL that does not compile is an error, not a panic.
    let refl = reflection(&[Attribute::Position], vec![], vec![]);
    let err = GpuMaterial::new(
        &renderer,
        "broken",
        "fn vs_main( {",
        &refl,
        &mut default_resources(),
    )
    .unwrap_err();
    assert!(matches!(err, RenderError::Gpu { .. }), "{err}");
    // The renderer stays usable afterwards.
    let ok = material(
        &renderer,
        "fine",
        "@fragment fn fs_main() -> @location(0) vec4<f32> { return vec4<f32>(1.0); }",
        &refl,
        &mut default_resources(),
    )
    .unwrap();
    let harness = Harness::new(&renderer, HarnessScene::new(4, 4)).unwrap();
    assert_eq!(harness.render(&ok).unwrap().get_pixel(1, 1).0, [1.0; 4]);

    assert!(matches!(
        renderer.create_target(0, 4, TargetFormat::Rgba8UnormSrgb),
        Err(RenderError::TargetSize { .. })
    ));
    let many = Scene {
        lights: vec![Light::directional(Vec3::Y, Vec3::ONE); 5],
        ..Scene::default()
    };
    assert!(matches!(
        FrameUniform::new(&many, 1.0),
        Err(RenderError::TooManyLights(5))
    ));
}

#[test]
fn environment_roles_bind_baked_maps() {
    use shadeloom_assets::env::EquirectImage;
    use shadeloom_techniques::precompute::prefilter::PrefilterOptions;
    let Some(renderer) = test_renderer() else {
        return;
    };
    // Uniform sky over uniform ground: E(+Y) = pi * sky, E(-Y) = pi * ground, E(+X) = pi / 2 *
    // (sky + ground); the mirror cube returns the radiance itself.
    let (sky, ground) = ([0.8f32, 0.9, 1.0], [0.3f32, 0.2, 0.1]);
    let eq = EquirectImage::from_fn(128, 64, |d| if d.y > 0.0 { sky } else { ground });
    let opts = EnvironmentOptions {
        cube_size: 32,
        irradiance_size: 8,
        irradiance_source_width: 128,
        specular: PrefilterOptions {
            base_size: 16,
            levels: 4,
            samples: 64,
            error_probes: 0,
            progress: false,
        },
        equirect: true,
        ..EnvironmentOptions::default()
    };
    let maps = EnvironmentMaps::from_equirect(&eq, &opts).unwrap();
    assert_eq!((maps.specular.mip_levels, maps.specular.width), (4, 16));
    assert_eq!(maps.specular_roughness.len(), 4);
    let env = Environment::upload(&renderer, &maps).unwrap();
    let mut res = default_resources().with_environment(env);
    let cube_binding = |binding: u32, source: &str, name: &str| {
        [
            Binding {
                group: 1,
                binding,
                kind: BindingKind::Texture {
                    texture: TextureDesc {
                        dimension: TextureDimension::Cube,
                        color_space: ColorSpace::Linear,
                        source: source.into(),
                        address: AddressMode::Clamp,
                    },
                    sampler_binding: binding + 1,
                },
                wgsl_type: "texture_cube<f32>".into(),
                name: name.into(),
                nodes: vec!["env".into()],
                stages: vec![Stage::Fragment],
            },
            Binding {
                group: 1,
                binding: binding + 1,
                kind: BindingKind::Sampler {
                    texture_binding: binding,
                },
                wgsl_type: "sampler".into(),
                name: format!("{name}_s"),
                nodes: vec!["env".into()],
                stages: vec![Stage::Fragment],
            },
        ]
    };
    let mut bindings = vec![uniform_binding(32)];
    bindings.extend(cube_binding(1, "@environment", "env_cube"));
    bindings.extend(cube_binding(3, "@irradiance", "irr"));
    bindings.extend(cube_binding(5, "@specular", "spec"));
    let refl = reflection(
        &[Attribute::Position],
        bindings,
        vec![
            vec4_uniform("probe.dir", 0),
            vec4_uniform("probe.which", 16),
        ],
    );
    let fs = "struct Material { dir: vec4<f32>, which: vec4<f32> }
        @group(1) @binding(0) var<uniform> material: Material;
        @group(1) @binding(1) var env_cube: texture_cube<f32>;
        @group(1) @binding(2) var env_cube_s: sampler;
        @group(1) @binding(3) var irr: texture_cube<f32>;
        @group(1) @binding(4) var irr_s: sampler;
        @group(1) @binding(5) var spec: texture_cube<f32>;
        @group(1) @binding(6) var spec_s: sampler;
        @fragment fn fs_main() -> @location(0) vec4<f32> {
            let d = material.dir.xyz;
            let e = textureSampleLevel(env_cube, env_cube_s, d, 0.0);
            let i = textureSampleLevel(irr, irr_s, d, 0.0);
            let s = textureSampleLevel(spec, spec_s, d, material.which.y);
            return select(select(e, i, material.which.x == 1.0), s, material.which.x == 2.0);
        }";
    let mut mat = material(&renderer, "env probe", fs, &refl, &mut res).unwrap();
    let harness = Harness::new(&renderer, HarnessScene::new(2, 2)).unwrap();
    let mut probe = |dir: Vec3, which: f32, lod: f32| {
        mat.set_param("probe.dir", &[dir.x, dir.y, dir.z, 0.0])
            .unwrap();
        mat.set_param("probe.which", &[which, lod, 0.0, 0.0])
            .unwrap();
        let p = harness.render(&mat).unwrap().get_pixel(0, 0).0;
        Vec3::new(p[0], p[1], p[2])
    };
    let close = |got: Vec3, want: Vec3, tol: f32| {
        (got - want).abs().max_element() <= tol * want.max_element()
    };
    let (sky, ground) = (Vec3::from(sky), Vec3::from(ground));
    assert!(close(probe(Vec3::Y, 0.0, 0.0), sky, 1e-4));
    assert!(close(
        probe(Vec3::new(0.2, -1.0, 0.3), 0.0, 0.0),
        ground,
        1e-4
    ));
    let pi = std::f32::consts::PI;
    for (dir, want) in [
        (Vec3::Y, sky * pi),
        (-Vec3::Y, ground * pi),
        (Vec3::X, (sky + ground) * pi / 2.0),
    ] {
        let got = probe(dir, 1.0, 0.0);
        assert!(
            close(got, want, 0.03),
            "irradiance at {dir}: {got} vs {want}"
        );
    }
    // Rougher specular levels blend sky and ground at the horizon; the mirror level does not.
    let horizon_up = Vec3::new(1.0, 0.1, 0.0);
    assert!(close(probe(horizon_up, 2.0, 0.0), sky, 0.02));
    let rough = probe(horizon_up, 2.0, 3.0);
    assert!(
        rough.x < sky.x - 0.05 && rough.x > ground.x + 0.05,
        "{rough}"
    );
}

#[test]
#[ignore = "run in a child process by `ci_true_without_an_adapter_fails`"]
fn child_asks_for_a_test_renderer() {
    let _ = test_renderer();
}

#[test]
fn ci_true_without_an_adapter_fails() {
    // A backend this platform does not have leaves no adapter; run in child processes because
    // the environment is process-wide.
    let missing = if cfg!(windows) { "metal" } else { "dx12" };
    // The harness names a test by its module path without the crate's name.
    let child = match module_path!().split_once("::") {
        Some((_, module)) => format!("{module}::child_asks_for_a_test_renderer"),
        None => "child_asks_for_a_test_renderer".to_string(),
    };
    let run = |ci: bool| {
        let mut cmd = std::process::Command::new(std::env::current_exe().unwrap());
        cmd.args(["--ignored", "--exact", &child, "--test-threads=1"])
            .env("WGPU_BACKEND", missing)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null());
        if ci {
            cmd.env("CI", "true");
        } else {
            cmd.env_remove("CI");
        }
        cmd.status().unwrap().success()
    };
    assert!(!run(true), "CI=true without an adapter must fail");
    assert!(run(false), "without CI a missing adapter skips");
}

/// The hand-written shaders of `benches/frame_time.rs` compute the same image as the generated
/// example materials they are timed against (bound through the generated reflection, on the
/// displaced sphere; `ao_ambient` with a synthetic per-vertex occlusion), so the benchmark
/// compares like with like.
#[test]
fn handwritten_bench_shaders_render_like_the_generated_materials() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    // Both sides sample the same environment, so small bakes suffice.
    let env = support::small_courtyard(&renderer);
    let mut res = TextureResources::new(root.join("examples/materials"));
    res.set_environment(env);
    let sphere = MeshData::displaced_sphere(64);
    let mut ao_sphere = sphere.clone();
    let normals = sphere.normals.as_ref().unwrap();
    ao_sphere.occlusion = Some(normals.iter().map(|n| 0.5 + 0.5 * n[1]).collect());
    let (mesh, ao_mesh) = (
        renderer.upload_mesh(&sphere).unwrap(),
        renderer.upload_mesh(&ao_sphere).unwrap(),
    );
    let target = renderer
        .create_target(96, 96, TargetFormat::Rgba8UnormSrgb)
        .unwrap();
    let frame = FrameUniform::new(&Scene::default(), 1.0).unwrap();
    let registry = shadeloom_techniques::registry();
    macro_rules! hand {
        ($name:literal) => {
            (
                $name,
                include_str!(concat!("../benches/handwritten/", $name, ".wgsl")),
            )
        };
    }
    let cases = [
        hand!("brick_wall"),
        hand!("brick_wall_bump_only"),
        hand!("hemisphere"),
        hand!("hemisphere_legacy"),
        hand!("mirror_cube"),
        hand!("mirror_equirect"),
        hand!("ibl"),
        hand!("sh_uffizi"),
        hand!("ao_ambient"),
    ];
    for (name, wgsl) in cases {
        let (data, mesh) = if name.starts_with("ao_") {
            (&ao_sphere, &ao_mesh)
        } else {
            (&sphere, &mesh)
        };
        let path = root.join(format!("examples/materials/{name}.ron"));
        let graph = shadeloom_core::material::load_file(&path, &registry).unwrap();
        let compiled = compile(
            &graph,
            &SceneInfo {
                attributes: data.attributes(),
            },
        )
        .unwrap();
        let generated = GpuMaterial::from_compiled(&renderer, &compiled, &mut res).unwrap();
        // The files leave out the frame block: it is core's frame record.
        let wgsl = format!("{}\n{wgsl}", shadeloom_core::frame::frame_wgsl());
        let hand = GpuMaterial::new(&renderer, name, &wgsl, &compiled.reflection, &mut res)
            .unwrap_or_else(|e| panic!("{name} (hand-written): {e}"));
        let image = |m: &GpuMaterial| {
            renderer
                .render(m, mesh, &frame, &target, [0.0, 0.0, 0.0, 1.0])
                .unwrap();
            renderer.read_target(&target).unwrap().to_srgb8()
        };
        let (a, b) = (image(&generated), image(&hand));
        let covered = a.pixels().filter(|p| p.0[..3] != [0, 0, 0]).count();
        assert!(covered > 96 * 96 / 4, "{name}: only {covered} lit pixels");
        let diff = a
            .as_raw()
            .iter()
            .zip(b.as_raw())
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap();
        assert!(diff <= 2, "{name}: hand-written differs by {diff}/255");
    }
}
