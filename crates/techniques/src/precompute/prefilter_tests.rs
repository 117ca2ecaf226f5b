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
    let plain = prefilter_with(&env, &opts, false).expect("bake");
    let lit = prefilter_specular(&env, &opts).expect("bake");
    // (mean, max) limits with the sun integrated exactly: measured, rounded up.
    let limits = [(3, 0.0075, 0.05), (4, 0.0075, 0.06), (5, 0.005, 0.05)];
    for (mip, mean, max) in limits {
        let (pm, px) = errors(&plain, mip);
        let (lm, lx) = errors(&lit, mip);
        println!(
            "sunrise mip {mip} (n = {:.1}): filtered IS mean {:.2}% max {:.2}%; sun exact mean {:.2}% max {:.2}%",
            lit.levels[mip].exponent,
            100.0 * pm,
            100.0 * px,
            100.0 * lm,
            100.0 * lx
        );
        assert!(lm <= mean && lx <= max, "mip {mip}: {lm} {lx}");
        // The plain sampling is what the issue measured; it fails these limits.
        assert!(pm > mean || px > max, "mip {mip}: {pm} {px}");
    }
}

#[test]
fn importance_sampled_levels_match_brute_force_on_real_hdris() {
    // name, then (mean, max) limits for mips 1..=4 (n = 510, 30, 4.3, 0): the measured
    // values printed below rounded up to the next 0.5 / 1 percentage point. Mip 1's lobe
    // is only ~2 source texels wide at 256x128, so its reference is itself coarse.
    let cases: [(&str, [(f64, f64); 4]); 2] = [
        (
            "courtyard",
            [(0.015, 0.11), (0.02, 0.12), (0.03, 0.20), (0.01, 0.02)],
        ),
        (
            "city",
            [(0.005, 0.02), (0.01, 0.06), (0.025, 0.17), (0.055, 0.20)],
        ),
    ];
    for (name, limits) in cases {
        let env = hdri(name);
        let opts = PrefilterOptions {
            base_size: 32,
            levels: 5,
            samples: 512,
            error_probes: 24,
            progress: false,
        };
        let pre = prefilter_specular(&env, &opts).expect("bake");
        assert!(pre.levels[0].error.is_none() && pre.levels[0].samples == 0);
        for (level, (mean, max)) in pre.levels[1..].iter().zip(limits) {
            let e = level.error.expect("probes requested");
            println!(
                "{name}_256x128 mip {} r={:.2} n={:.1}: mean {:.2}% max {:.2}% ({} samples, {} probes)",
                level.mip,
                level.roughness,
                level.exponent,
                100.0 * e.mean_rel,
                100.0 * e.max_rel,
                level.samples,
                e.probes
            );
            // Sampled levels take the 512 samples; the widest lobe (mip 4, n = 0) is summed
            // over the 16-texel level of the 64-texel source cube instead (6 x 16^2 texels).
            assert_eq!(e.probes, 24);
            assert_eq!(level.summed, level.mip == 4, "mip {}", level.mip);
            let want = if level.summed { 6 * 16 * 16 } else { 512 };
            assert_eq!(level.samples, want, "mip {}", level.mip);
            assert!(
                e.mean_rel <= mean && e.max_rel <= max,
                "{name} mip {}: {e:?}",
                level.mip
            );
        }
    }
}
