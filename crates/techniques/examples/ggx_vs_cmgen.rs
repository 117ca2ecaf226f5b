//! Accuracy of GGX-prefiltered chains against the brute-force f64 reference
//! (`precompute::ggx_error`), mip by mip at the roughness cmgen's mapping gives each mip:
//!
//! ```sh
//! cargo run --release -p shadeloom-techniques --example ggx_vs_cmgen -- SOURCE.hdr LEVELS LABEL=DIR...
//! ```
//! A `LABEL` starting with `cmgen` reads cmgen's `m{k}_{px,nx,py,ny,pz,nz}.hdr` (its axes, see
//! `ggx_error::cmgen_lookup`), any other bake-ibl's `specular_m{k}_{face}.hdr` (baked with
//! `--mapping filament`). Prints a markdown table of mean / max relative luminance error at
//! 384 probe directions. Run by `crates/cli/scripts/ggx_vs_cmgen.sh`.
//!
//! The diffuse side, after the chains: `irr:LABEL=DIR` an irradiance cube (cmgen's
//! `--ibl-irradiance` `i_{face}.hdr`, which holds E / pi like its SH; bake-ibl's
//! `irradiance_{face}.hdr`, which holds E), `sh:LABEL=FILE` nine SH coefficients (cmgen's
//! `--sh=3 --sh-irradiance --sh-output=FILE.txt`: Filament's basis with the Condon-Shortley
//! phase in its cube axes, coefficients of E / pi; `bake-sh --json`: radiance coefficients,
//! this project's convention), each against the brute-force f64 irradiance of every source
//! texel (`RadianceSamples::irradiance`), as mean / max relative luminance error.

use glam::{DVec3, Vec3};
use shadeloom_assets::env::{CubeImage, NonFinitePolicy, load_cube_faces, load_equirect};
use shadeloom_techniques::precompute::ShCoefficients;
use shadeloom_techniques::precompute::ggx::RoughnessMapping;
use shadeloom_techniques::precompute::ggx_error::{
    GgxReference, chain_error, cmgen_lookup, fibonacci_directions, reference_values,
};
use shadeloom_techniques::precompute::irradiance::RadianceSamples;
use std::path::{Path, PathBuf};

fn cube(dir: &Path, stem: &str) -> Result<CubeImage, Box<dyn std::error::Error>> {
    let paths = ["px", "nx", "py", "ny", "pz", "nz"].map(|f| dir.join(format!("{stem}_{f}.hdr")));
    Ok(load_cube_faces(&paths, NonFinitePolicy::ReplaceWithZero)?.0)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 4 {
        return Err("usage: ggx_vs_cmgen SOURCE.hdr LEVELS LABEL=DIR...".into());
    }
    let env = load_equirect(&args[1])?.image;
    let levels: usize = args[2].parse()?;
    let (diffuse, chains): (Vec<&String>, Vec<&String>) = args[3..]
        .iter()
        .partition(|a| a.starts_with("irr:") || a.starts_with("sh:"));
    let bakes: Vec<(String, PathBuf)> = chains
        .into_iter()
        .map(|a| {
            let (label, dir) = a.split_once('=').ok_or("expected LABEL=DIR")?;
            Ok((label.to_string(), PathBuf::from(dir)))
        })
        .collect::<Result<_, &str>>()?;
    let reference = GgxReference::from_equirect(&env);
    let dirs = fibonacci_directions(384);
    let mut header = "| mip | size | roughness |".to_string();
    let mut rule = "|---|---|---|".to_string();
    for (label, _) in &bakes {
        header += &format!(" {label} mean | {label} max |");
        rule += "---|---|";
    }
    println!("{header}\n{rule}");
    for mip in 0..levels {
        let r = RoughnessMapping::Filament.roughness(mip, levels);
        // Mip 0 is the mirror: compared with the source itself.
        let truth: Vec<[f64; 3]> = if r == 0.0 {
            dirs.iter()
                .map(|d| env.sample_bilinear(d.as_vec3()).map(f64::from))
                .collect()
        } else {
            reference_values(&reference, &dirs, f64::from(r))
        };
        let mut row = String::new();
        let mut size = 0;
        for (label, dir) in &bakes {
            let e = if label.starts_with("cmgen") {
                let c = cube(dir, &format!("m{mip}"))?;
                size = c.size();
                chain_error(&dirs, &truth, |d| cmgen_lookup(&c, d))
            } else {
                let c = cube(dir, &format!("specular_m{mip}"))?;
                size = c.size();
                chain_error(&dirs, &truth, |d| c.sample_bilinear(d))
            };
            row += &format!(" {:.2}% | {:.2}% |", 100.0 * e.mean_rel, 100.0 * e.max_rel);
        }
        println!("| {mip} | {size} | {r:.3} |{row}");
    }
    if !diffuse.is_empty() {
        diffuse_errors(&env, &diffuse)?;
    }
    Ok(())
}

