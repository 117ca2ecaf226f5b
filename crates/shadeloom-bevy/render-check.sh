#!/bin/sh
# The Bevy render check (README.md here): the root package's ignored `bevy_render_reference`
# test renders every example material with shadeloom's wgpu back end and writes the scene,
# textures and images to $SHADELOOM_BEVY_REFERENCE (default target/tmp/bevy-render-check);
# then tests/render.rs draws the same scene in a headless Bevy 0.20 app through the plugin and
# compares, and tests/lit.rs checks the engine-lit extension against Bevy's own normal mapping,
# occlusion texture, parallax mapping and shadows (its pictures: target/tmp/bevy-lit-check/out),
# and tests/tonemap.rs draws both kinds of material under the camera's tone mapping;
# tests/pbr.rs draws the project's `pbr` beside Bevy's StandardMaterial under the environment
# `shadeloom bake-ibl --lobe ggx --layout bevy` bakes (the CLI's release binary), and the
# plugin's `@specular` / 2D `@environment` against `shadeloom render` (tests/pbr/phong.rs); tests/hdri.rs
# the roles baked from the HDRI a RON file names (`environment`) against `shadeloom render --env`; tests/mips.rs
# checks that a file texture sampled with mips gets its chain (8-bit and 16-bit); tests/vertex.rs
# that the per-vertex occlusion attribute reaches the material's own vertex stage. Needs a
# Vulkan adapter (lavapipe: apt-get install mesa-vulkan-drivers) and the toolchain Bevy asks
# for (rust 1.97.1: nightly here, with --ignore-rust-version).
# BEVY_TARGET_DIR: where Bevy is built (default target-bevy); the root build keeps its own.
# Both steps must draw on the same wgpu back end: scene.json records the reference's adapter
# and tests/render.rs fails on another (wgpu's GL back end on llvmpipe differs from Vulkan on
# lavapipe in the cube-map cases); WGPU_BACKEND, if set, picks it for both.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
export SHADELOOM_BEVY_REFERENCE="${SHADELOOM_BEVY_REFERENCE:-$root/target/tmp/bevy-render-check}"
(cd "$root" && cargo test --workspace --release --test integration bevy_render_reference -- --ignored)
# tests/pbr.rs runs bake-ibl from target/release/shadeloom (SHADELOOM_BIN overrides), which the
# workspace test build makes (the same build CI makes: no other feature set).
(cd "$root" && cargo test --workspace --release --no-run)
cd "$here"
CARGO_TARGET_DIR="${BEVY_TARGET_DIR:-$root/target-bevy}" \
    cargo +nightly test --ignore-rust-version --test render --test lit --test tonemap --test pbr --test hdri --test mips --test vertex -- --nocapture
