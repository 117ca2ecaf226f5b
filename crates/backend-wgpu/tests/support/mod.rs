//! What both GPU test binaries of the back end share.

use shadeloom_wgpu::{Environment, EnvironmentOptions, Renderer};
use std::path::Path;

/// The repository root (assets, example materials).
pub fn repo_root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// `courtyard_256x128.hdr` with small bakes (32-texel cubes, 8 specular samples): for tests
/// that compare two renders of the same environment, or read something other than the
/// lighting's accuracy, and should not spend seconds baking.
pub fn small_courtyard(renderer: &Renderer) -> Environment {
    let defaults = EnvironmentOptions::default().specular;
    let opts = EnvironmentOptions {
        cube_size: 32,
        irradiance_size: 8,
        irradiance_source_width: 64,
        specular: shadeloom_techniques::precompute::prefilter::PrefilterOptions {
            base_size: 32,
            samples: 8,
            ..defaults
        },
        equirect: true,
        ..EnvironmentOptions::default()
    };
    Environment::load(
        renderer,
        &repo_root().join("assets/hdri/courtyard_256x128.hdr"),
        &opts,
    )
    .expect("the bundled courtyard HDRI loads")
}
