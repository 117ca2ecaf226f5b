//! Every identifier of an emitted module comes from here: node code asks for a hint and gets a
//! name no other part of the module has (a WGSL keyword, a builtin function, a binding, an entry
//! point, another node's local), built from the safe alphabet of [`crate::ident`]. Collisions
//! are impossible by construction, not by convention.

use crate::ident::sanitize;
use rustc_hash::FxHashSet;
use std::collections::HashSet;

/// Words WGSL reserves or that the module declares at module scope.
const RESERVED: &[&str] = &[
    // Keywords and a few reserved words node hints could plausibly produce.
    "alias",
    "break",
    "case",
    "const",
    "continue",
    "default",
    "discard",
    "else",
    "enable",
    "false",
    "fn",
    "for",
    "if",
    "let",
    "loop",
    "override",
    "return",
    "struct",
    "switch",
    "true",
    "var",
    "while",
    "array",
    "atomic",
    "bool",
    "f16",
    "f32",
    "i32",
    "mat3x3",
    "ptr",
    "sampler",
    "u32",
    "vec2",
    "vec3",
    "vec4",
    "texture_2d",
    "texture_cube",
    "self",
    "super",
    "type",
    "in",
    "out",
    // Module-scope names core writes (its capitalized struct names no sanitized hint can be).
    "frame",
    "material",
    "fragment",
    "vs_main",
    "fs_main",
];

/// A value bound by a statement (`let`, `var`, a node output, a builtin): identified by index,
/// named by core's [`Names`](super::names::Names) when written out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ValueId(pub(crate) u32);

/// The identifier table of one module.
#[derive(Debug, Default)]
pub(crate) struct Names {
    values: Vec<String>,
    /// Names handed out. [`RESERVED`] is checked beside it rather than copied in, so that the
    /// table (cloned for each function scope) holds only what this module took.
    taken: FxHashSet<String>,
}

/// [`RESERVED`] and [`BUILTIN_FUNCTIONS`]: the words no handed-out name may be, as one set
/// built once per process.
static UNAVAILABLE: std::sync::LazyLock<HashSet<&'static str>> =
    std::sync::LazyLock::new(|| RESERVED.iter().chain(BUILTIN_FUNCTIONS).copied().collect());

impl Names {
    pub fn new() -> Self {
        Names::default()
    }

    /// A fresh identifier `prefix_hint` (or `hint` without a prefix), suffixed `_2`, `_3` .. when
    /// taken.
    pub fn fresh(&mut self, prefix: &str, hint: &str) -> String {
        let hint = sanitize(hint);
        let base = if prefix.is_empty() {
            hint.into_owned()
        } else {
            // Every node output is named here (`n<k>_<port>`): no formatting machinery.
            let mut base = String::with_capacity(prefix.len() + 1 + hint.len());
            base.push_str(prefix);
            base.push('_');
            base.push_str(&hint);
            base
        };
        let free =
            |names: &Names, name: &str| !names.taken.contains(name) && !UNAVAILABLE.contains(name);
        if free(self, &base) {
            self.taken.insert(base.clone());
            return base;
        }
        let mut name = base.clone();
        let mut k = 2;
        // Builtin functions (`dot`, `select`...) never match: every node name has a prefix, and
        // core's own unprefixed names are checked against the few it uses.
        while !free(self, &name) {
            name = format!("{base}_{k}");
            k += 1;
        }
        self.taken.insert(name.clone());
        name
    }

    /// A statement-bound value named [`Names::fresh`].
    pub fn value(&mut self, prefix: &str, hint: &str) -> ValueId {
        let name = self.fresh(prefix, hint);
        self.values.push(name);
        ValueId(self.values.len() as u32 - 1)
    }

    /// Runs `f` in a scope of its own: names it takes are free again afterwards (the two entry
    /// points are separate function scopes; module-scope names are taken before).
    pub fn scoped<R>(&mut self, f: impl FnOnce(&mut Names) -> R) -> R {
        let saved = self.taken.clone();
        let r = f(self);
        self.taken = saved;
        r
    }

    pub fn get(&self, id: ValueId) -> &str {
        &self.values[id.0 as usize]
    }

    /// Gives value `id` a module-wide name of its own (a value carried between the parts of a
    /// split body becomes a module-scope variable: its stage-local name could be taken by the
    /// other stage).
    pub fn rename_module_wide(&mut self, id: ValueId) {
        let name = self.fresh("carried", &self.values[id.0 as usize].clone());
        self.values[id.0 as usize] = name;
    }

    pub fn value_count(&self) -> usize {
        self.values.len()
    }
}

/// WGSL builtin functions that node code may call (by [`super::expr::Expr`] methods or in a
/// [`super::Snippet`]).
pub(crate) const BUILTIN_FUNCTIONS: &[&str] = &[
    "abs",
    "acos",
    "asin",
    "atan",
    "atan2",
    "ceil",
    "clamp",
    "cos",
    "cross",
    "degrees",
    "dot",
    "dpdx",
    "dpdy",
    "exp",
    "exp2",
    "floor",
    "fract",
    "fwidth",
    "inverseSqrt",
    "length",
    "log",
    "log2",
    "max",
    "min",
    "mix",
    "normalize",
    "pow",
    "radians",
    "reflect",
    "refract",
    "round",
    "saturate",
    "select",
    "sign",
    "sin",
    "smoothstep",
    "sqrt",
    "step",
    "tan",
    "transpose",
    "trunc",
    "textureSample",
    "textureSampleLevel",
    "textureSampleGrad",
    "textureDimensions",
];

#[cfg(test)]
fn is_builtin_function(name: &str) -> bool {
    BUILTIN_FUNCTIONS.contains(&name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_never_collide_whatever_is_asked() {
        let mut n = Names::new();
        let mut seen = HashSet::new();
        // Hints that collide with each other, with reserved words, with builtin functions and
        // with the `_2` suffixes the table itself makes.
        for (prefix, hint) in [
            ("n1", "uv"),
            ("n1", "uv"),
            ("n1", "uv_2"),
            ("n1", "UV"),
            ("n1", "u v"),
            ("", "frame"),
            ("", "material"),
            ("", "dot"),
            ("", "select"),
            ("", "fn"),
            ("n", "1_x"),
            ("n1", "x"),
            ("", "n1_x"),
        ] {
            let name = n.fresh(prefix, hint);
            assert!(crate::ident::is_safe_suffix(&name), "{name}");
            assert!(!RESERVED.contains(&name.as_str()), "{name}");
            assert!(!is_builtin_function(&name), "{name}");
            assert!(seen.insert(name.clone()), "{name} handed out twice");
        }
    }
}
