//! `shadeloom compile`: a RON material to shader source for one target, plus its reflection.

use crate::{diagnostic, input};
use clap::Args;
use shadeloom_core::back::{self, ShaderFile, Target};
use shadeloom_core::material::{self, MaterialErrors};
use shadeloom_core::probe::PortRef;
use shadeloom_core::visualize::View;
use shadeloom_core::{Attribute, CompiledMaterial, Scene, SceneInfo};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct CompileArgs {
    /// The RON material file.
    pub material: PathBuf,
    /// wgsl, glsl-es300, glsl450, hlsl (SM 5.1), hlsl-sm6, msl or spirv (the host's first
    /// target when left out: wgsl, or glsl-es300 for webgl2 and three).
    #[arg(long, value_parser = parse_target)]
    pub target: Option<Target>,
    /// The host interface: standalone (vs_main/fs_main, frame block at group 0, material at
    /// group 1), function (one function per output, no entry point, no binding), webgl2
    /// (GLSL ES 3.00 with the reflection's names, OpenGL clip space), three (an ES module
    /// exporting a three.js ShaderMaterial), three-tsl (an ES module whose body is TSL for
    /// three.js's WebGPURenderer: createNodeMaterial and slots for three's lit node materials),
    /// bevy (a WESL shader for Bevy 0.20's Material and
    /// its AsBindGroup Rust struct) or bevy-lit (a WESL MaterialExtension of Bevy's
    /// StandardMaterial: the outputs normal, uv, occlusion, base_color, ... feed Bevy's
    /// PbrInput). A test checks this list against the registry.
    #[arg(long, default_value = "standalone", value_parser = parse_host)]
    pub host: String,
    /// Output file. Targets with one file per stage write `<stem>.vert` and `<stem>.frag`.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write the binding reflection as JSON.
    #[arg(long)]
    pub reflect: Option<PathBuf>,
    /// Print each live node's share of the material (SPIR-V instructions, ALU ops, texture
    /// samples by kind, derivatives, loops with their bounds, varyings, uniforms) as a table.
    #[arg(long)]
    pub stats: bool,
    /// Write the same statistics as JSON.
    #[arg(long, value_name = "FILE")]
    pub stats_json: Option<PathBuf>,
    /// Mesh attributes the scene provides (comma separated: normal,tangent,uv0,uv1,color,occlusion);
    /// nodes specialize to them (e.g. no tangent -> cotangent frame). Default: all.
    #[arg(long, value_delimiter = ',')]
    pub attributes: Option<Vec<String>>,
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub input: crate::input::InputArgs,
}

/// The scene flags of `compile` and `render`.
#[derive(Debug, Clone, Default, Args)]
pub struct SceneArgs {
    /// A scene file (RON) to specialize the material to: mesh attributes, bound / constant /
    /// missing textures, constant parameters, lights, environment, target class and error
    /// budgets (see examples/scenes/). What it folds is printed, node by node.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Print each error-budget choice: the candidates cheapest first, their error and cost,
    /// and which met the budget.
    #[arg(long)]
    pub explain: bool,
    /// Show one node's output instead of the material's colour: NODE (its first output) or
    /// NODE.PORT. Directions (unit or normal-like vec3) as 0.5 + 0.5 n, UVs as red/green with
    /// a checker, scalars through a colour map over --probe-range, colours as they are; what
    /// no longer feeds the probed port is pruned. Works for every host and target.
    #[arg(long, value_name = "NODE[.PORT]")]
    pub probe: Option<String>,
    /// How to show the probed value: direction, color, uv or scalar (default: by its type).
    #[arg(long, value_parser = parse_view, requires = "probe")]
    pub probe_view: Option<View>,
    /// The range a probed scalar's colour map spans: LOW,HIGH.
    #[arg(long, value_delimiter = ',', num_args = 2, default_values_t = [0.0, 1.0], requires = "probe")]
    pub probe_range: Vec<f32>,
}

pub fn parse_view(s: &str) -> Result<View, String> {
    View::from_name(s)
        .ok_or_else(|| format!("unknown view `{s}`; views: direction, color, uv, scalar"))
}

impl SceneArgs {
    /// The scene of `--scene` (nothing declared without it).
    pub fn load(
        &self,
        limits: &shadeloom_core::Limits,
    ) -> Result<Scene, Box<dyn std::error::Error>> {
        match &self.scene {
            Some(path) => Ok(shadeloom_core::scene::load_file(path, limits)?),
            None => Ok(Scene::default()),
        }
    }
}

/// What `--probe` asked for.
#[derive(Debug, Clone)]
pub struct Probe {
    pub port: String,
    pub view: Option<View>,
    pub range: [f32; 2],
}

