//! `shadeloom bake-sh`, `bake-ibl` and `bake-ao`: precomputation from real data, on top of
//! `shadeloom_techniques::precompute` (conventions documented there and in
//! `precompute::sh::SH_CONVENTION`).
//!
//! Outputs:
//! * `bake-sh ENV --json`: one JSON object on stdout,
//!   `{"order": N, "convention": "...", "coefficients": [[r, g, b], ...]}` (radiance coefficients,
//!   order L00, L1-1, L10, L11, L2-2, L2-1, L20, L21, L22, then band 3). `-o FILE.ron` writes the
//!   `sh-eval` node's parameters, `{ "coefficients": [[r, g, b, 0.0], ...] }` (9 vec4, rgb in
//!   xyz; band 3 dropped, missing bands zero). Diagnostics go to stderr.
//! * `bake-ibl ENV -o DIR`: `irradiance_{px,nx,py,ny,pz,nz}.hdr` (cosine convolution, see
//!   `precompute::irradiance::irradiance_cube`), `specular_m{k}_{face}.hdr` (Phong-lobe mip chain), and
//!   `manifest.json` listing sizes, roughness / exponent per mip, sample counts, measured errors
//!   and the SH9 coefficients. `--format exr` writes OpenEXR instead of Radiance HDR.
//! * `bake-ao MESH.obj -o OUT`: per-vertex cosine-weighted accessibility (1 = open). By the
//!   extension of OUT: `.obj` = the mesh with the AO as vertex colours (`v x y z a a a`, read by
//!   Blender, MeshLab and `tobj`), normals and faces; `.json` = `{"vertex_count", "samples",
//!   "positions": [[x, y, z], ...], "ao": [...]}`; `.csv` = `index,x,y,z,ao` per vertex. The
//!   vertex order is the OBJ loader's (`tobj`: order of first use by a face, unreferenced
//!   vertices dropped), hence the positions in every format.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::input::{self, InputArgs};
use clap::{Args, ValueEnum};
use serde_json::json;
use shadeloom_assets::MeshData;
use shadeloom_assets::env::{
    CubeFace, EquirectImage, LoadedEnv, check_cube_faces, load_equirect, write_cube_faces,
};
use shadeloom_techniques::precompute::ao::{AoOptions, bake_vertex_ao};
use shadeloom_techniques::precompute::irradiance::irradiance_cube_extracted;
use shadeloom_techniques::precompute::lights::{ExtractedLight, LightOptions, extract_lights};
use shadeloom_techniques::precompute::lights_fit::LitSh;
use shadeloom_techniques::precompute::prefilter::{PrefilterOptions, prefilter_specular_extracted};
use shadeloom_techniques::precompute::sh::{
    SH_CONVENTION, ShCoefficients, Window, WindowMode, choose_window, project_equirect,
};

mod bevy_layout;
pub mod ggx;
mod lights;

type BoxError = Box<dyn std::error::Error>;

/// Window choice on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum WindowArg {
    None,
    Hann,
    Lanczos,
    Auto,
}

impl From<WindowArg> for WindowMode {
    fn from(w: WindowArg) -> Self {
        match w {
            WindowArg::None => WindowMode::None,
            WindowArg::Hann => WindowMode::Hann,
            WindowArg::Lanczos => WindowMode::Lanczos,
            WindowArg::Auto => WindowMode::Auto,
        }
    }
}

#[derive(Debug, Args)]
pub struct BakeShArgs {
    /// Equirect environment, .hdr or .exr, twice as wide as high.
    pub env: PathBuf,
    /// Highest SH band (0..=3); 2 gives the 9 coefficients of Ramamoorthi-Hanrahan.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(0..=3))]
    pub order: u8,
    /// De-ringing window applied to the radiance coefficients: none, hann / lanczos (width =
    /// order + 1 bands unless --window-width), or auto (the mildest window that makes the
    /// irradiance non-negative everywhere).
    #[arg(long, value_enum, default_value_t = WindowArg::None)]
    pub window: WindowArg,
    /// Width in bands for --window hann / lanczos.
    #[arg(long)]
    pub window_width: Option<f64>,
    /// Print one JSON object to stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the sh-eval node's parameters as RON.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Take up to N dominant lights (the sun) out, fit the residual SH and the lights to the
    /// brute-force irradiance (free slots become fitted lobes); writes the residual SH plus the
    /// lights (the sh-lights node's parameters), see `bake/lights.rs`.
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=6))]
    pub extract_lights: Option<u8>,
    #[command(flatten)]
    pub input: InputArgs,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ImageFormat {
    Hdr,
    Exr,
}

