//! Where expression nodes live: one arena per thread, in the style of naga's IR arenas. An
//! [`Expr`] is a small handle into it (an index, its type and marks), so building a node is a
//! push rather than an allocation, and a module's nodes are dropped together when its emission
//! ends. Emission builds a few hundred to a few hundred thousand nodes and keeps every one until
//! the module is written. Before the arena each node was an `Rc` of its own, and moving to it
//! cut emit's instructions by 6-19% per example material (callgrind, system allocator).
//!
//! A [`Scope`] (opened by emission) gives the nodes built inside it back when it closes. A
//! handle that outlives its scope is caught: every node records the arena's epoch when it was
//! built, the epoch moves on at each close, and reading a handle whose epoch is not its node's
//! panics with a message, rather than reading another module's node. The epoch is 16 bits, so
//! a handle kept across exactly 65,536 emissions would go unnoticed.

use super::{Expr, Kind};
use std::cell::RefCell;

/// A node as the arena stores it: what its handle does not carry.
#[derive(Debug)]
pub(crate) struct Node {
    pub kind: Kind,
    epoch: u16,
}

impl Node {
    /// A misuse ([`Kind::Invalid`]), one of the marks an [`Expr`] carries for its tree.
    pub(crate) const INVALID: u8 = 1;
    /// A read of a cost counter ([`crate::builder::cost`]).
    pub(crate) const READS_COUNTER: u8 = 2;
    /// A call of a module-scope [`crate::builder::snippet::Helper`].
    pub(crate) const CALLS_HELPER: u8 = 4;
}

/// The arguments of a call, a helper call, a constructor or a snippet: a run of handles in the
/// arena's argument list.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Args {
    start: u32,
    len: u32,
}

impl Args {
    pub fn len(self) -> usize {
        self.len as usize
    }
}

pub(crate) struct Arena {
    /// Nodes in chunks of [`CHUNK`]: a growing arena never copies its nodes, nor holds an old
    /// and a new buffer at once (for a 100,000-node graph, tens of megabytes).
    chunks: Vec<Vec<Node>>,
    /// How many nodes the chunks hold.
    len: usize,
    args: Vec<Expr>,
    epoch: u16,
    open_scopes: u32,
}

thread_local! {
    static ARENA: RefCell<Arena> = const {
        RefCell::new(Arena {
            chunks: Vec::new(),
            len: 0,
            args: Vec::new(),
            epoch: 0,
            open_scopes: 0,
        })
    };
}

/// Nodes per chunk.
const CHUNK: usize = 4096;

/// Chunks beyond this many are given back to the allocator when the last scope closes: a
/// process that once emitted a 100,000-node graph does not keep its nodes' memory.
const KEPT_CHUNKS: usize = 4;

impl Arena {
    /// The node behind `e`.
    pub fn node(&self, e: &Expr) -> &Node {
        let i = e.index as usize;
        match self.chunks.get(i / CHUNK).and_then(|c| c.get(i % CHUNK)) {
            Some(node) if node.epoch == e.epoch => node,
            _ => stale(),
        }
    }
    pub fn kind(&self, e: &Expr) -> &Kind {
        &self.node(e).kind
    }
    pub fn args(&self, args: Args) -> &[Expr] {
        &self.args[args.start as usize..][..args.len as usize]
    }
}

#[cold]
fn stale() -> ! {
    panic!(
        "a shader expression was used after the emission that built it ended \
         (an `Expr` belongs to the module being emitted)"
    )
}

/// Runs `f` with the arena borrowed for reading. `f` must not build expressions.
pub(crate) fn read<R>(f: impl FnOnce(&Arena) -> R) -> R {
    ARENA.with(|a| f(&a.borrow()))
}

