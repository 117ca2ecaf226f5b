//! Error budgets: the cheapest measured variant whose error meets every budget of its sweep.
//! The [`VariantTable`] is what `shadeloom report` measured (cost and error of each variant of
//! each technique, written as JSON and checked in beside the techniques); core reads it without
//! knowing any technique: a candidate is a node kind plus the options that make the variant.

use crate::error::NodeAt;
use crate::graph::Graph;
use crate::registry::{Registry, RegistryError};
use crate::scene::{Budget, Diagnostic, DiagnosticKind, Scene, TargetClass};
use crate::signature::Options;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Measured variants of every technique, as `shadeloom report` writes them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantTable {
    /// The command and adapter that measured it.
    pub generated_by: String,
    pub adapter: String,
    pub rows: Vec<VariantRow>,
}

/// One measured variant: the node that runs it, its errors by measure and its cost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantRow {
    pub sweep: String,
    pub variant: String,
    pub kind: String,
    pub options: Options,
    /// The option keys a budget may change (the algorithm); every other key (a texture
    /// encoding, an SH order whose coefficients were baked) must equal the node's own.
    pub selectable: Vec<String>,
    /// `None`: no finite value was measured.
    pub errors: BTreeMap<String, Option<f64>>,
    pub cost: VariantCost,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantCost {
    /// SPIR-V instructions of the module (both stages).
    pub spirv_instructions: usize,
    /// Texture lookups in the fragment stage's code (a loop's lookup counts once).
    pub fragment_samples: usize,
    pub fragment_loops: usize,
    /// Median GPU time of the report's full-screen pass on the table's adapter.
    pub gpu_ms: f64,
}

impl VariantCost {
    /// What "cheaper" means on `target`: the measured time first on desktop (it sees loop
    /// trip counts, which static counts do not), loops of lookups and lookups first where
    /// bandwidth is scarce; SPIR-V instructions break ties.
    fn cmp_on(&self, other: &VariantCost, target: TargetClass) -> std::cmp::Ordering {
        let statics = |c: &VariantCost| (c.fragment_loops, c.fragment_samples);
        match target {
            TargetClass::Desktop => self.gpu_ms.total_cmp(&other.gpu_ms),
            TargetClass::Mobile | TargetClass::Web => statics(self)
                .cmp(&statics(other))
                .then(self.gpu_ms.total_cmp(&other.gpu_ms)),
        }
        .then(self.spirv_instructions.cmp(&other.spirv_instructions))
    }
}

/// Why a table could not be read or a budget not applied.
#[derive(Debug, thiserror::Error)]
pub enum SelectError {
    #[error("the variant table is not valid JSON of its schema: {0}")]
    Json(String),
    #[error("budget for unknown sweep `{sweep}`{}; sweeps: {known}", crate::suggest::did_you_mean(.suggestion))]
    UnknownSweep {
        sweep: String,
        suggestion: Option<String>,
        known: String,
    },
    #[error("budget for unknown measure `{measure}` of sweep `{sweep}`{}; measures: {known}", crate::suggest::did_you_mean(.suggestion))]
    UnknownMeasure {
        sweep: String,
        measure: String,
        suggestion: Option<String>,
        known: String,
    },
    #[error("variant `{variant}` of the table: {error}")]
    BadRow {
        variant: String,
        error: RegistryError,
    },
    #[error("{node}: no measured variant meets the budget\n{explanation}")]
    Unmet { node: NodeAt, explanation: String },
}

impl VariantTable {
    pub fn from_json(text: &str) -> Result<Self, SelectError> {
        serde_json::from_str(text).map_err(|e| SelectError::Json(e.to_string()))
    }

    /// Every row names a node kind of `registry` that accepts its options.
    pub fn check(&self, registry: &Registry) -> Result<(), SelectError> {
        for row in &self.rows {
            registry
                .create(&row.kind, &row.options)
                .map_err(|error| SelectError::BadRow {
                    variant: format!("{} / {}", row.sweep, row.variant),
                    error,
                })?;
        }
        Ok(())
    }

    fn sweeps(&self) -> Vec<&str> {
        let mut s: Vec<&str> = self.rows.iter().map(|r| r.sweep.as_str()).collect();
        s.sort();
        s.dedup();
        s
    }
}

/// One shader the selection could pick: the rows with the same kind and options (variants
/// that differ only in baked data share a shader; its error is the worst of them).
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    pub variants: Vec<String>,
    pub options: Options,
    /// Per budget, in the order of [`Choice::budgets`].
    pub errors: Vec<Option<f64>>,
    pub cost: VariantCost,
    pub meets: bool,
}

/// The selection for one node: its candidates cheapest first and which one it took.
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    pub node: NodeAt,
    pub sweep: String,
    pub budgets: Vec<Budget>,
    pub candidates: Vec<Candidate>,
    /// Index into `candidates`.
    pub chosen: usize,
    pub target: TargetClass,
    /// The node's kind and own options, and the keys a candidate changes in them.
    pub kind: String,
    pub own: Options,
    pub selectable: Vec<String>,
}

