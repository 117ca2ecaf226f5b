//! shadeloom-techniques: the lighting techniques of the lecture as graph nodes. One module per
//! technique holds its node(s), its WGSL, its CPU reference (Rust, glam) and its hard-case
//! tests; [`precompute`] turns real data (HDR environments, meshes) into what the nodes consume.
//! [`register`] adds every kind to a [`Registry`] under the names RON files use.
#![forbid(unsafe_code)]

use shadeloom_core::Registry;

pub mod ao;
pub mod env;
pub mod fluent;
pub mod fold;
pub mod hemisphere;
pub mod ibl;
pub mod normal;
pub mod parallax;
pub mod pbr;
pub mod phong;
pub mod precompute;
pub mod sh;
pub mod sun_light;
pub mod sweeps;
#[cfg(test)]
mod test_support;
pub mod texture;

/// Registers every technique node kind (and core's generic nodes are expected already there).
pub fn register(r: &mut Registry) {
    normal::register(r);
    parallax::register(r);
    texture::register(r);
    phong::register(r);
    hemisphere::register(r);
    env::register(r);
    sh::register(r);
    sun_light::register(r);
    ao::register(r);
    ibl::register(r);
    pbr::register(r);
}

/// Core's generic nodes plus every technique.
pub fn registry() -> Registry {
    let mut r = Registry::with_std();
    register(&mut r);
    r
}
