//! What a module's entry points reach, from naga's IR: the functions they call, and which
//! elements of a uniform's array member they index. The questions hosts ask instead of reading
//! the text a writer wrote (the GLSL ES writer writes only what its entry point reaches; the
//! three host fills only the light slots the stages read).

use naga::{AddressSpace, Block, Expression, Function, Handle, Module, Statement, TypeInner};
use std::collections::{BTreeSet, HashSet};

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

/// The elements of an array member of a uniform global that code indexes.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub(crate) struct ElementsRead {
    /// The constant indices.
    pub constant: BTreeSet<u32>,
    /// Whether some index is computed (any element may be read).
    pub computed: bool,
}

/// Which elements of member `member` (an array) of the uniform global named `global` the
/// entry points `entry_points` (by name) and the functions they reach index.
pub(crate) fn elements_read(
    module: &Module,
    entry_points: &[&str],
    global: &str,
    member: &str,
) -> ElementsRead {
    let mut read = ElementsRead::default();
    let Some((var, ty)) = module
        .global_variables
        .iter()
        .find(|(_, g)| g.space == AddressSpace::Uniform && g.name.as_deref() == Some(global))
        .map(|(h, g)| (h, g.ty))
    else {
        return read;
    };
    let TypeInner::Struct { ref members, .. } = module.types[ty].inner else {
        return read;
    };
    let Some(member) = members
        .iter()
        .position(|m| m.name.as_deref() == Some(member))
    else {
        return read;
    };
    let roots: Vec<&Function> = module
        .entry_points
        .iter()
        .filter(|ep| entry_points.contains(&ep.name.as_str()))
        .map(|ep| &ep.function)
        .collect();
    let reached = reachable_functions(module, roots.iter().copied());
    let functions = roots.into_iter().chain(
        module
            .functions
            .iter()
            .filter(|(h, _)| reached.contains(h))
            .map(|(_, f)| f),
    );
    for f in functions {
        // `global.member`, as an expression of this function.
        let is_array = |base: Handle<Expression>| match f.expressions[base] {
            Expression::AccessIndex { base, index } => {
                index as usize == member
                    && matches!(f.expressions[base], Expression::GlobalVariable(g) if g == var)
            }
            _ => false,
        };
        for (_, e) in f.expressions.iter() {
            match *e {
                Expression::AccessIndex { base, index } if is_array(base) => {
                    read.constant.insert(index);
                }
                Expression::Access { base, .. } if is_array(base) => read.computed = true,
                _ => {}
            }
        }
    }
    read
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::back::walk::validated;

    const LIGHTS: &str = "
struct Light { position: vec4<f32>, color: vec4<f32> }
struct Frame { view: mat4x4<f32>, lights: array<Light, 4> }
@group(0) @binding(0) var<uniform> frame: Frame;
fn second() -> vec4<f32> { return frame.lights[1].color; }
fn unused(i: i32) -> vec4<f32> { return frame.lights[i].color; }
@vertex fn vs_main() -> @builtin(position) vec4<f32> { return frame.lights[0].position; }
@fragment fn fs_main() -> @location(0) vec4<f32> { return second() + frame.lights[2].color; }
";

    /// Only what the named entry points reach counts; a computed index is said apart.
    #[test]
    fn elements_read_are_those_the_entry_points_reach() {
        let (module, _) = validated(LIGHTS);
        let read = elements_read(&module, &["vs_main", "fs_main"], "frame", "lights");
        assert_eq!(read.constant, [0, 1, 2].into());
        assert!(!read.computed);
        let read = elements_read(&module, &["vs_main"], "frame", "lights");
        assert_eq!(read.constant, [0].into());
        let dynamic = LIGHTS.replace("return second()", "return unused(3)");
        let (module, _) = validated(&dynamic);
        let read = elements_read(&module, &["fs_main"], "frame", "lights");
        assert!(read.computed, "{read:?}");
        assert_eq!(read.constant, [2].into());
        assert_eq!(
            elements_read(&module, &["fs_main"], "frame", "view"),
            ElementsRead::default(),
            "a member nothing indexes"
        );
    }
}