impl SceneArgs {
    /// The probe of `--probe`, if any.
    pub fn probe(&self) -> Option<Probe> {
        self.probe.as_ref().map(|port| Probe {
            port: port.clone(),
            view: self.probe_view,
            range: [
                self.probe_range.first().copied().unwrap_or(0.0),
                self.probe_range.get(1).copied().unwrap_or(1.0),
            ],
        })
    }
}

/// Applies `scene`'s error budgets to `graph` (the checked-in variant table) and compiles it
/// specialized to `scene` (the picture of one port instead of the colour with `probe`); prints
/// every diagnostic, and with `explain` every choice.
pub fn specialize_and_compile(
    graph: &shadeloom_core::Graph,
    scene: &Scene,
    registry: &shadeloom_core::Registry,
    host: std::sync::Arc<dyn shadeloom_core::Host>,
    explain: bool,
    probe: Option<Probe>,
) -> Result<CompiledMaterial, Box<dyn std::error::Error>> {
    specialize_and_compile_with(graph, scene, registry, host, explain, probe, |g, _| Ok(g))
}

/// [`specialize_and_compile`] with `shown` turning the specialized graph (and the choices its
/// budgets made) into the one compiled: a heatmap of it (`render --heatmap`).
pub fn specialize_and_compile_with(
    graph: &shadeloom_core::Graph,
    scene: &Scene,
    registry: &shadeloom_core::Registry,
    host: std::sync::Arc<dyn shadeloom_core::Host>,
    explain: bool,
    probe: Option<Probe>,
    shown: impl FnOnce(
        shadeloom_core::Graph,
        &[shadeloom_core::link::Choice],
    ) -> Result<shadeloom_core::Graph, Box<dyn std::error::Error>>,
) -> Result<CompiledMaterial, Box<dyn std::error::Error>> {
    let (graph, choices, mut notes) = if scene.budgets.is_empty() {
        (graph.clone(), Vec::new(), Vec::new())
    } else {
        let table = shadeloom_techniques::sweeps::table::checked_in()?;
        let s = shadeloom_core::link::select_variants(graph, registry, &table, scene)?;
        (s.graph, s.choices, s.diagnostics)
    };
    if explain {
        for c in &choices {
            print!("{}", explain_with_node_cost(&graph, c, scene, registry));
        }
    }
    let graph = shown(graph, &choices)?;
    let graph = match &probe {
        Some(p) => {
            let probed = shadeloom_core::probe::probe_port(
                &graph,
                &PortRef::parse(&p.port, &graph),
                p.view,
                p.range,
            )?;
            eprintln!("note: {}", probed.legend());
            probed.graph
        }
        None => graph,
    };
    let mut material = shadeloom_core::compile_in(&graph, scene, host)?;
    notes.append(&mut material.diagnostics);
    for d in &notes {
        eprintln!("note: {d}");
    }
    material.diagnostics = notes;
    Ok(material)
}

/// `choice` explained with each candidate's own cost in this material: the chosen node's row
/// of [`shadeloom_core::stats`] with the candidate in its place (SPIR-V instructions, ALU ops,
/// lookups implicit / level / grad, loops).
fn explain_with_node_cost(
    graph: &shadeloom_core::Graph,
    choice: &shadeloom_core::link::Choice,
    scene: &Scene,
    registry: &shadeloom_core::Registry,
) -> String {
    let node_cost = |k: usize| -> Option<String> {
        let node = choice.candidate_node(registry, k).ok()?;
        let with = shadeloom_core::heatmap::with_nodes(graph, &[(choice.node.id.clone(), node)]);
        let material =
            shadeloom_core::compile_in(&with, scene, shadeloom_core::host::standalone()).ok()?;
        let stats = shadeloom_core::stats::material_stats(&material).ok()?;
        let row = stats.row(&choice.node.id)?;
        Some(node_cost_line(row))
    };
    choice.explain_with(node_cost)
}

/// One node's stats row in a line.
pub fn node_cost_line(row: &shadeloom_core::stats::NodeCost) -> String {
    let (mut alu, mut i, mut l, mut g, mut loops) = (0, 0, 0, 0, Vec::new());
    for s in row.stages.values() {
        alu += s.alu;
        i += s.implicit_samples;
        l += s.level_samples;
        g += s.grad_samples;
        loops.extend(
            s.loops
                .iter()
                .map(|b| b.map_or("dyn".to_string(), |n| n.to_string())),
        );
    }
    let loops = if loops.is_empty() {
        "no loop".to_string()
    } else {
        format!("loops {}", loops.join(","))
    };
    format!(
        "{} SPIR-V, {alu} ALU, lookups {i}/{l}/{g}, {loops}",
        row.spirv_instructions
    )
}

