//! Precomputation from real data: what the IBL, SH and AO nodes consume.
//!
//! The data the bakers read and write lives in `shadeloom_assets`: environment images
//! (`shadeloom_assets::env`: `.hdr` / `.exr` input and output, six cube faces, the direction
//! conventions shared with the `env-lookup` node, equirect <-> cube resampling, exact texel
//! solid angles) and the one mesh type (`shadeloom_assets::MeshData`: OBJ and glTF loading,
//! normals, MikkTSpace tangents). The image types and conventions the bakers take are
//! re-exported here, as their signatures name them.
//!
//! * [`sh`]: spherical-harmonic projection (orders 1..=3), irradiance evaluation, windowing.
//! * [`irradiance`]: small irradiance cube maps, brute force (the reference) and from SH.
//! * [`lights`]: dominant-light (sun) extraction: residual SH9 plus directional lights.
//! * [`lights_fit`]: `LitSh`, the residual SH9 and those lights fitted to the brute-force
//!   irradiance (relative error), the bake of `bake-sh --extract-lights N`.
//! * [`diffuse_error`]: irradiance error measures (mean relative, sMAPE, max, negatives) and the
//!   diffuse variants compared on them.
//! * [`prefilter`]: Phong-lobe prefiltered specular cube mip chains (summed over a cube level
//!   where the sample budget allows, importance sampled where not); `lobe_sum` its culled
//!   direct sums.
//! * [`ggx`]: GGX-prefiltered specular chains and the split-sum DFG table (the `pbr` node's).
//! * [`ao`]: ambient-occlusion baking per vertex and per lightmap texel.
//! * [`occlusion`]: the any-hit ray queries AO casts (hierarchy built by `obvhs`, laid out as a
//!   4-wide BVH with shared-origin ray sets).
//!
//! # Conventions (one place; the modules repeat only what they add)
//!
//! * World: right-handed, **Y up** (as glTF).
//! * Equirect (latitude-longitude) images: `u = 0.5 + atan2(d.z, d.x) / (2 pi)`,
//!   `v = 0.5 - asin(d.y) / pi`. `v = 0` is the top row of the image and looks at +Y; the centre
//!   of the image (`u = 0.5, v = 0.5`) looks at +X; `u = 0.75` looks at +Z; the seam `u = 0 / 1`
//!   looks at -X. See [`equirect_uv_to_dir`] and [`dir_to_equirect_uv`].
//! * Cube maps: faces in the order +X, -X, +Y, -Y, +Z, -Z with the SPEC's sc/tc/ma table
//!   (the OpenGL / Vulkan / WebGPU convention); `t = 0` is the first (top) row of each face image.
//!   Ties of the major axis go to X, then Y, then Z. See [`cube_dir_to_face_uv`].
//! * Spherical harmonics: see [`sh::SH_CONVENTION`].
//! * Radiance is linear, RGB, `f32` per channel in storage; sums are accumulated in `f64`.

pub mod ao;
pub(crate) mod cube_pyramid;
pub mod diffuse_error;
pub(crate) mod equirect_pyramid;
pub mod ggx;
pub mod ggx_error;
pub mod irradiance;
pub mod lights;
pub mod lights_fit;
pub(crate) mod lobe_sum;
pub mod occlusion;
pub mod prefilter;
pub(crate) mod sampling;
pub mod sh;

pub use sh::{SH_CONVENTION, ShCoefficients, ShError, Window, irradiance_from_sh9, sh_basis};
pub use shadeloom_assets::env::{
    CubeFace, CubeImage, EnvError, EquirectImage, LoadedEnv, NonFinitePolicy, SanitizeReport,
    cube_dir_to_face_uv, cube_face_uv_to_dir, dir_to_equirect_uv, equirect_uv_to_dir,
};

/// The eight bundled 256x128 HDRIs (`assets/hdri/`), for the tests of this module's bakes.
#[cfg(test)]
pub(crate) mod bundled {
    pub(crate) const HDRIS: [&str; 8] = [
        "city",
        "courtyard",
        "forest",
        "interior",
        "night",
        "studio",
        "sunrise",
        "sunset",
    ];

    /// `assets/hdri/{name}_256x128.hdr`.
    pub(crate) fn hdri(name: &str) -> super::EquirectImage {
        shadeloom_assets::env::load_equirect(format!(
            "{}/../../assets/hdri/{name}_256x128.hdr",
            env!("CARGO_MANIFEST_DIR")
        ))
        .expect("bundled HDRI")
        .image
    }

    /// Every texel of `cube` is `want` (red and blue within 1e-4).
    pub(crate) fn assert_constant(cube: &super::CubeImage, want: [f32; 3]) {
        for face in super::CubeFace::ALL {
            for t in cube.face(face) {
                assert!(
                    (t[0] - want[0]).abs() < 1e-4 && (t[2] - want[2]).abs() < 1e-4,
                    "{t:?}"
                );
            }
        }
    }
}
