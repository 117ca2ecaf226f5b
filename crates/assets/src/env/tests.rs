//! Unit tests of the environment images: conventions, resampling, decoding and writing.

use super::*;
use glam::Vec3;
use std::f64::consts::PI;

pub(crate) fn asset(name: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/hdri")).join(name)
}

#[test]
fn equirect_convention_matches_spec_axes() {
    let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-6;
    assert!(close(equirect_uv_to_dir(0.5, 0.5), Vec3::X));
    assert!(close(equirect_uv_to_dir(0.75, 0.5), Vec3::Z));
    assert!(close(equirect_uv_to_dir(0.25, 0.5), -Vec3::Z));
    assert!(close(equirect_uv_to_dir(0.0, 0.5), -Vec3::X));
    assert!(close(equirect_uv_to_dir(0.3, 0.0), Vec3::Y));
    assert!(close(equirect_uv_to_dir(0.3, 1.0), -Vec3::Y));
    for (u, v) in [(0.1, 0.2), (0.6, 0.7), (0.9, 0.45), (0.5, 0.01)] {
        let uv = dir_to_equirect_uv(equirect_uv_to_dir(u, v));
        assert!(
            (uv.x - u).abs() < 1e-5 && (uv.y - v).abs() < 1e-5,
            "{u} {v} -> {uv}"
        );
    }
    // Poles: atan2(0, 0) must not produce NaN.
    let uv = dir_to_equirect_uv(Vec3::Y);
    assert!(uv.is_finite() && uv.y.abs() < 1e-6);
}

#[test]
fn cube_convention_matches_spec_example_and_round_trips() {
    let (face, s, t) = cube_dir_to_face_uv(Vec3::new(-0.78, 0.3, -0.5));
    assert_eq!(face, CubeFace::NegX);
    assert!(
        (s - 0.1795).abs() < 1e-3 && (t - 0.3077).abs() < 1e-3,
        "{s} {t}"
    );
    for face in CubeFace::ALL {
        for (s, t) in [(0.5, 0.5), (0.1, 0.9), (0.97, 0.03), (0.3, 0.6)] {
            let d = cube_face_uv_to_dir(face, s, t);
            let (f2, s2, t2) = cube_dir_to_face_uv(d);
            assert_eq!(f2, face);
            assert!((s2 - s).abs() < 1e-5 && (t2 - t).abs() < 1e-5);
        }
    }
    // Face centres look along their axes.
    let axes = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
    for (face, axis) in CubeFace::ALL.iter().zip(axes) {
        assert!((cube_face_uv_to_dir(*face, 0.5, 0.5) - axis).length() < 1e-6);
    }
    // Ties go to X, then Y.
    assert_eq!(
        cube_dir_to_face_uv(Vec3::new(1.0, 1.0, 1.0)).0,
        CubeFace::PosX
    );
    assert_eq!(
        cube_dir_to_face_uv(Vec3::new(0.0, -1.0, 1.0)).0,
        CubeFace::NegY
    );
    assert_eq!(cube_dir_to_face_uv(Vec3::ZERO).0, CubeFace::PosX);
}

#[test]
fn solid_angles_sum_to_four_pi() {
    let four_pi = 4.0 * PI;
    for (w, h) in [(1024, 512), (256, 128), (7, 3), (2, 1)] {
        let sum: f64 = (0..h)
            .map(|y| w as f64 * equirect_texel_solid_angle(w, h, y))
            .sum();
        assert!(((sum - four_pi) / four_pi).abs() < 1e-9, "{w}x{h}: {sum}");
    }
    for n in [1, 2, 3, 16, 128] {
        let mut sum = 0.0;
        for y in 0..n {
            for x in 0..n {
                sum += 6.0 * cube_texel_solid_angle(n, x, y);
            }
        }
        assert!(((sum - four_pi) / four_pi).abs() < 1e-9, "cube {n}: {sum}");
    }
    // The exact texel solid angle tends to the (1 + u^2 + v^2)^(-3/2) density for small texels.
    let n = 512;
    let (x, y) = (400, 77);
    let a = 2.0 * (x as f64 + 0.5) / n as f64 - 1.0;
    let b = 2.0 * (y as f64 + 0.5) / n as f64 - 1.0;
    let approx = (2.0 / n as f64).powi(2) * (1.0 + a * a + b * b).powf(-1.5);
    let exact = cube_texel_solid_angle(n, x, y);
    assert!(((exact - approx) / exact).abs() < 1e-4);
}

