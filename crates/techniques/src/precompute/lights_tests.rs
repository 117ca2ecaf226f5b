use super::*;
use crate::precompute::bundled::{HDRIS, hdri};
use crate::precompute::diffuse_error::{IrradianceError, irradiance_error, reference_irradiance};
use crate::precompute::irradiance::RadianceSamples;
use crate::precompute::lights_fit::LitSh;
use crate::precompute::sh::project_equirect;
use glam::Vec3;
use rayon::prelude::*;

/// Sky gradient over a dark ground plus a sun disc of `radius_deg` at `sun` (1e4 x the sky).
fn sun_sky(sun: Vec3, radius_deg: f32) -> EquirectImage {
    let cos_r = radius_deg.to_radians().cos();
    EquirectImage::from_fn(256, 128, move |d| {
        let sky = if d.y >= 0.0 {
            [0.4 + 0.6 * d.y, 0.5 + 0.6 * d.y, 1.0]
        } else {
            [0.1, 0.08, 0.05]
        };
        if d.dot(sun) > cos_r {
            sky.map(|c| c + 1.0e4)
        } else {
            sky
        }
    })
}

#[test]
fn a_synthetic_sun_is_found_measured_and_removed() {
    let sun = Vec3::new(0.5, 0.6, -0.3).normalize();
    let env = sun_sky(sun, 3.0);
    let ex = extract_lights(&env, &LightOptions::default());
    assert_eq!(ex.lights.len(), 1, "{:?}", ex.lights);
    let light = &ex.lights[0];
    let angle = light.dir().angle_between(sun.as_dvec3()).to_degrees();
    // Truth from the texels themselves: what the disc adds, as a vector irradiance.
    let (w, h) = (env.width(), env.height());
    let mut v = DVec3::ZERO;
    let mut omega = 0.0;
    for y in 0..h {
        for x in 0..w {
            let d = env.texel_dir(x, y);
            if env.texel(x, y)[2] > 100.0 {
                v += d.as_dvec3() * 1.0e4 * env.texel_solid_angle(y);
                omega += env.texel_solid_angle(y);
            }
        }
    }
    println!(
        "synthetic sun: {angle:.3} deg off, power {:?} (truth {:.1}), radius {:.2} deg, {} texels",
        light.power,
        v.length(),
        light.angular_radius.to_degrees(),
        light.texels
    );
    // The texels' own centroid (what the image holds), and the disc's centre within a tenth
    // of a 1.4-degree texel.
    let off_centroid = light.dir().angle_between(v).to_degrees();
    println!("synthetic sun: {off_centroid:.4} deg from the texels' vector irradiance");
    assert!(off_centroid < 0.01 && angle < 0.2, "{off_centroid} {angle}");
    for p in light.power {
        // The fill is the sky around the disc, not the sky under it: a fraction of a percent.
        assert!((p - v.length()).abs() < 2e-3 * v.length(), "{p}");
    }
    assert!((light.solid_angle - omega).abs() < 1e-12);
    assert!((light.angular_radius.to_degrees() - 3.0).abs() < 0.3);
    // The residual holds no texel brighter than the sky.
    let peak = ex
        .residual
        .texels()
        .iter()
        .flatten()
        .fold(0.0f32, |a, &b| a.max(b));
    assert!(peak <= 1.6, "{peak}");
    // Irradiance: under 1% where SH9 alone is far off (what is left sits within the disc's
    // 3 degrees of the terminator, where a delta differs from the disc).
    let reference = reference_irradiance(&env, 400);
    let lit = LitSh::bake(&env, &LightOptions::default()).expect("bake");
    let sh9 = project_equirect(&env, 2).expect("sh");
    let e = irradiance_error(&reference, |n| lit.irradiance(n));
    let e_sh9 = irradiance_error(&reference, |n| sh9.irradiance(n));
    println!("synthetic sun: lit {e:?}\n               sh9 {e_sh9:?}");
    assert!(e.mean_rel < 0.01 && e.negative == 0, "{e:?}");
    assert!(e_sh9.mean_rel > 0.3 && e_sh9.negative > 0, "{e_sh9:?}");
}

#[test]
fn lights_plus_residual_conserve_the_irradiance_of_every_normal_that_sees_the_light() {
    // E(n) = n . V exactly when the whole region is above the horizon of n.
    let env = hdri("sunrise");
    let ex = extract_lights(&env, &LightOptions::default());
    assert!(!ex.lights.is_empty());
    let full = RadianceSamples::from_equirect(&env);
    let rest = RadianceSamples::from_equirect(&ex.residual);
    let mut checked = 0;
    for d in crate::precompute::sampling::fibonacci_sphere(300) {
        let margin = ex
            .lights
            .iter()
            .map(|l| d.dot(l.dir()) - (l.angular_radius * 3.0).sin())
            .fold(f64::INFINITY, f64::min);
        if margin <= 0.0 {
            continue;
        }
        let n = d.as_vec3();
        let mut e = rest.irradiance(n);
        for l in &ex.lights {
            let li = l.irradiance(d);
            for c in 0..3 {
                e[c] += li[c];
            }
        }
        let truth = luminance(full.irradiance(n));
        assert!(
            (luminance(e) - truth).abs() < 1e-4 * truth,
            "{n}: {} vs {truth}",
            luminance(e)
        );
        checked += 1;
    }
    assert!(checked > 50, "{checked}");
}

struct Row {
    name: &'static str,
    lights: usize,
    sh9: IrradianceError,
    projected: IrradianceError,
    lit: IrradianceError,
    not_removed: IrradianceError,
    twice: IrradianceError,
    min_dense: f64,
}

