//! Outputs that would destroy inputs, and options out of range: refused before anything is
//! written, the inputs byte-for-byte unchanged.

use crate::hostile::{PLAIN, asset, scratch, shadeloom, write};
use std::path::Path;

fn unchanged(path: &Path, before: &[u8]) {
    assert_eq!(
        std::fs::read(path).expect("input still there"),
        before,
        "{}",
        path.display()
    );
}

#[test]
fn an_output_is_never_an_input() {
    let dir = scratch("same-file");
    let m = write(&dir, "m.ron", PLAIN);
    std::fs::hard_link(&m, dir.join("hard.ron")).expect("hard link");
    std::fs::copy(asset("hdri/sunrise_256x128.hdr"), dir.join("e.hdr")).expect("copy");
    std::fs::copy(asset("meshes/bunny.obj"), dir.join("b.obj")).expect("copy");
    let (text, hdr, obj) = (
        std::fs::read(&m).unwrap(),
        std::fs::read(dir.join("e.hdr")).unwrap(),
        std::fs::read(dir.join("b.obj")).unwrap(),
    );
    let refuse = "refusing to overwrite it";
    for args in [
        &["compile", "m.ron", "-o", "m.ron"][..],
        &["compile", "m.ron", "-o", "hard.ron"],
        &["compile", "m.ron", "-o", "./m.ron"],
        &["compile", "m.ron", "-o", "o.wgsl", "--reflect", "m.ron"],
        &["bake-sh", "e.hdr", "-o", "e.hdr"],
        &["bake-ao", "b.obj", "-o", "b.obj"],
        &["render", "m.ron", "--env", "e.hdr", "-o", "e.hdr"],
    ] {
        shadeloom(&dir, args, false).fails_with(&[refuse]);
    }
    shadeloom(
        &dir,
        &["compile", "m.ron", "-o", "o.wgsl", "--reflect", "o.wgsl"],
        false,
    )
    .fails_with(&["two outputs are the same file"]);
    unchanged(&m, &text);
    unchanged(&dir.join("e.hdr"), &hdr);
    unchanged(&dir.join("b.obj"), &obj);
    assert!(!dir.join("o.wgsl").exists());
    // bake-ibl into the directory holding an input named like one of its outputs.
    std::fs::copy(
        asset("hdri/sunrise_256x128.hdr"),
        dir.join("irradiance_px.hdr"),
    )
    .expect("copy");
    shadeloom(&dir, &["bake-ibl", "irradiance_px.hdr", "-o", "."], false).fails_with(&[refuse]);
    unchanged(&dir.join("irradiance_px.hdr"), &hdr);
}

#[test]
fn bake_options_are_checked_before_anything_is_written() {
    let dir = scratch("ranges");
    std::fs::copy(asset("hdri/sunrise_256x128.hdr"), dir.join("e.hdr")).expect("copy");
    std::fs::copy(asset("meshes/bunny.obj"), dir.join("b.obj")).expect("copy");
    for (args, needle) in [
        (
            &["bake-ibl", "e.hdr", "-o", "ibl", "--specular-size", "0"][..],
            "--specular-size 0",
        ),
        (
            &["bake-ibl", "e.hdr", "-o", "ibl", "--levels", "100000"],
            "--levels 100000",
        ),
        (
            &[
                "bake-ibl",
                "e.hdr",
                "-o",
                "ibl",
                "--error-probes",
                "100000000",
            ],
            "--error-probes",
        ),
        (
            &["bake-ibl", "e.hdr", "-o", "ibl", "--samples", "0"],
            "--samples 0",
        ),
    ] {
        shadeloom(&dir, args, false).fails_with(&[needle, "outside"]);
        assert!(!dir.join("ibl").exists(), "{args:?} wrote files");
    }
    for (args, needle) in [
        (
            &["bake-ao", "b.obj", "-o", "o.json", "--samples", "100000000"][..],
            "--samples",
        ),
        (
            &["bake-ao", "b.obj", "-o", "o.json", "--max-distance", "NaN"],
            "finite",
        ),
        (
            &["bake-ao", "b.obj", "-o", "o.json", "--max-distance", "-5"],
            "above 0",
        ),
    ] {
        shadeloom(&dir, args, false).fails_with(&[needle]);
        assert!(!dir.join("o.json").exists(), "{args:?} wrote files");
    }
}

#[test]
fn a_huge_sky_is_an_error_not_inf_in_the_output() {
    // 3e38 in every texel: the SH sums overflow f32.
    let dir = scratch("huge-sky");
    let sky = shadeloom_techniques::precompute::EquirectImage::from_fn(16, 8, |_| [3e38; 3]);
    shadeloom_assets::env::write_rgb_image(
        dir.join("sky.exr"),
        sky.width(),
        sky.height(),
        sky.texels(),
    )
    .expect("write sky");
    shadeloom(&dir, &["bake-sh", "sky.exr", "-o", "sh.ron"], false).fails_with(&["overflow"]);
    assert!(!dir.join("sh.ron").exists());
}

#[test]
fn outputs_get_the_mode_of_a_plain_new_file() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch("mode");
    write(&dir, "m.ron", PLAIN);
    shadeloom(&dir, &["compile", "m.ron", "-o", "o.wgsl"], false).succeeds();
    // Written through a temporary file and a rename, the output must still have the mode a
    // plain `File::create` gives under this process's umask (not tempfile's private 0o600).
    std::fs::write(dir.join("plain"), b"x").expect("write");
    let mode = |name: &str| {
        std::fs::metadata(dir.join(name))
            .expect("metadata")
            .permissions()
            .mode()
            & 0o777
    };
    assert_eq!(mode("o.wgsl"), mode("plain"));
}
