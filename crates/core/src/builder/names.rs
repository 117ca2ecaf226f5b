//! Every identifier of an emitted module comes from here: node code asks for a hint and gets a
//! name no other part of the module has (a WGSL keyword, a builtin function, a binding, an entry
//! point, another node's local), built from the safe alphabet of [`crate::ident`]. Collisions
//! are impossible by construction, not by convention.

use crate::ident::sanitize;
use crate::types::push_decimal;
use hashbrown::HashTable;
use rustc_hash::{FxHashSet, FxHasher};
#[cfg(test)]
use std::collections::HashSet;
use std::hash::Hasher;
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
/// Names are written back to back into one string and found again through a hash table of
/// their indices, so handing out a name allocates nothing of its own (a module takes a few
/// names per node; before, each was a shared string of its own).
#[derive(Default)]
pub(crate) struct Names {
    /// Every name handed out, back to back.
    text: String,
    /// Where each name is in `text`, and its hash.
    spans: Vec<NameSpan>,
    /// The name of each value (an index into `spans`).
    values: Vec<u32>,
    /// The names taken now (indices into `spans`). [`RESERVED`] is checked beside it rather
    /// than copied in, so that the table holds only what this module took.
    taken: HashTable<u32>,
    /// Names taken inside the open [`Names::scoped`] calls, freed as each one closes.
    scope_log: Vec<u32>,
    open_scopes: usize,
}

#[derive(Clone, Copy)]
struct NameSpan {
    start: u32,
    end: u32,
    hash: u64,
}

impl std::fmt::Debug for Names {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Names")
            .field("values", &self.values.len())
            .field("taken", &self.taken.len())
            .finish()
    }
}

/// [`RESERVED`] and [`BUILTIN_FUNCTIONS`]: the words no handed-out name may be, as one set
/// built once per process.
static UNAVAILABLE: std::sync::LazyLock<FxHashSet<&'static str>> =
    std::sync::LazyLock::new(|| RESERVED.iter().chain(BUILTIN_FUNCTIONS).copied().collect());

fn hash_name(name: &str) -> u64 {
    let mut h = FxHasher::default();
    h.write(name.as_bytes());
    h.finish()
}

impl Names {
    pub fn new() -> Self {
        Names::default()
    }

    /// A table with room for about `n` names.
    pub fn with_capacity(n: usize) -> Self {
        Names {
            text: String::with_capacity(n * 12),
            spans: Vec::with_capacity(n),
            values: Vec::with_capacity(n),
            taken: HashTable::with_capacity(n),
            ..Names::default()
        }
    }

    fn name(&self, k: u32) -> &str {
        let span = self.spans[k as usize];
        &self.text[span.start as usize..span.end as usize]
    }

    /// A fresh identifier `prefix_hint` (or `hint` without a prefix), suffixed `_2`, `_3` .. when
    /// taken.
    pub fn fresh(&mut self, prefix: &str, hint: &str) -> String {
        let k = self.take(prefix, hint);
        self.name(k).to_string()
    }

    /// Whether the name at `text[start..]` may be handed out, and its hash.
    fn is_free(&self, start: usize) -> (bool, u64) {
        let name = &self.text[start..];
        let hash = hash_name(name);
        let taken = self.taken.find(hash, |&k| self.name(k) == name).is_some();
        (!taken && !UNAVAILABLE.contains(name), hash)
    }

    /// [`Names::fresh`], stored: the index of the name in the table.
    fn take(&mut self, prefix: &str, hint: &str) -> u32 {
        let start = self.text.len();
        if !prefix.is_empty() {
            // Every node output is named here (`n<k>_<port>`): no formatting machinery.
            self.text.push_str(prefix);
            self.text.push('_');
        }
        self.text.push_str(&sanitize(hint));
        let (mut free, mut hash) = self.is_free(start);
        if !free {
            // Builtin functions (`dot`, `select`...) never match: every node name has a prefix,
            // and core's own unprefixed names are checked against the few it uses.
            let base = self.text.len();
            let mut k = 2usize;
            while !free {
                self.text.truncate(base);
                self.text.push('_');
                push_decimal(&mut self.text, k);
                (free, hash) = self.is_free(start);
                k += 1;
            }
        }
        let index = u32::try_from(self.spans.len()).expect("fewer than 2^32 names");
        self.spans.push(NameSpan {
            start: start as u32,
            end: u32::try_from(self.text.len()).expect("names shorter than 4 GiB"),
            hash,
        });
        let spans = &self.spans;
        self.taken
            .insert_unique(hash, index, |&k| spans[k as usize].hash);
        if self.open_scopes > 0 {
            self.scope_log.push(index);
        }
        index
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
        for k in self.scope_log.drain(mark..) {
            let hash = self.spans[k as usize].hash;
            if let Ok(entry) = self.taken.find_entry(hash, |&t| t == k) {
                entry.remove();
            }
        }
        r
    }

    pub fn get(&self, id: ValueId) -> &str {
        self.name(self.values[id.0 as usize])
    }

    /// [`Names::get`] as a string of its own, to be shared.
    pub fn get_shared(&self, id: ValueId) -> Rc<str> {
        Rc::from(self.get(id))
    }

    /// Gives value `id` a module-wide name of its own (a value carried between the parts of a
    /// split body becomes a module-scope variable: its stage-local name could be taken by the
    /// other stage).
    pub fn rename_module_wide(&mut self, id: ValueId) {
        let old = self.get(id).to_string();
        let name = self.take("carried", &old);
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
