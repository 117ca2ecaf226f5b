//! The residual findings of the hidden-input corpus (issue 24 item 7), each through the binary:
//! errors that lost their RON position, an overflow written as 0, an environment's memory
//! peak, and AO that followed the mesh's scale.

use crate::hostile::{Run, scratch, shadeloom, write};
use std::path::Path;
use std::process::Command;

/// A material whose `color` (line 7, column 16) is fed by a texture, or by a mat3 constant.
const TEXTURE_COLOR: &str = r#"// A texture is no color.
Material(
    name: "bad output type",
    textures: {
        "albedo": (source: "@white"),
    },
    outputs: { "color": "albedo" },
)"#;
const MATRIX_COLOR: &str = r#"Material(
    name: "matrix",
    outputs: {
        "color": [1, 0, 0, 0, 1, 0, 0, 0, 1],
    },
)"#;

#[test]
fn a_material_output_of_the_wrong_type_names_its_line_and_column() {
    let dir = scratch("output-type");
    write(&dir, "typo.ron", TEXTURE_COLOR);
    write(&dir, "matrix.ron", MATRIX_COLOR);
    let compile = |file: &str| shadeloom(&dir, &["compile", file, "-o", "o.wgsl"], false);
    compile("typo.ron").fails_with(&[
        "error: typo.ron:7:16: material output `color`",
        "is texture_2d<f32>",
    ]);
    compile("matrix.ron").fails_with(&["error: matrix.ron:4:9: ", "is mat3x3<f32>"]);
    // `render` compiles before it needs a GPU: the same located error.
    shadeloom(
        &dir,
        &["render", "typo.ron", "--size", "8x8", "-o", "o.png"],
        false,
    )
    .fails_with(&["error: typo.ron:7:16: material output `color`"]);
}

/// Renders `material` in `dir` on the plane, 8 x 8, with extra `args`.
fn render(dir: &Path, material: &str, args: &[&str], cap: bool) -> Run {
    let mut all = vec![
        "render", material, "--mesh", "plane", "--size", "8x8", "-o", "o.png",
    ];
    all.extend(args);
    shadeloom(dir, &all, cap)
}

#[test]
fn a_missing_texture_file_names_the_line_of_its_texture() {
    let dir = scratch("missing-texture");
    write(
        &dir,
        "m.ron",
        r#"Material(
    name: "missing texture",
    textures: {
        "albedo": (source: "textures/nope.png", color_space: "srgb"),
    },
    nodes: {
        "s": (kind: "texture-sample", inputs: { "texture": "albedo", "uv": "@uv0" }),
    },
    outputs: { "color": ("s", "rgb") },
)"#,
    );
    render(&dir, "m.ron", &[], false).fails_with(&[
        "error: m.ron:4:9: texture node `albedo`",
        "textures/nope.png",
        "No such file",
    ]);
}

/// An uncompressed single-precision EXR of `width` x `height` texels, all `value` (the exr
/// crate writes f32 when given f32).
fn flat_exr(path: &Path, width: usize, height: usize, value: f32) {
    exr::prelude::write_rgb_file(path, width, height, |_, _| (value, value, value))
        .expect("write exr");
}

/// `bake-ibl ENV -o OUT --format FORMAT` with small maps.
fn bake_ibl(dir: &Path, env: &str, out: &str, format: &str) -> Run {
    let small = [
        "--irradiance-size",
        "4",
        "--specular-size",
        "8",
        "--levels",
        "2",
        "--samples",
        "16",
    ];
    let mut args = vec!["bake-ibl", env, "-o", out, "--format", format];
    args.extend(small);
    shadeloom(dir, &args, false)
}

