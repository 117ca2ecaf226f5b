//! `bake-ibl --lobe ggx`: the `pbr` node's maps. Irradiance as for the Phong lobe; the
//! specular chain GGX-prefiltered (`shadeloom_techniques::precompute::ggx`, mip k at the
//! perceptual roughness `--mapping` gives: `linear` r = k / (levels - 1), the `pbr` node's and
//! Bevy's; `filament` cmgen's r (2 - r) = k / (levels - 1)); the split-sum DFG table `dfg.{ext}`
//! (R = A, G = B; texel (i, j) at N.V = i / (size - 1), roughness j / (size - 1)), and
//! `manifest.json`. Files: `irradiance_{face}`, `specular_m{k}_{face}`, `dfg`.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use serde_json::json;
use shadeloom_techniques::precompute::env::{CubeFace, write_cube_faces, write_rgb_image};
use shadeloom_techniques::precompute::ggx::{GgxOptions, RoughnessMapping, dfg_lut, prefilter_ggx};
use shadeloom_techniques::precompute::irradiance::irradiance_cube;

use super::{BakeIblArgs, BoxError, MAX_LEVELS, MAX_SAMPLES, load_env, sh_json};
use crate::input;
use shadeloom_techniques::precompute::sh::project_equirect;

/// The specular lobe of `bake-ibl`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum Lobe {
    /// The lecture's normalised Phong lobe.
    #[default]
    Phong,
    /// GGX (the `pbr` node's, glTF's), with the DFG table.
    Ggx,
}

/// The roughness of each GGX mip.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum MappingArg {
    #[default]
    Linear,
    Filament,
}

impl From<MappingArg> for RoughnessMapping {
    fn from(m: MappingArg) -> Self {
        match m {
            MappingArg::Linear => RoughnessMapping::Linear,
            MappingArg::Filament => RoughnessMapping::Filament,
        }
    }
}

/// The options `--lobe ggx` adds.
#[derive(Debug, Clone, Default, Args)]
pub struct LobeArgs {
    /// Specular lobe: phong (the lecture's) or ggx (glTF's, for the `pbr` node).
    #[arg(long, value_enum, default_value_t = Lobe::Phong)]
    pub lobe: Lobe,
    /// GGX: perceptual roughness per mip (linear: k/(levels-1); filament: cmgen's r(2-r)).
    #[arg(long, value_enum, default_value_t = MappingArg::Linear)]
    pub mapping: MappingArg,
    /// GGX: side of the DFG table (0: none).
    #[arg(long, default_value_t = 64)]
    pub dfg_size: usize,
    /// GGX: skip the irradiance cube (to time the specular chain alone).
    #[arg(long)]
    pub no_irradiance: bool,
}

pub fn run(args: BakeIblArgs) -> Result<(), BoxError> {
    input::in_range("--specular-size", args.specular_size, 1, 4096)?;
    input::in_range("--irradiance-size", args.irradiance_size, 1, 1024)?;
    input::in_range("--levels", args.levels, 1, MAX_LEVELS)?;
    input::in_range("--samples", args.samples, 1, MAX_SAMPLES)?;
    input::in_range("--dfg-size", args.lobe.dfg_size, 0, 1024)?;
    if args.lobe.dfg_size == 1 {
        return Err("--dfg-size must be 0 (none) or at least 2".into());
    }
    let ext = args.format.ext();
    let out = &args.output;
    let mut planned: Vec<PathBuf> = vec![out.join("manifest.json")];
    if args.lobe.dfg_size > 0 {
        planned.push(out.join(format!("dfg.{ext}")));
    }
    for face in CubeFace::ALL {
        if !args.lobe.no_irradiance {
            planned.push(out.join(format!("irradiance_{}.{ext}", face.suffix())));
        }
        for mip in 0..args.levels {
            planned.push(out.join(format!("specular_m{mip}_{}.{ext}", face.suffix())));
        }
    }
    let planned: Vec<&Path> = planned.iter().map(PathBuf::as_path).collect();
    input::check_outputs(&[&args.env], &planned)?;
    let env = load_env(&args.env, &args.input)?;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;

    let start = std::time::Instant::now();
    let irradiance = if args.lobe.no_irradiance {
        None
    } else {
        let cube = irradiance_cube(&env, args.irradiance_size, true);
        Some(write_cube_faces(&cube, out, "irradiance", ext)?)
    };
    let irradiance_seconds = start.elapsed().as_secs_f64();

    let start = std::time::Instant::now();
    let mapping = RoughnessMapping::from(args.lobe.mapping);
    let opts = GgxOptions {
        base_size: args.specular_size,
        levels: args.levels,
        samples: args.samples,
        mapping,
        ..GgxOptions::default()
    };
    let pre = prefilter_ggx(&env, &opts)?;
    let mut levels = Vec::new();
    for level in &pre.levels {
        let files = write_cube_faces(&level.cube, out, &format!("specular_m{}", level.mip), ext)?;
        levels.push(json!({
            "mip": level.mip,
            "size": level.size,
            "roughness": level.roughness,
            "samples": level.samples,
            "files": files,
        }));
    }
    let specular_seconds = start.elapsed().as_secs_f64();

    let start = std::time::Instant::now();
    let dfg = if args.lobe.dfg_size == 0 {
        None
    } else {
        let lut = dfg_lut(args.lobe.dfg_size, 512);
        let texels: Vec<[f32; 3]> = lut.texels.iter().map(|t| [t.x, t.y, 0.0]).collect();
        let file = format!("dfg.{ext}");
        write_rgb_image(out.join(&file), lut.width, lut.height, &texels)?;
        Some((file, lut.width))
    };
    let dfg_seconds = start.elapsed().as_secs_f64();

    let sh = project_equirect(&env, 2)?;
    let manifest = json!({
        "source": args.env.display().to_string(),
        "source_size": [env.width(), env.height()],
        "face_order": CubeFace::ALL.map(|f| f.name()),
        "irradiance": irradiance.map(|files| json!({
            "size": args.irradiance_size,
            "method": "cosine convolution (as --lobe phong); E = pi for radiance 1",
            "seconds": irradiance_seconds,
            "files": files,
        })),
        "specular": {
            "lobe": "GGX, split-sum LD: integral L D(h) N.l dl / integral D(h) N.l dl, N = V = R",
            "roughness_mapping": match mapping {
                RoughnessMapping::Linear => "perceptual roughness r = mip/(levels-1) (pbr node: lod = roughness * max_lod, max_lod = levels-1)",
                RoughnessMapping::Filament => "cmgen's: mip/(levels-1) = r (2 - r)",
            },
            "alpha": "r^2",
            "sampling": "GGX importance sampling (Hammersley), source mip from the sample's pdf (lod = 0.5 log2(omega_s/omega_p), no bias)",
            "seconds": specular_seconds,
            "levels": levels,
        },
        "dfg": dfg.map(|(file, size)| json!({
            "file": file,
            "size": size,
            "layout": "R = A, G = B of integral f cos = F0 A + B; texel (i, j): N.V = i/(size-1), roughness = j/(size-1); row 0 first",
            "seconds": dfg_seconds,
        })),
        "sh9": sh_json(&sh),
    });
    let path = out.join("manifest.json");
    input::write_atomic(&path, serde_json::to_string_pretty(&manifest)?.as_bytes())?;
    eprintln!(
        "wrote {} (irradiance {:.2} s, GGX specular {:.2} s, DFG {:.2} s)",
        out.display(),
        irradiance_seconds,
        specular_seconds,
        dfg_seconds
    );
    Ok(())
}
