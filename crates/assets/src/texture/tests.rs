//! Unit tests of the texture data, its files and patterns.

use super::*;
use crate::env as tech;
use crate::error::TextureError;
use shadeloom_core::input;
use shadeloom_core::{ColorSpace, TextureDimension};

#[test]
fn srgb_transfer_round_trips_every_byte() {
    for b in 0..=255u8 {
        assert_eq!(linear_to_srgb8(srgb8_to_linear(b)), b);
    }
    assert_eq!(linear_to_srgb8(f32::NAN), 0);
    assert_eq!(linear_to_srgb8(7.0), 255);
}

#[test]
fn mips_are_box_filtered_in_linear_light() {
    // 2x2 black/white sRGB: the 1x1 mip is linear 0.5, i.e. sRGB byte 188, not 128.
    let t = TextureData::from_rgba8(
        2,
        2,
        vec![
            0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 255,
        ],
        true,
    )
    .unwrap()
    .with_mips();
    assert_eq!(t.mip_levels, 2);
    let Texels::Unorm8(v) = &t.texels else {
        panic!()
    };
    assert_eq!(&v[t.level_range(0, 1)], &[188, 188, 188, 255]);
    // Odd sizes: 5x3 -> 2x1 -> 1x1.
    let f = TextureData::from_rgba32f(5, 3, (0..60).map(|i| i as f32).collect())
        .unwrap()
        .with_mips();
    assert_eq!(f.mip_levels, 3);
    assert_eq!(f.level_range(0, 2).len(), 4);
    let Texels::Float(v) = &f.texels else {
        panic!()
    };
    // Texel (0, 0) of mip 1 averages texels (0,0), (1,0), (0,1), (1,1) of red = 4 * index.
    assert_eq!(
        v[f.level_range(0, 1).start],
        (0.0 + 4.0 + 20.0 + 24.0) / 4.0
    );
}

#[test]
fn equirect_to_cube_reproduces_a_smooth_environment() {
    // An equirect holding its own direction: the cube texel must hold the texel direction.
    let (w, h) = (256u32, 128u32);
    let mut v = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let d =
                tech::equirect_uv_to_dir((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
            v.extend([d.x, d.y, d.z, 1.0]);
        }
    }
    let eq = TextureData::from_rgba32f(w, h, v).unwrap();
    let cube = eq.equirect_to_cube(16).unwrap();
    for face in 0..6usize {
        for (i, j) in [(3u32, 4u32), (8, 8), (12, 2)] {
            let d = tech::cube_face_uv_to_dir(
                tech::CubeFace::ALL[face],
                (i as f32 + 0.5) / 16.0,
                (j as f32 + 0.5) / 16.0,
            )
            .normalize();
            let c = cube.texel_linear(face as u32, 0, i, j);
            let got = glam::Vec3::new(c[0], c[1], c[2]);
            assert!(
                (got - d).length() < 0.02,
                "face {face} ({i}, {j}): {got} vs {d}"
            );
        }
    }
}

#[test]
fn patterns_are_deterministic_and_documented() {
    for name in PATTERNS {
        let a = pattern(name, true).unwrap();
        assert_eq!(Some(a.clone()), pattern(name, true), "{name}");
        assert_eq!(a.mip_levels, full_mip_count(a.width, a.height));
    }
    assert!(pattern("@nope", true).is_none());
    let n = pattern("@flat_normal", false).unwrap();
    assert_eq!(
        n.texel_linear(0, 0, 0, 0)[..3],
        [128.0 / 255.0, 128.0 / 255.0, 1.0]
    );
    // Bricks: mortar at height 0 on the seam, brick face at 1 in the middle of a brick.
    let h = pattern("@bricks_height", false).unwrap();
    assert_eq!(h.texel_linear(0, 0, 0, 0)[0], 0.0);
    assert_eq!(h.texel_linear(0, 0, 64, 16)[0], 1.0);
    // The normal map tilts towards -x on a left-to-right rising bevel (left edge of a brick).
    let nm = pattern("@bricks_normal", false).unwrap();
    let c = nm.texel_linear(0, 0, 5, 16);
    assert!(c[0] < 0.45 && (c[1] - 0.5).abs() < 0.01, "{c:?}");
    // A bevel rising downwards (top edge of a brick, rows growing) tilts the normal up (+y).
    let c = nm.texel_linear(0, 0, 64, 5);
    assert!(c[1] > 0.55, "{c:?}");
}

