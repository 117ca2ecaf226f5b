//! The report as Markdown: one table per sweep (its error measures, then the cost columns),
//! and the per-case table where a sweep ran over several cases. Only formatting happens here.

use super::{Report, Section};
use shadeloom_techniques::sweeps::Unit;
use std::fmt::Write;

/// One value in its unit; `None` is a measure without a finite value.
pub(super) fn format_value(value: Option<f64>, unit: Unit) -> String {
    let Some(x) = value else {
        return "unbounded".into();
    };
    match unit {
        Unit::Uv => format!("{x:.2e}"),
        Unit::Degrees if x >= 1.0 => format!("{x:.1}°"),
        Unit::Degrees if x >= 0.01 => format!("{x:.3}°"),
        Unit::Degrees => format!("{x:.2e}°"),
        Unit::Relative => format!("{:.2}%", 100.0 * x),
        Unit::Absolute => format!("{x:.4}"),
        Unit::Ratio => format!("{x:.2}"),
        Unit::Count => format!("{x:.0}"),
    }
}

/// A Markdown table's header row and separator.
fn table_header(md: &mut String, columns: &[String]) {
    let _ = writeln!(md, "| {} |", columns.join(" | "));
    let _ = writeln!(md, "|{}", "---|".repeat(columns.len()));
}

fn section(md: &mut String, s: &Section) {
    let sweep = &s.sweep;
    let _ = writeln!(md, "\n## {}\n\n{}\n", sweep.title, sweep.method);
    let measure = &sweep.measures[sweep.primary];
    let _ = writeln!(
        md,
        "![{title}: {measure} against cost]({path})\n\n[{path}]({path}): {measure} against \
         SPIR-V instructions and GPU time, the Pareto front in red.\n",
        title = sweep.title,
        measure = measure.name,
        path = super::chart_path(sweep.id)
    );
    let mut columns = vec!["variant".to_string()];
    columns.extend(sweep.measures.iter().map(|m| m.name.clone()));
    columns.extend(["GPU ms", "SPIR-V instr", "fs samples (loops)"].map(String::from));
    table_header(md, &columns);
    for (row, cost) in sweep.variants.iter().zip(&s.costs) {
        let mut cells = vec![row.variant.clone()];
        cells.extend(
            row.errors
                .iter()
                .zip(&sweep.measures)
                .map(|(e, m)| format_value(*e, m.unit)),
        );
        match cost {
            Some(c) => cells.extend([
                format!("{:.3}", c.gpu_ms),
                c.spirv_instructions.to_string(),
                format!("{} ({})", c.fragment_samples, c.fragment_loops),
            ]),
            None => cells.extend(["-", "-", "-"].map(String::from)),
        }
        let _ = writeln!(md, "| {} |", cells.join(" | "));
    }
    if sweep.cases.is_empty() {
        return;
    }
    // Cases as rows, variants as columns: mean / max of each.
    let mut variants: Vec<&str> = Vec::new();
    let mut cases: Vec<&str> = Vec::new();
    for c in &sweep.cases {
        if !variants.contains(&c.variant.as_str()) {
            variants.push(&c.variant);
        }
        if !cases.contains(&c.case.as_str()) {
            cases.push(&c.case);
        }
    }
    md.push('\n');
    let mut columns = vec!["case (mean / max)".to_string()];
    columns.extend(variants.iter().map(|v| v.to_string()));
    table_header(md, &columns);
    let unit = sweep.measures[sweep.primary].unit;
    for case in cases {
        let mut cells = vec![case.to_string()];
        for v in &variants {
            let cell = sweep
                .cases
                .iter()
                .find(|c| c.case == case && c.variant == *v)
                .map(|c| {
                    c.errors
                        .iter()
                        .map(|e| format_value(*e, unit))
                        .collect::<Vec<_>>()
                        .join(" / ")
                })
                .unwrap_or_else(|| "-".into());
            cells.push(cell);
        }
        let _ = writeln!(md, "| {} |", cells.join(" | "));
    }
}

/// The whole report.
pub fn write(report: &Report) -> String {
    let mut md = String::from("# shadeloom technique report\n\n");
    let _ = writeln!(
        md,
        "Error: each variant's CPU reference (the same arithmetic as its WGSL) against ground \
         truth, measured by the sweeps in `crates/techniques/src/sweeps/` (the techniques' tests \
         assert on the same measurements). Cost: a full-screen {0}x{0} pass of a material holding \
         only the node on `{1}` ({2}): median of {3} frames (3 where that many would take over \
         150 ms) timed with **{4}**; the SPIR-V \
         instruction count of that material; texture lookups written in its fragment stage (a \
         lookup inside a loop counts once; the loops are in parentheses). The same rows are in \
         `report.json`; each section's chart (`charts/<sweep>.png`) plots its primary error \
         column (the one error budgets read) against the SPIR-V instructions and against the \
         GPU time, the Pareto front (the variants no other beats on both) in red.",
        report.size, report.adapter, report.backend, report.frames, report.clock
    );
    for s in &report.sections {
        section(&mut md, s);
    }
    md.push_str(&super::compile_growth::markdown(&report.compile_growth));
    let _ = writeln!(
        md,
        "\nMeasured in {:.1} s (CPU sweeps {:.1} s, GPU costs {:.1} s).",
        report.sweep_seconds + report.cost_seconds,
        report.sweep_seconds,
        report.cost_seconds
    );
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_written_in_their_unit() {
        assert_eq!(format_value(Some(0.0123), Unit::Relative), "1.23%");
        assert_eq!(format_value(Some(12.34), Unit::Degrees), "12.3°");
        assert_eq!(format_value(Some(0.389), Unit::Degrees), "0.389°");
        assert_eq!(format_value(Some(3.2e-5), Unit::Degrees), "3.20e-5°");
        assert_eq!(format_value(Some(4.5e-4), Unit::Uv), "4.50e-4");
        assert_eq!(format_value(None, Unit::Ratio), "unbounded");
        assert_eq!(format_value(Some(3.0), Unit::Count), "3");
    }
}
