//! Cross-crate tests of materials: every example material compiles for every target and passes
//! the external validators; every target's output and the reflection match reviewed snapshots
//! (`shader_snapshots`), and so do the errors of broken materials (`error_snapshots`); random
//! well-typed graphs of every registered node validate in naga and compile with every back end;
//! every registered node validates standalone.

use shadeloom_core::back::{self, ShaderContents, Target};
use shadeloom_core::material::load_file;
use shadeloom_core::{Attribute, CompiledMaterial, Options, SceneInfo, compile};
use std::path::Path;
use std::process::Command;

mod error_snapshots;
mod gpu_vs_cpu;
mod node_stats;
mod random_graphs;
mod shader_snapshots;
pub(crate) mod snapshot_tree;

use crate::examples::example_materials;

/// The scene a test material is compiled for: every attribute, unless a line
/// `// scene: normal, uv0` lists the mesh's attributes (position is implied).
fn scene_for(text: &str) -> SceneInfo {
    let Some(list) = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("// scene:"))
    else {
        return SceneInfo::default();
    };
    let attributes = list
        .split(',')
        .map(str::trim)
        .filter(|n| !n.is_empty())
        .map(|n| {
            Attribute::ALL
                .into_iter()
                .find(|a| a.ident() == n)
                .unwrap_or_else(|| panic!("`// scene:` names an unknown attribute `{n}`"))
        })
        .collect();
    SceneInfo { attributes }
}