impl Choice {
    /// The choice and why, one candidate per line (what `--explain` prints).
    pub fn explain(&self) -> String {
        self.explain_with(|_| None)
    }

    /// [`Choice::explain`] with `node_cost(k)` (candidate `k`'s own cost in the material,
    /// e.g. from `shadeloom_core::stats`) written at the end of its line.
    pub fn explain_with(&self, node_cost: impl Fn(usize) -> Option<String>) -> String {
        let budgets: Vec<String> = self
            .budgets
            .iter()
            .map(|b| format!("{} <= {}", b.measure, b.max))
            .collect();
        let mut out = format!(
            "{}: sweep `{}`, budget {}, cheapest first on {:?}:\n",
            self.node,
            self.sweep,
            budgets.join(" and "),
            self.target
        );
        for (k, c) in self.candidates.iter().enumerate() {
            let errors: Vec<String> = c
                .errors
                .iter()
                .map(|e| e.map_or("unmeasured".into(), |e| format!("{e:.3e}")))
                .collect();
            let cost = node_cost(k).map_or(String::new(), |c| format!("  | node: {c}"));
            let _ = writeln!(
                out,
                "  {} {:<28} error {:<24} cost {:.3} ms, {} instr, {} lookups, {} loops  {}{cost}",
                if k == self.chosen { "->" } else { "  " },
                c.variants.join(", "),
                errors.join(" / "),
                c.cost.gpu_ms,
                c.cost.spirv_instructions,
                c.cost.fragment_samples,
                c.cost.fragment_loops,
                if c.meets { "meets" } else { "over budget" }
            );
        }
        out
    }

    /// The candidate with the smallest errors (budgets in order, unmeasured last; the
    /// cheaper of equals): the reference a chosen variant's error heatmap compares with.
    pub fn most_accurate(&self) -> usize {
        let key = |c: &Candidate| -> Vec<f64> {
            c.errors
                .iter()
                .map(|e| e.unwrap_or(f64::INFINITY))
                .collect()
        };
        (0..self.candidates.len())
            .min_by(|a, b| {
                let (ka, kb) = (key(&self.candidates[*a]), key(&self.candidates[*b]));
                ka.iter()
                    .zip(&kb)
                    .map(|(x, y)| x.total_cmp(y))
                    .find(|o| o.is_ne())
                    .unwrap_or(std::cmp::Ordering::Equal)
                    .then(a.cmp(b))
            })
            .unwrap_or(self.chosen)
    }

    /// The node running candidate `k`: the node's own options with the selectable keys
    /// taken from the candidate.
    pub fn candidate_node(
        &self,
        registry: &Registry,
        k: usize,
    ) -> Result<std::sync::Arc<dyn crate::node::Node>, SelectError> {
        let picked = &self.candidates[k.min(self.candidates.len().saturating_sub(1))];
        let options = merged_options(&self.own, &picked.options, &self.selectable);
        registry
            .create(&self.kind, &options)
            .map_err(|error| SelectError::BadRow {
                variant: picked.variants.join(", "),
                error,
            })
    }
}

/// The graph with every node covered by a budget replaced by its chosen variant.
#[derive(Debug, Clone)]
pub struct Selection {
    pub graph: Graph,
    pub choices: Vec<Choice>,
    pub diagnostics: Vec<Diagnostic>,
}

