//! **hemisphere-ambient**: hemisphere (sky / ground) lighting.
//!
//! # Formula
//!
//! `color = mix(ground, sky, a)` with `cos(theta) = N . S` (N the unit normal, S the unit sky
//! direction, both world space) and the sky weight `a`:
//! * `form: "cosine"` (default): `a = (1 + cos theta) / 2`. This is exact: it is the fraction
//!   of the cosine-weighted hemisphere around N that sees the sky (the isotropic sky view
//!   factor), so a Lambertian surface under a uniform sky hemisphere over a uniform ground
//!   hemisphere has outgoing radiance `albedo * mix(ground, sky, a)`. The lecture calls it "the
//!   approximation".
//! * `form: "legacy-sin"`: `a = 1 - sin(theta) / 2` for `theta <= 90 deg`, `sin(theta) / 2`
//!   beyond (the form of Rost's *OpenGL Shading Language*, the lecture's "exact" one). It is
//!   *not* the irradiance: it is up to 0.207 away from the cosine-weighted integral, at 45 and
//!   135 degrees (0.646 vs 0.854 at 45 deg); measured against a Monte Carlo integral in the
//!   tests (see [`LEGACY_MAX_ERROR`]). Kept only for fidelity with the lecture.
//!
//! # Ports
//! * inputs: `normal` (vec3, default the world normal; need not be unit).
//! * params: `sky_color` (vec3), `ground_color` (vec3), `sky_direction` (vec3, world, default
//!   +Y; need not be unit). Radiances and the sky's direction, which hosts fill from their
//!   scene where it has them ([`SceneFeed`]: three.js's `HemisphereLight` and `AmbientLight`).
//! * outputs: `color` (vec3), `sky_weight` (f32, `a`).
//!
//! # Cost
//! No texture fetch; ~20 ALU (two safe normalizations, a dot, a mix; legacy adds a sqrt).
//!
//! # Hard cases
//! A zero or non-finite normal gives `cos theta = 0`, `a = 1/2` for both forms (the average of
//! `a` over all orientations, for the cosine form); a zero sky direction falls back to +Y;
//! huge and denormal vectors are rescaled before normalizing.

use shadeloom_core::fluent::{self, TypedNode};

use glam::Vec3;
use shadeloom_core::{Builtin, Expr, Node, NodeBuilder, ParamDomain, Registry, SceneFeed, select};

use crate::env_lookup::safe_unit;

/// Registry name.
pub const KIND: &str = "hemisphere-ambient";

/// Largest error of the legacy form against the exact sky weight: `(sqrt 2 - 1) / 2`, at 45
/// and 135 degrees.
pub const LEGACY_MAX_ERROR: f64 = 0.207_106_781_186_547_5;

shadeloom_core::option_enum! {
    /// The sky weight's formula.
    pub enum HemisphereForm {
        /// `a = (1 + cos theta) / 2`: exact for Lambertian surfaces.
        Cosine = "cosine",
        /// Rost's `1 - sin/2` / `sin/2`: the lecture's form, up to 0.21 off.
        LegacySin = "legacy-sin",
    }
}

/// The hemisphere-ambient node (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct HemisphereAmbient {
    pub form: HemisphereForm,
}

impl HemisphereAmbient {
    pub fn new(form: HemisphereForm) -> Self {
        HemisphereAmbient { form }
    }
    pub fn cosine() -> Self {
        Self::new(HemisphereForm::Cosine)
    }
    pub fn legacy_sin() -> Self {
        Self::new(HemisphereForm::LegacySin)
    }

    /// CPU reference of the `color` output.
    pub fn reference(&self, normal: Vec3, sky_direction: Vec3, sky: Vec3, ground: Vec3) -> Vec3 {
        ground.lerp(sky, sky_weight(self.form, normal, sky_direction))
    }
}

/// The `sky_direction` parameter is made unit length (zero or non-finite: +Y) on upload, so
/// the shader uses it as is instead of normalizing it per pixel.
pub const SKY_DIRECTION_DOMAIN: ParamDomain = ParamDomain::UnitVector {
    fallback: [0.0, 1.0, 0.0],
};