/// Stores `kind`; the caller makes the handle from the returned index and epoch.
pub(crate) fn push(kind: Kind) -> (u32, u16) {
    ARENA.with(|a| {
        let mut a = a.borrow_mut();
        let index = u32::try_from(a.len).expect("fewer than 2^32 expression nodes");
        let epoch = a.epoch;
        let chunk = a.len / CHUNK;
        if chunk == a.chunks.len() {
            a.chunks.push(Vec::with_capacity(CHUNK));
        }
        a.chunks[chunk].push(Node { kind, epoch });
        a.len += 1;
        (index, epoch)
    })
}

/// Stores a run of arguments.
pub(crate) fn push_args(args: impl IntoIterator<Item = Expr>) -> Args {
    ARENA.with(|a| {
        let mut a = a.borrow_mut();
        let start = a.args.len();
        a.args.extend(args);
        let len = a.args.len() - start;
        Args {
            start: u32::try_from(start).expect("fewer than 2^32 arguments"),
            len: len as u32,
        }
    })
}

/// While alive, the nodes built are the scope's; closing it drops them.
pub(crate) struct Scope {
    nodes: usize,
    args: usize,
}

impl Scope {
    pub fn open() -> Scope {
        ARENA.with(|a| {
            let mut a = a.borrow_mut();
            a.open_scopes += 1;
            Scope {
                nodes: a.len,
                args: a.args.len(),
            }
        })
    }
}

impl Drop for Scope {
    fn drop(&mut self) {
        ARENA.with(|a| {
            // Unwinding out of a read: the arena is left as it is rather than a second panic.
            let Ok(mut a) = a.try_borrow_mut() else {
                return;
            };
            a.open_scopes -= 1;
            a.epoch = a.epoch.wrapping_add(1);
            // Dropping a node touches no other node (names and snippets are `Rc`s).
            let (full, rest) = (self.nodes / CHUNK, self.nodes % CHUNK);
            // Empty chunks stay allocated, for the next emission to fill.
            for (k, chunk) in a.chunks.iter_mut().enumerate().skip(full) {
                chunk.truncate(if k == full { rest } else { 0 });
            }
            a.len = self.nodes;
            a.args.truncate(self.args);
            if a.open_scopes == 0 && a.chunks.len() > KEPT_CHUNKS {
                a.chunks.truncate(KEPT_CHUNKS);
                a.args.shrink_to(KEPT_CHUNKS * CHUNK);
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A handle is 16 bytes (index, type, epoch, marks); a node in the arena 56: the largest
    /// variants (a 3x3 constant, a record field) fit in 40 bytes beside the tag.
    #[test]
    fn an_expression_stays_small() {
        assert!(
            std::mem::size_of::<Expr>() <= 16,
            "{}",
            std::mem::size_of::<Expr>()
        );
        assert!(
            std::mem::size_of::<Kind>() <= 48,
            "{}",
            std::mem::size_of::<Kind>()
        );
        assert!(
            std::mem::size_of::<Node>() <= 56,
            "{}",
            std::mem::size_of::<Node>()
        );
    }

    /// A handle kept past the emission that built it is caught, not read as another node.
    #[test]
    fn a_handle_that_outlives_its_scope_panics() {
        let kept = {
            let _scope = Scope::open();
            Expr::f32(2.0)
        };
        let _scope = Scope::open();
        let _other = Expr::f32(3.0);
        let read = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| kept.literal()));
        assert!(read.is_err());
        // One built before the scope opened stays readable inside and after it.
        let outer = Expr::f32(4.0);
        {
            let _inner = Scope::open();
            assert_eq!(outer.literal(), Some(4.0));
        }
        assert_eq!(outer.literal(), Some(4.0));
    }

    /// Handles stay valid across chunk boundaries, and a closed scope's chunks are reused.
    #[test]
    fn nodes_past_a_chunk_read_back() {
        for round in 0..2 {
            let _scope = Scope::open();
            let many: Vec<Expr> = (0..3 * CHUNK + 7).map(|k| Expr::f32(k as f32)).collect();
            for (k, e) in many.iter().enumerate() {
                assert_eq!(e.literal(), Some(k as f32), "round {round}, node {k}");
            }
        }
    }
}
