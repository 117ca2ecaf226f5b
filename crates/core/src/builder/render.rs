//! From statements to text: which values are live (read by a live statement, transitively,
//! from the stage's stores), and the WGSL of the live ones, indented by nesting. Dead code is
//! dropped here, from the structure the builder made.

use super::Stmt;
use super::expr::{Expr, Kind, ValueId, Writer, visit};
use super::names::Names;
use super::snippet::Helper;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::ops::Range;

/// The statements of one stage body, block by block, each with the node that wrote it.
#[derive(Debug, Default)]
pub(crate) struct Body {
    pub blocks: Vec<(Option<usize>, Vec<Stmt>)>,
}

/// Which values are live, by [`ValueId`]. Backward dataflow: statements are visited last to
/// first, so a chain of values resolves in one pass (linear in the body); only loops, whose
/// later statements feed earlier ones, take further passes.
pub(crate) fn liveness(body: &Body, value_count: usize) -> Vec<bool> {
    let mut live = vec![false; value_count];
    // Without a loop, one backward pass is the fixed point: nothing is read before it is bound.
    let loops = body.blocks.iter().any(|(_, stmts)| has_loop(stmts));
    loop {
        let mut changed = false;
        for (_, stmts) in body.blocks.iter().rev() {
            mark_block(stmts, &mut live, &mut changed);
        }
        if !changed || !loops {
            return live;
        }
    }
}

fn has_loop(stmts: &[Stmt]) -> bool {
    stmts.iter().any(|s| match s {
        Stmt::Loop(_) | Stmt::For { .. } => true,
        Stmt::If {
            then, otherwise, ..
        } => has_loop(then) || has_loop(otherwise),
        _ => false,
    })
}

fn mark_expr(e: &Expr, live: &mut [bool], changed: &mut bool) {
    visit(e, &mut |kind| {
        if let Kind::Value(id) = *kind
            && !live[id.0 as usize]
        {
            live[id.0 as usize] = true;
            *changed = true;
        }
    });
}

fn set_live(id: ValueId, live: &mut [bool], changed: &mut bool) {
    if !live[id.0 as usize] {
        live[id.0 as usize] = true;
        *changed = true;
    }
}

/// Marks what the live statements of `stmts` read; whether any statement there is live.
fn mark_block(stmts: &[Stmt], live: &mut [bool], changed: &mut bool) -> bool {
    let mut any = false;
    for s in stmts.iter().rev() {
        any |= is_live(s, live, changed);
    }
    any
}

fn is_live(s: &Stmt, live: &mut [bool], changed: &mut bool) -> bool {
    match s {
        Stmt::Let { id, value } | Stmt::Var { id, init: value } | Stmt::Assign { id, value } => {
            let l = live[id.0 as usize];
            if l {
                mark_expr(value, live, changed);
            }
            l
        }
        Stmt::Loop(body) => {
            let l = mark_block(body, live, changed);
            if l {
                mark_breaks(body, live, changed);
            }
            l
        }
        Stmt::For {
            counter,
            count,
            body,
        } => {
            let l = mark_block(body, live, changed);
            if l {
                set_live(*counter, live, changed);
                mark_expr(count, live, changed);
                mark_breaks(body, live, changed);
            }
            l
        }
        Stmt::If {
            cond,
            then,
            otherwise,
        } => {
            let a = mark_block(then, live, changed);
            let b = mark_block(otherwise, live, changed);
            if a || b {
                mark_expr(cond, live, changed);
            }
            a || b
        }
        Stmt::BreakIf(_) | Stmt::Comment(_) => false,
        Stmt::Effect { value, .. } => {
            mark_expr(value, live, changed);
            true
        }
    }
}

/// A live loop's exits decide how often its live statements run: their conditions are live.
fn mark_breaks(stmts: &[Stmt], live: &mut [bool], changed: &mut bool) {
    for s in stmts {
        match s {
            Stmt::BreakIf(c) => mark_expr(c, live, changed),
            Stmt::If {
                then, otherwise, ..
            } => {
                mark_breaks(then, live, changed);
                mark_breaks(otherwise, live, changed);
            }
            _ => {}
        }
    }
}

/// Whether some statement of `body` reads a cost counter: then the module counts
/// ([`super::cost`]).
pub(crate) fn body_reads_counters(body: &Body) -> bool {
    body.blocks
        .iter()
        .any(|(_, stmts)| super::cost::reads_in(stmts))
}

