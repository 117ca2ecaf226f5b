//! Per-node cost of a compiled material, after Unreal's material statistics: each live node's
//! share of the module, attributed through the [`SourceMap`](crate::emit::SourceMap) (the byte
//! ranges each node wrote) from the spans naga keeps on every expression and statement, and on
//! every SPIR-V instruction (`OpLine`, written with naga's debug info).
//!
//! Per node and stage: ALU operations (binary, unary, math builtins, selects, relational
//! tests, conversions), texture samples by kind, derivatives, loops with their iteration bound
//! where it is a constant; per node: SPIR-V instructions, the varyings its outputs add and its
//! uniform fields. What no node wrote (core's prologue and stores, the entry glue) is the
//! `(core)` row; SPIR-V that sits outside any function (types, constants, decorations) the
//! `(module)` row. The rows add up to the whole: per stage to [`crate::inspect`]'s counts, and
//! SPIR-V to the instruction count of the material without debug info.

use crate::compile::CompiledMaterial;
use crate::error::CompileError;
use naga::{Block, Expression, Function, Handle, SampleLevel, ShaderStage, Statement};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The row of code no node wrote.
pub const CORE_ROW: &str = "(core)";
/// The row of SPIR-V outside functions.
pub const MODULE_ROW: &str = "(module)";

/// Counts of one node (or row) in one stage.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct StageCost {
    pub alu: usize,
    /// `textureSample` (implicit derivatives).
    pub implicit_samples: usize,
    /// `textureSampleLevel`.
    pub level_samples: usize,
    /// `textureSampleGrad`.
    pub grad_samples: usize,
    pub derivatives: usize,
    /// One entry per loop: its iteration bound when the loop counts to a constant.
    pub loops: Vec<Option<u32>>,
}

impl StageCost {
    pub fn samples(&self) -> usize {
        self.implicit_samples + self.level_samples + self.grad_samples
    }
    fn is_empty(&self) -> bool {
        *self == StageCost::default()
    }
}

/// One node's share (or the `(core)` / `(module)` rows).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct NodeCost {
    pub node: String,
    /// By stage name (`vertex`, `fragment`, or a function's name for the function shape).
    pub stages: BTreeMap<String, StageCost>,
    pub spirv_instructions: usize,
    pub varyings: usize,
    pub uniforms: usize,
}

/// Every live node's cost, in the order of the material's nodes, then the core and module rows.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct MaterialStats {
    pub material: String,
    pub rows: Vec<NodeCost>,
    /// The material's SPIR-V instruction count (no debug info): what the rows' SPIR-V adds up to.
    pub spirv_instructions: usize,
}

impl MaterialStats {
    /// The row of `node`.
    pub fn row(&self, node: &str) -> Option<&NodeCost> {
        self.rows.iter().find(|r| r.node == node)
    }

    /// The sum of every row in `stage`.
    pub fn stage_total(&self, stage: &str) -> StageCost {
        let mut total = StageCost::default();
        for c in self.rows.iter().filter_map(|r| r.stages.get(stage)) {
            add(&mut total, c);
        }
        total
    }

    /// The stages present, in module order.
    pub fn stage_names(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for r in &self.rows {
            for s in r.stages.keys() {
                if !names.contains(s) {
                    names.push(s.clone());
                }
            }
        }
        names
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default() + "\n"
    }

