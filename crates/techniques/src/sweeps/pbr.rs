//! `pbr`'s image-based variants on the bundled HDRIs: the split sum's DFG term from the baked
//! table or Karis' analytic fit, times the diffuse term from the irradiance cube or SH9, each
//! shaded by the node's CPU reference ([`crate::pbr::reference::shade`]) and compared with the
//! same shading fed brute-force integrals.
//!
//! Per environment, [`SAMPLES`] surface points: normals on a Fibonacci sphere, views at N.V
//! from 0.05 to 1 around them, perceptual roughness 0.1 .. 1, metallic 0 and 1 alternating,
//! glTF's base colour of the three.js comparison. Reference: `E` the brute-force cosine
//! integral of the 256 x 128 source, `(A, B)` [`dfg_texel`] at [`REFERENCE_DFG_SAMPLES`],
//! and the prefiltered radiance `LD` the f64 GGX integral over every source texel
//! ([`GgxReference::ld`]). Variants: `E` read bilinearly from the irradiance cube `render
//! --env` bakes (16 texels a side from the source halved to at most 128 wide) or from SH9
//! (Ramamoorthi-Hanrahan, clamped at 0 as the node does); `(A, B)` read bilinearly from the
//! table `render --env` bakes ([`DFG_SIZE`] a side, [`DFG_SAMPLES`] samples, at the node's
//! texel-centre mapping) or Karis' fit. `LD` is the reference's in every variant: the chain is
//! the same for all of them (its own error is `bake-ibl`'s, measured against cmgen).

use super::diffuse::{hdri_name, hdris};
use super::{BenchTexture, CaseRow, Measure, NodeSpec, Sweep, SweepError, Unit, VariantRow};
use crate::pbr::reference::{self as pref, Ibl, Material};
use crate::pbr::{Dfg, DiffuseIbl, Pbr};
use crate::precompute::ggx::{dfg_lut, dfg_texel};
use crate::precompute::ggx_error::GgxReference;
use crate::precompute::irradiance::{RadianceSamples, irradiance_cube_brute_force};
use crate::precompute::lights::luminance;
use crate::precompute::sampling::fibonacci_sphere;
use crate::precompute::sh::{irradiance_from_sh9, project_equirect};
use crate::texture_sample::reference::Image;
use glam::{Vec2, Vec3};
use rayon::prelude::*;
use shadeloom_assets::env::{CubeImage, EquirectImage, load_equirect};
use std::path::Path;

/// Surface points per environment.
pub const SAMPLES: usize = 256;
/// The DFG table as `render --env` bakes it (`shadeloom_wgpu::env::DEFAULT_DFG`).
pub const DFG_SIZE: usize = 32;
pub const DFG_SAMPLES: u32 = 512;
/// The irradiance cube as `render --env` bakes it (`EnvironmentOptions::default()`).
pub const IRRADIANCE_SIZE: usize = 16;
pub const IRRADIANCE_SOURCE_WIDTH: usize = 128;
/// Importance samples of the reference `(A, B)` at each surface point.
pub const REFERENCE_DFG_SAMPLES: u32 = 8192;
const BASE_COLOR: Vec3 = Vec3::new(0.9, 0.55, 0.3);
const ROUGHNESS: [f32; 6] = [0.1, 0.3, 0.5, 0.7, 0.9, 1.0];

/// One surface point and its reference inputs.
struct Point {
    normal: Vec3,
    view: Vec3,
    material: Material,
    truth: Ibl,
}

/// What one environment gives each variant: the cube, the SH9 coefficients.
struct Baked {
    cube: CubeImage,
    sh9: [Vec3; 9],
}