/// The figures of `bake-sh --extract-lights 6` on the eight bundled HDRIs (run with
/// `--nocapture` for the table), next to the residual only projected (`LitSh::project`).
#[test]
fn fitted_lights_reach_one_percent_on_every_bundled_hdri() {
    let opts = LightOptions::default();
    let dense = crate::precompute::sampling::fibonacci_sphere(20_000);
    let rows: Vec<Row> = HDRIS
        .par_iter()
        .map(|&name| {
            let env = hdri(name);
            let reference = reference_irradiance(&env, 400);
            let lit = LitSh::bake(&env, &opts).expect("bake");
            let projected = LitSh::project(&env, &opts).expect("projection");
            let sh9 = project_equirect(&env, 2).expect("sh");
            // Wrong bakes: the lights kept in the image's SH as well, or added twice.
            let not_removed = LitSh {
                sh: sh9.clone(),
                lights: lit.lights.clone(),
            };
            let mut doubled = lit.lights.clone();
            doubled.extend(lit.lights.iter().cloned());
            let twice = LitSh {
                sh: lit.sh.clone(),
                lights: doubled,
            };
            let min_dense = dense
                .iter()
                .map(|d| luminance(lit.irradiance(d.as_vec3())))
                .fold(f64::INFINITY, f64::min);
            Row {
                name,
                lights: lit.lights.len(),
                sh9: irradiance_error(&reference, |n| sh9.irradiance(n)),
                projected: irradiance_error(&reference, |n| projected.irradiance(n)),
                lit: irradiance_error(&reference, |n| lit.irradiance(n)),
                not_removed: irradiance_error(&reference, |n| not_removed.irradiance(n)),
                twice: irradiance_error(&reference, |n| twice.irradiance(n)),
                min_dense,
            }
        })
        .collect();
    let pct = |v: f64| format!("{:.2}%", 100.0 * v);
    println!(
        "\nSH9 + 6 fitted lights vs brute force (256x128, 400 normals, luminance)\n\
         {:<10} {:>6} | {:>8} {:>8} | {:>9} {:>8} | {:>8} {:>8} {:>8} {:>4} | {:>8} | {:>11} {:>8}",
        "hdri",
        "lights",
        "sh9 mean",
        "max",
        "proj mean",
        "max",
        "fit mean",
        "sMAPE",
        "max",
        "neg",
        "min E",
        "not removed",
        "twice"
    );
    for r in &rows {
        println!(
            "{:<10} {:>6} | {:>8} {:>8} | {:>9} {:>8} | {:>8} {:>8} {:>8} {:>4} | {:>8.4} | {:>11} {:>8}",
            r.name,
            r.lights,
            pct(r.sh9.mean_rel),
            pct(r.sh9.max_rel),
            pct(r.projected.mean_rel),
            pct(r.projected.max_rel),
            pct(r.lit.mean_rel),
            pct(r.lit.smape),
            pct(r.lit.max_rel),
            r.lit.negative,
            r.min_dense,
            pct(r.not_removed.mean_rel),
            pct(r.twice.mean_rel)
        );
    }
    for r in &rows {
        let name = r.name;
        // The goal, on normals the fit never saw.
        assert!(r.lit.mean_rel <= 0.01, "{name}: {:?}", r.lit);
        assert!(
            r.lit.mean_rel <= r.projected.mean_rel,
            "{name}: {:?}",
            r.lit
        );
        assert_eq!(r.lit.negative, 0, "{name}");
        assert!(r.min_dense > 0.0, "{name}: E = {} somewhere", r.min_dense);
        // A light left in the SH as well, or added twice, must show.
        assert!(r.twice.mean_rel > 0.02, "{name}: {:?}", r.twice);
        assert!(r.not_removed.mean_rel > 0.02, "{name}: {:?}", r.not_removed);
    }
    // The projected residual misses the goal where the bright sky is no sun (courtyard 4.6%,
    // forest 2.1%, with lights of at most 0.2 sr): the fit is what reaches it.
    assert!(rows.iter().filter(|r| r.projected.mean_rel > 0.01).count() >= 3);
    // The sun HDRIs: SH9 alone is far off.
    let sunrise = &rows[6];
    assert!(sunrise.sh9.mean_rel > 0.2 && sunrise.sh9.negative > 0);
    assert!(sunrise.lit.mean_rel < sunrise.sh9.mean_rel / 20.0);
}

#[test]
fn degenerate_environments_give_no_lights() {
    // All black: nothing is bright, nothing to fill.
    let black = EquirectImage::from_fn(16, 8, |_| [0.0; 3]);
    let ex = extract_lights(&black, &LightOptions::default());
    assert!(ex.lights.is_empty() && ex.residual == black);
    // Constant: nothing is above 50 x the median.
    let flat = EquirectImage::from_fn(16, 8, |_| [2.0; 3]);
    assert!(
        extract_lights(&flat, &LightOptions::default())
            .lights
            .is_empty()
    );
    // Mostly black with one lit texel (median 0: the mean stands in).
    let mut texels = vec![[0.0f32; 3]; 16 * 8];
    texels[3 * 16 + 5] = [100.0; 3];
    let one = EquirectImage::new(16, 8, texels).expect("image");
    let ex = extract_lights(&one, &LightOptions::default());
    assert_eq!(ex.lights.len(), 1);
    assert_eq!(ex.median_luminance, 0.0);
    assert!(ex.residual.texels().iter().all(|t| *t == [0.0; 3]));
    // max_lights 0 keeps everything in the residual.
    let none = LightOptions {
        max_lights: 0,
        ..LightOptions::default()
    };
    assert!(extract_lights(&one, &none).lights.is_empty());
}
