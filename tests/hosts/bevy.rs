//! The `bevy` host's shaders composed with the real bevy_pbr 0.20.1 modules as Bevy composes
//! them, and validated in naga 30 (what wgpu does with the composed WGSL).
//!
//! - Bevy's sources come from crates.io: `cargo metadata` on a throwaway package depending on
//!   `bevy_pbr = "=0.20.1"` downloads the packages and builds nothing; every `bevy_*` 0.20.1
//!   package with `.wesl` modules becomes a WESL package (`bevy_pbr` = its `src`).
//! - The composition is crates/shadeloom-bevy/compose, bevy_shader 0.20.1's steps over the
//!   `wesl` crate 0.6 (see its docs). wesl 0.6 declares rust-version 1.97.1, so it cannot be a
//!   dependency of this workspace; the tool is built here once with `--ignore-rust-version`
//!   into its own target directory.
//! - Shader defs are the ones Bevy's pipelines set: the pipeline cache's global ones, the mesh
//!   pipeline's for a mesh with the attributes the material reads, the material pipeline's
//!   `MATERIAL_BIND_GROUP`, and `mesh_view_types`' light counts, read from Bevy's source.
//!
//! With CI=true a missing Bevy source or tool build fails the test.

use super::{compile_with, example_materials, scratch, stem};
use shadeloom_core::host::bevy::{self as bevy_host, BevyBindingKind};
use shadeloom_core::{Attribute, TextureDimension};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn cargo() -> Command {
    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

/// A setup step that could not run: a failure with CI=true, a skip otherwise.
fn unavailable<T>(what: &str) -> Option<T> {
    if ci() {
        panic!("{what}");
    }
    eprintln!("skipping the Bevy composition: {what}");
    None
}

/// Bevy's WESL packages: crate name -> its `src` directory, for every `bevy_*` 0.20.1 package
/// bevy_pbr 0.20.1 depends on (itself included) that holds `.wesl` modules.
pub(super) fn bevy_packages() -> Option<BTreeMap<String, PathBuf>> {
    // A throwaway package that depends on bevy_pbr alone, so that no change to this
    // project's dependencies moves what it resolves (Bevy pins its own crates to 0.20.1).
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bevy-sources");
    std::fs::create_dir_all(dir.join("src")).unwrap();
    std::fs::write(dir.join("src/lib.rs"), "").unwrap();
    let manifest = dir.join("Cargo.toml");
    std::fs::write(
        &manifest,
        "[package]\nname = \"bevy-sources\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\n\
         [workspace]\n\n[dependencies]\nbevy_pbr = \"=0.20.1\"\n",
    )
    .unwrap();
    // Only this platform's packages are downloaded.
    let rustc = Command::new("rustc")
        .arg("-vV")
        .output()
        .expect("rustc -vV");
    let host = String::from_utf8_lossy(&rustc.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("host: ").map(str::to_string))
        .expect("rustc's host triple");
    let out = cargo()
        .args(["metadata", "--format-version", "1", "--filter-platform"])
        .arg(&host)
        .arg("--manifest-path")
        .arg(&manifest)
        .output();
    let out = match out {
        Ok(out) if out.status.success() => out,
        Ok(out) => {
            return unavailable(&format!(
                "cargo metadata on {} failed (crates.io unreachable?):\n{}",
                manifest.display(),
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        Err(e) => return unavailable(&format!("cargo: {e}")),
    };
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).expect("cargo metadata JSON");
    let mut packages = BTreeMap::new();
    for p in meta["packages"].as_array().expect("packages") {
        let name = p["name"].as_str().unwrap_or_default();
        // Bevy's own crates (not bevy_mikktspace and the like, versioned apart).
        if !name.starts_with("bevy_") || p["version"] != "0.20.1" {
            continue;
        }
        let src = Path::new(p["manifest_path"].as_str().unwrap())
            .parent()
            .unwrap()
            .join("src");
        if has_wesl(&src) {
            packages.insert(name.to_string(), src);
        }
    }
    assert!(
        packages.contains_key("bevy_pbr") && packages.contains_key("bevy_render"),
        "bevy_pbr and bevy_render's sources: {packages:?}"
    );
    Some(packages)
}

fn has_wesl(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|entries| {
        entries.filter_map(Result::ok).any(|e| {
            let p = e.path();
            p.extension().is_some_and(|x| x == "wesl") || (p.is_dir() && has_wesl(&p))
        })
    })
}

/// The composition tool, built once.
pub(super) fn compose_tool() -> Option<PathBuf> {
    static TOOL: OnceLock<Option<PathBuf>> = OnceLock::new();
    TOOL.get_or_init(|| {
        let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bevy-compose");
        let out = cargo()
            .args([
                "build",
                "--release",
                "--locked",
                "--ignore-rust-version",
                "--manifest-path",
            ])
            .arg(root().join("crates/shadeloom-bevy/compose/Cargo.toml"))
            .env("CARGO_TARGET_DIR", &target)
            .output();
        match out {
            Ok(out) if out.status.success() => Some(target.join("release/shadeloom-bevy-compose")),
            Ok(out) => unavailable(&format!(
                "building crates/shadeloom-bevy/compose failed:\n{}",
                String::from_utf8_lossy(&out.stderr)
            )),
            Err(e) => unavailable(&format!("cargo: {e}")),
        }
    })
    .clone()
}

/// `pub const NAME: usize = N;` in a Bevy source file, skipping definitions for WebGL
/// (`#[cfg(all(feature = "webgl", target_arch = "wasm32", ...))]` on the line before).
fn bevy_const(file: &Path, name: &str) -> u32 {
    let text = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    let prefix = format!("pub const {name}: ");
    let lines: Vec<&str> = text.lines().collect();
    lines
        .iter()
        .enumerate()
        .filter(|(k, _)| !(*k > 0 && lines[k - 1].contains("target_arch = \"wasm32\"")))
        .find_map(|(_, l)| {
            let value = l.trim().strip_prefix(&prefix)?;
            value
                .strip_prefix("usize = ")
                .or_else(|| value.strip_prefix("u32 = "))?
                .strip_suffix(';')?
                .parse()
                .ok()
        })
        .unwrap_or_else(|| panic!("{name} not found in {}", file.display()))
}

/// The shader defs Bevy 0.20.1 sets when it draws a material on a mesh with positions,
/// normals and the attributes behind `vertex_defs`: `--flag` / `--constant` arguments.
pub(super) fn bevy_defs(pbr: &Path, vertex_defs: &[&str]) -> Vec<String> {
    let light = pbr.join("render/light.rs");
    let mut args = Vec::new();
    let mut flag = |f: &str| args.extend(["--flag".to_string(), f.to_string()]);
    // The pipeline cache's (bevy_render render_resource/pipeline_cache.rs), for a device with
    // 8 storage buffers per stage (wgpu's default limit).
    flag("AVAILABLE_STORAGE_BUFFER_BINDINGS__GE_3");
    flag("AVAILABLE_STORAGE_BUFFER_BINDINGS__GE_6");
    // The mesh pipeline's (bevy_pbr render/mesh.rs, `MeshPipeline::specialize`) for a mesh
    // with positions and normals, perspective camera.
    for f in [
        "MESH_PIPELINE",
        "VERTEX_OUTPUT_INSTANCE_INDEX",
        "VERTEX_POSITIONS",
        "VERTEX_NORMALS",
        "VIEW_PROJECTION_PERSPECTIVE",
        "PCSS_SAMPLERS_AVAILABLE",
    ] {
        flag(f);
    }
    for f in vertex_defs {
        if f.starts_with("VERTEX_UVS_") {
            flag("VERTEX_UVS");
        }
        flag(f);
    }
    let mut constant =
        |n: &str, v: u32| args.extend(["--constant".to_string(), format!("{n}={v}")]);
    constant("AVAILABLE_STORAGE_BUFFER_BINDINGS", 8);
    // The material pipeline's (bevy_pbr material.rs).
    constant(
        "MATERIAL_BIND_GROUP",
        bevy_const(&pbr.join("material.rs"), "MATERIAL_BIND_GROUP_INDEX"),
    );
    // mesh_view_types.wesl's own (bevy_pbr render/mesh.rs, `MeshRenderPlugin`).
    for n in [
        "MAX_DIRECTIONAL_LIGHTS",
        "MAX_CASCADES_PER_LIGHT",
        "MAX_RECT_LIGHTS",
    ] {
        constant(n, bevy_const(&light, n));
    }
    args
}

/// Composes `wesl` (loaded at `assets/shaders/<name>.wesl`) with Bevy's modules: the WGSL,
/// or wesl's diagnostic.
pub(super) fn compose(
    tool: &Path,
    packages: &BTreeMap<String, PathBuf>,
    name: &str,
    wesl: &str,
    defs: &[String],
) -> Result<String, String> {
    let dir = scratch("bevy");
    let file = dir.join(format!("{name}.wesl"));
    std::fs::write(&file, wesl).unwrap();
    let mut cmd = Command::new(tool);
    for (pkg, src) in packages {
        cmd.arg("--package").arg(format!("{pkg}={}", src.display()));
    }
    cmd.args(defs)
        .arg(format!("shaders/{name}.wesl"))
        .arg(&file);
    let out = cmd.output().expect("run the composition tool");
    if out.status.success() {
        Ok(String::from_utf8(out.stdout).unwrap())
    } else {
        Err(String::from_utf8_lossy(&out.stderr).into_owned())
    }
}

/// naga's module of the composed WGSL, validated as wgpu validates it.
pub(super) fn validate(wgsl: &str) -> Result<naga::Module, String> {
    let module = naga::front::wgsl::parse_str(wgsl).map_err(|e| e.emit_to_string(wgsl))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(wgsl))?;
    Ok(module)
}

/// The composed module's interface is the host's: the `fragment` entry point, exactly the
/// layout's bindings at the material bind group with the layout's kinds (the material block's
/// size, each texture's dimension) and, when the shader reads the view, Bevy's at group 0
/// binding 0.
fn check_interface(
    module: &naga::Module,
    layout: &[bevy_host::BevyBinding],
    uniform_size: u64,
    reads_view: bool,
) -> Result<(), String> {
    let entry = module
        .entry_points
        .iter()
        .find(|e| e.name == bevy_host::FRAGMENT_ENTRY)
        .ok_or("no `fragment` entry point")?;
    if entry.stage != naga::ShaderStage::Fragment {
        return Err("`fragment` is not a fragment entry point".into());
    }
    let globals: Vec<(u32, u32, &naga::GlobalVariable)> = module
        .global_variables
        .iter()
        .filter_map(|(_, g)| g.binding.map(|b| (b.group, b.binding, g)))
        .collect();
    let group = bevy_host::MATERIAL_BIND_GROUP;
    let material: Vec<_> = globals.iter().filter(|(g, ..)| *g == group).collect();
    if material.len() != layout.len() {
        return Err(format!(
            "{} bindings at group {group}, the layout has {}",
            material.len(),
            layout.len()
        ));
    }
    for b in layout {
        let (_, _, var) = material
            .iter()
            .find(|(_, n, _)| *n == b.binding)
            .ok_or(format!("nothing at group {group} binding {}", b.binding))?;
        check_binding(module, var, b, uniform_size)?;
    }
    if !reads_view {
        return Ok(());
    }
    let view = globals
        .iter()
        .find(|(g, n, _)| (*g, *n) == (0, 0))
        .ok_or("Bevy's view is not at group 0 binding 0")?;
    let view_ty = module.types[view.2.ty].name.as_deref().unwrap_or_default();
    if !view_ty.ends_with("View") {
        return Err(format!("group 0 binding 0 is `{view_ty}`, not Bevy's View"));
    }
    Ok(())
}

/// `var` is what layout binding `b` says: the material block of `uniform_size` bytes, a
/// texture of its dimension, a filtering sampler, or the vertex stage's lights (a uniform of
/// their size).
pub(super) fn check_binding(
    module: &naga::Module,
    var: &naga::GlobalVariable,
    b: &bevy_host::BevyBinding,
    uniform_size: u64,
) -> Result<(), String> {
    let inner = &module.types[var.ty].inner;
    let ok = match (&b.kind, inner) {
        (BevyBindingKind::Uniform { .. }, naga::TypeInner::Struct { span, .. }) => {
            var.space == naga::AddressSpace::Uniform && u64::from(*span) == uniform_size
        }
        (BevyBindingKind::Texture { dimension, .. }, naga::TypeInner::Image { dim, .. }) => {
            *dim == match dimension {
                TextureDimension::D2 => naga::ImageDimension::D2,
                TextureDimension::Cube => naga::ImageDimension::Cube,
            }
        }
        (BevyBindingKind::Sampler { .. }, naga::TypeInner::Sampler { comparison }) => !comparison,
        (BevyBindingKind::VertexLights { size }, naga::TypeInner::Struct { span, .. }) => {
            var.space == naga::AddressSpace::Uniform && u64::from(*span) == *size
        }
        _ => false,
    };
    if ok {
        Ok(())
    } else {
        Err(format!(
            "binding {} ({}) is {inner:?}",
            b.binding, b.wgsl_name
        ))
    }
}

/// The binding numbers of the generated Rust struct's `#[uniform(N)]`, `#[texture(N, ..)]`
/// and `#[sampler(N)]` attributes.
pub(super) fn rust_bindings(rust: &str) -> Vec<u32> {
    let mut out: Vec<u32> = rust
        .lines()
        .filter_map(|l| {
            let l = l.trim();
            ["#[uniform(", "#[texture(", "#[sampler("]
                .iter()
                .find_map(|p| l.strip_prefix(p))
                .map(|rest| {
                    rest.split([',', ')'])
                        .next()
                        .unwrap()
                        .trim()
                        .parse()
                        .unwrap()
                })
        })
        .collect();
    out.sort();
    out
}

pub(super) fn texts(m: &shadeloom_core::CompiledMaterial) -> (String, String) {
    let files = shadeloom_core::back::write(m, shadeloom_core::back::Target::Wgsl).unwrap();
    let by = |ext: &str| {
        files
            .iter()
            .find(|f| f.extension == ext)
            .and_then(|f| f.contents.text())
            .unwrap_or_else(|| panic!("no .{ext} file"))
            .to_string()
    };
    (by("wesl"), by("rs"))
}

/// The per-vertex occlusion reaches a Bevy material through the host's own vertex stage (the
/// plugin's occlusion attribute at `OCCLUSION_LOCATION`) when the mesh carries it; for Bevy's
/// plain meshes (`mesh_attributes`) the nodes specialize without it and Bevy's vertex shader
/// stays (control).
#[test]
fn bevy_host_reads_the_occlusion_in_its_own_vertex_stage() {
    let mut seen = 0;
    for path in example_materials() {
        let standalone = compile_with(&path, "standalone");
        if !standalone.reflection.uses_attribute(Attribute::Occlusion) {
            continue;
        }
        seen += 1;
        let graph = shadeloom_core::material::load_str(
            &std::fs::read_to_string(&path).unwrap(),
            &path.display().to_string(),
            &shadeloom::registry(),
        )
        .unwrap();
        let host = shadeloom_core::Hosts::with_std().get("bevy").unwrap();
        let locations = |scene: &shadeloom_core::SceneInfo| -> Vec<u32> {
            let m = shadeloom_core::compile_for(&graph, scene, host.clone())
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            bevy_host::vertex::vertex_inputs(&m.reflection)
                .iter()
                .map(|i| i.location)
                .collect()
        };
        let with = locations(&bevy_host::mesh_attributes_with_occlusion());
        assert!(
            with.contains(&bevy_host::vertex::OCCLUSION_LOCATION) && with.contains(&0),
            "{}: {with:?}",
            path.display()
        );
        let without = locations(&bevy_host::mesh_attributes());
        assert!(without.is_empty(), "{}: {without:?}", path.display());
    }
    assert!(
        seen > 0,
        "no example material reads the per-vertex occlusion"
    );
}

/// Every example material's Bevy shader composes with bevy_pbr 0.20.1 and validates, with the
/// bindings the host lays out and the generated Rust declares; controls: a wrong import, a
/// wrong group and a mesh without an attribute the shader reads each fail.
#[test]
fn bevy_shaders_compose_with_bevy_pbr() {
    let Some(packages) = bevy_packages() else {
        return;
    };
    let Some(tool) = compose_tool() else { return };
    let pbr = &packages["bevy_pbr"];
    let mut composed = 0;
    let mut own_vertices = 0;
    for path in example_materials() {
        let name = stem(&path);
        // Materials reading the occlusion have the host's own vertex stage (all attributes).
        let m = compile_with(&path, "bevy");
        let own_vertex = !bevy_host::vertex::vertex_inputs(&m.reflection).is_empty();
        own_vertices += usize::from(own_vertex);
        let (wesl, rust) = texts(&m);
        let vertex_defs = bevy_host::shader_defs(&m).unwrap();
        let defs = bevy_defs(pbr, &vertex_defs);
        let wgsl = compose(&tool, &packages, &name, &wesl, &defs)
            .unwrap_or_else(|e| panic!("{name}: composing failed:\n{e}\n{wesl}"));
        let module = validate(&wgsl).unwrap_or_else(|e| panic!("{name}: naga:\n{e}"));
        let layout = bevy_host::layout(&m.reflection);
        let import_view = format!("import {}::", bevy_host::VIEW_BINDINGS);
        let reads_view = wesl.lines().any(|l| l.starts_with(&import_view));
        check_interface(&module, &layout, m.reflection.uniform_size, reads_view)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let vertex_entry = module
            .entry_points
            .iter()
            .any(|e| e.stage == naga::ShaderStage::Vertex && e.name == "vertex");
        assert_eq!(
            vertex_entry, own_vertex,
            "{name}: the host's own vertex stage"
        );
        let mut expected: Vec<u32> = layout.iter().map(|b| b.binding).collect();
        expected.sort();
        assert_eq!(
            rust_bindings(&rust),
            expected,
            "{name}: the Rust struct's bindings"
        );
        composed += 1;

        // brick_wall has the host's own vertex stage (its `to-tangent-space` reads a light, from
        // the vertex lights uniform); the controls need Bevy's `VertexOutput`.
        if name == "brick_wall_bump_only" {
            // A camera without `Hdr` that tone-maps: Bevy's defs for it (bevy_pbr render/mesh.rs
            // `MeshPipeline::specialize`, the default TonyMcMapface and dither); the shader's
            // tone-mapping branch composes with bevy_core_pipeline's and validates.
            let mut tonemapped = defs.clone();
            for f in [
                "TONEMAP_IN_SHADER",
                "TONEMAP_METHOD_TONY_MC_MAPFACE",
                "DEBAND_DITHER",
            ] {
                tonemapped.extend(["--flag".to_string(), f.to_string()]);
            }
            let bindings = pbr.join("render/mesh_view_bindings.rs");
            for n in [
                "TONEMAPPING_LUT_TEXTURE_BINDING_INDEX",
                "TONEMAPPING_LUT_SAMPLER_BINDING_INDEX",
            ] {
                tonemapped.extend([
                    "--constant".to_string(),
                    format!("{n}={}", bevy_const(&bindings, n)),
                ]);
            }
            let composed_tonemapped = compose(&tool, &packages, &name, &wesl, &tonemapped)
                .unwrap_or_else(|e| panic!("{name} with TONEMAP_IN_SHADER:\n{e}"));
            assert!(
                composed_tonemapped.contains("dt_lut_texture") && !wgsl.contains("dt_lut_texture"),
                "{name}: the tone mapping (and its LUT) only with TONEMAP_IN_SHADER"
            );
            validate(&composed_tonemapped)
                .unwrap_or_else(|e| panic!("{name} with TONEMAP_IN_SHADER: naga:\n{e}"));

            // Controls on a material with textures, tangents and lights.
            let wrong_import = wesl.replace(
                "import bevy_pbr::render::forward_io::VertexOutput;",
                "import bevy_pbr::forward_io::VertexOutput;",
            );
            assert_ne!(wrong_import, wesl);
            let e = compose(&tool, &packages, &name, &wrong_import, &defs)
                .expect_err("an import of a module bevy_pbr does not have");
            assert!(e.contains("forward_io"), "{e}");

            let wrong_group = wesl.replace("@group(constants::MATERIAL_BIND_GROUP)", "@group(2)");
            let module =
                validate(&compose(&tool, &packages, &name, &wrong_group, &defs).unwrap()).unwrap();
            let e = check_interface(&module, &layout, m.reflection.uniform_size, reads_view)
                .expect_err("the material's bindings at the mesh's group");
            assert!(e.contains("group 3"), "{e}");

            let no_tangents: Vec<&str> = vertex_defs
                .iter()
                .copied()
                .filter(|d| *d != "VERTEX_TANGENTS")
                .collect();
            assert_ne!(no_tangents, vertex_defs);
            let e = compose(
                &tool,
                &packages,
                &name,
                &wesl,
                &bevy_defs(pbr, &no_tangents),
            )
            .and_then(|wgsl| validate(&wgsl).map(|_| ()))
            .expect_err("world_tangent read from a mesh without tangents");
            assert!(e.contains("world_tangent"), "{e}");
        }
    }
    assert!(composed >= 10, "only {composed} example materials composed");
    assert!(
        own_vertices > 0,
        "no material with the host's own vertex stage composed"
    );
}

/// crates/shadeloom-bevy/tests/generated/ holds the host's Rust for three materials (a 2D
/// texture set, cube textures, a vec4 array), which that crate's tests compile against Bevy's
/// derives; they must stay the host's current output. `SHADELOOM_BLESS=1` rewrites them.
#[test]
fn bevy_generated_rust_checked_by_shadeloom_bevy_is_current() {
    let dir = root().join("crates/shadeloom-bevy/tests/generated");
    for name in ["brick_wall", "ibl", "sh_uffizi"] {
        let m = compile_with(
            &root().join(format!("examples/materials/{name}.ron")),
            "bevy",
        );
        let (_, rust) = texts(&m);
        check_generated(&dir.join(format!("{name}.rs")), &rust, "bevy");
    }
}

/// `path` (under crates/shadeloom-bevy/tests/generated) holds `rust`, the `host`'s current
/// output; `SHADELOOM_BLESS=1` rewrites it.
pub(super) fn check_generated(path: &Path, rust: &str, host: &str) {
    if std::env::var("SHADELOOM_BLESS").is_ok_and(|v| v == "1") {
        std::fs::write(path, rust).unwrap();
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    assert_eq!(
        committed,
        rust,
        "{} is not the {host} host's output (SHADELOOM_BLESS=1 rewrites it; then check it with \
         `cargo test` in crates/shadeloom-bevy)",
        path.display()
    );
}
