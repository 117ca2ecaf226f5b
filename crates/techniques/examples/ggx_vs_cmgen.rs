//! Accuracy of two GGX-prefiltered chains against the brute-force f64 reference
//! (`precompute::ggx_error`), mip by mip at the roughness cmgen's mapping gives each mip:
//!
//! ```sh
//! cargo run --release -p shadeloom-techniques --example ggx_vs_cmgen -- SOURCE.hdr CMGEN_DIR OURS_DIR LEVELS [PROBES]
//! ```
//! `CMGEN_DIR` holds cmgen's `m{k}_{px,nx,py,ny,pz,nz}.hdr`, `OURS_DIR` bake-ibl's
//! `specular_m{k}_{face}.hdr` (baked with `--mapping filament`). Prints a markdown table.
//! Run by `crates/cli/scripts/ggx_vs_cmgen.sh`.

use shadeloom_techniques::precompute::env::{
    CubeImage, NonFinitePolicy, load_cube_faces, load_equirect,
};
use shadeloom_techniques::precompute::ggx::RoughnessMapping;
use shadeloom_techniques::precompute::ggx_error::{
    GgxReference, chain_error, cmgen_lookup, fibonacci_directions, reference_values,
};
use std::path::Path;

fn cube(dir: &Path, stem: &str) -> Result<CubeImage, Box<dyn std::error::Error>> {
    let paths = ["px", "nx", "py", "ny", "pz", "nz"].map(|f| dir.join(format!("{stem}_{f}.hdr")));
    Ok(load_cube_faces(&paths, NonFinitePolicy::ReplaceWithZero)?.0)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 5 {
        return Err("usage: ggx_vs_cmgen SOURCE.hdr CMGEN_DIR OURS_DIR LEVELS [PROBES]".into());
    }
    let env = load_equirect(&args[1])?.image;
    let (cmgen_dir, ours_dir) = (Path::new(&args[2]), Path::new(&args[3]));
    let levels: usize = args[4].parse()?;
    let probes: usize = args.get(5).map(|p| p.parse()).transpose()?.unwrap_or(384);
    let reference = GgxReference::from_equirect(&env);
    let dirs = fibonacci_directions(probes);
    println!(
        "| mip | size | roughness | cmgen mean | cmgen max | shadeloom mean | shadeloom max |\n|---|---|---|---|---|---|---|"
    );
    for mip in 0..levels {
        let c = cube(cmgen_dir, &format!("m{mip}"))?;
        let o = cube(ours_dir, &format!("specular_m{mip}"))?;
        let r = RoughnessMapping::Filament.roughness(mip, levels);
        // Mip 0 is the mirror: compared with the source itself.
        let truth: Vec<[f64; 3]> = if r == 0.0 {
            dirs.iter()
                .map(|d| env.sample_bilinear(d.as_vec3()).map(f64::from))
                .collect()
        } else {
            reference_values(&reference, &dirs, f64::from(r))
        };
        let ec = chain_error(&dirs, &truth, |d| cmgen_lookup(&c, d));
        let eo = chain_error(&dirs, &truth, |d| o.sample_bilinear(d));
        println!(
            "| {mip} | {} | {r:.3} | {:.2}% | {:.2}% | {:.2}% | {:.2}% |",
            o.size(),
            100.0 * ec.mean_rel,
            100.0 * ec.max_rel,
            100.0 * eo.mean_rel,
            100.0 * eo.max_rel
        );
    }
    Ok(())
}