    /// The table people read.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{:<24} {:<10} {:>7} {:>5} {:>12} {:>6} {:<14} {:>8} {:>8}",
            "node",
            "stage",
            "SPIR-V",
            "ALU",
            "samples i/l/g",
            "deriv",
            "loops (bound)",
            "varyings",
            "uniforms"
        );
        let line = |out: &mut String,
                    node: &str,
                    stage: &str,
                    spirv: String,
                    c: &StageCost,
                    v: String,
                    u: String| {
            let loops = if c.loops.is_empty() {
                "-".to_string()
            } else {
                c.loops
                    .iter()
                    .map(|b| b.map_or("dyn".to_string(), |n| n.to_string()))
                    .collect::<Vec<_>>()
                    .join(",")
            };
            let _ = writeln!(
                out,
                "{:<24} {:<10} {:>7} {:>5} {:>12} {:>6} {:<14} {:>8} {:>8}",
                node,
                stage,
                spirv,
                c.alu,
                format!(
                    "{}/{}/{}",
                    c.implicit_samples, c.level_samples, c.grad_samples
                ),
                c.derivatives,
                loops,
                v,
                u
            );
        };
        for r in &self.rows {
            let mut first = true;
            let empty = StageCost::default();
            let stages: Vec<(&str, &StageCost)> = if r.stages.is_empty() {
                vec![("-", &empty)]
            } else {
                r.stages.iter().map(|(s, c)| (s.as_str(), c)).collect()
            };
            for (stage, c) in stages {
                let (spirv, v, u) = if first {
                    (
                        r.spirv_instructions.to_string(),
                        r.varyings.to_string(),
                        r.uniforms.to_string(),
                    )
                } else {
                    (String::new(), String::new(), String::new())
                };
                line(
                    &mut out,
                    if first { &r.node } else { "" },
                    stage,
                    spirv,
                    c,
                    v,
                    u,
                );
                first = false;
            }
        }
        for (k, stage) in self.stage_names().iter().enumerate() {
            let spirv = if k == 0 {
                self.spirv_instructions.to_string()
            } else {
                String::new()
            };
            let total = self.stage_total(stage);
            line(
                &mut out,
                if k == 0 { "total" } else { "" },
                stage,
                spirv,
                &total,
                String::new(),
                String::new(),
            );
        }
        out
    }
}

fn add(total: &mut StageCost, c: &StageCost) {
    total.alu += c.alu;
    total.implicit_samples += c.implicit_samples;
    total.level_samples += c.level_samples;
    total.grad_samples += c.grad_samples;
    total.derivatives += c.derivatives;
    total.loops.extend(c.loops.iter().copied());
}

/// The per-node cost of `material`.
pub fn material_stats(material: &CompiledMaterial) -> Result<MaterialStats, CompileError> {
    let owners = Owners::new(material);
    let mut rows: Vec<NodeCost> = owners
        .ids
        .iter()
        .map(|id| NodeCost {
            node: id.clone(),
            ..NodeCost::default()
        })
        .collect();
    rows.push(NodeCost {
        node: CORE_ROW.into(),
        ..NodeCost::default()
    });
    rows.push(NodeCost {
        node: MODULE_ROW.into(),
        ..NodeCost::default()
    });
    let core = owners.ids.len();
    let module = &material.module;
    // Stages: entry points, or each output function of the function shape.
    let mut roots: Vec<(String, &Function)> = module
        .entry_points
        .iter()
        .map(|e| {
            let name = match e.stage {
                ShaderStage::Vertex => "vertex".to_string(),
                ShaderStage::Fragment => "fragment".to_string(),
                other => format!("{other:?}").to_lowercase(),
            };
            (name, &e.function)
        })
        .collect();
    if roots.is_empty() {
        let outputs: Vec<&str> = material
            .reflection
            .functions
            .iter()
            .map(|f| f.name.as_str())
            .collect();
        roots = module
            .functions
            .iter()
            .filter(|(_, f)| f.name.as_deref().is_some_and(|n| outputs.contains(&n)))
            .map(|(_, f)| (f.name.clone().unwrap_or_default(), f))
            .collect();
    }
    for (stage, f) in roots {
        let mut seen: Vec<Handle<Function>> = Vec::new();
        let mut walk = Walk {
            module,
            owners: &owners,
            core,
            rows: &mut rows,
            stage: &stage,
            seen: &mut seen,
        };
        walk.function(f);
    }
    // SPIR-V by OpLine.
    let spirv = spirv_by_owner(material, &owners)?;
    for (row, n) in spirv.per_row.iter().enumerate() {
        rows[row.min(core + 1)].spirv_instructions += n;
    }
    for v in &material.reflection.varyings {
        if let Some(k) = node_of_value_name(&v.name).filter(|k| *k < core) {
            rows[k].varyings += 1;
        }
    }
    for u in &material.reflection.uniforms {
        if let Some(k) = owners.ids.iter().position(|id| *id == u.node) {
            rows[k].uniforms += 1;
        }
    }
    rows.retain(|r| {
        r.spirv_instructions > 0
            || r.varyings > 0
            || r.uniforms > 0
            || r.stages.values().any(|c| !c.is_empty())
    });
    Ok(MaterialStats {
        material: material.name.clone(),
        rows,
        spirv_instructions: crate::back::spirv_size(material)?.instructions,
    })
}