#[test]
fn bake_ibl_of_a_sky_whose_irradiance_overflows_f32_fails_and_writes_nothing() {
    let dir = scratch("huge-sky");
    // Radiance 3e38 everywhere is finite, but its irradiance is pi x 3e38 = 9.4e38.
    flat_exr(&dir.join("huge.exr"), 64, 32, 3e38);
    for format in ["hdr", "exr"] {
        let out = format!("ibl-{format}");
        bake_ibl(&dir, "huge.exr", &out, format).fails_with(&[
            "irradiance_px",
            "beyond f32's range",
            "scale the environment down",
        ]);
        let written = dir.join(&out).exists();
        assert!(!written, "{format}: a bake that fails writes nothing");
    }
    // A sky of 1e38 has an irradiance f32 holds (3.1e38) but RGBE does not (largest 1.7e38);
    // in EXR it is the irradiance of a sky of 1, times 1e38.
    flat_exr(&dir.join("bright.exr"), 64, 32, 1e38);
    flat_exr(&dir.join("one.exr"), 64, 32, 1.0);
    bake_ibl(&dir, "bright.exr", "b-hdr", "hdr").fails_with(&[
        "irradiance_px.hdr",
        "Radiance RGBE (.hdr)",
        "3.14",
    ]);
    bake_ibl(&dir, "bright.exr", "b-exr", "exr").succeeds();
    bake_ibl(&dir, "one.exr", "one-exr", "exr").succeeds();
    for file in [
        "irradiance_py.exr",
        "irradiance_nx.exr",
        "specular_m1_pz.exr",
    ] {
        let (w, h, bright) = read_exr(&dir.join("b-exr").join(file));
        let (_, _, unit) = read_exr(&dir.join("one-exr").join(file));
        assert!(w > 0 && w == h && bright.len() == unit.len(), "{file}");
        for (b, u) in bright.iter().zip(&unit) {
            let rel = (f64::from(*b) / (f64::from(*u) * 1e38) - 1.0).abs();
            assert!(
                rel < 1e-5,
                "{file}: {b:e} for the sky of 1e38, {u} for the sky of 1"
            );
        }
    }
}

/// Width, height and the red channel of an RGB float EXR (the bakes' own reader).
fn read_exr(path: &Path) -> (usize, usize, Vec<f32>) {
    use shadeloom_assets::env::{NonFinitePolicy, decode_rgb};
    let bytes = std::fs::read(path).expect("read exr");
    let image = decode_rgb(&bytes, "exr", NonFinitePolicy::Reject).expect("decode exr");
    let red = image.texels.iter().map(|t| t[0]).collect();
    (image.width, image.height, red)
}

/// A Radiance `.hdr` of `width` x `height` in flat (not run-length) scanlines, a gradient.
fn flat_hdr(path: &Path, width: usize, height: usize) {
    let mut bytes =
        format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {height} +X {width}\n").into_bytes();
    let row: Vec<u8> = (0..width)
        .flat_map(|x| [(x % 200 + 40) as u8, (x % 180 + 50) as u8, 90, 128])
        .collect();
    for _ in 0..height {
        bytes.extend_from_slice(&row);
    }
    std::fs::write(path, bytes).expect("write hdr");
}

/// Peak resident memory allowed to the environment render of this 4096 x 2048 source (one
/// RGBA float copy of it is 128 MiB). Measured here with `/usr/bin/time -f %M` (lavapipe, 2
/// cores): 411-442 MiB with the binary's mimalloc (361 MiB with glibc's malloc); with a 16 x 8
/// source, 173 MiB (117 MiB). Before the copies were removed (the source decoded into an image
/// and copied, cloned for the irradiance, cloned again for the specular pyramid, and an
/// equirect texture the material never reads copied three times on its way to the GPU) the
/// address space it needed grew by 0.5-0.6 GB over today's: one more full-size float copy
/// goes over this bound. Resident memory, not address space: an allocator's reserved arenas
/// (mimalloc reserves 1 GiB) are not memory used, and capping them made this test fail with
/// "Not enough memory left" from the Vulkan driver instead of measuring the render.
const ENV_PEAK_RSS: u64 = 560 << 20;

#[test]
fn rendering_a_large_environment_stays_within_a_memory_bound() {
    let dir = scratch("big-env");
    flat_hdr(&dir.join("big.hdr"), 4096, 2048);
    let material = crate::hostile::asset("../examples/materials/ibl.ron");
    std::fs::copy(&material, dir.join("ibl.ron")).expect("copy material");
    let mut cmd = Command::new("timeout");
    cmd.args(["300", env!("CARGO_BIN_EXE_shadeloom")])
        .args(["render", "ibl.ron", "--env", "big.hdr", "--size", "16x16"])
        .args(["-o", "o.png"])
        .current_dir(&dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped());
    let (status, peak, stderr) = run_measuring_peak(cmd);
    assert_eq!(status, Some(0), "stderr:\n{stderr}");
    assert!(dir.join("o.png").exists());
    assert!(
        peak <= ENV_PEAK_RSS,
        "the render peaked at {} MiB resident, over the bound of {} MiB",
        peak >> 20,
        ENV_PEAK_RSS >> 20
    );
}

