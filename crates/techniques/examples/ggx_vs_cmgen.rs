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

use shadeloom_assets::env::{CubeImage, NonFinitePolicy, load_cube_faces, load_equirect};
use shadeloom_techniques::precompute::ggx::RoughnessMapping;
use shadeloom_techniques::precompute::ggx_error::{
    GgxReference, chain_error, cmgen_lookup, fibonacci_directions, reference_values,
};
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
    let bakes: Vec<(String, PathBuf)> = args[3..]
        .iter()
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
    Ok(())
}