/// A node output's value name is `n<topological index>_<port>` (core's name table), which is
/// also the varying that carries it.
fn node_of_value_name(name: &str) -> Option<usize> {
    let rest = name.strip_prefix('n')?;
    let (digits, _) = rest.split_once('_')?;
    digits.parse().ok()
}

/// The node (by index) that wrote each byte of the WGSL; `None`: core's own.
struct Owners {
    ids: Vec<String>,
    by_byte: Vec<u32>,
    line_starts: Vec<usize>,
}

impl Owners {
    fn new(material: &CompiledMaterial) -> Self {
        let wgsl = &material.wgsl;
        let ids: Vec<String> = material
            .source_map
            .nodes()
            .iter()
            .map(|n| n.id.clone())
            .collect();
        let mut ranges: Vec<(std::ops::Range<usize>, usize)> =
            material.source_map.ranges().collect();
        // Longest first, so the innermost range wins (as `SourceMap::node_at` decides).
        ranges.sort_by_key(|(r, _)| std::cmp::Reverse(r.len()));
        let mut by_byte = vec![u32::MAX; wgsl.len() + 1];
        for (r, k) in ranges {
            for b in &mut by_byte[r.start.min(wgsl.len())..r.end.min(wgsl.len())] {
                *b = k as u32;
            }
        }
        let mut line_starts = vec![0];
        line_starts.extend(wgsl.match_indices('\n').map(|(i, _)| i + 1));
        Owners {
            ids,
            by_byte,
            line_starts,
        }
    }

    /// The row of byte `offset`: a node index, or `core` for unowned bytes.
    fn at(&self, offset: usize, core: usize) -> usize {
        match self.by_byte.get(offset) {
            Some(&k) if k != u32::MAX => k as usize,
            _ => core,
        }
    }

    /// The byte offset of a 1-based line and column.
    fn offset(&self, line: u32, column: u32) -> Option<usize> {
        let start = *self.line_starts.get((line as usize).checked_sub(1)?)?;
        Some(start + (column as usize).saturating_sub(1))
    }
}

/// Walks one stage's functions, attributing expressions and loops by span.
struct Walk<'a> {
    module: &'a naga::Module,
    owners: &'a Owners,
    core: usize,
    rows: &'a mut Vec<NodeCost>,
    stage: &'a str,
    seen: &'a mut Vec<Handle<Function>>,
}

impl Walk<'_> {
    fn cost(&mut self, span: naga::Span) -> &mut StageCost {
        let row = match span.to_range() {
            Some(r) => self.owners.at(r.start, self.core),
            None => self.core,
        };
        self.rows[row]
            .stages
            .entry(self.stage.to_string())
            .or_default()
    }

    fn function(&mut self, f: &Function) {
        for (h, e) in f.expressions.iter() {
            let span = f.expressions.get_span(h);
            match e {
                Expression::ImageSample { level, .. } => {
                    let c = self.cost(span);
                    match level {
                        SampleLevel::Auto | SampleLevel::Bias(_) => c.implicit_samples += 1,
                        SampleLevel::Zero | SampleLevel::Exact(_) => c.level_samples += 1,
                        SampleLevel::Gradient { .. } => c.grad_samples += 1,
                    }
                }
                Expression::Derivative { .. } => self.cost(span).derivatives += 1,
                Expression::Binary { .. }
                | Expression::Unary { .. }
                | Expression::Math { .. }
                | Expression::Select { .. }
                | Expression::Relational { .. }
                | Expression::As { .. } => self.cost(span).alu += 1,
                _ => {}
            }
        }
        self.block(f, &f.body);
    }

    fn block(&mut self, f: &Function, block: &Block) {
        for (s, span) in block.span_iter() {
            match s {
                Statement::Loop {
                    body, continuing, ..
                } => {
                    let bound = loop_bound(f, body);
                    self.cost(*span).loops.push(bound);
                    self.block(f, body);
                    self.block(f, continuing);
                }
                Statement::Block(b) => self.block(f, b),
                Statement::If { accept, reject, .. } => {
                    self.block(f, accept);
                    self.block(f, reject);
                }
                Statement::Switch { cases, .. } => {
                    for c in cases {
                        self.block(f, &c.body);
                    }
                }
                Statement::Call { function, .. } if !self.seen.contains(function) => {
                    self.seen.push(*function);
                    let callee = &self.module.functions[*function];
                    self.function(callee);
                }
                _ => {}
            }
        }
    }
}

