//! Accuracy of GGX-prefiltered chains against the brute-force f64 reference
//! (`precompute::ggx_error`), mip by mip at the roughness cmgen's mapping gives each mip:
//!
//! ```sh
//! cargo run --release -p shadeloom-techniques --example ggx_vs_cmgen -- SOURCE.hdr LEVELS LABEL=DIR...
//! ```
//! A `LABEL` starting with `cmgen` reads cmgen's `m{k}_{px,nx,py,ny,pz,nz}.hdr` (its axes, see
//! `ggx_error::cmgen_lookup`), any other bake-ibl's `specular_m{k}_{face}.hdr` (baked with
//! `--mapping filament`). Prints a markdown table of mean / max relative luminance error at
//! 384 probe directions; on stderr one `summary LABEL MEAN MAX` line per bake (the chart's
//! points). Run by `crates/cli/scripts/ggx_vs_cmgen.sh`.
//!
//! `phong:LABEL=DIR` a Phong chain of `bake-ibl` (its default lobe and mapping), against the
//! brute-force Phong convolution, in a table of its own. The diffuse side, after the chains: `irr:LABEL=DIR` an irradiance cube (cmgen's
//! `--ibl-irradiance` `i_{face}.hdr`, which holds E / pi, `ggx_error::cmgen_irradiance_lookup`;
//! bake-ibl's `irradiance_{face}.hdr`, which holds E), `sh:LABEL=FILE` nine SH coefficients
//! (cmgen's `--sh=3 --sh-irradiance --sh-output=FILE.txt`: coefficients of E itself in
//! Filament's basis with the Condon-Shortley phase, in its cube axes,
//! `ggx_error::cmgen_sh_irradiance`; `bake-sh --json`: radiance coefficients, this project's
//! convention), each against the brute-force f64 irradiance of every source
//! texel (`RadianceSamples::irradiance`), as mean / max relative luminance error.

use glam::Vec3;
use shadeloom_assets::env::{CubeImage, NonFinitePolicy, load_cube_faces, load_equirect};
use shadeloom_techniques::precompute::ShCoefficients;
use shadeloom_techniques::precompute::ggx::RoughnessMapping;
use shadeloom_techniques::precompute::ggx_error::{
    ChainError, GgxReference, chain_error, cmgen_irradiance_lookup, cmgen_lookup,
    cmgen_sh_irradiance, fibonacci_directions, parse_cmgen_sh, reference_values,
};
use shadeloom_techniques::precompute::irradiance::RadianceSamples;
use shadeloom_techniques::precompute::prefilter::roughness_to_phong_exponent;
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
    let (phong, chains): (Vec<&String>, Vec<&String>) =
        chains.into_iter().partition(|a| a.starts_with("phong:"));
    let bakes: Vec<(String, PathBuf)> = chains
        .into_iter()
        .map(|a| {
            let (label, dir) = a.split_once('=').ok_or("expected LABEL=DIR")?;
            Ok((label.to_string(), PathBuf::from(dir)))
        })
        .collect::<Result<_, &str>>()?;
    let reference = GgxReference::from_equirect(&env);
    let dirs = fibonacci_directions(384);
    print_header(
        "| mip | size | roughness |",
        bakes.iter().map(|(l, _)| l.as_str()),
    );
    let mut summary = vec![(0.0f64, 0.0f64); bakes.len()];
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
        for ((label, dir), sum) in bakes.iter().zip(&mut summary) {
            let e = if label.starts_with("cmgen") {
                let c = cube(dir, &format!("m{mip}"))?;
                size = c.size();
                chain_error(&dirs, &truth, |d| cmgen_lookup(&c, d))
            } else {
                let c = cube(dir, &format!("specular_m{mip}"))?;
                size = c.size();
                chain_error(&dirs, &truth, |d| c.sample_bilinear(d))
            };
            // Mip 0, the mirror, is not filtered: not in the summary.
            add_cell(&mut row, (mip > 0).then_some(sum), &e, levels);
        }
        println!("| {mip} | {size} | {r:.3} |{row}");
    }
    for ((label, _), s) in bakes.iter().zip(&summary) {
        summarise(label, *s);
    }
    if !phong.is_empty() {
        phong_errors(&env, levels, &phong)?;
    }
    if !diffuse.is_empty() {
        diffuse_errors(&env, &diffuse)?;
    }
    Ok(())
}

