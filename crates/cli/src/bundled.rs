//! Where the bundled assets and example materials are: shared by the showcase and the report.

use std::path::PathBuf;

/// The repository root (assets and example materials are bundled there).
pub fn root() -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize().unwrap_or(root)
}
