//! Small deterministic sampling helpers shared by the bakers.
//!
//! Everything here is seeded explicitly so that bakes are reproducible whatever the number of
//! rayon threads (each work item derives its own stream from its index).

use glam::{DVec3, Vec3};

/// The basis the bakers sample around a normal: the assets crate's, which MikkTSpace fallbacks
/// use too.
pub(crate) use shadeloom_assets::env::orthonormal_basis;

/// SplitMix64 (Steele et al. 2014): a tiny, statistically solid generator. Used to derive
/// per-item Cranley-Patterson offsets, not as a long stream, so its period is irrelevant.
#[derive(Clone, Debug)]
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 24 bits, exactly representable as f32.
    pub(crate) fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }
}

/// Van der Corput radical inverse in base 2, in [0, 1).
pub(crate) fn radical_inverse_base2(i: u32) -> f32 {
    i.reverse_bits() as f32 * (1.0 / 4_294_967_296.0)
}

/// Point `i` of the `n`-point Hammersley set in [0, 1)^2.
pub(crate) fn hammersley(i: u32, n: u32) -> (f32, f32) {
    ((i as f32 + 0.5) / n as f32, radical_inverse_base2(i))
}

/// Cosine-weighted direction on the hemisphere around +Z (Malley's method), from (u1, u2) in
/// [0,1)^2. pdf = cos(theta) / pi.
pub(crate) fn cosine_hemisphere(u1: f32, u2: f32) -> Vec3 {
    let r = u1.sqrt();
    let phi = std::f32::consts::TAU * u2;
    let (s, c) = phi.sin_cos();
    Vec3::new(r * c, r * s, (1.0 - u1).max(0.0).sqrt())
}

/// `n` nearly uniform unit directions on the sphere (Fibonacci lattice), in f64.
pub(crate) fn fibonacci_sphere(n: usize) -> Vec<DVec3> {
    let golden = std::f64::consts::PI * (3.0 - 5.0f64.sqrt());
    (0..n)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - y * y).max(0.0).sqrt();
            let phi = golden * i as f64;
            DVec3::new(r * phi.cos(), y, r * phi.sin())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_orthonormal_including_negative_z() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(0.3, -0.4, -0.866).normalize(),
            Vec3::new(1e-7, 0.0, -1.0).normalize(),
        ] {
            let (t, b) = orthonormal_basis(n);
            assert!((t.length() - 1.0).abs() < 1e-5, "{n:?}");
            assert!((b.length() - 1.0).abs() < 1e-5, "{n:?}");
            assert!(t.dot(n).abs() < 1e-5 && b.dot(n).abs() < 1e-5 && t.dot(b).abs() < 1e-5);
            // Right-handed: t x b = n, so samples built from (t, b, n) keep their orientation.
            assert!(t.cross(b).dot(n) > 0.999, "{n:?}");
        }
    }

    #[test]
    fn cosine_hemisphere_mean_cosine_is_two_thirds() {
        // E[cos] under pdf cos/pi is (1/pi) * integral cos^2 = 2/3.
        let n = 4096;
        let mean: f64 = (0..n)
            .map(|i| {
                let (a, b) = hammersley(i, n);
                cosine_hemisphere(a, b).z as f64
            })
            .sum::<f64>()
            / n as f64;
        assert!((mean - 2.0 / 3.0).abs() < 1e-3, "{mean}");
    }
}