/// Applies `scene`'s budgets: every node whose kind has rows in a budgeted sweep takes the
/// cheapest candidate meeting all that sweep's budgets. Options the candidates of a kind do
/// not differ in (a texture channel) keep the node's own values.
pub fn select_variants(
    graph: &Graph,
    registry: &Registry,
    table: &VariantTable,
    scene: &Scene,
) -> Result<Selection, SelectError> {
    let mut by_sweep: BTreeMap<&str, Vec<&Budget>> = BTreeMap::new();
    for b in &scene.budgets {
        by_sweep.entry(b.sweep.as_str()).or_default().push(b);
    }
    let mut out = graph.clone();
    let mut choices = Vec::new();
    let mut diagnostics = Vec::new();
    for (sweep, budgets) in by_sweep {
        let rows: Vec<&VariantRow> = table.rows.iter().filter(|r| r.sweep == sweep).collect();
        if rows.is_empty() {
            let known = table.sweeps();
            return Err(SelectError::UnknownSweep {
                sweep: sweep.to_string(),
                suggestion: crate::suggest::closest(sweep, known.iter().copied())
                    .map(str::to_string),
                known: known.join(", "),
            });
        }
        for b in &budgets {
            if !rows.iter().any(|r| r.errors.contains_key(&b.measure)) {
                let known: Vec<&str> = rows[0].errors.keys().map(String::as_str).collect();
                return Err(SelectError::UnknownMeasure {
                    sweep: sweep.to_string(),
                    measure: b.measure.clone(),
                    suggestion: crate::suggest::closest(&b.measure, known.iter().copied())
                        .map(str::to_string),
                    known: known.join(", "),
                });
            }
        }
        let mut used = false;
        for index in 0..out.nodes.len() {
            let kind = out.nodes[index].node.kind().to_string();
            let own = out.nodes[index].node.options();
            let wiring = &out.nodes[index].inputs;
            let of_kind: Vec<&VariantRow> = rows
                .iter()
                .copied()
                .filter(|r| r.kind == kind && same_data(&own, r))
                .filter(|r| wired(registry, &kind, &own, r, wiring))
                .collect();
            if of_kind.is_empty() {
                continue;
            }
            used = true;
            let node_at = NodeAt::of(&out.nodes[index]);
            let candidates = candidates(&of_kind, &budgets, scene.target);
            let choice = Choice {
                node: node_at.clone(),
                sweep: sweep.to_string(),
                budgets: budgets.iter().map(|b| (*b).clone()).collect(),
                chosen: candidates.iter().position(|c| c.meets).unwrap_or(0),
                candidates,
                target: scene.target,
                kind: kind.clone(),
                own: own.clone(),
                selectable: of_kind[0].selectable.clone(),
            };
            if !choice.candidates.iter().any(|c| c.meets) {
                return Err(SelectError::Unmet {
                    node: node_at,
                    explanation: choice.explain(),
                });
            }
            let picked = &choice.candidates[choice.chosen];
            let node = choice.candidate_node(registry, choice.chosen)?;
            // Inputs the picked variant does not declare (`pbr`'s DFG table under Karis'
            // fit) are let go: what fed them dies, as after a fold.
            let signature = node.signature();
            out.nodes[index]
                .inputs
                .retain(|port, _| signature.input(port).is_some());
            out.nodes[index].node = node;
            diagnostics.push(Diagnostic::new(
                Some(node_at),
                DiagnosticKind::Selection,
                format!(
                    "`{}` is the cheapest of {} measured variants meeting the budget ({} met)",
                    picked.variants.join(", "),
                    choice.candidates.len(),
                    choice.candidates.iter().filter(|c| c.meets).count()
                ),
            ));
            choices.push(choice);
        }
        if !used {
            diagnostics.push(Diagnostic::new(
                None,
                DiagnosticKind::Unused,
                format!("budget for sweep `{sweep}`: the material has no node it measures"),
            ));
        }
    }
    Ok(Selection {
        graph: out,
        choices,
        diagnostics,
    })
}

fn options_key(o: &Options) -> String {
    serde_json::to_string(o).unwrap_or_default()
}

/// Rows grouped by their shader (kind + options), cheapest first, each with its worst error
/// per budget (an unmeasured error never meets a budget).
fn candidates(rows: &[&VariantRow], budgets: &[&Budget], target: TargetClass) -> Vec<Candidate> {
    let mut groups: BTreeMap<String, Candidate> = BTreeMap::new();
    for r in rows {
        let errors: Vec<Option<f64>> = budgets
            .iter()
            .map(|b| r.errors.get(&b.measure).copied().flatten())
            .collect();
        let c = groups
            .entry(options_key(&r.options))
            .or_insert_with(|| Candidate {
                variants: Vec::new(),
                options: r.options.clone(),
                errors: errors.clone(),
                cost: r.cost,
                meets: false,
            });
        c.variants.push(r.variant.clone());
        for (worst, e) in c.errors.iter_mut().zip(errors) {
            *worst = match (*worst, e) {
                (Some(a), Some(b)) => Some(a.max(b)),
                _ => None,
            };
        }
    }
    let mut list: Vec<Candidate> = groups
        .into_values()
        .map(|mut c| {
            c.meets = c
                .errors
                .iter()
                .zip(budgets)
                .all(|(e, b)| e.is_some_and(|e| e <= b.max));
            c
        })
        .collect();
    list.sort_by(|a, b| {
        a.cost
            .cmp_on(&b.cost, target)
            .then_with(|| a.variants.cmp(&b.variants))
    });
    list
}

/// The row measures a shader for the node's data: every option it may not change is equal.
fn same_data(own: &Options, row: &VariantRow) -> bool {
    let fixed = |k: &&String| !row.selectable.contains(k);
    own.0
        .keys()
        .chain(row.options.0.keys())
        .filter(fixed)
        .all(|k| own.0.get(k) == row.options.0.get(k))
}

/// Whether the variant of `row` can run on the node's wiring: every input it requires (a
/// texture: `pbr`'s DFG table) is connected. A row the registry cannot build is left to
/// [`Choice::candidate_node`] to report.
fn wired(
    registry: &Registry,
    kind: &str,
    own: &Options,
    row: &VariantRow,
    inputs: &BTreeMap<String, crate::graph::Source>,
) -> bool {
    let options = merged_options(own, &row.options, &row.selectable);
    registry.create(kind, &options).map_or(true, |node| {
        node.signature().inputs.iter().all(|i| {
            !matches!(i.default, crate::signature::InputDefault::Required)
                || inputs.contains_key(i.name)
        })
    })
}

/// The node's options with the selectable keys taken from `picked`.
fn merged_options(own: &Options, picked: &Options, selectable: &[String]) -> Options {
    let mut out = own.clone();
    for key in selectable {
        match picked.0.get(key) {
            Some(v) => {
                out.0.insert(key.clone(), v.clone());
            }
            None => {
                out.0.remove(key);
            }
        }
    }
    out
}
