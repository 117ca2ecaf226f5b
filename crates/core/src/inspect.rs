//! What a compiled material's entry points do, read from the validated naga module rather than
//! from the WGSL text: texture lookups by kind, derivatives, loops, helper calls and math
//! functions. Tests assert on it (a renamed local cannot make such an assert pass by accident),
//! and users can check a material's cost shape the same way.

use crate::compile::CompiledMaterial;
use naga::{Block, Expression, Function, SampleLevel, ShaderStage, Statement};
use std::collections::BTreeMap;

/// Counts over one entry point (functions it calls included).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct StageStats {
    /// `textureSample` (implicit derivatives).
    pub implicit_samples: usize,
    /// `textureSampleLevel` (and level-zero lookups).
    pub level_samples: usize,
    /// `textureSampleGrad`.
    pub grad_samples: usize,
    /// `dpdx` / `dpdy` / `fwidth`.
    pub derivatives: usize,
    /// `loop` / `for` statements.
    pub loops: usize,
    /// Module functions called (helpers), by name, each once.
    pub calls: Vec<String>,
    /// Math builtins by naga's name (`Sqrt`, `Pow`, `Normalize`, `InverseSqrt`, ...).
    pub math: BTreeMap<String, usize>,
}

impl StageStats {
    /// How often math function `name` (naga's `MathFunction` name) is used.
    pub fn math(&self, name: &str) -> usize {
        self.math.get(name).copied().unwrap_or(0)
    }
    /// Every texture lookup.
    pub fn samples(&self) -> usize {
        self.implicit_samples + self.level_samples + self.grad_samples
    }
}

/// The counts of `stage`'s entry point.
pub fn stage_stats(material: &CompiledMaterial, stage: ShaderStage) -> StageStats {
    let module = &material.module;
    let mut stats = StageStats::default();
    let mut seen = Vec::new();
    for ep in module.entry_points.iter().filter(|e| e.stage == stage) {
        visit_function(module, &ep.function, &mut stats, &mut seen);
    }
    stats.calls.sort();
    stats
}

fn visit_function(
    module: &naga::Module,
    f: &Function,
    stats: &mut StageStats,
    seen: &mut Vec<naga::Handle<Function>>,
) {
    for (_, e) in f.expressions.iter() {
        match e {
            Expression::ImageSample { level, .. } => match level {
                SampleLevel::Auto | SampleLevel::Bias(_) => stats.implicit_samples += 1,
                SampleLevel::Zero | SampleLevel::Exact(_) => stats.level_samples += 1,
                SampleLevel::Gradient { .. } => stats.grad_samples += 1,
            },
            Expression::Derivative { .. } => stats.derivatives += 1,
            Expression::Math { fun, .. } => {
                *stats.math.entry(format!("{fun:?}")).or_default() += 1;
            }
            _ => {}
        }
    }
    visit_block(module, &f.body, stats, seen);
}

fn visit_block(
    module: &naga::Module,
    block: &Block,
    stats: &mut StageStats,
    seen: &mut Vec<naga::Handle<Function>>,
) {
    for s in block.iter() {
        match s {
            Statement::Loop {
                body, continuing, ..
            } => {
                stats.loops += 1;
                visit_block(module, body, stats, seen);
                visit_block(module, continuing, stats, seen);
            }
            Statement::Block(b) => visit_block(module, b, stats, seen),
            Statement::If { accept, reject, .. } => {
                visit_block(module, accept, stats, seen);
                visit_block(module, reject, stats, seen);
            }
            Statement::Switch { cases, .. } => {
                for c in cases {
                    visit_block(module, &c.body, stats, seen);
                }
            }
            Statement::Call { function, .. } if !seen.contains(function) => {
                seen.push(*function);
                let callee = &module.functions[*function];
                stats
                    .calls
                    .push(callee.name.clone().unwrap_or_else(|| "?".into()));
                visit_function(module, callee, stats, seen);
            }
            _ => {}
        }
    }
}

/// [`stage_stats`] of the fragment stage.
pub fn fragment(material: &CompiledMaterial) -> StageStats {
    stage_stats(material, ShaderStage::Fragment)
}

/// [`stage_stats`] of the vertex stage.
pub fn vertex(material: &CompiledMaterial) -> StageStats {
    stage_stats(material, ShaderStage::Vertex)
}
