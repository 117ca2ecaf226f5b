//! Error snapshots: every `tests/in/errors/<name>.ron` is a material with one mistake, and
//! `tests/out/errors/<name>.txt` holds what loading and compiling it reports: the error as its
//! `Display` prints it, after the `file:line:col` it points at when the error has one (the
//! loader's own location, or for compile errors the node's, as `shadeloom compile` shows
//! them), then that line of the file with a caret under the column, then the error's variant.
//! The variant line makes a re-bless that changes which check reports a mistake show up in the
//! diff, not only a changed wording. Bless with `SHADELOOM_BLESS=1` (see `snapshot_tree`).

use super::scene_for;
use super::snapshot_tree::{self, Tree};
use shadeloom_core::material::{MaterialError, MaterialErrorKind, load_str};
use shadeloom_core::{CompileError, Location, compile};
use std::fmt::Write as _;
use std::path::Path;

const DIR: &str = "errors";

/// Inputs whose mistake the loader does not see yet. `MaterialFile` and `NodeDecl` do not deny
/// unknown fields, so serde drops a misspelt `input:` and the node loses its connections
/// silently. Each entry must still load and compile (the test fails once it does not: then drop
/// the entry and bless its snapshot); it gets no `.txt` meanwhile.
const NOT_REPORTED_YET: &[&str] = &[];

/// The first identifier of a `Debug` rendering: the enum variant's name.
fn variant(debug: String) -> String {
    debug
        .split(|c: char| !c.is_alphanumeric() && c != '_')
        .next()
        .unwrap_or_default()
        .to_string()
}

enum Failure {
    Load(MaterialError),
    Compile(CompileError),
}

impl Failure {
    fn location(&self) -> Option<&Location> {
        match self {
            Failure::Load(e) => Some(&e.location),
            Failure::Compile(e) => e.location(),
        }
    }

    fn message(&self) -> String {
        match self {
            // MaterialError's Display starts with its location already.
            Failure::Load(e) => e.to_string(),
            Failure::Compile(e) => match self.location() {
                Some(l) => format!("{l}: {e}"),
                None => e.to_string(),
            },
        }
    }

    fn variant(&self) -> String {
        match self {
            Failure::Load(MaterialError {
                kind: MaterialErrorKind::Graph(g),
                ..
            }) => format!(
                "MaterialErrorKind::Graph(GraphError::{})",
                variant(format!("{g:?}"))
            ),
            Failure::Load(e) => format!("MaterialErrorKind::{}", variant(format!("{:?}", e.kind))),
            Failure::Compile(CompileError::Graph(g)) => {
                format!("GraphError::{}", variant(format!("{g:?}")))
            }
            Failure::Compile(e) => format!("CompileError::{}", variant(format!("{e:?}"))),
        }
    }
}

/// The error report as stored in the snapshot.
fn render(failure: &Failure, text: &str) -> String {
    let mut out = failure.message();
    out.push('\n');
    if let Some(l) = failure.location() {
        if let Some(line) = text.lines().nth(l.line.wrapping_sub(1)) {
            let gutter = l.line.to_string().len();
            writeln!(out, "{} | {line}", l.line).unwrap();
            let caret = " ".repeat(l.column.saturating_sub(1));
            writeln!(out, "{:gutter$} | {caret}^", "").unwrap();
        } else {
            writeln!(out, "(no line {} in the file)", l.line).unwrap();
        }
    }
    writeln!(out, "variant: {}", failure.variant()).unwrap();
    out
}

#[test]
fn snapshots_of_every_error_class() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("tests/in/errors");
    let mut inputs: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    inputs.sort();
    let registry = shadeloom_techniques::registry();
    let mut tree = Tree::new();
    let mut variants = std::collections::BTreeMap::<String, Vec<String>>::new();
    for path in &inputs {
        assert!(
            path.extension().is_some_and(|x| x == "ron"),
            "{}: tests/in/errors holds only .ron inputs",
            path.display()
        );
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(path).unwrap();
        // A path relative to the repository, so that the snapshots do not depend on the checkout.
        let file = path.strip_prefix(root).unwrap().display().to_string();
        let failure = match load_str(&text, &file, &registry) {
            Err(e) => Failure::Load(e),
            Ok(graph) => match compile(&graph, &scene_for(&text)) {
                Err(e) => Failure::Compile(e),
                Ok(_) if NOT_REPORTED_YET.contains(&name.as_str()) => continue,
                Ok(_) => panic!("{file} compiles, but every input here must fail"),
            },
        };
        assert!(
            !NOT_REPORTED_YET.contains(&name.as_str()),
            "{file} fails now: drop it from NOT_REPORTED_YET and bless"
        );
        variants
            .entry(failure.variant())
            .or_default()
            .push(name.clone());
        tree.insert(
            Path::new(DIR).join(format!("{name}.txt")),
            render(&failure, &text).into_bytes(),
        );
    }
    for (variant, names) in &variants {
        println!("{variant:<40} {}", names.join(", "));
    }
    assert!(
        variants.len() >= 20,
        "only {} error variants covered",
        variants.len()
    );
    snapshot_tree::check(&[DIR], &tree);
}
