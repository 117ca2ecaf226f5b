//! The `shadeloom` command line: compile materials for other engines, render them headless,
//! bake SH / IBL / AO from real data, measure techniques, produce the showcase, and view a
//! material live.

mod bake;
mod bundled;
mod compile;
mod diagnostic;
mod export_assets;
mod glyphs;
mod heatmap;
mod input;
mod render;
mod report;
mod showcase;
mod view;

use clap::{Parser, Subcommand};

/// mimalloc rather than glibc's malloc: loading and compiling a large material allocates
/// millions of small strings and nodes, and glibc's malloc and free were a quarter of a
/// 100,000-node compile (perf); mimalloc took that compile's CPU time from 3.4 to 2.4 s.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[derive(Debug, Parser)]
#[command(
    name = "shadeloom",
    version,
    about = "Shader graphs with pluggable lighting techniques"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Compile a RON material to WGSL, GLSL, HLSL, MSL or SPIR-V (and its reflection).
    Compile(compile::CompileArgs),
    /// Render a material headless to PNG or EXR.
    Render(render::RenderArgs),
    /// Project an HDR environment onto spherical harmonics.
    BakeSh(bake::BakeShArgs),
    /// Bake irradiance and prefiltered specular cube maps from an HDR environment.
    BakeIbl(bake::BakeIblArgs),
    /// Bake per-vertex ambient occlusion of a mesh.
    BakeAo(bake::BakeAoArgs),
    /// Measure every technique's speed against its error and write a Markdown report.
    Report(report::ReportArgs),
    /// Render the technique showcase and write every example material for every target.
    Showcase(showcase::ShowcaseArgs),
    /// Show a material in a window and reload it when its file or textures change.
    View(view::ViewArgs),
    /// Write a material's three.js module, every texture it names (PNG / KTX2) and a loader,
    /// for a web page: `await loadMaterial(THREE, "MATERIAL.js")`.
    ExportAssets(export_assets::ExportAssetsArgs),
}

/// Mesa's Vulkan driver prints an error for every device it opens when there is no runtime
/// directory (containers, CI); commands that open a device get a private one (random name,
/// mode 0700), removed when the command ends.
fn private_runtime_dir(command: &Command) -> Option<tempfile::TempDir> {
    let uses_gpu = matches!(
        command,
        Command::Render(_) | Command::Report(_) | Command::Showcase(_)
    );
    if !uses_gpu || std::env::var_os("XDG_RUNTIME_DIR").is_some() {
        return None;
    }
    let dir = tempfile::Builder::new()
        .prefix("shadeloom-runtime-")
        .tempdir()
        .ok()?;
    // SAFETY: nothing else runs yet: no threads exist that could read the environment.
    unsafe { std::env::set_var("XDG_RUNTIME_DIR", dir.path()) };
    Some(dir)
}

fn main() {
    let cli = Cli::parse();
    let runtime_dir = private_runtime_dir(&cli.command);
    let result = match cli.command {
        Command::Compile(args) => compile::run(args),
        Command::Render(args) => render::run_render(args),
        Command::BakeSh(args) => bake::run_bake_sh(args),
        Command::BakeIbl(args) => bake::run_bake_ibl(args),
        Command::BakeAo(args) => bake::run_bake_ao(args),
        Command::Report(args) => report::run(args),
        Command::Showcase(args) => showcase::run(args),
        Command::View(args) => view::run(args),
        Command::ExportAssets(args) => export_assets::run(args),
    };
    // `exit` below skips destructors: remove the runtime directory first.
    drop(runtime_dir);
    if let Err(e) = result {
        std::process::exit(report_error(e.as_ref()));
    }
}

/// Prints `e` for a person and returns the exit code its type calls for: 1 when the input (a
/// material, mesh, image or option) is at fault, 3 when this machine cannot render (no GPU
/// adapter, no device); clap's usage errors exit with 2 before any command runs.
fn report_error(e: &(dyn std::error::Error + 'static)) -> i32 {
    if let Some(failure) = e.downcast_ref::<compile::MaterialFailure>() {
        // Every located error with its source line (each carries its own `error:` heading).
        eprintln!("{}", failure.diagnostic());
        return 1;
    }
    eprintln!("error: {e}");
    match e.downcast_ref::<shadeloom_wgpu::RenderError>() {
        Some(
            shadeloom_wgpu::RenderError::NoAdapter | shadeloom_wgpu::RenderError::Device { .. },
        ) => 3,
        _ => 1,
    }
}

#[cfg(test)]
mod exit_code_tests {
    use super::report_error;

    #[test]
    fn the_exit_code_follows_the_error_type() {
        // A located material error: the input is at fault.
        let dir = std::env::temp_dir().join(format!("shadeloom-exit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("typo.ron");
        std::fs::write(
            &path,
            "(nodes: { \"a\": (kind: \"phnog\") }, outputs: { \"color\": \"a\" })",
        )
        .unwrap();
        let failure = crate::compile::try_load_and_compile(&path, &Default::default()).unwrap_err();
        assert!(
            failure.diagnostic().starts_with("error:"),
            "{}",
            failure.diagnostic()
        );
        assert_eq!(report_error(&failure), 1);
        // No GPU: the machine is at fault, not the input.
        assert_eq!(report_error(&shadeloom_wgpu::RenderError::NoAdapter), 3);
        // Anything else the input caused.
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "missing.obj");
        assert_eq!(report_error(&io), 1);
        std::fs::remove_dir_all(&dir).ok();
    }
}