pub fn parse_target(s: &str) -> Result<Target, String> {
    Target::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = Target::ALL.iter().map(|t| t.name()).collect();
        format!("unknown target `{s}`; targets: {}", names.join(", "))
    })
}

pub fn parse_host(s: &str) -> Result<String, String> {
    let hosts = shadeloom_core::Hosts::with_std();
    if hosts.get(s).is_some() {
        return Ok(s.to_string());
    }
    let names: Vec<&str> = hosts.names().collect();
    Err(format!("unknown host `{s}`; hosts: {}", names.join(", ")))
}

pub fn parse_attributes(names: &[String]) -> Result<SceneInfo, String> {
    let mut attributes = Vec::new();
    for n in names {
        let a = Attribute::ALL
            .into_iter()
            .find(|a| a.ident() == n.trim())
            .ok_or_else(|| format!("unknown attribute `{n}`"))?;
        attributes.push(a);
    }
    Ok(SceneInfo { attributes })
}

/// A material file that failed to read, load or compile: every independent error, each with
/// the place it names (1-based line and column; `None` when it is about the whole file).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.headline())]
pub struct MaterialFailure {
    pub file: String,
    /// First error first.
    pub errors: Vec<(Option<(usize, usize)>, String)>,
    /// The file's text, for the source snippets.
    text: String,
}

impl MaterialFailure {
    fn from_errors(file: &str, text: &str, errors: MaterialErrors) -> Self {
        MaterialFailure {
            file: file.to_string(),
            errors: errors
                .0
                .iter()
                .map(|e| {
                    // Line 0: about the whole file (it could not be read).
                    let at = (e.location.line > 0).then_some((e.location.line, e.location.column));
                    (at, e.message())
                })
                .collect(),
            text: text.to_string(),
        }
    }

    fn from_compile(file: &str, text: &str, e: &shadeloom_core::CompileError) -> Self {
        MaterialFailure {
            file: file.to_string(),
            errors: vec![(
                e.location().map(|l| (l.line, l.column)),
                material::shown(&e.to_string()),
            )],
            text: text.to_string(),
        }
    }

    /// One line: `file:line:col: message` of the first error (`file: message` when unlocated).
    pub fn headline(&self) -> String {
        match self.errors.first() {
            Some((Some((line, column)), message)) => {
                format!("{}:{line}:{column}: {message}", self.file)
            }
            Some((None, message)) => format!("{}: {message}", self.file),
            None => format!("{}: failed", self.file),
        }
    }

    /// Every error with the offending line of the file quoted (codespan).
    pub fn diagnostic(&self) -> String {
        self.errors
            .iter()
            .map(|(at, message)| match at {
                Some((line, column)) => {
                    diagnostic::render(&self.file, &self.text, *line, *column, message)
                }
                None => format!("error: {}: {message}", self.file),
            })
            .collect::<Vec<_>>()
            .join("\n")
    }
}

/// Reads, loads and compiles a material file under the default limits.
pub fn try_load_and_compile(
    path: &Path,
    scene: &SceneInfo,
) -> Result<CompiledMaterial, MaterialFailure> {
    try_load_and_compile_with(path, scene, &shadeloom_core::Limits::default())
}

/// [`try_load_and_compile`] under `limits`; every independent error of the file is kept.
pub fn try_load_and_compile_with(
    path: &Path,
    scene: &SceneInfo,
    limits: &shadeloom_core::Limits,
) -> Result<CompiledMaterial, MaterialFailure> {
    try_load_and_compile_for(path, scene, limits, shadeloom_core::host::standalone())
}

/// [`try_load_and_compile_with`] for the host interface `host`.
pub fn try_load_and_compile_for(
    path: &Path,
    scene: &SceneInfo,
    limits: &shadeloom_core::Limits,
    host: std::sync::Arc<dyn shadeloom_core::Host>,
) -> Result<CompiledMaterial, MaterialFailure> {
    let registry = shadeloom_techniques::registry();
    let file = path.display().to_string();
    let text = material::read_text(path, limits)
        .map_err(|e| MaterialFailure::from_errors(&file, "", e))?;
    let graph = material::load_str_with(&text, &file, &registry, limits)
        .map_err(|e| MaterialFailure::from_errors(&file, &text, e))?;
    shadeloom_core::compile_for(&graph, scene, host)
        .map_err(|e| MaterialFailure::from_compile(&file, &text, &e))
}