/// The constant a `for (var i = 0; i < N; ...)` loop counts to: its body opens with
/// `if (i < N) {} else { break; }` (naga's lowering), N a literal.
fn loop_bound(f: &Function, body: &Block) -> Option<u32> {
    for s in body.iter() {
        match s {
            Statement::Emit(_) => continue,
            Statement::If {
                condition, reject, ..
            } if matches!(reject.first(), Some(Statement::Break)) => {
                if let Expression::Binary {
                    op: naga::BinaryOperator::Less,
                    right,
                    ..
                } = f.expressions[*condition]
                {
                    return match f.expressions[right] {
                        Expression::Literal(naga::Literal::I32(n)) => u32::try_from(n).ok(),
                        Expression::Literal(naga::Literal::U32(n)) => Some(n),
                        _ => None,
                    };
                }
                return None;
            }
            _ => return None,
        }
    }
    None
}

/// SPIR-V instruction counts by row, from the `OpLine`s of the module written with debug info.
struct SpirvRows {
    per_row: Vec<usize>,
}

fn spirv_by_owner(material: &CompiledMaterial, owners: &Owners) -> Result<SpirvRows, CompileError> {
    use naga::back::spv;
    // DEBUG writes the `OpLine`s (and names, which are not counted).
    let options = spv::Options {
        flags: spv::WriterFlags::DEBUG,
        debug_info: Some(spv::DebugInfo {
            source_code: &material.wgsl,
            file_name: "material.wgsl",
            language: spv::SourceLanguage::WGSL,
        }),
        ..Default::default()
    };
    let words = spv::write_vec(&material.module, &material.info, &options, None)
        .map_err(|e| crate::back::backend_error(crate::back::Target::SpirV, e))?;
    let core = owners.ids.len();
    let module_row = core + 1;
    let mut per_row = vec![0; core + 2];
    let (mut at, mut in_function, mut current) = (5, false, None::<usize>);
    while at < words.len() {
        let count = ((words[at] >> 16) as usize).max(1);
        let opcode = words[at] & 0xffff;
        match opcode {
            OP_LINE => {
                current = words
                    .get(at + 2..at + 4)
                    .and_then(|w| owners.offset(w[0], w[1]))
                    .map(|offset| owners.at(offset, core));
            }
            OP_NO_LINE => current = None,
            op if DEBUG_OPS.contains(&op) => {}
            op => {
                let row = if op == OP_FUNCTION {
                    in_function = true;
                    current = None;
                    core
                } else if in_function {
                    current.unwrap_or(core)
                } else {
                    module_row
                };
                per_row[row] += 1;
                if op == OP_FUNCTION_END {
                    in_function = false;
                    current = None;
                }
                if BLOCK_ENDS.contains(&op) {
                    current = None;
                }
            }
        }
        at += count;
    }
    Ok(SpirvRows { per_row })
}

const OP_LINE: u32 = 8;
const OP_NO_LINE: u32 = 317;
const OP_FUNCTION: u32 = 54;
const OP_FUNCTION_END: u32 = 56;
/// OpSourceContinued, OpSource, OpSourceExtension, OpName, OpMemberName, OpString,
/// OpModuleProcessed: what the debug info adds besides the lines.
const DEBUG_OPS: [u32; 7] = [2, 3, 4, 5, 6, 7, 330];
/// OpBranch, OpBranchConditional, OpSwitch, OpKill, OpReturn, OpReturnValue, OpUnreachable:
/// a line's scope ends with its block.
const BLOCK_ENDS: [u32; 7] = [249, 250, 251, 252, 253, 254, 255];