impl ImageFormat {
    fn ext(self) -> &'static str {
        match self {
            ImageFormat::Hdr => "hdr",
            ImageFormat::Exr => "exr",
        }
    }
}

#[derive(Debug, Args)]
pub struct BakeIblArgs {
    /// Equirect environment, .hdr or .exr.
    pub env: PathBuf,
    /// Output directory (created if missing).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Face size of the irradiance cube.
    #[arg(long, default_value_t = 32)]
    pub irradiance_size: usize,
    /// Face size of specular mip 0.
    #[arg(long, default_value_t = 128)]
    pub specular_size: usize,
    /// Number of specular mips (roughness 0..1).
    #[arg(long, default_value_t = 6)]
    pub levels: usize,
    /// Lobe samples per specular texel.
    #[arg(long, default_value_t = 512)]
    pub samples: u32,
    /// Probe texels per mip checked against the brute-force convolution.
    #[arg(long, default_value_t = 24)]
    pub error_probes: usize,
    #[arg(long, value_enum, default_value_t = ImageFormat::Hdr)]
    pub format: ImageFormat,
    /// `--lobe ggx` and its options (`bake/ggx.rs`).
    #[command(flatten)]
    pub lobe: ggx::LobeArgs,
    #[command(flatten)]
    pub input: InputArgs,
}

#[derive(Debug, Args)]
pub struct BakeAoArgs {
    /// Triangle mesh (.obj, .gltf or .glb). Normals are computed when the file has none.
    pub mesh: PathBuf,
    /// Output: .obj (AO as vertex colours), .json or .csv.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Rays per vertex.
    #[arg(long, default_value_t = 256)]
    pub samples: u32,
    /// Ignore occluders farther than this (default: unlimited).
    #[arg(long, allow_negative_numbers = true)]
    pub max_distance: Option<f32>,
    /// Seed of the sample rotations.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub input: InputArgs,
}

/// Largest `--samples` / `--error-probes` and mip count the bakes accept (far above useful).
const MAX_SAMPLES: u32 = 1 << 16;
const MAX_PROBES: usize = 4096;
const MAX_LEVELS: usize = 16;

fn load_env(path: &Path, input: &InputArgs) -> Result<EquirectImage, BoxError> {
    // Float RGB as the loader keeps it; header checked before anything is decoded.
    input::check_image_file(path, &input.limits(), 12)?;
    let LoadedEnv { image, report } = load_equirect(path)?;
    if !report.is_clean() {
        eprintln!("warning: {}: {report}", path.display());
    }
    Ok(image)
}

/// The projected (and windowed) coefficients and the window used.
#[cfg(test)]
pub fn bake_sh(args: &BakeShArgs) -> Result<(ShCoefficients, Window), BoxError> {
    bake_sh_lit(args).map(|(sh, window, _)| (sh, window))
}

/// [`bake_sh`] of the residual after `--extract-lights`, with the lights (none without it).
pub fn bake_sh_lit(
    args: &BakeShArgs,
) -> Result<(ShCoefficients, Window, Vec<ExtractedLight>), BoxError> {
    let env = load_env(&args.env, &args.input)?;
    let (sh, lights) = match args.extract_lights {
        Some(n) => {
            let opts = LightOptions {
                max_lights: n.into(),
                ..LightOptions::default()
            };
            let lit = LitSh::bake_order(&env, &opts, args.order as usize)?;
            (lit.sh, lit.lights)
        }
        None => (project_equirect(&env, args.order as usize)?, Vec::new()),
    };
    let window = match (args.window, args.window_width) {
        (WindowArg::Hann, Some(w)) => Window::hann(w)?,
        (WindowArg::Lanczos, Some(w)) => Window::lanczos(w)?,
        (_, Some(_)) => return Err("--window-width needs --window hann or lanczos".into()),
        (mode, None) => choose_window(&sh, mode.into()),
    };
    Ok((sh.windowed(window), window, lights))
}