/// `e` as a [`MaterialFailure`] of the material file `path` (read again for its source line)
/// when it is a compile error that points into it, so that `render` and `compile --scene`
/// print `file:line:col: ...` as `compile` does; any other error as it is.
pub fn located(
    path: &Path,
    limits: &shadeloom_core::Limits,
    e: Box<dyn std::error::Error>,
) -> Box<dyn std::error::Error> {
    match e.downcast_ref::<shadeloom_core::CompileError>() {
        Some(c) if c.location().is_some() => {
            let text = material::read_text(path, limits).unwrap_or_default();
            Box::new(MaterialFailure::from_compile(
                &path.display().to_string(),
                &text,
                c,
            ))
        }
        _ => e,
    }
}

/// Loads and compiles a material file; `main` prints a failure's diagnostics with source
/// snippets.
pub fn load_and_compile(
    path: &Path,
    scene: &SceneInfo,
) -> Result<CompiledMaterial, MaterialFailure> {
    try_load_and_compile(path, scene)
}

/// Loads a material file for commands that render it: every independent error shown, each
/// with its source line.
pub fn load_material(
    path: &Path,
    registry: &shadeloom_core::Registry,
    limits: &shadeloom_core::Limits,
) -> Result<shadeloom_core::Graph, MaterialFailure> {
    let file = path.display().to_string();
    let text = material::read_text(path, limits)
        .map_err(|e| MaterialFailure::from_errors(&file, "", e))?;
    material::load_str_with(&text, &file, registry, limits)
        .map_err(|e| MaterialFailure::from_errors(&file, &text, e))
}

/// Output paths for a target's files.
pub fn output_paths(output: &Path, files: &[ShaderFile]) -> Vec<PathBuf> {
    if files.len() == 1 {
        return vec![output.to_path_buf()];
    }
    files
        .iter()
        .map(|f| output.with_extension(f.extension))
        .collect()
}

pub fn run(args: CompileArgs) -> Result<(), Box<dyn std::error::Error>> {
    let limits = args.input.limits();
    let mut scene = args.scene.load(&limits)?;
    if let Some(names) = &args.attributes {
        scene.mesh = parse_attributes(names)?;
    }
    let host = shadeloom_core::Hosts::with_std()
        .get(&args.host)
        .ok_or_else(|| format!("unknown host `{}`", args.host))?;
    let target = args
        .target
        .or_else(|| host.targets().first().copied())
        .unwrap_or(Target::Wgsl);
    let material = if args.scene.scene.is_some() || args.scene.probe.is_some() {
        let registry = shadeloom_techniques::registry();
        let graph = load_material(&args.material, &registry, &limits)?;
        specialize_and_compile(
            &graph,
            &scene,
            &registry,
            host,
            args.scene.explain,
            args.scene.probe(),
        )
        .map_err(|e| located(&args.material, &limits, e))?
    } else {
        let material = try_load_and_compile_for(&args.material, &scene.mesh, &limits, host)?;
        for d in &material.diagnostics {
            eprintln!("note: {d}");
        }
        material
    };
    let files = back::write(&material, target)?;
    let mut outputs: Vec<(PathBuf, Vec<u8>)> = files
        .iter()
        .zip(output_paths(&args.output, &files))
        .map(|(file, path)| (path, file.contents.as_bytes()))
        .collect();
    let json = args.reflect.as_ref().map(|_| material.reflection.to_json());
    if let (Some(reflect), Some(json)) = (&args.reflect, &json) {
        outputs.push((reflect.clone(), json.as_bytes().to_vec()));
    }
    if args.stats || args.stats_json.is_some() {
        let stats = shadeloom_core::stats::material_stats(&material)?;
        if args.stats {
            print!("{}", stats.table());
        }
        if let Some(path) = &args.stats_json {
            outputs.push((path.clone(), stats.to_json().into_bytes()));
        }
    }
    let paths: Vec<&Path> = outputs.iter().map(|(p, _)| p.as_path()).collect();
    input::check_outputs(&[&args.material], &paths)?;
    // Every file is staged first and moved into place only when all were written.
    let staged = outputs
        .iter()
        .map(|(path, bytes)| input::Staged::with_bytes(path, bytes))
        .collect::<Result<Vec<_>, _>>()?;
    for s in staged {
        s.commit()?;
    }
    for path in paths {
        println!("wrote {}", path.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::CompileArgs;
    use clap::Args;

    #[test]
    fn the_host_flags_help_names_every_registered_host() {
        let command = CompileArgs::augment_args(clap::Command::new("compile"));
        let host = command
            .get_arguments()
            .find(|a| a.get_id() == "host")
            .expect("--host");
        let help = host
            .get_long_help()
            .or(host.get_help())
            .expect("help")
            .to_string();
        for name in shadeloom_core::Hosts::with_std().names() {
            assert!(
                help.contains(name),
                "--host help does not name `{name}`: {help}"
            );
        }
    }
}