/// Whether a statement is written out, given final liveness.
pub(crate) fn kept(s: &Stmt, live: &[bool]) -> bool {
    match s {
        Stmt::Let { id, .. } | Stmt::Var { id, .. } | Stmt::Assign { id, .. } => {
            live[id.0 as usize]
        }
        Stmt::Loop(b) | Stmt::For { body: b, .. } => b.iter().any(|s| kept(s, live)),
        Stmt::If {
            then, otherwise, ..
        } => then.iter().chain(otherwise).any(|s| kept(s, live)),
        // Inside a kept loop (the only place the builder allows them).
        Stmt::BreakIf(_) => true,
        Stmt::Comment(_) => false,
        Stmt::Effect { .. } => true,
    }
}

/// Writes a stage body; returns the byte ranges of each node's code (for the source map).
pub(crate) struct Render<'a> {
    pub names: &'a Names,
    pub live: &'a [bool],
    /// Helpers the written code calls, by name, with the first node calling each.
    pub helpers: BTreeMap<&'static str, (&'static Helper, Option<usize>)>,
    /// Two different helpers under one name: (name, first caller, second caller).
    pub conflict: Option<(&'static str, Option<usize>, Option<usize>)>,
    /// Write the cost counters' increments ([`super::cost`]).
    pub count_cost: bool,
}

impl<'a> Render<'a> {
    pub fn new(names: &'a Names, live: &'a [bool]) -> Self {
        Render {
            names,
            live,
            helpers: BTreeMap::new(),
            conflict: None,
            count_cost: false,
        }
    }

    pub fn body(
        &mut self,
        body: &Body,
        indent: usize,
        out: &mut String,
    ) -> Vec<(Range<usize>, usize)> {
        let mut ranges = Vec::new();
        for (owner, stmts) in &body.blocks {
            let start = out.len();
            self.block(stmts, indent, *owner, out);
            if let Some(k) = owner
                && out.len() > start
            {
                ranges.push((start..out.len(), *k));
            }
        }
        ranges
    }

    fn expr(&mut self, e: &Expr, owner: Option<usize>) -> String {
        let mut s = String::new();
        self.write_expr(e, owner, &mut s);
        s
    }

    /// Records the helpers `e` calls (the first caller of each; two helpers under one name are
    /// a conflict).
    fn note_helpers(&mut self, e: &Expr, owner: Option<usize>) {
        if !e.holds(super::expr::Node::CALLS_HELPER) {
            return;
        }
        visit(e, &mut |kind| {
            if let Kind::Helper(h, _) = kind {
                match self.helpers.get(h.name) {
                    Some((known, first)) if *known != *h && self.conflict.is_none() => {
                        self.conflict = Some((h.name, *first, owner));
                    }
                    Some(_) => {}
                    None => {
                        self.helpers.insert(h.name, (h, owner));
                    }
                }
            }
        });
    }

    /// Writes the line `prefix` (its parts in order) `e` `suffix` at `indent`, as [`Render::line`] would write
    /// their concatenation. Most statements are one line: they go straight into `out`, with
    /// no string of their own (emission writes one per node).
    fn expr_line(
        &mut self,
        out: &mut String,
        indent: usize,
        (prefix, e, suffix): (&[&str], &Expr, &str),
        owner: Option<usize>,
    ) {
        let line_start = out.len();
        for _ in 0..indent {
            out.push_str("    ");
        }
        let text_start = out.len();
        for p in prefix {
            out.push_str(p);
        }
        let expr_start = out.len();
        self.write_expr(e, owner, out);
        let multi_line = out[expr_start..].contains('\n');
        if multi_line || out[text_start..].starts_with(char::is_whitespace) {
            // Continuation lines are indented by `line`: redo this one through it.
            let text = out.split_off(text_start) + suffix;
            out.truncate(line_start);
            Self::line(out, indent, &text);
        } else {
            out.push_str(suffix);
            out.push('\n');
        }
    }

    /// Notes the helpers `e` calls and writes it to `out`.
    fn write_expr(&mut self, e: &Expr, owner: Option<usize>, out: &mut String) {
        self.note_helpers(e, owner);
        Writer { names: self.names }.write(e, out);
    }