#[test]
fn cube_bilinear_is_continuous_across_face_edges() {
    // A smooth function of direction, sampled into a small cube: lookups just either side
    // of every edge must agree (a per-face clamp would show a step of about one texel).
    let f = |d: Vec3| [d.x * 0.5 + 0.5, d.y * 0.5 + 0.5, d.z * 0.5 + 0.5];
    let cube = CubeImage::from_fn(8, f);
    let eps = 1e-4;
    let mut worst = 0.0f32;
    for face in CubeFace::ALL {
        for k in 0..32 {
            let along = (k as f32 + 0.5) / 32.0;
            for (s, t) in [(0.0, along), (1.0, along), (along, 0.0), (along, 1.0)] {
                let p = face_point(face, 2.0 * s - 1.0, 2.0 * t - 1.0);
                let inward = face_point(face, 0.0, 0.0);
                let d_in = (p - eps * (p - inward)).normalize();
                let d_out = (p + eps * (p - inward)).normalize();
                let a = cube.sample_bilinear(d_in);
                let b = cube.sample_bilinear(d_out);
                for c in 0..3 {
                    worst = worst.max((a[c] - b[c]).abs());
                }
            }
        }
    }
    // One texel of this function is about 0.125 / 2; allow a small fraction of that
    // (corner taps are approximated by the nearest neighbour on the other face).
    assert!(worst < 0.02, "edge discontinuity {worst}");
}

#[test]
fn equirect_to_cube_to_equirect_preserves_a_smooth_field_and_the_integral() {
    let f = |d: Vec3| [1.0 + d.x, 1.0 + 0.5 * d.y * d.y, 2.0 + d.z * d.x];
    let eq = EquirectImage::from_fn(128, 64, f);
    let cube = eq.to_cube(24);
    let back = cube.to_equirect(128, 64);
    let mut worst = 0.0f32;
    for (a, b) in eq.texels().iter().zip(back.texels()) {
        for c in 0..3 {
            worst = worst.max((a[c] - b[c]).abs());
        }
    }
    assert!(worst < 0.03, "round trip error {worst}");
    // The integral over the sphere (what the SH DC term sees) must survive the resampling.
    let int_eq: f64 = (0..64)
        .map(|y| (0..128).map(|x| eq.texel(x, y)[0] as f64).sum::<f64>() * eq.texel_solid_angle(y))
        .sum();
    let mut int_cube = 0.0;
    for face in CubeFace::ALL {
        for y in 0..24 {
            for x in 0..24 {
                int_cube += cube.texel(face, x, y)[0] as f64 * cube.texel_solid_angle(x, y);
            }
        }
    }
    assert!(
        ((int_cube - int_eq) / int_eq).abs() < 1e-3,
        "{int_cube} vs {int_eq}"
    );
}