/// CPU reference of the `sky_weight` output (same arithmetic as the WGSL, f32), for the
/// `sky_direction` value as set (the upload's [`SKY_DIRECTION_DOMAIN`] applied here too).
pub fn sky_weight(form: HemisphereForm, normal: Vec3, sky_direction: Vec3) -> f32 {
    let n = safe_unit(normal, Vec3::ZERO);
    let s = Vec3::from_slice(&SKY_DIRECTION_DOMAIN.apply(&sky_direction.to_array()));
    // Unit n and s: |N.S| <= 1 up to rounding, which neither form needs clamped (the legacy
    // one takes sqrt(max(1 - c^2, 0))).
    sky_weight_from_cos(form, n.dot(s))
}

/// The sky weight as a function of `cos theta` in [-1, 1].
pub fn sky_weight_from_cos(form: HemisphereForm, c: f32) -> f32 {
    match form {
        HemisphereForm::Cosine => 0.5 + 0.5 * c,
        HemisphereForm::LegacySin => {
            let s = (1.0 - c * c).max(0.0).sqrt();
            if c >= 0.0 { 1.0 - 0.5 * s } else { 0.5 * s }
        }
    }
}

/// Ground truth (f64) from first principles: the cosine-weighted fraction of the hemisphere
/// around a normal at angle `theta` (radians) from the sky direction that lies above the
/// horizon plane, `(1 + cos theta) / 2`.
pub fn sky_view_factor(theta: f64) -> f64 {
    0.5 * (1.0 + theta.cos())
}

shadeloom_core::node_ports! {
    /// [`HemisphereAmbient`]'s typed handle.
    pub struct HemisphereAmbientNode for HemisphereAmbient as |_hemisphere| {
        kind: KIND;
        description: "Hemisphere lighting: color = mix(ground_color, sky_color, a), cos(theta) = N . sky_direction.";
        options {
            /// cosine: a = (1 + cos)/2, exact for Lambertian; legacy-sin: Rost's 1 - sin/2,
            /// sin/2, up to 0.21 off.
            form: HemisphereForm = HemisphereForm::Cosine;
        }
        inputs {
            normal: fluent::Vec3 = Builtin::NORMAL;
        }
        outputs {
            color: fluent::Vec3;
            sky_weight: f32;
        }
        params {
            sky_color: [f32; 3] = [0.60, 0.70, 0.90], scene SceneFeed::HemisphereSky;
            ground_color: [f32; 3] = [0.20, 0.17, 0.13], scene SceneFeed::HemisphereGround;
            sky_direction: [f32; 3] = [0.0, 1.0, 0.0], domain SKY_DIRECTION_DOMAIN,
                scene SceneFeed::HemisphereUp;
        }
    }
}

impl Node for HemisphereAmbient {
    shadeloom_core::declared_node!(signature);

    fn emit(&self, b: &mut NodeBuilder<'_>) {
        // A builtin normal is already unit (zero: cos 0, the neutral weight); the sky direction
        // arrives unit (SKY_DIRECTION_DOMAIN).
        let normal = b.input(Self::INPUTS.normal);
        let n = b.robust_normalize("n", normal, Expr::vec3(0.0, 0.0, 0.0));
        let sky_direction = b.param(Self::PARAMS.sky_direction);
        let c = b.let_("cos", n.dot(&sky_direction));
        let a = match self.form {
            HemisphereForm::Cosine => 0.5 + 0.5 * &c,
            // Rost's form, continuous at 90 degrees (both branches give 1/2 there).
            HemisphereForm::LegacySin => {
                let sn = b.let_("sin", (1.0 - &c * &c).max(&Expr::f32(0.0)).sqrt());
                select(&(0.5 * &sn), &(1.0 - 0.5 * &sn), &c.ge(&Expr::f32(0.0)))
            }
        };
        let w = b.output(Self::OUTPUTS.sky_weight, a);
        let (ground, sky) = (
            b.param(Self::PARAMS.ground_color),
            b.param(Self::PARAMS.sky_color),
        );
        b.output(Self::OUTPUTS.color, ground.mix(&sky, &w));
    }
}

pub fn register(r: &mut Registry) {
    r.register_declared::<HemisphereAmbient>();
}

#[cfg(test)]
mod tests {
    use super::*;
    use shadeloom_core::Options;
    use shadeloom_core::declare::DeclaredNode;
    use shadeloom_core::probe::validate_node;
    use std::f64::consts::PI;
    use std::sync::Arc;