/// Runs `cmd` and reaps it with `wait4`, which returns the peak resident set of the child and
/// of the children it reaped (`timeout`'s one), not of the other tests' children as
/// `getrusage(RUSAGE_CHILDREN)` would: exit code, peak bytes, standard error.
// The child is reaped by `wait4` below, which clippy cannot see.
#[allow(clippy::zombie_processes)]
fn run_measuring_peak(mut cmd: Command) -> (Option<i32>, u64, String) {
    use std::io::Read;
    let mut child = cmd.spawn().expect("run shadeloom");
    let mut stderr = String::new();
    if let Some(mut pipe) = child.stderr.take() {
        pipe.read_to_string(&mut stderr).expect("read stderr");
    }
    let pid = libc::pid_t::try_from(child.id()).expect("pid");
    let mut status = 0;
    // SAFETY: a zeroed rusage is a valid value of the plain C struct wait4 fills in.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: pid is our unreaped child; status and usage are valid for writes.
    let reaped = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(reaped, pid, "wait4: {}", std::io::Error::last_os_error());
    let code = libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status));
    // ru_maxrss is in KiB on Linux.
    (
        code,
        u64::try_from(usage.ru_maxrss).unwrap_or(0) << 10,
        stderr,
    )
}

/// An open box: a floor of four triangles around a centre vertex and four walls, 9 vertices,
/// every coordinate times `scale`; OBJ without normals (bake-ao computes them).
fn open_box(scale: f64) -> String {
    let v = [
        [-1.0, 0.0, -1.0],
        [1.0, 0.0, -1.0],
        [1.0, 0.0, 1.0],
        [-1.0, 0.0, 1.0],
        [-1.0, 0.3, -1.0],
        [1.0, 0.3, -1.0],
        [1.0, 0.3, 1.0],
        [-1.0, 0.3, 1.0],
        [0.0, 0.0, 0.0],
    ];
    let mut text = String::new();
    for p in v {
        let [x, y, z] = p.map(|c: f64| c * scale);
        text += &format!("v {x:e} {y:e} {z:e}\n");
    }
    let mut faces = vec![[9, 4, 3], [9, 3, 2], [9, 2, 1], [9, 1, 4]];
    for [a, b, c, d] in [[1, 2, 6, 5], [2, 3, 7, 6], [3, 4, 8, 7], [4, 1, 5, 8]] {
        faces.extend([[a, b, c], [a, c, d]]);
    }
    for [a, b, c] in faces {
        text += &format!("f {a} {b} {c}\n");
    }
    text
}

#[test]
fn bake_ao_of_a_box_is_the_same_at_every_scale() {
    let dir = scratch("ao-scale");
    let bake = |scale: f64| -> Vec<f64> {
        let name = format!("box_{scale:e}");
        write(&dir, &format!("{name}.obj"), open_box(scale));
        let out = format!("{name}.json");
        shadeloom(
            &dir,
            &["bake-ao", &format!("{name}.obj"), "-o", &out],
            false,
        )
        .succeeds();
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.join(&out)).expect("json")).expect("parse");
        json["ao"]
            .as_array()
            .expect("ao")
            .iter()
            .map(|v| v.as_f64().expect("number"))
            .collect()
    };
    let unit = bake(1.0);
    assert_eq!(unit.len(), 9);
    // In first-use order: the floor's centre sees the sky over low walls, its corners are in
    // two creases.
    assert!(unit[0] > 0.8 && unit[1] < 0.5, "{unit:?}");
    for scale in [1e10, 1e19, 1e-20] {
        let got = bake(scale);
        for (i, (a, b)) in got.iter().zip(&unit).enumerate() {
            assert!(
                (a - b).abs() < 0.02,
                "scale {scale:e}, vertex {i}: AO {a} vs {b} at unit size ({got:?})"
            );
        }
    }
}
