//! Every identifier of an emitted module comes from here: node code asks for a hint and gets a
//! name no other part of the module has (a WGSL keyword, a builtin function, a binding, an entry
//! point, another node's local), built from the safe alphabet of [`crate::ident`]. Collisions
//! are impossible by construction, not by convention.

use crate::ident::sanitize;
use rustc_hash::FxHashSet;
#[cfg(test)]
use std::collections::HashSet;
use std::rc::Rc;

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
///
/// A name is built once, in a reused buffer, and stored once: the value table and the set of
/// taken names share it (`Rc<str>`), so binding a value costs one allocation.
#[derive(Debug, Default)]
pub(crate) struct Names {
    values: Vec<Rc<str>>,
    /// Names handed out. [`RESERVED`] is checked beside it rather than copied in, so that the
    /// table holds only what this module took.
    taken: FxHashSet<Rc<str>>,
    /// Names taken inside the open [`Names::scoped`] calls, freed as each one closes.
    scope_log: Vec<Rc<str>>,
    open_scopes: usize,
    buffer: String,
}

/// [`RESERVED`] and [`BUILTIN_FUNCTIONS`]: the words no handed-out name may be, as one set
/// built once per process.
static UNAVAILABLE: std::sync::LazyLock<FxHashSet<&'static str>> =
    std::sync::LazyLock::new(|| RESERVED.iter().chain(BUILTIN_FUNCTIONS).copied().collect());

impl Names {
    pub fn new() -> Self {
        Names::default()
    }

    /// A table with room for about `n` names.
    pub fn with_capacity(n: usize) -> Self {
        Names {
            values: Vec::with_capacity(n),
            taken: FxHashSet::with_capacity_and_hasher(n, Default::default()),
            ..Names::default()
        }
    }

    /// A fresh identifier `prefix_hint` (or `hint` without a prefix), suffixed `_2`, `_3` .. when
    /// taken.
    pub fn fresh(&mut self, prefix: &str, hint: &str) -> String {
        self.take(prefix, hint).to_string()
    }

    fn is_free(&self, name: &str) -> bool {
        !self.taken.contains(name) && !UNAVAILABLE.contains(name)
    }

    /// [`Names::fresh`], stored: the returned name is the one in the taken set.
    fn take(&mut self, prefix: &str, hint: &str) -> Rc<str> {
        let mut name = std::mem::take(&mut self.buffer);
        name.clear();
        if !prefix.is_empty() {
            // Every node output is named here (`n<k>_<port>`): no formatting machinery.
            name.push_str(prefix);
            name.push('_');
        }
        name.push_str(&sanitize(hint));
        if !self.is_free(&name) {
            // Builtin functions (`dot`, `select`...) never match: every node name has a prefix,
            // and core's own unprefixed names are checked against the few it uses.
            let base = name.len();
            let mut k = 2usize;
            loop {
                name.truncate(base);
                name.push('_');
                push_decimal(&mut name, k);
                if self.is_free(&name) {
                    break;
                }
                k += 1;
            }
        }
        let taken: Rc<str> = Rc::from(name.as_str());
        self.buffer = name;
        self.taken.insert(taken.clone());
        if self.open_scopes > 0 {
            self.scope_log.push(taken.clone());
        }
        taken
    }

    /// A statement-bound value named [`Names::fresh`].
    pub fn value(&mut self, prefix: &str, hint: &str) -> ValueId {
        let name = self.take(prefix, hint);
        self.values.push(name);
        ValueId(self.values.len() as u32 - 1)
    }

    /// Runs `f` in a scope of its own: names it takes are free again afterwards (the two entry
    /// points are separate function scopes; module-scope names are taken before). The names
    /// taken inside are logged and removed, rather than the table saved and restored: a scope
    /// costs what it takes, not the size of the table.
    pub fn scoped<R>(&mut self, f: impl FnOnce(&mut Names) -> R) -> R {
        let mark = self.scope_log.len();
        self.open_scopes += 1;
        let r = f(self);
        self.open_scopes -= 1;
        for name in self.scope_log.drain(mark..) {
            self.taken.remove(&name);
        }
        r
    }

    pub fn get(&self, id: ValueId) -> &str {
        &self.values[id.0 as usize]
    }

    /// [`Names::get`], shared rather than copied.
    pub fn get_shared(&self, id: ValueId) -> Rc<str> {
        self.values[id.0 as usize].clone()
    }

    /// Gives value `id` a module-wide name of its own (a value carried between the parts of a
    /// split body becomes a module-scope variable: its stage-local name could be taken by the
    /// other stage).
    pub fn rename_module_wide(&mut self, id: ValueId) {
        let old = self.values[id.0 as usize].clone();
        let name = self.take("carried", &old);
        self.values[id.0 as usize] = name;
    }

    pub fn value_count(&self) -> usize {
        self.values.len()
    }
}

/// Appends `k` in decimal, without the formatting machinery.
pub(crate) fn push_decimal(out: &mut String, mut k: usize) {
    let mut digits = [0u8; 20];
    let mut n = 0;
    loop {
        digits[n] = b'0' + (k % 10) as u8;
        n += 1;
        k /= 10;
        if k == 0 {
            break;
        }
    }
    for d in digits[..n].iter().rev() {
        out.push(char::from(*d));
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

    #[test]
    fn suffixes_count_up_past_nine() {
        let mut n = Names::new();
        let got: Vec<String> = (0..12).map(|_| n.fresh("n3", "uv")).collect();
        let mut want = vec!["n3_uv".to_string()];
        want.extend((2..=12).map(|k| format!("n3_uv_{k}")));
        assert_eq!(got, want);
    }

    #[test]
    fn a_scope_frees_what_it_took_and_only_that() {
        let mut n = Names::new();
        let module = n.fresh("", "shared");
        let (inner, nested) = n.scoped(|n| {
            let inner = n.fresh("", "local");
            let nested = n.scoped(|n| n.fresh("", "deeper"));
            // The nested scope's name is free again inside the outer scope.
            assert_eq!(n.fresh("", "deeper"), nested);
            (inner, nested)
        });
        // Taken before the scope: still taken. Taken inside: free again.
        assert_eq!(n.fresh("", "shared"), format!("{module}_2"));
        assert_eq!(n.fresh("", "local"), inner);
        assert_eq!(n.fresh("", "deeper"), nested);
        // A value bound in a scope keeps its name after the scope closes.
        let id = n.scoped(|n| n.value("n1", "out"));
        assert_eq!(n.get(id), "n1_out");
    }
}