fn compile_file(path: &Path) -> CompiledMaterial {
    let registry = shadeloom_techniques::registry();
    let graph = load_file(path, &registry).unwrap_or_else(|e| panic!("{e}"));
    compile(&graph, &SceneInfo::default()).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Options (as JSON) for the kinds that do not build with default ones, one representative set
/// each.
const STANDALONE_OPTIONS: &[(&str, &str)] = &[
    ("geometry", r#"{ "attribute": "tangent" }"#),
    ("swizzle", r#"{ "from": "vec4", "components": "zyx" }"#),
    ("texture", r#"{ "source": "@checker", "dimension": "2d" }"#),
];

#[test]
fn every_registered_node_validates_standalone() {
    let registry = shadeloom_techniques::registry();
    for (kind, _) in STANDALONE_OPTIONS {
        assert!(
            registry.kinds().any(|(k, doc)| k == *kind && doc.is_some()),
            "STANDALONE_OPTIONS names `{kind}`, which is not a registered node kind"
        );
        assert!(
            registry.create(kind, &Options::new()).is_err(),
            "`{kind}` builds with default options: drop it from STANDALONE_OPTIONS"
        );
    }
    let (mut checked, mut failures) = (0, Vec::new());
    for (kind, doc) in registry.kinds() {
        if doc.is_none() {
            continue; // subgraphs are checked through the materials that use them
        }
        let options = match STANDALONE_OPTIONS.iter().find(|(k, _)| *k == kind) {
            Some((_, json)) => serde_json::from_str::<Options>(json)
                .unwrap_or_else(|e| panic!("STANDALONE_OPTIONS for `{kind}`: {e}")),
            None => Options::new(),
        };
        match registry.create(kind, &options) {
            Err(e) => failures.push(format!("`{kind}` does not build with {options:?}: {e}")),
            Ok(node) => match shadeloom_core::probe::validate_node(node) {
                Err(e) => failures.push(format!("`{kind}` does not validate: {e}")),
                Ok(_) => checked += 1,
            },
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(checked >= 10, "only {checked} kinds validated");
}

/// A node's ports are declared once, in its signature; the registry doc people read (`shadeloom
/// compile --help`, node editors) is checked against it: every input, output and parameter of
/// the kind built with default options is named there in backticks.
#[test]
fn every_kind_documents_the_ports_of_its_signature() {
    let registry = shadeloom_techniques::registry();
    let mut missing = Vec::new();
    for (kind, doc) in registry.kinds() {
        let Some(doc) = doc else { continue };
        let options = match STANDALONE_OPTIONS.iter().find(|(k, _)| *k == kind) {
            Some((_, json)) => serde_json::from_str::<Options>(json).unwrap(),
            None => Options::new(),
        };
        let sig = registry.create(kind, &options).unwrap().signature();
        let names = sig
            .inputs
            .iter()
            .map(|i| i.name)
            .chain(sig.outputs.iter().map(|o| o.name))
            .chain(sig.params.iter().map(|p| p.name));
        for name in names {
            if !doc.contains(&format!("`{name}`")) {
                missing.push(format!("`{kind}`'s doc does not name port `{name}`"));
            }
        }
    }
    assert!(missing.is_empty(), "{}", missing.join("\n"));
}

#[test]
fn example_materials_compile_for_every_target() {
    for path in example_materials() {
        let m = compile_file(&path);
        for target in Target::ALL {
            let files =
                back::write(&m, target).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(!files.is_empty());
        }
    }
}

#[test]
fn example_materials_round_trip_through_ron() {
    let registry = shadeloom_techniques::registry();
    for path in example_materials() {
        let g1 = load_file(&path, &registry).unwrap();
        let text = shadeloom_core::material::save_str(&g1);
        let g2 = shadeloom_core::material::load_str(&text, "saved.ron", &registry)
            .unwrap_or_else(|e| panic!("{}: {e}\n{text}", path.display()));
        assert_eq!(text, shadeloom_core::material::save_str(&g2));
        let a = compile(&g1, &SceneInfo::default()).unwrap();
        let b = compile(&g2, &SceneInfo::default()).unwrap();
        assert_eq!(a.wgsl, b.wgsl, "{}", path.display());
    }
}

/// Runs an external validator; a missing tool fails under CI and is reported otherwise.
fn tool(name: &str) -> Option<Command> {
    let found = Command::new(name).arg("--version").output().is_ok();
    if found {
        return Some(Command::new(name));
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("`{name}` is not installed; CI must install glslang-tools and spirv-tools");
    }
    eprintln!("skipping {name}: not installed (apt-get install glslang-tools spirv-tools)");
    None
}

fn run_ok(mut cmd: Command, what: &str) {
    let out = cmd.output().unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(
        out.status.success(),
        "{what} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn example_materials_pass_external_validators() {
    let dir = std::env::temp_dir().join(format!("shadeloom-validators-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (Some(_), Some(_)) = (tool("glslangValidator"), tool("spirv-val")) else {
        return;
    };
    let mut ran = 0;
    for path in example_materials() {
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        let m = compile_file(&path);
        for target in [
            Target::GlslEs300,
            Target::Glsl450,
            Target::SpirV,
            Target::HlslSm51,
        ] {
            for file in back::write(&m, target).unwrap() {
                let ext = match (target, file.extension) {
                    (Target::HlslSm51, _) => "hlsl",
                    (_, e) => e,
                };
                let out = dir.join(format!("{name}.{}.{ext}", target.name()));
                std::fs::write(&out, file.contents.as_bytes()).unwrap();
                let what = format!("{} ({})", out.display(), target.name());
                match target {
                    Target::GlslEs300 => {
                        let mut c = Command::new("glslangValidator");
                        c.arg(&out);
                        run_ok(c, &what);
                    }
                    Target::Glsl450 => {
                        // -G compiles to SPIR-V; keep the output out of the working directory.
                        let mut c = Command::new("glslangValidator");
                        c.arg("-G")
                            .arg(&out)
                            .arg("-o")
                            .arg(out.with_extension("spv"));
                        run_ok(c, &what);
                    }
                    Target::SpirV => {
                        assert!(matches!(file.contents, ShaderContents::SpirV(_)));
                        let mut c = Command::new("spirv-val");
                        c.args(["--target-env", "vulkan1.0"]).arg(&out);
                        run_ok(c, &what);
                    }
                    _ => {
                        for (stage, entry) in [("vert", "vs_main"), ("frag", "fs_main")] {
                            let mut c = Command::new("glslangValidator");
                            c.args(["-D", "-V", "-S", stage, "-e", entry]).arg(&out);
                            c.arg("-o")
                                .arg(dir.join(format!("{name}.{stage}.hlsl.spv")));
                            run_ok(c, &format!("{what} {stage}"));
                        }
                    }
                }
                ran += 1;
            }
        }
    }
    println!("external validators ran on {ran} files");
    assert!(ran > 0);
}

/// The SPIR-V instruction count of every example material may not rise above the figure in
/// `tests/out/spirv_instructions.txt`. Those figures were measured on the string-template
/// emitter before the emit builder replaced it (the builder had to match or beat them); lower
/// them when a change makes a material cheaper.
#[test]
fn example_materials_stay_within_their_spirv_budget() {
    let budget_file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/out/spirv_instructions.txt");
    let text = std::fs::read_to_string(&budget_file).unwrap();
    let budget: std::collections::BTreeMap<&str, usize> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let (name, n) = l.split_once(char::is_whitespace).unwrap();
            (name, n.trim().parse().unwrap())
        })
        .collect();
    let mut report = String::new();
    let mut over = Vec::new();
    for path in example_materials() {
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        let size = back::spirv_size(&compile_file(&path)).unwrap();
        let limit = *budget
            .get(name.as_str())
            .unwrap_or_else(|| panic!("{name} has no budget in {}", budget_file.display()));
        report += &format!("{name} {} (budget {limit})\n", size.instructions);
        if size.instructions > limit {
            over.push(name);
        }
    }
    println!("{report}");
    assert!(
        over.is_empty(),
        "over their SPIR-V budget: {over:?}\n{report}"
    );
    assert_eq!(
        budget.len(),
        example_materials().len(),
        "stale budget entries"
    );
}
