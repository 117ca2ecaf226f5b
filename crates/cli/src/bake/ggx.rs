//! `bake-ibl --lobe ggx`: the `pbr` node's maps. Irradiance as for the Phong lobe; the
//! specular chain GGX-prefiltered (`shadeloom_techniques::precompute::ggx`, mip k at the
//! perceptual roughness `--mapping` gives: `linear` r = k / (levels - 1), the `pbr` node's and
//! Bevy's; `filament` cmgen's r (2 - r) = k / (levels - 1)); the split-sum DFG table `dfg.{ext}`
//! (R = A, G = B; texel (i, j) at N.V = i / (size - 1), roughness j / (size - 1)), and
//! `manifest.json`. Files: `irradiance_{face}`, `specular_m{k}_{face}`, `dfg`. With
//! `--layout filament` the chain is written as cmgen's `--ibl-ld` files `m{k}_{face}`, in
//! cmgen's axes and roughness mapping (a drop-in for a Filament user); with `--layout bevy` as
//! the `diffuse.ktx2` and `specular.ktx2` Bevy's `EnvironmentMapLight` loads (see
//! [`super::bevy_layout`]).

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use serde_json::json;
use shadeloom_assets::env::{
    CubeFace, CubeImage, cube_dir_to_face_uv, write_cube_faces, write_rgb_image,
};
use shadeloom_techniques::precompute::ggx::{GgxOptions, RoughnessMapping, dfg_lut, prefilter_ggx};
use shadeloom_techniques::precompute::irradiance::irradiance_cube;

use super::{BakeIblArgs, BoxError, MAX_LEVELS, MAX_SAMPLES, bevy_layout, load_env, sh_json};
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

/// Where and how the GGX files are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum LayoutArg {
    /// `specular_m{k}_{face}`, `irradiance_{face}`, `dfg`, `manifest.json`, this project's axes.
    #[default]
    Shadeloom,
    /// cmgen's `--ibl-ld` layout: `m{k}_{face}` in cmgen's axes (its equirect azimuth and
    /// default mirroring) with its roughness mapping, so a Filament user swaps one for the
    /// other; the rest as the default layout.
    Filament,
    /// Bevy 0.20's `EnvironmentMapLight`: `diffuse.ktx2` (irradiance / pi) and `specular.ktx2`
    /// (every level, linear mapping), RGBA16F cubes in Bevy's axes (z negated); the DFG table
    /// and manifest as the default layout.
    Bevy,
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
    /// GGX: file layout (filament: cmgen's `m{k}_{face}` in its axes, implies --mapping
    /// filament; bevy: the KTX2 cubes of Bevy's EnvironmentMapLight, implies --mapping linear).
    #[arg(long, value_enum, default_value_t = LayoutArg::Shadeloom)]
    pub layout: LayoutArg,
}

/// The specular files' stem of mip `mip` in `layout`.
fn stem(layout: LayoutArg, mip: usize) -> String {
    match layout {
        LayoutArg::Shadeloom | LayoutArg::Bevy => format!("specular_m{mip}"),
        LayoutArg::Filament => format!("m{mip}"),
    }
}

/// `cube` in cmgen's axes: its texel at face direction `s` holds our direction
/// `(s.z, s.y, -s.x)` (see `precompute::ggx_error::cmgen_lookup`).
pub fn to_cmgen_axes(cube: &CubeImage) -> CubeImage {
    in_axes(cube, |s| glam::Vec3::new(s.z, s.y, -s.x))
}

