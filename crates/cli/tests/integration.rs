//! The `shadeloom` binary as a user runs it, one test binary for the CLI (each area links the
//! whole stack, so five binaries cost the CI minutes of linking on two cores). Filter by the
//! area's module, e.g. `cargo test --workspace --release -p shadeloom-cli --test integration viewer`.

#[path = "export_assets.rs"]
mod export_assets;
#[path = "hostile/main.rs"]
mod hostile;
#[path = "report_charts.rs"]
mod report_charts;
#[path = "scene_flag.rs"]
mod scene_flag;
#[path = "viewer.rs"]
mod viewer;