fn points(env: &EquirectImage) -> Vec<Point> {
    let ld = GgxReference::from_equirect(env);
    let radiance = RadianceSamples::from_equirect(env);
    fibonacci_sphere(SAMPLES)
        .into_par_iter()
        .enumerate()
        .map(|(i, n)| {
            let normal = n.as_vec3().normalize();
            // A view at N.V from 0.05 to 1, tilted towards a tangent of the normal.
            let nov = 0.05 + 0.95 * ((i * 7) % SAMPLES) as f32 / (SAMPLES - 1) as f32;
            let helper = if normal.y.abs() < 0.9 {
                Vec3::Y
            } else {
                Vec3::X
            };
            let t = normal.cross(helper).normalize();
            let view = (normal * nov + t * (1.0 - nov * nov).max(0.0).sqrt()).normalize();
            let material = Material {
                base_color: BASE_COLOR,
                metallic: (i % 2) as f32,
                roughness: ROUGHNESS[(i / 2) % ROUGHNESS.len()],
                ..Material::default()
            };
            let s = pref::surface(normal, view, &material);
            let r = pref::reflected(&s).as_dvec3().normalize();
            let e = radiance.irradiance(normal).map(|c| c as f32);
            let l = ld.ld(r, f64::from(s.roughness)).map(|c| c as f32);
            Point {
                normal,
                view,
                material,
                truth: Ibl {
                    irradiance: Some(Vec3::from_array(e)),
                    prefiltered: Some(Vec3::from_array(l)),
                    dfg: Some(dfg_texel(s.nov, s.roughness, REFERENCE_DFG_SAMPLES)),
                },
            }
        })
        .collect()
}

fn bake(env: &EquirectImage) -> Result<Baked, SweepError> {
    let mut small = env.clone();
    while small.width() > IRRADIANCE_SOURCE_WIDTH {
        match small.downsample2() {
            Some(next) => small = next,
            None => break,
        }
    }
    Ok(Baked {
        cube: irradiance_cube_brute_force(&small, IRRADIANCE_SIZE, false),
        sh9: project_equirect(env, 2)?.sh9(),
    })
}

