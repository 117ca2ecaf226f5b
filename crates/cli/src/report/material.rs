//! `shadeloom report MATERIAL.ron -o DIR`: the report's charts for a user's material. Every
//! node of it that the checked-in variant table measures is tried with each measured variant
//! in its place; the whole material is compiled and timed each time (its SPIR-V instructions
//! and GPU time on the report's full-screen quad, its textures as the renderer resolves them),
//! beside the variant's measured error (the table's, from the technique's sweep). One chart
//! per node: `DIR/charts/<material>-<node>.png`, and `DIR/report.md` with the same rows and
//! each candidate's own cost in the material (`shadeloom_core::stats`).

use super::charts::{self, ChartData, ChartPoint};
use super::cost::Timer;
use shadeloom_core::link::{Choice, select_variants};
use shadeloom_core::scene::Budget;
use shadeloom_core::{Graph, Scene};
use shadeloom_techniques::sweeps::Unit;
use shadeloom_wgpu::TextureResources;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Every node the table covers, with all its candidates: a budget no variant can miss on the
/// first measure of each sweep with rows of one of the material's node kinds.
fn choices(graph: &Graph) -> Result<Vec<Choice>, Box<dyn std::error::Error>> {
    let registry = shadeloom_techniques::registry();
    let table = shadeloom_techniques::sweeps::table::checked_in()?;
    let kinds: Vec<String> = graph
        .nodes()
        .map(|(_, n)| n.node.kind().to_string())
        .collect();
    let mut budgets: Vec<Budget> = Vec::new();
    for row in &table.rows {
        if !kinds.contains(&row.kind) || budgets.iter().any(|b| b.sweep == row.sweep) {
            continue;
        }
        if let Some(measure) = row.errors.keys().next() {
            budgets.push(Budget {
                sweep: row.sweep.clone(),
                measure: measure.clone(),
                max: f64::MAX,
            });
        }
    }
    let mut all = Vec::new();
    // One sweep at a time: a kind measured by two sweeps gets a chart for each.
    for b in budgets {
        let scene = Scene {
            budgets: vec![b],
            ..Scene::default()
        };
        all.extend(select_variants(graph, &registry, &table, &scene)?.choices);
    }
    Ok(all)
}

/// Writes the charts and `report.md` for `material`; returns the files written.
pub fn run(
    material: &Path,
    output: &Path,
    frames: u32,
) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let limits = shadeloom_core::Limits::default();
    let registry = shadeloom_techniques::registry();
    let graph = crate::compile::load_material(material, &registry, &limits)?;
    let stem = material
        .file_stem()
        .map(|s| shadeloom_core::ident::sanitize(&s.to_string_lossy()).into_owned())
        .unwrap_or_else(|| "material".into());
    let choices = choices(&graph)?;
    if choices.is_empty() {
        return Err(format!(
            "{}: no node of this material has measured variants (the table covers {})",
            material.display(),
            "parallax-offset, perturb-normal, hemisphere-ambient, env-lookup, sh-eval, sh-lights, ao-modulate"
        )
        .into());
    }
    let timer = Timer::new(frames)?;
    let base = material
        .parent()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("."));
    std::fs::create_dir_all(output.join("charts"))?;
    let mut md = format!(
        "# {}: speed against error\n\nEach node the variant table measures, with every \
         measured variant in its place; cost of the whole material on {} ({}), error as the \
         technique's sweep measured it.\n",
        graph.name,
        timer.renderer.adapter_info().name,
        timer.clock().label()
    );
    let mut written = Vec::new();
    for choice in &choices {
        let measure = &choice.budgets[0].measure;
        let _ = write!(
            md,
            "\n## `{}` (sweep `{}`)\n\n| variant | {measure} | SPIR-V | GPU ms | the node in the material |\n|---|---|---|---|---|\n",
            choice.node.id, choice.sweep
        );
        let mut points = Vec::new();
        for (k, c) in choice.candidates.iter().enumerate() {
            let node = choice.candidate_node(&registry, k)?;
            let with =
                shadeloom_core::heatmap::with_nodes(&graph, &[(choice.node.id.clone(), node)]);
            let compiled = shadeloom_core::compile(&with, &Default::default())?;
            let mut resources = TextureResources::new(&base);
            let cost = timer.cost_of(&compiled, &mut resources)?;
            let stats = shadeloom_core::stats::material_stats(&compiled)?;
            let node_cost = stats
                .row(&choice.node.id)
                .map_or("-".to_string(), crate::compile::node_cost_line);
            let label = c.variants.join(", ");
            let error = c.errors[0];
            let _ = writeln!(
                md,
                "| {label} | {} | {} | {:.3} | {node_cost} |",
                error.map_or("-".into(), |e| format!("{e:.3e}")),
                cost.spirv_instructions,
                cost.gpu_ms
            );
            points.push(ChartPoint {
                label,
                error,
                instructions: Some(cost.spirv_instructions as f64),
                gpu_ms: Some(cost.gpu_ms),
            });
        }
        let id = format!(
            "{stem}-{}",
            shadeloom_core::ident::sanitize(&choice.node.id)
        );
        let data = ChartData {
            id: id.clone(),
            title: format!("{}, node `{}`", graph.name, choice.node.id),
            error_name: format!("{measure} (sweep {})", choice.sweep),
            unit: Unit::Absolute,
            points,
        };
        let path = output.join(super::chart_path(&id));
        std::fs::write(&path, charts::encode_png(&charts::render(&data)?, &id)?)?;
        let _ = writeln!(md, "\n![{id}]({})", super::chart_path(&id));
        written.push(path);
    }
    let md_path = output.join("report.md");
    std::fs::write(&md_path, md)?;
    written.push(md_path);
    Ok(written)
}
