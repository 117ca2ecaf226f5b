//! `shadeloom report`: measure, then present. The accuracy sweeps live beside the techniques
//! ([`shadeloom_techniques::sweeps`], shared with their tests); [`cost`] adds what each
//! variant costs on the GPU; [`markdown`] writes the measured rows as `report.md`, [`charts`]
//! draws each sweep's error against cost as `charts/<sweep id>.png`, and `report.json` holds
//! the same rows for tools (the error-budget selection reads them).

pub mod charts;
pub mod compile_growth;
mod cost;
mod markdown;
mod material;
mod variant_table;

use clap::Args;
use serde::Serialize;
use shadeloom_techniques::sweeps::{self, Sweep};
use std::collections::HashMap;
use std::path::PathBuf;
use std::time::Instant;

pub use cost::Cost;

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// A material (RON): chart its own nodes' measured variants (each tried in its place,
    /// the whole material timed) instead of running the built-in sweeps.
    pub material: Option<PathBuf>,
    /// Output folder: report.md, report.json and charts/<sweep>.png are written there.
    #[arg(short, long, default_value = "out")]
    pub output: PathBuf,
    /// Frames timed per variant.
    #[arg(long, default_value_t = 12)]
    pub frames: u32,
}

/// Everything measured, as written to `report.json`.
#[derive(Debug, Serialize)]
pub struct Report {
    pub adapter: String,
    pub backend: String,
    /// Which clock gave `gpu_ms` ([`shadeloom_wgpu::Clock::label`]).
    pub clock: String,
    pub frames: u32,
    /// Width and height of the timed full-screen pass.
    pub size: u32,
    /// Wall-clock seconds of the CPU sweeps and of the GPU costs.
    pub sweep_seconds: f64,
    pub cost_seconds: f64,
    pub sections: Vec<Section>,
    /// Compile time of growing chains ([`compile_growth`]).
    pub compile_growth: compile_growth::Growth,
}

/// One sweep with the cost of each of its variants (`None`: the variant runs no node).
#[derive(Debug, Serialize)]
pub struct Section {
    #[serde(flatten)]
    pub sweep: Sweep,
    pub costs: Vec<Option<Cost>>,
}

/// The file a sweep's chart is written to, relative to the report folder (written by
/// [`charts`], linked by [`markdown`]).
pub fn chart_path(sweep_id: &str) -> String {
    format!("charts/{sweep_id}.png")
}

/// Runs every sweep and times every variant.
pub fn measure(frames: u32) -> Result<Report, Box<dyn std::error::Error>> {
    let timer = cost::Timer::new(frames)?;
    let info = timer.renderer.adapter_info();
    let start = Instant::now();
    let sweeps = sweeps::all(&crate::bundled::root().join("assets/hdri"))?;
    let sweep_seconds = start.elapsed().as_secs_f64();
    // Variants that run the same node (SH L2 with and without a window, every cube size)
    // are timed once.
    let mut timed: HashMap<String, Cost> = HashMap::new();
    let mut sections = Vec::new();
    for sweep in sweeps {
        let mut costs = Vec::new();
        for row in &sweep.variants {
            let Some(spec) = &row.node else {
                costs.push(None);
                continue;
            };
            let key = serde_json::to_string(spec)?;
            let cost = match timed.get(&key) {
                Some(c) => c.clone(),
                None => {
                    let c = timer.cost(spec)?;
                    timed.insert(key, c.clone());
                    c
                }
            };
            costs.push(Some(cost));
        }
        sections.push(Section { sweep, costs });
    }
    let cost_seconds = start.elapsed().as_secs_f64() - sweep_seconds;
    let compile_growth = compile_growth::measure(&shadeloom_techniques::registry())?;
    Ok(Report {
        sweep_seconds,
        cost_seconds,
        adapter: info.name,
        backend: format!("{:?}", info.backend),
        clock: timer.clock().label().to_string(),
        frames: timer.frames,
        size: cost::SIZE,
        sections,
        compile_growth,
    })
}

pub fn run(args: ReportArgs) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(path) = &args.material {
        for written in material::run(path, &args.output, args.frames)? {
            println!("wrote {}", written.display());
        }
        return Ok(());
    }
    let report = measure(args.frames)?;
    let md = markdown::write(&report);
    std::fs::create_dir_all(&args.output)?;
    let md_path = args.output.join("report.md");
    std::fs::write(&md_path, md)?;
    let json_path = args.output.join("report.json");
    std::fs::write(&json_path, serde_json::to_string_pretty(&report)? + "\n")?;
    let charts = charts::write_all(&report.sections, &args.output)?;
    println!(
        "wrote {}, {} and {} charts in {}",
        md_path.display(),
        json_path.display(),
        charts.len(),
        args.output.join("charts").display()
    );
    let table = variant_table::write(&report, &args.output)?;
    println!("wrote {} (the error budgets' table)", table.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The whole report on the test adapter: every variant that names a node is timed with a
    /// finite positive time, the Markdown lists every variant and the clock, and the JSON rows
    /// keep one value per measure.
    #[test]
    fn every_variant_is_timed_and_written() {
        if shadeloom_wgpu::test_renderer().is_none() {
            return;
        }
        let report = measure(1).expect("report");
        let md = markdown::write(&report);
        assert!(md.contains(&format!("**{}**", report.clock)), "{md}");
        let json = serde_json::to_value(&report).expect("json");
        for (k, s) in report.sections.iter().enumerate() {
            assert!(!s.sweep.variants.is_empty(), "{}", s.sweep.id);
            assert_eq!(s.costs.len(), s.sweep.variants.len(), "{}", s.sweep.id);
            for (row, cost) in s.sweep.variants.iter().zip(&s.costs) {
                let cost = cost.as_ref().expect("every variant runs a node");
                assert!(
                    cost.gpu_ms.is_finite() && cost.gpu_ms > 0.0,
                    "{}",
                    row.variant
                );
                assert!(cost.spirv_instructions > 100, "{}", row.variant);
                assert_eq!(row.errors.len(), s.sweep.measures.len(), "{}", row.variant);
                assert!(
                    md.contains(&format!("| {} |", row.variant)),
                    "{}",
                    row.variant
                );
            }
            let rows = json["sections"][k]["variants"].as_array().expect("rows");
            assert_eq!(rows.len(), s.sweep.variants.len());
            assert_eq!(json["sections"][k]["id"], s.sweep.id);
        }
    }
}
