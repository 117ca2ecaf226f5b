//! Mistakes in a fluent composition that rustc rejects, each with the message a person reads
//! (the `.stderr` next to each case in `compile_fail/` is that message, reviewed): a misspelt
//! input or output port, a vec2 into a vec3 input, a texture where a value belongs, an
//! implicit narrowing in arithmetic; and in a node's own code, a misspelt port of its typed
//! port view (`Self::OUTPUTS.colour`).
//!
//! trybuild compiles the cases as a separate project in `target/tests/trybuild/`; the
//! dependencies (this crate, core, naga; no wgpu) are built there once.

#[test]
fn fluent_mistakes_do_not_compile() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/compile_fail/*.rs");
}