/// The `--json` object.
pub fn sh_json(sh: &ShCoefficients) -> serde_json::Value {
    json!({
        "order": sh.order(),
        "convention": SH_CONVENTION,
        "coefficients": sh.coeffs(),
    })
}

/// [`sh_json`] as one line of text with the keys in the documented order (serde_json's map
/// would sort them).
pub fn sh_json_text(sh: &ShCoefficients) -> Result<String, serde_json::Error> {
    Ok(format!(
        "{{\"order\": {}, \"convention\": {}, \"coefficients\": {}}}",
        sh.order(),
        serde_json::to_string(SH_CONVENTION)?,
        serde_json::to_string(sh.coeffs())?
    ))
}

/// RON for the sh-eval node's params: 9 vec4 with rgb in xyz.
pub fn sh_ron(sh: &ShCoefficients, source: &Path, window: Window) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "// shadeloom bake-sh {} (order {}, window {}): radiance SH, rgb in xyz.",
        source.display(),
        sh.order(),
        window.describe()
    );
    let _ = writeln!(out, "// Convention: {SH_CONVENTION}");
    out.push_str("{\n    \"coefficients\": [\n");
    const NAMES: [&str; 9] = [
        "L00", "L1-1", "L10", "L11", "L2-2", "L2-1", "L20", "L21", "L22",
    ];
    for (c, name) in sh.sh9().iter().zip(NAMES) {
        let _ = writeln!(
            out,
            "        [{:?}, {:?}, {:?}, 0.0], // {name}",
            c.x, c.y, c.z
        );
    }
    out.push_str("    ],\n}\n");
    out
}

pub fn run_bake_sh(args: BakeShArgs) -> Result<(), BoxError> {
    if let Some(out) = &args.output {
        input::check_outputs(&[&args.env], &[out])?;
    }
    let (sh, window, lights) = bake_sh_lit(&args)?;
    if !sh.sh9().iter().all(|c| c.is_finite())
        || sh.coeffs().iter().flatten().any(|c| !c.is_finite())
    {
        return Err(format!(
            "{}: the SH coefficients overflow (radiance too large for f32 sums); scale the image down",
            args.env.display()
        )
        .into());
    }
    if window != Window::None {
        eprintln!("window: {}", window.describe());
    }
    let (min, at) = sh.min_irradiance();
    // With lights the SH alone is no irradiance (a fitted residual may dip below 0 where the
    // lights make up for it), and a window would undo the fit.
    if min < 0.0 && lights.is_empty() {
        eprintln!(
            "note: the irradiance of these coefficients goes negative ({min:.4} at normal {at:.3}); \
             --window auto removes that"
        );
    }
    if let Some(path) = &args.output {
        let mut ron = sh_ron(&sh, &args.env, window);
        if args.extract_lights.is_some() {
            ron = lights::ron_with_lights(&ron, &lights);
        }
        input::write_atomic(path, ron.as_bytes())?;
    }
    if args.json {
        let mut stdout = std::io::stdout().lock();
        let mut text = sh_json_text(&sh)?;
        if args.extract_lights.is_some() {
            text = lights::json_with_lights(&text, &lights)?;
        }
        writeln!(stdout, "{text}")?;
    } else if args.output.is_none() {
        println!(
            "{} order {} ({})",
            args.env.display(),
            sh.order(),
            window.describe()
        );
        for (i, c) in sh.coeffs().iter().enumerate() {
            let l = (i as f64).sqrt() as i64;
            let m = i as i64 - l * l - l;
            println!("L{l}{m:<3} {:>12.6} {:>12.6} {:>12.6}", c[0], c[1], c[2]);
        }
    }
    Ok(())
}

