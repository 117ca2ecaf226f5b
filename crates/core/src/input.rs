//! Reading files that may be hostile: only regular files are opened (a FIFO would block
//! forever, `/dev/zero` never ends), every read is bounded by a [`Limits`] field, and paths
//! named *inside* a file (texture sources, glTF URIs) must resolve inside an [`AssetRoots`].
//! The readers of every crate (materials, images, meshes, environments) go through here.

use crate::limits::{Limit, LimitError};
use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};

/// Why an input file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error("cannot read `{}`: {source}", .path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("`{}` is {kind}, not a regular file; only regular files are read", .path.display())]
    NotAFile { path: PathBuf, kind: &'static str },
    #[error("`{}`: {error}", .path.display())]
    Limit { path: PathBuf, error: LimitError },
    #[error(
        "`{reference}` resolves to `{}`, outside the asset roots ({roots}); add a root (`--asset-root DIR`) or allow any path (`--allow-any-path`)",
        .resolved.display()
    )]
    OutsideRoots {
        reference: String,
        resolved: PathBuf,
        roots: String,
    },
}

impl InputError {
    fn io(path: &Path) -> impl FnOnce(std::io::Error) -> InputError + '_ {
        move |source| InputError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

fn kind_name(ft: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if ft.is_fifo() {
            return "a FIFO";
        }
        if ft.is_char_device() {
            return "a character device";
        }
        if ft.is_block_device() {
            return "a block device";
        }
        if ft.is_socket() {
            return "a socket";
        }
    }
    if ft.is_dir() {
        "a directory"
    } else {
        "not a file"
    }
}

/// Opens `path` for reading if it is a regular file. The open does not block on a FIFO
/// (non-blocking open) and the type is checked on the opened handle, so a file swapped for a
/// FIFO between a check and the open is still refused.
pub fn open_regular(path: &Path) -> Result<File, InputError> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path).map_err(InputError::io(path))?;
    let meta = file.metadata().map_err(InputError::io(path))?;
    if !meta.file_type().is_file() {
        return Err(InputError::NotAFile {
            path: path.to_path_buf(),
            kind: kind_name(meta.file_type()),
        });
    }
    Ok(file)
}

/// Opens `path` if it is a regular file no larger than `max_bytes` (limit `which`), for
/// readers that stream the file themselves (they must stop at `max_bytes` too, e.g. through
/// `Read::take`, in case it grows).
pub fn open_bounded(path: &Path, which: Limit, max_bytes: u64) -> Result<File, InputError> {
    let file = open_regular(path)?;
    let len = file.metadata().map_err(InputError::io(path))?.len();
    check_len(path, which, max_bytes, len)?;
    Ok(file)
}

fn check_len(path: &Path, which: Limit, max_bytes: u64, len: u64) -> Result<(), InputError> {
    if len > max_bytes {
        return Err(InputError::Limit {
            path: path.to_path_buf(),
            error: LimitError {
                which,
                what: "the file size in bytes".into(),
                found: len,
                limit: max_bytes,
            },
        });
    }
    Ok(())
}

/// Reads a regular file of at most `max_bytes` (limit `which`). The bound holds while reading
/// too, so a file that grows after the size check cannot exceed it.
pub fn read_bounded(path: &Path, which: Limit, max_bytes: u64) -> Result<Vec<u8>, InputError> {
    let file = open_bounded(path, which, max_bytes)?;
    let len = file.metadata().map_err(InputError::io(path))?.len();
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(InputError::io(path))?;
    check_len(path, which, max_bytes, bytes.len() as u64)?;
    Ok(bytes)
}

/// Where files named inside other files may come from. By default the referring file's own
/// directory; more roots may be added, or the check switched off for trusted input.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct AssetRoots {
    /// Relative references resolve against the first root.
    roots: Vec<PathBuf>,
    any_path: bool,
}

impl AssetRoots {
    /// References resolve against `base` and must stay inside it.
    pub fn new(base: impl Into<PathBuf>) -> Self {
        AssetRoots {
            roots: vec![base.into()],
            any_path: false,
        }
    }
    /// Also allows files under `root`.
    pub fn with_root(mut self, root: impl Into<PathBuf>) -> Self {
        self.roots.push(root.into());
        self
    }
    /// Allows any path (relative ones still resolve against the base): for trusted input.
    pub fn allow_any_path(mut self, allow: bool) -> Self {
        self.any_path = allow;
        self
    }
    /// The same roots with a different base (e.g. a glTF file's directory for its URIs).
    pub fn rebased(&self, base: impl Into<PathBuf>) -> Self {
        let base = base.into();
        let mut roots = vec![base.clone()];
        roots.extend(self.roots.iter().filter(|r| **r != base).cloned());
        AssetRoots {
            roots,
            any_path: self.any_path,
        }
    }
    pub fn base(&self) -> &Path {
        self.roots.first().map_or(Path::new("."), PathBuf::as_path)
    }

