//! The adversarial corpus (issue 13): every class of hostile input, run through the release
//! binary as a user would, under a wall-clock timeout and — where the class is about memory —
//! an address-space cap (`prlimit --as`). Each case asserts the error's kind (its words) and
//! location, or the correct result; inputs are generated here, so the corpus documents itself.

mod data_loss;
mod files;
mod materials;
mod meshes;
mod residual;

use std::path::{Path, PathBuf};
use std::process::Command;

/// Address-space cap for the memory classes: the issue's 4 GB.
pub const MEMORY_CAP: u64 = 4 << 30;

pub struct Run {
    pub code: Option<i32>,
    pub stderr: String,
}

impl Run {
    /// Exit 1 with every `needle` in stderr.
    #[track_caller]
    pub fn fails_with(&self, needles: &[&str]) {
        assert_eq!(
            self.code,
            Some(1),
            "expected exit 1, stderr:\n{}",
            self.stderr
        );
        for n in needles {
            assert!(
                self.stderr.contains(n),
                "missing `{n}` in stderr:\n{}",
                self.stderr
            );
        }
    }
    #[track_caller]
    pub fn succeeds(&self) {
        assert_eq!(self.code, Some(0), "stderr:\n{}", self.stderr);
    }
}

/// Runs the `shadeloom` binary in `dir` with a 60 s timeout and, if `cap`, the memory cap.
pub fn shadeloom(dir: &Path, args: &[&str], cap: bool) -> Run {
    let mut cmd = Command::new("timeout");
    cmd.arg("60");
    if cap {
        cmd.args(["prlimit", &format!("--as={MEMORY_CAP}"), "--"]);
    }
    cmd.arg(env!("CARGO_BIN_EXE_shadeloom"))
        .args(args)
        .current_dir(dir);
    let out = cmd.output().expect("run shadeloom");
    assert_ne!(out.status.code(), Some(124), "timed out: {args:?}");
    Run {
        code: out.status.code(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// A fresh directory for one case, removed when the case ends.
pub struct Scratch(tempfile::TempDir);

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        self.0.path()
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

pub fn scratch(name: &str) -> Scratch {
    Scratch(
        tempfile::Builder::new()
            .prefix(&format!("shadeloom-hostile-{name}-"))
            .tempdir()
            .expect("scratch dir"),
    )
}

pub fn write(dir: &Path, name: &str, text: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write input");
    path
}

pub fn mkfifo(path: &Path) {
    let made = Command::new("mkfifo").arg(path).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo");
}

/// A one-node material whose output is a constant (no textures).
pub const PLAIN: &str = r#"Material(
    name: "plain",
    uniforms: { "tint": (type: "vec3", default: [1.0, 0.5, 0.25]) },
    outputs: { "color": "tint" },
)"#;

/// The bundled assets.
pub fn asset(rel: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets")).join(rel)
}