/// A cmgen direction `s` for our world direction `d` ([`cmgen_lookup`]'s axes).
fn cmgen_axes(d: DVec3) -> DVec3 {
    DVec3::new(-d.z, d.y, d.x)
}

/// Filament's three-band SH basis (`CubemapSH::TSH`, Condon-Shortley phase) at `s`.
fn filament_basis(s: DVec3) -> [f64; 9] {
    let k = 1.0 / (2.0 * std::f64::consts::PI.sqrt());
    let (r3, r5, r15) = (3f64.sqrt(), 5f64.sqrt(), 15f64.sqrt());
    [
        k,
        -r3 * s.y * k,
        r3 * s.z * k,
        -r3 * s.x * k,
        r15 * s.y * s.x * k,
        -r15 * s.y * s.z * k,
        r5 * (3.0 * s.z * s.z - 1.0) * k / 2.0,
        -r15 * s.z * s.x * k,
        r15 * (s.x * s.x - s.y * s.y) * k / 2.0,
    ]
}

/// cmgen's `--sh-output` text: one `(r, g, b); // name` line per coefficient.
fn cmgen_sh(path: &Path) -> Result<Vec<[f64; 3]>, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(path)?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let inner = line
            .split_once('(')
            .and_then(|(_, r)| r.split_once(')'))
            .map(|(inner, _)| inner)
            .ok_or_else(|| format!("{}:{}: expected `(r, g, b)`", path.display(), i + 1))?;
        let v: Vec<f64> = inner
            .split(',')
            .map(|t| t.trim().parse::<f64>())
            .collect::<Result<_, _>>()?;
        out.push(
            <[f64; 3]>::try_from(v)
                .map_err(|_| format!("{}:{}: three numbers", path.display(), i + 1))?,
        );
    }
    if out.len() != 9 {
        return Err(format!(
            "{}: {} coefficients, expected 9 (--sh=3)",
            path.display(),
            out.len()
        )
        .into());
    }
    Ok(out)
}

/// `bake-sh --json`'s radiance coefficients.
fn bake_sh(path: &Path) -> Result<ShCoefficients, Box<dyn std::error::Error>> {
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path)?)?;
    let coeffs: Vec<[f64; 3]> = serde_json::from_value(v["coefficients"].clone())?;
    let order = v["order"].as_u64().ok_or("bake-sh JSON without `order`")? as usize;
    Ok(ShCoefficients::new(order, coeffs)?)
}

/// Irradiance cubes and SH against the brute-force irradiance (module docs).
fn diffuse_errors(
    env: &shadeloom_assets::env::EquirectImage,
    specs: &[&String],
) -> Result<(), Box<dyn std::error::Error>> {
    let samples = RadianceSamples::from_equirect(env);
    let dirs = fibonacci_directions(384);
    let truth: Vec<[f64; 3]> = dirs
        .iter()
        .map(|d| samples.irradiance(d.as_vec3()))
        .collect();
    println!();
    println!("| diffuse bake | mean | max |");
    println!("|---|---|---|");
    let pi = std::f64::consts::PI;
    for spec in specs {
        let (kind, rest) = spec
            .split_once(':')
            .ok_or("expected irr:LABEL=PATH or sh:LABEL=PATH")?;
        let (label, path) = rest.split_once('=').ok_or("expected LABEL=PATH")?;
        let path = Path::new(path);
        let cmgen = label.starts_with("cmgen");
        let e = match (kind, cmgen) {
            ("irr", true) => {
                let c = cube(path, "i")?;
                chain_error(&dirs, &truth, |d| {
                    cmgen_lookup(&c, d).map(|v| v * pi as f32)
                })
            }
            ("irr", false) => {
                let c = cube(path, "irradiance")?;
                chain_error(&dirs, &truth, |d| c.sample_bilinear(d))
            }
            (_, true) => {
                let sh = cmgen_sh(path)?;
                chain_error(&dirs, &truth, |d| {
                    let b = filament_basis(cmgen_axes(d.as_dvec3()));
                    let mut e = [0.0f64; 3];
                    for (c, bi) in sh.iter().zip(b) {
                        for k in 0..3 {
                            e[k] += pi * c[k] * bi;
                        }
                    }
                    e.map(|v| v as f32)
                })
            }
            (_, false) => {
                let sh = bake_sh(path)?;
                chain_error(&dirs, &truth, |d: Vec3| {
                    sh.irradiance_f64(d.as_dvec3()).map(|v| v as f32)
                })
            }
        };
        println!(
            "| {kind} {label} | {:.2}% | {:.2}% |",
            100.0 * e.mean_rel,
            100.0 * e.max_rel
        );
    }
    Ok(())
}