    /// The path `reference` (as written in a file) names, if it lies inside a root after `..`
    /// and symbolic links are resolved. A missing file is an [`InputError::Io`] naming it.
    pub fn resolve(&self, reference: &str) -> Result<PathBuf, InputError> {
        let joined = self.base().join(reference);
        if self.any_path {
            return Ok(joined);
        }
        let resolved = joined.canonicalize().map_err(InputError::io(&joined))?;
        let inside = self.roots.iter().any(|root| {
            root.canonicalize()
                .is_ok_and(|root| resolved.starts_with(root))
        });
        if inside {
            Ok(resolved)
        } else {
            Err(InputError::OutsideRoots {
                reference: reference.to_string(),
                resolved,
                roots: self
                    .roots
                    .iter()
                    .map(|r| format!("`{}`", r.display()))
                    .collect::<Vec<_>>()
                    .join(", "),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("shadeloom-input-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("tmp");
        dir
    }

    #[test]
    fn special_files_are_refused_and_reads_are_bounded() {
        assert!(matches!(
            read_bounded(Path::new("/dev/zero"), Limit::FileBytes, 1 << 20),
            Err(InputError::NotAFile {
                kind: "a character device",
                ..
            })
        ));
        let dir = tmp("bounded");
        assert!(matches!(
            read_bounded(&dir, Limit::FileBytes, 1 << 20),
            Err(InputError::NotAFile { .. }) | Err(InputError::Io { .. })
        ));
        let file = dir.join("ten.bin");
        std::fs::write(&file, [7u8; 10]).expect("write");
        assert_eq!(
            read_bounded(&file, Limit::FileBytes, 10)
                .expect("fits")
                .len(),
            10
        );
        let e = read_bounded(&file, Limit::FileBytes, 9).unwrap_err();
        assert!(
            matches!(&e, InputError::Limit { error, .. } if error.found == 10 && error.limit == 9),
            "{e}"
        );
        assert!(e.to_string().contains("--max-file-bytes"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_is_refused_without_blocking() {
        let dir = tmp("fifo");
        let fifo = dir.join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo");
        assert!(matches!(
            open_regular(&fifo),
            Err(InputError::NotAFile { kind: "a FIFO", .. })
        ));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn references_stay_inside_the_roots() {
        let dir = tmp("roots");
        let root = dir.join("material");
        let other = dir.join("other");
        std::fs::create_dir_all(root.join("textures")).expect("dirs");
        std::fs::create_dir_all(&other).expect("dirs");
        std::fs::write(root.join("textures/a.png"), b"x").expect("write");
        std::fs::write(other.join("secret.png"), b"x").expect("write");
        let roots = AssetRoots::new(&root);
        assert!(roots.resolve("textures/a.png").is_ok());
        assert!(roots.resolve("textures/../textures/a.png").is_ok());
        for escape in ["../other/secret.png", "textures/../../other/secret.png"] {
            assert!(
                matches!(roots.resolve(escape), Err(InputError::OutsideRoots { .. })),
                "{escape}"
            );
        }
        let absolute = other.join("secret.png").display().to_string();
        assert!(matches!(
            roots.resolve(&absolute),
            Err(InputError::OutsideRoots { .. })
        ));
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(other.join("secret.png"), root.join("link.png"))
                .expect("symlink");
            assert!(matches!(
                roots.resolve("link.png"),
                Err(InputError::OutsideRoots { .. })
            ));
        }
        // A second root or the opt-out admits it.
        assert!(roots.clone().with_root(&other).resolve(&absolute).is_ok());
        assert!(
            roots
                .clone()
                .allow_any_path(true)
                .resolve("../other/secret.png")
                .is_ok()
        );
        assert!(matches!(
            roots.resolve("textures/missing.png"),
            Err(InputError::Io { .. })
        ));
        std::fs::remove_dir_all(&dir).ok();
    }
}