fn nullable(v: f32) -> serde_json::Value {
    if v.is_finite() {
        json!(v)
    } else {
        serde_json::Value::Null
    }
}

pub fn run_bake_ibl(args: BakeIblArgs) -> Result<(), BoxError> {
    if args.lobe.lobe == ggx::Lobe::Ggx {
        return ggx::run(args);
    }
    if !(1..=1024).contains(&args.irradiance_size) {
        return Err(
            "--irradiance-size must be in 1..=1024 (small maps suffice: 32 is plenty)".into(),
        );
    }
    // Every option is checked before anything is written.
    input::in_range("--specular-size", args.specular_size, 1, 4096)?;
    input::in_range("--levels", args.levels, 1, MAX_LEVELS)?;
    input::in_range("--samples", args.samples, 1, MAX_SAMPLES)?;
    input::in_range("--error-probes", args.error_probes, 0, MAX_PROBES)?;
    let ext = args.format.ext();
    let mut planned = vec![args.output.join("manifest.json")];
    for face in CubeFace::ALL {
        planned.push(
            args.output
                .join(format!("irradiance_{}.{ext}", face.suffix())),
        );
        for mip in 0..args.levels {
            planned.push(
                args.output
                    .join(format!("specular_m{mip}_{}.{ext}", face.suffix())),
            );
        }
    }
    let planned: Vec<&Path> = planned.iter().map(PathBuf::as_path).collect();
    input::check_outputs(&[&args.env], &planned)?;
    let env = load_env(&args.env, &args.input)?;
    let start = std::time::Instant::now();
    // The suns are taken out once, for both bakes: integrated exactly, the rest convolved from
    // a source halved to at most 4 x size wide (irradiance) or filtered through a cube
    // pyramid (specular): bounded time whatever the input's size.
    let extraction = extract_lights(&env, &LightOptions::compact());
    let irradiance =
        irradiance_cube_extracted(&env, &extraction, args.irradiance_size.max(1), true);
    // A value the files cannot hold (a finite sky of 3e38 has irradiance pi x 3e38, beyond
    // f32) fails the bake before anything is written.
    check_cube_faces(&irradiance, &args.output, "irradiance", ext)?;
    let irradiance_seconds = start.elapsed().as_secs_f64();

    let start = std::time::Instant::now();
    let opts = PrefilterOptions {
        base_size: args.specular_size,
        levels: args.levels,
        samples: args.samples,
        error_probes: args.error_probes,
        progress: true,
    };
    let pre = prefilter_specular_extracted(&env, &extraction, &opts)?;
    drop(extraction);
    for level in &pre.levels {
        let stem = format!("specular_m{}", level.mip);
        check_cube_faces(&level.cube, &args.output, &stem, ext)?;
    }
    std::fs::create_dir_all(&args.output)
        .map_err(|e| format!("cannot create {}: {e}", args.output.display()))?;
    let irradiance_files = write_cube_faces(&irradiance, &args.output, "irradiance", ext)?;
    let mut levels = Vec::new();
    for level in &pre.levels {
        let files = write_cube_faces(
            &level.cube,
            &args.output,
            &format!("specular_m{}", level.mip),
            ext,
        )?;
        levels.push(json!({
            "mip": level.mip,
            "size": level.size,
            "roughness": level.roughness,
            "phong_exponent": nullable(level.exponent),
            "samples": level.samples,
            "summed": level.summed,
            "error": level.error.map(|e| json!({
                "probes": e.probes,
                "mean_rel": e.mean_rel,
                "max_rel": e.max_rel,
            })),
            "files": files,
        }));
    }
    let specular_seconds = start.elapsed().as_secs_f64();
    let sh = project_equirect(&env, 2)?;
    let manifest = json!({
        "source": args.env.display().to_string(),
        "source_size": [env.width(), env.height()],
        "face_order": CubeFace::ALL.map(|f| f.name()),
        "cube_convention": "SPEC table (OpenGL/Vulkan/WebGPU): +X: s=-z t=-y, -X: s=+z t=-y, \
            +Y: s=+x t=+z, -Y: s=+x t=-z, +Z: s=+x t=-y, -Z: s=-x t=-y; t=0 is the first row",
        "irradiance": {
            "size": irradiance.size(),
            "method": "cosine convolution: suns taken out and integrated texel by texel, the rest \
                from the source halved to <= 4 x size wide (a fraction of a percent off the full \
                brute force); E = pi for radiance 1",
            "seconds": irradiance_seconds,
            "files": irradiance_files,
        },
        "specular": {
            "lobe": "normalised Phong (n+1)/(2 pi) max(0, R.w)^n; mip 0 is the mirror",
            "roughness_mapping": "roughness r = mip/(levels-1), alpha = r^2, n = 2/alpha^2 - 2",
            "sampling": "summed over the texels of a box-filtered cube level inside the lobe's \
                cap (lobe above 2^-24 of its peak) where the sample budget (4 texels per sample) \
                allows a level no coarser than the lobe's half-maximum angle (summed: true, \
                samples = the texels in the cap); else importance sampled (Hammersley), \
                filtered through a source mip pyramid (a cube's, or the equirect's for a lobe \
                the cube cannot resolve); lights taken out and summed exactly",
            "seconds": specular_seconds,
            "levels": levels,
        },
        "sh9": sh_json(&sh),
    });
    let path = args.output.join("manifest.json");
    input::write_atomic(&path, serde_json::to_string_pretty(&manifest)?.as_bytes())?;
    eprintln!(
        "wrote {} (irradiance {:.2} s, specular {:.2} s)",
        args.output.display(),
        irradiance_seconds,
        specular_seconds
    );
    Ok(())
}

