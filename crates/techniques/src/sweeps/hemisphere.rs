//! Hemisphere ambient: the sky weight of each form against the exact sky view factor
//! (1 + cos θ)/2 of a Lambertian surface.

use super::{NodeSpec, Sweep, Unit, VariantRow};
use crate::hemisphere_ambient::{
    HemisphereAmbient, HemisphereForm, sky_view_factor, sky_weight_from_cos,
};

/// Max |weight - view factor| over θ in 0..=180° (0.1° steps), and the θ where it occurs.
pub fn max_error(form: HemisphereForm) -> (f64, f64) {
    let (mut max, mut at) = (0.0f64, 0.0f64);
    for d in 0..=1800 {
        let theta = (f64::from(d) / 10.0).to_radians();
        let e = (f64::from(sky_weight_from_cos(form, theta.cos() as f32)) - sky_view_factor(theta))
            .abs();
        if e > max {
            (max, at) = (e, theta.to_degrees());
        }
    }
    (max, at)
}

pub fn sweep() -> Sweep {
    let variants = [
        (
            "cosine",
            HemisphereForm::Cosine,
            HemisphereAmbient::cosine(),
        ),
        (
            "legacy-sin (Rost)",
            HemisphereForm::LegacySin,
            HemisphereAmbient::legacy_sin(),
        ),
    ]
    .into_iter()
    .map(|(name, form, node)| {
        let (max, at) = max_error(form);
        VariantRow {
            variant: name.into(),
            node: Some(NodeSpec::of(&node, &[])),
            errors: vec![Some(max), Some(at)],
        }
    })
    .collect();
    Sweep::new(
        crate::hemisphere_ambient::KIND,
        "hemisphere-ambient",
        "Sky weight against the exact sky view factor (1 + cos θ)/2 of a Lambertian surface, θ \
         in 0..180° (0.1° steps).",
        [("max err", Unit::Absolute), ("at θ", Unit::Degrees)],
        variants,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hemisphere_ambient::LEGACY_MAX_ERROR;

    #[test]
    fn cosine_is_exact_and_legacy_peaks_at_45_or_135_degrees() {
        let s = sweep();
        let cosine = s.variants[0].errors[0].unwrap();
        assert!(cosine < 1e-6, "{cosine}");
        let (legacy, at) = (
            s.variants[1].errors[0].unwrap(),
            s.variants[1].errors[1].unwrap(),
        );
        assert!((legacy - LEGACY_MAX_ERROR).abs() < 1e-4, "{legacy}");
        assert!(
            (at - 45.0).abs() < 0.05 || (at - 135.0).abs() < 0.05,
            "{at}"
        );
    }
}