/// The four variants: (name, diffuse, dfg).
pub fn variants() -> [(&'static str, DiffuseIbl, Dfg); 4] {
    [
        ("cube + DFG table", DiffuseIbl::Cube, Dfg::Lut),
        ("cube + Karis fit", DiffuseIbl::Cube, Dfg::Analytic),
        ("SH9 + DFG table", DiffuseIbl::Sh9, Dfg::Lut),
        ("SH9 + Karis fit", DiffuseIbl::Sh9, Dfg::Analytic),
    ]
}

/// The node a variant runs: `gltf_pbr`'s (one light, the specular cube).
pub fn node(diffuse: DiffuseIbl, dfg: Dfg) -> Pbr {
    Pbr::new().with_diffuse(diffuse).with_dfg(dfg)
}

fn node_spec(diffuse: DiffuseIbl, dfg: Dfg) -> NodeSpec {
    let mut textures = vec![BenchTexture::new("specular_map", "@checker", "cube")];
    if diffuse == DiffuseIbl::Cube {
        textures.push(BenchTexture::new("irradiance_map", "@checker", "cube"));
    }
    if dfg == Dfg::Lut {
        textures.push(BenchTexture::new("dfg_map", "@checker", "2d"));
    }
    NodeSpec::of(&node(diffuse, dfg), &textures)
}

/// Mean and max relative error of the shaded luminance of one variant over `points`.
fn error(points: &[Point], baked: &Baked, lut: &Image, diffuse: DiffuseIbl, dfg: Dfg) -> [f64; 2] {
    let (mut sum, mut max) = (0.0f64, 0.0f64);
    for p in points {
        let s = pref::surface(p.normal, p.view, &p.material);
        let irradiance = match diffuse {
            DiffuseIbl::Sh9 => irradiance_from_sh9(&baked.sh9, s.n),
            _ => Vec3::from_array(baked.cube.sample_bilinear(s.n)),
        };
        let ab = match dfg {
            Dfg::Lut => {
                let t = lut.sample(pref::dfg_lut_uv(s.nov, s.roughness, DFG_SIZE as u32));
                Some(Vec2::new(t.x, t.y))
            }
            Dfg::Analytic => None,
        };
        let ibl = Ibl {
            irradiance: Some(irradiance),
            prefiltered: p.truth.prefiltered,
            dfg: ab,
        };
        let shade = |ibl: &Ibl| {
            let c = pref::shade(p.normal, p.view, Vec3::ZERO, &[], &p.material, ibl).color;
            luminance([c.x, c.y, c.z].map(f64::from))
        };
        let truth = shade(&p.truth);
        let rel = (shade(&ibl) - truth).abs() / truth.max(1e-6);
        sum += rel;
        max = max.max(rel);
    }
    [sum / points.len().max(1) as f64, max]
}

pub fn sweep(hdri_dir: &Path) -> Result<Sweep, SweepError> {
    let lut = dfg_lut(DFG_SIZE, DFG_SAMPLES);
    let per_env: Vec<(String, Vec<[f64; 2]>)> = hdris(hdri_dir)?
        .par_iter()
        .map(|path| {
            let env = load_equirect(path)?.image;
            let name = hdri_name(path);
            let points = points(&env);
            let baked = bake(&env)?;
            let errors = variants()
                .iter()
                .map(|&(_, diffuse, dfg)| error(&points, &baked, &lut, diffuse, dfg))
                .collect();
            Ok((name, errors))
        })
        .collect::<Result<_, SweepError>>()?;
    let count = per_env.len() as f64;
    let mut rows = Vec::new();
    let mut cases = Vec::new();
    for (k, &(name, diffuse, dfg)) in variants().iter().enumerate() {
        let mean = per_env.iter().map(|(_, e)| e[k][0]).sum::<f64>() / count;
        let max = per_env.iter().map(|(_, e)| e[k][1]).fold(0.0, f64::max);
        rows.push(VariantRow {
            variant: name.to_string(),
            node: Some(node_spec(diffuse, dfg)),
            errors: vec![Some(mean), Some(max)],
        });
        for (case, e) in &per_env {
            cases.push(CaseRow {
                case: case.clone(),
                variant: name.to_string(),
                errors: vec![Some(e[k][0]), Some(e[k][1])],
            });
        }
    }
    Ok(Sweep {
        id: "pbr",
        title: "pbr image-based lighting: DFG table vs Karis' fit, irradiance cube vs SH9".into(),
        method: format!(
            "Luminance of the pbr node's CPU reference (environment only) with each variant's \
             irradiance and DFG terms against the same shading fed brute-force integrals: \
             cosine-weighted irradiance of the 256x128 source, (A, B) by GGX importance \
             sampling at {REFERENCE_DFG_SAMPLES} samples, and the f64 GGX prefiltered radiance \
             over every source texel, which every variant reads too. {SAMPLES} surface points \
             per HDRI (N.V 0.05-1, roughness 0.1-1, metallic 0 and 1), averaged over the {} \
             bundled HDRIs (max: the worst of them). The cube and the table as `render --env` \
             bakes them: irradiance {IRRADIANCE_SIZE} texels a side from the source halved to \
             {IRRADIANCE_SOURCE_WIDTH} wide, the table {DFG_SIZE} x {DFG_SIZE} at \
             {DFG_SAMPLES} samples.",
            per_env.len(),
        ),
        measures: vec![
            Measure::new("mean rel err", Unit::Relative),
            Measure::new("max rel err", Unit::Relative),
        ],
        primary: 0,
        variants: rows,
        cases,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn courtyard() -> EquirectImage {
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/hdri/courtyard_256x128.hdr");
        load_equirect(&path).expect("bundled HDRI").image
    }

    /// On one HDRI: the table beats Karis' fit and the cube beats SH9 (measured: table a few
    /// times closer, SH9's ringing on the courtyard's bright sky), and a wrong reference
    /// (the table read at N.V and roughness swapped) is far off: the measure can fail.
    #[test]
    fn variants_rank_and_a_wrong_lookup_is_caught() {
        let env = courtyard();
        let points = points(&env);
        let baked = bake(&env).expect("bake");
        let lut = dfg_lut(DFG_SIZE, DFG_SAMPLES);
        let e = |d, f| error(&points, &baked, &lut, d, f)[0];
        let (table, fit) = (
            e(DiffuseIbl::Cube, Dfg::Lut),
            e(DiffuseIbl::Cube, Dfg::Analytic),
        );
        let sh9 = e(DiffuseIbl::Sh9, Dfg::Lut);
        println!(
            "pbr sweep, courtyard: cube+table {table:.4}, cube+fit {fit:.4}, sh9+table {sh9:.4}"
        );
        assert!(table < 0.02, "cube + table {table}");
        assert!(table < fit, "table {table} vs fit {fit}");
        assert!(table < sh9, "cube {table} vs sh9 {sh9}");
        // Control: the table transposed.
        let transposed = Image {
            width: lut.width,
            height: lut.height,
            texels: (0..lut.width * lut.height)
                .map(|i| lut.texels[(i % lut.width) * lut.width + i / lut.width])
                .collect(),
        };
        let wrong = error(&points, &baked, &transposed, DiffuseIbl::Cube, Dfg::Lut)[0];
        assert!(wrong > 5.0 * table, "transposed table {wrong} vs {table}");
    }
}
