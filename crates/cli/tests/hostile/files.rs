//! Hostile files: endless streams, FIFOs, images whose headers declare huge sizes, paths that
//! leave the asset root, and what a run leaves behind in the shared temporary directory.

use crate::hostile::{PLAIN, mkfifo, scratch, shadeloom, write};
use std::os::unix::fs::symlink;

#[test]
fn endless_streams_and_fifos_are_refused_without_reading() {
    let dir = scratch("special");
    symlink("/dev/zero", dir.join("zero.ron")).expect("symlink");
    symlink("/dev/zero", dir.join("zero.obj")).expect("symlink");
    symlink("/dev/zero", dir.join("zero.hdr")).expect("symlink");
    mkfifo(&dir.join("fifo.ron"));
    let device = "is a character device, not a regular file";
    shadeloom(&dir, &["compile", "zero.ron", "-o", "o.wgsl"], true)
        .fails_with(&["zero.ron: cannot read the file", device]);
    shadeloom(&dir, &["compile", "fifo.ron", "-o", "o.wgsl"], true)
        .fails_with(&["fifo.ron: cannot read the file", "is a FIFO"]);
    shadeloom(&dir, &["bake-ao", "zero.obj", "-o", "o.json"], true).fails_with(&[device]);
    shadeloom(&dir, &["bake-sh", "zero.hdr", "--json"], true).fails_with(&[device]);
}

/// A 1x1 PNG whose header then claims `width` x `height` (CRC fixed), 16-bit if `deep`.
fn lying_png(width: u32, height: u32, deep: bool) -> Vec<u8> {
    let mut bytes = Vec::new();
    let img = if deep {
        image::DynamicImage::ImageRgba16(image::ImageBuffer::new(1, 1))
    } else {
        image::DynamicImage::ImageRgba8(image::ImageBuffer::new(1, 1))
    };
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .expect("png");
    // Signature (8), IHDR length (4), "IHDR" (4), width, height, ..., CRC after 13 data bytes.
    bytes[16..20].copy_from_slice(&width.to_be_bytes());
    bytes[20..24].copy_from_slice(&height.to_be_bytes());
    let crc = crc32fast::hash(&bytes[12..29]);
    bytes[29..33].copy_from_slice(&crc.to_be_bytes());
    bytes
}

#[test]
fn image_headers_are_checked_before_decoding() {
    let dir = scratch("images");
    // A Radiance header declaring 16384 x 8192 (1.6 GB of float texels) and no data.
    write(
        &dir,
        "huge.hdr",
        "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8192 +X 16384\n",
    );
    shadeloom(&dir, &["bake-sh", "huge.hdr", "--json"], true).fails_with(&[
        "huge.hdr",
        "16384",
        "max_image_dimension",
        "--max-image-dimension",
    ]);
    // Texture files are checked by the same header rule (the library's loader, no GPU needed).
    use shadeloom_assets::TextureError;
    use shadeloom_assets::texture::load_2d;
    use shadeloom_core::ColorSpace;
    use shadeloom_core::limits::Limit;
    let big = write(&dir, "big.png", lying_png(11000, 11000, false));
    assert!(matches!(
        load_2d(&big, ColorSpace::Srgb),
        Err(TextureError::Limit { error, .. }) if error.which == Limit::ImageDimension
    ));
    // 16-bit 7900 x 7900 kept as float: 1 GB, over max_image_bytes.
    let deep = write(&dir, "deep.png", lying_png(7900, 7900, true));
    assert!(matches!(
        load_2d(&deep, ColorSpace::Linear),
        Err(TextureError::Limit { error, .. }) if error.which == Limit::ImageBytes
    ));
    mkfifo(&dir.join("fifo.png"));
    assert!(matches!(
        load_2d(&dir.join("fifo.png"), ColorSpace::Srgb),
        Err(TextureError::Input(_))
    ));
}

