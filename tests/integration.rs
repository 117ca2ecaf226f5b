//! The root package's integration tests, one binary: every area below links the whole stack
//! (naga, wgpu, the techniques, the assets crate), and linking and instantiating that five
//! times cost the CI minutes on two cores; one binary also lets the test harness run tests of
//! different areas side by side. Each area keeps its own folder, docs and helpers; filter by
//! its module path, e.g. `cargo test --workspace --release --test integration hosts::three`.

// What several areas share.
#[path = "support/examples.rs"]
mod examples;

#[path = "fluent/main.rs"]
mod fluent;
#[path = "hosts/main.rs"]
mod hosts;
#[path = "ibl/main.rs"]
mod ibl;
#[path = "materials/main.rs"]
mod materials;
#[path = "scene/main.rs"]
mod scene;
