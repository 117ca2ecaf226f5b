use super::*;
use crate::precompute::bundled::hdri;

#[test]
fn roughness_mapping_round_trips_and_hits_the_documented_values() {
    assert!(roughness_to_phong_exponent(0.0).is_infinite());
    assert_eq!(roughness_to_phong_exponent(1.0), 0.0);
    assert!((roughness_to_phong_exponent(0.4) - 76.125).abs() < 0.01);
    for r in [0.05f32, 0.2, 0.5, 0.9, 1.0] {
        let back = phong_exponent_to_roughness(roughness_to_phong_exponent(r));
        assert!((back - r).abs() < 1e-4, "{r} -> {back}");
    }
    // Exponents from the lecture: 50 and 100.
    assert!((phong_exponent_to_roughness(50.0) - 0.44285).abs() < 1e-3);
    assert!((phong_exponent_to_roughness(100.0) - 0.37420).abs() < 1e-3);
    assert_eq!(phong_exponent_to_roughness(-1.0), 1.0);
    assert_eq!(phong_exponent_to_roughness(f32::INFINITY), 0.0);
}

#[test]
fn constant_environment_stays_constant_at_every_level() {
    let env = EquirectImage::from_fn(64, 32, |_| [2.0, 1.0, 0.5]);
    let opts = PrefilterOptions {
        base_size: 16,
        levels: 4,
        samples: 32,
        error_probes: 0,
        progress: false,
    };
    let pre = prefilter_specular(&env, &opts).expect("bake");
    assert_eq!(pre.levels.len(), 4);
    assert_eq!(
        pre.levels.iter().map(|l| l.size).collect::<Vec<_>>(),
        vec![16, 8, 4, 2]
    );
    for level in &pre.levels {
        crate::precompute::bundled::assert_constant(&level.cube, [2.0, 1.0, 0.5]);
    }
    assert!(prefilter_specular(&env, &PrefilterOptions { samples: 0, ..opts }).is_err());
}

#[test]
fn suns_are_integrated_exactly_in_the_rough_mips() {
    // The case: sunrise (sun ~8300 x the median), 128-texel mip 0, 6 levels, 512
    // samples; every texel of mips 3-5 against the brute-force lobe of the same image.
    let env = hdri("sunrise");
    let opts = PrefilterOptions {
        base_size: 128,
        levels: 6,
        samples: 512,
        error_probes: 0,
        progress: false,
    };
    let reference = RadianceSamples::from_equirect(&env);
    let errors = |pre: &PrefilteredCube, mip: usize| {
        let level = &pre.levels[mip];
        let size = level.cube.size();
        let errs: Vec<f64> = CubeFace::ALL
            .par_iter()
            .flat_map_iter(|&face| {
                let reference = &reference;
                (0..size * size).map(move |i| {
                    let (x, y) = (i % size, i / size);
                    let r = level.cube.texel_dir(face, x, y);
                    let truth = luminance(reference.phong_lobe(r, level.exponent));
                    let got = luminance(level.cube.texel(face, x, y).map(f64::from));
                    (got - truth).abs() / truth.max(1e-30)
                })
            })
            .collect();
        let mean = errs.iter().sum::<f64>() / errs.len() as f64;
        (mean, errs.iter().copied().fold(0.0, f64::max))
    };
    let plain = prefilter_with(&env, &opts, None).expect("bake");
    let lit = prefilter_specular(&env, &opts).expect("bake");
    // (mean, max) limits with the sun integrated exactly: measured, rounded up.
    let limits = [(3, 0.0075, 0.05), (4, 0.0075, 0.06), (5, 0.005, 0.05)];
    for (mip, mean, max) in limits {
        let (pm, px) = errors(&plain, mip);
        let (lm, lx) = errors(&lit, mip);
        println!(
            "sunrise mip {mip} (n = {:.1}): sun filtered with the rest mean {:.2}% max {:.2}%; sun exact mean {:.2}% max {:.2}%",
            lit.levels[mip].exponent,
            100.0 * pm,
            100.0 * px,
            100.0 * lm,
            100.0 * lx
        );
        assert!(lm <= mean && lx <= max, "mip {mip}: {lm} {lx}");
        // Filtered with the rest (what the issue measured, sampled then), the sun fails them.
        assert!(pm > mean || px > max, "mip {mip}: {pm} {px}");
    }
}