fn write_ao(path: &Path, mesh: &MeshData, ao: &[f32], samples: u32) -> Result<(), BoxError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let mut out = String::new();
    match ext.as_deref() {
        Some("obj") => {
            let _ = writeln!(
                out,
                "# shadeloom bake-ao: cosine-weighted accessibility (1 = open) as vertex colour, {samples} rays/vertex"
            );
            for (p, a) in mesh.positions.iter().zip(ao) {
                let _ = writeln!(out, "v {} {} {} {a} {a} {a}", p[0], p[1], p[2]);
            }
            for n in mesh.normals.iter().flatten() {
                let _ = writeln!(out, "vn {} {} {}", n[0], n[1], n[2]);
            }
            for t in mesh.indices.chunks_exact(3) {
                let (a, b, c) = (t[0] + 1, t[1] + 1, t[2] + 1);
                let _ = writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}");
            }
        }
        Some("json") => {
            let positions = &mesh.positions;
            out = serde_json::to_string(&json!({
                "vertex_count": mesh.positions.len(),
                "samples": samples,
                "convention": "cosine-weighted hemisphere accessibility per vertex, 1 = unoccluded; \
                    vertices in the order the OBJ loader emits them (first use by a face; \
                    unreferenced vertices dropped), with their positions",
                "positions": positions,
                "ao": ao,
            }))?;
        }
        Some("csv") => {
            out.push_str("index,x,y,z,ao\n");
            for (i, (p, a)) in mesh.positions.iter().zip(ao).enumerate() {
                let _ = writeln!(out, "{i},{},{},{},{a}", p[0], p[1], p[2]);
            }
        }
        _ => return Err(format!("{}: use a .obj, .json or .csv output", path.display()).into()),
    }
    input::write_atomic(path, out.as_bytes())
}