/// Phong chains (`bake-ibl`'s default lobe, its own mapping: mip k of L has r = k / (L - 1),
/// n = 2 / r^4 - 2) against the brute-force Phong convolution of every source texel
/// (`RadianceSamples::phong_lobe`), mips 1.. (mip 0, the mirror, is the GGX table's).
fn phong_errors(
    env: &shadeloom_assets::env::EquirectImage,
    levels: usize,
    specs: &[&String],
) -> Result<(), Box<dyn std::error::Error>> {
    let samples = RadianceSamples::from_equirect(env);
    let dirs = fibonacci_directions(384);
    let bakes: Vec<(&str, &Path)> = specs
        .iter()
        .map(|s| {
            let (label, dir) = s["phong:".len()..]
                .split_once('=')
                .ok_or("expected phong:LABEL=DIR")?;
            Ok((label, Path::new(dir)))
        })
        .collect::<Result<_, &str>>()?;
    println!();
    print_header(
        "| Phong mip | size | exponent |",
        bakes.iter().map(|(l, _)| *l),
    );
    let mut summary = vec![(0.0f64, 0.0f64); bakes.len()];
    for mip in 1..levels {
        let r = mip as f32 / (levels - 1) as f32;
        let n = roughness_to_phong_exponent(r);
        let truth: Vec<[f64; 3]> = dirs
            .iter()
            .map(|d| samples.phong_lobe(d.as_vec3(), n))
            .collect();
        let (mut row, mut size) = (String::new(), 0);
        for ((_, dir), sum) in bakes.iter().zip(&mut summary) {
            let c = cube(dir, &format!("specular_m{mip}"))?;
            size = c.size();
            let e = chain_error(&dirs, &truth, |d| c.sample_bilinear(d));
            add_cell(&mut row, Some(sum), &e, levels);
        }
        println!("| {mip} | {size} | {n:.1} |{row}");
    }
    for ((label, _), s) in bakes.iter().zip(&summary) {
        summarise(label, *s);
    }
    Ok(())
}

/// A table's header: `first` (three columns), then a mean and a max column per label.
fn print_header<'a>(first: &str, labels: impl Iterator<Item = &'a str>) {
    let (mut header, mut rule) = (first.to_string(), "|---|---|---|".to_string());
    for label in labels {
        header += &format!(" {label} mean | {label} max |");
        rule += "---|---|";
    }
    println!("{header}\n{rule}");
}

/// A mip's mean and max cells of a bake, and its share of the bake's summary (the mean over
/// the `levels - 1` filtered mips, the largest error).
fn add_cell(row: &mut String, summary: Option<&mut (f64, f64)>, e: &ChainError, levels: usize) {
    if let Some(sum) = summary {
        sum.0 += e.mean_rel / (levels - 1) as f64;
        sum.1 = sum.1.max(e.max_rel);
    }
    *row += &format!(" {:.2}% | {:.2}% |", 100.0 * e.mean_rel, 100.0 * e.max_rel);
}

/// One `summary LABEL MEAN MAX` line on stderr (the mean over the sampled mips of each mip's
/// mean error, the largest error of any): what the script's chart plots.
fn summarise(label: &str, (mean, max): (f64, f64)) {
    eprintln!("summary {label} {mean:.6} {max:.6}");
}

/// cmgen's `--sh-output` text ([`parse_cmgen_sh`]).
fn cmgen_sh(path: &Path) -> Result<[[f64; 3]; 9], Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(path)?;
    Ok(parse_cmgen_sh(&text).map_err(|e| format!("{}: {e}", path.display()))?)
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
                chain_error(&dirs, &truth, |d| cmgen_irradiance_lookup(&c, d))
            }
            ("irr", false) => {
                let c = cube(path, "irradiance")?;
                chain_error(&dirs, &truth, |d| c.sample_bilinear(d))
            }
            (_, true) => {
                let sh = cmgen_sh(path)?;
                chain_error(&dirs, &truth, |d| {
                    cmgen_sh_irradiance(&sh, d.as_dvec3()).map(|v| v as f32)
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
        summarise(&format!("{kind}-{label}"), (e.mean_rel, e.max_rel));
    }
    Ok(())
}