/// The error of each filtered level of `env` baked at base 32 with `levels` and `samples`
/// against the brute-force lobe (24 probes), printed; with the level's quadrature.
fn level_errors(name: &str, levels: usize, samples: u32) -> Vec<(PrefilterLevel, LevelError)> {
    let opts = PrefilterOptions {
        base_size: 32,
        levels,
        samples,
        error_probes: 24,
        progress: false,
    };
    let pre = prefilter_specular(&hdri(name), &opts).expect("bake");
    assert!(pre.levels[0].error.is_none() && pre.levels[0].samples == 0);
    pre.levels
        .into_iter()
        .skip(1)
        .map(|level| {
            let e = level.error.expect("probes requested");
            println!(
                "{name}_256x128 {samples} samples mip {} n={:.1}: mean {:.2}% max {:.2}% ({}, {} samples)",
                level.mip,
                level.exponent,
                100.0 * e.mean_rel,
                100.0 * e.max_rel,
                if level.summed { "summed" } else { "sampled" },
                level.samples,
            );
            assert_eq!(e.probes, 24);
            (level, e)
        })
        .collect()
}

#[test]
fn prefiltered_levels_match_brute_force_on_real_hdris() {
    // name, then (mean, max) limits for mips 1..=4 (n = 510, 30, 4.3, 0) at 512 samples: the
    // measured values printed below rounded up to the next 0.5 / 1 percentage point (the
    // limits of the sampled filter these levels had before were 1.5-5.5% mean, 2-20% max).
    // Mip 1's lobe is only ~2 source texels wide at 256x128, so its reference is itself coarse.
    let cases: [(&str, [(f64, f64); 4]); 2] = [
        (
            "courtyard",
            [(0.015, 0.09), (0.005, 0.02), (0.01, 0.03), (0.005, 0.01)],
        ),
        (
            "city",
            [(0.005, 0.02), (0.005, 0.01), (0.005, 0.005), (0.005, 0.005)],
        ),
    ];
    for (name, limits) in cases {
        // Every level summed: over the 64-texel level for n = 510 (the source's limit, a
        // quarter of its width), 32 for n = 30, 16 for the rest; samples = texels in the cap.
        for ((level, e), ((mean, max), face)) in level_errors(name, 5, 512)
            .into_iter()
            .zip(limits.into_iter().zip([64, 32, 16, 16]))
        {
            assert!(level.summed, "mip {}", level.mip);
            assert_eq!(
                level.samples,
                cap_texels(level.exponent, face),
                "mip {}",
                level.mip
            );
            assert!(
                e.mean_rel <= mean && e.max_rel <= max,
                "{name} mip {}: {e:?}",
                level.mip
            );
        }
    }
}

#[test]
fn sampled_levels_match_brute_force_where_the_budget_is_too_small_to_sum() {
    // 16 samples: n = 510 and 30 are too sharp for the cube level their budget allows (its
    // texel wider than the lobe's half-maximum angle) and are sampled from the cube pyramid;
    // n = 4.3 and 0 are summed over the 4-texel level. (mean, max) limits: measured, rounded
    // up as above.
    let limits = [(0.085, 0.88), (0.34, 2.63), (0.095, 0.43), (0.04, 0.07)];
    for ((level, e), (mean, max)) in level_errors("courtyard", 5, 16).into_iter().zip(limits) {
        assert_eq!(level.summed, level.mip >= 3, "mip {}", level.mip);
        assert!(
            e.mean_rel <= mean && e.max_rel <= max,
            "mip {}: {e:?}",
            level.mip
        );
    }
    // 9 levels: mip 1 (n = 8190) is too sharp for the 64-texel cube the source allows, and for
    // the cube pyramid's texel at 512 samples: sampled from the equirect pyramid.
    let (level, e) = &level_errors("courtyard", 9, 512)[0];
    assert!(!level.summed && level.samples == 512);
    assert!(e.mean_rel <= 0.08 && e.max_rel <= 0.43, "{e:?}");
}