pub fn run_bake_ao(args: BakeAoArgs) -> Result<(), BoxError> {
    input::in_range("--samples", args.samples, 1, MAX_SAMPLES)?;
    if let Some(d) = args.max_distance {
        input::positive_finite("--max-distance", d)?;
    }
    input::check_outputs(&[&args.mesh], &[&args.output])?;
    let limits = args.input.limits();
    let ext = args
        .mesh
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let mesh = if matches!(ext.as_deref(), Some("gltf" | "glb")) {
        // The renderer's loader reads glTF (node transforms applied, normals generated).
        let roots = args.input.roots(&args.mesh);
        MeshData::load_with(&args.mesh, &limits, &roots)?
    } else {
        MeshData::load_obj_with(&args.mesh, &limits)?
    };
    let opts = AoOptions {
        samples: args.samples,
        max_distance: args.max_distance.unwrap_or(f32::INFINITY),
        seed: args.seed,
        progress: true,
        ..AoOptions::default()
    };
    let ao = bake_vertex_ao(&mesh, &opts)?;
    write_ao(&args.output, &mesh, &ao.values, args.samples)?;
    eprintln!(
        "{}: {} vertices, {} rays in {:.2} s ({:.1} M rays/s), mean AO {:.3}",
        args.mesh.display(),
        mesh.positions.len(),
        ao.rays,
        ao.seconds,
        ao.rays_per_second() / 1e6,
        ao.values.iter().map(|&v| v as f64).sum::<f64>() / ao.values.len().max(1) as f64
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn asset(rel: &str) -> PathBuf {
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets")).join(rel)
    }

    fn tmp(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("shadeloom-bake-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("tmp dir");
        dir
    }

    fn sh_args(window: WindowArg) -> BakeShArgs {
        BakeShArgs {
            env: asset("hdri/sunrise_256x128.hdr"),
            order: 2,
            window,
            window_width: None,
            json: true,
            output: None,
            extract_lights: None,
            input: InputArgs::default(),
        }
    }

    #[test]
    fn bake_sh_json_has_the_documented_shape() {
        let (sh, window) = bake_sh(&sh_args(WindowArg::None)).expect("bake");
        assert_eq!(window, Window::None);
        let text = sh_json_text(&sh).expect("json");
        assert!(
            text.starts_with("{\"order\": 2, \"convention\": \""),
            "{text}"
        );
        let v: serde_json::Value = serde_json::from_str(&text).expect("valid json");
        // serde_json's default float parser may be 1 ulp off; compare numerically.
        let reference = sh_json(&sh);
        for (a, b) in v["coefficients"]
            .as_array()
            .expect("array")
            .iter()
            .flat_map(|rgb| rgb.as_array().expect("rgb"))
            .zip(
                reference["coefficients"]
                    .as_array()
                    .expect("array")
                    .iter()
                    .flat_map(|rgb| rgb.as_array().expect("rgb")),
            )
        {
            let (a, b) = (a.as_f64().expect("number"), b.as_f64().expect("number"));
            assert!((a - b).abs() <= 1e-14 * b.abs(), "{a} vs {b}");
        }
        let obj = v.as_object().expect("object");
        assert_eq!(obj.len(), 3);
        assert_eq!(v["order"], 2);
        assert!(v["convention"].as_str().is_some_and(|s| s.contains("Y-up")));
        let c = v["coefficients"].as_array().expect("array");
        assert_eq!(c.len(), 9);
        assert!(
            c.iter()
                .all(|rgb| rgb.as_array().is_some_and(|a| a.len() == 3))
        );
        // L00 of a real sky is positive in every channel.
        assert!(
            c[0].as_array()
                .expect("rgb")
                .iter()
                .all(|x| x.as_f64().is_some_and(|x| x > 0.0))
        );
        // Sunrise rings negative unwindowed; auto fixes it.
        assert!(sh.min_irradiance().0 < 0.0);
        let (auto, w) = bake_sh(&sh_args(WindowArg::Auto)).expect("bake");
        assert!(w != Window::None && auto.min_irradiance().0 >= 0.0);
        run_bake_sh(sh_args(WindowArg::Hann)).expect("run");
        let bad = BakeShArgs {
            window_width: Some(3.0),
            ..sh_args(WindowArg::Auto)
        };
        assert!(bake_sh(&bad).is_err());
        let missing = BakeShArgs {
            env: asset("hdri/missing.hdr"),
            ..sh_args(WindowArg::None)
        };
        assert!(run_bake_sh(missing).is_err());
    }

    #[test]
    fn bake_sh_writes_ron_with_nine_vec4() {
        let dir = tmp("ron");
        let path = dir.join("sh.ron");
        let args = BakeShArgs {
            env: asset("hdri/studio.exr"),
            order: 3,
            json: false,
            output: Some(path.clone()),
            ..sh_args(WindowArg::None)
        };
        run_bake_sh(args).expect("run");
        let text = std::fs::read_to_string(&path).expect("ron");
        assert!(text.contains("\"coefficients\""));
        let rows: Vec<&str> = text
            .lines()
            .filter(|l| l.trim_start().starts_with('['))
            .collect();
        assert_eq!(rows.len(), 9, "{text}");
        for row in rows {
            let body = row.trim().split("//").next().expect("row");
            let nums: Vec<f32> = body
                .trim()
                .trim_end_matches(',')
                .trim_start_matches('[')
                .trim_end_matches(']')
                .split(',')
                .map(|s| s.trim().parse::<f32>().expect("number"))
                .collect();
            assert_eq!(nums.len(), 4, "{row}");
            assert_eq!(nums[3], 0.0);
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn bake_sh_ron_loads_as_sh_eval_params() {
        let (sh, window) = bake_sh(&sh_args(WindowArg::Auto)).expect("bake");
        let params = sh_ron(&sh, Path::new("sunrise_256x128.hdr"), window);
        let text = format!(
            r#"Material(
    name: "baked sh",
    uniforms: {{ "albedo": (type: "vec3", default: [1.0, 1.0, 1.0]) }},
    nodes: {{
        "sh": (kind: "sh-eval", options: {{ "order": 2 }}, params: {params}),
        "lit": (
            kind: "math",
            options: {{ "op": "multiply", "type": "vec3" }},
            inputs: {{ "a": "albedo", "b": ("sh", "color") }},
        ),
    }},
    outputs: {{ "color": "lit" }},
)"#
        );
        let mut registry = shadeloom_core::Registry::with_std();
        shadeloom_techniques::register(&mut registry);
        let graph = match shadeloom_core::material::load_str(&text, "baked.ron", &registry) {
            Ok(g) => g,
            Err(e) => panic!("baked RON does not load as sh-eval params: {e}\n{text}"),
        };
        // Compiling type-checks the parameter against the node's array<vec4<f32>, 9>.
        if let Err(e) = shadeloom_core::compile(&graph, &shadeloom_core::SceneInfo::default()) {
            panic!("material with baked SH does not compile: {e}");
        }
    }

    #[test]
    fn bake_ibl_writes_faces_and_manifest() {
        let dir = tmp("ibl");
        run_bake_ibl(BakeIblArgs {
            env: asset("hdri/courtyard_256x128.hdr"),
            output: dir.clone(),
            irradiance_size: 4,
            specular_size: 8,
            levels: 3,
            samples: 32,
            error_probes: 4,
            format: ImageFormat::Hdr,
            lobe: Default::default(),
            input: InputArgs::default(),
        })
        .expect("bake");
        let manifest: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("manifest.json")).expect("manifest"),
        )
        .expect("json");
        let levels = manifest["specular"]["levels"].as_array().expect("levels");
        assert_eq!(levels.len(), 3);
        assert!(levels[0]["phong_exponent"].is_null());
        assert_eq!(levels[2]["phong_exponent"], 0.0);
        assert!(levels[1]["error"]["mean_rel"].as_f64().is_some());
        for face in ["px", "nx", "py", "ny", "pz", "nz"] {
            let irr = load_irradiance_face(&dir.join(format!("irradiance_{face}.hdr")));
            assert_eq!(irr.0, 4);
            assert!(irr.1 > 0.0);
            assert!(dir.join(format!("specular_m2_{face}.hdr")).exists());
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    fn load_irradiance_face(path: &Path) -> (usize, f32) {
        let bytes = std::fs::read(path).expect("face");
        let img = shadeloom_assets::env::decode_rgb(
            &bytes,
            "face",
            shadeloom_assets::env::NonFinitePolicy::Reject,
        )
        .expect("decodes");
        (
            img.width,
            img.texels
                .iter()
                .map(|t| t[1])
                .fold(f32::INFINITY, f32::min),
        )
    }

    #[test]
    fn bake_ao_reads_gltf() {
        // One triangle in a data-URI buffer, read through the renderer's glTF loader.
        let dir = tmp("ao-gltf");
        let gltf = r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
            "nodes":[{"mesh":0}],
            "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
            "buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
            "bufferViews":[{"buffer":0,"byteLength":36}],
            "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}]}"#;
        let mesh = dir.join("tri.gltf");
        std::fs::write(&mesh, gltf).expect("write gltf");
        let out = dir.join("tri_ao.json");
        run_bake_ao(BakeAoArgs {
            mesh,
            output: out.clone(),
            samples: 32,
            max_distance: None,
            seed: 1,
            input: InputArgs::default(),
        })
        .expect("bake");
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).expect("json")).expect("parse");
        let ao = json["ao"].as_array().expect("ao");
        // A lone triangle occludes nothing: every vertex is fully open.
        assert_eq!(ao.len(), 3);
        assert!(ao.iter().all(|v| v.as_f64() == Some(1.0)), "{ao:?}");
    }

    #[test]
    fn bake_ao_writes_obj_json_and_csv_for_the_bunny() {
        let dir = tmp("ao");
        for ext in ["obj", "json", "csv"] {
            let out = dir.join(format!("bunny_ao.{ext}"));
            run_bake_ao(BakeAoArgs {
                mesh: asset("meshes/bunny.obj"),
                output: out.clone(),
                samples: 16,
                max_distance: None,
                seed: 1,
                input: InputArgs::default(),
            })
            .expect("bake");
            assert!(out.exists());
        }
        // The OBJ reads back with the AO as vertex colours.
        assert_eq!(reload_coloured_obj(&dir.join("bunny_ao.obj")), 1839);
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("bunny_ao.json")).expect("json"),
        )
        .expect("parse");
        let ao = json["ao"].as_array().expect("ao");
        assert_eq!(ao.len(), 1839);
        assert_eq!(json["positions"].as_array().expect("positions").len(), 1839);
        assert!(
            ao.iter()
                .all(|v| v.as_f64().is_some_and(|v| (0.0..=1.0).contains(&v)))
        );
        let csv = std::fs::read_to_string(dir.join("bunny_ao.csv")).expect("csv");
        assert_eq!(csv.lines().count(), 1840);
        assert!(
            run_bake_ao(BakeAoArgs {
                mesh: asset("meshes/bunny.obj"),
                output: dir.join("x.txt"),
                samples: 4,
                max_distance: None,
                seed: 1,
                input: InputArgs::default(),
            })
            .is_err()
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    /// Reloads an OBJ written by bake-ao with the library loader; checks every `v` line carries a
    /// colour in [0, 1] and returns the vertex count.
    fn reload_coloured_obj(path: &Path) -> usize {
        let mesh = MeshData::load_obj(path).expect("reload");
        assert!(mesh.vertex_normals().is_some());
        let text = std::fs::read_to_string(path).expect("obj");
        let mut coloured = 0;
        for line in text.lines().filter(|l| l.starts_with("v ")) {
            let f: Vec<f32> = line[2..]
                .split_whitespace()
                .map(|x| x.parse().expect("number"))
                .collect();
            assert_eq!(f.len(), 6, "{line}");
            assert!(f[3..].iter().all(|c| (0.0..=1.0).contains(c)) && f[3] == f[4] && f[4] == f[5]);
            coloured += 1;
        }
        assert_eq!(coloured, mesh.positions.len());
        mesh.positions.len()
    }
}
