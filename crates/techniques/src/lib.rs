//! shadeloom-techniques: the lighting techniques of the lecture as graph nodes. One module per
//! technique holds its node(s), its WGSL, its CPU reference (Rust, glam) and its hard-case
//! tests; [`precompute`] turns real data (HDR environments, meshes) into what the nodes consume.
//! [`register`] adds every kind to a [`Registry`] under the names RON files use.
#![forbid(unsafe_code)]

use shadeloom_core::Registry;

// One module per node kind, named after the kind (`-` as `_`); `phong` holds both Phong
// models (`phong`, `blinn-phong`: one node type).
pub mod ao_modulate;
pub mod env_lookup;
pub mod fluent;
pub mod fold;
pub mod hemisphere_ambient;
pub mod ibl_combine;
pub mod parallax_offset;
pub mod pbr;
pub mod perturb_normal;
pub mod phong;
pub mod precompute;
pub mod punctual;
pub mod reference;
pub mod sh_eval;
pub mod sh_lights;
pub mod sweeps;
#[cfg(test)]
mod test_support;
pub mod texture_sample;
pub mod to_tangent_space;

// `precompute` (another engineer's area) still reads the CPU bilinear reference as
// `crate::texture_sample::reference`.
pub(crate) use texture_sample as texture;

/// Registers every technique node kind (and core's generic nodes are expected already there).
pub fn register(r: &mut Registry) {
    perturb_normal::register(r);
    to_tangent_space::register(r);
    parallax_offset::register(r);
    texture_sample::register(r);
    phong::register(r);
    hemisphere_ambient::register(r);
    env_lookup::register(r);
    sh_eval::register(r);
    sh_lights::register(r);
    ao_modulate::register(r);
    ibl_combine::register(r);
    pbr::register(r);
}

/// Core's generic nodes plus every technique.
pub fn registry() -> Registry {
    let mut r = Registry::with_std();
    register(&mut r);
    r
}