#[test]
fn render_size_and_camera_are_range_checked_first() {
    let dir = scratch("size");
    write(&dir, "m.ron", PLAIN);
    shadeloom(
        &dir,
        &["render", "m.ron", "--size", "16384x16384", "-o", "o.png"],
        true,
    )
    .fails_with(&["16384", "max_image_dimension"]);
    let run = shadeloom(
        &dir,
        &["render", "m.ron", "--size", "-5x5", "-o", "o.png"],
        false,
    );
    // A usage error (clap's exit 2) about the value, no longer "unexpected argument '-5'".
    assert_eq!(run.code, Some(2));
    assert!(
        run.stderr.contains("`-5` is not a positive integer"),
        "{}",
        run.stderr
    );
    shadeloom(
        &dir,
        &["render", "m.ron", "--distance", "-5", "-o", "o.png"],
        false,
    )
    .fails_with(&["--distance -5 must be a finite number above 0"]);
    assert!(!dir.join("o.png").exists());
}

#[test]
fn texture_sources_stay_inside_the_asset_root() {
    use shadeloom_assets::TextureError;
    use shadeloom_assets::texture::resolve_source;
    use shadeloom_core::input::{AssetRoots, InputError};
    let dir = scratch("roots");
    let material_dir = dir.join("material");
    std::fs::create_dir_all(material_dir.join("tex")).expect("dirs");
    let secret = write(&dir, "secret.png", b"not for you");
    write(&material_dir, "tex/ok.png", b"x");
    symlink(&secret, material_dir.join("tex/link.png")).expect("symlink");
    let roots = AssetRoots::new(&material_dir);
    assert!(resolve_source(&roots, "tex/ok.png").is_ok());
    let absolute = secret.display().to_string();
    for source in [
        "../secret.png",
        absolute.as_str(),
        "tex/link.png",
        "tex/../../secret.png",
    ] {
        assert!(
            matches!(
                resolve_source(&roots, source),
                Err(TextureError::Input(e)) if matches!(*e, InputError::OutsideRoots { .. })
            ),
            "{source}"
        );
    }
    assert!(resolve_source(&roots.clone().with_root(&*dir), "../secret.png").is_ok());
    assert!(resolve_source(&roots.allow_any_path(true), "../secret.png").is_ok());
}

#[test]
fn runs_leave_no_runtime_directory_behind() {
    let dir = scratch("runtime");
    let tmp = dir.join("tmp");
    std::fs::create_dir_all(&tmp).expect("tmp");
    write(&dir, "m.ron", PLAIN);
    for args in [
        &["--help"][..],
        &["render", "--help"],
        &[
            "render", "m.ron", "--mesh", "plane", "--size", "8x8", "-o", "o.png",
        ],
        &["compile", "m.ron", "-o", "o.wgsl"],
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_shadeloom"))
            .args(args)
            .current_dir(&dir)
            .env_remove("XDG_RUNTIME_DIR")
            .env("TMPDIR", &tmp)
            .output()
            .expect("run");
        assert!(out.status.code().is_some(), "{args:?}");
        let left: Vec<_> = std::fs::read_dir(&tmp).expect("tmp").collect();
        assert!(left.is_empty(), "{args:?} left {left:?}");
    }
}

#[test]
fn non_finite_environment_texels_are_reported_when_rendering() {
    let dir = scratch("nan-env");
    write(&dir, "m.ron", PLAIN);
    // RGBE cannot store NaN, so the hostile environment is an EXR: three non-finite texels and
    // one negative one, which the loader replaces (black, clamp) and must say so.
    let bad = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY];
    exr::prelude::write_rgb_file(dir.join("nan.exr"), 16, 8, |x, y| match (y, x) {
        (0, 0..3) => (0.5, bad[x], 0.5),
        (7, 15) => (0.5, 0.5, -1.0),
        _ => (0.5, 0.5, 0.5),
    })
    .expect("write exr");
    let run = shadeloom(
        &dir,
        &[
            "render", "m.ron", "--env", "nan.exr", "--size", "32x32", "-o", "o.png",
        ],
        false,
    );
    run.succeeds();
    assert!(
        run.stderr.contains(
            "warning: nan.exr: 3 texel(s) with NaN/Inf set to black, 1 with negative channels clamped to 0"
        ),
        "{}",
        run.stderr
    );
    assert!(dir.join("o.png").exists());
}
