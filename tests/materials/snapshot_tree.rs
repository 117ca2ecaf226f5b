//! Snapshot trees under `tests/out/`, naga's scheme: a test renders every file it owns into
//! memory and compares them with the checked-in tree byte for byte; a changed, missing or extra
//! file fails, listing all of them. With `SHADELOOM_BLESS=1` the test rewrites its tree instead
//! (and deletes the extra files), for the change to be reviewed in `git diff`:
//!
//! ```text
//! SHADELOOM_BLESS=1 cargo test --workspace --release --test integration snapshots
//! ```

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Rendered files by path relative to `tests/out`.
pub type Tree = BTreeMap<PathBuf, Vec<u8>>;

pub fn out_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/out")
}

fn blessing() -> bool {
    std::env::var("SHADELOOM_BLESS").is_ok_and(|v| v == "1")
}

/// Checks (or blesses) the folders `dirs` of `tests/out`: together they must hold exactly the
/// files of `produced`, each with the same bytes.
pub fn check(dirs: &[&str], produced: &Tree) {
    let root = out_dir();
    for path in produced.keys() {
        assert!(
            dirs.iter().any(|d| path.parent() == Some(Path::new(d))),
            "{} is outside the folders this test owns ({dirs:?})",
            path.display()
        );
    }
    let on_disk = existing(&root, dirs);
    if blessing() {
        bless(&root, dirs, produced, &on_disk);
        return;
    }
    let mut problems = String::new();
    for (path, want) in produced {
        match on_disk.get(path) {
            None => writeln!(problems, "missing: tests/out/{}", path.display()).unwrap(),
            Some(have) if have != want => writeln!(
                problems,
                "changed: tests/out/{}{}",
                path.display(),
                first_difference(have, want)
            )
            .unwrap(),
            Some(_) => {}
        }
    }
    for path in on_disk.keys().filter(|p| !produced.contains_key(*p)) {
        writeln!(
            problems,
            "extra (nothing produces it): tests/out/{}",
            path.display()
        )
        .unwrap();
    }
    assert!(
        problems.is_empty(),
        "{} of {} snapshot files differ:\n{problems}\
         Review the change, then accept it with SHADELOOM_BLESS=1 (see tests/materials/snapshot_tree.rs).",
        problems.lines().count(),
        produced.len()
    );
}

/// Every file under `dirs`; a nested folder is an error (nothing writes one).
fn existing(root: &Path, dirs: &[&str]) -> Tree {
    let mut tree = Tree::new();
    for dir in dirs {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            continue; // a missing folder: every file in it is reported missing
        };
        for entry in entries {
            let path = entry.expect("read tests/out").path();
            let rel = Path::new(dir).join(path.file_name().unwrap());
            assert!(
                path.is_file(),
                "tests/out/{} is not a file: snapshot folders are flat",
                rel.display()
            );
            tree.insert(rel, std::fs::read(&path).expect("read snapshot"));
        }
    }
    tree
}

fn bless(root: &Path, dirs: &[&str], produced: &Tree, on_disk: &Tree) {
    for dir in dirs {
        std::fs::create_dir_all(root.join(dir)).expect("create tests/out folder");
    }
    let mut changed = 0;
    for (path, bytes) in produced {
        if on_disk.get(path) != Some(bytes) {
            std::fs::write(root.join(path), bytes).expect("write snapshot");
            changed += 1;
        }
    }
    let mut removed = 0;
    for path in on_disk.keys().filter(|p| !produced.contains_key(*p)) {
        std::fs::remove_file(root.join(path)).expect("remove stale snapshot");
        removed += 1;
    }
    println!(
        "blessed {dirs:?}: {} files, {changed} written, {removed} removed",
        produced.len()
    );
}

/// ` (line N: "have" -> "want")` for the first line that differs.
fn first_difference(have: &[u8], want: &[u8]) -> String {
    let (have, want) = (String::from_utf8_lossy(have), String::from_utf8_lossy(want));
    let mut a = have.lines();
    let mut b = want.lines();
    for line in 1.. {
        match (a.next(), b.next()) {
            (None, None) => return " (line endings differ)".into(),
            (x, y) if x != y => {
                let show = |l: Option<&str>| l.map_or("<end of file>".into(), |l| format!("{l:?}"));
                return format!(" (line {line}: checked in {}, now {})", show(x), show(y));
            }
            _ => {}
        }
    }
    unreachable!()
}