/// `cube` seen through `ours`: the texel at face direction `s` holds this project's texel at
/// direction `ours(s)`. For the quarter turns and mirrors used here, texel centres land on
/// texel centres, so this is a permutation of the texels.
pub(super) fn in_axes(
    cube: &CubeImage,
    ours: impl Fn(glam::Vec3) -> glam::Vec3 + Sync,
) -> CubeImage {
    let n = cube.size();
    CubeImage::from_texel_fn(n, |face, x, y| {
        let (f, u, v) = cube_dir_to_face_uv(ours(cube.texel_dir(face, x, y)));
        let i = ((u * n as f32) as usize).min(n - 1);
        let j = ((v * n as f32) as usize).min(n - 1);
        cube.texel(f, i, j)
    })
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
    let layout = args.lobe.layout;
    let bevy = layout == LayoutArg::Bevy;
    if bevy && args.lobe.mapping != MappingArg::Linear {
        return Err("--layout bevy reads the chain with the linear mapping (Bevy's)".into());
    }
    let mut planned: Vec<PathBuf> = vec![out.join("manifest.json")];
    if args.lobe.dfg_size > 0 {
        planned.push(out.join(format!("dfg.{ext}")));
    }
    if bevy {
        planned.push(out.join(bevy_layout::SPECULAR_FILE));
        if !args.lobe.no_irradiance {
            planned.push(out.join(bevy_layout::DIFFUSE_FILE));
        }
    }
    for face in CubeFace::ALL.into_iter().filter(|_| !bevy) {
        if !args.lobe.no_irradiance {
            planned.push(out.join(format!("irradiance_{}.{ext}", face.suffix())));
        }
        for mip in 0..args.levels {
            let stem = stem(args.lobe.layout, mip);
            planned.push(out.join(format!("{stem}_{}.{ext}", face.suffix())));
        }
    }
    let planned: Vec<&Path> = planned.iter().map(PathBuf::as_path).collect();
    input::check_outputs(&[&args.env], &planned)?;
    let env = load_env(&args.env, &args.input)?;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;

    let start = std::time::Instant::now();
    let irradiance_cube =
        (!args.lobe.no_irradiance).then(|| irradiance_cube(&env, args.irradiance_size, true));
    let irradiance = match &irradiance_cube {
        Some(cube) if !bevy => Some(write_cube_faces(cube, out, "irradiance", ext)?),
        _ => None,
    };
    let irradiance_seconds = start.elapsed().as_secs_f64();

    let start = std::time::Instant::now();
    let mapping = match layout {
        LayoutArg::Filament => RoughnessMapping::Filament,
        LayoutArg::Shadeloom | LayoutArg::Bevy => RoughnessMapping::from(args.lobe.mapping),
    };
    let opts = GgxOptions {
        base_size: args.specular_size,
        levels: args.levels,
        samples: args.samples,
        mapping,
        ..GgxOptions::default()
    };
    let pre = prefilter_ggx(&env, &opts)?;
    let mut levels = Vec::new();
    let bevy_files = if bevy {
        let chain: Vec<CubeImage> = pre.levels.iter().map(|l| l.cube.clone()).collect();
        bevy_layout::write(out, irradiance_cube.as_ref(), &chain)?
    } else {
        Vec::new()
    };
    for level in &pre.levels {
        let files = match layout {
            LayoutArg::Shadeloom => {
                write_cube_faces(&level.cube, out, &stem(layout, level.mip), ext)?
            }
            LayoutArg::Filament => write_cube_faces(
                &to_cmgen_axes(&level.cube),
                out,
                &stem(layout, level.mip),
                ext,
            )?,
            LayoutArg::Bevy => vec![format!(
                "{} (level {})",
                bevy_layout::SPECULAR_FILE,
                level.mip
            )],
        };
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
        "bevy": bevy.then(|| json!({
            "files": bevy_files,
            "axes": "Bevy's: a texel at direction d holds the radiance from (d.x, d.y, -d.z)",
            "diffuse": "irradiance / pi (Bevy multiplies by the diffuse colour, no 1/pi)",
            "use": "EnvironmentMapLight { diffuse_map, specular_map, intensity: 1.0, .. }",
        })),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bake::ImageFormat;
    use crate::input::InputArgs;
    use shadeloom_assets::texture::Texels;

    #[test]
    fn bake_ibl_ggx_writes_the_chain_the_dfg_table_and_the_manifest() {
        let out = std::env::temp_dir().join(format!("shadeloom-bake-ggx-{}", std::process::id()));
        let args = |lobe: LobeArgs| BakeIblArgs {
            env: PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../assets/hdri/courtyard_256x128.hdr"
            )),
            output: out.clone(),
            irradiance_size: 4,
            specular_size: 8,
            levels: 4,
            samples: 32,
            error_probes: 0,
            format: ImageFormat::Hdr,
            lobe,
            input: InputArgs::default(),
        };
        let lobe = LobeArgs {
            lobe: Lobe::Ggx,
            mapping: MappingArg::Filament,
            dfg_size: 8,
            no_irradiance: false,
            layout: LayoutArg::Shadeloom,
        };
        crate::bake::run_bake_ibl(args(lobe.clone())).expect("bake");
        let manifest: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap())
                .unwrap();
        let levels = manifest["specular"]["levels"].as_array().unwrap();
        assert_eq!(levels.len(), 4);
        let r1 = levels[1]["roughness"].as_f64().unwrap();
        assert!((r1 * (2.0 - r1) - 1.0 / 3.0).abs() < 1e-5, "{r1}");
        assert_eq!(manifest["dfg"]["size"], 8);
        for face in ["px", "nx", "py", "ny", "pz", "nz"] {
            assert!(out.join(format!("specular_m3_{face}.hdr")).exists());
            assert!(out.join(format!("irradiance_{face}.hdr")).exists());
        }
        assert!(out.join("dfg.hdr").exists());
        // cmgen's layout holds the same chain in cmgen's axes: read back through the lookup
        // the comparison with cmgen uses, it is the default layout's chain texel for texel.
        let filament = out.join("filament");
        let mut f_args = args(LobeArgs {
            layout: LayoutArg::Filament,
            ..lobe.clone()
        });
        f_args.output = filament.clone();
        crate::bake::run_bake_ibl(f_args).expect("bake");
        let load = |dir: &Path, stem: &str| {
            let paths =
                ["px", "nx", "py", "ny", "pz", "nz"].map(|f| dir.join(format!("{stem}_{f}.hdr")));
            shadeloom_assets::env::load_cube_faces(
                &paths,
                shadeloom_assets::env::NonFinitePolicy::Reject,
            )
            .unwrap()
            .0
        };
        let (ours, theirs) = (load(&out, "specular_m2"), load(&filament, "m2"));
        for face in CubeFace::ALL {
            for y in 0..ours.size() {
                for x in 0..ours.size() {
                    let d = ours.texel_dir(face, x, y);
                    let got = shadeloom_techniques::precompute::ggx_error::cmgen_lookup(&theirs, d);
                    let want = ours.texel(face, x, y);
                    for (g, w) in got.iter().zip(want) {
                        assert!((g - w).abs() <= 1e-6 * w.max(1.0), "{got:?} {want:?}");
                    }
                }
            }
        }
        // Bevy's layout: the same chain in two KTX2 cubes, z negated, every level in one file.
        let bevy = out.join("bevy");
        let mut b_args = args(LobeArgs {
            layout: LayoutArg::Bevy,
            mapping: MappingArg::Linear,
            ..lobe.clone()
        });
        b_args.output = bevy.clone();
        crate::bake::run_bake_ibl(b_args).expect("bake");
        let specular = shadeloom_assets::texture::load_ktx2(
            &bevy.join(bevy_layout::SPECULAR_FILE),
            shadeloom_core::ColorSpace::Linear,
        )
        .unwrap();
        assert_eq!(
            (specular.width, specular.layers, specular.mip_levels),
            (8, 6, 4)
        );
        assert!(bevy.join(bevy_layout::DIFFUSE_FILE).exists());
        assert!(!bevy.join("specular_m0_px.hdr").exists());
        let Texels::Float(t) = &specular.texels else {
            panic!("float texels");
        };
        let linear_chain = out.join("linear");
        let mut l_args = args(LobeArgs {
            mapping: MappingArg::Linear,
            ..lobe.clone()
        });
        l_args.output = linear_chain.clone();
        crate::bake::run_bake_ibl(l_args).expect("bake");
        let m1 = load(&linear_chain, "specular_m1");
        for face in CubeFace::ALL {
            for y in 0..m1.size() {
                for x in 0..m1.size() {
                    let d = m1.texel_dir(face, x, y);
                    let (f, u, v) = cube_dir_to_face_uv(glam::Vec3::new(d.x, d.y, -d.z));
                    let (i, j) = ((u * 4.0) as usize, (v * 4.0) as usize);
                    let at = specular.level_range(f as u32, 1).start + (j * 4 + i) * 4;
                    // The default layout's .hdr holds 8 mantissa bits (1/128 of the largest
                    // channel), the KTX2 half floats 11.
                    let want = m1.texel(face, x, y);
                    let step = want.iter().fold(0.0f32, |a, b| a.max(*b)) / 128.0;
                    for (c, w) in want.iter().enumerate() {
                        let got = t[at + c];
                        assert!((got - w).abs() <= step + 1e-3 * w, "{got} vs {w}");
                    }
                }
            }
        }
        let bad_mapping = args(LobeArgs {
            layout: LayoutArg::Bevy,
            ..lobe.clone()
        });
        assert!(
            crate::bake::run_bake_ibl(bad_mapping).is_err(),
            "bevy + filament mapping"
        );
        // Bad sizes are refused before anything is written.
        let bad = LobeArgs {
            dfg_size: 1,
            ..lobe
        };
        assert!(crate::bake::run_bake_ibl(args(bad)).is_err());
        std::fs::remove_dir_all(&out).ok();
    }
}
