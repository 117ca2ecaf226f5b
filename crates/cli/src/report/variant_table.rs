//! The variant table the error-budget selection reads: every measured variant that runs a
//! node, with its errors by measure and its cost (written as `variants.json`; the checked-in
//! copy is `crates/techniques/data/variants.json`).

use super::Report;
use shadeloom_core::link::{VariantCost, VariantRow, VariantTable};

pub fn table(report: &Report) -> VariantTable {
    let mut rows = Vec::new();
    for section in &report.sections {
        let sweep = &section.sweep;
        for (row, cost) in sweep.variants.iter().zip(&section.costs) {
            let (Some(node), Some(cost)) = (&row.node, cost) else {
                continue;
            };
            rows.push(VariantRow {
                sweep: sweep.id.to_string(),
                variant: row.variant.clone(),
                kind: node.kind.clone(),
                options: node.options.clone(),
                selectable: shadeloom_techniques::sweeps::table::selectable_options(sweep.id)
                    .iter()
                    .map(|k| k.to_string())
                    .collect(),
                errors: sweep
                    .measures
                    .iter()
                    .zip(&row.errors)
                    .map(|(m, e)| (m.name.clone(), *e))
                    .collect(),
                cost: VariantCost {
                    spirv_instructions: cost.spirv_instructions,
                    fragment_samples: cost.fragment_samples,
                    fragment_loops: cost.fragment_loops,
                    gpu_ms: cost.gpu_ms,
                },
            });
        }
    }
    VariantTable {
        generated_by: format!("shadeloom report (frames {})", report.frames),
        adapter: format!("{} ({}, {})", report.adapter, report.backend, report.clock),
        rows,
    }
}

/// Writes `dir/variants.json`.
pub fn write(
    report: &Report,
    dir: &std::path::Path,
) -> Result<std::path::PathBuf, Box<dyn std::error::Error>> {
    let path = dir.join("variants.json");
    std::fs::write(&path, serde_json::to_string_pretty(&table(report))? + "\n")?;
    Ok(path)
}
