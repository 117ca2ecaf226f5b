//! What a module's entry points reach, from naga's IR: the functions they call (the GLSL ES
//! writer writes only what its entry point reaches).

use naga::{Block, Function, Handle, Module, Statement};
use std::collections::HashSet;

/// The functions `roots` call, directly or not.
pub(crate) fn reachable_functions<'m>(
    module: &'m Module,
    roots: impl IntoIterator<Item = &'m Function>,
) -> HashSet<Handle<Function>> {
    fn calls(block: &Block, out: &mut Vec<Handle<Function>>) {
        for s in block.iter() {
            match s {
                Statement::Call { function, .. } => out.push(*function),
                Statement::Block(b) => calls(b, out),
                Statement::If { accept, reject, .. } => {
                    calls(accept, out);
                    calls(reject, out);
                }
                Statement::Loop {
                    body, continuing, ..
                } => {
                    calls(body, out);
                    calls(continuing, out);
                }
                Statement::Switch { cases, .. } => {
                    cases.iter().for_each(|c| calls(&c.body, out));
                }
                _ => {}
            }
        }
    }
    let mut seen = HashSet::new();
    let mut todo = Vec::new();
    for root in roots {
        calls(&root.body, &mut todo);
    }
    while let Some(f) = todo.pop() {
        if seen.insert(f) {
            calls(&module.functions[f].body, &mut todo);
        }
    }
    seen
}