#[test]
fn corrupt_and_unsupported_files_are_typed_errors() {
    let dir = std::env::temp_dir().join(format!("shadeloom-tex-unit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = load_2d(&dir.join("missing.png"), ColorSpace::Srgb).unwrap_err();
    assert!(
        matches!(&missing, TextureError::Input(e) if matches!(**e, input::InputError::Io { .. })),
        "{missing}"
    );
    std::fs::write(dir.join("junk.dds"), b"DDS junk").unwrap();
    assert!(load_2d(&dir.join("junk.dds"), ColorSpace::Srgb).is_err());
    std::fs::write(dir.join("junk.ktx2"), b"\xABKTX 20\xBB\r\n\x1a\n").unwrap();
    assert!(load_2d(&dir.join("junk.ktx2"), ColorSpace::Srgb).is_err());
    // A 2D file where a cube is wanted (not 2:1) is rejected with the reason.
    let img = TextureData::from_rgba8(3, 3, vec![9; 36], false).unwrap();
    save_dds(&dir.join("flat.dds"), &img).unwrap();
    let e = load_file(
        &dir.join("flat.dds"),
        TextureDimension::Cube,
        ColorSpace::Linear,
    )
    .unwrap_err();
    assert!(e.to_string().contains("2:1"), "{e}");
    // A 2:1 PNG becomes a cube; six face files too.
    image::RgbaImage::from_pixel(8, 4, image::Rgba([10, 20, 30, 255]))
        .save(dir.join("eq.png"))
        .unwrap();
    let cube = load_file(
        &dir.join("eq.png"),
        TextureDimension::Cube,
        ColorSpace::Linear,
    )
    .unwrap();
    assert_eq!((cube.layers, cube.width), (6, 2));
    for (i, s) in FACE_SUFFIXES.iter().enumerate() {
        image::RgbaImage::from_pixel(4, 4, image::Rgba([i as u8 * 40, 0, 0, 255]))
            .save(dir.join(format!("sky_{s}.png")))
            .unwrap();
    }
    let cube = load_file(
        &dir.join("sky_{face}.png"),
        TextureDimension::Cube,
        ColorSpace::Linear,
    )
    .unwrap();
    assert_eq!(cube.layers, 6);
    assert_eq!(cube.texel_linear(5, 0, 1, 1)[0], 200.0 / 255.0);
    // HDR and EXR load as float, values intact.
    let hdr = image::Rgb32FImage::from_fn(4, 2, |x, y| {
        image::Rgb([x as f32 * 8.0 + 0.5, y as f32 + 0.25, 20.0])
    });
    image::DynamicImage::ImageRgb32F(hdr.clone())
        .save(dir.join("env.hdr"))
        .unwrap();
    image::DynamicImage::ImageRgb32F(hdr)
        .save(dir.join("env.exr"))
        .unwrap();
    for ext in ["hdr", "exr"] {
        let t = load_2d(&dir.join(format!("env.{ext}")), ColorSpace::Srgb).unwrap();
        assert!(t.is_float() && !t.srgb, "{ext}");
        let c = t.texel_linear(0, 0, 3, 1);
        // Radiance RGBE shares one exponent: steps of 1/8 at this magnitude.
        assert!(
            (c[0] - 24.5).abs() < 0.13 && (c[1] - 1.25).abs() < 0.13 && (c[2] - 20.0).abs() < 0.13,
            "{ext}: {c:?}"
        );
        assert_eq!(c[3], 1.0);
    }
    std::fs::remove_file(dir.join("sky_nz.png")).unwrap();
    let e = load_file(
        &dir.join("sky_{face}.png"),
        TextureDimension::Cube,
        ColorSpace::Linear,
    )
    .unwrap_err();
    assert!(e.to_string().contains("sky_nz.png"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Radiance HDR and OpenEXR are decoded once ([`crate::env::decode_float_image`]): a texture
/// binding and the bakers see the same pixels, and they are the pixels of `image`'s own
/// decoder, which texture loading used before the two decoders became one.
#[test]
fn texture_and_baker_paths_decode_the_bundled_hdr_and_exr_alike() {
    let hdri = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/hdri");
    for name in ["studio_256x128.hdr", "studio.exr"] {
        let path = hdri.join(name);
        let texture = load_2d(&path, ColorSpace::Linear).unwrap();
        let baker = tech::load_equirect(&path).unwrap();
        let former = image::open(&path).unwrap().into_rgba32f();
        assert_eq!(
            (texture.width, texture.height),
            former.dimensions(),
            "{name}"
        );
        assert_eq!(
            (baker.image.width(), baker.image.height()),
            (texture.width as usize, texture.height as usize),
            "{name}"
        );
        let Texels::Float(texels) = &texture.texels else {
            panic!("{name}: HDR data loads as float");
        };
        assert!(
            texels
                .iter()
                .zip(former.as_raw())
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{name}: the texture's texels differ from image's decoder"
        );
        // The bakers' sanitiser clamps negative channels to 0 (the EXR has a few, counted in
        // its report); every other channel is the texture's.
        let mut clamped = 0;
        for (t, b) in texels.chunks_exact(4).zip(baker.image.texels()) {
            let sanitized = [t[0].max(0.0), t[1].max(0.0), t[2].max(0.0)];
            assert_eq!(&sanitized, b, "{name}: the texture and the bakers differ");
            clamped += usize::from(t[..3].iter().any(|c| *c < 0.0));
        }
        assert_eq!(baker.report.non_finite, 0, "{name}");
        assert_eq!(baker.report.negative, clamped, "{name}");
    }
}

#[test]
fn half_float_ktx2_cubes_round_trip_to_half_precision_with_every_mip() {
    // Values that half floats hold exactly, and one (0.1) that they round: each face and mip
    // level distinct, so a face or level written in the wrong order fails.
    let faces: [TextureData; 6] = std::array::from_fn(|f| {
        let texels = (0..4 * 4)
            .flat_map(|i| [f as f32, i as f32 * 0.25, 0.1, 1.0])
            .collect();
        TextureData::new(4, 4, 1, 1, false, Texels::Float(texels)).unwrap()
    });
    let cube = TextureData::cube_from_faces(faces).unwrap().with_mips();
    assert_eq!(cube.mip_levels, 3);
    let dir = std::env::temp_dir().join(format!("shadeloom-ktx2-half-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("cube.ktx2");
    save_ktx2_half(&path, &cube).unwrap();
    let back = load_ktx2(&path, ColorSpace::Linear).unwrap();
    assert_eq!(
        (back.width, back.layers, back.mip_levels),
        (4, 6, 3),
        "shape"
    );
    let (Texels::Float(a), Texels::Float(b)) = (&cube.texels, &back.texels) else {
        panic!("float texels");
    };
    for (x, y) in a.iter().zip(b) {
        assert_eq!(half::f16::from_f32(*x).to_f32(), *y);
    }
    // Half the bytes of the f32 file, give or take the header.
    let f32_path = dir.join("cube32.ktx2");
    save_ktx2(&f32_path, &cube).unwrap();
    let (small, large) = (
        std::fs::metadata(&path).unwrap().len(),
        std::fs::metadata(&f32_path).unwrap().len(),
    );
    let _ = std::fs::remove_dir_all(&dir);
    assert!(small * 2 < large + 512, "{small} vs {large}");
}