    /// SplitMix64: deterministic, so the Monte Carlo numbers are reproducible.
    struct Rng(u64);
    impl Rng {
        fn next_f64(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Monte Carlo estimate (mean, standard error) of the Lambertian sky weight for a normal at
    /// `theta` from the sky: the environment is 1 (sky) above the plane y = 0 and 0 (ground)
    /// below; directions are drawn uniformly over the hemisphere around N and weighted by
    /// cos / pi, i.e. E / pi of the two-color environment, independent of the closed form.
    fn mc_sky_weight(theta: f64, samples: usize, rng: &mut Rng) -> (f64, f64) {
        let n = glam::DVec3::new(theta.sin(), theta.cos(), 0.0);
        let t = glam::DVec3::Z;
        let b = n.cross(t);
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..samples {
            let z = rng.next_f64(); // cos of the angle to N, uniform over the hemisphere
            let phi = 2.0 * PI * rng.next_f64();
            let r = (1.0 - z * z).max(0.0).sqrt();
            let w = n * z + t * (r * phi.cos()) + b * (r * phi.sin());
            // Uniform hemisphere pdf 1/(2 pi): estimator of (1/pi) * integral L cos dw.
            let f = if w.y > 0.0 { 2.0 * z } else { 0.0 };
            sum += f;
            sum2 += f * f;
        }
        let mean = sum / samples as f64;
        let var = (sum2 / samples as f64 - mean * mean).max(0.0);
        (mean, (var / samples as f64).sqrt())
    }

    #[test]
    fn cosine_form_agrees_with_monte_carlo_and_legacy_error_is_measured() {
        let mut rng = Rng(0x5eed);
        let samples = 200_000;
        let mut legacy_max = (0.0f64, 0.0f64);
        println!("theta  MC(+-se)          cosine   legacy   legacy-MC");
        for deg in (0..=180).step_by(15) {
            let theta = (deg as f64).to_radians();
            let (mc, se) = mc_sky_weight(theta, samples, &mut rng);
            let c = theta.cos() as f32;
            let cosine = f64::from(sky_weight_from_cos(HemisphereForm::Cosine, c));
            let legacy = f64::from(sky_weight_from_cos(HemisphereForm::LegacySin, c));
            println!(
                "{deg:>5}  {mc:.4}(+-{se:.4})  {cosine:.4}   {legacy:.4}   {:+.4}",
                legacy - mc
            );
            // 5 standard errors plus f32 rounding: a failure is a formula error, not noise.
            assert!(
                (cosine - mc).abs() < 5.0 * se + 1e-6,
                "{deg}: {cosine} vs {mc}"
            );
            assert!((cosine - sky_view_factor(theta)).abs() < 1e-6);
            if (legacy - mc).abs() > legacy_max.0 {
                legacy_max = ((legacy - mc).abs(), deg as f64);
            }
        }
        // The legacy form's worst error sits at 45 / 135 degrees and is (sqrt 2 - 1)/2.
        let (err, at) = legacy_max;
        println!("legacy max |error| {err:.4} at {at} deg");
        assert!((err - LEGACY_MAX_ERROR).abs() < 0.01, "{err}");
        assert!(at == 45.0 || at == 135.0, "{at}");
    }

    #[test]
    fn lecture_numbers_at_45_degrees() {
        let c = std::f32::consts::FRAC_1_SQRT_2;
        let legacy = sky_weight_from_cos(HemisphereForm::LegacySin, c);
        let cosine = sky_weight_from_cos(HemisphereForm::Cosine, c);
        assert_eq!(format!("{legacy:.3} {cosine:.3}"), "0.646 0.854");
        // Dense scan: the closed-form maximum of the legacy error.
        let worst = (0..=18000)
            .map(|i| {
                let c = ((i as f64) * PI / 18000.0).cos() as f32;
                (sky_weight_from_cos(HemisphereForm::LegacySin, c)
                    - sky_weight_from_cos(HemisphereForm::Cosine, c))
                .abs()
            })
            .fold(0.0f32, f32::max);
        assert!(
            (f64::from(worst) - LEGACY_MAX_ERROR).abs() < 1e-5,
            "{worst}"
        );
    }

    #[test]
    fn both_forms_are_continuous_and_monotonic_in_theta() {
        for form in [HemisphereForm::Cosine, HemisphereForm::LegacySin] {
            assert_eq!(sky_weight_from_cos(form, 1.0), 1.0);
            assert_eq!(sky_weight_from_cos(form, -1.0), 0.0);
            assert_eq!(sky_weight_from_cos(form, 0.0), 0.5);
            let mut prev = 1.0f32;
            for i in 0..=1000 {
                let c = (i as f32 * std::f32::consts::PI / 1000.0).cos();
                let a = sky_weight_from_cos(form, c);
                assert!(a <= prev + 1e-6 && (0.0..=1.0).contains(&a), "{form:?} {c}");
                prev = a;
            }
        }
    }

    #[test]
    fn adversarial_inputs_stay_finite_and_in_range() {
        let bad = [
            Vec3::ZERO,
            Vec3::splat(1e-40),
            Vec3::splat(1e30),
            Vec3::new(f32::MAX, -f32::MAX, f32::MAX),
            Vec3::new(f32::INFINITY, 0.0, 0.0),
            Vec3::new(0.0, f32::NAN, 0.0),
            -Vec3::Y,
        ];
        for form in [HemisphereForm::Cosine, HemisphereForm::LegacySin] {
            for n in bad {
                for s in bad {
                    let a = sky_weight(form, n, s);
                    // In [0, 1] up to the rounding of a dot product of unit vectors.
                    assert!(
                        a.is_finite() && (-1e-6..=1.0 + 1e-6).contains(&a),
                        "{n} {s}"
                    );
                }
            }
            // Degenerate normal: the neutral weight; degenerate sky: +Y.
            assert_eq!(sky_weight(form, Vec3::ZERO, Vec3::Y), 0.5);
            assert_eq!(sky_weight(form, Vec3::Y * 1e-40, Vec3::ZERO), 1.0);
            assert_eq!(sky_weight(form, Vec3::Y * 1e35, Vec3::Y * 3.0), 1.0);
        }
        let node = HemisphereAmbient::cosine();
        let c = node.reference(Vec3::X, Vec3::Y, Vec3::ONE, Vec3::ZERO);
        assert!((c - Vec3::splat(0.5)).abs().max_element() < 1e-6);
    }

    #[test]
    fn both_forms_validate_and_options_round_trip() {
        for node in [HemisphereAmbient::cosine(), HemisphereAmbient::legacy_sin()] {
            assert_eq!(
                HemisphereAmbient::from_options(&node.options()).unwrap(),
                node
            );
            validate_node(Arc::new(node)).unwrap_or_else(|e| panic!("{e}"));
        }
        assert!(HemisphereAmbient::from_options(&Options::new().with("form", "sin")).is_err());
        assert!(HemisphereAmbient::from_options(&Options::new().with("from", "cosine")).is_err());
    }

    #[test]
    fn example_material_compiles_for_every_target() {
        // The legacy form takes sin from cos with one square root; the cosine form none.
        let cosine = crate::test_support::check_example("hemisphere.ron");
        assert_eq!(shadeloom_core::inspect::fragment(&cosine).math("Sqrt"), 0);
        let legacy = crate::test_support::check_example("hemisphere_legacy.ron");
        assert_eq!(shadeloom_core::inspect::fragment(&legacy).math("Sqrt"), 1);
    }

    /// The shader reads `sky_direction` without normalizing it: the uniform write must.
    #[test]
    fn sky_direction_is_made_unit_when_written() {
        let m = crate::test_support::check_example("hemisphere.ron");
        // One normalization per pixel, the interpolated normal's (core's inverseSqrt guard);
        // none of the uniform (a robust one would add abs and max of its components).
        let fragment = shadeloom_core::inspect::fragment(&m);
        assert_eq!(fragment.math("InverseSqrt"), 1, "{fragment:?}");
        assert_eq!(fragment.math("Abs"), 0, "{fragment:?}");
        let field = m
            .reflection
            .uniforms
            .iter()
            .find(|u| u.param == "sky_direction")
            .expect("sky_direction uniform");
        assert_eq!(field.domain, SKY_DIRECTION_DOMAIN);
        assert!(m.reflection.to_json().contains("unit_vector"));
        let read = |bytes: &[u8]| -> Vec<f32> {
            (0..3)
                .map(|i| {
                    let at = field.offset as usize + 4 * i;
                    f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap())
                })
                .collect()
        };
        let mut bytes = m.reflection.default_uniform_bytes();
        for (set, stored) in [
            ([0.0, 5.0, 0.0], [0.0, 1.0, 0.0]),
            ([3.0, 0.0, -4.0], [0.6, 0.0, -0.8]),
            ([0.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ] {
            m.reflection
                .write_uniform(&mut bytes, &field.name, &set)
                .unwrap();
            let got = read(&bytes);
            assert!(
                got.iter().zip(stored).all(|(g, s)| (g - s).abs() < 1e-6),
                "{set:?} -> {got:?}"
            );
        }
    }
}
