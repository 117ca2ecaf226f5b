//! Host interfaces checked in the languages and engines they are for: the `function` host's
//! output called from small hand-written mains (naga for WGSL, glslang for GLSL ES 3.00 / 4.50
//! and, through its HLSL front end, HLSL; spirv-val after glslang for 4.50), and the `webgl2`
//! host rendered in headless Chromium against the wgpu render of the same scene, and the
//! `three` host's module rendered by three.js in the same browser, and the `three-tsl` host's
//! TSL module on three.js's WebGPURenderer (both backends).

use shadeloom_core::host::Hosts;
use shadeloom_core::material::load_str;
use shadeloom_core::{CompiledMaterial, SceneInfo, compile_for};
use std::path::{Path, PathBuf};
use std::process::Command;

mod bevy;
mod bevy_lit;
mod bevy_render;
mod browser;
mod function;
mod reflection;
mod three;
mod three_oracles;
mod three_pbr;
mod three_tsl;
mod webgl2;

use crate::examples::example_materials;

fn stem(path: &Path) -> String {
    path.file_stem().unwrap().to_string_lossy().into_owned()
}

/// `path` compiled for the host named `host`, every attribute available.
fn compile_with(path: &Path, host: &str) -> CompiledMaterial {
    let registry = shadeloom::registry();
    let text = std::fs::read_to_string(path).unwrap();
    let graph =
        load_str(&text, &path.display().to_string(), &registry).unwrap_or_else(|e| panic!("{e}"));
    let host = Hosts::with_std()
        .get(host)
        .unwrap_or_else(|| panic!("no host `{host}`"));
    compile_for(&graph, &SceneInfo::default(), host)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A command-line tool; with CI=true a missing one fails the test instead of skipping it.
fn tool(name: &str, package: &str) -> Option<Command> {
    if Command::new(name).arg("--version").output().is_ok() {
        return Some(Command::new(name));
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("`{name}` is not installed; CI must install {package}");
    }
    eprintln!("skipping: `{name}` is not installed (apt-get install {package})");
    None
}

fn run_ok(mut cmd: Command, what: &str) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(
        out.status.success(),
        "{what} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shadeloom-hosts-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
