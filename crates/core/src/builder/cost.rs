//! Per-pixel cost counters, for every material and every node without technique code: when a
//! body reads a counter ([`NodeBuilder::cost_counter`], what the `cost-count` node of
//! [`crate::heatmap`] does), the renderer of the statements writes, before each kept statement,
//! `CostSamples = CostSamples + Nu;` for the N texture lookups (`textureSample*` calls) its
//! expressions make, and at the top of each kept loop body `CostTrips = CostTrips + 1u;`. The
//! counters are module-scope `var<private>` (zero at the start of each invocation), so a value
//! read after the code that feeds the colour is that pixel's count.
//!
//! What counts: every lookup the written code executes (a lookup inside a loop once per trip,
//! both sides of a `select`), and every entry into a loop body (a march that exits at its
//! first test is one trip). Not counted: lookups inside a [`super::Helper`]'s text (no helper
//! samples today), and the vertex stage's lookups, which run in another invocation.

use super::expr::{Expr, Kind, visit};
use super::{NodeBuilder, Stmt};

crate::option_enum! {
    /// What a cost counter counts (module docs).
    pub enum CostCounter {
        /// Texture lookups (`textureSample`, `textureSampleLevel`, `textureSampleGrad`).
        Samples = "samples",
        /// Entries into a loop body (a parallax march's iterations, plus its final test).
        LoopTrips = "loop-trips",
    }
}

impl CostCounter {
    /// The module-scope variable: capitalized, which no name core hands out can be (they are
    /// sanitized to lower case), so it cannot collide.
    pub(crate) fn ident(self) -> &'static str {
        match self {
            CostCounter::Samples => "CostSamples",
            CostCounter::LoopTrips => "CostTrips",
        }
    }

    /// What the counter counts, for legends.
    pub fn describe(self) -> &'static str {
        match self {
            CostCounter::Samples => "texture lookups per pixel",
            CostCounter::LoopTrips => "loop trips per pixel",
        }
    }
}

/// The module-scope declarations of the counters.
pub(crate) fn declarations() -> String {
    CostCounter::ALL
        .iter()
        .map(|c| format!("var<private> {}: u32;\n", c.ident()))
        .collect()
}

/// Texture lookups `e` makes when evaluated.
pub(crate) fn samples_in(e: &Expr) -> u32 {
    let mut n = 0;
    visit(e, &mut |kind| {
        if let Kind::Call(name, _) = kind
            && name.starts_with("textureSample")
        {
            n += 1;
        }
    });
    n
}

/// The increment of [`CostCounter::Samples`] for `n` lookups.
pub(crate) fn samples_increment(n: u32) -> String {
    let v = CostCounter::Samples.ident();
    format!("{v} = {v} + {n}u;")
}

/// The increment of [`CostCounter::LoopTrips`] at the top of a loop body.
pub(crate) fn trip_increment() -> String {
    let v = CostCounter::LoopTrips.ident();
    format!("{v} = {v} + 1u;")
}

/// Whether some statement of `stmts` reads a counter: then the module counts.
pub(crate) fn reads_in(stmts: &[Stmt]) -> bool {
    let reads = |e: &Expr| e.holds(super::expr::Node::READS_COUNTER);
    stmts.iter().any(|s| match s {
        Stmt::Let { value, .. }
        | Stmt::Var { init: value, .. }
        | Stmt::Assign { value, .. }
        | Stmt::Effect { value, .. }
        | Stmt::BreakIf(value) => reads(value),
        Stmt::Loop(body) => reads_in(body),
        Stmt::For { count, body, .. } => reads(count) || reads_in(body),
        Stmt::If {
            cond,
            then,
            otherwise,
        } => reads(cond) || reads_in(then) || reads_in(otherwise),
        Stmt::Comment(_) => false,
    })
}

impl NodeBuilder<'_> {
    /// The pixel's count so far (`u32`): read it after the code it should count, which a
    /// node does by taking that code's value as an input. Reading one turns counting on for
    /// the whole module (module docs).
    pub fn cost_counter(&mut self, counter: CostCounter) -> Expr {
        Expr::counter(counter.ident())
    }

    /// Keeps `value` (and everything it reads) live without using it: `_ = value;`. What a
    /// heatmap needs of the material's colour, whose code it counts but does not show.
    pub fn keep(&mut self, value: Expr) {
        self.effect("_ = ", value);
    }
}