#[test]
fn hdr_output_rounds_mantissas_to_nearest() {
    // Values spread over mantissas and exponents (a deterministic hash, 3 decades).
    let value = |i: usize| {
        let h = (i as u32).wrapping_mul(0x9E37_79B9) ^ 0x85EB_CA6B;
        let h = h.wrapping_mul(0x2C1B_3C6D) >> 8;
        10f32.powf(h as f32 / (1u32 << 24) as f32 * 3.0 - 1.0)
    };
    let (w, h) = (64, 32);
    let texels: Vec<Rgb> = (0..w * h)
        .map(|i| [value(3 * i), value(3 * i + 1), value(3 * i + 2)])
        .collect();
    let dir = std::env::temp_dir().join(format!("shadeloom-rgbe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let path = dir.join("round.hdr");
    write_rgb_image(&path, w, h, &texels).expect("write");
    let back = load_equirect(&path).expect("read").image;
    std::fs::remove_dir_all(&dir).ok();
    // Error in units of the written texel's mantissa step 2^(e - 8) (a carry into the
    // exponent doubles it).
    let (mut sum, mut worst, mut count) = (0.0f64, 0.0f64, 0usize);
    for (t, b) in texels.iter().zip(back.texels()) {
        let max = b[0].max(b[1]).max(b[2]);
        let step = 2f64.powi(max.log2().floor() as i32 + 1 - 8);
        for c in 0..3 {
            let d = (f64::from(b[c]) - f64::from(t[c])) / step;
            sum += d;
            worst = worst.max(d.abs());
            count += 1;
        }
        assert_eq!(nearest_rgbe(*b), *b, "decoded values are representable");
    }
    let mean = sum / count as f64;
    println!("RGBE round trip: mean {mean:+.4} steps, max |err| {worst:.4} steps");
    // Truncation gives a mean of -0.5 step and errors up to 1 step.
    assert!(mean.abs() < 0.02, "{mean}");
    assert!(worst <= 0.5 + 1e-6, "{worst}");
    // The carry: just below a power of two rounds up to it.
    assert_eq!(nearest_rgbe([255.9 / 256.0, 0.0, 0.0]), [1.0, 0.0, 0.0]);
    assert_eq!(nearest_rgbe([1e-40, 0.0, 0.0]), [0.0; 3]);
    assert_eq!(nearest_rgbe([0.75, 0.5, 0.0]), [0.75, 0.5, 0.0]);
}

#[test]
fn downsample_preserves_the_integral() {
    let eq = EquirectImage::from_fn(64, 32, |d| [d.y.max(0.0) * 3.0, 1.0, d.x.abs()]);
    let half = eq.downsample2().expect("even size");
    let integral = |img: &EquirectImage| -> f64 {
        (0..img.height())
            .map(|y| {
                (0..img.width())
                    .map(|x| img.texel(x, y)[0] as f64)
                    .sum::<f64>()
                    * img.texel_solid_angle(y)
            })
            .sum()
    };
    let (a, b) = (integral(&eq), integral(&half));
    assert!(((a - b) / a).abs() < 1e-6, "{a} vs {b}");
    assert!(
        EquirectImage::from_fn(3, 2, |_| [0.0; 3])
            .downsample2()
            .is_none()
    );
}

#[test]
fn loads_bundled_hdr_and_exr() {
    let hdr = load_equirect(asset("studio_256x128.hdr")).expect("hdr loads");
    assert_eq!((hdr.image.width(), hdr.image.height()), (256, 128));
    assert!(hdr.report.is_clean());
    let exr = load_equirect(asset("studio.exr")).expect("exr loads");
    assert_eq!((exr.image.width(), exr.image.height()), (1024, 512));
    let full = load_equirect(asset("studio.hdr")).expect("full hdr loads");
    // Same picture in two encodings: RGBE keeps ~0.4% relative precision, half ~0.05%.
    let mean = |img: &EquirectImage| {
        img.texels().iter().map(|t| t[1] as f64).sum::<f64>() / img.texels().len() as f64
    };
    let (a, b) = (mean(&exr.image), mean(&full.image));
    assert!(((a - b) / a).abs() < 5e-3, "{a} vs {b}");
}

#[test]
fn corrupt_and_truncated_files_are_errors_not_panics() {
    let bytes = std::fs::read(asset("courtyard_256x128.hdr")).expect("asset");
    for len in [0, 5, 11, 40, 80, bytes.len() / 3, bytes.len() - 1] {
        let r = decode_equirect(&bytes[..len], "trunc.hdr", NonFinitePolicy::default());
        assert!(r.is_err(), "truncated to {len} bytes must fail");
    }
    let exr = std::fs::read(asset("studio.exr")).expect("asset");
    for len in [4, 16, 200, 1000, exr.len() / 2, exr.len() - 10] {
        let r = decode_equirect(&exr[..len], "trunc.exr", NonFinitePolicy::default());
        assert!(r.is_err(), "truncated exr to {len} bytes must fail");
    }
    // Flipped bytes in the header and the pixel data: any outcome but a panic is fine, and
    // a successful decode must still be sanitised (finite, non-negative).
    // SplitMix64 (the bakers' generator, seed 7): the same flips as before the move.
    let mut state = 7u64;
    let mut next_u64 = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    for _ in 0..24 {
        let mut b = exr.clone();
        for _ in 0..8 {
            let i = (next_u64() % b.len() as u64) as usize;
            b[i] ^= (next_u64() & 0xff) as u8 | 1;
        }
        if let Ok(env) = decode_equirect(&b, "flipped.exr", NonFinitePolicy::default()) {
            assert!(
                env.image
                    .texels()
                    .iter()
                    .flatten()
                    .all(|c| c.is_finite() && *c >= 0.0)
            );
        }
    }
    let garbage = decode_equirect(b"P6 not an hdr", "x.ppm", NonFinitePolicy::default());
    assert!(matches!(garbage, Err(EnvError::UnknownFormat { .. })));
    let missing = load_equirect(asset("does_not_exist.hdr"));
    assert!(matches!(missing, Err(EnvError::Io { .. })));
}

#[test]
fn nan_and_inf_texels_are_counted_and_policy_applies() {
    let dir = std::env::temp_dir().join(format!("shadeloom-env-nan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let path = dir.join("nan.exr");
    // RGBE cannot store NaN, so write an EXR with a few bad texels.
    let (w, h) = (16usize, 8usize);
    exr::prelude::write_rgb_file(&path, w, h, |x, y| match (x, y) {
        (1, 1) => (f32::NAN, 1.0, 1.0),
        (2, 3) => (1.0, f32::INFINITY, 1.0),
        (5, 5) => (1.0, 1.0, f32::NEG_INFINITY),
        (6, 6) => (-2.0, 1.0, 1.0),
        _ => (1.0, 1.0, 1.0),
    })
    .expect("write exr");
    let env = load_equirect(&path).expect("loads with replacement");
    assert_eq!(env.report.non_finite, 3);
    assert_eq!(env.report.negative, 1);
    assert_eq!(env.image.texel(1, 1), [0.0; 3]);
    assert_eq!(env.image.texel(6, 6), [0.0, 1.0, 1.0]);
    let rejected = load_equirect_with(&path, NonFinitePolicy::Reject);
    assert!(matches!(
        rejected,
        Err(EnvError::NonFinite { count: 3, .. })
    ));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn cube_faces_load_and_write_round_trip() {
    let dir = std::env::temp_dir().join(format!("shadeloom-env-cube-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let cube = CubeImage::from_fn(8, |d| [d.x.max(0.0) + 0.1, d.y.max(0.0) + 0.1, 0.5]);
    let names = write_cube_faces(&cube, &dir, "env", "exr").expect("write");
    let paths: [std::path::PathBuf; 6] = std::array::from_fn(|i| dir.join(&names[i]));
    let (back, report) = load_cube_faces(&paths, NonFinitePolicy::Reject).expect("load");
    assert!(report.is_clean());
    assert_eq!(back.size(), 8);
    for face in CubeFace::ALL {
        for (a, b) in cube.face(face).iter().zip(back.face(face)) {
            for c in 0..3 {
                assert!((a[c] - b[c]).abs() < 1e-6);
            }
        }
    }
    // A non-square face is a typed error.
    write_rgb_image(dir.join("bad.exr"), 8, 4, &vec![[1.0; 3]; 32]).expect("write");
    let mut bad = paths.clone();
    bad[3] = dir.join("bad.exr");
    assert!(matches!(
        load_cube_faces(&bad, NonFinitePolicy::default()),
        Err(EnvError::CubeFaceMismatch { face: "-Y", .. })
    ));
    // .hdr writing works too (RGBE: ~1% precision).
    write_rgb_image(dir.join("a.hdr"), 8, 8, cube.face(CubeFace::PosX)).expect("hdr");
    std::fs::remove_dir_all(&dir).ok();
}