    fn line(out: &mut String, indent: usize, text: &str) {
        // Continuation lines of a multi-line expression sit one level deeper.
        for (i, l) in text.lines().enumerate() {
            let depth = if i == 0 { indent } else { indent + 1 };
            for _ in 0..depth {
                out.push_str("    ");
            }
            out.push_str(l.trim_start());
            out.push('\n');
        }
    }

    fn block(&mut self, stmts: &[Stmt], indent: usize, owner: Option<usize>, out: &mut String) {
        for (i, s) in stmts.iter().enumerate() {
            if let Stmt::Comment(text) = s {
                if stmts.get(i + 1).is_some_and(|next| kept(next, self.live)) {
                    for l in text.lines() {
                        Self::line(out, indent, &format!("// {l}"));
                    }
                }
                continue;
            }
            if !kept(s, self.live) {
                continue;
            }
            if self.count_cost {
                let lookups = match s {
                    Stmt::Let { value, .. }
                    | Stmt::Var { init: value, .. }
                    | Stmt::Assign { value, .. }
                    | Stmt::Effect { value, .. }
                    | Stmt::BreakIf(value)
                    | Stmt::If { cond: value, .. }
                    | Stmt::For { count: value, .. } => super::cost::samples_in(value),
                    Stmt::Loop(_) | Stmt::Comment(_) => 0,
                };
                if lookups > 0 {
                    Self::line(out, indent, &super::cost::samples_increment(lookups));
                }
            }
            let trip = |r: &Self, out: &mut String| {
                if r.count_cost {
                    Self::line(out, indent + 1, &super::cost::trip_increment());
                }
            };
            match s {
                Stmt::Let { id, value } => {
                    let names = self.names;
                    self.expr_line(
                        out,
                        indent,
                        (&["let ", names.get(*id), " = "], value, ";"),
                        owner,
                    );
                }
                Stmt::Var { id, init } => {
                    let names = self.names;
                    self.expr_line(
                        out,
                        indent,
                        (&["var ", names.get(*id), " = "], init, ";"),
                        owner,
                    );
                }
                Stmt::Assign { id, value } => {
                    let names = self.names;
                    self.expr_line(out, indent, (&[names.get(*id), " = "], value, ";"), owner);
                }
                Stmt::Loop(body) => {
                    Self::line(out, indent, "loop {");
                    trip(self, out);
                    self.block(body, indent + 1, owner, out);
                    Self::line(out, indent, "}");
                }
                Stmt::For {
                    counter,
                    count,
                    body,
                } => {
                    let i = self.names.get(*counter);
                    let n = self.expr(count, owner);
                    Self::line(
                        out,
                        indent,
                        &format!("for (var {i} = 0; {i} < {n}; {i} = {i} + 1) {{"),
                    );
                    trip(self, out);
                    self.block(body, indent + 1, owner, out);
                    Self::line(out, indent, "}");
                }
                Stmt::BreakIf(c) => {
                    let c = self.expr(c, owner);
                    Self::line(out, indent, &format!("if ({c}) {{"));
                    Self::line(out, indent + 1, "break;");
                    Self::line(out, indent, "}");
                }
                Stmt::If {
                    cond,
                    then,
                    otherwise,
                } => {
                    let c = self.expr(cond, owner);
                    Self::line(out, indent, &format!("if ({c}) {{"));
                    self.block(then, indent + 1, owner, out);
                    if otherwise.iter().any(|s| kept(s, self.live)) {
                        Self::line(out, indent, "} else {");
                        self.block(otherwise, indent + 1, owner, out);
                    }
                    Self::line(out, indent, "}");
                }
                Stmt::Effect { prefix, value } => {
                    self.expr_line(out, indent, (&[prefix], value, ";"), owner);
                }
                Stmt::Comment(_) => {}
            }
        }
    }
}

/// Writes a body's module-scope helper functions, sorted by name.
pub(crate) fn write_helpers(
    helpers: &BTreeMap<&'static str, (&'static Helper, Option<usize>)>,
    out: &mut String,
    ranges: &mut Vec<(Range<usize>, usize)>,
) {
    for (h, owner) in helpers.values() {
        let start = out.len();
        let _ = write!(out, "{}", h.source);
        if !h.source.ends_with('\n') {
            out.push('\n');
        }
        if let Some(k) = owner {
            ranges.push((start..out.len(), *k));
        }
    }
}
