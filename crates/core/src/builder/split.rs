//! Long bodies cut into functions. naga's WGSL front end resolves the type of each expression
//! by walking its function's expression arena from the start (`Typifier::grow` skips through
//! an iterator), and its back ends keep per-function tables, so one function of n expressions
//! costs O(n²): a 40,000-node graph took 14 s to parse. A body of more than
//! [`SPLIT_ABOVE`] kept statements is therefore written as parts of about
//! [`PART_STATEMENTS`] statements each, called in order by the stage's function; each part is
//! then small and the whole module parses in time linear in the graph.
//!
//! Cuts fall between top-level statements only (a loop or an `if` stays whole), never between
//! a comment and the statement it introduces. A value bound in one part and read in a later
//! one is *carried*: it becomes a module-scope `var<private>` (per invocation, like a local),
//! and its `let` / `var` becomes an assignment. Every part takes the parameters of the
//! function it was cut from, so it reads the same stage inputs. Small bodies, every example
//! material among them, are not split and read exactly as before.

use super::Stmt;
use super::expr::{Expr, Kind, Ty, ValueId, visit};
use super::render::{Body, kept};

/// Bodies with more kept statements than this are split.
pub(crate) const SPLIT_ABOVE: usize = 1024;

/// About this many kept statements (nested ones counted) per part. naga's per-expression
/// walk still runs within each part (so a part's cost grows with its square) while every
/// part adds a function, a call and a carried value: on a 20,000-node `math` chain
/// (`shadeloom compile`, callgrind) parts of 16, 32, 64 and 128 statements cost 2.40, 2.32,
/// 2.35 and 2.47 G instructions in all.
pub(crate) const PART_STATEMENTS: usize = 32;

/// A body cut into parts: the parts in order and the values that cross from one to a later one
/// (with their types), to be declared at module scope.
#[derive(Debug)]
pub(crate) struct Parts {
    pub bodies: Vec<Body>,
    pub carried: Vec<(ValueId, Ty)>,
}

/// `body` cut into parts when it has more than [`SPLIT_ABOVE`] kept statements; `None` keeps
/// it whole. `live` is the body's liveness, which stays valid for every part (the parts are
/// rendered with it, not with their own).
pub(crate) fn split(body: &Body, live: &[bool]) -> Option<Parts> {
    // Kept top-level statements in order: (block, statement index, weight).
    let mut order: Vec<(usize, usize, usize)> = Vec::new();
    let mut total = 0;
    for (b, (_, stmts)) in body.blocks.iter().enumerate() {
        for (i, s) in stmts.iter().enumerate() {
            if kept(s, live) {
                let w = weight(s, live);
                total += w;
                order.push((b, i, w));
            }
        }
    }
    if total <= SPLIT_ABOVE {
        return None;
    }
    // The part of every kept top-level statement.
    let mut part_of: Vec<usize> = Vec::with_capacity(order.len());
    let (mut part, mut filled) = (0, 0);
    for &(_, _, w) in &order {
        if filled >= PART_STATEMENTS {
            part += 1;
            filled = 0;
        }
        part_of.push(part);
        filled += w;
    }
    let parts = part + 1;

    // Where each top-level binding is made, then which are read (or assigned) later.
    let mut bound_in: Vec<u32> = vec![u32::MAX; live.len()];
    for (&(b, i, _), &p) in order.iter().zip(&part_of) {
        if let Stmt::Let { id, .. } | Stmt::Var { id, .. } = &body.blocks[b].1[i] {
            bound_in[id.0 as usize] = p as u32;
        }
    }
    let mut carried_flag = vec![false; live.len()];
    for (&(b, i, _), &p) in order.iter().zip(&part_of) {
        uses(&body.blocks[b].1[i], &mut |id| {
            let at = bound_in[id.0 as usize];
            if at != u32::MAX && (at as usize) < p {
                carried_flag[id.0 as usize] = true;
            }
        });
    }

    let mut bodies: Vec<Body> = (0..parts).map(|_| Body::default()).collect();
    let mut carried = Vec::new();
    let mut previous: Option<(usize, usize)> = None;
    for (&(b, i, _), &p) in order.iter().zip(&part_of) {
        let (owner, stmts) = &body.blocks[b];
        let target = &mut bodies[p];
        if previous != Some((b, p)) {
            target.blocks.push((*owner, Vec::new()));
            previous = Some((b, p));
        }
        let block = &mut target.blocks.last_mut().expect("pushed above").1;
        // A comment introduces the statement after it: it travels with it.
        if i > 0
            && let Stmt::Comment(_) = &stmts[i - 1]
        {
            block.push(stmts[i - 1].clone());
        }
        let s = &stmts[i];
        match s {
            Stmt::Let { id, value } | Stmt::Var { id, init: value }
                if carried_flag[id.0 as usize] =>
            {
                carried.push((*id, value.ty()));
                block.push(Stmt::Assign {
                    id: *id,
                    value: value.clone(),
                });
            }
            _ => block.push(s.clone()),
        }
    }
    Some(Parts { bodies, carried })
}

/// A kept statement and the kept statements nested in it.
fn weight(s: &Stmt, live: &[bool]) -> usize {
    let nested = |b: &[Stmt]| -> usize {
        b.iter()
            .filter(|s| kept(s, live))
            .map(|s| weight(s, live))
            .sum()
    };
    1 + match s {
        Stmt::Loop(b) | Stmt::For { body: b, .. } => nested(b),
        Stmt::If {
            then, otherwise, ..
        } => nested(then) + nested(otherwise),
        _ => 0,
    }
}

/// Every value `s` reads or assigns, nested statements included.
fn uses(s: &Stmt, f: &mut dyn FnMut(ValueId)) {
    let expr = |e: &Expr, f: &mut dyn FnMut(ValueId)| {
        visit(e, &mut |kind| {
            if let Kind::Value(id) = *kind {
                f(id);
            }
        })
    };
    match s {
        Stmt::Let { value, .. } | Stmt::Var { init: value, .. } => expr(value, f),
        Stmt::Assign { id, value } => {
            f(*id);
            expr(value, f);
        }
        Stmt::Loop(b) => b.iter().for_each(|s| uses(s, f)),
        Stmt::For { count, body, .. } => {
            expr(count, f);
            body.iter().for_each(|s| uses(s, f));
        }
        Stmt::If {
            cond,
            then,
            otherwise,
        } => {
            expr(cond, f);
            then.iter().chain(otherwise).for_each(|s| uses(s, f));
        }
        Stmt::BreakIf(c) => expr(c, f),
        Stmt::Effect { value, .. } => expr(value, f),
        Stmt::Comment(_) => {}
    }
}
