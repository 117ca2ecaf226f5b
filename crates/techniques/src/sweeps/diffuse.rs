//! Diffuse IBL on the bundled HDRIs: the variants of [`diffuse_variant_rows`] (SH L1, L2,
//! L2 Hann-windowed, L2 + extracted lights, irradiance cubes of 8, 16, 32 texels) against
//! brute-force irradiance, over every `*_256x128.hdr` of a folder.

use super::{BenchTexture, CaseRow, Measure, NodeSpec, Sweep, SweepError, Unit, VariantRow};
use crate::env_lookup::EnvLookup;
use crate::precompute::diffuse_error::{DiffuseVariantRow, diffuse_variant_rows};
use crate::precompute::lights::LightOptions;
use crate::sh_eval::ShEval;
use crate::sh_lights::ShLights;
use rayon::prelude::*;
use shadeloom_assets::env::load_equirect;
use std::path::{Path, PathBuf};

/// Normals per environment (the same count as the variant tests of `diffuse_error`).
pub const NORMALS: usize = 400;

/// The suffix of the bundled environments [`hdris`] lists.
const HDRI_SUFFIX: &str = "_256x128.hdr";

/// The name a sweep gives one of [`hdris`]'s files: its file name without the suffix.
pub fn hdri_name(path: &Path) -> String {
    path.file_name()
        .unwrap_or_default()
        .to_string_lossy()
        .replace(HDRI_SUFFIX, "")
}

/// The bundled `*_256x128.hdr` files of `dir`, sorted by name.
pub fn hdris(dir: &Path) -> Result<Vec<PathBuf>, SweepError> {
    let io = |source| SweepError::Io {
        path: dir.to_path_buf(),
        source,
    };
    let mut paths = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        if path.to_string_lossy().ends_with(HDRI_SUFFIX) {
            paths.push(path);
        }
    }
    paths.sort();
    if paths.is_empty() {
        return Err(SweepError::NoHdri(dir.to_path_buf()));
    }
    Ok(paths)
}

/// The node a variant runs on the GPU (the Hann window changes the baked coefficients, not
/// the shader; every cube size runs the same lookup).
fn node_of(variant: &str) -> Result<NodeSpec, SweepError> {
    let lights = variant
        .strip_prefix("sh-l2-lights-")
        .and_then(|n| n.parse().ok());
    Ok(match (variant, lights) {
        ("sh-l1", _) => NodeSpec::of(&ShEval::irradiance(1)?, &[]),
        ("sh-l2" | "sh-l2-hann", _) => NodeSpec::of(&ShEval::irradiance(2)?, &[]),
        (_, Some(lights)) => NodeSpec::of(&ShLights::new(lights)?, &[]),
        _ => NodeSpec::of(
            &EnvLookup::irradiance_cube(),
            &[BenchTexture::new("map", "@checker", "cube")],
        ),
    })
}

pub fn sweep(hdri_dir: &Path) -> Result<Sweep, SweepError> {
    let opts = LightOptions::default();
    let tables: Vec<(String, Vec<DiffuseVariantRow>)> = hdris(hdri_dir)?
        .par_iter()
        .map(|path| {
            let env = load_equirect(path)?.image;
            let name = hdri_name(path);
            Ok((name, diffuse_variant_rows(&env, NORMALS, &opts)?))
        })
        .collect::<Result<_, SweepError>>()?;
    let count = tables.len() as f64;
    let mut variants = Vec::new();
    let mut cases = Vec::new();
    for (k, first) in tables[0].1.iter().enumerate() {
        let rows: Vec<&DiffuseVariantRow> = tables.iter().map(|(_, rows)| &rows[k]).collect();
        let mean =
            |f: fn(&DiffuseVariantRow) -> f64| rows.iter().map(|r| f(r)).sum::<f64>() / count;
        let max_rel = rows.iter().map(|r| r.error.max_rel).fold(0.0, f64::max);
        let negative: usize = rows.iter().map(|r| r.error.negative).sum();
        variants.push(VariantRow {
            variant: first.variant.clone(),
            node: Some(node_of(&first.variant)?),
            errors: vec![
                Some(mean(|r| r.error.mean_rel)),
                Some(mean(|r| r.error.smape)),
                Some(max_rel),
                Some(negative as f64),
            ],
        });
        for ((case, _), r) in tables.iter().zip(&rows) {
            cases.push(CaseRow {
                case: case.clone(),
                variant: r.variant.clone(),
                errors: vec![Some(r.error.mean_rel), Some(r.error.max_rel)],
            });
        }
    }
    Ok(Sweep {
        id: "diffuse-ibl",
        title: "diffuse IBL on the bundled HDRIs".into(),
        method: format!(
            "Irradiance (luminance) of each variant against brute-force cosine integration of the \
             same 256x128 image at {NORMALS} normals, averaged over the {} bundled HDRIs \
             (mean and max of |E - E_ref| / E_ref, sMAPE, normals with negative E). \
             SH L2 + lights: up to N lights extracted (regions of up to 1 sr above 50 x \
             the median), the residual SH9 and the lights' powers and directions fitted to the \
             brute-force irradiance of 2503 other normals (relative L1), free slots filled with \
             fitted lobes. The per-HDRI table gives mean / max.",
            tables.len(),
        ),
        measures: vec![
            Measure::new("mean rel err", Unit::Relative),
            Measure::new("sMAPE", Unit::Relative),
            Measure::new("max rel err", Unit::Relative),
            Measure::new("negative E", Unit::Count),
        ],
        primary: 0,
        variants,
        cases,
    })
}
